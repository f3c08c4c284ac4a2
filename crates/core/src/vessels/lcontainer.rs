//! Linearised container ship: sway–yaw–roll at constant forward speed (Son & Nomoto 1982;
//! MSS `Lcontainer.m`; spec `Lcontainer.md`). L = 175 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::{Matrix3, SVector, Vector3};

/// State `[u v r x y psi p phi delta]` (m/s, m/s, rad/s, m, m, rad, rad/s, rad, rad); δ positive
/// turns to starboard.
pub type LcontainerState = SVector<f64, 9>;
/// Input `[delta_c]` (rad), positive to starboard.
pub type LcontainerInput = SVector<f64, 1>;

/// Length (m).
pub const LCONTAINER_LENGTH: f64 = 175.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// The linearised container ship.
///
/// $$(TM'T^{-1})\dot\nu + \tfrac{U}{L}(TN'T^{-1})\nu + \tfrac{U^2}{L^2}(TG'T^{-1})\eta = \tfrac{U^2}{L}Tb'\delta$$
/// with ν = [v r p], η = [y ψ φ], T = diag(1, 1/L, 1/L), U = √(u² + v²) (spec §3–4); the source
/// forms the explicit inverse of TM'T⁻¹. Kinematics ẋ = u cos ψ − v sin ψ cos φ,
/// ẏ = u sin ψ + v cos ψ cos φ, ψ̇ = r cos φ, φ̇ = p; rudder 10° / 5°/s.
///
/// Choice: the forward speed is the state u (u̇ = 0 through the water), where the source holds the
/// parameter U0 and ignores x₁; the two agree when u = U0, which is the nominal state. With a
/// current, hydrodynamics use ν_r and u over ground follows u̇ = r v_c.
#[derive(Clone, Debug, PartialEq)]
pub struct Lcontainer {
    /// Service speed U0 (m/s): the nominal surge speed.
    pub u0: f64,
    minv: Matrix3<f64>,
    n: Matrix3<f64>,
    g: Matrix3<f64>,
    b: Vector3<f64>,
}

impl Default for Lcontainer {
    fn default() -> Self {
        Self::new(7.0)
    }
}

impl Lcontainer {
    /// The model at service speed `u0` (m/s, > 0; the caller validates).
    pub fn new(u0: f64) -> Self {
        let l = LCONTAINER_LENGTH;
        let m = Matrix3::new(0.01497, 0.0003525, -0.0002205, 0.0003525, 0.000875, 0.0, -0.0002205, 0.0, 0.0000210);
        let n = Matrix3::new(0.012035, 0.00522, 0.0, 0.0038436, 0.00243, -0.000213, -0.000314, 0.0000692, 0.0000075);
        let g = Matrix3::new(0.0, 0.0, 0.0000704, 0.0, 0.0, 0.0001468, 0.0, 0.0, 0.0004966);
        let b = Vector3::new(-0.002578, 0.00126, 0.0000855);
        let t = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0 / l, 1.0 / l));
        let tinv = Matrix3::from_diagonal(&Vector3::new(1.0, l, l));
        let mt = t * m * tinv;
        Lcontainer {
            u0,
            minv: mt.try_inverse().expect("M' is positive definite"),
            n: t * n * tinv,
            g: t * g * tinv,
            b: t * b,
        }
    }
}

impl Vessel for Lcontainer {
    type State = LcontainerState;
    type Input = LcontainerInput;

