//! `EXT_meshopt_compression` and `KHR_meshopt_compression`: compressed buffer
//! views decode to the mesh the same file holds uncompressed; fallback
//! buffers are never read; every malformed stream or layout is refused at its
//! JSON path, without a panic.
//!
//! The documents are made here: a curved 5 × 5 grid whose positions, normals
//! (octahedral filter), uvs and indices (`TRIANGLES` or `INDICES`) are encoded
//! with `meshoptimizer-rs`'s encoders, beside the same document uncompressed.
//! The files in `tests/data/meshopt/` were written by gltfpack, meshoptimizer's
//! own encoder (their README says how), so the decoder is also checked on
//! streams its crate did not write.

#[allow(dead_code)]
mod common;

use common::base64;
use meshoptimizer_rs::codec::{
    IndexEncoding, VertexEncoding, encode_filter_oct, encode_index_buffer, encode_index_sequence, encode_vertex_buffer,
};
use meshoptimizer_rs::{Limits, Workspace};
use prism_scene::import::gltf::{parse_gltf, read_gltf};
use prism_scene::import::{ImportedScene, Location, MeshData};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

const EXT: &str = "EXT_meshopt_compression";
const KHR: &str = "KHR_meshopt_compression";
const N: usize = 5;

/// The grid: positions on the paraboloid z = 0.3 (x² + y²), its unit normals, uvs, triangles.
struct Grid {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
}

fn grid() -> Grid {
    let mut g = Grid { positions: vec![], normals: vec![], uvs: vec![], indices: vec![] };
    for j in 0..N {
        for i in 0..N {
            let (x, y) = (i as f32 / 2.0 - 1.0, j as f32 / 2.0 - 1.0);
            g.positions.push([x, y, 0.3 * (x * x + y * y)]);
            let n = [-0.6 * x, -0.6 * y, 1.0];
            let len = (n[0] * n[0] + n[1] * n[1] + 1.0f32).sqrt();
            g.normals.push([n[0] / len, n[1] / len, n[2] / len]);
            g.uvs.push([i as f32 / 4.0, j as f32 / 4.0]);
        }
    }
    for j in 0..N as u32 - 1 {
        for i in 0..N as u32 - 1 {
            let k = j * N as u32 + i;
            g.indices.extend([k, k + 1, k + N as u32 + 1, k, k + N as u32 + 1, k + N as u32]);
        }
    }
    g
}

fn floats(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// How a compressed document is made.
#[derive(Clone, Copy)]
struct Opts {
    name: &'static str,
    /// Attribute codec version: 0, or 1 (KHR only).
    version: u8,
    /// `TRIANGLES` (u16 indices) or `INDICES` (u32).
    triangles: bool,
    /// The fallback buffer: 0 tagged without data, 1 tagged with a data URI
    /// of garbage, 2 an untagged placeholder (no uri).
    fallback: u8,
}

const BASE: Opts = Opts { name: EXT, version: 0, triangles: true, fallback: 0 };

/// One view's uncompressed bytes and, compressed, its stream, layout and filter.
struct View {
    raw: Vec<u8>,
    stream: Vec<u8>,
    stride: usize,
    count: usize,
    mode: &'static str,
    filter: &'static str,
}

fn views(o: Opts) -> Vec<View> {
    let g = grid();
    let mut ws = Workspace::new(Limits::default());
    let enc = VertexEncoding::new(o.version, 2).unwrap();
    let mut attr = |raw: Vec<u8>, stride: usize, filter: &'static str, filtered: Option<Vec<u8>>| {
        let input = filtered.unwrap_or_else(|| raw.clone());
        let stream = encode_vertex_buffer(&input, N * N, stride, enc, &mut ws).unwrap();
        View { raw, stream, stride, count: N * N, mode: "ATTRIBUTES", filter }
    };
    let positions = attr(floats(&g.positions.concat()), 12, "NONE", None);
    // Normals: four normalized bytes (x, y, z, padding) for the reference; the
    // compressed view holds octahedral 8-bit codes that decode to nearly the same.
    let raw_normals: Vec<u8> =
        g.normals.iter().flat_map(|n| [n[0], n[1], n[2], 0.0].map(|c| (c * 127.0).round() as i8 as u8)).collect();
    let oct_in: Vec<f32> = g.normals.iter().flat_map(|n| [n[0], n[1], n[2], 0.0]).collect();
    let oct = encode_filter_oct(N * N, 4, 8, &oct_in, &mut Workspace::new(Limits::default())).unwrap();
    let normals = attr(raw_normals, 4, "OCTAHEDRAL", Some(oct));
    let uvs = attr(floats(&g.uvs.concat()), 8, "NONE", None);
    let ienc = IndexEncoding::new(1).unwrap();
    let indices = if o.triangles {
        let raw = g.indices.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect();
        let stream = encode_index_buffer(&g.indices, ienc, &mut ws).unwrap();
        View { raw, stream, stride: 2, count: g.indices.len(), mode: "TRIANGLES", filter: "NONE" }
    } else {
        let raw = g.indices.iter().flat_map(|&i| i.to_le_bytes()).collect();
        let stream = encode_index_sequence(&g.indices, ienc, &mut ws).unwrap();
        View { raw, stream, stride: 4, count: g.indices.len(), mode: "INDICES", filter: "NONE" }
    };
    vec![positions, normals, uvs, indices]
}

