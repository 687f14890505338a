//! The node test with AVX2 and FMA: all eight boxes of a [`BvhNode`] in one
//! 256-bit lane set, the slab planes picked by the ray's direction signs, each
//! plane distance one fused multiply–add.
//!
//! Only reached through [`super::avx2_ray`], after the CPU was found to have
//! AVX2 and FMA and the ray to have no zero direction component. Those rays
//! take the portable [`SimdRay`](super::SimdRay) for the whole traversal: its
//! careful path is a call, and a call in the AVX2 loop (which saves no vector
//! register across it) cost 1–4 %. Callers compile their loop with
//! `#[target_feature(enable = "avx2,fma")]` so the intrinsics inline.
//!
//! A plane at `p` is entered at `t = (p − o)·r` (`r = 1/d`), computed as
//! `fma(p, r, −o·r)`: one rounding instead of two, but `o·r` is rounded
//! first, which can move a `t` near zero by about an ulp of `o·r`. So the
//! product is taken one bound away from the side that could lose a box:
//! `o·r` plus `2ε|o·r|` for near planes (they come out smaller), minus it for
//! far planes, whose `r` is also scaled up by `1 + 4ε` (they come out
//! larger, as [`SimdRay`](super::SimdRay)'s widening makes them). The test therefore never
//! misses a box the ray enters before `t_max` (tested against an f64 slab
//! test below); it may enter a few more that it grazes.

#![allow(unsafe_code)]

use super::node::{BvhNode, WIDTH};
use super::node_test::NodeRay;
use crate::math::Ray;
use std::arch::x86_64::{
    __m256, _mm256_castps_si256, _mm256_castsi256_ps, _mm256_cmpgt_epi32, _mm256_fmsub_ps, _mm256_loadu_ps,
    _mm256_max_epi32, _mm256_min_epi32, _mm256_movemask_ps, _mm256_set1_ps, _mm256_setzero_si256, _mm256_storeu_ps,
};
use std::mem::offset_of;

const _: () = assert!(WIDTH == 8, "one AVX register holds one coordinate of every lane");

/// How far the far planes and `t_max` are pushed out, relatively (as [`SimdRay`](super::SimdRay) does).
const WIDEN: f32 = 1.0 + 4.0 * f32::EPSILON;

/// A ray prepared for the AVX2 node test.
pub(crate) struct Avx2Ray {
    /// Per axis, `1/d` for the near plane and `(1/d)·WIDEN` for the far one.
    r_near: [__m256; 3],
    r_far: [__m256; 3],
    /// Per axis, `o·r` rounded up (near planes) and down (far planes) by an ulp bound.
    or_near: [__m256; 3],
    or_far: [__m256; 3],
    /// Byte offsets in a node of the near and far planes' coordinates per axis.
    near: [usize; 3],
    far: [usize; 3],
}

