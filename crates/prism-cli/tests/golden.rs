//! Golden images: every showcase scene rendered small and compared with a
//! committed PNG in `tests/golden/<name>.png`.
//!
//! Each scene is loaded with its own seed and sampling, resized to 128 pixels
//! wide (height keeping the aspect ratio) and its samples per pixel capped at
//! 4, then rendered with `prism::render` on 2 threads.
//!
//! **The metric.** Both images are 8-bit sRGB. Each pixel is decoded to linear
//! RGB, converted to CIE XYZ (sRGB primaries, D65 white) and then to CIE
//! L\*a\*b\*; the difference of a pixel is the CIE 1976 colour difference ΔE\*ab,
//! the Euclidean distance in L\*a\*b\* (ΔE ≈ 2.3 is a just noticeable
//! difference; one 8-bit step of mid grey is ΔE ≈ 0.4). A comparison fails when
//!
//! - the mean ΔE over the image exceeds [`MAX_MEAN_DELTA_E`] (0.1: a change of
//!   tone or colour over a large area, even one too small to see), or
//! - more than [`MAX_NOTICEABLE_FRACTION`] (0.5 %) of the pixels differ by a
//!   noticeable ΔE above [`NOTICEABLE_DELTA_E`] (2.3: a local change, such as a
//!   recoloured object, a moved edge, a missing shadow, highlight or reflection).
//!
//! A few pixels may change by any amount: the last-bit float differences of
//! another compiler, CPU or an equivalent reordering of the arithmetic can flip
//! a silhouette sample, and refraction magnifies them. Calibration (run
//! `perturbation_report`): moving the camera by 1e-5 changes at most 0.25 % of
//! the pixels noticeably (meshes) and the mean by at most 0.015, 2× and 6×
//! under the limits, while a 5 % change of the whitted floor's `kd` (mean ΔE
//! 0.59) or a 10 % change of one object's colour in meshes (1.7 % of pixels
//! over 2.3) fails. The brief's first guess, mean ΔE 1.0 or 0.5 % of pixels over
//! ΔE 10, let a 30 % change of the showcase's red sphere and a 13 % change of
//! the Cornell box's red wall pass.
//!
//! **On failure** the actual image, the golden one and a difference image are
//! written to `target/golden-failures/<name>-{actual,expected,diff}.png` (the
//! panic message gives the full paths). In the difference image black is
//! unchanged, grey rises to white at ΔE = [`NOTICEABLE_DELTA_E`], and pixels over
//! that are red.
//!
//! **Regenerating on purpose**: after a change that is meant to alter the
//! images, look at the failure images, then run
//!
//! ```text
//! PRISM_BLESS=1 cargo test -p prism-cli --test golden
//! ```
//!
//! which writes every golden image anew (the tests still check determinism),
//! and commit the PNGs with the change that explains them.
//!
//! Every test also renders its scene a second time on 1 thread and requires
//! the two renders to be bit-identical: the images are deterministic, which
//! is what makes a golden image meaningful.

use prism::{Image, Threads};
use prism_io::write_image;
use prism_scene::Loaded;
use prism_scene::Overrides;
use std::fs;
use std::path::{Path, PathBuf};

/// Width of the golden images in pixels.
const WIDTH: u32 = 128;
/// The most samples per pixel a golden render takes.
const MAX_SPP: u32 = 4;
/// Threads of the golden render.
const THREADS: usize = 2;

/// Largest allowed mean ΔE\*ab over the image.
const MAX_MEAN_DELTA_E: f64 = 0.1;
/// ΔE\*ab above which a pixel's difference is noticeable (one JND).
const NOTICEABLE_DELTA_E: f64 = 2.3;
/// Largest allowed fraction of noticeably different pixels (0.5 %).
const MAX_NOTICEABLE_FRACTION: f64 = 0.005;

/// Where a scene comes from.
enum Source {
    /// A file under the workspace's `scenes/`.
    File(&'static str),
    /// The built-in showcase of `prism showcase`.
    Showcase,
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(format!("{name}.png"))
}

/// `target/golden-failures`, wherever the target directory is.
fn failure_dir() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent().unwrap_or(tmp).join("golden-failures")
}

