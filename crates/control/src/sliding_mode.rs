//! Sliding-mode control (control.md §5; Fossen 1994 §4.4): the SISO sliding controller for
//! m ẍ + d|ẋ|ẋ = τ with boundary-layer variants, and the SIMS design of Healey & Lienard
//! (pole placement with a zero pole, the sliding surface from the left null vector).

use crate::error::{ControlError, ControlResult};
use vesselsim_core::nalgebra::{Matrix3, Vector3};

/// How the discontinuous term K sgn(s) is smoothed (§5.1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Switching {
    /// K sgn(s).
    Sign,
    /// K sat(s/φ): a boundary layer of width φ.
    Saturation(f64),
    /// K tanh(s/φ).
    Tanh(f64),
}

impl Switching {
    /// The switching function of s.
    pub fn apply(&self, s: f64) -> f64 {
        match *self {
            Switching::Sign => {
                if s == 0.0 {
                    0.0
                } else {
                    s.signum()
                }
            }
            Switching::Saturation(phi) => (s / phi).clamp(-1.0, 1.0),
            Switching::Tanh(phi) => (s / phi).tanh(),
        }
    }
}

/// SISO sliding control of m ẍ + d|ẋ|ẋ = τ (Fossen 1994 eqs. 4.159–4.171):
/// s = ẋ − ẋ_r, ẋ_r = ẋ_d − λx̃, τ = m̂ẍ_r + d̂|ẋ|ẋ_r − K_d s − K·switch(s) with
/// K = |m̃ẍ_r + d̃|ẋ|ẋ_r| + η (m̃, d̃ the bounds on the parameter errors).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SisoSlidingMode {
    /// Estimates m̂, d̂.
    pub m_hat: f64,
    /// d̂.
    pub d_hat: f64,
    /// Error bounds m̃, d̃.
    pub m_bound: f64,
    /// d̃.
    pub d_bound: f64,
    /// Surface bandwidth λ (1/s).
    pub lambda: f64,
    /// Linear gain K_d.
    pub kd: f64,
    /// Robustness margin η ≥ 0 (η = 0 and zero bounds: no switching term).
    pub eta: f64,
    /// The switching function.
    pub switching: Switching,
}

impl SisoSlidingMode {
    /// (τ, s) for the state (x, ẋ) and the desired (x_d, ẋ_d, ẍ_d).
    pub fn control(&self, x: f64, xdot: f64, xd: f64, xd_dot: f64, xd_ddot: f64) -> (f64, f64) {
        let e = x - xd;
        let edot = xdot - xd_dot;
        let xr_dot = xd_dot - self.lambda * e;
        let xr_ddot = xd_ddot - self.lambda * edot;
        let s = xdot - xr_dot;
        let k = (self.m_bound * xr_ddot + self.d_bound * xdot.abs() * xr_dot).abs() + self.eta;
        let switch = if self.m_bound == 0.0 && self.d_bound == 0.0 && self.eta == 0.0 {
            0.0
        } else {
            k * self.switching.apply(s)
        };
        (self.m_hat * xr_ddot + self.d_hat * xdot.abs() * xr_dot - self.kd * s - switch, s)
    }
}

/// The SIMS design (§5.2, Healey & Lienard): for ẋ = Ax + bu (n = 3), the gain k with
/// eig(A − bkᵀ) = {0, p₂, p₃} by Ackermann's formula, and the unit surface vector h with
/// hᵀ(A − bkᵀ) = 0 (sign: last component positive, or the largest if that is zero).
/// Returns (k, h, hᵀb); errors if (A, b) is not controllable or hᵀb = 0.
pub fn sims_design(
    a: &Matrix3<f64>,
    b: &Vector3<f64>,
    p2: f64,
    p3: f64,
) -> ControlResult<(Vector3<f64>, Vector3<f64>, f64)> {
    // desired polynomial s (s − p₂)(s − p₃) = s³ + c₂s² + c₁s
    let (c2, c1) = (-(p2 + p3), p2 * p3);
    let phi = a * a * a + a * a * c2 + a * c1;
    let ctrb = Matrix3::from_columns(&[*b, a * b, a * a * b]);
    let ci = ctrb.try_inverse().ok_or_else(|| ControlError::param("design", "(A, b) is not controllable"))?;
    let k = (Vector3::new(0.0, 0.0, 1.0).transpose() * ci * phi).transpose();
    let ac = a - b * k.transpose();
    // left null vector of A_c: the right singular vector of A_cᵀ for the smallest singular value
    let svd = ac.transpose().svd(false, true);
    let v_t = svd.v_t.ok_or_else(|| ControlError::param("design", "SVD failed"))?;
    let (idx, _) = svd
        .singular_values
        .iter()
        .enumerate()
        .fold((0, f64::MAX), |(bi, bv), (i, &v)| if v < bv { (i, v) } else { (bi, bv) });
    let mut h = v_t.row(idx).transpose().normalize();
    let pivot = if h[2].abs() > 1e-12 {
        h[2]
    } else {
        h.iter().copied().fold(0.0, |m: f64, v| if v.abs() > m.abs() { v } else { m })
    };
    if pivot < 0.0 {
        h = -h;
    }
    let hb = h.dot(b);
    if hb.abs() < 1e-12 {
        return Err(ControlError::param("design", "h^T b = 0: the surface cannot be reached"));
    }
    Ok((k, h, hb))
}

