//! The GGX (Trowbridge–Reitz) microfacet distribution, isotropic.
//!
//! Roughness is given as Mitsuba's `alpha` directly (no remapping): `alpha`
//! is the slope standard deviation scale of the GGX distribution, 0 a perfect
//! mirror and 1 very rough. A user-facing "roughness" r in Disney's sense
//! would be `alpha = r²`; the scene format owns that choice.
//!
//! Shadowing–masking is Smith's separable form `G = G1(wo)·G1(wi)`
//! (Mitsuba's default), and normals are sampled from the distribution of
//! normals visible from `wo` (Heitz 2018, "Sampling the GGX Distribution of
//! Visible Normals", JCGT 7(4)), with pdf `D_wo(m) = G1(wo)·max(0, wo·m)·D(m)/wo.z`.

use crate::math::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, TAU};

/// Isotropic GGX with roughness `alpha`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ggx {
    /// Roughness as Mitsuba's `alpha` (> 0).
    pub alpha: f32,
}

impl Ggx {
    /// The distribution with roughness `alpha`, clamped to ≥ 1e-4 so the
    /// density stays finite in f32.
    pub fn new(alpha: f32) -> Self {
        Self { alpha: alpha.max(1e-4) }
    }

    /// Normal distribution `D(m)` for a unit half vector `m` (0 below the surface).
    /// Normalised so that `∫ D(m)·cos θm dm = 1`.
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        let c2 = m.z * m.z;
        let t = c2 * (a2 - 1.0) + 1.0;
        a2 * FRAC_1_PI / (t * t)
    }

    /// Smith's monodirectional masking `G1(v, m) = 2/(1 + √(1 + α²tan²θv))`,
    /// 0 where `m` is back-facing with respect to `v` (its side of the surface
    /// must agree with `v`'s).
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let z2 = v.z * v.z;
        let a2 = self.alpha * self.alpha;
        // 2|z| / (|z| + √(α²(1 − z²) + z²)): the tan² form without dividing by z.
        let z = v.z.abs();
        2.0 * z / (z + (a2 * (1.0 - z2).max(0.0) + z2).sqrt())
    }

    /// Separable shadowing–masking `G1(wo, m)·G1(wi, m)`.
    pub fn g(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.g1(wo, m) * self.g1(wi, m)
    }

    /// A normal visible from `wo` (which must have `wo.z > 0`), distributed by
    /// `D_wo`: stretch `wo` to the unit-roughness configuration, sample the
    /// projected hemisphere there, unstretch (Heitz 2018, listing 1).
    pub fn sample_visible(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let a = self.alpha;
        let vh = Vec3::new(a * wo.x, a * wo.y, wo.z).normalize();
        let len2 = vh.x * vh.x + vh.y * vh.y;
        let t1 = if len2 > 0.0 { Vec3::new(-vh.y, vh.x, 0.0) / len2.sqrt() } else { Vec3::X };
        let t2 = vh.cross(t1);
        let r = u.x.sqrt();
        let phi = TAU * u.y;
        let p1 = r * phi.cos();
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * (r * phi.sin());
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
        Vec3::new(a * nh.x, a * nh.y, nh.z.max(1e-6)).normalize()
    }

    /// Pdf of [`Ggx::sample_visible`]: `G1(wo, m)·max(0, wo·m)·D(m)/wo.z`.
    pub fn pdf_visible(&self, wo: Vec3, m: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        self.g1(wo, m) * wo.dot(m).max(0.0) * self.d(m) / wo.z
    }
}