/// The grid's document: compressed with `o` (`Some`), or uncompressed.
fn document(o: Option<Opts>) -> Value {
    let vs = views(o.unwrap_or(BASE));
    let (mut raw, mut packed) = (Vec::new(), Vec::new());
    let mut buffer_views = Vec::new();
    for v in &vs {
        let at = raw.len();
        let mut view = json!({ "buffer": 0, "byteOffset": at, "byteLength": v.raw.len() });
        if v.mode == "ATTRIBUTES" {
            view["byteStride"] = json!(v.stride);
        }
        raw.extend(&v.raw);
        if let Some(o) = o {
            view["buffer"] = json!(1);
            view["extensions"] = json!({ (o.name): {
                "buffer": 0, "byteOffset": packed.len(), "byteLength": v.stream.len(), "byteStride": v.stride,
                "count": v.count, "mode": v.mode, "filter": v.filter
            }});
            packed.extend(&v.stream);
            while !packed.len().is_multiple_of(4) {
                packed.push(0);
            }
        }
        buffer_views.push(view);
    }
    let index_type = if vs[3].stride == 2 { 5123 } else { 5125 };
    let mut doc = json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "scenes": [{ "nodes": [0] }], "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }, "indices": 3 }] }],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": N * N, "type": "VEC3" },
            { "bufferView": 1, "componentType": 5120, "normalized": true, "count": N * N, "type": "VEC3" },
            { "bufferView": 2, "componentType": 5126, "count": N * N, "type": "VEC2" },
            { "bufferView": 3, "componentType": index_type, "count": vs[3].count, "type": "SCALAR" }
        ],
        "bufferViews": buffer_views,
        "buffers": [{ "uri": uri(&raw), "byteLength": raw.len() }]
    });
    if let Some(o) = o {
        for key in ["extensionsUsed", "extensionsRequired"] {
            doc[key].as_array_mut().unwrap().push(json!(o.name));
        }
        let mut fallback = json!({ "byteLength": raw.len() });
        if o.fallback < 2 {
            fallback["extensions"] = json!({ (o.name): { "fallback": true } });
        }
        if o.fallback == 1 {
            fallback["uri"] = json!(uri(&vec![0x5a; raw.len()]));
        }
        doc["buffers"] = json!([{ "uri": uri(&packed), "byteLength": packed.len() }, fallback]);
    }
    doc
}

fn uri(bytes: &[u8]) -> String {
    format!("data:application/octet-stream;base64,{}", base64(bytes))
}

fn parse(doc: &Value) -> Result<ImportedScene, prism_scene::import::ImportError> {
    parse_gltf(doc.to_string().as_bytes(), Path::new("meshopt.gltf"))
}

