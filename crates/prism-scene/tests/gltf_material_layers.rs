//! glTF's material extensions over the metallic-roughness model
//! (`KHR_materials_specular`, `_sheen`, `_clearcoat`, `_unlit`; `_volume` in
//! `volume.rs`) through the
//! importer, the build and the renderer: factors and textures read (alpha
//! channels included), bad parameters refused at their JSON path, closed
//! forms rendered, the TOML keys round-tripped, and Khronos' ClearCoatTest
//! rendered where assimp-testmodels is installed.

mod common;
use common::base64;
use prism::{Image, Material, Threads, Vec2, Vec3};
use prism_scene::import::gltf::read_gltf;
use prism_scene::import::{ImageRef, Location};
use prism_scene::{Overrides, load_str};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// A fresh folder for one test's files.
fn tmp(name: &str) -> PathBuf {
    common::tmp("gltf-layers", name)
}

/// A document of one 2 × 2 quad in z = 0 facing +z, with material 0 and
/// the rest of `rest` (materials, textures, images, extension lists).
fn quad_doc(rest: Value) -> Value {
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut add = |bytes: Vec<u8>, component: u32, kind: &str, count: usize| {
        views.push(json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len() }));
        bin.extend_from_slice(&bytes);
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        accessors
            .push(json!({ "bufferView": views.len() - 1, "componentType": component, "type": kind, "count": count }));
    };
    let floats = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    add(floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0]), 5126, "VEC3", 4);
    add(floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]), 5126, "VEC3", 4);
    add(floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]), 5126, "VEC2", 4);
    add([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect(), 5123, "SCALAR", 6);
    accessors[0]["min"] = json!([-1, -1, 0]);
    accessors[0]["max"] = json!([1, 1, 0]);
    let uri = format!("data:application/octet-stream;base64,{}", base64(&bin));
    let mut doc = json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "byteLength": bin.len(), "uri": uri }],
        "bufferViews": views,
        "accessors": accessors,
        "meshes": [{ "primitives": [{
            "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }, "indices": 3, "material": 0
        }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }],
    });
    for (k, v) in rest.as_object().unwrap() {
        doc[k] = v.clone();
    }
    doc
}

/// A 1 × 1 RGBA PNG in `dir`.
fn png(dir: &Path, name: &str, texel: [u8; 4]) -> String {
    image::RgbaImage::from_pixel(1, 1, image::Rgba(texel)).save(dir.join(name)).unwrap();
    name.to_owned()
}

fn write_doc(dir: &Path, doc: &Value) -> PathBuf {
    let path = dir.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec_pretty(doc).unwrap()).unwrap();
    path
}

