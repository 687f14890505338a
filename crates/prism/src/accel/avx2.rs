//! The node test with AVX2: all eight boxes of a [`BvhNode`] in one 256-bit
//! lane set, the slab planes picked by the ray's direction signs.
//!
//! Only reached through [`super::avx2`], after the CPU was found to have AVX2;
//! callers compile their loop with `#[target_feature(enable = "avx2")]` so the
//! intrinsics inline. Masks and distances equal [`SimdRay`]'s bit for bit:
//! for a direction component `d ≠ 0` the near plane is the lower one when
//! `d > 0`, so `(lo − o)/d ≤ (hi − o)/d` and picking it equals taking the minimum.

#![allow(unsafe_code)]

use super::bvh::{BvhNode, NodeRay, SimdRay, WIDTH, is_flat};
use crate::math::Ray;
use std::arch::x86_64::{
    __m256, _CMP_LE_OQ, _mm256_cmp_ps, _mm256_loadu_ps, _mm256_max_ps, _mm256_min_ps, _mm256_movemask_ps,
    _mm256_mul_ps, _mm256_set1_ps, _mm256_setzero_ps, _mm256_storeu_ps, _mm256_sub_ps,
};
use std::mem::offset_of;

const _: () = assert!(WIDTH == 8, "one AVX register holds one coordinate of every lane");

/// A ray prepared for the AVX2 node test.
pub(crate) struct Avx2Ray {
    origin: [__m256; 3],
    inv: [__m256; 3],
    /// Byte offsets in a node of the near and far planes' coordinates per axis.
    near: [usize; 3],
    far: [usize; 3],
    /// The portable test, for rays parallel to some slab (only those).
    portable: Option<SimdRay>,
}

impl NodeRay for Avx2Ray {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        debug_assert!(super::avx2());
        let d = ray.dir;
        let portable = is_flat(d).then(|| SimdRay::new(ray));
        let planes = [
            (d.x, offset_of!(BvhNode, min_x), offset_of!(BvhNode, max_x)),
            (d.y, offset_of!(BvhNode, min_y), offset_of!(BvhNode, max_y)),
            (d.z, offset_of!(BvhNode, min_z), offset_of!(BvhNode, max_z)),
        ];
        let near = planes.map(|(d, lo, hi)| if d >= 0.0 { lo } else { hi });
        let far = planes.map(|(d, lo, hi)| if d >= 0.0 { hi } else { lo });
        let inv = d.recip();
        // SAFETY: the CPU has AVX (checked by whoever chose this test).
        unsafe {
            Self {
                origin: [_mm256_set1_ps(ray.origin.x), _mm256_set1_ps(ray.origin.y), _mm256_set1_ps(ray.origin.z)],
                inv: [_mm256_set1_ps(inv.x), _mm256_set1_ps(inv.y), _mm256_set1_ps(inv.z)],
                near,
                far,
                portable,
            }
        }
    }

    #[inline(always)]
    fn hit(&self, n: &BvhNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        if let Some(p) = &self.portable {
            return p.hit(n, t_max);
        }
        let base = (n as *const BvhNode).cast::<u8>();
        // SAFETY: the CPU has AVX; every offset names an [f32; 8] field of `n`.
        unsafe {
            let plane = |off: usize, axis: usize| {
                _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(base.add(off).cast()), self.origin[axis]), self.inv[axis])
            };
            let (nx, ny, nz) = (plane(self.near[0], 0), plane(self.near[1], 1), plane(self.near[2], 2));
            let (fx, fy, fz) = (plane(self.far[0], 0), plane(self.far[1], 1), plane(self.far[2], 2));
            let near = _mm256_max_ps(_mm256_max_ps(_mm256_max_ps(nx, ny), nz), _mm256_setzero_ps());
            let far = _mm256_min_ps(_mm256_min_ps(_mm256_min_ps(fx, fy), fz), _mm256_set1_ps(t_max));
            // Widened by a few ulps exactly as `finish` does. Unused lanes hold
            // an inverted box, so their near plane is +∞ and their far −∞.
            let far = _mm256_mul_ps(far, _mm256_set1_ps(1.0 + 4.0 * f32::EPSILON));
            let mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(near, far)) as u32;
            let mut t = [0.0; WIDTH];
            _mm256_storeu_ps(t.as_mut_ptr(), near);
            (mask, t)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::Bvh;
    use crate::math::{Bounds3, Vec3};
    use crate::testing::Lcg;

    #[test]
    fn agrees_with_the_portable_test_bit_for_bit() {
        if !crate::accel::avx2() {
            eprintln!("this CPU has no AVX2: nothing to compare");
            return;
        }
        let mut rng = Lcg(3);
        // Boxes of all sizes, some flat, some sharing a face with the ray.
        let bounds: Vec<Bounds3> = (0..3000)
            .map(|i| {
                let c = rng.v() * 3.0;
                let mut e = Vec3::new(rng.unit(), rng.unit(), rng.unit()) * 0.5;
                if i % 7 == 0 {
                    e.y = 0.0;
                }
                Bounds3::new(c - e, c + e)
            })
            .collect();
        let bvh = Bvh::build(&bounds);
        let (mut lanes, mut hits) = (0, 0);
        for i in 0..4000 {
            let mut d = rng.v();
            // Directions with a zero component take the portable path; tiny
            // ones the AVX one.
            match i % 10 {
                0 => d.x = 0.0,
                1 => d.z = 1e-20,
                _ => {}
            }
            let ray = Ray::new(rng.v() * 4.0, d);
            let (a, b) = (SimdRay::new(&ray), Avx2Ray::new(&ray));
            for node in &bvh.nodes {
                for t_max in [f32::INFINITY, 2.0 * rng.unit()] {
                    let (ma, ta) = a.hit(node, t_max);
                    let (mb, tb) = b.hit(node, t_max);
                    assert_eq!(ma, mb, "ray {ray:?} node {node:?}");
                    for k in (0..WIDTH).filter(|k| ma & (1 << k) != 0) {
                        assert_eq!(ta[k].to_bits(), tb[k].to_bits());
                        hits += 1;
                    }
                    lanes += WIDTH;
                }
            }
        }
        assert!(hits > lanes / 200, "{hits} of {lanes} lanes hit: too few to compare");
    }
}
