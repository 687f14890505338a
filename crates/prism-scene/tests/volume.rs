//! `KHR_materials_volume` and the metallic-roughness material's `volume`
//! keys: a smooth absorbing slab against its closed form, the glTF
//! extension's values reaching the material (and refused at their JSON
//! path), and the TOML keys round-tripped and checked.

mod common;
use prism::material::Volume;
use prism::{Material, Threads, Vec3};
use prism_scene::import::Location;
use prism_scene::import::gltf::read_gltf;
use prism_scene::{Overrides, load_str};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    common::tmp("volume", name)
}

/// A scene of a box slab one unit thick along z seen head-on through a 2°
/// view, in a white sky, its material `glass` given by `material`.
fn slab(material: &str) -> String {
    format!(
        "[render]\nwidth = 4\nheight = 4\nintegrator = \"path\"\nspp = 1024\nmax_depth = 64\nseed = 3\nbackground = 1.0\n\
         [camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 2\n\
         [materials.glass]\ntype = \"metallic_roughness\"\nmetallic = 0\nroughness = 0\ntransmission = 1\n{material}\n\
         [[objects]]\ntype = \"box\"\nmin = [-1, -1, -0.5]\nmax = [1, 1, 0.5]\nmaterial = \"glass\"\n"
    )
}

fn mean_of(src: &str, dir: &Path) -> Vec3 {
    let l = load_str(src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let img = prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0;
    img.pixels.iter().sum::<Vec3>() / img.pixels.len() as f32
}

/// Head-on, a smooth slab of index 1.5 reflects R = 0.04 at each face and
/// passes A = c^(L/d) inside; every path ends in the white sky, so the pixel
/// is what is not absorbed: R + T²A²R/(1 − R²A²) back out of the front and
/// T²A/(1 − R²A²) through (T = 1 − R). A channel that does not absorb (A = 1)
/// loses nothing.
#[test]
fn a_smooth_absorbing_slab_passes_its_closed_form() {
    let dir = tmp("slab");
    let c = Vec3::new(0.5, 0.25, 1.0);
    let seen = mean_of(&slab("volume = true\nattenuation_color = [0.5, 0.25, 1.0]\nattenuation_distance = 2"), &dir);
    let (r, t) = (0.04f32, 0.96f32);
    let want = c.to_array().map(|c| {
        let a = c.powf(0.5);
        let k = 1.0 - r * r * a * a;
        r + t * t * a * a * r / k + t * t * a / k
    });
    eprintln!("absorbing slab: {seen} against the closed form {want:?}");
    for (ch, (s, w)) in seen.to_array().into_iter().zip(want).enumerate() {
        assert!((s - w).abs() < 0.01, "channel {ch}: {seen} vs {want:?}");
    }
    assert!((seen.z - 1.0).abs() < 2e-3, "{seen}");
    // Without a volume the thin wall absorbs nothing: white.
    let thin = mean_of(&slab(""), &dir);
    assert!((thin - Vec3::ONE).abs().max_element() < 2e-3, "{thin}");
}

/// A document of one triangle with material 0 as `material`, requiring
/// `KHR_materials_volume`.
fn doc_with(material: Value) -> Value {
    let floats: Vec<u8> =
        [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|x| x.to_le_bytes()).collect();
    let uri = format!("data:application/octet-stream;base64,{}", common::base64(&floats));
    json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": ["KHR_materials_volume"],
        "extensionsRequired": ["KHR_materials_volume"],
        "buffers": [{ "byteLength": floats.len(), "uri": uri }],
        "bufferViews": [{ "buffer": 0, "byteLength": floats.len() }],
        "accessors": [{ "bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 3,
                        "min": [0, 0, 0], "max": [1, 1, 0] }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "material": 0 }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }],
        "materials": [material],
    })
}

fn write(dir: &Path, doc: &Value) -> PathBuf {
    let path = dir.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec(doc).unwrap()).unwrap();
    path
}

