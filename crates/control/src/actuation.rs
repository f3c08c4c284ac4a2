//! A body force τ to a craft's actuator commands: the weighted generalised inverse of its
//! configuration matrix over the DOFs a controller steers (control.md §3.3), with the input
//! limits met by one of the three §3.4 strategies. Shared by `pid6`, `joystick` and the other
//! 6-DOF laws.

use crate::allocation::{Allocator, Saturation};
use crate::error::{ControlError, ControlResult};
use vesselsim_core::dynamics::Dynamics6;
use vesselsim_core::nalgebra::{DMatrix, DVector, Vector6};

/// τ (6-DOF, body) → u for the inputs of a [`Dynamics6`]: u = B_W† τ_s over the steered rows s
/// of B, then |u_j| ≤ u_max,j by the chosen strategy. The pseudo-inverse is computed once, so a
/// step allocates nothing unless `Redistribute` has to re-solve.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Actuation {
    allocator: Allocator,
    pinv: DMatrix<f64>,
    dofs: Vec<usize>,
    inputs: Vec<usize>,
    u_max: DVector<f64>,
    saturation: Saturation,
    tau_s: DVector<f64>,
    u: DVector<f64>,
    saturated: bool,
}

impl Actuation {
    /// The allocation of `dyn6`'s actuators over `dofs` (DOF indices 0..6, ascending), diagonal
    /// weights (None: W = I), limits (None: unlimited) and strategy. Errors name the argument:
    /// a DOF no actuator reaches, wrong lengths, weights ≤ 0, limits ≤ 0.
    pub fn new(
        dyn6: &Dynamics6,
        dofs: &[usize],
        weights: Option<Vec<f64>>,
        u_max: Option<Vec<f64>>,
        saturation: Saturation,
    ) -> ControlResult<Self> {
        let m = dyn6.actuators.len();
        if m == 0 {
            return Err(ControlError::param("type", "the craft has no actuators"));
        }
        if dofs.is_empty() || dofs.windows(2).any(|w| w[0] >= w[1]) || dofs.iter().any(|&d| d >= 6) {
            return Err(ControlError::param("dofs", format!("{dofs:?}: give distinct DOF indices 0..5, ascending")));
        }
        let b = DMatrix::from_fn(dofs.len(), m, |i, j| dyn6.actuators[j][dofs[i]]);
        let n = |k: &str, v: &Option<Vec<f64>>| match v {
            Some(v) if v.len() != m => Err(ControlError::param(k, format!("{} numbers for {m} actuators", v.len()))),
            _ => Ok(()),
        };
        n("weights", &weights)?;
        n("u_max", &u_max)?;
        let allocator = Allocator::new(b, weights.map(DVector::from_vec)).map_err(|_| {
            ControlError::param(
                "dofs",
                format!("{dofs:?}: the actuators cannot act in every one of these DOFs independently (B has no full row rank)"),
            )
        })?;
        let u_max = DVector::from_vec(u_max.unwrap_or_else(|| vec![f64::INFINITY; m]));
        if let Some(j) = u_max.iter().position(|v| v.is_nan() || *v <= 0.0) {
            return Err(ControlError::param("u_max", format!("u_max[{j}] = {}: must be > 0", u_max[j])));
        }
        let pinv = DMatrix::from_fn(m, dofs.len(), |j, i| {
            let mut e = DVector::zeros(dofs.len());
            e[i] = 1.0;
            allocator.allocate(&e)[j]
        });
        Ok(Actuation {
            allocator,
            pinv,
            dofs: dofs.to_vec(),
            inputs: dyn6.inputs.clone(),
            u_max,
            saturation,
            tau_s: DVector::zeros(dofs.len()),
            u: DVector::zeros(m),
            saturated: false,
        })
    }

