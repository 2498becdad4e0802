//! The one run loop every engine shares: [`Run`], driven by hand (ask and
//! tell) or to the end ([`Run::minimize`]), and the settings of a run
//! ([`RunOptions`]).

use std::time::{Duration, Instant};

use crate::engine::{Context, Engine, SearchRng};
use crate::error::{Error, Result};
use crate::local::{LocalReport, LocalSearch, Sink, Stage, run_stage};
use crate::optimizer::{
    Control, IterationRecord, Observer, Progress, Report, StopReason, Termination,
};
use crate::parallel::{Evaluator, Parallelism};
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation, EvaluationResult, Problem};
use crate::ranking::Ranking;

/// Everything about a run that is not the engine: when it ends, its seed,
/// how evaluations compare, where they are computed, and what it starts
/// from.
///
/// Defaults: [`Ranking::Feasibility`] (Deb's rules: a feasible point always
/// beats an infeasible one, so a constraint is never traded for objective),
/// [`Parallelism::default`], a uniform initial population.
///
/// ```
/// use hpsoga::{Parallelism, Ranking, RunOptions, Termination};
///
/// let options = RunOptions::new(Termination::new().max_iterations(100), 7)
///     .ranking(Ranking::Penalty)
///     .parallelism(Parallelism::Serial);
/// assert_eq!(options.seed(), 7);
/// assert_eq!(options.ranking_rule(), Ranking::Penalty);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct RunOptions {
    termination: Termination,
    seed: u64,
    ranking: Ranking,
    parallelism: Parallelism,
    initial_population: Option<Population>,
    local_search: Option<LocalSearch>,
}

impl RunOptions {
    /// A run that ends by `termination`, drawing from `seed`.
    pub fn new(termination: Termination, seed: u64) -> Self {
        RunOptions {
            termination,
            seed,
            ranking: Ranking::default(),
            parallelism: Parallelism::default(),
            initial_population: None,
            local_search: None,
        }
    }

    /// How evaluations compare, everywhere in the run.
    pub fn ranking(mut self, ranking: Ranking) -> Self {
        self.ranking = ranking;
        self
    }

    /// Where [`Run::minimize`] evaluates (results are identical either way).
    pub fn parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }

    /// Start from these points (a warm start). Up to the engine's
    /// population size; missing points are drawn uniformly after them.
    /// The points are evaluated again: their stored evaluations, if any,
    /// are not trusted across problems.
    pub fn initial_population(mut self, population: Population) -> Self {
        self.initial_population = Some(population);
        self
    }

    /// Follow the engine by a local refinement (a memetic stage): the
    /// engine stops at its share of the evaluation budget and
    /// [`Run::minimize`] spends the rest on [`LocalSearch`]'s solver. The
    /// termination needs an evaluation limit.
    ///
    /// ```
    /// use hpsoga::{De, LocalSearch, NoObserver, Problem, Run, RunOptions, Termination};
    /// use hpsoga::testfns::Rosenbrock;
    ///
    /// let problem = Rosenbrock::new(10)?;
    /// let budget = Termination::new().max_evaluations(20_000);
    /// let options = RunOptions::new(budget, 3).local_search(LocalSearch::new());
    /// let report = Run::new(De::new(), problem.bounds(), options)?
    ///     .minimize(&problem, &mut NoObserver)?;
    /// let local = report.local.as_ref().unwrap();
    /// assert_eq!(local.engine_evaluations, 12_000);
    /// assert!(report.evaluations <= 20_000);
    /// assert!(report.best.objective < 1e-6);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn local_search(mut self, local: LocalSearch) -> Self {
        self.local_search = Some(local);
        self
    }

    /// The same options with another seed.
    pub(crate) fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The local stage's settings, if there is one.
    pub fn local(&self) -> Option<&LocalSearch> {
        self.local_search.as_ref()
    }

    /// The termination rule.
    pub fn termination_rule(&self) -> &Termination {
        &self.termination
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The ranking.
    pub fn ranking_rule(&self) -> Ranking {
        self.ranking
    }

    /// The parallelism.
    pub fn parallelism_choice(&self) -> Parallelism {
        self.parallelism
    }

    /// The initial population, if one was given.
    pub fn initial(&self) -> Option<&Population> {
        self.initial_population.as_ref()
    }
}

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
    #[cfg_attr(feature = "serde", serde(skip))]
    evals: Vec<Evaluation>,
}

