//! Thrusters and control allocation (control.md §3; Fossen 1994 §4.1): propeller thrust and
//! torque, the DC-motor shaft constants, thrust configuration matrices, the weighted generalised
//! inverse and three saturation strategies. 3-DOF (surge, sway, yaw) as in the spec.

use crate::error::{ControlError, ControlResult};
use vesselsim_core::nalgebra::{DMatrix, DVector, Vector3};

/// Propeller thrust T = ρ D⁴ K_T |n| n (N) and torque Q = ρ D⁵ K_Q |n| n (N·m) for shaft speed n
/// (rps), density ρ (kg/m³), diameter D (m) and open-water coefficients K_T, K_Q (§3.1).
pub fn propeller(rho: f64, d: f64, kt: f64, kq: f64, n: f64) -> (f64, f64) {
    let nn = n.abs() * n;
    (rho * d.powi(4) * kt * nn, rho * d.powi(5) * kq * nn)
}

/// Feed-forward shaft speed for a desired speed U_d (§7.2): the positive root n (rps) of
/// (1 − t_d) ρ D⁴ (a₀n² + a₁V_a n/D) = −X_|u|u U_d², with V_a = (1 − w)U_d and K_T(J) = a₀ + a₁J;
/// returns (n, J, K_T, T). `None` if there is no positive root.
#[allow(clippy::too_many_arguments)]
pub fn feedforward_shaft_speed(
    rho: f64,
    d: f64,
    w: f64,
    t_d: f64,
    a0: f64,
    a1: f64,
    x_uu: f64,
    u_d: f64,
) -> Option<(f64, f64, f64, f64)> {
    let va = (1.0 - w) * u_d;
    let c = -x_uu * u_d * u_d / ((1.0 - t_d) * rho * d.powi(4));
    let b = a1 * va / d;
    let disc = b * b + 4.0 * a0 * c;
    if a0 <= 0.0 || disc < 0.0 {
        return None;
    }
    let n = (-b + disc.sqrt()) / (2.0 * a0);
    if n.is_nan() || n <= 0.0 {
        return None;
    }
    let j = va / (n * d);
    let kt = a0 + a1 * j;
    Some((n, j, kt, rho * d.powi(4) * kt * n * n))
}

/// The DC motor driving a shaft (§3.1, Fossen 1994 eqs. 4.15–4.16): from armature resistance
/// R_a (Ω), inductance L_a (H), motor constant K_m and shaft inertia J_m, the constants
/// (K₁, K₂, T₃, T₁, T₂) of ω = K₁/((1+T₁s)(1+T₂s)) u_a − K₂(1+T₃s)/((1+T₁s)(1+T₂s)) Q, with
/// T₁ ≥ T₂ the roots of T₁T₂ = L_aJ_m/K_m², T₁ + T₂ = R_aJ_m/K_m². `None` for complex roots.
pub fn dc_motor(ra: f64, la: f64, km: f64, jm: f64) -> Option<(f64, f64, f64, f64, f64)> {
    let (sum, prod) = (ra * jm / (km * km), la * jm / (km * km));
    let disc = sum * sum - 4.0 * prod;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some((1.0 / km, ra / (km * km), la / ra, (sum + s) / 2.0, (sum - s) / 2.0))
}

/// A thruster's place and kind (§3.2), body axes (m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Thruster {
    /// Main propeller at (l_x, l_y): force along x, column [1, 0, −l_y].
    Main {
        /// l_x (m).
        lx: f64,
        /// l_y (m).
        ly: f64,
    },
    /// Tunnel thruster at l_x: force along y, column [0, 1, l_x].
    Tunnel {
        /// l_x (m).
        lx: f64,
    },
    /// Azimuth thruster at (l_x, l_y) turned to α (rad): column [cos α, sin α, l_x sin α − l_y cos α].
    Azimuth {
        /// l_x (m).
        lx: f64,
        /// l_y (m).
        ly: f64,
        /// α (rad).
        alpha: f64,
    },
}

impl Thruster {
    /// The configuration column t_i.
    pub fn column(&self) -> Vector3<f64> {
        match *self {
            Thruster::Main { ly, .. } => Vector3::new(1.0, 0.0, -ly),
            Thruster::Tunnel { lx } => Vector3::new(0.0, 1.0, lx),
            Thruster::Azimuth { lx, ly, alpha } => {
                let (s, c) = alpha.sin_cos();
                Vector3::new(c, s, lx * s - ly * c)
            }
        }
    }
}

/// The thrust configuration matrix T = [t₁ … t_r] (3 × r).
pub fn configuration(thrusters: &[Thruster]) -> DMatrix<f64> {
    DMatrix::from_fn(3, thrusters.len(), |i, j| thrusters[j].column()[i])
}

