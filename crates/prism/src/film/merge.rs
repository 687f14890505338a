//! Merging films of disjoint sample ranges and crops into the film one
//! render of the whole gives, bit for bit.
//!
//! A [`MergePlan`] checks the parts from their shapes alone (sizes, splat,
//! overlaps, and that every pixel ends up with the same contiguous samples),
//! so a merge of many large parts can then run a band of rows at a time
//! ([`MergePlan::merge_rows`]) and hold a band of each part, not every part
//! whole. [`Film::merge`] is the one-band case.
//!
//! Coverage is checked per cell of the grid the crops' edges cut the merged
//! crop into: inside a cell every pixel is covered by the same parts, so the
//! check costs cells × parts, not pixels × parts.

use super::{Crop, Film, MergeError, Stack, blocks_of, channels};
use std::ops::Range;

/// What a film holds, without its sums: all a merge needs to plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilmShape {
    /// Width of the whole image.
    pub width: u32,
    /// Height of the whole image.
    pub height: u32,
    /// The pixels it holds.
    pub crop: Crop,
    /// The sample indices every pixel holds.
    pub samples: Range<u32>,
    /// How far each sample reaches ([`Film::splat`]).
    pub splat: u32,
    /// NaN or infinite samples left out.
    pub nonfinite: u64,
}

impl Film {
    /// Its shape, for a [`MergePlan`].
    pub fn shape(&self) -> FilmShape {
        FilmShape {
            width: self.width,
            height: self.height,
            crop: self.crop,
            samples: self.samples.clone(),
            splat: self.splat,
            nonfinite: self.nonfinite,
        }
    }

    /// Merges films of disjoint sample ranges and crops into one over the
    /// bounding box of their crops. Every pixel of it must end up with the
    /// same contiguous sample range, so the result equals one render of it
    /// bit for bit. Parts may come in any order.
    pub fn merge(parts: &[&Film]) -> Result<Film, MergeError> {
        let shapes: Vec<FilmShape> = parts.iter().map(|p| p.shape()).collect();
        let plan = MergePlan::new(&shapes)?;
        let bands: Vec<Option<&Film>> = parts.iter().map(|p| Some(*p)).collect();
        let crop = plan.crop();
        let mut out = plan.merge_rows(crop.y0..crop.y1, &bands);
        out.nonfinite = plan.nonfinite();
        Ok(out)
    }
}

/// A checked merge of parts of given shapes.
#[derive(Clone, Debug)]
pub struct MergePlan {
    shapes: Vec<FilmShape>,
    crop: Crop,
    samples: Range<u32>,
    /// The columns and rows where some crop starts or ends, sorted, from the
    /// merged crop's first to one past its last.
    xs: Vec<u32>,
    ys: Vec<u32>,
    /// For each cell of that grid (row-major), the parts covering it in
    /// sample order.
    cells: Vec<Vec<usize>>,
    /// For each cell, how its pixels' blocks merge.
    programs: Vec<Vec<Op>>,
}

