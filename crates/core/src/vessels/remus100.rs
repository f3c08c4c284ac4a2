//! REMUS 100 AUV: 6-DOF model with Euler-angle or unit-quaternion attitude (Allen et al. 2000;
//! Fossen 2027 ch. 8; MSS `remus100.m`; spec `remus100.md`). L = 1.6 m, D = 0.19 m, 31.9 kg.

use crate::added_mass::imlay61;
use crate::angle::sat;
use crate::crossflow::{cross_flow_drag_cd_real, cylinder_drag_real, cylinder_kappa};
use crate::current::surface_current_body;
use crate::damping::damping_submerged;
use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, rzyx_rows};
use crate::lane_form::{mat3_vec, mat6_vec, rows3, rows6, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::lift_drag::{force_lift_drag_real, lift_drag_constants};
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::restoring::{g_rvect_real, gravity_wgs84};
use crate::rigid_body::{coriolis_rb_times_real, spheroid};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector4};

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
    mrb: Matrix6<f64>,
    ma: Matrix6<f64>,
    /// What the equations read (built with the model).
    coef: Remus100Coef<f64>,
}

crate::lane_coefficients! {
    /// What the REMUS equations read: the parameters by their names; the spheroid's semi-axis a,
    /// mass m and weight W (= B); S = S_factor L D and C_D0 of the lift-drag model with its
    /// C_Lα and π e AR; ρD⁴, ρD⁵ of the propeller and its K_T, K_Q slopes (K_max − K_0)/J_max;
    /// the cross-flow κ of both regimes; `corrected` (1: the corrected surge fade, else 0); I_g,
    /// the symmetrised M_A, M⁻¹ and the linear damping D, row by row.
    pub struct Remus100Coef {
        rho, D_auv, L_auv, z_G, a, s, m, w, cd_0, cl_alpha, induced,
        D_prop, rho_d4, rho_d5, Va_factor, KT_0, KQ_0, kt_slope, kq_slope, t_prop, K_prop_div,
        S_fin, CL_delta_r, CL_delta_s, fade, delta_max, n_max, kappa_sub, kappa_super, corrected;
        ig[9], ma_sym[36], minv[36], d[36]
    }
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
        let minv = m_tot.try_inverse().ok_or("the mass matrix is singular")?;
        let (cl_alpha, induced) = lift_drag_constants(p.D_auv, s);
        let (kappa_sub, kappa_super) = cylinder_kappa(p.L_auv, p.D_auv);
        let coef = Remus100Coef {
            rho: p.rho,
            D_auv: p.D_auv,
            L_auv: p.L_auv,
            z_G: zg,
            a,
            s,
            m,
            w,
            cd_0: p.Cd * std::f64::consts::PI * b * b / s,
            cl_alpha,
            induced,
            D_prop: p.D_prop,
            rho_d4: p.rho * p.D_prop.powi(4),
            rho_d5: p.rho * p.D_prop.powi(5),
            Va_factor: p.Va_factor,
            KT_0: p.KT_0,
            KQ_0: p.KQ_0,
            kt_slope: (p.KT_max - p.KT_0) / p.Ja_max,
            kq_slope: (p.KQ_max - p.KQ_0) / p.Ja_max,
            t_prop: p.t_prop,
            K_prop_div: p.K_prop_div,
            S_fin: p.S_fin,
            CL_delta_r: p.CL_delta_r,
            CL_delta_s: p.CL_delta_s,
            fade: p.fade,
            delta_max: p.delta_max,
            n_max: p.n_max,
            kappa_sub,
            kappa_super,
            corrected: if p.corrected_surge_fade { 1.0 } else { 0.0 },
            ig: rows3(&ig),
            ma_sym: rows6(&((ma + ma.transpose()) * 0.5)),
            minv: rows6(&minv),
            d: rows6(&d),
        };
        Ok(Remus100Dynamics { mrb, ma, coef, p: p.clone() })
    }

    /// Mass matrix M = M_RB + M_A.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        self.mrb + self.ma
    }

    /// Domain: the source's surge fade √(u + v²) is complex for u < −v².
    fn check(&self, u: f64, v: f64) -> Result<(), String> {
        if !fade_in_domain(&self.coef, u, v) {
            return Err(format!(
                "u = {u} m/s < -v^2: the source's surge damping fade sqrt(u + v^2) is complex (set corrected_surge_fade for sqrt(u^2 + v^2))"
            ));
        }
        Ok(())
    }
}

