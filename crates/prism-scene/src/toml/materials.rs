//! `[textures.NAME]` and `[materials.NAME]`.

use super::reader::{self, Table};
use crate::description::{
    AlphaDesc, BaseDesc, CoatedConductorDesc, IMAGE_FILTERS, ImageFilter, LayersDesc, MaterialDesc,
    MetallicRoughnessDesc, ParamDesc, PbrDesc, PerturbDesc, PrincipledDesc, PrincipledThinDesc, SamplerDesc,
    TextureDesc, TextureKind, VolumeDesc, WRAPS,
};
use crate::error::{ErrorKind, Problem, Res};
use prism::bsdf::Distribution;
use prism::material::{AlphaMode, BlendMode};
use prism::{Phong, Vec2, Vec3};

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Constant,
    Checker2d,
    Checker3d,
    Image,
    ImageAlpha,
    Attribute,
}

const KINDS: &[(&str, Kind)] = &[
    ("constant", Kind::Constant),
    ("checker2d", Kind::Checker2d),
    ("checker3d", Kind::Checker3d),
    ("image", Kind::Image),
    ("image_alpha", Kind::ImageAlpha),
    ("mesh_attribute", Kind::Attribute),
];

fn keys(k: Kind) -> &'static [&'static str] {
    match k {
        Kind::Constant => &["type", "color"],
        Kind::Checker2d | Kind::Checker3d => &["type", "even", "odd", "scale"],
        Kind::Image => &["type", "file", "scale", "tint", "raw", "wrap", "filter", "uv_set", "offset", "rotation"],
        Kind::ImageAlpha => &["type", "file", "scale", "tint"],
        Kind::Attribute => &["type", "attribute", "scale"],
    }
}

pub(super) fn texture(name: &str, t: &Table) -> Res<TextureDesc> {
    if !t.has("type") {
        t.allow(
            &[
                "type",
                "color",
                "even",
                "odd",
                "scale",
                "file",
                "tint",
                "raw",
                "attribute",
                "wrap",
                "filter",
                "uv_set",
                "offset",
                "rotation",
            ],
            |_| None,
        )?;
    }
    let kind = t.req("type", |f| reader::choice(f, "texture type", KINDS))?.v;
    t.allow(keys(kind), |key| {
        let owner = KINDS.iter().find(|(_, k)| keys(*k).contains(&key))?;
        Some(format!(
            "`{key}` belongs to `{}` textures; this one takes {}",
            owner.0,
            crate::hint::list(keys(kind).iter().copied())
        ))
    })?;
    let checker = || -> Res<_> {
        Ok((t.req("even", reader::color)?, t.req("odd", reader::color)?, t.or("scale", 1.0, reader::number)?))
    };
    let kind = match kind {
        Kind::Constant => TextureKind::Constant { color: t.req("color", reader::color)? },
        Kind::Checker2d => {
            let (even, odd, scale) = checker()?;
            TextureKind::Checker2d { even, odd, scale }
        }
        Kind::Checker3d => {
            let (even, odd, scale) = checker()?;
            TextureKind::Checker3d { even, odd, scale }
        }
        Kind::Image => TextureKind::Image {
            file: t.req("file", reader::string)?,
            scale: t.or("scale", Vec2::ONE, reader::vec2)?,
            tint: t.or("tint", Vec3::ONE, reader::color)?,
            raw: t.or("raw", false, reader::boolean)?.v,
            sampler: sampler(t)?,
        },
        Kind::ImageAlpha => TextureKind::ImageAlpha {
            file: t.req("file", reader::string)?,
            scale: t.or("scale", Vec2::ONE, reader::vec2)?,
            tint: t.or("tint", Vec3::ONE, reader::color)?,
        },
        Kind::Attribute => TextureKind::Attribute {
            attribute: t.or("attribute", "vertex_color".to_owned(), reader::string)?,
            scale: t.or("scale", 1.0, reader::number)?,
        },
    };
    Ok(TextureDesc { name: name.to_owned(), at: t.at(), kind })
}

