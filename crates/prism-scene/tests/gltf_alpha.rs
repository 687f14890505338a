//! glTF 2.0's `alphaMode`, `alphaCutoff` and `doubleSided` through the
//! importer, the build and the renderers, and the TOML coverage keys:
//! the coverage is `baseColorFactor.a × baseColorTexture.a × COLOR_0.a`, a
//! `MASK` cut-out is seen through and shadows as its shape, bad values are
//! refused at their JSON path, and a double-sided normal-mapped surface is
//! shaded on its back as the specification says (every normal reversed).

mod common;
use common::base64;
use prism::material::{Alpha, AlphaMode};
use prism::{Image, Material, Threads, Vec2, Vec3};
use prism_scene::import::Location;
use prism_scene::import::gltf::read_gltf;
use prism_scene::{Overrides, load_str};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// A fresh folder for one test's files.
fn tmp(name: &str) -> PathBuf {
    common::tmp("gltf-alpha", name)
}

/// A document of one 2 × 2 quad in z = 0 facing +z (u along +x, Prism's v
/// along +y), its COLOR_0 `colors` where given, with `rest` (materials,
/// textures, images).
fn quad_doc(colors: Option<[[f32; 4]; 4]>, rest: Value) -> Value {
    let pos: [[f32; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
    let uvs: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let mut bin: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut add = |bytes: Vec<u8>, component: u32, kind: &str, count: usize| {
        views.push(json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len() }));
        bin.extend_from_slice(&bytes);
        accessors
            .push(json!({ "bufferView": views.len() - 1, "componentType": component, "type": kind, "count": count }));
        accessors.len() - 1
    };
    let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let p = add(f(pos.as_flattened()), 5126, "VEC3", 4);
    let n = add(f([[0.0f32, 0.0, 1.0]; 4].as_flattened()), 5126, "VEC3", 4);
    let t = add(f(uvs.as_flattened()), 5126, "VEC2", 4);
    let mut attributes = json!({ "POSITION": p, "NORMAL": n, "TEXCOORD_0": t });
    if let Some(c) = colors {
        attributes["COLOR_0"] = json!(add(f(c.as_flattened()), 5126, "VEC4", 4));
    }
    let idx = add([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect(), 5123, "SCALAR", 6);
    let uri = format!("data:application/octet-stream;base64,{}", base64(&bin));
    let mut doc = json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "byteLength": bin.len(), "uri": uri }],
        "bufferViews": views,
        "accessors": accessors,
        "meshes": [{ "primitives": [{ "attributes": attributes, "indices": idx, "material": 0 }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }],
    });
    for (k, v) in rest.as_object().unwrap() {
        doc[k] = v.clone();
    }
    doc
}

fn write_doc(dir: &Path, doc: &Value) -> PathBuf {
    let path = dir.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec_pretty(doc).unwrap()).unwrap();
    path
}

/// An RGBA PNG of `w × h` texels (row 0 at the top) in `dir`.
fn rgba_png(dir: &Path, name: &str, w: u32, h: u32, texel: impl Fn(u32, u32) -> [u8; 4]) -> String {
    image::RgbaImage::from_fn(w, h, |x, y| image::Rgba(texel(x, y))).save(dir.join(name)).unwrap();
    name.to_owned()
}

