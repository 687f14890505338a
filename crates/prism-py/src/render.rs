//! One render: a `prism::Session` run with the GIL released, its observer
//! polling Python's signals and calling the progress callback between passes.

use crate::errors;
use prism::{Film, Flow, Observer, PassReport, Passes, Scene, Session, Settings, Threads};
use pyo3::prelude::*;
use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::OnceLock;
use std::time::Duration;

/// The arguments of `Scene.render` that change settings.
pub struct RenderArgs {
    pub spp: Option<u32>,
    pub seed: Option<u64>,
    pub integrator: Option<String>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub max_depth: Option<u32>,
    pub crop: Option<(u32, u32, u32, u32)>,
    pub samples: Option<Range<u32>>,
}

/// About this long a pass: how soon Ctrl-C stops a render and how often the
/// progress callback hears of it. Passes do not change the image's bits.
const PASS_TIME: Duration = Duration::from_millis(500);

/// The render threads, one pool for the program (every core), shared by
/// renders from any Python thread.
fn threads() -> PyResult<Threads> {
    static POOL: OnceLock<Result<Threads, String>> = OnceLock::new();
    POOL.get_or_init(|| Threads::new(0).map_err(|e| e.to_string())).clone().map_err(errors::render)
}

/// Between passes: a signal handler that raised (Ctrl-C's
/// KeyboardInterrupt) or a progress callback that raised stops the render,
/// and its exception is raised once the session returns.
struct PyObserver {
    progress: Option<Py<PyAny>>,
    /// Called with the film's image so far after every pass (`preview=`).
    preview: Option<Py<PyAny>>,
    error: Option<PyErr>,
}

impl Observer for PyObserver {
    fn pass(&mut self, r: &PassReport) -> Flow {
        Python::attach(|py| {
            // Runs the handlers on the main thread only (Python's rule);
            // elsewhere it returns Ok.
            if let Err(e) = py.check_signals() {
                self.error = Some(e);
                return Flow::Stop;
            }
            if let Some(cb) = &self.progress
                && let Err(e) = cb.call1(py, (r.done, r.total))
            {
                self.error = Some(e);
                return Flow::Stop;
            }
            if let Some(cb) = &self.preview
                && let Err(e) = crate::images::film_array(py, r.film).and_then(|a| cb.call1(py, (a,)))
            {
                self.error = Some(e);
                return Flow::Stop;
            }
            Flow::Continue
        })
    }
}

/// The progress callback of a `progress=` argument: None, a callable, or
/// True/False (a bar from `prism._progress`).
fn callback(py: Python<'_>, progress: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Py<PyAny>>> {
    let Some(p) = progress else { return Ok(None) };
    if p.is_none() {
        return Ok(None);
    }
    if let Ok(b) = p.cast::<pyo3::types::PyBool>() {
        return Ok(if b.is_true() { Some(py.import("prism._progress")?.call_method0("bar")?.unbind()) } else { None });
    }
    if !p.is_callable() {
        return Err(pyo3::exceptions::PyTypeError::new_err(
            "`progress` must be True, False, None or a callable progress(done, total)",
        ));
    }
    Ok(Some(p.clone().unbind()))
}

/// Renders `settings`' samples of `scene` into a film; `preview`, when
/// given, hears of the image after every pass.
pub fn run(
    py: Python<'_>,
    scene: &Scene,
    settings: Settings,
    progress: Option<&Bound<'_, PyAny>>,
    preview: Option<&Bound<'_, PyAny>>,
) -> PyResult<Film> {
    let progress = callback(py, progress)?;
    let preview = match preview.filter(|p| !p.is_none()) {
        Some(p) if !p.is_callable() => {
            return Err(pyo3::exceptions::PyTypeError::new_err("`preview` must be None or a callable preview(image)"));
        }
        p => p.map(|p| p.clone().unbind()),
    };
    let threads = threads()?;
    let total = settings.samples().len() as u32;
    let mut session = Session::new(scene, settings, &threads).map_err(errors::render)?.passes(Passes::Timed(PASS_TIME));
    if let Some(cb) = &progress {
        cb.call1(py, (0u32, total))?;
    }
    let mut observer = PyObserver { progress, preview, error: None };
    let result = py.detach(|| catch_unwind(AssertUnwindSafe(|| session.run(&mut observer))));
    if let Some(cb) = &observer.progress
        && let Ok(close) = cb.getattr(py, "close")
    {
        close.call0(py)?;
    }
    let outcome = result.map_err(errors::panicked)?.map_err(errors::render)?;
    if let Some(e) = observer.error {
        return Err(e);
    }
    debug_assert_eq!(outcome.finish, prism::Finish::Complete);
    Ok(session.into_film())
}
