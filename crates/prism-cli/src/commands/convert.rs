//! `prism convert`: any scene format Prism reads → Prism TOML.

use super::print;
use crate::args::ConvertArgs;
use anyhow::{Context, Result};
use std::io::Write;

/// `prism convert`.
pub(super) fn run(a: &ConvertArgs) -> Result<()> {
    let converted = prism_scene::convert_file(&a.scene, &a.overrides.to_overrides(), &a.output)?;
    let mut stderr = std::io::stderr().lock();
    for w in &converted.warnings {
        let _ = writeln!(stderr, "warning: {w}");
    }
    prism_io::write_bytes_atomic(&a.output, converted.toml.as_bytes())
        .with_context(|| format!("cannot write `{}`", a.output.display()))?;
    print(&format!("wrote {}\n", a.output.display()))
}
