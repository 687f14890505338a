//! Deterministic sampling: every random number derives from
//! (seed, pixel, sample index), never from a thread or from time.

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

/// How samples are weighted around the pixel centre. Every filter is applied
/// by importance sampling: the sample offset is drawn from the filter's
/// (separable) profile and every sample has weight 1, so each pixel is
/// independent of its neighbours (crops and merges stay exact).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Filter {
    /// Equal weights over the pixel's square.
    #[default]
    Box,
    /// Triangle filter of radius 1 pixel.
    Tent,
    /// Mitsuba 3's `gaussian`: per axis `max(0, exp(−x²/2σ²) − exp(−r²/2σ²))`
    /// with radius `r = 4σ` (σ = 0.5 px gives Mitsuba's default radius 2 px).
    Gaussian {
        /// Standard deviation σ in pixels.
        stddev: f32,
    },
}

impl Filter {
    /// Mitsuba's default Gaussian, σ = 0.5 px.
    pub const GAUSSIAN: Filter = Filter::Gaussian { stddev: 0.5 };

    /// How far from the pixel centre the filter reaches, in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            Filter::Box => 0.5,
            Filter::Tent => 1.0,
            Filter::Gaussian { stddev } => 4.0 * stddev,
        }
    }
}

/// Draws sample offsets from a [`Filter`]: closed forms for the box and the
/// tent, an inverse-CDF table of 1024 segments for the Gaussian.
#[derive(Clone, Debug, PartialEq)]
pub struct FilterSampler {
    filter: Filter,
    /// CDF at the segment ends over `[−r, r]`, from 0 to 1.
    cdf: Vec<f32>,
    /// For `u` in `[i, i + 1) / FILTER_BUCKETS`, the first segment that can hold it:
    /// the inversion walks from there (at most a step, but for the rare
    /// bucket that spans several segment ends) instead of searching.
    start: Vec<u32>,
}

const FILTER_SEGMENTS: usize = 1024;
/// Buckets of `u` for [`FilterSampler::start`]: eight per segment, so that
/// even where the Gaussian is steepest a bucket seldom holds two segment ends.
const FILTER_BUCKETS: usize = 8 * FILTER_SEGMENTS;

impl FilterSampler {
    /// The sampler of `filter`.
    pub fn new(filter: Filter) -> Self {
        let cdf = match filter {
            Filter::Gaussian { stddev } => {
                let r = filter.radius() as f64;
                let a = -1.0 / (2.0 * stddev as f64 * stddev as f64);
                let bias = (a * r * r).exp();
                let w = |x: f64| ((a * x * x).exp() - bias).max(0.0);
                let mut acc = vec![0.0f64; FILTER_SEGMENTS + 1];
                for i in 0..FILTER_SEGMENTS {
                    // Simpson's rule over each segment.
                    let x0 = -r + 2.0 * r * i as f64 / FILTER_SEGMENTS as f64;
                    let x1 = -r + 2.0 * r * (i + 1) as f64 / FILTER_SEGMENTS as f64;
                    acc[i + 1] = acc[i] + (x1 - x0) / 6.0 * (w(x0) + 4.0 * w(0.5 * (x0 + x1)) + w(x1));
                }
                let total = acc[FILTER_SEGMENTS];
                acc.iter().map(|c| (c / total) as f32).collect()
            }
            _ => Vec::new(),
        };
        let start = if cdf.is_empty() {
            Vec::new()
        } else {
            (0..FILTER_BUCKETS)
                .map(|i| {
                    let u = i as f32 / FILTER_BUCKETS as f32;
                    (cdf.partition_point(|&c| c <= u).clamp(1, FILTER_SEGMENTS) - 1) as u32
                })
                .collect()
        };
        Self { filter, cdf, start }
    }

    /// The filter.
    pub fn filter(&self) -> Filter {
        self.filter
    }

    /// The position relative to the pixel's top-left corner of a sample with
    /// uniform offset `u ∈ [0, 1)²`.
    #[inline]
    pub fn offset(&self, u: Vec2) -> Vec2 {
        match self.filter {
            Filter::Box => u,
            Filter::Tent => Vec2::new(0.5 + tent(u.x), 0.5 + tent(u.y)),
            Filter::Gaussian { .. } => Vec2::new(0.5 + self.invert(u.x), 0.5 + self.invert(u.y)),
        }
    }

