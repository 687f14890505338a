//! Disney's principled BSDF as Mitsuba 3's `principled` plugin computes it
//! (Burley 2012, "Physically Based Shading at Disney", and 2015, "Extending
//! the Disney BRDF to a BSDF with Integrated Subsurface Scattering").
//!
//! Four lobes, weighted by the parameters:
//! - **diffuse** (weight `(1 − metallic)(1 − spec_trans)`): Burley's diffuse
//!   with retro-reflection, blended towards the Hanrahan–Krueger-like "fake
//!   subsurface" by `flatness`, plus the **sheen** (Schlick weight of the
//!   angle between the half vector and `wi`);
//! - **main specular reflection**: anisotropic GGX whose Fresnel blends the
//!   exact dielectric Fresnel (untinted part) with Schlick's of the base
//!   colour (`metallic`) and of the tinted dielectric (`spec_tint`);
//! - **specular transmission** (weight `(1 − metallic)·spec_trans`): a rough
//!   dielectric of the same GGX, tinted by `√base_color`;
//! - **clearcoat**: GTR1 normals, Schlick's Fresnel at `R0 = 0.04`, a fixed
//!   GGX masking of α = 0.25.
//!
//! From inside (`wo.z < 0`) only the dielectric part is left: reflection and
//! transmission weighted by `(1 − metallic)·spec_trans`.
//!
//! Sampling is Mitsuba's too, including its quirk: the probabilities of the
//! lobes are computed from the Fresnel term of the GGX normal drawn *before*
//! the lobe is chosen, while [`Principled::pdf`] uses the half vector of the
//! final direction. With transmission (`spec_trans > 0`, from outside) the
//! probability of having chosen the diffuse or clearcoat lobe therefore
//! differs slightly from what `pdf` says, so samples of those lobes are not
//! distributed exactly by `pdf`; Mitsuba's renders (our references) carry
//! the same small bias, so we keep it. Everywhere else `pdf` is the density.

use super::dielectric::{fresnel, refract_about};
use super::microfacet::Microfacet;
use super::principled_parts::{
    Gtr1, calc_schlick, clearcoat_g, compatible, dist_params, ggx, lerp, schlick_r0, schlick_weight, tint,
};
use super::{BsdfSample, reflect_about, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// How often each lobe is sampled, relative to its share of the energy
/// (Mitsuba's `*_sampling_rate` parameters, all 1 by default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipledRates {
    /// The cosine-weighted diffuse lobe (`diffuse_reflectance_sampling_rate`).
    pub diffuse: f32,
    /// The main specular lobes (`main_specular_sampling_rate`).
    pub specular: f32,
    /// The clearcoat (`clearcoat_sampling_rate`).
    pub clearcoat: f32,
}

impl Default for PrincipledRates {
    fn default() -> Self {
        Self { diffuse: 1.0, specular: 1.0, clearcoat: 1.0 }
    }
}

/// The principled BSDF at one point: every parameter read from its texture.
/// Two-sided by nature (it sees its inside through `spec_trans`).
#[derive(Clone, Debug, PartialEq)]
pub struct Principled {
    /// Base colour: the diffuse albedo, the metal's normal-incidence colour,
    /// the tint of sheen, specular and transmission.
    pub base_color: Color,
    /// Disney roughness in [0, 1]; the GGX α is its square.
    pub roughness: f32,
    /// Anisotropy in [0, 1]: 0 isotropic, 1 stretched along the tangent.
    pub anisotropic: f32,
    /// Metalness in [0, 1].
    pub metallic: f32,
    /// Share of the dielectric that transmits, in [0, 1].
    pub spec_trans: f32,
    /// Relative index of refraction (interior over exterior), never 1.
    pub eta: f32,
    /// Share of the dielectric reflection tinted by the base colour.
    pub spec_tint: f32,
    /// Sheen strength.
    pub sheen: f32,
    /// Share of the sheen tinted by the base colour.
    pub sheen_tint: f32,
    /// Blend of the diffuse towards the fake subsurface, in [0, 1].
    pub flatness: f32,
    /// Clearcoat strength.
    pub clearcoat: f32,
    /// Clearcoat glossiness: 0 is GTR1 α = 0.1, 1 is α = 0.001.
    pub clearcoat_gloss: f32,
    /// Sampling rates of the lobes.
    pub rates: PrincipledRates,
}

