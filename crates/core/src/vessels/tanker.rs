//! Esso Osaka 190 000 dwt tanker: 3-DOF manoeuvring model with shaft speed and shallow-water
//! effects (Van Berlekom & Goddard 1972; MSS `tanker.m`; spec `tanker.md`). L = 304.8 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::SVector;

/// State `[u v r x y psi delta n_rpm]` (m/s, m/s, rad/s, m, m, rad, rad, rpm) in vesselsim's
/// conventions: δ positive turns to **starboard** (the source's rudder has the opposite sign).
pub type TankerState = SVector<f64, 8>;
/// Input `[delta_c, n_c_rpm]`: rudder command (rad, positive to starboard), shaft command (rpm).
pub type TankerInput = SVector<f64, 2>;

/// Length (m).
pub const TANKER_LENGTH: f64 = 304.8;
/// Draft (m).
pub const TANKER_DRAFT: f64 = 18.46;
/// Smallest water depth the model accepts (m).
pub const TANKER_MIN_DEPTH: f64 = 18.5;
const DEG: f64 = std::f64::consts::PI / 180.0;

const T_DED: f64 = 0.22;
const TM: f64 = 50.0;
const CUN: f64 = 0.605;
const CNN: f64 = 38.2;
const TUU: f64 = -0.00695;
const TUN: f64 = -0.00063;
const TNN: f64 = 0.0000354;
const M11: f64 = 1.050;
const M22: f64 = 2.020;
const M33: f64 = 0.1232;
const D11: f64 = 2.020;
const D22: f64 = -0.752;
const D33: f64 = -0.231;
const XUUZ: f64 = -0.0061;
const YT: f64 = 0.04;
const NT: f64 = -0.02;
const XUU: f64 = -0.0377;
const YVV: f64 = -2.400;
const NVR: f64 = -0.300;
const XVV: f64 = 0.3;
const YUV: f64 = -1.205;
const NUV: f64 = -0.451;
const XUDOTZ: f64 = -0.05;
const YVDOTZ: f64 = -0.387;
const NRDOTZ: f64 = -0.0045;
const YURZ: f64 = 0.182;
const NURZ: f64 = -0.047;
const XVRZ: f64 = 0.387;
const YVVZ: f64 = -1.5;
const NVRZ: f64 = -0.120;
const XCCDD: f64 = -0.093;
const NUVZ: f64 = -0.241;
const XCCBD: f64 = 0.152;
const YCCD: f64 = 0.208;
const NCCD: f64 = -0.098;
const XVVZZ: f64 = 0.0125;
const YCCBBD: f64 = -2.16;
const NCCBBD: f64 = 0.688;
const YCCBBDZ: f64 = -0.191;
const NCCBBDZ: f64 = 0.344;

/// The tanker in water of depth h (a model parameter; h ≥ 18.5 m).
///
/// Forces per unit mass gX, gY, gLN of spec §4.7 with shallow-water factor z = T/(h − T), the
/// propeller gT = Tuu u²/L + Tun u n + L Tnn |n| n and c = √(cun u n + cnn n²) (n in rps);
/// depth-corrected inertia; rudder 10°, 2.33°/s; shaft 80 rpm, T_m = 50 s.
///
/// Conventions: the source's rudder turns the ship to port for a positive angle; vesselsim's
/// δ = −δ_source (state and command), so positive δ turns to starboard. Hydrodynamics use the
/// velocity relative to the current. Environmental forces `loads.tau` are not applied: the source
/// writes its forces per unit mass and states no mass to scale dimensional loads by (only
/// currents act on this model for now).
///
/// Domain (spec §8): u_r > 0; and c² = cun u n + cnn n² ≥ 0 — the source returns a complex
/// derivative for −cun u/cnn < n < 0. Every c term is multiplied by the actual rudder angle
/// (|c|c δ², |c|c β δ, |c|c δ, |c|c|β|β|δ|), so with the rudder exactly midships the source's
/// derivative is real and the state is inside the domain (a crash stop with the rudder amidships
/// runs, §12.7 of control.md); with δ ≠ 0 a state in that band is outside the domain and the
/// vessel is marked diverged with that reason. Inside a step c² is clamped at 0 so no NaN appears.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tanker {
    depth: f64,
    z: f64,
    yuvz: f64,
}

impl Default for Tanker {
    fn default() -> Self {
        Self::new(100.0).expect("100 m is valid")
    }
}

impl Tanker {
    /// A tanker in water of depth `depth` m; errors below 18.5 m (depth must exceed the draft).
    pub fn new(depth: f64) -> Result<Self, String> {
        if depth.is_nan() || depth < TANKER_MIN_DEPTH {
            return Err(format!(
                "depth = {depth} m: must be >= {TANKER_MIN_DEPTH} m (larger than the draft {TANKER_DRAFT} m)"
            ));
        }
        let z = TANKER_DRAFT / (depth - TANKER_DRAFT);
        let yuvz = if z >= 0.8 { -0.85 * (1.0 - 0.8 / z) } else { 0.0 };
        Ok(Tanker { depth, z, yuvz })
    }

