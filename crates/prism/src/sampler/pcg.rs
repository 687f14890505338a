//! PCG32 (XSH-RR 64/32, O'Neill 2014): the generator behind every
//! non-Sobol random number, and the hash that seeds it per sample.

/// PCG32: a small, fast generator with 2^63 selectable streams.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pcg32 {
    pub(crate) state: u64,
    pub(crate) inc: u64,
}

/// The generator of a sample's random numbers ([`Pcg32::for_sample`]).
pub type Rng = Pcg32;

/// SplitMix64 finaliser: a strong 64-bit mix.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Pcg32 {
    /// Seeded as `pcg32_srandom_r(initstate, initseq)` of pcg-random.org
    /// (the same generator as `rand_pcg::Pcg32::new`).
    pub fn new(initstate: u64, initseq: u64) -> Self {
        let mut r = Self { state: 0, inc: (initseq << 1) | 1 };
        r.next_u32();
        r.state = r.state.wrapping_add(initstate);
        r.next_u32();
        r
    }

    /// The stream for sample `sample` of pixel `pixel` under `seed`: the
    /// generator seeded by a hash of the three.
    pub fn for_sample(seed: u64, pixel: u64, sample: u64) -> Self {
        let a = mix64(seed ^ mix64(pixel ^ mix64(sample)));
        Self::new(a, mix64(a ^ 0x5851_f42d_4c95_7f2d))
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

    /// Uniform in [0, 1): `next_u32() · 2⁻³²`, exact in `f64`.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        f64::from(self.next_u32()) * (1.0 / 4_294_967_296.0)
    }
}
