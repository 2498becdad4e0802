//! The native module of the `hpsoga` Python package. The Python side
//! (`hpsoga/`) turns arguments into a run description and results into
//! Python objects; this side runs the crate, with the interpreter released
//! while it works and taken back only to call a Python function.

mod callback;
mod convert;
mod engines;
mod errors;
mod formation;
mod minimize;
mod observer;
mod run;
mod spec;

use pyo3::prelude::*;

/// Every setting of the engine `name` for `dimension` variables with the
/// overrides `settings` (JSON) applied, checked, as JSON; a `ValueError`
/// naming the bad setting.
#[pyfunction]
fn engine_settings(name: &str, settings: &str, dimension: usize) -> PyResult<String> {
    errors::guard(|| {
        let overrides: serde_json::Value =
            serde_json::from_str(settings).map_err(|e| errors::value_error(e.to_string()))?;
        let value = engines::settings(name, &overrides, dimension)?;
        Ok(value.to_string())
    })
}

/// How many points the engine `name` with the overrides `settings` (JSON)
/// holds for `dimension` variables.
#[pyfunction]
fn engine_population(name: &str, settings: &str, dimension: usize) -> PyResult<usize> {
    errors::guard(|| {
        let overrides: serde_json::Value =
            serde_json::from_str(settings).map_err(|e| errors::value_error(e.to_string()))?;
        let engine = engines::build(name, &overrides, dimension)?;
        Ok(hpsoga::Engine::population_size(&engine))
    })
}

/// Panics inside the module's guard, for the tests of that guard: the
/// panic must reach Python as `RuntimeError`.
#[pyfunction]
fn _panic(message: &str) -> PyResult<()> {
    errors::guard(|| panic!("{message}"))
}

/// The engines' names.
#[pyfunction]
fn engine_names() -> Vec<&'static str> {
    engines::ENGINES.iter().map(|(name, _)| *name).collect()
}

#[pymodule]
fn _hpsoga(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(engine_settings, m)?)?;
    m.add_function(wrap_pyfunction!(engine_names, m)?)?;
    m.add_function(wrap_pyfunction!(engine_population, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    m.add_function(wrap_pyfunction!(minimize::minimize, m)?)?;
    m.add_class::<run::NativeRun>()?;
    m.add_class::<formation::Scenario>()?;
    m.add_class::<formation::FormationProblem>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
