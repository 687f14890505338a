//! Tests of the glTF material extensions in [`MetallicRoughness`]
//! (`KHR_materials_specular`, `_sheen`, `_clearcoat`): the value against the
//! extensions' formulas written out apart in f64, closed forms, the sheen's
//! albedo table against quadrature, χ² of the extended sampler, and energy
//! bounds under a white furnace.

use super::chi2::{direction, integrate_sphere};
use super::sheen;
use super::tests::{albedo, dir_deg};
use super::*;
use crate::sampler::Rng;
use std::f64::consts::{PI, TAU};

const SAMPLES: usize = 400_000;

fn red() -> Color {
    Color::new(0.8, 0.35, 0.1)
}

fn bsdf_of(b: MetallicRoughness) -> Bsdf<'static> {
    Bsdf::MetallicRoughness(b)
}

fn mr(base_color: Color, metallic: f32, roughness: f32) -> MetallicRoughness {
    MetallicRoughness { base_color, metallic, roughness, ..Default::default() }
}

/// GGX `D·V` in f64 in the frame of `n` (Appendix B's square-root `V`).
fn ggx_dv(alpha: f64, n: glam::DVec3, v: glam::DVec3, l: glam::DVec3) -> f64 {
    let h = (v + l).normalize();
    let (nl, nv, nh) = (n.dot(l), n.dot(v), n.dot(h));
    if nl <= 0.0 || nv <= 0.0 || v.dot(h) <= 0.0 || l.dot(h) <= 0.0 {
        return 0.0;
    }
    let a2 = (alpha * alpha).max(1e-16);
    let d = a2 / (PI * (nh * nh * (a2 - 1.0) + 1.0).powi(2));
    d * 0.5 / (nl * (a2 + (1.0 - a2) * nv * nv).sqrt() + nv * (a2 + (1.0 - a2) * nl * nl).sqrt())
}

/// The sheen extension's `Λ` as it prints it, in f64.
fn sheen_lambda(cos: f64, a: f64) -> f64 {
    let l = |x: f64| {
        let t = (1.0 - a) * (1.0 - a);
        let m = |p: f64, q: f64| p * (1.0 - t) + q * t;
        m(21.5473, 25.3245) / (1.0 + m(3.82987, 3.32435) * x.powf(m(0.19823, 0.16801)))
            + m(-1.97760, -1.27393) * x
            + m(-4.32054, -4.85967)
    };
    if cos.abs() < 0.5 { l(cos.abs()).exp() } else { (2.0 * l(0.5) - l(1.0 - cos.abs())).exp() }
}

/// The extended model for `wi` above the surface, from the extensions'
/// formulas: specular's `fresnel_mix`, sheen's albedo scaling (its `E` read
/// from the table under test elsewhere), clearcoat's `fresnel_coat`.
fn reference(b: &MetallicRoughness, wo: Vec3, wi: Vec3) -> [f64; 3] {
    let (v, l) = (wo.as_dvec3(), wi.as_dvec3());
    let n = glam::DVec3::Z;
    let h = (v + l).normalize();
    let (nl, nv, vh) = (l.z, v.z, v.dot(h));
    let r = f64::from(b.roughness);
    let dv = ggx_dv((r * r).max(1e-4), n, v, l);
    let w = f64::from(b.specular);
    let sc = b.specular_color.as_dvec3().to_array();
    let f = sc.map(|s| {
        let f0 = (0.04 * s).min(1.0);
        f0 + (1.0 - f0) * (1.0 - vh).powi(5)
    });
    let fmax = f.iter().copied().fold(0.0, f64::max);
    let m = f64::from(b.metallic);
    let base = b.base_color.as_dvec3().to_array();
    let sheen = b.sheen_color.as_dvec3().to_array();
    let smax = sheen.iter().copied().fold(0.0, f64::max);
    let a_s = (f64::from(b.sheen_roughness).powi(2)).max(1e-3);
    let nh = h.z;
    let d_s = (2.0 + 1.0 / a_s) * (1.0 - nh * nh).powf(0.5 / a_s) / (2.0 * PI);
    let v_s = 1.0 / ((1.0 + sheen_lambda(nv, a_s) + sheen_lambda(nl, a_s)) * 4.0 * nv * nl);
    let e = |mu: f32| f64::from(sheen::albedo(mu, b.sheen_roughness));
    let scaling = (1.0 - smax * e(wo.z)).min(1.0 - smax * e(wi.z));
    let nc = b.clearcoat_normal.as_dvec3();
    let fc = 0.04 + 0.96 * (1.0 - v.dot(nc).abs()).powi(5);
    let rc = f64::from(b.clearcoat_roughness);
    let coat = ggx_dv((rc * rc).max(1e-4), nc, v, l);
    let cc = f64::from(b.clearcoat);
    [0, 1, 2].map(|k| {
        let dielectric = (1.0 - w * fmax) * base[k] / PI + w * f[k] * dv;
        let metal = dv * (base[k] + (1.0 - base[k]) * (1.0 - vh).powi(5));
        let material = dielectric * (1.0 - m) + metal * m;
        let sheened = sheen[k] * d_s * v_s + material * scaling;
        (sheened * (1.0 - cc * fc) + cc * fc * coat) * nl
    })
}

