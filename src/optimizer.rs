//! How a problem is minimised: the [`Optimizer`] trait, when a run ends
//! ([`Termination`]), who watches it ([`Observer`]) and what it returns
//! ([`Report`]).

use std::fmt;
use std::time::Duration;

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::local::LocalReport;
use crate::population::{Population, PopulationView};
use crate::problem::{Evaluation, Problem};
use crate::run::{Run, RunOptions};

/// When a run ends. Any combination of limits may be set; the first one met
/// ends the run and the [`Report`] says which.
///
/// ```
/// use hpsoga::Termination;
/// let t = Termination::new().max_iterations(370).max_evaluations(100_000);
/// assert!(t.validate().is_ok());
/// assert!(Termination::new().validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Termination {
    max_iterations: Option<usize>,
    max_evaluations: Option<u64>,
    target: Option<f64>,
    stall_iterations: Option<usize>,
}

impl Termination {
    /// No limit yet: add at least one before running.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stop after this many iterations (the initial population does not
    /// count as one).
    pub fn max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = Some(n);
        self
    }

    /// Never evaluate more than this many points. The last batch is cut
    /// short rather than exceed it.
    pub fn max_evaluations(mut self, n: u64) -> Self {
        self.max_evaluations = Some(n);
        self
    }

    /// Stop as soon as the best evaluation is feasible with an objective at
    /// or below `value` (under [`Ranking::Penalty`](crate::Ranking::Penalty):
    /// as soon as its penalised value is at or below `value`).
    pub fn target(mut self, value: f64) -> Self {
        self.target = Some(value);
        self
    }

    /// Stop after this many consecutive iterations without a strict
    /// improvement of the best evaluation.
    pub fn stall_iterations(mut self, k: usize) -> Self {
        self.stall_iterations = Some(k);
        self
    }

    /// The iteration limit, if any.
    pub fn iteration_limit(&self) -> Option<usize> {
        self.max_iterations
    }

    /// The evaluation limit, if any.
    pub fn evaluation_limit(&self) -> Option<u64> {
        self.max_evaluations
    }

    /// The target value, if any.
    pub fn target_value(&self) -> Option<f64> {
        self.target
    }

    /// The stall limit, if any.
    pub fn stall_limit(&self) -> Option<usize> {
        self.stall_iterations
    }

    /// Checks that at least one limit is set and that each is usable.
    ///
    /// # Errors
    /// [`Error::NoTermination`] when no limit is set;
    /// [`Error::InvalidSetting`] for a NaN target or a stall limit of zero.
    pub fn validate(&self) -> Result<()> {
        if self.max_iterations.is_none()
            && self.max_evaluations.is_none()
            && self.target.is_none()
            && self.stall_iterations.is_none()
        {
            return Err(Error::NoTermination);
        }
        if let Some(t) = self.target
            && t.is_nan()
        {
            return Err(Error::setting("target", t, "a number, not NaN"));
        }
        if self.stall_iterations == Some(0) {
            return Err(Error::setting("stall_iterations", 0, "at least 1"));
        }
        Ok(())
    }
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum StopReason {
    /// The iteration limit was reached.
    MaxIterations,
    /// The evaluation budget was used up.
    MaxEvaluations,
    /// The target value was reached.
    TargetReached,
    /// The best did not improve for the stall limit.
    Stalled,
    /// The observer asked to stop.
    ObserverStop,
}

/// What an [`Observer`] sees after each iteration.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Iterations completed (0 after the initial population).
    pub iteration: usize,
    /// Points evaluated so far.
    pub evaluations: u64,
    /// Best evaluation so far.
    pub best: Evaluation,
    /// Best point so far.
    pub best_point: &'a [f64],
    /// Mean penalised value of the current population's valid evaluations
    /// (NaN when none is valid).
    pub mean: f64,
    /// The current population and its evaluations (for plots of the swarm).
    pub population: PopulationView<'a>,
}

/// An observer's answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[must_use]
pub enum Control {
    /// Go on.
    Continue,
    /// End the run now, with [`StopReason::ObserverStop`].
    Stop,
}

/// Watches a run after every iteration and may end it. Progress bars,
/// logging and live plots are observers; engines print nothing.
///
/// Any `FnMut(&Progress) -> Control` closure is an observer.
///
/// ```
/// use hpsoga::{Control, Observer, Progress};
/// let mut calls = 0;
/// let mut obs = |p: &Progress| {
///     calls += 1;
///     if p.iteration >= 10 { Control::Stop } else { Control::Continue }
/// };
/// # let _ = &mut obs as &mut dyn Observer;
/// ```
pub trait Observer {
    /// Called once after the initial population and once after every
    /// iteration.
    fn observe(&mut self, progress: &Progress<'_>) -> Control;
}

impl<F: FnMut(&Progress<'_>) -> Control> Observer for F {
    fn observe(&mut self, progress: &Progress<'_>) -> Control {
        self(progress)
    }
}

/// An observer that watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _: &Progress<'_>) -> Control {
        Control::Continue
    }
}

/// The state of a run after one iteration: what the convergence curves
/// are drawn from, against iterations or against evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct IterationRecord {
    /// Points evaluated so far.
    pub evaluations: u64,
    /// The best evaluation so far.
    pub best: Evaluation,
}

