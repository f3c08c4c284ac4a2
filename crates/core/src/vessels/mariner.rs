//! Mariner class cargo vessel: 3-DOF nonlinear manoeuvring model in the prime system
//! (Chislett & Strøm-Tejsen 1965; MSS `mariner.m`; spec `mariner.md`). L = 160.93 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::SVector;

/// Mariner state in vesselsim's public conventions: `[u v r x y psi delta]` —
/// u the **total** surge speed over ground (m/s), v sway speed (m/s), r yaw rate (rad/s), x north
/// and y east position (m), ψ yaw (rad, not wrapped), δ the actual rudder angle (rad), positive δ
/// turning the ship to starboard.
pub type MarinerState = SVector<f64, 7>;
/// Mariner input `[delta_c]`: commanded rudder angle (rad), positive to starboard.
pub type MarinerInput = SVector<f64, 1>;

use std::f64::consts::PI;

crate::model_params! {
    /// Mariner parameters: the prime-system coefficients exactly as in the source (spec §5),
    /// the length, nominal speed, rudder limits (§6) and the water density.
    pub struct MarinerParams {
        L: f64 = 160.93, "m", POSITIVE, "length between perpendiculars";
        u0: f64 = 7.7175, "m/s", [0.1, 20.0], "nominal speed U0 of the prime-system surge perturbation (default 15 knots)";
        delta_max: f64 = 40.0 * PI / 180.0, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (40 deg, raised from 30 deg in 2003 for IMO 35 deg manoeuvres)";
        ddelta_max: f64 = 5.0 * PI / 180.0, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density converting environmental loads to prime forces (not in the source model)";
        m: f64 = 798e-5, "-", POSITIVE, "mass m' (prime)";
        Iz: f64 = 39.2e-5, "-", POSITIVE, "yaw moment of inertia I_z' (prime)";
        xG: f64 = -0.023, "-", ANY, "CG x-coordinate x_G' (prime, positive forward)";
        Xudot: f64 = -42e-5, "-", ANY, "added-mass derivative X'_udot (prime)";
        Yvdot: f64 = -748e-5, "-", ANY, "added-mass derivative Y'_vdot (prime)";
        Nvdot: f64 = 4.646e-5, "-", ANY, "added-mass derivative N'_vdot (prime)";
        Xu: f64 = -184e-5, "-", ANY, "hydrodynamic derivative X'_u (prime; d = rudder)";
        Yrdot: f64 = -9.354e-5, "-", ANY, "added-mass derivative Y'_rdot (prime)";
        Nrdot: f64 = -43.8e-5, "-", ANY, "added-mass derivative N'_rdot (prime)";
        Xuu: f64 = -110e-5, "-", ANY, "hydrodynamic derivative X'_uu (prime; d = rudder)";
        Yv: f64 = -1160e-5, "-", ANY, "hydrodynamic derivative Y'_v (prime; d = rudder)";
        Nv: f64 = -264e-5, "-", ANY, "hydrodynamic derivative N'_v (prime; d = rudder)";
        Xuuu: f64 = -215e-5, "-", ANY, "hydrodynamic derivative X'_uuu (prime; d = rudder)";
        Yr: f64 = -499e-5, "-", ANY, "hydrodynamic derivative Y'_r (prime; d = rudder)";
        Nr: f64 = -166e-5, "-", ANY, "hydrodynamic derivative N'_r (prime; d = rudder)";
        Xvv: f64 = -899e-5, "-", ANY, "hydrodynamic derivative X'_vv (prime; d = rudder)";
        Yvvv: f64 = -8078e-5, "-", ANY, "hydrodynamic derivative Y'_vvv (prime; d = rudder)";
        Nvvv: f64 = 1636e-5, "-", ANY, "hydrodynamic derivative N'_vvv (prime; d = rudder)";
        Xrr: f64 = 18e-5, "-", ANY, "hydrodynamic derivative X'_rr (prime; d = rudder)";
        Yvvr: f64 = 15356e-5, "-", ANY, "hydrodynamic derivative Y'_vvr (prime; d = rudder)";
        Nvvr: f64 = -5483e-5, "-", ANY, "hydrodynamic derivative N'_vvr (prime; d = rudder)";
        Xdd: f64 = -95e-5, "-", ANY, "hydrodynamic derivative X'_dd (prime; d = rudder)";
        Yvu: f64 = -1160e-5, "-", ANY, "hydrodynamic derivative Y'_vu (prime; d = rudder)";
        Nvu: f64 = -264e-5, "-", ANY, "hydrodynamic derivative N'_vu (prime; d = rudder)";
        Xudd: f64 = -190e-5, "-", ANY, "hydrodynamic derivative X'_udd (prime; d = rudder)";
        Yru: f64 = -499e-5, "-", ANY, "hydrodynamic derivative Y'_ru (prime; d = rudder)";
        Nru: f64 = -166e-5, "-", ANY, "hydrodynamic derivative N'_ru (prime; d = rudder)";
        Xrv: f64 = 798e-5, "-", ANY, "hydrodynamic derivative X'_rv (prime; d = rudder)";
        Yd: f64 = 278e-5, "-", ANY, "hydrodynamic derivative Y'_d (prime; d = rudder)";
        Nd: f64 = -139e-5, "-", ANY, "hydrodynamic derivative N'_d (prime; d = rudder)";
        Xvd: f64 = 93e-5, "-", ANY, "hydrodynamic derivative X'_vd (prime; d = rudder)";
        Yddd: f64 = -90e-5, "-", ANY, "hydrodynamic derivative Y'_ddd (prime; d = rudder)";
        Nddd: f64 = 45e-5, "-", ANY, "hydrodynamic derivative N'_ddd (prime; d = rudder)";
        Xuvd: f64 = 93e-5, "-", ANY, "hydrodynamic derivative X'_uvd (prime; d = rudder)";
        Yud: f64 = 556e-5, "-", ANY, "hydrodynamic derivative Y'_ud (prime; d = rudder)";
        Nud: f64 = -278e-5, "-", ANY, "hydrodynamic derivative N'_ud (prime; d = rudder)";
        Yuud: f64 = 278e-5, "-", ANY, "hydrodynamic derivative Y'_uud (prime; d = rudder)";
        Nuud: f64 = -139e-5, "-", ANY, "hydrodynamic derivative N'_uud (prime; d = rudder)";
        Yvdd: f64 = -4e-5, "-", ANY, "hydrodynamic derivative Y'_vdd (prime; d = rudder)";
        Nvdd: f64 = 13e-5, "-", ANY, "hydrodynamic derivative N'_vdd (prime; d = rudder)";
        Yvvd: f64 = 1190e-5, "-", ANY, "hydrodynamic derivative Y'_vvd (prime; d = rudder)";
        Nvvd: f64 = -489e-5, "-", ANY, "hydrodynamic derivative N'_vvd (prime; d = rudder)";
        Y0: f64 = -4e-5, "-", ANY, "hydrodynamic derivative Y'_0 (prime; d = rudder)";
        N0: f64 = 3e-5, "-", ANY, "hydrodynamic derivative N'_0 (prime; d = rudder)";
        Y0u: f64 = -8e-5, "-", ANY, "hydrodynamic derivative Y'_0u (prime; d = rudder)";
        N0u: f64 = 6e-5, "-", ANY, "hydrodynamic derivative N'_0u (prime; d = rudder)";
        Y0uu: f64 = -4e-5, "-", ANY, "hydrodynamic derivative Y'_0uu (prime; d = rudder)";
        N0uu: f64 = 3e-5, "-", ANY, "hydrodynamic derivative N'_0uu (prime; d = rudder)";
    }
}

