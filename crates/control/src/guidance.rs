//! Guidance (control.md §8; Fossen 1994 ch. 5 and Fossen 2021 ch. 12): path-tangential errors,
//! waypoint switching, line-of-sight laws (lookahead, enclosure, integral, adaptive), the LOS
//! observer's constants, 3-D leg errors, and a waypoint-following LOS autopilot.
//!
//! Angles in rad; positions NED (x north, y east) in m. y_e > 0: the craft is to starboard of
//! the path direction.

use crate::error::{ControlError, ControlResult};
use crate::heading_pid::HeadingPid;
use vesselsim_core::angle::ssa;
use vesselsim_core::controller::{Controller, Observation};

/// Path angle π_p and along/cross-track errors (x_e, y_e) of (x, y) for the leg `from` → `to`
/// (§8.1).
pub fn path_errors(from: [f64; 2], to: [f64; 2], x: f64, y: f64) -> (f64, f64, f64) {
    let pi_p = (to[1] - from[1]).atan2(to[0] - from[0]);
    let (s, c) = pi_p.sin_cos();
    let (dx, dy) = (x - from[0], y - from[1]);
    (pi_p, dx * c + dy * s, -dx * s + dy * c)
}

/// Lookahead-based LOS: χ_d = π_p − atan(y_e/Δ), Δ > 0 (§8.2).
pub fn lookahead_los(pi_p: f64, y_e: f64, lookahead: f64) -> f64 {
    pi_p - (y_e / lookahead).atan()
}

/// Enclosure-based LOS (§8.2): the point (x_los, y_los) where a circle of radius `radius` about
/// (x, y) meets the leg ahead, and ψ_d towards it; `None` if the circle does not reach the path
/// (R < |y_e|).
pub fn enclosure_los(from: [f64; 2], to: [f64; 2], x: f64, y: f64, radius: f64) -> Option<(f64, f64, f64)> {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let (xl, yl) = if dx.abs() > 0.0 {
        let d = dy / dx;
        let g = from[1] - d * from[0];
        let a = 1.0 + d * d;
        let b = 2.0 * (d * g - d * y - x);
        let c = x * x + y * y + g * g - 2.0 * g * y - radius * radius;
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let xl = (-b + dx.signum() * disc.sqrt()) / (2.0 * a);
        (xl, d * (xl - from[0]) + from[1])
    } else {
        let q = radius * radius - (from[0] - x) * (from[0] - x);
        if q < 0.0 {
            return None;
        }
        (from[0], y + dy.signum() * q.sqrt())
    };
    Some((xl, yl, (yl - y).atan2(xl - x)))
}

/// Integral LOS (Børhaug et al.; §8.2): ψ_d = π_p − atan((y_e + κ y_int)/Δ) with
/// y_int⁺ = y_int + h Δ y_e/(Δ² + (y_e + κ y_int)²) (Euler).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IntegralLos {
    /// Integral gain κ > 0.
    pub kappa: f64,
    /// The integral state y_int (m·s).
    pub y_int: f64,
}

impl IntegralLos {
    /// ψ_d now, then advance y_int over the step h (s).
    pub fn step(&mut self, pi_p: f64, y_e: f64, lookahead: f64, h: f64) -> f64 {
        let e = y_e + self.kappa * self.y_int;
        let psi_d = pi_p - (e / lookahead).atan();
        self.y_int += h * lookahead * y_e / (lookahead * lookahead + e * e);
        psi_d
    }
}

/// Adaptive LOS (§8.2): ψ_d = π_p − β̂_c − atan(y_e/Δ), β̂⁺ = β̂ + h γ Δ y_e/√(Δ² + y_e²).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdaptiveLos {
    /// Adaptation gain γ > 0 (typ. 0.001).
    pub gamma: f64,
    /// The crab-angle estimate β̂_c (rad).
    pub beta_hat: f64,
}