/// Weighted generalised inverse allocation u = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹τ (§3.3), minimising ½uᵀWu subject
/// to Bu = τ; solved by Cholesky, never an explicit inverse.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Allocator {
    /// B (n × r), r ≥ n, full row rank.
    pub b: DMatrix<f64>,
    /// The diagonal of W (> 0).
    pub weights: DVector<f64>,
}

impl Allocator {
    /// The allocator of `b` with diagonal weights `weights` (None: W = I); errors unless the
    /// weights are positive and B W⁻¹ Bᵀ is positive definite (B has full row rank).
    pub fn new(b: DMatrix<f64>, weights: Option<DVector<f64>>) -> ControlResult<Self> {
        let w = weights.unwrap_or_else(|| DVector::from_element(b.ncols(), 1.0));
        if w.len() != b.ncols() {
            return Err(ControlError::param("weights", format!("{} weights for {} inputs", w.len(), b.ncols())));
        }
        if let Some(i) = w.iter().position(|v| !(*v > 0.0 && v.is_finite())) {
            return Err(ControlError::param("weights", format!("weight {i} = {}: must be > 0", w[i])));
        }
        let a = Allocator { b, weights: w };
        a.normal_matrix().cholesky().ok_or_else(|| {
            ControlError::param("weights", "B W^-1 B^T is not positive definite: B must have full row rank")
        })?;
        Ok(a)
    }

    fn winv_bt(&self) -> DMatrix<f64> {
        let mut m = self.b.transpose();
        for (i, mut row) in m.row_iter_mut().enumerate() {
            row /= self.weights[i];
        }
        m
    }

    fn normal_matrix(&self) -> DMatrix<f64> {
        &self.b * self.winv_bt()
    }

    /// u for the generalised force τ.
    pub fn allocate(&self, tau: &DVector<f64>) -> DVector<f64> {
        let y = self.normal_matrix().cholesky().map(|c| c.solve(tau)).unwrap_or_else(|| DVector::zeros(tau.len()));
        self.winv_bt() * y
    }

    /// Allocation with |u_i| ≤ `u_max[i]` by `strategy` (§3.4); returns (u, achieved Bu).
    pub fn allocate_limited(
        &self,
        tau: &DVector<f64>,
        u_max: &DVector<f64>,
        strategy: Saturation,
    ) -> (DVector<f64>, DVector<f64>) {
        let mut u = self.allocate(tau);
        match strategy {
            Saturation::Clip => {
                for (v, m) in u.iter_mut().zip(u_max.iter()) {
                    *v = v.clamp(-m, *m);
                }
            }
            Saturation::Scale => {
                let c = u
                    .iter()
                    .zip(u_max.iter())
                    .map(|(v, m)| if v.abs() > *m { m / v.abs() } else { 1.0 })
                    .fold(1.0, f64::min);
                u *= c;
            }
            Saturation::Redistribute => {
                let r = u.len();
                let mut frozen = vec![false; r];
                for _ in 0..r {
                    let new: Vec<usize> = (0..r).filter(|&i| !frozen[i] && u[i].abs() > u_max[i]).collect();
                    if new.is_empty() {
                        break;
                    }
                    for &i in &new {
                        frozen[i] = true;
                        u[i] = u[i].signum() * u_max[i];
                    }
                    let free: Vec<usize> = (0..r).filter(|&i| !frozen[i]).collect();
                    if free.is_empty() {
                        break;
                    }
                    // what the frozen inputs leave to the free ones
                    let mut rest = tau.clone();
                    for i in (0..r).filter(|&i| frozen[i]) {
                        rest -= self.b.column(i) * u[i];
                    }
                    let bf = DMatrix::from_fn(self.b.nrows(), free.len(), |i, j| self.b[(i, free[j])]);
                    let wf = DVector::from_iterator(free.len(), free.iter().map(|&i| self.weights[i]));
                    let uf = match Allocator::new(bf.clone(), Some(wf.clone())) {
                        Ok(a) => a.allocate(&rest),
                        // the free columns no longer span the DOFs: weighted least squares,
                        // minimum norm, through W^{-1/2}
                        Err(_) => {
                            let mut scaled = bf.clone();
                            for (j, mut col) in scaled.column_iter_mut().enumerate() {
                                col /= wf[j].sqrt();
                            }
                            let pinv = scaled
                                .pseudo_inverse(1e-12)
                                .unwrap_or_else(|_| DMatrix::zeros(free.len(), self.b.nrows()));
                            let z = pinv * &rest;
                            DVector::from_iterator(free.len(), z.iter().enumerate().map(|(j, v)| v / wf[j].sqrt()))
                        }
                    };
                    for (j, &i) in free.iter().enumerate() {
                        u[i] = uf[j];
                    }
                }
            }
        }
        let achieved = &self.b * &u;
        (u, achieved)
    }
}

