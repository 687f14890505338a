//! glTF 2.0 metallic-roughness materials through the importer, the build and
//! the path tracer: `COLOR_0`, `TANGENT` and MikkTSpace tangents, each
//! texture on its channel, textured emission and glTF-convention normal maps
//! rendered, and the shared sample models rendered (skipped where
//! `../shared` is absent).

mod common;
use common::base64;
use prism::{Image, Material, Threads};
use prism_scene::import::gltf::read_gltf;
use prism_scene::import::{ImageRef, Location};
use prism_scene::{Overrides, load_str};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// A fresh folder for one test's files.
fn tmp(name: &str) -> PathBuf {
    common::tmp("gltf-materials", name)
}

/// One buffer of accessors, each its own tightly packed view.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn add(&mut self, bytes: &[u8], component: u32, kind: &str, count: usize) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }));
        self.bin.extend_from_slice(bytes);
        self.accessors.push(json!({
            "bufferView": self.views.len() - 1, "componentType": component, "type": kind, "count": count
        }));
        self.accessors.len() - 1
    }

    fn floats<const N: usize>(&mut self, data: &[[f32; N]]) -> usize {
        let bytes: Vec<u8> = data.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
        self.add(&bytes, 5126, ["", "SCALAR", "VEC2", "VEC3", "VEC4"][N], data.len())
    }

    fn doc(&self, rest: Value) -> Value {
        let uri = format!("data:application/octet-stream;base64,{}", base64(&self.bin));
        let mut doc = json!({
            "asset": { "version": "2.0" },
            "buffers": [{ "byteLength": self.bin.len(), "uri": uri }],
            "bufferViews": self.views,
            "accessors": self.accessors,
            "nodes": [{ "mesh": 0 }],
            "scenes": [{ "nodes": [0] }],
        });
        for (k, v) in rest.as_object().unwrap() {
            doc[k] = v.clone();
        }
        doc
    }
}