impl AdaptiveLos {
    /// ψ_d now, then advance β̂ over the step h (s).
    pub fn step(&mut self, pi_p: f64, y_e: f64, lookahead: f64, h: f64) -> f64 {
        let psi_d = pi_p - self.beta_hat - (y_e / lookahead).atan();
        self.beta_hat += h * self.gamma * lookahead * y_e / (lookahead * lookahead + y_e * y_e).sqrt();
        psi_d
    }
}

/// The LOS observer's constants for gain K_f (§8.1): T_f = 1/(K_f + 2√K_f + 1) and the closed
/// loop's ω_n = K_f + √K_f.
pub fn los_observer_constants(kf: f64) -> (f64, f64) {
    let s = kf.sqrt();
    (1.0 / (kf + 2.0 * s + 1.0), kf + s)
}

/// 3-D leg errors (§8.3): azimuth π_h, elevation π_v and [x_e, y_e, z_e] = R_y(π_v)ᵀ R_z(π_h)ᵀ
/// (p − p_k) with the proper rotations (z_e > 0 below the path).
pub fn path_errors_3d(from: [f64; 3], to: [f64; 3], p: [f64; 3]) -> (f64, f64, [f64; 3]) {
    let (dx, dy, dz) = (to[0] - from[0], to[1] - from[1], to[2] - from[2]);
    let pi_h = dy.atan2(dx);
    let pi_v = (-dz).atan2(dx.hypot(dy));
    let d = [p[0] - from[0], p[1] - from[1], p[2] - from[2]];
    let (sh, ch) = pi_h.sin_cos();
    // R_z(π_h)ᵀ d
    let a = [ch * d[0] + sh * d[1], -sh * d[0] + ch * d[1], d[2]];
    let (sv, cv) = pi_v.sin_cos();
    // R_y(π_v)ᵀ a, R_y = [[c, 0, s], [0, 1, 0], [−s, 0, c]]
    (pi_h, pi_v, [cv * a[0] - sv * a[2], a[1], sv * a[0] + cv * a[2]])
}

/// Which LOS law the autopilot uses.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum LosLaw {
    /// Lookahead LOS.
    Lookahead,
    /// Integral LOS with gain κ.
    Integral {
        /// κ > 0.
        kappa: f64,
    },
}

/// Waypoint following (§8.2 track keeping): LOS guidance to the active leg with circle-of-
/// acceptance switching (after the last waypoint the last leg's bearing is kept), and a PID
/// course autopilot inside: the heading PID steers the course χ = ψ + atan2(v, u) to χ_d by
/// commanding ψ_d = χ_d − β.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LosAutopilot {
    /// Waypoints (x, y) (m), at least two.
    pub waypoints: Vec<[f64; 2]>,
    /// Lookahead Δ (m).
    pub lookahead: f64,
    /// Circle of acceptance R (m).
    pub acceptance_radius: f64,
    /// The law.
    pub law: LosLaw,
    /// Inner course autopilot (its set-point is overwritten each step).
    pub pid: HeadingPid,
    leg: usize,
    ilos: IntegralLos,
    last: (f64, f64, f64),
}

impl LosAutopilot {
    /// The autopilot; errors unless there are ≥ 2 distinct consecutive waypoints, Δ > 0, R > 0.
    pub fn new(
        waypoints: Vec<[f64; 2]>,
        lookahead: f64,
        acceptance_radius: f64,
        law: LosLaw,
        pid: HeadingPid,
    ) -> ControlResult<Self> {
        if waypoints.len() < 2 {
            return Err(ControlError::param("waypoints", format!("{} waypoints: need at least 2", waypoints.len())));
        }
        if let Some(i) = waypoints.iter().flatten().position(|v| !v.is_finite()) {
            return Err(ControlError::param("waypoints", format!("waypoint coordinate {i} is not finite")));
        }
        if let Some(i) = waypoints.windows(2).position(|w| w[0] == w[1]) {
            return Err(ControlError::param(
                "waypoints",
                format!("waypoints {i} and {} coincide: a leg needs a length", i + 1),
            ));
        }
        if !(lookahead > 0.0 && lookahead.is_finite()) {
            return Err(ControlError::param("lookahead", format!("lookahead = {lookahead}: must be > 0")));
        }
        if !(acceptance_radius > 0.0 && acceptance_radius.is_finite()) {
            return Err(ControlError::param(
                "acceptance_radius",
                format!("acceptance_radius = {acceptance_radius}: must be > 0"),
            ));
        }
        let kappa = match law {
            LosLaw::Integral { kappa } if !(kappa > 0.0 && kappa.is_finite()) => {
                return Err(ControlError::param("kappa", format!("kappa = {kappa}: must be > 0")))
            }
            LosLaw::Integral { kappa } => kappa,
            LosLaw::Lookahead => 0.0,
        };
        Ok(LosAutopilot {
            waypoints,
            lookahead,
            acceptance_radius,
            law,
            pid,
            leg: 0,
            ilos: IntegralLos { kappa, y_int: 0.0 },
            last: (0.0, 0.0, 0.0),
        })
    }