/// The outcome of a run.
///
/// Its `Display` is a one-line summary that says plainly when the best
/// point is infeasible:
///
/// ```
/// use hpsoga::{Optimizer, Pso, Termination, testfns::Sphere};
/// let report = Pso::new().minimize(&Sphere::new(2)?, &Termination::new().max_iterations(5), 1)?;
/// assert!(report.to_string().starts_with("feasible: f = "));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Report {
    /// Best point found.
    pub best_point: Vec<f64>,
    /// Its evaluation.
    pub best: Evaluation,
    /// Points evaluated.
    pub evaluations: u64,
    /// Iterations completed (the initial population does not count), and
    /// one per point a local stage's solver visited
    /// ([`LocalStart::steps`](crate::LocalStart::steps)).
    pub iterations: usize,
    /// The best after the initial population (`history[0]`) and after each
    /// iteration, with the evaluations used by then:
    /// `history.len() == iterations + 1`. The convergence curve of the
    /// paper's Fig. 3.
    pub history: Vec<IterationRecord>,
    /// Evaluations that failed or returned a NaN, infinite or negative
    /// value; each was treated as the worst possible point.
    pub invalid_evaluations: u64,
    /// Why the run ended; `None` for the report of a run still going.
    pub stop_reason: Option<StopReason>,
    /// Wall-clock time spent in [`Run::minimize`] (summed over the run's
    /// resumptions; zero for a run driven by hand, whose time is the
    /// caller's).
    pub elapsed: Duration,
    /// The engine's population at the end, with its evaluations: a warm
    /// start for another run.
    pub population: Population,
    /// What the local stage did, if the run had one
    /// ([`RunOptions::local_search`](crate::RunOptions::local_search)).
    pub local: Option<LocalReport>,
}

impl Report {
    /// The penalised best value after each iteration (see
    /// [`history`](Report::history)).
    pub fn best_values(&self) -> impl Iterator<Item = f64> + '_ {
        self.history.iter().map(|r| r.best.penalized())
    }

    /// Whether two reports describe the same run: every field but
    /// `elapsed` equal, floats compared bit for bit.
    pub fn same_outcome(&self, other: &Report) -> bool {
        let (bits, ev_bits, rec_bits) = (value_bits, evaluation_bits, record_bits);
        bits(&self.best_point) == bits(&other.best_point)
            && ev_bits(&self.best) == ev_bits(&other.best)
            && self.evaluations == other.evaluations
            && self.iterations == other.iterations
            && self
                .history
                .iter()
                .map(rec_bits)
                .eq(other.history.iter().map(rec_bits))
            && self.invalid_evaluations == other.invalid_evaluations
            && self.stop_reason == other.stop_reason
            && bits(self.population.points()) == bits(other.population.points())
            && self.population.evaluations().iter().map(ev_bits).eq(other
                .population
                .evaluations()
                .iter()
                .map(ev_bits))
            && self.local == other.local
    }
}

/// The bits of every value: what "the same to the bit" compares.
pub(crate) fn value_bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|x| x.to_bits()).collect()
}

/// An evaluation's bits.
pub(crate) fn evaluation_bits(e: &Evaluation) -> (u64, u64) {
    (e.objective.to_bits(), e.violation.to_bits())
}

/// A history entry's evaluations and bits.
pub(crate) fn record_bits(r: &IterationRecord) -> (u64, (u64, u64)) {
    (r.evaluations, evaluation_bits(&r.best))
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.best.is_feasible() {
            write!(f, "feasible: f = {}", self.best.objective)?;
        } else {
            write!(
                f,
                "INFEASIBLE (violation {}): f = {}",
                self.best.violation, self.best.objective
            )?;
        }
        write!(
            f,
            " after {} evaluations in {} iterations",
            self.evaluations, self.iterations
        )?;
        if self.invalid_evaluations > 0 {
            write!(f, " ({} invalid)", self.invalid_evaluations)?;
        }
        if let Some(local) = &self.local {
            write!(
                f,
                ", {} of them by {} local start(s)",
                local.evaluations,
                local.starts.len()
            )?;
        }
        match self.stop_reason {
            Some(reason) => write!(f, ", stopped by {reason:?}"),
            None => write!(f, ", still running"),
        }
    }
}

/// A minimiser: given a problem and the run's options, it returns a
/// [`Report`]. Configuration errors come back as `Err` before any
/// evaluation. Every [`Engine`] is one; the trait is object-safe, so
/// engines of different types fit in one list.
///
/// The same seed gives the same report, bit for bit, whatever the number
/// of threads (see [`Report::same_outcome`]).
///
/// ```
/// use hpsoga::{Optimizer, Pso, Termination, testfns::Sphere};
///
/// let problem = Sphere::new(5)?;
/// let report = Pso::default().minimize(&problem, &Termination::new().max_iterations(200), 1)?;
/// assert!(report.best.objective < 1e-6);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Optimizer {
    /// A short name for tables and logs ("PSO", "GA", "HPSOGA", "DE").
    fn name(&self) -> &str;

    /// Minimises `problem` with these options, calling `observer` after
    /// every iteration.
    ///
    /// # Errors
    /// An invalid termination, engine setting or initial population, found
    /// before any evaluation.
    fn minimize_with(
        &self,
        problem: &dyn Problem,
        options: &RunOptions,
        observer: &mut dyn Observer,
    ) -> Result<Report>;

    /// Minimises `problem` with the default options (Deb's feasibility
    /// rules, parallel where it pays) and no observer.
    ///
    /// # Errors
    /// As [`minimize_with`](Optimizer::minimize_with).
    fn minimize(
        &self,
        problem: &dyn Problem,
        termination: &Termination,
        seed: u64,
    ) -> Result<Report> {
        self.minimize_with(
            problem,
            &RunOptions::new(*termination, seed),
            &mut NoObserver,
        )
    }
}

impl<E: Engine + Clone> Optimizer for E {
    fn name(&self) -> &str {
        Engine::name(self)
    }

    fn minimize_with(
        &self,
        problem: &dyn Problem,
        options: &RunOptions,
        observer: &mut dyn Observer,
    ) -> Result<Report> {
        Run::new(self.clone(), problem.bounds(), options.clone())?.minimize(problem, observer)
    }
}
