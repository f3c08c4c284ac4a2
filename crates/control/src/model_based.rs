//! Model-based tracking on a 6-DOF craft (Fossen 1994 §4.5.2–4.5.5, §4.5.8; control.md §6):
//! feedback linearisation, adaptive feedback linearisation, Slotine–Li, Sadegh–Horowitz and the
//! passive adaptive law with integral action (§4.5.7) in their MIMO form, on the craft's M ν̇ + C(ν)ν + D(ν)ν + g(η) = τ ([`Dynamics6`]), with the
//! adaptive laws estimating M, D and g through a linear parametrisation and an optional
//! σ-modification against parameter drift.

use crate::actuation::Actuation;
use crate::reference::SecondOrderReference;
use vesselsim_core::angle::ssa;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::dynamics::Dynamics6;
use vesselsim_core::kinematics::{eulerang, rzyx};
use vesselsim_core::nalgebra::{Matrix6, SMatrix, SVector, Vector6};

/// Parameters estimated: [M₁₁..M₆₆, D₁₁..D₆₆, d_q,1..d_q,6, W − B, (W r_g − B r_b)ₓ,ᵧ,𝓏].
pub const N_THETA: usize = 22;
/// θ (units of each entry: kg or kg m², N s/m or N m s, N s²/m² or N m s², N, N m).
pub type Theta = SVector<f64, N_THETA>;
/// Φ: one column per entry of θ.
pub type Regressor = SMatrix<f64, 6, N_THETA>;

/// The linear parametrisation M a + C(ν) v + D(ν) v + g(η) = Φ(a, v, ν, η) θ + κ(a, v, ν, η)
/// of a craft (Fossen 1994 §4.5.3): θ holds the diagonals of M, D and D_q, the net weight
/// W − B and the moment vector W r_g − B r_b of g(η) = gRvect + Gη (gnc_blocks.md §11.2); the
/// known part κ the off-diagonal M (in M a and in its C(ν) = m2c(M, ν), which is linear in M),
/// the off-diagonal D and G η.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Parametrisation {
    m_off: Matrix6<f64>,
    d_off: Matrix6<f64>,
    g_lin: Matrix6<f64>,
    coriolis: bool,
}

impl Parametrisation {
    /// The parametrisation of `d` and its true θ.
    pub fn of(d: &Dynamics6) -> (Self, Theta) {
        let (m, dl) = (d.mass_matrix(), d.damping_matrix());
        let off = |a: &Matrix6<f64>| Matrix6::from_fn(|i, j| if i == j { 0.0 } else { a[(i, j)] });
        let r = &d.restoring;
        let mut theta = Theta::zeros();
        for i in 0..6 {
            theta[i] = m[(i, i)];
            theta[6 + i] = dl[(i, i)];
            theta[12 + i] = d.quadratic_damping[i];
        }
        theta[18] = r.weight - r.buoyancy;
        for k in 0..3 {
            theta[19 + k] = r.weight * r.r_g[k] - r.buoyancy * r.r_b[k];
        }
        let g_lin = Matrix6::from_fn(|i, j| r.g_matrix[i][j]);
        (Parametrisation { m_off: off(&m), d_off: off(&dl), g_lin, coriolis: d.coriolis }, theta)
    }

