//! The local stage: starts chosen, each handed to the solver with its part
//! of the budget.

use std::cell::RefCell;

use crate::parallel::{Parallelism, map_in_order};
use crate::problem::{Evaluation, EvaluationResult, Problem};
use crate::ranking::Ranking;
use crate::ranking::{admit, offer};
use crate::run::{Control, LocalStart, LocalStop, StageSink};

use super::kraft;
use super::tracker::{Tracker, significant};
use super::{LocalSearch, LocalSolver};

/// What the stage needs from the run.
pub(crate) struct Job<'a> {
    pub(crate) problem: &'a dyn Problem,
    pub(crate) settings: &'a LocalSearch,
    pub(crate) ranking: Ranking,
    pub(crate) parallelism: Parallelism,
    pub(crate) budget: u64,
    /// Where the starts begin, with their evaluations
    /// ([`starts::choose`](super::starts::choose)).
    pub(crate) starts: Vec<(Vec<f64>, Evaluation)>,
}

/// Runs the starts, as many as the budget gives `dimension + 1` solver
/// steps each, each with an equal share of the stage's budget, side by
/// side on rayon's pool unless the run is serial: the solvers' own work
/// (SLSQP's subproblem) is serial, so one start alone leaves cores idle.
/// Each start's evaluations reach the run in start order whatever the
/// threads ([`Buffer`]). Budget left after them (a start that ended early
/// leaves some) goes to restarts from the best point found (a fresh
/// quasi-Newton model often moves on where the old one had stalled), one
/// after another, for as long as each restart improves it. A restart
/// from a start that settled on the margin-shifted constraints (it
/// converged, made no progress within rounding, or stalled) asks for a
/// margin a thousand times smaller, down to a millionth of the
/// settings', so that the stage ends on the constraints' boundary rather
/// than a margin inside it.
pub(crate) fn run_stage(stage: Job<'_>, sink: &mut dyn StageSink) -> Vec<LocalStart> {
    let s = stage.settings;
    let gradients = matches!(s.solver, LocalSolver::Slsqp | LocalSolver::Ipopt);
    let exact = s
        .exact_derivatives
        .filter(|_| stage.problem.constraint_counts().total() > 0)
        .filter(|_| stage.problem.derivative_pattern().is_some());
    let step = match (gradients, exact) {
        (true, Some(cost)) => 1 + cost,
        (true, None) => stage.problem.dimension() as u64 + 1,
        (false, _) => 1,
    };
    let mut left = stage.budget;
    let mut out: Vec<LocalStart> = Vec::new();
    // A quasi-Newton model needs about one step per coordinate to form:
    // no more starts than the budget gives that many steps each.
    let per_start = step.saturating_mul(stage.problem.dimension() as u64 + 1);
    let affordable = usize::try_from(stage.budget / per_start.max(1)).unwrap_or(usize::MAX);
    let count = stage.starts.len().min(affordable.max(1));
    let mut best: Option<(Vec<f64>, Evaluation)> = None;
    // Whether the last start that ended at the best point settled.
    let mut settled_at_best = false;
    let keep = |best: &mut Option<(Vec<f64>, Evaluation)>, x: &[f64], e: Evaluation| {
        if best
            .as_ref()
            .is_none_or(|(_, b)| stage.ranking.is_better(&e, b))
        {
            *best = Some((x.to_vec(), e));
        }
    };
    for (x, e) in &stage.starts {
        keep(&mut best, x, *e);
    }
    // Whether a start ended where the stage's best is (having found it or
    // not): its solver's state is the one a restart from the best inherits.
    let ends_at_best = |best: &Option<(Vec<f64>, Evaluation)>, start: &LocalStart| {
        best.as_ref()
            .is_some_and(|(_, b)| !stage.ranking.is_better(b, &start.to))
    };
    let one =
        |x0: &[f64], e0: Evaluation, (share, margin): (u64, f64), sink: &mut dyn StageSink| {
            let mut tracker = Tracker::new(
                stage.problem,
                s,
                stage.ranking,
                stage.parallelism,
                gradients,
                (share, margin),
                (x0, e0),
                sink,
            );
            let solver_stop = match s.solver {
                LocalSolver::Slsqp => slsqp(&mut tracker, x0),
                LocalSolver::Cobyla { initial_step } => cobyla(&mut tracker, x0, initial_step),
                #[cfg(feature = "ipopt")]
                LocalSolver::Ipopt => {
                    let limit = solver_limit(&tracker);
                    super::ipopt::solve(&mut tracker, x0, limit)
                }
                // Refused when the settings were validated.
                #[cfg(not(feature = "ipopt"))]
                LocalSolver::Ipopt => {
                    LocalStop::SolverFailed("IPOPT needs the crate's ipopt feature".into())
                }
            };
            LocalStart {
                from: e0,
                to: tracker.best.1,
                point: tracker.best.0.clone(),
                evaluations: tracker.spent,
                steps: tracker.steps,
                stop: tracker.stop.clone().unwrap_or(solver_stop),
                solver_constraints: tracker.columns(),
                margin,
                rows_without_margin: tracker.unshifted(),
            }
        };
    let share = stage.budget / count as u64;
    // Whether the run's observer asked to stop.
    let mut stopped = false;
    let mut finish = |start: LocalStart,
                      left: &mut u64,
                      best: &mut Option<(Vec<f64>, Evaluation)>,
                      settled_at_best: &mut bool| {
        *left -= start.evaluations;
        keep(best, &start.point, start.to);
        if ends_at_best(best, &start) {
            *settled_at_best = settled(&start.stop);
        }
        out.push(start);
    };
    if share >= step && count == 1 {
        // One start reports each step to the run as it is made, so that
        // the observer sees it and can end the start.
        let (x0, e0) = &stage.starts[0];
        let start = one(x0, *e0, (share, s.margin), sink);
        stopped = start.stop == LocalStop::ObserverStop;
        finish(start, &mut left, &mut best, &mut settled_at_best);
    } else if share >= step {
        // Several starts reach the run one after another, each whole: the
        // observer sees their steps then, and a stop ends the stage before
        // the next start, on one thread or many alike.
        let buffered = |(x0, e0): &(Vec<f64>, Evaluation)| {
            let mut buffer = Buffer::new(stage.ranking);
            let start = one(x0, *e0, (share, s.margin), &mut buffer);
            (start, buffer)
        };
        let starts = &stage.starts[..count];
        if stage.parallelism.spreads_jobs() {
            for (start, buffer) in map_in_order(true, starts, buffered) {
                if stopped {
                    break;
                }
                stopped = buffer.replay(sink);
                finish(start, &mut left, &mut best, &mut settled_at_best);
            }
        } else {
            for x in starts {
                if stopped {
                    break;
                }
                let (start, buffer) = buffered(x);
                stopped = buffer.replay(sink);
                finish(start, &mut left, &mut best, &mut settled_at_best);
            }
        }
    }
    let floor = s.margin * MARGIN_FLOOR;
    let mut margin = s.margin;
    // Restarts need room for a few steps, and end when one fails to
    // improve significantly (a neighbour a difference step away that is
    // better by rounding does not count), or after `s.restarts`.
    for _ in 0..s.restarts {
        if stopped || left < RESTART_STEPS * step {
            break;
        }
        let Some((x0, e0)) = best.clone() else { break };
        let polish = s.polish && settled_at_best && margin > floor;
        if polish {
            margin = (margin * MARGIN_SHRINK).max(floor);
        }
        let start = one(&x0, e0, (left, margin), sink);
        let improved = significant(stage.ranking, &start.to, &e0, s.tolerance);
        stopped = start.stop == LocalStop::ObserverStop;
        finish(start, &mut left, &mut best, &mut settled_at_best);
        // A polishing restart that gained nothing may still be followed
        // by one with a smaller margin.
        let shrink_again = polish && margin > floor;
        if !(improved || shrink_again) {
            break;
        }
    }
    out
}

