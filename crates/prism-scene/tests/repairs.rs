//! Files that other tools open: what the OBJ, MTL and PLY readers repair
//! (an undefined material, a missing material library or texture, an
//! unknown PLY header line), each kind one warning per file with a count and
//! its first line, the render going on with the default material; the same
//! messages as errors under `--strict`; and a PLY file's vertex colours as a
//! TOML material's colour.

use prism::math::Ray;
use prism::{Material, Vec3};
use prism_scene::import::{Location, parse_obj, read_obj};
use prism_scene::{Loaded, Overrides, load_file};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-repairs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, data: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, data).unwrap();
    p
}

/// A scene placing `file` with its own materials.
fn scene(dir: &Path, file: &str, strict: bool) -> Result<Loaded, prism_scene::Error> {
    let toml = format!(
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[render]\nwidth = 8\nheight = 8\n\
         [[objects]]\ntype = \"mesh\"\nfile = \"{file}\"\n"
    );
    let path = write(dir, "s.toml", toml);
    load_file(&path, &Overrides { strict, ..Default::default() })
}

/// A quad of two triangles in the z = 0 plane, as `f` lines after `prefix`,
/// `n` times over under `usemtl` names.
const QUAD: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n";

#[test]
fn each_kind_of_repair_is_one_warning_per_file_with_a_count_and_its_first_line() {
    let d = temp("kinds");
    write(
        &d,
        "tex.mtl",
        "newmtl a\nKd 1 0 0\nmap_Kd gone.png\nnewmtl b\nKd 0 1 0\nmap_Kd -s 2 2 1 also gone.png\nNi 0\n",
    );
    // Line 10 is the first `usemtl` of an undefined material; 12 faces use
    // one of two such names, across two groups.
    let mut obj = format!("mtllib tex.mtl\nmtllib none.mtl\n{QUAD}v 2 0 0\nv 3 0 0\nv 2 1 0\nusemtl Default\n");
    obj += &"f 1 2 3\n".repeat(5);
    obj += "g other\nusemtl Other\n";
    obj += &"f 1 3 4\n".repeat(7);
    obj += "usemtl a\nf 5 6 7\nusemtl b\nf 5 6 7\n";
    write(&d, "m.obj", &obj);
    let l = scene(&d, "m.obj", false).unwrap_or_else(|e| panic!("{e}"));
    let (o, m) = (d.join("m.obj").display().to_string(), d.join("tex.mtl").display().to_string());
    let want = [
        format!(
            "{m}: 2 texture files not found: `gone.png` and `also gone.png` (first at line 3; the first is `{}` of \
             material `a`); their materials are used without them",
            d.join("gone.png").display()
        ),
        format!("{m}: material `b` has an `Ni` of 0 or less, which is no index of refraction (at line 7); 1.5 is used"),
        format!(
            "{o}: cannot read material library `none.mtl` (at line 2; `{}`: No such file or directory); its \
             materials are undefined",
            d.join("none.mtl").display()
        ),
        format!(
            "{o}: 12 faces use 2 undefined materials, `Default` and `Other` (first at line 10): its material \
             libraries define `a`, `b`; the default material is used"
        ),
    ];
    for w in &want {
        assert!(l.warnings.contains(w), "missing\n  {w}\nin\n  {}", l.warnings.join("\n  "));
    }
    assert_eq!(l.warnings.len(), want.len(), "{:#?}", l.warnings);
    // The render goes on: the faces without a material get the default grey,
    // the textured ones their colour alone.
    let colour = |x: f32, y: f32| {
        let hit = l.scene.intersect(&Ray::new(Vec3::new(x, y, 3.0), -Vec3::Z), f32::INFINITY).unwrap();
        let Material::Phong(p) = &l.scene.materials()[l.scene.objects()[hit.object as usize].material.0 as usize]
        else {
            panic!("phong")
        };
        l.scene.texture_at(p.base, &hit)
    };
    assert_eq!(colour(0.5, -0.5), Vec3::splat(0.8));
    assert_eq!(colour(-0.5, 0.5), Vec3::splat(0.8));
    assert_eq!(colour(2.2, 0.2), Vec3::new(1.0, 0.0, 0.0));
    std::fs::remove_dir_all(d).unwrap();
}

