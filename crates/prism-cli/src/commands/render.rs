//! `prism render`: a scene file (or a part of it, for `prism merge`) to an
//! image and, when stopped early or for a part, a checkpoint; `--resume`
//! continues a checkpoint to the same bits an uninterrupted render gives.

use super::{Interrupted, load, note_nonfinite, stats_line};
use crate::args::RenderArgs;
use crate::{progress, signals};
use anyhow::{Context, Result, ensure};
use prism::{Film, Finish, Flow, Observer, PassReport, Passes, Scene, Session, Settings, Threads};
use prism_io::checkpoint::{self, Checkpoint, Meta};
use prism_io::{Format, atomic, image_file};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// `prism render`: a scene file, or `--resume` a checkpoint.
pub(super) fn run(a: &RenderArgs) -> Result<()> {
    if let Some(ckpt) = &a.resume {
        return resume(a, ckpt);
    }
    let scene_path = a.scene.as_deref().context("no scene file given")?;
    if a.view {
        return super::serve::view(scene_path, &a.output, a.port);
    }
    let out = match &a.output.output {
        Some(p) => p.clone(),
        None => default_output(scene_path)?,
    };
    Format::from_path(&out)?;
    let overrides = a.output.overrides.to_overrides();
    let loaded = load(scene_path, &overrides)?;
    let s = &loaded.settings;
    // The scene's own settings were checked where they are written; what
    // can still be wrong is the part the flags ask for.
    let settings = Settings { crop: a.crop, samples: a.samples.clone(), ..s.clone() };
    settings.check().map_err(|e| anyhow::anyhow!("{e}: check --samples and --crop (--spp sets the total)"))?;
    let target = settings.samples();
    let meta = Meta {
        scene: checkpoint::relative_scene(&checkpoint::path_for(&out), scene_path),
        files: loaded.files.clone(),
        settings: s.identity().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
        settings_hash: checkpoint::settings_hash(s),
        overrides,
        target,
        pass_spp: a.pass_spp.unwrap_or(0),
        tonemap: a.output.tonemap,
        exposure: a.output.exposure,
    };
    render_film(&loaded.scene, settings, meta, None, &out, a)
}

fn resume(a: &RenderArgs, ckpt_path: &Path) -> Result<()> {
    let o = &a.output.overrides;
    let any_override = o.width.is_some()
        || o.height.is_some()
        || o.spp.is_some()
        || o.max_depth.is_some()
        || o.integrator.is_some()
        || o.seed.is_some();
    ensure!(
        !any_override,
        "--resume takes every setting from the checkpoint: leave out --width, --spp, --seed and the like"
    );
    let ck = checkpoint::read(ckpt_path)?;
    let out = match &a.output.output {
        Some(p) => p.clone(),
        None => {
            let name = ckpt_path.to_string_lossy();
            let stem = name.strip_suffix(".ckpt").with_context(|| {
                format!("checkpoint '{}' does not end in .ckpt: name the output with -o", ckpt_path.display())
            })?;
            PathBuf::from(stem)
        }
    };
    Format::from_path(&out)?;
    let scene = checkpoint::scene_path(ckpt_path, &ck.meta);
    ensure!(
        scene.is_file(),
        "cannot find the scene file '{}' that checkpoint '{}' was made from",
        scene.display(),
        ckpt_path.display()
    );
    let loaded = load(&scene, &ck.meta.overrides)?;
    if let Some(diff) = ck.meta.scene_difference(&loaded.files) {
        anyhow::bail!(
            "the scene '{}' has changed since checkpoint '{}' was written ({diff}): resuming would mix two scenes; \
             render it afresh",
            scene.display(),
            ckpt_path.display()
        );
    }
    ensure!(
        checkpoint::settings_hash(&loaded.settings) == ck.meta.settings_hash,
        "the settings of '{}' are not those checkpoint '{}' was made with",
        scene.display(),
        ckpt_path.display()
    );
    let Checkpoint { mut meta, film } = ck;
    meta.pass_spp = a.pass_spp.unwrap_or(meta.pass_spp);
    let settings = Settings { crop: Some(film.crop), samples: Some(meta.target.clone()), ..loaded.settings.clone() };
    render_film(&loaded.scene, settings, meta, Some(film), &out, a)
}

/// What `prism render` does between passes: watch for signals, and write the
/// image and checkpoint when a periodic save is due.
struct RenderPasses<'a> {
    save: &'a dyn Fn(&Film) -> Result<()>,
    wrote_ckpt: bool,
    write_error: Option<anyhow::Error>,
    interrupted: bool,
}

