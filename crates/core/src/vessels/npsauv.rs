//! NPS AUV II: 6-DOF nonlinear model with rudder, stern plane, two bow planes and propeller
//! states (Healey & Lienard 1993; MSS `npsauv.m`; spec `npsauv.md`). L = 5.3 m, 5443 kg.

use crate::kinematics::{euler_rates, rzyx};
use crate::restoring::gvect;
use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// State `[u v w p q r x y z phi theta psi delta_r delta_s delta_bp delta_bs n_rpm]`; δ_r
/// positive turns to **starboard** (the source's rudder has the opposite sign).
pub type NpsAuvState = SVector<f64, 17>;
/// Input `[delta_r_c, delta_s_c, delta_bp_c, delta_bs_c, n_c_rpm]` (rad, rpm); rudder positive to
/// starboard, stern plane positive: up and nose down.
pub type NpsAuvInput = SVector<f64, 5>;

const DEG: f64 = std::f64::consts::PI / 180.0;
const L: f64 = 5.3;
const G: f64 = 9.81;
const RHO: f64 = 1025.0;
const W: f64 = 53400.0;
const BUOY: f64 = 53400.0;
const XG: f64 = 0.0;
const YG: f64 = 0.0;
const ZG: f64 = 0.061;
const IX: f64 = 2038.0;
const IY: f64 = 13587.0;
const IZ: f64 = 13587.0;
const IXY: f64 = -13.58;
const IYZ: f64 = -13.58;
const IXZ: f64 = -13.58;
const CDY: f64 = 0.5;
const CDZ: f64 = 0.6;
const T_ACT: f64 = 0.1;
const CD0: f64 = 0.00385;
const MAX_U: [f64; 5] = [20.0 * DEG, 20.0 * DEG, 20.0 * DEG, 20.0 * DEG, 1500.0];

