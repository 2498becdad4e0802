//! The formation-reconfiguration problem from Python: scenarios (the
//! reference one, or a TOML file's), a problem under a preset's settings,
//! batch evaluation in SIMD lanes with the interpreter released, the
//! assessment and the independent re-simulation, trajectories as arrays,
//! and solving with a preset.

use std::path::PathBuf;

use hpsoga::formation::{AircraftFormation, RecheckSettings, Scenario as CrateScenario};
use hpsoga::study::{Algorithm, Preset, Solution};
use hpsoga::{EvaluationResult, Problem as _};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{floats, matrix};
use crate::errors::{IntoPy, detached, guard, value_error};
use crate::observer::PyObserver;

/// One value per row, as numpy holds it.
type Column<'py> = Bound<'py, PyArray1<f64>>;

type Aircraft = CrateScenario<hpsoga::formation::PointMassAircraft, 6, 3>;

fn json(value: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| value_error(e.to_string()))
}

/// A scenario of point-mass aircraft.
#[pyclass(module = "hpsoga._hpsoga", frozen)]
#[derive(Clone)]
pub struct Scenario {
    inner: Aircraft,
}

#[pymethods]
impl Scenario {
    /// The paper's scenario: five aircraft of its Table 1 into a V.
    #[staticmethod]
    fn reference() -> Self {
        Scenario {
            inner: CrateScenario::duan2013(),
        }
    }

    /// A scenario from the text of a scenario file (TOML).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        guard(|| {
            Ok(Scenario {
                inner: CrateScenario::from_toml_str(text).py()?,
            })
        })
    }

    /// A scenario from a scenario file (TOML).
    #[staticmethod]
    fn from_toml_file(path: PathBuf) -> PyResult<Self> {
        Ok(Scenario {
            inner: CrateScenario::from_toml_file(&path).py()?,
        })
    }

    /// The scenario as the text of a scenario file.
    fn to_toml(&self) -> PyResult<String> {
        self.inner.to_toml_string().py()
    }

    /// Its name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// How many aircraft.
    #[getter]
    fn vehicle_count(&self) -> usize {
        self.inner.vehicle_count()
    }

    /// The length of a decision vector.
    #[getter]
    fn decision_length(&self) -> usize {
        self.inner.decision_length()
    }

    /// The RMS slot error (m) at or below which a manoeuvre counts.
    #[getter]
    fn solution_tolerance(&self) -> f64 {
        self.inner.solution_tolerance()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, {} aircraft, {} variables)",
            self.inner.name(),
            self.inner.vehicle_count(),
            self.inner.decision_length()
        )
    }
}

/// A scenario as a problem, under a preset's penalties and tolerance, with
/// the preset kept for solving.
#[pyclass(module = "hpsoga._hpsoga", frozen)]
pub struct FormationProblem {
    preset: Preset,
    problem: AircraftFormation,
}

impl FormationProblem {
    fn dimension(&self) -> usize {
        self.problem.dimension()
    }

    fn decision(&self, x: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let x = floats(x, &[self.dimension()], "the decision")?;
        self.problem.check_decision(&x).py()?;
        Ok(x)
    }
}

#[pymethods]
impl FormationProblem {
    /// `scenario` under the preset `preset` (`paper`, `tuned`, `memetic`
    /// or `basins`), with its iterations or population changed if given.
    #[new]
    #[pyo3(signature = (scenario, preset="memetic", iterations=None, population=None))]
    fn new(
        scenario: &Scenario,
        preset: &str,
        iterations: Option<usize>,
        population: Option<usize>,
    ) -> PyResult<Self> {
        guard(|| {
            let mut preset = Preset::by_name(preset).py()?;
            if let Some(n) = iterations {
                preset.iterations = n;
            }
            if let Some(n) = population {
                preset.population = n;
            }
            preset.budget().py()?;
            let problem = preset.problem(scenario.inner.clone()).py()?;
            Ok(FormationProblem { preset, problem })
        })
    }