    /// Φ(a, v, ν, η).
    pub fn regressor(&self, a: &Vector6<f64>, v: &Vector6<f64>, nu: &Vector6<f64>, eta: &[f64; 6]) -> Regressor {
        let mut phi = Regressor::zeros();
        for i in 0..6 {
            let mut e = Matrix6::zeros();
            e[(i, i)] = 1.0;
            let mut col = Vector6::zeros();
            col[i] = a[i];
            if self.coriolis {
                col += vesselsim_core::rigid_body::m2c_times(&e, nu, v);
            }
            phi.set_column(i, &col);
            phi[(i, 6 + i)] = v[i];
            phi[(i, 12 + i)] = nu[i].abs() * v[i];
        }
        let r = rzyx(eta[3], eta[4], eta[5]);
        let (r31, r32, r33) = (r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        phi.set_column(18, &Vector6::new(-r31, -r32, -r33, 0.0, 0.0, 0.0));
        phi.set_column(19, &Vector6::new(0.0, 0.0, 0.0, 0.0, r33, -r32));
        phi.set_column(20, &Vector6::new(0.0, 0.0, 0.0, -r33, 0.0, r31));
        phi.set_column(21, &Vector6::new(0.0, 0.0, 0.0, r32, -r31, 0.0));
        phi
    }

    /// κ(a, v, ν, η).
    pub fn known(&self, a: &Vector6<f64>, v: &Vector6<f64>, nu: &Vector6<f64>, eta: &[f64; 6]) -> Vector6<f64> {
        let mut k = self.m_off * a + self.d_off * v + self.g_lin * Vector6::from_column_slice(eta);
        if self.coriolis {
            k += vesselsim_core::rigid_body::m2c_times(&self.m_off, nu, v);
        }
        k
    }

    /// M̂ = the off-diagonal M + diag(θ̂ masses).
    pub fn mass(&self, theta: &Theta) -> Matrix6<f64> {
        let mut m = self.m_off;
        for i in 0..6 {
            m[(i, i)] = theta[i];
        }
        m
    }
}

/// The law, with the earth-frame errors η̃ = η − η_d (angles by ssa), η̃̇ = J(η)ν − η̇_d.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ModelLaw {
    /// Feedback linearisation (4.5.2, control.md §6.1) with the craft's own parameters:
    /// a_η = η̈_d − K_d η̃̇ − K_p η̃ − K_i ∫η̃, a_ν = J⁻¹(a_η − J̇ν), τ = M a_ν + C(ν)ν + D(ν)ν + g(η);
    /// the error obeys η̃̈ + K_d η̃̇ + K_p η̃ + K_i∫η̃ = 0 (gains in 1/s², 1/s, 1/s³).
    Fl {
        /// K_p, K_d, K_i per DOF.
        kp: [f64; 6],
        /// K_d.
        kd: [f64; 6],
        /// K_i.
        ki: [f64; 6],
    },
    /// Adaptive feedback linearisation (4.5.3, control.md §6.2, reconstructed): the `Fl` law on
    /// estimates, τ = Φ(a_ν, ν, ν, η)θ̂ + κ. The error then obeys
    /// η̃̈ + K_d η̃̇ + K_p η̃ = J M̂⁻¹ Φ(ν̇, ν, ν, η) θ̃, and with x_e = [η̃, η̃̇] per DOF and P_i of
    /// A_iᵀP_i + P_iA_i = −I (A_i = [0 1; −K_p −K_d]) the update is
    /// θ̂' = −Γ Φ(ν̇, ν, ν, η)ᵀ M̂⁻ᵀ Jᵀ w − σ(θ̂ − θ̂₀) with w_i = P_i,21 η̃_i + P_i,22 η̃̇_i. ν̇ is
    /// measured as the backward difference of ν over the step; M̂'s diagonal is projected onto
    /// ≥ `m_min`.
    AdaptiveFl {
        /// K_p, K_d per DOF (1/s², 1/s).
        kp: [f64; 6],
        /// K_d.
        kd: [f64; 6],
        /// The lower bound of each estimated M_ii.
        m_min: [f64; 6],
    },
    /// Slotine–Li (4.5.4, control.md §6.3) in the body frame: s = η̃̇ + Λη̃, ν_r = J⁻¹(η̇_d − Λη̃),
    /// ν̇_r = J⁻¹(η̈_d − Λη̃̇ − J̇ν_r), τ = Φ(ν̇_r, ν_r, ν, η)θ̂ + κ − Jᵀ K_D s,
    /// θ̂' = −Γ Φᵀ J⁻¹ s − σ(θ̂ − θ̂₀). With σ = 0, V = ½ s_νᵀ M s_ν + ½ θ̃ᵀΓ⁻¹θ̃ (s_ν = J⁻¹ s) has
    /// V̇ = −s_νᵀ(D(ν) + JᵀK_D J) s_ν ≤ 0 (C(ν) skew-symmetric).
    SlotineLi {
        /// Λ per DOF (1/s).
        lambda: [f64; 6],
        /// K_D per DOF (N s/m, N m s).
        kd: [f64; 6],
    },
    /// Sadegh–Horowitz (4.5.5, control.md §6.4): the regressor on the desired trajectory,
    /// Φ_d = Φ(ν̇_d, ν_d, ν_d, η_d), τ = Φ_d θ̂ + κ_d − Jᵀ(K_P η̃ + K_D s + k_a ‖η̃‖² s),
    /// θ̂' = −Γ Φ_dᵀ J⁻¹ s − σ(θ̂ − θ̂₀), s = η̃̇ + Λη̃.
    SadeghHorowitz {
        /// Λ per DOF (1/s).
        lambda: [f64; 6],
        /// K_P per DOF (N/m, N m/rad).
        kp: [f64; 6],
        /// K_D per DOF (N s/m, N m s).
        kd: [f64; 6],
        /// k_a (N s/m³), on ‖η̃‖² s.
        ka: f64,
    },
    /// Passive adaptive control with integral action (§4.5.7, after Berghuis 1993; derived here
    /// from the passivity theorem, control.md has no figures): every law above whose error
    /// system is M ṡ_ν + (C(ν) + D(ν) + JᵀK_D J) s_ν = Φθ̃ — a strictly passive map from Φθ̃ to
    /// s_ν — in negative feedback with the passive update θ̂' = −ΓΦᵀs_ν is stable; the sliding
    /// variable may be any s = H(p)η̃ whose inverse filter is stable. Here H(p) = (p + Λ)²/p,
    /// s = η̃̇ + 2Λη̃ + Λ²ξ with ξ = ∫η̃: η̇_r = η̇_d − 2Λη̃ − Λ²ξ, ν_r = J⁻¹η̇_r,
    /// ν̇_r = J⁻¹(η̈_d − 2Λη̃̇ − Λ²η̃ − J̇ν_r), τ = Φ(ν̇_r, ν_r, ν, η)θ̂ + κ − JᵀK_D s,
    /// θ̂' = −ΓΦᵀJ⁻¹s − σ(θ̂ − θ̂₀). V = ½s_νᵀMs_ν + ½θ̃ᵀΓ⁻¹θ̃ has V̇ = −s_νᵀ(D(ν) + JᵀK_D J)s_ν
    /// as for Slotine–Li; but a constant load w the model cannot express (a current's drag)
    /// leaves s_ν at a constant s*, which Slotine–Li's H(p) = p + Λ turns into a pose offset
    /// s*/Λ and this one into ξ → s*/Λ², η̃ → 0.
    PassiveAdaptive {
        /// Λ per DOF (1/s).
        lambda: [f64; 6],
        /// K_D per DOF (N s/m, N m s).
        kd: [f64; 6],
    },
    /// Cascaded adaptive control with actuator dynamics (§4.5.6, by backstepping; derived here,
    /// control.md has no figures): actuators T u̇_a + u_a = u (T diagonal, unknown), τ = B u_a.
    /// The outer loop is Slotine–Li's τ_d with its update; u_d is τ_d allocated to the actuators
    /// and z = u_a − u_d. The command u = u_a + T̂ u̇_d − K_z z − Bᵀs_ν gives
    /// T ż = diag(u̇_d) t̃ − K_z z − Bᵀs_ν (t̃ = T̂ − T), and with T̂' = −Γ_T diag(u̇_d) z (T̂ kept
    /// ≥ `t_min`) V = ½s_νᵀMs_ν + ½θ̃ᵀΓ⁻¹θ̃ + ½zᵀTz + ½t̃ᵀΓ_T⁻¹t̃ has
    /// V̇ = −s_νᵀ(D(ν) + JᵀK_D J)s_ν − zᵀK_z z ≤ 0: the cross term s_νᵀBz of the outer loop is
    /// cancelled. u̇_d is the backward difference of u_d over the step; u_a is measured.
    CascadedAdaptive {
        /// Λ per DOF (1/s).
        lambda: [f64; 6],
        /// K_D per DOF (N s/m, N m s).
        kd: [f64; 6],
        /// K_z per actuator (dimensionless: T ż = −K_z z + …, z decays over T/K_z).
        kz: [f64; 6],
        /// Γ_T per actuator.
        gamma_t: [f64; 6],
        /// The lower bound of each T̂_i (s).
        t_min: f64,
    },
}

