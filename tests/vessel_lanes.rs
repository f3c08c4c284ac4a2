//! Vessels in SIMD lanes: on every instruction-set path this CPU has (baseline, AVX2+FMA,
//! AVX-512), a fleet of a model with a lane form (the Mariner)
//! - ends a 600 s run within 1e-12 relative of the model's `f64` form integrated vessel by vessel
//!   (the lanes compute sin/cos by their own polynomial, within 2 ulp, so positions differ at
//!   round-off; measured 2.0e-16 on the baseline and AVX2+FMA paths),
//! - gives each vessel bit for bit what a fleet of that vessel alone gives (lanes never mix, the
//!   short last chunk is padded), with per-vessel parameters, a diverged neighbour frozen in its
//!   lane, and Adams–Bashforth 2 with one vessel's history reset mid-run.
//!
//! Every other registry model with a lane form ends 600 s within 1e-12 relative of the same fleet
//! stepped vessel by vessel.
//!
//! One test in its own binary: it switches the process-wide path.

use vesselsim::core::integrator::{ClassicRk4, Integrator, IntegratorState};
use vesselsim::core::lanes::{set_simd_level, SimdLevel};
use vesselsim::core::prelude::*;
use vesselsim::core::vessels::mariner::MarinerParams;
use vesselsim::core::vessels::{MarinerInput, MarinerState};
use vesselsim::params::ParamValue;
use vesselsim::registry::{controller, VesselContext};

const DEG: f64 = std::f64::consts::PI / 180.0;
const DT: f64 = 0.1;

/// Five Mariners with their own nominal speed and rudder command (one chunk of 4 and a padded one).
fn models() -> Vec<(Mariner, f64)> {
    [(7.7175, 10.0), (5.0, -20.0), (9.0, 35.0), (6.5, 5.0), (8.0, 0.0)]
        .iter()
        .map(|&(u0, rudder)| {
            let m = Mariner::from_params(&MarinerParams { u0, ..MarinerParams::default() }).unwrap();
            (m, rudder * DEG)
        })
        .collect()
}

fn fleet_of(ms: &[(Mariner, f64)], method: Method) -> Fleet<Mariner> {
    let mut f =
        Fleet::from_models(ms.iter().map(|(m, _)| m.clone()).collect(), StepConfig { dt: DT, method }, 7).unwrap();
    for (i, (_, rudder)) in ms.iter().enumerate() {
        f.set_input(i, MarinerInput::from([*rudder])).unwrap();
    }
    f
}

/// The `f64` form, vessel by vessel: RK4 of `Vessel::derivative`.
fn scalar_run(m: &Mariner, rudder: f64, steps: u64) -> MarinerState {
    let u = MarinerInput::from([rudder]);
    let mut x = m.nominal_state();
    let mut mem = IntegratorState::default();
    for k in 0..steps {
        x = ClassicRk4.step(&mut mem, k as f64 * DT, &x, DT, |t, x| m.derivative(t, x, &u, &Loads::ZERO));
    }
    x
}

fn bits(x: &MarinerState) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// NaN sway force from `t0` on.
#[derive(Clone)]
struct PoisonAfter(f64);

impl Disturbance for PoisonAfter {
    fn name(&self) -> &'static str {
        "poison"
    }
    fn add_loads(&self, t: f64, _eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        if t >= self.0 {
            loads.tau[1] = f64::NAN;
        }
    }
    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(self.clone())
    }
}

