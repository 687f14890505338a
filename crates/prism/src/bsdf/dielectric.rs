//! Glass-like interfaces (Mitsuba's `dielectric` and `roughdielectric`).
//!
//! Radiance transport: every transmitted weight and BTDF value carries the
//! factor `1/η_crossed²` (Mitsuba's `TransportMode::Radiance`), where
//! `η_crossed` is [`BsdfSample::eta`] (η entering, 1/η leaving). The
//! transmitted radiance really does change by that factor (the solid angle is
//! compressed on entering a denser medium); an integrator that wants the
//! energy-like throughput for Russian roulette multiplies by `eta²`.

use super::microfacet::{Distribution, Microfacet, microfacet};
use super::{BsdfSample, reflect_about, reflect_local};
use crate::math::{Color, Vec2, Vec3};
use crate::optics::fresnel_dielectric;

/// A dielectric interface with relative index `eta` (interior / exterior):
/// smooth (`alpha == 0`: delta reflection and refraction chosen by Fresnel)
/// or rough (Walter et al. 2007, "Microfacet Models for Refraction through
/// Rough Surfaces", GGX or Beckmann, with visible-normal sampling).
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// Interior over exterior index of refraction.
    pub eta: f32,
    /// Roughness as Mitsuba's `alpha` (along the local x axis, its
    /// `alpha_u`, when anisotropic); 0 for a smooth interface.
    pub alpha: f32,
    /// Roughness along the local y axis (Mitsuba's `alpha_v`) of an
    /// anisotropic interface; `None` for an isotropic one.
    pub alpha_v: Option<f32>,
    /// The microfacet distribution of a rough interface.
    pub distribution: Distribution,
    /// Factor on reflection; 1 for physical realism.
    pub specular_reflectance: Color,
    /// Factor on transmission; 1 for physical realism.
    pub specular_transmittance: Color,
}

impl Default for Dielectric {
    /// Mitsuba's defaults: BK7 glass (1.5046) in air (1.000277), smooth.
    fn default() -> Self {
        Self {
            eta: 1.5046 / 1.000_277,
            alpha: 0.0,
            alpha_v: None,
            distribution: Distribution::Ggx,
            specular_reflectance: Color::ONE,
            specular_transmittance: Color::ONE,
        }
    }
}

/// Fresnel at a dielectric interface of relative index `eta` (interior over
/// exterior) for a direction with cosine `cos_i` to the normal (negative:
/// inside). Returns `(F, cos_t, eta_it, eta_ti)`: the reflectance, the signed
/// cosine of the refracted direction (opposite side; 0 on total internal
/// reflection), and the relative index in the direction of travel and its
/// reciprocal (Mitsuba's `fresnel` contract).
pub fn fresnel(cos_i: f32, eta: f32) -> (f32, f32, f32, f32) {
    let outside = cos_i >= 0.0;
    let (eta_it, eta_ti) = if outside { (eta, 1.0 / eta) } else { (1.0 / eta, eta) };
    let (n_i, n_t) = if outside { (1.0, eta) } else { (eta, 1.0) };
    let c = cos_i.abs().min(1.0);
    let f = fresnel_dielectric(c, n_i, n_t);
    let cos_t2 = 1.0 - eta_ti * eta_ti * (1.0 - c * c);
    let cos_t = if cos_t2 > 0.0 { -cos_t2.sqrt().copysign(cos_i) } else { 0.0 };
    (f, cos_t, eta_it, eta_ti)
}

/// Refraction of `v` about normal `m` given `fresnel`'s `cos_t` and `eta_ti`.
#[inline]
pub(crate) fn refract_about(v: Vec3, m: Vec3, cos_t: f32, eta_ti: f32) -> Vec3 {
    m * (v.dot(m) * eta_ti + cos_t) - v * eta_ti
}

impl Dielectric {
    /// Whether the interface is smooth (delta lobes only).
    pub fn is_smooth(&self) -> bool {
        self.alpha <= 0.0 && self.alpha_v.is_none_or(|v| v <= 0.0)
    }

    fn microfacet(&self) -> Microfacet {
        microfacet(self.distribution, self.alpha, self.alpha_v)
    }

