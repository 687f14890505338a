//! A loaded scene's parameters (`Loaded::params`): listed by name, set with
//! the build's checks, applied without building the meshes again, and
//! rendering as a fresh load of the scene file with the same edit written
//! into it does, bit for bit (an object's transform within a tight
//! tolerance where the file writes it otherwise than as its matrix).

mod common;

use prism::accel::Bvh;
use prism::{Settings, Threads};
use prism_scene::{Loaded, Overrides, ParamErrorKind, ParamKind, ParamValue, load_file};
use std::path::{Path, PathBuf};

/// The scene, with `@KEY@` markers that [`scene`] fills.
const SCENE: &str = r#"
[render]
width = 24
height = 16
spp = 2
max_depth = 4
integrator = "path"
background = @BACKGROUND@

[camera]
eye = @EYE@
look_at = [0, 0.3, 0]
fov = @FOV@

[materials.white]
type = "diffuse"
color = @WHITE@

[materials.red]
type = "plastic"
color = [0.8, 0.2, 0.1]
alpha = @ALPHA@

[materials.gold]
type = "conductor"
metal = "Au"
alpha = 0.1

[materials.mix]
type = "blend"
materials = ["white", "red"]
weight = 0.25

[materials.glow]
emission = @GLOW@

[[objects]]
name = "ground"
type = "quad"
origin = [-3, 0, 3]
edge_u = [6, 0, 0]
edge_v = [0, 0, -6]
material = "white"

[[objects]]
name = "ball"
type = "sphere"
radius = 0.4
transform = @BALL@
material = "red"

[[objects]]
name = "pyramid"
type = "mesh"
positions = [[-0.3, 0, -0.3], [0.3, 0, -0.3], [0.3, 0, 0.3], [-0.3, 0, 0.3], [0, 0.6, 0]]
indices = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 1], [0, 3, 2]]
transform = @PYRAMID@
material = "mix"

[[objects]]
name = "cubes"
type = "mesh"
file = "cube.obj"
transform = @CUBES@
instances = [[{ translate = [0.8, 0, -0.5] }], [{ translate = [0.8, 0.4, -1.2] }]]
material = "gold"

[[objects]]
name = "lamp"
type = "quad"
origin = [-0.3, 1.8, -0.3]
edge_u = [0, 0, 0.6]
edge_v = [0.6, 0, 0]
transform = @LAMP@
material = "glow"

[[lights]]
type = "point"
position = [1, 3, 2]
intensity = @POINT@

[[lights]]
type = "spot"
position = [-1.5, 2, 1]
look_at = [0, 0, 0]
intensity = 8
inner_angle = 15
outer_angle = @OUTER@
"#;

const CUBE: &str = "v 0 0 0\nv 0.3 0 0\nv 0.3 0.3 0\nv 0 0.3 0\nv 0 0 0.3\nv 0.3 0 0.3\nv 0.3 0.3 0.3\nv 0 0.3 0.3\n\
                    f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

/// The markers' values as the scene file writes them.
const DEFAULTS: &[(&str, &str)] = &[
    ("BACKGROUND", "0.05"),
    ("EYE", "[0.5, 1.2, 3]"),
    ("FOV", "45"),
    ("WHITE", "0.7"),
    ("ALPHA", "0.2"),
    ("GLOW", "[4, 3.5, 3]"),
    ("BALL", "[{ translate = [-0.7, 0.4, 0] }]"),
    ("PYRAMID", "[{ translate = [0.1, 0, 0.6] }]"),
    ("CUBES", "[{ rotate = [0, 1, 0], degrees = 20 }]"),
    ("LAMP", "[]"),
    ("POINT", "12"),
    ("OUTER", "30"),
];

/// A folder with the scene file (its markers replaced by `edits`, else by
/// their defaults) and the cube it reads; `tag` keeps tests apart.
fn scene(tag: &str, edits: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-params-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("cube.obj"), CUBE).unwrap();
    let mut text = SCENE.to_owned();
    for (key, default) in DEFAULTS {
        let value = edits.iter().find(|(k, _)| k == key).map_or(*default, |(_, v)| *v);
        text = text.replace(&format!("@{key}@"), value);
    }
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    dir.join("scene.toml")
}

