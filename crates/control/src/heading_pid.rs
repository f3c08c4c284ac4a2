//! PID heading autopilot (control.md §2.4, anti-windup §2.3; Fossen 1994 §6.3.1).

use vesselsim_core::angle::{sat, ssa};
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::error::{CoreError, CoreResult};

/// Gains of the heading PID: δ = −(K_p ψ̃ + K_d r + K_i z), ψ̃ = ssa(ψ − ψ_d), ż = ψ̃.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeadingPidGains {
    /// Proportional gain K_p (rad rudder per rad heading error).
    pub kp: f64,
    /// Derivative gain K_d on the yaw rate (rad rudder per rad/s), in s.
    pub kd: f64,
    /// Integral gain K_i (rad rudder per rad·s), in 1/s.
    pub ki: f64,
}

impl HeadingPidGains {
    /// Pole placement on the first-order Nomoto model T ṙ + r = K δ (control.md §2.4):
    /// K_p = T ω_n²/K, K_d = (2ζω_nT − 1)/K, K_i = ω_n K_p / 10, which gives the closed loop
    /// (s² + 2ζω_n s + ω_n²)(s + ω_n/10) to first order. Errors unless ω_n, ζ > 0, K/T > 0 (a
    /// course-unstable ship has both negative) and K_d ≥ 0 (for T > 0: ω_n ≥ 1/(2ζT)).
    pub fn from_nomoto(k: f64, t: f64, omega_n: f64, zeta: f64) -> CoreResult<Self> {
        for (name, v) in [("omega_n", omega_n), ("zeta", zeta)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(CoreError::OutOfRange { name: name.into(), value: v, allowed: "> 0".into() });
            }
        }
        // T ψ̈ + ψ̇ = K δ: a course-unstable ship has T < 0 and (per rad of starboard rudder) K < 0;
        // the placement needs K/T > 0, the sign of the yaw acceleration a rudder gives
        for (name, v) in [("K", k), ("T", t)] {
            if !(v != 0.0 && v.is_finite()) {
                return Err(CoreError::OutOfRange { name: name.into(), value: v, allowed: "finite, not 0".into() });
            }
        }
        if k * t < 0.0 {
            return Err(CoreError::OutOfRange {
                name: "K".into(),
                value: k,
                allowed: format!("the sign of T = {t} (K/T > 0: a rudder must start a turn its way)"),
            });
        }
        let kd = (2.0 * zeta * omega_n * t - 1.0) / k;
        if kd < 0.0 {
            return Err(CoreError::OutOfRange {
                name: "omega_n".into(),
                value: omega_n,
                allowed: format!(">= 1/(2 zeta T) = {} rad/s", 1.0 / (2.0 * zeta * t)),
            });
        }
        let kp = t * omega_n * omega_n / k;
        Ok(HeadingPidGains { kp, kd, ki: omega_n / 10.0 * kp })
    }

    /// The documented Mariner tuning: Nomoto K = 0.184992 1/s, T = T1 + T2 − T3 = 107.211 s
    /// (control.md §2.4), ω_n = 0.05 rad/s, ζ = 1 → K_p = 1.44887, K_d = 52.549 s,
    /// K_i = 0.00724433 1/s.
    pub fn mariner() -> Self {
        // T = T1 + T2 - T3 with the Mariner's T1 = 117.978, T2 = 7.76301, T3 = 18.5302
        Self::from_nomoto(0.184992, 117.978 + 7.76301 - 18.5302, 0.05, 1.0).expect("valid constants")
    }
}

/// Speed-scheduled gains (Fossen 1994 §6.3.2; control.md §7.3): the Nomoto constants scale as
/// K = K₀ U/U₀, T = T₀ U₀/U, and the pole-placement gains are recomputed from K(U), T(U) at the
/// measured speed U = √(u² + v²), guarded by U ≥ U_min (K_d is kept ≥ 0 where 2ζω_nT < 1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GainSchedule {
    /// K₀ (1/s) and T₀ (s) at the design speed.
    pub nomoto: [f64; 2],
    /// Design speed U₀ (m/s).
    pub speed: f64,
    /// Smallest speed the gains are scheduled for (m/s).
    pub min_speed: f64,
    /// ω_n (rad/s) and ζ of the pole placement.
    pub omega_n: f64,
    /// ζ.
    pub zeta: f64,
}

