//! A wide BVH ([`WIDTH`] = 8 children per node) in a flat node array: built
//! as a binary binned-SAH tree, then collapsed at least SAH cost
//! ([`Collapse`]) so every node holds up to [`WIDTH`] children whose boxes
//! are tested at once with SIMD.

use super::build::{self, TRAVERSAL_COST, Tmp};
use crate::math::{Bounds3, Ray, Vec3};
use glam::{BVec4A, Vec4};
use std::mem::MaybeUninit;
use std::time::{Duration, Instant};

/// Children of a node: their boxes as SIMD lanes per coordinate, and for each
/// lane either a child node index or, with [`LEAF`] set, a leaf whose
/// primitives are `first .. first + count` in [`Bvh::prims`] order.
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
const GROUPS: usize = WIDTH / 4;

/// Tags a lane of [`BvhNode::child`] as a leaf.
pub const LEAF: u32 = 1 << 31;
/// An unused lane.
pub const EMPTY: u32 = u32::MAX;
/// A position of [`Bvh::prims`] between leaves that holds no primitive.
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
    /// leaves of a [`Bvh::build_blocks`] build, [`PAD`] entries.
    pub prims: Vec<u32>,
    bounds: Bounds3,
    stats: BvhStats,
}

impl Bvh {
    /// Builds over `bounds[i]` for each primitive `i` (in parallel for large inputs).
    pub fn build(bounds: &[Bounds3]) -> Self {
        Self::build_blocks(bounds, 1)
    }

