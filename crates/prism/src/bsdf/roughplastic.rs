//! A rough dielectric coat over a diffuse base: Mitsuba 3's `roughplastic`
//! (`src/bsdfs/roughplastic.cpp`), term for term.
//!
//! The coat reflects by microfacets (`F·D·G/(4 cos θo)`, dielectric Fresnel at
//! the coat's relative index η) and lets through, towards the base and back
//! out, the fraction `T(cos θ)` of light that the rough interface transmits
//! from outside: its single-scattering transmittance, integrated over the
//! visible normals once per material ([`RoughCoat`]). Inside, the base sees
//! the coat reflect the fraction `R_int` of diffuse light back (the rough
//! interface's reflectance at 1/η, averaged over the cosine-weighted
//! hemisphere), and summing the bounces gives
//!
//! `f_base = R/(1 − R_int) · T(cos θi)·T(cos θo) / (π η²)`
//!
//! (`nonlinear = true`: `R/(1 − R·R_int)`, the colour shift of real varnish).
//!
//! The tables are Mitsuba's to the rule: `T` at 64 cosines `max(10⁻⁶, j/63)`,
//! each by Gauss–Legendre quadrature (32 × 32 nodes when η > 1, 128 × 128
//! otherwise) over the square that Mitsuba maps to visible normals
//! ([`Microfacet::sample_visible_slopes`]) of `G1(wt, m)·(1 − F(wo·m))` for
//! the refracted `wt`, looked up with linear interpolation; `R_int` as twice
//! the mean over the same 64 cosines μ of `μ·E_R(μ)`, `E_R` the reflectance
//! `G1(wr, m)·F(wo·m)` at 1/η integrated alike. (Mitsuba sums in `f32`, we in
//! `f64`. For GGX, Heitz's map of the square, which Prism samples with, would
//! move the tables by up to 3·10⁻⁴ against Mitsuba's.)
//!
//! Sampling follows Mitsuba too: the coat with probability
//! `(1 − T(cos θo))·w / ((1 − T)·w + T·(1 − w))`, `w` the
//! `specular_sampling_weight` `mean(specular)/(mean(diffuse) + mean(specular))`
//! (of the values at the hit, where Mitsuba takes each texture's mean: the
//! choice moves noise, not the mean), else the base by cosine; the pdf is the
//! mixture of both and the weight `eval/pdf`.

use super::dielectric::{fresnel, refract_about};
use super::microfacet::Microfacet;
use super::{BsdfSample, cosine_hemisphere_pdf, mean, reflect_about, sample_cosine_hemisphere};
use crate::math::{Color, Vec2, Vec3};
use rayon::prelude::*;
use std::f32::consts::FRAC_1_PI;

/// Cosines at which [`RoughCoat`] tabulates the transmittance (Mitsuba's
/// `MI_ROUGH_TRANSMITTANCE_RES`).
pub const COAT_TABLE_SIZE: usize = 64;

/// What Mitsuba's `roughplastic` precomputes for one coat: its microfacet
/// distribution and relative index, the external transmittance over cos θ and
/// the internal diffuse reflectance. Built once per material by the scene
/// (quadratures over about a million visible normals: 10–25 ms on one core);
/// a rough [`RoughPlastic`] at a hit borrows it.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughCoat {
    microfacet: Microfacet,
    eta: f32,
    transmittance: [f32; COAT_TABLE_SIZE],
    internal_reflectance: f32,
}

