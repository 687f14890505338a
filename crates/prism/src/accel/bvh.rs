//! A binary BVH in a flat node array, built with binned SAH.

use crate::math::{Bounds3, Ray, Vec3};

/// One node: its box and either two children (`count == 0`, left child at
/// `first`, right child at `first + 1`) or a leaf of `count` primitives
/// starting at `first` in [`Bvh::prims`]. Packed into 32 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct BvhNode {
    /// Lower corner of everything below.
    pub min: [f32; 3],
    /// First child or first primitive.
    pub first: u32,
    /// Upper corner of everything below.
    pub max: [f32; 3],
    /// Number of primitives; 0 for an inner node.
    pub count: u32,
}

impl BvhNode {
    /// The node's box.
    #[inline(always)]
    pub fn bounds(&self) -> Bounds3 {
        Bounds3 { min: Vec3::from_array(self.min), max: Vec3::from_array(self.max) }
    }

    fn set_bounds(&mut self, b: Bounds3) {
        self.min = b.min.to_array();
        self.max = b.max.to_array();
    }
}

const EMPTY_NODE: BvhNode = BvhNode { min: [0.0; 3], first: 0, max: [0.0; 3], count: 0 };

const _: () = assert!(std::mem::size_of::<BvhNode>() == 32);

/// Bounding volume hierarchy over primitives identified by their index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    /// Nodes; the root is node 0 when not empty.
    pub nodes: Vec<BvhNode>,
    /// Primitive indices in leaf order.
    pub prims: Vec<u32>,
}

const BINS: usize = 16;
const MAX_LEAF: usize = 4;
const TRAVERSAL_COST: f32 = 1.0;
const MAX_DEPTH: usize = 56;

impl Bvh {
    /// Builds over `bounds[i]` for each primitive `i`.
    pub fn build(bounds: &[Bounds3]) -> Self {
        let mut bvh = Bvh { nodes: Vec::with_capacity(2 * bounds.len()), prims: (0..bounds.len() as u32).collect() };
        if bounds.is_empty() {
            return bvh;
        }
        let centroids: Vec<Vec3> = bounds.iter().map(Bounds3::centroid).collect();
        bvh.nodes.push(EMPTY_NODE);
        let mut stack = vec![(0usize, 0usize, bounds.len(), 0usize)];
        while let Some((node, start, end, depth)) = stack.pop() {
            let prims = &mut bvh.prims[start..end];
            let bb = prims.iter().fold(Bounds3::EMPTY, |b, &i| b.union(bounds[i as usize]));
            bvh.nodes[node].set_bounds(bb);
            // Depth is capped so traversal stacks never overflow, whatever the input.
            let split =
                if prims.len() > MAX_LEAF && depth < MAX_DEPTH { split(prims, bounds, &centroids, &bb) } else { None };
            match split {
                Some(mid) => {
                    let left = bvh.nodes.len();
                    bvh.nodes[node].first = left as u32;
                    bvh.nodes.push(EMPTY_NODE);
                    bvh.nodes.push(EMPTY_NODE);
                    stack.push((left + 1, start + mid, end, depth + 1));
                    stack.push((left, start, start + mid, depth + 1));
                }
                None => {
                    bvh.nodes[node].first = start as u32;
                    bvh.nodes[node].count = (end - start) as u32;
                }
            }
        }
        bvh
    }

    /// Bounds of the whole hierarchy.
    pub fn bounds(&self) -> Bounds3 {
        self.nodes.first().map_or(Bounds3::EMPTY, BvhNode::bounds)
    }

