//! LDR-FLIP, the perceptual difference of Andersson et al. 2020, "FLIP: A
//! Difference Evaluator for Alternating Images" (HPG 2020), following the
//! pipeline of NVIDIA's reference implementation (NVlabs/flip):
//!
//! 1. both images, sRGB in [0, 1], go to linear RGB, CIE XYZ (D65) and the
//!    opponent space YCxCz;
//! 2. colour pipeline: each YCxCz channel is filtered by its contrast
//!    sensitivity function (Gaussians whose width follows the pixels per
//!    degree), the result goes back to linear RGB, is clamped to the unit cube
//!    and moved to Hunt-adjusted L\*a\*b\*; the HyAB distance, raised to
//!    `qc = 0.7`, is remapped to [0, 1] with `pc = 0.4`, `pt = 0.95` against the
//!    distance between green and blue;
//! 3. feature pipeline: edges (first derivative of a Gaussian) and points
//!    (second derivative) of the normalised luminance of each image; the
//!    larger difference of their magnitudes, over √2, raised to `qf = 0.5`;
//! 4. per pixel, `ΔE_c^(1 − ΔE_f)`.
//!
//! Every filter here is a sum of products of 1-D kernels, so the 2-D
//! correlations of the reference become two 1-D passes with the same result;
//! borders replicate the edge pixel as the reference's do.

use super::colour::{linear_rgb_to_xyz, srgb_to_linear, xyz_to_lab, xyz_to_linear_rgb, xyz_to_ycxcz, ycxcz_to_xyz};
use std::f32::consts::PI;

/// Pixels per degree of the reference's default observer: a 0.7 m wide 4K
/// monitor seen from 0.7 m (3840 · π / 180 ≈ 67.02).
pub const DEFAULT_PPD: f32 = 0.7 * 3840.0 / 0.7 * PI / 180.0;

const QC: f32 = 0.7;
const QF: f32 = 0.5;
const PC: f32 = 0.4;
const PT: f32 = 0.95;

/// The FLIP error of each pixel, in [0, 1], row-major.
///
/// `reference` and `test` hold `width × height` sRGB-encoded colours in
/// [0, 1] (values outside are clamped).
pub fn flip_map(reference: &[[f32; 3]], test: &[[f32; 3]], width: usize, height: usize, ppd: f32) -> Vec<f32> {
    assert_eq!(reference.len(), width * height, "reference size");
    assert_eq!(test.len(), width * height, "test size");
    let to_ycxcz = |img: &[[f32; 3]]| -> Vec<[f32; 3]> {
        img.iter().map(|c| xyz_to_ycxcz(linear_rgb_to_xyz(c.map(|v| srgb_to_linear(v.clamp(0.0, 1.0)))))).collect()
    };
    let (r, t) = (to_ycxcz(reference), to_ycxcz(test));

    // Colour pipeline.
    let csf = [csf_kernel(ppd, Channel::A), csf_kernel(ppd, Channel::Rg), csf_kernel(ppd, Channel::By)];
    let lab = |img: &[[f32; 3]]| -> Vec<[f32; 3]> {
        let mut out = vec![[0.0; 3]; img.len()];
        for (ch, k) in csf.iter().enumerate() {
            let plane: Vec<f32> = img.iter().map(|c| c[ch]).collect();
            let filtered = k.apply(&plane, width, height);
            for (o, v) in out.iter_mut().zip(filtered) {
                o[ch] = v;
            }
        }
        out.iter()
            .map(|&c| {
                let rgb = xyz_to_linear_rgb(ycxcz_to_xyz(c)).map(|v| v.clamp(0.0, 1.0));
                hunt(xyz_to_lab(linear_rgb_to_xyz(rgb)))
            })
            .collect()
    };
    let (lab_r, lab_t) = (lab(&r), lab(&t));
    let cmax = max_colour_difference();

    // Feature pipeline on the normalised luminance Y / Yn.
    let luminance = |img: &[[f32; 3]]| -> Vec<f32> { img.iter().map(|c| (c[0] + 16.0) / 116.0).collect() };
    let (y_r, y_t) = (luminance(&r), luminance(&t));
    let edge = FeatureKernel::new(ppd, Feature::Edge);
    let point = FeatureKernel::new(ppd, Feature::Point);
    let (e_r, e_t) = (edge.magnitude(&y_r, width, height), edge.magnitude(&y_t, width, height));
    let (p_r, p_t) = (point.magnitude(&y_r, width, height), point.magnitude(&y_t, width, height));

    (0..width * height)
        .map(|i| {
            let delta_c = redistribute(hyab(lab_r[i], lab_t[i]).powf(QC), cmax);
            let df = (e_r[i] - e_t[i]).abs().max((p_r[i] - p_t[i]).abs());
            let delta_f = (df / std::f32::consts::SQRT_2).powf(QF);
            delta_c.powf(1.0 - delta_f)
        })
        .collect()
}

