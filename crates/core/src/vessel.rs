//! The `Vessel` trait: continuous-time dynamics ẋ = f(t, x, u, loads) of one craft, and what a
//! model tells about itself (state and input names, units, limits, parameters).

use crate::error::CoreResult;
use crate::lane_form::LaneForm;
use crate::lanes::{Real, RealVec, RealVector};
use crate::params::{param_table, ParamEntry, ParamSet};
use nalgebra::SVector;
use std::fmt::Debug;
use std::ops::{Add, Mul};

/// A fixed-size vector of f64 (`nalgebra::SVector<f64, N>`), so integrators monomorphise and inline.
pub trait StateVector:
    Copy + Send + Sync + Debug + PartialEq + Add<Output = Self> + Mul<f64, Output = Self> + 'static
{
    /// Number of elements.
    const DIM: usize;
    /// The same vector over [`Real`] elements `R`: one vessel (`f64`) or W vessels in lanes, as
    /// the model's lane form ([`crate::lane_form::LaneForm`]) computes with it.
    type Of<R: Real>: RealVector<R>;
    /// The zero vector.
    fn zeros() -> Self;
    /// The elements, in order.
    fn as_slice(&self) -> &[f64];
    /// The elements, mutable.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// Copy from a slice of exactly `DIM` elements (caller checks the length).
    fn from_slice(s: &[f64]) -> Self {
        let mut x = Self::zeros();
        x.as_mut_slice().copy_from_slice(s);
        x
    }
    /// The elements as the model's `f64` form.
    #[inline(always)]
    fn to_real(&self) -> Self::Of<f64> {
        let mut v = Self::Of::<f64>::filled(0.0);
        v.as_mut_slice().copy_from_slice(self.as_slice());
        v
    }
    /// From the model's `f64` form.
    #[inline(always)]
    fn from_real(v: &Self::Of<f64>) -> Self {
        let mut x = Self::zeros();
        x.as_mut_slice().copy_from_slice(v.as_slice());
        x
    }
    /// True if every element is finite. Branch-free: v·0 is 0 for finite v and NaN for ±∞ or
    /// NaN, so the sum is 0 exactly when every element is finite.
    #[inline(always)]
    fn all_finite(&self) -> bool {
        self.as_slice().iter().fold(0.0, |acc, v| acc + v * 0.0) == 0.0
    }
}

impl<const N: usize> StateVector for SVector<f64, N> {
    const DIM: usize = N;
    type Of<R: Real> = RealVec<R, N>;
    #[inline]
    fn zeros() -> Self {
        SVector::<f64, N>::zeros()
    }
    #[inline]
    fn as_slice(&self) -> &[f64] {
        nalgebra::Matrix::as_slice(self)
    }
    #[inline]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        nalgebra::Matrix::as_mut_slice(self)
    }
}

/// Environmental loads on one vessel at one instant, summed over its disturbances
/// (principle of superposition).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Generalised environmental force τ_env = [X Y Z K M N] in body axes {b} (N, N·m).
    pub tau: [f64; 6],
    /// Ocean-current velocity in NED {n} (m/s), [north east down]; models use ν_r = ν − ν_c with
    /// ν_c = [Rᵀ vⁿ_c; 0] for their hydrodynamics (Fossen 1994 eq. 3.11).
    pub current_ned: [f64; 3],
}

impl Loads {
    /// No loads and no current.
    pub const ZERO: Loads = Loads { tau: [0.0; 6], current_ned: [0.0; 3] };
}

/// Name and unit of one state or input element.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Signal {
    /// Identifier, e.g. `u`, `delta`, `delta_c`.
    pub name: &'static str,
    /// SI unit, e.g. `m/s`, `rad`.
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Allowed range [min, max] where the model limits it (inputs: the actuator limit).
    pub limits: Option<[f64; 2]>,
}

/// The twelve states `[u v w p q r x y z phi theta psi]` of a 6-DOF craft with Euler angles
/// (ν over ground in {b}, then η in NED), with `z_description` for the down position.
pub fn signals_6dof(z_description: &'static str) -> Vec<Signal> {
    let s = |name, unit, description| Signal { name, unit, description, limits: None };
    vec![
        s("u", "m/s", "surge speed over ground"),
        s("v", "m/s", "sway speed over ground"),
        s("w", "m/s", "heave speed over ground"),
        s("p", "rad/s", "roll rate"),
        s("q", "rad/s", "pitch rate"),
        s("r", "rad/s", "yaw rate"),
        s("x", "m", "north position"),
        s("y", "m", "east position"),
        s("z", "m", z_description),
        s("phi", "rad", "roll angle"),
        s("theta", "rad", "pitch angle"),
        s("psi", "rad", "yaw angle"),
    ]
}

