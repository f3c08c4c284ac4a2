//! Nomoto steering models as vessels: first order (linear, and Norrbin's nonlinear H_N) and second
//! order (linear, and Bech's nonlinear H_B) (spec `nomoto.md` §4.3–4.6, §6).

use crate::angle::sat;
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ParamSet, ANY, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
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

/// δ̇ of the servo with angle limit `max_angle` and rate limit `max_rate`.
#[inline(always)]
fn servo_rate<R: Real>(max_angle: R, max_rate: R, delta_c: R, delta: R) -> R {
    sat(sat(delta_c, max_angle) - delta, max_rate)
}

/// Cubic H(r) = h₃r³ + h₂r² + h₁r + h₀ with coefficients [h₃, h₂, h₁, h₀].
#[inline(always)]
fn cubic<R: Real>(h: [R; 4], r: R) -> R {
    ((h[0] * r + h[1]) * r + h[2]) * r + h[3]
}

crate::lane_coefficients! {
    /// What the first-order equations read: K (1/s), T (s), H_N = [n3 n2 n1 n0], speed U (m/s)
    /// and the servo's limits (rad, rad/s).
    pub struct Nomoto1Coef { k, t, n3, n2, n1, n0, speed, max_angle, max_rate }
}

crate::lane_coefficients! {
    /// What the second-order equations read: K (1/s), T1·T2 (s²), T1 + T2 (s), T3 (s),
    /// K·H_B = [kh3 kh2 kh1 kh0], speed U (m/s) and the servo's limits (rad, rad/s).
    pub struct Nomoto2Coef { k, t1_t2, t1_plus_t2, t3, kh3, kh2, kh1, kh0, speed, max_angle, max_rate }
}

crate::model_params! {
    /// Linear first-order Nomoto model parameters (default: the Mariner's K, T = T1 + T2 − T3).
    pub struct Nomoto1Params {
        k: f64 = MARINER_K, "1/s", ANY, "Nomoto gain K (default: the Mariner)";
        t: f64 = MARINER_T1 + MARINER_T2 - MARINER_T3, "s", ANY, "time constant T = T1 + T2 - T3 (negative: course unstable; not 0)";
        speed: f64 = 7.7175, "m/s", [0.0, 30.0], "forward speed U (position kinematics only)";
        delta_max: f64 = 20.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (20 deg)";
        ddelta_max: f64 = 5.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
    }
}

crate::model_params! {
    /// Norrbin model parameters: K, T and H_N(r) = n3 r^3 + n2 r^2 + n1 r + n0 (default: fitted to
    /// the Mariner's steady turns, n_i = K b_i).
    pub struct NorrbinParams {
        k: f64 = MARINER_K, "1/s", ANY, "Nomoto gain K (default: the Mariner)";
        t: f64 = MARINER_T1 + MARINER_T2 - MARINER_T3, "s", ANY, "time constant T = T1 + T2 - T3 (not 0)";
        n3: f64 = MARINER_NORRBIN[0], "s^2", ANY, "H_N cubic coefficient (default: Mariner fit)";
        n2: f64 = MARINER_NORRBIN[1], "s", ANY, "H_N quadratic coefficient";
        n1: f64 = MARINER_NORRBIN[2], "-", ANY, "H_N linear coefficient (1 stable, -1 unstable)";
        n0: f64 = MARINER_NORRBIN[3], "rad/s", ANY, "H_N bias";
        speed: f64 = 7.7175, "m/s", [0.0, 30.0], "forward speed U (position kinematics only)";
        delta_max: f64 = 20.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (20 deg)";
        ddelta_max: f64 = 5.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
    }
}

crate::model_params! {
    /// Linear second-order Nomoto model parameters (default: the Mariner).
    pub struct Nomoto2Params {
        k: f64 = MARINER_K, "1/s", ANY, "Nomoto gain K (default: the Mariner; not 0)";
        t1: f64 = MARINER_T1, "s", ANY, "time constant T1 (default: the Mariner; not 0)";
        t2: f64 = MARINER_T2, "s", ANY, "time constant T2 (not 0)";
        t3: f64 = MARINER_T3, "s", ANY, "zero time constant T3";
        speed: f64 = 7.7175, "m/s", [0.0, 30.0], "forward speed U (position kinematics only)";
        delta_max: f64 = 20.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (20 deg)";
        ddelta_max: f64 = 5.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
    }
}