    /// Water depth h (m).
    pub fn depth(&self) -> f64 {
        self.depth
    }

    /// The source function in its native conventions (δ positive to port): `x` =
    /// [u v r x y ψ δ n], `ui` = [δ_c, n_c] (rad, rpm). Returns (ẋ, U).
    pub fn native_derivative(&self, x: &[f64; 8], ui: [f64; 2]) -> ([f64; 8], f64) {
        let mut xp = TankerState::from(*x);
        xp[6] = -x[6];
        let d = self.derivative(0.0, &xp, &TankerInput::from([-ui[0], ui[1]]), &Loads::ZERO);
        let mut out = [0.0; 8];
        out.copy_from_slice(d.as_slice());
        out[6] = -out[6];
        (out, (x[0] * x[0] + x[1] * x[1]).sqrt())
    }
}

/// c² = cun u n + cnn n² (n in rps).
#[inline(always)]
fn c_squared(u: f64, n: f64) -> f64 {
    CUN * u * n + CNN * n * n
}

impl Vessel for Tanker {
    type State = TankerState;
    type Input = TankerInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo {
            name: "tanker",
            description: "Esso Osaka 190 000 dwt tanker, 3-DOF with shaft speed and shallow water (Van Berlekom & Goddard 1972), L = 304.8 m, rudder 10 deg / 2.33 deg/s",
            states: vec![
                s("u", "m/s", "surge speed over ground (> 0)"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
                s("n_rpm", "rpm", "actual shaft speed"),
            ],
            inputs: vec![
                Signal {
                    name: "delta_c",
                    unit: "rad",
                    description: "commanded rudder angle, positive to starboard (limited to 10 deg, rate 2.33 deg/s)",
                    limits: Some([-10.0 * DEG, 10.0 * DEG]),
                },
                Signal {
                    name: "n_c_rpm",
                    unit: "rpm",
                    description: "commanded shaft speed (limited to 80 rpm)",
                    limits: Some([-80.0, 80.0]),
                },
            ],
            nominal_state: self.nominal_state().as_slice().to_vec(),
            parameters: vec![Parameter {
                name: "depth",
                value: self.depth,
                unit: "m",
                description: "water depth h (>= 18.5 m; shallow-water effects below about 5 drafts)",
                range: [TANKER_MIN_DEPTH, 1e9],
            }],
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &TankerState, ui: &TankerInput, loads: &Loads) -> TankerState {
        let l = TANKER_LENGTH;
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, &loads.current_ned);
        let [duc, dvc] = surface_current_rate(x[2], [uc, vc]);
        let (u, v, r) = (x[0] - uc, x[1] - vc, x[2]);
        let delta = -x[6]; // source sign: positive to port
        let n = x[7] / 60.0;
        let z = self.z;

        let delta_c = ship_limit(-ui[0], 10.0 * DEG);
        let delta_dot = ship_limit(delta_c - delta, 2.33 * DEG);
        let n_c = ship_limit(ui[1] / 60.0, 80.0 / 60.0);
        let n_dot = (n_c - n) / TM * 60.0;

        let beta = (v / u).atan();
        let g_t = 1.0 / l * TUU * u * u + TUN * u * n + l * TNN * n.abs() * n;
        let c = c_squared(u, n).max(0.0).sqrt();
        let cc = c.abs() * c;

        let g_x = 1.0 / l
            * (XUU * u * u
                + l * D11 * v * r
                + XVV * v * v
                + XCCDD * cc * delta * delta
                + XCCBD * cc * beta * delta
                + l * g_t * (1.0 - T_DED)
                + XUUZ * u * u * z
                + l * XVRZ * v * r * z
                + XVVZZ * v * v * z * z);
        let g_y = 1.0 / l
            * (YUV * u * v
                + YVV * v.abs() * v
                + YCCD * cc * delta
                + l * D22 * u * r
                + YCCBBD * cc * beta.abs() * beta * delta.abs()
                + YT * g_t * l
                + l * YURZ * u * r * z
                + self.yuvz * u * v * z
                + YVVZ * v.abs() * v * z
                + YCCBBDZ * cc * beta.abs() * beta * delta.abs() * z);
        let g_ln = NUV * u * v
            + l * NVR * v.abs() * r
            + NCCD * cc * delta
            + l * D33 * u * r
            + NCCBBD * cc * beta.abs() * beta * delta.abs()
            + l * NT * g_t
            + l * NURZ * u * r * z
            + NUVZ * u * v * z
            + l * NVRZ * v.abs() * r * z
            + NCCBBDZ * cc * beta.abs() * beta * delta.abs() * z;

        let m11z = M11 - XUDOTZ * z;
        let m22z = M22 - YVDOTZ * z;
        let m33z = M33 - NRDOTZ * z;
        TankerState::from([
            g_x / m11z + duc,
            g_y / m22z + dvc,
            g_ln / (l * l * m33z),
            cpsi * x[0] - spsi * x[1],
            spsi * x[0] + cpsi * x[1],
            r,
            -delta_dot,
            n_dot,
        ])
    }

