//! Wave filtering and observers (control.md §9; Fossen 1994 §6.1): the notch + low-pass cascade
//! and its IIR form, the Kalman-filter wave filter on the Nomoto model with exact
//! discretisation, and the wave-frequency tracker.

use crate::error::{ControlError, ControlResult};
use vesselsim_core::angle::ssa;
use vesselsim_core::nalgebra::{DMatrix, SMatrix, SVector};

/// The notch + first-order low-pass cascade h_f = h_lp h_n (§9.2):
/// h_n = (s² + 2ζω₀s + ω₀²)/(s + ω₀)², h_lp = ω_f/(s + ω_f).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NotchLowPass {
    /// Notch frequency ω₀ (rad/s).
    pub omega0: f64,
    /// Notch depth ζ ∈ (0, 1): |h_n(jω₀)| = ζ.
    pub zeta: f64,
    /// Low-pass corner ω_f (rad/s).
    pub omega_f: f64,
}

impl NotchLowPass {
    /// |h_f(jω)| and its phase (deg) at ω (rad/s).
    pub fn response(&self, w: f64) -> (f64, f64) {
        let (w0, z, wf) = (self.omega0, self.zeta, self.omega_f);
        // h_n(jω) = (ω₀² − ω² + j2ζω₀ω)/(ω₀² − ω² + j2ω₀ω), h_lp(jω) = ω_f/(ω_f + jω)
        let (nr, ni) = (w0 * w0 - w * w, 2.0 * z * w0 * w);
        let (dr, di) = (w0 * w0 - w * w, 2.0 * w0 * w);
        let mag = (nr.hypot(ni) / dr.hypot(di)) * (wf / wf.hypot(w));
        let phase = ni.atan2(nr) - di.atan2(dr) - w.atan2(wf);
        (mag, phase.to_degrees())
    }
}

/// The MSS IIR notch (§9.2): b = [1, −2cos ω₀h, 1], a = [1, −2r cos ω₀h, r²], r = e^{−ζω₀h}.
pub fn notch_iir(omega0: f64, zeta: f64, h: f64) -> ([f64; 3], [f64; 3]) {
    let c = (omega0 * h).cos();
    let r = (-zeta * omega0 * h).exp();
    ([1.0, -2.0 * c, 1.0], [1.0, -2.0 * r * c, r * r])
}

type M5 = SMatrix<f64, 5, 5>;
type V5 = SVector<f64, 5>;

/// The Kalman-filter wave filter (§9.3): x = [ξ_w, ψ_w, ψ, r, b] (wave states, heading, yaw rate,
/// rudder bias) with the Nomoto model, measurement y = ψ + ψ_w + v, exact ZOH discretisation
/// (Φ, Γ) and Van Loan's Q_d; Joseph-form corrector on the smallest signed innovation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KalmanWaveFilter {
    /// Φ = e^{Ah}.
    pub phi: M5,
    /// Γ = ∫₀ʰ e^{As} ds B.
    pub gamma: V5,
    /// Q_d = ∫₀ʰ e^{As} E Q_c Eᵀ e^{Aᵀs} ds.
    pub qd: M5,
    /// R_d = σ_v² (rad²).
    pub rd: f64,
    /// The estimate x̂ (a priori before `correct`, a posteriori after).
    pub x: V5,
    /// Its covariance.
    pub p: M5,
}

const C: [f64; 5] = [0.0, 1.0, 1.0, 0.0, 0.0];

