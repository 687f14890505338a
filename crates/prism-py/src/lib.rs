//! The native half of the Python package `prism` (`prism._prism`): a front
//! end of the library, as the CLI is one. Scenes load through prism-scene,
//! render through `prism::Session` and go to files through prism-io; there is
//! no render loop here. The Python half (`python/prism/`) adds `load_dict`
//! (dicts written as TOML), the progress bar and the notebook preview.

mod errors;
mod explain;
mod film;
mod images;
mod params;
mod render;
mod scene;

use pyo3::prelude::*;

#[pymodule]
fn _prism(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<film::Film>()?;
    m.add_class::<params::SceneParams>()?;
    m.add_function(wrap_pyfunction!(scene::load, m)?)?;
    m.add_function(wrap_pyfunction!(scene::loads, m)?)?;
    m.add_function(wrap_pyfunction!(film::merge_files, m)?)?;
    m.add_function(wrap_pyfunction!(images::write, m)?)?;
    m.add_function(wrap_pyfunction!(images::read, m)?)?;
    m.add_function(wrap_pyfunction!(images::compare, m)?)?;
    m.add_function(wrap_pyfunction!(images::png_bytes, m)?)?;
    m.add("TONEMAPS", images::tonemap_names())?;
    m.add(
        "INTEGRATORS",
        <prism::IntegratorKind as prism::Named>::ALL.iter().map(|k| prism::Named::name(*k)).collect::<Vec<_>>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
