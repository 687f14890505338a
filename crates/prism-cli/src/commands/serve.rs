//! `prism serve`: the scene loaded once, rendered in the background and
//! shown in the browser until Ctrl-C, which writes the image and checkpoint
//! as `prism render` does when stopped.

use super::load;
use crate::args::{OutputArgs, ServeArgs};
use crate::serve::live::RunState;
use crate::serve::{ServeOptions, Server};
use crate::signals;
use anyhow::Result;
use prism_io::{Format, image_file};
use std::io::Write;
use std::net::IpAddr;
use std::path::Path;

/// `prism serve`.
pub(super) fn run(a: &ServeArgs) -> Result<()> {
    serve(&a.scene, &a.output, a.bind, a.port, a.open, false)
}

/// `prism render --view`: `prism serve` on loopback until the render is
/// complete (or Ctrl-C).
pub(super) fn view(scene: &Path, output: &OutputArgs, port: u16) -> Result<()> {
    serve(scene, output, std::net::IpAddr::from([127, 0, 0, 1]), port, false, true)
}

fn serve(
    scene: &Path,
    output: &OutputArgs,
    bind: IpAddr,
    port: u16,
    open_page: bool,
    until_complete: bool,
) -> Result<()> {
    let out = match &output.output {
        Some(p) => p.clone(),
        None => super::render::default_output(scene)?,
    };
    Format::from_path(&out)?;
    image_file::check_writable(&out)?;
    let overrides = output.overrides.to_overrides();
    let loaded = load(scene, &overrides)?;
    let mut err = std::io::stderr().lock();
    if !bind.is_loopback() {
        let _ = writeln!(
            err,
            "warning: listening on {bind}, not a loopback address: anyone who can reach it can watch, pause, \
             restart and save this render"
        );
    }
    let opts = ServeOptions {
        scene: scene.to_path_buf(),
        overrides,
        output: out,
        bind,
        port,
        threads: output.threads as usize,
        tonemap: output.tonemap,
        exposure: output.exposure,
    };
    signals::catch();
    let server = Server::start(opts, loaded)?;
    let url = format!("http://{}/", server.addr());
    if server.addr().port() != port && port != 0 {
        let _ = writeln!(err, "port {port} is taken");
    }
    if until_complete {
        let _ = writeln!(err, "watch at {url} (the command ends when the render is complete; Ctrl-C stops it)");
    } else {
        let _ = writeln!(err, "serving {url} (Ctrl-C stops, writing the image and a checkpoint)");
    }
    drop(err);
    if open_page {
        open(&url);
    }
    let complete = || until_complete && server.live().view().state == RunState::Complete;
    server.run(&|| signals::received() || complete());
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
