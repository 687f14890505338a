//! Valid scenes load into the render scene they describe.

use prism::image::srgb_to_linear;
use prism::{DebugView, Falloff, Filter, IntegratorKind, Light, Material, Pattern, Shape, Texture, Vec2, Vec3};
use prism_scene::{Overrides, load_file, load_str};
use std::path::{Path, PathBuf};

/// A fresh folder under the system temp dir for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-scene-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 2×1 PNG: pure red, then sRGB grey 188.
fn write_png(path: &Path) {
    let img = image::RgbImage::from_raw(2, 1, vec![255, 0, 0, 188, 188, 188]).unwrap();
    img.save(path).unwrap();
}

const FULL: &str = r#"
[render]
width = 32
height = 24
spp = 9
max_depth = 5
integrator = "raycast"
background = [0.1, 0.2, 0.3]
ambient = 0.5
threshold = 0.01
seed = 7
sampling = "grid"
filter = "tent"

[camera]
projection = "perspective"
eye = [0, 2, 8]
look_at = [0, 1, 0]
up = [0, 1, 0]
fov = 50

[textures.flat]
type = "constant"
color = [0.2, 0.4, 0.6]

[textures.board]
type = "checker2d"
even = 1
odd = [0, 0, 0.5]
scale = 4

[textures.solid]
type = "checker3d"
even = 0.9
odd = 0.1

[textures.photo]
type = "image"
file = "tex/photo.png"
scale = [2, 3]
tint = [1, 0.5, 1]

[materials.plain]

[materials.shiny]
color = [1, 0, 0]
ka = 0.2
kd = 0.7
ks = 0.5
exponent = 20
blinn = true
kr = 0.3
kt = [0.1, 0.2, 0.3]
ior = 1.33
fresnel = true
casts_shadow = false

[materials.boarded]
texture = "board"

[materials.photo]
texture = "photo"

[[objects]]
name = "ball"
type = "sphere"
center = [0, 1, 0]
radius = 0.5
material = "shiny"
transform = [
  { translate = [1, 0, 0] },
  { rotate = [0, 0, 1], degrees = 90 },
  { scale = 2 },
  { scale = [1, 2, 3] },
  { matrix = [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1] },
]

[[objects]]
type = "plane"
normal = [0, 2, 0]
material = "boarded"

[[objects]]
type = "quad"
origin = [-1, 0, -1]
edge_u = [2, 0, 0]
edge_v = [0, 0, 2]
material = "photo"

[[objects]]
type = "polygon"
vertices = [[1, 0, 0], [0.5, 0, 0.866], [-0.5, 0, 0.866], [-1, 0, 0], [-0.5, 0, -0.866], [0.5, 0, -0.866]]
material = "plain"

[[objects]]
type = "box"
min = [-1, -1, -1]
max = [1, 1, 1]
material = "plain"

[[objects]]
type = "triangle"
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
material = "plain"

[[objects]]
type = "mesh"
positions = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
indices = [[0, 1, 2], [0, 2, 3]]
normals = [[0, 0, 1], [0, 0, 1], [0, 0, 1], [0, 0, 1]]
uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
material = "plain"

[[lights]]
type = "point"
position = [5, 8, 5]
color = [1, 0.5, 0.25]
intensity = 2
falloff = "inverse_square"

[[lights]]
type = "directional"
direction = [0, -2, 0]

[[lights]]
type = "spot"
position = [0, 4, 0]
direction = [0, -1, 0]
inner_angle = 10
outer_angle = 25
falloff = "none"

[[lights]]
type = "spot"
position = [0, 4, 0]
look_at = [0, 0, 0]
"#;

