//! Statistical, energy, reciprocity and closed-form tests of every BSDF,
//! for both microfacet distributions where a BSDF is rough.

use super::chi2::{Fit, chi2_test, direction, gamma_q, integrate_sphere, simpson};
use super::*;
use crate::math::Frame;
use crate::optics::fresnel_dielectric;
use crate::sampler::Rng;
use rayon::prelude::*;
use std::collections::HashMap;
use std::f64::consts::TAU as TAU64;
use std::sync::{Mutex, OnceLock};

const SAMPLES: usize = 1_000_000;
const ALPHAS: [f32; 4] = [0.05, 0.2, 0.5, 1.0];
pub(super) const DISTRIBUTIONS: [Distribution; 2] = [Distribution::Ggx, Distribution::Beckmann];

/// A local direction at polar angle `deg` (degrees) and a fixed, unaligned azimuth.
pub(super) fn dir_deg(deg: f32) -> Vec3 {
    let (t, p) = (deg.to_radians(), 0.3f32);
    Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

/// erf in f64 by the incomplete gamma function: erfc(x) = Q(½, x²).
pub(super) fn erf64(x: f64) -> f64 {
    (1.0 - gamma_q(0.5, x * x)).copysign(x)
}

/// Smith's exact masking for Beckmann, `1/(1 + Λ(a))` with `a = 1/(α tan θ)`
/// and `Λ = (erf(a) − 1)/2 + exp(−a²)/(2a√π)` (Walter et al. 2007, eq. 27).
pub(super) fn beckmann_smith(alpha: f64, cos_theta: f64) -> f64 {
    if cos_theta >= 1.0 {
        return 1.0;
    }
    let a = cos_theta / (alpha * (1.0 - cos_theta * cos_theta).sqrt());
    let lambda = (erf64(a) - 1.0) / 2.0 + (-a * a).exp() / (2.0 * a * std::f64::consts::PI.sqrt());
    1.0 / (1.0 + lambda)
}

fn gold(alpha: f32, distribution: Distribution) -> Bsdf<'static> {
    let (eta, k) = metal("Au").unwrap();
    Bsdf::Conductor(Conductor { eta, k, specular_tint: Color::ONE, alpha, alpha_v: None, distribution })
}

fn glass(alpha: f32, distribution: Distribution) -> Bsdf<'static> {
    Bsdf::Dielectric(Dielectric { eta: 1.5, alpha, distribution, ..Dielectric::default() })
}

/// Anisotropic roughnesses `(alpha_u, alpha_v)`: each way round, narrow
/// against wide.
pub(super) const ANISOTROPIC: [(f32, f32); 3] = [(0.05, 0.3), (0.6, 0.15), (0.25, 0.05)];

fn gold_anisotropic((alpha_u, alpha_v): (f32, f32), distribution: Distribution) -> Bsdf<'static> {
    let (eta, k) = metal("Au").unwrap();
    Bsdf::Conductor(Conductor {
        eta,
        k,
        specular_tint: Color::ONE,
        alpha: alpha_u,
        alpha_v: Some(alpha_v),
        distribution,
    })
}

fn glass_anisotropic((alpha_u, alpha_v): (f32, f32), distribution: Distribution) -> Bsdf<'static> {
    Bsdf::Dielectric(Dielectric {
        eta: 1.5,
        alpha: alpha_u,
        alpha_v: Some(alpha_v),
        distribution,
        ..Dielectric::default()
    })
}

/// The coat tables of (distribution, α, η), made once per test run (they
/// take a moment each) and kept for the rest of it.
pub(super) fn coat(distribution: Distribution, alpha: f32, eta: f32) -> &'static RoughCoat {
    type Coats = HashMap<(Distribution, u32, u32), &'static RoughCoat>;
    static COATS: OnceLock<Mutex<Coats>> = OnceLock::new();
    let key = (distribution, alpha.to_bits(), eta.to_bits());
    if let Some(c) = COATS.get_or_init(Default::default).lock().unwrap().get(&key) {
        return c;
    }
    // Made outside the lock so that parallel tests make theirs in parallel.
    let made: &'static RoughCoat = Box::leak(Box::new(RoughCoat::new(Microfacet::new(distribution, alpha), eta)));
    COATS.get_or_init(Default::default).lock().unwrap().entry(key).or_insert(made)
}

