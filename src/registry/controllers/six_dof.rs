//! The 6-DOF laws of the book's chapter 4 on craft that state their dynamics
//! ([`Dynamics6`]): `pid6` (§4.3.2–4.3.3) and `joystick` (§4.3.1), both through the thrust
//! allocation of control.md §3.

use super::{input_names, VesselContext, BIG};
use crate::params::{check_keys_of, choice, flag, list, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{from_control, spec, spec_named};
use vesselsim_control::actuation::{saturation_named, Actuation};
use vesselsim_control::pid6::{Joystick, Pid6, Pid6Gains};
use vesselsim_core::controller::Controller;
use vesselsim_core::dynamics::Dynamics6;

/// The allocation keys every 6-DOF law takes (each law's table lists them).
pub(super) const DOFS: ParamSpec = ParamSpec {
    name: "dofs",
    unit: "-",
    default: None,
    range: [0.0, 5.0],
    description: "DOFs steered, as indices 0..5 of [x y z phi theta psi] (default: every DOF an actuator acts in)",
};
pub(super) const WEIGHTS: ParamSpec = ParamSpec {
    name: "weights",
    unit: "-",
    default: None,
    range: [1e-12, 1e12],
    description: "allocation weights W, one per actuator (default 1): u = W^-1 B^T (B W^-1 B^T)^-1 tau",
};
pub(super) const U_MAX: ParamSpec = ParamSpec {
    name: "u_max",
    unit: "model units",
    default: None,
    range: [1e-12, BIG],
    description: "actuator limits |u_j| <= u_max_j, one per actuator (default: the model's input limits, else none)",
};
pub(super) const SATURATION: ParamSpec = ParamSpec {
    name: "saturation",
    unit: "-",
    default: None,
    range: [0.0, 0.0],
    description: "how limits are met: \"scale\" (default; keeps the force direction), \"clip\" or \"redistribute\"",
};

pub(super) fn dynamics(vessel: &VesselContext, kind: &str) -> Result<Dynamics6, ParamError> {
    vessel.info.dynamics.clone().ok_or_else(|| {
        ParamError::new(
            "type",
            format!(
                "{kind} needs a model that states its 6-DOF dynamics and actuators (rigid_body); '{}' does not (inputs {})",
                vessel.info.name,
                input_names(&vessel.info)
            ),
        )
    })
}

/// The allocation of `p`'s keys for `dyn6`.
pub(super) fn actuation(p: &ParamMap, vessel: &VesselContext, dyn6: &Dynamics6) -> Result<Actuation, ParamError> {
    let dofs = match list(p, "dofs")? {
        None => dyn6.actuated_dofs(),
        Some(v) => {
            if let Some(bad) = v.iter().find(|d| !(d.fract() == 0.0 && (0.0..6.0).contains(*d))) {
                return Err(ParamError::new("dofs", format!("element {bad}: DOF indices are 0..5")));
            }
            v.iter().map(|&d| d as usize).collect()
        }
    };
    let m = dyn6.actuators.len();
    let per_actuator = |key: &str| -> Result<Option<Vec<f64>>, ParamError> {
        let Some(v) = list(p, key)? else { return Ok(None) };
        let range = [WEIGHTS, U_MAX].iter().find(|s| s.name == key).map_or([0.0, BIG], |s| s.range);
        if v.len() != m {
            return Err(ParamError::new(key, format!("{} numbers: give one per actuator ({m})", v.len())));
        }
        if let Some(bad) = v.iter().find(|x| !(**x >= range[0] && **x <= range[1])) {
            return Err(ParamError::new(key, format!("element {bad} out of range [{}, {}]", range[0], range[1])));
        }
        Ok(Some(v))
    };
    let u_max = match per_actuator("u_max")? {
        Some(v) => Some(v),
        None => {
            let limits: Vec<Option<f64>> =
                dyn6.inputs.iter().map(|&i| vessel.info.inputs[i].limits.map(|[lo, hi]| hi.min(-lo))).collect();
            limits.iter().any(|l| l.is_some()).then(|| limits.iter().map(|l| l.unwrap_or(f64::INFINITY)).collect())
        }
    };
    let saturation = saturation_named(choice(p, "saturation", &["scale", "clip", "redistribute"])?)
        .unwrap_or(vesselsim_control::allocation::Saturation::Scale);
    Actuation::new(dyn6, &dofs, per_actuator("weights")?, u_max, saturation).map_err(from_control)
}

pub(super) const PID6_PARAMS: &[ParamSpec] = &[
    spec!("x", "m", 0.0, -BIG, BIG, "set-point north"),
    spec!("y", "m", 0.0, -BIG, BIG, "set-point east"),
    spec!("z", "m", 0.0, -BIG, BIG, "set-point down"),
    spec!("roll_deg", "deg", 0.0, -180.0, 180.0, "set-point roll phi"),
    spec!("pitch_deg", "deg", 0.0, -89.0, 89.0, "set-point pitch theta"),
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point heading psi"),
    spec!(
        "omega_n",
        "rad/s",
        0.5,
        1e-4,
        100.0,
        "closed-loop natural frequency, one number or six (x..psi): K_p = M_ii omega^2, K_d = 2 zeta omega M_ii, K_i = K_p omega / 10"
    ),
    spec!("zeta", "-", 1.0, 0.05, 10.0, "closed-loop relative damping"),
    ParamSpec {
        name: "kp",
        unit: "N/m, N m/rad",
        default: None,
        range: [0.0, BIG],
        description: "six proportional gains (default: pole placement on the vessel's M)",
    },
    ParamSpec {
        name: "kd",
        unit: "N s/m, N m s/rad",
        default: None,
        range: [0.0, BIG],
        description: "six derivative gains on nu (default: pole placement)",
    },
    ParamSpec {
        name: "ki",
        unit: "N/(m s), N m/(rad s)",
        default: None,
        range: [0.0, BIG],
        description: "six integral gains (default: pole placement; zeros: PD)",
    },
    spec!(
        "reference_omega",
        "rad/s",
        0.0,
        0.0,
        100.0,
        "natural frequency of a critically damped 2nd-order reference model from the first pose to the set-point (0: none, the set-point is tracked directly)"
    ),
    spec!("restoring_compensation", "0/1", 1.0, 0.0, 1.0, "add g(eta): the weight and buoyancy the craft states"),
    DOFS,
    WEIGHTS,
    U_MAX,
    SATURATION,
];

pub(super) fn six(
    p: &ParamMap,
    key: &str,
    table: &'static [ParamSpec],
    default: [f64; 6],
) -> Result<[f64; 6], ParamError> {
    let range = spec_named(table, key).range;
    match list(p, key)? {
        None => Ok(default),
        Some(v) if v.len() == 1 || v.len() == 6 => {
            if let Some(bad) = v.iter().find(|x| !(**x >= range[0] && **x <= range[1])) {
                return Err(ParamError::new(key, format!("element {bad} out of range [{}, {}]", range[0], range[1])));
            }
            Ok(std::array::from_fn(|i| if v.len() == 1 { v[0] } else { v[i] }))
        }
        Some(v) => Err(ParamError::new(key, format!("{} numbers: give 1 or 6 (x y z phi theta psi)", v.len()))),
    }
}

pub(super) fn build_pid6(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, PID6_PARAMS, &[])?;
    let dyn6 = dynamics(vessel, "pid6")?;
    let v = |n: &str| number_of(p, spec_named(PID6_PARAMS, n));
    let omega = six(p, "omega_n", PID6_PARAMS, [0.5; 6])?;
    let placed = Pid6Gains::pole_placement(&dyn6, omega, [v("zeta")?; 6]);
    let gains = Pid6Gains {
        kp: six(p, "kp", PID6_PARAMS, placed.kp)?,
        kd: six(p, "kd", PID6_PARAMS, placed.kd)?,
        ki: six(p, "ki", PID6_PARAMS, placed.ki)?,
    };
    let set_point = [v("x")?, v("y")?, v("z")?, v("roll_deg")? * DEG, v("pitch_deg")? * DEG, v("heading_deg")? * DEG];
    let reference = Some(v("reference_omega")?).filter(|w| *w > 0.0);
    let restoring = flag(p, spec_named(PID6_PARAMS, "restoring_compensation"))?.then(|| dyn6.restoring.clone());
    Ok(Box::new(Pid6::new(gains, set_point, reference, restoring, actuation(p, vessel, &dyn6)?)))
}

