//! REMUS 100 AUV: 6-DOF model with Euler-angle or unit-quaternion attitude (Allen et al. 2000;
//! Fossen 2027 ch. 8; MSS `remus100.m`; spec `remus100.md`). L = 1.6 m, D = 0.19 m, 31.9 kg.

use crate::added_mass::imlay61;
use crate::crossflow::{cross_flow_drag, CrossFlowModel};
use crate::damping::damping_submerged;
use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, quat_yaw, rzyx, skew};
use crate::lift_drag::force_lift_drag;
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::restoring::{g_rvect, gravity_wgs84};
use crate::rigid_body::{coriolis_rb_times, m2c, spheroid};
use crate::vessel::{Loads, Signal, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector4, Vector6};

/// Euler variant state `[u v w p q r x y z phi theta psi]` (m/s, rad/s, m, rad).
pub type Remus100State = SVector<f64, 12>;
/// Quaternion variant state `[u v w p q r x y z eta eps1 eps2 eps3]` (unit quaternion, scalar first).
pub type Remus100QuatState = SVector<f64, 13>;
/// Input `[delta_r, delta_s, n_rpm]`: tail rudder (rad, positive to starboard), stern planes
/// (rad, positive: up and nose down), propeller (rpm); ±20°, ±1525 rpm.
pub type Remus100Input = SVector<f64, 3>;

const DEG: f64 = std::f64::consts::PI / 180.0;

crate::model_params! {
    /// REMUS 100 parameters (spec §5, §6): hull, propeller, fins, damping and limits exactly as
    /// in the source, with the option of spec §8 and the nominal state.
    pub struct Remus100Params {
        latitude: f64 = 63.446827 * DEG, "rad", [-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2], "latitude of the WGS-84 gravity g(mu)";
        rho: f64 = 1026.0, "kg/m^3", POSITIVE, "water density";
        L_auv: f64 = 1.6, "m", POSITIVE, "length";
        D_auv: f64 = 0.19, "m", POSITIVE, "diameter";
        S_factor: f64 = 0.7, "-", POSITIVE, "reference area S = S_factor L D";
        ab_factor: f64 = 1.0096, "-", POSITIVE, "spheroid semi-axes a = ab_factor L/2, b = ab_factor D/2";
        r44: f64 = 0.3, "-", POSITIVE, "roll added-inertia ratio of Imlay's formula";
        z_G: f64 = 0.02, "m", ANY, "CG below the CB, r_bG = [0, 0, z_G]";
        Cd: f64 = 0.42, "-", NON_NEGATIVE, "drag coefficient at zero angle of attack (based on the frontal area)";
        D_prop: f64 = 0.14, "m", POSITIVE, "propeller diameter";
        t_prop: f64 = 0.1, "-", ANY, "thrust deduction";
        Va_factor: f64 = 0.944, "-", ANY, "advance speed V_a = Va_factor U";
        Ja_max: f64 = 0.6632, "-", POSITIVE, "advance ratio at which the linearised K_T, K_Q reach KT_max, KQ_max";
        KT_0: f64 = 0.4566, "-", ANY, "thrust coefficient at J = 0";
        KQ_0: f64 = 0.0700, "-", ANY, "torque coefficient at J = 0";
        KT_max: f64 = 0.1798, "-", ANY, "thrust coefficient at Ja_max";
        KQ_max: f64 = 0.0312, "-", ANY, "torque coefficient at Ja_max";
        K_prop_div: f64 = 10.0, "-", POSITIVE, "roll moment from the propeller torque Q / K_prop_div";
        S_fin: f64 = 0.00665, "m^2", POSITIVE, "area of one fin";
        CL_delta_r: f64 = 0.5, "-", ANY, "rudder lift slope";
        CL_delta_s: f64 = 0.7, "-", ANY, "stern-plane lift slope";
        T_surge: f64 = 20.0, "s", POSITIVE, "surge time constant T1";
        T_sway: f64 = 20.0, "s", POSITIVE, "sway time constant T2";
        zeta_roll: f64 = 0.3, "-", NON_NEGATIVE, "roll relative damping zeta4";
        zeta_pitch: f64 = 0.8, "-", NON_NEGATIVE, "pitch relative damping zeta5";
        T_yaw: f64 = 1.0, "s", POSITIVE, "yaw time constant T6";
        fade: f64 = 3.0, "s/m", NON_NEGATIVE, "surge damping fade exp(-fade U_g)";
        delta_max: f64 = 20.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder and stern-plane limit (20 deg)";
        n_max: f64 = 1525.0, "rpm", POSITIVE, "propeller speed limit";
        corrected_surge_fade: bool = false, "0/1", FLAG, "1: surge damping fade exp(-3 sqrt(u^2+v^2)); 0 (default): the source's exp(-3 sqrt(u+v^2))";
        u_nominal: f64 = 1.6642, "m/s", ANY, "nominal surge speed (the reference run's start)";
        n_nominal: f64 = 1000.0, "rpm", ANY, "nominal propeller command (the reference run's), held by a new fleet";
    }
}

