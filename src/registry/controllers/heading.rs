//! The heading autopilots (`heading_pid`, `heading_kf`, `heading_smc`, `heading_mras`,
//! `heading_lq`), waypoint guidance (`los`) and the zig-zag manoeuvre, on the rudder a model
//! states.

use super::{input_names, rudder_channel, VesselContext, BIG};
use crate::params::{check_keys_of, choice, flag, list, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{from_control, spec, spec_named};
use vesselsim_control::heading_filter::{HeadingFilter, NotchLowPassFilter};
use vesselsim_control::heading_pid::GainSchedule;
use vesselsim_control::{HeadingPid, HeadingPidGains, LosAutopilot, LosLaw, ZigZag};
use vesselsim_core::controller::Controller;

pub(super) const HEADING_PID_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "heading_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-360.0, 360.0],
        description: "heading set-point psi_d",
    },
    ParamSpec {
        name: "kp",
        unit: "rad/rad",
        default: None,
        range: [0.0, 1e6],
        description: "proportional gain (give kp, kd, ki, or omega_n and zeta)",
    },
    ParamSpec { name: "kd", unit: "s", default: None, range: [0.0, 1e6], description: "derivative gain on yaw rate" },
    ParamSpec { name: "ki", unit: "1/s", default: None, range: [0.0, 1e6], description: "integral gain" },
    ParamSpec {
        name: "omega_n",
        unit: "rad/s",
        default: Some(0.05),
        range: [1e-4, 10.0],
        description: "closed-loop natural frequency (Nomoto pole placement)",
    },
    ParamSpec {
        name: "zeta",
        unit: "-",
        default: Some(1.0),
        range: [0.05, 10.0],
        description: "closed-loop relative damping",
    },
    ParamSpec {
        name: "nomoto_k",
        unit: "1/s",
        default: None,
        range: [-100.0, 100.0],
        description: "Nomoto gain K for the pole placement (default: the vessel's, from its linearisation)",
    },
    ParamSpec {
        name: "nomoto_t",
        unit: "s",
        default: None,
        range: [-1e5, 1e5],
        description: "Nomoto time constant T = T1 + T2 - T3 (default: the vessel's; negative: course unstable)",
    },
    ParamSpec {
        name: "rudder_limit_deg",
        unit: "deg",
        default: None,
        range: [0.1, 90.0],
        description: "rudder limit for saturation and anti-windup (default: the model's input limit)",
    },
    ParamSpec {
        name: "channel",
        unit: "-",
        default: None,
        range: [0.0, 64.0],
        description: "index of the steered command among the inputs (default: the model's rudder command)",
    },
    spec!(
        "speed_scheduling",
        "0/1",
        0.0,
        0.0,
        1.0,
        "recompute the pole-placement gains every step from K = K0 U/U0, T = T0 U0/U at the measured speed (Fossen 1994 6.3.2)"
    ),
    ParamSpec {
        name: "design_speed",
        unit: "m/s",
        default: None,
        range: [1e-3, 100.0],
        description: "speed_scheduling: U0, the speed of the Nomoto constants (default: the vessel's nominal speed)",
    },
    ParamSpec {
        name: "wave_filter",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description: "in front of the law (Fossen 1994 6.1.1-6.1.2): \"none\" (default), \"deadband\" on the heading error, or \"notch\" (notch + low-pass on heading and yaw rate)",
    },
    spec!("deadband_deg", "deg", 1.0, 0.0, 45.0, "wave_filter = \"deadband\": the dead-band"),
    spec!("notch_omega", "rad/s", 0.8, 1e-3, 100.0, "wave_filter = \"notch\": notch frequency omega_0 (the encounter peak)"),
    spec!("notch_zeta", "-", 0.1, 1e-3, 0.999, "wave_filter = \"notch\": notch depth |h_n(j omega_0)| = zeta"),
    ParamSpec {
        name: "lowpass_omega",
        unit: "rad/s",
        default: None,
        range: [1e-4, 100.0],
        description: "wave_filter = \"notch\": low-pass corner omega_f (default omega_0 / 2)",
    },
    ParamSpec {
        name: "min_speed",
        unit: "m/s",
        default: None,
        range: [1e-3, 100.0],
        description: "speed_scheduling: the gains hold below this speed (default: U0 / 4)",
    },
];

pub(super) fn build_heading_pid(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, HEADING_PID_PARAMS, &[])?;
    Ok(Box::new(heading_pid(p, vessel)?))
}

