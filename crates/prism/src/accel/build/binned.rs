//! Binned SAH construction of a binary hierarchy, parallel over subtrees.

use crate::math::{Bounds3, Vec3};
use rayon::prelude::*;

/// Bins per axis for the SAH sweep.
const BINS: usize = 16;
/// Leaves hold at most this many primitives (unless the depth cap forces more).
pub(crate) const MAX_LEAF: usize = 8;
/// Cost of a traversal step relative to one primitive test. 5 since leaves
/// are tested four triangles at a time (3 before): on the dragon it traces as
/// fast or slightly faster (within the machine's noise), with 25 % fewer
/// nodes, 53.1 instead of 57.5 bytes per triangle for the whole mesh.
pub(crate) const TRAVERSAL_COST: f32 = 5.0;
/// Binary depth cap, so traversal stacks never overflow whatever the input.
const MAX_DEPTH: usize = 60;
/// Subtrees larger than this are built on another thread.
const PARALLEL_MIN: usize = 4096;
/// Nodes with more primitives than this bin them in parallel chunks.
const PARALLEL_BIN: usize = 1 << 16;

/// A node of the temporary binary tree.
pub(crate) enum BinaryNode {
    /// `count` primitives from `start` in the primitive order.
    Leaf { bb: Bounds3, start: u32, count: u32 },
    /// Two subtrees.
    Inner { bb: Bounds3, kids: Box<[BinaryNode; 2]> },
}

impl BinaryNode {
    pub(crate) fn bounds(&self) -> Bounds3 {
        match self {
            BinaryNode::Leaf { bb, .. } | BinaryNode::Inner { bb, .. } => *bb,
        }
    }
}

/// Builds the binary tree over `prims` (a permutation of primitive indices,
/// reordered in place into leaf order). The SAH counts a leaf's primitives
/// in whole blocks of `block` (they are tested that many at a time).
pub(crate) fn build(prims: &mut [u32], bounds: &[Bounds3], centroids: &[Vec3], block: usize) -> BinaryNode {
    let (bb, cb) = fold(prims, bounds, centroids);
    let input = Input { bounds, centroids, block: block as u32 };
    node(prims, 0, (bb, cb), &input, 0)
}

/// What every step of the build reads.
struct Input<'a> {
    bounds: &'a [Bounds3],
    centroids: &'a [Vec3],
    block: u32,
}

impl Input<'_> {
    /// The SAH's cost of testing `n` primitives.
    #[inline(always)]
    fn leaf_cost(&self, n: u32) -> f32 {
        leaf_cost(n, self.block)
    }
}

/// The SAH's cost of testing `n` primitives tested `block` at a time: whole blocks.
#[inline(always)]
pub(crate) fn leaf_cost(n: u32, block: u32) -> f32 {
    n.next_multiple_of(block) as f32
}

/// Bounds of the primitives and of their centroids.
fn fold(prims: &[u32], bounds: &[Bounds3], centroids: &[Vec3]) -> (Bounds3, Bounds3) {
    let one = |p: &[u32]| {
        p.iter().fold((Bounds3::EMPTY, Bounds3::EMPTY), |(b, c), &i| {
            (b.union(bounds[i as usize]), c.grow(centroids[i as usize]))
        })
    };
    if prims.len() < PARALLEL_BIN {
        return one(prims);
    }
    prims
        .par_chunks(PARALLEL_BIN / 4)
        .map(one)
        .reduce(|| (Bounds3::EMPTY, Bounds3::EMPTY), |a, b| (a.0.union(b.0), a.1.union(b.1)))
}

fn node(prims: &mut [u32], offset: usize, (bb, cb): (Bounds3, Bounds3), input: &Input, depth: usize) -> BinaryNode {
    let (bounds, centroids) = (input.bounds, input.centroids);
    let n = prims.len();
    let leaf = || BinaryNode::Leaf { bb, start: offset as u32, count: n as u32 };
    if n <= 1 || depth >= MAX_DEPTH {
        return leaf();
    }
    let Some((mid, kid_bounds)) = split(prims, input, &bb, &cb) else {
        return leaf();
    };
    let (l, r) = prims.split_at_mut(mid);
    let [lb, rb] = kid_bounds.unwrap_or_else(|| [fold(l, bounds, centroids), fold(r, bounds, centroids)]);
    let (a, b) = if l.len().min(r.len()) >= PARALLEL_MIN {
        rayon::join(|| node(l, offset, lb, input, depth + 1), || node(r, offset + mid, rb, input, depth + 1))
    } else {
        (node(l, offset, lb, input, depth + 1), node(r, offset + mid, rb, input, depth + 1))
    };
    BinaryNode::Inner { bb, kids: Box::new([a, b]) }
}

