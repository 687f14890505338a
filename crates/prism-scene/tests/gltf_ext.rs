//! glTF scene and geometry extensions: `KHR_lights_punctual` (read, placed
//! and rendered at closed-form radiances), `KHR_mesh_quantization` (equal to
//! the float mesh), `KHR_draco_mesh_compression` (streams encoded here),
//! `KHR_texture_basisu` fallbacks, the bookkeeping of `extensionsRequired`
//! and `extensionsUsed`, corrupt textures refused with their JSON path, and
//! `[camera] file = ...` taking a file's camera.
//!
//! Why one long file: the sections share the document builder and the lit
//! floor, and each file under `tests/` is its own binary linking the whole
//! crate graph, so splitting it would add a link to every `cargo test`.

mod common;
use common::base64;
use draco_core::{
    DataType, EncoderBuffer, EncoderOptions, FaceIndex, GeometryAttributeType, MeshEncoder, PointAttribute,
};
use prism::{Image, Threads};
use prism_scene::import::gltf::parse_gltf;
use prism_scene::import::{ImportedScene, LightKind, Location};
use prism_scene::{Overrides, load_str};
use serde_json::{Value, json};
use std::f32::consts::PI;
use std::path::{Path, PathBuf};

/// A fresh folder for one test's files.
fn tmp(name: &str) -> PathBuf {
    common::tmp("gltf-ext", name)
}

/// One buffer of accessors, each its own tightly packed view.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    fn add(&mut self, bytes: &[u8], component: u32, kind: &str, count: usize) -> usize {
        let v = self.view(bytes);
        self.accessors.push(json!({ "bufferView": v, "componentType": component, "type": kind, "count": count }));
        self.accessors.len() - 1
    }

    fn floats<const N: usize>(&mut self, data: &[[f32; N]]) -> usize {
        let bytes: Vec<u8> = data.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
        self.add(&bytes, 5126, ["", "SCALAR", "VEC2", "VEC3", "VEC4"][N], data.len())
    }

    /// An accessor of integers of `component` (5120 to 5123), `normalized` or not.
    fn ints<const N: usize>(&mut self, data: &[[i32; N]], component: u32, normalized: bool) -> usize {
        let size = if component <= 5121 { 1 } else { 2 };
        // Each element padded to 4 bytes, as glTF requires of vertex attributes.
        let elem = (N * size).div_ceil(4) * 4;
        let mut bytes = Vec::new();
        for v in data {
            let start = bytes.len();
            for &x in v {
                match size {
                    1 => bytes.push(x as u8),
                    _ => bytes.extend_from_slice(&(x as u16).to_le_bytes()),
                }
            }
            bytes.resize(start + elem, 0);
        }
        let a = self.add(&bytes, component, ["", "SCALAR", "VEC2", "VEC3", "VEC4"][N], data.len());
        if elem != N * size {
            let v = self.accessors[a]["bufferView"].as_u64().unwrap() as usize;
            self.views[v]["byteStride"] = json!(elem);
        }
        if normalized {
            self.accessors[a]["normalized"] = json!(true);
        }
        a
    }

    fn indices(&mut self, idx: &[u16]) -> usize {
        let bytes: Vec<u8> = idx.iter().flat_map(|i| i.to_le_bytes()).collect();
        self.add(&bytes, 5123, "SCALAR", idx.len())
    }

    fn doc(&self, rest: Value) -> Value {
        let uri = format!("data:application/octet-stream;base64,{}", base64(&self.bin));
        let mut doc = json!({
            "asset": { "version": "2.0" },
            "buffers": [{ "byteLength": self.bin.len().max(1), "uri": uri }],
            "bufferViews": self.views,
            "accessors": self.accessors,
            "meshes": [],
            "nodes": [{ "mesh": 0 }],
            "scenes": [{ "nodes": [0] }],
        });
        for (k, v) in rest.as_object().unwrap() {
            doc[k] = v.clone();
        }
        doc
    }
}

fn parse(doc: &Value) -> Result<ImportedScene, prism_scene::import::ImportError> {
    parse_gltf(&serde_json::to_vec(doc).unwrap(), Path::new("t.gltf"))
}

fn parse_ok(doc: &Value) -> ImportedScene {
    parse(doc).unwrap_or_else(|e| panic!("{e}"))
}

/// The JSON path and message of a refusal.
fn refused(doc: &Value) -> (String, String) {
    match parse(doc) {
        Ok(_) => panic!("the document was read"),
        Err(e) => match e.location {
            Location::Json(p) => (p, e.message),
            other => panic!("not at a JSON path: {other:?}: {}", e.message),
        },
    }
}

/// A 20 × 20 floor at y = 0 facing +y, as a mesh of one triangle pair.
fn floor(b: &mut Builder) -> Value {
    let pos = b.floats(&[[-10.0f32, 0.0, 10.0], [10.0, 0.0, 10.0], [10.0, 0.0, -10.0], [-10.0, 0.0, -10.0]]);
    let n = b.floats(&[[0.0f32, 1.0, 0.0]; 4]);
    let idx = b.indices(&[0, 1, 2, 0, 2, 3]);
    json!({ "primitives": [{ "attributes": { "POSITION": pos, "NORMAL": n }, "indices": idx }] })
}