    /// The active leg: from waypoint `leg` to `leg + 1`.
    pub fn leg(&self) -> usize {
        self.leg
    }
}

impl Controller for LosAutopilot {
    vesselsim_core::saved_as!(LosAutopilot);

    fn name(&self) -> &'static str {
        "los"
    }

    fn control(&mut self, t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let (x, y) = (obs.eta[0], obs.eta[1]);
        // circle of acceptance around the leg's end; the last leg is kept
        let n = self.waypoints.len();
        while self.leg + 2 < n {
            let to = self.waypoints[self.leg + 1];
            if (to[0] - x).powi(2) + (to[1] - y).powi(2) <= self.acceptance_radius * self.acceptance_radius {
                self.leg += 1;
            } else {
                break;
            }
        }
        let (from, to) = (self.waypoints[self.leg], self.waypoints[self.leg + 1]);
        let (pi_p, _, y_e) = path_errors(from, to, x, y);
        let chi_d = match self.law {
            LosLaw::Lookahead => lookahead_los(pi_p, y_e, self.lookahead),
            LosLaw::Integral { .. } => self.ilos.step(pi_p, y_e, self.lookahead, dt),
        };
        // course to heading: ψ_d = χ_d − β, β = atan2(v, u)
        let beta = obs.nu[1].atan2(obs.nu[0]);
        self.pid.psi_d = ssa(chi_d - beta);
        self.pid.control(t, dt, obs, u);
        self.last = (chi_d, y_e, pi_p);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("los.leg".into(), self.leg as f64));
        out.push(("los.chi_d".into(), self.last.0));
        out.push(("los.cross_track".into(), self.last.1));
        out.push(("los.path_angle".into(), self.last.2));
        self.pid.recorded(out);
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        // the course autopilot's present set-point and the path's cross-track error y_e
        vesselsim_core::metric::Reference {
            heading: Some(self.pid.psi_d),
            cross_track: Some(self.last.1),
            ..Default::default()
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = std::f64::consts::PI / 180.0;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn closed_form_spot_values() {
        // §8.2: path (0,0)->(1000,0), vehicle (100,50): x_e 100, y_e 50; Δ = 100: χ_d = -26.5651
        let (pi_p, xe, ye) = path_errors([0.0, 0.0], [1000.0, 0.0], 100.0, 50.0);
        assert!(pi_p == 0.0 && close(xe, 100.0, 1e-12) && close(ye, 50.0, 1e-12));
        assert!(close(lookahead_los(pi_p, ye, 100.0) / D, -26.5651, 5e-5));
        // enclosure R = 100: (186.603, 0), ψ_d = -30
        let (xl, yl, psi) = enclosure_los([0.0, 0.0], [1000.0, 0.0], 100.0, 50.0, 100.0).unwrap();
        assert!(close(xl, 186.603, 5e-4) && yl.abs() < 1e-12 && close(psi / D, -30.0, 5e-5));
        // path (0,0)->(1000,1000), vehicle (300,400): π_p 45, x_e 494.975, y_e 70.7107;
        // Δ = 200: χ_d = 25.5288; enclosure R = 200: (482.288, 482.288), ψ_d = 24.2952
        let (pi_p, xe, ye) = path_errors([0.0, 0.0], [1000.0, 1000.0], 300.0, 400.0);
        assert!(close(pi_p / D, 45.0, 1e-12) && close(xe, 494.975, 5e-4) && close(ye, 70.7107, 5e-5));
        assert!(close(lookahead_los(pi_p, ye, 200.0) / D, 25.5288, 5e-5));
        let (xl, yl, psi) = enclosure_los([0.0, 0.0], [1000.0, 1000.0], 300.0, 400.0, 200.0).unwrap();
        assert!(close(xl, 482.288, 5e-4) && close(yl, 482.288, 5e-4) && close(psi / D, 24.2952, 5e-5));
        // vertical leg (0,0)->(0,1000), vehicle (-30,200), R = 100: (0, 295.394), ψ_d = 72.5424
        let (xl, yl, psi) = enclosure_los([0.0, 0.0], [0.0, 1000.0], -30.0, 200.0, 100.0).unwrap();
        assert!(xl == 0.0 && close(yl, 295.394, 5e-4) && close(psi / D, 72.5424, 5e-5));
        assert!(enclosure_los([0.0, 0.0], [1000.0, 0.0], 100.0, 50.0, 40.0).is_none(), "R < |y_e|");
        // ILOS one step (Δ 100, κ 0.1, h 0.1, y_e 50, y_int 0): ψ_d = -26.5651, y_int -> 0.04;
        // ALOS (γ 0.001): β̂ -> 0.00447214
        let mut i = IntegralLos { kappa: 0.1, y_int: 0.0 };
        assert!(close(i.step(0.0, 50.0, 100.0, 0.1) / D, -26.5651, 5e-5) && close(i.y_int, 0.04, 5e-15));
        let mut a = AdaptiveLos { gamma: 0.001, beta_hat: 0.0 };
        assert!(close(a.step(0.0, 50.0, 100.0, 0.1) / D, -26.5651, 5e-5) && close(a.beta_hat, 0.00447214, 5e-9));
        // LOS observer K_f = 0.4: T_f = 0.375247, ω_n = 1.03246
        let (tf, wn) = los_observer_constants(0.4);
        assert!(close(tf, 0.375247, 5e-7) && close(wn, 1.03246, 5e-6));
        // 3-D: p_k = 0, p_k+1 = (100, 100, -50), p = (50, 40, -10): π_h 45, π_v 19.4712,
        // (x_e, y_e, z_e) = (63.3333, -7.07107, 11.7851)
        let (ph, pv, e) = path_errors_3d([0.0; 3], [100.0, 100.0, -50.0], [50.0, 40.0, -10.0]);
        assert!(close(ph / D, 45.0, 1e-12) && close(pv / D, 19.4712, 5e-5));
        assert!(close(e[0], 63.3333, 5e-5) && close(e[1], -7.07107, 5e-6) && close(e[2], 11.7851, 5e-5), "{e:?}");
    }

    #[test]
    fn bad_autopilot_settings_are_errors() {
        let pid = HeadingPid::new(crate::HeadingPidGains::mariner(), 0.0, 0.35).unwrap();
        let wp = vec![[0.0, 0.0], [100.0, 0.0]];
        assert!(LosAutopilot::new(vec![[0.0, 0.0]], 100.0, 50.0, LosLaw::Lookahead, pid.clone()).is_err());
        assert!(LosAutopilot::new(vec![[0.0, 0.0], [0.0, 0.0]], 100.0, 50.0, LosLaw::Lookahead, pid.clone())
            .unwrap_err()
            .to_string()
            .contains("coincide"));
        assert!(LosAutopilot::new(wp.clone(), 0.0, 50.0, LosLaw::Lookahead, pid.clone())
            .unwrap_err()
            .to_string()
            .contains("lookahead"));
        assert!(LosAutopilot::new(wp, 100.0, 50.0, LosLaw::Integral { kappa: -1.0 }, pid)
            .unwrap_err()
            .to_string()
            .contains("kappa"));
    }
}
