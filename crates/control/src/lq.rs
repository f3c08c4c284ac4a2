//! Linear quadratic control (control.md §4; Fossen 1994 §4.3): the continuous algebraic Riccati
//! equation by the matrix sign function of the Hamiltonian, polished by Newton–Kleinman, with
//! the spec's acceptance checks; the LQ regulator and the approximate LQ tracker; the LQ course
//! autopilot on the Nomoto model.

use crate::error::{ControlError, ControlResult};
use vesselsim_core::nalgebra::DMatrix;

/// The stabilising solution P of AᵀP + PA − PBR⁻¹BᵀP + Q_x = 0 and the gain K = R⁻¹BᵀP.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Lqr {
    /// P = Pᵀ ≥ 0.
    pub p: DMatrix<f64>,
    /// K (m × n): u = −K x.
    pub k: DMatrix<f64>,
    /// ‖AᵀP + PA − PBR⁻¹BᵀP + Q_x‖∞ of the returned P.
    pub residual: f64,
}

/// Solve the Lyapunov equation Acᵀ P + P Ac = −S by the Kronecker form (small n).
fn lyapunov(ac: &DMatrix<f64>, s: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = ac.nrows();
    let act = ac.transpose();
    // vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) (column-major vec)
    let mut big = DMatrix::zeros(n * n, n * n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                // (I ⊗ Aᵀ): block (j, j) = Aᵀ; (Aᵀ ⊗ I): block (i, k) = Aᵀ[i,k] I
                big[(j * n + i, j * n + k)] += act[(i, k)];
                big[(i * n + j, k * n + j)] += act[(i, k)];
            }
        }
    }
    let rhs = DMatrix::from_iterator(n * n, 1, (-s).iter().copied());
    let v = big.lu().solve(&rhs)?;
    let p = DMatrix::from_column_slice(n, n, v.as_slice());
    Some((&p + p.transpose()) * 0.5)
}

fn inf_norm(m: &DMatrix<f64>) -> f64 {
    m.row_iter().map(|r| r.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// The CARE for (A, B, Q_x = CᵀQC, R) (§4.2). Method: the matrix sign function of the Hamiltonian
/// H = [[A, −BR⁻¹Bᵀ], [−Q_x, −Aᵀ]] (scaled Newton iteration), P from its stable invariant
/// subspace, then Newton–Kleinman steps to polish it. Errors unless the result passes the spec's
/// checks: residual ≤ 1e-9 max(1, ‖P‖), P symmetric positive semidefinite, A − BK Hurwitz.
pub fn care(a: &DMatrix<f64>, b: &DMatrix<f64>, qx: &DMatrix<f64>, r: &DMatrix<f64>) -> ControlResult<Lqr> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n || qx.shape() != (n, n) || r.shape() != (b.ncols(), b.ncols()) {
        return Err(ControlError::param("care", "shapes: A n×n, B n×m, Q_x n×n, R m×m"));
    }
    let rinv = r.clone().try_inverse().ok_or_else(|| ControlError::param("care", "R is singular"))?;
    let g = b * &rinv * b.transpose();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-qx));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    // sign(H) by Z ← (cZ + Z⁻¹/c)/2 with determinant scaling c = |det Z|^{-1/(2n)}
    let mut z = h;
    for _ in 0..100 {
        let zi = z
            .clone()
            .try_inverse()
            .ok_or_else(|| ControlError::param("care", "the Hamiltonian has eigenvalues on the imaginary axis"))?;
        let det = z.determinant().abs();
        let c = if det > 0.0 && det.is_finite() { det.powf(-1.0 / (2 * n) as f64) } else { 1.0 };
        let next = (&z * c + zi / c) * 0.5;
        let done = (&next - &z).norm() <= 1e-14 * next.norm();
        z = next;
        if done {
            break;
        }
    }
    // stable subspace: (sign(H) + I) [I; P] = 0 → [W12; W22 + I] P = −[W11 + I; W21]
    let w11 = z.view((0, 0), (n, n)) + DMatrix::identity(n, n);
    let w12 = z.view((0, n), (n, n)).into_owned();
    let w21 = z.view((n, 0), (n, n)).into_owned();
    let w22 = z.view((n, n), (n, n)) + DMatrix::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&w22);
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-w11));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let mut p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|e| ControlError::param("care", format!("stable subspace: {e}")))?;
    p = (&p + p.transpose()) * 0.5;
    // Newton–Kleinman polish
    for _ in 0..20 {
        let k = &rinv * b.transpose() * &p;
        let ac = a - b * &k;
        let s = qx + k.transpose() * r * &k;
        let Some(next) = lyapunov(&ac, &s) else { break };
        let done = (&next - &p).norm() <= 1e-14 * next.norm().max(1e-300);
        p = next;
        if done {
            break;
        }
    }
    let k = &rinv * b.transpose() * &p;
    let res = a.transpose() * &p + &p * a - &p * &g * &p + qx;
    let residual = inf_norm(&res);
    if residual > 1e-9 * inf_norm(&p).max(1.0) {
        return Err(ControlError::param(
            "care",
            format!("CARE residual {residual:e}: (A, B) stabilisable and (A, Q_x) detectable?"),
        ));
    }
    if p.clone().symmetric_eigenvalues().iter().any(|e| *e < -1e-9 * inf_norm(&p).max(1.0)) {
        return Err(ControlError::param("care", "P is not positive semidefinite"));
    }
    if (a - b * &k).complex_eigenvalues().iter().any(|e| e.re >= 0.0) {
        return Err(ControlError::param("care", "A - BK is not Hurwitz"));
    }
    Ok(Lqr { p, k, residual })
}

