//! Third-party pbrt-v4 scenes (`shared/interop/bitterli/`): Bitterli's
//! Cornell box loads strictly and renders with the path tracer to the mean of
//! the collection's own render of it (Tungsten, 1024², which the pbrt-v4 file
//! was converted from); veach-bidir loads, its bdpt rendered as path with a
//! note. Where `shared/` is missing the tests say so and pass.

use prism_io::read_image;
use prism_scene::Overrides;
use std::path::{Path, PathBuf};

fn bitterli(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/interop/bitterli").join(rel);
    if p.is_file() {
        return Some(p);
    }
    eprintln!("skipping: '{}' is not there", p.display());
    None
}

fn mean(img: &prism::Image) -> [f64; 3] {
    let n = img.pixels.len() as f64;
    img.pixels.iter().fold([0.0f64; 3], |a, c| [a[0] + c.x as f64, a[1] + c.y as f64, a[2] + c.z as f64]).map(|v| v / n)
}

#[test]
fn cornell_box_matches_its_reference_mean() {
    let (Some(scene), Some(reference)) =
        (bitterli("cornell-box/pbrt/scene-v4.pbrt"), bitterli("cornell-box/pbrt/TungstenRender.exr"))
    else {
        return;
    };
    let o = Overrides { width: Some(64), height: Some(64), spp: Some(64), ..Default::default() };
    let loaded = prism_scene::load_file(&scene, &o).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "the Cornell box is pbrt's subset: {:?}", loaded.warnings);
    assert_eq!(loaded.settings.max_depth, 66, "maxdepth 65 bounces");
    let (image, _) = prism::render(&loaded.scene, &loaded.settings, &prism::Threads::new(0).unwrap()).expect("render");
    let (ours, theirs) = (mean(&image), mean(&read_image(&reference).unwrap_or_else(|e| panic!("{e:#}"))));
    eprintln!("Cornell box, 64² at 64 spp, against Tungsten's 1024²: mean {ours:?} vs {theirs:?}");
    for c in 0..3 {
        // 262 144 samples: the mean's noise is well under 1 %.
        assert!((ours[c] / theirs[c] - 1.0).abs() < 0.015, "channel {c}: {} vs {}", ours[c], theirs[c]);
    }
}

#[test]
fn veach_bidir_loads_with_its_bdpt_rendered_as_path() {
    let Some(scene) = bitterli("veach-bidir/pbrt/scene-v4.pbrt") else { return };
    let loaded = prism_scene::load_file(&scene, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(loaded.warnings[0].starts_with("`bdpt` rendered as path"), "{}", loaded.warnings[0]);
    assert_eq!((loaded.settings.max_depth, loaded.summary.area_lights, loaded.summary.mesh_files.len()), (8, 2, 12));
}

/// Small scenes rendered by pbrt-v4 itself (`tests/pbrt-v4/README.md`):
/// Prism's render of each file must match in mean and per pixel, within
/// the two renderers' noise (pbrt-v4's includes its spectral sampling).
#[test]
fn convention_scenes_match_pbrt_v4() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pbrt-v4");
    // (scene, largest RMSE, largest mean difference per channel or none)
    let cases = [
        ("hand", 0.04, None),
        ("portrait", 0.04, None),
        ("lights", 0.042, Some(0.02)),
        ("mats", 0.066, Some(0.01)),
        ("orient", 0.035, Some(0.01)),
        ("envmap", 0.02, Some(0.005)),
        ("coated", 0.05, Some(0.01)),
        ("reverse", 0.025, Some(0.01)),
    ];
    for (name, max_rmse, max_mean) in cases {
        let loaded = prism_scene::load_file(&dir.join(format!("{name}.pbrt")), &Overrides::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(loaded.warnings.is_empty(), "{name}: {:?}", loaded.warnings);
        let (image, _) =
            prism::render(&loaded.scene, &loaded.settings, &prism::Threads::new(0).unwrap()).expect("render");
        let reference = read_image(&dir.join(format!("{name}.pbrt-v4.exr"))).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!((image.width, image.height), (reference.width, reference.height), "{name}");
        let se: f64 = image.pixels.iter().zip(&reference.pixels).map(|(a, b)| (*a - *b).length_squared() as f64).sum();
        let rmse = (se / (3.0 * image.pixels.len() as f64)).sqrt();
        let (ours, theirs) = (mean(&image), mean(&reference));
        eprintln!("{name}: RMSE {rmse:.4}, mean {ours:?} vs pbrt-v4's {theirs:?}");
        assert!(rmse < max_rmse, "{name}: RMSE {rmse}");
        if let Some(m) = max_mean {
            for c in 0..3 {
                assert!((ours[c] / theirs[c] - 1.0).abs() < m, "{name}, channel {c}: {} vs {}", ours[c], theirs[c]);
            }
        }
    }
}

/// pbrt-v4's `coateddiffuse` and `coatedconductor` (`tests/pbrt-v4/coated.pbrt`, grey so that
/// pbrt's spectral rendering adds no colour of its own): the mean over the middle of each
/// sphere matches pbrt-v4's render. A rough coat over a rough metal may differ by more: pbrt's
/// layered `f` and its samples disagree there (`docs/rendering.md`), and pbrt's path tracer
/// mixes them otherwise than Prism's for the environment.
#[test]
fn coated_materials_match_pbrt_v4() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pbrt-v4");
    let loaded =
        prism_scene::load_file(&dir.join("coated.pbrt"), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let (image, _) = prism::render(&loaded.scene, &loaded.settings, &prism::Threads::new(0).unwrap()).expect("render");
    let reference = read_image(&dir.join("coated.pbrt-v4.exr")).unwrap_or_else(|e| panic!("{e:#}"));
    let window = |img: &prism::Image, cx: usize| {
        let mut sum = [0.0f64; 3];
        for y in 20..30 {
            for x in cx - 4..cx + 5 {
                let c = img.pixels[y * img.width as usize + x];
                sum = [sum[0] + c.x as f64, sum[1] + c.y as f64, sum[2] + c.z as f64];
            }
        }
        sum.map(|v| v / 90.0)
    };
    // (what, centre column, largest relative difference per channel)
    let spheres = [
        ("smooth coat over diffuse", 19, 0.015),
        ("rough coat over diffuse in a scattering slab", 38, 0.015),
        // +5.6 % since the uniform environment is left to BSDF samples (as pbrt-v4 leaves it):
        // +3.3 % while Prism also light-sampled it with the layered `f`. Prism's layered samples
        // sit above its `f` here, as pbrt's do (docs/rendering.md); why they sit above pbrt's
        // image is open.
        ("rough coat over a rough metal", 58, 0.065),
        ("smooth coat over a rough metal in a scattering slab, 2 samples", 77, 0.015),
    ];
    for (what, cx, tol) in spheres {
        let (ours, theirs) = (window(&image, cx), window(&reference, cx));
        eprintln!("{what}: {ours:?} vs pbrt-v4's {theirs:?}");
        for c in 0..3 {
            assert!((ours[c] / theirs[c] - 1.0).abs() < tol, "{what}, channel {c}: {} vs {}", ours[c], theirs[c]);
        }
    }
    // The walks' random numbers follow the pixel's stream: any thread count gives the same bits.
    let o = Overrides { spp: Some(8), ..Default::default() };
    let loaded = prism_scene::load_file(&dir.join("coated.pbrt"), &o).unwrap_or_else(|e| panic!("{e}"));
    let render =
        |n| prism::render(&loaded.scene, &loaded.settings, &prism::Threads::new(n).unwrap()).expect("render").0;
    let (one, three) = (render(1), render(3));
    assert!(
        one.pixels
            .iter()
            .zip(&three.pixels)
            .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits))
    );
}