/// One start's evaluations, held until the start is over, so that starts
/// can run side by side and still reach the run in start order: the
/// run's count, history and best come out the same on any number of
/// threads.
///
/// A point is kept only where its evaluation beat every earlier one of the
/// start (by the run's own [`offer`]): the run's best, when this start's
/// records are replayed, is at least as good as each of them, so a record
/// that did not beat them cannot beat it either, and is only counted.
pub(crate) struct Buffer {
    ranking: Ranking,
    best: Evaluation,
    best_point: Vec<f64>,
    entries: Vec<Entry>,
}

enum Entry {
    /// An evaluation, with its point where it could become the best.
    Record(EvaluationResult, Option<Vec<f64>>),
    /// The end of a solver step.
    Step,
}

impl Buffer {
    pub(crate) fn new(ranking: Ranking) -> Self {
        Buffer {
            ranking,
            best: Evaluation::WORST,
            best_point: Vec::new(),
            entries: Vec::new(),
        }
    }

    /// Hands every entry to `sink`, in order (the evaluations were made:
    /// all count); whether the sink asked to stop at one of its steps.
    pub(crate) fn replay(self, sink: &mut dyn StageSink) -> bool {
        let mut stop = false;
        for entry in self.entries {
            match entry {
                Entry::Record(result, Some(x)) => sink.record(&x, &result),
                Entry::Record(result, None) => sink.count(&result),
                Entry::Step => stop |= sink.step() == Control::Stop,
            }
        }
        stop
    }
}

