//! Turning controllers (Fossen 1994 §6.4.1–6.4.4; control.md §7.4): a yaw-rate reference with
//! its heading and yaw acceleration, followed by one of four laws designed on the first-order
//! steering model T ṙ + H_N(r) = K δ with H_N(r) = n₃r³ + n₁r + n₀ (n₁ = 1, n₃ = n₀ = 0: linear
//! Nomoto; n₁ < 0 allowed for a course-unstable ship; n₀ the bias a single screw needs held).

use vesselsim_core::angle::{sat, ssa};
use vesselsim_core::controller::{Controller, Observation};

/// The yaw-rate reference (rad, rad/s): r_d follows a commanded rate r_c through the first-order
/// build-up ṙ_d = (r_c − r_d)/τ, and ψ_d = ∫ r_d. Both are stepped exactly over a step with r_c
/// held: r_d(t + h) = r_c + (r_d − r_c) e^{−h/τ}, ψ_d(t + h) = ψ_d + r_c h + (r_d − r_c) τ (1 − e^{−h/τ}).
///
/// * Rate mode (`target = None`): r_c is the turn rate — the spec's r_d = r_c (1 − e^{−t/τ}).
/// * Heading mode: r_c = sat(ssa(ψ_f − ψ_d)/(4τ), r_max), a turn at most r_max that closes on
///   ψ_f; linearised, τ ψ̈_d + ψ̇_d = (ψ_f − ψ_d)/(4τ) is critically damped.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TurnReference {
    /// Turn rate (rate mode) or rate limit r_max (heading mode) (rad/s); in heading mode > 0.
    pub rate: f64,
    /// Time constant τ of the rate build-up (s), > 0.
    pub tau: f64,
    /// Final heading ψ_f (rad), or `None` to turn at `rate` indefinitely.
    pub target: Option<f64>,
    /// ψ_d (rad).
    pub psi_d: f64,
    /// r_d (rad/s).
    pub r_d: f64,
}

impl TurnReference {
    /// The commanded rate r_c (rad/s) at the current ψ_d.
    pub fn command(&self) -> f64 {
        match self.target {
            None => self.rate,
            Some(f) => sat(ssa(f - self.psi_d) / (4.0 * self.tau), self.rate),
        }
    }

    /// ṙ_d = (r_c − r_d)/τ (rad/s²).
    pub fn r_d_dot(&self) -> f64 {
        (self.command() - self.r_d) / self.tau
    }

    /// One exact step of h (s) with r_c held.
    pub fn step(&mut self, h: f64) {
        let rc = self.command();
        let e = (-h / self.tau).exp();
        self.psi_d += rc * h + (self.r_d - rc) * self.tau * (-(-h / self.tau).exp_m1());
        self.r_d = rc + (self.r_d - rc) * e;
    }
}

/// The steering model a law is designed on: T ṙ + n₃r³ + n₁r + n₀ = K δ.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SteeringModel {
    /// K (1/s), with the sign of T.
    pub k: f64,
    /// T (s).
    pub t: f64,
    /// n₁ (1) and n₃ (s²) of H_N(r) = n₃r³ + n₁r.
    pub n1: f64,
    /// n₃ (s²).
    pub n3: f64,
    /// n₀ (rad/s).
    pub n0: f64,
}

impl SteeringModel {
    /// H_N(r) (rad/s).
    pub fn h_n(&self, r: f64) -> f64 {
        (self.n3 * r * r + self.n1) * r + self.n0
    }

    /// θ = [T/K (s), n₁/K (s), n₃/K (s³), n₀/K (rad)] of the adaptive law.
    pub fn theta(&self) -> [f64; 4] {
        [self.t / self.k, self.n1 / self.k, self.n3 / self.k, self.n0 / self.k]
    }
}