/// Per lane: the hull is not wholly out of the water, z ≥ −D/2 (the model is of a submerged
/// craft: it has no free surface, and above it would fly on).
#[inline(always)]
fn submerged<R: Real>(c: &Remus100Coef<R>, z: R) -> R::Mask {
    !z.lt(c.D_auv * (-0.5))
}

/// The scalar form of [`submerged`], with the reason.
fn check_submerged(z: f64, d: f64) -> Result<(), String> {
    if z < -0.5 * d {
        return Err(format!(
            "z = {z} m < -D/2 = {} m: the hull has left the water (the model has no free surface)",
            -0.5 * d
        ));
    }
    Ok(())
}

/// Per lane: the surge fade is real (the corrected fade always is; the source's √(u + v²) needs
/// u ≥ −v²).
#[inline(always)]
fn fade_in_domain<R: Real>(c: &Remus100Coef<R>, u: R, v: R) -> R::Mask {
    u.lit(0.5).lt(c.corrected) | !(u + v * v).lt(u.lit(0.0))
}

/// ν̇ for velocity ν (over ground), the third row `r3` = [R₃₁, R₃₂, R₃₃] of the rotation body →
/// NED, inputs [δ_r, δ_s, n (rpm)], the current [u_c, v_c, w_c] in the source's truncated form
/// and environmental τ (spec §4): ν̇ = [r v_c, −r u_c, 0, 0, 0, 0] + M⁻¹(τ + τ_LD + τ_cf − C(ν_r)ν_r
/// − D(ν_r)ν_r − g(R)), with C = C_RB(ν₂) + C_A(ν_r) (the source's zeroed C_A entries, §8).
#[inline(always)]
#[allow(non_snake_case)] // the source's symbols
fn nu_dot<R: Real>(c: &Remus100Coef<R>, nu: [R; 6], r3: [R; 3], ui: [R; 3], cur: [R; 3], tau_env: [R; 6]) -> [R; 6] {
    let zero = nu[0].lit(0.0);
    let delta_r = sat(ui[0], c.delta_max);
    let delta_s = sat(ui[1], c.delta_max);
    let n_p = sat(ui[2], c.n_max) / 60.0;
    let [uc, vc, wc] = cur;
    let rr = nu[5];
    let nu_r = [nu[0] - uc, nu[1] - vc, nu[2] - wc, nu[3], nu[4], nu[5]];
    let alpha = nu_r[2].atan2(nu_r[0]);
    let u_r = (nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
    let u = (nu[0] * nu[0] + nu[1] * nu[1] + nu[2] * nu[2]).sqrt();
    // propeller: linearised Wageningen KT(J), KQ(J) ahead, advance speed from the absolute speed
    let va = c.Va_factor * u;
    let n_abs = n_p.abs();
    let ahead = zero.lt(n_p);
    let (kt, kq) = (c.KT_0 * n_abs * n_p, c.KQ_0 * n_abs * n_p);
    let x_prop = c.rho_d4 * R::select(ahead, kt + c.kt_slope * (va / c.D_prop) * n_abs, kt);
    let k_prop = c.rho_d5 * R::select(ahead, kq + c.kq_slope * (va / c.D_prop) * n_abs, kq);
    // Coriolis: C_RB(ν₂) of the spheroid, C_A(ν_r) = [0 −S(a₁); −S(a₁) −S(a₂)], a = M_A ν_r, with
    // the source's zeroed entries (4,2), (2,4), (4,0), (0,4), (5,0), (0,5), (5,1), (1,5): what
    // remains of C_A ν_r
    let crb = coriolis_rb_times_real(c.m, &c.ig, [zero, zero, c.z_G], [nu[3], nu[4], nu[5]], nu_r);
    let am = mat6_vec(&c.ma_sym, nu_r);
    let [_, v1, v2, v3, v4, v5] = nu_r;
    let ca = [
        zero,
        -am[2] * v3,
        am[1] * v3,
        am[2] * v1 - am[1] * v2 + am[5] * v4 - am[4] * v5,
        -am[5] * v3 + am[3] * v5,
        am[4] * v3 - am[3] * v4,
    ];
    // damping with the surge fade exp(−fade U_g)
    let ug2 = R::select(zero.lit(0.5).lt(c.corrected), nu[0] * nu[0] + nu[1] * nu[1], nu[0] + nu[1] * nu[1]);
    let u_g = ug2.max(zero).sqrt();
    let mut d = c.d;
    d[0] = d[0] * (-(c.fade * u_g)).exp();
    let dn = mat6_vec(&d, nu_r);
    let [x_ld, z_ld] = force_lift_drag_real(c.cl_alpha, c.induced, c.s, c.cd_0, alpha, u_r);
    let cd = cylinder_drag_real(c.L_auv, c.kappa_sub, c.kappa_super, nu_r[1], nu_r[2]);
    let [y_cf, z_cf, m_cf, n_cf] = cross_flow_drag_cd_real(c.L_auv, c.D_auv, cd, [nu_r[1], nu_r[2], nu_r[4], nu_r[5]]);
    let g = g_rvect_real(c.w, c.w, r3, [zero, zero, c.z_G], [zero; 3]);
    // control surfaces at x = −a
    let u_rh2 = nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1];
    let u_rv2 = nu_r[0] * nu_r[0] + nu_r[2] * nu_r[2];
    let (a_r, a_s) = (c.S_fin * 2.0, c.S_fin * 2.0);
    let (x_r, x_s) = (-c.a, -c.a);
    let xr = -(c.rho * 0.5) * u_rh2 * a_r * c.CL_delta_r * delta_r * delta_r;
    let xs = -(c.rho * 0.5) * u_rv2 * a_s * c.CL_delta_s * delta_s * delta_s;
    let yr = -(c.rho * 0.5) * u_rh2 * a_r * c.CL_delta_r * delta_r;
    let zs = -(c.rho * 0.5) * u_rv2 * a_s * c.CL_delta_s * delta_s;
    let tau = [
        (-c.t_prop + 1.0) * x_prop + xr + xs + tau_env[0],
        yr + tau_env[1],
        zs + tau_env[2],
        k_prop / c.K_prop_div + tau_env[3],
        -x_s * zs + tau_env[4],
        x_r * yr + tau_env[5],
    ];
    let tau_ld = [x_ld, zero, z_ld, zero, zero, zero];
    let tau_cf = [zero, y_cf, z_cf, zero, m_cf, n_cf];
    let mut f = [zero; 6];
    for i in 0..6 {
        f[i] = tau[i] + tau_ld[i] + tau_cf[i] - (crb[i] + ca[i]) - dn[i] - g[i];
    }
    let acc = mat6_vec(&c.minv, f);
    [rr * vc + acc[0], -(rr * uc) + acc[1], acc[2], acc[3], acc[4], acc[5]]
}

