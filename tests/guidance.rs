//! Waypoint following with LOS guidance and the PID course autopilot on the Mariner
//! (control.md §8.2 closed-loop test).

use vesselsim::control::guidance::path_errors;
use vesselsim::control::{HeadingPid, HeadingPidGains, LosAutopilot, LosLaw};
use vesselsim::core::prelude::*;
use vesselsim::core::recorder::Snapshot;

const DEG: f64 = std::f64::consts::PI / 180.0;
const WP: [[f64; 2]; 4] = [[0.0, 0.0], [2000.0, 0.0], [4000.0, 2000.0], [4000.0, 5000.0]];

/// (switch times, y_e at 300 s and 600 s, final |y_e|) of a 2500 s run with `law`.
fn run(law: LosLaw) -> (Vec<f64>, f64, f64, f64) {
    let l = 160.93;
    let gains = HeadingPidGains { ki: 0.0, ..HeadingPidGains::mariner() };
    let pid = HeadingPid::new(gains, 0.0, 20.0 * DEG).unwrap();
    let los = LosAutopilot::new(WP.to_vec(), 4.0 * l, 2.0 * l, law, pid).unwrap();
    let mut f = Fleet::new(Mariner::default(), 1, StepConfig::default(), 0).unwrap();
    let mut x = *f.state(0).unwrap();
    x[4] = 300.0;
    f.set_state(0, x).unwrap();
    f.set_controller(0, Some(Box::new(los))).unwrap();
    let mut snap = Snapshot::default();
    let (mut switches, mut leg, mut ye) = (Vec::new(), 0usize, [0.0; 2]);
    let extra = |s: &Snapshot, name: &str| s.extras[0].iter().find(|(k, _)| k == name).map(|e| e.1);
    for k in 1..=25_000u64 {
        f.step(1);
        f.snapshot(&mut snap);
        let now = extra(&snap, "los.leg").unwrap() as usize;
        if now != leg {
            // the switch happened in the control call at the start of this step
            switches.push(snap.t - 0.1);
            leg = now;
        }
        let (x, y) = (snap.eta[0][0], snap.eta[0][1]);
        if k == 3000 || k == 6000 {
            ye[(k / 3000 - 1) as usize] = path_errors(WP[leg], WP[leg + 1], x, y).2;
        }
    }
    let (x, y) = (snap.eta[0][0], snap.eta[0][1]);
    assert_eq!(leg, 2, "on the final leg");
    (switches, ye[0], ye[1], path_errors(WP[2], WP[3], x, y).2.abs())
}

#[test]
fn mariner_follows_the_waypoints_with_los() {
    // lookahead LOS, Δ = 4L, R = 2L, PD course autopilot, rudder ±20 deg: switches at 225.8 s and
    // 603.1 s; y_e(300) = -53.30 m, y_e(600) = 8.143 m; a steady |y_e| = 8.59 m on the last leg
    // (the Mariner's built-in yaw asymmetry)
    let (sw, y300, y600, y_end) = run(LosLaw::Lookahead);
    assert_eq!(sw.len(), 2, "{sw:?}");
    assert!((sw[0] - 225.8).abs() < 0.05 && (sw[1] - 603.1).abs() < 0.05, "{sw:?}");
    assert!((y300 - -53.30).abs() < 0.005 && (y600 - 8.143).abs() < 0.0005, "{y300} {y600}");
    assert!((y_end - 8.59).abs() < 0.005, "{y_end}");
}

#[test]
fn integral_los_removes_most_of_the_offset() {
    // ILOS κ = 0.2: switches 226.0 / 604.1 s, final |y_e| = 1.36 m and still decreasing (±5 %)
    let (sw, _, _, y_end) = run(LosLaw::Integral { kappa: 0.2 });
    assert!((sw[0] - 226.0).abs() < 0.05 && (sw[1] - 604.1).abs() < 0.05, "{sw:?}");
    assert!((y_end / 1.36 - 1.0).abs() <= 0.05, "{y_end}");
}