impl Default for Principled {
    /// Mitsuba's defaults: base colour 0.5, roughness 0.5, `specular` 0.5
    /// (η = 1.5), every other weight 0.
    fn default() -> Self {
        Self {
            base_color: Color::splat(0.5),
            roughness: 0.5,
            anisotropic: 0.0,
            metallic: 0.0,
            spec_trans: 0.0,
            eta: specular_to_eta(0.5),
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            clearcoat: 0.0,
            clearcoat_gloss: 0.0,
            rates: PrincipledRates::default(),
        }
    }
}

/// Mitsuba's map from Disney's `specular` (normal-incidence reflectance
/// `0.08·specular`) to the relative index: `η = 2/(1 − √(0.08·specular)) − 1`.
pub fn specular_to_eta(specular: f32) -> f32 {
    2.0 / (1.0 - (0.08 * specular).sqrt()) - 1.0
}

/// The normalised probabilities of the lobes (diffuse, clearcoat, specular
/// transmission, specular reflection) for Fresnel reflectance `f`.
fn lobe_probabilities(b: &Principled, front: bool, f: f32) -> [f32; 4] {
    let (brdf, bsdf) = b.weights();
    let (mut diffuse, mut clearcoat, mut trans, mut reflect) = if front {
        (
            brdf * b.rates.diffuse,
            0.25 * b.clearcoat * b.rates.clearcoat,
            b.rates.specular * bsdf * (1.0 - f),
            b.rates.specular * (1.0 - bsdf * (1.0 - f)),
        )
    } else {
        // Mitsuba leaves transmission out of the inside's choice when the
        // material has none (`spec_trans` 0; its `m_has_spec_trans`).
        (0.0, 0.0, if b.spec_trans > 0.0 { 1.0 - f } else { 0.0 }, f)
    };
    let rcp = 1.0 / (diffuse + clearcoat + trans + reflect);
    diffuse *= rcp;
    clearcoat *= rcp;
    trans *= rcp;
    reflect *= rcp;
    [diffuse, clearcoat, trans, reflect]
}

impl Principled {
    /// Weights of the reflective dielectric-and-diffuse part and of the
    /// transmissive part: `(1 − metallic)(1 − spec_trans)`, `(1 − metallic)·spec_trans`.
    fn weights(&self) -> (f32, f32) {
        let d = 1.0 - self.metallic;
        (d * (1.0 - self.spec_trans), d * self.spec_trans)
    }

    fn ggx(&self) -> Microfacet {
        ggx(dist_params(self.anisotropic, self.roughness))
    }