impl Observer for RenderPasses<'_> {
    fn pass(&mut self, _: &PassReport) -> Flow {
        if signals::received() {
            self.interrupted = true;
            return Flow::Stop;
        }
        Flow::Continue
    }

    fn save(&mut self, film: &Film) -> Flow {
        match (self.save)(film) {
            Ok(()) => {
                self.wrote_ckpt = true;
                Flow::Continue
            }
            Err(e) => {
                self.write_error = Some(e);
                Flow::Stop
            }
        }
    }
}

/// Renders the rest of `settings`' samples (into `film` when resuming) and
/// writes the results.
fn render_film(
    scene: &Scene,
    settings: Settings,
    meta: Meta,
    film: Option<Film>,
    out: &Path,
    a: &RenderArgs,
) -> Result<()> {
    image_file::check_writable(out)?;
    let ckpt = checkpoint::path_for(out);
    atomic::remove_stale_temps(out);
    atomic::remove_stale_temps(&ckpt);
    signals::catch();
    let quiet = a.output.quiet;
    let (map, exposure) = (meta.tonemap, meta.exposure);
    let save = |film: &Film| -> Result<()> {
        image_file::write_image_mapped(out, &film.image(), map, exposure)?;
        Ok(atomic::write_bytes_atomic(&ckpt, &checkpoint::encode(&meta, film))?)
    };
    let threads = Threads::new(a.output.threads as usize)?;
    let resumed = film.is_some();
    let session = match film {
        Some(f) => Session::resume(scene, settings, f, &threads),
        None => Session::new(scene, settings, &threads),
    };
    let passes = match meta.pass_spp {
        0 => Passes::Timed(Duration::from_secs(1)),
        n => Passes::Fixed(n),
    };
    let mut session = session
        .context("cannot render")?
        .passes(passes)
        .time_limit(a.time_limit.map(Duration::from_secs_f64))
        .save_every(a.write_every.map(Duration::from_secs_f64));
    let first = session.film().samples.end;
    let mut observer = RenderPasses { save: &save, wrote_ckpt: false, write_error: None, interrupted: false };
    let outcome = progress::run(&mut session, &mut observer, quiet)?;
    if let Some(e) = observer.write_error {
        return Err(e);
    }
    let stats = outcome.stats;
    let film = session.film();
    let part = session.settings().is_part();
    let (done, total) = (film.samples.end - meta.target.start, meta.target.len());
    if outcome.finish != Finish::Complete {
        save(film)?;
        if !quiet {
            let mut err = std::io::stderr().lock();
            let (w, h) = (film.crop.width(), film.crop.height());
            let _ = writeln!(err, "{}", stats_line(w, h, film.samples.end - first, &stats));
            note_nonfinite(&mut err, film.nonfinite);
        }
        let how = format!(
            "after {done} of {total} samples per pixel; wrote {} and {}\nresume with: prism render --resume {}",
            out.display(),
            ckpt.display(),
            ckpt.display()
        );
        if outcome.finish != Finish::TimeLimit || observer.interrupted || signals::received() {
            return Err(Interrupted(format!("interrupted {how}")).into());
        }
        if !quiet {
            let _ = writeln!(std::io::stderr(), "time limit reached {how}");
        }
        return Ok(());
    }
    image_file::write_image_mapped(out, &film.image(), map, exposure)?;
    if part {
        // The record `prism merge` reads.
        atomic::write_bytes_atomic(&ckpt, &checkpoint::encode(&meta, film))?;
    } else if resumed || observer.wrote_ckpt {
        // Nothing left to resume.
        let _ = std::fs::remove_file(&ckpt);
    }
    if !quiet {
        let mut err = std::io::stderr().lock();
        let _ =
            writeln!(err, "{}", stats_line(film.crop.width(), film.crop.height(), film.samples.end - first, &stats));
        note_nonfinite(&mut err, film.nonfinite);
        if part {
            let _ = writeln!(err, "wrote {} and {}", out.display(), ckpt.display());
        } else {
            let _ = writeln!(err, "wrote {}", out.display());
        }
    }
    Ok(())
}

/// The scene file's stem with `.png`, in the current directory.
pub(super) fn default_output(scene: &Path) -> Result<PathBuf> {
    let stem = scene.file_stem().with_context(|| format!("'{}' is not a scene file name", scene.display()))?;
    let mut name = stem.to_os_string();
    name.push(".png");
    Ok(PathBuf::from(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_output_is_the_stem_in_the_current_directory() {
        assert_eq!(default_output(Path::new("scenes/a.b.toml")).unwrap(), PathBuf::from("a.b.png"));
        assert!(default_output(Path::new("..")).is_err());
    }
}