fn extended() -> Vec<(&'static str, MetallicRoughness)> {
    let tilted = Vec3::new(0.3, -0.2, 0.93).normalize();
    vec![
        (
            "specular 0.4, tinted",
            MetallicRoughness { specular: 0.4, specular_color: Color::new(1.5, 0.5, 0.2), ..mr(red(), 0.2, 0.5) },
        ),
        (
            "specular colour past 1/f0",
            MetallicRoughness { specular_color: Color::new(30.0, 1.0, 0.0), ..mr(red(), 0.0, 0.3) },
        ),
        (
            "sheen",
            MetallicRoughness { sheen_color: Color::new(0.9, 0.5, 0.3), sheen_roughness: 0.4, ..mr(red(), 0.0, 0.8) },
        ),
        (
            "sheen, smooth fibres",
            MetallicRoughness { sheen_color: Color::ONE, sheen_roughness: 0.1, ..mr(red(), 0.3, 0.6) },
        ),
        ("clearcoat", MetallicRoughness { clearcoat: 0.8, clearcoat_roughness: 0.3, ..mr(red(), 0.5, 0.7) }),
        (
            "clearcoat, tilted normal",
            MetallicRoughness {
                clearcoat: 1.0,
                clearcoat_roughness: 0.2,
                clearcoat_normal: tilted,
                ..mr(red(), 0.0, 0.9)
            },
        ),
        (
            "all three",
            MetallicRoughness {
                specular: 0.7,
                specular_color: Color::new(0.5, 1.0, 2.0),
                sheen_color: Color::new(0.2, 0.6, 0.9),
                sheen_roughness: 0.7,
                clearcoat: 0.6,
                clearcoat_roughness: 0.5,
                ..mr(red(), 0.3, 0.4)
            },
        ),
    ]
}

#[test]
fn value_is_the_extensions_formulas() {
    let mut rng = Rng::for_sample(11, 0, 0);
    let mut dir = || direction(0.05 + 0.95 * f64::from(rng.next_f32()), f64::from(rng.next_f32()) * TAU);
    for (name, b) in extended() {
        for _ in 0..400 {
            let (wo, wi) = (dir(), dir());
            let got = b.eval(wo, wi);
            let want = reference(&b, wo, wi);
            for (g, w) in got.to_array().iter().zip(want) {
                assert!((f64::from(*g) - w).abs() <= 2e-4 * w.abs() + 2e-6, "{name} at {wo}, {wi}: {got} vs {want:?}");
            }
        }
    }
}

#[test]
fn specular_and_sheen_stay_reciprocal() {
    // The coat's Fresnel of n·v is not reciprocal by the extension's own
    // choice; specular's fresnel_mix and sheen's min() scaling are.
    let mut rng = Rng::for_sample(12, 0, 0);
    let mut dir = || direction(0.05 + 0.95 * f64::from(rng.next_f32()), f64::from(rng.next_f32()) * TAU);
    for (name, b) in extended().into_iter().filter(|(_, b)| b.clearcoat == 0.0) {
        for _ in 0..300 {
            let (wo, wi) = (dir(), dir());
            let (f1, f2) = (b.eval(wo, wi) / wi.z, b.eval(wi, wo) / wo.z);
            assert!((f1 - f2).abs().max_element() <= 1e-4 * f1.max_element() + 1e-6, "{name}: {f1} vs {f2}");
        }
    }
}

/// The albedo `∫ f·cos dωi` over the upper hemisphere by quadrature of `eval`.
fn albedo_quadrature(b: &MetallicRoughness, wo: Vec3) -> [f64; 3] {
    [0, 1, 2].map(|c| integrate_sphere(&|wi| f64::from(b.eval(wo, wi)[c]), 0.0, 1.0, 1e-7))
}

