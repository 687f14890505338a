//! `prism farm part DIR K`: what array task K runs. A part whose checkpoint is
//! complete is done; a partial one is resumed (`prism render --resume`); else
//! the part is rendered afresh with its `--samples`/`--crop`. Its start and its
//! exit status are written to `state/` so that `prism farm status` knows.

use super::manifest::{self, Manifest, Part};
use crate::args::farm::FarmPartArgs;
use crate::args::{OutputArgs, RenderArgs};
use crate::signals;
use anyhow::{Context, Result, bail};
use clap::Parser;
use prism_io::checkpoint;
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

/// The render flags of the manifest, read as `prism render` reads them.
#[derive(Debug, Parser)]
#[command(name = "prism farm part")]
struct Flags {
    #[command(flatten)]
    output: OutputArgs,
}

/// `prism farm part`.
pub(super) fn run(a: &FarmPartArgs) -> Result<()> {
    // At once: a SIGTERM from Slurm while the scene loads still stops after a pass.
    signals::catch();
    let m = Manifest::read(&a.dir)?;
    let Some(part) = m.parts.get(a.index as usize) else {
        bail!("there is no part {} in '{}': it has parts 0 to {}", a.index, a.dir.display(), m.parts.len() - 1);
    };
    for sub in ["parts", "state"] {
        std::fs::create_dir_all(a.dir.join(sub))
            .with_context(|| format!("cannot make '{}'", a.dir.join(sub).display()))?;
    }
    let exit = manifest::state_file(&a.dir, part.index, "exit");
    let _ = std::fs::remove_file(&exit);
    write_state(&manifest::state_file(&a.dir, part.index, "started"), &started_record())?;
    let result = render_part(&m, &a.dir, part);
    let code = match &result {
        Ok(()) => 0,
        Err(e) => super::super::exit_code(e),
    };
    write_state(&exit, &format!("code {code}\ntime {}\n", now()))?;
    result
}

fn render_part(m: &Manifest, dir: &Path, part: &Part) -> Result<()> {
    let flags = Flags::try_parse_from(std::iter::once("prism farm part".to_string()).chain(m.flags.iter().cloned()))
        .map_err(|e| {
            anyhow::anyhow!("the render flags in '{}' do not parse: {e}", dir.join(manifest::MANIFEST).display())
        })?;
    let mut output = flags.output;
    let image = manifest::part_image(dir, part.index);
    output.output = Some(image.clone());
    if output.threads == 0 {
        // The CPUs Slurm gave this task, not every core of a shared node.
        if let Some(n) = std::env::var("SLURM_CPUS_ON_NODE").ok().and_then(|s| s.trim().parse().ok()) {
            output.threads = n;
        }
    }
    let ckpt = checkpoint::path_for(&image);
    let mut resume = None;
    if ckpt.is_file() {
        match checkpoint::read(&ckpt) {
            Ok(c) if c.meta.target != (part.samples[0]..part.samples[1]) || c.film.crop != part.crop() => bail!(
                "'{}' is not a checkpoint of part {} ({}): remove it to render the part afresh",
                ckpt.display(),
                part.index,
                part.describe()
            ),
            Ok(c) if c.is_complete() => {
                eprintln!("part {} is done ({}): nothing to render", part.index, ckpt.display());
                return Ok(());
            }
            Ok(c) => {
                eprintln!(
                    "part {}: resuming {} at {} of samples {}..{}",
                    part.index,
                    ckpt.display(),
                    c.film.samples.end,
                    part.samples[0],
                    part.samples[1]
                );
                resume = Some(ckpt.clone());
            }
            Err(e) => eprintln!("warning: part {}: {e}; rendering it afresh", part.index),
        }
    }
    let (samples, crop) = if resume.is_some() {
        // Settings, tone curve and exposure come from the checkpoint.
        output.overrides = Default::default();
        (None, None)
    } else {
        let whole = part.samples == [0, m.spp];
        let full = part.crop == [0, 0, m.width, m.height];
        ((!whole).then(|| part.samples[0]..part.samples[1]), (!full).then(|| part.crop()))
    };
    let args = RenderArgs {
        scene: if resume.is_some() { None } else { Some(m.scene.clone()) },
        resume,
        samples,
        crop,
        time_limit: None,
        write_every: Some(m.write_every),
        pass_spp: m.pass_spp,
        view: false,
        port: 0,
        output,
    };
    super::super::render::run(&args)
}

/// `host H`, `pid P`, Slurm's job and task ids, `time T` (Unix seconds).
fn started_record() -> String {
    let env = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
    let host = env("SLURMD_NODENAME").or_else(|| env("HOSTNAME")).or_else(hostname).unwrap_or_else(|| "?".into());
    let mut s = format!("host {host}\npid {}\n", std::process::id());
    if let Some(j) = env("SLURM_ARRAY_JOB_ID").or_else(|| env("SLURM_JOB_ID")) {
        s += &format!("job {j}\n");
    }
    if let Some(t) = env("SLURM_ARRAY_TASK_ID") {
        s += &format!("task {t}\n");
    }
    if let Some(r) = env("SLURM_RESTART_COUNT") {
        s += &format!("restarts {r}\n");
    }
    s + &format!("time {}\n", now())
}

fn hostname() -> Option<String> {
    std::fs::read_to_string("/proc/sys/kernel/hostname").ok().map(|s| s.trim().to_string())
}

fn now() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs())
}

fn write_state(path: &Path, text: &str) -> Result<()> {
    Ok(prism_io::atomic::write_bytes_atomic(path, text.as_bytes())?)
}
