//! What a run is made of, as the Python side hands it over (a JSON
//! object): the engine and its settings, the bounds, the seed, the
//! termination, the ranking, the constraint counts and the local stage.
//! The same record heads a Python checkpoint, so that `Run.resume(bytes)`
//! needs nothing else.

use hpsoga::{
    AnyEngine, Bounds, ConstraintCounts, LocalSearch, Parallelism, Population, Ranking, RunOptions,
    Termination, ViolationMeasure,
};
use pyo3::PyResult;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::engines;
use crate::errors::{IntoPy, value_error};

/// A run's description.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The engine's name (`engines::ENGINES`).
    pub engine: String,
    /// Overrides on the engine's defaults.
    #[serde(default)]
    pub settings: Value,
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// The seed.
    pub seed: u64,
    /// Most evaluations.
    #[serde(default)]
    pub max_evaluations: Option<u64>,
    /// Most iterations.
    #[serde(default)]
    pub max_iterations: Option<usize>,
    /// A value at or below which the run stops.
    #[serde(default)]
    pub target: Option<f64>,
    /// Iterations without improvement after which the run stops.
    #[serde(default)]
    pub stall_iterations: Option<usize>,
    /// `feasibility`, `penalty` or `epsilon`.
    pub ranking: String,
    /// Inequality constraints `g(x) <= 0`.
    #[serde(default)]
    pub n_ieq: usize,
    /// Equality constraints `h(x) = 0`.
    #[serde(default)]
    pub n_eq: usize,
    /// How far from 0 an equality may be and hold.
    pub equality_tolerance: f64,
    /// The local stage: overrides on `LocalSearch`'s defaults, or `null`
    /// for none.
    #[serde(default)]
    pub local: Option<Value>,
    /// Points to start from, row after row (a warm start).
    #[serde(default)]
    pub initial: Option<Vec<f64>>,
}

impl Spec {
    /// Reads the record the Python side wrote.
    pub fn from_json(text: &str) -> PyResult<Spec> {
        serde_json::from_str(text).map_err(|e| value_error(format!("run description: {e}")))
    }

    /// The box.
    pub fn bounds(&self) -> PyResult<Bounds> {
        Bounds::new(self.lower.clone(), self.upper.clone()).py()
    }

    /// The engine, checked.
    pub fn engine(&self) -> PyResult<AnyEngine> {
        engines::build(&self.engine, &self.settings, self.lower.len())
    }

    /// The constraint counts.
    pub fn counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(self.n_ieq, self.n_eq)
    }

    /// How constraint vectors become one violation.
    pub fn measure(&self) -> PyResult<ViolationMeasure> {
        ViolationMeasure::new(self.counts())
            .py()?
            .with_equality_tolerance(self.equality_tolerance)
            .py()
    }

    /// The termination, checked.
    pub fn termination(&self) -> PyResult<Termination> {
        let mut t = Termination::new();
        if let Some(n) = self.max_evaluations {
            t = t.max_evaluations(n);
        }
        if let Some(n) = self.max_iterations {
            t = t.max_iterations(n);
        }
        if let Some(v) = self.target {
            t = t.target(v);
        }
        if let Some(k) = self.stall_iterations {
            t = t.stall_iterations(k);
        }
        t.validate().py()?;
        Ok(t)
    }

    /// The local stage, checked, if there is one.
    pub fn local(&self) -> PyResult<Option<LocalSearch>> {
        let Some(value) = &self.local else {
            return Ok(None);
        };
        let overrides = match value {
            Value::Object(map) => map.clone(),
            Value::Bool(true) | Value::Null => Default::default(),
            other => {
                return Err(value_error(format!(
                    "local must be True, None or a mapping of LocalSearch settings, not {other}"
                )));
            }
        };
        let (stage, _) = engines::with_overrides(&LocalSearch::new(), &overrides, "LocalSearch")?;
        stage.validate().py()?;
        Ok(Some(stage))
    }

    /// The run's options. Python callbacks run one at a time (they hold
    /// the interpreter), so the run evaluates serially: its result is the
    /// same on any number of threads.
    pub fn options(&self) -> PyResult<RunOptions> {
        let ranking: Ranking = self.ranking.parse().py()?;
        let mut options = RunOptions::new(self.termination()?, self.seed)
            .ranking(ranking)
            .parallelism(Parallelism::Serial);
        if let Some(stage) = self.local()? {
            options = options.stage(stage);
        }
        if let Some(points) = &self.initial {
            let population = Population::from_points(self.lower.len(), points.clone()).py()?;
            options = options.initial_population(population);
        }
        Ok(options)
    }
}
