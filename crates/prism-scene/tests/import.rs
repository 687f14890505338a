//! Mesh importers (PLY, OBJ + MTL) and mesh files in scenes: round trips on
//! hand-made files and the models in ../shared/data, every malformed case with
//! its reported line or byte, and instancing that shares one mesh.
//!
//! Why one long file: the OBJ and PLY cases share their file writers and the
//! round-trip checks, and each file under `tests/` is its own binary that
//! links the whole crate graph.

use prism::Vec3;
use prism::math::Ray;
use prism_scene::import::{
    ImportError, ImportedScene, Layout, Location, MeshData, ReadOptions, parse_obj, parse_ply, read_mesh, read_obj,
    read_ply,
};
use prism_scene::{Error, ErrorKind, Overrides, load_file};
use std::path::{Path, PathBuf};

/// A fresh folder under the system temp dir for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-import-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, data: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, data).unwrap();
    path
}

fn ply(src: &[u8]) -> ImportedScene {
    parse_ply(src, Path::new("t.ply")).unwrap_or_else(|e| panic!("{e}"))
}

fn ply_err(src: &[u8]) -> ImportError {
    match parse_ply(src, Path::new("t.ply")) {
        Ok(_) => panic!("parsed, but should have failed:\n{}", String::from_utf8_lossy(src)),
        Err(e) => e,
    }
}

fn obj(src: &str) -> ImportedScene {
    parse_obj(src.as_bytes(), Path::new("t.obj")).unwrap_or_else(|e| panic!("{e}"))
}

fn obj_err(src: &str) -> ImportError {
    match parse_obj(src.as_bytes(), Path::new("t.obj")) {
        Ok(_) => panic!("parsed, but should have failed:\n{src}"),
        Err(e) => e,
    }
}

/// Asserts where the error is and that its message has each phrase.
#[track_caller]
fn check(e: &ImportError, at: Location, phrases: &[&str]) {
    assert_eq!(e.location, at, "location of: {e}");
    let text = e.to_string();
    for p in phrases {
        assert!(text.contains(p), "missing {p:?} in: {text}");
    }
}

// ---------------------------------------------------------------- PLY

const ASCII_HEADER: &str = "ply\nformat ascii 1.0\ncomment made by hand\nobj_info nothing\n\
element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float confidence\n\
property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n\
element face 3\nproperty list uchar int vertex_indices\nproperty uchar flags\n\
element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";

/// The one mesh of a file read in file order (the ray benchmark's layout).
fn read_raw(path: &Path) -> Result<MeshData, ImportError> {
    let mut scene = read_mesh(path, &ReadOptions { layout: Layout::FileOrder })?;
    assert_eq!(scene.meshes.len(), 1, "one mesh in file order");
    Ok(scene.meshes.swap_remove(0))
}

#[test]
fn ply_ascii_round_trip_with_normals_uvs_and_skipped_properties() {
    let src = format!(
        "{ASCII_HEADER}0.1 0 0 9 0 0 1 0 0\n1 0 -0.3 9 0 0 1 1 0\n\n1 1e-3 0 9 0 1 0 1 1\n0 1 0 9 0 0 -1 0 1\n\
         4 0 1 2 3 7\n3 3 2 1 0\n2 0 1 0\n0 1\n"
    );
    let s = ply(src.as_bytes());
    assert_eq!(s.meshes.len(), 1);
    assert_eq!(s.instances.len(), 1);
    assert_eq!(s.instances[0].matrix, prism_scene::import::IDENTITY);
    let m = &s.meshes[0];
    assert_eq!(m.name, "t");
    assert_eq!(m.positions, vec![[0.1, 0.0, 0.0], [1.0, 0.0, -0.3], [1.0, 1e-3, 0.0], [0.0, 1.0, 0.0]]);
    assert_eq!(m.normals.as_deref(), Some(&[[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]][..]));
    assert_eq!(m.uvs.as_deref(), Some(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]][..]));
    // The quad fans out as (0,1,2), (0,2,3); the 2-vertex face is dropped.
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [3, 2, 1]]);
    let w = s.warnings.join("\n");
    assert!(w.contains("dropped 1 face with fewer than 3 vertices"), "{w}");
    assert!(w.contains("skipped element `edge` (1 entry)"), "{w}");
    assert!(w.contains("vertex.confidence, face.flags"), "{w}");
}

/// A binary PLY with many scalar types: x float, y double, z short, an
/// unused uchar and, per face, an unused float list before the indices.
fn binary_ply(big: bool, faces: &[&[u32]]) -> Vec<u8> {
    let format = if big { "binary_big_endian" } else { "binary_little_endian" };
    let mut out = format!(
        "ply\nformat {format} 1.0\nelement vertex 5\nproperty float x\nproperty double y\nproperty short z\n\
         property uchar red\nelement face {}\nproperty list uchar float weights\n\
         property list ushort uint vertex_indices\nend_header\n",
        faces.len()
    )
    .into_bytes();
    macro_rules! put {
        ($v:expr) => {
            out.extend_from_slice(&if big { $v.to_be_bytes() } else { $v.to_le_bytes() })
        };
    }
    for i in 0..5 {
        put!(0.1f32 * i as f32);
        put!(0.1f64 + f64::from(i));
        put!(-(i as i16));
        put!(200u8);
    }
    for f in faces {
        put!(1u8);
        put!(0.5f32);
        put!(f.len() as u16);
        for &v in *f {
            put!(v);
        }
    }
    out
}

