//! How the islands' records travel between the processes that hold them:
//! within one process ([`InProcess`]), or between MPI ranks
//! ([`MpiTransport`](super::MpiTransport), feature `mpi`).

use crate::error::Result;

/// The few collective operations an archipelago needs. Every rank calls
/// each of them in the same order with the same lengths, as MPI's
/// collectives require; an archipelago does so by construction.
///
/// Rank 0 is the root: it reads and writes checkpoint files.
///
/// ```
/// use hpsoga::islands::{InProcess, Transport};
///
/// let one = InProcess;
/// assert_eq!((one.rank(), one.ranks()), (0, 1));
/// assert_eq!(one.all_gather(&[1.0, 2.0])?, vec![1.0, 2.0]);
/// assert!(one.any(true)?);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub trait Transport {
    /// This process's rank, from 0.
    fn rank(&self) -> usize;

    /// The number of ranks.
    fn ranks(&self) -> usize;

    /// Every rank's `mine`, concatenated in rank order, on every rank.
    /// `mine` has the same length on every rank.
    ///
    /// # Errors
    /// [`Error::Transport`](crate::Error::Transport) when the exchange
    /// fails.
    fn all_gather(&self, mine: &[f64]) -> Result<Vec<f64>>;

    /// Whether any rank passed `true`, on every rank.
    ///
    /// # Errors
    /// As [`all_gather`](Self::all_gather).
    fn any(&self, flag: bool) -> Result<bool>;

    /// Every rank's `mine` on the root, in rank order; `None` elsewhere.
    /// The lengths may differ between ranks.
    ///
    /// # Errors
    /// As [`all_gather`](Self::all_gather).
    fn gather_bytes(&self, mine: &[u8]) -> Result<Option<Vec<Vec<u8>>>>;

    /// The root's `bytes` on every rank (the argument is read on the root
    /// only).
    ///
    /// # Errors
    /// As [`all_gather`](Self::all_gather).
    fn broadcast_bytes(&self, bytes: &[u8]) -> Result<Vec<u8>>;
}

/// Every island in this process: one rank, and every collective a copy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct InProcess;

impl Transport for InProcess {
    fn rank(&self) -> usize {
        0
    }

    fn ranks(&self) -> usize {
        1
    }

    fn all_gather(&self, mine: &[f64]) -> Result<Vec<f64>> {
        Ok(mine.to_vec())
    }

    fn any(&self, flag: bool) -> Result<bool> {
        Ok(flag)
    }

    fn gather_bytes(&self, mine: &[u8]) -> Result<Option<Vec<Vec<u8>>>> {
        Ok(Some(vec![mine.to_vec()]))
    }

    fn broadcast_bytes(&self, bytes: &[u8]) -> Result<Vec<u8>> {
        Ok(bytes.to_vec())
    }
}