    /// [`Bvh::build`] for primitives tested `block` at a time: every leaf
    /// starts at a multiple of `block` in [`Bvh::prims`] (the gaps hold
    /// [`PAD`]), and the SAH counts a leaf's cost in whole blocks.
    pub fn build_blocks(bounds: &[Bounds3], block: usize) -> Self {
        let start = Instant::now();
        let block = block.max(1);
        let mut bvh = Bvh::default();
        if bounds.is_empty() {
            return bvh;
        }
        let centroids: Vec<Vec3> = bounds.iter().map(Bounds3::centroid).collect();
        let mut order: Vec<u32> = (0..bounds.len() as u32).collect();
        let root = build::build(&mut order, bounds, &centroids, block);
        bvh.bounds = root.bounds();
        let area = bvh.bounds.half_area();
        bvh.stats.sah_cost = sah(&root, area);
        bvh.nodes.reserve(bounds.len() / 2 + 1);
        bvh.prims.reserve(bounds.len() + bounds.len() / 4);
        let mut leaves = Leaves { order: &order, prims: &mut bvh.prims, block, count: 0 };
        let depth = match root {
            // A single leaf still gets a node, so traversal has one shape.
            Tmp::Leaf { .. } => {
                let mut n = empty_node();
                set_lane(&mut n, 0, &root, &mut leaves);
                bvh.nodes.push(n);
                1
            }
            Tmp::Inner { .. } => {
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

    /// Bounds of the whole hierarchy.
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    /// Build statistics.
    pub fn stats(&self) -> BvhStats {
        self.stats
    }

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

    /// Checks the structural invariants: every primitive appears exactly once,
    /// every child box lies inside its parent's lane box and contains its
    /// primitives, nothing is deeper than the traversal stack allows.
    pub fn validate(&self, bounds: &[Bounds3]) -> Result<(), String> {
        let listed = self.prims.iter().filter(|&&p| p != PAD).count();
        if bounds.len() != listed {
            return Err(format!("{} primitives, {listed} in the order", bounds.len()));
        }
        if bounds.is_empty() {
            return if self.nodes.is_empty() { Ok(()) } else { Err("nodes without primitives".into()) };
        }
        let mut seen = vec![false; bounds.len()];
        let mut stack = vec![(0usize, self.bounds, 0usize)];
        while let Some((i, parent, depth)) = stack.pop() {
            if depth * (WIDTH - 1) + 2 * WIDTH > STACK {
                return Err(format!("node {i} deeper than the traversal stack"));
            }
            let n = self.nodes.get(i).ok_or(format!("node {i} out of range"))?;
            for k in 0..WIDTH {
                let c = n.child[k];
                if c == EMPTY {
                    continue;
                }
                let lb = n.lane_bounds(k);
                if !parent.contains(&lb) {
                    return Err(format!("node {i} lane {k} outside its parent"));
                }
                if c & LEAF != 0 {
                    let first = (c & !LEAF) as usize;
                    let range = first..first + n.count[k] as usize;
                    for &p in self.prims.get(range).ok_or("leaf out of range")? {
                        if p == PAD {
                            return Err(format!("padding inside a leaf (node {i} lane {k})"));
                        }
                        let p = p as usize;
                        if std::mem::replace(&mut seen[p], true) {
                            return Err(format!("primitive {p} in two leaves"));
                        }
                        if !lb.contains(&bounds[p]) {
                            return Err(format!("primitive {p} outside its leaf (node {i} lane {k})"));
                        }
                    }
                } else {
                    stack.push((c as usize, lb, depth + 1));
                }
            }
        }
        match seen.iter().position(|s| !s) {
            Some(p) => Err(format!("primitive {p} missing")),
            None => Ok(()),
        }
    }
}

/// Traversal stack entries: the binary depth cap (60) collapses to at most
/// 60 / log2(WIDTH) levels, each leaving at most WIDTH − 1 pending siblings,
/// plus room for the fixed-size push of WIDTH.
const STACK: usize = (WIDTH - 1) * (60 / WIDTH.trailing_zeros() as usize) + 2 * WIDTH;

/// Asks for the cache lines of `bytes` bytes at `p`.
#[inline(always)]
pub(crate) fn prefetch_bytes<T>(p: *const T, bytes: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let p = p.cast::<i8>();
        // SAFETY: a prefetch never faults, whatever the address.
        #[allow(unsafe_code)]
        unsafe {
            for line in (0..bytes).step_by(64) {
                _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(line));
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (p, bytes);
}

/// Asks for a node's cache lines ahead of its test.
#[inline(always)]
fn prefetch(n: &BvhNode) {
    prefetch_bytes(n, std::mem::size_of::<BvhNode>());
}

/// A traversal stack. Not zeroed when made: a zeroed one would cost every
/// ray a memset of its whole size (about 2 KiB for closest-hit entries).
struct Stack<T> {
    items: [MaybeUninit<T>; STACK],
    len: usize,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    fn new() -> Self {
        Self { items: [const { MaybeUninit::uninit() }; STACK], len: 0 }
    }

    /// Pushes the first `n` entries of `block`. The whole block is written (a
    /// fixed-size copy, no memcpy call), so the entry after the last pushed
    /// one may be read by the caller from `block` instead.
    #[inline(always)]
    fn push(&mut self, block: &[T; WIDTH], n: usize) {
        let top: &mut [MaybeUninit<T>; WIDTH] =
            (&mut self.items[self.len..self.len + WIDTH]).try_into().expect("stack has room");
        *top = block.map(MaybeUninit::new);
        self.len += n;
    }

    /// Pushes one entry.
    #[inline(always)]
    fn push1(&mut self, item: T) {
        self.items[self.len] = MaybeUninit::new(item);
        self.len += 1;
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<T> {
        self.len = self.len.checked_sub(1)?;
        // SAFETY: `push` wrote every position below `len`, and `len` only
        // grows by `push`.
        #[allow(unsafe_code)]
        Some(unsafe { self.items[self.len].assume_init() })
    }
}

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

pub(super) fn empty_node() -> BvhNode {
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

/// Where leaves go as they are written: their primitives, from the build's
/// order, appended to the final order at block boundaries.
struct Leaves<'a> {
    order: &'a [u32],
    prims: &'a mut Vec<u32>,
    block: usize,
    count: usize,
}

fn set_lane(n: &mut BvhNode, k: usize, t: &Tmp, leaves: &mut Leaves) {
    n.set_lane_bounds(k, t.bounds());
    if let Tmp::Leaf { start, count, .. } = t {
        let prims = &mut *leaves.prims;
        prims.resize(prims.len().next_multiple_of(leaves.block), PAD);
        n.child[k] = prims.len() as u32 | LEAF;
        n.count[k] = *count;
        prims.extend_from_slice(&leaves.order[*start as usize..(*start + *count) as usize]);
        leaves.count += 1;
    }
}

/// The SAH cost, for the collapse, of subtrees in lanes: per binary node, the
/// cheapest way to spread it over at most `k` lanes of a wide node
/// (`d[k - 1]`), and its cost as one lane (`lane`). A leaf lane costs its area
/// times its blocks' tests, an inner lane its area times [`TRAVERSAL_COST`]
/// plus its own best spread over [`WIDTH`] lanes (Ylitie et al. 2017, with the
/// binary tree's leaves kept).
struct Collapse {
    d: [f32; WIDTH],
    lane: f32,
    kids: Option<Box<[Collapse; 2]>>,
}

/// The cost of giving `j` of `k` lanes to the first child `c[0]` and the
/// rest to `c[1]`.
#[inline(always)]
fn split_cost(c: &[Collapse; 2], k: usize, j: usize) -> f32 {
    c[0].d[j - 1] + c[1].d[k - j - 1]
}

impl Collapse {
    fn new(t: &Tmp, block: usize) -> Self {
        let area = t.bounds().half_area();
        match t {
            Tmp::Leaf { count, .. } => {
                let lane = area * build::leaf_cost(*count, block as u32);
                Self { d: [lane; WIDTH], lane, kids: None }
            }
            Tmp::Inner { kids, .. } => {
                let c = [Self::new(&kids[0], block), Self::new(&kids[1], block)];
                let spread = |k: usize| (1..k).map(|j| split_cost(&c, k, j)).fold(f32::INFINITY, f32::min);
                let lane = area * TRAVERSAL_COST + spread(WIDTH);
                let mut d = [lane; WIDTH];
                for k in 2..=WIDTH {
                    d[k - 1] = lane.min(spread(k)).min(d[k - 2]);
                }
                Self { d, lane, kids: Some(Box::new(c)) }
            }
        }
    }

    /// The children of `t` spread over at most `k` lanes at least cost,
    /// appended to `lanes` with their tables.
    fn spread<'a>(&'a self, t: &'a Tmp, k: usize, lanes: &mut Vec<(&'a Tmp, &'a Collapse)>) {
        let (Tmp::Inner { kids, .. }, Some(c)) = (t, &self.kids) else {
            unreachable!("spread is called on inner nodes")
        };
        let j = (1..k).min_by(|&x, &y| split_cost(c, k, x).total_cmp(&split_cost(c, k, y))).expect("k is at least 2");
        c[0].place(&kids[0], j, lanes);
        c[1].place(&kids[1], k - j, lanes);
    }

    /// `t` in at most `k` lanes: as one lane, or spread.
    fn place<'a>(&'a self, t: &'a Tmp, k: usize, lanes: &mut Vec<(&'a Tmp, &'a Collapse)>) {
        if k == 1 || self.kids.is_none() || self.d[k - 1] >= self.lane {
            lanes.push((t, self));
        } else {
            // The best spread over at most k lanes may use fewer.
            let k = (2..=k).find(|&i| self.d[i - 1] == self.d[k - 1]).expect("k itself qualifies");
            self.spread(t, k, lanes);
        }
    }
}

/// Writes the wide node `at` for binary inner node `t`: its children are the
/// lanes of the least-cost spread of `t` over [`WIDTH`] lanes ([`Collapse`]).
/// Returns the depth below.
fn flatten(nodes: &mut Vec<BvhNode>, at: usize, t: &Tmp, c: &Collapse, leaves: &mut Leaves) -> usize {
    let mut lanes = Vec::with_capacity(WIDTH);
    c.spread(t, WIDTH, &mut lanes);
    let mut node = empty_node();
    let mut depth = 1;
    let mut pending = Vec::new();
    for (k, &(lane, table)) in lanes.iter().enumerate() {
        set_lane(&mut node, k, lane, leaves);
        if let Tmp::Inner { .. } = lane {
            node.child[k] = nodes.len() as u32 + pending.len() as u32;
            pending.push((lane, table));
        }
    }
    // Children are allocated contiguously, then filled depth-first.
    let base = nodes.len();
    nodes.extend(std::iter::repeat_n(empty_node(), pending.len()));
    nodes[at] = node;
    for (j, (lane, table)) in pending.into_iter().enumerate() {
        depth = depth.max(1 + flatten(nodes, base + j, lane, table, leaves));
    }
    depth
}

/// SAH cost of the binary tree, relative to the root's area.
fn sah(t: &Tmp, root_area: f32) -> f32 {
    let rel = if root_area > 0.0 { t.bounds().half_area() / root_area } else { 1.0 };
    match t {
        Tmp::Leaf { count, .. } => rel * *count as f32,
        Tmp::Inner { kids, .. } => rel * TRAVERSAL_COST + sah(&kids[0], root_area) + sah(&kids[1], root_area),
    }
}

#[cfg(test)]
mod tests {
    use super::super::build::MAX_LEAF;
    use super::*;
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