const XPP: f64 = 7.0e-3;
const XQQ: f64 = -1.5e-2;
const XRR: f64 = 4.0e-3;
const XPR: f64 = 7.5e-4;
const XUDOT: f64 = -7.6e-3;
const XWQ: f64 = -2.0e-1;
const XVP: f64 = -3.0e-3;
const XVR: f64 = 2.0e-2;
const XQDS: f64 = 2.5e-2;
const XQDB2: f64 = -1.3e-3;
const XRDR: f64 = -1.0e-3;
const XVV: f64 = 5.3e-2;
const XWW: f64 = 1.7e-1;
const XVDR: f64 = 1.7e-3;
const XWDS: f64 = 4.6e-2;
const XWDB2: f64 = 0.5e-2;
const XDSDS: f64 = -1.0e-2;
const XDRDR: f64 = -1.0e-2;
const XQDSN: f64 = 2.0e-3;
const XWDSN: f64 = 3.5e-3;
const XDSDSN: f64 = -1.6e-3;
const YPDOT: f64 = 1.2e-4;
const YRDOT: f64 = 1.2e-3;
const YPQ: f64 = 4.0e-3;
const YQR: f64 = -6.5e-3;
const YVDOT: f64 = -5.5e-2;
const YP: f64 = 3.0e-3;
const YR: f64 = 3.0e-2;
const YVQ: f64 = 2.4e-2;
const YWP: f64 = 2.3e-1;
const YWR: f64 = -1.9e-2;
const YV: f64 = -1.0e-1;
const YVW: f64 = 6.8e-2;
const YDR: f64 = 2.7e-2;
const ZQDOT: f64 = -6.8e-3;
const ZPP: f64 = 1.3e-4;
const ZPR: f64 = 6.7e-3;
const ZRR: f64 = -7.4e-3;
const ZWDOT: f64 = -2.4e-1;
const ZQ: f64 = -1.4e-1;
const ZVP: f64 = -4.8e-2;
const ZVR: f64 = 4.5e-2;
const ZW: f64 = -3.0e-1;
const ZVV: f64 = -6.8e-2;
const ZDS: f64 = -7.3e-2;
const ZDB2: f64 = -1.3e-2;
const ZQN: f64 = -2.9e-3;
const ZWN: f64 = -5.1e-3;
const ZDSN: f64 = -1.0e-2;
const KPDOT: f64 = -1.0e-3;
const KRDOT: f64 = -3.4e-5;
const KPQ: f64 = -6.9e-5;
const KQR: f64 = 1.7e-2;
const KVDOT: f64 = 1.2e-4;
const KP: f64 = -1.1e-2;
const KR: f64 = -8.4e-4;
const KVQ: f64 = -5.1e-3;
const KWP: f64 = -1.3e-4;
const KWR: f64 = 1.4e-2;
const KV: f64 = 3.1e-3;
const KVW: f64 = -1.9e-1;
const KDB2: f64 = 0.0;
const KPN: f64 = -5.7e-4;
const KPROP: f64 = 0.0;
const MQDOT: f64 = -1.7e-2;
const MPP: f64 = 5.3e-5;
const MPR: f64 = 5.0e-3;
const MRR: f64 = 2.9e-3;
const MWDOT: f64 = -6.8e-3;
const MUQ: f64 = -6.8e-2;
const MVP: f64 = 1.2e-3;
const MVR: f64 = 1.7e-2;
const MUW: f64 = 1.0e-1;
const MVV: f64 = -2.6e-2;
const MDS: f64 = -4.1e-2;
const MDB2: f64 = 3.5e-3;
const MQN: f64 = -1.6e-3;
const MWN: f64 = -2.9e-3;
const MDSN: f64 = -5.2e-3;
const NPDOT: f64 = -3.4e-5;
const NRDOT: f64 = -3.4e-3;
const NPQ: f64 = -2.1e-2;
const NQR: f64 = 2.7e-3;
const NVDOT: f64 = 1.2e-3;
const NP: f64 = -8.4e-4;
const NR: f64 = -1.6e-2;
const NVQ: f64 = -1.0e-2;
const NWP: f64 = -1.7e-2;
const NWR: f64 = 7.4e-3;
const NV: f64 = -7.4e-3;
const NVW: f64 = -2.7e-2;
const NDR: f64 = -1.3e-2;
const NPROP: f64 = 0.0;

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
    minv: Matrix6<f64>,
    m: Matrix6<f64>,
    /// Use the strip heave velocity w_r − x q also in the pitch-moment sum (the source writes
    /// w_r + x q there, inconsistent with its heave sum); off by default to match the source.
    pub corrected_crossflow: bool,
}

impl Default for NpsAuv {
    fn default() -> Self {
        Self::new()
    }
}

fn r_n(n: i32) -> f64 {
    RHO * L.powi(n) / 2.0
}