fn blessing() -> bool {
    std::env::var_os("PRISM_BLESS").is_some_and(|v| !v.is_empty() && v != "0")
}

/// The scene's TOML text, its name in messages and its folder (for textures).
fn scene_text(source: &Source) -> (String, String, PathBuf) {
    match source {
        Source::File(file) => {
            let path = workspace().join("scenes").join(file);
            let text = fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read '{}': {e}", path.display()));
            (text, path.display().to_string(), workspace().join("scenes"))
        }
        Source::Showcase => {
            (prism_cli::commands::showcase::SHOWCASE.to_string(), "showcase.toml".into(), PathBuf::from("."))
        }
    }
}

/// The scene at golden size: 128 wide, its aspect ratio, at most 4 spp, with
/// `edit` applied to its text first.
fn small_scene(source: &Source, edit: impl Fn(String) -> String) -> Loaded {
    let (text, file, dir) = scene_text(source);
    let text = edit(text);
    let load = |o: &Overrides| prism_scene::load_str(&text, &file, &dir, o).unwrap_or_else(|e| panic!("{e}"));
    let full = load(&Overrides::default()).settings;
    let height = ((WIDTH as f64 * full.height as f64 / full.width as f64).round() as u32).max(1);
    load(&Overrides {
        width: Some(WIDTH),
        height: Some(height),
        spp: Some(full.spp.min(MAX_SPP)),
        ..Default::default()
    })
}

fn render(scene: &Loaded, threads: usize) -> Image {
    prism::render(&scene.scene, &scene.settings, &Threads::new(threads).unwrap()).expect("render").0
}

fn bits(image: &Image) -> Vec<u32> {
    image.pixels.iter().flat_map(|c| c.to_array()).map(f32::to_bits).collect()
}

/// ΔE\*ab (CIE 1976) between two 8-bit sRGB pixels.
fn delta_e(a: [u8; 3], b: [u8; 3]) -> f64 {
    f64::from(prism_io::compare::colour::delta_e(a, b))
}

/// How two same-sized 8-bit sRGB images differ.
struct Comparison {
    /// ΔE of every pixel, row-major.
    delta: Vec<f64>,
    mean: f64,
    max: f64,
    max_at: (u32, u32),
    noticeable: usize,
}

impl Comparison {
    fn new(width: u32, actual: &[u8], expected: &[u8]) -> Self {
        let px = |s: &[u8], i: usize| [s[3 * i], s[3 * i + 1], s[3 * i + 2]];
        let n = actual.len() / 3;
        let delta: Vec<f64> = (0..n).map(|i| delta_e(px(actual, i), px(expected, i))).collect();
        let (imax, max) =
            delta.iter().copied().enumerate().fold((0, 0.0), |m, (i, d)| if d > m.1 { (i, d) } else { m });
        Self {
            mean: delta.iter().sum::<f64>() / n.max(1) as f64,
            max,
            max_at: (imax as u32 % width, imax as u32 / width),
            noticeable: delta.iter().filter(|&&d| d > NOTICEABLE_DELTA_E).count(),
            delta,
        }
    }

    fn noticeable_fraction(&self) -> f64 {
        self.noticeable as f64 / self.delta.len().max(1) as f64
    }

    fn passes(&self) -> bool {
        self.mean <= MAX_MEAN_DELTA_E && self.noticeable_fraction() <= MAX_NOTICEABLE_FRACTION
    }

    fn describe(&self) -> String {
        format!(
            "mean ΔE {:.3} (limit {MAX_MEAN_DELTA_E}), {} of {} pixels ({:.2} %) over ΔE {NOTICEABLE_DELTA_E} \
             (limit {:.2} %), max ΔE {:.1} at ({}, {})",
            self.mean,
            self.noticeable,
            self.delta.len(),
            100.0 * self.noticeable_fraction(),
            100.0 * MAX_NOTICEABLE_FRACTION,
            self.max,
            self.max_at.0,
            self.max_at.1
        )
    }

