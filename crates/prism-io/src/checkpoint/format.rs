//! The bytes of a checkpoint: [`encode`], and [`PartReader`], which reads
//! one a band of rows at a time (a merge of many large parts holds a band
//! of each, not each whole) and checks the checksum when the last row is in.
//! [`decode`] is the reader run to the end. Version 3 files (the whole
//! counts, then the whole sums, under an FNV-1a checksum) are still read,
//! whole.

use super::{Checkpoint, Meta, parse_range};
use crate::hash::fnv1a;
use prism::film::{FilmShape, blocks_of, channels};
use prism::{Crop, Film, Named};
use prism_scene::{FileDigest, Overrides};
use std::collections::BTreeMap;
use std::io::Read;
use std::ops::Range;
use std::path::PathBuf;
use xxhash_rust::xxh3::Xxh3Default;

/// The first bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"PRISMCKP";
/// The format version written.
pub const VERSION: u32 = 4;
/// The oldest version read.
const OLDEST: u32 = 3;
/// Bytes of the fixed fields after the header text.
const FIXED: u64 = 4 * 10 + 8;

/// The header text of `meta`.
fn header_text(meta: &Meta) -> String {
    let mut h = String::new();
    let mut line = |k: &str, v: &str| {
        debug_assert!(!k.contains([' ', '\n']) && !v.contains('\n'));
        h += &format!("{k} {v}\n");
    };
    line("scene", &meta.scene.to_string_lossy());
    for f in &meta.files {
        line("file", &format!("{} {:016x} {}", f.size, f.hash, f.path.to_string_lossy()));
    }
    line("settings-hash", &format!("{:016x}", meta.settings_hash));
    for (k, v) in &meta.settings {
        line(&format!("setting.{k}"), v);
    }
    for (k, v) in meta.overrides.pairs() {
        line(&format!("override.{k}"), &v);
    }
    line("target", &format!("{}..{}", meta.target.start, meta.target.end));
    line("pass-spp", &meta.pass_spp.to_string());
    line("tonemap", meta.tonemap.name());
    line("exposure", &meta.exposure.to_string());
    h
}

