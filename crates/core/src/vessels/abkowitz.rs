//! The Abkowitz model as data: a 3-DOF surge–sway–yaw manoeuvring model whose hydrodynamic
//! forces are Taylor series in the prime-system motion variables (Fossen 1994 §5.6.1, Abkowitz
//! 1964), extended by the propeller race and rudder-inflow terms Abkowitz (1980) identified from
//! the *Esso Osaka*'s full-scale trials (spec `abkowitz_esso_osaka.md`). The structure is code;
//! every coefficient is a named parameter, and the default set is the Esso Osaka's, so
//! [`Abkowitz::default`] is the same ship as [`super::EssoOsaka`] written in the prime form of the
//! spec's §3 (a second formulation: the two agree at round-off, which the tests check).
//!
//! Also here: the propeller race and the rudder inflow speed of Abkowitz (1980), shared by both.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::CoreResult;
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::SVector;

/// State `[u v r x y psi]` (m/s, m/s, rad/s, m, m, rad): total surge speed, sway speed, yaw rate,
/// north and east position, heading (not wrapped). The rudder and the shaft are inputs applied
/// directly (the source has no actuator dynamics).
pub type AbkowitzState = SVector<f64, 6>;
/// Input `[delta, n_rps]`: rudder angle (rad, positive turns to **starboard**; limited to
/// ±`delta_max`) and propeller speed (rev/s, limited to [0, `n_max`]).
pub type AbkowitzInput = SVector<f64, 2>;

const DEG: f64 = std::f64::consts::PI / 180.0;
/// One knot in m/s, as the source writes it.
pub(crate) const KNOT: f64 = 0.5144;

/// Induced axial velocity far behind the propeller disk (m/s), Abkowitz (1980) as in spec §4
/// step 2: u_A∞ = −(1 − w) u + √((1 − w)(1 − w) u² + (8/π) K_T (n d)²), with wake fraction `w`,
/// thrust coefficient `kt`, propeller diameter `d` (m), surge speed `u` (m/s) and `n` (rev/s).
#[inline(always)]
pub fn propeller_race<R: Real>(w: R, kt: R, d: R, u: R, n: R) -> R {
    let one_w = -w + 1.0;
    let nd = n * d;
    -(one_w * u) + (one_w * one_w * u * u + kt * (8.0 / std::f64::consts::PI) * nd * nd).sqrt()
}

/// Weighted mean flow speed over the rudder (m/s), spec §4 step 3:
/// c = √(((A_p/A_r)((1 − w) u + k u_A∞))² + ((A_r − A_p)/A_r)(1 − w)(1 − w) u²), with the
/// propeller disk area `ap` = π (d/2)² and the rudder area `ar` (m²), the race factor `k` and
/// `ua` = u_A∞ of [`propeller_race`].
#[inline(always)]
pub fn rudder_inflow<R: Real>(w: R, k: R, ap: R, ar: R, u: R, ua: R) -> R {
    let one_w = -w + 1.0;
    let race = ap / ar * (one_w * u + k * ua);
    (race * race + (ar - ap) / ar * one_w * one_w * u * u).sqrt()
}

/// Effective rudder angle (rad) exactly as the source writes it (spec §4 step 4, a quirk):
/// e = δ (v/c) + r L/(2c), with the rudder angle `delta` in the source's sense (positive to port).
#[inline(always)]
pub fn effective_rudder_angle<R: Real>(delta: R, v: R, r: R, c: R, l: R) -> R {
    delta * (v / c) + r * l / (c * 2.0)
}

/// `x` limited to [0, `max`] (NaN passes, so the state reports it).
#[inline(always)]
pub(crate) fn limit_ahead<R: Real>(x: R, max: R) -> R {
    let zero = x.lit(0.0);
    R::select(x.lt(zero), zero, R::select(max.lt(x), max, x))
}

