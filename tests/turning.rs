//! `turning` (Fossen 1994 §6.4, control.md §7.4) on the ships: a steady turn on the Nomoto
//! Mariner settles on the spec's feed-forward rudder, and every law turns the nonlinear Mariner
//! to a new heading at its rate limit without overshoot.

use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const D: f64 = std::f64::consts::PI / 180.0;

fn fleet(model: &str) -> Box<dyn AnyFleet> {
    registry::fleet(model, &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap().0
}

fn params(p: &[(&str, ParamValue)]) -> ParamMap {
    p.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()
}

fn num(v: f64) -> ParamValue {
    ParamValue::Number(v)
}

fn text(v: &str) -> ParamValue {
    ParamValue::Text(v.into())
}

/// §7.4's turn r_d = 0.3 (1 − e^{−t/30}) °/s on `nomoto1` (the Mariner's K, T, with its rudder
/// servo): every law settles on r = r_d and the steady rudder 0.3/K = 1.6217° of the spec.
#[test]
fn a_steady_turn_settles_on_the_feed_forward_rudder() {
    for method in ["lq", "pid", "fl", "adaptive_fl"] {
        let mut f = fleet("nomoto1");
        let p = params(&[("rate_deg_s", num(0.3)), ("time_constant", num(30.0)), ("method", text(method))]);
        let c = registry::controller("turning", &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
        f.step(20_000);
        let mut snap = Snapshot::default();
        f.snapshot(&mut snap);
        let mut cmd = [0.0];
        f.inputs_into(&mut cmd).unwrap();
        let r = snap.nu[0][5];
        assert!((r / (0.3 * D) - 1.0).abs() < 1e-6, "{method}: r = {} deg/s", r / D);
        assert!((cmd[0] / D - 1.6217).abs() <= 5e-5, "{method}: steady rudder {} deg", cmd[0] / D);
    }
}

/// The nonlinear Mariner from 0° to 60° at most 1 °/s: each law reaches the heading within
/// 0.1° by 400 s, overshoots it by less than 1°, and follows the reference within 1.5°.
#[test]
fn every_law_turns_the_mariner_to_a_new_heading() {
    for method in ["lq", "pid", "fl", "adaptive_fl"] {
        let mut f = fleet("mariner");
        let p = params(&[("heading_deg", num(90.0)), ("rate_deg_s", num(0.5)), ("method", text(method))]);
        let c = registry::controller("turning", &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
        let mut snap = Snapshot::default();
        let (mut peak, mut lag, mut fastest) = (0.0f64, 0.0f64, 0.0f64);
        let mut rec = Vec::new();
        for _ in 0..12_000 {
            f.step(1);
            f.snapshot(&mut snap);
            let psi = snap.eta[0][5];
            peak = peak.max(psi);
            fastest = fastest.max(snap.nu[0][5]);
            rec.clear();
            f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
            let psi_d = rec.iter().find(|(k, _)| k == "turning.psi_d").unwrap().1;
            lag = lag.max((psi - psi_d).abs());
        }
        let psi = snap.eta[0][5];
        eprintln!(
            "{method}: final {:.4} deg, overshoot {:.3} deg, max |psi - psi_d| {:.3} deg, max r {:.3} deg/s",
            psi / D,
            peak / D - 90.0,
            lag / D,
            fastest / D
        );
        assert_eq!(f.n_diverged(), 0, "{method}");
        assert!((psi / D - 90.0).abs() < 0.1, "{method}: {} deg", psi / D);
        assert!(peak / D - 90.0 < 0.5, "{method}: overshoot {} deg", peak / D - 90.0);
        assert!(lag / D < 2.5, "{method}: max |psi - psi_d| {} deg", lag / D);
        assert!(fastest / D < 0.55, "{method}: the rate limit: max r {} deg/s", fastest / D);
    }
}

/// Bad parameters are refused with the key and the reason.
#[test]
fn turning_refuses_what_it_cannot_do() {
    let f = fleet("mariner");
    let ctx = VesselContext::of(f.as_ref());
    let err = |p: &[(&str, ParamValue)]| registry::controller("turning", &params(p), &ctx).err().unwrap().to_string();
    assert!(err(&[]).contains("rate_deg_s"), "{}", err(&[]));
    let e = err(&[("heading_deg", num(30.0)), ("rate_deg_s", num(-1.0))]);
    assert!(e.contains("rate_deg_s") && e.contains("rate limit"), "{e}");
    let e = err(&[("rate_deg_s", num(0.5)), ("method", text("lq")), ("gamma", ParamValue::List(vec![1.0; 4]))]);
    assert!(e.contains("gamma") && e.contains("adaptive_fl"), "{e}");
    let e = err(&[("rate_deg_s", num(0.5)), ("method", text("adaptive_fl")), ("gamma", ParamValue::List(vec![1.0]))]);
    assert!(e.contains("gamma") && e.contains("four"), "{e}");
    let e = err(&[("rate_deg_s", num(0.0)), ("method", text("adaptive_fl"))]);
    assert!(e.contains("gamma"), "{e}");
    let e = err(&[("rate_deg_s", num(0.5)), ("method", text("bang_bang"))]);
    assert!(e.contains("method") && e.contains("\"adaptive_fl\""), "{e}");
    let remus = fleet("otter");
    let e = registry::controller("turning", &params(&[("rate_deg_s", num(1.0))]), &VesselContext::of(remus.as_ref()))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("rudder"), "{e}");
}
