//! χ² goodness-of-fit of a BSDF's `sample` against its `pdf` (pbrt-v3's and
//! Mitsuba's test): a histogram of sampled directions over (cos θ, φ) cells of
//! equal solid angle, expected counts by integrating `pdf` over each cell with
//! adaptive Simpson quadrature, sparse cells pooled, p-value from the χ²
//! distribution by the regularised incomplete gamma function.

use super::{Bsdf, BsdfSample};
use crate::math::Color;
use crate::math::{Vec2, Vec3};
use crate::sampler::Rng;
use std::f64::consts::TAU;

/// Cells per hemisphere in cos θ, and in φ.
pub const COS_BINS: usize = 10;
/// Cells in φ.
pub const PHI_BINS: usize = 20;
/// Cells whose expected count is below this are pooled.
const MIN_EXPECTED: f64 = 5.0;

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, 9 terms; ~1e-15 relative).
pub fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection formula keeps the series in its accurate range.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (TAU).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularised upper incomplete gamma `Q(a, x) = Γ(a, x)/Γ(a)`: the series of
/// `P = 1 − Q` below `x = a + 1`, Lentz's continued fraction above.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    assert!(a > 0.0 && x >= 0.0, "gamma_q({a}, {x})");
    if x == 0.0 {
        return 1.0;
    }
    let log_prefix = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * log_prefix.exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        log_prefix.exp() * h
    }
}

/// Adaptive Simpson quadrature of `f` over [a, b] to absolute tolerance `eps`.
pub fn simpson(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64, eps: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    simpson_rec(f, a, b, fa, fm, fb, whole, eps, depth)
}

#[allow(clippy::too_many_arguments)]
fn simpson_rec(
    f: &mut impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    eps: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let diff = left + right - whole;
    if depth == 0 || diff.abs() <= 15.0 * eps {
        return left + right + diff / 15.0;
    }
    simpson_rec(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1)
        + simpson_rec(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1)
}

/// `∫ f dω` over the band `z0 ≤ cos θ ≤ z1`, split into the χ² cells first so
/// that narrow lobes cannot slip between Simpson's first points; `eps` is the
/// absolute tolerance per cell.
pub fn integrate_sphere(f: &impl Fn(Vec3) -> f64, z0: f64, z1: f64, eps: f64) -> f64 {
    let rows = ((z1 - z0) * COS_BINS as f64).round().max(1.0) as usize;
    let dz = (z1 - z0) / rows as f64;
    let dphi = TAU / PHI_BINS as f64;
    let mut total = 0.0;
    for row in 0..rows {
        for col in 0..PHI_BINS {
            let (p0, p1) = (col as f64 * dphi, (col + 1) as f64 * dphi);
            let mut outer = |z: f64| {
                let mut inner = |phi: f64| f(direction(z, phi));
                simpson(&mut inner, p0, p1, eps, 10)
            };
            total += simpson(&mut outer, z0 + row as f64 * dz, z0 + (row + 1) as f64 * dz, eps, 10);
        }
    }
    total
}

/// `∫ pdf` over the cell `z0 ≤ cos θ ≤ z1`, `p0 ≤ φ ≤ p1`: adaptive Simpson
/// over cos θ and φ, started from several pieces so that a lobe narrower
/// than a cell cannot fall between Simpson's first points: most of all at
/// the poles, where cos θ is slow in θ (a nearly smooth Beckmann refraction
/// near the normal spans 0.003 of cos θ there).
fn cell_integral(pdf: &dyn Fn(Vec3) -> f32, (z0, z1): (f64, f64), (p0, p1): (f64, f64), eps: f64) -> f64 {
    let at_pole = z0.abs().max(z1.abs()) >= 1.0;
    let z_pieces: usize = if at_pole { 16 } else { 4 };
    const PHI_PIECES: usize = 2;
    let piece = |(a, b): (f64, f64), k: usize, i: usize| {
        (a + (b - a) * i as f64 / k as f64, a + (b - a) * (i + 1) as f64 / k as f64)
    };
    let mut total = 0.0;
    for i in 0..z_pieces {
        let (za, zb) = piece((z0, z1), z_pieces, i);
        let mut outer = |z: f64| {
            let mut sum = 0.0;
            for j in 0..PHI_PIECES {
                let (pa, pb) = piece((p0, p1), PHI_PIECES, j);
                let mut inner = |phi: f64| f64::from(pdf(direction(z, phi)));
                sum += simpson(&mut inner, pa, pb, eps / PHI_PIECES as f64, 10);
            }
            sum
        };
        total += simpson(&mut outer, za, zb, eps / z_pieces as f64, 10);
    }
    total
}