/// Loads `model.gltf` in `dir` in a scene of `extra` TOML.
fn load(dir: &Path, extra: &str) -> prism_scene::Loaded {
    let src = format!(
        "[camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = 30\n{extra}\n\
         [[objects]]\nname = \"model\"\ntype = \"mesh\"\nfile = \"model.gltf\"\n"
    );
    load_str(&src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn render(l: &prism_scene::Loaded) -> Image {
    prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0
}

/// The model's material's coverage and the material inside it.
fn alpha_of(l: &prism_scene::Loaded) -> (Alpha, &Material) {
    match l.scene.materials().last() {
        Some(Material::Alpha { alpha, inner }) => (*alpha, inner),
        other => panic!("{other:?}"),
    }
}

#[test]
fn alpha_mode_and_cutoff_reach_the_material() {
    let dir = tmp("modes");
    let with = |material: Value| {
        write_doc(&dir, &quad_doc(None, json!({ "materials": [material] })));
        load(&dir, "")
    };
    // OPAQUE, the default, ignores the alpha: no coverage at all.
    for m in
        [json!({}), json!({ "alphaMode": "OPAQUE", "pbrMetallicRoughness": { "baseColorFactor": [1, 1, 1, 0.2] } })]
    {
        let l = with(m);
        assert!(matches!(l.scene.materials().last(), Some(Material::MetallicRoughness(_))));
    }
    // MASK with its cutoff (0.5 by default); the coverage is the factor's alpha.
    for (cutoff, expected) in [(None, 0.5f32), (Some(0.3), 0.3)] {
        let mut m = json!({ "alphaMode": "MASK", "pbrMetallicRoughness": { "baseColorFactor": [1, 0.5, 1, 0.6] } });
        if let Some(c) = cutoff {
            m["alphaCutoff"] = json!(c);
        }
        let l = with(m);
        let (alpha, inner) = alpha_of(&l);
        assert_eq!((alpha.mode, alpha.cutoff, alpha.vertex_alpha), (AlphaMode::Mask, expected, true));
        let c = l.scene.textures()[alpha.coverage.0 as usize].eval(Vec2::new(0.3, 0.3), Vec3::ZERO);
        assert!((c.x - 0.6).abs() < 1e-6, "{c}");
        let Material::MetallicRoughness(mr) = inner else { panic!("{inner:?}") };
        let base = l.scene.textures()[mr.base_color.0 as usize].eval(Vec2::ZERO, Vec3::ZERO);
        assert_eq!(base, Vec3::new(1.0, 0.5, 1.0), "the alpha does not tint the colour");
    }
    let l = with(json!({ "alphaMode": "BLEND" }));
    assert_eq!(alpha_of(&l).0.mode, AlphaMode::Blend);
}

#[test]
fn bad_alpha_values_are_refused_at_their_json_path() {
    let dir = tmp("refused");
    for (material, path, says) in [
        (json!({ "alphaMode": "MASK", "alphaCutoff": -0.5 }), "materials[0].alphaCutoff", "must be finite and >= 0"),
        (json!({ "alphaMode": "CUTOUT" }), "materials[0].alphaMode", "must be OPAQUE, MASK or BLEND"),
        (json!({ "alphaMode": 3 }), "materials[0].alphaMode", ""),
        (json!({ "pbrMetallicRoughness": { "baseColorFactor": [1, 1, 1, 1.5] } }), "baseColorFactor[3]", "from 0 to 1"),
    ] {
        let e = read_gltf(&write_doc(&dir, &quad_doc(None, json!({ "materials": [material] })))).unwrap_err();
        let Location::Json(at) = &e.location else { panic!("{e}") };
        assert!(at.ends_with(path), "{e}");
        assert!(e.message.contains(says), "{e}");
    }
    // A cutoff without MASK is ignored, with one warning.
    let doc = quad_doc(None, json!({ "materials": [{ "alphaMode": "BLEND", "alphaCutoff": 0.2 }] }));
    let s = read_gltf(&write_doc(&dir, &doc)).unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert!(s.warnings[0].contains("alphaCutoff"), "{:?}", s.warnings);
}

/// The coverage multiplies the factor's alpha, the base texture's alpha
/// channel (read linear) and COLOR_0's alpha; an RGB base texture is opaque.
#[test]
fn the_coverage_is_factor_times_texture_times_vertex_alpha() {
    let dir = tmp("coverage");
    // The left half alpha 51 (0.2), the right 255.
    let file = rgba_png(&dir, "leaf.png", 16, 1, |x, _| if x < 8 { [255, 0, 0, 51] } else { [255, 0, 0, 255] });
    let colors = [[1.0, 1.0, 1.0, 0.5]; 4];
    let rest = json!({
        "materials": [{ "alphaMode": "MASK", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 1, 1, 0.8], "baseColorTexture": { "index": 0 } } }],
        "textures": [{ "source": 0 }],
        "images": [{ "uri": file }]
    });
    write_doc(&dir, &quad_doc(Some(colors), rest.clone()));
    let l = load(&dir, "");
    let (alpha, _) = alpha_of(&l);
    let tex = &l.scene.textures()[alpha.coverage.0 as usize];
    let at = |u: f32| tex.eval(Vec2::new(u, 0.5), Vec3::ZERO).x;
    assert!((at(0.25) - 0.8 * 51.0 / 255.0).abs() < 1e-6 && (at(0.75) - 0.8).abs() < 1e-6, "{} {}", at(0.25), at(0.75));
    // COLOR_0.a is kept as the mesh's `vertex_alpha`, and read by the material.
    let s = read_gltf(&dir.join("model.gltf")).unwrap();
    let names: Vec<&str> = s.meshes[0].attributes.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["vertex_color", "vertex_alpha"]);
    // Seen head-on: 0.8 × 0.5 = 0.4 < 0.5 on the right, the whole quad cut
    // out; without COLOR_0 the right half (0.8) is there and the left
    // (0.16) not.
    let view = "[render]\nwidth = 16\nheight = 16\nintegrator = \"raycast\"\nbackground = [0, 0, 1]\nambient = 1\n";
    let img = render(&load(&dir, view));
    assert!(img.pixels.iter().all(|c| (*c - Vec3::Z).abs().max_element() < 1e-6), "all cut out");
    write_doc(&dir, &quad_doc(None, rest));
    let img = render(&load(&dir, view));
    for y in 0..16 {
        for x in 0..16 {
            let c = img.get(x, y);
            // fov 30 from 3 away sees ±0.80 of the quad: every pixel on it.
            // (The bilinear alpha crosses the cutoff near u = 0.503, in pixel 8.)
            let blue = (c - Vec3::Z).abs().max_element() < 1e-6;
            if x != 8 {
                assert_eq!(blue, x < 8, "pixel ({x}, {y}) {c}");
            }
        }
    }
}

