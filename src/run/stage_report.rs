//! What a stage did, start by start: [`LocalReport`], [`LocalStart`],
//! [`LocalStop`].

use crate::problem::Evaluation;

/// Why one local start ended.
///
/// ```
/// use hpsoga::LocalStop;
/// assert_eq!(LocalStop::Stalled.to_string(), "stalled");
/// assert_eq!(
///     LocalStop::SolverFailed("Infeasible".into()).to_string(),
///     "the solver stopped: Infeasible"
/// );
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum LocalStop {
    /// The solver's own convergence test held.
    Converged,
    /// The start's best did not improve significantly for the stall limit.
    Stalled,
    /// The start's share of the budget was used up.
    BudgetExhausted,
    /// The point the solver asked for could not be evaluated (a failed
    /// simulation, a NaN or infinite value).
    EvaluationFailed,
    /// A finite-difference neighbour failed or gave a non-finite value, so
    /// the gradient could not be formed.
    NonFiniteGradient,
    /// The run's observer asked the run to end.
    ObserverStop,
    /// The solver could not make progress within rounding: its line
    /// search found no step that improves (NLopt's `ROUNDOFF_LIMITED`),
    /// which with difference gradients is how it usually ends near a
    /// minimum.
    RoundoffLimited,
    /// The solver gave up, with its own status.
    SolverFailed(String),
}

impl std::fmt::Display for LocalStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LocalStop::Converged => f.write_str("converged"),
            LocalStop::Stalled => f.write_str("stalled"),
            LocalStop::BudgetExhausted => f.write_str("budget used up"),
            LocalStop::EvaluationFailed => f.write_str("an evaluation failed"),
            LocalStop::NonFiniteGradient => f.write_str("a difference was not finite"),
            LocalStop::RoundoffLimited => f.write_str("no progress within rounding"),
            LocalStop::ObserverStop => f.write_str("stopped by the observer"),
            LocalStop::SolverFailed(status) => write!(f, "the solver stopped: {status}"),
        }
    }
}

/// One start of the local stage: see [`LocalReport`] for an example.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LocalStart {
    /// The evaluation of the point it started from.
    pub from: Evaluation,
    /// The best evaluation it found (under the run's ranking), `from` if
    /// it found none better.
    pub to: Evaluation,
    /// The point of `to`.
    pub point: Vec<f64>,
    /// Evaluations it spent, finite-difference neighbours included.
    pub evaluations: u64,
    /// Points at which the solver asked for values (each a step of the
    /// run's history).
    pub steps: usize,
    /// Why it ended.
    pub stop: LocalStop,
    /// Constraints the solver saw: the problem's (each equality as two),
    /// or fewer where screening merged those far from binding into one
    /// ([`LocalSearch::screen`](crate::LocalSearch::screen)).
    #[cfg_attr(feature = "serde", serde(default))]
    pub solver_constraints: usize,
    /// The margin it asked the solver for on each scaled inequality row
    /// ([`LocalSearch::margin`](crate::LocalSearch::margin), smaller on a
    /// restart that polishes a converged start); 0 for a stage of one's
    /// own.
    #[cfg_attr(feature = "serde", serde(default))]
    pub margin: f64,
    /// Inequality rows it held without the margin: rows that read exactly
    /// 0 where it began, such as a row written as `max(0, ...)`, which can
    /// never hold with one.
    #[cfg_attr(feature = "serde", serde(default))]
    pub rows_without_margin: usize,
}

impl LocalStart {
    /// A start of a stage of one's own: from `from` to `to` at `point`,
    /// with the evaluations and steps it spent and why it ended (no
    /// solver constraints counted, no margin).
    ///
    /// ```
    /// use hpsoga::{Evaluation, LocalStart, LocalStop};
    /// let s = LocalStart::new(Evaluation::feasible(2.0), Evaluation::feasible(1.0), vec![0.5], 10, 3, LocalStop::Converged);
    /// assert_eq!(s.solver_constraints, 0);
    /// ```
    pub fn new(
        from: Evaluation,
        to: Evaluation,
        point: Vec<f64>,
        evaluations: u64,
        steps: usize,
        stop: LocalStop,
    ) -> Self {
        LocalStart {
            from,
            to,
            point,
            evaluations,
            steps,
            stop,
            solver_constraints: 0,
            margin: 0.0,
            rows_without_margin: 0,
        }
    }
}

/// What the stage of a run did.
///
/// ```
/// use hpsoga::{LocalSearch, Pso, RunOptions, Run, Termination, Problem, NoObserver};
/// use hpsoga::testfns::Rosenbrock;
///
/// let problem = Rosenbrock::new(4)?;
/// let options = RunOptions::new(Termination::new().max_evaluations(6_000), 1)
///     .stage(LocalSearch::new().starts(2));
/// let report = Run::new(Pso::new().population(20), problem.bounds(), options)?
///     .minimize(&problem, &mut NoObserver)?;
/// let local = report.local.as_ref().expect("the stage ran");
/// assert!(local.starts.len() >= 1);
/// assert!(report.evaluations <= 6_000);
/// // Rosenbrock's minimum is 0 at (1, 1, 1, 1): the gradient solver finds it.
/// assert!(report.best.objective < 1e-6);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LocalReport {
    /// Each start, in the order they ran.
    pub starts: Vec<LocalStart>,
    /// Evaluations the stage spent in all.
    pub evaluations: u64,
    /// The run's evaluations when the stage began (what the engine spent).
    pub engine_evaluations: u64,
    /// Why the engine stopped before the stage ran; the run's own
    /// [`stop_reason`](crate::Report::stop_reason) then says what ended it
    /// (the budget, or the stage with some of it left).
    #[cfg_attr(feature = "serde", serde(default))]
    pub engine_stop: Option<crate::StopReason>,
}
