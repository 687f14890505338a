//! Correctness against Mitsuba 3: scene C of `shared/bench/scenes.md`
//! (`scenes/cornell.toml`, Mitsuba's Cornell box) path traced and compared
//! with Mitsuba's converged 4096-spp render (`C_reference_4096spp.exr`).
//!
//! The test renders at 16 spp instead of the scene's 64 to stay quick; it
//! checks that the mean radiance of each channel is within 1 % of Mitsuba's
//! and that the RMSE is what 16 samples allow (the closing note of issue 4
//! reports the full 64-spp figures). Where the reference is missing the test
//! says so and passes.
//!
//! `tests/mitsuba3/` holds small scenes rendered by Mitsuba 3.9.1 itself
//! (its README says how): Prism's render of each must match in mean and
//! per pixel within the noise.

use prism_io::read_image;
use prism_scene::Overrides;
use std::path::Path;

#[test]
fn cornell_matches_mitsuba() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let reference = dir.join("../../../shared/bench/reference/C_reference_4096spp.exr");
    if !reference.is_file() {
        eprintln!("skipping cornell_matches_mitsuba: the Mitsuba reference '{}' is not there", reference.display());
        return;
    }
    let expected = read_image(&reference).unwrap_or_else(|e| panic!("{e:#}"));
    let scene_path = dir.join("../../scenes/cornell.toml");
    let overrides = Overrides { spp: Some(16), ..Default::default() };
    let loaded = prism_scene::load_file(&scene_path, &overrides).unwrap_or_else(|e| panic!("{e}"));
    let threads = prism::Threads::new(0).unwrap();
    let (image, _) = prism::render(&loaded.scene, &loaded.settings, &threads).expect("render");
    assert_eq!((expected.width, expected.height), (image.width, image.height), "reference size");
    let n = image.pixels.len() as f64;
    let mean = |img: &prism::Image| {
        img.pixels
            .iter()
            .fold([0.0f64; 3], |a, c| [a[0] + c.x as f64, a[1] + c.y as f64, a[2] + c.z as f64])
            .map(|v| v / n)
    };
    let (ours, theirs) = (mean(&image), mean(&expected));
    let se: f64 = image.pixels.iter().zip(&expected.pixels).map(|(a, b)| (*a - *b).length_squared() as f64).sum();
    let rmse = (se / (3.0 * n)).sqrt();
    eprintln!("cornell at 16 spp vs Mitsuba 4096 spp: mean {ours:?} vs {theirs:?}, RMSE {rmse:.5}");
    for c in 0..3 {
        assert!((ours[c] / theirs[c] - 1.0).abs() < 0.01, "channel {c}: mean {} vs Mitsuba's {}", ours[c], theirs[c]);
    }
    // Mitsuba's own 64-spp image has RMSE 0.0128; 16 samples may be up to twice as noisy.
    assert!(rmse < 0.0256, "RMSE {rmse} at 16 spp");
}

fn mean(img: &prism::Image) -> [f64; 3] {
    let n = img.pixels.len() as f64;
    img.pixels.iter().fold([0.0f64; 3], |a, c| [a[0] + c.x as f64, a[1] + c.y as f64, a[2] + c.z as f64]).map(|v| v / n)
}