impl NodeRay for Avx2Ray {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        debug_assert!(super::avx2_ray(ray));
        let d = ray.dir;
        let planes = [
            (d.x, offset_of!(BvhNode, min_x), offset_of!(BvhNode, max_x)),
            (d.y, offset_of!(BvhNode, min_y), offset_of!(BvhNode, max_y)),
            (d.z, offset_of!(BvhNode, min_z), offset_of!(BvhNode, max_z)),
        ];
        let near = planes.map(|(d, lo, hi)| if d >= 0.0 { lo } else { hi });
        let far = planes.map(|(d, lo, hi)| if d >= 0.0 { hi } else { lo });
        let r = d.recip().to_array();
        let o = ray.origin.to_array();
        let slack = |x: f32| 2.0 * f32::EPSILON * x.abs();
        let r_far = r.map(|r| r * WIDEN);
        let or_near: [f32; 3] = std::array::from_fn(|k| {
            let x = o[k] * r[k];
            x + slack(x)
        });
        let or_far: [f32; 3] = std::array::from_fn(|k| {
            let x = o[k] * r_far[k];
            x - slack(x)
        });
        // SAFETY: the CPU has AVX (checked by whoever chose this test).
        unsafe {
            let splat = |v: [f32; 3]| v.map(|x| _mm256_set1_ps(x));
            Self { r_near: splat(r), r_far: splat(r_far), or_near: splat(or_near), or_far: splat(or_far), near, far }
        }
    }

    #[inline(always)]
    fn hit(&self, n: &BvhNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        let base = (n as *const BvhNode).cast::<u8>();
        // SAFETY: the CPU has AVX2 and FMA; every offset names an [f32; 8] field of `n`.
        unsafe {
            let plane =
                |off: usize, r: __m256, or: __m256| _mm256_fmsub_ps(_mm256_loadu_ps(base.add(off).cast()), r, or);
            let nx = plane(self.near[0], self.r_near[0], self.or_near[0]);
            let ny = plane(self.near[1], self.r_near[1], self.or_near[1]);
            let nz = plane(self.near[2], self.r_near[2], self.or_near[2]);
            let fx = plane(self.far[0], self.r_far[0], self.or_far[0]);
            let fy = plane(self.far[1], self.r_far[1], self.or_far[1]);
            let fz = plane(self.far[2], self.r_far[2], self.or_far[2]);
            // The entry is the largest near plane and 0, the exit the
            // smallest far plane and `t_max`, both taken on the floats' bits
            // as integers: a one-cycle instruction where a float max or min
            // takes four, on the traversal's critical path. That is exact
            // here: with 0 among the near planes their maximum is never
            // negative, and non-negative floats order as their bits do; an
            // exit below zero stays negative (it need not be the float
            // minimum), which turns the box away as it should. (So does an
            // exit of −0, which only a ray starting on the box's far face can
            // get: it holds nothing hit at t > 0, the only hits that count.)
            // Unused lanes hold an inverted box: their near plane is +∞ and
            // their far −∞.
            let bits = |x: __m256| _mm256_castps_si256(x);
            let near = _mm256_max_epi32(
                _mm256_max_epi32(bits(nx), bits(ny)),
                _mm256_max_epi32(bits(nz), _mm256_setzero_si256()),
            );
            let far = _mm256_min_epi32(
                _mm256_min_epi32(bits(fx), bits(fy)),
                _mm256_min_epi32(bits(fz), bits(_mm256_set1_ps(t_max * WIDEN))),
            );
            let missed = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(near, far))) as u32;
            let mask = !missed & 0xff;
            let mut t = [0.0; WIDTH];
            _mm256_storeu_ps(t.as_mut_ptr(), _mm256_castsi256_ps(near));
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

    /// The slab test in f64 with an exact reciprocal: entry and exit distances
    /// within `[0, t_max]`, or `None` when the ray misses.
    fn exact(ray: &Ray, b: &Bounds3, t_max: f32) -> Option<(f64, f64)> {
        if b.min.x > b.max.x {
            return None;
        }
        let (mut near, mut far) = (0.0f64, t_max as f64);
        for k in 0..3 {
            let (o, d) = (ray.origin[k] as f64, ray.dir[k] as f64);
            let (t0, t1) = ((b.min[k] as f64 - o) / d, (b.max[k] as f64 - o) / d);
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        (near <= far).then_some((near, far))
    }

    #[test]
    fn never_misses_a_box_the_ray_enters_and_stays_tight() {
        if !crate::accel::avx2() {
            eprintln!("this CPU has no AVX2 and FMA: nothing to test");
            return;
        }
        let mut rng = Lcg(3);
        // Boxes of all sizes, some flat.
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
        let (mut entered, mut grazed, mut lanes) = (0, 0, 0);
        for i in 0..4000 {
            let mut d = rng.v();
            // Tiny components too (zero ones take the portable test).
            match i % 10 {
                0 => d.x = 2e-30,
                1 => d.z = 1e-20,
                _ => {}
            }
            assert!(crate::accel::avx2_ray(&Ray::new(Vec3::ZERO, d)));
            // Half the rays start on a face of some box (as rays leaving a
            // surface start on their leaf's box), where rounding `o·r` matters most.
            let mut o = rng.v() * 4.0;
            if i % 2 == 0 {
                let b = bounds[i % bounds.len()];
                o = b.centroid();
                o[i % 3] = if i % 4 == 0 { b.min[i % 3] } else { b.max[i % 3] };
            }
            let ray = Ray::new(o, d);
            let a = Avx2Ray::new(&ray);
            let slack = 8.0 * f32::EPSILON as f64 * (0..3).map(|k| (o[k] / d[k]).abs() as f64).fold(0.0, f64::max);
            for node in &bvh.nodes {
                for t_max in [f32::INFINITY, 2.0 * rng.unit()] {
                    let (mask, tn) = a.hit(node, t_max);
                    for (k, &t) in tn.iter().enumerate() {
                        let hit = mask & (1 << k) != 0;
                        match exact(&ray, &node.lane_bounds(k), t_max) {
                            Some((near, _)) => {
                                assert!(hit, "ray {ray:?} misses lane {k} of {node:?}, entered at {near}");
                                let err = (t as f64 - near).abs();
                                assert!(err <= 1e-6 * near + slack, "lane {k}: entry {t} against {near}");
                                entered += 1;
                            }
                            None if hit => grazed += 1,
                            None => {}
                        }
                        lanes += 1;
                    }
                }
            }
        }
        assert!(entered > lanes / 200, "{entered} of {lanes} lanes entered: too few to test");
        // Rays that miss a box by more than rounding are turned away.
        assert!(grazed * 100 < entered, "{grazed} lanes grazed for {entered} entered");
    }

    #[test]
    fn rays_from_a_face_at_zero_enter_the_box_they_point_into() {
        if !crate::accel::avx2() {
            eprintln!("this CPU has no AVX2 and FMA: nothing to test");
            return;
        }
        // Two unit boxes meeting at the origin, with faces at +0 and −0; rays
        // start on the shared corner's faces (at +0 or −0) or inside a box.
        let mut n = super::super::node::empty_node();
        let (up, down) = (2, 5);
        n.set_lane_bounds(up, Bounds3::new(Vec3::ZERO, Vec3::ONE));
        n.set_lane_bounds(down, Bounds3::new(-Vec3::ONE, Vec3::splat(-0.0)));
        let node = &n;
        for zero in [0.0f32, -0.0] {
            for d in [Vec3::new(0.3, 0.5, 0.7), Vec3::new(0.6, 0.2, 0.1), Vec3::new(1e-20, 0.4, 2.0)] {
                let o = Vec3::new(zero, 0.5, 0.5);
                for t_max in [f32::INFINITY, 1e-3] {
                    let (mask, t) = Avx2Ray::new(&Ray::new(o, d)).hit(node, t_max);
                    assert!(mask & (1 << up) != 0, "from {o:?} along {d:?}: the box it points into is missed");
                    assert_eq!(t[up], 0.0, "it starts on the box");
                    let o = Vec3::new(zero, -0.5, -0.5);
                    let (mask, t) = Avx2Ray::new(&Ray::new(o, -d)).hit(node, t_max);
                    assert!(mask & (1 << down) != 0, "from {o:?} along {:?}: the box it points into is missed", -d);
                    assert_eq!(t[down], 0.0, "it starts on the box");
                }
            }
        }
        // Inside a box, far from its faces: entered at once.
        let (mask, t) = Avx2Ray::new(&Ray::new(Vec3::splat(0.5), Vec3::new(-0.2, 0.9, 0.3))).hit(node, 0.01);
        assert!(mask & (1 << up) != 0 && t[up] == 0.0);
        // Entirely behind the ray: turned away.
        let (mask, _) = Avx2Ray::new(&Ray::new(Vec3::splat(2.0), Vec3::new(0.2, 0.9, 0.3))).hit(node, f32::INFINITY);
        assert_eq!(mask & (1 << up | 1 << down), 0);
    }
}