/// A triangle rotated to start at its smallest index: the same triangle, the same winding.
fn rotated([a, b, c]: [u32; 3]) -> [u32; 3] {
    if a <= b && a <= c {
        [a, b, c]
    } else if b <= c {
        [b, c, a]
    } else {
        [c, a, b]
    }
}

/// Positions, uvs and triangles equal; normals within `tol` per component.
/// The triangle codec may start a triangle at another corner (its encoder
/// rotates them to compress better), keeping its winding.
fn same_mesh(a: &MeshData, b: &MeshData, tol: f32) {
    assert_eq!(a.positions, b.positions);
    assert_eq!(a.uvs, b.uvs);
    let canonical = |m: &MeshData| m.triangles.iter().copied().map(rotated).collect::<Vec<_>>();
    assert_eq!(canonical(a), canonical(b));
    let (na, nb) = (a.normals.as_ref().unwrap(), b.normals.as_ref().unwrap());
    assert_eq!(na.len(), nb.len());
    for (x, y) in na.iter().zip(nb) {
        assert!(x.iter().zip(y).all(|(p, q)| (p - q).abs() <= tol), "{x:?} vs {y:?}");
    }
}

#[test]
fn compressed_views_decode_to_the_uncompressed_mesh() {
    let reference = parse(&document(None)).unwrap();
    assert_eq!(reference.meshes[0].triangles.len(), 2 * (N - 1) * (N - 1));
    let cases = [
        BASE,
        Opts { triangles: false, ..BASE },
        Opts { name: KHR, ..BASE },
        Opts { name: KHR, version: 1, ..BASE },
        Opts { name: KHR, version: 1, triangles: false, ..BASE },
        Opts { fallback: 1, ..BASE },
        Opts { fallback: 2, ..BASE },
    ];
    for o in cases {
        let scene = parse(&document(Some(o))).unwrap_or_else(|e| panic!("{}: {e}", o.name));
        assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
        // The octahedral codes of 8 bits decode within about one step of 1/127 of the bytes.
        same_mesh(&scene.meshes[0], &reference.meshes[0], 0.025);
    }
}

#[test]
fn the_normals_decode_near_the_true_normals() {
    let scene = parse(&document(Some(BASE))).unwrap();
    let g = grid();
    for (n, t) in scene.meshes[0].normals.as_ref().unwrap().iter().zip(&g.normals) {
        let dot: f32 = n.iter().zip(t).map(|(a, b)| a * b).sum();
        // 8-bit octahedral codes: well under 2° from the encoded normal.
        assert!(dot > 2f32.to_radians().cos(), "{n:?} vs {t:?}");
    }
}

/// Runs `edit` on a compressed document and expects a refusal at `at` saying `says`.
fn refused(o: Opts, edit: impl FnOnce(&mut Value), at: &str, says: &str) {
    let mut doc = document(Some(o));
    edit(&mut doc);
    let e = parse(&doc).map(|_| ()).expect_err(at);
    assert_eq!(e.location, Location::Json(at.into()), "{e}");
    assert!(e.message.contains(says), "{e}");
    assert!(e.to_string().starts_with("meshopt.gltf"), "{e}");
}

fn ext_of(doc: &mut Value, view: usize) -> &mut Value {
    let name = if doc["extensionsUsed"][1] == KHR { KHR } else { EXT };
    &mut doc["bufferViews"][view]["extensions"][name]
}

const X0: &str = "bufferViews[0].extensions.EXT_meshopt_compression";

/// A change to a document.
type Edit = fn(&mut Value);

