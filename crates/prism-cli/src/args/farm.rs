//! `prism farm`: one render split over a Slurm job array (or a Ray cluster,
//! through the Python package), merged to the bits of one render.

use super::OutputArgs;
use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;

/// `prism farm`.
#[derive(Debug, Args)]
pub struct FarmArgs {
    /// Which farm command.
    #[command(subcommand)]
    pub command: FarmCommand,
}

pub(crate) const SLURM_HELP: &str = "\
Writes the work folder OUT.farm beside OUT (manifest.toml, part.sh, merge.sh,
logs/, parts/, state/) and submits part.sh as a job array of N tasks
(--requeue: a preempted task resumes from its checkpoint) and merge.sh as a job
that runs after every task succeeded (--dependency=afterok). Every prism render
flag (--width, --spp, --seed, -D, ...) passes to the parts. docs/farm.md has the
details.

Examples:
  prism farm slurm scenes/cornell.toml -o cornell.exr --parts 8 --dry-run
  prism farm slurm scene.toml -o out.exr --parts 64 --by tiles --sbatch-arg=--partition=render
  prism farm status out.exr.farm
  prism farm resume out.exr.farm";

/// The farm commands.
#[derive(Debug, Subcommand)]
pub enum FarmCommand {
    /// Render a scene as a Slurm job array of N parts and a merge job.
    #[command(after_help = SLURM_HELP)]
    Slurm(SlurmArgs),
    /// Which parts of a farm render are done, partial, running, failed or missing.
    Status(FarmStatusArgs),
    /// Resubmit the parts of a farm render that are not done, and a merge after them.
    Resume(FarmResumeArgs),
    /// Render a scene on a Ray cluster, through the Python package (`python3 -m prism.farm ray`).
    Ray(RayArgs),
    /// One part of a farm render: what each array task runs.
    #[command(hide = true)]
    Part(FarmPartArgs),
}

/// How a render is split into parts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SplitBy {
    /// N ranges of the samples of every pixel.
    Samples,
    /// N bands of rows of the image.
    Tiles,
    /// Bands of rows times ranges of samples, N parts in all.
    Both,
}

impl SplitBy {
    /// The flag's spelling.
    pub fn name(self) -> &'static str {
        match self {
            SplitBy::Samples => "samples",
            SplitBy::Tiles => "tiles",
            SplitBy::Both => "both",
        }
    }
}

/// `prism farm slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// The scene file (as `prism render` takes it).
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// How many parts (array tasks).
    #[arg(long, value_name = "N")]
    pub parts: u32,
    /// Split by sample ranges, image bands or both.
    #[arg(long, value_name = "HOW", value_enum, default_value_t = SplitBy::Samples)]
    pub by: SplitBy,
    /// An option for both sbatch calls (`--sbatch-arg=--partition=render`); may be repeated.
    #[arg(long, value_name = "ARG", allow_hyphen_values = true)]
    pub sbatch_arg: Vec<String>,
    /// Each part writes its image and checkpoint after the first pass ending
    /// SECONDS after the last write (0: after every pass).
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0, value_parser = super::parse_seconds)]
    pub write_every: f64,
    /// Samples per pass of each part (see `prism render --help`).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub pass_spp: Option<u32>,
    /// Print the scripts and the sbatch commands; write and submit nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// The merged image (-o, required) and the render flags every part gets.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// `prism farm status`.
