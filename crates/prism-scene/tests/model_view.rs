//! A model file loaded alone (`prism render model.obj`, no scene file): the
//! fitted camera frames the whole model, centred, at the fill the view
//! promises; the ground plane lies under it and catches its shadow; a PLY
//! file's colours are its colour; a glTF camera replaces the fitted one on
//! request; and `--strict` refuses a repaired file here too.

use prism::math::Ray;
use prism::{IntegratorKind, Light, Shape, Vec3};
use prism_scene::{Loaded, Overrides, load_file};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("prism-model-view-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, data: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, data).unwrap();
    p
}

/// A box from `lo` to `hi` as an OBJ file.
fn cuboid(lo: [f32; 3], hi: [f32; 3]) -> String {
    let mut s = String::new();
    for i in 0..8 {
        let p = |bit: usize, k: usize| if i & bit == 0 { lo[k] } else { hi[k] };
        s += &format!("v {} {} {}\n", p(1, 0), p(2, 1), p(4, 2));
    }
    // Faces as (corner bits), wound outwards.
    s += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    s
}

/// Which object each pixel centre of a `w × h` view sees (`None`: nothing).
fn objects_seen(l: &Loaded, w: u32, h: u32) -> Vec<Option<u32>> {
    let cam = l.scene.camera();
    let mut seen = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let ray = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            seen.push(l.scene.intersect(&ray, f32::INFINITY).map(|hit| hit.object));
        }
    }
    seen
}

/// The pixel box (x0, y0, x1, y1), inclusive, where the model (any object
/// but the ground, `ground`) is seen.
fn model_box(seen: &[Option<u32>], w: u32, ground: u32) -> (u32, u32, u32, u32) {
    let mut b = (u32::MAX, u32::MAX, 0, 0);
    for (i, s) in seen.iter().enumerate() {
        if s.is_some_and(|o| o != ground) {
            let (x, y) = (i as u32 % w, i as u32 / w);
            b = (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y));
        }
    }
    b
}