/// An image texture's sampling keys.
fn sampler(t: &Table) -> Res<SamplerDesc> {
    let wrap = t.opt("wrap", |f| {
        let one = |f: &reader::Field| reader::choice(f, "wrap mode", WRAPS);
        if f.node.get_ref().as_str().is_some() {
            return Ok([one(f)?; 2]);
        }
        let both = f.elements("a wrap mode or an array of two (u, v)")?;
        match both.as_slice() {
            [u, v] => Ok([one(u)?, one(v)?]),
            _ => Err(f.wrong("a wrap mode or an array of two (u, v)")),
        }
    })?;
    Ok(SamplerDesc {
        wrap: wrap.map_or([prism::Wrap::Repeat; 2], |w| w.v),
        filter: t.or("filter", ImageFilter::Bilinear, |f| reader::choice(f, "image filter", IMAGE_FILTERS))?.v,
        uv_set: t.opt("uv_set", reader::integer)?,
        offset: t.opt("offset", reader::vec2)?,
        rotation: t.opt("rotation", reader::number)?,
    })
}

#[derive(Clone, Copy, PartialEq)]
enum MatKind {
    Phong,
    Diffuse,
    Conductor,
    Dielectric,
    Plastic,
    CoatedDiffuse,
    CoatedConductor,
    Principled,
    PrincipledThin,
    ThinDielectric,
    DiffuseTransmission,
    Blend,
    MetallicRoughness,
}

const MATERIAL_KINDS: &[(&str, MatKind)] = &[
    ("phong", MatKind::Phong),
    ("diffuse", MatKind::Diffuse),
    ("conductor", MatKind::Conductor),
    ("dielectric", MatKind::Dielectric),
    ("plastic", MatKind::Plastic),
    ("coated_diffuse", MatKind::CoatedDiffuse),
    ("coated_conductor", MatKind::CoatedConductor),
    ("principled", MatKind::Principled),
    ("principled_thin", MatKind::PrincipledThin),
    ("thin_dielectric", MatKind::ThinDielectric),
    ("diffuse_transmission", MatKind::DiffuseTransmission),
    ("blend", MatKind::Blend),
    ("metallic_roughness", MatKind::MetallicRoughness),
];

/// The keys every physically based material takes besides its own: the
/// wrappers (a mask's opacity, a normal or bump map) and emission.
const PHYSICAL_KEYS: &[&str] = &["opacity", "normal_map", "bump_map", "bump_scale", "emission", "emission_two_sided"];

/// The keys of alpha coverage, which every material takes.
const ALPHA_KEYS: &[&str] = &["alpha_coverage", "alpha_mode", "alpha_cutoff"];

const ALPHA_MODES: &[(&str, AlphaMode)] =
    &[("opaque", AlphaMode::Opaque), ("mask", AlphaMode::Mask), ("blend", AlphaMode::Blend)];

/// Every key a material of kind `k` takes.
fn material_keys(k: MatKind) -> Vec<&'static str> {
    let mut keys = own_keys(k).to_vec();
    if k != MatKind::Phong {
        keys.extend_from_slice(PHYSICAL_KEYS);
    }
    keys.extend_from_slice(ALPHA_KEYS);
    keys
}

/// `alpha_coverage` with its `alpha_mode` (`blend` by default) and, for
/// `mask`, its `alpha_cutoff` (0.5 by default).
fn alpha(name: &str, t: &Table) -> Res<Option<AlphaDesc>> {
    let coverage = t.opt("alpha_coverage", reader::param)?;
    let mode = t.opt("alpha_mode", |f| reader::choice(f, "alpha mode", ALPHA_MODES))?;
    let Some(coverage) = coverage else {
        if let Some(span) = t.key_span("alpha_mode").or(t.key_span("alpha_cutoff")) {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("material `{name}` has an alpha mode or cutoff without `alpha_coverage`")),
                t.src(span),
            )
            .hint("`alpha_coverage` gives where the surface is (a number or a texture, e.g. an `image_alpha`)"));
        }
        return Ok(None);
    };
    let mode = mode.unwrap_or_else(|| crate::description::Val::new(AlphaMode::Blend, coverage.at.clone()));
    let cutoff = t.opt("alpha_cutoff", reader::number)?;
    if mode.v != AlphaMode::Mask
        && let Some(span) = t.key_span("alpha_cutoff")
    {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("material `{name}` has `alpha_cutoff` but its alpha mode is not `mask`")),
            t.src(span),
        ));
    }
    Ok(Some(AlphaDesc { coverage: coverage.v, mode, cutoff }))
}

