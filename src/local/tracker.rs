//! The problem as a local solver sees it: in the unit box, with the
//! constraints shifted by the margin, each visited point evaluated once
//! (with its finite-difference neighbours, as one batch) and recorded in
//! the run.

use std::time::Instant;

use crate::parallel::{AUTO_PARALLEL_BATCH_TIME, Parallelism, evaluate_rows_with_constraints};
use crate::problem::{ConstraintCounts, Evaluation, EvaluationResult, Problem};
use crate::ranking::Ranking;

use crate::run::{Control, LocalStop, StageSink};

use super::LocalSearch;
use super::unit_box::{from_unit, to_unit};

mod derivatives;

/// Failed points in a row after which a start ends.
const MAX_FAILURES: usize = 10;

/// What each constraint reads at a failed point, beyond its value at the
/// last good one.
const FAILED_VIOLATION: f64 = 1e3;

/// One start's view of the problem.
pub(crate) struct Tracker<'a> {
    problem: &'a dyn Problem,
    settings: &'a LocalSearch,
    ranking: Ranking,
    /// Whether to evaluate on threads; `None` until the first batch has
    /// been timed, under [`Parallelism::Auto`].
    use_threads: Option<bool>,
    gradients: bool,
    /// The problem's derivatives, when SLSQP takes them from it: their
    /// pattern and the evaluations one call is counted as.
    exact: Option<(crate::Sparsity, u64)>,
    counts: ConstraintCounts,
    /// The margin the inequality rows are shifted by, in their scaled
    /// units ([`LocalSearch::margin`], smaller on a polishing restart).
    margin: f64,
    /// Each inequality row's own shift: the margin, except on a row that
    /// reads exactly 0 at the start (a row written as `max(0, ...)`, which
    /// can never hold with a margin); `None` until the start is evaluated.
    shifts: Option<Vec<f64>>,
    /// The problem's scale of each row, inequalities then equalities
    /// ([`Problem::constraint_scales`]; 1 when it has none).
    scales: Vec<f64>,
    budget: u64,
    pub(crate) spent: u64,
    sink: &'a mut dyn StageSink,
    objective_scale: f64,
    /// The last point evaluated, in the unit box, and the solver's values
    /// there: objective, gradient, constraints (`<= 0` holds), Jacobian
    /// (row after row).
    at: Vec<f64>,
    have: bool,
    f: f64,
    gradient: Vec<f64>,
    c: Vec<f64>,
    jacobian: Vec<f64>,
    pub(crate) stop: Option<LocalStop>,
    /// Failed points in a row (a simulation that stopped, a NaN).
    failures: usize,
    pub(crate) best: (Vec<f64>, Evaluation),
    since_progress: usize,
    /// Whether derivatives wait until the solver asks for them at a point
    /// (an interior-point method's line search asks for values only).
    lazy: bool,
    /// A lazy start's last row, until its derivatives are formed there
    /// (`None` once they are, or when the point failed).
    base_row: Option<(EvaluationResult, Vec<f64>)>,
    /// Steps without progress after which the start ends
    /// ([`LocalSearch::stall`], unless the solver has its own test).
    stall_limit: usize,
    /// The solver's points not dominated in (objective, largest violation)
    /// by another: its progress while its iterates are still infeasible,
    /// which the best point does not show (a filter, as filter SQP methods
    /// keep).
    front: Vec<(f64, f64)>,
    pub(crate) steps: usize,
    /// Whether the run's observer asked to stop at a step of this start.
    observer_stop: bool,
    points: Vec<f64>,
    /// The columns the solver sees one by one, when constraints are
    /// screened; the others reach it as one more column, their maximum.
    screen: Option<Screen>,
}

/// Which constraint columns a screened start passes on.
struct Screen {
    kept: Vec<usize>,
    merged: Vec<usize>,
}

impl Screen {
    /// The solver's columns from all of them: the kept ones, then the
    /// maximum of the merged ones.
    fn project(&self, all: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = self.kept.iter().map(|&i| all[i]).collect();
        out.push(
            self.merged
                .iter()
                .fold(f64::NEG_INFINITY, |m, &i| m.max(all[i])),
        );
        out
    }
}

