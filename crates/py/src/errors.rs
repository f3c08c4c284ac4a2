//! Python exceptions: one tree under `VesselsimError`, and the mapping from Rust errors.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyFileExistsError, PyKeyboardInterrupt, PyMemoryError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use pyo3::PyErr;
use vesselsim::core::error::CoreError;
use vesselsim::Error;

create_exception!(_native, VesselsimError, PyException, "Base class of vesselsim's errors.");

/// `ScenarioError(VesselsimError, ValueError)` and `ParameterError(VesselsimError, ValueError)`:
/// one tree under `VesselsimError` whose invalid-input errors are also `ValueError`s (two bases,
/// which `create_exception!` cannot give), made once when the module is imported.
static SCENARIO_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static PARAMETER_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `type(name, (VesselsimError, ValueError), {...})`, shown as `vesselsim.exceptions.<name>`.
fn value_error_type(py: Python<'_>, name: &str, doc: &str) -> PyResult<Py<PyType>> {
    let bases = PyTuple::new(py, [py.get_type::<VesselsimError>(), py.get_type::<PyValueError>()])?;
    let dict = PyDict::new(py);
    dict.set_item("__doc__", doc)?;
    dict.set_item("__module__", "vesselsim.exceptions")?;
    Ok(py.get_type::<PyType>().call1((name, bases, dict))?.downcast_into::<PyType>()?.unbind())
}

/// The two exception types (made on the first call, at import).
pub fn exception_types(py: Python<'_>) -> PyResult<(Bound<'_, PyType>, Bound<'_, PyType>)> {
    let scenario = match SCENARIO_ERROR.get(py) {
        Some(t) => t.bind(py).clone(),
        None => {
            let t = value_error_type(
                py,
                "ScenarioError",
                "A scenario file or dict is invalid (names file, line and key).",
            )?;
            SCENARIO_ERROR.get_or_init(py, || t).bind(py).clone()
        }
    };
    let parameter = match PARAMETER_ERROR.get(py) {
        Some(t) => t.bind(py).clone(),
        None => {
            let t = value_error_type(py, "ParameterError", "A parameter, shape or value is invalid.")?;
            PARAMETER_ERROR.get_or_init(py, || t).bind(py).clone()
        }
    };
    Ok((scenario, parameter))
}

/// An exception of one of the two types (a plain `ValueError` should the types be unavailable).
fn value_error(scenario: bool, msg: String) -> PyErr {
    Python::attach(|py| match exception_types(py) {
        Ok((s, p)) => PyErr::from_type(if scenario { s } else { p }, msg),
        Err(_) => PyValueError::new_err(msg),
    })
}

/// A `ScenarioError`.
pub fn scenario_error(msg: impl std::fmt::Display) -> PyErr {
    value_error(true, msg.to_string())
}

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
            Error::Scenario { .. } => scenario_error(msg),
            Error::Param(_) | Error::Control(_) => param_error(msg),
            Error::Core(c) => match c {
                CoreError::EulerSingularity { .. }
                | CoreError::QuaternionNotUnit { .. }
                | CoreError::ShapeMismatch { .. }
                | CoreError::OutOfRange { .. }
                | CoreError::Parameter { .. }
                | CoreError::VesselIndex { .. } => param_error(msg),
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
    value_error(false, msg.to_string())
}
