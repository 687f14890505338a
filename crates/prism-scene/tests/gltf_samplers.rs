//! glTF samplers, `texCoord` and `KHR_texture_transform` through the
//! importer, the build and a render: each sampler field read, bad enums
//! and missing uv sets refused at their JSON paths, the transform checked at
//! known texels in glTF's uv space, a texture on `TEXCOORD_1`, and the
//! Khronos TextureTransformTest model (skipped where assimp-testmodels is
//! not installed).

mod common;
use common::base64;
use prism::{Image, TexelFilter, Threads, Vec2, Vec3, Wrap};
use prism_scene::import::Location;
use prism_scene::import::gltf::read_gltf;
use prism_scene::{Overrides, load_str};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// A fresh folder for one test's files.
fn tmp(name: &str) -> PathBuf {
    common::tmp("gltf-samplers", name)
}

/// A 2 × 2 quad in z = 0 facing +z; glTF uvs (v down) with u along +x and v
/// down the quad, so glTF uv (0, 0) is the quad's top-left corner.
const QUAD: [[f32; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
const UVS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
/// The same, mirrored left to right.
const UVS_MIRRORED: [[f32; 2]; 4] = [[1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0]];

/// A document of the quad (with `TEXCOORD_1` where given) and material 0,
/// whose base colour texture info is `info` over `image.png`, with
/// `samplers` for texture 0's `sampler` (0) where not empty.
fn doc(uv1: Option<[[f32; 2]; 4]>, info: Value, samplers: Value) -> Value {
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut add = |bytes: Vec<u8>, component: u32, kind: &str, count: usize| {
        views.push(json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len() }));
        bin.extend_from_slice(&bytes);
        accessors
            .push(json!({ "bufferView": views.len() - 1, "componentType": component, "type": kind, "count": count }));
        accessors.len() - 1
    };
    let floats = |d: &[f32]| d.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let pos = add(floats(QUAD.as_flattened()), 5126, "VEC3", 4);
    let uv = add(floats(UVS.as_flattened()), 5126, "VEC2", 4);
    let mut attributes = json!({ "POSITION": pos, "TEXCOORD_0": uv });
    if let Some(uv1) = uv1 {
        attributes["TEXCOORD_1"] = json!(add(floats(uv1.as_flattened()), 5126, "VEC2", 4));
    }
    let idx = add([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()).collect(), 5123, "SCALAR", 6);
    let mut texture = json!({ "source": 0 });
    if samplers.as_array().is_some_and(|s| !s.is_empty()) {
        texture["sampler"] = json!(0);
    }
    json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(&bin)) }],
        "bufferViews": views,
        "accessors": accessors,
        "meshes": [{ "primitives": [{ "attributes": attributes, "indices": idx, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "baseColorTexture": info, "metallicFactor": 0 } }],
        "textures": [texture],
        "images": [{ "uri": "image.png" }],
        "samplers": samplers,
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }],
    })
}

/// Writes `doc` and a `w × h` PNG of `texel(x, y)` (row 0 at the top) into a fresh `dir`.
fn write(name: &str, doc: &Value, w: u32, h: u32, texel: impl Fn(u32, u32) -> [u8; 3]) -> PathBuf {
    let dir = tmp(name);
    image::RgbImage::from_fn(w, h, |x, y| image::Rgb(texel(x, y))).save(dir.join("image.png")).unwrap();
    std::fs::write(dir.join("model.gltf"), serde_json::to_vec_pretty(doc).unwrap()).unwrap();
    dir
}