/// The exposures HDR-FLIP evaluates: `count` steps from `start` to `stop` stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exposures {
    /// The shortest exposure, in stops.
    pub start: f32,
    /// The longest exposure, in stops.
    pub stop: f32,
    /// How many, evenly spaced, both ends included (at least 2).
    pub count: usize,
}

/// HDR-FLIP (Andersson et al. 2021, "Visualizing Errors in Rendered High
/// Dynamic Range Images"): the per-pixel maximum of LDR-FLIP over a range of
/// exposures, each image tone-mapped by the reference's ACES curve and
/// sRGB-encoded. `reference` and `test` are linear RGB (negative values and
/// NaN count as 0). The range comes from the reference's luminance as the
/// reference implementation finds it: the start exposure maps its maximum,
/// the stop exposure its median, to 0.85 after the curve;
/// `count = max(2, ⌈stop − start⌉)`.
pub fn hdr_flip_map(
    reference: &[[f32; 3]],
    test: &[[f32; 3]],
    width: usize,
    height: usize,
    ppd: f32,
) -> (Vec<f32>, Exposures) {
    let clean = |img: &[[f32; 3]]| -> Vec<[f32; 3]> {
        img.iter().map(|c| c.map(|v| if v.is_nan() { 0.0 } else { v.max(0.0) })).collect()
    };
    let (r, t) = (clean(reference), clean(test));
    let exposures = exposure_range(&r);
    let step = (exposures.stop - exposures.start) / (exposures.count - 1) as f32;
    let mut out = vec![0.0f32; r.len()];
    for i in 0..exposures.count {
        let scale = (exposures.start + i as f32 * step).exp2();
        let ldr = |img: &[[f32; 3]]| -> Vec<[f32; 3]> {
            img.iter().map(|c| c.map(|v| prism::image::linear_to_srgb(aces(v * scale)))).collect()
        };
        let map = flip_map(&ldr(&r), &ldr(&t), width, height, ppd);
        for (o, v) in out.iter_mut().zip(map) {
            *o = o.max(v);
        }
    }
    (out, exposures)
}

/// The reference's ACES curve for HDR-FLIP: Narkowicz's fit with its 0.6
/// pre-exposure folded into the constants, clamped to [0, 1].
fn aces(x: f32) -> f32 {
    const K: [f32; 5] = [0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14];
    if x.is_infinite() {
        return 1.0;
    }
    ((K[0] * x * x + K[1] * x) / (K[2] * x * x + K[3] * x + K[4])).clamp(0.0, 1.0)
}