#[test]
fn bad_layouts_are_refused_at_their_property() {
    let cases: Vec<(Edit, String, &str)> = vec![
        (|d| ext_of(d, 0)["count"] = json!(24), "bufferViews[0].byteLength".into(), "count 24 × byteStride 12"),
        (|d| ext_of(d, 0)["byteStride"] = json!(6), format!("{X0}.byteStride"), "multiple of 4 from 4 to 256"),
        (|d| ext_of(d, 0)["byteStride"] = json!(260), format!("{X0}.byteStride"), "multiple of 4 from 4 to 256"),
        (|d| d["bufferViews"][0]["byteStride"] = json!(16), "bufferViews[0].byteStride".into(), "must match"),
        (
            |d| ext_of(d, 0)["filter"] = json!("OCTAHEDRAL"),
            format!("{X0}.filter"),
            "byteStride 4 or 8, and this view's is 12",
        ),
        (|d| ext_of(d, 0)["filter"] = json!("QUATERNION"), format!("{X0}.filter"), "byteStride 8"),
        (|d| ext_of(d, 0)["filter"] = json!("COLOR"), format!("{X0}.filter"), "KHR_meshopt_compression"),
        (|d| ext_of(d, 0)["filter"] = json!("SHARPEN"), format!("{X0}.filter"), "expected NONE, OCTAHEDRAL"),
        (|d| ext_of(d, 0)["mode"] = json!("QUADS"), format!("{X0}.mode"), "expected ATTRIBUTES, TRIANGLES or INDICES"),
        (|d| drop(ext_of(d, 0).as_object_mut().unwrap().remove("mode")), format!("{X0}.mode"), "missing"),
        (|d| drop(ext_of(d, 0).as_object_mut().unwrap().remove("count")), format!("{X0}.count"), "missing"),
        (|d| ext_of(d, 0)["count"] = json!(0), format!("{X0}.count"), "at least 1"),
        (
            |d| ext_of(d, 3)["count"] = json!(95),
            "bufferViews[3].extensions.EXT_meshopt_compression.count".into(),
            "multiple of 3",
        ),
        (
            |d| ext_of(d, 3)["byteStride"] = json!(3),
            "bufferViews[3].extensions.EXT_meshopt_compression.byteStride".into(),
            "2 or 4 bytes",
        ),
        (
            |d| ext_of(d, 3)["filter"] = json!("EXPONENTIAL"),
            "bufferViews[3].extensions.EXT_meshopt_compression.filter".into(),
            "no filter",
        ),
        (|d| ext_of(d, 0)["byteOffset"] = json!(1u64 << 40), X0.into(), "past the end of buffers[0]"),
        (|d| ext_of(d, 0)["buffer"] = json!(1), format!("{X0}.buffer"), "fallback buffer"),
        (|d| ext_of(d, 0)["buffer"] = json!(7), format!("{X0}.buffer"), "buffers[7] does not exist"),
        (|d| d["bufferViews"][0]["extensions"][KHR] = json!({}), "bufferViews[0].extensions".into(), "not both"),
        (|d| d["bufferViews"][0]["extensions"][EXT] = json!(3), X0.into(), "expected an object"),
        (
            |d| d["buffers"][1]["extensions"][EXT]["fallback"] = json!("yes"),
            "buffers[1].extensions.EXT_meshopt_compression.fallback".into(),
            "true or false",
        ),
        // An uncompressed view may not read a fallback buffer: it has no data.
        (
            |d| drop(d["bufferViews"][2].as_object_mut().unwrap().remove("extensions")),
            "bufferViews[2].buffer".into(),
            "fallback buffer",
        ),
    ];
    for (edit, at, says) in cases {
        refused(BASE, edit, &at, says);
    }
}

#[test]
fn versions_and_filters_follow_each_extension() {
    // EXT allows only version 0 of the attribute codec; KHR allows 1 (decoded above).
    refused(Opts { version: 1, ..BASE }, |_| {}, X0, "version 1 of the attribute codec");
    // COLOR is KHR's: accepted there (a layout check: stride 12 does not fit it).
    refused(
        Opts { name: KHR, ..BASE },
        |d| ext_of(d, 0)["filter"] = json!("COLOR"),
        "bufferViews[0].extensions.KHR_meshopt_compression.filter",
        "COLOR needs byteStride 4 or 8",
    );
    // KHR drops EXT's rule that the view's own byteStride match the extension's: the
    // view decodes, and its accessor then reads 25 elements 16 bytes apart from 300 bytes.
    let mut doc = document(Some(Opts { name: KHR, ..BASE }));
    doc["bufferViews"][0]["byteStride"] = json!(16);
    let e = parse(&doc).map(|_| ()).unwrap_err();
    assert_eq!(e.location, Location::Json("accessors[0]".into()), "{e}");
    assert!(e.message.contains("past the end of bufferViews[0] (300 bytes)"), "{e}");
}

