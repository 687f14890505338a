//! Triangle by Cramer's rule (Möller–Trumbore) with barycentric bounds.
//!
//! This is the course's formulation: solve `o + t·d = (1−u−v)·p0 + u·p1 + v·p2`
//! for `(t, u, v)` by Cramer's rule and accept `u ≥ 0, v ≥ 0, u + v ≤ 1`. The
//! bounds are inclusive, so a ray through an edge or a vertex hits. It is not
//! watertight in floating point (a ray exactly on a shared edge can, rarely, be
//! rejected by both neighbours after rounding); Prism 0.1 uses it for its clarity
//! and for small inline meshes, and a watertight test replaces it for CAD-scale meshes.

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3};

/// A triangle `p0 p1 p2`; its front side is `(p1 − p0) × (p2 − p0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// The three vertices.
    pub p: [Vec3; 3],
}

/// `(t, u, v)` of the hit of `ray` with triangle `p0 p1 p2` in `(0, t_max)`.
#[inline]
pub fn intersect_triangle(ray: &Ray, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<(f32, f32, f32)> {
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pv = ray.dir.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None; // parallel to the plane, or degenerate
    }
    let inv = 1.0 / det;
    let s = ray.origin - p0;
    let u = s.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0 && t < t_max).then_some((t, u, v))
}

impl ShapeOps for Triangle {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let [p0, p1, p2] = self.p;
        let (t, u, v) = intersect_triangle(ray, p0, p1, p2, t_max)?;
        Some(RawHit { t, prim: 0, b: Vec2::new(u, v) })
    }

    fn surface(&self, _ray: &Ray, hit: &RawHit, _uv: bool) -> LocalHit {
        let [p0, p1, p2] = self.p;
        let (t, u, v) = (hit.t, hit.b.x, hit.b.y);
        let n = (p1 - p0).cross(p2 - p0).normalize();
        let p = (1.0 - u - v) * p0 + u * p1 + v * p2;
        LocalHit { t, p, n, ns: n, uv: hit.b, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(self.p[0], self.p[1]).grow(self.p[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Triangle = Triangle { p: [Vec3::ZERO, Vec3::X, Vec3::Y] };

    fn shoot(x: f32, y: f32) -> Option<LocalHit> {
        T.intersect(&Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z), f32::INFINITY)
    }

    #[test]
    fn interior_hit_has_barycentrics() {
        let h = shoot(0.25, 0.5).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.uv, Vec2::new(0.25, 0.5));
        assert_eq!(h.n, Vec3::Z);
        assert_eq!(h.p, Vec3::new(0.25, 0.5, 0.0));
    }

    #[test]
    fn edges_and_vertices_hit() {
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)] {
            assert!(shoot(x, y).is_some(), "({x}, {y})");
        }
    }

    #[test]
    fn outside_misses() {
        for (x, y) in [(-0.01, 0.5), (0.5, -0.01), (0.51, 0.5), (2.0, 2.0)] {
            assert!(shoot(x, y).is_none(), "({x}, {y})");
        }
    }

    #[test]
    fn parallel_behind_and_degenerate_miss() {
        assert!(T.intersect(&Ray::new(Vec3::new(0.2, 0.2, 0.0), Vec3::X), f32::INFINITY).is_none());
        assert!(T.intersect(&Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::Z), f32::INFINITY).is_none());
        let flat = Triangle { p: [Vec3::ZERO, Vec3::X, Vec3::X * 2.0] };
        assert!(flat.intersect(&Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z), f32::INFINITY).is_none());
    }

    #[test]
    fn back_face_hits_too() {
        let h = T.intersect(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z), f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
    }
}
