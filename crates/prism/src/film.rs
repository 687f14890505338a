//! Progressive rendering into a [`Film`] of per-pixel `f64` sums: sample
//! ranges, crops, passes, cancellation, resumption and merging.
//!
//! # Why the sums are bit-identical however the work is split
//!
//! Each pixel's samples are summed along a fixed binary tree over the sample
//! index: the sum of an *aligned block* `[s, s + 2^k)` (with `s` a multiple of
//! `2^k`) is, by definition, the `f64` sum of its two halves' sums, and a
//! block of one sample is that sample's value (0 for a NaN or infinite
//! sample, which is counted in [`Film::nonfinite`] instead and never added).
//! A film holding the samples `[a, b)` keeps the sums of the canonical
//! decomposition of `[a, b)` into maximal aligned blocks (at most about
//! `2·log2(b − a)` of them). Adding samples or merging two films of adjacent
//! ranges only ever combines two sibling blocks into their parent, which
//! gives exactly the parent's sum by definition, so the blocks of `[0, n)`
//! are the same numbers whether the samples came in one pass, in many passes
//! with interruptions between them, or as parts rendered elsewhere. The
//! pixel value is then the left-to-right `f64` sum of those blocks divided by
//! the count of finite samples, rounded once to `f32`.
//!
//! This is not the same arithmetic as [`render`](crate::render()) (an `f32`
//! running sum), so the two may differ in the last bit of a pixel.

use crate::image::Image;
use crate::integrator::{RayCounts, radiance};
use crate::math::Color;
use crate::render::{RenderError, RenderOptions, RenderStats, TILE, for_samples};
use crate::scene::Scene;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A rectangle of pixels `[x0, x1) × [y0, y1)`, row 0 at the top.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Crop {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Crop {
    /// The whole `width × height` image.
    pub fn full(width: u32, height: u32) -> Self {
        Self { x0: 0, y0: 0, x1: width, y1: height }
    }

    /// Columns.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Rows.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Pixels inside.
    pub fn area(&self) -> usize {
        self.width() as usize * self.height() as usize
    }

    /// Whether it has no pixels or does not fit a `width × height` image.
    pub fn is_valid_in(&self, width: u32, height: u32) -> bool {
        self.x0 < self.x1 && self.y0 < self.y1 && self.x1 <= width && self.y1 <= height
    }

    /// Whether pixel `(x, y)` is inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        (self.x0..self.x1).contains(&x) && (self.y0..self.y1).contains(&y)
    }

    /// Whether the two share a pixel.
    pub fn overlaps(&self, o: &Crop) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
}

/// An aligned block of sample indices `[start, start + len)`: `len` is a power
/// of two and `start` a multiple of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Block {
    /// First sample index.
    pub start: u64,
    /// Number of samples, a power of two.
    pub len: u64,
}

impl Block {
    /// One past the last sample index.
    pub fn end(&self) -> u64 {
        self.start + self.len
    }

    /// Whether `self` is the left and `next` the right half of one block.
    fn is_left_sibling_of(&self, next: &Block) -> bool {
        self.len == next.len && self.start % (2 * self.len) == 0 && self.end() == next.start
    }
}

/// The canonical decomposition of `[a, b)` into maximal aligned blocks.
pub fn blocks_of(range: Range<u32>) -> Vec<Block> {
    let mut stack: Vec<(Block, [f64; 3])> = Vec::new();
    for i in range {
        push(&mut stack, Block { start: i as u64, len: 1 }, [0.0; 3]);
    }
    stack.into_iter().map(|(b, _)| b).collect()
}

/// Pushes a block sum and combines siblings at the top of the stack.
#[inline]
fn push(stack: &mut Vec<(Block, [f64; 3])>, block: Block, sum: [f64; 3]) {
    stack.push((block, sum));
    while stack.len() >= 2 {
        let (r, rs) = stack[stack.len() - 1];
        let (l, ls) = stack[stack.len() - 2];
        if !l.is_left_sibling_of(&r) {
            break;
        }
        stack.truncate(stack.len() - 2);
        stack.push((Block { start: l.start, len: 2 * l.len }, [ls[0] + rs[0], ls[1] + rs[1], ls[2] + rs[2]]));
    }
}

