//! A thin dielectric sheet (Mitsuba 3's `thindielectric`, pbrt-v4's
//! `ThinDielectricBxDF`): two parallel smooth interfaces so close together
//! that light crossing them is not displaced, let alone bent.
//!
//! Light inside the sheet bounces between its faces: of what one face
//! reflects (`R`, the single-interface Fresnel reflectance at the angle of
//! incidence) and transmits (`T = 1 − R`), the sheet reflects
//! `R + T²R + T²R³ + … = R + T²R/(1 − R²)` and transmits the rest. pbrt-v4
//! writes it so; Mitsuba writes the same number as `2R/(1 + R)`
//! (`R + (1 − R)²R/((1 − R)(1 + R)) = 2R/(1 + R)`). Prism computes
//! Mitsuba's form; [`sheet_reflectance_pbrt`] is pbrt's, and the tests check
//! that the two agree to `f32` rounding.
//!
//! Both lobes are deltas: the mirror direction, chosen with probability
//! `R'`, and `−wo` straight through, with weight 1 times the tints
//! (Mitsuba's `specular_reflectance` and `specular_transmittance`; pbrt's
//! weight `R'/(R'/(R' + T'))` is 1 too). The straight-through lobe crosses no
//! index (`eta` 1): radiance keeps its value. Mitsuba types it a null lobe,
//! pbrt a specular transmission; both path tracers count it as a bounce,
//! sample no light at the sheet (it has no smooth lobe) and block shadow rays
//! with it, and so does Prism.

use super::BsdfSample;
use super::dielectric::fresnel;
use super::reflect_local;
use crate::math::{Color, Vec2, Vec3};

/// A thin sheet of relative index `eta` (sheet over surroundings).
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectric {
    /// Index of refraction of the sheet over that around it.
    pub eta: f32,
    /// Factor on reflection; 1 for physical realism.
    pub specular_reflectance: Color,
    /// Factor on transmission; 1 for physical realism.
    pub specular_transmittance: Color,
}

impl Default for ThinDielectric {
    /// Mitsuba's defaults: BK7 glass (1.5046) in air (1.000277).
    fn default() -> Self {
        Self { eta: 1.5046 / 1.000_277, specular_reflectance: Color::ONE, specular_transmittance: Color::ONE }
    }
}

/// The sheet's reflectance `2R/(1 + R)` (Mitsuba's form) for single-face
/// reflectance `r`.
#[inline]
pub fn sheet_reflectance(r: f32) -> f32 {
    r * (2.0 / (1.0 + r))
}

/// The sheet's reflectance as pbrt-v4 computes it: `R + T²R/(1 − R²)` with
/// `T = 1 − R` (left at `R` where `R = 1`).
#[inline]
pub fn sheet_reflectance_pbrt(r: f32) -> f32 {
    let t = 1.0 - r;
    if r < 1.0 { r + t * t * r / (1.0 - r * r) } else { r }
}

impl ThinDielectric {
    /// The sheet's reflectance seen from `wo` (either side: both faces are
    /// alike).
    #[inline]
    pub fn reflectance(&self, wo: Vec3) -> f32 {
        sheet_reflectance(fresnel(wo.z.abs(), self.eta).0)
    }

    /// Zero: both lobes are deltas.
    pub fn eval(&self, _wo: Vec3, _wi: Vec3) -> Color {
        Color::ZERO
    }

