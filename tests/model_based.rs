//! The model-based laws of Fossen (1994) §4.5 on a `rigid_body` ROV (control.md §6 in MIMO
//! form): the regressor is the craft's own equations, feedback linearisation gives the designed
//! error dynamics, Slotine–Li's Lyapunov function loses exactly what the theory says, and every
//! adaptive law holds a pose from half its parameters, with σ-modification bounding the
//! estimates under a disturbance.

use vesselsim::control::actuation::Actuation;
use vesselsim::control::allocation::Saturation;
use vesselsim::control::model_based::{ModelBased, ModelLaw, Parametrisation, Theta};
use vesselsim::core::controller::{Controller, Observation};
use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::kinematics::eulerang;
use vesselsim::core::nalgebra::Vector6;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const D: f64 = std::f64::consts::PI / 180.0;

/// The ROV's parameters: added mass, quadratic damping and its CG 5 cm below the origin (so M
/// has off-diagonal terms and g(η) a righting moment), 2 % heavy.
fn rov_params() -> ParamMap {
    let mut p = ParamMap::new();
    p.insert("r_g".into(), ParamValue::List(vec![0.0, 0.0, 0.05]));
    p.insert("buoyancy".into(), ParamValue::Number(0.98 * 100.0 * 9.81));
    let mut am = vec![0.0; 36];
    for (i, a) in [50.0, 80.0, 90.0, 4.0, 6.0, 5.0].iter().enumerate() {
        am[7 * i] = *a;
    }
    p.insert("added_mass".into(), ParamValue::List(am));
    p.insert("damping_quadratic".into(), ParamValue::List(vec![40.0, 60.0, 60.0, 3.0, 4.0, 4.0]));
    p
}

/// The ROV ([`rov_params`]) as a `rigid_body`.
fn rov(dt: f64) -> Box<dyn AnyFleet> {
    registry::fleet("rigid_body", &rov_params(), 1, StepConfig { dt, method: Method::Rk4 }, 0).unwrap().0
}

/// Φ(ν̇, ν, ν, η) θ + κ = τ at random states, with ν̇ the craft's own derivative under τ.
#[test]
fn the_regressor_is_the_crafts_equations() {
    let f = rov(0.1);
    let dyn6 = f.info().dynamics.unwrap();
    let (model, theta) = Parametrisation::of(&dyn6);
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..20 {
        let x: Vec<f64> = (0..12).map(|k| if k >= 9 { 0.8 * rnd() } else { 2.0 * rnd() }).collect();
        let tau: Vec<f64> = (0..6).map(|_| 100.0 * rnd()).collect();
        let mut xd = vec![0.0; 12];
        f.derivative_of(0, 0.0, &x, &tau, &mut xd).unwrap();
        let nu = Vector6::from_column_slice(&x[..6]);
        let eta: [f64; 6] = std::array::from_fn(|i| x[6 + i]);
        let acc = Vector6::from_column_slice(&xd[..6]);
        let back = model.regressor(&acc, &nu, &nu, &eta) * theta + model.known(&acc, &nu, &nu, &eta);
        for i in 0..6 {
            assert!((back[i] - tau[i]).abs() <= 1e-11 * (1.0 + tau[i].abs()), "{i}: {} vs {}", back[i], tau[i]);
        }
    }
}

fn actuation(dyn6: &vesselsim::core::dynamics::Dynamics6) -> Actuation {
    Actuation::new(dyn6, &[0, 1, 2, 3, 4, 5], None, None, Saturation::Scale).unwrap()
}

/// Runs `c` on `f` for `steps` steps by hand, calling `each(f, c)` after each.
fn fly(f: &mut dyn AnyFleet, c: &mut ModelBased, steps: usize, mut each: impl FnMut(&dyn AnyFleet, &ModelBased)) {
    let (mut snap, dt) = (Snapshot::default(), f.config().dt);
    let mut x = vec![0.0; f.nx()];
    let mut u = vec![0.0; f.n_inputs()];
    for _ in 0..steps {
        f.snapshot(&mut snap);
        f.states_into(&mut x).unwrap();
        let obs = Observation { t: f.t(), eta: &snap.eta[0], nu: &snap.nu[0], state: &x, wind: None };
        c.control(f.t(), dt, &obs, &mut u);
        f.set_inputs(&u).unwrap();
        f.step(1);
        each(f, c);
    }
}

