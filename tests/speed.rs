//! `speed` on the craft with a shaft command (control.md §7.1–7.2): the identified
//! feed-forward holds the surge equilibrium the linearisation finds, and PI and sliding-mode
//! laws take the Esso Osaka, the container ship and REMUS 100 to a new speed and hold it.

use vesselsim::control::speed::identify_surge;
use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

fn fleet(model: &str, dt: f64) -> Box<dyn AnyFleet> {
    registry::fleet(model, &ParamMap::new(), 1, StepConfig { dt, method: Method::Rk4 }, 0).unwrap().0
}

/// The Esso Osaka at n = 0.68 rev/s settles at u = 4.34430096702863 m/s
/// (abkowitz_esso_osaka.md, the surge equilibrium `sway_yaw` uses): the feed-forward the
/// speed law identifies there is that shaft speed.
#[test]
fn the_feed_forward_is_the_surge_equilibrium() {
    let f = fleet("esso_osaka", 0.1);
    let m = identify_surge(f.as_ref(), 4.34430096702863, 1.288).unwrap();
    assert!((m.n_ff / 0.68 - 1.0).abs() < 1e-9, "n_ff = {}", m.n_ff);
    assert!(m.a < 0.0 && m.b > 0.0, "{m:?}");
    let e = identify_surge(f.as_ref(), 20.0, 1.288).unwrap_err().to_string();
    assert!(e.starts_with("speed: value 20 m/s: the shaft cannot hold it"), "{e}");
    let e = identify_surge(fleet("mariner", 0.1).as_ref(), 5.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("no shaft command"), "{e}");
}

/// From the nominal speed to 1.2 times it (and the container ship down to 0.8 times), with the
/// rudder midships (the course-unstable tanker needs a heading autopilot beside): the laws
/// settle and keep the shaft inside its limits; the time to 90 % of the change is printed.
#[test]
fn pi_and_sliding_mode_reach_and_hold_a_new_speed() {
    let craft = [
        ("esso_osaka", 1.2, 0.5, 4000.0),
        ("container", 1.2, 0.1, 1500.0),
        ("container", 0.8, 0.1, 1500.0),
        ("remus100", 1.2, 0.05, 300.0),
    ];
    for (model, ratio, dt, seconds) in craft {
        for method in ["pi", "smc"] {
            let mut f = fleet(model, dt);
            let info = f.info();
            let shaft = info.shaft.unwrap().command;
            let u0 = info.nominal_speed.unwrap();
            let target = ratio * u0;
            let p: ParamMap = [
                ("speed".to_string(), ParamValue::Number(target)),
                ("method".to_string(), ParamValue::Text(method.into())),
            ]
            .into();
            let c = registry::controller("speed", &p, &VesselContext::of(f.as_ref())).unwrap();
            f.set_controller(0, Some(c)).unwrap();
            let mut snap = Snapshot::default();
            let mut t90 = None;
            let limit = info.inputs[shaft].limits.unwrap();
            let mut cmd = vec![0.0; info.inputs.len()];
            for _ in 0..(seconds / dt) as usize {
                f.step(1);
                f.snapshot(&mut snap);
                f.inputs_into(&mut cmd).unwrap();
                assert!(cmd[shaft] >= limit[0] && cmd[shaft] <= limit[1], "{model} {method}: {}", cmd[shaft]);
                if t90.is_none() && (snap.nu[0][0] - u0) / (target - u0) >= 0.9 {
                    t90 = Some(snap.t);
                }
            }
            assert_eq!(f.n_diverged(), 0, "{model} {method}");
            let u = snap.nu[0][0];
            eprintln!(
                "{model} {method}: {u0:.3} -> {target:.3} m/s, 90 % at {} s, final {u:.9} (v {:.3e})",
                t90.map_or("-".into(), |t| format!("{t:.1}")),
                snap.nu[0][1]
            );
            // PI: integral action, exact; the sliding-mode law has none and keeps the error its
            // model mismatch leaves (−φ artanh(Δ/η), §7.1): the surge model is identified in
            // straight running, and with the rudder midships the single-screw Esso Osaka drifts
            // (v = 0.056 m/s), which changes its surge balance (measured 3.9e-6 relative)
            let tolerance = if method == "pi" { 1e-6 } else { 1e-5 };
            assert!((u / target - 1.0).abs() < tolerance, "{model} {method}: u = {u} vs {target}");
        }
    }
}