/// A 2 × 2 quad in z = 0 facing +z; glTF uvs (v down) with u along +x and v
/// down the quad, so Prism's (v up) follow +x and +y.
const QUAD: [[f32; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
const UVS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];

/// The quad's attributes (POSITION, NORMAL, TEXCOORD_0 and `extra`) as a primitive.
fn quad_primitive(b: &mut Builder, extra: &[(&str, usize)], material: Option<usize>) -> Value {
    let pos = b.floats(&QUAD);
    let n = b.floats(&[[0.0f32, 0.0, 1.0]; 4]);
    let uv = b.floats(&UVS);
    let idx: Vec<u8> = [0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect();
    let idx = b.add(&idx, 5123, "SCALAR", 6);
    let mut attributes = json!({ "POSITION": pos, "NORMAL": n, "TEXCOORD_0": uv });
    for (k, a) in extra {
        attributes[*k] = json!(a);
    }
    let mut p = json!({ "attributes": attributes, "indices": idx });
    if let Some(m) = material {
        p["material"] = json!(m);
    }
    p
}

/// A PNG of `w × h` RGB texels (row 0 at the top) in `dir`.
fn png(dir: &Path, name: &str, w: u32, h: u32, texel: impl Fn(u32, u32) -> [u8; 3]) -> String {
    let img = image::RgbImage::from_fn(w, h, |x, y| image::Rgb(texel(x, y)));
    img.save(dir.join(name)).unwrap();
    name.to_owned()
}

fn write_doc(dir: &Path, doc: &Value) -> PathBuf {
    let path = dir.join("model.gltf");
    std::fs::write(&path, serde_json::to_vec_pretty(doc).unwrap()).unwrap();
    path
}

/// Renders the model in `dir` seen head-on from +z (the quad fills the
/// view), with the path tracer and `extra` TOML (lights, render keys).
fn render(dir: &Path, extra: &str) -> Image {
    let src = format!(
        "[render]\nwidth = 32\nheight = 32\nintegrator = \"path\"\nseed = 3\n{extra}\n\
         [camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = 30\n\n\
         [[objects]]\nname = \"model\"\ntype = \"mesh\"\nfile = \"model.gltf\"\n"
    );
    let l = load_str(&src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0
}

/// The mean of the red channel over columns `cols` of every row.
fn mean_red(img: &Image, cols: std::ops::Range<u32>) -> f32 {
    let n = (cols.len() as u32 * img.height) as f32;
    (0..img.height).flat_map(|y| cols.clone().map(move |x| (x, y))).map(|(x, y)| img.get(x, y).x).sum::<f32>() / n
}

#[test]
fn color_0_and_tangent_are_read() {
    let mut b = Builder::default();
    // COLOR_0 as normalized unsigned bytes with alpha, TANGENT with both handednesses.
    let rgba: Vec<u8> = [[255u8, 0, 0, 255], [0, 255, 0, 128], [0, 0, 255, 0], [51, 102, 255, 255]].concat();
    let mut color = b.add(&rgba, 5121, "VEC4", 4);
    b.accessors[color]["normalized"] = json!(true);
    let tangents = [[1.0f32, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, -1.0], [0.0, 1.0, 0.0, -1.0]];
    let tangent = b.floats(&tangents);
    let prim = quad_primitive(&mut b, &[("COLOR_0", color), ("TANGENT", tangent)], None);
    let doc = b.doc(json!({ "meshes": [{ "primitives": [prim] }] }));
    let dir = tmp("attributes");
    let s = read_gltf(&write_doc(&dir, &doc)).unwrap();
    let m = &s.meshes[0];
    // COLOR_0 is the mesh attribute `vertex_color`, three channels per vertex,
    // and its alpha (some below 1) `vertex_alpha`, one.
    let [colors, alpha] = &m.attributes[..] else { panic!("{:?}", m.attributes) };
    assert_eq!((alpha.name.as_str(), alpha.channels), ("vertex_alpha", 1));
    assert_eq!(alpha.values, [1.0, 128.0 / 255.0, 0.0, 1.0]);
    assert_eq!((colors.name.as_str(), colors.kind, colors.channels), ("vertex_color", prism::AttributeKind::Vertex, 3));
    let c = &colors.values;
    assert_eq!(c[0..3], [1.0, 0.0, 0.0]);
    assert!((c[9] - 0.2).abs() < 1e-6 && (c[10] - 0.4).abs() < 1e-6 && c[11] == 1.0, "{c:?}");
    assert_eq!(m.tangents.as_deref(), Some(&tangents[..]));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);

    // A colour out of [0, 1] and a tangent whose w is not ±1 are refused where they are.
    let mut b = Builder::default();
    color = b.floats(&[[0.5f32, 0.5, 1.5]; 4]);
    let prim = quad_primitive(&mut b, &[("COLOR_0", color)], None);
    let e = read_gltf(&write_doc(&dir, &b.doc(json!({ "meshes": [{ "primitives": [prim] }] })))).unwrap_err();
    assert_eq!(e.location, Location::Json("meshes[0].primitives[0].attributes.COLOR_0".into()), "{e}");
    assert!(e.message.contains("colours are from 0 to 1"), "{e}");
    let mut b = Builder::default();
    let tangent = b.floats(&[[1.0f32, 0.0, 0.0, 0.5]; 4]);
    let prim = quad_primitive(&mut b, &[("TANGENT", tangent)], None);
    let e = read_gltf(&write_doc(&dir, &b.doc(json!({ "meshes": [{ "primitives": [prim] }] })))).unwrap_err();
    assert_eq!(e.location, Location::Json("meshes[0].primitives[0].attributes.TANGENT".into()), "{e}");
    assert!(e.message.contains("w = 0.5"), "{e}");
}

#[test]
fn vertex_colours_tint_the_base_colour() {
    // A white rough dielectric quad under a white sky: its COLOR_0 of
    // (1, 0.25, 0.25) makes it red; without it, it is white.
    let dir = tmp("vertex-colours");
    let colour_of = |colored: bool| {
        let mut b = Builder::default();
        let extra = if colored { vec![("COLOR_0", b.floats(&[[1.0f32, 0.25, 0.25]; 4]))] } else { vec![] };
        let prim = quad_primitive(&mut b, &extra, Some(0));
        let materials = json!([{ "pbrMetallicRoughness": { "metallicFactor": 0.0 } }]);
        write_doc(&dir, &b.doc(json!({ "meshes": [{ "primitives": [prim] }], "materials": materials })));
        let img = render(&dir, "spp = 16\nmax_depth = 3\nbackground = 1.0\n");
        img.pixels.iter().sum::<prism::Vec3>() / img.pixels.len() as f32
    };
    let (red, white) = (colour_of(true), colour_of(false));
    assert!(red.x > 3.0 * red.y && (red.y - red.z).abs() < 0.02, "{red}");
    assert!((white.x - white.y).abs() < 0.02 && (red.x - white.x).abs() < 0.03, "{white} vs {red}");
}

/// A material with a normal texture of a constant texel `c` and the given extras.
fn normal_mapped(dir: &Path, c: [u8; 3], scale: f64) -> Value {
    let file = png(dir, "normal.png", 1, 1, |_, _| c);
    json!({
        "materials": [{
            "pbrMetallicRoughness": { "metallicFactor": 0.0, "roughnessFactor": 1.0 },
            "normalTexture": { "index": 0, "scale": scale }
        }],
        "textures": [{ "source": 0 }],
        "images": [{ "uri": file }]
    })
}

#[test]
fn mikktspace_tangents_where_a_normal_map_has_none() {
    let dir = tmp("mikktspace");
    // Prism's uvs run along +x and +y: MikkTSpace's tangent is +x, handedness +1.
    let mut b = Builder::default();
    let prim = quad_primitive(&mut b, &[], Some(0));
    let mut rest = normal_mapped(&dir, [128, 128, 255], 1.0);
    rest["meshes"] = json!([{ "primitives": [prim] }]);
    let s = read_gltf(&write_doc(&dir, &b.doc(rest.clone()))).unwrap();
    let t = s.meshes[0].tangents.as_ref().expect("MikkTSpace's tangents");
    assert_eq!(t.len(), 4, "one tangent per vertex where the corners agree");
    for v in t {
        assert!((v[0] - 1.0).abs() < 1e-6 && v[1].abs() < 1e-6 && v[2].abs() < 1e-6 && v[3] == 1.0, "{v:?}");
    }
    // Mirror the right half's uvs (u runs back down from the middle): the
    // vertices the two halves share are split, the mirrored ones get
    // handedness −1 and a tangent along −x.
    let mut b = Builder::default();
    let pos = b.floats(&[
        [-1.0f32, -1.0, 0.0],
        [0.0, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [-1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ]);
    let n = b.floats(&[[0.0f32, 0.0, 1.0]; 6]);
    let uv = b.floats(&[[0.0f32, 1.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]);
    let idx: Vec<u8> = [0u16, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4].iter().flat_map(|i| i.to_le_bytes()).collect();
    let idx = b.add(&idx, 5123, "SCALAR", 12);
    rest["meshes"] = json!([{ "primitives": [{
        "attributes": { "POSITION": pos, "NORMAL": n, "TEXCOORD_0": uv }, "indices": idx, "material": 0
    }] }]);
    let s = read_gltf(&write_doc(&dir, &b.doc(rest))).unwrap();
    let m = &s.meshes[0];
    let t = m.tangents.as_ref().unwrap();
    assert_eq!((m.positions.len(), t.len()), (8, 8), "the two shared vertices are split");
    for (tri, sign) in [(0, 1.0), (1, 1.0), (2, -1.0), (3, -1.0)] {
        for &i in &m.triangles[tri] {
            let v = t[i as usize];
            assert!(v[3] == sign && (v[0] - sign).abs() < 1e-5, "triangle {tri}: {v:?}");
        }
    }
}

#[test]
fn every_texture_is_read_and_nothing_is_warned_of() {
    let dir = tmp("textures");
    let mut b = Builder::default();
    let prim = quad_primitive(&mut b, &[], Some(0));
    for name in ["base.png", "mr.png", "emissive.png", "normal.png", "occlusion.png"] {
        png(&dir, name, 2, 2, |x, y| [40 * x as u8, 40 * y as u8, 200]);
    }
    let textures: Vec<Value> = (0..5).map(|i| json!({ "source": i })).collect();
    let images: Vec<Value> =
        ["base.png", "mr.png", "emissive.png", "normal.png", "occlusion.png"].map(|u| json!({ "uri": u })).to_vec();
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [prim] }],
        "materials": [{
            "pbrMetallicRoughness": {
                "baseColorTexture": { "index": 0 }, "metallicRoughnessTexture": { "index": 1 },
                "metallicFactor": 0.5, "roughnessFactor": 0.25
            },
            "emissiveTexture": { "index": 2 }, "emissiveFactor": [1, 0.5, 0.25],
            "normalTexture": { "index": 3, "scale": 0.5 }, "occlusionTexture": { "index": 4 },
            "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 4 }, "KHR_materials_ior": { "ior": 2 } }
        }],
        "textures": textures,
        "images": images,
        "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_materials_ior"]
    }));
    let path = write_doc(&dir, &doc);
    let s = read_gltf(&path).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let m = &s.materials[0];
    assert_eq!((m.emission, m.ior), ([4.0, 2.0, 1.0], 2.0));
    let pbr = m.pbr.as_ref().unwrap();
    assert_eq!((pbr.metallic, pbr.roughness, pbr.normal_scale), (0.5, 0.25, 0.5));
    let file = |r: &Option<ImageRef>| match r {
        Some(ImageRef::File(p)) => p.file_name().unwrap().to_string_lossy().into_owned(),
        other => panic!("{other:?}"),
    };
    assert_eq!(file(&pbr.metallic_roughness_texture), "mr.png");
    assert_eq!(file(&pbr.emissive_texture), "emissive.png");
    assert_eq!(file(&pbr.normal_texture), "normal.png");

    // Built: one metallic-roughness material whose parameters read their textures.
    let src = "[camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n[[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\n";
    let l = load_str(src, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let Some(Material::MetallicRoughness(mr)) = l.scene.materials().last() else { panic!("{:?}", l.scene.materials()) };
    assert!(mr.vertex_color && mr.normal_map.is_some() && mr.normal_scale == 0.5 && mr.ior == 2.0);
    assert_eq!(mr.metallic, mr.roughness, "one texture, glTF's packing");
    let tex = |id: prism::TextureId| &l.scene.textures()[id.0 as usize];
    // The metallic-roughness texture is read linear, tinted by [1, roughness, metallic]:
    // texel (0, 0) of the image, whose blue is 200/255.
    let at = |id, u: f32, v: f32| tex(id).eval(prism::Vec2::new(u, v), prism::Vec3::ZERO);
    let mrt = at(mr.metallic, 0.25, 0.75);
    assert!((mrt.z - 0.5 * 200.0 / 255.0).abs() < 1e-6 && mrt.y.abs() < 1e-6, "{mrt}");
    // The base colour is sRGB-decoded: 200/255 → 0.578.
    let base = at(mr.base_color, 0.25, 0.75);
    assert!((base.z - prism::image::srgb_to_linear(200.0 / 255.0)).abs() < 1e-6, "{base}");
    let e = mr.emission.expect("emits");
    assert!(e.two_sided && e.radiance == prism::Vec3::new(4.0, 2.0, 1.0));
}

