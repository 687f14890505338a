//! χ², reciprocity and energy tests of the principled BSDFs
//! ([`Principled`], [`PrincipledThin`]); their agreement with Mitsuba's own
//! values and samples is `tests/mitsuba_principled.rs`.

use super::chi2::{Fit, chi2_test, direction};
use super::tests::{albedo, dir_deg};
use super::*;
use crate::sampler::Rng;
use rayon::prelude::*;
use std::f64::consts::TAU;

const SAMPLES: usize = 400_000;

type Case = (String, Bsdf<'static>, Vec3);

fn red() -> Color {
    Color::new(0.7, 0.4, 0.2)
}

/// Parameter sets whose sampler draws exactly by `pdf`: every lobe of the
/// thin BSDF; the principled BSDF without transmission, or from inside, or
/// with only its dielectric lobes (`spec_trans = 1`). (With transmission
/// and the diffuse or clearcoat lobe, from outside, Mitsuba's lobe choice
/// reads the Fresnel term of a normal unrelated to the final direction: see
/// the module docs of `principled.rs`.)
fn principled_sets() -> Vec<(&'static str, Principled, &'static [f32])> {
    let base = Principled { base_color: red(), ..Principled::default() };
    let front: &[f32] = &[1.0];
    let both: &[f32] = &[1.0, -1.0];
    vec![
        ("plain", base.clone(), front),
        ("rough", Principled { roughness: 1.0, ..base.clone() }, front),
        (
            "metal, anisotropic",
            Principled { metallic: 0.7, roughness: 0.4, anisotropic: 0.6, spec_tint: 0.4, ..base.clone() },
            front,
        ),
        ("sheen, flatness", Principled { sheen: 0.8, sheen_tint: 0.5, flatness: 0.5, ..base.clone() }, front),
        ("clearcoat", Principled { clearcoat: 0.9, clearcoat_gloss: 0.3, roughness: 0.3, ..base.clone() }, front),
        (
            "sampling rates",
            Principled {
                clearcoat: 0.5,
                rates: PrincipledRates { diffuse: 1.5, specular: 0.5, clearcoat: 2.0 },
                ..base.clone()
            },
            front,
        ),
        ("glass", Principled { spec_trans: 1.0, roughness: 0.4, eta: 1.4, anisotropic: 0.5, ..base.clone() }, both),
        ("half glass, inside", Principled { spec_trans: 0.5, roughness: 0.5, metallic: 0.2, ..base }, &[-1.0]),
    ]
}

fn thin_sets() -> Vec<(&'static str, PrincipledThin)> {
    let base = PrincipledThin { base_color: red(), ..PrincipledThin::default() };
    vec![
        ("thin plain", base.clone()),
        (
            "thin specular",
            PrincipledThin { spec_trans: 0.7, roughness: 0.4, eta: 1.33, spec_tint: 0.3, ..base.clone() },
        ),
        ("thin diffuse", PrincipledThin { diff_trans: 1.2, sheen: 0.5, flatness: 0.4, ..base.clone() }),
        (
            "thin everything",
            PrincipledThin {
                anisotropic: 0.8,
                spec_trans: 0.5,
                diff_trans: 0.6,
                roughness: 0.35,
                eta: 1.6,
                rates: PrincipledThinRates {
                    specular_reflection: 2.0,
                    specular_transmission: 0.5,
                    diffuse_reflection: 1.5,
                    diffuse_transmission: 0.7,
                },
                ..base
            },
        ),
    ]
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (name, b, sides) in principled_sets() {
        for &side in sides {
            for a in [10.0, 50.0, 80.0] {
                let wo = dir_deg(a) * Vec3::new(1.0, 1.0, side);
                out.push((format!("{name} θo={a} side {side}"), Bsdf::Principled(b.clone()), wo));
            }
        }
    }
    for (name, b) in thin_sets() {
        for side in [1.0, -1.0] {
            for a in [10.0, 50.0, 80.0] {
                let wo = dir_deg(a) * Vec3::new(1.0, 1.0, side);
                out.push((format!("{name} θo={a} side {side}"), Bsdf::PrincipledThin(b.clone()), wo));
            }
        }
    }
    out
}

#[test]
fn chi2_principled_sampling_matches_pdf() {
    let cases = cases();
    let per_case = 1.0 - 0.99f64.powf(1.0 / cases.len() as f64);
    let failures: Vec<String> = cases
        .par_iter()
        .enumerate()
        .filter_map(|(i, (name, bsdf, wo))| {
            let r = chi2_test(bsdf, *wo, SAMPLES, 900 + i as u64, Fit::Exact);
            let bad = r.p_value < per_case || r.weight_mismatches > SAMPLES / 100_000 || r.outside_support > 0;
            bad.then(|| format!("{name}: {r:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "significance {per_case:.2e}:\n{}", failures.join("\n"));
}

/// Random direction pairs on the upper hemisphere.
fn pairs(n: usize, seed: u64) -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::for_sample(seed, 3, 0);
    let mut dir = || {
        let z = 0.02 + 0.98 * rng.next_f32();
        direction(f64::from(z), f64::from(rng.next_f32()) * TAU)
    };
    (0..n).map(|_| (dir(), dir())).collect()
}

fn close(a: Color, b: Color) -> bool {
    (a - b).abs().max_element() <= 2e-3 * a.abs().max_element().max(b.abs().max_element()) + 1e-6
}

#[test]
fn principled_reflection_is_reciprocal() {
    // Every reflective lobe, including the clearcoat and sheen, is symmetric
    // in its two directions: f(wo, wi) = f(wi, wo).
    let b = Bsdf::Principled(Principled {
        base_color: red(),
        roughness: 0.4,
        anisotropic: 0.5,
        metallic: 0.3,
        spec_trans: 0.3,
        spec_tint: 0.3,
        sheen: 0.6,
        sheen_tint: 0.4,
        flatness: 0.3,
        clearcoat: 0.8,
        clearcoat_gloss: 0.5,
        ..Principled::default()
    });
    for (wo, wi) in pairs(2000, 1) {
        let (f1, f2) = (b.eval(wo, wi) / wi.z, b.eval(wi, wo) / wo.z);
        assert!(close(f1, f2), "{f1} vs {f2} at {wo}, {wi}");
    }
}

#[test]
fn principled_transmission_obeys_generalised_reciprocity() {
    // Radiance BTDFs: f(wo, wi)/η_o² = f(wi, wo)/η_i² (Veach 1997, §5.2).
    let eta = 1.45f32;
    let b =
        Bsdf::Principled(Principled { spec_trans: 0.8, roughness: 0.5, eta, anisotropic: 0.4, ..Default::default() });
    let mut nonzero = 0;
    for (wo, wi) in pairs(2000, 2) {
        let wi = wi * Vec3::new(1.0, 1.0, -1.0);
        let f1 = b.eval(wo, wi) / wi.z.abs();
        let f2 = b.eval(wi, wo) / wo.z.abs() / (eta * eta);
        nonzero += usize::from(f1.x > 0.0);
        assert!(close(f1, f2), "{f1} vs {f2} at {wo}, {wi}");
    }
    assert!(nonzero > 100, "transmission must be non-zero for many pairs: {nonzero}");
}

#[test]
fn thin_sheet_reflects_reciprocally_and_is_the_same_from_both_sides() {
    let b = Bsdf::PrincipledThin(PrincipledThin {
        base_color: red(),
        spec_trans: 0.6,
        diff_trans: 0.8,
        roughness: 0.4,
        anisotropic: 0.5,
        sheen: 0.5,
        spec_tint: 0.4,
        ..PrincipledThin::default()
    });
    let flip = Vec3::new(1.0, 1.0, -1.0);
    let mut transmitted = 0;
    for (wo, wi) in pairs(2000, 3) {
        for wi in [wi, wi * flip] {
            let f = b.eval(wo, wi) / wi.z.abs();
            transmitted += usize::from(wi.z < 0.0 && f.x > 0.0);
            // Its reflection is reciprocal. (Its specular transmission is not
            // quite: Mitsuba masks `wi` against the half vector of `wo` and
            // `wi` mirrored, which is not symmetric in the two.)
            if wi.z > 0.0 {
                assert!(close(f, b.eval(wi, wo) / wo.z.abs()), "swapped at {wo}, {wi}");
            }
            // And the sheet has no inside: seen from behind, the same.
            assert!(close(f, b.eval(-wo, -wi) / wi.z.abs()), "from behind at {wo}, {wi}");
        }
    }
    assert!(transmitted > 1000, "{transmitted}");
}

#[test]
fn white_metal_and_thin_glass_create_no_energy() {
    // A white metal's Schlick Fresnel is 1: its albedo is GGX's single
    // scattering, below 1. A clear thin sheet (specular only, white) splits
    // the dielectric Fresnel between reflection and transmission.
    let metal = Bsdf::Principled(Principled {
        base_color: Color::ONE,
        metallic: 1.0,
        roughness: 0.6,
        anisotropic: 0.5,
        ..Default::default()
    });
    let sheet = Bsdf::PrincipledThin(PrincipledThin {
        base_color: Color::ONE,
        spec_trans: 1.0,
        roughness: 0.2,
        ..Default::default()
    });
    for (j, a) in [0.0, 30.0, 60.0, 80.0].into_iter().enumerate() {
        for b in [&metal, &sheet] {
            let (e, se) = albedo(b, dir_deg(a), 100_000, j as u64, false);
            assert!(e.max_element() <= 1.0 + 4.0 * se + 1e-4, "θo={a}: {e} ± {se} for {b:?}");
            assert!(e.min_element() > 0.5, "θo={a}: {e} for {b:?}");
        }
    }
}

#[test]
fn diffuse_lobe_is_lambert_at_roughness_zero_seen_head_on() {
    // Burley's diffuse at roughness 0 with wo along the normal: Fi = 0, no
    // retro-reflection, f = base/π·(1 − Fo/2) with Fo = (1 − cos θi)⁵.
    let b = Bsdf::Principled(Principled { base_color: red(), roughness: 0.0, eta: 1.0 + 1e-6, ..Default::default() });
    for a in [30.0f32, 60.0, 85.0] {
        let wi = dir_deg(a);
        let fo = (1.0 - wi.z).powi(5);
        let expected = red() * (std::f32::consts::FRAC_1_PI * (1.0 - 0.5 * fo) * wi.z);
        let v = b.eval(Vec3::Z, wi);
        assert!(close(v, expected), "θi={a}: {v} vs {expected}");
    }
}