impl MergePlan {
    /// Checks that parts of these shapes merge into one film; the error
    /// names parts by index (and, for a gap, the first pixel row-major that
    /// lacks samples).
    pub fn new(shapes: &[FilmShape]) -> Result<Self, MergeError> {
        let first = shapes.first().ok_or(MergeError::Empty)?;
        let (w, h) = (first.width, first.height);
        for (i, p) in shapes.iter().enumerate() {
            if (p.width, p.height) != (w, h) {
                return Err(MergeError::Size(i, p.width, p.height, w, h));
            }
            if p.splat != first.splat {
                return Err(MergeError::Splat(i, p.splat, first.splat));
            }
        }
        for i in 0..shapes.len() {
            for j in i + 1..shapes.len() {
                let (a, b) = (&shapes[i], &shapes[j]);
                let ranges_meet = a.samples.start < b.samples.end && b.samples.start < a.samples.end;
                if a.crop.overlaps(&b.crop) && ranges_meet {
                    return Err(MergeError::Overlap(i, j));
                }
            }
        }
        let crop = shapes.iter().skip(1).fold(first.crop, |c, p| Crop {
            x0: c.x0.min(p.crop.x0),
            y0: c.y0.min(p.crop.y0),
            x1: c.x1.max(p.crop.x1),
            y1: c.y1.max(p.crop.y1),
        });
        let edges = |f: &dyn Fn(&Crop) -> [u32; 2]| {
            let mut v: Vec<u32> = shapes.iter().flat_map(|p| f(&p.crop)).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let (xs, ys) = (edges(&|c| [c.x0, c.x1]), edges(&|c| [c.y0, c.y1]));
        // Parts by sample range, so each pixel's blocks come in sample order.
        let mut order: Vec<usize> = (0..shapes.len()).collect();
        order.sort_by_key(|&i| shapes[i].samples.start);
        let mut cells = Vec::with_capacity((xs.len() - 1) * (ys.len() - 1));
        for &y in &ys[..ys.len() - 1] {
            for &x in &xs[..xs.len() - 1] {
                let covering: Vec<usize> = order
                    .iter()
                    .copied()
                    .filter(|&i| shapes[i].crop.contains(x, y) && !shapes[i].samples.is_empty())
                    .collect();
                cells.push(covering);
            }
        }
        let programs = cells.iter().map(|c| program(shapes, c)).collect();
        let mut plan = Self { shapes: shapes.to_vec(), crop, samples: 0..0, xs, ys, cells, programs };
        let want = plan.ranges(&plan.cells[0]);
        let total = union(&want).unwrap_or(0..0);
        let ncols = plan.xs.len() - 1;
        for (k, covering) in plan.cells.iter().enumerate() {
            let have = plan.ranges(covering);
            if total.is_empty() || union(&have) != Some(total.clone()) {
                let (x, y) = (plan.xs[k % ncols], plan.ys[k / ncols]);
                return Err(MergeError::Gap { x, y, have, first: (crop.x0, crop.y0), want });
            }
        }
        plan.samples = total;
        Ok(plan)
    }

    fn ranges(&self, parts: &[usize]) -> Vec<Range<u32>> {
        parts.iter().map(|&i| self.shapes[i].samples.clone()).collect()
    }

    /// The merged film's pixels: the bounding box of the parts' crops.
    pub fn crop(&self) -> Crop {
        self.crop
    }

    /// The samples every pixel of the merged film holds.
    pub fn samples(&self) -> Range<u32> {
        self.samples.clone()
    }

    /// The parts' non-finite samples together.
    pub fn nonfinite(&self) -> u64 {
        self.shapes.iter().map(|s| s.nonfinite).sum()
    }

    /// The parts whose crops have pixels in `rows`.
    pub fn parts_in(&self, rows: Range<u32>) -> impl Iterator<Item = usize> + '_ {
        self.shapes
            .iter()
            .enumerate()
            .filter(move |(_, s)| s.crop.y0 < rows.end && rows.start < s.crop.y1)
            .map(|(i, _)| i)
    }

    /// The merged film of the rows `rows` of the merged crop (all its
    /// columns). `bands[i]` is part `i` restricted to those rows: a film of
    /// its shape whose crop is its crop's rows within `rows`; parts with no
    /// pixels there may be `None`. The result is those rows of the film one
    /// merge of every part whole gives, bit for bit.
    ///
    /// # Panics
    /// If `rows` is not within the merged crop or a band is missing or of
    /// the wrong rows: the caller's slicing is wrong.
    pub fn merge_rows(&self, rows: Range<u32>, bands: &[Option<&Film>]) -> Film {
        let crop = self.crop;
        assert!(crop.y0 <= rows.start && rows.end <= crop.y1, "rows {rows:?} outside the crop {crop:?}");
        assert_eq!(bands.len(), self.shapes.len(), "one band per part");
        let out_crop = Crop { x0: crop.x0, y0: rows.start, x1: crop.x1, y1: rows.end };
        let first = &self.shapes[0];
        let mut out = Film::new(first.width, first.height, out_crop, self.samples.start).splatted(first.splat);
        let c = channels(first.splat);
        out.samples = self.samples.clone();
        out.blocks = blocks_of(self.samples.clone());
        let nb_out = out.blocks.len();
        out.sums.reserve(out_crop.area() * nb_out * c);
        out.counts.clear();
        let band_of = |i: usize, y: u32| -> &Film {
            let b = bands[i].unwrap_or_else(|| panic!("no band of part {i} for row {y}"));
            assert!(b.crop.y0 <= y && y < b.crop.y1, "the band of part {i} lacks row {y}");
            b
        };
        let ncols = self.xs.len() - 1;
        let mut slots: Vec<Vec<f64>> = Vec::new();
        let mut j = 0;
        for y in rows {
            while self.ys[j + 1] <= y {
                j += 1;
            }
            for (i, xr) in self.xs.windows(2).enumerate() {
                let covering = &self.cells[j * ncols + i];
                let (x0, x1) = (xr[0], xr[1]);
                let row_start = |b: &Film| ((y - b.crop.y0) * b.crop.width() + (x0 - b.crop.x0)) as usize;
                if let [p] = covering[..] {
                    // One part holds every sample here: its sums as they are.
                    let b = band_of(p, y);
                    let k = row_start(b);
                    let n = (x1 - x0) as usize;
                    out.sums.extend_from_slice(&b.sums[k * nb_out * c..(k + n) * nb_out * c]);
                    out.counts.extend_from_slice(&b.counts[k..k + n]);
                    continue;
                }
                let parts: Vec<(&Film, usize)> = covering
                    .iter()
                    .map(|&p| {
                        let b = band_of(p, y);
                        (b, row_start(b))
                    })
                    .collect();
                let program = &self.programs[j * ncols + i];
                // Runs of pixels at a time, so the slots stay in cache however wide the splat.
                let run = (4096 / c).clamp(1, 256);
                let mut x = 0;
                while x < (x1 - x0) as usize {
                    let n = run.min((x1 - x0) as usize - x);
                    let depth = run_program(program, &parts, x, n, c, &mut slots);
                    for dx in 0..n {
                        for slot in &slots[..depth] {
                            out.sums.extend_from_slice(&slot[dx * c..(dx + 1) * c]);
                        }
                        out.counts.push(parts.iter().map(|&(b, k)| b.counts[k + x + dx]).sum());
                    }
                    x += n;
                }
            }
        }
        debug_assert_eq!(out.sums.len(), out_crop.area() * nb_out * c);
        out
    }
}