/// The SIMS control u = −kᵀx + (hᵀb)⁻¹[hᵀẋ_d − hᵀf̂(x) − η·switch(σ)], σ = hᵀ(x − x_d).
#[allow(clippy::too_many_arguments)]
pub fn sims_control(
    k: &Vector3<f64>,
    h: &Vector3<f64>,
    hb: f64,
    x: &Vector3<f64>,
    xd: &Vector3<f64>,
    xd_dot: &Vector3<f64>,
    f_hat: &Vector3<f64>,
    eta: f64,
    switching: Switching,
) -> (f64, f64) {
    let sigma = h.dot(&(x - xd));
    (-k.dot(x) + (h.dot(xd_dot) - h.dot(f_hat) - eta * switching.apply(sigma)) / hb, sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qs(v: f64, e: f64, sig: i32) {
        let unit = 10f64.powi(e.abs().log10().floor() as i32 - (sig - 1));
        assert!((v - e).abs() <= 0.5 * unit * (1.0 + 1e-9), "{v} vs {e}");
    }

    /// Example 4.5 (§5.1): m = 200, d = 50, λ = 1, x_d = sin t from rest; RK4 h = 0.01, control
    /// held per step, 40 s. Returns (max|x̃|, max|x̃| t≥10, max|s| t≥10, |τ(0)|, max|τ| t≥10).
    fn example_4_5(c: &SisoSlidingMode) -> [f64; 5] {
        let (m, d, h) = (200.0, 50.0, 0.01);
        let f = |v: f64, tau: f64| (tau - d * v.abs() * v) / m;
        let (mut x, mut v) = (0.0f64, 0.0f64);
        let mut out = [0.0f64; 5];
        for k in 0..4000 {
            let t = k as f64 * h;
            let (tau, s) = c.control(x, v, t.sin(), t.cos(), -t.sin());
            let e = (x - t.sin()).abs();
            out[0] = out[0].max(e);
            if k == 0 {
                out[3] = tau.abs();
            }
            if t >= 10.0 {
                out[1] = out[1].max(e);
                out[2] = out[2].max(s.abs());
                out[4] = out[4].max(tau.abs());
            }
            // RK4 of (x, v) with τ held
            let (k1x, k1v) = (v, f(v, tau));
            let (k2x, k2v) = (v + h / 2.0 * k1v, f(v + h / 2.0 * k1v, tau));
            let (k3x, k3v) = (v + h / 2.0 * k2v, f(v + h / 2.0 * k2v, tau));
            let (k4x, k4v) = (v + h * k3v, f(v + h * k3v, tau));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        out
    }

    #[test]
    fn example_4_5_pd_against_sliding_mode() {
        let (m, d) = (200.0, 50.0);
        // (1) PD: m̂ = d̂ = 0, K = 0, K_d = 500 → τ = −500 x̃̇ − 500 x̃
        let pd = SisoSlidingMode {
            m_hat: 0.0,
            d_hat: 0.0,
            m_bound: 0.0,
            d_bound: 0.0,
            lambda: 1.0,
            kd: 500.0,
            eta: 0.0,
            switching: Switching::Sign,
        };
        // (2) SMC: m̂ = 0.6m, m̃ = 0.5m, d̂ = 1.5d, d̃ = 0.5d, η = 0.1, K_d = 200, φ = 0.1
        let smc = |sw| SisoSlidingMode {
            m_hat: 0.6 * m,
            d_hat: 1.5 * d,
            m_bound: 0.5 * m,
            d_bound: 0.5 * d,
            lambda: 1.0,
            kd: 200.0,
            eta: 0.1,
            switching: sw,
        };
        let rows = [
            (example_4_5(&pd), [0.32638, 0.32638, 0.474899, 500.0, 237.449]),
            (example_4_5(&smc(Switching::Saturation(0.1))), [0.310031, 0.0572884, 0.0938244, 420.1, 205.313]),
            (example_4_5(&smc(Switching::Tanh(0.1))), [0.310033, 0.0671326, 0.105448, 420.1, 208.816]),
        ];
        // the spec's results: ±1 %
        for (got, e) in rows {
            for i in 0..5 {
                assert!((got[i] / e[i] - 1.0).abs() <= 0.01, "[{i}] {} vs {}", got[i], e[i]);
            }
        }
    }

    /// The NPS AUV II linear steering and diving models of App. A.4 at U0 = 1.83 m/s, at full
    /// precision (the spec prints A and b to six digits).
    type Linear = (Matrix3<f64>, Vector3<f64>);

    fn nps_models() -> (Linear, Linear) {
        let (rho, l, u0, w): (f64, f64, f64, f64) = (1025.0, 5.3, 1.83, 53400.0);
        let (m, iz, iy, zg) = (w / 9.81, 13587.0, 13587.0, 0.061);
        let r = |k: i32| 0.5 * rho * l.powi(k);
        let ms = vesselsim_core::nalgebra::Matrix2::new(
            m - r(3) * -0.055,
            -r(4) * 0.0012,
            -r(4) * 0.0012,
            iz - r(5) * -0.0034,
        );
        let ns = vesselsim_core::nalgebra::Matrix2::new(
            r(2) * -0.1 * u0,
            r(3) * 0.03 * u0 - m * u0,
            r(3) * -0.0074 * u0,
            r(4) * -0.016 * u0,
        );
        let bs = vesselsim_core::nalgebra::Vector2::new(r(2) * 0.027, r(3) * -0.013) * (u0 * u0);
        let msi = ms.try_inverse().unwrap();
        let (an, bn) = (msi * ns, msi * bs);
        let steer = (
            Matrix3::new(an[(0, 0)], an[(0, 1)], 0.0, an[(1, 0)], an[(1, 1)], 0.0, 0.0, 1.0, 0.0),
            Vector3::new(bn[0], bn[1], 0.0),
        );
        let mqd = iy - r(5) * -0.017;
        let (mq, md) = (r(4) * -0.068 * u0, r(3) * -0.041 * u0 * u0);
        let dive = (
            Matrix3::new(mq / mqd, -zg * w / mqd, 0.0, 1.0, 0.0, 0.0, 0.0, -u0, 0.0),
            Vector3::new(md / mqd, 0.0, 0.0),
        );
        (steer, dive)
    }

    #[test]
    fn sims_designs_of_the_nps_auv() {
        // steering [v, r, ψ] at U0 = 1.83 m/s (A = [[−0.276105, −0.628116, 0], [−0.0559178,
        // −0.581835, 0], [0, 1, 0]], b = [0.127171, −0.156177, 0]), poles {0, −0.4, −0.5}:
        // k = [0.464584, 0.108992, 0], h = [0.0425912, 0.857968, 0.511934], hᵀb = −0.128578
        let ((a, b), (ad, bd)) = nps_models();
        qs(a[(0, 0)], -0.276105, 6);
        qs(a[(1, 1)], -0.581835, 6);
        qs(b[1], -0.156177, 6);
        qs(ad[(0, 0)], -1.00599, 6);
        qs(bd[0], -0.209432, 6);
        let (k, h, hb) = sims_design(&a, &b, -0.4, -0.5).unwrap();
        qs(k[0], 0.464584, 6);
        qs(k[1], 0.108992, 6);
        assert!(k[2].abs() < 1e-12);
        for (v, e) in h.iter().zip([0.0425912, 0.857968, 0.511934]) {
            qs(*v, e, 6);
        }
        qs(hb, -0.128578, 6);
        assert!((h.transpose() * (a - b * k.transpose())).norm() < 1e-14);
        // pitch/depth [q, θ, z], poles {0, −0.5, −0.6}: k = [−0.448878, −1.12151, 0],
        // h = [−0.66862, −0.735482, 0.10961], hᵀb = 0.140031
        let (k, h, hb) = sims_design(&ad, &bd, -0.5, -0.6).unwrap();
        qs(k[0], -0.448878, 6);
        qs(k[1], -1.12151, 6);
        for (v, e) in h.iter().zip([-0.66862, -0.735482, 0.10961]) {
            qs(*v, e, if e == 0.10961 { 5 } else { 6 });
        }
        qs(hb, 0.140031, 6);
        let a = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        assert!(sims_design(&a, &Vector3::new(1.0, 0.0, 0.0), -1.0, -2.0).is_err(), "not controllable");
    }

    #[test]
    fn sims_heading_control_of_the_nps_auv() {
        // §5.2 simulation: reference ψ̈_d + 2ζω_nψ̇_d + ω_n²ψ_d = ω_n²ψ_c (ζ 0.8, ω_n 0.1, ψ_c 20°),
        // x_d = [0, r_d, ψ_d], ẋ_d = [0, ṙ_d, r_d]; h = 0.1 (RK4, control held), φ = 0.1, η = 0.1,
        // tanh, rudder limit 20°, disturbance ṙ += 0.002 sin(0.1t):
        // ψ(50, 100, 200) = 20.136°, 19.936°, 20.135°; max|ψ − ψ_d| 0.394°; max|δ| 2.21° (±5 %)
        let ((a, b), _) = nps_models();
        let (k, h, hb) = sims_design(&a, &b, -0.4, -0.5).unwrap();
        let d = std::f64::consts::PI / 180.0;
        let (zeta, wn, psi_c, dt) = (0.8, 0.1, 20.0 * d, 0.1);
        let mut x = Vector3::zeros();
        let (mut psi_d, mut r_d) = (0.0, 0.0);
        let (mut max_err, mut max_delta) = (0.0f64, 0.0f64);
        let mut at = Vec::new();
        for n in 0..2000 {
            let t = n as f64 * dt;
            let rd_dot = wn * wn * (psi_c - psi_d) - 2.0 * zeta * wn * r_d;
            let xd = Vector3::new(0.0, r_d, psi_d);
            let xd_dot = Vector3::new(0.0, rd_dot, r_d);
            let (u, _) = sims_control(&k, &h, hb, &x, &xd, &xd_dot, &Vector3::zeros(), 0.1, Switching::Tanh(0.1));
            let delta = u.clamp(-20.0 * d, 20.0 * d);
            max_err = max_err.max((x[2] - psi_d).abs());
            max_delta = max_delta.max(delta.abs());
            let f = |s: f64, x: Vector3<f64>| a * x + b * delta + Vector3::new(0.0, 0.002 * (0.1 * s).sin(), 0.0);
            let k1 = f(t, x);
            let k2 = f(t + dt / 2.0, x + k1 * (dt / 2.0));
            let k3 = f(t + dt / 2.0, x + k2 * (dt / 2.0));
            let k4 = f(t + dt, x + k3 * dt);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            // the reference model, RK4 with ψ_c constant
            let g = |p: f64, r: f64| (r, wn * wn * (psi_c - p) - 2.0 * zeta * wn * r);
            let (a1, b1) = g(psi_d, r_d);
            let (a2, b2) = g(psi_d + dt / 2.0 * a1, r_d + dt / 2.0 * b1);
            let (a3, b3) = g(psi_d + dt / 2.0 * a2, r_d + dt / 2.0 * b2);
            let (a4, b4) = g(psi_d + dt * a3, r_d + dt * b3);
            psi_d += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            r_d += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
            at.push(((n + 1) as f64 * dt, x[2]));
        }
        let psi_at = |t: f64| at.iter().find(|(tt, _)| (*tt - t).abs() < 1e-9).unwrap().1 / d;
        let within = |v: f64, e: f64| (v / e - 1.0).abs() <= 0.05;
        assert!(within(psi_at(50.0), 20.136) && within(psi_at(100.0), 19.936) && within(psi_at(200.0), 20.135));
        assert!(within(max_err / d, 0.394) && within(max_delta / d, 2.21), "{} {}", max_err / d, max_delta / d);
    }
}

/// The integral sliding-mode heading autopilot (control.md §5.3; MSS `integralSMCheading`,
/// Fossen 2021 eq. 16.479) on the Norrbin model T ṙ + n₃r³ + n₁r = Kδ + d_r:
/// σ = r̃ + 2λψ̃ + λ²z, r_r = r_d − 2λψ̃ − λ²z, ṙ_r = ṙ_d − 2λr̃ − λ²ψ̃,
/// δ = (T̂ṙ_r + (n̂₃r² + n̂₁)r_r − K_dσ − K_σ sat(σ/φ_b))/K̂, then z ← z + hψ̃ (Euler).
/// K_σ = 0 is a PID; K_σ > 0 adds the sliding term.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IntegralSmcHeading {
    /// Model estimates K̂ (1/s), T̂ (s), n̂₃, n̂₁.
    pub k_hat: f64,
    /// T̂.
    pub t_hat: f64,
    /// n̂₃ (s²).
    pub n3_hat: f64,
    /// n̂₁.
    pub n1_hat: f64,
    /// λ (rad/s).
    pub lambda: f64,
    /// K_d.
    pub kd: f64,
    /// K_σ.
    pub k_sigma: f64,
    /// Boundary layer φ_b.
    pub phi_b: f64,
    /// ∫ψ̃ (rad·s).
    pub z: f64,
}

impl IntegralSmcHeading {
    /// δ (rad) and σ for heading ψ, yaw rate r and the reference (ψ_d, r_d, ṙ_d), with the step h
    /// (s) for the integral.
    pub fn control(&mut self, psi: f64, r: f64, psi_d: f64, r_d: f64, r_d_dot: f64, h: f64) -> (f64, f64) {
        let e = vesselsim_core::angle::ssa(psi - psi_d);
        let er = r - r_d;
        let l = self.lambda;
        let sigma = er + 2.0 * l * e + l * l * self.z;
        let r_r = r_d - 2.0 * l * e - l * l * self.z;
        let r_r_dot = r_d_dot - 2.0 * l * er - l * l * e;
        let delta = (self.t_hat * r_r_dot + (self.n3_hat * r * r + self.n1_hat) * r_r
            - self.kd * sigma
            - self.k_sigma * (sigma / self.phi_b).clamp(-1.0, 1.0))
            / self.k_hat;
        self.z += h * e;
        (delta, sigma)
    }
}

#[cfg(test)]
mod integral_smc_tests {
    use super::*;

    #[test]
    fn zeefakkel_exsmc() {
        // §5.3 (MSS exSMC): Norrbin Zeefakkel at U = 4 (K 0.37, T 33, n3 0.4, n1 1), rudder
        // |δ| ≤ 30°, δ̇ = sat(δ_c − δ) ≤ 10°/s, unknown bias d_r = 0.37·1°; T̂ 30, K̂ 0.3, K_σ 0.1,
        // φ_b 0.001, λ 0.1; reference (s + 0.1)³ to ψ_ref = 10°, −10° after 100 s, 20° after 200 s;
        // h = 0.05, 6000 steps, Euler throughout. Spec: ψ(100, 200, 300) = 9.97277°, −9.9453°,
        // 19.9179° (ψ_d to 1e-4°), max|ψ − ψ_d| = 0.0149°, final rudder −1.030°, max|δ| = 6.20°
        let d = std::f64::consts::PI / 180.0;
        let (k, t, n3, n1, dr) = (0.37, 33.0, 0.4, 1.0, 0.37 * d);
        let mut c = IntegralSmcHeading {
            k_hat: 0.3,
            t_hat: 30.0,
            n3_hat: n3,
            n1_hat: n1,
            lambda: 0.1,
            kd: 0.0,
            k_sigma: 0.1,
            phi_b: 0.001,
            z: 0.0,
        };
        let (h, w) = (0.05, 0.1);
        let (mut psi, mut r, mut delta): (f64, f64, f64) = (0.0, 0.0, 0.0);
        let (mut psi_d, mut r_d, mut a_d): (f64, f64, f64) = (0.0, 0.0, 0.0);
        let (mut max_err, mut max_delta) = (0.0f64, 0.0f64);
        let mut at = Vec::new();
        for kk in 0..6000 {
            let t_now = kk as f64 * h;
            let psi_ref = if t_now > 200.0 {
                20.0 * d
            } else if t_now > 100.0 {
                -10.0 * d
            } else {
                10.0 * d
            };
            let (delta_c, _) = c.control(psi, r, psi_d, r_d, a_d, h);
            let delta_c = delta_c.clamp(-30.0 * d, 30.0 * d);
            max_err = max_err.max((psi - psi_d).abs());
            max_delta = max_delta.max(delta.abs());
            // plant (Euler)
            let r_dot = (k * delta + dr - n3 * r * r * r - n1 * r) / t;
            let delta_dot = (delta_c - delta).clamp(-10.0 * d, 10.0 * d);
            psi += h * r;
            r += h * r_dot;
            delta += h * delta_dot;
            // reference (s + ω)³ (Euler)
            let j_d = w * w * w * (psi_ref - psi_d) - 3.0 * w * w * r_d - 3.0 * w * a_d;
            psi_d += h * r_d;
            r_d += h * a_d;
            a_d += h * j_d;
            at.push(((kk + 1) as f64 * h, psi, psi_d));
        }
        use vesselsim_core::test_support::quoted;
        for (tt, e) in [(100.0, "9.97277"), (200.0, "-9.9453"), (300.0, "19.9179")] {
            let (_, p, pd) = *at.iter().find(|(x, _, _)| (*x - tt).abs() < 1e-9).unwrap();
            quoted(p / d, e);
            assert!((p - pd).abs() / d < 1e-4, "t {tt}: ψ − ψ_d = {} deg", (p - pd) / d);
        }
        quoted(max_err / d, "0.0149");
        quoted(delta / d, "-1.030");
        quoted(max_delta / d, "6.20");
    }
}

/// [`IntegralSmcHeading`] as a controller: a third-order reference model (s + ω)³ from the
/// present heading to the set-point `psi_ref`, the law, and the rudder limit; the reference and
/// the integral advance by Euler once per step (the MSS order).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SmcHeadingAutopilot {
    /// The law and its integral state.
    pub smc: IntegralSmcHeading,
    /// Set-point ψ_ref (rad).
    pub psi_ref: f64,
    /// Reference-model bandwidth ω (rad/s).
    pub omega_ref: f64,
    /// Rudder limit (rad).
    pub delta_max: f64,
    /// Input index of the rudder command.
    pub channel: usize,
    reference: Option<[f64; 3]>,
    last_sigma: f64,
}

