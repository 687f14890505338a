//! Axis-aligned box (in object space; a transform turns it).

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3};

/// The box `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Cuboid {
    /// The outward unit normal of face `tag` (`2·axis + at_max`, the tag its
    /// hits carry in [`RawHit::prim`]).
    #[inline(always)]
    pub(crate) fn face_normal(tag: u32) -> Vec3 {
        let mut n = Vec3::ZERO;
        n[(tag / 2) as usize] = if tag % 2 == 1 { 1.0 } else { -1.0 };
        n
    }
}

impl ShapeOps for Cuboid {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let inv = ray.dir.recip();
        let ta = (self.min - ray.origin) * inv;
        let tb = (self.max - ray.origin) * inv;
        let (tn, tf) = (ta.min(tb), ta.max(tb));
        let (mut t_near, mut near_axis) = (f32::NEG_INFINITY, 0);
        let (mut t_far, mut far_axis) = (f32::INFINITY, 0);
        for a in 0..3 {
            if ray.dir[a] == 0.0 {
                // Parallel to this slab: inside it or never.
                if ray.origin[a] < self.min[a] || ray.origin[a] > self.max[a] {
                    return None;
                }
                continue;
            }
            if tn[a] > t_near {
                (t_near, near_axis) = (tn[a], a);
            }
            if tf[a] < t_far {
                (t_far, far_axis) = (tf[a], a);
            }
        }
        if t_near > t_far {
            return None;
        }
        let (t, axis) = if t_near > 0.0 { (t_near, near_axis) } else { (t_far, far_axis) };
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        // Which face: the one at the slab boundary the ray crosses at t.
        let to_max = if t == t_near { ray.dir[axis] < 0.0 } else { ray.dir[axis] > 0.0 };
        Some(RawHit { t, prim: axis as u32 * 2 + to_max as u32, b: Vec2::ZERO })
    }

    fn surface(&self, ray: &Ray, hit: &RawHit, _uv: bool) -> LocalHit {
        let (t, axis, to_max) = (hit.t, (hit.prim / 2) as usize, hit.prim % 2 == 1);
        let mut p = ray.at(t).clamp(self.min, self.max);
        p[axis] = if to_max { self.max[axis] } else { self.min[axis] };
        let n = Self::face_normal(hit.prim);
        let rel = (p - self.min) / (self.max - self.min);
        let uv = match axis {
            0 => Vec2::new(rel.z, rel.y),
            1 => Vec2::new(rel.x, rel.z),
            _ => Vec2::new(rel.x, rel.y),
        };
        LocalHit { t, p, n, ns: n, uv, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(self.min, self.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const B: Cuboid = Cuboid { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };

    #[test]
    fn hits_each_face_with_outward_normal() {
        for axis in 0..3 {
            for s in [-1.0f32, 1.0] {
                let mut o = Vec3::ZERO;
                o[axis] = 5.0 * s;
                let side = (Vec3::ONE - o.abs().signum()) * 0.1;
                let h = B.intersect(&Ray::new(o + side, -o.normalize()), f32::INFINITY).unwrap();
                let mut n = Vec3::ZERO;
                n[axis] = s;
                assert_eq!(h.n, n);
                assert_eq!(h.t, 4.0);
                assert_eq!(h.p[axis], s);
            }
        }
    }

    #[test]
    fn inside_hits_far_face() {
        let h = B.intersect(&Ray::new(Vec3::ZERO, Vec3::Y), f32::INFINITY).unwrap();
        assert_eq!((h.t, h.n), (1.0, Vec3::Y));
    }

    #[test]
    fn miss_behind_parallel_and_edge() {
        assert!(B.intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::Z), f32::INFINITY).is_none());
        assert!(B.intersect(&Ray::new(Vec3::new(0.0, 2.0, -5.0), Vec3::Z), f32::INFINITY).is_none());
        // Along an edge: boundaries are inside.
        assert!(B.intersect(&Ray::new(Vec3::new(1.0, 1.0, -5.0), Vec3::Z), f32::INFINITY).is_some());
    }
}
