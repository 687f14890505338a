//! Images between Rust and NumPy, and `write`, `read`, `compare`.
//!
//! A rendered image goes to Python as the `Vec<f32>` the film's pixels are
//! made into ([`prism::Film::rgb`]): NumPy takes ownership of it, nothing is
//! copied. (`prism::Image` holds `Vec3A`s, 16 bytes each with padding, which
//! no safe cast turns into a float array.)

use crate::errors;
use numpy::{PyArray1, PyArray3, PyArrayMethods};
use prism::{Image, Named, ToneMap};
use prism_io::image_file;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;

/// A film's image as a float32 `(height, width, 3)` array that owns its pixels.
pub fn film_array<'py>(py: Python<'py>, film: &prism::Film) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let rgb = py.detach(|| errors::guard(|| Ok(film.rgb())))?;
    rgb_array(py, rgb, film.width, film.height)
}

/// `width × height × 3` floats as a `(height, width, 3)` array, uncopied.
fn rgb_array(py: Python<'_>, rgb: Vec<f32>, width: u32, height: u32) -> PyResult<Bound<'_, PyArray3<f32>>> {
    // A contiguous array reshaped is a view of the same buffer.
    PyArray1::from_vec(py, rgb).reshape([height as usize, width as usize, 3])
}

/// An image read from a file as an array (one copy, from `Color`s).
pub fn image_array(py: Python<'_>, image: Image) -> PyResult<Bound<'_, PyArray3<f32>>> {
    let rgb = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    rgb_array(py, rgb, image.width, image.height)
}

/// An `(H, W, 3)` array of floats (any float dtype, any strides) as an
/// image; errors name the argument `what`.
pub fn from_array(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Image> {
    let py = value.py();
    let np = py.import("numpy")?;
    if !value.is_instance(&np.getattr("ndarray")?)? {
        return Err(PyTypeError::new_err(format!(
            "`{what}` must be a numpy.ndarray of shape (height, width, 3), got {}",
            value.get_type().name()?
        )));
    }
    let kind: String = value.getattr("dtype")?.getattr("kind")?.extract()?;
    if kind != "f" {
        let dtype = value.getattr("dtype")?.str()?.to_string();
        return Err(PyTypeError::new_err(format!(
            "`{what}` must be an array of floats (float32 preferred), got dtype {dtype}"
        )));
    }
    let shape: Vec<usize> = value.getattr("shape")?.extract()?;
    if shape.len() != 3 || shape[2] != 3 || shape[0] == 0 || shape[1] == 0 {
        return Err(PyValueError::new_err(format!(
            "`{what}` must have shape (height, width, 3) with height, width >= 1, got {shape:?}"
        )));
    }
    let (h, w) = (shape[0], shape[1]);
    if h > prism::settings::MAX_IMAGE_SIDE as usize || w > prism::settings::MAX_IMAGE_SIDE as usize {
        return Err(PyValueError::new_err(format!(
            "`{what}` is {w}x{h}: images are at most {} pixels on a side",
            prism::settings::MAX_IMAGE_SIDE
        )));
    }
    // One C-ordered float32 copy (none when it already is one).
    let c = np.call_method1("ascontiguousarray", (value, "float32"))?;
    let arr = c.cast::<PyArray3<f32>>()?.readonly();
    let flat = arr.as_slice().map_err(|e| PyValueError::new_err(format!("`{what}`: {e}")))?;
    let pixels = flat.chunks_exact(3).map(|p| prism::Color::new(p[0], p[1], p[2])).collect();
    Ok(Image { width: w as u32, height: h as u32, pixels })
}

/// A tone curve by name.
pub fn tonemap(name: &str) -> PyResult<ToneMap> {
    name.parse::<ToneMap>().map_err(|e| PyValueError::new_err(format!("`tonemap`: {e}")))
}

/// Writes an image file, by the extension of `path`.
///
/// `.exr` and `.pfm` store the linear float32 values exactly; `.png` and
/// `.ppm` store 8-bit sRGB after `exposure` (stops) and `tonemap`
/// (``"clamp"``, ``"reinhard"`` or ``"filmic"``). The file is written to a
/// temporary name and renamed, as `prism render` writes it, so these bytes
/// are the CLI's for the same image.
#[pyfunction]
#[pyo3(signature = (image, path, *, tonemap = "clamp", exposure = 0.0))]
pub fn write(py: Python<'_>, image: &Bound<'_, PyAny>, path: PathBuf, tonemap: &str, exposure: f32) -> PyResult<()> {
    let map = self::tonemap(tonemap)?;
    let image = from_array(image, "image")?;
    py.detach(|| {
        errors::guard(|| image_file::write_image_mapped(&path, &image, map, exposure).map_err(|e| errors::io(&e)))
    })
}

/// Reads an image file as a float32 array (height, width, 3) of linear RGB:
/// `.exr` and `.pfm` as stored, `.png` and `.ppm` decoded from sRGB.
#[pyfunction]
pub fn read(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyArray3<f32>>> {
    let image = py.detach(|| errors::guard(|| image_file::read_image(&path).map_err(|e| errors::io(&e))))?;
    image_array(py, image)
}

/// An image argument of `compare`: an array, or the path of an image file.
fn image_arg(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Image> {
    if let Ok(path) = value.extract::<PathBuf>() {
        let py = value.py();
        return py.detach(|| errors::guard(|| image_file::read_image(&path).map_err(|e| errors::io(&e))));
    }
    from_array(value, what)
}

/// The metrics of `prism compare` of `test` against the reference
/// `reference` (each an array or an image file's path), as a dict:
/// ``rmse``, ``relmse``, ``relmse_pbrt``, ``mae``, ``mean_reference``,
/// ``mean_test`` (per channel), ``flip`` (mean LDR-FLIP) and, with
/// ``hdr=True``, ``hdr_flip`` (else None).
#[pyfunction]
#[pyo3(signature = (reference, test, *, hdr = false))]
pub fn compare<'py>(
    py: Python<'py>,
    reference: &Bound<'py, PyAny>,
    test: &Bound<'py, PyAny>,
    hdr: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (a, b) = (image_arg(reference, "reference")?, image_arg(test, "test")?);
    if (a.width, a.height) != (b.width, b.height) {
        return Err(errors::ImageError::new_err(format!(
            "cannot compare images of different sizes: the reference is {}x{} but the test image {}x{}",
            a.width, a.height, b.width, b.height
        )));
    }
    let (m, hdr_flip) = py.detach(|| {
        errors::guard(|| {
            let (m, _) = prism_io::compare::compare(&a, &b);
            let hdr_flip = hdr.then(|| {
                let (map, _) = prism_io::compare::hdr_flip_of(&a, &b);
                map.iter().map(|&v| f64::from(v)).sum::<f64>() / map.len().max(1) as f64
            });
            Ok((m, hdr_flip))
        })
    })?;
    let d = PyDict::new(py);
    d.set_item("rmse", m.rmse)?;
    d.set_item("relmse", m.relmse)?;
    d.set_item("relmse_pbrt", m.relmse_pbrt)?;
    d.set_item("mae", m.mae)?;
    d.set_item("mean_reference", m.mean_reference.to_vec())?;
    d.set_item("mean_test", m.mean_test.to_vec())?;
    d.set_item("flip", m.flip)?;
    d.set_item("hdr_flip", hdr_flip)?;
    Ok(d)
}

/// The 8-bit sRGB PNG file bytes of an image (for `_repr_png_`).
#[pyfunction]
#[pyo3(signature = (image, *, tonemap = "clamp", exposure = 0.0))]
pub fn png_bytes<'py>(
    py: Python<'py>,
    image: &Bound<'py, PyAny>,
    tonemap: &str,
    exposure: f32,
) -> PyResult<Bound<'py, PyBytes>> {
    let map = self::tonemap(tonemap)?;
    let image = from_array(image, "image")?;
    let mut out = std::io::Cursor::new(Vec::new());
    image_file::encode_mapped(image_file::Format::Png, &image, map, exposure, &mut out)
        .map_err(errors::ImageError::new_err)?;
    Ok(PyBytes::new(py, out.get_ref()))
}

/// The names of the tone curves.
pub fn tonemap_names() -> Vec<&'static str> {
    ToneMap::ALL.iter().map(|t| t.name()).collect()
}
