//! Which side a surface faces, through every front end: Mitsuba's
//! `flip_normals` on each shape, pbrt-v4's `ReverseOrientation` on each
//! shape (with its rule for mirroring CTMs), and TOML's `flip_normals`.
//! Each case shoots the same ray at the shape written with and without the
//! flag: the hit is the same point with its normals negated.

use prism::Vec3;
use prism::math::Ray;
use prism_scene::{Format, Loaded, Overrides, load_file, load_str};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-orientation-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The first hit of a ray from `from` towards the origin.
fn hit(l: &Loaded, from: Vec3) -> prism::scene::Hit {
    l.scene.intersect(&Ray::new(from, -from), f32::INFINITY).expect("the ray hits the shape")
}

/// A unit square facing +z as PLY, OBJ and serialized files in `d`.
fn square_files(d: &Path) {
    std::fs::write(
        d.join("square.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         element face 2\nproperty list uchar int vertex_indices\nend_header\n\
         -1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    std::fs::write(d.join("square.obj"), "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n").unwrap();
    // Mitsuba's serialized format, version 4: one mesh, single precision.
    use std::io::Write;
    let mut raw = Vec::new();
    raw.extend_from_slice(&0x1000u32.to_le_bytes());
    raw.extend_from_slice(b"square\0");
    raw.extend_from_slice(&4u64.to_le_bytes());
    raw.extend_from_slice(&2u64.to_le_bytes());
    for v in [-1.0f32, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0] {
        raw.extend_from_slice(&v.to_le_bytes());
    }
    for i in [0u32, 1, 2, 0, 2, 3] {
        raw.extend_from_slice(&i.to_le_bytes());
    }
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(&raw).unwrap();
    let mut out = vec![0x1C, 0x04, 4, 0];
    out.extend_from_slice(&z.finish().unwrap());
    out.extend_from_slice(&0u64.to_le_bytes());
    out.extend_from_slice(&1u32.to_le_bytes());
    std::fs::write(d.join("square.serialized"), out).unwrap();
}

fn mitsuba(d: &Path, name: &str, shape: &str) -> Loaded {
    let xml = format!(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"4\"/>\
         <integer name=\"height\" value=\"4\"/></film></sensor>{shape}</scene>"
    );
    let path = d.join(format!("{name}.xml"));
    std::fs::write(&path, xml).unwrap();
    load_file(&path, &Overrides::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every Mitsuba shape with `flip_normals`: the hit of a ray is the same
/// point and uv, its geometric and shading normals negated (Mitsuba flips
/// both). Rectangles and disks keep their uvs (they were remapped before).
#[test]
fn mitsubas_flip_normals_turns_every_shape_over() {
    let d = temp("mitsuba");
    square_files(&d);
    let shapes = [
        (
            "ply",
            "<shape type=\"ply\"><string name=\"filename\" value=\"square.ply\"/>FLIP</shape>",
            Vec3::new(0.3, 0.2, 3.0),
        ),
        (
            "obj",
            "<shape type=\"obj\"><string name=\"filename\" value=\"square.obj\"/>FLIP</shape>",
            Vec3::new(0.3, 0.2, 3.0),
        ),
        (
            "serialized",
            "<shape type=\"serialized\"><string name=\"filename\" value=\"square.serialized\"/>FLIP</shape>",
            Vec3::new(-0.3, 0.2, -3.0),
        ),
        ("rectangle", "<shape type=\"rectangle\">FLIP</shape>", Vec3::new(0.3, -0.4, 3.0)),
        ("disk", "<shape type=\"disk\">FLIP</shape>", Vec3::new(0.3, 0.2, -3.0)),
        ("sphere", "<shape type=\"sphere\">FLIP</shape>", Vec3::new(1.0, 2.0, 3.0)),
        ("cube", "<shape type=\"cube\">FLIP</shape>", Vec3::new(3.0, 0.5, 0.2)),
        (
            "cylinder",
            "<shape type=\"cylinder\"><point name=\"p1\" x=\"0\" y=\"0\" z=\"2\"/>FLIP</shape>",
            Vec3::new(3.0, 0.5, 1.0),
        ),
    ];
    for (name, xml, from) in shapes {
        let plain = mitsuba(&d, name, &xml.replace("FLIP", ""));
        let flipped = mitsuba(&d, name, &xml.replace("FLIP", "<boolean name=\"flip_normals\" value=\"true\"/>"));
        let (a, b) = (hit(&plain, from), hit(&flipped, from));
        assert_eq!((a.p, a.uv), (b.p, b.uv), "{name}");
        assert_eq!((a.n, a.ns), (-b.n, -b.ns), "{name}: flipping negates both normals");
    }
}

/// Mitsuba 3.9.1 turns a sphere under a mirroring `to_world` inside out
/// (measured: a one-sided emitter then lights only its inside); a second
/// mirror, or `flip_normals`, turns it back.
#[test]
fn a_mirrored_sphere_faces_inwards_as_in_mitsuba() {
    let d = temp("mirror");
    let sphere = |t: &str, flip: bool| {
        let f = if flip { "<boolean name=\"flip_normals\" value=\"true\"/>" } else { "" };
        mitsuba(&d, "s", &format!("<shape type=\"sphere\">{f}<transform name=\"to_world\">{t}</transform></shape>"))
    };
    let from = Vec3::new(0.5, 1.0, 3.0);
    let out = |l: &Loaded| {
        let h = hit(l, from);
        h.n.dot(from - h.p) > 0.0
    };
    assert!(out(&sphere("<scale value=\"2\"/>", false)));
    assert!(!out(&sphere("<scale x=\"-1\"/>", false)), "a mirror turns it inwards");
    assert!(out(&sphere("<scale x=\"-1\"/>", true)), "a mirror and a flip cancel");
    assert!(out(&sphere("<scale x=\"-1\" y=\"-1\"/>", false)), "two mirrors are a rotation");
}

/// A Mitsuba mesh without vertex normals (or with `face_normals`) faces by
/// its winding in world space: a mirroring `to_world` turns it over (Mitsuba
/// 3.9.1 computes its normals after the transform; measured with one-sided
/// emitters). With vertex normals it follows them, which the mirror
/// transforms as Prism does.
#[test]
fn a_mirrored_mitsuba_mesh_faces_by_its_world_winding() {
    let d = temp("mirrored-mesh");
    square_files(&d);
    std::fs::write(
        d.join("normals.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nelement face 2\n\
         property list uchar int vertex_indices\nend_header\n\
         -1 -1 0 0 0 1\n1 -1 0 0 0 1\n1 1 0 0 0 1\n-1 1 0 0 0 1\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    let from = Vec3::new(0.3, 0.2, 3.0);
    let up = |file: &str, extra: &str, mirror: bool| {
        let t = if mirror { "<transform name=\"to_world\"><scale z=\"-1\"/></transform>" } else { "" };
        let l = mitsuba(
            &d,
            "m",
            &format!(
                "<shape type=\"{}\"><string name=\"filename\" value=\"{file}\"/>{extra}{t}</shape>",
                &file[file.find('.').unwrap() + 1..]
            ),
        );
        hit(&l, from).n.z > 0.0
    };
    let face_normals = "<boolean name=\"face_normals\" value=\"true\"/>";
    for file in ["square.ply", "square.obj", "square.serialized"] {
        assert!(up(file, "", false) && up(file, "", true), "{file}: the world winding faces +z either way");
    }
    assert!(up("normals.ply", "", false) && !up("normals.ply", "", true), "the mirrored vertex normals face −z");
    assert!(up("normals.ply", face_normals, true), "face normals: the world winding");
}

fn pbrt(src: &str) -> Loaded {
    let d = temp("pbrt");
    std::fs::write(
        d.join("square.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         element face 1\nproperty list uchar int vertex_indices\nend_header\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 0 1 2 3\n",
    )
    .unwrap();
    let path = d.join("t.pbrt");
    std::fs::write(&path, format!("WorldBegin\n{src}\n")).unwrap();
    load_file(&path, &Overrides { format: Some(Format::Pbrt), ..Default::default() }).unwrap_or_else(|e| panic!("{e}"))
}

/// pbrt-v4's `ReverseOrientation` on the shapes Prism could not turn
/// before: a `plymesh` follows it alone (a mirroring CTM turns its winding
/// and its transformed normal together); a sphere, disk and cylinder turn
/// under it or under a mirroring CTM, and back under both (pbrt-v4's
/// `reverseOrientation ^ transformSwapsHandedness`, checked against its
/// renders in `prism-cli/tests/pbrt-v4/reverse.pbrt`). The mirror through
/// z = 0 leaves each shape where it is; whether its hit faces the ray
/// tells.
#[test]
fn pbrts_reverse_orientation_turns_every_shape_over() {
    let states = ["", "ReverseOrientation", "Scale 1 1 -1", "Scale 1 1 -1\nReverseOrientation"];
    let shapes = [
        ("Shape \"plymesh\" \"string filename\" \"square.ply\"", Vec3::new(0.3, 0.2, 3.0), [true, false, false, true]),
        ("Shape \"sphere\"", Vec3::new(1.0, 2.0, 3.0), [true, false, false, true]),
        ("Shape \"disk\"", Vec3::new(0.3, 0.2, 3.0), [true, false, true, false]),
        ("Shape \"cylinder\"", Vec3::new(3.0, 0.5, 0.2), [true, false, false, true]),
    ];
    for (shape, from, faces) in shapes {
        for (state, want) in states.iter().zip(faces) {
            let h = hit(&pbrt(&format!("{state}\n{shape}")), from);
            assert_eq!(h.n.dot(from - h.p) > 0.0, want, "{shape} under `{state}`: normal {}", h.n);
        }
    }
}

/// TOML's `flip_normals`: read on any object, written back by `convert`.
#[test]
fn tomls_flip_normals_turns_an_object_over() {
    let src = |flip: &str| {
        format!(
            "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.m]\ntype = \"diffuse\"\ncolor = [0.5, 0.5, 0.5]\n\
             [[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\n{flip}"
        )
    };
    let load = |s: &str| load_str(s, "t.toml", Path::new(""), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let from = Vec3::new(0.2, 0.1, 3.0);
    let (a, b) = (hit(&load(&src("")), from), hit(&load(&src("flip_normals = true")), from));
    assert_eq!((a.p, a.n), (b.p, -b.n));
    let e = load_str(&src("flip_normals = 1"), "t.toml", Path::new(""), &Overrides::default()).unwrap_err();
    assert_eq!((e.line(), e.column()), (Some(10), Some(16)), "{e}");
    assert!(e.to_string().contains("flip_normals"), "{e}");
}
