//! `Material` and `MakeNamedMaterial` → the description's materials.
//!
//! pbrt-v4's materials are all two-sided: `diffuse` becomes Prism's diffuse,
//! `conductor` its conductor, `dielectric` its dielectric; roughness is
//! remapped as pbrt's `TrowbridgeReitzDistribution::RoughnessToAlpha`
//! (α = √roughness) unless `remaproughness` is false, and pbrt's
//! Trowbridge–Reitz α is the α of Prism's GGX. `coateddiffuse` and
//! `coatedconductor` become Prism's coated material, pbrt's stochastic
//! layered BSDF, with every parameter; `thindielectric`,
//! `diffusetransmission` and `mix` Prism's thin dielectric, diffuse
//! transmission and stochastic blend. The measured, hair and subsurface
//! materials have no Prism counterpart: strict mode refuses them, lenient
//! mode substitutes a diffuse one.

use super::Ctx;
use super::directives::{Builder, MatRef};
use super::params::{ParamSet, Ty};
use super::spectra::{self, Use};
use crate::description::{
    BaseDesc, CoatedConductorDesc, MaterialDesc, ParamDesc, PbrDesc, PerturbDesc, TextureDesc, TextureKind, Val,
};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::hint;
use prism::bsdf::Distribution;
use prism::material::BlendMode;
use prism::{Vec2, Vec3};
use std::collections::HashMap;

/// The index of pbrt-v4's default material, `diffuse` with reflectance 0.5.
pub(super) const DEFAULT: usize = 0;

/// A material of the file; `None` for `interface` (no surface at all).
pub(super) struct Mat {
    pub desc: Option<MaterialDesc>,
}

/// The materials and textures defined so far.
pub(super) struct Materials {
    pub list: Vec<Mat>,
    pub named: HashMap<String, usize>,
    pub textures: Vec<TextureDesc>,
    /// pbrt's two texture namespaces: name → index of `textures`.
    pub spectrum: HashMap<String, usize>,
    pub float: HashMap<String, usize>,
}

impl Materials {
    pub fn new() -> Self {
        let default = desc(
            "default diffuse".into(),
            At::Nowhere,
            BaseDesc::Color(Val::new(Vec3::splat(0.5), At::Nowhere)),
            PbrDesc::Diffuse { two_sided: true },
            Val::new(1.5, At::Nowhere),
        );
        Self {
            list: vec![Mat { desc: Some(default) }],
            named: HashMap::new(),
            textures: Vec::new(),
            spectrum: HashMap::new(),
            float: HashMap::new(),
        }
    }
}

/// `Material "TYPE" ...`: the current material.
pub(super) fn material(b: &mut Builder, ty: Val<String>, p: ParamSet, ctx: &mut Ctx) -> Res<()> {
    let name = format!("Material {} ({})", b.materials.list.len(), ty.v);
    let d = make(b, &ty, &p, name, ctx)?;
    let d = perturbation(b, d, &p, ctx)?;
    p.finish(ctx)?;
    b.materials.list.push(Mat { desc: d });
    b.gs.material = MatRef::Index(b.materials.list.len() - 1);
    Ok(())
}

/// `MakeNamedMaterial "NAME" "string type" "TYPE" ...`.
pub(super) fn named_material(b: &mut Builder, name: Val<String>, p: ParamSet, ctx: &mut Ctx) -> Res<()> {
    if b.materials.named.contains_key(&name.v) {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("named material `{}` is defined twice", name.v)),
            name.at,
        )
        .hint("pbrt-v4 refuses a second `MakeNamedMaterial` of a name: give each its own name"));
    }
    let Some(ty) = p.string("type")? else {
        return Err(Problem::new(ErrorKind::MissingKey { key: "string type".into(), context: p.ctx.clone() }, name.at)
            .hint("a named material gives its type: \"string type\" \"diffuse\""));
    };
    let d = make(b, &ty, &p, name.v.clone(), ctx)?;
    let d = perturbation(b, d, &p, ctx)?;
    p.finish(ctx)?;
    b.materials.list.push(Mat { desc: d });
    b.materials.named.insert(name.v, b.materials.list.len() - 1);
    Ok(())
}

