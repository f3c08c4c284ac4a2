//! vesselsim: guidance and control simulation of marine craft (Fossen 1994).
//!
//! This umbrella crate re-exports the engine crates, reads scenario files, keeps the registry of
//! models, disturbances and controllers by name, runs scenarios, and holds the `vesselsim` CLI.

pub use vesselsim_control as control;
pub use vesselsim_core as core;
pub use vesselsim_env as env;

pub mod cli;
pub mod error;
pub mod params;
pub mod registry;
pub mod run;
pub mod scenario;

pub use error::{Error, Result};
pub use scenario::Scenario;

/// vesselsim's version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
