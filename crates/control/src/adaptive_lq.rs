//! Adaptive LQ heading autopilot (Fossen 1994 §6.3.4; control.md §7.3, §12.9, §4.4): recursive
//! least squares identifies the first-order Nomoto model with a bias on the exact
//! discretisation r_{k+1} = a r_k + b δ_k + c, and the LQ gains of §4.4 are recomputed from the
//! estimates K = b/(1 − a), T = −h/ln a every step.

use crate::lq::nomoto_lq_gains;
use vesselsim_core::angle::{sat, ssa};
use vesselsim_core::controller::{Controller, Observation};

/// Recursive least squares with exponential forgetting (λ_f ∈ (0, 1]) on
/// r_{k+1} = a r_k + b δ_k + c, regressor φ = [r_k, δ_k, 1] (control.md §12.9):
/// g = Pφ/(λ_f + φᵀPφ), θ ← θ + g (y − φᵀθ), P ← (P − g φᵀP)/λ_f. Forgetting is suspended while
/// tr P exceeds its initial value, so P cannot wind up while nothing excites the ship.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NomotoRls {
    /// θ = [a, b (rad/s per rad of rudder), c (rad/s)].
    pub theta: [f64; 3],
    /// The covariance P (symmetric).
    pub p: [[f64; 3]; 3],
    /// λ_f.
    pub forgetting: f64,
    /// tr P₀: forgetting is suspended above it.
    max_trace: f64,
}

impl NomotoRls {
    /// Starts from θ₀ with P₀ = diag(`p0`).
    pub fn new(theta: [f64; 3], p0: [f64; 3], forgetting: f64) -> Self {
        let mut p = [[0.0; 3]; 3];
        for i in 0..3 {
            p[i][i] = p0[i];
        }
        NomotoRls { theta, p, forgetting, max_trace: p0.iter().sum() }
    }

    /// θ₀ of the exact discretisation with step h (s) of T ṙ + r = K δ: a = e^{−h/T}, b = K(1 − a), c = 0.
    pub fn nomoto_theta(k: f64, t: f64, h: f64) -> [f64; 3] {
        let a = (-h / t).exp();
        [a, -k * (-h / t).exp_m1(), 0.0]
    }

    /// One update with regressor φ and the measured y.
    pub fn update(&mut self, phi: [f64; 3], y: f64) {
        let p = self.p;
        let pphi: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| p[i][j] * phi[j]).sum());
        let trace: f64 = (0..3).map(|i| p[i][i]).sum();
        let lambda = if trace > self.max_trace { 1.0 } else { self.forgetting };
        let denom = lambda + (0..3).map(|i| phi[i] * pphi[i]).sum::<f64>();
        let e = y - (0..3).map(|i| phi[i] * self.theta[i]).sum::<f64>();
        for (th, g) in self.theta.iter_mut().zip(pphi) {
            *th += g / denom * e;
        }
        // P − PφφᵀP/denom, kept symmetric
        for i in 0..3 {
            for j in i..3 {
                let v = (p[i][j] - pphi[i] * pphi[j] / denom) / lambda;
                self.p[i][j] = v;
                self.p[j][i] = v;
            }
        }
    }

    /// [K (1/s), T (s), δ₀ (rad/s)] of T ṙ + r = K δ + δ₀ at step h, if a > 0 and a ≠ 1.
    pub fn nomoto(&self, h: f64) -> Option<[f64; 3]> {
        let [a, b, c] = self.theta;
        (a > 0.0 && a != 1.0).then(|| [b / (1.0 - a), -h / a.ln(), c / (1.0 - a)])
    }
}

/// The adaptive LQ autopilot: every step, the RLS update with the previous step's regressor
/// (yaw rate and the rudder — the actual angle where the model has a servo state, else the
/// command held), then δ = sat(−K_p ψ̃ − K_d r − K_i z, δ_max) with (K_p, K_d) the §4.4 gains for
/// the current K, T and K_i = ω_c K_p/10 (ω_c = √(K K_p/T)). The integral z = ∫ψ̃ dt holds the
/// rudder a ship needs to run straight; it integrates in course keeping only — while |ψ̃| is
/// inside `integral_band` — with back-calculation at the rudder limit (§2.3 options 1 and 2), so
/// a course change does not wind it up. The fit's bias δ₀ absorbs that rudder in the
/// identification (so K and T are not biased by it) but is not fed forward: on a nonlinear ship
/// the linear fit's bias carries the memory of the last turn, and compensating it leaves the
/// Mariner ±0.1° off after each course change (measured), where the integral alone gets within
/// 0.007°. Estimates outside the trust region
/// (K/T ≤ 0, or K or T beyond a factor `trust` of the initial design) leave the last accepted
/// ones in force.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdaptiveLq {
    /// Heading set-point ψ_d (rad).
    pub psi_d: f64,
    /// Rudder weight λ and yaw-rate weight q₂₂ of the LQ cost.
    pub weights: [f64; 2],
    /// The estimator.
    pub rls: NomotoRls,
    /// Rudder limit (rad).
    pub delta_max: f64,
    /// Rudder command input index.
    pub channel: usize,
    /// State index of the actual rudder angle, if the model has one.
    pub rudder_state: Option<usize>,
    /// The design K₀, T₀ and the trust factor.
    pub design: [f64; 2],
    /// Estimates farther than this factor from the design are not used (> 1).
    pub trust: f64,
    /// The band of |ψ̃| (rad) inside which the integral acts (0: the bias compensation alone).
    pub integral_band: f64,
    accepted: [f64; 3],
    gains: [f64; 3],
    z: f64,
    last: Option<[f64; 2]>,
    error: f64,
}

