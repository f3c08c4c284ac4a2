//! Offshore supply vessel: 6-DOF nonlinear model with two bow tunnel and two stern azimuth
//! thrusters (Fossen 2021 eqs. 6.111–6.116, §11.2.1; MSS `osv.m`; spec `osv.md`). L = 83 m.

use crate::added_mass::surge_added_mass_soding;
use crate::crossflow::{cross_flow_drag_cd_real, hoerner};
use crate::damping::damping_surface;
use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, rzyx_rows};
use crate::lane_form::{mat3_vec, mat6_vec, rows3, rows6, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::restoring::gmtrx;
use crate::rigid_body::{coriolis_rb_times_real, m2c_times_real, rbody};
use crate::vessel::{signals_6dof, Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector4};

/// State `[u v w p q r x y z phi theta psi]` (m/s, rad/s, m, rad).
pub type OsvState = SVector<f64, 12>;
/// Input `[n1_rpm, n2_rpm, n3_rpm, n4_rpm, alpha1, alpha2]`: tunnel thrusters 1, 2 and azimuth
/// thrusters 3 (starboard), 4 (port) propeller speeds (rpm), azimuth angles (rad, 0 = forward).
pub type OsvInput = SVector<f64, 6>;

crate::model_params! {
    /// OSV parameters (spec §3, §5): main dimensions, hydrostatics, added mass, damping, the
    /// four thrusters and the option of spec §8.
    pub struct OsvParams {
        L: f64 = 83.0, "m", POSITIVE, "length L";
        B: f64 = 18.0, "m", POSITIVE, "beam B";
        T: f64 = 5.0, "m", POSITIVE, "draft T";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
        Cb: f64 = 0.65, "-", [1e-3, 1.0], "block coefficient";
        Cw: f64 = 0.8, "-", [1e-3, 1.0], "waterplane-area coefficient";
        r_bg: Vector3<f64> = Vector3::new(-4.5, 0.0, -1.2), "m", ANY, "CG from the origin CO";
        x_b: f64 = -4.5, "m", ANY, "CB x from CO (its z = T - KB)";
        I_L_factor: f64 = 0.7, "-", POSITIVE, "longitudinal waterplane inertia I_L = I_L_factor L^3 B / 12";
        LCF: f64 = -0.5, "m", ANY, "longitudinal centre of flotation x";
        R44_B: f64 = 0.35, "-", POSITIVE, "roll radius of gyration / B";
        R55_L: f64 = 0.25, "-", POSITIVE, "pitch radius of gyration / L";
        R66_L: f64 = 0.25, "-", POSITIVE, "yaw radius of gyration / L";
        M_A: Matrix6<f64> = MA_SOURCE * 1e9, "kg, kg m, kg m^2", ANY, "added-mass matrix";
        T_surge: f64 = 100.0, "s", POSITIVE, "surge time constant (X_u = -(m + A11)/T_surge)";
        T_sway: f64 = 100.0, "s", POSITIVE, "sway time constant";
        T_yaw: f64 = 1.0, "s", POSITIVE, "yaw time constant";
        zeta_roll: f64 = 0.15, "-", NON_NEGATIVE, "roll relative damping";
        zeta_pitch: f64 = 0.3, "-", NON_NEGATIVE, "pitch relative damping";
        U_max: f64 = 7.7, "m/s", POSITIVE, "maximum speed: X_uu = -(K_max3 + K_max4)/U_max^2";
        K_max: Vector4<f64> = Vector4::new(300e3, 300e3, 420e3, 655e3), "N", NON_NEGATIVE, "thrust of each thruster at its n_max";
        n_max: Vector4<f64> = Vector4::new(140.0, 140.0, 150.0, 200.0), "rpm", POSITIVE, "propeller speed of each thruster's K_max";
        l_x: Vector4<f64> = Vector4::new(37.0, 35.0, -83.0 / 2.0, -83.0 / 2.0), "m", ANY, "thruster x positions";
        l_y: Vector4<f64> = Vector4::new(0.0, 0.0, 7.0, -7.0), "m", ANY, "thruster y positions";
        corrected_added_mass_coriolis: bool = false, "0/1", FLAG, "1: C_A(nu_r) on the relative velocity; 0 (default): the source's C_A(nu)";
    }
}

/// The source's added mass /1e9 (spec §5).
#[rustfmt::skip]
const MA_SOURCE: Matrix6<f64> = Matrix6::new(
    0.0006, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0020, 0.0, 0.0031, 0.0, -0.0091,
    0.0, 0.0, 0.0083, 0.0, 0.0907, 0.0,
    0.0, 0.0031, 0.0, 0.0748, 0.0, -0.1127,
    0.0, 0.0, 0.0907, 0.0, 3.9875, 0.0,
    0.0, -0.0091, 0.0, -0.1127, 0.0, 1.2416,
);

/// The OSV (the constants of spec §3 computed once from its parameters).
///
/// $$\dot\nu = \dot\nu_c + M^{-1}\big(\tau_{thr} + \tau_{drag} + \tau_{cf} - (C_{RB} + C_A + D)\nu_r - G\eta\big),\quad \dot\eta = J(\eta)\nu$$
/// with C_A = m2c(M_A, ν) on the absolute velocity (source quirk, kept), D(1,1) = 0 and the
/// blended surge drag X_s = σX_u u_r + (1 − σ)X_uu|u_r|u_r, σ = 1 − tanh(u_r/2), Hoerner
/// cross-flow, thrust K_i |n_i| n_i through the thrust configuration matrix. No actuator limits
/// (as the source); propeller speeds in rpm. Environmental forces `loads.tau` add to τ.
#[derive(Clone, Debug, PartialEq)]
pub struct Osv {
    p: OsvParams,
    m: Matrix6<f64>,
    minv: Matrix6<f64>,
    ma: Matrix6<f64>,
    d: Matrix6<f64>,
    g: Matrix6<f64>,
    mass: f64,
    r_bg: Vector3<f64>,
    gyration: [f64; 3],
    xu: f64,
    xuu: f64,
    /// Added-mass Coriolis C_A(ν_r) on the relative velocity instead of the source's C_A(ν)
    /// (spec §8); off by default to match the source.
    corrected_added_mass_coriolis: bool,
    /// What the equations read (built with the model).
    coef: OsvCoef<f64>,
}

crate::lane_coefficients! {
    /// What the OSV's equations read: mass, surge drag X_u and X_uu, Hoerner's C_d of B/T, L and
    /// T, `corrected` (1: C_A(ν_r), else the source's C_A(ν)), the thrusters' k = K_max/n_max²
    /// and positions, and the matrices row by row.
    pub struct OsvCoef {
        mass, xu, xuu, cd, length, draft, corrected;
        k[4], l_x[4], l_y[4], ig[9], r_bg[3], ma[36], minv[36], d[36], g[36]
    }
}

impl Default for Osv {
    fn default() -> Self {
        Self::new()
    }
}

impl Osv {
    /// The OSV with the source's constants.
    pub fn new() -> Self {
        Osv::build(OsvParams::default()).unwrap_or_else(|| unreachable!("the source's M has full rank"))
    }

    #[allow(non_snake_case)] // the source's symbols
    fn build(p: OsvParams) -> Option<Self> {
        let (L, B, T, RHO, CB) = (p.L, p.B, p.T, p.rho, p.Cb);
        let nabla = CB * L * B * T;
        let mass = RHO * nabla;
        let r_bg = p.r_bg;
        let cw = p.Cw;
        let awp = cw * B * L;
        let kb = (1.0 / 3.0) * (5.0 * T / 2.0 - nabla / awp);
        let k_ms = 6.0 * cw * cw * cw / ((1.0 + cw) * (1.0 + 2.0 * cw));
        let r_bb = Vector3::new(p.x_b, 0.0, T - kb);
        let bg = r_bb[2] - r_bg[2];
        let i_t = k_ms * B * B * B * L / 12.0;
        let i_l = p.I_L_factor * L * L * L * B / 12.0;
        let gm_t = i_t / nabla - bg;
        let gm_l = i_l / nabla - bg;
        let g = gmtrx(nabla, awp, gm_t, gm_l, p.LCF, &Vector3::zeros());
        let gyration = [p.R44_B * B, p.R55_L * L, p.R66_L * L];
        let (mrb, _) = rbody(mass, gyration[0], gyration[1], gyration[2], &Vector3::zeros(), &r_bg);
        let ma = p.M_A;
        let m = mrb + ma;
        let mut d = damping_surface([p.T_surge, p.T_sway, p.T_yaw], [p.zeta_roll, p.zeta_pitch], &m, &g);
        d[(0, 0)] = 0.0;
        let a11 = surge_added_mass_soding(mass, L, RHO);
        let thrust_max = p.K_max[2] + p.K_max[3];
        let mut osv = Osv {
            minv: m.try_inverse()?,
            m,
            ma,
            d,
            g,
            mass,
            r_bg,
            gyration,
            xu: -(mass + a11) / p.T_surge,
            xuu: -thrust_max / (p.U_max * p.U_max),
            corrected_added_mass_coriolis: p.corrected_added_mass_coriolis,
            p,
            coef: OsvCoef::zeroed(),
        };
        osv.coef = osv.lane_coef();
        Some(osv)
    }

    fn lane_coef(&self) -> OsvCoef<f64> {
        let p = &self.p;
        let [r44, r55, r66] = self.gyration;
        let ig = Matrix3::from_diagonal(&Vector3::new(r44 * r44, r55 * r55, r66 * r66)) * self.mass;
        OsvCoef {
            mass: self.mass,
            xu: self.xu,
            xuu: self.xuu,
            cd: hoerner(p.B, p.T),
            length: p.L,
            draft: p.T,
            corrected: if self.corrected_added_mass_coriolis { 1.0 } else { 0.0 },
            k: std::array::from_fn(|i| p.K_max[i] / (p.n_max[i] * p.n_max[i])),
            l_x: std::array::from_fn(|i| p.l_x[i]),
            l_y: std::array::from_fn(|i| p.l_y[i]),
            ig: rows3(&ig),
            r_bg: [self.r_bg[0], self.r_bg[1], self.r_bg[2]],
            ma: rows6(&self.ma),
            minv: rows6(&self.minv),
            d: rows6(&self.d),
            g: rows6(&self.g),
        }
    }

    /// Mass matrix M = M_RB + M_A.
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m
    }

    /// The four thrusters (tunnels 1, 2 to starboard; azimuths 3, 4 turned by α₁, α₂) with k =
    /// K_max/n_max², and M and D in surge, sway, yaw at rest: D₁₁ = −X_u (the surge drag is
    /// X_u u_r at u_r = 0).
    pub fn thrusters(&self) -> crate::vessel::Thrusters {
        let p = &self.p;
        let units = (0..4)
            .map(|i| crate::vessel::Thruster {
                speed: i,
                azimuth: (i >= 2).then_some(i + 2),
                direction: if i < 2 { std::f64::consts::FRAC_PI_2 } else { 0.0 },
                position: [p.l_x[i], p.l_y[i]],
                k: p.K_max[i] / (p.n_max[i] * p.n_max[i]),
                n_max: p.n_max[i],
            })
            .collect();
        let dof = [0, 1, 5];
        let mass = std::array::from_fn(|i| std::array::from_fn(|j| self.m[(dof[i], dof[j])]));
        let mut damping: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| self.d[(dof[i], dof[j])]));
        damping[0][0] = -self.xu;
        crate::vessel::Thrusters { units, mass, damping }
    }

    /// Body forces [X, Y, N] of the thrusters for speeds n (rpm) and azimuth angles (rad).
    pub fn thruster_forces(&self, u: &OsvInput) -> [f64; 3] {
        thruster_forces(&self.coef, &u.to_real())
    }

    /// The source function with its current arguments V_c (m/s), β_c (rad).
    pub fn native_derivative(&self, x: &[f64; 12], u: [f64; 6], v_c: f64, beta_c: f64) -> [f64; 12] {
        let psi = x[11];
        let vc = [v_c * (beta_c - psi).cos(), v_c * (beta_c - psi).sin()];
        dynamics(&self.coef, &RealVec(*x), &RealVec(u), vc, [0.0; 6]).0
    }
}

