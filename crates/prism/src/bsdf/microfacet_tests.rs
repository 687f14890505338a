//! The microfacet distributions by themselves: normalisation, Beckmann's
//! masking fit against Smith's exact form, and χ² tests of both samplers of
//! normals (visible and not) against their densities.

use super::chi2::{chi2_sampler, direction, integrate_sphere, simpson};
use super::microfacet::{Distribution, Microfacet, beckmann_slopes};
use super::tests::{ANISOTROPIC, DISTRIBUTIONS, beckmann_smith, dir_deg, erf64};
use crate::math::{Vec2, Vec3};
use crate::settings::Named;
use rayon::prelude::*;
use std::f64::consts::TAU;

const ALPHAS: [f32; 5] = [0.05, 0.1, 0.2, 0.5, 1.0];

/// `∫ D cos θm = 1`; the visible normals' pdf integrates to 1 for GGX, and
/// to `G1_fit(wo)/G1_exact(wo)` for Beckmann, whose masking is Mitsuba's fit:
/// `∫ D(m)·max(0, wo·m)/wo.z dm = 1/G1_exact(wo)` for any distribution.
#[test]
fn distributions_are_normalised() {
    for d in DISTRIBUTIONS {
        for alpha in ALPHAS {
            let mf = Microfacet::new(d, alpha);
            // ∫ D(m) cos θm dm over the hemisphere (isotropic: 2π ∫ D z dz).
            let mut f = |z: f64| f64::from(mf.d(direction(z, 0.0))) * z;
            let total = TAU * simpson(&mut f, 0.0, 1.0, 1e-9, 30);
            assert!((total - 1.0).abs() < 1e-3, "{d} α={alpha}: ∫D cos = {total}");
            for a in [0.0, 45.0, 70.0, 85.0] {
                let wo = dir_deg(a);
                let total = integrate_sphere(&|m| f64::from(mf.pdf_visible(wo, m)), 0.0, 1.0, 1e-7);
                let expected = match d {
                    Distribution::Ggx => 1.0,
                    Distribution::Beckmann => {
                        f64::from(mf.g1(wo, Vec3::Z)) / beckmann_smith(f64::from(alpha), f64::from(wo.z))
                    }
                };
                assert!((total - expected).abs() < 1e-3, "{d} α={alpha} θo={a}: ∫D_wo = {total}, not {expected}");
                assert!((expected - 1.0).abs() < 3.6e-3, "{d} α={alpha} θo={a}: the fit is off by {expected}");
            }
        }
    }
}

#[test]
fn beckmann_density_closed_form() {
    // D = exp(−tan²θ/α²)/(π α² cos⁴θ).
    for alpha in ALPHAS {
        let mf = Microfacet::beckmann(alpha);
        for deg in [0.0f32, 10.0, 30.0, 60.0] {
            let m = dir_deg(deg);
            let t = deg.to_radians().tan();
            let exact = (-t * t / (alpha * alpha)).exp()
                / (std::f32::consts::PI * alpha * alpha * deg.to_radians().cos().powi(4));
            let d = mf.d(m);
            assert!((d - exact).abs() <= 1e-5 * exact + 1e-20, "α={alpha} θ={deg}: {d} vs {exact}");
        }
        assert_eq!(mf.d(Vec3::new(0.6, 0.0, -0.8)), 0.0);
        assert_eq!(mf.d(Vec3::X), 0.0);
    }
}

