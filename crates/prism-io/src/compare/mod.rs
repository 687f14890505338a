//! `prism compare A B`: how far image B is from the reference A.
//!
//! Every metric but FLIP works on the linear values as read (8-bit files
//! decoded from sRGB), over all `3 × width × height` channel values:
//!
//! - RMSE `√(mean (a − b)²)`;
//! - relative MSE `mean (a − b)² / (a² + ε)` with ε = 10⁻², the reference's
//!   own value in the denominator (the form of the denoising literature);
//! - pbrt-v4's relative MSE (`Image::MRSE`, `imgtool diff --metric MRSE`),
//!   `mean (a − b)² / (a + 0.01)²`, which differs: the ε is added before
//!   squaring, and an infinite term is left out of the sum (not the count);
//! - mean absolute difference `mean |a − b|`;
//! - the mean of each channel of each image;
//! - FLIP: the mean of the LDR-FLIP map ([`flip`]). HDR inputs (EXR, PFM) are
//!   clamped to [0, 1] and sRGB-encoded first, i.e. compared as a clamping
//!   8-bit display would show them;
//! - with `--hdr`, HDR-FLIP too: the maximum of LDR-FLIP over the reference
//!   implementation's automatic exposure range through its ACES curve, for
//!   linear images whose values above 1 matter.

pub mod colour;
pub mod flip;
pub mod ztest;

use crate::json;
use crate::{Error, image_file};
use colour::{linear_to_srgb, srgb_to_linear};
use prism::Image;
use prism::math::Color;
use std::path::Path;

/// ε in the relative MSE denominators.
pub const REL_EPSILON: f64 = 1e-2;

/// What `prism compare` reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// Width and height of both images.
    pub size: (u32, u32),
    /// Root mean squared difference over all channel values.
    pub rmse: f64,
    /// Mean of `(a − b)² / (a² + ε)` over all channel values.
    pub relmse: f64,
    /// pbrt-v4's MRSE: mean of `(a − b)² / (a + 0.01)²`, infinite terms left out.
    pub relmse_pbrt: f64,
    /// Mean absolute difference over all channel values.
    pub mae: f64,
    /// Mean of each channel (R, G, B) of the reference.
    pub mean_reference: [f64; 3],
    /// Mean of each channel (R, G, B) of the test image.
    pub mean_test: [f64; 3],
    /// Mean of the LDR-FLIP error map, in [0, 1].
    pub flip: f64,
    /// Mean of the HDR-FLIP map and its exposures, when asked for.
    pub hdr_flip: Option<(f64, flip::Exposures)>,
}

/// The metrics of `test` against `reference` and the LDR-FLIP map. The
/// images must have the same size.
pub fn compare(reference: &Image, test: &Image) -> (Metrics, Vec<f32>) {
    assert_eq!((reference.width, reference.height), (test.width, test.height), "image sizes differ");
    let n = reference.pixels.len().max(1) as f64;
    let (mut se, mut rel, mut rel_pbrt, mut ae) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut mean_r, mut mean_t) = ([0.0f64; 3], [0.0f64; 3]);
    for (a, b) in reference.pixels.iter().zip(&test.pixels) {
        let (a, b) = (a.to_array().map(f64::from), b.to_array().map(f64::from));
        for c in 0..3 {
            let d = a[c] - b[c];
            se += d * d;
            rel += d * d / (a[c] * a[c] + REL_EPSILON);
            // As pbrt does, a term that is not finite (an infinite sample) is skipped.
            let rse = d * d / ((a[c] + 0.01) * (a[c] + 0.01));
            if rse.is_finite() {
                rel_pbrt += rse;
            }
            ae += d.abs();
            mean_r[c] += a[c];
            mean_t[c] += b[c];
        }
    }
    let values = 3.0 * n;
    let map = flip_of(reference, test);
    let flip = map.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let metrics = Metrics {
        size: (reference.width, reference.height),
        rmse: (se / values).sqrt(),
        relmse: rel / values,
        relmse_pbrt: rel_pbrt / values,
        mae: ae / values,
        mean_reference: mean_r.map(|v| v / n),
        mean_test: mean_t.map(|v| v / n),
        flip,
        hdr_flip: None,
    };
    (metrics, map)
}

