//! The error type of the umbrella crate.

use vesselsim_core::error::CoreError;

/// Every failure of scenario handling, runs and the CLI.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario file problem, with the file, line (1-based) and key.
    #[error("{file}:{}: {key}: {message}", line.map(|l| l.to_string()).unwrap_or_else(|| "?".into()))]
    Scenario {
        /// File name (or `<dict>` / `<demo>`).
        file: String,
        /// Line of the key, when known.
        line: Option<usize>,
        /// Dotted key path, e.g. `fleet[0].controller.omega_n`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A parameter problem outside a file (Python, CLI flags).
    #[error("{0}")]
    Param(#[from] crate::params::ParamError),
    /// From the engine.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// From the control crate (trials, designs).
    #[error(transparent)]
    Control(vesselsim_control::ControlError),
}

/// Result alias.
pub type Result<T> = std::result::Result<T, Error>;

impl From<vesselsim_control::ControlError> for Error {
    fn from(e: vesselsim_control::ControlError) -> Self {
        match e {
            vesselsim_control::ControlError::Core(c) => Error::Core(c),
            other => Error::Control(other),
        }
    }
}
