//! Command-line overrides of `[render]` settings.

use crate::describe::{RenderDesc, Val};
use crate::error::{At, Res};
use crate::reader;

/// Settings that replace the scene file's `[render]` values. Each is checked
/// like the value it replaces; errors name the flag (`--spp`), not a line.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Overrides {
    /// `--width`.
    pub width: Option<u32>,
    /// `--height`.
    pub height: Option<u32>,
    /// `--spp`.
    pub spp: Option<u32>,
    /// `--max-depth`.
    pub max_depth: Option<u32>,
    /// `--integrator`, by name ("whitted", "debug-normal", ...).
    pub integrator: Option<String>,
    /// `--seed`.
    pub seed: Option<u64>,
}

pub(crate) fn apply(r: &mut RenderDesc, o: &Overrides) -> Res<()> {
    let int = |v: u32, flag| Val::new(i64::from(v), At::Flag(flag));
    if let Some(v) = o.width {
        r.width = int(v, "--width");
    }
    if let Some(v) = o.height {
        r.height = int(v, "--height");
    }
    if let Some(v) = o.spp {
        r.spp = int(v, "--spp");
    }
    if let Some(v) = o.max_depth {
        r.max_depth = int(v, "--max-depth");
    }
    if let Some(v) = o.seed {
        r.seed = Val::new(v, At::Flag("--seed"));
    }
    if let Some(name) = &o.integrator {
        let at = At::Flag("--integrator");
        let k = reader::lookup_named(name).map_err(|p| crate::error::Problem { at: at.clone(), ..p })?;
        r.integrator = Val::new(k, at);
    }
    Ok(())
}
