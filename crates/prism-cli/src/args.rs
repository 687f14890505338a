//! The command line, declared with clap's derive API.

use clap::{Args, Parser, Subcommand};
use prism::{Named, ToneMap};
use std::path::PathBuf;

pub mod farm;

/// The examples of `prism --help`, also under `prism render --help`.
macro_rules! examples {
    () => {
        "\
Examples:
  prism                                  render the built-in showcase to prism.png
  prism render scenes/whitted.toml       render to whitted.png in this directory
  prism render scene.toml -o out.exr --spp 16 --width 320 --height 180
  prism render model.glb                 a model file alone, framed like a model viewer
  prism check scene.toml --stats         validate a scene without rendering
  prism explain scene.toml --pixel 320,180
                                         print the ray tree of one pixel
  prism render scene.toml --tonemap filmic --exposure 1
                                         one stop brighter, ACES filmic curve
  prism compare ref.exr test.exr --diff flip.png
                                         RMSE, relMSE, MAE, FLIP; a FLIP image

Output formats follow the file extension: .png and .ppm (8-bit sRGB,
after --exposure and --tonemap), .exr and .pfm (linear 32-bit float,
written as rendered: they ignore --exposure and --tonemap)."
    };
}

const EXAMPLES: &str = examples!();

const COMPARE_HELP: &str = "\
Metrics, for B against the reference A, over all channel values in linear RGB
(8-bit files are decoded from sRGB first):
  rmse         sqrt(mean (a-b)^2)
  relmse       mean (a-b)^2 / (a^2 + 0.01), a the reference channel value
  relmse_pbrt  pbrt-v4's MRSE: mean (a-b)^2 / (a + 0.01)^2
  mae          mean |a-b|
  mean a, b    the mean of each channel (R G B) of each image, and b/a - 1
  flip         the mean of the LDR-FLIP error map (Andersson et al. 2020) at
               67 pixels per degree, 0 for identical images, about 1 at most;
               EXR and PFM inputs are clamped to [0, 1] and sRGB-encoded first
  hdr_flip     with --hdr: the mean of the HDR-FLIP map (Andersson et al.
               2021), the largest LDR-FLIP over an automatic range of
               exposures through an ACES curve, for values above 1

--diff writes the FLIP error map (HDR-FLIP's with --hdr) through the magma
colour map (black: no error, yellow-white: the largest). Images of different
sizes are refused.

Example:
  prism compare mitsuba.exr prism.exr --diff flip.png --json";

/// Prism, a recursive (Whitted) ray tracer.
#[derive(Debug, Parser)]
#[command(
    name = "prism",
    version,
    about = "Prism, a recursive (Whitted) ray tracer",
    long_about = "Prism, a recursive (Whitted) ray tracer.\n\n\
        Renders TOML scene files (see docs/scene-format.md) to PNG, PPM, EXR or PFM \
        images. Without a command it renders the built-in showcase scene to prism.png.",
    after_help = EXAMPLES
)]
pub struct Cli {
    /// What to do; the showcase render when absent.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene file to an image.
    #[command(after_help = RENDER_HELP)]
    Render(RenderArgs),
    /// Load and validate a scene and print what it contains, without rendering.
    Check(CheckArgs),
    /// Print the ray tree of one pixel, for learning how it got its colour.
    ///
    /// Every reflected, refracted and shadow ray of the pixel's camera ray:
    /// what it hit, the local colour, the colour it returns and why its branch
    /// stopped.
    Explain(ExplainArgs),
    /// Render the built-in showcase scene (what `prism` alone does).
    Showcase(ShowcaseArgs),
    /// Compare image B with the reference A: RMSE, relative MSE, MAE, channel
    /// means and the FLIP perceptual error.
    #[command(after_help = COMPARE_HELP)]
    Compare(CompareArgs),
    /// Merge parts rendered with `--samples` or `--crop` into one image.
    Merge(MergeArgs),
    /// Write a pbrt-v4, Mitsuba or TOML scene as the equivalent Prism TOML scene.
    ///
    /// Meshes and images are referenced by path (relative to OUT), never
    /// inlined; rendering OUT gives the same image as rendering IN, bit for bit.
    Convert(ConvertArgs),
    /// Benchmarks: `prism bench rays MESH` traces the RAYS.md ray set (compare with Embree).
    Bench(BenchArgs),
    /// Watch a render live in the browser, with the ray tree of any pixel.
    #[command(after_help = SERVE_HELP)]
    Serve(ServeArgs),
    /// One render over many machines: a Slurm job array, or Ray (docs/farm.md).
    Farm(farm::FarmArgs),
}