/// The reference's automatic exposure range for a (non-negative) reference.
fn exposure_range(reference: &[[f32; 3]]) -> Exposures {
    const K: [f64; 6] = [0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14];
    const T: f64 = 0.85;
    // The x at which the curve reaches T.
    let c0 = (K[1] - K[4] * T) / (K[0] - K[3] * T);
    let c1 = (K[2] - K[5] * T) / (K[0] - K[3] * T);
    let x = -0.5 * c0 + ((0.5 * c0).powi(2) - c1).sqrt();
    let mut lum: Vec<f64> =
        reference.iter().map(|c| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64).collect();
    lum.sort_by(f64::total_cmp);
    let hi = lum.last().copied().unwrap_or(0.0);
    if hi <= 0.0 || !hi.is_finite() {
        return Exposures { start: 0.0, stop: 0.0, count: 2 };
    }
    // The median as the C++ reference takes it: element n/2 of the sorted values.
    let mut lo = lum[lum.len() / 2];
    if lo <= 0.0 {
        // Our choice where the reference would divide by 0: the median of
        // the lit pixels.
        let lit: Vec<f64> = lum.iter().copied().filter(|&v| v > 0.0).collect();
        lo = lit[lit.len() / 2];
    }
    let start = (x / hi).log2();
    let stop = (x / lo).log2();
    let count = ((stop - start).ceil() as usize).max(2);
    Exposures { start: start as f32, stop: stop as f32, count }
}

/// The Hunt adjustment: chroma scales with lightness, `a, b ← 0.01 L · a, b`.
fn hunt(c: [f32; 3]) -> [f32; 3] {
    [c[0], 0.01 * c[0] * c[1], 0.01 * c[0] * c[2]]
}