    /// Writes the commands for τ into `u` (the craft's inputs; other inputs untouched) and
    /// returns the body force the limited commands achieve (zero in the DOFs not steered).
    pub fn apply(&mut self, tau: &Vector6<f64>, u: &mut [f64]) -> Vector6<f64> {
        for (k, &d) in self.dofs.iter().enumerate() {
            self.tau_s[k] = tau[d];
        }
        self.pinv.mul_to(&self.tau_s, &mut self.u);
        self.saturated = self.u.iter().zip(self.u_max.iter()).any(|(v, m)| v.abs() > *m);
        if self.saturated {
            self.u = self.allocator.allocate_limited(&self.tau_s, &self.u_max, self.saturation).0;
        }
        let mut achieved = Vector6::zeros();
        for (j, &input) in self.inputs.iter().enumerate() {
            u[input] = self.u[j];
            for (k, &d) in self.dofs.iter().enumerate() {
                achieved[d] += self.allocator.b[(k, j)] * self.u[j];
            }
        }
        achieved
    }

    /// True when the last [`Actuation::apply`] met a limit.
    pub fn saturated(&self) -> bool {
        self.saturated
    }

    /// The steered DOFs.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }
}

/// A saturation strategy by name: `clip`, `scale` or `redistribute`.
pub fn saturation_named(name: &str) -> Option<Saturation> {
    match name {
        "clip" => Some(Saturation::Clip),
        "scale" => Some(Saturation::Scale),
        "redistribute" => Some(Saturation::Redistribute),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vesselsim_core::dynamics::Restoring6;

    fn craft(actuators: Vec<[f64; 6]>) -> Dynamics6 {
        let inputs = (0..actuators.len()).collect();
        Dynamics6 {
            mass: [[0.0; 6]; 6],
            damping: [[0.0; 6]; 6],
            quadratic_damping: [0.0; 6],
            coriolis: false,
            restoring: Restoring6 { weight: 0.0, buoyancy: 0.0, r_g: [0.0; 3], r_b: [0.0; 3], g_matrix: [[0.0; 6]; 6] },
            actuators,
            inputs,
            actuator_lag: None,
        }
    }

    /// The supply vessel's allocation of control.md §3.4 embedded in 6 DOF (surge, sway, yaw):
    /// the unconstrained u = |n|n of τ = [6e5, 1e5, 3e7] and the scaled one (c = 0.683178).
    #[test]
    fn supply_vessel_allocation_in_six_dof() {
        let t = [[0.0, 0.0, 1.0, 1.0], [1.0, 1.0, 0.0, 0.0], [30.0, 22.0, -38.1, 38.1]];
        let k = [2.4, 2.4, 17.6, 17.6];
        let cols = (0..4).map(|j| [t[0][j] * k[j], t[1][j] * k[j], 0.0, 0.0, 0.0, t[2][j] * k[j]]).collect();
        let c = craft(cols);
        assert_eq!(c.actuated_dofs(), vec![0, 1, 5]);
        let tau = Vector6::new(6e5, 1e5, 0.0, 0.0, 0.0, 3e7);
        let mut u = [0.0; 4];
        let mut a = Actuation::new(&c, &[0, 1, 5], None, None, Saturation::Scale).unwrap();
        let got = a.apply(&tau, &mut u);
        let n: Vec<f64> = u.iter().map(|&v| crate::allocation::shaft_speed(v)).collect();
        for (x, e) in n.iter().zip([145.347, 143.321, -58.1467, 193.577]) {
            assert!((x / e - 1.0).abs() < 1e-5, "{n:?}");
        }
        assert!((got - tau).norm() < 1e-6 * tau.norm() && !a.saturated());
        let limits = Some(vec![250.0f64.powi(2), 250.0f64.powi(2), 160.0f64.powi(2), 160.0f64.powi(2)]);
        let mut a = Actuation::new(&c, &[0, 1, 5], None, limits, Saturation::Scale).unwrap();
        let got = a.apply(&tau, &mut u);
        assert!(a.saturated());
        assert!((got[0] / 409907.0 - 1.0).abs() < 1e-5 && (got[1] / 68317.8 - 1.0).abs() < 1e-5, "{got}");
        assert!((got[5] / 2.04953e7 - 1.0).abs() < 1e-5, "{got}");
        // heave is not reachable: refused by name
        let e = Actuation::new(&c, &[0, 1, 2], None, None, Saturation::Scale).unwrap_err().to_string();
        assert!(e.starts_with("dofs: [0, 1, 2]"), "{e}");
        assert!(Actuation::new(&c, &[0, 1, 5], Some(vec![1.0]), None, Saturation::Clip).is_err());
    }
}
