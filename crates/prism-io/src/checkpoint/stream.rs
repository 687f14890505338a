//! The merge of checkpoint files by bands of rows: each part is read once,
//! in order, a band at a time, so a merge of many parts of a large image
//! holds the image and about one part's film of bands, not every part.

use super::format::{PartReader, per_pixel};
use crate::Error;
use prism::film::MergePlan;
use prism::{Crop, Film, Image};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// A part of a merge: a checkpoint file opened at its header.
pub struct Part {
    /// The file.
    pub path: PathBuf,
    /// Its reader, at the first row.
    pub reader: PartReader<BufReader<File>>,
}

impl Part {
    /// Opens a checkpoint and reads its header; the file's size is checked
    /// against it.
    pub fn open(path: &Path) -> Result<Self, Error> {
        let io = |e: std::io::Error| Error::ReadCheckpoint { path: path.to_owned(), why: crate::io_reason(&e) };
        let file = File::open(path).map_err(io)?;
        let len = file.metadata().map_err(io)?.len();
        let reader = PartReader::new(BufReader::with_capacity(1 << 16, file), Some(len))
            .map_err(|why| Error::Checkpoint { path: path.to_owned(), why })?;
        Ok(Self { path: path.to_owned(), reader })
    }
}

/// Merges `parts` (checked together by `plan`, made from their shapes in
/// this order) into the merged film's image, the same bits as
/// `Film::merge(..).image()`. Every part's checksum is checked before the
/// image is returned, so nothing is made of a damaged part.
pub fn merge_image(plan: &MergePlan, parts: Vec<Part>) -> Result<Image, Error> {
    let crop = plan.crop();
    let shapes: Vec<_> = parts.iter().map(|p| p.reader.shape().clone()).collect();
    let (width, height, splat) = (shapes[0].width, shapes[0].height, shapes[0].splat);
    let row_bytes = |s: &prism::film::FilmShape| s.crop.width() as u64 * (4 + 8 * per_pixel(s) as u64);
    let budget = shapes.iter().map(|s| row_bytes(s) * s.crop.height() as u64).max().unwrap_or(0);
    let all_rows: u64 = shapes.iter().map(|s| row_bytes(s) * s.crop.height() as u64).sum();
    let per_row = all_rows.div_ceil(crop.height() as u64).max(1);
    let band = (budget / per_row).clamp(1, crop.height() as u64) as u32;

    let mut parts = parts;
    let mut image = Image::new(width, height);
    // The merged rows kept for the next band's pixels (`splat` rows reach across).
    let mut window: Option<Film> = None;
    let mut done = crop.y0;
    let mut y = crop.y0;
    while y < crop.y1 {
        let rows = y..(y + band).min(crop.y1);
        let mut bands = Vec::with_capacity(parts.len());
        for p in &mut parts {
            let b = p.reader.read_rows(rows.clone()).map_err(|why| Error::Checkpoint { path: p.path.clone(), why })?;
            bands.push(b);
        }
        let opt: Vec<Option<&Film>> = bands.iter().map(|b| (b.crop.y0 < b.crop.y1).then_some(b)).collect();
        let merged = plan.merge_rows(rows.clone(), &opt);
        drop(bands);
        let w = match window.take() {
            None => merged,
            Some(old) => join_rows(keep_rows(old, done.saturating_sub(splat).max(crop.y0)), merged),
        };
        // A row's pixel is whole once the rows `splat` below it are in.
        let upto = if rows.end == crop.y1 { crop.y1 } else { rows.end.saturating_sub(splat).max(done) };
        w.write_rows(done..upto, &mut image);
        done = upto;
        window = Some(w);
        y = rows.end;
    }
    for p in parts {
        let path = p.path;
        p.reader.finish().map_err(|why| Error::Checkpoint { path, why })?;
    }
    Ok(image)
}

