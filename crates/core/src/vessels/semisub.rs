//! Semisubmersible rig: linear 6-DOF low-frequency model from its main dimensions (Fossen's rig
//! configuration program; MSS `rig.m`, `data_rig.m`, `SIMsemisub.m`; spec `rig.md`).

use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, hmtrx, rzyx_rows};
use crate::lane_form::{mat3_vec, mat6_vec, rows6, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, NON_NEGATIVE, POSITIVE};
use crate::vessel::{signals_6dof, Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix2, Matrix4x2, Matrix6, SVector, Vector2, Vector3, Vector6};
use std::f64::consts::PI;

/// State `[u v w p q r x y z phi theta psi]`: body velocity ν (m/s, rad/s), then pose η in NED
/// (m, rad, zyx Euler angles) of the origin COO (keel plane, centred between the pontoons).
pub type SemisubState = SVector<f64, 12>;
/// Input τ = `[X Y Z K M N]` (N, N·m) in body axes about COO.
pub type SemisubInput = SVector<f64, 6>;

crate::model_params! {
    /// Semisubmersible parameters: the rig's configuration (data_rig.m, spec §5), from which the
    /// configuration program computes M, D and G; or the matrices M_RB, M_A, D, G themselves
    /// (as SIMsemisub hard-codes them, rounded).
    pub struct SemisubParams {
        draft: f64 = 23.6, "m", POSITIVE, "draft T";
        m: f64 = 27162500.0, "kg", POSITIVE, "mass m";
        rho: f64 = 1026.0, "kg/m^3", POSITIVE, "water density";
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity";
        r_gyr: Vector3<f64> = Vector3::new(30.0, 32.0, 37.0), "m", POSITIVE, "radii of gyration about the CG [r_x, r_y, r_z]";
        r_cg: Vector3<f64> = Vector3::new(-0.5, 0.0, -19.5), "m", ANY, "CG from the origin COO";
        T_surge_sway_yaw: Vector3<f64> = Vector3::new(100.0, 200.0, 80.0), "s", POSITIVE, "surge, sway and yaw time constants [T_x, T_y, T_n]";
        pontoon_hbl: Vector3<f64> = Vector3::new(13.0, 12.0, 84.6), "m", POSITIVE, "pontoon height, width, length [H_p, B_p, L_p]";
        CB_p: f64 = 0.75, "-", [1e-3, 1.0], "pontoon block coefficient";
        R_p: Matrix2<f64> = Matrix2::new(0.0, 21.0, 0.0, -21.0), "m", ANY, "pontoon centres, one row (x, y) each";
        CB_l: f64 = 0.80, "-", [1e-3, 1.0], "leg block coefficient";
        leg_bl: Vector2<f64> = Vector2::new(16.0, 12.0), "m", POSITIVE, "leg width and length [B_l, L_l] (all legs)";
        R_l: Matrix4x2<f64> = Matrix4x2::new(24.0, 21.0, 24.0, -21.0, -24.0, -21.0, -24.0, 21.0), "m", ANY, "leg centres, one row (x, y) each";
        D_b: f64 = 1.7, "m", NON_NEGATIVE, "bracing diameter";
        L_b: f64 = 2.0 * 30.0, "m", NON_NEGATIVE, "bracing length";
        R_b: Vector3<f64> = Vector3::new(0.0, 0.0, -12.0), "m", ANY, "bracing centre";
        beta: f64 = 0.995, "-", [0.0, 1.0], "heave, roll and pitch damped/undamped frequency ratio";
        M_RB: Option<Matrix6<f64>> = None, "kg, kg m, kg m^2", ANY, "rigid-body mass matrix about COO (give all four of M_RB, M_A, D, G, or none: computed from the configuration)";
        M_A: Option<Matrix6<f64>> = None, "kg, kg m, kg m^2", ANY, "added mass about COO (with M_RB, D, G)";
        D: Option<Matrix6<f64>> = None, "N s/m, N m s", ANY, "linear damping about COO (with M_RB, M_A, G)";
        G: Option<Matrix6<f64>> = None, "N/m, N m/rad", ANY, "restoring about COO (with M_RB, M_A, D)";
    }
}