crate::lane_coefficients! {
    /// What the Mariner's equations read: length (m), nominal speed U0 (m/s), rudder limits
    /// (rad, rad/s), water density (kg/m³), the prime-system inertia m11, m22, m23, m32, m33 and
    /// det = m22 m33 − m23 m32 (spec §4.4), and the hydrodynamic derivatives of [`MarinerParams`].
    pub struct MarinerCoef {
        L,
        u0,
        delta_max,
        ddelta_max,
        rho,
        m11,
        m22,
        m23,
        m32,
        m33,
        det,
        Xu,
        Xuu,
        Yv,
        Nv,
        Xuuu,
        Yr,
        Nr,
        Xvv,
        Yvvv,
        Nvvv,
        Xrr,
        Yvvr,
        Nvvr,
        Xdd,
        Yvu,
        Nvu,
        Xudd,
        Yru,
        Nru,
        Xrv,
        Yd,
        Nd,
        Xvd,
        Yddd,
        Nddd,
        Xuvd,
        Yud,
        Nud,
        Yuud,
        Nuud,
        Yvdd,
        Nvdd,
        Yvvd,
        Nvvd,
        Y0,
        N0,
        Y0u,
        N0u,
        Y0uu,
        N0uu,
    }
}

/// Length between perpendiculars (m) of the default Mariner.
pub const MARINER_LENGTH: f64 = 160.93;
/// Default nominal speed U0 = 15 knots (m/s).
pub const MARINER_U0_DEFAULT: f64 = 7.7175;

