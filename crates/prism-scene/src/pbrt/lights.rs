//! `LightSource` and `AreaLightSource` → the description's lights and
//! emission.
//!
//! pbrt-v4 divides every light's `scale` by `SpectrumToPhotometric` of its
//! spectrum (`lights.cpp`): for an `rgb` colour that is the luminance of the
//! colour space's illuminant alone, so in RGB the light is the colour times
//! `scale`; a `blackbody` or other spectrum becomes its colour at luminance 1
//! (`spectra`). `power` (point and spot lights) and `illuminance` (distant
//! and infinite lights) then scale to a photometric target as pbrt does,
//! counting the illuminant's luminance only. Point and spot lights fall off
//! with the squared distance; a spot light's edge is pbrt-v4's smoothstep in
//! the cosine between `coneangle − conedeltaangle` and `coneangle`, which is
//! exactly Prism's spot between `inner_angle` and `outer_angle`.

use super::Ctx;
use super::directives::{AreaLight, Builder};
use super::params::{ParamSet, Ty};
use super::spectra::{self, Use};
use crate::description::{Aim, LightDesc, LightKind, Val};
use crate::error::{ErrorKind, Problem, Res};
use prism::{Falloff, Vec3};
use std::f32::consts::PI;
use std::rc::Rc;

/// A light's spectrum parameter as RGB (default: the illuminant, white).
fn spectrum(p: &ParamSet, name: &str, ctx: &mut Ctx) -> Res<Val<Vec3>> {
    match p.find(name, &[Ty::Rgb, Ty::Spectrum, Ty::Blackbody])? {
        Some(q) => spectra::rgb(q, Use::Illuminant, &p.ctx, ctx),
        None => Ok(Val::new(Vec3::ONE, p.at.clone())),
    }
}

