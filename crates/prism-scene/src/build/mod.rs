//! Scene description → `prism::Scene`: every value, name and piece of
//! geometry is checked here, and every refusal points at the text at fault.

mod file_camera;
mod geometry;
pub(crate) mod lights;
pub(crate) mod materials;
pub(crate) mod mesh_files;
pub(crate) mod objects;
mod polygon;

use crate::FileDigest;
use crate::description::{CameraDesc, ProjectionDesc, RenderDesc, SceneDesc, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::hint;
use crate::source::SourceMap;
use crate::summary::Summary;
use prism::settings::{MAX_DEPTH, MAX_IMAGE_SIDE, MAX_SPP};
use prism::{Camera, CameraError, Named, Projection, Scene, SceneError, Settings, Shape, Vec3};

/// What the build step makes.
pub(crate) struct BuiltScene {
    pub scene: Scene,
    /// The render settings the description gives.
    pub settings: Settings,
    pub summary: Summary,
    /// Things skipped safely (from mesh files), each with a count.
    pub warnings: Vec<String>,
    /// What the mesh importers repaired (in `warnings` too), with the object
    /// that read the file: `--strict` refuses the first.
    pub repairs: Vec<(crate::import::ImportError, At)>,
    /// The files read besides the scene file (images, meshes and what they
    /// read), each once, in the order first read, as opened.
    pub files: Vec<FileDigest>,
    /// The scene's editable parameters.
    pub params: crate::params::Params,
}

pub(crate) use mesh_files::Preloaded;

/// Builds the render scene; image textures and mesh files are read relative
/// to `base_dir`, a mesh file already read taken from `preloaded`.
pub(crate) fn build(d: &SceneDesc, sources: &SourceMap, preloaded: Option<Preloaded>) -> Res<BuiltScene> {
    let settings = settings(&d.render)?;
    let (camera, camera_files) = camera(&d.camera, &settings, sources)?;
    let mut looks = materials::build(&d.textures, &d.materials, sources)?;
    let constants = d.textures.len() as u32..looks.textures.len() as u32;
    let objects::Built {
        objects,
        meshes,
        mesh_files,
        warnings,
        repairs,
        files: mesh_reads,
        lights: file_lights,
        origins,
        light_origins,
    } = objects::build(&d.objects, &mut looks, sources, preloaded)?;
    let unique_triangles = meshes.iter().map(|m| m.triangle_count()).sum::<usize>()
        + objects.iter().filter(|o| matches!(o.shape, Shape::Triangle(_))).count();
    let mut files = std::mem::take(&mut looks.files);
    files.extend(camera_files);
    files.extend(mesh_reads);
    // The named textures spot lights project, which an edit of such a light builds it with again.
    let patterns = d
        .lights
        .iter()
        .filter_map(|l| match &l.kind {
            crate::description::LightKind::Spot { pattern: Some(p), .. } => {
                d.textures.iter().position(|t| t.name == p.texture.v)
            }
            _ => None,
        })
        .map(|i| (i, looks.textures[i].clone()))
        .collect();
    let lights = d
        .lights
        .iter()
        .map(|l| lights::build(l, sources, &d.textures, &looks.textures, &mut files))
        .collect::<Res<Vec<_>>>()?;
    let lights = lights.into_iter().chain(file_lights);
    let triangles = objects
        .iter()
        .map(|o| match o.shape {
            Shape::Triangle(_) => 1,
            Shape::Mesh(id) => meshes[id.0 as usize].triangle_count(),
            _ => 0,
        })
        .sum();
    // After the counts: the summary describes the scene as written.
    let objects = objects::quads_of_small_meshes(objects.into_iter().zip(origins).collect(), &meshes, &looks);
    let (objects, origins): (Vec<_>, Vec<_>) = objects.into_iter().unzip();
    let mut builder = Scene::builder(camera);
    builder.background(colour(&d.render.background, "background", "[render]")?);
    builder.ambient(colour(&d.render.ambient, "ambient", "[render]")?);
    builder.light_selection(d.render.light_selection);
    for m in meshes {
        builder.add_mesh(m);
    }
    for t in looks.textures {
        builder.add_texture(t);
    }
    for m in looks.materials {
        builder.add_material(m);
    }
    for o in objects {
        builder.add_object(o);
    }
    for l in lights {
        builder.add_light(l);
    }
    let scene = builder.build().map_err(|e| scene_error(e, d))?;
    let s = &settings;
    let summary = Summary {
        objects: scene.objects().len(),
        triangles,
        unique_triangles,
        mesh_files,
        materials: scene.materials().len(),
        textures: scene.textures().len(),
        named_textures: d.textures.len(),
        lights: scene.lights().len(),
        area_lights: scene.emitters().emitters().iter().filter(|e| matches!(e, prism::light::Emitter::Area(_))).count(),
        bounds: scene.bounds(),
        width: s.width,
        height: s.height,
        spp: s.spp,
        max_depth: s.max_depth,
        integrator: s.integrator.name(),
    };
    let mut seen = std::collections::HashSet::new();
    files.retain(|f| seen.insert(f.path.clone()));
    let made = crate::params::Made { settings: settings.clone(), constants, origins, light_origins, patterns };
    let mut params = crate::params::Params::new(d, made);
    params.structure = crate::params::reload::structure(d, sources);
    Ok(BuiltScene { scene, settings, summary, warnings, repairs, files, params })
}

/// The renderer's own checks repeat the ones above, so this is a bug guard:
/// it still points at the element the renderer names.
fn scene_error(e: SceneError, d: &SceneDesc) -> Problem {
    let object = |name: &str| d.objects.iter().find(|o| o.name == name).map(|o| o.at.clone());
    let at = match &e {
        SceneError::MissingMaterial { object: o, .. }
        | SceneError::MissingMesh { object: o, .. }
        | SceneError::MissingAttribute { object: o, .. }
        | SceneError::BadEmitter { object: o, .. } => object(o),
        SceneError::MissingTexture { material, .. } => d.materials.get(*material).map(|m| m.at.clone()),
        SceneError::BadColour { .. } => Some(d.render.at.clone()),
        _ => None,
    };
    Problem::new(ErrorKind::Scene(e), at.unwrap_or(At::Nowhere))
}

/// "`key` in CTX", or just "`key`" for a command-line override.
pub(super) fn subject(key: &str, ctx: &str, at: &At) -> String {
    match at {
        At::Flag(_) => format!("`{key}`"),
        _ => format!("`{key}` in {ctx}"),
    }
}

pub(super) fn out_of_range(msg: String, at: &At) -> Problem {
    Problem::new(ErrorKind::OutOfRange(msg), at.clone())
}

/// An integer in `lo..=hi`.
pub(super) fn int_in(v: &Val<i64>, key: &str, ctx: &str, lo: u32, hi: u32) -> Res<u32> {
    if v.v < lo.into() || v.v > hi.into() {
        return Err(out_of_range(
            format!("{} must be between {lo} and {hi}, found {}", subject(key, ctx, &v.at), v.v),
            &v.at,
        ));
    }
    Ok(v.v as u32)
}

/// A number > 0.
pub(super) fn positive(v: &Val<f32>, key: &str, ctx: &str) -> Res<f32> {
    if v.v > 0.0 {
        return Ok(v.v);
    }
    Err(out_of_range(format!("{} must be greater than 0, found {}", subject(key, ctx, &v.at), v.v), &v.at))
}

/// A finite number.
pub(super) fn finite(v: &Val<f32>, key: &str, ctx: &str) -> Res<f32> {
    if v.v.is_finite() {
        return Ok(v.v);
    }
    Err(out_of_range(format!("{} must be finite, found {}", subject(key, ctx, &v.at), v.v), &v.at))
}

/// A number >= 0.
pub(super) fn non_negative(v: &Val<f32>, key: &str, ctx: &str) -> Res<f32> {
    if v.v >= 0.0 {
        return Ok(v.v);
    }
    Err(out_of_range(format!("{} must be >= 0, found {}", subject(key, ctx, &v.at), v.v), &v.at))
}

/// A colour with no negative channel.
pub(crate) fn colour(v: &Val<Vec3>, key: &str, ctx: &str) -> Res<Vec3> {
    if v.v.cmpge(Vec3::ZERO).all() {
        return Ok(v.v);
    }
    Err(out_of_range(format!("{} must not have a negative channel, found {}", subject(key, ctx, &v.at), v.v), &v.at))
}

/// A reference to a name that is not defined, with the nearest defined one.
pub(super) fn undefined<'a>(
    what: &str,
    name: &Val<String>,
    ctx: &str,
    defined: impl Iterator<Item = &'a str> + Clone,
) -> Problem {
    let hint = hint::did_you_mean(&name.v, defined.clone()).unwrap_or_else(|| {
        let all: Vec<&str> = defined.collect();
        if all.is_empty() {
            format!("no {what}s are defined; add a `[{what}s.{}]` table", name.v)
        } else {
            format!("defined {what}s: {}", hint::list(all))
        }
    });
    Problem::new(
        ErrorKind::Undefined { what: what.to_owned(), name: name.v.clone(), context: ctx.to_owned() },
        name.at.clone(),
    )
    .hint(hint)
}