#[test]
fn ply_binary_round_trips_in_both_byte_orders() {
    let faces: &[&[u32]] = &[&[0, 1, 2, 3, 4], &[4, 4, 1], &[1, 2]];
    for big in [false, true] {
        let s = ply(&binary_ply(big, faces));
        let m = &s.meshes[0];
        let want: Vec<[f32; 3]> =
            (0..5).map(|i| [0.1f32 * i as f32, (0.1f64 + f64::from(i)) as f32, -(i as f32)]).collect();
        assert_eq!(m.positions, want, "big endian: {big}");
        assert_eq!((m.normals.as_ref(), m.uvs.as_ref()), (None, None));
        // Pentagon → 3 triangles in fan order; the degenerate (4,4,1) is kept.
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [4, 4, 1]]);
        assert!(s.warnings.iter().any(|w| w.contains("dropped 1 face")), "{:?}", s.warnings);
    }
}

#[test]
fn ply_raw_reader_and_crlf_header() {
    let dir = temp_dir("ply-raw");
    let src = "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty double x\r\nproperty double y\r\n\
               property double z\r\nproperty float u\r\nproperty float v\r\nelement face 1\r\n\
               property list uchar uint vertex_index\r\nend_header\r\n\
               0.1 0.2 0.3 0 0\r\n1 0 0 1 0\r\n0 1 0 0 1\r\n3 0 1 2\r\n";
    let path = write(&dir, "tri.PLY", src);
    let raw = read_raw(&path).unwrap();
    // Doubles are parsed as f64, then rounded to f32.
    assert_eq!(raw.positions[0], [0.1f64 as f32, 0.2f64 as f32, 0.3f64 as f32]);
    assert_eq!(raw.triangles, vec![[0, 1, 2]]);
    assert_eq!(raw.uvs, None);
    assert!(read_ply(&path).unwrap().meshes[0].uvs.is_some());
    assert_eq!(read_raw(&path).unwrap(), raw);
    std::fs::remove_dir_all(dir).unwrap();
}

const SMALL: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                     element face 1\nproperty list uchar int vertex_indices\nend_header\n";