impl SmcHeadingAutopilot {
    /// The autopilot; errors unless K̂, T̂, λ, φ_b, ω and the rudder limit are positive and the
    /// gains are finite and ≥ 0.
    pub fn new(smc: IntegralSmcHeading, psi_ref: f64, omega_ref: f64, delta_max: f64) -> ControlResult<Self> {
        for (name, v) in [
            ("k_hat", smc.k_hat),
            ("t_hat", smc.t_hat),
            ("lambda", smc.lambda),
            ("phi_b", smc.phi_b),
            ("omega_ref", omega_ref),
            ("delta_max", delta_max),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(ControlError::param(name, format!("{name} = {v}: must be > 0")));
            }
        }
        for (name, v) in [("kd", smc.kd), ("k_sigma", smc.k_sigma), ("n3_hat", smc.n3_hat), ("n1_hat", smc.n1_hat)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(ControlError::param(name, format!("{name} = {v}: must be >= 0")));
            }
        }
        if !psi_ref.is_finite() {
            return Err(ControlError::param("psi_ref", format!("psi_ref = {psi_ref}: must be finite")));
        }
        Ok(SmcHeadingAutopilot { smc, psi_ref, omega_ref, delta_max, channel: 0, reference: None, last_sigma: 0.0 })
    }
}

