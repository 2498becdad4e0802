//! Archipelago checkpoints (feature `serde`): every island's run and what
//! all ranks know of each other, in one file that rank 0 writes and reads,
//! so that a run checkpointed on ranks resumes on threads and the other
//! way round.
//!
//! The file has the layout of a [run checkpoint](crate::checkpoint) with
//! the magic `"HPSOGA-I"`; its payload is the postcard encoding of the
//! crate version, the archipelago's settings, the exchange state, and each
//! island's run as run-checkpoint bytes.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::checkpoint::{
    CRATE_VERSION, Checkpointing, frame, read_checkpoint, refuse, unframe, write_checkpoint,
};
use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::population::Population;
use crate::problem::Problem;
use crate::run::Run;
use crate::run::{IterationRecord, Observer};

use super::archipelago::{Archipelago, Islands, agree};
use super::pooled::PooledLocal;
use super::record::IslandRecord;
use super::report::ArchipelagoReport;
use super::transport::Transport;

const MAGIC: &[u8; 8] = b"HPSOGA-I";

/// Each island's run as checkpoint bytes, and the migrants it took.
type SavedIslands = Vec<(Vec<u8>, u64)>;

#[derive(Serialize)]
#[serde(bound(serialize = "E: Serialize"))]
struct SavedOut<'a, E> {
    crate_version: &'a str,
    archipelago: &'a Archipelago<E>,
    epoch: usize,
    migrations: usize,
    history: &'a [IterationRecord],
    records: &'a [IslandRecord],
    pool: &'a Population,
    pooled: &'a Option<PooledLocal>,
    flags: [bool; 3],
    islands: SavedIslands,
}

#[derive(serde::Deserialize)]
#[serde(bound(deserialize = "E: DeserializeOwned"))]
struct SavedIn<E> {
    crate_version: String,
    archipelago: Archipelago<E>,
    epoch: usize,
    migrations: usize,
    history: Vec<IterationRecord>,
    records: Vec<IslandRecord>,
    pool: Population,
    pooled: Option<PooledLocal>,
    flags: [bool; 3],
    islands: SavedIslands,
}

/// What rank 0 found where the checkpoint should be, as every rank
/// receives it: a tag byte, then the file or the error.
const NOTHING: u8 = 0;
const FOUND: u8 = 1;
const UNREADABLE: u8 = 2;

