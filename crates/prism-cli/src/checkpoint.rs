//! Checkpoint files (`OUT.ckpt`): the film of a render in full precision and
//! everything needed to continue it or merge it with other parts.
//!
//! Layout (all integers little-endian):
//!
//! ```text
//! "PRISMCKP"            8 bytes of magic
//! version               u32, 1
//! header length         u32, then that many bytes of UTF-8 text, one `key value` per line:
//!                         scene PATH, scene-hash HEX (FNV-1a 64 of the scene file's bytes),
//!                         settings-hash HEX (of the setting.* lines), setting.NAME VALUE for
//!                         every render setting, override.NAME VALUE for each command-line
//!                         override, target A..B, pass-spp N, tonemap MAP, exposure STOPS
//! width height          u32 × 2, the whole image
//! crop                  u32 × 4: x0 y0 x1 y1
//! samples               u32 × 2: the range [a, b) every pixel of the crop holds
//! blocks                u32, the number of aligned sample blocks of [a, b)
//! nonfinite             u64
//! counts                u32 per crop pixel, row-major
//! sums                  f64 × 3 per block per crop pixel, pixel-major
//! checksum              u64, FNV-1a 64 of every byte before it
//! ```
//!
//! A file that is cut short or damaged fails the checksum and is refused.

use crate::args::ToneMapArg;
use anyhow::{Context, Result, bail, ensure};
use prism::film::blocks_of;
use prism::{Crop, Film, Settings};
use prism_scene::Overrides;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The first bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"PRISMCKP";
/// The format version written.
pub const VERSION: u32 = 1;

/// FNV-1a, 64 bits: a small stable hash for change detection (not security).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The hash of [`Settings::identity`].
pub fn settings_hash(s: &Settings) -> u64 {
    let text: String = s.identity().iter().map(|(k, v)| format!("{k} {v}\n")).collect();
    fnv1a(text.as_bytes())
}

/// What a checkpoint records besides the film.
#[derive(Clone, Debug, PartialEq)]
pub struct Meta {
    /// The scene file, absolute.
    pub scene: PathBuf,
    /// [`fnv1a`] of its bytes.
    pub scene_hash: u64,
    /// [`Settings::identity`] of the render.
    pub settings: Vec<(String, String)>,
    /// Their hash.
    pub settings_hash: u64,
    /// The command-line overrides the scene was loaded with.
    pub overrides: Overrides,
    /// The sample range the render was asked for.
    pub target: Range<u32>,
    /// Samples per pass; 0 for passes timed to about a second.
    pub pass_spp: u32,
    /// Tone curve of 8-bit outputs.
    pub tonemap: ToneMapArg,
    /// Exposure of 8-bit outputs.
    pub exposure: f32,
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
    pub fn is_part(&self, spp: u32) -> bool {
        self.meta.target != (0..spp) || self.film.crop != Crop::full(self.film.width, self.film.height)
    }
}

/// The checkpoint path of an output: its name with `.ckpt` appended.
pub fn path_for(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_os_string();
    s.push(".ckpt");
    PathBuf::from(s)
}

fn tonemap_name(t: ToneMapArg) -> &'static str {
    match t {
        ToneMapArg::Clamp => "clamp",
        ToneMapArg::Reinhard => "reinhard",
        ToneMapArg::Filmic => "filmic",
    }
}

/// The bytes of a checkpoint of `film`.
pub fn encode(meta: &Meta, film: &Film) -> Vec<u8> {
    let mut h = String::new();
    let mut line = |k: &str, v: &str| {
        debug_assert!(!k.contains([' ', '\n']) && !v.contains('\n'));
        h += &format!("{k} {v}\n");
    };
    line("scene", &meta.scene.to_string_lossy());
    line("scene-hash", &format!("{:016x}", meta.scene_hash));
    line("settings-hash", &format!("{:016x}", meta.settings_hash));
    for (k, v) in &meta.settings {
        line(&format!("setting.{k}"), v);
    }
    let o = &meta.overrides;
    let opt = |v: Option<String>| v.unwrap_or_default();
    line("override.width", &opt(o.width.map(|v| v.to_string())));
    line("override.height", &opt(o.height.map(|v| v.to_string())));
    line("override.spp", &opt(o.spp.map(|v| v.to_string())));
    line("override.max-depth", &opt(o.max_depth.map(|v| v.to_string())));
    line("override.integrator", &opt(o.integrator.clone()));
    line("override.seed", &opt(o.seed.map(|v| v.to_string())));
    line("target", &format!("{}..{}", meta.target.start, meta.target.end));
    line("pass-spp", &meta.pass_spp.to_string());
    line("tonemap", tonemap_name(meta.tonemap));
    line("exposure", &meta.exposure.to_string());

    let mut b = Vec::with_capacity(64 + h.len() + film.counts.len() * 4 + film.sums.len() * 24);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&(h.len() as u32).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    let c = film.crop;
    for v in [film.width, film.height, c.x0, c.y0, c.x1, c.y1, film.samples.start, film.samples.end] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&(film.blocks.len() as u32).to_le_bytes());
    b.extend_from_slice(&film.nonfinite.to_le_bytes());
    for n in &film.counts {
        b.extend_from_slice(&n.to_le_bytes());
    }
    for s in &film.sums {
        for v in s {
            b.extend_from_slice(&v.to_le_bytes());
        }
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
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        ensure!(self.b.len() - self.at >= n, "it is cut short");
        self.at += n;
        Ok(&self.b[self.at - n..self.at])
    }
    fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into()?))
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into()?))
    }
}

