//! Speed-scheduled nonlinear (Norrbin) first-order Nomoto steering models of Van Amerongen (1982):
//! the frigate and the Zeefakkel (MSS `frigate.m`, `zeefakkel.m`; specs `frigate.md`,
//! `zeefakkel.md`).

use crate::angle::sat;
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};

/// State `[psi r delta x y]` (rad, rad/s, rad, m, m): the source's implied state [ψ r δ], plus the
/// position from ẋ = U cos ψ, ẏ = U sin ψ so the craft can be tracked and logged.
pub type NorrbinState = SVector<f64, 5>;
/// Input `[delta_c]` (rad), positive to starboard.
pub type NorrbinInput = SVector<f64, 1>;

use crate::error::{CoreError, CoreResult};
use crate::params::{check_all, ParamSet, ANY, POSITIVE};
use nalgebra::{SVector, Vector3, Vector6};

const DEG: f64 = std::f64::consts::PI / 180.0;

crate::model_params! {
    /// Frigate parameters (spec `frigate.md`): the speed and the (U, K, T, n3) schedule of Van
    /// Amerongen (1982), the rudder limits.
    pub struct FrigateParams {
        speed: f64 = 8.5, "m/s", [5.0, 12.0], "constant forward speed U (schedules K, T, n3; the source's range 5-12 m/s)";
        U: Vector3<f64> = Vector3::new(6.0, 9.0, 12.0), "m/s", POSITIVE, "schedule speeds (increasing)";
        K: Vector3<f64> = Vector3::new(0.08, 0.18, 0.23), "1/s", ANY, "Nomoto gain K at each schedule speed";
        T: Vector3<f64> = Vector3::new(20.0, 27.0, 21.0), "s", ANY, "Nomoto time constant T at each schedule speed";
        n3: Vector3<f64> = Vector3::new(0.4, 0.6, 0.3), "s^2/rad^2", ANY, "Norrbin cubic coefficient n3 at each schedule speed";
        delta_max: f64 = 30.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (30 deg)";
        ddelta_max: f64 = 10.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (10 deg/s)";
        T_delta: f64 = 1.0, "s", POSITIVE, "rudder servo time constant";
    }
}

crate::model_params! {
    /// Zeefakkel parameters (spec `zeefakkel.md`): the speed and the (U, K, T, n3) schedule of
    /// Van Amerongen (1982), the rudder limits.
    pub struct ZeefakkelParams {
        speed: f64 = 4.0, "m/s", [1.0, 7.0], "constant forward speed U (schedules K, T; the source's range 1-7 m/s)";
        U: Vector6<f64> = Vector6::new(2.0, 2.6, 3.6, 4.0, 5.0, 6.2), "m/s", POSITIVE, "schedule speeds (increasing)";
        K: Vector6<f64> = Vector6::new(0.15, 0.19, 0.29, 0.37, 0.50, 0.83), "1/s", ANY, "Nomoto gain K at each schedule speed";
        T: Vector6<f64> = Vector6::new(33.0, 33.0, 33.0, 33.0, 31.0, 43.0), "s", ANY, "Nomoto time constant T at each schedule speed";
        n3: Vector6<f64> = Vector6::new(0.4, 0.4, 0.4, 0.4, 0.4, 0.4), "s^2/rad^2", ANY, "Norrbin cubic coefficient n3 at each schedule speed";
        delta_max: f64 = 30.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (30 deg)";
        ddelta_max: f64 = 10.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (10 deg/s)";
        T_delta: f64 = 1.0, "s", POSITIVE, "rudder servo time constant";
    }
}

/// A craft's parameter set: its speed, its (U, K, T, n3) schedule and its rudder servo.
pub trait NorrbinCraft: ParamSet {
    /// Registry name.
    const NAME: &'static str;
    /// Length L (m).
    const LENGTH: f64;
    /// One line.
    const DESCRIPTION: &'static str;
    /// Forward speed U (m/s).
    fn speed(&self) -> f64;
    /// The schedule columns U (increasing), K, T, n3.
    fn schedule(&self) -> [&[f64]; 4];
    /// Rudder angle limit (rad), rate limit (rad/s), servo time constant (s).
    fn servo(&self) -> [f64; 3];
}

