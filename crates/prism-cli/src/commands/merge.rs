//! `prism merge`: parts rendered with `--samples` or `--crop` into the image
//! one full render gives, bit for bit; anything inconsistent is refused.

use super::note_nonfinite;
use crate::args::MergeArgs;
use anyhow::{Result, anyhow, bail, ensure};
use prism::{Crop, Film, MergeError};
use prism_io::checkpoint;
use prism_io::{Format, image_file};
use std::io::Write;

/// `prism merge`.
pub(super) fn run(a: &MergeArgs) -> Result<()> {
    Format::from_path(&a.output)?;
    let mut parts = Vec::new();
    for p in &a.parts {
        let path = if p.extension().is_some_and(|e| e == "ckpt") { p.clone() } else { checkpoint::path_for(p) };
        parts.push((path.clone(), checkpoint::read(&path)?));
    }
    let (p0, c0) = &parts[0];
    for (p, c) in &parts[1..] {
        if let Some(diff) = checkpoint::scene_difference(&c0.meta.files, &c.meta.files) {
            bail!(
                "cannot merge '{}' with '{}': they are renders of different scenes ({diff})",
                p.display(),
                p0.display()
            );
        }
        if c.meta.settings_hash != c0.meta.settings_hash {
            let diffs: Vec<String> = c
                .meta
                .settings
                .iter()
                .zip(&c0.meta.settings)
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
    let films: Vec<&Film> = parts.iter().map(|(_, c)| &c.film).collect();
    let describe = |i: usize| {
        let (p, c) = &parts[i];
        let (r, k) = (&c.film.samples, c.film.crop);
        format!("'{}' (samples {}..{}, crop {},{},{},{})", p.display(), r.start, r.end, k.x0, k.y0, k.x1, k.y1)
    };
    let unfinished: Vec<String> = parts
        .iter()
        .filter(|(_, c)| !c.is_complete())
        .map(|(p, c)| {
            format!(
                "'{}' holds samples {}..{} of its {}..{}: resume it first (prism render --resume {})",
                p.display(),
                c.film.samples.start,
                c.film.samples.end,
                c.meta.target.start,
                c.meta.target.end,
                p.display()
            )
        })
        .collect();
    let hint = if unfinished.is_empty() { String::new() } else { format!("; {}", unfinished.join("; ")) };
    let merged = Film::merge(&films).map_err(|e| match e {
        MergeError::Overlap(i, j) => {
            anyhow!("cannot merge {} and {}: both hold the same samples of the same pixels", describe(i), describe(j))
        }
        e => anyhow!("cannot merge: {e}{hint}"),
    })?;
    let spp = c0.meta.spp();
    let (w, h) = (merged.width, merged.height);
    ensure!(
        merged.crop == Crop::full(w, h) && merged.samples == (0..spp),
        "cannot merge: the parts hold samples {}..{} of pixels {},{},{},{}, not all {spp} samples of the whole {w}x{h} \
         image; parts: {}{hint}",
        merged.samples.start,
        merged.samples.end,
        merged.crop.x0,
        merged.crop.y0,
        merged.crop.x1,
        merged.crop.y1,
        (0..parts.len()).map(describe).collect::<Vec<_>>().join(", ")
    );
    image_file::write_image_mapped(&a.output, &merged.image(), c0.meta.tonemap, c0.meta.exposure)?;
    if !a.quiet {
        let mut err = std::io::stderr().lock();
        note_nonfinite(&mut err, merged.nonfinite);
        let _ = writeln!(err, "merged {} parts ({w}x{h}, {spp} spp) into {}", parts.len(), a.output.display());
    }
    Ok(())
}
