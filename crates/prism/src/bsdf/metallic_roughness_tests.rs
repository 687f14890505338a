//! Tests of glTF's metallic-roughness BRDF ([`MetallicRoughness`]): its
//! value against Appendix B's formulas written out apart, χ² of its sampler,
//! reciprocity, and white furnaces.

use super::chi2::{direction, integrate_sphere};
use super::tests::{albedo, dir_deg};
use super::*;
use crate::sampler::Rng;
use std::f64::consts::{PI, TAU};

const SAMPLES: usize = 400_000;

fn red() -> Color {
    Color::new(0.8, 0.35, 0.1)
}

fn bsdf(base_color: Color, metallic: f32, roughness: f32) -> Bsdf<'static> {
    Bsdf::MetallicRoughness(MetallicRoughness { base_color, metallic, roughness, ..Default::default() })
}

fn thin_glass(base_color: Color, metallic: f32, roughness: f32, transmission: f32) -> Bsdf<'static> {
    Bsdf::MetallicRoughness(MetallicRoughness {
        base_color,
        metallic,
        roughness,
        transmission,
        ior: 1.5,
        ..Default::default()
    })
}

/// Appendix B in f64, from its own formulas: `V` in the square-root form the
/// specification prints, `mix(dielectric_brdf, metal_brdf, metallic)` with
/// each BRDF as its section B.3.5 writes it out. (Its "implementation notes"
/// fold the two Fresnel terms into one of `f0 = lerp(0.04, base, metallic)`,
/// which weights the diffuse base by `1 − F` of that mixed `f0`: the same
/// for metallic 0 and 1, not in between; Prism follows the normative mix.)
fn appendix_b(base: Color, metallic: f64, roughness: f64, wo: Vec3, wi: Vec3) -> [f64; 3] {
    let (v, l) = (wo.as_dvec3(), wi.as_dvec3());
    let h = (v + l).normalize();
    let a2 = (roughness * roughness).powi(2).max(1e-16);
    let (nl, nv, nh, vh) = (l.z, v.z, h.z, v.dot(h));
    let d = a2 / (PI * (nh * nh * (a2 - 1.0) + 1.0).powi(2));
    let vis = 0.5 / (nl * (a2 + (1.0 - a2) * nv * nv).sqrt() + nv * (a2 + (1.0 - a2) * nl * nl).sqrt());
    let base = base.as_dvec3().to_array();
    let schlick = |f0: f64| f0 + (1.0 - f0) * (1.0 - vh.abs()).powi(5);
    base.map(|c| {
        let metal = d * vis * schlick(c);
        let dielectric = (1.0 - schlick(0.04)) * c / PI + schlick(0.04) * d * vis;
        (dielectric * (1.0 - metallic) + metal * metallic) * nl
    })
}

#[test]
fn value_is_appendix_b() {
    let mut rng = Rng::for_sample(7, 0, 0);
    let mut dir = || direction(0.05 + 0.95 * f64::from(rng.next_f32()), f64::from(rng.next_f32()) * TAU);
    for (metallic, roughness) in [(0.0, 0.5), (1.0, 0.3), (0.4, 0.8), (0.7, 1.0), (0.2, 0.1)] {
        let b = bsdf(red(), metallic, roughness);
        for _ in 0..500 {
            let (wo, wi) = (dir(), dir());
            let got = b.eval(wo, wi);
            let want = appendix_b(red(), f64::from(metallic), f64::from(roughness), wo, wi);
            for (g, w) in got.to_array().iter().zip(want) {
                assert!(
                    (f64::from(*g) - w).abs() <= 1e-4 * w.abs() + 1e-6,
                    "m={metallic} r={roughness} at {wo}, {wi}: {got} vs {want:?}"
                );
            }
            // Reciprocal: f(wo, wi) = f(wi, wo).
            let (f1, f2) = (got / wi.z, b.eval(wi, wo) / wo.z);
            assert!((f1 - f2).abs().max_element() <= 1e-4 * f1.max_element() + 1e-6, "{f1} vs {f2}");
        }
        // Nothing below the surface, from either side.
        assert_eq!(b.eval(Vec3::Z, -Vec3::Z), Color::ZERO);
        assert_eq!(b.eval(-Vec3::Z, Vec3::Z), Color::ZERO);
    }
}

