//! MPI ranks as a [`Transport`] (feature `mpi`, through rsmpi).

use mpi::Count;
use mpi::collective::SystemOperation;
use mpi::datatype::PartitionMut;
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, CommunicatorCollectives, Root};

use crate::error::{Error, Result};

use super::transport::Transport;

/// The ranks of an MPI communicator, each holding an equal share of the
/// islands.
///
/// Every rank runs the same program; [`Archipelago::minimize_on`] with
/// this transport makes the collective calls in the same order on each.
/// An MPI job whose rank dies is ended by the launcher (`mpirun`, `srun`)
/// with an error, on every rank, rather than left waiting: MPI's default
/// error handler aborts the whole job.
///
/// ```no_run
/// use hpsoga::{NoObserver, Pso, RunOptions, Termination, testfns::Sphere};
/// use hpsoga::islands::{Archipelago, Migration, MigrationTopology, MpiTransport};
///
/// let universe = hpsoga::islands::mpi::initialize().expect("MPI initialises once");
/// let transport = MpiTransport::new(universe.world());
/// let islands = Archipelago::new(vec![Pso::new(); 4], MigrationTopology::Ring,
///     Migration::default(), RunOptions::new(Termination::new().max_iterations(100), 1))?;
/// let report = islands.minimize_on(&Sphere::new(10)?, &mut NoObserver, &transport)?;
/// if transport.rank() == 0 {
///     println!("{report}");
/// }
/// # use hpsoga::islands::Transport;
/// # Ok::<(), hpsoga::Error>(())
/// ```
///
/// [`Archipelago::minimize_on`]: super::Archipelago::minimize_on
pub struct MpiTransport {
    world: SimpleCommunicator,
}

impl std::fmt::Debug for MpiTransport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MpiTransport")
            .field("rank", &self.world.rank())
            .field("ranks", &self.world.size())
            .finish()
    }
}

impl MpiTransport {
    /// The ranks of `communicator` (usually `universe.world()`).
    pub fn new(communicator: SimpleCommunicator) -> Self {
        MpiTransport {
            world: communicator,
        }
    }
}

/// A length as MPI's count, or an error naming it: MPI counts are 32-bit.
fn count(n: usize, what: &str) -> Result<Count> {
    Count::try_from(n).map_err(|_| Error::Transport {
        reason: format!("{what} of {n} elements is beyond MPI's 32-bit counts"),
    })
}

impl Transport for MpiTransport {
    fn rank(&self) -> usize {
        usize::try_from(self.world.rank()).unwrap_or(0)
    }

    fn ranks(&self) -> usize {
        usize::try_from(self.world.size()).unwrap_or(1)
    }

    fn all_gather(&self, mine: &[f64]) -> Result<Vec<f64>> {
        let total = mine.len().saturating_mul(self.ranks());
        count(total, "an exchange")?;
        let mut all = vec![0.0; total];
        self.world.all_gather_into(mine, &mut all[..]);
        Ok(all)
    }

    fn any(&self, flag: bool) -> Result<bool> {
        let mut any = 0i32;
        self.world
            .all_reduce_into(&i32::from(flag), &mut any, SystemOperation::max());
        Ok(any != 0)
    }

    fn gather_bytes(&self, mine: &[u8]) -> Result<Option<Vec<Vec<u8>>>> {
        let root = self.world.process_at_rank(0);
        // Every rank learns the total first, so that all of them refuse a
        // gather beyond MPI's counts together instead of some waiting.
        let mut total = 0u64;
        self.world
            .all_reduce_into(&(mine.len() as u64), &mut total, SystemOperation::sum());
        count(usize::try_from(total).unwrap_or(usize::MAX), "a gather")?;
        // Nothing to send: every rank knows it, and MPI refuses a
        // collective over empty buffers (MPI_ERR_ARG).
        if total == 0 {
            return Ok((self.world.rank() == 0).then(|| vec![Vec::new(); self.ranks()]));
        }
        let length = mine.len() as Count;
        if self.world.rank() != 0 {
            root.gather_into(&length);
            root.gather_varcount_into(mine);
            return Ok(None);
        }
        let mut counts = vec![0 as Count; self.ranks()];
        root.gather_into_root(&length, &mut counts[..]);
        // Below the total, which fits a count.
        let displs: Vec<Count> = counts
            .iter()
            .scan(0, |at, &c| {
                let here = *at;
                *at += c;
                Some(here)
            })
            .collect();
        let mut all = vec![0u8; total as usize];
        {
            let mut partition = PartitionMut::new(&mut all[..], &counts[..], &displs[..]);
            root.gather_varcount_into_root(mine, &mut partition);
        }
        let mut out = Vec::with_capacity(counts.len());
        let mut at = 0;
        for &c in &counts {
            out.push(all[at..at + c as usize].to_vec());
            at += c as usize;
        }
        Ok(Some(out))
    }

    fn broadcast_bytes(&self, bytes: &[u8]) -> Result<Vec<u8>> {
        let root = self.world.process_at_rank(0);
        let mut length = bytes.len() as u64;
        root.broadcast_into(&mut length);
        let n = usize::try_from(length).unwrap_or(usize::MAX);
        count(n, "a broadcast")?;
        if n == 0 {
            return Ok(Vec::new());
        }
        let mut buffer = if self.world.rank() == 0 {
            bytes.to_vec()
        } else {
            vec![0u8; n]
        };
        root.broadcast_into(&mut buffer[..]);
        Ok(buffer)
    }
}