/// The rig's configuration (data_rig.m, spec §5). SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct RigData {
    /// Draft (m).
    pub draft: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Water density (kg/m³).
    pub rho: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Radii of gyration about the CG [r_x, r_y, r_z] (m).
    pub gyration: [f64; 3],
    /// CG from COO (m).
    pub r_cg: [f64; 3],
    /// Surge, sway, yaw time constants (s).
    pub time_constants: [f64; 3],
    /// Pontoon height, width, length (m).
    pub pontoon_hbl: [f64; 3],
    /// Pontoon block coefficient.
    pub pontoon_cb: f64,
    /// Pontoon centres (x, y) (m).
    pub pontoon_xy: [[f64; 2]; 2],
    /// Leg block coefficient.
    pub leg_cb: f64,
    /// Leg width B_l and length L_l (m), all legs.
    pub leg_bl: [f64; 2],
    /// Leg centres (x, y) (m).
    pub leg_xy: [[f64; 2]; 4],
    /// Bracing diameter and length (m), and centre.
    pub bracing: (f64, f64, [f64; 3]),
    /// Heave, roll, pitch damped/undamped frequency ratio β.
    pub beta: f64,
}

impl Default for RigData {
    fn default() -> Self {
        SemisubParams::default().rig_data()
    }
}

impl SemisubParams {
    /// The configuration the rig program takes.
    pub fn rig_data(&self) -> RigData {
        let v3 = |v: &Vector3<f64>| [v[0], v[1], v[2]];
        RigData {
            draft: self.draft,
            mass: self.m,
            rho: self.rho,
            g: self.g,
            gyration: v3(&self.r_gyr),
            r_cg: v3(&self.r_cg),
            time_constants: v3(&self.T_surge_sway_yaw),
            pontoon_hbl: v3(&self.pontoon_hbl),
            pontoon_cb: self.CB_p,
            pontoon_xy: [[self.R_p[(0, 0)], self.R_p[(0, 1)]], [self.R_p[(1, 0)], self.R_p[(1, 1)]]],
            leg_cb: self.CB_l,
            leg_bl: [self.leg_bl[0], self.leg_bl[1]],
            leg_xy: std::array::from_fn(|i| [self.R_l[(i, 0)], self.R_l[(i, 1)]]),
            bracing: (self.D_b, self.L_b, v3(&self.R_b)),
            beta: self.beta,
        }
    }
}

/// What the configuration program computes (all about COO unless named _cg).
#[derive(Clone, Debug, PartialEq)]
pub struct RigMatrices {
    /// M = M_A + M_RB.
    pub m: Matrix6<f64>,
    /// Linear damping.
    pub d: Matrix6<f64>,
    /// Restoring.
    pub g: Matrix6<f64>,
    /// Rigid-body mass.
    pub mrb: Matrix6<f64>,
    /// Added mass.
    pub ma: Matrix6<f64>,
    /// Centre of buoyancy (m).
    pub r_cb: Vector3<f64>,
    /// Heave, roll and pitch periods (s).
    pub periods: [f64; 3],
}

const RATIO1: [f64; 7] = [0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
const CM_TAB: [f64; 7] = [1.0, 1.32, 1.51, 1.69, 1.82, 1.91, 2.00];
const RATIO2: [f64; 9] = [0.0, 0.125, 0.25, 0.375, 0.50, 0.625, 0.75, 0.875, 1.00];
const CR_TAB: [f64; 9] = [1.0, 1.20, 1.20, 1.20, 1.20, 1.20, 1.26, 1.47, 1.86];

/// Piecewise-linear interpolation in a table (x within the table's range).
fn lin(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let k = xs.windows(2).position(|w| x <= w[1]).unwrap_or(xs.len() - 2);
    ys[k] + (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]) * (x - xs[k])
}

fn moved(a: &Matrix6<f64>, r: [f64; 3]) -> Matrix6<f64> {
    let h = hmtrx(&Vector3::from(r));
    h.transpose() * a * h
}

