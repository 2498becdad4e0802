//! `Run`: a run driven by hand from Python. `ask` gives the candidates as
//! an array, `tell` takes their objectives and constraint arrays;
//! `checkpoint` gives bytes that `resume` reads back into the same run, bit
//! for bit, with nothing else to pass: the bytes carry the run's
//! description ahead of the crate's own checkpoint.

use std::sync::Mutex;

use hpsoga::{AnyEngine, Evaluation, EvaluationResult, Run, ViolationMeasure};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::convert::{self, floats};
use crate::errors::{IntoPy, guard, value_error};
use crate::spec::Spec;

/// What a Python checkpoint starts with; then the description's length
/// (8 bytes, little-endian), the description (JSON), the crate's
/// checkpoint.
const MAGIC: &[u8; 12] = b"hpsoga-py-1\n";

struct Inner {
    run: Run<AnyEngine>,
    spec: Spec,
    measure: ViolationMeasure,
    /// The candidates of an `ask` not yet told.
    asked: bool,
}

/// The native half of `hpsoga.Run`.
#[pyclass(module = "hpsoga._hpsoga")]
pub struct NativeRun {
    inner: Mutex<Inner>,
}

impl NativeRun {
    /// Runs `f` on the run under [`guard`]: a panic inside poisons the
    /// lock, and the run is refused from then on.
    fn with<T>(&self, f: impl FnOnce(&mut Inner) -> PyResult<T>) -> PyResult<T> {
        guard(|| {
            let mut inner = self
                .inner
                .lock()
                .map_err(|_| PyRuntimeError::new_err("the run was left inconsistent by a panic"))?;
            f(&mut inner)
        })
    }

    fn build(spec: Spec, checkpoint: Option<&[u8]>) -> PyResult<NativeRun> {
        if spec.local.is_some() {
            return Err(value_error(
                "a run driven by hand has no local stage (it needs the function): use minimize",
            ));
        }
        let bounds = spec.bounds()?;
        let engine = spec.engine()?;
        let options = spec.options()?;
        let run = match checkpoint {
            None => Run::new(engine, &bounds, options).py()?,
            Some(bytes) => Run::from_checkpoint_bytes(engine, &bounds, &options, bytes).py()?,
        };
        Ok(NativeRun {
            inner: Mutex::new(Inner {
                run,
                measure: spec.measure()?,
                spec,
                asked: false,
            }),
        })
    }
}

#[pymethods]
impl NativeRun {
    /// A new run as `spec` (a JSON run description) says.
    #[new]
    fn new(spec: &str) -> PyResult<Self> {
        NativeRun::build(Spec::from_json(spec)?, None)
    }

    /// The candidates to evaluate, one per row; empty once the run ended.
    fn ask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.with(|inner| {
            let dim = inner.spec.lower.len();
            let rows = py.detach(|| inner.run.ask().to_vec());
            inner.asked = !rows.is_empty();
            convert::matrix(py, &rows, dim)
        })
    }

    /// The results of the last `ask`; the stop reason once the run ends.
    #[pyo3(signature = (f, g=None, h=None))]
    fn tell(
        &self,
        py: Python<'_>,
        f: &Bound<'_, PyAny>,
        g: Option<&Bound<'_, PyAny>>,
        h: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Option<&'static str>> {
        self.with(|inner| {
            if !inner.asked {
                return Err(PyRuntimeError::new_err(if inner.run.is_finished() {
                    "tell after the run has ended"
                } else {
                    "tell without a pending ask: call ask() first"
                }));
            }
            let dim = inner.spec.lower.len();
            let n = inner.run.ask().len() / dim;
            let (m, p) = (inner.spec.n_ieq, inner.spec.n_eq);
            let none = py.None().into_bound(py);
            let f = floats(f, &[n], "F")?;
            let g = floats(
                g.unwrap_or(&none),
                &[n, m],
                "G (the inequality constraints)",
            )?;
            let h = floats(h.unwrap_or(&none), &[n, p], "H (the equality constraints)")?;
            let results: Vec<EvaluationResult> = (0..n)
                .map(|i| {
                    let v = inner
                        .measure
                        .total(&g[i * m..(i + 1) * m], &h[i * p..(i + 1) * p]);
                    Ok(Evaluation::new(f[i], v))
                })
                .collect();
            let stop = py.detach(|| inner.run.tell(&results)).py()?;
            inner.asked = false;
            Ok(stop.map(|r| convert::stop_name(Some(r))))
        })
    }

    /// Whether the run has ended.
    #[getter]
    fn is_finished(&self) -> PyResult<bool> {
        self.with(|inner| Ok(inner.run.is_finished()))
    }

    /// Iterations completed.
    #[getter]
    fn iterations(&self) -> PyResult<usize> {
        self.with(|inner| Ok(inner.run.iterations()))
    }

    /// Points evaluated.
    #[getter]
    fn evaluations(&self) -> PyResult<u64> {
        self.with(|inner| Ok(inner.run.evaluations()))
    }

    /// The best point so far, its objective and its violation.
    fn best<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, f64)> {
        self.with(|inner| {
            let best = inner.run.best();
            let x = PyArray1::from_slice(py, inner.run.best_point());
            Ok((x, best.objective, best.violation))
        })
    }

    /// The run's report so far, as a dictionary.
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.with(|inner| convert::report(py, &inner.run.report(), inner.run.engine().name()))
    }

    /// The run's description, as JSON.
    #[getter]
    fn spec(&self) -> PyResult<String> {
        self.with(|inner| {
            serde_json::to_string(&inner.spec).map_err(|e| value_error(e.to_string()))
        })
    }

    /// The run as bytes that `resume` reads back.
    fn checkpoint<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        self.with(|inner| {
            let spec = serde_json::to_vec(&inner.spec).map_err(|e| value_error(e.to_string()))?;
            let run = inner.run.to_checkpoint_bytes().py()?;
            let mut bytes = Vec::with_capacity(MAGIC.len() + 8 + spec.len() + run.len());
            bytes.extend_from_slice(MAGIC);
            bytes.extend_from_slice(&(spec.len() as u64).to_le_bytes());
            bytes.extend_from_slice(&spec);
            bytes.extend_from_slice(&run);
            Ok(PyBytes::new(py, &bytes))
        })
    }

    /// The run `checkpoint` wrote.
    #[staticmethod]
    fn resume(bytes: &[u8]) -> PyResult<Self> {
        let bad = |why: &str| value_error(format!("not a checkpoint of hpsoga.Run: {why}"));
        let rest = bytes
            .strip_prefix(MAGIC.as_slice())
            .ok_or_else(|| bad("it does not start as one"))?;
        let (length, rest) = rest.split_at_checked(8).ok_or_else(|| bad("truncated"))?;
        let length = u64::from_le_bytes(length.try_into().map_err(|_| bad("truncated"))?);
        let length = usize::try_from(length).map_err(|_| bad("truncated"))?;
        let (spec, run) = rest
            .split_at_checked(length)
            .ok_or_else(|| bad("truncated"))?;
        let spec = std::str::from_utf8(spec).map_err(|_| bad("its description is not text"))?;
        NativeRun::build(Spec::from_json(spec)?, Some(run))
    }
}
