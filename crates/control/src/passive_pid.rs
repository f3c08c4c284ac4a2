//! The SISO PID with limited integral and derivative action in its passivity form (control.md
//! §2.1; Fossen 1994 eq. 4.99), its frequency response, and its Tustin discretisation as a
//! direct-form-II-transposed biquad.

use crate::error::{ControlError, ControlResult};

/// h(s) = K_p β (1 + T_i s)/(1 + β T_i s) · (1 + T_d s)/(1 + α T_d s), K_p > 0, T_i > T_d > 0,
/// 0 < α < 1, β > 1: DC gain K_p β (finite integral action), high-frequency gain K_p/α (limited
/// derivative action), phase inside (−90°, 90°), so Re h(jω) > 0 for every ω — strictly passive,
/// which with a collocated passive plant gives closed-loop L₂ stability (book §4.3.3).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PassivePid {
    /// K_p.
    pub kp: f64,
    /// T_i (s).
    pub ti: f64,
    /// T_d (s).
    pub td: f64,
    /// α (limits the derivative action).
    pub alpha: f64,
    /// β (limits the integral action).
    pub beta: f64,
}

impl PassivePid {
    /// The controller; errors name the violated condition of eq. 4.99.
    pub fn new(kp: f64, ti: f64, td: f64, alpha: f64, beta: f64) -> ControlResult<Self> {
        let bad = |k: &str, m: &str| Err(ControlError::param(k, m.to_string()));
        if !(kp > 0.0 && kp.is_finite()) {
            return bad("kp", "must be > 0");
        }
        if !(td > 0.0 && ti > td && ti.is_finite()) {
            return bad("ti", "need T_i > T_d > 0");
        }
        if !(alpha > 0.0 && alpha < 1.0) {
            return bad("alpha", "need 0 < alpha < 1");
        }
        if !(beta > 1.0 && beta.is_finite()) {
            return bad("beta", "need beta > 1");
        }
        Ok(PassivePid { kp, ti, td, alpha, beta })
    }

    /// Numerator [n₂, n₁, n₀] = K_p β [T_i T_d, T_i + T_d, 1] and denominator [d₂, d₁, d₀] =
    /// [β α T_i T_d, β T_i + α T_d, 1] in descending powers of s.
    pub fn polynomials(&self) -> ([f64; 3], [f64; 3]) {
        let PassivePid { kp, ti, td, alpha, beta } = *self;
        ([kp * beta * ti * td, kp * beta * (ti + td), kp * beta], [beta * alpha * ti * td, beta * ti + alpha * td, 1.0])
    }

    /// h(jω) as (real, imaginary).
    pub fn response(&self, omega: f64) -> (f64, f64) {
        let (n, d) = self.polynomials();
        let w2 = omega * omega;
        let (nr, ni) = (n[2] - n[0] * w2, n[1] * omega);
        let (dr, di) = (d[2] - d[0] * w2, d[1] * omega);
        let den = dr * dr + di * di;
        ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den)
    }

    /// The Tustin discretisation s ← (2/h)(z − 1)/(z + 1): the biquad
    /// (b₀ + b₁z⁻¹ + b₂z⁻²)/(1 + a₁z⁻¹ + a₂z⁻²).
    pub fn tustin(&self, h: f64) -> Biquad {
        let (n, d) = self.polynomials();
        let c = 2.0 / h;
        let expand = |p: [f64; 3]| {
            [p[0] * c * c + p[1] * c + p[2], 2.0 * p[2] - 2.0 * p[0] * c * c, p[0] * c * c - p[1] * c + p[2]]
        };
        let (b, a) = (expand(n), expand(d));
        Biquad { b: [b[0] / a[0], b[1] / a[0], b[2] / a[0]], a: [1.0, a[1] / a[0], a[2] / a[0]], state: [0.0; 2] }
    }
}

/// A second-order filter in direct form II transposed.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Biquad {
    /// Numerator b₀, b₁, b₂.
    pub b: [f64; 3],
    /// Denominator 1, a₁, a₂.
    pub a: [f64; 3],
    state: [f64; 2],
}

impl Biquad {
    /// The next output for input x.
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[1] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[2] * y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vesselsim_core::test_support::quoted;

    /// control.md §2.1: K_p = 1, T_i = 10, T_d = 2, α = 0.1, β = 20.
    fn pid() -> PassivePid {
        PassivePid::new(1.0, 10.0, 2.0, 0.1, 20.0).unwrap()
    }

    #[test]
    fn polynomials_and_frequency_response() {
        let (n, d) = pid().polynomials();
        assert_eq!(n, [400.0, 240.0, 20.0]);
        assert!((d[0] - 40.0).abs() < 1e-12 && (d[1] - 200.2).abs() < 1e-12 && d[2] == 1.0);
        // |h|, phase (deg), Re h at the spec's frequencies
        let rows = [
            (0.001, "19.6126", "-10.634", Some("19.2758")),
            (0.01, "8.99066", "-56.693", Some("4.93697")),
            (0.1, "1.44013", "-31.973", Some("1.22166")),
            (1.0, "2.20355", "46.701", Some("1.51121")),
            (10.0, "8.95589", "23.158", None),
            (100.0, "9.98765", "2.52", None),
        ];
        for (w, mag, phase, re) in rows {
            let (r, i) = pid().response(w);
            quoted(r.hypot(i), mag);
            quoted(i.atan2(r).to_degrees(), phase);
            if let Some(re) = re {
                quoted(r, re);
            }
        }
        // strictly passive: Re h(jω) > 0 and |phase| < 90° over six decades
        for k in 0..=600 {
            let (r, i) = pid().response(10f64.powf(-4.0 + k as f64 / 100.0));
            assert!(r > 0.0 && i.atan2(r).abs() < std::f64::consts::FRAC_PI_2, "{k}");
        }
        assert!(PassivePid::new(1.0, 1.0, 2.0, 0.1, 20.0).is_err(), "T_i > T_d");
        assert!(PassivePid::new(1.0, 10.0, 2.0, 1.5, 20.0).is_err(), "alpha < 1");
    }

    #[test]
    fn tustin_biquad_and_its_step_response() {
        let mut f = pid().tustin(0.1);
        for (v, q) in f.b.iter().zip(["8.23894", "-15.994", "7.75906"]) {
            quoted(*v, q);
        }
        quoted(f.a[1], "-1.5995");
        quoted(f.a[2], "0.5997");
        for q in ["8.23894", "5.42312", "3.73739", "2.72971", "2.12886", "1.77210"] {
            quoted(f.step(1.0), q);
        }
    }
}
