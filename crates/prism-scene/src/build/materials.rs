//! Textures and materials, with names resolved to ids.

use super::{colour, finite, int_in, non_negative, out_of_range, positive, subject, undefined};
use crate::FileDigest;
use crate::description::{
    BaseDesc, ImageFilter, MaterialDesc, ParamDesc, PbrDesc, PerturbDesc, SamplerDesc, TextureDesc, TextureKind, Val,
    VolumeDesc,
};
use crate::error::{ErrorKind, Problem, Res};
use crate::source::SourceMap;
use crate::texture_file;
use prism::bsdf::{PrincipledRates, PrincipledThinRates};
use prism::material::{
    Alpha, BlendMaterial, CoatedBase, CoatedMaterial, ConductorMaterial, DielectricMaterial, DiffuseMaterial,
    DiffuseTransmissionMaterial, Emission, MetallicRoughnessLayers, MetallicRoughnessMaterial, PlasticMaterial,
    PrincipledMaterial, PrincipledThinMaterial, ThinDielectricMaterial, Volume,
};
use prism::math::Affine2;
use prism::{ImageSampler, Material, MaterialId, Phong, TexelFilter, Texture, TextureId, Vec2, Vec3};
use std::collections::HashMap;

pub(super) struct Looks {
    pub textures: Vec<Texture>,
    pub materials: Vec<Material>,
    pub material_ids: HashMap<String, MaterialId>,
    /// The image files read.
    pub files: Vec<FileDigest>,
}

/// Named textures come first, in written order; each material with a `color`
/// then gets its own constant texture.
pub(super) fn build(textures: &[TextureDesc], materials: &[MaterialDesc], sources: &SourceMap) -> Res<Looks> {
    let mut files = Vec::new();
    let mut out = textures.iter().map(|t| texture(t, sources, &mut files)).collect::<Res<Vec<_>>>()?;
    let (built, material_ids) = described(textures, materials, &mut out)?;
    Ok(Looks { textures: out, materials: built, material_ids, files })
}

/// Where the materials' own constants (a `color = [..]`, a `roughness =
/// 0.2`) go: each is a texture only its material reads.
pub(crate) trait Constants {
    /// A new texture of constant `c`.
    fn constant(&mut self, c: prism::Vec3) -> TextureId;
}

impl<C: Constants + ?Sized> Constants for &mut C {
    fn constant(&mut self, c: prism::Vec3) -> TextureId {
        (**self).constant(c)
    }
}

impl Constants for Vec<Texture> {
    fn constant(&mut self, c: prism::Vec3) -> TextureId {
        self.push(Texture::Constant(c));
        TextureId(self.len() as u32 - 1)
    }
}

/// The constants of the materials built again for an edit (`params.rs`):
/// the build made them in a fixed order after the named textures, so the
/// same materials made again, with other values, give each constant the id
/// it had; `values` collects what each id now holds.
pub(crate) struct Slots {
    pub next: u32,
    pub values: Vec<(TextureId, prism::Vec3)>,
}

impl Constants for Slots {
    fn constant(&mut self, c: prism::Vec3) -> TextureId {
        let id = TextureId(self.next);
        self.next += 1;
        self.values.push((id, c));
        id
    }
}