#[derive(Debug, Args)]
pub struct FarmStatusArgs {
    /// The work folder (OUT.farm).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `prism farm resume`.
#[derive(Debug, Args)]
pub struct FarmResumeArgs {
    /// The work folder (OUT.farm).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Print what would be submitted; submit nothing.
    #[arg(long)]
    pub dry_run: bool,
}

/// `prism farm part`.
#[derive(Debug, Args)]
pub struct FarmPartArgs {
    /// The work folder.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// The part's index (the array task id).
    #[arg(value_name = "INDEX")]
    pub index: u32,
}

/// `prism farm ray`: parsed here so that bad flags are reported at once, then
/// handed to `python3 -m prism.farm ray` in this order.
#[derive(Debug, Args)]
pub struct RayArgs {
    /// The scene file.
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// The merged image.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// How many parts (Ray tasks).
    #[arg(long, value_name = "N")]
    pub parts: u32,
    /// The Ray cluster: `auto`, `ray://HOST:PORT`, or none for a local one.
    #[arg(long, value_name = "A")]
    pub address: Option<String>,
    /// Split by sample ranges, image bands or both.
    #[arg(long, value_name = "HOW", value_enum)]
    pub by: Option<SplitBy>,
    /// Image width in pixels.
    #[arg(long, value_name = "W")]
    pub width: Option<u32>,
    /// Image height in pixels.
    #[arg(long, value_name = "H")]
    pub height: Option<u32>,
    /// Samples per pixel.
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
    /// Seed of every random number.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Maximum ray segments per path.
    #[arg(long, value_name = "D")]
    pub max_depth: Option<u32>,
    /// Integrator.
    #[arg(long, value_name = "I")]
    pub integrator: Option<String>,
    /// Tone curve of 8-bit outputs.
    #[arg(long, value_name = "MAP")]
    pub tonemap: Option<String>,
    /// Exposure of 8-bit outputs in stops.
    #[arg(long, value_name = "STOPS", allow_negative_numbers = true)]
    pub exposure: Option<String>,
    /// Print nothing but errors.
    #[arg(short, long)]
    pub quiet: bool,
}

impl RayArgs {
    /// The arguments after `-m prism.farm ray`, as they were given.
    pub fn to_argv(&self) -> Vec<String> {
        let mut v =
            vec![self.scene.to_string_lossy().into_owned(), "-o".into(), self.output.to_string_lossy().into_owned()];
        v.extend(["--parts".into(), self.parts.to_string()]);
        let mut opt = |flag: &str, value: Option<String>| {
            if let Some(x) = value {
                v.extend([flag.to_string(), x]);
            }
        };
        opt("--address", self.address.clone());
        opt("--by", self.by.map(|b| b.name().to_string()));
        opt("--width", self.width.map(|x| x.to_string()));
        opt("--height", self.height.map(|x| x.to_string()));
        opt("--spp", self.spp.map(|x| x.to_string()));
        opt("--seed", self.seed.map(|x| x.to_string()));
        opt("--max-depth", self.max_depth.map(|x| x.to_string()));
        opt("--integrator", self.integrator.clone());
        opt("--tonemap", self.tonemap.clone());
        opt("--exposure", self.exposure.clone());
        if self.quiet {
            v.push("-q".into());
        }
        v
    }
}

impl OutputArgs {
    /// The flags that give these settings again to `prism render` (all but
    /// `-o`), so that a farm part parses them as a render would.
    pub fn to_render_flags(&self) -> Vec<String> {
        let o = &self.overrides;
        let mut v: Vec<String> = Vec::new();
        let mut opt = |flag: &str, value: Option<String>| {
            if let Some(x) = value {
                v.extend([flag.to_string(), x]);
            }
        };
        opt("--width", o.width.map(|x| x.to_string()));
        opt("--height", o.height.map(|x| x.to_string()));
        opt("--spp", o.spp.map(|x| x.to_string()));
        opt("--max-depth", o.max_depth.map(|x| x.to_string()));
        opt("--integrator", o.integrator.clone());
        opt("--seed", o.seed.map(|x| x.to_string()));
        opt("--format", o.format.map(|f| f.name().to_string()));
        opt("--camera", o.camera.clone());
        for (name, value) in &o.define {
            v.extend(["-D".to_string(), format!("{name}={value}")]);
        }
        if o.lenient {
            v.push("--lenient".into());
        }
        if o.strict {
            v.push("--strict".into());
        }
        if self.threads != 0 {
            v.extend(["--threads".into(), self.threads.to_string()]);
        }
        if self.quiet {
            v.push("--quiet".into());
        }
        v.extend(["--tonemap".into(), prism::Named::name(self.tonemap).to_string()]);
        v.extend(["--exposure".into(), format!("{:?}", self.exposure)]);
        v
    }
}

#[cfg(test)]
mod tests {
    use crate::args::{Cli, Command};
    use clap::Parser;

    fn output_of(args: &[&str]) -> crate::args::OutputArgs {
        let cli = Cli::try_parse_from(["prism", "render", "s.toml"].iter().chain(args)).unwrap();
        let Some(Command::Render(r)) = cli.command else { panic!("not render") };
        r.output
    }

    #[test]
    fn render_flags_read_back_as_they_were_given() {
        let given = [
            "--width",
            "32",
            "--height",
            "18",
            "--spp",
            "8",
            "--max-depth",
            "3",
            "--integrator",
            "path",
            "--seed",
            "7",
            "--format",
            "mitsuba",
            "--camera",
            "file",
            "-D",
            "spp=4",
            "-D",
            "x=a b",
            "--lenient",
            "--strict",
            "--threads",
            "2",
            "-q",
            "--tonemap",
            "filmic",
            "--exposure",
            "-1.5",
        ];
        let a = output_of(&given);
        let flags = a.to_render_flags();
        let back = output_of(&flags.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(format!("{back:?}"), format!("{a:?}"));
        assert!(flags.windows(2).any(|w| w == ["-D", "x=a b"]), "{flags:?}");
        // Defaults give only the tone curve and exposure, which a part records for the merge.
        assert_eq!(output_of(&[]).to_render_flags(), ["--tonemap", "clamp", "--exposure", "0.0"]);
    }
}
