//! The three engines: [`Pso`], [`Ga`] and the paper's hybrid [`Hpsoga`].
//!
//! Each is a plain settings value; [`Optimizer::minimize`](crate::Optimizer)
//! runs it. Settings are checked when a run starts, before any evaluation.

mod driver;
mod ga;
mod genetic;
mod hpsoga;
mod pso;
mod swarm;

pub use ga::Ga;
pub use hpsoga::{Hpsoga, VelocityAfterGa};
pub use pso::Pso;
pub use swarm::Inertia;

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::problem::Bounds;

/// The generator every engine uses: ChaCha with 8 rounds, whose output for
/// a given seed `rand_chacha` documents as stable across versions and
/// platforms.
pub(crate) fn rng_from_seed(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Fills `points` (rows of `bounds.dimension()`) uniformly inside `bounds`.
pub(crate) fn uniform_points<R: Rng + ?Sized>(bounds: &Bounds, points: &mut [f64], rng: &mut R) {
    for row in points.chunks_exact_mut(bounds.dimension()) {
        for ((x, &lo), &hi) in row.iter_mut().zip(bounds.lower()).zip(bounds.upper()) {
            *x = (lo + (hi - lo) * rng.random::<f64>()).clamp(lo, hi);
        }
    }
}

/// Checks a population size against an engine's minimum.
pub(crate) fn check_population(size: usize, minimum: usize) -> Result<()> {
    if size >= minimum {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: "population",
            value: size.to_string(),
            expected: if minimum == 2 {
                "at least 2 individuals"
            } else {
                "at least the engine's minimum"
            },
        })
    }
}
