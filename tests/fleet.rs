//! Fleet behaviour across crates: determinism over thread counts, divergence isolation, current
//! drift, and the heading autopilot on the Mariner.
#![allow(clippy::excessive_precision)]

use vesselsim::control::{HeadingPid, HeadingPidGains, ZigZag};
use vesselsim::core::prelude::*;
use vesselsim::core::rand_core::RngCore;
use vesselsim::env::ConstantCurrent;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A disturbance with a random (per-vessel stream) yaw moment, to make determinism testable.
#[derive(Clone)]
struct RandomYawMoment {
    n: f64,
}

impl Disturbance for RandomYawMoment {
    fn name(&self) -> &'static str {
        "random_yaw_moment"
    }
    fn advance(&mut self, _t: f64, _dt: f64, rng: &mut dyn RngCore) {
        self.n = (rng.next_u64() as f64 / u64::MAX as f64 - 0.5) * 2e7;
    }
    fn add_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        loads.tau[5] += self.n;
    }
    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(self.clone())
    }
}

/// Produces NaN loads from time `t0` on.
#[derive(Clone)]
struct PoisonAfter {
    t0: f64,
}

impl Disturbance for PoisonAfter {
    fn name(&self) -> &'static str {
        "poison"
    }
    fn add_loads(&self, t: f64, _eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        if t >= self.t0 {
            loads.tau[1] = f64::NAN;
        }
    }
    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(self.clone())
    }
}

/// Records which pool thread advanced it (no loads).
#[derive(Clone)]
struct ThreadSpy(std::sync::Arc<std::sync::Mutex<std::collections::BTreeSet<usize>>>);

impl Disturbance for ThreadSpy {
    fn name(&self) -> &'static str {
        "thread_spy"
    }
    fn advance(&mut self, _t: f64, _dt: f64, _rng: &mut dyn RngCore) {
        if let Some(i) = rayon::current_thread_index() {
            self.0.lock().unwrap().insert(i);
        }
    }
    fn add_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6], _loads: &mut Loads) {}
    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(self.clone())
    }
}

fn random_fleet(n: usize, threads: usize) -> Fleet<Mariner> {
    let mut fleet = Fleet::new(Mariner::default(), n, StepConfig { dt: 0.1, method: Method::Rk4 }, 42).unwrap();
    fleet.set_threads(Some(threads)).unwrap();
    for i in 0..n {
        fleet.add_disturbance(i, Box::new(RandomYawMoment { n: 0.0 })).unwrap();
        fleet.set_controller(i, Some(Box::new(ZigZag::new(10.0 * DEG, (5.0 + i as f64 % 7.0) * DEG)))).unwrap();
    }
    fleet
}

#[test]
fn same_seed_is_bit_identical_on_one_and_two_threads() {
    let n = 257;
    let mut a = random_fleet(n, 1);
    let mut b = random_fleet(n, 2);
    a.step(500);
    b.step(250);
    b.step(250);
    let mut distinct = 0;
    for i in 0..n {
        let (xa, xb) = (a.state(i).unwrap(), b.state(i).unwrap());
        for k in 0..7 {
            assert_eq!(xa[k].to_bits(), xb[k].to_bits(), "vessel {i} state {k}");
        }
        if i > 0 && a.state(i).unwrap()[5] != a.state(i - 1).unwrap()[5] {
            distinct += 1;
        }
    }
    // the random loads differ per vessel: trajectories are not all the same
    assert!(distinct > n / 2);
    // and a different seed gives a different result
    let mut c = Fleet::new(Mariner::default(), 1, StepConfig::default(), 43).unwrap();
    c.add_disturbance(0, Box::new(RandomYawMoment { n: 0.0 })).unwrap();
    c.set_controller(0, Some(Box::new(ZigZag::new(10.0 * DEG, 5.0 * DEG)))).unwrap();
    c.step(500);
    assert_ne!(c.state(0).unwrap()[5], a.state(0).unwrap()[5]);
}