/// How [`Allocator::allocate_limited`] meets the input limits (§3.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Saturation {
    /// Clip each input at its limit (the achieved force changes direction).
    Clip,
    /// Scale every input by c = min(1, min u_max/|u|): the force keeps its direction.
    Scale,
    /// Freeze violating inputs at their limits and re-solve for the others, repeatedly.
    Redistribute,
}

/// Propeller command n = sgn(u)√|u| from u = |n|n.
pub fn shaft_speed(u: f64) -> f64 {
    u.signum() * u.abs().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    use vesselsim_core::test_support::quoted as q;

    /// A quoted figure with `sig` significant digits: within half a unit of its last digit.
    fn qs(v: f64, e: f64, sig: i32) {
        let unit = 10f64.powi(e.abs().log10().floor() as i32 - (sig - 1));
        assert!((v - e).abs() <= 0.5 * unit * (1.0 + 1e-9), "{v} vs {e} ({sig} digits)");
    }

    #[test]
    fn propeller_and_dc_motor() {
        let (t, qq) = propeller(1025.0, 2.5, 0.40, 0.05, 2.0);
        assert_eq!(t, 64062.5);
        q(qq, "20019.5");
        assert_eq!(propeller(1025.0, 2.5, 0.40, 0.05, -2.0).0, -64062.5);
        let (k1, k2, t3, t1, t2) = dc_motor(0.5, 0.005, 2.0, 10.0).unwrap();
        assert!(k1 == 0.5 && k2 == 0.125 && (t3 - 0.01).abs() < 1e-15);
        q(t1, "1.23992");
        q(t2 * 1e3, "10.0813");
        assert!(dc_motor(0.01, 1.0, 2.0, 1.0).is_none(), "an underdamped motor has complex time constants");
    }

    #[test]
    fn feedforward_shaft_speed_for_7_m_per_s() {
        // §7.2: ρ 1025, D 6 m, w 0.25, t_d 0.2, a0 0.45, a1 −0.40, X_|u|u −2.5e4, U_d 7 m/s:
        // n = 2.03595 rps, J = 0.429776, K_T = 0.278090, T = 1.53125e6 N = −X U²/(1 − t_d)
        let (n, j, kt, t) = feedforward_shaft_speed(1025.0, 6.0, 0.25, 0.2, 0.45, -0.40, -2.5e4, 7.0).unwrap();
        qs(n, 2.03595, 6);
        qs(j, 0.429776, 6);
        q(kt, "0.278090");
        assert!((t - 2.5e4 * 49.0 / 0.8).abs() < 1e-6 * t, "{t}");
        qs(t, 1.53125e6, 6);
    }

    #[test]
    fn configuration_matrix_of_the_mss_example() {
        // two mains at (-20, ±5), an azimuth at 0.1 rad at (10, 0), a tunnel at (15, 0)
        let t = configuration(&[
            Thruster::Main { lx: -20.0, ly: 5.0 },
            Thruster::Main { lx: -20.0, ly: -5.0 },
            Thruster::Azimuth { lx: 10.0, ly: 0.0, alpha: 0.1 },
            Thruster::Tunnel { lx: 15.0 },
        ]);
        let e = [[1.0, 1.0, 0.995004, 0.0], [0.0, 0.0, 0.0998334, 1.0], [-5.0, 5.0, 0.998334, 15.0]];
        for j in 0..4 {
            for i in 0..3 {
                if e[i][j] != 0.0 {
                    qs(t[(i, j)], e[i][j], 6);
                } else {
                    assert_eq!(t[(i, j)], 0.0);
                }
            }
        }
        // extended thrust: tunnel at l_x = 30, azimuth at (-30, 0) with free angle:
        // tau = [1e5, 5e4, 0] -> f_x = 1e5, f_t = f_y = 2.5e4, azimuth 103078 N at 14.0362 deg
        let b = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 30.0, 0.0, -30.0]);
        let u = Allocator::new(b, None).unwrap().allocate(&DVector::from_vec(vec![1e5, 5e4, 0.0]));
        assert!((u[0] - 2.5e4).abs() < 1e-6 && (u[1] - 1e5).abs() < 1e-6 && (u[2] - 2.5e4).abs() < 1e-6, "{u}");
        qs(u[1].hypot(u[2]), 103078.0, 6);
        q(u[2].atan2(u[1]).to_degrees(), "14.0362");
    }

    fn supply() -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
        let t = DMatrix::from_row_slice(3, 4, &[0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 30.0, 22.0, -38.1, 38.1]);
        let k = DVector::from_vec(vec![2.4, 2.4, 17.6, 17.6]);
        let n_max = DVector::from_vec(vec![250.0, 250.0, 160.0, 160.0]);
        (t, k, n_max)
    }

    #[test]
    fn supply_vessel_allocation_in_both_domains() {
        let (t, k, n_max) = supply();
        let b = DMatrix::from_fn(3, 4, |i, j| t[(i, j)] * k[j]);
        let a = Allocator::new(b.clone(), None).unwrap();
        let tau = DVector::from_vec(vec![1e5, 5e4, 1e6]);
        // domain (a): u = |n|n with B = T K
        let u = a.allocate(&tau);
        for (v, e) in u.iter().zip([10413.5, 10419.9, 3064.56, 2617.26]) {
            qs(*v, e, 6);
        }
        for (v, e) in u.iter().map(|v| shaft_speed(*v)).zip([102.046, 102.078, 55.3584, 51.1592]) {
            qs(v, e, 6);
        }
        assert!((&b * &u - &tau).norm() < 1e-6 * tau.norm(), "B u = tau");
        // domain (b): forces f = T† tau, then n = sgn(f/k) sqrt(|f/k|)
        let f = Allocator::new(t.clone(), None).unwrap().allocate(&tau);
        for (v, e) in f.iter().zip([24591.2, 25408.8, 53894.1, 46105.9]) {
            qs(*v, e, 6);
        }
        for (i, e) in [101.224, 102.893, 55.3368, 51.1826].iter().enumerate() {
            qs(shaft_speed(f[i] / k[i]), *e, 6);
        }
        // no saturation at tau = [4e5, 2.8e5, 1e7]
        let u = a.allocate(&DVector::from_vec(vec![4e5, 2.8e5, 1e7]));
        for (i, e) in [241.583, 241.463, 96.6224, 115.721].iter().enumerate() {
            qs(shaft_speed(u[i]), *e, 6);
            assert!(shaft_speed(u[i]).abs() <= n_max[i]);
        }
    }

    #[test]
    fn supply_vessel_saturation_strategies() {
        let (t, k, n_max) = supply();
        let b = DMatrix::from_fn(3, 4, |i, j| t[(i, j)] * k[j]);
        let a = Allocator::new(b, None).unwrap();
        let u_max = n_max.map(|n| n * n);
        let tau = DVector::from_vec(vec![6e5, 1e5, 3e7]);
        let u = a.allocate(&tau);
        for (i, e) in [145.347, 143.321, -58.1467, 193.577].iter().enumerate() {
            qs(shaft_speed(u[i]), *e, 6);
        }
        // clip: n4 = 160, achieved [391054, 100000, 2.20391e7]
        let (u, got) = a.allocate_limited(&tau, &u_max, Saturation::Clip);
        qs(shaft_speed(u[3]), 160.0, 6);
        qs(got[0], 391054.0, 6);
        qs(got[1], 100000.0, 6);
        qs(got[2], 2.20391e7, 6);
        // scaling: c = 0.683178, n = [120.136, 118.461, -48.0609, 160], achieved c tau
        let (u, got) = a.allocate_limited(&tau, &u_max, Saturation::Scale);
        for (i, e) in [120.136, 118.461, -48.0609, 160.0].iter().enumerate() {
            qs(shaft_speed(u[i]), *e, 6);
        }
        qs(got[0] / tau[0], 0.683178, 6);
        qs(got[2], 2.04953e7, 6);
        // redistribution (W = I): n = [250, -250, -131.649, 160], residual [454472, 100000, 11928.4]
        let (u, got) = a.allocate_limited(&tau, &u_max, Saturation::Redistribute);
        for (i, e) in [250.0, -250.0, -131.649, 160.0].iter().enumerate() {
            qs(shaft_speed(u[i]), *e, 6);
        }
        let res = &tau - got;
        qs(res[0], 454472.0, 6);
        qs(res[1], 100000.0, 6);
        qs(res[2], 11928.4, 6);
        assert!(u.iter().zip(u_max.iter()).all(|(v, m)| v.abs() <= m * (1.0 + 1e-12)));
        assert!(Allocator::new(DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]), None).is_err());
        assert!(Allocator::new(DMatrix::identity(3, 3), Some(DVector::from_vec(vec![1.0, 0.0, 1.0]))).is_err());
    }
}