#[test]
fn specular_zero_leaves_the_diffuse_base_and_the_metal() {
    // fresnel_mix with weight 0 is the diffuse base alone: a white Lambertian
    // reflects exactly 1 from every angle, and the metal is untouched.
    for a in [0.0f32, 40.0, 80.0] {
        let wo = dir_deg(a);
        let white = MetallicRoughness { specular: 0.0, ..mr(Color::ONE, 0.0, 0.5) };
        let e = albedo_quadrature(&white, wo)[0];
        assert!((e - 1.0).abs() < 1e-4, "θo={a}: {e}");
        let metal = mr(red(), 1.0, 0.5);
        let unweighted = MetallicRoughness { specular: 0.0, specular_color: Color::ZERO, ..metal.clone() };
        for wi in [dir_deg(10.0), dir_deg(55.0), Vec3::new(0.3, 0.4, 0.866)] {
            assert_eq!(metal.eval(wo, wi), unweighted.eval(wo, wi));
        }
    }
    // specularColor scales f0: a smooth black dielectric seen head-on
    // reflects min(0.04·color, 1)·specular.
    let b =
        MetallicRoughness { specular: 0.5, specular_color: Color::new(2.0, 1.0, 0.0), ..mr(Color::ZERO, 0.0, 0.02) };
    let (e, se) = albedo(&Bsdf::MetallicRoughness(b), Vec3::Z, 100_000, 21, false);
    let want = Color::new(0.04, 0.02, 0.0);
    assert!((e - want).abs().max_element() < 5e-4 + 4.0 * se, "{e} ± {se} vs {want}");
}

#[test]
fn clearcoat_head_on_adds_four_percent_of_its_weight() {
    // A smooth coat seen along the normal: Fc = 0.04, its GGX lobe reflects
    // all it receives, so over a black base the albedo is 0.04·clearcoat;
    // over a white Lambertian base (specular 0, albedo 1) the base loses
    // exactly what the coat reflects: 1 in all.
    for cc in [0.3f32, 1.0] {
        let black = MetallicRoughness { clearcoat: cc, specular: 0.0, ..mr(Color::ZERO, 0.0, 0.5) };
        let (e, se) = albedo(&Bsdf::MetallicRoughness(black), Vec3::Z, 100_000, 22, false);
        assert!((e.x - 0.04 * cc).abs() < 2e-4 + 4.0 * se, "cc={cc}: {e} ± {se}");
        let white = MetallicRoughness { clearcoat: cc, specular: 0.0, ..mr(Color::ONE, 0.0, 0.5) };
        let (e, se) = albedo(&Bsdf::MetallicRoughness(white), Vec3::Z, 200_000, 23, false);
        assert!((e.x - 1.0).abs() < 1e-3 + 4.0 * se, "cc={cc}: {e} ± {se}");
    }
}

#[test]
fn sheen_albedo_table_is_the_lobes_own_albedo() {
    // Each table node is E(μ, r) by the midpoint rule; check that rule and
    // the bilinear reads between nodes against adaptive quadrature of the lobe.
    let mut worst = 0.0f64;
    for r in [0.05f32, 0.3, 0.5, 0.77, 1.0] {
        let a = sheen::alpha(r);
        for mu in [0.02f32, 0.2, 0.5, 0.81, 1.0] {
            let wo = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            let exact = integrate_sphere(&|wi| f64::from(sheen::brdf(a, wo, wi) * wi.z), 0.0, 1.0, 1e-8);
            let rule = f64::from(sheen::albedo_exact(mu, r));
            let table = f64::from(sheen::albedo(mu, r));
            assert!(exact >= 0.0, "r={r} μ={mu}: {exact}");
            if exact <= 1.0 {
                assert!((rule - exact).abs() < 2e-3, "r={r} μ={mu}: rule {rule} vs {exact}");
                assert!((table - exact).abs() < 1e-2, "r={r} μ={mu}: table {table} vs {exact}");
                worst = worst.max((table - exact).abs());
            } else {
                // The Charlie lobe with this visibility reflects more than it
                // receives at grazing angles below roughness ~0.2 (here
                // E(0.02, 0.05) ≈ 2.34); the table clamps E to 1, so the
                // scaling of the layers below never turns negative.
                assert!(r <= 0.2 && mu <= 0.05 && rule > 1.0, "r={r} μ={mu}: {exact}, rule {rule}");
                assert!(table > 0.5 && table <= 1.0, "r={r} μ={mu}: table {table}");
            }
        }
    }
    eprintln!("sheen albedo table: worst error {worst:.2e}");
}