fn load(path: &Path) -> Loaded {
    load_file(path, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn render(l: &Loaded) -> Vec<[u32; 3]> {
    render_with(l, &l.settings)
}

fn render_with(l: &Loaded, settings: &Settings) -> Vec<[u32; 3]> {
    let (image, _) = prism::render(&l.scene, settings, &Threads::new(1).unwrap()).unwrap();
    image.pixels.iter().map(|c| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()]).collect()
}

/// Sets `params` on the default scene, applies them, and checks the render
/// against a fresh load of the file with `edits` written into it.
fn edit_matches_file(tag: &str, params: &[(&str, ParamValue)], edits: &[(&str, &str)]) {
    let mut l = load(&scene(tag, &[]));
    let before = render(&l);
    let storage: Vec<*const u8> = l.scene.meshes().iter().map(|m| m.bvh().nodes.as_ptr().cast()).collect();
    for (name, value) in params {
        l.params.set(name, *value).unwrap_or_else(|e| panic!("{e}"));
    }
    assert!(l.params.is_pending());
    let (builds, prims) = Bvh::built_on_this_thread();
    l.params.apply(&mut l.scene).unwrap_or_else(|e| panic!("{e}"));
    let (after_builds, after_prims) = Bvh::built_on_this_thread();
    assert!(after_builds - builds <= 1, "{tag}: at most the BVH over the objects is built");
    assert!(after_prims - prims <= l.scene.objects().len() as u64, "{tag}: no mesh's BVH is built");
    let kept: Vec<*const u8> = l.scene.meshes().iter().map(|m| m.bvh().nodes.as_ptr().cast()).collect();
    assert_eq!(kept, storage, "{tag}: the meshes are the ones loaded");
    assert!(!l.params.is_pending());
    let edited = render(&l);
    assert_ne!(edited, before, "{tag}: the edit shows");
    let fresh = load(&scene(&format!("{tag}-fresh"), edits));
    assert_eq!(edited, render(&fresh), "{tag}: the same bits as the file with the edit");
    for (name, value) in params {
        let p = l.params.get(name).unwrap();
        // A grey set on a colour reads back as its three channels.
        let value = match (p.kind, value) {
            (ParamKind::Color, ParamValue::Float(x)) => ParamValue::Vec3(prism::Vec3::splat(*x)),
            _ => *value,
        };
        assert_eq!(p.value, value, "{tag}: {name} reads back");
        assert_eq!(fresh.params.get(name).unwrap().value, value, "{tag}: {name} is the fresh load's");
    }
}

#[test]
fn a_material_colour_renders_as_the_file_with_it() {
    edit_matches_file("colour", &[("materials.white.color", ParamValue::Float(0.3))], &[("WHITE", "0.3")]);
}

#[test]
fn a_roughness_renders_as_the_file_with_it() {
    // The plastic's coat tables are made for the new roughness, and the
    // blend that mixes it gets the new copy.
    edit_matches_file("alpha", &[("materials.red.alpha", ParamValue::Float(0.45))], &[("ALPHA", "0.45")]);
}

#[test]
fn light_intensities_render_as_the_file_with_them() {
    edit_matches_file(
        "lights",
        &[
            ("lights.0.intensity", ParamValue::Float(3.0)),
            ("lights.1.outer_angle", ParamValue::Float(40.0)),
            ("materials.glow.emission", ParamValue::Vec3(prism::Vec3::new(1.0, 2.0, 0.5))),
        ],
        &[("POINT", "3"), ("OUTER", "40"), ("GLOW", "[1, 2, 0.5]")],
    );
}

#[test]
fn a_camera_move_renders_as_the_file_with_it() {
    edit_matches_file(
        "camera",
        &[("camera.eye", ParamValue::Vec3(prism::Vec3::new(-0.5, 1.0, 2.5))), ("camera.fov", ParamValue::Float(60.0))],
        &[("EYE", "[-0.5, 1, 2.5]"), ("FOV", "60")],
    );
}

#[test]
fn the_background_renders_as_the_file_with_it() {
    edit_matches_file("background", &[("render.background", ParamValue::Float(0.5))], &[("BACKGROUND", "0.5")]);
}

/// `m` row by row, as the file's `matrix` writes it.
fn written(m: [[f32; 4]; 4]) -> String {
    let all: Vec<String> = m.iter().flatten().map(|x| format!("{x:?}")).collect();
    format!("[{{ matrix = [{}] }}]", all.join(", "))
}

#[test]
fn transforms_render_as_the_file_with_their_matrices() {
    // A turned, scaled and moved pyramid; the file's instanced cubes moved.
    let (c, s) = (0.6f32.cos(), 0.6f32.sin());
    let pyramid =
        [[1.2 * c, 0.0, 1.2 * s, 0.2], [0.0, 1.0, 0.0, 0.05], [-1.2 * s, 0.0, 1.2 * c, 0.4], [0.0, 0.0, 0.0, 1.0]];
    let cubes = [[1.0, 0.0, 0.0, -0.3], [0.0, 1.0, 0.0, 0.1], [0.0, 0.0, 1.0, 0.2], [0.0, 0.0, 0.0, 1.0]];
    let ball = [[1.0, 0.0, 0.0, 0.6], [0.0, 1.0, 0.0, 0.5], [0.0, 0.0, 1.0, -0.4], [0.0, 0.0, 0.0, 1.0]];
    // The emitting quad, which the build moves into world space: its area light moves too.
    let lamp = [[0.8, 0.0, 0.0, 0.5], [0.0, 1.0, 0.0, -0.3], [0.0, 0.0, 1.0, 0.2], [0.0, 0.0, 0.0, 1.0]];
    edit_matches_file(
        "transform",
        &[
            ("objects.pyramid.transform", ParamValue::Matrix(pyramid)),
            ("objects.cubes.transform", ParamValue::Matrix(cubes)),
            ("objects.ball.transform", ParamValue::Matrix(ball)),
            ("objects.lamp.transform", ParamValue::Matrix(lamp)),
        ],
        &[
            ("PYRAMID", &written(pyramid)),
            ("CUBES", &written(cubes)),
            ("BALL", &written(ball)),
            ("LAMP", &written(lamp)),
        ],
    );
}

#[test]
fn a_transform_written_as_steps_renders_within_a_tight_tolerance() {
    // The file's steps compose their inverses exactly, step by step; a
    // matrix is inverted as a whole: the two inverses may differ in the last
    // bits, and with them the object-space rays, so the images agree
    // closely rather than bit for bit.
    let steps = "[{ scale = 1.3 }, { rotate = [0, 1, 0], degrees = 35 }, { translate = [0.3, 0.1, 0.5] }]";
    let fresh = load(&scene("steps-fresh", &[("PYRAMID", steps)]));
    let matrix = fresh.params.get("objects.pyramid.transform").unwrap().value;
    let mut l = load(&scene("steps", &[]));
    l.params.set("objects.pyramid.transform", matrix).unwrap();
    l.params.apply(&mut l.scene).unwrap();
    let settings = Settings { integrator: prism::IntegratorKind::Raycast, ..l.settings.clone() };
    let (a, b) = (render_with(&l, &settings), render_with(&fresh, &settings));
    assert_ne!(a, render_with(&load(&scene("steps-before", &[])), &settings), "the pyramid moved");
    let value = |p: &[u32; 3]| p.map(f32::from_bits);
    let mut worst = 0.0f32;
    for (p, q) in a.iter().zip(&b) {
        let (p, q) = (value(p), value(q));
        for k in 0..3 {
            worst = worst.max((p[k] - q[k]).abs() / q[k].abs().max(1e-3));
        }
    }
    assert!(worst < 1e-4, "the largest relative difference is {worst}");
}

#[test]
fn every_parameter_is_listed_with_its_kind_and_value() {
    let l = load(&scene("list", &[]));
    let list = l.params.list();
    let find = |name: &str| list.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("{name} is listed"));
    assert_eq!(find("camera.fov").value, ParamValue::Float(45.0));
    assert_eq!(find("camera.eye").kind, ParamKind::Vector);
    assert_eq!(find("materials.white.color").kind, ParamKind::Color);
    assert_eq!(find("materials.red.alpha").value, ParamValue::Float(0.2));
    assert_eq!(find("materials.gold.alpha").value, ParamValue::Float(0.1));
    assert_eq!(find("materials.mix.weight").value, ParamValue::Float(0.25));
    assert_eq!(find("lights.0.intensity").value, ParamValue::Float(12.0));
    assert_eq!(find("lights.1.look_at").kind, ParamKind::Vector);
    assert_eq!(find("render.background").value, ParamValue::Vec3(prism::Vec3::splat(0.05)));
    let ParamValue::Matrix(m) = find("objects.ball.transform").value else { panic!("a matrix") };
    assert_eq!(m[0][3], -0.7, "row-major: the translation in the last column");
    // Every listed parameter reads back and takes its own value.
    let mut l = l;
    for p in &list {
        assert_eq!(l.params.get(&p.name).unwrap(), *p);
        l.params.set(&p.name, p.value).unwrap_or_else(|e| panic!("{e}"));
    }
    // The gold has no `color`: its base colour is not a parameter of a conductor.
    assert!(list.iter().all(|p| p.name != "materials.gold.color"));
}

