//! The work folder of a farm render (`OUT.farm/`): its manifest, the parts a
//! render is split into, and where each part's files are.
//!
//! ```text
//! OUT.farm/manifest.toml     the scene, output, parts, flags, prism binary, job ids
//! OUT.farm/part.sh merge.sh  the sbatch scripts
//! OUT.farm/parts/part-K.exr  part K's image and its checkpoint part-K.exr.ckpt
//! OUT.farm/state/part-K.started, part-K.exit   what part K's last run recorded
//! OUT.farm/logs/             Slurm's output of every task and merge
//! ```

use crate::args::farm::SplitBy;
use anyhow::{Context, Result, bail};
use prism::Crop;
use prism_scene::toml_string as quote;
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The file that makes a folder a farm folder.
pub(crate) const MANIFEST: &str = "manifest.toml";
/// The manifest format written.
const VERSION: u32 = 1;

/// One part: a range of samples of a rectangle of pixels.
#[derive(Clone, Debug, Deserialize, PartialEq, Eq)]
pub(crate) struct Part {
    /// Its index, the array task id that renders it.
    pub index: u32,
    /// Samples `[a, b)` of every pixel.
    pub samples: [u32; 2],
    /// Pixels `x0, y0, x1, y1`.
    pub crop: [u32; 4],
}

impl Part {
    /// The crop as the renderer takes it.
    pub fn crop(&self) -> Crop {
        let [x0, y0, x1, y1] = self.crop;
        Crop { x0, y0, x1, y1 }
    }

    /// `samples 0..8, crop 0,0,64,64`.
    pub fn describe(&self) -> String {
        let ([a, b], [x0, y0, x1, y1]) = (self.samples, self.crop);
        format!("samples {a}..{b}, crop {x0},{y0},{x1},{y1}")
    }
}

/// One `sbatch` of part tasks, and the merge job submitted after it.
#[derive(Clone, Debug, Deserialize, PartialEq, Eq)]
pub(crate) struct Submission {
    /// The array job's id.
    pub array: String,
    /// The parts (array task ids) it runs.
    pub parts: Vec<u32>,
    /// The merge job's id, once submitted.
    #[serde(default)]
    pub merge: Option<String>,
}

/// `manifest.toml`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub(crate) struct Manifest {
    /// The format version.
    pub version: u32,
    /// The scene file, absolute.
    pub scene: PathBuf,
    /// The merged image, absolute.
    pub output: PathBuf,
    /// The prism binary every task runs, absolute.
    pub prism: PathBuf,
    /// How the render was split.
    pub by: String,
    /// The image and samples the scene and flags give.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Each part's `--write-every`.
    pub write_every: f64,
    /// Each part's `--pass-spp`, when given.
    #[serde(default)]
    pub pass_spp: Option<u32>,
    /// The render flags every part is given (`prism render`'s spelling).
    pub flags: Vec<String>,
    /// Extra options of every sbatch call.
    #[serde(default)]
    pub sbatch_args: Vec<String>,
    /// The parts, by index.
    pub parts: Vec<Part>,
    /// Every submission so far, oldest first.
    #[serde(default)]
    pub submissions: Vec<Submission>,
}

impl Manifest {
    /// The latest submission that runs part `index`, with its array job id.
    pub fn last_submission_of(&self, index: u32) -> Option<&Submission> {
        self.submissions.iter().rev().find(|s| s.parts.contains(&index))
    }

    /// The manifest's text.
    pub fn to_toml(&self) -> String {
        let mut t = String::from(
            "# A prism farm render (docs/farm.md): written by `prism farm slurm`, read by\n\
             # `prism farm part`, `status` and `resume`.\n",
        );
        let _ = writeln!(t, "version = {}", self.version);
        let _ = writeln!(t, "scene = {}", quote(&self.scene.to_string_lossy()));
        let _ = writeln!(t, "output = {}", quote(&self.output.to_string_lossy()));
        let _ = writeln!(t, "prism = {}", quote(&self.prism.to_string_lossy()));
        let _ = writeln!(t, "by = {}", quote(&self.by));
        let _ = writeln!(t, "width = {}\nheight = {}\nspp = {}", self.width, self.height, self.spp);
        let _ = writeln!(t, "write_every = {:?}", self.write_every);
        if let Some(n) = self.pass_spp {
            let _ = writeln!(t, "pass_spp = {n}");
        }
        let _ = writeln!(t, "flags = {}", list(&self.flags));
        let _ = writeln!(t, "sbatch_args = {}", list(&self.sbatch_args));
        for p in &self.parts {
            let ([a, b], [x0, y0, x1, y1]) = (p.samples, p.crop);
            let _ =
                writeln!(t, "\n[[parts]]\nindex = {}\nsamples = [{a}, {b}]\ncrop = [{x0}, {y0}, {x1}, {y1}]", p.index);
        }
        for s in &self.submissions {
            let parts: Vec<String> = s.parts.iter().map(u32::to_string).collect();
            let _ = writeln!(t, "\n[[submissions]]\narray = {}\nparts = [{}]", quote(&s.array), parts.join(", "));
            if let Some(m) = &s.merge {
                let _ = writeln!(t, "merge = {}", quote(m));
            }
        }
        t
    }

