//! The `Disturbance` trait: an environmental load on one vessel (waves, wind, current).

use crate::flow_load::FlowLoad;
use crate::vessel::Loads;
use rand_core::RngCore;

/// An environmental disturbance acting on one vessel. Loads of several disturbances add up
/// (principle of superposition).
///
/// `advance` is called once per step, before integration, to move the disturbance's own (e.g.
/// stochastic) state from t to t + dt with the vessel's RNG stream; `add_loads` is called at each
/// integrator stage and must be a pure function of its arguments and the disturbance's state.
pub trait Disturbance: Send + Sync {
    /// Registry name, e.g. `current`.
    fn name(&self) -> &'static str;
    /// Advance the disturbance's own state over [t, t + dt].
    fn advance(&mut self, _t: f64, _dt: f64, _rng: &mut dyn RngCore) {}
    /// Called once per step, after [`Disturbance::advance`], with the vessel's pose `eta` (in
    /// {n}) and velocity `nu` (in {b}) at the step's start t: a disturbance whose loads depend on
    /// the pose may prepare data for this step's stages here (the waves keep their hull phasors
    /// at a nearby heading, so a stage rotates them instead of evaluating them afresh). What it
    /// prepares may change [`Disturbance::add_loads`] only at round-off, never beyond it.
    fn begin_step(&mut self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6]) {}
    /// Whether [`Disturbance::begin_step`] does anything (the fleet then works out the pose at
    /// the step's start for it). Default `false`.
    fn uses_begin_step(&self) -> bool {
        false
    }
    /// Add this disturbance's loads at time t for pose `eta` (in {n}) and velocity `nu` (in {b}).
    fn add_loads(&self, t: f64, eta: &[f64; 6], nu: &[f64; 6], loads: &mut Loads);
    /// Whether [`Disturbance::add_loads`] changes within a step (with the stage's time, pose or
    /// velocity). `false` promises the same loads at every integrator stage of a step — a
    /// current held by its random process, for example — and the fleet then evaluates them once
    /// per step, after [`Disturbance::advance`], instead of at every stage. Default `true`.
    fn loads_vary_within_step(&self) -> bool {
        true
    }
    /// This step's loads as a [`FlowLoad`] — data held over the step, the loads a function of
    /// the stage's heading and velocity only — if they are one (a wind on tabulated
    /// coefficients). `Some` promises that [`Disturbance::add_loads`] adds
    /// [`FlowLoad::loads`]`(ψ, u, v)` at every stage, so the fleet may evaluate it itself, in
    /// SIMD lanes. Asked after [`Disturbance::advance`]. Default: `None`.
    fn flow_load(&self) -> Option<FlowLoad<'_>> {
        None
    }
    /// Add this disturbance's contribution to the *measured* pose seen by controllers, e.g.
    /// wave-frequency motion y = y_L + y_H (Fossen 1994 eq. 3.68). Default: none.
    fn add_measurement_offset(&self, _t: f64, _eta_offset: &mut [f64; 6]) {}
    /// The wind loads [X Y Z K M N] in {b} (N, N·m) a wind sensor on the craft and its wind
    /// model estimate at time t for pose `eta` and velocity `nu` (a controller's feed-forward,
    /// [`crate::controller::Observation::wind`]); `None` for a disturbance that is not wind.
    fn wind_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6]) -> Option<[f64; 6]> {
        None
    }

    /// Draw this disturbance's random realisation (e.g. a sea's wave components) now, from
    /// `rng`, so that every clone made afterwards shares it: one sea for a whole group, as in a
    /// real seaway (a scenario's `shared = true`). Returns false, drawing nothing, for a
    /// disturbance with no realisation to share.
    fn realise_shared(&mut self, _rng: &mut dyn RngCore) -> bool {
        false
    }

    /// Named scalar values to record next to the vessel's state (e.g. current speed): the same
    /// names in the same order at every call (a log's schema is fixed at the first snapshot).
    fn recorded(&self, _t: f64, _eta: &[f64; 6], _out: &mut Vec<(String, f64)>) {}
    /// A boxed copy (fleets clone per-vessel disturbances from a template).
    fn boxed_clone(&self) -> Box<dyn Disturbance>;
    /// The disturbance's fields (settings, realisation and evolving state) for pickling a
    /// fleet, under a type tag a [`crate::saved::Restorer`] knows; `None` (the default) if it
    /// cannot be saved.
    fn save(&self) -> Option<crate::saved::Saved> {
        None
    }
}

impl Clone for Box<dyn Disturbance> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}