#[test]
fn bad_names_types_and_values_are_refused_with_the_build_s_checks() {
    let mut l = load(&scene("errors", &[]));
    let before = render(&l);
    let e = l.params.set("materials.red.alhpa", ParamValue::Float(0.1)).unwrap_err();
    assert_eq!(e.kind, ParamErrorKind::Unknown);
    assert!(e.to_string().contains("did you mean `materials.red.alpha`?"), "{e}");
    let e = l.params.set("camera.fov", ParamValue::Vec3(prism::Vec3::ONE)).unwrap_err();
    assert_eq!(
        (e.kind, e.to_string().as_str()),
        (ParamErrorKind::WrongType, "parameter `camera.fov`: expected a number, found 3 numbers")
    );
    let e = l.params.set("materials.red.alpha", ParamValue::Float(-0.5)).unwrap_err();
    assert_eq!(e.kind, ParamErrorKind::Invalid);
    assert_eq!(e.to_string(), "parameter `materials.red.alpha`: `alpha` in material `red` must be >= 0, found -0.5");
    let e = l.params.set("camera.fov", ParamValue::Float(200.0)).unwrap_err();
    assert!(e.to_string().contains("strictly between 0 and 180 degrees, found 200"), "{e}");
    let e = l.params.set("lights.1.inner_angle", ParamValue::Float(35.0)).unwrap_err();
    assert!(e.to_string().contains("between 0 and `outer_angle` (30)"), "{e}");
    let e = l.params.set("materials.white.color", ParamValue::Vec3(prism::Vec3::new(1.0, -1.0, 0.0))).unwrap_err();
    assert!(e.to_string().contains("must not have a negative channel"), "{e}");
    let singular = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let e = l.params.set("objects.ball.transform", ParamValue::Matrix(singular)).unwrap_err();
    assert!(e.to_string().starts_with("parameter `objects.ball.transform`: the matrix of object `ball`"), "{e}");
    let e = l.params.set("lights.7.intensity", ParamValue::Float(1.0)).unwrap_err();
    assert_eq!(e.kind, ParamErrorKind::Unknown);
    // Nothing was set, so nothing changes.
    assert!(!l.params.is_pending());
    l.params.apply(&mut l.scene).unwrap();
    assert_eq!(render(&l), before);
    assert_eq!(l.params.get("materials.red.alpha").unwrap().value, ParamValue::Float(0.2));
}