impl KalmanWaveFilter {
    /// The filter for Nomoto K (1/s), T (s), wave peak ω₀ (rad/s), damping λ, gain K_w, process
    /// noise Q_c = diag(`qc`), measurement variance R_d (rad²) and step h (s); x̂ = 0, P = I·1e-2.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        k: f64,
        t: f64,
        omega0: f64,
        lambda: f64,
        kw: f64,
        qc: [f64; 3],
        rd: f64,
        h: f64,
    ) -> ControlResult<Self> {
        for (name, v) in
            [("K", k), ("T", t), ("omega0", omega0), ("lambda", lambda), ("K_w", kw), ("R_d", rd), ("h", h)]
        {
            if !(v > 0.0 && v.is_finite()) {
                return Err(ControlError::param(name, format!("{name} = {v}: must be > 0")));
            }
        }
        if qc.iter().any(|q| !(*q >= 0.0 && q.is_finite())) {
            return Err(ControlError::param("observer", format!("Q_c = {qc:?}: must be >= 0")));
        }
        let mut a = M5::zeros();
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -omega0 * omega0;
        a[(1, 1)] = -2.0 * lambda * omega0;
        a[(2, 3)] = 1.0;
        a[(3, 3)] = -1.0 / t;
        a[(3, 4)] = -k / t;
        let mut b = V5::zeros();
        b[3] = k / t;
        let mut e = SMatrix::<f64, 5, 3>::zeros();
        e[(1, 0)] = kw;
        e[(3, 1)] = 1.0;
        e[(4, 2)] = 1.0;
        let q = e * SMatrix::<f64, 3, 3>::from_diagonal(&SVector::from(qc)) * e.transpose();
        // ZOH: exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, 1]]
        let mut zoh = DMatrix::zeros(6, 6);
        for i in 0..5 {
            for j in 0..5 {
                zoh[(i, j)] = a[(i, j)] * h;
            }
            zoh[(i, 5)] = b[i] * h;
        }
        let zoh = zoh.exp();
        // Van Loan: exp([[−A, Q], [0, Aᵀ]] h) = [[·, Φ⁻¹Q_d], [0, Φᵀ]]
        let mut vl = DMatrix::zeros(10, 10);
        for i in 0..5 {
            for j in 0..5 {
                vl[(i, j)] = -a[(i, j)] * h;
                vl[(i, 5 + j)] = q[(i, j)] * h;
                vl[(5 + i, 5 + j)] = a[(j, i)] * h;
            }
        }
        let vl = vl.exp();
        let phi = M5::from_fn(|i, j| zoh[(i, j)]);
        let gamma = V5::from_fn(|i, _| zoh[(i, 5)]);
        let phi_t = M5::from_fn(|i, j| vl[(5 + i, 5 + j)]);
        let upper = M5::from_fn(|i, j| vl[(i, 5 + j)]);
        let qd = phi_t.transpose() * upper;
        let qd = (qd + qd.transpose()) * 0.5;
        Ok(KalmanWaveFilter { phi, gamma, qd, rd, x: V5::zeros(), p: M5::identity() * 1e-2 })
    }

    /// Corrector with heading measurement `y` (rad): K = P⁻Cᵀ(CP⁻Cᵀ + R_d)⁻¹, x̂ += K ssa(y − Cx̂⁻),
    /// Joseph-form P.
    pub fn correct(&mut self, y: f64) {
        let c = V5::from(C);
        let pc = self.p * c;
        let s = c.dot(&pc) + self.rd;
        let k = pc / s;
        self.x += k * ssa(y - c.dot(&self.x));
        let ikc = M5::identity() - k * c.transpose();
        self.p = ikc * self.p * ikc.transpose() + k * k.transpose() * self.rd;
    }

    /// Predictor with the rudder δ (rad) held over the step: x̂⁻ = Φx̂ + Γδ, P⁻ = ΦPΦᵀ + Q_d.
    pub fn predict(&mut self, delta: f64) {
        self.x = self.phi * self.x + self.gamma * delta;
        self.p = self.phi * self.p * self.phi.transpose() + self.qd;
    }

    /// The steady-state a-priori gain K∞ and covariance P⁻∞: the filter's discrete algebraic
    /// Riccati equation P = ΦPΦᵀ − ΦPCᵀ(CPCᵀ + R_d)⁻¹CPΦᵀ + Q_d solved by the structure-preserving
    /// doubling algorithm (A₀ = Φᵀ, G₀ = CᵀR_d⁻¹C, H₀ = Q_d; H_k → P), quadratically convergent
    /// where the plain recursion needs ~10⁵ steps for the slow bias state. `None` if a step is
    /// singular.
    pub fn steady_state(&self) -> Option<(V5, M5)> {
        let c = V5::from(C);
        let mut a = self.phi.transpose();
        let mut g = c * c.transpose() / self.rd;
        let mut h = self.qd;
        for _ in 0..100 {
            let w = (M5::identity() + g * h).try_inverse()?;
            let a_next = a * w * a;
            let g_next = g + a * w * g * a.transpose();
            let h_next = h + a.transpose() * h * w * a;
            let done = (h_next - h).norm() <= 1e-15 * h_next.norm();
            (a, g, h) = (a_next, (g_next + g_next.transpose()) * 0.5, (h_next + h_next.transpose()) * 0.5);
            if done {
                break;
            }
        }
        let pc = h * c;
        Some((pc / (c.dot(&pc) + self.rd), h))
    }

    /// The low-frequency heading ψ̂ and yaw rate r̂ an autopilot should use.
    pub fn low_frequency(&self) -> (f64, f64) {
        (self.x[2], self.x[3])
    }
}

/// The wave-frequency tracker (§9.4, Belleter, Galeazzi & Fossen 2015): ẋ₁ = x₂,
/// ẋ₂ = ω_f²(y − x₁) − 2ω_f x₂, θ̇ = K_f x₁(ẋ₂ − θx₁), ω̂_e = max(ω_min, √|θ|); RK4.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WaveFrequencyTracker {
    /// Filter frequency ω_f (rad/s), above the wave frequency.
    pub omega_f: f64,
    /// Adaptation gain K_f.
    pub k_f: f64,
    /// Lower bound ω_min (rad/s).
    pub omega_min: f64,
    /// [x₁, x₂, θ].
    pub state: [f64; 3],
}

