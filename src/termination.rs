//! When a run ends ([`Termination`]) and why it ended ([`StopReason`]).
//!
//! This sits below the engines and the run loop: an engine checks its
//! settings against the termination ([`Engine::validate`](crate::Engine::validate)),
//! so the rule must be known before either.

use crate::error::{Error, Result};

/// When a run ends. Any combination of limits may be set; the first one met
/// ends the run and the [`Report`](crate::Report) says which.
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
    pub fn get_max_iterations(&self) -> Option<usize> {
        self.max_iterations
    }

    /// The evaluation limit, if any.
    pub fn get_max_evaluations(&self) -> Option<u64> {
        self.max_evaluations
    }

    /// The target value, if any.
    pub fn get_target(&self) -> Option<f64> {
        self.target
    }

    /// The stall limit, if any.
    pub fn get_stall_iterations(&self) -> Option<usize> {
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
    /// The run's stage ([`RunOptions::stage`](crate::RunOptions::stage))
    /// ended before the budget was used: its starts converged or could not
    /// go on, each with its reason in [`Report::local`](crate::Report::local),
    /// and the evaluations left stay unspent.
    StageEnded,
}

/// How far a run has gone, in `[0, 1]`: the larger of its share of the
/// iteration limit and of the evaluation limit (a limit of 0 iterations
/// counts as done); `None` when it has neither.
pub(crate) fn progress(
    (max_iterations, iterations): (Option<usize>, usize),
    (max_evaluations, evaluations): (Option<u64>, u64),
) -> Option<f64> {
    let by_iterations = max_iterations.map(|n| {
        if n == 0 {
            1.0
        } else {
            iterations as f64 / n as f64
        }
    });
    let by_evaluations = max_evaluations.map(|n| evaluations as f64 / n.max(1) as f64);
    match (by_iterations, by_evaluations) {
        (Some(a), Some(b)) => Some(a.max(b).min(1.0)),
        (Some(a), None) | (None, Some(a)) => Some(a.min(1.0)),
        (None, None) => None,
    }
}
