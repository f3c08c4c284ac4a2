//! Depth control of an AUV through its stern plane (Fossen 1994 §4.4.3, Example 4.8; control.md
//! §5.2): SIMS sliding mode on the pitch/depth model [q, θ, z], or PID on the depth with pitch
//! and pitch-rate feedback, both with a consistent reference from a third-order depth model.

use crate::reference::ThirdOrderReference;
use crate::sliding_mode::{sims_control, sims_design, Switching};
use crate::ControlResult;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

/// The law of a [`DepthController`] on x = [q, θ, z] and the consistent reference x_d.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub enum DepthLaw {
    /// SIMS (Healey & Lienard 1993; control.md §5.2): on ẋ = Ax + bδ_s (ż ≈ −U₀θ), k places
    /// eig(A − bkᵀ) at {0, p₂, p₃}, h spans the left null space, and
    /// δ_s = −kᵀx + (hᵀb)⁻¹[hᵀẋ_d − η tanh(σ/φ)], σ = hᵀ(x − x_d).
    Sims {
        /// Gain k.
        k: Vector3<f64>,
        /// Surface h (unit).
        h: Vector3<f64>,
        /// hᵀb.
        hb: f64,
        /// Switching gain η (1/s).
        eta: f64,
        /// Boundary layer φ.
        phi: f64,
        /// σ of the last step.
        sigma: f64,
    },
    /// PID on the depth (Fossen 1994 §4.4.3): with z̃ = z − z_d and ż̃ ≈ −U₀(θ − θ_d), state
    /// feedback with the integral, δ_s = −k_q (q − q_d) − k_θ (θ − θ_d) − k_z z̃ − k_i ∫z̃, the
    /// gains placing the four poles of [A 0; e_zᵀ 0] − [b; 0]kᵀ (Ackermann); conditional
    /// integration: the integral holds while the plane is at its limit and z̃ drives it further.
    Pid {
        /// [k_q, k_θ, k_z, k_i].
        k: Vector4<f64>,
        /// ∫z̃ (m s).
        integral: f64,
    },
}

/// Depth control through the stern plane with a reference consistent with the kinematics:
/// z_d from z_d/z_c = ω³/((s + ω)(s² + 2ζωs + ω²)) (exact ZOH, from the first measured depth),
/// θ_d = −ż_d/U₀, q_d = −z̈_d/U₀, q̇_d = −z⃛_d/U₀. The state is read from the pose and velocity
/// (q = ν₅, θ = η₅, z = η₃), so the law is the same on the linear model and the nonlinear
/// craft; the command is limited to ±δ_max on input `channel`. Euler in the MSS order: the
/// command from the values at k, then the integral and the reference advance.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct DepthController {
    law: DepthLaw,
    u0: f64,
    reference: ThirdOrderReference,
    started: bool,
    depth: f64,
    limit: f64,
    channel: usize,
    command: f64,
}

impl DepthController {
    /// SIMS for (A, b) at speed `u0` (m/s) with poles `p` (rad/s, < 0), switching gain η,
    /// boundary layer φ, reference (ω, ζ), depth set-point z_c (m, down), stern-plane limit
    /// (rad) on input `channel`.
    #[allow(clippy::too_many_arguments)]
    pub fn sims(
        a: &Matrix3<f64>,
        b: &Vector3<f64>,
        u0: f64,
        p: [f64; 2],
        eta: f64,
        phi: f64,
        reference: (f64, f64),
        depth: f64,
        limit: f64,
        channel: usize,
    ) -> ControlResult<Self> {
        let (k, h, hb) = sims_design(a, b, p[0], p[1])?;
        Ok(Self::with(DepthLaw::Sims { k, h, hb, eta, phi, sigma: 0.0 }, u0, reference, depth, limit, channel))
    }