/// The keys of kind `k` alone (a Phong material lists its emission itself).
fn own_keys(k: MatKind) -> &'static [&'static str] {
    match k {
        MatKind::Phong => &[
            "type",
            "color",
            "texture",
            "ka",
            "kd",
            "ks",
            "exponent",
            "blinn",
            "kr",
            "kt",
            "ior",
            "fresnel",
            "casts_shadow",
            "emission",
            "emission_two_sided",
        ],
        MatKind::Diffuse => &["type", "color", "texture", "two_sided"],
        MatKind::Conductor => {
            &["type", "metal", "eta", "k", "specular", "alpha", "alpha_v", "distribution", "two_sided"]
        }
        MatKind::Dielectric => &[
            "type",
            "ior",
            "ext_ior",
            "alpha",
            "alpha_v",
            "distribution",
            "specular_reflectance",
            "specular_transmittance",
        ],
        MatKind::Plastic => &[
            "type",
            "color",
            "texture",
            "specular",
            "ior",
            "ext_ior",
            "alpha",
            "distribution",
            "nonlinear",
            "two_sided",
        ],
        MatKind::Principled => &[
            "type",
            "color",
            "texture",
            "roughness",
            "anisotropic",
            "metallic",
            "spec_trans",
            "spec_tint",
            "sheen",
            "sheen_tint",
            "flatness",
            "clearcoat",
            "clearcoat_gloss",
            "eta",
            "diffuse_reflectance_sampling_rate",
            "main_specular_sampling_rate",
            "clearcoat_sampling_rate",
        ],
        MatKind::PrincipledThin => &[
            "type",
            "color",
            "texture",
            "roughness",
            "anisotropic",
            "spec_trans",
            "eta",
            "spec_tint",
            "sheen",
            "sheen_tint",
            "flatness",
            "diff_trans",
            "specular_reflectance_sampling_rate",
            "specular_transmittance_sampling_rate",
            "diffuse_reflectance_sampling_rate",
            "diffuse_transmittance_sampling_rate",
        ],
        MatKind::MetallicRoughness => &[
            "type",
            "color",
            "texture",
            "metallic",
            "roughness",
            "transmission",
            "ior",
            "vertex_color",
            "emission_texture",
            "normal_scale",
            "specular",
            "specular_color",
            "sheen_color",
            "sheen_roughness",
            "clearcoat",
            "clearcoat_roughness",
            "clearcoat_normal_map",
            "clearcoat_normal_scale",
            "unlit",
            "volume",
            "attenuation_color",
            "attenuation_distance",
        ],
        MatKind::ThinDielectric => &["type", "ior", "ext_ior", "specular_reflectance", "specular_transmittance"],
        MatKind::DiffuseTransmission => &["type", "color", "texture", "transmittance", "scale"],
        MatKind::Blend => &["type", "materials", "weight", "mode"],
        MatKind::CoatedDiffuse => &[
            "type",
            "color",
            "texture",
            "ior",
            "alpha",
            "thickness",
            "albedo",
            "g",
            "max_depth",
            "samples",
            "two_sided",
        ],
        MatKind::CoatedConductor => &[
            "type",
            "metal",
            "eta",
            "k",
            "conductor_alpha",
            "ior",
            "alpha",
            "thickness",
            "albedo",
            "g",
            "max_depth",
            "samples",
            "two_sided",
        ],
    }
}

/// A metallic-roughness material's `volume` and its attenuation keys, which
/// mean nothing without it.
fn volume(name: &str, t: &Table) -> Res<Option<VolumeDesc>> {
    if !t.or("volume", false, reader::boolean)?.v {
        if let Some(span) = t.key_span("attenuation_color").or_else(|| t.key_span("attenuation_distance")) {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("material `{name}` has an attenuation without `volume = true`")),
                t.src(span),
            )
            .hint("the attenuation is that of the volume the surface bounds: add `volume = true`"));
        }
        return Ok(None);
    }
    Ok(Some(VolumeDesc {
        attenuation_color: t.or("attenuation_color", Vec3::ONE, reader::color)?,
        attenuation_distance: t.opt("attenuation_distance", reader::number)?,
    }))
}

