//! Maritime Robotics Otter USV: 6-DOF catamaran with payload trim, pontoon hydrostatics and two
//! propellers (MSS `otter.m`; spec `otter.md`; Fossen 2021). L = 2.0 m, hull 55 kg.

use crate::added_mass::surge_added_mass_soding;
use crate::crossflow::{cross_flow_drag_cd_real, hoerner};
use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, hmtrx, rzyx_rows, skew};
use crate::lane_form::{mat3_vec, mat6_vec, rows3, rows6, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::rigid_body::{coriolis_rb_times_real, cross, m2c_times_real, rigid_body_matrices};
use crate::vessel::{signals_6dof, Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// State `[u v w p q r x y z phi theta psi]`: ν over ground (m/s, rad/s), then η in NED (m, rad).
pub type OtterState = SVector<f64, 12>;
/// Input `[n_left, n_right]`: propeller shaft speeds (rad/s); left faster turns to starboard.
pub type OtterInput = SVector<f64, 2>;

crate::model_params! {
    /// Otter parameters (spec §5): hull, pontoons, added-mass and damping ratios, propellers,
    /// and the payload with the options of spec §8.
    pub struct OtterParams {
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
        L: f64 = 2.0, "m", POSITIVE, "length L";
        B: f64 = 1.08, "m", POSITIVE, "beam B";
        m_hull: f64 = 55.0, "kg", POSITIVE, "hull mass";
        rg_hull: Vector3<f64> = Vector3::new(0.2, 0.0, -0.2), "m", ANY, "hull CG from CO";
        r44_B: f64 = 0.4, "-", POSITIVE, "roll radius of gyration / B";
        r55_L: f64 = 0.25, "-", POSITIVE, "pitch radius of gyration / L";
        r66_L: f64 = 0.25, "-", POSITIVE, "yaw radius of gyration / L";
        Yvdot_m: f64 = 1.5, "-", ANY, "sway added mass -Yvdot / m_hull";
        Zwdot_m: f64 = 1.0, "-", ANY, "heave added mass -Zwdot / m_hull";
        Kpdot_Ix: f64 = 0.2, "-", ANY, "roll added inertia -Kpdot / I_x";
        Mqdot_Iy: f64 = 0.8, "-", ANY, "pitch added inertia -Mqdot / I_y";
        Nrdot_Iz: f64 = 1.7, "-", ANY, "yaw added inertia -Nrdot / I_z";
        B_pont: f64 = 0.25, "m", POSITIVE, "pontoon beam";
        y_pont: f64 = 0.395, "m", ANY, "pontoon centre line (and propeller) y from CO";
        Cw_pont: f64 = 0.75, "-", [1e-3, 1.0], "pontoon waterplane-area coefficient";
        Cb_pont: f64 = 0.4, "-", [1e-3, 1.0], "pontoon block coefficient";
        I_L_factor: f64 = 0.8, "-", POSITIVE, "longitudinal waterplane inertia factor";
        LCF: f64 = -0.2, "m", ANY, "longitudinal centre of flotation x from CO";
        Umax: f64 = 6.0 * 0.5144, "m/s", POSITIVE, "maximum speed (6 knots): surge damping from the maximum thrust";
        T_sway: f64 = 1.0, "s", POSITIVE, "sway time constant";
        T_yaw: f64 = 1.0, "s", POSITIVE, "yaw time constant";
        zeta_heave: f64 = 0.3, "-", NON_NEGATIVE, "heave relative damping";
        zeta_roll: f64 = 0.2, "-", NON_NEGATIVE, "roll relative damping";
        zeta_pitch: f64 = 0.4, "-", NON_NEGATIVE, "pitch relative damping";
        Nrr_factor: f64 = 10.0, "s/rad", ANY, "nonlinear yaw damping N_r (1 + Nrr_factor |r|) r";
        k_pos: f64 = 0.02216 / 2.0, "N s^2/rad^2", POSITIVE, "propeller thrust coefficient, n > 0";
        k_neg: f64 = 0.01289 / 2.0, "N s^2/rad^2", POSITIVE, "propeller thrust coefficient, n <= 0";
        thrust_fwd_kgf: f64 = 24.4, "kgf", POSITIVE, "maximum forward thrust of the two propellers (sets n_max)";
        thrust_rev_kgf: f64 = 13.6, "kgf", POSITIVE, "maximum reverse thrust (sets n_min)";
        payload_mass: f64 = 25.0, "kg", [0.0, 100.0], "payload mass (documented 0-45 kg)";
        payload_x: f64 = 0.05, "m", [-1.0, 1.0], "payload x from CO (forward)";
        payload_y: f64 = 0.0, "m", [-1.0, 1.0], "payload y from CO (starboard)";
        payload_z: f64 = -0.35, "m", [-1.0, 1.0], "payload z from CO (down)";
        corrected_kinematics: bool = false, "0/1", FLAG, "1: J(eta) with the state's angles; 0 (default): the source's trim-shifted J(eta - eta_0)";
    }
}

/// The Otter with a payload of `payload_mass` kg at `payload_position` from CO (m).
///
/// $$\dot\nu = \dot\nu_c + M^{-1}\big(\tau + \tau_{damp} + \tau_{cf} - C(\nu_r)\nu_r - G(\eta - \eta_0)\big),\quad \dot\eta = J(\eta - \eta_0)\,\nu$$
/// with M = M_RB + M_A (payload in M_RB, hull mass in the Söding surge added mass),
/// C = C_RB(ν₂) + C_A(ν_r), pontoon hydrostatics G moved to the centre of flotation, linear
/// damping from time constants and natural frequencies plus N_r(1 + 10|r|)r, Hoerner cross-flow
/// drag by strips, and the payload's trim offset η₀ = [0 0 G₃₋₅⁻¹g₀ 0] (spec §4). Quirk kept: the
/// kinematics use the trim-shifted Euler angles. Thrust k n|n| with k = 0.01108 (n > 0) or
/// 0.006445, n clipped to [−101.7, 103.9] rad/s. Environmental forces `loads.tau` add to τ.
#[derive(Clone, Debug, PartialEq)]
pub struct Otter {
    p: OtterParams,
    payload_mass: f64,
    payload_position: Vector3<f64>,
    draft: f64,
    /// Hoerner's 2-D cross-flow drag coefficient of a pontoon (B/T is constant).
    cd_crossflow: f64,
    ig: Matrix3<f64>,
    rg: Vector3<f64>,
    m: Matrix6<f64>,
    minv: Matrix6<f64>,
    ma: Matrix6<f64>,
    g: Matrix6<f64>,
    g345_inv: Matrix3<f64>,
    damping: [f64; 6],
    n_min: f64,
    n_max: f64,
    /// Kinematics with the state's Euler angles J(η) instead of the source's trim-shifted
    /// J(η − η₀) (spec §8); off by default to match the source.
    corrected_kinematics: bool,
    /// What the equations read (built with the model).
    coef: OtterCoef<f64>,
}

crate::lane_coefficients! {
    /// What the Otter's equations read: total mass, damping, propeller and pontoon data, the
    /// payload's weight and position, and the matrices row by row; `corrected` is 1 for the
    /// corrected kinematics, else 0.
    pub struct OtterCoef {
        mass, nrr, n_min, n_max, k_pos, k_neg, y_pont, length, draft, cd, payload_weight, corrected;
        damping[6], ig[9], rg[3], payload_position[3], g345_inv[9], ma[36], minv[36], g[36]
    }
}

impl Default for Otter {
    /// The SIMotter configuration: 25 kg at [0.05, 0, −0.35] m.
    fn default() -> Self {
        Otter::build(OtterParams::default()).unwrap_or_else(|e| unreachable!("the default Otter is valid: {e}"))
    }
}

impl Otter {
    /// Shaft speed limits [n_min, n_max] (rad/s).
    pub fn shaft_limits(&self) -> [f64; 2] {
        [self.n_min, self.n_max]
    }

    /// Mass matrix M (spec §5 for the default payload).
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m
    }

    /// An Otter carrying `payload_mass` kg (0–100) at `payload_position` (m, each within ±1 m).
    pub fn new(payload_mass: f64, payload_position: [f64; 3]) -> Result<Self, String> {
        let [payload_x, payload_y, payload_z] = payload_position;
        let p = OtterParams { payload_mass, payload_x, payload_y, payload_z, ..OtterParams::default() };
        Otter::from_params(&p).map_err(|e| e.to_string())
    }

    #[allow(non_snake_case)] // the source's symbols
    fn build(p: OtterParams) -> Result<Self, String> {
        let (G, RHO, L, B, M_HULL) = (p.g, p.rho, p.L, p.B, p.m_hull);
        let (B_PONT, Y_PONT, CW_PONT, CB_PONT, LCF) = (p.B_pont, p.y_pont, p.Cw_pont, p.Cb_pont, p.LCF);
        let mp = p.payload_mass;
        let rp = Vector3::new(p.payload_x, p.payload_y, p.payload_z);
        let rg_hull = p.rg_hull;
        let (r44, r55, r66) = (p.r44_B * B, p.r55_L * L, p.r66_L * L);
        let nabla = (M_HULL + mp) / RHO;
        let t = nabla / (2.0 * CB_PONT * B_PONT * L);
        let ig_cg = Matrix3::from_diagonal(&Vector3::new(r44 * r44, r55 * r55, r66 * r66)) * M_HULL;
        let rg = (rg_hull * M_HULL + rp * mp) / (M_HULL + mp);
        let (r_hull, r_pay) = (rg_hull - rg, rp - rg);
        let ig = ig_cg - skew(&r_hull) * skew(&r_hull) * M_HULL - skew(&r_pay) * skew(&r_pay) * mp;
        let (mrb, _) = rigid_body_matrices(M_HULL + mp, &ig, &rg, &Vector3::zeros());
        let xudot = -surge_added_mass_soding(M_HULL, L, RHO);
        let ma = Matrix6::from_diagonal(&Vector6::new(
            -xudot,
            p.Yvdot_m * M_HULL,
            p.Zwdot_m * M_HULL,
            p.Kpdot_Ix * ig[(0, 0)],
            p.Mqdot_Iy * ig[(1, 1)],
            p.Nrdot_Iz * ig[(2, 2)],
        ));
        let m = mrb + ma;
        // hydrostatics
        let aw_pont = CW_PONT * L * B_PONT;
        let i_t = 2.0
            * (1.0 / 12.0)
            * L
            * B_PONT.powi(3)
            * (6.0 * CW_PONT.powi(3) / ((1.0 + CW_PONT) * (1.0 + 2.0 * CW_PONT)))
            + 2.0 * aw_pont * Y_PONT * Y_PONT;
        let i_l = p.I_L_factor * 2.0 * (1.0 / 12.0) * B_PONT * L.powi(3);
        let kb = (1.0 / 3.0) * (5.0 * t / 2.0 - 0.5 * nabla / (L * B_PONT));
        let (bm_t, bm_l) = (i_t / nabla, i_l / nabla);
        let (km_t, km_l) = (kb + bm_t, kb + bm_l);
        let kg = t - rg[2];
        let (gm_t, gm_l) = (km_t - kg, km_l - kg);
        let g33 = RHO * G * (2.0 * aw_pont);
        let g44 = RHO * G * nabla * gm_t;
        let g55 = RHO * G * nabla * gm_l;
        let g_cf = Matrix6::from_diagonal(&Vector6::new(0.0, 0.0, g33, g44, g55, 0.0));
        let h = hmtrx(&Vector3::new(LCF, 0.0, 0.0));
        let g = h.transpose() * g_cf * h;
        let g345_inv = g.fixed_view::<3, 3>(2, 2).into_owned().try_inverse().ok_or("singular restoring matrix")?;
        // damping
        let w3 = (g33 / m[(2, 2)]).sqrt();
        let w4 = (g44 / m[(3, 3)]).sqrt();
        let w5 = (g55 / m[(4, 4)]).sqrt();
        let damping = [
            -p.thrust_fwd_kgf * G / p.Umax,
            -m[(1, 1)] / p.T_sway,
            -2.0 * p.zeta_heave * w3 * m[(2, 2)],
            -2.0 * p.zeta_roll * w4 * m[(3, 3)],
            -2.0 * p.zeta_pitch * w5 * m[(4, 4)],
            -m[(5, 5)] / p.T_yaw,
        ];
        let minv = m.try_inverse().ok_or("singular mass matrix")?;
        let mut otter = Otter {
            payload_mass: mp,
            payload_position: rp,
            draft: t,
            cd_crossflow: hoerner(B_PONT, t),
            ig,
            rg,
            m,
            minv,
            ma,
            g,
            g345_inv,
            damping,
            n_min: -(0.5 * p.thrust_rev_kgf * G / p.k_neg).sqrt(),
            n_max: (0.5 * p.thrust_fwd_kgf * G / p.k_pos).sqrt(),
            corrected_kinematics: p.corrected_kinematics,
            p,
            coef: OtterCoef::zeroed(),
        };
        otter.coef = otter.lane_coef();
        Ok(otter)
    }

    /// The source function with its current arguments V_c (m/s) and β_c (rad).
    pub fn native_derivative(&self, x: &[f64; 12], n: [f64; 2], v_c: f64, beta_c: f64) -> [f64; 12] {
        let psi = x[11];
        let (uc, vc) = (v_c * (beta_c - psi).cos(), v_c * (beta_c - psi).sin());
        let d = dynamics(&self.coef, &RealVec(*x), &RealVec(n), uc, vc, [0.0; 6]);
        let mut out = [0.0; 12];
        out.copy_from_slice(&d.0);
        out
    }

    fn lane_coef(&self) -> OtterCoef<f64> {
        let v3 = |v: &Vector3<f64>| [v[0], v[1], v[2]];
        OtterCoef {
            mass: self.p.m_hull + self.payload_mass,
            nrr: self.p.Nrr_factor,
            n_min: self.n_min,
            n_max: self.n_max,
            k_pos: self.p.k_pos,
            k_neg: self.p.k_neg,
            y_pont: self.p.y_pont,
            length: self.p.L,
            draft: self.draft,
            cd: self.cd_crossflow,
            payload_weight: self.payload_mass * self.p.g,
            corrected: if self.corrected_kinematics { 1.0 } else { 0.0 },
            damping: self.damping,
            ig: rows3(&self.ig),
            rg: v3(&self.rg),
            payload_position: v3(&self.payload_position),
            g345_inv: rows3(&self.g345_inv),
            ma: rows6(&self.ma),
            minv: rows6(&self.minv),
            g: rows6(&self.g),
        }
    }
}

/// The Otter's ν̇ and η̇ (the equations of [`Otter`]) with the current (u_c, v_c) in {b} (m/s)
/// and the environmental forces `te`, over [`Real`].
#[inline(always)]
fn dynamics<R: Real>(
    c: &OtterCoef<R>,
    x: &RealVec<R, 12>,
    n: &RealVec<R, 2>,
    uc: R,
    vc: R,
    te: [R; 6],
) -> RealVec<R, 12> {
    let (p, q, r) = (x[3], x[4], x[5]);
    let nu_r = [x[0] - uc, x[1] - vc, x[2], p, q, r];
    let nu_c_dot = [vc * r, -uc * r, uc * q - vc * p];
    // Coriolis
    let crb = coriolis_rb_times_real(c.mass, &c.ig, c.rg, [p, q, r], nu_r);
    let ca = m2c_times_real(&c.ma, nu_r, nu_r);
    // damping
    let d = &c.damping;
    let tau_damp = [
        d[0] * nu_r[0],
        d[1] * nu_r[1],
        d[2] * nu_r[2],
        d[3] * nu_r[3],
        d[4] * nu_r[4],
        d[5] * (c.nrr * nu_r[5].abs() + 1.0) * nu_r[5],
    ];
    let (t1, t2) = (thrust(c, n[0]), thrust(c, n[1]));
    let tau = [t1 + t2 + te[0], te[1], te[2], te[3], te[4], c.y_pont * t1 - c.y_pont * t2 + te[5]];
    let [cy, cz, cm, cn] = cross_flow_drag_cd_real(c.length, c.draft, c.cd, [nu_r[1], nu_r[2], nu_r[4], nu_r[5]]);
    let zero = p.lit(0.0);
    let tau_cf = [zero, cy, cz, zero, cm, cn];
    // payload trim: f = Rᵀ [0 0 m_p g], m = r_p × f, η₀ = [0 0 G₃₋₅⁻¹ (f_z, m_x, m_y) 0]
    let rot = rzyx_rows(x[9], x[10], x[11]);
    let w = c.payload_weight;
    let f_pay = [rot[6] * w, rot[7] * w, rot[8] * w];
    let m_pay = cross(c.payload_position, f_pay);
    let e0 = mat3_vec(&c.g345_inv, [f_pay[2], m_pay[0], m_pay[1]]);
    let eta_s = [x[6], x[7], x[8] - e0[0], x[9] - e0[1], x[10] - e0[2], x[11]];
    let ge = mat6_vec(&c.g, eta_s);
    let mut f = [zero; 6];
    for i in 0..6 {
        f[i] = tau[i] + tau_damp[i] + tau_cf[i] - (crb[i] + ca[i]) - ge[i];
    }
    let acc = mat6_vec(&c.minv, f);
    // kinematics with the shifted angles (source quirk) or, corrected, the state's angles
    let corrected = zero.lit(0.5).lt(c.corrected);
    let ang = [
        R::select(corrected, x[9], eta_s[3]),
        R::select(corrected, x[10], eta_s[4]),
        R::select(corrected, x[11], eta_s[5]),
    ];
    let rs = rzyx_rows(ang[0], ang[1], ang[2]);
    let pos = mat3_vec(&rs, [x[0], x[1], x[2]]);
    let er = euler_rates(ang[0], ang[1], p, q, r);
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

/// Propeller thrust k n|n| (N) of shaft speed n clipped to [n_min, n_max] (rad/s), k = k_pos for
/// n > 0, else k_neg.
#[inline(always)]
fn thrust<R: Real>(c: &OtterCoef<R>, n: R) -> R {
    let lo = R::select(n.lt(c.n_min), c.n_min, n);
    let n = R::select(c.n_max.lt(lo), c.n_max, lo);
    R::select(n.lit(0.0).lt(n), c.k_pos, c.k_neg) * n * n.abs()
}

impl LaneForm<Otter> for Otter {
    const ACTIVE: bool = true;
    /// One copy of the derivative per instruction set (see [`LaneForm::INLINE`]).
    const INLINE: bool = false;
    type Coef<R: Real> = OtterCoef<R>;

    /// ψ = x[11], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[11], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> OtterCoef<Lanes<I>> {
        OtterCoef::gather_of(isa, models, |m| &m.coef)
    }

    /// The current enters in {b}: (u_c, v_c) = (cos ψ v_N + sin ψ v_E, −sin ψ v_N + cos ψ v_E).
    #[inline(always)]
    fn derivative<R: Real>(
        c: &OtterCoef<R>,
        _t: f64,
        x: &RealVec<R, 12>,
        u: &RealVec<R, 2>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 12> {
        match loads {
            None => {
                let zero = x[0].lit(0.0);
                dynamics(c, x, u, zero, zero, [zero; 6])
            }
            Some(l) => {
                let (spsi, cpsi) = x[11].sin_cos();
                let [uc, vc] = crate::current::surface_current_body(spsi, cpsi, &l.current_ned);
                dynamics(c, x, u, uc, vc, l.tau)
            }
        }
    }

    /// |cos θ| > [`crate::vessel::PITCH_SINGULARITY_COS`].
    #[inline(always)]
    fn in_domain<R: Real>(_c: &OtterCoef<R>, x: &RealVec<R, 12>, _current_ned: &[R; 3]) -> R::Mask {
        crate::lane_form::pitch_in_domain(x[10])
    }
}

impl Vessel for Otter {
    type Lanes = Self;

    type State = OtterState;
    type Input = OtterInput;

    type Params = OtterParams;

    fn from_params(p: &OtterParams) -> CoreResult<Self> {
        check_all(p)?;
        Otter::build(p.clone()).map_err(|message| CoreError::Parameter { key: "m_hull".into(), message })
    }

    fn params(&self) -> &OtterParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let lim = Some([self.n_min, self.n_max]);
        VesselInfo::of(
            self,
            "otter",
            "Maritime Robotics Otter USV, 6-DOF catamaran with payload and two propellers (Fossen 2021), L = 2 m, 55 kg hull",
            signals_6dof("down position (0 at the no-payload draft)"),
            vec![
                Signal { name: "n_left", unit: "rad/s", description: "port propeller shaft speed", limits: lim },
                Signal { name: "n_right", unit: "rad/s", description: "starboard propeller shaft speed", limits: lim },
            ],
        )
        .with_ship(Some(self.p.L), Some(0.0))
        .with_beam(self.p.B)
    }

    #[inline]
    fn derivative(&self, t: f64, x: &OtterState, u: &OtterInput, loads: &Loads) -> OtterState {
        let l = RealLoads::of(loads);
        OtterState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &OtterState) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    #[inline]
    fn nu(&self, x: &OtterState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    fn nominal_state(&self) -> OtterState {
        OtterState::zeros()
    }

    fn check_domain(&self, x: &OtterState, _current_ned: &[f64; 3]) -> Result<(), String> {
        crate::vessel::check_pitch(x[10])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::rzyx;

    fn check(o: &Otter, x: [f64; 12], n: [f64; 2], v_c: f64, beta_c: f64, e: [f64; 12]) {
        let d = o.native_derivative(&x, n, v_c, beta_c);
        for i in 0..12 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12 || (e[i] == 0.0 && d[i].abs() < 1e-15), "[{i}] {:e} vs {:e} (rel {err:e})", d[i], e[i]);
        }
    }

    #[test]
    fn mass_matrix_matches_the_spec() {
        let o = Otter::default();
        let e = [
            [85.281521009576394, 0.0, 0.0, 0.0, -19.75, 0.0],
            [0.0, 162.5, 0.0, 19.75, 0.0, 12.25],
            [0.0, 0.0, 135.0, 0.0, -12.25, 0.0],
            [0.0, 19.75, 0.0, 17.657027750000001, 0.0, 2.6375000000000002],
            [-19.75, 0.0, -12.25, 0.0, 32.893749999999997, 0.0],
            [0.0, 12.25, 0.0, 2.6375000000000002, 0.0, 40.044921875],
        ];
        for i in 0..6 {
            for j in 0..6 {
                let err = if e[i][j] == 0.0 { o.m[(i, j)].abs() } else { ((o.m[(i, j)] - e[i][j]) / e[i][j]).abs() };
                assert!(err < 1e-12, "M[{i},{j}] {:e} vs {:e}", o.m[(i, j)], e[i][j]);
            }
        }
        let [lo, hi] = o.shaft_limits();
        assert!((lo / -101.73666550381692 - 1.0).abs() < 1e-14 && (hi / 103.93086427398005 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn spot_values() {
        let o = Otter::default();
        check(
            &o,
            [0.0; 12],
            [0.0, 0.0],
            0.0,
            0.0,
            [
                0.085044813257849017,
                0.0,
                1.8499891983498948,
                0.0,
                0.36722790018251922,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        check(
            &o,
            [1.5, 0.1, 0.02, 0.01, 0.02, 0.05, 0.0, 0.0, 0.04, 0.02, 0.01, 0.3],
            [80.0, 60.0],
            0.3,
            0.52359877559829882,
            [
                -0.69687304907443837,
                0.048863094983784286,
                -0.95502126704783719,
                -1.1936774954111518,
                -3.9054653561538419,
                0.18717092067150498,
                1.4034243277192415,
                0.53840626677344439,
                -0.030312510039214396,
                0.011750714541384277,
                0.019085460925206733,
                0.050386607175695222,
            ],
        );
        let o3 = Otter::new(10.0, [0.0, 0.1, -0.2]).unwrap();
        check(
            &o3,
            [-0.3, 0.05, -0.01, -0.02, 0.01, -0.1, 10.0, 5.0, 0.1, -0.03, 0.02, -2.0],
            [-200.0, 150.0],
            0.0,
            0.0,
            [
                -0.75196793627019476,
                -0.2666352156513635,
                -6.596646282137284,
                3.6646330189392109,
                -9.7543460704172542,
                -1.6950811005873061,
                0.17001165343856006,
                0.2523544395608166,
                -0.0036434227085391404,
                -0.022770759547035922,
                0.0061150548720887007,
                -0.10035080075604197,
            ],
        );
    }

    #[test]
    fn corrected_kinematics_uses_the_state_angles() {
        let o = Otter::default();
        let x = OtterState::from([1.5, 0.1, 0.02, 0.01, 0.02, 0.05, 0.0, 0.0, 0.04, 0.02, 0.01, 0.3]);
        let u = OtterInput::new(80.0, 60.0);
        let quirk = o.derivative(0.0, &x, &u, &Loads::ZERO);
        let o = Otter::from_params(&OtterParams { corrected_kinematics: true, ..OtterParams::default() }).unwrap();
        let fixed = o.derivative(0.0, &x, &u, &Loads::ZERO);
        // dynamics identical; position rate = R(phi, theta, psi) nu1 with the state's angles
        for i in 0..6 {
            assert_eq!(quirk[i], fixed[i]);
        }
        let p = rzyx(x[9], x[10], x[11]) * Vector3::new(x[0], x[1], x[2]);
        for i in 0..3 {
            assert!((fixed[6 + i] - p[i]).abs() < 1e-15);
        }
        assert!((quirk[8] - fixed[8]).abs() > 1e-3, "the payload trim shifts the source's kinematics");
    }

    #[test]
    fn bad_payload_is_an_error() {
        assert!(Otter::new(-1.0, [0.0; 3]).unwrap_err().contains("payload_mass"));
        assert!(Otter::new(10.0, [2.0, 0.0, 0.0]).unwrap_err().contains("payload_x: value 2 out of range [-1, 1]"));
    }
}
