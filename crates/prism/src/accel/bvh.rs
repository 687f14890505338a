//! A wide BVH ([`WIDTH`](super::WIDTH) = 8 children per node) in a flat node array: built
//! as a binary binned-SAH tree (`build::binned`), then collapsed at least
//! SAH cost (`build::collapse`) so every node holds up to [`WIDTH`](super::WIDTH) children
//! whose boxes are tested at once with SIMD (`node_test`, `avx2`); traversed
//! near-first for the closest hit and leaves-first for any hit (`traverse`).

use super::node::BvhNode;
use crate::math::Bounds3;
use std::time::Duration;

/// What a build produced, for `prism check --stats` and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BvhStats {
    /// Primitives.
    pub prims: usize,
    /// Wide nodes.
    pub nodes: usize,
    /// Leaves.
    pub leaves: usize,
    /// Depth in wide nodes.
    pub depth: usize,
    /// SAH cost of the binary tree (traversal cost 1 per node, 1 per primitive test).
    pub sah_cost: f32,
    /// Bytes of nodes and the primitive order.
    pub bytes: usize,
    /// Wall time of the build.
    pub build_time: Duration,
}

/// Bounding volume hierarchy over primitives identified by their index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    /// Nodes; the root is node 0 when not empty.
    pub nodes: Vec<BvhNode>,
    /// Primitive indices in leaf order: traversal hands the position in this
    /// array to its callback, `prims[position]` is the primitive. Between
    /// leaves of a [`Bvh::build_blocks`] build, [`PAD`](super::PAD) entries.
    pub prims: Vec<u32>,
    pub(super) bounds: Bounds3,
    pub(super) stats: BvhStats,
}

impl Bvh {
    /// Bounds of the whole hierarchy.
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    /// Build statistics.
    pub fn stats(&self) -> BvhStats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    use super::super::build::binned::MAX_LEAF;
    use super::super::{EMPTY, LEAF, PAD};
    use super::*;
    use crate::math::{Ray, Vec3};
    use crate::shape::intersect_triangle;
    use crate::testing::Lcg;

    /// Random clumps of `n` small triangles.
    fn clumps(rng: &mut Lcg, n: usize) -> Vec<[Vec3; 3]> {
        (0..n)
            .map(|_| {
                let c = rng.v() * 4.0;
                [c + rng.v() * 0.3, c + rng.v() * 0.3, c + rng.v() * 0.3]
            })
            .collect()
    }

    /// Builds over `tris` with leaves aligned to `block` and checks both
    /// queries against brute force on `rays` random rays; returns the BVH.
    fn check(tris: &[[Vec3; 3]], rng: &mut Lcg, rays: usize, block: usize) -> Bvh {
        let bounds: Vec<Bounds3> = tris.iter().map(|t| Bounds3::new(t[0], t[1]).grow(t[2])).collect();
        let bvh = Bvh::build_blocks(&bounds, block);
        bvh.validate(&bounds).unwrap();
        for _ in 0..rays {
            let ray = Ray::new(rng.v() * 6.0, rng.v().normalize());
            let brute = tris
                .iter()
                .filter_map(|t| intersect_triangle(&ray, t[0], t[1], t[2], f32::INFINITY))
                .map(|h| h.0)
                .fold(f32::INFINITY, f32::min);
            let found = bvh.traverse(&ray, f32::INFINITY, |pos, tm| {
                let t = &tris[bvh.prims[pos as usize] as usize];
                intersect_triangle(&ray, t[0], t[1], t[2], tm).map(|h| h.0)
            });
            assert_eq!(found, brute);
            let any = bvh.any(&ray, f32::INFINITY, |pos| {
                let t = &tris[bvh.prims[pos as usize] as usize];
                intersect_triangle(&ray, t[0], t[1], t[2], f32::INFINITY).is_some()
            });
            assert_eq!(any, brute.is_finite());
        }
        bvh
    }

    #[test]
    fn matches_brute_force_on_random_triangles() {
        let mut rng = Lcg(7);
        for n in [1, 2, 3, 5, 17, 500, 20_000] {
            let tris = clumps(&mut rng, n);
            check(&tris, &mut rng, 500, 1);
        }
    }

    #[test]
    fn block_builds_align_leaves_and_find_the_same_hits() {
        let mut rng = Lcg(11);
        for (n, block) in [(1, 4), (7, 4), (300, 4), (5000, 4), (5000, 3)] {
            let tris = clumps(&mut rng, n);
            let bvh = check(&tris, &mut rng, 300, block);
            let leaves: Vec<(u32, u32)> = bvh
                .nodes
                .iter()
                .flat_map(|n| n.child.iter().zip(n.count))
                .filter(|(c, _)| **c != EMPTY && **c & LEAF != 0)
                .map(|(c, k)| (c & !LEAF, k))
                .collect();
            assert_eq!(leaves.len(), bvh.stats().leaves);
            assert!(leaves.iter().all(|(first, _)| first % block as u32 == 0), "{leaves:?}");
            let pads = bvh.prims.iter().filter(|&&p| p == PAD).count();
            assert!(pads < leaves.len() * block, "{pads} padding entries for {} leaves", leaves.len());
        }
    }

    #[test]
    fn identical_boxes_still_build_small_leaves() {
        let bounds = vec![Bounds3::new(Vec3::ZERO, Vec3::ONE); 1000];
        let bvh = Bvh::build(&bounds);
        bvh.validate(&bounds).unwrap();
        assert!(bvh.nodes.iter().flat_map(|n| n.count).all(|c| c as usize <= MAX_LEAF));
        let s = bvh.stats();
        assert_eq!(s.prims, 1000);
        assert!(s.depth >= 3 && s.nodes > 1, "{s:?}");
    }

    #[test]
    fn empty_and_single() {
        let b = Bvh::build(&[]);
        assert!(b.validate(&[]).is_ok());
        assert_eq!(b.traverse(&Ray::new(Vec3::ZERO, Vec3::X), 5.0, |_, _| Some(1.0)), 5.0);
        let one = [Bounds3::new(Vec3::ZERO, Vec3::ONE)];
        let b = Bvh::build(&one);
        b.validate(&one).unwrap();
        assert_eq!(b.traverse(&Ray::new(Vec3::splat(-1.0), Vec3::ONE.normalize()), 5.0, |_, _| Some(1.0)), 1.0);
    }
}
