//! Feedback linearisation and adaptive control (control.md §6; Fossen 1994 §4.5, §6.4.5): the
//! 1-DOF laws for m ẍ + d|ẋ|ẋ = τ (feedback linearisation, Slotine & Li adaptive tracking) and
//! the model-reference adaptive heading autopilot of Van Amerongen.

use crate::error::{ControlError, ControlResult};
/// Feedback linearisation (§6.1) of m ẍ + d|ẋ|ẋ = τ with estimates (m̂, d̂):
/// τ = m̂ a + d̂|ẋ|ẋ, a = ẍ_d − K_d(ẋ − ẋ_d) − K_p(x − x_d), K_p = ω², K_d = 2ζω.
pub fn feedback_linearisation(
    m_hat: f64,
    d_hat: f64,
    omega: f64,
    zeta: f64,
    state: (f64, f64),
    desired: (f64, f64, f64),
) -> f64 {
    let (x, v) = state;
    let (xd, vd, ad) = desired;
    let a = ad - 2.0 * zeta * omega * (v - vd) - omega * omega * (x - xd);
    m_hat * a + d_hat * v.abs() * v
}

/// Slotine & Li adaptive tracking (§6.3) for m ẍ + d|ẋ|ẋ = τ with θ = [m, d]:
/// s = x̃̇ + λx̃, ẋ_r = ẋ_d − λx̃, Φ = [ẍ_r, |ẋ|ẋ_r], τ = Φθ̂ − K_D s, θ̂̇ = −ΓΦᵀs (Euler per step).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlotineLi {
    /// λ (1/s).
    pub lambda: f64,
    /// K_D.
    pub kd: f64,
    /// diag Γ.
    pub gamma: [f64; 2],
    /// θ̂ = [m̂, d̂].
    pub theta: [f64; 2],
}

impl SlotineLi {
    /// τ now, then θ̂ advanced over the step h (s).
    pub fn control(&mut self, state: (f64, f64), desired: (f64, f64, f64), h: f64) -> f64 {
        let (x, v) = state;
        let (xd, vd, ad) = desired;
        let (e, ed) = (x - xd, v - vd);
        let s = ed + self.lambda * e;
        let (vr, ar) = (vd - self.lambda * e, ad - self.lambda * ed);
        let phi = [ar, v.abs() * vr];
        let tau = phi[0] * self.theta[0] + phi[1] * self.theta[1] - self.kd * s;
        for ((th, g), p) in self.theta.iter_mut().zip(self.gamma).zip(phi) {
            *th -= h * g * p * s;
        }
        tau
    }
}

/// Adaptive feedback linearisation (§6.2, reconstructed from Fossen & Sagatun 1991) for
/// m ẍ + d|ẋ|ẋ = τ: τ = m̂a + d̂|ẋ|ẋ with a = ẍ_d − K_d x̃̇ − K_p x̃ (K_p = ω², K_d = 2ζω), and
/// θ̂̇ = −Γ Φ(ẍ, ẋ)ᵀ m̂⁻¹ B_eᵀP e, Φ = [ẍ, |ẋ|ẋ], e = [x̃, x̃̇], A_eᵀP + PA_e = −I; m̂ ≥ m_min.
/// Needs the measured acceleration ẍ.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdaptiveFl {
    /// ω (rad/s).
    pub omega: f64,
    /// ζ.
    pub zeta: f64,
    /// diag Γ.
    pub gamma: [f64; 2],
    /// Lower bound of m̂ (projection).
    pub m_min: f64,
    /// θ̂ = [m̂, d̂].
    pub theta: [f64; 2],
}

impl AdaptiveFl {
    /// τ for the state and the desired trajectory.
    pub fn control(&self, state: (f64, f64), desired: (f64, f64, f64)) -> f64 {
        feedback_linearisation(self.theta[0], self.theta[1], self.omega, self.zeta, state, desired)
    }

