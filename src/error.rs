//! The crate's one error type.

/// Everything that can go wrong in this crate, as one enum.
///
/// Configuration errors are returned before any evaluation is made; each
/// variant names the offending value so that a message alone is enough to
/// fix the call.
///
/// ```
/// use hpsoga::{Bounds, Error};
///
/// let err = Bounds::new(vec![0.0, 1.0], vec![1.0, 1.0]).unwrap_err();
/// assert!(matches!(err, Error::EmptyInterval { index: 1, .. }));
/// assert!(err.to_string().contains("coordinate 1"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem or a bounds box with no coordinates.
    #[error("dimension must be at least 1, got 0")]
    ZeroDimension,

    /// Lower and upper bound vectors of different lengths.
    #[error("bounds have {lower} lower values but {upper} upper values")]
    BoundsLength {
        /// Number of lower bounds given.
        lower: usize,
        /// Number of upper bounds given.
        upper: usize,
    },

    /// A coordinate whose lower bound is not strictly below its upper bound.
    #[error("coordinate {index}: lower bound {lower} is not below upper bound {upper}")]
    EmptyInterval {
        /// Index of the coordinate.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },

    /// A coordinate with a NaN or infinite bound.
    #[error("coordinate {index}: bounds [{lower}, {upper}] are not finite")]
    NonFiniteBound {
        /// Index of the coordinate.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },

    /// A setting outside its allowed range.
    #[error("{name} = {value} is invalid: expected {expected}")]
    InvalidSetting {
        /// Name of the setting, as the builder method spells it.
        name: &'static str,
        /// The value that was given, formatted.
        value: String,
        /// What would have been accepted.
        expected: &'static str,
    },

    /// A vector of the wrong length handed to a function that needs a
    /// specific one.
    #[error("{what} has length {actual}, expected {expected}")]
    LengthMismatch {
        /// What the vector is.
        what: &'static str,
        /// The length it has.
        actual: usize,
        /// The length it should have.
        expected: usize,
    },

    /// A value handed in that is NaN or infinite where a finite one is needed.
    #[error("{what} at index {index} is not finite ({value})")]
    NonFiniteInput {
        /// What the value is.
        what: &'static str,
        /// Index of the value within its vector (0 for a scalar).
        index: usize,
        /// The value.
        value: f64,
    },

    /// A value outside the bounds it must lie in.
    #[error("{what} at index {index} is {value}, outside [{lower}, {upper}]")]
    OutOfBounds {
        /// What the value is.
        what: &'static str,
        /// Index of the value within its vector.
        index: usize,
        /// The value.
        value: f64,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },

    /// A run driven by hand out of order: a tell without a pending ask, or
    /// after the run has ended.
    #[error("run used out of order: {0}")]
    OutOfOrder(&'static str),

    /// A termination rule with no limit at all: the run would never end.
    #[error(
        "termination has no limit: set max_iterations, max_evaluations, target or stall_iterations"
    )]
    NoTermination,

    /// A checkpoint that cannot be written or read, or that belongs to
    /// another run: the reason says which (another seed, engine settings,
    /// problem, crate version; truncated; corrupt).
    #[error("checkpoint {path}: {reason}")]
    Checkpoint {
        /// The file (`<memory>` for bytes).
        path: String,
        /// What is wrong.
        reason: String,
    },

    /// A file that cannot be read or written: the path, what was being
    /// done (`read`, `write`, `rename`, ...) and the system's error, kept
    /// as [`source`](std::error::Error::source) ([`Error::file`] builds
    /// one).
    #[error("cannot {operation} {path}: {source}")]
    File {
        /// The file.
        path: String,
        /// What was being done.
        operation: &'static str,
        /// Why it failed: the system's error.
        source: IoError,
    },

    /// A run (or its checkpoint) handed a problem other than the one it
    /// began with: the same bounds, but other constraint counts or another
    /// [`Fingerprint`](crate::Fingerprint).
    #[error(
        "not the run's problem: its {part} differs; a run goes on only with the problem it began with"
    )]
    OtherProblem {
        /// What differs: the constraint counts, or the first part of the
        /// fingerprint that does.
        part: String,
    },

    /// Ranks of one archipelago started with other settings than rank 0
    /// (another seed, population, number of islands, problem): refused on
    /// every rank before the first evaluation.
    #[error(
        "rank {rank} was started with other settings than rank 0: its {part} differs; start every rank with the same settings"
    )]
    RanksDisagree {
        /// The first rank that differs.
        rank: usize,
        /// The first setting in which it does.
        part: String,
    },

    /// A result folder another run is writing: its lock (`files::FolderLock`,
    /// feature `serde`) is held.
    #[error(
        "result folder {path} is in use by {holder}: wait for it to end or choose another folder"
    )]
    FolderInUse {
        /// The folder.
        path: String,
        /// Who holds it (`process 1234`).
        holder: String,
    },

    /// A file or text whose content cannot be used: a syntax error (with its
    /// line and column), a value of the wrong type, an unknown key, or a
    /// value out of range; the reason names the key.
    #[error("{what}: {reason}")]
    Format {
        /// What was being read (`scenario file`, `solution file`, ...).
        what: &'static str,
        /// What is wrong, and where.
        reason: String,
    },

    /// The islands of an [`Archipelago`](crate::islands::Archipelago)
    /// could not exchange, or another rank ended the run with an error.
    #[error("island transport: {reason}")]
    Transport {
        /// What went wrong, and on which rank.
        reason: String,
    },

    /// An integration failed.
    #[error(transparent)]
    Integration(#[from] crate::integrate::Error),
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Shorthand for [`Error::File`]: `operation` (`read`, `create`, ...)
    /// on `path` failed with `source`.
    ///
    /// ```
    /// use std::error::Error as _;
    /// use hpsoga::Error;
    ///
    /// let io = std::fs::read("no/such/file").unwrap_err();
    /// let e = Error::file("no/such/file", "read", io);
    /// assert!(e.to_string().starts_with("cannot read no/such/file: "));
    /// let cause = e.source().unwrap().downcast_ref::<hpsoga::IoError>().unwrap();
    /// assert_eq!(cause.kind(), std::io::ErrorKind::NotFound);
    /// ```
    #[must_use]
    pub fn file(
        path: impl AsRef<std::path::Path>,
        operation: &'static str,
        source: std::io::Error,
    ) -> Error {
        Error::File {
            path: path.as_ref().display().to_string(),
            operation,
            source: IoError::from(source),
        }
    }

    /// Shorthand for [`Error::InvalidSetting`]: what an engine, a stage or
    /// a problem of one's own returns for a bad setting, as the crate's own
    /// do.
    ///
    /// ```
    /// use hpsoga::Error;
    /// let e = Error::setting("step", -0.5, "a step > 0");
    /// assert_eq!(e.to_string(), "step = -0.5 is invalid: expected a step > 0");
    /// ```
    #[must_use]
    pub fn setting(
        name: &'static str,
        value: impl std::fmt::Display,
        expected: &'static str,
    ) -> Self {
        Error::InvalidSetting {
            name,
            value: value.to_string(),
            expected,
        }
    }
}

