//! Deterministic sampling: every random number derives from
//! (seed, pixel, sample index), never from a thread or from time.

mod filter;
mod pcg;
mod sobol;
mod warp;

pub use filter::{Filter, FilterSampler};
pub use pcg::{Pcg32, Rng, mix64};
use sobol::{laine_karras, shuffle, sobol_pair, sobol_pair_rev, to_unit};
pub use sobol::{owen_scramble, sobol2};
pub use warp::{sin_cos_quarter, square_to_cone, square_to_disk, square_to_sphere, square_to_triangle};

use crate::math::Vec2;

/// Where the samples of a pixel lie, and (for the path tracer) how every
/// other random dimension of a sample is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Pattern {
    /// Cell centres of an `nx × ny` grid (`nx·ny = spp`, as square as possible).
    /// Other dimensions are independent.
    Grid,
    /// One uniformly jittered point in each grid cell. Other dimensions are
    /// independent.
    #[default]
    Stratified,
    /// Every dimension independent and uniform (Mitsuba's `independent`).
    Independent,
    /// Owen-scrambled Sobol points: each pair of dimensions is the 2-D Sobol
    /// (0,2)-sequence, Owen-scrambled and shuffled with its own hash of
    /// (seed, pixel, dimension) (Burley 2020, "Practical Hash-based Owen
    /// Scrambling"), for the first [`SOBOL_PAIRS`] pairs (the pixel position
    /// and the path tracer's first bounce); later dimensions are independent.
    /// Best with a power-of-two sample count.
    Sobol,
}

/// Grid dimensions `(nx, ny)` with `nx·ny = spp` and `nx ≤ ny` as close as possible.
pub fn grid_dims(spp: u32) -> (u32, u32) {
    let spp = spp.max(1);
    let mut nx = (spp as f64).sqrt() as u32;
    while !spp.is_multiple_of(nx) {
        nx -= 1;
    }
    (nx, spp / nx)
}

/// The film offset from the pixel's top-left corner, in pixels, of sample
/// `index` of `spp` of pixel `pixel` under `seed`, before filtering: in
/// `[0, 1)²`. The grid needs no random numbers, so no generator is seeded for it.
#[inline]
pub fn sample_offset(pattern: Pattern, index: u32, spp: u32, seed: u64, pixel: u64) -> Vec2 {
    sample_offset_in(pattern, index, grid_dims(spp), seed, pixel)
}

/// [`sample_offset`] with the grid's dimensions ([`grid_dims`] of the sample
/// count) computed once by the caller.
#[inline]
pub fn sample_offset_in(pattern: Pattern, index: u32, grid: (u32, u32), seed: u64, pixel: u64) -> Vec2 {
    let jitter = match pattern {
        Pattern::Grid => Vec2::splat(0.5),
        Pattern::Stratified => {
            let mut rng = Rng::for_sample(seed, pixel, index as u64);
            Vec2::new(rng.next_f32(), rng.next_f32())
        }
        Pattern::Independent => {
            let mut rng = Rng::for_sample(seed, pixel, index as u64);
            return Vec2::new(rng.next_f32(), rng.next_f32());
        }
        Pattern::Sobol => return sobol_pair(index, pair_hash(seed, pixel, 0)),
    };
    let (nx, ny) = grid;
    let (cx, cy) = (index % nx, index / nx);
    Vec2::new((cx as f32 + jitter.x) / nx as f32, (cy as f32 + jitter.y) / ny as f32)
}

/// The random numbers of one sample of one pixel: the pixel offset first, then
/// one dimension (or pair of dimensions) per call, in a fixed order, so a
/// sample's numbers depend only on (seed, pixel, sample index).
#[derive(Clone, Debug)]
pub struct Sampler {
    rng: Rng,
    /// `rng` is seeded (it is seeded on first use: the recursive tracer
    /// never draws, and pays nothing).
    seeded: bool,
    sobol: bool,
    /// Sobol: a hash of (seed, pixel), the base of every dimension's hash;
    /// otherwise the seed of `rng`.
    base: u64,
    pixel: u64,
    index: u32,
    /// `index` bit-reversed, as the scrambles take it.
    index_rev: u32,
    pair: u32,
}

/// What the samples of one pixel share, hashed once for all of them: a
/// pixel's [`sample_offset`]s and [`Sampler`]s come from here with the same
/// values as from those functions.
#[derive(Clone, Copy, Debug)]
pub struct PixelStream {
    pattern: Pattern,
    seed: u64,
    pixel: u64,
    /// [`Sampler::base`].
    base: u64,
    /// Sobol: the hash of the pixel offset's dimension.
    offset_hash: u64,
}