/// A library two OBJ files read warns of its own repairs once; each OBJ
/// file warns of its own.
#[test]
fn a_shared_library_warns_once() {
    let d = temp("shared");
    write(&d, "lib.mtl", "newmtl a\nmap_Kd gone.png\n");
    for name in ["one.obj", "two.obj"] {
        write(&d, name, format!("mtllib lib.mtl\n{QUAD}usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n"));
    }
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\
                [[objects]]\ntype = \"mesh\"\nfile = \"one.obj\"\n[[objects]]\ntype = \"mesh\"\nfile = \"two.obj\"\n";
    let l = load_file(&write(&d, "s.toml", toml), &Overrides::default()).unwrap();
    let count = |what: &str| l.warnings.iter().filter(|w| w.contains(what)).count();
    assert_eq!(count("texture file"), 1, "{:#?}", l.warnings);
    assert_eq!(count("undefined material `b`"), 2, "{:#?}", l.warnings);
    assert_eq!(l.warnings.len(), 3, "{:#?}", l.warnings);
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn strict_refuses_the_first_repair_with_the_same_message() {
    let d = temp("strict");
    write(&d, "m.obj", format!("{QUAD}\n\nusemtl Default\nf 1 2 3\nf 1 3 4\n"));
    let warned = scene(&d, "m.obj", false).unwrap();
    let message = "2 faces use undefined material `Default` (first at line 7): the file reads no material library \
                   (`mtllib`); the default material is used";
    assert_eq!(warned.warnings, [format!("{}: {message}", d.join("m.obj").display())]);
    let e = scene(&d, "m.obj", true).unwrap_err();
    let text = e.to_string();
    assert!(text.contains(&format!("{}:7: {message}", d.join("m.obj").display())), "{text}");
    assert!(text.contains("`--strict` refuses what a mesh importer would repair"), "{text}");
    // At the object that reads the file.
    assert_eq!(e.line(), Some(9), "{text}");
    // A PLY header line of an unknown keyword, the same way.
    let ply = "ply\nformat ascii 1.0\nCreated by Blender3D 247\nelement vertex 3\nproperty float x\n\
               property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
               end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    write(&d, "t.ply", ply);
    let w = scene(&d, "t.ply", false).unwrap().warnings;
    let message = "skipped 1 header line of an unknown keyword, `Created` (at line 3: `Created by Blender3D 247`)";
    assert_eq!(w, [format!("{}: {message}", d.join("t.ply").display())]);
    let text = scene(&d, "t.ply", true).unwrap_err().to_string();
    assert!(text.contains(&format!("t.ply:3: {message}")), "{text}");
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn what_is_truly_malformed_is_still_refused() {
    let bad = |src: &str| parse_obj(src.as_bytes(), Path::new("t.obj")).unwrap_err();
    let e = bad("v 1e+2 2.e+1 3.1+e2\nf 1 1 1\n");
    assert_eq!(e.location, Location::Line(1));
    assert!(e.message.contains("`3.1+e2` in a `v` line is not a number"), "{e}");
    let e = bad(&format!("{QUAD}usemtl Default\nf 1 2 12\n"));
    assert!(e.message.contains("v index 12 in a face is out of range"), "{e}");
    let e = bad("v 0 0 0\nv 1 0 0\nl 1 2\np 1\n");
    assert!(e.message.contains("no faces") && e.message.contains("points and lines have no surface"), "{e}");
}

#[test]
fn utf16_files_and_unnamed_materials_read_as_other_tools_read_them() {
    let d = temp("utf16");
    write(&d, "u.mtl", "newmtl \nKd 0.25 0.5 0.75\n");
    let text = format!("mtllib u.mtl\n{QUAD}usemtl \nf 1 2 3 4\n");
    let plain = parse_obj(text.as_bytes(), &d.join("x.obj")).unwrap();
    assert!(plain.repairs.is_empty(), "{:?}", plain.repairs);
    assert_eq!((plain.meshes[0].material, plain.materials[0].base_color), (Some(0), [0.25, 0.5, 0.75]));
    for (bom, unit) in [([0xFE, 0xFF], u16::to_be_bytes as fn(u16) -> [u8; 2]), ([0xFF, 0xFE], u16::to_le_bytes)] {
        let mut bytes = bom.to_vec();
        bytes.extend(text.encode_utf16().flat_map(unit));
        let wide = parse_obj(&bytes, &d.join("x.obj")).unwrap();
        assert_eq!((&wide.meshes, &wide.materials), (&plain.meshes, &plain.materials));
    }
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn skipped_attributes_are_one_warning_for_all_meshes() {
    let d = temp("partial");
    let src = format!("{QUAD}vt 0 0\ng a\nf 1/1 2/1 3\ng b\nf 1/1 3 4\ng c\nf 1/1 2/1 3/1\n");
    let path = write(&d, "p.obj", src);
    let s = read_obj(&path).unwrap();
    assert_eq!(
        s.warnings,
        ["2 meshes (`a` and `b`) have face vertices without `vt` (3 of 6); their `vt` values are dropped"]
    );
    std::fs::remove_dir_all(d).unwrap();
}

/// A PLY file's `uchar` colours as a TOML material's colour: the
/// `mesh_attribute` texture, scaled from 0–255, interpolated across the
/// square in the rendered image (the albedo integrator shows the colour).
#[test]
fn a_ply_files_vertex_colours_are_a_tomls_materials_colour() {
    let d = temp("colours");
    let ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
               property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n\
               property list uchar int vertex_indices\nend_header\n\
               -1 -1 0 255 0 0\n1 -1 0 255 0 0\n1 1 0 0 0 255\n-1 1 0 0 0 255\n4 0 1 2 3\n";
    write(&d, "c.ply", ply);
    let toml = "[render]\nwidth = 4\nheight = 4\nspp = 1\nsampling = \"grid\"\nintegrator = \"debug-albedo\"\n\
                [camera]\nprojection = \"orthographic\"\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nheight = 2\n\
                [textures.paint]\ntype = \"mesh_attribute\"\nattribute = \"vertex_color\"\n\
                scale = 0.00392156862745098\n\
                [materials.painted]\ntype = \"diffuse\"\ntexture = \"paint\"\n\
                [[objects]]\ntype = \"mesh\"\nfile = \"c.ply\"\nmaterial = \"painted\"\n";
    let l = load_file(&write(&d, "s.toml", toml), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let threads = prism::Threads::new(1).unwrap();
    let (img, _) = prism::render(&l.scene, &l.settings, &threads).unwrap();
    // Rows from the top: y = 0.75, 0.25, −0.25, −0.75 at pixel centres, so
    // blue = (y + 1) / 2 and red = 1 − blue.
    for row in 0..4 {
        let y = 0.75 - 0.5 * row as f32;
        let want = Vec3::new(1.0 - (y + 1.0) / 2.0, 0.0, (y + 1.0) / 2.0);
        let got = img.get(1, row);
        assert!((got - want).abs().max_element() < 1e-5, "row {row}: {got} != {want}");
    }
    std::fs::remove_dir_all(d).unwrap();
}
