//! `prism compare A B`: the metrics of image B against the reference A.

use super::print;
use crate::args::CompareArgs;
use anyhow::Result;
use std::io::Write;

/// `prism compare`.
pub(super) fn run(a: &CompareArgs) -> Result<()> {
    let m = prism_io::compare::compare_files(&a.reference, &a.test, a.diff.as_deref(), a.hdr)?;
    let text = if a.json { m.to_json(&a.reference, &a.test) } else { m.to_text(&a.reference, &a.test) };
    print(&text)?;
    if let Some(d) = &a.diff {
        // On stderr, so that stdout stays one JSON object with --json.
        let mut err = std::io::stderr().lock();
        let _ = writeln!(err, "wrote {}", d.display());
    }
    Ok(())
}
