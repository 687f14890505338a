//! Tests of pbrt-v4's layered BSDF ([`Layered`]). Its `eval` and `pdf` are
//! themselves estimates, so every comparison averages over many walks (one
//! per [`Layered::key`]) and allows a few standard errors of noise.

use super::layer::fr_dielectric;
use super::tests::dir_deg;
use super::{Bsdf, LayerBase, Layered, metal};
use crate::math::{Color, Vec2, Vec3};
use crate::sampler::Rng;
use std::f32::consts::PI;

fn coated(base: LayerBase, eta: f32, alpha: f32) -> Layered {
    Layered { eta, alpha, base, thickness: 0.0, albedo: Color::ZERO, g: 0.0, max_depth: 10, samples: 1, key: 0 }
}

fn diffuse(r: Color) -> LayerBase {
    LayerBase::Diffuse { reflectance: r }
}

fn gold(alpha: f32) -> LayerBase {
    let (eta, k) = metal("Au").unwrap();
    LayerBase::Conductor { eta: eta / 1.5, k: k / 1.5, alpha }
}

/// A uniformly distributed direction on the upper hemisphere (pdf 1/2π).
fn uniform(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Mean and standard error of the mean, per channel.
struct Mean {
    sum: [f64; 3],
    sq: [f64; 3],
    n: usize,
}

impl Mean {
    fn new() -> Self {
        Mean { sum: [0.0; 3], sq: [0.0; 3], n: 0 }
    }
    fn add(&mut self, c: Color) {
        for (i, v) in [c.x, c.y, c.z].into_iter().enumerate() {
            self.sum[i] += f64::from(v);
            self.sq[i] += f64::from(v) * f64::from(v);
        }
        self.n += 1;
    }
    fn mean(&self, i: usize) -> f64 {
        self.sum[i] / self.n as f64
    }
    fn error(&self, i: usize) -> f64 {
        let m = self.mean(i);
        ((self.sq[i] / self.n as f64 - m * m).max(0.0) / self.n as f64).sqrt()
    }
}

/// `∫ eval(wo, ·) dω` by uniform hemisphere sampling, a new walk each time.
fn eval_albedo(b: &Layered, wo: Vec3, n: usize, seed: u64) -> Mean {
    let mut rng = Rng::for_sample(seed, 1, 0);
    let mut m = Mean::new();
    for i in 0..n {
        let wi = uniform(Vec2::new(rng.next_f32(), rng.next_f32()));
        let b = Layered { key: i as u32, ..b.clone() };
        m.add(b.eval(wo, wi) * (2.0 * PI));
    }
    m
}

/// The mean sample weight (delta lobes included): the directional albedo.
fn sample_albedo(b: &Layered, wo: Vec3, n: usize, seed: u64) -> Mean {
    let mut rng = Rng::for_sample(seed, 2, 0);
    let mut m = Mean::new();
    for i in 0..n {
        let b = Layered { key: i as u32, ..b.clone() };
        let (ul, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
        m.add(b.sample(wo, ul, u).map_or(Color::ZERO, |s| s.weight));
    }
    m
}

fn close(what: &str, a: &Mean, b: &Mean, abs: f64) {
    for i in 0..3 {
        let (x, y) = (a.mean(i), b.mean(i));
        let sigma = (a.error(i).powi(2) + b.error(i).powi(2)).sqrt();
        assert!((x - y).abs() <= 5.0 * sigma + abs, "{what}, channel {i}: {x} vs {y} (σ {sigma})");
    }
}

#[test]
fn a_coat_of_index_one_is_the_base() {
    for base in [diffuse(Color::new(0.2, 0.5, 0.9)), gold(0.3)] {
        let b = coated(base.clone(), 1.0, 0.0);
        for (o, i) in [(10.0, 40.0), (60.0, 5.0), (75.0, 80.0)] {
            let (wo, mut wi) = (dir_deg(o), dir_deg(i));
            wi.x = -wi.x;
            let got = b.eval(wo, wi);
            let want = base.f(wo, wi) * wi.z;
            assert!((got - want).abs().max_element() <= 1e-5 * want.max_element().max(1.0), "{got} vs {want}");
        }
    }
}

#[test]
fn a_clear_thin_coat_over_white_conserves_energy() {
    let b = Layered { max_depth: 400, ..coated(diffuse(Color::ONE), 1.5, 0.0) };
    for deg in [0.0, 45.0, 80.0] {
        let wo = dir_deg(deg);
        let s = sample_albedo(&b, wo, 40_000, 3);
        for i in 0..3 {
            assert!((s.mean(i) - 1.0).abs() < 5.0 * s.error(i) + 1e-3, "{deg}°: albedo {}", s.mean(i));
        }
        // eval integrates to the albedo less the coat's own mirror reflection.
        let f = fr_dielectric(wo.z, 1.5);
        let e = eval_albedo(&b, wo, 40_000, 4);
        assert!((e.mean(0) + f64::from(f) - 1.0).abs() < 5.0 * e.error(0) + 5e-3, "{deg}°: {}", e.mean(0));
    }
}

#[test]
fn a_clear_thin_smooth_coat_sums_every_internal_bounce() {
    // Infinitely many bounces under a smooth coat of index η over albedo ρ:
    // T(wo)·T(wi)/η² · ρ/(π(1 − ρ·Fdr)) · cos θi, with Fdr the cosine-weighted
    // mean internal reflectance (the closed form of Mitsuba's `plastic` with
    // `nonlinear`, whose Fdr is a fit; here it is integrated).
    let (r, eta) = (Color::new(0.1, 0.5, 0.9), 1.5f32);
    let fdr: f64 = (0..20_000)
        .map(|i| {
            let c = (i as f64 + 0.5) / 20_000.0;
            2.0 * c * f64::from(fr_dielectric(-(c as f32), eta)) / 20_000.0
        })
        .sum();
    let b = Layered { max_depth: 400, ..coated(diffuse(r), eta, 0.0) };
    let mut rng = Rng::for_sample(5, 0, 0);
    for (o, i) in [(0.0, 30.0), (50.0, 20.0), (70.0, 70.0)] {
        let (wo, wi) = (dir_deg(o), dir_deg(i));
        let mut m = Mean::new();
        for k in 0..20_000 {
            m.add(Layered { key: rng.next_u32() ^ k, ..b.clone() }.eval(wo, wi));
        }
        let t = f64::from((1.0 - fr_dielectric(wo.z, eta)) * (1.0 - fr_dielectric(wi.z, eta)) / (eta * eta));
        for c in 0..3 {
            let rho = f64::from(r[c]);
            let w = t * rho / (std::f64::consts::PI * (1.0 - rho * fdr)) * f64::from(wi.z);
            assert!((m.mean(c) - w).abs() < 5.0 * m.error(c) + 1e-4 * w, "{o}°/{i}° ch {c}: {} vs {w}", m.mean(c));
        }
    }
}

/// The sampled weights (an estimate of `∫ f cos` over where they land) and
/// the walk's unbiased estimate of `f·cos` (next-event estimation alone)
/// agree over the whole hemisphere and over each of a few cells; pbrt's
/// estimate with its multiple importance sampling is within 10 % of it.
fn sample_agrees_with_eval(b: &Layered, wo: Vec3) {
    const Z: usize = 3;
    const PHI: usize = 4;
    let cell = |v: Vec3| {
        let phi = v.y.atan2(v.x).rem_euclid(2.0 * PI);
        ((v.z * Z as f32) as usize).min(Z - 1) * PHI + ((phi / (2.0 * PI) * PHI as f32) as usize).min(PHI - 1)
    };
    let n = 400_000;
    let mut rng = Rng::for_sample(7, 0, 0);
    let mut sampled: Vec<Mean> = (0..Z * PHI).map(|_| Mean::new()).collect();
    let mut evaluated: Vec<Mean> = (0..Z * PHI).map(|_| Mean::new()).collect();
    let (mut nee, mut mis) = (Mean::new(), Mean::new());
    for i in 0..n {
        let b = Layered { key: i as u32, ..b.clone() };
        let (ul, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
        let s = b.sample(wo, ul, u).filter(|s| !s.delta);
        let wi = uniform(Vec2::new(rng.next_f32(), rng.next_f32()));
        let e = b.estimate(wo, wi, false) * (2.0 * PI);
        for (c, (sm, em)) in sampled.iter_mut().zip(evaluated.iter_mut()).enumerate() {
            sm.add(s.filter(|s| cell(s.wi) == c).map_or(Color::ZERO, |s| s.weight));
            em.add(if cell(wi) == c { e } else { Color::ZERO });
        }
        if i % 8 == 0 {
            nee.add(e);
            mis.add(b.eval(wo, wi) * (2.0 * PI));
        }
        if let Some(s) = s {
            assert!(s.weight.is_finite() && s.pdf > 0.0, "{s:?}");
            assert!(b.pdf(wo, s.wi) > 0.0);
        }
    }
    for (c, (sm, em)) in sampled.iter().zip(&evaluated).enumerate() {
        close(&format!("cell {c}"), sm, em, 5e-4);
    }
    let (mut ts, mut te) = (Mean::new(), Mean::new());
    for i in 0..3 {
        ts.sum[i] = sampled.iter().map(|m| m.sum[i]).sum();
        te.sum[i] = evaluated.iter().map(|m| m.sum[i]).sum();
        // The cells' errors add in quadrature (an upper bound: they are
        // anticorrelated, one direction per sample).
        ts.sq[i] = sampled.iter().map(|m| m.error(i).powi(2)).sum::<f64>().sqrt();
        te.sq[i] = evaluated.iter().map(|m| m.error(i).powi(2)).sum::<f64>().sqrt();
    }
    ts.n = n;
    te.n = n;
    for i in 0..3 {
        let (a, b) = (ts.mean(i), te.mean(i));
        let sigma = (ts.sq[i].powi(2) + te.sq[i].powi(2)).sqrt();
        assert!((a - b).abs() <= 4.0 * sigma + 5e-4, "whole hemisphere, channel {i}: {a} vs {b} (σ {sigma})");
        let (x, y) = (nee.mean(i), mis.mean(i));
        assert!((y - x).abs() <= 0.1 * x + 4.0 * (nee.error(i) + mis.error(i)), "pbrt's MIS, channel {i}: {y} vs {x}");
    }
}

#[test]
fn sampling_agrees_with_eval_for_a_rough_coat_over_diffuse() {
    let b = Layered {
        thickness: 0.3,
        albedo: Color::new(0.9, 0.5, 0.1),
        g: 0.4,
        ..coated(diffuse(Color::new(0.8, 0.4, 0.2)), 1.5, 0.3)
    };
    sample_agrees_with_eval(&b, dir_deg(35.0));
}

#[test]
fn sampling_agrees_with_eval_for_a_coated_rough_conductor() {
    let b = Layered { thickness: 0.01, ..coated(gold(0.4), 1.5, 0.2) };
    sample_agrees_with_eval(&b, dir_deg(60.0));
}

#[test]
fn sampling_agrees_with_eval_through_a_smooth_coat() {
    let b = Layered { thickness: 0.1, albedo: Color::splat(0.7), g: -0.3, ..coated(gold(0.25), 1.33, 0.0) };
    sample_agrees_with_eval(&b, dir_deg(20.0));
    let b = Layered {
        thickness: 0.5,
        albedo: Color::new(0.95, 0.6, 0.2),
        g: 0.6,
        ..coated(diffuse(Color::splat(0.3)), 1.5, 0.0)
    };
    sample_agrees_with_eval(&b, dir_deg(50.0));
}

#[test]
fn estimates_are_functions_of_the_key_and_directions() {
    let b = Layered { thickness: 0.2, albedo: Color::splat(0.5), ..coated(diffuse(Color::splat(0.5)), 1.5, 0.3) };
    let (wo, wi) = (dir_deg(30.0), dir_deg(50.0));
    assert_eq!(b.eval(wo, wi), b.eval(wo, wi));
    assert_eq!(b.pdf(wo, wi), b.pdf(wo, wi));
    assert_eq!(b.sample(wo, 0.7, Vec2::new(0.3, 0.6)), b.sample(wo, 0.7, Vec2::new(0.3, 0.6)));
    let others: Vec<Color> = (1..8).map(|k| Layered { key: k, ..b.clone() }.eval(wo, wi)).collect();
    assert!(others.iter().any(|&e| e != b.eval(wo, wi)), "the key changes the walk");
    // One-sided, as Prism's other BSDFs: the material flips the normal.
    assert_eq!(b.eval(-wo, wi), Color::ZERO);
    assert_eq!(b.eval(wo, -wi), Color::ZERO);
    assert!(b.sample(-wo, 0.5, Vec2::splat(0.5)).is_none());
}

#[test]
fn only_a_smooth_coat_over_a_mirror_through_a_clear_slab_is_a_delta() {
    assert!(Bsdf::Layered(coated(gold(0.0), 1.5, 0.0)).is_delta());
    assert!(!Bsdf::Layered(coated(gold(0.1), 1.5, 0.0)).is_delta());
    assert!(!Bsdf::Layered(coated(gold(0.0), 1.5, 0.1)).is_delta());
    assert!(!Bsdf::Layered(Layered { albedo: Color::splat(0.5), ..coated(gold(0.0), 1.5, 0.0) }).is_delta());
    assert!(!Bsdf::Layered(coated(diffuse(Color::ONE), 1.5, 0.0)).is_delta());
    // A mirror under a smooth coat reflects all but the slab's absorption.
    let b = Layered {
        thickness: 0.25,
        ..coated(LayerBase::Conductor { eta: Color::ONE, k: Color::splat(1e4), alpha: 0.0 }, 1.5, 0.0)
    };
    let s = sample_albedo(&b, dir_deg(0.0), 20_000, 9);
    // Normal incidence: F = 0.04 at the top, then (1 − F)² e^{−2τ} Σ (F e^{−2τ})ⁿ.
    let (f, t) = (0.04f64, (-0.5f64).exp());
    let want = f + (1.0 - f) * (1.0 - f) * t / (1.0 - f * t);
    assert!((s.mean(0) - want).abs() < 5.0 * s.error(0) + 1e-4, "{} vs {want}", s.mean(0));
}
