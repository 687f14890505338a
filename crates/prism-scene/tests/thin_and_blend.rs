//! Thin dielectrics, diffuse transmitters and blends through every front
//! end: TOML's `thin_dielectric`, `diffuse_transmission` and `blend`,
//! Mitsuba's `thindielectric` and `blendbsdf`, pbrt-v4's `thindielectric`,
//! `diffusetransmission` and `mix`: their parameters and defaults reach the
//! materials, `prism convert` writes them back, and bad input is refused at
//! its place.

use prism::material::{BlendMaterial, BlendMode};
use prism::{Material, Vec2, Vec3};
use prism_scene::{Error, Format, Loaded, Overrides, load_file, load_str};
use std::path::{Path, PathBuf};

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-thin-blend-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn load(src: &str, file: &str, format: Format) -> Result<Loaded, Error> {
    load_str(src, file, Path::new(""), &Overrides { format: Some(format), ..Default::default() })
}

#[track_caller]
fn fail(src: &str, file: &str, format: Format, line: usize, column: usize, phrases: &[&str]) {
    let e = match load(src, file, format) {
        Ok(_) => panic!("loaded, but should have failed:\n{src}"),
        Err(e) => e,
    };
    let text = e.to_string();
    assert_eq!((e.line(), e.column()), (Some(line), Some(column)), "position of:\n{text}");
    for p in phrases {
        assert!(text.contains(p), "missing {p:?} in:\n{text}");
    }
}

fn value(l: &Loaded, id: prism::TextureId) -> Vec3 {
    l.scene.textures()[id.0 as usize].eval(Vec2::ZERO, Vec3::ZERO)
}

fn material(l: &Loaded, object: usize) -> &Material {
    &l.scene.materials()[l.scene.objects()[object].material.0 as usize]
}

const CAMERA: &str = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n";

#[test]
fn toml_kinds_load_with_their_defaults_and_convert_back() {
    let dir = temp_dir("toml");
    let src = format!(
        "{CAMERA}[textures.wear]\ntype = \"checker2d\"\neven = 0\nodd = 1\n\
         [materials.pane]\ntype = \"thin_dielectric\"\nior = 1.7\next_ior = 1.2\n\
         specular_reflectance = 0.9\nspecular_transmittance = [0.5, 0.6, 0.7]\n\
         [materials.pane0]\ntype = \"thin_dielectric\"\n\
         [materials.paper]\ntype = \"diffuse_transmission\"\ncolor = 0.5\ntransmittance = 0.3\nscale = 1.5\n\
         [materials.paper0]\ntype = \"diffuse_transmission\"\n\
         [materials.red]\ntype = \"diffuse\"\ncolor = [0.8, 0.1, 0.1]\n\
         [materials.worn]\ntype = \"blend\"\nmaterials = [\"red\", \"pane\"]\nweight = \"wear\"\n\
         [materials.speckle]\ntype = \"blend\"\nmaterials = [\"worn\", \"paper\"]\nmode = \"stochastic\"\n\
         emission = 2\n\
         [[objects]]\ntype = \"sphere\"\nmaterial = \"speckle\"\n\
         [[objects]]\ntype = \"sphere\"\nmaterial = \"pane0\"\n\
         [[objects]]\ntype = \"sphere\"\nmaterial = \"paper0\"\n"
    );
    let path = dir.join("scene.toml");
    std::fs::write(&path, &src).unwrap();
    let check = |l: &Loaded| {
        let Material::Blend(BlendMaterial { weight, materials, mode: BlendMode::Stochastic, emission: Some(e) }) =
            material(l, 0)
        else {
            panic!("{:?}", material(l, 0))
        };
        assert_eq!((value(l, *weight), e.radiance), (Vec3::splat(0.5), Vec3::splat(2.0)));
        let [Material::Blend(worn), Material::DiffuseTransmission(paper)] = &**materials else {
            panic!("{materials:?}")
        };
        assert_eq!((worn.mode, value(l, worn.weight)), (BlendMode::Mixture, Vec3::ZERO));
        let [Material::Diffuse(red), Material::ThinDielectric(pane)] = &*worn.materials else { panic!() };
        assert_eq!(value(l, red.reflectance), Vec3::new(0.8, 0.1, 0.1));
        assert_eq!((pane.int_ior, pane.ext_ior), (1.7, 1.2));
        assert_eq!(value(l, pane.specular_reflectance), Vec3::splat(0.9));
        assert_eq!(value(l, pane.specular_transmittance), Vec3::new(0.5, 0.6, 0.7));
        assert_eq!(
            (value(l, paper.reflectance), value(l, paper.transmittance), paper.scale),
            (Vec3::splat(0.5), Vec3::splat(0.3), 1.5)
        );
        let Material::ThinDielectric(pane0) = material(l, 1) else { panic!() };
        assert_eq!((pane0.int_ior, pane0.ext_ior, value(l, pane0.specular_transmittance)), (1.5, 1.0, Vec3::ONE));
        // pbrt-v4's defaults.
        let Material::DiffuseTransmission(p) = material(l, 2) else { panic!() };
        let defaults = (value(l, p.reflectance), value(l, p.transmittance), p.scale);
        assert_eq!(defaults, (Vec3::splat(0.25), Vec3::splat(0.25), 1.0));
    };
    check(&load_file(&path, &Overrides::default()).unwrap());
    let out = dir.join("converted.toml");
    let converted = prism_scene::convert_file(&path, &Overrides::default(), &out).unwrap();
    std::fs::write(&out, &converted.toml).unwrap();
    check(&load_file(&out, &Overrides::default()).unwrap());
    let again = prism_scene::convert_file(&out, &Overrides::default(), &dir.join("again.toml")).unwrap();
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&again.toml), body(&converted.toml), "a converted file converts to itself");
}