/// Per axis and bin: primitive bounds, centroid bounds, count.
type Bins = [[(Bounds3, Bounds3, u32); BINS]; 3];

const EMPTY_BIN: (Bounds3, Bounds3, u32) = (Bounds3::EMPTY, Bounds3::EMPTY, 0);

fn bin_all(prims: &[u32], bounds: &[Bounds3], centroids: &[Vec3], min: Vec3, scale: Vec3) -> Bins {
    let one = |p: &[u32]| {
        let mut bins = [[EMPTY_BIN; BINS]; 3];
        for &i in p {
            let c = centroids[i as usize];
            let b = bin_index(c, min, scale);
            let bb = bounds[i as usize];
            for axis in 0..3 {
                let e = &mut bins[axis][b[axis]];
                *e = (e.0.union(bb), e.1.grow(c), e.2 + 1);
            }
        }
        bins
    };
    if prims.len() < PARALLEL_BIN {
        return one(prims);
    }
    prims.par_chunks(PARALLEL_BIN / 4).map(one).reduce(
        || [[EMPTY_BIN; BINS]; 3],
        |mut a, b| {
            for (ra, rb) in a.iter_mut().zip(b.iter()) {
                for (x, y) in ra.iter_mut().zip(rb.iter()) {
                    *x = (x.0.union(y.0), x.1.union(y.1), x.2 + y.2);
                }
            }
            a
        },
    )
}

/// Chooses a split by binned SAH and partitions `prims`. `None` makes a leaf;
/// otherwise the split position and, when known from the bins, the children's
/// primitive and centroid bounds.
#[allow(clippy::type_complexity)]
fn split(
    prims: &mut [u32],
    input: &Input,
    bb: &Bounds3,
    cb: &Bounds3,
) -> Option<(usize, Option<[(Bounds3, Bounds3); 2]>)> {
    let (bounds, centroids) = (input.bounds, input.centroids);
    let halve = |prims: &[u32]| (prims.len() > MAX_LEAF).then_some((prims.len() / 2, None));
    let ext = cb.extent();
    let usable = ext.cmpgt(Vec3::ZERO) & ext.is_finite_mask();
    if !usable.any() {
        return halve(prims);
    }
    let scale = Vec3::select(usable, Vec3::splat(BINS as f32) / ext, Vec3::ZERO);
    let bins = bin_all(prims, bounds, centroids, cb.min, scale);
    let mut best: Option<(f32, usize, usize)> = None; // (cost, axis, last bin on the left)
    for (axis, bins) in bins.iter().enumerate() {
        if !usable.test(axis) {
            continue;
        }
        let mut right_cost = [0.0f32; BINS];
        let (mut acc, mut n) = (Bounds3::EMPTY, 0u32);
        for b in (1..BINS).rev() {
            acc = acc.union(bins[b].0);
            n += bins[b].2;
            right_cost[b] = acc.half_area() * input.leaf_cost(n);
        }
        let (mut acc, mut n) = (Bounds3::EMPTY, 0u32);
        for b in 0..BINS - 1 {
            acc = acc.union(bins[b].0);
            n += bins[b].2;
            let cost = acc.half_area() * input.leaf_cost(n) + right_cost[b + 1];
            if n > 0 && (n as usize) < prims.len() && best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let Some((cost, axis, bin)) = best else {
        // No split separates anything (all centroids in one bin): halve.
        return halve(prims);
    };
    let area = bb.half_area();
    let split_cost = TRAVERSAL_COST + if area > 0.0 { cost / area } else { 0.0 };
    if prims.len() <= MAX_LEAF && split_cost >= input.leaf_cost(prims.len() as u32) {
        return None;
    }
    let side = |range: std::ops::Range<usize>| {
        bins[axis][range].iter().fold((Bounds3::EMPTY, Bounds3::EMPTY), |a, b| (a.0.union(b.0), a.1.union(b.1)))
    };
    let kids = [side(0..bin + 1), side(bin + 1..BINS)];
    let (min, scale) = (cb.min[axis], scale[axis]);
    let limit = (BINS - 1) as f32;
    let mid = partition(prims, |i| ((centroids[i as usize][axis] - min) * scale).min(limit) as usize <= bin);
    Some((mid, Some(kids)))
}

/// The bin of a centroid on each axis.
#[inline(always)]
fn bin_index(c: Vec3, min: Vec3, scale: Vec3) -> [usize; 3] {
    let b = ((c - min) * scale).min(Vec3::splat(BINS as f32 - 1.0)).to_array();
    [b[0] as usize, b[1] as usize, b[2] as usize]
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
