//! How a mesh's traversal tests the triangles of a BVH leaf: a packet of
//! four at a time (portable) or two packets as eight lanes (AVX2), each
//! keeping hits exactly as testing one triangle at a time would.

use super::RawHit;
use super::WatertightRay;
#[cfg(target_arch = "x86_64")]
use super::triangle::WatertightPacket;
use super::triangle::{PacketHit, Triangle4, WatertightRay4};
use crate::math::Vec2;
#[cfg(target_arch = "x86_64")]
use crate::simd::F32x8;

/// The packets holding positions `first .. first + count`, in steps: packet
/// `q`, the packet for an eight-lane test's upper lanes (`q + 1` when the step
/// takes two, only with `pairs` and while two are left; otherwise `q` again,
/// its lanes inactive), and the step's lanes in that range (bit `l` for
/// position `4q + l`).
#[inline(always)]
pub(super) fn packets(first: u32, count: u32, pairs: bool) -> impl Iterator<Item = (u32, u32, u32)> {
    let end = first + count;
    let last = end.div_ceil(4);
    let mut q = first / 4;
    std::iter::from_fn(move || {
        if q >= last {
            return None;
        }
        let pair = pairs && q + 1 < last;
        let (base, n) = (4 * q, if pair { 8 } else { 4 });
        let lanes = (1u32 << (end - base).min(n)) - (1u32 << first.saturating_sub(base).min(n));
        let step = (q, if pair { q + 1 } else { q }, lanes);
        q += if pair { 2 } else { 1 };
        Some(step)
    })
}

/// How a traversal tests the triangles of a leaf (positions `first .. first
/// + count` of the leaf order, packet `q` holding positions `4q .. 4q + 4`).
pub(super) trait LeafTest {
    /// Prepares `w`; `K` must be `w.axis()`.
    fn new<const K: usize>(w: &WatertightRay) -> Self;
    /// Keeps in `best` each hit closer than the one before, in leaf order,
    /// exactly as testing one triangle at a time; the closest distance if any.
    fn closest<const K: usize>(
        &self,
        verts: &[Triangle4],
        first: u32,
        count: u32,
        t_max: f32,
        best: &mut Option<RawHit>,
    ) -> Option<f32>;
    /// Whether some triangle of the leaf is hit in `(0, t_max)`.
    fn any<const K: usize>(&self, verts: &[Triangle4], first: u32, count: u32, t_max: f32) -> bool;
}

/// The portable test: a packet of four at a time.
impl LeafTest for WatertightRay4 {
    #[inline(always)]
    fn new<const K: usize>(w: &WatertightRay) -> Self {
        WatertightRay4::new::<4, K>(w)
    }

    #[inline(always)]
    fn closest<const K: usize>(
        &self,
        verts: &[Triangle4],
        first: u32,
        count: u32,
        mut t_max: f32,
        best: &mut Option<RawHit>,
    ) -> Option<f32> {
        let mut found = None;
        for (q, _, active) in packets(first, count, false) {
            let h = self.intersect_k::<4, K>(&verts[q as usize].v, t_max, active);
            found = keep(&h, 4 * q, &mut t_max, best).or(found);
        }
        found
    }

    #[inline(always)]
    fn any<const K: usize>(&self, verts: &[Triangle4], first: u32, count: u32, t_max: f32) -> bool {
        packets(first, count, false)
            .any(|(q, _, active)| self.intersect_k::<4, K>(&verts[q as usize].v, t_max, active).mask != 0)
    }
}

/// The AVX2 test: eight lanes at a time, two adjacent packets or a last odd
/// packet alone (its upper lanes inactive). One lane width keeps the
/// traversal's registers for the node test.
#[cfg(target_arch = "x86_64")]
pub(super) struct Wide {
    eight: WatertightPacket<F32x8>,
}

#[cfg(target_arch = "x86_64")]
impl Wide {
    /// Packets `q` (lanes 0–3) and `hi` (lanes 4–7) as eight lanes.
    #[inline(always)]
    fn pair(verts: &[Triangle4], q: u32, hi: u32) -> [F32x8; 9] {
        let (a, b) = (&verts[q as usize], &verts[hi as usize]);
        std::array::from_fn(|i| F32x8::pair(a.v[i], b.v[i]))
    }
}

#[cfg(target_arch = "x86_64")]
impl LeafTest for Wide {
    #[inline(always)]
    fn new<const K: usize>(w: &WatertightRay) -> Self {
        Wide { eight: WatertightPacket::new::<8, K>(w) }
    }

    #[inline(always)]
    fn closest<const K: usize>(
        &self,
        verts: &[Triangle4],
        first: u32,
        count: u32,
        mut t_max: f32,
        best: &mut Option<RawHit>,
    ) -> Option<f32> {
        let mut found = None;
        for (q, hi, active) in packets(first, count, true) {
            let h = self.eight.intersect_k::<8, K>(&Self::pair(verts, q, hi), t_max, active);
            found = keep(&h, 4 * q, &mut t_max, best).or(found);
        }
        found
    }

    #[inline(always)]
    fn any<const K: usize>(&self, verts: &[Triangle4], first: u32, count: u32, t_max: f32) -> bool {
        packets(first, count, true)
            .any(|(q, hi, active)| self.eight.intersect_k::<8, K>(&Self::pair(verts, q, hi), t_max, active).mask != 0)
    }
}

/// Keeps each hit lane of `h` (lane `l` is position `base + l`) that is still
/// closer than `t_max`, in lane order; the new `t_max` if one was.
#[inline(always)]
fn keep<const N: usize>(h: &PacketHit<N>, base: u32, t_max: &mut f32, best: &mut Option<RawHit>) -> Option<f32> {
    let mut found = None;
    let mut m = h.mask;
    while m != 0 {
        let l = m.trailing_zeros();
        m &= m - 1;
        if let Some((t, u, v)) = h.lane(l as usize, *t_max) {
            *best = Some(RawHit { t, prim: base + l, b: Vec2::new(u, v) });
            *t_max = t_max.min(t);
            found = Some(*t_max);
        }
    }
    found
}
