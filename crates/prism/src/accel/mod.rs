//! Acceleration structures. The BVH knows only boxes: it is built from a slice
//! of [`Bounds3`](crate::math::Bounds3) and traversed with a closure that tests
//! primitives, so one structure serves mesh triangles and scene objects.

mod build;
mod bvh;

pub use bvh::{Bvh, BvhNode, BvhStats, EMPTY, LEAF, WIDTH};