/// η = `[x y z φ θ ψ]` (NED position, Euler angles) of a state whose first twelve elements are
/// `[ν η]` in Fossen's 6-DOF order (see [`signals_6dof`]).
#[inline(always)]
pub fn eta_6dof(x: &[f64]) -> [f64; 6] {
    [x[6], x[7], x[8], x[9], x[10], x[11]]
}

/// ν = `[u v w p q r]` (body velocities in {b}) of a state whose first twelve elements are `[ν η]`.
#[inline(always)]
pub fn nu_6dof(x: &[f64]) -> [f64; 6] {
    [x[0], x[1], x[2], x[3], x[4], x[5]]
}

/// |cos θ| below which the Euler-angle kinematics J(η) (Fossen 1994 eq. 2.28, tan θ and 1/cos θ)
/// is treated as singular.
pub const PITCH_SINGULARITY_COS: f64 = 1e-6;

/// The domain of the Euler-angle kinematics: `Err` naming θ when |cos θ| ≤ [`PITCH_SINGULARITY_COS`].
pub fn check_pitch(theta: f64) -> Result<(), String> {
    if theta.cos().abs() <= PITCH_SINGULARITY_COS {
        return Err(format!(
            "Euler-angle singularity: pitch theta = {theta} rad, |cos theta| <= {PITCH_SINGULARITY_COS}"
        ));
    }
    Ok(())
}

/// An actuator's typed role: which input commands it and which state (if any) is its actual
/// position or speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Actuator {
    /// Index of the command among the inputs.
    pub command: usize,
    /// Index of the actual value among the states, if the model has actuator dynamics.
    pub state: Option<usize>,
}

/// The air cushion of a surface effect ship: which input is its vent valve and which state its
/// pressure (the typed roles a ride controller needs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Cushion {
    /// Index of the vent command (area change, m², positive opens) among the inputs.
    pub vent: usize,
    /// Index of the cushion pressure state μ_u (p_c = p_0 (1 + μ_u)) among the states.
    pub pressure: usize,
    /// Mean cushion excess pressure p_0 (Pa).
    pub p_0: f64,
}

/// Everything a model says about itself (for `vesselsim list`, `describe`, recorders, and the
/// tools that need typed roles: trials, linearisation, autopilots, gym environments).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VesselInfo {
    /// Registry name, e.g. `mariner`.
    pub name: &'static str,
    /// One line on the craft and its source.
    pub description: &'static str,
    /// State elements in order.
    pub states: Vec<Signal>,
    /// Input (actuator command) elements in order.
    pub inputs: Vec<Signal>,
    /// Nominal initial state (same order as `states`).
    pub nominal_state: Vec<f64>,
    /// Nominal commands (same order as `inputs`): what a new fleet holds, e.g. the tanker's
    /// 80 rpm shaft command, so an autopilot that only steers keeps the ship at speed.
    pub nominal_input: Vec<f64>,
    /// The rudder (command in rad, positive turning to starboard), if the model has one.
    pub rudder: Option<Actuator>,
    /// The propeller shaft (command in the unit its name says), if the model has one.
    pub shaft: Option<Actuator>,
    /// The stern (dive) plane of a submerged craft (command in rad), if the model has one: its
    /// sign is the model's, and depth laws take it from their design, never from its name.
    pub stern_plane: Option<Actuator>,
    /// The air cushion (vent and pressure), if the model has one.
    pub cushion: Option<Cushion>,
    /// The 6-DOF terms and actuators model-based controllers design on (`pid6`, `joystick`),
    /// if the model states them.
    pub dynamics: Option<crate::dynamics::Dynamics6>,
    /// Length between perpendiculars L (m), for the IMO criteria and non-dimensional figures.
    pub length: Option<f64>,
    /// Beam B (m), where the model states it (the hull a log draws).
    pub beam: Option<f64>,
    /// Nominal (service) speed (m/s).
    pub nominal_speed: Option<f64>,
    /// First-order Nomoto constants [K (1/s), T (s)] of r/δ for a model that is a Nomoto-type
    /// steering model itself (a hydrodynamic model's come from its linearisation instead).
    pub nomoto: Option<[f64; 2]>,
    /// The thrusters the inputs command and the horizontal model a station-keeping design takes,
    /// if the model has them (the `osv`).
    pub thrusters: Option<Thrusters>,
    /// Every parameter with its declaration and current value.
    pub parameters: Vec<ParamEntry>,
}