/// [X, Y, N] (N, N·m) of the four thrusters: T_i = k_i |n_i| n_i, the azimuths α₁, α₂ turning
/// thrusters 3 and 4 (`u` = [n₁ n₂ n₃ n₄ α₁ α₂], rpm and rad).
#[inline(always)]
fn thruster_forces<R: Real>(c: &OsvCoef<R>, u: &RealVec<R, 6>) -> [R; 3] {
    let (s1, c1) = u[4].sin_cos();
    let (s2, c2) = u[5].sin_cos();
    let (l_x, l_y) = (&c.l_x, &c.l_y);
    let f = [
        c.k[0] * u[0].abs() * u[0],
        c.k[1] * u[1].abs() * u[1],
        c.k[2] * u[2].abs() * u[2],
        c.k[3] * u[3].abs() * u[3],
    ];
    [
        c1 * f[2] + c2 * f[3],
        f[0] + f[1] + s1 * f[2] + s2 * f[3],
        l_x[0] * f[0] + l_x[1] * f[1] + (l_x[2] * s1 - l_y[2] * c1) * f[2] + (l_x[3] * s2 - l_y[3] * c2) * f[3],
    ]
}

/// The OSV's ν̇ and η̇ (the equations of [`Osv`]) with the current (u_c, v_c) in {b} (m/s) and
/// the environmental forces `te`, over [`Real`]. The surge blend σ = 1 − tanh(u_r/2) is evaluated
/// as 2/(e^{u_r} + 1) (the same function).
#[inline(always)]
fn dynamics<R: Real>(c: &OsvCoef<R>, x: &RealVec<R, 12>, u: &RealVec<R, 6>, vc: [R; 2], te: [R; 6]) -> RealVec<R, 12> {
    let (p, q, r) = (x[3], x[4], x[5]);
    let zero = p.lit(0.0);
    let nu = [x[0], x[1], x[2], p, q, r];
    let nu_r = [x[0] - vc[0], x[1] - vc[1], x[2], p, q, r];
    let nu_c_dot = [vc[1] * r, -vc[0] * r, vc[0] * q - vc[1] * p];
    // C_RB(ν₂) ν_r and C_A(ν or ν_r) ν_r without forming the matrices
    let crb = coriolis_rb_times_real(c.mass, &c.ig, c.r_bg, [p, q, r], nu_r);
    let corrected = zero.lit(0.5).lt(c.corrected);
    let mut nu_a = nu;
    for i in 0..2 {
        nu_a[i] = R::select(corrected, nu_r[i], nu[i]);
    }
    let ca = m2c_times_real(&c.ma, nu_a, nu_r);
    let ur = nu_r[0];
    let sigma = ur.lit(2.0) / (ur.exp() + 1.0);
    let x_s = sigma * c.xu * ur + (-sigma + 1.0) * c.xuu * ur.abs() * ur;
    let [cy, cz, cm, cn] = cross_flow_drag_cd_real(c.length, c.draft, c.cd, [nu_r[1], nu_r[2], nu_r[4], nu_r[5]]);
    let [tx, ty, tn] = thruster_forces(c, u);
    let tau = [tx + te[0], ty + te[1], te[2], te[3], te[4], tn + te[5]];
    let drag = [x_s, zero, zero, zero, zero, zero];
    let cf = [zero, cy, cz, zero, cm, cn];
    let eta = [x[6], x[7], x[8], x[9], x[10], x[11]];
    let (dn, ge) = (mat6_vec(&c.d, nu_r), mat6_vec(&c.g, eta));
    let mut f = [zero; 6];
    for i in 0..6 {
        f[i] = tau[i] + drag[i] + cf[i] - crb[i] - ca[i] - dn[i] - ge[i];
    }
    let acc = mat6_vec(&c.minv, f);
    let rot = rzyx_rows(x[9], x[10], x[11]);
    let pos = mat3_vec(&rot, [x[0], x[1], x[2]]);
    let er = euler_rates(x[9], x[10], p, q, r);
    RealVec([
        nu_c_dot[0] + acc[0],
        nu_c_dot[1] + acc[1],
        nu_c_dot[2] + acc[2],
        acc[3],
        acc[4],
        acc[5],
        pos[0],
        pos[1],
        pos[2],
        er[0],
        er[1],
        er[2],
    ])
}

