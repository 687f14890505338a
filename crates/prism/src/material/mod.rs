//! Materials: the Phong/Whitted material of the recursive ray tracer and the
//! physically based materials of the path tracer. Every parameter of a
//! physically based material is a texture ([`TextureId`]; constants are
//! constant textures, scalars read the texture's first channel). The BSDFs
//! themselves are in [`crate::bsdf`]; [`crate::integrator::surface`] turns a
//! material at a hit into one.
//!
//! The material types are named `*Material` so that they read apart from the
//! BSDFs of the same name (`DiffuseMaterial` describes a surface,
//! `bsdf::Diffuse` is what the path tracer samples there).

mod alpha;
mod blend;
mod metallic_roughness;
mod pbr;
mod phong;
mod principled;

pub(crate) use alpha::ray_hash;
pub use alpha::{Alpha, AlphaMode};
pub use blend::{BlendMaterial, BlendMode};
pub use metallic_roughness::{MetallicRoughnessLayers, MetallicRoughnessMaterial, Volume};
pub use pbr::{
    CoatedBase, CoatedMaterial, ConductorMaterial, DielectricMaterial, DiffuseMaterial, DiffuseTransmissionMaterial,
    PlasticMaterial, ThinDielectricMaterial,
};
pub use phong::Phong;
pub use principled::{PrincipledMaterial, PrincipledThinMaterial};

use crate::math::Color;
use crate::texture::TextureId;

/// Index of a material in [`crate::Scene::materials`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MaterialId(pub u32);

/// Light emitted by a surface: it becomes an area light under the path tracer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emission {
    /// Emitted radiance (linear RGB).
    pub radiance: Color,
    /// Emits from both sides; else only to the side its normal faces (Mitsuba's `area`).
    pub two_sided: bool,
}

/// Every material Prism renders.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// Phong local colour with Whitted reflection and refraction.
    Phong(Phong),
    /// Lambertian.
    Diffuse(DiffuseMaterial),
    /// Metal.
    Conductor(ConductorMaterial),
    /// Glass.
    Dielectric(DielectricMaterial),
    /// Coated diffuse.
    Plastic(PlasticMaterial),
    /// pbrt-v4's layered coat over a diffuse or metal base.
    Coated(CoatedMaterial),
    /// Disney's principled BSDF (Mitsuba's `principled`).
    Principled(PrincipledMaterial),
    /// Disney's thin-sheet principled BSDF (Mitsuba's `principledthin`).
    PrincipledThin(PrincipledThinMaterial),
    /// glTF 2.0's metallic-roughness material.
    MetallicRoughness(MetallicRoughnessMaterial),
    /// A thin glass sheet (Mitsuba's and pbrt-v4's `thindielectric`).
    ThinDielectric(ThinDielectricMaterial),
    /// Lambertian reflection and transmission (pbrt-v4's `diffusetransmission`).
    DiffuseTransmission(DiffuseTransmissionMaterial),
    /// Two materials mixed by a weight (Mitsuba's `blendbsdf`, pbrt-v4's `mix`).
    Blend(BlendMaterial),
    /// Mitsuba's `mask`: another material that is there with probability
    /// `opacity` (a texture's first channel, clamped to [0, 1]). Under the
    /// path tracer a ray passes straight through the rest of the time,
    /// counted as a bounce of a delta lobe, as Mitsuba's path tracer counts
    /// it; shadow rays are blocked as by any surface (as Mitsuba's are). The
    /// recursive tracers render the inner material.
    Mask {
        /// Where the surface is, from 0 (not there) to 1.
        opacity: TextureId,
        /// The material where it is (a mask within a mask multiplies the
        /// opacities).
        inner: Box<Material>,
    },
    /// Another material where it is there, by its alpha coverage (glTF's
    /// `alphaMode` and `alphaCutoff`): tested where rays meet the surface,
    /// so every ray (camera, bounce, shadow, under every integrator) passes
    /// straight through where it is absent ([`Alpha`]). The coverage of a
    /// material inside a blend is not read.
    Alpha {
        /// The coverage and how it is read.
        alpha: Alpha,
        /// The material where the surface is there.
        inner: Box<Material>,
    },
    /// Mitsuba's `normalmap`: another material seen in a shading frame tilted
    /// to the normal `2c − 1` of a texture's raw RGB `c`, given in the
    /// tangent frame (`dp/du`, `n × dp/du`, `n`) of the hit. Documented with
    /// the path tracer's handling in `docs/rendering.md`; the recursive
    /// tracers render the inner material.
    NormalMap {
        /// The tangent-space normals, encoded `(n + 1)/2`.
        normals: TextureId,
        /// The material in the tilted frame.
        inner: Box<Material>,
    },
    /// Mitsuba's `bumpmap`: another material seen in the shading frame of
    /// the surface displaced along its normal by `scale` times a height
    /// texture (its first channel, or the luminance of an RGB image): the
    /// normal becomes `(dp/du + ∂h/∂u·n) × (dp/dv + ∂h/∂v·n)`.
    BumpMap {
        /// The height field.
        height: TextureId,
        /// Its scale (Mitsuba's `scale`).
        scale: f32,
        /// The material in the bumped frame.
        inner: Box<Material>,
    },
}