#[test]
fn the_extension_reaches_the_material_and_bad_values_are_refused_at_their_path() {
    let dir = tmp("gltf");
    let ext = |v: Value| {
        json!({ "extensions": { "KHR_materials_transmission": { "transmissionFactor": 1 },
                                                 "KHR_materials_volume": v } })
    };
    let path = write(
        &dir,
        &doc_with(ext(json!({ "thicknessFactor": 0.2, "attenuationDistance": 0.5,
                              "attenuationColor": [0.9, 0.5, 0.1] }))),
    );
    let src = "[camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n[[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\n";
    let l = load_str(src, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let volumes: Vec<Option<Volume>> = l.scene.materials().iter().map(Material::interior).collect();
    assert_eq!(
        volumes,
        [Some(Volume { attenuation_color: Vec3::new(0.9, 0.5, 0.1), attenuation_distance: 0.5 })],
        "{path:?}"
    );
    // No thickness: the thin wall; no distance: a clear volume.
    let thin = read_gltf(&write(&dir, &doc_with(ext(json!({}))))).unwrap();
    assert!(thin.materials[0].pbr.as_ref().unwrap().layers.volume.is_none());
    let clear = read_gltf(&write(&dir, &doc_with(ext(json!({ "thicknessFactor": 1 }))))).unwrap();
    let v = clear.materials[0].pbr.as_ref().unwrap().layers.volume.clone().unwrap();
    assert_eq!((v.attenuation_color, v.attenuation_distance), ([1.0; 3], f32::INFINITY));

    for (body, key) in [
        (json!({ "thicknessFactor": -1 }), "thicknessFactor"),
        (json!({ "thicknessFactor": 1, "attenuationDistance": 0 }), "attenuationDistance"),
        (json!({ "thicknessFactor": 1, "attenuationColor": [1, 2, 0] }), "attenuationColor[1]"),
        (json!({ "thicknessFactor": 1, "attenuationColor": [1, 1] }), "attenuationColor"),
        (json!({ "thicknessFactor": "thick" }), "thicknessFactor"),
    ] {
        let e = read_gltf(&write(&dir, &doc_with(ext(body.clone())))).map(|_| ()).unwrap_err();
        let want = format!("materials[0].extensions.KHR_materials_volume.{key}");
        assert_eq!(e.location, Location::Json(want), "{body}: {e}");
    }
}

#[test]
fn toml_volume_keys_convert_back_and_are_checked() {
    let dir = tmp("toml");
    let src = slab("volume = true\nattenuation_color = [0.5, 0.25, 1.0]\nattenuation_distance = 2");
    let path = dir.join("t.toml");
    std::fs::write(&path, &src).unwrap();
    let l = prism_scene::load_file(&path, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let out = dir.join("converted.toml");
    let text = prism_scene::convert_file(&path, &Overrides::default(), &out).unwrap_or_else(|e| panic!("{e}")).toml;
    assert!(text.contains("volume = true") && text.contains("attenuation_distance = 2"), "{text}");
    let again = load_str(&text, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(again.scene.materials(), l.scene.materials());

    for (bad, says) in [
        ("attenuation_distance = 2", "without `volume = true`"),
        ("volume = true\nattenuation_color = [0.5, 1.5, 0]", "attenuation_color"),
        ("volume = true\nattenuation_distance = 0", "attenuation_distance"),
        ("volume = 1", "volume"),
    ] {
        let e = load_str(&slab(bad), "t.toml", &dir, &Overrides::default()).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(says) && e.contains("t.toml:"), "{bad}: {e}");
    }
}

/// A volume's attenuation is a parameter of the loaded scene: set and
/// applied, the render is the one of the file written with the new value.
#[test]
fn attenuation_edits_render_as_the_edited_file() {
    let dir = tmp("params");
    let render = |l: &prism_scene::Loaded| {
        let s = prism::Settings { spp: 16, ..l.settings.clone() };
        prism::render(&l.scene, &s, &Threads::new(2).unwrap()).expect("render").0.pixels
    };
    let src = slab("volume = true\nattenuation_color = [0.5, 0.25, 1.0]\nattenuation_distance = 2");
    let mut l = load_str(&src, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let before = render(&l);
    l.params.set("materials.glass.attenuation_color", prism_scene::ParamValue::Vec3(Vec3::new(0.9, 0.3, 0.6))).unwrap();
    l.params.set("materials.glass.attenuation_distance", prism_scene::ParamValue::Float(0.5)).unwrap();
    l.params.apply(&mut l.scene).unwrap();
    let edited = slab("volume = true\nattenuation_color = [0.9, 0.3, 0.6]\nattenuation_distance = 0.5");
    let fresh = load_str(&edited, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let after = render(&l);
    assert_ne!(after, before);
    assert_eq!(after, render(&fresh));
    let e = l.params.set("materials.glass.attenuation_color", prism_scene::ParamValue::Vec3(Vec3::splat(2.0)));
    assert!(e.unwrap_err().to_string().contains("attenuation_color"));
}
