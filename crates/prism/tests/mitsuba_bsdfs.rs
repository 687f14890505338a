//! Prism's rough BSDFs against Mitsuba 3's own: `data/mitsuba_bsdfs.txt`
//! holds what Mitsuba 3.9.1 (`scalar_rgb`) returned for `roughconductor`,
//! `roughdielectric` and `roughplastic` with both microfacet distributions,
//! and for `plastic`, at random directions (`data/mitsuba_bsdfs.py` wrote it).
//!
//! - `eval` and `pdf` agree to f32 rounding: every value here within 10⁻⁴
//!   relative. The test allows 1 % of them up to 2·10⁻³: in a larger sample
//!   we saw refractions near grazing, whose half vector cancels, where
//!   Mitsuba's f32 and ours were each 0.3 % from the f64 value. For
//!   `roughplastic` this checks the precomputed coat tables.
//! - A sample's weight is Prism's `eval/pdf` at the direction Mitsuba sampled.
//! - With Beckmann, and for smooth plastic, Prism draws the same direction as
//!   Mitsuba from the same random numbers (the same visible-normal routine);
//!   GGX maps the square to visible normals differently (Heitz 2018's
//!   listing), with the same density.

use prism::Color;
use prism::bsdf::{Bsdf, Conductor, Dielectric, Distribution, Microfacet, Plastic, RoughCoat, RoughPlastic, metal};
use prism::math::{Vec2, Vec3};
use std::collections::HashMap;

const DATA: &str = include_str!("data/mitsuba_bsdfs.txt");

/// The configuration `name` of `mitsuba_bsdfs.py`, and its coat tables.
fn configuration(name: &str, coats: &mut HashMap<String, RoughCoat>) -> Bsdf<'static> {
    let red = Color::new(0.7, 0.4, 0.2);
    if name == "smoothplastic" {
        return Bsdf::Plastic(Plastic { diffuse_reflectance: red, ..Plastic::default() });
    }
    let parts: Vec<&str> = name.split('-').collect();
    let distribution: Distribution = parts[1].parse().unwrap();
    let alpha: f32 = parts[2].parse().unwrap();
    match parts[0] {
        "conductor" => {
            let (eta, k) = metal("Au").unwrap();
            Bsdf::Conductor(Conductor { eta, k, specular_tint: Color::ONE, alpha, alpha_v: None, distribution })
        }
        "dielectric" => Bsdf::Dielectric(Dielectric { eta: 1.5, alpha, distribution, ..Dielectric::default() }),
        "plastic" => {
            let variant = parts.get(3).copied();
            let eta = if variant == Some("tinted") { 1.6 / 1.2 } else { 1.49 };
            let coat = coats
                .entry(name.to_owned())
                .or_insert_with(|| RoughCoat::new(Microfacet::new(distribution, alpha), eta));
            // The tables live as long as the test: leak a copy.
            let coat: &'static RoughCoat = Box::leak(Box::new(coat.clone()));
            Bsdf::RoughPlastic(RoughPlastic {
                diffuse_reflectance: red,
                specular_reflectance: if variant == Some("tinted") { Color::new(1.0, 0.5, 0.25) } else { Color::ONE },
                nonlinear: variant == Some("nonlinear"),
                coat,
            })
        }
        other => panic!("unknown configuration {other}"),
    }
}

fn rel(a: f32, b: f32) -> f32 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-30)
}

/// Within `tol` relative, with an absolute floor far below any value here.
fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()) + 1e-9
}

#[test]
fn rough_bsdfs_match_mitsuba() {
    let mut coats = HashMap::new();
    let mut bsdfs: HashMap<String, Bsdf<'static>> = HashMap::new();
    let (mut values, mut loose, mut failures) = (0usize, 0usize, Vec::new());
    let (mut same_direction, mut beckmann_samples, mut weights) = (0usize, 0usize, 0usize);
    for line in DATA.lines().filter(|l| !l.starts_with('#')) {
        let mut words = line.split(' ');
        let (tag, name) = (words.next().unwrap(), words.next().unwrap());
        let f: Vec<f32> = words.map(|w| w.parse::<f64>().unwrap() as f32).collect();
        let b = bsdfs.entry(name.to_owned()).or_insert_with(|| configuration(name, &mut coats));
        let wo = Vec3::new(f[0], f[1], f[2]);
        if tag == "E" {
            let wi = Vec3::new(f[3], f[4], f[5]);
            let (v, p) = (b.eval(wo, wi), b.pdf(wo, wi));
            for (ours, theirs) in v.to_array().into_iter().chain([p]).zip(f[6..10].iter().copied()) {
                values += 1;
                loose += usize::from(!close(ours, theirs, 1e-4));
                if !close(ours, theirs, 2e-3) {
                    failures.push(format!("{name}: eval/pdf at wo {wo}, wi {wi}: {ours} vs Mitsuba's {theirs}"));
                }
            }
            continue;
        }
        let (u_lobe, u) = (f[3], Vec2::new(f[4], f[5]));
        let (wi, weight, pdf) = (Vec3::new(f[6], f[7], f[8]), Color::new(f[9], f[10], f[11]), f[12]);
        if weight == Color::ZERO || wi == Vec3::ZERO {
            continue;
        }
        if b.is_delta() || (name == "smoothplastic" && wi.z == wo.z && wi.x == -wo.x) {
            // Smooth plastic's mirror lobe: compare the sample itself.
        } else {
            // Mitsuba's weight is our eval/pdf at its direction.
            weights += 1;
            let ours = b.eval(wo, wi) / b.pdf(wo, wi);
            for (a, t) in ours.to_array().into_iter().zip(weight.to_array()) {
                if !close(a, t, 2e-3) {
                    failures.push(format!("{name}: weight at wo {wo}, wi {wi}: {ours} vs Mitsuba's {weight}"));
                }
            }
        }
        if name.contains("beckmann") || name == "smoothplastic" {
            beckmann_samples += 1;
            if let Some(s) = b.sample(wo, u_lobe, u)
                && (s.wi - wi).length() < 1e-3
            {
                same_direction += 1;
                let ok = s.weight.to_array().into_iter().zip(weight.to_array()).all(|(a, t)| close(a, t, 2e-3));
                let ok = ok && (s.delta || rel(s.pdf, pdf) < 2e-3);
                if !ok {
                    failures.push(format!("{name}: sample at wo {wo}, u {u}: {s:?} vs Mitsuba's {weight}, {pdf}"));
                }
            }
        }
    }
    eprintln!(
        "{values} values, {loose} beyond 1e-4; {weights} sample weights; \
         {same_direction} of {beckmann_samples} Beckmann/smooth samples in Mitsuba's direction"
    );
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
    assert!(values > 2000 && weights > 400, "too little data: {values} values, {weights} weights");
    assert!(loose * 100 <= values, "{loose} of {values} values differ from Mitsuba's by more than 1e-4");
    // Directions cross from one sampler branch to another where the random
    // numbers sit on a boundary (a lobe choice, the Newton iteration's last
    // ulp): a few percent at most.
    assert!(same_direction * 100 >= 95 * beckmann_samples, "{same_direction} of {beckmann_samples} samples agree");
}