/// The actuator loop of [`ModelLaw::CascadedAdaptive`]: each actuator's input index, its
/// column of B, its T̂, and u_d of the last step.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cascade {
    /// (input index, B column) per actuator.
    pub actuators: Vec<(usize, [f64; 6])>,
    /// Index of u_a[0] in the state (u_a of input i at `states + i`).
    pub states: usize,
    /// T̂ (s) per actuator, in the order of `actuators`.
    pub t_hat: Vec<f64>,
    last_u_d: Option<Vec<f64>>,
}

impl Cascade {
    /// The loop for `actuators` with outputs from state `states` and initial T̂.
    pub fn new(actuators: Vec<(usize, [f64; 6])>, states: usize, t_hat: Vec<f64>) -> Self {
        Cascade { actuators, states, t_hat, last_u_d: None }
    }

    /// u_d of the last step, per actuator (None before the first).
    pub fn u_d(&self) -> Option<&[f64]> {
        self.last_u_d.as_deref()
    }
}

impl ModelLaw {
    /// The registry name of the law.
    pub fn name(&self) -> &'static str {
        match self {
            ModelLaw::Fl { .. } => "fl",
            ModelLaw::AdaptiveFl { .. } => "adaptive_fl",
            ModelLaw::SlotineLi { .. } => "slotine_li",
            ModelLaw::SadeghHorowitz { .. } => "sadegh_horowitz",
            ModelLaw::PassiveAdaptive { .. } => "passive_adaptive",
            ModelLaw::CascadedAdaptive { .. } => "cascaded_adaptive",
        }
    }
}

