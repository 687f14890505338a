//! What each subcommand does, one module each. Errors come back as
//! `anyhow::Error`; `main` prints them once ([`report`]) and picks the exit
//! code ([`exit_code`]).

mod bench;
mod check;
mod compare;
mod convert;
pub mod explain;
mod farm;
mod merge;
mod render;
mod serve;
pub mod showcase;

pub use check::scene_stats;

use crate::args::{Cli, Command, OutputArgs, ShowcaseArgs};
use anyhow::{Context, Result};
use prism::RenderStats;
use prism_scene::{Loaded, Overrides};
use std::io::Write;
use std::path::Path;

/// Runs the command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Render(a)) => render::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Explain(a)) => explain::run(&a),
        Some(Command::Showcase(a)) => showcase::run(&a),
        Some(Command::Compare(a)) => compare::run(&a),
        Some(Command::Merge(a)) => merge::run(&a),
        Some(Command::Convert(a)) => convert::run(&a),
        Some(Command::Bench(a)) => bench::run(&a),
        Some(Command::Serve(a)) => serve::run(&a),
        Some(Command::Farm(a)) => farm::run(&a),
        None => showcase::run(&ShowcaseArgs { output: OutputArgs::defaults() }),
    }
}

/// Prints an error the way `main` reports it: a scene diagnostic as it is
/// (it already names the file, line and column), anything else as one
/// `error: ...` line with its causes.
pub fn report(err: &anyhow::Error) {
    let text = if let Some(e) = err.downcast_ref::<prism_scene::Error>() {
        e.to_string()
    } else if let Some(i) = err.downcast_ref::<Interrupted>() {
        i.0.clone()
    } else {
        format!("error: {err:#}")
    };
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "{}", text.trim_end());
}

/// Loads a scene file and prints what was skipped while loading it.
pub(crate) fn load(path: &Path, overrides: &Overrides) -> Result<Loaded> {
    // The scene error already names the file; adding context would hide it
    // from `report`'s downcast.
    let loaded = prism_scene::load_file(path, overrides)?;
    // Things skipped safely (zero-area triangles, unused mesh attributes).
    let mut stderr = std::io::stderr().lock();
    for w in &loaded.warnings {
        let _ = writeln!(stderr, "warning: {w}");
    }
    Ok(loaded)
}

/// The exit status of a render stopped by SIGINT or SIGTERM, after it wrote
/// its image and checkpoint.
pub const EXIT_INTERRUPTED: u8 = 3;

/// A render stopped by a signal; the message says how to resume it.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}

/// The exit status for an error `run` returned.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    if err.is::<Interrupted>() { EXIT_INTERRUPTED } else { 1 }
}

/// `rendered 1280x720, 4 spp in 0.84 s: 12.3 M rays (primary 3.7 M, ...), 14.6 Mrays/s, 2 threads`
pub fn stats_line(width: u32, height: u32, spp: u32, s: &RenderStats) -> String {
    let secs = s.time.as_secs_f64();
    let time = if secs < 0.1 {
        format!("{:.1} ms", secs * 1e3)
    } else if secs < 10.0 {
        format!("{secs:.2} s")
    } else {
        format!("{secs:.1} s")
    };
    format!(
        "rendered {width}x{height}, {spp} spp in {time}: {} rays (primary {}, secondary {}, shadow {}), {:.1} Mrays/s, {} thread{}",
        count(s.rays.total()),
        count(s.rays.primary),
        count(s.rays.secondary),
        count(s.rays.shadow),
        s.mrays_per_s(),
        s.threads,
        if s.threads == 1 { "" } else { "s" },
    )
}

/// A count for people: `950`, `12.3 k`, `4.1 M`, `2.0 G`.
pub fn count(n: u64) -> String {
    let n_f = n as f64;
    match n {
        0..1_000 => n.to_string(),
        1_000..1_000_000 => format!("{:.1} k", n_f / 1e3),
        1_000_000..1_000_000_000 => format!("{:.1} M", n_f / 1e6),
        _ => format!("{:.1} G", n_f / 1e9),
    }
}

/// A note when samples were left out.
pub(crate) fn note_nonfinite(err: &mut impl Write, nonfinite: u64) {
    if nonfinite > 0 {
        let _ = writeln!(
            err,
            "note: {} non-finite sample{} (NaN or infinity) left out of the image",
            nonfinite,
            if nonfinite == 1 { " was" } else { "s were" }
        );
    }
}

/// Writes to stdout; a closed pipe (`prism explain ... | head`) is not an error.
pub(crate) fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e).context("cannot write to standard output"),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism::integrator::RayCounts;
    use std::time::Duration;

    #[test]
    fn counts_read_like_numbers() {
        assert_eq!(count(0), "0");
        assert_eq!(count(999), "999");
        assert_eq!(count(12_345), "12.3 k");
        assert_eq!(count(3_700_000), "3.7 M");
        assert_eq!(count(2_000_000_000), "2.0 G");
    }

    #[test]
    fn the_stats_line_names_every_ray_kind() {
        let s = RenderStats {
            time: Duration::from_millis(840),
            rays: RayCounts { primary: 3_700_000, secondary: 4_100_000, shadow: 4_500_000 },
            nonfinite: 0,
            threads: 2,
        };
        assert_eq!(
            stats_line(1280, 720, 4, &s),
            "rendered 1280x720, 4 spp in 0.84 s: 12.3 M rays (primary 3.7 M, \
             secondary 4.1 M, shadow 4.5 M), 14.6 Mrays/s, 2 threads"
        );
    }
}