/// The approximate time-invariant LQ tracker (§4.3): u = G₁x + G₂y_d with G₁ = −R⁻¹BᵀP and
/// G₂ = −R⁻¹Bᵀ(A + BG₁)⁻ᵀCᵀQ.
pub fn lq_tracker(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> ControlResult<(DMatrix<f64>, DMatrix<f64>)> {
    let lqr = care(a, b, &(c.transpose() * q * c), r)?;
    let rinv = r.clone().try_inverse().ok_or_else(|| ControlError::param("care", "R is singular"))?;
    let g1 = -&lqr.k;
    let acl_t_inv =
        (a + b * &g1).transpose().try_inverse().ok_or_else(|| ControlError::param("care", "A + BG1 is singular"))?;
    let g2 = -(rinv * b.transpose() * acl_t_inv * c.transpose() * q);
    Ok((g1, g2))
}

/// The LQ course autopilot on the first-order Nomoto model (§4.4): x = [ψ̃, r], cost
/// ∫(ψ̃² + q₂₂r² + λδ²) dt, δ = −K_p ψ̃ − K_d r with K_p = 1/√λ and
/// K_d = (T/K)[−1/T + √(1/T² + K²/(T²λ)(2√λT/K + q₂₂))].
pub fn nomoto_lq_gains(k: f64, t: f64, lambda: f64, q22: f64) -> (f64, f64) {
    let sl = lambda.sqrt();
    let kd = t / k * (-1.0 / t + (1.0 / (t * t) + k * k / (t * t * lambda) * (2.0 * sl * t / k + q22)).sqrt());
    (1.0 / sl, kd)
}

/// Feed-forward rudder for a turn (§7.4): δ_FF = (T ṙ_d + r_d)/K on the first-order Nomoto model
/// (add δ_LQ = −K_p ψ̃ − K_d r̃ for the combined optimal + feed-forward controller).
pub fn nomoto_feedforward(k: f64, t: f64, r_d: f64, r_d_dot: f64) -> f64 {
    (t * r_d_dot + r_d) / k
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qs(v: f64, e: f64, sig: i32) {
        let unit = 10f64.powi(e.abs().log10().floor() as i32 - (sig - 1));
        assert!((v - e).abs() <= 0.5 * unit * (1.0 + 1e-9), "{v} vs {e}");
    }

    fn m(r: usize, c: usize, v: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(r, c, v)
    }

    #[test]
    fn mass_damper() {
        // Test 1: P = [[1.10755, 0.414214], [0.414214, 0.197368]], P12 = √2 − 1, K = [0.414214,
        // 0.197368], closed-loop eigenvalues −1.09868 ± 0.45509j
        let (a, b, c) = (m(2, 2, &[0.0, 1.0, -1.0, -2.0]), m(2, 1, &[0.0, 1.0]), m(1, 2, &[1.0, 0.0]));
        let l = care(&a, &b, &(c.transpose() * &c), &m(1, 1, &[1.0])).unwrap();
        qs(l.p[(0, 0)], 1.10755, 6);
        assert!((l.p[(0, 1)] - (2f64.sqrt() - 1.0)).abs() < 1e-12 && (l.p[(1, 0)] - l.p[(0, 1)]).abs() < 1e-15);
        qs(l.p[(1, 1)], 0.197368, 6);
        qs(l.k[(0, 0)], 0.414214, 6);
        qs(l.k[(0, 1)], 0.197368, 6);
        assert!(l.residual < 1e-12, "{}", l.residual);
        let e = (&a - &b * &l.k).complex_eigenvalues();
        qs(e[0].re, -1.09868, 6);
        qs(e[0].im.abs(), 0.45509, 5);
        // the tracker: G1 = [−0.414214, −0.197368], G2 = 0.707107, y_ss = 0.5 for y_d = 1
        let (g1, g2) = lq_tracker(&a, &b, &c, &m(1, 1, &[1.0]), &m(1, 1, &[1.0])).unwrap();
        qs(g1[(0, 0)], -0.414214, 6);
        // the spec quotes 0.707107: it is 1/√2
        assert!((g2[(0, 0)] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        let acl = &a + &b * &g1;
        let yss = -(&c * acl.try_inverse().unwrap() * &b * &g2)[(0, 0)];
        assert!((yss - 0.5).abs() < 1e-12, "{yss}");
    }

    #[test]
    fn open_loop_unstable_third_order() {
        // Test 2: P = [[9.34437, 4.39398, 4.23607], [4.39398, 4.18701, 2.28450], [4.23607,
        // 2.28450, 2.91226]], K = [2 + √5, 2.28450, 2.91226]
        let a = m(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 2.0, -1.0, 0.5]);
        let b = m(3, 1, &[0.0, 0.0, 1.0]);
        let l = care(&a, &b, &DMatrix::identity(3, 3), &m(1, 1, &[1.0])).unwrap();
        let e = [[9.34437, 4.39398, 4.23607], [4.39398, 4.18701, 2.28450], [4.23607, 2.28450, 2.91226]];
        for (i, row) in e.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                qs(l.p[(i, j)], *v, 6);
            }
        }
        assert!((l.k[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-10);
        // Newton–Kleinman alone from the stabilising K0 = [20, 20, 10] reaches the same P
        let mut p = DMatrix::zeros(3, 3);
        let mut k = m(1, 3, &[20.0, 20.0, 10.0]);
        for _ in 0..30 {
            let ac = &a - &b * &k;
            p = lyapunov(&ac, &(DMatrix::identity(3, 3) + k.transpose() * &k)).unwrap();
            k = b.transpose() * &p;
        }
        assert!((&p - &l.p).norm() < 1e-10 * l.p.norm());
    }

    #[test]
    fn feedforward_turn_of_the_nomoto_mariner() {
        // §7.4: pure feed-forward with r_d = 0.3(1 − e^{−t/30}) deg/s: max|r − r_d| = 2.2e-4 deg/s
        // (RK4 h = 0.1, rudder held per step), steady rudder 0.3/K = 1.6217 deg
        let (k, t, h) = (0.184992, 107.211, 0.1);
        let d = std::f64::consts::PI / 180.0;
        let rd = |s: f64| 0.3 * d * (1.0 - (-s / 30.0).exp());
        let rd_dot = |s: f64| 0.3 * d / 30.0 * (-s / 30.0).exp();
        let (mut r, mut worst, mut delta) = (0.0f64, 0.0f64, 0.0);
        for n in 0..6000 {
            let s = n as f64 * h;
            delta = nomoto_feedforward(k, t, rd(s), rd_dot(s));
            let f = |r: f64| (k * delta - r) / t;
            let k1 = f(r);
            let k2 = f(r + h / 2.0 * k1);
            let k3 = f(r + h / 2.0 * k2);
            let k4 = f(r + h * k3);
            r += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            worst = worst.max((r - rd(s + h)).abs());
        }
        assert!((worst / d - 2.2e-4).abs() <= 0.05e-4, "max |r − r_d| = {} deg/s", worst / d);
        assert!((delta / d - 1.6217).abs() <= 5e-5, "steady rudder {} deg", delta / d);
    }

    #[test]
    fn nomoto_lq_autopilot() {
        // Mariner K 0.184992, T 107.211, λ 10: K_p 0.316228, K_d 14.4880 s (numeric CARE equal),
        // closed-loop poles −0.0171631 ± 0.0158453j
        let (k, t) = (0.184992, 107.211);
        let (kp, kd) = nomoto_lq_gains(k, t, 10.0, 0.0);
        qs(kp, 0.316228, 6);
        qs(kd, 14.4880, 6);
        let a = m(2, 2, &[0.0, 1.0, 0.0, -1.0 / t]);
        let b = m(2, 1, &[0.0, k / t]);
        let l = care(
            &a,
            &b,
            &DMatrix::from_diagonal(&vesselsim_core::nalgebra::DVector::from_vec(vec![1.0, 0.0])),
            &m(1, 1, &[10.0]),
        )
        .unwrap();
        assert!((l.k[(0, 0)] - kp).abs() < 1e-10 && (l.k[(0, 1)] - kd).abs() < 1e-8 * kd);
        let e = (&a - &b * &l.k).complex_eigenvalues();
        // the spec's −0.0171631 is −0.01716318… cut at six digits, not rounded: within one unit
        // of the last digit
        assert!((e[0].re - -0.0171631).abs() <= 1e-7, "{}", e[0].re);
        qs(e[0].im.abs(), 0.0158453, 6);
        // with a yaw-rate weight the closed form and the CARE still agree
        let (kp2, kd2) = nomoto_lq_gains(k, t, 10.0, 50.0);
        let l2 = care(
            &a,
            &b,
            &DMatrix::from_diagonal(&vesselsim_core::nalgebra::DVector::from_vec(vec![1.0, 50.0])),
            &m(1, 1, &[10.0]),
        )
        .unwrap();
        assert!((l2.k[(0, 0)] - kp2).abs() < 1e-10 && (l2.k[(0, 1)] - kd2).abs() < 1e-8 * kd2);
    }
}

#[cfg(test)]
mod rudder_roll_tests {
    use super::*;
    use vesselsim_core::nalgebra::{Matrix3, Vector3};

    /// The Son & Nomoto container ship's linear sway–roll–yaw model (control.md §11, App. A.6) at
    /// U₀ (m/s), states [v, p, r, φ, ψ]: T M' T⁻¹ ν̇ + (U/L) T N' T⁻¹ ν + (U/L)² T G' T⁻¹ η = (U²/L) T b' δ
    /// with T = diag(1, 1/L, 1/L), L = 175 m.
    fn container(u: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let l = 175.0;
        let m1 = Matrix3::new(0.01497, 0.0003525, -0.0002205, -0.0002205, 0.0000210, 0.0, 0.0003525, 0.0, 0.000875);
        let n1 = Matrix3::new(0.012035, 0.00522, 0.0, -0.000314, 0.0000075, 0.0000692, 0.0038436, -0.000213, 0.00243);
        let g1 = Matrix3::new(0.0, 0.0000704, 0.0, 0.0, 0.0004966, 0.0, 0.0, 0.0001468, 0.0);
        let b1 = Vector3::new(-0.002578, 0.0000855, 0.00126);
        let t = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0 / l, 1.0 / l));
        let ti = Matrix3::from_diagonal(&Vector3::new(1.0, l, l));
        let m = t * m1 * ti;
        let n = t * n1 * ti * (u / l);
        let g = t * g1 * ti * (u / l).powi(2);
        let b = t * b1 * (u * u / l);
        let mi = m.try_inverse().unwrap();
        let (an, ag, bn) = (-(mi * n), -(mi * g), mi * b);
        let mut a = DMatrix::zeros(5, 5);
        for i in 0..3 {
            for j in 0..3 {
                a[(i, j)] = an[(i, j)];
            }
            a[(i, 3)] = ag[(i, 1)]; // the roll-angle column of G' (y has none, ψ none)
        }
        a[(3, 1)] = 1.0;
        a[(4, 2)] = 1.0;
        (a, DMatrix::from_column_slice(5, 1, &[bn[0], bn[1], bn[2], 0.0, 0.0]))
    }

    /// ω and ζ of the complex pair with the larger frequency.
    fn roll_mode(a: &DMatrix<f64>) -> (f64, f64) {
        let e = a.complex_eigenvalues();
        let c = e.iter().filter(|c| c.im.abs() > 1e-9).max_by(|x, y| x.norm().total_cmp(&y.norm())).unwrap();
        (c.norm(), -c.re / c.norm())
    }

    #[test]
    fn rudder_roll_stabilisation_design() {
        // §11 at U0 = 7.3 m/s: A[0][0] = −0.0406341, A[1][1] = −0.132579, b = [−0.0599881,
        // 0.00348533, 0.00264381, 0, 0]; LQ tracker with C = [p, r, φ, ψ], Q = diag(1e4, 1e3, 10, 1),
        // R = 5: G1 = [0.163149, −16.1193, −6.7655, −1.16444, −0.447214], G2 = [0, 0, 0, 0.447214];
        // roll mode ω 0.196668, ζ 0.359795 open loop → ω 0.193014, ζ 0.518841 closed loop
        let (a, b) = container(7.3);
        let rel = |v: f64, e: f64| (v / e - 1.0).abs() <= 5e-6;
        assert!(rel(a[(0, 0)], -0.0406341) && rel(a[(1, 1)], -0.132579) && rel(a[(2, 1)], 0.0146696), "{a}");
        assert!(rel(b[0], -0.0599881) && rel(b[1], 0.00348533) && rel(b[2], 0.00264381), "{b}");
        let c = DMatrix::from_fn(4, 5, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        let q = DMatrix::from_diagonal(&vesselsim_core::nalgebra::DVector::from_vec(vec![1e4, 1e3, 10.0, 1.0]));
        let (g1, g2) = lq_tracker(&a, &b, &c, &q, &DMatrix::from_element(1, 1, 5.0)).unwrap();
        for (j, e) in [0.163149, -16.1193, -6.7655, -1.16444, -0.447214].iter().enumerate() {
            assert!((g1[(0, j)] / e - 1.0).abs() <= 1e-5, "G1[{j}] {} vs {e}", g1[(0, j)]);
        }
        assert!(g2.iter().take(3).all(|v| v.abs() < 1e-9) && (g2[(0, 3)] / 0.447214 - 1.0).abs() <= 1e-5, "{g2}");
        let (w0, z0) = roll_mode(&a);
        assert!(rel(w0, 0.196668) && rel(z0, 0.359795), "open loop {w0} {z0}");
        let (w1, z1) = roll_mode(&(&a + &b * &g1));
        assert!(rel(w1, 0.193014) && rel(z1, 0.518841), "closed loop {w1} {z1}");
    }
}