/// Shared dynamics of both attitude variants.
#[derive(Clone, Debug, PartialEq)]
pub struct Remus100Dynamics {
    p: Remus100Params,
    /// S = S_factor L D, a and b of the spheroid, z_G.
    s: f64,
    a: f64,
    b: f64,
    /// Use the intended surge-damping fade U_g = √(u² + v²) instead of the source's √(u + v²).
    corrected_surge_fade: bool,
    mrb: Matrix6<f64>,
    ma: Matrix6<f64>,
    minv: Matrix6<f64>,
    d: Matrix6<f64>,
    m: f64,
    ig: Matrix3<f64>,
    w: f64,
    cd_0: f64,
}

impl Remus100Dynamics {
    fn build(p: &Remus100Params) -> Result<Self, String> {
        let s = p.S_factor * p.L_auv * p.D_auv;
        let a = p.ab_factor * p.L_auv / 2.0;
        let b = p.ab_factor * p.D_auv / 2.0;
        let zg = p.z_G;
        let r_bg = Vector3::new(0.0, 0.0, zg);
        let (mrb, _) = spheroid(a, b, &Vector3::zeros(), &r_bg);
        let ma = imlay61(a, b, p.r44).map_err(|e| format!("added mass: {e}"))?;
        let m_tot = mrb + ma;
        let m = mrb[(0, 0)];
        // the spheroid's inertia about its CG (as spheroid() builds it)
        let ig = Matrix3::from_diagonal(&Vector3::new(
            2.0 / 5.0 * m * b * b,
            1.0 / 5.0 * m * (a * a + b * b),
            1.0 / 5.0 * m * (a * a + b * b),
        ));
        let w = m * gravity_wgs84(p.latitude);
        let d = damping_submerged([p.T_surge, p.T_sway, p.T_yaw], [p.zeta_roll, p.zeta_pitch], &m_tot, w, zg, 0.0);
        Ok(Remus100Dynamics {
            corrected_surge_fade: p.corrected_surge_fade,
            mrb,
            ma,
            minv: m_tot.try_inverse().ok_or("the mass matrix is singular")?,
            d,
            m,
            ig,
            w,
            cd_0: p.Cd * std::f64::consts::PI * b * b / s,
            s,
            a,
            b,
            p: p.clone(),
        })
    }