impl NpsAuv {
    /// The model.
    pub fn new() -> Self {
        let mass = W / G;
        let ig = Matrix3::new(IX, -IXY, -IXZ, -IXY, IY, -IYZ, -IXZ, -IYZ, IZ);
        let s = crate::kinematics::skew(&Vector3::new(XG, YG, ZG));
        let mut mrb = Matrix6::zeros();
        mrb.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mass));
        mrb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * mass));
        mrb.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * mass));
        mrb.fixed_view_mut::<3, 3>(3, 3).copy_from(&ig);
        let mut a = Matrix6::zeros();
        a[(0, 0)] = XUDOT;
        a[(1, 1)] = YVDOT;
        a[(1, 3)] = YPDOT;
        a[(1, 5)] = YRDOT;
        a[(2, 2)] = ZWDOT;
        a[(2, 4)] = ZQDOT;
        a[(3, 1)] = KVDOT;
        a[(3, 3)] = KPDOT;
        a[(3, 5)] = KRDOT;
        a[(4, 2)] = MWDOT;
        a[(4, 4)] = MQDOT;
        a[(5, 1)] = NVDOT;
        a[(5, 3)] = NPDOT;
        a[(5, 5)] = NRDOT;
        let tinv = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, L, L, L));
        let ma = -(tinv * a * tinv) * r_n(3);
        let m = mrb + ma;
        NpsAuv { minv: m.try_inverse().expect("M invertible"), m, corrected_crossflow: false }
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
        let xs = NpsAuvState::from(*x);
        let d = self.native(&xs, &NpsAuvInput::from(ui), cur, &[0.0; 6]);
        let mut out = [0.0; 17];
        out.copy_from_slice(d.as_slice());
        out
    }

    fn native(&self, x: &NpsAuvState, ui: &NpsAuvInput, cur: [f64; 3], tau_env: &[f64; 6]) -> NpsAuvState {
        let (u, v, w, p, q, r) = (x[0], x[1], x[2], x[3], x[4], x[5]);
        let (phi, theta, psi) = (x[9], x[10], x[11]);
        let [uc, vc, wc] = cur;
        let (ur, vr, wr) = (u - uc, v - vc, w - wc);
        let dnu_c = Vector6::new(vc * r, -uc * r, 0.0, 0.0, 0.0, 0.0);
        // actuators: clipped states, first-order lags
        let mut ua = [0.0; 5];
        let mut udot = [0.0; 5];
        for i in 0..5 {
            ua[i] = x[12 + i].clamp(-MAX_U[i], MAX_U[i]);
            udot[i] = (ui[i] - ua[i]) / T_ACT;
        }
        let (dr, ds, dbp, dbs) = (ua[0], ua[1], ua[2], ua[3]);
        let n_p = ua[4] / 60.0 * 2.0 * std::f64::consts::PI;
        let (r2, r3, r4, r5) = (r_n(2), r_n(3), r_n(4), r_n(5));
        let mass = W / G;
        let mp = mass / r3;
        // propulsion
        let eps_p = 1e-10;
        let prop = 0.012 * n_p / (u + eps_p);
        let xprop = CD0 * (prop.abs() * prop - 1.0);
        let ct = 0.008 * L * L * prop.abs() * prop / 2.0;
        let ct1 = 0.008 * L * L / 2.0;
        let sgn = |a: f64| {
            if a > 0.0 {
                1.0
            } else if a < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        let eps = -1.0
            + (sgn(n_p) / sgn(u + eps_p)) * ((ct + 1.0).max(0.0).sqrt() - 1.0) / ((ct1 + 1.0).sqrt() - 1.0 + eps_p);
        // control forces
        let tau1 = r3 * (XRDR * ur * r * dr + (XQDS * ds + XQDB2 * dbp + XQDB2 * dbs) * ur * q)
            + r2 * (XVDR * ur * vr * dr
                + (XWDS * ds + XWDB2 * dbs + XWDB2 * dbp) * ur * wr
                + (XDSDS * ds * ds + XDRDR * dr * dr) * ur * ur)
            + r3 * XQDSN * ur * q * ds * eps
            + r2 * (XWDSN * ur * wr * ds + XDSDSN * ur * ur * ds * ds) * eps
            + r2 * ur * ur * xprop;
        let tau2 = r2 * YDR * ur * ur * dr;
        let tau3 = r2 * ur * ur * (ZDS * ds + ZDB2 * dbs + ZDB2 * dbp)
            + r3 * ZQN * ur * q * eps
            + r2 * (ZWN * ur * wr + ZDSN * ur * ur * ds) * eps;
        let tau4 = r4 * KPN * ur * p * eps + r3 * ur * ur * ur * KPROP + r3 * ur * ur * (KDB2 * dbp + KDB2 * dbs);
        let tau5 = r4 * MQN * ur * q * eps
            + r3 * (MWN * wr * ur + MDSN * ur * ur * ds) * eps
            + r3 * ur * ur * (MDS * ds + MDB2 * dbp + MDB2 * dbs);
        let tau6 = r3 * ur * ur * NPROP + r3 * ur * ur * NDR * dr;
        let tau_control = Vector6::new(tau1, tau2, tau3, tau4, tau5, tau6);
        // cross-flow drag (11 stations)
        let dxl = L / 10.0;
        let (mut cy, mut cz, mut cm, mut cn) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..=10 {
            let xl = -L / 2.0 + k as f64 * dxl;
            let a = vr + xl * r;
            let b = wr - xl * q;
            let ucf = (a * a + b * b).sqrt() + 1e-6;
            let d = CDY * 0.53 * a * a + CDZ * 0.53 * b * b;
            cy += dxl * d * a / ucf;
            cz += dxl * d * b / ucf;
            // the moment of the strip heave forces is M = -x Z: with Z ∝ -b this is Cm ∝ -b x
            let w_pitch = if self.corrected_crossflow { -b } else { wr + xl * q };
            cm += dxl * d * w_pitch / ucf * xl;
            cn += dxl * d * a / ucf * xl;
        }
        let tau_cf = Vector6::new(0.0, -cy, -cz, 0.0, -cm, -cn) * (RHO / 2.0);
        let tau_hs = -gvect(W, BUOY, theta, phi, &Vector3::new(XG, YG, ZG), &Vector3::zeros());
        // hydrodynamic and rigid-body velocity terms
        let xh = r2 * (XVV * vr * vr + XWW * wr * wr)
            + r3 * ((mp + XVR) * vr * r + (XWQ - mp) * wr * q + XVP * vr * p)
            + r4 * ((mp * XG / L + XQQ) * q * q + (mp * XG / L + XRR) * r * r - mp * YG / L * p * q
                + (XPR - mp * ZG / L) * p * r
                + XPP * p * p);
        let yh = r2 * (YV * ur * vr + YVW * vr * wr)
            + r3 * (YP * ur * p + YR * ur * r + YVQ * vr * q + YWP * wr * p + YWR * wr * r)
            + r4 * (YPQ * p * q + YQR * q * r)
            - mass * (ur * r - wr * p + XG * p * q - YG * (p * p + r * r) + ZG * q * r);
        let zh = r2 * (ZW * wr * ur + ZVV * vr * vr)
            + r3 * (ZQ * ur * q + ZVP * vr * p + ZVR * vr * r)
            + r4 * (ZPP * p * p + ZPR * p * r + ZRR * r * r)
            + mass * (vr * p - ur * q + XG * p * r + YG * q * r - ZG * (p * p + q * q));
        let kh = r3 * (KV * ur * vr + KVW * vr * wr)
            + r4 * (KP * ur * p + KR * ur * r + KVQ * vr * q + KWP * wr * p + KWR * wr * r)
            + r5 * (KPQ * p * q + KQR * q * r)
            + (IY - IZ) * q * r
            - IXY * p * r
            - (r * r - q * q) * IYZ
            + IXZ * p * q
            - mass * (YG * (vr * p - ur * q) - ZG * (ur * r - wr * p));
        let mh = r3 * (MUW * ur * wr + MVV * vr * vr)
            + r4 * (MUQ * ur * q + MVP * vr * p + MVR * vr * r)
            + r5 * (MPP * p * p + MPR * p * r + MRR * r * r)
            - (IZ - IX) * p * r
            + IXY * q * r
            - IYZ * p * q
            - (p * p - r * r) * IXZ
            + mass * (XG * (vr * p - ur * q) - ZG * (wr * q - vr * r));
        let nh = r3 * (NV * ur * vr + NVW * vr * wr)
            + r4 * (NP * ur * p + NR * ur * r + NVQ * vr * q + NWP * wr * p + NWR * wr * r)
            + r5 * (NPQ * p * q + NQR * q * r)
            + (IX - IY) * p * q
            + (p * p - q * q) * IXY
            + IYZ * p * r
            - IXZ * q * r
            - mass * (XG * (ur * r - wr * p) - YG * (wr * q - vr * r));
        let tau_h = Vector6::new(xh, yh, zh, kh, mh, nh);
        let nu_dot = dnu_c + self.minv * (tau_control + tau_h + tau_cf + tau_hs + Vector6::from_column_slice(tau_env));
        let pos = rzyx(phi, theta, psi) * Vector3::new(u, v, w);
        let er = euler_rates(phi, theta, x[3], x[4], x[5]);
        NpsAuvState::from([
            nu_dot[0], nu_dot[1], nu_dot[2], nu_dot[3], nu_dot[4], nu_dot[5], pos[0], pos[1], pos[2], er[0], er[1],
            er[2], udot[0], udot[1], udot[2], udot[3], udot[4],
        ])
    }
}

