//! What each subcommand does. Errors come back as `anyhow::Error`; `main`
//! prints them once and picks the exit code.

use crate::args::{CheckArgs, Cli, Command, CompareArgs, ExplainArgs, OutputArgs, RenderArgs, ShowcaseArgs};
use crate::explain::{Which, explain_pixel};
use crate::output::{self, Format};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use prism::{Filter, Light, Pattern, RenderOptions, RenderStats, Scene};
use prism_scene::{Loaded, Overrides};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// The showcase scene `prism` renders without arguments.
pub const SHOWCASE: &str = include_str!("showcase.toml");

/// Runs the command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Render(a)) => render_file(&a),
        Some(Command::Check(a)) => check(&a),
        Some(Command::Explain(a)) => explain(&a),
        Some(Command::Showcase(a)) => showcase(&a),
        Some(Command::Compare(a)) => compare(&a),
        Some(Command::Bench(a)) => crate::bench::run(&a),
        None => showcase(&ShowcaseArgs { output: OutputArgs::defaults() }),
    }
}

/// Prints an error the way `main` reports it: a scene diagnostic as it is
/// (it already names the file, line and column), anything else as one
/// `error: ...` line with its causes.
pub fn report(err: &anyhow::Error) {
    let text = match err.downcast_ref::<prism_scene::Error>() {
        Some(e) => e.to_string(),
        None => format!("error: {err:#}"),
    };
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "{}", text.trim_end());
}

/// The built-in showcase scene with `overrides`.
pub fn load_showcase(overrides: &Overrides) -> Result<Loaded> {
    Ok(prism_scene::load_str(SHOWCASE, "showcase.toml", Path::new("."), overrides)?)
}