/// The Mariner model: its parameters and the prime-system inertia entries derived from them.
///
/// Dynamics (spec §4), with the source's internal rudder sign δᵢ = −δ and surge perturbation
/// u₁ = u_r − U0, relative velocities u_r = u − u_c, v_r = v − v_c (Fossen 1994 eq. 3.11):
///
/// $$U = \sqrt{u_r^2 + v_r^2},\quad u' = u_1/U,\ v' = v_r/U,\ r' = rL/U$$
/// $$\dot u_r = X'\,\tfrac{U^2}{L}/m_{11},\quad
///   \begin{bmatrix}\dot v_r\\ \dot r\,L/U^2\end{bmatrix}\tfrac{L}{U^2}
///   = \begin{bmatrix}m_{22}&m_{23}\\m_{32}&m_{33}\end{bmatrix}^{-1}\begin{bmatrix}Y'\\N'\end{bmatrix}$$
///
/// with m11 = m − X'_u̇, m22 = m − Y'_v̇, m23 = m x_G − Y'_ṙ, m32 = m x_G − N'_v̇, m33 = I_z − N'_ṙ
/// (spec §4.4), and for a current constant in NED, u̇ = u̇_r + r v_c, v̇ = v̇_r − r u_c
/// (environment.md §7.1). Kinematics use the velocity over ground: ẋ = u cos ψ − v sin ψ,
/// ẏ = u sin ψ + v cos ψ, ψ̇ = r. Rudder servo: δ̇ = δ_c − δ (T = 1 s) with |δ_c| ≤ `delta_max` and
/// |δ̇| ≤ `ddelta_max`, limits by the source's rule |x| ≥ max → sign(x) max.
///
/// Environmental forces `loads.tau` (X, Y, N) enter as prime forces X/(½ρL²U²), N/(½ρL³U²)
/// (`rho`, not in the source model).
///
/// Domain: the prime system divides by the speed through water U; U = 0 is out of the domain.
#[derive(Clone, Debug, PartialEq)]
pub struct Mariner {
    p: MarinerParams,
    c: MarinerCoef<f64>,
}

impl Default for Mariner {
    fn default() -> Self {
        Mariner::build(MarinerParams::default())
    }
}

impl Mariner {
    /// The default Mariner with nominal speed `u0` (m/s); the caller validates the range.
    pub fn new(u0: f64) -> Self {
        Mariner::build(MarinerParams { u0, ..MarinerParams::default() })
    }

    fn build(p: MarinerParams) -> Self {
        let m11 = p.m - p.Xudot;
        let m22 = p.m - p.Yvdot;
        let m23 = p.m * p.xG - p.Yrdot;
        let m32 = p.m * p.xG - p.Nvdot;
        let m33 = p.Iz - p.Nrdot;
        let det = m22 * m33 - m23 * m32;
        let c = MarinerCoef {
            m11,
            m22,
            m23,
            m32,
            m33,
            det,
            L: p.L,
            u0: p.u0,
            delta_max: p.delta_max,
            ddelta_max: p.ddelta_max,
            rho: p.rho,
            Xu: p.Xu,
            Xuu: p.Xuu,
            Yv: p.Yv,
            Nv: p.Nv,
            Xuuu: p.Xuuu,
            Yr: p.Yr,
            Nr: p.Nr,
            Xvv: p.Xvv,
            Yvvv: p.Yvvv,
            Nvvv: p.Nvvv,
            Xrr: p.Xrr,
            Yvvr: p.Yvvr,
            Nvvr: p.Nvvr,
            Xdd: p.Xdd,
            Yvu: p.Yvu,
            Nvu: p.Nvu,
            Xudd: p.Xudd,
            Yru: p.Yru,
            Nru: p.Nru,
            Xrv: p.Xrv,
            Yd: p.Yd,
            Nd: p.Nd,
            Xvd: p.Xvd,
            Yddd: p.Yddd,
            Nddd: p.Nddd,
            Xuvd: p.Xuvd,
            Yud: p.Yud,
            Nud: p.Nud,
            Yuud: p.Yuud,
            Nuud: p.Nuud,
            Yvdd: p.Yvdd,
            Nvdd: p.Nvdd,
            Yvvd: p.Yvvd,
            Nvvd: p.Nvvd,
            Y0: p.Y0,
            N0: p.N0,
            Y0u: p.Y0u,
            N0u: p.N0u,
            Y0uu: p.Y0uu,
            N0uu: p.N0uu,
        };
        Mariner { c, p }
    }

