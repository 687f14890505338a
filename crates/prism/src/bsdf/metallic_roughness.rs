//! glTF 2.0's metallic-roughness BRDF, as the specification's Appendix B
//! defines it (and not as any one renderer approximates it):
//!
//! ```text
//! material        = mix(dielectric_brdf, metal_brdf, metallic)
//! metal_brdf      = conductor_fresnel(f0 = baseColor, bsdf = specular_brdf(α = roughness²))
//! dielectric_brdf = fresnel_mix(ior = 1.5, base = diffuse_brdf(baseColor), layer = specular_brdf(α))
//! ```
//!
//! - `specular_brdf(α) = D·V`: GGX `D = α²χ⁺(n·h)/(π((n·h)²(α² − 1) + 1)²)` and
//!   the height-correlated Smith visibility
//!   `V = G₂/(4|n·l||n·v|)`, `G₂ = χ⁺(h·l)χ⁺(h·v)/(1 + Λ(l) + Λ(v))`,
//!   `Λ(w) = (√(1 + α²tan²θ_w) − 1)/2`, which is Appendix B's
//!   `V = χ⁺χ⁺/(|n·l|√(α² + (1 − α²)(n·v)²) + |n·v|√(α² + (1 − α²)(n·l)²))`;
//! - `diffuse_brdf(c) = c/π` (Lambert);
//! - Schlick's Fresnel `F = f0 + (1 − f0)(1 − |v·h|)⁵` with the half vector:
//!   `conductor_fresnel(f0, b) = b·F(f0)` and
//!   `fresnel_mix(ior, base, layer) = (1 − F)·base + F·layer` with
//!   `f0 = ((1 − ior)/(1 + ior))²` (0.04 for glTF's 1.5; `KHR_materials_ior`
//!   gives another).
//!
//! The specification warns that `fresnel_mix` is not energy conserving (the
//! diffuse base is weighted by `1 − F` of the half vector of each pair of
//! directions, not by what the specular layer leaves over): seen at grazing
//! angles a white dielectric reflects slightly more than it receives, and a
//! rough one loses what GGX's single scattering loses. Prism renders the
//! model as written (Blender's importer gives Cycles its own Principled BSDF
//! instead); the test `white_furnace_of_appendix_b` measures both effects.
//!
//! `KHR_materials_transmission` replaces a share `transmission` of the
//! dielectric's diffuse base by a specular transmission tinted by the base
//! colour, `fresnel_mix(ior, base = mix(diffuse_brdf(baseColor),
//! specular_btdf(α)·baseColor, transmission), layer = specular_brdf(α))`.
//! Without `KHR_materials_volume` the surface is a thin wall (the
//! extension's default): light passes through unbent, so `specular_btdf` of
//! a direction below the surface is `specular_brdf` of that direction
//! mirrored to the front (the extension's thin-walled BTDF).
//!
//! Sampling: the specular layer by GGX's visible normals (Heitz 2018, the
//! normal mirrored into `wi`; for the transmission, that direction mirrored
//! below the surface), the diffuse base by the cosine, chosen with
//! probability by the share each would carry seen along `wo`'s own Fresnel
//! (`F(n·wo)`); the pdf of every direction is the sum of the lobes' pdfs so
//! weighted (one-sample MIS), and the weight is `f·|cos|/pdf`.

