//! `speed`: surge-speed control on the shaft command of any craft that has one (control.md
//! §7.1–7.2), designed on the surge model identified from the craft at the desired speed.

use super::VesselContext;
use crate::params::{check_keys_of, choice, number, number_of, ParamError, ParamMap, ParamSpec};
use crate::registry::{from_control, spec, spec_named};
use vesselsim_control::speed::{identify_surge, SpeedController, SpeedLaw};
use vesselsim_core::controller::Controller;

pub(super) const SPEED_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "speed",
        unit: "m/s",
        default: None,
        range: [1e-3, 100.0],
        description: "desired surge speed U_d (default: the vessel's nominal speed)",
    },
    ParamSpec {
        name: "method",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description:
            "\"pi\" (default: PI with propeller feed-forward, section 7.2), \"smc\" (sliding mode, Example 4.6) or \"cruise\" (the shaft held at its feed-forward, a slow integral of the low-passed speed: cruising, 6.2.3)",
    },
    ParamSpec {
        name: "omega_n",
        unit: "rad/s",
        default: None,
        range: [1e-5, 10.0],
        description: "pi: closed-loop natural frequency (default: 4 |a|, four times the open-loop surge pole at U_d)",
    },
    spec!("zeta", "-", 1.0, 0.05, 10.0, "pi: closed-loop relative damping"),
    ParamSpec {
        name: "kp",
        unit: "command/(m/s)",
        default: None,
        range: [0.0, 1e9],
        description: "pi: proportional gain (default: (2 zeta omega_n + a)/b from the identified surge model)",
    },
    ParamSpec {
        name: "ki",
        unit: "command/m",
        default: None,
        range: [0.0, 1e9],
        description: "pi: integral gain (default: omega_n^2/b); cruise: (default a^2/(4b), the critically damped integral loop)",
    },
    ParamSpec {
        name: "cruise_time_constant",
        unit: "s",
        default: None,
        range: [1e-3, 1e5],
        description: "cruise: time constant of the speed's low-pass (default 1/|a|, the open-loop surge's)",
    },
    spec!("eta", "m/s^2", 0.1, 1e-9, 100.0, "smc: convergence rate of the sliding surface u - u_d"),
    spec!("phi", "m/s", 0.1, 1e-9, 100.0, "smc: boundary layer of tanh"),
    spec!(
        "reference_omega",
        "rad/s",
        0.0,
        0.0,
        100.0,
        "first-order reference from the first measured speed to U_d (0: none, a step to U_d)"
    ),
];

pub(super) fn build_speed(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, SPEED_PARAMS, &[])?;
    let info = &vessel.info;
    let spec = |n: &str| spec_named(SPEED_PARAMS, n);
    let shaft = info.shaft.ok_or_else(|| {
        ParamError::new("type", format!("speed needs a model with a shaft command; '{}' has none", info.name))
    })?;
    let fleet = vessel
        .fleet()
        .ok_or_else(|| ParamError::new("type", "speed identifies its vessel's surge: build it for a fleet"))?;
    let speed = match number(p, "speed", spec("speed").range)? {
        Some(s) => s,
        None => info
            .nominal_speed
            .ok_or_else(|| ParamError::new("speed", format!("required: '{}' states no nominal speed", info.name)))?,
    };
    let limits = info.inputs[shaft.command].limits.unwrap_or([-f64::INFINITY, f64::INFINITY]);
    if !limits[1].is_finite() {
        return Err(ParamError::new(
            "type",
            format!("speed needs the shaft command's upper limit; '{}' states none", info.name),
        ));
    }
    let model = identify_surge(fleet, speed, limits[1]).map_err(from_control)?;
    let method = choice(p, "method", &["pi", "smc", "cruise"])?;
    let only = |keys: &[&str], m: &str| -> Result<(), ParamError> {
        match keys.iter().find(|k| p.contains_key(**k)) {
            Some(k) => Err(ParamError::new(*k, format!("only with method = \"{m}\""))),
            None => Ok(()),
        }
    };
    let law = match method {
        "smc" => {
            only(&["omega_n", "zeta", "kp", "ki", "cruise_time_constant"], "pi")?;
            SpeedLaw::SlidingMode { eta: number_of(p, spec("eta"))?, phi: number_of(p, spec("phi"))? }
        }
        "cruise" => {
            only(&["eta", "phi"], "smc")?;
            only(&["omega_n", "zeta", "kp"], "pi")?;
            let ki = number(p, "ki", spec("ki").range)?.unwrap_or(model.a * model.a / (4.0 * model.b));
            let tau =
                number(p, "cruise_time_constant", spec("cruise_time_constant").range)?.unwrap_or(1.0 / model.a.abs());
            SpeedLaw::Cruise { ki, tau }
        }
        _ => {
            only(&["eta", "phi"], "smc")?;
            only(&["cruise_time_constant"], "cruise")?;
            let omega = number(p, "omega_n", spec("omega_n").range)?.unwrap_or(4.0 * model.a.abs());
            let zeta = number_of(p, spec("zeta"))?;
            let kp = number(p, "kp", spec("kp").range)?.unwrap_or(((2.0 * zeta * omega + model.a) / model.b).max(0.0));
            let ki = number(p, "ki", spec("ki").range)?.unwrap_or(omega * omega / model.b);
            SpeedLaw::Pi { kp, ki }
        }
    };
    let omega_ref = match number_of(p, spec("reference_omega"))? {
        w if w > 0.0 => w,
        _ => f64::INFINITY,
    };
    Ok(Box::new(SpeedController::new(model, law, shaft.command, limits, omega_ref)))
}