impl Vessel for NpsAuv {
    type State = NpsAuvState;
    type Input = NpsAuvInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let l = |name, unit, description, lim: f64| Signal { name, unit, description, limits: Some([-lim, lim]) };
        VesselInfo {
            name: "nps_auv",
            description: "NPS AUV II, 6-DOF with rudder, stern plane, bow planes and propeller (Healey & Lienard 1993), L = 5.3 m, 5443 kg",
            states: vec![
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
            inputs: vec![
                l("delta_r_c", "rad", "rudder command, positive to starboard (20 deg, lag 0.1 s)", 20.0 * DEG),
                l("delta_s_c", "rad", "stern-plane command (20 deg)", 20.0 * DEG),
                l("delta_bp_c", "rad", "port bow-plane command (20 deg)", 20.0 * DEG),
                l("delta_bs_c", "rad", "starboard bow-plane command (20 deg)", 20.0 * DEG),
                l("n_c_rpm", "rpm", "propeller command (1500 rpm)", 1500.0),
            ],
            nominal_state: self.nominal_state().as_slice().to_vec(),
            parameters: Vec::<Parameter>::new(),
        }
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &NpsAuvState, u: &NpsAuvInput, loads: &Loads) -> NpsAuvState {
        let mut xn = *x;
        xn[12] = -x[12];
        let mut un = *u;
        un[0] = -u[0];
        let (spsi, cpsi) = x[11].sin_cos();
        let [cn, ce, cd] = loads.current_ned;
        let mut d = self.native(&xn, &un, [cpsi * cn + spsi * ce, -spsi * cn + cpsi * ce, cd], &loads.tau);
        d[12] = -d[12];
        d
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
        x[0] = 0.4 * std::f64::consts::PI;
        x[16] = 1000.0;
        x
    }

