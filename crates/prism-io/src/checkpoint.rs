//! Checkpoint files (`OUT.ckpt`): the film of a render in full precision and
//! everything needed to continue it or merge it with other parts.
//!
//! Layout (all integers little-endian):
//!
//! ```text
//! "PRISMCKP"            8 bytes of magic
//! version               u32, 3
//! header length         u32, then that many bytes of UTF-8 text, one `key value` per line:
//!                         scene PATH (relative to the checkpoint's folder where it can be),
//!                         file SIZE HASH PATH for every file the scene read, the scene
//!                           file first (PATH relative to the scene's folder; HASH is XXH3-64
//!                           of the content, hexadecimal),
//!                         settings-hash HEX (FNV-1a 64 of the setting.* lines),
//!                         setting.NAME VALUE for every render setting,
//!                         override.NAME VALUE for each command-line override given,
//!                         target A..B, pass-spp N, tonemap MAP, exposure STOPS
//! width height          u32 × 2, the whole image
//! crop                  u32 × 4: x0 y0 x1 y1
//! samples               u32 × 2: the range [a, b) every pixel of the crop holds
//! blocks                u32, the number of aligned sample blocks of [a, b)
//! splat                 u32, how many pixels each way a sample reaches (0: its own only)
//! nonfinite             u64
//! counts                u32 per crop pixel, row-major
//! sums                  f64 × channels(splat) per block per crop pixel, pixel-major
//!                         (RGB, or splatted: weighted RGB and weight per neighbour)
//! checksum              u64, FNV-1a 64 of every byte before it
//! ```
//!
//! A file that is cut short or damaged fails the checksum and is refused.
//! Version 1 named the scene by an absolute path and hashed its file alone,
//! so a changed mesh or texture went unnoticed; it is refused with a message.
//! Version 2 had no splat field (every film kept RGB sums).

use crate::Error;
use crate::hash::fnv1a;
use prism::film::blocks_of;
use prism::{Crop, Film, Named, Settings, ToneMap};
use prism_scene::{FileDigest, Overrides};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

/// The first bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"PRISMCKP";
/// The format version written.
pub const VERSION: u32 = 3;

/// The hash of [`Settings::identity`]'s lines.
pub fn settings_hash(s: &Settings) -> u64 {
    let text: String = s.identity().iter().map(|(k, v)| format!("{k} {v}\n")).collect();
    fnv1a(text.as_bytes())
}

/// What a checkpoint records besides the film.
#[derive(Clone, Debug, PartialEq)]
pub struct Meta {
    /// The scene file, relative to the checkpoint's folder where it can be
    /// ([`relative_scene`]), else absolute.
    pub scene: PathBuf,
    /// Every file the scene read, the scene file first, named relative to
    /// the scene's folder: the scene's identity.
    pub files: Vec<FileDigest>,
    /// [`Settings::identity`] of the render.
    pub settings: Vec<(String, String)>,
    /// Their hash ([`settings_hash`]).
    pub settings_hash: u64,
    /// The command-line overrides the scene was loaded with.
    pub overrides: Overrides,
    /// The sample range the render was asked for.
    pub target: Range<u32>,
    /// Samples per pass; 0 for passes timed to about a second.
    pub pass_spp: u32,
    /// Tone curve of 8-bit outputs.
    pub tonemap: ToneMap,
    /// Exposure of 8-bit outputs.
    pub exposure: f32,
}

impl Meta {
    /// The render's samples per pixel, as its settings record them.
    pub fn spp(&self) -> u32 {
        self.settings.iter().find(|(k, _)| k == "spp").and_then(|(_, v)| v.parse().ok()).unwrap_or(self.target.end)
    }

    /// Whether `files` (as a scene loads now) are the files this checkpoint
    /// was rendered from; if not, the first difference, for a message.
    pub fn scene_difference(&self, files: &[FileDigest]) -> Option<String> {
        scene_difference(&self.files, files)
    }
}