/// The rig configuration program (spec §4): added mass of pontoons, legs and bracings by strip
/// theory, rigid-body inertia, hydrostatics, damping from time constants and the frequency ratio β.
pub fn rig_matrices(data: &RigData) -> RigMatrices {
    let RigData { draft, mass, rho, g, .. } = *data;
    let [h_p, b_p, l_p] = data.pontoon_hbl;
    // pontoons
    let nabla_p = 2.0 * data.pontoon_cb * l_p * b_p * h_p;
    let m_p = rho * nabla_p;
    let cm22 = lin(&RATIO1, &CM_TAB, (b_p / h_p).min(5.0));
    let a22_2d = cm22 * rho * PI * (h_p / 2.0) * (h_p / 2.0);
    let cm33 = lin(&RATIO1, &CM_TAB, (h_p / b_p).min(5.0));
    let a33_2d = cm33 * rho * PI * (b_p / 2.0) * (b_p / 2.0);
    let cr = lin(&RATIO2, &CR_TAB, (h_p / b_p).min(1.0));
    let a_pont = Matrix6::from_diagonal(&Vector6::new(
        0.10 * m_p,
        a22_2d * l_p,
        0.7 * a33_2d * l_p,
        0.25 * cr * PI * rho * l_p * (b_p / 2.0) * (b_p / 2.0),
        a33_2d * (2.0 / 3.0) * (l_p / 2.0).powi(3),
        a22_2d * (2.0 / 3.0) * (l_p / 2.0).powi(3),
    ));
    let r_p: Vec<[f64; 3]> = data.pontoon_xy.iter().map(|xy| [xy[0], xy[1], -h_p / 2.0]).collect();
    let a_p = moved(&a_pont, r_p[0]) + moved(&a_pont, r_p[1]);
    // legs
    let h_l = draft - h_p;
    let [b_l, l_l] = data.leg_bl;
    let mut a_l = Matrix6::zeros();
    let mut nabla_l = 0.0;
    let r_l: Vec<[f64; 3]> = data.leg_xy.iter().map(|xy| [xy[0], xy[1], -(h_p + h_l / 2.0)]).collect();
    for r in &r_l {
        nabla_l += data.leg_cb * b_l * h_l * l_l;
        let cm22 = lin(&RATIO1, &CM_TAB, b_l / l_l);
        let a22 = cm22 * rho * PI * (l_l / 2.0) * (l_l / 2.0);
        let cm11 = lin(&RATIO1, &CM_TAB, l_l / b_l);
        let a11 = cm11 * rho * PI * (b_l / 2.0) * (b_l / 2.0);
        let a = Matrix6::from_diagonal(&Vector6::new(
            a11 * h_l,
            a22 * h_l,
            0.0,
            a11 * (2.0 / 3.0) * (h_l / 2.0).powi(3),
            a22 * (2.0 / 3.0) * (h_l / 2.0).powi(3),
            0.0,
        ));
        a_l += moved(&a, *r);
    }
    // bracings
    let (d_b, l_b, r_b) = data.bracing;
    let nabla_b = l_b * PI * (d_b / 2.0) * (d_b / 2.0);
    let m_b = rho * nabla_b;
    let a_b = moved(&Matrix6::from_diagonal(&Vector6::new(m_b, m_b, 0.1 * m_b, 0.0, 0.0, 0.0)), r_b);
    // rigid body and hydrostatics
    let nabla = nabla_p + nabla_l + nabla_b;
    let [rx, ry, rz] = data.gyration;
    let (ix, iy, iz) = (mass * rx * rx, mass * ry * ry, mass * rz * rz);
    let mut awp = 0.0;
    let (mut i_l, mut i_t) = (0.0, 0.0);
    let mut rwp = Vector3::zeros();
    let mut rcb = Vector3::from(r_p[0]) * (0.5 * nabla_p) + Vector3::from(r_p[1]) * (0.5 * nabla_p);
    for (xy, r) in data.leg_xy.iter().zip(&r_l) {
        let ao = data.leg_cb * b_l * l_l;
        awp += ao;
        i_l += ao * (xy[0] * xy[0] + (1.0 / 12.0) * l_l * b_l.powi(3));
        i_t += ao * (xy[1] * xy[1] + (1.0 / 12.0) * b_l * l_l.powi(3));
        rcb += Vector3::from(*r) * (ao * h_l);
        rwp += Vector3::new(xy[0], xy[1], -draft) * ao;
    }
    rcb += Vector3::from(r_b) * nabla_b;
    let r_cb = rcb / nabla;
    let rwp = rwp / awp;
    let r_cg = Vector3::from(data.r_cg);
    let bg = r_cb[2] - r_cg[2];
    let gm_l = i_l / nabla - bg;
    let gm_t = i_t / nabla - bg;
    let g_wp = Matrix6::from_diagonal(&Vector6::new(
        0.0,
        0.0,
        rho * g * awp,
        rho * g * nabla * gm_t,
        rho * g * nabla * gm_l,
        0.0,
    ));
    let gm = moved(&g_wp, [rwp[0], rwp[1], rwp[2]]);
    let g_cg = moved(&gm, [-r_cg[0], -r_cg[1], -r_cg[2]]);
    // inertia
    let ma = a_p + a_l + a_b;
    let ma_cg = moved(&ma, [-r_cg[0], -r_cg[1], -r_cg[2]]);
    let mrb_cg = Matrix6::from_diagonal(&Vector6::new(mass, mass, mass, ix, iy, iz));
    let mrb = moved(&mrb_cg, data.r_cg);
    let m = ma + mrb;
    let m_cg = ma_cg + mrb_cg;
    // damping
    let nu_d = 2.0 * (1.0 - data.beta * data.beta).sqrt();
    let [tx, ty, tn] = data.time_constants;
    let d_cg = Matrix6::from_diagonal(&Vector6::new(
        m_cg[(0, 0)] / tx,
        m_cg[(1, 1)] / ty,
        nu_d * (m_cg[(2, 2)] * g_cg[(2, 2)]).sqrt(),
        nu_d * (m_cg[(3, 3)] * g_cg[(3, 3)]).sqrt(),
        nu_d * (m_cg[(4, 4)] * g_cg[(4, 4)]).sqrt(),
        m_cg[(5, 5)] / tn,
    ));
    let d = moved(&d_cg, data.r_cg);
    let period = |k: usize| 2.0 * PI / ((gm[(k, k)] / m[(k, k)]) * (1.0 - (nu_d / 2.0) * (nu_d / 2.0))).sqrt();
    RigMatrices { m, d, g: gm, mrb, ma, r_cb, periods: [period(2), period(3), period(4)] }
}