#[test]
fn the_fitted_view_frames_the_whole_model_centred_on_a_ground_under_a_studio_light() {
    let d = temp("fit");
    // A tall box off the origin and a wide flat one: each fills its tighter axis.
    for (name, lo, hi, tall) in
        [("tall", [2.0, 1.0, -3.0], [2.5, 3.0, -2.5], true), ("flat", [-4.0, 0.0, -1.0], [4.0, 0.5, 1.0], false)]
    {
        let obj = write(&d, &format!("{name}.obj"), cuboid(lo, hi));
        let (w, h) = (160u32, 120u32);
        let l = load_file(&obj, &Overrides { width: Some(w), height: Some(h), ..Default::default() })
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(l.settings.integrator, IntegratorKind::Path, "the path tracer by default");
        assert_eq!(l.files[0].path, Path::new(&format!("{name}.obj")), "the model is the scene's first file");
        assert!(l.warnings.is_empty(), "{:?}", l.warnings);
        // The ground is a plane (the model's small faces may have become quads).
        let objects = l.scene.objects();
        let planes: Vec<usize> = (0..objects.len()).filter(|&i| matches!(objects[i].shape, Shape::Plane(_))).collect();
        assert_eq!(planes.len(), 1, "one ground plane");
        let seen = objects_seen(&l, w, h);
        assert!(seen.iter().all(Option::is_some), "{name}: the ground fills the background");
        let (x0, y0, x1, y1) = model_box(&seen, w, planes[0] as u32);
        // In frame with a margin on every side, centred to within a pixel or two.
        assert!(x0 > 2 && y0 > 2 && x1 < w - 3 && y1 < h - 3, "{name}: {:?}", (x0, y0, x1, y1));
        let (left, right, top, bottom) = (x0, w - 1 - x1, y0, h - 1 - y1);
        assert!(left.abs_diff(right) <= 2 && top.abs_diff(bottom) <= 2, "{name}: {:?}", (left, right, top, bottom));
        // The box fills 80 % of the tighter axis (its corners are the bounds').
        let fill = if tall { (y1 - y0 + 1) as f32 / h as f32 } else { (x1 - x0 + 1) as f32 / w as f32 };
        assert!((fill - 0.8).abs() < 0.03, "{name}: fills {fill}");
        // The ground lies just under the model's lowest point.
        let hit = l.scene.intersect(&Ray::new(Vec3::new(hi[0] + 10.0, 10.0, 0.0), -Vec3::Y), f32::INFINITY).unwrap();
        let ground_y = 10.0 - hit.t;
        assert!(ground_y < lo[1] && ground_y > lo[1] - 1e-3, "{name}: ground at {ground_y}");
        // It catches the model's shadow: the key light comes from above, so
        // a ground point under the model (along the light) is in shadow and
        // one far off is not.
        let key = l.scene.lights().iter().find_map(|li| match li {
            Light::Directional { direction, .. } => Some(*direction),
            _ => None,
        });
        let key = key.expect("a directional key light");
        assert!(key.y < -0.5, "from above: {key}");
        assert!(l.scene.lights().iter().any(|li| matches!(li, Light::Environment(_))), "an environment");
        let centre = Vec3::new((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, (lo[2] + hi[2]) / 2.0);
        let under = centre + key * ((centre.y - ground_y) / -key.y);
        let lit = |p: Vec3| !l.scene.occluded(&Ray::new(p + Vec3::Y * 1e-3, -key), f32::INFINITY);
        assert!(!lit(under) && lit(under + Vec3::new(50.0, 0.0, 50.0)), "{name}");
    }
    std::fs::remove_dir_all(d).unwrap();
}

/// A PLY file's vertex colours are the model's colour in its view.
#[test]
fn a_ply_models_colours_are_its_colour() {
    let d = temp("colours");
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
               property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n\
               property list uchar int vertex_indices\nend_header\n0 0 0 51 102 204\n1 0 0 51 102 204\n\
               0 1 0 51 102 204\n3 0 1 2\n";
    let l = load_file(&write(&d, "c.ply", ply), &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let hit = l.scene.intersect(&Ray::new(Vec3::new(0.25, 0.25, 5.0), -Vec3::Z), f32::INFINITY).unwrap();
    let prism::Material::Diffuse(m) = &l.scene.materials()[l.scene.objects()[hit.object as usize].material.0 as usize]
    else {
        panic!("a diffuse material")
    };
    let c = l.scene.texture_at(m.reflectance, &hit);
    assert!((c - Vec3::new(0.2, 0.4, 0.8)).abs().max_element() < 1e-6, "{c}");
    std::fs::remove_dir_all(d).unwrap();
}

/// A glTF file with a perspective and an orthographic camera, each placed by
/// a node; the mesh is one triangle.
fn gltf_with_cameras(d: &Path) -> PathBuf {
    use std::fmt::Write;
    let mut bin = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend(v.to_le_bytes());
    }
    let data: String = {
        const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut s = String::new();
        for c in bin.chunks(3) {
            let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
            for k in 0..4 {
                let _ = write!(s, "{}", if k > c.len() { '=' } else { T[(n >> (18 - 6 * k) & 63) as usize] as char });
            }
        }
        s
    };
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0,
  "scenes": [{{"nodes": [0, 1, 2]}}],
  "nodes": [{{"mesh": 0}},
            {{"name": "front", "camera": 0, "translation": [0.25, 0.25, 4]}},
            {{"name": "side", "camera": 1, "translation": [4, 0.25, 0], "rotation": [0, 0.7071068, 0, 0.7071068]}}],
  "cameras": [{{"name": "Lens", "type": "perspective", "perspective": {{"yfov": 0.5, "aspectRatio": 2.0, "znear": 0.1}}}},
              {{"type": "orthographic", "orthographic": {{"xmag": 1.5, "ymag": 0.5, "znear": 0.1, "zfar": 10}}}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]}}],
  "bufferViews": [{{"buffer": 0, "byteLength": 36}}],
  "buffers": [{{"byteLength": 36, "uri": "data:application/octet-stream;base64,{data}"}}]}}"#
    );
    write(d, "cams.gltf", json)
}

