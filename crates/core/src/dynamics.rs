//! What a model-based controller knows of a craft: the terms of
//! M ν̇ + C(ν)ν + D(ν)ν + g(η) = B u (Fossen 1994 eq. 2.172) that its gains and compensation are
//! designed on — a typed fact of a model (`VesselInfo::dynamics`), never guessed from names.

use crate::kinematics::rzyx;
use crate::restoring::g_rvect;
use nalgebra::{Matrix6, Vector3, Vector6};

/// The restoring forces g(η) = gRvect(W, B, R(Θ), r_g, r_b) + G η (gnc_blocks.md §11.2): a
/// submerged body has its weight and buoyancy and G = 0, a floating one W = B = 0 and its G.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Restoring6 {
    /// Weight W = m g (N).
    pub weight: f64,
    /// Buoyancy B (N).
    pub buoyancy: f64,
    /// Centre of gravity from the body origin (m).
    pub r_g: [f64; 3],
    /// Centre of buoyancy from the body origin (m).
    pub r_b: [f64; 3],
    /// Linear restoring matrix G (N/m, N m/rad), rows.
    pub g_matrix: [[f64; 6]; 6],
}

impl Restoring6 {
    /// g(η) in {b} (N, N m) at the pose η = [x y z φ θ ψ].
    pub fn g(&self, eta: &[f64; 6]) -> Vector6<f64> {
        let r = rzyx(eta[3], eta[4], eta[5]);
        let v = |a: [f64; 3]| Vector3::new(a[0], a[1], a[2]);
        let g = Matrix6::from_fn(|i, j| self.g_matrix[i][j]);
        g_rvect(self.weight, self.buoyancy, &r, &v(self.r_g), &v(self.r_b)) + g * Vector6::from_column_slice(eta)
    }
}

/// The craft's rigid-body and hydrodynamic terms for controller design, with its actuators:
/// τ = Σ_j `actuators[j]` u_{inputs[j]} (body axes, SNAME order X Y Z K M N).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Dynamics6 {
    /// M = M_RB + M_A about the body origin (kg, kg m, kg m²), rows.
    pub mass: [[f64; 6]; 6],
    /// Linear damping D (N s/m, N m s), rows.
    pub damping: [[f64; 6]; 6],
    /// Quadratic damping, diagonal: D(ν) = D + diag(`quadratic_damping`) |ν| (N s²/m², N m s²).
    pub quadratic_damping: [f64; 6],
    /// Whether the craft has the Coriolis–centripetal forces C(ν)ν of its M (`m2c`, skew-symmetric).
    pub coriolis: bool,
    /// g(η).
    pub restoring: Restoring6,
    /// τ per unit command of each actuator: the columns of the configuration matrix B.
    pub actuators: Vec<[f64; 6]>,
    /// The input index of each column of `actuators`.
    pub inputs: Vec<usize>,
    /// The actuators' first-order lag, if they have one (`rigid_body_actuated`).
    pub actuator_lag: Option<ActuatorLag>,
}

/// First-order actuators T u̇_a + u_a = u: the time constants (s) and where the outputs u_a are
/// in the state (six consecutive elements from `states`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ActuatorLag {
    /// T (s), one per input.
    pub time_constants: [f64; 6],
    /// Index of u_a[0] in the state.
    pub states: usize,
}

impl Dynamics6 {
    /// M as a matrix.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| self.mass[i][j])
    }

    /// D as a matrix.
    pub fn damping_matrix(&self) -> Matrix6<f64> {
        Matrix6::from_fn(|i, j| self.damping[i][j])
    }

    /// C(ν) v with C = m2c(M, ν) (zero without `coriolis`).
    pub fn coriolis_times(&self, nu: &Vector6<f64>, v: &Vector6<f64>) -> Vector6<f64> {
        if self.coriolis {
            crate::rigid_body::m2c_times(&self.mass_matrix(), nu, v)
        } else {
            Vector6::zeros()
        }
    }

    /// D(ν) v = D v + diag(d_q) |ν| v.
    pub fn damping_times(&self, nu: &Vector6<f64>, v: &Vector6<f64>) -> Vector6<f64> {
        self.damping_matrix() * v + Vector6::from_fn(|i, _| self.quadratic_damping[i] * nu[i].abs() * v[i])
    }

    /// The DOFs some actuator acts in (a nonzero row of B).
    pub fn actuated_dofs(&self) -> Vec<usize> {
        (0..6).filter(|&i| self.actuators.iter().any(|c| c[i] != 0.0)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A heavy body (W − B = 100 N) is pushed down (+Z) with CG on the origin; a righting
    /// moment −(z_g − z_b) W sin φ appears for CG below CB; G η adds linearly.
    #[test]
    fn restoring_forces() {
        let r = Restoring6 {
            weight: 1100.0,
            buoyancy: 1000.0,
            r_g: [0.0, 0.0, 0.1],
            r_b: [0.0, 0.0, 0.0],
            g_matrix: [[0.0; 6]; 6],
        };
        let g = r.g(&[0.0; 6]);
        // g(η) is the restoring force on the left-hand side: −(W − B) for a heavy body at rest
        assert!((g[2] + 100.0).abs() < 1e-12, "{g}");
        let phi = 0.2f64;
        let g = r.g(&[0.0, 0.0, 0.0, phi, 0.0, 0.0]);
        assert!((g[3] - 0.1 * 1100.0 * phi.sin()).abs() < 1e-12, "{g}");
        let mut lin = r.clone();
        lin.weight = 0.0;
        lin.buoyancy = 0.0;
        lin.g_matrix[2][2] = 5.0;
        assert!((lin.g(&[0.0, 0.0, 2.0, 0.0, 0.0, 0.0])[2] - 10.0).abs() < 1e-12);
    }
}
