//! Stages after an engine: a local, constraint-aware refinement (the
//! memetic stage, [`LocalSearch`]) and monotonic basin hopping around any
//! stage ([`BasinHopping`]), and descent over mirrored basins
//! ([`ReflectionDescent`]), each a [`Stage`](crate::Stage).
//!
//! Population-based engines find the basin; inside it they move by random,
//! coordinate-wise steps that rarely keep dozens of coupled variables
//! feasible at once. A gradient-based solver moves them together. The
//! stage runs on the run's own loop and budget: see
//! `docs/local-search.md` for the design and the measurements behind its
//! defaults.

mod basin_hopping;
#[cfg(feature = "ipopt")]
mod ipopt;
// The copy of the slsqp crate keeps its upstream form, unsafe blocks
// without SAFETY comments included: it is compared with the original
// iterate by iterate, and a diff against upstream stays readable.
#[allow(clippy::undocumented_unsafe_blocks)]
mod kraft;
mod memory;
mod refinements;
mod reflections;
mod settings;
mod solve;
mod stage;
mod starts;
mod tracker;
mod unit_box;

pub use basin_hopping::BasinHopping;
pub use reflections::{Reflection, ReflectionDescent};
pub use settings::{LocalSearch, LocalSolver};
