//! `auv_autopilot`: heading, depth and speed of a torpedo AUV at once (Fossen 1994 §4.4), each
//! law on the actuator it owns — `heading_pid` on the rudder, `depth` on the stern plane,
//! `speed` on the shaft — each designed on the craft itself; with `waypoints`, 3-D waypoint
//! following (control.md §8.3) sets the heading and depth.

use super::depth::{build_depth, depth_controller};
use super::heading::{build_heading_pid, heading_pid};
use super::speed::build_speed;
use super::VesselContext;
use crate::params::{check_keys_of, list, number_of, ParamError, ParamMap, ParamSpec, ParamValue, DEG};
use crate::registry::from_control;
use crate::registry::{spec, spec_named};
use vesselsim_control::auv_guidance::{AuvWaypoints, Guidance3d};
use vesselsim_control::stack::ControllerStack;
use vesselsim_core::controller::Controller;

pub(super) const AUV_AUTOPILOT_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "heading set-point"),
    spec!(
        "heading_omega_n",
        "rad/s",
        1.0,
        1e-4,
        10.0,
        "heading PID's closed-loop natural frequency (Nomoto pole placement on the craft's linearisation)"
    ),
    ParamSpec {
        name: "depth",
        unit: "m",
        default: None,
        range: [-1e4, 1e4],
        description: "depth set-point (down), required without waypoints",
    },
    ParamSpec {
        name: "depth_method",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description: "the depth law: \"sims\" (default) or \"pid\" (see depth)",
    },
    ParamSpec {
        name: "speed",
        unit: "m/s",
        default: None,
        range: [1e-3, 100.0],
        description: "surge speed set-point (default: the vessel's nominal speed)",
    },
    ParamSpec {
        name: "waypoints",
        unit: "m",
        default: None,
        range: [-1e7, 1e7],
        description: "3-D waypoints [x1, y1, z1, x2, y2, z2, ...] (NED, z down): follow them (control.md 8.3) instead of heading_deg and depth",
    },
    spec!("lookahead", "m", 20.0, 1e-3, 1e6, "waypoints: horizontal LOS lookahead Delta_h"),
    ParamSpec {
        name: "depth_lead",
        unit: "m",
        default: None,
        range: [0.0, 1e6],
        description: "waypoints: the depth set-point is the path's depth this far ahead along the leg (default: U0 (2 zeta + 1)/omega, the distance the depth law's third-order reference lags a ramp by)",
    },
    spec!("crab_gamma", "1/s", 0.001, 0.0, 10.0, "waypoints: adaptation gain of the crab-angle estimate"),
    spec!("max_crab_deg", "deg", 20.0, 0.0, 90.0, "waypoints: projection bound of the crab-angle estimate"),
    spec!("switch_radius", "m", 5.0, 1e-3, 1e6, "waypoints: the next leg starts inside this sphere around the waypoint"),
];

pub(super) fn build_auv_autopilot(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, AUV_AUTOPILOT_PARAMS, &[])?;
    let pick = |pairs: &[(&str, &str)]| -> ParamMap {
        pairs.iter().filter_map(|(from, to)| p.get(*from).map(|v| (to.to_string(), v.clone()))).collect()
    };
    let mut heading = pick(&[("heading_deg", "heading_deg"), ("heading_omega_n", "omega_n")]);
    let omega = spec_named(AUV_AUTOPILOT_PARAMS, "heading_omega_n").default.unwrap_or(1.0);
    heading.entry("omega_n".into()).or_insert(ParamValue::Number(omega));
    let mut depth = pick(&[("depth", "depth"), ("depth_method", "method")]);
    let speed = pick(&[("speed", "speed")]);
    let waypoints = match list(p, "waypoints")? {
        None => {
            if let Some(k) = ["lookahead", "depth_lead", "crab_gamma", "max_crab_deg", "switch_radius"]
                .iter()
                .find(|k| p.contains_key(**k))
            {
                return Err(ParamError::new(*k, "only with waypoints"));
            }
            None
        }
        Some(w) => {
            if let Some(k) = ["heading_deg", "depth"].iter().find(|k| p.contains_key(**k)) {
                return Err(ParamError::new(*k, "not with waypoints: the guidance sets it"));
            }
            if w.len() < 6 || w.len() % 3 != 0 {
                return Err(ParamError::new(
                    "waypoints",
                    format!("{} numbers: give x, y, z of two or more waypoints", w.len()),
                ));
            }
            let w: Vec<[f64; 3]> = w.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
            depth.insert("depth".into(), ParamValue::Number(w[0][2]));
            Some(w)
        }
    };
    // each part's errors name the autopilot's own key
    let rename = |map: &'static [(&'static str, &'static str)]| {
        move |e: ParamError| {
            let key =
                map.iter().find(|(_, inner)| *inner == e.key).map_or(e.key.clone(), |(outer, _)| outer.to_string());
            ParamError::new(key, e.message)
        }
    };
    if let Some(waypoints) = waypoints {
        let v = |n: &str| number_of(p, spec_named(AUV_AUTOPILOT_PARAMS, n));
        let guidance = Guidance3d {
            lookahead_h: v("lookahead")?,
            lookahead_v: match crate::params::number(
                p,
                "depth_lead",
                spec_named(AUV_AUTOPILOT_PARAMS, "depth_lead").range,
            )? {
                Some(l) => l,
                None => {
                    let u0 = vessel.info.nominal_speed.unwrap_or(0.0);
                    let d = |n: &str| spec_named(super::depth::DEPTH_PARAMS, n).default.unwrap_or(f64::NAN);
                    u0 * (2.0 * d("zeta") + 1.0) / d("omega_n")
                }
            },
            gamma_h: v("crab_gamma")?,
            max_crab: v("max_crab_deg")? * DEG,
            switch_radius: v("switch_radius")?,
        };
        let h = heading_pid(&heading, vessel).map_err(rename(&[("heading_omega_n", "omega_n")]))?;
        let d = depth_controller(&depth, vessel).map_err(rename(&[("depth_method", "method")]))?;
        let s = build_speed(&speed, vessel).map_err(rename(&[]))?;
        return AuvWaypoints::new(waypoints, guidance, h, d, s)
            .map(|c| Box::new(c) as Box<dyn Controller>)
            .map_err(from_control);
    }
    let parts = vec![
        build_heading_pid(&heading, vessel).map_err(rename(&[("heading_omega_n", "omega_n")]))?,
        build_depth(&depth, vessel).map_err(rename(&[("depth_method", "method")]))?,
        build_speed(&speed, vessel).map_err(rename(&[]))?,
    ];
    Ok(Box::new(ControllerStack::new("auv_autopilot", parts)))
}