impl vesselsim_core::controller::Controller for SmcHeadingAutopilot {
    vesselsim_core::saved_as!(SmcHeadingAutopilot);

    fn name(&self) -> &'static str {
        "heading_smc"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &vesselsim_core::controller::Observation, u: &mut [f64]) {
        let (psi, r) = (obs.eta[5], obs.nu[5]);
        let [psi_d, r_d, a_d] = *self.reference.get_or_insert([psi, 0.0, 0.0]);
        let (delta, sigma) = self.smc.control(psi, r, psi_d, r_d, a_d, dt);
        if let Some(o) = u.get_mut(self.channel) {
            *o = delta.clamp(-self.delta_max, self.delta_max);
        }
        self.last_sigma = sigma;
        // the reference (s + ω)³, Euler, towards the set-point by the shortest turn
        let w = self.omega_ref;
        let target = psi_d + vesselsim_core::angle::ssa(self.psi_ref - psi_d);
        let jerk = w * w * w * (target - psi_d) - 3.0 * w * w * r_d - 3.0 * w * a_d;
        self.reference = Some([psi_d + dt * r_d, r_d + dt * a_d, a_d + dt * jerk]);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        // the reference model's heading and rate: NaN until its first step
        let [p, r, _] = self.reference.unwrap_or([f64::NAN; 3]);
        out.push(("heading_smc.psi_d".into(), p));
        out.push(("heading_smc.r_d".into(), r));
        out.push(("heading_smc.sigma".into(), self.last_sigma));
        out.push(("heading_smc.integral".into(), self.smc.z));
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference { heading: Some(self.psi_ref), ..Default::default() }
    }

    fn boxed_clone(&self) -> Box<dyn vesselsim_core::controller::Controller> {
        Box::new(self.clone())
    }
}