    /// Zero: both lobes are deltas.
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3) -> f32 {
        0.0
    }

    /// The mirror direction with probability `R'`, else straight through.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, _u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let r = self.reflectance(wo);
        Some(if u_lobe < r {
            BsdfSample { wi: reflect_local(wo), weight: self.specular_reflectance, pdf: r, delta: true, eta: 1.0 }
        } else {
            BsdfSample { wi: -wo, weight: self.specular_transmittance, pdf: 1.0 - r, delta: true, eta: 1.0 }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::Bsdf;
    use crate::bsdf::tests::dir_deg;
    use crate::optics::fresnel_dielectric;
    use crate::sampler::Rng;

    /// The geometric series of bounces inside the sheet, summed term by term
    /// in f64: what leaves on the side it came from.
    fn series(r: f64) -> f64 {
        let t = 1.0 - r;
        r + (0..2000).map(|k| t * t * r.powi(2 * k + 1)).sum::<f64>()
    }

    #[test]
    fn both_forms_are_the_sum_of_the_internal_bounces() {
        for i in 0..=1000 {
            let r = i as f32 / 1000.0;
            let (mitsuba, pbrt) = (sheet_reflectance(r), sheet_reflectance_pbrt(r));
            let exact = series(f64::from(r));
            // The series converges slowly near R = 1; both forms are exact there.
            let tol = if r < 0.99 { 2e-7 } else { 1e-3 };
            assert!((f64::from(mitsuba) - exact).abs() <= tol, "R {r}: {mitsuba} vs {exact}");
            assert!((mitsuba - pbrt).abs() <= 2.0 * f32::EPSILON * mitsuba.max(1e-30), "R {r}: {mitsuba} vs {pbrt}");
        }
        assert_eq!((sheet_reflectance(0.0), sheet_reflectance(1.0)), (0.0, 1.0));
    }

    #[test]
    fn normal_incidence_closed_form() {
        // R = ((η − 1)/(η + 1))² = 0.04 for η = 1.5, so R' = 0.08/1.04.
        let b = ThinDielectric { eta: 1.5, ..ThinDielectric::default() };
        assert!((b.reflectance(Vec3::Z) - 0.08 / 1.04).abs() < 1e-6);
        // Seen from behind the same.
        assert_eq!(b.reflectance(-Vec3::Z), b.reflectance(Vec3::Z));
        // Grazing: everything is reflected.
        assert!((b.reflectance(dir_deg(89.999)) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn transmission_goes_straight_through_and_keeps_radiance() {
        let b = Bsdf::ThinDielectric(ThinDielectric {
            eta: 1.7,
            specular_reflectance: Color::new(0.9, 0.8, 0.7),
            specular_transmittance: Color::new(0.5, 0.6, 0.4),
        });
        for deg in [0.0, 30.0, 60.0, 85.0] {
            for wo in [dir_deg(deg), -dir_deg(deg)] {
                let r = sheet_reflectance(fresnel_dielectric(wo.z.abs(), 1.0, 1.7));
                let t = b.sample(wo, 0.999_999, Vec2::ZERO).unwrap();
                assert_eq!((t.wi, t.eta, t.delta), (-wo, 1.0, true));
                assert_eq!(t.weight, Color::new(0.5, 0.6, 0.4));
                assert!((t.pdf - (1.0 - r)).abs() < 1e-6);
                let m = b.sample(wo, 0.0, Vec2::ZERO).unwrap();
                assert_eq!((m.wi, m.weight, m.eta), (Vec3::new(-wo.x, -wo.y, wo.z), Color::new(0.9, 0.8, 0.7), 1.0));
                assert!((m.pdf - r).abs() < 1e-6);
                assert_eq!((b.eval(wo, -wo), b.pdf(wo, m.wi)), (Color::ZERO, 0.0));
            }
        }
        assert!(b.is_delta() && b.has_transmission() && b.chooses_lobe());
    }

    /// Untinted, the sheet loses nothing: every sample carries weight 1, and
    /// the share reflected is `R'`.
    #[test]
    fn energy_is_conserved_and_split_by_the_sheet_reflectance() {
        let b = Bsdf::ThinDielectric(ThinDielectric { eta: 1.5, ..ThinDielectric::default() });
        let mut rng = Rng::for_sample(9, 0, 0);
        for deg in [0.0, 45.0, 75.0] {
            let wo = dir_deg(deg);
            let n = 200_000;
            let (mut reflected, mut total) = (0usize, 0.0f64);
            for _ in 0..n {
                let s = b.sample(wo, rng.next_f32(), Vec2::ZERO).unwrap();
                total += f64::from(s.weight.x);
                reflected += usize::from(s.wi.z > 0.0);
            }
            assert_eq!(total, n as f64);
            let expected = f64::from(sheet_reflectance(fresnel_dielectric(wo.z, 1.0, 1.5)));
            let share = reflected as f64 / n as f64;
            // 5 standard errors of a binomial share.
            let sigma = (expected * (1.0 - expected) / n as f64).sqrt();
            assert!((share - expected).abs() < 5.0 * sigma, "{deg}°: {share} vs {expected}");
        }
    }
}
