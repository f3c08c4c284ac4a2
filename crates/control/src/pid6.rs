//! 6-DOF PID with kinematics and restoring compensation (control.md §2.2; Fossen 1994 eqs.
//! 4.64–4.69), and the joystick mode of 4.3.1, both through [`Actuation`].

use crate::actuation::Actuation;
use crate::reference::SecondOrderReference;
use vesselsim_core::angle::ssa;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::dynamics::{Dynamics6, Restoring6};
use vesselsim_core::kinematics::eulerang;
use vesselsim_core::nalgebra::Vector6;

/// Diagonal PID gains per DOF [x y z φ θ ψ] (N/m, N s/m, N/(m s); N m/rad, …).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pid6Gains {
    /// K_p.
    pub kp: [f64; 6],
    /// K_d.
    pub kd: [f64; 6],
    /// K_i.
    pub ki: [f64; 6],
}

impl Pid6Gains {
    /// Pole placement on the diagonal of M (control.md §2.2, MSS form): K_p = M_ii ω_i²,
    /// K_d = 2 ζ_i ω_i M_ii, K_i = K_p ω_i / 10.
    pub fn pole_placement(dyn6: &Dynamics6, omega: [f64; 6], zeta: [f64; 6]) -> Self {
        let m = |i: usize| dyn6.mass[i][i];
        Pid6Gains {
            kp: std::array::from_fn(|i| m(i) * omega[i] * omega[i]),
            kd: std::array::from_fn(|i| 2.0 * zeta[i] * omega[i] * m(i)),
            ki: std::array::from_fn(|i| m(i) * omega[i] * omega[i] * omega[i] / 10.0),
        }
    }
}

/// The nonlinear MIMO PID (Fossen 1994 eqs. 4.64–4.69): with the earth-frame error
/// e = η_d − η (angles by ssa) and its integral z,
///
/// τ = Jᵀ(η) [K_p e + K_i z] + K_d (ν_d − ν) + g(η),  ν_d = J⁻¹(η) η̇_d,
///
/// allocated to the craft's actuators by [`Actuation`]. η_d is the set-point η_c itself or,
/// with a reference model, the output of a critically damped second-order model per DOF
/// (control.md §1.1, exact ZOH; angles by ssa). With K_i = 0, constant η_d, g compensated
/// and no limit met, V = ½νᵀMν + ½eᵀK_p e has V̇ = −νᵀ(D + K_d)ν ≤ 0 (4.66–4.68).
/// Anti-windup by conditional integration (§2.3 option 2): z is held while a limit is met.
/// Euler in the MSS order: the output from (η_k, ν_k, z_k, η_d,k), then z and η_d advance.
/// DOFs not steered get no force; their error is not integrated.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Pid6 {
    /// Gains.
    pub gains: Pid6Gains,
    set_point: [f64; 6],
    reference: Option<[SecondOrderReference; 6]>,
    restoring: Option<Restoring6>,
    actuation: Actuation,
    z: [f64; 6],
    tau: Vector6<f64>,
    error: [f64; 6],
}

impl Pid6 {
    /// A PID to the pose `set_point` [x y z φ θ ψ] (m, rad); `reference_omega` > 0 adds the
    /// reference model (rad/s, ζ = 1, starting at the first observed pose); `restoring` the
    /// g(η) compensated (None: none).
    pub fn new(
        gains: Pid6Gains,
        set_point: [f64; 6],
        reference_omega: Option<f64>,
        restoring: Option<Restoring6>,
        actuation: Actuation,
    ) -> Self {
        let reference = reference_omega.map(|omega| {
            [SecondOrderReference { omega, zeta: 1.0, damping: 0.0, v_max: None, state: [f64::NAN, 0.0] }; 6]
        });
        Pid6 { gains, set_point, reference, restoring, actuation, z: [0.0; 6], tau: Vector6::zeros(), error: [0.0; 6] }
    }

    /// The integral z of the error (m s, rad s).
    pub fn integral(&self) -> [f64; 6] {
        self.z
    }

    /// The commanded τ of the last step (before the limits).
    pub fn tau(&self) -> Vector6<f64> {
        self.tau
    }

