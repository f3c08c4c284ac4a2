//! Nomoto steering models as vessels: first order (linear, and Norrbin's nonlinear H_N) and second
//! order (linear, and Bech's nonlinear H_B) (spec `nomoto.md` §4.3–4.6, §6).

use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::SVector;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The Mariner's constants from its linear derivatives at 7.7175 m/s (spec §9.2).
pub const MARINER_K: f64 = 0.18499155028946523;
/// Mariner T1 (s).
pub const MARINER_T1: f64 = 117.97831293602371;
/// Mariner T2 (s).
pub const MARINER_T2: f64 = 7.7630075476258931;
/// Mariner T3 (s).
pub const MARINER_T3: f64 = 18.530160879517688;
/// Bech H_B fitted to the Mariner's steady turns (spec §5.3): [b3, b2, b1, b0].
pub const MARINER_BECH: [f64; 4] = [151998.53082900433, -31.371576406376441, 5.2518104210894876, -0.019308886923513801];
/// Norrbin H_N with the same steady state (n_i = K b_i): [n3, n2, n1, n0].
pub const MARINER_NORRBIN: [f64; 4] =
    [28118.443859778588, -5.803476554439988, 0.97154055162371356, -0.003571980926344801];

/// Rudder servo of the Simulink Nomoto blocks: δ̇ = sat(sat(δ_c, δ_max) − δ, rate_max).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RudderServo {
    /// Angle limit (rad).
    pub max_angle: f64,
    /// Rate limit (rad/s).
    pub max_rate: f64,
}

impl Default for RudderServo {
    /// 20°, 5°/s.
    fn default() -> Self {
        RudderServo { max_angle: 20.0 * DEG, max_rate: 5.0 * DEG }
    }
}

impl RudderServo {
    #[inline(always)]
    fn rate(&self, delta_c: f64, delta: f64) -> f64 {
        (delta_c.clamp(-self.max_angle, self.max_angle) - delta).clamp(-self.max_rate, self.max_rate)
    }
}

/// Cubic H(r) = h₃r³ + h₂r² + h₁r + h₀ with coefficients [h₃, h₂, h₁, h₀].
#[inline(always)]
fn cubic(h: &[f64; 4], r: f64) -> f64 {
    ((h[0] * r + h[1]) * r + h[2]) * r + h[3]
}

fn common_params(speed: f64, servo: &RudderServo) -> Vec<Parameter> {
    vec![
        Parameter {
            name: "speed",
            value: speed,
            unit: "m/s",
            description: "forward speed U (position kinematics only)",
            range: [0.0, 30.0],
        },
        Parameter {
            name: "rudder_limit_deg",
            value: servo.max_angle / DEG,
            unit: "deg",
            description: "rudder angle limit",
            range: [0.1, 90.0],
        },
        Parameter {
            name: "rudder_rate_deg",
            value: servo.max_rate / DEG,
            unit: "deg/s",
            description: "rudder rate limit",
            range: [0.1, 90.0],
        },
    ]
}

/// State `[psi r delta x y]` of a first-order model (rad, rad/s, rad, m, m).
pub type Nomoto1State = SVector<f64, 5>;
/// State `[psi r xi delta x y]` of a second-order model; ξ = T1T2 ṙ − K T3 δ.
pub type Nomoto2State = SVector<f64, 6>;
/// Input `[delta_c]` (rad); K > 0 means a positive rudder turns to starboard.
pub type NomotoInput = SVector<f64, 1>;

/// First-order Nomoto / Norrbin model: T ṙ + H_N(r) = K δ, ψ̇ = r, with H_N(r) = n₃r³ + n₂r² + n₁r + n₀
/// (linear Nomoto: H_N = r). Position at constant speed U: ẋ = U cos ψ + v_c,n, ẏ = U sin ψ + v_c,e.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nomoto1 {
    name: &'static str,
    /// Gain K (1/s).
    pub k: f64,
    /// Time constant T (s), ≠ 0.
    pub t: f64,
    /// H_N coefficients [n3, n2, n1, n0].
    pub h: [f64; 4],
    /// Speed (m/s).
    pub speed: f64,
    /// Rudder servo.
    pub servo: RudderServo,
}