#[test]
fn a_gltf_camera_replaces_the_fitted_one_on_request() {
    let d = temp("cameras");
    let path = gltf_with_cameras(&d);
    let load = |camera: &str| load_file(&path, &Overrides { camera: Some(camera.into()), ..Default::default() });
    // The first camera (`file`, or by its own name): its eye, its view down −z,
    // its vertical field of view and aspect ratio.
    for name in ["file", "Lens", "front"] {
        let l = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (w, h) = (l.settings.width, l.settings.height);
        assert_eq!((w, h), (960, 480), "aspectRatio 2");
        let cam = l.scene.camera();
        assert!((cam.eye() - Vec3::new(0.25, 0.25, 4.0)).length() < 1e-6);
        let centre = cam.ray(w as f32 / 2.0, h as f32 / 2.0, w, h);
        assert!((centre.dir - -Vec3::Z).length() < 1e-6, "{}", centre.dir);
        let top = cam.ray(w as f32 / 2.0, 0.0, w, h);
        assert!((top.dir.angle_between(centre.dir) - 0.25).abs() < 1e-5, "half of yfov 0.5");
    }
    // The orthographic one, by its node's name: turned 90° about +y, so it
    // looks down −x; 2·ymag tall, xmag/ymag wide.
    let l = load("side").unwrap();
    let (w, h) = (l.settings.width, l.settings.height);
    assert_eq!((w, h), (1440, 480));
    let cam = l.scene.camera();
    let at = |fx: f32, fy: f32| cam.ray(fx, fy, w, h);
    assert!((at(0.0, 0.0).dir - -Vec3::X).length() < 1e-6);
    assert!((at(w as f32 / 2.0, 0.0).origin - Vec3::new(4.0, 0.75, 0.0)).length() < 1e-5);
    assert!((at(0.0, h as f32 / 2.0).origin - Vec3::new(4.0, 0.25, 1.5)).length() < 1e-5);
    // A name the file does not have, and a file without cameras.
    let e = load("back").unwrap_err().to_string();
    assert!(e.contains("no camera named `back`") && e.contains("`Lens`, `side`"), "{e}");
    let obj = write(&d, "c.obj", cuboid([0.0; 3], [1.0; 3]));
    let e = load_file(&obj, &Overrides { camera: Some("file".into()), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("the model file places no camera"), "{e}");
    // A camera the specification does not allow is skipped, with a warning:
    // the meshes still load.
    let text = std::fs::read_to_string(&path).unwrap().replace("\"yfov\": 0.5, ", "");
    let broken = write(&d, "broken.gltf", text);
    let l = load_file(&broken, &Overrides::default()).unwrap();
    let w = format!(
        "{}: 1 malformed camera placement skipped (the first: at cameras[0].perspective.yfov: missing (required))",
        broken.display()
    );
    assert_eq!(l.warnings, [w]);
    let e = load_file(&broken, &Overrides { camera: Some("Lens".into()), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("its cameras are `side`"), "{e}");
    // A scene file has its own camera.
    let toml = write(&d, "s.toml", "[camera]\neye = [0, 0, 1]\nlook_at = [0, 0, 0]\n");
    let e = load_file(&toml, &Overrides { camera: Some("file".into()), ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("a scene file has its own `[camera]`"), "{e}");
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn strict_refuses_a_repaired_model() {
    let d = temp("strict");
    let obj = write(&d, "m.obj", cuboid([0.0; 3], [1.0; 3]).replace("f 1 3", "usemtl Default\nf 1 3"));
    let l = load_file(&obj, &Overrides::default()).unwrap();
    assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
    let e = load_file(&obj, &Overrides { strict: true, ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("m.obj:9: 6 faces use undefined material `Default`") && e.contains("--strict"), "{e}");
    std::fs::remove_dir_all(d).unwrap();
}