/// The heading PID of `p` (keys already checked by the caller).
pub(super) fn heading_pid(p: &ParamMap, vessel: &VesselContext) -> Result<HeadingPid, ParamError> {
    let info = &vessel.info;
    let spec = |n: &str| spec_named(HEADING_PID_PARAMS, n);
    let gains = match (
        number(p, "kp", spec("kp").range)?,
        number(p, "kd", spec("kd").range)?,
        number(p, "ki", spec("ki").range)?,
    ) {
        (Some(kp), Some(kd), Some(ki)) => {
            for k in ["omega_n", "zeta", "nomoto_k", "nomoto_t"] {
                if p.contains_key(k) {
                    return Err(ParamError::new(k, "give either kp, kd, ki or the pole-placement keys, not both"));
                }
            }
            HeadingPidGains { kp, kd, ki }
        }
        (None, None, None) => {
            let [k, t] = vessel.nomoto_from(p, ["nomoto_k", "nomoto_t"], HEADING_PID_PARAMS)?;
            HeadingPidGains::from_nomoto(k, t, number_of(p, spec("omega_n"))?, number_of(p, spec("zeta"))?)
        }
        .map_err(|e| ParamError::new("omega_n", e.to_string()))?,
        _ => return Err(ParamError::new("kp", "give all three of kp, kd, ki (or none, for pole placement)")),
    };
    let channel = match number(p, "channel", spec("channel").range)? {
        Some(c) if c.fract() == 0.0 && (c as usize) < info.inputs.len() => c as usize,
        Some(_) => {
            return Err(ParamError::new(
                "channel",
                format!("must be an input index 0..{} ({})", info.inputs.len() - 1, input_names(info)),
            ))
        }
        None => rudder_channel(info)?,
    };
    let limit = match number(p, "rudder_limit_deg", spec("rudder_limit_deg").range)? {
        Some(d) => d * DEG,
        None => match info.inputs[channel].limits {
            Some([lo, hi]) => hi.min(-lo),
            None => return Err(ParamError::new("rudder_limit_deg", "required: the model's input has no limit")),
        },
    };
    let psi_d = number_of(p, spec("heading_deg"))? * DEG;
    let mut c = HeadingPid::new(gains, psi_d, limit).map_err(|e| ParamError::new("kp", e.to_string()))?;
    c.channel = channel;
    if flag(p, spec("speed_scheduling"))? {
        if p.contains_key("kp") {
            return Err(ParamError::new(
                "speed_scheduling",
                "schedules the pole placement: give omega_n, zeta, not kp, kd, ki",
            ));
        }
        let [k, t] = vessel.nomoto_from(p, ["nomoto_k", "nomoto_t"], HEADING_PID_PARAMS)?;
        let speed = match number(p, "design_speed", spec("design_speed").range)? {
            Some(u) => u,
            None => info.nominal_speed.ok_or_else(|| {
                ParamError::new("design_speed", format!("required: '{}' states no nominal speed", info.name))
            })?,
        };
        let min_speed = number(p, "min_speed", spec("min_speed").range)?.unwrap_or(speed / 4.0);
        let (omega_n, zeta) = (number_of(p, spec("omega_n"))?, number_of(p, spec("zeta"))?);
        c.schedule = Some(GainSchedule { nomoto: [k, t], speed, min_speed, omega_n, zeta });
    } else if let Some(k) = ["design_speed", "min_speed"].iter().find(|k| p.contains_key(**k)) {
        return Err(ParamError::new(*k, "only with speed_scheduling = 1"));
    }
    let filter_keys = ["deadband_deg", "notch_omega", "notch_zeta", "lowpass_omega"];
    let only =
        |allowed: &[&str], what: &str| match filter_keys.iter().find(|k| p.contains_key(**k) && !allowed.contains(k)) {
            Some(k) => Err(ParamError::new(*k, format!("not with wave_filter = \"{what}\""))),
            None => Ok(()),
        };
    c.filter = match choice(p, "wave_filter", &["none", "deadband", "notch"])? {
        "deadband" => {
            only(&["deadband_deg"], "deadband")?;
            HeadingFilter::DeadBand(number_of(p, spec("deadband_deg"))? * DEG)
        }
        "notch" => {
            only(&["notch_omega", "notch_zeta", "lowpass_omega"], "notch")?;
            let (w0, z) = (number_of(p, spec("notch_omega"))?, number_of(p, spec("notch_zeta"))?);
            let wf = number(p, "lowpass_omega", spec("lowpass_omega").range)?.unwrap_or(w0 / 2.0);
            let dt = vessel.fleet().map(|f| f.config().dt).ok_or_else(|| {
                ParamError::new("wave_filter", "the notch is discretised at the fleet's step: build it for a fleet")
            })?;
            HeadingFilter::NotchLowPass {
                heading: NotchLowPassFilter::new(w0, z, wf, dt),
                rate: NotchLowPassFilter::new(w0, z, wf, dt),
                unwrap: None,
            }
        }
        _ => {
            only(&[], "none")?;
            HeadingFilter::None
        }
    };
    Ok(c)
}