fn pose(f: &dyn AnyFleet) -> ([f64; 6], [f64; 6]) {
    let mut s = Snapshot::default();
    f.snapshot(&mut s);
    (s.eta[0], s.nu[0])
}

fn start(f: &mut dyn AnyFleet, eta0: [f64; 6]) {
    let mut x = vec![0.0; 12];
    x[6..].copy_from_slice(&eta0);
    f.set_states(&x).unwrap();
}

/// Feedback linearisation with the craft's own parameters (4.5.2): from an offset in every
/// DOF at rest, each error follows η̃ = η̃₀ (1 + ωt) e^{−ωt} (ω = 0.5, the critically damped
/// design) up to the hold of τ over a step — a first-order error: halving h halves it.
#[test]
fn feedback_linearisation_gives_the_designed_error_dynamics() {
    let e0 = [1.0, -0.5, 0.3, 10.0 * D, -5.0 * D, 30.0 * D];
    let deviation = |h: f64| {
        let mut f = rov(h);
        let dyn6 = f.info().dynamics.unwrap();
        let (model, theta) = Parametrisation::of(&dyn6);
        let w = 0.5;
        let law = ModelLaw::Fl { kp: [w * w; 6], kd: [2.0 * w; 6], ki: [0.0; 6] };
        let mut c = ModelBased::new(law, model, theta, Theta::zeros(), 0.0, [0.0; 6], None, actuation(&dyn6));
        start(f.as_mut(), e0);
        let mut worst = 0.0f64;
        fly(f.as_mut(), &mut c, (20.0 / h).round() as usize, |f, _| {
            let t = f.t();
            let (eta, _) = pose(f);
            for i in 0..6 {
                let exact = e0[i] * (1.0 + w * t) * (-w * t).exp();
                worst = worst.max((eta[i] - exact).abs() / e0[i].abs());
            }
        });
        worst
    };
    let (a, b) = (deviation(0.05), deviation(0.025));
    assert!(a < 0.05, "relative deviation from the design {a}");
    assert!((a / b - 2.0).abs() < 0.1, "first order in h: {a} / {b}");
}

