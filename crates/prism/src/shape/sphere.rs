//! Sphere: the ray–sphere quadratic, solved in a numerically stable form.

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3};
use std::f32::consts::PI;

/// A sphere with a centre and a radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre, object space.
    pub center: Vec3,
    /// Radius (> 0).
    pub radius: f32,
}

impl Sphere {
    /// Both roots of `|o + t·d − c|² = r²`, smaller first.
    ///
    /// Uses the form of Haines et al., *Ray Tracing Gems* ch. 7: the
    /// discriminant is computed from the distance of the centre to the ray's
    /// line (no cancellation for distant spheres) and the roots from `q`
    /// (no cancellation between `b` and `√Δ`).
    #[inline(always)]
    pub fn roots(&self, ray: &Ray) -> Option<(f32, f32)> {
        let f = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let b = -f.dot(ray.dir);
        let r2 = self.radius * self.radius;
        // a·(f + (b/a)·d) is the centre's offset from the ray's line, scaled by
        // a; testing it against a·r first rejects misses without a division.
        let l = a * f + b * ray.dir;
        stable_roots(a, b, a * a * r2 - l.length_squared(), f.length_squared() - r2)
    }
}

/// The roots, smaller first, of `a·t² − 2b·t + c = 0`, given `disc_a2 =
/// a·(b² − a·c)` as the caller computes it without cancellation (from the
/// distance of a centre or axis to the ray's line); the roots come through
/// `q = b + sign(b)·√(disc_a2/a)`, which never subtracts nearly equal
/// numbers. Shared by the sphere and the cylinder.
#[inline(always)]
pub(crate) fn stable_roots(a: f32, b: f32, disc_a2: f32, c: f32) -> Option<(f32, f32)> {
    if !(disc_a2 >= 0.0) || a == 0.0 {
        return None;
    }
    let q = b + b.signum() * (disc_a2 / a).sqrt();
    if q == 0.0 {
        // b = 0 and a tangent ray through the centre's plane: one double root.
        return (c == 0.0).then_some((0.0, 0.0));
    }
    let (t0, t1) = (c / q, q / a);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

impl ShapeOps for Sphere {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let (t0, t1) = self.roots(ray)?;
        let t = if t0 > 0.0 { t0 } else { t1 };
        (t > 0.0 && t < t_max).then_some(RawHit { t, prim: 0, b: Vec2::ZERO })
    }

    fn surface(&self, ray: &Ray, hit: &RawHit, uv: bool) -> LocalHit {
        let t = hit.t;
        // Re-project onto the surface: the error of p becomes a few ulps of r.
        let mut d = ray.at(t) - self.center;
        let len = d.length();
        if len == 0.0 {
            d = Vec3::Y;
        } else {
            d *= self.radius / len;
        }
        let n = d / self.radius;
        // Spherical coordinates cost two inverse trigonometric calls: only when asked.
        let uv = if uv {
            let phi = n.z.atan2(n.x);
            Vec2::new((phi / (2.0 * PI)).rem_euclid(1.0), 1.0 - n.y.clamp(-1.0, 1.0).acos() / PI)
        } else {
            Vec2::ZERO
        };
        LocalHit { t, p: self.center + d, n, ns: n, uv, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(self.center - Vec3::splat(self.radius), self.center + Vec3::splat(self.radius))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Sphere {
        Sphere { center: Vec3::ZERO, radius: 1.0 }
    }

    #[test]
    fn hit_from_outside_takes_near_root() {
        let h = unit().intersect(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z), f32::INFINITY).unwrap();
        assert_eq!(h.t, 4.0);
        assert_eq!(h.n, Vec3::new(0.0, 0.0, -1.0));
    }

    #[test]
    fn miss() {
        assert!(unit().intersect(&Ray::new(Vec3::new(0.0, 1.5, -5.0), Vec3::Z), f32::INFINITY).is_none());
    }

    #[test]
    fn tangent_ray_touches_once() {
        let (t0, t1) = unit().roots(&Ray::new(Vec3::new(0.0, 1.0, -5.0), Vec3::Z)).unwrap();
        assert!((t0 - 5.0).abs() < 1e-5 && (t1 - 5.0).abs() < 1e-5, "{t0} {t1}");
    }

    #[test]
    fn inside_takes_far_root() {
        let h = unit().intersect(&Ray::new(Vec3::ZERO, Vec3::X), f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.n, Vec3::X);
    }

    #[test]
    fn behind_misses() {
        assert!(unit().intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::Z), f32::INFINITY).is_none());
    }

    #[test]
    fn respects_t_max() {
        assert!(unit().intersect(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z), 3.9).is_none());
    }

    #[test]
    fn distant_small_sphere_is_accurate() {
        // The textbook (b² − 4ac) form loses all digits here; the stable form does not.
        let s = Sphere { center: Vec3::new(0.0, 0.0, 1.0e4), radius: 0.01 };
        let h = s.intersect(&Ray::new(Vec3::ZERO, Vec3::Z), f32::INFINITY).unwrap();
        assert!((h.t - (1.0e4 - 0.01)).abs() < 2e-3, "{}", h.t);
        let off = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.009e-4, 1.0));
        assert!(s.intersect(&off, f32::INFINITY).is_some());
    }

    #[test]
    fn non_unit_direction_keeps_parameter() {
        let h = unit().intersect(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z * 2.0), f32::INFINITY).unwrap();
        assert_eq!(h.t, 2.0);
    }
}
