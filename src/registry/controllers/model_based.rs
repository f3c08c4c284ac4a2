//! The model-based laws of the book's §4.5 on craft that state their dynamics ([`Dynamics6`]):
//! `fl`, `adaptive_fl`, `slotine_li`, `sadegh_horowitz`, `passive_adaptive` and `cascaded_adaptive`, through the
//! allocation of `pid6`.

use super::six_dof::{actuation, dynamics, six, DOFS, SATURATION, U_MAX, WEIGHTS};
use super::{VesselContext, BIG};
use crate::params::{check_keys_of, list, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{spec, spec_named};
use vesselsim_control::model_based::{Cascade, ModelBased, ModelLaw, Parametrisation, Theta, N_THETA};
use vesselsim_core::controller::Controller;

pub(super) const MODEL_BASED_PARAMS: &[ParamSpec] = &[
    spec!("x", "m", 0.0, -BIG, BIG, "set-point north"),
    spec!("y", "m", 0.0, -BIG, BIG, "set-point east"),
    spec!("z", "m", 0.0, -BIG, BIG, "set-point down"),
    spec!("roll_deg", "deg", 0.0, -180.0, 180.0, "set-point roll phi"),
    spec!("pitch_deg", "deg", 0.0, -89.0, 89.0, "set-point pitch theta"),
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point heading psi"),
    spec!(
        "reference_omega",
        "rad/s",
        0.2,
        0.0,
        100.0,
        "natural frequency of the critically damped 2nd-order reference model that gives eta_d, its rate and acceleration (0: the set-point itself)"
    ),
    spec!("omega_n", "rad/s", 0.5, 1e-4, 100.0, "closed-loop natural frequency, one number or six (x..psi)"),
    spec!("zeta", "-", 1.0, 0.05, 10.0, "closed-loop relative damping"),
    ParamSpec {
        name: "kp",
        unit: "-",
        default: None,
        range: [0.0, BIG],
        description: "1 or 6: fl, adaptive_fl K_p (1/s^2, default omega^2); sadegh_horowitz K_P (N/m, default M_ii omega^2)",
    },
    ParamSpec {
        name: "kd",
        unit: "-",
        default: None,
        range: [0.0, BIG],
        description: "1 or 6: fl, adaptive_fl K_d (1/s, default 2 zeta omega); slotine_li, sadegh_horowitz, passive_adaptive K_D (N s/m, default M_ii omega)",
    },
    ParamSpec {
        name: "ki",
        unit: "1/s^3",
        default: None,
        range: [0.0, BIG],
        description: "1 or 6: fl only, K_i (default 0)",
    },
    ParamSpec {
        name: "lambda",
        unit: "1/s",
        default: None,
        range: [0.0, 100.0],
        description: "1 or 6: slotine_li, sadegh_horowitz: s = d(eta~)/dt + lambda eta~; passive_adaptive: s = d(eta~)/dt + 2 lambda eta~ + lambda^2 int eta~ (default omega_n)",
    },
    spec!("ka", "N s/m^3", 0.0, 0.0, BIG, "sadegh_horowitz: k_a on |eta~|^2 s"),
    ParamSpec {
        name: "gamma",
        unit: "-",
        default: None,
        range: [0.0, BIG],
        description: "adaptive laws: Gamma = gamma * diag(max(|theta0_k|, 1)) for one number (default 100 for adaptive_fl, 10 for the others), or the 22 diagonal entries",
    },
    spec!("sigma", "1/s", 0.0, 0.0, 100.0, "adaptive laws: sigma-modification, a leakage theta' += -sigma (theta - theta0) (1/s)"),
    spec!(
        "initial_fraction",
        "-",
        1.0,
        0.0,
        100.0,
        "adaptive laws: theta0 = this times the craft's own parameters (M, D, D_q diagonals, W - B, W r_g - B r_b)"
    ),
    spec!("m_min_fraction", "-", 0.1, 1e-6, 1.0, "adaptive_fl: the estimated M_ii is kept >= this times the craft's"),
    ParamSpec {
        name: "kz",
        unit: "-",
        default: None,
        range: [0.0, BIG],
        description: "1 or 6: cascaded_adaptive: K_z of the actuator error, T z' = -K_z z + ... (default 1: each error decays with its own lag)",
    },
    spec!("gamma_t", "1/unit^2", 1e-4, 0.0, BIG, "cascaded_adaptive: Gamma_T of the lag estimates, T^' = -Gamma_T u_d' z (in the actuators' units squared: small for commands in N)"),
    spec!("t_min", "s", 0.01, 1e-6, 1e3, "cascaded_adaptive: the lag estimates are kept >= this"),
    spec!("actuator_fraction", "-", 1.0, 1e-3, 100.0, "cascaded_adaptive: T^0 = this times the craft's actuator lags"),
    DOFS,
    WEIGHTS,
    U_MAX,
    SATURATION,
];

/// Builds the law `kind` ("fl", "adaptive_fl", "slotine_li", "sadegh_horowitz", "passive_adaptive",
/// "cascaded_adaptive").
pub(super) fn build_model_based(
    p: &ParamMap,
    vessel: &VesselContext,
    kind: &'static str,
) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, MODEL_BASED_PARAMS, &[])?;
    let dyn6 = dynamics(vessel, kind)?;
    let v = |n: &str| number_of(p, spec_named(MODEL_BASED_PARAMS, n));
    let owned: &[(&str, &[&str])] = &[
        ("kp", &["fl", "adaptive_fl", "sadegh_horowitz"]),
        ("ki", &["fl"]),
        ("lambda", &["slotine_li", "sadegh_horowitz", "passive_adaptive", "cascaded_adaptive"]),
        ("kz", &["cascaded_adaptive"]),
        ("gamma_t", &["cascaded_adaptive"]),
        ("t_min", &["cascaded_adaptive"]),
        ("actuator_fraction", &["cascaded_adaptive"]),
        ("ka", &["sadegh_horowitz"]),
        ("gamma", &["adaptive_fl", "slotine_li", "sadegh_horowitz", "passive_adaptive", "cascaded_adaptive"]),
        ("sigma", &["adaptive_fl", "slotine_li", "sadegh_horowitz", "passive_adaptive", "cascaded_adaptive"]),
        (
            "initial_fraction",
            &["adaptive_fl", "slotine_li", "sadegh_horowitz", "passive_adaptive", "cascaded_adaptive"],
        ),
        ("m_min_fraction", &["adaptive_fl"]),
    ];
    for (key, laws) in owned {
        if p.contains_key(*key) && !laws.contains(&kind) {
            return Err(ParamError::new(*key, format!("not a parameter of {kind} (only {})", laws.join(", "))));
        }
    }
    let t = MODEL_BASED_PARAMS;
    let w = six(p, "omega_n", t, [0.5; 6])?;
    let zeta = v("zeta")?;
    let m: [f64; 6] = std::array::from_fn(|i| dyn6.mass[i][i]);
    let (model, truth) = Parametrisation::of(&dyn6);
    let law = match kind {
        "fl" => ModelLaw::Fl {
            kp: six(p, "kp", t, w.map(|w| w * w))?,
            kd: six(p, "kd", t, w.map(|w| 2.0 * zeta * w))?,
            ki: six(p, "ki", t, [0.0; 6])?,
        },
        "adaptive_fl" => {
            let fraction = v("m_min_fraction")?;
            ModelLaw::AdaptiveFl {
                kp: six(p, "kp", t, w.map(|w| w * w))?,
                kd: six(p, "kd", t, w.map(|w| 2.0 * zeta * w))?,
                m_min: m.map(|m| fraction * m),
            }
        }
        "slotine_li" => ModelLaw::SlotineLi {
            lambda: six(p, "lambda", t, w)?,
            kd: six(p, "kd", t, std::array::from_fn(|i| m[i] * w[i]))?,
        },
        "cascaded_adaptive" => ModelLaw::CascadedAdaptive {
            lambda: six(p, "lambda", t, w)?,
            kd: six(p, "kd", t, std::array::from_fn(|i| m[i] * w[i]))?,
            kz: six(p, "kz", t, [1.0; 6])?,
            gamma_t: [v("gamma_t")?; 6],
            t_min: v("t_min")?,
        },
        "passive_adaptive" => ModelLaw::PassiveAdaptive {
            lambda: six(p, "lambda", t, w)?,
            kd: six(p, "kd", t, std::array::from_fn(|i| m[i] * w[i]))?,
        },
        _ => ModelLaw::SadeghHorowitz {
            lambda: six(p, "lambda", t, w)?,
            kp: six(p, "kp", t, std::array::from_fn(|i| m[i] * w[i] * w[i]))?,
            kd: six(p, "kd", t, std::array::from_fn(|i| m[i] * w[i]))?,
            ka: v("ka")?,
        },
    };
    if let ModelLaw::Fl { kp, kd, .. } | ModelLaw::AdaptiveFl { kp, kd, .. } = &law {
        if let Some(i) = (0..6).find(|&i| !(kp[i] > 0.0 && kd[i] > 0.0)) {
            return Err(ParamError::new("kp", format!("DOF {i}: kp and kd must be > 0 (the error dynamics' poles)")));
        }
    }
    let theta = if kind == "fl" { truth } else { truth * v("initial_fraction")? };
    let scale = if kind == "adaptive_fl" { 100.0 } else { 10.0 };
    let gamma = match list(p, "gamma")? {
        None => Theta::from_fn(|k, _| scale * theta[k].abs().max(1.0)),
        Some(g) if g.len() == 1 && g[0] >= 0.0 && g[0].is_finite() => {
            Theta::from_fn(|k, _| g[0] * theta[k].abs().max(1.0))
        }
        Some(g) if g.len() == N_THETA && g.iter().all(|x| *x >= 0.0 && x.is_finite()) => Theta::from_column_slice(&g),
        Some(g) => {
            return Err(ParamError::new(
                "gamma",
                format!("{} numbers: give 1 (a scale) or {N_THETA} (the diagonal of Gamma), each >= 0", g.len()),
            ))
        }
    };
    let set_point = [v("x")?, v("y")?, v("z")?, v("roll_deg")? * DEG, v("pitch_deg")? * DEG, v("heading_deg")? * DEG];
    let reference = Some(v("reference_omega")?).filter(|w| *w > 0.0);
    let mut c =
        ModelBased::new(law, model, theta, gamma, v("sigma")?, set_point, reference, actuation(p, vessel, &dyn6)?);
    if kind == "cascaded_adaptive" {
        let Some(lag) = &dyn6.actuator_lag else {
            return Err(ParamError::new(
                "type",
                format!(
                    "cascaded_adaptive needs a model with actuator dynamics (rigid_body_actuated); '{}' has none",
                    vessel.info.name
                ),
            ));
        };
        let actuators: Vec<(usize, [f64; 6])> =
            dyn6.inputs.iter().copied().zip(dyn6.actuators.iter().copied()).collect();
        let fraction = v("actuator_fraction")?;
        let t_hat = actuators.iter().map(|(i, _)| fraction * lag.time_constants[*i]).collect();
        c = c.with_cascade(Cascade::new(actuators, lag.states, t_hat));
    }
    Ok(Box::new(c))
}

pub(super) fn build_fl(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    build_model_based(p, vessel, "fl")
}

pub(super) fn build_adaptive_fl(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    build_model_based(p, vessel, "adaptive_fl")
}

pub(super) fn build_slotine_li(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    build_model_based(p, vessel, "slotine_li")
}

pub(super) fn build_sadegh_horowitz(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    build_model_based(p, vessel, "sadegh_horowitz")
}

pub(super) fn build_passive_adaptive(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    build_model_based(p, vessel, "passive_adaptive")
}

pub(super) fn build_cascaded_adaptive(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    build_model_based(p, vessel, "cascaded_adaptive")
}