    /// Mass matrix M = M_RB + M_A.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        self.mrb + self.ma
    }

    /// ν̇ for velocity ν (over ground), rotation R (body → NED), heading ψ, inputs, current
    /// [u_c, v_c, w_c] in the source's truncated form, and environmental τ (spec §4).
    #[inline]
    #[allow(non_snake_case)] // the source's symbols
    fn nu_dot(
        &self,
        nu: &Vector6<f64>,
        r: &Matrix3<f64>,
        ui: &Remus100Input,
        cur: [f64; 3],
        tau_env: &[f64; 6],
    ) -> Vector6<f64> {
        let c = &self.p;
        let (RHO, D_PROP, ZG, A) = (c.rho, c.D_prop, c.z_G, self.a);
        let (DELTA_MAX, N_MAX) = (c.delta_max, c.n_max);
        let delta_r = ui[0].clamp(-DELTA_MAX, DELTA_MAX);
        let delta_s = ui[1].clamp(-DELTA_MAX, DELTA_MAX);
        let n_p = ui[2].clamp(-N_MAX, N_MAX) / 60.0;
        let [uc, vc, wc] = cur;
        let rr = nu[5];
        let dnu_c = Vector6::new(rr * vc, -rr * uc, 0.0, 0.0, 0.0, 0.0);
        let nu_r = nu - Vector6::new(uc, vc, wc, 0.0, 0.0, 0.0);
        let alpha = nu_r[2].atan2(nu_r[0]);
        let u_r = (nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
        let u = (nu[0] * nu[0] + nu[1] * nu[1] + nu[2] * nu[2]).sqrt();
        // propeller: linearised Wageningen KT(J), KQ(J), advance speed from the absolute speed
        let va = c.Va_factor * u;
        let (x_prop, k_prop) = if n_p > 0.0 {
            (
                RHO * D_PROP.powi(4)
                    * (c.KT_0 * n_p.abs() * n_p + (c.KT_max - c.KT_0) / c.Ja_max * (va / D_PROP) * n_p.abs()),
                RHO * D_PROP.powi(5)
                    * (c.KQ_0 * n_p.abs() * n_p + (c.KQ_max - c.KQ_0) / c.Ja_max * (va / D_PROP) * n_p.abs()),
            )
        } else {
            (RHO * D_PROP.powi(4) * c.KT_0 * n_p.abs() * n_p, RHO * D_PROP.powi(5) * c.KQ_0 * n_p.abs() * n_p)
        };
        // Coriolis: C_RB(ν₂) of the spheroid, C_A(ν_r) with the source's zeroed entries
        let nu2 = Vector3::new(nu[3], nu[4], nu[5]);
        let crb_nu = coriolis_rb_times(self.m, &self.ig, &Vector3::new(0.0, 0.0, ZG), &nu2, &nu_r);
        let mut ca = m2c(&self.ma, &nu_r);
        for (i, j) in [(4, 2), (2, 4), (4, 0), (0, 4), (5, 0), (0, 5), (5, 1), (1, 5)] {
            ca[(i, j)] = 0.0;
        }
        let c_nu = crb_nu + ca * nu_r;
        // damping with the surge fade
        let ug2 = if self.corrected_surge_fade { nu[0] * nu[0] + nu[1] * nu[1] } else { nu[0] + nu[1] * nu[1] };
        let u_g = ug2.max(0.0).sqrt();
        let mut d = self.d;
        d[(0, 0)] *= (-c.fade * u_g).exp();
        let tau_ld = force_lift_drag(c.D_auv, self.s, self.cd_0, alpha, u_r);
        let tau_cf = cross_flow_drag(c.L_auv, c.D_auv, c.D_auv, &nu_r, CrossFlowModel::Cylinder);
        let g = g_rvect(self.w, self.w, r, &Vector3::new(0.0, 0.0, ZG), &Vector3::zeros());
        // control surfaces
        let u_rh2 = nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1];
        let u_rv2 = nu_r[0] * nu_r[0] + nu_r[2] * nu_r[2];
        let a_r = 2.0 * c.S_fin;
        let a_s = 2.0 * c.S_fin;
        let (x_r, x_s) = (-A, -A);
        let xr = -0.5 * RHO * u_rh2 * a_r * c.CL_delta_r * delta_r * delta_r;
        let xs = -0.5 * RHO * u_rv2 * a_s * c.CL_delta_s * delta_s * delta_s;
        let yr = -0.5 * RHO * u_rh2 * a_r * c.CL_delta_r * delta_r;
        let zs = -0.5 * RHO * u_rv2 * a_s * c.CL_delta_s * delta_s;
        let tau = Vector6::new(
            (1.0 - c.t_prop) * x_prop + xr + xs + tau_env[0],
            yr + tau_env[1],
            zs + tau_env[2],
            k_prop / c.K_prop_div + tau_env[3],
            -x_s * zs + tau_env[4],
            x_r * yr + tau_env[5],
        );
        dnu_c + self.minv * (tau + tau_ld + tau_cf - c_nu - d * nu_r - g)
    }

    /// Domain: the source's surge fade √(u + v²) is complex for u < −v².
    fn check(&self, u: f64, v: f64) -> Result<(), String> {
        if !self.corrected_surge_fade && u + v * v < 0.0 {
            return Err(format!(
                "u = {u} m/s < -v^2: the source's surge damping fade sqrt(u + v^2) is complex (set corrected_surge_fade for sqrt(u^2 + v^2))"
            ));
        }
        Ok(())
    }
}