crate::model_params! {
    /// Bech model parameters: K, T1, T2, T3 and H_B(r) = b3 r^3 + b2 r^2 + b1 r + b0 (default:
    /// fitted to the Mariner's steady turns).
    pub struct BechParams {
        k: f64 = MARINER_K, "1/s", ANY, "Nomoto gain K (default: the Mariner; not 0)";
        t1: f64 = MARINER_T1, "s", ANY, "time constant T1 (default: the Mariner; not 0)";
        t2: f64 = MARINER_T2, "s", ANY, "time constant T2 (not 0)";
        t3: f64 = MARINER_T3, "s", ANY, "zero time constant T3";
        b3: f64 = MARINER_BECH[0], "s^3", ANY, "H_B cubic coefficient (default: Mariner fit)";
        b2: f64 = MARINER_BECH[1], "s^2", ANY, "H_B quadratic coefficient";
        b1: f64 = MARINER_BECH[2], "s", ANY, "H_B linear coefficient";
        b0: f64 = MARINER_BECH[3], "rad", ANY, "H_B bias (rudder for a straight course)";
        speed: f64 = 7.7175, "m/s", [0.0, 30.0], "forward speed U (position kinematics only)";
        delta_max: f64 = 20.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (20 deg)";
        ddelta_max: f64 = 5.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
    }
}

/// The data a first-order model takes from its parameter set.
pub trait FirstOrderSet: ParamSet {
    /// Registry name.
    const NAME: &'static str;
    /// One line.
    const DESCRIPTION: &'static str;
    /// (K, T, H_N coefficients [n3, n2, n1, n0], speed, servo).
    fn model(&self) -> (f64, f64, [f64; 4], f64, RudderServo);
}

impl FirstOrderSet for Nomoto1Params {
    const NAME: &'static str = "nomoto1";
    const DESCRIPTION: &'static str =
        "First-order Nomoto steering model T r' + r = K delta (default: the Mariner's K, T)";
    fn model(&self) -> (f64, f64, [f64; 4], f64, RudderServo) {
        let servo = RudderServo { max_angle: self.delta_max, max_rate: self.ddelta_max };
        (self.k, self.t, [0.0, 0.0, 1.0, 0.0], self.speed, servo)
    }
}

impl FirstOrderSet for NorrbinParams {
    const NAME: &'static str = "norrbin";
    const DESCRIPTION: &'static str =
        "Norrbin nonlinear first-order steering model T r' + H_N(r) = K delta (default: fitted to the Mariner)";
    fn model(&self) -> (f64, f64, [f64; 4], f64, RudderServo) {
        let servo = RudderServo { max_angle: self.delta_max, max_rate: self.ddelta_max };
        (self.k, self.t, [self.n3, self.n2, self.n1, self.n0], self.speed, servo)
    }
}

/// The data a second-order model takes from its parameter set.
pub trait SecondOrderSet: ParamSet {
    /// Registry name.
    const NAME: &'static str;
    /// One line.
    const DESCRIPTION: &'static str;
    /// (K, T1, T2, T3, H_B coefficients [b3, b2, b1, b0] or None for the linear model, speed, servo).
    fn model(&self) -> (f64, f64, f64, f64, Option<[f64; 4]>, f64, RudderServo);
}

impl SecondOrderSet for Nomoto2Params {
    const NAME: &'static str = "nomoto2";
    const DESCRIPTION: &'static str =
        "Second-order Nomoto steering model K(1 + T3 s)/((1 + T1 s)(1 + T2 s)) (default: the Mariner)";
    fn model(&self) -> (f64, f64, f64, f64, Option<[f64; 4]>, f64, RudderServo) {
        let servo = RudderServo { max_angle: self.delta_max, max_rate: self.ddelta_max };
        (self.k, self.t1, self.t2, self.t3, None, self.speed, servo)
    }
}

impl SecondOrderSet for BechParams {
    const NAME: &'static str = "bech";
    const DESCRIPTION: &'static str =
        "Bech nonlinear second-order steering model (default: fitted to the Mariner's steady turns)";
    fn model(&self) -> (f64, f64, f64, f64, Option<[f64; 4]>, f64, RudderServo) {
        let servo = RudderServo { max_angle: self.delta_max, max_rate: self.ddelta_max };
        (self.k, self.t1, self.t2, self.t3, Some([self.b3, self.b2, self.b1, self.b0]), self.speed, servo)
    }
}

