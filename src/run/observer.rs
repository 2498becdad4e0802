//! Who watches a run: the [`Observer`] trait, what it sees ([`Progress`])
//! and what it may answer ([`Control`]).

use crate::population::PopulationView;
use crate::problem::Evaluation;

/// What an [`Observer`] sees after each iteration.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Iterations completed (0 after the initial population).
    pub iteration: usize,
    /// Points evaluated so far.
    pub evaluations: u64,
    /// Best evaluation so far.
    pub best: Evaluation,
    /// Best point so far.
    pub best_point: &'a [f64],
    /// Mean penalised value of the current population's valid evaluations
    /// (NaN when none is valid).
    pub mean: f64,
    /// The current population and its evaluations (for plots of the swarm).
    pub population: PopulationView<'a>,
}

/// An observer's answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[must_use]
pub enum Control {
    /// Go on.
    Continue,
    /// End the run now, with [`StopReason::ObserverStop`](crate::StopReason::ObserverStop).
    Stop,
}

/// Watches a run after every iteration and may end it. Progress bars,
/// logging and live plots are observers; engines print nothing.
///
/// Any `FnMut(&Progress) -> Control` closure is an observer.
///
/// ```
/// use hpsoga::{Control, Observer, Progress};
/// let mut calls = 0;
/// let mut obs = |p: &Progress| {
///     calls += 1;
///     if p.iteration >= 10 { Control::Stop } else { Control::Continue }
/// };
/// # let _ = &mut obs as &mut dyn Observer;
/// ```
pub trait Observer {
    /// Called once after the initial population and once after every
    /// iteration.
    fn observe(&mut self, progress: &Progress<'_>) -> Control;
}

impl<F: FnMut(&Progress<'_>) -> Control> Observer for F {
    fn observe(&mut self, progress: &Progress<'_>) -> Control {
        self(progress)
    }
}

/// An observer that watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _: &Progress<'_>) -> Control {
        Control::Continue
    }
}
