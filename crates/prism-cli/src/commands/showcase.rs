//! `prism showcase` (what `prism` alone does): the built-in scene, rendered
//! in one pass.

use super::{note_nonfinite, stats_line};
use crate::args::{OutputArgs, ShowcaseArgs};
use crate::progress;
use anyhow::{Context, Result};
use prism::{Passes, Scene, Session, Settings, Threads};
use prism_io::{Format, image_file};
use prism_scene::{Loaded, Overrides};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The showcase scene `prism` renders without arguments.
pub const SHOWCASE: &str = include_str!("../showcase.toml");

/// The built-in showcase scene with `overrides`.
pub fn load_showcase(overrides: &Overrides) -> Result<Loaded> {
    Ok(prism_scene::load_str(SHOWCASE, "showcase.toml", Path::new("."), overrides)?)
}

/// `prism showcase` (and `prism` alone).
pub(super) fn run(a: &ShowcaseArgs) -> Result<()> {
    let out = a.output.output.clone().unwrap_or_else(|| PathBuf::from("prism.png"));
    Format::from_path(&out)?;
    let loaded = load_showcase(&a.output.overrides.to_overrides())?;
    render_to(&loaded.scene, &loaded.settings, &out, &a.output)
}

fn render_to(scene: &Scene, settings: &Settings, out: &Path, a: &OutputArgs) -> Result<()> {
    image_file::check_writable(out)?;
    let threads = Threads::new(a.threads as usize)?;
    let mut session = Session::new(scene, settings.clone(), &threads).context("cannot render")?.passes(Passes::Whole);
    let stats = progress::run(&mut session, &mut (), a.quiet)?.stats;
    image_file::write_image_mapped(out, &session.film().image(), a.tonemap, a.exposure)?;
    if !a.quiet {
        let s = settings;
        let mut err = std::io::stderr().lock();
        let _ = writeln!(err, "{}", stats_line(s.width, s.height, s.spp, &stats));
        note_nonfinite(&mut err, stats.nonfinite);
        let _ = writeln!(err, "wrote {}", out.display());
    }
    Ok(())
}