impl<'a> Tracker<'a> {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        problem: &'a dyn Problem,
        settings: &'a LocalSearch,
        ranking: Ranking,
        parallelism: Parallelism,
        gradients: bool,
        (budget, margin): (u64, f64),
        start: (&[f64], Evaluation),
        sink: &'a mut dyn StageSink,
    ) -> Self {
        let n = problem.dimension();
        let counts = problem.constraint_counts();
        // Of the right length and positive: the stage refused the problem
        // before the run's first evaluation otherwise.
        let scales = match problem.constraint_scales() {
            Some(scales) if scales.len() == counts.total() => scales.to_vec(),
            _ => vec![1.0; counts.total()],
        };
        let columns = counts.inequality + 2 * counts.equality;
        let f0 = Self::value(counts, &start.1);
        Tracker {
            problem,
            settings,
            ranking,
            use_threads: parallelism.threads_chosen(),
            gradients,
            exact: settings
                .exact_derivatives
                .filter(|_| gradients && counts.total() > 0)
                .and_then(|cost| {
                    crate::derivatives::checked_pattern(problem)
                        .ok()
                        .map(|p| (p, cost))
                }),
            counts,
            margin,
            shifts: None,
            scales,
            budget,
            spent: 0,
            sink,
            objective_scale: if f0.is_finite() {
                f0.abs().max(1.0)
            } else {
                1.0
            },
            at: Vec::new(),
            have: false,
            f: 0.0,
            gradient: vec![0.0; n],
            c: vec![1.0; columns],
            jacobian: vec![0.0; columns * n],
            stop: None,
            failures: 0,
            best: (start.0.to_vec(), start.1),
            since_progress: 0,
            stall_limit: settings.stall,
            lazy: false,
            base_row: None,
            front: Vec::new(),
            steps: 0,
            observer_stop: false,
            points: Vec::new(),
            screen: None,
        }
    }

    /// Evaluates the start `u0` (with its neighbours) and, when the
    /// settings screen constraints, merges the inequalities that hold by
    /// more than the slack there into one column, their maximum, for the
    /// rest of the start. Call it before asking for
    /// [`columns`](Tracker::columns); the solver's first request for `u0`
    /// then costs nothing more.
    pub(crate) fn screen_at(&mut self, u0: &[f64]) {
        let Some(slack) = self.settings.screen else {
            return;
        };
        if self.counts.inequality == 0 {
            return;
        }
        self.update(u0);
        self.derive();
        if self.stop.is_some() || self.failures > 0 || !self.have {
            return;
        }
        let (kept, merged): (Vec<usize>, Vec<usize>) =
            (0..self.c.len()).partition(|&i| i >= self.counts.inequality || self.c[i] > -slack);
        // One merged column in place of one saves nothing.
        if merged.len() < 2 {
            return;
        }
        let n = self.problem.dimension();
        // At the start the maximum's slope is that of the column that
        // attains it; afterwards the differences of the maximum itself.
        let top = merged
            .iter()
            .copied()
            .fold(merged[0], |t, i| if self.c[i] > self.c[t] { i } else { t });
        let mut jacobian = Vec::with_capacity((kept.len() + 1) * n);
        for &i in kept.iter().chain(std::iter::once(&top)) {
            jacobian.extend_from_slice(&self.jacobian[i * n..(i + 1) * n]);
        }
        let screen = Screen { kept, merged };
        self.c = screen.project(&self.c);
        self.jacobian = jacobian;
        self.screen = Some(screen);
    }

    /// Lets the solver run without the stall limit: an interior-point
    /// method first moves away from a start on the constraints' boundary
    /// and ends by its own convergence test.
    #[cfg(feature = "ipopt")]
    pub(crate) fn without_stall_limit(&mut self) {
        self.stall_limit = usize::MAX;
    }

    /// Forms derivatives only where the solver asks for them, each point
    /// costing one evaluation and its derivatives the rest of a step.
    #[cfg(feature = "ipopt")]
    pub(crate) fn lazy_derivatives(&mut self) {
        self.lazy = true;
    }

    /// The solver's rows' nonzero entries `(row, column)`, row by row,
    /// when the problem declares its pattern and no rows are merged: each
    /// inequality as the problem's row, each equality twice. `None`: dense.
    #[cfg(feature = "ipopt")]
    pub(crate) fn solver_pattern(&self) -> Option<Vec<(usize, usize)>> {
        if self.screen.is_some() {
            return None;
        }
        let pattern = crate::derivatives::checked_pattern(self.problem).ok()?;
        let ineq = self.counts.inequality;
        let mut entries = Vec::with_capacity(pattern.len() + pattern.len() / 2);
        let mut by_row: Vec<Vec<usize>> = vec![Vec::new(); pattern.rows()];
        for &(r, c) in pattern.entries() {
            by_row[r].push(c);
        }
        for (r, columns) in by_row.iter().enumerate() {
            let rows = if r < ineq {
                vec![r]
            } else {
                let e = ineq + 2 * (r - ineq);
                vec![e, e + 1]
            };
            for row in rows {
                entries.extend(columns.iter().map(|&c| (row, c)));
            }
        }
        Some(entries)
    }

    /// Evaluates on the calling thread only. A solver that holds a lock
    /// while it calls back must not wait inside rayon: a waiting thread
    /// may steal another start's job, which would then wait for the lock
    /// that thread already holds.
    #[cfg(feature = "ipopt")]
    pub(crate) fn serial(&mut self) {
        self.use_threads = Some(false);
    }

    /// Number of constraints the solver sees (each equality as two).
    pub(crate) fn columns(&self) -> usize {
        self.c.len()
    }

    /// Evaluations this start may still spend.
    pub(crate) fn budget_left(&self) -> u64 {
        self.budget.saturating_sub(self.spent)
    }

    /// The relative tolerance the solver's own convergence test uses.
    pub(crate) fn tolerance(&self) -> f64 {
        self.settings.tolerance
    }

    /// Evaluations one solver step costs.
    pub(crate) fn step_cost(&self) -> u64 {
        if let Some((_, cost)) = &self.exact {
            1 + cost
        } else if self.gradients {
            self.problem.dimension() as u64 + 1
        } else {
            1
        }
    }

    /// What the solver minimises: the objective when the problem reports
    /// its constraints one by one, else the penalised value.
    fn value(counts: ConstraintCounts, e: &Evaluation) -> f64 {
        if counts.total() > 0 {
            e.objective
        } else {
            e.penalized()
        }
    }

    /// The unit-box point `u` in the problem's coordinates.
    pub(crate) fn to_problem(&self, u: &[f64], x: &mut Vec<f64>) {
        from_unit(self.problem.bounds(), u, x);
    }

    /// `x` in the unit box.
    pub(crate) fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        to_unit(self.problem.bounds(), x)
    }

    /// The solver's objective at `u`, writing its gradient when asked.
    pub(crate) fn objective(&mut self, u: &[f64], gradient: Option<&mut [f64]>) -> f64 {
        self.update(u);
        if let Some(g) = gradient {
            self.derive();
            g.copy_from_slice(&self.gradient);
        }
        self.f
    }

    /// The solver's constraint `i` at `u` (holds when `<= 0`), writing its
    /// gradient when asked.
    pub(crate) fn constraint(&mut self, u: &[f64], i: usize, gradient: Option<&mut [f64]>) -> f64 {
        self.update(u);
        if let Some(g) = gradient {
            self.derive();
            let n = g.len();
            g.copy_from_slice(&self.jacobian[i * n..(i + 1) * n]);
        }
        self.c[i]
    }

    /// Ends the start: the values stay those of the last point and every
    /// gradient becomes zero, so that the solver sees no way to go and
    /// stops without spending another evaluation.
    fn freeze(&mut self, reason: LocalStop) {
        if self.stop.is_none() {
            self.stop = Some(reason);
        }
        self.gradient.fill(0.0);
        self.jacobian.fill(0.0);
    }

    /// Evaluates `u` (and its neighbours) unless it is the last point, the
    /// start has ended or the budget cannot pay for it; ends the start
    /// when the run's observer asked to stop at its step.
    fn update(&mut self, u: &[f64]) {
        self.evaluate_at(u);
        if self.observer_stop {
            self.freeze(LocalStop::ObserverStop);
        }
    }

    /// [`update`](Self::update)'s work.
    fn evaluate_at(&mut self, u: &[f64]) {
        if self.stop.is_some() || (self.have && self.at.as_slice() == u) {
            return;
        }
        // A solver that has failed may ask for NaN: the problem is never
        // handed a point that is not a number.
        if u.iter().any(|v| !v.is_finite()) {
            self.freeze(LocalStop::SolverFailed(
                "the solver asked for a point that is not finite".into(),
            ));
            return;
        }
        // A lazy start pays for a point's derivatives only when the solver
        // asks for them there.
        let cost = if self.lazy { 1 } else { self.step_cost() };
        if self.budget.saturating_sub(self.spent) < cost {
            self.freeze(LocalStop::BudgetExhausted);
            return;
        }
        let n = self.problem.dimension();
        let mut x = Vec::with_capacity(n);
        self.to_problem(u, &mut x);
        self.points.clear();
        self.points.extend_from_slice(&x);
        let differences = self.gradients && self.exact.is_none() && !self.lazy;
        let du = if differences {
            self.push_neighbours(u, &x)
        } else {
            Vec::new()
        };
        // The point first, on its own: a point the solver cannot use (a
        // line-search step too far) then costs one evaluation, not a
        // gradient's worth.
        let mut rows = self.evaluate(0, 1);
        if self.shifts.is_none() {
            self.shifts = self.start_shifts(&rows[0]);
        }
        let base = self.solver_values(&rows[0]);
        if base.is_some() && differences {
            rows.extend(self.evaluate(1, n + 1));
        }
        for (x, (result, _)) in self.points.chunks(n).zip(&rows) {
            self.sink.record(x, result);
        }
        self.observer_stop |= self.sink.step() == Control::Stop;
        self.spent += rows.len() as u64;
        self.steps += 1;

        let mut improved = self.rank(&rows);
        if let Some((f, c)) = &base {
            improved |= self.solver_progress(*f, c);
        }
        self.since_progress = if improved { 0 } else { self.since_progress + 1 };

        self.at.clear();
        self.at.extend_from_slice(u);
        let Some(base) = base else {
            // Tell the solver the point is much worse than the last good
            // one, so that its line search steps back; the gradients stay
            // those of the last good point.
            self.failures += 1;
            if self.failures >= MAX_FAILURES || !self.have {
                self.freeze(LocalStop::EvaluationFailed);
            }
            self.f += 1.0;
            self.c
                .iter_mut()
                .for_each(|c| *c = c.max(0.0) + FAILED_VIOLATION);
            self.have = true;
            self.base_row = None;
            return;
        };
        self.failures = 0;
        self.have = true;
        (self.f, self.c) = base;
        if self.lazy {
            self.base_row = Some(rows.swap_remove(0));
        } else if !self.derivatives(&x, &rows, &du) {
            return;
        }
        if self.since_progress >= self.stall_limit {
            self.freeze(LocalStop::Stalled);
        }
    }

    /// Evaluates rows `from..to` of the points, on threads when it pays
    /// (timed on the first batch of neighbours under
    /// [`Parallelism::Auto`]).
    fn evaluate(&mut self, from: usize, to: usize) -> Vec<(EvaluationResult, Vec<f64>)> {
        let n = self.problem.dimension();
        let points = &self.points[from * n..to * n];
        // Rows after the first are its neighbours.
        let near = (from > 0).then(|| &self.points[..n]);
        if to - from == 1 {
            return evaluate_rows_with_constraints(self.problem, points, near, self.counts, false);
        }
        let clock = Instant::now();
        let threads = self.use_threads.unwrap_or(false);
        let rows = evaluate_rows_with_constraints(self.problem, points, near, self.counts, threads);
        if self.use_threads.is_none() {
            self.use_threads = Some(clock.elapsed() >= AUTO_PARALLEL_BATCH_TIME);
        }
        rows
    }

    /// The solver's objective and constraints from one evaluation, `None`
    /// when it failed or is not finite.
    fn solver_values(&self, row: &(EvaluationResult, Vec<f64>)) -> Option<(f64, Vec<f64>)> {
        let (Ok(e), raw) = row else { return None };
        if !e.is_valid() {
            return None;
        }
        let f = Self::value(self.counts, e) / self.objective_scale;
        let c = self.solver_rows(raw);
        if !(f.is_finite() && c.iter().all(|v| v.is_finite())) {
            return None;
        }
        Some(match &self.screen {
            Some(screen) => (f, screen.project(&c)),
            None => (f, c),
        })
    }

    /// The solver's rows from the problem's constraint values, before any
    /// screening: each inequality scaled and shifted (`g / s + shift`),
    /// each equality twice (`(h - tol) / s` and `(-h - tol) / s`).
    fn solver_rows(&self, raw: &[f64]) -> Vec<f64> {
        let (g, h) = raw.split_at(self.counts.inequality);
        let (gs, hs) = self.scales.split_at(self.counts.inequality);
        let tol = self.settings.equality_tolerance;
        let mut c = Vec::with_capacity(self.counts.inequality + 2 * self.counts.equality);
        match &self.shifts {
            Some(shifts) => c.extend(g.iter().zip(gs).zip(shifts).map(|((g, s), m)| g / s + m)),
            None => c.extend(g.iter().zip(gs).map(|(g, s)| g / s + self.margin)),
        }
        for (h, s) in h.iter().zip(hs) {
            c.push((h - tol) / s);
            c.push((-h - tol) / s);
        }
        c
    }

    /// Each inequality row's shift for this start, from the start's own
    /// values: the margin, or none on a row that reads exactly 0 (it
    /// cannot go below 0, and asking it to would fail the solver on a
    /// point that holds); `None` when the start did not evaluate.
    fn start_shifts(&self, row: &(EvaluationResult, Vec<f64>)) -> Option<Vec<f64>> {
        let (Ok(e), raw) = row else { return None };
        if !e.is_valid() {
            return None;
        }
        Some(
            raw[..self.counts.inequality]
                .iter()
                .map(|&g| if g == 0.0 { 0.0 } else { self.margin })
                .collect(),
        )
    }

    /// Inequality rows this start holds without the margin (they read
    /// exactly 0 where it began).
    pub(crate) fn unshifted(&self) -> usize {
        self.shifts.as_ref().map_or(0, |s| {
            s.iter().filter(|&&m| m == 0.0 && self.margin > 0.0).count()
        })
    }

    /// Whether the solver's point is new on its front: no earlier point
    /// has both an objective and a largest violation at most this one's
    /// (each within the tolerance, relative). Records it.
    fn solver_progress(&mut self, f: f64, c: &[f64]) -> bool {
        let tolerance = self.settings.tolerance;
        let violation = c.iter().fold(0.0f64, |m, &v| m.max(v));
        let slack = |v: f64| tolerance * v.abs().max(f64::MIN_POSITIVE);
        let dominated = self
            .front
            .iter()
            .any(|&(g, w)| g <= f + slack(f) && w <= violation + slack(violation));
        if !dominated {
            self.front.retain(|&(g, w)| !(f <= g && violation <= w));
            self.front.push((f, violation));
        }
        !dominated
    }

    /// Keeps the best of `rows` under the ranking; whether it improved on
    /// the start's best by more than the tolerance.
    fn rank(&mut self, rows: &[(EvaluationResult, Vec<f64>)]) -> bool {
        let n = self.problem.dimension();
        let before = self.best.1;
        for (x, (result, _)) in self.points.chunks(n).zip(rows) {
            if let Ok(e) = result
                && e.is_valid()
                && self.ranking.is_better(e, &self.best.1)
            {
                self.best = (x.to_vec(), *e);
            }
        }
        significant(self.ranking, &self.best.1, &before, self.settings.tolerance)
    }
}