impl StageSink for Buffer {
    fn record(&mut self, x: &[f64], result: &EvaluationResult) {
        let e = admit(result, &mut 0);
        let better = offer(self.ranking, (&mut self.best, &mut self.best_point), e, x);
        self.entries
            .push(Entry::Record(result.clone(), better.then(|| x.to_vec())));
    }

    fn count(&mut self, result: &EvaluationResult) {
        self.entries.push(Entry::Record(result.clone(), None));
    }

    fn step(&mut self) -> Control {
        self.entries.push(Entry::Step);
        Control::Continue
    }
}

/// Fewest solver steps the budget must still pay for to restart.
const RESTART_STEPS: u64 = 10;

/// Whether a start ended with its solver sitting still: converged, no
/// progress within rounding, or none for the stall limit.
fn settled(stop: &LocalStop) -> bool {
    matches!(
        stop,
        LocalStop::Converged | LocalStop::RoundoffLimited | LocalStop::Stalled
    )
}

/// What a polishing restart multiplies the margin by.
const MARGIN_SHRINK: f64 = 1e-3;

/// The smallest margin a polishing restart asks for, as a fraction of the
/// settings' margin.
const MARGIN_FLOOR: f64 = 1e-6;

/// What SLSQP's own status means, when the tracker did not end the start
/// first.
fn slsqp_reason(status: Result<kraft::SuccessStatus, kraft::FailStatus>) -> LocalStop {
    use kraft::SuccessStatus as S;
    match status {
        Ok(S::MaxEvalReached) => LocalStop::BudgetExhausted,
        Ok(S::Success | S::StopValReached | S::FtolReached | S::XtolReached) => {
            LocalStop::Converged
        }
        Ok(other) => LocalStop::SolverFailed(format!("{other:?}")),
        Err(kraft::FailStatus::RoundoffLimited) => LocalStop::RoundoffLimited,
        Err(failure) => LocalStop::SolverFailed(format!("{failure:?}")),
    }
}

/// What COBYLA's own status means, as [`slsqp_reason`].
fn cobyla_reason(status: Result<cobyla::SuccessStatus, cobyla::FailStatus>) -> LocalStop {
    use cobyla::SuccessStatus as S;
    match status {
        Ok(S::MaxEvalReached) => LocalStop::BudgetExhausted,
        Ok(S::Success | S::StopValReached | S::FtolReached | S::XtolReached) => {
            LocalStop::Converged
        }
        Ok(other) => LocalStop::SolverFailed(format!("{other:?}")),
        Err(cobyla::FailStatus::RoundoffLimited) => LocalStop::RoundoffLimited,
        Err(failure) => LocalStop::SolverFailed(format!("{failure:?}")),
    }
}

type Callback<'c> = Box<dyn Fn(&[f64], Option<&mut [f64]>, &mut ()) -> f64 + 'c>;

fn slsqp(tracker: &mut Tracker<'_>, x0: &[f64]) -> LocalStop {
    let u0 = tracker.to_unit(x0);
    tracker.screen_at(&u0);
    let n = u0.len();
    let columns = tracker.columns();
    let max_steps = solver_limit(tracker);
    let cell = RefCell::new(tracker);
    let objective =
        |u: &[f64], g: Option<&mut [f64]>, _: &mut ()| -> f64 { cell.borrow_mut().objective(u, g) };
    let constraints: Vec<Callback<'_>> = (0..columns)
        .map(|i| {
            let cell = &cell;
            Box::new(move |u: &[f64], g: Option<&mut [f64]>, _: &mut ()| {
                cell.borrow_mut().constraint(u, i, g)
            }) as Callback<'_>
        })
        .collect();
    let bounds = vec![(0.0, 1.0); n];
    let tols = kraft::StopTols {
        ftol_rel: cell.borrow().tolerance(),
        ..Default::default()
    };
    let outcome = kraft::minimize(
        objective,
        &u0,
        &bounds,
        &constraints,
        (),
        max_steps.saturating_add(2),
        Some(tols),
        Some(&mut kraft::WorkingSet::default()),
    );
    slsqp_reason(outcome.map(|(s, _, _)| s).map_err(|(s, _, _)| s))
}

type PlainCallback<'c> = Box<dyn Fn(&[f64], &mut ()) -> f64 + 'c>;