#[test]
fn bad_toml_blends_are_refused_at_their_place() {
    let toml = |rest: &str| format!("{CAMERA}[materials.a]\ntype = \"diffuse\"\n{rest}");
    fail(&toml("[materials.b]\ntype = \"blend\"\n"), "s.toml", Format::Toml, 6, 1, &["materials", "material `b`"]);
    fail(
        &toml("[materials.b]\ntype = \"blend\"\nmaterials = [\"a\", \"a\", \"a\"]\n"),
        "s.toml",
        Format::Toml,
        8,
        13,
        &["blends 3 materials", "two"],
    );
    fail(
        &toml("[materials.b]\ntype = \"blend\"\nmaterials = [\"a\", \"c\"]\n"),
        "s.toml",
        Format::Toml,
        8,
        19,
        &["undefined material `c`"],
    );
    fail(
        &toml("[materials.b]\ntype = \"blend\"\nmaterials = [\"a\", \"b\"]\nmode = \"average\"\n"),
        "s.toml",
        Format::Toml,
        9,
        8,
        &["unknown blend mode `average`", "mixture"],
    );
    // A cycle through two blends, named in order.
    fail(
        &toml(
            "[materials.b]\ntype = \"blend\"\nmaterials = [\"a\", \"c\"]\n\
             [materials.c]\ntype = \"blend\"\nmaterials = [\"b\", \"a\"]\n",
        ),
        "s.toml",
        Format::Toml,
        8,
        14,
        &["material `b` blends itself: b → c → b"],
    );
    fail(
        &toml(
            "[materials.l]\ntype = \"diffuse\"\nemission = 3\n[materials.b]\ntype = \"blend\"\nmaterials = [\"a\", \"l\"]\n",
        ),
        "s.toml",
        Format::Toml,
        8,
        12,
        &["material `l`, blended by material `b`, emits light"],
    );
    fail(
        &toml("[materials.b]\ntype = \"blend\"\ncolor = 1\nmaterials = [\"a\", \"a\"]\n"),
        "s.toml",
        Format::Toml,
        8,
        1,
        &["color"],
    );
    fail(
        &toml("[materials.t]\ntype = \"diffuse_transmission\"\nscale = -1\n"),
        "s.toml",
        Format::Toml,
        8,
        9,
        &["scale", ">= 0"],
    );
}

