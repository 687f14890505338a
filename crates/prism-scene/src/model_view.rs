//! A model file rendered alone (`prism render model.glb`, no scene file):
//! the scene a model viewer would show it in, written as Prism TOML and
//! loaded as any TOML scene is.
//!
//! The model is read first (once: the build takes the read file over), for
//! its bounds and cameras. The scene places it with its own materials (a PLY
//! file's vertex colours as a diffuse colour), on a ground plane under its
//! lowest point that catches its shadow, lit by a constant white environment
//! and a directional key light from the upper left front (or, when the file
//! places lights of its own, by those under a dim environment, Blender's
//! default world), through a camera
//! that looks at it from the front right and above (+y up and +z the front,
//! as glTF has them) and is placed so the model's bounding box just fills
//! the frame, centred. `overrides.camera` picks a camera the file places
//! instead (a glTF camera: `file` for the first, or one by its name or its
//! node's). The path tracer renders it by default. `prism convert
//! model.glb -o scene.toml` writes the same scene, a start for a scene of
//! one's own.

use crate::error::{At, ErrorKind, Problem};
use crate::import::{self, CameraProjection, ImportedCamera, ImportedScene, ReadOptions};
use crate::toml::write::{num, string};
use crate::{Error, Overrides};
use prism::Vec3;
use prism::math::{Bounds3, Mat4};
use std::fmt::Write;
use std::path::Path;

/// The image size of the view (`--width`/`--height` replace it).
const SIZE: (u32, u32) = (640, 480);

/// Vertical field of view of the fitted camera, degrees: a long lens, so
/// the model is not distorted by a near viewpoint.
const FOV: f32 = 30.0;

/// The fitted camera's direction from the model: azimuth from +z towards
/// +x, and elevation, degrees.
const VIEW: (f32, f32) = (35.0, 25.0);

/// How much of the frame the bounding box fills along its tighter axis.
const FILL: f32 = 0.8;

/// Where the key light comes from (azimuth, elevation), and its irradiance.
const KEY: (f32, f32, f32) = (-40.0, 50.0, 2.0);

/// The environment's radiance and the ground's albedo.
const SKY: f32 = 0.5;
const GROUND: f32 = 0.6;

/// The environment's radiance when the file has lights of its own:
/// Blender's default world colour (0.050876 linear grey).
const FILE_LIT_SKY: f32 = 0.050876;

/// The scene text for the model at `path` and the file as read.
pub(crate) fn describe(path: &Path, overrides: &Overrides) -> Result<(String, ImportedScene), Error> {
    let name = path.to_string_lossy().into_owned();
    let fail = |p: Problem| Error::from_problem(p, &crate::source::SourceMap::new(&name, String::new(), Path::new("")));
    let model = import::read_mesh(path, &ReadOptions::default())
        .map_err(|e| fail(Problem::new(ErrorKind::Import(e), At::Nowhere)))?;
    if overrides.strict
        && let Some(r) = model.repairs.first()
    {
        return Err(fail(Problem::new(ErrorKind::Import(r.clone()), At::Nowhere).hint(crate::STRICT_HINT)));
    }
    let file = path.file_name().map_or_else(|| name.clone(), |f| f.to_string_lossy().into_owned());
    let bounds = bounds(&model);
    let mut s = format!(
        "# The model view of `{file}`: what `prism render {file}` renders without a scene file\n\
         # (docs/scene-format.md, \"A model file alone\").\n\n\
         [render]\nintegrator = \"path\"\nspp = 64\nsampling = \"sobol\"\n"
    );
    let camera = match &overrides.camera {
        Some(wanted) => file_camera(&model, wanted, &bounds).map_err(fail)?,
        None => fitted_camera(&bounds, SIZE),
    };
    s += &camera;
    let _ = write!(s, "\n[materials.\"model view ground\"]\ntype = \"diffuse\"\ncolor = {}\n", num(GROUND));
    s += &colour_material(&model);
    let _ =
        write!(s, "\n[[objects]]\nname = {}\ntype = \"mesh\"\nfile = {}\n", string(&import::stem(path)), string(&file));
    if !colour_material(&model).is_empty() {
        s += "material = \"model view colours\"\n";
    }
    let (lo, hi) = (bounds.min, bounds.max);
    // Just under the lowest point, so a flat model lying on it does not
    // coincide with it.
    let floor = lo.y - 1e-4 * (hi - lo).length();
    let centre = (lo + hi) * 0.5;
    let _ = write!(
        s,
        "\n[[objects]]\nname = \"ground\"\ntype = \"plane\"\npoint = {}\nmaterial = \"model view ground\"\n",
        vec3(Vec3::new(centre.x, floor, centre.z))
    );
    if model.lights.is_empty() {
        let key = -direction(KEY.0, KEY.1);
        let _ = write!(
            s,
            "\n[[lights]]\ntype = \"environment\"\nintensity = {}\n\n[[lights]]\ntype = \"directional\"\n\
             direction = {}\nintensity = {}\n",
            num(SKY),
            vec3(key),
            num(KEY.2)
        );
    } else {
        // The file's own lights (the build adds them with the model) under
        // Blender's default world, as Blender shows an imported file: the
        // studio lights would drown lights made for the scene.
        let _ = write!(
            s,
            "\n# The file's lights light it (they come with the model), under Blender's default world.\n\
             [[lights]]\ntype = \"environment\"\nintensity = {}\n",
            num(FILE_LIT_SKY)
        );
    }
    Ok((s, model))
}

