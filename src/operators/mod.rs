//! The variation operators, as small pure functions over slices: boundary
//! repair, selection, crossover and mutation.
//!
//! The engines are built from these; they are public so that a user can
//! test them, or build another engine from them. A crossover of one's own
//! is a [`CrossoverOperator`], which the genetic step calls as it calls the
//! crate's.

mod crossover;
mod mutation;
mod repair;
mod selection;

pub(crate) use crossover::CrossoverBox;
pub use crossover::{
    Crossover, CrossoverOperator, CrossoverPair, arithmetic_crossover, blend_crossover,
    simulated_binary_crossover,
};
pub use mutation::{AccelerationMutation, Mutation, polynomial_mutation};
pub use repair::Repair;
pub use selection::{FitnessTransform, Selection, roulette_pick, roulette_weights};
