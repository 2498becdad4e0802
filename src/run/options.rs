//! The settings of a run that are not the engine: [`RunOptions`].

use crate::parallel::Parallelism;
use crate::population::Population;
use crate::ranking::Ranking;
use crate::termination::Termination;

use super::stage::{Stage, StageBox};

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
/// assert_eq!(options.get_ranking(), Ranking::Penalty);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct RunOptions {
    pub(crate) termination: Termination,
    pub(crate) seed: u64,
    pub(crate) ranking: Ranking,
    pub(crate) parallelism: Parallelism,
    pub(crate) initial_population: Option<Population>,
    pub(crate) stage: Option<StageBox>,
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
            stage: None,
        }
    }

    /// How evaluations compare, everywhere in the run.
    pub fn ranking(mut self, ranking: Ranking) -> Self {
        self.ranking = ranking;
        self
    }

    /// Where [`Run::minimize`](super::Run::minimize) evaluates (results are identical either way).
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

    /// Follow the engine by a [`Stage`] on the same run (a memetic stage:
    /// [`LocalSearch`](crate::LocalSearch), or
    /// [`BasinHopping`](crate::BasinHopping) around it, or a stage of
    /// one's own): the engine stops at its share of the evaluation budget
    /// and [`Run::minimize`](super::Run::minimize) spends the rest on the
    /// stage. The termination needs an evaluation limit.
    ///
    /// ```
    /// use hpsoga::{De, LocalSearch, NoObserver, Problem, Run, RunOptions, Termination};
    /// use hpsoga::testfns::Rosenbrock;
    ///
    /// let problem = Rosenbrock::new(10)?;
    /// let budget = Termination::new().max_evaluations(20_000);
    /// let options = RunOptions::new(budget, 3).stage(LocalSearch::new());
    /// let report = Run::new(De::new(), problem.bounds(), options)?
    ///     .minimize(&problem, &mut NoObserver)?;
    /// let local = report.local.as_ref().unwrap();
    /// assert_eq!(local.engine_evaluations, 12_000);
    /// assert!(report.evaluations <= 20_000);
    /// assert!(report.best.objective < 1e-6);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn stage(mut self, stage: impl Stage + 'static) -> Self {
        self.stage = Some(StageBox::new(stage));
        self
    }

    /// The same options with another seed.
    pub(crate) fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The stage after the engine, if there is one.
    pub fn get_stage(&self) -> Option<&dyn Stage> {
        self.stage.as_ref().map(StageBox::get)
    }

    /// The termination rule.
    pub fn get_termination(&self) -> &Termination {
        &self.termination
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The ranking.
    pub fn get_ranking(&self) -> Ranking {
        self.ranking
    }

    /// The parallelism.
    pub fn get_parallelism(&self) -> Parallelism {
        self.parallelism
    }

    /// The initial population, if one was given.
    pub fn get_initial_population(&self) -> Option<&Population> {
        self.initial_population.as_ref()
    }
}

/// The evaluations the engine may spend under `options`: the limit, less
/// the local stage's share (rounded down) when there is one.
pub(crate) fn engine_limit(options: &RunOptions) -> Option<u64> {
    let limit = options.termination.get_max_evaluations()?;
    Some(match &options.stage {
        Some(stage) => limit - (limit as f64 * stage.get().budget_share()) as u64,
        None => limit,
    })
}

/// How far the engine has gone, in [0, 1], by the tighter of the iteration
/// limit and its evaluation limit ([`engine_limit`]: a schedule ends where
/// the engine does, before a local stage); `None` when neither is set.
pub(crate) fn progress_of(
    options: &RunOptions,
    iterations: usize,
    evaluations: u64,
) -> Option<f64> {
    crate::termination::progress(
        (options.termination.get_max_iterations(), iterations),
        (engine_limit(options), evaluations),
    )
}