/// pbrt-v4's `normalmap` (an image of tangent-space normals, read linear,
/// as pbrt reads it) and `displacement` (a float texture, bump mapping) on
/// any material: Prism's `normal_map` and `bump_map` (scale 1, the
/// displacement in scene units along the normal), shaded as Mitsuba shades
/// them (`docs/pbrt.md` says how that differs from pbrt).
fn perturbation(b: &mut Builder, d: Option<MaterialDesc>, p: &ParamSet, ctx: &mut Ctx) -> Res<Option<MaterialDesc>> {
    let normal = p.string("normalmap")?;
    if let Some(m) = &d
        && matches!(m.pbr, Some(PbrDesc::Blend { .. }))
    {
        // pbrt-v4 reads every material's `normalmap` but gives a mix none,
        // and a mix's `displacement` is an unused parameter.
        if let Some(n) = normal {
            ctx.notes.add("the `normalmap` of a `mix` ignored (as pbrt-v4 ignores it)".into(), n.at);
        }
        return Ok(d);
    }
    let displacement = p.find("displacement", &[Ty::Float, Ty::Texture])?;
    let Some(mut m) = d else { return Ok(None) };
    if let Some(file) = normal {
        if let Some(q) = displacement {
            ctx.unsupported("`displacement` beside a `normalmap`", "the normal map alone", &q.decl_at())?;
        }
        let name = format!("normalmap {}", file.v);
        if !b.materials.textures.iter().any(|t| t.name == name) {
            let at = file.at.clone();
            let kind = TextureKind::Image {
                file,
                scale: Val::new(Vec2::ONE, at.clone()),
                tint: Val::new(Vec3::ONE, at.clone()),
                raw: true,
                sampler: crate::description::SamplerDesc::default(),
            };
            b.materials.textures.push(TextureDesc { name: name.clone(), at: at.clone(), kind });
        }
        let at = b.materials.textures.iter().find(|t| t.name == name).map(|t| t.at.clone()).unwrap_or(m.at.clone());
        m.perturb = Some(PerturbDesc::NormalMap(ParamDesc::Texture(Val::new(name, at))));
    } else if let Some(q) = displacement
        && q.ty == Ty::Texture
    {
        let tex = &q.strs()[0];
        let Some(&i) = b.materials.float.get(tex) else {
            return Err(undefined_texture(b, tex, "float", &p.ctx, q.at(0)));
        };
        let height = ParamDesc::Texture(Val::new(b.materials.textures[i].name.clone(), q.at(0)));
        m.perturb = Some(PerturbDesc::BumpMap { height, scale: Val::new(1.0, q.at(0)) });
    }
    Ok(Some(m))
}

pub(super) fn desc(name: String, at: At, base: BaseDesc, pbr: PbrDesc, ior: Val<f32>) -> MaterialDesc {
    MaterialDesc::physical(name, at, base, ior, pbr)
}

const TYPES: &[&str] = &[
    "diffuse",
    "conductor",
    "dielectric",
    "coateddiffuse",
    "coatedconductor",
    "thindielectric",
    "diffusetransmission",
    "mix",
    "measured",
    "hair",
    "subsurface",
    "interface",
];