/// pbrt-v4's `thindielectric`, `diffusetransmission` and `mix`
/// (`tests/pbrt-v4/thinmix.pbrt`, grey so that pbrt's spectral rendering
/// adds no colour of its own): the whole image and the mean over each object
/// match pbrt-v4's 8192-spp render. A thick dielectric in the sheet's place
/// (the old substitution) is 49 % off in its window, a plain diffuse of the
/// transmitter's reflectance 70 %, the mix's first material alone 52 %.
#[test]
fn thin_dielectric_diffuse_transmission_and_mix_match_pbrt_v4() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pbrt-v4");
    let loaded =
        prism_scene::load_file(&dir.join("thinmix.pbrt"), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let (image, _) = prism::render(&loaded.scene, &loaded.settings, &prism::Threads::new(0).unwrap()).expect("render");
    let reference = read_image(&dir.join("thinmix.pbrt-v4.exr")).unwrap_or_else(|e| panic!("{e:#}"));
    assert_eq!((image.width, image.height), (reference.width, reference.height));
    let se: f64 = image.pixels.iter().zip(&reference.pixels).map(|(a, b)| (*a - *b).length_squared() as f64).sum();
    let rmse = (se / (3.0 * image.pixels.len() as f64)).sqrt();
    eprintln!("thinmix: RMSE {rmse:.4} at 256 spp against pbrt-v4's 8192");
    assert!(rmse < 0.025, "RMSE {rmse}");
    let window = |img: &prism::Image, [x0, x1, y0, y1]: [usize; 4]| {
        let mut sum = [0.0f64; 3];
        for y in y0..y1 {
            for x in x0..x1 {
                let c = img.pixels[y * img.width as usize + x];
                sum = [sum[0] + c.x as f64, sum[1] + c.y as f64, sum[2] + c.z as f64];
            }
        }
        sum.map(|v| v / ((x1 - x0) * (y1 - y0)) as f64)
    };
    // (what, window x0..x1, y0..y1, largest relative difference per channel)
    let regions = [
        ("whole image", [0, 96, 0, 48], 0.01),
        ("the thin sheet before a white sphere", [24, 36, 20, 31], 0.03),
        ("the floor behind the sheet, lit through it", [14, 30, 32, 40], 0.05),
        ("the diffuse transmitter lit from behind", [42, 54, 13, 31], 0.03),
        ("the mix of matte and metal", [61, 75, 20, 33], 0.03),
    ];
    for (what, w, tol) in regions {
        let (ours, theirs) = (window(&image, w), window(&reference, w));
        eprintln!("{what}: {ours:?} vs pbrt-v4's {theirs:?}");
        for c in 0..3 {
            assert!((ours[c] / theirs[c] - 1.0).abs() < tol, "{what}, channel {c}: {} vs {}", ours[c], theirs[c]);
        }
    }
}