fn vec3(v: Vec3) -> String {
    format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z))
}

/// The unit vector at `azimuth` from +z towards +x and `elevation` above
/// the ground, in degrees.
fn direction(azimuth: f32, elevation: f32) -> Vec3 {
    let (a, e) = (azimuth.to_radians(), elevation.to_radians());
    Vec3::new(a.sin() * e.cos(), e.sin(), a.cos() * e.cos())
}

/// The world bounds of every placed mesh (a unit box at the origin for a
/// file with no vertices, which the build then refuses).
fn bounds(model: &ImportedScene) -> Bounds3 {
    let mut b = Bounds3::EMPTY;
    for inst in &model.instances {
        let m = Mat4::from_cols_array(&inst.matrix);
        let Some(mesh) = model.meshes.get(inst.mesh) else { continue };
        for p in &mesh.positions {
            b = b.grow(m.transform_point3a(Vec3::from_array(*p)));
        }
    }
    if !b.is_empty() && b.is_finite() { b } else { Bounds3::new(Vec3::splat(-1.0), Vec3::splat(1.0)) }
}

/// The `[camera]` table of a camera that looks at `b` from [`VIEW`] and
/// frames its eight corners exactly, centred, at [`FILL`] of the image
/// `size`.
///
/// With the view's orientation fixed, a corner at offset `q` from the
/// centre has depth `d − q·b` from an eye at `centre + t·u + d·b` (`u` a
/// right or up axis, `b` towards the eye) and sits `q·u − t` off the axis;
/// it is in frame when `|q·u − t| ≤ k·(d − q·b)`, `k` the tangent of the
/// half field of view. The smallest `d` for an axis is `(A + B) / 2` at
/// `t = k·(A − B) / 2`, with `A = max(q·b + q·u/k)` and
/// `B = max(q·b − q·u/k)`; the eye takes the larger `d` of the two axes,
/// and along the other axis `t` is then found (by bisection) that leaves
/// equal margins on both sides of the image.
fn fitted_camera(b: &Bounds3, size: (u32, u32)) -> String {
    let back = direction(VIEW.0, VIEW.1);
    let forward = -back;
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let ky = (FOV.to_radians() / 2.0).tan() * FILL;
    let kx = ky * size.0 as f32 / size.1 as f32;
    let centre = (b.min + b.max) * 0.5;
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            let pick = |bit: usize, lo: f32, hi: f32| if i & bit == 0 { lo } else { hi };
            Vec3::new(pick(1, b.min.x, b.max.x), pick(2, b.min.y, b.max.y), pick(4, b.min.z, b.max.z)) - centre
        })
        .collect();
    let nearest = |axis: Vec3, k: f32| {
        let (mut a, mut c) = (f32::NEG_INFINITY, f32::NEG_INFINITY);
        for q in &corners {
            a = a.max(q.dot(back) + q.dot(axis) / k);
            c = c.max(q.dot(back) - q.dot(axis) / k);
        }
        (a + c) / 2.0
    };
    let radius = (b.max - b.min).length().max(f32::MIN_POSITIVE);
    // A box seen edge-on needs no distance at all: keep the eye outside it.
    let d = nearest(right, kx).max(nearest(up, ky)).max(radius * 0.5 + 1e-3 * radius);
    // The offset along `axis` at which the corners' extreme image positions
    // (x − t)/(d − z) are opposite: their sum falls as t grows.
    let centred = |axis: Vec3| {
        let sum = |t: f32| {
            let s = corners.iter().map(|q| (q.dot(axis) - t) / (d - q.dot(back)));
            s.clone().fold(f32::NEG_INFINITY, f32::max) + s.fold(f32::INFINITY, f32::min)
        };
        let (mut lo, mut hi) = (-radius, radius);
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if sum(mid) > 0.0 { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    let look = centre + right * centred(right) + up * centred(up);
    let eye = look + back * d;
    format!(
        "width = {}\nheight = {}\n\n[camera]\neye = {}\nlook_at = {}\nfov = {}\n",
        size.0,
        size.1,
        vec3(eye),
        vec3(look),
        num(FOV)
    )
}

/// The `[camera]` table of the camera of the file that `wanted` names
/// (`file`: the first), as the file places it.
fn file_camera(model: &ImportedScene, wanted: &str, b: &Bounds3) -> Result<String, Problem> {
    let at = At::Flag("--camera");
    let names = || {
        let list: Vec<String> = model.cameras.iter().map(camera_name).collect();
        crate::hint::list(list.iter().map(String::as_str))
    };
    let chosen = if wanted == "file" {
        model.cameras.first().ok_or_else(|| {
            Problem::new(ErrorKind::Camera("the model file places no camera".into()), at.clone())
                .hint("glTF files place cameras with a node's `camera`; leave out `--camera` for a fitted view")
        })?
    } else {
        model.cameras.iter().find(|c| c.name == wanted || c.node == wanted).ok_or_else(|| {
            let hint = if model.cameras.is_empty() {
                "the model file places no camera".to_owned()
            } else {
                format!("its cameras are {} (`file` picks the first)", names())
            };
            Problem::new(ErrorKind::Camera(format!("the model file has no camera named `{wanted}`")), at.clone())
                .hint(hint)
        })?
    };
    Ok(camera_table(chosen, b))
}

/// A camera's name for messages: its own, else its node's.
fn camera_name(c: &ImportedCamera) -> String {
    if c.name.is_empty() { c.node.clone() } else { c.name.clone() }
}

/// The image size and `[camera]` table of a file camera: the eye at its
/// origin, looking down its −z with its +y up, the image's aspect the
/// camera's (`aspectRatio`, `xmag / ymag`), [`SIZE`]'s height.
fn camera_table(c: &ImportedCamera, b: &Bounds3) -> String {
    let m = Mat4::from_cols_array(&c.matrix);
    let eye = m.transform_point3a(Vec3::ZERO);
    let forward = m.transform_vector3a(-Vec3::Z).normalize();
    let up = m.transform_vector3a(Vec3::Y).normalize();
    // The look-at point only gives the direction; at the model's depth it is
    // also where `prism explain` users expect it.
    let depth = ((b.min + b.max) * 0.5 - eye).dot(forward).max(1e-3);
    let look = eye + forward * depth;
    let height = SIZE.1;
    let (aspect, lens) = match c.projection {
        CameraProjection::Perspective { yfov, aspect } => {
            let a = aspect.unwrap_or(SIZE.0 as f32 / SIZE.1 as f32);
            (a, format!("fov = {}\n", num(yfov.to_degrees())))
        }
        CameraProjection::Orthographic { xmag, ymag } => {
            (xmag / ymag, format!("projection = \"orthographic\"\nheight = {}\n", num(2.0 * ymag)))
        }
    };
    let width = ((height as f32 * aspect).round() as u32).clamp(1, prism::settings::MAX_IMAGE_SIDE);
    format!(
        "width = {width}\nheight = {height}\n\n# the camera {} of the file\n[camera]\neye = {}\nlook_at = {}\nup = {}\n{lens}",
        string(&camera_name(c)),
        vec3(eye),
        vec3(look),
        vec3(up)
    )
}

/// A diffuse material of the file's vertex (or face) colours, when it is a
/// PLY file with colours: `uchar` values (above 1) read as 0 to 255.
fn colour_material(model: &ImportedScene) -> String {
    let Some(a) = model
        .meshes
        .iter()
        .flat_map(|m| &m.attributes)
        .find(|a| matches!(a.name.as_str(), "vertex_color" | "face_color") && a.readable())
    else {
        return String::new();
    };
    let bytes = a.values.iter().any(|&v| v > 1.0);
    let scale = if bytes { format!("\nscale = {}", num(1.0 / 255.0)) } else { String::new() };
    format!(
        "\n[textures.\"model view colours\"]\ntype = \"mesh_attribute\"\nattribute = {}{scale}\n\n\
         [materials.\"model view colours\"]\ntype = \"diffuse\"\ntexture = \"model view colours\"\n",
        string(&a.name)
    )
}