/// The quad seen head-on from +z, filling the view, with `extra` render keys.
fn render(dir: &Path, integrator: &str, extra: &str) -> Image {
    let src = format!(
        "[render]\nwidth = 16\nheight = 16\nintegrator = \"{integrator}\"\nseed = 5\n{extra}\n\
         [camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = 30\n\n\
         [[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\n"
    );
    let l = load_str(&src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0
}

fn mean(img: &Image) -> Vec3 {
    img.pixels.iter().sum::<Vec3>() / img.pixels.len() as f32
}

/// The metallic-roughness materials of a loaded scene made of `dir`'s model.
fn built(dir: &Path) -> prism_scene::Loaded {
    let src = "[camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n[[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\n";
    load_str(src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn extension_factors_and_textures_reach_the_brdf() {
    let dir = tmp("read");
    // Textures: alpha carries specular (128) and sheen roughness (64).
    let spec = png(&dir, "spec.png", [10, 20, 30, 128]);
    let spec_color = png(&dir, "spec_color.png", [255, 188, 0, 255]);
    let sheen_rough = png(&dir, "sheen_rough.png", [0, 0, 0, 64]);
    let coat = png(&dir, "coat.png", [200, 100, 0, 255]);
    let doc = quad_doc(json!({
        "materials": [{
            "pbrMetallicRoughness": { "baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0.2 },
            "extensions": {
                "KHR_materials_specular": {
                    "specularFactor": 0.5, "specularTexture": { "index": 0 },
                    "specularColorFactor": [2, 1, 0.5], "specularColorTexture": { "index": 1 }
                },
                "KHR_materials_sheen": {
                    "sheenColorFactor": [0.9, 0.6, 0.3], "sheenRoughnessFactor": 0.5,
                    "sheenRoughnessTexture": { "index": 2 }
                },
                "KHR_materials_clearcoat": {
                    "clearcoatFactor": 0.8, "clearcoatTexture": { "index": 3 },
                    "clearcoatRoughnessFactor": 0.5, "clearcoatRoughnessTexture": { "index": 3 }
                }
            }
        }],
        "textures": [{ "source": 0 }, { "source": 1 }, { "source": 2 }, { "source": 3 }],
        "images": [{ "uri": spec }, { "uri": spec_color }, { "uri": sheen_rough }, { "uri": coat }],
        "extensionsUsed": ["KHR_materials_specular", "KHR_materials_sheen", "KHR_materials_clearcoat"],
        "extensionsRequired": ["KHR_materials_specular", "KHR_materials_sheen", "KHR_materials_clearcoat"]
    }));
    let s = read_gltf(&write_doc(&dir, &doc)).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let l = &s.materials[0].pbr.as_ref().unwrap().layers;
    let sp = l.specular.as_ref().unwrap();
    assert_eq!((sp.factor, sp.color), (0.5, [2.0, 1.0, 0.5]));
    assert!(matches!(sp.texture, Some(ImageRef::File(_))) && sp.color_texture.is_some());
    let sh = l.sheen.as_ref().unwrap();
    assert_eq!((sh.color, sh.roughness, sh.color_texture.is_none()), ([0.9, 0.6, 0.3], 0.5, true));
    let cc = l.clearcoat.as_ref().unwrap();
    assert_eq!((cc.factor, cc.roughness, cc.normal_texture.is_none()), (0.8, 0.5, true));
    assert!(!l.unlit);

    let loaded = built(&dir);
    let Material::MetallicRoughness(m) = &loaded.scene.materials()[0] else { panic!() };
    let tex = |id: prism::TextureId| loaded.scene.textures()[id.0 as usize].eval(Vec2::splat(0.5), Vec3::ZERO);
    let b = m.bsdf(tex, Vec3::ONE);
    let close = |a: f32, b: f32| (a - b).abs() < 1e-5;
    // Factor × alpha for the specular and the sheen roughness; factor ×
    // sRGB-decoded texel for the specular colour; factor × R and × G for the
    // coat and its roughness.
    assert!(close(b.specular, 0.5 * 128.0 / 255.0), "{}", b.specular);
    let srgb = |v: f32| if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) };
    let want = Vec3::new(2.0, srgb(188.0 / 255.0), 0.0);
    assert!((b.specular_color - want).abs().max_element() < 1e-4, "{} vs {want}", b.specular_color);
    assert_eq!(b.sheen_color, Vec3::new(0.9, 0.6, 0.3));
    assert!(close(b.sheen_roughness, 0.5 * 64.0 / 255.0), "{}", b.sheen_roughness);
    assert!(close(b.clearcoat, 0.8 * 200.0 / 255.0) && close(b.clearcoat_roughness, 0.5 * 100.0 / 255.0), "{b:?}");
    assert_eq!((b.metallic, b.clearcoat_normal), (0.2, Vec3::Z));
}

#[test]
fn bad_extension_parameters_are_refused_at_their_json_path() {
    let dir = tmp("bad");
    let cases = [
        ("KHR_materials_clearcoat", json!({ "clearcoatFactor": 1.5 }), "clearcoatFactor"),
        ("KHR_materials_clearcoat", json!({ "clearcoatRoughnessFactor": -0.1 }), "clearcoatRoughnessFactor"),
        (
            "KHR_materials_clearcoat",
            json!({ "clearcoatNormalTexture": { "index": 0, "scale": "x" } }),
            "clearcoatNormalTexture.scale",
        ),
        ("KHR_materials_clearcoat", json!({ "clearcoatTexture": { "index": 4 } }), "clearcoatTexture.index"),
        ("KHR_materials_specular", json!({ "specularFactor": 2 }), "specularFactor"),
        ("KHR_materials_specular", json!({ "specularColorFactor": [1, -1, 1] }), "specularColorFactor[1]"),
        ("KHR_materials_specular", json!({ "specularColorFactor": [1, 1] }), "specularColorFactor"),
        ("KHR_materials_sheen", json!({ "sheenColorFactor": [0.5, 0.5, 1.5] }), "sheenColorFactor[2]"),
        ("KHR_materials_sheen", json!({ "sheenRoughnessFactor": "rough" }), "sheenRoughnessFactor"),
        ("KHR_materials_unlit", json!(3), ""),
    ];
    for (ext, body, key) in cases {
        let doc = quad_doc(json!({
            "materials": [{ "extensions": { ext: body } }],
            "textures": [{ "source": 0 }],
            "images": [{ "uri": png(&dir, "t.png", [1, 2, 3, 4]) }]
        }));
        let e = read_gltf(&write_doc(&dir, &doc)).map(|_| ()).unwrap_err();
        let path = if key.is_empty() {
            format!("materials[0].extensions.{ext}")
        } else {
            format!("materials[0].extensions.{ext}.{key}")
        };
        assert_eq!(e.location, Location::Json(path), "{ext} {key}: {e}");
    }
}

#[test]
fn implemented_extensions_are_not_warned_of() {
    let dir = tmp("warn");
    let doc = quad_doc(json!({
        "materials": [{ "extensions": {
            "KHR_materials_sheen": {}, "KHR_materials_specular": {}, "KHR_materials_clearcoat": {},
            "KHR_materials_transmission": { "transmissionFactor": 1 },
            "KHR_materials_volume": { "thicknessFactor": 0.1 }
        } }]
    }));
    let s = read_gltf(&write_doc(&dir, &doc)).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    // Volume may be required: Prism honours it.
    let mut doc = doc;
    doc["extensionsRequired"] = json!(["KHR_materials_volume"]);
    let s = read_gltf(&write_doc(&dir, &doc)).unwrap();
    assert!(s.materials[0].pbr.as_ref().unwrap().layers.volume.is_some());
}

#[test]
fn a_smooth_clear_coat_reflects_four_percent_of_a_white_sky_head_on() {
    // A black dielectric with specular 0 reflects nothing; a smooth coat of
    // weight cc over it reflects 0.04·cc of the sky seen along the normal
    // (the camera's rays are within 6° of it, where Schlick's term adds < 1e-6).
    // A light-path trick (Cycles' importer's) would not change this: the
    // coat is a BSDF lobe either way.
    let dir = tmp("coat");
    let seen = |coat: Option<f64>| {
        let mut ext = json!({ "KHR_materials_specular": { "specularFactor": 0 } });
        if let Some(cc) = coat {
            ext["KHR_materials_clearcoat"] = json!({ "clearcoatFactor": cc });
        }
        let doc = quad_doc(json!({
            "materials": [{
                "pbrMetallicRoughness": { "baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0 },
                "extensions": ext
            }]
        }));
        write_doc(&dir, &doc);
        mean(&render(&dir, "path", "spp = 4\nmax_depth = 2\nbackground = 1.0\n"))
    };
    assert_eq!(seen(None), Vec3::ZERO);
    for cc in [0.5, 1.0] {
        let c = seen(Some(cc));
        assert!((c - Vec3::splat(0.04 * cc as f32)).abs().max_element() < 5e-4, "cc={cc}: {c}");
    }
}

#[test]
fn unlit_shows_its_base_colour_under_every_integrator() {
    // Whatever the lighting (a white sky here), an unlit quad shows its base
    // colour, the factor times the texture, and scatters nothing.
    let dir = tmp("unlit");
    let texel = png(&dir, "base.png", [255, 128, 64, 255]);
    let doc = quad_doc(json!({
        "materials": [{
            "pbrMetallicRoughness": { "baseColorFactor": [0.5, 1, 1, 1], "baseColorTexture": { "index": 0 } },
            "extensions": { "KHR_materials_unlit": {} }
        }],
        "textures": [{ "source": 0 }],
        "images": [{ "uri": texel }],
        "extensionsRequired": ["KHR_materials_unlit"],
        "extensionsUsed": ["KHR_materials_unlit"]
    }));
    let s = read_gltf(&write_doc(&dir, &doc)).unwrap();
    assert!(s.materials[0].pbr.as_ref().unwrap().layers.unlit && s.warnings.is_empty(), "{:?}", s.warnings);
    let srgb = |v: f32| ((v / 255.0 + 0.055) / 1.055).powf(2.4);
    let want = Vec3::new(0.5, srgb(128.0), srgb(64.0));
    for integrator in ["path", "whitted"] {
        let c = mean(&render(&dir, integrator, "spp = 4\nmax_depth = 3\nbackground = 1.0\n"));
        assert!((c - want).abs().max_element() < 2e-3, "{integrator}: {c} vs {want}");
    }
}

#[test]
fn toml_extension_keys_reach_the_material_and_convert_back() {
    let dir = tmp("toml");
    let src = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\
        [textures.coat]\ntype = \"constant\"\ncolor = [0.6, 0.3, 0.1]\n\
        [materials.a]\ntype = \"metallic_roughness\"\ncolor = [0.9, 0.5, 0.2]\nmetallic = 0\n\
        specular = 0.5\nspecular_color = [1, 0.5, 2]\nsheen_color = [0.3, 0.2, 0.1]\nsheen_roughness = 0.4\n\
        clearcoat = \"coat\"\nclearcoat_roughness = \"coat\"\n\
        [materials.u]\ntype = \"metallic_roughness\"\ncolor = [0.2, 0.4, 0.6]\nunlit = true\n\
        [[objects]]\ntype = \"quad\"\norigin = [0, 0, 0]\nedge_u = [1, 0, 0]\nedge_v = [0, 1, 0]\nmaterial = \"a\"\n\
        [[objects]]\ntype = \"quad\"\norigin = [0, 0, 1]\nedge_u = [1, 0, 0]\nedge_v = [0, 1, 0]\nmaterial = \"u\"\n";
    let path = dir.join("mr.toml");
    std::fs::write(&path, src).unwrap();
    let check = |l: &prism_scene::Loaded| {
        let m = l.scene.materials();
        let tex = |id: prism::TextureId| l.scene.textures()[id.0 as usize].eval(Vec2::ZERO, Vec3::ZERO);
        let (Material::MetallicRoughness(a), Material::MetallicRoughness(u)) = (&m[0], &m[1]) else { panic!("{m:?}") };
        let b = a.bsdf(tex, Vec3::ONE);
        assert_eq!((b.specular, b.specular_color), (0.5, Vec3::new(1.0, 0.5, 2.0)));
        assert_eq!((b.sheen_color, b.sheen_roughness), (Vec3::new(0.3, 0.2, 0.1), 0.4));
        // The coat from the red channel, its roughness from the green.
        assert_eq!((b.clearcoat, b.clearcoat_roughness), (0.6, 0.3));
        // Unlit: the base colour is the emission; the BRDF is black.
        assert!(u.layers.unlit);
        let e = u.emission.unwrap().radiance * tex(u.emission_texture.unwrap());
        assert_eq!(e, Vec3::new(0.2, 0.4, 0.6));
        let black = u.bsdf(tex, Vec3::ONE);
        assert_eq!(black.eval(Vec3::Z, Vec3::new(0.6, 0.0, 0.8)), Vec3::ZERO);
    };
    check(&prism_scene::load_file(&path, &Overrides::default()).unwrap());
    let out = dir.join("converted.toml");
    let converted = prism_scene::convert_file(&path, &Overrides::default(), &out).unwrap();
    std::fs::write(&out, &converted.toml).unwrap();
    check(&prism_scene::load_file(&out, &Overrides::default()).unwrap());
    // An unlit material emits its base colour: an emission of its own is refused.
    let bad = src.replace("unlit = true\n", "unlit = true\nemission = 1\n");
    let e = load_str(&bad, "t.toml", Path::new(""), &Overrides::default()).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("is `unlit` and has an emission") && e.contains("t.toml:"), "{e}");
}

#[test]
fn khronos_clear_coat_test_renders_its_coats() {
    // ClearCoatTest (assimp-testmodels): rows of spheres with coats of
    // increasing weight and roughness. Rendered small under a white sky, it
    // needs no warning and shows the coated spheres' highlights.
    let path = Path::new("/usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf");
    if !path.is_file() {
        println!("skipped: {} is missing", path.display());
        return;
    }
    let s = read_gltf(path).unwrap();
    assert!(!s.warnings.iter().any(|w| w.contains("extension")), "{:?}", s.warnings);
    let coats: Vec<_> = s.materials.iter().filter_map(|m| m.pbr.as_ref()?.layers.clearcoat.as_ref()).collect();
    // Six coated materials (Simple, Partial, RoughVariations, BaseNorm,
    // CoatNorm, SharedNorm), two with a normal map of their own.
    assert_eq!(coats.len(), 6);
    assert_eq!(coats.iter().filter(|c| c.normal_texture.is_some()).count(), 2);
    let src = format!(
        "[render]\nwidth = 48\nheight = 48\nintegrator = \"path\"\nspp = 8\nmax_depth = 3\nbackground = 1.0\n\
         [camera]\neye = [0, 0.5, 16]\nlook_at = [0, 0.5, 0]\nfov = 40\n\n\
         [[objects]]\ntype = \"mesh\"\nfile = {:?}\n",
        path.display().to_string()
    );
    let l = load_str(&src, "t.toml", Path::new(""), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let built = |normal: bool| {
        let has = |m: &prism::material::MetallicRoughnessMaterial| {
            m.layers.clearcoat.is_some() && (!normal || m.layers.clearcoat_normal_map.is_some())
        };
        l.scene.materials().iter().filter(|m| matches!(m, Material::MetallicRoughness(m) if has(m))).count()
    };
    assert_eq!((built(false), built(true)), (6, 2));
    let img = prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0;
    if let Ok(dir) = std::env::var("PRISM_TEST_OUT") {
        // For a look: the linear image, clamped and sRGB-encoded.
        let enc = |v: f32| (255.0 * v.clamp(0.0, 1.0).powf(1.0 / 2.2)).round() as u8;
        let png = image::RgbImage::from_fn(img.width, img.height, |x, y| {
            let c = img.get(x, y);
            image::Rgb([enc(c.x), enc(c.y), enc(c.z)])
        });
        png.save(Path::new(&dir).join("clearcoat_test.png")).unwrap();
    }
    let lit = img.pixels.iter().filter(|c| c.is_finite() && c.max_element() > 0.0).count();
    assert!(lit > img.pixels.len() / 2, "{lit}");
}