#[test]
fn a_blend_cannot_be_given_an_emitting_material() {
    // The build refuses an emitting material inside a blend; so does a parameter.
    let mut l = load(&scene("blend-emits", &[]));
    let e = l.params.set("materials.white.emission", ParamValue::Float(1.0)).unwrap_err();
    assert!(e.to_string().contains("blended by material `mix`, emits light"), "{e}");
}

#[test]
fn an_environment_map_s_intensity_renders_as_the_file_with_it() {
    // The map's image and sampling tables are kept; only its scale changes.
    let dir = std::env::temp_dir().join(format!("prism-params-env-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sky = image::RgbImage::from_fn(16, 8, |x, y| image::Rgb([(x * 15) as u8, (y * 30) as u8, 200]));
    sky.save(dir.join("sky.png")).unwrap();
    let text = |intensity: &str| {
        format!(
            "[render]\nwidth = 16\nheight = 12\nspp = 2\nintegrator = \"path\"\n[camera]\neye = [0, 1, 3]\nlook_at = [0, 0, 0]\n\
             [materials.grey]\ntype = \"diffuse\"\ncolor = 0.5\n[[objects]]\ntype = \"sphere\"\nradius = 0.7\nmaterial = \"grey\"\n\
             [[lights]]\ntype = \"environment\"\nfile = \"sky.png\"\ncolor = [1, 0.9, 0.8]\nintensity = {intensity}\n"
        )
    };
    let loaded = |intensity: &str| {
        prism_scene::load_str(&text(intensity), "env.toml", &dir, &Overrides::default())
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let mut l = loaded("1.5");
    let before = render(&l);
    l.params.set("lights.0.intensity", ParamValue::Float(0.4)).unwrap();
    l.params.set("lights.0.color", ParamValue::Vec3(prism::Vec3::new(0.2, 1.0, 0.6))).unwrap();
    l.params.apply(&mut l.scene).unwrap();
    let after = render(&l);
    assert_ne!(after, before);
    let fresh = prism_scene::load_str(
        &text("0.4").replace("[1, 0.9, 0.8]", "[0.2, 1, 0.6]"),
        "env.toml",
        &dir,
        &Overrides::default(),
    )
    .unwrap();
    assert_eq!(after, render(&fresh));
}

#[test]
fn the_lights_a_gltf_file_places_move_with_its_object() {
    // One triangle under a point light at (0, 1, 0) of the file's node.
    let dir = common::tmp("params", "gltf-light");
    let positions: Vec<u8> =
        [-1.0f32, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0, -1.0].iter().flat_map(|x| x.to_le_bytes()).collect();
    let doc = format!(
        r#"{{"asset": {{"version": "2.0"}}, "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {{"KHR_lights_punctual": {{"lights": [{{"type": "point", "intensity": 20}}]}}}},
        "buffers": [{{"byteLength": 36, "uri": "data:application/octet-stream;base64,{}"}}],
        "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
        "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1]}}],
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
        "nodes": [{{"mesh": 0}}, {{"translation": [0, 1, 0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}}],
        "scenes": [{{"nodes": [0, 1]}}]}}"#,
        common::base64(&positions)
    );
    std::fs::write(dir.join("lit.gltf"), doc).unwrap();
    let text = |transform: &str| {
        format!(
            "[render]\nwidth = 12\nheight = 12\nspp = 1\nintegrator = \"path\"\n[camera]\neye = [0, 3, 2]\nlook_at = [0, 0, 0]\n\
             [materials.grey]\ntype = \"diffuse\"\ncolor = 0.5\n[[objects]]\nname = \"lit\"\ntype = \"mesh\"\nfile = \"lit.gltf\"\n\
             material = \"grey\"\ntransform = {transform}\n\
             [[objects]]\ntype = \"quad\"\norigin = [-3, -0.5, 3]\nedge_u = [6, 0, 0]\nedge_v = [0, 0, -6]\nmaterial = \"grey\"\n"
        )
    };
    let load = |t: &str| {
        prism_scene::load_str(&text(t), "lit.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
    };
    let mut l = load("[]");
    assert_eq!(l.scene.lights().len(), 1, "the file's light");
    let m = [[1.0, 0.0, 0.0, 0.7], [0.0, 1.0, 0.0, 0.2], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    l.params.set("objects.lit.transform", ParamValue::Matrix(m)).unwrap();
    l.params.apply(&mut l.scene).unwrap();
    let fresh = load(&written(m));
    assert_eq!(l.scene.lights(), fresh.scene.lights(), "the light moved as a fresh load places it");
    let prism::Light::Point { position, .. } = l.scene.lights()[0] else { panic!("a point light") };
    assert_eq!(position, prism::Vec3::new(0.7, 1.2, 0.0));
    assert_eq!(render(&l), render(&fresh));
}

#[test]
fn an_edit_the_renderer_refuses_leaves_the_scene_as_it_was() {
    // A plane cannot be sampled as an area light: the build refuses an
    // emitting plane, and so does an edit that makes one.
    let dir = common::tmp("params", "plane");
    let src = "[render]\nwidth = 8\nheight = 8\nspp = 1\n[camera]\neye = [0, 1, 3]\nlook_at = [0, 0, 0]\n\
               [materials.floor]\ntype = \"diffuse\"\n[[objects]]\ntype = \"plane\"\nnormal = [0, 1, 0]\nmaterial = \"floor\"\n\
               [[lights]]\ntype = \"point\"\nposition = [0, 2, 0]\n";
    let mut l = prism_scene::load_str(src, "plane.toml", &dir, &Overrides::default()).unwrap();
    let before = render(&l);
    l.params.set("materials.floor.emission", ParamValue::Float(1.0)).unwrap();
    l.params.set("camera.fov", ParamValue::Float(30.0)).unwrap();
    let e = l.params.apply(&mut l.scene).unwrap_err();
    assert_eq!(e.kind, ParamErrorKind::Scene);
    assert!(
        e.to_string().starts_with("parameter `materials.floor.emission`, `camera.fov`: the edited scene was refused"),
        "{e}"
    );
    assert!(e.to_string().contains("cannot emit light"), "{e}");
    assert_eq!(render(&l), before, "nothing changed");
    // The values stay set: setting the emission back to black applies.
    l.params.set("materials.floor.emission", ParamValue::Float(0.0)).unwrap();
    l.params.apply(&mut l.scene).unwrap();
    assert_ne!(render(&l), before, "the camera's edit applied");
}

#[test]
fn a_mitsuba_scene_s_parameters_have_the_toml_names() {
    // One naming for every format: a Mitsuba `roughplastic`'s `alpha` is
    // `materials.ID.alpha`, its `diffuse_reflectance` the TOML `color`.
    let xml = |alpha: &str, colour: &str, eye: &str| {
        format!(
            r#"<scene version="3.0.0">
<sensor type="perspective"><float name="fov" value="40"/>
<transform name="to_world"><lookat origin="{eye}" target="0, 0, 0" up="0, 1, 0"/></transform>
<film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
<sampler type="independent"><integer name="sample_count" value="2"/></sampler></sensor>
<bsdf type="roughplastic" id="shiny"><float name="alpha" value="{alpha}"/><rgb name="diffuse_reflectance" value="{colour}"/></bsdf>
<shape type="sphere" id="ball"><ref id="shiny"/></shape>
<emitter type="point"><point name="position" x="2" y="3" z="-2"/><rgb name="intensity" value="10"/></emitter>
</scene>"#
        )
    };
    let o = Overrides { format: Some(prism_scene::Format::Mitsuba), ..Default::default() };
    let load =
        |src: String| prism_scene::load_str(&src, "scene.xml", Path::new(""), &o).unwrap_or_else(|e| panic!("{e}"));
    let mut l = load(xml("0.1", "0.2, 0.4, 0.6", "0, 1, -4"));
    let names: Vec<String> = l.params.list().into_iter().map(|p| p.name).collect();
    assert!(names.contains(&"materials.shiny.alpha".to_owned()), "{names:?}");
    l.params.set("materials.shiny.alpha", ParamValue::Float(0.3)).unwrap();
    l.params.set("materials.shiny.color", ParamValue::Vec3(prism::Vec3::new(0.7, 0.1, 0.1))).unwrap();
    let before = render(&l);
    l.params.apply(&mut l.scene).unwrap();
    assert_ne!(render(&l), before);
    assert_eq!(render(&l), render(&load(xml("0.3", "0.7, 0.1, 0.1", "0, 1, -4"))));
}

#[test]
fn a_spot_that_projects_a_texture_is_edited_with_its_pattern() {
    let dir = common::tmp("params", "pattern");
    let text = |intensity: &str| {
        format!(
            "[render]\nwidth = 12\nheight = 12\nspp = 1\nintegrator = \"path\"\n[camera]\neye = [0, 3, 0.01]\nlook_at = [0, 0, 0]\n\
             [textures.slide]\ntype = \"checker2d\"\neven = 1\nodd = 0.1\nscale = 4\n\
             [materials.grey]\ntype = \"diffuse\"\ncolor = 0.5\n[[objects]]\ntype = \"quad\"\norigin = [-2, 0, 2]\n\
             edge_u = [4, 0, 0]\nedge_v = [0, 0, -4]\nmaterial = \"grey\"\n\
             [[lights]]\ntype = \"spot\"\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\nouter_angle = 40\nintensity = {intensity}\n\
             texture = \"slide\"\ntexture_up = [0, 0, 1]\n"
        )
    };
    let load = |t: &str| {
        prism_scene::load_str(&text(t), "spot.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"))
    };
    let mut l = load("5");
    let before = render(&l);
    l.params.set("lights.0.intensity", ParamValue::Float(2.5)).unwrap();
    l.params.set("lights.0.direction", ParamValue::Vec3(prism::Vec3::new(0.2, -1.0, 0.0))).unwrap();
    l.params.apply(&mut l.scene).unwrap();
    let fresh = prism_scene::load_str(
        &text("2.5").replace("direction = [0, -1, 0]", "direction = [0.2, -1, 0]"),
        "spot.toml",
        &dir,
        &Overrides::default(),
    )
    .unwrap();
    assert_eq!(l.scene.lights(), fresh.scene.lights());
    assert_ne!(render(&l), before);
    assert_eq!(render(&l), render(&fresh));
}

/// Edit and see (`prism serve`): a file edited in parameter values only is
/// told apart by reading its text alone, and the values it returns, set and
/// applied, render as a fresh load; any other edit asks for a load.
#[test]
fn a_file_edited_in_values_only_reloads_as_parameters() {
    let path = scene("reload", &[]);
    let mut l = load(&path);
    assert_eq!(prism_scene::reload_params(&path, &Overrides::default(), &l.params).unwrap(), Some(vec![]));
    let edits = [("WHITE", "[0.2, 0.5, 0.9]"), ("POINT", "30"), ("FOV", "35")];
    scene("reload", &edits);
    let changed = prism_scene::reload_params(&path, &Overrides::default(), &l.params).unwrap().unwrap();
    let mut names: Vec<&str> = changed.iter().map(|p| p.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["camera.fov", "lights.0.intensity", "materials.white.color"], "{changed:?}");
    let (builds, _) = Bvh::built_on_this_thread();
    for p in &changed {
        l.params.set(&p.name, p.value).unwrap();
    }
    l.params.apply(&mut l.scene).unwrap();
    assert!(Bvh::built_on_this_thread().0 - builds <= 1, "no mesh's BVH is built");
    assert_eq!(render(&l), render(&load(&scene("reload-fresh", &edits))));
    // Another object is more than a value.
    let mut text = std::fs::read_to_string(&path).unwrap();
    text.push_str("\n[[objects]]\ntype = \"sphere\"\ncenter = [0, 2, 0]\nradius = 0.1\nmaterial = \"white\"\n");
    std::fs::write(&path, &text).unwrap();
    assert_eq!(prism_scene::reload_params(&path, &Overrides::default(), &l.params).unwrap(), None);
    // A syntax error is the front end's, at its line.
    std::fs::write(&path, text.replace("[[objects]]\ntype = \"sphere\"", "[[objects]]\ntype = ")).unwrap();
    let e = prism_scene::reload_params(&path, &Overrides::default(), &l.params).unwrap_err().to_string();
    assert!(e.contains("scene.toml:"), "{e}");
}
