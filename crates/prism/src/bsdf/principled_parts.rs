//! The pieces the two principled BSDFs share, as Mitsuba 3's
//! `principledhelpers.h` defines them: Schlick's Fresnel and its weights,
//! Burley's GTR1 distribution of the clearcoat, the roughness map
//! (`roughness² → α`, stretched by `anisotropic`), the check that a
//! microfacet and the macro surface agree on a side.

use super::microfacet::{Distribution, Microfacet};
use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// `(1 − cos)⁵`, with the cosine clamped to [0, 1].
#[inline]
pub(crate) fn schlick_weight(cos: f32) -> f32 {
    let m = (1.0 - cos).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// Linear interpolation `a + t·(b − a)` (drjit's `lerp(a, b, t)`).
#[inline]
pub(crate) fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
}

/// Schlick's reflectance `R0 + (1 − R0)·(1 − cos)⁵` at an interface of
/// relative index `eta`, seen at cosine `cos_i` to the microfacet (negative:
/// inside). Leaving a denser medium, the weight takes the refracted angle
/// (0 under total internal reflection gives the weight 1).
pub(crate) fn calc_schlick(r0: Color, cos_i: f32, eta: f32) -> Color {
    let outside = cos_i >= 0.0;
    let (eta_it, eta_ti) = if outside { (eta, 1.0 / eta) } else { (1.0 / eta, eta) };
    let w = if eta_it > 1.0 {
        schlick_weight(cos_i.abs())
    } else {
        let cos_t2 = 1.0 - (1.0 - cos_i * cos_i) * eta_ti * eta_ti;
        schlick_weight(cos_t2.max(0.0).sqrt())
    };
    Color::splat(w) * (Color::ONE - r0) + r0
}

/// Normal-incidence reflectance `((η − 1)/(η + 1))²`.
#[inline]
pub(crate) fn schlick_r0(eta: f32) -> f32 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// Luminance of linear sRGB (Mitsuba's `luminance`).
#[inline]
pub(crate) fn luminance(c: Color) -> f32 {
    0.212_671 * c.x + 0.715_160 * c.y + 0.072_169 * c.z
}

/// A colour's hue at luminance 1 (white where the luminance is not positive).
#[inline]
pub(crate) fn tint(c: Color) -> Color {
    let lum = luminance(c);
    if lum > 0.0 { c / lum } else { Color::ONE }
}

/// The main specular lobe's roughnesses `(αx, αy)` from Disney's
/// `roughness` and `anisotropic`: `α = roughness²`, stretched along the
/// tangent by `1/√(1 − 0.9·anisotropic)` and squeezed along the bitangent by
/// as much, each at least 0.001.
pub(crate) fn dist_params(anisotropic: f32, roughness: f32) -> (f32, f32) {
    let r2 = roughness * roughness;
    if anisotropic == 0.0 {
        let a = r2.max(0.001);
        return (a, a);
    }
    let aspect = (1.0 - 0.9 * anisotropic).max(0.0).sqrt();
    ((r2 / aspect).max(0.001), (r2 * aspect).max(0.001))
}

/// Whether the microfacet `m` (upper hemisphere) can carry light from `wo`
/// to `wi` (Mitsuba's `mac_mic_compatibility`): both on `m`'s side of the
/// macro surface seen from `wo` (a reflection), or `wi` on the other
/// (a transmission). `cos_o` is the macro cosine of `wo`.
#[inline]
pub(crate) fn compatible(m: Vec3, wo: Vec3, wi: Vec3, cos_o: f32, reflection: bool) -> bool {
    let m = if cos_o < 0.0 { -m } else { m };
    wo.dot(m) > 0.0 && if reflection { wi.dot(m) > 0.0 } else { wi.dot(-m) > 0.0 }
}

/// Burley's GTR1 ("generalised Trowbridge–Reitz", γ = 1) distribution of the
/// clearcoat's normals, `D(m) = (α² − 1)/(π ln α² (1 + (α² − 1) cos²θ))`,
/// sampled by `D·cos θ` (not by visible normals: the clearcoat carries little
/// energy, Mitsuba's choice).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gtr1 {
    alpha2: f32,
}

impl Gtr1 {
    /// The clearcoat's distribution: `α` from 0.1 (gloss 0) to 0.001 (gloss 1).
    pub fn clearcoat(gloss: f32) -> Self {
        let a = lerp(0.1, 0.001, gloss);
        Self { alpha2: a * a }
    }

    /// `D(m)`, 0 where it would be negligible or `m` is below the surface.
    pub fn d(&self, m: Vec3) -> f32 {
        let a2 = self.alpha2;
        let d = (a2 - 1.0) / (PI * a2.ln() * (1.0 + (a2 - 1.0) * m.z * m.z));
        if d * m.z > 1e-20 { d } else { 0.0 }
    }

    /// Density `D(m)·cos θm` of [`Gtr1::sample`].
    pub fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 { 0.0 } else { m.z * self.d(m) }
    }

    /// A normal by `D·cos θ`: `cos²θ = (1 − α^{2(1−u)})/(1 − α²)`.
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let (sin_phi, cos_phi) = (TAU * u.x).sin_cos();
        let a2 = self.alpha2;
        let cos2 = (1.0 - a2.powf(1.0 - u.y)) / (1.0 - a2);
        let sin_theta = (1.0 - cos2).max(0.0).sqrt();
        Vec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos2.max(0.0).sqrt())
    }
}

/// The clearcoat's masking: Smith's separable GGX of fixed `α = 0.25`
/// (Burley's choice), whatever its distribution's gloss.
pub(crate) fn clearcoat_g(wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
    let g1 = |v: Vec3| {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        if v.z == 1.0 {
            return 1.0;
        }
        let c2 = v.z * v.z;
        let tan2 = (1.0 - c2) / c2;
        2.0 / (1.0 + (1.0 + 0.0625 * tan2).sqrt())
    };
    g1(wo) * g1(wi)
}

/// The main specular lobes' anisotropic GGX: `ax` along the frame's first
/// tangent, `ay` along the second, evaluated and sampled as Mitsuba's
/// `MicrofacetDistribution` (visible normals by its slope-space map).
pub(crate) fn ggx((ax, ay): (f32, f32)) -> Microfacet {
    Microfacet::anisotropic(Distribution::Ggx, ax, ay)
}
