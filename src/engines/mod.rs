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
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::error::{Error, Result};
use crate::problem::Bounds;

/// The generator every engine uses: xoshiro256++ (Blackman and Vigna),
/// seeded through SplitMix64. Both are fixed algorithms with published
/// reference outputs, so a seed gives the same stream on every platform and
/// in every version; at under a nanosecond a draw it is 2.5 times faster
/// than ChaCha8 on the swarm's hot loop, which needs two uniforms per
/// coordinate per move.
pub(crate) fn rng_from_seed(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// Where a population is evaluated. Results are identical under every
/// choice: only the speed differs.
///
/// Without the `parallel` feature every choice evaluates on the calling
/// thread.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parallelism {
    /// On the calling thread.
    Serial,
    /// Spread over rayon's thread pool, in a few slices per thread.
    Parallel,
    /// Time the initial population on the calling thread, and go parallel
    /// for the rest of the run only if one batch took 0.5 ms or more. The
    /// default with the `parallel` feature: a cheap objective (a test
    /// function, tens of nanoseconds) would run several times slower
    /// spread over threads, an expensive one (a simulation) scales.
    Auto,
}

impl Default for Parallelism {
    fn default() -> Self {
        if cfg!(feature = "parallel") {
            Parallelism::Auto
        } else {
            Parallelism::Serial
        }
    }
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