/// HyAB: the lightness difference plus the Euclidean chroma difference.
fn hyab(a: [f32; 3], b: [f32; 3]) -> f32 {
    (a[0] - b[0]).abs() + ((a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The largest colour difference, `HyAB(green, blue)^qc`, in Hunt-adjusted L\*a\*b\*.
fn max_colour_difference() -> f32 {
    let lab = |rgb| hunt(xyz_to_lab(linear_rgb_to_xyz(rgb)));
    hyab(lab([0.0, 1.0, 0.0]), lab([0.0, 0.0, 1.0])).powf(QC)
}

/// Maps `[0, pc·cmax)` onto `[0, pt)` and `[pc·cmax, cmax]` onto `[pt, 1]`.
fn redistribute(e: f32, cmax: f32) -> f32 {
    let pccmax = PC * cmax;
    if e < pccmax { PT / pccmax * e } else { PT + (e - pccmax) / (cmax - pccmax) * (1.0 - PT) }
}

/// The opponent channels, each with its contrast sensitivity function.
#[derive(Clone, Copy, Debug)]
pub enum Channel {
    /// Achromatic (Y).
    A,
    /// Red-green (Cx).
    Rg,
    /// Blue-yellow (Cz).
    By,
}

/// A 2-D kernel as a sum of separable terms `w · k(x) k(y)`, each `k`
/// summing to 1; the weights sum to 1 too.
#[derive(Clone, Debug)]
pub struct SeparableKernel {
    /// `(w, k)` per term.
    pub terms: Vec<(f32, Vec<f32>)>,
}

impl SeparableKernel {
    /// The radius in pixels (all terms have the same length).
    pub fn radius(&self) -> usize {
        self.terms[0].1.len() / 2
    }

    /// The full 2-D kernel, row-major, for tests.
    pub fn to_2d(&self) -> Vec<f32> {
        let n = self.terms[0].1.len();
        let mut out = vec![0.0; n * n];
        for (w, k) in &self.terms {
            for y in 0..n {
                for x in 0..n {
                    out[y * n + x] += w * k[x] * k[y];
                }
            }
        }
        out
    }

    /// Correlates `plane` (`width × height`) with the kernel, replicating borders.
    pub fn apply(&self, plane: &[f32], width: usize, height: usize) -> Vec<f32> {
        let mut out = vec![0.0; plane.len()];
        for (w, k) in &self.terms {
            let filtered = correlate(plane, width, height, k, k);
            for (o, v) in out.iter_mut().zip(filtered) {
                *o += w * v;
            }
        }
        out
    }
}

/// The contrast sensitivity filter of `channel` at `ppd` pixels per degree:
/// `Σ aᵢ √(π/bᵢ) exp(−π² r² / bᵢ)` over the reference's two Gaussians, with `r`
/// in degrees, sampled on a square of radius `⌈3 √(b_max / 2π²) · ppd⌉` and
/// normalised to sum to 1.
pub fn csf_kernel(ppd: f32, channel: Channel) -> SeparableKernel {
    // (a1, b1, a2, b2); b2 = 1e-5 where a2 = 0 avoids a division by zero.
    let (a1, b1, a2, b2) = match channel {
        Channel::A => (1.0, 0.0047, 0.0, 1e-5),
        Channel::Rg => (1.0, 0.0053, 0.0, 1e-5),
        Channel::By => (34.1, 0.04, 13.5, 0.025),
    };
    let max_b: f32 = 0.04;
    let radius = (3.0 * (max_b / (2.0 * PI * PI)).sqrt() * ppd).ceil() as i32;
    let dx = 1.0 / ppd;
    let mut terms = Vec::new();
    let mut total = 0.0;
    for (a, b) in [(a1, b1), (a2, b2)] {
        if a == 0.0 {
            continue;
        }
        let g: Vec<f32> = (-radius..=radius).map(|i| (-PI * PI * (i as f32 * dx).powi(2) / b).exp()).collect();
        let s: f32 = g.iter().sum();
        // The 2-D term a √(π/b) g(x) g(y) sums to a √(π/b) s².
        let w = a * (PI / b).sqrt() * s * s;
        total += w;
        terms.push((w, g.iter().map(|v| v / s).collect()));
    }
    for t in &mut terms {
        t.0 /= total;
    }
    SeparableKernel { terms }
}

#[derive(Clone, Copy, Debug)]
enum Feature {
    Edge,
    Point,
}

/// A feature detector: `d(x) g(y)` for the x direction and its transpose,
/// with the positive weights of `d` summing to 1 and the negative to −1.
struct FeatureKernel {
    d: Vec<f32>,
    g: Vec<f32>,
}

impl FeatureKernel {
    fn new(ppd: f32, feature: Feature) -> Self {
        // Peak to trough (two standard deviations) of the human edge detector, in degrees.
        let w = 0.082;
        let sd = 0.5 * w * ppd;
        let radius = (3.0 * sd).ceil() as i32;
        let g: Vec<f32> = (-radius..=radius).map(|i| (-((i * i) as f32) / (2.0 * sd * sd)).exp()).collect();
        let d: Vec<f32> = (-radius..=radius)
            .zip(&g)
            .map(|(i, g)| {
                let x = i as f32;
                match feature {
                    Feature::Edge => -x * g,
                    Feature::Point => (x * x / (sd * sd) - 1.0) * g,
                }
            })
            .collect();
        // The 2-D kernel d(x) g(y) has sign sums (Σ± d) (Σ g), so normalising
        // each factor normalises the product.
        let pos: f32 = d.iter().filter(|&&v| v > 0.0).sum();
        let neg: f32 = -d.iter().filter(|&&v| v < 0.0).sum::<f32>();
        let d = d.iter().map(|&v| if v < 0.0 { v / neg } else { v / pos }).collect();
        let s: f32 = g.iter().sum();
        Self { d, g: g.iter().map(|v| v / s).collect() }
    }

    /// The length of the (x, y) feature vector at each pixel.
    fn magnitude(&self, plane: &[f32], width: usize, height: usize) -> Vec<f32> {
        let fx = correlate(plane, width, height, &self.d, &self.g);
        let fy = correlate(plane, width, height, &self.g, &self.d);
        fx.iter().zip(&fy).map(|(x, y)| x.hypot(*y)).collect()
    }
}

/// `Σ kx[i] ky[j] plane[clamp(y + j − r), clamp(x + i − r)]`: a correlation
/// with the kernel `kx(x) ky(y)`, borders replicated.
fn correlate(plane: &[f32], width: usize, height: usize, kx: &[f32], ky: &[f32]) -> Vec<f32> {
    let clamp = |v: isize, n: usize| v.clamp(0, n as isize - 1) as usize;
    let (rx, ry) = ((kx.len() / 2) as isize, (ky.len() / 2) as isize);
    let mut rows = vec![0.0; plane.len()];
    for y in 0..height {
        let row = &plane[y * width..(y + 1) * width];
        for x in 0..width {
            rows[y * width + x] =
                kx.iter().enumerate().map(|(i, k)| k * row[clamp(x as isize + i as isize - rx, width)]).sum();
        }
    }
    let mut out = vec![0.0; plane.len()];
    for y in 0..height {
        for x in 0..width {
            out[y * width + x] = ky
                .iter()
                .enumerate()
                .map(|(j, k)| k * rows[clamp(y as isize + j as isize - ry, height) * width + x])
                .sum();
        }
    }
    out
}

/// The magma colour map (matplotlib's, as the reference uses it), sRGB in
/// [0, 1], at `t` in [0, 1]: its entries 0, 16, …, 240 and 255, linearly
/// interpolated.
pub fn magma(t: f32) -> [f32; 3] {
    const STOPS: [[f32; 3]; 17] = [
        [0.001462, 0.000466, 0.013866],
        [0.039608, 0.031090, 0.133515],
        [0.113094, 0.065492, 0.276784],
        [0.211718, 0.061992, 0.418647],
        [0.316654, 0.071690, 0.485380],
        [0.414709, 0.110431, 0.504662],
        [0.512831, 0.148179, 0.507648],
        [0.613617, 0.181811, 0.498536],
        [0.716387, 0.214982, 0.475290],
        [0.816914, 0.255895, 0.436461],
        [0.904281, 0.319610, 0.388137],
        [0.960949, 0.418323, 0.359630],
        [0.986700, 0.535582, 0.382210],
        [0.996096, 0.653659, 0.446213],
        [0.996898, 0.769591, 0.534892],
        [0.992440, 0.884330, 0.640099],
        [0.987053, 0.991438, 0.749504],
    ];
    let index = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) * 255.0 };
    // Stop i sits at index 16 i, the last at 255.
    let at = |i: usize| if i == 16 { 255.0 } else { 16.0 * i as f32 };
    let i = ((index / 16.0) as usize).min(15);
    let f = (index - at(i)) / (at(i + 1) - at(i));
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * f)
}