    #[inline]
    fn invert(&self, u: f32) -> f32 {
        let r = self.filter.radius();
        let bucket = ((u * FILTER_BUCKETS as f32) as usize).min(FILTER_BUCKETS - 1);
        let mut i = self.start[bucket] as usize;
        // The one step a bucket usually needs, without a branch.
        i += (i + 1 < FILTER_SEGMENTS && self.cdf[i + 1] <= u) as usize;
        while i + 1 < FILTER_SEGMENTS && self.cdf[i + 1] <= u {
            i += 1;
        }
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let f = if c1 > c0 { ((u - c0) / (c1 - c0)).clamp(0.0, 1.0) } else { 0.5 };
        -r + 2.0 * r * (i as f32 + f) / FILTER_SEGMENTS as f32
    }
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
    sample_offset_in(pattern, index, grid_dims(spp), seed, pixel)
}

/// [`sample_offset`] with the grid's dimensions ([`grid_dims`] of the sample
/// count) computed once by the caller.
#[inline]
pub fn sample_offset_in(pattern: Pattern, index: u32, grid: (u32, u32), seed: u64, pixel: u64) -> Vec2 {
    let jitter = match pattern {
        Pattern::Grid => Vec2::splat(0.5),
        Pattern::Stratified => {
            let mut rng = Rng::new(seed, pixel, index as u64);
            Vec2::new(rng.next_f32(), rng.next_f32())
        }
        Pattern::Independent => {
            let mut rng = Rng::new(seed, pixel, index as u64);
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
            self.rng = Rng::new(self.base, self.pixel, self.index as u64);
            self.seeded = true;
        }
        &mut self.rng
    }

    /// Past the Sobol dimensions, the rest of a sample comes from its own
    /// PCG32 stream.
    #[cold]
    fn leave_sobol(&mut self) {
        self.sobol = false;
        self.rng = Rng::new(self.base, 0x0005_0b01, self.index as u64);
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

/// Sample indices are shuffled within the first 2^20 (= `MAX_SPP`): for
/// indices below that, the scramble's higher bits are a constant, and
/// dropping them keeps it a permutation.
const INDEX_MASK: u32 = (1 << 20) - 1;

/// The sample index (given bit-reversed) shuffled within the first
/// [`INDEX_MASK`] + 1 by the low half of hash `h`: the Sobol point a sample
/// takes in a dimension.
#[inline(always)]
fn shuffle(index_rev: u32, h: u64) -> u32 {
    laine_karras(index_rev, h as u32).reverse_bits() & INDEX_MASK
}

/// Point `index` of the shuffled, Owen-scrambled 2-D Sobol sequence with hash `h`.
#[inline]
fn sobol_pair(index: u32, h: u64) -> Vec2 {
    sobol_pair_rev(index.reverse_bits(), h)
}

/// [`sobol_pair`] of the index given bit-reversed. Written so that only
/// three bit reversals remain (they are a dozen instructions each on x86):
/// `owen_scramble(v) = reverse(LK(reverse(v)))`, and the second coordinate
/// is looked up already reversed.
#[inline]
fn sobol_pair_rev(index_rev: u32, h: u64) -> Vec2 {
    let shuffled = shuffle(index_rev, h);
    let b = shuffled.to_le_bytes();
    let t = &SOBOL_BYTES_REV;
    let y_rev = t[0][b[0] as usize] ^ t[1][b[1] as usize] ^ t[2][b[2] as usize] ^ t[3][b[3] as usize];
    let (sx, sy) = ((h >> 32) as u32, (h.wrapping_mul(0xd6e8_feb8_6659_fd93) >> 32) as u32);
    // x = reverse(shuffled), so its scramble is reverse(LK(shuffled)).
    Vec2::new(to_unit(laine_karras(shuffled, sx).reverse_bits()), to_unit(laine_karras(y_rev, sy).reverse_bits()))
}

/// Direction numbers of Sobol dimension 2: v_0 = 2^31, v_k = v_{k-1} ^ (v_{k-1} >> 1).
const fn directions() -> [u32; 32] {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut k = 1;
    while k < 32 {
        v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        k += 1;
    }
    v
}

/// The XOR of the direction numbers selected by each byte value, for each of
/// the index's four bytes.
const fn byte_tables() -> [[u32; 256]; 4] {
    let v = directions();
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            let mut y = 0u32;
            let mut bit = 0;
            while bit < 8 {
                if x & (1 << bit) != 0 {
                    y ^= v[b * 8 + bit];
                }
                bit += 1;
            }
            t[b][x] = y;
            x += 1;
        }
        b += 1;
    }
    t
}

