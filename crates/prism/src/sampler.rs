//! Deterministic sampling: every random number derives from
//! (seed, pixel, sample index), never from a thread or from time.

use crate::math::Vec2;

/// Where the samples of a pixel lie.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Pattern {
    /// Cell centres of an `nx × ny` grid (`nx·ny = spp`, as square as possible).
    Grid,
    /// One uniformly jittered point in each grid cell.
    #[default]
    Stratified,
}

/// How samples are weighted around the pixel centre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Filter {
    /// Equal weights over the pixel's square.
    #[default]
    Box,
    /// Triangle filter of radius 1 pixel, by importance sampling (the sample
    /// offset is warped by the tent distribution, weights stay equal).
    Tent,
}

/// A small, fast generator (PCG32, O'Neill 2014) seeded by hashing.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    inc: u64,
}

/// SplitMix64 finaliser: a strong 64-bit mix.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Rng {
    /// The stream for sample `sample` of pixel `pixel` under `seed`.
    pub fn new(seed: u64, pixel: u64, sample: u64) -> Self {
        let a = mix64(seed ^ mix64(pixel ^ mix64(sample)));
        let b = mix64(a ^ 0x5851_f42d_4c95_7f2d);
        let mut r = Self { state: 0, inc: (b << 1) | 1 };
        r.next_u32();
        r.state = r.state.wrapping_add(a);
        r.next_u32();
        r
    }

    /// The next 32 random bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        xorshifted.rotate_right((old >> 59) as u32)
    }

    /// Uniform in [0, 1).
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }
}

/// Grid dimensions `(nx, ny)` with `nx·ny = spp` and `nx ≤ ny` as close as possible.
pub fn grid_dims(spp: u32) -> (u32, u32) {
    let spp = spp.max(1);
    let mut nx = (spp as f64).sqrt() as u32;
    while spp % nx != 0 {
        nx -= 1;
    }
    (nx, spp / nx)
}

/// The film offset from the pixel's top-left corner, in pixels, of sample
/// `index` of `spp` of pixel `pixel` under `seed`, before filtering: in
/// `[0, 1)²`. The grid needs no random numbers, so no generator is seeded for it.
#[inline]
pub fn sample_offset(pattern: Pattern, index: u32, spp: u32, seed: u64, pixel: u64) -> Vec2 {
    let jitter = match pattern {
        Pattern::Grid => Vec2::splat(0.5),
        Pattern::Stratified => {
            let mut rng = Rng::new(seed, pixel, index as u64);
            Vec2::new(rng.next_f32(), rng.next_f32())
        }
    };
    grid_offset(index, spp, jitter)
}

/// Position `jitter ∈ [0, 1)²` inside grid cell `index` of `spp`, as an offset in `[0, 1)²`.
#[inline]
pub fn grid_offset(index: u32, spp: u32, jitter: Vec2) -> Vec2 {
    let (nx, ny) = grid_dims(spp);
    let (cx, cy) = (index % nx, index / nx);
    Vec2::new((cx as f32 + jitter.x) / nx as f32, (cy as f32 + jitter.y) / ny as f32)
}

/// Applies the filter to an offset in `[0, 1)²`: the position relative to the
/// pixel's top-left corner where the sample is taken.
pub fn filter_offset(filter: Filter, u: Vec2) -> Vec2 {
    match filter {
        Filter::Box => u,
        Filter::Tent => Vec2::new(0.5 + tent(u.x), 0.5 + tent(u.y)),
    }
}

/// Inverse CDF of the tent on [−1, 1].
fn tent(u: f32) -> f32 {
    if u < 0.5 { (2.0 * u).sqrt() - 1.0 } else { 1.0 - (2.0 - 2.0 * u).sqrt() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_of_four_is_two_by_two_at_quarters() {
        assert_eq!(grid_dims(4), (2, 2));
        assert_eq!(grid_dims(6), (2, 3));
        assert_eq!(grid_dims(7), (1, 7));
        let pts: Vec<Vec2> = (0..4).map(|i| sample_offset(Pattern::Grid, i, 4, 0, 0)).collect();
        assert_eq!(pts, [Vec2::new(0.25, 0.25), Vec2::new(0.75, 0.25), Vec2::new(0.25, 0.75), Vec2::new(0.75, 0.75)]);
    }

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u32> = (0..4).map(|_| Rng::new(1, 2, 3).next_u32()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(Rng::new(1, 2, 3).next_u32(), Rng::new(1, 2, 4).next_u32());
        assert_ne!(Rng::new(1, 2, 3).next_u32(), Rng::new(1, 3, 3).next_u32());
        assert_ne!(Rng::new(1, 2, 3).next_u32(), Rng::new(2, 2, 3).next_u32());
    }

    #[test]
    fn uniform_mean_and_tent_range() {
        let mut r = Rng::new(9, 9, 9);
        let n = 100_000;
        let mean: f64 = (0..n).map(|_| r.next_f32() as f64).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        for i in 0..=100 {
            let t = tent(i as f32 / 100.0);
            assert!((-1.0..=1.0).contains(&t));
        }
        assert_eq!(tent(0.5), 0.0);
    }
}