/// A document of the floor (node 0) and `lights`, placed by the nodes `light_nodes`.
fn lit_floor(lights: Value, light_nodes: Value) -> Value {
    let mut b = Builder::default();
    let mesh = floor(&mut b);
    let mut nodes = vec![json!({ "mesh": 0 })];
    nodes.extend(light_nodes.as_array().unwrap().iter().cloned());
    let roots: Vec<usize> = (0..nodes.len()).collect();
    b.doc(json!({
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": { "KHR_lights_punctual": { "lights": lights } },
        "meshes": [mesh],
        "nodes": nodes,
        "scenes": [{ "nodes": roots }],
    }))
}

fn write(dir: &Path, doc: &Value) {
    std::fs::write(dir.join("model.gltf"), serde_json::to_vec_pretty(doc).unwrap()).unwrap();
}

/// The floor of `dir/model.gltf` in white Lambert, seen straight down from
/// 5 above through a 1° view (so every pixel sees the point under the eye),
/// with nothing else lighting it.
fn render_floor(dir: &Path) -> Image {
    let src = "[render]\nwidth = 4\nheight = 4\nspp = 4\nintegrator = \"path\"\nmax_depth = 2\nbackground = 0\n\
               [camera]\neye = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\nfov = 1\n\n\
               [materials.white]\ntype = \"diffuse\"\ncolor = 1\n\n\
               [[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\nmaterial = \"white\"\n";
    let l = load_str(src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0
}

fn mean(img: &Image) -> [f32; 3] {
    let mut s = [0.0f32; 3];
    for y in 0..img.height {
        for x in 0..img.width {
            let c = img.get(x, y);
            s[0] += c.x;
            s[1] += c.y;
            s[2] += c.z;
        }
    }
    s.map(|v| v / (img.width * img.height) as f32)
}

fn close(a: f32, b: f32, rel: f32) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-12)
}

// ---- KHR_lights_punctual ----

