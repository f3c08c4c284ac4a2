//! Constant actuator commands.

use vesselsim_core::controller::{Controller, Observation};

/// Holds fixed commands `u` (model input order and units) for the whole run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConstantCommand {
    /// The commands.
    pub u: Vec<f64>,
}

impl Controller for ConstantCommand {
    vesselsim_core::saved_as!(ConstantCommand);

    fn name(&self) -> &'static str {
        "constant"
    }
    fn control(&mut self, _t: f64, _dt: f64, _obs: &Observation, u: &mut [f64]) {
        for (o, v) in u.iter_mut().zip(&self.u) {
            *o = *v;
        }
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
