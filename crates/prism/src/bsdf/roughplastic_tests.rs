//! Mitsuba's `roughplastic`: its precomputed coat tables against brute-force
//! integrals of the rough dielectric BSDF, its limit at small roughness, and
//! its terms.

use super::chi2::integrate_sphere;
use super::roughplastic::{gauss_legendre, table_cosine};
use super::tests::{DISTRIBUTIONS, albedo, beckmann_smith, coat, dir_deg, plastic, quadrature_albedo};
use super::*;
use crate::optics::fresnel_dielectric;
use rayon::prelude::*;

const ETA: f32 = 1.49;

#[test]
fn gauss_legendre_integrates_polynomials_exactly() {
    for n in [1, 2, 3, 7, 32, 128] {
        let (x, w) = gauss_legendre(n);
        assert!(x.windows(2).all(|p| p[0] < p[1]), "n={n}: nodes not ascending");
        for k in 0..2 * n {
            let sum: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
            let exact = if k % 2 == 0 { 2.0 / (k as f64 + 1.0) } else { 0.0 };
            assert!((sum - exact).abs() < 1e-12, "n={n}: ∫x^{k} = {sum} vs {exact}");
        }
    }
}

/// The rough interface of the coat as a BSDF of its own.
fn interface(d: Distribution, alpha: f32, eta: f32) -> Bsdf<'static> {
    Bsdf::Dielectric(Dielectric { eta, alpha, distribution: d, ..Dielectric::default() })
}

