//! `prism serve`: the scene loaded once, rendered in the background and
//! shown in the browser until Ctrl-C, which writes the image and checkpoint
//! as `prism render` does when stopped.

use super::load;
use crate::args::ServeArgs;
use crate::serve::{ServeOptions, Server};
use crate::signals;
use anyhow::Result;
use prism_io::{Format, image_file};
use std::io::Write;

/// `prism serve`.
pub(super) fn run(a: &ServeArgs) -> Result<()> {
    let out = match &a.output.output {
        Some(p) => p.clone(),
        None => super::render::default_output(&a.scene)?,
    };
    Format::from_path(&out)?;
    image_file::check_writable(&out)?;
    let overrides = a.output.overrides.to_overrides();
    let loaded = load(&a.scene, &overrides)?;
    let mut err = std::io::stderr().lock();
    if !a.bind.is_loopback() {
        let _ = writeln!(
            err,
            "warning: listening on {}, not a loopback address: anyone who can reach it can watch, pause, \
             restart and save this render",
            a.bind
        );
    }
    let opts = ServeOptions {
        scene: a.scene.clone(),
        overrides,
        output: out,
        bind: a.bind,
        port: a.port,
        threads: a.output.threads as usize,
        tonemap: a.output.tonemap,
        exposure: a.output.exposure,
    };
    signals::catch();
    let server = Server::start(opts, loaded)?;
    let url = format!("http://{}/", server.addr());
    if server.addr().port() != a.port && a.port != 0 {
        let _ = writeln!(err, "port {} is taken", a.port);
    }
    let _ = writeln!(err, "serving {url} (Ctrl-C stops, writing the image and a checkpoint)");
    drop(err);
    if a.open {
        open(&url);
    }
    server.run(&signals::received);
    server.finish()
}

/// Opens `url` in the desktop's browser; a failure is only a note (the
/// address is printed).
fn open(url: &str) {
    let program = if cfg!(target_os = "macos") { "open" } else { "xdg-open" };
    if let Err(e) = std::process::Command::new(program).arg(url).spawn() {
        let _ = writeln!(std::io::stderr(), "note: cannot open a browser ({program}: {e}); open {url}");
    }
}
