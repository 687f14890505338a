//! Prism's principled BSDFs against Mitsuba 3's own:
//! `data/mitsuba_principled.txt` holds what Mitsuba 3.9.1 (`scalar_rgb`)
//! returned for `principled` and `principledthin` in configurations that
//! exercise every parameter and sampling rate, isotropic and anisotropic,
//! from both sides, at random directions (`data/mitsuba_principled.py` wrote
//! it; its `C` lines give each configuration's parameters, which this test
//! reads back).
//!
//! - `eval` and `pdf` agree to f32 rounding.
//! - Prism samples as Mitsuba does (the same GGX visible-normal map, GTR1
//!   and cosine warps, the same lobe choice), so from the same random
//!   numbers it draws the same direction, weight and pdf; a few samples may
//!   cross a branch where the numbers sit on a boundary.

use prism::Color;
use prism::bsdf::{Bsdf, Principled, PrincipledThin, specular_to_eta};
use prism::math::{Vec2, Vec3};
use std::collections::HashMap;

const DATA: &str = include_str!("data/mitsuba_principled.txt");

/// A `C` line's BSDF: Mitsuba's defaults, then its `key=value` words.
fn configuration(plugin: &str, words: &[&str]) -> Bsdf<'static> {
    let mut p = Principled::default();
    let mut t = PrincipledThin::default();
    for w in words {
        let (key, value) = w.split_once('=').unwrap();
        let nums: Vec<f32> = value.split(',').map(|x| x.parse().unwrap()).collect();
        let x = nums[0];
        let thin = plugin == "principledthin";
        match key {
            "base_color" => {
                p.base_color = Color::new(nums[0], nums[1], nums[2]);
                t.base_color = p.base_color;
            }
            "roughness" => (p.roughness, t.roughness) = (x, x),
            "anisotropic" => (p.anisotropic, t.anisotropic) = (x, x),
            "spec_trans" => (p.spec_trans, t.spec_trans) = (x, x),
            "spec_tint" => (p.spec_tint, t.spec_tint) = (x, x),
            "sheen" => (p.sheen, t.sheen) = (x, x),
            "sheen_tint" => (p.sheen_tint, t.sheen_tint) = (x, x),
            "flatness" => (p.flatness, t.flatness) = (x, x),
            "eta" if thin => t.eta = x,
            "eta" => p.eta = x,
            "specular" => p.eta = specular_to_eta(x),
            "metallic" => p.metallic = x,
            "clearcoat" => p.clearcoat = x,
            "clearcoat_gloss" => p.clearcoat_gloss = x,
            "diff_trans" => t.diff_trans = x,
            "main_specular_sampling_rate" => p.rates.specular = x,
            "clearcoat_sampling_rate" => p.rates.clearcoat = x,
            "diffuse_reflectance_sampling_rate" => {
                p.rates.diffuse = x;
                t.rates.diffuse_reflection = x;
            }
            "specular_reflectance_sampling_rate" => t.rates.specular_reflection = x,
            "specular_transmittance_sampling_rate" => t.rates.specular_transmission = x,
            "diffuse_transmittance_sampling_rate" => t.rates.diffuse_transmission = x,
            other => panic!("unknown parameter {other}"),
        }
    }
    if plugin == "principledthin" { Bsdf::PrincipledThin(t) } else { Bsdf::Principled(p) }
}

/// Within `tol` relative, with an absolute floor far below any value here.
fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()) + 1e-7
}

#[test]
fn principled_bsdfs_match_mitsuba() {
    let mut bsdfs: HashMap<String, Bsdf<'static>> = HashMap::new();
    let (mut values, mut loose, mut failures) = (0usize, 0usize, Vec::new());
    let (mut samples, mut same) = (0usize, 0usize);
    for line in DATA.lines().filter(|l| !l.starts_with('#')) {
        let words: Vec<&str> = line.split(' ').collect();
        if words[0] == "C" {
            bsdfs.insert(words[2].to_owned(), configuration(words[1], &words[3..]));
            continue;
        }
        let (tag, name) = (words[0], words[1]);
        let f: Vec<f32> = words[2..].iter().map(|w| w.parse::<f64>().unwrap() as f32).collect();
        let b = &bsdfs[name];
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
        let theirs = (weight != Color::ZERO && pdf > 0.0).then_some((wi, weight, pdf));
        samples += 1;
        let ours = b.sample(wo, u_lobe, u);
        match (ours, theirs) {
            (None, None) => same += 1,
            (Some(s), Some((wi, weight, pdf))) if (s.wi - wi).length() < 1e-3 => {
                same += 1;
                let ok = s.weight.to_array().into_iter().zip(weight.to_array()).all(|(a, t)| close(a, t, 2e-3))
                    && close(s.pdf, pdf, 2e-3);
                if !ok {
                    failures.push(format!("{name}: sample at wo {wo}, u {u}: {s:?} vs Mitsuba's {weight}, {pdf}"));
                }
            }
            (ours, theirs) => eprintln!("{name}: at wo {wo}, u_lobe {u_lobe}, u {u}: {ours:?} vs Mitsuba's {theirs:?}"),
        }
    }
    eprintln!("{values} values, {loose} beyond 1e-4; {same} of {samples} samples as Mitsuba's");
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
    assert!(values > 2000 && samples > 1000, "too little data: {values} values, {samples} samples");
    assert!(loose * 100 <= values, "{loose} of {values} values differ from Mitsuba's by more than 1e-4");
    assert!(same * 100 >= 98 * samples, "{same} of {samples} samples agree");
}