/// One step of a pixel's block merge: the same for every pixel of a cell,
/// so it is worked out once per cell and run over rows of pixels at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    /// Push block `block` of the `part`-th covering part.
    Push { part: usize, block: usize },
    /// Add the top slot into the one below it (the left sibling), as
    /// [`Stack::push`] does.
    Add,
}

/// The ops that merge these parts' blocks (in sample order) into the
/// canonical blocks of their union.
fn program(shapes: &[FilmShape], covering: &[usize]) -> Vec<Op> {
    let mut stack = Stack::new(0);
    let mut ops = Vec::new();
    for (part, &p) in covering.iter().enumerate() {
        for (block, b) in blocks_of(shapes[p].samples.clone()).into_iter().enumerate() {
            ops.push(Op::Push { part, block });
            let before = stack.blocks.len() + 1;
            stack.push(b, &[]);
            ops.extend(std::iter::repeat_n(Op::Add, before - stack.blocks.len()));
        }
    }
    ops
}

/// Runs `program` over pixels `x..x + n` of the covering parts' rows
/// (`parts`: each band and the index of the row's first pixel in it),
/// leaving the merged blocks in `slots[..depth]`, `n × c` sums each; returns
/// `depth`. Each pixel gets exactly the additions, in the order, that
/// [`Stack::push`] makes.
fn run_program(
    program: &[Op],
    parts: &[(&Film, usize)],
    x: usize,
    n: usize,
    c: usize,
    slots: &mut Vec<Vec<f64>>,
) -> usize {
    let mut depth = 0;
    for op in program {
        match *op {
            Op::Push { part, block } => {
                if slots.len() == depth {
                    slots.push(Vec::new());
                }
                let (band, k0) = parts[part];
                let nb = band.blocks.len();
                let dst = &mut slots[depth];
                dst.clear();
                for dx in 0..n {
                    let at = ((k0 + x + dx) * nb + block) * c;
                    dst.extend_from_slice(&band.sums[at..at + c]);
                }
                depth += 1;
            }
            Op::Add => {
                let (left, right) = slots.split_at_mut(depth - 1);
                for (a, b) in left[depth - 2].iter_mut().zip(right[0].iter()) {
                    *a += *b;
                }
                depth -= 1;
            }
        }
    }
    depth
}