/// The semisubmersible as a vessel (SIMsemisub's model): M ν̇_r + D ν_r + G η = τ + τ_env,
/// η̇ = J(η) ν (full zyx Euler J), ν_r = ν − ν_c with ν_c the current in body axes and
/// ν̇ = ν̇_r + ν̇_c, ν̇_c = −ω × v_c (gnc_blocks.md §12). Domain: cos θ ≠ 0 (Euler singularity).
#[derive(Clone, Debug, PartialEq)]
pub struct Semisub {
    p: SemisubParams,
    matrices: RigMatrices,
    minv: Matrix6<f64>,
}

impl Default for Semisub {
    fn default() -> Self {
        Self::new(&RigData::default())
    }
}

impl Semisub {
    /// The rig of `data` (the default's other parameters); panics only if its M were singular,
    /// which the default configuration's is not.
    pub fn new(data: &RigData) -> Self {
        let matrices = rig_matrices(data);
        let minv = matrices.m.try_inverse().unwrap_or_else(|| unreachable!("the rig's M is positive definite"));
        Semisub { p: SemisubParams::default(), matrices, minv }
    }

    /// M, D, G and the rest.
    pub fn matrices(&self) -> &RigMatrices {
        &self.matrices
    }
}

crate::lane_coefficients! {
    /// What the equations read: M⁻¹, D and G, row by row.
    pub struct SemisubCoef { ; minv[36], d[36], g[36] }
}

impl Semisub {
    #[inline(always)]
    fn coef(&self) -> SemisubCoef<f64> {
        SemisubCoef { minv: rows6(&self.minv), d: rows6(&self.matrices.d), g: rows6(&self.matrices.g) }
    }
}

