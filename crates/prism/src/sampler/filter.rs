//! Pixel filters, applied by importance sampling the sample offsets.

use crate::math::Vec2;

/// How samples are weighted around the pixel centre. By default a filter is
/// applied by importance sampling (pbrt-v4's way): the sample offset is drawn
/// from the filter's (separable) profile and every sample has weight 1, so
/// each pixel is independent of its neighbours. With `Settings::splat`
/// (Mitsuba 3's way) samples are uniform in their pixel and each adds to
/// every pixel its filter reaches, weighted by [`Filter::eval`].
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

    /// The filter's profile along one axis at `x` pixels from the centre, as
    /// Mitsuba 3 evaluates it: the box 1 on `[−½, ½)`, the tent `1 − |x|`,
    /// the Gaussian `exp(−x²/2σ²) − exp(−r²/2σ²)`; 0 beyond the radius.
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        match *self {
            Filter::Box => f32::from((-0.5..0.5).contains(&x)),
            Filter::Tent => (1.0 - x.abs()).max(0.0),
            Filter::Gaussian { stddev } => {
                let a = -1.0 / (2.0 * stddev * stddev);
                let r = self.radius();
                ((a * x * x).exp() - (a * r * r).exp()).max(0.0)
            }
        }
    }

    /// How many pixels each way a sample reaches when it is splatted: those
    /// whose centres lie within the radius of some point of its own pixel
    /// (0 for the box).
    pub fn splat_reach(&self) -> u32 {
        ((self.radius() + 0.5).ceil() as u32).saturating_sub(1)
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

/// Inverse CDF of the tent on [−1, 1].
pub(crate) fn tent(u: f32) -> f32 {
    if u < 0.5 { (2.0 * u).sqrt() - 1.0 } else { 1.0 - (2.0 - 2.0 * u).sqrt() }
}