    /// The decision's bounds, one `(lower, upper)` row per variable.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let b = self.problem.bounds();
        let rows: Vec<f64> = b
            .lower()
            .iter()
            .zip(b.upper())
            .flat_map(|(l, u)| [*l, *u])
            .collect();
        matrix(py, &rows, 2)
    }

    /// The length of a decision vector.
    #[getter]
    fn dimension_(&self) -> usize {
        self.dimension()
    }

    /// The preset's evaluation budget.
    #[getter]
    fn budget(&self) -> PyResult<u64> {
        self.preset.budget().py()
    }

    /// Objective and violation of each row of `x` (`N x D`), evaluated in
    /// SIMD lanes with the interpreter released; a failed evaluation (the
    /// model left its domain) is NaN in both.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<(Column<'py>, Column<'py>)> {
        let dim = self.dimension();
        let shape: Vec<usize> = x
            .getattr("shape")
            .and_then(|s| s.extract())
            .unwrap_or_default();
        let n = match shape.as_slice() {
            [n, d] if *d == dim => *n,
            [d] if *d == dim => 1,
            _ => {
                return Err(value_error(format!(
                    "x has shape {shape:?}; expected (N, {dim}) or ({dim},)"
                )));
            }
        };
        let points = floats(x, &[n, dim], "x")?;
        let b = self.problem.bounds();
        if let Some((i, j)) = points.chunks(dim).enumerate().find_map(|(i, row)| {
            row.iter()
                .enumerate()
                .find(|&(j, v)| !(b.lower()[j] <= *v && *v <= b.upper()[j]))
                .map(|(j, _)| (i, j))
        }) {
            return Err(value_error(format!(
                "x[{i}, {j}] = {} is outside its bounds [{}, {}]",
                points[i * dim + j],
                b.lower()[j],
                b.upper()[j]
            )));
        }
        let mut out: Vec<EvaluationResult> = vec![Ok(hpsoga::Evaluation::WORST); n];
        detached(py, || self.problem.evaluate_batch(&points, &mut out))?;
        let (f, v): (Vec<f64>, Vec<f64>) = out
            .iter()
            .map(|r| match r {
                Ok(e) => (e.objective, e.violation),
                Err(_) => (f64::NAN, f64::NAN),
            })
            .unzip();
        Ok((PyArray1::from_vec(py, f), PyArray1::from_vec(py, v)))
    }

    /// The crate's assessment of a decision (RK4 at the scenario's
    /// sub-steps), as JSON.
    fn assess(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<String> {
        let x = self.decision(x)?;
        json(&detached(py, || self.problem.assess(&x))?.py()?)
    }

    /// The independent re-simulation of a decision (adaptive
    /// Dormand-Prince at tolerances near machine precision), as JSON.
    fn recheck(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<String> {
        let x = self.decision(x)?;
        let settings = RecheckSettings::default();
        json(&detached(py, || self.problem.recheck(&x, &settings))?.py()?)
    }

    /// The slot each aircraft takes at the end (numbered from 0).
    fn assigned_slots(&self, x: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
        let x = self.decision(x)?;
        self.problem.assigned_slots(&x).py()
    }

    /// The flight of a decision: node times `(T,)`, states `(T, N, 6)`
    /// (speed, flight-path angle, heading, x, y, z) and controls
    /// `(T, N, 3)` (thrust, load factor, bank), and where the simulation
    /// stopped if the model went singular.
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.decision(x)?;
        let trajectory = detached(py, || self.problem.simulate(&x))?.py()?;
        let (nodes, vehicles) = (trajectory.len(), trajectory.vehicles());
        let mut states = Vec::with_capacity(nodes * vehicles * 6);
        let mut controls = Vec::with_capacity(nodes * vehicles * 3);
        for node in 0..nodes {
            for s in trajectory.states_at(node).unwrap_or_default() {
                states.extend(s.iter());
            }
            for c in trajectory.controls_at(node).unwrap_or_default() {
                controls.extend(c.iter());
            }
        }
        let d = PyDict::new(py);
        d.set_item("times", PyArray1::from_slice(py, &trajectory.times))?;
        let states: Bound<'py, PyArray3<f64>> =
            PyArray1::from_vec(py, states).reshape([nodes, vehicles, 6])?;
        d.set_item("states", states)?;
        let controls: Bound<'py, PyArray3<f64>> =
            PyArray1::from_vec(py, controls).reshape([nodes, vehicles, 3])?;
        d.set_item("controls", controls)?;
        d.set_item("aborted_at", trajectory.aborted_at)?;
        Ok(d)
    }

    /// The flight of a decision as the crate's trajectory CSV, with the
    /// slot each aircraft takes.
    fn trajectory_csv(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<String> {
        let x = self.decision(x)?;
        let trajectory = detached(py, || self.problem.simulate(&x))?.py()?;
        let slots = self.problem.assigned_slots(&x).py()?;
        let vehicle = &self.problem.scenario().vehicles()[0];
        trajectory.to_csv_with_slots(vehicle, &slots).py()
    }

    /// Solves with the preset's settings for `algorithm` (`HPSOGA`, `PSO`,
    /// `GA` or `DE`) from `seed`, the interpreter released; the solution
    /// file's JSON. `callback(progress)` is called after each iteration
    /// and ends the run by returning a true value; Ctrl-C ends it too,
    /// keeping the best so far.
    #[pyo3(signature = (algorithm="HPSOGA", seed=2013, callback=None))]
    fn solve(
        &self,
        py: Python<'_>,
        algorithm: &str,
        seed: u64,
        callback: Option<Py<PyAny>>,
    ) -> PyResult<(String, bool)> {
        let algorithm: Algorithm = algorithm.parse().py()?;
        let mut observer = PyObserver::new(callback.as_ref(), None);
        let report = detached(py, || {
            self.preset
                .solve(algorithm, &self.problem, seed, &mut observer)
        })?;
        if let Some(error) = observer.error.take() {
            return Err(error);
        }
        let report = report.py()?;
        let mut solution = Solution::new(&self.problem, algorithm.name(), seed, &report).py()?;
        solution.settings = self.preset.record();
        Ok((solution.to_json_string().py()?, observer.interrupted))
    }
}