/// The materials of the description, blends filled in, by name; their
/// constants go to `out`, named textures are ids `0..textures.len()`.
pub(crate) fn described(
    textures: &[TextureDesc],
    materials: &[MaterialDesc],
    out: &mut impl Constants,
) -> Res<(Vec<Material>, HashMap<String, MaterialId>)> {
    let texture_ids: HashMap<&str, TextureId> =
        textures.iter().enumerate().map(|(i, t)| (t.name.as_str(), TextureId(i as u32))).collect();
    let mut built = Vec::with_capacity(materials.len());
    let mut material_ids = HashMap::new();
    // Blends, by index: their materials are filled in once all are built.
    let mut blends: Vec<(usize, [Val<String>; 2])> = Vec::new();
    let mut out = out;
    for m in materials {
        let ctx = format!("material `{}`", m.name);
        let param = |p: &ParamDesc, key: &str, out: &mut _| -> Res<TextureId> {
            match p {
                ParamDesc::Value(c) => Ok(Constants::constant(out, colour(c, key, &ctx)?)),
                ParamDesc::Texture(name) => match texture_ids.get(name.v.as_str()) {
                    Some(&id) => Ok(id),
                    None => Err(undefined("texture", name, &ctx, textures.iter().map(|t| t.name.as_str()))),
                },
            }
        };
        let base = match &m.base {
            BaseDesc::Color(c) => param(&ParamDesc::Value(c.clone()), "color", &mut out)?,
            BaseDesc::Texture(name) => param(&ParamDesc::Texture(name.clone()), "texture", &mut out)?,
        };
        let emission = match &m.emission {
            Some(e) => Some(Emission { radiance: colour(e, "emission", &ctx)?, two_sided: m.emission_two_sided }),
            None => None,
        };
        let ior = positive(&m.ior, "ior", &ctx)?;
        let material = match &m.pbr {
            None => Material::Phong(Phong {
                base,
                ka: non_negative(&m.ka, "ka", &ctx)?,
                kd: non_negative(&m.kd, "kd", &ctx)?,
                ks: non_negative(&m.ks, "ks", &ctx)?,
                exponent: non_negative(&m.exponent, "exponent", &ctx)?,
                blinn: m.blinn,
                kr: colour(&m.kr, "kr", &ctx)?,
                kt: colour(&m.kt, "kt", &ctx)?,
                ior,
                fresnel: m.fresnel,
                casts_shadow: m.casts_shadow,
                emission,
            }),
            Some(PbrDesc::Diffuse { two_sided }) => {
                Material::Diffuse(DiffuseMaterial { reflectance: base, two_sided: *two_sided, emission })
            }
            Some(PbrDesc::Conductor { eta, k, specular, alpha, alpha_v, distribution, two_sided }) => {
                Material::Conductor(ConductorMaterial {
                    eta: param(eta, "eta", &mut out)?,
                    k: param(k, "k", &mut out)?,
                    specular: param(specular, "specular", &mut out)?,
                    alpha: param(alpha, "alpha", &mut out)?,
                    alpha_v: alpha_v.as_ref().map(|a| param(a, "alpha_v", &mut out)).transpose()?,
                    distribution: *distribution,
                    two_sided: *two_sided,
                    emission,
                })
            }
            Some(PbrDesc::Dielectric { ext_ior, alpha, alpha_v, distribution, reflectance, transmittance }) => {
                Material::Dielectric(DielectricMaterial {
                    int_ior: ior,
                    ext_ior: positive(ext_ior, "ext_ior", &ctx)?,
                    alpha: param(alpha, "alpha", &mut out)?,
                    alpha_v: alpha_v.as_ref().map(|a| param(a, "alpha_v", &mut out)).transpose()?,
                    distribution: *distribution,
                    specular_reflectance: param(reflectance, "specular_reflectance", &mut out)?,
                    specular_transmittance: param(transmittance, "specular_transmittance", &mut out)?,
                    emission,
                })
            }
            Some(PbrDesc::Plastic { ext_ior, alpha, distribution, specular, nonlinear, two_sided }) => {
                Material::Plastic(PlasticMaterial {
                    diffuse: base,
                    specular: param(specular, "specular", &mut out)?,
                    int_ior: ior,
                    ext_ior: positive(ext_ior, "ext_ior", &ctx)?,
                    alpha: non_negative(alpha, "alpha", &ctx)?,
                    distribution: *distribution,
                    nonlinear: *nonlinear,
                    two_sided: *two_sided,
                    emission,
                })
            }
            Some(PbrDesc::Coated { conductor, alpha, thickness, albedo, g, max_depth, samples, two_sided }) => {
                let base = match conductor {
                    None => CoatedBase::Diffuse { reflectance: base },
                    Some(c) => CoatedBase::Conductor {
                        eta: param(&c.eta, "eta", &mut out)?,
                        k: param(&c.k, "k", &mut out)?,
                        alpha: param(&c.alpha, "conductor_alpha", &mut out)?,
                    },
                };
                // g is the one parameter that may be negative.
                let g = match g {
                    ParamDesc::Value(v) if !(v.v.abs().max_element() <= 1.0) => {
                        return Err(out_of_range(
                            format!("{} must lie in [-1, 1], found {}", subject("g", &ctx, &v.at), v.v.x),
                            &v.at,
                        ));
                    }
                    ParamDesc::Value(v) => out.constant(v.v),
                    t => param(t, "g", &mut out)?,
                };
                Material::Coated(CoatedMaterial {
                    base,
                    eta: ior,
                    alpha: param(alpha, "alpha", &mut out)?,
                    thickness: param(thickness, "thickness", &mut out)?,
                    albedo: param(albedo, "albedo", &mut out)?,
                    g,
                    max_depth: int_in(max_depth, "max_depth", &ctx, 0, 10_000)?,
                    samples: int_in(samples, "samples", &ctx, 1, 1024)?,
                    two_sided: *two_sided,
                    emission,
                })
            }
            Some(PbrDesc::Principled(p)) => Material::Principled(PrincipledMaterial {
                base_color: base,
                roughness: param(&p.roughness, "roughness", &mut out)?,
                anisotropic: param(&p.anisotropic, "anisotropic", &mut out)?,
                metallic: param(&p.metallic, "metallic", &mut out)?,
                spec_trans: param(&p.spec_trans, "spec_trans", &mut out)?,
                spec_tint: param(&p.spec_tint, "spec_tint", &mut out)?,
                sheen: param(&p.sheen, "sheen", &mut out)?,
                sheen_tint: param(&p.sheen_tint, "sheen_tint", &mut out)?,
                flatness: param(&p.flatness, "flatness", &mut out)?,
                clearcoat: param(&p.clearcoat, "clearcoat", &mut out)?,
                clearcoat_gloss: param(&p.clearcoat_gloss, "clearcoat_gloss", &mut out)?,
                eta: positive(&p.eta, "eta", &ctx)?,
                rates: PrincipledRates {
                    diffuse: non_negative(&p.diffuse_rate, "diffuse_reflectance_sampling_rate", &ctx)?,
                    specular: non_negative(&p.specular_rate, "main_specular_sampling_rate", &ctx)?,
                    clearcoat: non_negative(&p.clearcoat_rate, "clearcoat_sampling_rate", &ctx)?,
                },
                emission,
            }),
            Some(PbrDesc::MetallicRoughness(p)) => {
                let l = &p.layers;
                let mut opt =
                    |d: &Option<ParamDesc>, key: &str| d.as_ref().map(|d| param(d, key, &mut out)).transpose();
                let layers = MetallicRoughnessLayers {
                    specular: opt(&l.specular, "specular")?,
                    specular_color: opt(&l.specular_color, "specular_color")?,
                    sheen_color: opt(&l.sheen_color, "sheen_color")?,
                    sheen_roughness: opt(&l.sheen_roughness, "sheen_roughness")?,
                    clearcoat: opt(&l.clearcoat, "clearcoat")?,
                    clearcoat_roughness: opt(&l.clearcoat_roughness, "clearcoat_roughness")?,
                    clearcoat_normal_map: opt(&l.clearcoat_normal_map, "clearcoat_normal_map")?,
                    clearcoat_normal_scale: match &l.clearcoat_normal_scale {
                        Some(s) => finite(s, "clearcoat_normal_scale", &ctx)?,
                        None => 1.0,
                    },
                    unlit: p.unlit,
                    volume: p.volume.as_ref().map(|v| volume(v, &ctx)).transpose()?,
                };
                // KHR_materials_unlit: the base colour (its texture) is the emission.
                let (emission, emission_texture) = if p.unlit {
                    (Some(Emission { radiance: prism::Vec3::ONE, two_sided: true }), Some(base))
                } else {
                    let t = p.emission_texture.as_ref().map(|e| param(e, "emission_texture", &mut out)).transpose()?;
                    (emission, t)
                };
                Material::MetallicRoughness(MetallicRoughnessMaterial {
                    base_color: base,
                    vertex_color: p.vertex_color,
                    metallic: param(&p.metallic, "metallic", &mut out)?,
                    roughness: param(&p.roughness, "roughness", &mut out)?,
                    transmission: param(&p.transmission, "transmission", &mut out)?,
                    ior,
                    emission,
                    emission_texture,
                    normal_map: None,
                    normal_scale: finite(&p.normal_scale, "normal_scale", &ctx)?,
                    layers,
                })
            }
            Some(PbrDesc::PrincipledThin(p)) => Material::PrincipledThin(PrincipledThinMaterial {
                base_color: base,
                roughness: param(&p.roughness, "roughness", &mut out)?,
                anisotropic: param(&p.anisotropic, "anisotropic", &mut out)?,
                spec_trans: param(&p.spec_trans, "spec_trans", &mut out)?,
                eta: param(&p.eta, "eta", &mut out)?,
                spec_tint: param(&p.spec_tint, "spec_tint", &mut out)?,
                sheen: param(&p.sheen, "sheen", &mut out)?,
                sheen_tint: param(&p.sheen_tint, "sheen_tint", &mut out)?,
                flatness: param(&p.flatness, "flatness", &mut out)?,
                diff_trans: param(&p.diff_trans, "diff_trans", &mut out)?,
                rates: PrincipledThinRates {
                    specular_reflection: non_negative(
                        &p.specular_reflection_rate,
                        "specular_reflectance_sampling_rate",
                        &ctx,
                    )?,
                    specular_transmission: non_negative(
                        &p.specular_transmission_rate,
                        "specular_transmittance_sampling_rate",
                        &ctx,
                    )?,
                    diffuse_reflection: non_negative(
                        &p.diffuse_reflection_rate,
                        "diffuse_reflectance_sampling_rate",
                        &ctx,
                    )?,
                    diffuse_transmission: non_negative(
                        &p.diffuse_transmission_rate,
                        "diffuse_transmittance_sampling_rate",
                        &ctx,
                    )?,
                },
                emission,
            }),
            Some(PbrDesc::ThinDielectric { ext_ior, reflectance, transmittance }) => {
                Material::ThinDielectric(ThinDielectricMaterial {
                    int_ior: ior,
                    ext_ior: positive(ext_ior, "ext_ior", &ctx)?,
                    specular_reflectance: param(reflectance, "specular_reflectance", &mut out)?,
                    specular_transmittance: param(transmittance, "specular_transmittance", &mut out)?,
                    emission,
                })
            }
            Some(PbrDesc::DiffuseTransmission { transmittance, scale }) => {
                Material::DiffuseTransmission(DiffuseTransmissionMaterial {
                    reflectance: base,
                    transmittance: param(transmittance, "transmittance", &mut out)?,
                    scale: non_negative(scale, "scale", &ctx)?,
                    emission,
                })
            }
            Some(PbrDesc::Blend { materials: names, weight, mode }) => {
                blends.push((built.len(), names.clone()));
                Material::Blend(BlendMaterial {
                    weight: param(weight, "weight", &mut out)?,
                    // Filled in below.
                    materials: Box::new([Material::Phong(Phong::default()), Material::Phong(Phong::default())]),
                    mode: *mode,
                    emission,
                })
            }
        };
        // A metallic-roughness material reads its normal map itself, in glTF's convention.
        let material = match (material, &m.perturb) {
            (Material::MetallicRoughness(mut mr), Some(PerturbDesc::NormalMap(n))) => {
                mr.normal_map = Some(param(n, "normal_map", &mut out)?);
                built.push(wrap_opacity(Material::MetallicRoughness(mr), m, &mut out, &param)?);
                material_ids.insert(m.name.clone(), MaterialId(built.len() as u32 - 1));
                continue;
            }
            (material, _) => material,
        };
        let material = match &m.perturb {
            Some(PerturbDesc::NormalMap(n)) => {
                Material::NormalMap { normals: param(n, "normal_map", &mut out)?, inner: Box::new(material) }
            }
            Some(PerturbDesc::BumpMap { height, scale }) => Material::BumpMap {
                height: param(height, "bump_map", &mut out)?,
                scale: finite(scale, "bump_scale", &ctx)?,
                inner: Box::new(material),
            },
            None => material,
        };
        built.push(wrap_opacity(material, m, &mut out, &param)?);
        material_ids.insert(m.name.clone(), MaterialId(built.len() as u32 - 1));
    }
    blend_materials(materials, &mut built, &material_ids, &blends)?;
    Ok((built, material_ids))
}