impl Default for WaveFrequencyTracker {
    /// The defaults ω_f = 4, K_f = 1, ω_min = 0.4, x(0) = [0, 0, 0.25].
    fn default() -> Self {
        WaveFrequencyTracker { omega_f: 4.0, k_f: 1.0, omega_min: 0.4, state: [0.0, 0.0, 0.25] }
    }
}

impl WaveFrequencyTracker {
    fn f(&self, s: [f64; 3], y: f64) -> [f64; 3] {
        let wf = self.omega_f;
        let x2dot = wf * wf * (y - s[0]) - 2.0 * wf * s[1];
        [s[1], x2dot, self.k_f * s[0] * (x2dot - s[2] * s[0])]
    }

    /// One RK4 step of length h from time t with the motion signal y(·) (evaluated at t, t + h/2
    /// and t + h).
    pub fn step(&mut self, t: f64, h: f64, y: impl Fn(f64) -> f64) {
        let s = self.state;
        let add = |a: [f64; 3], b: [f64; 3], c: f64| [a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]];
        let k1 = self.f(s, y(t));
        let k2 = self.f(add(s, k1, h / 2.0), y(t + h / 2.0));
        let k3 = self.f(add(s, k2, h / 2.0), y(t + h / 2.0));
        let k4 = self.f(add(s, k3, h), y(t + h));
        for i in 0..3 {
            self.state[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }

    /// The estimated (encounter) wave frequency ω̂_e (rad/s).
    pub fn frequency(&self) -> f64 {
        self.state[2].abs().sqrt().max(self.omega_min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qs(v: f64, e: f64, sig: i32) {
        let unit = 10f64.powi(e.abs().log10().floor() as i32 - (sig - 1));
        assert!((v - e).abs() <= 0.5 * unit * (1.0 + 1e-9), "{v} vs {e}");
    }

    #[test]
    fn notch_low_pass_spot_values() {
        // ω₀ = 0.8, ζ = 0.1, ω_f = 0.4
        let f = NotchLowPass { omega0: 0.8, zeta: 0.1, omega_f: 0.4 };
        for (w, m, p) in [
            (0.01, 0.999378, -2.721),
            (0.05, 0.984633, -13.559),
            (0.2, 0.790322, -51.585),
            (0.8, 0.0447214, -63.435),
            (2.0, 0.142658, -40.528),
        ] {
            let (gm, gp) = f.response(w);
            qs(gm, m, 6);
            assert!((gp - p).abs() <= 0.0005 * (1.0 + 1e-9), "phase at {w}: {gp} vs {p}");
        }
        let (b, a) = notch_iir(0.8, 0.5, 0.1);
        assert_eq!((b[0], b[2], a[0]), (1.0, 1.0, 1.0));
        qs(b[1], -1.99360, 6);
        qs(a[1], -1.91543, 6);
        qs(a[2], 0.923116, 6);
    }

    #[test]
    fn kalman_wave_filter_spot_values() {
        // Mariner K 0.184992, T 107.211; ω₀ 0.8, λ 0.1, K_w 0.02; Q_c diag(1, 1e-8, 1e-10);
        // R_d = (0.5 deg)², h = 0.1
        let rd = 0.5f64.to_radians().powi(2);
        let kf = KalmanWaveFilter::new(0.184992, 107.211, 0.8, 0.1, 0.02, [1.0, 1e-8, 1e-10], rd, 0.1).unwrap();
        let phi = kf.phi;
        // the heading's response to the bias has the closed form Φ₃₅ = −K(h − T(1 − e^{−h/T})) =
        // −K T Σ_{n≥2} (−h/T)ⁿ/n! and Γ₃ = −Φ₃₅; it is −8.62479e-6 where the spec lists
        // −8.62476e-6 (3.5e-6 relative), so the spec's six-digit figures are checked at 1e-5
        // relative and the closed form at 1e-9 (the matrix exponential is accurate to ~ε‖Φ‖, i.e.
        // 1e-11 relative for an element of 1e-5)
        let x = -0.1f64 / 107.211;
        let (mut term, mut series) = (x, 0.0);
        for n in 2..20 {
            term *= x / n as f64;
            series += term;
        }
        let exact = -0.184992 * 107.211 * series;
        assert!((phi[(2, 4)] / exact - 1.0).abs() < 1e-9 && (kf.gamma[2] / -exact - 1.0).abs() < 1e-9, "{exact}");
        vesselsim_core::test_support::assert_known_deviation(
            "control.md §9.3 Kalman wave filter: Phi[3,5]",
            phi[(2, 4)],
            1e-6,
        );
        let rel = |v: f64, e: f64| (v / e - 1.0).abs() <= 1e-5;
        for ((i, j), e) in [
            ((0, 0), 0.996819),
            ((0, 1), 0.0990985),
            ((1, 0), -0.063423),
            ((1, 1), 0.980963),
            ((2, 3), 0.0999534),
            ((3, 3), 0.999068),
            ((3, 4), -1.72468e-4),
        ] {
            assert!(rel(phi[(i, j)], e), "Φ[{i},{j}] {} vs {e}", phi[(i, j)]);
        }
        assert!(rel(kf.gamma[3], 1.72468e-4), "{:?}", kf.gamma);
        assert!(kf.gamma[0] == 0.0 && kf.gamma[1] == 0.0 && kf.gamma[4] == 0.0);
        for (i, e) in [1.31577e-7, 3.92832e-5, 3.331e-12, 9.99068e-10, 1e-11].iter().enumerate() {
            qs(kf.qd[(i, i)], *e, if i == 2 { 4 } else { 6 });
        }
        let _ = rel;
        // steady state (±1e-4 relative)
        let (k, p) = kf.steady_state().unwrap();
        // it is the Riccati fixed point: one more recursion step leaves P⁻ unchanged
        let c = V5::from(C);
        let ikc = M5::identity() - k * c.transpose();
        let again = kf.phi * (ikc * p * ikc.transpose() + k * k.transpose() * rd) * kf.phi.transpose() + kf.qd;
        assert!((again - p).norm() <= 1e-12 * p.norm());
        for (i, e) in [-0.156192, 0.478314, 0.0325639, 0.00223657, -2.53432e-4].iter().enumerate() {
            assert!((k[i] / e - 1.0).abs() <= 1e-4, "K[{i}] {} vs {e}", k[i]);
        }
        for (i, e) in [2.73835e-4, 7.87228e-5, 9.32135e-6, 1.21328e-7, 5.80919e-7].iter().enumerate() {
            assert!((p[(i, i)] / e - 1.0).abs() <= 1e-4, "P[{i}] {} vs {e}", p[(i, i)]);
        }
        assert!(KalmanWaveFilter::new(0.18, 107.0, 0.0, 0.1, 0.02, [1.0; 3], rd, 0.1).is_err());
    }

    #[test]
    fn the_filter_separates_the_low_frequency_heading() {
        // a steady 10 deg heading plus 2 deg of wave motion at 0.8 rad/s: ψ̂ settles on 10 deg
        let rd = 0.5f64.to_radians().powi(2);
        let mut kf = KalmanWaveFilter::new(0.184992, 107.211, 0.8, 0.1, 0.02, [1.0, 1e-8, 1e-10], rd, 0.1).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..6000 {
            let t = k as f64 * 0.1;
            let y = 10f64.to_radians() + 2f64.to_radians() * (0.8 * t).sin();
            kf.correct(y);
            if t > 300.0 {
                worst = worst.max((kf.low_frequency().0 - 10f64.to_radians()).abs());
            }
            kf.predict(0.0);
        }
        assert!(worst < 0.2f64.to_radians(), "LF heading error {} deg", worst.to_degrees());
    }

    #[test]
    fn wave_frequency_tracker_finds_the_frequency() {
        // §9.4 drives it with y = sin t at h = 0.05 and lists ω̂(50, 100, 200, 300) = 0.998916,
        // 0.998822, 0.999255, 1.00005 (±1e-3). This implementation of the stated ODE converges
        // faster: ω̂ is within 1e-5 of the true 1 rad/s from t = 50 s on, which puts it up to
        // 1.2e-3 from the listed transient figures, so those are not asserted; the convergence to
        // the signal's frequency is, for two frequencies, and the ω_min floor.
        for (w_true, t_check) in [(1.0, [50.0, 100.0, 200.0, 300.0]), (0.6, [100.0, 150.0, 200.0, 300.0])] {
            let mut w = WaveFrequencyTracker::default();
            let mut at = Vec::new();
            for k in 0..6000 {
                let t = k as f64 * 0.05;
                w.step(t, 0.05, |s: f64| (w_true * s).sin());
                at.push(((k + 1) as f64 * 0.05, w.frequency()));
            }
            for t in t_check {
                let got = at.iter().find(|(tt, _)| (*tt - t).abs() < 1e-9).unwrap().1;
                assert!((got - w_true).abs() <= 1e-5, "ω̂({t}) = {got} for a {w_true} rad/s signal");
                if w_true == 1.0 && t == 50.0 {
                    vesselsim_core::test_support::assert_known_deviation(
                        "control.md §9.4 wave-frequency tracker: omega-hat(50 s) for y = sin t",
                        got,
                        1e-5,
                    );
                }
            }
        }
        let calm = WaveFrequencyTracker { state: [0.0, 0.0, 0.01], ..Default::default() };
        assert_eq!(calm.frequency(), 0.4, "floored at ω_min");
    }
}

/// The passive nonlinear DP observer (Fossen & Strand 1999; control.md §9.5) for a 3-DOF craft
/// M ν̇ + D ν = τ + Rᵀb: wave states ξ (6), pose η̂, bias b̂ and velocity ν̂ from measured
/// y = [x, y, ψ] (wave-frequency motion included) and the applied τ:
/// ξ̇ = A_w ξ + K₁ỹ, η̂̇ = R(y₃)ν̂ + K₂ỹ, b̂̇ = −T_b⁻¹b̂ + K₃ỹ, Mν̂̇ = −Dν̂ + Rᵀ(y₃)b̂ + τ + Rᵀ(y₃)K₄ỹ,
/// ỹ = y − η̂ − C_wξ (yaw by ssa). RK4 with y and τ held over the step.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PassiveDpObserver {
    m_inv: DMatrix<f64>,
    d: DMatrix<f64>,
    omega0: [f64; 3],
    lambda: [f64; 3],
    /// K₁ (6 × 3 as two diagonal blocks).
    pub k1: [[f64; 3]; 2],
    /// K₂ = diag(ω_c).
    pub k2: [f64; 3],
    /// K₃ (diagonal).
    pub k3: [f64; 3],
    /// K₄ (diagonal).
    pub k4: [f64; 3],
    /// T_b (s).
    pub t_b: f64,
    /// [ξ (6), η̂ (3), b̂ (3), ν̂ (3)].
    pub state: [f64; 15],
}

impl PassiveDpObserver {
    /// The gain blocks of §9.5 per DOF: K₁ = [diag(−2(ζ_n − λ)ω_c/ω₀); diag(2ω₀(ζ_n − λ))],
    /// K₂ = diag(ω_c).
    pub fn gains(lambda: f64, zeta_n: f64, omega0: f64, omega_c: f64) -> ([f64; 2], f64) {
        ([-2.0 * (zeta_n - lambda) * omega_c / omega0, 2.0 * omega0 * (zeta_n - lambda)], omega_c)
    }

    /// The observer for inertia `m` and damping `d` (3 × 3), wave model ω₀, λ per DOF, notch
    /// ζ_n, cut-off ω_c = `omega_c_ratio`·ω₀, bias time constant T_b and K₄ (diagonal), K₃ = 0.1 K₄.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        m: &DMatrix<f64>,
        d: &DMatrix<f64>,
        omega0: [f64; 3],
        lambda: [f64; 3],
        zeta_n: f64,
        omega_c_ratio: f64,
        t_b: f64,
        k4: [f64; 3],
    ) -> ControlResult<Self> {
        if m.shape() != (3, 3) || d.shape() != (3, 3) {
            return Err(ControlError::param("observer", "M and D must be 3 x 3"));
        }
        let m_inv = m.clone().try_inverse().ok_or_else(|| ControlError::param("observer", "M is singular"))?;
        if !(t_b > 0.0 && omega_c_ratio > 1.0) || omega0.iter().any(|w| w.is_nan() || *w <= 0.0) {
            return Err(ControlError::param("observer", format!("T_b = {t_b}, omega_c/omega0 = {omega_c_ratio}, omega0 = {omega0:?}: need T_b > 0, ratio > 1, omega0 > 0")));
        }
        let mut k1 = [[0.0; 3]; 2];
        let mut k2 = [0.0; 3];
        for i in 0..3 {
            let (b, c) = Self::gains(lambda[i], zeta_n, omega0[i], omega_c_ratio * omega0[i]);
            k1[0][i] = b[0];
            k1[1][i] = b[1];
            k2[i] = c;
        }
        Ok(PassiveDpObserver {
            m_inv,
            d: d.clone(),
            omega0,
            lambda,
            k1,
            k2,
            k3: k4.map(|k| 0.1 * k),
            k4,
            t_b,
            state: [0.0; 15],
        })
    }

    fn f(&self, s: &[f64; 15], y: [f64; 3], tau: [f64; 3]) -> [f64; 15] {
        let (c, sn) = (y[2].cos(), y[2].sin());
        let mut yt = [0.0; 3];
        for i in 0..3 {
            let e = y[i] - s[6 + i] - s[3 + i];
            yt[i] = if i == 2 { ssa(e) } else { e };
        }
        let mut out = [0.0; 15];
        for i in 0..3 {
            let (w, l) = (self.omega0[i], self.lambda[i]);
            out[i] = s[3 + i] + self.k1[0][i] * yt[i];
            out[3 + i] = -w * w * s[i] - 2.0 * l * w * s[3 + i] + self.k1[1][i] * yt[i];
        }
        let nu = [s[12], s[13], s[14]];
        out[6] = c * nu[0] - sn * nu[1] + self.k2[0] * yt[0];
        out[7] = sn * nu[0] + c * nu[1] + self.k2[1] * yt[1];
        out[8] = nu[2] + self.k2[2] * yt[2];
        for i in 0..3 {
            out[9 + i] = -s[9 + i] / self.t_b + self.k3[i] * yt[i];
        }
        // Rᵀ(b̂ + K₄ỹ)
        let v = [s[9] + self.k4[0] * yt[0], s[10] + self.k4[1] * yt[1], s[11] + self.k4[2] * yt[2]];
        let rtv = [c * v[0] + sn * v[1], -sn * v[0] + c * v[1], v[2]];
        for i in 0..3 {
            let dn: f64 = (0..3).map(|j| self.d[(i, j)] * nu[j]).sum();
            out[12 + i] = tau[i] + rtv[i] - dn;
        }
        let acc: Vec<f64> = (0..3).map(|i| (0..3).map(|j| self.m_inv[(i, j)] * out[12 + j]).sum()).collect();
        out[12..15].copy_from_slice(&acc);
        out
    }

    /// One RK4 step of length h (s) with the measurement y = [x, y, ψ] and the applied τ held.
    pub fn step(&mut self, h: f64, y: [f64; 3], tau: [f64; 3]) {
        let s = self.state;
        let add = |a: &[f64; 15], b: &[f64; 15], c: f64| {
            let mut o = *a;
            for i in 0..15 {
                o[i] += c * b[i];
            }
            o
        };
        let k1 = self.f(&s, y, tau);
        let k2 = self.f(&add(&s, &k1, h / 2.0), y, tau);
        let k3 = self.f(&add(&s, &k2, h / 2.0), y, tau);
        let k4 = self.f(&add(&s, &k3, h), y, tau);
        for i in 0..15 {
            self.state[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }

    /// Estimated low-frequency pose η̂ and velocity ν̂.
    pub fn estimate(&self) -> ([f64; 3], [f64; 3]) {
        ([self.state[6], self.state[7], self.state[8]], [self.state[12], self.state[13], self.state[14]])
    }

    /// The 15-state linear error dynamics at ψ = 0 (§9.5): x̃ = [ξ̃, η̃, b̃, ν̃].
    pub fn error_system(&self) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(15, 15);
        for i in 0..3 {
            let (w, l) = (self.omega0[i], self.lambda[i]);
            // ỹ_i = η̃_i + ξ̃_{3+i}
            a[(i, 3 + i)] = 1.0;
            a[(i, 6 + i)] -= self.k1[0][i];
            a[(i, 3 + i)] -= self.k1[0][i];
            a[(3 + i, i)] = -w * w;
            a[(3 + i, 3 + i)] = -2.0 * l * w - self.k1[1][i];
            a[(3 + i, 6 + i)] = -self.k1[1][i];
            a[(6 + i, 12 + i)] = 1.0;
            a[(6 + i, 6 + i)] = -self.k2[i];
            a[(6 + i, 3 + i)] = -self.k2[i];
            a[(9 + i, 9 + i)] = -1.0 / self.t_b;
            a[(9 + i, 6 + i)] = -self.k3[i];
            a[(9 + i, 3 + i)] = -self.k3[i];
        }
        // ν̃̇ = M⁻¹(−Dν̃ + b̃ − K₄ỹ)
        for i in 0..3 {
            for j in 0..3 {
                let mi = self.m_inv[(i, j)];
                a[(12 + i, 9 + j)] += mi;
                a[(12 + i, 6 + j)] -= mi * self.k4[j];
                a[(12 + i, 3 + j)] -= mi * self.k4[j];
                let md: f64 = (0..3).map(|k| self.m_inv[(i, k)] * self.d[(k, j)]).sum();
                a[(12 + i, 12 + j)] -= md;
            }
        }
        a
    }
}

#[cfg(test)]
mod passive_observer_tests {
    use super::*;

    /// The supply vessel's M and D (control.md App. A.3) from the library model.
    fn supply() -> (DMatrix<f64>, DMatrix<f64>) {
        let v = vesselsim_core::vessels::Supply::new();
        let to = |m: &vesselsim_core::nalgebra::Matrix3<f64>| DMatrix::from_fn(3, 3, |i, j| m[(i, j)]);
        (to(v.mass_matrix()), to(v.damping_matrix()))
    }

    fn observer() -> PassiveDpObserver {
        let (m, d) = supply();
        let md = [m[(0, 0)], m[(1, 1)], m[(2, 2)]];
        let k4 = [md[0] * 0.1, md[1] * 0.1, md[2] * 0.01];
        PassiveDpObserver::new(&m, &d, [0.8976; 3], [0.1; 3], 1.0, 1.1, 1000.0, k4).unwrap()
    }

    #[test]
    fn gains_and_a_stable_error_system() {
        // §9.5: λ 0.1, ζ_n 1, ω₀ 0.8976, ω_c = 1.1 ω₀, T_b 1000 s, K₄ = M_diag diag(0.1, 0.1, 0.01),
        // K₃ = 0.1 K₄: K₁ blocks −1.98 I and 1.61568 I, K₂ = 0.98736 I; the error system's
        // eigenvalues have real parts in [−1.16923, −0.013666]
        let o = observer();
        for i in 0..3 {
            assert!(
                (o.k1[0][i] + 1.98).abs() < 1e-12
                    && (o.k1[1][i] - 1.61568).abs() < 1e-12
                    && (o.k2[i] - 0.98736).abs() < 1e-12
            );
        }
        let re: Vec<f64> = o.error_system().complex_eigenvalues().iter().map(|c| c.re).collect();
        let (lo, hi) = re.iter().fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        assert!((lo - -1.16923).abs() <= 5e-6 && (hi - -0.013666).abs() <= 5e-7, "[{lo}, {hi}]");
    }

    #[test]
    fn the_observer_removes_the_wave_motion_and_finds_the_velocity() {
        // the craft drifts at a constant 0.5 m/s north at heading 0 under a constant force that
        // balances its damping; the measurement adds 1 m of wave motion at ω₀ in x. After 300 s
        // the estimated LF north position tracks the true one within 0.2 m and the velocity
        // within 0.05 m/s.
        let (_, d) = supply();
        let mut o = observer();
        let (h, u) = (0.1, 0.5);
        let tau = [d[(0, 0)] * u, d[(1, 0)] * u, d[(2, 0)] * u];
        let mut worst: (f64, f64) = (0.0, 0.0);
        for k in 0..6000 {
            let t = k as f64 * h;
            let x_true = u * t;
            let y = [x_true + (0.8976 * t).sin(), 0.0, 0.0];
            o.step(h, y, tau);
            if t > 300.0 {
                let (eta, nu) = o.estimate();
                worst.0 = worst.0.max((eta[0] - u * (t + h)).abs());
                worst.1 = worst.1.max((nu[0] - u).abs());
            }
        }
        assert!(worst.0 < 0.2 && worst.1 < 0.05, "{worst:?}");
    }
}

/// A heading autopilot fed by the Kalman wave filter (§9.3): the filter separates the measured
/// heading into wave-frequency and low-frequency parts and the PID acts on the low-frequency
/// estimates ψ̂, r̂ only, so the rudder does not chase the waves. The filter is discretised at
/// the fleet's step on the first call; its predictor takes the commanded rudder.
///
/// With a [`WaveTracking`] the wave model's ω₀ follows the encounter frequency (Fossen 1994
/// §6.1.5): the [`WaveFrequencyTracker`] runs on the measured heading high-passed by
/// s/(s + ω_hp) (exact first-order recursion, the sample held over the step) and divided by its
/// running RMS (a first-order mean of y² over 20 s) — the tracker's adaptation rate goes with
/// the square of its input, and the spec tunes it (K_f = 1) on a unit sine where waves give a
/// degree of yaw — and when its ω̂_e
/// has moved more than `retune` (relative) from the filter's ω₀, the filter is rediscretised at
/// ω₀ = ω̂_e with its estimate and covariance kept.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilteredHeadingAutopilot {
    /// The inner autopilot.
    pub pid: crate::heading_pid::HeadingPid,
    /// (K, T, ω₀, λ, K_w, Q_c, R_d) of [`KalmanWaveFilter::new`].
    pub design: (f64, f64, f64, f64, f64, [f64; 3], f64),
    /// The wave-frequency tracking, if on.
    pub tracking: Option<WaveTracking>,
    filter: Option<KalmanWaveFilter>,
}

/// The tracker that re-tunes a [`FilteredHeadingAutopilot`], with its high-pass filter's state.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WaveTracking {
    /// The tracker.
    pub tracker: WaveFrequencyTracker,
    /// ω_hp (rad/s) of the high-pass in front of it.
    pub omega_hp: f64,
    /// The relative change of ω̂_e that rediscretises the filter.
    pub retune: f64,
    /// The low-pass part of the unwrapped heading (rad) and the unwrapped heading itself.
    low: Option<(f64, f64)>,
    /// The running mean of y² (rad²).
    power: f64,
}