/// Checks that a probability lies in [0, 1].
pub(crate) fn check_probability(name: &'static str, p: f64) -> Result<()> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(Error::setting(name, p, "a probability in [0, 1]"))
    }
}

/// Checks that a value is finite and not negative.
pub(crate) fn check_non_negative(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::setting(name, v, "a finite value >= 0"))
    }
}

/// Checks that a value is finite and strictly positive.
pub(crate) fn check_positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::setting(name, v, "a finite value > 0"))
    }
}

/// The system's error behind an [`Error::File`]: a shared
/// [`std::io::Error`], so that [`Error`] stays `Clone`. Two compare equal
/// when their kind and message do.
///
/// ```
/// use hpsoga::IoError;
/// let e = IoError::from(std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8"));
/// assert_eq!(e.kind(), std::io::ErrorKind::InvalidData);
/// assert_eq!(e.to_string(), "not UTF-8");
/// assert_eq!(e.get_ref().kind(), e.kind());
/// ```
#[derive(Debug, Clone)]
pub struct IoError(std::sync::Arc<std::io::Error>);

impl IoError {
    /// The kind of the system's error.
    pub fn kind(&self) -> std::io::ErrorKind {
        self.0.kind()
    }

    /// The system's error itself.
    pub fn get_ref(&self) -> &std::io::Error {
        &self.0
    }
}

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        IoError(std::sync::Arc::new(e))
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.kind() == other.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for IoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}