impl RoughCoat {
    /// The tables of a coat with distribution `microfacet` and relative index
    /// `eta` (interior over exterior).
    pub fn new(microfacet: Microfacet, eta: f32) -> Self {
        let t_rule = GaussLegendreSquare::new(if eta > 1.0 { 32 } else { 128 });
        let r_rule = GaussLegendreSquare::new(if 1.0 / eta > 1.0 { 32 } else { 128 });
        // (T(μ), μ·E_R(μ)) per cosine, in parallel.
        let rows: Vec<(f32, f64)> = (0..COAT_TABLE_SIZE)
            .into_par_iter()
            .map(|j| {
                let mu = table_cosine(j);
                let wo = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                let t = t_rule.integrate(microfacet, wo, |m| {
                    let (f, cos_t, _, eta_ti) = fresnel(wo.dot(m), eta);
                    let wt = refract_about(wo, m, cos_t, eta_ti);
                    if wt.z * wo.z >= 0.0 { 0.0 } else { microfacet.g1(wt, m) * (1.0 - f) }
                });
                let r = r_rule.integrate(microfacet, wo, |m| {
                    let wr = reflect_about(wo, m);
                    let (f, ..) = fresnel(wo.dot(m), 1.0 / eta);
                    if wr.z <= 0.0 || wo.z <= 0.0 { 0.0 } else { microfacet.g1(wr, m) * f }
                });
                (t as f32, r * f64::from(mu))
            })
            .collect();
        let mut transmittance = [0.0; COAT_TABLE_SIZE];
        for (t, row) in transmittance.iter_mut().zip(&rows) {
            *t = row.0;
        }
        // Summed in order: the same bits on any number of threads.
        let reflectance: f64 = rows.iter().map(|row| row.1).sum();
        let internal_reflectance = (2.0 * reflectance / COAT_TABLE_SIZE as f64) as f32;
        Self { microfacet, eta, transmittance, internal_reflectance }
    }

    /// The coat's microfacet distribution.
    pub fn microfacet(&self) -> Microfacet {
        self.microfacet
    }

    /// The coat's relative index of refraction (interior over exterior).
    pub fn eta(&self) -> f32 {
        self.eta
    }

    /// Fraction of light arriving from outside at cosine `cos_theta` ∈ [0, 1]
    /// that the coat transmits (single scattering), interpolated linearly in
    /// the table as Mitsuba's `lerp_gather`.
    pub fn transmittance(&self, cos_theta: f32) -> f32 {
        let x = cos_theta * (COAT_TABLE_SIZE - 1) as f32;
        let i = (x as usize).min(COAT_TABLE_SIZE - 2);
        let (v0, v1) = (self.transmittance[i], self.transmittance[i + 1]);
        v0 + (v1 - v0) * (x - i as f32)
    }

    /// The tabulated transmittance, at the cosines `max(10⁻⁶, j/63)`.
    pub fn transmittance_table(&self) -> &[f32; COAT_TABLE_SIZE] {
        &self.transmittance
    }

    /// Fraction of diffuse light inside the coat that it reflects back down.
    pub fn internal_reflectance(&self) -> f32 {
        self.internal_reflectance
    }
}

/// The `j`-th cosine of the table: Mitsuba's `max(1e-6, linspace(0, 1, 64))`.
pub(crate) fn table_cosine(j: usize) -> f32 {
    (j as f32 / (COAT_TABLE_SIZE - 1) as f32).max(1e-6)
}

/// The tensor Gauss–Legendre rule of `n × n` points on the unit square, as
/// Mitsuba's `eval_transmittance` and `eval_reflectance` lay it.
struct GaussLegendreSquare {
    /// Nodes in [0, 1], mapped from [−1, 1] in f32 as Mitsuba does.
    nodes: Vec<f32>,
    /// Weights on [0, 1] (summing to 1).
    weights: Vec<f64>,
}

impl GaussLegendreSquare {
    fn new(n: usize) -> Self {
        let (x, w) = gauss_legendre(n);
        Self { nodes: x.iter().map(|&x| x as f32 * 0.5 + 0.5).collect(), weights: w.iter().map(|w| w * 0.5).collect() }
    }

    /// `∫ f(m) du` over the square, `m` the visible normal from `wo` that
    /// Mitsuba's sampler maps `u` to.
    fn integrate(&self, mf: Microfacet, wo: Vec3, f: impl Fn(Vec3) -> f32) -> f64 {
        let normals = mf.sample_visible_slopes_grid(wo, &self.nodes);
        let n = self.nodes.len();
        let mut sum = 0.0;
        for (j, wy) in self.weights.iter().enumerate() {
            let row: f64 =
                self.weights.iter().zip(&normals[j * n..(j + 1) * n]).map(|(wx, &m)| wx * f64::from(f(m))).sum();
            sum += wy * row;
        }
        sum
    }
}