/// A thruster commanded by the model's inputs (Fossen 2021 §11.2.1): thrust T = k |n| n (N)
/// along (cos α, sin α) in {b}, acting at (l_x, l_y) from the body origin.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Thruster {
    /// Input index of the propeller speed n (rpm).
    pub speed: usize,
    /// Input index of the azimuth angle α (rad), for an azimuth thruster; `None`: fixed.
    pub azimuth: Option<usize>,
    /// A fixed thruster's direction α (rad: 0 forward, π/2 to starboard, a tunnel thruster).
    pub direction: f64,
    /// (l_x, l_y) (m).
    pub position: [f64; 2],
    /// Thrust coefficient k (N/rpm²).
    pub k: f64,
    /// Rated speed n_max (rpm): the thrust k n_max² is the thruster's maximum.
    pub n_max: f64,
}

/// A craft's thrusters with its horizontal (surge, sway, yaw) inertia M and linear damping D
/// about the body origin at rest: what a DP controller designs its gains and observer on.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Thrusters {
    /// The thrusters.
    pub units: Vec<Thruster>,
    /// M in surge, sway, yaw (kg, kg m, kg m²), rows.
    pub mass: [[f64; 3]; 3],
    /// D in surge, sway, yaw (N s/m, N s, N m s), rows.
    pub damping: [[f64; 3]; 3],
}

impl VesselInfo {
    /// A description of `model` with no actuator roles, length or nominal speed: states,
    /// inputs and the nominal state and commands from the model, parameters from its table.
    pub fn of<V: Vessel>(
        model: &V,
        name: &'static str,
        description: &'static str,
        states: Vec<Signal>,
        inputs: Vec<Signal>,
    ) -> Self {
        VesselInfo {
            name,
            description,
            states,
            inputs,
            nominal_state: model.nominal_state().as_slice().to_vec(),
            nominal_input: model.nominal_input().as_slice().to_vec(),
            rudder: None,
            shaft: None,
            stern_plane: None,
            cushion: None,
            thrusters: None,
            dynamics: None,
            length: None,
            beam: None,
            nominal_speed: None,
            nomoto: None,
            parameters: param_table(model.params()),
        }
    }

    /// With the rudder commanded by input `command`, its angle in state `state`.
    pub fn with_rudder(mut self, command: usize, state: Option<usize>) -> Self {
        self.rudder = Some(Actuator { command, state });
        self
    }

    /// With the shaft commanded by input `command`, its speed in state `state`.
    pub fn with_shaft(mut self, command: usize, state: Option<usize>) -> Self {
        self.shaft = Some(Actuator { command, state });
        self
    }

    /// With the stern plane commanded by input `command`, its angle in state `state`.
    pub fn with_stern_plane(mut self, command: usize, state: Option<usize>) -> Self {
        self.stern_plane = Some(Actuator { command, state });
        self
    }

    /// With an air cushion vented by input `vent`, its pressure in state `pressure` (mean p_0, Pa).
    pub fn with_cushion(mut self, vent: usize, pressure: usize, p_0: f64) -> Self {
        self.cushion = Some(Cushion { vent, pressure, p_0 });
        self
    }

    /// With the 6-DOF terms and actuators a model-based controller designs on.
    pub fn with_dynamics(mut self, dynamics: crate::dynamics::Dynamics6) -> Self {
        self.dynamics = Some(dynamics);
        self
    }

    /// With thrusters and the horizontal model a DP design takes.
    pub fn with_thrusters(mut self, thrusters: Thrusters) -> Self {
        self.thrusters = Some(thrusters);
        self
    }

    /// With first-order Nomoto constants K (1/s), T (s).
    pub fn with_nomoto(mut self, k: f64, t: f64) -> Self {
        self.nomoto = Some([k, t]);
        self
    }

    /// With beam B (m).
    pub fn with_beam(mut self, beam: f64) -> Self {
        self.beam = Some(beam);
        self
    }

