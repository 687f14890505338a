//! The binary tree collapsed into wide nodes at least SAH cost (Ylitie et
//! al. 2017, with the binary tree's leaves kept).

use super::binned::{self, BinaryNode, TRAVERSAL_COST};
use crate::accel::node::{BvhNode, LEAF, PAD, WIDTH, empty_node};

/// Where leaves go as they are written: their primitives, from the build's
/// order, appended to the final order at block boundaries.
pub(super) struct Leaves<'a> {
    pub(super) order: &'a [u32],
    pub(super) prims: &'a mut Vec<u32>,
    pub(super) block: usize,
    pub(super) count: usize,
}

pub(super) fn set_lane(n: &mut BvhNode, k: usize, t: &BinaryNode, leaves: &mut Leaves) {
    n.set_lane_bounds(k, t.bounds());
    if let BinaryNode::Leaf { start, count, .. } = t {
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
pub(super) struct Collapse {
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
    pub(super) fn new(t: &BinaryNode, block: usize) -> Self {
        let area = t.bounds().half_area();
        match t {
            BinaryNode::Leaf { count, .. } => {
                let lane = area * binned::leaf_cost(*count, block as u32);
                Self { d: [lane; WIDTH], lane, kids: None }
            }
            BinaryNode::Inner { kids, .. } => {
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
    fn spread<'a>(&'a self, t: &'a BinaryNode, k: usize, lanes: &mut Vec<(&'a BinaryNode, &'a Collapse)>) {
        let (BinaryNode::Inner { kids, .. }, Some(c)) = (t, &self.kids) else {
            unreachable!("spread is called on inner nodes")
        };
        let j = (1..k).min_by(|&x, &y| split_cost(c, k, x).total_cmp(&split_cost(c, k, y))).expect("k is at least 2");
        c[0].place(&kids[0], j, lanes);
        c[1].place(&kids[1], k - j, lanes);
    }

    /// `t` in at most `k` lanes: as one lane, or spread.
    fn place<'a>(&'a self, t: &'a BinaryNode, k: usize, lanes: &mut Vec<(&'a BinaryNode, &'a Collapse)>) {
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
pub(super) fn flatten(nodes: &mut Vec<BvhNode>, at: usize, t: &BinaryNode, c: &Collapse, leaves: &mut Leaves) -> usize {
    let mut lanes = Vec::with_capacity(WIDTH);
    c.spread(t, WIDTH, &mut lanes);
    let mut node = empty_node();
    let mut depth = 1;
    let mut pending = Vec::new();
    for (k, &(lane, table)) in lanes.iter().enumerate() {
        set_lane(&mut node, k, lane, leaves);
        if let BinaryNode::Inner { .. } = lane {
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
