//! The one run loop every engine shares: [`Run`], driven by hand (ask and
//! tell) or to the end ([`Run::minimize`]), and everything a run is made
//! of and gives back, one file each:
//!
//! - `options`: [`RunOptions`], what a run is besides its engine;
//! - `observer`: [`Observer`], who watches it, and what it sees;
//! - `report`: [`Report`], what it returns;
//! - `stage`: [`Stage`], what runs after the engine on the same budget
//!   (a local solver, basin hopping), and what a stage reports;
//! - `drive`: [`Run::minimize`] and the stage at its end;
//! - `migration`: the members an island sends and takes in;
//! - `checkpoint`: the run in a file, and its resume (feature `serde`).
//!
//! This module knows engines by their trait and stages by theirs: a new
//! engine or stage is a new type, not a change here.

use std::time::Duration;

use rand::SeedableRng;

use crate::engine::{Context, Engine, SearchRng};
use crate::error::{Error, Result};
use crate::fingerprint::Fingerprint;
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, ConstraintCounts, Evaluation, EvaluationResult, Problem};
use crate::ranking::{Ranking, admit, offer};
use crate::termination::StopReason;

#[cfg(feature = "serde")]
pub mod checkpoint;
mod drive;
mod migration;
mod observer;
mod options;
mod report;
mod stage;
mod stage_report;

pub(crate) use drive::stage_seed;

pub use observer::{Control, NoObserver, Observer, Progress};
pub use options::RunOptions;
pub use report::{IterationRecord, Report};
pub(crate) use report::{evaluation_bits, record_bits, value_bits};
pub use stage::{Stage, StageInput, StageSink};
pub use stage_report::{LocalReport, LocalStart, LocalStop};

/// Where a run is: drawn but not yet evaluated, or in the engine's hands.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
enum Phase<S> {
    Initial(Vec<f64>),
    Running(S),
}

/// One run of an engine on a problem's bounds: a state machine that owns
/// everything the engines share (budget and termination, failed and NaN
/// evaluations, the best point under the ranking, the history) and hands
/// the engine only what it needs.
///
/// Drive it by hand when your own code evaluates (an external simulator,
/// a cluster): [`ask`](Run::ask) for candidates, [`tell`](Run::tell) their
/// results, until [`is_finished`](Run::is_finished). Or let
/// [`minimize`](Run::minimize) evaluate with a [`Problem`]. Both give the
/// same report for the same seed.
///
/// ```
/// use hpsoga::{Evaluation, Problem, Pso, Run, RunOptions, Termination, testfns::Sphere};
///
/// let sphere = Sphere::new(3)?;
/// let options = RunOptions::new(Termination::new().max_evaluations(2_000), 5);
/// let mut run = Run::new(Pso::new(), sphere.bounds(), options.clone())?;
/// while !run.is_finished() {
///     let results: Vec<_> = run
///         .ask()
///         .chunks(3)
///         .map(|x| Ok(Evaluation::feasible(x.iter().map(|v| v * v).sum())))
///         .collect();
///     run.tell(&results)?;
/// }
/// let by_hand = run.into_report();
///
/// let mut run = Run::new(Pso::new(), sphere.bounds(), options)?;
/// let by_loop = run.minimize(&sphere, &mut hpsoga::NoObserver)?;
/// assert!(by_hand.same_outcome(&by_loop));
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
pub struct Run<E: Engine> {
    pub(crate) engine: E,
    pub(crate) options: RunOptions,
    pub(crate) bounds: Bounds,
    rng: SearchRng,
    phase: Phase<E::State>,
    /// Rows handed out by the last `ask` and not yet told.
    pending: Option<usize>,
    evaluations: u64,
    invalid: u64,
    iterations: usize,
    best_point: Vec<f64>,
    best: Evaluation,
    history: Vec<IterationRecord>,
    since_improvement: usize,
    improved: bool,
    stop: Option<StopReason>,
    elapsed: Duration,
    local: Option<LocalReport>,
    /// The problem the run first evaluated with: it goes on with no other.
    problem: Option<ProblemIdentity>,
    /// An epsilon ranking's first level, set by the initial population.
    epsilon_start: f64,
    #[cfg_attr(feature = "serde", serde(skip))]
    evals: Vec<Evaluation>,
}

