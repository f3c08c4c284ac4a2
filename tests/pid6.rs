//! `pid6` and `joystick` on a `rigid_body` ROV (control.md §2.2, §3; Fossen 1994 §4.3): the
//! properties the theory guarantees and the figures control.md gives — gravity compensation
//! removes the offset of a heavy body, the PD Lyapunov function decreases at exactly the rate
//! νᵀ(D + K_d)ν, the integral action holds a 6-DOF pose in a current, the allocation meets
//! actuator limits with the chosen strategy, and a joystick force moves the craft as M ν̇ = τ.

use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::nalgebra::{Matrix6, Vector6};
use vesselsim::core::recorder::Snapshot;
use vesselsim::env::current::ConstantCurrent;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn params(pairs: &[(&str, ParamValue)]) -> ParamMap {
    pairs.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()
}

fn n(v: f64) -> ParamValue {
    ParamValue::Number(v)
}

fn l(v: &[f64]) -> ParamValue {
    ParamValue::List(v.to_vec())
}

/// A `rigid_body` fleet of one under `kind` with `controller` parameters.
fn rov(model: &ParamMap, kind: &str, controller: &ParamMap, dt: f64) -> Box<dyn AnyFleet> {
    let (mut f, _) = registry::fleet("rigid_body", model, 1, StepConfig { dt, method: Method::Rk4 }, 0).unwrap();
    let c = registry::controller(kind, controller, &VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f
}

fn pose(f: &dyn AnyFleet) -> ([f64; 6], [f64; 6], f64) {
    let mut snap = Snapshot::default();
    f.snapshot(&mut snap);
    (snap.eta[0], snap.nu[0], snap.t)
}

/// control.md §2.2: a heave model with net weight W − B = 100 N under PD with K_p = 1000 N/m
/// settles 0.1 m below its set-point without g(η) compensation and on it with.
#[test]
fn gravity_compensation_removes_the_offset_of_a_heavy_body() {
    let model = params(&[("buoyancy", n(100.0 * 9.81 - 100.0))]);
    let pd = |comp: f64| {
        params(&[
            ("z", n(2.0)),
            ("kp", l(&[1000.0])),
            ("kd", l(&[400.0])),
            ("ki", l(&[0.0])),
            ("restoring_compensation", n(comp)),
        ])
    };
    for (comp, offset) in [(0.0, 0.1), (1.0, 0.0)] {
        let mut f = rov(&model, "pid6", &pd(comp), 0.05);
        f.step(4000);
        let (eta, _, _) = pose(f.as_ref());
        assert!((eta[2] - 2.0 - offset).abs() < 1e-9, "compensation {comp}: z = {}", eta[2]);
    }
}

/// PD with g(η) compensated and a constant set-point (Fossen 1994 eqs. 4.66–4.68):
/// V = ½νᵀMν + ½eᵀK_p e never increases, and what it loses is ∫νᵀ(D + K_d)ν dt. The command
/// is held over each step, so the balance closes only as dt → 0, at first order: the gap
/// halves with the step (measured 0.31 % at 5 ms, 0.155 % at 2.5 ms). A sign error in Jᵀ or
/// in the damping term breaks both the monotonicity and the balance.
#[test]
fn the_pd_lyapunov_function_decreases_at_the_damping_rate() {
    let gap = |dt: f64| -> f64 {
        let (kp, kd) = ([50.0, 50.0, 50.0, 5.0, 5.0, 5.0], [20.0, 20.0, 20.0, 2.0, 2.0, 2.0]);
        let model = params(&[("inertia", l(&[10.0, 12.0, 14.0])), ("r_g", l(&[0.0, 0.0, 0.05]))]);
        let c = params(&[
            ("x", n(3.0)),
            ("y", n(-2.0)),
            ("z", n(1.0)),
            ("roll_deg", n(20.0)),
            ("pitch_deg", n(-15.0)),
            ("heading_deg", n(60.0)),
            ("kp", l(&kp)),
            ("kd", l(&kd)),
            ("ki", l(&[0.0])),
        ]);
        let mut f = rov(&model, "pid6", &c, dt);
        let dyn6 = f.info().dynamics.unwrap();
        let (m, d) = (dyn6.mass_matrix(), dyn6.damping_matrix() + Matrix6::from_diagonal(&Vector6::from(kd)));
        let set = [3.0, -2.0, 1.0, 20.0 * DEG, -15.0 * DEG, 60.0 * DEG];
        let v = |eta: &[f64; 6], nu: &[f64; 6]| {
            let nu = Vector6::from(*nu);
            let e: f64 = (0..6).map(|i| kp[i] * (set[i] - eta[i]).powi(2)).sum();
            0.5 * (nu.transpose() * m * nu)[0] + 0.5 * e
        };
        let rate = |nu: &[f64; 6]| {
            let nu = Vector6::from(*nu);
            (nu.transpose() * d * nu)[0]
        };
        let (eta, nu, _) = pose(f.as_ref());
        let (v0, mut last, mut dissipated, mut last_rate) = (v(&eta, &nu), v(&eta, &nu), 0.0, rate(&nu));
        for _ in 0..(30.0 / dt).round() as usize {
            f.step(1);
            let (eta, nu, _) = pose(f.as_ref());
            let now = v(&eta, &nu);
            assert!(now <= last, "dt {dt}: V rose from {last} to {now}");
            let r = rate(&nu);
            dissipated += 0.5 * dt * (r + last_rate);
            (last, last_rate) = (now, r);
        }
        assert!(last < 1e-3 * v0, "V = {last} of {v0}");
        let lost = v0 - last;
        eprintln!("dt {dt}: V {v0:.4} -> {last:.3e}; lost {lost:.6}, dissipated {dissipated:.6}");
        lost / dissipated - 1.0
    };
    let (coarse, fine) = (gap(0.005), gap(0.0025));
    eprintln!("balance gap {coarse:.3e} at 5 ms, {fine:.3e} at 2.5 ms: ratio {:.3}", coarse / fine);
    assert!(fine.abs() < 2e-3, "{fine}");
    assert!((coarse / fine - 2.0).abs() < 0.1, "first order: {coarse} / {fine}");
}

/// A neutrally buoyant, bottom-heavy ROV holds a 6-DOF pose in a 0.3 m/s current: the
/// integral action removes the offset that PD leaves (D ν_c / K_p), through a reference model.
#[test]
fn an_rov_holds_a_six_dof_pose_in_a_current() {
    let model = params(&[("r_g", l(&[0.0, 0.0, 0.05])), ("added_mass", l(&[20.0, 30.0, 40.0, 2.0, 2.0, 2.0]))]);
    let set = [5.0, -3.0, 2.0, 0.0, 0.0, 45.0 * DEG];
    let base =
        vec![("x", n(5.0)), ("y", n(-3.0)), ("z", n(2.0)), ("heading_deg", n(45.0)), ("reference_omega", n(0.2))];
    let run = |extra: &[(&str, ParamValue)]| {
        let mut c = params(&base);
        c.extend(params(extra));
        let mut f = rov(&model, "pid6", &c, 0.05);
        f.add_disturbance(0, Box::new(ConstantCurrent::new(0.3, 60.0 * DEG).unwrap())).unwrap();
        let mut worst_late = 0.0f64;
        for k in 0..12_000 {
            f.step(1);
            let (eta, _, _) = pose(f.as_ref());
            if k >= 10_000 {
                worst_late = worst_late.max((0..6).map(|i| (eta[i] - set[i]).abs()).fold(0.0, f64::max));
            }
        }
        worst_late
    };
    let pid = run(&[]);
    let pd = run(&[("ki", l(&[0.0]))]);
    eprintln!("worst pose error over 500-600 s: PID {pid:.2e}, PD {pd:.3} (m or rad)");
    assert!(pid < 1e-4, "PID leaves {pid}");
    // PD: the current's drag D_L v_c = 10 x 0.3 N against K_p = (100 + M_A) omega^2
    assert!(pd > 0.02, "PD leaves only {pd}");
}

/// Six thrusters limited to 5 N: a large set-point change saturates the allocation; every
/// command stays inside its limit, and "scale" keeps the commanded force's direction.
#[test]
fn the_allocation_meets_the_actuator_limits() {
    for strategy in ["scale", "clip", "redistribute"] {
        let c = params(&[
            ("x", n(50.0)),
            ("y", n(20.0)),
            ("u_max", l(&[5.0; 6])),
            ("saturation", ParamValue::Text(strategy.into())),
        ]);
        let mut f = rov(&ParamMap::new(), "pid6", &c, 0.05);
        let mut rec = Vec::new();
        let mut saturated_steps = 0;
        for _ in 0..400 {
            f.step(1);
            let mut u = [0.0; 6];
            f.inputs_into(&mut u).unwrap();
            assert!(u.iter().all(|x| x.abs() <= 5.0 + 1e-12), "{strategy}: {u:?}");
            rec.clear();
            f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
            let get = |k: &str| rec.iter().find(|(n, _)| n == k).unwrap().1;
            if get("pid6.saturated") == 1.0 {
                saturated_steps += 1;
                if strategy == "scale" {
                    let (tx, ty) = (get("pid6.tau_X"), get("pid6.tau_Y"));
                    assert!((u[0] * ty - u[1] * tx).abs() < 1e-9 * tx.hypot(ty), "{u:?} vs {tx}, {ty}");
                }
            }
        }
        assert!(saturated_steps > 100, "{strategy}: {saturated_steps}");
    }
}

/// The joystick's surge force accelerates the craft from rest as (m + X_u̇) u̇ = X − d u.
#[test]
fn a_joystick_force_drives_the_craft() {
    let model = params(&[("added_mass", l(&[20.0, 30.0, 40.0, 2.0, 2.0, 2.0]))]);
    let c = params(&[("tau", l(&[30.0, 0.0, 0.0, 0.0, 0.0, 0.0]))]);
    let mut f = rov(&model, "joystick", &c, 0.01);
    f.step(1000);
    // u(t) = (X/d)(1 − e^{−d t/(m + X_u̇)}) after 10 s
    let (_, nu, _) = pose(f.as_ref());
    let expected = 3.0 * (1.0 - (-10.0f64 * 10.0 / 120.0).exp());
    assert!((nu[0] / expected - 1.0).abs() < 1e-8, "u = {} vs {expected}", nu[0]);
    let e = registry::controller("joystick", &ParamMap::new(), &VesselContext::of(f.as_ref())).err().unwrap();
    assert!(e.to_string().starts_with("tau: required"), "{e}");
    let (m, _) = registry::fleet("mariner", &ParamMap::new(), 1, StepConfig::default(), 0).unwrap();
    let e = registry::controller("pid6", &ParamMap::new(), &VesselContext::of(m.as_ref())).err().unwrap();
    assert!(e.to_string().contains("needs a model that states its 6-DOF dynamics"), "{e}");
}
