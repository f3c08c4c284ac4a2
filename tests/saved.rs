//! A saved fleet (what Python pickles) continues bit-identically: every controller kind of the
//! registry, and every disturbance kind, through `SavedFleet` bytes and back.

use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext, CONTROLLERS};
use vesselsim::saved::SavedFleet;

/// Models tried, in order, for a controller kind that builds with its default parameters.
const VESSELS: &[&str] = &[
    "mariner",
    "remus100",
    "osv",
    "otter",
    "rigid_body",
    "rigid_body_actuated",
    "ses",
    "foil_craft",
    "supply",
    "tanker",
    "nps_auv",
];

fn num(pairs: &[(&str, f64)]) -> ParamMap {
    pairs.iter().map(|(k, v)| (k.to_string(), ParamValue::Number(*v))).collect()
}

/// Parameters a kind needs beyond its defaults.
fn params_for(kind: &str) -> ParamMap {
    let mut p = ParamMap::new();
    match kind {
        "los" => {
            p = num(&[("lookahead", 400.0), ("acceptance_radius", 200.0)]);
            p.insert("waypoints".into(), ParamValue::List(vec![0.0, 0.0, 2000.0, 500.0, 4000.0, 0.0]));
        }
        "depth" => {
            p = num(&[("depth", 20.0)]);
        }
        "turning" => {
            p = num(&[("rate_deg_s", 0.5)]);
        }
        "joystick" => {
            p.insert("tau".into(), ParamValue::List(vec![1e3, 0.0, 0.0, 0.0, 0.0, 1e2]));
        }
        "auv_autopilot" => {
            p.insert("waypoints".into(), ParamValue::List(vec![0.0, 0.0, 20.0, 300.0, 100.0, 25.0]));
        }
        _ => {}
    }
    p
}

fn state(f: &dyn AnyFleet) -> Vec<u64> {
    let mut x = vec![0.0; f.len() * f.nx()];
    f.states_into(&mut x).unwrap();
    let mut u = vec![0.0; f.len() * f.n_inputs()];
    f.inputs_into(&mut u).unwrap();
    x.iter().chain(&u).map(|v| v.to_bits()).collect()
}

fn recorded(f: &dyn AnyFleet) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    for i in 0..f.len() {
        if let Some(c) = f.controller_of(i).unwrap() {
            let mut v = Vec::new();
            c.recorded(&mut v);
            out.extend(v.into_iter().map(|(k, x)| (k, x.to_bits())));
        }
    }
    out
}

/// Step `fleet` 40 steps, save and rebuild it, then step both 60 more: they must agree bit
/// for bit (states, commands, the controllers' recorded values, diverged statuses).
fn continues_identically(vessel: &str, params: &ParamMap, mut fleet: Box<dyn AnyFleet>, what: &str) {
    fleet.step(40);
    let bytes = SavedFleet::new(vessel, params, fleet.as_ref(), 7, None, vec![]).unwrap().to_bytes().unwrap();
    let (mut copy, _) = SavedFleet::from_bytes(&bytes).unwrap().rebuild().unwrap();
    assert_eq!(state(fleet.as_ref()), state(copy.as_ref()), "{what}: restored state");
    assert_eq!(copy.t(), fleet.t(), "{what}: time");
    fleet.step(60);
    copy.step(60);
    assert_eq!(state(fleet.as_ref()), state(copy.as_ref()), "{what}: 60 steps after restoring");
    assert_eq!(recorded(fleet.as_ref()), recorded(copy.as_ref()), "{what}: recorded values");
    assert_eq!(fleet.n_diverged(), copy.n_diverged(), "{what}: statuses");
}

#[test]
fn every_controller_kind_continues_identically_after_saving() {
    let config = StepConfig { dt: 0.1, method: Method::Rk4 };
    let mut missing = Vec::new();
    for entry in CONTROLLERS {
        let p = params_for(entry.name);
        let mut done = false;
        for vessel in VESSELS {
            let (mut fleet, _) = registry::fleet(vessel, &ParamMap::new(), 3, config, 7).unwrap();
            let Ok(c) = registry::controller(entry.name, &p, &VesselContext::of(fleet.as_ref())) else { continue };
            for i in 0..3 {
                fleet.set_controller(i, Some(c.boxed_clone())).unwrap();
            }
            continues_identically(vessel, &ParamMap::new(), fleet, &format!("{} on {vessel}", entry.name));
            done = true;
            break;
        }
        if !done {
            missing.push(entry.name);
        }
    }
    assert!(missing.is_empty(), "controller kinds not tested (no vessel builds them by default): {missing:?}");
}

#[test]
fn every_disturbance_kind_and_adams_bashforth_history_continue_identically() {
    // AB2 carries the previous derivative across steps: it must be saved too
    let config = StepConfig { dt: 0.1, method: Method::AdamsBashforth2 };
    let mut wind = num(&[("speed", 12.0), ("direction_deg", 60.0)]);
    wind.insert("gust".into(), ParamValue::Text("harris".into()));
    let kinds: [(&str, ParamMap); 5] = [
        ("current", num(&[("speed", 0.5), ("direction_deg", 30.0)])),
        ("gauss_markov_current", num(&[("speed", 0.5), ("mu", 0.01), ("sigma", 0.1)])),
        (
            "waves",
            num(&[("hs", 3.0), ("tp", 9.0), ("components", 20.0), ("length", 160.0), ("beam", 23.0), ("draft", 8.0)]),
        ),
        ("wind", wind),
        ("wave_frequency_motion", num(&[("sigma_north", 0.5), ("sigma_yaw_deg", 1.0)])),
    ];
    let vessel = "mariner";
    let params: ParamMap = [("Nr".to_string(), ParamValue::List(vec![-166e-5, -150e-5, -180e-5]))].into();
    let (mut fleet, _) = registry::fleet(vessel, &params, 3, config, 7).unwrap();
    for (kind, p) in &kinds {
        let d = registry::disturbance(kind, p).unwrap_or_else(|e| panic!("{kind}: {e}"));
        for i in 0..3 {
            fleet.add_disturbance(i, d.boxed_clone()).unwrap();
        }
    }
    let c = registry::controller("heading_pid", &num(&[("heading_deg", 30.0)]), &VesselContext::of(fleet.as_ref()))
        .unwrap();
    fleet.set_controller(0, Some(c)).unwrap();
    continues_identically(vessel, &params, fleet, "every disturbance on per-vessel Mariners, AB2");
}

#[test]
fn damaged_or_foreign_bytes_are_errors_not_panics() {
    let (fleet, _) = registry::fleet("mariner", &ParamMap::new(), 2, StepConfig::default(), 0).unwrap();
    let bytes =
        SavedFleet::new("mariner", &ParamMap::new(), fleet.as_ref(), 0, None, vec![]).unwrap().to_bytes().unwrap();
    for cut in [0, 1, 10, bytes.len() / 2, bytes.len() - 1] {
        let e = SavedFleet::from_bytes(&bytes[..cut]).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains("not a saved vesselsim fleet"), "{cut}: {e}");
    }
    assert!(SavedFleet::from_bytes(b"hello world, not a fleet at all").is_err());
}