/// The albedo of the model in `dir` seen head on, the quad filling a
/// `size × size` image.
fn albedo(dir: &Path, size: u32) -> Image {
    let src = format!(
        "[render]\nwidth = {size}\nheight = {size}\nspp = 1\nintegrator = \"debug-albedo\"\n\
         [camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = {}\n\n\
         [[objects]]\nname = \"model\"\ntype = \"mesh\"\nfile = \"model.gltf\"\n",
        2.0 * (1.0f64 / 3.0).atan().to_degrees()
    );
    let l = load_str(&src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0
}

const NEAREST_CLAMP: [u32; 4] = [9728, 9728, 33071, 33071];

fn sampler([mag, min, s, t]: [u32; 4]) -> Value {
    json!([{ "magFilter": mag, "minFilter": min, "wrapS": s, "wrapT": t }])
}

/// A 4 × 4 image whose texel (x, y) has red 60·x and green 60·y.
fn grid(x: u32, y: u32) -> [u8; 3] {
    [(60 * x) as u8, (60 * y) as u8, 255]
}

/// The texel (x, y) of [`grid`] the albedo at pixel `p` shows (by its sRGB-decoded red and green).
fn texel_of(img: &Image, p: (u32, u32)) -> (u32, u32) {
    let c = img.get(p.0, p.1);
    let un = |v: f32| {
        let s = if v <= 0.003_130_8 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
        (s * 255.0 / 60.0).round() as u32
    };
    (un(c.x), un(c.y))
}

#[test]
fn every_sampler_field_is_read() {
    let cases = [
        (
            [9728, 9987, 33648, 33071],
            (TexelFilter::Nearest, TexelFilter::Linear, Some(TexelFilter::Linear)),
            [Wrap::Mirror, Wrap::Clamp],
        ),
        (
            [9729, 9984, 10497, 33648],
            (TexelFilter::Linear, TexelFilter::Nearest, Some(TexelFilter::Nearest)),
            [Wrap::Repeat, Wrap::Mirror],
        ),
        (
            [9729, 9985, 33071, 10497],
            (TexelFilter::Linear, TexelFilter::Linear, Some(TexelFilter::Nearest)),
            [Wrap::Clamp, Wrap::Repeat],
        ),
        (
            [9728, 9986, 10497, 10497],
            (TexelFilter::Nearest, TexelFilter::Nearest, Some(TexelFilter::Linear)),
            [Wrap::Repeat, Wrap::Repeat],
        ),
        ([9729, 9729, 10497, 10497], (TexelFilter::Linear, TexelFilter::Linear, None), [Wrap::Repeat; 2]),
        ([9729, 9728, 10497, 10497], (TexelFilter::Linear, TexelFilter::Nearest, None), [Wrap::Repeat; 2]),
    ];
    for (k, (fields, (mag, min, mip), wrap)) in cases.into_iter().enumerate() {
        let dir = write(&format!("fields{k}"), &doc(None, json!({ "index": 0 }), sampler(fields)), 2, 2, grid);
        let s = read_gltf(&dir.join("model.gltf")).unwrap();
        let got = s.materials[0].sampler("baseColorTexture");
        assert_eq!((got.mag, got.min, got.mip, got.wrap, got.uv_set), (mag, min, mip, wrap, 0), "{fields:?}");
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    }
    // No sampler, or one without filters: repeat, and trilinear (the
    // specification leaves "auto" filtering to the renderer).
    for (k, samplers) in [json!([]), json!([{}])].into_iter().enumerate() {
        let dir = write(&format!("auto{k}"), &doc(None, json!({ "index": 0 }), samplers), 2, 2, grid);
        let got = read_gltf(&dir.join("model.gltf")).unwrap().materials[0].sampler("baseColorTexture");
        assert_eq!((got.mag, got.min, got.mip), (TexelFilter::Linear, TexelFilter::Linear, Some(TexelFilter::Linear)));
        assert_eq!(got.wrap, [Wrap::Repeat; 2]);
    }
}

#[test]
fn bad_sampler_enums_are_refused_at_their_json_paths() {
    for (fields, path, says) in [
        ([9728, 9728, 12345, 33071], "samplers[0].wrapS", "12345 is not a glTF wrap mode"),
        ([9728, 9728, 33071, 10496], "samplers[0].wrapT", "10496 is not a glTF wrap mode"),
        ([9984, 9728, 33071, 33071], "samplers[0].magFilter", "9984 is not a glTF magFilter"),
        ([9728, 9988, 33071, 33071], "samplers[0].minFilter", "9988 is not a glTF minFilter"),
    ] {
        let dir = write("bad", &doc(None, json!({ "index": 0 }), sampler(fields)), 2, 2, grid);
        let e = read_gltf(&dir.join("model.gltf")).unwrap_err();
        assert_eq!(e.location, Location::Json(path.into()), "{e}");
        assert!(e.message.contains(says), "{e}");
    }
}

/// The extension's own example ("the lower left quadrant of the source
/// image, rotated clockwise 90°": offset (0, 1), rotation π/2, scale ½) in
/// glTF's uv space, where u' = cos·u + sin·v, v' = −sin·u + cos·v: the
/// quad's quarters show texels (0, 3), (0, 2) over (1, 3), (1, 2).
#[test]
fn the_texture_transform_shows_the_lower_left_quadrant_turned_clockwise() {
    let info = json!({ "index": 0, "extensions": { "KHR_texture_transform": {
        "offset": [0, 1], "rotation": std::f64::consts::FRAC_PI_2, "scale": [0.5, 0.5] } } });
    let dir = write("transform", &doc(None, info, sampler(NEAREST_CLAMP)), 4, 4, grid);
    let s = read_gltf(&dir.join("model.gltf")).unwrap();
    // In Prism's uv (v up): glTF (u, v) = (0.25, 0.25) is Prism (0.25, 0.75) and
    // goes to glTF (0.125, 0.875), Prism (0.125, 0.125).
    let t = s.materials[0].sampler("baseColorTexture").transform;
    assert!((t.transform_point2(Vec2::new(0.25, 0.75)) - Vec2::new(0.125, 0.125)).length() < 1e-6);
    let img = albedo(&dir, 16);
    let quarters = [(4, 4), (12, 4), (4, 12), (12, 12)].map(|p| texel_of(&img, p));
    assert_eq!(quarters, [(0, 3), (0, 2), (1, 3), (1, 2)]);
    // Without the extension the quarters are the image's own.
    let dir = write("untransformed", &doc(None, json!({ "index": 0 }), sampler(NEAREST_CLAMP)), 4, 4, grid);
    let img = albedo(&dir, 16);
    assert_eq!([(2, 2), (14, 2), (2, 14)].map(|p| texel_of(&img, p)), [(0, 0), (3, 0), (0, 3)]);
}

/// A texture on `TEXCOORD_1` (here the first set mirrored) reads the second
/// set, by `texCoord` or by the extension's `texCoord`, which overrides it.
#[test]
fn a_texture_on_texcoord_1_reads_the_second_set() {
    let halves = |x: u32, _: u32| if x == 0 { [255, 0, 0] } else { [0, 255, 0] };
    let left = |info: Value, name: &str| {
        let d = write(name, &doc(Some(UVS_MIRRORED), info, sampler(NEAREST_CLAMP)), 2, 1, halves);
        let c = albedo(&d, 8).get(1, 4);
        if c.x > 0.5 { "red" } else { "green" }
    };
    assert_eq!(left(json!({ "index": 0 }), "set0"), "red");
    assert_eq!(left(json!({ "index": 0, "texCoord": 1 }), "set1"), "green");
    let ext = |set: u32| json!({ "KHR_texture_transform": { "texCoord": set } });
    assert_eq!(left(json!({ "index": 0, "texCoord": 0, "extensions": ext(1) }), "override1"), "green");
    assert_eq!(left(json!({ "index": 0, "texCoord": 1, "extensions": ext(0) }), "override0"), "red");
    let dir = write("read", &doc(Some(UVS_MIRRORED), json!({ "index": 0, "texCoord": 1 }), json!([])), 2, 1, halves);
    let s = read_gltf(&dir.join("model.gltf")).unwrap();
    assert_eq!(s.meshes[0].uvs1.as_deref().map(|u| u[0]), Some([1.0, 0.0]), "v flipped to v up");
    assert_eq!(s.materials[0].sampler("baseColorTexture").uv_set, 1);
}

/// glTF 3.9.2: a primitive MUST have the uv set its material's textures
/// name; one that lacks it is refused at the `texCoord` asking for it.
#[test]
fn a_texcoord_the_primitive_lacks_is_refused() {
    let dir = write("lacks", &doc(None, json!({ "index": 0, "texCoord": 1 }), json!([])), 2, 1, grid);
    let e = read_gltf(&dir.join("model.gltf")).unwrap_err();
    assert_eq!(e.location, Location::Json("materials[0].pbrMetallicRoughness.baseColorTexture.texCoord".into()));
    assert!(e.message.contains("TEXCOORD_1") && e.message.contains("meshes[0].primitives[0]"), "{e}");
    let info = json!({ "index": 0, "extensions": { "KHR_texture_transform": { "texCoord": 3 } } });
    let e = read_gltf(&write("lacks3", &doc(Some(UVS), info, json!([])), 2, 1, grid).join("model.gltf")).unwrap_err();
    assert_eq!(
        e.location,
        Location::Json(
            "materials[0].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform.texCoord".into()
        )
    );
}

/// The Khronos TextureTransformTest model: where offsets work the top row
/// shows its check marks' colours (green, blue, cyan), not the yellow
/// "not supported" quadrant of UV.png.
#[test]
fn the_khronos_texture_transform_test_shows_no_not_supported_marker() {
    let model = Path::new("/usr/share/assimp/models/glTF2/textureTransform/TextureTransformTest.gltf");
    if !model.is_file() {
        eprintln!("skipped: {} is absent (package assimp-testmodels)", model.display());
        return;
    }
    let src = format!(
        "[render]\nwidth = 72\nheight = 48\nspp = 1\nintegrator = \"debug-albedo\"\n\
         [camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 27\n\n\
         [[objects]]\nname = \"model\"\ntype = \"mesh\"\nfile = {:?}\n",
        model.display().to_string()
    );
    let l = load_str(&src, "t.toml", Path::new("."), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let img = prism::render(&l.scene, &l.settings, &Threads::new(2).unwrap()).expect("render").0;
    // 20 pixels per unit: the top quads are centred at x = −1.1, 0, 1.1, y = 0.55;
    // a point 0.35 left of and above each centre is background, not check mark.
    let at = |x: f32, y: f32| img.get((36.0 + 20.0 * x) as u32, (24.0 - 20.0 * y) as u32);
    let dominant = |c: Vec3| {
        let [r, g, b] = c.to_array();
        match () {
            _ if r > 0.4 && g > 0.4 && b < 0.2 => "yellow",
            _ if g > 0.2 && b > 0.2 && r < 0.1 => "cyan",
            _ if g > 0.2 && r < 0.1 => "green",
            _ if b > 0.2 && r < 0.1 => "blue",
            _ => "other",
        }
    };
    let top = [-1.1, 0.0, 1.1].map(|x| dominant(at(x - 0.35, 0.9)));
    assert_eq!(top, ["green", "blue", "cyan"]);
}