crate::model_params! {
    /// Abkowitz model parameters: main data, propeller and rudder, the prime-system inertia and
    /// rigid-body data, and the Taylor-series coefficients of X′, Y′, N′ (the `Abkowitz`
    /// equation). Defaults: the Esso Osaka (Abkowitz 1980; spec §5), with the Taylor terms that
    /// ship does not have at 0. Prime system I: X′ = X/(½ρL²U²), N′ = N/(½ρL³U²), m′ = m/(½ρL³).
    pub struct AbkowitzParams {
        L: f64 = 325.00, "m", POSITIVE, "length between perpendiculars L";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
        S: f64 = 26319.8, "m^2", POSITIVE, "wetted surface S (of the resistance term CR S u^2)";
        Ar: f64 = 119.817, "m^2", POSITIVE, "rudder area A_r (larger than the propeller disk area pi d^2/4)";
        d: f64 = 9.10, "m", POSITIVE, "propeller diameter";
        w: f64 = 0.2, "-", [0.0, 0.99], "wake fraction w";
        KT: f64 = 0.59, "-", NON_NEGATIVE, "propeller thrust coefficient K_T of the race u_Ainf";
        k: f64 = 0.95, "-", NON_NEGATIVE, "race factor k of the rudder inflow c";
        u0: f64 = 8.0 * KNOT, "m/s", POSITIVE, "approach speed: the reference of c0 = c(u0, n0) and of du' = (u - u0)/U";
        n0: f64 = 0.68, "rev/s", NON_NEGATIVE, "approach shaft speed, the reference of c0";
        Umax: f64 = 16.0 * KNOT, "m/s", POSITIVE, "top speed of the identification: the identified range is u <= Umax; scales the rigid-body terms -m' (u/Umax) r'";
        m11: f64 = 0.0188, "-", POSITIVE, "(m - Xudot)'";
        m22: f64 = 0.0352, "-", POSITIVE, "(m - Yvdot)'";
        m23: f64 = 0.0181 * (10.30 / 325.0), "-", ANY, "(m xg - Yrdot)' (default m' xg' with Yrdot' = 0)";
        m32: f64 = 0.0181 * (10.30 / 325.0), "-", ANY, "(m xg - Nvdot)' (default m' xg' with Nvdot' = 0)";
        m33: f64 = 0.00222, "-", POSITIVE, "(Iz - Nrdot)'";
        m: f64 = 0.0181, "-", NON_NEGATIVE, "mass m' of the rigid-body terms m'(v'r' + xg' r'^2), -m'(u/Umax) r', -m' xg' (u/Umax) r'";
        xg: f64 = 10.30 / 325.0, "-", ANY, "centre of gravity xg' = x_G/L, forward of midship";
        rend1: f64 = -0.962e-5, "-", ANY, "propulsion and resistance polynomial: rend1 u'^2";
        rend2: f64 = -0.446e-5, "-", ANY, "rend2 (n L/U) u'";
        rend3: f64 = 0.0309e-5, "-", ANY, "rend3 (n L/U)^2";
        CR: f64 = 0.00226, "-", ANY, "resistance coefficient: -CR (S/L^2) u'^2";
        Xu: f64 = 0.0, "-", ANY, "Xu du' (du' = (u - u0)/U)";
        Xuu: f64 = 0.0, "-", ANY, "Xuu du'^2";
        Xuuu: f64 = 0.0, "-", ANY, "Xuuu du'^3";
        Xvv: f64 = -0.006, "-", ANY, "Xvv v'^2";
        Xrr: f64 = 0.00515, "-", ANY, "Xrr r'^2";
        Xvr: f64 = 0.0266 - 0.0181, "-", ANY, "Xvr v' r' (the Esso Osaka's (Xvr + m)' = 0.0266 less m')";
        Xvvrr: f64 = -0.00715, "-", ANY, "Xvvrr v'^2 r'^2";
        Xee: f64 = -0.00224, "-", ANY, "Xee c'^2 e^2 (c' = c/U, e the effective rudder angle)";
        Y0: f64 = 1.90e-6, "-", ANY, "Y0 (u_Ainf'/2)^2: the propeller's sway force";
        Yv: f64 = -0.0261, "-", ANY, "Yv v'";
        Yr: f64 = 0.00365, "-", ANY, "Yr r'";
        Yvvv: f64 = 0.0, "-", ANY, "Yvvv v'^3";
        Yvvr: f64 = 0.0, "-", ANY, "Yvvr v'^2 r'";
        Yvrr: f64 = -0.0450, "-", ANY, "Yvrr v' r'^2 (the Esso Osaka's Yrrv)";
        Yrrr: f64 = 0.0, "-", ANY, "Yrrr r'^3";
        Yd: f64 = 0.00508, "-", ANY, "Yd c'^2 delta (delta positive to port, as identified)";
        Ycv: f64 = 0.00508, "-", ANY, "Ycv (c' - c0') v' (the Esso Osaka: Yd)";
        Ycr: f64 = -0.00508 / 2.0, "-", ANY, "Ycr (c' - c0') r' (the Esso Osaka: -Yd/2)";
        Yeee: f64 = -0.00185, "-", ANY, "Yeee c'^2 e^3";
        N0: f64 = -0.00028, "-", ANY, "N0 (u_Ainf'/2)^2: the propeller's yaw moment";
        Nv: f64 = -0.0105, "-", ANY, "Nv v'";
        Nr: f64 = -0.00480, "-", ANY, "Nr r'";
        Nvvv: f64 = 0.0, "-", ANY, "Nvvv v'^3";
        Nvvr: f64 = 0.0, "-", ANY, "Nvvr v'^2 r'";
        Nvrr: f64 = 0.00611, "-", ANY, "Nvrr v' r'^2 (the Esso Osaka's Nrrv)";
        Nrrr: f64 = 0.0, "-", ANY, "Nrrr r'^3";
        Nd: f64 = -0.00283, "-", ANY, "Nd c'^2 delta";
        Ncv: f64 = 0.00283, "-", ANY, "Ncv (c' - c0') v' (the Esso Osaka: -Nd)";
        Ncr: f64 = -0.00283 / 2.0, "-", ANY, "Ncr (c' - c0') r' (the Esso Osaka: Nd/2)";
        Neee: f64 = 0.00116, "-", ANY, "Neee c'^2 e^3";
        delta_max: f64 = 35.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (the identified range, 35 deg)";
        n_max: f64 = 1.288, "rev/s", POSITIVE, "shaft speed limit (the Esso Osaka: its 16 kn shaft speed 1.28828 rev/s rounded down, so a ship at n_max stays inside u <= Umax)";
        n_nominal: f64 = 0.68, "rev/s", NON_NEGATIVE, "nominal shaft speed: the nominal input a new fleet holds";
    }
}