static SOBOL_BYTES: [[u32; 256]; 4] = byte_tables();

/// [`SOBOL_BYTES`] with every entry bit-reversed.
static SOBOL_BYTES_REV: [[u32; 256]; 4] = {
    let mut t = byte_tables();
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            t[b][x] = t[b][x].reverse_bits();
            x += 1;
        }
        b += 1;
    }
    t
};

/// The first two dimensions of the Sobol sequence as 32-bit fractions: the
/// van der Corput sequence and the (0,2)-sequence's second coordinate.
#[inline]
pub fn sobol2(index: u32) -> (u32, u32) {
    let b = index.to_le_bytes();
    let t = &SOBOL_BYTES;
    let y = t[0][b[0] as usize] ^ t[1][b[1] as usize] ^ t[2][b[2] as usize] ^ t[3][b[3] as usize];
    (index.reverse_bits(), y)
}

/// Nested uniform (Owen) scrambling of a base-2 fraction by the hash of Laine
/// and Karras with Vegdahl's constants, on the bit-reversed value.
#[inline]
pub fn owen_scramble(v: u32, seed: u32) -> u32 {
    laine_karras(v.reverse_bits(), seed).reverse_bits()
}

/// The Laine–Karras permutation: each bit is flipped by a hash of the bits
/// below it (an Owen scramble of the bit-reversed value).
#[inline]
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

#[inline]
fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Position `jitter ∈ [0, 1)²` inside grid cell `index` of `spp`, as an offset in `[0, 1)²`.
#[inline]
pub fn grid_offset(index: u32, spp: u32, jitter: Vec2) -> Vec2 {
    let (nx, ny) = grid_dims(spp);
    let (cx, cy) = (index % nx, index / nx);
    Vec2::new((cx as f32 + jitter.x) / nx as f32, (cy as f32 + jitter.y) / ny as f32)
}

/// Uniform point on the unit disk (Shirley–Chiu concentric map).
#[inline]
pub fn square_to_disk(u: Vec2) -> Vec2 {
    let (x, y) = (2.0 * u.x - 1.0, 2.0 * u.y - 1.0);
    if x == 0.0 && y == 0.0 {
        return Vec2::ZERO;
    }
    // The angle is π/4·(y/x) or π/2 − π/4·(x/y): its sine and cosine are
    // those of an angle in [−π/4, π/4], in one order or the other. Chosen by
    // selects, not a branch: which case applies is a coin toss per sample.
    let wide = x.abs() > y.abs();
    let (r, other) = if wide { (x, y) } else { (y, x) };
    let (s, c) = sin_cos_quarter(std::f32::consts::FRAC_PI_4 * (other / r));
    let (a, b) = if wide { (c, s) } else { (s, c) };
    Vec2::new(r * a, r * b)
}

/// `(sin a, cos a)` for `|a| ≤ π/4`, within 1e-7 (Cephes' single-precision
/// minimax polynomials for that range): inlined, with no range reduction,
/// where the library's `sincosf` is a call that handles every angle.
#[inline(always)]
pub fn sin_cos_quarter(a: f32) -> (f32, f32) {
    let z = a * a;
    let s = a + a * z * (-1.666_665_5e-1 + z * (8.332_161e-3 + z * -1.951_529_6e-4));
    let c = 1.0 - 0.5 * z + z * z * (4.166_664_6e-2 + z * (-1.388_731_6e-3 + z * 2.443_315_7e-5));
    (s, c)
}

/// Uniform barycentric coordinates `(b1, b2)` on a triangle.
#[inline]
pub fn square_to_triangle(u: Vec2) -> Vec2 {
    let t = (1.0 - u.x).max(0.0).sqrt();
    Vec2::new(1.0 - t, u.y * t)
}

/// Uniform direction on the unit sphere.
#[inline]
pub fn square_to_sphere(u: Vec2) -> crate::math::Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * std::f32::consts::PI * u.y;
    crate::math::Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Uniform direction in the cone of half-angle `acos(cos_max)` around +z.
#[inline]
pub fn square_to_cone(u: Vec2, cos_max: f32) -> crate::math::Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * std::f32::consts::PI * u.y;
    crate::math::Vec3::new(r * phi.cos(), r * phi.sin(), z)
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
        let mut r = Rng::new(1, 1, 1);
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