    /// The desired pose and its rate now.
    fn desired(&mut self, eta: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
        match &mut self.reference {
            None => (self.set_point, [0.0; 6]),
            Some(r) => {
                for (i, ri) in r.iter_mut().enumerate() {
                    if ri.state[0].is_nan() {
                        ri.state[0] = eta[i];
                    }
                }
                (std::array::from_fn(|i| r[i].state[0]), std::array::from_fn(|i| r[i].state[1]))
            }
        }
    }
}

impl Controller for Pid6 {
    vesselsim_core::saved_as!(Pid6);

    fn name(&self) -> &'static str {
        "pid6"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let (eta, nu) = (obs.eta, obs.nu);
        let (eta_d, eta_d_dot) = self.desired(eta);
        let steered = |i: usize| self.actuation.dofs().contains(&i);
        let e: [f64; 6] = std::array::from_fn(|i| {
            let d = eta_d[i] - eta[i];
            if !steered(i) {
                0.0
            } else if i >= 3 {
                ssa(d)
            } else {
                d
            }
        });
        // J(η) is regular away from θ = ±90°; there the kinematic terms are left out
        let j = eulerang(eta).ok();
        let g = self.gains;
        let earth = Vector6::from_fn(|i, _| g.kp[i] * e[i] + g.ki[i] * self.z[i]);
        // ν_d = J⁻¹ η̇_d: only a reference model moves the set-point (a fixed one has ν_d = 0)
        let nu_d = match self.reference {
            Some(_) => j.and_then(|j| j.try_inverse()).map(|ji| ji * Vector6::from_column_slice(&eta_d_dot)),
            None => None,
        };
        let mut tau = j.map(|j| j.transpose() * earth).unwrap_or(earth);
        for i in 0..6 {
            tau[i] += g.kd[i] * (nu_d.map(|v| v[i]).unwrap_or(0.0) - nu[i]);
        }
        if let Some(r) = &self.restoring {
            tau += r.g(eta);
        }
        for i in (0..6).filter(|&i| !steered(i)) {
            tau[i] = 0.0;
        }
        self.tau = tau;
        self.error = e;
        self.actuation.apply(&tau, u);
        if !self.actuation.saturated() {
            for (z, e) in self.z.iter_mut().zip(e) {
                *z += dt * e;
            }
        }
        if let Some(r) = &mut self.reference {
            for (i, ri) in r.iter_mut().enumerate() {
                let c = if i >= 3 { ri.state[0] + ssa(self.set_point[i] - ri.state[0]) } else { self.set_point[i] };
                ri.step_exact(c, dt);
            }
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        const DOF: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];
        const TAU: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];
        for (name, tau) in TAU.iter().zip(self.tau.iter()) {
            out.push((format!("pid6.tau_{name}"), *tau));
        }
        for (name, e) in DOF.iter().zip(self.error) {
            out.push((format!("pid6.e_{name}"), e));
        }
        out.push(("pid6.saturated".into(), f64::from(u8::from(self.actuation.saturated()))));
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference {
            heading: Some(self.set_point[5]),
            position: Some([self.set_point[0], self.set_point[1]]),
            ..Default::default()
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// Joystick mode (Fossen 1994 §4.3.1): an operator's body force τ(t) (N, N m; X Y Z K M N),
/// held from each time of a schedule to the next (zero before the first), optionally with
/// g(η) added (the craft's weight and buoyancy compensated), allocated by [`Actuation`].
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Joystick {
    times: Vec<f64>,
    forces: Vec<[f64; 6]>,
    restoring: Option<Restoring6>,
    actuation: Actuation,
    tau: Vector6<f64>,
    achieved: Vector6<f64>,
}

impl Joystick {
    /// The schedule (`times` ascending, s; one force per time) and the allocation.
    pub fn new(
        times: Vec<f64>,
        forces: Vec<[f64; 6]>,
        restoring: Option<Restoring6>,
        actuation: Actuation,
    ) -> crate::ControlResult<Self> {
        if times.is_empty() || times.len() != forces.len() {
            return Err(crate::ControlError::param(
                "tau",
                format!("{} forces for {} times: give 6 numbers per time", forces.len(), times.len()),
            ));
        }
        if let Some(k) = times.windows(2).position(|w| w[1].is_nan() || w[1] <= w[0]) {
            return Err(crate::ControlError::param(
                "times",
                format!("times[{}] = {} after {}: must increase", k + 1, times[k + 1], times[k]),
            ));
        }
        Ok(Joystick { times, forces, restoring, actuation, tau: Vector6::zeros(), achieved: Vector6::zeros() })
    }
}

impl Controller for Joystick {
    vesselsim_core::saved_as!(Joystick);

    fn name(&self) -> &'static str {
        "joystick"
    }

    fn control(&mut self, t: f64, _dt: f64, obs: &Observation, u: &mut [f64]) {
        let k = self.times.partition_point(|&s| s <= t);
        let mut tau = if k == 0 { Vector6::zeros() } else { Vector6::from(self.forces[k - 1]) };
        if let Some(r) = &self.restoring {
            tau += r.g(obs.eta);
        }
        self.tau = tau;
        self.achieved = self.actuation.apply(&tau, u);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        const TAU: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];
        for (i, name) in TAU.iter().enumerate() {
            out.push((format!("joystick.tau_{name}"), self.tau[i]));
            out.push((format!("joystick.achieved_{name}"), self.achieved[i]));
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::allocation::Saturation;

    fn unit_craft() -> Dynamics6 {
        let actuators = (0..6).map(|j| std::array::from_fn(|i| if i == j { 1.0 } else { 0.0 })).collect();
        Dynamics6 {
            mass: std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 2.0 } else { 0.0 })),
            damping: [[0.0; 6]; 6],
            quadratic_damping: [0.0; 6],
            coriolis: false,
            restoring: Restoring6 { weight: 0.0, buoyancy: 0.0, r_g: [0.0; 3], r_b: [0.0; 3], g_matrix: [[0.0; 6]; 6] },
            actuators,
            inputs: (0..6).collect(),
            actuator_lag: None,
        }
    }

    /// control.md §2.2's kinematic transform: heading east, 10 m north of the set-point,
    /// K_p = I: τ = Jᵀ K_p e = [0, 10, 0] — a starboard (southward) force back to the set-point.
    #[test]
    fn the_kinematic_transform_points_back_to_the_set_point() {
        let c = unit_craft();
        let a = Actuation::new(&c, &[0, 1, 2, 3, 4, 5], None, None, Saturation::Scale).unwrap();
        let gains = Pid6Gains { kp: [1.0; 6], kd: [0.0; 6], ki: [0.0; 6] };
        let mut pid = Pid6::new(gains, [0.0, 0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2], None, None, a);
        let eta = [10.0, 0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2];
        let mut u = [0.0; 6];
        pid.control(0.0, 0.1, &Observation { t: 0.0, eta: &eta, nu: &[0.0; 6], state: &[], wind: None }, &mut u);
        for (x, e) in u.iter().zip([0.0, 10.0, 0.0, 0.0, 0.0, 0.0]) {
            assert!((x - e).abs() < 1e-12, "{u:?}");
        }
        assert_eq!(pid.integral()[0], -1.0);
    }

    /// Pole placement on diag(M): K_p = M ω², K_d = 2ζωM, K_i = K_p ω/10.
    #[test]
    fn pole_placement_on_the_mass_diagonal() {
        let g = Pid6Gains::pole_placement(&unit_craft(), [0.5; 6], [1.0; 6]);
        assert_eq!((g.kp[0], g.kd[0], g.ki[0]), (2.0 * 0.25, 2.0 * 0.5 * 2.0, 2.0 * 0.125 / 10.0));
    }

    /// The joystick holds each force from its time on (zero before) and adds g(η) on request.
    #[test]
    fn joystick_schedule() {
        let mut c = unit_craft();
        c.restoring.weight = 110.0;
        c.restoring.buoyancy = 100.0;
        let a = Actuation::new(&c, &[0, 1, 2, 3, 4, 5], None, None, Saturation::Scale).unwrap();
        let mut j = Joystick::new(
            vec![1.0, 5.0],
            vec![[10.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 2.0]],
            Some(c.restoring.clone()),
            a,
        )
        .unwrap();
        let mut u = [0.0; 6];
        for (t, e) in [
            (0.5, [0.0, 0.0, -10.0, 0.0, 0.0, 0.0]),
            (1.0, [10.0, 0.0, -10.0, 0.0, 0.0, 0.0]),
            (7.0, [0.0, 0.0, -10.0, 0.0, 0.0, 2.0]),
        ] {
            j.control(t, 0.1, &Observation { t, eta: &[0.0; 6], nu: &[0.0; 6], state: &[], wind: None }, &mut u);
            assert_eq!(u, e, "t = {t}");
        }
    }
}
