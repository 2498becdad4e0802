//! An island model: several populations, each evolved by its own engine,
//! exchanging their best members along a topology, in one process or
//! across MPI ranks (feature `mpi`).
//!
//! - [`Archipelago`]: the islands, their [`MigrationTopology`] and
//!   [`Migration`] settings, and the synchronous loop that runs them.
//! - [`Transport`]: where the islands' records travel: [`InProcess`] for
//!   threads in one process, `MpiTransport` for MPI ranks.
//! - [`ArchipelagoReport`]: the best of all islands, the history at each
//!   migration, and each island's [`IslandSummary`].
//!
//! For one seed the report is the same to the bit on threads and on any
//! number of ranks that divides the number of islands: each island draws
//! from its own seed, evaluates on its own thread, and every rank applies
//! the same migrations from the same exchanged records.

mod agreement;
mod archipelago;
#[cfg(feature = "serde")]
mod checkpoint;
mod migration;
mod pooled;
#[cfg(feature = "mpi")]
mod ranks;
mod record;
mod report;
mod topology;
mod transport;

/// The rsmpi crate this crate's MPI transport is built on, at the version
/// that matches: `mpi::initialize()` starts MPI.
#[cfg(feature = "mpi")]
pub use ::mpi;
pub use archipelago::Archipelago;
pub use migration::{LocalPlacement, Migration};
#[cfg(feature = "mpi")]
pub use ranks::MpiTransport;
pub use report::{ArchipelagoReport, IslandSummary};
pub use topology::{MAX_ISLANDS, MigrationGraph, MigrationTopology};
pub use transport::{InProcess, Transport};