impl AdaptiveLq {
    /// An autopilot to `psi_d` starting from the design K₀, T₀ (stepped at `h`).
    pub fn new(
        psi_d: f64,
        weights: [f64; 2],
        rls: NomotoRls,
        design: [f64; 2],
        delta_max: f64,
        channel: usize,
    ) -> Self {
        let gains = Self::design_gains(design[0], design[1], weights);
        AdaptiveLq {
            psi_d,
            weights,
            rls,
            delta_max,
            channel,
            rudder_state: None,
            design,
            trust: 10.0,
            integral_band: 2.0 * std::f64::consts::PI / 180.0,
            accepted: [design[0], design[1], 0.0],
            gains,
            z: 0.0,
            last: None,
            error: 0.0,
        }
    }

    /// The accepted [K (1/s), T (s), δ₀ (rad/s)] in use.
    pub fn estimates(&self) -> [f64; 3] {
        self.accepted
    }

    /// (K_p, K_d, K_i) in use.
    pub fn gains(&self) -> [f64; 3] {
        self.gains
    }

    /// (K_p, K_d) of §4.4 and K_i = ω_c K_p/10, ω_c = √(K K_p/T).
    pub fn design_gains(k: f64, t: f64, weights: [f64; 2]) -> [f64; 3] {
        let (kp, kd) = nomoto_lq_gains(k, t, weights[0], weights[1]);
        [kp, kd, (k * kp / t).sqrt() / 10.0 * kp]
    }

    fn trusted(&self, [k, t, d0]: [f64; 3]) -> bool {
        let within = |v: f64, v0: f64| v / v0 > 1.0 / self.trust && v / v0 < self.trust;
        k.is_finite() && t.is_finite() && d0.is_finite() && within(k, self.design[0]) && within(t, self.design[1])
    }
}

impl Controller for AdaptiveLq {
    vesselsim_core::saved_as!(AdaptiveLq);

    fn name(&self) -> &'static str {
        "adaptive_lq"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let (psi, r) = (obs.eta[5], obs.nu[5]);
        if let Some([r0, d0]) = self.last {
            self.rls.update([r0, d0, 1.0], r);
            if let Some(fit) = self.rls.nomoto(dt).filter(|f| self.trusted(*f)) {
                self.accepted = fit;
                let g = Self::design_gains(fit[0], fit[1], self.weights);
                if g.iter().all(|v| v.is_finite()) {
                    self.gains = g;
                }
            }
        }
        let e = ssa(psi - self.psi_d);
        let [kp, kd, ki] = self.gains;
        let unsat = -kp * e - kd * r - ki * self.z;
        let delta = sat(unsat, self.delta_max);
        if e.abs() < self.integral_band {
            self.z += dt * e;
            if delta != unsat && ki > 0.0 {
                self.z -= dt / ki * (delta - unsat);
            }
        }
        let rudder = self.rudder_state.and_then(|i| obs.state.get(i).copied()).unwrap_or(delta);
        self.last = Some([r, rudder]);
        self.error = e;
        if let Some(o) = u.get_mut(self.channel) {
            *o = delta;
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("adaptive_lq.psi_d".into(), self.psi_d));
        out.push(("adaptive_lq.error".into(), self.error));
        out.push(("adaptive_lq.k".into(), self.accepted[0]));
        out.push(("adaptive_lq.t".into(), self.accepted[1]));
        out.push(("adaptive_lq.delta0".into(), self.accepted[2]));
        out.push(("adaptive_lq.kp".into(), self.gains[0]));
        out.push(("adaptive_lq.kd".into(), self.gains[1]));
        out.push(("adaptive_lq.integral".into(), self.z));
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference { heading: Some(self.psi_d), ..Default::default() }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