#[test]
fn sheen_over_black_reflects_its_colour_times_its_albedo_and_conserves_energy_over_white() {
    for r in [0.2f32, 0.6, 1.0] {
        for a in [0.0f32, 50.0, 80.0] {
            let wo = dir_deg(a);
            // Black base, no specular: only the sheen, whose albedo is E.
            let colour = Color::new(0.9, 0.5, 0.2);
            let b = MetallicRoughness {
                sheen_color: colour,
                sheen_roughness: r,
                specular: 0.0,
                ..mr(Color::ZERO, 0.0, 0.5)
            };
            let got = albedo_quadrature(&b, wo);
            let e = f64::from(sheen::albedo(wo.z, r));
            for k in 0..3 {
                let want = f64::from(colour[k]) * e;
                assert!((got[k] - want).abs() < 2e-3, "r={r} θo={a}: {got:?} vs {want}");
            }
            // White sheen over a white Lambertian: the albedo scaling keeps
            // the sum at most 1 (Charlie visibility, as the extension says).
            let w = MetallicRoughness {
                sheen_color: Color::ONE,
                sheen_roughness: r,
                specular: 0.0,
                ..mr(Color::ONE, 0.0, 0.5)
            };
            let total = albedo_quadrature(&w, wo)[0];
            eprintln!("sheen furnace r={r} θo={a}: white over white {total:.4}, E = {e:.4}");
            assert!(total <= 1.0 + 2e-3 && total > 0.5, "r={r} θo={a}: {total}");
            // And the sampler's estimate is the quadrature's.
            let (mc, se) = albedo(&Bsdf::MetallicRoughness(w), wo, 100_000, 30 + a as u64, false);
            assert!((f64::from(mc.x) - total).abs() < 4.0 * f64::from(se) + 2e-3, "{mc} ± {se} vs {total}");
        }
    }
}

#[test]
fn white_furnace_with_a_rough_coat_stays_bounded() {
    // fresnel_coat conserves energy when the base does: a white Lambertian
    // (specular 0) under a coat reflects 1 − cc·Fc + cc·Fc·E_coat ≤ 1.
    for rc in [0.0f32, 0.4, 1.0] {
        for a in [0.0f32, 45.0, 75.0] {
            let wo = dir_deg(a);
            let b = MetallicRoughness {
                clearcoat: 1.0,
                clearcoat_roughness: rc,
                specular: 0.0,
                ..mr(Color::ONE, 0.0, 0.5)
            };
            let (e, se) = albedo(&Bsdf::MetallicRoughness(b.clone()), wo, 200_000, 40 + a as u64, false);
            assert!(e.x <= 1.0 + 4.0 * se + 1e-3, "rc={rc} θo={a}: {e} ± {se}");
            // The coat's lobe is a white metal's (F = 1) of its roughness:
            // the albedo is 1 − w + w·E_metal with w = cc·Fc(n·wo).
            let (metal, se_m) = albedo(&bsdf_of(mr(Color::ONE, 1.0, rc)), wo, 200_000, 50 + a as u64, false);
            let w = 0.04 + 0.96 * (1.0 - wo.z).powi(5);
            let want = 1.0 - w + w * metal.x;
            assert!((e.x - want).abs() < 4.0 * (se + w * se_m) + 1e-3, "rc={rc} θo={a}: {e} ± {se} vs {want}");
            eprintln!("coat furnace rc={rc} θo={a}: {:.4} (1 − w + w·E_metal = {want:.4})", e.x);
        }
    }
}

#[test]
fn chi2_extended_sampling_matches_pdf() {
    let mut cases = Vec::new();
    for (name, b) in extended() {
        for a in [0.0f32, 40.0, 80.0] {
            cases.push((format!("{name} θo={a}"), Bsdf::MetallicRoughness(b.clone()), dir_deg(a)));
        }
    }
    // A coat over a black, specular-free base: the coat is the only lobe.
    let coat_only =
        MetallicRoughness { clearcoat: 1.0, clearcoat_roughness: 0.4, specular: 0.0, ..mr(Color::ZERO, 0.0, 0.5) };
    cases.push(("coat alone".into(), Bsdf::MetallicRoughness(coat_only), dir_deg(30.0)));
    // With the thin wall's transmission below the surface.
    let wall =
        MetallicRoughness { transmission: 0.7, clearcoat: 0.5, sheen_color: Color::splat(0.5), ..mr(red(), 0.0, 0.4) };
    cases.push(("thin wall, coat, sheen".into(), Bsdf::MetallicRoughness(wall), dir_deg(35.0)));
    super::chi2::assert_cases("extended metallic-roughness sampler", &cases, SAMPLES, 2400);
}
