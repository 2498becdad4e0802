//! A [`FrontRun`] as checkpoint bytes, and back (feature `serde`): the
//! framing of [`crate::checkpoint`] (magic `HPSOGA-F`, format, length,
//! checksum) around the postcard encoding of the crate version, the
//! engine's name and the run.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::Result;
use crate::problem::Bounds;
use crate::run::checkpoint::{
    CRATE_VERSION, PayloadOut, corrupt, differ, frame, read_checkpoint, refuse, run_bytes,
    write_checkpoint,
};

use super::engine::FrontEngine;
use super::report::FrontOptions;
use super::run::FrontRun;

const MAGIC: &[u8; 8] = b"HPSOGA-F";

impl<E> FrontRun<E>
where
    E: FrontEngine + Serialize + DeserializeOwned + PartialEq + std::fmt::Debug,
    E::State: Serialize + DeserializeOwned,
{
    /// The run as checkpoint bytes: its archive, history, population and
    /// random stream, everything a resume needs to go on bit for bit.
    ///
    /// ```
    /// use hpsoga::{NoObserver, Termination};
    /// use hpsoga::multi::{FrontOptions, FrontRun, MultiProblem, Nsga2};
    /// use hpsoga::testfns::Zdt;
    ///
    /// let zdt2 = Zdt::new(2)?;
    /// let options = FrontOptions::new(Termination::new().max_iterations(30), 4);
    /// let new = || FrontRun::new(Nsga2::new().population(20), zdt2.bounds(), 2, options.clone());
    ///
    /// let mut halfway = new()?;
    /// for _ in 0..=10 {
    ///     let (f, v) = zdt2.evaluate_rows(halfway.ask());
    ///     halfway.tell(&f, &v)?;
    /// }
    /// let bytes = halfway.to_checkpoint_bytes()?;
    /// let mut resumed = FrontRun::from_checkpoint_bytes(Nsga2::new().population(20), zdt2.bounds(), 2, &options, &bytes)?;
    /// let resumed = resumed.run(&zdt2, &mut NoObserver)?;
    /// let whole = new()?.run(&zdt2, &mut NoObserver)?;
    /// assert_eq!(resumed.archive, whole.archive);
    /// assert_eq!(resumed.population, whole.population);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Checkpoint`](crate::Error::Checkpoint) if the state cannot
    /// be encoded.
    pub fn to_checkpoint_bytes(&self) -> Result<Vec<u8>> {
        let payload = postcard::to_stdvec(&PayloadOut {
            crate_version: CRATE_VERSION,
            engine_name: self.engine.name(),
            run: self,
        })
        .map_err(|e| refuse("<memory>", format!("cannot encode the run: {e}")))?;
        Ok(frame(MAGIC, &payload))
    }

    /// Writes the run to `path` atomically (as
    /// [`Run::save`](crate::Run::save)).
    ///
    /// # Errors
    /// [`Error::File`](crate::Error::File) when it cannot be written.
    pub fn save(&self, path: &Path) -> Result<()> {
        write_checkpoint(path, &self.to_checkpoint_bytes()?)
    }

    /// A run read back from checkpoint bytes, for `engine` inside `bounds`
    /// on `objective_count` objectives with `options`: everything but the
    /// parallelism must be what the checkpoint was made with.
    ///
    /// # Errors
    /// [`Error::Checkpoint`](crate::Error::Checkpoint) for bytes that are
    /// not a front checkpoint, are truncated or corrupt, come from another
    /// crate version, engine, engine settings, bounds, objective count,
    /// seed, termination or archive capacity; the reason names which.
    pub fn from_checkpoint_bytes(
        engine: E,
        bounds: &Bounds,
        objective_count: usize,
        options: &FrontOptions,
        bytes: &[u8],
    ) -> Result<Self> {
        Self::decode(
            engine,
            (bounds, objective_count),
            options,
            bytes,
            "<memory>",
        )
    }

    /// Reads a checkpoint file written by [`save`](Self::save).
    ///
    /// # Errors
    /// As [`from_checkpoint_bytes`](Self::from_checkpoint_bytes), and when
    /// the file cannot be read.
    pub fn resume(
        engine: E,
        bounds: &Bounds,
        objective_count: usize,
        options: &FrontOptions,
        path: &Path,
    ) -> Result<Self> {
        let bytes = read_checkpoint(path)?;
        let name = path.display().to_string();
        Self::decode(engine, (bounds, objective_count), options, &bytes, &name)
    }

    fn decode(
        engine: E,
        (bounds, objective_count): (&Bounds, usize),
        options: &FrontOptions,
        bytes: &[u8],
        path: &str,
    ) -> Result<Self> {
        engine.validate(&options.termination)?;
        engine.check_objectives(objective_count)?;
        let state = run_bytes(MAGIC, bytes, path, engine.name())?;
        let mut run: FrontRun<E> = postcard::from_bytes(state).map_err(|e| corrupt(path, e))?;
        let mismatch =
            |what: &str, stored: String, given: String| differ(path, what, stored, given);
        if run.engine != engine {
            return Err(mismatch(
                "engine settings",
                format!("{:?}", run.engine),
                format!("{engine:?}"),
            ));
        }
        run.engine = engine;
        if &run.bounds != bounds || run.objective_count != objective_count {
            return Err(refuse(
                path,
                "problem bounds or objective count differ: it was made for another problem",
            ));
        }
        if !run.fits() {
            return Err(refuse(
                path,
                "corrupt: its state does not fit its engine's settings",
            ));
        }
        if run.options.seed != options.seed {
            return Err(mismatch(
                "seeds",
                run.options.seed.to_string(),
                options.seed.to_string(),
            ));
        }
        if run.options.termination != options.termination {
            return Err(mismatch(
                "terminations",
                format!("{:?}", run.options.termination),
                format!("{:?}", options.termination),
            ));
        }
        if run.options.archive_capacity != options.archive_capacity {
            return Err(mismatch(
                "archive capacities",
                format!("{:?}", run.options.archive_capacity),
                format!("{:?}", options.archive_capacity),
            ));
        }
        // Parallelism never changes a result: the resumed run takes the
        // caller's.
        run.options = options.clone();
        Ok(run)
    }
}
