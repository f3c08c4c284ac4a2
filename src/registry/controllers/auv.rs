//! `auv_autopilot`: heading, depth and speed of a torpedo AUV at once (Fossen 1994 §4.4), each
//! law on the actuator it owns — `heading_pid` on the rudder, `depth` on the stern plane,
//! `speed` on the shaft — each designed on the craft itself.

use super::depth::build_depth;
use super::heading::build_heading_pid;
use super::speed::build_speed;
use super::VesselContext;
use crate::params::{check_keys_of, ParamError, ParamMap, ParamSpec, ParamValue};
use crate::registry::{spec, spec_named};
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
        description: "depth set-point (down), required",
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
];

pub(super) fn build_auv_autopilot(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, AUV_AUTOPILOT_PARAMS, &[])?;
    let pick = |pairs: &[(&str, &str)]| -> ParamMap {
        pairs.iter().filter_map(|(from, to)| p.get(*from).map(|v| (to.to_string(), v.clone()))).collect()
    };
    let mut heading = pick(&[("heading_deg", "heading_deg"), ("heading_omega_n", "omega_n")]);
    let omega = spec_named(AUV_AUTOPILOT_PARAMS, "heading_omega_n").default.unwrap_or(1.0);
    heading.entry("omega_n".into()).or_insert(ParamValue::Number(omega));
    let depth = pick(&[("depth", "depth"), ("depth_method", "method")]);
    let speed = pick(&[("speed", "speed")]);
    // each part's errors name the autopilot's own key
    let rename = |map: &'static [(&'static str, &'static str)]| {
        move |e: ParamError| {
            let key =
                map.iter().find(|(_, inner)| *inner == e.key).map_or(e.key.clone(), |(outer, _)| outer.to_string());
            ParamError::new(key, e.message)
        }
    };
    let parts = vec![
        build_heading_pid(&heading, vessel).map_err(rename(&[("heading_omega_n", "omega_n")]))?,
        build_depth(&depth, vessel).map_err(rename(&[("depth_method", "method")]))?,
        build_speed(&speed, vessel).map_err(rename(&[]))?,
    ];
    Ok(Box::new(ControllerStack::new("auv_autopilot", parts)))
}
