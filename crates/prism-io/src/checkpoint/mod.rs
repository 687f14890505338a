//! Checkpoint files (`OUT.ckpt`): the film of a render in full precision and
//! everything needed to continue it or merge it with other parts.
//!
//! Layout (all integers little-endian):
//!
//! ```text
//! "PRISMCKP"            8 bytes of magic
//! version               u32, 4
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
//! rows                  for each row of the crop, top to bottom:
//!   counts                u32 per pixel of the row
//!   sums                  f64 × channels(splat) per block per pixel of the row, pixel-major
//!                           (RGB, or splatted: weighted RGB and weight per neighbour)
//! checksum              u64, XXH3-64 of every byte before it
//! ```
//!
//! A file that is cut short or damaged fails the checksum and is refused.
//! Rows come whole and in order so that a merge can read a band of rows of
//! each part at a time ([`PartReader`], [`merge_image`]), and the checksum
//! is XXH3 so that checking gigabytes of parts costs little beside reading
//! them.
//! Version 1 named the scene by an absolute path and hashed its file alone,
//! so a changed mesh or texture went unnoticed; it is refused with a message.
//! Version 2 had no splat field (every film kept RGB sums). Version 3 held
//! every count, then every sum, under an FNV-1a checksum; it is still read.

mod format;
mod merge;
mod stream;

pub use format::{MAGIC, PartReader, VERSION, decode, encode};
pub use merge::{Merged, merge_files, same_render};
pub use stream::{Part, merge_image};

use crate::Error;
use crate::hash::fnv1a;
use prism::{Crop, Film, Settings, ToneMap};
use prism_scene::{FileDigest, Overrides};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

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

/// A meta for tests of the film's formats.
#[cfg(test)]
pub(crate) fn tests_meta() -> Meta {
    tests::sample().meta
}

#[cfg(test)]
mod tests {
    use super::*;
    use prism::film::blocks_of;

    pub(super) fn sample() -> Checkpoint {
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
        assert!(decode(&v1).unwrap_err().contains(&format!("version 1; this prism reads versions 3 to {VERSION}")));
        let mut after = bytes.clone();
        after.push(0);
        assert!(decode(&after).unwrap_err().contains("wrong size"));
    }

    #[test]
    fn version_3_checkpoints_are_still_read() {
        let c = sample();
        let v3 = format::encode_v3(&c.meta, &c.film);
        assert_eq!(decode(&v3).unwrap(), c);
        let mut bad = v3.clone();
        bad[v3.len() / 2] ^= 1;
        assert!(decode(&bad).unwrap_err().contains("checksum"));
    }

    #[test]
    fn a_reader_hands_out_bands_that_make_the_film() {
        let c = sample();
        let bytes = encode(&c.meta, &c.film);
        let mut r = PartReader::new(&bytes[..], Some(bytes.len() as u64)).unwrap();
        assert_eq!((r.meta(), r.shape()), (&c.meta, &c.film.shape()));
        // Rows before the crop are empty; the crop's rows 1 and 2 come one by one.
        assert_eq!(r.read_rows(0..1).unwrap().counts, Vec::<u32>::new());
        let a = r.read_rows(0..2).unwrap();
        let b = r.read_rows(2..9).unwrap();
        assert_eq!((a.crop.y0, a.crop.y1, b.crop.y0, b.crop.y1), (1, 2, 2, 3));
        assert_eq!([a.counts, b.counts].concat(), c.film.counts);
        assert_eq!([a.sums, b.sums].concat(), c.film.sums);
        r.finish().unwrap();
        // A damaged sum is handed out, but finish refuses the file.
        let mut bad = bytes.clone();
        bad[bytes.len() - 20] ^= 4;
        let mut r = PartReader::new(&bad[..], Some(bad.len() as u64)).unwrap();
        r.read_rows(0..6).unwrap();
        assert!(r.finish().unwrap_err().contains("checksum"));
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
