//! A Python function as a [`Problem`]: one point at a time, or (with
//! `vectorized`) a whole batch as an `N x D` array in one call, returning
//! objectives and, pymoo's convention, inequality constraints `G <= 0` and
//! equality constraints `H = 0`.
//!
//! The interpreter is taken only for the call. The first exception the
//! function raises (or a result of the wrong shape) is kept; from then on
//! every evaluation fails at once without calling Python, and the
//! observer ends the run, after which the exception is raised again.

use std::sync::Mutex;

use hpsoga::{
    Bounds, ConstraintCounts, Evaluation, EvaluationFailure, EvaluationResult, Problem,
    ViolationMeasure,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::convert::{floats, matrix};

/// A Python objective with its constraint counts.
pub struct Callback {
    bounds: Bounds,
    fun: Py<PyAny>,
    vectorized: bool,
    counts: ConstraintCounts,
    measure: ViolationMeasure,
    scales: Vec<f64>,
    /// The first exception the function raised, kept for the caller.
    pub failure: Mutex<Option<PyErr>>,
}

/// What one call returned, as flat arrays.
struct Returned {
    f: Vec<f64>,
    g: Vec<f64>,
    h: Vec<f64>,
}

impl Callback {
    /// `fun` over `bounds`, with `counts` constraints reduced by `measure`.
    pub fn new(
        bounds: Bounds,
        fun: Py<PyAny>,
        vectorized: bool,
        measure: ViolationMeasure,
    ) -> Callback {
        let counts = measure.counts();
        Callback {
            bounds,
            fun,
            vectorized,
            counts,
            measure,
            scales: vec![1.0; counts.total()],
            failure: Mutex::new(None),
        }
    }

    fn failed(&self) -> bool {
        self.failure.lock().map(|f| f.is_some()).unwrap_or(true)
    }

    fn keep(&self, error: PyErr) -> EvaluationFailure {
        let message = format!("the objective function raised {error}");
        if let Ok(mut slot) = self.failure.lock() {
            slot.get_or_insert(error);
        }
        EvaluationFailure::new(message)
    }

    /// Calls the function on `n` rows and reads what it returned.
    fn call(&self, points: &[f64], n: usize) -> Result<Returned, EvaluationFailure> {
        if self.failed() {
            return Err(EvaluationFailure::new(
                "the objective function raised earlier",
            ));
        }
        let dim = self.bounds.dimension();
        Python::attach(|py| {
            let argument = if self.vectorized {
                matrix(py, points, dim)?.into_any()
            } else {
                PyArray1::from_slice(py, points).into_any()
            };
            let value = self.fun.bind(py).call1((argument,))?;
            self.read(&value, n)
        })
        .map_err(|e| self.keep(e))
    }

    /// `F`, or a tuple `(F, G)` or `(F, G, H)`, with the shapes checked.
    fn read(&self, value: &Bound<'_, PyAny>, n: usize) -> PyResult<Returned> {
        let (m, p) = (self.counts.inequality, self.counts.equality);
        let rows = |k: usize| -> Vec<usize> { if self.vectorized { vec![n, k] } else { vec![k] } };
        let f_shape = if self.vectorized { vec![n] } else { vec![] };
        let (f, g, h) = match value.cast::<PyTuple>() {
            Ok(t) if (2..=3).contains(&t.len()) => {
                let h = if t.len() == 3 {
                    Some(t.get_item(2)?)
                } else {
                    None
                };
                (t.get_item(0)?, Some(t.get_item(1)?), h)
            }
            Ok(t) => {
                return Err(crate::errors::value_error(format!(
                    "the objective function returned a tuple of {} values; expected F, (F, G) or (F, G, H)",
                    t.len()
                )));
            }
            Err(_) => (value.clone(), None, None),
        };
        let f = floats(&f, &f_shape, "F")?;
        let none = value.py().None().into_bound(value.py());
        let g = floats(
            g.as_ref().unwrap_or(&none),
            &rows(m),
            "G (the inequality constraints)",
        )?;
        let h = floats(
            h.as_ref().unwrap_or(&none),
            &rows(p),
            "H (the equality constraints)",
        )?;
        Ok(Returned { f, g, h })
    }

    fn evaluation(&self, f: f64, g: &[f64], h: &[f64]) -> Evaluation {
        Evaluation::new(f, self.measure.total(g, h))
    }
}

impl Problem for Callback {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        let mut g = vec![0.0; self.counts.inequality];
        let mut h = vec![0.0; self.counts.equality];
        self.evaluate_with_constraints(x, &mut g, &mut h)
    }

    fn constraint_counts(&self) -> ConstraintCounts {
        self.counts
    }

    fn constraint_scales(&self) -> Option<&[f64]> {
        Some(&self.scales)
    }

    fn constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        self.evaluate_with_constraints(x, inequality, equality)
            .map(|_| ())
    }

    fn evaluate_with_constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        equality: &mut [f64],
    ) -> EvaluationResult {
        let r = self.call(x, 1)?;
        inequality.copy_from_slice(&r.g);
        equality.copy_from_slice(&r.h);
        Ok(self.evaluation(r.f[0], &r.g, &r.h))
    }

    /// One call for the batch when the function is vectorised.
    fn evaluate_batch_with_constraints(
        &self,
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        let dim = self.bounds.dimension();
        let (m, p, width) = (
            self.counts.inequality,
            self.counts.equality,
            self.counts.total(),
        );
        let n = out.len();
        if points.len() != n * dim || constraints.len() < n * width {
            let e = EvaluationFailure::new("a batch whose buffers do not match its points");
            out.iter_mut().for_each(|slot| *slot = Err(e.clone()));
            return;
        }
        // Every slice below is in range: the lengths are checked above, and
        // `read` checked what the function returned.
        if !self.vectorized {
            for (i, slot) in out.iter_mut().enumerate() {
                let x = &points[i * dim..(i + 1) * dim];
                let (g, h) = constraints[i * width..(i + 1) * width].split_at_mut(m);
                *slot = self.evaluate_with_constraints(x, g, h);
            }
            return;
        }
        match self.call(points, n) {
            Err(e) => out.iter_mut().for_each(|slot| *slot = Err(e.clone())),
            Ok(r) => {
                for (i, slot) in out.iter_mut().enumerate() {
                    let (g, h) = (&r.g[i * m..(i + 1) * m], &r.h[i * p..(i + 1) * p]);
                    let row = &mut constraints[i * width..(i + 1) * width];
                    row[..m].copy_from_slice(g);
                    row[m..].copy_from_slice(h);
                    *slot = Ok(self.evaluation(r.f[i], g, h));
                }
            }
        }
    }

    fn evaluate_batch(&self, points: &[f64], out: &mut [EvaluationResult]) {
        let mut constraints = vec![0.0; out.len() * self.counts.total()];
        self.evaluate_batch_with_constraints(points, &mut constraints, out);
    }
}