/// Mitsuba's `plastic` for α = 0, its `roughplastic` above.
pub(super) fn plastic(alpha: f32, distribution: Distribution, diffuse: Color) -> Bsdf<'static> {
    let p = Plastic { diffuse_reflectance: diffuse, ..Plastic::default() };
    if alpha <= 0.0 {
        return Bsdf::Plastic(p);
    }
    Bsdf::RoughPlastic(RoughPlastic {
        diffuse_reflectance: diffuse,
        specular_reflectance: p.specular_reflectance,
        nonlinear: p.nonlinear,
        coat: coat(distribution, alpha, p.int_ior / p.ext_ior),
    })
}

type Case = (String, Bsdf<'static>, Vec3);

fn diffuse_cases() -> Vec<Case> {
    [0.0, 60.0]
        .iter()
        .map(|&a| (format!("diffuse θo={a}"), Bsdf::Diffuse(Diffuse { reflectance: Color::splat(0.8) }), dir_deg(a)))
        .collect()
}

fn conductor_cases(distribution: Distribution) -> Vec<Case> {
    let mut v = Vec::new();
    for alpha in ALPHAS {
        for a in [0.0, 40.0, 75.0] {
            v.push((format!("conductor {distribution} α={alpha} θo={a}"), gold(alpha, distribution), dir_deg(a)));
        }
    }
    v
}

fn dielectric_cases(distribution: Distribution) -> Vec<Case> {
    let mut v = Vec::new();
    for alpha in ALPHAS {
        let b = glass(alpha, distribution);
        for a in [10.0, 50.0, 80.0] {
            v.push((format!("dielectric {distribution} α={alpha} θo={a} outside"), b.clone(), dir_deg(a)));
            let inside = dir_deg(a) * Vec3::new(1.0, 1.0, -1.0);
            v.push((format!("dielectric {distribution} α={alpha} θo={a} inside"), b.clone(), inside));
        }
    }
    v
}

/// Anisotropic conductors and dielectrics (outside and inside), seen from
/// an azimuth off both axes of the roughness.
fn anisotropic_cases(distribution: Distribution) -> Vec<Case> {
    let mut v = Vec::new();
    for a in ANISOTROPIC {
        for deg in [0.0, 45.0, 80.0] {
            let name = format!("{distribution} α=({}, {}) θo={deg}", a.0, a.1);
            v.push((format!("conductor {name}"), gold_anisotropic(a, distribution), dir_deg(deg)));
            let b = glass_anisotropic(a, distribution);
            v.push((format!("dielectric {name} outside"), b.clone(), dir_deg(deg)));
            v.push((format!("dielectric {name} inside"), b, dir_deg(deg) * Vec3::new(1.0, 1.0, -1.0)));
        }
    }
    v
}

/// The smooth plastic once (it has no distribution), the rough ones per distribution.
fn plastic_cases(distribution: Distribution) -> Vec<Case> {
    let alphas: &[f32] = if distribution == Distribution::Ggx { &[0.0, 0.05, 0.5, 1.0] } else { &[0.05, 0.5, 1.0] };
    let mut v = Vec::new();
    for &alpha in alphas {
        let b = plastic(alpha, distribution, Color::new(0.7, 0.4, 0.2));
        for a in [0.0, 45.0, 80.0] {
            v.push((format!("plastic {distribution} α={alpha} θo={a}"), b.clone(), dir_deg(a)));
        }
    }
    v
}

/// χ² cases in this module, for Šidák's correction: counted rather than
/// built (building the plastics makes their coat tables).
fn all_cases_count() -> usize {
    let rough = DISTRIBUTIONS.len() * ALPHAS.len();
    let anisotropic = DISTRIBUTIONS.len() * ANISOTROPIC.len() * 3 * 3;
    diffuse_cases().len() + rough * 3 + rough * 6 + 3 * (1 + 3 * DISTRIBUTIONS.len()) + anisotropic
}

/// Beckmann's visible-normal pdf is Mitsuba's: its masking fit makes it
/// integrate to `G1_fit(wo)/G1_exact(wo)`, within 0.35 % of 1, while the
/// sampler draws the exact visible normals; a rough Beckmann surface is
/// tested for the shape of its pdf (its normalisation is tested in
/// `microfacet_tests`).
fn fit_of(b: &Bsdf) -> Fit {
    let beckmann = match b {
        Bsdf::Conductor(c) => !c.is_smooth() && c.distribution == Distribution::Beckmann,
        Bsdf::Dielectric(d) => !d.is_smooth() && d.distribution == Distribution::Beckmann,
        Bsdf::RoughPlastic(p) => p.coat.microfacet().distribution == Distribution::Beckmann,
        Bsdf::Diffuse(_)
        | Bsdf::Plastic(_)
        | Bsdf::Layered(_)
        | Bsdf::Principled(_)
        | Bsdf::PrincipledThin(_)
        | Bsdf::MetallicRoughness(_)
        | Bsdf::ThinDielectric(_)
        | Bsdf::DiffuseTransmission(_) => false,
    };
    if beckmann { Fit::Shape } else { Fit::Exact }
}

/// Runs χ² cases at significance 0.01 with Šidák's correction over every
/// case of the module, and checks `weight == eval/pdf` on each sample.
fn run_chi2(cases: Vec<Case>, seed: u64) {
    let per_case = 1.0 - 0.99f64.powf(1.0 / all_cases_count() as f64);
    let failures: Vec<String> = cases
        .par_iter()
        .enumerate()
        .filter_map(|(i, (name, bsdf, wo))| {
            let r = chi2_test(bsdf, *wo, SAMPLES, seed + i as u64, fit_of(bsdf));
            // Near grazing, the half vector recomputed from (wo, wi) differs
            // from the sampled one in the last f32 bits: we saw 1 sample in
            // 10⁶ whose pdf differed by 0.2%, so allow 10 per million.
            let bad = r.p_value < per_case || r.weight_mismatches > SAMPLES / 100_000 || r.outside_support > 0;
            bad.then(|| format!("{name}: {r:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "significance {per_case:.2e}:\n{}", failures.join("\n"));
}

#[test]
fn chi2_diffuse() {
    run_chi2(diffuse_cases(), 100);
}

#[test]
fn chi2_conductor_ggx() {
    run_chi2(conductor_cases(Distribution::Ggx), 200);
}

#[test]
fn chi2_conductor_beckmann() {
    run_chi2(conductor_cases(Distribution::Beckmann), 250);
}

#[test]
fn chi2_dielectric_reflection_and_transmission_ggx() {
    run_chi2(dielectric_cases(Distribution::Ggx), 300);
}

#[test]
fn chi2_dielectric_reflection_and_transmission_beckmann() {
    run_chi2(dielectric_cases(Distribution::Beckmann), 350);
}

#[test]
fn chi2_anisotropic_ggx() {
    run_chi2(anisotropic_cases(Distribution::Ggx), 500);
}

#[test]
fn chi2_anisotropic_beckmann() {
    run_chi2(anisotropic_cases(Distribution::Beckmann), 550);
}

#[test]
fn chi2_plastic_ggx() {
    run_chi2(plastic_cases(Distribution::Ggx), 400);
}

#[test]
fn chi2_plastic_beckmann() {
    run_chi2(plastic_cases(Distribution::Beckmann), 450);
}

/// Monte Carlo albedo `E[weight]` (per channel, and its standard error of the
/// mean channel); with `undo_eta` transmitted weights are multiplied by η².
pub(super) fn albedo(bsdf: &Bsdf, wo: Vec3, n: usize, seed: u64, undo_eta: bool) -> (Color, f32) {
    let mut rng = Rng::for_sample(seed, 1, 0);
    let (mut sum, mut sum2) = (glam::DVec3::ZERO, 0.0f64);
    for _ in 0..n {
        let u_lobe = rng.next_f32();
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        if let Some(s) = bsdf.sample(wo, u_lobe, u) {
            let w = if undo_eta { s.weight * (s.eta * s.eta) } else { s.weight };
            let w = glam::DVec3::new(w.x.into(), w.y.into(), w.z.into());
            sum += w;
            let m = (w.x + w.y + w.z) / 3.0;
            sum2 += m * m;
        }
    }
    let mean = sum / n as f64;
    let m = (mean.x + mean.y + mean.z) / 3.0;
    let var = (sum2 / n as f64 - m * m).max(0.0);
    (Color::new(mean.x as f32, mean.y as f32, mean.z as f32), (var / n as f64).sqrt() as f32)
}

const SWEEP: [f32; 8] = [0.0, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0];
const ANGLES: [f32; 5] = [0.0, 30.0, 60.0, 80.0, 89.0];

/// A perfect reflector: complex index with a huge extinction, F → 1.
fn perfect_mirror(alpha: f32, distribution: Distribution) -> Bsdf<'static> {
    Bsdf::Conductor(Conductor {
        eta: Color::ONE,
        k: Color::splat(1e3),
        specular_tint: Color::ONE,
        alpha,
        alpha_v: None,
        distribution,
    })
}

#[test]
fn furnace_nothing_creates_energy() {
    // (name, BSDF, undo η², samples per angle)
    let mut bsdfs: Vec<(String, Bsdf, bool, usize)> = Vec::new();
    for d in DISTRIBUTIONS {
        for alpha in SWEEP {
            bsdfs.push((format!("mirror {d} α={alpha}"), perfect_mirror(alpha, d), false, 50_000));
            for name in METALS {
                let (eta, k) = metal(name).unwrap();
                let b = Bsdf::Conductor(Conductor {
                    eta,
                    k,
                    specular_tint: Color::ONE,
                    alpha,
                    alpha_v: None,
                    distribution: d,
                });
                bsdfs.push((format!("{name} {d} α={alpha}"), b, false, 10_000));
            }
            bsdfs.push((format!("glass {d} α={alpha}"), glass(alpha, d), true, 50_000));
            bsdfs.push((format!("white plastic {d} α={alpha}"), plastic(alpha, d, Color::ONE), false, 50_000));
        }
    }
    let failures: Vec<String> = bsdfs
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, (name, bsdf, undo, n))| {
            let sides: &[f32] = if bsdf.has_transmission() { &[1.0, -1.0] } else { &[1.0] };
            let mut out = Vec::new();
            for &side in sides {
                for (j, &a) in ANGLES.iter().enumerate() {
                    let wo = dir_deg(a) * Vec3::new(1.0, 1.0, side);
                    let (e, se) = albedo(bsdf, wo, *n, (i * 16 + j) as u64, *undo);
                    // Plastic's Fdr fits (Mitsuba's) are good to ~0.5%: white
                    // plastic reflects up to 0.15% more than it receives.
                    if e.max_element() > 1.0 + 4.0 * se + 3e-3 {
                        out.push(format!("{name} θo={a} side {side}: {e} ± {se}"));
                    }
                }
            }
            out
        })
        .collect();
    assert!(failures.is_empty(), "albedo above 1:\n{}", failures.join("\n"));
}

#[test]
fn furnace_white_diffuse_is_one() {
    let b = Bsdf::Diffuse(Diffuse { reflectance: Color::ONE });
    for (j, a) in ANGLES.iter().enumerate() {
        let (e, _) = albedo(&b, dir_deg(*a), 10_000, j as u64, false);
        assert!((e - Color::ONE).abs().max_element() < 1e-5, "θo={a}: {e}");
    }
}

#[test]
fn furnace_smooth_dielectric_reflects_and_transmits_everything() {
    for eta in [1.33, 1.5, 2.4] {
        let b = Bsdf::Dielectric(Dielectric { eta, ..Dielectric::default() });
        for side in [1.0, -1.0] {
            for (j, a) in ANGLES.iter().enumerate() {
                let wo = dir_deg(*a) * Vec3::new(1.0, 1.0, side);
                let (e, _) = albedo(&b, wo, 10_000, j as u64, true);
                assert!((e - Color::ONE).abs().max_element() < 1e-4, "η={eta} θo={a} side {side}: {e}");
                // Both lobes are unit vectors obeying Snell's law.
                let s = b.sample(wo, 0.999, Vec2::ZERO).unwrap();
                assert!((s.wi.length() - 1.0).abs() < 1e-5);
                let sin_o = (1.0 - wo.z * wo.z).sqrt();
                let sin_i = (1.0 - s.wi.z * s.wi.z).sqrt();
                if s.eta != 1.0 {
                    assert!((sin_o - s.eta * sin_i).abs() < 1e-4, "Snell: {sin_o} vs {} {sin_i}", s.eta);
                }
            }
        }
    }
}

/// Single scattering loses the energy of paths masked after one bounce (or
/// sent to the wrong side), so a rough dielectric's albedo (η² undone) lies
/// below 1, by much at high roughness: we measured 0.89 (α = 1, normal
/// incidence from outside), 0.42 (α = 1 from inside, where most microfacets
/// totally reflect), 0.33 (α = 1, 89°), 0.60 (α = 0.5, 80° inside), and
/// over 0.99 for α = 0.05 short of grazing. The exact value has no closed form;
/// the floor `1 − 0.8·√α` sits below every measurement and far above what a
/// lost transmission lobe would leave (≈ F, under 0.1 from outside).
/// Beckmann, whose tails are shorter, loses less than GGX at the same α.
#[test]
fn furnace_rough_dielectric_loses_only_masked_energy() {
    for d in DISTRIBUTIONS {
        for alpha in ALPHAS {
            for side in [1.0, -1.0] {
                for (j, a) in [0.0, 30.0, 60.0, 80.0, 89.0].iter().enumerate() {
                    let wo = dir_deg(*a) * Vec3::new(1.0, 1.0, side);
                    let (e, se) = albedo(&glass(alpha, d), wo, 100_000, j as u64 + 7, true);
                    let e = e.x;
                    let floor = if alpha <= 0.05 && *a <= 60.0 { 0.99 } else { 1.0 - 0.8 * alpha.sqrt() };
                    // Beckmann's masking is exactly 1 short of 85° at α = 0.05:
                    // every weight is 1 there, up to rounding.
                    assert!(
                        e <= 1.0 + 4.0 * se + 1e-6 && e >= floor,
                        "{d} α={alpha} θo={a} side {side}: {e} ± {se}, floor {floor}"
                    );
                }
            }
        }
    }
}

/// ∫ eval(wo, wi) dwi by quadrature over the hemisphere, independent of `sample`.
pub(super) fn quadrature_albedo(b: &Bsdf, wo: Vec3) -> f64 {
    integrate_sphere(&|wi| f64::from(b.eval(wo, wi).x), 0.0, 1.0, 1e-6)
}

#[test]
fn furnace_perfect_conductor_matches_single_scattering_albedo() {
    for d in DISTRIBUTIONS {
        for a in [0.0, 45.0, 75.0] {
            let wo = dir_deg(a);
            let mut last = f32::INFINITY;
            for (i, alpha) in [0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0].into_iter().enumerate() {
                let b = perfect_mirror(alpha, d);
                let (e, se) = albedo(&b, wo, 100_000, i as u64, false);
                let reference = quadrature_albedo(&b, wo) as f32;
                let e = e.x;
                let at = format!("{d} α={alpha} θo={a}");
                assert!(e <= 1.0 && (e - reference).abs() < 4.0 * se + 2e-3, "{at}: {e} ± {se} vs {reference}");
                assert!(e <= last + 4.0 * se, "albedo must fall with roughness: {at}: {e} after {last}");
                if alpha <= 0.05 && a <= 45.0 {
                    assert!(e > 0.99, "a nearly smooth mirror keeps its energy: {at}: {e}");
                }
                if d == Distribution::Ggx && alpha == 1.0 && a == 0.0 {
                    // GGX at α = 1 has constant D = 1/π and G1(v) = 2 cos/(1 + cos):
                    // at normal incidence E = ½∫₀¹ 2z/(1 + z) dz = 1 − ln 2.
                    let exact = 1.0 - std::f32::consts::LN_2;
                    assert!((e - exact).abs() < 4.0 * se + 1e-3, "α=1 at normal incidence: {e} vs 1 − ln 2");
                }
                last = e;
            }
        }
    }
    // The smooth mirror reflects everything into one delta lobe.
    let s = perfect_mirror(0.0, Distribution::Ggx).sample(dir_deg(30.0), 0.5, Vec2::splat(0.5)).unwrap();
    assert!(s.delta && (s.weight - Color::ONE).abs().max_element() < 1e-5);
}

#[test]
fn furnace_smooth_white_plastic_is_one() {
    // F + (1 − F)(1 − Fdr_ext)/(η²(1 − Fdr_int)) = 1 up to the Fdr fits' accuracy.
    for (j, a) in ANGLES.iter().enumerate() {
        let (e, se) = albedo(&plastic(0.0, Distribution::Ggx, Color::ONE), dir_deg(*a), 100_000, j as u64, false);
        assert!((e.x - 1.0).abs() < 4.0 * se + 5e-3, "θo={a}: {e} ± {se}");
    }
}

/// Random pairs of upper-hemisphere directions.
fn random_pairs(n: usize, seed: u64) -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::for_sample(seed, 2, 0);
    let dir = |rng: &mut Rng| {
        let z = 0.02 + 0.98 * rng.next_f32();
        direction(f64::from(z), f64::from(rng.next_f32()) * TAU64)
    };
    (0..n).map(|_| (dir(&mut rng), dir(&mut rng))).collect()
}

/// Relative closeness, with an absolute floor for values near zero, where a
/// nearly cancelling half vector loses f32 digits.
fn close(a: Color, b: Color, rel: f32) -> bool {
    (a - b).abs().max_element() <= rel * a.abs().max_element().max(b.abs().max_element()) + 1e-6
}

#[test]
fn reciprocity_of_reflection() {
    let mut bsdfs = vec![
        Bsdf::Diffuse(Diffuse { reflectance: Color::new(0.2, 0.5, 0.9) }),
        plastic(0.0, Distribution::Ggx, Color::new(0.7, 0.4, 0.2)),
    ];
    for d in DISTRIBUTIONS {
        for alpha in [0.05, 0.1, 0.5, 1.0] {
            bsdfs.push(plastic(alpha, d, Color::new(0.7, 0.4, 0.2)));
            bsdfs.push(gold(alpha, d));
            bsdfs.push(glass(alpha, d));
        }
        for a in ANISOTROPIC {
            bsdfs.push(gold_anisotropic(a, d));
            bsdfs.push(glass_anisotropic(a, d));
        }
    }
    for b in &bsdfs {
        for (wo, wi) in random_pairs(2000, 5) {
            // f = eval / |cos θi|.
            let f1 = b.eval(wo, wi) / wi.z;
            let f2 = b.eval(wi, wo) / wo.z;
            assert!(close(f1, f2, 2e-3), "{b:?}: f({wo}, {wi}) = {f1} vs {f2}");
        }
    }
}

#[test]
fn generalised_reciprocity_of_rough_transmission() {
    // Radiance BTDFs obey f(wo, wi)/η_o² = f(wi, wo)/η_i² (Veach 1997, §5.2).
    let eta = 1.5f32;
    for (d, alpha) in DISTRIBUTIONS.into_iter().flat_map(|d| [0.1, 0.5, 1.0].map(|a| (d, a))) {
        let b = glass(alpha, d);
        let mut nonzero = 0;
        for (wo, wi) in random_pairs(2000, 6) {
            let wi = wi * Vec3::new(1.0, 1.0, -1.0); // inside, index η
            let f1 = b.eval(wo, wi) / wi.z.abs(); // η_o = 1 outside
            let f2 = b.eval(wi, wo) / wo.z.abs() / (eta * eta);
            nonzero += usize::from(f1.x > 0.0);
            assert!(close(f1, f2, 2e-3), "{d} α={alpha}: {f1} vs {f2} at {wo}, {wi}");
        }
        // Only pairs joined by a refracting microfacet transmit: about 20 %
        // for GGX, 4.5 % for Beckmann at α = 0.1, whose tails are short.
        assert!(nonzero > 50, "transmission must be non-zero for many pairs: {nonzero}");
    }
}

#[test]
fn lambert_closed_form() {
    let r = Color::new(0.25, 0.5, 0.75);
    let b = Bsdf::Diffuse(Diffuse { reflectance: r });
    for (wo, wi) in random_pairs(100, 7) {
        assert!(close(b.eval(wo, wi), r * wi.z / std::f32::consts::PI, 1e-6));
        assert!((b.pdf(wo, wi) - wi.z / std::f32::consts::PI).abs() < 1e-6);
    }
}

#[test]
fn conductor_normal_incidence_fresnel() {
    for name in METALS {
        let (eta, k) = metal(name).unwrap();
        let f = fresnel_conductor(1.0, eta, k);
        let expected =
            ((eta - Color::ONE) * (eta - Color::ONE) + k * k) / ((eta + Color::ONE) * (eta + Color::ONE) + k * k);
        assert!(close(f, expected, 1e-5), "{name}: {f} vs {expected}");
        // A metal reflects more at grazing incidence and everything at 90°.
        assert!((fresnel_conductor(0.0, eta, k) - Color::ONE).abs().max_element() < 1e-5);
    }
    assert!(metal("Unobtainium").is_none());
    // With k = 0 the conductor formula is the dielectric one.
    for c in [0.1, 0.5, 0.9] {
        let f = fresnel_conductor(c, Color::splat(1.5), Color::ZERO).x;
        assert!((f - fresnel_dielectric(c, 1.0, 1.5)).abs() < 1e-5, "{f}");
    }
}

#[test]
fn dielectric_fresnel_closed_forms() {
    let (f, cos_t, eta_it, eta_ti) = fresnel(1.0, 1.5);
    assert!((f - 0.04).abs() < 1e-6 && (cos_t + 1.0).abs() < 1e-6 && eta_it == 1.5 && eta_ti == 1.0 / 1.5);
    let (f, cos_t, eta_it, _) = fresnel(-1.0, 1.5);
    assert!((f - 0.04).abs() < 1e-6 && (cos_t - 1.0).abs() < 1e-6 && eta_it == 1.0 / 1.5);
    // Beyond the critical angle inside glass everything reflects.
    let (f, cos_t, ..) = fresnel(-0.5, 1.5);
    assert!(f == 1.0 && cos_t == 0.0);
}

#[test]
fn one_sided_bsdfs_are_black_from_behind() {
    let b = Distribution::Beckmann;
    let bsdfs = [
        Bsdf::Diffuse(Diffuse::default()),
        gold(0.3, b),
        gold(0.0, b),
        plastic(0.0, b, Color::ONE),
        plastic(0.4, b, Color::ONE),
        plastic(0.4, Distribution::Ggx, Color::ONE),
    ];
    let below = dir_deg(30.0) * Vec3::new(1.0, 1.0, -1.0);
    let above = dir_deg(50.0);
    for b in &bsdfs {
        assert!(!b.has_transmission());
        assert_eq!(b.eval(below, above), Color::ZERO);
        assert_eq!(b.eval(above, below), Color::ZERO);
        assert_eq!(b.pdf(below, above), 0.0);
        assert_eq!(b.pdf(above, below), 0.0);
        assert!(b.sample(below, 0.3, Vec2::splat(0.4)).is_none());
    }
    assert!(gold(0.0, b).is_delta() && glass(0.0, b).is_delta() && !gold(0.1, b).is_delta());
    assert!(!plastic(0.0, b, Color::ONE).is_delta() && !plastic(0.1, b, Color::ONE).is_delta());
    assert!(glass(0.3, b).has_transmission());
}

#[test]
fn diffuse_fresnel_fit_matches_quadrature() {
    // Fdr(η) = 2 ∫ F(cos θ) cos θ sin θ dθ = 2 ∫ F(μ) μ dμ.
    for eta in [1.0 / 1.8, 1.0 / 1.49, 1.0 / 1.2, 1.2, 1.49, 1.8] {
        let mut f = |mu: f64| f64::from(fresnel_dielectric(mu as f32, 1.0, eta)) * mu;
        let exact = 2.0 * simpson(&mut f, 0.0, 1.0, 1e-9, 30);
        let fit = f64::from(fresnel_diffuse_reflectance(eta));
        assert!((fit - exact).abs() < 0.006 * exact.max(0.05), "η={eta}: fit {fit} vs {exact}");
    }
}

#[test]
fn incomplete_gamma_closed_forms() {
    for x in [0.1, 1.0, 3.0, 10.0, 40.0] {
        // Q(1, x) = e^−x; Q(n, x) = e^−x Σ_{k<n} x^k/k!.
        assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-12);
        let q3 = (-x).exp() * (1.0 + x + x * x / 2.0);
        assert!((gamma_q(3.0, x) - q3).abs() < 1e-12 * q3.max(1.0), "{x}");
    }
    // Q(1/2, x) = erfc(√x); erfc(1) = 0.157299207050285.
    assert!((gamma_q(0.5, 1.0) - 0.157_299_207_050_285).abs() < 1e-10);
    // χ² with 100 dof: the median is ≈ 99.334.
    assert!((gamma_q(50.0, 99.334 / 2.0) - 0.5).abs() < 1e-3);
}

#[test]
fn frame_round_trip() {
    for (n, v) in random_pairs(100, 8) {
        let n = n * if v.x > 0.0 { -1.0 } else { 1.0 };
        let f = Frame::from_normal(n);
        assert!((f.to_local(n) - Vec3::Z).length() < 1e-5);
        assert!((f.to_world(f.to_local(v)) - v).length() < 1e-5);
        assert!(f.s.dot(f.t).abs() < 1e-5 && f.s.dot(f.n).abs() < 1e-5);
    }
}

#[test]
fn sampled_directions_stay_unit_in_world_space() {
    // The path tracer does not renormalise a sampled direction after the
    // frame takes it to world space.
    let mut worst = 0.0f32;
    for (i, (n, v)) in random_pairs(2000, 9).into_iter().enumerate() {
        let f = Frame::from_normal(if i % 3 == 0 { -n } else { n });
        let u = Vec2::new(v.x.abs().fract(), v.y.abs().fract());
        let local = if i % 2 == 0 { sample_cosine_hemisphere(u) } else { v };
        worst = worst.max((f.to_world(local).length() - 1.0).abs());
    }
    assert!(worst < 1e-6, "a world direction is {worst:e} from unit length");
}
