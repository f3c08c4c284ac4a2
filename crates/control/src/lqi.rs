//! LQ regulation with integral action about an operating point (LQI; control.md §4, Fossen 1994
//! §4.3 with the integral states of Young & Willems 1972): for the linearisation ẋ = A δx + B δu
//! about (x₀, u₀) and regulated outputs y = x[outputs] (states held at references y_ref), the
//! augmented state [δx; ξ] with ξ̇ = y − y_ref is weighted by Bryson's rule and the CARE gives
//!
//! ```text
//! u = u0 - Kx (x - x_ref) - Ki xi,      x_ref = x0 with x_ref[outputs] = y_ref
//! ```
//!
//! so a constant disturbance leaves no steady error in y. Used as the `foil_height` controller of
//! the foil-borne craft (book §7.2: heave, roll and pitch through the foils' servos).

use crate::error::{ControlError, ControlResult};
use crate::lq::care;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::nalgebra::DMatrix;

/// Bryson's-rule weights of an LQI design: Q = 1/tolerance² on each regulated output, Q/T_i² on
/// its integral, R = 1/input_tolerance² on every input.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LqiWeights {
    /// Acceptable deviation of each regulated output (its unit).
    pub output_tolerance: Vec<f64>,
    /// Integral time T_i (s): the integral of an output's error is weighted as the error over T_i.
    pub integral_time: f64,
    /// Acceptable input excursion (the input's unit), every input.
    pub input_tolerance: f64,
}

/// The LQI regulator (module docs).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Lqi {
    name: vesselsim_core::saved::StaticName,
    x0: Vec<f64>,
    u0: Vec<f64>,
    outputs: Vec<usize>,
    y_ref: Vec<f64>,
    kx: DMatrix<f64>,
    ki: DMatrix<f64>,
    xi: Vec<f64>,
    dx: Vec<f64>,
    labels: Vec<String>,
}

impl Lqi {
    /// Design the regulator for ẋ = A δx + B δu about (x0, u0) (A n×n, B n×m), holding the states
    /// `outputs` at `y_ref`. Errors if the shapes disagree, a weight is not positive and finite,
    /// or the CARE has no stabilising solution (an output the inputs cannot move).
    pub fn design(
        name: &'static str,
        (a, b): (&DMatrix<f64>, &DMatrix<f64>),
        (x0, u0): (&[f64], &[f64]),
        outputs: &[usize],
        y_ref: &[f64],
        w: &LqiWeights,
    ) -> ControlResult<Lqi> {
        let (n, m, p) = (a.nrows(), b.ncols(), outputs.len());
        if a.ncols() != n || b.nrows() != n || x0.len() != n || u0.len() != m {
            return Err(ControlError::param("lqi", format!("shapes: A {n}x{n}, B {n}x{m}, x0 {n}, u0 {m}")));
        }
        if y_ref.len() != p || w.output_tolerance.len() != p || outputs.iter().any(|&j| j >= n) {
            return Err(ControlError::param("lqi", "one reference and one tolerance per regulated state"));
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(w.output_tolerance.iter().all(|t| positive(*t))
            && positive(w.integral_time)
            && positive(w.input_tolerance))
        {
            return Err(ControlError::param("lqi", "tolerances and the integral time must be positive and finite"));
        }
        let na = n + p;
        let mut aa = DMatrix::zeros(na, na);
        aa.view_mut((0, 0), (n, n)).copy_from(a);
        let mut ba = DMatrix::zeros(na, m);
        ba.view_mut((0, 0), (n, m)).copy_from(b);
        let mut q = DMatrix::zeros(na, na);
        for (k, &j) in outputs.iter().enumerate() {
            aa[(n + k, j)] = 1.0;
            let qy = 1.0 / (w.output_tolerance[k] * w.output_tolerance[k]);
            q[(j, j)] = qy;
            q[(n + k, n + k)] = qy / (w.integral_time * w.integral_time);
        }
        let r = DMatrix::identity(m, m) / (w.input_tolerance * w.input_tolerance);
        let lqr = care(&aa, &ba, &q, &r)?;
        Ok(Lqi {
            name: vesselsim_core::saved::StaticName(name),
            x0: x0.to_vec(),
            u0: u0.to_vec(),
            outputs: outputs.to_vec(),
            y_ref: y_ref.to_vec(),
            kx: lqr.k.columns(0, n).into_owned(),
            ki: lqr.k.columns(n, p).into_owned(),
            xi: vec![0.0; p],
            dx: vec![0.0; n],
            labels: (0..p).map(|k| format!("output_{k}")).collect(),
        })
    }

    /// With the regulated outputs named (as the recorded values say them: `<label>_ref`,
    /// `<label>_integral`).
    pub fn labelled(mut self, labels: &[&str]) -> Self {
        for (l, new) in self.labels.iter_mut().zip(labels) {
            *l = new.to_string();
        }
        self
    }

    /// The state-feedback gain K_x (m × n) and the integral gain K_i (m × p).
    pub fn gains(&self) -> (&DMatrix<f64>, &DMatrix<f64>) {
        (&self.kx, &self.ki)
    }

    /// The closed-loop matrix of the augmented linear system, [[A − B K_x, −B K_i], [C, 0]].
    pub fn closed_loop(&self, a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
        let (n, p) = (a.nrows(), self.outputs.len());
        let mut m = DMatrix::zeros(n + p, n + p);
        m.view_mut((0, 0), (n, n)).copy_from(&(a - b * &self.kx));
        m.view_mut((0, n), (n, p)).copy_from(&(-(b * &self.ki)));
        for (k, &j) in self.outputs.iter().enumerate() {
            m[(n + k, j)] = 1.0;
        }
        m
    }
}

impl Controller for Lqi {
    vesselsim_core::saved_as!(Lqi);

