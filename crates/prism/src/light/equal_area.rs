//! Clarberg's equal-area octahedral mapping between the unit square and the
//! sphere of directions: the layout of pbrt-v4's environment maps
//! (`EqualAreaSquareToSphere` and `EqualAreaSphereToSquare` in its
//! `util/math.cpp`). Every region of the square maps to a region of the
//! sphere of proportional solid angle (4π times its area), so a square image
//! in this layout gives every pixel the same solid angle, and a density over
//! the square is a density over directions divided by 4π.
//!
//! The square's centre is +z, its corners −z; `u` grows towards +x and `v`
//! towards +y on the northern half.

use crate::math::{Vec2, Vec3};
use std::f32::consts::FRAC_PI_4;

/// The direction at point `p` of the unit square.
pub fn square_to_sphere(p: Vec2) -> Vec3 {
    let (u, v) = (2.0 * p.x - 1.0, 2.0 * p.y - 1.0);
    let (up, vp) = (u.abs(), v.abs());
    // The signed distance from the diagonal |u| + |v| = 1 (the equator).
    let signed = 1.0 - (up + vp);
    let r = 1.0 - signed.abs();
    let phi = (if r == 0.0 { 1.0 } else { (vp - up) / r + 1.0 }) * FRAC_PI_4;
    let z = (1.0 - r * r).copysign(signed);
    let (sin, cos) = phi.sin_cos();
    let s = r * (2.0 - r * r).max(0.0).sqrt();
    Vec3::new(cos.copysign(u) * s, sin.copysign(v) * s, z)
}

/// The point of the unit square of unit direction `d` (the inverse of
/// [`square_to_sphere`]; the angle from an exact `atan`, where pbrt uses a
/// polynomial fit to 1e-6).
pub fn sphere_to_square(d: Vec3) -> Vec2 {
    let (x, y, z) = (d.x.abs(), d.y.abs(), d.z.abs());
    let r = (1.0 - z).max(0.0).sqrt();
    let (a, b) = (x.max(y), x.min(y));
    let b = if a == 0.0 { 0.0 } else { b / a };
    let mut phi = b.atan() * std::f32::consts::FRAC_2_PI;
    if x < y {
        phi = 1.0 - phi;
    }
    let mut v = phi * r;
    let mut u = r - v;
    if d.z < 0.0 {
        // The southern half folds out over the corners.
        std::mem::swap(&mut u, &mut v);
        u = 1.0 - u;
        v = 1.0 - v;
    }
    Vec2::new(0.5 * (u.copysign(d.x) + 1.0), 0.5 * (v.copysign(d.y) + 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Rng;

    #[test]
    fn the_mapping_round_trips_and_places_the_poles() {
        assert!((square_to_sphere(Vec2::splat(0.5)) - Vec3::Z).length() < 1e-6);
        assert!((square_to_sphere(Vec2::ZERO) - -Vec3::Z).length() < 1e-6);
        assert!((square_to_sphere(Vec2::new(1.0, 0.5)) - Vec3::X).length() < 1e-6);
        assert!((square_to_sphere(Vec2::new(0.5, 1.0)) - Vec3::Y).length() < 1e-6);
        let mut rng = Rng::for_sample(1, 2, 3);
        for _ in 0..10_000 {
            let p = Vec2::new(rng.next_f32(), rng.next_f32());
            let d = square_to_sphere(p);
            assert!((d.length() - 1.0).abs() < 1e-5, "{p} → {d}");
            let q = sphere_to_square(d);
            assert!((q - p).abs().max_element() < 1e-4, "{p} → {d} → {q}");
        }
    }

    #[test]
    fn equal_areas_of_the_square_are_equal_solid_angles() {
        // A uniform point of the square is a uniform direction: every octant
        // gets an eighth, and the mean of z² is ⅓.
        let mut rng = Rng::for_sample(4, 5, 6);
        let n = 200_000;
        let (mut octants, mut z2) = ([0u32; 8], 0.0f64);
        for _ in 0..n {
            let d = square_to_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            octants[(d.x > 0.0) as usize | ((d.y > 0.0) as usize) << 1 | ((d.z > 0.0) as usize) << 2] += 1;
            z2 += f64::from(d.z * d.z);
        }
        for c in octants {
            assert!((f64::from(c) / f64::from(n) - 0.125).abs() < 0.004, "{octants:?}");
        }
        assert!((z2 / f64::from(n) - 1.0 / 3.0).abs() < 0.004);
    }
}
