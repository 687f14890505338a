//! The BVH's structural invariants, checked (tests and `prism bench`).

use super::bvh::Bvh;
use super::node::{EMPTY, LEAF, PAD, WIDTH};
use super::stack::STACK;
use crate::math::Bounds3;

impl Bvh {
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
