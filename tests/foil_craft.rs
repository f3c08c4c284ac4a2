//! The foil-borne craft under `foil_height` (book §7.2; foilcat.md): LQ with integral action on
//! heave, roll and pitch through the three foils' servos, designed on the craft's own
//! linearisation. Calm water: a height set-point change; head seas: the open-loop craft (servos
//! held at their equilibrium) is neutrally stable and drifts away, the closed loop holds height
//! and attitude (the achieved RMS is printed and asserted).

use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const DEG: f64 = std::f64::consts::PI / 180.0;
const DT: f64 = 0.01;

fn map(pairs: &[(&str, f64)]) -> ParamMap {
    pairs.iter().map(|(k, v)| (k.to_string(), ParamValue::Number(*v))).collect()
}

fn craft(params: &ParamMap, controller: Option<&ParamMap>) -> Box<dyn AnyFleet> {
    let (mut f, _) = registry::fleet("foil_craft", params, 1, StepConfig { dt: DT, method: Method::Rk4 }, 0).unwrap();
    if let Some(p) = controller {
        let c = registry::controller("foil_height", p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
    }
    f
}

/// Runs `seconds` and returns per step (t, z, φ, θ) while the craft is in its domain.
fn fly(f: &mut dyn AnyFleet, seconds: f64) -> Vec<[f64; 4]> {
    let mut snap = Snapshot::default();
    let mut out = Vec::new();
    for _ in 0..(seconds / DT).round() as usize {
        f.step(1);
        if f.n_diverged() > 0 {
            break;
        }
        f.snapshot(&mut snap);
        let e = snap.eta[0];
        out.push([snap.t, e[2], e[3], e[4]]);
    }
    out
}

fn rms(rows: &[[f64; 4]], col: usize, reference: f64, from: f64) -> f64 {
    let v: Vec<f64> = rows.iter().filter(|r| r[0] >= from).map(|r| r[col] - reference).collect();
    (v.iter().map(|e| e * e).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn foil_height_climbs_to_a_new_flying_height_in_calm_water() {
    // from 0.25 m to 0.30 m above the surface; level attitude held throughout
    let mut f = craft(&ParamMap::new(), Some(&map(&[("height", 0.30)])));
    let rows = fly(f.as_mut(), 15.0);
    assert_eq!(rows.len(), 1500, "the craft left its domain: {:?}", f.statuses()[0]);
    let last = rows.last().unwrap();
    assert!((last[1] + 0.30).abs() < 1e-4, "z = {}", last[1]);
    assert!(last[2].abs() < 1e-4 && last[3].abs() < 1e-4, "{last:?}");
    let peak_pitch = rows.iter().map(|r| r[3].abs()).fold(0.0, f64::max);
    let overshoot = rows.iter().map(|r| -r[1] - 0.30).fold(f64::MIN, f64::max);
    let t90 = rows.iter().find(|r| -r[1] >= 0.295).map(|r| r[0]).unwrap();
    eprintln!(
        "climb 0.25 -> 0.30 m: 90 % at {t90:.2} s, overshoot {:.2} mm, peak pitch {:.2} deg",
        overshoot * 1e3,
        peak_pitch / DEG
    );
    // measured: 90 % at 0.29 s, overshoot 7.6 mm (the integral action), peak pitch 0.63 deg
    assert!(t90 < 1.0 && overshoot < 0.01 && peak_pitch < 2.0 * DEG);
}

#[test]
fn foil_height_holds_height_and_attitude_in_head_seas() {
    // a regular head sea, 5 cm amplitude, 3 m long (encounter period 0.49 s at 4 m/s)
    let sea = map(&[("wave_amplitude", 0.05), ("wave_length", 3.0), ("wave_heading", std::f64::consts::PI)]);
    // open loop: the servos hold their calm-water equilibrium; the craft is neutrally stable in
    // height, roll and flight-path angle, and the waves walk it away
    let mut open = craft(&sea, None);
    let drift = fly(open.as_mut(), 60.0);
    let open_excursion = drift.iter().map(|r| (r[1] + 0.25).abs()).fold(0.0, f64::max);
    let open_left = open.n_diverged() > 0;
    // closed loop
    let mut closed = craft(&sea, Some(&ParamMap::new()));
    let rows = fly(closed.as_mut(), 60.0);
    assert_eq!(rows.len(), 6000, "left its domain: {:?}", closed.statuses()[0]);
    let (z, phi, theta) = (rms(&rows, 1, -0.25, 10.0), rms(&rows, 2, 0.0, 10.0), rms(&rows, 3, 0.0, 10.0));
    let mean_z = rows.iter().filter(|r| r[0] >= 10.0).map(|r| r[1]).sum::<f64>() / 5001.0;
    eprintln!(
        "head seas 5 cm / 3 m: open loop {} (max height error {:.3} m); closed loop RMS height {:.2} mm (mean {:.2} mm off), roll {:.3} deg, pitch {:.3} deg",
        if open_left { format!("left the water after {:.1} s", drift.len() as f64 * DT) } else { "stayed".into() },
        open_excursion,
        z * 1e3,
        (mean_z + 0.25) * 1e3,
        phi / DEG,
        theta / DEG
    );
    assert!(open_left || open_excursion > 0.1, "the open-loop craft should drift away");
    // measured: RMS height 6.6 mm (the wave's elevation RMS is 35 mm), roll 0.12 deg, pitch 0.48 deg
    assert!(z < 0.01 && phi < 0.25 * DEG && theta < 0.75 * DEG, "RMS {z} m, {phi} rad, {theta} rad");
    assert!((mean_z + 0.25).abs() < 1e-3, "integral action: mean height {mean_z}");
}