    /// The microfacet normal joining `wo` and `wi` (upper hemisphere), whether
    /// the pair is a reflection, and `eta_it` seen from `wo`; `None` for
    /// grazing or inconsistent configurations.
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, bool, f32)> {
        let (co, ci) = (wo.z, wi.z);
        if co == 0.0 || ci == 0.0 {
            return None;
        }
        let reflect = co * ci > 0.0;
        let eta_it = if co > 0.0 { self.eta } else { 1.0 / self.eta };
        let h = if reflect { wo + wi } else { wo + wi * eta_it };
        let len = h.length();
        if !(len > 0.0) {
            return None;
        }
        let m = h / len * h.z.signum();
        // Either side must see the front of the microfacet.
        if wo.dot(m) * co <= 0.0 || wi.dot(m) * ci <= 0.0 {
            return None;
        }
        Some((m, reflect, eta_it))
    }

    /// `f(wo, wi)·|cos θi|`: Walter et al.'s BRDF and BTDF; zero if smooth.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if self.is_smooth() {
            return Color::ZERO;
        }
        let Some((m, reflect, eta_it)) = self.half_vector(wo, wi) else { return Color::ZERO };
        let mf = self.microfacet();
        let d = mf.d(m);
        let g = mf.g(wo, wi, m);
        let (f, ..) = fresnel(wo.dot(m), self.eta);
        if reflect {
            self.specular_reflectance * (f * d * g / (4.0 * wo.z.abs()))
        } else {
            // Walter's BTDF with η_o² replaced by 1 (radiance: the η² of the
            // solid-angle Jacobian cancels against 1/η²).
            let (om, im) = (wo.dot(m), wi.dot(m));
            let denom = om + eta_it * im;
            let value = (1.0 - f) * d * g * (om * im).abs() / (wo.z.abs() * denom * denom);
            self.specular_transmittance * value
        }
    }

    /// Visible-normal pdf times the Fresnel lobe choice and the Jacobian of
    /// reflection (`1/(4|wi·m|)`) or refraction (`η²|wi·m|/(wo·m + η wi·m)²`).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.is_smooth() {
            return 0.0;
        }
        let Some((m, reflect, eta_it)) = self.half_vector(wo, wi) else { return 0.0 };
        let mf = self.microfacet();
        let wo_up = wo * wo.z.signum();
        let pm = mf.pdf_visible(wo_up, m);
        let (f, ..) = fresnel(wo.dot(m), self.eta);
        let im = wi.dot(m);
        if reflect {
            pm * f / (4.0 * im.abs())
        } else {
            let denom = wo.dot(m) + eta_it * im;
            pm * (1.0 - f) * eta_it * eta_it * im.abs() / (denom * denom)
        }
    }

    /// Chooses reflection with probability F, else refraction; smooth or
    /// about a visible normal. Transmission weights carry `1/η_crossed²`.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        if self.is_smooth() {
            let (f, cos_t, eta_it, eta_ti) = fresnel(wo.z, self.eta);
            return Some(if u_lobe < f {
                BsdfSample { wi: reflect_local(wo), weight: self.specular_reflectance, pdf: f, delta: true, eta: 1.0 }
            } else {
                let wi = Vec3::new(-eta_ti * wo.x, -eta_ti * wo.y, cos_t);
                let weight = self.specular_transmittance * (eta_ti * eta_ti);
                BsdfSample { wi, weight, pdf: 1.0 - f, delta: true, eta: eta_it }
            });
        }
        let mf = self.microfacet();
        let sign = wo.z.signum();
        let wo_up = wo * sign;
        let m = mf.sample_visible(wo_up, u);
        let pm = mf.pdf_visible(wo_up, m);
        let om = wo.dot(m);
        let (f, cos_t, eta_it, eta_ti) = fresnel(om, self.eta);
        if u_lobe < f {
            let wi = reflect_about(wo, m);
            if wi.z * wo.z <= 0.0 {
                return None;
            }
            let pdf = pm * f / (4.0 * wi.dot(m).abs());
            let weight = self.specular_reflectance * mf.g1(wi, m);
            (pdf > 0.0).then_some(BsdfSample { wi, weight, pdf, delta: false, eta: 1.0 })
        } else {
            let wi = refract_about(wo, m, cos_t, eta_ti);
            if wi.z * wo.z >= 0.0 {
                return None;
            }
            let im = wi.dot(m);
            let denom = om + eta_it * im;
            let pdf = pm * (1.0 - f) * eta_it * eta_it * im.abs() / (denom * denom);
            let weight = self.specular_transmittance * (mf.g1(wi, m) * eta_ti * eta_ti);
            (pdf > 0.0).then_some(BsdfSample { wi, weight, pdf, delta: false, eta: eta_it })
        }
    }
}