const SERVE_HELP: &str = "\
Serves a page on 127.0.0.1 only (--bind another address to be reached from
elsewhere, at your own risk: the page can pause, restart and save the render).
A taken port moves to the next free one; the address is printed. The page
shows the image refining pass by pass, a pixel's linear RGB on hover and its
ray tree on click; editing the scene file (or a file it includes) renders it
again. Ctrl-C stops as `prism render` does: the image and a checkpoint are
written (see docs/serve.md).

Example:
  prism serve scenes/whitted.toml --width 640 --height 360 --open";

/// `prism serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// The scene file: Prism TOML, pbrt-v4 (.pbrt, .pbrt.gz) or Mitsuba 3 XML (.xml).
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// The first port tried; a taken one moves to the next free port (0: any free port).
    #[arg(long, value_name = "P", default_value_t = 8421)]
    pub port: u16,
    /// The address to listen on; anything but a loopback address is warned of.
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1")]
    pub bind: std::net::IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    pub open: bool,
    /// The output image "save image" and Ctrl-C write, the settings and the display defaults.
    #[command(flatten)]
    pub output: OutputArgs,
}

const RENDER_HELP: &str = concat!(
    examples!(),
    "\n\n\
Renders go in passes of samples (--pass-spp). Ctrl-C (SIGINT) or SIGTERM
finishes the pass in progress, writes the image so far and a checkpoint
OUT.ckpt next to it, and exits with status 3; a second signal quits at once
(the files on disk stay whole). `prism render --resume OUT.ckpt` continues,
and its final image is bit-identical to an uninterrupted render.

--time-limit stops the same way when the time is up, but exits 0 (a budget
reached is not an error). --write-every writes the image and checkpoint so far
every so many seconds. Every file is written to a temporary file, fsynced and
renamed: a killed render leaves the previous good file or the new one.

Farms: --samples A..B renders only samples A to B-1 of every pixel and
--crop x0,y0,x1,y1 only that rectangle; such a part writes OUT (its own
image, black outside the crop) and OUT.ckpt, the record `prism merge` reads.
`prism merge PARTS... -o OUT` combines parts of one scene, seed and settings
into the image one full render gives, bit for bit.

More examples:
  prism render scene.toml -o out.exr --time-limit 600 --write-every 60
  prism render --resume out.exr.ckpt
  prism render scene.toml --samples 0..32 -o a.exr
  prism render scene.toml --samples 32..64 -o b.exr
  prism merge a.exr b.exr -o out.exr"
);

/// `prism render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file: Prism TOML, pbrt-v4 (.pbrt, .pbrt.gz) or Mitsuba 3 XML
    /// (.xml); or a model file (.gltf, .glb, .obj, .ply) to render alone,
    /// framed on a ground plane under a studio light.
    #[arg(value_name = "SCENE", required_unless_present = "resume")]
    pub scene: Option<PathBuf>,
    /// Continue the render a checkpoint holds (settings, output tone curve and
    /// exposure come from it; the output defaults to its name without .ckpt).
    #[arg(long, value_name = "CHECKPOINT", conflicts_with_all = ["scene", "samples", "crop"])]
    pub resume: Option<PathBuf>,
    /// Render only samples A to B-1 of every pixel (B at most --spp), as a
    /// part for `prism merge`.
    #[arg(long, value_name = "A..B", value_parser = prism_io::checkpoint::parse_range)]
    pub samples: Option<std::ops::Range<u32>>,
    /// Render only the pixels x0..x1-1 of rows y0..y1-1, as a part for `prism merge`.
    #[arg(long, value_name = "x0,y0,x1,y1", value_parser = prism_io::checkpoint::parse_crop)]
    pub crop: Option<prism::Crop>,
    /// Stop after the pass in progress once SECONDS have passed, writing the
    /// image and a checkpoint (exit status 0).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<f64>,
    /// Write the image and checkpoint so far after the first pass that ends
    /// SECONDS or more after the last write (0: after every pass).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub write_every: Option<f64>,
    /// Samples per pass: where a render can stop (it does not change the
    /// image). Default: a first pass of 1 sample, then powers of two sized
    /// from the measured speed to take about a second each.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub pass_spp: Option<u32>,
    /// Also show the render live in the browser, as `prism serve` shows it
    /// (on 127.0.0.1, at --port or the next free port); the command ends
    /// when every sample is in, writing the image (Ctrl-C stops it as it
    /// stops a render).
    #[arg(long, conflicts_with_all = ["resume", "samples", "crop", "time_limit", "write_every", "pass_spp"])]
    pub view: bool,
    /// The first port `--view` tries.
    #[arg(long, value_name = "P", default_value_t = 8421, requires = "view")]
    pub port: u16,
    /// How to render.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// `prism merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Parts: the OUT or OUT.ckpt of `prism render --samples/--crop` runs.
    #[arg(value_name = "PARTS", required = true)]
    pub parts: Vec<PathBuf>,
    /// The merged image; its extension picks the format.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Print nothing but errors.
    #[arg(short, long)]
    pub quiet: bool,
}

