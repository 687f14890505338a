//! The part before `WorldBegin`: `Camera`, `Film`, `Sampler`, `PixelFilter`,
//! `Integrator` (and `Accelerator`, `Option`) → `[render]` and `[camera]`.
//!
//! They are read at `WorldBegin`, as pbrt-v4 does, because they depend on
//! each other: the camera's field of view on the film's aspect, the film's
//! exposure on the camera's shutter. pbrt-v4's defaults apply to what a file
//! leaves out: a 1280×720 `rgb` film, `zsobol` with 16 samples, a `gaussian`
//! filter, `volpath` with `maxdepth` 5, a perspective camera with `fov` 90.

use super::Ctx;
use super::directives::Builder;
use super::lexer::{Tok, Token};
use super::params::{Param, ParamSet, Ty};
use crate::description::{CameraDesc, FovAxis, ProjectionDesc, RenderDesc, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::source::SourceMap;
use prism::math::Mat4;
use prism::{Filter, IntegratorKind, Pattern, Settings, Vec3};

/// One options directive as written.
pub(super) struct Entry {
    pub ty: Val<String>,
    pub params: Vec<Param>,
    pub at: At,
    /// The CTM when it was given (the camera's world-to-camera transform).
    pub ctm: Mat4,
}

/// The options directives so far (a later one replaces an earlier one),
/// then what they give.
#[derive(Default)]
pub(super) struct Pending {
    camera: Option<Entry>,
    film: Option<Entry>,
    sampler: Option<Entry>,
    filter: Option<Entry>,
    integrator: Option<Entry>,
    seed: Option<Val<u64>>,
    pub render: Option<RenderDesc>,
    pub camera_desc: Option<CameraDesc>,
    /// pbrt-v4's imaging ratio, `exposure time × iso / 100`: every emitter
    /// is scaled by it (the image is linear in them), which is how the film
    /// applies it.
    pub scale: f32,
}

pub(super) fn record(b: &mut Builder, name: &str, ty: Val<String>, params: Vec<Param>, at: At) {
    let e = Some(Entry { ty, params, at, ctm: b.gs.ctm });
    let o = &mut b.options;
    match name {
        "Camera" => o.camera = e,
        "Film" => o.film = e,
        "Sampler" => o.sampler = e,
        "PixelFilter" => o.filter = e,
        "Integrator" => o.integrator = e,
        // Prism builds its own BVH: the accelerator and its settings do not change the image.
        _ => {}
    }
}

fn nowhere<T>(x: T) -> Val<T> {
    Val::new(x, At::Nowhere)
}

fn params(e: &Option<Entry>, what: &str, default: &str) -> (String, ParamSet, At) {
    match e {
        Some(e) => (
            e.ty.v.clone(),
            ParamSet::new(format!("{what} \"{}\"", e.ty.v), e.at.clone(), e.params.clone(), &[]),
            e.ty.at.clone(),
        ),
        None => (
            default.to_owned(),
            ParamSet::new(format!("{what} \"{default}\""), At::Nowhere, Vec::new(), &[]),
            At::Nowhere,
        ),
    }
}

fn unknown(what: &str, value: &Val<String>, known: &[&str]) -> Problem {
    Problem::new(ErrorKind::UnknownValue { what: what.into(), value: value.v.clone() }, value.at.clone()).hint(
        crate::hint::did_you_mean(&value.v, known.iter().copied())
            .unwrap_or_else(|| format!("pbrt-v4 has {}", crate::hint::list(known.iter().copied()))),
    )
}

/// Reads the options directives at `WorldBegin`.
pub(super) fn world_begin(b: &mut Builder, at: &At, ctx: &mut Ctx) -> Res<()> {
    let o = &mut b.options;
    let d = Settings::default();

    // Film.
    let (film_ty, f, film_at) = params(&o.film, "Film", "rgb");
    let film_ty = Val::new(film_ty, film_at);
    match film_ty.v.as_str() {
        "rgb" => {}
        "gbuffer" => {
            f.string("coordinatesystem")?;
            ctx.notes.add("`gbuffer` film rendered as `rgb` (only the image is written)".into(), film_ty.at.clone());
        }
        "spectral" => {
            for p in ["nbuckets", "lambdamin", "lambdamax"] {
                f.find(p, &[Ty::Integer, Ty::Float])?;
            }
            ctx.unsupported("the `spectral` film (Prism renders RGB)", "rendered as an `rgb` film", &film_ty.at)?;
        }
        _ => return Err(unknown("film type", &film_ty, &["rgb", "gbuffer", "spectral"])),
    }
    let width = f.int("xresolution", 1280)?;
    let height = f.int("yresolution", 720)?;
    if let Some(p) = f.find("cropwindow", &[Ty::Float])?
        && p.nums() != [0.0, 1.0, 0.0, 1.0]
    {
        ctx.unsupported(
            "`cropwindow` (pbrt writes only the crop; use `prism render --crop`)",
            "the whole image is rendered",
            &p.decl_at(),
        )?;
    }
    if let Some(p) = f.find("pixelbounds", &[Ty::Integer])?
        && p.nums() != [0.0, width.v as f64, 0.0, height.v as f64]
    {
        ctx.unsupported("`pixelbounds` (use `prism render --crop`)", "the whole image is rendered", &p.decl_at())?;
    }
    // Output settings: the output file is the command line's.
    f.string("filename")?;
    f.boolean("savefp16", true)?;
    f.float("diagonal", 35.0)?;
    let iso = f.float("iso", 100.0)?;
    let wb = f.float("whitebalance", 0.0)?;
    if wb.v != 0.0 {
        ctx.unsupported(format!("white balance ({} K)", wb.v), "no white balance", &wb.at)?;
    }
    if let Some(s) = f.string("sensor")?
        && s.v != "cie1931"
    {
        ctx.unsupported(
            format!("camera sensor `{}` (Prism's film is CIE 1931 XYZ to sRGB)", s.v),
            "the `cie1931` sensor",
            &s.at,
        )?;
    }
    let max_component = f.float("maxcomponentvalue", f32::INFINITY)?;
    if max_component.v.is_finite() {
        ctx.notes.add(
            "`maxcomponentvalue` clamps each sample's largest RGB channel (pbrt-v4 clamps the sensor's XYZ)".into(),
            max_component.at.clone(),
        );
    }
    f.finish(ctx)?;

    // Camera.
    let (cam_ty, c, cam_at) = params(&o.camera, "Camera", "perspective");
    let cam_ty = Val::new(cam_ty, cam_at);
    let perspective = match cam_ty.v.as_str() {
        "perspective" => true,
        "orthographic" => false,
        "realistic" | "spherical" => {
            ctx.unsupported(
                format!("the `{}` camera", cam_ty.v),
                "a perspective camera of the same transform, `fov` 90",
                &cam_ty.at,
            )?;
            c.consume_all();
            true
        }
        _ => return Err(unknown("camera type", &cam_ty, &["perspective", "orthographic", "realistic", "spherical"])),
    };
    let open = c.float("shutteropen", 0.0)?;
    let close = c.float("shutterclose", 1.0)?;
    let exposure = (close.v - open.v).abs();
    if exposure == 0.0 {
        return Err(Problem::new(
            ErrorKind::Camera("the shutter times give a shutter that does not open (a black image)".into()),
            close.at.clone(),
        ));
    }
    o.scale = exposure * iso.v / 100.0;
    if !(o.scale > 0.0 && o.scale.is_finite()) {
        return Err(Problem::new(ErrorKind::OutOfRange(format!("`iso` must be > 0, found {}", iso.v)), iso.at));
    }
    let aspect = width.v as f32 / height.v.max(1) as f32;
    if let Some(fr) = c.opt_float("frameaspectratio")?
        && (fr.v - aspect).abs() > 1e-4 * aspect
    {
        ctx.unsupported(
            format!("`frameaspectratio` {} unlike the film's {aspect}", fr.v),
            "the film's aspect",
            &fr.at,
        )?;
    }
    let fov = if perspective { Some(c.float("fov", 90.0)?) } else { None };
    // The screen window's half height, and which axis it is given for.
    let mut window = (1.0f32, FovAxis::Shorter);
    if let Some(p) = c.find("screenwindow", &[Ty::Float])? {
        let w = p.nums();
        let symmetric = w.len() == 4 && w[0] == -w[1] && w[2] == -w[3] && w[3] > 0.0;
        if symmetric && ((w[1] / w[3]) as f32 - aspect).abs() <= 1e-4 * aspect {
            window = (w[3] as f32, FovAxis::Vertical);
        } else {
            ctx.unsupported(
                "a `screenwindow` that is off-centre or unlike the film's aspect",
                "the default window",
                &p.decl_at(),
            )?;
        }
    }
    let mut lens = c.float("lensradius", 0.0)?;
    let focus = c.float("focaldistance", 1e6)?;
    if !perspective && lens.v > 0.0 {
        ctx.unsupported("depth of field of an orthographic camera (`lensradius`)", "a pinhole", &lens.at)?;
        lens.v = 0.0;
    }
    c.finish(ctx)?;
    let ctm = o.camera.as_ref().map_or(Mat4::IDENTITY, |e| e.ctm);
    let tr_at = o.camera.as_ref().map_or(At::Nowhere, |e| e.at.clone());
    let (eye, forward, up, right, s) = camera_frame(ctm, &tr_at, ctx)?;
    let projection = match fov {
        Some(fov) => {
            let v = if window.0 == 1.0 {
                fov.v
            } else {
                2.0 * (window.0 * (fov.v.to_radians() / 2.0).tan()).atan().to_degrees()
            };
            ProjectionDesc::Perspective { fov: Val::new(v, fov.at) }
        }
        None => ProjectionDesc::Orthographic { height: Val::new(2.0 * window.0 * s, cam_ty.at.clone()) },
    };
    o.camera_desc = Some(CameraDesc {
        at: cam_ty.at.clone(),
        eye: Val::new(eye, tr_at.clone()),
        look_at: Val::new(eye + forward, tr_at.clone()),
        up: Val::new(up, tr_at.clone()),
        projection,
        aperture: lens.clone(),
        focus_distance: (lens.v > 0.0).then_some(focus),
        // pbrt's image x runs along camera +x: Prism mirrors when that is `up × forward`.
        mirror: right.dot(forward.cross(up)) < 0.0,
        fov_axis: window.1,
        file: None,
    });

    // Sampler.
    let (smp_ty, sp, smp_at) = params(&o.sampler, "Sampler", "zsobol");
    let smp_ty = Val::new(smp_ty, smp_at);
    let (pattern, spp) = match smp_ty.v.as_str() {
        "zsobol" | "paddedsobol" | "sobol" | "halton" | "pmj02bn" => {
            sp.string("randomization")?;
            (Pattern::Sobol, sp.int("pixelsamples", 16)?)
        }
        "independent" => (Pattern::Independent, sp.int("pixelsamples", 4)?),
        "stratified" => {
            let jitter = sp.boolean("jitter", true)?;
            let (x, y) = (sp.int("xsamples", 4)?, sp.int("ysamples", 4)?);
            let pattern = if jitter.v { Pattern::Stratified } else { Pattern::Grid };
            (pattern, Val::new(x.v.saturating_mul(y.v), x.at))
        }
        _ => {
            return Err(unknown(
                "sampler type",
                &smp_ty,
                &["zsobol", "paddedsobol", "sobol", "halton", "pmj02bn", "independent", "stratified"],
            ));
        }
    };
    let seed = sp.find("seed", &[Ty::Integer])?.map(|p| Val::new(p.nums()[0] as i64 as u64, p.at(0)));
    sp.finish(ctx)?;

    // Filter.
    let (flt_ty, fp, flt_at) = params(&o.filter, "PixelFilter", "gaussian");
    let flt_ty = Val::new(flt_ty, flt_at.clone());
    let note_at = if o.filter.is_some() { flt_at } else { at.clone() };
    let (filter, stddev) = match flt_ty.v.as_str() {
        "box" => {
            let (x, y) = (fp.float("xradius", 0.5)?, fp.float("yradius", 0.5)?);
            if x.v != 0.5 || y.v != 0.5 {
                ctx.notes.add(
                    format!(
                        "box filter of radius {} × {} rendered with Prism's box of radius 0.5 (the pixel)",
                        x.v, y.v
                    ),
                    note_at,
                );
            }
            (Filter::Box, 0.5)
        }
        "triangle" => {
            let (x, y) = (fp.float("xradius", 2.0)?, fp.float("yradius", 2.0)?);
            if x.v != 1.0 || y.v != 1.0 {
                ctx.notes.add(
                    format!("triangle filter of radius {} × {} rendered with Prism's tent of radius 1", x.v, y.v),
                    note_at,
                );
            }
            (Filter::Tent, 0.5)
        }
        "gaussian" => {
            let (x, y, sigma) = (fp.float("xradius", 1.5)?, fp.float("yradius", 1.5)?, fp.float("sigma", 0.5)?);
            if x.v != 4.0 * sigma.v || y.v != 4.0 * sigma.v {
                ctx.notes.add(
                    format!(
                        "gaussian filter of radius {} × {} rendered with Prism's gaussian of the same sigma {} (radius {})",
                        x.v,
                        y.v,
                        sigma.v,
                        4.0 * sigma.v
                    ),
                    note_at,
                );
            }
            (Filter::Gaussian { stddev: sigma.v }, sigma.v)
        }
        "mitchell" | "sinc" => {
            ctx.unsupported(
                format!("the `{}` pixel filter (it has negative lobes)", flt_ty.v),
                "Prism's tent filter",
                &flt_ty.at,
            )?;
            fp.consume_all();
            (Filter::Tent, 0.5)
        }
        _ => return Err(unknown("pixel filter", &flt_ty, &["box", "gaussian", "mitchell", "sinc", "triangle"])),
    };
    fp.finish(ctx)?;

    // Integrator.
    let (int_ty, ip, int_at) = params(&o.integrator, "Integrator", "volpath");
    let int_ty = Val::new(int_ty, int_at);
    let depth = ip.int("maxdepth", 5)?;
    let mut light_selection = prism::LightSelection::Power;
    match int_ty.v.as_str() {
        // Without participating media (refused) volpath is the path tracer.
        "path" | "volpath" => {
            // pbrt-v4's `bvh` (its default) weighs lights by power and by
            // where they are; Prism's power selection is the nearest.
            match ip.string("lightsampler")? {
                Some(s) if s.v == "uniform" => light_selection = prism::LightSelection::Uniform,
                Some(s) if s.v == "power" || s.v == "bvh" => {}
                Some(s) => return Err(unknown("light sampler", &s, &["bvh", "power", "uniform"])),
                None => {}
            }
            let r = ip.boolean("regularize", false)?;
            if r.v {
                ctx.unsupported("`regularize` (a biased roughening of near-specular paths)", "not regularized", &r.at)?;
            }
        }
        "bdpt" | "mlt" | "sppm" | "simplepath" | "simplevolpath" | "lightpath" | "randomwalk" => {
            ip.consume_all();
            ctx.notes.add(format!("`{}` rendered as path", int_ty.v), int_ty.at.clone());
        }
        "ambientocclusion" | "function" => {
            ctx.unsupported(format!("the `{}` integrator", int_ty.v), "rendered as path", &int_ty.at)?;
            ip.consume_all();
        }
        _ => {
            return Err(unknown(
                "integrator",
                &int_ty,
                &[
                    "path",
                    "volpath",
                    "bdpt",
                    "mlt",
                    "sppm",
                    "simplepath",
                    "simplevolpath",
                    "lightpath",
                    "randomwalk",
                    "ambientocclusion",
                    "function",
                ],
            ));
        }
    }
    ip.finish(ctx)?;
    if depth.v < 0 {
        return Err(Problem::new(
            ErrorKind::OutOfRange(format!("`maxdepth` must be >= 0, found {}", depth.v)),
            depth.at,
        ));
    }

    let seed = o.seed.clone().or(seed).unwrap_or_else(|| nowhere(d.seed));
    o.render = Some(RenderDesc {
        at: At::Nowhere,
        width,
        height,
        spp,
        // pbrt counts bounces, Prism segments with the camera ray as the first.
        max_depth: Val::new(depth.v + 1, depth.at),
        integrator: nowhere(IntegratorKind::Path),
        background: nowhere(Vec3::ZERO),
        ambient: nowhere(Vec3::ONE),
        threshold: nowhere(0.0),
        seed,
        pattern,
        filter,
        filter_stddev: nowhere(stddev),
        // pbrt-v4 importance samples its filter.
        splat: nowhere(false),
        rr_depth: nowhere(d.rr_depth.into()),
        clamp: Val::new(if max_component.v.is_finite() { max_component.v } else { 0.0 }, max_component.at),
        light_selection,
    });
    Ok(())
}

/// Eye, unit forward, up and right, and the scale of the camera-to-world
/// transform (the inverse of the CTM at `Camera`), which must be a rotation
/// (or reflection) and a uniform scale.
fn camera_frame(ctm: Mat4, at: &At, ctx: &mut Ctx) -> Res<(Vec3, Vec3, Vec3, Vec3, f32)> {
    let det = ctm.determinant();
    if !(det.abs() > 1e-12 && det.is_finite()) {
        return Err(Problem::new(ErrorKind::Camera("the camera transform is singular".into()), at.clone()));
    }
    let c = ctm.inverse();
    let col = |i: usize| Vec3::from(c.col(i).truncate());
    let eye = Vec3::from(c.col(3).truncate());
    let (x, y, z) = (col(0), col(1), col(2));
    let s = z.length();
    let tol = 1e-3 * s * s;
    let similar = (x.length() - s).abs() <= 1e-3 * s
        && (y.length() - s).abs() <= 1e-3 * s
        && x.dot(y).abs() <= tol
        && y.dot(z).abs() <= tol
        && x.dot(z).abs() <= tol;
    if !similar {
        ctx.unsupported(
            "a camera transform with shear or non-uniform scale",
            "the camera keeps its position, forward and up directions",
            at,
        )?;
    }
    Ok((eye, z / s, y.normalize(), x.normalize(), s))
}

/// `Option "name" value`: pbrt-v4's global options; those that do not change
/// the image are noted and ignored.
pub(super) fn option(b: &mut Builder, name: Val<String>, value: &Token, sources: &SourceMap, ctx: &mut Ctx) -> Res<()> {
    let key: String = name
        .v
        .split_whitespace()
        .last()
        .unwrap_or("")
        .chars()
        .filter(|c| *c != '_' && *c != '-')
        .collect::<String>()
        .to_lowercase();
    let raw = match &value.tok {
        Tok::Str(s) => s.clone(),
        _ => value.text(sources).to_owned(),
    };
    match key.as_str() {
        "seed" => match raw.parse::<i64>() {
            Ok(v) => b.options.seed = Some(Val::new(v as u64, value.at())),
            Err(_) => {
                return Err(Problem::new(
                    ErrorKind::WrongType {
                        key: "seed".into(),
                        context: "`Option`".into(),
                        expected: "an integer".into(),
                        found: format!("`{raw}`"),
                    },
                    value.at(),
                ));
            }
        },
        "disablepixeljitter"
        | "disabletexturefiltering"
        | "disablewavelengthjitter"
        | "displacementedgescale"
        | "msereferenceimage"
        | "msereferenceout"
        | "pixelstats"
        | "wavefront" => {
            ctx.notes.add(format!("ignored `Option \"{}\"` (it does not change what Prism renders)", name.v), name.at);
        }
        "forcediffuse" => {
            if raw == "true" {
                ctx.unsupported("`Option \"forcediffuse\" true`", "materials as written", &name.at)?;
            }
        }
        _ => {
            return Err(Problem::new(ErrorKind::UnknownValue { what: "option".into(), value: name.v.clone() }, name.at)
                .hint("pbrt-v4's options: `seed`, `disablepixeljitter`, `disabletexturefiltering`, `disablewavelengthjitter`, `displacementedgescale`, `msereferenceimage`, `msereferenceout`, `forcediffuse`, `pixelstats`, `wavefront`"));
        }
    }
    Ok(())
}