#[cfg(test)]
mod tests {
    use super::super::colour::{WHITE, lab_to_xyz};
    use super::*;

    fn close(a: [f32; 3], b: [f32; 3], tol: f32) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn colour_transforms_round_trip() {
        for r in 0..=4 {
            for g in 0..=4 {
                for b in 0..=4 {
                    let rgb = [r as f32 / 4.0, g as f32 / 4.0, b as f32 / 4.0];
                    let xyz = linear_rgb_to_xyz(rgb);
                    assert!(close(xyz_to_linear_rgb(xyz), rgb, 1e-5), "{rgb:?}");
                    assert!(close(ycxcz_to_xyz(xyz_to_ycxcz(xyz)), xyz, 1e-5), "{rgb:?}");
                    assert!(close(lab_to_xyz(xyz_to_lab(xyz)), xyz, 1e-5), "{rgb:?}");
                }
            }
        }
        // White is Y = 1 and neutral: L* = 100, a* = b* = 0, Cx = Cz = 0.
        let white = linear_rgb_to_xyz([1.0; 3]);
        assert!(close(white, WHITE, 1e-5), "{white:?}");
        assert!(close(xyz_to_lab(white), [100.0, 0.0, 0.0], 1e-3));
        assert!(close(xyz_to_ycxcz(white), [100.0, 0.0, 0.0], 1e-3));
    }