fn check_path(level: SimdLevel) -> f64 {
    let ms = models();

    // 1. the lanes against the f64 form over 600 s
    let mut fleet = fleet_of(&ms, Method::Rk4);
    fleet.step(6000);
    let mut worst = 0.0f64;
    for (i, (m, rudder)) in ms.iter().enumerate() {
        let want = scalar_run(m, *rudder, 6000);
        let got = fleet.state(i).unwrap();
        let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for k in 0..7 {
            let d = (got[k] - want[k]).abs() / want[k].abs().max(1e-3 * scale);
            worst = worst.max(d);
        }
    }
    assert!(worst <= 1e-12, "{level:?}: lanes vs the f64 form, worst relative difference {worst:e}");

    // 2. each vessel as if alone: per-vessel parameters, a padded last chunk
    for (i, m) in ms.iter().enumerate() {
        let mut alone = fleet_of(std::slice::from_ref(m), Method::Rk4);
        alone.step(6000);
        assert_eq!(bits(fleet.state(i).unwrap()), bits(alone.state(0).unwrap()), "{level:?}: vessel {i}");
    }

    // 3. a neighbour diverging in the same lane chunk changes nothing for the others
    let mut poisoned = fleet_of(&ms, Method::Rk4);
    poisoned.add_disturbance(2, Box::new(PoisonAfter(20.05))).unwrap();
    poisoned.step(600);
    let mut clean = fleet_of(&ms, Method::Rk4);
    clean.step(600);
    for i in [0, 1, 3, 4] {
        assert_eq!(bits(poisoned.state(i).unwrap()), bits(clean.state(i).unwrap()), "{level:?}: vessel {i}");
        assert!(!poisoned.status(i).unwrap().is_diverged());
    }
    match poisoned.status(2).unwrap() {
        VesselStatus::Diverged { t, reason, .. } => {
            assert!((t - 20.1).abs() < 1e-9 && reason.contains("non-finite"), "{t} {reason}")
        }
        s => panic!("{level:?}: vessel 2 is {s:?}"),
    }
    let mut until = fleet_of(&ms[2..3], Method::Rk4);
    until.step(200);
    assert_eq!(bits(poisoned.state(2).unwrap()), bits(until.state(0).unwrap()), "frozen at its last valid state");

    // 4. Adams–Bashforth 2 with one vessel's history reset mid-run (the others keep theirs)
    let mut ab2 = fleet_of(&ms, Method::AdamsBashforth2);
    ab2.step(100);
    let mut x = *ab2.state(1).unwrap();
    x[2] = 0.01;
    ab2.set_state(1, x).unwrap();
    ab2.step(100);
    for (i, m) in ms.iter().enumerate() {
        let mut alone = fleet_of(std::slice::from_ref(m), Method::AdamsBashforth2);
        alone.step(100);
        if i == 1 {
            alone.set_state(0, x).unwrap();
        }
        alone.step(100);
        assert_eq!(bits(ab2.state(i).unwrap()), bits(alone.state(0).unwrap()), "{level:?}: AB2 vessel {i}");
    }
    worst
}