    /// Black where equal, grey up to white at ΔE = NOTICEABLE_DELTA_E, red above.
    fn diff_image(&self) -> Vec<u8> {
        self.delta
            .iter()
            .flat_map(|&d| {
                if d > NOTICEABLE_DELTA_E {
                    [255, 0, 0]
                } else {
                    let v = (d / NOTICEABLE_DELTA_E * 255.0).round() as u8;
                    [v, v, v]
                }
            })
            .collect()
    }
}

fn save_rgb8(path: &Path, width: u32, height: u32, bytes: &[u8]) {
    image::save_buffer(path, bytes, width, height, image::ExtendedColorType::Rgb8)
        .unwrap_or_else(|e| panic!("cannot write '{}': {e}", path.display()));
}

/// Renders `source` small, checks determinism, and compares with (or, under
/// `PRISM_BLESS`, rewrites) the golden image `name`.
fn golden(name: &str, source: Source) {
    let scene = small_scene(&source, |t| t);
    let image = render(&scene, THREADS);
    let again = render(&scene, 1);
    assert!(bits(&image) == bits(&again), "{name}: a second render (1 thread) differs from the first (2 threads)");

    let golden = golden_path(name);
    if blessing() {
        fs::create_dir_all(golden.parent().unwrap()).unwrap();
        write_image(&golden, &image).unwrap_or_else(|e| panic!("{e:#}"));
        eprintln!("blessed {}", golden.display());
        return;
    }

    let fails = failure_dir();
    let file = |what: &str| fails.join(format!("{name}-{what}.png"));
    for what in ["actual", "expected", "diff"] {
        let _ = fs::remove_file(file(what));
    }
    let bless = "If the change is intended, regenerate with: PRISM_BLESS=1 cargo test -p prism-cli --test golden";
    let write_actual = || {
        fs::create_dir_all(&fails).unwrap();
        write_image(&file("actual"), &image).unwrap_or_else(|e| panic!("{e:#}"));
    };
    let expected = match image::open(&golden) {
        Ok(img) => img.to_rgb8(),
        Err(e) => {
            write_actual();
            panic!(
                "{name}: cannot read golden image '{}': {e}\nactual image: {}\n{bless}",
                golden.display(),
                file("actual").display()
            );
        }
    };
    if expected.dimensions() != (image.width, image.height) {
        write_actual();
        panic!(
            "{name}: golden image '{}' is {}x{}, the render is {}x{}\nactual image: {}\n{bless}",
            golden.display(),
            expected.width(),
            expected.height(),
            image.width,
            image.height,
            file("actual").display()
        );
    }
    let actual = image.to_srgb8();
    let cmp = Comparison::new(image.width, &actual, expected.as_raw());
    eprintln!("{name}: {}", cmp.describe());
    if !cmp.passes() {
        write_actual();
        save_rgb8(&file("expected"), image.width, image.height, expected.as_raw());
        save_rgb8(&file("diff"), image.width, image.height, &cmp.diff_image());
        panic!(
            "{name}: the render differs from the golden image '{}': {}\n\
             actual:     {}\nexpected:   {}\ndifference: {} (black = same, white = ΔE {NOTICEABLE_DELTA_E}, red = more)\n{bless}",
            golden.display(),
            cmp.describe(),
            file("actual").display(),
            file("expected").display(),
            file("diff").display()
        );
    }
}

#[test]
fn golden_whitted() {
    golden("whitted", Source::File("whitted.toml"));
}

#[test]
fn golden_cornell_phong() {
    golden("cornell-phong", Source::File("cornell-phong.toml"));
}

#[test]
fn golden_glass_and_mirrors() {
    golden("glass-and-mirrors", Source::File("glass-and-mirrors.toml"));
}

#[test]
fn golden_meshes() {
    golden("meshes", Source::File("meshes.toml"));
}