/// A finite, non-negative number of seconds.
pub fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{s}' is not a time: expected a number of seconds, like 90 or 0.5")),
    }
}

/// `prism showcase`.
#[derive(Debug, Args)]
pub struct ShowcaseArgs {
    /// How to render.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Where and how to render.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Output image; its extension picks the format (.png, .ppm, .exr, .pfm).
    /// Default: the scene file's name with .png, in the current directory.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Settings that replace the scene file's.
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// Render threads; 0 uses every core.
    #[arg(short = 't', long, value_name = "T", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=4096))]
    pub threads: u32,
    /// Print nothing but errors: no progress bar, no statistics.
    #[arg(short, long)]
    pub quiet: bool,
    /// Tone curve of 8-bit outputs (.png, .ppm): clamp (values above 1
    /// saturate), reinhard (x / (1 + x)) or filmic (the ACES fit of Narkowicz
    /// 2015). EXR and PFM stay linear and ignore it.
    #[arg(long, value_name = "MAP", default_value = "clamp", value_parser = named::<ToneMap>)]
    pub tonemap: ToneMap,
    /// Exposure of 8-bit outputs in stops: linear values are multiplied by
    /// 2^STOPS before the tone curve. EXR and PFM ignore it.
    #[arg(long, value_name = "STOPS", default_value_t = 0.0, allow_negative_numbers = true,
          value_parser = parse_stops)]
    pub exposure: f32,
}

impl OutputArgs {
    /// No output file chosen, default settings: what `prism` alone uses.
    pub fn defaults() -> Self {
        Self {
            output: None,
            overrides: OverrideArgs::default(),
            threads: 0,
            quiet: false,
            tonemap: ToneMap::Clamp,
            exposure: 0.0,
        }
    }
}

/// A value of a [`Named`] set by its one spelling (`--tonemap filmic`).
pub fn named<T: Named>(s: &str) -> Result<T, String> {
    T::from_name(s).map_err(|e| e.to_string())
}

/// A finite exposure in stops, within ±64.
pub fn parse_stops(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v.abs() <= 64.0 => Ok(v),
        _ => Err(format!("'{s}' is not an exposure: expected a number of stops between -64 and 64, like 1.5")),
    }
}

/// `prism compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The reference image (.png, .ppm, .exr or .pfm).
    #[arg(value_name = "A")]
    pub reference: PathBuf,
    /// The image to compare with it.
    #[arg(value_name = "B")]
    pub test: PathBuf,
    /// Also write the FLIP error map, in the magma colour map, to OUT.
    #[arg(long, value_name = "OUT")]
    pub diff: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also compute HDR-FLIP (for linear EXR or PFM images); --diff then
    /// shows its map.
    #[arg(long)]
    pub hdr: bool,
}

/// Render settings given on the command line; each replaces the scene's.
#[derive(Clone, Debug, Default, Args)]
pub struct OverrideArgs {
    /// Image width in pixels.
    #[arg(long, value_name = "W")]
    pub width: Option<u32>,
    /// Image height in pixels.
    #[arg(long, value_name = "H")]
    pub height: Option<u32>,
    /// Samples per pixel.
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
    /// Maximum ray segments per path (the camera ray is segment 1).
    #[arg(long, value_name = "D")]
    pub max_depth: Option<u32>,
    /// Integrator: raycast, whitted, path, debug-normal, debug-depth, debug-object or
    /// debug-albedo.
    #[arg(long, value_name = "I")]
    pub integrator: Option<String>,
    /// Seed of every random number.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Read the scene as this format (toml, pbrt, mitsuba) whatever its
    /// extension.
    #[arg(long, value_name = "F", value_parser = parse_format)]
    pub format: Option<prism_scene::Format>,
    /// Set a Mitsuba `<default>` parameter (`-D spp=64`); may be repeated.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    pub define: Vec<(String, String)>,
    /// Substitute the nearest supported thing for what a pbrt-v4 or Mitsuba
    /// scene asks and Prism does not render (one warning per kind), instead
    /// of refusing the scene.
    #[arg(long)]
    pub lenient: bool,
    /// Refuse a mesh file that its importer would repair with a warning (an
    /// OBJ `usemtl` of an undefined material, a missing MTL or texture file,
    /// an unknown PLY header line), with the warning's message.
    #[arg(long)]
    pub strict: bool,
    /// For a model file rendered alone (.gltf, .glb, .obj, .ply: no scene
    /// file), render through a camera the file places: `file` for the first,
    /// or one by its name or its node's name, instead of the fitted view.
    #[arg(long, value_name = "NAME")]
    pub camera: Option<String>,
}