/// The law that turns the reference into a rudder angle (ψ̃ = ssa(ψ − ψ_d), r̃ = r − r_d,
/// z = ∫ψ̃ dt).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum TurnLaw {
    /// δ = δ_FF − K_p ψ̃ − K_d r̃ − K_i z with δ_FF = (T ṙ_d + H_N(r_d))/K: PID turning (6.4.1), or
    /// the combined optimal + feed-forward controller (6.4.2) with the LQ gains of §4.4.
    FeedForward {
        /// K_p (1), K_d (s), K_i (1/s).
        kp: f64,
        /// K_d (s).
        kd: f64,
        /// K_i (1/s).
        ki: f64,
    },
    /// Feedback linearisation (6.4.3): δ = [T (ṙ_d − K_d r̃ − K_p ψ̃ − K_i z) + H_N(r)]/K, which
    /// makes the error dynamics linear: r̃' + K_d r̃ + K_p ψ̃ + K_i z = 0.
    Linearising {
        /// K_p (1/s²), K_d (1/s), K_i (1/s³).
        kp: f64,
        /// K_d (1/s).
        kd: f64,
        /// K_i (1/s³).
        ki: f64,
    },
    /// Adaptive feedback linearisation of Slotine–Li type (6.4.4): θ = [T/K, n₁/K, n₃/K, n₀/K],
    /// s = r̃ + λψ̃, ṙ_r = ṙ_d − λr̃, Φ = [ṙ_r, r, r³, 1], δ = Φθ̂ − K_D s,
    /// θ̂' = −Γ(Φᵀ s + σ (θ̂ − θ̂₀)) (σ-modification, Ioannou–Kokotović; σ = 0: the plain law).
    /// With T/K > 0, V = ½ (T/K) s² + ½ θ̃ᵀΓ⁻¹θ̃ has V̇ = −K_D s² for σ = 0 (Euler-held per step).
    /// The bias n₀ (control.md's regressor has three terms) lets it learn the rudder a
    /// single-screw ship holds to run straight.
    Adaptive {
        /// λ (1/s).
        lambda: f64,
        /// K_D (s).
        kd: f64,
        /// diag Γ (units of θ²/(rad)·s).
        gamma: [f64; 4],
        /// σ (1/s) of the leakage towards θ̂₀.
        sigma: f64,
    },
}

/// A turning autopilot on the rudder: the reference of [`TurnReference`] and one [`TurnLaw`],
/// the command limited to ±δ_max with back-calculation anti-windup on z (§2.3). Adaptive
/// estimates are updated by Euler with the control held, after the command is formed.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Turning {
    /// The reference.
    pub reference: TurnReference,
    /// The design model (the adaptive law's initial estimates θ̂₀ come from it).
    pub model: SteeringModel,
    /// The law.
    pub law: TurnLaw,
    /// Rudder limit δ_max (rad), > 0.
    pub delta_max: f64,
    /// Input index of the rudder command.
    pub channel: usize,
    z: f64,
    theta: [f64; 4],
    theta0: [f64; 4],
    last: [f64; 3],
    started: bool,
}

impl Turning {
    /// A turning controller; the reference starts from the first measured heading and yaw rate,
    /// the adaptive estimates at the model's θ ([`SteeringModel::theta`]).
    pub fn new(reference: TurnReference, model: SteeringModel, law: TurnLaw, delta_max: f64, channel: usize) -> Self {
        let theta0 = model.theta();
        Turning {
            reference,
            model,
            law,
            delta_max,
            channel,
            z: 0.0,
            theta: theta0,
            theta0,
            last: [0.0; 3],
            started: false,
        }
    }

    /// The adaptive estimates θ̂ = [T/K (s), n₁/K (s), n₃/K (s³), n₀/K (rad)] (the initial ones
    /// for the other laws).
    pub fn estimates(&self) -> [f64; 4] {
        self.theta
    }
}

impl Controller for Turning {
    vesselsim_core::saved_as!(Turning);