#[test]
fn a_diverged_vessel_is_frozen_and_the_rest_go_on() {
    let mut fleet = Fleet::new(Mariner::default(), 3, StepConfig::default(), 0).unwrap();
    fleet.add_disturbance(1, Box::new(PoisonAfter { t0: 5.05 })).unwrap();
    fleet.step(100);
    assert_eq!(fleet.status(0).unwrap(), &VesselStatus::Active);
    assert_eq!(fleet.status(2).unwrap(), &VesselStatus::Active);
    match fleet.status(1).unwrap() {
        VesselStatus::Diverged { t, reason, .. } => {
            assert!((t - 5.1).abs() < 1e-12, "diverged at {t}");
            assert!(reason.contains("non-finite state"), "{reason}");
        }
        s => panic!("vessel 1 should be diverged, is {s:?}"),
    }
    // frozen at its last finite state (t = 5.0), which equals the healthy vessel's at 5.0 s
    let frozen = *fleet.state(1).unwrap();
    assert!(frozen.iter().all(|v| v.is_finite()));
    let mut reference = Fleet::new(Mariner::default(), 1, StepConfig::default(), 0).unwrap();
    reference.step(50);
    assert_eq!(&frozen, reference.state(0).unwrap());
    // the healthy vessels went on to 10 s
    assert!((fleet.state(0).unwrap()[3] - frozen[3]) > 30.0);
    let report = fleet.report(100, 1.0);
    assert_eq!(report.diverged.len(), 1);
    assert_eq!(report.diverged[0].0, 1);
}

