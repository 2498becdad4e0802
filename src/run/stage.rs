//! What runs after an engine on the same run, budget and counter: the
//! [`Stage`] trait, what a stage is handed ([`StageInput`]) and where it
//! hands its evaluations ([`StageSink`]).
//!
//! The run loop knows a stage only through this trait: a local solver
//! ([`LocalSearch`](crate::LocalSearch)), basin hopping around one
//! ([`BasinHopping`](crate::BasinHopping)) or a user's own are set the same
//! way, with [`RunOptions::stage`](super::RunOptions::stage), and islands
//! run them the same way too.

use std::fmt;
use std::sync::Arc;

use crate::error::Result;
use crate::parallel::Parallelism;
use crate::population::PopulationView;
use crate::problem::{Evaluation, EvaluationResult, Problem};
use crate::ranking::Ranking;

use super::{Control, LocalStart};

/// Where a stage hands every evaluation it makes: the run, which counts
/// it against the budget, ranks it for its best point and keeps its
/// history.
///
/// A stage must hand over every evaluation it makes, in a fixed order (the
/// order may not depend on the threads), so that a seed gives the same
/// run on any number of threads.
pub trait StageSink {
    /// One evaluation of the point `x`: counted, and the run's best if it
    /// beats it.
    fn record(&mut self, x: &[f64], result: &EvaluationResult);
    /// One evaluation the stage knows cannot beat the run's best (it did
    /// not beat an earlier point of the same stage): counted, never
    /// ranked.
    fn count(&mut self, result: &EvaluationResult);
    /// The end of one step of the stage (a solver's iterate and its
    /// neighbours): one entry of the run's history, which the run's
    /// observer sees. [`Control::Stop`] when the observer asked the run
    /// to end: the stage should then return what it has, making no more
    /// evaluations.
    fn step(&mut self) -> Control;
}

/// What a stage is handed when the engine has ended.
#[derive(Clone, Copy)]
#[non_exhaustive]
pub struct StageInput<'a> {
    /// The problem the run minimises.
    pub problem: &'a dyn Problem,
    /// How evaluations compare, the same as in the run.
    pub ranking: Ranking,
    /// Where the run evaluates (results never depend on it).
    pub parallelism: Parallelism,
    /// Evaluations the stage may spend: what the run's limit leaves.
    pub budget: u64,
    /// The run's best point so far (empty if the run evaluated nothing).
    pub best_point: &'a [f64],
    /// Its evaluation.
    pub best: Evaluation,
    /// The best points the engine remembers
    /// ([`Engine::memory`](crate::Engine::memory)), with their
    /// evaluations: where a multi-start stage may begin.
    pub memory: PopulationView<'a>,
    /// A seed for the stage's own random draws, derived from the run's:
    /// the same run gives the same seed.
    pub seed: u64,
}

impl fmt::Debug for StageInput<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("StageInput")
            .field("dimension", &self.problem.dimension())
            .field("ranking", &self.ranking)
            .field("parallelism", &self.parallelism)
            .field("budget", &self.budget)
            .field("best_point", &self.best_point)
            .field("best", &self.best)
            .field("memory", &self.memory)
            .field("seed", &self.seed)
            .finish()
    }
}

impl<'a> StageInput<'a> {
    /// The input of a stage run by hand, outside a run: from `best_point`
    /// (with its `best` evaluation), with `budget` evaluations, Deb's
    /// ranking, the default parallelism, no engine memory and seed 0.
    ///
    /// ```
    /// use hpsoga::{LocalSearch, Problem, Stage, StageInput, StageSink};
    /// use hpsoga::testfns::Sphere;
    ///
    /// /// Counts what the stage spends.
    /// #[derive(Default)]
    /// struct Count(u64);
    /// impl StageSink for Count {
    ///     fn record(&mut self, _: &[f64], _: &hpsoga::EvaluationResult) { self.0 += 1 }
    ///     fn count(&mut self, _: &hpsoga::EvaluationResult) { self.0 += 1 }
    ///     fn step(&mut self) -> hpsoga::Control { hpsoga::Control::Continue }
    /// }
    ///
    /// let sphere = Sphere::new(3)?;
    /// let x0 = [1.0, -2.0, 0.5];
    /// let e0 = sphere.evaluate(&x0).expect("the sphere never fails");
    /// let mut spent = Count::default();
    /// let starts = LocalSearch::new().run(StageInput::new(&sphere, &x0, e0, 2_000), &mut spent)?;
    /// assert!(spent.0 <= 2_000);
    /// assert!(starts[0].to.objective < 1e-10);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn new(
        problem: &'a dyn Problem,
        best_point: &'a [f64],
        best: Evaluation,
        budget: u64,
    ) -> Self {
        StageInput {
            problem,
            ranking: Ranking::default(),
            parallelism: Parallelism::default(),
            budget,
            best_point,
            best,
            memory: PopulationView::new(problem.dimension(), &[], &[]),
            seed: 0,
        }
    }

    /// The same input with another budget.
    #[must_use]
    pub fn with_budget(mut self, budget: u64) -> Self {
        self.budget = budget;
        self
    }

    /// The same input starting from another point (and no engine memory).
    #[must_use]
    pub fn with_start(mut self, point: &'a [f64], evaluation: Evaluation) -> Self {
        self.best_point = point;
        self.best = evaluation;
        self.memory = PopulationView::new(self.problem.dimension(), &[], &[]);
        self
    }

    /// The same input with another seed.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The same input with another ranking.
    #[must_use]
    pub fn with_ranking(mut self, ranking: Ranking) -> Self {
        self.ranking = ranking;
        self
    }

    /// The same input with another parallelism.
    #[must_use]
    pub fn with_parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }
}