pub(super) fn material(name: &str, t: &Table) -> Res<MaterialDesc> {
    let kind = t.or("type", MatKind::Phong, |f| reader::choice(f, "material type", MATERIAL_KINDS))?.v;
    let kind_name = MATERIAL_KINDS.iter().find(|(_, k)| *k == kind).map_or("?", |(n, _)| *n);
    t.allow(&material_keys(kind), |key| {
        let owners: Vec<&str> =
            MATERIAL_KINDS.iter().filter(|(_, k)| material_keys(*k).contains(&key)).map(|(n, _)| *n).collect();
        (!owners.is_empty()).then(|| {
            format!(
                "`{key}` is a key of {} materials; a {kind_name} material takes {}",
                crate::hint::list(owners),
                crate::hint::list(material_keys(kind).iter().copied())
            )
        })
    })?;
    let d = Phong::default();
    let grey = match kind {
        MatKind::Plastic | MatKind::CoatedDiffuse | MatKind::Principled | MatKind::PrincipledThin => 0.5,
        // glTF's baseColorFactor.
        MatKind::MetallicRoughness => 1.0,
        // pbrt-v4's default reflectance.
        MatKind::DiffuseTransmission => 0.25,
        _ => 0.8,
    };
    let base = match (t.opt("color", reader::color)?, t.opt("texture", reader::string)?) {
        (Some(_), Some(_)) => {
            let (c, x) = (t.key_span("color").unwrap(), t.key_span("texture").unwrap());
            return Err(Problem::new(
                ErrorKind::Conflict(format!("material `{name}` has both `color` and `texture`")),
                t.src(if c.start > x.start { c } else { x }),
            )
            .hint("a material's base colour comes from one of them; remove the other"));
        }
        (Some(c), None) => BaseDesc::Color(c),
        (None, Some(x)) => BaseDesc::Texture(x),
        (None, None) => BaseDesc::Color(crate::description::Val::new(Vec3::splat(grey), t.at())),
    };
    let flag = |key: &str, default: bool| Ok(t.or(key, default, reader::boolean)?.v);
    let param = |key: &str, default: f32| -> Res<ParamDesc> {
        Ok(t.opt(key, reader::param)?
            .map(|p| p.v)
            .unwrap_or_else(|| ParamDesc::Value(crate::description::Val::new(Vec3::splat(default), t.at()))))
    };
    let distribution = || Ok(t.or("distribution", Distribution::default(), reader::named)?.v);
    let rate = |key: &str| t.or(key, 1.0, reader::number);
    let ior_default = match kind {
        MatKind::Plastic => 1.49,
        MatKind::CoatedDiffuse | MatKind::CoatedConductor => 1.5,
        _ => d.ior,
    };
    if let Some(span) = t.key_span("emission_texture").filter(|_| !t.has("emission")) {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("material `{name}` has `emission_texture` without `emission`")),
            t.src(span),
        )
        .hint("the texture multiplies the emission: give `emission` too (e.g. `emission = 1.0`)"));
    }
    if kind == MatKind::MetallicRoughness
        && flag("unlit", false)?
        && let Some(span) = t.key_span("emission").or_else(|| t.key_span("emission_texture"))
    {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("material `{name}` is `unlit` and has an emission")),
            t.src(span),
        )
        .hint("an unlit material emits its base colour (`color` or `texture`): remove the emission"));
    }
    let pbr = match kind {
        MatKind::Phong => None,
        MatKind::Diffuse => Some(PbrDesc::Diffuse { two_sided: flag("two_sided", false)? }),
        MatKind::Conductor => {
            let (eta, k) = metal(name, t, &param)?;
            Some(PbrDesc::Conductor {
                eta,
                k,
                specular: param("specular", 1.0)?,
                alpha: param("alpha", 0.0)?,
                alpha_v: t.opt("alpha_v", reader::param)?.map(|p| p.v),
                distribution: distribution()?,
                two_sided: flag("two_sided", false)?,
            })
        }
        MatKind::Dielectric => Some(PbrDesc::Dielectric {
            ext_ior: t.or("ext_ior", 1.0, reader::number)?,
            alpha: param("alpha", 0.0)?,
            alpha_v: t.opt("alpha_v", reader::param)?.map(|p| p.v),
            distribution: distribution()?,
            reflectance: param("specular_reflectance", 1.0)?,
            transmittance: param("specular_transmittance", 1.0)?,
        }),
        MatKind::Plastic => Some(PbrDesc::Plastic {
            ext_ior: t.or("ext_ior", 1.0, reader::number)?,
            alpha: t.or("alpha", 0.0, |f| {
                reader::number(f).map_err(|p| {
                    p.hint(
                        "a plastic's `alpha` is one number: a rough coat's transmittance is tabulated once per \
                         material (as Mitsuba's `roughplastic` takes a float)",
                    )
                })
            })?,
            distribution: distribution()?,
            specular: param("specular", 1.0)?,
            nonlinear: flag("nonlinear", false)?,
            two_sided: flag("two_sided", false)?,
        }),
        MatKind::CoatedDiffuse | MatKind::CoatedConductor => {
            let conductor = match kind {
                MatKind::CoatedConductor => {
                    let (eta, k) = metal(name, t, &param)?;
                    Some(Box::new(CoatedConductorDesc { eta, k, alpha: param("conductor_alpha", 0.0)? }))
                }
                _ => None,
            };
            // pbrt-v4's defaults.
            Some(PbrDesc::Coated {
                conductor,
                alpha: param("alpha", 0.0)?,
                thickness: param("thickness", 0.01)?,
                albedo: param("albedo", 0.0)?,
                g: param("g", 0.0)?,
                max_depth: t.or("max_depth", 10, reader::integer)?,
                samples: t.or("samples", 1, reader::integer)?,
                two_sided: flag("two_sided", false)?,
            })
        }
        MatKind::ThinDielectric => Some(PbrDesc::ThinDielectric {
            ext_ior: t.or("ext_ior", 1.0, reader::number)?,
            reflectance: param("specular_reflectance", 1.0)?,
            transmittance: param("specular_transmittance", 1.0)?,
        }),
        MatKind::DiffuseTransmission => Some(PbrDesc::DiffuseTransmission {
            transmittance: param("transmittance", 0.25)?,
            scale: t.or("scale", 1.0, reader::number)?,
        }),
        MatKind::Blend => Some(PbrDesc::Blend {
            materials: blend_materials(name, t)?,
            weight: param("weight", 0.5)?,
            mode: t.or("mode", BlendMode::default(), reader::named)?.v,
        }),
        MatKind::Principled => Some(PbrDesc::Principled(Box::new(PrincipledDesc {
            roughness: param("roughness", 0.5)?,
            anisotropic: param("anisotropic", 0.0)?,
            metallic: param("metallic", 0.0)?,
            spec_trans: param("spec_trans", 0.0)?,
            spec_tint: param("spec_tint", 0.0)?,
            sheen: param("sheen", 0.0)?,
            sheen_tint: param("sheen_tint", 0.0)?,
            flatness: param("flatness", 0.0)?,
            clearcoat: param("clearcoat", 0.0)?,
            clearcoat_gloss: param("clearcoat_gloss", 0.0)?,
            eta: t.or("eta", prism::bsdf::specular_to_eta(0.5), reader::number)?,
            diffuse_rate: rate("diffuse_reflectance_sampling_rate")?,
            specular_rate: rate("main_specular_sampling_rate")?,
            clearcoat_rate: rate("clearcoat_sampling_rate")?,
        }))),
        // glTF's defaults.
        MatKind::MetallicRoughness => Some(PbrDesc::MetallicRoughness(Box::new(MetallicRoughnessDesc {
            metallic: param("metallic", 1.0)?,
            roughness: param("roughness", 1.0)?,
            transmission: param("transmission", 0.0)?,
            vertex_color: flag("vertex_color", false)?,
            emission_texture: t.opt("emission_texture", reader::param)?.map(|p| p.v),
            normal_scale: t.or("normal_scale", 1.0, reader::number)?,
            layers: LayersDesc {
                specular: t.opt("specular", reader::param)?.map(|p| p.v),
                specular_color: t.opt("specular_color", reader::param)?.map(|p| p.v),
                sheen_color: t.opt("sheen_color", reader::param)?.map(|p| p.v),
                sheen_roughness: t.opt("sheen_roughness", reader::param)?.map(|p| p.v),
                clearcoat: t.opt("clearcoat", reader::param)?.map(|p| p.v),
                clearcoat_roughness: t.opt("clearcoat_roughness", reader::param)?.map(|p| p.v),
                clearcoat_normal_map: t.opt("clearcoat_normal_map", reader::param)?.map(|p| p.v),
                clearcoat_normal_scale: t.opt("clearcoat_normal_scale", reader::number)?,
            },
            unlit: flag("unlit", false)?,
            volume: volume(name, t)?,
        }))),
        MatKind::PrincipledThin => Some(PbrDesc::PrincipledThin(Box::new(PrincipledThinDesc {
            roughness: param("roughness", 0.5)?,
            anisotropic: param("anisotropic", 0.0)?,
            spec_trans: param("spec_trans", 0.0)?,
            eta: param("eta", 1.5)?,
            spec_tint: param("spec_tint", 0.0)?,
            sheen: param("sheen", 0.0)?,
            sheen_tint: param("sheen_tint", 0.0)?,
            flatness: param("flatness", 0.0)?,
            diff_trans: param("diff_trans", 0.0)?,
            specular_reflection_rate: rate("specular_reflectance_sampling_rate")?,
            specular_transmission_rate: rate("specular_transmittance_sampling_rate")?,
            diffuse_reflection_rate: rate("diffuse_reflectance_sampling_rate")?,
            diffuse_transmission_rate: rate("diffuse_transmittance_sampling_rate")?,
        }))),
    };
    Ok(MaterialDesc {
        name: name.to_owned(),
        at: t.at(),
        base,
        ka: t.or("ka", d.ka, reader::number)?,
        kd: t.or("kd", d.kd, reader::number)?,
        ks: t.or("ks", d.ks, reader::number)?,
        exponent: t.or("exponent", d.exponent, reader::number)?,
        blinn: flag("blinn", d.blinn)?,
        kr: t.or("kr", d.kr, reader::color)?,
        kt: t.or("kt", d.kt, reader::color)?,
        ior: t.or("ior", ior_default, reader::number)?,
        fresnel: flag("fresnel", d.fresnel)?,
        casts_shadow: flag("casts_shadow", d.casts_shadow)?,
        pbr,
        emission: t.opt("emission", reader::color)?,
        emission_two_sided: flag("emission_two_sided", false)?,
        opacity: t.opt("opacity", reader::param)?.map(|p| p.v),
        perturb: perturb(name, t)?,
        alpha: alpha(name, t)?,
    })
}