/// A MASK leaf over a white floor under a point light: the floor behind the
/// cut-out half is lit, behind the present half in shadow; seen through
/// the leaf's cut-out half, the floor shows.
#[test]
fn a_mask_leaf_shadows_as_its_shape_under_the_path_tracer() {
    let dir = tmp("shadow");
    let file = rgba_png(&dir, "leaf.png", 16, 1, |x, _| [0, 0, 0, if x < 8 { 0 } else { 255 }]);
    let rest = json!({
        "materials": [{ "alphaMode": "MASK", "doubleSided": true, "pbrMetallicRoughness": {
            "baseColorTexture": { "index": 0 }, "metallicFactor": 0 } }],
        "textures": [{ "source": 0 }],
        "images": [{ "uri": file }]
    });
    write_doc(&dir, &quad_doc(None, rest));
    // The leaf at z = 0 (x < 0 cut out), a floor at z = −1, a point light at z = 3 over the middle.
    let extra = "[render]\nwidth = 16\nheight = 16\nintegrator = \"path\"\nspp = 4\nmax_depth = 2\nbackground = 0\n\
         [[lights]]\ntype = \"point\"\nposition = [0, 0, 3]\nintensity = 9\nfalloff = \"inverse_square\"\n\
         [[objects]]\ntype = \"quad\"\norigin = [-4, -4, -1]\nedge_u = [8, 0, 0]\nedge_v = [0, 8, 0]\nmaterial = \"floor\"\n\
         [materials.floor]\ntype = \"diffuse\"\ncolor = 0.5\n";
    let img = render(&load(&dir, extra));
    // Through the left half: the floor lit by the light at the eye (its
    // shadow ray passes back through the cut-out), L = ρ/π · I·cos/d² with
    // cos = 4/d, at each pixel's centre; through the right half the black
    // leaf, which only reflects a little of the light.
    let (tan, mut left, mut right) = ((15.0f32).to_radians().tan(), 0.0, 0.0);
    for y in 0..16u32 {
        for x in 0..16u32 {
            let a = ((x as f32 + 0.5) / 8.0 - 1.0) * tan;
            let b = (1.0 - (y as f32 + 0.5) / 8.0) * tan;
            let dir = Vec3::new(a, b, -1.0);
            let d = (4.0 / -dir.z * dir).length();
            let expected = 0.5 / std::f32::consts::PI * 9.0 * 4.0 / (d * d * d);
            let c = img.get(x, y).x;
            if x < 7 {
                assert!((c - expected).abs() < 0.03 * expected, "pixel ({x}, {y}) {c}, expected {expected}");
                left += c;
            } else if x > 8 {
                right += c;
            }
        }
    }
    assert!(right < 0.5 * left, "the present half is the dark leaf: {right} vs {left}");
    // The floor's shadow: a floor point under the cut-out's middle is lit,
    // one under the present half's middle is not (through the scene's occlusion query).
    let l = load(&dir, extra);
    let lit = |x: f32| !l.scene.occluded(&prism::math::Ray::new(Vec3::new(x, 0.0, -0.999), Vec3::Z), 3.99);
    assert!(lit(-0.5) && !lit(0.5) && lit(1.8), "shadow has the leaf's shape");
}

