//! Ray–triangle intersection, two ways.
//!
//! - [`WatertightRay::intersect`], used for every triangle and mesh: the
//!   watertight test of Woop, Benthin and Wald (JCGT 2013). The ray is sheared
//!   so it runs along +z from the origin, the triangle's vertices are taken
//!   into that frame, and the 2-D edge functions `U, V, W` decide the hit with
//!   inclusive bounds, recomputed in f64 when one is exactly zero. Two triangles
//!   sharing an edge compute the same edge function for it with opposite
//!   signs, so a ray through a shared edge or vertex hits at least one of them:
//!   closed meshes never leak.
//!   Meshes run the same arithmetic on four or eight triangles at once
//!   (`Triangle4`, `WatertightPacket`), lane by lane in the same order, so the
//!   results are the same bits.
//! - [`intersect_triangle`]: the course's formulation, Cramer's rule
//!   (Möller–Trumbore) with barycentric bounds `u ≥ 0, v ≥ 0, u + v ≤ 1`. It is
//!   kept as the readable reference the tests compare against; in floating
//!   point it can let a ray slip between two triangles through a shared edge.

use super::{LocalHit, RawHit, ShapeOps};
use crate::math::{Bounds3, Ray, Vec2, Vec3};
use crate::simd::Lanes;
use glam::{Vec3Swizzles, Vec4};

/// A triangle `p0 p1 p2`; its front side is `(p1 − p0) × (p2 − p0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// The three vertices.
    pub p: [Vec3; 3],
}

/// `(t, u, v)` of the hit of `ray` with triangle `p0 p1 p2` in `(0, t_max)`,
/// by Cramer's rule; `u`, `v` are the barycentric weights of `p1` and `p2`.
#[inline]
pub fn intersect_triangle(ray: &Ray, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<(f32, f32, f32)> {
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pv = ray.dir.cross(e2);
    let det = e1.dot(pv);
    if det == 0.0 || !det.is_finite() {
        return None; // parallel to the plane, or degenerate
    }
    let inv = 1.0 / det;
    let s = ray.origin - p0;
    let u = s.dot(pv) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0 && t < t_max).then_some((t, u, v))
}

/// A ray prepared for the watertight test: the axis of its largest direction
/// component becomes z, and the shear that maps the direction onto +z.
///
/// The permutation is a rotation of the axes (x y z, y z x or z x y), so
/// callers can pick it once per ray with [`WatertightRay::axis`] and run a
/// loop monomorphised by [`WatertightRay::intersect_k`]. (Woop et al. also
/// swap x and y for negative directions to keep the winding; Prism accepts
/// both windings, so the uniform sign flip does not matter.)
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    origin: Vec3,
    kz: usize,
    shear: Vec3,
}