    /// Writes `dir/manifest.toml` (atomically: a task may read it meanwhile).
    pub fn write(&self, dir: &Path) -> Result<()> {
        Ok(prism_io::atomic::write_bytes_atomic(&dir.join(MANIFEST), self.to_toml().as_bytes())?)
    }

    /// Reads the manifest of the farm folder `dir`.
    pub fn read(dir: &Path) -> Result<Manifest> {
        let path = dir.join(MANIFEST);
        if !dir.is_dir() {
            bail!("'{}' is not a folder: expected the work folder OUT.farm of `prism farm slurm`", dir.display());
        }
        if !path.is_file() {
            bail!(
                "'{}' is not a farm folder: it has no {MANIFEST} (expected the work folder OUT.farm that \
                 `prism farm slurm` wrote)",
                dir.display()
            );
        }
        let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read '{}'", path.display()))?;
        let m: Manifest = toml::from_str(&text).map_err(|e| anyhow::anyhow!("'{}' is damaged: {e}", path.display()))?;
        if m.version != VERSION {
            bail!("'{}' is of farm manifest version {}; this prism reads version {VERSION}", path.display(), m.version);
        }
        for (i, p) in m.parts.iter().enumerate() {
            if p.index as usize != i {
                bail!("'{}' is damaged: part {i} has index {}", path.display(), p.index);
            }
        }
        Ok(m)
    }

    /// A new manifest, with no submissions yet.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        scene: PathBuf,
        output: PathBuf,
        prism: PathBuf,
        by: SplitBy,
        (width, height, spp): (u32, u32, u32),
        write_every: f64,
        pass_spp: Option<u32>,
        flags: Vec<String>,
        sbatch_args: Vec<String>,
        parts: Vec<Part>,
    ) -> Manifest {
        Manifest {
            version: VERSION,
            scene,
            output,
            prism,
            by: by.name().to_string(),
            width,
            height,
            spp,
            write_every,
            pass_spp,
            flags,
            sbatch_args,
            parts,
            submissions: Vec::new(),
        }
    }
}

/// Where part `index`'s image is; its checkpoint is this with `.ckpt`.
pub(crate) fn part_image(dir: &Path, index: u32) -> PathBuf {
    dir.join("parts").join(format!("part-{index:03}.exr"))
}

/// Part `index`'s state file of kind `started` or `exit`.
pub(crate) fn state_file(dir: &Path, index: u32, kind: &str) -> PathBuf {
    dir.join("state").join(format!("part-{index:03}.{kind}"))
}

/// The work folder of the merged image `out`: `OUT.farm` beside it.
pub(crate) fn folder_for(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_os_string();
    s.push(".farm");
    PathBuf::from(s)
}

/// Splits a `width × height`, `spp` render into `n` parts.
pub(crate) fn split(by: SplitBy, n: u32, width: u32, height: u32, spp: u32) -> Result<Vec<Part>> {
    if n < 2 {
        bail!("--parts {n}: a farm render needs 2 parts or more (one part is `prism render`)");
    }
    let (tiles, ranges) = match by {
        SplitBy::Samples => {
            if n > spp {
                bail!(
                    "--parts {n} is more than the {spp} samples per pixel to split (--by samples gives each part \
                     some of them): use --parts {spp} or fewer, --by tiles, or a larger --spp"
                );
            }
            (1, n)
        }
        SplitBy::Tiles => {
            if n > height {
                bail!(
                    "--parts {n} is more than the {height} rows of the image to split (--by tiles gives each part \
                     a band of rows): use --parts {height} or fewer, --by samples, or a larger --height"
                );
            }
            (n, 1)
        }
        SplitBy::Both => {
            // The most even tiles × ranges (balanced parts of each kind), more tiles on a tie.
            let best = (1..=n)
                .filter(|t| n.is_multiple_of(*t) && *t <= height && n / t <= spp)
                .min_by_key(|t| ((*t as i64 - (n / t) as i64).abs(), u32::MAX - t));
            let Some(t) = best else {
                bail!(
                    "--parts {n} cannot be split into bands of the {height} rows times ranges of the {spp} samples \
                     per pixel (--by both): use fewer parts"
                );
            };
            (t, n / t)
        }
    };
    let cut = |i: u32, k: u32, total: u32| (u64::from(i) * u64::from(total) / u64::from(k)) as u32;
    let mut parts = Vec::with_capacity(n as usize);
    for t in 0..tiles {
        for r in 0..ranges {
            parts.push(Part {
                index: parts.len() as u32,
                samples: [cut(r, ranges, spp), cut(r + 1, ranges, spp)],
                crop: [0, cut(t, tiles, height), width, cut(t + 1, tiles, height)],
            });
        }
    }
    Ok(parts)
}

