//! `prism.load`, `prism.loads` and the `Scene` class: a scene loaded through
//! prism-scene (every format it reads), built once, rendered many times.

use crate::errors;
use crate::film::Film;
use crate::render::{self, RenderArgs};
use numpy::PyArray3;
use prism::{IntegratorKind, Settings};
use prism_scene::{Format, Loaded, Overrides, ParamValue};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::{Mutex, RwLock, RwLockReadGuard, RwLockWriteGuard};

/// Where a scene came from, to load it again at another image size.
#[derive(Clone, Debug)]
pub enum Source {
    /// A scene file (absolute, so a checkpoint can name it after a `chdir`).
    File(PathBuf),
    /// Scene text (`loads`, `load_dict`): its name in messages and its folder.
    Text { text: String, name: String, base: PathBuf },
}

impl Source {
    fn load(&self, o: &Overrides) -> Result<Loaded, prism_scene::Error> {
        match self {
            Source::File(p) => prism_scene::load_file(p, o),
            Source::Text { text, name, base } => prism_scene::load_str(text, name, base, o),
        }
    }

    /// The path a checkpoint records for the scene.
    pub fn path(&self) -> PathBuf {
        match self {
            Source::File(p) => p.clone(),
            Source::Text { name, .. } => PathBuf::from(name),
        }
    }
}

/// A loaded scene: its geometry, BVHs, lights and materials, built once,
/// and the render settings its file gives (with the overrides it was loaded
/// with). ``render`` and ``render_film`` render it with those settings or
/// others; made by ``prism.load``, ``prism.loads`` or ``prism.load_dict``.
/// ``params`` edits its camera, materials, lights and object transforms
/// without building its meshes again.
#[pyclass(module = "prism", frozen)]
pub struct Scene {
    /// Read by renders (the GIL released), written by parameter edits.
    loaded: RwLock<Loaded>,
    pub source: Source,
    pub overrides: Overrides,
    /// The parameters set so far, to set again on a scene loaded anew (at
    /// another image size).
    edits: Mutex<Vec<(String, ParamValue)>>,
}

/// The keyword arguments of `load` as `Overrides`; the same names as the
/// `prism render` flags (`max_depth` for `--max-depth`).
fn overrides(kw: Option<&Bound<'_, PyDict>>) -> PyResult<Overrides> {
    let mut o = Overrides::default();
    let Some(kw) = kw else { return Ok(o) };
    for (k, v) in kw.iter() {
        let key: String = k.extract()?;
        let bad = |e: PyErr| PyTypeError::new_err(format!("`{key}`: {e}"));
        match key.as_str() {
            "width" => o.width = Some(v.extract().map_err(bad)?),
            "height" => o.height = Some(v.extract().map_err(bad)?),
            "spp" => o.spp = Some(v.extract().map_err(bad)?),
            "max_depth" => o.max_depth = Some(v.extract().map_err(bad)?),
            "integrator" => o.integrator = Some(v.extract().map_err(bad)?),
            "seed" => o.seed = Some(v.extract().map_err(bad)?),
            "camera" => o.camera = Some(v.extract().map_err(bad)?),
            "lenient" => o.lenient = v.extract().map_err(bad)?,
            "strict" => o.strict = v.extract().map_err(bad)?,
            "format" => {
                let name: String = v.extract().map_err(bad)?;
                o.format = Some(name.parse::<Format>().map_err(|e| PyValueError::new_err(format!("`format`: {e}")))?);
            }
            "defines" => {
                let d = v.cast::<PyDict>().map_err(|_| {
                    PyTypeError::new_err("`defines` must be a dict of Mitsuba <default> names to values")
                })?;
                for (name, value) in d.iter() {
                    // Mitsuba spells booleans in lower case; anything else as `str` writes it.
                    let text = match value.cast::<pyo3::types::PyBool>() {
                        Ok(b) => b.is_true().to_string(),
                        Err(_) => value.str()?.to_string(),
                    };
                    o.defines.push((name.extract()?, text));
                }
            }
            _ => {
                return Err(PyTypeError::new_err(format!(
                    "unexpected keyword argument `{key}` (the overrides are width, height, spp, max_depth, \
                     integrator, seed, format, defines, lenient, strict and camera)"
                )));
            }
        }
    }
    Ok(o)
}

fn load_source(py: Python<'_>, source: Source, o: Overrides) -> PyResult<Scene> {
    let r = py.detach(|| errors::guard(|| Ok(source.load(&o))))?;
    let loaded = r.map_err(|e| errors::scene(py, &e))?;
    Ok(Scene::new(loaded, source, o))
}