#[test]
fn thin_wall_transmission_is_the_mirrored_specular_lobe() {
    // KHR_materials_transmission without a volume: below the surface,
    // (1 − metallic)·transmission·base·(1 − F)·D·V of the direction mirrored
    // to the front, and the diffuse base weighted by 1 − transmission.
    let mut rng = Rng::for_sample(9, 0, 0);
    let mut dir = || direction(0.05 + 0.95 * f64::from(rng.next_f32()), f64::from(rng.next_f32()) * TAU);
    let (metallic, roughness, t) = (0.3f32, 0.5f32, 0.6f32);
    let glass = thin_glass(red(), metallic, roughness, t);
    for _ in 0..500 {
        let (wo, up) = (dir(), dir());
        let down = Vec3::new(up.x, up.y, -up.z);
        // The transmission: the metal-free, diffuse-free Appendix B value of the
        // mirrored direction (black base, so only its specular layer) is
        // F·D·V·cos; the thin wall has (1 − F)·D·V·cos instead.
        let layer = appendix_b(Color::ZERO, 0.0, f64::from(roughness), wo, up)[0];
        let h = (wo + up).normalize();
        let f = 0.04 + 0.96 * (1.0 - f64::from(wo.dot(h))).powi(5);
        let got = glass.eval(wo, down);
        for (c, g) in red().to_array().iter().zip(got.to_array()) {
            let want = layer / f * (1.0 - f) * f64::from(*c * t * (1.0 - metallic));
            assert!((f64::from(g) - want).abs() <= 1e-4 * want + 1e-6, "{wo} → {down}: {got} vs {want}");
        }
        // Above, the diffuse base shrinks by 1 − transmission.
        let opaque = appendix_b(red(), f64::from(metallic), f64::from(roughness), wo, up);
        let got = glass.eval(wo, up);
        for k in 0..3 {
            let diffuse = (1.0 - f) * f64::from(red()[k]) / PI * f64::from(1.0 - metallic) * f64::from(up.z);
            let want = opaque[k] - f64::from(t) * diffuse;
            assert!((f64::from(got[k]) - want).abs() <= 1e-4 * want + 1e-6, "{wo} → {up}: {got} vs {want}");
        }
    }
    assert!(glass.has_transmission() && !bsdf(red(), 0.3, 0.5).has_transmission());
}

#[test]
fn ior_sets_the_dielectric_reflectance() {
    // KHR_materials_ior: f0 = ((1 − ior)/(1 + ior))², 0.04 at 1.5.
    let b = MetallicRoughness { metallic: 0.0, ..MetallicRoughness::default() };
    assert!((b.f0_dielectric() - 0.04).abs() < 1e-7);
    let glass = MetallicRoughness { ior: 2.0, ..b };
    assert!((glass.f0_dielectric() - 1.0 / 9.0).abs() < 1e-7);
}

#[test]
fn chi2_metallic_roughness_sampling_matches_pdf() {
    let mut cases = Vec::new();
    for (metallic, roughness) in [(0.0, 0.3), (0.0, 1.0), (1.0, 0.2), (1.0, 0.7), (0.5, 0.5), (0.3, 0.15)] {
        for a in [0.0, 30.0, 60.0, 85.0] {
            cases.push((format!("m={metallic} r={roughness} θo={a}"), bsdf(red(), metallic, roughness), dir_deg(a)));
        }
    }
    // Black base: the diffuse lobe carries nothing and is never chosen.
    cases.push(("black dielectric".into(), bsdf(Color::ZERO, 0.0, 0.4), dir_deg(40.0)));
    // KHR_materials_transmission's thin wall: directions below the surface too.
    for (metallic, roughness, t) in [(0.0, 0.3, 1.0), (0.2, 0.6, 0.5), (0.0, 1.0, 0.8)] {
        for a in [0.0, 45.0, 80.0] {
            let name = format!("m={metallic} r={roughness} transmission={t} θo={a}");
            cases.push((name, thin_glass(red(), metallic, roughness, t), dir_deg(a)));
        }
    }
    super::chi2::assert_cases("metallic-roughness sampler", &cases, SAMPLES, 1400);
}

/// The albedo `∫ f·cos dωi` by quadrature of `eval`, independent of the sampler.
fn albedo_quadrature(b: &Bsdf, wo: Vec3) -> [f64; 3] {
    [0, 1, 2].map(|c| integrate_sphere(&|wi| f64::from(b.eval(wo, wi)[c]), 0.0, 1.0, 1e-7))
}