    fn name(&self) -> &'static str {
        "turning"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let (psi, r) = (obs.eta[5], obs.nu[5]);
        if !self.started {
            // the reference starts from the measured heading and yaw rate
            self.started = true;
            self.reference.psi_d = psi;
            self.reference.r_d = r;
        }
        let rf = &self.reference;
        let (psi_d, r_d, r_d_dot) = (rf.psi_d, rf.r_d, rf.r_d_dot());
        let (e, er) = (ssa(psi - psi_d), r - r_d);
        let m = self.model;
        let (unsat, ki) = match self.law {
            TurnLaw::FeedForward { kp, kd, ki } => {
                ((m.t * r_d_dot + m.h_n(r_d)) / m.k - kp * e - kd * er - ki * self.z, ki)
            }
            TurnLaw::Linearising { kp, kd, ki } => {
                ((m.t * (r_d_dot - kd * er - kp * e - ki * self.z) + m.h_n(r)) / m.k, ki * m.t / m.k)
            }
            TurnLaw::Adaptive { lambda, kd, gamma, sigma } => {
                let s = er + lambda * e;
                let phi = [r_d_dot - lambda * er, r, r * r * r, 1.0];
                let th = self.theta;
                let delta = phi[0] * th[0] + phi[1] * th[1] + phi[2] * th[2] + phi[3] * th[3] - kd * s;
                for i in 0..4 {
                    self.theta[i] -= dt * gamma[i] * (phi[i] * s + sigma * (th[i] - self.theta0[i]));
                }
                (delta, 0.0)
            }
        };
        let delta = sat(unsat, self.delta_max);
        // the integral (Euler), with back-calculation while saturated: ki is ∂δ/∂(−z)
        self.z += dt * e;
        if delta != unsat && ki > 0.0 {
            self.z -= dt / ki * (delta - unsat);
        }
        self.last = [e, er, delta];
        self.reference.step(dt);
        if let Some(o) = u.get_mut(self.channel) {
            *o = delta;
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("turning.psi_d".into(), self.reference.psi_d));
        out.push(("turning.r_d".into(), self.reference.r_d));
        out.push(("turning.error".into(), self.last[0]));
        out.push(("turning.rate_error".into(), self.last[1]));
        if let TurnLaw::Adaptive { .. } = self.law {
            out.push(("turning.theta_t".into(), self.theta[0]));
            out.push(("turning.theta_n1".into(), self.theta[1]));
            out.push(("turning.theta_n3".into(), self.theta[2]));
            out.push(("turning.theta_n0".into(), self.theta[3]));
        }
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference { heading: Some(self.reference.psi_d), ..Default::default() }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = std::f64::consts::PI / 180.0;
    /// The Mariner's first-order Nomoto constants (control.md §2.4).
    const K: f64 = 0.184992;
    const T: f64 = 107.211;