crate::lane_coefficients! {
    /// What the Abkowitz equations read: the parameters, the disk area A_p = π d²/4, S/L²,
    /// c0′ numerator c0 = c(u0, n0), ½ρL², the dimensional inertia M = diag-blocks of the prime
    /// values times ½ρL³, ½ρL⁴, ½ρL⁵, and det = M22 M33 − M32 M23.
    pub struct AbkowitzCoef {
        L, w, KT, d, k, Ap, Ar, c0, u0, Umax, sl2, hl2,
        m, xg, rend1, rend2, rend3, CR,
        Xu, Xuu, Xuuu, Xvv, Xrr, Xvr, Xvvrr, Xee,
        Y0, Yv, Yr, Yvvv, Yvvr, Yvrr, Yrrr, Yd, Ycv, Ycr, Yeee,
        N0, Nv, Nr, Nvvv, Nvvr, Nvrr, Nrrr, Nd, Ncv, Ncr, Neee,
        M11, M22, M23, M32, M33, det, delta_max, n_max,
    }
}

/// The Abkowitz model with its coefficient set as data (module docs).
///
/// Equations (prime system, spec §3–4): with U = √(u² + v²), u_A∞ and c from
/// [`propeller_race`] and [`rudder_inflow`], e = δ v/c + rL/(2c) (δ positive to port), and
/// u′ = u/U, v′ = v/U, r′ = rL/U, c′ = c/U, n′ = nL/U, a′ = u_A∞/U, Δc′ = (c − c0)/U,
/// Δu′ = (u − u0)/U, s = u/U_max:
///
/// ```text
/// X' = rend1 u'^2 + rend2 n'u' + rend3 n'^2 - CR (S/L^2) u'^2 + Xu du' + Xuu du'^2 + Xuuu du'^3
///      + Xvv v'^2 + Xrr r'^2 + Xvr v'r' + Xvvrr v'^2 r'^2 + Xee c'^2 e^2 + m'(v'r' + xg' r'^2)
/// Y' = Y0 (a'/2)^2 + Yv v' + Yr r' + Yvvv v'^3 + Yvvr v'^2 r' + Yvrr v'r'^2 + Yrrr r'^3
///      + Yd c'^2 delta + Ycv dc' v' + Ycr dc' r' + Yeee c'^2 e^3 - m' s r'
/// N' = (the same with N) - m' xg' s r'
/// ```
///
/// X = ½ρL²U² X′ + τ_X, Y = ½ρL²U² Y′ + τ_Y, N = ½ρL³U² N′ + τ_N (τ the environmental loads),
/// then M [u̇ v̇ ṙ]ᵀ = [X Y N]ᵀ with M = [[M11, 0, 0], [0, M22, M23], [0, M32, M33]].
/// Hydrodynamics use the velocity relative to the current; the kinematics the absolute one.
///
/// Conventions: the coefficients keep the identification's rudder sign (positive to port); the
/// public rudder is δ = −δ_source, so a positive input turns the ship to starboard.
///
/// Domain (spec §6): 0 < u_r ≤ U_max (U > 0 and c > 0 follow), the identified range.
#[derive(Clone, Debug, PartialEq)]
pub struct Abkowitz {
    p: AbkowitzParams,
    c: AbkowitzCoef<f64>,
}