#[test]
fn a_scene_with_every_kind_of_thing_loads() {
    let dir = temp_dir("full");
    std::fs::create_dir_all(dir.join("tex")).unwrap();
    write_png(&dir.join("tex/photo.png"));
    let path = dir.join("full.toml");
    std::fs::write(&path, FULL).unwrap();
    let loaded = load_file(&path, &Overrides::default()).unwrap();
    let (scene, sum) = (&loaded.scene, &loaded.summary);

    assert_eq!(sum.objects, 7);
    assert_eq!(sum.triangles, 4 + 1 + 2, "hexagon fan, triangle, two-triangle mesh");
    assert_eq!(sum.materials, 4);
    assert_eq!(sum.named_textures, 4);
    assert_eq!(sum.textures, 4 + 2, "named, then one constant per material with a colour");
    assert_eq!(sum.lights, 4);
    assert_eq!(scene.meshes().len(), 2);
    assert!(sum.bounds.is_finite() && !sum.bounds.is_empty());

    let s = &loaded.settings;
    assert_eq!((s.width, s.height, s.spp, s.max_depth), (32, 24, 9, 5));
    assert_eq!(s.integrator, IntegratorKind::Raycast);
    assert_eq!(scene.background(), Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(scene.ambient(), Vec3::splat(0.5));
    assert_eq!((s.threshold, s.seed), (0.01, 7));
    assert_eq!((s.pattern, s.filter), (Pattern::Grid, Filter::Tent));

    let kinds: Vec<&str> = scene.objects().iter().map(|o| o.shape.kind()).collect();
    // The flat, untextured two-triangle mesh is a parallelogram: it renders as a quad.
    assert_eq!(kinds, ["sphere", "plane", "quad", "mesh", "box", "triangle", "quad"]);
    let names: Vec<&str> = scene.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["ball", "plane 1", "quad 2", "polygon 3", "box 4", "triangle 5", "mesh 6"]);
    let Shape::Plane(plane) = &scene.objects()[1].shape else { panic!() };
    assert_eq!(plane.normal, Vec3::Y, "normals are normalised");

    let Material::Phong(shiny) = &scene.materials()[1] else { panic!("a Phong material") };
    assert_eq!((shiny.ka, shiny.kd, shiny.ks, shiny.exponent, shiny.ior), (0.2, 0.7, 0.5, 20.0, 1.33));
    assert!(shiny.blinn && shiny.fresnel && !shiny.casts_shadow);
    assert_eq!((shiny.kr, shiny.kt), (Vec3::splat(0.3), Vec3::new(0.1, 0.2, 0.3)));
    assert_eq!(scene.textures()[shiny.base.0 as usize], Texture::Constant(Vec3::X));
    let Material::Phong(plain) = &scene.materials()[0] else { panic!("a Phong material") };
    assert_eq!(scene.textures()[plain.base.0 as usize], Texture::Constant(Vec3::splat(0.8)));
    assert_eq!((plain.ka, plain.kd, plain.ks, plain.exponent), (0.1, 0.9, 0.0, 50.0));
    assert!(plain.casts_shadow && !plain.blinn && !plain.fresnel);

    let Material::Phong(photo) = &scene.materials()[3] else { panic!("a Phong material") };
    let Texture::Image { image, tint, scale, .. } = &scene.textures()[photo.base.0 as usize] else {
        panic!("photo is an image texture")
    };
    assert_eq!((image.width(), image.height()), (2, 1));
    assert_eq!(image.pixel(0), Vec3::X);
    assert_eq!(image.pixel(1), Vec3::splat(srgb_to_linear(188.0 / 255.0)));
    assert_eq!((*tint, *scale), (Vec3::new(1.0, 0.5, 1.0), Vec2::new(2.0, 3.0)));
    assert!(matches!(scene.textures()[1], Texture::Checker2d { scale: 4.0, .. }));
    assert!(matches!(scene.textures()[2], Texture::Checker3d { scale: 1.0, .. }));

    match &scene.lights()[0] {
        Light::Point { intensity, falloff, .. } => {
            assert_eq!(*intensity, Vec3::new(2.0, 1.0, 0.5));
            assert_eq!(*falloff, Falloff::InverseSquare);
        }
        l => panic!("{l:?}"),
    }
    assert!(matches!(scene.lights()[1], Light::Directional { direction, .. } if direction == -Vec3::Y));
    match scene.lights()[2] {
        Light::Spot { cos_inner, cos_outer, .. } => {
            assert_eq!(cos_inner, 10f32.to_radians().cos());
            assert_eq!(cos_outer, 25f32.to_radians().cos());
        }
        ref l => panic!("{l:?}"),
    }
    assert!(matches!(scene.lights()[3], Light::Spot { direction, .. } if direction == -Vec3::Y));
    let text = sum.to_string();
    assert!(text.contains("32x24, 9 spp, max depth 5, integrator raycast"), "{text}");
    std::fs::remove_dir_all(dir).unwrap();
}