impl LaneForm<Semisub> for Semisub {
    const ACTIVE: bool = true;
    type Coef<R: Real> = SemisubCoef<R>;

    /// ψ = x[11], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[11], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> SemisubCoef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&SemisubCoef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        SemisubCoef::gather(isa, &refs[..models.len().min(8)])
    }

    /// ν̇ = M⁻¹(τ + τ_env − D ν_r − G η) + ν̇_c, η̇ = J(η) ν.
    #[inline(always)]
    fn derivative<R: Real>(
        c: &SemisubCoef<R>,
        _t: f64,
        x: &RealVec<R, 12>,
        u: &RealVec<R, 6>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 12> {
        let (phi, theta, psi) = (x[9], x[10], x[11]);
        let r = rzyx_rows(phi, theta, psi);
        let er = euler_rates(phi, theta, x[3], x[4], x[5]);
        let zero = x[0].lit(0.0);
        let (vc, dvc, tau) = match loads {
            None => ([zero; 3], [zero; 3], [u[0], u[1], u[2], u[3], u[4], u[5]]),
            Some(l) => {
                let n = l.current_ned;
                // v_c = Rᵀ vⁿ_c, ν̇_c = −ω × v_c
                let vc = [
                    r[0] * n[0] + r[3] * n[1] + r[6] * n[2],
                    r[1] * n[0] + r[4] * n[1] + r[7] * n[2],
                    r[2] * n[0] + r[5] * n[1] + r[8] * n[2],
                ];
                let (p, q, rr) = (x[3], x[4], x[5]);
                let dvc = [-(q * vc[2] - rr * vc[1]), -(rr * vc[0] - p * vc[2]), -(p * vc[1] - q * vc[0])];
                let t = l.tau;
                (vc, dvc, [u[0] + t[0], u[1] + t[1], u[2] + t[2], u[3] + t[3], u[4] + t[4], u[5] + t[5]])
            }
        };
        let nu_r = [x[0] - vc[0], x[1] - vc[1], x[2] - vc[2], x[3], x[4], x[5]];
        let eta = [x[6], x[7], x[8], phi, theta, psi];
        let (dn, ge) = (mat6_vec(&c.d, nu_r), mat6_vec(&c.g, eta));
        let f = [
            tau[0] - dn[0] - ge[0],
            tau[1] - dn[1] - ge[1],
            tau[2] - dn[2] - ge[2],
            tau[3] - dn[3] - ge[3],
            tau[4] - dn[4] - ge[4],
            tau[5] - dn[5] - ge[5],
        ];
        let nu_dot = mat6_vec(&c.minv, f);
        let pos = mat3_vec(&r, [x[0], x[1], x[2]]);
        RealVec([
            nu_dot[0] + dvc[0],
            nu_dot[1] + dvc[1],
            nu_dot[2] + dvc[2],
            nu_dot[3],
            nu_dot[4],
            nu_dot[5],
            pos[0],
            pos[1],
            pos[2],
            er[0],
            er[1],
            er[2],
        ])
    }

    /// |cos θ| > [`crate::vessel::PITCH_SINGULARITY_COS`].
    #[inline(always)]
    fn in_domain<R: Real>(_c: &SemisubCoef<R>, x: &RealVec<R, 12>, _current_ned: &[R; 3]) -> R::Mask {
        crate::lane_form::pitch_in_domain(x[10])
    }
}

impl Vessel for Semisub {
    type Lanes = Self;

    type State = SemisubState;
    type Input = SemisubInput;

    type Params = SemisubParams;

