//! Checkpoints: the whole state of a [`Run`] in a file, written atomically,
//! and a resume that continues it bit for bit (feature `serde`).
//!
//! A checkpoint file is
//!
//! ```text
//! "HPSOGA-C" | format version: u32 LE | payload length: u64 LE
//!            | FNV-1a 64 of the payload: u64 LE | payload
//! ```
//!
//! where the payload is the [postcard](https://docs.rs/postcard) encoding
//! (a stable wire format; floats stored as their bits, so infinities and
//! every last digit survive) of the crate version, the engine's name and
//! the run. The checksum catches truncation and accidental corruption, not
//! tampering.

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::engine::Engine;
use crate::error::{Error, Result};
use crate::problem::{Bounds, Problem};

use super::{Observer, Report, Run, RunOptions};

const MAGIC: &[u8; 8] = b"HPSOGA-C";
const FORMAT_VERSION: u32 = 8;
const HEADER_LEN: usize = 8 + 4 + 8 + 8;
pub(crate) const CRATE_VERSION: &str = env!("CARGO_PKG_VERSION");

/// When and where [`Run::minimize_checkpointed`] writes checkpoints.
///
/// ```
/// use hpsoga::Checkpointing;
/// let c = Checkpointing::every(10, "run.ckpt")?;
/// assert_eq!(c.interval(), 10);
/// assert!(Checkpointing::every(0, "run.ckpt").is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[must_use]
pub struct Checkpointing {
    every: usize,
    path: PathBuf,
}

impl Checkpointing {
    /// A checkpoint at `path` every `iterations` iterations, and one when
    /// the run ends.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for `iterations == 0`.
    pub fn every(iterations: usize, path: impl Into<PathBuf>) -> Result<Self> {
        if iterations == 0 {
            return Err(Error::setting(
                "checkpoint interval",
                0,
                "at least 1 iteration",
            ));
        }
        Ok(Checkpointing {
            every: iterations,
            path: path.into(),
        })
    }

    /// Iterations between two checkpoints.
    pub fn interval(&self) -> usize {
        self.every
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// A payload: the crate version and the engine's name, then the run (a
/// [`Run`], or any other run loop that checkpoints the same way).
#[derive(Serialize)]
pub(crate) struct PayloadOut<'a, R> {
    pub(crate) crate_version: &'a str,
    pub(crate) engine_name: &'a str,
    pub(crate) run: &'a R,
}

/// The first two fields of a payload ([`PayloadOut`]'s), read before
/// the run that follows them.
#[derive(serde::Deserialize)]
struct PayloadHead {
    crate_version: String,
    engine_name: String,
}

/// The run's bytes in framed checkpoint `bytes` (`magic`), once the
/// frame, the crate version and the engine's name (`engine`) are checked.
/// The version and the name come first: read alone, another engine's
/// checkpoint is refused by name rather than by whatever its state looks
/// like read as this one's.
pub(crate) fn run_bytes<'b>(
    magic: &[u8; 8],
    bytes: &'b [u8],
    path: &str,
    engine: &str,
) -> Result<&'b [u8]> {
    let payload = unframe(magic, bytes, path)?;
    let (head, state) =
        postcard::take_from_bytes::<PayloadHead>(payload).map_err(|e| corrupt(path, e))?;
    if head.crate_version != CRATE_VERSION {
        return Err(refuse(
            path,
            format!(
                "made by hpsoga {}, this is hpsoga {CRATE_VERSION}",
                head.crate_version
            ),
        ));
    }
    if head.engine_name != engine {
        return Err(refuse(
            path,
            format!("made by engine {}, not {engine}", head.engine_name),
        ));
    }
    Ok(state)
}

/// A setting the checkpoint was made with and the resume asks otherwise.
pub(crate) fn differ(path: &str, what: &str, stored: String, given: String) -> Error {
    refuse(
        path,
        format!("{what} differ: the checkpoint has {stored}, the run asks for {given}"),
    )
}

/// A payload postcard could not read.
pub(crate) fn corrupt(path: &str, e: postcard::Error) -> Error {
    refuse(path, format!("corrupt or of another engine: {e}"))
}

pub(crate) fn refuse(path: &str, reason: impl Into<String>) -> Error {
    Error::Checkpoint {
        path: path.to_string(),
        reason: reason.into(),
    }
}