/// The bytes of a checkpoint of `film`: each row of its crop is its counts
/// then its sums, so a reader can take rows in order.
pub fn encode(meta: &Meta, film: &Film) -> Vec<u8> {
    let h = header_text(meta);
    let mut b = Vec::with_capacity(64 + h.len() + film.counts.len() * 4 + film.sums.len() * 8);
    write_head(&mut b, VERSION, &h, film);
    let c = film.crop;
    let cw = c.width() as usize;
    let per_pixel = film.blocks.len() * film.channels();
    for (counts, sums) in film.counts.chunks(cw.max(1)).zip(film.sums.chunks((cw * per_pixel).max(1))) {
        for n in counts {
            b.extend_from_slice(&n.to_le_bytes());
        }
        for v in sums {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    // A film whose sums do not fit its crop (only a test makes one) keeps
    // the rest, so the reader sees the wrong size.
    let rows = c.height() as usize;
    for v in film.sums.iter().skip(rows * cw * per_pixel) {
        b.extend_from_slice(&v.to_le_bytes());
    }
    let sum = xxhash_rust::xxh3::xxh3_64(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

/// The magic, version, header text and fixed fields (as both versions lay them out).
fn write_head(b: &mut Vec<u8>, version: u32, header: &str, film: &Film) {
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&version.to_le_bytes());
    b.extend_from_slice(&(header.len() as u32).to_le_bytes());
    b.extend_from_slice(header.as_bytes());
    let c = film.crop;
    for v in [film.width, film.height, c.x0, c.y0, c.x1, c.y1, film.samples.start, film.samples.end] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&(film.blocks.len() as u32).to_le_bytes());
    b.extend_from_slice(&film.splat.to_le_bytes());
    b.extend_from_slice(&film.nonfinite.to_le_bytes());
}

/// Decodes a checkpoint; the error says what is wrong with it.
pub fn decode(bytes: &[u8]) -> Result<Checkpoint, String> {
    let mut r = PartReader::new(bytes, Some(bytes.len() as u64))?;
    let crop = r.shape.crop;
    let film = r.read_rows(crop.y0..crop.y1)?;
    let meta = r.meta.clone();
    r.finish()?;
    Ok(Checkpoint { meta, film })
}

/// A checkpoint read in order: its header at once, then its rows band by
/// band, then [`PartReader::finish`] checks that nothing was cut or
/// damaged. A band handed out before `finish` may still be of a damaged
/// file: keep what is made from it until then.
pub struct PartReader<R> {
    src: R,
    hasher: Xxh3Default,
    meta: Meta,
    shape: FilmShape,
    /// The next row of the crop to read.
    row: u32,
    /// A version 3 file, read whole at once.
    whole: Option<Film>,
    buf: Vec<u8>,
}

impl<R: Read> PartReader<R> {
    /// Reads the header; `len` (the file's size, when known) is checked
    /// against it, so a cut file is refused before any band is read.
    pub fn new(mut src: R, len: Option<u64>) -> Result<Self, String> {
        let mut start = [0u8; 16];
        read_exact(&mut src, &mut start)?;
        if &start[..8] != MAGIC {
            return Err("it is not a prism checkpoint".into());
        }
        let version = u32::from_le_bytes(start[8..12].try_into().expect("4 bytes"));
        if !(OLDEST..=VERSION).contains(&version) {
            return Err(format!(
                "it is checkpoint version {version}; this prism reads versions {OLDEST} to {VERSION} (render it afresh)"
            ));
        }
        if version == 3 {
            let mut all = start.to_vec();
            src.read_to_end(&mut all).map_err(|e| format!("cannot read it: {}", crate::io_reason(&e)))?;
            let (meta, film) = decode_v3(&all)?;
            let shape = film.shape();
            return Ok(Self {
                src,
                hasher: Xxh3Default::new(),
                meta,
                shape,
                row: film.crop.y0,
                whole: Some(film),
                buf: Vec::new(),
            });
        }
        let mut hasher = Xxh3Default::new();
        hasher.update(&start);
        let hlen = u32::from_le_bytes(start[12..16].try_into().expect("4 bytes")) as usize;
        if len.is_some_and(|n| (n as usize).saturating_sub(16) < hlen) {
            return Err("it is cut short".into());
        }
        let mut header = vec![0u8; hlen];
        read_exact(&mut src, &mut header)?;
        hasher.update(&header);
        let header = std::str::from_utf8(&header).map_err(|_| "its header is not UTF-8".to_string())?;
        let meta = header_meta(header)?;
        let mut fixed = [0u8; FIXED as usize];
        read_exact(&mut src, &mut fixed)?;
        hasher.update(&fixed);
        let u = |i: usize| u32::from_le_bytes(fixed[4 * i..4 * i + 4].try_into().expect("4 bytes"));
        let shape = check_shape(
            [u(0), u(1), u(2), u(3), u(4), u(5), u(6), u(7), u(8), u(9)],
            u64::from_le_bytes(fixed[40..48].try_into().expect("8 bytes")),
        )?;
        let film_bytes = shape.crop.area() as u64 * (4 + per_pixel(&shape) as u64 * 8);
        let want = 16 + hlen as u64 + FIXED + film_bytes + 8;
        if let Some(n) = len.filter(|&n| n != want) {
            return Err(format!("its film has the wrong size ({n} bytes where its header makes {want})"));
        }
        let row = shape.crop.y0;
        Ok(Self { src, hasher, meta, shape, row, whole: None, buf: Vec::new() })
    }

    /// What the checkpoint is of.
    pub fn meta(&self) -> &Meta {
        &self.meta
    }

    /// Its film's shape.
    pub fn shape(&self) -> &FilmShape {
        &self.shape
    }

    /// Whether every requested sample is in the film.
    pub fn is_complete(&self) -> bool {
        self.shape.samples == self.meta.target
    }

    /// The film of the rows `rows` of its crop (clamped to the crop), which
    /// must begin at the first row not yet read.
    pub fn read_rows(&mut self, rows: Range<u32>) -> Result<Film, String> {
        let crop = self.shape.crop;
        let y0 = rows.start.clamp(crop.y0, crop.y1);
        let y1 = rows.end.clamp(y0, crop.y1);
        assert!(y0 == y1 || y0 == self.row, "rows {rows:?} read out of order (the next is {})", self.row);
        let band = Crop { y0, y1, ..crop };
        let (cw, pp) = (crop.width() as usize, per_pixel(&self.shape));
        let n = (y1 - y0) as usize;
        let s = &self.shape;
        let blocks = blocks_of(s.samples.clone());
        let mut film = Film {
            width: s.width,
            height: s.height,
            crop: band,
            samples: s.samples.clone(),
            blocks,
            splat: s.splat,
            sums: Vec::with_capacity(n * cw * pp),
            counts: Vec::with_capacity(n * cw),
            nonfinite: s.nonfinite,
        };
        if let Some(whole) = &self.whole {
            let (a, b) = ((band.y0 - crop.y0) as usize * cw, (band.y1 - crop.y0) as usize * cw);
            film.counts.extend_from_slice(&whole.counts[a..b]);
            film.sums.extend_from_slice(&whole.sums[a * pp..b * pp]);
        } else {
            // Row by row: a row of a wide image is larger than the file's
            // buffer, so it is read straight into place.
            self.buf.resize(cw * (4 + pp * 8), 0);
            for _ in 0..n {
                read_exact(&mut self.src, &mut self.buf)?;
                self.hasher.update(&self.buf);
                let (counts, sums) = self.buf.split_at(cw * 4);
                film.counts.extend(counts.chunks_exact(4).map(|b| u32::from_le_bytes(b.try_into().expect("4"))));
                film.sums
                    .extend(sums.chunks_exact(8).map(|b| f64::from_bits(u64::from_le_bytes(b.try_into().expect("8")))));
            }
        }
        if n > 0 {
            self.row = y1;
        }
        if film.counts.iter().any(|&c| c as usize > film.samples.len()) {
            return Err("its film is inconsistent (a pixel has more samples than its range)".into());
        }
        Ok(film)
    }

    /// Reads what is left and checks the checksum: the bands read were of
    /// the file as written.
    pub fn finish(mut self) -> Result<(), String> {
        if self.whole.is_some() {
            return Ok(());
        }
        let crop = self.shape.crop;
        if self.row < crop.y1 {
            self.read_rows(self.row..crop.y1)?;
        }
        let mut tail = [0u8; 8];
        read_exact(&mut self.src, &mut tail)?;
        if self.hasher.digest() != u64::from_le_bytes(tail) {
            return Err("it is damaged or incomplete (bad checksum)".into());
        }
        let mut more = [0u8; 1];
        match self.src.read(&mut more) {
            Ok(0) => Ok(()),
            _ => Err("it has bytes after its checksum".into()),
        }
    }
}

fn read_exact(src: &mut impl Read, buf: &mut [u8]) -> Result<(), String> {
    src.read_exact(buf).map_err(|e| match e.kind() {
        std::io::ErrorKind::UnexpectedEof => "it is cut short".to_string(),
        _ => format!("cannot read it: {}", crate::io_reason(&e)),
    })
}

/// Sums per pixel of a film of this shape.
pub(super) fn per_pixel(s: &FilmShape) -> usize {
    blocks_of(s.samples.clone()).len() * channels(s.splat)
}

/// The fixed fields (width, height, crop, samples, blocks, splat), checked.
fn check_shape(v: [u32; 10], nonfinite: u64) -> Result<FilmShape, String> {
    let [width, height, x0, y0, x1, y1, a, b, nb, splat] = v;
    let crop = Crop { x0, y0, x1, y1 };
    if !crop.is_valid_in(width, height) {
        return Err("its crop does not fit its image".into());
    }
    if a > b {
        return Err("its sample range is empty backwards".into());
    }
    if nb as usize != blocks_of(a..b).len() {
        return Err("its block count does not match its samples".into());
    }
    if splat > prism::film::MAX_SPLAT {
        return Err(format!("its samples reach {splat} pixels each way, more than a film can"));
    }
    Ok(FilmShape { width, height, crop, samples: a..b, splat, nonfinite })
}

/// A version 3 file: the header, the fixed fields, every count, every sum,
/// an FNV-1a checksum.
fn decode_v3(bytes: &[u8]) -> Result<(Meta, Film), String> {
    if bytes.len() < 24 {
        return Err("it is cut short".into());
    }
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
        return Err("it is damaged or incomplete (bad checksum)".into());
    }
    let mut at = 12;
    let mut take = |n: usize| -> Result<&[u8], String> {
        let s = body.get(at..at + n).ok_or("it is cut short")?;
        at += n;
        Ok(s)
    };
    let hlen = u32::from_le_bytes(take(4)?.try_into().expect("4")) as usize;
    let header = std::str::from_utf8(take(hlen)?).map_err(|_| "its header is not UTF-8".to_string())?;
    let meta = header_meta(header)?;
    let fixed = take(FIXED as usize)?;
    let u = |i: usize| u32::from_le_bytes(fixed[4 * i..4 * i + 4].try_into().expect("4 bytes"));
    let shape = check_shape(
        [u(0), u(1), u(2), u(3), u(4), u(5), u(6), u(7), u(8), u(9)],
        u64::from_le_bytes(fixed[40..48].try_into().expect("8 bytes")),
    )?;
    let (area, pp) = (shape.crop.area(), per_pixel(&shape));
    let counts = take(area * 4).map_err(|_| "its film has the wrong size".to_string())?;
    let counts: Vec<u32> = counts.chunks_exact(4).map(|b| u32::from_le_bytes(b.try_into().expect("4"))).collect();
    let sums = take(area * pp * 8).map_err(|_| "its film has the wrong size".to_string())?;
    let sums: Vec<f64> =
        sums.chunks_exact(8).map(|b| f64::from_bits(u64::from_le_bytes(b.try_into().expect("8")))).collect();
    if at != body.len() {
        return Err("its film has the wrong size".into());
    }
    let FilmShape { width, height, crop, samples, splat, nonfinite } = shape;
    let film =
        Film { width, height, crop, blocks: blocks_of(samples.clone()), samples, splat, sums, counts, nonfinite };
    if !film.is_consistent() {
        return Err("its film is inconsistent".into());
    }
    Ok((meta, film))
}

fn header_meta(header: &str) -> Result<Meta, String> {
    let mut map = BTreeMap::new();
    let (mut settings, mut overrides, mut files) = (Vec::new(), Vec::new(), Vec::new());
    for line in header.lines() {
        let (k, v) = line.split_once(' ').ok_or_else(|| format!("bad header line '{line}'"))?;
        if let Some(name) = k.strip_prefix("setting.") {
            settings.push((name.to_string(), v.to_string()));
        } else if let Some(name) = k.strip_prefix("override.") {
            overrides.push((name.to_string(), v.to_string()));
        } else if k == "file" {
            files.push(file_line(v).ok_or_else(|| format!("bad file line '{line}'"))?);
        } else {
            map.insert(k, v);
        }
    }
    let get = |k: &str| map.get(k).copied().ok_or_else(|| format!("its header has no '{k}'"));
    let bad = |k: &str| format!("bad '{k}'");
    Ok(Meta {
        scene: PathBuf::from(get("scene")?),
        files,
        settings,
        settings_hash: u64::from_str_radix(get("settings-hash")?, 16).map_err(|_| bad("settings-hash"))?,
        overrides: Overrides::from_pairs(&overrides)?,
        target: parse_range(get("target")?)?,
        pass_spp: get("pass-spp")?.parse().map_err(|_| bad("pass-spp"))?,
        tonemap: get("tonemap")?.parse().map_err(|e: prism::UnknownName| e.to_string())?,
        exposure: get("exposure")?.parse().map_err(|_| bad("exposure"))?,
    })
}

/// `SIZE HASH PATH`.
fn file_line(v: &str) -> Option<FileDigest> {
    let mut it = v.splitn(3, ' ');
    let size = it.next()?.parse().ok()?;
    let hash = u64::from_str_radix(it.next()?, 16).ok()?;
    Some(FileDigest { path: PathBuf::from(it.next()?), size, hash })
}

/// The version 3 bytes of a checkpoint, for the test that they are still read.
#[cfg(test)]
pub(super) fn encode_v3(meta: &Meta, film: &Film) -> Vec<u8> {
    let mut b = Vec::new();
    write_head(&mut b, 3, &header_text(meta), film);
    film.counts.iter().for_each(|n| b.extend_from_slice(&n.to_le_bytes()));
    film.sums.iter().for_each(|v| b.extend_from_slice(&v.to_le_bytes()));
    let sum = fnv1a(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}
