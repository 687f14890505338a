//! Merging checkpoint files into the image one render of the whole gives,
//! bit for bit, as `prism merge` and the Python package's farm driver do:
//! everything is checked from the parts' headers (one scene, one settings,
//! parts that fit together and hold every sample of every pixel) before any
//! film is read; the films are then read a band of rows at a time
//! ([`merge_image`]), so many parts of a large image take the memory of
//! about two films.

use super::{Meta, Part, merge_image, scene_difference};
use crate::Error;
use prism::film::{FilmShape, MergePlan};
use prism::{Crop, Image, MergeError};
use std::path::PathBuf;

/// Whether these records are of parts of one render: the same scene (every
/// file it read) and the same settings. The error names the first part
/// that differs from part 0 by `name` and says how.
pub fn same_render(metas: &[&Meta], name: impl Fn(usize) -> String) -> Result<(), String> {
    let Some(m0) = metas.first() else { return Ok(()) };
    for (i, m) in metas.iter().enumerate().skip(1) {
        if let Some(diff) = scene_difference(&m0.files, &m.files) {
            return Err(format!(
                "cannot merge {} with {}: they are renders of different scenes ({diff})",
                name(i),
                name(0)
            ));
        }
        if m.settings_hash != m0.settings_hash {
            let diffs: Vec<String> = m
                .settings
                .iter()
                .zip(&m0.settings)
                .filter(|(x, y)| x != y)
                .map(|((k, v), (_, v0))| format!("{k} {v} vs {v0}"))
                .collect();
            return Err(format!(
                "cannot merge {} with {}: they were rendered with different settings ({})",
                name(i),
                name(0),
                if diffs.is_empty() { "the settings differ".to_string() } else { diffs.join(", ") }
            ));
        }
    }
    Ok(())
}

/// The merge of checkpoint files.
#[derive(Debug)]
pub struct Merged {
    /// The whole image.
    pub image: Image,
    /// The first part's record: the scene, settings, tone curve and exposure.
    pub meta: Meta,
    /// How many parts.
    pub parts: usize,
    /// Their non-finite samples together.
    pub nonfinite: u64,
}

/// Merges the checkpoint files `paths` into the image of the render they
/// are parts of. Parts of different scenes or settings, parts that overlap
/// or leave a gap, and unfinished parts are refused (an `Error::Merge`
/// naming the files) before any film is read; a damaged part is refused
/// before the image is returned.
pub fn merge_files(paths: &[PathBuf]) -> Result<Merged, Error> {
    let merge = |why: String| Error::Merge { why };
    if paths.is_empty() {
        return Err(merge("cannot merge: no parts given".into()));
    }
    let parts: Vec<Part> = paths.iter().map(|p| Part::open(p)).collect::<Result<_, _>>()?;
    let quoted = |i: usize| format!("'{}'", parts[i].path.display());
    let metas: Vec<&Meta> = parts.iter().map(|p| p.reader.meta()).collect();
    same_render(&metas, quoted).map_err(merge)?;
    let shapes: Vec<FilmShape> = parts.iter().map(|p| p.reader.shape().clone()).collect();
    let describe = |i: usize| {
        let (r, k) = (&shapes[i].samples, shapes[i].crop);
        format!("{} (samples {}..{}, crop {},{},{},{})", quoted(i), r.start, r.end, k.x0, k.y0, k.x1, k.y1)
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
    let plan = MergePlan::new(&shapes).map_err(|e| {
        merge(match e {
            MergeError::Overlap(i, j) => {
                format!(
                    "cannot merge {} and {}: both hold the same samples of the same pixels",
                    describe(i),
                    describe(j)
                )
            }
            e => format!("cannot merge: {e}{hint}"),
        })
    })?;
    let meta = parts[0].reader.meta().clone();
    let spp = meta.spp();
    let (w, h) = (shapes[0].width, shapes[0].height);
    let (crop, samples) = (plan.crop(), plan.samples());
    if crop != Crop::full(w, h) || samples != (0..spp) {
        return Err(merge(format!(
            "cannot merge: the parts hold samples {}..{} of pixels {},{},{},{}, not all {spp} samples of the whole \
             {w}x{h} image; parts: {}{hint}",
            samples.start,
            samples.end,
            crop.x0,
            crop.y0,
            crop.x1,
            crop.y1,
            (0..parts.len()).map(describe).collect::<Vec<_>>().join(", ")
        )));
    }
    let n = parts.len();
    let image = merge_image(&plan, parts)?;
    Ok(Merged { image, meta, parts: n, nonfinite: plan.nonfinite() })
}
