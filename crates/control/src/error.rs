//! The one error type of vesselsim-control.

use vesselsim_core::error::CoreError;

/// Every failure of the control crate's runners and designs. Variants carry the data a caller
/// needs to report or match on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A parameter (or a combination) the block or trial cannot use: which one, and why.
    #[error("{key}: {message}")]
    Parameter {
        /// The parameter, e.g. `switch_deg`, `vessel`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The vessel left its model's domain before the trial ended.
    #[error("vessel: diverged at t = {t} s: {reason}")]
    Diverged {
        /// Time (s).
        t: f64,
        /// Why.
        reason: String,
    },
    /// From the engine.
    #[error(transparent)]
    Core(#[from] CoreError),
}

impl ControlError {
    /// A [`ControlError::Parameter`].
    pub fn param(key: impl Into<String>, message: impl Into<String>) -> Self {
        ControlError::Parameter { key: key.into(), message: message.into() }
    }
}

/// Result alias of the control crate.
pub type ControlResult<T> = Result<T, ControlError>;