    /// With length L (m) and nominal speed (m/s).
    pub fn with_ship(mut self, length: Option<f64>, nominal_speed: Option<f64>) -> Self {
        self.length = length;
        self.nominal_speed = nominal_speed;
        self
    }
}

/// Continuous-time dynamics of one craft: ẋ = f(t, x, u, loads).
///
/// The model is immutable (parameters only); the state lives outside it, so one model serves many
/// states, threads and finite differences. Every model exposes pose η and velocity ν as full
/// 6-vectors (unused DOFs zero).
pub trait Vessel: Clone + Send + Sync + 'static {
    /// State vector, e.g. `SVector<f64, 7>`.
    type State: StateVector;
    /// Actuator command vector.
    type Input: StateVector;
    /// The parameter struct: every coefficient, mass, dimension, limit and time constant.
    type Params: ParamSet;
    /// The model's equations over [`Real`], which fleets step W vessels at a time in SIMD lanes
    /// (the model itself, for a model that has them), or [`crate::lane_form::NoLanes`].
    type Lanes: LaneForm<Self>;

    /// The model with parameters `p`: checks what the per-parameter ranges cannot (a singular
    /// mass matrix, say) and precomputes everything that does not depend on the state.
    fn from_params(p: &Self::Params) -> CoreResult<Self>;

    /// The parameters the model was built from.
    fn params(&self) -> &Self::Params;

    /// Names, units, limits and parameters.
    fn info(&self) -> VesselInfo;

    /// ẋ = f(t, x, u, loads). Saturations and rate limits of actuators act inside f.
    fn derivative(&self, t: f64, x: &Self::State, u: &Self::Input, loads: &Loads) -> Self::State;

    /// Pose η = [x y z φ θ ψ] in {n} (m, rad).
    fn eta(&self, x: &Self::State) -> [f64; 6];

    /// Body velocity ν = [u v w p q r] in {b} (m/s, rad/s), over ground (not relative to water).
    fn nu(&self, x: &Self::State) -> [f64; 6];

    /// Nominal initial state.
    fn nominal_state(&self) -> Self::State;

    /// Nominal commands that hold the nominal state's actuators (default: zeros).
    fn nominal_input(&self) -> Self::Input {
        Self::Input::zeros()
    }

    /// `Err(reason)` if the state has left the model's domain (beyond non-finiteness, which the
    /// stepper checks itself); the vessel is then marked diverged. `current_ned` is the ocean
    /// current (m/s, NED) acting on the vessel, so a model whose hydrodynamics divide by the
    /// speed through the water checks that speed, not the speed over ground.
    fn check_domain(&self, _x: &Self::State, _current_ned: &[f64; 3]) -> Result<(), String> {
        Ok(())
    }

    /// Projection after each step (e.g. quaternion renormalisation). Default: none.
    #[inline]
    fn normalize(&self, _x: &mut Self::State) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vessels::{Remus100, Semisub};

    #[test]
    fn six_dof_state_splits_into_nu_then_eta() {
        let x: Vec<f64> = (0..17).map(f64::from).collect();
        assert_eq!(nu_6dof(&x), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(eta_6dof(&x), [6.0, 7.0, 8.0, 9.0, 10.0, 11.0]);
    }

    #[test]
    fn pitch_domain_excludes_only_the_euler_singularity() {
        assert!(check_pitch(0.0).is_ok());
        assert!(check_pitch(1.57).is_ok());
        assert!(check_pitch(-(std::f64::consts::FRAC_PI_2 - 1e-4)).is_ok());
        let e = check_pitch(std::f64::consts::FRAC_PI_2).unwrap_err();
        assert!(e.contains("singularity") && e.contains("1.5707963"), "{e}");
        assert!(check_pitch(-std::f64::consts::FRAC_PI_2).is_err());
        assert!(check_pitch(3.0 * std::f64::consts::FRAC_PI_2).is_err());
    }

    #[test]
    fn euler_models_report_the_pitch_singularity() {
        let semisub = Semisub::default();
        let mut x = semisub.nominal_state();
        x[10] = std::f64::consts::FRAC_PI_2;
        assert!(semisub.check_domain(&x, &[0.0; 3]).unwrap_err().contains("singularity"));
        let remus = Remus100::default();
        let mut x = remus.nominal_state();
        x[10] = std::f64::consts::FRAC_PI_2;
        assert!(remus.check_domain(&x, &[0.0; 3]).unwrap_err().contains("use remus100_quat"));
    }
}