/// The samples of sorted ranges, if they are one contiguous range.
fn union(r: &[Range<u32>]) -> Option<Range<u32>> {
    let contiguous = r.windows(2).all(|p| p[0].end == p[1].start);
    (contiguous && !r.is_empty()).then(|| r[0].start..r[r.len() - 1].end)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A film of `samples` over `crop` of an 8×6 image whose sums name the
    /// pixel and sample, so a misplaced value shows.
    fn part(crop: Crop, samples: Range<u32>) -> Film {
        let mut f = Film::new(8, 6, crop, samples.start);
        f.blocks = blocks_of(samples.clone());
        f.samples = samples;
        let cw = crop.width();
        for i in 0..crop.area() {
            let (x, y) = (crop.x0 + i as u32 % cw, crop.y0 + i as u32 / cw);
            for b in &f.blocks {
                let v = (y * 8 + x) as f64 + b.start as f64 / 64.0 + b.len as f64 / 4096.0;
                f.sums.extend_from_slice(&[v, 2.0 * v, -v]);
            }
        }
        f.counts = vec![f.samples.len() as u32; crop.area()];
        f
    }

    fn crop(x0: u32, y0: u32, x1: u32, y1: u32) -> Crop {
        Crop { x0, y0, x1, y1 }
    }

    #[test]
    fn bands_of_rows_give_the_rows_of_the_whole_merge() {
        // Tiles × sample ranges, unevenly: three tiles of 0..5, two halves of 5..13.
        let parts = [
            part(crop(0, 0, 8, 2), 0..5),
            part(crop(0, 2, 3, 6), 0..5),
            part(crop(3, 2, 8, 6), 0..5),
            part(crop(0, 0, 8, 3), 5..13),
            part(crop(0, 3, 8, 6), 5..13),
        ];
        let refs: Vec<&Film> = parts.iter().collect();
        let whole = Film::merge(&refs).unwrap();
        assert_eq!((whole.crop, whole.samples.clone()), (Crop::full(8, 6), 0..13));
        let plan = MergePlan::new(&parts.iter().map(Film::shape).collect::<Vec<_>>()).unwrap();
        for rows in [0..1, 1..4, 2..3, 4..6, 0..6] {
            let bands: Vec<Film> = parts.iter().map(|p| rows_of(p, rows.clone())).collect();
            let opt: Vec<Option<&Film>> = bands.iter().map(|b| (b.crop.y0 < b.crop.y1).then_some(b)).collect();
            let got = plan.merge_rows(rows.clone(), &opt);
            let want = rows_of(&whole, rows.clone());
            assert_eq!((got.sums, got.counts), (want.sums, want.counts), "rows {rows:?}");
            assert_eq!(plan.parts_in(rows.clone()).count(), opt.iter().flatten().count());
        }
        // Each pixel's blocks are the canonical blocks of 0..13 (0..8, 8..12,
        // 12..13), summed along the tree: 0..5 brings 0..4 and 4..5, 5..13
        // brings 5..6, 6..8, 8..12 and 12..13.
        let k = 3 * 8 + 5;
        let v = |b: u64, l: u64| k as f64 + b as f64 / 64.0 + l as f64 / 4096.0;
        let nb = whole.blocks.len();
        assert_eq!(nb, 3);
        assert_eq!(whole.sums[k * nb * 3], v(0, 4) + ((v(4, 1) + v(5, 1)) + v(6, 2)));
        assert_eq!(whole.sums[(k * nb + 1) * 3], v(8, 4));
        assert_eq!(whole.sums[(k * nb + 2) * 3], v(12, 1));
    }

    /// Rows `rows` of a film, as a band.
    fn rows_of(f: &Film, rows: Range<u32>) -> Film {
        let y0 = rows.start.clamp(f.crop.y0, f.crop.y1);
        let y1 = rows.end.clamp(y0, f.crop.y1);
        let per = f.crop.width() as usize;
        let c = f.blocks.len() * 3;
        let (a, b) = ((y0 - f.crop.y0) as usize * per, (y1 - f.crop.y0) as usize * per);
        Film {
            crop: Crop { y0, y1, ..f.crop },
            sums: f.sums[a * c..b * c].to_vec(),
            counts: f.counts[a..b].to_vec(),
            ..f.clone()
        }
    }

    #[test]
    fn gaps_name_the_first_pixel_row_major_that_lacks_samples() {
        let parts = [part(crop(0, 0, 8, 6), 0..4), part(crop(0, 0, 8, 3), 4..8), part(crop(5, 3, 8, 6), 4..8)];
        let shapes: Vec<FilmShape> = parts.iter().map(Film::shape).collect();
        match MergePlan::new(&shapes).unwrap_err() {
            MergeError::Gap { x, y, have, first, want } => {
                assert_eq!((x, y, first), (0, 3, (0, 0)));
                assert_eq!((have.len(), &have[0], want), (1, &(0..4), vec![0..4, 4..8]));
            }
            e => panic!("{e}"),
        }
        let overlap = [part(crop(0, 0, 8, 6), 0..4), part(crop(2, 2, 3, 3), 3..5)];
        let shapes: Vec<FilmShape> = overlap.iter().map(Film::shape).collect();
        assert_eq!(MergePlan::new(&shapes).unwrap_err(), MergeError::Overlap(0, 1));
        assert_eq!(MergePlan::new(&[]).unwrap_err(), MergeError::Empty);
    }
}
