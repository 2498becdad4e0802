//! The integrators' own error type.

/// What can go wrong in an integration, as one enum of this module's own
/// (it converts into the crate's [`Error`](crate::Error) with `?`).
///
/// ```
/// use hpsoga::integrate::{Error, Rk4};
/// assert!(matches!(Rk4::new(0), Err(Error::InvalidSetting { name: "steps", .. })));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A setting outside its allowed range.
    #[error("{name} = {value} is invalid: expected {expected}")]
    InvalidSetting {
        /// Name of the setting.
        name: &'static str,
        /// The value that was given, formatted.
        value: String,
        /// What would have been accepted.
        expected: &'static str,
    },

    /// A vector of the wrong length.
    #[error("{what} has length {actual}, expected {expected}")]
    LengthMismatch {
        /// What the vector is.
        what: &'static str,
        /// The length it has.
        actual: usize,
        /// The length it should have.
        expected: usize,
    },

    /// A NaN or infinite time or initial state.
    #[error("{what} at index {index} is not finite ({value})")]
    NonFiniteInput {
        /// What the value is.
        what: &'static str,
        /// Index of the value within its vector (0 for a scalar).
        index: usize,
        /// The value.
        value: f64,
    },

    /// The right-hand side of an ODE returned a NaN or infinite derivative.
    #[error("right-hand side returned a non-finite derivative at t = {t}")]
    NonFiniteDerivative {
        /// Time of the failing evaluation.
        t: f64,
    },

    /// The adaptive step size fell below its minimum.
    #[error("step size {step:e} fell below the minimum {min_step:e} at t = {t}")]
    StepSizeUnderflow {
        /// Time at which the step was attempted.
        t: f64,
        /// The step size the controller asked for.
        step: f64,
        /// The configured minimum step.
        min_step: f64,
    },

    /// The integrator took its maximum number of steps before reaching the
    /// end of the interval.
    #[error("maximum of {max_steps} steps reached at t = {t}")]
    MaxStepsReached {
        /// Time reached.
        t: f64,
        /// The configured maximum.
        max_steps: usize,
    },
}

/// `Result` with the integrators' [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    pub(crate) fn setting(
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
