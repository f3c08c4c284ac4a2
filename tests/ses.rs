//! Ride control of the SES-X (book §7.1; ses.md) in an irregular head sea: the heave
//! acceleration RMS with the vent shut (open loop) against `ses_ride`'s passive
//! cushion-pressure feedback and its LQ alternative (the achieved reductions are printed and
//! asserted).

use vesselsim::core::fleet::StepConfig;
use vesselsim::core::integrator::Method;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const DT: f64 = 0.005;

/// A JONSWAP head sea (γ 3.3) on the VERES rows, its phases from seed 1.
fn sea(hs: f64, tp: f64) -> ParamMap {
    vesselsim::seas::ses_head_sea(hs, tp, 3.3, 1).unwrap()
}

/// RMS of the heave acceleration (m/s²) and of the pressure perturbation over 20–120 s.
fn ride(params: &ParamMap, controller: Option<ParamMap>) -> (f64, f64, f64) {
    let (mut f, _) = registry::fleet("ses", params, 1, StepConfig { dt: DT, method: Method::Rk4 }, 0).unwrap();
    if let Some(p) = controller {
        let c = registry::controller("ses_ride", &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
    }
    let (mut x, mut u, mut d) = (vec![0.0; 5], vec![0.0; 4], vec![0.0; 5]);
    let (mut acc2, mut mu2, mut vent2, mut k) = (0.0, 0.0, 0.0, 0usize);
    for step in 0..(120.0 / DT) as usize {
        f.step(1);
        if step as f64 * DT < 20.0 {
            continue;
        }
        f.states_into(&mut x).unwrap();
        f.inputs_into(&mut u).unwrap();
        f.derivative_of(0, f.t(), &x, &u, &mut d).unwrap();
        acc2 += d[2] * d[2];
        mu2 += x[4] * x[4];
        vent2 += u[0] * u[0];
        k += 1;
    }
    assert_eq!(f.n_diverged(), 0);
    let n = k as f64;
    ((acc2 / n).sqrt(), (mu2 / n).sqrt(), (vent2 / n).sqrt())
}

#[test]
fn ride_control_reduces_the_heave_acceleration_in_head_seas() {
    // JONSWAP H_s = 0.3 m, T_p = 2 s: the sea's energy reaches the heave-cushion ("ride") band,
    // omega_e 15-25 rad/s at 22 kn
    let s = sea(0.3, 2.0);
    let (open, mu_open, _) = ride(&s, None);
    let (passive, mu_passive, vent_passive) = ride(&s, Some(ParamMap::new()));
    let lq: ParamMap = [("method".to_string(), ParamValue::Text("lq".into()))].into();
    let (lq_acc, mu_lq, vent_lq) = ride(&s, Some(lq));
    let cut = |a: f64| 100.0 * (1.0 - a / open);
    eprintln!(
        "heave acceleration RMS: open loop {open:.4} m/s^2 (pressure RMS {mu_open:.4}); passive {passive:.4} m/s^2 \
         (-{:.1} %, pressure {mu_passive:.4}, vent RMS {vent_passive:.3} m^2); lq {lq_acc:.4} m/s^2 (-{:.1} %, \
         pressure {mu_lq:.4}, vent RMS {vent_lq:.3} m^2)",
        cut(passive),
        cut(lq_acc)
    );
    // measured: open 0.739 m/s^2; passive (gain 3) 0.156 (-78.9 %); lq (0.3 m/s^2, 0.2 m^2) 0.139 (-81.2 %)
    assert!(cut(passive) > 70.0 && cut(lq_acc) > 70.0, "{open} {passive} {lq_acc}");
    assert!(mu_passive < 0.3 * mu_open && mu_lq < 0.3 * mu_open);
    // well inside the vent's travel (+-1 m^2 about a 1 m^2 mean opening)
    assert!(vent_passive < 0.2 && vent_lq < 0.2);
}

#[test]
fn ses_ride_needs_a_cushion_and_checks_its_keys() {
    let (f, _) = registry::fleet("mariner", &ParamMap::new(), 1, StepConfig::default(), 0).unwrap();
    let e = registry::controller("ses_ride", &ParamMap::new(), &VesselContext::of(f.as_ref())).err().unwrap();
    assert!(e.to_string().contains("air cushion"), "{e}");
    let (s, _) = registry::fleet("ses", &ParamMap::new(), 1, StepConfig::default(), 0).unwrap();
    let ctx = VesselContext::of(s.as_ref());
    let bad: ParamMap = [("method".to_string(), ParamValue::Text("pid".into()))].into();
    assert!(registry::controller("ses_ride", &bad, &ctx).err().unwrap().to_string().contains("allowed"));
    let mixed: ParamMap =
        [("gain".to_string(), ParamValue::Number(2.0)), ("method".to_string(), ParamValue::Text("lq".into()))].into();
    assert!(registry::controller("ses_ride", &mixed, &ctx).err().unwrap().to_string().contains("only with"));
    let travel: ParamMap = [("vent_area_max".to_string(), ParamValue::Number(0.5))].into();
    assert!(registry::controller("ses_ride", &travel, &ctx).err().unwrap().to_string().contains("below the mean"));
}
