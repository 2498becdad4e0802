//! The part of a run every engine shares: evaluating populations (in
//! parallel where enabled), keeping the evaluation budget, tracking the
//! best point, checking termination and calling the observer.
//!
//! Engines are state machines that produce populations; the driver runs
//! them. All random draws happen in the engine, on one thread and in a
//! fixed order; only evaluation fans out, so results do not depend on the
//! thread count.

use std::time::Instant;

use crate::error::{Error, Result};
use crate::optimizer::{Control, Observer, Progress, Report, StopReason, Termination};
use crate::problem::{Evaluation, EvaluationResult, Problem};
use crate::ranking::Ranking;

use super::Parallelism;

/// Under [`Parallelism::Auto`], batches that take less than this on one
/// thread stay on one thread: waking rayon's workers and joining them costs
/// tens of microseconds a batch on this kind of machine.
const AUTO_PARALLEL_BATCH_TIME: std::time::Duration = std::time::Duration::from_micros(500);

pub(crate) struct Driver<'a> {
    problem: &'a dyn Problem,
    ranking: Ranking,
    termination: Termination,
    observer: &'a mut dyn Observer,
    use_threads: Option<bool>,
    dim: usize,
    evaluations: u64,
    invalid: u64,
    iterations: usize,
    best_point: Vec<f64>,
    best: Evaluation,
    history: Vec<Evaluation>,
    since_improvement: usize,
    improved: bool,
    start: Instant,
    results: Vec<EvaluationResult>,
}

impl<'a> Driver<'a> {
    pub(crate) fn new(
        problem: &'a dyn Problem,
        ranking: Ranking,
        termination: &Termination,
        observer: &'a mut dyn Observer,
        parallelism: Parallelism,
    ) -> Result<Self> {
        termination.validate()?;
        if termination.evaluation_limit() == Some(0) {
            return Err(Error::setting(
                "max_evaluations",
                0,
                "at least 1 evaluation",
            ));
        }
        let dim = problem.dimension();
        if dim == 0 {
            return Err(Error::ZeroDimension);
        }
        if problem.bounds().dimension() != dim {
            return Err(Error::LengthMismatch {
                what: "problem bounds",
                actual: problem.bounds().dimension(),
                expected: dim,
            });
        }
        Ok(Driver {
            problem,
            ranking,
            termination: *termination,
            observer,
            use_threads: match parallelism {
                Parallelism::Serial => Some(false),
                Parallelism::Parallel => Some(true),
                Parallelism::Auto => None,
            },
            dim,
            evaluations: 0,
            invalid: 0,
            iterations: 0,
            best_point: Vec::new(),
            best: Evaluation::WORST,
            history: Vec::new(),
            since_improvement: 0,
            improved: false,
            start: Instant::now(),
            results: Vec::new(),
        })
    }

    pub(crate) fn best_point(&self) -> &[f64] {
        &self.best_point
    }

    /// How far the run has gone, in [0, 1], by the tighter of the iteration
    /// and evaluation limits; `None` when neither is set.
    pub(crate) fn fraction_done(&self) -> Option<f64> {
        let by_iter = self.termination.iteration_limit().map(|n| {
            if n == 0 {
                1.0
            } else {
                self.iterations as f64 / n as f64
            }
        });
        let by_eval = self
            .termination
            .evaluation_limit()
            .map(|n| self.evaluations as f64 / n as f64);
        match (by_iter, by_eval) {
            (Some(a), Some(b)) => Some(a.max(b).min(1.0)),
            (Some(a), None) | (None, Some(a)) => Some(a.min(1.0)),
            (None, None) => None,
        }
    }