impl Nomoto1 {
    /// Linear first-order Nomoto model (H_N = r); default: the Mariner (K, T = T1 + T2 − T3).
    pub fn linear(k: f64, t: f64, speed: f64) -> Self {
        Nomoto1 { name: "nomoto1", k, t, h: [0.0, 0.0, 1.0, 0.0], speed, servo: RudderServo::default() }
    }

    /// Norrbin's model with H_N coefficients `h` = [n3, n2, n1, n0].
    pub fn norrbin(k: f64, t: f64, h: [f64; 4], speed: f64) -> Self {
        Nomoto1 { name: "norrbin", k, t, h, speed, servo: RudderServo::default() }
    }

    /// ṙ = (K δ − H_N(r))/T.
    pub fn r_dot(&self, r: f64, delta: f64) -> f64 {
        (self.k * delta - cubic(&self.h, r)) / self.t
    }
}

impl Vessel for Nomoto1 {
    type State = Nomoto1State;
    type Input = NomotoInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let mut parameters = vec![
            Parameter { name: "k", value: self.k, unit: "1/s", description: "Nomoto gain K", range: [-10.0, 10.0] },
            Parameter {
                name: "t",
                value: self.t,
                unit: "s",
                description: "time constant T (negative: course unstable)",
                range: [-1e4, 1e4],
            },
        ];
        if self.name == "norrbin" {
            for (i, n) in ["n3", "n2", "n1", "n0"].iter().enumerate() {
                parameters.push(Parameter {
                    name: n,
                    value: self.h[i],
                    unit: "-",
                    description: "H_N(r) coefficient",
                    range: [-1e9, 1e9],
                });
            }
        }
        parameters.extend(common_params(self.speed, &self.servo));
        VesselInfo {
            name: self.name,
            description: if self.name == "norrbin" {
                "Norrbin nonlinear first-order steering model T r' + H_N(r) = K delta (default: fitted to the Mariner)"
            } else {
                "First-order Nomoto steering model T r' + r = K delta (default: the Mariner's K, T)"
            },
            states: vec![
                s("psi", "rad", "yaw angle"),
                s("r", "rad/s", "yaw rate"),
                s("delta", "rad", "actual rudder angle"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            inputs: vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle (servo 1 s, angle and rate limited)",
                limits: Some([-self.servo.max_angle, self.servo.max_angle]),
            }],
            nominal_state: vec![0.0; 5],
            parameters,
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &Nomoto1State, u: &NomotoInput, loads: &Loads) -> Nomoto1State {
        let (s, c) = x[0].sin_cos();
        Nomoto1State::from([
            x[1],
            self.r_dot(x[1], x[2]),
            self.servo.rate(u[0], x[2]),
            self.speed * c + loads.current_ned[0],
            self.speed * s + loads.current_ned[1],
        ])
    }

    fn eta(&self, x: &Nomoto1State) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[0]]
    }

    fn nu(&self, x: &Nomoto1State) -> [f64; 6] {
        [self.speed, 0.0, 0.0, 0.0, 0.0, x[1]]
    }

    fn nominal_state(&self) -> Nomoto1State {
        Nomoto1State::zeros()
    }
}

/// Second-order Nomoto / Bech model: T1T2 r̈ + (T1 + T2) ṙ + K H_B(r) = K(δ + T3 δ̇) in the
/// realisation without δ̇ (spec §4.3): ṙ = (ξ + K T3 δ)/(T1T2), ξ̇ = K δ − K H_B(r) − (T1 + T2) ṙ,
/// with H_B(r) = b₃r³ + b₂r² + b₁r + b₀ (linear: H_B = r/K). T1T2 and T1 + T2 are the parameters,
/// so complex pole pairs (clarke83 hulls) are allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nomoto2 {
    name: &'static str,
    /// Gain K (1/s), ≠ 0.
    pub k: f64,
    /// T1·T2 (s²), ≠ 0.
    pub t1_t2: f64,
    /// T1 + T2 (s).
    pub t1_plus_t2: f64,
    /// T3 (s).
    pub t3: f64,
    /// K H_B coefficients (i.e. [K b3, K b2, K b1, K b0]); linear: [0, 0, 1, 0].
    pub kh: [f64; 4],
    /// Speed (m/s).
    pub speed: f64,
    /// Rudder servo.
    pub servo: RudderServo,
}