#[test]
fn lights_are_read_with_their_nodes_and_in_watts() {
    let s = 0.5f32.sqrt();
    let doc = lit_floor(
        json!([
            { "type": "point", "color": [1.0, 0.5, 0.25], "intensity": 683.0, "name": "bulb" },
            { "type": "spot", "intensity": 10.0, "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.6 } },
            { "type": "directional", "intensity": 2.0 }
        ]),
        json!([
            { "name": "a", "translation": [1.0, 2.0, 3.0], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
            { "name": "b", "rotation": [-s, 0.0, 0.0, s], "extensions": { "KHR_lights_punctual": { "light": 1 } } },
            { "name": "c", "extensions": { "KHR_lights_punctual": { "light": 2 } } }
        ]),
    );
    let scene = parse_ok(&doc);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let l = &scene.lights;
    assert_eq!(l.len(), 3);
    assert_eq!((l[0].name.as_str(), l[0].node.as_str(), l[0].kind), ("bulb", "a", LightKind::Point));
    // 683 cd of (1, 0.5, 0.25) is 1 W/sr of it.
    assert_eq!(l[0].intensity, [1.0, 0.5, 0.25]);
    assert_eq!(&l[0].matrix[12..15], &[1.0, 2.0, 3.0]);
    assert_eq!(l[1].kind, LightKind::Spot { inner: 0.2, outer: 0.6 });
    assert!(close(l[1].intensity[0], 10.0 / 683.0, 1e-6));
    // The rotation turns +z to +y (column 2 of the matrix), so the light's forward −z points down.
    assert!(close(l[1].matrix[9], 1.0, 1e-6) && l[1].matrix[10].abs() < 1e-6, "{:?}", l[1].matrix);
    assert_eq!(l[2].kind, LightKind::Directional);
    assert!(close(l[2].intensity[2], 2.0 / 683.0, 1e-6));
}

#[test]
fn spot_defaults_and_range_warning() {
    let doc = lit_floor(
        json!([{ "type": "spot", "range": 5.0 }]),
        json!([{ "extensions": { "KHR_lights_punctual": { "light": 0 } } }]),
    );
    let scene = parse_ok(&doc);
    // innerConeAngle 0 and outerConeAngle π/4 by default; intensity 1 cd, white.
    assert_eq!(scene.lights[0].kind, LightKind::Spot { inner: 0.0, outer: std::f32::consts::FRAC_PI_4 });
    assert_eq!(scene.lights[0].intensity, [1.0 / 683.0; 3].map(|x: f64| x as f32));
    assert_eq!(scene.warnings.len(), 1, "{:?}", scene.warnings);
    assert!(scene.warnings[0].contains("range ignored"), "{:?}", scene.warnings);
}

#[test]
fn bad_lights_are_refused_at_their_json_path() {
    let place = json!([{ "extensions": { "KHR_lights_punctual": { "light": 0 } } }]);
    let cases = [
        (json!([{ "type": "area" }]), "extensions.KHR_lights_punctual.lights[0].type", "unknown light type"),
        (
            json!([{ "type": "point", "intensity": -1 }]),
            "extensions.KHR_lights_punctual.lights[0].intensity",
            "at least 0",
        ),
        (
            json!([{ "type": "point", "color": [1, 2, 0] }]),
            "extensions.KHR_lights_punctual.lights[0].color[1]",
            "from 0 to 1",
        ),
        (
            json!([{ "type": "spot", "spot": { "innerConeAngle": 0.8, "outerConeAngle": 0.5 } }]),
            "extensions.KHR_lights_punctual.lights[0].spot.innerConeAngle",
            "below outerConeAngle",
        ),
        (
            json!([{ "type": "spot", "spot": { "outerConeAngle": 2.0 } }]),
            "extensions.KHR_lights_punctual.lights[0].spot.outerConeAngle",
            "at most π/2",
        ),
        (json!([{ "type": "point", "range": 0 }]), "extensions.KHR_lights_punctual.lights[0].range", "greater than 0"),
    ];
    for (lights, path, text) in cases {
        let (at, msg) = refused(&lit_floor(lights, place.clone()));
        assert_eq!(at, path, "{msg}");
        assert!(msg.contains(text), "{msg}");
    }
    let (at, msg) =
        refused(&lit_floor(json!([]), json!([{ "extensions": { "KHR_lights_punctual": { "light": 3 } } }])));
    assert_eq!(at, "nodes[1].extensions.KHR_lights_punctual.light");
    assert!(msg.contains("does not exist"), "{msg}");
}

#[test]
fn a_point_light_renders_its_closed_form_radiance() {
    // I candela at height d over white Lambert: L = ρ·E/π with E = (I/683)/d².
    let (i, d) = (2000.0f32, 2.0f32);
    let dir = tmp("point");
    let doc = lit_floor(
        json!([{ "type": "point", "intensity": i, "color": [1.0, 0.5, 0.25] }]),
        json!([{ "translation": [0.0, d, 0.0], "extensions": { "KHR_lights_punctual": { "light": 0 } } }]),
    );
    write(&dir, &doc);
    let got = mean(&render_floor(&dir));
    let want = i / 683.0 / (d * d) / PI;
    for (c, tint) in [1.0, 0.5, 0.25].iter().enumerate() {
        assert!(close(got[c], want * tint, 1e-3), "channel {c}: {} against {}", got[c], want * tint);
    }
}

#[test]
fn a_directional_light_renders_its_closed_form_radiance() {
    // E lux straight down: L = ρ·(E/683)/π; tilted by 60°, half that.
    let e = 1000.0f32;
    for (tilt, cos) in [(0.0f32, 1.0f32), (60.0, 0.5)] {
        let dir = tmp(&format!("sun{tilt}"));
        // −90° about x turns −z down; then `tilt` about z leans it.
        let (h, t) = ((-PI / 4.0).sin_cos(), (tilt.to_radians() / 2.0).sin_cos());
        let q_x = [h.0, 0.0, 0.0, h.1];
        let q_z = [0.0, 0.0, t.0, t.1];
        let doc = lit_floor(
            json!([{ "type": "directional", "intensity": e }]),
            json!([
                { "rotation": q_z, "children": [2] },
                { "rotation": q_x, "extensions": { "KHR_lights_punctual": { "light": 0 } } }
            ]),
        );
        let mut doc = doc;
        doc["scenes"] = json!([{ "nodes": [0, 1] }]);
        write(&dir, &doc);
        let got = mean(&render_floor(&dir));
        let want = e / 683.0 / PI * cos;
        assert!(close(got[1], want, 1e-3), "tilt {tilt}: {} against {want}", got[1]);
    }
}

#[test]
fn a_spot_light_renders_full_inside_its_inner_cone_and_nothing_outside() {
    let (i, d) = (500.0f32, 2.0f32);
    let s = 0.5f32.sqrt();
    for (outer, lit) in [(0.3f32, true), (0.01, false)] {
        let dir = tmp(&format!("spot{lit}"));
        // Aimed 10° off the point under the eye, with an inner cone of 0.2 rad (11.5°)
        // or an outer one of 0.01 rad (nothing reaches that point).
        let lean = (10.0f32.to_radians() / 2.0).sin_cos();
        let doc = lit_floor(
            json!([{ "type": "spot", "intensity": i, "spot": { "innerConeAngle": (outer - 0.1).max(0.0), "outerConeAngle": outer } }]),
            json!([
                { "translation": [0.0, d, 0.0], "rotation": [0.0, 0.0, lean.0, lean.1], "children": [2] },
                { "rotation": [-s, 0.0, 0.0, s], "extensions": { "KHR_lights_punctual": { "light": 0 } } }
            ]),
        );
        let mut doc = doc;
        doc["scenes"] = json!([{ "nodes": [0, 1] }]);
        write(&dir, &doc);
        let got = mean(&render_floor(&dir))[0];
        let want = if lit { i / 683.0 / (d * d) / PI } else { 0.0 };
        assert!((got - want).abs() <= 1e-3 * want.max(1e-3), "outer {outer}: {got} against {want}");
    }
}

#[test]
fn the_model_view_uses_the_files_lights() {
    let dir = tmp("view");
    let doc = lit_floor(
        json!([{ "type": "point", "intensity": 100.0 }]),
        json!([{ "translation": [0.0, 3.0, 0.0], "extensions": { "KHR_lights_punctual": { "light": 0 } } }]),
    );
    write(&dir, &doc);
    let path = dir.join("model.gltf");
    let converted = prism_scene::convert_file(&path, &Overrides::default(), &dir.join("scene.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(!converted.toml.contains("type = \"directional\""), "{}", converted.toml);
    assert!(converted.toml.contains("intensity = 0.050876"), "{}", converted.toml);
    let l = prism_scene::load_file(&path, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    // The environment and the file's point light.
    assert_eq!(l.summary.lights, 2);
}

// ---- extension bookkeeping and KHR_texture_basisu ----

#[test]
fn required_extensions_prism_lacks_are_refused_by_name() {
    let mut b = Builder::default();
    let mesh = floor(&mut b);
    for (name, text) in [("KHR_texture_basisu", "KTX2"), ("EXT_foo", "EXT_foo")] {
        let doc = b.doc(json!({ "meshes": [mesh.clone()], "extensionsUsed": [name], "extensionsRequired": [name] }));
        let (at, msg) = refused(&doc);
        assert_eq!(at, "extensionsRequired[0]");
        assert!(msg.contains(name) && msg.contains(text), "{msg}");
    }
    // The ones Prism reads pass.
    let doc = b.doc(json!({
        "meshes": [mesh],
        "extensionsRequired": [
            "KHR_mesh_quantization",
            "KHR_draco_mesh_compression",
            "KHR_lights_punctual",
            "EXT_meshopt_compression",
            "KHR_meshopt_compression"
        ]
    }));
    parse_ok(&doc);
}

#[test]
fn used_extensions_prism_ignores_warn_once_each() {
    let mut b = Builder::default();
    let mut mesh = floor(&mut b);
    mesh["primitives"][0]["material"] = json!(0);
    let doc = b.doc(json!({
        "meshes": [mesh],
        "extensionsUsed": ["KHR_materials_foo", "KHR_animation_pointer", "KHR_mesh_quantization", "KHR_materials_foo"],
        "materials": [{ "extensions": { "KHR_materials_foo": {} } }, { "extensions": { "KHR_materials_foo": {} } }]
    }));
    let scene = parse_ok(&doc);
    let w = &scene.warnings;
    assert_eq!(w.iter().filter(|w| w.contains("KHR_materials_foo")).count(), 1, "{w:?}");
    assert_eq!(w.iter().filter(|w| w.contains("KHR_animation_pointer")).count(), 1, "{w:?}");
    assert!(w.iter().any(|w| w.contains("unanimated")), "{w:?}");
    assert!(!w.iter().any(|w| w.contains("KHR_mesh_quantization")), "{w:?}");
}

/// A 1 × 1 PNG of `rgb`.
fn png(rgb: [u8; 3]) -> Vec<u8> {
    let mut out = Vec::new();
    image::RgbImage::from_pixel(1, 1, image::Rgb(rgb))
        .write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
        .unwrap();
    out
}

/// The floor with a base colour texture `textures[0]` of images `images`.
fn textured(texture: Value, images: Value) -> Value {
    let mut b = Builder::default();
    let mut mesh = floor(&mut b);
    let uv = b.floats(&[[0.0f32, 0.0]; 4]);
    mesh["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(uv);
    mesh["primitives"][0]["material"] = json!(0);
    b.doc(json!({
        "meshes": [mesh],
        "extensionsUsed": ["KHR_texture_basisu"],
        "materials": [{ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }],
        "textures": [texture],
        "images": images,
    }))
}

fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!("data:{mime};base64,{}", base64(bytes))
}

#[test]
fn a_basisu_texture_with_a_png_fallback_reads_the_png() {
    let images = json!([
        { "uri": data_uri("image/ktx2", b"\xABKTX 20\xBB\r\n\x1A\n") },
        { "uri": data_uri("image/png", &png([255, 0, 0])) }
    ]);
    let doc = textured(json!({ "source": 1, "extensions": { "KHR_texture_basisu": { "source": 0 } } }), images);
    let scene = parse_ok(&doc);
    let m = &scene.materials[0];
    assert_eq!(m.base_texture_data.as_ref().map(|e| e.name.as_str()), Some("images[1]"));
    let w = &scene.warnings;
    assert_eq!(w.iter().filter(|w| w.contains("KHR_texture_basisu")).count(), 1, "{w:?}");
}

#[test]
fn a_basisu_only_texture_is_refused_at_its_path() {
    let images = json!([{ "uri": data_uri("image/ktx2", b"\xABKTX 20\xBB\r\n\x1A\n") }]);
    let doc = textured(json!({ "extensions": { "KHR_texture_basisu": { "source": 0 } } }), images);
    let (at, msg) = refused(&doc);
    assert_eq!(at, "textures[0].extensions.KHR_texture_basisu.source");
    assert!(msg.contains("KTX2") && msg.contains("fall back"), "{msg}");
}

// ---- corrupt textures ----

fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
        }
    }
    !c
}

