//! [`Run::minimize`]: the loop that evaluates until the run ends, and the
//! run's [`Stage`](super::Stage) after its engine.

use std::time::Instant;

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::parallel::Evaluator;
use crate::population::PopulationView;
use crate::problem::{Evaluation, EvaluationResult, Problem};
use crate::ranking::{admit, offer};
use crate::termination::StopReason;

use super::{
    Control, IterationRecord, LocalReport, Observer, Phase, Progress, Report, Run, StageInput,
    StageSink,
};

impl<E: Engine> Run<E> {
    /// Evaluates with `problem` until the run ends, calling `observer`
    /// after every iteration (the initial population's included), runs the
    /// options' [`Stage`](super::Stage) if they have one, and
    /// returns the report. Evaluation runs where the options'
    /// [`Parallelism`](crate::Parallelism) says; the results do not depend on it.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] or [`Error::InvalidSetting`] when the
    /// problem's bounds are not the run's.
    pub fn minimize(
        &mut self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
    ) -> Result<Report> {
        self.minimize_until(problem, observer, &mut |_| Ok(()))?;
        self.refine_after(problem, observer)?;
        Ok(self.report())
    }

    /// The stage at the end of [`minimize`](Self::minimize): unless the
    /// observer stopped the run or its target was reached, it runs, and
    /// the observer sees the run once more.
    pub(crate) fn refine_after(
        &mut self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
    ) -> Result<()> {
        let wanted = !matches!(
            self.stop,
            Some(StopReason::ObserverStop | StopReason::TargetReached)
        );
        if wanted && self.options.stage.is_some() && self.local.is_none() {
            let clock = Instant::now();
            let before = self.elapsed;
            self.refine_observed(problem, observer)?;
            self.elapsed = before + clock.elapsed();
            // The run has ended either way; what the observer answers does
            // not matter any more.
            let _ = observer.observe(&self.progress());
        }
        Ok(())
    }

    /// Runs the options' [`Stage`](super::Stage) now, once the engine has
    /// ended (what [`minimize`](Self::minimize) does by itself; call it
    /// after an [`ask`](Self::ask)/[`tell`](Self::tell) loop of your own),
    /// and returns what it did. It spends what is left of the evaluation
    /// budget; every point it evaluates counts in the run's evaluations and
    /// history, and may become its best. Afterwards
    /// [`stop_reason`](Self::stop_reason) says what ended the run:
    /// [`StopReason::MaxEvaluations`] when the stage spent the budget (or
    /// its last start ended on its share of it),
    /// [`StopReason::StageEnded`] when it ended with some left; why the
    /// engine stopped is in [`LocalReport::engine_stop`], and each start's
    /// reason in [`LocalReport::starts`]. A second call returns the first
    /// call's report.
    ///
    /// ```
    /// use hpsoga::{De, LocalSearch, Problem, Run, RunOptions, StopReason, Termination};
    /// use hpsoga::testfns::Sphere;
    ///
    /// let sphere = Sphere::new(3)?;
    /// let options = RunOptions::new(Termination::new().max_evaluations(1_000), 1)
    ///     .stage(LocalSearch::new().budget_share(0.5));
    /// let mut run = Run::new(De::new().population(10), sphere.bounds(), options)?;
    /// while !run.is_finished() {
    ///     let results: Vec<_> = run.ask().chunks(3).map(|x| sphere.evaluate(x)).collect();
    ///     run.tell(&results)?;
    /// }
    /// assert_eq!(run.evaluations(), 500);
    /// let local = run.refine(&sphere)?;
    /// assert!(local.evaluations > 0 && local.evaluations <= 500);
    /// assert_eq!(local.engine_stop, Some(StopReason::MaxEvaluations));
    /// assert!(run.best().objective < 1e-8);
    /// // SLSQP converged on the sphere with budget left.
    /// assert!(run.evaluations() < 1_000);
    /// assert_eq!(run.stop_reason(), Some(StopReason::StageEnded));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] while the engine is still running,
    /// [`Error::InvalidSetting`] when the options have no stage or the
    /// problem is not the run's; the stage's own error, if it fails.
    pub fn refine(&mut self, problem: &dyn Problem) -> Result<&LocalReport> {
        self.refine_observed(problem, &mut super::NoObserver)
    }

