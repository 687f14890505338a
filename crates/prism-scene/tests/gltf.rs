//! glTF 2.0 import: the shared sample models, hand-made files for each feature,
//! and one malformed file per refusal, each asserting where the error points.
//!
//! Why one long file: its cases share the document builders at the top, and
//! each file under `tests/` is its own binary that links the whole crate
//! graph; the cases read one at a time, grouped as the importer's features are.

mod common;
use common::base64;
use prism_scene::import::gltf::read_gltf;
use prism_scene::import::{ImportError, ImportedScene, Location};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------- helpers

/// A fresh folder for one test's files.
fn tmp(name: &str) -> PathBuf {
    common::tmp("gltf-tests", name)
}

/// Builds one binary buffer with its buffer views and accessors.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], stride: Option<usize>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(s) = stride {
            v["byteStride"] = json!(s);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    fn accessor(&mut self, view: usize, offset: usize, component: u32, kind: &str, count: usize) -> usize {
        self.accessors.push(json!({
            "bufferView": view, "byteOffset": offset, "componentType": component, "type": kind, "count": count
        }));
        self.accessors.len() - 1
    }

    fn floats<const N: usize>(&mut self, data: &[[f32; N]]) -> usize {
        let bytes: Vec<u8> = data.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
        let v = self.view(&bytes, None);
        self.accessor(v, 0, 5126, ["", "SCALAR", "VEC2", "VEC3"][N], data.len())
    }

    fn indices(&mut self, data: &[u32], component: u32) -> usize {
        let bytes: Vec<u8> = match component {
            5121 => data.iter().map(|&i| i as u8).collect(),
            5123 => data.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(),
            _ => data.iter().flat_map(|&i| i.to_le_bytes()).collect(),
        };
        let v = self.view(&bytes, None);
        self.accessor(v, 0, component, "SCALAR", data.len())
    }

    /// The document with `rest`'s keys, its buffer given by `buffer` (a JSON object).
    fn doc_with(&self, buffer: Value, rest: Value) -> Value {
        let mut doc = json!({
            "asset": { "version": "2.0" },
            "buffers": [buffer],
            "bufferViews": self.views,
            "accessors": self.accessors,
        });
        for (k, v) in rest.as_object().unwrap() {
            doc[k] = v.clone();
        }
        doc
    }

    /// The document with its buffer embedded as a base64 data URI.
    fn doc(&self, rest: Value) -> Value {
        let uri = format!("data:application/octet-stream;base64,{}", base64(&self.bin));
        self.doc_with(json!({ "byteLength": self.bin.len(), "uri": uri }), rest)
    }
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn write_json(dir: &Path, name: &str, doc: &Value) -> PathBuf {
    write(dir, name, serde_json::to_string_pretty(doc).unwrap().as_bytes())
}

/// A GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded) if any.
fn glb(doc: &Value, bin: Option<&[u8]>) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut chunks = Vec::new();
    chunks.extend((json.len() as u32).to_le_bytes());
    chunks.extend(b"JSON");
    chunks.extend(&json);
    if let Some(bin) = bin {
        let mut bin = bin.to_vec();
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        chunks.extend((bin.len() as u32).to_le_bytes());
        chunks.extend(b"BIN\0");
        chunks.extend(&bin);
    }
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((12 + chunks.len() as u32).to_le_bytes());
    out.extend(chunks);
    out
}

/// Reads a document written to a fresh folder.
fn read_doc(name: &str, doc: &Value) -> Result<ImportedScene, ImportError> {
    let dir = tmp(name);
    read_gltf(&write_json(&dir, &format!("{name}.gltf"), doc))
}

/// Asserts that reading `doc` fails at JSON path `at` with a message containing `phrase`.
fn refused(name: &str, doc: &Value, at: &str, phrase: &str) {
    let e = read_doc(name, doc).expect_err("the file should be refused");
    assert_eq!(e.location, Location::Json(at.into()), "{e}");
    assert!(e.message.contains(phrase), "{e:?} lacks {phrase:?}");
    assert!(e.to_string().contains(&format!("at {at}: ")), "{e}");
}

/// The point `p` under the column-major matrix `m`.
fn apply(m: &[f32; 16], p: [f32; 3]) -> [f32; 3] {
    let mut out = [0.0; 3];
    for (r, o) in out.iter_mut().enumerate() {
        *o = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
    }
    out
}

