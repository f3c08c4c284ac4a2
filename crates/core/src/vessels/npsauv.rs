//! NPS AUV II: 6-DOF nonlinear model with rudder, stern plane, two bow planes and propeller
//! states (Healey & Lienard 1993; MSS `npsauv.m`; spec `npsauv.md`). L = 5.3 m, 5443 kg.

use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, rzyx_rows};
use crate::lane_form::{mat3_vec, mat6_vec, rows6, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// State `[u v w p q r x y z phi theta psi delta_r delta_s delta_bp delta_bs n_rpm]`; δ_r
/// positive turns to **starboard** (the source's rudder has the opposite sign).
pub type NpsAuvState = SVector<f64, 17>;
/// Input `[delta_r_c, delta_s_c, delta_bp_c, delta_bs_c, n_c_rpm]` (rad, rpm); rudder positive to
/// starboard, stern plane positive: up and nose down.
pub type NpsAuvInput = SVector<f64, 5>;

const DEG: f64 = std::f64::consts::PI / 180.0;

crate::model_params! {
    /// NPS AUV II parameters (spec §5, §6): vehicle data and the prime-scaled derivatives exactly
    /// as in the source, actuator limits, the option of spec §8 and the nominal state.
    pub struct NpsAuvParams {
        L: f64 = 5.3, "m", POSITIVE, "length L";
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
        W: f64 = 53400.0, "N", POSITIVE, "weight W";
        B: f64 = 53400.0, "N", NON_NEGATIVE, "buoyancy B";
        xG: f64 = 0.0, "m", ANY, "CG x from the origin (CB)";
        yG: f64 = 0.0, "m", ANY, "CG y";
        zG: f64 = 0.061, "m", ANY, "CG z (below the CB)";
        Ix: f64 = 2038.0, "kg m^2", POSITIVE, "roll inertia";
        Iy: f64 = 13587.0, "kg m^2", POSITIVE, "pitch inertia";
        Iz: f64 = 13587.0, "kg m^2", POSITIVE, "yaw inertia";
        Ixy: f64 = -13.58, "kg m^2", ANY, "product of inertia I_xy";
        Iyz: f64 = -13.58, "kg m^2", ANY, "product of inertia I_yz";
        Ixz: f64 = -13.58, "kg m^2", ANY, "product of inertia I_xz";
        Cdy: f64 = 0.5, "-", NON_NEGATIVE, "cross-flow drag coefficient, sway";
        Cdz: f64 = 0.6, "-", NON_NEGATIVE, "cross-flow drag coefficient, heave";
        Hx: f64 = 0.53, "m", NON_NEGATIVE, "cross-flow strip height (sway)";
        Bx: f64 = 0.53, "m", NON_NEGATIVE, "cross-flow strip breadth (heave)";
        T_act: f64 = 0.1, "s", POSITIVE, "actuator time constant (fins and propeller)";
        Cd0: f64 = 0.00385, "-", ANY, "surge drag coefficient of the propulsion term X_prop = Cd0 (|prop| prop - 1)";
        K_prop_n: f64 = 0.012, "-", ANY, "propeller ratio prop = K_prop_n n_p / u (n_p in rad/s)";
        Ct_k: f64 = 0.008, "-", ANY, "thrust loading C_t = Ct_k L^2 |prop| prop / 2";
        Xpp: f64 = 7.0e-3, "-", ANY, "hydrodynamic derivative Xpp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xqq: f64 = -1.5e-2, "-", ANY, "hydrodynamic derivative Xqq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xrr: f64 = 4.0e-3, "-", ANY, "hydrodynamic derivative Xrr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xpr: f64 = 7.5e-4, "-", ANY, "hydrodynamic derivative Xpr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xudot: f64 = -7.6e-3, "-", ANY, "hydrodynamic derivative Xudot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xwq: f64 = -2.0e-1, "-", ANY, "hydrodynamic derivative Xwq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xvp: f64 = -3.0e-3, "-", ANY, "hydrodynamic derivative Xvp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xvr: f64 = 2.0e-2, "-", ANY, "hydrodynamic derivative Xvr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xqds: f64 = 2.5e-2, "-", ANY, "hydrodynamic derivative Xqds (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xqdb2: f64 = -1.3e-3, "-", ANY, "hydrodynamic derivative Xqdb2 (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xrdr: f64 = -1.0e-3, "-", ANY, "hydrodynamic derivative Xrdr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xvv: f64 = 5.3e-2, "-", ANY, "hydrodynamic derivative Xvv (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xww: f64 = 1.7e-1, "-", ANY, "hydrodynamic derivative Xww (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xvdr: f64 = 1.7e-3, "-", ANY, "hydrodynamic derivative Xvdr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xwds: f64 = 4.6e-2, "-", ANY, "hydrodynamic derivative Xwds (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xwdb2: f64 = 0.5e-2, "-", ANY, "hydrodynamic derivative Xwdb2 (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xdsds: f64 = -1.0e-2, "-", ANY, "hydrodynamic derivative Xdsds (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xdrdr: f64 = -1.0e-2, "-", ANY, "hydrodynamic derivative Xdrdr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xqdsn: f64 = 2.0e-3, "-", ANY, "hydrodynamic derivative Xqdsn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xwdsn: f64 = 3.5e-3, "-", ANY, "hydrodynamic derivative Xwdsn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Xdsdsn: f64 = -1.6e-3, "-", ANY, "hydrodynamic derivative Xdsdsn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Ypdot: f64 = 1.2e-4, "-", ANY, "hydrodynamic derivative Ypdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yrdot: f64 = 1.2e-3, "-", ANY, "hydrodynamic derivative Yrdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Ypq: f64 = 4.0e-3, "-", ANY, "hydrodynamic derivative Ypq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yqr: f64 = -6.5e-3, "-", ANY, "hydrodynamic derivative Yqr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yvdot: f64 = -5.5e-2, "-", ANY, "hydrodynamic derivative Yvdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yp: f64 = 3.0e-3, "-", ANY, "hydrodynamic derivative Yp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yr: f64 = 3.0e-2, "-", ANY, "hydrodynamic derivative Yr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yvq: f64 = 2.4e-2, "-", ANY, "hydrodynamic derivative Yvq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Ywp: f64 = 2.3e-1, "-", ANY, "hydrodynamic derivative Ywp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Ywr: f64 = -1.9e-2, "-", ANY, "hydrodynamic derivative Ywr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yv: f64 = -1.0e-1, "-", ANY, "hydrodynamic derivative Yv (prime; d: fin deflection, n: thrust-loading eps terms)";
        Yvw: f64 = 6.8e-2, "-", ANY, "hydrodynamic derivative Yvw (prime; d: fin deflection, n: thrust-loading eps terms)";
        Ydr: f64 = 2.7e-2, "-", ANY, "hydrodynamic derivative Ydr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zqdot: f64 = -6.8e-3, "-", ANY, "hydrodynamic derivative Zqdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zpp: f64 = 1.3e-4, "-", ANY, "hydrodynamic derivative Zpp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zpr: f64 = 6.7e-3, "-", ANY, "hydrodynamic derivative Zpr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zrr: f64 = -7.4e-3, "-", ANY, "hydrodynamic derivative Zrr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zwdot: f64 = -2.4e-1, "-", ANY, "hydrodynamic derivative Zwdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zq: f64 = -1.4e-1, "-", ANY, "hydrodynamic derivative Zq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zvp: f64 = -4.8e-2, "-", ANY, "hydrodynamic derivative Zvp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zvr: f64 = 4.5e-2, "-", ANY, "hydrodynamic derivative Zvr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zw: f64 = -3.0e-1, "-", ANY, "hydrodynamic derivative Zw (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zvv: f64 = -6.8e-2, "-", ANY, "hydrodynamic derivative Zvv (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zds: f64 = -7.3e-2, "-", ANY, "hydrodynamic derivative Zds (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zdb2: f64 = -1.3e-2, "-", ANY, "hydrodynamic derivative Zdb2 (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zqn: f64 = -2.9e-3, "-", ANY, "hydrodynamic derivative Zqn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zwn: f64 = -5.1e-3, "-", ANY, "hydrodynamic derivative Zwn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Zdsn: f64 = -1.0e-2, "-", ANY, "hydrodynamic derivative Zdsn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kpdot: f64 = -1.0e-3, "-", ANY, "hydrodynamic derivative Kpdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Krdot: f64 = -3.4e-5, "-", ANY, "hydrodynamic derivative Krdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kpq: f64 = -6.9e-5, "-", ANY, "hydrodynamic derivative Kpq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kqr: f64 = 1.7e-2, "-", ANY, "hydrodynamic derivative Kqr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kvdot: f64 = 1.2e-4, "-", ANY, "hydrodynamic derivative Kvdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kp: f64 = -1.1e-2, "-", ANY, "hydrodynamic derivative Kp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kr: f64 = -8.4e-4, "-", ANY, "hydrodynamic derivative Kr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kvq: f64 = -5.1e-3, "-", ANY, "hydrodynamic derivative Kvq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kwp: f64 = -1.3e-4, "-", ANY, "hydrodynamic derivative Kwp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kwr: f64 = 1.4e-2, "-", ANY, "hydrodynamic derivative Kwr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kv: f64 = 3.1e-3, "-", ANY, "hydrodynamic derivative Kv (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kvw: f64 = -1.9e-1, "-", ANY, "hydrodynamic derivative Kvw (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kdb2: f64 = 0.0, "-", ANY, "hydrodynamic derivative Kdb2 (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kpn: f64 = -5.7e-4, "-", ANY, "hydrodynamic derivative Kpn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Kprop: f64 = 0.0, "-", ANY, "hydrodynamic derivative Kprop (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mqdot: f64 = -1.7e-2, "-", ANY, "hydrodynamic derivative Mqdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mpp: f64 = 5.3e-5, "-", ANY, "hydrodynamic derivative Mpp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mpr: f64 = 5.0e-3, "-", ANY, "hydrodynamic derivative Mpr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mrr: f64 = 2.9e-3, "-", ANY, "hydrodynamic derivative Mrr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mwdot: f64 = -6.8e-3, "-", ANY, "hydrodynamic derivative Mwdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Muq: f64 = -6.8e-2, "-", ANY, "hydrodynamic derivative Muq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mvp: f64 = 1.2e-3, "-", ANY, "hydrodynamic derivative Mvp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mvr: f64 = 1.7e-2, "-", ANY, "hydrodynamic derivative Mvr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Muw: f64 = 1.0e-1, "-", ANY, "hydrodynamic derivative Muw (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mvv: f64 = -2.6e-2, "-", ANY, "hydrodynamic derivative Mvv (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mds: f64 = -4.1e-2, "-", ANY, "hydrodynamic derivative Mds (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mdb2: f64 = 3.5e-3, "-", ANY, "hydrodynamic derivative Mdb2 (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mqn: f64 = -1.6e-3, "-", ANY, "hydrodynamic derivative Mqn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mwn: f64 = -2.9e-3, "-", ANY, "hydrodynamic derivative Mwn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Mdsn: f64 = -5.2e-3, "-", ANY, "hydrodynamic derivative Mdsn (prime; d: fin deflection, n: thrust-loading eps terms)";
        Npdot: f64 = -3.4e-5, "-", ANY, "hydrodynamic derivative Npdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nrdot: f64 = -3.4e-3, "-", ANY, "hydrodynamic derivative Nrdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Npq: f64 = -2.1e-2, "-", ANY, "hydrodynamic derivative Npq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nqr: f64 = 2.7e-3, "-", ANY, "hydrodynamic derivative Nqr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nvdot: f64 = 1.2e-3, "-", ANY, "hydrodynamic derivative Nvdot (prime; d: fin deflection, n: thrust-loading eps terms)";
        Np: f64 = -8.4e-4, "-", ANY, "hydrodynamic derivative Np (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nr: f64 = -1.6e-2, "-", ANY, "hydrodynamic derivative Nr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nvq: f64 = -1.0e-2, "-", ANY, "hydrodynamic derivative Nvq (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nwp: f64 = -1.7e-2, "-", ANY, "hydrodynamic derivative Nwp (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nwr: f64 = 7.4e-3, "-", ANY, "hydrodynamic derivative Nwr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nv: f64 = -7.4e-3, "-", ANY, "hydrodynamic derivative Nv (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nvw: f64 = -2.7e-2, "-", ANY, "hydrodynamic derivative Nvw (prime; d: fin deflection, n: thrust-loading eps terms)";
        Ndr: f64 = -1.3e-2, "-", ANY, "hydrodynamic derivative Ndr (prime; d: fin deflection, n: thrust-loading eps terms)";
        Nprop: f64 = 0.0, "-", ANY, "hydrodynamic derivative Nprop (prime; d: fin deflection, n: thrust-loading eps terms)";
        delta_max: f64 = 20.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "limit of the actual rudder, stern and bow planes (20 deg)";
        n_max: f64 = 1500.0, "rpm", POSITIVE, "limit of the actual propeller speed";
        corrected_crossflow: bool = false, "0/1", FLAG, "1: pitch cross-flow moment from the strip heave velocity w - x q; 0 (default): the source's w + x q";
        u_nominal: f64 = 0.4 * std::f64::consts::PI, "m/s", POSITIVE, "nominal surge speed (the reference run's start)";
        n_nominal: f64 = 1000.0, "rpm", ANY, "nominal propeller speed: the nominal state and the command a new fleet holds";
    }
}

/// The NPS AUV II (spec §4): prime-scaled derivatives, first-order actuators (T = 0.1 s, states
/// clipped to ±20°, ±1500 rpm), propulsion with thrust-loading factor ε, a model-specific strip
/// cross-flow drag (11 stations; the pitch sum's "+ x q" sign kept), restoring by `gvect`.
///
/// Conventions: vesselsim's rudder δ_r = −δ_r,source (state and command), so positive δ_r turns to
/// starboard. Domain: u > 0 (the propeller ratio divides by u: reversing is outside the model) and
/// C_t ≥ −1 (√(C_t + 1) is complex beyond, where the source returns complex values); inside a step
/// the radicand is clamped at 0, and a state outside is marked diverged with that reason.
#[derive(Clone, Debug, PartialEq)]
pub struct NpsAuv {
    c: NpsAuvParams,
    minv: Matrix6<f64>,
    m: Matrix6<f64>,
    /// Use the strip heave velocity w_r − x q also in the pitch-moment sum (the source writes
    /// w_r + x q there, inconsistent with its heave sum); off by default to match the source.
    corrected_crossflow: bool,
    /// What the equations read (built with the model).
    coef: NpsAuvCoef<f64>,
}

crate::lane_coefficients! {
    /// What the NPS AUV's equations read: the parameters by their names, the scale factors
    /// r_n = ρLⁿ/2, the mass W/g and m' = m/r₃, the thrust-loading denominator √(C_t1 + 1) − 1 + ε
    /// and `corrected` (1: the corrected cross-flow pitch moment, else 0).
    pub struct NpsAuvCoef {
        B, Bx, Cd0, Cdy, Cdz, Ct_k, Hx, Ix, Ixy, Ixz,
        Iy, Iyz, Iz, K_prop_n, Kdb2, Kp, Kpn, Kpq, Kprop, Kqr,
        Kr, Kv, Kvq, Kvw, Kwp, Kwr, L, Mdb2, Mds, Mdsn,
        Mpp, Mpr, Mqn, Mrr, Muq, Muw, Mvp, Mvr, Mvv, Mwn,
        Ndr, Np, Npq, Nprop, Nqr, Nr, Nv, Nvq, Nvw, Nwp,
        Nwr, T_act, W, Xdrdr, Xdsds, Xdsdsn, Xpp, Xpr, Xqdb2, Xqds,
        Xqdsn, Xqq, Xrdr, Xrr, Xvdr, Xvp, Xvr, Xvv, Xwdb2, Xwds,
        Xwdsn, Xwq, Xww, Ydr, Yp, Ypq, Yqr, Yr, Yv, Yvq,
        Yvw, Ywp, Ywr, Zdb2, Zds, Zdsn, Zpp, Zpr, Zq, Zqn,
        Zrr, Zvp, Zvr, Zvv, Zw, Zwn, delta_max, g, n_max, rho,
        xG, yG, zG,
        r2, r3, r4, r5, mass, mp, ct1_den, corrected;
        minv[36]
    }
}

impl Default for NpsAuv {
    fn default() -> Self {
        Self::new()
    }
}

/// ρ Lⁿ / 2.
fn r_n(c: &NpsAuvParams, n: i32) -> f64 {
    c.rho * c.L.powi(n) / 2.0
}

impl NpsAuv {
    /// The model with the source's coefficients.
    pub fn new() -> Self {
        NpsAuv::build(NpsAuvParams::default()).unwrap_or_else(|| unreachable!("the source's M is invertible"))
    }

    fn build(c: NpsAuvParams) -> Option<Self> {
        let mass = c.W / c.g;
        let ig = Matrix3::new(c.Ix, -c.Ixy, -c.Ixz, -c.Ixy, c.Iy, -c.Iyz, -c.Ixz, -c.Iyz, c.Iz);
        let s = crate::kinematics::skew(&Vector3::new(c.xG, c.yG, c.zG));
        let mut mrb = Matrix6::zeros();
        mrb.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mass));
        mrb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * mass));
        mrb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * mass));
        mrb.fixed_view_mut::<3, 3>(3, 3).copy_from(&ig);
        let mut a = Matrix6::zeros();
        a[(0, 0)] = c.Xudot;
        a[(1, 1)] = c.Yvdot;
        a[(1, 3)] = c.Ypdot;
        a[(1, 5)] = c.Yrdot;
        a[(2, 2)] = c.Zwdot;
        a[(2, 4)] = c.Zqdot;
        a[(3, 1)] = c.Kvdot;
        a[(3, 3)] = c.Kpdot;
        a[(3, 5)] = c.Krdot;
        a[(4, 2)] = c.Mwdot;
        a[(4, 4)] = c.Mqdot;
        a[(5, 1)] = c.Nvdot;
        a[(5, 3)] = c.Npdot;
        a[(5, 5)] = c.Nrdot;
        let tinv = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, c.L, c.L, c.L));
        let ma = -(tinv * a * tinv) * r_n(&c, 3);
        let m = mrb + ma;
        let mut auv = NpsAuv {
            minv: m.try_inverse()?,
            m,
            corrected_crossflow: c.corrected_crossflow,
            c,
            coef: NpsAuvCoef::zeroed(),
        };
        auv.coef = auv.lane_coef();
        Some(auv)
    }

    /// Mass matrix M.
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m
    }

    /// The source function in native conventions (rudder positive to port) with current
    /// arguments V_c (m/s), β_c (rad), w_c (m/s).
    pub fn native_derivative(&self, x: &[f64; 17], ui: [f64; 5], v_c: f64, beta_c: f64, w_c: f64) -> [f64; 17] {
        let psi = x[11];
        let cur = [v_c * (beta_c - psi).cos(), v_c * (beta_c - psi).sin(), w_c];
        let d = native(&self.coef, &RealVec(*x), &RealVec(ui), cur, [0.0; 6]);
        d.0
    }

    fn lane_coef(&self) -> NpsAuvCoef<f64> {
        let c = &self.c;
        let eps_p = 1e-10;
        let ct1 = c.Ct_k * c.L * c.L / 2.0;
        let mass = c.W / c.g;
        NpsAuvCoef {
            B: c.B,
            Bx: c.Bx,
            Cd0: c.Cd0,
            Cdy: c.Cdy,
            Cdz: c.Cdz,
            Ct_k: c.Ct_k,
            Hx: c.Hx,
            Ix: c.Ix,
            Ixy: c.Ixy,
            Ixz: c.Ixz,
            Iy: c.Iy,
            Iyz: c.Iyz,
            Iz: c.Iz,
            K_prop_n: c.K_prop_n,
            Kdb2: c.Kdb2,
            Kp: c.Kp,
            Kpn: c.Kpn,
            Kpq: c.Kpq,
            Kprop: c.Kprop,
            Kqr: c.Kqr,
            Kr: c.Kr,
            Kv: c.Kv,
            Kvq: c.Kvq,
            Kvw: c.Kvw,
            Kwp: c.Kwp,
            Kwr: c.Kwr,
            L: c.L,
            Mdb2: c.Mdb2,
            Mds: c.Mds,
            Mdsn: c.Mdsn,
            Mpp: c.Mpp,
            Mpr: c.Mpr,
            Mqn: c.Mqn,
            Mrr: c.Mrr,
            Muq: c.Muq,
            Muw: c.Muw,
            Mvp: c.Mvp,
            Mvr: c.Mvr,
            Mvv: c.Mvv,
            Mwn: c.Mwn,
            Ndr: c.Ndr,
            Np: c.Np,
            Npq: c.Npq,
            Nprop: c.Nprop,
            Nqr: c.Nqr,
            Nr: c.Nr,
            Nv: c.Nv,
            Nvq: c.Nvq,
            Nvw: c.Nvw,
            Nwp: c.Nwp,
            Nwr: c.Nwr,
            T_act: c.T_act,
            W: c.W,
            Xdrdr: c.Xdrdr,
            Xdsds: c.Xdsds,
            Xdsdsn: c.Xdsdsn,
            Xpp: c.Xpp,
            Xpr: c.Xpr,
            Xqdb2: c.Xqdb2,
            Xqds: c.Xqds,
            Xqdsn: c.Xqdsn,
            Xqq: c.Xqq,
            Xrdr: c.Xrdr,
            Xrr: c.Xrr,
            Xvdr: c.Xvdr,
            Xvp: c.Xvp,
            Xvr: c.Xvr,
            Xvv: c.Xvv,
            Xwdb2: c.Xwdb2,
            Xwds: c.Xwds,
            Xwdsn: c.Xwdsn,
            Xwq: c.Xwq,
            Xww: c.Xww,
            Ydr: c.Ydr,
            Yp: c.Yp,
            Ypq: c.Ypq,
            Yqr: c.Yqr,
            Yr: c.Yr,
            Yv: c.Yv,
            Yvq: c.Yvq,
            Yvw: c.Yvw,
            Ywp: c.Ywp,
            Ywr: c.Ywr,
            Zdb2: c.Zdb2,
            Zds: c.Zds,
            Zdsn: c.Zdsn,
            Zpp: c.Zpp,
            Zpr: c.Zpr,
            Zq: c.Zq,
            Zqn: c.Zqn,
            Zrr: c.Zrr,
            Zvp: c.Zvp,
            Zvr: c.Zvr,
            Zvv: c.Zvv,
            Zw: c.Zw,
            Zwn: c.Zwn,
            delta_max: c.delta_max,
            g: c.g,
            n_max: c.n_max,
            rho: c.rho,
            xG: c.xG,
            yG: c.yG,
            zG: c.zG,
            r2: r_n(c, 2),
            r3: r_n(c, 3),
            r4: r_n(c, 4),
            r5: r_n(c, 5),
            mass,
            mp: mass / r_n(c, 3),
            ct1_den: (ct1 + 1.0).sqrt() - 1.0 + eps_p,
            corrected: if self.corrected_crossflow { 1.0 } else { 0.0 },
            minv: rows6(&self.minv),
        }
    }
}

/// The source function (native conventions: rudder positive to port) over [`Real`]: ν̇, η̇ and the
/// actuator rates with the current (u_c, v_c, w_c) in {b} (m/s) and the environmental forces
/// `tau_env` (spec §4).
#[inline(always)]
#[allow(non_snake_case)]
fn native<R: Real>(
    c: &NpsAuvCoef<R>,
    x: &RealVec<R, 17>,
    ui: &RealVec<R, 5>,
    cur: [R; 3],
    tau_env: [R; 6],
) -> RealVec<R, 17> {
    let max_u = [c.delta_max, c.delta_max, c.delta_max, c.delta_max, c.n_max];
    let (u, v, w, p, q, r) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let (phi, theta, psi) = (x[9], x[10], x[11]);
    let [uc, vc, wc] = cur;
    let (ur, vr, wr) = (u - uc, v - vc, w - wc);
    let zero = u.lit(0.0);
    // actuators: clipped states, first-order lags
    let mut ua = [zero; 5];
    let mut udot = [zero; 5];
    for i in 0..5 {
        let lo = R::select(x[12 + i].lt(-max_u[i]), -max_u[i], x[12 + i]);
        ua[i] = R::select(max_u[i].lt(lo), max_u[i], lo);
        udot[i] = (ui[i] - ua[i]) / c.T_act;
    }
    let (dr, ds, dbp, dbs) = (ua[0], ua[1], ua[2], ua[3]);
    let n_p = ua[4] / 60.0 * 2.0 * std::f64::consts::PI;
    let (r2, r3, r4, r5) = (c.r2, c.r3, c.r4, c.r5);
    let (mass, mp) = (c.mass, c.mp);
    // propulsion
    let eps_p = 1e-10;
    let prop = c.K_prop_n * n_p / (u + eps_p);
    let xprop = c.Cd0 * (prop.abs() * prop - 1.0);
    let ct = c.Ct_k * c.L * c.L * prop.abs() * prop / 2.0;
    let eps = (sgn(n_p) / sgn(u + eps_p)) * ((ct + 1.0).max(zero).sqrt() - 1.0) / c.ct1_den - 1.0;
    // control forces
    let tau1 = r3 * (c.Xrdr * ur * r * dr + (c.Xqds * ds + c.Xqdb2 * dbp + c.Xqdb2 * dbs) * ur * q)
        + r2 * (c.Xvdr * ur * vr * dr
            + (c.Xwds * ds + c.Xwdb2 * dbs + c.Xwdb2 * dbp) * ur * wr
            + (c.Xdsds * ds * ds + c.Xdrdr * dr * dr) * ur * ur)
        + r3 * c.Xqdsn * ur * q * ds * eps
        + r2 * (c.Xwdsn * ur * wr * ds + c.Xdsdsn * ur * ur * ds * ds) * eps
        + r2 * ur * ur * xprop;
    let tau2 = r2 * c.Ydr * ur * ur * dr;
    let tau3 = r2 * ur * ur * (c.Zds * ds + c.Zdb2 * dbs + c.Zdb2 * dbp)
        + r3 * c.Zqn * ur * q * eps
        + r2 * (c.Zwn * ur * wr + c.Zdsn * ur * ur * ds) * eps;
    let tau4 = r4 * c.Kpn * ur * p * eps + r3 * ur * ur * ur * c.Kprop + r3 * ur * ur * (c.Kdb2 * dbp + c.Kdb2 * dbs);
    let tau5 = r4 * c.Mqn * ur * q * eps
        + r3 * (c.Mwn * wr * ur + c.Mdsn * ur * ur * ds) * eps
        + r3 * ur * ur * (c.Mds * ds + c.Mdb2 * dbp + c.Mdb2 * dbs);
    let tau6 = r3 * ur * ur * c.Nprop + r3 * ur * ur * c.Ndr * dr;
    // cross-flow drag (11 stations)
    let dxl = c.L / 10.0;
    let corrected = zero.lit(0.5).lt(c.corrected);
    let (mut cy, mut cz, mut cm, mut cn) = (zero, zero, zero, zero);
    for k in 0..=10 {
        let xl = (-c.L) / 2.0 + dxl * k as f64;
        let a = vr + xl * r;
        let b = wr - xl * q;
        let ucf = (a * a + b * b).sqrt() + 1e-6;
        let d = c.Cdy * c.Hx * a * a + c.Cdz * c.Bx * b * b;
        cy = cy + dxl * d * a / ucf;
        cz = cz + dxl * d * b / ucf;
        // the moment of the strip heave forces is M = -x Z: with Z ∝ -b this is Cm ∝ -b x
        let w_pitch = R::select(corrected, -b, wr + xl * q);
        cm = cm + dxl * d * w_pitch / ucf * xl;
        cn = cn + dxl * d * a / ucf * xl;
    }
    let half_rho = c.rho / 2.0;
    // restoring −g(η) (gvect with the CB at the origin)
    let (sth, cth) = theta.sin_cos();
    let (sphi, cphi) = phi.sin_cos();
    let (wb, bb) = (c.W, c.B);
    let (xg, yg, zg) = (c.xG, c.yG, c.zG);
    let hs = [
        -((wb - bb) * sth),
        -(-(wb - bb) * cth * sphi),
        -(-(wb - bb) * cth * cphi),
        -(-(yg * wb) * cth * cphi + zg * wb * cth * sphi),
        -(zg * wb * sth + xg * wb * cth * cphi),
        -(-(xg * wb) * cth * sphi - yg * wb * sth),
    ];
    // hydrodynamic and rigid-body velocity terms
    let xh = r2 * (c.Xvv * vr * vr + c.Xww * wr * wr)
        + r3 * ((mp + c.Xvr) * vr * r + (c.Xwq - mp) * wr * q + c.Xvp * vr * p)
        + r4 * ((mp * c.xG / c.L + c.Xqq) * q * q + (mp * c.xG / c.L + c.Xrr) * r * r - mp * c.yG / c.L * p * q
            + (c.Xpr - mp * c.zG / c.L) * p * r
            + c.Xpp * p * p);
    let yh = r2 * (c.Yv * ur * vr + c.Yvw * vr * wr)
        + r3 * (c.Yp * ur * p + c.Yr * ur * r + c.Yvq * vr * q + c.Ywp * wr * p + c.Ywr * wr * r)
        + r4 * (c.Ypq * p * q + c.Yqr * q * r)
        - mass * (ur * r - wr * p + c.xG * p * q - c.yG * (p * p + r * r) + c.zG * q * r);
    let zh = r2 * (c.Zw * wr * ur + c.Zvv * vr * vr)
        + r3 * (c.Zq * ur * q + c.Zvp * vr * p + c.Zvr * vr * r)
        + r4 * (c.Zpp * p * p + c.Zpr * p * r + c.Zrr * r * r)
        + mass * (vr * p - ur * q + c.xG * p * r + c.yG * q * r - c.zG * (p * p + q * q));
    let kh = r3 * (c.Kv * ur * vr + c.Kvw * vr * wr)
        + r4 * (c.Kp * ur * p + c.Kr * ur * r + c.Kvq * vr * q + c.Kwp * wr * p + c.Kwr * wr * r)
        + r5 * (c.Kpq * p * q + c.Kqr * q * r)
        + (c.Iy - c.Iz) * q * r
        - c.Ixy * p * r
        - (r * r - q * q) * c.Iyz
        + c.Ixz * p * q
        - mass * (c.yG * (vr * p - ur * q) - c.zG * (ur * r - wr * p));
    let mh = r3 * (c.Muw * ur * wr + c.Mvv * vr * vr)
        + r4 * (c.Muq * ur * q + c.Mvp * vr * p + c.Mvr * vr * r)
        + r5 * (c.Mpp * p * p + c.Mpr * p * r + c.Mrr * r * r)
        - (c.Iz - c.Ix) * p * r
        + c.Ixy * q * r
        - c.Iyz * p * q
        - (p * p - r * r) * c.Ixz
        + mass * (c.xG * (vr * p - ur * q) - c.zG * (wr * q - vr * r));
    let nh = r3 * (c.Nv * ur * vr + c.Nvw * vr * wr)
        + r4 * (c.Np * ur * p + c.Nr * ur * r + c.Nvq * vr * q + c.Nwp * wr * p + c.Nwr * wr * r)
        + r5 * (c.Npq * p * q + c.Nqr * q * r)
        + (c.Ix - c.Iy) * p * q
        + (p * p - q * q) * c.Ixy
        + c.Iyz * p * r
        - c.Ixz * q * r
        - mass * (c.xG * (ur * r - wr * p) - c.yG * (wr * q - vr * r));
    let tc = [tau1, tau2, tau3, tau4, tau5, tau6];
    let th = [xh, yh, zh, kh, mh, nh];
    let tcf = [zero, -cy * half_rho, -cz * half_rho, zero, -cm * half_rho, -cn * half_rho];
    let mut f = [zero; 6];
    for i in 0..6 {
        f[i] = tc[i] + th[i] + tcf[i] + hs[i] + tau_env[i];
    }
    let acc = mat6_vec(&c.minv, f);
    let rot = rzyx_rows(phi, theta, psi);
    let pos = mat3_vec(&rot, [u, v, w]);
    let er = euler_rates(phi, theta, p, q, r);
    RealVec([
        vc * r + acc[0],
        -uc * r + acc[1],
        acc[2],
        acc[3],
        acc[4],
        acc[5],
        pos[0],
        pos[1],
        pos[2],
        er[0],
        er[1],
        er[2],
        udot[0],
        udot[1],
        udot[2],
        udot[3],
        udot[4],
    ])
}

/// sgn a: 1, −1 or 0 (also for NaN).
#[inline(always)]
fn sgn<R: Real>(a: R) -> R {
    let (one, zero) = (a.lit(1.0), a.lit(0.0));
    R::select(zero.lt(a), one, R::select(a.lt(zero), -one, zero))
}

impl LaneForm<NpsAuv> for NpsAuv {
    const ACTIVE: bool = true;
    /// One copy of the derivative per instruction set (see [`LaneForm::INLINE`]).
    const INLINE: bool = false;
    type Coef<R: Real> = NpsAuvCoef<R>;

    /// ψ = x[11], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[11], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> NpsAuvCoef<Lanes<I>> {
        NpsAuvCoef::gather_of(isa, models, |m| &m.coef)
    }

    /// The public conventions around the source function: the rudder (state and command)
    /// changes sign, the current enters in {b} ((u_c, v_c) rotated by ψ, w_c the NED vertical).
    #[inline(always)]
    fn derivative<R: Real>(
        c: &NpsAuvCoef<R>,
        _t: f64,
        x: &RealVec<R, 17>,
        u: &RealVec<R, 5>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 17> {
        let mut xn = *x;
        xn[12] = -x[12];
        let mut un = *u;
        un[0] = -u[0];
        let zero = x[0].lit(0.0);
        let (cur, tau) = match loads {
            None => ([zero; 3], [zero; 6]),
            Some(l) => {
                let (spsi, cpsi) = x[11].sin_cos();
                let [uc, vc] = crate::current::surface_current_body(spsi, cpsi, &l.current_ned);
                ([uc, vc, l.current_ned[2]], l.tau)
            }
        };
        let mut d = native(c, &xn, &un, cur, tau);
        d[12] = -d[12];
        d
    }

    /// u > 0 (the propeller model divides by u), thrust loading C_t ≥ −1, and |cos θ| >
    /// [`crate::vessel::PITCH_SINGULARITY_COS`] ([`Vessel::check_domain`] says which failed).
    #[inline(always)]
    fn in_domain<R: Real>(c: &NpsAuvCoef<R>, x: &RealVec<R, 17>, _current_ned: &[R; 3]) -> R::Mask {
        let n = x[16];
        let lo = R::select(n.lt(-c.n_max), -c.n_max, n);
        let n = R::select(c.n_max.lt(lo), c.n_max, lo);
        let n_p = n / 60.0 * 2.0 * std::f64::consts::PI;
        let prop = c.K_prop_n * n_p / (x[0] + 1e-10);
        let ct = c.Ct_k * c.L * c.L * prop.abs() * prop / 2.0;
        x[0].lit(0.0).lt(x[0]) & !ct.lt(x[0].lit(-1.0)) & crate::lane_form::pitch_in_domain(x[10])
    }
}

impl Vessel for NpsAuv {
    type Lanes = Self;

    type State = NpsAuvState;
    type Input = NpsAuvInput;

    type Params = NpsAuvParams;

    fn from_params(c: &NpsAuvParams) -> CoreResult<Self> {
        check_all(c)?;
        NpsAuv::build(c.clone())
            .ok_or_else(|| CoreError::Parameter { key: "W".into(), message: "the mass matrix M is singular".into() })
    }

    fn params(&self) -> &NpsAuvParams {
        &self.c
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let l = |name, unit, description, lim: f64| Signal { name, unit, description, limits: Some([-lim, lim]) };
        let (dmax, nmax) = (self.c.delta_max, self.c.n_max);
        VesselInfo::of(
            self,
            "nps_auv",
            "NPS AUV II, 6-DOF with rudder, stern plane, bow planes and propeller (Healey & Lienard 1993), L = 5.3 m, 5443 kg",
            vec![
                s("u", "m/s", "surge speed over ground (> 0)"),
                s("v", "m/s", "sway speed over ground"),
                s("w", "m/s", "heave speed over ground"),
                s("p", "rad/s", "roll rate"),
                s("q", "rad/s", "pitch rate"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("z", "m", "depth (down)"),
                s("phi", "rad", "roll angle"),
                s("theta", "rad", "pitch angle"),
                s("psi", "rad", "yaw angle"),
                s("delta_r", "rad", "actual rudder, positive to starboard"),
                s("delta_s", "rad", "actual stern plane"),
                s("delta_bp", "rad", "actual port bow plane"),
                s("delta_bs", "rad", "actual starboard bow plane"),
                s("n_rpm", "rpm", "actual propeller speed"),
            ],
            vec![
                l("delta_r_c", "rad", "rudder command, positive to starboard (delta_max, lag T_act)", dmax),
                l("delta_s_c", "rad", "stern-plane command (delta_max)", dmax),
                l("delta_bp_c", "rad", "port bow-plane command (delta_max)", dmax),
                l("delta_bs_c", "rad", "starboard bow-plane command (delta_max)", dmax),
                l("n_c_rpm", "rpm", "propeller command (n_max)", nmax),
            ],
        )
        .with_rudder(0, Some(12))
        .with_stern_plane(1, Some(13))
        .with_shaft(4, Some(16))
        .with_ship(Some(self.c.L), Some(self.c.u_nominal))
    }

    #[inline]
    fn derivative(&self, t: f64, x: &NpsAuvState, u: &NpsAuvInput, loads: &Loads) -> NpsAuvState {
        let l = RealLoads::of(loads);
        NpsAuvState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &NpsAuvState) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    #[inline]
    fn nu(&self, x: &NpsAuvState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    /// 0.4π m/s at 1000 rpm (the reference run's start).
    fn nominal_state(&self) -> NpsAuvState {
        let mut x = NpsAuvState::zeros();
        x[0] = self.c.u_nominal;
        x[16] = self.c.n_nominal;
        x
    }

    /// Fins midships, propeller at `n_nominal`.
    fn nominal_input(&self) -> NpsAuvInput {
        NpsAuvInput::from([0.0, 0.0, 0.0, 0.0, self.c.n_nominal])
    }

    fn check_domain(&self, x: &NpsAuvState, _current_ned: &[f64; 3]) -> Result<(), String> {
        let c = &self.c;
        if x[0] <= 0.0 {
            return Err(format!(
                "surge speed u = {} m/s <= 0: the propeller model divides by u (reversing is outside the model)",
                x[0]
            ));
        }
        let n_p = x[16].clamp(-c.n_max, c.n_max) / 60.0 * 2.0 * std::f64::consts::PI;
        let prop = c.K_prop_n * n_p / (x[0] + 1e-10);
        let ct = c.Ct_k * c.L * c.L * prop.abs() * prop / 2.0;
        if ct < -1.0 {
            return Err(format!(
                "thrust loading Ct = {ct} < -1: sqrt(Ct + 1) is complex (strong reversing at low speed)"
            ));
        }
        crate::vessel::check_pitch(x[10])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 17], ui: [f64; 5], v_c: f64, beta_c: f64, w_c: f64, e: [f64; 17]) {
        let d = NpsAuv::new().native_derivative(&x, ui, v_c, beta_c, w_c);
        for i in 0..17 {
            let ok = if e[i] == 0.0 { d[i].abs() < 1e-15 } else { ((d[i] - e[i]) / e[i]).abs() < 1e-12 };
            assert!(ok, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn mass_matrix_matches_the_spec() {
        let m = NpsAuv::new().m;
        let e = [
            [6023.3009914525983, 0.0, 0.0, 0.0, 332.04892966360853, 0.0],
            [0.0, 9639.8955139525988, 0.0, -380.57538781360853, 0.0, -485.26458149999991],
            [0.0, 0.0, 23755.2960764526, 0.0, 2749.8326284999994, 0.0],
            [0.0, -380.57538781360853, 0.0, 4181.2519016249989, 13.58, 86.450564655249977],
            [332.04892966360853, 0.0, 2749.8326284999994, 13.58, 50022.282327624998, 13.58],
            [0.0, -485.26458149999991, 0.0, 86.450564655249977, 13.58, 20874.056465524998],
        ];
        for i in 0..6 {
            for j in 0..6 {
                let ok = if e[i][j] == 0.0 {
                    m[(i, j)].abs() < 1e-12
                } else {
                    ((m[(i, j)] - e[i][j]) / e[i][j]).abs() < 1e-12
                };
                assert!(ok, "M[{i},{j}] {:e} vs {:e}", m[(i, j)], e[i][j]);
            }
        }
    }

    #[test]
    fn spot_values() {
        let mut x1 = [0.0; 17];
        x1[0] = 2.0;
        x1[16] = 800.0;
        let mut e1 = [0.0; 17];
        e1[..7].copy_from_slice(&[
            -0.02751749365749567,
            -2.9511436428373151e-08,
            -2.1279731658516062e-05,
            -5.9730457732344182e-07,
            0.00018383167060289724,
            -1.1780736665706804e-07,
            2.0,
        ]);
        check(x1, [0.0, 0.0, 0.0, 0.0, 800.0], 0.0, 0.0, 0.0, e1);
        check(
            [2.5, 0.1, -0.05, 0.01, 0.02, -0.03, 0.0, 0.0, 10.0, 0.05, -0.1, 0.5, 0.4, -0.05, 0.05, 0.05, 1000.0],
            [0.5, -0.1, 0.1, 0.1, 1600.0],
            0.0,
            0.0,
            0.0,
            [
                -0.057993457738433278,
                0.067843208609344216,
                -0.0021592797057030356,
                -0.028839393449771444,
                -0.019253762918857161,
                -0.085530322915177329,
                2.1378523093196371,
                1.2845685731568359,
                0.20486845631894124,
                0.012905985524962084,
                0.021474380286019678,
                -0.029108344906619104,
                1.5093414960113409,
                -0.5,
                0.5,
                0.5,
                6000.0,
            ],
        );
        check(
            [1.8, -0.1, 0.08, -0.02, -0.01, 0.04, 5.0, -3.0, 20.0, -0.05, 0.08, -1.2, -0.1, 0.1, -0.02, 0.03, 600.0],
            [-0.1, 0.1, 0.0, 0.0, 700.0],
            0.5,
            std::f64::consts::FRAC_PI_4,
            0.1,
            [
                0.00089132597244732242,
                0.16121600776134182,
                -0.0061911230653406866,
                -0.016093785668653084,
                -0.037453226630950055,
                0.020847287322757389,
                0.56325551525765161,
                -1.7133698408116991,
                -0.059220039925099881,
                -0.016757094679738196,
                -0.0079883358331225302,
                0.040579587547601229,
                0.0,
                0.0,
                0.19999999999999998,
                -0.29999999999999999,
                1000.0,
            ],
        );
    }

    #[test]
    #[allow(non_snake_case)] // the spec's symbols
    fn corrected_crossflow_pitch_moment_is_the_moment_of_the_heave_strip_forces() {
        let m = NpsAuv::new();
        let mut x = m.nominal_state();
        x[2] = 0.3; // w
        x[4] = 0.05; // q
        x[5] = 0.02; // r
        let u = NpsAuvInput::new(0.0, 0.0, 0.0, 0.0, 1000.0);
        let source = m.derivative(0.0, &x, &u, &Loads::ZERO);
        let m = NpsAuv::from_params(&NpsAuvParams { corrected_crossflow: true, ..NpsAuvParams::default() }).unwrap();
        let fixed = m.derivative(0.0, &x, &u, &Loads::ZERO);
        assert!((source[4] - fixed[4]).abs() > 1e-6, "the options differ in pitch");
        // independently: tau_M(corrected) - tau_M(source) from the strip sums
        let (vr, wr, q, r) = (x[1], x[2], x[4], x[5]);
        let c = NpsAuvParams::default();
        let (L, CDY, CDZ, RHO) = (c.L, c.Cdy, c.Cdz, c.rho);
        let (mut m_fixed, mut m_source) = (0.0, 0.0);
        for k in 0..=10 {
            let xl = -L / 2.0 + k as f64 * L / 10.0;
            let (a, b) = (vr + xl * r, wr - xl * q);
            let ucf = (a * a + b * b).sqrt() + 1e-6;
            let d = CDY * 0.53 * a * a + CDZ * 0.53 * b * b;
            let z_k = -(RHO / 2.0) * (L / 10.0) * d * b / ucf; // heave strip force
            m_fixed += -xl * z_k;
            m_source += -(RHO / 2.0) * (L / 10.0) * d * (wr + xl * q) / ucf * xl;
        }
        let dtau = nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, m_fixed - m_source, 0.0);
        let dnu = m.minv * dtau;
        for i in 0..6 {
            assert!((fixed[i] - source[i] - dnu[i]).abs() < 1e-12 * dnu.abs().max().max(1e-12), "[{i}]");
        }
    }

    #[test]
    fn positive_rudder_turns_to_starboard_and_reversing_is_out_of_domain() {
        let m = NpsAuv::new();
        let mut x = m.nominal_state();
        x[12] = 0.1;
        let d = m.derivative(0.0, &x, &NpsAuvInput::new(0.1, 0.0, 0.0, 0.0, 1000.0), &Loads::ZERO);
        x[12] = 0.0;
        let d0 = m.derivative(0.0, &x, &NpsAuvInput::new(0.0, 0.0, 0.0, 0.0, 1000.0), &Loads::ZERO);
        assert!(d[5] > d0[5]);
        let mut x = m.nominal_state();
        x[0] = -0.1;
        assert!(m.check_domain(&x, &[0.0; 3]).unwrap_err().contains("reversing"));
        let mut x = m.nominal_state();
        x[0] = 0.05;
        x[16] = -1500.0;
        assert!(m.check_domain(&x, &[0.0; 3]).unwrap_err().contains("complex"));
    }
}
