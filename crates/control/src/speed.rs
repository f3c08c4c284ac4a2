//! Ship speed control through the shaft command (control.md §7; Fossen 1994 §4.4.1, §6.2.2–
//! 6.2.3): PI on the surge speed with propeller feed-forward, the sliding-mode law of Example
//! 4.6, or cruising on a slow integral of the mean speed, all on a surge model the registry
//! identifies from the craft itself.

use crate::error::{ControlError, ControlResult};
use crate::linearise::held_commands;
use crate::sliding_mode::speed_smc_shaft;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::fleet::AnyFleet;

/// The surge model a speed law is designed on, identified about straight running at the
/// desired speed U_d: u̇ = −(d/m) |u|u + (X_|n|n/m) |n|n, the homogeneous form of §7.1–7.2
/// per unit effective mass m = m − X_u̇ (which the laws need only as these ratios), with the
/// propeller's advance-ratio terms folded into X_|n|n at U_d; its steady shaft command
/// n_ff(U_d) and the local slopes a = ∂u̇/∂u, b = ∂u̇/∂n at (U_d, n_ff).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SurgeModel {
    /// Desired speed U_d (m/s) the model was identified at.
    pub speed: f64,
    /// Shaft command that holds U_d (model units), n_ff.
    pub n_ff: f64,
    /// ∂u̇/∂u at (U_d, n_ff) (1/s, < 0 for a stable surge).
    pub a: f64,
    /// ∂u̇/∂n at (U_d, n_ff) (m/s² per unit of shaft command).
    pub b: f64,
}

impl SurgeModel {
    /// d/m = −a / (2 U_d), the slope of −(d/m) u² at U_d (1/m).
    pub fn drag_per_mass(&self) -> f64 {
        -self.a / (2.0 * self.speed)
    }

    /// X_|n|n/m = (d/m) U_d² / n_ff²: the thrust that balances the drag at U_d, so the
    /// sliding-mode law commands exactly n_ff there.
    pub fn x_nn_per_mass(&self) -> f64 {
        self.drag_per_mass() * self.speed * self.speed / (self.n_ff * self.n_ff)
    }
}

/// Which speed law.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SpeedLaw {
    /// n = n_ff(u_d) + K_p (u_d − u) + K_i ∫(u_d − u) (control.md §7.2), with K_p =
    /// (2ζω + a)/b and K_i = ω²/b placing the linearised loop's poles at s² + 2ζωs + ω²;
    /// n_ff(u_d) = n_ff(U_d) u_d/U_d, exact for the homogeneous surge model (thrust ∝ n²
    /// and n V_a, resistance ∝ u²). Anti-windup by back-calculation (§2.3).
    Pi {
        /// K_p (command per m/s).
        kp: f64,
        /// K_i (command per m).
        ki: f64,
    },
    /// |n|n = [m u̇_d + d̂ |u|u − m η tanh(ũ/φ)] / X_|n|n (§7.1, Eqs. 4.191–4.193), with the
    /// identified ratios d/m and X_|n|n/m.
    SlidingMode {
        /// Convergence rate η (m/s²).
        eta: f64,
        /// Boundary layer φ (m/s).
        phi: f64,
    },
    /// Speed control for cruising (Fossen 1994 §6.2.3; control.md §7.2): the shaft is held at
    /// n = n_ff(U_d) + K_i ∫(u_d − ū) dt, ū the speed low-passed by τ (exact first-order
    /// recursion), so the shaft does not work against the wave-frequency surge; the slow integral
    /// takes the mean speed to U_d. The default K_i = a²/(4b) makes the integral loop on the
    /// linearised surge critically damped at ω = |a|/2, and τ = 1/|a|.
    Cruise {
        /// K_i (command per m).
        ki: f64,
        /// τ (s) of the speed's low-pass.
        tau: f64,
    },
}

/// Speed control on the shaft command: the desired speed u_d follows U_d through a first-order
/// reference u̇_d = ω_r (U_d − u_d) from the first measured speed (exact step), and the law
/// sets the shaft command, limited to [lo, hi]. Other inputs are left as they are.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SpeedController {
    model: SurgeModel,
    law: SpeedLaw,
    channel: usize,
    limits: [f64; 2],
    omega_ref: f64,
    u_d: Option<f64>,
    z: f64,
    n: f64,
    filtered: Option<f64>,
}

impl SpeedController {
    /// The controller on input `channel` with shaft limits `limits` and reference bandwidth
    /// `omega_ref` (rad/s; infinite: a step to U_d).
    pub fn new(model: SurgeModel, law: SpeedLaw, channel: usize, limits: [f64; 2], omega_ref: f64) -> Self {
        SpeedController { model, law, channel, limits, omega_ref, u_d: None, z: 0.0, n: model.n_ff, filtered: None }
    }

    /// The surge model.
    pub fn model(&self) -> &SurgeModel {
        &self.model
    }
}

impl Controller for SpeedController {
    vesselsim_core::saved_as!(SpeedController);