fn make(b: &Builder, ty: &Val<String>, p: &ParamSet, name: String, ctx: &mut Ctx) -> Res<Option<MaterialDesc>> {
    let at = ty.at.clone();
    let grey = |v: f32| BaseDesc::Color(Val::new(Vec3::splat(v), at.clone()));
    let one = |at: &At| ParamDesc::Value(Val::new(Vec3::ONE, at.clone()));
    let ior_default = Val::new(1.5, at.clone());
    let substitute = |ctx: &mut Ctx, by: &str| {
        ctx.unsupported(format!("the `{}` material", ty.v), &format!("rendered as Prism's {by}"), &at)?;
        p.consume_all();
        Ok::<(), Problem>(())
    };
    let d = match ty.v.as_str() {
        "interface" | "none" | "" => return Ok(None),
        "diffuse" => {
            let base = base(b, p, "reflectance", 0.5, ctx)?;
            desc(name, at, base, PbrDesc::Diffuse { two_sided: true }, ior_default)
        }
        "conductor" => {
            let (eta, k) = conductor(b, p, "eta", "k", "reflectance", ctx)?;
            let (alpha, alpha_v) = alpha(b, p, "", ctx)?;
            let pbr = PbrDesc::Conductor {
                eta,
                k,
                specular: one(&at),
                alpha,
                alpha_v,
                distribution: Distribution::Ggx,
                two_sided: true,
            };
            desc(name, at.clone(), grey(0.8), pbr, ior_default)
        }
        "dielectric" => {
            let eta = eta(p, "eta", ctx)?;
            let (alpha, alpha_v) = alpha(b, p, "", ctx)?;
            let pbr = PbrDesc::Dielectric {
                ext_ior: Val::new(1.0, at.clone()),
                alpha,
                alpha_v,
                distribution: Distribution::Ggx,
                reflectance: one(&at),
                transmittance: one(&at),
            };
            desc(name, at.clone(), grey(0.8), pbr, eta)
        }
        // pbrt-v4's ThinDielectricBxDF: a sheet of index `eta` in vacuum.
        "thindielectric" => {
            let eta = eta(p, "eta", ctx)?;
            let pbr = PbrDesc::ThinDielectric {
                ext_ior: Val::new(1.0, at.clone()),
                reflectance: one(&at),
                transmittance: one(&at),
            };
            desc(name, at.clone(), grey(0.8), pbr, eta)
        }
        "coateddiffuse" => {
            let base = base(b, p, "reflectance", 0.5, ctx)?;
            let eta = eta(p, "eta", ctx)?;
            let (alpha, alpha_v) = alpha(b, p, "", ctx)?;
            if alpha_v.is_some() {
                ctx.unsupported("anisotropic roughness on `coateddiffuse`", "the roughness along u", &at)?;
            }
            let pbr = coated(b, p, None, alpha, ctx)?;
            desc(name, at, base, pbr, eta)
        }
        "coatedconductor" => {
            let coat_eta = eta(p, "interface.eta", ctx)?;
            let (m_eta, m_k) = conductor(b, p, "conductor.eta", "conductor.k", "reflectance", ctx)?;
            let (metal_alpha, metal_v) = alpha(b, p, "conductor.", ctx)?;
            let (coat_alpha, coat_v) = alpha(b, p, "interface.", ctx)?;
            if metal_v.is_some() || coat_v.is_some() {
                ctx.unsupported("anisotropic roughness on `coatedconductor`", "the roughness along u", &at)?;
            }
            let metal = CoatedConductorDesc { eta: m_eta, k: m_k, alpha: metal_alpha };
            let pbr = coated(b, p, Some(Box::new(metal)), coat_alpha, ctx)?;
            desc(name, at.clone(), grey(0.8), pbr, coat_eta)
        }
        // pbrt-v4's DiffuseTransmissionBxDF, its albedos `scale` times the
        // textures, clamped to [0, 1].
        "diffusetransmission" => {
            let base = base(b, p, "reflectance", 0.25, ctx)?;
            let transmittance = spectrum(b, p, "transmittance", Use::Albedo, ctx)?
                .unwrap_or_else(|| ParamDesc::Value(Val::new(Vec3::splat(0.25), p.at.clone())));
            let scale = p.float("scale", 1.0)?;
            desc(name, at, base, PbrDesc::DiffuseTransmission { transmittance, scale }, ior_default)
        }
        // One of two named materials at each hit, the second with
        // probability `amount` (pbrt-v4's MixMaterial::ChooseMaterial).
        "mix" => {
            let Some(q) = p.find("materials", &[Ty::String])? else {
                return Err(Problem::new(
                    ErrorKind::MissingKey { key: "string materials".into(), context: p.ctx.clone() },
                    at,
                )
                .hint("a mix names two materials: \"string materials\" [\"first\" \"second\"]"));
            };
            if q.strs().len() != 2 {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("`mix` names {} materials", q.strs().len())),
                    q.all_at(),
                )
                .hint("pbrt-v4 requires two values for \"string materials\""));
            }
            let names: Vec<Val<String>> =
                q.strs().iter().enumerate().map(|(i, n)| Val::new(n.clone(), q.at(i))).collect();
            for n in &names {
                if let Some(&i) = b.materials.named.get(&n.v)
                    && b.materials.list[i].desc.is_none()
                {
                    return Err(Problem::new(
                        ErrorKind::Conflict(format!("the `interface` material `{}` cannot be mixed", n.v)),
                        n.at.clone(),
                    )
                    .hint("pbrt-v4 refuses it too: an interface has no surface to mix"));
                }
            }
            let materials: [Val<String>; 2] = names.try_into().expect("two names");
            let pbr = PbrDesc::Blend { materials, weight: float(b, p, "amount", 0.5)?, mode: BlendMode::Stochastic };
            desc(name, at.clone(), grey(0.8), pbr, ior_default)
        }
        "measured" | "hair" | "subsurface" => {
            substitute(ctx, "diffuse (its reflectance, or grey 0.5)")?;
            let base = match p.find("reflectance", &[Ty::Rgb, Ty::Spectrum, Ty::Blackbody, Ty::Texture])? {
                Some(_) => base(b, p, "reflectance", 0.5, ctx)?,
                None => grey(0.5),
            };
            desc(name, at, base, PbrDesc::Diffuse { two_sided: true }, ior_default)
        }
        _ => {
            return Err(Problem::new(
                ErrorKind::UnknownValue { what: "material type".into(), value: ty.v.clone() },
                at,
            )
            .hint(
                hint::did_you_mean(&ty.v, TYPES.iter().copied())
                    .unwrap_or_else(|| format!("pbrt-v4's materials: {}", hint::list(TYPES.iter().copied()))),
            ));
        }
    };
    Ok(Some(d))
}