impl Default for Abkowitz {
    fn default() -> Self {
        Abkowitz::build(AbkowitzParams::default())
    }
}

impl Abkowitz {
    fn build(p: AbkowitzParams) -> Self {
        let h = p.rho / 2.0;
        let l = p.L;
        let ap = std::f64::consts::PI * (p.d / 2.0) * (p.d / 2.0);
        let ua0 = propeller_race(p.w, p.KT, p.d, p.u0, p.n0);
        let c0 = rudder_inflow(p.w, p.k, ap, p.Ar, p.u0, ua0);
        let (m22, m23, m32, m33) =
            (p.m22 * h * l.powi(3), p.m23 * h * l.powi(4), p.m32 * h * l.powi(4), p.m33 * h * l.powi(5));
        let c = AbkowitzCoef {
            L: l,
            w: p.w,
            KT: p.KT,
            d: p.d,
            k: p.k,
            Ap: ap,
            Ar: p.Ar,
            c0,
            u0: p.u0,
            Umax: p.Umax,
            sl2: p.S / (l * l),
            hl2: h * l * l,
            m: p.m,
            xg: p.xg,
            rend1: p.rend1,
            rend2: p.rend2,
            rend3: p.rend3,
            CR: p.CR,
            Xu: p.Xu,
            Xuu: p.Xuu,
            Xuuu: p.Xuuu,
            Xvv: p.Xvv,
            Xrr: p.Xrr,
            Xvr: p.Xvr,
            Xvvrr: p.Xvvrr,
            Xee: p.Xee,
            Y0: p.Y0,
            Yv: p.Yv,
            Yr: p.Yr,
            Yvvv: p.Yvvv,
            Yvvr: p.Yvvr,
            Yvrr: p.Yvrr,
            Yrrr: p.Yrrr,
            Yd: p.Yd,
            Ycv: p.Ycv,
            Ycr: p.Ycr,
            Yeee: p.Yeee,
            N0: p.N0,
            Nv: p.Nv,
            Nr: p.Nr,
            Nvvv: p.Nvvv,
            Nvvr: p.Nvvr,
            Nvrr: p.Nvrr,
            Nrrr: p.Nrrr,
            Nd: p.Nd,
            Ncv: p.Ncv,
            Ncr: p.Ncr,
            Neee: p.Neee,
            M11: p.m11 * h * l.powi(3),
            M22: m22,
            M23: m23,
            M32: m32,
            M33: m33,
            det: m22 * m33 - m32 * m23,
            delta_max: p.delta_max,
            n_max: p.n_max,
        };
        Abkowitz { p, c }
    }

    /// c0 = c(u0, n0) (m/s), the rudder inflow at the approach condition.
    pub fn c0(&self) -> f64 {
        self.c.c0
    }
}

impl LaneForm<Abkowitz> for Abkowitz {
    const ACTIVE: bool = true;
    type Coef<R: Real> = AbkowitzCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> AbkowitzCoef<Lanes<I>> {
        AbkowitzCoef::gather_of(isa, models, |m| &m.c)
    }

