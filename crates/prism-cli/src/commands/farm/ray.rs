//! `prism farm ray`: the Ray farm lives in the Python package (`prism.farm`);
//! this runs `${PRISM_PYTHON:-python3} -m prism.farm ray` with the same
//! arguments and exits with its status.

use crate::args::farm::RayArgs;
use crate::signals;
use anyhow::{Context, Result, bail};
use std::process::Command;

const NEEDS: &str = "prism farm ray needs the Python package and Ray: pip install ./crates/prism-py ray";

/// `prism farm ray`.
pub(super) fn run(a: &RayArgs) -> Result<()> {
    let python = std::env::var("PRISM_PYTHON").ok().filter(|p| !p.is_empty()).unwrap_or_else(|| "python3".into());
    // Ask first, so that a missing module gets the one line that says what to install
    // (and a failure of the farm itself keeps Python's own message).
    let probe = Command::new(&python)
        .args(["-c", "import importlib.util, sys; sys.exit(0 if importlib.util.find_spec('prism.farm') else 1)"])
        .output();
    match probe {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            bail!("{NEEDS} (no '{python}' found; PRISM_PYTHON names another)")
        }
        Err(e) => return Err(e).with_context(|| format!("cannot run '{python}'")),
        Ok(o) if !o.status.success() => bail!("{NEEDS} ('{python}' has no module prism.farm)"),
        Ok(_) => {}
    }
    // Ctrl-C reaches Python too (the same process group); prism waits for it to stop.
    signals::catch();
    let status = Command::new(&python)
        .args(["-m", "prism.farm", "ray"])
        .args(a.to_argv())
        .status()
        .with_context(|| format!("cannot run '{python}'"))?;
    use std::os::unix::process::ExitStatusExt;
    let code = status.code().unwrap_or_else(|| 128 + status.signal().unwrap_or(1));
    std::process::exit(code)
}
