//! Deep Submergence Rescue Vehicle: linear heave–pitch (vertical-plane) model (Healey 1992;
//! MSS `DSRV.m`; spec `dsrv.md`). L = 5 m, cruise speed 4.11 m/s (8 knots).

use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::SVector;

/// State `[w q x z theta]` (m/s, rad/s, m, m, rad): heave speed over ground, pitch rate, forward
/// position, depth (positive down), pitch.
pub type DsrvState = SVector<f64, 5>;
/// Input `[delta_s]`: stern-plane angle (rad), ±30°; positive gives a downward heave force and a
/// nose-down moment.
pub type DsrvInput = SVector<f64, 1>;

const IY: f64 = 0.001925;
const M: f64 = 0.036391;
const MQDOT: f64 = -0.001573;
const ZQDOT: f64 = -0.000130;
const MWDOT: f64 = -0.000146;
const ZWDOT: f64 = -0.031545;
const MQ: f64 = -0.01131;
const ZQ: f64 = -0.017455;
const MW: f64 = 0.011175;
const ZW: f64 = -0.043938;
const MDELTA: f64 = -0.012797;
const ZDELTA: f64 = 0.027695;
const DELTA_MAX: f64 = std::f64::consts::PI / 6.0;

/// The DSRV at cruise speed U0 through the water.
///
/// $$\begin{bmatrix}m-Z_{\dot w}&-Z_{\dot q}\\-M_{\dot w}&I_y-M_{\dot q}\end{bmatrix}
///   \begin{bmatrix}\dot w\\\dot q\end{bmatrix} =
///   \begin{bmatrix}Z_q q + Z_w w + Z_\delta\delta_s\\ M_q q + M_w w + M_\theta\theta + M_\delta\delta_s\end{bmatrix}$$
/// with M_θ = −0.156276/U², U = √(U0² + w²); the prime coefficients act on the dimensional states
/// as in the source (spec §3). Kinematics ẋ = cos θ U0 + sin θ w, ż = −sin θ U0 + cos θ w, θ̇ = q.
/// With a current, w_r = w − w_c in the hydrodynamics and U0 + u_c in the kinematics, where
/// [u_c, w_c] are the current's body components in the vertical plane, and ẇ gains q u_c.
/// Environmental forces `loads.tau` are not applied (prime coefficients on dimensional states
/// leave no scaling for them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dsrv {
    /// Cruise speed U0 (m/s).
    pub u0: f64,
}

impl Default for Dsrv {
    fn default() -> Self {
        Dsrv { u0: 4.11 }
    }
}

impl Vessel for Dsrv {
    type State = DsrvState;
    type Input = DsrvInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo {
            name: "dsrv",
            description:
                "Deep Submergence Rescue Vehicle, linear heave-pitch model (Healey 1992), L = 5 m, stern plane 30 deg",
            states: vec![
                s("w", "m/s", "heave speed over ground"),
                s("q", "rad/s", "pitch rate"),
                s("x", "m", "forward (north) position"),
                s("z", "m", "depth, positive down"),
                s("theta", "rad", "pitch angle"),
            ],
            inputs: vec![Signal {
                name: "delta_s",
                unit: "rad",
                description: "stern-plane angle (limited to 30 deg); positive: heave down, nose down",
                limits: Some([-DELTA_MAX, DELTA_MAX]),
            }],
            nominal_state: vec![0.0; 5],
            parameters: vec![Parameter {
                name: "u0",
                value: self.u0,
                unit: "m/s",
                description: "cruise speed U0 through the water",
                range: [0.1, 10.0],
            }],
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &DsrvState, u: &DsrvInput, loads: &Loads) -> DsrvState {
        let delta_s = u[0].clamp(-DELTA_MAX, DELTA_MAX);
        let (sth, cth) = x[4].sin_cos();
        let [cn, _, cd] = loads.current_ned;
        let (uc, wc) = (cth * cn - sth * cd, sth * cn + cth * cd);
        let w = x[0] - wc;
        let q = x[1];
        let big_u = (self.u0 * self.u0 + w * w).sqrt();
        let m_theta = -0.156276 / (big_u * big_u);
        let m11 = M - ZWDOT;
        let m12 = -ZQDOT;
        let m21 = -MWDOT;
        let m22 = IY - MQDOT;
        let det = m11 * m22 - m12 * m21;
        let z = ZQ * q + ZW * w + ZDELTA * delta_s;
        let m = MQ * q + MW * w + m_theta * x[4] + MDELTA * delta_s;
        let ug = self.u0 + uc;
        DsrvState::from([
            (m22 * z - m12 * m) / det + q * uc,
            (-m21 * z + m11 * m) / det,
            cth * ug + sth * x[0],
            -sth * ug + cth * x[0],
            q,
        ])
    }

    #[inline]
    fn eta(&self, x: &DsrvState) -> [f64; 6] {
        [x[2], 0.0, x[3], 0.0, x[4], 0.0]
    }

    #[inline]
    fn nu(&self, x: &DsrvState) -> [f64; 6] {
        [self.u0, 0.0, x[0], 0.0, x[1], 0.0]
    }

    fn nominal_state(&self) -> DsrvState {
        DsrvState::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 5], u: f64, e: [f64; 5]) {
        let d = Dsrv::default().derivative(0.0, &DsrvState::from(x), &DsrvInput::from([u]), &Loads::ZERO);
        for i in 0..5 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn spot_values() {
        check([0.0; 5], 0.0, [0.0, 0.0, 4.1100000000000003, 0.0, 0.0]);
        check(
            [0.1, 0.01, 0.0, 10.0, 0.05],
            0.2,
            [0.015392495225055064, -0.57734273545646064, 4.10986148715038, -0.10553935966299133, 0.01],
        );
        check(
            [-0.2, -0.02, 3.0, 5.0, -0.1],
            -0.7,
            [-0.082040105903738864, 1.6085272652424298, 4.1094338026220525, 0.21131450936285856, -0.02],
        );
    }
}