    fn name(&self) -> &'static str {
        self.name.0
    }

    /// ξ += (y − y_ref) dt (forward Euler over the held step), then u = u₀ − K_x(x − x_ref) − K_i ξ.
    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let x = obs.state;
        for (k, &j) in self.outputs.iter().enumerate() {
            self.xi[k] += (x[j] - self.y_ref[k]) * dt;
        }
        for (i, d) in self.dx.iter_mut().enumerate() {
            *d = x[i] - self.x0[i];
        }
        for (k, &j) in self.outputs.iter().enumerate() {
            self.dx[j] = x[j] - self.y_ref[k];
        }
        for (i, ui) in u.iter_mut().enumerate().take(self.u0.len()) {
            let mut v = self.u0[i];
            for (j, d) in self.dx.iter().enumerate() {
                v -= self.kx[(i, j)] * d;
            }
            for (k, s) in self.xi.iter().enumerate() {
                v -= self.ki[(i, k)] * s;
            }
            *ui = v;
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        for (k, label) in self.labels.iter().enumerate() {
            out.push((format!("{label}_ref"), self.y_ref[k]));
            out.push((format!("{label}_integral"), self.xi[k]));
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A double integrator ẍ = u + d under LQI on x: the closed loop is Hurwitz, and a constant
    /// disturbance d leaves no steady error (the integral takes it up).
    #[test]
    fn integral_action_removes_a_constant_disturbance() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let w = LqiWeights { output_tolerance: vec![0.1], integral_time: 2.0, input_tolerance: 1.0 };
        let mut c = Lqi::design("lqi", (&a, &b), (&[0.0, 0.0], &[0.0]), &[0], &[1.0], &w).unwrap();
        assert!(c.closed_loop(&a, &b).complex_eigenvalues().iter().all(|e| e.re < 0.0));
        let (mut x, mut v, d, dt) = (0.0f64, 0.0f64, 0.3, 0.01);
        let mut u = [0.0];
        for k in 0..6000 {
            let state = [x, v];
            let obs = Observation { t: k as f64 * dt, eta: &[0.0; 6], nu: &[0.0; 6], state: &state, wind: None };
            c.control(obs.t, dt, &obs, &mut u);
            v += (u[0] + d) * dt;
            x += v * dt;
        }
        assert!((x - 1.0).abs() < 1e-6, "x = {x}");
        assert!((u[0] + d).abs() < 1e-6, "u = {} against d = {d}", u[0]);
        let bad = LqiWeights { integral_time: 0.0, ..w };
        assert!(Lqi::design("lqi", (&a, &b), (&[0.0, 0.0], &[0.0]), &[0], &[1.0], &bad).is_err());
    }
}