    /// Closest-hit traversal, near child first. `test(prim, t_max)` returns the
    /// hit distance of primitive `prim` if it is closer than `t_max`; traversal
    /// shrinks `t_max` to it. Returns the final `t_max`.
    #[inline]
    pub fn traverse(&self, ray: &Ray, mut t_max: f32, mut test: impl FnMut(u32, f32) -> Option<f32>) -> f32 {
        if self.nodes.is_empty() {
            return t_max;
        }
        let inv = ray.dir.recip();
        if self.nodes[0].bounds().hit(ray.origin, inv, t_max).is_none() {
            return t_max;
        }
        let mut stack = [0u32; 64];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                for &p in &self.prims[n.first as usize..(n.first + n.count) as usize] {
                    if let Some(t) = test(p, t_max) {
                        t_max = t_max.min(t);
                    }
                }
            } else {
                let (l, r) = (n.first as usize, n.first as usize + 1);
                let hl = self.nodes[l].bounds().hit(ray.origin, inv, t_max);
                let hr = self.nodes[r].bounds().hit(ray.origin, inv, t_max);
                match (hl, hr) {
                    (Some(a), Some(b)) => {
                        let (near, far) = if a <= b { (l, r) } else { (r, l) };
                        stack[sp] = far as u32;
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = l;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = r;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node that may still be closer than t_max.
            loop {
                if sp == 0 {
                    return t_max;
                }
                sp -= 1;
                let cand = stack[sp] as usize;
                if self.nodes[cand].bounds().hit(ray.origin, inv, t_max).is_some() {
                    node = cand;
                    break;
                }
            }
        }
    }

    /// Any-hit traversal for shadow rays: stops at the first primitive for which
    /// `test(prim)` is true.
    #[inline]
    pub fn any(&self, ray: &Ray, t_max: f32, mut test: impl FnMut(u32) -> bool) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inv = ray.dir.recip();
        let mut stack = [0u32; 64];
        let mut sp = 1usize;
        while sp > 0 {
            sp -= 1;
            let n = &self.nodes[stack[sp] as usize];
            if n.bounds().hit(ray.origin, inv, t_max).is_none() {
                continue;
            }
            if n.count > 0 {
                if self.prims[n.first as usize..(n.first + n.count) as usize].iter().any(|&p| test(p)) {
                    return true;
                }
            } else {
                stack[sp] = n.first;
                stack[sp + 1] = n.first + 1;
                sp += 2;
            }
        }
        false
    }

    /// Checks the structural invariants: every primitive appears exactly once,
    /// every child box lies inside its parent, leaves are within bounds.
    pub fn validate(&self, bounds: &[Bounds3]) -> Result<(), String> {
        if bounds.is_empty() {
            return if self.nodes.is_empty() { Ok(()) } else { Err("nodes without primitives".into()) };
        }
        let mut seen = vec![false; bounds.len()];
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, depth)) = stack.pop() {
            if depth >= 64 {
                return Err(format!("node {i} deeper than the traversal stack"));
            }
            let n = self.nodes.get(i).ok_or(format!("node {i} out of range"))?;
            if n.count > 0 {
                for &p in self.prims.get(n.first as usize..(n.first + n.count) as usize).ok_or("leaf out of range")? {
                    let p = p as usize;
                    if std::mem::replace(&mut seen[p], true) {
                        return Err(format!("primitive {p} in two leaves"));
                    }
                    if !n.bounds().contains(&bounds[p]) {
                        return Err(format!("primitive {p} outside its leaf {i}"));
                    }
                }
            } else {
                for c in [n.first as usize, n.first as usize + 1] {
                    let child = self.nodes.get(c).ok_or(format!("child {c} out of range"))?;
                    if !n.bounds().contains(&child.bounds()) {
                        return Err(format!("child {c} outside parent {i}"));
                    }
                    stack.push((c, depth + 1));
                }
            }
        }
        match seen.iter().position(|s| !s) {
            Some(p) => Err(format!("primitive {p} missing")),
            None => Ok(()),
        }
    }
}