/// What a run knows of its problem beyond the bounds.
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct ProblemIdentity {
    counts: ConstraintCounts,
    fingerprint: Option<Fingerprint>,
}

impl ProblemIdentity {
    fn of(problem: &dyn Problem) -> Self {
        ProblemIdentity {
            counts: problem.constraint_counts(),
            fingerprint: problem.fingerprint(),
        }
    }

    /// What differs between the run's problem (`self`) and `other`.
    fn difference(&self, other: &ProblemIdentity) -> Option<String> {
        if self.counts != other.counts {
            let c = |c: &ConstraintCounts| format!("({}, {})", c.inequality, c.equality);
            return Some(format!(
                "constraint counts (inequality, equality): {}, the run's {}",
                c(&other.counts),
                c(&self.counts)
            ));
        }
        crate::fingerprint::difference(&self.fingerprint, &other.fingerprint)
    }
}

pub use crate::population::MAX_POPULATION_VALUES;

impl<E: Engine> Run<E> {
    /// A run of `engine` inside `bounds`: checks every setting and the
    /// initial population, and draws the rest of the initial population.
    ///
    /// # Errors
    /// A bad termination ([`Termination::validate`](crate::Termination::validate), or an evaluation limit
    /// of 0), a bad engine setting ([`Engine::validate`]), or an initial
    /// population of another dimension, outside the bounds or larger than
    /// the engine's population, or a population whose points would hold
    /// more than [`MAX_POPULATION_VALUES`] numbers (checked before anything
    /// is allocated).
    pub fn new(engine: E, bounds: &Bounds, options: RunOptions) -> Result<Self> {
        let termination = options.termination;
        termination.validate()?;
        if termination.get_max_evaluations() == Some(0) {
            return Err(Error::setting(
                "max_evaluations",
                0,
                "at least 1 evaluation",
            ));
        }
        engine.validate(&termination)?;
        options.ranking.validate()?;
        if matches!(options.ranking, Ranking::Epsilon(_))
            && termination.get_max_iterations().is_none()
            && termination.get_max_evaluations().is_none()
        {
            return Err(Error::setting(
                "ranking",
                "epsilon without an iteration or evaluation limit",
                "a termination with max_iterations or max_evaluations for the level to fall over",
            ));
        }
        if let Some(stage) = options.get_stage() {
            stage.validate()?;
            let share = stage.budget_share();
            if !(share > 0.0 && share < 1.0) {
                return Err(Error::setting(
                    "budget_share",
                    share,
                    "a stage's share of the budget in (0, 1)",
                ));
            }
            if termination.get_max_evaluations().is_none() {
                return Err(Error::setting(
                    "stage",
                    "a stage without an evaluation limit",
                    "Termination::max_evaluations, which the stage takes its share of",
                ));
            }
        }
        let size = engine.population_size();
        let dim = bounds.dimension();
        match size.checked_mul(dim) {
            Some(n) if n <= MAX_POPULATION_VALUES => {}
            _ => {
                return Err(Error::setting(
                    "population",
                    format!("{size} points of dimension {dim}"),
                    "population x dimension at most MAX_POPULATION_VALUES (2^27)",
                ));
            }
        }
        let mut rng = SearchRng::seed_from_u64(options.seed);
        let mut points = vec![0.0; size * dim];
        let given = match &options.initial_population {
            Some(p) => {
                p.check_within(bounds)?;
                if p.len() > size {
                    return Err(Error::InvalidSetting {
                        name: "initial_population",
                        value: format!("{} points", p.len()),
                        expected: "at most the engine's population size",
                    });
                }
                points[..p.points().len()].copy_from_slice(p.points());
                p.len()
            }
            None => 0,
        };
        uniform_points(bounds, &mut points[given * dim..], &mut rng);
        Ok(Run {
            engine,
            options,
            bounds: bounds.clone(),
            rng,
            phase: Phase::Initial(points),
            pending: None,
            evaluations: 0,
            invalid: 0,
            iterations: 0,
            best_point: Vec::new(),
            best: Evaluation::WORST,
            history: Vec::new(),
            since_improvement: 0,
            improved: false,
            stop: None,
            elapsed: Duration::ZERO,
            local: None,
            problem: None,
            epsilon_start: 0.0,
            evals: Vec::new(),
        })
    }