    /// Nominal speed U0 (m/s).
    pub fn u0(&self) -> f64 {
        self.p.u0
    }

    /// The source function in its native conventions: `x` = [u₁ v r x y ψ δᵢ] with u₁ the surge
    /// perturbation about U0 and δᵢ = −δ, `ui` the commanded rudder (positive to starboard).
    /// Returns (ẋ, U). Spec §4, §7 (MSS `mariner.m`).
    pub fn native_derivative(&self, x: &[f64; 7], ui: f64) -> ([f64; 7], f64) {
        let (xd, u) = relative_derivative(&self.c, x[0], x[1], x[2], x[6], ui, None);
        let (spsi, cpsi) = x[5].sin_cos();
        let ug = self.p.u0 + x[0];
        ([xd[0], xd[1], xd[2], cpsi * ug - spsi * x[1], spsi * ug + cpsi * x[1], x[2], xd[3]], u)
    }
}

/// Hydrodynamic part in native conventions from the relative surge perturbation `u1`, relative
/// sway `vr`, yaw rate `r`, internal rudder `di` and command `ui`; `tau` = [X Y N] (N, N·m) if
/// environmental forces act. Returns ([u̇_r, v̇_r, ṙ, δ̇ᵢ], U).
#[inline(always)]
fn relative_derivative<R: Real>(
    c: &MarinerCoef<R>,
    u1: R,
    vr: R,
    r: R,
    di: R,
    ui: R,
    tau: Option<[R; 3]>,
) -> ([R; 4], R) {
    let l = c.L;
    let big_u = ((c.u0 + u1) * (c.u0 + u1) + vr * vr).sqrt();

    // rudder command in the internal sign, amplitude limit, servo with rate limit
    let delta_c = ship_limit(-ui, c.delta_max);
    let delta_dot = ship_limit(delta_c - di, c.ddelta_max);

    let inv_u = big_u.lit(1.0) / big_u;
    let u = u1 * inv_u;
    let v = vr * inv_u;
    let rr = r * l * inv_u;
    let d = di;
    let (uu, vv, dd) = (u * u, v * v, d * d);

    // X', Y', N' of spec §4.5, terms grouped by common factors
    let mut xp = u * (c.Xu + u * (c.Xuu + c.Xuuu * u))
        + c.Xvv * vv
        + rr * (c.Xrr * rr + c.Xrv * v)
        + dd * (c.Xdd + c.Xudd * u)
        + v * d * (c.Xvd + c.Xuvd * u);
    let mut yp = v * (c.Yv + c.Yvu * u + c.Yvvv * vv + c.Yvvr * v * rr)
        + rr * (c.Yr + c.Yru * u)
        + d * (c.Yd + c.Yud * u + c.Yuud * uu + c.Yddd * dd + c.Yvdd * v * d + c.Yvvd * vv)
        + (c.Y0 + c.Y0u * u + c.Y0uu * uu);
    let mut np = v * (c.Nv + c.Nvu * u + c.Nvvv * vv + c.Nvvr * v * rr)
        + rr * (c.Nr + c.Nru * u)
        + d * (c.Nd + c.Nud * u + c.Nuud * uu + c.Nddd * dd + c.Nvdd * v * d + c.Nvvd * vv)
        + (c.N0 + c.N0u * u + c.N0uu * uu);
    if let Some(tau) = tau {
        let q = c.rho * 0.5 * l * l * big_u * big_u;
        xp = xp + tau[0] / q;
        yp = yp + tau[1] / q;
        np = np + tau[2] / (q * l);
    }

    // dimensional accelerations; the coupled sway-yaw inertia solved explicitly (spec §4.6–7)
    let u2l = big_u * big_u / l;
    let s = u2l / c.det;
    ([xp * (u2l / c.m11), (c.m33 * yp - c.m23 * np) * s, (-c.m32 * yp + c.m22 * np) * (s / l), delta_dot], big_u)
}