/// Speed-scheduled heading gains (control.md §7.3): the Mariner started at half its design
/// speed gets K_p = 5.79546 and K_d = 221.007 from its own K, T rescaled to U/U0 = 0.5, and the
/// gains follow the speed as the ship accelerates back to U0 (K_p → 1.44887).
#[test]
fn heading_gains_follow_the_measured_speed() {
    let mut f = fleet("mariner", 0.1);
    let info = f.info();
    let u0 = info.nominal_speed.unwrap();
    let mut x = info.nominal_state.clone();
    x[0] = 0.5 * u0;
    f.set_states(&x).unwrap();
    let p: ParamMap = [
        ("heading_deg".to_string(), ParamValue::Number(10.0)),
        ("speed_scheduling".to_string(), ParamValue::Number(1.0)),
    ]
    .into();
    let c = registry::controller("heading_pid", &p, &VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    let gains = |f: &dyn AnyFleet| {
        let mut rec = Vec::new();
        f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
        let get = |k: &str| rec.iter().find(|(n, _)| n == k).unwrap().1;
        (get("heading_pid.kp"), get("heading_pid.kd"))
    };
    f.step(1);
    let (kp, kd) = gains(f.as_ref());
    assert!((kp / 5.79546 - 1.0).abs() < 1e-4 && (kd / 221.007 - 1.0).abs() < 1e-4, "{kp} {kd}");
    f.step(20_000);
    let (kp, _) = gains(f.as_ref());
    let mut snap = Snapshot::default();
    f.snapshot(&mut snap);
    assert!((snap.nu[0][0] / u0 - 1.0).abs() < 1e-3, "u = {}", snap.nu[0][0]);
    assert!((kp / 1.44887 - 1.0).abs() < 2e-3, "{kp}");
    assert!((snap.eta[0][5].to_degrees() - 10.0).abs() < 0.01, "psi {}", snap.eta[0][5].to_degrees());
    let mut bad = p.clone();
    bad.insert("kp".into(), ParamValue::Number(1.0));
    let e = registry::controller("heading_pid", &bad, &VesselContext::of(f.as_ref())).err().unwrap().to_string();
    assert!(e.starts_with("kp:") || e.starts_with("speed_scheduling:"), "{e}");
}

/// (shaft command std (rpm), mean speed − U_d (m/s), speed std (m/s)) of the container ship
/// under `speed` with `method` in a head sea (H_s 3 m, T_p 9 s), over 1500 s after 500 s.
fn head_sea(method: &str) -> (f64, f64, f64) {
    let mut f = fleet("container", 0.1);
    let sea: ParamMap = [
        ("hs", 3.0),
        ("tp", 9.0),
        ("direction_deg", 180.0),
        ("components", 100.0),
        ("length", 175.0),
        ("beam", 25.4),
        ("draft", 8.5),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), ParamValue::Number(*v)))
    .collect();
    f.add_disturbance(0, registry::disturbance("waves", &sea).unwrap()).unwrap();
    let u0 = f.info().nominal_speed.unwrap();
    let p: ParamMap = [("method".to_string(), ParamValue::Text(method.into()))].into();
    let c = registry::controller("speed", &p, &VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f.step(5000);
    let shaft = f.info().shaft.unwrap().command;
    let mut cmd = vec![0.0; f.info().inputs.len()];
    let mut snap = Snapshot::default();
    let (mut n1, mut n2, mut u1, mut u2, mut k) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..15_000 {
        f.step(1);
        f.inputs_into(&mut cmd).unwrap();
        f.snapshot(&mut snap);
        let (n, u) = (cmd[shaft], snap.nu[0][0]);
        (n1, n2, u1, u2, k) = (n1 + n, n2 + n * n, u1 + u, u2 + u * u, k + 1.0);
    }
    assert_eq!(f.n_diverged(), 0, "{method}");
    let sd = |s1: f64, s2: f64| (s2 / k - (s1 / k).powi(2)).max(0.0).sqrt();
    (sd(n1, n2), u1 / k - u0, sd(u1, u2))
}

/// Cruising (Fossen 1994 §6.2.3) in a head sea: the shaft no longer works against the
/// wave-frequency surge — its command varies less than a tenth as much as under the PI law
/// (measured 5.06 rpm → 0.012 rpm RMS), which does not steady the speed anyway (0.076 and 0.075
/// m/s RMS) — while the mean speed stays within 0.5 % of U_d (−0.001 m/s).
#[test]
fn cruising_calms_the_shaft_in_a_head_sea() {
    let (pi_n, pi_du, pi_su) = head_sea("pi");
    let (cr_n, cr_du, cr_su) = head_sea("cruise");
    let u0 = fleet("container", 0.1).info().nominal_speed.unwrap();
    eprintln!(
        "head sea: shaft std pi {pi_n:.3} rpm, cruise {cr_n:.3} rpm; mean speed error {pi_du:.4} / {cr_du:.4} m/s; \
         speed std {pi_su:.4} / {cr_su:.4} m/s"
    );
    assert!(cr_n < 0.1 * pi_n, "shaft std {pi_n} -> {cr_n}");
    assert!(cr_du.abs() < 0.005 * u0 && pi_du.abs() < 0.005 * u0, "{pi_du} {cr_du}");
}