/// `payload` behind the header of the module docs, with `magic`.
pub(crate) fn frame(magic: &[u8; 8], payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(magic);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crate::files::fnv1a(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// The payload of [`frame`]d bytes, once magic, format, length and
/// checksum are checked; `path` names the file in the error.
pub(crate) fn unframe<'b>(magic: &[u8; 8], bytes: &'b [u8], path: &str) -> Result<&'b [u8]> {
    if bytes.len() < HEADER_LEN || &bytes[..8] != magic {
        return Err(refuse(path, "not a checkpoint file of this kind"));
    }
    let word = |at: usize, n: usize| {
        let mut b = [0u8; 8];
        b[..n].copy_from_slice(&bytes[at..at + n]);
        u64::from_le_bytes(b)
    };
    let format = word(8, 4);
    if format != u64::from(FORMAT_VERSION) {
        return Err(refuse(
            path,
            format!("format version {format}, this crate reads {FORMAT_VERSION}"),
        ));
    }
    let (length, checksum) = (word(12, 8), word(20, 8));
    let payload = &bytes[HEADER_LEN..];
    if payload.len() as u64 != length {
        return Err(refuse(
            path,
            format!(
                "truncated or padded: {} payload bytes, the header says {length}",
                payload.len()
            ),
        ));
    }
    if crate::files::fnv1a(payload) != checksum {
        return Err(refuse(path, "corrupt: the checksum does not match"));
    }
    Ok(payload)
}

/// The largest checkpoint file this crate writes or reads, 1 GiB: a run
/// whose state would be larger is refused at its first checkpoint (it
/// could never be resumed), and a larger file is refused from its header
/// alone, before it is read.
///
/// ```
/// // A population of 1,000 points of 10,000 coordinates is 80 MB of state.
/// assert!(1_000 * 10_000 * 8 < hpsoga::checkpoint::MAX_CHECKPOINT_BYTES);
/// ```
pub const MAX_CHECKPOINT_BYTES: u64 = 1 << 30;

/// Reads a checkpoint file: a regular file only (a FIFO or device would
/// block or never end), its header checked (format version, declared
/// length against the file's, [`MAX_CHECKPOINT_BYTES`]) before the rest
/// is read, and never more than the header declared.
pub(crate) fn read_checkpoint(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let shown = path.display().to_string();
    let cannot = |e: std::io::Error| refuse(&shown, format!("cannot read: {e}"));
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => return Err(refuse(&shown, "not a regular file")),
        Ok(_) => {}
        Err(e) => return Err(cannot(e)),
    }
    let mut file = std::fs::File::open(path).map_err(cannot)?;
    let len = file.metadata().map_err(cannot)?.len();
    let mut head = [0u8; HEADER_LEN];
    if len < HEADER_LEN as u64 {
        return Err(refuse(&shown, "not a checkpoint file of this kind"));
    }
    file.read_exact(&mut head).map_err(cannot)?;
    let format = u32::from_le_bytes(head[8..12].try_into().expect("4 bytes"));
    if format != FORMAT_VERSION {
        // The magic is checked with the payload; a wrong one is named so.
        if &head[..7] != b"HPSOGA-" {
            return Err(refuse(&shown, "not a checkpoint file of this kind"));
        }
        return Err(refuse(
            &shown,
            format!("format version {format}, this crate reads {FORMAT_VERSION}"),
        ));
    }
    let declared = u64::from_le_bytes(head[12..20].try_into().expect("8 bytes"));
    if len > MAX_CHECKPOINT_BYTES {
        return Err(refuse(
            &shown,
            format!("{len} bytes, more than the {MAX_CHECKPOINT_BYTES} a checkpoint may have"),
        ));
    }
    if declared != len - HEADER_LEN as u64 {
        return Err(refuse(
            &shown,
            format!(
                "truncated or padded: {} payload bytes, the header says {declared}",
                len - HEADER_LEN as u64
            ),
        ));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    bytes.extend_from_slice(&head);
    // `take`: a file that grew since its length was read is cut, and then
    // fails its checksum, rather than being read without end.
    (&mut file)
        .take(declared)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    Ok(bytes)
}