/// P of A ᵀP + PA = −I for A = [0 1; −a −b] (a, b > 0): [p11 p12; p12 p22].
pub fn lyapunov2(a: f64, b: f64) -> [[f64; 2]; 2] {
    let p12 = 1.0 / (2.0 * a);
    let p22 = (p12 + 0.5) / b;
    [[a * p22 + b * p12, p12], [p12, p22]]
}

/// J̇(η)ν by a central difference of J along η̇ = J(η)ν over ±10⁻⁵ s (relative error ~10⁻¹⁰).
fn j_dot_times(eta: &[f64; 6], eta_dot: &Vector6<f64>, v: &Vector6<f64>) -> Vector6<f64> {
    let h = 1e-5;
    let at = |s: f64| {
        let e: [f64; 6] = std::array::from_fn(|i| eta[i] + s * eta_dot[i]);
        eulerang(&e).map(|j| j * v).unwrap_or_else(|_| Vector6::zeros())
    };
    (at(h) - at(-h)) / (2.0 * h)
}

/// A model-based tracking controller: a pose set-point through a critically damped
/// second-order reference model per DOF (exact ZOH, angles by ssa; it starts at the first
/// observed pose and gives η_d, η̇_d, η̈_d), one [`ModelLaw`], and [`Actuation`] to the craft's
/// actuators. Estimates (adaptive laws) advance by Euler after the command, with the control
/// held over the step. DOFs not steered get no force and no error. Near θ = ±90° (J singular)
/// the command is zero.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ModelBased {
    /// The law.
    pub law: ModelLaw,
    /// The parametrisation (and the known part) of the craft.
    pub model: Parametrisation,
    /// The parameters the law uses now (the craft's own for `Fl`).
    pub theta: Theta,
    /// θ̂₀, the σ-modification's prior.
    pub theta0: Theta,
    /// diag Γ.
    pub gamma: Theta,
    /// σ (1/s): the leakage rate of the estimates towards θ̂₀.
    pub sigma: f64,
    set_point: [f64; 6],
    reference: Option<[SecondOrderReference; 6]>,
    actuation: Actuation,
    z: [f64; 6],
    last_nu: Option<Vector6<f64>>,
    tau: Vector6<f64>,
    error: [f64; 6],
    cascade: Option<Cascade>,
}