    /// PID for (A, b) with the four closed-loop poles `poles` (rad/s, real, < 0, distinct);
    /// the other arguments as [`DepthController::sims`]. Errors if the augmented model is not
    /// controllable.
    #[allow(clippy::too_many_arguments)]
    pub fn pid(
        a: &Matrix3<f64>,
        b: &Vector3<f64>,
        u0: f64,
        poles: [f64; 4],
        reference: (f64, f64),
        depth: f64,
        limit: f64,
        channel: usize,
    ) -> ControlResult<Self> {
        let mut a4 = Matrix4::zeros();
        a4.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
        a4[(3, 2)] = 1.0;
        let b4 = Vector4::new(b[0], b[1], b[2], 0.0);
        // Ackermann: kᵀ = e₄ᵀ C⁻¹ φ(A), φ(A) = Π (A − p_i I)
        let phi = poles.iter().fold(Matrix4::identity(), |m, p| m * (a4 - Matrix4::identity() * *p));
        let ctrb = Matrix4::from_columns(&[b4, a4 * b4, a4 * a4 * b4, a4 * a4 * a4 * b4]);
        let ci = ctrb.try_inverse().ok_or_else(|| {
            crate::ControlError::param("poles", "the pitch/depth model with its integral is not controllable")
        })?;
        let k = (Vector4::new(0.0, 0.0, 0.0, 1.0).transpose() * ci * phi).transpose();
        Ok(Self::with(DepthLaw::Pid { k, integral: 0.0 }, u0, reference, depth, limit, channel))
    }

    fn with(law: DepthLaw, u0: f64, reference: (f64, f64), depth: f64, limit: f64, channel: usize) -> Self {
        DepthController {
            law,
            u0,
            reference: ThirdOrderReference { omega: reference.0, zeta: reference.1, v_max: None, state: [0.0; 3] },
            started: false,
            depth,
            limit,
            channel,
            command: 0.0,
        }
    }

    /// The law (its design and state).
    pub fn law(&self) -> &DepthLaw {
        &self.law
    }

    /// Moves the depth set-point z_c (m, down); the reference carries on from where it is.
    pub fn set_depth(&mut self, depth: f64) {
        self.depth = depth;
    }

    /// The depth set-point z_c (m).
    pub fn depth(&self) -> f64 {
        self.depth
    }

    /// The desired [z_d, ż_d, z̈_d] now.
    pub fn desired(&self) -> [f64; 3] {
        self.reference.state
    }

    /// The consistent x_d = [q_d, θ_d, z_d] and ẋ_d now.
    fn consistent(&self) -> (Vector3<f64>, Vector3<f64>) {
        let [z, zd, zdd] = self.reference.state;
        let (w, c, u0) = (self.reference.omega, 2.0 * self.reference.zeta + 1.0, self.u0);
        let jerk = w * w * w * (self.depth - z) - c * w * w * zd - c * w * zdd;
        (Vector3::new(-zdd / u0, -zd / u0, z), Vector3::new(-jerk / u0, -zdd / u0, zd))
    }

    /// δ_s for the state x = [q, θ, z]; then the integral and the reference advance by `dt`.
    pub fn command(&mut self, x: &Vector3<f64>, dt: f64) -> f64 {
        if !self.started {
            self.reference.state = [x[2], 0.0, 0.0];
            self.started = true;
        }
        let (xd, xd_dot) = self.consistent();
        let limit = self.limit;
        self.command = match &mut self.law {
            DepthLaw::Sims { k, h, hb, eta, phi, sigma } => {
                let (u, s) = sims_control(k, h, *hb, x, &xd, &xd_dot, &Vector3::zeros(), *eta, Switching::Tanh(*phi));
                *sigma = s;
                u.clamp(-limit, limit)
            }
            DepthLaw::Pid { k, integral } => {
                let e = x - xd;
                let unsat = -(k[0] * e[0] + k[1] * e[1] + k[2] * e[2] + k[3] * *integral);
                let u = unsat.clamp(-limit, limit);
                let winding = unsat != u && (-k[3] * e[2]).signum() == unsat.signum();
                if !winding {
                    *integral += dt * e[2];
                }
                u
            }
        };
        self.reference.step_exact(self.depth, dt);
        self.command
    }
}

impl Controller for DepthController {
    vesselsim_core::saved_as!(DepthController);