/// Every registry model with a lane form: 5 vessels with distinct rudder commands (shaft speeds, or yaw moments), 600 s in lanes
/// against the same fleet stepped vessel by vessel (its `f64` form). Returns (model, worst).
fn every_lane_model(level: SimdLevel) -> Vec<(&'static str, f64)> {
    let mut out = Vec::new();
    for name in vesselsim::registry::model_names() {
        let factory = vesselsim::registry::model(name, &Default::default()).unwrap();
        // a craft on servo-pitched foils (one foil_height flies) has a heave mode at -30.6 1/s
        // (foilcat.md §9.3): RK4 is stable to |lambda| dt = 2.78, so it steps at 0.02 s (for
        // the same 600 s)
        let probe = factory.fleet(1, StepConfig { dt: DT, method: Method::Rk4 }, 1).unwrap();
        let servo_craft = controller("foil_height", &Default::default(), &VesselContext::of(probe.as_ref())).is_ok();
        let (dt, steps) = if servo_craft { (DT / 5.0, 30_000) } else { (DT, 6000) };
        // and in a regular 3 cm sea, so its rates are not zero (round-off) at the end
        let factory = if servo_craft {
            let sea = [("wave_amplitude".to_string(), ParamValue::Number(0.03))].into();
            vesselsim::registry::model(name, &sea).unwrap()
        } else {
            factory
        };
        let make = || {
            let mut f = factory.fleet(5, StepConfig { dt, method: Method::Rk4 }, 1).unwrap();
            let info = f.info();
            let mut u = Vec::new();
            for i in 0..5 {
                let mut ui = info.nominal_input.clone();
                let last = info.inputs.len() - 1;
                match (info.rudder, info.inputs[last].limits) {
                    (Some(r), _) => ui[r.command] = (10.0 - 6.0 * i as f64) * DEG,
                    // a craft steered by its shafts (otter: [n_left n_right]): the last one from
                    // 10 % to 90 % of its range
                    (None, Some([lo, hi])) => ui[last] = lo + (hi - lo) * (0.1 + 0.2 * i as f64),
                    // a craft commanded by forces (clarke83: [X Y N], rigid_body: τ = B u): a
                    // surge force and a yaw moment of its own, 1e5 N and 1e6 N·m for a 100 m
                    // ship, 10 N and 1 N·m for a craft of unknown length (the 100 kg default
                    // body runs at 1 m/s and turns at up to 2.5 rad/s)
                    // thrusters by speed and azimuth (osv: [n₁..n₄ rpm, α₁ α₂ rad]): 50–90 rpm
                    // and azimuths of their own
                    // a surface effect ship: its vent opened and closed by up to 0.1 m²
                    (None, None) if info.cushion.is_some() => {
                        ui[info.cushion.unwrap().vent] = 0.05 * (i as f64 - 2.0);
                    }
                    // a foil craft's servos: open loop it is neutrally stable in height and
                    // attitude, so each vessel flies under foil_height to a height of its own
                    // (below)
                    (None, None) if servo_craft => {}
                    (None, None) if info.inputs.iter().any(|s| s.unit == "rpm") => {
                        for (k, s) in info.inputs.iter().enumerate() {
                            match s.unit {
                                "rpm" => ui[k] = 50.0 + 10.0 * i as f64,
                                "rad" => ui[k] = 0.1 * (i as f64 - 2.0),
                                _ => {}
                            }
                        }
                    }
                    (None, None) => {
                        let l = info.length.map_or(0.01, |l| l / 100.0);
                        ui[0] += 1e5 * l * l;
                        ui[last] += 1e6 * l * l * l * (i as f64 - 2.5);
                    }
                }
                u.extend(ui);
            }
            f.set_inputs(&u).unwrap();
            if servo_craft {
                for i in 0..5 {
                    let height = [("height".to_string(), ParamValue::Number(0.23 + 0.01 * i as f64))].into();
                    let c = controller("foil_height", &height, &VesselContext::of(f.as_ref())).unwrap();
                    f.set_controller(i, Some(c)).unwrap();
                }
            }
            f
        };
        let mut lanes = make();
        if !lanes.in_lanes() {
            continue;
        }
        let mut scalar = make();
        scalar.set_lanes(false);
        lanes.step(steps);
        scalar.step(steps);
        let nx = lanes.nx();
        let (mut a, mut b) = (vec![0.0; 5 * nx], vec![0.0; 5 * nx]);
        lanes.states_into(&mut a).unwrap();
        scalar.states_into(&mut b).unwrap();
        assert_eq!(lanes.n_diverged() + scalar.n_diverged(), 0, "{name}");
        let mut worst = 0.0f64;
        for i in 0..5 {
            let (ra, rb) = (&a[i * nx..(i + 1) * nx], &b[i * nx..(i + 1) * nx]);
            let scale = rb.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for k in 0..nx {
                worst = worst.max((ra[k] - rb[k]).abs() / rb[k].abs().max(1e-3 * scale));
            }
        }
        assert!(worst <= 1e-12, "{level:?} {name}: lanes vs vessel by vessel, worst relative difference {worst:e}");
        out.push((name, worst));
    }
    out
}

#[test]
fn lanes_equal_the_scalar_form_and_never_mix_on_every_path() {
    for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
        if SimdLevel::capped(level) != level {
            eprintln!("{level:?}: not on this CPU");
            continue;
        }
        assert_eq!(set_simd_level(level), level);
        let worst = check_path(level);
        eprintln!("{level:?}: lanes vs the f64 form over 600 s, worst relative difference {worst:.2e}");
        let models = every_lane_model(level);
        assert!(models.len() >= 26, "{models:?}");
        for (name, worst) in models {
            eprintln!("{level:?}: {name} in lanes vs vessel by vessel over 600 s: {worst:.2e}");
        }
    }
}
