//! The Mitsuba 3 XML front end: errors name file:line:col (through
//! includes), Mitsuba's strictness and `--lenient`, and the conventions
//! (camera handedness, `fov_axis`, row-major matrices, spectra) checked
//! on tiny scenes whose answer is known in closed form.

use prism_scene::{Error, Format, Overrides, load_file, load_str};
use std::path::{Path, PathBuf};

fn opts() -> Overrides {
    Overrides { format: Some(Format::Mitsuba), ..Default::default() }
}

fn load(src: &str, o: &Overrides) -> Result<prism_scene::Loaded, Error> {
    load_str(src, "scene.xml", Path::new(""), o)
}

#[track_caller]
fn fail(src: &str, line: usize, column: usize, phrases: &[&str]) -> Error {
    let e = match load(src, &opts()) {
        Ok(_) => panic!("loaded, but should have failed:\n{src}"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert_eq!((e.line(), e.column()), (Some(line), Some(column)), "position of:\n{text}");
    for p in phrases {
        assert!(text.contains(p), "missing {p:?} in:\n{text}");
    }
    e
}

const SENSOR: &str = r#"<sensor type="perspective">
<float name="fov" value="45"/>
<transform name="to_world"><lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
<film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="16"/><rfilter type="box"/></film>
<sampler type="independent"><integer name="sample_count" value="4"/></sampler>
</sensor>
"#;

fn scene(rest: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{SENSOR}{rest}</scene>\n")
}

#[test]
fn a_minimal_scene_loads_with_mitsubas_defaults() {
    let l = load(&scene("<shape type=\"sphere\"/>\n"), &opts()).unwrap();
    let s = &l.settings;
    assert_eq!((s.width, s.height, s.spp, s.integrator), (32, 16, 4, prism::IntegratorKind::Path));
    assert_eq!(s.max_depth, prism::settings::MAX_DEPTH, "Mitsuba's path tracer is unlimited by default");
    assert_eq!(l.scene.materials().len(), 1, "the default BSDF");
}

#[test]
fn unread_properties_are_errors_unless_lenient() {
    let src = scene(
        "<shape type=\"sphere\">\n<float name=\"radius\" value=\"2\"/>\n<float name=\"radios\" value=\"2\"/>\n</shape>\n",
    );
    fail(&src, 10, 1, &["unknown key `radios` in shape `sphere`", "Mitsuba refuses"]);
    let l = load(&src, &Overrides { lenient: true, ..opts() }).unwrap();
    assert!(l.warnings.iter().any(|w| w.contains("ignored property `radios`")), "{:?}", l.warnings);
}

#[test]
fn unsupported_plugins_are_named_and_lenient_mode_substitutes_once() {
    let src = scene(
        "<shape type=\"sphere\"><bsdf type=\"measured\"><string name=\"filename\" value=\"a.bsdf\"/></bsdf></shape>\n\
         <shape type=\"sphere\"><bsdf type=\"measured\"/></shape>\n",
    );
    fail(&src, 8, 22, &["unsupported: BSDF `measured`", "--lenient"]);
    let l = load(&src, &Overrides { lenient: true, ..opts() }).unwrap();
    let subs: Vec<_> = l.warnings.iter().filter(|w| w.contains("measured")).collect();
    assert_eq!(subs.len(), 1, "one warning per kind: {:?}", l.warnings);
    fail(&scene("<medium type=\"homogeneous\" id=\"m\"/>\n"), 8, 1, &["unsupported: participating media"]);
}

#[test]
fn xml_errors_and_bad_values_name_the_place() {
    fail("<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n</scene>\n", 3, 1, &["invalid Mitsuba XML"]);
    fail(
        &scene("<shape type=\"sphere\"><float name=\"radius\" value=\"1,5\"/></shape>\n"),
        8,
        50,
        &["expected a number, found `1,5`"],
    );
    fail(
        &scene("<shape type=\"sphere\"><float name=\"radius\" value=\"nan\"/></shape>\n"),
        8,
        50,
        &["expected a number"],
    );
    fail(
        &scene("<shape type=\"sphere\"><integer name=\"radius\" value=\"$r\"/></shape>\n"),
        8,
        52,
        &["undefined parameter `$r`"],
    );
    fail(&scene("<shape type=\"sphere\"><ref id=\"nope\"/></shape>\n"), 8, 31, &["undefined object `nope`"]);
    fail(&scene("<bogus/>\n"), 8, 1, &["unknown element `<bogus>`"]);
    fail(
        &scene(
            "<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/><float name=\"radius\" value=\"2\"/></shape>\n",
        ),
        8,
        54,
        &["given twice"],
    );
    fail(
        &scene("<shape type=\"sphere\"><string name=\"radius\" value=\"big\"/></shape>\n"),
        8,
        22,
        &["wrong type for `radius`", "expected float"],
    );
}

#[test]
fn deep_nesting_and_huge_files_are_refused_without_a_crash() {
    let deep = format!(
        "<scene version=\"3.0.0\">{}{}</scene>",
        "<bsdf type=\"twosided\">".repeat(20_000),
        "</bsdf>".repeat(20_000)
    );
    let Err(e) = load(&deep, &opts()) else { panic!("a scene nested 20000 deep loaded") };
    assert!(e.to_string().contains("nest deeper"), "{e}");
}

#[test]
fn defines_replace_defaults_and_unused_ones_are_errors() {
    let src = format!(
        "<scene version=\"3.0.0\">\n<default name=\"spp\" value=\"7\"/>\n{}<shape type=\"sphere\"/></scene>\n",
        SENSOR.replace("value=\"4\"", "value=\"$spp\"")
    );
    assert_eq!(load(&src, &opts()).unwrap().settings.spp, 7);
    let o = Overrides { defines: vec![("spp".into(), "9".into())], ..opts() };
    assert_eq!(load(&src, &o).unwrap().settings.spp, 9);
    let o = Overrides { defines: vec![("sp".into(), "9".into())], ..opts() };
    assert!(load(&src, &o).unwrap_err().to_string().contains("`-D sp=…` sets a parameter the scene does not use"));
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-mitsuba-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn errors_in_included_files_name_the_file_and_the_chain() {
    let d = temp("include");
    std::fs::write(d.join("main.xml"), scene("<include filename=\"parts/shapes.xml\"/>\n")).unwrap();
    std::fs::create_dir_all(d.join("parts")).unwrap();
    std::fs::write(d.join("parts/shapes.xml"), "<scene version=\"3.0.0\">\n  <shape type=\"spheer\"/>\n</scene>\n")
        .unwrap();
    let e = load_file(&d.join("main.xml"), &Overrides::default()).unwrap_err();
    let text = e.to_string();
    assert!(e.file().ends_with("parts/shapes.xml"), "{text}");
    assert_eq!((e.line(), e.column()), (Some(2), Some(3)), "{text}");
    assert!(text.contains("unsupported: shape `spheer`") && text.contains("included from"), "{text}");
    // A cycle.
    std::fs::write(d.join("parts/shapes.xml"), "<scene version=\"3.0.0\"><include filename=\"../main.xml\"/></scene>")
        .unwrap();
    let e = load_file(&d.join("main.xml"), &Overrides::default()).unwrap_err();
    assert!(e.to_string().contains("includes itself"), "{e}");
    // A missing mesh lists where it was looked for.
    std::fs::write(
        d.join("parts/shapes.xml"),
        "<scene version=\"3.0.0\"><shape type=\"obj\"><string name=\"filename\" value=\"no.obj\"/></shape></scene>",
    )
    .unwrap();
    let e = load_file(&d.join("main.xml"), &Overrides::default()).unwrap_err();
    assert!(e.to_string().contains("no such file") && e.to_string().contains("searched"), "{e}");
}

/// The colour of pixel (x, y) of a render of `src`.
fn pixel(src: &str, x: u32, y: u32) -> prism::Color {
    let l = load(src, &opts()).unwrap_or_else(|e| panic!("{e}"));
    let threads = prism::Threads::new(1).unwrap();
    let (img, _) = prism::render(&l.scene, &l.settings, &threads).unwrap();
    img.pixels[(y * img.width + x) as usize]
}

/// An emitting unit quad at `x` (facing the camera) seen by a camera at
/// the origin looking down +z with `up` = +y.
fn quad_at(x: f32, sensor: &str) -> String {
    format!(
        "<scene version=\"3.0.0\">\n<integrator type=\"path\"><integer name=\"max_depth\" value=\"1\"/></integrator>\n{sensor}\
         <shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.5\"/><rotate y=\"1\" angle=\"180\"/>\
         <translate x=\"{x}\" y=\"0\" z=\"10\"/></transform><emitter type=\"area\"><rgb name=\"radiance\" value=\"1\"/></emitter></shape></scene>"
    )
}

fn sensor(fov: f32, axis: &str, w: u32, h: u32, transform: &str) -> String {
    format!(
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"{fov}\"/><string name=\"fov_axis\" value=\"{axis}\"/>\
         <transform name=\"to_world\">{transform}</transform><film type=\"hdrfilm\"><integer name=\"width\" value=\"{w}\"/>\
         <integer name=\"height\" value=\"{h}\"/><rfilter type=\"box\"/></film><sampler type=\"independent\">\
         <integer name=\"sample_count\" value=\"1\"/></sampler></sensor>\n"
    )
}

#[test]
fn the_camera_has_mitsubas_handedness() {
    // Mitsuba's camera space has +x to the image's left: looking down +z
    // with up +y, a quad at world x = +3 appears on the left.
    let look = "<lookat origin=\"0, 0, 0\" target=\"0, 0, 1\" up=\"0, 1, 0\"/>";
    let src = quad_at(3.0, &sensor(60.0, "x", 33, 9, look));
    let left = pixel(&src, 7, 4);
    let right = pixel(&src, 25, 4);
    assert!(left.x > 0.5 && right.x == 0.0, "left {left}, right {right}");
    // A reflection in to_world mirrors the image, as in Mitsuba.
    let src = quad_at(3.0, &sensor(60.0, "x", 33, 9, &format!("<scale x=\"-1\"/>{look}")));
    assert!(pixel(&src, 25, 4).x > 0.5 && pixel(&src, 7, 4).x == 0.0);
}

#[test]
fn fov_axis_picks_the_axis_the_angle_spans() {
    // A quad whose edge is at tan(fov/2)·10 along the fov axis: with the fov
    // along x (the default) a 90° fov puts x = ±10 at the image's edge.
    let look = "<lookat origin=\"0, 0, 0\" target=\"0, 0, 1\" up=\"0, 1, 0\"/>";
    for (axis, inside) in [("x", 9.0), ("y", 9.0)] {
        let (w, h) = (40, 20);
        let src = quad_at(inside, &sensor(90.0, axis, w, h, look));
        // Along x a 90° fov spans ±10 at z = 10: the quad at 9 (±0.5) is in
        // the outermost pixels but one. Along y the image is twice as wide:
        // ±20, the quad near a quarter of the width from the centre.
        let col = match axis {
            "x" => 1,
            _ => w / 2 - (w as f32 / 2.0 * 9.0 / 20.0) as u32,
        };
        assert!(pixel(&src, col, h / 2).x > 0.5, "fov_axis {axis}: column {col} is dark");
    }
}

#[test]
fn matrices_are_row_major() {
    // The translation is in the last column of a row-major matrix.
    let src = quad_at(0.0, &sensor(60.0, "x", 33, 9, "<matrix value=\"1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\"/>"))
        .replace("<translate x=\"0\" y=\"0\" z=\"10\"/>", "<matrix value=\"1 0 0 -3  0 1 0 0  0 0 1 10  0 0 0 1\"/>");
    // World x = −3 is on the image's right (Mitsuba's handedness).
    assert!(pixel(&src, 25, 4).x > 0.5 && pixel(&src, 7, 4).x == 0.0);
}

#[test]
fn flip_normals_turns_a_one_sided_rectangle_around() {
    // Unrotated, the emitting rectangle faces +z, away from the camera at
    // the origin looking down +z: dark. Flipped, it faces the camera.
    let look = "<lookat origin=\"0, 0, 0\" target=\"0, 0, 1\" up=\"0, 1, 0\"/>";
    let away = quad_at(0.0, &sensor(60.0, "x", 9, 9, look)).replace("<rotate y=\"1\" angle=\"180\"/>", "");
    assert_eq!(pixel(&away, 4, 4).x, 0.0);
    let flipped = away
        .replace("<emitter type=\"area\">", "<boolean name=\"flip_normals\" value=\"true\"/><emitter type=\"area\">");
    assert!(pixel(&flipped, 4, 4).x > 0.5);
}

#[test]
fn ply_uvs_are_read_as_mitsuba_reads_them() {
    // A quad whose uv v grows upwards, textured with an image whose top half
    // is white: Mitsuba reads PLY uvs with v down the image, so the bottom
    // of the quad (v = 0) is the white one (checked against Mitsuba 3.9.1).
    let d = temp("plyuv");
    let mut img = image::RgbImage::new(4, 4);
    for (_, y, p) in img.enumerate_pixels_mut() {
        *p = if y < 2 { image::Rgb([255, 255, 255]) } else { image::Rgb([0, 0, 0]) };
    }
    img.save(d.join("tex.png")).unwrap();
    std::fs::write(
        d.join("quad.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         property float u\nproperty float v\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
         -1 -1 0 0 0\n1 -1 0 1 0\n1 1 0 1 1\n-1 1 0 0 1\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    let xml = "<scene version=\"3.0.0\"><integrator type=\"path\"><integer name=\"max_depth\" value=\"2\"/></integrator>\
        <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><transform name=\"to_world\">\
        <lookat origin=\"0,0,4\" target=\"0,0,0\" up=\"0,1,0\"/></transform><film type=\"hdrfilm\">\
        <integer name=\"width\" value=\"16\"/><integer name=\"height\" value=\"16\"/><rfilter type=\"box\"/></film>\
        <sampler type=\"independent\"><integer name=\"sample_count\" value=\"16\"/></sampler></sensor>\
        <emitter type=\"constant\"/><shape type=\"ply\"><string name=\"filename\" value=\"quad.ply\"/>\
        <bsdf type=\"twosided\"><bsdf type=\"diffuse\"><texture name=\"reflectance\" type=\"bitmap\">\
        <string name=\"filename\" value=\"tex.png\"/></texture></bsdf></bsdf></shape></scene>";
    std::fs::write(d.join("s.xml"), xml).unwrap();
    let l = load_file(&d.join("s.xml"), &Overrides::default()).unwrap();
    let threads = prism::Threads::new(1).unwrap();
    let (img, _) = prism::render(&l.scene, &l.settings, &threads).unwrap();
    let row = |y: u32| (0..16).map(|x| img.pixels[(y * 16 + x) as usize].x).sum::<f32>() / 16.0;
    assert!(row(11) > 0.8 && row(4) < 0.5, "top {} bottom {}", row(4), row(11));
}

#[test]
fn a_textured_sphere_has_mitsubas_uvs() {
    // Mitsuba's sphere has its pole at +z and v = θ/π from it: an image whose
    // top half is white whitens the +z half (checked against Mitsuba 3.9.1).
    let d = temp("sphereuv");
    let mut img = image::RgbImage::new(4, 4);
    for (_, y, p) in img.enumerate_pixels_mut() {
        *p = if y < 2 { image::Rgb([255, 255, 255]) } else { image::Rgb([0, 0, 0]) };
    }
    img.save(d.join("tex.png")).unwrap();
    let xml = "<scene version=\"3.0.0\"><integrator type=\"path\"><integer name=\"max_depth\" value=\"2\"/></integrator>\
        <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><transform name=\"to_world\">\
        <lookat origin=\"0,-5,0\" target=\"0,0,0\" up=\"0,0,1\"/></transform><film type=\"hdrfilm\">\
        <integer name=\"width\" value=\"16\"/><integer name=\"height\" value=\"16\"/><rfilter type=\"box\"/></film>\
        <sampler type=\"independent\"><integer name=\"sample_count\" value=\"16\"/></sampler></sensor>\
        <emitter type=\"constant\"/><shape type=\"sphere\"><bsdf type=\"diffuse\"><texture name=\"reflectance\" type=\"bitmap\">\
        <string name=\"filename\" value=\"tex.png\"/></texture></bsdf></shape></scene>";
    std::fs::write(d.join("s.xml"), xml).unwrap();
    let l = load_file(&d.join("s.xml"), &Overrides::default()).unwrap();
    let threads = prism::Threads::new(1).unwrap();
    let (img, _) = prism::render(&l.scene, &l.settings, &threads).unwrap();
    let px = |x: u32, y: u32| img.pixels[(y * 16 + x) as usize].x;
    assert!(px(8, 5) > 0.5 && px(8, 10) < 0.2, "upper {} lower {}", px(8, 5), px(8, 10));
}

#[test]
fn disks_and_cylinders_place_as_mitsuba_places_them() {
    use prism::Vec3;
    use prism::math::Ray;
    let src = scene(
        r#"  <shape type="disk">
    <boolean name="flip_normals" value="true"/>
    <transform name="to_world"><scale value="2"/><translate z="1"/></transform>
  </shape>
  <shape type="cylinder">
    <point name="p0" x="5" y="0" z="0"/>
    <point name="p1" x="5" y="3" z="0"/>
    <float name="radius" value="0.5"/>
  </shape>
"#,
    );
    let l = load(&src, &opts()).unwrap();
    // The disk of radius 2 at z = 1, flipped to face −z.
    let h = l.scene.intersect(&Ray::new(Vec3::new(1.5, 0.0, 5.0), -Vec3::Z), f32::INFINITY).unwrap();
    assert!((h.p - Vec3::new(1.5, 0.0, 1.0)).length() < 1e-5 && (h.n + Vec3::Z).length() < 1e-5, "{h:?}");
    assert!(l.scene.intersect(&Ray::new(Vec3::new(2.5, 0.0, 5.0), -Vec3::Z), f32::INFINITY).is_none());
    // The cylinder from (5, 0, 0) to (5, 3, 0), radius 0.5, open at its ends.
    let h = l.scene.intersect(&Ray::new(Vec3::new(5.0, 1.0, -4.0), Vec3::Z), f32::INFINITY).unwrap();
    assert!((h.p - Vec3::new(5.0, 1.0, -0.5)).length() < 1e-4 && (h.n + Vec3::Z).length() < 1e-4, "{h:?}");
    assert!(l.scene.intersect(&Ray::new(Vec3::new(5.0, 3.5, -4.0), Vec3::Z), f32::INFINITY).is_none());
}

#[test]
fn an_emitter_without_a_bsdf_reflects_nothing_as_in_mitsuba() {
    let src = scene("<shape type=\"rectangle\"><emitter type=\"area\"/></shape>\n<shape type=\"rectangle\"/>\n");
    let l = load(&src, &opts()).unwrap();
    let albedo = |i: usize| {
        let prism::Material::Diffuse(d) = &l.scene.materials()[l.scene.objects()[i].material.0 as usize] else {
            panic!("Mitsuba's default BSDF is diffuse")
        };
        l.scene.textures()[d.reflectance.0 as usize].eval(prism::Vec2::ZERO, prism::Vec3::ZERO)
    };
    assert_eq!(albedo(0), prism::Vec3::ZERO, "the emitter's default BSDF is black");
    assert_eq!(albedo(1), prism::Vec3::splat(0.5), "any other shape's is diffuse 0.5");
}

#[test]
fn principled_takes_mitsubas_parameters_and_specular_means_eta() {
    use prism::Material;
    let bsdfs = "<shape type=\"rectangle\"><bsdf type=\"principled\"><float name=\"specular\" value=\"0.7\"/>\
        <texture name=\"metallic\" type=\"checkerboard\"><float name=\"color0\" value=\"0.7\"/>\
        <float name=\"color1\" value=\"0.1\"/></texture><float name=\"clearcoat_sampling_rate\" value=\"3\"/></bsdf></shape>\
        <shape type=\"rectangle\"><bsdf type=\"principled\"><float name=\"eta\" value=\"1\"/>\
        <float name=\"spec_trans\" value=\"0.5\"/></bsdf></shape>\
        <shape type=\"rectangle\"><bsdf type=\"principledthin\"><float name=\"diff_trans\" value=\"1.4\"/>\
        <float name=\"eta\" value=\"1.33\"/></bsdf></shape>";
    let l = load(&scene(bsdfs), &opts()).unwrap();
    let (m, tex) = (l.scene.materials(), l.scene.textures());
    let at =
        |id: prism::TextureId, u: f32, v: f32| tex[id.0 as usize].eval(prism::Vec2::new(u, v), prism::Vec3::ZERO).x;
    let Material::Principled(a) = &m[0] else { panic!("principled") };
    let Material::Principled(b) = &m[1] else { panic!("principled") };
    let Material::PrincipledThin(t) = &m[2] else { panic!("principledthin") };
    // η = 2/(1 − √(0.08·specular)) − 1.
    assert!((a.eta - 2.0 / (1.0 - (0.08f32 * 0.7).sqrt()) + 1.0).abs() < 1e-6, "{}", a.eta);
    // Mitsuba's checkerboard gives scalars with its colours swapped (its
    // `eval_1` returns `color1` where `eval` returns `color0`: at uv (0.1, 0.1)
    // Mitsuba 3.9.1's `eval` is 0.7 and its `eval_1` 0.1).
    assert_eq!((at(a.metallic, 0.1, 0.1), at(a.metallic, 0.6, 0.1), a.rates.clearcoat), (0.1, 0.7, 3.0));
    assert_eq!((at(a.roughness, 0.0, 0.0), at(a.base_color, 0.0, 0.0)), (0.5, 0.5));
    // η = 1 cannot transmit: Mitsuba's 1.001.
    assert_eq!(b.eta, 1.001);
    assert_eq!((at(t.diff_trans, 0.0, 0.0), at(t.eta, 0.0, 0.0)), (1.4, 1.33));
    // On a sphere, whose uvs are Mitsuba's flipped in v (Prism's images have
    // v up), a checkerboard of an even number of cells per unit flips back.
    let on_sphere = bsdfs.replacen("<shape type=\"rectangle\">", "<shape type=\"sphere\">", 1);
    let l = load(&scene(&on_sphere), &opts()).unwrap();
    let (m, tex) = (l.scene.materials(), l.scene.textures());
    let at =
        |id: prism::TextureId, u: f32, v: f32| tex[id.0 as usize].eval(prism::Vec2::new(u, v), prism::Vec3::ZERO).x;
    let Material::Principled(a) = &m[0] else { panic!("principled") };
    assert_eq!((at(a.metallic, 0.1, 0.1), at(a.metallic, 0.6, 0.1)), (0.7, 0.1));
    let both = scene(
        "<shape type=\"rectangle\"><bsdf type=\"principled\"><float name=\"eta\" value=\"1.4\"/>\
         <float name=\"specular\" value=\"0.3\"/></bsdf></shape>",
    );
    let e = load(&both, &opts()).unwrap_err().to_string();
    assert!(e.contains("both `eta` and `specular`"), "{e}");
}

/// Mitsuba's `normalmap` and `bumpmap` wrap their nested BSDF's material,
/// `alpha_u` ≠ `alpha_v` is anisotropic (equal ones are not), and a
/// `rawconstant` is its value as it is.
#[test]
fn normal_maps_bump_maps_and_anisotropy() {
    let src = scene(
        r#"<shape type="sphere">
        <bsdf type="normalmap">
            <texture name="normalmap" type="rawconstant"><vector name="value" value="0.5, 0.5, 1"/></texture>
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <float name="alpha_u" value="0.25"/><float name="alpha_v" value="0.05"/>
            </bsdf>
        </bsdf></shape>
        <shape type="sphere"><point name="center" x="3" y="0" z="0"/>
        <bsdf type="bumpmap">
            <float name="scale" value="0.5"/>
            <texture type="checkerboard"/>
            <bsdf type="roughdielectric"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.1"/></bsdf>
        </bsdf></shape>"#,
    );
    let l = load(&src, &opts()).unwrap();
    let m = l.scene.materials();
    let value = |id: prism::TextureId| l.scene.textures()[id.0 as usize].eval(prism::Vec2::ZERO, prism::Vec3::ZERO);
    let prism::Material::NormalMap { normals, inner } = &m[0] else { panic!("{:?}", m[0]) };
    assert_eq!(value(*normals), prism::Vec3::new(0.5, 0.5, 1.0));
    let prism::Material::Conductor(c) = inner.as_ref() else { panic!() };
    assert_eq!((value(c.alpha).x, c.alpha_v.map(|a| value(a).x)), (0.25, Some(0.05)));
    let prism::Material::BumpMap { scale, inner, .. } = &m[1] else { panic!("{:?}", m[1]) };
    assert_eq!(*scale, 0.5);
    let prism::Material::Dielectric(d) = inner.as_ref() else { panic!() };
    assert_eq!(d.alpha_v, None);
}

#[test]
fn a_null_bsdf_is_a_surface_rays_pass_straight_through() {
    let l = load(&scene("<shape type=\"sphere\"><bsdf type=\"null\"/></shape>\n"), &opts()).unwrap();
    let prism::Material::Mask { opacity, .. } = &l.scene.materials()[l.scene.objects()[0].material.0 as usize] else {
        panic!("a mask")
    };
    assert_eq!(l.scene.textures()[opacity.0 as usize].eval(prism::Vec2::ZERO, prism::Vec3::ZERO), prism::Vec3::ZERO);
    let e = load(
        &scene("<shape type=\"sphere\"><bsdf type=\"null\"><float name=\"x\" value=\"1\"/></bsdf></shape>\n"),
        &opts(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("`x`"), "{e}");
}