/// A volume's attenuation: a colour in [0, 1], a distance above 0.
fn volume(v: &VolumeDesc, ctx: &str) -> Res<Volume> {
    let c = &v.attenuation_color;
    if !(c.v.cmpge(Vec3::ZERO).all() && c.v.cmple(Vec3::ONE).all()) {
        let msg =
            format!("{} must have every channel from 0 to 1, found {}", subject("attenuation_color", ctx, &c.at), c.v);
        return Err(out_of_range(msg, &c.at));
    }
    let d = match &v.attenuation_distance {
        Some(d) => positive(d, "attenuation_distance", ctx)?,
        None => f32::INFINITY,
    };
    Ok(Volume { attenuation_color: c.v, attenuation_distance: d })
}

/// `material` inside a mask where `m` has an opacity, and that inside its
/// alpha coverage where it has one.
fn wrap_opacity<C: Constants>(
    material: Material,
    m: &MaterialDesc,
    out: &mut C,
    param: &impl Fn(&ParamDesc, &str, &mut C) -> Res<TextureId>,
) -> Res<Material> {
    let material = match &m.opacity {
        Some(o) => Material::Mask { opacity: param(o, "opacity", out)?, inner: Box::new(material) },
        None => material,
    };
    let Some(a) = &m.alpha else { return Ok(material) };
    let ctx = format!("material `{}`", m.name);
    let cutoff = match &a.cutoff {
        Some(c) => non_negative(c, "alpha_cutoff", &ctx)?,
        None => 0.5,
    };
    // glTF multiplies the coverage by COLOR_0's alpha where the base colour
    // is multiplied by COLOR_0.
    let vertex_alpha = matches!(material.unmasked(), Material::MetallicRoughness(mr) if mr.vertex_color);
    let alpha = Alpha { coverage: param(&a.coverage, "alpha_coverage", out)?, vertex_alpha, mode: a.mode.v, cutoff };
    Ok(Material::Alpha { alpha, inner: Box::new(material) })
}