/// The source's truncated current: [u_c, v_c] = V_c[cos(β_c − ψ), sin(β_c − ψ)], w_c the NED
/// vertical component taken as body heave.
#[inline]
fn current_body(psi: f64, c: &[f64; 3]) -> [f64; 3] {
    let (s, co) = psi.sin_cos();
    [co * c[0] + s * c[1], -s * c[0] + co * c[1], c[2]]
}

fn signals(attitude: &[(&'static str, &'static str)]) -> Vec<Signal> {
    let s = |name, unit, description| Signal { name, unit, description, limits: None };
    let mut v = vec![
        s("u", "m/s", "surge speed over ground"),
        s("v", "m/s", "sway speed over ground"),
        s("w", "m/s", "heave speed over ground"),
        s("p", "rad/s", "roll rate"),
        s("q", "rad/s", "pitch rate"),
        s("r", "rad/s", "yaw rate"),
        s("x", "m", "north position"),
        s("y", "m", "east position"),
        s("z", "m", "depth (down)"),
    ];
    v.extend(attitude.iter().map(|(n, u)| s(n, u, "attitude")));
    v
}

fn inputs(p: &Remus100Params) -> Vec<Signal> {
    let (dmax, nmax) = (p.delta_max, p.n_max);
    vec![
        Signal {
            name: "delta_r",
            unit: "rad",
            description: "tail rudder, positive to starboard (limited to delta_max)",
            limits: Some([-dmax, dmax]),
        },
        Signal {
            name: "delta_s",
            unit: "rad",
            description: "stern planes, positive: up and nose down (limited to delta_max)",
            limits: Some([-dmax, dmax]),
        },
        Signal {
            name: "n_rpm",
            unit: "rpm",
            description: "propeller speed (limited to n_max)",
            limits: Some([-nmax, nmax]),
        },
    ]
}

/// REMUS 100 with Euler angles (spec §4; quirks §8 kept by default: CA entries zeroed, surge
/// fade √(u + v²) — `corrected_surge_fade` offers √(u² + v²)).
#[derive(Clone, Debug, PartialEq)]
pub struct Remus100 {
    dynamics: Remus100Dynamics,
}

impl Default for Remus100 {
    fn default() -> Self {
        Self::new(false)
    }
}

fn default_dynamics(corrected_surge_fade: bool) -> Remus100Dynamics {
    Remus100Dynamics::build(&Remus100Params { corrected_surge_fade, ..Remus100Params::default() })
        .unwrap_or_else(|e| unreachable!("the default REMUS is valid: {e}"))
}

fn dynamics_of(p: &Remus100Params) -> CoreResult<Remus100Dynamics> {
    check_all(p)?;
    Remus100Dynamics::build(p).map_err(|message| CoreError::Parameter { key: "D_auv".into(), message })
}

impl Remus100 {
    /// The Euler-angle model; `corrected_surge_fade` selects √(u² + v²) in the surge fade.
    pub fn new(corrected_surge_fade: bool) -> Self {
        Remus100 { dynamics: default_dynamics(corrected_surge_fade) }
    }

    /// Shared dynamics (mass matrix etc.).
    pub fn dynamics(&self) -> &Remus100Dynamics {
        &self.dynamics
    }
}