#[test]
fn golden_forest() {
    golden("forest", Source::File("forest.toml"));
}

#[test]
fn golden_robot() {
    golden("robot", Source::File("robot.toml"));
}

#[test]
fn golden_cornell() {
    golden("cornell", Source::File("cornell.toml"));
}

#[test]
fn golden_materials() {
    golden("materials", Source::File("materials.toml"));
}

#[test]
fn golden_showcase() {
    golden("showcase", Source::Showcase);
}

#[test]
fn the_comparison_passes_small_changes_and_fails_real_ones() {
    let (w, n) = (100u32, 100 * 100);
    let grey = vec![128u8; 3 * n];
    // One pixel in ten a step brighter (mean ΔE 0.04) passes...
    let step: Vec<u8> = grey.iter().enumerate().map(|(i, v)| if i / 3 % 10 == 0 { v + 1 } else { *v }).collect();
    assert!(Comparison::new(w, &step, &grey).passes());
    // ...every pixel a step brighter (mean ΔE 0.4) is a systematic change.
    let step: Vec<u8> = grey.iter().map(|v| v + 1).collect();
    assert!(!Comparison::new(w, &step, &grey).passes());
    // A few flipped silhouette pixels (0.1 %, mean ΔE 0.05) pass...
    let mut edge = grey.clone();
    edge[..3 * 10].fill(255);
    assert!(Comparison::new(w, &edge, &grey).passes());
    // ...a 1 % patch, even a faint one (ΔE ≈ 3), does not.
    let mut patch = grey.clone();
    patch[..3 * 100].chunks_mut(3).for_each(|p| p[0] += 6);
    let c = Comparison::new(w, &patch, &grey);
    assert!(!c.passes() && c.noticeable == 100 && c.max_at == (0, 0) && c.mean < 0.1, "{}", c.describe());
}

/// The golden image `name` as 8-bit sRGB.
fn golden_bytes(name: &str) -> Vec<u8> {
    image::open(golden_path(name)).unwrap_or_else(|e| panic!("golden '{name}': {e}")).to_rgb8().into_raw()
}

/// `text` with `from` replaced by `to` once; panics if `from` is not there.
fn replace(text: String, from: &str, to: &str) -> String {
    assert!(text.contains(from), "the scene no longer contains '{from}': update this test");
    text.replacen(from, to, 1)
}

/// `name`'s scene with `from` replaced by `to`, rendered and compared with
/// the golden image.
fn compare_edited(name: &str, source: &Source, from: &str, to: &str) -> Comparison {
    let scene = small_scene(source, |t| replace(t, from, to));
    let image = render(&scene, THREADS);
    Comparison::new(image.width, &image.to_srgb8(), &golden_bytes(name))
}

#[test]
fn changed_material_colours_fail_and_a_nudged_camera_passes() {
    // A 5 % darker floor over the whole image fails on the mean.
    let c = compare_edited("whitted", &Source::File("whitted.toml"), "kd = 0.8\nks = 0.0", "kd = 0.76\nks = 0.0");
    assert!(!c.passes() && c.mean > MAX_MEAN_DELTA_E, "{}", c.describe());
    // One object 10 % less blue fails on its noticeable pixels.
    let c = compare_edited("meshes", &Source::File("meshes.toml"), "[0.2, 0.35, 0.9]", "[0.2, 0.35, 0.8]");
    assert!(!c.passes() && c.noticeable_fraction() > MAX_NOTICEABLE_FRACTION, "{}", c.describe());
    // A camera moved by 1e-5 flips some edge samples, and passes.
    let c = compare_edited("meshes", &Source::File("meshes.toml"), "eye = [0, 2.6, 5.2]", "eye = [0, 2.60001, 5.2]");
    assert!(c.passes() && c.max > 0.0, "{}", c.describe());
}

