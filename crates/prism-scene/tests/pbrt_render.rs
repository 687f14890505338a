//! pbrt-v4's conventions, checked by rendering tiny scenes through the real
//! build and `prism::render` against closed forms: the handedness of its
//! camera (a plain `LookAt` is mirrored; `Scale -1 1 1` undoes it), `fov` on
//! the shorter image axis, column-major `Transform`, `maxdepth` counting
//! bounces, light and area-light radiance, `ReverseOrientation`.

use prism::{Image, Threads, Vec3};
use prism_scene::{Format, Loaded, Overrides, load_str};
use std::path::Path;

fn load(src: &str) -> Loaded {
    let o = Overrides { format: Some(Format::Pbrt), ..Default::default() };
    load_str(src, "t.pbrt", Path::new(""), &o).unwrap_or_else(|e| panic!("{e}"))
}

fn render(src: &str) -> Image {
    let l = load(src);
    prism::render(&l.scene, &l.settings, &Threads::new(1).unwrap()).expect("render").0
}

/// The options of a small image seeing only what emits (`maxdepth` 0).
fn head(camera: &str, w: u32, h: u32, fov: f32) -> String {
    format!(
        "{camera}\nCamera \"perspective\" \"float fov\" {fov}\n\
         Film \"rgb\" \"integer xresolution\" {w} \"integer yresolution\" {h}\n\
         Sampler \"stratified\" \"integer xsamples\" 4 \"integer ysamples\" 4 \"bool jitter\" false\n\
         PixelFilter \"box\"\nIntegrator \"path\" \"integer maxdepth\" 0\nWorldBegin\n"
    )
}

/// A small white emitting sphere at `at`.
fn lamp(at: [f32; 3]) -> String {
    format!(
        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\nTranslate {} {} {}\nShape \"sphere\" \"float radius\" 0.3\nAttributeEnd\n",
        at[0], at[1], at[2]
    )
}

/// Columns of the image where some pixel is lit.
fn lit_columns(img: &Image) -> Vec<u32> {
    (0..img.width)
        .filter(|&x| (0..img.height).any(|y| img.pixels[(y * img.width + x) as usize].max_element() > 0.0))
        .collect()
}

#[test]
fn a_plain_look_at_shows_camera_x_on_the_right() {
    // LookAt with up +y looking down +z: pbrt's camera +x (image right) is
    // up × forward = world +x.
    let look = "LookAt 0 0 0  0 0 1  0 1 0";
    let img = render(&format!("{}{}", head(look, 16, 8, 60.0), lamp([1.0, 0.0, 4.0])));
    let cols = lit_columns(&img);
    assert!(!cols.is_empty() && cols.iter().all(|&x| x >= 8), "{cols:?}");
    let l = load(&head(look, 16, 8, 60.0));
    let r = l.scene.camera().ray(16.0, 4.0, 16, 8);
    assert!(r.dir.x > 0.0, "the right edge looks to world +x: {}", r.dir);
    // Files converted from right-handed renderers begin with `Scale -1 1 1`.
    let flipped = format!("Scale -1 1 1\n{look}");
    let cols = lit_columns(&render(&format!("{}{}", head(&flipped, 16, 8, 60.0), lamp([1.0, 0.0, 4.0]))));
    assert!(!cols.is_empty() && cols.iter().all(|&x| x < 8), "{cols:?}");
}

#[test]
fn fov_spans_the_shorter_axis() {
    let look = "LookAt 0 0 0  0 0 1  0 1 0";
    let angle = |l: &Loaded, fx: f32, fy: f32, w: u32, h: u32| {
        let d = l.scene.camera().ray(fx, fy, w, h).dir;
        d.dot(Vec3::Z).acos().to_degrees()
    };
    // Landscape: fov is vertical; the top edge is 30° up.
    let l = load(&head(look, 20, 10, 60.0));
    assert!((angle(&l, 10.0, 0.0, 20, 10) - 30.0).abs() < 1e-3);
    // Portrait: fov is horizontal; the left edge is 30° aside, the top more.
    let l = load(&head(look, 10, 20, 60.0));
    assert!((angle(&l, 0.0, 10.0, 10, 20) - 30.0).abs() < 1e-3);
    let top = angle(&l, 5.0, 0.0, 10, 20);
    assert!((top - (2.0 * 30f32.to_radians().tan()).atan().to_degrees()).abs() < 1e-3, "{top}");
    // Rendered: a lamp 24° aside is inside the portrait image, one 36° aside is not.
    let side = |deg: f32| {
        let a = deg.to_radians();
        lit_columns(&render(&format!("{}{}", head(look, 10, 20, 60.0), lamp([4.0 * a.sin(), 0.0, 4.0 * a.cos()]))))
    };
    // The lamp's radius 0.3 at distance 4 spans ±4.3°.
    assert!(!side(24.0).is_empty());
    assert!(side(36.0).is_empty());
}

