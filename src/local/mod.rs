//! A local, constraint-aware refinement after an engine: the memetic
//! stage ([`LocalSearch`]).
//!
//! Population-based engines find the basin; inside it they move by random,
//! coordinate-wise steps that rarely keep dozens of coupled variables
//! feasible at once. A gradient-based solver moves them together. The
//! stage runs on the run's own loop and budget: see
//! `docs/local-search.md` for the design and the measurements behind its
//! defaults.

mod kraft;
mod report;
mod settings;
mod solve;
mod starts;
mod tracker;

pub use report::{LocalReport, LocalStart, LocalStop};
pub use settings::{LocalSearch, LocalSolver};

pub(crate) use solve::{Stage, run_stage};
pub(crate) use starts::choose as choose_starts;
pub(crate) use tracker::Sink;