fn settings(r: &RenderDesc) -> Res<Settings> {
    let ctx = "[render]";
    Ok(Settings {
        width: int_in(&r.width, "width", ctx, 1, MAX_IMAGE_SIDE)?,
        height: int_in(&r.height, "height", ctx, 1, MAX_IMAGE_SIDE)?,
        spp: int_in(&r.spp, "spp", ctx, 1, MAX_SPP)?,
        max_depth: int_in(&r.max_depth, "max_depth", ctx, 1, MAX_DEPTH)?,
        integrator: r.integrator.v,
        threshold: non_negative(&r.threshold, "threshold", ctx)?,
        seed: r.seed.v,
        pattern: r.pattern,
        filter: match r.filter {
            prism::Filter::Gaussian { .. } => {
                let stddev = positive(&r.filter_stddev, "filter_stddev", ctx)?;
                if stddev > 16.0 {
                    return Err(out_of_range(
                        format!("`filter_stddev` in {ctx} must be at most 16 pixels, found {stddev}"),
                        &r.filter_stddev.at,
                    ));
                }
                prism::Filter::Gaussian { stddev }
            }
            f => f,
        },
        splat: r.splat.v,
        rr_depth: int_in(&r.rr_depth, "rr_depth", ctx, 1, MAX_DEPTH)?,
        clamp: non_negative(&r.clamp, "clamp", ctx)?,
        crop: None,
        samples: None,
    })
}

