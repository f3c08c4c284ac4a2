//! Controllers side by side: each steers the channels it owns (a heading autopilot the rudder,
//! a depth law the stern plane, a speed law the shaft), in order, once per step.

use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::metric::Reference;

/// A controller made of parts that steer disjoint channels; the commands of the channels no part
/// owns stay as they are.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct ControllerStack {
    name: vesselsim_core::saved::StaticName,
    #[serde(with = "crate::saved::boxed_vec")]
    parts: Vec<Box<dyn Controller>>,
}

impl ControllerStack {
    /// The stack called `name` (its registry name) of `parts`.
    pub fn new(name: &'static str, parts: Vec<Box<dyn Controller>>) -> Self {
        ControllerStack { name: vesselsim_core::saved::StaticName(name), parts }
    }
}

impl Controller for ControllerStack {
    vesselsim_core::saved_as!(ControllerStack);

    fn name(&self) -> &'static str {
        self.name.0
    }

    fn control(&mut self, t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        for p in &mut self.parts {
            p.control(t, dt, obs, u);
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        for p in &self.parts {
            p.recorded(out);
        }
    }

    /// The first reference each part gives (heading, position, ...).
    fn reference(&self) -> Reference {
        let mut r = Reference::default();
        for p in &self.parts {
            let q = p.reference();
            r.heading = r.heading.or(q.heading);
            r.position = r.position.or(q.position);
            r.cross_track = r.cross_track.or(q.cross_track);
        }
        r
    }

    fn uses_wind(&self) -> bool {
        self.parts.iter().any(|p| p.uses_wind())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