    /// [`refine`](Self::refine), with `observer` called after every step
    /// of the stage (one point of a solver with its neighbours), as
    /// [`minimize`](Self::minimize) does: it sees the run's evaluations
    /// and best so far (and an empty population: the engine has ended),
    /// and [`Control::Stop`](super::Control::Stop) ends the stage, with
    /// [`StopReason::ObserverStop`]. A stage of several starts hands them
    /// to the run one after another, each whole (they run side by side),
    /// so a stop there takes effect before the next start.
    ///
    /// ```
    /// use hpsoga::{Control, De, LocalSearch, LocalStop, Problem, Progress, Run, RunOptions,
    ///              StopReason, Termination};
    /// use hpsoga::testfns::Rosenbrock;
    ///
    /// let problem = Rosenbrock::new(6)?;
    /// let options = RunOptions::new(Termination::new().max_evaluations(20_000), 1)
    ///     .stage(LocalSearch::new().starts(1).budget_share(0.9));
    /// let mut run = Run::new(De::new().population(10), problem.bounds(), options)?;
    /// while !run.is_finished() {
    ///     let results: Vec<_> = run.ask().chunks(6).map(|x| problem.evaluate(x)).collect();
    ///     run.tell(&results)?;
    /// }
    /// // Ten steps of the solver, then stop.
    /// let mut steps = 0;
    /// let mut observer = |_: &Progress| {
    ///     steps += 1;
    ///     if steps == 10 { Control::Stop } else { Control::Continue }
    /// };
    /// let local = run.refine_observed(&problem, &mut observer)?;
    /// assert_eq!(local.starts[0].stop, LocalStop::ObserverStop);
    /// assert_eq!(local.starts[0].steps, 10);
    /// assert_eq!(run.stop_reason(), Some(StopReason::ObserverStop));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`refine`](Self::refine).
    pub fn refine_observed(
        &mut self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
    ) -> Result<&LocalReport> {
        self.check_problem(problem)?;
        let Some(stage) = self.options.stage.clone() else {
            return Err(Error::setting(
                "stage",
                "none",
                "RunOptions::stage before the run starts",
            ));
        };
        if self.stop.is_none() {
            return Err(Error::OutOfOrder("refine before the engine has ended"));
        }
        if self.local.is_none() {
            let limit = self.options.termination.get_max_evaluations().unwrap_or(0);
            let engine_evaluations = self.evaluations;
            let best_point = self.best_point.clone();
            // The engine's memory is borrowed from the phase while the
            // sink borrows the counters beside it.
            let memory = match &self.phase {
                Phase::Initial(_) => PopulationView::new(self.bounds.dimension(), &[], &[]),
                Phase::Running(state) => self.engine.memory(state),
            };
            let input = StageInput {
                problem,
                ranking: self.options.ranking,
                parallelism: self.options.parallelism,
                budget: limit.saturating_sub(self.evaluations),
                best_point: &best_point,
                best: self.best,
                memory,
                seed: stage_seed(self.options.seed),
            };
            let mut sink = RunSink {
                ranking: self.options.ranking,
                evaluations: &mut self.evaluations,
                invalid: &mut self.invalid,
                iterations: &mut self.iterations,
                history: &mut self.history,
                best: &mut self.best,
                best_point: &mut self.best_point,
                observer,
                stopped: false,
                dimension: self.bounds.dimension(),
            };
            let starts = stage.get().run(input, &mut sink)?;
            let observer_stop = sink.stopped;
            // The budget ended the run if it is spent, or if the last
            // start ended on its share (what is left pays for no step).
            let spent = self.evaluations >= limit
                || starts
                    .last()
                    .is_some_and(|s| s.stop == super::LocalStop::BudgetExhausted);
            self.local = Some(LocalReport {
                evaluations: self.evaluations - engine_evaluations,
                engine_evaluations,
                starts,
                engine_stop: self.stop,
            });
            self.stop = Some(if observer_stop {
                StopReason::ObserverStop
            } else if spent {
                StopReason::MaxEvaluations
            } else {
                StopReason::StageEnded
            });
        }
        Ok(self.local.get_or_insert_with(LocalReport::default))
    }

    /// What the stage did, once it has run.
    pub fn local_report(&self) -> Option<&LocalReport> {
        self.local.as_ref()
    }

    /// The loop of [`minimize`](Self::minimize), with `after` called after
    /// each iteration's observer (checkpoints hook in here).
    pub(crate) fn minimize_until(
        &mut self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
        after: &mut dyn FnMut(&Self) -> Result<()>,
    ) -> Result<()> {
        self.check_problem(problem)?;
        let clock = Instant::now();
        let before = self.elapsed;
        let mut evaluator = Evaluator::new(self.options.parallelism);
        while !self.is_finished() {
            let results = evaluator.evaluate(problem, self.ask());
            // Cannot fail: the results are those of the rows just asked for.
            let told = self.tell(results);
            debug_assert!(told.is_ok());
            if observer.observe(&self.progress()) == Control::Stop {
                self.stop();
            }
            self.elapsed = before + clock.elapsed();
            after(self)?;
        }
        Ok(())
    }
}

/// The seed of a run's stage: the run's, through one SplitMix64 step, so
/// that the stage's draws are not the engine's first ones again.
pub(crate) fn stage_seed(seed: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The run's counters, best and history as the stage's sink (borrowed
/// field by field, so that the engine's memory can be read beside them),
/// and the run's observer, called at each step until it asks to stop.
struct RunSink<'r> {
    observer: &'r mut dyn Observer,
    stopped: bool,
    dimension: usize,
    ranking: crate::ranking::Ranking,
    evaluations: &'r mut u64,
    invalid: &'r mut u64,
    iterations: &'r mut usize,
    history: &'r mut Vec<IterationRecord>,
    best: &'r mut Evaluation,
    best_point: &'r mut Vec<f64>,
}

impl RunSink<'_> {
    /// Counts one evaluation (an invalid one as invalid); what it counts
    /// as.
    fn tally(&mut self, result: &EvaluationResult) -> Evaluation {
        *self.evaluations += 1;
        admit(result, self.invalid)
    }
}

impl StageSink for RunSink<'_> {
    fn record(&mut self, x: &[f64], result: &EvaluationResult) {
        let e = self.tally(result);
        offer(self.ranking, (self.best, self.best_point), e, x);
    }
    fn count(&mut self, result: &EvaluationResult) {
        self.tally(result);
    }
    fn step(&mut self) -> Control {
        *self.iterations += 1;
        self.history.push(IterationRecord {
            evaluations: *self.evaluations,
            best: *self.best,
        });
        if !self.stopped {
            let progress = Progress {
                iteration: *self.iterations,
                evaluations: *self.evaluations,
                best: *self.best,
                best_point: self.best_point,
                mean: f64::NAN,
                population: PopulationView::new(self.dimension, &[], &[]),
            };
            self.stopped = self.observer.observe(&progress) == Control::Stop;
        }
        if self.stopped {
            Control::Stop
        } else {
            Control::Continue
        }
    }
}