/// Gives each blend (`blends`: its index and the names of its two
/// materials) copies of its materials, those that are blends first; a
/// material that blends itself, through any chain of blends, is refused.
fn blend_materials(
    descs: &[MaterialDesc],
    built: &mut [Material],
    ids: &HashMap<String, MaterialId>,
    blends: &[(usize, [Val<String>; 2])],
) -> Res<()> {
    // Each blend's materials by index; `done` once filled in.
    let mut parts: HashMap<usize, [usize; 2]> = HashMap::new();
    for (i, names) in blends {
        let ctx = format!("material `{}`", descs[*i].name);
        let index = |n: &Val<String>| -> Res<usize> {
            let id =
                ids.get(&n.v).ok_or_else(|| undefined("material", n, &ctx, descs.iter().map(|d| d.name.as_str())))?;
            let j = id.0 as usize;
            if let Some(e) = &descs[j].emission {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("material `{}`, blended by {ctx}, emits light", n.v)),
                    e.at.clone(),
                )
                .hint("only a blend's own `emission` makes light: give it to the blend"));
            }
            Ok(j)
        };
        parts.insert(*i, [index(&names[0])?, index(&names[1])?]);
    }
    let mut done = vec![false; built.len()];
    for (i, _) in blends {
        fill(*i, descs, built, &parts, blends, &mut done, &mut Vec::new())?;
    }
    Ok(())
}