pub(super) const HEADING_KF_PARAMS: &[ParamSpec] = &[
    spec!("wave_omega0", "rad/s", 0.8, 0.01, 10.0, "Kalman wave filter: wave (encounter) peak frequency"),
    spec!("wave_lambda", "-", 0.1, 0.01, 2.0, "Kalman wave filter: relative damping of the wave model"),
    spec!("wave_gain", "-", 0.02, 1e-9, 100.0, "Kalman wave filter: K_w of the wave model"),
    spec!("sigma_deg", "deg", 0.5, 1e-6, 90.0, "Kalman wave filter: heading measurement noise std"),
    spec!("q_wave", "-", 1.0, 0.0, 1e9, "Kalman wave filter: wave process-noise intensity"),
    spec!("q_r", "rad^2/s^3", 1e-8, 0.0, 1e9, "Kalman wave filter: yaw-rate process-noise intensity"),
    spec!("q_bias", "rad^2/s", 1e-10, 0.0, 1e9, "Kalman wave filter: rudder-bias process-noise intensity"),
    spec!(
        "wave_tracking",
        "0/1",
        0.0,
        0.0,
        1.0,
        "1: the wave-frequency tracker (control.md 9.4) re-tunes wave_omega0 to the encounter frequency"
    ),
    spec!("tracker_omega_hp", "rad/s", 0.3, 1e-4, 10.0, "wave_tracking: high-pass in front of the tracker"),
    spec!(
        "tracker_omega_f",
        "rad/s",
        4.0,
        0.01,
        100.0,
        "wave_tracking: the tracker's filter frequency (above the waves)"
    ),
    spec!("tracker_gain", "-", 1.0, 1e-6, 1e6, "wave_tracking: the tracker's adaptation gain K_f"),
    spec!("tracker_omega_min", "rad/s", 0.4, 1e-3, 10.0, "wave_tracking: lower bound of the tracked frequency"),
    spec!(
        "retune",
        "-",
        0.01,
        0.0,
        1.0,
        "wave_tracking: relative change of the tracked frequency that rediscretises the filter"
    ),
];

pub(super) fn build_heading_kf(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let pid_keys: Vec<&str> = HEADING_PID_PARAMS.iter().map(|s| s.name).collect();
    check_keys_of(p, HEADING_KF_PARAMS, &pid_keys)?;
    let v = |n: &str| number_of(p, spec_named(HEADING_KF_PARAMS, n));
    let [k, t] = vessel.nomoto_from(p, ["nomoto_k", "nomoto_t"], HEADING_PID_PARAMS)?;
    let mut pid = p.clone();
    for s in HEADING_KF_PARAMS {
        pid.remove(s.name);
    }
    let q = [v("q_wave")?, v("q_r")?, v("q_bias")?];
    let design = (k, t, v("wave_omega0")?, v("wave_lambda")?, v("wave_gain")?, q, (v("sigma_deg")? * DEG).powi(2));
    let mut c = vesselsim_control::observers::FilteredHeadingAutopilot::new(heading_pid(&pid, vessel)?, design)
        .map_err(from_control)?;
    let tracking = flag(p, spec_named(HEADING_KF_PARAMS, "wave_tracking"))?;
    let tracker_keys = ["tracker_omega_hp", "tracker_omega_f", "tracker_gain", "tracker_omega_min", "retune"];
    if tracking {
        use vesselsim_control::observers::{WaveFrequencyTracker, WaveTracking};
        let tracker = WaveFrequencyTracker {
            omega_f: v("tracker_omega_f")?,
            k_f: v("tracker_gain")?,
            omega_min: v("tracker_omega_min")?,
            ..WaveFrequencyTracker::default()
        };
        c.tracking = Some(WaveTracking::new(tracker, v("tracker_omega_hp")?, v("retune")?));
    } else if let Some(k) = tracker_keys.iter().find(|k| p.contains_key(**k)) {
        return Err(ParamError::new(*k, "only with wave_tracking = 1"));
    }
    Ok(Box::new(c))
}