/// Unit direction at (cos θ, φ).
pub fn direction(z: f64, phi: f64) -> Vec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32)
}

/// The cell of a direction over the whole sphere: `2·COS_BINS` rows in cos θ
/// (from −1), `PHI_BINS` columns in φ.
fn cell(v: Vec3) -> usize {
    let z = f64::from(v.z).clamp(-1.0, 1.0);
    let row = (((z + 1.0) * 0.5 * (2 * COS_BINS) as f64) as usize).min(2 * COS_BINS - 1);
    let mut phi = f64::from(v.y).atan2(f64::from(v.x));
    if phi < 0.0 {
        phi += TAU;
    }
    let col = ((phi / TAU * PHI_BINS as f64) as usize).min(PHI_BINS - 1);
    row * PHI_BINS + col
}

/// The result of one χ² case.
#[derive(Debug)]
pub struct Chi2 {
    /// p-value of the histogram under the `pdf` hypothesis.
    pub p_value: f64,
    /// χ² statistic (shown in failure messages).
    #[allow(dead_code)]
    pub chi2: f64,
    /// Degrees of freedom after pooling (shown in failure messages).
    #[allow(dead_code)]
    pub dof: usize,
    /// Checked samples (every 4th) whose weight or pdf disagreed with `eval/pdf`.
    pub weight_mismatches: usize,
    /// A sample landed in a cell of zero expected density.
    pub outside_support: usize,
}

/// What a χ² test compares the histogram with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fit {
    /// `n·∫pdf` over each cell, and the rest of the `n` samples in one extra
    /// cell of outcomes without a density (delta lobes, `None`).
    Exact,
    /// The shape of `pdf` only: its cells scaled to the samples that have a
    /// direction, the extra cell left out. For densities known only up to a
    /// constant factor, such as visible normals under Mitsuba's fit of
    /// Beckmann's masking (off by up to 0.35 %, as in Mitsuba), and for
    /// samplers that always return a direction, whose extra cell would only
    /// collect the quadrature's error.
    Shape,
}

/// Samples `n` directions from `bsdf` at `wo` and tests them against `pdf`
/// as `fit` says.
pub fn chi2_test(bsdf: &Bsdf, wo: Vec3, n: usize, seed: u64, fit: Fit) -> Chi2 {
    chi2_of(|u_lobe, u| bsdf.sample(wo, u_lobe, u), |wi| bsdf.eval(wo, wi), |wi| bsdf.pdf(wo, wi), n, seed, fit)
}

/// [`chi2_test`] of every named case (a BSDF seen from a direction), in
/// parallel, the case `i` seeded `seed + i`, [`Fit::Exact`]: each must pass at
/// 1 % overall (Šidák's correction), with no sample whose weight disagrees
/// with `eval/pdf` (beyond one in 100 000) and none outside the density's
/// support. Prints the smallest p-value, naming the sampler as `what`.
pub fn assert_cases(what: &str, cases: &[(String, Bsdf, Vec3)], samples: usize, seed: u64) {
    use rayon::prelude::*;
    let per_case = 1.0 - 0.99f64.powf(1.0 / cases.len() as f64);
    let results: Vec<(String, Chi2)> = cases
        .par_iter()
        .enumerate()
        .map(|(i, (name, b, wo))| (name.clone(), chi2_test(b, *wo, samples, seed + i as u64, Fit::Exact)))
        .collect();
    let worst = results.iter().map(|(_, r)| r.p_value).fold(1.0, f64::min);
    eprintln!("χ² of the {what}: {} cases, smallest p-value {worst:.4}", results.len());
    let failures: Vec<String> = results
        .iter()
        .filter(|(_, r)| r.p_value < per_case || r.weight_mismatches > samples / 100_000 || r.outside_support > 0)
        .map(|(name, r)| format!("{name}: {r:?}"))
        .collect();
    assert!(failures.is_empty(), "significance {per_case:.2e}:\n{}", failures.join("\n"));
}

