//! Infinite plane through a point with a normal.

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3, basis};

/// The plane `(p − point)·normal = 0`. Its uv are the coordinates of the hit
/// point along two tangents, in scene units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane.
    pub point: Vec3,
    /// Unit normal; the front side.
    pub normal: Vec3,
}

impl ShapeOps for Plane {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let denom = ray.dir.dot(self.normal);
        if denom == 0.0 {
            return None; // parallel: in the plane or beside it, never a single hit
        }
        let t = (self.point - ray.origin).dot(self.normal) / denom;
        (t > 0.0 && t < t_max).then_some(RawHit { t, prim: 0, b: Vec2::ZERO })
    }

    fn surface(&self, ray: &Ray, hit: &RawHit, _uv: bool) -> LocalHit {
        let t = hit.t;
        let mut p = ray.at(t);
        p -= self.normal * (p - self.point).dot(self.normal);
        let (s, r) = basis(self.normal);
        let d = p - self.point;
        LocalHit { t, p, n: self.normal, ns: self.normal, uv: Vec2::new(d.dot(s), d.dot(r)), prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        // Axis-aligned planes get a flat box; others are unbounded.
        let n = self.normal;
        let mut b = Bounds3 { min: Vec3::NEG_INFINITY, max: Vec3::INFINITY };
        for axis in 0..3 {
            if n[axis].abs() == 1.0 {
                b.min[axis] = self.point[axis];
                b.max[axis] = self.point[axis];
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: Plane = Plane { point: Vec3::ZERO, normal: Vec3::Y };

    #[test]
    fn hit_from_above_and_below() {
        let h = P.intersect(&Ray::new(Vec3::new(1.0, 2.0, 3.0), -Vec3::Y), f32::INFINITY).unwrap();
        assert_eq!((h.t, h.p), (2.0, Vec3::new(1.0, 0.0, 3.0)));
        let h = P.intersect(&Ray::new(Vec3::new(0.0, -1.0, 0.0), Vec3::Y), f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
    }

    #[test]
    fn parallel_and_behind_miss() {
        assert!(P.intersect(&Ray::new(Vec3::Y, Vec3::X), f32::INFINITY).is_none());
        assert!(P.intersect(&Ray::new(Vec3::ZERO, Vec3::X), f32::INFINITY).is_none());
        assert!(P.intersect(&Ray::new(Vec3::Y, Vec3::Y), f32::INFINITY).is_none());
    }

    #[test]
    fn grazing_hit_lies_on_the_plane() {
        let d = Vec3::new(1.0, -1e-4, 0.0).normalize();
        let h = P.intersect(&Ray::new(Vec3::new(0.0, 1e-3, 0.0), d), f32::INFINITY).unwrap();
        assert_eq!(h.p.y, 0.0);
    }
}
