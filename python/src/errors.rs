//! The crate's errors as Python exceptions, with the crate's own message:
//! a bad value (a setting, a length, a bound) is a `ValueError`, a file
//! that cannot be read or written an `OSError`, a call out of order a
//! `RuntimeError`.

use std::panic::{AssertUnwindSafe, catch_unwind};

use hpsoga::Error;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::{PyErr, PyResult};

/// The exception for a crate error.
pub fn to_py(error: Error) -> PyErr {
    let message = error.to_string();
    match error {
        Error::File { .. } | Error::FolderInUse { .. } => PyOSError::new_err(message),
        Error::OutOfOrder(_) | Error::Transport { .. } | Error::Integration(_) => {
            PyRuntimeError::new_err(message)
        }
        _ => PyValueError::new_err(message),
    }
}

/// `ValueError(message)`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// Maps a crate result into a Python one.
pub trait IntoPy<T> {
    /// The value, or the crate error as a Python exception.
    fn py(self) -> pyo3::PyResult<T>;
}

impl<T> IntoPy<T> for hpsoga::Result<T> {
    fn py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py)
    }
}

/// Runs `f`, turning a panic into `RuntimeError` with the panic's message,
/// so that no panic crosses into Python as pyo3's `PanicException` (which
/// `except Exception` does not catch). A run a panic left half-changed is
/// refused from then on (its lock is poisoned).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_string());
        Err(PyRuntimeError::new_err(format!(
            "hpsoga panicked (a bug, please report it): {message}"
        )))
    })
}

/// Runs `f` with the interpreter released, under [`guard`].
pub fn detached<T: Send>(py: pyo3::Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| guard(|| Ok(f())))
}