/// A spectrum parameter that may name a texture.
fn spectrum(b: &Builder, p: &ParamSet, name: &str, use_: Use, ctx: &mut Ctx) -> Res<Option<ParamDesc>> {
    let Some(q) = p.find(name, &[Ty::Rgb, Ty::Spectrum, Ty::Blackbody, Ty::Texture])? else { return Ok(None) };
    if q.ty == Ty::Texture {
        let tex = &q.strs()[0];
        return match b.materials.spectrum.get(tex) {
            Some(&i) => Ok(Some(ParamDesc::Texture(Val::new(b.materials.textures[i].name.clone(), q.at(0))))),
            None => Err(undefined_texture(b, tex, "spectrum", &p.ctx, q.at(0))),
        };
    }
    Ok(Some(ParamDesc::Value(spectra::rgb(q, use_, &p.ctx, ctx)?)))
}

pub(super) fn undefined_texture(b: &Builder, name: &str, kind: &str, ctx: &str, at: At) -> Problem {
    let space = if kind == "float" { &b.materials.float } else { &b.materials.spectrum };
    let mut names: Vec<&str> = space.keys().map(String::as_str).collect();
    names.sort_unstable();
    let other = if kind == "float" { &b.materials.spectrum } else { &b.materials.float };
    let hint = if other.contains_key(name) {
        format!(
            "`{name}` is a {} texture; this parameter takes a {kind} one",
            if kind == "float" { "spectrum" } else { "float" }
        )
    } else {
        hint::did_you_mean(name, names.iter().copied()).unwrap_or_else(|| {
            format!("textures are defined with `Texture \"{name}\" \"{kind}\" ...` before they are used")
        })
    };
    Problem::new(
        ErrorKind::Undefined { what: format!("{kind} texture"), name: name.to_owned(), context: ctx.to_owned() },
        at,
    )
    .hint(hint)
}

fn base(b: &Builder, p: &ParamSet, name: &str, default: f32, ctx: &mut Ctx) -> Res<BaseDesc> {
    Ok(match spectrum(b, p, name, Use::Albedo, ctx)? {
        Some(ParamDesc::Value(v)) => BaseDesc::Color(v),
        Some(ParamDesc::Texture(t)) => BaseDesc::Texture(t),
        None => BaseDesc::Color(Val::new(Vec3::splat(default), p.at.clone())),
    })
}