fn close(a: [f32; 3], b: [f32; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
}

/// World-space bounds of every instance.
fn world_bounds(s: &ImportedScene) -> ([f32; 3], [f32; 3]) {
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for inst in &s.instances {
        for &p in &s.meshes[inst.mesh].positions {
            let q = apply(&inst.matrix, p);
            for k in 0..3 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
    }
    (lo, hi)
}

const QUAD: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
const QUAD_TRIS: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// A builder holding an indexed quad (accessors 0: POSITION, 1: indices) and one
/// mesh whose primitive uses them.
fn quad() -> (Builder, Value) {
    let mut b = Builder::default();
    let pos = b.floats(&QUAD);
    let idx = b.indices(&QUAD_TRIS, 5123);
    let meshes = json!([{ "name": "quad", "primitives": [{ "attributes": { "POSITION": pos }, "indices": idx }] }]);
    (b, meshes)
}

/// A quad placed by one node, with `edit` applied to the document before writing.
fn quad_doc(edit: impl FnOnce(&mut Value)) -> Value {
    let (b, meshes) = quad();
    let mut doc = b.doc(json!({ "meshes": meshes, "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }] }));
    edit(&mut doc);
    doc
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

// ---------------------------------------------------------------- shared models

#[test]
fn box_with_embedded_buffer_and_matrix_hierarchy() {
    let Some(path) = shared("Box/Box.gltf") else { return };
    let s = read_gltf(&path).unwrap();
    assert_eq!(s.meshes.len(), 1);
    let m = &s.meshes[0];
    assert_eq!((m.positions.len(), m.triangles.len()), (24, 12));
    assert_eq!(m.normals.as_ref().map(Vec::len), Some(24));
    assert!(m.uvs.is_none());
    assert_eq!(s.instances.len(), 1);
    // Root matrix (a quarter turn about x) × the child's identity.
    let r = s.instances[0].matrix;
    assert_eq!(r, [1., 0., 0., 0., 0., 0., -1., 0., 0., 1., 0., 0., 0., 0., 0., 1.]);
    assert!(close(apply(&r, [0.1, 0.2, 0.3]), [0.1, 0.3, -0.2]));
    let (lo, hi) = world_bounds(&s);
    assert!(close(lo, [-0.5; 3]) && close(hi, [0.5; 3]), "{lo:?} {hi:?}");
    assert_eq!(s.materials.len(), 1);
    assert_eq!(m.material, Some(0));
    assert!(close(s.materials[0].base_color, [0.8, 0.0, 0.0]));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn box_textured_with_external_buffer_and_image() {
    let Some(path) = shared("BoxTextured/BoxTextured.gltf") else { return };
    let s = read_gltf(&path).unwrap();
    let m = &s.meshes[0];
    assert_eq!((m.positions.len(), m.triangles.len()), (24, 12));
    let uvs = m.uvs.as_ref().unwrap();
    assert_eq!(uvs.len(), 24);
    // The first stored uv is (6, 0): flipped to v up it is (6, 1).
    assert_eq!(uvs[0], [6.0, 1.0]);
    let tex = s.materials[0].base_texture.as_ref().unwrap();
    assert!(tex.is_file() && tex.ends_with("CesiumLogoFlat.png"), "{}", tex.display());
    assert!(s.materials[0].base_texture_data.is_none());
    // metallicFactor 0, roughness default 1: a rough dielectric, Prism's
    // metallic-roughness material with the base texture and no other.
    let pbr = s.materials[0].pbr.as_ref().expect("a metallic-roughness material");
    assert_eq!((pbr.metallic, pbr.roughness, pbr.normal_scale), (0.0, 1.0, 1.0));
    assert!(pbr.metallic_roughness_texture.is_none() && pbr.emissive_texture.is_none());
    assert!(pbr.normal_texture.is_none() && s.warnings.is_empty(), "{:?}", s.warnings);
}

// ---------------------------------------------------------------- features

#[test]
fn trs_hierarchy_composes_parent_times_child_and_t_r_s() {
    let (b, meshes) = quad();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let doc = b.doc(json!({
        "meshes": meshes,
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [
            { "name": "base", "translation": [10, 0, 0], "children": [1] },
            { "name": "arm", "rotation": [0, 0, h, h], "scale": [2, 2, 2], "children": [2], "mesh": 0 },
            { "name": "hand", "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1], "mesh": 0 }
        ]
    }));
    let s = read_doc("trs", &doc).unwrap();
    assert_eq!((s.meshes.len(), s.instances.len()), (1, 2));
    let arm = &s.instances[0];
    assert_eq!(arm.name, "arm");
    // Scale (1,0,0) to (2,0,0), turn a quarter about z to (0,2,0), translate to (10,2,0).
    assert!(close(apply(&arm.matrix, [1.0, 0.0, 0.0]), [10.0, 2.0, 0.0]), "{:?}", arm.matrix);
    let hand = &s.instances[1];
    assert_eq!(hand.name, "hand");
    // (1,0,0) + (0,0,5) → S (2,0,10) → R (0,2,10) → T (10,2,10).
    assert!(close(apply(&hand.matrix, [1.0, 0.0, 0.0]), [10.0, 2.0, 10.0]), "{:?}", hand.matrix);
}

#[test]
fn a_mesh_used_by_three_nodes_is_one_mesh_and_three_instances() {
    let (b, meshes) = quad();
    let doc = b.doc(json!({
        "meshes": meshes,
        "scenes": [{ "nodes": [0, 1, 2] }],
        "nodes": [
            { "mesh": 0, "translation": [0, 0, 0] },
            { "mesh": 0, "translation": [2, 0, 0] },
            { "mesh": 0, "translation": [4, 0, 0] }
        ]
    }));
    let s = read_doc("reuse", &doc).unwrap();
    assert_eq!(s.meshes.len(), 1);
    assert_eq!(s.instances.len(), 3);
    assert!(s.instances.iter().all(|i| i.mesh == 0));
    let xs: Vec<f32> = s.instances.iter().map(|i| i.matrix[12]).collect();
    assert_eq!(xs, [0.0, 2.0, 4.0]);
    assert_eq!(s.instances[1].name, "node1");
    assert_eq!(world_bounds(&s), ([0.0, 0.0, 0.0], [5.0, 1.0, 0.0]));
}

#[test]
fn without_scenes_every_root_node_is_placed() {
    let doc = quad_doc(|d| {
        d.as_object_mut().unwrap().remove("scenes");
        d["nodes"] = json!([{ "children": [1] }, { "mesh": 0 }, { "mesh": 0, "translation": [0, 0, 3] }]);
    });
    let s = read_doc("no-scene", &doc).unwrap();
    assert_eq!(s.instances.len(), 2);
}

#[test]
fn non_indexed_primitive_takes_vertices_in_threes() {
    let mut b = Builder::default();
    let six: Vec<[f32; 3]> = (0..6).map(|i| [i as f32, (i % 2) as f32, 0.0]).collect();
    let pos = b.floats(&six);
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos } }] }],
        "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }]
    }));
    let s = read_doc("non-indexed", &doc).unwrap();
    assert_eq!(s.meshes[0].triangles, [[0, 1, 2], [3, 4, 5]]);
    assert_eq!(s.meshes[0].name, "mesh0");
}