impl Vessel for Remus100 {
    /// No lane form yet: fleets step this model vessel by vessel.
    type Lanes = crate::lane_form::NoLanes;

    type State = Remus100State;
    type Input = Remus100Input;

    type Params = Remus100Params;

    fn from_params(p: &Remus100Params) -> CoreResult<Self> {
        Ok(Remus100 { dynamics: dynamics_of(p)? })
    }

    fn params(&self) -> &Remus100Params {
        &self.dynamics.p
    }

    fn info(&self) -> VesselInfo {
        let p = &self.dynamics.p;
        VesselInfo::of(
            self,
            "remus100",
            "REMUS 100 AUV, 6-DOF with Euler angles (Allen et al. 2000; Fossen), L = 1.6 m, D = 0.19 m",
            signals(&[("phi", "rad"), ("theta", "rad"), ("psi", "rad")]),
            inputs(p),
        )
        .with_rudder(0, None)
        .with_shaft(2, None)
        .with_ship(Some(p.L_auv), Some(p.u_nominal))
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &Remus100State, u: &Remus100Input, loads: &Loads) -> Remus100State {
        let nu = Vector6::from_fn(|i, _| x[i]);
        let (phi, theta, psi) = (x[9], x[10], x[11]);
        let r = rzyx(phi, theta, psi);
        let nd = self.dynamics.nu_dot(&nu, &r, u, current_body(psi, &loads.current_ned), &loads.tau);
        let p = r * Vector3::new(x[0], x[1], x[2]);
        let er = euler_rates(phi, theta, x[3], x[4], x[5]);
        Remus100State::from([nd[0], nd[1], nd[2], nd[3], nd[4], nd[5], p[0], p[1], p[2], er[0], er[1], er[2]])
    }

    #[inline]
    fn eta(&self, x: &Remus100State) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    #[inline]
    fn nu(&self, x: &Remus100State) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    /// 1.6642 m/s straight and level (the reference run's start).
    fn nominal_state(&self) -> Remus100State {
        let mut x = Remus100State::zeros();
        x[0] = self.dynamics.p.u_nominal;
        x
    }

    /// Fins midships, propeller at `n_nominal`.
    fn nominal_input(&self) -> Remus100Input {
        Remus100Input::new(0.0, 0.0, self.dynamics.p.n_nominal)
    }

    fn check_domain(&self, x: &Remus100State, _current_ned: &[f64; 3]) -> Result<(), String> {
        crate::vessel::check_pitch(x[10]).map_err(|e| e + " (use remus100_quat)")?;
        self.dynamics.check(x[0], x[1])
    }
}

/// REMUS 100 with a unit quaternion (renormalised after every step).
#[derive(Clone, Debug, PartialEq)]
pub struct Remus100Quat {
    dynamics: Remus100Dynamics,
}

impl Default for Remus100Quat {
    fn default() -> Self {
        Self::new(false)
    }
}

impl Remus100Quat {
    /// The quaternion model.
    pub fn new(corrected_surge_fade: bool) -> Self {
        Remus100Quat { dynamics: default_dynamics(corrected_surge_fade) }
    }
}

impl Vessel for Remus100Quat {
    /// No lane form yet: fleets step this model vessel by vessel.
    type Lanes = crate::lane_form::NoLanes;

    type State = Remus100QuatState;
    type Input = Remus100Input;

    type Params = Remus100Params;

    fn from_params(p: &Remus100Params) -> CoreResult<Self> {
        Ok(Remus100Quat { dynamics: dynamics_of(p)? })
    }

    fn params(&self) -> &Remus100Params {
        &self.dynamics.p
    }

    fn info(&self) -> VesselInfo {
        let p = &self.dynamics.p;
        VesselInfo::of(
            self,
            "remus100_quat",
            "REMUS 100 AUV, 6-DOF with a unit quaternion (no Euler singularity), L = 1.6 m, D = 0.19 m",
            signals(&[("eta", "-"), ("eps1", "-"), ("eps2", "-"), ("eps3", "-")]),
            inputs(p),
        )
        .with_rudder(0, None)
        .with_shaft(2, None)
        .with_ship(Some(p.L_auv), Some(p.u_nominal))
    }