#[test]
fn ply_header_errors_name_the_line() {
    check(&ply_err(b"PLY\nformat ascii 1.0\n"), Location::Line(1), &["t.ply:1:", "not a PLY file"]);
    check(&ply_err(b""), Location::Line(1), &["empty"]);
    let e = ply_err(b"ply\nformat binary 1.0\nend_header\n");
    check(&e, Location::Line(2), &["unknown PLY format `binary`", "binary_little_endian"]);
    check(&ply_err(b"ply\nformat ascii 2.0\n"), Location::Line(2), &["unsupported PLY version"]);
    check(&ply_err(b"ply\nelement vertex 1\n"), Location::Line(2), &["no `end_header`", "truncated"]);
    check(&ply_err(b"ply\nelement vertex 0\nend_header\n"), Location::Line(3), &["no `format` line"]);
    let e = ply_err(b"ply\nformat ascii 1.0\nproperty float x\nend_header\n");
    check(&e, Location::Line(3), &["before any `element`"]);
    let e = ply_err(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n");
    check(&e, Location::Line(4), &["unknown property type `flaot`"]);
    let e = ply_err(b"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n");
    check(&e, Location::Line(4), &["count type of a list must be an integer type, found `float`"]);
    let e = ply_err(b"ply\nformat ascii 1.0\nelement vertex -3\nend_header\n");
    check(&e, Location::Line(3), &["must be an integer >= 0, found `-3`"]);
    // An unknown header line is skipped (a repair), and an error it may
    // have caused says it was.
    let e = ply_err(b"ply\nformat ascii 1.0\nfoo bar\nend_header\n");
    check(&e, Location::Line(4), &["no `vertex` element", "the header's unknown line 3, `foo bar`, was skipped"]);
    let src = SMALL.replace("property float y\n", "");
    check(&ply_err(src.as_bytes()), Location::Line(3), &["no `y` property"]);
    let src = SMALL.replace("int vertex_indices", "float vertex_indices");
    check(&ply_err(src.as_bytes()), Location::Line(8), &["vertex indices must have an integer type"]);
    let src = SMALL.replace("vertex_indices", "corners");
    check(
        &ply_err(format!("{src}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").as_bytes()),
        Location::Line(7),
        &["no `vertex_indices`"],
    );
    let src =
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    check(&ply_err(src.as_bytes()), Location::Line(7), &["no `face` element"]);
}

#[test]
fn ply_ascii_body_errors_name_the_line() {
    // Lines 1..=9 are the header, so the vertices are lines 10, 11, 12 and the face line 13.
    let bad = |body: &str| ply_err(format!("{SMALL}{body}").as_bytes());
    let e = bad("0 0 0\n1 0 0\n");
    check(&e, Location::Line(12), &["ends after 2 of the 3 vertices", "truncated, or the count is wrong"]);
    let e = bad("0 0 0\n1 0 0\n0 1 0\n");
    check(&e, Location::Line(13), &["ends after 0 of the 1 face"]);
    // The header claims one more vertex than there is: the face line is read as one.
    let src = SMALL.replace("vertex 3", "vertex 4");
    let e = ply_err(format!("{src}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").as_bytes());
    check(&e, Location::Line(13), &["vertex 3 has more values", "`2` is extra", "wrong count in the header"]);
    check(&bad("0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), Location::Line(11), &["vertex 1 ends before its property `z`"]);
    check(&bad("0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), Location::Line(13), &["face 0: vertex index -1 is negative"]);
    check(
        &bad("0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
        Location::Line(13),
        &["vertex index 3 is out of range", "3 vertices"],
    );
    check(&bad("0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), Location::Line(11), &["vertex 1 has a non-finite `y` (NaN)"]);
    check(&bad("0 0 0\n1 0 0\n0 1e39 0\n3 0 1 2\n"), Location::Line(12), &["non-finite `y` (inf)"]);
    check(
        &bad("0 0 0\n1 0x1 0\n0 1 0\n3 0 1 2\n"),
        Location::Line(11),
        &["`0x1` is not a valid number for property `y`"],
    );
    check(&bad("0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"), Location::Line(13), &["`1.5` is not a valid integer"]);
    check(&bad("0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n"), Location::Line(13), &["negative vertex count"]);
    // Trailing text is ignored with a warning.
    let s = ply(format!("{SMALL}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\nextra\n").as_bytes());
    assert!(s.warnings.iter().any(|w| w.contains("from line 14")), "{:?}", s.warnings);
}

#[test]
fn ply_binary_body_errors_name_the_byte() {
    let faces: &[&[u32]] = &[&[0, 1, 2]];
    let good = binary_ply(false, faces);
    let header = good.len() - 5 * 15 - (1 + 4 + 2 + 12);
    let vertex = |i: usize| header + 15 * i;
    // Truncated inside the face: the error is at the end of the file.
    let e = ply_err(&good[..good.len() - 2]);
    check(&e, Location::Byte((good.len() - 2) as u64), &["at byte", "ends after 0 of the 1 face"]);
    let e = ply_err(&good[..vertex(3) + 1]);
    check(&e, Location::Byte((vertex(3) + 1) as u64), &["ends after 3 of the 5 vertices"]);
    // An index out of range, at the index's own offset (big-endian too).
    for big in [false, true] {
        let data = binary_ply(big, &[&[0, 1, 9]]);
        let face = data.len() - 19; // weights (1 + 4), count (2), three indices
        check(&ply_err(&data), Location::Byte((face + 5 + 2 + 8) as u64), &["vertex index 9 is out of range"]);
    }
    // NaN and infinity in x (float) and y (double).
    let mut nan = good.clone();
    nan[vertex(2)..vertex(2) + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    check(&ply_err(&nan), Location::Byte(vertex(2) as u64), &["vertex 2 has a non-finite `x`"]);
    let mut big = good.clone();
    big[vertex(1) + 4..vertex(1) + 12].copy_from_slice(&1e300f64.to_le_bytes());
    check(
        &ply_err(&big),
        Location::Byte((vertex(1) + 4) as u64),
        &["non-finite `y` (inf, or a double beyond f32 range)"],
    );
    // Negative indices for a signed index type.
    let src = b"ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n\
                property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    let mut neg = src.to_vec();
    neg.push(3);
    for v in [-1i32, 0, 0] {
        neg.extend_from_slice(&v.to_le_bytes());
    }
    check(&ply_err(&neg), Location::Byte((src.len() + 1) as u64), &["vertex index -1 is negative"]);
    // Trailing bytes are ignored with a warning.
    let mut more = good.clone();
    more.extend_from_slice(&[1, 2, 3]);
    assert!(ply(&more).warnings.iter().any(|w| w.contains("ignored 3 bytes")));
}

#[test]
fn ply_huge_counts_do_not_allocate() {
    // Four billion vertices declared, a few bytes given: an error, not an
    // attempt to reserve 48 GB.
    let src = SMALL.replace("vertex 3", "vertex 4000000000").replace("format ascii", "format binary_little_endian");
    let e = ply_err(format!("{src}abcd").as_bytes());
    assert!(e.message.contains("ends after 0 of the 4000000000 vertices"), "{e}");
    let src = SMALL.replace("vertex 3", "vertex 5000000000");
    check(&ply_err(src.as_bytes()), Location::Line(3), &["more than 2³² − 1"]);
    // A face claiming 200 indices with 3 present.
    let src = SMALL.replace("format ascii", "format binary_little_endian");
    let mut b = src.into_bytes();
    b.extend((0..9).flat_map(|i| (i as f32).to_le_bytes()));
    b.push(200);
    b.extend((0..3i32).flat_map(i32::to_le_bytes));
    assert!(ply_err(&b).message.contains("ends after 0 of the 1 face"));
}

// ---------------------------------------------------------------- OBJ

#[test]
fn obj_all_face_formats_split_vertices_by_attributes() {
    let s = obj("\u{feff}# a square four ways\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\n\
         vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nvn 0 0 -1\n\
         o plain\nf 1 2 3 4\n\
         o uv\nf 1/1 2/2 3/3\n\
         o normal\nf 1//1 2//1 3//2\n\
         o both\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf 1/4/1 3/2/1 4/3/1\n");
    let names: Vec<&str> = s.meshes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["plain", "uv", "normal", "both"]);
    let [plain, uv, normal, both] = &s.meshes[..] else { panic!() };
    assert_eq!(plain.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(plain.positions[3], [0.0, 1.0, 0.0], "w is ignored");
    assert_eq!((plain.uvs.as_ref(), plain.normals.as_ref()), (None, None));
    assert_eq!(uv.uvs.as_deref(), Some(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]][..]));
    assert_eq!(normal.normals.as_deref(), Some(&[[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]][..]));
    // Position 1 is used with uvs 1 and 4: two mesh vertices.
    assert_eq!(both.positions.len(), 7);
    assert_eq!(both.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 5, 6]]);
    assert_eq!(both.positions[4], both.positions[0]);
    assert_eq!(both.uvs.as_ref().unwrap()[4], [0.0, 1.0]);
    assert_eq!(s.instances.len(), 4);
    assert!(s.materials.is_empty() && s.meshes.iter().all(|m| m.material.is_none()));
}

#[test]
fn obj_negative_indices_are_relative_and_raw_keeps_file_order() {
    let dir = temp_dir("obj-neg");
    let src = "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nvt 0.5 0.5\nf -4/-1 -2/1 -1/1 4/1\ng second\nf 2 3 5\n";
    let path = write(&dir, "neg.obj", src);
    let s = read_obj(&path).unwrap();
    assert_eq!(s.meshes.len(), 2);
    assert_eq!(s.meshes[0].name, "neg", "faces before any name go to a mesh named after the file");
    // Corners with and without a `vt` are distinct vertices; the uvs are dropped.
    assert_eq!(s.meshes[0].positions.len(), 6);
    assert_eq!(s.meshes[0].uvs, None);
    assert!(
        s.warnings
            .iter()
            .any(|w| w == "mesh `neg` has face vertices without `vt` (3 of 6); its `vt` values are dropped"),
        "{:?}",
        s.warnings
    );
    let raw = read_raw(&path).unwrap();
    assert_eq!(raw.positions.len(), 5, "positions as stored, unused ones too");
    assert_eq!(raw.triangles, vec![[1, 2, 3], [1, 3, 4], [1, 4, 3], [1, 2, 4]]);
    assert_eq!(read_raw(&path).unwrap(), raw);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn obj_errors_name_the_line() {
    let e = obj_err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    check(&e, Location::Line(4), &["t.obj:4:", "v index 4 in a face is out of range", "only 3 `v` lines"]);
    check(&obj_err("v 0 0 0\nf 0 1 1\n"), Location::Line(2), &["index 0", "start at 1"]);
    check(&obj_err("v 0 0 0\nf -2 1 1\n"), Location::Line(2), &["v index -2", "out of range"]);
    check(&obj_err("v 0 0 0\nvt 0 0\nf 1/2 1/1 1/1\n"), Location::Line(3), &["vt index 2", "only 1 `vt` line"]);
    check(&obj_err("v 0 0 0\nf 1//1 1 1\n"), Location::Line(2), &["vn index 1", "no `vn` lines"]);
    check(&obj_err("v 0 0 0\nvt 0 0\nvn 0 0 1\nf 1/1/1/1 1 1\n"), Location::Line(4), &["more than three parts"]);
    check(&obj_err("v 0 0 0\nf 1 a 1\n"), Location::Line(2), &["`a` in a face is not an index"]);
    check(&obj_err("\n\nv 0 0.5.1 0\n"), Location::Line(3), &["`0.5.1` in a `v` line is not a number"]);
    check(&obj_err("v 0 0 inf\n"), Location::Line(1), &["not finite"]);
    check(&obj_err("vn 0 nan 1\n"), Location::Line(1), &["not finite"]);
    check(&obj_err("v 1 2\n"), Location::Line(1), &["`v` has 2 numbers, expected 3"]);
    // An undefined material is a repair, not an error (tests/repairs.rs).
    assert_eq!(obj("v 0 0 0\nusemtl red\nf 1 1 1\n").repairs.len(), 1);
    let e = obj_err("v 0 0 0\n");
    check(&e, Location::File, &["no faces"]);
    // Faces of fewer than 3 vertices are dropped with a count.
    let s = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 1\nf 1 2 3\nl 1 2\ns 1\n");
    let w = s.warnings.join("\n");
    assert!(w.contains("dropped 2 faces with fewer than 3 vertices"), "{w}");
    assert!(w.contains("ignored 1 `l` statement (first at line 7)"), "{w}");
}

#[test]
fn obj_materials_map_to_phong_and_textures_resolve_beside_the_mtl() {
    let dir = temp_dir("obj-mtl");
    std::fs::create_dir_all(dir.join("mat/tex")).unwrap();
    image::RgbImage::from_pixel(1, 1, image::Rgb([10, 20, 30])).save(dir.join("mat/tex/wood.png")).unwrap();
    write(
        &dir,
        "mat/a.mtl",
        "newmtl wood\nKa 1 1 1\nKd 0.5 0.4 0.3\nKs 0.2 0.6 0.4\nNs 30\nmap_Kd -s 2 2 1 tex/wood.png\nmap_Bump n.png\n\
         newmtl mirror\nKd 0.1\nKs 0.9\nillum 3\n",
    );
    write(&dir, "mat/b.mtl", "newmtl glass\nKd 1 1 1\nd 0.2\nNi 1.45\nillum 7\n");
    let path = write(
        &dir,
        "m.obj",
        "mtllib mat/a.mtl mat/b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl glass\nf 1 2 3\nusemtl wood\nf 1 2 3\n\
         usemtl glass\nf 3 2 1\ng other\nf 1 2 3\n",
    );
    let s = read_obj(&path).unwrap();
    let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["wood", "mirror", "glass"]);
    let [wood, mirror, glass] = &s.materials[..] else { panic!() };
    assert_eq!(wood.base_color, [0.5, 0.4, 0.3]);
    assert_eq!(wood.base_texture.as_deref(), Some(dir.join("mat/tex/wood.png").as_path()));
    assert_eq!((wood.ks, wood.exponent, wood.kr, wood.kt), (0.6, 30.0, [0.0; 3], [0.0; 3]));
    assert_eq!((mirror.base_color, mirror.kr), ([0.1; 3], [0.9; 3]));
    assert_eq!((glass.kt, glass.ior, glass.fresnel), ([0.8; 3], 1.45, true));
    // One mesh per (name, material): the two glass runs share one.
    let meshes: Vec<(&str, Option<usize>, usize)> =
        s.meshes.iter().map(|m| (m.name.as_str(), m.material, m.triangles.len())).collect();
    assert_eq!(meshes, [("m", Some(2), 2), ("m", Some(0), 1), ("other", Some(2), 1)]);
    assert!(s.warnings.iter().any(|w| w.contains("a.mtl: ignored MTL statements not used by Prism: `map_Bump` (1)")));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn obj_missing_material_library_or_texture_is_a_repair_at_its_line() {
    let dir = temp_dir("obj-missing");
    let path = write(&dir, "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nmtllib nowhere.mtl\nf 1 2 3\n");
    let s = read_obj(&path).unwrap();
    check(
        &s.repairs[0],
        Location::Line(4),
        &["m.obj:4:", "cannot read material library `nowhere.mtl`", "No such file"],
    );
    // The geometry alone (as a scene with a material override reads it) and
    // the raw reader do not read it.
    assert!(read_mesh(&path, &ReadOptions { layout: Layout::Geometry }).unwrap().repairs.is_empty());
    assert!(read_raw(&path).is_ok());
    write(&dir, "t.mtl", "# textures\nnewmtl a\nKd 1 0 0\nmap_Kd missing.png\n");
    let path = write(&dir, "t.obj", "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    let s = read_obj(&path).unwrap();
    assert_eq!(s.repairs[0].file, dir.join("t.mtl"));
    check(&s.repairs[0], Location::Line(4), &["t.mtl:4:", "missing.png` of material `a` not found"]);
    assert_eq!((s.materials[0].base_texture.as_ref(), s.materials[0].base_color), (None, [1.0, 0.0, 0.0]));
    let bad = |mtl: &str| {
        write(&dir, "bad.mtl", mtl);
        let path = write(&dir, "bad.obj", "mtllib bad.mtl\nv 0 0 0\nf 1 1 1\n");
        read_obj(&path).unwrap_err()
    };
    check(&bad("Kd 1 1 1\n"), Location::Line(1), &["before any `newmtl`"]);
    check(&bad("newmtl x\nKd 1 -1 1\n"), Location::Line(2), &["negative channel"]);
    check(&bad("newmtl x\n\nNs abc\n"), Location::Line(3), &["`abc` in `Ns` is not a number"]);
    check(&bad("newmtl x\nd 1.5\n"), Location::Line(2), &["between 0 and 1"]);
    check(&bad("newmtl x\nKd spectral a.spd\n"), Location::Line(2), &["only RGB"]);
    std::fs::remove_dir_all(dir).unwrap();
}

// ---------------------------------------------------------------- real models

/// `../shared/data/<rel>`, or `None` (with a note) where it is missing.
fn shared(rel: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data").join(rel);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipped: {} is missing", p.display());
        None
    }
}

fn bounds(m: &MeshData) -> ([f32; 3], [f32; 3]) {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in &m.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

#[track_caller]
fn close(a: [f32; 3], b: [f32; 3], tol: f32) {
    assert!((0..3).all(|k| (a[k] - b[k]).abs() <= tol), "{a:?} vs {b:?}");
}

#[test]
fn stanford_bunny_obj_and_ply_agree() {
    let (Some(obj_path), Some(ply_path)) = (shared("bunny/stanford-bunny.obj"), shared("bunny/bunny_binary.ply"))
    else {
        return;
    };
    let o = read_raw(&obj_path).unwrap();
    let p = read_raw(&ply_path).unwrap();
    assert_eq!((o.positions.len(), o.triangles.len()), (35_947, 69_451));
    assert_eq!((p.positions.len(), p.triangles.len()), (35_947, 69_451));
    let (lo, hi) = bounds(&o);
    close(lo, [-0.0947, 0.0330, -0.0619], 1e-4);
    close(hi, [0.0610, 0.1873, 0.0588], 1e-4);
    assert_eq!(o.triangles, p.triangles, "same face order");
    for (a, b) in o.positions.iter().zip(&p.positions) {
        assert!((0..3).all(|k| (f64::from(a[k]) - f64::from(b[k])).abs() <= 5e-7 + 1e-9), "{a:?} vs {b:?}");
    }
    // The render reader gives the same geometry as one mesh.
    let full = read_obj(&obj_path).unwrap();
    assert_eq!(full.meshes.len(), 1);
    assert_eq!(full.meshes[0].triangles.len(), 69_451);
}

#[test]
fn stanford_dragon_binary_and_ascii_agree() {
    let (Some(bin), Some(ascii)) = (shared("dragon/dragon_binary.ply"), shared("dragon/dragon_vrip.ply")) else {
        return;
    };
    let b = read_raw(&bin).unwrap();
    assert_eq!((b.positions.len(), b.triangles.len()), (437_645, 871_414));
    let (lo, hi) = bounds(&b);
    close(lo, [-0.108324, 0.052729, -0.050414], 1e-6);
    close(hi, [0.096566, 0.197173, 0.041208], 1e-6);
    let zero_area = b
        .triangles
        .iter()
        .filter(|t| {
            let [p, q, r] = t.map(|i| Vec3::from_array(b.positions[i as usize]));
            (q - p).cross(r - p) == Vec3::ZERO
        })
        .count();
    assert_eq!(zero_area, 108, "the data README's count, all kept by the raw reader");
    let start = std::time::Instant::now();
    let a = read_raw(&ascii).unwrap();
    eprintln!("dragon_vrip.ply (ASCII) read in {:.2} s", start.elapsed().as_secs_f64());
    assert_eq!(a.triangles.len(), 871_414);
    assert!(a.positions == b.positions, "ASCII parsed to f32 with correct rounding equals the binary floats");
    assert!(a.triangles == b.triangles);
}

// ---------------------------------------------------------------- scenes

/// Six lines: objects appended to it start on line 7.
const CAMERA: &str = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\n[materials.red]\ncolor = [1, 0, 0]\n";

fn load(dir: &Path, scene: &str) -> Result<prism_scene::Loaded, Error> {
    let path = write(dir, "scene.toml", format!("{CAMERA}{scene}"));
    load_file(&path, &Overrides::default())
}

/// A unit square in z = 0 as ASCII PLY with tilted normals and one degenerate triangle.
const SQUARE: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
                      property float nx\nproperty float ny\nproperty float nz\nelement face 2\n\
                      property list uchar int vertex_indices\nend_header\n\
                      0 0 0 0.6 0 0.8\n1 0 0 0.6 0 0.8\n1 1 0 0.6 0 0.8\n0 1 0 0.6 0 0.8\n4 0 1 2 3\n3 0 0 1\n";

#[test]
fn a_thousand_instances_share_one_mesh() {
    let dir = temp_dir("instances");
    write(&dir, "square.ply", SQUARE);
    let mut scene = String::from("[[objects]]\nname = \"tiles\"\ntype = \"mesh\"\nfile = \"square.ply\"\n");
    scene += "transform = [{ scale = 0.5 }]\ninstances = [\n";
    for i in 0..999 {
        scene += &format!("  [{{ translate = [{}, {}, 0] }}],\n", i % 40, i / 40);
    }
    scene += "]\n\n[[objects]]\ntype = \"mesh\"\nfile = \"./square.ply\"\ntransform = [{ translate = [0, 0, -3] }]\n";
    let l = load(&dir, &scene).unwrap();
    assert_eq!(l.scene.meshes().len(), 1, "one mesh for every placement and both spellings of the path");
    assert_eq!(l.scene.objects().len(), 1000);
    assert_eq!(l.scene.objects()[7].name, "tiles #7");
    // The object's own transform applies first, then the instance's.
    let p = l.scene.objects()[41].transform.point(Vec3::new(1.0, 1.0, 0.0));
    assert!((p - Vec3::new(1.5, 1.5, 0.0)).length() < 1e-6, "{p}");
    let s = &l.summary;
    assert_eq!((s.triangles, s.unique_triangles), (2000, 2));
    assert_eq!(s.mesh_files.len(), 1);
    let f = &s.mesh_files[0];
    assert_eq!((f.file.as_str(), f.triangles, f.instances), ("square.ply", 2, 1000));
    assert_eq!((f.bounds.min, f.bounds.max), (Vec3::new(0.0, 0.0, -3.0), Vec3::new(39.5, 24.5, 0.0)));
    let text = s.to_string();
    assert!(text.contains("objects:  1000 (2000 triangles placed, 2 unique), 0 lights"), "{text}");
    assert!(
        text.contains("mesh:     square.ply: 2 triangles, 1000 instances, bounds [0, 0, -3] to [39.5, 24.5, 0]"),
        "{text}"
    );
    // The zero-area triangle is dropped once, with a warning.
    assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
    assert!(l.warnings[0].ends_with("square.ply: dropped 1 zero-area triangle"), "{:?}", l.warnings);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn inline_meshes_take_instances_too() {
    let dir = temp_dir("inline-instances");
    let scene = "[[objects]]\nname = \"tri\"\ntype = \"mesh\"\nmaterial = \"red\"\n\
                 positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\n\
                 instances = [{ translate = [0, 0, 1] }, [{ scale = 2 }, { translate = [5, 0, 0] }], []]\n";
    let l = load(&dir, scene).unwrap();
    assert_eq!((l.scene.meshes().len(), l.scene.objects().len()), (1, 3));
    let names: Vec<&str> = l.scene.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["tri #0", "tri #1", "tri #2"]);
    assert_eq!(l.scene.objects()[1].transform.point(Vec3::X), Vec3::new(7.0, 0.0, 0.0));
    assert!(l.scene.objects()[2].transform.is_identity());
    assert_eq!((l.summary.triangles, l.summary.unique_triangles), (3, 1));
    assert!(l.summary.mesh_files.is_empty());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn smooth_shading_follows_the_file_normals_and_can_be_turned_off() {
    let dir = temp_dir("smooth");
    write(&dir, "square.ply", SQUARE);
    let scene = "[[objects]]\ntype = \"mesh\"\nfile = \"square.ply\"\nmaterial = \"red\"\n\n\
                 [[objects]]\ntype = \"mesh\"\nfile = \"square.ply\"\nsmooth = false\ntransform = [{ translate = [0, 0, -2] }]\n";
    let l = load(&dir, scene).unwrap();
    assert_eq!(l.scene.meshes().len(), 2, "one mesh per shading mode");
    let down = Vec3::new(0.0, 0.0, -1.0);
    let smooth = l.scene.intersect(&Ray::new(Vec3::new(0.5, 0.25, 1.0), down), f32::INFINITY).unwrap();
    assert!((smooth.ns - Vec3::new(0.6, 0.0, 0.8)).length() < 1e-5, "{}", smooth.ns);
    // Only the flat copy is at z = -2; look at it from below the smooth one.
    let flat = l.scene.intersect(&Ray::new(Vec3::new(0.5, 0.25, -1.0), down), f32::INFINITY).unwrap();
    assert!((flat.ns - Vec3::Z).length() < 1e-6, "{}", flat.ns);
    // The override and the default grey.
    assert_ne!(l.scene.objects()[0].material, l.scene.objects()[1].material);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn obj_materials_in_a_scene_and_the_override() {
    let dir = temp_dir("scene-mtl");
    write(&dir, "m.mtl", "newmtl a\nKd 0.2 0.4 0.6\nKs 0.5\nNs 10\n");
    write(&dir, "m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    let l = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"m.obj\"\n").unwrap();
    assert_eq!(l.scene.materials().len(), 2, "the scene's red and the file's `a`");
    let prism::Material::Phong(a) = &l.scene.materials()[1] else { panic!("OBJ materials are Phong") };
    assert_eq!((a.ks, a.exponent, a.ka), (0.5, 10.0, 0.1));
    assert_eq!(l.scene.textures()[a.base.0 as usize], prism::Texture::Constant(Vec3::new(0.2, 0.4, 0.6)));
    // With an override, a missing library does not matter.
    write(&dir, "n.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n");
    let l = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"n.obj\"\nmaterial = \"red\"\n").unwrap();
    assert_eq!(l.scene.materials().len(), 1);
    assert_eq!(l.scene.objects()[0].material, prism::MaterialId(0));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn obj_emission_makes_an_area_light() {
    let dir = temp_dir("scene-ke");
    write(&dir, "l.mtl", "newmtl lamp\nKd 0.5\nKe 4 3 2\n");
    write(&dir, "l.obj", "mtllib l.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lamp\nf 1 2 3\n");
    let l = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"l.obj\"\n").unwrap();
    let e = l.scene.materials()[1].emission().expect("Ke is emission");
    assert_eq!(e.radiance, Vec3::new(4.0, 3.0, 2.0));
    assert_eq!(l.scene.emitters().emitters().len(), 1, "the triangle is an area light");
    std::fs::remove_dir_all(dir).unwrap();
}

/// Asserts the scene position of an error and phrases of its text.
#[track_caller]
fn check_scene(e: &Error, line: usize, column: usize, phrases: &[&str]) {
    let text = e.to_string();
    assert_eq!((e.line(), e.column()), (Some(line), Some(column)), "position of:\n{text}");
    for p in phrases {
        assert!(text.contains(p), "missing {p:?} in:\n{text}");
    }
}

#[test]
fn import_errors_point_at_the_mesh_file_and_the_scene_line() {
    let dir = temp_dir("scene-errors");
    write(&dir, "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"bad.obj\"\n").unwrap_err();
    let bad = dir.join("bad.obj");
    check_scene(
        &e,
        9,
        8,
        &[
            &format!("error: cannot import {}:3: v index 3 in a face is out of range", bad.display()),
            "file = \"bad.obj\"",
        ],
    );
    let ErrorKind::Import(ie) = e.kind() else { panic!("{e}") };
    assert_eq!(ie.location, Location::Line(3));
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"nothing.ply\"\n").unwrap_err();
    check_scene(
        &e,
        9,
        8,
        &["nothing.ply: cannot read the file: No such file", "hint: paths are relative to the scene file"],
    );
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"model.stl\"\n").unwrap_err();
    check_scene(&e, 9, 8, &["unknown mesh file type", ".obj, .ply, .gltf, .glb and .serialized"]);
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"bad.obj\"\npositions = [[0, 0, 0]]\n").unwrap_err();
    check_scene(&e, 10, 1, &["object `mesh 0` has both `file` and `positions`"]);
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nindices = [[0, 1, 2]]\nfile = \"bad.obj\"\n").unwrap_err();
    check_scene(&e, 10, 1, &["has both `file` and `indices`"]);
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"bad.obj\"\ninstances = []\n").unwrap_err();
    check_scene(&e, 10, 13, &["`instances` of object `mesh 0` is empty"]);
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"bad.obj\"\nsmooth = 1\n").unwrap_err();
    check_scene(&e, 10, 10, &["expected a boolean"]);
    let e = load(&dir, "[[objects]]\ntype = \"sphere\"\ninstances = [[]]\nmaterial = \"red\"\n").unwrap_err();
    check_scene(&e, 9, 1, &["unknown key `instances`", "a key of `mesh` objects"]);
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\npositions = [[0, 0, 0]]\nindices = [[0, 0, 0]]\n").unwrap_err();
    check_scene(&e, 7, 1, &["missing required key `material`", "a mesh `file` may omit it"]);
    write(&dir, "flat.ply", SMALL.to_owned() + "0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"flat.ply\"\n").unwrap_err();
    check_scene(&e, 9, 8, &["no triangles with area"]);
    write(&dir, "t.mtl", "newmtl a\nmap_Kd broken.png\n");
    write(&dir, "broken.png", "not a png");
    write(&dir, "t.obj", "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    let e = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"t.obj\"\n").unwrap_err();
    check_scene(&e, 9, 8, &["cannot read texture image", "broken.png", "base texture of material `a`"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_gltf_file_loads_with_its_node_transforms() {
    let Some(path) = shared("gltf/Box/Box.gltf") else {
        return;
    };
    let dir = temp_dir("gltf");
    let scene = format!(
        "[[objects]]\ntype = \"mesh\"\nfile = {:?}\ninstances = [[], [{{ translate = [3, 0, 0] }}]]\n",
        path.display()
    );
    let l = load(&dir, &scene).unwrap();
    assert_eq!(l.scene.meshes().len(), 1);
    assert_eq!(l.summary.mesh_files[0].triangles, 12);
    assert_eq!(l.summary.mesh_files[0].instances, l.scene.objects().len());
    assert_eq!(l.scene.objects().len() % 2, 0);
    std::fs::remove_dir_all(dir).unwrap();
}

/// Warnings of one kind are one line per file with a total, however many
/// meshes share them (a file of 30 meshes gave 30 lines).
#[test]
fn warnings_of_one_kind_are_one_line_per_file() {
    let dir = temp_dir("grouped-warnings");
    let mut obj = String::new();
    for i in 0..30 {
        // Each object: one good triangle and two of zero area.
        let z = -(i as f32) - 1.0;
        obj += &format!("o part{i}\nv 0 0 {z}\nv 1 0 {z}\nv 0 1 {z}\nv 2 2 {z}\nf -4 -3 -2\nf -4 -4 -3\nf -1 -1 -1\n");
    }
    obj += "o flat\nv 0 0 0\nv 1 1 1\nv 2 2 2\nf -3 -2 -1\no flat2\nv 5 0 0\nf -1 -1 -1\n";
    std::fs::write(dir.join("parts.obj"), obj).unwrap();
    let l = load(&dir, "[[objects]]\ntype = \"mesh\"\nfile = \"parts.obj\"\nmaterial = \"red\"\n").unwrap();
    assert_eq!(l.warnings.len(), 2, "{:#?}", l.warnings);
    assert!(
        l.warnings[0].ends_with(
            "parts.obj: dropped 60 zero-area triangles in 30 meshes (`part0`, `part1`, `part2`, `part3`, ...)"
        ),
        "{:?}",
        l.warnings
    );
    assert!(
        l.warnings[1].ends_with("parts.obj: skipped 2 meshes (`flat`, `flat2`): none of their triangles has area"),
        "{:?}",
        l.warnings
    );
    assert_eq!(l.summary.triangles, 30);
    // The files the scene read, by content, relative to the scene's folder.
    let files: Vec<String> = l.files.iter().map(|f| f.path.display().to_string()).collect();
    assert_eq!(files, ["scene.toml", "parts.obj"]);
    std::fs::remove_dir_all(dir).unwrap();
}

/// `read_obj` and `read_ply` read their format whatever the file is called;
/// only `read_mesh` goes by the extension.
#[test]
fn format_readers_ignore_the_extension() {
    let dir = temp_dir("any-extension");
    let p = dir.join("tri.mesh-backup");
    std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert_eq!(read_obj(&p).unwrap().meshes[0].triangles.len(), 1);
    let e = read_mesh(&p, &ReadOptions::default()).unwrap_err();
    assert!(e.message.contains("expected a mesh file ending in .obj"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}