/// A conductor's complex index: `eta` and `k` (default pbrt's copper), or
/// the `reflectance` form (η = 1, k = 2√r / √(1 − r), as pbrt-v4 does).
fn conductor(b: &Builder, p: &ParamSet, eta: &str, k: &str, refl: &str, ctx: &mut Ctx) -> Res<(ParamDesc, ParamDesc)> {
    let e = spectrum(b, p, eta, Use::Unbounded, ctx)?;
    let kk = spectrum(b, p, k, Use::Unbounded, ctx)?;
    let r = spectrum(b, p, refl, Use::Albedo, ctx)?;
    let copper = prism::bsdf::metal("Cu").expect("Prism has copper");
    let at = p.at.clone();
    match r {
        Some(_) if e.is_some() || kk.is_some() => Err(Problem::new(
            ErrorKind::Conflict(format!("{} has both `{refl}` and `{eta}`/`{k}`", p.ctx)),
            p.find(refl, &[Ty::Rgb, Ty::Spectrum, Ty::Blackbody, Ty::Texture])?.map_or(at, |q| q.decl_at()),
        )
        .hint("a conductor is given by its complex index (`eta`, `k`) or by its `reflectance`, not both")),
        Some(ParamDesc::Value(r)) => {
            let c = r.v.clamp(Vec3::ZERO, Vec3::splat(0.9999));
            let k = 2.0 * c.powf(0.5) / (Vec3::ONE - c).powf(0.5);
            Ok((ParamDesc::Value(Val::new(Vec3::ONE, r.at.clone())), ParamDesc::Value(Val::new(k, r.at))))
        }
        Some(ParamDesc::Texture(t)) => {
            ctx.unsupported(format!("a textured conductor `{refl}`"), "copper", &t.at)?;
            Ok((ParamDesc::Value(Val::new(copper.0, at.clone())), ParamDesc::Value(Val::new(copper.1, at))))
        }
        None => Ok((
            e.unwrap_or_else(|| ParamDesc::Value(Val::new(copper.0, at.clone()))),
            kk.unwrap_or_else(|| ParamDesc::Value(Val::new(copper.1, at))),
        )),
    }
}

/// The layered coat of `coateddiffuse` and `coatedconductor` (pbrt-v4's
/// `LayeredBxDF`), with pbrt's defaults: `thickness` 0.01, `albedo` 0, `g`
/// 0, `maxdepth` 10, `nsamples` 1; two-sided as every pbrt material.
fn coated(
    b: &Builder,
    p: &ParamSet,
    conductor: Option<Box<CoatedConductorDesc>>,
    alpha: ParamDesc,
    ctx: &mut Ctx,
) -> Res<PbrDesc> {
    let albedo = spectrum(b, p, "albedo", Use::Albedo, ctx)?
        .unwrap_or_else(|| ParamDesc::Value(Val::new(Vec3::ZERO, p.at.clone())));
    Ok(PbrDesc::Coated {
        conductor,
        alpha,
        thickness: float(b, p, "thickness", 0.01)?,
        albedo,
        g: float(b, p, "g", 0.0)?,
        max_depth: p.int("maxdepth", 10)?,
        samples: p.int("nsamples", 1)?,
        two_sided: true,
    })
}

/// A float parameter that may name a float texture.
fn float(b: &Builder, p: &ParamSet, name: &str, default: f32) -> Res<ParamDesc> {
    let Some(q) = p.find(name, &[Ty::Float, Ty::Texture])? else {
        return Ok(ParamDesc::Value(Val::new(Vec3::splat(default), p.at.clone())));
    };
    if q.ty == Ty::Float {
        return Ok(ParamDesc::Value(Val::new(Vec3::splat(q.nums()[0] as f32), q.at(0))));
    }
    let tex = &q.strs()[0];
    match b.materials.float.get(tex) {
        Some(&i) => Ok(ParamDesc::Texture(Val::new(b.materials.textures[i].name.clone(), q.at(0)))),
        None => Err(undefined_texture(b, tex, "float", &p.ctx, q.at(0))),
    }
}

