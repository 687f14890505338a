//! The error function and its inverse in `f32`, for sampling the Beckmann
//! distribution's visible normals (Mitsuba's `dr::erf` and `dr::erfinv`).
//!
//! Both are polynomial fits of our own (Chebyshev fits made with mpmath, then
//! rounded to `f32`), in the shapes that keep `f32` accurate:
//! - `erf(x) = x·P(x²)` for |x| < 1, `1 − exp(Q(|x| − 2.5))` (Q fits
//!   `ln erfc`) up to 3.92, where `erfc` falls below half an ulp of 1;
//!   within 2.5·10⁻⁷ absolute of the exact value everywhere (a few ulps).
//! - `erfinv(y) = y·P(w − 2.5)` for `w = −ln((1 − y)(1 + y)) < 5` and
//!   `y·P(√w − 3)` beyond (the split of Giles, "Approximating the erfinv
//!   function", GPU Computing Gems 2011); within 6·10⁻⁷ relative, which is
//!   what the conditioning of `erfinv` near ±1 allows from an `f32` argument.

use std::f32::consts::FRAC_2_SQRT_PI;

/// `erf(x)/x` in powers of `x²` (highest first), |x| < 1; it starts at 2/√π.
const ERF_SMALL: [f32; 8] = [
    -9.667045e-6,
    1.1265959e-4,
    -8.4840803e-4,
    5.2210316e-3,
    -2.686543e-2,
    1.1283782e-1,
    -3.7612638e-1,
    FRAC_2_SQRT_PI,
];
/// `ln erfc(a)` in powers of `a − 2.5`, 1 ≤ a < 3.92.
const ERFC_LOG: [f32; 10] = [
    -6.364582e-8,
    1.6235538e-6,
    -1.2979755e-5,
    7.735825e-5,
    -4.2071202e-4,
    2.1652027e-3,
    -1.0858156e-2,
    -9.438937e-1,
    -5.3526807,
    -7.806815,
];
/// `erfinv(y)/y` in powers of `w − 2.5`, w < 5.
const ERFINV_CENTRAL: [f32; 10] = [
    -8.931926e-9,
    2.3335968e-8,
    4.6813136e-7,
    -3.4639852e-6,
    -4.97242e-6,
    2.1834939e-4,
    -1.2527264e-3,
    -4.177393e-3,
    2.4664028e-1,
    1.5014094,
];
/// `erfinv(y)/y` in powers of `√w − 3`, w ≥ 5.
const ERFINV_TAIL: [f32; 10] = [
    1.1634544e-5,
    -4.3385233e-5,
    -1.4493077e-4,
    1.2213188e-3,
    -3.4111557e-3,
    5.7600373e-3,
    -7.7075204e-3,
    9.44004e-3,
    1.0016813,
    2.8329768,
];

#[inline]
fn horner(c: &[f32], x: f32) -> f32 {
    c[1..].iter().fold(c[0], |r, &a| r * x + a)
}

/// The error function `erf(x) = 2/√π ∫₀ˣ e^(−t²) dt`; ±1 at ±∞, NaN for NaN.
pub fn erf(x: f32) -> f32 {
    let a = x.abs();
    if a < 1.0 {
        x * horner(&ERF_SMALL, x * x)
    } else if a < 3.92 {
        (1.0 - horner(&ERFC_LOG, a - 2.5).exp()).copysign(x)
    } else if a.is_nan() {
        x
    } else {
        1.0f32.copysign(x)
    }
}

/// The inverse of [`erf`] on (−1, 1): ±∞ at ±1, NaN beyond.
pub fn erfinv(y: f32) -> f32 {
    // (1 − y) is exact near ±1, where 1 − y² would lose its digits.
    let w = -((1.0 - y) * (1.0 + y)).ln();
    let p = if w < 5.0 { horner(&ERFINV_CENTRAL, w - 2.5) } else { horner(&ERFINV_TAIL, w.sqrt() - 3.0) };
    p * y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::chi2::gamma_q;

    /// erf in f64 by the incomplete gamma function: erfc(x) = Q(½, x²).
    fn erf64(x: f64) -> f64 {
        (1.0 - gamma_q(0.5, x * x)).copysign(x)
    }

    #[test]
    fn erf_is_accurate_everywhere() {
        let mut worst = (0.0, 0.0);
        for i in -50_000..=50_000 {
            let x = i as f32 * 1e-4;
            let e = (f64::from(erf(x)) - erf64(f64::from(x))).abs();
            if e > worst.0 {
                worst = (e, f64::from(x));
            }
        }
        assert!(worst.0 < 2.5e-7, "erf is {:e} off at {}", worst.0, worst.1);
        assert_eq!((erf(f32::INFINITY), erf(f32::NEG_INFINITY), erf(0.0)), (1.0, -1.0, 0.0));
        assert!(erf(f32::NAN).is_nan());
        // Odd, and exactly so.
        assert!((-1000..1000).all(|i| erf(i as f32 * 0.0047) == -erf(-(i as f32) * 0.0047)));
    }

    #[test]
    fn erfinv_inverts_erf() {
        // Relative error of erfinv(y) against the root x of erf64(x) = y,
        // read through the derivative: δx = (erf64(x) − y)/erf'(x).
        let check = |y: f32| {
            let x = f64::from(erfinv(y));
            let slope = 2.0 / std::f64::consts::PI.sqrt() * (-x * x).exp();
            ((erf64(x) - f64::from(y)) / slope / x.abs().max(1e-30)).abs()
        };
        let mut worst = (0.0, 0.0f32);
        let near_one = (2..24).map(|k| 1.0 - 2f32.powi(-k));
        for y in (1..20_000).map(|i| i as f32 / 20_000.0).chain(near_one) {
            for y in [y, -y] {
                let e = check(y);
                if e > worst.0 {
                    worst = (e, y);
                }
            }
        }
        assert!(worst.0 < 6e-7, "erfinv is {:e} off (relative) at {}", worst.0, worst.1);
        assert_eq!(erfinv(0.0), 0.0);
        assert_eq!(erfinv(1.0), f32::INFINITY);
        assert!(erfinv(1.5).is_nan());
    }
}
