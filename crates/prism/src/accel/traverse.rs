//! Traversal: closest hit near-first, any hit leaves-first. Both are
//! generic over the node test ([`NodeRay`]) so the AVX2 one is the same loop.

use super::bvh::Bvh;
use super::node::{LEAF, WIDTH};
use super::node_test::{NodeRay, SimdRay};
use super::stack::{Stack, prefetch, prefetch_bytes};
use crate::math::Ray;

impl Bvh {
    /// Closest-hit traversal, near children first. `test(position, t_max)`
    /// tests the primitive at `position` of [`Bvh::prims`] and returns its hit
    /// distance if closer than `t_max`; traversal then shrinks `t_max`.
    /// Returns the final `t_max`.
    #[inline]
    pub fn traverse(&self, ray: &Ray, t_max: f32, mut test: impl FnMut(u32, f32) -> Option<f32>) -> f32 {
        self.traverse_leaves(ray, t_max, |first, count, mut t_max| {
            let mut hit = None;
            for p in first..first + count {
                if let Some(t) = test(p, t_max) {
                    t_max = t_max.min(t);
                    hit = Some(t_max);
                }
            }
            hit
        })
    }

    /// [`Bvh::traverse`] a leaf at a time: `test(first, count, t_max)` tests
    /// the primitives at positions `first .. first + count` and returns the
    /// closest hit distance found below `t_max`, if any.
    #[inline]
    pub fn traverse_leaves(&self, ray: &Ray, t_max: f32, test: impl FnMut(u32, u32, f32) -> Option<f32>) -> f32 {
        self.traverse_leaves_with::<SimdRay>(ray, t_max, test)
    }

    /// [`Bvh::traverse_leaves`] with the node test `R`.
    #[inline(always)]
    pub(crate) fn traverse_leaves_with<R: NodeRay>(
        &self,
        ray: &Ray,
        mut t_max: f32,
        mut test: impl FnMut(u32, u32, f32) -> Option<f32>,
    ) -> f32 {
        if self.nodes.is_empty() {
            return t_max;
        }
        let r = R::new(ray);
        // Pending entries: (child as in BvhNode::child, leaf count, entry distance).
        let mut stack = Stack::<(u32, u32, f32)>::new();
        let mut next = Some((0u32, 0u32));
        loop {
            // Test leaves as they come, descend into the nearest child and
            // keep the others, far to near, for later.
            while let Some((entry, count)) = next.take() {
                if entry & LEAF != 0 {
                    if let Some(t) = test(entry & !LEAF, count, t_max) {
                        t_max = t_max.min(t);
                    }
                    break;
                }
                let node = &self.nodes[entry as usize];
                // The children's indices, in the node's last cache line, are
                // read once the test is done: ask for them with the boxes.
                prefetch_bytes(node.child.as_ptr(), 1);
                let (mut mask, tn) = r.hit(node, t_max);
                if mask == 0 {
                    break;
                }
                if mask & (mask - 1) == 0 {
                    let k = mask.trailing_zeros() as usize;
                    next = Some((node.child[k], node.count[k]));
                    continue;
                }
                let k0 = mask.trailing_zeros() as usize;
                let rest = mask & (mask - 1);
                if rest & (rest - 1) == 0 {
                    // Two children, the most common case: the nearer now, the
                    // other on the stack (of equal distances the higher lane
                    // first, as the sort below orders them).
                    let k1 = rest.trailing_zeros() as usize;
                    let (near, far) = if tn[k0] < tn[k1] { (k0, k1) } else { (k1, k0) };
                    let c = node.child[far];
                    if c & LEAF == 0 {
                        prefetch(&self.nodes[c as usize]);
                    }
                    stack.push1((c, node.count[far], tn[far]));
                    next = Some((node.child[near], node.count[near]));
                    continue;
                }
                let mut kids = [(0u32, 0u32, 0.0f32); WIDTH];
                let mut n = 0;
                while mask != 0 {
                    let k = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    kids[n] = (node.child[k], node.count[k], tn[k]);
                    n += 1;
                }
                sort_far_to_near(&mut kids[..n]);
                // The far children wait on the stack: fetch their nodes meanwhile.
                for &(c, _, _) in &kids[..n - 1] {
                    if c & LEAF == 0 {
                        prefetch(&self.nodes[c as usize]);
                    }
                }
                // The nearest is taken now.
                stack.push(&kids, n - 1);
                next = Some((kids[n - 1].0, kids[n - 1].1));
            }
            // Pop the nearest pending entry that may still be closer than t_max.
            loop {
                let Some((entry, count, t_near)) = stack.pop() else { return t_max };
                if t_near <= t_max {
                    next = Some((entry, count));
                    break;
                }
            }
        }
    }

    /// Any-hit traversal for shadow rays: stops at the first primitive for
    /// which `test(position)` is true.
    #[inline]
    pub fn any(&self, ray: &Ray, t_max: f32, mut test: impl FnMut(u32) -> bool) -> bool {
        self.any_leaf(ray, t_max, |first, count| (first..first + count).any(&mut test))
    }

    /// [`Bvh::any`] a leaf at a time: `test(first, count)` says whether one of
    /// the primitives at positions `first .. first + count` is hit.
    #[inline]
    pub fn any_leaf(&self, ray: &Ray, t_max: f32, test: impl FnMut(u32, u32) -> bool) -> bool {
        self.any_leaf_with::<SimdRay>(ray, t_max, test)
    }

    /// [`Bvh::any_leaf`] with the node test `R`.
    #[inline(always)]
    pub(crate) fn any_leaf_with<R: NodeRay>(
        &self,
        ray: &Ray,
        t_max: f32,
        mut test: impl FnMut(u32, u32) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let r = R::new(ray);
        let mut stack = Stack::<u32>::new();
        let mut node = 0u32;
        loop {
            let n = &self.nodes[node as usize];
            prefetch_bytes(n.child.as_ptr(), 1);
            let (mut mask, _) = r.hit(n, t_max);
            // Leaves first (they may end the search), then descend into one
            // inner child and keep the others.
            let mut inner = [0u32; WIDTH];
            let mut k_inner = 0;
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let c = n.child[k];
                if c & LEAF != 0 {
                    if test(c & !LEAF, n.count[k]) {
                        return true;
                    }
                } else {
                    inner[k_inner] = c;
                    k_inner += 1;
                }
            }
            if k_inner > 0 {
                stack.push(&inner, k_inner - 1);
                node = inner[k_inner - 1];
                continue;
            }
            match stack.pop() {
                Some(n) => node = n,
                None => return false,
            }
        }
    }
}

#[inline(always)]
fn sort_far_to_near(v: &mut [(u32, u32, f32)]) {
    // At most WIDTH entries: insertion sort by decreasing distance.
    for i in 1..v.len() {
        let mut j = i;
        while j > 0 && v[j - 1].2 < v[j].2 {
            v.swap(j - 1, j);
            j -= 1;
        }
    }
}
