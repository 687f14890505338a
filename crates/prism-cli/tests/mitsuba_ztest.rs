//! Mitsuba 3's own render tests, run on Prism: every test scene of
//! Mitsuba's test data in `../shared/interop/mitsuba-data` (see its README)
//! is loaded through the Mitsuba XML front end, rendered at `2·10⁶ / pixels`
//! samples per pixel as Mitsuba's `test_renders.py` renders it, and compared
//! with Mitsuba's 32k-spp reference and per-sample variance by Mitsuba's
//! z-test (`prism_io::compare::ztest`). A scene passes when 99.75 % of its
//! pixel channels do.
//!
//! `SKIPS` lists the scenes Prism does not render yet, each with the reason;
//! every other scene must pass. Where `../shared` is missing the test says
//! so and passes.

use prism_io::compare::ztest::z_test;
use prism_io::read_image;
use prism_scene::Overrides;
use std::path::{Path, PathBuf};

/// Scenes not rendered yet, and why.
const SKIPS: &[(&str, &str)] = &[];

fn data() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/interop/mitsuba-data");
    d.is_dir().then_some(d)
}

/// The test scenes: `tests/scenes/*/X_<integrator>.xml` with
/// `refs/X_ref_rgb.exr` beside them.
fn scenes(root: &Path) -> Vec<(PathBuf, PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> =
        std::fs::read_dir(root.join("tests/scenes")).unwrap().map(|e| e.unwrap().path()).collect();
    dirs.sort();
    for dir in dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "xml"))
            .collect();
        files.sort();
        for f in files {
            let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
            let base = &stem[..stem.rfind('_').unwrap()];
            let reference = dir.join(format!("refs/{base}_ref_rgb.exr"));
            let variance = dir.join(format!("refs/{base}_ref_rgb_var.exr"));
            out.push((f, reference, variance));
        }
    }
    out
}

fn run(scene: &Path, reference: &Path, variance: &Path, threads: &prism::Threads) -> Result<(f64, u32), String> {
    let expected = read_image(reference).map_err(|e| e.to_string())?;
    let var = read_image(variance).map_err(|e| e.to_string())?;
    let spp = (2_000_000 / (expected.width * expected.height)).max(1);
    let integrator = scene.file_stem().unwrap().to_string_lossy().rsplit('_').next().unwrap().to_owned();
    let overrides = Overrides {
        defines: vec![("spp".into(), spp.to_string()), ("integrator".into(), integrator)],
        ..Default::default()
    };
    let loaded = prism_scene::load_file(scene, &overrides).map_err(|e| e.to_string())?;
    let (image, _) = prism::render(&loaded.scene, &loaded.settings, threads).map_err(|e| e.to_string())?;
    if (image.width, image.height) != (expected.width, expected.height) {
        return Err(format!(
            "size {}x{} vs reference {}x{}",
            image.width, image.height, expected.width, expected.height
        ));
    }
    let t = z_test(&image, &expected, &var, spp);
    Ok((t.passed, spp))
}

#[test]
fn mitsuba_test_scenes_pass_mitsubas_z_test() {
    let Some(root) = data() else {
        eprintln!("skipping: ../shared/interop/mitsuba-data is not there");
        return;
    };
    let threads = prism::Threads::new(0).unwrap();
    let only = std::env::var("PRISM_ZTEST_ONLY").ok();
    let mut failures = Vec::new();
    for (scene, reference, variance) in scenes(&root) {
        let name = scene.strip_prefix(&root).unwrap().to_string_lossy().into_owned();
        if only.as_ref().is_some_and(|o| !name.contains(o.as_str())) {
            continue;
        }
        if let Some((_, why)) = SKIPS.iter().find(|(s, _)| name.ends_with(s)) {
            eprintln!("skip {name}: {why}");
            continue;
        }
        match run(&scene, &reference, &variance, &threads) {
            Ok((passed, spp)) => {
                let ok = passed >= prism_io::compare::ztest::PASS_FRACTION;
                eprintln!(
                    "{} {name}: {:.2} % of channels pass at {spp} spp",
                    if ok { "pass" } else { "FAIL" },
                    100.0 * passed
                );
                if !ok {
                    failures.push(format!("{name}: {:.2} %", 100.0 * passed));
                }
            }
            Err(e) => {
                eprintln!("FAIL {name}: {e}");
                failures.push(format!("{name}: {}", e.lines().next().unwrap_or("")));
            }
        }
    }
    assert!(failures.is_empty(), "scenes failing Mitsuba's z-test:\n{}", failures.join("\n"));
}