/// Accumulated samples of a sample range over a crop of an image.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    /// Width of the whole image.
    pub width: u32,
    /// Height of the whole image.
    pub height: u32,
    /// The pixels this film holds.
    pub crop: Crop,
    /// The sample indices every pixel holds, `[start, end)`.
    pub samples: Range<u32>,
    /// The blocks of `samples` ([`blocks_of`]).
    pub blocks: Vec<Block>,
    /// `crop.area() × blocks.len()` sums, pixel-major (row-major over the
    /// crop), each pixel's blocks in sample order; RGB.
    pub sums: Vec<[f64; 3]>,
    /// Finite samples of each pixel of the crop.
    pub counts: Vec<u32>,
    /// NaN or infinite samples left out.
    pub nonfinite: u64,
}

/// Why films could not be merged; each names parts by index.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no parts to merge")]
    Empty,
    /// Parts of different image sizes.
    #[error("part {0} is {1}x{2} but part 0 is {3}x{4}")]
    Size(usize, u32, u32, u32, u32),
    /// Two parts hold the same samples of the same pixels.
    #[error("parts {0} and {1} overlap: both hold samples of the same pixels")]
    Overlap(usize, usize),
    /// The parts leave samples of some pixel out, or cover pixels unevenly.
    #[error("the parts do not fit together: pixel ({x}, {y}) has samples {have:?} of the {want:?} that pixel ({x0}, {y0}) has", x0 = .first.0, y0 = .first.1)]
    Gap {
        /// Column.
        x: u32,
        /// Row.
        y: u32,
        /// The sample ranges it has, in order.
        have: Vec<Range<u32>>,
        /// The pixel it is compared with.
        first: (u32, u32),
        /// What that pixel has.
        want: Vec<Range<u32>>,
    },
}

impl Film {
    /// An empty film of `crop` whose samples will start at index `start`.
    pub fn new(width: u32, height: u32, crop: Crop, start: u32) -> Self {
        Self {
            width,
            height,
            crop,
            samples: start..start,
            blocks: Vec::new(),
            sums: Vec::new(),
            counts: vec![0; crop.area()],
            nonfinite: 0,
        }
    }

    /// Checks the invariants a film read from elsewhere must hold.
    pub fn is_consistent(&self) -> bool {
        self.crop.is_valid_in(self.width, self.height)
            && self.samples.start <= self.samples.end
            && self.blocks == blocks_of(self.samples.clone())
            && self.sums.len() == self.crop.area() * self.blocks.len()
            && self.counts.len() == self.crop.area()
            && self.counts.iter().all(|&c| c <= self.samples.len() as u32)
    }

    /// The mean of pixel `i` of the crop (row-major).
    fn mean(&self, i: usize) -> Color {
        let nb = self.blocks.len();
        let mut s = [0.0f64; 3];
        for b in &self.sums[i * nb..(i + 1) * nb] {
            for c in 0..3 {
                s[c] += b[c];
            }
        }
        let n = self.counts[i];
        if n == 0 {
            return Color::ZERO;
        }
        let n = n as f64;
        Color::new((s[0] / n) as f32, (s[1] / n) as f32, (s[2] / n) as f32)
    }

    /// The image so far: the whole image size, each pixel of the crop the
    /// mean of its finite samples, black elsewhere.
    pub fn image(&self) -> Image {
        let mut image = Image::new(self.width, self.height);
        let cw = self.crop.width();
        for i in 0..self.crop.area() {
            let (x, y) = (self.crop.x0 + i as u32 % cw, self.crop.y0 + i as u32 / cw);
            image.pixels[(y * self.width + x) as usize] = self.mean(i);
        }
        image
    }