fn load(path: &Path, overrides: &Overrides) -> Result<Loaded> {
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

fn render_file(a: &RenderArgs) -> Result<()> {
    let out = match &a.output.output {
        Some(p) => p.clone(),
        None => default_output(&a.scene)?,
    };
    Format::from_path(&out)?;
    let loaded = load(&a.scene, &a.output.overrides.to_overrides())?;
    render_to(&loaded.scene, &out, &a.output)
}

fn showcase(a: &ShowcaseArgs) -> Result<()> {
    let out = a.output.output.clone().unwrap_or_else(|| PathBuf::from("prism.png"));
    Format::from_path(&out)?;
    let loaded = load_showcase(&a.output.overrides.to_overrides())?;
    render_to(&loaded.scene, &out, &a.output)
}

/// The scene file's stem with `.png`, in the current directory.
fn default_output(scene: &Path) -> Result<PathBuf> {
    let stem = scene.file_stem().with_context(|| format!("'{}' is not a scene file name", scene.display()))?;
    let mut name = stem.to_os_string();
    name.push(".png");
    Ok(PathBuf::from(name))
}

fn render_to(scene: &Scene, out: &Path, a: &OutputArgs) -> Result<()> {
    output::check_writable(out)?;
    let bar = (!a.quiet && std::io::stderr().is_terminal()).then(progress_bar);
    let furthest = AtomicU64::new(0);
    let progress = |done: u64, total: u64| {
        if let Some(bar) = &bar {
            // Tiles finish in any order on any thread: only ever move forward.
            let prev = furthest.fetch_max(done, Ordering::Relaxed);
            bar.set_length(total);
            bar.set_position(prev.max(done));
        }
    };
    let options = RenderOptions { threads: a.threads as usize };
    let result = prism::render(scene, &options, &progress);
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let (image, stats) = result.context("render failed")?;
    output::write_image_mapped(out, &image, a.tonemap.into(), a.exposure)?;
    if !a.quiet {
        let s = &scene.settings;
        let mut err = std::io::stderr().lock();
        let _ = writeln!(err, "{}", stats_line(s.width, s.height, s.spp, &stats));
        if stats.nonfinite > 0 {
            let _ = writeln!(
                err,
                "note: {} non-finite sample{} (NaN or infinity) left out of the image",
                stats.nonfinite,
                if stats.nonfinite == 1 { " was" } else { "s were" }
            );
        }
        let _ = writeln!(err, "wrote {}", out.display());
    }
    Ok(())
}

fn progress_bar() -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("rendering [{bar:40}] {percent:>3}%  {elapsed} elapsed, {eta} left")
        .expect("a valid progress template")
        .progress_chars("=> ");
    bar.set_style(style);
    bar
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

fn check(a: &CheckArgs) -> Result<()> {
    let start = Instant::now();
    let loaded = load(&a.scene, &a.overrides.to_overrides())?;
    let time = start.elapsed();
    let mut text = format!("{}: ok\n{}\n", a.scene.display(), loaded.summary);
    if a.stats {
        text += &scene_stats(&loaded.scene);
        text += &format!("load:     {:.1} ms\n", time.as_secs_f64() * 1e3);
    }
    print(&text)
}

/// What `check --stats` adds to the summary: shapes and lights by kind and
/// the settings the summary leaves out, aligned with its lines.
pub fn scene_stats(scene: &Scene) -> String {
    let mut shapes = BTreeMap::new();
    for o in &scene.objects {
        *shapes.entry(o.shape.kind()).or_insert(0usize) += 1;
    }
    let mut lights = BTreeMap::new();
    for l in &scene.lights {
        let kind = match l {
            Light::Point { .. } => "point",
            Light::Directional { .. } => "directional",
            Light::Spot { .. } => "spot",
            Light::Environment(_) => "environment",
        };
        *lights.entry(kind).or_insert(0usize) += 1;
    }
    let list = |m: &BTreeMap<&str, usize>, nouns: bool| {
        if m.is_empty() {
            return "none".to_string();
        }
        let each = m.iter().map(|(k, &n)| if nouns { format!("{n} {}", plural(k, n)) } else { format!("{n} {k}") });
        each.collect::<Vec<_>>().join(", ")
    };
    let s = &scene.settings;
    let sampling = match s.pattern {
        Pattern::Grid => "grid",
        Pattern::Stratified => "stratified",
        Pattern::Independent => "independent",
        Pattern::Sobol => "sobol",
    };
    let filter = match s.filter {
        Filter::Box => "box".to_string(),
        Filter::Tent => "tent".to_string(),
        Filter::Gaussian { stddev } => format!("gaussian (stddev {stddev} px)"),
    };
    let c = |c: prism::Color| format!("[{}, {}, {}]", c.x, c.y, c.z);
    let mut text = format!(
        "shapes:   {}\nlights:   {}\nsampling: {sampling}, {filter} filter, seed {}\n\
         shading:  background {}, ambient {}, threshold {}\n",
        list(&shapes, true),
        list(&lights, false),
        s.seed,
        c(s.background),
        c(s.ambient),
        s.threshold
    );
    for (i, m) in scene.meshes.iter().enumerate() {
        let b = m.bvh().stats();
        let tris = m.triangle_count().max(1) as f64;
        text += &format!(
            "bvh:      mesh {i}: {} triangles, {} nodes, {} leaves, depth {}, SAH cost {:.1}, \
             {:.1} bytes/triangle ({:.1} with the mesh), built in {:.1} ms\n",
            m.triangle_count(),
            b.nodes,
            b.leaves,
            b.depth,
            b.sah_cost,
            b.bytes as f64 / tris,
            m.memory_bytes() as f64 / tris,
            b.build_time.as_secs_f64() * 1e3,
        );
    }
    let top = scene.object_bvh().stats();
    if top.prims > 0 {
        text += &format!(
            "bvh:      objects: {} instances, {} nodes, depth {}, SAH cost {:.1}, built in {:.1} ms\n",
            top.prims,
            top.nodes,
            top.depth,
            top.sah_cost,
            top.build_time.as_secs_f64() * 1e3
        );
    }
    text
}

/// `n` of a shape or light kind: "sphere" → "spheres", "box" → "boxes".
fn plural(kind: &str, n: usize) -> String {
    match (n, kind.as_bytes().last()) {
        (1, _) => kind.to_string(),
        (_, Some(b'x' | b'h' | b's')) => format!("{kind}es"),
        _ => format!("{kind}s"),
    }
}

fn compare(a: &CompareArgs) -> Result<()> {
    let m = crate::compare::compare_files(&a.reference, &a.test, a.diff.as_deref(), a.hdr)?;
    let text = if a.json { m.to_json(&a.reference, &a.test) } else { m.to_text(&a.reference, &a.test) };
    print(&text)?;
    if let Some(d) = &a.diff {
        // On stderr, so that stdout stays one JSON object with --json.
        let mut err = std::io::stderr().lock();
        let _ = writeln!(err, "wrote {}", d.display());
    }
    Ok(())
}

fn explain(a: &ExplainArgs) -> Result<()> {
    let loaded = load(&a.scene, &a.overrides.to_overrides())?;
    let which = a.sample.map_or(Which::Centre, Which::Sample);
    let (x, y) = a.pixel;
    print(&explain_pixel(&loaded.scene, x, y, which)?)
}

/// Writes to stdout; a closed pipe (`prism explain ... | head`) is not an error.
fn print(text: &str) -> Result<()> {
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

    #[test]
    fn default_output_is_the_stem_in_the_current_directory() {
        assert_eq!(default_output(Path::new("scenes/a.b.toml")).unwrap(), PathBuf::from("a.b.png"));
        assert!(default_output(Path::new("..")).is_err());
    }
}
