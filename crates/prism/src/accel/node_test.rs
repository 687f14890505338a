//! The portable node test: a ray's slab test against four boxes at a time.

use super::node::{BvhNode, GROUPS, WIDTH};
use crate::math::{Ray, Vec3};
use glam::{BVec4A, Vec4};

/// A ray prepared to test the boxes of a node.
pub(crate) trait NodeRay {
    /// Prepares `ray`.
    fn new(ray: &Ray) -> Self;
    /// Which of the node's boxes the ray enters before `t_max` (bit k for
    /// lane k), and the entry distance of each lane.
    fn hit(&self, n: &BvhNode, t_max: f32) -> (u32, [f32; WIDTH]);
}

/// A ray prepared for SIMD slab tests, four boxes at a time: the portable test.
pub(crate) struct SimdRay {
    ox: Vec4,
    oy: Vec4,
    oz: Vec4,
    ix: Vec4,
    iy: Vec4,
    iz: Vec4,
    /// Some direction component is (numerically) zero: take the careful path.
    flat: bool,
}

/// Below this, a direction component counts as zero: its reciprocal would
/// overflow, and `0 · ∞` would make the slab test NaN.
const FLAT: f32 = 1e-30;

impl NodeRay for SimdRay {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let flat = is_flat(d);
        // Zero components get a zero reciprocal; `hit4_flat` handles those axes.
        let inv = Vec3::select(d.abs().cmplt(Vec3::splat(FLAT)), Vec3::ZERO, d.recip());
        let o = ray.origin;
        Self {
            ox: Vec4::splat(o.x),
            oy: Vec4::splat(o.y),
            oz: Vec4::splat(o.z),
            ix: Vec4::splat(inv.x),
            iy: Vec4::splat(inv.y),
            iz: Vec4::splat(inv.z),
            flat,
        }
    }

    #[inline(always)]
    fn hit(&self, n: &BvhNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        let mut mask = 0;
        let mut near = [0.0; WIDTH];
        for g in 0..GROUPS {
            let (m, t) = if self.flat { self.hit4_flat(n, g, t_max) } else { self.hit4(n, g, t_max) };
            mask |= m << (4 * g);
            near[4 * g..4 * g + 4].copy_from_slice(&t.to_array());
        }
        (mask, near)
    }
}

/// Whether some component of direction `d` is (numerically) zero, so that
/// slab tests must take the careful path.
#[inline(always)]
pub(crate) fn is_flat(d: Vec3) -> bool {
    d.abs().cmplt(Vec3::splat(FLAT)).any()
}

impl SimdRay {
    /// Group `g` of four lanes.
    #[inline(always)]
    fn hit4(&self, n: &BvhNode, g: usize, t_max: f32) -> (u32, Vec4) {
        let x0 = (n.min_x[g] - self.ox) * self.ix;
        let x1 = (n.max_x[g] - self.ox) * self.ix;
        let y0 = (n.min_y[g] - self.oy) * self.iy;
        let y1 = (n.max_y[g] - self.oy) * self.iy;
        let z0 = (n.min_z[g] - self.oz) * self.iz;
        let z1 = (n.max_z[g] - self.oz) * self.iz;
        let near = x0.min(x1).max(y0.min(y1)).max(z0.min(z1)).max(Vec4::ZERO);
        let far = x0.max(x1).min(y0.max(y1)).min(z0.max(z1)).min(Vec4::splat(t_max));
        finish(n.min_x[g], n.max_x[g], near, far)
    }

    /// The same for a ray parallel to some slab: along such an axis it is
    /// inside the slab (boundaries included) for all t, or never.
    #[inline(never)]
    fn hit4_flat(&self, n: &BvhNode, g: usize, t_max: f32) -> (u32, Vec4) {
        let axes = [
            (n.min_x[g], n.max_x[g], self.ox, self.ix),
            (n.min_y[g], n.max_y[g], self.oy, self.iy),
            (n.min_z[g], n.max_z[g], self.oz, self.iz),
        ];
        let mut near = Vec4::ZERO;
        let mut far = Vec4::splat(t_max);
        for (lo, hi, o, inv) in axes {
            if inv == Vec4::ZERO {
                let inside = o.cmpge(lo) & o.cmple(hi);
                far = Vec4::select(inside, far, Vec4::splat(f32::NEG_INFINITY));
            } else {
                let (t0, t1) = ((lo - o) * inv, (hi - o) * inv);
                near = near.max(t0.min(t1));
                far = far.min(t0.max(t1));
            }
        }
        finish(n.min_x[g], n.max_x[g], near, far)
    }
}

/// The lanes entered, from entry and exit distances. The far bound is widened
/// by a few ulps (conservative for boxes that are flat or coincide with a
/// primitive); unused lanes hold an inverted box (min > max) and are masked.
#[inline(always)]
fn finish(min_x: Vec4, max_x: Vec4, near: Vec4, far: Vec4) -> (u32, Vec4) {
    let hit: BVec4A = near.cmple(far * (1.0 + 4.0 * f32::EPSILON)) & min_x.cmple(max_x);
    (hit.bitmask(), near)
}