    /// Evaluates the rows of `points` into `out`, as far as the budget
    /// allows; rows past the budget get [`Evaluation::WORST`] without being
    /// evaluated. Failed and invalid results are counted and become
    /// `WORST`. Updates the best point. Returns how many rows were
    /// evaluated.
    pub(crate) fn evaluate(&mut self, points: &[f64], out: &mut [Evaluation]) -> usize {
        debug_assert_eq!(points.len(), out.len() * self.dim);
        let n = match self.termination.evaluation_limit() {
            Some(limit) => out
                .len()
                .min(usize::try_from(limit.saturating_sub(self.evaluations)).unwrap_or(usize::MAX)),
            None => out.len(),
        };
        let points = &points[..n * self.dim];
        self.results.clear();
        self.results.resize(n, Ok(Evaluation::WORST));
        match self.use_threads {
            Some(threads) => evaluate_rows(self.problem, points, &mut self.results, threads),
            None => {
                // Auto: time the first batch on this thread, then spread
                // later batches over threads only if one batch costs well
                // above what spreading it does. Either way each point gets
                // the same result, so the choice cannot change the run.
                let start = Instant::now();
                evaluate_rows(self.problem, points, &mut self.results, false);
                self.use_threads = Some(start.elapsed() >= AUTO_PARALLEL_BATCH_TIME);
            }
        }
        self.evaluations += n as u64;

        for (i, (result, slot)) in self.results.iter().zip(out.iter_mut()).enumerate() {
            let e = match result {
                Ok(e) if e.is_valid() => *e,
                _ => {
                    self.invalid += 1;
                    Evaluation::WORST
                }
            };
            *slot = e;
            if self.best_point.is_empty() || self.ranking.is_better(&e, &self.best) {
                self.improved = true;
                self.best = e;
                self.best_point.clear();
                self.best_point
                    .extend_from_slice(&points[i * self.dim..(i + 1) * self.dim]);
            }
        }
        for slot in &mut out[n..] {
            *slot = Evaluation::WORST;
        }
        n
    }

    /// Closes an iteration (iteration 0 is the initial population): records
    /// the best, calls the observer and says whether the run ends.
    pub(crate) fn end_iteration(&mut self, population: &[Evaluation]) -> Option<StopReason> {
        // Improvements inside the initial population are not "progress":
        // only iterations after it count towards the stall limit.
        if !self.history.is_empty() {
            self.iterations += 1;
            if self.improved {
                self.since_improvement = 0;
            } else {
                self.since_improvement += 1;
            }
        }
        self.improved = false;
        self.history.push(self.best);

        let reason = self.limit_reached();
        let (sum, count) = population
            .iter()
            .filter(|e| e.is_valid())
            .fold((0.0, 0usize), |(s, c), e| (s + e.penalized(), c + 1));
        let progress = Progress {
            iteration: self.iterations,
            evaluations: self.evaluations,
            best: self.best,
            best_point: &self.best_point,
            mean: if count > 0 {
                sum / count as f64
            } else {
                f64::NAN
            },
        };
        let control = self.observer.observe(&progress);
        reason.or(match control {
            Control::Stop => Some(StopReason::ObserverStop),
            Control::Continue => None,
        })
    }

    fn limit_reached(&self) -> Option<StopReason> {
        let t = &self.termination;
        if let Some(target) = t.target_value() {
            let reached = match self.ranking {
                Ranking::Penalty => self.best.is_valid() && self.best.penalized() <= target,
                Ranking::Feasibility => {
                    self.best.is_valid() && self.best.is_feasible() && self.best.objective <= target
                }
            };
            if reached {
                return Some(StopReason::TargetReached);
            }
        }
        if t.evaluation_limit().is_some_and(|n| self.evaluations >= n) {
            return Some(StopReason::MaxEvaluations);
        }
        if t.iteration_limit().is_some_and(|n| self.iterations >= n) {
            return Some(StopReason::MaxIterations);
        }
        if t.stall_limit().is_some_and(|k| self.since_improvement >= k) {
            return Some(StopReason::Stalled);
        }
        None
    }

    pub(crate) fn finish(self, stop_reason: StopReason) -> Report {
        Report {
            best_point: self.best_point,
            best: self.best,
            evaluations: self.evaluations,
            iterations: self.iterations,
            history: self.history,
            invalid_evaluations: self.invalid,
            stop_reason,
            elapsed: self.start.elapsed(),
        }
    }
}

/// Evaluates rows through the problem's batch evaluation, split into
/// slices over rayon's pool when `parallel` is set and the feature is on.
/// The split changes nothing but speed: each row gets what `evaluate`
/// gives it.
fn evaluate_rows(
    problem: &dyn Problem,
    points: &[f64],
    results: &mut [EvaluationResult],
    parallel: bool,
) {
    #[cfg(feature = "parallel")]
    if parallel && results.len() > 1 && rayon::current_num_threads() > 1 {
        use rayon::prelude::*;
        let dim = problem.dimension();
        // A few slices per thread balance uneven evaluation times without
        // paying rayon's overhead once per point.
        let per_slice = results
            .len()
            .div_ceil(4 * rayon::current_num_threads())
            .max(1);
        points
            .par_chunks(per_slice * dim)
            .zip(results.par_chunks_mut(per_slice))
            .for_each(|(p, r)| problem.evaluate_batch(p, r));
        return;
    }
    let _ = parallel;
    problem.evaluate_batch(points, results);
}
