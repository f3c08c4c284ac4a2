//! The `Controller` trait: measurement in, actuator commands out, once per step (sample and hold).

/// What a controller sees of its vessel at the start of a step.
#[derive(Clone, Copy, Debug)]
pub struct Observation<'a> {
    /// Time (s).
    pub t: f64,
    /// Pose η = [x y z φ θ ψ] in {n} (m, rad).
    pub eta: &'a [f64; 6],
    /// Velocity over ground ν = [u v w p q r] in {b} (m/s, rad/s).
    pub nu: &'a [f64; 6],
    /// The model's full state vector (model order, see `VesselInfo::states`).
    pub state: &'a [f64],
    /// The wind loads [X Y Z K M N] in {b} (N, N·m) that the craft's anemometer and wind model
    /// estimate at the step's start, for feed-forward (Fossen 2021 §11.2.1: τ_wind from the
    /// measured relative wind and the craft's wind coefficients; here the wind disturbances'
    /// own model, so the estimate is exact). `Some` only for a controller that asks for it
    /// ([`Controller::uses_wind`]) on a vessel with a wind disturbance.
    pub wind: Option<[f64; 6]>,
}

/// A controller. It is called once per step with the observation at the step's start and writes
/// the commands held over the step into `u` (length = the model's input dimension; it holds the
/// previous commands on entry).
pub trait Controller: Send + Sync {
    /// Registry name, e.g. `heading_pid`.
    fn name(&self) -> &'static str;
    /// Compute commands u from the observation; `dt` is the step (s).
    fn control(&mut self, t: f64, dt: f64, obs: &Observation, u: &mut [f64]);
    /// Named internal values to record (e.g. setpoint, error): the same names in the same
    /// order at every call (a log's schema is fixed at the first snapshot; a value not known
    /// yet is NaN).
    fn recorded(&self, _out: &mut Vec<(String, f64)>) {}
    /// The references the controller steers to now (for derived metrics: heading error,
    /// cross-track error, position error). Default: none.
    fn reference(&self) -> crate::metric::Reference {
        crate::metric::Reference::default()
    }
    /// Whether the controller reads [`Observation::wind`] (the fleet then estimates the wind
    /// loads once per step for it). Default `false`.
    fn uses_wind(&self) -> bool {
        false
    }
    /// A boxed copy.
    fn boxed_clone(&self) -> Box<dyn Controller>;
    /// The controller's fields (gains and evolving state) for pickling a fleet, under a type tag
    /// a [`crate::saved::Restorer`] knows; `None` (the default) if it cannot be saved.
    fn save(&self) -> Option<crate::saved::Saved> {
        None
    }
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}