    fn check_domain(&self, x: &NpsAuvState) -> Result<(), String> {
        if x[0] <= 0.0 {
            return Err(format!(
                "surge speed u = {} m/s <= 0: the propeller model divides by u (reversing is outside the model)",
                x[0]
            ));
        }
        let n_p = x[16].clamp(-1500.0, 1500.0) / 60.0 * 2.0 * std::f64::consts::PI;
        let prop = 0.012 * n_p / (x[0] + 1e-10);
        let ct = 0.008 * L * L * prop.abs() * prop / 2.0;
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
    fn corrected_crossflow_pitch_moment_is_the_moment_of_the_heave_strip_forces() {
        let mut m = NpsAuv::new();
        let mut x = m.nominal_state();
        x[2] = 0.3; // w
        x[4] = 0.05; // q
        x[5] = 0.02; // r
        let u = NpsAuvInput::new(0.0, 0.0, 0.0, 0.0, 1000.0);
        let source = m.derivative(0.0, &x, &u, &Loads::ZERO);
        m.corrected_crossflow = true;
        let fixed = m.derivative(0.0, &x, &u, &Loads::ZERO);
        assert!((source[4] - fixed[4]).abs() > 1e-6, "the options differ in pitch");
        // independently: tau_M(corrected) - tau_M(source) from the strip sums
        let (vr, wr, q, r) = (x[1], x[2], x[4], x[5]);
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
        assert!(m.check_domain(&x).unwrap_err().contains("reversing"));
        let mut x = m.nominal_state();
        x[0] = 0.05;
        x[16] = -1500.0;
        assert!(m.check_domain(&x).unwrap_err().contains("complex"));
    }
}