#[test]
fn a_textured_emissive_model_is_no_longer_a_white_silhouette() {
    // emissiveFactor 1 × strength 2 × a texture whose left half is black and
    // right half white: the left of the image is dark, the right 2, the
    // mean well below the factor.
    let dir = tmp("emissive");
    let mut b = Builder::default();
    let prim = quad_primitive(&mut b, &[], Some(0));
    let file = png(&dir, "glow.png", 8, 1, |x, _| if x < 4 { [0; 3] } else { [255; 3] });
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [prim] }],
        "materials": [{
            "pbrMetallicRoughness": { "baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0.0 },
            "emissiveFactor": [1, 1, 1], "emissiveTexture": { "index": 0 },
            "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 2 } }
        }],
        "textures": [{ "source": 0 }],
        "images": [{ "uri": file }]
    }));
    write_doc(&dir, &doc);
    let img = render(&dir, "spp = 4\nmax_depth = 1\n");
    let (left, right) = (mean_red(&img, 0..8), mean_red(&img, 24..32));
    let mean = mean_red(&img, 0..32);
    assert!(left < 1e-3, "the emissive texture's dark texels are dark: {left}");
    assert!((right - 2.0).abs() < 0.02, "its white texels emit the factor times the strength: {right}");
    assert!(mean < 0.7 * 2.0, "no longer a silhouette at the factor's radiance: {mean}");

    // It lights what is around it as its texture says, by light samples
    // and by the rays that hit it: a diffuse floor in front of it (the lamp
    // out of view) is lit more under the white half, and by symmetry and
    // linearity the two halves' light adds up to that of an all-white lamp.
    let floor_halves = |texture: &dyn Fn(u32) -> [u8; 3]| {
        png(&dir, "glow.png", 8, 1, |x, _| texture(x));
        let src = "[render]\nwidth = 16\nheight = 16\nintegrator = \"path\"\nspp = 256\nmax_depth = 2\nseed = 5\n\
             [camera]\neye = [0, 3, 2.5]\nlook_at = [0, -1.2, 1.5]\nfov = 20\n\n\
             [[objects]]\nname = \"lamp\"\ntype = \"mesh\"\nfile = \"model.gltf\"\n\n\
             [[objects]]\ntype = \"quad\"\norigin = [-3, -1.2, 3]\nedge_u = [6, 0, 0]\nedge_v = [0, 0, -6]\n\
             material = \"white\"\n[materials.white]\ntype = \"diffuse\"\ncolor = 0.8\n";
        let l = load_str(src, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
        let img = prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0;
        (mean_red(&img, 0..8), mean_red(&img, 8..16))
    };
    let (l, r) = floor_halves(&|x| if x < 4 { [0; 3] } else { [255; 3] });
    let (lw, rw) = floor_halves(&|_| [255; 3]);
    assert!(r > 1.2 * l && l > 0.0, "the floor is lit more under the white half: {l} vs {r}");
    assert!(((l + r) - 0.5 * (lw + rw)).abs() < 0.03 * (lw + rw), "{l} + {r} vs an all-white lamp's {lw}, {rw}");
}