    #[inline(always)]
    fn derivative<R: Real>(
        p: &AbkowitzCoef<R>,
        _t: f64,
        x: &RealVec<R, 6>,
        u_in: &RealVec<R, 2>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 6> {
        let (spsi, cpsi) = x[5].sin_cos();
        let zero = x[0].lit(0.0);
        let (uc, vc, duc, dvc, tau) = match loads {
            None => (zero, zero, zero, zero, [zero; 6]),
            Some(ld) => {
                let [uc, vc] = surface_current_body(spsi, cpsi, &ld.current_ned);
                let [duc, dvc] = surface_current_rate(x[2], [uc, vc]);
                (uc, vc, duc, dvc, ld.tau)
            }
        };
        let (u, v, r) = (x[0] - uc, x[1] - vc, x[2]);
        let delta = -ship_limit(u_in[0], p.delta_max); // the identification's sign: positive to port
        let n = limit_ahead(u_in[1], p.n_max);
        let l = p.L;

        let big_u = (u * u + v * v).sqrt();
        let ua = propeller_race(p.w, p.KT, p.d, u, n);
        let c = rudder_inflow(p.w, p.k, p.Ap, p.Ar, u, ua);
        let e = effective_rudder_angle(delta, v, r, c, l);

        let iu = big_u.lit(1.0) / big_u;
        let (up, vp, rp) = (u * iu, v * iu, r * l * iu);
        let (cp, np, ap) = (c * iu, n * l * iu, ua * iu * 0.5);
        let (dcp, du, s) = ((c - p.c0) * iu, (u - p.u0) * iu, u / p.Umax);
        let (cc, ee) = (cp * cp, e * e);
        let (vv, rr, vr) = (vp * vp, rp * rp, vp * rp);

        let xp = p.rend1 * up * up + p.rend2 * np * up + p.rend3 * np * np - p.CR * p.sl2 * up * up
            + du * (p.Xu + du * (p.Xuu + du * p.Xuuu))
            + p.Xvv * vv
            + p.Xrr * rr
            + p.Xvr * vr
            + p.Xvvrr * vv * rr
            + p.Xee * cc * ee
            + p.m * (vr + p.xg * rr);
        let yp = p.Y0 * ap * ap
            + p.Yv * vp
            + p.Yr * rp
            + p.Yvvv * vv * vp
            + p.Yvvr * vv * rp
            + p.Yvrr * vp * rr
            + p.Yrrr * rr * rp
            + p.Yd * cc * delta
            + p.Ycv * dcp * vp
            + p.Ycr * dcp * rp
            + p.Yeee * cc * ee * e
            - p.m * s * rp;
        let np_ = p.N0 * ap * ap
            + p.Nv * vp
            + p.Nr * rp
            + p.Nvvv * vv * vp
            + p.Nvvr * vv * rp
            + p.Nvrr * vp * rr
            + p.Nrrr * rr * rp
            + p.Nd * cc * delta
            + p.Ncv * dcp * vp
            + p.Ncr * dcp * rp
            + p.Neee * cc * ee * e
            - p.m * p.xg * s * rp;

        let q = p.hl2 * big_u * big_u;
        let (fx, fy, fn_) = (q * xp + tau[0], q * yp + tau[1], q * l * np_ + tau[5]);
        RealVec([
            fx / p.M11 + duc,
            (p.M33 * fy - p.M23 * fn_) / p.det + dvc,
            (p.M22 * fn_ - p.M32 * fy) / p.det,
            cpsi * x[0] - spsi * x[1],
            spsi * x[0] + cpsi * x[1],
            r,
        ])
    }

    /// 0 < u_r ≤ U_max.
    #[inline(always)]
    fn in_domain<R: Real>(p: &AbkowitzCoef<R>, x: &RealVec<R, 6>, current_ned: &[R; 3]) -> R::Mask {
        in_identified_range(p.Umax, x, current_ned)
    }
}

/// The rudder area must exceed the propeller disk area π d²/4 (the inflow c weights
/// (A_r − A_p)/A_r): a parameter error naming `Ar` otherwise.
pub(crate) fn check_rudder_area(ar: f64, d: f64) -> CoreResult<()> {
    let ap = std::f64::consts::PI * (d / 2.0) * (d / 2.0);
    if ar > ap {
        return Ok(());
    }
    Err(crate::error::CoreError::Parameter {
        key: "Ar".into(),
        message: format!(
            "value {ar} m^2: must be larger than the propeller disk area pi d^2/4 = {ap} m^2 (the inflow weights (Ar - Ap)/Ar)"
        ),
    })
}

/// Per lane: 0 < u_r ≤ U_max for the state `x` = [u v r x y ψ] in the current `current_ned`.
#[inline(always)]
pub(crate) fn in_identified_range<R: Real>(umax: R, x: &RealVec<R, 6>, current_ned: &[R; 3]) -> R::Mask {
    let (spsi, cpsi) = x[5].sin_cos();
    let [uc, _] = surface_current_body(spsi, cpsi, current_ned);
    let u = x[0] - uc;
    u.lit(0.0).lt(u) & u.le(umax)
}

/// The identified range 0 < u_r ≤ U_max (spec §6) of the state `x` = [u v r x y ψ] in the
/// current `current_ned` as a message, or `Ok`.
pub(crate) fn check_identified_range(x: &AbkowitzState, current_ned: &[f64; 3], umax: f64) -> Result<(), String> {
    let (spsi, cpsi) = x[5].sin_cos();
    let [uc, _] = surface_current_body(spsi, cpsi, current_ned);
    let u = x[0] - uc;
    if u > 0.0 && u <= umax {
        Ok(())
    } else {
        Err(format!(
            "surge speed through the water u_r = {u} m/s outside (0, Umax = {umax} m/s]: the model divides by U and c, and was identified for 0 < u <= Umax"
        ))
    }
}

/// η = [x, y, 0, 0, 0, ψ] and ν = [u, v, 0, 0, 0, r] of the state [u v r x y ψ].
#[inline]
pub(crate) fn pose(x: &AbkowitzState) -> ([f64; 6], [f64; 6]) {
    ([x[3], x[4], 0.0, 0.0, 0.0, x[5]], [x[0], x[1], 0.0, 0.0, 0.0, x[2]])
}

/// The state signals of the Abkowitz-type models.
pub(crate) fn abkowitz_states() -> Vec<Signal> {
    let s = |name, unit, description| Signal { name, unit, description, limits: None };
    vec![
        s("u", "m/s", "surge speed over ground (0 < u_r <= Umax)"),
        s("v", "m/s", "sway speed over ground"),
        s("r", "rad/s", "yaw rate"),
        s("x", "m", "north position"),
        s("y", "m", "east position"),
        s("psi", "rad", "yaw angle"),
    ]
}

/// The input signals of the Abkowitz-type models (rudder and shaft applied directly).
pub(crate) fn abkowitz_inputs(delta_max: f64, n_max: f64) -> Vec<Signal> {
    vec![
        Signal {
            name: "delta",
            unit: "rad",
            description: "rudder angle, positive to starboard, applied directly (saturated at delta_max)",
            limits: Some([-delta_max, delta_max]),
        },
        Signal {
            name: "n_rps",
            unit: "rev/s",
            description: "propeller speed, applied directly (saturated to [0, n_max]: no astern)",
            limits: Some([0.0, n_max]),
        },
    ]
}

impl Vessel for Abkowitz {
    type Lanes = Self;
    type State = AbkowitzState;
    type Input = AbkowitzInput;
    type Params = AbkowitzParams;

