//! The variation operators, as small pure functions over slices: boundary
//! repair, selection, crossover and mutation.
//!
//! The engines are built from these; they are public so that a user can
//! test them, or build another engine from them. Each family is an open
//! trait: a crossover, mutation, selection or repair of one's own is a
//! type implementing [`CrossoverOperator`], [`MutationOperator`],
//! [`SelectionOperator`] or [`RepairOperator`], which the engines call as
//! they call the crate's (the enums [`Crossover`], [`Mutation`],
//! [`Selection`] and [`Repair`]).

mod crossover;
mod mutation;
mod repair;
mod selection;

pub(crate) use crossover::CrossoverBox;
pub use crossover::{
    Crossover, CrossoverOperator, CrossoverPair, arithmetic_crossover, blend_crossover,
    simulated_binary_crossover,
};
pub(crate) use mutation::MutationBox;
pub use mutation::{AccelerationMutation, Mutant, Mutation, MutationOperator, polynomial_mutation};
pub(crate) use repair::RepairBox;
pub use repair::{Repair, RepairOperator};
pub(crate) use selection::SelectionBox;
pub use selection::{
    FitnessTransform, Selection, SelectionOperator, SelectionPool, roulette_pick, roulette_weights,
};