#[test]
fn a_normal_map_tilts_the_shading_normal_in_gltf_convention() {
    // A white rough dielectric quad facing +z whose normal map tilts the
    // normal 45° towards +x (texel (1 + sin, 1, 1 + cos)/2), lit by a
    // directional light from +x or −x at 45°: lit from the side it leans to,
    // it is brighter.
    let dir = tmp("normals");
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let texel = |n: [f32; 3]| n.map(|c| ((c + 1.0) * 0.5 * 255.0).round() as u8);
    let brightness = |n: [f32; 3], tangent_w: Option<f32>, light: [f32; 3]| {
        let mut b = Builder::default();
        let extra: Vec<(&str, usize)> = match tangent_w {
            Some(w) => vec![("TANGENT", b.floats(&[[1.0f32, 0.0, 0.0, w]; 4]))],
            None => vec![],
        };
        let prim = quad_primitive(&mut b, &extra, Some(0));
        let mut rest = normal_mapped(&dir, texel(n), 1.0);
        rest["meshes"] = json!([{ "primitives": [prim] }]);
        write_doc(&dir, &b.doc(rest));
        let l = format!(
            "spp = 4\nmax_depth = 2\n\n[[lights]]\ntype = \"directional\"\ndirection = [{}, {}, {}]\nintensity = 1\n",
            -light[0], -light[1], -light[2]
        );
        mean_red(&render(&dir, &l), 0..32)
    };
    let (towards, away) = ([h, 0.0, h], [-h, 0.0, h]);
    let tilted = [h, 0.0, h];
    let (a, b) = (brightness(tilted, None, towards), brightness(tilted, None, away));
    assert!(a > 3.0 * b, "MikkTSpace's frame, +X along u: {a} vs {b}");
    // +Y runs along the bitangent w·(n × t): with w = −1 a normal tilted to
    // +Y leans towards −y.
    let up = [0.0, h, h];
    let (from_up, from_down) = ([0.0, h, h], [0.0, -h, h]);
    let (a, b) = (brightness(up, Some(1.0), from_up), brightness(up, Some(1.0), from_down));
    assert!(a > 3.0 * b, "w = +1: {a} vs {b}");
    let (a, b) = (brightness(up, Some(-1.0), from_up), brightness(up, Some(-1.0), from_down));
    assert!(b > 3.0 * a, "w = −1: {a} vs {b}");
}