#[test]
fn truncated_and_corrupt_streams_are_refused_without_a_panic() {
    for o in [BASE, Opts { name: KHR, version: 1, triangles: false, ..BASE }] {
        let vs = views(o);
        let name = o.name;
        for (k, v) in vs.iter().enumerate() {
            let at = format!("bufferViews[{k}].extensions.{name}");
            // Every shorter length of every stream.
            for len in 1..v.stream.len() {
                refused(o, |d| ext_of(d, k)["byteLength"] = json!(len), &at, "stream of bufferViews");
            }
            // A wrong header byte.
            let mut doc = document(Some(o));
            let off = ext_of(&mut doc, k)["byteOffset"].as_u64().unwrap() as usize;
            let bytes = packed_bytes(&doc);
            let mut bad = bytes.clone();
            bad[off] ^= 0x40;
            doc["buffers"][0]["uri"] = json!(uri(&bad));
            let e = parse(&doc).map(|_| ()).unwrap_err();
            assert_eq!(e.location, Location::Json(at.clone()), "{e}");
        }
        // Every byte of the compressed data flipped in turn: refused at a JSON path or decoded, never a panic.
        let doc = document(Some(o));
        let bytes = packed_bytes(&doc);
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0xa5;
            let mut d = doc.clone();
            d["buffers"][0]["uri"] = json!(uri(&bad));
            if let Err(e) = parse(&d) {
                assert!(matches!(&e.location, Location::Json(p) if !p.is_empty()), "{e}");
            }
        }
    }
}

fn packed_bytes(doc: &Value) -> Vec<u8> {
    let u = doc["buffers"][0]["uri"].as_str().unwrap();
    let data = u.split_once(',').unwrap().1;
    let abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let (mut out, mut acc, mut bits) = (Vec::new(), 0u32, 0);
    for c in data.trim_end_matches('=').chars() {
        acc = (acc << 6) | abc.find(c).unwrap() as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    out
}

#[test]
fn a_huge_layout_over_a_tiny_stream_is_refused_before_it_is_allocated() {
    // 2^28 elements of 256 bytes (64 GiB) claimed over a placeholder buffer.
    let mut doc = document(Some(BASE));
    let n: u64 = 1 << 28;
    doc["buffers"][1]["byteLength"] = json!(n * 256);
    doc["bufferViews"][0]["byteLength"] = json!(n * 256);
    doc["bufferViews"][0].as_object_mut().unwrap().remove("byteStride");
    let x = ext_of(&mut doc, 0);
    x["count"] = json!(n);
    x["byteStride"] = json!(256);
    let e = parse(&doc).map(|_| ()).unwrap_err();
    assert_eq!(e.location, Location::Json(X0.into()), "{e}");
    assert!(e.message.contains("element budget"), "{e}");

    // A real, valid stream of a million constant words (v1 codes them in about a kilobyte
    // per 256 elements' control bytes) is refused the same way: 4 MiB from a few KiB.
    let count = 1 << 20;
    let stream = encode_vertex_buffer(
        &vec![0u8; 4 * count],
        count,
        4,
        VertexEncoding::new(1, 2).unwrap(),
        &mut Workspace::new(Limits::default()),
    )
    .unwrap();
    assert!(stream.len() < 8192, "{}", stream.len());
    let doc = json!({
        "asset": { "version": "2.0" }, "extensionsRequired": [KHR], "extensionsUsed": [KHR],
        "scenes": [{ "nodes": [0] }], "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
        "accessors": [{ "bufferView": 0, "componentType": 5126, "count": count / 3 - 1, "type": "VEC3" }],
        "bufferViews": [{ "buffer": 1, "byteLength": 4 * count, "extensions": { (KHR): {
            "buffer": 0, "byteLength": stream.len(), "byteStride": 4, "count": count, "mode": "ATTRIBUTES" } } }],
        "buffers": [{ "uri": uri(&stream), "byteLength": stream.len() }, { "byteLength": 4 * count }]
    });
    let e = parse(&doc).map(|_| ()).unwrap_err();
    assert!(e.message.contains("element budget"), "{e}");
}

#[test]
fn a_fallback_buffer_is_never_read() {
    // Tagged fallback, its uri a file that does not exist: not read, not listed among the files.
    let mut doc = document(Some(BASE));
    doc["buffers"][1]["uri"] = json!("no-such-file.bin");
    let scene = parse(&doc).unwrap();
    assert!(scene.files.is_empty(), "{:?}", scene.files.len());
    // Without the extension in use, a buffer with no uri is still refused.
    let mut doc = document(None);
    doc["buffers"].as_array_mut().unwrap().push(json!({ "byteLength": 4 }));
    let e = parse(&doc).map(|_| ()).unwrap_err();
    assert_eq!(e.location, Location::Json("buffers[1].uri".into()), "{e}");
}

// ---- files written by gltfpack

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshopt").join(name)
}