    /// Merges films of disjoint sample ranges and crops into one over the
    /// bounding box of their crops. Every pixel of it must end up with the
    /// same contiguous sample range, so the result equals one render of it
    /// bit for bit. Parts may come in any order.
    pub fn merge(parts: &[&Film]) -> Result<Film, MergeError> {
        let first = parts.first().ok_or(MergeError::Empty)?;
        let (w, h) = (first.width, first.height);
        for (i, p) in parts.iter().enumerate() {
            if (p.width, p.height) != (w, h) {
                return Err(MergeError::Size(i, p.width, p.height, w, h));
            }
        }
        for i in 0..parts.len() {
            for j in i + 1..parts.len() {
                let (a, b) = (parts[i], parts[j]);
                let ranges_meet = a.samples.start < b.samples.end && b.samples.start < a.samples.end;
                if a.crop.overlaps(&b.crop) && ranges_meet {
                    return Err(MergeError::Overlap(i, j));
                }
            }
        }
        let crop = parts.iter().skip(1).fold(first.crop, |c, p| Crop {
            x0: c.x0.min(p.crop.x0),
            y0: c.y0.min(p.crop.y0),
            x1: c.x1.max(p.crop.x1),
            y1: c.y1.max(p.crop.y1),
        });
        // Parts by sample range, so each pixel's blocks come in sample order.
        let mut order: Vec<usize> = (0..parts.len()).collect();
        order.sort_by_key(|&i| parts[i].samples.start);
        let covering = |x: u32, y: u32| -> Vec<usize> {
            order.iter().copied().filter(|&i| parts[i].crop.contains(x, y) && !parts[i].samples.is_empty()).collect()
        };
        let ranges = |c: &[usize]| c.iter().map(|&i| parts[i].samples.clone()).collect::<Vec<_>>();
        // The samples a pixel holds, if they are one contiguous range.
        let union = |r: &[Range<u32>]| -> Option<Range<u32>> {
            let contiguous = r.windows(2).all(|p| p[0].end == p[1].start);
            (contiguous && !r.is_empty()).then(|| r[0].start..r[r.len() - 1].end)
        };
        let want_ranges = ranges(&covering(crop.x0, crop.y0));
        let total = union(&want_ranges).unwrap_or(0..0);
        let mut out = Film::new(w, h, crop, total.start);
        out.samples = total.clone();
        out.blocks = blocks_of(total.clone());
        out.sums.reserve(crop.area() * out.blocks.len());
        out.counts.clear();
        let mut stack = Vec::new();
        for y in crop.y0..crop.y1 {
            for x in crop.x0..crop.x1 {
                let have = covering(x, y);
                let have_ranges = ranges(&have);
                if total.is_empty() || union(&have_ranges) != Some(total.clone()) {
                    let want = want_ranges.clone();
                    return Err(MergeError::Gap { x, y, have: have_ranges, first: (crop.x0, crop.y0), want });
                }
                stack.clear();
                let mut count = 0;
                for &i in &have {
                    let p = parts[i];
                    let k = ((y - p.crop.y0) * p.crop.width() + (x - p.crop.x0)) as usize;
                    let nb = p.blocks.len();
                    for (b, s) in p.blocks.iter().zip(&p.sums[k * nb..(k + 1) * nb]) {
                        push(&mut stack, *b, *s);
                    }
                    count += p.counts[k];
                }
                debug_assert_eq!(stack.iter().map(|e| e.0).collect::<Vec<_>>(), out.blocks);
                out.sums.extend(stack.iter().map(|e| e.1));
                out.counts.push(count);
            }
        }
        out.nonfinite = parts.iter().map(|p| p.nonfinite).sum();
        Ok(out)
    }
}

/// How [`render_film`] splits its samples into passes. Passes decide only
/// where a render can stop and how often the caller hears of it: the film's
/// sums do not depend on them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Passes {
    /// Passes of this many samples (at least 1) whose boundaries are multiples
    /// of it (the first and last pass may be shorter).
    Fixed(u32),
    /// Passes of a power of two of samples, aligned to it, starting at one
    /// sample; after each pass the next is the largest power of two that the
    /// measured time per sample fits in this long (at most 16× the last), so
    /// a pass takes about this long or less, except that a pass of one sample
    /// may take longer, and a short render needs few passes.
    Timed(Duration),
}

/// How [`render_film`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Finish {
    /// Every sample of the requested range is in the film.
    Complete,
    /// The cancellation flag was set; the film holds the passes finished.
    Cancelled,
}