/// Whether `new` beats `old` by more than `tolerance`, relative: a first
/// valid or feasible point always does; otherwise the decrease of the
/// ranked quantity (objective, violation or penalised value).
pub(crate) fn significant(
    ranking: Ranking,
    new: &Evaluation,
    old: &Evaluation,
    tolerance: f64,
) -> bool {
    if !ranking.is_better(new, old) {
        return false;
    }
    if !old.is_valid() {
        return true;
    }
    let drop = |a: f64, b: f64| b - a > tolerance * b.abs().max(f64::MIN_POSITIVE);
    match ranking {
        Ranking::Penalty => drop(new.penalized(), old.penalized()),
        Ranking::Feasibility | Ranking::Epsilon(_) => {
            match (new.is_feasible(), old.is_feasible()) {
                (true, false) => true,
                (true, true) => drop(new.objective, old.objective),
                _ => drop(new.violation, old.violation),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significance_is_relative_and_respects_the_ranking() {
        let r = Ranking::Feasibility;
        let f = Evaluation::feasible;
        assert!(significant(r, &f(0.9), &f(1.0), 1e-6));
        assert!(!significant(r, &f(1.0 - 1e-9), &f(1.0), 1e-6));
        assert!(!significant(r, &f(1.1), &f(1.0), 0.0));
        assert!(significant(r, &f(5.0), &Evaluation::new(0.0, 1.0), 1e-6));
        assert!(significant(r, &f(5.0), &Evaluation::WORST, 1e-6));
        assert!(significant(
            Ranking::Penalty,
            &Evaluation::new(1.0, 0.5),
            &f(2.0),
            1e-6
        ));
    }
}
