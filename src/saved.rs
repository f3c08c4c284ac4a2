//! A registry fleet saved as bytes and rebuilt from them (Python's pickle and deepcopy): the
//! model by name and parameters, the step settings, and the fleet's data between steps
//! ([`vesselsim_core::saved`]), whose controllers and disturbances the control and environment
//! crates' tables restore.

use crate::error::{Error, Result};
use crate::params::{ParamError, ParamMap};
use serde::{Deserialize, Serialize};
use vesselsim_core::controller::Controller;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::error::CoreResult;
use vesselsim_core::fleet::{AnyFleet, StepConfig};
use vesselsim_core::integrator::Method;
use vesselsim_core::saved::{FleetData, Restorer, Saved};
use vesselsim_core::vessel::VesselInfo;

/// Restores every controller and disturbance kind of the control and environment crates.
pub struct Registry;

impl Restorer for Registry {
    fn controller(&self, s: &Saved) -> CoreResult<Box<dyn Controller>> {
        vesselsim_control::saved::restore_controller(s)
    }
    fn disturbance(&self, s: &Saved) -> CoreResult<Box<dyn Disturbance>> {
        vesselsim_env::saved::restore_disturbance(s)
    }
}

/// What a registry fleet is made of, and its data between steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SavedFleet {
    /// The vesselsim version that saved it (restoring needs the same).
    pub version: String,
    /// Registry name of the model.
    pub vessel: String,
    /// The parameters the fleet was built with.
    pub params: ParamMap,
    /// Step (s).
    pub dt: f64,
    /// Integrator name.
    pub method: String,
    /// Seed of the random streams.
    pub seed: u64,
    /// Dedicated worker threads, if any.
    pub threads: Option<usize>,
    /// The caller's own counters (Python: shared disturbances drawn).
    pub extra: Vec<u64>,
    /// The fleet's data.
    pub data: FleetData,
}

fn damaged(message: impl Into<String>) -> Error {
    Error::Param(ParamError::new("saved", message))
}

impl SavedFleet {
    /// Save `fleet`, built by [`crate::registry::fleet`] from `vessel` and `params`.
    pub fn new(
        vessel: &str,
        params: &ParamMap,
        fleet: &dyn AnyFleet,
        seed: u64,
        threads: Option<usize>,
        extra: Vec<u64>,
    ) -> Result<Self> {
        let config = fleet.config();
        Ok(SavedFleet {
            version: env!("CARGO_PKG_VERSION").to_string(),
            vessel: vessel.to_string(),
            params: params.clone(),
            dt: config.dt,
            method: config.method.to_string(),
            seed,
            threads,
            extra,
            data: fleet.save()?,
        })
    }

    /// The bytes (bincode; exact for every number, NaN included).
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        bincode::serialize(self).map_err(|e| damaged(format!("cannot encode the fleet: {e}")))
    }

    /// From [`SavedFleet::to_bytes`]'s bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let s: SavedFleet = bincode::deserialize(bytes)
            .map_err(|e| damaged(format!("not a saved vesselsim fleet, or a damaged one ({e})")))?;
        let here = env!("CARGO_PKG_VERSION");
        if s.version != here {
            return Err(damaged(format!("saved by vesselsim {}, restored by {here}", s.version)));
        }
        Ok(s)
    }

    /// The fleet rebuilt: the model from the registry, then the saved data put back.
    pub fn rebuild(&self) -> Result<(Box<dyn AnyFleet>, VesselInfo)> {
        let method: Method = self.method.parse().map_err(|m: String| damaged(m))?;
        let config = StepConfig { dt: self.dt, method };
        let (mut fleet, info) = crate::registry::fleet(&self.vessel, &self.params, self.data.n, config, self.seed)?;
        fleet.set_threads(self.threads)?;
        fleet.restore(&self.data, &Registry)?;
        Ok((fleet, info))
    }
}