impl WatertightRay {
    /// Prepares `ray`.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let p = rotate(d, kz);
        Self { origin: ray.origin, kz, shear: Vec3::new(p.x / p.z, p.y / p.z, 1.0 / p.z) }
    }

    /// Which axis is the ray's z (0, 1 or 2): the `K` for [`WatertightRay::intersect_k`].
    #[inline]
    pub fn axis(&self) -> usize {
        self.kz
    }

    /// [`WatertightRay::intersect_k`] for this ray's axis.
    #[inline(always)]
    pub fn intersect(&self, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<(f32, f32, f32)> {
        match self.kz {
            0 => self.intersect_k::<0>(p0, p1, p2, t_max),
            1 => self.intersect_k::<1>(p0, p1, p2, t_max),
            _ => self.intersect_k::<2>(p0, p1, p2, t_max),
        }
    }

    /// `(t, u, v)` of the hit with triangle `p0 p1 p2` in `(0, t_max)`; `u`, `v`
    /// are the barycentric weights of `p1` and `p2`. Edges and vertices belong
    /// to the triangle; degenerate (zero-area) triangles are never hit. `K`
    /// must be [`WatertightRay::axis`].
    #[inline(always)]
    pub fn intersect_k<const K: usize>(&self, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<(f32, f32, f32)> {
        let a = rotate(p0 - self.origin, K);
        let b = rotate(p1 - self.origin, K);
        let c = rotate(p2 - self.origin, K);
        let s = self.shear;
        let (ax, ay) = (a.x - s.x * a.z, a.y - s.y * a.z);
        let (bx, by) = (b.x - s.x * b.z, b.y - s.y * b.z);
        let (cx, cy) = (c.x - s.x * c.z, c.y - s.y * c.z);
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            // On (or within rounding of) an edge: decide exactly enough in f64,
            // so neighbours sharing the edge agree.
            let f = |p: f32, q: f32, r: f32, t: f32| (p as f64 * q as f64 - r as f64 * t as f64) as f32;
            u = f(cx, by, cy, bx);
            v = f(ax, cy, ay, cx);
            w = f(bx, ay, by, ax);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t_scaled = u * (s.z * a.z) + v * (s.z * b.z) + w * (s.z * c.z);
        // t = t_scaled / det must lie in (0, t_max), without dividing yet.
        let valid =
            if det > 0.0 { t_scaled > 0.0 && t_scaled < t_max * det } else { t_scaled < 0.0 && t_scaled > t_max * det };
        if !valid {
            return None;
        }
        let inv = 1.0 / det;
        Some((t_scaled * inv, v * inv, w * inv))
    }
}

/// Four triangles in SoA form: `v[3 * i + c]` holds coordinate `c` (x, y, z)
/// of vertex `i` (p0, p1, p2) for the four triangles, one per lane. 144 bytes,
/// the same as four `[f32; 9]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub(crate) struct Triangle4 {
    pub(crate) v: [Vec4; 9],
}

impl Triangle4 {
    /// Four degenerate triangles (all vertices at the origin), never hit.
    pub(crate) const ZERO: Self = Self { v: [Vec4::ZERO; 9] };

    /// Stores triangle `p0 p1 p2` in lane `l`.
    pub(crate) fn set(&mut self, l: usize, p: [Vec3; 3]) {
        for (i, q) in p.iter().enumerate() {
            for c in 0..3 {
                self.v[3 * i + c][l] = q[c];
            }
        }
    }

    /// The vertices of lane `l`.
    #[inline(always)]
    pub(crate) fn get(&self, l: usize) -> [Vec3; 3] {
        let v = &self.v;
        [0, 3, 6].map(|i| Vec3::new(v[i][l], v[i + 1][l], v[i + 2][l]))
    }
}

/// What [`WatertightPacket::intersect_k`] found for `N` lanes of triangles:
/// `mask` bit `l` when lane `l` is hit in `(0, t_max)`, and per lane the
/// unnormalised distance and barycentrics, to be divided by `det`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PacketHit<const N: usize> {
    pub(crate) mask: u32,
    pub(crate) t_scaled: [f32; N],
    pub(crate) det: [f32; N],
    pub(crate) v: [f32; N],
    pub(crate) w: [f32; N],
}

impl<const N: usize> PacketHit<N> {
    /// Whether lane `l` (in `mask`) is still closer than `t_max`, with the
    /// same test as [`WatertightRay::intersect_k`]; then its `(t, u, v)`.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize, t_max: f32) -> Option<(f32, f32, f32)> {
        let (ts, det) = (self.t_scaled[l], self.det[l]);
        let closer = if det > 0.0 { ts < t_max * det } else { ts > t_max * det };
        if !closer {
            return None;
        }
        let inv = 1.0 / det;
        Some((ts * inv, self.v[l] * inv, self.w[l] * inv))
    }
}

/// A [`WatertightRay`] splatted over the lanes `L`, in its own axis order, to
/// test a packet of triangles at once. Every lane computes exactly what
/// [`WatertightRay::intersect_k`] computes, in the same order, so the results
/// are bit-identical.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WatertightPacket<L> {
    origin: [L; 3],
    shear: [L; 3],
}

