//! Mitsuba 3's render test (`src/render/tests/test_renders.py`): is an image
//! rendered at `spp` samples per pixel a sample of the same estimator as a
//! converged reference whose per-sample variance is known?
//!
//! Image, reference and variance are converted from linear sRGB to CIE XYZ;
//! the variance is clamped to at least 10⁻⁴; each pixel channel gets
//! `z = |img − ref| · √(spp / var)` and the two-sided p-value
//! `erfc(z / √2)`. With the Šidák-corrected level `α = 1 − 0.99^(1/n)` (`n`
//! the pixel count), a channel passes when `p > α`, and the image passes
//! when at least 99.75 % of its channels do.

use prism::Image;
use prism::math::Color;

/// The result of [`z_test`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZTest {
    /// Fraction of pixel channels with `p > α`.
    pub passed: f64,
    /// The Šidák-corrected significance level.
    pub alpha: f64,
    /// Whether `passed ≥ 0.9975`.
    pub pass: bool,
}

/// The fraction of channels an image must pass.
pub const PASS_FRACTION: f64 = 0.9975;

fn xyz(c: Color) -> [f64; 3] {
    let (r, g, b) = (f64::from(c.x), f64::from(c.y), f64::from(c.z));
    [
        0.412453 * r + 0.357580 * g + 0.180423 * b,
        0.212671 * r + 0.715160 * g + 0.072169 * b,
        0.019334 * r + 0.119193 * g + 0.950227 * b,
    ]
}

/// Mitsuba's test of `image` (rendered at `spp`) against `reference` and its
/// per-sample `variance`, all of one size.
pub fn z_test(image: &Image, reference: &Image, variance: &Image, spp: u32) -> ZTest {
    assert_eq!(image.pixels.len(), reference.pixels.len(), "image and reference sizes differ");
    assert_eq!(image.pixels.len(), variance.pixels.len(), "image and variance sizes differ");
    let n = image.pixels.len();
    let alpha = 1.0 - 0.99f64.powf(1.0 / n as f64);
    let mut ok = 0usize;
    for i in 0..n {
        let (a, r, v) = (xyz(image.pixels[i]), xyz(reference.pixels[i]), xyz(variance.pixels[i]));
        for c in 0..3 {
            let z = (a[c] - r[c]).abs() * (f64::from(spp) / v[c].max(1e-4)).sqrt();
            if erfc(z / std::f64::consts::SQRT_2) > alpha {
                ok += 1;
            }
        }
    }
    let passed = ok as f64 / (3 * n).max(1) as f64;
    ZTest { passed, alpha, pass: passed >= PASS_FRACTION }
}

/// The complementary error function, to a relative error below 1.2·10⁻⁷
/// (the Chebyshev fit of Numerical Recipes, §6.2).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.26551223
        + t * (1.00002368
            + t * (0.37409196
                + t * (0.09678418
                    + t * (-0.18628806
                        + t * (0.27886807
                            + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_matches_known_values() {
        for (x, want) in [
            (0.0, 1.0),
            (0.5, 0.4795001221869535),
            (1.0, 0.15729920705028513),
            (3.0, 2.209049699858544e-5),
            (-1.0, 1.8427007929497148),
        ] {
            assert!((erfc(x) - want).abs() <= 1.2e-7 * want, "erfc({x}) = {} vs {want}", erfc(x));
        }
    }

    #[test]
    fn an_image_far_from_its_reference_fails_and_the_reference_passes() {
        let px = |v: f32| Image { width: 4, height: 4, pixels: vec![Color::splat(v); 16] };
        let (reference, variance) = (px(0.5), px(0.01));
        assert!(z_test(&reference, &reference, &variance, 64).pass);
        // 0.1 away at 64 spp with σ² = 0.01: z = 0.1·√(64/0.01) = 8.
        let t = z_test(&px(0.6), &reference, &variance, 64);
        assert!(!t.pass && t.passed == 0.0, "{t:?}");
    }
}