fn nonzero(key: &str, v: f64) -> CoreResult<()> {
    if v == 0.0 {
        return Err(CoreError::Parameter { key: key.into(), message: "must not be 0".into() });
    }
    Ok(())
}

/// State `[psi r delta x y]` of a first-order model (rad, rad/s, rad, m, m).
pub type Nomoto1State = SVector<f64, 5>;
/// State `[psi r xi delta x y]` of a second-order model; ξ = T1T2 ṙ − K T3 δ.
pub type Nomoto2State = SVector<f64, 6>;
/// Input `[delta_c]` (rad); K > 0 means a positive rudder turns to starboard.
pub type NomotoInput = SVector<f64, 1>;

/// First-order Nomoto / Norrbin model: T ṙ + H_N(r) = K δ, ψ̇ = r, with H_N(r) = n₃r³ + n₂r² + n₁r + n₀
/// (linear Nomoto: H_N = r). Position at constant speed U: ẋ = U cos ψ + v_c,n, ẏ = U sin ψ + v_c,e.
#[derive(Clone, Debug, PartialEq)]
pub struct Nomoto1<P: FirstOrderSet> {
    p: P,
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

/// The linear first-order Nomoto model.
pub type LinearNomoto1 = Nomoto1<Nomoto1Params>;
/// Norrbin's nonlinear first-order model.
pub type Norrbin = Nomoto1<NorrbinParams>;

impl<P: FirstOrderSet> Nomoto1<P> {
    fn build(p: P) -> Self {
        let (k, t, h, speed, servo) = p.model();
        Nomoto1 { p, k, t, h, speed, servo }
    }

    /// ṙ = (K δ − H_N(r))/T.
    pub fn r_dot(&self, r: f64, delta: f64) -> f64 {
        first_order_r_dot(&self.coef(), r, delta)
    }