impl ModelBased {
    /// A controller to `set_point` [x y z φ θ ψ] (m, rad) with the reference model's ω (rad/s;
    /// `None`: the set-point itself, η̇_d = η̈_d = 0).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        law: ModelLaw,
        model: Parametrisation,
        theta: Theta,
        gamma: Theta,
        sigma: f64,
        set_point: [f64; 6],
        reference_omega: Option<f64>,
        actuation: Actuation,
    ) -> Self {
        let reference = reference_omega.map(|omega| {
            [SecondOrderReference { omega, zeta: 1.0, damping: 0.0, v_max: None, state: [f64::NAN, 0.0] }; 6]
        });
        ModelBased {
            law,
            model,
            theta,
            theta0: theta,
            gamma,
            sigma,
            set_point,
            reference,
            actuation,
            z: [0.0; 6],
            last_nu: None,
            tau: Vector6::zeros(),
            error: [0.0; 6],
            cascade: None,
        }
    }

    /// With the actuator loop of [`ModelLaw::CascadedAdaptive`].
    pub fn with_cascade(mut self, cascade: Cascade) -> Self {
        self.cascade = Some(cascade);
        self
    }

    /// The actuator loop, if any.
    pub fn cascade(&self) -> Option<&Cascade> {
        self.cascade.as_ref()
    }

    /// Moves the set-point (the reference model carries on from where it is).
    pub fn set_point(&mut self, eta_c: [f64; 6]) {
        self.set_point = eta_c;
    }

    /// η_d, η̇_d, η̈_d now.
    pub fn desired(&self) -> ([f64; 6], [f64; 6], [f64; 6]) {
        let Some(r) = &self.reference else { return (self.set_point, [0.0; 6], [0.0; 6]) };
        let w = |i: usize| r[i].omega;
        let c =
            |i: usize| if i >= 3 { r[i].state[0] + ssa(self.set_point[i] - r[i].state[0]) } else { self.set_point[i] };
        (
            std::array::from_fn(|i| r[i].state[0]),
            std::array::from_fn(|i| r[i].state[1]),
            std::array::from_fn(|i| w(i) * w(i) * (c(i) - r[i].state[0]) - 2.0 * w(i) * r[i].state[1]),
        )
    }

    /// ∫η̃ dt of the laws with integral action (`Fl`'s K_i term, `PassiveAdaptive`'s ξ),
    /// Euler over the steps so far.
    pub fn integral(&self) -> [f64; 6] {
        self.z
    }

    /// The commanded τ of the last step (before the limits).
    pub fn tau(&self) -> Vector6<f64> {
        self.tau
    }

    /// θ̂ ← θ̂ + h Γ rate, with the leakage −σ(θ̂ − θ̂₀) taken implicitly (stable for any σ h).
    fn update(&mut self, rate: Theta, dt: f64) {
        let pushed = self.theta + self.gamma.component_mul(&rate) * dt;
        self.theta = (pushed + self.theta0 * (self.sigma * dt)) / (1.0 + self.sigma * dt);
        if let ModelLaw::AdaptiveFl { m_min, .. } = &self.law {
            for (th, m) in self.theta.iter_mut().zip(m_min) {
                *th = th.max(*m);
            }
        }
    }
}

impl Controller for ModelBased {
    vesselsim_core::saved_as!(ModelBased);