    #[test]
    fn csf_kernels_sum_to_one_and_match_the_2d_formula() {
        for ppd in [DEFAULT_PPD, 10.0] {
            for ch in [Channel::A, Channel::Rg, Channel::By] {
                let k = csf_kernel(ppd, ch);
                let k2 = k.to_2d();
                assert!((k2.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{ch:?}");
                for (_, t) in &k.terms {
                    assert!((t.iter().sum::<f32>() - 1.0).abs() < 1e-5);
                }
                // Against the reference's direct 2-D definition.
                let r = k.radius() as i32;
                let (a1, b1, a2, b2) = match ch {
                    Channel::A => (1.0, 0.0047, 0.0, 1e-5),
                    Channel::Rg => (1.0, 0.0053, 0.0, 1e-5),
                    Channel::By => (34.1, 0.04, 13.5, 0.025),
                };
                let direct: Vec<f32> = (-r..=r)
                    .flat_map(|y| (-r..=r).map(move |x| (x, y)))
                    .map(|(x, y)| {
                        let z = ((x * x + y * y) as f32) / (ppd * ppd);
                        let s = |a: f32, b: f32| a * (PI / b).sqrt() * (-PI * PI * z / b).exp();
                        s(a1, b1) + s(a2, b2)
                    })
                    .collect();
                let total: f32 = direct.iter().sum();
                for (a, b) in k2.iter().zip(&direct) {
                    assert!((a - b / total).abs() < 1e-6, "{ch:?}: {a} vs {}", b / total);
                }
            }
        }
        // At 67 ppd the reference's radius is ⌈9.05⌉ = 10 pixels.
        assert_eq!(csf_kernel(DEFAULT_PPD, Channel::A).radius(), 10);
    }

    #[test]
    fn feature_kernels_have_unit_positive_and_negative_weights() {
        for f in [Feature::Edge, Feature::Point] {
            let k = FeatureKernel::new(DEFAULT_PPD, f);
            let pos: f32 = k.d.iter().filter(|v| **v > 0.0).sum();
            let neg: f32 = k.d.iter().filter(|v| **v < 0.0).sum();
            assert!((pos - 1.0).abs() < 1e-5 && (neg + 1.0).abs() < 1e-5, "{f:?}");
            assert!((k.g.iter().sum::<f32>() - 1.0).abs() < 1e-5);
            // A flat image has no features.
            let flat = vec![0.3; 20 * 20];
            assert!(k.magnitude(&flat, 20, 20).iter().all(|v| v.abs() < 1e-5));
        }
    }

    #[test]
    fn filtering_a_constant_keeps_it_and_replicates_borders() {
        let k = csf_kernel(DEFAULT_PPD, Channel::By);
        let out = k.apply(&[42.0; 5 * 3], 5, 3);
        assert!(out.iter().all(|v| (v - 42.0).abs() < 1e-3), "{out:?}");
    }

    #[test]
    fn redistribution_is_continuous_and_ends_at_one() {
        let cmax = max_colour_difference();
        assert!((redistribute(PC * cmax - 1e-4, cmax) - PT).abs() < 1e-3);
        assert!((redistribute(PC * cmax, cmax) - PT).abs() < 1e-6);
        assert!((redistribute(cmax, cmax) - 1.0).abs() < 1e-6);
        assert_eq!(redistribute(0.0, cmax), 0.0);
    }

    /// Values printed by NVIDIA's reference (the `flip-evaluator` 1.7 Python
    /// package, `evaluate(ref, test, "LDR")`) for the same images.
    #[test]
    fn matches_the_reference_implementation_on_a_small_case() {
        let (w, h) = (12, 10);
        let reference: Vec<[f32; 3]> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let b = if (x + y) % 2 == 1 { 0.5 } else { 0.1 };
                [(x as f32 * 0.07 + y as f32 * 0.05) % 1.0, ((x * y) % 7) as f32 / 7.0, b]
            })
            .collect();
        let mut test = reference.clone();
        for y in 4..7 {
            for x in 4..7 {
                test[y * w + x] = [1.0, 0.2, 0.1];
            }
        }
        let map = flip_map(&reference, &test, w, h, DEFAULT_PPD);
        let mean = map.iter().sum::<f32>() / map.len() as f32;
        assert!((mean - 0.130_169_3).abs() < 1e-4, "mean {mean}");
        for (x, y, expect) in [(5, 5, 0.708_051_4), (0, 0, 0.004_887_47), (8, 4, 0.119_108_28), (11, 9, 0.018_922_03)] {
            let v = map[y * w + x];
            assert!((v - expect).abs() < 1e-4, "({x}, {y}): {v} vs {expect}");
        }
        // Uniform images have no features, so FLIP is the colour term alone.
        let flat = |v: f32, n| vec![[v; 3]; n];
        let bw = flip_map(&flat(0.0, 16), &flat(1.0, 16), 4, 4, DEFAULT_PPD);
        assert!(bw.iter().all(|v| (v - 0.967_388_2).abs() < 1e-4), "{bw:?}");
        let grey = flip_map(&flat(0.5, 16), &flat(0.6, 16), 4, 4, DEFAULT_PPD);
        assert!(grey.iter().all(|v| (v - 0.285_063).abs() < 1e-4), "{grey:?}");
    }

