//! Manoeuvring trials of a registry model: the model by name and parameters ([`TrialModel`]),
//! run by the control crate's runner ([`vesselsim_control::trial`], over the fleet trait) and
//! reported by kind ([`vesselsim_control::trial_request`]). This file only connects the two.

use crate::error::Result;
use crate::params::ParamMap;
use crate::registry::{self, ModelFactory};
use vesselsim_control::manoeuvres::TrialSample;
use vesselsim_core::error::CoreResult;
use vesselsim_core::fleet::{AnyFleet, StepConfig};

pub use vesselsim_control::trial::{
    imo, pullout, run_manoeuvre, spiral, stopping, turning_circle, zigzag, FleetMaker, ImoReport, Manoeuvre, PullOut,
    PullOutRun, SpiralPoint, TrialRun, TrialSpec,
};
pub use vesselsim_control::trial_request::{TrialKind, TrialOutcome, TrialReport, TrialRequest};

/// The model a trial runs on: a registry name and its parameters.
pub struct TrialModel {
    /// Registry name.
    pub vessel: String,
    factory: Box<dyn ModelFactory>,
}

impl TrialModel {
    /// Model `vessel` with `params` (errors name a bad key or value).
    pub fn new(vessel: &str, params: &ParamMap) -> Result<Self> {
        Ok(TrialModel { vessel: vessel.to_string(), factory: registry::model(vessel, params)? })
    }

    /// A fresh one-vessel fleet of the model (a [`FleetMaker`]).
    pub fn fleet(&self, config: StepConfig) -> CoreResult<Box<dyn AnyFleet>> {
        self.factory.fleet(1, config, 0)
    }

    /// The model as a [`FleetMaker`] for the runner's functions.
    pub fn maker(&self) -> impl Fn(StepConfig) -> CoreResult<Box<dyn AnyFleet>> + '_ {
        move |c| self.fleet(c)
    }

    /// Run `req` on the model.
    pub fn run(&self, req: &TrialRequest) -> Result<TrialOutcome> {
        Ok(vesselsim_control::trial_request::run_request(&|c| self.fleet(c), req)?)
    }
}

/// The report as JSON with the run's settings: `vessel`, `kind`, `dt`, `integrator` added to the
/// report's own fields (the keys Python's `vesselsim.trial` returns).
pub fn report_json(vessel: &str, req: &TrialRequest, report: &TrialReport) -> serde_json::Value {
    let mut v = serde_json::to_value(report).unwrap_or_default();
    v["vessel"] = vessel.into();
    v["kind"] = req.kind.name().into();
    v["dt"] = req.base.config.dt.into();
    v["integrator"] = req.base.config.method.to_string().into();
    v
}

/// The samples as CSV text, every column named `<quantity>_<unit>` (`m_s` is m/s, `deg_s` deg/s):
/// t_s, x_m, y_m, psi_deg, u_m_s, v_m_s, r_deg_s, rudder_command_deg, rudder_deg.
pub fn samples_csv(samples: &[TrialSample]) -> String {
    let mut s = String::from("t_s,x_m,y_m,psi_deg,u_m_s,v_m_s,r_deg_s,rudder_command_deg,rudder_deg\n");
    for p in samples {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            p.t,
            p.x,
            p.y,
            p.psi.to_degrees(),
            p.u,
            p.v,
            p.r.to_degrees(),
            p.rudder_command.to_degrees(),
            p.rudder.to_degrees()
        ));
    }
    s
}