impl GainSchedule {
    /// The gains at speed `u` (m/s).
    pub fn gains(&self, u: f64) -> HeadingPidGains {
        let ratio = u.max(self.min_speed) / self.speed;
        let (k, t) = (self.nomoto[0] * ratio, self.nomoto[1] / ratio);
        let (w, z) = (self.omega_n, self.zeta);
        let kp = t * w * w / k;
        HeadingPidGains { kp, kd: ((2.0 * z * w * t - 1.0) / k).max(0.0), ki: w / 10.0 * kp }
    }
}

/// Heading autopilot: δ_c = sat(−K_p ψ̃ − K_d r − K_i z, δ_max) with ψ̃ = ssa(ψ − ψ_d) (smallest
/// signed angle; ψ and r as the optional [`crate::heading_filter::HeadingFilter`] passes them), derivative action on the measured yaw rate (r_d = 0), and an integral z with
/// back-calculation anti-windup at the rudder limit (control.md §2.3 option 1):
/// z ← z + h ψ̃, and if the command saturated, z ← z − (h/K_i)(δ − δ_unsat).
/// Euler (MSS form): the output uses z_k, then z is propagated. Positive δ turns to starboard.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeadingPid {
    /// Gains.
    pub gains: HeadingPidGains,
    /// Heading set-point ψ_d (rad).
    pub psi_d: f64,
    /// Rudder limit δ_max (rad), > 0.
    pub delta_max: f64,
    /// Input index of the rudder command.
    pub channel: usize,
    /// Speed-scheduled gains, recomputed every step (None: fixed gains).
    pub schedule: Option<GainSchedule>,
    /// What the law sees of the measured heading and yaw rate (dead-band, notch + low-pass).
    pub filter: crate::heading_filter::HeadingFilter,
    z: f64,
    last_error: f64,
}

impl HeadingPid {
    /// A heading autopilot to `psi_d` (rad) with rudder limit `delta_max` (rad).
    pub fn new(gains: HeadingPidGains, psi_d: f64, delta_max: f64) -> CoreResult<Self> {
        for (name, v) in [("kp", gains.kp), ("kd", gains.kd), ("ki", gains.ki)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(CoreError::OutOfRange { name: name.into(), value: v, allowed: ">= 0, finite".into() });
            }
        }
        if !(delta_max > 0.0 && delta_max.is_finite()) {
            return Err(CoreError::OutOfRange {
                name: "delta_max".into(),
                value: delta_max,
                allowed: "> 0 rad".into(),
            });
        }
        if !psi_d.is_finite() {
            return Err(CoreError::OutOfRange { name: "psi_d".into(), value: psi_d, allowed: "finite".into() });
        }
        Ok(HeadingPid {
            gains,
            psi_d,
            delta_max,
            channel: 0,
            schedule: None,
            filter: crate::heading_filter::HeadingFilter::None,
            z: 0.0,
            last_error: 0.0,
        })
    }

    /// The integral state z (rad·s).
    pub fn integral(&self) -> f64 {
        self.z
    }
}

impl Controller for HeadingPid {
    vesselsim_core::saved_as!(HeadingPid);