/// A blend's `materials`: the names of two materials.
fn blend_materials(name: &str, t: &Table) -> Res<[crate::description::Val<String>; 2]> {
    let expected = "an array of two material names";
    let list = t.req("materials", |f| reader::list(f, expected, reader::string))?;
    match <[crate::description::Val<String>; 2]>::try_from(list.v) {
        Ok(two) => Ok(two),
        Err(v) => {
            Err(Problem::new(ErrorKind::Conflict(format!("material `{name}` blends {} materials", v.len())), list.at)
                .hint(
                    "a blend mixes two materials: `materials = [\"first\", \"second\"]`, the second's share `weight`",
                ))
        }
    }
}

/// A conductor's index: `metal` (a tabulated one) or `eta` and `k`, which
/// without `metal` default to a perfect mirror (|k| so large that the
/// reflectance is 1), Mitsuba's default.
fn metal(name: &str, t: &Table, param: &impl Fn(&str, f32) -> Res<ParamDesc>) -> Res<(ParamDesc, ParamDesc)> {
    let metals: Vec<(&str, &str)> = prism::bsdf::METALS.iter().map(|&n| (n, n)).collect();
    Ok(match t.opt("metal", |f| reader::choice(f, "metal", &metals))? {
        Some(m) => {
            if let Some(span) = t.key_span("eta").or(t.key_span("k")) {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("material `{name}` has both `metal` and `eta`/`k`")),
                    t.src(span),
                )
                .hint("`metal` names a tabulated index of refraction; give it or `eta` and `k`"));
            }
            let (eta, k) = prism::bsdf::metal(m.v).expect("every name in METALS has an index of refraction");
            (
                ParamDesc::Value(crate::description::Val::new(eta, m.at.clone())),
                ParamDesc::Value(crate::description::Val::new(k, m.at)),
            )
        }
        None => {
            let k_default = if t.has("eta") { 0.0 } else { 1e4 };
            (param("eta", 1.0)?, param("k", k_default)?)
        }
    })
}

