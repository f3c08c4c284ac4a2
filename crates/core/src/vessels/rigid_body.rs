//! A user-defined 6-DOF craft from parameters alone (Fossen 1994 eq. 2.172):
//! M ν̇ + C(ν)ν + D(ν)ν + g(η) = τ, τ = B u.

use crate::error::{CoreError, CoreResult};
use crate::kinematics::{euler_rates, rzyx_rows};
use crate::lane_form::{mat3_vec, mat6_vec, rows6, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::restoring::g_rvect_real;
use crate::rigid_body::{cross, m2c, m2c_times_real};
use crate::vessel::{signals_6dof, Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// State `[u v w p q r x y z phi theta psi]` (m/s, rad/s, m, rad).
pub type RigidBodyState = SVector<f64, 12>;
/// Input: six actuator commands, mapped to τ by the thruster configuration matrix B (6×6);
/// with the default B = I they are τ = [X Y Z K M N] (N, N·m).
pub type RigidBodyInput = SVector<f64, 6>;

/// How the craft is restored.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // built once per model, never in a hot loop
pub enum Restoring {
    /// Submerged body with weight W = m g and buoyancy B (N), CB at r_b:
    /// g(η) = gRvect(W, B, R, r_g, r_b) (gnc_blocks.md §11.2).
    Submerged {
        /// Buoyancy (N).
        buoyancy: f64,
    },
    /// Floating vessel with linear spring stiffness: g(η) = G η (e.g. from `Gmtrx`).
    Linear(Matrix6<f64>),
}

crate::model_params! {
    /// Parameters of a user-defined craft (default: a neutrally buoyant 100 kg body with inertia
    /// 10 kg m², no added mass, light linear damping).
    pub struct RigidBodyParams {
        mass: f64 = 100.0, "kg", POSITIVE, "mass m";
        inertia: Matrix3<f64> = Matrix3::identity() * 10.0, "kg m^2", ANY, "inertia I_g about the CG (symmetric positive definite; 3 numbers: the diagonal)";
        r_g: Vector3<f64> = Vector3::zeros(), "m", ANY, "CG from the body origin";
        r_b: Vector3<f64> = Vector3::zeros(), "m", ANY, "CB from the body origin";
        M_RB: Option<Matrix6<f64>> = None, "kg, kg m, kg m^2", ANY, "full rigid-body mass matrix about the origin (unset: from mass, inertia and r_g)";
        added_mass: Matrix6<f64> = Matrix6::zeros(), "kg, kg m, kg m^2", ANY, "added-mass matrix M_A";
        damping_linear: Matrix6<f64> = Matrix6::from_diagonal(&Vector6::new(10.0, 10.0, 10.0, 1.0, 1.0, 1.0)), "N s/m, N m s", ANY, "linear damping D_L";
        damping_quadratic: Vector6<f64> = Vector6::zeros(), "N s^2/m^2, N m s^2", ANY, "quadratic damping D_q(nu_r) nu_r = diag(d) |nu_r| nu_r";
        buoyancy: Option<f64> = None, "N", NON_NEGATIVE, "buoyancy B of a submerged body (unset: the weight m g, neutral)";
        restoring_matrix: Option<Matrix6<f64>> = None, "N/m, N m/rad", ANY, "linear restoring G of a floating body, g(eta) = G eta (replaces the submerged model)";
        thrusters: Matrix6<f64> = Matrix6::identity(), "-", ANY, "thruster configuration B: tau = B u";
        coriolis: bool = true, "0/1", FLAG, "include C_RB(nu_r) + C_A(nu_r) (0: a linear model)";
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity";
    }
}

impl RigidBodyParams {
    /// The restoring model: linear when `restoring_matrix` is given, else submerged with
    /// `buoyancy` (default the weight).
    pub fn restoring(&self) -> Restoring {
        match self.restoring_matrix {
            Some(g) => Restoring::Linear(g),
            None => Restoring::Submerged { buoyancy: self.buoyancy.unwrap_or(self.mass * self.g) },
        }
    }
}

/// The craft: M = M_RB + M_A with M_RB = H(r_g)ᵀ diag(m I₃, I_g) H(r_g); C_RB(ν_r) and
/// C_A(ν_r) from the skew-symmetric parametrisation `m2c` (Fossen 1994 eqs. 2.100–2.102, 2.125),
/// so νᵀC(ν)ν = 0; D(ν_r) = D_L + diag(d_q)|ν_r|; hydrodynamics on ν_r = ν − ν_c and
/// ν̇ = ν̇_r − S(ω) v_c for a current constant in NED; η̇ = J(η) ν.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBodyCraft {
    params: RigidBodyParams,
    restoring: Restoring,
    mrb: Matrix6<f64>,
    minv: Matrix6<f64>,
    /// What the equations read (built with the model).
    coef: RigidBodyCoef<f64>,
}

crate::lane_coefficients! {
    /// What the craft's equations read. Both restoring models in one form: a submerged body has
    /// its weight and buoyancy and a zero G, a floating one a zero weight and buoyancy and its G,
    /// so g(η) = gRvect(W, B, R, r_g, r_b) + G η is either. `coriolis` is 1 or 0 (a factor on
    /// C(ν_r) ν_r, with C = m2c(M_RB + M_A): m2c is linear in M); matrices row by row.
    pub struct RigidBodyCoef {
        weight, buoyancy, coriolis;
        r_g[3], r_b[3], dq[6], gm[36], m[36], minv[36], dl[36], thrusters[36]
    }
}

impl Default for RigidBodyCraft {
    fn default() -> Self {
        RigidBodyCraft::new(RigidBodyParams::default())
            .unwrap_or_else(|e| unreachable!("the default body is valid: {e}"))
    }
}

impl RigidBodyCraft {
    /// Build and validate: every parameter in its range, I_g symmetric positive definite (unless
    /// M_RB is given), M = M_RB + M_A invertible, not both buoyancy and restoring_matrix.
    pub fn new(params: RigidBodyParams) -> Result<Self, String> {
        check_all(&params).map_err(|e| e.to_string())?;
        let ig = params.inertia;
        if (ig - ig.transpose()).abs().max() > 1e-9 * ig.abs().max().max(1.0) {
            return Err("inertia: must be symmetric".into());
        }
        if ig.symmetric_eigenvalues().iter().any(|&e| e <= 0.0) {
            return Err("inertia: must be positive definite".into());
        }
        if params.buoyancy.is_some() && params.restoring_matrix.is_some() {
            return Err("buoyancy: give either buoyancy (submerged) or restoring_matrix (floating), not both".into());
        }
        let mrb = match params.M_RB {
            Some(m) => m,
            None => crate::rigid_body::rigid_body_matrices(params.mass, &ig, &params.r_g, &Vector3::zeros()).0,
        };
        let minv = (mrb + params.added_mass).try_inverse().ok_or("mass matrix M_RB + M_A is singular")?;
        let restoring = params.restoring();
        let v3 = |v: &Vector3<f64>| [v[0], v[1], v[2]];
        let (weight, buoyancy, gm) = match &restoring {
            Restoring::Submerged { buoyancy } => (params.mass * params.g, *buoyancy, [0.0; 36]),
            Restoring::Linear(g) => (0.0, 0.0, rows6(g)),
        };
        let coef = RigidBodyCoef {
            weight,
            buoyancy,
            coriolis: if params.coriolis { 1.0 } else { 0.0 },
            r_g: v3(&params.r_g),
            r_b: v3(&params.r_b),
            dq: std::array::from_fn(|i| params.damping_quadratic[i]),
            gm,
            m: rows6(&(mrb + params.added_mass)),
            minv: rows6(&minv),
            dl: rows6(&params.damping_linear),
            thrusters: rows6(&params.thrusters),
        };
        Ok(RigidBodyCraft { restoring, params, mrb, minv, coef })
    }

    /// Parameters.
    pub fn params(&self) -> &RigidBodyParams {
        &self.params
    }

    /// M = M_RB + M_A.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        self.mrb + self.params.added_mass
    }

    /// C(ν) = C_RB(ν) + C_A(ν) (skew-symmetric parametrisation).
    pub fn coriolis(&self, nu: &Vector6<f64>) -> Matrix6<f64> {
        m2c(&self.mrb, nu) + m2c(&self.params.added_mass, nu)
    }

    /// The terms a model-based controller designs on: M, D_L, g(η) and the thruster columns.
    pub fn dynamics(&self) -> crate::dynamics::Dynamics6 {
        let rows = |m: &Matrix6<f64>| std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
        let c = &self.coef;
        crate::dynamics::Dynamics6 {
            mass: rows(&self.mass_matrix()),
            damping: rows(&self.params.damping_linear),
            quadratic_damping: std::array::from_fn(|i| self.params.damping_quadratic[i]),
            coriolis: self.params.coriolis,
            restoring: crate::dynamics::Restoring6 {
                weight: c.weight,
                buoyancy: c.buoyancy,
                r_g: c.r_g,
                r_b: c.r_b,
                g_matrix: std::array::from_fn(|i| std::array::from_fn(|j| c.gm[6 * i + j])),
            },
            actuators: (0..6).map(|j| std::array::from_fn(|i| self.params.thrusters[(i, j)])).collect(),
            inputs: (0..6).collect(),
            actuator_lag: None,
        }
    }

    /// Kinetic energy ½ νᵀ M ν (J).
    pub fn kinetic_energy(&self, nu: &Vector6<f64>) -> f64 {
        0.5 * (nu.transpose() * self.mass_matrix() * nu)[0]
    }
}