#[test]
fn transform_matrices_are_column_major() {
    let look = "LookAt 0 0 0  0 0 1  0 1 0";
    let by_translate = render(&format!("{}{}", head(look, 16, 8, 60.0), lamp([1.0, 0.5, 4.0])));
    let matrix = "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\n\
                  Transform [ 1 0 0 0  0 1 0 0  0 0 1 0  1 0.5 4 1 ]\nShape \"sphere\" \"float radius\" 0.3\nAttributeEnd\n";
    let by_matrix = render(&format!("{}{matrix}", head(look, 16, 8, 60.0)));
    assert_eq!(by_translate.pixels, by_matrix.pixels);
    assert!(!lit_columns(&by_matrix).is_empty());
    // The camera given as a world-to-camera `Transform` (column-major) is the same camera.
    let camera = "Transform [ 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1 ]";
    let same = render(&format!("{}{}", head(camera, 16, 8, 60.0), lamp([1.0, 0.5, 4.0])));
    assert_eq!(same.pixels, by_translate.pixels);
}

/// A 1×1 image looking straight at a diffuse wall (reflectance 0.5) two
/// units ahead, lit by a point light of intensity 1 at the camera.
fn wall(maxdepth: u32) -> f32 {
    let src = format!(
        "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"perspective\" \"float fov\" 10\n\
         Film \"rgb\" \"integer xresolution\" 1 \"integer yresolution\" 1\n\
         Sampler \"stratified\" \"integer xsamples\" 1 \"integer ysamples\" 1 \"bool jitter\" false\n\
         PixelFilter \"box\"\nIntegrator \"path\" \"integer maxdepth\" {maxdepth}\nWorldBegin\n\
         LightSource \"point\" \"rgb I\" [1 1 1]\n\
         Shape \"trianglemesh\" \"point3 P\" [-9 -9 2  9 -9 2  9 9 2  -9 9 2] \"integer indices\" [0 1 2 0 2 3]\n"
    );
    render(&src).pixels[0].x
}

#[test]
fn maxdepth_counts_bounces() {
    // maxdepth 0: only emitters seen directly; maxdepth 1: direct lighting,
    // ρ/π · I / d² with ρ = 0.5 (pbrt's default diffuse) and d = 2.
    assert_eq!(wall(0), 0.0);
    let direct = 0.5 / std::f32::consts::PI / 4.0;
    assert!((wall(1) - direct).abs() < 1e-5 * direct, "{} vs {direct}", wall(1));
    assert_eq!(load("Integrator \"path\" \"integer maxdepth\" 1\nWorldBegin").settings.max_depth, 2);
}

/// The radiance seen straight at an emitting quad facing -z (towards the
/// camera at the origin), after `prefix` in its attribute block.
fn panel(prefix: &str, film: &str) -> Vec3 {
    let src = format!(
        "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"perspective\" \"float fov\" 10\n\
         Film \"rgb\" \"integer xresolution\" 1 \"integer yresolution\" 1 {film}\n\
         Sampler \"stratified\" \"integer xsamples\" 1 \"integer ysamples\" 1 \"bool jitter\" false\n\
         PixelFilter \"box\"\nIntegrator \"path\" \"integer maxdepth\" 0\nWorldBegin\n\
         AttributeBegin\n{prefix}\nAreaLightSource \"diffuse\" \"rgb L\" [1 2 3] \"float scale\" 0.5\n\
         Shape \"trianglemesh\" \"point3 P\" [-1 -1 2  -1 1 2  1 1 2  1 -1 2] \"integer indices\" [0 1 2 0 2 3]\n\
         AttributeEnd\n"
    );
    let p = render(&src).pixels[0];
    Vec3::new(p.x, p.y, p.z)
}

#[test]
fn area_lights_emit_l_times_scale_to_their_front() {
    // The winding (-1,-1) (-1,1) (1,1) faces -z: towards the camera.
    let front = panel("", "");
    assert!((front - Vec3::new(0.5, 1.0, 1.5)).abs().max_element() < 1e-6, "{front}");
    assert_eq!(panel("ReverseOrientation", ""), Vec3::ZERO);
    // The film's iso scales the image (the imaging ratio iso / 100).
    let bright = panel("", "\"float iso\" 200");
    assert!((bright - 2.0 * front).abs().max_element() < 1e-6, "{bright}");
}

#[test]
fn resolution_overrides_keep_fov_on_the_shorter_axis() {
    // A portrait file rendered landscape: fov is then vertical, as pbrt-v4
    // would make it for that film.
    let src = format!("{}{}", head("LookAt 0 0 0  0 0 1  0 1 0", 10, 20, 60.0), lamp([0.0, 0.0, 4.0]));
    let o = Overrides { format: Some(Format::Pbrt), width: Some(20), height: Some(10), ..Default::default() };
    let l = load_str(&src, "t.pbrt", Path::new(""), &o).unwrap();
    let d = l.scene.camera().ray(10.0, 0.0, 20, 10).dir;
    assert!((d.dot(Vec3::Z).acos().to_degrees() - 30.0).abs() < 1e-3, "{d}");
}