#[test]
fn white_furnace_of_appendix_b() {
    // Under uniform white light the reflected radiance is the albedo. Each is
    // measured twice, by sampling (the path tracer's estimate) and by
    // quadrature of the BRDF, which must agree.
    let angles = [0.0f32, 45.0, 75.0];
    let mut report = Vec::new();
    let mut dielectric_head_on = Vec::new();
    for roughness in [0.3f32, 0.6, 1.0] {
        for (j, a) in angles.into_iter().enumerate() {
            let wo = dir_deg(a);
            let mut albedos = [0.0; 2];
            for (k, (name, metallic)) in [("metal", 1.0), ("dielectric", 0.0)].into_iter().enumerate() {
                let b = bsdf(Color::ONE, metallic, roughness);
                let (mc, se) = albedo(&b, wo, 200_000, 40 + j as u64, false);
                let q = albedo_quadrature(&b, wo)[0];
                let tol = 4.0 * f64::from(se) + 2e-4;
                assert!((f64::from(mc.x) - q).abs() <= tol, "{name} r={roughness} θo={a}: {mc} ± {se} vs {q}");
                report.push(format!("{name} r={roughness} θo={a}: {q:.4}"));
                albedos[k] = q;
            }
            let [metal, dielectric] = albedos;
            // A white metal (F = 1) reflects GGX's single scattering: at most 1.
            assert!(metal <= 1.0 + 1e-4, "r={roughness} θo={a}: {metal}");
            // The white dielectric's diffuse base fills most of what the
            // specular layer's single scattering loses.
            assert!(dielectric > metal, "r={roughness} θo={a}: {dielectric} vs {metal}");
            if a == 0.0 {
                dielectric_head_on.push(dielectric);
                // Head-on it creates no energy.
                assert!(dielectric <= 1.0 + 1e-4, "r={roughness}: {dielectric}");
                if roughness == 1.0 {
                    // α = 1, wo = n: D = 1/π, G₂ = 2μ/(1 + μ), E = ∫₀¹ μ/(1 + μ) dμ = 1 − ln 2.
                    let exact = 1.0 - std::f64::consts::LN_2;
                    assert!((metal - exact).abs() < 1e-4, "{metal} vs 1 − ln 2 = {exact}");
                }
            }
            // A white thin wall that transmits all its base (R + T) scatters
            // exactly the metal's single scattering: each microfacet normal
            // splits its mirror direction into F reflected and 1 − F passed.
            let wall = albedo_quadrature(&thin_glass(Color::ONE, 0.0, roughness, 1.0), wo)[0];
            let below = [0, 1, 2].map(|c| {
                integrate_sphere(
                    &|wi| f64::from(thin_glass(Color::ONE, 0.0, roughness, 1.0).eval(wo, wi)[c]),
                    -1.0,
                    0.0,
                    1e-7,
                )
            })[0];
            assert!((wall + below - metal).abs() < 2e-3, "r={roughness} θo={a}: {wall} + {below} vs {metal}");
            report.push(format!("thin wall r={roughness} θo={a}: R {wall:.4} + T {below:.4}"));
            if a == 75.0 && roughness == 0.3 {
                // What the specification warns of: fresnel_mix weights the base
                // by 1 − F of each half vector, and at grazing angles a smooth
                // white dielectric reflects more than it receives.
                assert!(dielectric > 1.0, "{dielectric}");
            }
        }
    }
    // The rougher, the more GGX's single scattering loses.
    assert!(dielectric_head_on.windows(2).all(|w| w[1] < w[0]), "{dielectric_head_on:?}");
    eprintln!("white furnace (albedo):\n  {}", report.join("\n  "));
}

#[test]
fn smooth_metal_at_normal_incidence_reflects_its_base_colour() {
    // Seen head-on, Schlick's F = f0 = the base colour and a smooth GGX lobe
    // reflects all of it.
    for roughness in [0.0f32, 0.05] {
        let (e, se) = albedo(&bsdf(red(), 1.0, roughness), Vec3::Z, 100_000, 3, false);
        assert!((e - red()).abs().max_element() < 0.01 + 4.0 * se, "r={roughness}: {e} ± {se} vs {}", red());
    }
}

#[test]
fn black_metal_and_rough_dielectric_reflect_what_appendix_b_says() {
    // A black metal reflects only Schlick's grazing term; a smooth dielectric
    // seen head-on reflects its f0 = 0.04 plus the diffuse base.
    let (e, _) = albedo(&bsdf(Color::ZERO, 1.0, 0.3), Vec3::Z, 100_000, 5, false);
    assert!(e.max_element() < 0.01, "{e}");
    let (dark, _) = albedo(&bsdf(Color::ZERO, 0.0, 0.05), Vec3::Z, 100_000, 6, false);
    assert!((dark.x - 0.04).abs() < 0.002, "{dark}");
}
