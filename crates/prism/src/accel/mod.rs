//! Acceleration structures. The BVH knows only boxes: it is built from a slice
//! of [`Bounds3`](crate::math::Bounds3) and traversed with a closure that tests
//! primitives, so one structure serves mesh triangles and scene objects.

//!
//! One job per file: [`node`](BvhNode) layout, `build` (binned SAH, then the
//! wide collapse), `traverse`, the traversal `stack`, `validate`, the node
//! tests (`node_test`, portable; `avx2`), and [`FaceSet`], the accelerator of
//! scenes too small for a BVH.

#[cfg(target_arch = "x86_64")]
mod avx2;
mod build;
mod bvh;
mod face_set;
mod node;
mod node_test;
mod stack;
mod traverse;
mod validate;

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::Avx2Ray;
pub use bvh::{Bvh, BvhStats};
pub use face_set::FaceSet;
pub(crate) use face_set::{faces as planar_faces, mesh_triangles};
pub use node::{BvhNode, EMPTY, LEAF, PAD, WIDTH};
pub(crate) use node_test::{NodeRay, SimdRay};
pub(crate) use stack::prefetch_bytes;

/// Whether `ray` takes the AVX2 node test ([`Avx2Ray`]): the CPU has it
/// ([`avx2`]) and no component of the direction is (numerically) zero.
#[inline(always)]
pub(crate) fn avx2_ray(ray: &crate::math::Ray) -> bool {
    avx2() && !node_test::is_flat(ray.dir)
}

/// Whether this CPU runs the AVX2 node test ([`Avx2Ray`]): it has AVX2 and
/// FMA (every AVX2 CPU made so far has both); callers that use it compile
/// their traversal with `#[target_feature(enable = "avx2,fma")]`.
#[inline(always)]
pub(crate) fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