fn parse_format(s: &str) -> Result<prism_scene::Format, String> {
    s.parse()
}

fn parse_define(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((name, value)) if !name.is_empty() => Ok((name.to_owned(), value.to_owned())),
        _ => Err(format!("expected NAME=VALUE, found `{s}`")),
    }
}

impl OverrideArgs {
    /// As the scene loader takes them.
    pub fn to_overrides(&self) -> prism_scene::Overrides {
        prism_scene::Overrides {
            width: self.width,
            height: self.height,
            spp: self.spp,
            max_depth: self.max_depth,
            integrator: self.integrator.clone(),
            seed: self.seed,
            format: self.format,
            defines: self.define.clone(),
            lenient: self.lenient,
            strict: self.strict,
            camera: self.camera.clone(),
        }
    }
}

/// `prism check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scene file: Prism TOML, pbrt-v4 (.pbrt, .pbrt.gz) or Mitsuba 3 XML (.xml).
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// Also print the render settings, shapes and lights by kind, and the load time.
    #[arg(long)]
    pub stats: bool,
    /// Settings that replace the scene file's (validated like the file's).
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// `prism convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The scene to convert: pbrt-v4 (.pbrt, .pbrt.gz), Mitsuba 3 XML (.xml) or Prism TOML.
    #[arg(value_name = "IN")]
    pub scene: PathBuf,
    /// The Prism TOML file to write.
    #[arg(short, long, value_name = "OUT.toml")]
    pub output: PathBuf,
    /// Settings that replace the scene file's; the converted file keeps them.
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// `prism explain`.
#[derive(Debug, Args)]
#[command(after_help = "\
The tree lists each ray indented by its depth: why it was spawned (primary,
reflected, refracted), its accumulated weight, what it hit, the shadow ray to
each light, the local (Phong) colour, its children, the colour it returns and
why its branch stopped. Pixel 0,0 is the top-left corner.

Example:
  prism explain scenes/whitted.toml --pixel 640,360 --max-depth 3")]
pub struct ExplainArgs {
    /// The scene file: Prism TOML, pbrt-v4 (.pbrt, .pbrt.gz) or Mitsuba 3 XML (.xml).
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// The pixel, as column,row from the top-left corner.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub pixel: (u32, u32),
    /// Follow sample N of the render instead of the ray through the pixel centre.
    #[arg(long, value_name = "N")]
    pub sample: Option<u32>,
    /// Settings that replace the scene file's.
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// `X,Y` with two non-negative integers.
pub fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not a pixel: expected X,Y with two whole numbers, like 320,180");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let x = x.trim().parse().map_err(|_| bad())?;
    let y = y.trim().parse().map_err(|_| bad())?;
    Ok((x, y))
}

/// `prism bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which benchmark.
    #[command(subcommand)]
    pub command: BenchCommand,
}

/// The benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Trace the RAYS.md ray set (primary, shadow and diffuse-bounce rays) through
    /// a mesh's BVH: checksums to compare with Embree's, and Mrays/s.
    #[command(after_help = RAYS_HELP)]
    Rays(RaysArgs),
    /// Time the front end alone on a scene file (TOML, pbrt-v4, Mitsuba):
    /// reading and parsing it and its includes into the scene description,
    /// without reading meshes or building; prints MB/s.
    Parse(ParseArgs),
}

