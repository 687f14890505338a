//! Smooth coated diffuse surfaces (Mitsuba's `plastic`).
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
//! A delta reflection of weight F plus the base: exactly Mitsuba's `plastic`.
//! The rough coat, Mitsuba's `roughplastic`, is [`RoughPlastic`](super::RoughPlastic):
//! there `F` in the base becomes the rough coat's tabulated transmittance.
//!
//! Lobe choice follows Mitsuba: the coat is chosen with probability
//! `F·w / (F·w + (1 − F)(1 − w))`, `w` = `specular_sampling_weight`
//! `= mean(specular)/(mean(diffuse) + mean(specular))`.

use super::{BsdfSample, cosine_hemisphere_pdf, mean, reflect_local, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use crate::optics::fresnel_dielectric;

/// A smooth dielectric coat over a diffuse base.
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
}

impl Default for Plastic {
    /// Mitsuba's defaults: white-ish polypropylene, diffuse 0.5.
    fn default() -> Self {
        Self {
            diffuse_reflectance: Color::splat(0.5),
            specular_reflectance: Color::ONE,
            int_ior: 1.49,
            ext_ior: 1.0,
            nonlinear: false,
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

    /// The base times `cos θi`; the coat's delta lobe is excluded.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Color::ZERO;
        }
        self.base(wo, wi)
    }

    /// Pdf of the base's lobe (the delta lobe has none).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let ps = self.prob_specular(self.f(wo.z));
        (1.0 - ps) * cosine_hemisphere_pdf(wi)
    }

    /// Picks the coat or the base by [`Plastic`]'s sampling weight.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let f_o = self.f(wo.z);
        let ps = self.prob_specular(f_o);
        if u_lobe < ps {
            let weight = self.specular_reflectance * (f_o / ps);
            return Some(BsdfSample { wi: reflect_local(wo), weight, pdf: ps, delta: true, eta: 1.0 });
        }
        let wi = sample_cosine_hemisphere(u);
        let pdf = (1.0 - ps) * cosine_hemisphere_pdf(wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample { wi, weight: self.base(wo, wi) / pdf, pdf, delta: false, eta: 1.0 })
    }
}
