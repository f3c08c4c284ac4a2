//! A user-defined 6-DOF craft ([`RigidBodyCraft`]) whose actuators lag their commands: first
//! order per actuator, T u̇_a + u_a = u, τ = B u_a — the plant of cascaded adaptive control with
//! actuator dynamics (Fossen 1994 §4.5.6).

use crate::error::CoreResult;
use crate::lane_form::NoLanes;
use crate::params::{ParamDecl, ParamKind, ParamSet, ParamShape, POSITIVE};
use crate::vessel::{Loads, Signal, Vessel, VesselInfo};
use crate::vessels::rigid_body::{RigidBodyCraft, RigidBodyInput, RigidBodyParams, RigidBodyState};
use nalgebra::{SVector, Vector6};
use std::sync::LazyLock;

/// State `[u v w p q r x y z phi theta psi u1_a .. u6_a]`: the craft's, then the actuators'
/// outputs (the unit of the commands).
pub type ActuatedState = SVector<f64, 18>;
/// Input: the six actuator commands u (τ = B u_a once the actuators have followed).
pub type ActuatedInput = SVector<f64, 6>;

/// The craft's parameters ([`RigidBodyParams`], every one by its own name) and the actuators'
/// time constants.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatedParams {
    /// The rigid body.
    pub body: RigidBodyParams,
    /// T (s), one per actuator.
    pub actuator_time_constants: Vector6<f64>,
}

impl Default for ActuatedParams {
    fn default() -> Self {
        ActuatedParams { body: RigidBodyParams::default(), actuator_time_constants: Vector6::repeat(0.5) }
    }
}

static DECLS: LazyLock<Vec<ParamDecl>> = LazyLock::new(|| {
    let mut d = RigidBodyParams::decls().to_vec();
    d.push(ParamDecl {
        name: "actuator_time_constants",
        unit: "s",
        range: POSITIVE,
        description: "actuator lags T: T u_a' + u_a = u, one per actuator",
        kind: ParamKind::Real,
        shape: ParamShape::Vector(6),
        optional: false,
    });
    d
});

impl ParamSet for ActuatedParams {
    fn decls() -> &'static [ParamDecl] {
        &DECLS
    }

    fn write_param(&self, k: usize, out: &mut Vec<f64>) {
        let n = RigidBodyParams::decls().len();
        match k {
            _ if k < n => self.body.write_param(k, out),
            _ if k == n => out.extend(self.actuator_time_constants.iter()),
            _ => {}
        }
    }

    fn read_param(&mut self, k: usize, v: &[f64]) {
        let n = RigidBodyParams::decls().len();
        match k {
            _ if k < n => self.body.read_param(k, v),
            _ if k == n => self.actuator_time_constants = Vector6::from_column_slice(v),
            _ => {}
        }
    }
}

/// The craft and its lagging actuators: ν̇, η̇ of [`RigidBodyCraft`] under u_a, and
/// u̇_a = (u − u_a)/T.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatedRigidBody {
    craft: RigidBodyCraft,
    params: ActuatedParams,
    t: [f64; 6],
}

impl Default for ActuatedRigidBody {
    fn default() -> Self {
        ActuatedRigidBody::from_params(&ActuatedParams::default())
            .unwrap_or_else(|e| unreachable!("the default craft is valid: {e}"))
    }
}

impl ActuatedRigidBody {
    /// The rigid body alone.
    pub fn craft(&self) -> &RigidBodyCraft {
        &self.craft
    }
}

/// The first state of the actuators' outputs u_a.
pub const ACTUATOR_STATES: usize = 12;

impl Vessel for ActuatedRigidBody {
    type Lanes = NoLanes;
    type State = ActuatedState;
    type Input = ActuatedInput;
    type Params = ActuatedParams;

    fn from_params(p: &ActuatedParams) -> CoreResult<Self> {
        crate::params::check_all(p)?;
        let craft = RigidBodyCraft::from_params(&p.body)?;
        let t = p.actuator_time_constants;
        Ok(ActuatedRigidBody { craft, params: p.clone(), t: std::array::from_fn(|i| t[i]) })
    }