/// Double-sided shading in glTF's convention: on the back every normal
/// (tangent, bitangent, normal) is reversed before lighting, so the back of
/// a normal-mapped sheet shades with the negated perturbed normal. Seen
/// from behind with camera and light reflected through the sheet's centre,
/// each pixel sees the dot products the front's mirrored pixel saw: the
/// two images are mirror images.
#[test]
fn the_back_of_a_double_sided_normal_map_shades_with_the_reversed_normal() {
    let dir = tmp("double-sided");
    // A constant normal texel tilting the normal towards +x and +y.
    let file = rgba_png(&dir, "n.png", 1, 1, |_, _| [200, 160, 220, 255]);
    for double_sided in [true, false] {
        let rest = json!({
            "materials": [{ "doubleSided": double_sided, "normalTexture": { "index": 0 },
                "pbrMetallicRoughness": { "metallicFactor": 0, "roughnessFactor": 0.5 } }],
            "textures": [{ "source": 0 }],
            "images": [{ "uri": file }]
        });
        write_doc(&dir, &quad_doc(None, rest));
        let view = |eye: f32, light: [f32; 3], up: f32| {
            let src = format!(
                "[render]\nwidth = 8\nheight = 8\nintegrator = \"path\"\nspp = 1\nsampling = \"grid\"\nmax_depth = 2\n\
                 [camera]\neye = [0, 0, {eye}]\nlook_at = [0, 0, 0]\nup = [0, {up}, 0]\nfov = 30\n\
                 [[lights]]\ntype = \"point\"\nposition = [{}, {}, {}]\nintensity = 4\n\
                 [[objects]]\nname = \"model\"\ntype = \"mesh\"\nfile = \"model.gltf\"\n",
                light[0], light[1], light[2]
            );
            render(&load_str(&src, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}")))
        };
        let front = view(3.0, [0.7, -0.4, 2.0], 1.0);
        let back = view(-3.0, [-0.7, 0.4, -2.0], -1.0);
        let mut lit = 0.0;
        for y in 0..8 {
            for x in 0..8 {
                let (f, b) = (front.get(7 - x, y), back.get(x, y));
                assert!((f - b).abs().max_element() <= 1e-4 * f.max_element().max(1e-3), "({x}, {y}): {f} vs {b}");
                lit += f.x;
            }
        }
        assert!(lit > 0.0, "lit");
    }
}

/// The TOML keys: `alpha_coverage`, `alpha_mode`, `alpha_cutoff` and the
/// `image_alpha` texture reach the material, convert back, and are
/// refused where they contradict each other.
#[test]
fn toml_alpha_keys_reach_the_material_and_convert_back() {
    let dir = tmp("toml");
    rgba_png(&dir, "leaf.png", 16, 1, |x, _| [10, 200, 10, if x < 8 { 0 } else { 204 }]);
    let src = "[camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n\
         [textures.leaf_alpha]\ntype = \"image_alpha\"\nfile = \"leaf.png\"\ntint = 0.5\n\
         [materials.leaf]\ntype = \"diffuse\"\ncolor = 0.5\nalpha_coverage = \"leaf_alpha\"\nalpha_mode = \"mask\"\nalpha_cutoff = 0.25\n\
         [materials.veil]\nalpha_coverage = 0.3\n\
         [[objects]]\ntype = \"sphere\"\nmaterial = \"leaf\"\n\
         [[objects]]\ntype = \"sphere\"\ncenter = [3, 0, 0]\nmaterial = \"veil\"\n";
    let path = dir.join("t.toml");
    std::fs::write(&path, src).unwrap();
    let l = prism_scene::load_file(&path, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let alphas: Vec<(Alpha, &Material)> = l
        .scene
        .materials()
        .iter()
        .filter_map(|m| match m {
            Material::Alpha { alpha, inner } => Some((*alpha, &**inner)),
            _ => None,
        })
        .collect();
    let [(leaf, leaf_inner), (veil, veil_inner)] = &alphas[..] else { panic!("{:?}", l.scene.materials()) };
    assert_eq!((leaf.mode, leaf.cutoff), (AlphaMode::Mask, 0.25));
    assert!(matches!(leaf_inner, Material::Diffuse(_)) && matches!(veil_inner, Material::Phong(_)));
    let t = &l.scene.textures()[leaf.coverage.0 as usize];
    let right = t.eval(Vec2::new(0.75, 0.5), Vec3::ZERO);
    assert!((right.x - 0.5 * 0.8).abs() < 1e-6 && t.eval(Vec2::new(0.25, 0.5), Vec3::ZERO).x == 0.0, "{right}");
    assert_eq!(veil.mode, AlphaMode::Blend, "blend by default");

    // `prism convert` keeps them.
    let out = dir.join("converted.toml");
    let text = prism_scene::convert_file(&path, &Overrides::default(), &out).unwrap_or_else(|e| panic!("{e}")).toml;
    for key in [
        "type = \"image_alpha\"",
        "alpha_coverage = \"leaf_alpha\"",
        "alpha_mode = \"mask\"",
        "alpha_cutoff = 0.25",
        "alpha_mode = \"blend\"",
    ] {
        assert!(text.contains(key), "{key} in\n{text}");
    }
    let again = load_str(&text, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(again.scene.materials(), l.scene.materials());

    for (bad, says) in [
        ("[materials.m]\nalpha_mode = \"mask\"\n", "without `alpha_coverage`"),
        ("[materials.m]\nalpha_coverage = 0.5\nalpha_cutoff = 0.2\n", "alpha mode is not `mask`"),
        ("[materials.m]\nalpha_coverage = 0.5\nalpha_mode = \"mask\"\nalpha_cutoff = -1\n", "alpha_cutoff"),
        ("[materials.m]\nalpha_coverage = 0.5\nalpha_mode = \"cutout\"\n", "alpha mode"),
        // A cut-out emitter's light samples need uvs to read a varying coverage at (a sphere has none).
        (
            "[textures.c]\ntype = \"checker2d\"\neven = 1\nodd = 0\n\
             [materials.m]\ntype = \"diffuse\"\nemission = 1\nalpha_coverage = \"c\"\nalpha_mode = \"mask\"\n",
            "varying alpha coverage needs a mesh with uvs or a quad",
        ),
    ] {
        let src = format!(
            "[camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n{bad}[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\n"
        );
        let e = load_str(&src, "t.toml", &dir, &Overrides::default()).err().unwrap_or_else(|| panic!("{bad} loads"));
        let msg = e.to_string();
        assert!(msg.contains(says) && msg.contains("t.toml:"), "{bad}: {msg}");
    }
}