/// Decodes a checkpoint; errors say what is wrong with it.
pub fn decode(bytes: &[u8]) -> Result<Checkpoint> {
    ensure!(bytes.len() >= 16 && &bytes[..8] == MAGIC, "it is not a prism checkpoint");
    let version = u32::from_le_bytes(bytes[8..12].try_into()?);
    ensure!(version == VERSION, "it is checkpoint version {version}; this prism reads version {VERSION}");
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    ensure!(fnv1a(body) == u64::from_le_bytes(tail.try_into()?), "it is damaged or incomplete (bad checksum)");
    let mut r = Reader { b: body, at: 12 };
    let hlen = r.u32()? as usize;
    let header = std::str::from_utf8(r.take(hlen)?).context("its header is not UTF-8")?;
    let mut map = BTreeMap::new();
    let mut settings = Vec::new();
    for line in header.lines() {
        let (k, v) = line.split_once(' ').with_context(|| format!("bad header line '{line}'"))?;
        if let Some(name) = k.strip_prefix("setting.") {
            settings.push((name.to_string(), v.to_string()));
        } else {
            map.insert(k, v);
        }
    }
    let get = |k: &str| map.get(k).copied().with_context(|| format!("its header has no '{k}'"));
    let hex = |k: &str| -> Result<u64> { u64::from_str_radix(get(k)?, 16).with_context(|| format!("bad '{k}'")) };
    fn opt<T: std::str::FromStr>(v: &str) -> Result<Option<T>> {
        if v.is_empty() { Ok(None) } else { v.parse().map(Some).map_err(|_| anyhow::anyhow!("bad override '{v}'")) }
    }
    let overrides = Overrides {
        width: opt(get("override.width")?)?,
        height: opt(get("override.height")?)?,
        spp: opt(get("override.spp")?)?,
        max_depth: opt(get("override.max-depth")?)?,
        integrator: opt(get("override.integrator")?)?,
        seed: opt(get("override.seed")?)?,
    };
    let target = parse_range(get("target")?).map_err(anyhow::Error::msg)?;
    let tonemap = match get("tonemap")? {
        "clamp" => ToneMapArg::Clamp,
        "reinhard" => ToneMapArg::Reinhard,
        "filmic" => ToneMapArg::Filmic,
        t => bail!("unknown tone map '{t}'"),
    };
    let meta = Meta {
        scene: PathBuf::from(get("scene")?),
        scene_hash: hex("scene-hash")?,
        settings,
        settings_hash: hex("settings-hash")?,
        overrides,
        target,
        pass_spp: get("pass-spp")?.parse().context("bad 'pass-spp'")?,
        tonemap,
        exposure: get("exposure")?.parse().context("bad 'exposure'")?,
    };
    let (width, height) = (r.u32()?, r.u32()?);
    let crop = Crop { x0: r.u32()?, y0: r.u32()?, x1: r.u32()?, y1: r.u32()? };
    ensure!(crop.is_valid_in(width, height), "its crop does not fit its image");
    let samples = r.u32()?..r.u32()?;
    ensure!(samples.start <= samples.end, "its sample range is empty backwards");
    let nb = r.u32()? as usize;
    let blocks = blocks_of(samples.clone());
    ensure!(nb == blocks.len(), "its block count does not match its samples");
    let nonfinite = r.u64()?;
    let area = crop.area();
    ensure!(body.len() - r.at == area * 4 + area * nb * 24, "its film has the wrong size");
    let counts = (0..area).map(|_| r.u32()).collect::<Result<Vec<_>>>()?;
    let mut sums = Vec::with_capacity(area * nb);
    for _ in 0..area * nb {
        let v = [r.u64()?, r.u64()?, r.u64()?].map(f64::from_bits);
        sums.push(v);
    }
    let film = Film { width, height, crop, samples, blocks, sums, counts, nonfinite };
    ensure!(film.is_consistent(), "its film is inconsistent");
    Ok(Checkpoint { meta, film })
}

/// Reads and decodes a checkpoint file.
pub fn read(path: &Path) -> Result<Checkpoint> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read checkpoint '{}'", path.display()))?;
    decode(&bytes).with_context(|| format!("cannot use checkpoint '{}'", path.display()))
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
        film.sums = (0..film.crop.area() * film.blocks.len()).map(|i| [i as f64 * 0.1, -1.5, 1e-300]).collect();
        film.counts = vec![5, 4, 5, 5, 3, 5];
        film.nonfinite = 3;
        let s = Settings::default();
        let meta = Meta {
            scene: PathBuf::from("/a b/scene.toml"),
            scene_hash: 0xdead_beef,
            settings: s.identity().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            settings_hash: settings_hash(&s),
            overrides: Overrides { spp: Some(8), integrator: Some("path".into()), ..Default::default() },
            target: 2..8,
            pass_spp: 2,
            tonemap: ToneMapArg::Filmic,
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
        assert!(c.is_part(8));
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
        assert!(format!("{:#}", decode(&bad).unwrap_err()).contains("checksum"));
        let mut v2 = bytes.clone();
        v2[8] = 2;
        assert!(format!("{:#}", decode(&v2).unwrap_err()).contains("version 2"));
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
