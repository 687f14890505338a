//! Lambertian reflection and Lambertian transmission (pbrt-v4's
//! `DiffuseTransmissionBxDF`): `f = R/π` towards the side `wo` is on, `T/π`
//! towards the other. Two-sided by nature (both faces alike).
//!
//! Sampling is pbrt's: reflection with probability `max(R)/(max(R) + max(T))`
//! (the largest channels), else transmission, each cosine-weighted on its
//! side.

use super::{BsdfSample, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// A diffuse reflector and transmitter.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffuseTransmission {
    /// Albedo of reflection per channel, in [0, 1].
    pub reflectance: Color,
    /// Albedo of transmission per channel, in [0, 1].
    pub transmittance: Color,
}

impl Default for DiffuseTransmission {
    /// pbrt-v4's defaults: 0.25 each.
    fn default() -> Self {
        Self { reflectance: Color::splat(0.25), transmittance: Color::splat(0.25) }
    }
}

impl DiffuseTransmission {
    /// The probabilities of sampling reflection and transmission; `None`
    /// when both albedos are black.
    #[inline]
    fn lobe_probabilities(&self) -> Option<(f32, f32)> {
        let (pr, pt) = (self.reflectance.max_element().max(0.0), self.transmittance.max_element().max(0.0));
        let sum = pr + pt;
        (sum > 0.0).then(|| (pr / sum, pt / sum))
    }

    /// `R/π·|cos θi|` on `wo`'s side, `T/π·|cos θi|` on the other.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z == 0.0 || wi.z == 0.0 {
            return Color::ZERO;
        }
        let albedo = if wo.z * wi.z > 0.0 { self.reflectance } else { self.transmittance };
        albedo * (FRAC_1_PI * wi.z.abs())
    }

    /// The lobe's probability times the cosine density on its side.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z == 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        let Some((pr, pt)) = self.lobe_probabilities() else { return 0.0 };
        let lobe = if wo.z * wi.z > 0.0 { pr } else { pt };
        lobe * wi.z.abs() * FRAC_1_PI
    }

    /// Reflection or transmission by `u_lobe`, then a cosine-weighted
    /// direction on that side.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let (pr, pt) = self.lobe_probabilities()?;
        let mut wi = sample_cosine_hemisphere(u);
        if wi.z <= 0.0 {
            return None;
        }
        let reflect = u_lobe < pr;
        // On wo's side for reflection, the other for transmission.
        if (wo.z < 0.0) == reflect {
            wi.z = -wi.z;
        }
        let (albedo, lobe) = if reflect { (self.reflectance, pr) } else { (self.transmittance, pt) };
        let pdf = lobe * wi.z.abs() * FRAC_1_PI;
        Some(BsdfSample { wi, weight: albedo / lobe, pdf, delta: false, eta: 1.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::Bsdf;
    use crate::bsdf::chi2::{Fit, chi2_test};
    use crate::bsdf::tests::{albedo, dir_deg};

    fn sheet(r: Color, t: Color) -> Bsdf<'static> {
        Bsdf::DiffuseTransmission(DiffuseTransmission { reflectance: r, transmittance: t })
    }

    /// χ² of the samples against the pdf on both sides, from both sides, for
    /// sheets that mostly reflect, mostly transmit, or do only one; and
    /// every sample's weight is `eval/pdf`.
    #[test]
    fn chi2_both_sides() {
        let sheets = [
            sheet(Color::new(0.7, 0.2, 0.1), Color::new(0.1, 0.2, 0.25)),
            sheet(Color::splat(0.1), Color::new(0.3, 0.8, 0.5)),
            sheet(Color::ZERO, Color::splat(0.6)),
            sheet(Color::splat(0.6), Color::ZERO),
        ];
        let mut failures = Vec::new();
        let mut case = 0;
        for b in &sheets {
            for wo in [dir_deg(0.0), dir_deg(50.0), -dir_deg(70.0)] {
                case += 1;
                let r = chi2_test(b, wo, 200_000, 700 + case, Fit::Exact);
                // 12 cases at significance 0.01 overall (Šidák).
                let per_case = 1.0 - 0.99f64.powf(1.0 / 12.0);
                if r.p_value < per_case || r.weight_mismatches > 0 || r.outside_support > 0 {
                    failures.push(format!("{b:?} at {wo}: {r:?}"));
                }
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    /// The albedo is `R + T` per channel, wherever the light comes from:
    /// nothing is lost, nothing created.
    #[test]
    fn albedo_is_reflectance_plus_transmittance() {
        let (r, t) = (Color::new(0.6, 0.3, 0.05), Color::new(0.3, 0.5, 0.9));
        for wo in [dir_deg(0.0), dir_deg(60.0), -dir_deg(30.0)] {
            let (a, sigma) = albedo(&sheet(r, t), wo, 400_000, 31, false);
            let expected = r + t;
            for c in 0..3 {
                // The weight is constant per lobe: the error is the lobe choice's.
                assert!((a[c] - expected[c]).abs() < 6.0 * sigma.max(1e-3), "{wo}: {a} vs {expected}");
            }
        }
    }

    #[test]
    fn closed_forms() {
        let b =
            DiffuseTransmission { reflectance: Color::new(0.5, 0.2, 0.1), transmittance: Color::new(0.1, 0.3, 0.2) };
        let (up, down) = (dir_deg(40.0), -dir_deg(20.0));
        let f = b.eval(up, up);
        assert!((f - b.reflectance * (up.z * FRAC_1_PI)).abs().max_element() < 1e-7);
        let f = b.eval(up, down);
        assert!((f - b.transmittance * (down.z.abs() * FRAC_1_PI)).abs().max_element() < 1e-7);
        // Seen from below, its own side is below.
        assert_eq!(b.eval(down, -up), b.reflectance * (up.z * FRAC_1_PI));
        // Sampled by the largest channels: 0.5 against 0.3.
        assert!((b.pdf(up, up) - 0.625 * up.z * FRAC_1_PI).abs() < 1e-7);
        assert!((b.pdf(up, down) - 0.375 * down.z.abs() * FRAC_1_PI).abs() < 1e-7);
        let black = DiffuseTransmission { reflectance: Color::ZERO, transmittance: Color::ZERO };
        assert_eq!((black.pdf(up, up), black.sample(up, 0.5, Vec2::splat(0.5))), (0.0, None));
        let s = b.sample(up, 0.9, Vec2::new(0.3, 0.6)).unwrap();
        assert!(s.wi.z < 0.0 && !s.delta && s.eta == 1.0);
        let s = b.sample(down, 0.1, Vec2::new(0.3, 0.6)).unwrap();
        assert!(s.wi.z < 0.0, "reflected on the side it is seen from");
    }
}