/// Writes checkpoint bytes atomically, creating the folder.
pub(crate) fn write_checkpoint(path: &Path, bytes: &[u8]) -> Result<()> {
    if bytes.len() as u64 > MAX_CHECKPOINT_BYTES {
        return Err(refuse(
            &path.display().to_string(),
            format!(
                "the run's state is {} bytes, more than the {MAX_CHECKPOINT_BYTES} a checkpoint may have",
                bytes.len()
            ),
        ));
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::file(dir, "create", e))?;
    }
    crate::files::write_atomic(path, bytes)
}

impl<E> Run<E>
where
    E: Engine + Serialize + DeserializeOwned + PartialEq + std::fmt::Debug,
    E::State: Serialize + DeserializeOwned,
{
    /// The run as checkpoint bytes (see the [module](crate::checkpoint)
    /// docs for the layout).
    ///
    /// # Errors
    /// [`Error::Checkpoint`] if the state cannot be encoded.
    pub fn to_checkpoint_bytes(&self) -> Result<Vec<u8>> {
        let payload = postcard::to_stdvec(&PayloadOut {
            crate_version: CRATE_VERSION,
            engine_name: self.engine.name(),
            run: self,
        })
        .map_err(|e| {
            // postcard drops a custom error's message; the crate's one
            // custom error is an engine state without an encoding.
            let hint = match e {
                postcard::Error::SerdeSerCustom => {
                    " (an engine held by AnyEngine::new cannot encode its state: \
                     wrap it with AnyEngine::checkpointable)"
                }
                _ => "",
            };
            refuse("<memory>", format!("cannot encode the run: {e}{hint}"))
        })?;
        Ok(frame(MAGIC, &payload))
    }

    /// Writes the run to `path` atomically: to a temporary file in the same
    /// folder, flushed to disk, then renamed over `path`, so that a kill at
    /// any moment leaves either the previous checkpoint or this one.
    ///
    /// The folder is created if it does not exist.
    ///
    /// # Errors
    /// [`Error::File`] naming the path and the step that failed when it
    /// cannot be written ([`write_atomic`](crate::files::write_atomic)).
    pub fn save(&self, path: &Path) -> Result<()> {
        write_checkpoint(path, &self.to_checkpoint_bytes()?)
    }

    /// A run read back from checkpoint bytes, for `engine` inside `bounds`
    /// with `options`: everything must be what the checkpoint was made
    /// with, or it is refused.
    ///
    /// # Errors
    /// [`Error::Checkpoint`] for bytes that are not a checkpoint, are
    /// truncated or corrupt, come from another crate version or format, or
    /// from another engine, engine settings, problem bounds, seed, ranking,
    /// termination, initial population or local search; the reason names
    /// which. Parallelism may differ: it never changes a result.
    pub fn from_checkpoint_bytes(
        engine: E,
        bounds: &Bounds,
        options: &RunOptions,
        bytes: &[u8],
    ) -> Result<Self> {
        Self::decode(engine, bounds, options, bytes, "<memory>")
    }

    /// Reads a checkpoint file written by [`save`](Self::save), as
    /// [`from_checkpoint_bytes`](Self::from_checkpoint_bytes) does.
    ///
    /// # Errors
    /// As [`from_checkpoint_bytes`](Self::from_checkpoint_bytes), and
    /// [`Error::Checkpoint`] when the file cannot be read.
    pub fn resume(engine: E, bounds: &Bounds, options: &RunOptions, path: &Path) -> Result<Self> {
        let bytes = read_checkpoint(path)?;
        Self::decode(engine, bounds, options, &bytes, &path.display().to_string())
    }

    fn decode(
        engine: E,
        bounds: &Bounds,
        options: &RunOptions,
        bytes: &[u8],
        path: &str,
    ) -> Result<Self> {
        // The engine indexes its state by its settings: settings it would
        // refuse cannot be trusted to read one.
        engine.validate(options.get_termination())?;
        let state = run_bytes(MAGIC, bytes, path, engine.name())?;
        let mut run: Run<E> = postcard::from_bytes(state).map_err(|e| corrupt(path, e))?;
        let mismatch =
            |what: &str, stored: String, given: String| differ(path, what, stored, given);
        if run.engine != engine {
            return Err(mismatch(
                "engine settings",
                format!("{:?}", run.engine),
                format!("{engine:?}"),
            ));
        }
        // The stored engine only names its settings; the run goes on with
        // the one it was found equal to.
        run.engine = engine;
        if !run.fits() {
            return Err(refuse(
                path,
                "corrupt: its state does not fit its engine's settings",
            ));
        }
        if &run.bounds != bounds {
            return Err(refuse(
                path,
                "problem bounds differ: it was made for another problem",
            ));
        }
        let (a, b) = (&run.options, options);
        if a.seed() != b.seed() {
            return Err(mismatch(
                "seeds",
                a.seed().to_string(),
                b.seed().to_string(),
            ));
        }
        if a.get_ranking() != b.get_ranking() {
            return Err(mismatch(
                "rankings",
                format!("{:?}", a.get_ranking()),
                format!("{:?}", b.get_ranking()),
            ));
        }
        if a.get_termination() != b.get_termination() {
            return Err(mismatch(
                "terminations",
                format!("{:?}", a.get_termination()),
                format!("{:?}", b.get_termination()),
            ));
        }
        if a.get_initial_population() != b.get_initial_population() {
            return Err(refuse(path, "initial populations differ"));
        }
        if a.stage != b.stage {
            return Err(mismatch(
                "stages",
                format!("{:?}", a.get_stage()),
                format!("{:?}", b.get_stage()),
            ));
        }
        // Parallelism never changes a result: the resumed run takes the
        // caller's.
        run.options = options.clone();
        Ok(run)
    }

    /// As [`minimize`](Self::minimize), writing a checkpoint every
    /// `checkpointing.interval()` iterations and once at the end (a
    /// finished run's checkpoint resumes to its final report).
    ///
    /// ```
    /// use hpsoga::{Checkpointing, NoObserver, Problem, Pso, Run, RunOptions, Termination,
    ///              testfns::Sphere};
    ///
    /// let dir = std::env::temp_dir().join(format!("hpsoga-doc-{}", std::process::id()));
    /// std::fs::create_dir_all(&dir).unwrap();
    /// let path = dir.join("pso.ckpt");
    /// let sphere = Sphere::new(4)?;
    /// let options = RunOptions::new(Termination::new().max_iterations(50), 3);
    ///
    /// // A run stopped after 20 iterations and saved...
    /// let mut run = Run::new(Pso::new(), sphere.bounds(), options.clone())?;
    /// for _ in 0..=20 {
    ///     let results: Vec<_> = run.ask().chunks(4).map(|x| sphere.evaluate(x)).collect();
    ///     run.tell(&results)?;
    /// }
    /// run.save(&path)?;
    /// // ... resumed from its checkpoint ends where an uninterrupted one does.
    /// let resumed = Run::resume(Pso::new(), sphere.bounds(), &options, &path)?
    ///     .minimize_checkpointed(&sphere, &mut NoObserver, &Checkpointing::every(10, &path)?)?;
    /// let whole = Run::new(Pso::new(), sphere.bounds(), options)?.minimize(&sphere, &mut NoObserver)?;
    /// assert!(resumed.same_outcome(&whole));
    /// # std::fs::remove_dir_all(&dir).ok();
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`minimize`](Self::minimize), and [`Error::Checkpoint`] when a
    /// checkpoint cannot be written (the run stops there; the last
    /// checkpoint written is intact).
    pub fn minimize_checkpointed(
        &mut self,
        problem: &dyn Problem,
        observer: &mut dyn Observer,
        checkpointing: &Checkpointing,
    ) -> Result<Report> {
        let every = checkpointing.every;
        // The temporaries of checkpoint writes a kill cut short.
        crate::files::sweep_temporaries(&checkpointing.path)?;
        self.minimize_until(problem, observer, &mut |run| {
            if run.is_finished() || run.iterations() % every == 0 {
                run.save(&checkpointing.path)?;
            }
            Ok(())
        })?;
        if self.options.stage.is_some() && self.local_report().is_none() {
            // The local stage runs in one piece: its checkpoint is the one
            // before it (resuming repeats it, to the same bits) and the one
            // after.
            self.refine_after(problem, observer)?;
            self.save(&checkpointing.path)?;
        }
        Ok(self.report())
    }
}
