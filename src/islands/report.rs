//! What an archipelago run leaves: the best point of all islands, the
//! history at each migration, and each island's summary.

use std::fmt;
use std::time::Duration;

use crate::problem::Evaluation;
use crate::run::{IterationRecord, evaluation_bits, record_bits, value_bits};
use crate::termination::StopReason;

/// One island at the end of an archipelago run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct IslandSummary {
    /// Its engine's name.
    pub engine: String,
    /// The seed its run drew from ([`Archipelago::island_seed`](super::Archipelago::island_seed)).
    pub seed: u64,
    /// Its best evaluation.
    pub best: Evaluation,
    /// Points it evaluated (its local stage included).
    pub evaluations: u64,
    /// Iterations it completed.
    pub iterations: u64,
    /// Migrants it took in, over the whole run.
    pub migrants_taken: u64,
    /// Why its engine stopped.
    pub stop_reason: Option<StopReason>,
}

/// The outcome of an archipelago run: the same on every rank, and for one
/// seed the same on threads or on any number of ranks (but `elapsed`).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct ArchipelagoReport {
    /// The best point of all islands under the run's ranking (the lowest
    /// island among equals).
    pub best_point: Vec<f64>,
    /// Its evaluation.
    pub best: Evaluation,
    /// The island it is from, or whose best point the pooled local stage
    /// improved on.
    pub best_island: usize,
    /// Points evaluated by all islands (and the pooled local stage).
    pub evaluations: u64,
    /// What the pooled local stage did ([`LocalPlacement::Pooled`](super::LocalPlacement::Pooled));
    /// `None` without one, or when each island ran its own.
    pub local: Option<crate::LocalReport>,
    /// Migrations made.
    pub migrations: usize,
    /// The total evaluations and the best so far after each exchange
    /// (every `Migration::every` iterations, and after the local stage).
    pub history: Vec<IterationRecord>,
    /// Each island, in order.
    pub islands: Vec<IslandSummary>,
    /// `Some(ObserverStop)` when the observer ended the run; otherwise
    /// `None`, and each island's summary says why it stopped.
    pub stop_reason: Option<StopReason>,
    /// Wall time on this rank.
    pub elapsed: Duration,
}

impl ArchipelagoReport {
    /// Whether two reports agree in everything but the wall time, to the
    /// bit: what a seed guarantees, on threads or on ranks.
    pub fn same_outcome(&self, other: &ArchipelagoReport) -> bool {
        let (bits, ev, rec) = (value_bits, evaluation_bits, record_bits);
        let island = |s: &IslandSummary| {
            (
                s.engine.clone(),
                s.seed,
                ev(&s.best),
                s.evaluations,
                s.iterations,
                s.migrants_taken,
                s.stop_reason,
            )
        };
        bits(&self.best_point) == bits(&other.best_point)
            && ev(&self.best) == ev(&other.best)
            && self.best_island == other.best_island
            && self.evaluations == other.evaluations
            && self.migrations == other.migrations
            && self
                .history
                .iter()
                .map(rec)
                .eq(other.history.iter().map(rec))
            && self
                .islands
                .iter()
                .map(island)
                .eq(other.islands.iter().map(island))
            && self.stop_reason == other.stop_reason
            && self.local == other.local
    }
}

impl fmt::Display for ArchipelagoReport {
    /// A one-line summary, then one line per island.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let state = if self.best.is_feasible() {
            "feasible".to_string()
        } else {
            format!("infeasible, violation {:.3e}", self.best.violation)
        };
        write!(
            f,
            "best {:.6e} ({state}) on island {} of {}, {} evaluations, {} migrations",
            self.best.objective,
            self.best_island,
            self.islands.len(),
            self.evaluations,
            self.migrations
        )?;
        for (i, s) in self.islands.iter().enumerate() {
            write!(
                f,
                "\n  island {i} {}: best {:.6e}, violation {:.3e}, {} evaluations, {} migrants taken",
                s.engine, s.best.objective, s.best.violation, s.evaluations, s.migrants_taken
            )?;
        }
        Ok(())
    }
}