    fn from_params(p: &SemisubParams) -> CoreResult<Self> {
        check_all(p)?;
        let matrices = match (p.M_RB, p.M_A, p.D, p.G) {
            (None, None, None, None) => rig_matrices(&p.rig_data()),
            (Some(mrb), Some(ma), Some(d), Some(g)) => {
                let m = mrb + ma;
                // the damped periods 2π/ω_d of heave, roll and pitch, with ζ from β as the rig program
                let nu_d = 2.0 * (1.0 - p.beta * p.beta).sqrt();
                let period =
                    |k: usize| 2.0 * PI / ((g[(k, k)] / m[(k, k)]) * (1.0 - (nu_d / 2.0) * (nu_d / 2.0))).sqrt();
                let periods = [period(2), period(3), period(4)];
                RigMatrices { m, d, g, mrb, ma, r_cb: Vector3::zeros(), periods }
            }
            _ => {
                let missing: Vec<&str> =
                    [("M_RB", p.M_RB.is_none()), ("M_A", p.M_A.is_none()), ("D", p.D.is_none()), ("G", p.G.is_none())]
                        .iter()
                        .filter_map(|(n, m)| m.then_some(*n))
                        .collect();
                return Err(CoreError::Parameter {
                    key: missing[0].into(),
                    message: format!("give all four of M_RB, M_A, D, G or none; missing {}", missing.join(", ")),
                });
            }
        };
        let given = p.M_RB.is_some();
        let minv = matrices.m.try_inverse().ok_or_else(|| CoreError::Parameter {
            key: if given { "M_RB".into() } else { "m".into() },
            message: "the mass matrix M = M_RB + M_A is singular".into(),
        })?;
        Ok(Semisub { p: p.clone(), matrices, minv })
    }