/// Slotine–Li (4.5.4) from half the craft's parameters, to a sequence of set-points through the
/// reference model: V = ½ s_νᵀ M s_ν + ½ θ̃ᵀΓ⁻¹θ̃ loses exactly ∫ s_νᵀ(D(ν) + JᵀK_D J) s_ν dt up to
/// the hold of τ and of the update over a step (first order: halving h halves the gap), and the
/// last pose is held to 1 mm. Measured: V 20.92 → 15.73, loss 5.159, gap 3.06e-2 at h = 0.05 and
/// 1.64e-2 at 0.025.
/// V = ½ s_νᵀ M s_ν + ½ θ̃ᵀΓ⁻¹θ̃ along two set-point changes (60 s each, reference model ω 0.3)
/// at step h, for Slotine–Li (s = η̃̇ + Λη̃) or the passive adaptive law (`passive`: s = η̃̇ + 2Λη̃
/// + Λ²ξ): (V₀, V_end, ∫s_νᵀ(D(ν) + JᵀK_D J)s_ν dt, the final pose).
fn lyapunov_run(h: f64, passive: bool) -> (f64, f64, f64, [f64; 6]) {
    let mut f = rov(h);
    let dyn6 = f.info().dynamics.unwrap();
    let (model, truth) = Parametrisation::of(&dyn6);
    let (lambda, kd) = ([0.5; 6], std::array::from_fn(|i| dyn6.mass[i][i] * 0.5));
    let gamma = Theta::from_fn(|k, _| 10.0 * (0.5 * truth[k]).abs().max(1.0));
    let law = if passive { ModelLaw::PassiveAdaptive { lambda, kd } } else { ModelLaw::SlotineLi { lambda, kd } };
    let mut c = ModelBased::new(law, model, truth * 0.5, gamma, 0.0, [0.0; 6], Some(0.3), actuation(&dyn6));
    let m = dyn6.mass_matrix();
    let lyapunov = |f: &dyn AnyFleet, c: &ModelBased| -> (f64, f64) {
        let (eta, nu) = pose(f);
        let (eta_d, eta_d_dot, _) = c.desired();
        let j = eulerang(&eta).unwrap();
        let nu = Vector6::from_column_slice(&nu);
        let e = Vector6::from_fn(|i, _| {
            let d = eta[i] - eta_d[i];
            if i >= 3 {
                vesselsim::core::angle::ssa(d)
            } else {
                d
            }
        });
        let xi = c.integral();
        let filter = |i: usize| {
            if passive {
                2.0 * lambda[i] * e[i] + lambda[i] * lambda[i] * xi[i]
            } else {
                lambda[i] * e[i]
            }
        };
        let s = j * nu - Vector6::from_column_slice(&eta_d_dot) + Vector6::from_fn(|i, _| filter(i));
        let s_nu = j.try_inverse().unwrap() * s;
        let dt = c.theta - truth;
        let v = 0.5 * (s_nu.transpose() * m * s_nu)[0] + (0..22).map(|k| 0.5 * dt[k] * dt[k] / gamma[k]).sum::<f64>();
        let dmat = dyn6.damping_matrix()
            + vesselsim::core::nalgebra::Matrix6::from_diagonal(&Vector6::from_fn(|i, _| {
                dyn6.quadratic_damping[i] * nu[i].abs()
            }));
        let k = j.transpose() * vesselsim::core::nalgebra::Matrix6::from_diagonal(&Vector6::from_column_slice(&kd)) * j;
        (v, (s_nu.transpose() * (dmat + k) * s_nu)[0])
    };
    fly(f.as_mut(), &mut c, 1, |_, _| {});
    let (v0, mut p_prev) = lyapunov(f.as_ref(), &c);
    let mut loss = 0.0;
    for sp in [[2.0, 1.0, 0.5, 0.0, 0.0, 45.0 * D], [-1.0, 2.0, 1.0, 5.0 * D, -5.0 * D, -30.0 * D]] {
        c.set_point(sp);
        fly(f.as_mut(), &mut c, (60.0 / h).round() as usize, |f, c| {
            let (_, p) = lyapunov(f, c);
            loss += h * 0.5 * (p + p_prev);
            p_prev = p;
        });
    }
    let (v, _) = lyapunov(f.as_ref(), &c);
    let (eta, _) = pose(f.as_ref());
    (v0, v, loss, eta)
}

/// [`lyapunov_run`] at h = 0.05 and 0.025: V falls, by the dissipation integral up to a gap
/// below `tolerance` of it that halves with h, and the ROV ends on its last set-point.
fn assert_lyapunov_loss(passive: bool, tolerance: f64, ratio_tolerance: f64) {
    let (v0, v, loss, eta) = lyapunov_run(0.05, passive);
    let (_, v2, loss2, _) = lyapunov_run(0.025, passive);
    let (gap, gap2) = (v0 - v - loss, v0 - v2 - loss2);
    eprintln!(
        "passive {passive}: V {v0:.6e} -> {v:.6e}, loss {loss:.6e}, gap {gap:.3e} (h/2: {gap2:.3e}), pose {eta:?}"
    );
    assert!(v < v0 && loss > 0.0, "V {v0} -> {v}");
    assert!(gap.abs() < tolerance * loss, "gap {gap} of a loss {loss}");
    assert!((gap / gap2 - 2.0).abs() < ratio_tolerance, "first order in h: {gap} / {gap2}");
    let target = [-1.0, 2.0, 1.0, 5.0 * D, -5.0 * D, -30.0 * D];
    for i in 0..6 {
        assert!((eta[i] - target[i]).abs() < 1e-3, "DOF {i}: {} vs {}", eta[i], target[i]);
    }
}

/// Slotine–Li (measured: a gap of 0.59 % of the loss, ratio 1.87 as h halves).
#[test]
fn slotine_li_loses_what_its_lyapunov_function_says() {
    assert_lyapunov_loss(false, 0.02, 0.2);
}

