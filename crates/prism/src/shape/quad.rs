//! Parallelogram `origin + u·edge_u + v·edge_v`, `u, v ∈ [0, 1]`.

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Transform, Vec2, Vec3};

/// A finite parallelogram; its front side is `edge_u × edge_v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    /// One corner.
    pub origin: Vec3,
    /// First edge from `origin` (uv `u` runs along it).
    pub edge_u: Vec3,
    /// Second edge from `origin` (uv `v` runs along it).
    pub edge_v: Vec3,
}

impl Quad {
    /// The unit normal `edge_u × edge_v`, or `None` for a degenerate quad.
    pub fn normal(&self) -> Option<Vec3> {
        self.edge_u.cross(self.edge_v).try_normalize()
    }

    /// The point at parameters `(u, v)`.
    #[inline(always)]
    pub(crate) fn point(&self, uv: Vec2) -> Vec3 {
        self.origin + uv.x * self.edge_u + uv.y * self.edge_v
    }

    /// The unit normal of the front side, as [`ShapeOps::surface`] gives it
    /// (NaN for a degenerate quad, which the scene refuses).
    #[inline(always)]
    pub(crate) fn unit_normal(&self) -> Vec3 {
        self.edge_u.cross(self.edge_v).normalize()
    }

    /// The same parallelogram under `t` (an affine map keeps parallelograms
    /// and their `(u, v)` parameters); the identity leaves it as it is.
    pub fn transformed(&self, t: &Transform) -> Quad {
        if t.is_identity() {
            return *self;
        }
        Quad { origin: t.point(self.origin), edge_u: t.vector(self.edge_u), edge_v: t.vector(self.edge_v) }
    }
}

/// The vectors whose dot products with `p − origin` give a point's `(u, v)`
/// on the plane of edges `eu`, `ev` (normal `n = eu × ev`): `ev × n / |n|²`
/// and `n × eu / |n|²`. The SIMD test of `shape::planar` precomputes them
/// with this same function, so both give the same bits.
#[inline(always)]
pub(crate) fn duals(eu: Vec3, ev: Vec3, n: Vec3) -> [Vec3; 2] {
    let len2 = n.length_squared();
    [ev.cross(n) / len2, n.cross(eu) / len2]
}

impl ShapeOps for Quad {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let n = self.edge_u.cross(self.edge_v);
        let denom = n.dot(ray.dir);
        if denom == 0.0 {
            return None;
        }
        let t = n.dot(self.origin - ray.origin) / denom;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let q = ray.at(t) - self.origin;
        let [du, dv] = duals(self.edge_u, self.edge_v, n);
        let (u, v) = (du.dot(q), dv.dot(q));
        // Boundaries belong to the quad, so two quads sharing an edge leave no gap.
        if !((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)) {
            return None;
        }
        Some(RawHit { t, prim: 0, b: Vec2::new(u, v) })
    }

    fn surface(&self, _ray: &Ray, hit: &RawHit, _uv: bool) -> LocalHit {
        let n = self.unit_normal();
        LocalHit { t: hit.t, p: self.point(hit.b), n, ns: n, uv: hit.b, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(self.origin, self.origin + self.edge_u)
            .grow(self.origin + self.edge_v)
            .grow(self.origin + self.edge_u + self.edge_v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const Q: Quad = Quad { origin: Vec3::ZERO, edge_u: Vec3::X, edge_v: Vec3::new(0.0, 0.0, -1.0) };

    #[test]
    fn hit_inside_with_uv() {
        let h = Q.intersect(&Ray::new(Vec3::new(0.25, 1.0, -0.75), -Vec3::Y), f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.uv, Vec2::new(0.25, 0.75));
        assert_eq!(h.n, Vec3::Y);
    }

    #[test]
    fn edges_and_corners_hit_outside_misses() {
        for (x, z) in [(0.0, -0.5), (1.0, -0.5), (0.5, 0.0), (0.5, -1.0), (0.0, 0.0), (1.0, -1.0)] {
            assert!(Q.intersect(&Ray::new(Vec3::new(x, 1.0, z), -Vec3::Y), f32::INFINITY).is_some(), "{x} {z}");
        }
        for (x, z) in [(-0.01, -0.5), (1.01, -0.5), (0.5, 0.01), (0.5, -1.01)] {
            assert!(Q.intersect(&Ray::new(Vec3::new(x, 1.0, z), -Vec3::Y), f32::INFINITY).is_none(), "{x} {z}");
        }
    }

    #[test]
    fn parallel_misses() {
        assert!(Q.intersect(&Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z), f32::INFINITY).is_none());
    }
}