/// The rows from `from` on of a film of whole rows of the merged crop.
fn keep_rows(mut f: Film, from: u32) -> Film {
    let from = from.clamp(f.crop.y0, f.crop.y1);
    let cw = f.crop.width() as usize;
    let pp = f.blocks.len() * f.channels();
    let skip = (from - f.crop.y0) as usize * cw;
    f.counts.drain(..skip);
    f.sums.drain(..skip * pp);
    f.crop = Crop { y0: from, ..f.crop };
    f
}

/// Two films of adjacent rows as one.
fn join_rows(mut a: Film, b: Film) -> Film {
    debug_assert_eq!(a.crop.y1, b.crop.y0);
    a.counts.extend_from_slice(&b.counts);
    a.sums.extend_from_slice(&b.sums);
    a.crop.y1 = b.crop.y1;
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checkpoint::{Meta, encode};
    use prism::film::{FilmShape, blocks_of};
    use std::ops::Range;

    /// A film of `samples` over `crop` of a 7×12 image with sums that differ
    /// per pixel, block and channel (weights positive).
    fn part(crop: Crop, samples: Range<u32>, splat: u32) -> Film {
        let mut f = Film::new(7, 12, crop, samples.start).splatted(splat);
        f.blocks = blocks_of(samples.clone());
        f.samples = samples;
        let c = f.channels();
        let n = crop.area() * f.blocks.len() * c;
        let seed = f.samples.start as f64 * 0.37 + crop.x0 as f64 * 0.11 + crop.y0 as f64 * 0.05;
        f.sums = (0..n).map(|i| ((i as f64 + seed) * 0.6180339887).fract() + 0.01).collect();
        f.counts = vec![f.samples.len() as u32; crop.area()];
        f
    }

    fn merged_both_ways(films: &[Film], name: &str) {
        let refs: Vec<&Film> = films.iter().collect();
        let want = Film::merge(&refs).unwrap().image();
        let dir = std::env::temp_dir().join(format!("prism-stream-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let meta = Meta { target: 0..1, ..crate::checkpoint::tests_meta() };
        let mut parts = Vec::new();
        for (i, f) in films.iter().enumerate() {
            let p = dir.join(format!("{i}.ckpt"));
            std::fs::write(&p, encode(&meta, f)).unwrap();
            parts.push(Part::open(&p).unwrap());
        }
        let shapes: Vec<FilmShape> = films.iter().map(Film::shape).collect();
        let plan = MergePlan::new(&shapes).unwrap();
        let got = merge_image(&plan, parts).unwrap();
        let bits = |im: &Image| im.pixels.iter().flat_map(|c| c.to_array().map(f32::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&got), bits(&want), "{name}");
        // A damaged part is refused, with its name.
        let p = dir.join("0.ckpt");
        let mut bytes = std::fs::read(&p).unwrap();
        let k = bytes.len() - 9;
        bytes[k] ^= 1;
        std::fs::write(&p, bytes).unwrap();
        let parts: Vec<Part> = (0..films.len()).map(|i| Part::open(&dir.join(format!("{i}.ckpt"))).unwrap()).collect();
        let e = merge_image(&plan, parts).unwrap_err().to_string();
        assert!(e.contains("0.ckpt") && e.contains("checksum"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bands_merge_to_the_whole_merge_with_and_without_splatting() {
        let full = Crop::full(7, 12);
        let band = |y0, y1| Crop { x0: 0, y0, x1: 7, y1 };
        for splat in [0, 1, 2] {
            // Sample ranges: bands of a few rows each, pixels reaching across them.
            let by_samples: Vec<Film> = (0..8).map(|i| part(full, 3 * i..3 * i + 3, splat)).collect();
            merged_both_ways(&by_samples, &format!("samples-{splat}"));
            // Row tiles of two sample ranges each, unevenly.
            let both = vec![
                part(band(0, 5), 0..4, splat),
                part(band(5, 12), 0..4, splat),
                part(band(0, 2), 4..9, splat),
                part(band(2, 12), 4..9, splat),
                part(Crop { x0: 0, y0: 0, x1: 7, y1: 12 }, 9..10, splat),
            ];
            merged_both_ways(&both, &format!("both-{splat}"));
        }
    }
}
