//! Warps from the unit square to disks, triangles, spheres and cones.

use crate::math::{Vec2, Vec3};

/// Uniform point on the unit disk (Shirley–Chiu concentric map).
#[inline]
pub fn square_to_disk(u: Vec2) -> Vec2 {
    let (x, y) = (2.0 * u.x - 1.0, 2.0 * u.y - 1.0);
    if x == 0.0 && y == 0.0 {
        return Vec2::ZERO;
    }
    // The angle is π/4·(y/x) or π/2 − π/4·(x/y): its sine and cosine are
    // those of an angle in [−π/4, π/4], in one order or the other. Chosen by
    // selects, not a branch: which case applies is a coin toss per sample.
    let wide = x.abs() > y.abs();
    let (r, other) = if wide { (x, y) } else { (y, x) };
    let (s, c) = sin_cos_quarter(std::f32::consts::FRAC_PI_4 * (other / r));
    let (a, b) = if wide { (c, s) } else { (s, c) };
    Vec2::new(r * a, r * b)
}

/// `(sin a, cos a)` for `|a| ≤ π/4`, within 1e-7 (Cephes' single-precision
/// minimax polynomials for that range): inlined, with no range reduction,
/// where the library's `sincosf` is a call that handles every angle.
#[inline(always)]
pub fn sin_cos_quarter(a: f32) -> (f32, f32) {
    let z = a * a;
    let s = a + a * z * (-1.666_665_5e-1 + z * (8.332_161e-3 + z * -1.951_529_6e-4));
    let c = 1.0 - 0.5 * z + z * z * (4.166_664_6e-2 + z * (-1.388_731_6e-3 + z * 2.443_315_7e-5));
    (s, c)
}

/// Uniform barycentric coordinates `(b1, b2)` on a triangle.
#[inline]
pub fn square_to_triangle(u: Vec2) -> Vec2 {
    let t = (1.0 - u.x).max(0.0).sqrt();
    Vec2::new(1.0 - t, u.y * t)
}

/// Uniform direction on the unit sphere.
#[inline]
pub fn square_to_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * std::f32::consts::PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Uniform direction in the cone of half-angle `acos(cos_max)` around +z.
#[inline]
pub fn square_to_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * std::f32::consts::PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}