/// Mitsuba's rational fit of Beckmann's masking is within 0.35 % of Smith's.
#[test]
fn beckmann_masking_fits_smith() {
    let mut worst = 0.0f64;
    for alpha in ALPHAS {
        let mf = Microfacet::beckmann(alpha);
        for i in 1..900 {
            let theta = f64::from(i) * 0.1f64.to_radians();
            let v = direction(theta.cos(), 0.7);
            let exact = beckmann_smith(f64::from(alpha), theta.cos());
            let g = f64::from(mf.g1(v, Vec3::Z));
            worst = worst.max((g - exact).abs() / exact);
        }
        // No masking at normal incidence; none of a facet seen from behind.
        assert_eq!(mf.g1(Vec3::Z, Vec3::Z), 1.0);
        assert_eq!(mf.g1(dir_deg(30.0), -Vec3::Z), 0.0);
        assert_eq!(mf.g1(dir_deg(80.0), Vec3::new(-0.9, 0.0, 0.1).normalize()), 0.0);
    }
    assert!(worst < 3.6e-3, "Beckmann G1 is {worst:e} (relative) from Smith's");
}

#[test]
fn ggx_masking_is_smith() {
    for alpha in ALPHAS {
        let mf = Microfacet::ggx(alpha);
        for deg in [0.0f32, 20.0, 50.0, 80.0, 89.0] {
            let t = deg.to_radians().tan();
            let exact = 2.0 / (1.0 + (1.0 + alpha * alpha * t * t).sqrt());
            let g = mf.g1(dir_deg(deg), Vec3::Z);
            assert!((g - exact).abs() < 1e-5, "α={alpha} θ={deg}: {g} vs {exact}");
        }
    }
}

/// Jakob's Newton iteration inverts the visible slope CDF
/// `(1 + erf(x̃) + tan θ/√π·exp(−x̃²))/(1 + erf(cot θ) + tan θ/√π·exp(−cot²θ))`
/// (stretched space, α = 1) to within a few f32 ulps.
#[test]
fn beckmann_slope_sampling_inverts_its_cdf() {
    let inv_sqrt_pi = 1.0 / std::f64::consts::PI.sqrt();
    for deg in [0.0f64, 10.0, 30.0, 60.0, 80.0, 89.0, 89.9] {
        let c = deg.to_radians().cos() as f32;
        let tan = f64::from((1.0 - c * c).sqrt() / c);
        let cdf = |s: f64| 1.0 + erf64(s) + inv_sqrt_pi * tan * (-s * s).exp();
        let norm = if tan > 0.0 { cdf(1.0 / tan) } else { 2.0 };
        for i in 1..1000 {
            let u = i as f32 / 1000.0;
            let s = beckmann_slopes(c, Vec2::new(u, u)).x;
            let e = cdf(f64::from(s)) / norm - f64::from(u);
            assert!(e.abs() < 2e-6, "θ={deg} u={u}: the CDF at the slope is {e:e} off");
        }
    }
}

/// Every (cos θ, u) gives a finite unit normal on the upper side, including
/// the corners of the square, grazing views and views along the normal.
#[test]
fn beckmann_visible_normals_are_finite() {
    let cosines = [1.0f32, 0.999_999, 0.9, 0.5, 0.1, 1e-3, 1e-6];
    let us = [0.0f32, 1e-7, 1e-6, 0.01, 0.3, 0.5, 0.7, 0.99, 1.0 - 1e-7, 1.0];
    for alpha in [1e-4, 0.05, 0.5, 1.0, 2.0] {
        let mf = Microfacet::beckmann(alpha);
        for c in cosines {
            let wo = Vec3::new((1.0 - c * c).sqrt(), 0.0, c);
            for &ux in &us {
                for &uy in &us {
                    let m = mf.sample_visible(wo, Vec2::new(ux, uy));
                    let ok = m.is_finite() && (m.length() - 1.0).abs() < 1e-5 && m.z > 0.0;
                    assert!(ok, "α={alpha} cos θo={c} u=({ux}, {uy}): {m}");
                }
            }
        }
    }
}