#[test]
fn u8_u16_u32_indices_read_alike() {
    for component in [5121, 5123, 5125] {
        let mut b = Builder::default();
        let pos = b.floats(&QUAD);
        let idx = b.indices(&QUAD_TRIS, component);
        let doc = b.doc(json!({
            "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos }, "indices": idx }] }],
            "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }]
        }));
        let s = read_doc(&format!("indices-{component}"), &doc).unwrap();
        assert_eq!(s.meshes[0].triangles, [[0, 1, 2], [0, 2, 3]], "componentType {component}");
    }
}

/// Interleaved POSITION, NORMAL and TEXCOORD_0 in one 32-byte-stride view.
fn interleaved() -> Builder {
    let mut b = Builder::default();
    let mut bytes = Vec::new();
    for (k, p) in QUAD.iter().enumerate() {
        let vertex = [p[0], p[1], p[2], 0.0, 0.0, 1.0, p[0], 0.25 * k as f32];
        bytes.extend(vertex.iter().flat_map(|x| x.to_le_bytes()));
    }
    let v = b.view(&bytes, Some(32));
    b.accessor(v, 0, 5126, "VEC3", 4);
    b.accessor(v, 12, 5126, "VEC3", 4);
    b.accessor(v, 24, 5126, "VEC2", 4);
    b.indices(&QUAD_TRIS, 5125);
    b
}

fn interleaved_doc(b: &Builder, buffer: Option<Value>) -> Value {
    let rest = json!({
        "meshes": [{ "name": "card", "primitives": [{
            "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }, "indices": 3, "material": 0
        }] }],
        "materials": [{ "name": "gold", "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.75, 0.25, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.0
        } }],
        "nodes": [{ "mesh": 0, "translation": [1, 2, 3] }],
        "scenes": [{ "nodes": [0] }]
    });
    match buffer {
        Some(buffer) => b.doc_with(buffer, rest),
        None => b.doc(rest),
    }
}

