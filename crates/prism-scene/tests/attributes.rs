//! Mesh attributes: a PLY file's vertex and face properties as Mitsuba 3.9.1
//! names and converts them, read by Mitsuba's `mesh_attribute` texture and
//! TOML's `mesh_attribute` texture at a hit, and the errors of a lookup
//! that cannot be made.

use prism::math::Ray;
use prism::{AttributeKind, Material, Vec3};
use prism_scene::import::parse_ply;
use prism_scene::{Loaded, Overrides, load_file};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-attributes-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const HEADER: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n";

/// The unit square as a PLY file: vertex properties `vprops` with values
/// `vvals` (one line per vertex), faces `faces` after `fprops`.
fn square(vprops: &str, vvals: [&str; 4], fprops: &str, faces: &str) -> String {
    let verts = ["-1 -1 0", "1 -1 0", "1 1 0", "-1 1 0"];
    let body: String = verts.iter().zip(vvals).map(|(p, v)| format!("{p} {v}\n")).collect();
    let nf = faces.lines().count();
    format!(
        "{HEADER}{vprops}element face {nf}\nproperty list uchar int vertex_indices\n{fprops}end_header\n{body}{faces}"
    )
}

#[test]
fn ply_properties_become_mitsubas_attributes() {
    let text = square(
        "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty ushort q_x\nproperty float junk\n",
        ["255 0 0 0 1", "0 255 0 65535 2", "0 0 255 32768 3", "10 20 30 1 4"],
        "property float r\nproperty float g\nproperty float b\n",
        "4 0 1 2 3 0.25 0.5 0.75\n",
    );
    let s = parse_ply(text.as_bytes(), Path::new("sq.ply")).unwrap();
    let m = &s.meshes[0];
    let names: Vec<(&str, AttributeKind, usize)> =
        m.attributes.iter().map(|a| (a.name.as_str(), a.kind, a.channels)).collect();
    assert_eq!(
        names,
        [
            ("vertex_color", AttributeKind::Vertex, 3),
            ("vertex_q", AttributeKind::Vertex, 1),
            ("face_color", AttributeKind::Face, 3)
        ]
    );
    // uchar as it is, ushort scaled and sRGB-decoded (as Mitsuba 3.9.1 stores them).
    assert_eq!(m.attributes[0].values[..6], [255.0, 0.0, 0.0, 0.0, 255.0, 0.0]);
    assert_eq!(m.attributes[1].values[..2], [0.0, 1.0]);
    assert!((m.attributes[1].values[2] - 0.214_048_2).abs() < 1e-6, "{}", m.attributes[1].values[2]);
    // One quad: two triangles, each with the face's colour.
    assert_eq!(m.triangles.len(), 2);
    assert_eq!(m.attributes[2].values, [0.25, 0.5, 0.75, 0.25, 0.5, 0.75]);
    assert!(s.warnings.iter().any(|w| w.contains("vertex.junk")), "{:?}", s.warnings);
    // An integer out of its type's range is refused where it is.
    let bad = square("property uchar q_x\n", ["1", "2", "300", "4"], "", "3 0 1 2\n");
    let e = parse_ply(bad.as_bytes(), Path::new("sq.ply")).unwrap_err();
    assert_eq!(e.location, prism_scene::import::Location::Line(13), "{e}");
    assert!(e.message.contains("`300` is out of range for the `uchar` property `q_x`"), "{e}");
}

fn mitsuba(d: &Path, shape: &str) -> Result<Loaded, prism_scene::Error> {
    let xml = format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"4\"/>\
         <integer name=\"height\" value=\"4\"/></film></sensor>\n{shape}\n</scene>\n"
    );
    let path = d.join("s.xml");
    std::fs::write(&path, xml).unwrap();
    load_file(&path, &Overrides::default())
}

fn attribute_shape(file: &str, tex: &str) -> String {
    format!(
        "<shape type=\"ply\"><string name=\"filename\" value=\"{file}\"/><bsdf type=\"diffuse\">\n\
         <texture type=\"mesh_attribute\" name=\"reflectance\">{tex}</texture></bsdf></shape>"
    )
}

/// The texture's value at the hit of a ray down the z axis at (x, y).
fn value_at(l: &Loaded, x: f32, y: f32) -> Vec3 {
    let hit = l.scene.intersect(&Ray::new(Vec3::new(x, y, 3.0), -Vec3::Z), f32::INFINITY).unwrap();
    let Material::Diffuse(m) = &l.scene.materials()[l.scene.objects()[hit.object as usize].material.0 as usize] else {
        panic!("diffuse")
    };
    l.scene.texture_at(m.reflectance, &hit)
}