/// `T(μ)` is the energy the rough interface transmits from outside at
/// cosine μ: η² (undoing the radiance scaling) times the integral of its
/// BTDF over the lower hemisphere, by adaptive quadrature over directions,
/// which shares nothing with the table's quadrature over visible-normal
/// samples but the BSDF's formulas. For Beckmann the table integrates over
/// the exact visible normals, the BTDF has the fitted masking towards `wo`
/// too: the integral is the table's times `G1_fit(wo)/G1_exact(wo)`.
#[test]
fn coat_transmittance_matches_brute_force() {
    let cases: Vec<(Distribution, f32, usize)> = DISTRIBUTIONS
        .into_iter()
        .flat_map(|d| [0.05, 0.2, 0.5].into_iter().flat_map(move |a| [1, 9, 24, 40, 55, 63].map(|j| (d, a, j))))
        .collect();
    let failures: Vec<String> = cases
        .par_iter()
        .filter_map(|&(d, alpha, j)| {
            let table = coat(d, alpha, ETA).transmittance_table()[j];
            let mu = table_cosine(j);
            let wo = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            let b = interface(d, alpha, ETA);
            let mut brute = f64::from(ETA * ETA) * integrate_sphere(&|wi| f64::from(b.eval(wo, wi).x), -1.0, 0.0, 1e-7);
            if d == Distribution::Beckmann {
                let mf = Microfacet::beckmann(alpha);
                brute *= beckmann_smith(f64::from(alpha), f64::from(mu)) / f64::from(mf.g1(wo, Vec3::Z));
            }
            let err = (f64::from(table) - brute).abs();
            (err > 5e-4).then(|| format!("{d} α={alpha} μ={mu}: table {table} vs brute force {brute}"))
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `R_int` is Mitsuba's mean over the table's cosines μ of `2μ·E_R(μ)`,
/// `E_R` the reflectance of the interface seen from inside (index 1/η);
/// here `E_R` at every cosine by quadrature over directions (with the
/// Beckmann correction of the test above).
#[test]
fn coat_internal_reflectance_matches_brute_force() {
    let cases: Vec<(Distribution, f32)> = DISTRIBUTIONS.into_iter().flat_map(|d| [(d, 0.2), (d, 0.5)]).collect();
    for (d, alpha) in cases {
        let b = interface(d, alpha, 1.0 / ETA);
        let sum: f64 = (0..COAT_TABLE_SIZE)
            .into_par_iter()
            .map(|j| {
                let mu = table_cosine(j);
                let wo = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                let e = integrate_sphere(&|wi| f64::from(b.eval(wo, wi).x), 0.0, 1.0, 1e-6);
                let fix = match d {
                    Distribution::Ggx => 1.0,
                    Distribution::Beckmann => {
                        let g1 = Microfacet::beckmann(alpha).g1(wo, Vec3::Z);
                        beckmann_smith(f64::from(alpha), f64::from(mu)) / f64::from(g1)
                    }
                };
                2.0 * f64::from(mu) * e * fix
            })
            .sum();
        let brute = sum / COAT_TABLE_SIZE as f64;
        let table = coat(d, alpha, ETA).internal_reflectance();
        assert!((f64::from(table) - brute).abs() < 2e-4, "{d} α={alpha}: table {table} vs brute force {brute}");
    }
}

/// As α → 0 the rough coat becomes the smooth one: `T(μ) → 1 − F(μ)`, and
/// `R_int` → the diffuse Fresnel reflectance from inside, up to Mitsuba's
/// mean rule (which counts both ends of [0, 1] whole: 1.5 % low here).
#[test]
fn nearly_smooth_coat_is_the_smooth_coat() {
    for d in DISTRIBUTIONS {
        let c = coat(d, 1e-3, ETA);
        for j in 8..COAT_TABLE_SIZE {
            let mu = table_cosine(j);
            let smooth = 1.0 - fresnel_dielectric(mu, 1.0, ETA);
            let t = c.transmittance_table()[j];
            assert!((t - smooth).abs() < 2e-3, "{d} μ={mu}: T {t} vs 1 − F {smooth}");
        }
        let fdr = fresnel_diffuse_reflectance(1.0 / ETA);
        let r = c.internal_reflectance();
        assert!((r - fdr).abs() < 0.025 * fdr, "{d}: R_int {r} vs Fdr {fdr}");
        assert!(r < fdr, "{d}: the mean rule underestimates: {r} vs {fdr}");
    }
}

#[test]
fn transmittance_is_interpolated_linearly() {
    let c = coat(Distribution::Beckmann, 0.3, ETA);
    let t = c.transmittance_table();
    for j in 1..COAT_TABLE_SIZE - 1 {
        let x = j as f32 / (COAT_TABLE_SIZE - 1) as f32;
        assert!((c.transmittance(x) - t[j]).abs() < 1e-6, "node {j}");
        let mid = (j as f32 + 0.5) / (COAT_TABLE_SIZE - 1) as f32;
        assert!((c.transmittance(mid) - 0.5 * (t[j] + t[j + 1])).abs() < 1e-6, "between {j} and {}", j + 1);
    }
    assert_eq!(c.transmittance(1.0), t[COAT_TABLE_SIZE - 1]);
    assert!(t.iter().all(|&v| (0.0..=1.0).contains(&v)));
    assert!(t.windows(2).skip(1).all(|w| w[1] >= w[0] - 1e-4), "transmittance grows towards the normal: {t:?}");
}

/// The BSDF's terms: the coat alone with a black base, the base alone with a
/// black coat tint, and the nonlinear base's factor.
#[test]
fn rough_plastic_terms() {
    let c = coat(Distribution::Beckmann, 0.2, ETA);
    let mf = c.microfacet();
    let (wo, wi) = (dir_deg(35.0), Vec3::new(-0.3, 0.2, 0.9).normalize());
    let p = |r: Color, s: Color, nonlinear| {
        Bsdf::RoughPlastic(RoughPlastic { diffuse_reflectance: r, specular_reflectance: s, nonlinear, coat: c })
    };
    let h = (wo + wi).normalize();
    let f = fresnel_dielectric(wo.dot(h), 1.0, ETA);
    let coat_only = f * mf.d(h) * mf.g(wo, wi, h) / (4.0 * wo.z);
    let e = p(Color::ZERO, Color::ONE, false).eval(wo, wi);
    assert!((e - Color::splat(coat_only)).abs().max_element() < 1e-5 * coat_only, "{e} vs {coat_only}");
    let r = Color::new(0.8, 0.4, 0.1);
    let base =
        |k: Color| k * (c.transmittance(wo.z) * c.transmittance(wi.z) * wi.z / (std::f32::consts::PI * ETA * ETA));
    let r_int = c.internal_reflectance();
    let linear = p(r, Color::ZERO, false).eval(wo, wi);
    let expected = base(r / (1.0 - r_int));
    assert!((linear - expected).abs().max_element() < 1e-6, "{linear} vs {expected}");
    let nonlinear = p(r, Color::ZERO, true).eval(wo, wi);
    let expected = base(r / (Color::ONE - r * r_int));
    assert!((nonlinear - expected).abs().max_element() < 1e-6, "{nonlinear} vs {expected}");
    // A tinted coat tints only the coat; the sampling weight follows the
    // tint (a black coat is never sampled).
    let tinted = p(r, Color::new(1.0, 0.5, 0.0), false).eval(wo, wi);
    assert!((tinted - linear - Color::new(1.0, 0.5, 0.0) * coat_only).abs().max_element() < 1e-5);
    let s = p(r, Color::ZERO, false).sample(wo, 0.0, Vec2::new(0.3, 0.6)).unwrap();
    assert!((s.pdf - s.wi.z / std::f32::consts::PI).abs() < 1e-5, "only the base is sampled: {s:?}");
}

/// White rough plastic gains no energy, and its sampled albedo is the
/// quadrature of its `eval`. It loses much as the coat roughens, as
/// Mitsuba's does: the single-scattering internal reflectance `R_int` that
/// feeds the base falls from 0.58 (smooth) to 0.29 (GGX, α = 0.5), so white
/// GGX plastic at α = 0.5 reflects 0.54 at normal incidence.
#[test]
fn furnace_white_rough_plastic() {
    for d in DISTRIBUTIONS {
        for alpha in [0.05, 0.2, 0.5] {
            let b = plastic(alpha, d, Color::ONE);
            for (j, a) in [0.0, 45.0, 80.0].into_iter().enumerate() {
                let (e, se) = albedo(&b, dir_deg(a), 100_000, j as u64 + 40, false);
                let q = quadrature_albedo(&b, dir_deg(a)) as f32;
                let e = e.x;
                assert!(
                    e <= 1.0 + 4.0 * se && (e - q).abs() < 4.0 * se + 3e-3,
                    "{d} α={alpha} θo={a}: {e} ± {se} vs {q}"
                );
            }
        }
    }
}