#[test]
fn byte_stride_interleaving() {
    let b = interleaved();
    let s = read_doc("stride", &interleaved_doc(&b, None)).unwrap();
    let m = &s.meshes[0];
    assert_eq!(m.positions, QUAD);
    assert_eq!(m.normals.as_deref(), Some(&[[0.0, 0.0, 1.0]; 4][..]));
    assert_eq!(m.uvs.as_deref(), Some(&[[0.0, 1.0], [1.0, 0.75], [1.0, 0.5], [0.0, 0.25]][..]));
    assert_eq!(m.triangles, [[0, 1, 2], [0, 2, 3]]);
}

#[test]
fn metals_and_glass_are_metallic_roughness_materials() {
    let b = interleaved();
    let s = read_doc("metal", &interleaved_doc(&b, None)).unwrap();
    let gold = &s.materials[0];
    assert_eq!(gold.name, "gold");
    assert_eq!((gold.base_color, gold.ior), ([1.0, 0.75, 0.25], 1.5));
    let pbr = gold.pbr.as_ref().expect("a metallic-roughness material");
    assert_eq!((pbr.metallic, pbr.roughness, pbr.transmission), (1.0, 0.0, 0.0));

    // KHR_materials_transmission and KHR_materials_ior reach the same material.
    let mut doc = interleaved_doc(&b, None);
    doc["materials"] = json!([{
        "pbrMetallicRoughness": { "metallicFactor": 0.0, "roughnessFactor": 0.5 },
        "emissiveFactor": [1, 0, 0],
        "extensions": {
            "KHR_materials_transmission": { "transmissionFactor": 1.0 },
            "KHR_materials_ior": { "ior": 1.33 }
        }
    }]);
    doc["extensionsRequired"] = json!(["KHR_materials_transmission"]);
    let s = read_doc("glass", &doc).unwrap();
    let glass = &s.materials[0];
    assert_eq!((glass.name.as_str(), glass.ior), ("material0", 1.33));
    let pbr = glass.pbr.as_ref().expect("a metallic-roughness material");
    assert_eq!((pbr.metallic, pbr.roughness, pbr.transmission), (0.0, 0.5, 1.0));
    assert!(pbr.transmission_texture.is_none() && s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(glass.emission, [1.0, 0.0, 0.0], "emissiveFactor is the emission");
}

#[test]
fn glb_reads_back_like_gltf_with_external_and_embedded_buffers() {
    let b = interleaved();
    let dir = tmp("glb");
    // The same meshes whatever holds the buffer; only the files read differ.
    let content = |mut s: ImportedScene| {
        s.files.clear();
        s
    };
    let embedded = read_gltf(&write_json(&dir, "card.gltf", &interleaved_doc(&b, None))).unwrap();
    assert_eq!(embedded.files.len(), 1, "the document alone");

    write(&dir, "card.bin", &b.bin);
    let external_doc = interleaved_doc(&b, Some(json!({ "byteLength": b.bin.len(), "uri": "card.bin" })));
    let external = read_gltf(&write_json(&dir, "card-external.gltf", &external_doc)).unwrap();
    let names: Vec<_> = external.files.iter().map(|f| f.path.file_name().unwrap().to_owned()).collect();
    assert_eq!(names, ["card-external.gltf", "card.bin"]);
    assert_eq!(external.files[1].size, b.bin.len() as u64);
    assert_eq!(content(external), content(embedded.clone()));

    let glb_doc = interleaved_doc(&b, Some(json!({ "byteLength": b.bin.len() })));
    let from_glb = read_gltf(&write(&dir, "card.glb", &glb(&glb_doc, Some(&b.bin)))).unwrap();
    assert_eq!(from_glb.instances[0].matrix[12..15], [1.0, 2.0, 3.0]);
    assert_eq!(content(from_glb), content(embedded));
}

#[test]
fn glb_image_in_a_buffer_view_is_embedded() {
    let mut b = interleaved();
    let png = b"\x89PNG\r\n\x1a\nnot really";
    let v = b.view(png, None);
    let mut doc = interleaved_doc(&b, Some(json!({ "byteLength": b.bin.len() })));
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0 });
    doc["textures"] = json!([{ "source": 0 }]);
    doc["images"] = json!([{ "bufferView": v, "mimeType": "image/png" }]);
    let dir = tmp("glb-image");
    let s = read_gltf(&write(&dir, "img.glb", &glb(&doc, Some(&b.bin)))).unwrap();
    let image = s.materials[0].base_texture_data.as_ref().unwrap();
    assert_eq!((image.name.as_str(), image.mime.as_str(), &image.bytes[..]), ("images[0]", "image/png", &png[..]));
}