    fn info(&self) -> VesselInfo {
        VesselInfo {
            name: "container_linear",
            description: "Linearised container ship, sway-yaw-roll at constant speed (Son & Nomoto 1982), L = 175 m, rudder 10 deg / 5 deg/s",
            states: vec![
                Signal { name: "u", unit: "m/s", description: "surge speed over ground (constant through the water)", limits: None },
                Signal { name: "v", unit: "m/s", description: "sway speed over ground", limits: None },
                Signal { name: "r", unit: "rad/s", description: "yaw rate", limits: None },
                Signal { name: "x", unit: "m", description: "north position", limits: None },
                Signal { name: "y", unit: "m", description: "east position", limits: None },
                Signal { name: "psi", unit: "rad", description: "yaw angle", limits: None },
                Signal { name: "p", unit: "rad/s", description: "roll rate", limits: None },
                Signal { name: "phi", unit: "rad", description: "roll angle", limits: None },
                Signal { name: "delta", unit: "rad", description: "actual rudder angle, positive to starboard", limits: None },
            ],
            inputs: vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle, positive to starboard (limited to 10 deg, rate 5 deg/s)",
                limits: Some([-10.0 * DEG, 10.0 * DEG]),
            }],
            nominal_state: self.nominal_state().as_slice().to_vec(),
            parameters: vec![Parameter {
                name: "u0",
                value: self.u0,
                unit: "m/s",
                description: "service speed U0 (nominal surge speed)",
                range: [0.1, 15.0],
            }],
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &LcontainerState, u: &LcontainerInput, loads: &Loads) -> LcontainerState {
        let l = LCONTAINER_LENGTH;
        let delta_c = ship_limit(u[0], 10.0 * DEG);
        let delta_dot = ship_limit(delta_c - x[8], 5.0 * DEG);
        let (spsi, cpsi) = x[5].sin_cos();
        let cphi = x[7].cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, &loads.current_ned);
        let [duc, dvc] = surface_current_rate(x[2], [uc, vc]);
        let (ur, vr) = (x[0] - uc, x[1] - vc);
        let big_u = (ur * ur + vr * vr).sqrt();
        let nu = Vector3::new(vr, x[2], x[6]);
        let eta = Vector3::new(x[4], x[5], x[7]);
        let ul = big_u / l;
        let mut rhs = self.b * (big_u * big_u / l * x[8]) - self.n * nu * ul - self.g * eta * (ul * ul);
        if loads.tau != [0.0; 6] {
            // environmental Y, N, K as prime forces Y/(½ρL²U²), N/(½ρL³U²), K/(½ρL³U²) in the rows
            // (U²/L) T of the equation: Y/(½ρL³), N/(½ρL⁵), K/(½ρL⁵), with ρ = 1025 kg/m³ (a
            // choice: the source takes no external forces)
            let q3 = 0.5 * 1025.0 * l * l * l;
            rhs += Vector3::new(loads.tau[1] / q3, loads.tau[5] / (q3 * l * l), loads.tau[3] / (q3 * l * l));
        }
        let nu_dot = self.minv * rhs;
        LcontainerState::from([
            duc,
            nu_dot[0] + dvc,
            nu_dot[1],
            cpsi * x[0] - spsi * cphi * x[1],
            spsi * x[0] + cpsi * cphi * x[1],
            cphi * x[2],
            nu_dot[2],
            x[6],
            delta_dot,
        ])
    }

    #[inline]
    fn eta(&self, x: &LcontainerState) -> [f64; 6] {
        [x[3], x[4], 0.0, x[7], 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &LcontainerState) -> [f64; 6] {
        [x[0], x[1], 0.0, x[6], 0.0, x[2]]
    }

    fn nominal_state(&self) -> LcontainerState {
        let mut x = LcontainerState::zeros();
        x[0] = self.u0;
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 9], ui: f64, u0: f64, e: [f64; 9]) {
        let m = Lcontainer::new(u0);
        let mut xs = LcontainerState::from(x);
        // the source ignores x1 and uses U0: the public model uses u, so set u = U0
        xs[0] = u0;
        let d = m.derivative(0.0, &xs, &LcontainerInput::from([ui]), &Loads::ZERO);
        for i in 0..9 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn spot_values() {
        check([0.0; 9], 0.0, 7.0, [0.0, 0.0, 0.0, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        check(
            [0.0, 0.3, 0.005, 0.0, 0.0, 0.2, 0.01, 0.05, 0.1],
            0.3,
            7.0,
            [
                0.0,
                -0.032492951603000586,
                -0.00046778992823171152,
                6.800939731129473,
                1.6843378405124314,
                0.0049937513019748317,
                -0.0029686298683526242,
                0.01,
                0.074532925199432942,
            ],
        );
        check(
            [1.0, -0.2, -0.003, 10.0, 20.0, -0.5, -0.02, -0.03, -0.05],
            -0.02,
            5.0,
            [
                0.0,
                0.01360558733747314,
                0.00015649232585622942,
                4.2920708467934725,
                -2.572565228892024,
                -0.0029986501012469625,
                0.0012282287918156868,
                -0.02,
                0.030000000000000002,
            ],
        );
    }
}
