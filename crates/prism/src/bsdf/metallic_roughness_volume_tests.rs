//! Tests of [`MetallicRoughness::volume`] (`KHR_materials_volume`'s
//! refracting transmission): χ² of the sampler from outside and inside,
//! energy bounds, total internal reflection, and the outside's lobes left as
//! the thin wall's.

use super::tests::{albedo, dir_deg};
use super::*;

const SAMPLES: usize = 400_000;

fn glass(roughness: f32) -> MetallicRoughness {
    MetallicRoughness {
        base_color: Color::ONE,
        metallic: 0.0,
        roughness,
        transmission: 1.0,
        volume: true,
        ..Default::default()
    }
}

/// `dir_deg` below the surface: a direction inside the volume.
fn inside(deg: f32) -> Vec3 {
    let d = dir_deg(deg);
    Vec3::new(d.x, d.y, -d.z)
}

#[test]
fn chi2_volume_sampling_matches_pdf() {
    let tinted = MetallicRoughness { base_color: Color::new(0.9, 0.6, 0.3), transmission: 0.6, ..glass(0.4) };
    // The coat rough enough for the quadrature of its lobe.
    let layered = MetallicRoughness {
        clearcoat: 0.5,
        clearcoat_roughness: 0.3,
        sheen_color: Color::splat(0.4),
        ior: 1.33,
        ..glass(0.5)
    };
    let mut cases = Vec::new();
    for (name, b) in
        [("glass r0.3", glass(0.3)), ("glass r0.8", glass(0.8)), ("tinted", tinted), ("coat, sheen", layered)]
    {
        for a in [0.0f32, 40.0, 80.0] {
            cases.push((format!("{name} outside θo={a}"), Bsdf::MetallicRoughness(b.clone()), dir_deg(a)));
        }
        // Inside, below and past the critical angle (41.8° at ior 1.5).
        for a in [20.0f32, 60.0] {
            cases.push((format!("{name} inside θo={a}"), Bsdf::MetallicRoughness(b.clone()), inside(a)));
        }
    }
    super::chi2::assert_cases("volume's sampler", &cases, SAMPLES, 7100);
}

/// A clear white glass loses nothing but the GGX single-scattering deficit:
/// from outside (the crossing's η² undone) and from inside its albedo is
/// at most 1 and, smooth, nearly 1; inside past the critical angle all of
/// it is reflected. Its refracted share goes below the surface.
#[test]
fn clear_glass_conserves_energy_from_both_sides() {
    // Roughness 0 too: GGX's D in its form exact for the smallest α.
    for r in [0.0f32, 0.05, 0.3, 0.7] {
        let b = Bsdf::MetallicRoughness(glass(r));
        for a in [0.0f32, 30.0, 60.0, 85.0] {
            for (side, wo) in [("outside", dir_deg(a)), ("inside", inside(a))] {
                let (e, se) = albedo(&b, wo, 200_000, 31 + a as u64, true);
                assert!(e.x.is_finite() && e.x <= 1.0 + 4.0 * se + 2e-3, "r={r} {side} θo={a}: {e} ± {se}");
                if r <= 0.05 && a <= 60.0 {
                    assert!(e.x > 0.97, "r={r} {side} θo={a}: {e} ± {se}");
                }
            }
        }
    }
    // Past the critical angle from inside, nothing leaves.
    let b = glass(0.05);
    let mut rng = crate::sampler::Rng::for_sample(5, 0, 0);
    for _ in 0..2000 {
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        if let Some(s) = b.sample(inside(70.0), rng.next_f32(), u) {
            assert!(s.wi.z < 0.0, "{s:?}");
        }
    }
    // From outside, refraction goes in, with the crossing's η.
    let mut went_in = 0;
    for _ in 0..2000 {
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        if let Some(s) = b.sample(dir_deg(20.0), rng.next_f32(), u)
            && s.wi.z < 0.0
        {
            assert_eq!(s.eta, 1.5);
            went_in += 1;
        }
    }
    assert!(went_in > 1800, "{went_in}");
}

/// Above the surface a volume is the thin wall's material bit for bit; only
/// the directions below differ.
#[test]
fn volume_changes_only_the_transmission() {
    let thin = MetallicRoughness { volume: false, clearcoat: 0.3, ..glass(0.4) };
    let vol = MetallicRoughness { volume: true, ..thin.clone() };
    for (a, b) in [(10.0f32, 50.0f32), (45.0, 20.0), (70.0, 80.0)] {
        let (wo, wi) = (dir_deg(a), Vec3::new(-dir_deg(b).x, dir_deg(b).y, dir_deg(b).z));
        assert_eq!(thin.eval(wo, wi), vol.eval(wo, wi));
        assert_eq!(thin.pdf(wo, wi), vol.pdf(wo, wi));
    }
    // The thin wall is seen alike from both sides; the volume's inside is glass.
    assert_eq!(thin.eval(inside(30.0), inside(30.0)), Color::ZERO);
    assert!(vol.eval(inside(30.0), Vec3::new(-inside(30.0).x, -inside(30.0).y, inside(30.0).z)).x > 0.0);
}