#[test]
fn a_thin_glass_pane_passes_its_base_colour_unbent() {
    // KHR_materials_transmission without a volume: a smooth pane of
    // transmission 1 in front of a white emitter passes (1 − f0)·base of its
    // light straight through (f0 = 0.04 head-on), and reflects nothing of a
    // black world.
    let dir = tmp("transmission");
    let mut b = Builder::default();
    let prim = quad_primitive(&mut b, &[], Some(0));
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [prim] }],
        "materials": [{
            "pbrMetallicRoughness": { "baseColorFactor": [1, 0.5, 0.25, 1], "metallicFactor": 0.0, "roughnessFactor": 0.0 },
            "extensions": { "KHR_materials_transmission": { "transmissionFactor": 1.0 } }
        }],
        "extensionsUsed": ["KHR_materials_transmission"]
    }));
    write_doc(&dir, &doc);
    let lamp = "spp = 64\nmax_depth = 3\n\n[materials.lamp]\ntype = \"diffuse\"\ncolor = 0\nemission = 1\n\
                emission_two_sided = true\n[[objects]]\ntype = \"quad\"\norigin = [-4, -4, -2]\nedge_u = [8, 0, 0]\n\
                edge_v = [0, 8, 0]\nmaterial = \"lamp\"\n";
    let img = render(&dir, lamp);
    let centre: Vec<prism::Vec3> =
        (12..20).flat_map(|y| (12..20).map(move |x| (x, y))).map(|(x, y)| img.get(x, y)).collect();
    let c = centre.iter().sum::<prism::Vec3>() / centre.len() as f32;
    let want = prism::Vec3::new(1.0, 0.5, 0.25) * 0.96;
    assert!((c - want).abs().max_element() < 0.01, "{c} vs {want}");
}

