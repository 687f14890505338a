//! `Texture "NAME" "spectrum"|"float" "CLASS" ...` → the description's
//! textures.
//!
//! pbrt keeps spectrum and float textures in two namespaces; Prism has one,
//! so a float texture is named `NAME (float)` there. `imagemap`,
//! `checkerboard` (2D), `constant` and `scale` (by a constant) map exactly;
//! the procedural ones do not.

use super::Ctx;
use super::directives::Builder;
use super::materials::undefined_texture;
use super::params::{ParamSet, Ty};
use super::spectra::{self, Use};
use crate::description::{SamplerDesc, TextureDesc, TextureKind, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use prism::{Vec2, Vec3};

const CLASSES: &[&str] = &[
    "bilerp",
    "checkerboard",
    "constant",
    "directionmix",
    "dots",
    "fbm",
    "imagemap",
    "marble",
    "mix",
    "ptex",
    "scale",
    "windy",
    "wrinkled",
];

pub(super) fn texture(
    b: &mut Builder,
    name: Val<String>,
    kind: Val<String>,
    class: Val<String>,
    p: ParamSet,
    ctx: &mut Ctx,
) -> Res<()> {
    let float = match kind.v.as_str() {
        "float" => true,
        "spectrum" => false,
        _ => {
            return Err(Problem::new(ErrorKind::UnknownValue { what: "texture type".into(), value: kind.v }, kind.at)
                .hint("a texture is `\"spectrum\"` or `\"float\"`"));
        }
    };
    let space = if float { &b.materials.float } else { &b.materials.spectrum };
    if space.contains_key(&name.v) {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("{} texture `{}` is defined twice", kind.v, name.v)),
            name.at,
        )
        .hint("pbrt-v4 refuses to redefine a texture: give each its own name"));
    }
    let at = class.at.clone();
    let tex_kind = match class.v.as_str() {
        "constant" => TextureKind::Constant { color: value(b, &p, "value", 1.0, float, ctx)?.0 },
        "scale" => {
            let (tex, tex_kind) = value(b, &p, "tex", 1.0, float, ctx)?;
            let s = scale(b, &p, ctx)?;
            match tex_kind {
                Some(TextureKind::Image { file, scale: uv, tint, raw, sampler }) => {
                    TextureKind::Image { file, scale: uv, tint: Val::new(tint.v * s.v, tint.at), raw, sampler }
                }
                Some(TextureKind::Checker2d { even, odd, scale: cells }) => TextureKind::Checker2d {
                    even: Val::new(even.v * s.v, even.at),
                    odd: Val::new(odd.v * s.v, odd.at),
                    scale: cells,
                },
                Some(other) => {
                    ctx.unsupported("a `scale` of this texture", "the texture unscaled", &at)?;
                    other
                }
                None => TextureKind::Constant { color: Val::new(tex.v * s.v, tex.at) },
            }
        }
        "imagemap" => {
            let (uv, _) = mapping(&p, ctx)?;
            let Some(file) = p.string("filename")? else {
                return Err(Problem::new(
                    ErrorKind::MissingKey { key: "string filename".into(), context: p.ctx.clone() },
                    at,
                ));
            };
            let s = p.float("scale", 1.0)?;
            let invert = p.boolean("invert", false)?;
            if invert.v {
                ctx.unsupported("`invert` (1 − the image)", "the image as it is", &invert.at)?;
            }
            if let Some(f) = p.string("filter")?
                && f.v != "bilinear"
            {
                ctx.notes.add(format!("texture filter `{}` rendered as Prism's bilinear lookup", f.v), f.at);
            }
            p.float("maxanisotropy", 8.0)?;
            if let Some(w) = p.string("wrap")?
                && w.v != "repeat"
            {
                ctx.unsupported(format!("texture wrap mode `{}` (Prism repeats)", w.v), "repeat", &w.at)?;
            }
            let lower = file.v.to_ascii_lowercase();
            let eight_bit = [".png", ".jpg", ".jpeg", ".tga", ".bmp", ".gif"].iter().any(|e| lower.ends_with(e));
            let default = if lower.ends_with(".png") { "sRGB" } else { "linear" };
            let enc = p.string("encoding")?;
            let encoding = enc.as_ref().map_or(default, |e| e.v.as_str());
            // Prism decodes 8-bit images from sRGB, or reads them raw (`v/255`,
            // pbrt's `linear`), and reads float images as linear.
            let raw = eight_bit && encoding == "linear";
            let ok = if eight_bit { encoding == "sRGB" || raw } else { encoding == "linear" };
            if !ok {
                let place = enc.as_ref().map_or(file.at.clone(), |e| e.at.clone());
                ctx.unsupported(
                    format!("the `{encoding}` encoding of `{}` (Prism decodes 8-bit images as sRGB, float images as linear)", file.v),
                    "decoded as Prism does",
                    &place,
                )?;
            }
            TextureKind::Image {
                file,
                scale: uv,
                tint: Val::new(Vec3::splat(s.v), s.at),
                raw,
                sampler: SamplerDesc::default(),
            }
        }
        "checkerboard" => {
            let dim = p.int("dimension", 2)?;
            if dim.v != 2 {
                ctx.unsupported(
                    "a 3D `checkerboard` (its space is the texture's transform)",
                    "a 2D checkerboard",
                    &dim.at,
                )?;
            }
            let (uv, uv_at) = mapping(&p, ctx)?;
            if uv.v.x != uv.v.y {
                ctx.unsupported("a `checkerboard` of unequal `uscale` and `vscale`", "`uscale` on both axes", &uv_at)?;
            }
            let even = value(b, &p, "tex1", 1.0, float, ctx)?;
            let odd = value(b, &p, "tex2", 0.0, float, ctx)?;
            for (v, key) in [(&even, "tex1"), (&odd, "tex2")] {
                if v.1.is_some() {
                    ctx.unsupported(
                        format!("a `checkerboard` whose `{key}` is a texture"),
                        "its constant colour",
                        &v.0.at,
                    )?;
                }
            }
            TextureKind::Checker2d { even: even.0, odd: odd.0, scale: Val::new(uv.v.x, uv.at) }
        }
        _ if CLASSES.contains(&class.v.as_str()) => {
            ctx.unsupported(format!("the `{}` texture", class.v), "grey 0.5", &at)?;
            p.consume_all();
            TextureKind::Constant { color: Val::new(Vec3::splat(0.5), at.clone()) }
        }
        _ => {
            return Err(Problem::new(
                ErrorKind::UnknownValue { what: "texture class".into(), value: class.v.clone() },
                at,
            )
            .hint(
                crate::hint::did_you_mean(&class.v, CLASSES.iter().copied())
                    .unwrap_or_else(|| format!("pbrt-v4's textures: {}", crate::hint::list(CLASSES.iter().copied()))),
            ));
        }
    };
    p.finish(ctx)?;
    let prism_name = if float { format!("{} (float)", name.v) } else { name.v.clone() };
    b.materials.textures.push(TextureDesc { name: prism_name, at: name.at, kind: tex_kind });
    let i = b.materials.textures.len() - 1;
    if float { &mut b.materials.float } else { &mut b.materials.spectrum }.insert(name.v, i);
    Ok(())
}

