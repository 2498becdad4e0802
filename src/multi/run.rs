//! [`FrontRun`]: the run loop of a multi-objective engine.

use std::time::{Duration, Instant};

use rand::SeedableRng;

use crate::engine::SearchRng;
use crate::error::{Error, Result};
use crate::fingerprint::Fingerprint;
use crate::problem::Bounds;
use crate::run::{Control, NoObserver};
use crate::termination::{StopReason, Termination};

use super::engine::{FrontContext, FrontEngine};
use super::evaluate::Evaluator;
use super::population::Scored;
use super::problem::{MultiProblem, MultiResult};
use super::report::{FrontObserver, FrontOptions, FrontProgress, FrontRecord, FrontReport};
use super::truncation::prune_by_neighbours;

#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
enum Phase<S> {
    Initial(Vec<f64>),
    Running(S),
}

/// One run of a [`FrontEngine`] inside a problem's bounds: the loop that
/// owns budget and termination, failed evaluations, the archive of
/// non-dominated points and the history, as [`Run`](crate::Run) does for
/// one objective. Driven by hand ([`ask`](FrontRun::ask),
/// [`tell`](FrontRun::tell)) or to the end ([`run`](FrontRun::run)); the
/// same seed gives the same report either way, on any number of threads.
///
/// ```
/// use hpsoga::{Bounds, Termination};
/// use hpsoga::multi::{FrontOptions, FrontRun, Nsga2};
///
/// // Schaffer's problem, evaluated by hand: x^2 against (x - 2)^2.
/// let bounds = Bounds::uniform(1, -10.0, 10.0)?;
/// let options = FrontOptions::new(Termination::new().max_iterations(50), 1);
/// let mut run = FrontRun::new(Nsga2::new().population(20), &bounds, 2, options)?;
/// while !run.is_finished() {
///     let f: Vec<f64> = run.ask().iter().flat_map(|&x| [x * x, (x - 2.0).powi(2)]).collect();
///     let violations = vec![0.0; f.len() / 2];
///     run.tell(&f, &violations)?;
/// }
/// // The Pareto set is [0, 2]: of two points below 0 (or above 2) the
/// // nearer dominates the other, so at most one each side is kept.
/// let archive = run.archive();
/// let outside = archive.points().iter().filter(|&&x| !(0.0..=2.0).contains(&x)).count();
/// assert!(outside <= 2 && archive.len() > 20);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(bound(
        serialize = "E: serde::Serialize, E::State: serde::Serialize",
        deserialize = "E: serde::Deserialize<'de>, E::State: serde::Deserialize<'de>"
    ))
)]
pub struct FrontRun<E: FrontEngine> {
    pub(super) engine: E,
    pub(super) options: FrontOptions,
    pub(super) bounds: Bounds,
    pub(super) objective_count: usize,
    rng: SearchRng,
    phase: Phase<E::State>,
    pending: Option<usize>,
    evaluations: u64,
    invalid: u64,
    iterations: usize,
    since_improvement: usize,
    archive: Scored,
    history: Vec<FrontRecord>,
    stop: Option<StopReason>,
    elapsed: Duration,
    /// The fingerprint of the problem the run first evaluated, once it has.
    problem: Option<Option<Fingerprint>>,
}

