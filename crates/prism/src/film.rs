//! The [`Film`]: per-pixel `f64` sums of a sample range over a crop, which
//! renders fill pass by pass ([`crate::render`](mod@crate::render)) and which merge exactly.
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
//! Every render accumulates this way, a one-shot [`render`](crate::render())
//! as much as a resumed or merged one, so they all give the same bits.

mod merge;

pub use merge::{FilmShape, MergePlan};

use crate::image::Image;
use crate::math::Color;
use std::ops::Range;

/// The widest splat a film holds, in pixels each way (a Gaussian of σ = 2 px
/// reaches 8).
pub const MAX_SPLAT: u32 = 8;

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
        self.len == next.len && self.start.is_multiple_of(2 * self.len) && self.end() == next.start
    }
}

/// The canonical decomposition of `[a, b)` into maximal aligned blocks.
pub fn blocks_of(range: Range<u32>) -> Vec<Block> {
    let mut stack = Stack::new(0);
    for i in range {
        stack.push(Block { start: i as u64, len: 1 }, &[]);
    }
    stack.blocks
}

/// How many `f64` sums a film keeps per pixel and block: RGB when each
/// sample adds to its own pixel (`splat == 0`), and when it is splatted over
/// the `(2·splat + 1)²` pixels around its own, the weighted RGB and the weight
/// it gave each of them (4 sums per neighbour, neighbours row-major from
/// `(−splat, −splat)`).
pub fn channels(splat: u32) -> usize {
    let side = 2 * splat as usize + 1;
    if splat == 0 { 3 } else { 4 * side * side }
}

/// One pixel's block sums while samples are added to it: the blocks in
/// sample order and their sums, `c` values each.
#[derive(Clone, Debug)]
pub(crate) struct Stack {
    pub blocks: Vec<Block>,
    pub sums: Vec<f64>,
    c: usize,
}

impl Stack {
    /// An empty stack of blocks of `c` values.
    pub fn new(c: usize) -> Self {
        Self { blocks: Vec::with_capacity(64), sums: Vec::with_capacity(64 * c), c }
    }

    /// Empties it.
    pub fn clear(&mut self) {
        self.blocks.clear();
        self.sums.clear();
    }

    /// Pushes a block sum and combines siblings at the top of the stack: the
    /// parent's sums are the left child's plus the right child's.
    #[inline]
    pub fn push(&mut self, block: Block, sum: &[f64]) {
        self.push_with(block, |s| s.extend_from_slice(sum));
    }

    /// [`Stack::push`] of a block whose sums are all 0.
    #[inline]
    pub fn push_zeros(&mut self, block: Block) {
        let c = self.c;
        self.push_with(block, |s| s.resize(s.len() + c, 0.0));
    }

    /// [`Stack::push`] of the sums `write` appends (`c` of them), written in place.
    #[inline]
    pub fn push_with(&mut self, block: Block, write: impl FnOnce(&mut Vec<f64>)) {
        let n = self.sums.len();
        write(&mut self.sums);
        debug_assert_eq!(self.sums.len(), n + self.c);
        self.blocks.push(block);
        let c = self.c;
        while let [.., l, r] = self.blocks[..] {
            if !l.is_left_sibling_of(&r) {
                break;
            }
            let n = self.sums.len();
            let (left, right) = self.sums[n - 2 * c..].split_at_mut(c);
            for (a, b) in left.iter_mut().zip(right.iter()) {
                *a += *b;
            }
            self.sums.truncate(n - c);
            self.blocks.truncate(self.blocks.len() - 2);
            self.blocks.push(Block { start: l.start, len: 2 * l.len });
        }
    }
}