macro_rules! norrbin_craft {
    ($p:ty, $name:expr, $length:expr, $desc:expr) => {
        impl NorrbinCraft for $p {
            const NAME: &'static str = $name;
            const LENGTH: f64 = $length;
            const DESCRIPTION: &'static str = $desc;
            fn speed(&self) -> f64 {
                self.speed
            }
            fn schedule(&self) -> [&[f64]; 4] {
                [self.U.as_slice(), self.K.as_slice(), self.T.as_slice(), self.n3.as_slice()]
            }
            fn servo(&self) -> [f64; 3] {
                [self.delta_max, self.ddelta_max, self.T_delta]
            }
        }
    };
}

norrbin_craft!(
    FrigateParams,
    "frigate",
    100.0,
    "Frigate, 100 m, nonlinear Nomoto (Norrbin) steering model with speed-scheduled K, T, n3 (Van Amerongen 1982), 5-12 m/s"
);
norrbin_craft!(
    ZeefakkelParams,
    "zeefakkel",
    45.0,
    "Zeefakkel, 45 m recreational craft, nonlinear Nomoto (Norrbin) steering model with speed-scheduled K, T (Van Amerongen 1982), 1-7 m/s"
);

/// Piecewise-linear interpolation of `y` over increasing `x` at `u`, extending the end segments.
fn interp(x: &[f64], y: &[f64], u: f64) -> f64 {
    let k = x.windows(2).position(|w| u <= w[1]).unwrap_or(x.len() - 2);
    y[k] + (y[k + 1] - y[k]) / (x[k + 1] - x[k]) * (u - x[k])
}

/// A Norrbin steering model at constant speed U (a model parameter):
///
/// $$\dot\psi = r,\qquad T\dot r + n_3 r^3 + n_1 r = K\delta,\quad n_1 = 1$$
/// with K(U), T(U), n3(U) interpolated from the craft's schedule (linear extrapolation), rudder
/// command clipped to ±`delta_max` (30°), δ̇ = (δ_c − δ)/`T_delta` clipped to ±`ddelta_max`
/// (10°/s). Positive δ turns to starboard. The source's yaw disturbance d_r (in units of K δ) is
/// not an input here; environmental forces `loads.tau` are not applied (the model has no inertia
/// to scale a moment by). A current drifts the position: ẋ = U cos ψ + v_c,north,
/// ẏ = U sin ψ + v_c,east.
#[derive(Clone, Debug, PartialEq)]
pub struct NorrbinShip<P: NorrbinCraft> {
    p: P,
    speed: f64,
    k: f64,
    t: f64,
    n3: f64,
    servo: [f64; 3],
}

/// The frigate.
pub type Frigate = NorrbinShip<FrigateParams>;
/// The Zeefakkel.
pub type Zeefakkel = NorrbinShip<ZeefakkelParams>;

impl<P: NorrbinCraft> Default for NorrbinShip<P> {
    fn default() -> Self {
        NorrbinShip::build(P::default())
    }
}

impl<P: NorrbinCraft> NorrbinShip<P> {
    fn build(p: P) -> Self {
        let speed = p.speed();
        let [u, k, t, n3] = p.schedule();
        let (k, t, n3) = (interp(u, k, speed), interp(u, t, speed), interp(u, n3, speed));
        NorrbinShip { servo: p.servo(), p, speed, k, t, n3 }
    }

    /// The craft's default parameters at speed `speed` m/s; errors outside its speed range (as
    /// the source does).
    pub fn new(speed: f64) -> Result<Self, String> {
        let mut p = P::default();
        p.set("speed", &[speed]).map_err(|e| e.to_string())?;
        Ok(Self::build(p))
    }

    /// (K, T, n3) at the model's speed.
    pub fn coefficients(&self) -> (f64, f64, f64) {
        (self.k, self.t, self.n3)
    }

    /// The source function: (ψ̇, ṙ, δ̇) from r, δ, δ_c and the yaw disturbance d_r.
    pub fn native_derivative(&self, r: f64, delta: f64, delta_c: f64, d_r: f64) -> [f64; 3] {
        native(&self.coef(), r, delta, delta_c, d_r)
    }

    #[inline(always)]
    fn coef(&self) -> NorrbinCoef<f64> {
        let [delta_max, ddelta_max, t_delta] = self.servo;
        NorrbinCoef { speed: self.speed, k: self.k, t: self.t, n3: self.n3, delta_max, ddelta_max, t_delta }
    }
}

