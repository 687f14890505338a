//! SIMD lanes for the packet tests, so each test is written once: the
//! portable four lanes (glam's `Vec4`, SSE2 on x86-64) and, on x86-64 with
//! AVX2, eight lanes ([`F32x8`]). Both do the same IEEE operations lane by
//! lane (no fused multiply-add), so a test gives the same bits in either.

use glam::{BVec4A, Vec4};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};

#[cfg(target_arch = "x86_64")]
mod avx;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx::F32x8;

/// `N` lanes of `f32`.
pub(crate) trait Lanes<const N: usize>:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// A lane mask from a comparison.
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask>;
    /// `x` in every lane.
    fn splat(x: f32) -> Self;
    /// Lanes equal to `o`'s.
    fn eq(self, o: Self) -> Self::Mask;
    /// Lanes below `o`'s.
    fn lt(self, o: Self) -> Self::Mask;
    /// Lanes above `o`'s.
    fn gt(self, o: Self) -> Self::Mask;
    /// Lanes at most `o`'s.
    fn le(self, o: Self) -> Self::Mask;
    /// Lanes at least `o`'s.
    fn ge(self, o: Self) -> Self::Mask;
    /// Bit `l` set for lane `l` of the mask.
    fn bits(m: Self::Mask) -> u32;
    /// The lanes.
    fn to_array(self) -> [f32; N];
    /// Lanes from an array.
    fn from_array(a: [f32; N]) -> Self;
    /// Lanes from the first `N` values of `s`.
    #[inline(always)]
    fn load(s: &[f32]) -> Self {
        Self::from_array(s[..N].try_into().expect("N values"))
    }
}

impl Lanes<4> for Vec4 {
    type Mask = BVec4A;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Vec4::splat(x)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> BVec4A {
        self.cmpeq(o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> BVec4A {
        self.cmplt(o)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> BVec4A {
        self.cmpgt(o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> BVec4A {
        self.cmple(o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> BVec4A {
        self.cmpge(o)
    }
    #[inline(always)]
    fn bits(m: BVec4A) -> u32 {
        m.bitmask()
    }
    #[inline(always)]
    fn to_array(self) -> [f32; 4] {
        Vec4::to_array(&self)
    }
    #[inline(always)]
    fn from_array(a: [f32; 4]) -> Self {
        Vec4::from_array(a)
    }
}