/// A pixel's value from its RGB block sums (3 values a block) and
/// finite-sample count: the left-to-right `f64` sum of the blocks over the
/// count, rounded once to `f32` (black without a finite sample).
pub(crate) fn mean_of(blocks: &[f64], n: u32) -> Color {
    let mut s = [0.0f64; 3];
    for b in blocks.chunks_exact(3) {
        for c in 0..3 {
            s[c] += b[c];
        }
    }
    if n == 0 {
        return Color::ZERO;
    }
    let n = n as f64;
    Color::new((s[0] / n) as f32, (s[1] / n) as f32, (s[2] / n) as f32)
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
    /// How far each sample reaches, in pixels each way: 0 when it adds to its
    /// own pixel only, else the neighbours it is splatted over ([`channels`]).
    pub splat: u32,
    /// `crop.area() × blocks.len() × channels(splat)` sums, pixel-major
    /// (row-major over the crop), each pixel's blocks in sample order.
    pub sums: Vec<f64>,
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
    /// Parts whose samples reach different neighbourhoods.
    #[error("part {0} splats its samples {1} pixels wide but part 0 {2}")]
    Splat(usize, u32, u32),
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
            splat: 0,
            sums: Vec::new(),
            counts: vec![0; crop.area()],
            nonfinite: 0,
        }
    }

    /// The same empty film with its samples splatted `splat` pixels each way.
    pub fn splatted(mut self, splat: u32) -> Self {
        self.splat = splat;
        self
    }

    /// Sums per pixel and block ([`channels`]).
    pub fn channels(&self) -> usize {
        channels(self.splat)
    }

    /// Checks the invariants a film read from elsewhere must hold.
    pub fn is_consistent(&self) -> bool {
        self.crop.is_valid_in(self.width, self.height)
            && self.samples.start <= self.samples.end
            && self.blocks == blocks_of(self.samples.clone())
            && self.splat <= MAX_SPLAT
            && self.sums.len() == self.crop.area() * self.blocks.len() * self.channels()
            && self.counts.len() == self.crop.area()
            && self.counts.iter().all(|&c| c <= self.samples.len() as u32)
    }

    /// The value of pixel `i` of the crop (row-major).
    pub(crate) fn value(&self, i: usize) -> Color {
        let nb = self.blocks.len();
        if self.splat == 0 {
            return mean_of(&self.sums[i * nb * 3..(i + 1) * nb * 3], self.counts[i]);
        }
        // Every neighbour's sums towards this pixel, in a fixed order: the
        // neighbours row-major, each one's blocks in sample order.
        let (c, r, cw) = (self.channels(), self.splat as i64, self.crop.width() as i64);
        let side = 2 * r + 1;
        let (x, y) = (i as i64 % cw, i as i64 / cw);
        let mut acc = [0.0f64; 4];
        for dy in -r..=r {
            for dx in -r..=r {
                // The neighbour whose samples reach this pixel `(dx, dy)` away.
                let (sx, sy) = (x - dx, y - dy);
                if sx < 0 || sy < 0 || sx >= cw || sy >= self.crop.height() as i64 {
                    continue;
                }
                let k = (sy * cw + sx) as usize;
                let slot = 4 * ((dy + r) * side + dx + r) as usize;
                for b in 0..nb {
                    let s = &self.sums[(k * nb + b) * c + slot..][..4];
                    for ch in 0..4 {
                        acc[ch] += s[ch];
                    }
                }
            }
        }
        if acc[3] <= 0.0 {
            return Color::ZERO;
        }
        Color::new((acc[0] / acc[3]) as f32, (acc[1] / acc[3]) as f32, (acc[2] / acc[3]) as f32)
    }

    /// The image so far: the whole image size, black outside the crop. Each
    /// pixel of the crop is the mean of its finite samples, or, with
    /// splatting, the filter-weighted mean of the samples of the crop that
    /// reach it (Mitsuba's film: its weighted sum over its sum of weights).
    pub fn image(&self) -> Image {
        let mut image = Image::new(self.width, self.height);
        self.write_rows(self.crop.y0..self.crop.y1, &mut image);
        image
    }

    /// Writes the pixels of its crop in rows `rows` into `image` (of the
    /// whole image's size) as [`Film::image`] makes them. A film of some rows
    /// of a larger one (a band of a merge) gives the larger film's values
    /// where it also holds the `splat` rows each side that the larger has.
    pub fn write_rows(&self, rows: Range<u32>, image: &mut Image) {
        debug_assert!((image.width, image.height) == (self.width, self.height));
        let cw = self.crop.width() as usize;
        let (y0, y1) = (rows.start.max(self.crop.y0), rows.end.min(self.crop.y1));
        for y in y0..y1 {
            let first = (y - self.crop.y0) as usize * cw;
            let row = (y * self.width + self.crop.x0) as usize;
            for dx in 0..cw {
                image.pixels[row + dx] = self.value(first + dx);
            }
        }
    }

    /// The image so far as [`Film::image`] makes it, as `width × height × 3`
    /// floats (RGB, row-major from the top): the same values without the
    /// padding of `Color`, for a front end that hands the pixels on as they
    /// are (the Python package gives this vector to NumPy, uncopied).
    pub fn rgb(&self) -> Vec<f32> {
        let mut rgb = vec![0.0f32; self.width as usize * self.height as usize * 3];
        let cw = self.crop.width();
        for i in 0..self.crop.area() {
            let (x, y) = ((self.crop.x0 + i as u32 % cw) as usize, (self.crop.y0 + i as u32 / cw) as usize);
            let k = 3 * (y * self.width as usize + x);
            rgb[k..k + 3].copy_from_slice(&self.value(i).to_array());
        }
        rgb
    }
}