impl<E: FrontEngine> FrontRun<E> {
    /// A run of `engine` inside `bounds` on `objective_count` objectives:
    /// checks every setting and draws the initial population.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for zero objectives, a termination with a
    /// target or without an iteration or evaluation limit, an evaluation
    /// limit of 0, a bad engine setting, or a population too large to hold;
    /// [`Error::NoTermination`] when no limit is set.
    pub fn new(
        engine: E,
        bounds: &Bounds,
        objective_count: usize,
        options: FrontOptions,
    ) -> Result<Self> {
        if objective_count == 0 {
            return Err(Error::setting("objective count", 0, "at least 1 objective"));
        }
        let t = &options.termination;
        t.validate()?;
        if let Some(target) = t.get_target() {
            return Err(Error::setting(
                "target",
                target,
                "no target: a front has no single value to reach",
            ));
        }
        if t.get_max_iterations().is_none() && t.get_max_evaluations().is_none() {
            return Err(Error::setting(
                "termination",
                "a stall limit alone",
                "max_iterations or max_evaluations",
            ));
        }
        if t.get_max_evaluations() == Some(0) {
            return Err(Error::setting(
                "max_evaluations",
                0,
                "at least 1 evaluation",
            ));
        }
        engine.validate(t)?;
        engine.check_objectives(objective_count)?;
        if options.archive_capacity == Some(0) {
            return Err(Error::setting(
                "archive_capacity",
                0,
                "at least 1 point, or None for every non-dominated point",
            ));
        }
        let size = engine.population_size();
        let dim = bounds.dimension();
        let width = dim.max(objective_count);
        match size.checked_mul(width) {
            Some(n) if n <= crate::MAX_POPULATION_VALUES => {}
            _ => {
                return Err(Error::setting(
                    "population",
                    format!("{size} points of dimension {dim} and {objective_count} objectives"),
                    "population x dimension at most MAX_POPULATION_VALUES (2^27)",
                ));
            }
        }
        let mut rng = SearchRng::seed_from_u64(options.seed);
        let mut points = vec![0.0; size * dim];
        crate::run::uniform_points(bounds, &mut points, &mut rng);
        Ok(FrontRun {
            engine,
            options,
            bounds: bounds.clone(),
            objective_count,
            rng,
            phase: Phase::Initial(points),
            pending: None,
            evaluations: 0,
            invalid: 0,
            iterations: 0,
            since_improvement: 0,
            archive: Scored::new(dim, objective_count),
            history: Vec::new(),
            stop: None,
            elapsed: Duration::ZERO,
            problem: None,
        })
    }

