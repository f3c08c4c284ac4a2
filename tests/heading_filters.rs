//! Wave filtering in front of the heading autopilot (Fossen 1994 §6.1.1–6.1.2): with 1° RMS
//! of first-order wave-frequency yaw in the measured heading, the notch + low-pass at the
//! encounter frequency and the dead-band both cut the rudder activity (its standard deviation) of `heading_pid` on the
//! Mariner, while the ship still holds its heading.

use vesselsim::core::fleet::StepConfig;
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

fn run(filter: &[(&str, ParamValue)]) -> (f64, f64) {
    let (mut f, _) =
        registry::fleet("mariner", &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 3).unwrap();
    let mut p: ParamMap = [("heading_deg".to_string(), ParamValue::Number(10.0))].into();
    p.extend(filter.iter().map(|(k, v)| (k.to_string(), v.clone())));
    let c = registry::controller("heading_pid", &p, &VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    let wf: ParamMap =
        [("sigma_yaw_deg".to_string(), ParamValue::Number(1.0)), ("omega0".to_string(), ParamValue::Number(0.7))]
            .into();
    f.add_disturbance(0, registry::disturbance("wave_frequency_motion", &wf).unwrap()).unwrap();
    let mut snap = Snapshot::default();
    let (mut sum, mut rudder2, mut err, mut n) = (0.0, 0.0, 0.0f64, 0.0);
    let mut u = [0.0];
    for k in 0..12_000 {
        f.step(1);
        if k >= 6000 {
            f.inputs_into(&mut u).unwrap();
            f.snapshot(&mut snap);
            sum += u[0];
            rudder2 += u[0] * u[0];
            err = err.max((snap.eta[0][5].to_degrees() - 10.0).abs());
            n += 1.0;
        }
    }
    let mean = sum / n;
    ((rudder2 / n - mean * mean).max(0.0).sqrt().to_degrees(), err)
}

#[test]
fn wave_filters_calm_the_rudder() {
    let (raw, raw_err) = run(&[]);
    let (notch, notch_err) =
        run(&[("wave_filter", ParamValue::Text("notch".into())), ("notch_omega", ParamValue::Number(0.7))]);
    let (db, db_err) =
        run(&[("wave_filter", ParamValue::Text("deadband".into())), ("deadband_deg", ParamValue::Number(2.0))]);
    eprintln!(
        "rudder std over 600-1200 s: unfiltered {raw:.3} deg, notch {notch:.3} deg, dead-band {db:.3} deg; \
         worst true heading error {raw_err:.3} / {notch_err:.3} / {db_err:.3} deg"
    );
    // measured: 1.589 deg unfiltered, 0.189 (-88 %) notch, 0.323 (-80 %) dead-band; the dead-band
    // lets the heading wander within its 2 deg (worst 1.77 deg), the notch holds 0.11 deg
    assert!(notch < 0.2 * raw && db < 0.3 * raw, "{raw} {notch} {db}");
    assert!(notch_err < 0.2 && db_err < 2.0 + raw_err, "{notch_err} {db_err}");
    let (m, _) = registry::fleet("mariner", &ParamMap::new(), 1, StepConfig::default(), 0).unwrap();
    let p: ParamMap = [("deadband_deg".to_string(), ParamValue::Number(1.0))].into();
    let e = registry::controller("heading_pid", &p, &VesselContext::of(m.as_ref())).err().unwrap();
    assert!(e.to_string().starts_with("deadband_deg: not with wave_filter = \"none\""), "{e}");
}