/// Mesh attributes, `flip_normals` and mirroring transforms
/// (`tests/mitsuba3/README.md`), at the scenes' 64 spp against Mitsuba's
/// 4096: the RMSE is Prism's noise (Mitsuba's own 64-spp renders have 0.011,
/// 0.024 and 0.021), the means within 0.5 %.
#[test]
fn feature_scenes_match_mitsuba3() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba3");
    let threads = prism::Threads::new(0).unwrap();
    for (name, max_rmse) in [("attributes", 0.016), ("flip", 0.032), ("mirror", 0.032)] {
        let loaded = prism_scene::load_file(&dir.join(format!("{name}.xml")), &Overrides::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (image, _) = prism::render(&loaded.scene, &loaded.settings, &threads).expect("render");
        let reference = read_image(&dir.join(format!("{name}.mitsuba.exr"))).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!((image.width, image.height), (reference.width, reference.height), "{name}");
        let se: f64 = image.pixels.iter().zip(&reference.pixels).map(|(a, b)| (*a - *b).length_squared() as f64).sum();
        let rmse = (se / (3.0 * image.pixels.len() as f64)).sqrt();
        let (ours, theirs) = (mean(&image), mean(&reference));
        eprintln!("{name}: mean {ours:?} vs Mitsuba's {theirs:?}, RMSE {rmse:.4}");
        assert!(rmse < max_rmse, "{name}: RMSE {rmse}");
        for c in 0..3 {
            assert!((ours[c] / theirs[c] - 1.0).abs() < 0.005, "{name} channel {c}: {} vs {}", ours[c], theirs[c]);
        }
    }
}

/// A named window of an image: what, and its columns x0..x1 and rows y0..y1.
type Window = (&'static str, [usize; 4]);

/// Scenes of `tests/mitsuba3/` rendered by Mitsuba 3.9.1 with their
/// per-sample variances (its `render_refs.py` made the converged images and
/// variances
/// with Mitsuba's `moment` integrator at 131 072 spp): Prism's render at
/// Mitsuba's test budget (`2·10⁶ / pixels` samples per pixel) passes
/// Mitsuba's z-test against them, and its mean over the whole image and
/// over each object is within 1 % of Mitsuba's.
#[test]
fn thin_dielectric_and_blend_pass_mitsubas_z_test() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba3");
    // (scene, windows (what, x0..x1, y0..y1))
    let cases: [(&str, &[Window]); 1] = [(
        "thinmix",
        &[("thin sheet before a sphere", [5, 13, 12, 24]), ("blend by a checkerboard", [18, 28, 11, 23])],
    )];
    let threads = prism::Threads::new(0).unwrap();
    for (name, windows) in cases {
        let reference = read_image(&dir.join(format!("{name}.mitsuba.exr"))).unwrap_or_else(|e| panic!("{e:#}"));
        let variance = read_image(&dir.join(format!("{name}.mitsuba-var.exr"))).unwrap_or_else(|e| panic!("{e:#}"));
        let spp = (2_000_000 / (reference.width * reference.height)).max(1);
        let overrides = Overrides { spp: Some(spp), ..Default::default() };
        let loaded = prism_scene::load_file(&dir.join(format!("{name}.xml")), &overrides)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(loaded.warnings.is_empty(), "{name}: {:?}", loaded.warnings);
        let (image, _) = prism::render(&loaded.scene, &loaded.settings, &threads).expect("render");
        let t = prism_io::compare::ztest::z_test(&image, &reference, &variance, spp);
        eprintln!("{name}: {:.2} % of channels pass Mitsuba's z-test at {spp} spp", 100.0 * t.passed);
        assert!(t.pass, "{name}: {:.2} % of channels pass", 100.0 * t.passed);
        let mean = |img: &prism::Image, [x0, x1, y0, y1]: [usize; 4]| {
            let mut sum = [0.0f64; 3];
            for y in y0..y1 {
                for x in x0..x1 {
                    let c = img.pixels[y * img.width as usize + x];
                    sum = [sum[0] + c.x as f64, sum[1] + c.y as f64, sum[2] + c.z as f64];
                }
            }
            sum.map(|v| v / ((x1 - x0) * (y1 - y0)) as f64)
        };
        let whole = [0, reference.width as usize, 0, reference.height as usize];
        for (what, w) in [("whole image", whole)].iter().chain(windows) {
            let (ours, theirs) = (mean(&image, *w), mean(&reference, *w));
            eprintln!("{name}, {what}: {ours:?} vs Mitsuba's {theirs:?}");
            for c in 0..3 {
                assert!(
                    (ours[c] / theirs[c] - 1.0).abs() < 0.01,
                    "{name}, {what}, channel {c}: {ours:?} vs {theirs:?}"
                );
            }
        }
    }
}
