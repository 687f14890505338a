//! The plugin pass: Mitsuba's sensor, film, sampler, filter, integrator and
//! emitters → the description's render settings, camera and lights.

use super::plugin::Plugin;
use super::values;
use super::xml::Tag;
use crate::description::{CameraDesc, FovAxis, LightDesc, LightKind, PatternDesc, ProjectionDesc, RenderDesc, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use prism::settings::MAX_DEPTH;
use prism::{Falloff, Filter, IntegratorKind, Pattern, Vec3};

/// A sensor with its film, filter and sampler: the camera and the render
/// settings it gives.
pub(crate) fn sensor(s: Plugin, render: &mut RenderDesc) -> Res<CameraDesc> {
    let (m, m_at) = s.transform("to_world")?;
    let _ = s.float("near_clip", 1e-2)?;
    let _ = s.float("far_clip", 1e4)?;
    // Read by every projective camera; only a thin lens focuses.
    let _ = s.float("focus_distance", 0.0)?;
    film(s, render)?;
    sampler(s, render)?;
    let eye = values::point(&m, [0.0; 3]);
    let forward = values::dir(&m, [0.0, 0.0, 1.0]);
    let up = values::dir(&m, [0.0, 1.0, 0.0]);
    // Mitsuba's camera space has +x to the left of the image.
    let right = values::dir(&m, [-1.0, 0.0, 0.0]);
    let len = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (f, u, r) = (values::to_vec3(forward), values::to_vec3(up), values::to_vec3(right));
    let mirror = f.cross(u).dot(r) < 0.0;
    let look_at = values::to_vec3(eye) + f.normalize_or_zero();
    let fov_axis;
    let projection = match s.kind() {
        "perspective" | "thinlens" => {
            // `fov` along `fov_axis`, or a focal length (default 50 mm) on
            // 35 mm film, whose angle spans the image diagonal (Mitsuba's
            // `parse_fov`; it then reads no `fov_axis`).
            let (fov, axis) = match s.float_opt("fov")? {
                Some(fov) => (fov, s.string("fov_axis")?),
                None => {
                    let focal = match s.string("focal_length")? {
                        Some(fl) => {
                            let v = fl.v.trim().trim_end_matches("mm").trim().parse::<f64>();
                            match v {
                                Ok(v) if v > 0.0 => v,
                                _ => {
                                    return Err(Problem::new(
                                        ErrorKind::OutOfRange(format!(
                                            "`focal_length` must be a length like `50mm`, found `{}`",
                                            fl.v
                                        )),
                                        fl.at,
                                    ));
                                }
                            }
                        }
                        None => 50.0,
                    };
                    let diagonal = (36.0f64 * 36.0 + 24.0 * 24.0).sqrt();
                    let fov = (2.0 * (diagonal / (2.0 * focal)).atan()).to_degrees() as f32;
                    (Val::new(fov, s.at()), Some(Val::new("diagonal".to_owned(), s.at())))
                }
            };
            let axis_name = axis.as_ref().map_or("x", |a| a.v.as_str());
            fov_axis = match axis_name {
                "x" => FovAxis::Horizontal,
                "y" => FovAxis::Vertical,
                "diagonal" => FovAxis::Diagonal,
                "smaller" => FovAxis::Shorter,
                "larger" => FovAxis::Longer,
                other => {
                    return Err(Problem::new(
                        ErrorKind::UnknownValue { what: "fov_axis".into(), value: other.into() },
                        axis.map_or(s.at(), |a| a.at),
                    )
                    .hint("Mitsuba's axes are x, y, diagonal, smaller and larger"));
                }
            };
            if !(fov.v > 0.0 && fov.v < 180.0) {
                return Err(Problem::new(
                    ErrorKind::OutOfRange(format!("`fov` must be strictly between 0 and 180 degrees, found {}", fov.v)),
                    fov.at,
                ));
            }
            if s.kind() == "thinlens" {
                let r = s.float("aperture_radius", 0.0)?;
                if r.v > 0.0 {
                    s.cx.unsupported("the `thinlens` sensor", &s.at(), "a pinhole camera")?;
                }
            }
            for key in ["principal_point_offset_x", "principal_point_offset_y"] {
                if let Some(v) = s.float_opt(key)?
                    && v.v != 0.0
                {
                    s.cx.unsupported(&format!("`{key}`"), &v.at, "a centred principal point")?;
                }
            }
            ProjectionDesc::Perspective { fov }
        }
        "orthographic" => {
            // Mitsuba's orthographic view is [-1, 1] wide and 2/aspect tall
            // in camera space, scaled by to_world.
            let (sx, sy) = (len(values::dir(&m, [1.0, 0.0, 0.0])), len(up));
            if (sx - sy).abs() > 1e-6 * sx.max(sy) {
                return Err(Problem::new(
                    ErrorKind::Unsupported("an orthographic sensor scaled differently in x and y".into()),
                    m_at,
                ));
            }
            fov_axis = FovAxis::Horizontal;
            ProjectionDesc::Orthographic { height: Val::new((2.0 * sx) as f32, m_at) }
        }
        other => {
            return Err(Problem::new(ErrorKind::Unsupported(format!("sensor `{other}`")), s.at())
                .hint("Prism reads Mitsuba's perspective, thinlens and orthographic sensors"));
        }
    };
    s.finish()?;
    let at = s.at();
    Ok(CameraDesc {
        at: at.clone(),
        eye: Val::new(values::to_vec3(eye), at.clone()),
        look_at: Val::new(look_at, at.clone()),
        up: Val::new(u, at.clone()),
        projection,
        aperture: Val::new(0.0, at.clone()),
        focus_distance: None,
        mirror,
        fov_axis,
        file: None,
    })
}

/// `<film>`: the resolution, and the filter inside it.
fn film(s: Plugin, render: &mut RenderDesc) -> Res<()> {
    let films = s.nested(Tag::Film);
    let Some(&(_, f)) = films.first() else {
        // Mitsuba's default film.
        render.width = Val::new(768, s.at());
        render.height = Val::new(576, s.at());
        render.filter = Filter::Gaussian { stddev: 0.5 };
        return Ok(());
    };
    match f.kind() {
        "hdrfilm" => {}
        // Its tone mapping is the output's business (`prism render -o x.png --tonemap …`).
        "ldrfilm" => f.cx.note("`ldrfilm` rendered as linear radiance; choose the tone map when writing".into()),
        other => f.cx.unsupported(&format!("film `{other}`"), &f.at(), "an hdrfilm")?,
    }
    render.width = f.int("width", 768)?;
    render.height = f.int("height", 576)?;
    for key in ["pixel_format", "component_format", "file_format"] {
        let _ = f.string(key)?;
    }
    let _ = f.boolean("banner", true)?;
    for key in ["crop_offset_x", "crop_offset_y", "crop_width", "crop_height"] {
        if f.has(key) {
            let v = f.int(key, 0)?;
            f.cx.unsupported("a cropped film (`crop_*`)", &v.at, "the whole film")?;
        }
    }
    if f.boolean("sample_border", false)? {
        f.cx.unsupported("`sample_border`", &f.at(), "no border")?;
    }
    let filters = f.nested(Tag::Rfilter);
    match filters.first() {
        None => {
            render.filter = Filter::Gaussian { stddev: 0.5 };
            render.filter_stddev = Val::new(0.5, f.at());
        }
        Some(&(_, r)) => {
            match r.kind() {
                "box" => render.filter = Filter::Box,
                "tent" => {
                    let radius = r.float("radius", 1.0)?;
                    if radius.v != 1.0 {
                        r.cx.unsupported("a tent filter of radius other than 1", &radius.at, "radius 1")?;
                    }
                    render.filter = Filter::Tent;
                }
                "gaussian" => {
                    let stddev = r.float("stddev", 0.5)?;
                    render.filter = Filter::Gaussian { stddev: stddev.v };
                    render.filter_stddev = stddev;
                }
                other => {
                    r.cx.unsupported(&format!("reconstruction filter `{other}`"), &r.at(), "a Gaussian (σ 0.5)")?;
                    render.filter = Filter::Gaussian { stddev: 0.5 };
                }
            }
            r.finish()?;
        }
    }
    f.finish()
}

fn sampler(s: Plugin, render: &mut RenderDesc) -> Res<()> {
    let samplers = s.nested(Tag::Sampler);
    let Some(&(_, p)) = samplers.first() else {
        render.spp = Val::new(4, s.at());
        return Ok(());
    };
    render.pattern = match p.kind() {
        "independent" => Pattern::Independent,
        "stratified" | "multijitter" => {
            let _ = p.boolean("jitter", true)?;
            Pattern::Stratified
        }
        // Low-discrepancy samplers (Mitsuba 0.6 names too): Prism's Owen-scrambled Sobol.
        "ldsampler" | "orthogonal" | "sobol" | "halton" | "hammersley" => Pattern::Sobol,
        other => {
            p.cx.note(format!("sampler `{other}` rendered with Prism's independent sampler"));
            Pattern::Independent
        }
    };
    render.spp = p.int("sample_count", 4)?;
    let seed = p.int("seed", 0)?;
    render.seed = Val::new(seed.v as u64, seed.at);
    p.finish()
}

/// `<integrator>` (a `moment` renders its inner integrator).
pub(crate) fn integrator(i: Plugin, render: &mut RenderDesc) -> Res<()> {
    let at = i.at();
    match i.kind() {
        "moment" => {
            let inner = i.nested(Tag::Integrator);
            let Some(&(_, inner)) = inner.first() else {
                return Err(Problem::new(
                    ErrorKind::MissingKey { key: "a nested `<integrator>`".into(), context: i.ctx() },
                    at,
                ));
            };
            i.cx.note("the `moment` integrator renders its inner integrator (Prism writes no variance)".into());
            integrator(inner, render)?;
        }
        "path" | "direct" | "volpath" | "volpathmis" => {
            render.integrator = Val::new(IntegratorKind::Path, at.clone());
            if i.kind() == "direct" {
                // Emitted light plus one bounce of direct light, MIS-weighted
                // as Mitsuba's `direct`: a path of two segments.
                for key in ["emitter_samples", "bsdf_samples", "shading_samples"] {
                    let _ = i.int(key, 1)?;
                }
                render.max_depth = Val::new(2, at.clone());
            } else {
                let depth = i.int("max_depth", -1)?;
                render.max_depth = Val::new(if depth.v < 0 { MAX_DEPTH.into() } else { depth.v }, depth.at);
                let rr = i.int("rr_depth", 5)?;
                render.rr_depth = Val::new(rr.v.max(1), rr.at);
                if i.kind() != "path" {
                    i.cx.note(format!("`{}` without media rendered as `path`", i.kind()));
                }
            }
            if i.boolean("hide_emitters", false)? {
                i.cx.unsupported("`hide_emitters`", &at, "visible emitters")?;
            }
        }
        other => {
            i.cx.unsupported(&format!("integrator `{other}`"), &at, "the path tracer")?;
            for p in &i.node.props {
                p.used.set(true);
            }
            render.integrator = Val::new(IntegratorKind::Path, at);
        }
    }
    i.finish()
}

/// A top-level `<emitter>`: a light, or (`constant`) the background.
pub(crate) fn emitter(
    e: Plugin,
    render: &mut RenderDesc,
    lights: &mut Vec<LightDesc>,
    looks: &mut super::bsdfs::Looks,
) -> Res<()> {
    let ctx = format!("emitter {} ({})", lights.len() + 1, e.kind());
    let at = e.at();
    let one = Val::new(1.0, at.clone());
    let (m, m_at) = e.transform("to_world")?;
    let light = |color: Val<Vec3>, kind| LightDesc { ctx: ctx.clone(), color, intensity: one.clone(), kind };
    match e.kind() {
        "point" => {
            let intensity = e.color("intensity", Vec3::ONE)?;
            let position = match e.vector("position")? {
                Some(p) => p,
                None => Val::new(values::to_vec3(values::point(&m, [0.0; 3])), m_at),
            };
            lights.push(light(intensity, LightKind::Point { position, falloff: Falloff::InverseSquare }));
        }
        "spot" => {
            let intensity = e.color("intensity", Vec3::ONE)?;
            let cutoff = e.float("cutoff_angle", 20.0)?;
            let beam = e.float("beam_width", f64::from(cutoff.v) * 0.75)?;
            // Mitsuba projects the texture with u along the light's local +x
            // and v = 0 (the image's top) at its local −y: a slide projector
            // whose image's top faces −y.
            let pattern = match e.named("texture") {
                Some((_, t)) => Some(Box::new(PatternDesc {
                    texture: Val::new(looks.texture(t)?, at.clone()),
                    up: Val::new(values::to_vec3(values::dir(&m, [0.0, -1.0, 0.0])), m_at.clone()),
                })),
                None => None,
            };
            let position = Val::new(values::to_vec3(values::point(&m, [0.0; 3])), m_at.clone());
            let direction = Val::new(values::to_vec3(values::dir(&m, [0.0, 0.0, 1.0])), m_at);
            lights.push(light(
                intensity,
                LightKind::Spot {
                    position,
                    aim: crate::description::Aim::Direction(direction),
                    inner: beam,
                    outer: cutoff,
                    edge: prism::SpotEdge::LinearAngle,
                    falloff: Falloff::InverseSquare,
                    pattern,
                },
            ));
        }
        "directional" => {
            let irradiance = e.color("irradiance", Vec3::ONE)?;
            let direction = match e.vector("direction")? {
                Some(d) => d,
                None => Val::new(values::to_vec3(values::dir(&m, [0.0, 0.0, 1.0])), m_at),
            };
            lights.push(light(irradiance, LightKind::Directional { direction }));
        }
        "envmap" => {
            let file = e.string("filename")?.ok_or_else(|| {
                Problem::new(ErrorKind::MissingKey { key: "filename".into(), context: e.ctx() }, at.clone())
            })?;
            let file = super::file_path(e.cx, &file)?;
            let scale = e.float("scale", 1.0)?;
            let transform = super::shapes::transform_ops(&m, m_at);
            lights.push(LightDesc {
                ctx,
                color: Val::new(Vec3::ONE, at.clone()),
                intensity: scale,
                kind: LightKind::Environment {
                    file: Some(file),
                    transform,
                    mapping: prism::light::Mapping::Equirectangular,
                },
            });
        }
        "constant" => {
            // In RGB modes a constant emitter's default radiance is white.
            let radiance = e.color("radiance", Vec3::ONE)?;
            if render.background.v != Vec3::ZERO {
                return Err(Problem::new(ErrorKind::Conflict("two `constant` emitters".into()), at));
            }
            render.background = radiance;
        }
        other => {
            e.cx.unsupported(&format!("emitter `{other}`"), &at, "no light")?;
            for p in &e.node.props {
                p.used.set(true);
            }
        }
    }
    e.finish()
}

/// The defaults Mitsuba gives a scene without the elements that set them.
pub(crate) fn render_defaults(at: At) -> RenderDesc {
    let v = |x: i64| Val::new(x, at.clone());
    RenderDesc {
        at: at.clone(),
        width: v(768),
        height: v(576),
        spp: v(4),
        max_depth: v(MAX_DEPTH.into()),
        integrator: Val::new(IntegratorKind::Path, at.clone()),
        background: Val::new(Vec3::ZERO, at.clone()),
        ambient: Val::new(Vec3::ZERO, at.clone()),
        threshold: Val::new(prism::Settings::default().threshold, at.clone()),
        seed: Val::new(0, at.clone()),
        pattern: Pattern::Independent,
        filter: Filter::Gaussian { stddev: 0.5 },
        filter_stddev: Val::new(0.5, at.clone()),
        // Mitsuba's film splats every sample through its reconstruction filter.
        splat: Val::new(true, at.clone()),
        rr_depth: v(5),
        clamp: Val::new(prism::Settings::default().clamp, at),
        // Mitsuba 3 samples every emitter equally often (each `sampling_weight` 1).
        light_selection: prism::LightSelection::Uniform,
    }
}
