//! The one error type of vesselsim-env.

/// Every failure of the environment crate: a parameter a spectrum, filter or disturbance cannot
/// use, with the parameter's name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    /// A parameter (or a combination) out of its domain.
    #[error("{key}: {message}")]
    Parameter {
        /// The parameter, e.g. `hs`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

impl EnvError {
    /// An [`EnvError::Parameter`].
    pub fn param(key: impl Into<String>, message: impl Into<String>) -> Self {
        EnvError::Parameter { key: key.into(), message: message.into() }
    }

    /// The parameter named.
    pub fn key(&self) -> &str {
        match self {
            EnvError::Parameter { key, .. } => key,
        }
    }

    /// What is wrong.
    pub fn message(&self) -> &str {
        match self {
            EnvError::Parameter { message, .. } => message,
        }
    }
}

/// Result alias of the environment crate.
pub type EnvResult<T> = Result<T, EnvError>;
