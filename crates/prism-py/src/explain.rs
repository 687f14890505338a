//! `Scene.explain`: the ray tree of one pixel (`prism explain`'s), as plain
//! Python values: nested dicts, lists, tuples and floats.

use crate::errors;
use crate::scene::Scene;
use prism::integrator::{RayKind, RayNode, Stop, explain};
use prism::math::{Color, Vec3};
use prism::{Named, Sampling, Settings};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn v3(v: Vec3) -> (f32, f32, f32) {
    (v.x, v.y, v.z)
}

fn c3(c: Color) -> (f32, f32, f32) {
    (c.x, c.y, c.z)
}

fn kind(k: RayKind) -> &'static str {
    match k {
        RayKind::Primary => "primary",
        RayKind::Reflected => "reflected",
        RayKind::Refracted => "refracted",
    }
}

fn stop(s: Stop) -> &'static str {
    match s {
        Stop::LeftScene => "left_scene",
        Stop::Diffuse => "diffuse",
        Stop::Threshold => "threshold",
        Stop::MaxDepth => "max_depth",
        Stop::Recursed => "recursed",
    }
}

/// One ray of the tree, its shadow rays and children, as a dict.
fn node<'py>(py: Python<'py>, n: &RayNode) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", kind(n.kind))?;
    d.set_item("depth", n.depth)?;
    d.set_item("weight", c3(n.weight))?;
    d.set_item("origin", v3(n.ray.origin))?;
    d.set_item("direction", v3(n.ray.dir))?;
    match &n.hit {
        Some(h) => {
            let hit = PyDict::new(py);
            hit.set_item("object", h.object)?;
            hit.set_item("name", &h.name)?;
            hit.set_item("material", h.material)?;
            hit.set_item("t", h.t)?;
            hit.set_item("point", v3(h.point))?;
            hit.set_item("normal", v3(h.normal))?;
            hit.set_item("inside", h.inside)?;
            d.set_item("hit", hit)?;
        }
        None => d.set_item("hit", py.None())?,
    }
    d.set_item("local", c3(n.local))?;
    let shadows = PyList::empty(py);
    for s in &n.shadows {
        let r = PyDict::new(py);
        r.set_item("light", s.light)?;
        r.set_item("origin", v3(s.ray.origin))?;
        r.set_item("direction", v3(s.ray.dir))?;
        r.set_item("distance", s.dist)?;
        r.set_item("cos", s.cos)?;
        r.set_item("visible", s.visible)?;
        r.set_item("contribution", c3(s.contribution))?;
        shadows.append(r)?;
    }
    d.set_item("shadows", shadows)?;
    let children = PyList::empty(py);
    for c in &n.children {
        children.append(node(py, c)?)?;
    }
    d.set_item("children", children)?;
    d.set_item("radiance", c3(n.radiance))?;
    d.set_item("stop", stop(n.stop))?;
    d.set_item("why", n.stop.describe())?;
    Ok(d)
}

/// The explanation of pixel `(x, y)` of `scene`: the ray through its centre
/// (or its sample `sample`), traced as the recursive tracer traces it.
pub fn pixel<'py>(py: Python<'py>, scene: &Scene, x: u32, y: u32, sample: Option<u32>) -> PyResult<Bound<'py, PyDict>> {
    scene.apply_pending(py)?;
    let loaded = scene.read(py);
    let s = &loaded.settings;
    if x >= s.width || y >= s.height {
        return Err(PyValueError::new_err(format!(
            "`pixel`: {x},{y} is outside the {}x{} image (x must be 0..={}, y 0..={})",
            s.width,
            s.height,
            s.width - 1,
            s.height - 1
        )));
    }
    let ray = match sample {
        None => scene_ray_centre(&loaded.scene, s, x, y),
        Some(n) if n < s.spp => Sampling::new(s).camera_ray(loaded.scene.camera(), x, y, n),
        Some(n) => {
            return Err(PyValueError::new_err(format!(
                "`sample`: {n} does not exist: the scene takes {} samples per pixel (0..={})",
                s.spp,
                s.spp - 1
            )));
        }
    };
    let tree = py.detach(|| explain(&loaded.scene, s, &ray));
    let whole = Settings { crop: None, samples: None, ..s.clone() };
    let (mean, samples) = py.detach(|| prism::render_pixel(&loaded.scene, &whole, x, y)).map_err(errors::render)?;
    let d = PyDict::new(py);
    d.set_item("pixel", (x, y))?;
    d.set_item("sample", sample)?;
    d.set_item("integrator", s.integrator.name())?;
    d.set_item("tree", node(py, &tree)?)?;
    d.set_item("rays", tree.traced())?;
    d.set_item("value", c3(mean))?;
    d.set_item("samples", samples)?;
    Ok(d)
}

fn scene_ray_centre(scene: &prism::Scene, s: &Settings, x: u32, y: u32) -> prism::math::Ray {
    scene.camera().ray(x as f32 + 0.5, y as f32 + 0.5, s.width, s.height)
}