impl LaneForm<RigidBodyCraft> for RigidBodyCraft {
    const ACTIVE: bool = true;
    /// One copy of the derivative per instruction set (see [`LaneForm::INLINE`]).
    const INLINE: bool = false;
    type Coef<R: Real> = RigidBodyCoef<R>;

    /// ψ = x[11], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[11], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> RigidBodyCoef<Lanes<I>> {
        RigidBodyCoef::gather_of(isa, models, |m| &m.coef)
    }

    /// ν̇ = M⁻¹(B u + τ_env − D_L ν_r − D_q|ν_r|ν_r − C(ν_r)ν_r − g(η)) − ω × v_c, η̇ = J(η) ν, with
    /// v_c = Rᵀ vⁿ_c and ν_r = ν − [v_c; 0].
    #[inline(always)]
    fn derivative<R: Real>(
        c: &RigidBodyCoef<R>,
        _t: f64,
        x: &RealVec<R, 12>,
        u: &RealVec<R, 6>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 12> {
        let (phi, theta, psi) = (x[9], x[10], x[11]);
        let r = rzyx_rows(phi, theta, psi);
        let (p, q, rr) = (x[3], x[4], x[5]);
        let zero = x[0].lit(0.0);
        let bu = mat6_vec(&c.thrusters, [u[0], u[1], u[2], u[3], u[4], u[5]]);
        let (vc, dvc, tau) = match loads {
            None => ([zero; 3], [zero; 3], bu),
            Some(l) => {
                let n = l.current_ned;
                let vc = [
                    r[0] * n[0] + r[3] * n[1] + r[6] * n[2],
                    r[1] * n[0] + r[4] * n[1] + r[7] * n[2],
                    r[2] * n[0] + r[5] * n[1] + r[8] * n[2],
                ];
                let w = cross([p, q, rr], vc);
                let t = l.tau;
                (
                    vc,
                    [-w[0], -w[1], -w[2]],
                    [bu[0] + t[0], bu[1] + t[1], bu[2] + t[2], bu[3] + t[3], bu[4] + t[4], bu[5] + t[5]],
                )
            }
        };
        let nu_r = [x[0] - vc[0], x[1] - vc[1], x[2] - vc[2], p, q, rr];
        let eta = [x[6], x[7], x[8], phi, theta, psi];
        let ge = mat6_vec(&c.gm, eta);
        // gRvect (gnc_blocks.md §11.2) plus G η
        let gr = g_rvect_real(c.weight, c.buoyancy, [r[6], r[7], r[8]], c.r_g, c.r_b);
        let g = [gr[0] + ge[0], gr[1] + ge[1], gr[2] + ge[2], gr[3] + ge[3], gr[4] + ge[4], gr[5] + ge[5]];
        let dl = mat6_vec(&c.dl, nu_r);
        let cnu = m2c_times_real(&c.m, nu_r, nu_r);
        let mut f = [zero; 6];
        for i in 0..6 {
            let hydro = dl[i] + c.dq[i] * nu_r[i].abs() * nu_r[i] + cnu[i] * c.coriolis;
            f[i] = tau[i] - hydro - g[i];
        }
        let nu_dot = mat6_vec(&c.minv, f);
        let pos = mat3_vec(&r, [x[0], x[1], x[2]]);
        let er = euler_rates(phi, theta, p, q, rr);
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
    fn in_domain<R: Real>(_c: &RigidBodyCoef<R>, x: &RealVec<R, 12>, _current_ned: &[R; 3]) -> R::Mask {
        crate::lane_form::pitch_in_domain(x[10])
    }
}

impl Vessel for RigidBodyCraft {
    type Lanes = Self;

    type State = RigidBodyState;
    type Input = RigidBodyInput;

    type Params = RigidBodyParams;

    fn from_params(p: &RigidBodyParams) -> CoreResult<Self> {
        RigidBodyCraft::new(p.clone()).map_err(|m| match m.split_once(": ") {
            Some((key, message)) if !key.contains(' ') => {
                CoreError::Parameter { key: key.into(), message: message.into() }
            }
            _ => CoreError::Parameter { key: "mass".into(), message: m },
        })
    }

    fn params(&self) -> &RigidBodyParams {
        &self.params
    }

    fn info(&self) -> VesselInfo {
        VesselInfo::of(
            self,
            "rigid_body",
            "User-defined 6-DOF craft: M nu' + C(nu) nu + D(nu) nu + g(eta) = B u (Fossen 1994 eq. 2.172)",
            signals_6dof("down position"),
            (0..6)
                .map(|i| Signal {
                    name: ["u1", "u2", "u3", "u4", "u5", "u6"][i],
                    unit: "-",
                    description: "actuator command (tau = B u; default B = I: tau_X..tau_N in N, N*m)",
                    limits: None,
                })
                .collect(),
        )
        .with_dynamics(self.dynamics())
    }

    #[inline]
    fn derivative(&self, t: f64, x: &RigidBodyState, u: &RigidBodyInput, loads: &Loads) -> RigidBodyState {
        let l = RealLoads::of(loads);
        RigidBodyState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    fn eta(&self, x: &RigidBodyState) -> [f64; 6] {
        crate::vessel::eta_6dof(x.as_slice())
    }

    fn nu(&self, x: &RigidBodyState) -> [f64; 6] {
        crate::vessel::nu_6dof(x.as_slice())
    }

    fn nominal_state(&self) -> RigidBodyState {
        RigidBodyState::zeros()
    }

    fn check_domain(&self, x: &RigidBodyState, _current_ned: &[f64; 3]) -> Result<(), String> {
        crate::vessel::check_pitch(x[10])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::{ClassicRk4, Integrator, IntegratorState};
    use proptest::prelude::*;

    fn body() -> RigidBodyCraft {
        let mut added = Matrix6::from_diagonal(&Vector6::new(5.0, 60.0, 60.0, 0.5, 8.0, 8.0));
        added[(1, 5)] = 2.0;
        added[(5, 1)] = 2.0;
        RigidBodyCraft::new(RigidBodyParams {
            mass: 120.0,
            inertia: Matrix3::new(4.0, 0.1, 0.0, 0.1, 30.0, 0.0, 0.0, 0.0, 30.0),
            r_g: Vector3::new(0.05, 0.0, 0.02),
            r_b: Vector3::new(0.05, 0.0, 0.0),
            added_mass: added,
            damping_linear: Matrix6::from_diagonal(&Vector6::new(8.0, 40.0, 40.0, 2.0, 20.0, 20.0)),
            damping_quadratic: Vector6::new(5.0, 50.0, 50.0, 1.0, 10.0, 10.0),
            buoyancy: Some(120.0 * 9.81),
            ..RigidBodyParams::default()
        })
        .unwrap()
    }

    proptest! {
        #[test]
        fn coriolis_is_skew_and_does_no_work(nu in prop::array::uniform6(-3.0f64..3.0)) {
            let b = body();
            let nu = Vector6::from(nu);
            let c = b.coriolis(&nu);
            prop_assert!((nu.transpose() * c * nu)[0].abs() < 1e-9);
            prop_assert!((c + c.transpose()).abs().max() < 1e-9);
        }
    }

    #[test]
    fn unforced_damped_neutral_body_loses_kinetic_energy_monotonically() {
        // W = B and the CB at the CG: the restoring forces vanish and store no potential energy,
        // so the kinetic energy alone must fall
        let mut p = body().params().clone();
        p.r_b = p.r_g;
        let b = RigidBodyCraft::new(p).unwrap();
        let mut x = RigidBodyState::zeros();
        x.as_mut_slice()[..6].copy_from_slice(&[1.5, -0.4, 0.3, 0.5, -0.3, 0.8]);
        let u = RigidBodyInput::zeros();
        let mut mem = IntegratorState::default();
        let e0 = b.kinetic_energy(&Vector6::from_fn(|i, _| x[i]));
        let mut e_prev = e0;
        for k in 0..2000 {
            x = ClassicRk4.step(&mut mem, k as f64 * 0.01, &x, 0.01, |t, xs| b.derivative(t, xs, &u, &Loads::ZERO));
            let e = b.kinetic_energy(&Vector6::from_fn(|i, _| x[i]));
            assert!(e < e_prev, "step {k}: kinetic energy rose from {e_prev} to {e}");
            e_prev = e;
        }
        // dE/dt = -nu^T D(nu) nu <= -lambda_min(D_L) |nu|^2 <= -2 lambda_min(D_L)/lambda_max(M) E (C does
        // no work, quadratic damping only dissipates), so E(20 s) <= E0 exp(-40 lambda_min/lambda_max)
        let m = b.mass_matrix();
        let ms = (m + m.transpose()) * 0.5;
        let lmax = ms.symmetric_eigenvalues().max();
        let lmin = b.params().damping_linear.symmetric_eigenvalues().min();
        let bound = e0 * (-2.0 * 20.0 * lmin / lmax).exp();
        assert!(e_prev <= bound, "E(20 s) = {e_prev} above the bound {bound}");
    }

    #[test]
    fn body_at_rest_with_w_equal_b_stays_at_rest() {
        let b = body();
        let mut x = RigidBodyState::zeros();
        x[6] = 3.0;
        x[8] = 10.0;
        let d = b.derivative(0.0, &x, &RigidBodyInput::zeros(), &Loads::ZERO);
        assert!(d.iter().all(|v| *v == 0.0), "{d:?}");
    }

    #[test]
    fn the_semisub_as_a_rigid_body_matches_the_library_model() {
        use crate::vessels::semisub::{rig_matrices, RigData, Semisub};
        let data = RigData::default();
        let rig = rig_matrices(&data);
        let m = data.mass;
        let [rx, ry, rz] = data.gyration;
        let craft = RigidBodyCraft::new(RigidBodyParams {
            mass: m,
            inertia: Matrix3::from_diagonal(&Vector3::new(m * rx * rx, m * ry * ry, m * rz * rz)),
            r_g: Vector3::from(data.r_cg),
            r_b: Vector3::zeros(),
            added_mass: rig.ma,
            damping_linear: rig.d,
            damping_quadratic: Vector6::zeros(),
            restoring_matrix: Some(rig.g),
            coriolis: false,
            g: data.g,
            ..RigidBodyParams::default()
        })
        .unwrap();
        assert!((craft.mass_matrix() - rig.m).abs().max() <= 1e-12 * rig.m.abs().max());
        let semi = Semisub::default();
        let u = RigidBodyInput::from([1e5, 5e4, 0.0, 0.0, 0.0, 2e6]);
        let (mut xa, mut xb) = (RigidBodyState::zeros(), RigidBodyState::zeros());
        let (mut ma, mut mb) = (IntegratorState::default(), IntegratorState::default());
        for k in 0..3000 {
            let t = k as f64 * 0.1;
            xa = ClassicRk4.step(&mut ma, t, &xa, 0.1, |tt, xs| craft.derivative(tt, xs, &u, &Loads::ZERO));
            // the semisub's state is [nu eta] in the same order
            xb = ClassicRk4.step(&mut mb, t, &xb, 0.1, |tt, xs| semi.derivative(tt, xs, &u, &Loads::ZERO));
        }
        for i in 0..12 {
            assert!((xa[i] - xb[i]).abs() <= 1e-9 * xb[i].abs().max(1.0), "state {i}: {} vs {}", xa[i], xb[i]);
        }
        assert!(xa[6] > 30.0, "the rig moved: x = {}", xa[6]);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let mut p = RigidBodyParams::default();
        p.mass = 0.0;
        assert!(RigidBodyCraft::new(p).unwrap_err().contains("mass: value 0 out of range > 0"));
        let p = RigidBodyParams {
            buoyancy: Some(900.0),
            restoring_matrix: Some(Matrix6::identity()),
            ..Default::default()
        };
        let e = RigidBodyCraft::from_params(&p).unwrap_err().to_string();
        assert!(e.starts_with("buoyancy: ") && e.contains("not both"), "{e}");
        let mut p = RigidBodyParams::default();
        p.inertia[(0, 1)] = 5.0;
        assert!(RigidBodyCraft::new(p).unwrap_err().contains("symmetric"));
        let mut p = RigidBodyParams::default();
        p.inertia = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        assert!(RigidBodyCraft::new(p).unwrap_err().contains("positive definite"));
    }

    #[test]
    fn a_full_rigid_body_mass_matrix_can_be_given() {
        // M_RB given as the matrix from mass, inertia and r_g: the same craft, bit for bit
        let b = body();
        let computed = b.mass_matrix() - b.params().added_mass;
        let given = RigidBodyCraft::new(RigidBodyParams { M_RB: Some(computed), ..b.params().clone() }).unwrap();
        let mut x = RigidBodyState::zeros();
        x.as_mut_slice()[..6].copy_from_slice(&[1.0, 0.2, -0.1, 0.05, 0.02, -0.03]);
        x[9] = 0.1;
        let u = RigidBodyInput::from([10.0, 0.0, 5.0, 0.0, 1.0, 0.0]);
        assert_eq!(b.derivative(0.0, &x, &u, &Loads::ZERO), given.derivative(0.0, &x, &u, &Loads::ZERO));
        // an M_RB the mass, inertia and CG cannot express (a coupled yaw-sway product) is used as given
        let mut coupled = computed;
        coupled[(1, 5)] += 7.0;
        coupled[(5, 1)] += 7.0;
        let c = RigidBodyCraft::new(RigidBodyParams { M_RB: Some(coupled), ..b.params().clone() }).unwrap();
        assert_eq!(c.mass_matrix(), coupled + b.params().added_mass);
        assert_ne!(c.derivative(0.0, &x, &u, &Loads::ZERO), b.derivative(0.0, &x, &u, &Loads::ZERO));
        let singular = RigidBodyParams { M_RB: Some(Matrix6::zeros()), ..RigidBodyParams::default() };
        assert!(RigidBodyCraft::new(singular).unwrap_err().contains("singular"));
    }
}
