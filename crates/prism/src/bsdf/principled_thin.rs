//! The thin principled BSDF, as Mitsuba 3's `principledthin` computes it
//! (Burley 2015, §5): a surface of no thickness, so it looks the same from
//! both sides and light leaves it undeflected.
//!
//! Lobes: the diffuse, retro-reflection, fake subsurface and sheen of the
//! principled BSDF (weight `(1 − spec_trans)(1 − diff_trans/2)`); a
//! Lambertian transmission (`(1 − spec_trans)·diff_trans/2`); and, weighted
//! by `spec_trans`, a GGX reflection (Fresnel of a dielectric of index `eta`,
//! tinted by `spec_tint`) and a GGX "transmission" that is that reflection
//! mirrored through the surface, rougher by `0.65·eta − 0.35` (Burley's
//! figure 15) and tinted by the base colour. Every direction is first turned
//! to the front (`wo.z > 0`).

use super::dielectric::fresnel;
use super::microfacet::Microfacet;
use super::principled_parts::{calc_schlick, compatible, dist_params, ggx, lerp, schlick_r0, schlick_weight, tint};
use super::{BsdfSample, reflect_about, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// How often each lobe is sampled, relative to its weight (Mitsuba's
/// `*_sampling_rate` parameters, all 1 by default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipledThinRates {
    /// The specular reflection (`specular_reflectance_sampling_rate`).
    pub specular_reflection: f32,
    /// The specular transmission (`specular_transmittance_sampling_rate`).
    pub specular_transmission: f32,
    /// The diffuse reflection (`diffuse_reflectance_sampling_rate`).
    pub diffuse_reflection: f32,
    /// The diffuse transmission (`diffuse_transmittance_sampling_rate`).
    pub diffuse_transmission: f32,
}

impl Default for PrincipledThinRates {
    fn default() -> Self {
        Self {
            specular_reflection: 1.0,
            specular_transmission: 1.0,
            diffuse_reflection: 1.0,
            diffuse_transmission: 1.0,
        }
    }
}

/// The thin principled BSDF at one point: every parameter read from its
/// texture.
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledThin {
    /// Base colour.
    pub base_color: Color,
    /// Disney roughness in [0, 1].
    pub roughness: f32,
    /// Anisotropy in [0, 1].
    pub anisotropic: f32,
    /// Share of the specular (reflection and transmission) lobes, in [0, 1].
    pub spec_trans: f32,
    /// Index of refraction of the sheet.
    pub eta: f32,
    /// Share of the specular reflection tinted by the base colour.
    pub spec_tint: f32,
    /// Sheen strength.
    pub sheen: f32,
    /// Share of the sheen tinted by the base colour.
    pub sheen_tint: f32,
    /// Blend of the diffuse towards the fake subsurface, in [0, 1].
    pub flatness: f32,
    /// Diffuse transmission in [0, 2]: 0 only reflects, 2 only transmits.
    pub diff_trans: f32,
    /// Sampling rates of the lobes.
    pub rates: PrincipledThinRates,
}

impl Default for PrincipledThin {
    /// Mitsuba's defaults: base colour 0.5, roughness 0.5, η 1.5, every
    /// weight 0.
    fn default() -> Self {
        Self {
            base_color: Color::splat(0.5),
            roughness: 0.5,
            anisotropic: 0.0,
            spec_trans: 0.0,
            eta: 1.5,
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            diff_trans: 0.0,
            rates: PrincipledThinRates::default(),
        }
    }
}

/// `v` turned to the side of `s`: `v` for `s ≥ 0`, `−v` for `s < 0`.
#[inline]
fn mulsign(v: Vec3, s: f32) -> Vec3 {
    if s < 0.0 { -v } else { v }
}

impl PrincipledThin {
    /// The reflection's GGX and the transmission's, rougher by `0.65·η − 0.35`.
    fn distributions(&self) -> (Microfacet, Microfacet) {
        let scaled = (0.65 * self.eta - 0.35) * self.roughness;
        (ggx(dist_params(self.anisotropic, self.roughness)), ggx(dist_params(self.anisotropic, scaled)))
    }

    /// Normalised probabilities of specular reflection, specular
    /// transmission, diffuse reflection and diffuse transmission.
    fn lobe_probabilities(&self) -> [f32; 4] {
        let (st, dt, r) = (self.spec_trans, self.diff_trans / 2.0, &self.rates);
        let p = [
            st * r.specular_reflection / 2.0,
            st * r.specular_transmission / 2.0,
            r.diffuse_reflection * (1.0 - st) * (1.0 - dt),
            r.diffuse_transmission * (1.0 - st) * dt,
        ];
        let rcp = 1.0 / (p[0] + p[1] + p[2] + p[3]);
        p.map(|x| x * rcp)
    }

    /// The half vector of `wo` (front) and `wi` mirrored to the front.
    fn half_vector(wo: Vec3, wi: Vec3) -> Vec3 {
        (wo + Vec3::new(wi.x, wi.y, wi.z.abs())).normalize()
    }