/// Loads a scene file: Prism TOML (``.toml``), Mitsuba 3 XML (``.xml``),
/// pbrt-v4 (``.pbrt``, ``.pbrt.gz``), or a model file alone (``.gltf``,
/// ``.glb``, ``.obj``, ``.ply``), framed as ``prism render`` frames it.
///
/// Keyword arguments override the file's settings as ``prism render``'s
/// flags do: ``width``, ``height``, ``spp``, ``max_depth``, ``integrator``,
/// ``seed``, ``format`` (``"toml"``, ``"mitsuba"``, ``"pbrt"``), ``defines``
/// (a dict of Mitsuba ``<default>`` values, as ``-D``), ``lenient``,
/// ``strict`` and ``camera``. A bad file raises ``SceneError`` naming the
/// file, line and column.
#[pyfunction]
#[pyo3(signature = (path, **overrides))]
pub fn load(py: Python<'_>, path: PathBuf, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Scene> {
    let o = self::overrides(overrides)?;
    // Loaded by the path as given (messages name it so); kept absolute for checkpoints.
    let r = py.detach(|| errors::guard(|| Ok(prism_scene::load_file(&path, &o))))?;
    let loaded = r.map_err(|e| errors::scene(py, &e))?;
    let abs = std::path::absolute(&path).unwrap_or(path);
    Ok(Scene::new(loaded, Source::File(abs), o))
}