#[test]
fn strips_and_fans_become_triangles_and_points_are_skipped() {
    let mut b = Builder::default();
    let pos = b.floats(&QUAD);
    let strip = b.indices(&[0, 1, 3, 2], 5123);
    let fan = b.indices(&[0, 1, 2, 3], 5123);
    let doc = b.doc(json!({
        "meshes": [{ "name": "m", "primitives": [
            { "attributes": { "POSITION": pos }, "indices": strip, "mode": 5 },
            { "attributes": { "POSITION": pos }, "indices": fan, "mode": 6 },
            { "attributes": { "POSITION": pos }, "mode": 0 },
            { "attributes": { "POSITION": pos }, "mode": 1 }
        ] }],
        "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }]
    }));
    let s = read_doc("strips", &doc).unwrap();
    assert_eq!(s.meshes.len(), 2);
    assert_eq!((s.meshes[0].name.as_str(), s.meshes[1].name.as_str()), ("m[0]", "m[1]"));
    assert_eq!(s.meshes[0].triangles, [[0, 1, 3], [1, 2, 3]]);
    assert_eq!(s.meshes[1].triangles, [[1, 2, 0], [2, 3, 0]]);
    assert_eq!(s.instances.len(), 2);
    assert_eq!(s.warnings, ["2 primitives of points or lines skipped"]);
}

#[test]
fn normalized_u16_uvs_and_missing_material_and_unused_attributes() {
    let mut b = Builder::default();
    let pos = b.floats(&QUAD);
    let uv: Vec<u8> = [0u16, 0, 65535, 0, 65535, 65535, 0, 65535].iter().flat_map(|x| x.to_le_bytes()).collect();
    let v = b.view(&uv, None);
    let uv = b.accessor(v, 0, 5123, "VEC2", 4);
    b.accessors[uv]["normalized"] = json!(true);
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos, "TEXCOORD_0": uv, "TEXCOORD_1": uv, "TEXCOORD_2": uv } }] },
                   { "primitives": [{ "attributes": { "POSITION": pos } }] }],
        "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }]
    }));
    let doc = {
        let mut d = doc;
        // Non-indexed needs a multiple of 3: use two of the quad's corners twice.
        d["accessors"][pos]["count"] = json!(3);
        d["accessors"][uv]["count"] = json!(3);
        d
    };
    let s = read_doc("uv16", &doc).unwrap();
    assert_eq!(s.meshes[0].uvs.as_deref(), Some(&[[0.0, 1.0], [1.0, 1.0], [1.0, 0.0]][..]));
    // The second set is read the same way; a third is not.
    assert_eq!(s.meshes[0].uvs1, s.meshes[0].uvs);
    assert_eq!(s.meshes[0].material, None);
    assert!(s.materials.is_empty());
    assert_eq!(
        s.warnings,
        [
            "1 mesh not placed by the scene skipped",
            "1 vertex attribute other than POSITION, NORMAL, TEXCOORD_0, TEXCOORD_1, COLOR_0 and TANGENT ignored"
        ]
    );
}

// ---------------------------------------------------------------- refusals

#[test]
fn invalid_json_names_its_line() {
    let dir = tmp("bad-json");
    let path = write(&dir, "bad.gltf", b"{\n  \"asset\": { \"version\": \"2.0\" },\n  \"nodes\": [,]\n}\n");
    let e = read_gltf(&path).unwrap_err();
    assert_eq!(e.location, Location::Line(3), "{e}");
    assert!(e.message.starts_with("invalid JSON (column 13)"), "{e}");

    let e = read_gltf(&write(&dir, "bad.glb", &glb_raw(b"{\"asset\": }   "))).unwrap_err();
    assert_eq!(e.location, Location::Byte(20 + 10), "{e}");
    assert!(e.message.contains("invalid JSON in the JSON chunk (line 1, column 11)"), "{e}");
}

