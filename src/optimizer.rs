//! How a problem is minimised in one call: the [`Optimizer`] trait and its
//! implementation for every [`Engine`].

use crate::engine::Engine;
use crate::error::Result;
use crate::problem::Problem;
use crate::run::{NoObserver, Observer, Report, Run, RunOptions};
use crate::termination::Termination;

/// A minimiser: given a problem and the run's options, it returns a
/// [`Report`]. Configuration errors come back as `Err` before any
/// evaluation. Every [`Engine`] is one; the trait is object-safe, so
/// engines of different types fit in one list.
///
/// The same seed gives the same report, bit for bit, whatever the number
/// of threads (see [`Report::same_outcome`]).
///
/// ```
/// use hpsoga::{Optimizer, Pso, Termination, testfns::Sphere};
///
/// let problem = Sphere::new(5)?;
/// let report = Pso::default().minimize(&problem, &Termination::new().max_iterations(200), 1)?;
/// assert!(report.best.objective < 1e-6);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Optimizer {
    /// A short name for tables and logs ("PSO", "GA", "HPSOGA", "DE").
    fn name(&self) -> &str;

    /// Minimises `problem` with these options, calling `observer` after
    /// every iteration.
    ///
    /// # Errors
    /// An invalid termination, engine setting or initial population, found
    /// before any evaluation.
    fn minimize_with(
        &self,
        problem: &dyn Problem,
        options: &RunOptions,
        observer: &mut dyn Observer,
    ) -> Result<Report>;

    /// Minimises `problem` with the default options (Deb's feasibility
    /// rules, parallel where it pays) and no observer.
    ///
    /// # Errors
    /// As [`minimize_with`](Optimizer::minimize_with).
    fn minimize(
        &self,
        problem: &dyn Problem,
        termination: &Termination,
        seed: u64,
    ) -> Result<Report> {
        self.minimize_with(
            problem,
            &RunOptions::new(*termination, seed),
            &mut NoObserver,
        )
    }
}

impl<E: Engine + Clone> Optimizer for E {
    fn name(&self) -> &str {
        Engine::name(self)
    }

    fn minimize_with(
        &self,
        problem: &dyn Problem,
        options: &RunOptions,
        observer: &mut dyn Observer,
    ) -> Result<Report> {
        Run::new(self.clone(), problem.bounds(), options.clone())?.minimize(problem, observer)
    }
}