/// What runs after an engine, on the same run: its budget's remaining
/// share, its counter, its best point and its history (pagmo's meta-
/// algorithms, argmin's solver after solver).
///
/// The run stops its engine at `1 - budget_share()` of the evaluation
/// limit, then calls [`run`](Stage::run) once with what is left. Every
/// evaluation the stage makes goes through the [`StageSink`]; each start
/// it makes is reported as a [`LocalStart`], and the run's report gathers
/// them in [`Report::local`](crate::Report::local).
///
/// A stage of one's own is one new type:
///
/// ```
/// use hpsoga::{Control, De, LocalStart, LocalStop, NoObserver, Problem, Result, Run,
///              RunOptions, Stage, StageInput, StageSink, Termination, testfns::Sphere};
///
/// /// Halves the best point towards the origin, as long as that helps.
/// #[derive(Debug)]
/// struct Shrink;
///
/// impl Stage for Shrink {
///     fn name(&self) -> &str { "shrink" }
///     fn budget_share(&self) -> f64 { 0.1 }
///     fn validate(&self) -> Result<()> { Ok(()) }
///     fn run(&self, input: StageInput<'_>, sink: &mut dyn StageSink) -> Result<Vec<LocalStart>> {
///         let (mut x, mut e) = (input.best_point.to_vec(), input.best);
///         let mut spent = 0;
///         while spent < input.budget {
///             let y: Vec<f64> = x.iter().map(|v| v / 2.0).collect();
///             let result = input.problem.evaluate(&y);
///             sink.record(&y, &result);
///             let control = sink.step();
///             spent += 1;
///             if control == Control::Stop {
///                 break;
///             }
///             match result {
///                 Ok(f) if input.ranking.is_better(&f, &e) => (x, e) = (y, f),
///                 _ => break,
///             }
///         }
///         Ok(vec![LocalStart::new(input.best, e, x, spent, spent as usize, LocalStop::Stalled)])
///     }
/// }
///
/// let sphere = Sphere::new(2)?;
/// let options = RunOptions::new(Termination::new().max_evaluations(1_000), 1).stage(Shrink);
/// let report = Run::new(De::new().population(10), sphere.bounds(), options)?
///     .minimize(&sphere, &mut NoObserver)?;
/// let stage = report.local.as_ref().expect("the stage ran");
/// assert_eq!(stage.engine_evaluations, 900);
/// assert!(stage.evaluations >= 1 && report.evaluations <= 1_000);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Stage: fmt::Debug + Send + Sync {
    /// A short name for tables and logs ("SLSQP", "basin hopping").
    fn name(&self) -> &str;

    /// The share of the run's evaluation limit the stage takes, in
    /// `(0, 1)`; the engine stops at the rest.
    fn budget_share(&self) -> f64;

    /// Checks every setting; called before the run's first evaluation.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the first
    /// bad value.
    fn validate(&self) -> Result<()>;

    /// Checks that the stage can run on `problem` (its size, the memory it
    /// would need); called when the run first meets the problem, before
    /// its first evaluation. Accepts every problem by default.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming what
    /// the stage cannot do.
    fn check_problem(&self, problem: &dyn crate::Problem) -> Result<()> {
        let _ = problem;
        Ok(())
    }

    /// Runs the stage on `input.budget` evaluations at most, handing every
    /// evaluation to `sink`, and returns each start it made.
    ///
    /// It must never ask the problem for a point outside its bounds, and
    /// must not spend more than the budget.
    ///
    /// # Errors
    /// Whatever the stage cannot recover from; the run ends with it.
    fn run(&self, input: StageInput<'_>, sink: &mut dyn StageSink) -> Result<Vec<LocalStart>>;

    /// What identifies the stage's settings, so that a checkpoint made
    /// with one stage resumes only with the same one; the `Debug` form by
    /// default.
    fn description(&self) -> String {
        format!("{self:?}")
    }
}

/// A stage held by a run's options: shared, compared and written by its
/// name, share and description.
#[derive(Clone)]
pub(crate) struct StageBox(pub(crate) Arc<dyn Stage>);

impl StageBox {
    pub(crate) fn new(stage: impl Stage + 'static) -> Self {
        StageBox(Arc::new(stage))
    }

    pub(crate) fn get(&self) -> &dyn Stage {
        &*self.0
    }
}

impl fmt::Debug for StageBox {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl PartialEq for StageBox {
    fn eq(&self, other: &Self) -> bool {
        self.0.name() == other.0.name()
            && self.0.budget_share().to_bits() == other.0.budget_share().to_bits()
            && self.0.description() == other.0.description()
    }
}

/// A stage read back from a file: its name, share and description, which
/// a checkpoint compares with the stage the resumed run is given. It
/// cannot run.
#[cfg(feature = "serde")]
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct StageRecord {
    name: String,
    share: f64,
    description: String,
}

#[cfg(feature = "serde")]
impl Stage for StageRecord {
    fn name(&self) -> &str {
        &self.name
    }
    fn budget_share(&self) -> f64 {
        self.share
    }
    fn validate(&self) -> Result<()> {
        Ok(())
    }
    fn run(&self, _: StageInput<'_>, _: &mut dyn StageSink) -> Result<Vec<LocalStart>> {
        Err(crate::Error::setting(
            "stage",
            self.name.clone(),
            "the stage itself: a stage read back from a file only names its settings",
        ))
    }
    fn description(&self) -> String {
        self.description.clone()
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for StageBox {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        StageRecord {
            name: self.0.name().to_string(),
            share: self.0.budget_share(),
            description: self.0.description(),
        }
        .serialize(serializer)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for StageBox {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        StageRecord::deserialize(deserializer).map(StageBox::new)
    }
}
