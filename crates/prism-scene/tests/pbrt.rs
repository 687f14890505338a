//! The pbrt-v4 front end: each directive's mapping, errors with their file,
//! line and column (in included files too), and what strict mode refuses and
//! lenient mode substitutes. The conventions checked by rendering are in
//! `pbrt_render.rs`.

use prism::material::CoatedBase;
use prism::{Filter, IntegratorKind, Light, Material, Pattern, Shape, Texture, Vec3};
use prism_scene::{ErrorKind, Format, Loaded, Overrides, load_file, load_str};
use std::path::{Path, PathBuf};

fn opts(lenient: bool) -> Overrides {
    Overrides { format: Some(Format::Pbrt), lenient, ..Default::default() }
}

fn load(src: &str) -> Result<Loaded, prism_scene::Error> {
    load_str(src, "t.pbrt", Path::new(""), &opts(false))
}

fn ok(src: &str) -> Loaded {
    load(src).unwrap_or_else(|e| panic!("{e}"))
}

fn lenient(src: &str) -> Loaded {
    load_str(src, "t.pbrt", Path::new(""), &opts(true)).unwrap_or_else(|e| panic!("{e}"))
}

fn err(src: &str) -> prism_scene::Error {
    match load(src) {
        Ok(_) => panic!("expected an error for:\n{src}"),
        Err(e) => e,
    }
}

/// A fresh folder with `files` written into it.
fn folder(tag: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-pbrt-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir
}