/// [`chi2_test`] of anything that samples, evaluates and gives the density
/// of directions as a BSDF does (a surface of several BSDFs).
pub fn chi2_of(
    sample: impl Fn(f32, Vec2) -> Option<BsdfSample>,
    eval: impl Fn(Vec3) -> Color,
    pdf: impl Fn(Vec3) -> f32,
    n: usize,
    seed: u64,
    fit: Fit,
) -> Chi2 {
    let cells = 2 * COS_BINS * PHI_BINS;
    let mut observed = vec![0u64; cells + 1];
    let mut rng = Rng::for_sample(seed, 0, 0);
    let mut weight_mismatches = 0;
    for i in 0..n {
        let u_lobe = rng.next_f32();
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        match sample(u_lobe, u) {
            Some(s) if !s.delta => {
                observed[cell(s.wi)] += 1;
                // Every 4th sample also checks weight = eval/pdf and pdf =
                // pdf(wi) (all of them would double the test's time).
                if i % 4 == 0 {
                    let p = pdf(s.wi);
                    let expected = eval(s.wi) / p;
                    let tol = |a: f32, b: f32| (a - b).abs() <= 2e-3 * a.abs().max(b.abs()) + 1e-6;
                    let ok = tol(p, s.pdf)
                        && tol(s.weight.x, expected.x)
                        && tol(s.weight.y, expected.y)
                        && tol(s.weight.z, expected.z);
                    weight_mismatches += usize::from(!ok);
                }
            }
            _ => observed[cells] += 1,
        }
    }

    let (p_value, chi2, dof, outside_support) = goodness_of_fit(&observed, &pdf, n, fit);
    Chi2 { p_value, chi2, dof, weight_mismatches, outside_support }
}

/// χ² of a sampler of directions that always returns one against the shape
/// of the density `pdf` over the sphere ([`Fit::Shape`]).
pub fn chi2_sampler(sample: impl Fn(&mut Rng) -> Vec3, pdf: impl Fn(Vec3) -> f32, n: usize, seed: u64) -> Chi2 {
    let cells = 2 * COS_BINS * PHI_BINS;
    let mut observed = vec![0u64; cells + 1];
    let mut rng = Rng::for_sample(seed, 0, 0);
    for _ in 0..n {
        observed[cell(sample(&mut rng))] += 1;
    }
    let (p_value, chi2, dof, outside_support) = goodness_of_fit(&observed, &pdf, n, Fit::Shape);
    Chi2 { p_value, chi2, dof, weight_mismatches: 0, outside_support }
}

/// (p-value, χ², degrees of freedom, samples outside the support) of the
/// counts `observed` (the cells of [`cell`], then the cell of no density)
/// of `n` samples against `pdf`.
fn goodness_of_fit(observed: &[u64], pdf: &dyn Fn(Vec3) -> f32, n: usize, fit: Fit) -> (f64, f64, usize, usize) {
    let cells = 2 * COS_BINS * PHI_BINS;
    // Expected counts: ∫∫ pdf d(cos θ) dφ per cell (that is the solid angle).
    let dz = 1.0 / COS_BINS as f64;
    let dphi = TAU / PHI_BINS as f64;
    let mut expected = vec![0.0f64; cells + 1];
    // Absolute error per cell in probability: 1e-7·n counts, far below √e.
    let eps = 1e-7;
    for row in 0..2 * COS_BINS {
        let (z0, z1) = (-1.0 + row as f64 * dz, -1.0 + (row + 1) as f64 * dz);
        for col in 0..PHI_BINS {
            let (p0, p1) = (col as f64 * dphi, (col + 1) as f64 * dphi);
            expected[row * PHI_BINS + col] = cell_integral(pdf, (z0, z1), (p0, p1), eps) * n as f64;
        }
    }
    let total: f64 = expected[..cells].iter().sum();
    let used = match fit {
        Fit::Exact => {
            expected[cells] = (n as f64 - total).max(0.0);
            cells + 1
        }
        Fit::Shape => {
            let with_direction: u64 = observed[..cells].iter().sum();
            let scale = if total > 0.0 { with_direction as f64 / total } else { 0.0 };
            expected[..cells].iter_mut().for_each(|e| *e *= scale);
            cells
        }
    };

    // Pool the sparse cells (pbrt-v3's scheme), then sum (o − e)²/e.
    let mut order: Vec<usize> = (0..used).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut chi2, mut dof, mut outside_support) = (0.0, 0usize, 0usize);
    let (mut pool_obs, mut pool_exp, mut pooled) = (0.0, 0.0, 0usize);
    for &i in &order {
        let (o, e) = (observed[i] as f64, expected[i]);
        if e <= 0.0 {
            outside_support += observed[i] as usize;
        } else if e < MIN_EXPECTED || (pooled > 0 && pool_exp < MIN_EXPECTED) {
            pool_obs += o;
            pool_exp += e;
            pooled += 1;
        } else {
            chi2 += (o - e) * (o - e) / e;
            dof += 1;
        }
    }
    if pooled > 0 && pool_exp > 0.0 {
        chi2 += (pool_obs - pool_exp) * (pool_obs - pool_exp) / pool_exp;
        dof += 1;
    }
    let dof = dof.saturating_sub(1).max(1);
    let p_value = gamma_q(dof as f64 / 2.0, chi2 / 2.0);
    (p_value, chi2, dof, outside_support)
}