/// The packet test on four lanes, for [`Triangle4`].
pub(crate) type WatertightRay4 = WatertightPacket<Vec4>;

impl<L: Copy> WatertightPacket<L> {
    /// Prepares `w` for packets; `K` must be `w.axis()`.
    #[inline(always)]
    pub(crate) fn new<const N: usize, const K: usize>(w: &WatertightRay) -> Self
    where
        L: Lanes<N>,
    {
        let o = rotate(w.origin, K);
        let s = w.shear;
        Self { origin: [o.x, o.y, o.z].map(L::splat), shear: [s.x, s.y, s.z].map(L::splat) }
    }

    /// The lanes of the triangles `v` (laid out as [`Triangle4::v`]) in
    /// `active` (bit `l` for lane `l`) hit in `(0, t_max)`.
    #[inline(always)]
    pub(crate) fn intersect_k<const N: usize, const K: usize>(
        &self,
        v: &[L; 9],
        t_max: f32,
        active: u32,
    ) -> PacketHit<N>
    where
        L: Lanes<N>,
    {
        // Rotated coordinate c of vertex i is stored coordinate (K + 1 + c) % 3.
        let (ix, iy, iz) = ((K + 1) % 3, (K + 2) % 3, K);
        let [ox, oy, oz] = self.origin;
        let [sx, sy, sz] = self.shear;
        let (az, bz, cz) = (v[iz] - oz, v[3 + iz] - oz, v[6 + iz] - oz);
        let ax = (v[ix] - ox) - sx * az;
        let ay = (v[iy] - oy) - sy * az;
        let bx = (v[3 + ix] - ox) - sx * bz;
        let by = (v[3 + iy] - oy) - sy * bz;
        let cx = (v[6 + ix] - ox) - sx * cz;
        let cy = (v[6 + iy] - oy) - sy * cz;
        let mut u = cx * by - cy * bx;
        let mut vv = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        let zero = L::splat(0.0);
        let on_edge = L::bits(u.eq(zero) | vv.eq(zero) | w.eq(zero)) & active;
        if on_edge != 0 {
            // As in the scalar test: lanes on an edge decide in f64.
            let f = |p: f32, q: f32, r: f32, t: f32| (p as f64 * q as f64 - r as f64 * t as f64) as f32;
            let (ax, ay, bx, by, cx, cy) =
                (ax.to_array(), ay.to_array(), bx.to_array(), by.to_array(), cx.to_array(), cy.to_array());
            let (mut ua, mut va, mut wa) = (u.to_array(), vv.to_array(), w.to_array());
            for l in 0..N {
                if on_edge & (1 << l) != 0 {
                    ua[l] = f(cx[l], by[l], cy[l], bx[l]);
                    va[l] = f(ax[l], cy[l], ay[l], cx[l]);
                    wa[l] = f(bx[l], ay[l], by[l], ax[l]);
                }
            }
            (u, vv, w) = (L::from_array(ua), L::from_array(va), L::from_array(wa));
        }
        let neg = u.lt(zero) | vv.lt(zero) | w.lt(zero);
        let pos = u.gt(zero) | vv.gt(zero) | w.gt(zero);
        let det = u + vv + w;
        let t_scaled = u * (sz * az) + vv * (sz * bz) + w * (sz * cz);
        let td = L::splat(t_max) * det;
        let front = det.gt(zero) & t_scaled.gt(zero) & t_scaled.lt(td);
        let back = det.lt(zero) & t_scaled.lt(zero) & t_scaled.gt(td);
        let mask = L::bits(front | back) & !L::bits(neg & pos) & active;
        PacketHit { mask, t_scaled: t_scaled.to_array(), det: det.to_array(), v: vv.to_array(), w: w.to_array() }
    }
}

/// Rotates the axes so that axis `k` becomes z.
#[inline(always)]
fn rotate(v: Vec3, k: usize) -> Vec3 {
    match k {
        0 => v.yzx(),
        1 => v.zxy(),
        _ => v,
    }
}

