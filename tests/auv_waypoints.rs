//! `auv_autopilot` with `waypoints` (control.md §8.3): REMUS 100 follows a 3-D waypoint list —
//! adaptive LOS in azimuth, the depth set-point moved along each leg — through every leg.

use vesselsim::control::guidance::path_errors_3d;
use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const WAYPOINTS: [[f64; 3]; 4] = [[0.0, 0.0, 5.0], [150.0, 0.0, 10.0], [250.0, 100.0, 10.0], [250.0, 250.0, 5.0]];

fn remus() -> Box<dyn AnyFleet> {
    registry::fleet("remus100", &ParamMap::new(), 1, StepConfig { dt: 0.05, method: Method::Rk4 }, 0).unwrap().0
}

fn autopilot(
    f: &dyn AnyFleet,
    extra: &[(&str, ParamValue)],
) -> Result<Box<dyn vesselsim::core::controller::Controller>, String> {
    let mut p = ParamMap::new();
    p.insert("waypoints".into(), ParamValue::List(WAYPOINTS.iter().flatten().copied().collect()));
    for (k, v) in extra {
        p.insert(k.to_string(), v.clone());
    }
    registry::controller("auv_autopilot", &p, &VesselContext::of(f)).map_err(|e| e.to_string())
}

/// From the surface at the first waypoint, REMUS 100 passes every waypoint (the legs switch in
/// order, measured at 87.5 s and 172.6 s) and, 40 s into the last leg (a 90° turn and a 5 m
/// climb), follows it to 1 m across and 0.5 m in depth (measured 0.57 m and 0.36 m).
#[test]
fn remus_follows_a_3d_waypoint_list() {
    let mut f = remus();
    let c = autopilot(f.as_ref(), &[]).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    let mut snap = Snapshot::default();
    let mut rec = Vec::new();
    let mut switches = Vec::new();
    let mut leg = 0.0;
    let (mut worst_y, mut worst_z) = (0.0f64, 0.0f64);
    for step in 0..8000 {
        f.step(1);
        f.snapshot(&mut snap);
        rec.clear();
        f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
        let get = |k: &str| rec.iter().find(|(n, _)| n == k).unwrap().1;
        if get("auv_autopilot.leg") != leg {
            leg = get("auv_autopilot.leg");
            switches.push(snap.t);
            (worst_y, worst_z) = (0.0, 0.0);
        }
        if leg == 2.0 && step % 20 == 0 {
            let p = [snap.eta[0][0], snap.eta[0][1], snap.eta[0][2]];
            let (_, _, e) = path_errors_3d(WAYPOINTS[2], WAYPOINTS[3], p);
            let along = (e[0] / 150.0).clamp(0.0, 1.0);
            let z_path = 10.0 - 5.0 * along;
            if snap.t > switches.last().unwrap() + 40.0 && along < 1.0 {
                worst_y = worst_y.max(e[1].abs());
                worst_z = worst_z.max((p[2] - z_path).abs());
            }
        }
    }
    eprintln!("switches at {switches:?} s; last leg: |y_e| <= {worst_y:.3} m, |z - z_path| <= {worst_z:.3} m");
    assert_eq!(f.n_diverged(), 0);
    assert_eq!(switches.len(), 2, "legs switched at {switches:?}");
    assert!(worst_y < 1.0 && worst_z < 0.5, "|y_e| {worst_y}, |dz| {worst_z}");
}

/// The guidance's keys and the set-points it replaces are refused where they do not belong.
#[test]
fn waypoint_keys_are_checked() {
    let f = remus();
    let e = autopilot(f.as_ref(), &[("depth", ParamValue::Number(3.0))]).err().unwrap();
    assert!(e.contains("depth") && e.contains("guidance"), "{e}");
    let mut p = ParamMap::new();
    p.insert("depth".into(), ParamValue::Number(3.0));
    p.insert("lookahead".into(), ParamValue::Number(30.0));
    let e = registry::controller("auv_autopilot", &p, &VesselContext::of(f.as_ref())).err().unwrap().to_string();
    assert!(e.contains("lookahead") && e.contains("only with waypoints"), "{e}");
    p.remove("lookahead");
    p.insert("waypoints".into(), ParamValue::List(vec![0.0, 0.0, 1.0, 5.0]));
    p.remove("depth");
    let e = registry::controller("auv_autopilot", &p, &VesselContext::of(f.as_ref())).err().unwrap().to_string();
    assert!(e.contains("waypoints") && e.contains("4 numbers"), "{e}");
    p.insert("waypoints".into(), ParamValue::List(vec![0.0, 0.0, 1.0, 0.0, 0.0, 5.0]));
    let e = registry::controller("auv_autopilot", &p, &VesselContext::of(f.as_ref())).err().unwrap().to_string();
    assert!(e.contains("horizontal position"), "{e}");
}
