//! Helpers for the library's unit tests.

use crate::math::Vec3;

/// A small deterministic generator (Knuth's MMIX LCG) for test inputs.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// The next value in `[0, 1)`.
    pub(crate) fn unit(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    /// The next value in `[−1, 1)`.
    pub(crate) fn signed(&mut self) -> f32 {
        self.unit() * 2.0 - 1.0
    }

    /// A point of `[−1, 1)³`.
    pub(crate) fn v(&mut self) -> Vec3 {
        Vec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0
    }
}