fn cobyla(tracker: &mut Tracker<'_>, x0: &[f64], initial_step: f64) -> LocalStop {
    let u0 = tracker.to_unit(x0);
    tracker.screen_at(&u0);
    let n = u0.len();
    let columns = tracker.columns();
    let max_steps = solver_limit(tracker);
    let cell = RefCell::new(tracker);
    let objective = |u: &[f64], _: &mut ()| -> f64 { cell.borrow_mut().objective(u, None) };
    // COBYLA's constraints hold when they are >= 0.
    let constraints: Vec<PlainCallback<'_>> = (0..columns)
        .map(|i| {
            let cell = &cell;
            Box::new(move |u: &[f64], _: &mut ()| -cell.borrow_mut().constraint(u, i, None))
                as PlainCallback<'_>
        })
        .collect();
    let bounds = vec![(0.0, 1.0); n];
    let tols = cobyla::StopTols {
        ftol_rel: cell.borrow().tolerance(),
        ..Default::default()
    };
    let outcome = cobyla::minimize(
        objective,
        &u0,
        &bounds,
        &constraints,
        (),
        max_steps.saturating_add(2),
        cobyla::RhoBeg::All(initial_step),
        Some(tols),
    );
    cobyla_reason(outcome.map(|(s, _, _)| s).map_err(|(s, _, _)| s))
}

/// The solver's own evaluation limit. The budget ends a start in the
/// tracker; this limit only has to lie beyond it: four times the steps the
/// budget pays for, since points the solver revisits, failed points and a
/// finished start's calls cost nothing. The solvers keep it in an `i32`,
/// where a larger value would wrap.
fn solver_limit(tracker: &Tracker<'_>) -> usize {
    let steps = (tracker.budget_left() / tracker.step_cost()).saturating_mul(4);
    usize::try_from(steps.min(i32::MAX as u64 - 2)).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::EvaluationFailure;
    use proptest::prelude::*;

    /// A sink with the run's own rules.
    #[derive(Debug, PartialEq)]
    struct Direct {
        ranking: Ranking,
        evaluations: u64,
        invalid: u64,
        steps: Vec<(u64, u64)>,
        best: Evaluation,
        best_point: Vec<f64>,
    }

    impl StageSink for Direct {
        fn record(&mut self, x: &[f64], result: &EvaluationResult) {
            self.evaluations += 1;
            let e = admit(result, &mut self.invalid);
            offer(self.ranking, (&mut self.best, &mut self.best_point), e, x);
        }
        fn count(&mut self, result: &EvaluationResult) {
            self.evaluations += 1;
            admit(result, &mut self.invalid);
        }
        fn step(&mut self) -> Control {
            self.steps
                .push((self.evaluations, self.best.objective.to_bits()));
            Control::Continue
        }
    }

    fn result() -> impl Strategy<Value = EvaluationResult> {
        // Few distinct values, so that ties are common.
        prop_oneof![
            6 => (0u8..6, 0u8..3).prop_map(|(f, v)| Ok(Evaluation::new(f64::from(f), f64::from(v)))),
            1 => Just(Ok(Evaluation::new(f64::NAN, 0.0))),
            1 => Just(Err(EvaluationFailure::new("failed"))),
        ]
    }

    proptest! {
        /// Records replayed from a buffer leave the run exactly as the
        /// same records handed to it directly: count, invalid results,
        /// history and the best with its point, whatever the run's best
        /// was before and under either ranking.
        #[test]
        fn a_buffer_replays_to_the_same_run(
            records in prop::collection::vec((result(), any::<bool>()), 0..60),
            before in prop::option::of((0u8..6, 0u8..3)),
            feasibility in any::<bool>(),
        ) {
            let ranking = if feasibility { Ranking::Feasibility } else { Ranking::Penalty };
            let fresh = || Direct {
                ranking,
                evaluations: 0,
                invalid: 0,
                steps: Vec::new(),
                best: before.map_or(Evaluation::WORST, |(f, v)| Evaluation::new(f64::from(f), f64::from(v))),
                best_point: before.map_or(Vec::new(), |_| vec![-1.0]),
            };
            let (mut direct, mut replayed) = (fresh(), fresh());
            let mut buffer = Buffer::new(ranking);
            for (i, (r, step)) in records.iter().enumerate() {
                let x = [i as f64];
                direct.record(&x, r);
                buffer.record(&x, r);
                if *step {
                    let _ = direct.step();
                    let _ = buffer.step();
                }
            }
            buffer.replay(&mut replayed);
            prop_assert_eq!(direct, replayed);
        }
    }
}