pub(super) const HEADING_SMC_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point psi_ref"),
    ParamSpec {
        name: "k_hat",
        unit: "1/s",
        default: None,
        range: [1e-6, 100.0],
        description: "Nomoto gain estimate (default: the vessel's, from its linearisation)",
    },
    ParamSpec {
        name: "t_hat",
        unit: "s",
        default: None,
        range: [1e-3, 1e5],
        description: "Nomoto time-constant estimate (default: the vessel's)",
    },
    spec!("n3_hat", "s^2", 0.0, 0.0, 1e6, "Norrbin cubic term estimate (0: linear Nomoto)"),
    spec!("n1_hat", "-", 1.0, 0.0, 1e3, "Norrbin linear term estimate"),
    spec!("lambda", "rad/s", 0.05, 1e-4, 10.0, "sliding-surface bandwidth"),
    spec!("kd", "-", 0.0, 0.0, 1e6, "linear gain K_d (with k_sigma = 0: a PID)"),
    spec!("k_sigma", "-", 0.1, 0.0, 1e6, "switching gain K_sigma"),
    spec!("phi_b", "rad/s", 0.01, 1e-9, 10.0, "boundary layer"),
    spec!("omega_ref", "rad/s", 0.05, 1e-4, 10.0, "bandwidth of the reference model (s + omega)^3"),
    spec!("rudder_limit_deg", "deg", 35.0, 0.1, 90.0, "rudder command limit"),
];

pub(super) fn build_heading_smc(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    use vesselsim_control::sliding_mode::{IntegralSmcHeading, SmcHeadingAutopilot};
    check_keys_of(p, HEADING_SMC_PARAMS, &[])?;
    let v = |n: &str| number_of(p, spec_named(HEADING_SMC_PARAMS, n));
    let [k_hat, t_hat] = vessel.nomoto_from(p, ["k_hat", "t_hat"], HEADING_SMC_PARAMS)?;
    let smc = IntegralSmcHeading {
        k_hat,
        t_hat,
        n3_hat: v("n3_hat")?,
        n1_hat: v("n1_hat")?,
        lambda: v("lambda")?,
        kd: v("kd")?,
        k_sigma: v("k_sigma")?,
        phi_b: v("phi_b")?,
        z: 0.0,
    };
    let mut c = SmcHeadingAutopilot::new(smc, v("heading_deg")? * DEG, v("omega_ref")?, v("rudder_limit_deg")? * DEG)
        .map_err(from_control)?;
    c.channel = rudder_channel(info)?;
    Ok(Box::new(c))
}

pub(super) const HEADING_MRAS_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point psi_r"),
    spec!("omega_n", "rad/s", 0.05, 1e-4, 10.0, "reference-model natural frequency"),
    spec!("zeta", "-", 1.0, 0.05, 10.0, "reference-model relative damping"),
    spec!("gamma_p", "-", 1e-2, 0.0, 1e6, "adaptation gain of K_p"),
    spec!("gamma_d", "-", 3.0, 0.0, 1e6, "adaptation gain of K_d"),
    ParamSpec {
        name: "nomoto_k",
        unit: "1/s",
        default: None,
        range: [1e-6, 100.0],
        description: "Nomoto K for the initial gains (default: the vessel's, from its linearisation)",
    },
    ParamSpec {
        name: "nomoto_t",
        unit: "s",
        default: None,
        range: [1e-3, 1e5],
        description: "Nomoto T for the initial gains (default: the vessel's)",
    },
    spec!("initial_fraction", "-", 1.0, 1e-3, 10.0, "initial gains as a fraction of the ideal K_p*, K_d*"),
    spec!("rudder_limit_deg", "deg", 35.0, 0.1, 90.0, "rudder command limit"),
];

pub(super) fn build_heading_mras(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    use vesselsim_control::adaptive::{MrasAutopilot, MrasHeading};
    check_keys_of(p, HEADING_MRAS_PARAMS, &[])?;
    let v = |n: &str| number_of(p, spec_named(HEADING_MRAS_PARAMS, n));
    let [k, t] = vessel.nomoto_from(p, ["nomoto_k", "nomoto_t"], HEADING_MRAS_PARAMS)?;
    let (wn, z, f) = (v("omega_n")?, v("zeta")?, v("initial_fraction")?);
    let ideal = [t * wn * wn / k, (2.0 * z * wn * t - 1.0) / k];
    if ideal[1] < 0.0 {
        return Err(ParamError::new("omega_n", format!("value {wn}: K_d* < 0, need 2 zeta omega_n T >= 1")));
    }
    let mras =
        MrasHeading::new(wn, z, [v("gamma_p")?, v("gamma_d")?], [f * ideal[0], f * ideal[1]]).map_err(from_control)?;
    let mut c =
        MrasAutopilot::new(mras, v("heading_deg")? * DEG, v("rudder_limit_deg")? * DEG).map_err(from_control)?;
    c.channel = rudder_channel(info)?;
    Ok(Box::new(c))
}