/// The camera, and the files read for it (a model file's camera).
pub(crate) fn camera(c: &CameraDesc, s: &Settings, sources: &SourceMap) -> Res<(Camera, Vec<FileDigest>)> {
    let ctx = "[camera]";
    if let Some(f) = &c.file {
        let view = file_camera::read(f, sources)?;
        let aperture = non_negative(&c.aperture, "aperture", ctx)?;
        let focus = match &c.focus_distance {
            Some(d) => positive(d, "focus_distance", ctx)?,
            None if aperture > 0.0 => {
                return Err(Problem::new(
                    ErrorKind::Camera(format!("`aperture` in {ctx} with `file` needs `focus_distance`")),
                    c.aperture.at.clone(),
                )
                .hint("a file's camera has no look-at point to focus on; give `focus_distance`"));
            }
            None => 1.0,
        };
        if aperture > 0.0 && matches!(view.projection, Projection::Orthographic { .. }) {
            return Err(Problem::new(
                ErrorKind::Camera(format!(
                    "`aperture` in {ctx} needs a perspective camera; the file's is orthographic"
                )),
                c.aperture.at.clone(),
            ));
        }
        let camera = Camera::look_at(view.eye, view.look_at, view.up, view.projection)
            .map_err(|e| Problem::new(ErrorKind::Camera(e.to_string()), f.file.at.clone()))?;
        let camera = if c.mirror { camera.mirrored() } else { camera };
        let camera = camera
            .with_lens(aperture, focus)
            .map_err(|e| Problem::new(ErrorKind::Camera(e.to_string()), c.aperture.at.clone()))?;
        return Ok((camera, view.files));
    }
    // A size given along another axis than the vertical one, scaled to it.
    let to_vertical = c.fov_axis.to_vertical(s.width, s.height);
    let projection = match &c.projection {
        ProjectionDesc::Perspective { fov } => {
            if !(fov.v > 0.0 && fov.v < 180.0) {
                return Err(out_of_range(
                    format!("`fov` in {ctx} must be strictly between 0 and 180 degrees, found {}", fov.v),
                    &fov.at,
                ));
            }
            let vfov = match to_vertical {
                Some(r) => 2.0 * ((fov.v.to_radians() / 2.0).tan() * r).atan().to_degrees(),
                None => fov.v,
            };
            Projection::Perspective { vfov }
        }
        ProjectionDesc::Orthographic { height } => {
            let h = positive(height, "height", ctx)?;
            Projection::Orthographic { height: to_vertical.map_or(h, |r| h * r) }
        }
    };
    let aperture = non_negative(&c.aperture, "aperture", ctx)?;
    if aperture > 0.0 && matches!(projection, Projection::Orthographic { .. }) {
        return Err(Problem::new(
            ErrorKind::Camera(format!("`aperture` in {ctx} needs a perspective camera")),
            c.aperture.at.clone(),
        )
        .hint("depth of field is for perspective cameras; remove `aperture` or the orthographic projection"));
    }
    let focus = match &c.focus_distance {
        Some(f) => positive(f, "focus_distance", ctx)?,
        None => (c.look_at.v - c.eye.v).length().max(f32::MIN_POSITIVE),
    };
    let camera = Camera::look_at(c.eye.v, c.look_at.v, c.up.v, projection).map_err(|e| match e {
        CameraError::NoDirection => Problem::new(
            ErrorKind::Camera(format!("`look_at` in {ctx} is the same point as `eye` ({})", c.eye.v)),
            c.look_at.at.clone(),
        )
        .hint("the camera looks from `eye` towards `look_at`; they must differ"),
        CameraError::BadUp => Problem::new(
            ErrorKind::Camera(format!(
                "`up` {}{} in {ctx} is zero or parallel to the view direction {}",
                c.up.v,
                if c.up.at == c.at { " (the default)" } else { "" },
                c.look_at.v - c.eye.v
            )),
            c.up.at.clone(),
        )
        .hint("set `up` to a direction that is not parallel to `look_at - eye`"),
        other => Problem::new(ErrorKind::Camera(other.to_string()), c.eye.at.clone()),
    })?;
    let camera = if c.mirror { camera.mirrored() } else { camera };
    let camera = camera
        .with_lens(aperture, focus)
        .map_err(|e| Problem::new(ErrorKind::Camera(e.to_string()), c.aperture.at.clone()))?;
    Ok((camera, Vec::new()))
}
