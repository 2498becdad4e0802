//! Monotonic basin hopping around any stage: perturb the best point, run
//! the stage again from there, keep the result if it is better, stop after
//! a number of failures in a row (pagmo's `mbh`; Leary, "Global
//! optimization on funneling landscapes", J. Global Optim. 18, 2000).

use rand::{RngExt, SeedableRng};

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::run::{Control, LocalStart, LocalStop, Stage, StageInput, StageSink};

use super::LocalSearch;
use super::refinements::{Refinements, check_share, share_of};

/// Monotonic basin hopping: a [`Stage`] that runs an inner stage (a
/// [`LocalSearch`] by default) from the run's best point, then again and
/// again from random perturbations of the best point found so far,
/// keeping a result only if it is strictly better, until
/// [`failures`](BasinHopping::failures) hops in a row have not improved
/// or the budget is spent.
///
/// The first refinement gets [`first_share`](BasinHopping::first_share)
/// of the stage's budget (it may start from several points, as the inner
/// stage chooses); every hop then gets
/// [`hop_share`](BasinHopping::hop_share) of it, from one perturbed
/// point. A perturbation moves each coordinate by a uniform draw in
/// `[-p, p]` times its range, `p` the
/// [`perturbation`](BasinHopping::perturbation), kept inside the bounds.
/// Its draws come from the run's stage seed, so a seed gives the same
/// hops on any number of threads.
///
/// ```
/// use hpsoga::{BasinHopping, LocalSearch, NoObserver, Problem, Pso, Run, RunOptions,
///              Termination, testfns::Rastrigin};
///
/// let problem = Rastrigin::new(4)?;
/// let hopping = BasinHopping::new(LocalSearch::new().budget_share(0.5)).perturbation(0.1);
/// let options = RunOptions::new(Termination::new().max_evaluations(20_000), 2).stage(hopping);
/// let report = Run::new(Pso::new().population(20), problem.bounds(), options)?
///     .minimize(&problem, &mut NoObserver)?;
/// assert!(report.evaluations <= 20_000);
/// assert!(report.local.as_ref().unwrap().starts.len() >= 2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub struct BasinHopping<S = LocalSearch> {
    inner: S,
    perturbation: f64,
    failures: usize,
    first_share: f64,
    hop_share: f64,
}

impl<S: Stage> BasinHopping<S> {
    /// Hops around `inner`, which also sets the stage's share of the run's
    /// budget: perturbations of 0.01 of each range (pagmo's default), at
    /// most 5 failures in a row, half the budget for the first
    /// refinement and a tenth for each hop.
    pub fn new(inner: S) -> Self {
        BasinHopping {
            inner,
            perturbation: 0.01,
            failures: 5,
            first_share: 0.5,
            hop_share: 0.1,
        }
    }

    /// Each coordinate's perturbation, as a fraction of its range, in
    /// `(0, 1]`.
    pub fn perturbation(mut self, fraction: f64) -> Self {
        self.perturbation = fraction;
        self
    }

    /// Hops in a row without improvement that end the stage (at least 1).
    pub fn failures(mut self, hops: usize) -> Self {
        self.failures = hops;
        self
    }

    /// The share of the stage's budget the first refinement gets, in
    /// `(0, 1]`.
    pub fn first_share(mut self, share: f64) -> Self {
        self.first_share = share;
        self
    }

    /// The share of the stage's budget each hop gets, in `(0, 1]`.
    pub fn hop_share(mut self, share: f64) -> Self {
        self.hop_share = share;
        self
    }

    /// The stage it hops around.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// A perturbation of `x`, inside the bounds, drawn from `rng`.
    fn perturb(&self, input: &StageInput<'_>, x: &[f64], rng: &mut SearchRng) -> Vec<f64> {
        let bounds = input.problem.bounds();
        x.iter()
            .zip(bounds.lower().iter().zip(bounds.upper()))
            .map(|(&v, (&lo, &hi))| {
                // Half the range first, so that a box as wide as f64 allows
                // does not overflow to infinity.
                let half = hi / 2.0 - lo / 2.0;
                let step = rng.random_range(-1.0..=1.0) * self.perturbation * half;
                (v + step + step).clamp(lo, hi)
            })
            .collect()
    }
}

impl<S: Stage> Stage for BasinHopping<S> {
    fn name(&self) -> &str {
        "basin hopping"
    }

    fn budget_share(&self) -> f64 {
        self.inner.budget_share()
    }

    fn validate(&self) -> Result<()> {
        check_share("perturbation", self.perturbation)?;
        check_share("first_share", self.first_share)?;
        check_share("hop_share", self.hop_share)?;
        if self.failures == 0 {
            return Err(Error::setting("failures", 0, "at least 1 hop"));
        }
        self.inner.validate()
    }

    fn check_problem(&self, problem: &dyn crate::Problem) -> Result<()> {
        self.inner.check_problem(problem)
    }

    fn run(&self, input: StageInput<'_>, sink: &mut dyn StageSink) -> Result<Vec<LocalStart>> {
        let mut rng = SearchRng::seed_from_u64(input.seed);
        let mut r = Refinements::first(&self.inner, input, self.first_share, sink)?;
        let stopped = r.stopped;
        let hop = share_of(input.budget, self.hop_share).max(1);
        let mut failures = 0;
        while !stopped && failures < self.failures && r.left > 1 && !r.best.0.is_empty() {
            let x = self.perturb(&input, &r.best.0, &mut rng);
            let result = input.problem.evaluate(&x);
            sink.record(&x, &result);
            let stop = sink.step() == Control::Stop;
            r.left -= 1;
            let e = crate::ranking::admit(&result, &mut 0);
            let budget = hop.min(r.left);
            let starts = self.inner.run(
                StageInput {
                    budget,
                    seed: rng.random(),
                    ..input
                }
                .with_start(&x, e),
                sink,
            )?;
            let improved = r.take(starts);
            failures = if improved { 0 } else { failures + 1 };
            if stop
                || r.starts
                    .last()
                    .is_some_and(|s| s.stop == LocalStop::ObserverStop)
            {
                break;
            }
        }
        Ok(r.starts)
    }
}