    #[inline]
    fn derivative(&self, _t: f64, x: &Remus100QuatState, u: &Remus100Input, loads: &Loads) -> Remus100QuatState {
        let nu = Vector6::from_fn(|i, _| x[i]);
        let q = Vector4::new(x[9], x[10], x[11], x[12]);
        let e = Vector3::new(q[1], q[2], q[3]);
        let se = skew(&e);
        let r = Matrix3::identity() + se * (2.0 * q[0]) + se * se * 2.0;
        let psi = quat_yaw(&q);
        let nd = self.dynamics.nu_dot(&nu, &r, u, current_body(psi, &loads.current_ned), &loads.tau);
        let p = r * Vector3::new(x[0], x[1], x[2]);
        let qd = crate::kinematics::tquat(&q) * Vector3::new(x[3], x[4], x[5]);
        Remus100QuatState::from([
            nd[0], nd[1], nd[2], nd[3], nd[4], nd[5], p[0], p[1], p[2], qd[0], qd[1], qd[2], qd[3],
        ])
    }

    #[inline]
    fn eta(&self, x: &Remus100QuatState) -> [f64; 6] {
        let q = Vector4::new(x[9], x[10], x[11], x[12]);
        // A zero or non-finite quaternion has no attitude: report NaN angles, not a plausible
        // level attitude (`check_domain` rejects such a state before any step uses it).
        let e = crate::kinematics::q2euler(&q).unwrap_or_else(|_| Vector3::repeat(f64::NAN));
        [x[6], x[7], x[8], e[0], e[1], e[2]]
    }

    #[inline]
    fn nu(&self, x: &Remus100QuatState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    fn nominal_state(&self) -> Remus100QuatState {
        let mut x = Remus100QuatState::zeros();
        x[0] = self.dynamics.p.u_nominal;
        x[9] = 1.0;
        x
    }

    /// Fins midships, propeller at `n_nominal`.
    fn nominal_input(&self) -> Remus100Input {
        Remus100Input::new(0.0, 0.0, self.dynamics.p.n_nominal)
    }

    #[inline]
    fn normalize(&self, x: &mut Remus100QuatState) {
        let n = (x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12]).sqrt();
        if n > 0.0 {
            for i in 9..13 {
                x[i] /= n;
            }
        }
    }