/// A GLB with exactly `json` as its JSON chunk and no BIN chunk.
fn glb_raw(json: &[u8]) -> Vec<u8> {
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((20 + json.len() as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out
}

#[test]
fn missing_or_unsupported_version() {
    refused("no-asset", &json!({ "nodes": [] }), "asset", "missing");
    refused("no-version", &json!({ "asset": {} }), "asset.version", "missing");
    refused("v1", &json!({ "asset": { "version": "1.0" } }), "asset.version", "unsupported glTF version \"1.0\"");
    refused(
        "min",
        &json!({ "asset": { "version": "2.0", "minVersion": "2.1" } }),
        "asset.minVersion",
        "needs glTF 2.1",
    );
    let webp = quad_doc(|d| d["extensionsRequired"] = json!(["EXT_texture_webp"]));
    refused("webp", &webp, "extensionsRequired[0]", "requires extension EXT_texture_webp");
}

#[test]
fn buffer_shorter_than_its_byte_length() {
    let doc = quad_doc(|d| d["buffers"][0]["byteLength"] = json!(1000));
    refused("short-buffer", &doc, "buffers[0]", "holds 60 bytes, shorter than its byteLength 1000");
}

#[test]
fn buffer_view_and_accessor_past_the_end() {
    let doc = quad_doc(|d| d["bufferViews"][1]["byteLength"] = json!(40));
    refused(
        "view-end",
        &doc,
        "bufferViews[1]",
        "byteOffset 48 + byteLength 40 is past the end of buffers[0] (60 bytes)",
    );
    let doc = quad_doc(|d| d["accessors"][0]["count"] = json!(5));
    refused("acc-end", &doc, "accessors[0]", "past the end of bufferViews[0] (48 bytes)");
    let doc = quad_doc(|d| d["accessors"][0]["byteOffset"] = json!(4));
    refused("acc-offset", &doc, "accessors[0]", "byteOffset 4 + (count 4 − 1) × stride 12 + element 12");
    // An absurd count is a bounds error, never an allocation.
    let doc = quad_doc(|d| d["accessors"][0]["count"] = json!(4_000_000_000u64));
    refused("acc-absurd", &doc, "accessors[0]", "past the end of bufferViews[0]");
    let doc = quad_doc(|d| {
        d["accessors"][0].as_object_mut().unwrap().remove("bufferView");
        d["accessors"][0]["count"] = json!(1u64 << 40);
    });
    refused("zeros-absurd", &doc, "accessors[0].count", "an absurd count");
    let doc = quad_doc(|d| d["bufferViews"][0]["byteStride"] = json!(8));
    refused("stride-small", &doc, "bufferViews[0].byteStride", "8 is smaller than the 12-byte elements");
    let doc = quad_doc(|d| d["bufferViews"][0]["byteStride"] = json!(13));
    refused("stride-odd", &doc, "bufferViews[0].byteStride", "must be a multiple of 4");
    let doc = quad_doc(|d| d["accessors"][0]["sparse"] = json!({ "count": 1 }));
    refused("sparse", &doc, "accessors[0].sparse", "sparse accessors are not supported");
}

#[test]
fn index_out_of_range_of_the_vertex_count() {
    let (mut b, _) = quad();
    let idx = b.indices(&[0, 1, 4], 5125);
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": idx }] }],
        "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }]
    }));
    refused(
        "index-range",
        &doc,
        "meshes[0].primitives[0].indices",
        "index 4 (element 2 of accessors[2]) is out of range of the 4 vertices",
    );
    let doc = quad_doc(|d| d["accessors"][1]["count"] = json!(5));
    refused("index-count", &doc, "meshes[0].primitives[0].indices", "5 indices is not a multiple of 3");
    let doc = quad_doc(|d| d["meshes"][0]["primitives"][0]["indices"] = json!(9));
    refused("index-accessor", &doc, "meshes[0].primitives[0].indices", "accessors[9] does not exist");
}

#[test]
fn missing_external_files() {
    let doc = quad_doc(|d| d["buffers"][0]["uri"] = json!("nowhere.bin"));
    refused("no-bin", &doc, "buffers[0].uri", "cannot read buffer file");
    let doc = quad_doc(|d| {
        d["meshes"][0]["primitives"][0]["material"] = json!(0);
        d["materials"] = json!([{ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }]);
        d["textures"] = json!([{ "source": 0 }]);
        d["images"] = json!([{ "uri": "missing%20logo.png" }]);
    });
    refused("no-image", &doc, "images[0].uri", "image file not found");
    let e = read_doc("no-image2", &doc).unwrap_err();
    assert!(e.message.ends_with("missing logo.png"), "{e}");
    let doc = quad_doc(|d| d["buffers"][0]["uri"] = json!("https://example.invalid/x.bin"));
    refused("url", &doc, "buffers[0].uri", "https: URIs are not read");
    let e = read_gltf(Path::new("/nonexistent/prism/none.gltf")).unwrap_err();
    assert_eq!(e.location, Location::File);
}

#[test]
fn non_finite_positions() {
    let mut b = Builder::default();
    let pos = b.floats(&[[0.0, 0.0, 0.0], [1.0, f32::NAN, 0.0], [0.0, 1.0, f32::INFINITY]]);
    let doc = b.doc(json!({
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos } }] }],
        "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }]
    }));
    refused("nan", &doc, "meshes[0].primitives[0].attributes.POSITION", "element 1 of accessors[0] is not finite");
}

