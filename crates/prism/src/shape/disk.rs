//! Disk: the annulus `r_inner² ≤ x² + y² ≤ r²` of the plane z = 0, facing +z
//! (pbrt-v4's `disk` at height 0 and Mitsuba 3's `disk`; an object's
//! transform places it).

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3};
use std::f32::consts::TAU;

/// A disk of radius `radius` with a hole of `inner_radius` about the z axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Outer radius (> 0).
    pub radius: f32,
    /// Radius of the hole (0 for none, below `radius`).
    pub inner_radius: f32,
}

impl ShapeOps for Disk {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let t = -ray.origin.z / ray.dir.z;
        // A ray in the plane's direction gives ±∞ or NaN, which fails here.
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let (x, y) = (ray.origin.x + t * ray.dir.x, ray.origin.y + t * ray.dir.y);
        let r2 = x * x + y * y;
        (r2 <= self.radius * self.radius && r2 >= self.inner_radius * self.inner_radius).then_some(RawHit {
            t,
            prim: 0,
            b: Vec2::new(x, y),
        })
    }

    /// The point in the plane exactly; uv as pbrt-v4 maps a disk:
    /// `u = φ/2π` (φ from +x towards +y), `v = (r − ρ)/(r − r_inner)` (1 at
    /// the centre or the hole's edge, 0 at the rim).
    fn surface(&self, _ray: &Ray, hit: &RawHit, uv: bool) -> LocalHit {
        let (x, y) = (hit.b.x, hit.b.y);
        let uv = if uv {
            let phi = y.atan2(x).rem_euclid(TAU);
            let rho = (x * x + y * y).sqrt();
            Vec2::new(phi / TAU, (self.radius - rho) / (self.radius - self.inner_radius))
        } else {
            Vec2::ZERO
        };
        LocalHit { t: hit.t, p: Vec3::new(x, y, 0.0), n: Vec3::Z, ns: Vec3::Z, uv, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(Vec3::new(-self.radius, -self.radius, 0.0), Vec3::new(self.radius, self.radius, 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_the_annulus_only() {
        let d = Disk { radius: 2.0, inner_radius: 0.5 };
        let down = |x: f32, y: f32| Ray::new(Vec3::new(x, y, 3.0), -Vec3::Z * 2.0);
        let h = d.intersect(&down(1.0, 0.0), f32::INFINITY).unwrap();
        assert_eq!((h.t, h.p, h.n), (1.5, Vec3::new(1.0, 0.0, 0.0), Vec3::Z));
        assert!((h.uv - Vec2::new(0.0, 1.0 / 1.5)).length() < 1e-6, "{}", h.uv);
        assert!(d.intersect(&down(0.2, 0.2), f32::INFINITY).is_none(), "the hole");
        assert!(d.intersect(&down(1.5, 1.5), f32::INFINITY).is_none(), "outside");
        assert!(d.intersect(&down(1.0, 0.0), 1.4).is_none(), "beyond t_max");
        let grazing = Ray::new(Vec3::new(0.0, 0.0, 0.0), Vec3::X);
        assert!(d.intersect(&grazing, f32::INFINITY).is_none());
        // A quarter turn: φ = π/2 is u = ¼.
        let h = d.intersect(&down(0.0, 1.0), f32::INFINITY).unwrap();
        assert!((h.uv.x - 0.25).abs() < 1e-6);
    }
}
