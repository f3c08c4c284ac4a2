//! 3-D waypoint following for torpedo AUVs (Fossen 1994 §4.4, control.md §8.3): adaptive LOS
//! guidance in azimuth on the leg's 3-D errors, a depth set-point moved along the leg, and the
//! heading, depth and speed laws of the craft underneath.

use crate::depth::DepthController;
use crate::error::{ControlError, ControlResult};
use crate::guidance::path_errors_3d;
use crate::heading_pid::HeadingPid;
use vesselsim_core::controller::{Controller, Observation};

/// The guidance's tuning (control.md §8.3; MSS defaults Δ_h = Δ_v = 20 m, γ_h = 0.001,
/// M_θ = 20°, R_switch = 5 m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Guidance3d {
    /// Horizontal lookahead Δ_h (m), > 0.
    pub lookahead_h: f64,
    /// Along-path lead Δ_v (m) of the depth set-point, ≥ 0.
    pub lookahead_v: f64,
    /// Adaptation gain γ_h of the crab-angle estimate (1/s), ≥ 0.
    pub gamma_h: f64,
    /// Projection bound M_θ of |β̂_c| (rad).
    pub max_crab: f64,
    /// Radius of the switching sphere R_switch (m), > 0.
    pub switch_radius: f64,
}

/// Heading, depth and speed along a 3-D waypoint list: on leg p_k → p_{k+1} with azimuth π_h and
/// errors [x_e, y_e, z_e] (`path_errors_3d`), ψ_d = π_h − β̂_c − atan(y_e/Δ_h) with the adaptive
/// crab angle β̂_c' = γ_h Δ_h y_e/√(Δ_h² + y_e²) projected onto |β̂_c| ≤ M_θ (Euler), and the
/// depth set-point z_d = z_k + t Δz at t = clamp((x_e + Δ_v)/‖p_{k+1} − p_k‖, 0, 1) — the path's
/// depth Δ_v ahead of the craft (§8.3's depth alternative to θ_d, for the depth law's stern
/// plane). The next leg starts inside the sphere ‖p_{k+1} − p‖ < R_switch or once the craft has
/// passed the leg's end (x_e ≥ ‖p_{k+1} − p_k‖, §8.1's along-track rule); after the last waypoint
/// the last leg is followed on, at its end depth.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct AuvWaypoints {
    /// Waypoints [x, y, z] (m, NED).
    pub waypoints: Vec<[f64; 3]>,
    /// The guidance's tuning.
    pub guidance: Guidance3d,
    heading: HeadingPid,
    depth: DepthController,
    #[serde(with = "crate::saved::boxed")]
    speed: Box<dyn Controller>,
    leg: usize,
    beta: f64,
    errors: [f64; 3],
}

impl AuvWaypoints {
    /// The autopilot; errors unless there are ≥ 2 waypoints, finite, no two consecutive equal,
    /// and the tuning is valid.
    pub fn new(
        waypoints: Vec<[f64; 3]>,
        guidance: Guidance3d,
        heading: HeadingPid,
        depth: DepthController,
        speed: Box<dyn Controller>,
    ) -> ControlResult<Self> {
        if waypoints.len() < 2 {
            return Err(ControlError::param("waypoints", format!("{} waypoints: need at least 2", waypoints.len())));
        }
        if let Some(i) = waypoints.iter().flatten().position(|v| !v.is_finite()) {
            return Err(ControlError::param("waypoints", format!("waypoint coordinate {i} is not finite")));
        }
        if let Some(i) = waypoints.windows(2).position(|w| w[0][0] == w[1][0] && w[0][1] == w[1][1]) {
            return Err(ControlError::param(
                "waypoints",
                format!("waypoints {i} and {} are at one horizontal position: a leg needs a heading", i + 1),
            ));
        }
        let g = guidance;
        for (name, v, min) in [
            ("lookahead", g.lookahead_h, f64::MIN_POSITIVE),
            ("depth_lead", g.lookahead_v, 0.0),
            ("gamma", g.gamma_h, 0.0),
            ("switch_radius", g.switch_radius, f64::MIN_POSITIVE),
            ("max_crab_deg", g.max_crab, 0.0),
        ] {
            if !(v >= min && v.is_finite()) {
                return Err(ControlError::param(name, format!("{name} = {v}: must be finite and >= {min}")));
            }
        }
        Ok(AuvWaypoints { waypoints, guidance, heading, depth, speed, leg: 0, beta: 0.0, errors: [0.0; 3] })
    }

    /// The active leg: from waypoint `leg` to `leg + 1`.
    pub fn leg(&self) -> usize {
        self.leg
    }

    /// The leg errors [x_e, y_e, z_e] (m) of the last step.
    pub fn errors(&self) -> [f64; 3] {
        self.errors
    }
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

impl Controller for AuvWaypoints {
    vesselsim_core::saved_as!(AuvWaypoints);

    fn name(&self) -> &'static str {
        "auv_autopilot"
    }

    fn control(&mut self, t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let p = [obs.eta[0], obs.eta[1], obs.eta[2]];
        let g = self.guidance;
        let last = self.waypoints.len() - 2;
        while self.leg < last {
            let (a, b) = (self.waypoints[self.leg], self.waypoints[self.leg + 1]);
            let (_, _, e) = path_errors_3d(a, b, p);
            if distance(b, p) < g.switch_radius || e[0] >= distance(a, b) {
                self.leg += 1;
            } else {
                break;
            }
        }
        let (a, b) = (self.waypoints[self.leg], self.waypoints[self.leg + 1]);
        let (pi_h, _, e) = path_errors_3d(a, b, p);
        let y_e = e[1];
        self.heading.psi_d = pi_h - self.beta - (y_e / g.lookahead_h).atan();
        let rate = g.gamma_h * g.lookahead_h * y_e / g.lookahead_h.hypot(y_e);
        self.beta = (self.beta + dt * rate).clamp(-g.max_crab, g.max_crab);
        let frac = ((e[0] + g.lookahead_v) / distance(a, b)).clamp(0.0, 1.0);
        self.depth.set_depth(a[2] + frac * (b[2] - a[2]));
        self.errors = e;
        self.heading.control(t, dt, obs, u);
        self.depth.control(t, dt, obs, u);
        self.speed.control(t, dt, obs, u);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("auv_autopilot.leg".into(), self.leg as f64));
        out.push(("auv_autopilot.x_e".into(), self.errors[0]));
        out.push(("auv_autopilot.y_e".into(), self.errors[1]));
        out.push(("auv_autopilot.z_e".into(), self.errors[2]));
        out.push(("auv_autopilot.crab".into(), self.beta));
        self.heading.recorded(out);
        self.depth.recorded(out);
        self.speed.recorded(out);
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference {
            heading: Some(self.heading.psi_d),
            cross_track: Some(self.errors[1]),
            ..Default::default()
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