    fn check_domain(&self, x: &Remus100QuatState, _current_ned: &[f64; 3]) -> Result<(), String> {
        let n = (x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12]).sqrt();
        if (n - 1.0).abs() > 1e-6 {
            return Err(format!("quaternion norm {n} is not 1"));
        }
        self.dynamics.check(x[0], x[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        crate::test_support::close_rel(a, b, tol, 1e-15)
    }

    #[test]
    fn mass_matrix_matches_the_spec() {
        let m = Remus100::default().dynamics.mass_matrix();
        let e = [
            [32.76381711084337, 0.0, 0.0, 0.0, 0.63801030532713909, 0.0],
            [0.0, 62.194120778935854, 0.0, -0.63801030532713909, 0.0, 0.0],
            [0.0, 0.0, 62.194120778935854, 0.0, 0.0, 0.0],
            [0.0, -0.63801030532713909, 0.0, 0.16539189238402963, 0.0, 0.0],
            [0.63801030532713909, 0.0, 0.0, 0.0, 7.8273487154021915, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 7.814588509295648],
        ];
        for i in 0..6 {
            for j in 0..6 {
                assert!(close(m[(i, j)], e[i][j], 1e-12), "M[{i},{j}] {:e} vs {:e}", m[(i, j)], e[i][j]);
            }
        }
    }

    #[test]
    fn spot_values_euler() {
        let m = Remus100::default();
        let x = Remus100State::from([1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0]);
        let d = m.derivative(0.0, &x, &Remus100Input::new(0.0, 0.0, 1200.0), &Loads::ZERO);
        let e = [
            0.63483164673103787,
            0.0057606877469026209,
            0.0,
            0.56155975304644867,
            -0.051745379883894493,
            0.0,
            1.5,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        for i in 0..12 {
            assert!(close(d[i], e[i], 1e-12), "1 [{i}] {:e} vs {:e}", d[i], e[i]);
        }
        // with the current: V_c = 0.3 towards beta_c = 1.0, w_c = 0.05
        let x = Remus100State::from([2.0, 0.1, -0.05, 0.01, 0.02, -0.03, 0.0, 0.0, 20.0, 0.05, -0.1, 0.5]);
        let loads = Loads { tau: [0.0; 6], current_ned: [0.3 * 1f64.cos(), 0.3 * 1f64.sin(), 0.05] };
        let d = m.derivative(0.0, &x, &Remus100Input::new(0.1, -0.5, 1600.0), &loads);
        let e = [
            0.9934142811161778,
            0.010741847200558159,
            0.22470039182412835,
            -1.2686640178285067,
            0.4748254234260702,
            0.14656720979132043,
            1.7012531570914962,
            1.0460533692309144,
            0.15495174799552713,
            0.012905985524962084,
            0.021474380286019678,
            -0.029108344906619104,
        ];
        for i in 0..12 {
            assert!(close(d[i], e[i], 1e-12), "2 [{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn spot_value_quaternion() {
        let m = Remus100Quat::default();
        let q = [0.9670900485949171, 0.036551198842465167, -0.042233580009589988, 0.24822806547897178];
        let x = Remus100QuatState::from([1.2, -0.05, 0.03, -0.01, 0.01, 0.02, 0.0, 0.0, 5.0, q[0], q[1], q[2], q[3]]);
        let loads = Loads { tau: [0.0; 6], current_ned: [0.2 * (-0.5f64).cos(), 0.2 * (-0.5f64).sin(), 0.0] };
        let d = m.derivative(0.0, &x, &Remus100Input::new(-0.1, 0.1, -300.0), &loads);
        let e = [
            -0.36050539461681824,
            -0.063751020434069536,
            -0.024637551782946413,
            -2.0577840516577965,
            0.033529634033236048,
            -0.081054116870209483,
            1.0700919848424295,
            0.52598189405330908,
            0.14712644597108585,
            -0.0020883567605294424,
            -0.0064989263704653437,
            0.0032287979271550748,
            0.0096424885801135469,
        ];
        for i in 0..13 {
            assert!(close(d[i], e[i], 1e-12), "q [{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn surge_fade_quirk_and_its_correction() {
        let quirk = Remus100::new(false);
        let fixed = Remus100::new(true);
        let mut x = quirk.nominal_state();
        x[0] = -0.5;
        assert!(quirk.check_domain(&x, &[0.0; 3]).unwrap_err().contains("complex"));
        assert!(fixed.check_domain(&x, &[0.0; 3]).is_ok());
        // at u = 1.5, v = 0 the source fades with exp(-3 sqrt(1.5)), the corrected model with exp(-4.5)
        x[0] = 1.5;
        let u = Remus100Input::new(0.0, 0.0, 0.0);
        let dq = quirk.derivative(0.0, &x, &u, &Loads::ZERO);
        let df = fixed.derivative(0.0, &x, &u, &Loads::ZERO);
        assert!(dq[0] < df[0], "the source's fade leaves more linear surge damping at u = 1.5 m/s");
    }

    #[test]
    fn degenerate_quaternion_has_no_attitude() {
        let m = Remus100Quat::default();
        let mut x = m.nominal_state();
        let level = m.eta(&x);
        assert_eq!(&level[3..], &[0.0, 0.0, 0.0]);
        for i in 9..13 {
            x[i] = 0.0;
        }
        assert!(m.eta(&x)[3..].iter().all(|a| a.is_nan()));
        assert!(m.check_domain(&x, &[0.0; 3]).is_err());
    }
}
