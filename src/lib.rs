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
//! - [`Engine`]: how. A search algorithm as a state machine that asks for
//!   candidates and is told their evaluations: [`Pso`], [`Ga`], the
//!   paper's hybrid [`Hpsoga`] and differential evolution [`De`], built
//!   from settings values ([`SwarmMove`], [`GeneticStep`]). All honour the
//!   run's [`Ranking`] (Deb's feasibility rules by default, or the paper's
//!   penalised sum) everywhere they compare, personal and global bests
//!   included.
//! - [`Run`]: the one run loop every engine shares (budget, termination,
//!   failed evaluations, best point, history, observers, threads), driven
//!   by hand ([`Run::ask`], [`Run::tell`]) or to the end
//!   ([`Run::minimize`]), from a [`Population`] of one's own if wanted, and
//!   with the `serde` feature checkpointed and resumed bit for bit.
//!   [`Optimizer::minimize`] is the one-call path.
//! - Constraints as a total violation in each [`Evaluation`], or one by one
//!   ([`Problem::constraints`], [`ConstrainedProblem`] with
//!   [`VectorConstrained`] and its [`ViolationMeasure`]).
//! - [`testfns`]: the usual test functions, each a `Problem`.
//! - [`multi`]: several objectives at once: NSGA-II on its run loop, an
//!   archive of the non-dominated points, hypervolume, IGD and IGD+, and
//!   the ZDT and DTLZ problems with their Pareto fronts.
//! - [`formation`]: the paper's multi-UAV formation-reconfiguration
//!   problem, for its point-mass aircraft or any vehicle model of yours.
//! - [`integrate`]: fixed-step RK4 and adaptive Dormand-Prince 5(4)
//!   integrators for any system of ODEs, usable on their own.
//! - [`lanes`]: arithmetic on one `f64` or on several side by side in SIMD
//!   lanes, with the same bits, so that a model written once evaluates a
//!   batch of decisions at a time.
//! - [`islands`]: an island model: populations of any engines exchanging
//!   their best members, on threads or on MPI ranks (feature `mpi`), with
//!   one result for one seed.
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
//! Driving a run by hand, when your own code evaluates:
//!
//! ```
//! use hpsoga::{De, Evaluation, Run, RunOptions, Termination, Bounds};
//!
//! let bounds = Bounds::uniform(2, -5.0, 5.0)?;
//! let mut run = Run::new(De::new().population(20), &bounds, RunOptions::new(
//!     Termination::new().max_evaluations(4_000), 1))?;
//! while !run.is_finished() {
//!     let results: Vec<_> = run.ask().chunks(2)
//!         .map(|x| Ok(Evaluation::feasible((x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2))))
//!         .collect();
//!     run.tell(&results)?;
//! }
//! assert!((run.best_point()[0] - 1.0).abs() < 1e-3);
//! # Ok::<(), hpsoga::Error>(())
//! ```
//!
//! # Rules that hold everywhere
//!
//! - The same seed gives the same [`Report`], bit for bit, on one thread or
//!   many, and after a checkpoint and resume: random numbers are drawn on
//!   one thread in a fixed order, only evaluation fans out (with the
//!   default `parallel` feature, on rayon's pool).
//! - No engine evaluates a point outside the problem's bounds.
//! - A failed evaluation, or one with a NaN or infinite value, is counted
//!   and treated as the worst point; it is never reported as the best.
//! - Bad settings come back as an [`Error`] naming the value, before any
//!   evaluation; nothing panics on user input, and the library prints
//!   nothing.
#![warn(
    missing_docs,
    missing_debug_implementations,
    clippy::undocumented_unsafe_blocks
)]
#![doc(test(attr(deny(warnings))))]

mod constraints;
mod derivatives;
mod engine;
pub mod engines;
mod error;
#[cfg(feature = "serde")]
pub mod files;
mod fingerprint;
#[cfg(feature = "serde")]
mod float_serde;
pub mod formation;
pub mod integrate;
pub mod islands;
pub mod lanes;
mod local;
pub mod multi;
pub mod operators;
mod optimizer;
mod parallel;
mod population;
mod problem;
mod ranking;
mod run;
mod slot;
mod sparsity;
pub mod stats;
pub mod study;
mod termination;
pub mod testfns;

/// The `nalgebra` this crate is built on: its `SVector` and `Vector3` are in
/// the formation and integrator APIs, so a user can name them without a
/// dependency of their own, at the version that matches.
pub use nalgebra;

pub use constraints::{ConstrainedProblem, VectorConstrained, ViolationMeasure};
pub use derivatives::{DerivativeCheck, Discrepancy, check_derivatives};
pub use engine::{Context, Engine, SearchRng};
pub use engines::{
    AnyEngine, BreedFrom, Cmaes, De, Ga, GeneticStep, Hpsoga, HybridSchedule, Inertia, Lshade,
    Mating, Pso, Restarts, ShadeVariant, SwarmMove, Topology, VelocityAfterGa,
};
pub use error::{Error, IoError, Result};
pub use fingerprint::Fingerprint;
pub use local::{BasinHopping, LocalSearch, LocalSolver, Reflection, ReflectionDescent};
pub use optimizer::Optimizer;
pub use parallel::Parallelism;
pub use population::{Population, PopulationView};
pub use problem::{
    Bounds, ConstraintCounts, Evaluation, EvaluationFailure, EvaluationResult, MAX_CONSTRAINTS,
    Problem,
};
pub use ranking::{EpsilonSchedule, Ranking};
#[cfg(feature = "serde")]
pub use run::checkpoint::{self, Checkpointing};
pub use run::{
    Control, IterationRecord, LocalReport, LocalStart, LocalStop, MAX_POPULATION_VALUES,
    NoObserver, Observer, Progress, Report, Run, RunOptions, Stage, StageInput, StageSink,
};
pub use sparsity::Sparsity;
pub use termination::{StopReason, Termination};

/// The README's code, compiled and run as a doctest so that it stays true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The code of `docs/islands.md`, compiled and run as a doctest.
#[doc = include_str!("../docs/islands.md")]
#[cfg(doctest)]
pub struct IslandsDoctests;

/// The code of `docs/engines.md`, compiled and run as a doctest.
#[doc = include_str!("../docs/engines.md")]
#[cfg(doctest)]
pub struct EnginesDoctests;

/// The code of `docs/multi-objective.md`, compiled and run as a doctest.
#[doc = include_str!("../docs/multi-objective.md")]
#[cfg(doctest)]
pub struct MultiObjectiveDoctests;

/// The guide to writing an engine (`docs/guide/engine.md`), compiled and run
/// as a doctest.
#[doc = include_str!("../docs/guide/engine.md")]
#[cfg(doctest)]
pub struct GuideEngineDoctests;

/// The guide to writing a stage (`docs/guide/stage.md`), compiled and run as
/// a doctest.
#[doc = include_str!("../docs/guide/stage.md")]
#[cfg(doctest)]
pub struct GuideStageDoctests;

/// The guide to writing a vehicle (`docs/guide/vehicle.md`), compiled and run
/// as a doctest.
#[doc = include_str!("../docs/guide/vehicle.md")]
#[cfg(doctest)]
pub struct GuideVehicleDoctests;

/// The guide to writing an objective (`docs/guide/objective.md`), compiled
/// and run as a doctest.
#[doc = include_str!("../docs/guide/objective.md")]
#[cfg(doctest)]
pub struct GuideObjectiveDoctests;