/// Fills in blend `i` after the blends it mixes; `chain` is the blends
/// being filled in, outermost first.
fn fill(
    i: usize,
    descs: &[MaterialDesc],
    built: &mut [Material],
    parts: &HashMap<usize, [usize; 2]>,
    blends: &[(usize, [Val<String>; 2])],
    done: &mut [bool],
    chain: &mut Vec<usize>,
) -> Res<()> {
    if done[i] {
        return Ok(());
    }
    if let Some(k) = chain.iter().position(|&c| c == i) {
        let names: Vec<&str> = chain[k..].iter().chain([&i]).map(|&c| descs[c].name.as_str()).collect();
        let at = blends.iter().find(|(b, _)| *b == i).map_or(descs[i].at.clone(), |(_, n)| n[0].at.clone());
        return Err(Problem::new(
            ErrorKind::Conflict(format!("material `{}` blends itself: {}", descs[i].name, names.join(" → "))),
            at,
        )
        .hint("a blend mixes other materials; break the cycle"));
    }
    chain.push(i);
    let [a, b] = parts[&i];
    for j in [a, b] {
        if parts.contains_key(&j) {
            fill(j, descs, built, parts, blends, done, chain)?;
        }
    }
    chain.pop();
    let materials = Box::new([built[a].clone(), built[b].clone()]);
    let mut m = &mut built[i];
    loop {
        m = match m {
            Material::Mask { inner, .. }
            | Material::Alpha { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner,
            Material::Blend(blend) => {
                blend.materials = materials;
                break;
            }
            _ => unreachable!("a blend's description builds a blend"),
        };
    }
    done[i] = true;
    Ok(())
}

fn texture(t: &TextureDesc, sources: &SourceMap, files: &mut Vec<FileDigest>) -> Res<Texture> {
    let ctx = format!("texture `{}`", t.name);
    let checker = |even, odd, scale| -> Res<_> {
        Ok((colour(even, "even", &ctx)?, colour(odd, "odd", &ctx)?, positive(scale, "scale", &ctx)?))
    };
    Ok(match &t.kind {
        TextureKind::Constant { color } => Texture::Constant(colour(color, "color", &ctx)?),
        TextureKind::Checker2d { even, odd, scale } => {
            let (even, odd, scale) = checker(even, odd, scale)?;
            Texture::Checker2d { even, odd, scale }
        }
        TextureKind::Checker3d { even, odd, scale } => {
            let (even, odd, scale) = checker(even, odd, scale)?;
            Texture::Checker3d { even, odd, scale }
        }
        TextureKind::Image { file, scale, tint, raw, sampler } => {
            let s = Val::new(scale.v.min_element(), scale.at.clone());
            positive(&s, "scale", &ctx)?;
            let tint = colour(tint, "tint", &ctx)?;
            let path = sources.dir_of(&file.at).join(&file.v);
            let load = if *raw { texture_file::load_raw } else { texture_file::load };
            let (image, digest) = load(&path).map_err(|reason| {
                let p = Problem::new(ErrorKind::TextureImage { path: file.v.clone(), reason }, file.at.clone());
                if path.as_os_str() == file.v.as_str() {
                    p
                } else {
                    p.hint(format!("paths are relative to the scene file; this one is `{}`", path.display()))
                }
            })?;
            files.push(digest);
            Texture::image(image, tint, scale.v, image_sampler(sampler, &ctx)?)
        }
        TextureKind::ImageAlpha { file, scale, tint } => {
            let s = Val::new(scale.v.min_element(), scale.at.clone());
            positive(&s, "scale", &ctx)?;
            let tint = colour(tint, "tint", &ctx)?;
            let path = sources.dir_of(&file.at).join(&file.v);
            let (image, digest) = texture_file::load_alpha(&path).map_err(|reason| {
                let p = Problem::new(ErrorKind::TextureImage { path: file.v.clone(), reason }, file.at.clone());
                if path.as_os_str() == file.v.as_str() {
                    p
                } else {
                    p.hint(format!("paths are relative to the scene file; this one is `{}`", path.display()))
                }
            })?;
            files.push(digest);
            match image {
                Some(image) => {
                    Texture::image(image, prism::Vec3::splat(tint.x), scale.v, prism::ImageSampler::default())
                }
                None => Texture::Constant(prism::Vec3::splat(tint.x)),
            }
        }
        TextureKind::Attribute { attribute, scale } => {
            if attribute.v.is_empty() {
                return Err(Problem::new(
                    ErrorKind::OutOfRange(format!("the `attribute` of {ctx} is empty")),
                    attribute.at.clone(),
                )
                .hint("name a mesh attribute: `vertex_color`, `face_color`, `vertex_<name>` of a PLY file"));
            }
            Texture::Attribute { name: attribute.v.clone(), scale: finite(scale, "scale", &ctx)? }
        }
    })
}

/// The sampler an image texture's keys describe: `filter` to the texel and
/// level filters, `rotation` (degrees) and `offset` to the transform
/// applied after the scale.
fn image_sampler(d: &SamplerDesc, ctx: &str) -> Res<ImageSampler> {
    let (mag, min, mip) = match d.filter {
        ImageFilter::Nearest => (TexelFilter::Nearest, TexelFilter::Nearest, None),
        ImageFilter::Bilinear => (TexelFilter::Linear, TexelFilter::Linear, None),
        ImageFilter::Trilinear => (TexelFilter::Linear, TexelFilter::Linear, Some(TexelFilter::Linear)),
    };
    let uv_set = match &d.uv_set {
        None => 0,
        Some(u) if matches!(u.v, 0 | 1) => u.v as u8,
        Some(u) => {
            return Err(Problem::new(
                ErrorKind::OutOfRange(format!("the `uv_set` of {ctx} is {}: meshes have uv sets 0 and 1", u.v)),
                u.at.clone(),
            ));
        }
    };
    let rotation = d.rotation.as_ref().map_or(Ok(0.0), |r| finite(r, "rotation", ctx))?;
    let offset = match &d.offset {
        Some(o) if !o.v.is_finite() => {
            return Err(Problem::new(
                ErrorKind::OutOfRange(format!("the `offset` of {ctx} must be finite, found {}", o.v)),
                o.at.clone(),
            ));
        }
        Some(o) => o.v,
        None => Vec2::ZERO,
    };
    let transform = Affine2::from_angle_translation(rotation.to_radians(), offset);
    Ok(ImageSampler { wrap: d.wrap, mag, min, mip, uv_set, transform })
}