#[test]
fn wrong_accessor_types_for_attributes() {
    let doc = quad_doc(|d| d["accessors"][0]["type"] = json!("VEC2"));
    refused(
        "pos-vec2",
        &doc,
        "meshes[0].primitives[0].attributes.POSITION",
        "accessors[0] is VEC2 of FLOAT (5126); POSITION must be VEC3 of FLOAT",
    );
    let doc = quad_doc(|d| d["accessors"][1]["normalized"] = json!(true));
    refused("idx-float", &doc, "meshes[0].primitives[0].indices", "indices must be SCALAR of UNSIGNED_BYTE");
    let doc = quad_doc(|d| d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(1));
    refused("normal-scalar", &doc, "meshes[0].primitives[0].attributes.NORMAL", "has 6 elements but POSITION");
    let doc = quad_doc(|d| d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(0));
    refused("uv-vec3", &doc, "meshes[0].primitives[0].attributes.TEXCOORD_0", "TEXCOORD_0 must be VEC2");
    let doc = quad_doc(|d| d["accessors"][0]["componentType"] = json!(5124));
    refused("ctype", &doc, "accessors[0].componentType", "5124 is not a glTF component type");
    let doc = quad_doc(|d| d["meshes"][0]["primitives"][0]["attributes"] = json!({ "NORMAL": 0 }));
    refused("no-position", &doc, "meshes[0].primitives[0].attributes", "no POSITION attribute");
    let doc = quad_doc(|d| d["meshes"][0]["primitives"][0]["mode"] = json!(7));
    refused("mode", &doc, "meshes[0].primitives[0].mode", "7 is not a glTF primitive mode");
}

#[test]
fn cyclic_or_shared_node_hierarchies() {
    let doc = quad_doc(|d| d["nodes"] = json!([{ "children": [1] }, { "children": [2] }, { "children": [1] }]));
    refused("shared-child", &doc, "nodes[2].children[0]", "nodes[1] is already a child of nodes[0]");
    let doc = quad_doc(|d| d["nodes"] = json!([{ "mesh": 0 }, { "children": [2] }, { "children": [1] }]));
    refused("cycle", &doc, "nodes[2].children", "the node hierarchy has a cycle: nodes[2] → nodes[1] → nodes[2]");
    let doc = quad_doc(|d| d["nodes"] = json!([{ "children": [0] }]));
    refused("self", &doc, "nodes[0].children[0]", "nodes[0] is its own child");
    let doc = quad_doc(|d| {
        d["nodes"] = json!([{ "children": [1] }, { "mesh": 0 }]);
        d["scenes"] = json!([{ "nodes": [1] }]);
    });
    refused("scene-child", &doc, "scenes[0].nodes[0]", "nodes[1] is a child of nodes[0]");
    let doc = quad_doc(|d| d["scenes"] = json!([{ "nodes": [0, 0] }]));
    refused("scene-twice", &doc, "scenes[0].nodes[1]", "nodes[0] is listed twice");
    let doc = quad_doc(|d| d["scene"] = json!(3));
    refused("scene-index", &doc, "scene", "scenes[3] does not exist");
}