/// `prism bench parse`.
#[derive(Debug, Args)]
pub struct ParseArgs {
    /// The scene file.
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// Timed runs (the best and the median are printed).
    #[arg(long, default_value_t = 5)]
    pub runs: u32,
    /// Settings that replace the scene file's (`-D`, `--format`, `--lenient`, ...).
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

const RAYS_HELP: &str = "\
For each category it prints rays, hits, sum_t, sum_prim, the FNV-1a hash of the
per-pixel results (RAYS.md section 6) and Mrays/s (best and median of the timed
passes, after one untimed warm-up pass). The mesh is OBJ or PLY.

Example:
  prism bench rays ../shared/data/dragon/dragon_vrip.ply --threads 2 --dump /tmp/prism-dump
  python3 ../shared/bench/rays/tools/compare_dumps.py \\
      /tmp/embree-dump/dragon_vrip.ply_medium /tmp/prism-dump/dragon_vrip.ply_prism";

/// `prism bench rays`.
#[derive(Debug, Args)]
pub struct RaysArgs {
    /// The mesh file (OBJ or PLY).
    #[arg(value_name = "MESH")]
    pub mesh: PathBuf,
    /// Tracing threads; 0 uses every core.
    #[arg(short = 't', long, value_name = "T", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=4096))]
    pub threads: u32,
    /// The image is N×N pixels; N a multiple of 16.
    #[arg(long, value_name = "N", default_value_t = 1024, value_parser = prism_bench::parse_size)]
    pub size: usize,
    /// Timed passes per category (after one untimed warm-up pass).
    #[arg(long, value_name = "R", default_value_t = 5,
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub reps: u32,
    /// Write the per-pixel results of RAYS.md section 7 to DIR, as
    /// `<mesh file name>_prism_{primary_prim.u32,primary_t.f32,...}`.
    #[arg(long, value_name = "DIR")]
    pub dump: Option<PathBuf>,
    /// With --dump, also write the rays (`_rays_{primary,shadow,bounce}.ray`, 8 f32 per pixel).
    #[arg(long, requires = "dump")]
    pub dump_rays: bool,
    /// One JSON object per category on standard output, one per line; the
    /// mesh and BVH lines go to standard error.
    #[arg(long)]
    pub json: bool,
}

impl RaysArgs {
    /// As the benchmark takes them.
    pub fn to_options(&self) -> prism_bench::RaysOptions {
        prism_bench::RaysOptions {
            mesh: self.mesh.clone(),
            threads: self.threads as usize,
            size: self.size,
            reps: self.reps as usize,
            dump: self.dump.clone(),
            dump_rays: self.dump_rays,
            json: self.json,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn pixels_parse_and_bad_ones_say_why() {
        assert_eq!(parse_pixel("3,4"), Ok((3, 4)));
        assert_eq!(parse_pixel(" 10 , 0 "), Ok((10, 0)));
        for bad in ["", "3", "3,", ",4", "-1,2", "1.5,2", "1,2,3", "a,b"] {
            let e = parse_pixel(bad).unwrap_err();
            assert!(e.contains("expected X,Y"), "{bad}: {e}");
        }
    }

    #[test]
    fn flags_become_overrides() {
        let cli =
            Cli::try_parse_from(["prism", "render", "s.toml", "--width", "32", "--spp", "2", "--seed", "7", "-q"])
                .unwrap();
        let Some(Command::Render(r)) = cli.command else { panic!("not render") };
        let o = r.output.overrides.to_overrides();
        assert_eq!((o.width, o.height, o.spp, o.seed), (Some(32), None, Some(2), Some(7)));
        assert!(r.output.quiet);
        assert_eq!(r.output.threads, 0);
        assert_eq!((r.output.tonemap, r.output.exposure), (ToneMap::Clamp, 0.0));
    }

    #[test]
    fn tone_map_flags_parse_and_bad_exposures_say_why() {
        let cli = Cli::try_parse_from(["prism", "showcase", "--tonemap", "reinhard", "--exposure", "-1.5"]).unwrap();
        let Some(Command::Showcase(s)) = cli.command else { panic!("not showcase") };
        assert_eq!((s.output.tonemap, s.output.exposure), (ToneMap::Reinhard, -1.5));
        for bad in ["inf", "NaN", "100", "x"] {
            assert!(parse_stops(bad).unwrap_err().contains("stops"), "{bad}");
        }
        let e = Cli::try_parse_from(["prism", "showcase", "--tonemap", "aces"]).unwrap_err().to_string();
        assert!(e.contains("unknown tone map `aces` (expected one of: clamp, reinhard, filmic)"), "{e}");
    }

    #[test]
    fn compare_takes_two_images_and_options() {
        let cli = Cli::try_parse_from(["prism", "compare", "a.exr", "b.png", "--diff", "d.png", "--json"]).unwrap();
        let Some(Command::Compare(c)) = cli.command else { panic!("not compare") };
        assert_eq!((c.reference, c.test), (PathBuf::from("a.exr"), PathBuf::from("b.png")));
        assert_eq!(c.diff, Some(PathBuf::from("d.png")));
        assert!(c.json);
        assert!(Cli::try_parse_from(["prism", "compare", "a.exr"]).is_err());
    }
}