    /// Runs `engine` on `problem` to the end of `termination` from `seed`,
    /// with the default options otherwise: the one-call path.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn minimize(
        engine: E,
        problem: &dyn MultiProblem,
        termination: Termination,
        seed: u64,
    ) -> Result<FrontReport> {
        let options = FrontOptions::new(termination, seed);
        let mut run = FrontRun::new(engine, problem.bounds(), problem.objective_count(), options)?;
        run.run(problem, &mut NoObserver)
    }

    /// The engine.
    pub fn engine(&self) -> &E {
        &self.engine
    }

    /// The run's options.
    pub fn options(&self) -> &FrontOptions {
        &self.options
    }

    /// Whether the run has ended.
    pub fn is_finished(&self) -> bool {
        self.stop.is_some()
    }

    /// Why the run ended, once it has.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stop
    }

    /// Points evaluated so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Iterations completed.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Every point evaluated so far that no other dominates.
    pub fn archive(&self) -> &Scored {
        &self.archive
    }

    /// The engine's population; empty until the initial one is evaluated.
    pub fn population(&self) -> Scored {
        match &self.phase {
            Phase::Initial(_) => Scored::new(self.bounds.dimension(), self.objective_count),
            Phase::Running(state) => self.engine.population(state).clone(),
        }
    }

    fn progress(&self) -> Option<f64> {
        let t = &self.options.termination;
        crate::termination::progress(
            (t.get_max_iterations(), self.iterations),
            (t.get_max_evaluations(), self.evaluations),
        )
    }

    fn all_candidates(&self) -> &[f64] {
        match &self.phase {
            Phase::Initial(points) => points,
            Phase::Running(state) => self.engine.candidates(state),
        }
    }

    /// The candidates to evaluate now, row after row; empty once the run
    /// has ended. Never more rows than the evaluation budget has left, each
    /// inside the bounds; asking again before [`tell`](Self::tell) returns
    /// the same rows.
    pub fn ask(&mut self) -> &[f64] {
        if self.stop.is_some() {
            return &[];
        }
        let dim = self.bounds.dimension();
        if self.pending.is_none() {
            let progress = self.progress();
            if let Phase::Running(state) = &mut self.phase {
                let mut context = FrontContext {
                    bounds: &self.bounds,
                    objective_count: self.objective_count,
                    rng: &mut self.rng,
                    iteration: self.iterations,
                    progress,
                };
                self.engine.ask(state, &mut context);
            }
            let rows = self.all_candidates().len() / dim;
            let affordable = match self.options.termination.get_max_evaluations() {
                Some(limit) => usize::try_from(limit.saturating_sub(self.evaluations))
                    .unwrap_or(usize::MAX)
                    .min(rows),
                None => rows,
            };
            self.pending = Some(affordable);
        }
        let n = self.pending.unwrap_or(0);
        &self.all_candidates()[..n * dim]
    }

    /// Hands back the objectives (row after row, the run's objective count
    /// a row) and total violations of the candidates of the last
    /// [`ask`](Self::ask), in their order, as pymoo's F and CV. A row with
    /// a value that is not finite, or a negative violation, is counted as
    /// invalid and kept as the worst point. Returns why the run ended, if
    /// it has.
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] without a pending ask, and
    /// [`Error::LengthMismatch`] for slices of other lengths than the
    /// candidates'; the run is unchanged by either.
    pub fn tell(&mut self, objectives: &[f64], violations: &[f64]) -> Result<Option<StopReason>> {
        let n = match (self.pending, self.stop) {
            (_, Some(_)) => return Err(Error::OutOfOrder("tell after the run has ended")),
            (None, None) => return Err(Error::OutOfOrder("tell without a pending ask")),
            (Some(n), None) => n,
        };
        if violations.len() != n {
            return Err(Error::LengthMismatch {
                what: "violations",
                actual: violations.len(),
                expected: n,
            });
        }
        if objectives.len() != n * self.objective_count {
            return Err(Error::LengthMismatch {
                what: "objectives",
                actual: objectives.len(),
                expected: n * self.objective_count,
            });
        }
        self.pending = None;
        let (dim, m) = (self.bounds.dimension(), self.objective_count);
        let rows = self.all_candidates().len() / dim;
        let mut f = vec![f64::INFINITY; rows * m];
        let mut v = vec![f64::INFINITY; rows];
        let mut added = false;
        let candidates = match &self.phase {
            Phase::Initial(points) => points.as_slice(),
            Phase::Running(state) => self.engine.candidates(state),
        };
        for i in 0..n {
            let row = &objectives[i * m..(i + 1) * m];
            let violation = violations[i];
            if row.iter().all(|x| x.is_finite()) && violation.is_finite() && violation >= 0.0 {
                f[i * m..(i + 1) * m].copy_from_slice(row);
                v[i] = violation;
                added |= self
                    .archive
                    .offer(&candidates[i * dim..(i + 1) * dim], row, violation);
            } else {
                self.invalid += 1;
            }
        }
        // Saturating: a forged checkpoint may hold any count.
        self.evaluations = self.evaluations.saturating_add(n as u64);
        let progress = self.progress();
        let mut context = FrontContext {
            bounds: &self.bounds,
            objective_count: m,
            rng: &mut self.rng,
            iteration: self.iterations,
            progress,
        };
        match &mut self.phase {
            Phase::Initial(points) => {
                // The rows of the run's own lengths: this cannot fail.
                let initial = Scored::from_parts(dim, m, std::mem::take(points), f, v)?;
                self.phase = Phase::Running(self.engine.start(&mut context, initial));
            }
            Phase::Running(state) => self.engine.tell(state, &mut context, &f, &v),
        }
        self.bound_archive();
        if !self.history.is_empty() {
            self.iterations = self.iterations.saturating_add(1);
            self.since_improvement = if added {
                0
            } else {
                self.since_improvement.saturating_add(1)
            };
        }
        self.history.push(FrontRecord {
            evaluations: self.evaluations,
            archive_size: self.archive.len(),
        });
        self.stop = self.limit_reached();
        Ok(self.stop)
    }

    fn limit_reached(&self) -> Option<StopReason> {
        let t = &self.options.termination;
        if t.get_max_evaluations()
            .is_some_and(|n| self.evaluations >= n)
        {
            return Some(StopReason::MaxEvaluations);
        }
        if t.get_max_iterations().is_some_and(|n| self.iterations >= n) {
            return Some(StopReason::MaxIterations);
        }
        if t.get_stall_iterations()
            .is_some_and(|k| self.since_improvement >= k)
        {
            return Some(StopReason::Stalled);
        }
        None
    }

    /// Ends the run now, with [`StopReason::ObserverStop`]; a pending ask
    /// is dropped.
    pub fn stop(&mut self) {
        if self.stop.is_none() {
            self.pending = None;
            self.stop = Some(StopReason::ObserverStop);
        }
    }

    /// Checks that `problem` is the run's: its bounds and objective count,
    /// and the fingerprint of the problem the run first met.
    fn check_problem(&mut self, problem: &dyn MultiProblem) -> Result<()> {
        if problem.bounds() != &self.bounds || problem.dimension() != self.bounds.dimension() {
            return Err(Error::setting(
                "problem",
                "bounds differ from the run's",
                "the problem the run was made for",
            ));
        }
        if problem.objective_count() != self.objective_count {
            return Err(Error::LengthMismatch {
                what: "problem objectives",
                actual: problem.objective_count(),
                expected: self.objective_count,
            });
        }
        let seen = problem.fingerprint();
        match &self.problem {
            None => self.problem = Some(seen),
            Some(known) => {
                if let Some(part) = crate::fingerprint::difference(known, &seen) {
                    return Err(Error::OtherProblem { part });
                }
            }
        }
        Ok(())
    }

    /// Evaluates with `problem` until the run ends, calling `observer`
    /// after every iteration, and returns the report. Evaluation runs where
    /// the options' [`Parallelism`](crate::Parallelism) says; the results do not depend on it.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] or [`Error::LengthMismatch`] when the
    /// problem's bounds or objective count are not the run's,
    /// [`Error::OtherProblem`] when its fingerprint is not that of the
    /// problem the run began on.
    pub fn run(
        &mut self,
        problem: &dyn MultiProblem,
        observer: &mut dyn FrontObserver,
    ) -> Result<FrontReport> {
        self.check_problem(problem)?;
        let clock = Instant::now();
        let before = self.elapsed;
        let mut evaluator = Evaluator::new(self.options.parallelism);
        while !self.is_finished() {
            let (objectives, results) = evaluator.evaluate(problem, self.ask());
            let violations: Vec<f64> = results
                .iter()
                .map(|r: &MultiResult| *r.as_ref().unwrap_or(&f64::INFINITY))
                .collect();
            let objectives = objectives.to_vec();
            self.tell(&objectives, &violations)?;
            let population = self.population();
            let progress = FrontProgress {
                iteration: self.iterations,
                evaluations: self.evaluations,
                population: &population,
                archive: &self.archive,
            };
            if observer.observe(&progress) == Control::Stop {
                self.stop();
            }
            self.elapsed = before + clock.elapsed();
        }
        Ok(self.report())
    }

    /// Evaluates the pending candidates (asking for them if need be) with
    /// `problem` on the calling thread and tells their results: one
    /// iteration of [`run`](Self::run), without its observer. Returns why
    /// the run ended, if it has.
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn step(&mut self, problem: &dyn MultiProblem) -> Result<Option<StopReason>> {
        self.check_problem(problem)?;
        if self.is_finished() {
            return Ok(self.stop);
        }
        let (objectives, violations) = problem.evaluate_rows(self.ask());
        self.tell(&objectives, &violations)
    }

    /// Takes evaluated points from elsewhere (another island's front) into
    /// the archive and, where the engine takes migrants, into its
    /// population, judged by the engine's own survival.
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] before the initial population is told, with an
    /// ask pending or after the end; [`Error::LengthMismatch`] for points
    /// of another dimension or objective count; [`Error::InvalidSetting`]
    /// for a point outside the bounds, a value that is not finite or a
    /// negative violation. The run is unchanged by any of them.
    pub fn immigrate(&mut self, migrants: &Scored) -> Result<()> {
        if self.stop.is_some() || self.pending.is_some() {
            return Err(Error::OutOfOrder(
                "migrants with an ask pending or after the end",
            ));
        }
        if migrants.dimension() != self.bounds.dimension()
            || migrants.objective_count() != self.objective_count
        {
            return Err(Error::LengthMismatch {
                what: "migrants (dimension, objectives)",
                actual: migrants.dimension(),
                expected: self.bounds.dimension(),
            });
        }
        let valid = (0..migrants.len()).all(|i| {
            let v = migrants.violations()[i];
            self.bounds.contains(migrants.point(i))
                && migrants.objectives_of(i).iter().all(|f| f.is_finite())
                && v.is_finite()
                && v >= 0.0
        });
        if !valid {
            return Err(Error::setting(
                "migrants",
                "a point outside the bounds or a value that is not finite",
                "evaluated points inside the bounds with finite values",
            ));
        }
        let progress = self.progress();
        let Phase::Running(state) = &mut self.phase else {
            return Err(Error::OutOfOrder(
                "migrants before the initial population is told",
            ));
        };
        for i in 0..migrants.len() {
            self.archive.offer(
                migrants.point(i),
                migrants.objectives_of(i),
                migrants.violations()[i],
            );
        }
        let mut context = FrontContext {
            bounds: &self.bounds,
            objective_count: self.objective_count,
            rng: &mut self.rng,
            iteration: self.iterations,
            progress,
        };
        self.engine.immigrate(state, &mut context, migrants);
        self.bound_archive();
        Ok(())
    }

    /// Cuts the archive back to its capacity once it holds twice as many
    /// points, keeping each objective's extremes and the least crowded.
    fn bound_archive(&mut self) {
        let Some(capacity) = self.options.archive_capacity else {
            return;
        };
        if self.archive.len() <= capacity.saturating_mul(2) {
            return;
        }
        let all: Vec<usize> = (0..self.archive.len()).collect();
        let (mut kept, _) = prune_by_neighbours(&self.archive, &all, capacity);
        kept.sort_unstable();
        let mut next = Scored::new(self.archive.dimension(), self.objective_count);
        for i in kept {
            next.push(
                self.archive.point(i),
                self.archive.objectives_of(i),
                self.archive.violations()[i],
            );
        }
        self.archive = next;
    }

    /// The report so far.
    pub fn report(&self) -> FrontReport {
        FrontReport {
            archive: self.archive.clone(),
            population: self.population(),
            evaluations: self.evaluations,
            iterations: self.iterations,
            invalid_evaluations: self.invalid,
            stop_reason: self.stop,
            history: self.history.clone(),
            elapsed: self.elapsed,
        }
    }

    #[cfg_attr(not(feature = "serde"), allow(dead_code))]
    pub(super) fn fits(&self) -> bool {
        let dim = self.bounds.dimension();
        let phase = match &self.phase {
            Phase::Initial(points) => {
                points.len() == self.engine.population_size().saturating_mul(dim)
                    && crate::Population::rows_within(&self.bounds, points)
            }
            Phase::Running(state) => {
                self.engine
                    .state_fits(state, &self.bounds, self.objective_count)
            }
        };
        phase
            && self.archive.fits(&self.bounds, self.objective_count)
            && self
                .pending
                .is_none_or(|n| n.saturating_mul(dim) <= self.all_candidates().len())
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::multi::Nsga2;

    /// Schaffer's problem on [-10, 10], by hand.
    fn stepped(population: usize, steps: usize) -> FrontRun<Nsga2> {
        let bounds = Bounds::uniform(1, -10.0, 10.0).unwrap();
        let options = FrontOptions::new(Termination::new().max_iterations(20), 2);
        let mut run =
            FrontRun::new(Nsga2::new().population(population), &bounds, 2, options).unwrap();
        for _ in 0..steps {
            let f: Vec<f64> = run
                .ask()
                .iter()
                .flat_map(|&x| [x * x, (x - 2.0).powi(2)])
                .collect();
            let v = vec![0.0; f.len() / 2];
            run.tell(&f, &v).unwrap();
        }
        run
    }

    /// A checkpoint whose state does not fit its settings (as a file with a
    /// forged checksum could hold) is refused, never run.
    #[test]
    fn a_state_that_does_not_fit_is_refused() {
        let good = stepped(6, 3);
        let (engine, bounds, options) = (
            good.engine.clone(),
            good.bounds.clone(),
            good.options.clone(),
        );
        let read = |run: &FrontRun<Nsga2>| {
            let bytes = run.to_checkpoint_bytes().unwrap();
            FrontRun::from_checkpoint_bytes(engine.clone(), &bounds, 2, &options, &bytes)
        };
        assert!(read(&good).is_ok());

        let mut forged = good.clone();
        forged.phase = stepped(8, 3).phase;
        assert!(
            read(&forged)
                .unwrap_err()
                .to_string()
                .contains("does not fit")
        );

        let mut forged = good.clone();
        forged.archive.push(&[11.0], &[0.0, 0.0], 0.0);
        assert!(read(&forged).is_err());

        let mut forged = good.clone();
        forged.pending = Some(7);
        assert!(read(&forged).is_err());

        let mut forged = stepped(6, 0);
        if let Phase::Initial(points) = &mut forged.phase {
            points.pop();
        }
        assert!(read(&forged).is_err());
    }
}