/// The HDR-FLIP map of two linear images and its exposures.
pub fn hdr_flip_of(reference: &Image, test: &Image) -> (Vec<f32>, flip::Exposures) {
    let rgb = |img: &Image| -> Vec<[f32; 3]> { img.pixels.iter().map(|c| c.to_array()).collect() };
    flip::hdr_flip_map(
        &rgb(reference),
        &rgb(test),
        reference.width as usize,
        reference.height as usize,
        flip::DEFAULT_PPD,
    )
}

/// The LDR-FLIP map of two linear images, each clamped to [0, 1] and
/// sRGB-encoded as an 8-bit display would show it.
pub fn flip_of(reference: &Image, test: &Image) -> Vec<f32> {
    let srgb = |img: &Image| -> Vec<[f32; 3]> {
        img.pixels
            .iter()
            .map(|c| c.to_array().map(|v| linear_to_srgb(if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) })))
            .collect()
    };
    flip::flip_map(
        &srgb(reference),
        &srgb(test),
        reference.width as usize,
        reference.height as usize,
        flip::DEFAULT_PPD,
    )
}

/// The FLIP map through the magma colour map, as a linear image (so that an
/// 8-bit writer stores magma's sRGB values).
pub fn flip_image(width: u32, height: u32, map: &[f32]) -> Image {
    let pixels = map.iter().map(|&e| Color::from_array(flip::magma(e).map(srgb_to_linear))).collect();
    Image { width, height, pixels }
}

/// Reads both files, refuses different sizes, computes the metrics (with
/// HDR-FLIP if `hdr`) and writes the FLIP image (HDR-FLIP's if `hdr`) to
/// `diff` when given.
pub fn compare_files(a: &Path, b: &Path, diff: Option<&Path>, hdr: bool) -> Result<Metrics, Error> {
    if let Some(d) = diff {
        image_file::check_writable(d)?;
    }
    let reference = image_file::read_image(a)?;
    let test = image_file::read_image(b)?;
    if (reference.width, reference.height) != (test.width, test.height) {
        return Err(Error::Sizes {
            a: a.to_owned(),
            a_size: (reference.width, reference.height),
            b: b.to_owned(),
            b_size: (test.width, test.height),
        });
    }
    let (mut metrics, mut map) = compare(&reference, &test);
    if hdr {
        let (hdr_map, exposures) = hdr_flip_of(&reference, &test);
        let mean = hdr_map.iter().map(|&v| f64::from(v)).sum::<f64>() / hdr_map.len().max(1) as f64;
        metrics.hdr_flip = Some((mean, exposures));
        map = hdr_map;
    }
    if let Some(d) = diff {
        image_file::write_image(d, &flip_image(reference.width, reference.height, &map))?;
    }
    Ok(metrics)
}

