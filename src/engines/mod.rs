//! The engines: [`Pso`], [`Ga`], the paper's hybrid [`Hpsoga`], and
//! differential evolution: [`De`] (jDE) and [`Lshade`] (L-SHADE, jSO);
//! and the evolution strategy [`Cmaes`] (CMA-ES with restarts).
//!
//! Each is a plain settings value that implements [`Engine`](crate::Engine);
//! a [`Run`](crate::Run) drives it. The swarm move and the genetic step are
//! settings values of their own ([`SwarmMove`], [`GeneticStep`]), shared by
//! the engines made of them. Settings are checked when a run starts, before
//! any evaluation.

mod any;
mod cmaes;
mod de;
mod ga;
mod genetic;
mod hpsoga;
mod pso;
mod shade;
mod swarm;

pub use any::{AnyEngine, AnyState};
pub use cmaes::{Cmaes, CmaesState, Restarts};
pub use de::{De, DeState};
pub use ga::{Ga, GaState};
pub use genetic::GeneticStep;
pub use hpsoga::{BreedFrom, Hpsoga, HpsogaState, HybridSchedule, Mating, VelocityAfterGa};
pub use pso::{Pso, PsoState};
pub use shade::{Lshade, LshadeState, ShadeVariant};
pub use swarm::{Inertia, SwarmMove, Topology};

use crate::error::{Error, Result};

/// Checks a population size against an engine's minimum.
pub(crate) fn check_population(size: usize, minimum: usize) -> Result<()> {
    if size >= minimum {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: "population",
            value: size.to_string(),
            expected: match minimum {
                2 => "at least 2 individuals",
                4 => "at least 4 individuals",
                _ => "at least the engine's minimum",
            },
        })
    }
}
