//! Reference models (pre-filters; control.md §1, Fossen 1994 eq. 4.63): second and third order,
//! exactly discretised (ZOH) when unsaturated, or stepped by Euler in the MSS order with velocity
//! limits and nonlinear damping.

use vesselsim_core::nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// η̈_d + 2ζω η̇_d + ω² η_d = ω² η_c, with optional nonlinear damping −δ|η̇_d|η̇_d and velocity
/// limit |η̇_d| ≤ v_max (§1.1–1.2). State [η_d, η̇_d].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SecondOrderReference {
    /// ω_n (rad/s).
    pub omega: f64,
    /// ζ.
    pub zeta: f64,
    /// Nonlinear damping δ ≥ 0 (Euler steps only).
    pub damping: f64,
    /// Velocity limit (Euler steps only); `None`: unlimited.
    pub v_max: Option<f64>,
    /// [η_d, η̇_d].
    pub state: [f64; 2],
}

impl SecondOrderReference {
    /// (Φ, Γ) of the exact ZOH discretisation with step h.
    pub fn zoh(&self, h: f64) -> (Matrix2<f64>, Vector2<f64>) {
        let (w, z) = (self.omega, self.zeta);
        let mut big = vesselsim_core::nalgebra::DMatrix::zeros(3, 3);
        big[(0, 1)] = h;
        big[(1, 0)] = -w * w * h;
        big[(1, 1)] = -2.0 * z * w * h;
        big[(1, 2)] = w * w * h;
        let e = big.exp();
        (Matrix2::new(e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]), Vector2::new(e[(0, 2)], e[(1, 2)]))
    }

    /// One exact step of h towards η_c (no limits).
    pub fn step_exact(&mut self, eta_c: f64, h: f64) {
        let (phi, gamma) = self.zoh(h);
        let x = phi * Vector2::from(self.state) + gamma * eta_c;
        self.state = [x[0], x[1]];
    }

    /// One Euler step in the MSS order (the position uses the old velocity), then the limit.
    pub fn step_euler(&mut self, eta_c: f64, h: f64) {
        let [x, v] = self.state;
        let (w, z) = (self.omega, self.zeta);
        let acc = w * w * (eta_c - x) - 2.0 * z * w * v - self.damping * v.abs() * v;
        let mut v1 = v + h * acc;
        if let Some(m) = self.v_max {
            v1 = v1.clamp(-m, m);
        }
        self.state = [x + h * v, v1];
    }
}

/// η_d/η_c = ω³/((s + ω)(s² + 2ζωs + ω²)) (§1.3). State [η_d, η̇_d, η̈_d].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ThirdOrderReference {
    /// ω_n (rad/s).
    pub omega: f64,
    /// ζ.
    pub zeta: f64,
    /// Velocity limit (Euler steps only).
    pub v_max: Option<f64>,
    /// [η_d, η̇_d, η̈_d].
    pub state: [f64; 3],
}

