//! The variation operators, as small pure functions over slices: boundary
//! repair, selection, crossover and mutation.
//!
//! The engines are built from these; they are public so that a user can
//! test them, or build another engine from them.

mod crossover;
mod mutation;
mod repair;
mod selection;

pub use crossover::{Crossover, arithmetic_crossover, blend_crossover, simulated_binary_crossover};
pub use mutation::{AccelerationMutation, Mutation, polynomial_mutation};
pub use repair::Repair;
pub use selection::{FitnessTransform, Selection, roulette_pick, roulette_weights};
