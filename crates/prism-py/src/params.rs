//! `Scene.params`: a loaded scene's parameters by name, as a mapping (Mitsuba
//! 3's `mi.traverse`), over `prism_scene::Params`. Setting one checks it at
//! once (the build's own checks) and stages it; `update()`, or the next
//! render, applies what is staged to the built scene, whose meshes and their
//! BVHs are kept.

use crate::scene::Scene;
use prism::Vec3;
use prism_scene::{ParamErrorKind, ParamKind, ParamValue};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A refused parameter as the Python exception its kind calls for.
pub fn error(e: prism_scene::ParamError) -> PyErr {
    let msg = e.to_string();
    match e.kind {
        ParamErrorKind::Unknown => PyKeyError::new_err(msg),
        ParamErrorKind::WrongType => PyTypeError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

/// A kind's name in Python: ``"float"``, ``"color"``, ``"vector"``, ``"matrix"``.
fn kind_name(k: ParamKind) -> &'static str {
    match k {
        ParamKind::Float => "float",
        ParamKind::Color => "color",
        ParamKind::Vector => "vector",
        _ => "matrix",
    }
}

/// A value as Python holds it: a float, a tuple of 3 floats, or a tuple of
/// 4 rows of 4 floats.
fn to_py<'py>(py: Python<'py>, v: ParamValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        ParamValue::Float(x) => x.into_pyobject(py)?.into_any(),
        ParamValue::Vec3(c) => PyTuple::new(py, c.to_array())?.into_any(),
        ParamValue::Matrix(rows) => PyTuple::new(py, rows.iter().map(|r| PyTuple::new(py, r).unwrap()))?.into_any(),
    })
}

/// A Python value for a parameter of kind `kind`: a number; 3 numbers (or
/// one, a grey, for a colour); 4 rows of 4 numbers (a nested sequence or a
/// NumPy array).
fn from_py(name: &str, kind: ParamKind, v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    let wrong = || PyTypeError::new_err(format!("parameter `{name}`: expected {}", kind.expected()));
    match kind {
        ParamKind::Float => v.extract::<f32>().map(ParamValue::Float).map_err(|_| wrong()),
        ParamKind::Color | ParamKind::Vector => {
            if kind == ParamKind::Color
                && let Ok(x) = v.extract::<f32>()
            {
                return Ok(ParamValue::Vec3(Vec3::splat(x)));
            }
            let xs: Vec<f32> = v.extract().map_err(|_| wrong())?;
            let a: [f32; 3] = xs.try_into().map_err(|_| wrong())?;
            Ok(ParamValue::Vec3(Vec3::from_array(a)))
        }
        _ => {
            let rows: Vec<Vec<f32>> = v.extract().map_err(|_| wrong())?;
            let mut m = [[0.0f32; 4]; 4];
            if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
                return Err(wrong());
            }
            for (dst, src) in m.iter_mut().zip(&rows) {
                dst.copy_from_slice(src);
            }
            Ok(ParamValue::Matrix(m))
        }
    }
}

/// The editable parameters of a ``Scene``, by name (``camera.eye``,
/// ``materials.red.color``, ``lights.0.intensity``,
/// ``objects.dragon.transform``, ``render.background``; docs/params.md
/// lists them). A mapping: ``params[name]`` reads a value (a float, a tuple
/// of 3, or a 4x4 tuple of rows), ``params[name] = value`` checks it as the
/// scene file's value would be checked (``KeyError`` for an unknown name,
/// ``TypeError`` for a value of the wrong kind, ``ValueError`` for one out of
/// range) and stages it; ``update()`` applies what is staged, and so does the
/// next render. Meshes and their BVHs are never built again.
#[pyclass(module = "prism", frozen)]
pub struct SceneParams {
    pub scene: Py<Scene>,
}

#[pymethods]
impl SceneParams {
    /// Every parameter's name, in a fixed order.
    fn keys(&self, py: Python<'_>) -> Vec<String> {
        self.scene.get().read(py).params.list().into_iter().map(|p| p.name).collect()
    }

    /// ``(name, value)`` for every parameter.
    fn items<'py>(&self, py: Python<'py>) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
        let list = self.scene.get().read(py).params.list();
        list.into_iter().map(|p| Ok((p.name, to_py(py, p.value)?))).collect()
    }

    /// What parameter ``name`` holds: ``"float"``, ``"color"``,
    /// ``"vector"`` or ``"matrix"``.
    fn kind(&self, py: Python<'_>, name: &str) -> PyResult<&'static str> {
        let p = self.scene.get().read(py).params.get(name).map_err(error)?;
        Ok(kind_name(p.kind))
    }

    /// Whether values are staged that no render has used yet.
    #[getter]
    fn pending(&self, py: Python<'_>) -> bool {
        self.scene.get().read(py).params.is_pending()
    }

    /// Applies the staged values to the built scene (the next render would).
    fn update(&self, py: Python<'_>) -> PyResult<()> {
        self.scene.get().apply_pending(py)
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let p = self.scene.get().read(py).params.get(name).map_err(error)?;
        to_py(py, p.value)
    }

    fn __setitem__(&self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let scene = self.scene.get();
        let kind = scene.read(py).params.get(name).map_err(error)?.kind;
        let v = from_py(name, kind, value)?;
        scene.set_param(py, name, v)
    }

    fn __contains__(&self, py: Python<'_>, name: &str) -> bool {
        self.scene.get().read(py).params.get(name).is_ok()
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.scene.get().read(py).params.list().len()
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let keys = pyo3::types::PyList::new(py, self.keys(py))?;
        keys.try_iter().map(|i| i.into_any())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self.__len__(py);
        format!("<prism.SceneParams: {n} parameters{}>", if self.pending(py) { ", some staged" } else { "" })
    }
}
