//! vesselsim-core: kinematics, hydrodynamic building blocks, the `Vessel` trait and the model
//! library, fixed-step integrators, the `Disturbance` and `Controller` traits, `Fleet` (parallel
//! stepping) and recorders. Conventions: SI units, NED earth frame, body frame x forward, y
//! starboard, z down; equations cite Fossen (1994) unless said otherwise.

// spot values and source coefficients are written with every digit Octave printed
#![allow(clippy::excessive_precision)]
// tests index spot-value tables by (i, j) like the spec does
#![cfg_attr(test, allow(clippy::needless_range_loop, clippy::field_reassign_with_default))]

pub mod added_mass;
pub mod angle;
pub mod controller;
pub mod crossflow;
pub mod current;
pub mod damping;
pub mod disturbance;
pub mod dynamics;
pub mod error;
pub mod fleet;
pub mod flow_load;
pub mod integrator;
pub mod kinematics;
pub mod lane_form;
pub mod lanes;
pub mod lift_drag;
pub mod metric;
pub mod nomoto;
pub mod params;
pub mod recorder;
pub mod restoring;
pub mod rigid_body;
pub mod rng;
pub mod saved;
pub mod test_models;
pub mod test_support;
pub mod threads;
pub mod vessel;
pub mod vessels;

pub use nalgebra;
pub use rand_core;

/// The names most users need.
pub mod prelude {
    pub use crate::controller::{Controller, Observation};
    pub use crate::disturbance::Disturbance;
    pub use crate::error::{CoreError, CoreResult};
    pub use crate::fleet::{AnyFleet, Fleet, RunReport, StepConfig, VesselStatus};
    pub use crate::integrator::Method;
    pub use crate::recorder::{McapRecorder, RecordMeta, Recorder, Snapshot};
    pub use crate::vessel::{Loads, StateVector, Vessel, VesselInfo};
    pub use crate::vessels::Mariner;
}
