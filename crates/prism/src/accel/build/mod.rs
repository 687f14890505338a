//! Building a [`Bvh`]: the binary binned-SAH tree ([`binned`]), then its
//! collapse into wide nodes at least SAH cost ([`collapse`]).

pub(super) mod binned;
mod collapse;

use super::bvh::Bvh;
use super::node::{BvhNode, empty_node};
use crate::math::{Bounds3, Vec3};
use binned::{BinaryNode, TRAVERSAL_COST};
use collapse::{Collapse, Leaves, flatten, set_lane};
use std::time::Instant;

thread_local! {
    /// BVHs built on this thread, and the primitives they were built over.
    static BUILT: std::cell::Cell<(u64, u64)> = const { std::cell::Cell::new((0, 0)) };
}

impl Bvh {
    /// How many BVHs this thread has built so far, and over how many
    /// primitives in all: what a test reads before and after a step to show
    /// that the step built no mesh's BVH (an edit of a built scene).
    pub fn built_on_this_thread() -> (u64, u64) {
        BUILT.with(|b| b.get())
    }

    /// Builds over `bounds[i]` for each primitive `i` (in parallel for large inputs).
    pub fn build(bounds: &[Bounds3]) -> Self {
        Self::build_blocks(bounds, 1)
    }

    /// [`Bvh::build`] for primitives tested `block` at a time: every leaf
    /// starts at a multiple of `block` in [`Bvh::prims`] (the gaps hold
    /// [`PAD`](crate::accel::PAD)), and the SAH counts a leaf's cost in whole blocks.
    pub fn build_blocks(bounds: &[Bounds3], block: usize) -> Self {
        let start = Instant::now();
        BUILT.with(|b| b.set((b.get().0 + 1, b.get().1 + bounds.len() as u64)));
        let block = block.max(1);
        let mut bvh = Bvh::default();
        if bounds.is_empty() {
            return bvh;
        }
        let centroids: Vec<Vec3> = bounds.iter().map(Bounds3::centroid).collect();
        let mut order: Vec<u32> = (0..bounds.len() as u32).collect();
        let root = binned::build(&mut order, bounds, &centroids, block);
        bvh.bounds = root.bounds();
        let area = bvh.bounds.half_area();
        bvh.stats.sah_cost = sah(&root, area);
        bvh.nodes.reserve(bounds.len() / 2 + 1);
        bvh.prims.reserve(bounds.len() + bounds.len() / 4);
        let mut leaves = Leaves { order: &order, prims: &mut bvh.prims, block, count: 0 };
        let depth = match root {
            // A single leaf still gets a node, so traversal has one shape.
            BinaryNode::Leaf { .. } => {
                let mut n = empty_node();
                set_lane(&mut n, 0, &root, &mut leaves);
                bvh.nodes.push(n);
                1
            }
            BinaryNode::Inner { .. } => {
                bvh.nodes.push(empty_node());
                let collapse = Collapse::new(&root, block);
                flatten(&mut bvh.nodes, 0, &root, &collapse, &mut leaves)
            }
        };
        bvh.stats.leaves = leaves.count.max(1);
        bvh.stats.prims = bounds.len();
        bvh.stats.nodes = bvh.nodes.len();
        bvh.stats.depth = depth;
        bvh.stats.bytes = bvh.nodes.len() * std::mem::size_of::<BvhNode>() + bvh.prims.len() * 4;
        bvh.stats.build_time = start.elapsed();
        bvh
    }
}

/// SAH cost of the binary tree, relative to the root's area.
fn sah(t: &BinaryNode, root_area: f32) -> f32 {
    let rel = if root_area > 0.0 { t.bounds().half_area() / root_area } else { 1.0 };
    match t {
        BinaryNode::Leaf { count, .. } => rel * *count as f32,
        BinaryNode::Inner { kids, .. } => rel * TRAVERSAL_COST + sah(&kids[0], root_area) + sah(&kids[1], root_area),
    }
}