    /// The coefficients as the equations read them (from the public fields, as they are now).
    #[inline(always)]
    pub fn coef(&self) -> Nomoto1Coef<f64> {
        let [n3, n2, n1, n0] = self.h;
        let RudderServo { max_angle, max_rate } = self.servo;
        Nomoto1Coef { k: self.k, t: self.t, n3, n2, n1, n0, speed: self.speed, max_angle, max_rate }
    }
}

/// ṙ = (K δ − H_N(r))/T.
#[inline(always)]
fn first_order_r_dot<R: Real>(c: &Nomoto1Coef<R>, r: R, delta: R) -> R {
    (c.k * delta - cubic([c.n3, c.n2, c.n1, c.n0], r)) / c.t
}

impl<P: FirstOrderSet> LaneForm<Nomoto1<P>> for Nomoto1<P> {
    const ACTIVE: bool = true;
    type Coef<R: Real> = Nomoto1Coef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> Nomoto1Coef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&Nomoto1Coef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        Nomoto1Coef::gather(isa, &refs[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &Nomoto1Coef<R>,
        _t: f64,
        x: &RealVec<R, 5>,
        u: &RealVec<R, 1>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 5> {
        let (s, co) = x[0].sin_cos();
        let (mut xd, mut yd) = (c.speed * co, c.speed * s);
        if let Some(l) = loads {
            xd = xd + l.current_ned[0];
            yd = yd + l.current_ned[1];
        }
        RealVec([x[1], first_order_r_dot(c, x[1], x[2]), servo_rate(c.max_angle, c.max_rate, u[0], x[2]), xd, yd])
    }
}

impl<P: FirstOrderSet> Default for Nomoto1<P> {
    fn default() -> Self {
        Nomoto1::build(P::default())
    }
}

impl Nomoto1<Nomoto1Params> {
    /// Linear first-order Nomoto model (H_N = r) with gain `k`, time constant `t`, speed `speed`.
    pub fn linear(k: f64, t: f64, speed: f64) -> Self {
        Nomoto1::build(Nomoto1Params { k, t, speed, ..Nomoto1Params::default() })
    }
}

impl Nomoto1<NorrbinParams> {
    /// Norrbin's model with H_N coefficients `h` = [n3, n2, n1, n0].
    pub fn norrbin(k: f64, t: f64, h: [f64; 4], speed: f64) -> Self {
        let [n3, n2, n1, n0] = h;
        Nomoto1::build(NorrbinParams { k, t, n3, n2, n1, n0, speed, ..NorrbinParams::default() })
    }
}

impl<P: FirstOrderSet> Vessel for Nomoto1<P> {
    type Lanes = Self;

    type State = Nomoto1State;
    type Input = NomotoInput;
    type Params = P;

    fn from_params(p: &P) -> CoreResult<Self> {
        check_all(p)?;
        let m = Nomoto1::build(p.clone());
        nonzero("t", m.t)?;
        Ok(m)
    }

    fn params(&self) -> &P {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            P::NAME,
            P::DESCRIPTION,
            vec![
                s("psi", "rad", "yaw angle"),
                s("r", "rad/s", "yaw rate"),
                s("delta", "rad", "actual rudder angle"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle (servo 1 s, limited to delta_max, rate ddelta_max)",
                limits: Some([-self.servo.max_angle, self.servo.max_angle]),
            }],
        )
        .with_rudder(0, Some(2))
        .with_ship(None, Some(self.speed))
        .with_nomoto(self.k, self.t)
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &Nomoto1State, u: &NomotoInput, loads: &Loads) -> Nomoto1State {
        let l = RealLoads::of(loads);
        Nomoto1State::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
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
/// with H_B(r) = b₃r³ + b₂r² + b₁r + b₀ (linear: H_B = r/K).
#[derive(Clone, Debug, PartialEq)]
pub struct Nomoto2<P: SecondOrderSet> {
    p: P,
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

/// The linear second-order Nomoto model.
pub type LinearNomoto2 = Nomoto2<Nomoto2Params>;
/// Bech's nonlinear second-order model.
pub type Bech = Nomoto2<BechParams>;

impl<P: SecondOrderSet> Nomoto2<P> {
    fn build(p: P) -> Self {
        let (k, t1, t2, t3, b, speed, servo) = p.model();
        let kh = match b {
            None => [0.0, 0.0, 1.0, 0.0],
            Some(b) => [k * b[0], k * b[1], k * b[2], k * b[3]],
        };
        Nomoto2 { p, k, t1_t2: t1 * t2, t1_plus_t2: t1 + t2, t3, kh, speed, servo }
    }

    /// (ṙ, ξ̇) at (r, ξ, δ).
    pub fn rates(&self, r: f64, xi: f64, delta: f64) -> (f64, f64) {
        second_order_rates(&self.coef(), r, xi, delta)
    }

    /// The coefficients as the equations read them (from the public fields, as they are now).
    #[inline(always)]
    pub fn coef(&self) -> Nomoto2Coef<f64> {
        let [kh3, kh2, kh1, kh0] = self.kh;
        let RudderServo { max_angle, max_rate } = self.servo;
        Nomoto2Coef {
            k: self.k,
            t1_t2: self.t1_t2,
            t1_plus_t2: self.t1_plus_t2,
            t3: self.t3,
            kh3,
            kh2,
            kh1,
            kh0,
            speed: self.speed,
            max_angle,
            max_rate,
        }
    }
}

/// (ṙ, ξ̇) at (r, ξ, δ): ṙ = (ξ + K T3 δ)/(T1T2), ξ̇ = K δ − K H_B(r) − (T1 + T2) ṙ.
#[inline(always)]
fn second_order_rates<R: Real>(c: &Nomoto2Coef<R>, r: R, xi: R, delta: R) -> (R, R) {
    let r_dot = (xi + c.k * c.t3 * delta) / c.t1_t2;
    (r_dot, c.k * delta - cubic([c.kh3, c.kh2, c.kh1, c.kh0], r) - c.t1_plus_t2 * r_dot)
}

impl<P: SecondOrderSet> LaneForm<Nomoto2<P>> for Nomoto2<P> {
    const ACTIVE: bool = true;
    type Coef<R: Real> = Nomoto2Coef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> Nomoto2Coef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&Nomoto2Coef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        Nomoto2Coef::gather(isa, &refs[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &Nomoto2Coef<R>,
        _t: f64,
        x: &RealVec<R, 6>,
        u: &RealVec<R, 1>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 6> {
        let (r_dot, xi_dot) = second_order_rates(c, x[1], x[2], x[3]);
        let (s, co) = x[0].sin_cos();
        let (mut xd, mut yd) = (c.speed * co, c.speed * s);
        if let Some(l) = loads {
            xd = xd + l.current_ned[0];
            yd = yd + l.current_ned[1];
        }
        RealVec([x[1], r_dot, xi_dot, servo_rate(c.max_angle, c.max_rate, u[0], x[3]), xd, yd])
    }
}

impl<P: SecondOrderSet> Default for Nomoto2<P> {
    fn default() -> Self {
        Nomoto2::build(P::default())
    }
}

impl Nomoto2<Nomoto2Params> {
    /// Linear second-order model from K, T1, T2, T3.
    pub fn linear(k: f64, t1: f64, t2: f64, t3: f64, speed: f64) -> Self {
        Nomoto2::build(Nomoto2Params { k, t1, t2, t3, speed, ..Nomoto2Params::default() })
    }
}

impl Nomoto2<BechParams> {
    /// Bech's model with H_B coefficients `b` = [b3, b2, b1, b0].
    pub fn bech(k: f64, t1: f64, t2: f64, t3: f64, b: [f64; 4], speed: f64) -> Self {
        let [b3, b2, b1, b0] = b;
        Nomoto2::build(BechParams { k, t1, t2, t3, b3, b2, b1, b0, speed, ..BechParams::default() })
    }
}

impl<P: SecondOrderSet> Vessel for Nomoto2<P> {
    type Lanes = Self;

    type State = Nomoto2State;
    type Input = NomotoInput;
    type Params = P;

    fn from_params(p: &P) -> CoreResult<Self> {
        check_all(p)?;
        let (k, t1, t2, ..) = p.model();
        nonzero("k", k)?;
        nonzero("t1", t1)?;
        nonzero("t2", t2)?;
        Ok(Nomoto2::build(p.clone()))
    }

    fn params(&self) -> &P {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            P::NAME,
            P::DESCRIPTION,
            vec![
                s("psi", "rad", "yaw angle"),
                s("r", "rad/s", "yaw rate"),
                s("xi", "rad", "realisation state xi = T1 T2 r' - K T3 delta"),
                s("delta", "rad", "actual rudder angle"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle (servo 1 s, limited to delta_max, rate ddelta_max)",
                limits: Some([-self.servo.max_angle, self.servo.max_angle]),
            }],
        )
        .with_rudder(0, Some(3))
        .with_ship(None, Some(self.speed))
        .with_nomoto(self.k, self.t1_plus_t2 - self.t3)
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &Nomoto2State, u: &NomotoInput, loads: &Loads) -> Nomoto2State {
        let l = RealLoads::of(loads);
        Nomoto2State::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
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

    use crate::test_support::rel_err as rel;

    #[test]
    fn model_evaluations() {
        let t = MARINER_T1 + MARINER_T2 - MARINER_T3;
        let n = Norrbin::norrbin(MARINER_K, t, MARINER_NORRBIN, 7.7175);
        assert!(rel(n.r_dot(0.003, 0.02), 3.4047048791534785e-05) < 1e-12);
        assert!(rel(LinearNomoto1::linear(MARINER_K, t, 7.7175).r_dot(0.003, 0.02), 6.5275947799965129e-06) < 1e-12);
        let b = Bech::bech(MARINER_K, MARINER_T1, MARINER_T2, MARINER_T3, MARINER_BECH, 7.7175);
        let (rd, xd) = b.rates(0.003, 0.1, 0.02);
        assert!(rel(rd, 0.00018404260615233377) < 1e-12 && rel(xd, -0.019491536740807797) < 1e-12, "{rd} {xd}");
        let z = Norrbin::norrbin(0.37, 33.0, [0.4, 0.0, 1.0, 0.0], 4.0);
        assert!(rel(z.r_dot(0.05, 0.1), -0.00039545454545454562) < 1e-12);
        // Norrbin coefficients are K times Bech's
        for i in 0..4 {
            assert!(rel(MARINER_NORRBIN[i], MARINER_K * MARINER_BECH[i]) < 1e-12);
        }
    }

    #[test]
    fn second_order_step_response() {
        // delta = 0.1 rad held (rudder state at the command), RK4 h = 0.01 to t = 50 s (spec §9.3)
        let m = LinearNomoto2::linear(MARINER_K, MARINER_T1, MARINER_T2, MARINER_T3, 7.7175);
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
        let m = LinearNomoto1::linear(MARINER_K, t, 7.7175);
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
