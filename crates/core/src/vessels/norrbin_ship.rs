//! Speed-scheduled nonlinear (Norrbin) first-order Nomoto steering models of Van Amerongen (1982):
//! the frigate and the Zeefakkel (MSS `frigate.m`, `zeefakkel.m`; specs `frigate.md`,
//! `zeefakkel.md`).

use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::SVector;

/// State `[psi r delta x y]` (rad, rad/s, rad, m, m): the source's implied state [ψ r δ], plus the
/// position from ẋ = U cos ψ, ẏ = U sin ψ so the craft can be tracked and logged.
pub type NorrbinState = SVector<f64, 5>;
/// Input `[delta_c]` (rad), positive to starboard.
pub type NorrbinInput = SVector<f64, 1>;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// One craft's data: the (U, K, T, n3) table and the speed range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NorrbinCraft {
    /// Registry name.
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Rows (U m/s, K 1/s, T s, n3 s²/rad²), U increasing.
    pub table: &'static [[f64; 4]],
    /// Allowed speed range [U_min, U_max] (m/s).
    pub speed_range: [f64; 2],
    /// Default speed (m/s).
    pub default_speed: f64,
}

/// The frigate (100 m, Van Amerongen 1982): U ∈ [5, 12] m/s, n3 speed dependent.
pub const FRIGATE: NorrbinCraft = NorrbinCraft {
    name: "frigate",
    description: "Frigate, 100 m, nonlinear Nomoto (Norrbin) steering model with speed-scheduled K, T, n3 (Van Amerongen 1982), 5-12 m/s",
    table: &[[6.0, 0.08, 20.0, 0.4], [9.0, 0.18, 27.0, 0.6], [12.0, 0.23, 21.0, 0.3]],
    speed_range: [5.0, 12.0],
    default_speed: 8.5,
};

/// The Zeefakkel (45 m recreational craft, Van Amerongen 1982): U ∈ [1, 7] m/s, n3 = 0.4.
pub const ZEEFAKKEL: NorrbinCraft = NorrbinCraft {
    name: "zeefakkel",
    description: "Zeefakkel, 45 m recreational craft, nonlinear Nomoto (Norrbin) steering model with speed-scheduled K, T (Van Amerongen 1982), 1-7 m/s",
    table: &[
        [2.0, 0.15, 33.0, 0.4],
        [2.6, 0.19, 33.0, 0.4],
        [3.6, 0.29, 33.0, 0.4],
        [4.0, 0.37, 33.0, 0.4],
        [5.0, 0.50, 31.0, 0.4],
        [6.2, 0.83, 43.0, 0.4],
    ],
    speed_range: [1.0, 7.0],
    default_speed: 4.0,
};

/// Piecewise-linear interpolation of column `col` at `u`, extending the end segments.
fn interp(table: &[[f64; 4]], col: usize, u: f64) -> f64 {
    let k = table.windows(2).position(|w| u <= w[1][0]).unwrap_or(table.len() - 2);
    let (a, b) = (table[k], table[k + 1]);
    a[col] + (b[col] - a[col]) / (b[0] - a[0]) * (u - a[0])
}

/// A Norrbin steering model at constant speed U (a model parameter):
///
/// $$\dot\psi = r,\qquad T\dot r + n_3 r^3 + n_1 r = K\delta,\quad n_1 = 1$$
/// with K(U), T(U), n3(U) interpolated from the craft's table (linear extrapolation), rudder
/// command clipped to ±30°, δ̇ = (δ_c − δ)/1 s clipped to ±10°/s. Positive δ turns to starboard.
/// The source's yaw disturbance d_r (in units of K δ) is not an input here; environmental forces
/// `loads.tau` are not applied (the model has no inertia to scale a moment by). A current drifts
/// the position: ẋ = U cos ψ + v_c,north, ẏ = U sin ψ + v_c,east.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NorrbinShip {
    craft: NorrbinCraft,
    speed: f64,
    k: f64,
    t: f64,
    n3: f64,
}

impl NorrbinShip {
    /// The craft at speed `speed` m/s; errors outside its speed range (as the source does).
    pub fn new(craft: NorrbinCraft, speed: f64) -> Result<Self, String> {
        let [lo, hi] = craft.speed_range;
        if !(speed >= lo && speed <= hi) {
            return Err(format!("speed U = {speed} m/s outside the {} model's range [{lo}, {hi}] m/s", craft.name));
        }
        let (k, t, n3) = (interp(craft.table, 1, speed), interp(craft.table, 2, speed), interp(craft.table, 3, speed));
        Ok(NorrbinShip { craft, speed, k, t, n3 })
    }

    /// The frigate at `speed`.
    pub fn frigate(speed: f64) -> Result<Self, String> {
        Self::new(FRIGATE, speed)
    }