    /// The engine.
    pub fn engine(&self) -> &E {
        &self.engine
    }

    /// The run's settings.
    pub fn options(&self) -> &RunOptions {
        &self.options
    }

    /// Whether the run has ended; [`stop_reason`](Self::stop_reason) says why.
    pub fn is_finished(&self) -> bool {
        self.stop.is_some()
    }

    /// Why the run ended, once it has.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stop
    }

    /// Iterations completed (the initial population does not count).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Points evaluated so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// The best evaluation so far ([`Evaluation::WORST`] before any).
    pub fn best(&self) -> Evaluation {
        self.best
    }

    /// The best point so far (empty before any evaluation).
    pub fn best_point(&self) -> &[f64] {
        &self.best_point
    }

    /// The current population: the initial one until it is evaluated, then
    /// the engine's.
    pub fn population(&self) -> PopulationView<'_> {
        let dim = self.bounds.dimension();
        match &self.phase {
            Phase::Initial(points) => PopulationView::new(dim, points, &[]),
            Phase::Running(state) => self.engine.population(state),
        }
    }

    /// The candidates to evaluate now, row after row (`dimension` values
    /// each); empty once the run has ended. The rows never exceed the
    /// evaluation budget left, and each lies inside the bounds. Asking again
    /// before [`tell`](Self::tell) returns the same rows.
    pub fn ask(&mut self) -> &[f64] {
        if self.stop.is_some() {
            return &[];
        }
        let dim = self.bounds.dimension();
        if self.pending.is_none() {
            if let Phase::Running(state) = &mut self.phase {
                let mut context = context(
                    &self.bounds,
                    (&self.options, self.epsilon_start),
                    &mut self.rng,
                    (&self.best_point, self.best),
                    (self.iterations, self.evaluations),
                );
                self.engine.ask(state, &mut context);
            }
            let rows = self.all_candidates().len() / dim;
            let affordable = match self.engine_limit() {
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

    fn all_candidates(&self) -> &[f64] {
        match &self.phase {
            Phase::Initial(points) => points,
            Phase::Running(state) => self.engine.candidates(state),
        }
    }

    /// Hands back the results of the candidates of the last
    /// [`ask`](Self::ask), in their order, and closes the iteration.
    /// Returns why the run ended, if it has.
    ///
    /// A failed evaluation, or one with a NaN or infinite value or a
    /// negative violation, is counted and becomes [`Evaluation::WORST`]: it
    /// is never the best.
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] without a pending ask (or after the end),
    /// [`Error::LengthMismatch`] for another number of results than
    /// candidates; the run is unchanged by either.
    pub fn tell(&mut self, results: &[EvaluationResult]) -> Result<Option<StopReason>> {
        let n = match (self.pending, self.stop) {
            (_, Some(_)) => return Err(Error::OutOfOrder("tell after the run has ended")),
            (None, None) => return Err(Error::OutOfOrder("tell without a pending ask")),
            (Some(n), None) => n,
        };
        if results.len() != n {
            return Err(Error::LengthMismatch {
                what: "evaluation results",
                actual: results.len(),
                expected: n,
            });
        }
        self.pending = None;
        let dim = self.bounds.dimension();
        let rows = self.all_candidates().len() / dim;
        self.evals.clear();
        self.evals.resize(rows, Evaluation::WORST);
        self.evaluations += n as u64;
        // `all_candidates` would borrow the whole run; this borrows the
        // phase alone, so the counters and the best can change beside it.
        let candidates = match &self.phase {
            Phase::Initial(points) => points.as_slice(),
            Phase::Running(state) => self.engine.candidates(state),
        };
        for (i, (result, slot)) in results.iter().zip(self.evals.iter_mut()).enumerate() {
            let e = admit(result, &mut self.invalid);
            *slot = e;
            let x = &candidates[i * dim..(i + 1) * dim];
            if offer(
                self.options.ranking,
                (&mut self.best, &mut self.best_point),
                e,
                x,
            ) {
                self.improved = true;
            }
        }

        if let (Phase::Initial(_), Ranking::Epsilon(schedule)) = (&self.phase, self.options.ranking)
        {
            self.epsilon_start = schedule.start_level(&self.evals);
        }
        let mut context = context(
            &self.bounds,
            (&self.options, self.epsilon_start),
            &mut self.rng,
            (&self.best_point, self.best),
            (self.iterations, self.evaluations),
        );
        match &mut self.phase {
            Phase::Initial(points) => {
                let initial =
                    Population::from_parts(dim, std::mem::take(points), self.evals.clone());
                let state = self.engine.start(&mut context, &initial);
                self.phase = Phase::Running(state);
            }
            Phase::Running(state) => self.engine.tell(state, &mut context, &self.evals),
        }
        self.close_iteration();
        Ok(self.stop)
    }

    /// Records the iteration just told and checks the limits.
    fn close_iteration(&mut self) {
        // Improvements inside the initial population are not progress:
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
        self.history.push(IterationRecord {
            evaluations: self.evaluations,
            best: self.best,
        });
        self.stop = self.limit_reached();
    }

    /// The evaluations the engine may spend: the limit, less the local
    /// stage's share (rounded down) when there is one.
    fn engine_limit(&self) -> Option<u64> {
        options::engine_limit(&self.options)
    }

    fn limit_reached(&self) -> Option<StopReason> {
        let t = &self.options.termination;
        if let Some(target) = t.get_target() {
            let reached = self.best.is_valid()
                && match self.options.ranking {
                    Ranking::Penalty => self.best.penalized() <= target,
                    Ranking::Feasibility | Ranking::Epsilon(_) => {
                        self.best.is_feasible() && self.best.objective <= target
                    }
                };
            if reached {
                return Some(StopReason::TargetReached);
            }
        }
        if self.engine_limit().is_some_and(|n| self.evaluations >= n) {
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

    /// Ends the run now with [`StopReason::ObserverStop`] (what an
    /// observer's [`Control::Stop`] does). A pending ask is dropped.
    pub fn stop(&mut self) {
        if self.stop.is_none() {
            self.pending = None;
            self.stop = Some(StopReason::ObserverStop);
        }
    }

    /// What an observer sees now.
    pub fn progress(&self) -> Progress<'_> {
        let population = self.population();
        let (sum, count) = population
            .evaluations()
            .iter()
            .filter(|e| e.is_valid())
            .fold((0.0, 0usize), |(s, c), e| (s + e.penalized(), c + 1));
        Progress {
            iteration: self.iterations,
            evaluations: self.evaluations,
            best: self.best,
            best_point: &self.best_point,
            mean: if count > 0 {
                sum / count as f64
            } else {
                f64::NAN
            },
            population,
        }
    }

    #[cfg_attr(not(feature = "serde"), allow(dead_code))]
    pub(crate) fn fits(&self) -> bool {
        let dim = self.bounds.dimension();
        let phase = match &self.phase {
            Phase::Initial(points) => {
                points.len() == self.engine.population_size().saturating_mul(dim)
                    && Population::rows_within(&self.bounds, points)
            }
            Phase::Running(state) => self.engine.state_fits(state, &self.bounds),
        };
        phase
            && (self.best_point.is_empty() || self.bounds.contains(&self.best_point))
            && self
                .pending
                .is_none_or(|n| n.saturating_mul(dim) <= self.all_candidates().len())
    }

    /// Checks that `problem` is the run's: its bounds, and its constraint
    /// counts and fingerprint against those of the problem the run first
    /// met (which it records, the first time).
    pub(crate) fn check_problem(&mut self, problem: &dyn Problem) -> Result<()> {
        let dim = problem.dimension();
        if problem.bounds().dimension() != dim || dim != self.bounds.dimension() {
            return Err(Error::LengthMismatch {
                what: "problem bounds",
                actual: problem.bounds().dimension(),
                expected: self.bounds.dimension(),
            });
        }
        if problem.bounds() != &self.bounds {
            return Err(Error::setting(
                "problem",
                "bounds differ from the run's",
                "the problem the run was made for",
            ));
        }
        let seen = ProblemIdentity::of(problem);
        match &self.problem {
            None => {
                seen.counts.check()?;
                if let Some(stage) = &self.options.stage {
                    stage.get().check_problem(problem)?;
                }
                self.problem = Some(seen);
            }
            Some(known) => {
                if let Some(part) = known.difference(&seen) {
                    return Err(Error::OtherProblem { part });
                }
            }
        }
        Ok(())
    }

    /// The report so far (the final one once the run has ended).
    pub fn report(&self) -> Report {
        Report {
            best_point: self.best_point.clone(),
            best: self.best,
            evaluations: self.evaluations,
            iterations: self.iterations,
            history: self.history.clone(),
            invalid_evaluations: self.invalid,
            stop_reason: self.stop,
            elapsed: self.elapsed,
            population: self.population().to_population(),
            local: self.local.clone(),
        }
    }

    /// The report, consuming the run.
    pub fn into_report(self) -> Report {
        self.report()
    }
}

/// What an engine sees, from the run's parts (borrowed field by field, so
/// that the engine's state can be borrowed beside it). An epsilon ranking
/// is handed over at the level of the run's progress.
fn context<'a>(
    bounds: &'a Bounds,
    (options, epsilon_start): (&RunOptions, f64),
    rng: &'a mut SearchRng,
    (best_point, best): (&'a [f64], Evaluation),
    (iterations, evaluations): (usize, u64),
) -> Context<'a> {
    let progress = options::progress_of(options, iterations, evaluations);
    Context {
        bounds,
        ranking: options.ranking.at_progress(epsilon_start, progress),
        rng,
        best_point,
        best,
        iteration: iterations,
        progress,
    }
}

/// Fills `points` (rows of `bounds.dimension()`) uniformly inside `bounds`.
pub(crate) fn uniform_points(bounds: &Bounds, points: &mut [f64], rng: &mut SearchRng) {
    use rand::RngExt;
    for row in points.chunks_exact_mut(bounds.dimension()) {
        for ((x, &lo), &hi) in row.iter_mut().zip(bounds.lower()).zip(bounds.upper()) {
            *x = (lo + (hi - lo) * rng.random::<f64>()).clamp(lo, hi);
        }
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::{AnyEngine, De, Pso, Termination};

    /// The sum of squares, here rather than from `testfns`, which comes
    /// after the run in the crate's layers.
    struct Sphere(Bounds);

    impl Sphere {
        fn new(dimension: usize) -> Result<Self> {
            Ok(Sphere(Bounds::uniform(dimension, -5.12, 5.12)?))
        }
    }

    impl Problem for Sphere {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn evaluate(&self, x: &[f64]) -> EvaluationResult {
            Ok(Evaluation::feasible(x.iter().map(|v| v * v).sum()))
        }
    }

    fn stepped(engine: AnyEngine) -> Run<AnyEngine> {
        let sphere = Sphere::new(3).unwrap();
        let options = RunOptions::new(Termination::new().max_iterations(20), 4);
        let mut run = Run::new(engine, sphere.bounds(), options).unwrap();
        for _ in 0..3 {
            let results: Vec<_> = run.ask().chunks(3).map(|x| sphere.evaluate(x)).collect();
            run.tell(&results).unwrap();
        }
        run
    }

    /// A checkpoint whose state does not fit its engine (as a file with a
    /// forged checksum could hold) is refused with an error, never read
    /// into a run that would index out of bounds.
    #[test]
    fn a_state_that_does_not_fit_its_engine_is_refused() {
        let pso = AnyEngine::from(Pso::new().population(6));
        let bounds = Sphere::new(3).unwrap().bounds().clone();
        let good = stepped(pso.clone());
        let options = good.options.clone();
        assert!(good.fits());
        let read = |run: &Run<AnyEngine>| {
            let bytes = run.to_checkpoint_bytes().unwrap();
            Run::from_checkpoint_bytes(pso.clone(), &bounds, &options, &bytes)
        };
        assert!(read(&good).is_ok());

        let mut forged = good.clone();
        forged.phase = stepped(De::new().population(6).into()).phase;
        assert!(!forged.fits());
        let e = read(&forged).unwrap_err().to_string();
        assert!(e.contains("does not fit"), "{e}");

        let mut forged = good.clone();
        forged.best_point.push(0.0);
        assert!(read(&forged).is_err());

        let mut forged = good.clone();
        forged.pending = Some(7);
        assert!(read(&forged).is_err());

        let mut fresh = Run::new(pso.clone(), &bounds, options.clone()).unwrap();
        if let Phase::Initial(points) = &mut fresh.phase {
            points.pop();
        }
        assert!(read(&fresh).is_err());
    }
}