/// The passive adaptive law's V (its s with the integral ξ) loses what the passivity argument
/// says, ∫s_νᵀ(D(ν) + JᵀK_D J)s_ν dt (measured: a gap of 0.77 % of the loss, ratio 1.90).
#[test]
fn passive_adaptive_loses_what_its_lyapunov_function_says() {
    assert_lyapunov_loss(true, 0.03, 0.25);
}

/// Every law by name holds a 6-DOF pose of the ROV from half its parameters (the adaptive ones)
/// or its own (fl): within 1 mm and 0.01° after 240 s, estimates finite.
#[test]
fn every_law_holds_a_pose_from_the_registry() {
    for kind in ["fl", "adaptive_fl", "slotine_li", "sadegh_horowitz", "passive_adaptive"] {
        let mut f = rov(0.05);
        let mut p: ParamMap = [("x", 1.5), ("y", -1.0), ("z", 2.0), ("heading_deg", 60.0)]
            .iter()
            .map(|(k, v)| (k.to_string(), ParamValue::Number(*v)))
            .collect();
        if kind != "fl" {
            p.insert("initial_fraction".into(), ParamValue::Number(0.5));
        }
        if kind == "sadegh_horowitz" {
            p.insert("ka".into(), ParamValue::Number(50.0));
        }
        let c = registry::controller(kind, &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
        f.step(4800);
        let (eta, _) = pose(f.as_ref());
        let target = [1.5, -1.0, 2.0, 0.0, 0.0, 60.0 * D];
        eprintln!("{kind}: {eta:?}");
        assert_eq!(f.n_diverged(), 0, "{kind}");
        for i in 0..6 {
            let tol = if i < 3 { 1e-3 } else { 0.01 * D };
            assert!((eta[i] - target[i]).abs() < tol, "{kind} DOF {i}: {} vs {}", eta[i], target[i]);
        }
        let mut rec = Vec::new();
        f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
        assert!(rec.iter().all(|(_, v)| v.is_finite()), "{kind}: {rec:?}");
    }
    let f = rov(0.05);
    let ctx = VesselContext::of(f.as_ref());
    let e = registry::controller("fl", &[("ka".to_string(), ParamValue::Number(1.0))].into(), &ctx).err().unwrap();
    assert!(e.to_string().contains("ka") && e.to_string().contains("sadegh_horowitz"), "{e}");
    let e = registry::controller("slotine_li", &[("gamma".to_string(), ParamValue::List(vec![1.0, 2.0]))].into(), &ctx)
        .err()
        .unwrap();
    assert!(e.to_string().contains("gamma"), "{e}");
    let ship =
        registry::fleet("mariner", &ParamMap::new(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap().0;
    let e = registry::controller("slotine_li", &ParamMap::new(), &VesselContext::of(ship.as_ref())).err().unwrap();
    assert!(e.to_string().contains("dynamics"), "{e}");
}

/// Parameter drift under a bounded disturbance (4.5.8): holding a pose in a 0.2 m/s current,
/// which the laws' model does not know (the craft's C and D act on the relative velocity),
/// Slotine–Li's estimates drift without bound — the surge damping estimate grows linearly,
/// the largest relative change 6.47 at 300 s and 9.80 at 600 s (measured) — while σ-modification
/// (σ = 0.05 1/s) keeps them bounded (0.775 at both times). Neither law has integral action, so
/// the current leaves an offset, larger with the leakage's bias towards θ̂₀ (6.0 cm and 12.5 cm).
#[test]
fn sigma_modification_bounds_the_estimates_in_a_current() {
    let drift = |sigma: f64| {
        let mut f = rov(0.05);
        let mut cp = ParamMap::new();
        cp.insert("speed".into(), ParamValue::Number(0.2));
        cp.insert("direction_deg".into(), ParamValue::Number(30.0));
        f.add_disturbance(0, registry::disturbance("current", &cp).unwrap()).unwrap();
        let dyn6 = f.info().dynamics.unwrap();
        let (model, truth) = Parametrisation::of(&dyn6);
        let gamma = Theta::from_fn(|k, _| 10.0 * truth[k].abs().max(1.0));
        let law = ModelLaw::SlotineLi { lambda: [0.5; 6], kd: std::array::from_fn(|i| dyn6.mass[i][i] * 0.5) };
        let target = [1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let mut c = ModelBased::new(law, model, truth, gamma, sigma, target, Some(0.3), actuation(&dyn6));
        let scale = Theta::from_fn(|k, _| truth[k].abs().max(1.0));
        let mut worst = [0.0f64; 2];
        for w in &mut worst {
            fly(f.as_mut(), &mut c, 6000, |_, c| {
                *w = w.max((c.theta - truth).component_div(&scale).amax());
            });
        }
        let (eta, _) = pose(f.as_ref());
        let miss = (0..6).map(|i| (eta[i] - target[i]).abs()).fold(0.0, f64::max);
        (worst[0], worst[0].max(worst[1]), miss)
    };
    let (plain_300, plain_600, plain_miss) = drift(0.0);
    let (sigma_300, sigma_600, sigma_miss) = drift(0.05);
    eprintln!(
        "largest relative estimate change at 300 s, 600 s: sigma 0: {plain_300:.3}, {plain_600:.3} (pose off {plain_miss:.2e}); \
         sigma 0.05: {sigma_300:.3}, {sigma_600:.3} (pose off {sigma_miss:.2e})"
    );
    assert!(plain_600 > 1.5 * plain_300 && plain_600 > 5.0, "drift: {plain_300} -> {plain_600}");
    assert!(sigma_600 < 1.0 && sigma_600 < 1.01 * sigma_300, "bounded: {sigma_300} -> {sigma_600}");
    assert!(plain_miss < 0.1 && sigma_miss < 0.2, "offsets: {plain_miss}, {sigma_miss}");
}

/// What the integral sliding surface buys (4.5.7): in the same 0.2 m/s current, with the same
/// σ = 0.05 leakage and the registry's gains, Slotine–Li is left 6.6 cm off its pose while the
/// passive adaptive law, whose ξ takes up the constant s*, holds it (measured 5e-15 m after
/// 600 s), its estimates finite.
#[test]
fn passive_adaptive_holds_the_pose_in_a_current() {
    let run = |kind: &str| {
        let mut f = rov(0.05);
        let mut cp = ParamMap::new();
        cp.insert("speed".into(), ParamValue::Number(0.2));
        cp.insert("direction_deg".into(), ParamValue::Number(30.0));
        f.add_disturbance(0, registry::disturbance("current", &cp).unwrap()).unwrap();
        let p: ParamMap = [("x", 1.0), ("z", 1.0), ("sigma", 0.05), ("omega_n", 0.5)]
            .iter()
            .map(|(k, v)| (k.to_string(), ParamValue::Number(*v)))
            .collect();
        let c = registry::controller(kind, &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
        f.step(12_000);
        let (eta, _) = pose(f.as_ref());
        let target = [1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let mut rec = Vec::new();
        f.controller_of(0).unwrap().unwrap().recorded(&mut rec);
        assert!(rec.iter().all(|(_, v)| v.is_finite()), "{kind}: {rec:?}");
        (0..3).map(|i| (eta[i] - target[i]).abs()).fold(0.0, f64::max)
    };
    let (sl, pa) = (run("slotine_li"), run("passive_adaptive"));
    eprintln!("pose offset in the current: slotine_li {sl:.3e} m, passive_adaptive {pa:.3e} m");
    assert!(sl > 0.05 && pa < 1e-3, "{sl} vs {pa}");
}

/// The same ROV with its six actuators lagging by `lag` (s): `rigid_body_actuated`.
fn actuated_rov(dt: f64, lag: f64) -> Box<dyn AnyFleet> {
    let mut p = rov_params();
    p.insert("actuator_time_constants".into(), ParamValue::List(vec![lag; 6]));
    registry::fleet("rigid_body_actuated", &p, 1, StepConfig { dt, method: Method::Rk4 }, 0).unwrap().0
}

/// Cascaded adaptive control with actuator dynamics (4.5.6): on the ROV whose six actuators lag
/// by 2 s (`rigid_body_actuated`), from half its parameters and twice its lags, the backstepping
/// loop takes and holds the pose (within 1 mm), while Slotine–Li with the same outer gains,
/// blind to the lag, diverges (measured; at 0.5 s and 1 s of lag both hold it).
#[test]
fn cascaded_adaptive_holds_a_pose_through_lagging_actuators() {
    let run = |kind: &str| {
        let mut f = actuated_rov(0.05, 2.0);
        let mut p: ParamMap =
            [("x", 1.5), ("y", -1.0), ("z", 2.0), ("heading_deg", 60.0), ("initial_fraction", 0.5), ("omega_n", 1.0)]
                .iter()
                .map(|(k, v)| (k.to_string(), ParamValue::Number(*v)))
                .collect();
        if kind == "cascaded_adaptive" {
            p.insert("actuator_fraction".into(), ParamValue::Number(2.0));
        }
        let c = registry::controller(kind, &p, &VesselContext::of(f.as_ref())).unwrap();
        f.set_controller(0, Some(c)).unwrap();
        f.step(4800);
        let (eta, _) = pose(f.as_ref());
        let target = [1.5, -1.0, 2.0, 0.0, 0.0, 60.0 * D];
        (f.n_diverged(), (0..6).map(|i| (eta[i] - target[i]).abs()).fold(0.0, f64::max))
    };
    let (lost, _) = run("slotine_li");
    let (diverged, miss) = run("cascaded_adaptive");
    assert_eq!(lost, 1, "Slotine-Li through 2 s lags");
    assert!(diverged == 0 && miss < 1e-3, "cascaded: {diverged} diverged, {miss} off");
    let rov = rov(0.05);
    let e =
        registry::controller("cascaded_adaptive", &ParamMap::new(), &VesselContext::of(rov.as_ref())).err().unwrap();
    assert!(e.to_string().contains("actuator dynamics"), "{e}");
}

/// The cascade's Lyapunov function V = ½s_νᵀMs_ν + ½θ̃ᵀΓ⁻¹θ̃ + ½zᵀTz + ½t̃ᵀΓ_T⁻¹t̃ (z = u_a − u_d,
/// t̃ = T̂ − T) loses ∫(s_νᵀ(D(ν) + JᵀK_D J)s_ν + zᵀK_z z) dt over each of two 60 s segments
/// after a set-point change, up to a gap first order in h (u̇_d is a backward difference, the
/// command held over a step): it vanishes with h.
#[test]
fn cascaded_adaptive_loses_what_its_lyapunov_function_says() {
    use vesselsim::control::model_based::Cascade;
    let lag = 1.0;
    let run = |h: f64| {
        let mut f = actuated_rov(h, lag);
        let dyn6 = f.info().dynamics.unwrap();
        let (model, truth) = Parametrisation::of(&dyn6);
        let (lambda, kd, kz) = ([0.5; 6], std::array::from_fn(|i| dyn6.mass[i][i] * 0.5), [1.0; 6]);
        let gamma = Theta::from_fn(|k, _| 10.0 * (0.5 * truth[k]).abs().max(1.0));
        let gamma_t = 1e-4;
        let law = ModelLaw::CascadedAdaptive { lambda, kd, kz, gamma_t: [gamma_t; 6], t_min: 0.01 };
        let actuators: Vec<(usize, [f64; 6])> =
            dyn6.inputs.iter().copied().zip(dyn6.actuators.iter().copied()).collect();
        let cascade = Cascade::new(actuators, 12, vec![1.5 * lag; 6]);
        let mut c = ModelBased::new(law, model, truth * 0.5, gamma, 0.0, [0.0; 6], Some(0.3), actuation(&dyn6))
            .with_cascade(cascade);
        let m = dyn6.mass_matrix();
        let (mut snap, mut x, mut u) = (Snapshot::default(), vec![0.0; f.nx()], vec![0.0; f.n_inputs()]);
        let mut step = |f: &mut Box<dyn AnyFleet>, c: &mut ModelBased| -> (f64, f64) {
            f.snapshot(&mut snap);
            f.states_into(&mut x).unwrap();
            let (eta, nu) = (snap.eta[0], Vector6::from_column_slice(&snap.nu[0]));
            let (eta_d, eta_d_dot, _) = c.desired();
            let (theta, t_hat) = (c.theta, c.cascade().unwrap().t_hat.clone());
            let obs = Observation { t: f.t(), eta: &eta, nu: &snap.nu[0], state: &x, wind: None };
            c.control(f.t(), h, &obs, &mut u);
            let u_d = c.cascade().unwrap().u_d().unwrap().to_vec();
            let j = eulerang(&eta).unwrap();
            let e = Vector6::from_fn(|i, _| {
                let d = eta[i] - eta_d[i];
                if i >= 3 {
                    vesselsim::core::angle::ssa(d)
                } else {
                    d
                }
            });
            let s = j * nu - Vector6::from_column_slice(&eta_d_dot) + Vector6::from_fn(|i, _| lambda[i] * e[i]);
            let s_nu = j.try_inverse().unwrap() * s;
            let dt = theta - truth;
            let z: Vec<f64> = (0..6).map(|i| x[12 + i] - u_d[i]).collect();
            let v = 0.5 * (s_nu.transpose() * m * s_nu)[0]
                + (0..22).map(|k| 0.5 * dt[k] * dt[k] / gamma[k]).sum::<f64>()
                + (0..6).map(|i| 0.5 * lag * z[i] * z[i] + 0.5 * (t_hat[i] - lag).powi(2) / gamma_t).sum::<f64>();
            let dmat = dyn6.damping_matrix()
                + vesselsim::core::nalgebra::Matrix6::from_diagonal(&Vector6::from_fn(|i, _| {
                    dyn6.quadratic_damping[i] * nu[i].abs()
                }));
            let k =
                j.transpose() * vesselsim::core::nalgebra::Matrix6::from_diagonal(&Vector6::from_column_slice(&kd)) * j;
            let p = (s_nu.transpose() * (dmat + k) * s_nu)[0] + (0..6).map(|i| kz[i] * z[i] * z[i]).sum::<f64>();
            f.set_inputs(&u).unwrap();
            f.step(1);
            (v, p)
        };
        // a set-point change steps η̈_d, so u_d jumps (the theory asks for a smooth u_d): V is
        // followed over each segment from the second step after the change
        let (mut drops, mut losses) = (Vec::new(), Vec::new());
        for sp in [[2.0, 1.0, 0.5, 0.0, 0.0, 45.0 * D], [-1.0, 2.0, 1.0, 5.0 * D, -5.0 * D, -30.0 * D]] {
            c.set_point(sp);
            step(&mut f, &mut c);
            let (v_start, mut p_prev) = step(&mut f, &mut c);
            let (mut v_end, mut loss) = (v_start, 0.0);
            for _ in 0..(60.0 / h).round() as usize {
                let (v, p) = step(&mut f, &mut c);
                loss += h * 0.5 * (p + p_prev);
                p_prev = p;
                v_end = v;
            }
            drops.push(v_start - v_end);
            losses.push(loss);
        }
        (drops, losses, pose(f.as_ref()).0)
    };
    let (drops, losses, eta) = run(0.05);
    let (drops2, losses2, _) = run(0.025);
    for k in 0..2 {
        let (gap, gap2) = (drops[k] - losses[k], drops2[k] - losses2[k]);
        eprintln!(
            "cascade segment {k}: V drops {:.6e}, loss {:.6e}, gap {gap:.3e} (h/2: {gap2:.3e})",
            drops[k], losses[k]
        );
        assert!(drops[k] > 0.0 && losses[k] > 0.0, "V rose: {drops:?}");
        // measured: 3.9 % and 10 % of the loss at h = 0.05, 2.1 % and 4.8 % at 0.025
        assert!(gap.abs() < 0.15 * losses[k] && gap2.abs() < 0.06 * losses2[k], "gap {gap}, {gap2} of {losses:?}");
        assert!((gap / gap2 - 2.0).abs() < 0.3, "first order in h: {gap} / {gap2}");
    }
    let target = [-1.0, 2.0, 1.0, 5.0 * D, -5.0 * D, -30.0 * D];
    for i in 0..6 {
        assert!((eta[i] - target[i]).abs() < 1e-3, "DOF {i}: {} vs {}", eta[i], target[i]);
    }
}