impl LaneForm<Osv> for Osv {
    const ACTIVE: bool = true;
    /// One copy of the derivative per instruction set (see [`LaneForm::INLINE`]).
    const INLINE: bool = false;
    type Coef<R: Real> = OsvCoef<R>;

    /// ψ = x[11], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[11], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> OsvCoef<Lanes<I>> {
        OsvCoef::gather_of(isa, models, |m| &m.coef)
    }

    /// The current enters in {b}: (u_c, v_c) = (cos ψ v_N + sin ψ v_E, −sin ψ v_N + cos ψ v_E).
    #[inline(always)]
    fn derivative<R: Real>(
        c: &OsvCoef<R>,
        _t: f64,
        x: &RealVec<R, 12>,
        u: &RealVec<R, 6>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 12> {
        match loads {
            None => {
                let zero = x[0].lit(0.0);
                dynamics(c, x, u, [zero; 2], [zero; 6])
            }
            Some(l) => {
                let (spsi, cpsi) = x[11].sin_cos();
                dynamics(c, x, u, crate::current::surface_current_body(spsi, cpsi, &l.current_ned), l.tau)
            }
        }
    }

    /// |cos θ| > [`crate::vessel::PITCH_SINGULARITY_COS`].
    #[inline(always)]
    fn in_domain<R: Real>(_c: &OsvCoef<R>, x: &RealVec<R, 12>, _current_ned: &[R; 3]) -> R::Mask {
        crate::lane_form::pitch_in_domain(x[10])
    }
}