/// Most numbers a population's points may hold, population x dimension
/// (2^27, 1 GiB of `f64`): an engine keeps a few arrays of that size, so a
/// population beyond it would exhaust a machine's memory rather than run.
pub const MAX_POPULATION_VALUES: usize = 1 << 27;

impl<E: Engine> Run<E> {
    /// A run of `engine` inside `bounds`: checks every setting and the
    /// initial population, and draws the rest of the initial population.
    ///
    /// # Errors
    /// A bad termination ([`Termination::validate`], or an evaluation limit
    /// of 0), a bad engine setting ([`Engine::validate`]), or an initial
    /// population of another dimension, outside the bounds or larger than
    /// the engine's population, or a population whose points would hold
    /// more than [`MAX_POPULATION_VALUES`] numbers (checked before anything
    /// is allocated).
    pub fn new(engine: E, bounds: &Bounds, options: RunOptions) -> Result<Self> {
        let termination = options.termination;
        termination.validate()?;
        if termination.evaluation_limit() == Some(0) {
            return Err(Error::setting(
                "max_evaluations",
                0,
                "at least 1 evaluation",
            ));
        }
        engine.validate(&termination)?;
        if let Some(local) = &options.local_search {
            local.validate()?;
            if termination.evaluation_limit().is_none() {
                return Err(Error::setting(
                    "local_search",
                    "a local stage without an evaluation limit",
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
        let mut rng = SearchRng::from_seed(options.seed);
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
                    &self.options,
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

        let mut context = context(
            &self.bounds,
            &self.options,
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
        engine_limit(&self.options)
    }

    fn limit_reached(&self) -> Option<StopReason> {
        let t = &self.options.termination;
        if let Some(target) = t.target_value() {
            let reached = self.best.is_valid()
                && match self.options.ranking {
                    Ranking::Penalty => self.best.penalized() <= target,
                    Ranking::Feasibility => {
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
        if t.iteration_limit().is_some_and(|n| self.iterations >= n) {
            return Some(StopReason::MaxIterations);
        }
        if t.stall_limit().is_some_and(|k| self.since_improvement >= k) {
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

    /// The `count` best members of the engine's
    /// [`memory`](Engine::memory) (a swarm's personal bests, a population),
    /// best first under the run's ranking, the lower row first among
    /// equals: what an island sends its neighbours. Fewer when the memory
    /// is smaller; none before the initial population is evaluated.
    ///
    /// ```
    /// use hpsoga::{NoObserver, Problem, Pso, Run, RunOptions, Termination, testfns::Sphere};
    ///
    /// let sphere = Sphere::new(2)?;
    /// let mut run = Run::new(Pso::new().population(10), sphere.bounds(),
    ///     RunOptions::new(Termination::new().max_iterations(5), 1))?;
    /// run.minimize(&sphere, &mut NoObserver)?;
    /// let best = run.emigrants(3);
    /// assert_eq!(best.len(), 3);
    /// assert_eq!(best.evaluations()[0], run.best());
    /// assert!(best.evaluations()[0].objective <= best.evaluations()[2].objective);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn emigrants(&self, count: usize) -> Population {
        let dim = self.bounds.dimension();
        let Phase::Running(state) = &self.phase else {
            return Population::from_parts(dim, Vec::new(), Vec::new());
        };
        let memory = self.engine.memory(state);
        let order = ranked_rows(self.options.ranking, memory.evaluations());
        let mut points = Vec::with_capacity(count.min(order.len()) * dim);
        let mut evaluations = Vec::with_capacity(count.min(order.len()));
        for &i in order.iter().take(count) {
            points.extend_from_slice(memory.point(i));
            evaluations.push(memory.evaluations()[i]);
        }
        Population::from_parts(dim, points, evaluations)
    }

    /// Takes in evaluated points from elsewhere (migrants from another
    /// island): the best migrant is offered the worst member of the
    /// engine's [`memory`](Engine::memory), the second best the second
    /// worst, and so on; each replaces its member only if strictly better
    /// under the run's ranking ([`Engine::replace`]). A migrant better than
    /// the run's best becomes its best. Migrants cost no evaluation here:
    /// they were evaluated where they came from. Returns how many were
    /// taken in.
    ///
    /// ```
    /// use hpsoga::{Evaluation, NoObserver, Population, Problem, Pso, Run, RunOptions,
    ///              Termination, testfns::Sphere};
    ///
    /// let sphere = Sphere::new(2)?;
    /// let mut run = Run::new(Pso::new().population(10), sphere.bounds(),
    ///     RunOptions::new(Termination::new().max_iterations(100), 1))?;
    /// for _ in 0..3 {
    ///     let results: Vec<_> = run.ask().chunks(2).map(|x| sphere.evaluate(x)).collect();
    ///     run.tell(&results)?;
    /// }
    /// let origin = Population::with_evaluations(2, vec![0.0, 0.0], vec![Evaluation::feasible(0.0)])?;
    /// assert_eq!(run.immigrate(&origin)?, 1);
    /// assert_eq!(run.best_point(), &[0.0, 0.0]);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] before the initial population is evaluated,
    /// between an [`ask`](Self::ask) and its [`tell`](Self::tell), or after
    /// the run has ended; [`Error::InvalidSetting`] when the engine does
    /// not [take migrants](Engine::takes_migrants) or the migrants are not
    /// evaluated; the errors of [`Population::check_within`] for migrants
    /// of another dimension or outside the bounds. The run is unchanged by
    /// any of them.
    pub fn immigrate(&mut self, migrants: &Population) -> Result<usize> {
        if self.stop.is_some() {
            return Err(Error::OutOfOrder("immigrate after the run has ended"));
        }
        if self.pending.is_some() {
            return Err(Error::OutOfOrder("immigrate between an ask and its tell"));
        }
        if !self.engine.takes_migrants() {
            return Err(Error::setting(
                "engine",
                self.engine.name().to_string(),
                "an engine that takes migrants (Engine::takes_migrants)",
            ));
        }
        if !migrants.is_empty() && !migrants.is_evaluated() {
            return Err(Error::setting(
                "migrants",
                "points without evaluations",
                "evaluated points",
            ));
        }
        migrants.check_within(&self.bounds)?;
        let ranking = self.options.ranking;
        let Phase::Running(state) = &mut self.phase else {
            return Err(Error::OutOfOrder(
                "immigrate before the initial population is evaluated",
            ));
        };
        let incoming = ranked_rows(ranking, migrants.evaluations());
        let memory = self.engine.memory(state);
        let mut worst_first = ranked_rows(ranking, memory.evaluations());
        worst_first.reverse();
        let mut taken = 0;
        for (&m, slot) in incoming.iter().zip(worst_first) {
            // Invalid results are WORST inside a run; a migrant is held to
            // the same rule as an evaluation.
            let e = admit(&Ok(migrants.evaluations()[m]), &mut 0);
            let member = self.engine.memory(state).evaluations()[slot];
            if ranking.is_better(&e, &member) {
                self.engine.replace(state, slot, migrants.point(m), e);
                offer(
                    ranking,
                    (&mut self.best, &mut self.best_point),
                    e,
                    migrants.point(m),
                );
                taken += 1;
            }
        }
        Ok(taken)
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

    /// Evaluates with `problem` until the run ends, calling `observer`
    /// after every iteration (the initial population's included), and
    /// returns the report. Evaluation runs where the options'
    /// [`Parallelism`] says; the results do not depend on it.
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

    /// The local stage at the end of [`minimize`](Self::minimize): unless
    /// the observer stopped the run or its target was reached, it refines,
    /// and the observer sees the run once more.
    pub(crate) fn refine_after(
        &mut self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
    ) -> Result<()> {
        let wanted = !matches!(
            self.stop,
            Some(StopReason::ObserverStop | StopReason::TargetReached)
        );
        if wanted && self.options.local_search.is_some() && self.local.is_none() {
            let clock = Instant::now();
            let before = self.elapsed;
            self.refine(problem)?;
            self.elapsed = before + clock.elapsed();
            // The run has ended either way; what the observer answers does
            // not matter any more.
            let _ = observer.observe(&self.progress());
        }
        Ok(())
    }

    /// Runs the options' [`LocalSearch`] now, once the engine has ended
    /// (what [`minimize`](Self::minimize) does by itself; call it after an
    /// [`ask`](Self::ask)/[`tell`](Self::tell) loop of your own), and
    /// returns what it did. It spends what is left of the evaluation
    /// budget; every point it evaluates counts in the run's evaluations and
    /// history, and may become its best; [`stop_reason`](Self::stop_reason)
    /// stays why the engine stopped, and each start's reason is in the
    /// report. A second call returns the first call's report.
    ///
    /// ```
    /// use hpsoga::{De, LocalSearch, Problem, Run, RunOptions, Termination};
    /// use hpsoga::testfns::Sphere;
    ///
    /// let sphere = Sphere::new(3)?;
    /// let options = RunOptions::new(Termination::new().max_evaluations(1_000), 1)
    ///     .local_search(LocalSearch::new().budget_share(0.5));
    /// let mut run = Run::new(De::new().population(10), sphere.bounds(), options)?;
    /// while !run.is_finished() {
    ///     let results: Vec<_> = run.ask().chunks(3).map(|x| sphere.evaluate(x)).collect();
    ///     run.tell(&results)?;
    /// }
    /// assert_eq!(run.evaluations(), 500);
    /// let local = run.refine(&sphere)?;
    /// assert!(local.evaluations > 0 && local.evaluations <= 500);
    /// assert!(run.best().objective < 1e-8);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::OutOfOrder`] while the engine is still running,
    /// [`Error::InvalidSetting`] when the options have no local search or
    /// the problem is not the run's.
    pub fn refine(&mut self, problem: &dyn Problem) -> Result<&LocalReport> {
        self.check_problem(problem)?;
        let Some(settings) = self.options.local_search.clone() else {
            return Err(Error::setting(
                "local_search",
                "none",
                "RunOptions::local_search before the run starts",
            ));
        };
        if self.stop.is_none() {
            return Err(Error::OutOfOrder("refine before the engine has ended"));
        }
        if self.local.is_none() {
            let limit = self.options.termination.evaluation_limit().unwrap_or(0);
            let memory = match &self.phase {
                Phase::Initial(_) => PopulationView::new(self.bounds.dimension(), &[], &[]),
                Phase::Running(state) => self.engine.memory(state),
            };
            let starts = crate::local::choose_starts(
                &self.bounds,
                self.options.ranking,
                (&self.best_point, self.best),
                memory,
                settings.start_count(),
                settings.min_separation,
            );
            let engine_evaluations = self.evaluations;
            let stage = Stage {
                problem,
                settings: &settings,
                ranking: self.options.ranking,
                parallelism: self.options.parallelism,
                budget: limit.saturating_sub(self.evaluations),
                starts,
            };
            let starts = run_stage(stage, &mut RunSink(self));
            self.local = Some(LocalReport {
                evaluations: self.evaluations - engine_evaluations,
                engine_evaluations,
                starts,
            });
        }
        Ok(self.local.get_or_insert_with(LocalReport::default))
    }

    /// What the local stage did, once it has run.
    pub fn local_report(&self) -> Option<&LocalReport> {
        self.local.as_ref()
    }

    /// Whether a run read back from a checkpoint is one its engine could
    /// have made: the initial points or the engine's state of the
    /// population's sizes, a best point of the dimension, a pending ask
    /// within the candidates.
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

    /// Counts, ranks and records one evaluation of the local stage.
    fn record_local(&mut self, x: &[f64], result: &EvaluationResult) {
        let e = self.count_local(result);
        offer(
            self.options.ranking,
            (&mut self.best, &mut self.best_point),
            e,
            x,
        );
    }

    /// Counts one evaluation of the local stage (an invalid one as
    /// invalid); what it counts as.
    fn count_local(&mut self, result: &EvaluationResult) -> Evaluation {
        self.evaluations += 1;
        admit(result, &mut self.invalid)
    }

    /// One step of the local stage in the history.
    fn close_local_step(&mut self) {
        self.iterations += 1;
        self.history.push(IterationRecord {
            evaluations: self.evaluations,
            best: self.best,
        });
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

    fn check_problem(&self, problem: &dyn Problem) -> Result<()> {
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

/// The evaluation a result counts as: itself when it is valid, else the
/// worst, counted in `invalid`.
pub(crate) fn admit(result: &EvaluationResult, invalid: &mut u64) -> Evaluation {
    match result {
        Ok(e) if e.is_valid() => *e,
        _ => {
            *invalid += 1;
            Evaluation::WORST
        }
    }
}

/// The rows of `evaluations`, best first under `ranking`; a stable sort,
/// so the lower row comes first among equals.
pub(crate) fn ranked_rows(ranking: Ranking, evaluations: &[Evaluation]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..evaluations.len()).collect();
    order.sort_by(|&a, &b| ranking.compare(&evaluations[a], &evaluations[b]));
    order
}

/// Makes `(e, x)` the best if there is none yet or it is better under the
/// ranking; whether it did.
pub(crate) fn offer(
    ranking: Ranking,
    (best, best_point): (&mut Evaluation, &mut Vec<f64>),
    e: Evaluation,
    x: &[f64],
) -> bool {
    let better = best_point.is_empty() || ranking.is_better(&e, best);
    if better {
        *best = e;
        best_point.clear();
        best_point.extend_from_slice(x);
    }
    better
}

/// What an engine sees, from the run's parts (borrowed field by field, so
/// that the engine's state can be borrowed beside it).
fn context<'a>(
    bounds: &'a Bounds,
    options: &RunOptions,
    rng: &'a mut SearchRng,
    (best_point, best): (&'a [f64], Evaluation),
    (iterations, evaluations): (usize, u64),
) -> Context<'a> {
    Context {
        bounds,
        ranking: options.ranking,
        rng,
        best_point,
        best,
        iteration: iterations,
        progress: progress_of(options, iterations, evaluations),
    }
}

/// The evaluations the engine may spend under `options`: the limit, less
/// the local stage's share (rounded down) when there is one.
fn engine_limit(options: &RunOptions) -> Option<u64> {
    let limit = options.termination.evaluation_limit()?;
    Some(match &options.local_search {
        Some(local) => limit - (limit as f64 * local.share()) as u64,
        None => limit,
    })
}

/// How far the engine has gone, in [0, 1], by the tighter of the iteration
/// limit and its evaluation limit ([`engine_limit`]: a schedule ends where
/// the engine does, before a local stage); `None` when neither is set.
fn progress_of(options: &RunOptions, iterations: usize, evaluations: u64) -> Option<f64> {
    let termination = &options.termination;
    let by_iter = termination.iteration_limit().map(|n| {
        if n == 0 {
            1.0
        } else {
            iterations as f64 / n as f64
        }
    });
    let by_eval = engine_limit(options).map(|n| evaluations as f64 / n.max(1) as f64);
    match (by_iter, by_eval) {
        (Some(a), Some(b)) => Some(a.max(b).min(1.0)),
        (Some(a), None) | (None, Some(a)) => Some(a.min(1.0)),
        (None, None) => None,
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

/// The run as the local stage's sink.
struct RunSink<'r, E: Engine>(&'r mut Run<E>);

impl<E: Engine> Sink for RunSink<'_, E> {
    fn record(&mut self, x: &[f64], result: &EvaluationResult) {
        self.0.record_local(x, result);
    }
    fn count(&mut self, result: &EvaluationResult) {
        self.0.count_local(result);
    }
    fn step(&mut self) {
        self.0.close_local_step();
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;
    use crate::testfns::Sphere;
    use crate::{AnyEngine, De, Pso};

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