use super::microfacet::Microfacet;
use super::{BsdfSample, cosine_hemisphere_pdf, mean, reflect_about, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// The metallic-roughness BRDF at one point: every parameter already read
/// from its texture (base colour × factor × vertex colour, metallic and
/// roughness × their factors).
#[derive(Clone, Debug, PartialEq)]
pub struct MetallicRoughness {
    /// Base colour, linear RGB in [0, 1]: the diffuse albedo of the
    /// dielectric and the normal-incidence reflectance of the metal.
    pub base_color: Color,
    /// Metalness in [0, 1] (the mix of the two BRDFs).
    pub metallic: f32,
    /// Perceptual roughness in [0, 1]; GGX's α is its square.
    pub roughness: f32,
    /// Index of refraction of the dielectric (1.5; `KHR_materials_ior`).
    pub ior: f32,
    /// Share of the dielectric's diffuse base that is a thin wall's specular
    /// transmission instead (`KHR_materials_transmission`), in [0, 1].
    pub transmission: f32,
}

impl Default for MetallicRoughness {
    /// glTF's defaults: white, metallic 1, roughness 1, ior 1.5, no transmission.
    fn default() -> Self {
        Self { base_color: Color::ONE, metallic: 1.0, roughness: 1.0, ior: 1.5, transmission: 0.0 }
    }
}

/// Schlick's Fresnel `f0 + (1 − f0)(1 − c)⁵`.
#[inline]
fn schlick(f0: Color, c: f32) -> Color {
    let k = (1.0 - c.clamp(0.0, 1.0)).powi(5);
    f0 + (Color::ONE - f0) * k
}

/// GGX's `D(m) = α²/(π((m.z)²(α² − 1) + 1)²)` for a unit `m` above the
/// surface, its denominator written `m.x² + m.y² + m.z²α²` so that it does
/// not cancel to 0 in f32 for the smallest α near the normal (where
/// [`Microfacet::d`]'s `c²(α² − 1) + 1` does; the other BSDFs are smooth
/// mirrors there).
#[inline]
fn ggx_d(alpha2: f32, m: Vec3) -> f32 {
    if m.z <= 0.0 {
        return 0.0;
    }
    let t = m.x * m.x + m.y * m.y + m.z * m.z * alpha2;
    alpha2 * FRAC_1_PI / (t * t)
}

/// Smith's `Λ` of GGX at polar cosine `z`: `(√(1 + α²tan²θ) − 1)/2`.
#[inline]
fn lambda(alpha2: f32, z: f32) -> f32 {
    let z2 = z * z;
    0.5 * ((alpha2 * (1.0 - z2).max(0.0) / z2 + 1.0).sqrt() - 1.0)
}

impl MetallicRoughness {
    /// GGX's α (clamped away from 0 by [`Microfacet::new`], so a roughness of
    /// 0 is a very sharp lobe rather than a delta).
    fn distribution(&self) -> Microfacet {
        let r = self.roughness.clamp(0.0, 1.0);
        Microfacet::ggx(r * r)
    }

    /// The dielectric's normal-incidence reflectance `((1 − ior)/(1 + ior))²`.
    pub fn f0_dielectric(&self) -> f32 {
        let r = (1.0 - self.ior) / (1.0 + self.ior);
        r * r
    }

    /// Base colour, metallic and transmission clamped to their ranges.
    fn clamped(&self) -> (Color, f32, f32) {
        let base = self.base_color.clamp(Color::ZERO, Color::ONE);
        (base, self.metallic.clamp(0.0, 1.0), self.transmission.clamp(0.0, 1.0))
    }

    /// `(F_dielectric, F_metal)` at `cos = |v·h|`.
    #[inline]
    fn fresnels(&self, base: Color, c: f32) -> (Color, Color) {
        (schlick(Color::splat(self.f0_dielectric()), c), schlick(base, c))
    }

    /// `f(wo, wi)·|cos θi|`; zero unless `wo` is above the surface, and
    /// below it (`wi.z < 0`) the thin wall's transmission.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z <= 0.0 || wi.z == 0.0 {
            return Color::ZERO;
        }
        let (base, metallic, transmission) = self.clamped();
        if wi.z < 0.0 {
            // KHR_materials_transmission's thin wall: the specular lobe of
            // the light mirrored to the front, tinted by the base colour.
            if transmission == 0.0 || metallic == 1.0 {
                return Color::ZERO;
            }
            let mirrored = Vec3::new(wi.x, wi.y, -wi.z);
            let h = (wo + mirrored).normalize();
            let (f_d, _) = self.fresnels(base, wo.dot(h));
            let btdf = self.specular(wo, mirrored, h);
            return (Color::ONE - f_d) * base * (btdf * transmission * (1.0 - metallic) * mirrored.z);
        }
        let h = (wo + wi).normalize();
        let c = wo.dot(h);
        let (f_d, f_m) = self.fresnels(base, c);
        let spec = self.specular(wo, wi, h);
        let dielectric = (Color::ONE - f_d) * base * (FRAC_1_PI * (1.0 - transmission)) + f_d * spec;
        let metal = f_m * spec;
        (dielectric * (1.0 - metallic) + metal * metallic) * wi.z
    }

    /// `specular_brdf(α) = D(h)·V(wo, wi)` (without the cosine).
    #[inline]
    fn specular(&self, wo: Vec3, wi: Vec3, h: Vec3) -> f32 {
        if wo.dot(h) <= 0.0 || wi.dot(h) <= 0.0 {
            return 0.0;
        }
        let alpha2 = self.distribution().alpha().powi(2);
        let g2 = 1.0 / (1.0 + lambda(alpha2, wo.z) + lambda(alpha2, wi.z));
        ggx_d(alpha2, h) * g2 / (4.0 * wo.z * wi.z)
    }

    /// Density of the visible normal `m` from `wo`,
    /// `G1(wo, m)·max(0, wo·m)·D(m)/wo.z` ([`Microfacet::pdf_visible`] with
    /// [`ggx_d`]).
    fn pdf_visible(&self, wo: Vec3, m: Vec3) -> f32 {
        let mf = self.distribution();
        mf.g1(wo, m) * wo.dot(m).max(0.0) * ggx_d(mf.alpha().powi(2), m) / wo.z
    }

    /// The probabilities of sampling the specular reflection and the thin
    /// wall's transmission from `wo` (the diffuse lobe has the rest): their
    /// shares of what the surface would scatter seen along the normal with
    /// `wo`'s Fresnel (all to the specular lobe where the others carry
    /// nothing).
    fn lobe_probabilities(&self, wo: Vec3) -> (f32, f32) {
        let (base, metallic, transmission) = self.clamped();
        let (f_d, f_m) = self.fresnels(base, wo.z);
        let spec = mean(f_d) * (1.0 - metallic) + mean(f_m) * metallic;
        let under = mean((Color::ONE - f_d) * base) * (1.0 - metallic);
        let total = spec + under;
        if !(total > 0.0) {
            return (1.0, 0.0);
        }
        (spec / total, under * transmission / total)
    }

    /// The specular lobe's density of `wi` (above the surface) from `wo`.
    fn specular_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let h = (wo + wi).normalize();
        let c = wo.dot(h);
        if c > 0.0 { self.pdf_visible(wo, h) / (4.0 * c) } else { 0.0 }
    }

    /// Solid-angle pdf of [`MetallicRoughness::sample`] producing `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        let (p_spec, p_trans) = self.lobe_probabilities(wo);
        if wi.z < 0.0 {
            return p_trans * self.specular_pdf(wo, Vec3::new(wi.x, wi.y, -wi.z));
        }
        p_spec * self.specular_pdf(wo, wi) + (1.0 - p_spec - p_trans) * cosine_hemisphere_pdf(wi)
    }

    /// The specular reflection, the thin wall's transmission (the specular
    /// lobe mirrored below the surface) or the diffuse lobe, chosen by
    /// `u_lobe` with the probabilities of `lobe_probabilities`; the weight
    /// is `f·|cos|/pdf` with the pdf of all of them.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let (p_spec, p_trans) = self.lobe_probabilities(wo);
        let wi = if u_lobe < p_spec + p_trans {
            let m = self.distribution().sample_visible(wo, u);
            let r = reflect_about(wo, m);
            if r.z <= 0.0 {
                return None;
            }
            if u_lobe < p_spec { r } else { Vec3::new(r.x, r.y, -r.z) }
        } else {
            let d = sample_cosine_hemisphere(u);
            if d.z <= 0.0 {
                return None;
            }
            d
        };
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        let weight = self.eval(wo, wi) / pdf;
        Some(BsdfSample { wi, weight, pdf, delta: false, eta: 1.0 })
    }
}
