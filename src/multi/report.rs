//! What a [`FrontRun`](super::FrontRun) is besides its engine
//! ([`FrontOptions`]), who watches it ([`FrontObserver`]) and what it gives
//! back ([`FrontReport`]).

use std::time::Duration;

use crate::parallel::Parallelism;
use crate::run::{Control, NoObserver};
use crate::termination::{StopReason, Termination};

use super::population::Scored;

/// What a [`FrontRun`](super::FrontRun) is besides its engine: when it ends, its seed and
/// where it evaluates.
///
/// ```
/// use hpsoga::{Parallelism, Termination};
/// use hpsoga::multi::FrontOptions;
/// let o = FrontOptions::new(Termination::new().max_evaluations(5_000), 3)
///     .parallelism(Parallelism::Serial);
/// assert_eq!(o.seed, 3);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct FrontOptions {
    /// When the run ends: an iteration or evaluation limit, and a stall
    /// limit counted in iterations that added nothing to the archive. A
    /// target value means nothing for several objectives and is refused.
    pub termination: Termination,
    /// The seed of the run's one random stream.
    pub seed: u64,
    /// Where batches are evaluated; the results do not depend on it.
    pub parallelism: Parallelism,
    /// The most points the archive keeps, or `None` (the default) for
    /// every non-dominated point. When the archive passes twice this, it
    /// is cut back to it by the nearest-neighbour pruning
    /// ([`Truncation::Neighbours`](super::Truncation::Neighbours)): each
    /// offer compares with every archived point, and in three objectives
    /// an archive of every non-dominated point grows to thousands.
    #[cfg_attr(feature = "serde", serde(default))]
    pub archive_capacity: Option<usize>,
}

impl FrontOptions {
    /// Ends by `termination`, draws from `seed`, evaluates where
    /// [`Parallelism::default`] says.
    pub fn new(termination: Termination, seed: u64) -> Self {
        FrontOptions {
            termination,
            seed,
            parallelism: Parallelism::default(),
            archive_capacity: None,
        }
    }

    /// With an archive of at most about `points` points (see
    /// [`archive_capacity`](Self::archive_capacity)).
    ///
    /// ```
    /// use hpsoga::Termination;
    /// use hpsoga::multi::{FrontRun, FrontOptions, MultiProblem, Nsga2};
    /// use hpsoga::testfns::Dtlz;
    ///
    /// let dtlz2 = Dtlz::new(2, 3)?;
    /// let options = FrontOptions::new(Termination::new().max_evaluations(10_000), 1).archive_capacity(200);
    /// let mut run = FrontRun::new(Nsga2::new(), dtlz2.bounds(), 3, options)?;
    /// let report = run.run(&dtlz2, &mut hpsoga::NoObserver)?;
    /// assert!(report.archive.len() <= 400);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn archive_capacity(mut self, points: usize) -> Self {
        self.archive_capacity = Some(points);
        self
    }

    /// Evaluates where `parallelism` says.
    pub fn parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }
}

/// What a [`FrontObserver`] sees after each iteration.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct FrontProgress<'a> {
    /// Iterations completed (0 after the initial population).
    pub iteration: usize,
    /// Points evaluated so far.
    pub evaluations: u64,
    /// The engine's population.
    pub population: &'a Scored,
    /// The archive: every point evaluated so far that no other dominates.
    pub archive: &'a Scored,
}

/// Watches a [`FrontRun`](super::FrontRun) after every iteration and may end it; any
/// `FnMut(&FrontProgress) -> Control` closure is one.
pub trait FrontObserver {
    /// Called once after the initial population and after every
    /// iteration.
    fn observe(&mut self, progress: &FrontProgress<'_>) -> Control;
}

impl<F: FnMut(&FrontProgress<'_>) -> Control> FrontObserver for F {
    fn observe(&mut self, progress: &FrontProgress<'_>) -> Control {
        self(progress)
    }
}

impl FrontObserver for NoObserver {
    fn observe(&mut self, _: &FrontProgress<'_>) -> Control {
        Control::Continue
    }
}

/// One iteration of a [`FrontReport`]'s history.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FrontRecord {
    /// Points evaluated by the end of the iteration.
    pub evaluations: u64,
    /// Points in the archive then.
    pub archive_size: usize,
}

/// What a [`FrontRun`](super::FrontRun) gives back.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct FrontReport {
    /// Every point evaluated in the run that no other evaluated point
    /// dominates under Deb's constrained domination: the feasible
    /// non-dominated points once one is feasible, in the order they were
    /// found.
    pub archive: Scored,
    /// The engine's last population (its
    /// [`nondominated`](Scored::nondominated) rows are what pymoo reports
    /// as a result).
    pub population: Scored,
    /// Points evaluated.
    pub evaluations: u64,
    /// Iterations after the initial population.
    pub iterations: usize,
    /// Evaluations that failed or gave a value that was not finite (or a
    /// negative violation), each kept as the worst point.
    pub invalid_evaluations: u64,
    /// Why the run ended.
    pub stop_reason: Option<StopReason>,
    /// One record an iteration, the initial population's first.
    pub history: Vec<FrontRecord>,
    /// Wall time spent in [`FrontRun::run`](super::FrontRun::run).
    pub elapsed: Duration,
}