    /// The half vector of `(wo, wi)` on the upper side, whether the pair is a
    /// reflection, and `η` along the path; `None` where the two directions
    /// cancel.
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, bool, f32)> {
        let reflect = wo.z * wi.z > 0.0;
        let eta_path = if wo.z > 0.0 { self.eta } else { 1.0 / self.eta };
        let h = wo + wi * if reflect { 1.0 } else { eta_path };
        let len = h.length();
        if !(len > 0.0) {
            return None;
        }
        let h = h / len;
        Some((if h.z < 0.0 { -h } else { h }, reflect, eta_path))
    }

    /// `f(wo, wi)·|cos θi|`.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        let (co, ci) = (wo.z, wi.z);
        if co == 0.0 {
            return Color::ZERO;
        }
        let (brdf, bsdf) = self.weights();
        let front = co > 0.0;
        let Some((wh, reflect, eta_path)) = self.half_vector(wo, wi) else { return Color::ZERO };
        let refract = co * ci < 0.0;
        let ggx = self.ggx();
        let (f, ..) = fresnel(wo.dot(wh), self.eta);
        let refl_ok = reflect && compatible(wh, wo, wi, co, true);
        let refr_ok = refract && compatible(wh, wo, wi, co, false);
        let base = self.base_color;
        let mut value = Color::ZERO;
        // Every lobe needs a compatible microfacet or the front's reflection.
        if !(refl_ok || refr_ok || (reflect && front)) {
            return value;
        }
        let (d, g) = (ggx.d(wh), ggx.g(wo, wi, wh));

        if refl_ok && f > 0.0 {
            value += self.fresnel(f, wo.dot(wh), front, bsdf) * (d * g / (4.0 * co.abs()));
        }
        if refr_ok && bsdf > 0.0 && f < 1.0 {
            // Radiance transport: the solid angle compression 1/η².
            let scale = 1.0 / (eta_path * eta_path);
            let (dot_o, dot_i) = (wo.dot(wh), wi.dot(wh));
            let denom = dot_o + eta_path * dot_i;
            let t = scale * (1.0 - f) * d * g * eta_path * eta_path * dot_o * dot_i / (co * denom * denom);
            value += Color::new(base.x.sqrt(), base.y.sqrt(), base.z.sqrt()) * (bsdf * t.abs());
        }
        if refl_ok && front && self.clearcoat > 0.0 {
            let fcc = calc_schlick(Color::splat(0.04), wo.dot(wh), self.eta).x;
            let dcc = Gtr1::clearcoat(self.clearcoat_gloss).d(wh);
            value += Color::splat(self.clearcoat * 0.25 * fcc * dcc * clearcoat_g(wo, wi, wh) * ci.abs());
        }
        if reflect && front && brdf > 0.0 {
            let (fo, fi) = (schlick_weight(ci.abs()), schlick_weight(co.abs()));
            let f_diff = (1.0 - 0.5 * fi) * (1.0 - 0.5 * fo);
            let cos_d = wh.dot(wi);
            let rr = 2.0 * self.roughness * cos_d * cos_d;
            let f_retro = rr * (fo + fi + fo * fi * (rr - 1.0));
            let mut lobe = f_diff + f_retro;
            if self.flatness != 0.0 {
                // Fake subsurface (Hanrahan–Krueger), its Fss90 flattening
                // the retro-reflection by roughness.
                let fss90 = rr / 2.0;
                let fss = lerp(1.0, fss90, fo) * lerp(1.0, fss90, fi);
                let f_ss = 1.25 * (fss * (1.0 / (ci.abs() + co.abs()) - 0.5) + 0.5);
                lobe = lerp(lobe, f_ss, self.flatness);
            }
            value += base * (brdf * ci.abs() * FRAC_1_PI * lobe);
            if self.sheen > 0.0 && self.metallic < 1.0 {
                let fd = schlick_weight(cos_d.abs());
                let c_sheen = Color::ONE.lerp(tint(base), self.sheen_tint);
                value += c_sheen * (self.sheen * (1.0 - self.metallic) * fd * ci.abs());
            }
        }
        value
    }

    /// The main specular lobe's Fresnel term (Mitsuba's `principled_fresnel`):
    /// from outside, the untinted dielectric share of the exact reflectance
    /// `f` plus Schlick's reflectance of the metal (`R0` = base colour) and of
    /// the tinted dielectric (`R0` = the base colour's hue times the
    /// dielectric's own `R0`); from inside, `bsdf·f`.
    fn fresnel(&self, f: f32, cos_i: f32, front: bool, bsdf: f32) -> Color {
        if !front {
            return Color::splat(bsdf * f);
        }
        let m = self.metallic;
        let mut schlick = Color::ZERO;
        if m != 0.0 {
            schlick += calc_schlick(self.base_color, cos_i, self.eta) * m;
        }
        if self.spec_tint != 0.0 {
            let eta_it = if cos_i >= 0.0 { self.eta } else { 1.0 / self.eta };
            let r0 = tint(self.base_color) * schlick_r0(eta_it);
            schlick += calc_schlick(r0, cos_i, self.eta) * ((1.0 - m) * self.spec_tint);
        }
        Color::splat((1.0 - m) * (1.0 - self.spec_tint) * f) + schlick
    }

    /// Solid-angle density of [`Principled::sample`] producing `wi` (see the
    /// module docs for where it differs from the sampler's).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let co = wo.z;
        if co == 0.0 {
            return 0.0;
        }
        let front = co > 0.0;
        let Some((wh, reflect, eta_path)) = self.half_vector(wo, wi) else { return 0.0 };
        let refract = wo.z * wi.z < 0.0;
        let (f, ..) = fresnel(wo.dot(wh), self.eta);
        let [p_diffuse, p_clearcoat, p_trans, p_reflect] = lobe_probabilities(self, front, f);
        let (dot_o, dot_i) = (wo.dot(wh), wi.dot(wh));
        let dwh_dwi = if reflect {
            (1.0 / (4.0 * dot_i)).abs()
        } else {
            let denom = dot_o + eta_path * dot_i;
            (eta_path * eta_path * dot_i / (denom * denom)).abs()
        };
        let ggx = self.ggx();
        let up = if co < 0.0 { -wo } else { wo };
        let mut pdf = 0.0;
        if reflect && compatible(wh, wo, wi, co, true) {
            pdf += p_reflect * ggx.pdf_visible(up, wh) * dwh_dwi;
            if p_clearcoat > 0.0 {
                pdf += p_clearcoat * Gtr1::clearcoat(self.clearcoat_gloss).pdf(wh) * dwh_dwi;
            }
        }
        if reflect {
            pdf += p_diffuse * wi.z * FRAC_1_PI;
        }
        if refract && p_trans > 0.0 && compatible(wh, wo, wi, co, false) {
            pdf += p_trans * ggx.pdf_visible(up, wh) * dwh_dwi;
        }
        pdf
    }

    /// Samples `wi`: a GGX normal visible from `wo` is drawn first; its
    /// Fresnel term sets the lobes' probabilities; `u_lobe` picks diffuse,
    /// clearcoat, transmission or reflection in that order; the chosen lobe
    /// maps `u` (the same `u` the normal came from) to a direction.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let co = wo.z;
        if co == 0.0 {
            return None;
        }
        let front = co > 0.0;
        let (_, bsdf) = self.weights();
        if !front && !(bsdf > 0.0) {
            return None;
        }
        let up = if co < 0.0 { -wo } else { wo };
        let m = self.ggx().sample_visible_slopes(up, u);
        let (f, cos_t, eta_it, eta_ti) = fresnel(wo.dot(m), self.eta);
        let [p_diffuse, p_clearcoat, p_trans, _] = lobe_probabilities(self, front, f);
        let (wi, eta) = if u_lobe < p_diffuse {
            let wi = sample_cosine_hemisphere(u);
            if !(co * wi.z > 0.0) {
                return None;
            }
            (wi, 1.0)
        } else if u_lobe < p_diffuse + p_clearcoat {
            let m = Gtr1::clearcoat(self.clearcoat_gloss).sample(u);
            let wi = reflect_about(wo, m);
            if !(co * wi.z > 0.0 && compatible(m, wo, wi, co, true)) {
                return None;
            }
            (wi, 1.0)
        } else if u_lobe < p_diffuse + p_clearcoat + p_trans {
            let wi = refract_about(wo, m, cos_t, eta_ti);
            if !(co * wi.z < 0.0 && compatible(m, wo, wi, co, false)) {
                return None;
            }
            (wi, eta_it)
        } else {
            let wi = reflect_about(wo, m);
            if !(co * wi.z > 0.0 && compatible(m, wo, wi, co, true)) {
                return None;
            }
            (wi, 1.0)
        };
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample { wi, weight: self.eval(wo, wi) / pdf, pdf, delta: false, eta })
    }
}