const SENSOR: &str = r#"<sensor type="perspective">
<transform name="to_world"><lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
<film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
</sensor>
"#;

fn xml(rest: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{SENSOR}{rest}</scene>\n")
}

#[test]
fn mitsuba_thindielectric_and_blendbsdf_map_every_parameter() {
    let l = load(
        &xml(r#"<shape type="rectangle"><bsdf type="thindielectric">
<string name="int_ior" value="diamond"/><float name="ext_ior" value="1.2"/>
<rgb name="specular_reflectance" value="0.8"/><rgb name="specular_transmittance" value="0.3, 0.4, 0.5"/>
</bsdf></shape>
<shape type="rectangle"><bsdf type="thindielectric"/></shape>
<shape type="rectangle"><bsdf type="twosided"><bsdf type="blendbsdf">
<texture name="weight" type="checkerboard"/>
<bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.2, 0.3"/></bsdf>
<bsdf type="roughconductor"/>
</bsdf></bsdf></shape>
"#),
        "s.xml",
        Format::Mitsuba,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    let Material::ThinDielectric(t) = material(&l, 0) else { panic!("{:?}", material(&l, 0)) };
    assert_eq!((t.int_ior, t.ext_ior), (2.419, 1.2));
    assert_eq!(
        (value(&l, t.specular_reflectance), value(&l, t.specular_transmittance)),
        (Vec3::splat(0.8), Vec3::new(0.3, 0.4, 0.5))
    );
    // Mitsuba's defaults: BK7 in air.
    let Material::ThinDielectric(t) = material(&l, 1) else { panic!() };
    assert_eq!((t.int_ior, t.ext_ior, value(&l, t.specular_reflectance)), (1.5046, 1.000277, Vec3::ONE));
    let Material::Blend(b) = material(&l, 2) else { panic!("{:?}", material(&l, 2)) };
    assert_eq!(b.mode, BlendMode::Mixture);
    // Mitsuba's checkerboard read as a scalar: its colours exchanged (0.2 at uv 0).
    assert_eq!(value(&l, b.weight), Vec3::splat(0.2));
    // The parts in the order written, seen from both sides inside `twosided`.
    let [Material::Diffuse(d), Material::Conductor(c)] = &*b.materials else { panic!("{:?}", b.materials) };
    assert!(d.two_sided && c.two_sided);
    assert_eq!(value(&l, d.reflectance), Vec3::new(0.1, 0.2, 0.3));
}

#[test]
fn bad_mitsuba_blends_are_refused_as_mitsuba_refuses_them() {
    let blend = |inner: &str| xml(&format!("<shape type=\"sphere\"><bsdf type=\"blendbsdf\">{inner}</bsdf></shape>\n"));
    fail(
        &blend("<bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/>"),
        "s.xml",
        Format::Mitsuba,
        6,
        22,
        &["weight", "refuses"],
    );
    fail(
        &blend("<float name=\"weight\" value=\"0.5\"/><bsdf type=\"diffuse\"/>"),
        "s.xml",
        Format::Mitsuba,
        6,
        22,
        &["`blendbsdf` has 1 nested BSDFs", "two"],
    );
    fail(
        &blend(
            "<float name=\"weight\" value=\"0.5\"/><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/>",
        ),
        "s.xml",
        Format::Mitsuba,
        6,
        123,
        &["3 nested BSDFs"],
    );
    fail(
        &xml(
            "<shape type=\"sphere\"><bsdf type=\"twosided\"><bsdf type=\"blendbsdf\"><float name=\"weight\" value=\"0.5\"/>\
              <bsdf type=\"diffuse\"/><bsdf type=\"thindielectric\"/></bsdf></bsdf></shape>\n",
        ),
        "s.xml",
        Format::Mitsuba,
        6,
        123,
        &["`twosided` cannot wrap a transmissive BSDF", "blendbsdf"],
    );
}

const PBRT: &str = "LookAt 0 0 -5  0 0 0  0 1 0\nCamera \"perspective\"\nPixelFilter \"box\"\nWorldBegin\n";

#[test]
fn pbrt_materials_map_every_parameter() {
    let l = load(
        &format!(
            "{PBRT}MakeNamedMaterial \"matte\" \"string type\" \"diffuse\"\n\
             MakeNamedMaterial \"glass\" \"string type\" \"thindielectric\" \"float eta\" 1.33\n\
             Texture \"amt\" \"float\" \"constant\" \"float value\" 0.7\n\
             Material \"mix\" \"string materials\" [\"matte\" \"glass\"] \"texture amount\" \"amt\"\n\
             Shape \"sphere\"\n\
             Material \"diffusetransmission\" \"rgb reflectance\" [0.5 0.6 0.7] \"rgb transmittance\" [0.1 0.2 0.3] \"float scale\" 2\n\
             Shape \"sphere\"\n\
             Material \"diffusetransmission\"\nShape \"sphere\"\n\
             Material \"mix\" \"string materials\" [\"matte\" \"glass\"]\nShape \"sphere\"\n"
        ),
        "s.pbrt",
        Format::Pbrt,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    let Material::Blend(b) = material(&l, 0) else { panic!("{:?}", material(&l, 0)) };
    assert_eq!((b.mode, value(&l, b.weight)), (BlendMode::Stochastic, Vec3::splat(0.7)));
    let [Material::Diffuse(_), Material::ThinDielectric(t)] = &*b.materials else { panic!("{:?}", b.materials) };
    assert_eq!((t.int_ior, t.ext_ior), (1.33, 1.0));
    let Material::DiffuseTransmission(d) = material(&l, 1) else { panic!() };
    assert_eq!(
        (value(&l, d.reflectance), value(&l, d.transmittance), d.scale),
        (Vec3::new(0.5, 0.6, 0.7), Vec3::new(0.1, 0.2, 0.3), 2.0)
    );
    // pbrt-v4's defaults: 0.25 and 0.25, an amount of 0.5.
    let Material::DiffuseTransmission(d) = material(&l, 2) else { panic!() };
    assert_eq!(
        (value(&l, d.reflectance), value(&l, d.transmittance), d.scale),
        (Vec3::splat(0.25), Vec3::splat(0.25), 1.0)
    );
    let Material::Blend(b) = material(&l, 3) else { panic!() };
    assert_eq!(value(&l, b.weight), Vec3::splat(0.5));
}

#[test]
fn bad_pbrt_mixes_are_refused_at_their_place() {
    let src =
        |rest: &str| format!("{PBRT}MakeNamedMaterial \"matte\" \"string type\" \"diffuse\"\n{rest}Shape \"sphere\"\n");
    fail(&src("Material \"mix\"\n"), "s.pbrt", Format::Pbrt, 6, 10, &["string materials"]);
    fail(
        &src("Material \"mix\" \"string materials\" \"matte\"\n"),
        "s.pbrt",
        Format::Pbrt,
        6,
        35,
        &["`mix` names 1 materials"],
    );
    fail(
        &src(
            "MakeNamedMaterial \"none\" \"string type\" \"interface\"\nMaterial \"mix\" \"string materials\" [\"matte\" \"none\"]\n",
        ),
        "s.pbrt",
        Format::Pbrt,
        7,
        44,
        &["the `interface` material `none` cannot be mixed"],
    );
    fail(
        &src("Material \"mix\" \"string materials\" [\"matte\" \"shiny\"]\n"),
        "s.pbrt",
        Format::Pbrt,
        6,
        44,
        &["undefined material `shiny`"],
    );
    // A mix's displacement is a parameter pbrt-v4 does not read.
    fail(
        &src("Material \"mix\" \"string materials\" [\"matte\" \"matte\"] \"float displacement\" 1\n"),
        "s.pbrt",
        Format::Pbrt,
        6,
        53,
        &["displacement"],
    );
}