    /// `f(wo, wi)·|cos θi|`.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z == 0.0 {
            return Color::ZERO;
        }
        // The sheet is symmetric: look at it from the front.
        let (wi, wo) = (mulsign(wi, wo.z), mulsign(wo, wo.z));
        let (co, ci) = (wo.z, wi.z);
        let (reflect, refract) = (ci > 0.0, ci < 0.0);
        let wh = Self::half_vector(wo, wi);
        let (st, dt, base) = (self.spec_trans, self.diff_trans / 2.0, self.base_color);
        let mut value = Color::ZERO;
        if st > 0.0 {
            let (f, ..) = fresnel(wo.dot(wh), self.eta);
            let (reflection, transmission) = self.distributions();
            if reflect && compatible(wh, wo, wi, co, true) {
                let mut f_thin = Color::splat(f * (1.0 - self.spec_tint));
                if self.spec_tint != 0.0 {
                    let r0 = tint(base) * schlick_r0(self.eta);
                    f_thin += calc_schlick(r0, wo.dot(wh), self.eta) * self.spec_tint;
                }
                value += f_thin * (st * reflection.d(wh) * reflection.g(wo, wi, wh) / (4.0 * co));
            }
            if refract && compatible(wh, wo, wi, co, false) {
                let t = st * (1.0 - f) * transmission.d(wh) * transmission.g(wo, wi, wh) / (4.0 * co);
                value += base * t;
            }
        }
        if reflect && st < 1.0 && dt < 1.0 {
            let (fo, fi) = (schlick_weight(ci.abs()), schlick_weight(co));
            let f_diff = (1.0 - 0.5 * fi) * (1.0 - 0.5 * fo);
            let cos_d = wh.dot(wi);
            let rr = 2.0 * self.roughness * cos_d * cos_d;
            let f_retro = rr * (fo + fi + fo * fi * (rr - 1.0));
            let mut lobe = f_diff + f_retro;
            if self.flatness != 0.0 {
                let fss90 = rr / 2.0;
                let fss = lerp(1.0, fss90, fo) * lerp(1.0, fss90, fi);
                let f_ss = 1.25 * (fss * (1.0 / (ci.abs() + co) - 0.5) + 0.5);
                lobe = lerp(lobe, f_ss, self.flatness);
            }
            value += base * ((1.0 - st) * ci * FRAC_1_PI * (1.0 - dt) * lobe);
            if self.sheen > 0.0 {
                let fd = schlick_weight(cos_d.abs());
                let c_sheen = Color::ONE.lerp(tint(base), self.sheen_tint);
                value += c_sheen * (self.sheen * (1.0 - st) * fd * (1.0 - dt) * ci.abs());
            }
        }
        if refract && st < 1.0 && dt > 0.0 {
            value += base * ((1.0 - st) * dt * FRAC_1_PI * ci.abs());
        }
        value
    }

    /// Solid-angle density of [`PrincipledThin::sample`] producing `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z == 0.0 {
            return 0.0;
        }
        let (wi, wo) = (mulsign(wi, wo.z), mulsign(wo, wo.z));
        let (reflect, refract) = (wi.z > 0.0, wi.z < 0.0);
        let [p_sr, p_st, p_dr, p_dt] = self.lobe_probabilities();
        let mut pdf = 0.0;
        if self.spec_trans > 0.0 {
            let mirrored = Vec3::new(wi.x, wi.y, wi.z.abs());
            let wh = Self::half_vector(wo, wi);
            let dwh_dwi = (1.0 / (4.0 * mirrored.dot(wh))).abs();
            let (reflection, transmission) = self.distributions();
            if reflect && compatible(wh, wo, wi, wo.z, true) {
                pdf += p_sr * reflection.pdf_visible(wo, wh) * dwh_dwi;
            }
            if refract && compatible(wh, wo, wi, wo.z, false) {
                pdf += p_st * transmission.pdf_visible(wo, wh) * dwh_dwi;
            }
        }
        if reflect {
            pdf += p_dr * wi.z * FRAC_1_PI;
        }
        if refract {
            pdf += p_dt * -wi.z * FRAC_1_PI;
        }
        pdf
    }

    /// Samples `wi`: `u_lobe` picks specular reflection, specular
    /// transmission, diffuse reflection or diffuse transmission in that
    /// order, `u` the direction of the chosen lobe.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let side = wo.z;
        let front = mulsign(wo, side);
        let [p_sr, p_st, p_dr, _] = self.lobe_probabilities();
        let wi = if u_lobe < p_sr {
            let m = self.distributions().0.sample_visible_slopes(front, u);
            let wi = reflect_about(front, m);
            if !(wi.z > 0.0 && compatible(m, front, wi, front.z, true)) {
                return None;
            }
            wi
        } else if u_lobe < p_sr + p_st {
            // The reflection, mirrored through the sheet.
            let m = self.distributions().1.sample_visible_slopes(front, u);
            let r = reflect_about(front, m);
            let wi = Vec3::new(r.x, r.y, -r.z);
            if !(wi.z < 0.0 && compatible(m, front, wi, front.z, false)) {
                return None;
            }
            wi
        } else if u_lobe < p_sr + p_st + p_dr {
            sample_cosine_hemisphere(u)
        } else if self.diff_trans > 0.0 {
            -sample_cosine_hemisphere(u)
        } else {
            return None;
        };
        let wi = mulsign(wi, side);
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample { wi, weight: self.eval(wo, wi) / pdf, pdf, delta: false, eta: 1.0 })
    }
}