impl ShapeOps for Triangle {
    #[inline(always)]
    fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let [p0, p1, p2] = self.p;
        let (t, u, v) = WatertightRay::new(ray).intersect(p0, p1, p2, t_max)?;
        Some(RawHit { t, prim: 0, b: Vec2::new(u, v) })
    }

    fn surface(&self, _ray: &Ray, hit: &RawHit, _uv: bool) -> LocalHit {
        let [p0, p1, p2] = self.p;
        let (t, u, v) = (hit.t, hit.b.x, hit.b.y);
        let n = (p1 - p0).cross(p2 - p0).normalize();
        let p = (1.0 - u - v) * p0 + u * p1 + v * p2;
        LocalHit { t, p, n, ns: n, uv: hit.b, prim: 0 }
    }

    fn bounds(&self) -> Bounds3 {
        Bounds3::new(self.p[0], self.p[1]).grow(self.p[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Triangle = Triangle { p: [Vec3::ZERO, Vec3::X, Vec3::Y] };

    fn shoot(x: f32, y: f32) -> Option<LocalHit> {
        T.intersect(&Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z), f32::INFINITY)
    }

    #[test]
    fn interior_hit_has_barycentrics() {
        let h = shoot(0.25, 0.5).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.uv, Vec2::new(0.25, 0.5));
        assert_eq!(h.n, Vec3::Z);
        assert_eq!(h.p, Vec3::new(0.25, 0.5, 0.0));
    }

    #[test]
    fn edges_and_vertices_hit() {
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)] {
            assert!(shoot(x, y).is_some(), "({x}, {y})");
        }
    }

    #[test]
    fn outside_misses() {
        for (x, y) in [(-0.01, 0.5), (0.5, -0.01), (0.51, 0.5), (2.0, 2.0)] {
            assert!(shoot(x, y).is_none(), "({x}, {y})");
        }
    }

    #[test]
    fn parallel_behind_and_degenerate_miss() {
        assert!(T.intersect(&Ray::new(Vec3::new(0.2, 0.2, 0.0), Vec3::X), f32::INFINITY).is_none());
        assert!(T.intersect(&Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::Z), f32::INFINITY).is_none());
        let flat = Triangle { p: [Vec3::ZERO, Vec3::X, Vec3::X * 2.0] };
        assert!(flat.intersect(&Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z), f32::INFINITY).is_none());
    }

    #[test]
    fn watertight_agrees_with_cramer_away_from_edges() {
        let mut rng = crate::testing::Lcg(1u64);
        let mut f = move || rng.signed();
        let mut both = 0;
        for _ in 0..20_000 {
            let p = [Vec3::new(f(), f(), f()), Vec3::new(f(), f(), f()), Vec3::new(f(), f(), f())];
            let ray = Ray::new(Vec3::new(f(), f(), f()) * 3.0, Vec3::new(f(), f(), f()).normalize());
            let a = intersect_triangle(&ray, p[0], p[1], p[2], f32::INFINITY);
            let b = WatertightRay::new(&ray).intersect(p[0], p[1], p[2], f32::INFINITY);
            match (a, b) {
                (Some(a), Some(b)) => {
                    both += 1;
                    assert!((a.0 - b.0).abs() <= 1e-4 * a.0.max(1.0), "{a:?} {b:?}");
                    assert!((a.1 - b.1).abs() < 1e-3 && (a.2 - b.2).abs() < 1e-3, "{a:?} {b:?}");
                }
                (None, None) => {}
                // Disagreement only within rounding of an edge.
                (Some(h), None) | (None, Some(h)) => {
                    let (u, v) = (h.1, h.2);
                    assert!(u.abs() < 1e-4 || v.abs() < 1e-4 || (1.0 - u - v).abs() < 1e-4, "{h:?}");
                }
            }
        }
        assert!(both > 50, "{both}");
    }

    #[test]
    fn watertight_respects_t_range_and_both_windings() {
        let w = WatertightRay::new(&Ray::new(Vec3::new(0.25, 0.25, 1.0), -Vec3::Z));
        assert_eq!(w.intersect(Vec3::ZERO, Vec3::X, Vec3::Y, f32::INFINITY).map(|h| h.0), Some(1.0));
        assert_eq!(w.intersect(Vec3::ZERO, Vec3::Y, Vec3::X, f32::INFINITY).map(|h| h.0), Some(1.0));
        assert!(w.intersect(Vec3::ZERO, Vec3::X, Vec3::Y, 1.0).is_none());
        let behind = WatertightRay::new(&Ray::new(Vec3::new(0.25, 0.25, 1.0), Vec3::Z));
        assert!(behind.intersect(Vec3::ZERO, Vec3::X, Vec3::Y, f32::INFINITY).is_none());
        // Edges and vertices are inside.
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)] {
            let w = WatertightRay::new(&Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z));
            assert!(w.intersect(Vec3::ZERO, Vec3::X, Vec3::Y, f32::INFINITY).is_some(), "({x}, {y})");
        }
    }

    #[test]
    fn packets_of_four_match_the_scalar_test_bit_for_bit() {
        let mut rng = crate::testing::Lcg(3u64);
        let mut f = move || rng.signed();
        let (mut hits, mut edges) = (0, 0);
        for i in 0..5_000 {
            // Half the cases on a coarse grid, with rays aimed at vertices and
            // edge midpoints, so edge functions come out exactly zero.
            let grid = i % 2 == 0;
            let mut pt = || {
                let p = Vec3::new(f(), f(), f());
                if grid { (p * 2.0).round() } else { p }
            };
            let tris: [[Vec3; 3]; 4] = std::array::from_fn(|_| [pt(), pt(), pt()]);
            let origin = pt() * 3.0 + Vec3::new(0.0, 0.0, 5.0);
            let [a, b, _] = tris[(i / 2) % 4];
            let target = if grid { if i % 4 == 0 { a } else { (a + b) * 0.5 } } else { pt() };
            let dir = target - origin;
            if dir == Vec3::ZERO {
                continue;
            }
            let ray = Ray::new(origin, dir);
            let w = WatertightRay::new(&ray);
            let mut packet = Triangle4::ZERO;
            for (l, t) in tris.iter().enumerate() {
                packet.set(l, *t);
                assert_eq!(packet.get(l), *t);
            }
            let t_max = if i % 3 == 0 { f32::INFINITY } else { 4.0 + f() };
            let active = 1 + (i as u32 % 15);
            let h = match w.axis() {
                0 => WatertightRay4::new::<4, 0>(&w).intersect_k::<4, 0>(&packet.v, t_max, active),
                1 => WatertightRay4::new::<4, 1>(&w).intersect_k::<4, 1>(&packet.v, t_max, active),
                _ => WatertightRay4::new::<4, 2>(&w).intersect_k::<4, 2>(&packet.v, t_max, active),
            };
            for (l, [p0, p1, p2]) in tris.iter().enumerate() {
                let scalar = w.intersect(*p0, *p1, *p2, t_max);
                let lane = (h.mask & (1 << l) != 0).then(|| h.lane(l, t_max)).flatten();
                if active & (1 << l) == 0 {
                    assert!(lane.is_none(), "inactive lane {l} hit");
                    continue;
                }
                let bits = |x: Option<(f32, f32, f32)>| x.map(|(t, u, v)| [t, u, v].map(f32::to_bits));
                assert_eq!(bits(lane), bits(scalar), "case {i} lane {l}");
                hits += scalar.is_some() as usize;
                edges += scalar.is_some_and(|(_, u, v)| u == 0.0 || v == 0.0 || u + v == 1.0) as usize;
            }
        }
        assert!(hits > 500 && edges > 50, "{hits} hits, {edges} on edges");
    }

    #[test]
    fn back_face_hits_too() {
        let h = T.intersect(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z), f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
    }
}