/// Prints how far the comparison moves under small edits of the scenes: the
/// data the thresholds were chosen from.
#[test]
#[ignore = "an experiment that prints numbers; run with --ignored --nocapture"]
fn perturbation_report() {
    let w = || Source::File("whitted.toml");
    let c = || Source::File("cornell-phong.toml");
    let g = || Source::File("glass-and-mirrors.toml");
    let m = || Source::File("meshes.toml");
    let s = || Source::Showcase;
    let cases = [
        // Changes the test must tolerate: the camera nudged (edge samples flip).
        ("whitted", w(), "eye = [0, 2, 8]", "eye = [0, 2.00001, 8]"),
        ("whitted", w(), "eye = [0, 2, 8]", "eye = [0, 2.0001, 8]"),
        ("cornell-phong", c(), "eye = [0, 1, 3.4]", "eye = [0, 1.00001, 3.4]"),
        ("cornell-phong", c(), "eye = [0, 1, 3.4]", "eye = [0, 1.0001, 3.4]"),
        ("glass-and-mirrors", g(), "eye = [0, 3.2, 7.5]", "eye = [0, 3.20001, 7.5]"),
        ("meshes", m(), "eye = [0, 2.6, 5.2]", "eye = [0, 2.60001, 5.2]"),
        ("showcase", s(), "eye = [0, 2.2, 9]", "eye = [0, 2.20001, 9]"),
        ("showcase", s(), "eye = [0, 2.2, 9]", "eye = [0, 2.2001, 9]"),
        // Changes it should catch.
        ("whitted", w(), "eye = [0, 2, 8]", "eye = [0, 2.01, 8]"),
        ("whitted", w(), "kd = 0.8\nks = 0.0", "kd = 0.78\nks = 0.0"),
        ("whitted", w(), "kd = 0.8\nks = 0.0", "kd = 0.76\nks = 0.0"),
        ("whitted", w(), "kd = 0.8\nks = 0.0", "kd = 0.72\nks = 0.0"),
        ("whitted", w(), "kr = 0.9", "kr = 0.8"),
        ("whitted", w(), "ior = 1.5", "ior = 1.45"),
        ("cornell-phong", c(), "[0.75, 0.12, 0.1]", "[0.72, 0.12, 0.1]"),
        ("cornell-phong", c(), "[0.75, 0.12, 0.1]", "[0.70, 0.12, 0.1]"),
        ("cornell-phong", c(), "[0.75, 0.12, 0.1]", "[0.65, 0.12, 0.1]"),
        ("cornell-phong", c(), "[0.9, 0.85, 0.6]", "[0.85, 0.85, 0.6]"),
        ("cornell-phong", c(), "seed = 7", "seed = 8"),
        ("glass-and-mirrors", g(), "[1.0, 0.8, 0.4]", "[1.0, 0.75, 0.4]"),
        ("glass-and-mirrors", g(), "[1.0, 0.8, 0.4]", "[1.0, 0.7, 0.4]"),
        ("glass-and-mirrors", g(), "seed = 3", "seed = 4"),
        ("meshes", m(), "[0.2, 0.35, 0.9]", "[0.2, 0.35, 0.8]"),
        ("meshes", m(), "[0.2, 0.35, 0.9]", "[0.2, 0.45, 0.9]"),
        ("meshes", m(), "seed = 11", "seed = 12"),
        ("showcase", s(), "[0.85, 0.12, 0.1]", "[0.80, 0.12, 0.1]"),
        ("showcase", s(), "[0.85, 0.12, 0.1]", "[0.75, 0.12, 0.1]"),
        ("showcase", s(), "[0.85, 0.12, 0.1]", "[0.60, 0.12, 0.1]"),
    ];
    for (name, source, from, to) in &cases {
        let c = compare_edited(name, source, from, to);
        let over = |t: f64| c.delta.iter().filter(|&&d| d > t).count();
        println!(
            "{} {name}: '{}' -> '{}': {}; pixels over ΔE 1, 5, 10: {}, {}, {}",
            if c.passes() { "pass" } else { "FAIL" },
            from.replace('\n', " "),
            to.replace('\n', " "),
            c.describe(),
            over(1.0),
            over(5.0),
            over(10.0)
        );
    }
}