#[test]
fn bad_node_transforms() {
    let doc = quad_doc(|d| {
        d["nodes"][0]["matrix"] = json!([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
        d["nodes"][0]["scale"] = json!([2, 2, 2]);
    });
    refused("both", &doc, "nodes[0]", "has both matrix and translation/rotation/scale");
    let doc = quad_doc(|d| d["nodes"][0]["matrix"] = json!([1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]));
    refused("projective", &doc, "nodes[0].matrix", "not an affine transform");
    let doc = quad_doc(|d| d["nodes"][0]["rotation"] = json!([0, 0, 0, 0]));
    refused("zero-quat", &doc, "nodes[0].rotation", "a zero quaternion");
    let doc = quad_doc(|d| d["nodes"][0]["translation"] = json!([0, 1]));
    refused("short-t", &doc, "nodes[0].translation", "expected an array of 3 numbers");
    let doc = quad_doc(|d| {
        d["nodes"] = json!([{ "scale": [1e30, 1e30, 1e30], "children": [1] }, { "scale": [1e30, 1, 1], "mesh": 0 }]);
    });
    refused("overflow", &doc, "nodes[1]", "overflows f32");
}

#[test]
fn bad_materials() {
    let with = |m: Value| {
        quad_doc(|d| {
            d["meshes"][0]["primitives"][0]["material"] = json!(0);
            d["materials"] = json!([m]);
        })
    };
    let doc = with(json!({ "pbrMetallicRoughness": { "metallicFactor": 2 } }));
    refused("metal2", &doc, "materials[0].pbrMetallicRoughness.metallicFactor", "must be from 0 to 1");
    let doc = with(json!({ "pbrMetallicRoughness": { "baseColorFactor": [1, -1, 0, 1] } }));
    refused("color-neg", &doc, "materials[0].pbrMetallicRoughness.baseColorFactor[1]", "must be from 0 to 1");
    let doc = with(json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": 2 } } }));
    refused(
        "tex-index",
        &doc,
        "materials[0].pbrMetallicRoughness.baseColorTexture.index",
        "textures[2] does not exist",
    );
    let doc = quad_doc(|d| d["meshes"][0]["primitives"][0]["material"] = json!(0));
    refused("mat-index", &doc, "meshes[0].primitives[0].material", "materials[0] does not exist (the file has 0");
}

#[test]
fn glb_structure_errors_name_byte_offsets() {
    let (b, meshes) = quad();
    let doc = b.doc_with(
        json!({ "byteLength": b.bin.len() }),
        json!({ "meshes": meshes, "nodes": [{ "mesh": 0 }], "scenes": [{ "nodes": [0] }] }),
    );
    let good = glb(&doc, Some(&b.bin));
    let dir = tmp("glb-errors");
    assert_eq!(read_gltf(&write(&dir, "good.glb", &good)).unwrap().meshes[0].triangles.len(), 2);
    let check = |name: &str, bytes: &[u8], at: u64, phrase: &str| {
        let e = read_gltf(&write(&dir, name, bytes)).unwrap_err();
        assert_eq!(e.location, Location::Byte(at), "{e}");
        assert!(e.message.contains(phrase), "{e:?} lacks {phrase:?}");
    };
    let mut bad = good.clone();
    bad[0] = b'x';
    check("magic.glb", &bad, 0, "bad magic");
    let mut bad = good.clone();
    bad[4] = 1;
    check("version.glb", &bad, 4, "GLB version 1");
    let mut bad = good.clone();
    bad[8..12].copy_from_slice(&(good.len() as u32 + 1).to_le_bytes());
    check("length.glb", &bad, 8, "past the end of the file");
    let mut bad = good.clone();
    bad[12..16].copy_from_slice(&(good.len() as u32).to_le_bytes());
    check("chunk.glb", &bad, 12, "chunk length");
    check("short.glb", &good[..10], 0, "shorter than the 12-byte GLB header");
    let json_len = u32::from_le_bytes(good[12..16].try_into().unwrap()) as usize;
    let mut truncated = good[..20 + json_len + 4].to_vec();
    let total = truncated.len() as u32;
    truncated[8..12].copy_from_slice(&total.to_le_bytes());
    check("chunk-header.glb", &truncated, 20 + json_len as u64, "a chunk header needs 8 bytes");
    // A buffer without uri in a GLB without a BIN chunk.
    let e = read_gltf(&write(&dir, "nobin.glb", &glb(&doc, None))).unwrap_err();
    assert_eq!(e.location, Location::Json("buffers[0].uri".into()), "{e}");
}

/// Every truncation and every single-byte corruption of a small GLB is an error
/// or a scene, never a panic.
#[test]
fn damaged_glb_never_panics() {
    let b = interleaved();
    let doc = interleaved_doc(&b, Some(json!({ "byteLength": b.bin.len() })));
    let good = glb(&doc, Some(&b.bin));
    let dir = tmp("glb-damage");
    let path = dir.join("d.glb");
    for len in 0..good.len() {
        std::fs::write(&path, &good[..len]).unwrap();
        assert!(read_gltf(&path).is_err(), "truncated at {len}");
    }
    for at in 0..good.len() {
        for v in [0x00, 0x7F, 0xFF] {
            let mut bad = good.clone();
            bad[at] = v;
            std::fs::write(&path, &bad).unwrap();
            let _ = read_gltf(&path);
        }
    }
}

// ---------------------------------------------------------------- the committed showcase model

#[test]
fn showcase_robot_model_reads_with_reused_meshes() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/models/robot.gltf");
    let s = read_gltf(&path).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let names: Vec<&str> = s.meshes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["paint box", "steel box", "rubber box", "joint", "eye", "rod[0]", "rod[1]"]);
    assert_eq!((s.materials.len(), s.instances.len()), (4, 29));
    let joints = s.instances.iter().filter(|i| s.meshes[i.mesh].name == "joint").count();
    assert_eq!(joints, 8);
    let (lo, hi) = world_bounds(&s);
    println!("robot bounds {lo:?} {hi:?}");
    assert!(lo[1].abs() < 0.05 && (2.0..2.5).contains(&hi[1]), "{lo:?} {hi:?}");
}