pub(super) const JOYSTICK_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "times",
        unit: "s",
        default: None,
        range: [-BIG, BIG],
        description:
            "schedule times, ascending (default [0]): each force holds from its time to the next, zero before the first",
    },
    ParamSpec {
        name: "tau",
        unit: "N, N m",
        default: None,
        range: [-BIG, BIG],
        description: "body forces [X Y Z K M N], six numbers per time (flat list), required",
    },
    spec!(
        "restoring_compensation",
        "0/1",
        0.0,
        0.0,
        1.0,
        "add g(eta) to the operator's force (hold the weight and buoyancy)"
    ),
    DOFS,
    WEIGHTS,
    U_MAX,
    SATURATION,
];

pub(super) fn build_joystick(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, JOYSTICK_PARAMS, &[])?;
    let dyn6 = dynamics(vessel, "joystick")?;
    let times = list(p, "times")?.unwrap_or_else(|| vec![0.0]);
    let flat = list(p, "tau")?.ok_or_else(|| ParamError::new("tau", "required key is missing"))?;
    if flat.len() != 6 * times.len() {
        return Err(ParamError::new(
            "tau",
            format!("{} numbers for {} times: give 6 per time (X Y Z K M N)", flat.len(), times.len()),
        ));
    }
    let forces = flat.chunks(6).map(|c| std::array::from_fn(|i| c[i])).collect();
    let restoring = flag(p, spec_named(JOYSTICK_PARAMS, "restoring_compensation"))?.then(|| dyn6.restoring.clone());
    Joystick::new(times, forces, restoring, actuation(p, vessel, &dyn6)?)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(from_control)
}