/// A triangle's corner: position, uv, normal.
type Corner = ([f32; 3], [f32; 2], [f32; 3]);

/// A mesh's triangles as corners (position, uv, normal), each triangle
/// started at its least corner and the list sorted: the same surface whatever
/// order its vertices and triangles are stored in.
fn corners(m: &MeshData) -> Vec<[Corner; 3]> {
    let corner = |i: u32| {
        let i = i as usize;
        (m.positions[i], m.uvs.as_ref().map_or([0.0; 2], |u| u[i]), m.normals.as_ref().map_or([0.0; 3], |n| n[i]))
    };
    let key = |c: &Corner| (c.0.map(f32::to_bits), c.1.map(f32::to_bits));
    let mut out: Vec<_> = m
        .triangles
        .iter()
        .map(|t| {
            let mut c = t.map(corner);
            let first = (0..3).min_by_key(|&k| key(&c[k])).unwrap();
            c.rotate_left(first);
            c
        })
        .collect();
    out.sort_by_key(|t| t.map(|c| key(&c)));
    out
}

#[test]
fn gltfpack_files_decode_to_the_uncompressed_file() {
    let reference = read_gltf(&data("robot-quantized.glb")).unwrap();
    assert!(!reference.meshes.is_empty());
    // EXT without filters stores the reference's own bytes; KHR (-cc) orders
    // vertices its own way and codes normals octahedrally (8 bits).
    for (file, exact) in [("robot-ext.glb", true), ("robot-fallback.gltf", true), ("robot-khr.glb", false)] {
        let scene = read_gltf(&data(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(scene.warnings.is_empty(), "{file}: {:?}", scene.warnings);
        assert_eq!(scene.meshes.len(), reference.meshes.len(), "{file}");
        assert_eq!(scene.instances.len(), reference.instances.len(), "{file}");
        for (m, r) in scene.meshes.iter().zip(&reference.meshes) {
            if exact {
                same_mesh(m, r, 0.0);
                continue;
            }
            let (a, b) = (corners(m), corners(r));
            assert_eq!(a.len(), b.len(), "{file}");
            for (x, y) in a.iter().zip(&b) {
                for (p, q) in x.iter().zip(y) {
                    assert_eq!((p.0, p.1), (q.0, q.1), "{file}");
                    assert!(p.2.iter().zip(q.2).all(|(u, v)| (u - v).abs() <= 0.03), "{file}: {:?} vs {:?}", p.2, q.2);
                }
            }
        }
    }
    // The fallback file's uncompressed buffer is not read: only the compressed one is among its files.
    let scene = read_gltf(&data("robot-fallback.gltf")).unwrap();
    let names: Vec<String> = scene.files.iter().map(|f| f.path.display().to_string()).collect();
    assert!(names.iter().any(|n| n.ends_with("robot-fallback.bin")), "{names:?}");
    assert!(!names.iter().any(|n| n.ends_with(".fallback.bin")), "{names:?}");
}