/// The uv mapping: `mapping` must be `uv`, the offsets 0; the scale.
fn mapping(p: &ParamSet, ctx: &mut Ctx) -> Res<(Val<Vec2>, At)> {
    if let Some(m) = p.string("mapping")?
        && m.v != "uv"
    {
        ctx.unsupported(format!("the `{}` texture mapping", m.v), "the uv mapping", &m.at)?;
        for k in ["v1", "v2"] {
            p.find(k, &[Ty::Vector3])?;
        }
    }
    let (u, v) = (p.float("uscale", 1.0)?, p.float("vscale", 1.0)?);
    for d in ["udelta", "vdelta"] {
        let x = p.float(d, 0.0)?;
        if x.v != 0.0 {
            ctx.unsupported(format!("a texture offset (`{d}`)"), "no offset", &x.at)?;
        }
    }
    let at = u.at.clone();
    Ok((Val::new(Vec2::new(u.v, v.v), at.clone()), at))
}

/// A texture's value parameter: a constant colour (or grey for a float
/// texture), or a texture defined before; then the constant and, for a
/// texture, its kind.
fn value(
    b: &Builder,
    p: &ParamSet,
    name: &str,
    default: f32,
    float: bool,
    ctx: &mut Ctx,
) -> Res<(Val<Vec3>, Option<TextureKind>)> {
    let types: &[Ty] =
        if float { &[Ty::Float, Ty::Texture] } else { &[Ty::Rgb, Ty::Spectrum, Ty::Blackbody, Ty::Texture] };
    let Some(q) = p.find(name, types)? else { return Ok((Val::new(Vec3::splat(default), p.at.clone()), None)) };
    match q.ty {
        Ty::Float => Ok((Val::new(Vec3::splat(q.nums()[0] as f32), q.at(0)), None)),
        Ty::Texture => {
            let tex = &q.strs()[0];
            let kind = if float { "float" } else { "spectrum" };
            let space = if float { &b.materials.float } else { &b.materials.spectrum };
            let Some(&i) = space.get(tex) else { return Err(undefined_texture(b, tex, kind, &p.ctx, q.at(0))) };
            match &b.materials.textures[i].kind {
                TextureKind::Constant { color } => Ok((Val::new(color.v, q.at(0)), None)),
                other => Ok((Val::new(Vec3::ONE, q.at(0)), Some(other.clone()))),
            }
        }
        _ => Ok((spectra::rgb(q, Use::Unbounded, &p.ctx, ctx)?, None)),
    }
}

/// `scale`'s factor: a float or a constant float texture.
fn scale(b: &Builder, p: &ParamSet, ctx: &mut Ctx) -> Res<Val<f32>> {
    let (v, kind) = value(b, p, "scale", 1.0, true, ctx)?;
    if kind.is_some() {
        ctx.unsupported("a `scale` texture whose factor is itself a varying texture", "factor 1", &v.at)?;
        return Ok(Val::new(1.0, v.at));
    }
    Ok(Val::new(v.v.x, v.at))
}
