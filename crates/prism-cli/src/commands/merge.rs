//! `prism merge`: parts rendered with `--samples` or `--crop` into the image
//! one full render gives, bit for bit; anything inconsistent is refused.
//!
//! Everything is checked from the parts' headers before any film is read;
//! the films are then read a band of rows at a time
//! ([`checkpoint::merge_files`]), so 64 parts of a 4K image take the memory
//! of about two films, not 64.

use super::note_nonfinite;
use crate::args::MergeArgs;
use anyhow::Result;
use prism_io::checkpoint;
use prism_io::{Format, image_file};
use std::io::Write;

/// `prism merge`.
pub(super) fn run(a: &MergeArgs) -> Result<()> {
    Format::from_path(&a.output)?;
    let paths: Vec<_> = a
        .parts
        .iter()
        .map(|p| if p.extension().is_some_and(|e| e == "ckpt") { p.clone() } else { checkpoint::path_for(p) })
        .collect();
    let m = checkpoint::merge_files(&paths)?;
    image_file::write_image_mapped(&a.output, &m.image, m.meta.tonemap, m.meta.exposure)?;
    if !a.quiet {
        let mut err = std::io::stderr().lock();
        note_nonfinite(&mut err, m.nonfinite);
        let (w, h) = (m.image.width, m.image.height);
        let _ = writeln!(err, "merged {} parts ({w}x{h}, {} spp) into {}", m.parts, m.meta.spp(), a.output.display());
    }
    Ok(())
}