const MINIMAL: &str = r#"
[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]

[materials.m]

[[objects]]
type = "sphere"
material = "m"
transform = [{ translate = [1, 0, 0] }, { rotate = [0, 0, 1], degrees = 90 }]

[[objects]]
type = "sphere"
material = "m"
transform = [{ rotate = [0, 0, 1], degrees = 90 }, { translate = [1, 0, 0] }]
"#;

#[test]
fn transforms_apply_in_the_order_written() {
    let l = load_str(MINIMAL, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    let first = l.scene.objects()[0].transform.point(Vec3::ZERO);
    let second = l.scene.objects()[1].transform.point(Vec3::ZERO);
    // Translate then rotate: the offset is turned onto +y.
    assert!((first - Vec3::Y).length() < 1e-6, "{first}");
    // Rotate then translate: the centre stays on +x.
    assert!((second - Vec3::X).length() < 1e-6, "{second}");
}

#[test]
fn defaults_fill_an_almost_empty_scene() {
    let l = load_str(MINIMAL, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    assert_eq!(l.settings, prism::Settings::default());
    assert_eq!(l.summary.lights, 0);
}

#[test]
fn orthographic_cameras_load() {
    let src = "[camera]\nprojection = \"orthographic\"\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nheight = 4\n";
    let l = load_str(src, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    let r = l.scene.camera().ray(0.0, 0.0, 10, 10);
    assert_eq!(r.dir, -Vec3::Z);
    assert!((r.origin - Vec3::new(-2.0, 2.0, 5.0)).length() < 1e-6);
}

#[test]
fn overrides_replace_render_settings() {
    let o = Overrides {
        width: Some(10),
        height: Some(8),
        spp: Some(3),
        max_depth: Some(2),
        integrator: Some("debug-normal".into()),
        seed: Some(99),
        ..Default::default()
    };
    let l = load_str(MINIMAL, "t.toml", Path::new(""), &o).unwrap();
    let s = &l.settings;
    assert_eq!((s.width, s.height, s.spp, s.max_depth, s.seed), (10, 8, 3, 2, 99));
    assert_eq!(s.integrator, IntegratorKind::Debug(DebugView::Normal));
    assert_eq!(l.summary.integrator, "debug-normal");
}

#[test]
fn bad_overrides_name_the_flag() {
    let o = Overrides { integrator: Some("montecarlo".into()), ..Default::default() };
    let e = load_str(MINIMAL, "t.toml", Path::new(""), &o).unwrap_err();
    assert_eq!((e.line(), e.column(), e.flag()), (None, None, Some("--integrator")));
    assert_eq!(
        e.to_string(),
        "error: unknown integrator `montecarlo` (from `--integrator`)\n  = hint: expected one of \
         `raycast`, `whitted`, `path`, `debug-normal`, `debug-depth`, `debug-object`, `debug-albedo`"
    );
    let o = Overrides { spp: Some(0), ..Default::default() };
    let e = load_str(MINIMAL, "t.toml", Path::new(""), &o).unwrap_err();
    assert_eq!(e.line(), None);
    assert_eq!(e.to_string(), "error: `spp` must be between 1 and 1048576, found 0 (from `--spp`)");
}

#[test]
fn the_benchmark_scene_loads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/whitted.toml");
    if !path.exists() {
        return; // the scene lives in the workspace, not in a packaged crate
    }
    let l = load_file(&path, &Overrides::default()).unwrap();
    assert_eq!((l.summary.objects, l.summary.lights), (3, 2));
}

#[test]
fn microfacet_keys_reach_the_materials() {
    use prism::bsdf::Distribution;
    let src = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\
        [materials.a]\ntype = \"conductor\"\nalpha = 0.1\ndistribution = \"beckmann\"\n\
        [materials.b]\ntype = \"dielectric\"\nalpha = 0.2\ndistribution = \"beckmann\"\n\
        [materials.c]\ntype = \"plastic\"\nalpha = 0.3\ndistribution = \"beckmann\"\nnonlinear = true\nspecular = [1, 0.5, 0.25]\n\
        [materials.d]\ntype = \"conductor\"\nalpha = 0.1\n\
        [materials.e]\ntype = \"plastic\"\n";
    let l = load_str(src, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    let m = l.scene.materials();
    let Material::Conductor(a) = &m[0] else { panic!("a conductor") };
    let Material::Dielectric(b) = &m[1] else { panic!("a dielectric") };
    let Material::Plastic(c) = &m[2] else { panic!("a plastic") };
    let Material::Conductor(d) = &m[3] else { panic!("a conductor") };
    let Material::Plastic(e) = &m[4] else { panic!("a plastic") };
    assert_eq!(
        (a.distribution, b.distribution, c.distribution),
        (Distribution::Beckmann, Distribution::Beckmann, Distribution::Beckmann)
    );
    // Without the key, GGX: the scenes written before it render as they did.
    assert_eq!((d.distribution, e.distribution), (Distribution::Ggx, Distribution::Ggx));
    assert!(c.nonlinear && !e.nonlinear && c.alpha == 0.3 && e.alpha == 0.0);
    let tint = l.scene.textures()[c.specular.0 as usize].eval(Vec2::ZERO, Vec3::ZERO);
    assert_eq!(tint, Vec3::new(1.0, 0.5, 0.25));
    assert!(l.scene.rough_coat(prism::MaterialId(2)).is_some() && l.scene.rough_coat(prism::MaterialId(4)).is_none());
}

#[test]
fn principled_keys_reach_the_materials() {
    let src = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\
        [textures.check]\ntype = \"checker2d\"\neven = 0.2\nodd = 0.8\nscale = 4\n\
        [materials.p]\ntype = \"principled\"\ncolor = [0.2, 0.8, 0.1]\nanisotropic = \"check\"\n\
        metallic = 0.3\nclearcoat = 0.9\neta = 1.33\nclearcoat_sampling_rate = 2\n\
        [materials.q]\ntype = \"principled\"\n\
        [materials.t]\ntype = \"principled_thin\"\ndiff_trans = 1.4\neta = \"check\"\n";
    let l = load_str(src, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    let (m, tex) = (l.scene.materials(), l.scene.textures());
    let at = |id: prism::TextureId, u: f32| tex[id.0 as usize].eval(Vec2::new(u, 0.0), Vec3::ZERO).x;
    let Material::Principled(p) = &m[0] else { panic!("a principled material") };
    let Material::Principled(q) = &m[1] else { panic!("a principled material") };
    let Material::PrincipledThin(t) = &m[2] else { panic!("a thin principled material") };
    assert_eq!((at(p.anisotropic, 0.1), at(p.anisotropic, 0.3)), (0.2, 0.8));
    assert_eq!((at(p.metallic, 0.0), at(p.clearcoat, 0.0), p.eta, p.rates.clearcoat), (0.3, 0.9, 1.33, 2.0));
    // Mitsuba's defaults.
    assert_eq!((at(q.roughness, 0.0), at(q.spec_trans, 0.0), q.eta), (0.5, 0.0, prism::bsdf::specular_to_eta(0.5)));
    assert_eq!(tex[q.base_color.0 as usize].eval(Vec2::ZERO, Vec3::ZERO), Vec3::splat(0.5));
    assert_eq!((at(t.diff_trans, 0.0), at(t.eta, 0.3), at(t.roughness, 0.0)), (1.4, 0.8, 0.5));
    // A key of the other kind is refused, naming where it belongs.
    let bad =
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.t]\ntype = \"principled_thin\"\nclearcoat = 1\n";
    let e = load_str(bad, "t.toml", Path::new(""), &Overrides::default()).unwrap_err().to_string();
    assert!(e.contains("`clearcoat` is a key of `principled`, `metallic_roughness` materials"), "{e}");
}

#[test]
fn an_opacity_lets_that_share_of_rays_through() {
    // A black quad of opacity 0.3 in front of a white sky: the camera sees
    // the sky through it 70 % of the time.
    let src = r#"
[render]
width = 4
height = 4
spp = 256
integrator = "path"
max_depth = 4
filter = "box"
[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]
fov = 10
[materials.leaf]
type = "diffuse"
color = 0
opacity = 0.3
[[objects]]
type = "quad"
origin = [-2, -2, 0]
edge_u = [4, 0, 0]
edge_v = [0, 4, 0]
material = "leaf"
[[lights]]
type = "environment"
color = [1, 1, 1]
"#;
    let l = load_str(src, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    assert!(matches!(l.scene.materials()[0], prism::Material::Mask { .. }));
    let threads = prism::Threads::new(1).unwrap();
    let (img, _) = prism::render(&l.scene, &l.settings, &threads).unwrap();
    let mean = img.pixels.iter().map(|c| c.x as f64).sum::<f64>() / img.pixels.len() as f64;
    assert!((mean - 0.7).abs() < 0.03, "{mean}");
}

#[test]
fn a_spot_projects_a_named_texture_and_lights_can_be_chosen_uniformly() {
    let src = r#"
[render]
light_selection = "uniform"

[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]

[textures.slide]
type = "checker2d"
even = [1, 0, 0]
odd = [0, 0, 1]
scale = 2

[[lights]]
type = "spot"
position = [0, 1, 0]
direction = [0, -1, 0]
inner_angle = 40
outer_angle = 45
texture = "slide"
texture_up = [0, 0, -1]

[[lights]]
type = "point"
position = [0, 5, 0]
intensity = 100
"#;
    let l = load_str(src, "t.toml", Path::new(""), &Overrides::default()).unwrap();
    // The image's top is at -z, its right at +x: u, v = ¼, ¾ (cell 0 + 1, odd)
    // at the top left, ¾, ¾ (even) at the top right.
    let spot = &l.scene.lights()[0];
    assert_eq!(spot.sample(Vec3::new(-0.5, 0.0, -0.5)).intensity, Vec3::Z);
    assert_eq!(spot.sample(Vec3::new(0.5, 0.0, -0.5)).intensity, Vec3::X);
    // Uniform selection: the dim spot is chosen as often as the bright point.
    assert_eq!(l.scene.emitters().pmf(0), l.scene.emitters().pmf(1));

    let bad = src.replace("texture = \"slide\"", "texture = \"slid\"");
    let e = load_str(&bad, "t.toml", Path::new(""), &Overrides::default()).unwrap_err().to_string();
    assert!(e.contains("slid") && e.contains("t.toml:21") && e.contains("slide"), "{e}");
    let along = src.replace("texture_up = [0, 0, -1]", "texture_up = [0, 2, 0]");
    let e = load_str(&along, "t.toml", Path::new(""), &Overrides::default()).unwrap_err().to_string();
    assert!(e.contains("along its axis") && e.contains("t.toml:22"), "{e}");
}

#[test]
fn coated_materials_load_and_convert_back() {
    use prism::material::CoatedBase;
    let dir = temp_dir("coated");
    let src = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\
        [textures.rough]\ntype = \"constant\"\ncolor = 0.3\n\
        [materials.a]\ntype = \"coated_diffuse\"\ncolor = [0.7, 0.2, 0.1]\nalpha = \"rough\"\nthickness = 0.05\n\
        albedo = [0.5, 0.6, 0.7]\ng = -0.25\nmax_depth = 20\nsamples = 4\ntwo_sided = true\nior = 1.4\n\
        [materials.b]\ntype = \"coated_conductor\"\nmetal = \"Au\"\nconductor_alpha = 0.2\n\
        [materials.c]\ntype = \"coated_diffuse\"\n\
        [[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"a\"\n\
        [[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"b\"\n";
    let path = dir.join("coated.toml");
    std::fs::write(&path, src).unwrap();
    let value =
        |l: &prism_scene::Loaded, id: prism::TextureId| l.scene.textures()[id.0 as usize].eval(Vec2::ZERO, Vec3::ZERO);
    let check = |l: &prism_scene::Loaded| {
        let m = l.scene.materials();
        let (Material::Coated(a), Material::Coated(b), Material::Coated(c)) = (&m[0], &m[1], &m[2]) else {
            panic!("{m:?}")
        };
        let CoatedBase::Diffuse { reflectance } = a.base else { panic!() };
        assert_eq!(value(l, reflectance), Vec3::new(0.7, 0.2, 0.1));
        assert_eq!((a.eta, a.max_depth, a.samples, a.two_sided), (1.4, 20, 4, true));
        assert_eq!(value(l, a.alpha), Vec3::splat(0.3));
        assert_eq!((value(l, a.thickness), value(l, a.g)), (Vec3::splat(0.05), Vec3::splat(-0.25)));
        assert_eq!(value(l, a.albedo), Vec3::new(0.5, 0.6, 0.7));
        let CoatedBase::Conductor { eta, k, alpha } = b.base else { panic!() };
        let (au_eta, au_k) = prism::bsdf::metal("Au").unwrap();
        assert_eq!((value(l, eta), value(l, k), value(l, alpha)), (au_eta, au_k, Vec3::splat(0.2)));
        // pbrt-v4's defaults.
        assert_eq!((c.eta, c.max_depth, c.samples, c.two_sided), (1.5, 10, 1, false));
        let CoatedBase::Diffuse { reflectance } = c.base else { panic!() };
        assert_eq!(value(l, reflectance), Vec3::splat(0.5));
        assert_eq!((value(l, c.thickness), value(l, c.albedo)), (Vec3::splat(0.01), Vec3::ZERO));
    };
    check(&load_file(&path, &Overrides::default()).unwrap());
    let out = dir.join("converted.toml");
    let converted = prism_scene::convert_file(&path, &Overrides::default(), &out).unwrap();
    std::fs::write(&out, &converted.toml).unwrap();
    check(&load_file(&out, &Overrides::default()).unwrap());
    let again = prism_scene::convert_file(&out, &Overrides::default(), &dir.join("again.toml")).unwrap();
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&again.toml), body(&converted.toml), "a converted file converts to itself");
    for (bad, says) in [
        ("[materials.x]\ntype = \"coated_diffuse\"\ng = 2", "[-1, 1]"),
        ("[materials.x]\ntype = \"coated_diffuse\"\nsamples = 0", "samples"),
        ("[materials.x]\ntype = \"coated_diffuse\"\nconductor_alpha = 0.1", "coated_conductor"),
        ("[materials.x]\ntype = \"coated_conductor\"\nmetal = \"Au\"\neta = 1", "both `metal`"),
    ] {
        let bad = format!("[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n{bad}");
        let e = load_str(&bad, "t.toml", Path::new(""), &Overrides::default()).map(|_| ()).unwrap_err();
        assert!(e.to_string().contains(says), "{bad}: {e}");
    }
}

/// `normal_map`, `bump_map` with `bump_scale`, `alpha_v` and a `raw` image
/// become the material wrappers and the anisotropic roughness they name,
/// and a raw image keeps its 8-bit values (`v/255`, not sRGB-decoded).
#[test]
fn tilts_anisotropy_and_raw_images_load() {
    let dir = temp_dir("tilts");
    write_png(&dir.join("n.png"));
    let src = r#"
[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]
[textures.n]
type = "image"
file = "n.png"
raw = true
[textures.srgb]
type = "image"
file = "n.png"
[materials.a]
type = "conductor"
alpha = 0.05
alpha_v = 0.3
normal_map = "n"
[materials.b]
type = "diffuse"
bump_map = "srgb"
bump_scale = 0.02
[materials.c]
type = "dielectric"
alpha = 0.1
alpha_v = "n"
[[objects]]
type = "sphere"
material = "a"
[[objects]]
type = "sphere"
center = [2, 0, 0]
material = "b"
[[objects]]
type = "sphere"
center = [-2, 0, 0]
material = "c"
"#;
    let l = load_str(src, "t.toml", &dir, &Overrides::default()).unwrap();
    let m = l.scene.materials();
    let Material::NormalMap { normals, inner } = &m[0] else { panic!("a normal map: {:?}", m[0]) };
    let Material::Conductor(c) = inner.as_ref() else { panic!("a conductor inside") };
    let value = |id: prism::TextureId| l.scene.textures()[id.0 as usize].eval(Vec2::new(0.75, 0.5), Vec3::ZERO);
    assert_eq!(value(c.alpha), Vec3::splat(0.05));
    assert_eq!(value(c.alpha_v.unwrap()), Vec3::splat(0.3));
    assert!(m[0].needs_tangents());
    // The right pixel, 188 grey: raw 188/255, decoded sRGB otherwise.
    assert_eq!(value(*normals), Vec3::splat(188.0 / 255.0));
    let Material::BumpMap { height, scale, inner } = &m[1] else { panic!("a bump map") };
    assert_eq!(*scale, 0.02);
    assert!(matches!(inner.as_ref(), Material::Diffuse(_)));
    assert!((value(*height).x - srgb_to_linear(188.0 / 255.0)).abs() < 1e-6);
    let Material::Dielectric(d) = &m[2] else { panic!("a dielectric") };
    assert_eq!(d.alpha_v, Some(*normals));
    assert!(
        !Material::Diffuse(prism::material::DiffuseMaterial {
            reflectance: *normals,
            two_sided: false,
            emission: None
        })
        .needs_tangents()
    );
}

/// The two tilts at once, and a `bump_scale` alone, are refused by name.
#[test]
fn conflicting_tilts_are_refused() {
    let base = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.a]\ntype = \"diffuse\"\n";
    for (keys, phrase) in [
        ("normal_map = 0.5\nbump_map = 0.5\n", "both `normal_map` and `bump_map`"),
        ("bump_scale = 2\n", "`bump_scale` without `bump_map`"),
    ] {
        let src = format!("{base}{keys}[[objects]]\ntype = \"sphere\"\nmaterial = \"a\"\n");
        let e = load_str(&src, "t.toml", Path::new(""), &Overrides::default()).unwrap_err().to_string();
        assert!(e.contains(phrase), "{e}");
    }
}

/// Every physically based material takes the wrappers' keys, the principled
/// and coated ones too (what `prism convert` writes for a Mitsuba `normalmap`
/// around a `principled`).
#[test]
fn every_physical_material_takes_a_normal_or_bump_map() {
    for (ty, key) in [
        ("principled", "normal_map"),
        ("principled_thin", "bump_map"),
        ("coated_diffuse", "normal_map"),
        ("coated_conductor", "bump_map"),
    ] {
        let src = format!(
            "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.m]\ntype = \"{ty}\"\n{key} = 0.5\nopacity = 0.5\n\
             [[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\n"
        );
        let l = load_str(&src, "t.toml", Path::new(""), &Overrides::default()).unwrap_or_else(|e| panic!("{ty}: {e}"));
        let Material::Mask { inner, .. } = &l.scene.materials()[0] else { panic!("{ty}: a mask") };
        assert!(matches!(**inner, Material::NormalMap { .. } | Material::BumpMap { .. }), "{ty}: {inner:?}");
    }
    let phong = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.m]\ntype = \"phong\"\nnormal_map = 0.5\n";
    let e = load_str(phong, "t.toml", Path::new(""), &Overrides::default()).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("unknown key `normal_map`"), "{e}");
}
