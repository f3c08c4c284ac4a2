//! The one error type of vesselsim-core.

use thiserror::Error;

/// Every failure of the core crate. Variants carry the data a caller needs to report or match on.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CoreError {
    /// The Euler-angle rate transform T(φ, θ) is singular at cos θ = 0 (Fossen 1994 eq. 2.14).
    #[error("Euler-angle singularity: cos(theta) = 0 at theta = {theta} rad")]
    EulerSingularity { theta: f64 },
    /// A quaternion whose norm is not 1 within the tolerance.
    #[error("quaternion is not of unit norm: |q| = {norm} (allowed |1 - |q|| <= {tolerance})")]
    QuaternionNotUnit { norm: f64, tolerance: f64 },
    /// A buffer or array with the wrong number of elements.
    #[error("{what}: expected {expected} values, found {found}")]
    ShapeMismatch { what: String, expected: usize, found: usize },
    /// A parameter outside its allowed range.
    #[error("{name} = {value} is out of range: {allowed}")]
    OutOfRange { name: String, value: f64, allowed: String },
    /// A model parameter (or parameter combination) that the model cannot use.
    #[error("{key}: {message}")]
    Parameter { key: String, message: String },
    /// An allocation the size of which the user asked for failed.
    #[error("out of memory: cannot allocate {what}")]
    OutOfMemory { what: String },
    /// An index past the end of the fleet.
    #[error("vessel index {index} out of range for a fleet of {n}")]
    VesselIndex { index: usize, n: usize },
    /// An I/O failure, e.g. while writing a log.
    #[error("{context}: {message}")]
    Io { context: String, message: String },
    /// The output file exists and overwriting was not requested.
    #[error("output file {path} exists (pass --force / overwrite=True to replace it)")]
    OutputExists { path: String },
    /// The run was interrupted (e.g. Ctrl-C) before it finished.
    #[error("interrupted")]
    Interrupted,
}

/// Result alias of the core crate.
pub type CoreResult<T> = Result<T, CoreError>;

/// Return early with an error unless a condition holds (in the manner of `polars_ensure!`).
#[macro_export]
macro_rules! ensure {
    ($cond:expr, $err:expr) => {
        if !($cond) {
            return Err($err);
        }
    };
}

/// Check that `value` is finite and within `[lo, hi]`, naming it in the error.
pub fn ensure_range(name: &str, value: f64, lo: f64, hi: f64) -> CoreResult<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(CoreError::OutOfRange { name: name.to_string(), value, allowed: format!("[{lo}, {hi}]") })
    }
}