/// Forward-speed sliding-mode control (§7.1, Fossen 1994 Example 4.6, eqs. 4.191–4.193) of
/// (m − X_u̇)u̇ + ½ρC_DA|u|u = X_|n|n |n|n: with ũ = u − u_d,
/// |n|n = [(m − X_u̇)u̇_d + d̂|u|u − (m − X_u̇)η tanh(ũ/φ)]/X_|n|n and n = sgn(|n|n)√||n|n||.
/// `mass` is m − X_u̇ (kg), `drag_hat` the estimate of ½ρC_DA (kg/m), `x_nn` X_|n|n (N s²).
#[allow(clippy::too_many_arguments)]
pub fn speed_smc_shaft(mass: f64, drag_hat: f64, x_nn: f64, eta: f64, phi: f64, u: f64, u_d: f64, u_d_dot: f64) -> f64 {
    let nn = (mass * u_d_dot + drag_hat * u.abs() * u - mass * eta * ((u - u_d) / phi).tanh()) / x_nn;
    nn.signum() * nn.abs().sqrt()
}

#[cfg(test)]
mod speed_tests {
    use super::*;

    #[test]
    fn example_4_6_speed_control() {
        // §7.1: m − X_u̇ = 6000 kg, ½ρC_DA estimated 120 kg/m (true 156), X_|n|n = 0.05 N s²,
        // η = φ = 0.1, u_d from a first-order reference (ω = 0.2) from 1 to 2 m/s, RK4 h = 0.1,
        // control held, 200 s: u = 1.97613, ũ = −0.02387 (prediction −0.02448), n = 110.38 rad/s
        let (m, d_true, d_hat, x_nn, eta, phi, h) = (6000.0, 156.0, 120.0, 0.05, 0.1, 0.1, 0.1);
        let (mut u, mut u_d): (f64, f64) = (1.0, 1.0);
        let mut n = 0.0;
        for _ in 0..2000 {
            let u_d_dot = 0.2 * (2.0 - u_d);
            n = speed_smc_shaft(m, d_hat, x_nn, eta, phi, u, u_d, u_d_dot);
            let thrust = x_nn * n.abs() * n;
            let f = |v: f64| (thrust - d_true * v.abs() * v) / m;
            let k1 = f(u);
            let k2 = f(u + h / 2.0 * k1);
            let k3 = f(u + h / 2.0 * k2);
            let k4 = f(u + h * k3);
            u += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            u_d += h * u_d_dot;
        }
        use vesselsim_core::test_support::quoted;
        quoted(u, "1.97613");
        quoted(u - u_d, "-0.02387");
        quoted(n, "110.38");
        // the steady error of ũ̇ = −η tanh(ũ/φ) + (d̂ − d)u²/(m − X_u̇) at the final speed
        // (the spec's −0.02448 is this at u = 2)
        let predicted = phi * ((d_hat - d_true) * u * u / (eta * m)).atanh();
        assert!((u - u_d - predicted).abs() < 1e-6, "{} vs {predicted}", u - u_d);
        quoted(phi * ((d_hat - d_true) * 4.0 / (eta * m)).atanh(), "-0.02448");
    }
}
