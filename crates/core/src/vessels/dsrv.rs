//! Deep Submergence Rescue Vehicle: linear heave–pitch (vertical-plane) model (Healey 1992;
//! MSS `DSRV.m`; spec `dsrv.md`). L = 5 m, cruise speed 4.11 m/s (8 knots).

use crate::angle::sat;
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::SVector;

/// State `[w q x z theta]` (m/s, rad/s, m, m, rad): heave speed over ground, pitch rate, forward
/// position, depth (positive down), pitch.
pub type DsrvState = SVector<f64, 5>;
/// Input `[delta_s]`: stern-plane angle (rad), ±30°; positive gives a downward heave force and a
/// nose-down moment.
pub type DsrvInput = SVector<f64, 1>;

crate::model_params! {
    /// DSRV parameters (spec §3, §5): the cruise speed, prime mass, inertia and derivatives
    /// exactly as in the source, and the stern-plane limit.
    pub struct DsrvParams {
        u0: f64 = 4.11, "m/s", [0.1, 10.0], "cruise speed U0 through the water";
        Iy: f64 = 0.001925, "-", POSITIVE, "pitch inertia I_y (prime)";
        m: f64 = 0.036391, "-", POSITIVE, "mass m (prime)";
        Mqdot: f64 = -0.001573, "-", ANY, "hydrodynamic derivative M_qdot (prime, on dimensional states as in the source)";
        Zqdot: f64 = -0.000130, "-", ANY, "hydrodynamic derivative Z_qdot (prime, on dimensional states as in the source)";
        Mwdot: f64 = -0.000146, "-", ANY, "hydrodynamic derivative M_wdot (prime, on dimensional states as in the source)";
        Zwdot: f64 = -0.031545, "-", ANY, "hydrodynamic derivative Z_wdot (prime, on dimensional states as in the source)";
        Mq: f64 = -0.01131, "-", ANY, "hydrodynamic derivative M_q (prime, on dimensional states as in the source)";
        Zq: f64 = -0.017455, "-", ANY, "hydrodynamic derivative Z_q (prime, on dimensional states as in the source)";
        Mw: f64 = 0.011175, "-", ANY, "hydrodynamic derivative M_w (prime, on dimensional states as in the source)";
        Zw: f64 = -0.043938, "-", ANY, "hydrodynamic derivative Z_w (prime, on dimensional states as in the source)";
        Mdelta: f64 = -0.012797, "-", ANY, "hydrodynamic derivative M_delta (prime, on dimensional states as in the source)";
        Zdelta: f64 = 0.027695, "-", ANY, "hydrodynamic derivative Z_delta (prime, on dimensional states as in the source)";
        Mtheta0: f64 = -0.156276, "-", ANY, "pitch restoring numerator: M_theta = Mtheta0 / U^2";
        delta_max: f64 = std::f64::consts::PI / 6.0, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "stern-plane angle limit (30 deg)";
    }
}

/// The DSRV at cruise speed U0 through the water.
///
/// $$\begin{bmatrix}m-Z_{\dot w}&-Z_{\dot q}\\-M_{\dot w}&I_y-M_{\dot q}\end{bmatrix}
///   \begin{bmatrix}\dot w\\\dot q\end{bmatrix} =
///   \begin{bmatrix}Z_q q + Z_w w + Z_\delta\delta_s\\ M_q q + M_w w + M_\theta\theta + M_\delta\delta_s\end{bmatrix}$$
/// with M_θ = `Mtheta0`/U² (−0.156276/U²), U = √(U0² + w²); the prime coefficients act on the dimensional states
/// as in the source (spec §3). Kinematics ẋ = cos θ U0 + sin θ w, ż = −sin θ U0 + cos θ w, θ̇ = q.
/// With a current, w_r = w − w_c in the hydrodynamics and U0 + u_c in the kinematics, where
/// [u_c, w_c] are the current's body components in the vertical plane, and ẇ gains q u_c.
/// Environmental forces `loads.tau` are not applied (prime coefficients on dimensional states
/// leave no scaling for them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dsrv {
    p: DsrvParams,
}

impl Dsrv {
    /// The default DSRV at cruise speed `u0` (m/s); the caller validates the range.
    pub fn new(u0: f64) -> Self {
        Dsrv { p: DsrvParams { u0, ..DsrvParams::default() } }
    }

    /// Cruise speed U0 (m/s).
    pub fn u0(&self) -> f64 {
        self.p.u0
    }
}