/// The first difference between the files of two scenes, for a message, or
/// `None` when they are the same scene. The scene files (the first of each
/// list) are compared by content, whatever their names; the files they read
/// by the name the scene gives them and their content.
pub fn scene_difference(a: &[FileDigest], b: &[FileDigest]) -> Option<String> {
    let same = |x: &FileDigest, y: &FileDigest| x.size == y.size && x.hash == y.hash;
    let how = |x: &FileDigest, y: &FileDigest| {
        if x.size != y.size {
            format!("{} and {} bytes", x.size, y.size)
        } else {
            "same size, other content".to_string()
        }
    };
    match (a.first(), b.first()) {
        (Some(x), Some(y)) if !same(x, y) => {
            return Some(format!(
                "the scene files differ: '{}' and '{}' ({})",
                x.path.display(),
                y.path.display(),
                how(x, y)
            ));
        }
        (None, Some(_)) | (Some(_), None) => return Some("one names no scene file".into()),
        _ => {}
    }
    fn by_path(v: &[FileDigest]) -> BTreeMap<PathBuf, &FileDigest> {
        v.iter().skip(1).map(|f| (f.path.clone(), f)).collect()
    }
    let (old, new) = (by_path(a), by_path(b));
    for (p, f) in &old {
        match new.get(p) {
            None => return Some(format!("'{}' is read by one and not the other", p.display())),
            Some(g) if !same(f, g) => return Some(format!("'{}' differs ({})", p.display(), how(f, g))),
            _ => {}
        }
    }
    new.keys().find(|p| !old.contains_key(*p)).map(|p| format!("'{}' is read by one and not the other", p.display()))
}

/// A decoded checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// What it is of.
    pub meta: Meta,
    /// The samples so far.
    pub film: Film,
}

impl Checkpoint {
    /// Whether every requested sample is in the film.
    pub fn is_complete(&self) -> bool {
        self.film.samples == self.meta.target
    }

    /// Whether it holds only part of the image or of its samples (a
    /// `--samples` or `--crop` render).
    pub fn is_part(&self) -> bool {
        self.meta.target != (0..self.meta.spp()) || self.film.crop != Crop::full(self.film.width, self.film.height)
    }
}

/// The checkpoint path of an output: its name with `.ckpt` appended.
pub fn path_for(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_os_string();
    s.push(".ckpt");
    PathBuf::from(s)
}

/// How a checkpoint at `ckpt` names the scene at `scene`: relative to the
/// checkpoint's folder (so both can move together, or be reached from other
/// machines at other mount points), absolute when the two share no folder.
pub fn relative_scene(ckpt: &Path, scene: &Path) -> PathBuf {
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let scene = abs(scene);
    let dir = match ckpt.parent() {
        Some(d) if !d.as_os_str().is_empty() => abs(d),
        _ => abs(Path::new(".")),
    };
    let (s, d): (Vec<Component>, Vec<Component>) = (scene.components().collect(), dir.components().collect());
    let common = s.iter().zip(&d).take_while(|(a, b)| a == b).count();
    if common <= 1 {
        return scene;
    }
    let mut rel: PathBuf = d[common..].iter().map(|_| Component::ParentDir).collect();
    rel.extend(&s[common..]);
    rel
}

/// The scene file a checkpoint at `ckpt` names.
pub fn scene_path(ckpt: &Path, meta: &Meta) -> PathBuf {
    if meta.scene.is_absolute() {
        return meta.scene.clone();
    }
    ckpt.parent().unwrap_or(Path::new("")).join(&meta.scene)
}

/// The bytes of a checkpoint of `film`.
pub fn encode(meta: &Meta, film: &Film) -> Vec<u8> {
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

    let mut b = Vec::with_capacity(64 + h.len() + film.counts.len() * 4 + film.sums.len() * 8);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&(h.len() as u32).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    let c = film.crop;
    for v in [film.width, film.height, c.x0, c.y0, c.x1, c.y1, film.samples.start, film.samples.end] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&(film.blocks.len() as u32).to_le_bytes());
    b.extend_from_slice(&film.splat.to_le_bytes());
    b.extend_from_slice(&film.nonfinite.to_le_bytes());
    for n in &film.counts {
        b.extend_from_slice(&n.to_le_bytes());
    }
    for v in &film.sums {
        b.extend_from_slice(&v.to_le_bytes());
    }
    let sum = fnv1a(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        if self.b.len() - self.at < n {
            return Err("it is cut short".into());
        }
        self.at += n;
        Ok(&self.b[self.at - n..self.at])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
}