pub(super) const HEADING_LQ_PARAMS: &[ParamSpec] = &[
    spec!("lambda", "-", 10.0, 1e-6, 1e6, "rudder weight lambda in J = int(psi_err^2 + q22 r^2 + lambda delta^2)"),
    spec!("q22", "s^2", 0.0, 0.0, 1e6, "yaw-rate weight q22"),
];

pub(super) fn build_heading_lq(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let pid_keys: Vec<&str> = HEADING_PID_PARAMS
        .iter()
        .map(|s| s.name)
        .filter(|n| !["kp", "kd", "ki", "omega_n", "zeta"].contains(n))
        .collect();
    check_keys_of(p, HEADING_LQ_PARAMS, &pid_keys)?;
    let [k, t] = vessel.nomoto_from(p, ["nomoto_k", "nomoto_t"], HEADING_PID_PARAMS)?;
    let (kp, kd) = vesselsim_control::lq::nomoto_lq_gains(
        k,
        t,
        number_of(p, spec_named(HEADING_LQ_PARAMS, "lambda"))?,
        number_of(p, spec_named(HEADING_LQ_PARAMS, "q22"))?,
    );
    let mut pid = p.clone();
    for key in ["lambda", "q22", "nomoto_k", "nomoto_t"] {
        pid.remove(key);
    }
    for (key, v) in [("kp", kp), ("kd", kd), ("ki", 0.0)] {
        pid.insert(key.into(), crate::params::ParamValue::Number(v));
    }
    Ok(Box::new(heading_pid(&pid, vessel)?))
}

pub(super) const LOS_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "waypoints",
        unit: "m",
        default: None,
        range: [-BIG, BIG],
        description: "waypoints as a flat list [x1, y1, x2, y2, ...] (north, east), at least two",
    },
    ParamSpec {
        name: "lookahead",
        unit: "m",
        default: None,
        range: [0.1, 1e6],
        description: "LOS lookahead distance Delta",
    },
    ParamSpec {
        name: "acceptance_radius",
        unit: "m",
        default: None,
        range: [0.1, 1e6],
        description: "circle of acceptance R around each waypoint",
    },
    ParamSpec {
        name: "kappa",
        unit: "-",
        default: Some(0.0),
        range: [0.0, 100.0],
        description: "integral LOS gain (0: plain lookahead LOS)",
    },
];

pub(super) fn build_los(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let pid_keys: Vec<&str> = HEADING_PID_PARAMS.iter().map(|s| s.name).filter(|n| *n != "heading_deg").collect();
    check_keys_of(p, LOS_PARAMS, &pid_keys)?;
    let flat = list(p, "waypoints")?.ok_or_else(|| ParamError::new("waypoints", "required key is missing"))?;
    if flat.len() % 2 != 0 || flat.len() < 4 {
        return Err(ParamError::new(
            "waypoints",
            format!("{} numbers: give x, y pairs of at least two waypoints", flat.len()),
        ));
    }
    let waypoints: Vec<[f64; 2]> = flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let v = |n: &str| number_of(p, spec_named(LOS_PARAMS, n));
    let kappa = v("kappa")?;
    let law = if kappa > 0.0 { LosLaw::Integral { kappa } } else { LosLaw::Lookahead };
    let mut pid_params = p.clone();
    for k in ["waypoints", "lookahead", "acceptance_radius", "kappa"] {
        pid_params.remove(k);
    }
    let pid = heading_pid(&pid_params, vessel)?;
    LosAutopilot::new(waypoints, v("lookahead")?, v("acceptance_radius")?, law, pid)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(from_control)
}

pub(super) const ZIGZAG_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "rudder_deg",
        unit: "deg",
        default: Some(10.0),
        range: [0.1, 90.0],
        description: "rudder amplitude delta",
    },
    ParamSpec {
        name: "switch_deg",
        unit: "deg",
        default: Some(10.0),
        range: [0.1, 180.0],
        description: "heading change psi_sw at which the rudder reverses",
    },
];

pub(super) fn build_zigzag(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    check_keys_of(p, ZIGZAG_PARAMS, &[])?;
    let v = |n: &str| number_of(p, spec_named(ZIGZAG_PARAMS, n));
    let mut z = ZigZag::new(v("rudder_deg")? * DEG, v("switch_deg")? * DEG);
    z.channel = rudder_channel(info)?;
    Ok(Box::new(z))
}