impl<E> Archipelago<E>
where
    E: Engine + Clone + Send + Sync + Serialize + DeserializeOwned + PartialEq + std::fmt::Debug,
    E::State: Send + Serialize + DeserializeOwned,
{
    /// As [`minimize_on`](Self::minimize_on), writing a checkpoint every
    /// `checkpointing.interval()` migrations and at the end, and
    /// continuing from the checkpoint file when there is one: a run killed
    /// at any moment and started again with the same arguments ends with
    /// the report of an uninterrupted run, to the bit. Rank 0 reads and
    /// writes the file (atomically); the other ranks send it their islands
    /// and receive what it read.
    ///
    /// ```
    /// use hpsoga::{Checkpointing, NoObserver, Pso, RunOptions, Termination, testfns::Sphere};
    /// use hpsoga::islands::{Archipelago, InProcess, Migration, MigrationTopology};
    ///
    /// let dir = std::env::temp_dir().join(format!("hpsoga-islands-doc-{}", std::process::id()));
    /// let path = dir.join("islands.ckpt");
    /// let sphere = Sphere::new(3)?;
    /// let options = RunOptions::new(Termination::new().max_iterations(40), 5);
    /// let islands = Archipelago::new(vec![Pso::new().population(10); 2], MigrationTopology::Ring,
    ///     Migration::new(10, 1)?, options)?;
    /// let every = Checkpointing::every(1, &path)?;
    /// let first = islands.minimize_checkpointed(&sphere, &mut NoObserver, &InProcess, &every)?;
    /// // The finished run's checkpoint resumes to its report.
    /// let again = islands.minimize_checkpointed(&sphere, &mut NoObserver, &InProcess, &every)?;
    /// assert!(first.same_outcome(&again));
    /// # std::fs::remove_dir_all(&dir).ok();
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`minimize_on`](Self::minimize_on), and [`Error::Checkpoint`] on
    /// every rank when the file cannot be read or written or belongs to
    /// another archipelago, problem or crate version.
    pub fn minimize_checkpointed(
        &self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
        transport: &dyn Transport,
        checkpointing: &Checkpointing,
    ) -> Result<ArchipelagoReport> {
        let clock = Instant::now();
        self.check_ranks_agree(problem, transport)?;
        let path = checkpointing.path();
        let shown = path.display().to_string();
        // Rank 0 looks; every rank learns what it found.
        let mut message = Vec::new();
        let mut own_error = None;
        if transport.rank() == 0 {
            // Anything at the path is read: a dangling link or a folder in
            // a checkpoint's place is refused, not taken for a fresh start.
            let found = match std::fs::symlink_metadata(path) {
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    crate::files::sweep_temporaries(path).map(|_| None)
                }
                Err(e) => Err(refuse(&shown, e.to_string())),
                Ok(_) => crate::files::sweep_temporaries(path)
                    .and_then(|_| read_checkpoint(path))
                    .map(Some),
            };
            match found {
                Ok(None) => message.push(NOTHING),
                Ok(Some(bytes)) => {
                    message.push(FOUND);
                    message.extend_from_slice(&bytes);
                }
                Err(e) => {
                    message.push(UNREADABLE);
                    message.extend_from_slice(e.to_string().as_bytes());
                    own_error = Some(e);
                }
            }
        }
        let found = transport.broadcast_bytes(&message)?;
        let state = match found.split_first() {
            Some((&NOTHING, _)) => self.start(problem, transport)?,
            Some((&FOUND, bytes)) => {
                let restored = self.restore(bytes, problem, transport, &shown);
                agree(transport, restored)?
            }
            Some((_, reason)) => {
                return Err(own_error.unwrap_or_else(|| Error::Transport {
                    reason: format!("rank 0: {}", String::from_utf8_lossy(reason)),
                }));
            }
            None => {
                return Err(Error::Transport {
                    reason: "rank 0 sent no checkpoint answer".to_string(),
                });
            }
        };
        let every = checkpointing.interval();
        let state = self.drive(state, problem, observer, transport, &mut |st, t| {
            if st.done || st.epoch % every == 0 {
                self.save(st, t, path)
            } else {
                Ok(())
            }
        })?;
        Ok(self.report(&state, clock))
    }

    /// Rank 0 writes every island's state; the others send theirs.
    fn save(&self, st: &Islands<E>, transport: &dyn Transport, path: &Path) -> Result<()> {
        let shown = path.display().to_string();
        let mine = st
            .runs
            .iter()
            .zip(&st.taken)
            .map(|(run, &taken)| Ok((run.to_checkpoint_bytes()?, taken)))
            .collect::<Result<SavedIslands>>()
            .and_then(|islands| {
                postcard::to_stdvec(&islands)
                    .map_err(|e| refuse(&shown, format!("cannot encode the islands: {e}")))
            });
        let mine = agree(transport, mine)?;
        let written = match transport.gather_bytes(&mine)? {
            None => Ok(()),
            Some(ranks) => ranks
                .iter()
                .map(|bytes| {
                    postcard::from_bytes::<SavedIslands>(bytes)
                        .map_err(|e| refuse(&shown, format!("a rank's islands are garbled: {e}")))
                })
                .collect::<Result<Vec<_>>>()
                .and_then(|ranks| {
                    let saved = SavedOut {
                        crate_version: CRATE_VERSION,
                        archipelago: self,
                        epoch: st.epoch,
                        migrations: st.migrations,
                        history: &st.history,
                        records: &st.records,
                        pool: &st.pool,
                        pooled: &st.pooled,
                        flags: [st.stopped, st.done, st.refined],
                        islands: ranks.into_iter().flatten().collect(),
                    };
                    postcard::to_stdvec(&saved)
                        .map_err(|e| refuse(&shown, format!("cannot encode: {e}")))
                })
                .and_then(|payload| write_checkpoint(path, &frame(MAGIC, &payload))),
        };
        agree(transport, written)
    }

    /// This rank's islands from checkpoint bytes.
    fn restore(
        &self,
        bytes: &[u8],
        problem: &dyn Problem,
        transport: &dyn Transport,
        shown: &str,
    ) -> Result<Islands<E>> {
        let payload = unframe(MAGIC, bytes, shown)?;
        let saved: SavedIn<E> = postcard::from_bytes(payload)
            .map_err(|e| refuse(shown, format!("corrupt or of another engine: {e}")))?;
        if saved.crate_version != CRATE_VERSION {
            return Err(refuse(
                shown,
                format!(
                    "made by hpsoga {}, this is hpsoga {CRATE_VERSION}",
                    saved.crate_version
                ),
            ));
        }
        // Where evaluations run never changes a result.
        let mut theirs = saved.archipelago;
        theirs.options = theirs
            .options
            .clone()
            .parallelism(self.options().get_parallelism());
        if theirs != *self {
            return Err(refuse(
                shown,
                format!(
                    "made by another archipelago: it has {} islands of {:?}, {:?}, {:?}, {:?}; \
                     this run asks for {} islands of {:?}, {:?}, {:?}, {:?}",
                    theirs.islands(),
                    names(theirs.engines()),
                    theirs.topology(),
                    theirs.migration(),
                    theirs.options(),
                    self.islands(),
                    names(self.engines()),
                    self.topology(),
                    self.migration(),
                    self.options()
                ),
            ));
        }
        let k = self.islands();
        if saved.islands.len() != k || saved.records.len() != k {
            return Err(refuse(
                shown,
                format!("holds {} islands, not {k}", saved.islands.len()),
            ));
        }
        let block = self.block(transport)?;
        let runs = block
            .clone()
            .map(|i| {
                Run::from_checkpoint_bytes(
                    self.engines()[i].clone(),
                    problem.bounds(),
                    &self.island_options(i),
                    &saved.islands[i].0,
                )
                .map_err(|e| refuse(shown, format!("island {i}: {e}")))
            })
            .collect::<Result<Vec<_>>>()?;
        let [stopped, done, refined] = saved.flags;
        Ok(Islands {
            first: block.start,
            taken: block.map(|i| saved.islands[i].1).collect(),
            runs,
            epoch: saved.epoch,
            migrations: saved.migrations,
            history: saved.history,
            records: saved.records,
            pool: saved.pool,
            pooled: saved.pooled,
            stopped,
            done,
            refined,
        })
    }
}

fn names<E: Engine>(engines: &[E]) -> Vec<&str> {
    engines.iter().map(|e| e.name()).collect()
}