impl Metrics {
    /// Aligned lines for people.
    pub fn to_text(&self, a: &Path, b: &Path) -> String {
        let rgb = |m: [f64; 3]| format!("{:.6} {:.6} {:.6}", m[0], m[1], m[2]);
        let ratio = |c: usize| {
            if self.mean_reference[c] == 0.0 {
                if self.mean_test[c] == 0.0 { "equal".to_string() } else { "n/a".to_string() }
            } else {
                format!("{:+.3}%", 100.0 * (self.mean_test[c] / self.mean_reference[c] - 1.0))
            }
        };
        let hdr = match self.hdr_flip {
            Some((v, e)) => format!(
                "hdr_flip:    {v:.6}  (mean HDR-FLIP, ACES, {} exposures from {:.3} to {:.3} stops)\n",
                e.count, e.start, e.stop
            ),
            None => String::new(),
        };
        format!(
            "reference:   {} ({}x{})\ntest:        {}\n\
             rmse:        {:.6}\nrelmse:      {:.6}  (mean (a-b)^2 / (a^2 + 0.01), per channel)\n\
             relmse_pbrt: {:.6}  (pbrt-v4 MRSE: mean (a-b)^2 / (a + 0.01)^2)\n\
             mae:         {:.6}\nmean a:      {}\nmean b:      {}\nmean b/a:    {} {} {}\n\
             flip:        {:.6}  (mean LDR-FLIP, 67 ppd)\n{hdr}",
            a.display(),
            self.size.0,
            self.size.1,
            b.display(),
            self.rmse,
            self.relmse,
            self.relmse_pbrt,
            self.mae,
            rgb(self.mean_reference),
            rgb(self.mean_test),
            ratio(0),
            ratio(1),
            ratio(2),
            self.flip
        )
    }

    /// One JSON object, keys as in the text output.
    pub fn to_json(&self, a: &Path, b: &Path) -> String {
        let num = json::number;
        let rgb = |m: [f64; 3]| format!("[{}, {}, {}]", num(m[0]), num(m[1]), num(m[2]));
        format!(
            "{{\"reference\": {}, \"test\": {}, \"width\": {}, \"height\": {}, \"rmse\": {}, \"relmse\": {}, \
             \"relmse_pbrt\": {}, \"mae\": {}, \"mean_reference\": {}, \"mean_test\": {}, \"flip\": {}, \"hdr_flip\": {}, \"hdr_exposures\": {}}}\n",
            json::string(&a.display().to_string()),
            json::string(&b.display().to_string()),
            self.size.0,
            self.size.1,
            num(self.rmse),
            num(self.relmse),
            num(self.relmse_pbrt),
            num(self.mae),
            rgb(self.mean_reference),
            rgb(self.mean_test),
            num(self.flip),
            self.hdr_flip.map_or("null".to_string(), |(v, _)| num(v)),
            self.hdr_flip.map_or("null".to_string(), |(_, e)| format!(
                "{{\"start\": {}, \"stop\": {}, \"count\": {}}}",
                num(e.start.into()),
                num(e.stop.into()),
                e.count
            )),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, c: Color) -> Image {
        Image { width: w, height: h, pixels: vec![c; (w * h) as usize] }
    }

    #[test]
    fn relative_errors_follow_their_definitions() {
        let a = solid(2, 2, Color::new(1.0, 0.0, 0.5));
        let b = solid(2, 2, Color::new(1.1, 0.1, 0.5));
        let (m, _) = compare(&a, &b);
        let d2 = 0.1f64 * 0.1;
        let expect = (d2 / (1.0 + REL_EPSILON) + d2 / REL_EPSILON) / 3.0;
        assert!((m.relmse - expect).abs() < 1e-6, "{} vs {expect}", m.relmse);
        let expect_pbrt = (d2 / (1.01f64 * 1.01) + d2 / (0.01 * 0.01)) / 3.0;
        assert!((m.relmse_pbrt - expect_pbrt).abs() < 1e-4 * expect_pbrt, "{} vs {expect_pbrt}", m.relmse_pbrt);
        assert_eq!(m.mean_reference, [1.0, 0.0, 0.5]);
        // An infinite test value is left out of pbrt's sum, not of its count.
        let (m, _) = compare(&solid(1, 1, Color::ZERO), &solid(1, 1, Color::new(f32::INFINITY, 0.01, 0.0)));
        assert!((m.relmse_pbrt - 1.0 / 3.0).abs() < 1e-6, "{}", m.relmse_pbrt);
        assert!(m.relmse.is_infinite() && m.rmse.is_infinite());
        assert!(m.to_json(Path::new("a"), Path::new("b")).contains("\"rmse\": null"));
    }
}
