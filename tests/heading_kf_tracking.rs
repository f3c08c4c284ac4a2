//! `heading_kf` driven by the wave-frequency tracker (Fossen 1994 §6.1.5, control.md §9.4): a
//! Kalman wave filter tuned to the wrong wave frequency lets the rudder chase the waves; with
//! `wave_tracking = 1` the tracker finds the encounter frequency, the filter is re-tuned to it,
//! and the rudder calms down as much as with a filter tuned right from the start.

use vesselsim::core::fleet::StepConfig;
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

/// (rudder std over 600–1200 s (deg), worst true heading error (deg), the filter's final ω₀)
/// of the Mariner with 1° RMS of wave-frequency yaw at 0.7 rad/s under `heading_kf` with `p`.
fn run(p: &[(&str, f64)]) -> (f64, f64, Option<f64>) {
    let (mut f, _) =
        registry::fleet("mariner", &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 3).unwrap();
    let mut cp: ParamMap = [("heading_deg".to_string(), ParamValue::Number(10.0))].into();
    cp.extend(p.iter().map(|(k, v)| (k.to_string(), ParamValue::Number(*v))));
    let c = registry::controller("heading_kf", &cp, &VesselContext::of(f.as_ref())).unwrap();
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
    let mut rec = Vec::new();
    f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
    let omega = rec.iter().find(|(k, _)| k == "heading_kf.omega0").map(|x| x.1);
    let mean = sum / n;
    ((rudder2 / n - mean * mean).max(0.0).sqrt().to_degrees(), err, omega)
}

/// Tuned to 1.4 rad/s for waves at 0.7 rad/s, the filter lets through 1.089° RMS of rudder
/// (0.278° tuned right); with the tracker (its pre-filter at ω_f = 1 rad/s) it re-tunes itself to
/// 0.770 rad/s and the rudder drops to 0.319° (measured). The tracker estimates the mean frequency
/// of what passes its pre-filter, which for the wave-yaw spectrum lies above the peak: 10 % here,
/// 14 % with the spec's default ω_f = 4 (0.800 rad/s, rudder 0.621°).
#[test]
fn the_tracker_retunes_a_mistuned_wave_filter() {
    let (right, right_err, _) = run(&[("wave_omega0", 0.7)]);
    let (wrong, wrong_err, _) = run(&[("wave_omega0", 1.4)]);
    let (tracked, tracked_err, omega) = run(&[("wave_omega0", 1.4), ("wave_tracking", 1.0), ("tracker_omega_f", 1.0)]);
    let omega = omega.unwrap();
    eprintln!(
        "rudder std: tuned {right:.3} deg, mistuned {wrong:.3} deg, mistuned + tracker {tracked:.3} deg (omega0 -> \
         {omega:.4} rad/s); worst heading error {right_err:.3} / {wrong_err:.3} / {tracked_err:.3} deg"
    );
    assert!((omega / 0.7 - 1.0).abs() < 0.12, "tracked omega0 {omega}");
    assert!(tracked < 0.4 * wrong && tracked < 1.25 * right, "{right} {wrong} {tracked}");
    assert!(tracked_err < 0.5, "{tracked_err}");
}