/// A dielectric's `eta` (or a coat's `interface.eta`): a float, or a
/// spectrum (a named glass: its index at 550 nm, without pbrt's dispersion).
fn eta(p: &ParamSet, key: &str, ctx: &mut Ctx) -> Res<Val<f32>> {
    let Some(q) = p.find(key, &[Ty::Float, Ty::Spectrum, Ty::Rgb, Ty::Blackbody])? else {
        return Ok(Val::new(1.5, p.at.clone()));
    };
    let at = q.all_at();
    Ok(match q.ty {
        Ty::Float => Val::new(q.nums()[0] as f32, q.at(0)),
        Ty::Spectrum if !q.strs().is_empty() => match spectra::glass(&q.strs()[0]) {
            Some(v) => {
                ctx.notes.add(
                    format!("`{}` rendered with its index at 550 nm ({v}), without dispersion", q.strs()[0]),
                    at.clone(),
                );
                Val::new(v, at)
            }
            None => {
                ctx.unsupported(format!("the spectrum `{}` as an index of refraction", q.strs()[0]), "eta 1.5", &at)?;
                Val::new(1.5, at)
            }
        },
        _ => {
            let nums = q.nums();
            let constant = match q.ty {
                Ty::Spectrum => nums.chunks(2).all(|c| c[1] == nums[1]).then_some(nums[1] as f32),
                Ty::Rgb => (nums[0] == nums[1] && nums[1] == nums[2]).then_some(nums[0] as f32),
                _ => None,
            };
            match constant {
                Some(v) => Val::new(v, at),
                None => {
                    ctx.unsupported("a wavelength-dependent `eta` (dispersion)", "eta 1.5", &at)?;
                    Val::new(1.5, at)
                }
            }
        }
    })
}

/// GGX α from `{prefix}roughness` / `uroughness` / `vroughness` and
/// `remaproughness`, as pbrt-v4's materials read them.
fn alpha(b: &Builder, p: &ParamSet, prefix: &str, ctx: &mut Ctx) -> Res<(ParamDesc, Option<ParamDesc>)> {
    let remap = p.boolean("remaproughness", true)?;
    let rough = |name: &str| -> Res<Option<(Result<f32, String>, At)>> {
        let Some(q) = p.find(name, &[Ty::Float, Ty::Texture])? else { return Ok(None) };
        Ok(Some(match q.ty {
            Ty::Float => (Ok(q.nums()[0] as f32), q.at(0)),
            _ => {
                let tex = &q.strs()[0];
                let Some(&i) = b.materials.float.get(tex) else {
                    return Err(undefined_texture(b, tex, "float", &p.ctx, q.at(0)));
                };
                (Err(b.materials.textures[i].name.clone()), q.at(0))
            }
        }))
    };
    let r = rough(&format!("{prefix}roughness"))?;
    let u = rough(&format!("{prefix}uroughness"))?.or_else(|| r.clone());
    let v = rough(&format!("{prefix}vroughness"))?.or_else(|| r.clone());
    let (u, v) = (u.unwrap_or((Ok(0.0), p.at.clone())), v.unwrap_or((Ok(0.0), p.at.clone())));
    let mut one = |(x, at): (Result<f32, String>, At)| -> Res<ParamDesc> {
        match x {
            Ok(x) if x < 0.0 => {
                Err(Problem::new(ErrorKind::OutOfRange(format!("roughness must be >= 0, found {x}")), at))
            }
            // pbrt-v4's TrowbridgeReitzDistribution::RoughnessToAlpha: √r.
            Ok(x) => Ok(ParamDesc::Value(Val::new(Vec3::splat(if remap.v { x.sqrt() } else { x }), at))),
            Err(t) if !remap.v => Ok(ParamDesc::Texture(Val::new(t, at))),
            Err(_) => {
                ctx.unsupported(
                    "a roughness texture that is remapped (Prism reads α from a texture as it is)",
                    "roughness 0",
                    &at,
                )?;
                Ok(ParamDesc::Value(Val::new(Vec3::ZERO, at)))
            }
        }
    };
    // pbrt's α_x runs along dp/du, as Prism's `alpha` (and Mitsuba's `alpha_u`).
    let same = u.0 == v.0;
    let alpha_u = one(u)?;
    let alpha_v = if same { None } else { Some(one(v)?) };
    Ok((alpha_u, alpha_v))
}