/// `normal_map`, or `bump_map` with its `bump_scale`.
fn perturb(name: &str, t: &Table) -> Res<Option<PerturbDesc>> {
    let normal = t.opt("normal_map", reader::param)?;
    let bump = t.opt("bump_map", reader::param)?;
    match (normal, bump) {
        (Some(_), Some(_)) => {
            let span = t.key_span("bump_map").unwrap();
            Err(Problem::new(
                ErrorKind::Conflict(format!("material `{name}` has both `normal_map` and `bump_map`")),
                t.src(span),
            )
            .hint("a material's shading frame is tilted by one of them"))
        }
        (Some(n), None) => {
            if let Some(span) = t.key_span("bump_scale") {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("material `{name}` has `bump_scale` without `bump_map`")),
                    t.src(span),
                ));
            }
            Ok(Some(PerturbDesc::NormalMap(n.v)))
        }
        (None, Some(b)) => {
            Ok(Some(PerturbDesc::BumpMap { height: b.v, scale: t.or("bump_scale", 1.0, reader::number)? }))
        }
        (None, None) => {
            if let Some(span) = t.key_span("bump_scale") {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("material `{name}` has `bump_scale` without `bump_map`")),
                    t.src(span),
                ));
            }
            Ok(None)
        }
    }
}
