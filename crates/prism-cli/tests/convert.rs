//! `prism convert`: a converted scene renders bit for bit as the original.
//!
//! Every scene of `scenes/` (TOML → TOML), every Mitsuba test scene of
//! `../shared/interop` that loads (leniently, so that most of each file is
//! exercised), the Mitsuba fixtures of `tests/mitsuba3`, the pbrt-v4 fixtures of
//! `tests/pbrt-v4` and Bitterli's pbrt-v4
//! scenes are converted, both are rendered small, and the pixels must be
//! identical.

use prism_scene::Overrides;
use std::path::{Path, PathBuf};

fn render(path: &Path, o: &Overrides) -> prism::Image {
    let loaded = prism_scene::load_file(path, o).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let threads = prism::Threads::new(2).unwrap();
    prism::render(&loaded.scene, &loaded.settings, &threads).expect("render").0
}

fn round_trip(scene: &Path, o: &Overrides, out_dir: &Path) -> Result<(), String> {
    let out = out_dir.join(format!("{}.toml", scene.file_stem().unwrap().to_string_lossy()));
    let converted = prism_scene::convert_file(scene, o, &out).map_err(|e| e.to_string())?;
    std::fs::write(&out, &converted.toml).unwrap();
    let small = Overrides { width: Some(24), height: Some(16), spp: Some(2), ..Default::default() };
    let original = Overrides { defines: o.defines.clone(), lenient: o.lenient, ..small.clone() };
    let (a, b) = (render(scene, &original), render(&out, &small));
    let same =
        a.pixels.iter().zip(&b.pixels).all(|(x, y)| x.to_array().map(f32::to_bits) == y.to_array().map(f32::to_bits));
    assert!(same, "{}: the converted scene {} renders differently", scene.display(), out.display());
    Ok(())
}

#[test]
fn converted_toml_scenes_render_identically() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let out = tempdir("toml");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            // A scene that reads `../shared` (the dragon) needs it there.
            let needs_shared = std::fs::read_to_string(&p).is_ok_and(|t| t.contains("../shared/"));
            if needs_shared && !dir.join("../../shared").is_dir() {
                eprintln!("skipping {}: ../shared is not there", p.display());
                continue;
            }
            round_trip(&p, &Overrides::default(), &out).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 6, "only {n} scenes");
}

#[test]
fn converted_mitsuba_scenes_render_identically() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/interop/mitsuba-data");
    if !root.is_dir() {
        eprintln!("skipping: {} is not there", root.display());
        return;
    }
    let out = tempdir("mitsuba");
    let mut files = Vec::new();
    collect(&root.join("tests/scenes"), &mut files);
    collect(&root.join("scenes"), &mut files);
    let mut converted = 0;
    for f in files.iter().filter(|f| !f.to_string_lossy().contains("fragments")) {
        let o = Overrides { defines: vec![], lenient: true, ..Default::default() };
        // The test scenes declare `spp` and `integrator`; the others do not.
        let with = Overrides { defines: vec![("integrator".into(), "path".into())], ..o.clone() };
        let r = round_trip(f, &with, &out).or_else(|_| round_trip(f, &o, &out));
        match r {
            Ok(()) => converted += 1,
            Err(e) => eprintln!("not converted: {}: {}", f.display(), e.lines().next().unwrap_or("")),
        }
    }
    assert!(converted >= 20, "only {converted} Mitsuba scenes converted");
}

/// The Mitsuba 3 fixtures of `tests/mitsuba3`: mesh attributes (`mesh_attribute`
/// textures over PLY vertex and face colours), `flip_normals` on every shape,
/// mirrored meshes (`world_winding`), a thin dielectric and a blend.
#[test]
fn converted_mitsuba3_fixtures_render_identically() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba3");
    let out = tempdir("mitsuba3");
    for name in ["attributes", "flip", "mirror", "thinmix"] {
        round_trip(&dir.join(format!("{name}.xml")), &Overrides::default(), &out).unwrap_or_else(|e| panic!("{e}"));
    }
    let toml = std::fs::read_to_string(out.join("flip.toml")).unwrap();
    assert!(toml.matches("flip_normals = true").count() >= 12, "{toml}");
    let toml = std::fs::read_to_string(out.join("mirror.toml")).unwrap();
    assert_eq!(toml.matches("world_winding = true").count(), 5, "{toml}");
    let toml = std::fs::read_to_string(out.join("attributes.toml")).unwrap();
    assert!(toml.contains("type = \"mesh_attribute\"\nattribute = \"face_color\"\nscale = 0.0035"), "{toml}");
    let toml = std::fs::read_to_string(out.join("thinmix.toml")).unwrap();
    assert!(toml.contains("type = \"thin_dielectric\"") && toml.contains("type = \"blend\""), "{toml}");
}

#[test]
fn converted_pbrt_scenes_render_identically() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(here.join("tests/pbrt-v4"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "pbrt"))
        .collect();
    for s in ["cornell-box", "veach-bidir"] {
        let p = here.join(format!("../../../shared/interop/bitterli/{s}/pbrt/scene-v4.pbrt"));
        if p.is_file() {
            files.push(p);
        }
    }
    files.sort();
    let out = tempdir("pbrt");
    for f in &files {
        let o = Overrides { lenient: true, ..Default::default() };
        round_trip(f, &o, &out).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
    assert!(files.len() >= 5, "only {} pbrt scenes", files.len());
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|x| x == "xml") {
            out.push(p);
        }
    }
    out.sort();
}

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-convert-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