impl PixelStream {
    /// The samples of pixel `pixel`.
    #[inline]
    pub fn new(pattern: Pattern, seed: u64, pixel: u64) -> Self {
        // Otherwise a different stream from the one `sample_offset` draws the jitter from.
        let base = if pattern == Pattern::Sobol { pixel_hash(seed, pixel) } else { seed ^ 0x6a09_e667_f3bc_c909 };
        Self { pattern, seed, pixel, base, offset_hash: dimension_hash(base, 0) }
    }

    /// [`sample_offset_in`] of sample `index`.
    #[inline]
    pub fn offset(&self, index: u32, grid: (u32, u32)) -> Vec2 {
        match self.pattern {
            Pattern::Sobol => sobol_pair(index, self.offset_hash),
            p => sample_offset_in(p, index, grid, self.seed, self.pixel),
        }
    }

    /// [`Sampler::new`] of sample `index`.
    #[inline]
    pub fn sampler(&self, index: u32) -> Sampler {
        Sampler {
            rng: Rng { state: 0, inc: 1 },
            seeded: false,
            sobol: self.pattern == Pattern::Sobol,
            base: self.base,
            pixel: self.pixel,
            index,
            index_rev: index.reverse_bits(),
            pair: 1,
        }
    }
}

impl Sampler {
    /// The stream of sample `index` of pixel `pixel`.
    pub fn new(pattern: Pattern, seed: u64, pixel: u64, index: u32) -> Self {
        PixelStream::new(pattern, seed, pixel).sampler(index)
    }

    #[inline]
    fn pcg(&mut self) -> &mut Rng {
        if !self.seeded {
            self.rng = Rng::for_sample(self.base, self.pixel, self.index as u64);
            self.seeded = true;
        }
        &mut self.rng
    }

    /// Past the Sobol dimensions, the rest of a sample comes from its own
    /// PCG32 stream.
    #[cold]
    fn leave_sobol(&mut self) {
        self.sobol = false;
        self.rng = Rng::for_sample(self.base, 0x0005_0b01, self.index as u64);
        self.seeded = true;
    }

    /// The next value in `[0, 1)`.
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        match self.next_pair() {
            // The Owen-scrambled, shuffled van der Corput sequence.
            Some(pair) => {
                let h = dimension_hash(self.base, pair);
                to_unit(laine_karras(shuffle(self.index_rev, h), (h >> 32) as u32).reverse_bits())
            }
            None => self.pcg().next_f32(),
        }
    }

    /// [`Sampler::next_1d`] when `needed`; otherwise the dimension is passed
    /// over without computing it (and 0 returned), so the dimensions after it
    /// get the same values either way.
    #[inline]
    pub fn next_1d_if(&mut self, needed: bool) -> f32 {
        if needed {
            return self.next_1d();
        }
        if self.next_pair().is_none() {
            self.pcg().next_u32();
        }
        0.0
    }

    /// The next point in `[0, 1)²`.
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        match self.next_pair() {
            Some(pair) => sobol_pair_rev(self.index_rev, dimension_hash(self.base, pair)),
            None => {
                let r = self.pcg();
                Vec2::new(r.next_f32(), r.next_f32())
            }
        }
    }

    /// The Sobol dimension (pair) the next draw takes, or `None` once the
    /// sample is past the Sobol dimensions (or never had them): its PCG32
    /// stream then serves the rest.
    #[inline(always)]
    fn next_pair(&mut self) -> Option<u32> {
        if self.sobol && self.pair >= SOBOL_PAIRS {
            self.leave_sobol();
        }
        if !self.sobol {
            return None;
        }
        self.pair += 1;
        Some(self.pair - 1)
    }
}

#[inline]
fn pixel_hash(seed: u64, pixel: u64) -> u64 {
    mix64(seed ^ mix64(pixel ^ 0x243f_6a88_85a3_08d3))
}