    fn name(&self) -> &'static str {
        "speed"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let speed = obs.nu[0];
        let target = self.model.speed;
        let step = self.omega_ref.is_infinite();
        let u_d = *self.u_d.get_or_insert(if step { target } else { speed });
        let u_d_dot = if step { 0.0 } else { self.omega_ref * (target - u_d) };
        let e = u_d - speed;
        let [lo, hi] = self.limits;
        let n = match self.law {
            SpeedLaw::Pi { kp, ki } => {
                let unsat = self.model.n_ff * u_d / target + kp * e + ki * self.z;
                let n = unsat.clamp(lo, hi);
                // back-calculation: the integral tracks the limited command
                self.z += dt * e;
                if n != unsat && ki > 0.0 {
                    self.z -= dt / ki * (unsat - n);
                }
                n
            }
            SpeedLaw::SlidingMode { eta, phi } => {
                let m = &self.model;
                speed_smc_shaft(1.0, m.drag_per_mass(), m.x_nn_per_mass(), eta, phi, speed, u_d, u_d_dot).clamp(lo, hi)
            }
            SpeedLaw::Cruise { ki, tau } => {
                let mean = match self.filtered {
                    None => speed,
                    Some(f) => speed + (f - speed) * (-dt / tau).exp(),
                };
                self.filtered = Some(mean);
                let unsat = self.model.n_ff * u_d / target + ki * self.z;
                let n = unsat.clamp(lo, hi);
                self.z += dt * (u_d - mean);
                if n != unsat && ki > 0.0 {
                    self.z -= dt / ki * (unsat - n);
                }
                n
            }
        };
        u[self.channel] = n;
        self.n = n;
        self.u_d = Some(if step { target } else { target + (u_d - target) * (-self.omega_ref * dt).exp() });
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("speed.u_d".into(), self.u_d.unwrap_or(self.model.speed)));
        out.push(("speed.n_c".into(), self.n));
        out.push(("speed.n_ff".into(), self.model.n_ff));
        // the cruising mode's mean speed (NaN until its first step: a log's schema holds a
        // fixed set of values)
        if matches!(self.law, SpeedLaw::Cruise { .. }) {
            out.push(("speed.u_mean".into(), self.filtered.unwrap_or(f64::NAN)));
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// Identifies the [`SurgeModel`] of vessel 0 of `fleet` at the speed `speed` (m/s): straight
/// running from the nominal state with u = U_d (and the shaft state, if the model has one, at
/// the command), the rudder midships; n_ff is the root of u̇(n) = 0 on [0, n_max] by bisection
/// (bracketed on a 64-point grid, then to 1e-12 relative), a and b are central differences. Errors name what the craft lacks: a
/// shaft command or a surge state, or a speed its shaft cannot reach.
pub fn identify_surge(fleet: &dyn AnyFleet, speed: f64, n_max: f64) -> ControlResult<SurgeModel> {
    let info = fleet.info();
    let shaft =
        info.shaft.ok_or_else(|| ControlError::param("type", format!("'{}' has no shaft command", info.name)))?;
    let iu = info
        .states
        .iter()
        .position(|s| s.name == "u")
        .ok_or_else(|| ControlError::param("type", format!("'{}' has no surge state u", info.name)))?;
    if !(speed > 0.0 && speed.is_finite()) {
        return Err(ControlError::param("speed", format!("value {speed}: must be > 0")));
    }
    let mut out = vec![0.0; info.states.len()];
    let mut udot = |u: f64, n: f64| -> ControlResult<f64> {
        let mut x = info.nominal_state.clone();
        x[iu] = u;
        if let Some(k) = shaft.state {
            x[k] = n;
        }
        let mut cmd = held_commands(&info, &x);
        cmd[shaft.command] = n;
        fleet.derivative_of(0, 0.0, &x, &cmd, &mut out)?;
        Ok(out[iu])
    };
    // bracket the root on a grid of [0, n_max] (a propeller model may be singular at n = 0):
    // the last command that still slows the craft and the first that speeds it up
    const GRID: usize = 64;
    let mut bracket: Option<(f64, f64)> = None;
    let mut slowing: Option<f64> = None;
    let (mut first, mut last) = (f64::NAN, f64::NAN);
    for k in 0..=GRID {
        let n = n_max * k as f64 / GRID as f64;
        let f = udot(speed, n)?;
        if k == 0 {
            first = f;
        }
        last = f;
        if f < 0.0 {
            slowing = Some(n);
        } else if f > 0.0 {
            if let Some(lo) = slowing {
                bracket = Some((lo, n));
                break;
            }
        }
    }
    let Some((mut lo, mut hi)) = bracket else {
        return Err(ControlError::param(
            "speed",
            format!(
                "value {speed} m/s: the shaft cannot hold it on [0, {n_max}] ({}: u' = {first:.4} at 0, {last:.4} at the limit)",
                info.inputs[shaft.command].name
            ),
        ));
    };
    while hi - lo > 1e-12 * n_max {
        let mid = 0.5 * (lo + hi);
        if udot(speed, mid)? > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let n_ff = 0.5 * (lo + hi);
    let (hu, hn) = (1e-6 * speed, 1e-6 * n_ff.max(1e-3));
    let a = (udot(speed + hu, n_ff)? - udot(speed - hu, n_ff)?) / (2.0 * hu);
    let b = (udot(speed, n_ff + hn)? - udot(speed, n_ff - hn)?) / (2.0 * hn);
    if !(a < 0.0 && b > 0.0) {
        return Err(ControlError::param(
            "speed",
            format!("value {speed} m/s: the surge is not stable and shaft-driven there (du'/du = {a:.3e}, du'/dn = {b:.3e})"),
        ));
    }
    Ok(SurgeModel { speed, n_ff, a, b })
}