    /// The Zeefakkel at `speed`.
    pub fn zeefakkel(speed: f64) -> Result<Self, String> {
        Self::new(ZEEFAKKEL, speed)
    }

    /// (K, T, n3) at the model's speed.
    pub fn coefficients(&self) -> (f64, f64, f64) {
        (self.k, self.t, self.n3)
    }

    /// The source function: (ψ̇, ṙ, δ̇) from r, δ, δ_c and the yaw disturbance d_r.
    pub fn native_derivative(&self, r: f64, delta: f64, delta_c: f64, d_r: f64) -> [f64; 3] {
        let dc = delta_c.clamp(-30.0 * DEG, 30.0 * DEG);
        let delta_dot = ((dc - delta) / 1.0).clamp(-10.0 * DEG, 10.0 * DEG);
        [r, (1.0 / self.t) * (self.k * delta + d_r - self.n3 * r * r * r - r), delta_dot]
    }
}

impl Vessel for NorrbinShip {
    type State = NorrbinState;
    type Input = NorrbinInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo {
            name: self.craft.name,
            description: self.craft.description,
            states: vec![
                s("psi", "rad", "yaw angle"),
                s("r", "rad/s", "yaw rate"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            inputs: vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle, positive to starboard (limited to 30 deg, rate 10 deg/s)",
                limits: Some([-30.0 * DEG, 30.0 * DEG]),
            }],
            nominal_state: vec![0.0; 5],
            parameters: vec![Parameter {
                name: "speed",
                value: self.speed,
                unit: "m/s",
                description: "constant forward speed U (schedules K, T, n3)",
                range: self.craft.speed_range,
            }],
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &NorrbinState, u: &NorrbinInput, loads: &Loads) -> NorrbinState {
        let [psi_dot, r_dot, delta_dot] = self.native_derivative(x[1], x[2], u[0], 0.0);
        let (s, c) = x[0].sin_cos();
        NorrbinState::from([
            psi_dot,
            r_dot,
            delta_dot,
            self.speed * c + loads.current_ned[0],
            self.speed * s + loads.current_ned[1],
        ])
    }

    #[inline]
    fn eta(&self, x: &NorrbinState) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[0]]
    }

    #[inline]
    fn nu(&self, x: &NorrbinState) -> [f64; 6] {
        [self.speed, 0.0, 0.0, 0.0, 0.0, x[1]]
    }

    fn nominal_state(&self) -> NorrbinState {
        NorrbinState::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        ((a - b) / b).abs() < 1e-12
    }

    #[test]
    fn frigate_spot_values() {
        let d = NorrbinShip::frigate(8.0).unwrap().native_derivative(0.01, 0.05, 0.3, 0.0);
        assert!(close(d[0], 0.01) && close(d[1], -0.00010812972972972971) && close(d[2], 0.17453292519943295), "{d:?}");
        let d = NorrbinShip::frigate(5.5).unwrap().native_derivative(-0.02, -0.1, -0.6, 0.001);
        assert!(
            close(d[0], -0.02) && close(d[1], 0.00077891681415929212) && close(d[2], -0.17453292519943295),
            "{d:?}"
        );
        let d = NorrbinShip::frigate(11.0).unwrap().native_derivative(0.005, 0.02, 0.1, 0.0);
        assert!(
            close(d[0], 0.005) && close(d[1], -3.1886231884057955e-05) && close(d[2], 0.080000000000000002),
            "{d:?}"
        );
    }

    #[test]
    fn zeefakkel_spot_values() {
        let d = NorrbinShip::zeefakkel(4.5).unwrap().native_derivative(0.01, 0.05, 0.3, 0.0);
        assert!(close(d[1], 0.000367175) && close(d[2], 0.17453292519943295), "{d:?}");
        let z = NorrbinShip::zeefakkel(1.5).unwrap();
        assert!(close(z.coefficients().0, 0.11666666666666667));
        let d = z.native_derivative(-0.02, -0.1, -0.6, 0.001);
        assert!(close(d[1], 0.00028292525252525251) && close(d[2], -0.17453292519943295), "{d:?}");
        let d = NorrbinShip::zeefakkel(6.5).unwrap().native_derivative(0.03, 0.2, 0.25, 0.0);
        assert!(close(d[0], 0.03) && close(d[1], 0.0033149826086956518) && close(d[2], 0.049999999999999989), "{d:?}");
    }

    #[test]
    fn speed_outside_the_range_is_an_error() {
        assert!(NorrbinShip::frigate(4.9).unwrap_err().contains("[5, 12]"));
        assert!(NorrbinShip::zeefakkel(7.5).is_err());
    }
}
