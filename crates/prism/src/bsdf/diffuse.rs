//! Lambertian reflection (Mitsuba's `diffuse`).

use super::{BsdfSample, cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// Ideal diffuse reflector: `f = reflectance / π`, sampled by cosine.
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    /// Albedo per channel, in [0, 1] for energy conservation.
    pub reflectance: Color,
}

impl Default for Diffuse {
    /// Mitsuba's default reflectance 0.5.
    fn default() -> Self {
        Self { reflectance: Color::splat(0.5) }
    }
}

impl Diffuse {
    /// `reflectance/π · cos θi`, zero unless both directions are above the surface.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Color::ZERO;
        }
        self.reflectance * (FRAC_1_PI * wi.z)
    }

    /// Cosine-weighted pdf.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        cosine_hemisphere_pdf(wi)
    }

    /// Cosine-weighted sample; the weight is the reflectance itself.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = sample_cosine_hemisphere(u);
        let pdf = cosine_hemisphere_pdf(wi);
        if pdf <= 0.0 {
            return None;
        }
        Some(BsdfSample { wi, weight: self.reflectance, pdf, delta: false, eta: 1.0 })
    }
}
