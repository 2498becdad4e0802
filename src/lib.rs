//! Particle swarm, genetic and hybrid optimisers that share one constraint
//! interface, after Duan, Luo, Ma and Shi, "Hybrid Particle Swarm
//! Optimization and Genetic Algorithm for Multi-UAV Formation
//! Reconfiguration", IEEE Computational Intelligence Magazine, 2013.
//!
//! The crate is in parts that know little of each other, joined by two
//! traits:
//!
//! - [`Problem`]: what is minimised. Box bounds, and an [`Evaluation`] of
//!   each point: an objective and a total constraint violation.
//! - [`Optimizer`]: how. Three engines implement it: [`Pso`], [`Ga`] and the
//!   paper's hybrid [`Hpsoga`]. All three honour the same [`Ranking`] of
//!   evaluations (the paper's penalised sum, or Deb's feasibility rules)
//!   everywhere they compare, personal and global bests included.
//! - [`testfns`]: the usual test functions, each a `Problem`.
//! - [`formation`]: the paper's multi-UAV formation-reconfiguration
//!   problem, for its point-mass aircraft or any vehicle model of yours.
//! - [`integrate`]: fixed-step RK4 and adaptive Dormand-Prince 5(4)
//!   integrators for any system of ODEs, usable on their own.
//! - [`stats`]: medians and the Mann-Whitney U test, for comparing runs
//!   over many seeds.
//! - [`operators`]: the selection, crossover, mutation and repair operators
//!   the engines are built from.
//!
//! ```
//! use hpsoga::{Hpsoga, Optimizer, Termination, testfns::Rastrigin};
//!
//! let problem = Rastrigin::new(5)?;
//! let report = Hpsoga::new()
//!     .population(40)
//!     .minimize(&problem, &Termination::new().max_evaluations(20_000), 42)?;
//!
//! assert!(report.evaluations <= 20_000);
//! assert!(report.best.objective < 5.0);
//! # Ok::<(), hpsoga::Error>(())
//! ```
//!
//! # Rules that hold everywhere
//!
//! - The same seed gives the same [`Report`], bit for bit, on one thread or
//!   many: random numbers are drawn on one thread in a fixed order, only
//!   evaluation fans out (with the default `parallel` feature, on rayon's
//!   pool).
//! - No engine evaluates a point outside the problem's bounds.
//! - A failed evaluation, or one with a NaN or infinite value, is counted
//!   and treated as the worst point; it is never reported as the best.
//! - Bad settings come back as an [`Error`] naming the value, before any
//!   evaluation; nothing panics on user input, and the library prints
//!   nothing.
#![warn(missing_docs)]

#[cfg(feature = "serde")]
pub mod checkpoint;
mod constraints;
mod engine;
pub mod engines;
mod error;
pub mod formation;
pub mod integrate;
pub mod operators;
mod optimizer;
mod parallel;
mod population;
mod problem;
mod ranking;
mod run;
pub mod stats;
pub mod testfns;

#[cfg(feature = "serde")]
pub use checkpoint::Checkpointing;
pub use constraints::{ConstrainedProblem, VectorConstrained, ViolationMeasure};
pub use engine::{Context, Engine, SearchRng};
pub use engines::{De, Ga, GeneticStep, Hpsoga, Inertia, Pso, SwarmMove, VelocityAfterGa};
pub use error::{Error, Result};
pub use optimizer::{
    Control, IterationRecord, NoObserver, Observer, Optimizer, Progress, Report, StopReason,
    Termination,
};
pub use parallel::Parallelism;
pub use population::{Population, PopulationView};
pub use problem::{
    Bounds, ConstraintCounts, Evaluation, EvaluationFailure, EvaluationResult, Problem,
};
pub use ranking::Ranking;
pub use run::{Run, RunOptions};

/// The README's code, compiled and run as a doctest so that it stays true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