/// A PNG whose header declares `w × h` and which holds a 1-pixel image's data.
fn png_declaring(w: u32, h: u32) -> Vec<u8> {
    let mut p = png([1, 2, 3]);
    // IHDR's data is at bytes 16..29 (after the signature, length and type); its CRC at 29..33.
    p[16..20].copy_from_slice(&w.to_be_bytes());
    p[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&p[12..29]);
    p[29..33].copy_from_slice(&crc.to_be_bytes());
    p
}

/// The build's error for the floor textured with `bytes` as a PNG.
fn texture_error(name: &str, bytes: &[u8]) -> String {
    let dir = tmp(name);
    let images = json!([{ "uri": data_uri("image/png", bytes) }]);
    write(&dir, &textured(json!({ "source": 0 }), images));
    let src = "[camera]\neye = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\n\n\
               [[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\n";
    match load_str(src, "t.toml", &dir, &Overrides::default()) {
        Ok(_) => panic!("the texture was read"),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn corrupt_textures_are_refused_naming_their_image() {
    let full = png([9, 9, 9]);
    let truncated = texture_error("truncated", &full[..full.len() - 20]);
    assert!(truncated.contains("images[0]"), "{truncated}");
    let huge = texture_error("huge", &png_declaring(100_000, 100_000));
    assert!(huge.contains("images[0]") && huge.contains("100000 × 100000"), "{huge}");
    let garbage = texture_error("garbage", b"\x89PNG\r\n\x1a\nnot a png at all");
    assert!(garbage.contains("images[0]"), "{garbage}");
}

// ---- KHR_mesh_quantization ----

/// The floor in float and as quantized accessors: positions as shorts,
/// normals as normalized bytes, uvs as normalized unsigned shorts, tangents
/// as normalized shorts; the node scales the positions back.
fn quantized_pair() -> (Value, Value) {
    let pos = [[-10.0f32, 0.0, 10.0], [10.0, 0.0, 10.0], [10.0, 0.0, -10.0], [-10.0, 0.0, -10.0]];
    let uv = [[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let tangent = [[1.0f32, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, -1.0], [1.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, -1.0]];
    let mut f = Builder::default();
    let (p, n, t, u) = (f.floats(&pos), f.floats(&[[0.0f32, 1.0, 0.0]; 4]), f.floats(&tangent), f.floats(&uv));
    let i = f.indices(&[0, 1, 2, 0, 2, 3]);
    let prim = json!({ "attributes": { "POSITION": p, "NORMAL": n, "TANGENT": t, "TEXCOORD_0": u }, "indices": i });
    let float = f.doc(json!({ "meshes": [{ "primitives": [prim] }] }));

    let mut q = Builder::default();
    // Positions ×0.5 in shorts (−20..20), scaled back by the node.
    let qp: Vec<[i32; 3]> = pos.iter().map(|v| v.map(|x| (x * 2.0) as i32)).collect();
    let p = q.ints(&qp, 5122, false);
    let n = q.ints(&[[0, 127, 0]; 4], 5120, true);
    let qt: Vec<[i32; 4]> = tangent.iter().map(|v| v.map(|x| (x * 32767.0) as i32)).collect();
    let t = q.ints(&qt, 5122, true);
    let qu: Vec<[i32; 2]> = uv.iter().map(|v| v.map(|x| (x * 65535.0) as i32)).collect();
    let u = q.ints(&qu, 5123, true);
    let i = q.indices(&[0, 1, 2, 0, 2, 3]);
    let prim = json!({ "attributes": { "POSITION": p, "NORMAL": n, "TANGENT": t, "TEXCOORD_0": u }, "indices": i });
    let quant = q.doc(json!({
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "meshes": [{ "primitives": [prim] }],
        "nodes": [{ "mesh": 0, "scale": [0.5, 0.5, 0.5] }],
    }));
    (float, quant)
}

#[test]
fn quantized_attributes_equal_their_float_version() {
    let (float, quant) = quantized_pair();
    let (f, q) = (parse_ok(&float), parse_ok(&quant));
    assert!(q.warnings.is_empty(), "{:?}", q.warnings);
    let (fm, qm) = (&f.meshes[0], &q.meshes[0]);
    assert_eq!(fm.normals, qm.normals);
    assert_eq!(fm.uvs, qm.uvs);
    assert_eq!(fm.tangents, qm.tangents);
    assert_eq!(fm.triangles, qm.triangles);
    // Positions are the shorts as they are; the node's scale makes them the float ones.
    for (a, b) in fm.positions.iter().zip(&qm.positions) {
        assert_eq!(a.map(|x| x * 2.0), *b);
    }
    assert_eq!(q.instances[0].matrix[0], 0.5);
}

#[test]
fn every_quantized_type_reads_per_the_specification() {
    // Signed normalized bytes: max(c / 127, −1); unsigned: c / 255; unnormalized: c.
    let mut b = Builder::default();
    let p = b.ints(&[[-128, 127, 0], [0, 0, 0], [1, 0, 0]], 5120, true);
    let u = b.ints(&[[255, 0], [3, 7], [0, 255]], 5121, false);
    let prim = json!({ "attributes": { "POSITION": p, "TEXCOORD_0": u } });
    let s = parse_ok(&b.doc(json!({ "meshes": [{ "primitives": [prim] }] })));
    let m = &s.meshes[0];
    assert_eq!(m.positions[0], [-1.0, 1.0, 0.0]);
    assert_eq!(m.positions[2], [1.0 / 127.0, 0.0, 0.0]);
    // TEXCOORD_0 flipped to v up: 1 − v.
    assert_eq!(m.uvs.as_ref().unwrap()[0], [255.0, 1.0]);
    assert_eq!(m.uvs.as_ref().unwrap()[1], [3.0, -6.0]);
    let mut b = Builder::default();
    let p = b.ints(&[[0, 0, 0], [65535, 0, 0], [0, 65535, 0]], 5123, true);
    let s = parse_ok(&b.doc(json!({ "meshes": [{ "primitives": [{ "attributes": { "POSITION": p } }] }] })));
    assert_eq!(s.meshes[0].positions[1], [1.0, 0.0, 0.0]);
}

#[test]
fn quantized_types_the_extension_does_not_allow_are_refused() {
    let tri = [[0, 0, 0], [1, 0, 0], [0, 1, 0]];
    // Unsigned normals, unnormalized normals, 32-bit positions.
    let cases: [(&str, u32, bool); 3] = [("NORMAL", 5121, true), ("NORMAL", 5122, false), ("POSITION", 5125, false)];
    for (attr, component, normalized) in cases {
        let mut b = Builder::default();
        let mut attrs = json!({ "POSITION": b.floats(&[[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]) });
        let a = if component == 5125 {
            let bytes: Vec<u8> = tri.iter().flatten().flat_map(|&x: &i32| (x as u32).to_le_bytes()).collect();
            b.add(&bytes, 5125, "VEC3", 3)
        } else {
            b.ints(&tri, component, normalized)
        };
        attrs[attr] = json!(a);
        let (at, msg) = refused(&b.doc(json!({ "meshes": [{ "primitives": [{ "attributes": attrs }] }] })));
        assert_eq!(at, format!("meshes[0].primitives[0].attributes.{attr}"), "{msg}");
        assert!(msg.contains("KHR_mesh_quantization"), "{msg}");
    }
}

#[test]
fn quantized_accessors_past_their_view_or_count_are_refused() {
    let mut b = Builder::default();
    let p = b.ints(&[[0, 0, 0], [1, 0, 0], [0, 1, 0]], 5122, false);
    b.accessors[p]["count"] = json!(4);
    let (at, msg) = refused(&b.doc(json!({ "meshes": [{ "primitives": [{ "attributes": { "POSITION": p } }] }] })));
    assert_eq!(at, format!("accessors[{p}]"));
    assert!(msg.contains("past the end"), "{msg}");
    let mut b = Builder::default();
    let p = b.ints(&[[0, 0, 0], [1, 0, 0], [0, 1, 0]], 5122, false);
    let n = b.ints(&[[0, 127, 0]; 2], 5120, true);
    let prim = json!({ "attributes": { "POSITION": p, "NORMAL": n } });
    let (at, msg) = refused(&b.doc(json!({ "meshes": [{ "primitives": [prim] }] })));
    assert_eq!(at, "meshes[0].primitives[0].attributes.NORMAL");
    assert!(msg.contains("has 2 elements"), "{msg}");
}

// ---- KHR_draco_mesh_compression ----

/// A Draco stream of the floor: positions, normals and uvs (floats), with
/// attribute ids 0, 1, 2, and its two triangles.
fn draco_floor() -> Vec<u8> {
    let pos = [[-10.0f32, 0.0, 10.0], [10.0, 0.0, 10.0], [10.0, 0.0, -10.0], [-10.0, 0.0, -10.0]];
    let mut mesh = draco_core::Mesh::new();
    let attribute = |kind, rows: &[Vec<f32>]| {
        let n = rows[0].len();
        let mut a = PointAttribute::new();
        a.init(kind, n as u8, DataType::Float32, false, rows.len());
        for (i, v) in rows.iter().flatten().enumerate() {
            a.buffer_mut().write(i * 4, &v.to_le_bytes());
        }
        a
    };
    mesh.add_attribute(attribute(GeometryAttributeType::Position, &pos.map(|p| p.to_vec())));
    mesh.add_attribute(attribute(GeometryAttributeType::Normal, &vec![vec![0.0, 1.0, 0.0]; 4]));
    let uv = [[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    mesh.add_attribute(attribute(GeometryAttributeType::TexCoord, &uv.map(|p| p.to_vec())));
    mesh.set_num_faces(2);
    mesh.set_face(FaceIndex(0), [0u32.into(), 1u32.into(), 2u32.into()]);
    mesh.set_face(FaceIndex(1), [0u32.into(), 2u32.into(), 3u32.into()]);
    let mut encoder = MeshEncoder::new();
    encoder.set_mesh(mesh);
    let mut buffer = EncoderBuffer::new();
    let mut options = EncoderOptions::new();
    // Lossless attributes, so the decoded mesh is the float one exactly.
    for att in 0..3 {
        options.set_attribute_quantization(att, 0);
    }
    encoder.encode(&options, &mut buffer).expect("encode");
    buffer.data().to_vec()
}

/// The floor as a Draco primitive over `stream`; the accessors have no buffer views.
fn draco_doc(stream: &[u8], count: usize) -> Value {
    let mut b = Builder::default();
    let v = b.view(stream);
    let acc = |kind: &str, n: usize| json!({ "componentType": 5126, "type": kind, "count": n });
    b.accessors = vec![acc("VEC3", count), acc("VEC3", count), acc("VEC2", count)];
    b.accessors.push(json!({ "componentType": 5123, "type": "SCALAR", "count": 6 }));
    let prim = json!({
        "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 },
        "indices": 3,
        "extensions": { "KHR_draco_mesh_compression": {
            "bufferView": v, "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 } } }
    });
    b.doc(json!({
        "extensionsUsed": ["KHR_draco_mesh_compression"],
        "extensionsRequired": ["KHR_draco_mesh_compression"],
        "meshes": [{ "primitives": [prim] }],
    }))
}

#[test]
fn a_draco_primitive_decodes_to_its_float_mesh() {
    let stream = draco_floor();
    let d = parse_ok(&draco_doc(&stream, 4));
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    let mut b = Builder::default();
    let mesh = floor(&mut b);
    let uv = b.floats(&[[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]);
    let mut mesh = mesh;
    mesh["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(uv);
    let f = parse_ok(&b.doc(json!({ "meshes": [mesh] })));
    let (dm, fm) = (&d.meshes[0], &f.meshes[0]);
    assert_eq!(dm.normals, fm.normals);
    // The decoder may order the points its own way: compare each triangle's corners.
    assert_eq!(dm.triangles.len(), 2);
    let corners = |m: &prism_scene::import::MeshData| {
        let mut c: Vec<([u32; 3], [u32; 2])> = m
            .triangles
            .iter()
            .flatten()
            .map(|&i| {
                (m.positions[i as usize].map(f32::to_bits), m.uvs.as_ref().unwrap()[i as usize].map(f32::to_bits))
            })
            .collect();
        c.sort_unstable();
        c
    };
    assert_eq!(corners(dm), corners(fm));
}

#[test]
fn a_corrupt_or_inflated_draco_stream_is_refused_at_its_path() {
    let stream = draco_floor();
    let at = "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView";
    for cut in [stream.len() / 2, 8, 3] {
        let (p, msg) = refused(&draco_doc(&stream[..cut], 4));
        assert_eq!(p, at, "{msg}");
        assert!(msg.contains("does not decode"), "{msg}");
    }
    let mut flipped = stream.clone();
    for b in flipped.iter_mut().skip(12) {
        *b ^= 0x5A;
    }
    let (p, msg) = refused(&draco_doc(&flipped, 4));
    assert_eq!(p, at, "{msg}");
    // A count the stream does not match.
    let (p, msg) = refused(&draco_doc(&stream, 5));
    assert!(p == at && msg.contains("decodes"), "{p}: {msg}");
    // Ten million points in a file of a hundred bytes are refused before decoding,
    // and a billion are refused as the accessor is read.
    let (p, msg) = refused(&draco_doc(&stream, 10_000_000));
    assert_eq!(p, "meshes[0].primitives[0].attributes.POSITION", "{msg}");
    assert!(msg.contains("per byte"), "{msg}");
    let (p, msg) = refused(&draco_doc(&stream, 1_000_000_000));
    assert_eq!(p, "accessors[0].count", "{msg}");
}

#[test]
fn a_draco_stream_naming_a_missing_attribute_is_refused() {
    let stream = draco_floor();
    let mut doc = draco_doc(&stream, 4);
    doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]["NORMAL"] = json!(9);
    let (p, msg) = refused(&doc);
    assert_eq!(p, "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.attributes.NORMAL");
    assert!(msg.contains("no attribute with id 9"), "{msg}");
}

// ---- [camera] file = "model.gltf" ----

/// The lit floor with two cameras: `top` 5 above looking straight down
/// (its +y towards −z), and an unnamed one at node `side`.
fn floor_with_cameras(dir: &Path) {
    let s = 0.5f32.sqrt();
    let mut doc = lit_floor(
        json!([{ "type": "directional", "intensity": 683.0 }]),
        json!([
            { "rotation": [-s, 0.0, 0.0, s], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
            { "name": "top-node", "translation": [0.0, 5.0, 0.0], "rotation": [-s, 0.0, 0.0, s], "camera": 0 },
            { "name": "side", "translation": [0.0, 1.0, 8.0], "camera": 1 }
        ]),
    );
    doc["cameras"] = json!([
        { "name": "top", "type": "perspective", "perspective": { "yfov": 0.5, "znear": 0.1 } },
        { "type": "orthographic", "orthographic": { "xmag": 2.0, "ymag": 2.0, "znear": 0.1, "zfar": 100.0 } }
    ]);
    write(dir, &doc);
}

fn render_with(dir: &Path, camera: &str) -> Result<Image, String> {
    let src = format!(
        "[render]\nwidth = 8\nheight = 8\nspp = 2\nintegrator = \"path\"\nmax_depth = 2\nbackground = 0\n\
         [camera]\n{camera}\n\n[materials.white]\ntype = \"diffuse\"\ncolor = 1\n\n\
         [[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\nmaterial = \"white\"\n"
    );
    let l = load_str(&src, "t.toml", dir, &Overrides::default()).map_err(|e| format!("{e:#}"))?;
    Ok(prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0)
}

#[test]
fn a_toml_camera_can_be_the_files_camera() {
    let dir = tmp("file-camera");
    floor_with_cameras(&dir);
    let explicit =
        render_with(&dir, "eye = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\nfov = 28.64788975654116").unwrap();
    for camera in
        ["file = \"model.gltf\"", "file = \"model.gltf\"\nname = \"top\"", "file = \"model.gltf\"\nname = \"top-node\""]
    {
        let from_file = render_with(&dir, camera).unwrap();
        for y in 0..8 {
            for x in 0..8 {
                let (a, b) = (from_file.get(x, y), explicit.get(x, y));
                assert!(
                    (a - b).abs().max_element() <= 1e-4 * b.max_element().max(1e-3),
                    "{camera}: ({x}, {y}) {a} vs {b}"
                );
            }
        }
    }
    // The floor seen from above under 1 W/m² straight down: 1/π everywhere.
    assert!(close(mean(&explicit)[0], 1.0 / PI, 1e-3), "{:?}", mean(&explicit));
    // The orthographic side camera sees the floor edge-on at its middle row and nothing above.
    let side = render_with(&dir, "file = \"model.gltf\"\nname = \"side\"").unwrap();
    assert_eq!(side.get(4, 0), prism::Vec3::ZERO);
}

#[test]
fn file_cameras_are_refused_clearly() {
    let dir = tmp("file-camera-errors");
    floor_with_cameras(&dir);
    let e = render_with(&dir, "file = \"model.gltf\"\nname = \"nope\"").unwrap_err();
    assert!(e.contains("no camera named `nope`") && e.contains("top") && e.contains("side"), "{e}");
    let e = render_with(&dir, "file = \"model.gltf\"\neye = [0, 1, 0]").unwrap_err();
    assert!(e.contains("both `file` and `eye`"), "{e}");
    let e = render_with(&dir, "file = \"model.gltf\"\naperture = 0.1").unwrap_err();
    assert!(e.contains("focus_distance"), "{e}");
    let e = render_with(&dir, "file = \"missing.gltf\"").unwrap_err();
    assert!(e.contains("missing.gltf"), "{e}");
    write(&dir, &lit_floor(json!([]), json!([])));
    let e = render_with(&dir, "file = \"model.gltf\"").unwrap_err();
    assert!(e.contains("places no camera"), "{e}");
}

#[test]
fn a_file_camera_converts_back_to_itself() {
    let dir = tmp("file-camera-convert");
    floor_with_cameras(&dir);
    let src =
        "[camera]\nfile = \"model.gltf\"\nname = \"top\"\n\n[[objects]]\ntype = \"mesh\"\nfile = \"model.gltf\"\n";
    std::fs::write(dir.join("scene.toml"), src).unwrap();
    let out = dir.join("out.toml");
    let c = prism_scene::convert_file(&dir.join("scene.toml"), &Overrides::default(), &out)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(c.toml.contains("[camera]\nfile = \"model.gltf\"\nname = \"top\"\n"), "{}", c.toml);
    std::fs::write(&out, &c.toml).unwrap();
    prism_scene::load_file(&out, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
}
