//! The run's observer on the Python side: it ends the run when the
//! objective function has raised, when Ctrl-C was pressed (the run stops
//! between iterations, its best point kept), or when the user's callback
//! asks it to (returns a true value) or raises.

use std::sync::Mutex;

use hpsoga::{Control, Observer, Progress};
use numpy::PyArray1;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Watches a run for Python.
pub struct PyObserver<'a> {
    callback: Option<&'a Py<PyAny>>,
    failure: Option<&'a Mutex<Option<PyErr>>>,
    /// Ctrl-C ended the run.
    pub interrupted: bool,
    /// The callback raised this.
    pub error: Option<PyErr>,
}

impl<'a> PyObserver<'a> {
    /// Calls `callback` (if any) after every iteration, and stops once
    /// `failure` (if any) holds an exception.
    pub fn new(callback: Option<&'a Py<PyAny>>, failure: Option<&'a Mutex<Option<PyErr>>>) -> Self {
        PyObserver {
            callback,
            failure,
            interrupted: false,
            error: None,
        }
    }

    fn stop_for(&mut self, py: Python<'_>, error: PyErr) -> Control {
        if error.is_instance_of::<PyKeyboardInterrupt>(py) {
            self.interrupted = true;
        } else {
            self.error.get_or_insert(error);
        }
        Control::Stop
    }

    fn watch(&mut self, py: Python<'_>, progress: &Progress<'_>) -> PyResult<bool> {
        let Some(callback) = self.callback else {
            return Ok(false);
        };
        let d = PyDict::new(py);
        d.set_item("iteration", progress.iteration)?;
        d.set_item("evaluations", progress.evaluations)?;
        d.set_item("f", progress.best.objective)?;
        d.set_item("violation", progress.best.violation)?;
        d.set_item("feasible", progress.best.is_feasible())?;
        d.set_item("x", PyArray1::from_slice(py, progress.best_point))?;
        callback.bind(py).call1((d,))?.is_truthy()
    }
}

impl Observer for PyObserver<'_> {
    fn observe(&mut self, progress: &Progress<'_>) -> Control {
        Python::attach(|py| {
            let raised = self
                .failure
                .is_some_and(|f| f.lock().map(|e| e.is_some()).unwrap_or(true));
            if raised {
                return Control::Stop;
            }
            if let Err(e) = py.check_signals() {
                return self.stop_for(py, e);
            }
            match self.watch(py, progress) {
                Ok(false) => Control::Continue,
                Ok(true) => Control::Stop,
                Err(e) => self.stop_for(py, e),
            }
        })
    }
}
