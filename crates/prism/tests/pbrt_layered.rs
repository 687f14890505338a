//! Prism's layered BSDF against pbrt-v4's own `LayeredBxDF`:
//! `data/pbrt_layered.txt` holds what pbrt-v4's code (its `bxdfs.h`/`.cpp` of 5f7a606, linked by
//! `data/pbrt_layered.cpp`) estimates for four coats at one direction each —
//! the mean sample weight (the directional albedo), `∫ f·cos` over the
//! hemisphere and `∫ pdf` — and Prism's estimates of the same three must
//! agree within the two estimators' noise. They are stochastic in both
//! renderers and drawn from different random numbers, so agreement is in
//! the mean: pbrt's rough-coat `f` is 5–8 % above its samples
//! (`docs/rendering.md`), and Prism's must be too.

use prism::Color;
use prism::bsdf::{LayerBase, Layered};
use prism::math::{Vec2, Vec3};
use prism::sampler::Rng;
use std::f32::consts::PI;

const DATA: &str = include_str!("data/pbrt_layered.txt");

fn configuration(name: &str) -> Layered {
    let grey = Color::splat;
    let clear = |eta, alpha, base, thickness, samples| Layered {
        eta,
        alpha,
        base,
        thickness,
        albedo: Color::ZERO,
        g: 0.0,
        max_depth: 10,
        samples,
        key: 0,
    };
    let metal = |eta: f32, alpha| LayerBase::Conductor { eta: grey(0.2 / eta), k: grey(3.5 / eta), alpha };
    match name {
        "C1" => Layered {
            albedo: grey(0.9),
            g: 0.4,
            ..clear(1.5, 0.3, LayerBase::Diffuse { reflectance: grey(0.8) }, 0.3, 1)
        },
        "C2" => clear(1.5, 0.2, metal(1.5, 0.4), 0.01, 1),
        "C3" => Layered { albedo: grey(0.7), g: -0.3, ..clear(1.33, 0.0, metal(1.33, 0.25), 0.1, 1) },
        "C4" => clear(1.5, 0.0, LayerBase::Diffuse { reflectance: grey(0.5) }, 0.01, 2),
        _ => panic!("unknown configuration {name}"),
    }
}

/// Mean and standard error of the mean.
fn mean(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut n, mut s, mut sq) = (0.0, 0.0, 0.0);
    for v in values {
        n += 1.0;
        s += v;
        sq += v * v;
    }
    let m = s / n;
    (m, ((sq / n - m * m).max(0.0) / n).sqrt())
}

#[test]
fn layered_estimates_match_pbrt_v4() {
    let n = 400_000u32;
    for line in DATA.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let b = configuration(f[0]);
        let (t, p) = ((num(1) as f32).to_radians(), 0.3f32);
        let wo = Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
        let mut rng = Rng::for_sample(11, 0, 0);
        let mut draws: Vec<(f32, Vec2, Vec3)> = Vec::with_capacity(n as usize);
        for _ in 0..n {
            let (uc, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
            let (z, phi) = (rng.next_f32(), 2.0 * PI * rng.next_f32());
            let r = (1.0 - z * z).max(0.0).sqrt();
            draws.push((uc, u, Vec3::new(r * phi.cos(), r * phi.sin(), z)));
        }
        let at = |i: usize| Layered { key: i as u32, ..b.clone() };
        let sample = mean(
            draws
                .iter()
                .enumerate()
                .map(|(i, &(uc, u, _))| at(i).sample(wo, uc, u).map_or(0.0, |s| f64::from(s.weight.x))),
        );
        let eval = mean(draws.iter().enumerate().map(|(i, &(_, _, wi))| f64::from(at(i).eval(wo, wi).x * 2.0 * PI)));
        let pdf = mean(draws.iter().enumerate().map(|(i, &(_, _, wi))| f64::from(at(i).pdf(wo, wi) * 2.0 * PI)));
        for (what, ours, theirs, se) in [
            ("mean sample weight", sample, num(2), num(3)),
            ("∫ f·cos", eval, num(4), num(5)),
            ("∫ pdf", pdf, num(6), num(7)),
        ] {
            let sigma = (ours.1 * ours.1 + se * se).sqrt();
            eprintln!(
                "{} at {}°, {what}: {:.5} ± {:.5} vs pbrt-v4's {theirs:.5} ± {se:.5}",
                f[0], f[1], ours.0, ours.1
            );
            assert!((ours.0 - theirs).abs() < 4.0 * sigma, "{} {what}: {} vs pbrt-v4's {theirs}", f[0], ours.0);
        }
    }
}
