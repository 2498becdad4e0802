//! The local stage: starts chosen, each handed to the solver with its part
//! of the budget.

use std::cell::RefCell;

use crate::parallel::Parallelism;
use crate::problem::{Evaluation, Problem};
use crate::ranking::Ranking;

use super::tracker::{Sink, Tracker, significant};
use super::{LocalSearch, LocalSolver, LocalStart, LocalStop};

/// What the stage needs from the run.
pub(crate) struct Stage<'a> {
    pub(crate) problem: &'a dyn Problem,
    pub(crate) settings: &'a LocalSearch,
    pub(crate) ranking: Ranking,
    pub(crate) parallelism: Parallelism,
    pub(crate) budget: u64,
    /// Where the starts begin, with their evaluations
    /// ([`starts::choose`](super::starts::choose)).
    pub(crate) starts: Vec<(Vec<f64>, Evaluation)>,
}

/// Runs the starts in turn, as many as the budget gives `dimension + 1`
/// solver steps each; each gets an equal part of what is left when it
/// begins, so that a start that ends early leaves more to the next.
/// Budget left after the last start goes to restarts from the best point
/// found (a fresh quasi-Newton model often moves on where the old one had
/// stalled), for as long as each restart improves it.
pub(crate) fn run_stage(stage: Stage<'_>, sink: &mut dyn Sink) -> Vec<LocalStart> {
    let s = stage.settings;
    let gradients = matches!(s.solver, LocalSolver::Slsqp);
    let step = if gradients {
        stage.problem.dimension() as u64 + 1
    } else {
        1
    };
    let mut left = stage.budget;
    let mut out: Vec<LocalStart> = Vec::new();
    // A quasi-Newton model needs about one step per coordinate to form:
    // no more starts than the budget gives that many steps each.
    let per_start = step.saturating_mul(stage.problem.dimension() as u64 + 1);
    let affordable = usize::try_from(stage.budget / per_start.max(1)).unwrap_or(usize::MAX);
    let count = stage.starts.len().min(affordable.max(1));
    let mut best: Option<(Vec<f64>, Evaluation)> = None;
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
    let one = |x0: &[f64], e0: Evaluation, share: u64, sink: &mut dyn Sink| {
        let mut tracker = Tracker::new(
            stage.problem,
            s,
            stage.ranking,
            stage.parallelism,
            gradients,
            share,
            (x0, e0),
            sink,
        );
        let solver_stop = match s.solver {
            LocalSolver::Slsqp => slsqp(&mut tracker, x0),
            LocalSolver::Cobyla { initial_step } => cobyla(&mut tracker, x0, initial_step),
        };
        LocalStart {
            from: e0,
            to: tracker.best.1,
            point: tracker.best.0.clone(),
            evaluations: tracker.spent,
            steps: tracker.steps,
            stop: tracker.stop.clone().unwrap_or(solver_stop),
            solver_constraints: tracker.columns(),
        }
    };
    for (k, (x0, e0)) in stage.starts.iter().take(count).enumerate() {
        let share = left / (count - k) as u64;
        if share < step {
            break;
        }
        let start = one(x0, *e0, share, sink);
        left -= start.evaluations;
        keep(&mut best, &start.point, start.to);
        out.push(start);
    }
    // Restarts need room for a few steps, and end when one fails to
    // improve significantly (a neighbour a difference step away that is
    // better by rounding does not count), or after `MAX_RESTARTS`.
    for _ in 0..MAX_RESTARTS {
        if left < RESTART_STEPS * step {
            break;
        }
        let Some((x0, e0)) = best.clone() else { break };
        let start = one(&x0, e0, left, sink);
        left -= start.evaluations;
        let improved = significant(stage.ranking, &start.to, &e0, s.tolerance);
        keep(&mut best, &start.point, start.to);
        out.push(start);
        if !improved {
            break;
        }
    }
    out
}

/// Fewest solver steps the budget must still pay for to restart.
const RESTART_STEPS: u64 = 10;

/// Most restarts after the chosen starts.
const MAX_RESTARTS: usize = 10;

/// What SLSQP's own status means, when the tracker did not end the start
/// first.
fn slsqp_reason(status: Result<slsqp::SuccessStatus, slsqp::FailStatus>) -> LocalStop {
    use slsqp::SuccessStatus as S;
    match status {
        Ok(S::MaxEvalReached) => LocalStop::BudgetExhausted,
        Ok(S::Success | S::StopValReached | S::FtolReached | S::XtolReached) => {
            LocalStop::Converged
        }
        Ok(other) => LocalStop::SolverFailed(format!("{other:?}")),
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
    let tols = slsqp::StopTols {
        ftol_rel: cell.borrow().tolerance(),
        ..Default::default()
    };
    let outcome = slsqp::minimize(
        objective,
        &u0,
        &bounds,
        &constraints,
        (),
        max_steps.saturating_add(2),
        Some(tols),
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