    fn name(&self) -> &'static str {
        "depth"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let x = Vector3::new(obs.nu[4], obs.eta[4], obs.eta[2]);
        u[self.channel] = self.command(&x, dt);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("depth.z_d".into(), self.reference.state[0]));
        out.push(("depth.delta_s".into(), self.command));
        match self.law {
            DepthLaw::Sims { sigma, .. } => out.push(("depth.sigma".into(), sigma)),
            DepthLaw::Pid { integral, .. } => out.push(("depth.integral".into(), integral)),
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// control.md §5.2, Example 4.8 setting: the NPS AUV's pitch/depth model at U₀ = 1.83 m/s,
    /// poles {0, −0.5, −0.6}, η = 0.05, φ = 0.1, tanh, |δ_s| ≤ 20°, reference ω = 0.1, ζ = 1 to
    /// z_c = 10 m, RK4 h = 0.1 with the command held: z(50, 100, 200) = 8.75354, 9.97231,
    /// 10.0000 m, max|z − z_d| = 7.9e-4 m, max|δ_s| = 4.475°, max|θ| = 8.475°.
    #[test]
    fn the_example_4_8_depth_run() {
        let d = std::f64::consts::PI / 180.0;
        let a = Matrix3::new(-1.00599, -0.065119, 0.0, 1.0, 0.0, 0.0, 0.0, -1.83, 0.0);
        let b = Vector3::new(-0.209432, 0.0, 0.0);
        let mut c =
            DepthController::sims(&a, &b, 1.83, [-0.5, -0.6], 0.05, 0.1, (0.1, 1.0), 10.0, 20.0 * d, 0).unwrap();
        let (dt, mut x) = (0.1, Vector3::<f64>::zeros());
        let (mut max_err, mut max_delta, mut max_theta) = (0.0f64, 0.0f64, 0.0f64);
        let mut at = std::collections::BTreeMap::<usize, f64>::new();
        for n in 1..=2000 {
            let z_d = c.desired()[0];
            max_err = max_err.max((x[2] - z_d).abs());
            let delta = c.command(&x, dt);
            max_delta = max_delta.max(delta.abs());
            let f = |x: Vector3<f64>| a * x + b * delta;
            let k1 = f(x);
            let k2 = f(x + k1 * (dt / 2.0));
            let k3 = f(x + k2 * (dt / 2.0));
            let k4 = f(x + k3 * dt);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            max_theta = max_theta.max(x[1].abs());
            at.insert(n, x[2]);
        }
        eprintln!(
            "z(50, 100, 200) = {:.6}, {:.6}, {:.6}; max|z - z_d| {max_err:.3e}, max|delta| {:.4} deg, max|theta| {:.4} deg",
            at[&500],
            at[&1000],
            at[&2000],
            max_delta / d,
            max_theta / d
        );
        let quoted = vesselsim_core::test_support::quoted;
        for (v, q) in [
            (at[&500], "8.75354"),
            (at[&1000], "9.97231"),
            (at[&2000], "10.0000"),
            (max_err, "7.9e-4"),
            (max_delta / d, "4.475"),
            (max_theta / d, "8.475"),
        ] {
            quoted(v, q);
        }
    }

    /// The PID's gains place the four poles exactly: eig([A 0; e_zᵀ 0] − [b; 0]kᵀ) = the
    /// requested ones; on the same linear model it reaches 10 m and holds it.
    #[test]
    fn pid_depth_places_its_poles_and_dives() {
        let d = std::f64::consts::PI / 180.0;
        let a = Matrix3::new(-1.00599, -0.065119, 0.0, 1.0, 0.0, 0.0, 0.0, -1.83, 0.0);
        let b = Vector3::new(-0.209432, 0.0, 0.0);
        let poles = [-0.3, -0.4, -0.5, -0.6];
        let mut c = DepthController::pid(&a, &b, 1.83, poles, (0.1, 1.0), 10.0, 20.0 * d, 0).unwrap();
        let DepthLaw::Pid { k, .. } = *c.law() else { panic!() };
        let mut a4 = Matrix4::zeros();
        a4.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        a4[(3, 2)] = 1.0;
        let acl = a4 - Vector4::new(b[0], 0.0, 0.0, 0.0) * k.transpose();
        let mut eig: Vec<f64> = acl.complex_eigenvalues().iter().map(|e| e.re).collect();
        eig.sort_by(|x, y| x.total_cmp(y));
        for (e, p) in eig.iter().zip([-0.6, -0.5, -0.4, -0.3]) {
            assert!((e - p).abs() < 1e-9, "{eig:?}");
        }
        let mut x = Vector3::<f64>::zeros();
        for _ in 0..3000 {
            let delta = c.command(&x, 0.1);
            let f = |x: Vector3<f64>| a * x + b * delta;
            let (k1, k2) = (f(x), f(x + f(x) * 0.05));
            let k3 = f(x + k2 * 0.05);
            let k4 = f(x + k3 * 0.1);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (0.1 / 6.0);
        }
        assert!((x[2] - 10.0).abs() < 1e-6, "z = {}", x[2]);
    }
}