/// Adds samples `film.samples.end .. end` to `film` in [`Passes`].
/// `cancel` is checked before each pass; `after_pass` is called after each
/// with the film so far and the stats of this call. NaN and infinite samples
/// never reach the film; they are counted in the film and in the stats.
pub fn render_film(
    scene: &Scene,
    film: &mut Film,
    end: u32,
    passes: Passes,
    options: &RenderOptions,
    cancel: &AtomicBool,
    after_pass: &mut dyn FnMut(&Film, &RenderStats),
) -> Result<(Finish, RenderStats), RenderError> {
    let start = Instant::now();
    let fits = (film.width, film.height) == (scene.settings.width, scene.settings.height);
    if !film.is_consistent() || !fits {
        return Err(RenderError::Film);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|source| RenderError::Threads { threads: options.threads, source })?;
    let mut stats = RenderStats { threads: pool.current_num_threads(), ..Default::default() };
    let mut pass_spp = match passes {
        Passes::Fixed(n) => n.max(1),
        Passes::Timed(_) => 1,
    };
    while film.samples.end < end {
        if cancel.load(Ordering::SeqCst) {
            stats.time = start.elapsed();
            return Ok((Finish::Cancelled, stats));
        }
        let from = film.samples.end;
        let to = ((from / pass_spp + 1).saturating_mul(pass_spp)).min(end);
        let pass_start = Instant::now();
        let (rays, nonfinite) = pool.install(|| render_pass(scene, film, to));
        if let Passes::Timed(t) = passes {
            let per_sample = pass_start.elapsed().as_secs_f64() / f64::from((to - from).max(1));
            let fit = (t.as_secs_f64() / per_sample.max(1e-9)).min(f64::from(1u32 << 20)) as u32;
            let fit = if fit == 0 { 1 } else { 1 << fit.ilog2() };
            pass_spp = fit.clamp(1, pass_spp.saturating_mul(16));
        }
        stats.rays.add(&rays);
        stats.nonfinite += nonfinite;
        stats.time = start.elapsed();
        after_pass(film, &stats);
    }
    stats.time = start.elapsed();
    Ok((Finish::Complete, stats))
}

/// A tile's new block sums and counts, its rays and non-finite samples.
type TileOut = (Vec<[f64; 3]>, Vec<u32>, RayCounts, u64);

/// Adds samples `film.samples.end .. to` to every pixel of the crop.
fn render_pass(scene: &Scene, film: &mut Film, to: u32) -> (RayCounts, u64) {
    let crop = film.crop;
    let (tx, ty) = (crop.width().div_ceil(TILE), crop.height().div_ceil(TILE));
    let from = film.samples.end;
    let new_blocks = blocks_of(film.samples.start..to);
    let film_ref: &Film = film;
    let tiles: Vec<TileOut> = (0..tx * ty)
        .into_par_iter()
        .map(|t| {
            let (x0, y0) = (crop.x0 + t % tx * TILE, crop.y0 + t / tx * TILE);
            let (x1, y1) = ((x0 + TILE).min(crop.x1), (y0 + TILE).min(crop.y1));
            let mut rays = RayCounts::default();
            let mut nonfinite = 0;
            let mut sums = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize * new_blocks.len());
            let mut counts = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
            let mut stack = Vec::with_capacity(64);
            let mut buf = Vec::new();
            let nb = film_ref.blocks.len();
            for y in y0..y1 {
                for x in x0..x1 {
                    let k = ((y - crop.y0) * crop.width() + (x - crop.x0)) as usize;
                    stack.clear();
                    for (b, s) in film_ref.blocks.iter().zip(&film_ref.sums[k * nb..(k + 1) * nb]) {
                        stack.push((*b, *s));
                    }
                    let mut n = film_ref.counts[k];
                    for_samples(scene, x, y, from..to, &mut buf, |i, ray, sampler| {
                        let l = radiance(scene, ray, sampler, &mut rays);
                        let v = if l.is_finite() {
                            n += 1;
                            [l.x as f64, l.y as f64, l.z as f64]
                        } else {
                            nonfinite += 1;
                            [0.0; 3]
                        };
                        push(&mut stack, Block { start: i as u64, len: 1 }, v);
                    });
                    debug_assert_eq!(stack.len(), new_blocks.len());
                    sums.extend(stack.iter().map(|e| e.1));
                    counts.push(n);
                }
            }
            (sums, counts, rays, nonfinite)
        })
        .collect();
    let nb = new_blocks.len();
    let mut sums = vec![[0.0; 3]; crop.area() * nb];
    let mut rays = RayCounts::default();
    let mut nonfinite = 0;
    for (t, (tile_sums, tile_counts, r, nf)) in tiles.into_iter().enumerate() {
        let t = t as u32;
        let (x0, y0) = (t % tx * TILE, t / tx * TILE);
        let tw = TILE.min(crop.width() - x0);
        for (i, n) in tile_counts.into_iter().enumerate() {
            let k = ((y0 + i as u32 / tw) * crop.width() + x0 + i as u32 % tw) as usize;
            film.counts[k] = n;
            sums[k * nb..(k + 1) * nb].copy_from_slice(&tile_sums[i * nb..(i + 1) * nb]);
        }
        rays.add(&r);
        nonfinite += nf;
    }
    film.sums = sums;
    film.blocks = new_blocks;
    film.samples.end = to;
    film.nonfinite += nonfinite;
    (rays, nonfinite)
}