impl Nomoto2 {
    /// Linear second-order model from K, T1, T2, T3; default: the Mariner.
    pub fn linear(k: f64, t1: f64, t2: f64, t3: f64, speed: f64) -> Self {
        Nomoto2 {
            name: "nomoto2",
            k,
            t1_t2: t1 * t2,
            t1_plus_t2: t1 + t2,
            t3,
            kh: [0.0, 0.0, 1.0, 0.0],
            speed,
            servo: RudderServo::default(),
        }
    }

    /// Bech's model with H_B coefficients `b` = [b3, b2, b1, b0].
    pub fn bech(k: f64, t1: f64, t2: f64, t3: f64, b: [f64; 4], speed: f64) -> Self {
        Nomoto2 {
            name: "bech",
            k,
            t1_t2: t1 * t2,
            t1_plus_t2: t1 + t2,
            t3,
            kh: [k * b[0], k * b[1], k * b[2], k * b[3]],
            speed,
            servo: RudderServo::default(),
        }
    }

    /// (ṙ, ξ̇) at (r, ξ, δ).
    pub fn rates(&self, r: f64, xi: f64, delta: f64) -> (f64, f64) {
        let r_dot = (xi + self.k * self.t3 * delta) / self.t1_t2;
        (r_dot, self.k * delta - cubic(&self.kh, r) - self.t1_plus_t2 * r_dot)
    }
}

impl Vessel for Nomoto2 {
    type State = Nomoto2State;
    type Input = NomotoInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let mut parameters = vec![
            Parameter { name: "k", value: self.k, unit: "1/s", description: "Nomoto gain K", range: [-10.0, 10.0] },
            Parameter { name: "t1_t2", value: self.t1_t2, unit: "s^2", description: "T1 T2", range: [-1e8, 1e8] },
            Parameter {
                name: "t1_plus_t2",
                value: self.t1_plus_t2,
                unit: "s",
                description: "T1 + T2",
                range: [-1e4, 1e4],
            },
            Parameter {
                name: "t3",
                value: self.t3,
                unit: "s",
                description: "zero time constant T3",
                range: [-1e4, 1e4],
            },
        ];
        if self.name == "bech" {
            for (i, n) in ["b3", "b2", "b1", "b0"].iter().enumerate() {
                parameters.push(Parameter {
                    name: n,
                    value: self.kh[i] / self.k,
                    unit: "-",
                    description: "H_B(r) coefficient",
                    range: [-1e9, 1e9],
                });
            }
        }
        parameters.extend(common_params(self.speed, &self.servo));
        VesselInfo {
            name: self.name,
            description: if self.name == "bech" {
                "Bech nonlinear second-order steering model (default: fitted to the Mariner's steady turns)"
            } else {
                "Second-order Nomoto steering model K(1 + T3 s)/((1 + T1 s)(1 + T2 s)) (default: the Mariner)"
            },
            states: vec![
                s("psi", "rad", "yaw angle"),
                s("r", "rad/s", "yaw rate"),
                s("xi", "rad", "realisation state xi = T1 T2 r' - K T3 delta"),
                s("delta", "rad", "actual rudder angle"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            inputs: vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle (servo 1 s, angle and rate limited)",
                limits: Some([-self.servo.max_angle, self.servo.max_angle]),
            }],
            nominal_state: vec![0.0; 6],
            parameters,
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &Nomoto2State, u: &NomotoInput, loads: &Loads) -> Nomoto2State {
        let (r_dot, xi_dot) = self.rates(x[1], x[2], x[3]);
        let (s, c) = x[0].sin_cos();
        Nomoto2State::from([
            x[1],
            r_dot,
            xi_dot,
            self.servo.rate(u[0], x[3]),
            self.speed * c + loads.current_ned[0],
            self.speed * s + loads.current_ned[1],
        ])
    }

