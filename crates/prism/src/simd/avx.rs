//! Eight `f32` lanes in an AVX register.
//!
//! Sound only on a CPU with AVX2: values of these types are made only by code
//! that runs after [`crate::accel::avx2`] said yes, compiled with
//! `#[target_feature(enable = "avx2,fma")]` so that the intrinsics inline.
#![allow(unsafe_code)]

use super::Lanes;
use glam::Vec4;
use std::arch::x86_64::{
    __m128, __m256, _CMP_EQ_OQ, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _mm256_add_ps, _mm256_and_ps,
    _mm256_cmp_ps, _mm256_div_ps, _mm256_loadu_ps, _mm256_movemask_ps, _mm256_mul_ps, _mm256_or_ps, _mm256_set_m128,
    _mm256_set1_ps, _mm256_storeu_ps, _mm256_sub_ps,
};
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};

/// Eight lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct F32x8(__m256);

/// A comparison's result, all bits set in the lanes where it holds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mask8(__m256);

impl F32x8 {
    /// Lanes 0–3 from `lo`, 4–7 from `hi`.
    #[inline(always)]
    pub(crate) fn pair(lo: Vec4, hi: Vec4) -> Self {
        debug_assert!(crate::accel::avx2());
        // SAFETY: the CPU has AVX (see the module's note).
        Self(unsafe { _mm256_set_m128(__m128::from(hi), __m128::from(lo)) })
    }
}

macro_rules! binary {
    ($t:ident, $op:ident, $f:ident, $m:ident, $out:ident) => {
        impl $op for $t {
            type Output = $out;
            #[inline(always)]
            fn $f(self, o: Self) -> $out {
                // SAFETY: the CPU has AVX (see the module's note).
                $out(unsafe { $m(self.0, o.0) })
            }
        }
    };
}
binary!(F32x8, Add, add, _mm256_add_ps, F32x8);
binary!(F32x8, Sub, sub, _mm256_sub_ps, F32x8);
binary!(F32x8, Mul, mul, _mm256_mul_ps, F32x8);
binary!(F32x8, Div, div, _mm256_div_ps, F32x8);
binary!(Mask8, BitAnd, bitand, _mm256_and_ps, Mask8);
binary!(Mask8, BitOr, bitor, _mm256_or_ps, Mask8);

impl Lanes<8> for F32x8 {
    type Mask = Mask8;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        debug_assert!(crate::accel::avx2());
        // SAFETY: the CPU has AVX (see the module's note).
        Self(unsafe { _mm256_set1_ps(x) })
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Mask8 {
        // SAFETY: as above.
        Mask8(unsafe { _mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Mask8 {
        // SAFETY: as above.
        Mask8(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Mask8 {
        // SAFETY: as above.
        Mask8(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn le(self, o: Self) -> Mask8 {
        // SAFETY: as above.
        Mask8(unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Mask8 {
        // SAFETY: as above.
        Mask8(unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn bits(m: Mask8) -> u32 {
        // SAFETY: as above.
        unsafe { _mm256_movemask_ps(m.0) as u32 }
    }
    #[inline(always)]
    fn to_array(self) -> [f32; 8] {
        let mut a = [0.0; 8];
        // SAFETY: as above; `a` holds eight floats.
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn from_array(a: [f32; 8]) -> Self {
        // SAFETY: as above; `a` holds eight floats.
        Self(unsafe { _mm256_loadu_ps(a.as_ptr()) })
    }
}
