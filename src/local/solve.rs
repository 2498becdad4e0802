//! The local stage: starts chosen, each handed to the solver with its part
//! of the budget.

use std::cell::RefCell;

use crate::parallel::Parallelism;
use crate::problem::{Evaluation, Problem};
use crate::ranking::Ranking;

use super::tracker::{Sink, Tracker};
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

/// Runs every start in turn; each gets an equal part of what is left when
/// it begins, so that a start that converges early leaves more to the
/// next.
pub(crate) fn run_stage(stage: Stage<'_>, sink: &mut dyn Sink) -> Vec<LocalStart> {
    let s = stage.settings;
    let chosen = stage.starts;
    let gradients = matches!(s.solver, LocalSolver::Slsqp);
    let step = if gradients {
        stage.problem.dimension() as u64 + 1
    } else {
        1
    };
    let mut left = stage.budget;
    let mut out = Vec::new();
    let count = chosen.len();
    for (k, (x0, e0)) in chosen.into_iter().enumerate() {
        let share = left / (count - k) as u64;
        if share < step {
            break;
        }
        let mut tracker = Tracker::new(
            stage.problem,
            s,
            stage.ranking,
            stage.parallelism,
            gradients,
            share,
            (&x0, e0),
            sink,
        );
        let solver_stop = match s.solver {
            LocalSolver::Slsqp => slsqp(&mut tracker, &x0),
            LocalSolver::Cobyla { initial_step } => cobyla(&mut tracker, &x0, initial_step),
        };
        left -= tracker.spent;
        out.push(LocalStart {
            from: e0,
            to: tracker.best.1,
            point: tracker.best.0.clone(),
            evaluations: tracker.spent,
            steps: tracker.steps,
            stop: tracker.stop.clone().unwrap_or(solver_stop),
        });
    }
    out
}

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
    let n = u0.len();
    let columns = tracker.columns();
    // The budget ends a start in the tracker; the solver's own limit only
    // has to be beyond it (each of its evaluations costs one step).
    let max_steps =
        usize::try_from(tracker_budget_steps(tracker).saturating_mul(4)).unwrap_or(usize::MAX / 2);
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
    let n = u0.len();
    let columns = tracker.columns();
    let max_steps =
        usize::try_from(tracker_budget_steps(tracker).saturating_mul(4)).unwrap_or(usize::MAX / 2);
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

/// How many steps the tracker's budget pays for.
fn tracker_budget_steps(tracker: &Tracker<'_>) -> u64 {
    tracker.budget_left() / tracker.step_cost()
}
