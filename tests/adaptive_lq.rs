//! `adaptive_lq` (Fossen 1994 §6.3.4): its recursive least squares reproduces control.md §12.9's
//! Nomoto fit of the Mariner's 20/20 zig-zag, finds the Nomoto model's own K and T from a wrong
//! start, and holds the Mariner's course changes.

use vesselsim::control::adaptive_lq::{AdaptiveLq, NomotoRls};
use vesselsim::core::controller::{Controller, Observation};
use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::core::test_support::quoted;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};
use vesselsim::trial::{self, Manoeuvre, TrialModel, TrialSpec};

const D: f64 = std::f64::consts::PI / 180.0;

/// §12.9 (Mariner 20/20, RK4 0.1 s, 800 s): a = 0.995712, b = 1.54597e-4, c = 3.39641e-6. RLS
/// without forgetting from a vague start (P₀ = 1e12 I, whose pull on the estimate is below the
/// quoted digits; at 1e8 it moves b in its sixth) is the batch least-squares solution.
#[test]
fn recursive_least_squares_reproduces_the_zigzag_fit() {
    let model = TrialModel::new("mariner", &ParamMap::new()).unwrap();
    let spec = TrialSpec {
        config: StepConfig { dt: 0.1, method: Method::Rk4 },
        ..TrialSpec::new(Manoeuvre::ZigZag { rudder: 20.0 * D, switch: 20.0 * D }, 800.0)
    };
    let (run, _) = trial::zigzag(&model.maker(), &spec).unwrap();
    let mut rls = NomotoRls::new([0.0, 0.0, 0.0], [1e12, 1e12, 1e12], 1.0);
    for w in run.samples.windows(2) {
        rls.update([w[0].r, w[0].rudder, 1.0], w[1].r);
    }
    let [a, b, c] = rls.theta;
    quoted(a, "0.995712");
    quoted(b * 1e4, "1.54597");
    quoted(c * 1e6, "3.39641");
    let [k, t, _] = rls.nomoto(0.1).unwrap();
    quoted(t, "23.2725");
    quoted(k, "0.0360561");
}

/// Steps `f` (one vessel) under `c` for `steps` steps, calling the controller by hand so the
/// test can move its set-point; returns the last snapshot.
fn fly(f: &mut dyn AnyFleet, c: &mut AdaptiveLq, steps: usize) -> Snapshot {
    let (mut snap, dt) = (Snapshot::default(), f.config().dt);
    let mut x = vec![0.0; f.nx()];
    let mut u = vec![0.0; f.n_inputs()];
    f.inputs_into(&mut u).unwrap();
    for _ in 0..steps {
        f.snapshot(&mut snap);
        f.states_into(&mut x).unwrap();
        let obs = Observation { t: f.t(), eta: &snap.eta[0], nu: &snap.nu[0], state: &x, wind: None };
        c.control(f.t(), dt, &obs, &mut u);
        f.set_inputs(&u).unwrap();
        f.step(1);
    }
    f.snapshot(&mut snap);
    snap
}

/// The autopilot as the registry builds it by default (P₀ = 1e8 diag(1, 1e-4, 1e-8), λ_f = 0.999,
/// λ = 1), as its concrete type so the test can move the set-point; K₀, T₀ given or the vessel's.
fn autopilot(f: &dyn AnyFleet, design: Option<[f64; 2]>) -> AdaptiveLq {
    let [k0, t0] = design.unwrap_or_else(|| VesselContext::of(f).nomoto().unwrap());
    let rls = NomotoRls::new(NomotoRls::nomoto_theta(k0, t0, f.config().dt), [1e8, 1e4, 1.0], 0.999);
    let info = f.info();
    let rudder = info.rudder.unwrap();
    let limit = info.inputs[rudder.command].limits.unwrap()[1];
    let mut a = AdaptiveLq::new(0.0, [1.0, 0.0], rls, [k0, t0], limit, rudder.command);
    a.rudder_state = rudder.state;
    a
}

/// The linear Nomoto Mariner (`nomoto1`: K = 0.184992, T = 107.211 s, with its rudder servo)
/// from a design K = 0.1, T = 60 s, under ±20° course changes every 400 s: the estimates come
/// within 1 % of the ship's own (measured 0.64 %: the servo moves the rudder inside a step,
/// which the discrete model holds), and the gains are the LQ gains of the estimate.
#[test]
fn the_autopilot_finds_the_nomoto_ship() {
    let mut f =
        registry::fleet("nomoto1", &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap().0;
    let mut c = autopilot(f.as_ref(), Some([0.1, 60.0]));
    for leg in 0..10 {
        c.psi_d = if leg % 2 == 0 { 20.0 * D } else { -20.0 * D };
        fly(f.as_mut(), &mut c, 4000);
    }
    let [k, t, _] = c.estimates();
    assert!((k / 0.184992 - 1.0).abs() < 0.01 && (t / 107.211 - 1.0).abs() < 0.01, "K {k}, T {t}");
    let (kp, kd) = vesselsim::control::lq::nomoto_lq_gains(k, t, 1.0, 0.0);
    assert_eq!(c.gains()[..2], [kp, kd]);
}

/// The nonlinear Mariner under ±20° course changes every 600 s from its own linearisation: the
/// fit follows the ship's amplitude-dependent response (K ≈ 0.049, T ≈ 24 s, near §12.9's 20/20
/// zig-zag fit, far from the linearisation's 0.185, 107 s), and the course is held to 0.01° at
/// the end of each leg after the first two (measured ≤ 0.007°; a PD alone keeps 1.1° off: the
/// single screw needs −1.1° of rudder to run straight). Nothing diverges.
#[test]
fn the_autopilot_holds_the_mariners_course_changes() {
    let mut f =
        registry::fleet("mariner", &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap().0;
    let mut c = autopilot(f.as_ref(), None);
    let mut ends = Vec::new();
    for leg in 0..8 {
        c.psi_d = if leg % 2 == 0 { 20.0 * D } else { -20.0 * D };
        let s = fly(f.as_mut(), &mut c, 6000);
        ends.push((s.eta[0][5] - c.psi_d) / D);
    }
    assert_eq!(f.n_diverged(), 0);
    for e in &ends[2..] {
        assert!(e.abs() < 0.01, "{ends:?}");
    }
    let [k, t, _] = c.estimates();
    assert!((0.03..0.07).contains(&k) && (15.0..35.0).contains(&t), "K {k}, T {t}");
}

/// From a scenario's point of view: `adaptive_lq` by name on the Mariner turns it to 20° and
/// holds it there to 0.05°.
#[test]
fn the_registry_autopilot_takes_the_mariner_to_its_heading() {
    let mut f =
        registry::fleet("mariner", &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap().0;
    let p: ParamMap = [("heading_deg".to_string(), ParamValue::Number(20.0))].into();
    let c = registry::controller("adaptive_lq", &p, &VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f.step(8000);
    let mut s = Snapshot::default();
    f.snapshot(&mut s);
    assert!((s.eta[0][5] / D - 20.0).abs() < 0.05, "{} deg", s.eta[0][5] / D);
    let e = registry::controller(
        "adaptive_lq",
        &[("forgetting".to_string(), ParamValue::Number(1.5))].into(),
        &VesselContext::of(f.as_ref()),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("forgetting"), "{e}");
}