/// Vertex colours interpolate over the hit triangle, face colours are the
/// face's (also after a zero-area triangle before it is dropped), times
/// `scale`; `uchar` colours are 0 to 255, as in Mitsuba 3.9.1.
#[test]
fn mitsubas_mesh_attribute_reads_the_hit() {
    let d = temp("mitsuba");
    let colours = square(
        "property uchar red\nproperty uchar green\nproperty uchar blue\n",
        ["255 0 0", "0 255 0", "0 0 255", "255 255 255"],
        "property uchar r\nproperty uchar g\nproperty uchar b\n",
        "3 0 0 1 9 9 9\n3 0 1 2 200 100 50\n3 0 2 3 20 40 60\n",
    );
    std::fs::write(d.join("c.ply"), colours).unwrap();
    let tex = "<string name=\"name\" value=\"vertex_color\"/><float name=\"scale\" value=\"0.5\"/>";
    let l = mitsuba(&d, &attribute_shape("c.ply", tex)).unwrap_or_else(|e| panic!("{e}"));
    // (0.5, −0.5) in triangle (0, 1, 2): weights 0.25, 0.5, 0.25.
    let want =
        (Vec3::new(255.0, 0.0, 0.0) * 0.25 + Vec3::new(0.0, 255.0, 0.0) * 0.5 + Vec3::new(0.0, 0.0, 255.0) * 0.25)
            * 0.5;
    assert!((value_at(&l, 0.5, -0.5) - want).length() < 1e-3, "{}", value_at(&l, 0.5, -0.5));
    let l = mitsuba(&d, &attribute_shape("c.ply", "<string name=\"name\" value=\"face_color\"/>")).unwrap();
    assert_eq!(value_at(&l, 0.5, -0.5), Vec3::new(200.0, 100.0, 50.0));
    assert_eq!(value_at(&l, -0.5, 0.5), Vec3::new(20.0, 40.0, 60.0));
}

#[track_caller]
fn refused(d: &Path, shape: &str, line: usize, phrases: &[&str]) {
    let e = match mitsuba(d, shape) {
        Ok(_) => panic!("loaded, but should have failed:\n{shape}"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert_eq!(e.line(), Some(line), "{text}");
    for p in phrases {
        assert!(text.contains(p), "missing {p:?} in:\n{text}");
    }
}

/// Lookups Mitsuba cannot make are refused when the scene is built, at the
/// shape or texture at fault.
#[test]
fn impossible_lookups_are_refused_with_their_place() {
    let d = temp("errors");
    let rgba = square(
        "property float r\nproperty float g\nproperty float b\nproperty float a\n",
        ["1 0 0 1", "0 1 0 1", "0 0 1 1", "1 1 1 1"],
        "",
        "3 0 1 2\n",
    );
    std::fs::write(d.join("rgba.ply"), rgba).unwrap();
    let name = |n: &str| format!("<string name=\"name\" value=\"{n}\"/>");
    refused(&d, &attribute_shape("rgba.ply", &name("colour")), 4, &["unknown mesh attribute `colour`", "`vertex_`"]);
    refused(&d, &attribute_shape("rgba.ply", ""), 4, &["`name`"]);
    refused(&d, &attribute_shape("rgba.ply", &name("vertex_colour")), 3, &["`vertex_colour`", "does not have"]);
    // Mitsuba refuses RGBA colours; Prism reads their RGB, as MeshLab and Blender show them.
    let l = mitsuba(&d, &attribute_shape("rgba.ply", &name("vertex_color"))).unwrap_or_else(|e| panic!("{e}"));
    let want = Vec3::new(1.0, 0.0, 0.0) * 0.25 + Vec3::new(0.0, 1.0, 0.0) * 0.5 + Vec3::new(0.0, 0.0, 1.0) * 0.25;
    assert!((value_at(&l, 0.5, -0.5) - want).length() < 1e-5, "{}", value_at(&l, 0.5, -0.5));
    let sphere = format!(
        "<shape type=\"sphere\"><bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" name=\"reflectance\">{}\
         </texture></bsdf></shape>",
        name("vertex_color")
    );
    refused(&d, &sphere, 3, &["only a mesh file's meshes have"]);
    let uv = format!("{}<transform name=\"to_uv\"><scale value=\"2\"/></transform>", name("vertex_color"));
    refused(&d, &attribute_shape("rgba.ply", &uv), 4, &["`to_uv`"]);
}

/// TOML's `mesh_attribute` texture over a PLY file's colours, and the
/// refusal of one projected by a spot light (it has no value off a mesh).
#[test]
fn tomls_mesh_attribute_texture() {
    let d = temp("toml");
    let colours = square(
        "property float red\nproperty float green\nproperty float blue\n",
        ["1 0 0", "0 1 0", "0 0 1", "1 1 1"],
        "",
        "3 0 1 2\n3 0 2 3\n",
    );
    std::fs::write(d.join("c.ply"), colours).unwrap();
    let scene = |extra: &str| {
        let toml = format!(
            "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[textures.vc]\ntype = \"mesh_attribute\"\nscale = 2\n\
             [materials.m]\ntype = \"diffuse\"\ntexture = \"vc\"\n[[objects]]\ntype = \"mesh\"\nfile = \"c.ply\"\n\
             material = \"m\"\n{extra}"
        );
        std::fs::write(d.join("s.toml"), toml).unwrap();
        load_file(&d.join("s.toml"), &Overrides::default())
    };
    let l = scene("").unwrap_or_else(|e| panic!("{e}"));
    let want =
        (Vec3::new(1.0, 0.0, 0.0) * 0.25 + Vec3::new(0.0, 1.0, 0.0) * 0.5 + Vec3::new(0.0, 0.0, 1.0) * 0.25) * 2.0;
    assert!((value_at(&l, 0.5, -0.5) - want).length() < 1e-5);
    let e = scene("[[lights]]\ntype = \"spot\"\nposition = [0, 0, 4]\nlook_at = [0, 0, 0]\ntexture = \"vc\"\n")
        .unwrap_err();
    assert_eq!(e.line(), Some(18), "{e}");
    assert!(e.to_string().contains("a mesh attribute, which has no value off a mesh"), "{e}");
}