/// Decodes a checkpoint; the error says what is wrong with it.
pub fn decode(bytes: &[u8]) -> Result<Checkpoint, String> {
    if bytes.len() < 16 || &bytes[..8] != MAGIC {
        return Err("it is not a prism checkpoint".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        return Err(format!(
            "it is checkpoint version {version}; this prism reads version {VERSION} (render it afresh)"
        ));
    }
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
        return Err("it is damaged or incomplete (bad checksum)".into());
    }
    let mut r = Reader { b: body, at: 12 };
    let hlen = r.u32()? as usize;
    let header = std::str::from_utf8(r.take(hlen)?).map_err(|_| "its header is not UTF-8".to_string())?;
    let meta = header_meta(header)?;
    let (width, height) = (r.u32()?, r.u32()?);
    let crop = Crop { x0: r.u32()?, y0: r.u32()?, x1: r.u32()?, y1: r.u32()? };
    if !crop.is_valid_in(width, height) {
        return Err("its crop does not fit its image".into());
    }
    let samples = r.u32()?..r.u32()?;
    if samples.start > samples.end {
        return Err("its sample range is empty backwards".into());
    }
    let nb = r.u32()? as usize;
    let blocks = blocks_of(samples.clone());
    if nb != blocks.len() {
        return Err("its block count does not match its samples".into());
    }
    let splat = r.u32()?;
    if splat > prism::film::MAX_SPLAT {
        return Err(format!("its samples reach {splat} pixels each way, more than a film can"));
    }
    let nonfinite = r.u64()?;
    let (area, c) = (crop.area(), prism::film::channels(splat));
    if body.len() - r.at != area * 4 + area * nb * c * 8 {
        return Err("its film has the wrong size".into());
    }
    let counts = (0..area).map(|_| r.u32()).collect::<Result<Vec<_>, _>>()?;
    let mut sums = Vec::with_capacity(area * nb * c);
    for _ in 0..area * nb * c {
        sums.push(f64::from_bits(r.u64()?));
    }
    let film = Film { width, height, crop, samples, blocks, splat, sums, counts, nonfinite };
    if !film.is_consistent() {
        return Err("its film is inconsistent".into());
    }
    Ok(Checkpoint { meta, film })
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

/// Reads and decodes a checkpoint file.
pub fn read(path: &Path) -> Result<Checkpoint, Error> {
    let bytes =
        std::fs::read(path).map_err(|e| Error::ReadCheckpoint { path: path.to_owned(), why: crate::io_reason(&e) })?;
    decode(&bytes).map_err(|why| Error::Checkpoint { path: path.to_owned(), why })
}

/// `A..B` with `A < B`.
pub fn parse_range(s: &str) -> Result<Range<u32>, String> {
    let bad = || format!("'{s}' is not a sample range: expected A..B with whole numbers A < B, like 0..64");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let a: u32 = a.trim().parse().map_err(|_| bad())?;
    let b: u32 = b.trim().parse().map_err(|_| bad())?;
    if a >= b {
        return Err(bad());
    }
    Ok(a..b)
}

/// `x0,y0,x1,y1`: the pixels `[x0, x1) × [y0, y1)`.
pub fn parse_crop(s: &str) -> Result<Crop, String> {
    let bad = || format!("'{s}' is not a crop: expected x0,y0,x1,y1 with x0 < x1 and y0 < y1, like 0,0,64,32");
    let v: Vec<u32> = s.split(',').map(|p| p.trim().parse().map_err(|_| bad())).collect::<Result<_, _>>()?;
    let [x0, y0, x1, y1] = v[..] else { return Err(bad()) };
    if x0 >= x1 || y0 >= y1 {
        return Err(bad());
    }
    Ok(Crop { x0, y0, x1, y1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        let mut film = Film::new(5, 4, Crop { x0: 1, y0: 1, x1: 4, y1: 3 }, 2);
        film.samples = 2..7;
        film.blocks = blocks_of(2..7);
        film.sums =
            (0..film.crop.area() * film.blocks.len() * 3).map(|i| [i as f64 * 0.1, -1.5, 1e-300][i % 3]).collect();
        film.counts = vec![5, 4, 5, 5, 3, 5];
        film.nonfinite = 3;
        let s = Settings::default();
        let file = |p: &str, size, hash| FileDigest { path: PathBuf::from(p), size, hash };
        let meta = Meta {
            scene: PathBuf::from("../a b/scene.toml"),
            files: vec![file("scene.toml", 120, 0xdead_beef), file("meshes/a b.ply", 1 << 40, u64::MAX)],
            settings: s.identity().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            settings_hash: settings_hash(&s),
            overrides: Overrides { spp: Some(8), integrator: Some("path".into()), ..Default::default() },
            target: 2..8,
            pass_spp: 2,
            tonemap: ToneMap::Filmic,
            exposure: -0.5,
        };
        Checkpoint { meta, film }
    }

    #[test]
    fn checkpoints_round_trip_bit_for_bit() {
        let c = sample();
        let bytes = encode(&c.meta, &c.film);
        assert_eq!(decode(&bytes).unwrap(), c);
        assert!(!c.is_complete());
        assert!(c.is_part());
        // A splatted film: 36 sums a pixel and block.
        let mut s = sample();
        s.film.splat = 1;
        s.film.sums = (0..s.film.crop.area() * s.film.blocks.len() * 36).map(|i| i as f64 / 7.0).collect();
        let bytes = encode(&s.meta, &s.film);
        assert_eq!(decode(&bytes).unwrap(), s);
        // Its sums cut to the plain film's length do not fit its splat.
        let mut short = s.clone();
        short.film.sums.truncate(c.film.sums.len());
        assert!(decode(&encode(&short.meta, &short.film)).unwrap_err().contains("wrong size"));
    }

    #[test]
    fn cut_or_damaged_checkpoints_are_refused() {
        let c = sample();
        let bytes = encode(&c.meta, &c.film);
        for n in [0, 7, 12, 40, bytes.len() / 2, bytes.len() - 1] {
            assert!(decode(&bytes[..n]).is_err(), "cut at {n}");
        }
        let mut bad = bytes.clone();
        bad[bytes.len() / 2] ^= 1;
        assert!(decode(&bad).unwrap_err().contains("checksum"));
        let mut v1 = bytes.clone();
        v1[8] = 1;
        assert!(decode(&v1).unwrap_err().contains(&format!("version 1; this prism reads version {VERSION}")));
    }

    #[test]
    fn scene_differences_name_the_file() {
        let c = sample();
        let mut now = c.meta.files.clone();
        assert_eq!(c.meta.scene_difference(&now), None);
        // A renamed scene file with the same content is the same scene.
        now[0].path = PathBuf::from("renamed.toml");
        assert_eq!(c.meta.scene_difference(&now), None);
        now[1].hash ^= 1;
        assert_eq!(c.meta.scene_difference(&now).unwrap(), "'meshes/a b.ply' differs (same size, other content)");
        now[1].size += 1;
        assert!(c.meta.scene_difference(&now).unwrap().contains("1099511627776 and 1099511627777 bytes"));
        now.pop();
        assert!(c.meta.scene_difference(&now).unwrap().contains("'meshes/a b.ply' is read by one and not the other"));
        now.push(FileDigest { path: PathBuf::from("sky.hdr"), size: 1, hash: 1 });
        now.push(c.meta.files[1].clone());
        assert!(c.meta.scene_difference(&now).unwrap().contains("'sky.hdr' is read by one"));
        now[0].size = 7;
        assert!(
            c.meta
                .scene_difference(&now)
                .unwrap()
                .starts_with("the scene files differ: 'scene.toml' and 'renamed.toml'")
        );
    }

    #[test]
    fn scenes_are_named_relative_to_the_checkpoint() {
        let dir = std::env::temp_dir().join(format!("prism-ckpt-rel-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("scenes/models")).unwrap();
        std::fs::create_dir_all(dir.join("out/parts")).unwrap();
        let scene = dir.join("scenes/models/../a.toml");
        std::fs::write(dir.join("scenes/a.toml"), "").unwrap();
        let ckpt = dir.join("out/parts/x.exr.ckpt");
        let rel = relative_scene(&ckpt, &scene);
        assert_eq!(rel, Path::new("../../scenes/a.toml"));
        let meta = Meta { scene: rel, ..sample().meta };
        assert_eq!(
            std::fs::canonicalize(scene_path(&ckpt, &meta)).unwrap(),
            dir.join("scenes/a.toml").canonicalize().unwrap()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn ranges_and_crops_parse_and_bad_ones_say_why() {
        assert_eq!(parse_range("0..64"), Ok(0..64));
        assert_eq!(parse_crop("0, 0,64,32"), Ok(Crop { x0: 0, y0: 0, x1: 64, y1: 32 }));
        for bad in ["", "3", "4..4", "5..2", "-1..3", "a..b"] {
            assert!(parse_range(bad).unwrap_err().contains("expected A..B"), "{bad}");
        }
        for bad in ["", "1,2,3", "0,0,0,5", "3,0,1,5", "1,2,3,4,5"] {
            assert!(parse_crop(bad).unwrap_err().contains("expected x0,y0,x1,y1"), "{bad}");
        }
    }

    #[test]
    fn the_settings_hash_sees_every_setting() {
        let a = Settings::default();
        let b = Settings { seed: a.seed + 1, ..a.clone() };
        let c = Settings { clamp: 3.0, ..a.clone() };
        assert_ne!(settings_hash(&a), settings_hash(&b));
        assert_ne!(settings_hash(&a), settings_hash(&c));
        assert_eq!(settings_hash(&a), settings_hash(&a.clone()));
        assert_eq!(path_for(Path::new("out/x.exr")), PathBuf::from("out/x.exr.ckpt"));
    }
}