crate::lane_coefficients! {
    /// What the equations read: the parameters of [`DsrvParams`].
    pub struct DsrvCoef { u0, Iy, m, Mqdot, Zqdot, Mwdot, Zwdot, Mq, Zq, Mw, Zw, Mdelta, Zdelta, Mtheta0, delta_max }
}

impl Dsrv {
    #[inline(always)]
    fn coef(&self) -> DsrvCoef<f64> {
        let p = &self.p;
        DsrvCoef {
            u0: p.u0,
            Iy: p.Iy,
            m: p.m,
            Mqdot: p.Mqdot,
            Zqdot: p.Zqdot,
            Mwdot: p.Mwdot,
            Zwdot: p.Zwdot,
            Mq: p.Mq,
            Zq: p.Zq,
            Mw: p.Mw,
            Zw: p.Zw,
            Mdelta: p.Mdelta,
            Zdelta: p.Zdelta,
            Mtheta0: p.Mtheta0,
            delta_max: p.delta_max,
        }
    }
}

impl LaneForm<Dsrv> for Dsrv {
    const ACTIVE: bool = true;
    type Coef<R: Real> = DsrvCoef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> DsrvCoef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&DsrvCoef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        DsrvCoef::gather(isa, &refs[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        p: &DsrvCoef<R>,
        _t: f64,
        x: &RealVec<R, 5>,
        u: &RealVec<R, 1>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 5> {
        let delta_s = sat(u[0], p.delta_max);
        let (sth, cth) = x[4].sin_cos();
        let zero = x[0].lit(0.0);
        let (uc, wc) = match loads {
            None => (zero, zero),
            Some(l) => {
                let [cn, _, cd] = l.current_ned;
                (cth * cn - sth * cd, sth * cn + cth * cd)
            }
        };
        let w = x[0] - wc;
        let q = x[1];
        let big_u = (p.u0 * p.u0 + w * w).sqrt();
        let m_theta = p.Mtheta0 / (big_u * big_u);
        let m11 = p.m - p.Zwdot;
        let m12 = -p.Zqdot;
        let m21 = -p.Mwdot;
        let m22 = p.Iy - p.Mqdot;
        let det = m11 * m22 - m12 * m21;
        let z = p.Zq * q + p.Zw * w + p.Zdelta * delta_s;
        let m = p.Mq * q + p.Mw * w + m_theta * x[4] + p.Mdelta * delta_s;
        let ug = p.u0 + uc;
        RealVec([
            (m22 * z - m12 * m) / det + q * uc,
            (-m21 * z + m11 * m) / det,
            cth * ug + sth * x[0],
            -sth * ug + cth * x[0],
            q,
        ])
    }
}

impl Vessel for Dsrv {
    type Lanes = Self;

    type State = DsrvState;
    type Input = DsrvInput;

    type Params = DsrvParams;

    fn from_params(p: &DsrvParams) -> CoreResult<Self> {
        check_all(p)?;
        let (m11, m22) = (p.m - p.Zwdot, p.Iy - p.Mqdot);
        if m11 * m22 - p.Zqdot * p.Mwdot <= 0.0 || m11 <= 0.0 {
            return Err(CoreError::Parameter {
                key: "m".into(),
                message: format!(
                    "the heave-pitch inertia must be positive definite: m - Zwdot = {m11}, Iy - Mqdot = {m22}"
                ),
            });
        }
        Ok(Dsrv { p: p.clone() })
    }

    fn params(&self) -> &DsrvParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let dmax = self.p.delta_max;
        VesselInfo::of(
            self,
            "dsrv",
            "Deep Submergence Rescue Vehicle, linear heave-pitch model (Healey 1992), L = 5 m, stern plane 30 deg",
            vec![
                s("w", "m/s", "heave speed over ground"),
                s("q", "rad/s", "pitch rate"),
                s("x", "m", "forward (north) position"),
                s("z", "m", "depth, positive down"),
                s("theta", "rad", "pitch angle"),
            ],
            vec![Signal {
                name: "delta_s",
                unit: "rad",
                description: "stern-plane angle (limited to delta_max); positive: heave down, nose down",
                limits: Some([-dmax, dmax]),
            }],
        )
        .with_ship(Some(5.0), Some(self.p.u0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &DsrvState, u: &DsrvInput, loads: &Loads) -> DsrvState {
        let l = RealLoads::of(loads);
        DsrvState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &DsrvState) -> [f64; 6] {
        [x[2], 0.0, x[3], 0.0, x[4], 0.0]
    }

    #[inline]
    fn nu(&self, x: &DsrvState) -> [f64; 6] {
        [self.p.u0, 0.0, x[0], 0.0, x[1], 0.0]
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
