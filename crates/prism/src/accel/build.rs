//! Binned SAH construction of a binary hierarchy, parallel over subtrees.

use crate::math::{Bounds3, Vec3};

/// Bins per axis for the SAH sweep.
const BINS: usize = 16;
/// Leaves hold at most this many primitives (unless the depth cap forces more).
pub(crate) const MAX_LEAF: usize = 4;
/// Cost of a traversal step relative to one primitive test.
pub(crate) const TRAVERSAL_COST: f32 = 2.0;
/// Binary depth cap, so traversal stacks never overflow whatever the input.
const MAX_DEPTH: usize = 60;
/// Subtrees larger than this are built on another thread.
const PARALLEL_MIN: usize = 4096;

/// A node of the temporary binary tree.
pub(crate) enum Tmp {
    /// `count` primitives from `start` in the primitive order.
    Leaf { bb: Bounds3, start: u32, count: u32 },
    /// Two subtrees.
    Inner { bb: Bounds3, kids: Box<[Tmp; 2]> },
}

impl Tmp {
    pub(crate) fn bounds(&self) -> Bounds3 {
        match self {
            Tmp::Leaf { bb, .. } | Tmp::Inner { bb, .. } => *bb,
        }
    }
}

/// Builds the binary tree over `prims` (a permutation of primitive indices,
/// reordered in place into leaf order).
pub(crate) fn build(prims: &mut [u32], bounds: &[Bounds3], centroids: &[Vec3]) -> Tmp {
    node(prims, 0, bounds, centroids, 0)
}

fn node(prims: &mut [u32], offset: usize, bounds: &[Bounds3], centroids: &[Vec3], depth: usize) -> Tmp {
    let (bb, cb) = prims.iter().fold((Bounds3::EMPTY, Bounds3::EMPTY), |(b, c), &i| {
        (b.union(bounds[i as usize]), c.grow(centroids[i as usize]))
    });
    let n = prims.len();
    let leaf = || Tmp::Leaf { bb, start: offset as u32, count: n as u32 };
    if prims.len() <= 1 || depth >= MAX_DEPTH {
        return leaf();
    }
    let Some(mid) = split(prims, bounds, centroids, &bb, &cb) else {
        return leaf();
    };
    let (l, r) = prims.split_at_mut(mid);
    let (a, b) = if l.len().min(r.len()) >= PARALLEL_MIN {
        rayon::join(
            || node(l, offset, bounds, centroids, depth + 1),
            || node(r, offset + mid, bounds, centroids, depth + 1),
        )
    } else {
        (node(l, offset, bounds, centroids, depth + 1), node(r, offset + mid, bounds, centroids, depth + 1))
    };
    Tmp::Inner { bb, kids: Box::new([a, b]) }
}

/// Chooses a split by binned SAH and partitions `prims`; `None` makes a leaf.
fn split(prims: &mut [u32], bounds: &[Bounds3], centroids: &[Vec3], bb: &Bounds3, cb: &Bounds3) -> Option<usize> {
    let ext = cb.extent();
    let usable = ext.cmpgt(Vec3::ZERO) & ext.is_finite_mask();
    if !usable.any() {
        return if prims.len() > MAX_LEAF { Some(prims.len() / 2) } else { None };
    }
    let scale = Vec3::select(usable, Vec3::splat(BINS as f32) / ext, Vec3::ZERO);
    // One pass bins every primitive on all three axes at once.
    let mut bin_box = [[Bounds3::EMPTY; BINS]; 3];
    let mut bin_cnt = [[0u32; BINS]; 3];
    for &i in prims.iter() {
        let b = bins(centroids[i as usize], cb.min, scale);
        let bb = bounds[i as usize];
        for axis in 0..3 {
            bin_box[axis][b[axis]] = bin_box[axis][b[axis]].union(bb);
            bin_cnt[axis][b[axis]] += 1;
        }
    }
    let mut best: Option<(f32, usize, usize)> = None; // (cost, axis, last bin on the left)
    for axis in 0..3 {
        if !usable.test(axis) {
            continue;
        }
        let (bin_box, bin_cnt) = (&bin_box[axis], &bin_cnt[axis]);
        let mut right_cost = [0.0f32; BINS];
        let (mut acc, mut n) = (Bounds3::EMPTY, 0u32);
        for b in (1..BINS).rev() {
            acc = acc.union(bin_box[b]);
            n += bin_cnt[b];
            right_cost[b] = acc.half_area() * n as f32;
        }
        let (mut acc, mut n) = (Bounds3::EMPTY, 0u32);
        for b in 0..BINS - 1 {
            acc = acc.union(bin_box[b]);
            n += bin_cnt[b];
            let cost = acc.half_area() * n as f32 + right_cost[b + 1];
            if n > 0 && (n as usize) < prims.len() && best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let area = bb.half_area();
    let leaf_cost = prims.len() as f32;
    match best {
        Some((cost, axis, bin)) => {
            let split_cost = TRAVERSAL_COST + if area > 0.0 { cost / area } else { 0.0 };
            if prims.len() <= MAX_LEAF && split_cost >= leaf_cost {
                return None;
            }
            Some(partition(prims, |i| bins(centroids[i as usize], cb.min, scale)[axis] <= bin))
        }
        // No split separates anything (all centroids in one bin): halve.
        None if prims.len() > MAX_LEAF => Some(prims.len() / 2),
        None => None,
    }
}

/// The bin of a centroid on each axis.
#[inline(always)]
fn bins(c: Vec3, min: Vec3, scale: Vec3) -> [usize; 3] {
    let b = ((c - min) * scale).as_uvec3().min(glam::UVec3::splat(BINS as u32 - 1));
    [b.x as usize, b.y as usize, b.z as usize]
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
