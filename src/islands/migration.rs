//! How an archipelago's islands exchange ([`Migration`]) and where its
//! local stage runs ([`LocalPlacement`]).

use crate::error::{Error, Result};

/// How often islands exchange, and how many migrants each sends.
///
/// ```
/// use hpsoga::islands::Migration;
///
/// let m = Migration::new(25, 3)?;
/// assert_eq!((m.every(), m.migrants()), (25, 3));
/// assert!(Migration::new(0, 3).is_err());
/// assert!(Migration::new(25, 0).is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Migration {
    every: usize,
    migrants: usize,
}

impl Migration {
    /// A migration every `every` iterations of the islands, each sending
    /// its best `migrants` members to its neighbours.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for `every == 0` or `migrants == 0` (runs
    /// of islands that never exchange are independent runs: use
    /// [`Run`](crate::Run) on each).
    pub fn new(every: usize, migrants: usize) -> Result<Self> {
        if every == 0 {
            return Err(Error::setting(
                "migration interval",
                0,
                "at least 1 iteration",
            ));
        }
        if migrants == 0 {
            return Err(Error::setting(
                "migrants",
                0,
                "at least 1 migrant per migration",
            ));
        }
        Ok(Migration { every, migrants })
    }

    /// Iterations between two migrations.
    pub fn every(&self) -> usize {
        self.every
    }

    /// Members each island sends at a migration.
    pub fn migrants(&self) -> usize {
        self.migrants
    }
}

impl Default for Migration {
    /// Every 20 iterations, 2 migrants: a few per cent of a population of
    /// 50, often enough to spread a good basin in a few hundred
    /// iterations, rarely enough that the islands stay distinct.
    fn default() -> Self {
        Migration {
            every: 20,
            migrants: 2,
        }
    }
}

/// Where an archipelago's local stage runs, when its options have one
/// ([`RunOptions::stage`](crate::RunOptions::stage)).
///
/// ```
/// use hpsoga::islands::LocalPlacement;
/// assert_eq!(LocalPlacement::default(), LocalPlacement::Pooled);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum LocalPlacement {
    /// Once every island's engine has ended, the best points of the whole
    /// archipelago (the best of all islands, then every island's emigrants,
    /// as [`LocalSearch::starts`](crate::LocalSearch::starts) and its
    /// separation choose them) are refined with what all the islands left
    /// of their budgets: the local budget of K runs, as one run's local
    /// stage would spend it. Every rank runs the same stage from the same
    /// records (it is serial but for its finite differences, which spread
    /// over each rank's threads), so every rank has its result without a
    /// message.
    #[default]
    Pooled,
    /// Each island refines its own best points with its own share, side
    /// by side with the others: K stages of a K-th of the budget each.
    EachIsland,
}