fn shared(rel: &str) -> Option<PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/gltf").join(rel);
    if path.is_file() {
        Some(path)
    } else {
        println!("skipped: {} is missing", path.display());
        None
    }
}

/// A shared model path-traced under a white sky from a corner.
fn render_shared(path: &Path) -> Image {
    let src = format!(
        "[render]\nwidth = 48\nheight = 48\nintegrator = \"path\"\nspp = 16\nmax_depth = 4\nbackground = 1.0\n\
         [camera]\neye = [1.6, 1.2, 2.0]\nlook_at = [0, 0, 0]\nfov = 40\n\n\
         [[objects]]\ntype = \"mesh\"\nfile = {:?}\n",
        path.display().to_string()
    );
    let l = load_str(&src, "t.toml", Path::new(""), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0
}

#[test]
fn shared_sample_models_render_their_materials() {
    // Box: baseColorFactor (0.8, 0, 0), glTF's default metallic 1 and
    // roughness 1: a rough red metal under a white sky reflects red, and
    // (Schlick's grazing term aside) no green or blue.
    if let Some(path) = shared("Box/Box.gltf") {
        let img = render_shared(&path);
        let centre = img.get(24, 24);
        assert!(centre.x > 0.2 && centre.x < 0.8 && centre.y < 0.25 * centre.x, "{centre}");
    }
    // BoxTextured: the Cesium logo (white, green, blue) on a rough dielectric:
    // the faces show green texels and white ones, not one flat colour.
    if let Some(path) = shared("BoxTextured/BoxTextured.gltf") {
        let img = render_shared(&path);
        let on_box: Vec<prism::Vec3> = img.pixels.iter().copied().filter(|c| c.min_element() < 0.99).collect();
        assert!(on_box.len() > 300, "{}", on_box.len());
        let green = on_box.iter().filter(|c| c.y > 1.3 * c.x && c.y > 1.3 * c.z).count();
        let white = on_box.iter().filter(|c| c.min_element() > 0.5).count();
        assert!(green > 20 && white > 20, "green {green}, white {white} of {}", on_box.len());
    }
}

#[test]
fn toml_metallic_roughness_keys_reach_the_material_and_convert_back() {
    let dir = tmp("toml");
    let src = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\
        [textures.packed]\ntype = \"constant\"\ncolor = [1, 0.3, 0.7]\n\
        [textures.normals]\ntype = \"constant\"\ncolor = [0.6, 0.5, 0.9]\n\
        [textures.glow]\ntype = \"checker2d\"\neven = 0\nodd = 1\nscale = 2\n\
        [materials.a]\ntype = \"metallic_roughness\"\ncolor = [0.9, 0.5, 0.2]\nmetallic = \"packed\"\n\
        roughness = \"packed\"\ntransmission = \"packed\"\nior = 1.7\nvertex_color = true\nnormal_map = \"normals\"\nnormal_scale = 0.5\n\
        emission = [2, 2, 2]\nemission_texture = \"glow\"\nopacity = 0.5\n\
        [materials.b]\ntype = \"metallic_roughness\"\n\
        [[objects]]\ntype = \"quad\"\norigin = [0, 0, 0]\nedge_u = [1, 0, 0]\nedge_v = [0, 1, 0]\nmaterial = \"a\"\n\
        [[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"b\"\n";
    let path = dir.join("mr.toml");
    std::fs::write(&path, src).unwrap();
    let check = |l: &prism_scene::Loaded| {
        let m = l.scene.materials();
        let tex = |id: prism::TextureId| l.scene.textures()[id.0 as usize].eval(prism::Vec2::ZERO, prism::Vec3::ZERO);
        let Material::Mask { inner, .. } = &m[0] else { panic!("{m:?}") };
        let (Material::MetallicRoughness(a), Material::MetallicRoughness(b)) = (&**inner, &m[1]) else {
            panic!("{m:?}")
        };
        // Metallic from the blue channel, roughness from the green; the base
        // times the vertex colour; the normal map the material's own.
        let brdf = a.bsdf(tex, prism::Vec3::new(0.5, 1.0, 1.0));
        assert_eq!((brdf.metallic, brdf.roughness, brdf.transmission, brdf.ior), (0.7, 0.3, 1.0, 1.7));
        assert_eq!(brdf.base_color, prism::Vec3::new(0.45, 0.5, 0.2));
        assert_eq!((a.normal_scale, tex(a.normal_map.unwrap())), (0.5, prism::Vec3::new(0.6, 0.5, 0.9)));
        assert_eq!(a.emission.map(|e| e.radiance), Some(prism::Vec3::splat(2.0)));
        assert!(a.emission_texture.is_some());
        // glTF's defaults: white, metallic 1, roughness 1, ior 1.5, no vertex colours.
        let brdf = b.bsdf(tex, prism::Vec3::ZERO);
        assert_eq!((brdf.base_color, brdf.metallic, brdf.roughness, brdf.ior), (prism::Vec3::ONE, 1.0, 1.0, 1.5));
        assert_eq!(brdf.transmission, 0.0);
        assert!(b.emission.is_none() && b.normal_map.is_none() && !b.vertex_color);
    };
    check(&prism_scene::load_file(&path, &Overrides::default()).unwrap());
    let out = dir.join("converted.toml");
    let converted = prism_scene::convert_file(&path, &Overrides::default(), &out).unwrap();
    std::fs::write(&out, &converted.toml).unwrap();
    check(&prism_scene::load_file(&out, &Overrides::default()).unwrap());

    // The emission's texture needs the emission it multiplies, and a textured
    // light needs uvs at its sampled points (a sphere has none).
    let bad = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[textures.t]\ntype = \"checker2d\"\neven = 0\nodd = 1\n\
               [materials.x]\ntype = \"metallic_roughness\"\nemission_texture = \"t\"\n";
    let e = load_str(bad, "t.toml", Path::new(""), &Overrides::default()).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("`emission_texture` without `emission`") && e.contains("t.toml:10:1"), "{e}");
    let sphere = bad.replace("emission_texture", "emission = 1\nemission_texture")
        + "[[objects]]\nname = \"ball\"\ntype = \"sphere\"\nradius = 1\nmaterial = \"x\"\n";
    let e = load_str(&sphere, "t.toml", Path::new(""), &Overrides::default()).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("ball") && e.contains("a textured emission needs a mesh with uvs or a quad"), "{e}");
}