    #[inline]
    fn eta(&self, x: &TankerState) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &TankerState) -> [f64; 6] {
        [x[0], x[1], 0.0, 0.0, 0.0, x[2]]
    }

    /// 8.125 m/s at 80 rpm (the reference run's start).
    fn nominal_state(&self) -> TankerState {
        TankerState::from([8.125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 80.0])
    }

    #[inline]
    fn check_domain(&self, x: &TankerState) -> Result<(), String> {
        // over-ground u; with a current the relative u is checked inside the step as c² and the
        // non-finite guard
        if x[0] <= 0.0 {
            return Err(format!("surge speed u = {} m/s <= 0: the model requires u > 0", x[0]));
        }
        let n = x[7] / 60.0;
        if c_squared(x[0], n) < 0.0 && x[6] != 0.0 {
            return Err(format!(
                "shaft speed n = {} rpm in (-cun u/cnn, 0) = ({:.3}, 0) rpm: propeller term c = sqrt(cun u n + cnn n^2) is complex",
                x[7],
                -CUN * x[0] / CNN * 60.0
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 8], ui: [f64; 3], e: [f64; 8]) {
        let t = Tanker::new(ui[2]).unwrap();
        let (d, _) = t.native_derivative(&x, [ui[0], ui[1]]);
        for i in 0..8 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e} (rel {err:e})", d[i], e[i]);
        }
    }

    #[test]
    fn spot_values() {
        check(
            [8.23, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 80.0],
            [0.0, 80.0, 200.0],
            [
                -0.0001426391351209512,
                0.00020830715244118437,
                -5.6907448757854442e-06,
                8.2300000000000004,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        check(
            [7.0, 0.5, 0.002, 0.0, 0.0, 0.5, 0.05, 60.0],
            [0.3, 100.0, 25.0],
            [
                -0.0010415727892837958,
                -0.013106817140050346,
                -0.00046951944483903741,
                5.9033651639305074,
                3.7947700511746074,
                0.002,
                0.040666171571467881,
                0.39999999999999991,
            ],
        );
        check(
            [5.0, -0.3, -0.001, 0.0, 0.0, -2.0, -0.1, 70.0],
            [-0.05, 40.0, 50.0],
            [
                0.005114090415435933,
                0.0030726198406698913,
                0.00015214701628803303,
                -2.3535234107834166,
                -4.4216430831642661,
                -0.001,
                0.040666171571467881,
                -0.60000000000000009,
            ],
        );
        check(
            [8.0, 0.2, -0.001, 0.0, 0.0, 1.0, 0.01, -20.0],
            [0.02, -100.0, 30.0],
            [
                -0.0099221895604886274,
                -0.0025985409303297801,
                -4.6096605259484236e-05,
                4.1541242499835391,
                6.8398283396368003,
                -0.001,
                0.01,
                -1.2,
            ],
        );
    }

    #[test]
    fn positive_rudder_turns_to_starboard() {
        let t = Tanker::default();
        let mut x = t.nominal_state();
        x[6] = 0.05;
        let d = t.derivative(0.0, &x, &TankerInput::from([0.05, 80.0]), &Loads::ZERO);
        x[6] = 0.0;
        let d0 = t.derivative(0.0, &x, &TankerInput::from([0.0, 80.0]), &Loads::ZERO);
        assert!(d[2] > d0[2]);
    }

    #[test]
    fn domain_limits_are_named() {
        assert!(Tanker::new(18.0).unwrap_err().contains("larger than the draft"));
        let t = Tanker::default();
        let mut x = t.nominal_state();
        x[0] = 0.0;
        assert!(t.check_domain(&x).unwrap_err().contains("u > 0"));
        let mut x = t.nominal_state();
        x[7] = -5.0; // band at u = 8.125: (-7.72, 0) rpm
        assert!(t.check_domain(&x).is_ok(), "rudder midships: c does not enter the derivative");
        x[6] = 0.01;
        assert!(t.check_domain(&x).unwrap_err().contains("complex"));
        x[6] = 0.0;
        x[7] = -20.0;
        assert!(t.check_domain(&x).is_ok());
        // inside a step the radicand is clamped, so the derivative stays finite in the band
        let mut xb = t.nominal_state();
        xb[7] = -5.0;
        let d = t.derivative(0.0, &xb, &TankerInput::from([0.01, -5.0]), &Loads::ZERO);
        assert!(d.iter().all(|v| v.is_finite()));
    }
}