    fn params(&self) -> &ActuatedParams {
        &self.params
    }

    fn info(&self) -> VesselInfo {
        let body = self.craft.info();
        let mut states = body.states.clone();
        for name in ["u1_a", "u2_a", "u3_a", "u4_a", "u5_a", "u6_a"] {
            states.push(Signal {
                name,
                unit: "-",
                description: "actuator output (follows its command with lag T)",
                limits: None,
            });
        }
        let mut dynamics = self.craft.dynamics();
        dynamics.actuator_lag = Some(crate::dynamics::ActuatorLag {
            time_constants: std::array::from_fn(|i| self.params.actuator_time_constants[i]),
            states: ACTUATOR_STATES,
        });
        VesselInfo::of(
            self,
            "rigid_body_actuated",
            "User-defined 6-DOF craft with first-order actuators: M nu' + C(nu) nu + D(nu) nu + g(eta) = B u_a, T u_a' + u_a = u (Fossen 1994 2.172, 4.5.6)",
            states,
            body.inputs,
        )
        .with_dynamics(dynamics)
    }

    #[inline]
    fn derivative(&self, t: f64, x: &ActuatedState, u: &ActuatedInput, loads: &Loads) -> ActuatedState {
        let body = RigidBodyState::from_column_slice(&x.as_slice()[..12]);
        let ua = RigidBodyInput::from_column_slice(&x.as_slice()[12..]);
        let d = self.craft.derivative(t, &body, &ua, loads);
        let mut out = ActuatedState::zeros();
        out.as_mut_slice()[..12].copy_from_slice(d.as_slice());
        for i in 0..6 {
            out[12 + i] = (u[i] - ua[i]) / self.t[i];
        }
        out
    }

    fn eta(&self, x: &ActuatedState) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    fn nu(&self, x: &ActuatedState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    fn nominal_state(&self) -> ActuatedState {
        ActuatedState::zeros()
    }

    fn check_domain(&self, x: &ActuatedState, _current_ned: &[f64; 3]) -> Result<(), String> {
        crate::vessel::check_pitch(x[10])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The actuators are exact first-order lags and the craft is `rigid_body` under their
    /// outputs: at any state the derivative is the craft's under u_a, plus (u − u_a)/T.
    #[test]
    fn the_derivative_is_the_craft_under_its_lagging_actuators() {
        let mut p = ActuatedParams::default();
        p.actuator_time_constants = Vector6::new(0.2, 0.3, 0.4, 0.5, 0.6, 0.7);
        let m = ActuatedRigidBody::from_params(&p).unwrap();
        let x = ActuatedState::from_fn(|i, _| 0.05 * (i as f64 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.0 });
        let u = ActuatedInput::from_fn(|i, _| 10.0 * i as f64 - 20.0);
        let d = m.derivative(0.0, &x, &u, &Loads::ZERO);
        let body = RigidBodyState::from_column_slice(&x.as_slice()[..12]);
        let ua = RigidBodyInput::from_column_slice(&x.as_slice()[12..]);
        let want = m.craft().derivative(0.0, &body, &ua, &Loads::ZERO);
        assert_eq!(&d.as_slice()[..12], want.as_slice());
        for i in 0..6 {
            assert_eq!(d[12 + i], (u[i] - ua[i]) / p.actuator_time_constants[i]);
        }
        let info = m.info();
        assert_eq!(info.states.len(), 18);
        let lag = info.dynamics.unwrap().actuator_lag.unwrap();
        assert_eq!(lag.states, 12);
        assert_eq!(lag.time_constants, [0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
        // the body's parameters keep their names; a bad lag is refused by name
        assert_eq!(ActuatedParams::index_of("mass"), RigidBodyParams::index_of("mass"));
        let mut bad = ActuatedParams::default();
        let e = bad.set("actuator_time_constants", &[0.0; 6]).unwrap_err();
        assert!(e.to_string().contains("actuator_time_constants"), "{e}");
    }
}
