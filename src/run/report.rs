//! What a run returns: the [`Report`], its history ([`IterationRecord`])
//! and the bit-for-bit comparison of two reports.

use std::fmt;
use std::time::Duration;

use crate::population::Population;
use crate::problem::Evaluation;
use crate::termination::StopReason;

use super::LocalReport;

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
    /// Wall-clock time spent in [`Run::minimize`](super::Run::minimize) (summed over the run's
    /// resumptions; zero for a run driven by hand, whose time is the
    /// caller's).
    pub elapsed: Duration,
    /// The engine's population at the end, with its evaluations: a warm
    /// start for another run.
    pub population: Population,
    /// What the local stage did, if the run had one
    /// ([`RunOptions::stage`](crate::RunOptions::stage)).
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
