//! Piecewise-constant distributions for choosing lights, triangles of an area
//! light and pixels of an environment map in proportion to their weight.

use crate::math::Vec2;

/// A discrete / piecewise-constant distribution over `n` cells of `[0, 1)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    /// Cell weights as given (non-negative).
    func: Vec<f32>,
    /// Normalised CDF at the cell ends, `n + 1` values from 0 to 1.
    cdf: Vec<f32>,
    /// Sum of the weights.
    total: f64,
}

impl Distribution1D {
    /// The distribution of `weights` (negative and non-finite weights count as 0).
    /// All-zero weights give the uniform distribution.
    pub fn new(weights: &[f32]) -> Self {
        let func: Vec<f32> = weights.iter().map(|&w| if w.is_finite() && w > 0.0 { w } else { 0.0 }).collect();
        let total: f64 = func.iter().map(|&w| w as f64).sum();
        let n = func.len().max(1);
        let mut cdf = Vec::with_capacity(n + 1);
        cdf.push(0.0f32);
        let mut acc = 0.0f64;
        for i in 0..func.len() {
            acc += if total > 0.0 { func[i] as f64 } else { 1.0 };
            let norm = if total > 0.0 { total } else { func.len() as f64 };
            cdf.push((acc / norm) as f32);
        }
        if let Some(last) = cdf.last_mut() {
            *last = 1.0;
        }
        Self { func, cdf, total }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// True when there are no cells.
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// Sum of the weights.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Probability of choosing cell `i`.
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        self.cdf[i + 1] - self.cdf[i]
    }

    /// A cell chosen with probability `pmf`, and `u` rescaled to `[0, 1)` within it.
    #[inline]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32) {
        let n = self.func.len();
        if n == 1 {
            return (0, u);
        }
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, n) - 1;
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let rest = if c1 > c0 { ((u - c0) / (c1 - c0)).clamp(0.0, 1.0 - f32::EPSILON / 2.0) } else { 0.0 };
        (i, rest)
    }

    /// A point in `[0, 1)` with density `pdf_continuous`, and its cell.
    #[inline]
    pub fn sample_continuous(&self, u: f32) -> (f32, usize) {
        let (i, rest) = self.sample_discrete(u);
        ((i as f32 + rest) / self.func.len() as f32, i)
    }

    /// Density on `[0, 1)` of the cell holding `x`.
    #[inline]
    pub fn pdf_continuous(&self, x: f32) -> f32 {
        let n = self.func.len();
        let i = ((x * n as f32) as usize).min(n - 1);
        self.pmf(i) * n as f32
    }
}

/// A piecewise-constant density over `[0, 1)²` from a `width × height` grid
/// of weights (row 0 at `v = 0`): a marginal over rows, a conditional per row.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    rows: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The density of `weights`, row-major, `width × height`.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Self {
        let rows: Vec<Distribution1D> =
            (0..height).map(|y| Distribution1D::new(&weights[y * width..(y + 1) * width])).collect();
        let marginal = Distribution1D::new(&rows.iter().map(|r| r.total() as f32).collect::<Vec<_>>());
        Self { rows, marginal }
    }

    /// A point with density [`Distribution2D::pdf`].
    #[inline]
    pub fn sample(&self, u: Vec2) -> Vec2 {
        let (v, row) = self.marginal.sample_continuous(u.y);
        let (x, _) = self.rows[row].sample_continuous(u.x);
        Vec2::new(x, v)
    }

    /// The density at `p ∈ [0, 1)²`.
    #[inline]
    pub fn pdf(&self, p: Vec2) -> f32 {
        let h = self.rows.len();
        let row = ((p.y * h as f32) as usize).min(h - 1);
        self.marginal.pdf_continuous(p.y) * self.rows[row].pdf_continuous(p.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Rng;

    #[test]
    fn discrete_sampling_follows_the_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0]);
        assert_eq!((d.pmf(0), d.pmf(1), d.pmf(2)), (0.25, 0.0, 0.75));
        let mut count = [0u32; 3];
        for i in 0..4000 {
            count[d.sample_discrete((i as f32 + 0.5) / 4000.0).0] += 1;
        }
        assert_eq!(count, [1000, 0, 3000]);
        let z = Distribution1D::new(&[0.0, 0.0]);
        assert_eq!(z.pmf(0), 0.5);
    }

    #[test]
    fn two_d_density_integrates_to_one_and_matches_samples() {
        let (w, h) = (8, 4);
        let weights: Vec<f32> = (0..w * h).map(|i| (i % 5) as f32 + 0.5 * (i / 7) as f32).collect();
        let d = Distribution2D::new(&weights, w, h);
        let mut integral = 0.0;
        for y in 0..h {
            for x in 0..w {
                integral += d.pdf(Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32)) as f64;
            }
        }
        assert!((integral / (w * h) as f64 - 1.0).abs() < 1e-5, "{integral}");
        let total: f32 = weights.iter().sum();
        let mut hist = vec![0u32; w * h];
        let mut rng = Rng::for_sample(1, 2, 3);
        let n = 200_000;
        for _ in 0..n {
            let p = d.sample(Vec2::new(rng.next_f32(), rng.next_f32()));
            hist[((p.y * h as f32) as usize) * w + (p.x * w as f32) as usize] += 1;
        }
        for (i, &c) in hist.iter().enumerate() {
            let expect = weights[i] / total;
            assert!((c as f32 / n as f32 - expect).abs() < 0.004, "cell {i}");
        }
    }
}