/// Gauss–Legendre nodes on [−1, 1] (ascending) and weights: Newton's method
/// on `P_n` from Chebyshev guesses, in f64.
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    // (P_n(x), P_n'(x)) by the three-term recurrence.
    let legendre = |x: f64| {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let k = k as f64;
            (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
        }
        let p = if n == 0 { 1.0 } else { p1 };
        (p, n as f64 * (x * p - p0) / (x * x - 1.0))
    };
    let (mut nodes, mut weights) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n.div_ceil(2) {
        let mut x = -(std::f64::consts::PI * (2 * i + 1) as f64 / (2 * n) as f64).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(x);
            let step = p / dp;
            x -= step;
            if step.abs() <= 4.0 * x.abs() * f64::EPSILON {
                break;
            }
        }
        let (_, dp) = legendre(x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        (nodes[i], nodes[n - 1 - i]) = (x, -x);
        (weights[i], weights[n - 1 - i]) = (w, w);
    }
    if n % 2 == 1 {
        // The middle node is 0 exactly; its weight from P_n'(0).
        let (_, dp) = legendre(0.0);
        (nodes[n / 2], weights[n / 2]) = (0.0, 2.0 / (dp * dp));
    }
    (nodes, weights)
}

/// Mitsuba's `roughplastic` at one hit: the textures read, the coat's tables borrowed.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlastic<'a> {
    /// Albedo of the diffuse base.
    pub diffuse_reflectance: Color,
    /// Factor on the coat's reflection; 1 for physical realism.
    pub specular_reflectance: Color,
    /// Account for the colour shift of internal scattering (`R/(1 − R·R_int)`).
    pub nonlinear: bool,
    /// The coat: distribution, index and tables.
    pub coat: &'a RoughCoat,
}

impl RoughPlastic<'_> {
    /// Probability of sampling the coat given the transmittance `t_o` towards `wo`.
    fn prob_specular(&self, t_o: f32) -> f32 {
        let (d, s) = (mean(self.diffuse_reflectance), mean(self.specular_reflectance));
        let w = if d + s > 0.0 { s / (d + s) } else { 0.5 };
        let (ps, pd) = ((1.0 - t_o) * w, t_o * (1.0 - w));
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    /// Coat plus base, times `cos θi`.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Color {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Color::ZERO;
        }
        let coat = self.coat;
        let mf = coat.microfacet;
        let h = (wo + wi).normalize();
        let (f, ..) = fresnel(wo.dot(h), coat.eta);
        let specular = self.specular_reflectance * (f * mf.d(h) * mf.g(wo, wi, h) / (4.0 * wo.z));
        let r = self.diffuse_reflectance;
        let r_int = coat.internal_reflectance;
        let r = if self.nonlinear { r / (Color::ONE - r * r_int) } else { r / (1.0 - r_int) };
        let (t_o, t_i) = (coat.transmittance(wo.z), coat.transmittance(wi.z));
        specular + r * (FRAC_1_PI / (coat.eta * coat.eta) * wi.z * t_o * t_i)
    }

    /// Mixture pdf of the coat's visible normals and the base's cosine lobe.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let ps = self.prob_specular(self.coat.transmittance(wo.z));
        let mf = self.coat.microfacet;
        let h = (wo + wi).normalize();
        ps * (mf.d(h) * mf.g1(wo, h) / (4.0 * wo.z)) + (1.0 - ps) * cosine_hemisphere_pdf(wi)
    }

    /// The coat (a reflection about a visible normal) or the base (cosine), by
    /// the sampling weight; the weight is `eval/pdf` of the mixture.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let ps = self.prob_specular(self.coat.transmittance(wo.z));
        let wi = if u_lobe < ps {
            reflect_about(wo, self.coat.microfacet.sample_visible(wo, u))
        } else {
            sample_cosine_hemisphere(u)
        };
        let pdf = self.pdf(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample { wi, weight: self.eval(wo, wi) / pdf, pdf, delta: false, eta: 1.0 })
    }
}