impl LaneForm<Mariner> for Mariner {
    const ACTIVE: bool = true;
    type Coef<R: Real> = MarinerCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Mariner]) -> MarinerCoef<Lanes<I>> {
        let mut c = [&models[0].c; 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = &m.c;
        }
        MarinerCoef::gather(isa, &c[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &MarinerCoef<R>,
        _t: f64,
        x: &RealVec<R, 7>,
        u: &RealVec<R, 1>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 7> {
        let (spsi, cpsi) = x[5].sin_cos();
        let (ur, vr, dc, tau) = match loads {
            None => (x[0], x[1], None, None),
            Some(l) => {
                let [uc, vc] = surface_current_body(spsi, cpsi, &l.current_ned);
                let dc = surface_current_rate(x[2], [uc, vc]);
                (x[0] - uc, x[1] - vc, Some(dc), Some([l.tau[0], l.tau[1], l.tau[5]]))
            }
        };
        let (d, _) = relative_derivative(c, ur - c.u0, vr, x[2], -x[6], u[0], tau);
        let (du, dv) = match dc {
            None => (d[0], d[1]),
            Some([duc, dvc]) => (d[0] + duc, d[1] + dvc),
        };
        RealVec([du, dv, d[2], cpsi * x[0] - spsi * x[1], spsi * x[0] + cpsi * x[1], x[2], -d[3]])
    }

    #[inline(always)]
    fn in_domain<R: Real>(_c: &MarinerCoef<R>, x: &RealVec<R, 7>, current_ned: &[R; 3]) -> R::Mask {
        // the prime system divides by the speed through water U (MSS has no guard, spec §8)
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, current_ned);
        !((x[0] - uc).eq(x[0].lit(0.0)) & (x[1] - vc).eq(x[0].lit(0.0)))
    }
}

impl Vessel for Mariner {
    type State = MarinerState;
    type Input = MarinerInput;

    type Params = MarinerParams;
    type Lanes = Mariner;

    fn from_params(p: &MarinerParams) -> CoreResult<Self> {
        check_all(p)?;
        let m = Mariner::build(p.clone());
        let (m11, det) = (m.c.m11, m.c.det);
        if m11 <= 0.0 || det <= 0.0 {
            return Err(CoreError::Parameter {
                key: "m".into(),
                message: format!(
                    "the prime inertia must be positive definite: m - Xudot = {m11}, det of the sway-yaw block = {det}"
                ),
            });
        }
        Ok(m)
    }

    fn params(&self) -> &MarinerParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let dmax = self.p.delta_max;
        VesselInfo::of(
            self,
            "mariner",
            "Mariner class cargo ship, 3-DOF nonlinear manoeuvring model (Chislett & Strøm-Tejsen 1965), L = 160.93 m, rudder servo 40 deg / 5 deg/s",
            vec![
                s("u", "m/s", "total surge speed over ground"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle (not wrapped)"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
            ],
            vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle, positive to starboard (limited to delta_max, rate ddelta_max)",
                limits: Some([-dmax, dmax]),
            }],
        )
        .with_rudder(0, Some(6))
        .with_ship(Some(self.p.L), Some(self.p.u0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &MarinerState, u: &MarinerInput, loads: &Loads) -> MarinerState {
        let l = RealLoads::of(loads);
        let d = <Mariner as LaneForm<Mariner>>::derivative(&self.c, t, &x.to_real(), &u.to_real(), l.as_ref());
        MarinerState::from_real(&d)
    }

    #[inline]
    fn eta(&self, x: &MarinerState) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &MarinerState) -> [f64; 6] {
        [x[0], x[1], 0.0, 0.0, 0.0, x[2]]
    }

    fn nominal_state(&self) -> MarinerState {
        MarinerState::from([self.p.u0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    }

    #[inline]
    fn check_domain(&self, x: &MarinerState, current_ned: &[f64; 3]) -> Result<(), String> {
        if <Mariner as LaneForm<Mariner>>::in_domain(&self.c, &x.to_real(), current_ned) {
            Ok(())
        } else {
            Err("speed through the water U = 0: the prime-system model divides by U".to_string())
        }
    }
}

impl Mariner {
    /// Public state from the native one: u = U0 + u₁, δ = −δᵢ.
    pub fn from_native(&self, x: &[f64; 7]) -> MarinerState {
        MarinerState::from([self.p.u0 + x[0], x[1], x[2], x[3], x[4], x[5], -x[6]])
    }

    /// Native state from the public one: u₁ = u − U0, δᵢ = −δ.
    pub fn to_native(&self, x: &MarinerState) -> [f64; 7] {
        [x[0] - self.p.u0, x[1], x[2], x[3], x[4], x[5], -x[6]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel_close(a: f64, b: f64, rel: f64) -> bool {
        crate::test_support::close_rel(a, b, rel, 1e-18)
    }

    /// Spec §9 spot checks, in native conventions (the source function) and in public conventions.
    fn check(x: [f64; 7], ui: f64, u0: f64, expect: [f64; 7], u_expect: f64) {
        let m = Mariner::new(u0);
        let (xd, big_u) = m.native_derivative(&x, ui);
        for i in 0..7 {
            assert!(rel_close(xd[i], expect[i], 1e-12), "native xdot[{i}] = {:e}, expected {:e}", xd[i], expect[i]);
        }
        assert!(rel_close(big_u, u_expect, 1e-12));
        // public conventions: u total, delta = -x7, derivative of delta = -xdot7
        let xp = m.from_native(&x);
        let d = m.derivative(0.0, &xp, &MarinerInput::from([ui]), &Loads::ZERO);
        let public = [expect[0], expect[1], expect[2], expect[3], expect[4], expect[5], -expect[6]];
        for i in 0..7 {
            assert!(rel_close(d[i], public[i], 1e-12), "public xdot[{i}] = {:e}, expected {:e}", d[i], public[i]);
        }
    }

    #[test]
    fn spot_check_1_rest() {
        check(
            [0.0; 7],
            0.0,
            MARINER_U0_DEFAULT,
            [0.0, -0.00088110909303860615, 8.1606032496635866e-05, 7.7175000000000002, 0.0, 0.0, -0.0],
            7.7175000000000002,
        );
    }

    #[test]
    fn spot_check_2_rate_limit() {
        check(
            [0.5, -0.3, 0.002, 100.0, -50.0, 0.3, 0.05],
            0.1,
            MARINER_U0_DEFAULT,
            [
                -0.0072018973610211649,
                0.0099117730048288877,
                -3.0543139458590457e-05,
                7.9391336613880688,
                2.1418363515018761,
                0.002,
                -0.087266462599716474,
            ],
            8.2229742946211388,
        );
    }

    #[test]
    fn spot_check_3_angle_and_rate_limit() {
        check(
            [-0.2, 0.1, -0.001, 0.0, 0.0, -1.0, -0.2],
            -0.8,
            5.0,
            [
                0.00046175199665400931,
                -0.0054280514320607948,
                0.00029237747858721551,
                2.6775981666478614,
                -3.9850304964910901,
                -0.001,
                0.087266462599716474,
            ],
            4.8010415536631212,
        );
    }

    #[test]
    fn spot_check_4_no_limits() {
        check(
            [0.3, 0.2, 0.001, 0.0, 0.0, 0.1, -0.01],
            0.005,
            MARINER_U0_DEFAULT,
            [
                -0.0034423512202772137,
                -0.012491973450562542,
                -0.00018910043824033165,
                7.9574792117872066,
                0.99941525102154982,
                0.001,
                0.0050000000000000001,
            ],
            8.0199941552347784,
        );
    }

    #[test]
    fn positive_rudder_turns_to_starboard() {
        let m = Mariner::default();
        let mut x = m.nominal_state();
        x[6] = 0.1; // rudder 0.1 rad to starboard
        let d_pos = m.derivative(0.0, &x, &MarinerInput::from([0.1]), &Loads::ZERO);
        x[6] = 0.0;
        let d_zero = m.derivative(0.0, &x, &MarinerInput::from([0.0]), &Loads::ZERO);
        assert!(d_pos[2] > d_zero[2], "positive rudder must increase r_dot");
    }

    #[test]
    fn zero_speed_is_out_of_domain() {
        let m = Mariner::default();
        let x = MarinerState::from([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(m.check_domain(&x, &[0.0; 3]).unwrap_err().contains("U = 0"));
        assert!(m.check_domain(&m.nominal_state(), &[0.0; 3]).is_ok());
    }
}
