//! Multi-objective optimisation: problems with several objectives
//! ([`MultiProblem`]), Pareto dominance with constraints, the engines
//! NSGA-II ([`Nsga2`], two objectives) and NSGA-III ([`Nsga3`], three and
//! more) on their run loop ([`FrontRun`]) or on islands
//! ([`FrontIslands`]), an archive of the non-dominated points of a run,
//! and the indicators that measure a front ([`Hypervolume`], [`igd`],
//! [`igd_plus`]). `docs/multi-objective.md` is the guide.
//!
//! A run returns fronts, not one best point: every feasible point that no
//! other dominates is kept, so that a user chooses among trade-offs (the
//! manoeuvre time against the control energy of the formation problem)
//! after the search instead of fixing weights before it.
//!
//! ```
//! use hpsoga::Termination;
//! use hpsoga::multi::{FrontRun, Hypervolume, Nsga2, igd};
//! use hpsoga::testfns::Zdt;
//!
//! let zdt2 = Zdt::new(2)?;
//! let report = FrontRun::minimize(Nsga2::new(), &zdt2, Termination::new().max_evaluations(20_000), 1)?;
//! let front = report.population.nondominated();
//! let exact = zdt2.pareto_front(500);
//! assert!(igd(front.objectives(), &exact, 2)? < 0.01);
//! // The true front's hypervolume from (1.1, 1.1) is 1.21 - 2/3.
//! let hv = Hypervolume::new(vec![1.1, 1.1])?.compute_bounded(front.objectives());
//! assert!((hv - (1.21 - 2.0 / 3.0)).abs() < 0.01);
//! # Ok::<(), hpsoga::Error>(())
//! ```
//!
//! The files, one job each: `problem` (the trait), `dominance` (dominance,
//! sorting, crowding), `population` ([`Scored`] points), `indicators`,
//! `simplex` (the Das-Dennis lattice), `engine` (the [`FrontEngine`]
//! trait), `breed` (children of a population), `truncation` (cutting a
//! front), `nsga2`, `nsga3`, `run` (the loop), `report` (its options,
//! observer and report), `evaluate` (batches on threads), `islands` and
//! `checkpoint` (feature `serde`).

mod breed;
#[cfg(feature = "serde")]
mod checkpoint;
mod dominance;
mod engine;
mod evaluate;
mod indicators;
mod islands;
mod nsga2;
mod nsga3;
mod population;
mod problem;
mod report;
mod run;
mod simplex;
mod truncation;

pub use dominance::{constrained_dominates, crowding_distances, dominates, nondominated_ranks};
pub use engine::{FrontContext, FrontEngine};
pub use indicators::{Hypervolume, igd, igd_plus};
pub use islands::{FrontIslands, FrontIslandsReport, FrontMigration};
pub use nsga2::{Nsga2, Nsga2State};
pub use nsga3::{Nsga3, Nsga3State};
pub use population::Scored;
pub use problem::{MultiProblem, MultiResult, OneObjective};
pub use report::{FrontObserver, FrontOptions, FrontProgress, FrontRecord, FrontReport};
pub use run::FrontRun;
pub use simplex::simplex_lattice;
pub use truncation::Truncation;
