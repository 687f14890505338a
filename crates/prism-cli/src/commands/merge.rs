//! `prism merge`: parts rendered with `--samples` or `--crop` into the image
//! one full render gives, bit for bit; anything inconsistent is refused.
//!
//! Everything is checked from the parts' headers before any film is read;
//! the films are then read a band of rows at a time
//! ([`checkpoint::merge_image`]), so 64 parts of a 4K image take the memory
//! of about two films, not 64.

use super::note_nonfinite;
use crate::args::MergeArgs;
use anyhow::{Result, anyhow, bail, ensure};
use prism::film::{FilmShape, MergePlan};
use prism::{Crop, MergeError};
use prism_io::checkpoint::{self, Part};
use prism_io::{Format, image_file};
use std::io::Write;

/// `prism merge`.
pub(super) fn run(a: &MergeArgs) -> Result<()> {
    Format::from_path(&a.output)?;
    let mut parts = Vec::new();
    for p in &a.parts {
        let path = if p.extension().is_some_and(|e| e == "ckpt") { p.clone() } else { checkpoint::path_for(p) };
        parts.push(Part::open(&path)?);
    }
    let (p0, c0) = (&parts[0].path, parts[0].reader.meta());
    for (p, c) in parts[1..].iter().map(|p| (&p.path, p.reader.meta())) {
        if let Some(diff) = checkpoint::scene_difference(&c0.files, &c.files) {
            bail!(
                "cannot merge '{}' with '{}': they are renders of different scenes ({diff})",
                p.display(),
                p0.display()
            );
        }
        if c.settings_hash != c0.settings_hash {
            let diffs: Vec<String> = c
                .settings
                .iter()
                .zip(&c0.settings)
                .filter(|(x, y)| x != y)
                .map(|((k, v), (_, v0))| format!("{k} {v} vs {v0}"))
                .collect();
            bail!(
                "cannot merge '{}' with '{}': they were rendered with different settings ({})",
                p.display(),
                p0.display(),
                if diffs.is_empty() { "the settings differ".to_string() } else { diffs.join(", ") }
            );
        }
    }
    let shapes: Vec<FilmShape> = parts.iter().map(|p| p.reader.shape().clone()).collect();
    let describe = |i: usize| {
        let (p, s) = (&parts[i].path, &shapes[i]);
        let (r, k) = (&s.samples, s.crop);
        format!("'{}' (samples {}..{}, crop {},{},{},{})", p.display(), r.start, r.end, k.x0, k.y0, k.x1, k.y1)
    };
    let unfinished: Vec<String> = parts
        .iter()
        .filter(|p| !p.reader.is_complete())
        .map(|p| {
            let (s, m) = (p.reader.shape(), p.reader.meta());
            format!(
                "'{}' holds samples {}..{} of its {}..{}: resume it first (prism render --resume {})",
                p.path.display(),
                s.samples.start,
                s.samples.end,
                m.target.start,
                m.target.end,
                p.path.display()
            )
        })
        .collect();
    let hint = if unfinished.is_empty() { String::new() } else { format!("; {}", unfinished.join("; ")) };
    let plan = MergePlan::new(&shapes).map_err(|e| match e {
        MergeError::Overlap(i, j) => {
            anyhow!("cannot merge {} and {}: both hold the same samples of the same pixels", describe(i), describe(j))
        }
        e => anyhow!("cannot merge: {e}{hint}"),
    })?;
    let spp = c0.spp();
    let (w, h) = (shapes[0].width, shapes[0].height);
    let (crop, samples) = (plan.crop(), plan.samples());
    ensure!(
        crop == Crop::full(w, h) && samples == (0..spp),
        "cannot merge: the parts hold samples {}..{} of pixels {},{},{},{}, not all {spp} samples of the whole {w}x{h} \
         image; parts: {}{hint}",
        samples.start,
        samples.end,
        crop.x0,
        crop.y0,
        crop.x1,
        crop.y1,
        (0..parts.len()).map(describe).collect::<Vec<_>>().join(", ")
    );
    let (map, exposure) = (c0.tonemap, c0.exposure);
    let n = parts.len();
    let image = checkpoint::merge_image(&plan, parts)?;
    image_file::write_image_mapped(&a.output, &image, map, exposure)?;
    if !a.quiet {
        let mut err = std::io::stderr().lock();
        note_nonfinite(&mut err, plan.nonfinite());
        let _ = writeln!(err, "merged {n} parts ({w}x{h}, {spp} spp) into {}", a.output.display());
    }
    Ok(())
}