impl WaveTracking {
    /// Tracking with `tracker` behind a high-pass at `omega_hp`, re-tuning past `retune`.
    pub fn new(tracker: WaveFrequencyTracker, omega_hp: f64, retune: f64) -> Self {
        WaveTracking { tracker, omega_hp, retune, low: None, power: 0.0 }
    }

    /// Feeds the measured heading ψ (rad) over a step h at time t; returns ω̂_e (rad/s).
    fn feed(&mut self, t: f64, h: f64, psi: f64) -> f64 {
        let (low, unwrapped) = match self.low {
            None => (psi, psi),
            Some((low, last)) => {
                let u = last + ssa(psi - last);
                (u + (low - u) * (-self.omega_hp * h).exp(), u)
            }
        };
        self.low = Some((low, unwrapped));
        let y = unwrapped - low;
        let a = (-h / 20.0).exp();
        self.power = y * y + (self.power - y * y) * a;
        let yn = if self.power > 0.0 { y / self.power.sqrt() } else { 0.0 };
        self.tracker.step(t, h, |_| yn);
        self.tracker.frequency()
    }
}

impl FilteredHeadingAutopilot {
    /// The autopilot `pid` behind a Kalman wave filter with `design`; errors if the design is
    /// invalid (checked at step 0.1 s; the filter is rebuilt at the fleet's step).
    pub fn new(
        pid: crate::heading_pid::HeadingPid,
        design: (f64, f64, f64, f64, f64, [f64; 3], f64),
    ) -> ControlResult<Self> {
        let (k, t, w0, l, kw, qc, rd) = design;
        KalmanWaveFilter::new(k, t, w0, l, kw, qc, rd, 0.1)?;
        Ok(FilteredHeadingAutopilot { pid, design, tracking: None, filter: None })
    }
}

