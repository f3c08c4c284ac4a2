//! vesselsim: guidance and control simulation of marine craft (Fossen 1994).
//!
//! This umbrella crate re-exports the engine crates, reads scenario files, keeps the registry of
//! models (generated from each model's parameter table), disturbances and controllers by name,
//! runs scenarios, connects registry models to the control crate's manoeuvring trials
//! ([`trial::TrialModel`]), and holds the `vesselsim` CLI. Dependencies point one way:
//! core ← env, core ← control, (core, env, control) ← this crate ← py.
//!
//! ```
//! use vesselsim::core::prelude::*;
//! use vesselsim::core::vessels::MarinerInput;
//!
//! // 1000 Mariners with a 10 deg starboard rudder, RK4 at dt = 0.1 s, for 60 s
//! let mut fleet = Fleet::new(Mariner::default(), 1000, StepConfig { dt: 0.1, method: Method::Rk4 }, 0)?;
//! for i in 0..fleet.len() {
//!     fleet.set_input(i, MarinerInput::from([10f64.to_radians()]))?;
//! }
//! fleet.step(600);
//! assert!(fleet.state(0)?[5] > 0.0); // positive rudder turns to starboard
//! # Ok::<(), CoreError>(())
//! ```
//!
//! Scenario files are run with [`run::run_scenario`]; see [`scenario`] for the format.

pub use vesselsim_control as control;
pub use vesselsim_core as core;
pub use vesselsim_env as env;

pub mod campaign;
pub mod cli;
pub mod error;
pub mod params;
pub mod registry;
pub mod run;
pub mod saved;
pub mod scenario;
pub mod seas;
pub mod trial;

pub use error::{Error, Result};
pub use scenario::Scenario;

/// vesselsim's version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