    fn params(&self) -> &SemisubParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let names =
            [("tau_x", "N"), ("tau_y", "N"), ("tau_z", "N"), ("tau_k", "N*m"), ("tau_m", "N*m"), ("tau_n", "N*m")];
        VesselInfo::of(
            self,
            "semisub",
            "Semisubmersible rig, linear 6-DOF low-frequency model from its main dimensions (Fossen's rig program), 27 163 t, draft 23.6 m",
            signals_6dof("down position"),
            names.iter().map(|(n, u)| s(n, u, "generalised force about the origin COO")).collect(),
        )
        .with_ship(None, Some(0.0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &SemisubState, u: &SemisubInput, loads: &Loads) -> SemisubState {
        let l = RealLoads::of(loads);
        SemisubState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &SemisubState) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    #[inline]
    fn nu(&self, x: &SemisubState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    fn nominal_state(&self) -> SemisubState {
        SemisubState::zeros()
    }

    #[inline]
    fn check_domain(&self, x: &SemisubState, _current_ned: &[f64; 3]) -> Result<(), String> {
        crate::vessel::check_pitch(x[10])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_rows(a: &Matrix6<f64>, rows: &[[f64; 6]; 6], tol: f64, what: &str) {
        for i in 0..6 {
            for j in 0..6 {
                let e = rows[i][j];
                let err = if e == 0.0 { a[(i, j)].abs() } else { ((a[(i, j)] - e) / e).abs() };
                assert!(err < tol, "{what}[{i},{j}] = {:e} vs {e:e}", a[(i, j)]);
            }
        }
    }

    #[test]
    fn matrices_match_the_spec() {
        let m = rig_matrices(&RigData::default());
        assert_rows(
            &m.m,
            &[
                [43740997.45277217, 0.0, 0.0, 0.0, -784240750.01886892, 0.0],
                [0.0, 69146846.946370587, 0.0, 894483536.70238495, 0.0, -13581250.0],
                [0.0, 0.0, 48135348.333543077, 0.0, 13581250.0, 0.0],
                [0.0, 894483536.70238495, 0.0, 48191197092.340225, 0.0, -264834375.0],
                [-784240750.01886892, 0.0, 13581250.0, 0.0, 60416449297.104874, 0.0],
                [0.0, -13581250.0, 0.0, -264834375.0, 0.0, 69241325897.063217],
            ],
            1e-12,
            "M",
        );
        assert_rows(
            &m.d,
            &[
                [437409.9745277217, 0.0, 0.0, 0.0, -8529494.5032905731, 0.0],
                [0.0, 345734.23473185295, 0.0, 6741817.5772711327, 0.0, -172867.11736592648],
                [0.0, 0.0, 3446293.7696840777, 0.0, 1723146.8848420389, 0.0],
                [0.0, 6741817.5772711327, 0.0, 4884106043.90065, 0.0, -3370908.7886355664],
                [-8529494.5032905731, 0.0, 1723146.8848420389, 0.0, 7138280704.4683933, 0.0],
                [0.0, -172867.11736592648, 0.0, -3370908.7886355664, 0.0, 865649325.54368043],
            ],
            1e-12,
            "D",
        );
        let gd = [0.0, 0.0, 6183972.8640000019, 14295789421.588074, 26212305130.516075, 0.0];
        for i in 0..6 {
            let err = if gd[i] == 0.0 { m.g[(i, i)].abs() } else { (m.g[(i, i)] / gd[i] - 1.0).abs() };
            assert!(err < 1e-12, "G{i}");
        }
        assert!((m.r_cb[2] / -9.4342982449068558 - 1.0).abs() < 1e-12);
        for (p, e) in m.periods.iter().zip([17.617937277503735, 11.594087501427904, 9.5869790692747792]) {
            assert!((p / e - 1.0).abs() < 1e-12, "{p} vs {e}");
        }
    }

    #[test]
    fn acceleration_spot_value() {
        let s = Semisub::default();
        let mut x = SemisubState::zeros();
        let nu = [0.1, -0.05, 0.01, 0.001, -0.002, 0.003];
        let eta = [1.0, -2.0, 0.5, 0.02, -0.01, 0.3];
        for i in 0..6 {
            x[i] = nu[i];
            x[6 + i] = eta[i];
        }
        let d = s.derivative(0.0, &x, &SemisubInput::from([1e5, -5e4, 2e5, 1e7, -2e7, 3e6]), &Loads::ZERO);
        let e = [
            0.1009873967289166,
            0.098327641906432769,
            -0.062299778469116204,
            -0.0076446796192141502,
            0.0055825834725314249,
            -4.2082106650002489e-06,
        ];
        for i in 0..6 {
            assert!((d[i] / e[i] - 1.0).abs() < 1e-12, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn simsemisub_runs_on_its_rounded_matrices_given_as_parameters() {
        // spec §9 spot 5: η = [0, 0, 0, 10°, 5°, 0], ν = 0, ν_c = [−1, −0.2, 0] in BODY, τ = 0; the
        // exact matrices and SIMsemisub's (M_RB, M_A, G rounded to 4 decimals of 1e10, D of 1e9)
        let d2r = std::f64::consts::PI / 180.0;
        let mut x = SemisubState::zeros();
        x[9] = 10.0 * d2r;
        x[10] = 5.0 * d2r;
        let r = crate::kinematics::rzyx(x[9], x[10], x[11]);
        let vc = r * Vector3::new(-1.0, -0.2, 0.0);
        let loads = Loads { tau: [0.0; 6], current_ned: [vc[0], vc[1], vc[2]] };
        let check = |s: &Semisub, e: [f64; 6]| {
            let d = s.derivative(0.0, &x, &SemisubInput::zeros(), &loads);
            for i in 0..6 {
                assert!((d[i] / e[i] - 1.0).abs() < 1e-12, "[{i}] {:e} vs {:e}", d[i], e[i]);
            }
        };
        check(
            &Semisub::default(),
            [
                -0.89453720046862573,
                0.88053009809650051,
                0.013919736191023878,
                -0.068146826400983337,
                -0.049335028091373065,
                -8.7438379919128979e-05,
            ],
        );
        let rig = rig_matrices(&RigData::default());
        let round = |m: &Matrix6<f64>, scale: f64| m.map(|v| (v / scale * 1e4).round() / 1e4 * scale);
        let p = SemisubParams {
            M_RB: Some(round(&rig.mrb, 1e10)),
            M_A: Some(round(&rig.ma, 1e10)),
            D: Some(round(&rig.d, 1e9)),
            G: Some(round(&rig.g, 1e10)),
            ..SemisubParams::default()
        };
        check(
            &Semisub::from_params(&p).unwrap(),
            [
                -0.8879404356794387,
                0.8840216867639642,
                0.014367603725544962,
                -0.0682219455902498,
                -0.049260355630439866,
                -8.1779754288942942e-05,
            ],
        );
        // all four matrices or none
        let partial = SemisubParams { D: None, ..p };
        let e = Semisub::from_params(&partial).unwrap_err().to_string();
        assert!(e.starts_with("D: give all four of M_RB, M_A, D, G or none; missing D"), "{e}");
    }
}
