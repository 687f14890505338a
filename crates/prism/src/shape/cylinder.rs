//! Cylinder: the open tube `x² + y² = r²`, `z_min ≤ z ≤ z_max`, normals
//! pointing away from its axis (pbrt-v4's `cylinder` with the full `phimax`;
//! Mitsuba 3's `cylinder` is one placed between `p0` and `p1`).

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3};
use std::f32::consts::TAU;

/// A cylinder about the z axis, without caps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Radius (> 0).
    pub radius: f32,
    /// Lower end.
    pub z_min: f32,
    /// Upper end (> `z_min`).
    pub z_max: f32,
}

impl Cylinder {
    /// Both roots of `|(o + t·d)_xy|² = r²`, smaller first: the sphere's
    /// stable form in the plane (the discriminant from the axis's distance to
    /// the ray's projected line, the roots through `q`).
    #[inline(always)]
    fn roots(&self, ray: &Ray) -> Option<(f32, f32)> {
        let (f, d) = (Vec2::new(ray.origin.x, ray.origin.y), Vec2::new(ray.dir.x, ray.dir.y));
        let a = d.length_squared();
        let b = -f.dot(d);
        let r2 = self.radius * self.radius;
        let l = a * f + b * d;
        super::sphere::stable_roots(a, b, a * a * r2 - l.length_squared(), f.length_squared() - r2)
    }
}

impl ShapeOps for Cylinder {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let (t0, t1) = self.roots(ray)?;
        for t in [t0, t1] {
            if t > 0.0 && t < t_max {
                let z = ray.origin.z + t * ray.dir.z;
                if z >= self.z_min && z <= self.z_max {
                    return Some(RawHit { t, prim: 0, b: Vec2::ZERO });
                }
            }
        }
        None
    }

    /// The point re-projected onto the tube; uv as pbrt-v4 maps a cylinder:
    /// `u = φ/2π` (φ from +x towards +y), `v = (z − z_min)/(z_max − z_min)`.
    fn surface(&self, ray: &Ray, hit: &RawHit, uv: bool) -> LocalHit {
        let p = ray.at(hit.t);
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let n = if rho > 0.0 { Vec3::new(p.x / rho, p.y / rho, 0.0) } else { Vec3::X };
        let p = Vec3::new(n.x * self.radius, n.y * self.radius, p.z.clamp(self.z_min, self.z_max));
        let uv = if uv {
            let phi = n.y.atan2(n.x).rem_euclid(TAU);
            Vec2::new(phi / TAU, (p.z - self.z_min) / (self.z_max - self.z_min))
        } else {
            Vec2::ZERO
        };
        LocalHit { t: hit.t, p, n, ns: n, uv, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(Vec3::new(-self.radius, -self.radius, self.z_min), Vec3::new(self.radius, self.radius, self.z_max))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tube() -> Cylinder {
        Cylinder { radius: 1.0, z_min: -1.0, z_max: 2.0 }
    }

    #[test]
    fn outside_inside_and_past_the_ends() {
        let c = tube();
        let h = c.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 0.5), Vec3::X), f32::INFINITY).unwrap();
        assert_eq!((h.t, h.p, h.n), (4.0, Vec3::new(-1.0, 0.0, 0.5), -Vec3::X));
        assert!((h.uv - Vec2::new(0.5, 0.5)).length() < 1e-6, "{}", h.uv);
        // From inside the far wall, its normal still pointing away from the axis.
        let h = c.intersect(&Ray::new(Vec3::new(0.0, 0.0, 0.0), Vec3::Y * 2.0), f32::INFINITY).unwrap();
        assert_eq!((h.t, h.n), (0.5, Vec3::Y));
        // Above the top, the near wall missed, the open end lets it through.
        assert!(c.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 3.0), Vec3::X), f32::INFINITY).is_none());
        // Through the open top into the inside of the far wall.
        let slant = Ray::new(Vec3::new(0.0, 0.0, 2.5), Vec3::new(1.0, 0.0, -1.0));
        let h = c.intersect(&slant, f32::INFINITY).unwrap();
        assert!((h.p - Vec3::new(1.0, 0.0, 1.5)).length() < 1e-6 && h.n == Vec3::X, "{h:?}");
        // Along the axis: never.
        assert!(c.intersect(&Ray::new(Vec3::ZERO, Vec3::Z), f32::INFINITY).is_none());
        assert!(c.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 0.5), Vec3::X), 3.9).is_none());
    }

    #[test]
    fn a_distant_thin_cylinder_is_accurate() {
        let c = Cylinder { radius: 0.01, z_min: -1.0, z_max: 1.0 };
        let h = c.intersect(&Ray::new(Vec3::new(-1.0e4, 0.0, 0.0), Vec3::X), f32::INFINITY).unwrap();
        assert!((h.t - (1.0e4 - 0.01)).abs() < 2e-3, "{}", h.t);
    }
}