fn list(v: &[String]) -> String {
    format!("[{}]", v.iter().map(|s| quote(s)).collect::<Vec<_>>().join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ranges(p: &[Part]) -> Vec<[u32; 2]> {
        p.iter().map(|p| p.samples).collect()
    }

    #[test]
    fn sample_ranges_cover_the_samples_once_each() {
        let p = split(SplitBy::Samples, 3, 32, 18, 8).unwrap();
        assert_eq!(ranges(&p), [[0, 2], [2, 5], [5, 8]]);
        assert!(p.iter().all(|p| p.crop == [0, 0, 32, 18]));
        assert_eq!(p.iter().map(|p| p.index).collect::<Vec<_>>(), [0, 1, 2]);
    }

    #[test]
    fn bands_cover_the_rows_once_each() {
        let p = split(SplitBy::Tiles, 4, 32, 18, 8).unwrap();
        let rows: Vec<[u32; 2]> = p.iter().map(|p| [p.crop[1], p.crop[3]]).collect();
        assert_eq!(rows, [[0, 4], [4, 9], [9, 13], [13, 18]]);
        assert!(p.iter().all(|p| p.samples == [0, 8] && p.crop[0] == 0 && p.crop[2] == 32));
    }

    #[test]
    fn both_splits_into_even_bands_times_ranges() {
        let p = split(SplitBy::Both, 6, 32, 18, 8).unwrap();
        // 3 bands × 2 ranges (the most even factors, more bands on a tie).
        let got: Vec<([u32; 2], [u32; 2])> = p.iter().map(|p| ([p.crop[1], p.crop[3]], p.samples)).collect();
        assert_eq!(
            got,
            [
                ([0, 6], [0, 4]),
                ([0, 6], [4, 8]),
                ([6, 12], [0, 4]),
                ([6, 12], [4, 8]),
                ([12, 18], [0, 4]),
                ([12, 18], [4, 8])
            ]
        );
        // 7 is prime: 7 bands of 1 range; with 4 rows it cannot be split.
        assert_eq!(split(SplitBy::Both, 7, 32, 18, 8).unwrap().len(), 7);
        assert!(split(SplitBy::Both, 7, 32, 4, 4).unwrap_err().to_string().contains("cannot be split"));
    }

    #[test]
    fn impossible_splits_say_why() {
        assert!(split(SplitBy::Samples, 0, 8, 8, 8).unwrap_err().to_string().contains("2 parts or more"));
        assert!(split(SplitBy::Samples, 9, 8, 8, 8).unwrap_err().to_string().contains("more than the 8 samples"));
        assert!(split(SplitBy::Tiles, 9, 8, 8, 64).unwrap_err().to_string().contains("more than the 8 rows"));
    }

    #[test]
    fn the_manifest_reads_back_as_written() {
        let mut m = Manifest::new(
            "/a \"b\"/s.toml".into(),
            "/o/out.exr".into(),
            "/bin/prism".into(),
            SplitBy::Tiles,
            (32, 18, 8),
            60.0,
            Some(1),
            vec!["--width".into(), "32".into(), "-D".into(), "x=\\y\t".into()],
            vec!["--partition=a".into()],
            split(SplitBy::Tiles, 2, 32, 18, 8).unwrap(),
        );
        m.submissions.push(Submission { array: "12".into(), parts: vec![0, 1], merge: Some("13".into()) });
        m.submissions.push(Submission { array: "14".into(), parts: vec![1], merge: None });
        let dir = std::env::temp_dir().join(format!("prism-manifest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        m.write(&dir).unwrap();
        let back = Manifest::read(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        let back = back.unwrap();
        assert_eq!(back, m);
        assert_eq!(back.last_submission_of(1).unwrap().array, "14");
        assert_eq!(back.last_submission_of(0).unwrap().array, "12");
    }
}