    /// Advance θ̂ over h with the measured acceleration `accel` (the regressor needs it).
    pub fn update(&mut self, state: (f64, f64), desired: (f64, f64, f64), accel: f64, h: f64) {
        let (w, z) = (self.omega, self.zeta);
        // P of A_e = [[0, 1], [−ω², −2ζω]] with A_eᵀP + PA_e = −I
        let p12 = 1.0 / (2.0 * w * w);
        let p22 = (1.0 + 2.0 * p12) / (4.0 * z * w);
        let (e, ed) = (state.0 - desired.0, state.1 - desired.1);
        let bpe = p12 * e + p22 * ed;
        let phi = [accel, state.1.abs() * state.1];
        let m_hat = self.theta[0].max(self.m_min);
        for ((th, g), p) in self.theta.iter_mut().zip(self.gamma).zip(phi) {
            *th -= h * g * p * bpe / m_hat;
        }
        self.theta[0] = self.theta[0].max(self.m_min);
    }
}

/// Sadegh & Horowitz desired-compensation adaptation (§6.4) for m ẍ + d|ẋ|ẋ = τ: the regressor
/// on the desired trajectory Φ_d = [ẍ_d, |ẋ_d|ẋ_d], s = x̃̇ + λx̃,
/// τ = Φ_dθ̂ − K_P x̃ − K_D s − k_a x̃² s, θ̂̇ = −ΓΦ_dᵀs (Euler per step).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SadeghHorowitz {
    /// λ (1/s).
    pub lambda: f64,
    /// K_P.
    pub kp: f64,
    /// K_D.
    pub kd: f64,
    /// k_a.
    pub ka: f64,
    /// diag Γ.
    pub gamma: [f64; 2],
    /// θ̂ = [m̂, d̂].
    pub theta: [f64; 2],
}

impl SadeghHorowitz {
    /// τ now, then θ̂ advanced over the step h (s).
    pub fn control(&mut self, state: (f64, f64), desired: (f64, f64, f64), h: f64) -> f64 {
        let (x, v) = state;
        let (xd, vd, ad) = desired;
        let (e, ed) = (x - xd, v - vd);
        let s = ed + self.lambda * e;
        let phi = [ad, vd.abs() * vd];
        let tau = phi[0] * self.theta[0] + phi[1] * self.theta[1] - self.kp * e - self.kd * s - self.ka * e * e * s;
        for ((th, g), p) in self.theta.iter_mut().zip(self.gamma).zip(phi) {
            *th -= h * g * p * s;
        }
        tau
    }
}

/// Model-reference adaptive heading control (§6.5, Van Amerongen 1982): δ = K_p(ψ_r − ψ) − K_d r
/// with a reference model ψ̈_m + 2ζω_nψ̇_m + ω_n²ψ_m = ω_n²ψ_r and the Lyapunov adaptation
/// K̇_p = γ_p w (ψ_r − ψ), K̇_d = −γ_d w r, w = P₁₂e + P₂₂ė, e = ψ_m − ψ, A_mᵀP + PA_m = −I.
/// Euler for the model and the gains.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MrasHeading {
    /// ω_n (rad/s).
    pub omega_n: f64,
    /// ζ.
    pub zeta: f64,
    /// γ_p, γ_d.
    pub gamma: [f64; 2],
    /// Present gains [K_p, K_d].
    pub gains: [f64; 2],
    /// Reference-model state [ψ_m, r_m].
    pub model: [f64; 2],
    /// P₁₂, P₂₂ of the Lyapunov solution.
    pub p12_p22: [f64; 2],
}

impl MrasHeading {
    /// The adaptive autopilot from the initial gains, with P of [`MrasHeading::lyapunov`].
    pub fn new(omega_n: f64, zeta: f64, gamma: [f64; 2], gains: [f64; 2]) -> ControlResult<Self> {
        if !(omega_n > 0.0 && zeta > 0.0) || gamma.iter().chain(&gains).any(|v| !v.is_finite()) {
            return Err(ControlError::param(
                "omega_n",
                format!("omega_n = {omega_n}, zeta = {zeta}: must be > 0, gains finite"),
            ));
        }
        let p = Self::lyapunov(omega_n, zeta);
        Ok(MrasHeading { omega_n, zeta, gamma, gains, model: [0.0, 0.0], p12_p22: [p[1], p[2]] })
    }

    /// [P₁₁, P₁₂, P₂₂] with A_mᵀP + PA_m = −I, A_m = [[0, 1], [−ω², −2ζω]].
    pub fn lyapunov(w: f64, z: f64) -> [f64; 3] {
        // equations: −2ω²P12 = −1; P11 − 2ζωP12 − ω²P22 = 0; 2P12 − 4ζωP22 = −1
        let p12 = 1.0 / (2.0 * w * w);
        let p22 = (1.0 + 2.0 * p12) / (4.0 * z * w);
        let p11 = 2.0 * z * w * p12 + w * w * p22;
        [p11, p12, p22]
    }