    /// `flip-evaluator` 1.7, `evaluate(ref, test, "HDR")` with its default
    /// (automatic) exposures, for the same images.
    #[test]
    fn hdr_flip_matches_the_reference_implementation() {
        let (w, h) = (12, 10);
        let reference: Vec<[f32; 3]> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let b = if (x + y) % 2 == 1 { 2.0 } else { 0.1 };
                [((x as f32 * 0.07 + y as f32 * 0.05) % 1.0) * 4.0, ((x * y) % 7) as f32 / 7.0 * 0.5, b]
            })
            .collect();
        let mut test = reference.clone();
        for y in 4..7 {
            for x in 4..7 {
                test[y * w + x] = [8.0, 0.2, 0.1];
            }
        }
        let (map, e) = hdr_flip_map(&reference, &test, w, h, DEFAULT_PPD);
        assert!((e.start - 0.831_486_6).abs() < 1e-4 && (e.stop - 1.696_576_4).abs() < 1e-4, "{e:?}");
        assert_eq!(e.count, 2);
        let mean = map.iter().sum::<f32>() / map.len() as f32;
        assert!((mean - 0.088_994_95).abs() < 1e-4, "mean {mean}");
        for (x, y, expect) in [(5, 5, 0.240_719_02), (0, 0, 0.016_394_66), (8, 4, 0.108_488_91), (11, 9, 0.021_886_46)]
        {
            let v = map[y * w + x];
            assert!((v - expect).abs() < 1e-4, "({x}, {y}): {v} vs {expect}");
        }
        let (same, _) = hdr_flip_map(&reference, &reference, w, h, DEFAULT_PPD);
        assert!(same.iter().all(|&v| v == 0.0));

        // A 12-stop range: six exposures.
        let (w, h) = (16, 12);
        let reference: Vec<[f32; 3]> = (0..w * h)
            .map(|i| {
                let v = ((i % 13) as f32 - 6.0).exp2();
                [v, v * 0.5, v * 0.25 + 0.01]
            })
            .collect();
        let mut test: Vec<[f32; 3]> = reference.iter().map(|c| c.map(|v| v * 1.1)).collect();
        for y in 2..5 {
            for x in 3..6 {
                test[y * w + x] = [0.0; 3];
            }
        }
        let (map, e) = hdr_flip_map(&reference, &test, w, h, DEFAULT_PPD);
        assert!((e.start + 4.151_232).abs() < 1e-4 && (e.stop - 1.847_026_2).abs() < 1e-4, "{e:?}");
        assert_eq!(e.count, 6);
        let mean = map.iter().sum::<f32>() / map.len() as f32;
        assert!((mean - 0.149_329_17).abs() < 1e-4, "mean {mean}");
        for (x, y, expect) in [(4, 3, 0.757_741_1), (10, 10, 0.069_869_05), (15, 0, 0.093_342_73)] {
            let v = map[y * w + x];
            assert!((v - expect).abs() < 1e-4, "({x}, {y}): {v} vs {expect}");
        }
    }

    #[test]
    fn magma_hits_its_table_entries() {
        assert_eq!(magma(0.0), [0.001462, 0.000466, 0.013866]);
        assert!(close(magma(1.0), [0.987053, 0.991438, 0.749504], 1e-6));
        assert!(close(magma(128.0 / 255.0), [0.716387, 0.214982, 0.475290], 1e-5));
        // Lightness grows along the map.
        let lum = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        for i in 0..100 {
            assert!(lum(magma((i + 1) as f32 / 100.0)) > lum(magma(i as f32 / 100.0)));
        }
    }
}