/// The hash of one dimension (pair) of a pixel's samples: `base` is already a
/// strong hash of (seed, pixel), so one multiply–xorshift round separates the
/// dimensions.
#[inline]
fn dimension_hash(base: u64, pair: u32) -> u64 {
    let h = (base ^ (pair as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h ^ (h >> 31)
}

#[inline]
fn pair_hash(seed: u64, pixel: u64, pair: u32) -> u64 {
    dimension_hash(pixel_hash(seed, pixel), pair)
}

/// Sobol points are used for this many dimensions (pairs) of a sample: the
/// pixel position and the six draws of the path tracer's first bounce, whose
/// stratification shows the most; later dimensions take PCG32 values, which
/// cost a fraction as much (measured on scene C at 64 spp: RMSE 0.00996
/// against 0.00992 with 13 pairs and 0.0293 with none, 10 % less time than
/// Sobol everywhere).
pub const SOBOL_PAIRS: u32 = 7;

/// Position `jitter ∈ [0, 1)²` inside grid cell `index` of `spp`, as an offset in `[0, 1)²`.
#[inline]
pub fn grid_offset(index: u32, spp: u32, jitter: Vec2) -> Vec2 {
    let (nx, ny) = grid_dims(spp);
    let (cx, cy) = (index % nx, index / nx);
    Vec2::new((cx as f32 + jitter.x) / nx as f32, (cy as f32 + jitter.y) / ny as f32)
}

#[cfg(test)]
mod tests {
    use super::filter::tent;
    use super::sobol::directions;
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
        let a: Vec<u32> = (0..4).map(|_| Rng::for_sample(1, 2, 3).next_u32()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(Rng::for_sample(1, 2, 3).next_u32(), Rng::for_sample(1, 2, 4).next_u32());
        assert_ne!(Rng::for_sample(1, 2, 3).next_u32(), Rng::for_sample(1, 3, 3).next_u32());
        assert_ne!(Rng::for_sample(1, 2, 3).next_u32(), Rng::for_sample(2, 2, 3).next_u32());
    }

    #[test]
    fn sobol_points_are_a_net_in_every_pixel_and_pair() {
        // 64 points of an Owen-scrambled (0,2)-sequence: every elementary
        // interval of area 1/64 (1×64, 2×32, …, 64×1 cells) holds exactly one.
        for (pixel, pair) in [(0u64, 0u32), (7, 1), (123_456, 5)] {
            let h = pair_hash(3, pixel, pair);
            let pts: Vec<Vec2> = (0..64).map(|i| sobol_pair(i, h)).collect();
            for k in 0..=6 {
                let (nx, ny) = (1u32 << k, 1u32 << (6 - k));
                let mut seen = vec![0u32; 64];
                for p in &pts {
                    let (cx, cy) = ((p.x * nx as f32) as u32, (p.y * ny as f32) as u32);
                    seen[(cy * nx + cx) as usize] += 1;
                }
                assert!(seen.iter().all(|&c| c == 1), "pixel {pixel} pair {pair}, {nx}x{ny}: {seen:?}");
            }
        }
    }

    #[test]
    fn sobol_streams_differ_by_pixel_and_dimension_and_are_reproducible() {
        let draw = |pixel, index| {
            let mut s = Sampler::new(Pattern::Sobol, 1, pixel, index);
            (s.next_2d(), s.next_1d(), s.next_2d())
        };
        assert_eq!(draw(5, 3), draw(5, 3));
        assert_ne!(draw(5, 3), draw(6, 3));
        let (a, b, c) = draw(5, 3);
        assert_ne!(a, c);
        assert!((0.0..1.0).contains(&b));
        // Each dimension is uniform over many pixels.
        let n = 20_000;
        let mean: f64 = (0..n).map(|p| draw(p, 0).2.y as f64).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
    }

    #[test]
    fn sobol_tables_match_the_direction_numbers() {
        let v = directions();
        for index in [0u32, 1, 2, 3, 5, 77, 1 << 19, 0xdead_beef, u32::MAX] {
            let y = (0..32).filter(|k| index & (1 << k) != 0).fold(0, |y, k| y ^ v[k]);
            assert_eq!(sobol2(index).1, y, "{index}");
        }
        // The second dimension of the first points: 0, 1/2, 3/4, 1/4, …
        let ys: Vec<u32> = (0..4).map(|i| sobol2(i).1 >> 30).collect();
        assert_eq!(ys, [0, 2, 3, 1]);
    }

    #[test]
    fn one_dimensional_sobol_values_stratify() {
        // 64 samples of one pixel in any single dimension fall one per 1/64 cell.
        for dim in 0..4 {
            let mut seen = [0u32; 64];
            for i in 0..64 {
                let mut s = Sampler::new(Pattern::Sobol, 9, 1234, i);
                for _ in 0..dim {
                    s.next_1d();
                }
                seen[(s.next_1d() * 64.0) as usize] += 1;
            }
            assert!(seen.iter().all(|&c| c == 1), "dimension {dim}: {seen:?}");
        }
    }

    #[test]
    fn quarter_sin_cos_is_within_1e7() {
        let n = 100_000;
        let worst = (0..=n)
            .map(|i| {
                let a = std::f32::consts::FRAC_PI_4 * (2.0 * i as f32 / n as f32 - 1.0);
                let (s, c) = sin_cos_quarter(a);
                let (ws, wc) = (a as f64).sin_cos();
                (s as f64 - ws).abs().max((c as f64 - wc).abs())
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-7, "worst error {worst:e}");
        // The disk's points stay on or in the circle.
        for i in 0..1000 {
            let d = square_to_disk(Vec2::new(i as f32 / 1000.0, (i * 7 % 1000) as f32 / 1000.0));
            assert!(d.length() <= 1.0 + 1e-6, "{d}");
        }
    }

    #[test]
    fn skipped_dimensions_leave_the_others_unchanged() {
        for pattern in [Pattern::Sobol, Pattern::Independent] {
            for index in [0, 5, 63] {
                let (mut all, mut some) =
                    (Sampler::new(pattern, 7, 1234, index), Sampler::new(pattern, 7, 1234, index));
                // Past the Sobol dimensions too.
                for d in 0..3 * SOBOL_PAIRS {
                    let want = all.next_1d();
                    let got = some.next_1d_if(d % 3 != 1);
                    if d % 3 == 1 {
                        assert_eq!(got, 0.0);
                    } else {
                        assert_eq!(got.to_bits(), want.to_bits(), "{pattern:?} sample {index} dimension {d}");
                    }
                    assert_eq!(all.next_2d(), some.next_2d(), "{pattern:?} sample {index} after dimension {d}");
                }
            }
        }
    }

    #[test]
    fn dimensions_past_the_sobol_ones_are_independent_and_reproducible() {
        let tail = |index| {
            let mut s = Sampler::new(Pattern::Sobol, 4, 99, index);
            for _ in 0..SOBOL_PAIRS {
                s.next_2d();
            }
            (s.next_1d(), s.next_2d())
        };
        assert_eq!(tail(3), tail(3));
        assert_ne!(tail(3), tail(4));
        let n = 20_000;
        let mean: f64 = (0..n).map(|i| tail(i).0 as f64).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
    }

    #[test]
    fn owen_scrambling_is_a_bijection_that_keeps_prefix_blocks() {
        // Points whose top k bits agree stay together: the scramble permutes
        // the elementary intervals of each level.
        let s = 0x1234_5678;
        let mut v: Vec<u32> = (0..256u32).map(|i| owen_scramble(i << 24, s) >> 24).collect();
        v.sort();
        assert_eq!(v, (0..256).collect::<Vec<_>>());
    }

    #[test]
    fn gaussian_offsets_follow_mitsubas_profile() {
        let fs = FilterSampler::new(Filter::GAUSSIAN);
        assert_eq!(fs.offset(Vec2::splat(0.5)), Vec2::splat(0.5));
        assert!((fs.offset(Vec2::ZERO).x - -1.5).abs() < 1e-5);
        // Histogram of x offsets against the normalised profile.
        let n = 200_000;
        let bins = 16;
        let mut h = vec![0u32; bins];
        for i in 0..n {
            let x = fs.offset(Vec2::new((i as f32 + 0.5) / n as f32, 0.5)).x - 0.5;
            h[(((x + 2.0) / 4.0 * bins as f32) as usize).min(bins - 1)] += 1;
        }
        let a = -2.0f64;
        let bias = (a * 4.0).exp();
        let w = |x: f64| (a * x * x).exp() - bias;
        let integral = |x0: f64, x1: f64| {
            (0..1000).map(|k| w(x0 + (x1 - x0) * (k as f64 + 0.5) / 1000.0)).sum::<f64>() * (x1 - x0) / 1000.0
        };
        let total = integral(-2.0, 2.0);
        for (b, &c) in h.iter().enumerate() {
            let x0 = -2.0 + 4.0 * b as f64 / bins as f64;
            let expect = integral(x0, x0 + 0.25) / total;
            assert!((c as f64 / n as f64 - expect).abs() < 2e-4, "bin {b}: {} vs {expect}", c as f64 / n as f64);
        }
    }

    #[test]
    fn warps_land_where_they_should() {
        let mut r = Rng::for_sample(1, 1, 1);
        for _ in 0..1000 {
            let u = Vec2::new(r.next_f32(), r.next_f32());
            assert!(square_to_disk(u).length() <= 1.0 + 1e-6);
            let b = square_to_triangle(u);
            assert!(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6);
            assert!((square_to_sphere(u).length() - 1.0).abs() < 1e-5);
            assert!(square_to_cone(u, 0.9).z >= 0.9 - 1e-6);
        }
    }

    #[test]
    fn uniform_mean_and_tent_range() {
        let mut r = Rng::for_sample(9, 9, 9);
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