    fn name(&self) -> &'static str {
        self.law.name()
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let (eta, nu) = (obs.eta, Vector6::from_column_slice(obs.nu));
        for (i, r) in self.reference.iter_mut().flatten().enumerate() {
            if r.state[0].is_nan() {
                r.state[0] = eta[i];
            }
        }
        let (eta_d, eta_d_dot, eta_d_ddot) = self.desired();
        let steered: [bool; 6] = std::array::from_fn(|i| self.actuation.dofs().contains(&i));
        let v6 = |a: [f64; 6]| Vector6::from_column_slice(&a);
        let mask = |v: Vector6<f64>| Vector6::from_fn(|i, _| if steered[i] { v[i] } else { 0.0 });
        let e = mask(Vector6::from_fn(|i, _| if i >= 3 { ssa(eta[i] - eta_d[i]) } else { eta[i] - eta_d[i] }));
        let Some((j, ji)) = eulerang(eta).ok().and_then(|j| Some((j, j.try_inverse()?))) else {
            self.tau = Vector6::zeros();
            self.actuation.apply(&self.tau, u);
            return;
        };
        let eta_dot = j * nu;
        let e_dot = mask(eta_dot - v6(eta_d_dot));
        let nu_meas_dot = self.last_nu.map(|l| (nu - l) / dt);
        self.last_nu = Some(nu);
        let mut rate = None;
        let mut s_nu = None;
        let tau = match self.law.clone() {
            ModelLaw::Fl { kp, kd, ki } => {
                let a_eta =
                    Vector6::from_fn(|i, _| eta_d_ddot[i] - kd[i] * e_dot[i] - kp[i] * e[i] - ki[i] * self.z[i]);
                let a_nu = ji * (mask(a_eta) - j_dot_times(eta, &eta_dot, &nu));
                self.model.regressor(&a_nu, &nu, &nu, eta) * self.theta + self.model.known(&a_nu, &nu, &nu, eta)
            }
            ModelLaw::AdaptiveFl { kp, kd, .. } => {
                let a_eta = Vector6::from_fn(|i, _| eta_d_ddot[i] - kd[i] * e_dot[i] - kp[i] * e[i]);
                let a_nu = ji * (mask(a_eta) - j_dot_times(eta, &eta_dot, &nu));
                if let (Some(acc), Some(mi)) = (nu_meas_dot, self.model.mass(&self.theta).try_inverse()) {
                    let w = Vector6::from_fn(|i, _| {
                        let p = lyapunov2(kp[i], kd[i]);
                        p[1][0] * e[i] + p[1][1] * e_dot[i]
                    });
                    let phi = self.model.regressor(&acc, &nu, &nu, eta);
                    rate = Some(-(phi.transpose() * (mi.transpose() * (j.transpose() * mask(w)))));
                }
                self.model.regressor(&a_nu, &nu, &nu, eta) * self.theta + self.model.known(&a_nu, &nu, &nu, eta)
            }
            ModelLaw::SlotineLi { lambda, kd } | ModelLaw::CascadedAdaptive { lambda, kd, .. } => {
                let s = e_dot + Vector6::from_fn(|i, _| lambda[i] * e[i]);
                s_nu = Some(ji * s);
                let eta_r_dot = v6(eta_d_dot) - mask(Vector6::from_fn(|i, _| lambda[i] * e[i]));
                let eta_r_ddot = v6(eta_d_ddot) - mask(Vector6::from_fn(|i, _| lambda[i] * e_dot[i]));
                let nu_r = ji * eta_r_dot;
                let nu_r_dot = ji * (eta_r_ddot - j_dot_times(eta, &eta_dot, &nu_r));
                let phi = self.model.regressor(&nu_r_dot, &nu_r, &nu, eta);
                rate = Some(-(phi.transpose() * (ji * s)));
                phi * self.theta + self.model.known(&nu_r_dot, &nu_r, &nu, eta)
                    - j.transpose() * Vector6::from_fn(|i, _| kd[i] * s[i])
            }
            ModelLaw::PassiveAdaptive { lambda, kd } => {
                let l = |i: usize| lambda[i];
                let s = e_dot + Vector6::from_fn(|i, _| 2.0 * l(i) * e[i] + l(i) * l(i) * self.z[i]);
                let eta_r_dot =
                    v6(eta_d_dot) - mask(Vector6::from_fn(|i, _| 2.0 * l(i) * e[i] + l(i) * l(i) * self.z[i]));
                let eta_r_ddot =
                    v6(eta_d_ddot) - mask(Vector6::from_fn(|i, _| 2.0 * l(i) * e_dot[i] + l(i) * l(i) * e[i]));
                let nu_r = ji * eta_r_dot;
                let nu_r_dot = ji * (eta_r_ddot - j_dot_times(eta, &eta_dot, &nu_r));
                let phi = self.model.regressor(&nu_r_dot, &nu_r, &nu, eta);
                rate = Some(-(phi.transpose() * (ji * s)));
                phi * self.theta + self.model.known(&nu_r_dot, &nu_r, &nu, eta)
                    - j.transpose() * Vector6::from_fn(|i, _| kd[i] * s[i])
            }
            ModelLaw::SadeghHorowitz { lambda, kp, kd, ka } => {
                let s = e_dot + Vector6::from_fn(|i, _| lambda[i] * e[i]);
                let (nu_d, nu_d_dot) = match eulerang(&eta_d).ok().and_then(|jd| Some((jd, jd.try_inverse()?))) {
                    Some((jd, jdi)) => {
                        let nu_d = jdi * v6(eta_d_dot);
                        (nu_d, jdi * (v6(eta_d_ddot) - j_dot_times(&eta_d, &(jd * nu_d), &nu_d)))
                    }
                    None => (Vector6::zeros(), Vector6::zeros()),
                };
                let phi_d = self.model.regressor(&nu_d_dot, &nu_d, &nu_d, &eta_d);
                rate = Some(-(phi_d.transpose() * (ji * s)));
                let e2 = e.norm_squared();
                let earth = Vector6::from_fn(|i, _| kp[i] * e[i] + kd[i] * s[i] + ka * e2 * s[i]);
                phi_d * self.theta + self.model.known(&nu_d_dot, &nu_d, &nu_d, &eta_d) - j.transpose() * earth
            }
        };
        let tau = mask(tau);
        self.tau = tau;
        self.error = std::array::from_fn(|i| e[i]);
        self.actuation.apply(&tau, u);
        if let (ModelLaw::CascadedAdaptive { kz, gamma_t, t_min, .. }, Some(c), Some(s_nu)) =
            (&self.law, &mut self.cascade, s_nu)
        {
            // u holds u_d: the actuator loop turns it into the command
            let u_d: Vec<f64> = c.actuators.iter().map(|(i, _)| u[*i]).collect();
            let last = c.last_u_d.replace(u_d.clone());
            for (k, (input, column)) in c.actuators.iter().enumerate() {
                let u_a = obs.state[c.states + input];
                let u_d_dot = last.as_ref().map_or(0.0, |l| (u_d[k] - l[k]) / dt);
                let z = u_a - u_d[k];
                let cross: f64 = (0..6).map(|i| column[i] * s_nu[i]).sum();
                u[*input] = u_a + c.t_hat[k] * u_d_dot - kz[k] * z - cross;
                c.t_hat[k] = (c.t_hat[k] - dt * gamma_t[k] * u_d_dot * z).max(*t_min);
            }
        }
        if let ModelLaw::Fl { .. } | ModelLaw::PassiveAdaptive { .. } = self.law {
            // conditional integration: ξ holds while an actuator is at its limit
            if !self.actuation.saturated() {
                for (z, e) in self.z.iter_mut().zip(e.iter()) {
                    *z += dt * e;
                }
            }
        }
        if let Some(rate) = rate {
            self.update(rate, dt);
        }
        for (i, r) in self.reference.iter_mut().flatten().enumerate() {
            let c = if i >= 3 { r.state[0] + ssa(self.set_point[i] - r.state[0]) } else { self.set_point[i] };
            r.step_exact(c, dt);
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        const DOF: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
        const TAU: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];
        let name = self.law.name();
        for (n, tau) in TAU.iter().zip(self.tau.iter()) {
            out.push((format!("{name}.tau_{n}"), *tau));
        }
        for (n, e) in DOF.iter().zip(self.error) {
            out.push((format!("{name}.e_{n}"), e));
        }
        if !matches!(self.law, ModelLaw::Fl { .. }) {
            for (n, th) in THETA_NAMES.iter().zip(self.theta.iter()) {
                out.push((format!("{name}.{n}"), *th));
            }
        }
        if let Some(c) = &self.cascade {
            for ((input, _), t) in c.actuators.iter().zip(&c.t_hat) {
                out.push((format!("{name}.t_hat_{}", input + 1), *t));
            }
        }
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference {
            heading: Some(self.set_point[5]),
            position: Some([self.set_point[0], self.set_point[1]]),
            ..Default::default()
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// The names of θ's entries in recordings.
pub const THETA_NAMES: [&str; N_THETA] = [
    "m_11",
    "m_22",
    "m_33",
    "m_44",
    "m_55",
    "m_66",
    "d_11",
    "d_22",
    "d_33",
    "d_44",
    "d_55",
    "d_66",
    "dq_1",
    "dq_2",
    "dq_3",
    "dq_4",
    "dq_5",
    "dq_6",
    "w_minus_b",
    "bg_x",
    "bg_y",
    "bg_z",
];