#[test]
fn ground_track_drifts_with_the_current() {
    // Heading-holding autopilot (psi_d = 0), with and without a 1 m/s current towards 60 deg.
    // Relative-velocity hydrodynamics make the water-relative motion independent of a constant
    // current, so the ground tracks differ by exactly v_c * t (up to the integrator's error).
    let beta = 60.0 * DEG;
    let t_end = 600.0;
    let run = |current: bool| {
        let mut f = Fleet::new(Mariner::default(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap();
        f.set_controller(0, Some(Box::new(HeadingPid::new(HeadingPidGains::mariner(), 0.0, 40.0 * DEG).unwrap())))
            .unwrap();
        if current {
            let c = ConstantCurrent::new(1.0, beta).unwrap();
            // start with the same velocity through the water: over ground = nominal + current
            let [uc, vc] = c.body_components(0.0);
            let mut x0 = *f.state(0).unwrap();
            x0[0] += uc;
            x0[1] += vc;
            f.set_state(0, x0).unwrap();
            f.add_disturbance(0, Box::new(c)).unwrap();
        }
        f.step((t_end / 0.1) as u64);
        *f.state(0).unwrap()
    };
    let still = run(false);
    let drift = run(true);
    let dx = drift[3] - still[3];
    let dy = drift[4] - still[4];
    assert!((dx - t_end * beta.cos()).abs() < 1e-3, "north drift {dx} vs {}", t_end * beta.cos());
    assert!((dy - t_end * beta.sin()).abs() < 1e-3, "east drift {dy} vs {}", t_end * beta.sin());
    // heading is held, and the velocity over ground is water velocity + current (body axes)
    assert!(drift[5].abs() < 1.0 * DEG);
    let psi = drift[5];
    let uc = (beta - psi).cos();
    let vc = (beta - psi).sin();
    assert!((drift[0] - still[0] - uc).abs() < 1e-3 && (drift[1] - still[1] - vc).abs() < 1e-3);
}

#[test]
fn heading_autopilot_turns_the_mariner_to_30_degrees() {
    // Documented tuning: HeadingPidGains::mariner() (Nomoto pole placement, omega_n = 0.05, zeta = 1),
    // rudder limit 40 deg, RK4 dt 0.1, step of the set-point from 0 to 30 deg at t = 0.
    let mut f = Fleet::new(Mariner::default(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap();
    f.set_controller(0, Some(Box::new(HeadingPid::new(HeadingPidGains::mariner(), 30.0 * DEG, 40.0 * DEG).unwrap())))
        .unwrap();
    let mut max_psi = f64::MIN;
    let mut settled_from = None;
    for k in 0..12000 {
        f.step(1);
        let psi = f.state(0).unwrap()[5] / DEG;
        max_psi = max_psi.max(psi);
        if (psi - 30.0).abs() > 1.0 {
            settled_from = None;
        } else if settled_from.is_none() {
            settled_from = Some((k + 1) as f64 * 0.1);
        }
    }
    let overshoot = max_psi - 30.0;
    let settled = settled_from.expect("settles within 1 deg");
    eprintln!("heading step 0 -> 30 deg: overshoot {overshoot:.3} deg, settled (±1 deg) from t = {settled:.1} s");
    assert!(overshoot < 5.0, "overshoot {overshoot} deg");
    // the slowest closed-loop pole is the integral one, -0.00665 rad/s (control.md §2.4): a time
    // constant of 150 s, so the last degrees of the overshoot decay slowly; measured 402.4 s
    assert!(settled < 450.0, "settling time {settled} s");
    let final_psi = f.state(0).unwrap()[5] / DEG;
    // integral action removes the steady error the Y0, N0 bias terms would leave
    assert!((final_psi - 30.0).abs() < 0.05, "heading at 1200 s {final_psi}");
}

#[test]
fn wind_from_port_pushes_the_mariner_to_starboard() {
    // a beam wind from port (towards east, heading north) drifts the ship east relative to calm
    use vesselsim::params::{ParamMap, ParamValue};
    let mut p = ParamMap::new();
    p.insert("speed".into(), ParamValue::Number(25.0));
    p.insert("direction_deg".into(), ParamValue::Number(90.0));
    p.insert("loa".into(), ParamValue::Number(161.0));
    p.insert("beam".into(), ParamValue::Number(23.0));
    p.insert("a_lateral".into(), ParamValue::Number(2000.0));
    p.insert("a_frontal".into(), ParamValue::Number(400.0));
    let wind = vesselsim::registry::disturbance("wind", &p).unwrap();
    let run = |with_wind: bool| {
        let mut f = Fleet::new(Mariner::default(), 1, StepConfig::default(), 0).unwrap();
        f.set_controller(0, Some(Box::new(HeadingPid::new(HeadingPidGains::mariner(), 0.0, 40.0 * DEG).unwrap())))
            .unwrap();
        if with_wind {
            f.add_disturbance(0, wind.boxed_clone()).unwrap();
        }
        f.step(3000);
        *f.state(0).unwrap()
    };
    let (calm, windy) = (run(false), run(true));
    assert!(windy[4] - calm[4] > 1.0, "east drift {}", windy[4] - calm[4]);
}

#[test]
fn controllers_see_the_wave_frequency_motion_in_the_measured_heading() {
    use std::sync::{Arc, Mutex};
    use vesselsim::params::{ParamMap, ParamValue};
    #[derive(Clone)]
    struct Spy(Arc<Mutex<Vec<(f64, f64)>>>);
    impl Controller for Spy {
        fn name(&self) -> &'static str {
            "spy"
        }
        fn control(&mut self, _t: f64, _dt: f64, obs: &Observation, _u: &mut [f64]) {
            self.0.lock().unwrap().push((obs.eta[5], obs.state[5]));
        }
        fn boxed_clone(&self) -> Box<dyn Controller> {
            Box::new(self.clone())
        }
    }
    let mut p = ParamMap::new();
    p.insert("sigma_yaw_deg".into(), ParamValue::Number(2.0));
    let wf = vesselsim::registry::disturbance("wave_frequency_motion", &p).unwrap();
    let log = Arc::new(Mutex::new(Vec::new()));
    let mut f = Fleet::new(Mariner::default(), 1, StepConfig::default(), 0).unwrap();
    f.set_controller(0, Some(Box::new(Spy(log.clone())))).unwrap();
    f.add_disturbance(0, wf).unwrap();
    f.step(200);
    let log = log.lock().unwrap();
    // step 0 is measured before the first advance (no offset yet); afterwards the measured heading
    // differs from the true one by an offset of about 2 deg RMS
    assert_eq!(log[0].0, log[0].1);
    let d: Vec<f64> = log[1..].iter().map(|(m, t)| m - t).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    assert!(d.iter().all(|x| *x != 0.0) && rms > 0.1 * DEG && rms < 10.0 * DEG, "rms {} deg", rms / DEG);
}

#[test]
fn environment_disturbances_are_bit_identical_on_one_and_two_threads() {
    use vesselsim::params::{ParamMap, ParamValue};
    let p = |kv: &[(&str, ParamValue)]| -> ParamMap { kv.iter().map(|(k, v)| (k.to_string(), v.clone())).collect() };
    let n = ParamValue::Number;
    let dists = [
        vesselsim::registry::disturbance("gauss_markov_current", &p(&[("sigma", n(0.02))])).unwrap(),
        vesselsim::registry::disturbance(
            "wind",
            &p(&[("speed", n(15.0)), ("gust", ParamValue::Text("harris".into()))]),
        )
        .unwrap(),
        vesselsim::registry::disturbance(
            "waves",
            &p(&[
                ("components", n(30.0)),
                ("length", n(160.0)),
                ("beam", n(23.0)),
                ("draft", n(8.0)),
                ("drift_time_constant", n(200.0)),
            ]),
        )
        .unwrap(),
        vesselsim::registry::disturbance("wave_frequency_motion", &p(&[("sigma_yaw_deg", n(1.0))])).unwrap(),
    ];
    // 64 vessels: enough for the pool to split them across its threads (at least 16 per task),
    // which the spy below confirms, so the comparison can fail
    let n_vessels = 64;
    let threads_seen = std::sync::Arc::new(std::sync::Mutex::new(std::collections::BTreeSet::new()));
    let run = |threads: usize| {
        let mut f = Fleet::new(Mariner::default(), n_vessels, StepConfig::default(), 8).unwrap();
        f.set_threads(Some(threads)).unwrap();
        for i in 0..n_vessels {
            f.set_controller(i, Some(Box::new(HeadingPid::new(HeadingPidGains::mariner(), 0.3, 40.0 * DEG).unwrap())))
                .unwrap();
            for d in &dists {
                f.add_disturbance(i, d.boxed_clone()).unwrap();
            }
            f.add_disturbance(i, Box::new(ThreadSpy(threads_seen.clone()))).unwrap();
        }
        f.step(100);
        (0..n_vessels).map(|i| *f.state(i).unwrap()).collect::<Vec<_>>()
    };
    let a = run(1);
    threads_seen.lock().unwrap().clear();
    let b = run(2);
    assert_eq!(threads_seen.lock().unwrap().len(), 2, "the two-thread run used both threads");
    for i in 0..n_vessels {
        for k in 0..7 {
            assert_eq!(a[i][k].to_bits(), b[i][k].to_bits(), "vessel {i} state {k}");
        }
    }
    assert_ne!(a[0][4], a[1][4], "vessels get independent realisations");
}

#[test]
fn domain_checks_see_the_water() {
    // a 1 m/s current towards north: a Mariner heading north at 1 m/s over ground has no speed
    // through the water (the prime system divides by it), one at rest over ground has 1 m/s
    let mut f = Fleet::new(Mariner::default(), 1, StepConfig::default(), 0).unwrap();
    f.add_disturbance(0, Box::new(ConstantCurrent::new(1.0, 0.0).unwrap())).unwrap();
    let mut x = *f.state(0).unwrap();
    x[0] = 1.0;
    let e = f.set_state(0, x).unwrap_err().to_string();
    assert!(e.contains("speed through the water U = 0"), "{e}");
    x[0] = 0.0;
    f.set_state(0, x).unwrap();
    f.step(10);
    assert!(!f.status(0).unwrap().is_diverged(), "drifting with the water is inside the domain");
    // without the current the same state is outside
    let mut g = Fleet::new(Mariner::default(), 1, StepConfig::default(), 0).unwrap();
    assert!(g.set_state(0, x).unwrap_err().to_string().contains("U = 0"));
    // the tanker needs a positive surge speed through the water: 2 m/s over ground into a 2.5 m/s
    // head current is -0.5 m/s through it
    let mut t = Fleet::new(vesselsim::core::vessels::Tanker::default(), 1, StepConfig::default(), 0).unwrap();
    t.add_disturbance(0, Box::new(ConstantCurrent::new(2.5, 0.0).unwrap())).unwrap();
    let mut x = *t.state(0).unwrap();
    x[0] = 2.0;
    assert!(t.set_state(0, x).unwrap_err().to_string().contains("u_r = -0.5"));
}

#[test]
fn several_parameters_set_at_once_equal_one_after_another() {
    use vesselsim::core::fleet::AnyFleet;
    let n = 300; // several rayon tasks on two threads
    let nr: Vec<f64> = (0..n).map(|i| -0.5e-3 * (1.0 + 0.001 * i as f64)).collect();
    let yv: Vec<f64> = (0..n).map(|i| -0.0116 * (1.0 - 0.0005 * i as f64)).collect();
    let make = || {
        let mut f = Fleet::new(Mariner::default(), n, StepConfig { dt: 0.1, method: Method::Rk4 }, 1).unwrap();
        f.set_threads(Some(2)).unwrap();
        f
    };
    let (mut a, mut b) = (make(), make());
    a.set_param_elements(&[("Nr", &nr), ("Yv", &yv), ("u0", &[8.0])]).unwrap();
    b.set_param_element("Nr", &nr).unwrap();
    b.set_param_element("Yv", &yv).unwrap();
    b.set_param_element("u0", &[8.0]).unwrap();
    for f in [&mut a, &mut b] {
        for i in 0..n {
            let pid = HeadingPid::new(HeadingPidGains::mariner(), 0.0, 30.0 * DEG).unwrap();
            f.set_controller(i, Some(Box::new(pid))).unwrap();
        }
        f.step(200);
    }
    for i in 0..n {
        assert_eq!(a.model_of(i).unwrap().params(), b.model_of(i).unwrap().params(), "vessel {i}");
        assert_eq!(a.state(i).unwrap(), b.state(i).unwrap(), "vessel {i}");
    }
    // the first refused value (in index order) is reported, and nothing changes
    let mut bad = nr.clone();
    bad[250] = f64::NAN;
    bad[120] = f64::INFINITY;
    let e = a.set_param_elements(&[("Yv", &yv), ("Nr", &bad)]).unwrap_err().to_string();
    assert!(e.contains("Nr[vessel 120]"), "{e}");
    assert_eq!(a.model_of(7).unwrap().params(), b.model_of(7).unwrap().params());
}

/// Wind loads evaluated in the lanes (flow loads) equal the vessel-by-vessel path within 1e-12
/// relative over 600 s, for a gusting wind on ships of their own size, in a chunk that mixes
/// vessels with a wind, without one, with a wind beside a current (held) and with two winds
/// (not a single flow load: that chunk is evaluated vessel by vessel, as is a Blendermann wind).
#[test]
fn wind_in_lanes_equals_the_vessel_by_vessel_path() {
    use vesselsim::env::wind::{BlendermannShip, GustSpectrum, IsherwoodShip, Wind, WindCoefficients};
    let ship = |l: f64| IsherwoodShip {
        loa: l,
        beam: l / 6.0,
        a_lateral: l * l / 10.0,
        a_transverse: l * l / 40.0,
        a_superstructure: l * l / 50.0,
        perimeter: 1.2 * l,
        centroid: l / 2.0,
        masts: 2.0,
    };
    let gusting = |l: f64, beta: f64| {
        Box::new(Wind::gusting(18.0, beta, WindCoefficients::Isherwood(ship(l)), GustSpectrum::Harris, 40))
            as Box<dyn Disturbance>
    };
    let make = |lanes: bool| {
        let mut f = Fleet::new(Mariner::default(), 11, StepConfig { dt: 0.1, method: Method::Rk4 }, 5).unwrap();
        for i in 0..11 {
            f.set_input(i, vesselsim::core::vessels::MarinerInput::from([(5.0 - i as f64) * DEG])).unwrap();
            match i {
                3 => {}
                5 => {
                    f.add_disturbance(i, gusting(160.0, 1.0)).unwrap();
                    f.add_disturbance(i, Box::new(ConstantCurrent::new(0.5, 2.0).unwrap())).unwrap();
                }
                9 => {
                    f.add_disturbance(i, gusting(160.0, 1.0)).unwrap();
                    f.add_disturbance(i, gusting(100.0, -2.0)).unwrap();
                }
                10 => {
                    let s = BlendermannShip {
                        ship_type: 1,
                        a_frontal: 400.0,
                        a_lateral: 1600.0,
                        loa: 160.0,
                        s_l: 2.0,
                        s_h: 8.0,
                    };
                    f.add_disturbance(i, Box::new(Wind::new(15.0, 0.5, WindCoefficients::Blendermann(s)))).unwrap();
                }
                _ => f.add_disturbance(i, gusting(100.0 + 10.0 * i as f64, 0.4 * i as f64)).unwrap(),
            }
        }
        f.set_lanes(lanes);
        f
    };
    let (mut lanes, mut scalar) = (make(true), make(false));
    assert!(lanes.in_lanes() && !scalar.in_lanes());
    lanes.step(6000);
    scalar.step(6000);
    let nx = lanes.nx();
    let (mut a, mut b) = (vec![0.0; 11 * nx], vec![0.0; 11 * nx]);
    lanes.states_into(&mut a).unwrap();
    scalar.states_into(&mut b).unwrap();
    let calm = {
        let mut f = make(false);
        for i in 0..11 {
            f.clear_disturbances(i).unwrap();
        }
        f.step(6000);
        let mut c = vec![0.0; 11 * nx];
        f.states_into(&mut c).unwrap();
        c
    };
    let mut worst = 0.0f64;
    for i in 0..11 {
        let (ra, rb) = (&a[i * nx..(i + 1) * nx], &b[i * nx..(i + 1) * nx]);
        let scale = rb.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for k in 0..nx {
            worst = worst.max((ra[k] - rb[k]).abs() / rb[k].abs().max(1e-3 * scale));
        }
        // the wind acts (vessel 3 has none)
        let moved = (0..nx).map(|k| (rb[k] - calm[i * nx + k]).abs()).fold(0.0, f64::max);
        assert_eq!(moved > 1.0, i != 3, "vessel {i}: {moved} from the calm run");
    }
    assert!(worst <= 1e-12, "lanes vs vessel by vessel: worst relative difference {worst:e}");
    eprintln!("wind in lanes vs vessel by vessel over 600 s: worst relative difference {worst:.2e}");
}