    fn from_params(p: &AbkowitzParams) -> CoreResult<Self> {
        check_all(p)?;
        check_rudder_area(p.Ar, p.d)?;
        Ok(Abkowitz::build(p.clone()))
    }

    fn params(&self) -> &AbkowitzParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        VesselInfo::of(
            self,
            "abkowitz",
            "Abkowitz-type 3-DOF manoeuvring model with user coefficients (Taylor series in the prime system, propeller race and rudder inflow of Abkowitz 1980); default: the Esso Osaka, L = 325 m",
            abkowitz_states(),
            abkowitz_inputs(self.p.delta_max, self.p.n_max),
        )
        .with_rudder(0, None)
        .with_shaft(1, None)
        .with_ship(Some(self.p.L), Some(self.p.u0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &AbkowitzState, u: &AbkowitzInput, loads: &Loads) -> AbkowitzState {
        let l = RealLoads::of(loads);
        AbkowitzState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.c,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &AbkowitzState) -> [f64; 6] {
        pose(x).0
    }

    #[inline]
    fn nu(&self, x: &AbkowitzState) -> [f64; 6] {
        pose(x).1
    }

    /// Straight ahead at the approach speed u0 (8 kn for the Esso Osaka).
    fn nominal_state(&self) -> AbkowitzState {
        AbkowitzState::from([self.p.u0, 0.0, 0.0, 0.0, 0.0, 0.0])
    }

    /// Rudder midships, shaft at `n_nominal`.
    fn nominal_input(&self) -> AbkowitzInput {
        AbkowitzInput::from([0.0, self.p.n_nominal])
    }

    #[inline]
    fn check_domain(&self, x: &AbkowitzState, current_ned: &[f64; 3]) -> Result<(), String> {
        check_identified_range(x, current_ned, self.p.Umax)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ParamSet;

    /// A coefficient the Esso Osaka does not have acts exactly as its term says: Yvvv v′³ adds
    /// ½ρL²U² Yvvv v′³ to Y, which the inverse inertia maps to v̇ and ṙ.
    #[test]
    fn a_taylor_coefficient_of_the_user_enters_as_its_term() {
        let base = Abkowitz::default();
        let mut p = AbkowitzParams::default();
        p.set("Yvvv", &[-0.3]).unwrap();
        p.set("Nrrr", &[0.002]).unwrap();
        let user = Abkowitz::from_params(&p).unwrap();
        let x = AbkowitzState::from([4.0, -0.8, -0.001, 0.0, 0.0, 1.2]);
        let u = AbkowitzInput::from([-0.0872664625997165, 0.68]);
        let (d0, d1) = (base.derivative(0.0, &x, &u, &Loads::ZERO), user.derivative(0.0, &x, &u, &Loads::ZERO));
        let c = &base.c;
        let big_u = (4.0f64 * 4.0 + 0.8 * 0.8).sqrt();
        let q = c.hl2 * big_u * big_u;
        let (vp, rp) = (-0.8 / big_u, -0.001 * 325.0 / big_u);
        let (dy, dn) = (q * -0.3 * vp.powi(3), q * 325.0 * 0.002 * rp.powi(3));
        let expect = [0.0, (c.M33 * dy - c.M23 * dn) / c.det, (c.M22 * dn - c.M32 * dy) / c.det];
        assert_eq!(d1[0], d0[0]);
        for i in 1..3 {
            let got = d1[i] - d0[i];
            assert!(((got - expect[i]) / expect[i]).abs() < 1e-9, "{i}: {got:e} vs {:e}", expect[i]);
        }
        assert_eq!(&d1.as_slice()[3..], &d0.as_slice()[3..]);
    }

    #[test]
    fn every_coefficient_is_a_named_parameter_and_bad_data_is_refused() {
        let names: Vec<_> = AbkowitzParams::decls().iter().map(|d| d.name).collect();
        for n in ["Xu", "Xuu", "Xuuu", "Yvvv", "Yvvr", "Yrrr", "Nvvv", "Nvvr", "Nrrr", "Ycv", "Ncr", "m", "xg"] {
            assert!(names.contains(&n), "{n}");
        }
        let e = Abkowitz::from_params(&AbkowitzParams { w: 1.5, ..AbkowitzParams::default() }).unwrap_err();
        assert!(e.to_string().contains('w'), "{e}");
        let e = Abkowitz::from_params(&AbkowitzParams { Ar: 10.0, ..AbkowitzParams::default() }).unwrap_err();
        assert!(e.to_string().contains("propeller disk area"), "{e}");
    }

    #[test]
    fn inflow_blocks_are_the_spec_values() {
        // spec §9.1 spot 4: u = 3.5, n = 0.68
        let ap = std::f64::consts::PI * (9.10f64 / 2.0) * (9.10 / 2.0);
        let ua = propeller_race(0.2, 0.59, 9.10, 3.5, 0.68);
        let c = rudder_inflow(0.2, 0.95, ap, 119.817, 3.5, ua);
        assert!(((ua - 5.2851581935168) / 5.2851581935168).abs() < 1e-12);
        assert!(((c - 4.64834313364238) / 4.64834313364238).abs() < 1e-12);
        let e = effective_rudder_angle(-0.610865238198015, -0.55, 0.0088, c, 325.0);
        assert!(((e - 0.379915128947271) / 0.379915128947271).abs() < 1e-12);
        assert_eq!(limit_ahead(-1.0, 2.0), 0.0);
        assert_eq!(limit_ahead(3.0, 2.0), 2.0);
        assert!(limit_ahead(f64::NAN, 2.0).is_nan());
    }
}
