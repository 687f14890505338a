//! Correctness against an independent renderer: scene W of
//! `shared/bench/scenes.md` (`scenes/whitted.toml`) at its full size, 1280×720
//! with the exact 2×2 sample grid, against POV-Ray 3.7's render of the same
//! specification (`W_povray_ss2.exr`: 2560×1440, one ray per subpixel centre,
//! box-averaged 2×2).
//!
//! Both images are encoded to 8-bit sRGB exactly as `prism::image::srgb8` does
//! (clamp, transfer function, round) and compared value by value. The
//! reference lives outside this repository, in `../shared/bench/reference`;
//! where it is missing the test says so and passes.

use prism_io::read_image;
use prism_scene::Overrides;
use std::path::Path;
use std::time::Instant;

/// Largest allowed mean absolute difference, in 8-bit steps.
const MAX_MEAN: f64 = 1.0;

#[test]
fn whitted_matches_povray() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let reference = dir.join("../../../shared/bench/reference/W_povray_ss2.exr");
    if !reference.is_file() {
        eprintln!(
            "skipping whitted_matches_povray: the POV-Ray reference '{}' is not there \
             (it lives in the shared bench folder next to the repository)",
            reference.display()
        );
        return;
    }
    let expected = read_image(&reference).unwrap_or_else(|e| panic!("{e:#}"));

    let scene_path = dir.join("../../scenes/whitted.toml");
    let loaded = prism_scene::load_file(&scene_path, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let s = &loaded.settings;
    assert_eq!((s.width, s.height, s.spp), (1280, 720, 4), "scene W is 1280x720 at 4 spp");
    let start = Instant::now();
    let threads = prism::Threads::new(0).unwrap();
    let (image, _) = prism::render(&loaded.scene, s, &threads).expect("render");
    let time = start.elapsed();
    assert_eq!((expected.width, expected.height), (image.width, image.height), "reference size");

    let (ours, theirs) = (image.to_srgb8(), expected.to_srgb8());
    let diffs: Vec<u32> = ours.iter().zip(&theirs).map(|(&a, &b)| u32::from(a.abs_diff(b))).collect();
    let mean = diffs.iter().map(|&d| f64::from(d)).sum::<f64>() / diffs.len() as f64;
    let max = diffs.iter().copied().max().unwrap_or(0);
    let over2 = diffs.iter().filter(|&&d| d > 2).count();
    eprintln!(
        "whitted vs POV-Ray: mean |Δ| {mean:.4}/255, max {max}/255, {over2} of {} values differ by more than 2/255 \
         (render {:.2} s)",
        diffs.len(),
        time.as_secs_f64()
    );
    // The pixels that differ most, to look at when the numbers move.
    let mut worst: Vec<usize> = (0..diffs.len()).filter(|&i| diffs[i] > 2).collect();
    worst.sort_by_key(|&i| std::cmp::Reverse(diffs[i]));
    for &i in worst.iter().take(8) {
        let (p, c) = (i / 3, i % 3);
        let (x, y) = (p as u32 % image.width, p as u32 / image.width);
        let rgb = |v: &[u8]| [v[3 * p], v[3 * p + 1], v[3 * p + 2]];
        eprintln!("  pixel ({x}, {y}) channel {c}: prism {:?}, POV-Ray {:?}", rgb(&ours), rgb(&theirs));
    }
    assert!(mean <= MAX_MEAN, "mean absolute difference {mean:.4}/255 exceeds {MAX_MEAN}/255");
}