/// Binned SAH split of `prims`; reorders them and returns the split position,
/// or `None` when a leaf is cheaper.
fn split(prims: &mut [u32], bounds: &[Bounds3], centroids: &[Vec3], bb: &Bounds3) -> Option<usize> {
    let cb = prims.iter().fold(Bounds3::EMPTY, |b, &i| b.grow(centroids[i as usize]));
    let ext = cb.extent();
    let mut best: Option<(f32, usize, usize)> = None; // (cost, axis, bin)
    for axis in 0..3 {
        if !(ext[axis] > 0.0) || !ext[axis].is_finite() {
            continue;
        }
        let scale = BINS as f32 / ext[axis];
        let mut bin_box = [Bounds3::EMPTY; BINS];
        let mut bin_cnt = [0usize; BINS];
        for &i in prims.iter() {
            let b = (((centroids[i as usize][axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
            bin_box[b] = bin_box[b].union(bounds[i as usize]);
            bin_cnt[b] += 1;
        }
        let mut right_area = [0.0f32; BINS];
        let mut acc = (Bounds3::EMPTY, 0usize);
        for b in (1..BINS).rev() {
            acc = (acc.0.union(bin_box[b]), acc.1 + bin_cnt[b]);
            right_area[b] = acc.0.half_area() * acc.1 as f32;
        }
        let mut left = (Bounds3::EMPTY, 0usize);
        for b in 0..BINS - 1 {
            left = (left.0.union(bin_box[b]), left.1 + bin_cnt[b]);
            let cost = left.0.half_area() * left.1 as f32 + right_area[b + 1];
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let leaf_cost = prims.len() as f32;
    let parent_area = bb.half_area();
    let mid = match best {
        Some((cost, axis, bin)) if parent_area > 0.0 && TRAVERSAL_COST + cost / parent_area < leaf_cost => {
            let scale = BINS as f32 / ext[axis];
            partition(prims, |i| (((centroids[i as usize][axis] - cb.min[axis]) * scale) as usize).min(BINS - 1) <= bin)
        }
        _ if prims.len() > 4 * MAX_LEAF => {
            // SAH found nothing useful (all centroids equal, say): split in half
            // anyway so leaves stay small.
            prims.len() / 2
        }
        _ => return None,
    };
    (mid > 0 && mid < prims.len()).then_some(mid)
}

fn partition(v: &mut [u32], pred: impl Fn(u32) -> bool) -> usize {
    let mut i = 0;
    for j in 0..v.len() {
        if pred(v[j]) {
            v.swap(i, j);
            i += 1;
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::intersect_triangle;

    struct Lcg(u64);
    impl Lcg {
        fn f(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn v(&mut self) -> Vec3 {
            Vec3::new(self.f(), self.f(), self.f()) * 2.0 - 1.0
        }
    }

    #[test]
    fn matches_brute_force_on_random_triangles() {
        let mut rng = Lcg(7);
        let tris: Vec<[Vec3; 3]> = (0..500)
            .map(|_| {
                let c = rng.v() * 4.0;
                [c + rng.v() * 0.3, c + rng.v() * 0.3, c + rng.v() * 0.3]
            })
            .collect();
        let bounds: Vec<Bounds3> = tris.iter().map(|t| Bounds3::new(t[0], t[1]).grow(t[2])).collect();
        let bvh = Bvh::build(&bounds);
        bvh.validate(&bounds).unwrap();
        for _ in 0..2000 {
            let ray = Ray::new(rng.v() * 6.0, rng.v().normalize());
            let brute = tris
                .iter()
                .filter_map(|t| intersect_triangle(&ray, t[0], t[1], t[2], f32::INFINITY))
                .map(|h| h.0)
                .fold(f32::INFINITY, f32::min);
            let found = bvh.traverse(&ray, f32::INFINITY, |i, tm| {
                let t = &tris[i as usize];
                intersect_triangle(&ray, t[0], t[1], t[2], tm).map(|h| h.0)
            });
            assert_eq!(found, brute);
            let any = bvh.any(&ray, f32::INFINITY, |i| {
                let t = &tris[i as usize];
                intersect_triangle(&ray, t[0], t[1], t[2], f32::INFINITY).is_some()
            });
            assert_eq!(any, brute.is_finite());
        }
    }

    #[test]
    fn identical_boxes_still_build_small_leaves() {
        let bounds = vec![Bounds3::new(Vec3::ZERO, Vec3::ONE); 1000];
        let bvh = Bvh::build(&bounds);
        bvh.validate(&bounds).unwrap();
        assert!(bvh.nodes.iter().all(|n| n.count as usize <= 4 * MAX_LEAF));
    }
}