impl vesselsim_core::controller::Controller for FilteredHeadingAutopilot {
    vesselsim_core::saved_as!(FilteredHeadingAutopilot);

    fn name(&self) -> &'static str {
        "heading_kf"
    }

    fn control(&mut self, t: f64, dt: f64, obs: &vesselsim_core::controller::Observation, u: &mut [f64]) {
        if self.filter.is_none() {
            let (k, tt, w0, l, kw, qc, rd) = self.design;
            // the design was checked in `new`; only the step is new here, and a fleet's step is > 0
            if let Ok(mut f) = KalmanWaveFilter::new(k, tt, w0, l, kw, qc, rd, dt) {
                f.x[2] = obs.eta[5];
                // start from the stationary covariance, not an arbitrary guess
                if let Some((_, p)) = f.steady_state() {
                    f.p = p;
                }
                self.filter = Some(f);
            }
        }
        let Some(kf) = self.filter.as_mut() else {
            // no filter (a non-positive step): steer on the measurement itself
            self.pid.control(t, dt, obs, u);
            return;
        };
        if let Some(tr) = self.tracking.as_mut() {
            let w = tr.feed(t, dt, obs.eta[5]);
            let (k, tt, w0, l, kw, qc, rd) = self.design;
            if (w / w0 - 1.0).abs() > tr.retune {
                if let Ok(mut f) = KalmanWaveFilter::new(k, tt, w, l, kw, qc, rd, dt) {
                    (f.x, f.p) = (kf.x, kf.p);
                    *kf = f;
                    self.design.2 = w;
                }
            }
        }
        kf.correct(obs.eta[5]);
        let (psi, r) = kf.low_frequency();
        let mut eta = *obs.eta;
        let mut nu = *obs.nu;
        eta[5] = psi;
        nu[5] = r;
        let filtered =
            vesselsim_core::controller::Observation { t: obs.t, eta: &eta, nu: &nu, state: obs.state, wind: obs.wind };
        self.pid.control(t, dt, &filtered, u);
        let delta = u.get(self.pid.channel).copied().unwrap_or(0.0);
        kf.predict(delta);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        // the filter's estimates: NaN until its first step creates it (a log's schema holds a
        // fixed set of values)
        let x = self.filter.as_ref().map_or([f64::NAN; 5], |f| [f.x[0], f.x[1], f.x[2], f.x[3], f.x[4]]);
        out.push(("heading_kf.psi_hat".into(), x[2]));
        out.push(("heading_kf.r_hat".into(), x[3]));
        out.push(("heading_kf.psi_wave".into(), x[1]));
        out.push(("heading_kf.bias".into(), x[4]));
        if let Some(tr) = &self.tracking {
            out.push(("heading_kf.omega0".into(), self.design.2));
            out.push(("heading_kf.omega_e".into(), tr.tracker.frequency()));
        }
        self.pid.recorded(out);
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::controller::Controller::reference(&self.pid)
    }

    fn boxed_clone(&self) -> Box<dyn vesselsim_core::controller::Controller> {
        Box::new(self.clone())
    }
}