crate::lane_coefficients! {
    /// What the equations read: speed U (m/s), K (1/s), T (s), n3 (s²/rad²) at that speed, the
    /// rudder limits (rad, rad/s) and servo time constant (s).
    pub struct NorrbinCoef { speed, k, t, n3, delta_max, ddelta_max, t_delta }
}

/// (ψ̇, ṙ, δ̇) from r, δ, δ_c and the yaw disturbance d_r (in units of K δ).
#[inline(always)]
fn native<R: Real>(c: &NorrbinCoef<R>, r: R, delta: R, delta_c: R, d_r: R) -> [R; 3] {
    let dc = sat(delta_c, c.delta_max);
    let delta_dot = sat((dc - delta) / c.t_delta, c.ddelta_max);
    [r, (r.lit(1.0) / c.t) * (c.k * delta + d_r - c.n3 * r * r * r - r), delta_dot]
}

impl<P: NorrbinCraft> LaneForm<NorrbinShip<P>> for NorrbinShip<P> {
    const ACTIVE: bool = true;
    type Coef<R: Real> = NorrbinCoef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> NorrbinCoef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&NorrbinCoef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        NorrbinCoef::gather(isa, &refs[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &NorrbinCoef<R>,
        _t: f64,
        x: &RealVec<R, 5>,
        u: &RealVec<R, 1>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 5> {
        let [psi_dot, r_dot, delta_dot] = native(c, x[1], x[2], u[0], x[0].lit(0.0));
        let (s, co) = x[0].sin_cos();
        let (mut xd, mut yd) = (c.speed * co, c.speed * s);
        if let Some(l) = loads {
            xd = xd + l.current_ned[0];
            yd = yd + l.current_ned[1];
        }
        RealVec([psi_dot, r_dot, delta_dot, xd, yd])
    }
}

impl NorrbinShip<FrigateParams> {
    /// The frigate at `speed`.
    pub fn frigate(speed: f64) -> Result<Self, String> {
        Self::new(speed)
    }
}

impl NorrbinShip<ZeefakkelParams> {
    /// The Zeefakkel at `speed`.
    pub fn zeefakkel(speed: f64) -> Result<Self, String> {
        Self::new(speed)
    }
}

impl<P: NorrbinCraft> Vessel for NorrbinShip<P> {
    type Lanes = Self;

    type State = NorrbinState;
    type Input = NorrbinInput;

    type Params = P;

    fn from_params(p: &P) -> CoreResult<Self> {
        check_all(p)?;
        let [u, _, t, _] = p.schedule();
        if u.windows(2).any(|w| w[1] <= w[0]) {
            return Err(CoreError::Parameter {
                key: "U".into(),
                message: format!("schedule speeds {u:?} must increase"),
            });
        }
        let m = NorrbinShip::build(p.clone());
        if m.t == 0.0 {
            return Err(CoreError::Parameter {
                key: "T".into(),
                message: format!("the interpolated time constant T({}) is 0 (schedule {t:?})", m.speed),
            });
        }
        Ok(m)
    }

    fn params(&self) -> &P {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let dmax = self.servo[0];
        VesselInfo::of(
            self,
            P::NAME,
            P::DESCRIPTION,
            vec![
                s("psi", "rad", "yaw angle"),
                s("r", "rad/s", "yaw rate"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle, positive to starboard (limited to delta_max, rate ddelta_max)",
                limits: Some([-dmax, dmax]),
            }],
        )
        .with_rudder(0, Some(2))
        .with_ship(Some(P::LENGTH), Some(self.speed))
        .with_nomoto(self.k, self.t)
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &NorrbinState, u: &NorrbinInput, loads: &Loads) -> NorrbinState {
        let l = RealLoads::of(loads);
        NorrbinState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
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
        crate::test_support::close_rel(a, b, 1e-12, 0.0)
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
        let e = Frigate::from_params(&FrigateParams { U: Vector3::new(6.0, 6.0, 12.0), ..FrigateParams::default() });
        assert!(e.unwrap_err().to_string().contains("must increase"));
        assert!(NorrbinShip::zeefakkel(7.5).is_err());
    }
}
