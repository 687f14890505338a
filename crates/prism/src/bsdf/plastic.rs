//! Coated diffuse surfaces (Mitsuba's `plastic`, and a rough variant).
//!
//! A dielectric coat of relative index `η = int_ior/ext_ior` over a Lambertian
//! base. Light that enters the coat scatters diffusely, and part of it is
//! reflected back down by the inside of the coat again and again; summing that
//! geometric series gives the base term
//!
//! `f_base = R/(1 − Fdr_int) · (1 − F(cos θi))(1 − F(cos θo)) / (π η²)`
//!
//! with `Fdr_int` the coat's diffuse reflectance seen from inside (Mitsuba's
//! `nonlinear = false`; `nonlinear = true` uses `R/(1 − R·Fdr_int)`, which
//! darkens and saturates colours as real varnish does). With `R = 1` the
//! albedo is `F(cos θo) + (1 − F(cos θo))·(1 − Fdr_ext)/(η²(1 − Fdr_int)) = 1`,
//! since `1 − Fdr_ext = η²(1 − Fdr_int)`.
//!
//! Smooth coat (`alpha == 0`): a delta reflection of weight F plus the base,
//! exactly Mitsuba's `plastic`. Rough coat (`alpha > 0`), our approximation
//! of Mitsuba's `roughplastic`: the coat reflects by GGX microfacets with
//! dielectric Fresnel, and the base keeps the smooth-coat factors above.
//! Mitsuba instead replaces `F(cos θ)` in the base by the rough coat's
//! tabulated directional albedo; using the smooth F keeps the model free of
//! tables. Its albedo is `E_coat(θo) + (1 − F(cos θo))·R` (the base term
//! integrates exactly as for the smooth coat), which stays ≤ 1 because the
//! GGX coat's single-scattering albedo `E_coat` exceeded `F(cos θo)` by at
//! most 2·10⁻⁴ in our sweep (α 0.05–1, θo 0–89°; at α = 0.05, 30°): masking
//! removes more than the off-normal microfacets' larger Fresnel adds. That is
//! measured, not proven, and the furnace test guards it. (Mitsuba's Fdr fits
//! themselves make white smooth plastic reflect 1.0012 at normal incidence.) At α → 0 the model tends to the smooth coat.
//!
//! Lobe choice follows Mitsuba: the coat is chosen with probability
//! `F·w / (F·w + (1 − F)(1 − w))`, `w` = `specular_sampling_weight`
//! `= mean(specular)/(mean(diffuse) + mean(specular))`.

use super::microfacet::Ggx;
use super::{BsdfSample, cosine_hemisphere_pdf, mean, reflect_about, reflect_local, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use crate::optics::fresnel_dielectric;

/// A dielectric coat over a diffuse base.
#[derive(Clone, Debug, PartialEq)]
pub struct Plastic {
    /// Albedo of the diffuse base.
    pub diffuse_reflectance: Color,
    /// Factor on the coat's reflection; 1 for physical realism.
    pub specular_reflectance: Color,
    /// Index of refraction of the coat (Mitsuba: polypropylene, 1.49).
    pub int_ior: f32,
    /// Index of refraction outside (Mitsuba: air, 1.000277; we default to 1).
    pub ext_ior: f32,
    /// Account for the colour shift of internal scattering (`R/(1 − R·Fdr)`).
    pub nonlinear: bool,
    /// GGX roughness of the coat as Mitsuba's `alpha`; 0 for a smooth coat.
    pub alpha: f32,
}

impl Default for Plastic {
    /// Mitsuba's defaults: white-ish polypropylene, diffuse 0.5, smooth.
    fn default() -> Self {
        Self {
            diffuse_reflectance: Color::splat(0.5),
            specular_reflectance: Color::ONE,
            int_ior: 1.49,
            ext_ior: 1.0,
            nonlinear: false,
            alpha: 0.0,
        }
    }
}

/// Diffuse Fresnel reflectance `Fdr(η) = ∫ F(cos θ)·cos θ dω / π` of an
/// interface with relative index `η` (the index beyond the interface over the
/// index on the light's side), by published fits: Egan & Hilgeman (1973) for
/// `η < 1` and d'Eon & Irving (2011) for `η ≥ 1` (Mitsuba's
/// `fresnel_diffuse_reflectance`).
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    } else {
        let i = 1.0 / eta;
        let (i2, i3) = (i * i, i * i * i);
        0.919_317 - 3.4793 * i + 6.753_35 * i2 - 7.809_89 * i3 + 4.985_54 * i2 * i2 - 1.368_81 * i2 * i3
    }
}