    fn name(&self) -> &'static str {
        "heading_pid"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        if let Some(s) = &self.schedule {
            self.gains = s.gains(obs.nu[0].hypot(obs.nu[1]));
        }
        let g = self.gains;
        let (psi, r) = self.filter.apply(obs.eta[5], obs.nu[5], self.psi_d);
        let e = ssa(psi - self.psi_d);
        let unsat = -(g.kp * e + g.kd * r + g.ki * self.z);
        let delta = sat(unsat, self.delta_max);
        // propagate the integral (Euler), with back-calculation while saturated
        self.z += dt * e;
        if delta != unsat && g.ki > 0.0 {
            self.z -= dt / g.ki * (delta - unsat);
        }
        self.last_error = e;
        if let Some(o) = u.get_mut(self.channel) {
            *o = delta;
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("heading_pid.psi_d".into(), self.psi_d));
        out.push(("heading_pid.error".into(), self.last_error));
        out.push(("heading_pid.integral".into(), self.z));
        if self.schedule.is_some() {
            out.push(("heading_pid.kp".into(), self.gains.kp));
            out.push(("heading_pid.kd".into(), self.gains.kd));
        }
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference { heading: Some(self.psi_d), ..Default::default() }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn speed_scheduled_gains_follow_the_nomoto_scaling() {
        // §7.3 (Mariner): U/U0 = 1, 0.75, 0.5 → K = K0 U/U0, T = T0 U0/U: (0.184992, 107.211),
        // (0.138744, 142.948), (0.0924958, 214.422); K_p = 1.44887, 2.57576, 5.79546 (the
        // (U0/U)² rule); K_d = 52.549, 95.8229, 221.007
        let (k0, t0) = (0.184992, 107.211);
        let kp0 = HeadingPidGains::from_nomoto(k0, t0, 0.05, 1.0).unwrap().kp;
        for (ratio, kp, kd) in [(1.0, 1.44887, 52.549), (0.75, 2.57576, 95.8229), (0.5, 5.79546, 221.007)] {
            let g = HeadingPidGains::from_nomoto(k0 * ratio, t0 / ratio, 0.05, 1.0).unwrap();
            assert!((g.kp / kp - 1.0).abs() < 1e-5 && (g.kd / kd - 1.0).abs() < 1e-5, "{ratio}: {g:?}");
            assert!((g.kp / (kp0 / (ratio * ratio)) - 1.0).abs() < 1e-12, "K_p(U) = K_p(U0)(U0/U)²");
            // at run time, from the measured speed
            let s = GainSchedule { nomoto: [k0, t0], speed: 7.7175, min_speed: 1.0, omega_n: 0.05, zeta: 1.0 };
            assert!((s.gains(7.7175 * ratio).kp / g.kp - 1.0).abs() < 1e-12);
        }
    }

    use super::*;

    #[test]
    fn mariner_gains_match_control_spec() {
        // control.md §2.4: K_p = 1.44887, K_d = 52.549 s, K_i = 0.00724433 1/s (rel. 1e-4)
        let g = HeadingPidGains::mariner();
        assert!((g.kp / 1.44887 - 1.0).abs() < 1e-4, "{}", g.kp);
        assert!((g.kd / 52.549 - 1.0).abs() < 1e-4, "{}", g.kd);
        assert!((g.ki / 0.00724433 - 1.0).abs() < 1e-4, "{}", g.ki);
    }

    #[test]
    fn bad_tuning_is_an_error() {
        assert!(HeadingPidGains::from_nomoto(0.18, 100.0, 0.001, 1.0).unwrap_err().to_string().contains("omega_n"));
        assert!(HeadingPid::new(HeadingPidGains::mariner(), 0.0, 0.0).is_err());
    }

    #[test]
    fn anti_windup_limits_the_integral() {
        let g = HeadingPidGains { kp: 1.0, kd: 0.0, ki: 0.5 };
        let mut c = HeadingPid::new(g, 1.0, 0.1).unwrap();
        let eta = [0.0; 6];
        let nu = [0.0; 6];
        let obs = Observation { t: 0.0, eta: &eta, nu: &nu, state: &[], wind: None };
        let mut u = [0.0];
        for _ in 0..10_000 {
            c.control(0.0, 0.1, &obs, &mut u);
        }
        assert_eq!(u[0], 0.1);
        // without back-calculation z would be 1000 rad s; with it the unsaturated command stays
        // near the limit, so z stays bounded by (delta_max + kp e)/ki
        assert!(c.integral().abs() < 4.0, "z = {}", c.integral());
        // error sign: heading below the set-point commands positive (starboard) rudder
        let mut c2 = HeadingPid::new(g, 0.5, 1.0).unwrap();
        c2.control(0.0, 0.1, &obs, &mut u);
        assert!(u[0] > 0.0);
    }
}