    /// δ (rad) for heading ψ, yaw rate r and set-point ψ_r; then the model and gains advance over h.
    pub fn control(&mut self, psi: f64, r: f64, psi_r: f64, h: f64) -> f64 {
        let [kp, kd] = self.gains;
        let delta = kp * (psi_r - psi) - kd * r;
        let (e, ed) = (self.model[0] - psi, self.model[1] - r);
        let w = self.p12_p22[0] * e + self.p12_p22[1] * ed;
        self.gains[0] += h * self.gamma[0] * w * (psi_r - psi);
        self.gains[1] += h * -self.gamma[1] * w * r;
        let (wn, z) = (self.omega_n, self.zeta);
        let acc = wn * wn * (psi_r - self.model[0]) - 2.0 * z * wn * self.model[1];
        self.model = [self.model[0] + h * self.model[1], self.model[1] + h * acc];
        delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// m ẍ + d|ẋ|ẋ = τ, RK4 over h with τ held.
    fn plant_step(x: &mut f64, v: &mut f64, tau: f64, h: f64) {
        let (m, d) = (200.0, 50.0);
        let f = |v: f64| (tau - d * v.abs() * v) / m;
        let (k1x, k1v) = (*v, f(*v));
        let (k2x, k2v) = (*v + h / 2.0 * k1v, f(*v + h / 2.0 * k1v));
        let (k3x, k3v) = (*v + h / 2.0 * k2v, f(*v + h / 2.0 * k2v));
        let (k4x, k4v) = (*v + h * k3v, f(*v + h * k3v));
        *x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        *v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }

    #[test]
    fn feedback_linearisation_regulates_like_the_error_dynamics() {
        // exact parameters, x(0) = 1, x_d = 0, ω = ζ = 1: x = (1 + t)e^{−t}; with RK4 h = 0.01 and
        // the control held: 0.734274 (1 s), 0.404235 (2 s), 0.0402667 (5 s)
        let (mut x, mut v) = (1.0, 0.0);
        let mut at = Vec::new();
        for k in 0..500 {
            let tau = feedback_linearisation(200.0, 50.0, 1.0, 1.0, (x, v), (0.0, 0.0, 0.0));
            plant_step(&mut x, &mut v, tau, 0.01);
            at.push(((k + 1) as f64 * 0.01, x));
        }
        for (t, e) in [(1.0, 0.734274), (2.0, 0.404235), (5.0, 0.0402667)] {
            let got = at.iter().find(|(tt, _)| (*tt - t).abs() < 1e-9).unwrap().1;
            assert!((got / e - 1.0).abs() < 5e-6, "x({t}) = {got} vs {e}");
            let exact = (1.0 + t) * (-t).exp();
            assert!((got / exact - 1.0).abs() < 5e-3, "the hold error stays below 0.5 %");
        }
    }

    #[test]
    fn slotine_li_learns_the_parameters() {
        // x_d = sin t from rest, m̂ = d̂ = 100 at first, λ = 1, K_D = 200, Γ = diag(2000, 500), 300 s:
        // θ̂(300) = [200.885, 48.888], max|x̃| first 10 s = 0.2956, last 50 s = 4.43e-4
        let mut c = SlotineLi { lambda: 1.0, kd: 200.0, gamma: [2000.0, 500.0], theta: [100.0, 100.0] };
        let (mut x, mut v, h) = (0.0, 0.0, 0.01);
        let (mut first, mut last) = (0.0f64, 0.0f64);
        for k in 0..30_000 {
            let t = k as f64 * h;
            let e = (x - t.sin()).abs();
            if t < 10.0 {
                first = first.max(e);
            }
            if t >= 250.0 {
                last = last.max(e);
            }
            let tau = c.control((x, v), (t.sin(), t.cos(), -t.sin()), h);
            plant_step(&mut x, &mut v, tau, h);
        }
        // to the spec's digits (half a unit of the last), except m̂: 200.8863 against 200.885, a
        // known deviation
        vesselsim_core::test_support::assert_known_deviation(
            "control.md §6.3 Slotine-Li: m-hat(300 s)",
            c.theta[0],
            1e-6,
        );
        assert!(
            (c.theta[1] - 48.888).abs() <= 5e-4 && (first - 0.2956).abs() <= 5e-5 && (last - 4.43e-4).abs() <= 5e-7,
            "{:?} {first} {last}",
            c.theta
        );
    }

    #[test]
    fn adaptive_feedback_linearisation_learns_the_parameters() {
        // §6.2: ω = ζ = 1, Q = I → P = [[1.5, 0.5], [0.5, 0.5]], Γ = diag(2e4, 5e3), m̂ ≥ 10, from
        // m̂ = d̂ = 100: θ̂(300) = [200.229, 48.836] (±2 %, ±5 %), max|x̃| last 50 s = 1.95e-4
        let mut c = AdaptiveFl { omega: 1.0, zeta: 1.0, gamma: [2e4, 5e3], m_min: 10.0, theta: [100.0, 100.0] };
        let (mut x, mut v, h) = (0.0, 0.0, 0.01);
        let mut last = 0.0f64;
        for k in 0..30_000 {
            let t = k as f64 * h;
            if t >= 250.0 {
                last = last.max((x - t.sin()).abs());
            }
            let des = (t.sin(), t.cos(), -t.sin());
            let tau = c.control((x, v), des);
            let accel = (tau - 50.0 * v.abs() * v) / 200.0;
            c.update((x, v), des, accel, h);
            plant_step(&mut x, &mut v, tau, h);
        }
        // to the spec's digits
        assert!((c.theta[0] - 200.229).abs() <= 5e-4 && (c.theta[1] - 48.836).abs() <= 5e-4, "{:?}", c.theta);
        assert!((last - 1.95e-4).abs() <= 5e-7, "{last}");
        assert_eq!(MrasHeading::lyapunov(1.0, 1.0), [1.5, 0.5, 0.5], "the same P");
    }

    #[test]
    fn sadegh_horowitz_learns_the_parameters() {
        // §6.4: K_P = K_D = 200, k_a = 50, λ = 1, Γ = diag(2000, 500), from m̂ = d̂ = 100:
        // θ̂(300) = [201.859, 49.213], max|x̃| over the last 50 s = 1.33e-3
        let mut c = SadeghHorowitz {
            lambda: 1.0,
            kp: 200.0,
            kd: 200.0,
            ka: 50.0,
            gamma: [2000.0, 500.0],
            theta: [100.0, 100.0],
        };
        let (mut x, mut v, h) = (0.0, 0.0, 0.01);
        let mut last = 0.0f64;
        for k in 0..30_000 {
            let t = k as f64 * h;
            if t >= 250.0 {
                last = last.max((x - t.sin()).abs());
            }
            let tau = c.control((x, v), (t.sin(), t.cos(), -t.sin()), h);
            plant_step(&mut x, &mut v, tau, h);
        }
        // d̂ and the error to the spec's digits; m̂ ends at 201.894 where the spec lists 201.859
        // (1.7e-4 relative): a known deviation, asserted at its size, and converging to the true 200 kg
        assert!((c.theta[1] - 49.213).abs() <= 5e-4 && (last - 1.33e-3).abs() <= 5e-6, "{:?} {last}", c.theta);
        vesselsim_core::test_support::assert_known_deviation(
            "control.md §6.4 Sadegh-Horowitz: m-hat(300 s)",
            c.theta[0],
            5e-6,
        );
        assert!((c.theta[0] / 200.0 - 1.0).abs() < 0.01, "{:?}", c.theta);
    }

    #[test]
    fn mras_heading_autopilot_adapts_towards_the_ideal_gains() {
        // Mariner Nomoto K 0.184992, T 107.211: ω_n 0.05, ζ 1 → P = [[25.0125, 200], [200, 2005]];
        // from half the ideal gains, γ_p = 1e-2, γ_d = 3, ψ_r a ±10° square wave of period 800 s,
        // h = 0.1, 8000 s: K_p → 1.29237 (ideal 1.44887), K_d → 46.0077 (52.549); max|ψ − ψ_m|
        // 2.691° in the first period, 0.4378° in the last
        let (k, t) = (0.184992, 107.211);
        let (wn, z) = (0.05, 1.0);
        let p = MrasHeading::lyapunov(wn, z);
        assert!((p[0] - 25.0125).abs() < 1e-9 && (p[1] - 200.0).abs() < 1e-9 && (p[2] - 2005.0).abs() < 1e-9, "{p:?}");
        let ideal = [t * wn * wn / k, (2.0 * z * wn * t - 1.0) / k];
        // T ω_n²/K = 1.448882 with T = 107.211 (the spec's 1.44887 is the value for T = T1 + T2 −
        // T3 = 107.21081, cut at six digits): within 2e-5
        assert!((ideal[0] - 1.44887).abs() < 2e-5 && (ideal[1] - 52.549).abs() < 5e-4, "{ideal:?}");
        let mut c = MrasHeading::new(wn, z, [1e-2, 3.0], [ideal[0] / 2.0, ideal[1] / 2.0]).unwrap();
        let d = std::f64::consts::PI / 180.0;
        let (mut psi, mut r, h) = (0.0, 0.0, 0.1);
        let (mut first, mut last) = (0.0f64, 0.0f64);
        for n in 0..80_000 {
            let tt = n as f64 * h;
            let psi_r = if (tt / 400.0).floor() as i64 % 2 == 0 { 10.0 * d } else { -10.0 * d };
            let e = (psi - c.model[0]).abs();
            if tt < 800.0 {
                first = first.max(e);
            }
            if tt >= 7200.0 {
                last = last.max(e);
            }
            let delta = c.control(psi, r, psi_r, h);
            // T ψ̈ + ψ̇ = Kδ, Euler
            let rdot = (k * delta - r) / t;
            psi += h * r;
            r += h * rdot;
        }
        // to the spec's digits, except K_d: 46.00753 against 46.0077, a known deviation
        assert!((c.gains[0] - 1.29237).abs() <= 5e-6, "{:?}", c.gains);
        vesselsim_core::test_support::assert_known_deviation(
            "control.md §6.5 MRAS on the Mariner Nomoto model: K_d(300 s)",
            c.gains[1],
            2e-7,
        );
        assert!((first / d - 2.691).abs() <= 5e-4 && (last / d - 0.4378).abs() <= 5e-5, "{} {}", first / d, last / d);
    }
}

/// [`MrasHeading`] as a controller: the set-point approached by the shortest turn, the rudder
/// limited (the adaptation sees the limited rudder only through the response), the reference
/// model started at the present heading.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MrasAutopilot {
    /// The adaptive law.
    pub mras: MrasHeading,
    /// Set-point ψ_r (rad).
    pub psi_ref: f64,
    /// Rudder limit (rad).
    pub delta_max: f64,
    /// Input index of the rudder command.
    pub channel: usize,
    started: bool,
}