    /// T ṙ + n₃r³ + n₁r = K δ with δ held over the step, RK4 (no rudder servo, as the spec's tests).
    fn plant_step(m: SteeringModel, x: [f64; 2], delta: f64, h: f64) -> [f64; 2] {
        let f = |x: [f64; 2]| [x[1], (m.k * delta - m.h_n(x[1])) / m.t];
        let add = |x: [f64; 2], k: [f64; 2], s: f64| [x[0] + s * k[0], x[1] + s * k[1]];
        let k1 = f(x);
        let k2 = f(add(x, k1, h / 2.0));
        let k3 = f(add(x, k2, h / 2.0));
        let k4 = f(add(x, k3, h));
        [0, 1].map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// Runs `c` on the plant `m` for `n` steps of h from x; calls `each(t, x, c)` after every step.
    fn run(
        c: &mut Turning,
        m: SteeringModel,
        mut x: [f64; 2],
        h: f64,
        n: usize,
        mut each: impl FnMut(f64, [f64; 2], &Turning, f64),
    ) -> [f64; 2] {
        let mut u = [0.0];
        for i in 0..n {
            let (eta, nu) = ([0.0, 0.0, 0.0, 0.0, 0.0, x[0]], [0.0, 0.0, 0.0, 0.0, 0.0, x[1]]);
            let obs = Observation { t: i as f64 * h, eta: &eta, nu: &nu, state: &[], wind: None };
            c.control(i as f64 * h, h, &obs, &mut u);
            x = plant_step(m, x, u[0], h);
            each((i + 1) as f64 * h, x, c, u[0]);
        }
        x
    }

    fn nomoto() -> SteeringModel {
        SteeringModel { k: K, t: T, n1: 1.0, n3: 0.0, n0: 0.0 }
    }

    fn rate_turn(rate: f64, tau: f64) -> TurnReference {
        TurnReference { rate, tau, target: None, psi_d: 0.0, r_d: 0.0 }
    }

    #[test]
    fn the_reference_is_the_exact_first_order_build_up() {
        // rate mode: r_d = r_c (1 − e^{−t/τ}), ψ_d = r_c (t − τ (1 − e^{−t/τ}))
        let mut r = rate_turn(0.01, 30.0);
        for _ in 0..1000 {
            r.step(0.1);
        }
        let (t, tau) = (100.0, 30.0f64);
        assert!((r.r_d / (0.01 * (1.0 - (-t / tau).exp())) - 1.0).abs() < 1e-12, "{}", r.r_d);
        assert!((r.psi_d / (0.01 * (t - tau * (1.0 - (-t / tau).exp()))) - 1.0).abs() < 1e-12, "{}", r.psi_d);
        // heading mode: reaches ψ_f without overshoot (critically damped), never faster than r_max
        let mut r = TurnReference { rate: 1.0 * D, tau: 20.0, target: Some(150.0 * D), psi_d: 0.0, r_d: 0.0 };
        let mut fastest = 0.0f64;
        for _ in 0..20_000 {
            r.step(0.1);
            fastest = fastest.max(r.r_d);
            assert!(r.psi_d <= 150.0 * D * (1.0 + 1e-12), "overshoot {}", r.psi_d / D);
        }
        assert!((r.psi_d - 150.0 * D).abs() < 1e-6 && fastest <= 1.0 * D, "{} {}", r.psi_d / D, fastest / D);
        assert!(fastest > 0.98 * D, "the turn reaches its rate limit: {}", fastest / D);
    }

    #[test]
    fn pure_feed_forward_follows_the_spec_turn() {
        // §7.4: Nomoto Mariner, pure feed-forward with r_d = 0.3 (1 − e^{−t/30}) deg/s:
        // max |r − r_d| = 2.2e-4 deg/s (RK4 h = 0.1), steady rudder 0.3/K = 1.6217 deg
        let law = TurnLaw::FeedForward { kp: 0.0, kd: 0.0, ki: 0.0 };
        let mut c = Turning::new(rate_turn(0.3 * D, 30.0), nomoto(), law, 35.0 * D, 0);
        let mut worst = 0.0f64;
        let mut delta = 0.0;
        run(&mut c, nomoto(), [0.0, 0.0], 0.1, 10_000, |_, x, c, d| {
            worst = worst.max((x[1] - c.reference.r_d).abs());
            delta = d;
        });
        assert!((worst / D - 2.2e-4).abs() <= 0.05e-4, "max |r − r_d| = {} deg/s", worst / D);
        assert!((delta / D - 1.6217).abs() <= 5e-5, "steady rudder {} deg", delta / D);
    }

    #[test]
    fn feedback_linearisation_gives_the_designed_error_dynamics() {
        // 6.4.3 on the Norrbin Mariner with its own H_N: from a 0.1 rad heading error the error
        // obeys ψ̃'' + 2ω ψ̃' + ω² ψ̃ = 0, ψ̃ = 0.1 (1 + ωt) e^{−ωt}, up to the rudder's hold over
        // the step — a first-order error: halving h halves it
        let m = SteeringModel { k: K, t: T, n1: 0.97154, n3: 28118.4, n0: -0.00357 };
        let w = 0.1;
        let deviation = |h: f64| {
            let law = TurnLaw::Linearising { kp: w * w, kd: 2.0 * w, ki: 0.0 };
            let mut c = Turning::new(rate_turn(0.5 * D, 20.0), m, law, 1.0, 0);
            c.started = true;
            let mut worst = 0.0f64;
            run(&mut c, m, [0.1, 0.0], h, (60.0 / h).round() as usize, |t, x, c, _| {
                let exact = 0.1 * (1.0 + w * t) * (-w * t).exp();
                worst = worst.max((ssa(x[0] - c.reference.psi_d) - exact).abs());
            });
            worst
        };
        let (a, b) = (deviation(0.1), deviation(0.05));
        assert!(a < 2e-3 * 0.1, "the error follows the design: {a}");
        assert!((a / b - 2.0).abs() < 0.05, "first order in h: {a} / {b}");
    }

    /// V = ½ (T/K) s² + ½ θ̃ᵀ Γ⁻¹ θ̃ of the adaptive law on plant `m`.
    fn lyapunov(c: &Turning, m: SteeringModel, x: [f64; 2], gamma: [f64; 4], lambda: f64) -> f64 {
        let s = x[1] - c.reference.r_d + lambda * ssa(x[0] - c.reference.psi_d);
        let truth = m.theta();
        let th = c.estimates();
        0.5 * m.t / m.k * s * s + (0..4).map(|i| 0.5 * (th[i] - truth[i]).powi(2) / gamma[i]).sum::<f64>()
    }

    #[test]
    fn adaptive_feedback_linearisation_learns_the_ship() {
        // 6.4.4 on the Norrbin Mariner (with its bias n₀) from the linear Nomoto model's estimates
        // with T/K 40 % low,
        // over eight ±30° turns (measured: V falls from 0.0269 to 0.0020, the gap is
        // −1.95e-5 of a 0.0249 loss at h = 0.1, ratio 2.02 to h = 0.05): V = ½ (T/K) s² + ½ θ̃ᵀΓ⁻¹θ̃ loses exactly ∫ K_D s² dt up to the
        // hold of the rudder and of the update over a step (a first-order gap: halving h halves
        // it), and the tracking gets better as the estimates learn
        let m = SteeringModel { k: K, t: T, n1: 0.97154, n3: 28118.4, n0: -0.00357 };
        let design = SteeringModel { k: K, t: 0.6 * T, n1: 1.0, n3: 0.0, n0: 0.0 };
        let (lambda, kd) = (0.05, T / K * 0.05);
        let gamma = [2e6, 2e3, 1e12, 1e-1];
        let law = TurnLaw::Adaptive { lambda, kd, gamma, sigma: 0.0 };
        let balance = |h: f64| {
            let reference = TurnReference { target: Some(30.0 * D), ..rate_turn(1.0 * D, 20.0) };
            let mut c = Turning::new(reference, design, law, 1.0, 0);
            let mut x = [0.0, 0.0];
            let v0 = lyapunov(&c, m, x, gamma, lambda);
            let mut loss = 0.0;
            let mut worst = Vec::new();
            for leg in 0..8 {
                c.reference.target = Some(if leg % 2 == 0 { 30.0 * D } else { -30.0 * D });
                let mut w = 0.0f64;
                let mut s_prev = None;
                x = run(&mut c, m, x, h, (300.0 / h).round() as usize, |_, x, c, _| {
                    let s = x[1] - c.reference.r_d + lambda * ssa(x[0] - c.reference.psi_d);
                    // trapezoidal ∫ K_D s² dt
                    loss += h * kd * 0.5 * (s * s + s_prev.unwrap_or(s) * s_prev.unwrap_or(s));
                    s_prev = Some(s);
                    w = w.max((x[0] - c.reference.psi_d).abs());
                });
                worst.push(w);
            }
            let v = lyapunov(&c, m, x, gamma, lambda);
            (v0, v, loss, worst, c.estimates())
        };
        let (v0, v, loss, worst, th) = balance(0.1);
        let (_, v2, loss2, ..) = balance(0.05);
        let (gap, gap2) = (v0 - v - loss, v0 - v2 - loss2);
        assert!(v < 0.5 * v0, "V {v} of {v0}");
        assert!(gap.abs() < 1e-3 * loss, "V loses ∫ K_D s² dt: gap {gap} of {loss}");
        assert!((gap / gap2 - 2.0).abs() < 0.2, "the gap is the hold's, first order: {gap} / {gap2}");
        assert!(worst[7] < 0.5 * worst[1], "tracking improves: {worst:?}");
        assert!(th[0] > 0.6 * T / K, "T/K learnt upwards: {th:?}");
    }
}
