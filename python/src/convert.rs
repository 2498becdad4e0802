//! Between numpy arrays and the crate's flat rows, with shapes checked and
//! named in the error, and a run's report as the dictionary the Python
//! side turns into a `Result`.

use hpsoga::{Report, StopReason};
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat};

use crate::errors::value_error;

/// A shape without its axes of length 1: `(5, 1)` and `(5,)` are one
/// shape, as numpy broadcasting would take them.
fn squeezed(shape: &[usize]) -> Vec<usize> {
    shape.iter().copied().filter(|&n| n != 1).collect()
}

/// `value` as floats in row-major order, if its shape is `expected` up to
/// axes of length 1 (`None` is an empty array); an error naming `what`,
/// the shape found and the one expected otherwise.
pub fn floats(value: &Bound<'_, PyAny>, expected: &[usize], what: &str) -> PyResult<Vec<f64>> {
    let empty = expected.iter().product::<usize>() == 0;
    if value.is_none() {
        return if empty {
            Ok(Vec::new())
        } else {
            Err(value_error(format!(
                "{what} is None; expected shape {expected:?}"
            )))
        };
    }
    // The common answers skip numpy's conversion: a float where one
    // value is expected (the objective of one point), and an array that
    // already holds float64.
    if expected.iter().product::<usize>() == 1
        && let Ok(v) = value.cast::<PyFloat>()
    {
        return Ok(vec![v.value()]);
    }
    let array = match value.cast::<PyArrayDyn<f64>>() {
        Ok(array) => array.clone(),
        Err(_) => {
            let numpy = value.py().import("numpy")?;
            numpy
                .call_method1("asarray", (value, numpy.getattr("float64")?))
                .map_err(|e| value_error(format!("{what} is not an array of numbers: {e}")))?
                .cast_into::<PyArrayDyn<f64>>()
                .map_err(|e| value_error(e.to_string()))?
        }
    };
    let shape = array.shape().to_vec();
    let size: usize = shape.iter().product();
    if size != expected.iter().product::<usize>() || squeezed(&shape) != squeezed(expected) {
        return Err(value_error(format!(
            "{what} has shape {shape:?}; expected {expected:?}"
        )));
    }
    let array = array.readonly();
    Ok(array.as_array().iter().copied().collect())
}

/// Rows of `dimension` values as an `n x dimension` array.
pub fn matrix<'py>(
    py: Python<'py>,
    rows: &[f64],
    dimension: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = rows.len().checked_div(dimension).unwrap_or(0);
    PyArray1::from_slice(py, rows).reshape([n, dimension])
}

/// The name Python uses for a stop reason.
pub fn stop_name(reason: Option<StopReason>) -> &'static str {
    match reason {
        None => "running",
        Some(StopReason::MaxIterations) => "max_iterations",
        Some(StopReason::MaxEvaluations) => "max_evaluations",
        Some(StopReason::TargetReached) => "target_reached",
        Some(StopReason::Stalled) => "stalled",
        Some(StopReason::ObserverStop) => "callback",
        Some(StopReason::StageEnded) => "local_converged",
        Some(_) => "other",
    }
}

/// A report as a dictionary of plain values and arrays: what
/// `hpsoga.Result` is built from.
pub fn report<'py>(py: Python<'py>, report: &Report, engine: &str) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x", PyArray1::from_slice(py, &report.best_point))?;
    d.set_item("f", report.best.objective)?;
    d.set_item("violation", report.best.violation)?;
    d.set_item("feasible", report.best.is_feasible())?;
    d.set_item("evaluations", report.evaluations)?;
    d.set_item("iterations", report.iterations)?;
    d.set_item("invalid_evaluations", report.invalid_evaluations)?;
    d.set_item("stop_reason", stop_name(report.stop_reason))?;
    d.set_item("engine", engine)?;
    d.set_item("elapsed_s", report.elapsed.as_secs_f64())?;
    let h = &report.history;
    let history = PyDict::new(py);
    let evaluations: Vec<u64> = h.iter().map(|r| r.evaluations).collect();
    history.set_item("evaluations", PyArray1::from_vec(py, evaluations))?;
    let f: Vec<f64> = h.iter().map(|r| r.best.objective).collect();
    history.set_item("f", PyArray1::from_vec(py, f))?;
    let v: Vec<f64> = h.iter().map(|r| r.best.violation).collect();
    history.set_item("violation", PyArray1::from_vec(py, v))?;
    d.set_item("history", history)?;
    let local = match &report.local {
        None => None,
        Some(l) => {
            let ld = PyDict::new(py);
            ld.set_item("evaluations", l.evaluations)?;
            ld.set_item("engine_evaluations", l.engine_evaluations)?;
            let stops: Vec<String> = l.starts.iter().map(|s| s.stop.to_string()).collect();
            ld.set_item("stops", stops)?;
            let to: Vec<f64> = l.starts.iter().map(|s| s.to.objective).collect();
            ld.set_item("f", PyArray1::from_vec(py, to))?;
            Some(ld)
        }
    };
    d.set_item("local", local)?;
    Ok(d)
}
