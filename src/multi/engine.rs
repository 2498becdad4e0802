//! What a multi-objective search algorithm is: [`FrontEngine`], the
//! ask/tell state machine a [`FrontRun`](super::FrontRun) drives, as
//! [`Engine`](crate::Engine) is for one objective.

use crate::engine::SearchRng;
use crate::error::Result;
use crate::problem::Bounds;
use crate::termination::Termination;

use super::population::Scored;

/// What a [`FrontEngine`] may read, and draw from, while it proposes
/// candidates or learns from their evaluations.
#[derive(Debug)]
#[non_exhaustive]
pub struct FrontContext<'a> {
    /// The problem's box: every candidate must lie in it.
    pub bounds: &'a Bounds,
    /// Objectives a point.
    pub objective_count: usize,
    /// The run's only random stream.
    pub rng: &'a mut SearchRng,
    /// Iterations completed.
    pub iteration: usize,
    /// How far the run has gone, in `[0, 1]`, by the tighter of its
    /// iteration and evaluation limits.
    pub progress: Option<f64>,
}

/// A multi-objective search algorithm as a state machine, driven by a
/// [`FrontRun`](super::FrontRun) exactly as an [`Engine`](crate::Engine)
/// is by a [`Run`](crate::Run): [`start`](FrontEngine::start) with the
/// evaluated initial population, then [`ask`](FrontEngine::ask) and
/// [`tell`](FrontEngine::tell) in turn. The engine value holds settings
/// only; everything that changes lives in the state, and every random
/// number comes from the context, which is what makes a seed give the same
/// run on any number of threads.
///
/// [`Nsga2`](super::Nsga2) is written this way.
pub trait FrontEngine {
    /// Everything that changes during a run.
    type State;

    /// A short name for tables and logs ("NSGA-II").
    fn name(&self) -> &str;

    /// Checks every setting against the run's termination.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// first bad setting.
    fn validate(&self, termination: &Termination) -> Result<()>;

    /// Checks the settings against the problem's objective count (an
    /// engine whose settings have one, as reference directions do).
    /// Called before the first evaluation; the default accepts any.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// setting.
    fn check_objectives(&self, objective_count: usize) -> Result<()> {
        let _ = objective_count;
        Ok(())
    }

    /// The size of the initial population the run draws.
    fn population_size(&self) -> usize;

    /// The state after the evaluated initial population.
    fn start(&self, context: &mut FrontContext<'_>, initial: Scored) -> Self::State;

    /// Makes this iteration's candidates, inside the context's bounds.
    fn ask(&self, state: &mut Self::State, context: &mut FrontContext<'_>);

    /// The candidates of the last [`ask`](FrontEngine::ask), row after row.
    fn candidates<'s>(&self, state: &'s Self::State) -> &'s [f64];

    /// Learns from the candidates' objectives (row after row) and
    /// violations, in their order. Rows the run could not afford or could
    /// not evaluate arrive with infinite objectives and violation.
    fn tell(
        &self,
        state: &mut Self::State,
        context: &mut FrontContext<'_>,
        objectives: &[f64],
        violations: &[f64],
    );

    /// The current population.
    fn population<'s>(&self, state: &'s Self::State) -> &'s Scored;

    /// Whether the engine takes migrants through
    /// [`immigrate`](FrontEngine::immigrate): what
    /// [`FrontIslands`](super::FrontIslands) checks before its first
    /// evaluation. `false` by default.
    fn takes_migrants(&self) -> bool {
        false
    }

    /// Takes evaluated points from another island into the population, as
    /// the engine's own survival judges them against its members. Called
    /// between a [`tell`](FrontEngine::tell) and the next
    /// [`ask`](FrontEngine::ask), with points inside the bounds and finite
    /// values. The default does nothing.
    fn immigrate(
        &self,
        state: &mut Self::State,
        context: &mut FrontContext<'_>,
        migrants: &Scored,
    ) {
        let _ = (state, context, migrants);
    }

    /// Whether `state` is one these settings could make inside `bounds`
    /// with `objective_count` objectives (a checkpoint read back is
    /// checked with it). The default trusts the state.
    fn state_fits(&self, state: &Self::State, bounds: &Bounds, objective_count: usize) -> bool {
        let _ = (state, bounds, objective_count);
        true
    }
}