pub(super) fn light(b: &mut Builder, ty: Val<String>, p: ParamSet, ctx: &mut Ctx) -> Res<()> {
    let at = ty.at.clone();
    let m = b.gs.ctm;
    let scale = p.float("scale", 1.0)?;
    let index = b.lights.len();
    let name = format!("light {index} ({})", ty.v);
    let kind = match ty.v.as_str() {
        "point" | "spot" => {
            let color = spectrum(&p, "I", ctx)?;
            let from = p.point3("from", Vec3::ZERO)?;
            let power = p.float("power", -1.0)?;
            let position = Val::new(m.transform_point3a(from.v), from.at.clone());
            let (kind, k_e) = if ty.v == "point" {
                (LightKind::Point { position, falloff: Falloff::InverseSquare }, 4.0 * PI)
            } else {
                let to = p.point3("to", Vec3::Z)?;
                let cone = p.float("coneangle", 30.0)?;
                let delta = p.float("conedeltaangle", 5.0)?;
                let inner = (cone.v - delta.v).abs();
                if inner > cone.v {
                    return Err(Problem::new(
                        ErrorKind::OutOfRange(format!(
                            "`conedeltaangle` {} of {} must not exceed twice `coneangle` ({})",
                            delta.v, p.ctx, cone.v
                        )),
                        delta.at,
                    ));
                }
                let (cos_end, cos_start) = (cone.v.to_radians().cos(), inner.to_radians().cos());
                let k_e = 2.0 * PI * ((1.0 - cos_start) + (cos_start - cos_end) / 2.0);
                let dir = Val::new(m.transform_vector3a(to.v - from.v), to.at.clone());
                let kind = LightKind::Spot {
                    position,
                    aim: Aim::Direction(dir),
                    inner: Val::new(inner, delta.at),
                    outer: cone,
                    edge: prism::SpotEdge::Smoothstep,
                    falloff: Falloff::InverseSquare,
                    pattern: None,
                };
                (kind, k_e)
            };
            let s = if power.v > 0.0 { scale.v * power.v / k_e } else { scale.v };
            b.lights.push(LightDesc { ctx: name, color, intensity: Val::new(s, scale.at), kind });
            None
        }
        "distant" => {
            let color = spectrum(&p, "L", ctx)?;
            let from = p.point3("from", Vec3::ZERO)?;
            let to = p.point3("to", Vec3::Z)?;
            let e = p.float("illuminance", -1.0)?;
            let s = if e.v > 0.0 { scale.v * e.v } else { scale.v };
            let direction = Val::new(m.transform_vector3a(to.v - from.v), to.at);
            b.lights.push(LightDesc {
                ctx: name,
                color,
                intensity: Val::new(s, scale.at),
                kind: LightKind::Directional { direction },
            });
            None
        }
        "infinite" => {
            let e = p.float("illuminance", -1.0)?;
            if let Some(q) = p.find("portal", &[Ty::Point3])? {
                ctx.unsupported("an infinite light's `portal`", "no portal", &q.decl_at())?;
            }
            match p.string("filename")? {
                Some(f) => {
                    if let Some(l) = p.find("L", &[Ty::Rgb, Ty::Spectrum, Ty::Blackbody])? {
                        return Err(Problem::new(
                            ErrorKind::Conflict(format!("{} has both `L` and `filename`", p.ctx)),
                            l.decl_at(),
                        )
                        .hint("pbrt-v4 takes one of them"));
                    }
                    if e.v > 0.0 {
                        ctx.unsupported("`illuminance` of an image infinite light", "the image times `scale`", &e.at)?;
                    }
                    // pbrt-v4's image lights are equal-area octahedral maps,
                    // in the light's frame: the CTM where it is declared.
                    let file = f;
                    b.lights.push(LightDesc {
                        ctx: name,
                        color: Val::new(Vec3::ONE, at.clone()),
                        intensity: Val::new(scale.v, scale.at),
                        kind: LightKind::Environment {
                            file: Some(file),
                            transform: super::shapes::transform(m, &at),
                            mapping: prism::light::Mapping::EqualArea,
                        },
                    });
                    None
                }
                None => {
                    let color = spectrum(&p, "L", ctx)?;
                    // pbrt's illuminance target counts an upward patch lit by a uniform sky: π·L.
                    let s = if e.v > 0.0 { scale.v * e.v / PI } else { scale.v };
                    Some(Val::new(color.v * s, color.at))
                }
            }
        }
        "goniometric" | "projection" => {
            ctx.unsupported(format!("the `{}` light", ty.v), "the light is left out", &at)?;
            p.consume_all();
            None
        }
        _ => {
            return Err(Problem::new(ErrorKind::UnknownValue { what: "light type".into(), value: ty.v.clone() }, at)
                .hint("pbrt-v4's lights: `point`, `spot`, `distant`, `infinite`, `goniometric`, `projection`"));
        }
    };
    if let Some(bg) = kind {
        b.background = Some(match b.background.take() {
            Some(old) => Val::new(old.v + bg.v, bg.at),
            None => bg,
        });
    }
    p.finish(ctx)
}

/// `AreaLightSource "diffuse"`: the emission of the shapes after it.
pub(super) fn area_light(b: &mut Builder, ty: Val<String>, p: ParamSet, ctx: &mut Ctx) -> Res<()> {
    if ty.v != "diffuse" {
        return Err(Problem::new(
            ErrorKind::UnknownValue { what: "area light type".into(), value: ty.v.clone() },
            ty.at,
        )
        .hint("pbrt-v4's only area light is `diffuse`"));
    }
    let color = spectrum(&p, "L", ctx)?;
    let scale = p.float("scale", 1.0)?;
    let two_sided = p.boolean("twosided", false)?;
    if let Some(f) = p.string("filename")? {
        ctx.unsupported("an image-textured area light (`filename`)", "the constant `L`", &f.at)?;
    }
    if let Some(q) = p.opt_float("power")?
        && q.v > 0.0
    {
        // pbrt-v4 makes one light per triangle and scales each to the power by its own area.
        ctx.unsupported(
            "`power` of an area light (pbrt-v4 gives every triangle that power)",
            "`L` times `scale`",
            &q.at,
        )?;
    }
    p.finish(ctx)?;
    b.gs.area =
        Some(Rc::new(AreaLight { radiance: Val::new(color.v * scale.v, color.at), two_sided: two_sided.v, at: ty.at }));
    Ok(())
}