    fn eta(&self, x: &Nomoto2State) -> [f64; 6] {
        [x[4], x[5], 0.0, 0.0, 0.0, x[0]]
    }

    fn nu(&self, x: &Nomoto2State) -> [f64; 6] {
        [self.speed, 0.0, 0.0, 0.0, 0.0, x[1]]
    }

    fn nominal_state(&self) -> Nomoto2State {
        Nomoto2State::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::{ClassicRk4, Integrator, IntegratorState};

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn model_evaluations() {
        let t = MARINER_T1 + MARINER_T2 - MARINER_T3;
        let n = Nomoto1::norrbin(MARINER_K, t, MARINER_NORRBIN, 7.7175);
        assert!(rel(n.r_dot(0.003, 0.02), 3.4047048791534785e-05) < 1e-12);
        assert!(rel(Nomoto1::linear(MARINER_K, t, 7.7175).r_dot(0.003, 0.02), 6.5275947799965129e-06) < 1e-12);
        let b = Nomoto2::bech(MARINER_K, MARINER_T1, MARINER_T2, MARINER_T3, MARINER_BECH, 7.7175);
        let (rd, xd) = b.rates(0.003, 0.1, 0.02);
        assert!(rel(rd, 0.00018404260615233377) < 1e-12 && rel(xd, -0.019491536740807797) < 1e-12, "{rd} {xd}");
        let z = Nomoto1::norrbin(0.37, 33.0, [0.4, 0.0, 1.0, 0.0], 4.0);
        assert!(rel(z.r_dot(0.05, 0.1), -0.00039545454545454562) < 1e-12);
        // Norrbin coefficients are K times Bech's
        for i in 0..4 {
            assert!(rel(MARINER_NORRBIN[i], MARINER_K * MARINER_BECH[i]) < 1e-12);
        }
    }

    #[test]
    fn second_order_step_response() {
        // delta = 0.1 rad held (rudder state at the command), RK4 h = 0.01 to t = 50 s (spec §9.3)
        let m = Nomoto2::linear(MARINER_K, MARINER_T1, MARINER_T2, MARINER_T3, 7.7175);
        let mut x = Nomoto2State::zeros();
        x[3] = 0.1;
        let u = NomotoInput::from([0.1]);
        let mut mem = IntegratorState::default();
        for k in 0..5000 {
            x = ClassicRk4.step(&mut mem, k as f64 * 0.01, &x, 0.01, |t, xs| m.derivative(t, xs, &u, &Loads::ZERO));
        }
        assert!((x[0] - 0.23066145460888082).abs() < 1e-10, "psi {}", x[0]);
        assert!((x[1] - 0.0075705592918263514).abs() < 1e-10, "r {}", x[1]);
        assert!((x[2] - -0.25763582531556173).abs() < 1e-10, "xi {}", x[2]);
        // and the closed-form step response r(50)
        let r50 = 0.0075705592918263488;
        assert!((x[1] - r50).abs() < 1e-12);
    }

    #[test]
    fn first_order_step_response() {
        let t = MARINER_T1 + MARINER_T2 - MARINER_T3;
        let m = Nomoto1::linear(MARINER_K, t, 7.7175);
        let mut x = Nomoto1State::zeros();
        x[2] = 0.1;
        let u = NomotoInput::from([0.1]);
        let mut mem = IntegratorState::default();
        for k in 0..5000 {
            x = ClassicRk4.step(&mut mem, k as f64 * 0.01, &x, 0.01, |tt, xs| m.derivative(tt, xs, &u, &Loads::ZERO));
        }
        assert!((x[1] - 0.0068950873816095272).abs() < 1e-12, "r {}", x[1]);
    }
}
