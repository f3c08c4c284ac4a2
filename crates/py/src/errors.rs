//! Python exceptions: one tree under `VesselsimError`, and the mapping from Rust errors.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyFileExistsError, PyKeyboardInterrupt, PyMemoryError, PyOSError, PyValueError};
use pyo3::PyErr;
use vesselsim::core::error::CoreError;
use vesselsim::Error;

create_exception!(_native, VesselsimError, PyException, "Base class of vesselsim's errors.");
create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "A scenario file or dict is invalid (names file, line and key)."
);
create_exception!(_native, ParameterError, PyValueError, "A parameter, shape or value is invalid.");

/// Newtype so `?` converts vesselsim errors into Python exceptions.
pub struct PyVsError(pub Error);

impl From<Error> for PyVsError {
    fn from(e: Error) -> Self {
        PyVsError(e)
    }
}

impl From<CoreError> for PyVsError {
    fn from(e: CoreError) -> Self {
        PyVsError(Error::Core(e))
    }
}

impl From<vesselsim::params::ParamError> for PyVsError {
    fn from(e: vesselsim::params::ParamError) -> Self {
        PyVsError(Error::Param(e))
    }
}

impl From<PyVsError> for PyErr {
    fn from(e: PyVsError) -> PyErr {
        let msg = e.0.to_string();
        match e.0 {
            Error::Scenario { .. } => ScenarioError::new_err(msg),
            Error::Param(_) | Error::Control(_) => ParameterError::new_err(msg),
            Error::Core(c) => match c {
                CoreError::EulerSingularity { .. }
                | CoreError::QuaternionNotUnit { .. }
                | CoreError::ShapeMismatch { .. }
                | CoreError::OutOfRange { .. }
                | CoreError::Parameter { .. }
                | CoreError::VesselIndex { .. } => ParameterError::new_err(msg),
                CoreError::OutOfMemory { .. } => PyMemoryError::new_err(msg),
                CoreError::Io { .. } => PyOSError::new_err(msg),
                CoreError::OutputExists { .. } => PyFileExistsError::new_err(msg),
                CoreError::Interrupted => PyKeyboardInterrupt::new_err(msg),
            },
        }
    }
}

/// Shorthand for a `ParameterError` (from a message, or from the env and control crates'
/// parameter errors, which name their parameter).
pub fn param_error(msg: impl std::fmt::Display) -> PyErr {
    ParameterError::new_err(msg.to_string())
}