fn constant(l: &Loaded, id: prism::TextureId) -> Vec3 {
    match &l.scene.textures()[id.0 as usize] {
        Texture::Constant(c) => *c,
        t => panic!("not a constant: {t:?}"),
    }
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

#[test]
fn options_map_to_render_settings() {
    let l = ok(r#"
        LookAt 0 0 -5  0 0 0  0 1 0
        Camera "perspective" "float fov" 45
        Film "rgb" "integer xresolution" 64 "integer yresolution" 32 "string filename" "x.exr"
        Sampler "independent" "integer pixelsamples" 8 "integer seed" 7
        PixelFilter "triangle" "float xradius" 1 "float yradius" 1
        Integrator "path" "integer maxdepth" 3
        WorldBegin
    "#);
    let s = &l.settings;
    assert_eq!((s.width, s.height, s.spp, s.max_depth, s.seed), (64, 32, 8, 4, 7));
    assert_eq!((s.integrator, s.pattern, s.filter), (IntegratorKind::Path, Pattern::Independent, Filter::Tent));
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
}

#[test]
fn pbrt_defaults_apply_and_the_default_filter_is_noted() {
    let l = ok("WorldBegin\n");
    let s = &l.settings;
    assert_eq!((s.width, s.height, s.spp, s.max_depth), (1280, 720, 16, 6));
    assert_eq!((s.pattern, s.filter), (Pattern::Sobol, Filter::Gaussian { stddev: 0.5 }));
    assert_eq!(l.warnings.len(), 1);
    assert!(
        l.warnings[0].starts_with("gaussian filter of radius 1.5 × 1.5 rendered with Prism's gaussian"),
        "{}",
        l.warnings[0]
    );
    // pbrt-v4's default camera: at the origin looking down +z, fov 90 on the shorter axis.
    let r = l.scene.camera().ray(640.0, 0.0, 1280, 720);
    assert!((r.dir - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-5, "{}", r.dir);
}

#[test]
fn orthographic_cameras_span_two_units_on_the_shorter_axis() {
    let src = |w: u32, h: u32| {
        format!(
            "Scale -1 1 1\nLookAt 0 0 -5  0 0 0  0 1 0\nCamera \"orthographic\"\nFilm \"rgb\" \"integer xresolution\" {w} \"integer yresolution\" {h}\nWorldBegin"
        )
    };
    let l = ok(&src(20, 10));
    let r = l.scene.camera().ray(10.0, 0.0, 20, 10);
    assert!(close(r.origin, Vec3::new(0.0, 1.0, -5.0)) && close(r.dir, Vec3::Z), "{r:?}");
    let l = ok(&src(10, 20));
    let r = l.scene.camera().ray(0.0, 10.0, 10, 20);
    // Scale -1 1 1 undoes pbrt's mirror: looking down +z with y up, as a
    // right-handed camera does, world +x is on the left.
    assert!(close(r.origin, Vec3::new(1.0, 0.0, -5.0)), "{r:?}");
}

#[test]
fn stratified_and_other_samplers() {
    let s =
        ok("Sampler \"stratified\" \"integer xsamples\" 2 \"integer ysamples\" 3 \"bool jitter\" false\nWorldBegin")
            .settings;
    assert_eq!((s.spp, s.pattern), (6, Pattern::Grid));
    let s = ok("Sampler \"halton\" \"integer pixelsamples\" 32\nWorldBegin").settings;
    assert_eq!((s.spp, s.pattern), (32, Pattern::Sobol));
    let s = ok("Sampler \"independent\"\nWorldBegin").settings;
    assert_eq!(s.spp, 4, "pbrt-v4's independent sampler defaults to 4 samples");
}

#[test]
fn other_integrators_are_rendered_as_path_with_a_note() {
    let l = ok("Integrator \"bdpt\" \"integer maxdepth\" 7 \"bool visualizestrategies\" false\nWorldBegin");
    assert_eq!((l.settings.integrator, l.settings.max_depth), (IntegratorKind::Path, 8));
    assert!(l.warnings.iter().any(|w| w.starts_with("`bdpt` rendered as path (at t.pbrt:1:12)")), "{:?}", l.warnings);
    let l = ok("Integrator \"volpath\" \"integer maxdepth\" 0\nWorldBegin");
    assert_eq!(l.settings.max_depth, 1);
    let e = err("Integrator \"ambientocclusion\"\nWorldBegin");
    assert!(matches!(e.kind(), ErrorKind::Unsupported(m) if m.contains("ambientocclusion")));
}

#[test]
fn film_clamp_and_exposure() {
    let l = ok(r#"Film "rgb" "float maxcomponentvalue" 10 "float iso" 200
        Camera "perspective" "float shutteropen" 0 "float shutterclose" 0.5
        WorldBegin
        LightSource "point" "rgb I" [1 2 3] "float scale" 4"#);
    assert_eq!(l.settings.clamp, 10.0);
    assert!(l.warnings.iter().any(|w| w.contains("maxcomponentvalue")), "{:?}", l.warnings);
    // The imaging ratio 0.5 · 200 / 100 = 1 leaves the light as written.
    let Light::Point { intensity, falloff, .. } = &l.scene.lights()[0] else { panic!() };
    assert!(close(*intensity, Vec3::new(4.0, 8.0, 12.0)), "{intensity}");
    assert_eq!(*falloff, prism::Falloff::InverseSquare);
}

#[test]
fn transforms_compose_as_pbrt_post_multiplies_them() {
    let l = ok(r#"WorldBegin
        AttributeBegin
          Translate 1 0 0
          Scale 2 2 2
          Shape "sphere"
        AttributeEnd
        AttributeBegin
          Rotate 90 0 0 1
          Shape "sphere"
        AttributeEnd
        AttributeBegin
          Transform [ 1 0 0 0  0 1 0 0  0 0 1 0  5 6 7 1 ]
          CoordinateSystem "here"
          ConcatTransform [ 2 0 0 0  0 2 0 0  0 0 2 0  0 0 0 1 ]
          Shape "sphere"
          Identity
          CoordSysTransform "here"
          Shape "sphere"
        AttributeEnd
        Shape "sphere" "float radius" 3
    "#);
    let o = l.scene.objects();
    let at = |i: usize, p: Vec3| o[i].transform.point(p);
    // Translate then Scale: the scale acts on the object first.
    assert!(close(at(0, Vec3::X), Vec3::new(3.0, 0.0, 0.0)));
    assert!(close(at(1, Vec3::X), Vec3::Y));
    // `Transform` is column-major: its last four numbers hold the translation.
    assert!(close(at(2, Vec3::X), Vec3::new(7.0, 6.0, 7.0)));
    assert!(close(at(3, Vec3::ZERO), Vec3::new(5.0, 6.0, 7.0)));
    assert!(close(at(4, Vec3::X), Vec3::X));
    let Shape::Sphere(s) = &o[4].shape else { panic!() };
    assert_eq!(s.radius, 3.0);
}

#[test]
fn triangle_meshes_load_with_normals_uvs_and_optional_indices() {
    let l = ok(r#"WorldBegin
        Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 1 1 0 0 1 0] "integer indices" [0 1 2 0 2 3]
            "normal N" [0 0 1 0 0 1 0 0 1 0 0 1] "point2 uv" [0 0 1 0 1 1 0 1]
        Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0]
    "#);
    assert_eq!(l.summary.triangles, 3);
    let e = err("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0 1 1 1]");
    assert!(matches!(e.kind(), ErrorKind::MissingKey { key, .. } if key == "integer indices"), "{e}");
    let e = err("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 5]");
    assert_eq!((e.line(), e.column()), (Some(2), Some(76)), "{e}");
}

#[test]
fn materials_map_to_prism_materials() {
    let l = ok(r#"WorldBegin
        MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.5 0.1 0.1]
        MakeNamedMaterial "gold" "string type" "conductor"
            "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k" "float roughness" 0.25
        MakeNamedMaterial "raw" "string type" "conductor" "float roughness" 0.25 "bool remaproughness" false
        MakeNamedMaterial "mirror" "string type" "conductor" "rgb reflectance" [0.5 0.5 0.5]
        MakeNamedMaterial "glass" "string type" "dielectric" "float eta" 1.33
        NamedMaterial "red"
        Shape "sphere"
        Material "diffuse"
        Shape "sphere"
    "#);
    let m = l.scene.materials();
    let Material::Diffuse(red) = &m[1] else { panic!("{:?}", m[1]) };
    assert!(red.two_sided, "pbrt's materials are two-sided");
    assert!(close(constant(&l, red.reflectance), Vec3::new(0.5, 0.1, 0.1)));
    let Material::Conductor(gold) = &m[2] else { panic!() };
    let (eta, k) = prism::bsdf::metal("Au").unwrap();
    assert!(close(constant(&l, gold.eta), eta) && close(constant(&l, gold.k), k));
    // remaproughness: α = √roughness.
    assert!(close(constant(&l, gold.alpha), Vec3::splat(0.5)));
    let Material::Conductor(raw) = &m[3] else { panic!() };
    assert!(close(constant(&l, raw.alpha), Vec3::splat(0.25)));
    let (ceta, ck) = prism::bsdf::metal("Cu").unwrap();
    assert!(close(constant(&l, raw.eta), ceta) && close(constant(&l, raw.k), ck), "copper by default");
    let Material::Conductor(mirror) = &m[4] else { panic!() };
    // The reflectance form: η = 1, k = 2√r / √(1 − r), whose normal reflectance is r.
    let kk = constant(&l, mirror.k).x;
    assert!(((kk * kk) / (4.0 + kk * kk) - 0.5).abs() < 1e-5, "{kk}");
    let Material::Dielectric(glass) = &m[5] else { panic!() };
    assert_eq!((glass.int_ior, glass.ext_ior), (1.33, 1.0));
    assert_eq!(l.scene.objects()[1].material.0, 6, "Material makes a new material");
}

#[test]
fn named_glasses_and_substitutes() {
    let l = ok("WorldBegin\nMaterial \"dielectric\" \"spectrum eta\" \"glass-BK7\"\nShape \"sphere\"");
    let Material::Dielectric(g) = &l.scene.materials()[1] else { panic!() };
    assert_eq!(g.int_ior, 1.51854);
    assert!(l.warnings.iter().any(|w| w.contains("without dispersion")));
    let e = err(
        "WorldBegin\nMaterial \"coatedconductor\" \"float conductor.uroughness\" 0.1 \"float conductor.vroughness\" 0.3\nShape \"sphere\"",
    );
    assert!(matches!(e.kind(), ErrorKind::Unsupported(m) if m.starts_with("anisotropic roughness")), "{e}");
    let l = lenient(
        "WorldBegin\nMaterial \"coateddiffuse\" \"float uroughness\" 0.1 \"float vroughness\" 0.3\nShape \"sphere\"",
    );
    assert!(l.warnings.iter().any(|w| w.starts_with("anisotropic roughness on `coateddiffuse`")), "{:?}", l.warnings);
}

/// `uroughness` ≠ `vroughness` is anisotropic (α_x along dp/du, remapped
/// by √r); `string normalmap` and a `displacement` texture tilt the frame.
#[test]
fn anisotropy_normal_maps_and_displacement() {
    let dir = folder("tilts", &[]);
    std::fs::create_dir_all(&dir).unwrap();
    image::RgbImage::from_raw(1, 1, vec![128, 128, 255]).unwrap().save(dir.join("n.png")).unwrap();
    let src = r#"WorldBegin
Material "conductor" "float uroughness" 0.04 "float vroughness" 0.25 "string normalmap" "n.png"
Shape "sphere"
Texture "h" "float" "imagemap" "string filename" "n.png" "string encoding" "linear"
Material "dielectric" "texture displacement" "h"
Shape "sphere"
Material "dielectric" "float roughness" 0.09
Shape "sphere""#;
    let l = load_str(src, "t.pbrt", &dir, &opts(false)).unwrap_or_else(|e| panic!("{e}"));
    // The file's three materials (without pbrt's default diffuse).
    let m: Vec<&Material> = l.scene.materials().iter().filter(|m| !matches!(m, Material::Diffuse(_))).collect();
    assert_eq!(m.len(), 3, "{m:?}");
    let value = |id: prism::TextureId| l.scene.textures()[id.0 as usize].eval(prism::Vec2::ZERO, Vec3::ZERO);
    let Material::NormalMap { normals, inner } = m[0] else { panic!("{:?}", m[0]) };
    // Read linear, as pbrt-v4 reads a normal map: 128/255, not sRGB-decoded.
    assert_eq!(value(*normals), Vec3::new(128.0, 128.0, 255.0) / 255.0);
    let Material::Conductor(c) = inner.as_ref() else { panic!() };
    assert!(close(value(c.alpha), Vec3::splat(0.2)) && close(value(c.alpha_v.unwrap()), Vec3::splat(0.5)));
    let Material::BumpMap { height, scale, inner } = m[1] else { panic!("{:?}", m[1]) };
    assert_eq!(*scale, 1.0);
    assert_eq!(value(*height), Vec3::new(128.0, 128.0, 255.0) / 255.0);
    assert!(matches!(inner.as_ref(), Material::Dielectric(d) if d.alpha_v.is_none()));
    let Material::Dielectric(d) = m[2] else { panic!() };
    assert!(d.alpha_v.is_none() && close(value(d.alpha), Vec3::splat(0.3)));
}

#[test]
fn coated_materials_keep_every_parameter() {
    let l = ok(r#"WorldBegin
        Material "coateddiffuse" "rgb reflectance" [0.2 0.3 0.4] "float roughness" 0.04 "float thickness" 0.1
            "float eta" 1.4 "rgb albedo" [0.5 0.6 0.7] "float g" -0.3 "integer maxdepth" 7 "integer nsamples" 3
        Shape "sphere"
        Material "coatedconductor" "float interface.roughness" 0.09 "float interface.eta" 1.3
            "spectrum conductor.eta" "metal-Au-eta" "spectrum conductor.k" "metal-Au-k" "float conductor.roughness" 0.16
        Shape "sphere"
        Material "coatedconductor" "rgb reflectance" [0.9 0.5 0.2] "float conductor.uroughness" 0.25
            "float conductor.vroughness" 0.25 "bool remaproughness" false
        Shape "sphere"
        Material "coateddiffuse"
        Shape "sphere""#);
    let m = l.scene.materials();
    let c = |i: usize| match &m[i] {
        Material::Coated(c) => c,
        other => panic!("{other:?}"),
    };
    let d = c(1);
    let CoatedBase::Diffuse { reflectance } = d.base else { panic!() };
    assert!(close(constant(&l, reflectance), Vec3::new(0.2, 0.3, 0.4)));
    assert_eq!(d.eta, 1.4);
    assert!(close(constant(&l, d.alpha), Vec3::splat(0.2)), "roughness is remapped by √");
    assert!(close(constant(&l, d.thickness), Vec3::splat(0.1)));
    assert!(close(constant(&l, d.albedo), Vec3::new(0.5, 0.6, 0.7)));
    assert!(close(constant(&l, d.g), Vec3::splat(-0.3)));
    assert_eq!((d.max_depth, d.samples, d.two_sided), (7, 3, true));
    let g = c(2);
    let CoatedBase::Conductor { eta, k, alpha } = g.base else { panic!() };
    assert_eq!(g.eta, 1.3);
    assert!(close(constant(&l, g.alpha), Vec3::splat(0.3)));
    assert!(close(constant(&l, alpha), Vec3::splat(0.4)));
    // Gold: a low index in red, a high one in blue.
    let (eta, k) = (constant(&l, eta), constant(&l, k));
    assert!(eta.x < 0.5 && eta.z > 1.0 && k.x > 2.0, "{eta} {k}");
    let r = c(3);
    let CoatedBase::Conductor { eta, k, alpha } = r.base else { panic!() };
    assert!(close(constant(&l, eta), Vec3::ONE));
    let kr = Vec3::new(0.9f32, 0.5, 0.2);
    assert!(close(constant(&l, k), 2.0 * kr.powf(0.5) / (Vec3::ONE - kr).powf(0.5)), "pbrt's reflectance form");
    assert!(close(constant(&l, alpha), Vec3::splat(0.25)), "not remapped");
    // pbrt-v4's defaults.
    let z = c(4);
    let CoatedBase::Diffuse { reflectance } = z.base else { panic!() };
    assert!(close(constant(&l, reflectance), Vec3::splat(0.5)));
    assert_eq!((z.eta, z.max_depth, z.samples), (1.5, 10, 1));
    assert!(close(constant(&l, z.thickness), Vec3::splat(0.01)));
    assert!(close(constant(&l, z.albedo), Vec3::ZERO) && close(constant(&l, z.g), Vec3::ZERO));
    assert!(close(constant(&l, z.alpha), Vec3::ZERO));
    assert!(!l.warnings.iter().any(|w| w.contains("coated")), "{:?}", l.warnings);
    let e = err("WorldBegin\nMaterial \"coateddiffuse\" \"float g\" 1.5\nShape \"sphere\"");
    assert!(e.to_string().contains("[-1, 1]"), "{e}");
    let e = err("WorldBegin\nMaterial \"coatedconductor\" \"integer nsamples\" 0\nShape \"sphere\"");
    assert!(e.to_string().contains("samples"), "{e}");
}

#[test]
fn area_lights_make_emissive_material_copies() {
    let l = ok(r#"WorldBegin
        NamedMaterial "white"
        MakeNamedMaterial "white" "string type" "diffuse"
        AttributeBegin
          AreaLightSource "diffuse" "rgb L" [1 2 3] "float scale" 2 "bool twosided" true
          Shape "sphere"
          Shape "sphere" "float radius" 0.5
        AttributeEnd
        Shape "sphere"
    "#);
    let m = l.scene.materials();
    let emission = |i: usize| match &m[l.scene.objects()[i].material.0 as usize] {
        Material::Diffuse(d) => d.emission,
        other => panic!("{other:?}"),
    };
    let e = emission(0).unwrap();
    assert!(close(e.radiance, Vec3::new(2.0, 4.0, 6.0)) && e.two_sided);
    assert_ne!(l.scene.objects()[0].material, l.scene.objects()[1].material, "one copy per emissive shape");
    assert!(emission(2).is_none(), "AttributeEnd ends the area light");
    assert_eq!(l.summary.area_lights, 2);
}

#[test]
fn lights_map_to_prism_lights() {
    let l = ok(r#"WorldBegin
        LightSource "spot" "point3 from" [0 5 0] "point3 to" [0 0 0] "float coneangle" 30 "float conedeltaangle" 5 "blackbody I" 6500
        LightSource "distant" "point3 from" [0 1 0] "point3 to" [0 0 0] "rgb L" [3 3 3]
        LightSource "infinite" "rgb L" [0.1 0.2 0.3] "float scale" 2
        AttributeBegin
          Translate 1 2 3
          LightSource "point" "float power" 100
        AttributeEnd
    "#);
    let lights = l.scene.lights();
    let Light::Spot { position, direction, intensity, cos_inner, cos_outer, .. } = &lights[0] else { panic!() };
    assert!(close(*position, Vec3::new(0.0, 5.0, 0.0)) && close(*direction, -Vec3::Y));
    assert!((cos_inner - 25f32.to_radians().cos()).abs() < 1e-6 && (cos_outer - 30f32.to_radians().cos()).abs() < 1e-6);
    // A blackbody is normalised to luminance 1.
    let y = 0.212_639 * intensity.x + 0.715_169 * intensity.y + 0.072_192 * intensity.z;
    assert!((y - 1.0).abs() < 2e-3, "{intensity}");
    let Light::Directional { direction, intensity } = &lights[1] else { panic!() };
    assert!(close(*direction, -Vec3::Y) && close(*intensity, Vec3::splat(3.0)));
    assert!(close(l.scene.background(), Vec3::new(0.2, 0.4, 0.6)));
    let Light::Point { position, intensity, .. } = &lights[2] else { panic!() };
    assert!(close(*position, Vec3::new(1.0, 2.0, 3.0)));
    assert!(close(*intensity, Vec3::splat(100.0 / (4.0 * std::f32::consts::PI))), "power / 4π");
}

#[test]
fn textures_map_by_kind() {
    let dir = folder("tex", &[]);
    std::fs::create_dir_all(&dir).unwrap();
    image::RgbImage::from_raw(1, 1, vec![255, 0, 0]).unwrap().save(dir.join("t.png")).unwrap();
    std::fs::write(
        dir.join("s.pbrt"),
        r#"WorldBegin
        Texture "img" "spectrum" "imagemap" "string filename" "t.png" "float uscale" 2 "float vscale" 3 "float scale" 0.5
        Texture "half" "spectrum" "scale" "texture tex" "img" "float scale" 0.5
        Texture "board" "spectrum" "checkerboard" "rgb tex1" [1 0 0] "rgb tex2" [0 0 1] "float uscale" 4 "float vscale" 4
        Texture "grey" "float" "constant" "float value" 0.3
        Material "diffuse" "texture reflectance" "half"
        Shape "sphere"
        Material "conductor" "texture roughness" "grey" "bool remaproughness" false
        Shape "sphere"
    "#,
    )
    .unwrap();
    let l = load_file(&dir.join("s.pbrt"), &opts(false)).unwrap_or_else(|e| panic!("{e}"));
    let t = l.scene.textures();
    let Texture::Image { tint, scale, .. } = &t[1] else { panic!("{:?}", t[1]) };
    assert!(close(*tint, Vec3::splat(0.25)) && *scale == prism::Vec2::new(2.0, 3.0));
    let Texture::Checker2d { even, odd, scale } = &t[2] else { panic!() };
    assert!(close(*even, Vec3::X) && close(*odd, Vec3::Z) && *scale == 4.0);
    let Material::Conductor(c) = &l.scene.materials()[2] else { panic!() };
    assert!(close(constant(&l, c.alpha), Vec3::splat(0.3)));
    let e = err("WorldBegin\nMaterial \"diffuse\" \"texture reflectance\" \"nope\"");
    assert!(matches!(e.kind(), ErrorKind::Undefined { .. }), "{e}");
    assert_eq!((e.line(), e.column()), (Some(2), Some(42)));
}

#[test]
fn object_instances_share_their_mesh() {
    let l = ok(r#"WorldBegin
        ObjectBegin "tri"
          Translate 0 0 1
          Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0]
        ObjectEnd
        ObjectInstance "tri"
        Translate 5 0 0
        ObjectInstance "tri"
    "#);
    let o = l.scene.objects();
    assert_eq!((o.len(), l.scene.meshes().len()), (2, 1));
    assert!(close(o[1].transform.point(Vec3::ZERO), Vec3::new(5.0, 0.0, 1.0)), "{:?}", o[1].transform);
    let e = err("WorldBegin\nObjectInstance \"nope\"");
    assert!(matches!(e.kind(), ErrorKind::Undefined { what, .. } if what == "object"), "{e}");
}

#[test]
fn includes_resolve_against_the_scene_folder_and_errors_name_the_chain() {
    let dir = folder(
        "inc",
        &[
            ("main.pbrt", "WorldBegin\nInclude \"parts/a.pbrt\"\nShape \"sphere\"\n"),
            ("parts/a.pbrt", "# geometry\nInclude \"parts/b.pbrt\"\n"),
            ("parts/b.pbrt", "Shape \"sphere\" \"float radiuss\" 2\n"),
        ],
    );
    let e = load_file(&dir.join("main.pbrt"), &opts(false)).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::UnknownKey { key, .. } if key == "float radiuss"), "{e}");
    assert_eq!((e.line(), e.column()), (Some(1), Some(16)));
    assert!(e.file().ends_with("parts/b.pbrt"));
    let chain: Vec<(usize, usize)> = e.included_from().iter().map(|(_, l, c)| (*l, *c)).collect();
    assert_eq!(chain, vec![(2, 9), (2, 9)]);
    assert_eq!(e.hint(), Some("did you mean `radius`?"));
    let text = e.to_string();
    assert!(text.contains("= note: included from"), "{text}");
    // Lenient mode warns and goes on.
    let l = load_file(&dir.join("main.pbrt"), &opts(true)).unwrap();
    assert_eq!(l.scene.objects().len(), 2);
    assert!(l.warnings.iter().any(|w| w.contains("ignored unused parameter \"float radiuss\"")), "{:?}", l.warnings);
    assert_eq!(l.files.len(), 3, "included files are part of the scene's identity");
}

#[test]
fn include_cycles_and_imports() {
    let dir =
        folder("cyc", &[("main.pbrt", "WorldBegin\nInclude \"a.pbrt\"\n"), ("a.pbrt", "Include \"main.pbrt\"\n")]);
    let e = load_file(&dir.join("main.pbrt"), &opts(false)).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::Conflict(m) if m.contains("includes itself")), "{e}");
    // An imported file's graphics state stays in it; its named materials do not.
    let dir = folder(
        "imp",
        &[
            ("main.pbrt", "WorldBegin\nImport \"a.pbrt\"\nNamedMaterial \"m\"\nShape \"sphere\"\n"),
            ("a.pbrt", "MakeNamedMaterial \"m\" \"string type\" \"conductor\"\nTranslate 9 0 0\nShape \"sphere\"\n"),
        ],
    );
    let l = load_file(&dir.join("main.pbrt"), &opts(false)).unwrap_or_else(|e| panic!("{e}"));
    let o = l.scene.objects();
    assert!(close(o[0].transform.point(Vec3::ZERO), Vec3::new(9.0, 0.0, 0.0)));
    assert!(close(o[1].transform.point(Vec3::ZERO), Vec3::ZERO));
    assert!(matches!(l.scene.materials()[o[1].material.0 as usize], Material::Conductor(_)));
}

#[test]
fn syntax_errors_name_their_place() {
    let cases: &[(&str, &str, (usize, usize))] = &[
        ("WorldBegin\nShape \"sphere\n", "unterminated string", (2, 7)),
        ("Film \"rgb\" \"integer xresolution\" [ 1x2 ]\nWorldBegin", "wrong type for `integer xresolution`", (1, 36)),
        ("Camera \"perspective\" \"float fov\" [ 4.5.6 ]\nWorldBegin", "expected a number", (1, 36)),
        ("WorldBegin\nShpe \"sphere\"", "unknown directive `Shpe`", (2, 1)),
        ("Camera \"perspective\" \"integer fov\" 45\nWorldBegin", "wrong type for `fov`", (1, 22)),
        ("Film \"rgb\" \"integer xresolution\" 99999999999\nWorldBegin", "too large for a 32-bit integer", (1, 34)),
        ("Film \"rgb\" \"colour x\" 1\nWorldBegin", "unknown parameter type `colour`", (1, 12)),
        ("WorldBegin\nShape \"sphere\" \"float radius\" [ 1", "no closing `]`", (2, 31)),
        ("WorldBegin\nAttributeEnd", "without a matching", (2, 1)),
        ("Shape \"sphere\"\nWorldBegin", "only allowed after `WorldBegin`", (1, 1)),
        ("WorldBegin\nCamera \"perspective\"", "not allowed after `WorldBegin`", (2, 1)),
        ("WorldBegin\nTranslate 1 2", "3 numbers", (2, 1)),
        ("WorldBegin\nShape \"sphere\" \"float radius\" [ 1 2 ]", "takes one value", (2, 33)),
    ];
    for (src, message, (line, col)) in cases {
        let e = err(src);
        assert!(e.to_string().contains(message), "{src:?}: {e}");
        assert_eq!((e.line(), e.column()), (Some(*line), Some(*col)), "{src:?}: {e}");
    }
    let e = err("WorldBegin\nShpe \"sphere\"");
    assert_eq!(e.hint(), Some("did you mean `Shape`?"));
    let e = err("Shape");
    assert!(matches!(e.kind(), ErrorKind::Syntax { format: "pbrt", .. }));
    let e = err("LookAt 0 0 0 0 0 1 0 0 1\nWorldBegin");
    assert!(e.to_string().contains("point the same way"), "{e}");
    let e = err("");
    assert!(e.to_string().contains("no `WorldBegin`"), "{e}");
    let e = err("WorldBegin\nAttributeBegin\n");
    assert_eq!(e.line(), Some(2));
    let e = err("WorldBegin\nNamedMaterial \"nope\"\nShape \"sphere\"");
    assert!(matches!(e.kind(), ErrorKind::Undefined { what, .. } if what == "material"), "{e}");
    assert_eq!(e.line(), Some(2));
}

#[test]
fn unsupported_features_are_refused_in_strict_mode_and_substituted_in_lenient_mode() {
    let cases: &[(&str, &str)] = &[
        ("Camera \"realistic\" \"string lensfile\" \"x.dat\"\nWorldBegin", "the `realistic` camera"),
        ("WorldBegin\nMakeNamedMedium \"fog\" \"string type\" \"homogeneous\"", "participating media"),
        ("WorldBegin\nMediumInterface \"fog\" \"\"", "participating media"),
        ("WorldBegin\nShape \"disk\" \"float phimax\" 90", "a partial disk"),
        ("WorldBegin\nShape \"sphere\" \"float zmax\" 0.5", "a partial sphere"),
        ("Film \"spectral\"\nWorldBegin", "the `spectral` film"),
        ("PixelFilter \"mitchell\"\nWorldBegin", "the `mitchell` pixel filter"),
        ("ColorSpace \"aces2065-1\"\nWorldBegin", "colour space `aces2065-1`"),
        ("WorldBegin\nShape \"sphere\" \"float alpha\" 0.5", "alpha cut-outs"),
        ("WorldBegin\nAreaLightSource \"diffuse\" \"float power\" 10", "`power` of an area light"),
        ("Film \"rgb\" \"float cropwindow\" [0 0.5 0 0.5]\nWorldBegin", "`cropwindow`"),
    ];
    for (src, what) in cases {
        let e = err(src);
        assert!(matches!(e.kind(), ErrorKind::Unsupported(m) if m.contains(what)), "{src:?}: {e}");
        assert!(e.line().is_some(), "{src:?}: {e}");
        let l = lenient(src);
        assert!(l.warnings.iter().any(|w| w.contains(what)), "{src:?}: {:?}", l.warnings);
    }
}

#[test]
fn an_image_infinite_light_takes_no_illuminance_and_no_l() {
    let e = err("WorldBegin\nLightSource \"infinite\" \"string filename\" \"sky.exr\" \"float illuminance\" 5");
    assert!(matches!(e.kind(), ErrorKind::Unsupported(m) if m.contains("`illuminance`")), "{e}");
    assert_eq!(e.line(), Some(2));
    let e = err("WorldBegin\nLightSource \"infinite\" \"string filename\" \"sky.exr\" \"rgb L\" [1 1 1]");
    assert!(e.to_string().contains("both `L` and `filename`"), "{e}");
}

#[test]
fn unused_parameters_are_errors_with_a_hint() {
    let e = err("Integrator \"path\" \"integer maxdeth\" 3\nWorldBegin");
    assert!(
        matches!(e.kind(), ErrorKind::UnknownKey { key, context } if key == "integer maxdeth" && context == "Integrator \"path\""),
        "{e}"
    );
    assert_eq!((e.line(), e.column(), e.hint()), (Some(1), Some(19), Some("did you mean `maxdepth`?")));
    // A parameter of another type is not the one the directive reads.
    let e = err("WorldBegin\nShape \"sphere\" \"integer radius\" 2");
    assert!(matches!(e.kind(), ErrorKind::WrongType { .. }), "{e}");
    // `Attribute` parameters may go unused.
    let l = ok(
        "WorldBegin\nAttribute \"shape\" \"float radius\" 2 \"float other\" 1\nShape \"sphere\"\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0]",
    );
    let Shape::Sphere(s) = &l.scene.objects()[0].shape else { panic!() };
    assert_eq!(s.radius, 2.0);
}

#[test]
fn options_and_harmless_directives() {
    let l = ok(
        "Option \"seed\" 12\nOption \"bool disablepixeljitter\" true\nAccelerator \"bvh\" \"integer maxnodeprims\" 4\nWorldBegin",
    );
    assert_eq!(l.settings.seed, 12);
    assert!(l.warnings.iter().any(|w| w.contains("disablepixeljitter")), "{:?}", l.warnings);
    let e = err("Option \"wibble\" 1\nWorldBegin");
    assert!(matches!(e.kind(), ErrorKind::UnknownValue { .. }), "{e}");
}

#[test]
fn remaining_directives_and_shapes() {
    let dir = folder(
        "ply",
        &[(
            "quad.ply",
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
        )],
    );
    std::fs::write(
        dir.join("s.pbrt"),
        r#"TransformTimes 0 1
        ActiveTransform All
        WorldBegin
        TransformBegin
          Translate 0 0 3
          Shape "plymesh" "string filename" "quad.ply"
        TransformEnd
        Shape "bilinearmesh" "point3 P" [0 0 0  1 0 0  0 1 0  1 1 0]
    "#,
    )
    .unwrap();
    let l = load_file(&dir.join("s.pbrt"), &opts(false)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.summary.triangles, 4, "a PLY quad and a bilinear patch are two triangles each");
    assert_eq!(l.summary.mesh_files.len(), 1);
    let b = l.scene.bounds();
    assert!(close(b.max, Vec3::new(1.0, 1.0, 3.0)), "{b:?}");
    let e = err("WorldBegin\nActiveTransform EndTime\nTranslate 1 0 0");
    assert!(matches!(e.kind(), ErrorKind::Unsupported(m) if m.starts_with("animated transforms")), "{e}");
    assert_eq!(e.line(), Some(3));
    let e = err("WorldBegin\nShape \"bilinearmesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0  1 1 1]");
    assert!(matches!(e.kind(), ErrorKind::Unsupported(m) if m.contains("flat parallelogram")), "{e}");
}

/// Never a panic or a hang: every prefix of a scene that uses most
/// directives, and many one-byte changes of it, load or fail with an error.
#[test]
fn truncated_and_mutated_files_fail_cleanly() {
    let src = r##"LookAt 0 1 -5  0 1 0  0 1 0 # camera
Camera "perspective" "float fov" [ 40 ] "float lensradius" 0.1 "float focaldistance" 5
Film "rgb" "integer xresolution" 8 "integer yresolution" 6 "float iso" 100
Sampler "zsobol" "integer pixelsamples" 4
PixelFilter "gaussian" "float sigma" 0.5 "float xradius" 2 "float yradius" 2
Integrator "volpath" "integer maxdepth" 3
WorldBegin
Texture "c" "spectrum" "checkerboard" "rgb tex1" [1 0 0] "float uscale" 2 "float vscale" 2
MakeNamedMaterial "m" "string type" "conductor" "float roughness" 0.1 "spectrum eta" "metal-Ag-eta"
AttributeBegin
  Material "diffuse" "texture reflectance" "c"
  AreaLightSource "diffuse" "blackbody L" 3000 "bool twosided" true
  Rotate 30 0 1 0
  Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "normal N" [0 0 1 0 0 1 0 0 1] "point2 uv" [0 0 1 0 0 1]
AttributeEnd
ObjectBegin "o"
  NamedMaterial "m"
  Shape "sphere" "float radius" 0.5
ObjectEnd
ObjectInstance "o"
ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 2 0 0 1]
ObjectInstance "o"
LightSource "spot" "rgb I" [5 5 5] "point3 from" [0 4 0] "point3 to" [0 0 0]
LightSource "infinite" "rgb L" [0.1 0.1 0.1]
Shape "sphere" "string s" "a\"b\\c"
"##;
    let ends: Vec<usize> = (0..=src.len()).filter(|&i| src.is_char_boundary(i)).collect();
    for &end in &ends {
        let _ = load(&src[..end]);
        let _ = load_str(&src[..end], "t.pbrt", Path::new(""), &opts(true));
    }
    let bytes = [b'"', b'[', b']', b'\\', b'#', b'\n', b'-', b'.', b'e', b'0', b'9', b'x', b' ', b'A'];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..3000 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let mut s = src.as_bytes().to_vec();
        let at = (state % s.len() as u64) as usize;
        s[at] = bytes[((state >> 32) % bytes.len() as u64) as usize];
        if let Ok(text) = String::from_utf8(s) {
            let _ = load(&text);
        }
    }
    assert!(load(src).is_err(), "the unused `string s` is refused");
    assert!(load_str(src, "t.pbrt", Path::new(""), &opts(true)).is_ok());
}

#[test]
fn gzipped_scenes_and_includes_are_inflated() {
    use std::io::Write;
    let dir = folder("gz", &[]);
    std::fs::create_dir_all(&dir).unwrap();
    let gz = |name: &str, text: &str| {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        e.write_all(text.as_bytes()).unwrap();
        std::fs::write(dir.join(name), e.finish().unwrap()).unwrap();
    };
    gz("main.pbrt.gz", "WorldBegin\nInclude \"geo.pbrt.gz\"\n");
    gz("geo.pbrt.gz", "Shape \"sphere\" \"float radius\" 2\n");
    let l = load_file(&dir.join("main.pbrt.gz"), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let Shape::Sphere(s) = &l.scene.objects()[0].shape else { panic!() };
    assert_eq!(s.radius, 2.0);
}

#[test]
fn disks_and_cylinders_are_exact_shapes() {
    use prism::math::Ray;
    let l = ok(
        "WorldBegin\nAttributeBegin\nReverseOrientation\nShape \"disk\" \"float height\" 2 \"float radius\" 3 \"float innerradius\" 1\nAttributeEnd\nShape \"cylinder\" \"float radius\" 0.5 \"float zmin\" 4 \"float zmax\" 6",
    );
    let Shape::Disk(d) = &l.scene.objects()[0].shape else { panic!() };
    assert_eq!((d.radius, d.inner_radius), (3.0, 1.0));
    let Shape::Cylinder(c) = &l.scene.objects()[1].shape else { panic!() };
    assert_eq!((c.radius, c.z_min, c.z_max), (0.5, 4.0, 6.0));
    // The disk lies at z = 2, turned over by `ReverseOrientation` (facing −z),
    // with its hole.
    let down = |x: f32| Ray::new(Vec3::new(x, 0.0, 3.0), -Vec3::Z);
    let h = l.scene.intersect(&down(2.0), f32::INFINITY).unwrap();
    assert!((h.p - Vec3::new(2.0, 0.0, 2.0)).length() < 1e-5 && close(h.n, -Vec3::Z), "{h:?}");
    assert!(l.scene.intersect(&down(0.5), 1.5).is_none(), "the hole");
    let side = l.scene.intersect(&Ray::new(Vec3::new(-3.0, 0.0, 5.0), Vec3::X), f32::INFINITY).unwrap();
    assert!((side.p - Vec3::new(-0.5, 0.0, 5.0)).length() < 1e-5 && close(side.n, -Vec3::X), "{side:?}");
}

#[test]
fn an_index_out_of_range_is_named_at_its_own_place_even_in_a_rewound_triangle() {
    // `ReverseOrientation` without normals rewinds every triangle, so the
    // second one's indices move; the error still points at the `7` as written.
    let e = err(
        "WorldBegin\nReverseOrientation\nShape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0]\n  \"integer indices\" [0 1 2\n 0 7 1]",
    );
    assert!(e.to_string().contains("index 7 in `indices`"), "{e}");
    assert_eq!((e.line(), e.column()), (Some(5), Some(4)), "{e}");
}
