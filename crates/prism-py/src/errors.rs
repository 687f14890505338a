//! The exceptions `prism` raises, and the one place each library error
//! becomes one. Nothing panics across the boundary: [`guard`] turns a panic
//! (a broken invariant, never bad input) into a `PrismError`.

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::{PyErr, create_exception};
use std::panic::{AssertUnwindSafe, catch_unwind};

create_exception!(prism, PrismError, PyException, "The base of every error Prism raises.");
create_exception!(
    prism,
    SceneError,
    PrismError,
    "A scene that cannot be loaded. The message names the file, line and column (as `prism render` prints it); \
     the attributes `file`, `line`, `column` and `hint` hold them (`line`, `column`, `hint` may be None)."
);
create_exception!(
    prism,
    RenderError,
    PrismError,
    "A render that cannot run: a setting out of its range (spp=0, a crop outside the image, a sample range \
     past spp), an unknown integrator, or a film that does not fit the render."
);
create_exception!(
    prism,
    ImageError,
    PrismError,
    "An image file that cannot be written or read, or images that cannot be compared."
);
create_exception!(
    prism,
    CheckpointError,
    PrismError,
    "A film checkpoint (`Film.save`, `prism render`'s OUT.ckpt) that cannot be written, read or used."
);
create_exception!(
    prism,
    MergeError,
    PrismError,
    "Films that cannot be merged: of other scenes or settings, overlapping, or leaving gaps."
);

/// A scene error, with its position as attributes.
pub fn scene(py: Python<'_>, e: &prism_scene::Error) -> PyErr {
    let err = SceneError::new_err(e.to_string().trim_end().to_string());
    let v = err.value(py);
    // Setting attributes on a fresh exception object cannot fail but for
    // memory; the message alone is then still right.
    let _ = v.setattr("file", e.file());
    let _ = v.setattr("line", e.line());
    let _ = v.setattr("column", e.column());
    let _ = v.setattr("hint", e.hint());
    err
}

/// A prism-io error: checkpoint troubles as `CheckpointError`, the rest as `ImageError`.
pub fn io(e: &prism_io::Error) -> PyErr {
    match e {
        prism_io::Error::ReadCheckpoint { .. } | prism_io::Error::Checkpoint { .. } => {
            CheckpointError::new_err(e.to_string())
        }
        _ => ImageError::new_err(e.to_string()),
    }
}

/// A render error.
pub fn render(e: impl std::fmt::Display) -> PyErr {
    RenderError::new_err(e.to_string())
}

/// Runs `f`, turning a panic into a `PrismError` instead of letting it
/// unwind into the interpreter.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(panicked(p)))
}

/// The `PrismError` of a caught panic.
pub fn panicked(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let why = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown cause".into());
    PrismError::new_err(format!("internal error (a bug in Prism, please report it): {why}"))
}

/// Registers the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PrismError", py.get_type::<PrismError>())?;
    m.add("SceneError", py.get_type::<SceneError>())?;
    m.add("RenderError", py.get_type::<RenderError>())?;
    m.add("ImageError", py.get_type::<ImageError>())?;
    m.add("CheckpointError", py.get_type::<CheckpointError>())?;
    m.add("MergeError", py.get_type::<MergeError>())?;
    Ok(())
}
