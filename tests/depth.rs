//! `depth` on the nonlinear AUVs (Fossen 1994 §4.4.3, Example 4.8): SIMS sliding mode designed
//! on each craft's own pitch/depth linearisation takes the NPS AUV II and REMUS 100 from the
//! surface to 10 m on a consistent reference and holds them there; the spec's linear-model
//! run is `vesselsim_control::depth`'s test.

use vesselsim::core::fleet::{StepConfig, VesselStatus};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn the_auvs_dive_to_a_depth_and_hold_it() {
    for (model, method) in [("nps_auv", "sims"), ("remus100", "sims"), ("nps_auv", "pid"), ("remus100", "pid")] {
        let dt = 0.05;
        let (mut f, _) =
            registry::fleet(model, &ParamMap::new(), 1, StepConfig { dt, method: Method::Rk4 }, 0).unwrap();
        let p: ParamMap =
            [("depth".to_string(), ParamValue::Number(10.0)), ("method".to_string(), ParamValue::Text(method.into()))]
                .into();
        let c = registry::controller("depth", &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
        let info = f.info();
        let plane = info.stern_plane.unwrap().command;
        let limit = info.inputs[plane].limits.unwrap()[1];
        let mut snap = Snapshot::default();
        let (mut max_theta, mut max_plane, mut worst_late) = (0.0f64, 0.0f64, 0.0f64);
        let mut cmd = vec![0.0; info.inputs.len()];
        let mut rec = Vec::new();
        for k in 0..(300.0 / dt) as usize {
            f.step(1);
            f.snapshot(&mut snap);
            f.inputs_into(&mut cmd).unwrap();
            max_plane = max_plane.max(cmd[plane].abs());
            max_theta = max_theta.max(snap.eta[0][4].abs());
            rec.clear();
            f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
            let z_d = rec.iter().find(|(n, _)| n == "depth.z_d").unwrap().1;
            if k as f64 * dt >= 200.0 {
                worst_late = worst_late.max((snap.eta[0][2] - z_d).abs());
            }
        }
        assert_eq!(f.n_diverged(), 0, "{model}");
        let z = snap.eta[0][2];
        eprintln!(
            "{model} {method}: z(300) = {z:.4} m, |z - z_d| after 200 s <= {worst_late:.2e} m, max|theta| {:.2} deg, max|delta_s| {:.2} deg",
            max_theta / DEG,
            max_plane / DEG
        );
        // measured: within 9.5e-7 m / 6.2e-7 m (NPS AUV, sims / pid) and 6.2e-8 m / 1.9e-6 m
        // (REMUS) of z_d after 200 s
        assert!((z - 10.0).abs() < 1e-4 && worst_late < 1e-5, "{model}: z = {z}, {worst_late}");
        assert!(max_plane <= limit && max_theta < 30.0 * DEG, "{model}");
    }
    let (m, _) = registry::fleet("mariner", &ParamMap::new(), 1, StepConfig::default(), 0).unwrap();
    let p: ParamMap = [("depth".to_string(), ParamValue::Number(10.0))].into();
    let e = registry::controller("depth", &p, &VesselContext::of(m.as_ref())).err().unwrap();
    assert!(e.to_string().contains("depth needs a model with a stern plane"), "{e}");
}

/// `auv_autopilot` on REMUS 100: heading 45°, depth 15 m and 1.8 m/s at once, each law on its
/// own actuator; all three are held after 300 s.
#[test]
fn remus_holds_heading_depth_and_speed_at_once() {
    let (mut f, _) =
        registry::fleet("remus100", &ParamMap::new(), 1, StepConfig { dt: 0.05, method: Method::Rk4 }, 0).unwrap();
    let p: ParamMap = [
        ("heading_deg".to_string(), ParamValue::Number(45.0)),
        ("depth".to_string(), ParamValue::Number(15.0)),
        ("speed".to_string(), ParamValue::Number(1.8)),
    ]
    .into();
    let c = registry::controller("auv_autopilot", &p, &VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f.step(6000);
    let mut snap = Snapshot::default();
    f.snapshot(&mut snap);
    let (eta, nu) = (snap.eta[0], snap.nu[0]);
    eprintln!("REMUS after 300 s: psi {:.4} deg, z {:.4} m, u {:.5} m/s", eta[5] / DEG, eta[2], nu[0]);
    assert!((eta[5] - 45.0 * DEG).abs() < 0.01 * DEG, "psi {}", eta[5] / DEG);
    assert!((eta[2] - 15.0).abs() < 1e-3, "z {}", eta[2]);
    assert!((nu[0] - 1.8).abs() < 1e-4, "u {}", nu[0]);
    let e = registry::controller("auv_autopilot", &ParamMap::new(), &VesselContext::of(f.as_ref())).err().unwrap();
    assert!(e.to_string().starts_with("depth: required"), "{e}");
}

/// A submerged model has no free surface: REMUS 100 with its stern plane held at −3° rises and
/// would fly on above the water (z = −7.8 m after 100 s); it is stopped as out of its domain
/// when its hull has left the water, z < −D/2, in both attitude forms and on the lane path.
#[test]
fn an_auv_that_leaves_the_water_is_out_of_its_domain() {
    for model in ["remus100", "remus100_quat"] {
        for lanes in [true, false] {
            let (mut f, _) =
                registry::fleet(model, &ParamMap::new(), 4, StepConfig { dt: 0.05, method: Method::Rk4 }, 0).unwrap();
            f.set_lanes(lanes);
            let mut u = vec![0.0; 4 * 3];
            for i in 0..4 {
                u[i * 3 + 1] = if i == 2 { 0.0 } else { -3.0 * DEG };
                u[i * 3 + 2] = 1525.0;
            }
            f.set_inputs(&u).unwrap();
            f.step(2000);
            let st = f.statuses();
            for (i, s) in st.iter().enumerate() {
                match s {
                    VesselStatus::Diverged { t, reason, .. } if i != 2 => {
                        assert!(reason.contains("the hull has left the water"), "{model} {i}: {reason}");
                        assert!(*t > 1.0 && *t < 100.0, "{model}: t = {t}");
                    }
                    VesselStatus::Active if i == 2 => {}
                    other => panic!("{model} lanes {lanes} vessel {i}: {other:?}"),
                }
            }
        }
    }
}
