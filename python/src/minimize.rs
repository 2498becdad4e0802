//! `minimize`: a run of a Python function to its end, the interpreter
//! released while the engine works.

use hpsoga::Run;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::callback::Callback;
use crate::convert;
use crate::errors::{IntoPy, detached};
use crate::observer::PyObserver;
use crate::spec::Spec;

/// Minimises `fun` as `spec` (a JSON run description) says; the report as
/// a dictionary, with `stop_reason` `"interrupted"` after Ctrl-C.
#[pyfunction]
#[pyo3(signature = (fun, spec, vectorized, callback=None))]
pub fn minimize<'py>(
    py: Python<'py>,
    fun: Py<PyAny>,
    spec: &str,
    vectorized: bool,
    callback: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = Spec::from_json(spec)?;
    let bounds = spec.bounds()?;
    let engine = spec.engine()?;
    let name = engine.name().to_string();
    let mut run = Run::new(engine, &bounds, spec.options()?).py()?;
    let problem = Callback::new(bounds, fun, vectorized, spec.measure()?);
    let mut observer = PyObserver::new(callback.as_ref(), Some(&problem.failure));
    let outcome = detached(py, || run.minimize(&problem, &mut observer))?;
    let mut interrupted = observer.interrupted;
    if let Some(error) = observer.error.take() {
        return Err(error);
    }
    let raised = problem.failure.lock().ok().and_then(|mut f| f.take());
    if let Some(error) = raised {
        if !error.is_instance_of::<PyKeyboardInterrupt>(py) {
            return Err(error);
        }
        interrupted = true;
    }
    let report = outcome.py()?;
    let d = convert::report(py, &report, &name)?;
    if interrupted {
        d.set_item("stop_reason", "interrupted")?;
    }
    Ok(d)
}