/// The source's truncated current in {b} and τ_env of `loads` at heading ψ: [u_c, v_c] =
/// V_c[cos(β_c − ψ), sin(β_c − ψ)], w_c the NED vertical component taken as body heave.
#[inline(always)]
fn current_and_tau<R: Real>(l: &RealLoads<R>, psi: R) -> ([R; 3], [R; 6]) {
    let (spsi, cpsi) = psi.sin_cos();
    let [uc, vc] = surface_current_body(spsi, cpsi, &l.current_ned);
    ([uc, vc, l.current_ned[2]], l.tau)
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

impl LaneForm<Remus100> for Remus100 {
    const ACTIVE: bool = true;
    /// One copy of the derivative per instruction set (see [`LaneForm::INLINE`]).
    const INLINE: bool = false;
    type Coef<R: Real> = Remus100Coef<R>;

    /// ψ = x[11], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[11], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> Remus100Coef<Lanes<I>> {
        Remus100Coef::gather_of(isa, models, |m| &m.dynamics.coef)
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &Remus100Coef<R>,
        _t: f64,
        x: &RealVec<R, 12>,
        u: &RealVec<R, 3>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 12> {
        let zero = x[0].lit(0.0);
        let (phi, theta, psi) = (x[9], x[10], x[11]);
        let r = rzyx_rows(phi, theta, psi);
        let (cur, tau) = match loads {
            None => ([zero; 3], [zero; 6]),
            Some(l) => current_and_tau(l, psi),
        };
        let nu = [x[0], x[1], x[2], x[3], x[4], x[5]];
        let nd = nu_dot(c, nu, [r[6], r[7], r[8]], [u[0], u[1], u[2]], cur, tau);
        let p = mat3_vec(&r, [x[0], x[1], x[2]]);
        let er = euler_rates(phi, theta, x[3], x[4], x[5]);
        RealVec([nd[0], nd[1], nd[2], nd[3], nd[4], nd[5], p[0], p[1], p[2], er[0], er[1], er[2]])
    }

    /// |cos θ| > [`crate::vessel::PITCH_SINGULARITY_COS`], a real surge fade, and in the water.
    #[inline(always)]
    fn in_domain<R: Real>(c: &Remus100Coef<R>, x: &RealVec<R, 12>, _current_ned: &[R; 3]) -> R::Mask {
        crate::lane_form::pitch_in_domain(x[10]) & fade_in_domain(c, x[0], x[1]) & submerged(c, x[8])
    }
}

impl Vessel for Remus100 {
    type Lanes = Self;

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
        .with_stern_plane(1, None)
        .with_shaft(2, None)
        .with_ship(Some(p.L_auv), Some(p.u_nominal))
        .with_beam(p.D_auv)
    }

    #[inline]
    fn derivative(&self, t: f64, x: &Remus100State, u: &Remus100Input, loads: &Loads) -> Remus100State {
        let l = RealLoads::of(loads);
        let c = &self.dynamics.coef;
        Remus100State::from_real(&<Self as LaneForm<Self>>::derivative(c, t, &x.to_real(), &u.to_real(), l.as_ref()))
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
        check_submerged(x[8], self.dynamics.p.D_auv)?;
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

impl LaneForm<Remus100Quat> for Remus100Quat {
    const ACTIVE: bool = true;
    /// One copy of the derivative per instruction set (see [`LaneForm::INLINE`]).
    const INLINE: bool = false;
    type Coef<R: Real> = Remus100Coef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> Remus100Coef<Lanes<I>> {
        Remus100Coef::gather_of(isa, models, |m| &m.dynamics.coef)
    }

    /// R(q) = I + 2η S(ε) + 2 S(ε)² and q̇ = T(q) ω (Fossen 2021 eqs. 2.72, 2.86); ψ of the
    /// quaternion (for the current) as `quat_yaw`.
    #[inline(always)]
    fn derivative<R: Real>(
        c: &Remus100Coef<R>,
        _t: f64,
        x: &RealVec<R, 13>,
        u: &RealVec<R, 3>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 13> {
        let zero = x[0].lit(0.0);
        let (eta, e1, e2, e3) = (x[9], x[10], x[11], x[12]);
        let (two_eta, two_e1, two_e2) = (eta * 2.0, e1 * 2.0, e2 * 2.0);
        let r = [
            -((e2 * e2 + e3 * e3) * 2.0) + 1.0,
            two_e1 * e2 - two_eta * e3,
            two_e1 * e3 + two_eta * e2,
            two_e1 * e2 + two_eta * e3,
            -((e1 * e1 + e3 * e3) * 2.0) + 1.0,
            two_e2 * e3 - two_eta * e1,
            two_e1 * e3 - two_eta * e2,
            two_e2 * e3 + two_eta * e1,
            -((e1 * e1 + e2 * e2) * 2.0) + 1.0,
        ];
        let (cur, tau) = match loads {
            None => ([zero; 3], [zero; 6]),
            // ψ of the quaternion (as `quat_yaw`)
            Some(l) => current_and_tau(l, ((eta * e3 + e1 * e2) * 2.0).atan2(-((e2 * e2 + e3 * e3) * 2.0) + 1.0)),
        };
        let nu = [x[0], x[1], x[2], x[3], x[4], x[5]];
        let nd = nu_dot(c, nu, [r[6], r[7], r[8]], [u[0], u[1], u[2]], cur, tau);
        let p = mat3_vec(&r, [x[0], x[1], x[2]]);
        let (wp, wq, wr) = (x[3] * 0.5, x[4] * 0.5, x[5] * 0.5);
        RealVec([
            nd[0],
            nd[1],
            nd[2],
            nd[3],
            nd[4],
            nd[5],
            p[0],
            p[1],
            p[2],
            -e1 * wp - e2 * wq - e3 * wr,
            eta * wp - e3 * wq + e2 * wr,
            e3 * wp + eta * wq - e1 * wr,
            -e2 * wp + e1 * wq + eta * wr,
        ])
    }

    /// ‖q‖ within 10⁻⁶ of 1, a real surge fade, and in the water.
    #[inline(always)]
    fn in_domain<R: Real>(c: &Remus100Coef<R>, x: &RealVec<R, 13>, _current_ned: &[R; 3]) -> R::Mask {
        let n = quat_norm(x);
        !n.lit(1e-6).lt((n - 1.0).abs()) & fade_in_domain(c, x[0], x[1]) & submerged(c, x[8])
    }

    /// q / ‖q‖ (a zero quaternion is left as it is, and fails the domain check).
    #[inline(always)]
    fn normalize<R: Real>(_c: &Remus100Coef<R>, x: &mut RealVec<R, 13>) {
        let n = quat_norm(x);
        let positive = n.lit(0.0).lt(n);
        for i in 9..13 {
            x[i] = R::select(positive, x[i] / n, x[i]);
        }
    }
}

/// ‖q‖ of the state's quaternion.
#[inline(always)]
fn quat_norm<R: Real>(x: &RealVec<R, 13>) -> R {
    (x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12]).sqrt()
}

impl Vessel for Remus100Quat {
    type Lanes = Self;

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
        .with_stern_plane(1, None)
        .with_shaft(2, None)
        .with_ship(Some(p.L_auv), Some(p.u_nominal))
        .with_beam(p.D_auv)
    }

    #[inline]
    fn derivative(&self, t: f64, x: &Remus100QuatState, u: &Remus100Input, loads: &Loads) -> Remus100QuatState {
        let l = RealLoads::of(loads);
        let c = &self.dynamics.coef;
        Remus100QuatState::from_real(&<Self as LaneForm<Self>>::derivative(
            c,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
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
        let mut r = x.to_real();
        <Self as LaneForm<Self>>::normalize(&self.dynamics.coef, &mut r);
        *x = Remus100QuatState::from_real(&r);
    }

    fn check_domain(&self, x: &Remus100QuatState, _current_ned: &[f64; 3]) -> Result<(), String> {
        let n = (x[9] * x[9] + x[10] * x[10] + x[11] * x[11] + x[12] * x[12]).sqrt();
        if (n - 1.0).abs() > 1e-6 {
            return Err(format!("quaternion norm {n} is not 1"));
        }
        check_submerged(x[8], self.dynamics.p.D_auv)?;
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