/// Runs χ² cases in parallel at significance 0.01 with Šidák's correction.
fn run(cases: Vec<(String, Microfacet, Option<Vec3>)>) {
    let per_case = 1.0 - 0.99f64.powf(1.0 / cases.len() as f64);
    let failures: Vec<String> = cases
        .par_iter()
        .enumerate()
        .filter_map(|(i, (name, mf, wo))| {
            let r = match wo {
                Some(wo) => chi2_sampler(
                    |rng| mf.sample_visible(*wo, Vec2::new(rng.next_f32(), rng.next_f32())),
                    |m| mf.pdf_visible(*wo, m),
                    500_000,
                    900 + i as u64,
                ),
                None => chi2_sampler(
                    |rng| mf.sample_normal(Vec2::new(rng.next_f32(), rng.next_f32())),
                    |m| mf.pdf_normal(m),
                    500_000,
                    1900 + i as u64,
                ),
            };
            (r.p_value < per_case || r.outside_support > 0).then(|| format!("{name}: {r:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "significance {per_case:.2e}:\n{}", failures.join("\n"));
}

#[test]
fn chi2_visible_normals() {
    let mut cases = Vec::new();
    for d in DISTRIBUTIONS {
        for alpha in [0.05, 0.2, 0.5, 1.0] {
            for a in [0.0, 30.0, 60.0, 85.0, 89.5] {
                cases.push((format!("{d} α={alpha} θo={a}"), Microfacet::new(d, alpha), Some(dir_deg(a))));
            }
        }
    }
    run(cases);
}

#[test]
fn chi2_visible_normals_anisotropic() {
    let mut cases = Vec::new();
    for d in DISTRIBUTIONS {
        for (au, av) in ANISOTROPIC.into_iter().chain([(1.0, 0.2)]) {
            for a in [0.0, 30.0, 60.0, 85.0] {
                let mf = Microfacet::anisotropic(d, au, av);
                cases.push((format!("{d} α=({au}, {av}) θo={a}"), mf, Some(dir_deg(a))));
            }
        }
    }
    run(cases);
}

#[test]
fn chi2_normals_of_the_whole_distribution() {
    let mut cases = Vec::new();
    for d in DISTRIBUTIONS {
        for alpha in [0.05, 0.2, 0.5, 1.0] {
            cases.push((format!("{d} α={alpha}"), Microfacet::new(d, alpha), None));
        }
        for (au, av) in ANISOTROPIC.into_iter().chain([(1.0, 0.2)]) {
            cases.push((format!("{d} α=({au}, {av})"), Microfacet::anisotropic(d, au, av), None));
        }
    }
    run(cases);
}

/// `∫ D cos θm = 1` and `∫ D_wo = G1_fit/G1_exact` for anisotropic
/// distributions too, the exact masking being the isotropic one at the
/// roughness projected on the azimuth of `wo`.
#[test]
fn anisotropic_distributions_are_normalised() {
    for d in DISTRIBUTIONS {
        for (au, av) in ANISOTROPIC {
            let mf = Microfacet::anisotropic(d, au, av);
            let total = integrate_sphere(&|m| f64::from(mf.d(m)) * f64::from(m.z), 0.0, 1.0, 1e-8);
            assert!((total - 1.0).abs() < 2e-3, "{d} α=({au}, {av}): ∫D cos = {total}");
            for a in [0.0, 45.0, 70.0, 85.0] {
                let wo = dir_deg(a);
                let total = integrate_sphere(&|m| f64::from(mf.pdf_visible(wo, m)), 0.0, 1.0, 1e-7);
                let r2 = (wo.x * wo.x + wo.y * wo.y).max(1e-30);
                let projected = ((au * au * wo.x * wo.x + av * av * wo.y * wo.y) / r2).sqrt();
                let expected = match d {
                    Distribution::Ggx => 1.0,
                    Distribution::Beckmann => {
                        f64::from(mf.g1(wo, Vec3::Z)) / beckmann_smith(f64::from(projected), f64::from(wo.z))
                    }
                };
                assert!((total - expected).abs() < 2e-3, "{d} α=({au}, {av}) θo={a}: ∫D_wo = {total}, not {expected}");
            }
        }
    }
}

/// Equal roughnesses are the isotropic distribution, to the bit; nearly
/// equal ones are close to it (the anisotropic forms agree with the
/// isotropic ones where they meet); and the roughness seen along an axis
/// is that axis's (G1 along x is the isotropic G1 of `alpha_u`).
#[test]
fn anisotropy_meets_isotropy() {
    let dirs = [dir_deg(0.0), dir_deg(20.0), dir_deg(55.0), dir_deg(80.0), Vec3::new(0.3, -0.5, 0.81).normalize()];
    for d in DISTRIBUTIONS {
        for alpha in [0.05, 0.3, 1.0] {
            let iso = Microfacet::new(d, alpha);
            assert_eq!(Microfacet::anisotropic(d, alpha, alpha), iso);
            let near = Microfacet::anisotropic(d, alpha, alpha * (1.0 + 1e-6));
            assert!(!near.is_isotropic());
            for &v in &dirs {
                for &m in &dirs {
                    let rel = |a: f32, b: f32| (a - b).abs() <= 1e-4 * a.abs().max(b.abs()) + 1e-12;
                    assert!(rel(near.d(m), iso.d(m)), "{d} α={alpha} D({m}): {} vs {}", near.d(m), iso.d(m));
                    assert!(rel(near.g1(v, m), iso.g1(v, m)), "{d} α={alpha} G1({v}, {m})");
                    assert!(rel(near.pdf_visible(v, m), iso.pdf_visible(v, m)), "{d} α={alpha} pdf({v}, {m})");
                }
            }
            for (au, av) in ANISOTROPIC {
                let mf = Microfacet::anisotropic(d, au, av);
                for deg in [10.0f32, 45.0, 80.0] {
                    let (s, c) = deg.to_radians().sin_cos();
                    let along_x = Vec3::new(s, 0.0, c);
                    let along_y = Vec3::new(0.0, s, c);
                    let gx = Microfacet::new(d, au).g1(along_x, Vec3::Z);
                    let gy = Microfacet::new(d, av).g1(along_y, Vec3::Z);
                    assert!((mf.g1(along_x, Vec3::Z) - gx).abs() < 1e-5, "{d} ({au}, {av}) θ={deg} along x");
                    assert!((mf.g1(along_y, Vec3::Z) - gy).abs() < 1e-5, "{d} ({au}, {av}) θ={deg} along y");
                }
            }
        }
    }
}

#[test]
fn distribution_names() {
    assert_eq!(Distribution::default(), Distribution::Ggx);
    assert_eq!(Distribution::names(), ["ggx", "beckmann"]);
    for d in Distribution::ALL {
        assert_eq!(d.to_string().parse::<Distribution>(), Ok(*d));
    }
    let e = "Beckmann".parse::<Distribution>().unwrap_err();
    assert_eq!(e.what, "microfacet distribution");
}

/// The coat tables' grid of visible normals is the sampler's, node by node,
/// to the bit (Beckmann draws each slope once per row and column there).
/// The nodes are inside the square, as Gauss–Legendre nodes are: on its
/// edge Mitsuba's GGX map gives slopes at infinity, a normal on the horizon.
#[test]
fn visible_normals_on_a_grid_are_the_samplers() {
    let nodes: Vec<f32> = (0..17).map(|i| (i as f32 + 0.3) / 17.6).collect();
    for d in DISTRIBUTIONS {
        for alpha in [0.05, 0.5] {
            let mf = Microfacet::new(d, alpha);
            for a in [0.0, 40.0, 89.0] {
                let wo = dir_deg(a);
                let grid = mf.sample_visible_slopes_grid(wo, &nodes);
                for (j, &y) in nodes.iter().enumerate() {
                    for (i, &x) in nodes.iter().enumerate() {
                        let m = mf.sample_visible_slopes(wo, Vec2::new(x, y));
                        assert!(m.is_finite() && grid[j * nodes.len() + i] == m, "{d} α={alpha} θo={a} u=({x}, {y})");
                    }
                }
            }
        }
    }
}