impl ThirdOrderReference {
    /// One exact ZOH step of h.
    pub fn step_exact(&mut self, eta_c: f64, h: f64) {
        let (w, z) = (self.omega, self.zeta);
        let a = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -w * w * w, -(2.0 * z + 1.0) * w * w, -(2.0 * z + 1.0) * w);
        let mut big = vesselsim_core::nalgebra::DMatrix::zeros(4, 4);
        for i in 0..3 {
            for j in 0..3 {
                big[(i, j)] = a[(i, j)] * h;
            }
        }
        big[(2, 3)] = w * w * w * h;
        let e = big.exp();
        let phi = Matrix3::from_fn(|i, j| e[(i, j)]);
        let gamma = Vector3::new(e[(0, 3)], e[(1, 3)], e[(2, 3)]);
        let x = phi * Vector3::from(self.state) + gamma * eta_c;
        self.state = [x[0], x[1], x[2]];
    }

    /// One Euler step in the MSS order, then the velocity limit.
    pub fn step_euler(&mut self, eta_c: f64, h: f64) {
        let [x, v, a] = self.state;
        let (w, z) = (self.omega, self.zeta);
        let jerk = -w * w * w * (x - eta_c) - (2.0 * z + 1.0) * w * w * v - (2.0 * z + 1.0) * w * a;
        let mut v1 = v + h * a;
        if let Some(m) = self.v_max {
            v1 = v1.clamp(-m, m);
        }
        self.state = [x + h * v, v1, a + h * jerk];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qs(v: f64, e: f64, sig: i32) {
        let unit = 10f64.powi(e.abs().log10().floor() as i32 - (sig - 1));
        assert!((v - e).abs() <= 0.5 * unit * (1.0 + 1e-9), "{v} vs {e}");
    }

    fn second(damping: f64, v_max: Option<f64>) -> SecondOrderReference {
        SecondOrderReference { omega: 1.0, zeta: 1.0, damping, v_max, state: [0.0, 0.0] }
    }

    #[test]
    fn second_order_exact_and_euler() {
        // 1. exact ZOH, ω = ζ = 1, h = 0.1: Φ = [[0.995321, 0.0904837], [−0.0904837, 0.814354]],
        // Γ = [0.00467884, 0.0904837]; step 10 from rest: η_d = 10[1 − (1 + t)e^{−t}] to 1e-9
        let mut r = second(0.0, None);
        let (phi, gamma) = r.zoh(0.1);
        for (v, e) in
            [(phi[(0, 0)], 0.995321), (phi[(0, 1)], 0.0904837), (phi[(1, 0)], -0.0904837), (phi[(1, 1)], 0.814354)]
        {
            qs(v, e, 6);
        }
        qs(gamma[0], 0.00467884, 6);
        qs(gamma[1], 0.0904837, 6);
        for k in 1..=100 {
            r.step_exact(10.0, 0.1);
            let t = k as f64 * 0.1;
            let exact = 10.0 * (1.0 - (1.0 + t) * (-t).exp());
            assert!((r.state[0] - exact).abs() < 1e-9, "t {t}");
            if k == 10 {
                qs(r.state[0], 2.64241, 6);
                qs(r.state[1], 3.67879, 6);
            }
        }
        // 2. Euler h = 0.1 with v_max = 1: x(2) = 1.9, v = 1; x(5) = 4.9; x(10) = 9.44465, v =
        // 0.420265; x(15) = 9.99327; first x ≥ 9 at 9.3 s; max|v| = 1
        let run = |mut r: SecondOrderReference| {
            let mut xs = vec![(0.0, r.state)];
            for k in 1..=150 {
                r.step_euler(10.0, 0.1);
                xs.push((k as f64 * 0.1, r.state));
            }
            xs
        };
        let at = |xs: &[(f64, [f64; 2])], t: f64| xs.iter().find(|(tt, _)| (*tt - t).abs() < 1e-9).unwrap().1;
        let sat = run(second(0.0, Some(1.0)));
        assert!((at(&sat, 2.0)[0] - 1.9).abs() < 1e-12 && (at(&sat, 2.0)[1] - 1.0).abs() < 1e-12);
        assert!((at(&sat, 5.0)[0] - 4.9).abs() < 1e-12);
        qs(at(&sat, 10.0)[0], 9.44465, 6);
        qs(at(&sat, 10.0)[1], 0.420265, 6);
        qs(at(&sat, 15.0)[0], 9.99327, 6);
        let first = sat.iter().find(|(_, s)| s[0] >= 9.0).unwrap().0;
        assert!((first - 9.3).abs() < 1e-9 && sat.iter().all(|(_, s)| s[1].abs() <= 1.0));
        // unsaturated Euler: x(2) = 6.08253, x(5) = 9.66214, max v = 3.8742
        let free = run(second(0.0, None));
        qs(at(&free, 2.0)[0], 6.08253, 6);
        qs(at(&free, 5.0)[0], 9.66214, 6);
        qs(free.iter().map(|(_, s)| s[1]).fold(0.0, f64::max), 3.8742, 5);
        // nonlinear damping δ = 1: x(2) = 3.72644, x(5) = 7.67889, x(10) = 9.82714, max v = 2.22732
        let damped = run(second(1.0, None));
        qs(at(&damped, 2.0)[0], 3.72644, 6);
        qs(at(&damped, 5.0)[0], 7.67889, 6);
        qs(at(&damped, 10.0)[0], 9.82714, 6);
        qs(damped.iter().map(|(_, s)| s[1]).fold(0.0, f64::max), 2.22732, 6);
    }

    #[test]
    fn third_order_exact_and_euler() {
        // 3. ω = 0.1, ζ = 1, step 30 deg: exact = 30[1 − e^{−ωt}(1 + ωt + (ωt)²/2)]: 2.40904 (10 s),
        // 17.3043 (30 s), 28.1409 (60 s); MSS Euler h = 0.1: 2.3812, 17.3381, 28.1677, 29.9196 at
        // 10/30/60/100 s, max η̇_d = 0.816099 deg/s; with v_max = 0.5 deg/s: 2.35792, 12.3579,
        // 25.4444, 29.7301
        let mk = |v_max| ThirdOrderReference { omega: 0.1, zeta: 1.0, v_max, state: [0.0; 3] };
        let mut r = mk(None);
        for k in 1..=600 {
            r.step_exact(30.0, 0.1);
            let t = k as f64 * 0.1;
            let wt = 0.1 * t;
            let exact = 30.0 * (1.0 - (-wt).exp() * (1.0 + wt + wt * wt / 2.0));
            assert!((r.state[0] - exact).abs() < 1e-9, "t {t}: {} vs {exact}", r.state[0]);
            for (tt, e) in [(10.0, 2.40904), (30.0, 17.3043), (60.0, 28.1409)] {
                if (t - tt).abs() < 1e-9 {
                    qs(r.state[0], e, 6);
                }
            }
        }
        use vesselsim_core::test_support::quoted;
        for (v_max, rows) in [
            (None, ["2.3812", "17.3381", "28.1677", "29.9196"]),
            (Some(0.5), ["2.35792", "12.3579", "25.4444", "29.7301"]),
        ] {
            let mut r = mk(v_max);
            let mut vmax: f64 = 0.0;
            for k in 1..=1000 {
                r.step_euler(30.0, 0.1);
                vmax = vmax.max(r.state[1]);
                let t = k as f64 * 0.1;
                for (tt, e) in [10.0, 30.0, 60.0, 100.0].iter().zip(rows) {
                    if (t - tt).abs() < 1e-9 {
                        quoted(r.state[0], e);
                    }
                }
            }
            match v_max {
                None => qs(vmax, 0.816099, 6),
                Some(m) => assert!((vmax - m).abs() < 1e-12),
            }
        }
    }
}