impl Vessel for Osv {
    type Lanes = Self;

    type State = OsvState;
    type Input = OsvInput;

    type Params = OsvParams;

    fn from_params(p: &OsvParams) -> CoreResult<Self> {
        check_all(p)?;
        Osv::build(p.clone())
            .ok_or_else(|| CoreError::Parameter { key: "M_A".into(), message: "the mass matrix M is singular".into() })
    }

    fn params(&self) -> &OsvParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            "osv",
            "Offshore supply vessel, 6-DOF nonlinear with 2 tunnel + 2 azimuth thrusters (Fossen 2021), L = 83 m, B = 18 m, T = 5 m",
            signals_6dof("down position"),
            vec![
                s("n1_rpm", "rpm", "bow tunnel thruster 1 (x = 37 m), 140 rpm gives 300 kN"),
                s("n2_rpm", "rpm", "bow tunnel thruster 2 (x = 35 m), 140 rpm gives 300 kN"),
                s("n3_rpm", "rpm", "starboard azimuth thruster (y = 7 m), 150 rpm gives 420 kN"),
                s("n4_rpm", "rpm", "port azimuth thruster (y = -7 m), 200 rpm gives 655 kN"),
                s("alpha1", "rad", "azimuth angle of thruster 3 (0 = forward)"),
                s("alpha2", "rad", "azimuth angle of thruster 4 (0 = forward)"),
            ],
        )
        .with_ship(Some(self.p.L), Some(0.0))
        .with_beam(self.p.B)
        .with_thrusters(self.thrusters())
    }

    #[inline]
    fn derivative(&self, t: f64, x: &OsvState, u: &OsvInput, loads: &Loads) -> OsvState {
        let l = RealLoads::of(loads);
        OsvState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &OsvState) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    #[inline]
    fn nu(&self, x: &OsvState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    fn nominal_state(&self) -> OsvState {
        OsvState::zeros()
    }

    fn check_domain(&self, x: &OsvState, _current_ned: &[f64; 3]) -> Result<(), String> {
        crate::vessel::check_pitch(x[10])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 12], u: [f64; 6], v_c: f64, beta_c: f64, e: [f64; 12]) {
        let d = Osv::new().native_derivative(&x, u, v_c, beta_c);
        for i in 0..12 {
            let ok = if e[i] == 0.0 { d[i].abs() < 1e-15 } else { ((d[i] - e[i]) / e[i]).abs() < 1e-12 };
            assert!(ok, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn mass_matrix_matches_the_spec() {
        let m = Osv::new().m;
        let e = [
            [5576887.5, 0.0, 0.0, 0.0, -5972265.0, 0.0],
            [0.0, 6976887.5, 0.0, 9072265.0, 0.0, -31495993.75],
            [0.0, 0.0, 13276887.5, 0.0, 113095993.75, 0.0],
            [0.0, 9072265.0, 0.0, 279499382.875, 0.0, -139575192.5],
            [-5972265.0, 0.0, 113095993.75, 0.0, 6238309814.09375, 0.0],
            [0.0, -31495993.75, 0.0, -139575192.5, 0.0, 3485243096.09375],
        ];
        for i in 0..6 {
            for j in 0..6 {
                let ok = if e[i][j] == 0.0 {
                    m[(i, j)].abs() < 1e-9
                } else {
                    ((m[(i, j)] - e[i][j]) / e[i][j]).abs() < 1e-12
                };
                assert!(ok, "M[{i},{j}] {:e} vs {:e}", m[(i, j)], e[i][j]);
            }
        }
    }

    #[test]
    fn corrected_added_mass_coriolis_uses_the_relative_velocity() {
        let o = Osv::new();
        let x = OsvState::from([3.0, 0.5, 0.1, 0.01, -0.005, 0.02, 10.0, -5.0, 0.2, 0.05, -0.02, 0.7]);
        let u = OsvInput::from([100.0, -80.0, 120.0, 150.0, 0.3, -0.2]);
        let still = Loads::ZERO;
        let current = Loads { tau: [0.0; 6], current_ned: [0.4, 0.3, 0.0] };
        let q0 = o.derivative(0.0, &x, &u, &still);
        let q1 = o.derivative(0.0, &x, &u, &current);
        let o = Osv::from_params(&OsvParams { corrected_added_mass_coriolis: true, ..OsvParams::default() }).unwrap();
        // without current nu_r = nu: both forms agree exactly
        assert_eq!(q0, o.derivative(0.0, &x, &u, &still));
        let c1 = o.derivative(0.0, &x, &u, &current);
        assert!((c1 - q1).abs().max() > 1e-6, "with a current the forms differ");
    }

    #[test]
    fn spot_values() {
        check([0.0; 12], [0.0; 6], 0.0, 0.0, [0.0; 12]);
        check(
            [5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 150.0, 200.0, 0.0, 0.0],
            0.0,
            0.0,
            [
                0.11204086364897528,
                0.0020074421515312172,
                -0.0010805624627422958,
                0.00018326514430494338,
                0.00012685247088650641,
                0.00049747050792418488,
                5.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        check(
            [3.0, 0.5, 0.1, 0.01, -0.005, 0.02, 10.0, -5.0, 0.2, 0.05, -0.02, 0.7],
            [100.0, -80.0, 120.0, 150.0, 0.3, -0.2],
            0.5,
            1.0,
            [
                0.13370504650261383,
                -0.11205413501155759,
                -0.48107441024212699,
                -0.029089632742091708,
                0.030501720562910603,
                -0.021832326220286677,
                1.9736712197758761,
                2.3087784005633067,
                0.18483563866511971,
                0.0096054452040600403,
                -0.0059933346873883983,
                0.01972905504102886,
            ],
        );
        check(
            [-1.0, 0.2, 0.0, 0.0, 0.0, -0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-140.0, 140.0, -150.0, -200.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2],
            0.0,
            0.0,
            [
                0.0099638608379217144,
                0.054816809074334685,
                -0.00014793531776365588,
                0.0019509130393771134,
                1.7366844802358046e-05,
                0.007897637389434109,
                -1.0,
                0.2,
                0.0,
                0.0,
                0.0,
                -0.01,
            ],
        );
    }
}