impl Plastic {
    fn eta(&self) -> f32 {
        self.int_ior / self.ext_ior
    }

    /// Coat reflectance for light from outside at cosine `c`.
    fn f(&self, c: f32) -> f32 {
        fresnel_dielectric(c, self.ext_ior, self.int_ior)
    }

    fn specular_sampling_weight(&self) -> f32 {
        let (d, s) = (mean(self.diffuse_reflectance), mean(self.specular_reflectance));
        if d + s > 0.0 { s / (d + s) } else { 0.5 }
    }

    /// Probability of sampling the coat given its reflectance `f_o` towards `wo`.
    fn prob_specular(&self, f_o: f32) -> f32 {
        let w = self.specular_sampling_weight();
        let (ps, pd) = (f_o * w, (1.0 - f_o) * (1.0 - w));
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    /// `f_base·cos θi`, the coated diffuse term.
    fn base(&self, wo: Vec3, wi: Vec3) -> Color {
        let eta = self.eta();
        let fdr_int = fresnel_diffuse_reflectance(1.0 / eta);
        let r = self.diffuse_reflectance;
        let r = if self.nonlinear { r / (Color::ONE - r * fdr_int) } else { r / (1.0 - fdr_int) };
        r * ((1.0 - self.f(wo.z)) * (1.0 - self.f(wi.z)) * cosine_hemisphere_pdf(wi) / (eta * eta))
    }

    /// `D·G·F/(4 cos θo)` of the rough coat (includes `cos θi`).
    fn coat(&self, ggx: &Ggx, wo: Vec3, wi: Vec3) -> Color {
        let m = (wo + wi).normalize();
        let f = self.f(wo.dot(m));
        self.specular_reflectance * (f * ggx.d(m) * ggx.g(wo, wi, m) / (4.0 * wo.z))
    }

    fn coat_pdf(ggx: &Ggx, wo: Vec3, wi: Vec3) -> f32 {
        let m = (wo + wi).normalize();
        ggx.g1(wo, m) * ggx.d(m) / (4.0 * wo.z)
    }

    /// Base plus (rough) coat, times `cos θi`; the smooth coat's delta lobe is excluded.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Color::ZERO;
        }
        let base = self.base(wo, wi);
        if self.alpha <= 0.0 { base } else { base + self.coat(&Ggx::new(self.alpha), wo, wi) }
    }

    /// Mixture pdf of the two lobes (only the base for a smooth coat).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let ps = self.prob_specular(self.f(wo.z));
        let diffuse = (1.0 - ps) * cosine_hemisphere_pdf(wi);
        if self.alpha <= 0.0 { diffuse } else { diffuse + ps * Self::coat_pdf(&Ggx::new(self.alpha), wo, wi) }
    }

    /// Picks the coat or the base by [`Plastic`]'s sampling weight.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let f_o = self.f(wo.z);
        let ps = self.prob_specular(f_o);
        let specular = u_lobe < ps;
        if self.alpha <= 0.0 {
            if specular {
                let weight = self.specular_reflectance * (f_o / ps);
                return Some(BsdfSample { wi: reflect_local(wo), weight, pdf: ps, delta: true, eta: 1.0 });
            }
            let wi = sample_cosine_hemisphere(u);
            let pdf = (1.0 - ps) * cosine_hemisphere_pdf(wi);
            if !(pdf > 0.0) {
                return None;
            }
            return Some(BsdfSample { wi, weight: self.base(wo, wi) / pdf, pdf, delta: false, eta: 1.0 });
        }
        let wi = if specular {
            reflect_about(wo, Ggx::new(self.alpha).sample_visible(wo, u))
        } else {
            sample_cosine_hemisphere(u)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample { wi, weight: self.eval(wo, wi) / pdf, pdf, delta: false, eta: 1.0 })
    }
}