/// Loads a scene from text: Prism TOML unless ``format`` says otherwise.
/// ``name`` names it in error messages; paths in it are relative to
/// ``base_dir``. Other keyword arguments are ``load``'s overrides.
#[pyfunction]
#[pyo3(signature = (text, *, name = "<string>", base_dir = None, **overrides))]
pub fn loads(
    py: Python<'_>,
    text: String,
    name: &str,
    base_dir: Option<PathBuf>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<Scene> {
    let o = self::overrides(overrides)?;
    let base = std::path::absolute(base_dir.unwrap_or_else(|| PathBuf::from(".")))
        .map_err(|e| PyValueError::new_err(format!("`base_dir`: {e}")))?;
    load_source(py, Source::Text { text, name: name.to_owned(), base }, o)
}

/// A `range` or `(start, stop)` pair of sample indices.
fn sample_range(v: &Bound<'_, PyAny>) -> PyResult<std::ops::Range<u32>> {
    let bad = || PyTypeError::new_err("`samples` must be a range(start, stop) or a (start, stop) pair of ints");
    if let Ok((a, b)) = v.extract::<(u32, u32)>() {
        return Ok(a..b);
    }
    let (a, b, step): (u32, u32, i64) = (
        v.getattr("start").map_err(|_| bad())?.extract().map_err(|_| bad())?,
        v.getattr("stop").map_err(|_| bad())?.extract().map_err(|_| bad())?,
        v.getattr("step").map_err(|_| bad())?.extract().map_err(|_| bad())?,
    );
    if step != 1 {
        return Err(PyValueError::new_err("`samples` must be a range with step 1"));
    }
    Ok(a..b)
}

impl Scene {
    fn new(loaded: Loaded, source: Source, overrides: Overrides) -> Self {
        Self { loaded: RwLock::new(loaded), source, overrides, edits: Mutex::new(Vec::new()) }
    }

    /// The loaded scene, to read. Writers hold it only briefly and with the
    /// GIL (`write`), so taking it with the GIL held cannot deadlock.
    pub fn read(&self, _py: Python<'_>) -> RwLockReadGuard<'_, Loaded> {
        self.loaded.read().unwrap_or_else(|e| e.into_inner())
    }

    /// The loaded scene, to edit: waits, with the GIL released, for the
    /// renders reading it (whose observers take the GIL between passes).
    fn write(&self, py: Python<'_>) -> RwLockWriteGuard<'_, Loaded> {
        loop {
            match self.loaded.try_write() {
                Ok(g) => return g,
                Err(std::sync::TryLockError::Poisoned(e)) => return e.into_inner(),
                Err(std::sync::TryLockError::WouldBlock) => {
                    py.detach(|| std::thread::sleep(std::time::Duration::from_millis(1)))
                }
            }
        }
    }

    /// Sets (checks and stages) parameter `name`.
    pub fn set_param(&self, py: Python<'_>, name: &str, v: ParamValue) -> PyResult<()> {
        self.write(py).params.set(name, v).map_err(crate::params::error)?;
        self.edits.lock().unwrap_or_else(|e| e.into_inner()).push((name.to_owned(), v));
        Ok(())
    }

    /// Applies the staged parameters to the built scene.
    pub fn apply_pending(&self, py: Python<'_>) -> PyResult<()> {
        let mut l = self.write(py);
        if l.params.is_pending() {
            let Loaded { params, scene, .. } = &mut *l;
            params.apply(scene).map_err(crate::params::error)?;
        }
        Ok(())
    }

    /// Calls `f` with the scene a render with arguments `a` renders (the
    /// staged parameters applied; loaded anew at another image size), its
    /// settings and the overrides a checkpoint records.
    fn with_render<R>(
        &self,
        py: Python<'_>,
        a: &RenderArgs,
        f: impl FnOnce(&Loaded, Settings, Overrides) -> PyResult<R>,
    ) -> PyResult<R> {
        self.apply_pending(py)?;
        let (reloaded, settings, o) = self.prepare(py, a)?;
        let guard = self.read(py);
        f(reloaded.as_ref().unwrap_or(&*guard), settings, o)
    }

    /// The scene and settings of a render with these arguments, and the
    /// overrides a checkpoint records for it. A new image size loads the
    /// scene again: a camera whose field of view is given along another axis
    /// than the vertical (Mitsuba's default) depends on the aspect ratio.
    pub fn prepare(&self, py: Python<'_>, a: &RenderArgs) -> PyResult<(Option<Loaded>, Settings, Overrides)> {
        let mut o = self.overrides.clone();
        o.width = a.width.or(o.width);
        o.height = a.height.or(o.height);
        o.spp = a.spp.or(o.spp);
        o.max_depth = a.max_depth.or(o.max_depth);
        o.seed = a.seed.or(o.seed);
        o.integrator = a.integrator.clone().or(o.integrator);
        let guard = self.read(py);
        let s = &guard.settings;
        let resized = a.width.is_some_and(|w| w != s.width) || a.height.is_some_and(|h| h != s.height);
        let reloaded = if resized {
            let mut l =
                load_source(py, self.source.clone(), o.clone())?.loaded.into_inner().unwrap_or_else(|e| e.into_inner());
            // The edits made so far, made again on the scene loaded anew.
            let edits = self.edits.lock().unwrap_or_else(|e| e.into_inner()).clone();
            for (name, v) in edits {
                l.params.set(&name, v).map_err(crate::params::error)?;
            }
            let Loaded { params, scene, .. } = &mut l;
            params.apply(scene).map_err(crate::params::error)?;
            Some(l)
        } else {
            None
        };
        let base = reloaded.as_ref().map_or(s, |l| &l.settings);
        let integrator = match &a.integrator {
            Some(name) => name.parse::<IntegratorKind>().map_err(errors::render)?,
            None => base.integrator,
        };
        let settings = Settings {
            spp: a.spp.unwrap_or(base.spp),
            max_depth: a.max_depth.unwrap_or(base.max_depth),
            seed: a.seed.unwrap_or(base.seed),
            integrator,
            crop: a.crop.map(|(x0, y0, x1, y1)| prism::Crop { x0, y0, x1, y1 }),
            samples: a.samples.clone(),
            ..base.clone()
        };
        settings.check().map_err(errors::render)?;
        Ok((reloaded, settings, o))
    }
}

#[pymethods]
impl Scene {
    /// Renders the scene and returns the image: a float32 numpy array
    /// (height, width, 3) of linear radiance, handed over without a copy.
    ///
    /// Each argument replaces the scene's own setting for this render:
    /// ``spp``, ``seed``, ``integrator`` (``"path"``, ``"whitted"``,
    /// ``"raycast"``, ``"debug-normal"``, ...), ``max_depth``, ``width``,
    /// ``height`` (a new size loads the scene again), ``crop`` (x0, y0, x1,
    /// y1: only those pixels, the rest black) and ``samples`` (a range of
    /// sample indices, for a part to merge). ``progress`` is a callable
    /// ``progress(done, total)`` (samples per pixel) called between passes,
    /// or True for a progress bar (tqdm's when installed). ``preview`` is a
    /// callable ``preview(image)`` called after every pass with the image so
    /// far (``prism.notebook_preview()`` redraws it in a notebook cell).
    ///
    /// The GIL is released while rendering. Ctrl-C stops the render after
    /// the pass in progress and raises KeyboardInterrupt; an exception raised
    /// by ``progress`` stops it too and is raised. The image is bit for bit
    /// the one ``prism render`` writes for the same scene and settings.
    #[pyo3(signature = (*, spp=None, seed=None, integrator=None, width=None, height=None, max_depth=None, crop=None, samples=None, progress=None, preview=None))]
    #[allow(clippy::too_many_arguments)]
    fn render<'py>(
        &self,
        py: Python<'py>,
        spp: Option<u32>,
        seed: Option<u64>,
        integrator: Option<String>,
        width: Option<u32>,
        height: Option<u32>,
        max_depth: Option<u32>,
        crop: Option<(u32, u32, u32, u32)>,
        samples: Option<&Bound<'py, PyAny>>,
        progress: Option<&Bound<'py, PyAny>>,
        preview: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let samples = samples.map(sample_range).transpose()?;
        let a = RenderArgs { spp, seed, integrator, width, height, max_depth, crop, samples };
        self.with_render(py, &a, |scene, settings, _| {
            let film = render::run(py, &scene.scene, settings, progress, preview)?;
            crate::images::film_array(py, &film)
        })
    }

    /// Renders as ``render`` does (the same arguments) and returns the
    /// ``Film``: the exact sums of the samples, to merge with other parts
    /// (``Film.merge``), save as a checkpoint (``Film.save``) or make into
    /// the image (``Film.image()``), each the same bits as the CLI's.
    #[pyo3(signature = (*, spp=None, seed=None, integrator=None, width=None, height=None, max_depth=None, crop=None, samples=None, progress=None, preview=None))]
    #[allow(clippy::too_many_arguments)]
    fn render_film<'py>(
        &self,
        py: Python<'py>,
        spp: Option<u32>,
        seed: Option<u64>,
        integrator: Option<String>,
        width: Option<u32>,
        height: Option<u32>,
        max_depth: Option<u32>,
        crop: Option<(u32, u32, u32, u32)>,
        samples: Option<&Bound<'py, PyAny>>,
        progress: Option<&Bound<'py, PyAny>>,
        preview: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Film> {
        let samples = samples.map(sample_range).transpose()?;
        let a = RenderArgs { spp, seed, integrator, width, height, max_depth, crop, samples };
        self.with_render(py, &a, |scene, settings, o| {
            let target = settings.samples();
            let base = Settings { crop: None, samples: None, ..settings.clone() };
            let film = render::run(py, &scene.scene, settings, progress, preview)?;
            Ok(Film::rendered(film, &base, scene.files.clone(), o, target, self.source.path()))
        })
    }

    /// The image width the scene's settings give.
    #[getter]
    fn width(&self, py: Python<'_>) -> u32 {
        self.read(py).settings.width
    }

    /// The image height the scene's settings give.
    #[getter]
    fn height(&self, py: Python<'_>) -> u32 {
        self.read(py).settings.height
    }

    /// The samples per pixel the scene's settings give.
    #[getter]
    fn spp(&self, py: Python<'_>) -> u32 {
        self.read(py).settings.spp
    }

    /// Every render setting of the scene (the file's, with the overrides),
    /// as names (``max_depth``) and values in the spelling of checkpoints.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.read(py).settings.identity() {
            d.set_item(k.replace('-', "_"), v)?;
        }
        Ok(d)
    }

    /// What was skipped safely while loading (as ``prism render`` warns of it).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, &self.read(py).warnings)
    }

    /// Every file the scene read, the scene file first (for a file scene),
    /// relative to the scene's folder.
    #[getter]
    fn files(&self, py: Python<'_>) -> Vec<String> {
        self.read(py).files.iter().map(|f| f.path.to_string_lossy().into_owned()).collect()
    }

    /// What the scene holds (objects, triangles, lights, settings), as
    /// ``prism check`` prints it.
    #[getter]
    fn summary(&self, py: Python<'_>) -> String {
        self.read(py).summary.to_string()
    }

    /// The ray tree of pixel ``(x, y)``, as ``prism explain`` shows it: the
    /// ray through the pixel's centre (or its sample ``sample``) traced as
    /// the recursive (Whitted) tracer traces it, with each material's Whitted
    /// stand-in under the path tracer. A dict: ``tree`` (the primary ray:
    /// ``kind``, ``depth``, ``weight``, ``origin``, ``direction``, ``hit``
    /// (``object``, ``name``, ``material``, ``t``, ``point``, ``normal``,
    /// ``inside``, or None), ``local``, ``shadows`` (``light``, ``origin``,
    /// ``direction``, ``distance``, ``cos``, ``visible``, ``contribution``),
    /// ``children`` (rays alike), ``radiance``, ``stop`` and ``why``), ``rays``
    /// (how many were traced), and ``value``: the pixel as the scene's own
    /// integrator renders it (the mean of ``samples`` samples).
    #[pyo3(signature = (x, y, *, sample=None))]
    fn explain<'py>(&self, py: Python<'py>, x: u32, y: u32, sample: Option<u32>) -> PyResult<Bound<'py, PyDict>> {
        crate::explain::pixel(py, self, x, y, sample)
    }

    /// The scene's editable parameters by name (a ``SceneParams`` mapping;
    /// docs/params.md lists them): set values render at the next render,
    /// the meshes and their BVHs kept.
    #[getter]
    fn params(slf: &Bound<'_, Self>) -> crate::params::SceneParams {
        crate::params::SceneParams { scene: slf.clone().unbind() }
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let guard = self.read(py);
        let s = &guard.settings;
        let from = match &self.source {
            Source::File(p) => p.display().to_string(),
            Source::Text { name, .. } => name.clone(),
        };
        format!("<prism.Scene {from}: {}x{}, {} spp, {}>", s.width, s.height, s.spp, prism::Named::name(s.integrator))
    }
}