impl Material {
    /// Calls `f` on the material and on every material inside it (the one
    /// a mask, normal map or bump map wraps, the two a blend mixes), outer
    /// ones first.
    pub fn visit<'m>(&'m self, f: &mut impl FnMut(&'m Material)) {
        f(self);
        match self {
            Material::Mask { inner, .. }
            | Material::Alpha { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner.visit(f),
            Material::Blend(b) => b.materials.iter().for_each(|m| m.visit(f)),
            _ => {}
        }
    }

    /// The material itself, or the one inside a mask, normal map or bump
    /// map (or several).
    #[inline]
    pub fn unmasked(&self) -> &Material {
        match self {
            Material::Mask { inner, .. }
            | Material::Alpha { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner.unmasked(),
            m => m,
        }
    }

    /// The material's alpha coverage, where it has one that is not opaque
    /// (the outermost [`Material::Alpha`], found through masks and normal
    /// and bump maps).
    pub fn alpha(&self) -> Option<&Alpha> {
        match self {
            Material::Alpha { alpha, .. } if alpha.mode != AlphaMode::Opaque => Some(alpha),
            Material::Alpha { inner, .. }
            | Material::Mask { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner.alpha(),
            _ => None,
        }
    }

    /// Whether shading needs the hit's tangents `dp/du`, `dp/dv`: normal and
    /// bump maps, and anisotropic roughness (whose axes follow them). Every
    /// other material is shaded in a frame around the normal alone.
    pub fn needs_tangents(&self) -> bool {
        match self {
            Material::Mask { inner, .. } | Material::Alpha { inner, .. } => inner.needs_tangents(),
            Material::NormalMap { .. } | Material::BumpMap { .. } => true,
            Material::Conductor(m) => m.alpha_v.is_some(),
            Material::Dielectric(m) => m.alpha_v.is_some(),
            // `anisotropic` is a texture that may be zero anywhere: always.
            Material::Principled(_) | Material::PrincipledThin(_) => true,
            // Its normal map is read in the mesh's tangent frame.
            Material::MetallicRoughness(m) => m.normal_map.is_some() || m.layers.clearcoat_normal_map.is_some(),
            Material::Blend(b) => b.materials.iter().any(Material::needs_tangents),
            // pbrt-v4's layered BSDF is isotropic here.
            Material::Phong(_)
            | Material::Diffuse(_)
            | Material::Plastic(_)
            | Material::Coated(_)
            | Material::ThinDielectric(_)
            | Material::DiffuseTransmission(_) => false,
        }
    }

    /// The absorbing volume the surface bounds, where its transmission
    /// refracts into one (a metallic-roughness material with
    /// `KHR_materials_volume`, found through masks and normal and bump
    /// maps); the path tracer attenuates the path inside by it.
    #[inline]
    pub fn interior(&self) -> Option<Volume> {
        match self.unmasked() {
            Material::MetallicRoughness(m) => m.layers.volume,
            _ => None,
        }
    }

    /// Whether surfaces with this material block shadow rays.
    #[inline]
    pub fn casts_shadow(&self) -> bool {
        match self.unmasked() {
            Material::Phong(m) => m.casts_shadow,
            Material::Blend(b) => b.materials.iter().any(Material::casts_shadow),
            _ => true,
        }
    }

    /// The light the surface emits.
    pub fn emission(&self) -> Option<Emission> {
        match self {
            Material::Phong(m) => m.emission,
            Material::Diffuse(m) => m.emission,
            Material::Conductor(m) => m.emission,
            Material::Dielectric(m) => m.emission,
            Material::Plastic(m) => m.emission,
            Material::Coated(m) => m.emission,
            Material::Principled(m) => m.emission,
            Material::PrincipledThin(m) => m.emission,
            Material::MetallicRoughness(m) => m.emission,
            Material::ThinDielectric(m) => m.emission,
            Material::DiffuseTransmission(m) => m.emission,
            Material::Blend(m) => m.emission,
            Material::Mask { inner, .. }
            | Material::Alpha { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner.emission(),
        }
    }

    /// The texture that multiplies [`Material::emission`] over the surface
    /// (read by uv), where it varies.
    pub fn emission_texture(&self) -> Option<TextureId> {
        match self {
            Material::MetallicRoughness(m) => m.emission_texture,
            Material::Mask { inner, .. }
            | Material::Alpha { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner.emission_texture(),
            _ => None,
        }
    }

    /// Every texture the material reads.
    pub fn textures(&self) -> Vec<TextureId> {
        match self {
            Material::Phong(m) => vec![m.base],
            Material::Diffuse(m) => vec![m.reflectance],
            Material::Conductor(m) => [m.eta, m.k, m.specular, m.alpha].into_iter().chain(m.alpha_v).collect(),
            Material::Dielectric(m) => {
                [m.alpha, m.specular_reflectance, m.specular_transmittance].into_iter().chain(m.alpha_v).collect()
            }
            Material::Plastic(m) => vec![m.diffuse, m.specular],
            Material::Coated(m) => {
                let mut t = vec![m.alpha, m.thickness, m.albedo, m.g];
                match m.base {
                    CoatedBase::Diffuse { reflectance } => t.push(reflectance),
                    CoatedBase::Conductor { eta, k, alpha } => t.extend([eta, k, alpha]),
                }
                t
            }
            Material::Principled(m) => m.textures(),
            Material::PrincipledThin(m) => m.textures(),
            Material::MetallicRoughness(m) => m.textures(),
            Material::ThinDielectric(m) => vec![m.specular_reflectance, m.specular_transmittance],
            Material::DiffuseTransmission(m) => vec![m.reflectance, m.transmittance],
            Material::Blend(b) => {
                let mut all = vec![b.weight];
                for m in b.materials.iter() {
                    all.extend(m.textures());
                }
                all
            }
            Material::Alpha { alpha, inner } => {
                let mut all = inner.textures();
                all.push(alpha.coverage);
                all
            }
            Material::Mask { opacity: t, inner }
            | Material::NormalMap { normals: t, inner }
            | Material::BumpMap { height: t, inner, .. } => {
                let mut all = inner.textures();
                all.push(*t);
                all
            }
        }
    }

    /// What the recursive (Whitted) tracer renders for this material: Phong
    /// itself, or a Phong stand-in for a physically based material, with
    /// `constant(id)` giving a texture's value where the stand-in needs a
    /// number (documented in `docs/rendering.md`):
    /// - diffuse → `kd = 1`, no ambient, the reflectance as the base colour;
    /// - conductor → mirror reflection `kr` = the normal-incidence Fresnel
    ///   reflectance, with a highlight of exponent `2/α² − 2` when rough;
    /// - dielectric → Fresnel-split reflection and refraction at its IOR;
    /// - plastic → its base as `kd`, with a white highlight and a 4 % mirror;
    /// - coated diffuse → as plastic, with the coat's normal-incidence
    ///   Fresnel reflectance as the mirror and its α for the highlight;
    /// - coated conductor → the conductor's stand-in, its metal seen through
    ///   the coat (its index divided by the coat's), plus the coat's mirror.
    /// - principled → its base colour as `kd` weighted by
    ///   `(1 − metallic)(1 − spec_trans)`, a white highlight of exponent
    ///   `2/α² − 2` (α = roughness²), a mirror of `metallic·base` plus the
    ///   dielectric's normal-incidence reflectance, and a Fresnel-split
    ///   refraction of `(1 − metallic)·spec_trans·√base` at its `eta`;
    /// - principled thin → the diffuse share as `kd`, a mirror of the
    ///   specular share times the sheet's normal-incidence reflectance, and
    ///   the rest of the specular share, tinted by the base, passing straight
    ///   through (index 1: a sheet does not bend light);
    /// - thin dielectric → a mirror of the sheet's normal-incidence
    ///   reflectance `2R₀/(1 + R₀)` and the rest passing straight through
    ///   (index 1), each times its tint;
    /// - diffuse transmission → its reflectance as the base colour with
    ///   `kd = scale` (the recursive tracer has no diffuse transmission);
    /// - alpha coverage → its material's stand-in (the coverage is tested
    ///   where rays meet the surface, for the recursive tracer too);
    /// - blend → the stand-in of the material its weight favours (the
    ///   second from `w = 0.5` on, `w` read as a constant), with the blend's
    ///   own emission;
    /// - metallic-roughness (metallic `m`, roughness `r`, α = r², base `C`)
    ///   → what Prism's glTF importer mapped it to before it had the
    ///   material: `kd = 1 − 0.8·m`, `ks = (0.04 + 0.96·m)·(1 − r)` (Phong's
    ///   highlight is not normalised, so a rough surface's broad lobe must be
    ///   dimmer), `exponent = 2/α² − 2` clamped to 1..10000, a mirror
    ///   `kr = m·(1 − r)·C`, and with transmission `t` the diffuse times
    ///   `1 − t` and `kt = t·(1 − m)·C` at index 1 (a thin wall does not bend
    ///   light), the default ambient weight; the scalars and `C`
    ///   in `kr` are the textures' values at uv (0, 0), the base colour the
    ///   texture itself. Vertex colours, normal maps, occlusion and the
    ///   emission texture are not read. `KHR_materials_specular` scales
    ///   the 0.04 in `ks` to `min(0.04·max(specularColor), 1)·specular`;
    ///   a clear coat `cc` of roughness `rc` scales the rest by `1 − 0.04·cc`
    ///   and adds `0.04·cc·(1 − rc)` to the mirror and `0.04·cc·rc` to the
    ///   highlight; the sheen is left out (Phong has one colour); an unlit
    ///   material is its base colour as ambient alone (`ka = 1`, seen as the
    ///   base colour times the scene's ambient light, white by default).
    pub fn whitted(&self, constant: impl Fn(TextureId) -> Color) -> Phong {
        let exponent = |a: f32| {
            let a = a.max(1e-3);
            (2.0 / (a * a) - 2.0).clamp(1.0, 1e4)
        };
        match self {
            Material::Mask { inner, .. }
            | Material::Alpha { inner, .. }
            | Material::NormalMap { inner, .. }
            | Material::BumpMap { inner, .. } => inner.whitted(constant),
            Material::Blend(b) => {
                let w = constant(b.weight).x.clamp(0.0, 1.0);
                Phong { emission: b.emission, ..b.favoured(w).whitted(constant) }
            }
            Material::ThinDielectric(m) => {
                let r = crate::bsdf::sheet_reflectance(r0(m.int_ior / m.ext_ior));
                Phong {
                    base: m.specular_transmittance,
                    ka: 0.0,
                    kd: 0.0,
                    ks: 0.0,
                    kr: constant(m.specular_reflectance) * r,
                    kt: constant(m.specular_transmittance) * (1.0 - r),
                    ior: 1.0,
                    emission: m.emission,
                    ..Phong::default()
                }
            }
            Material::DiffuseTransmission(m) => {
                Phong { base: m.reflectance, ka: 0.0, kd: m.scale, ks: 0.0, emission: m.emission, ..Phong::default() }
            }
            Material::Phong(m) => m.clone(),
            Material::Diffuse(m) => {
                Phong { base: m.reflectance, ka: 0.0, kd: 1.0, ks: 0.0, emission: m.emission, ..Phong::default() }
            }
            Material::Conductor(m) => {
                let (eta, k) = (constant(m.eta), constant(m.k));
                let f0 = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
                let rough = constant(m.alpha).x > 0.0;
                Phong {
                    base: m.specular,
                    ka: 0.0,
                    kd: 0.0,
                    ks: if rough { f0.max_element() } else { 0.0 },
                    exponent: exponent(constant(m.alpha).x),
                    kr: f0 * constant(m.specular),
                    emission: m.emission,
                    ..Phong::default()
                }
            }
            Material::Dielectric(m) => Phong {
                base: m.specular_transmittance,
                ka: 0.0,
                kd: 0.0,
                ks: 1.0,
                kt: constant(m.specular_transmittance),
                ior: m.int_ior / m.ext_ior,
                fresnel: true,
                emission: m.emission,
                ..Phong::default()
            },
            Material::Plastic(m) => Phong {
                base: m.diffuse,
                ka: 0.0,
                kd: 1.0,
                ks: 0.5,
                exponent: exponent(m.alpha),
                kr: Color::splat(0.04),
                emission: m.emission,
                ..Phong::default()
            },
            Material::Coated(m) => {
                let coat = ((m.eta - 1.0) / (m.eta + 1.0)).powi(2);
                let alpha = constant(m.alpha).x;
                match m.base {
                    CoatedBase::Diffuse { reflectance } => Phong {
                        base: reflectance,
                        ka: 0.0,
                        kd: 1.0,
                        ks: 0.5,
                        exponent: exponent(alpha),
                        kr: Color::splat(coat),
                        emission: m.emission,
                        ..Phong::default()
                    },
                    CoatedBase::Conductor { eta, k, alpha: metal_alpha } => {
                        let (eta, k) = (constant(eta) / m.eta, constant(k) / m.eta);
                        let f0 = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
                        let rough = alpha.max(constant(metal_alpha).x);
                        Phong {
                            base: m.alpha,
                            ka: 0.0,
                            kd: 0.0,
                            ks: if rough > 0.0 { f0.max_element() } else { 0.0 },
                            exponent: exponent(rough),
                            kr: Color::splat(coat) + (1.0 - coat) * f0,
                            emission: m.emission,
                            ..Phong::default()
                        }
                    }
                }
            }
            Material::Principled(m) => {
                let s = |id| constant(id).x;
                let (metallic, trans, base) = (s(m.metallic), s(m.spec_trans), constant(m.base_color));
                let r = s(m.roughness);
                Phong {
                    base: m.base_color,
                    ka: 0.0,
                    kd: (1.0 - metallic) * (1.0 - trans),
                    ks: 0.5,
                    exponent: exponent(r * r),
                    kr: base * metallic + Color::splat((1.0 - metallic) * (1.0 - trans) * r0(m.eta)),
                    kt: Color::new(base.x.sqrt(), base.y.sqrt(), base.z.sqrt()) * ((1.0 - metallic) * trans),
                    ior: m.eta,
                    fresnel: trans > 0.0,
                    emission: m.emission,
                    ..Phong::default()
                }
            }
            // The recursive tracer draws no emission: the base colour as
            // ambient, unlit by any light.
            Material::MetallicRoughness(m) if m.layers.unlit => {
                Phong { base: m.base_color, ka: 1.0, kd: 0.0, ks: 0.0, emission: m.emission, ..Phong::default() }
            }
            Material::MetallicRoughness(m) => {
                let (metallic, r) = (constant(m.metallic).z.clamp(0.0, 1.0), constant(m.roughness).y.clamp(0.0, 1.0));
                let t = constant(m.transmission).x.clamp(0.0, 1.0);
                let alpha = r * r;
                let l = &m.layers;
                // KHR_materials_specular scales the dielectric's 0.04.
                let ks = match (l.specular, l.specular_color) {
                    (None, None) => (0.04 + 0.96 * metallic) * (1.0 - r),
                    (w, c) => {
                        let c = c.map_or(1.0, |c| constant(c).max_element().max(0.0));
                        let f0 = (0.04 * c).min(1.0) * w.map_or(1.0, |w| constant(w).x.clamp(0.0, 1.0));
                        (f0 + (1.0 - f0) * metallic) * (1.0 - r)
                    }
                };
                let mut phong = Phong {
                    base: m.base_color,
                    kd: (1.0 - 0.8 * metallic) * (1.0 - t),
                    kt: constant(m.base_color) * (t * (1.0 - metallic)),
                    ior: 1.0,
                    ks,
                    // r = 0 gives +inf, which the clamp turns into the sharpest highlight.
                    exponent: (2.0 / (alpha * alpha) - 2.0).clamp(1.0, 10_000.0),
                    kr: constant(m.base_color) * (metallic * (1.0 - r)),
                    emission: m.emission,
                    ..Phong::default()
                };
                // KHR_materials_clearcoat: a mirror of 0.04·clearcoat (less its
                // roughness) over what is left of the rest.
                if let Some(cc) = l.clearcoat {
                    let cc = constant(cc).x.clamp(0.0, 1.0);
                    let rc = l.clearcoat_roughness.map_or(0.0, |t| constant(t).y.clamp(0.0, 1.0));
                    let keep = 1.0 - 0.04 * cc;
                    phong.kd *= keep;
                    phong.kt *= keep;
                    phong.ks = phong.ks * keep + 0.04 * cc * rc;
                    phong.kr = phong.kr * keep + Color::splat(0.04 * cc * (1.0 - rc));
                }
                phong
            }
            Material::PrincipledThin(m) => {
                let s = |id| constant(id).x;
                let (trans, diff_trans) = (s(m.spec_trans), s(m.diff_trans) / 2.0);
                let f0 = r0(s(m.eta));
                Phong {
                    base: m.base_color,
                    ka: 0.0,
                    kd: (1.0 - trans) * (1.0 - diff_trans),
                    ks: 0.0,
                    kr: Color::splat(trans * f0),
                    kt: constant(m.base_color) * (trans * (1.0 - f0)),
                    ior: 1.0,
                    emission: m.emission,
                    ..Phong::default()
                }
            }
        }
    }
}

/// Normal-incidence reflectance `((η − 1)/(η + 1))²` of a dielectric.
fn r0(eta: f32) -> f32 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coated(base: CoatedBase) -> Material {
        let t = TextureId;
        Material::Coated(CoatedMaterial {
            base,
            eta: 1.5,
            alpha: t(0),
            thickness: t(0),
            albedo: t(0),
            g: t(0),
            max_depth: 10,
            samples: 1,
            two_sided: true,
            emission: None,
        })
    }

    #[test]
    fn coated_stand_ins_show_the_coat_and_what_is_under_it() {
        // Texture 0 is 0 (a smooth coat), 1 the metal's η = 1.5, 2 its k = 0.
        let constant = |id: TextureId| Color::splat([0.0, 1.5, 0.0][id.0 as usize]);
        let d = coated(CoatedBase::Diffuse { reflectance: TextureId(3) }).whitted(constant);
        assert_eq!((d.base, d.kd), (TextureId(3), 1.0));
        assert!((d.kr - Color::splat(0.04)).abs().max_element() < 1e-6, "{}", d.kr);
        // A metal of the coat's own index is invisible under it: only the coat reflects.
        let c =
            coated(CoatedBase::Conductor { eta: TextureId(1), k: TextureId(2), alpha: TextureId(0) }).whitted(constant);
        assert_eq!((c.kd, c.ks), (0.0, 0.0));
        assert!((c.kr - Color::splat(0.04)).abs().max_element() < 1e-6, "{}", c.kr);
    }

    #[test]
    fn sheet_and_blend_stand_ins() {
        // Texture 0 is 1, 1 is 0.75, 2 is 0.5.
        let constant = |id: TextureId| Color::splat([1.0, 0.75, 0.5][id.0 as usize]);
        let sheet = Material::ThinDielectric(ThinDielectricMaterial {
            int_ior: 1.5,
            ext_ior: 1.0,
            specular_reflectance: TextureId(0),
            specular_transmittance: TextureId(1),
            emission: None,
        });
        let p = sheet.whitted(constant);
        // R0 = 0.04, so the sheet reflects 0.08/1.04; an index of 1: no bend.
        let r = 0.08 / 1.04;
        assert!((p.kr - Color::splat(r)).abs().max_element() < 1e-6, "{}", p.kr);
        assert!((p.kt - Color::splat(0.75 * (1.0 - r))).abs().max_element() < 1e-6, "{}", p.kt);
        assert_eq!((p.ior, p.kd), (1.0, 0.0));
        let blend = |w| {
            Material::Blend(BlendMaterial {
                weight: TextureId(w),
                materials: Box::new([sheet.clone(), Material::Phong(Phong { kd: 0.3, ..Phong::default() })]),
                mode: BlendMode::Mixture,
                emission: Some(Emission { radiance: Color::ONE, two_sided: false }),
            })
        };
        // w = 0.5 favours the second, 0.75 too; the blend's own emission.
        for w in [2, 1] {
            let p = blend(w).whitted(constant);
            assert_eq!((p.kd, p.emission.map(|e| e.radiance)), (0.3, Some(Color::ONE)));
        }
        assert_eq!(blend(0).textures(), vec![TextureId(0), TextureId(0), TextureId(1), Phong::default().base]);
    }
}
