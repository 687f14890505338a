//! The wide node: [`WIDTH`] children's boxes as SIMD lanes per coordinate.

use crate::math::{Bounds3, Vec3};
use glam::Vec4;

/// Children of a node: their boxes as SIMD lanes per coordinate, and for each
/// lane either a child node index or, with [`LEAF`] set, a leaf whose
/// primitives are `first .. first + count` in [`Bvh::prims`](crate::accel::Bvh::prims) order.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct BvhNode {
    /// Lower corners, x of the children, four lanes per group.
    pub min_x: [Vec4; GROUPS],
    /// Lower corners, y.
    pub min_y: [Vec4; GROUPS],
    /// Lower corners, z.
    pub min_z: [Vec4; GROUPS],
    /// Upper corners, x.
    pub max_x: [Vec4; GROUPS],
    /// Upper corners, y.
    pub max_y: [Vec4; GROUPS],
    /// Upper corners, z.
    pub max_z: [Vec4; GROUPS],
    /// Child node index, or first primitive with [`LEAF`] set; [`EMPTY`] for an unused lane.
    pub child: [u32; WIDTH],
    /// Primitive count of a leaf lane (0 for inner or unused lanes).
    pub count: [u32; WIDTH],
}

/// Children per node (a multiple of 4: SIMD groups of four lanes). Measured
/// on the dragon with leaves of up to 8 triangles and traversal cost 3: 8
/// children trace 3–8 % faster than 4 (leaves of 4, cost 2), build 14 %
/// faster, and the whole mesh takes 57.5 bytes per triangle against 61.7.
pub const WIDTH: usize = 8;
/// SIMD groups of four lanes per node.
pub(crate) const GROUPS: usize = WIDTH / 4;

/// Tags a lane of [`BvhNode::child`] as a leaf.
pub const LEAF: u32 = 1 << 31;
/// An unused lane.
pub const EMPTY: u32 = u32::MAX;
/// A position of [`Bvh::prims`](crate::accel::Bvh::prims) between leaves that holds no primitive.
pub const PAD: u32 = u32::MAX;

const _: () = assert!(std::mem::size_of::<BvhNode>() == 32 * WIDTH);

impl BvhNode {
    /// Sets the box of lane `k`.
    pub(crate) fn set_lane_bounds(&mut self, k: usize, b: Bounds3) {
        let (g, l) = (k / 4, k % 4);
        self.min_x[g][l] = b.min.x;
        self.min_y[g][l] = b.min.y;
        self.min_z[g][l] = b.min.z;
        self.max_x[g][l] = b.max.x;
        self.max_y[g][l] = b.max.y;
        self.max_z[g][l] = b.max.z;
    }

    pub(crate) fn lane_bounds(&self, k: usize) -> Bounds3 {
        Bounds3 {
            min: Vec3::new(self.min_x[k / 4][k % 4], self.min_y[k / 4][k % 4], self.min_z[k / 4][k % 4]),
            max: Vec3::new(self.max_x[k / 4][k % 4], self.max_y[k / 4][k % 4], self.max_z[k / 4][k % 4]),
        }
    }
}

/// A node with every lane unused.
pub(crate) fn empty_node() -> BvhNode {
    // Unused lanes: an inverted box (min > max), which `hit4` masks out.
    let inf = [Vec4::splat(f32::INFINITY); GROUPS];
    let ninf = [Vec4::splat(f32::NEG_INFINITY); GROUPS];
    BvhNode {
        min_x: inf,
        min_y: inf,
        min_z: inf,
        max_x: ninf,
        max_y: ninf,
        max_z: ninf,
        child: [EMPTY; WIDTH],
        count: [0; WIDTH],
    }
}