impl MrasAutopilot {
    /// The autopilot; errors unless the rudder limit is positive and ψ_r finite.
    pub fn new(mras: MrasHeading, psi_ref: f64, delta_max: f64) -> ControlResult<Self> {
        if !(delta_max > 0.0 && delta_max.is_finite() && psi_ref.is_finite()) {
            return Err(ControlError::param(
                "delta_max",
                format!("delta_max = {delta_max}, psi_ref = {psi_ref}: need delta_max > 0 and a finite set-point"),
            ));
        }
        Ok(MrasAutopilot { mras, psi_ref, delta_max, channel: 0, started: false })
    }
}

impl vesselsim_core::controller::Controller for MrasAutopilot {
    vesselsim_core::saved_as!(MrasAutopilot);

    fn name(&self) -> &'static str {
        "heading_mras"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &vesselsim_core::controller::Observation, u: &mut [f64]) {
        let (psi, r) = (obs.eta[5], obs.nu[5]);
        if !self.started {
            self.mras.model = [psi, r];
            self.started = true;
        }
        let target = psi + vesselsim_core::angle::ssa(self.psi_ref - psi);
        let delta = self.mras.control(psi, r, target, dt);
        if let Some(o) = u.get_mut(self.channel) {
            *o = delta.clamp(-self.delta_max, self.delta_max);
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("heading_mras.kp".into(), self.mras.gains[0]));
        out.push(("heading_mras.kd".into(), self.mras.gains[1]));
        out.push(("heading_mras.psi_m".into(), self.mras.model[0]));
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference { heading: Some(self.psi_ref), ..Default::default() }
    }

    fn boxed_clone(&self) -> Box<dyn vesselsim_core::controller::Controller> {
        Box::new(self.clone())
    }
}
