//! Controllers by name (vesselsim-control), with their parameter tables. A controller is built
//! for a model from its description: the typed roles (which input is the rudder) come from
//! [`VesselInfo`].

use super::{from_control, spec, spec_named};
use crate::params::{check_keys, check_keys_of, list, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use vesselsim_control::{ConstantCommand, HeadingPid, HeadingPidGains, LosAutopilot, LosLaw, ZigZag};
use vesselsim_core::controller::Controller;
use vesselsim_core::fleet::AnyFleet;
use vesselsim_core::vessel::VesselInfo;

/// What a controller is built for: the model's description and, on demand, its first-order
/// Nomoto constants K, T — the model's own (a Nomoto-type model), or from its linearisation
/// about straight running (K = b0/a0, T = T1 + T2 − T3 with T1 + T2 = −tr A/det A, control.md
/// §12.10) — from which the autopilots take their default gains.
pub struct VesselContext<'a> {
    /// The model's description.
    pub info: VesselInfo,
    fleet: Option<&'a dyn AnyFleet>,
    nomoto: std::cell::OnceCell<Option<[f64; 2]>>,
}

impl<'a> VesselContext<'a> {
    /// The context of vessel 0 of `fleet`.
    pub fn of(fleet: &'a dyn AnyFleet) -> Self {
        VesselContext { info: fleet.info(), fleet: Some(fleet), nomoto: Default::default() }
    }

    /// The fleet the context describes (vessel 0), if it has one.
    pub fn fleet(&self) -> Option<&'a dyn AnyFleet> {
        self.fleet
    }

    /// A context from a description alone (no linearisation: Nomoto constants only if the model
    /// states them).
    pub fn from_info(info: VesselInfo) -> VesselContext<'static> {
        VesselContext { info, fleet: None, nomoto: Default::default() }
    }

    /// First-order Nomoto [K (1/s), T (s)] of the vessel, if it has a rudder and they exist.
    pub fn nomoto(&self) -> Option<[f64; 2]> {
        *self.nomoto.get_or_init(|| {
            self.info.nomoto.or_else(|| {
                let s = vesselsim_control::linearise::sway_yaw(self.fleet?, None).ok()?;
                let (tr, det) = (s.a[0][0] + s.a[1][1], s.a[0][0] * s.a[1][1] - s.a[0][1] * s.a[1][0]);
                let t = -tr / det - s.t3;
                (s.k.is_finite() && t.is_finite()).then_some([s.k, t])
            })
        })
    }

    /// The Nomoto constants under `keys` (both or neither), else the vessel's.
    fn nomoto_from(&self, p: &ParamMap, keys: [&str; 2], table: &'static [ParamSpec]) -> Result<[f64; 2], ParamError> {
        let get = |k: &str| number(p, k, spec_named(table, k).range);
        match (get(keys[0])?, get(keys[1])?) {
            (Some(k), Some(t)) => Ok([k, t]),
            (None, None) => self.nomoto().ok_or_else(|| {
                ParamError::new(
                    keys[0],
                    format!("required: '{}' has no Nomoto constants; give {} and {}", self.info.name, keys[0], keys[1]),
                )
            }),
            (Some(_), None) => Err(ParamError::new(keys[1], format!("give it with {}, or neither", keys[0]))),
            (None, Some(_)) => Err(ParamError::new(keys[0], format!("give it with {}, or neither", keys[1]))),
        }
    }
}

/// The rudder command of a model, from its typed role.
fn rudder_channel(info: &VesselInfo) -> Result<usize, ParamError> {
    info.rudder.map(|a| a.command).ok_or_else(|| {
        ParamError::new("type", format!("'{}' has no rudder command (inputs {})", info.name, input_names(info)))
    })
}

/// Builds a controller from its parameters for a model.
type ControllerBuilder = fn(&ParamMap, &VesselContext) -> Result<Box<dyn Controller>, ParamError>;

/// A controller kind.
pub struct ControllerEntry {
    /// Registry name (`type` in scenarios).
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Parameters (for `constant`, also every input name, and `<input>_deg` for angles).
    pub params: &'static [ParamSpec],
    build: ControllerBuilder,
}

const BIG: f64 = 1e12;

const CONSTANT_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "u",
    unit: "model units",
    default: None,
    range: [-BIG, BIG],
    description:
        "all commands as a list in the model's input order; or give each input by name (e.g. delta_c, or delta_c_deg); inputs not given hold their nominal commands",
}];

fn build_constant(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    let mut allowed: Vec<String> = vec!["u".into()];
    for s in &info.inputs {
        allowed.push(s.name.to_string());
        if s.unit == "rad" {
            allowed.push(format!("{}_deg", s.name));
        }
    }
    let allowed_ref: Vec<&str> = allowed.iter().map(|s| s.as_str()).collect();
    check_keys(p, &allowed_ref)?;
    let nu = info.inputs.len();
    // commands not given hold the model's nominal actuators (a tanker's shaft stays at 80 rpm)
    let mut u = info.nominal_input.clone();
    if let Some(v) = list(p, "u")? {
        if v.len() != nu {
            return Err(ParamError::new(
                "u",
                format!("expected {nu} commands ({}), found {}", input_names(info), v.len()),
            ));
        }
        u = v;
    }
    for (k, s) in info.inputs.iter().enumerate() {
        if let Some(v) = number(p, s.name, [-BIG, BIG])? {
            u[k] = v;
        }
        let deg_key = format!("{}_deg", s.name);
        if let Some(v) = number(p, &deg_key, [-BIG, BIG])? {
            u[k] = v * DEG;
        }
    }
    // commands beyond an actuator limit are saturated inside the model, as in MSS
    Ok(Box::new(ConstantCommand { u }))
}

fn input_names(info: &VesselInfo) -> String {
    info.inputs.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

const HEADING_PID_PARAMS: &[ParamSpec] = &[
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
];

fn build_heading_pid(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, HEADING_PID_PARAMS, &[])?;
    Ok(Box::new(heading_pid(p, vessel)?))
}

/// The heading PID of `p` (keys already checked by the caller).
fn heading_pid(p: &ParamMap, vessel: &VesselContext) -> Result<HeadingPid, ParamError> {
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
    Ok(c)
}

const HEADING_KF_PARAMS: &[ParamSpec] = &[
    spec!("wave_omega0", "rad/s", 0.8, 0.01, 10.0, "Kalman wave filter: wave (encounter) peak frequency"),
    spec!("wave_lambda", "-", 0.1, 0.01, 2.0, "Kalman wave filter: relative damping of the wave model"),
    spec!("wave_gain", "-", 0.02, 1e-9, 100.0, "Kalman wave filter: K_w of the wave model"),
    spec!("sigma_deg", "deg", 0.5, 1e-6, 90.0, "Kalman wave filter: heading measurement noise std"),
    spec!("q_wave", "-", 1.0, 0.0, 1e9, "Kalman wave filter: wave process-noise intensity"),
    spec!("q_r", "rad^2/s^3", 1e-8, 0.0, 1e9, "Kalman wave filter: yaw-rate process-noise intensity"),
    spec!("q_bias", "rad^2/s", 1e-10, 0.0, 1e9, "Kalman wave filter: rudder-bias process-noise intensity"),
];

fn build_heading_kf(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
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
    vesselsim_control::observers::FilteredHeadingAutopilot::new(heading_pid(&pid, vessel)?, design)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(from_control)
}

const HEADING_SMC_PARAMS: &[ParamSpec] = &[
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

fn build_heading_smc(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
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

const HEADING_MRAS_PARAMS: &[ParamSpec] = &[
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

fn build_heading_mras(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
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

const HEADING_LQ_PARAMS: &[ParamSpec] = &[
    spec!("lambda", "-", 10.0, 1e-6, 1e6, "rudder weight lambda in J = int(psi_err^2 + q22 r^2 + lambda delta^2)"),
    spec!("q22", "s^2", 0.0, 0.0, 1e6, "yaw-rate weight q22"),
];

fn build_heading_lq(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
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

const LOS_PARAMS: &[ParamSpec] = &[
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

const DP_PARAMS: &[ParamSpec] = &[
    spec!("x", "m", 0.0, -1e9, 1e9, "set-point north"),
    spec!("y", "m", 0.0, -1e9, 1e9, "set-point east"),
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point heading"),
    ParamSpec {
        name: "omega",
        unit: "rad/s",
        default: None,
        range: [1e-4, 10.0],
        description: "closed-loop natural frequencies [surge, sway, yaw] (default [0.3, 0.3, 0.1])",
    },
    spec!("zeta", "-", 1.0, 0.05, 10.0, "relative damping (all DOFs)"),
    spec!("t_n", "s", 1.0, 0.01, 100.0, "thruster shaft time constant"),
    ParamSpec {
        name: "b",
        unit: "N/rpm^2",
        default: None,
        range: [-1e12, 1e12],
        description: "thrust matrix B (3 x r, row-major), tau = B |n|n (default: the supply vessel's 4 thrusters)",
    },
    ParamSpec {
        name: "n_max",
        unit: "rpm",
        default: None,
        range: [1e-6, 1e6],
        description: "shaft limits, one per thruster (default [250, 250, 160, 160])",
    },
    ParamSpec {
        name: "mass_diag",
        unit: "kg, kg, kg m^2",
        default: None,
        range: [1e-9, 1e15],
        description: "diag(M) for the gains (default: the supply vessel's)",
    },
    ParamSpec {
        name: "damping_diag",
        unit: "N s/m, N s/m, N m s",
        default: None,
        range: [0.0, 1e15],
        description: "diag(D) for the gains (default: the supply vessel's)",
    },
];

fn build_dp(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    use vesselsim_control::dp::{DpController, DpGains};
    use vesselsim_core::nalgebra::{DMatrix, DVector, Vector3};
    check_keys_of(p, DP_PARAMS, &[])?;
    let names: Vec<&str> = info.inputs.iter().map(|s| s.name).collect();
    if names != ["tau_x", "tau_y", "tau_n"] {
        return Err(ParamError::new(
            "type",
            format!("dp needs a model whose inputs are tau_x, tau_y, tau_n; '{}' has {}", info.name, names.join(", ")),
        ));
    }
    let vec3 = |key: &str, default: Option<[f64; 3]>| -> Result<Vector3<f64>, ParamError> {
        match list(p, key)? {
            Some(v) if v.len() == 3 => {
                let spec = spec_named(DP_PARAMS, key);
                if let Some(bad) = v.iter().find(|x| !(x.is_finite() && **x >= spec.range[0] && **x <= spec.range[1])) {
                    return Err(ParamError::new(
                        key,
                        format!("value {bad} out of range [{}, {}]", spec.range[0], spec.range[1]),
                    ));
                }
                Ok(Vector3::new(v[0], v[1], v[2]))
            }
            Some(v) => Err(ParamError::new(key, format!("{} numbers: give 3 (surge, sway, yaw)", v.len()))),
            None => default
                .map(Vector3::from)
                .ok_or_else(|| ParamError::new(key, format!("required for the model '{}'", info.name))),
        }
    };
    let supply = vesselsim_core::vessels::Supply::new();
    let is_supply = info.name == "supply";
    let m_default = is_supply.then(|| supply.mass_matrix().diagonal().into());
    let d_default = is_supply.then(|| supply.damping_matrix().diagonal().into());
    let omega = vec3("omega", Some([0.3, 0.3, 0.1]))?;
    let zeta = number_of(p, spec_named(DP_PARAMS, "zeta"))?;
    let gains = DpGains::pole_placement(
        vec3("mass_diag", m_default)?,
        vec3("damping_diag", d_default)?,
        omega,
        Vector3::repeat(zeta),
    );
    let (b, n_max) = match (list(p, "b")?, list(p, "n_max")?) {
        (None, None) => {
            let t = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 30.0, 22.0, -38.1, 38.1];
            let k = [2.4, 2.4, 17.6, 17.6];
            (DMatrix::from_fn(3, 4, |i, j| t[4 * i + j] * k[j]), DVector::from_vec(vec![250.0, 250.0, 160.0, 160.0]))
        }
        (Some(b), Some(n)) => {
            if b.len() != 3 * n.len() || n.is_empty() {
                return Err(ParamError::new(
                    "b",
                    format!("{} numbers for {} thrusters: give 3 x r row-major", b.len(), n.len()),
                ));
            }
            (DMatrix::from_row_slice(3, n.len(), &b), DVector::from_vec(n))
        }
        _ => return Err(ParamError::new("b", "give both b and n_max, or neither (the supply vessel's thrusters)")),
    };
    let v = |n: &str| number_of(p, spec_named(DP_PARAMS, n));
    let eta_ref = Vector3::new(v("x")?, v("y")?, v("heading_deg")? * DEG);
    let t_n = number_of(p, spec_named(DP_PARAMS, "t_n"))?;
    DpController::new(gains, b, n_max, t_n, omega.map(|w| 5.0 / w), eta_ref)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(from_control)
}

fn build_los(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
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

const ZIGZAG_PARAMS: &[ParamSpec] = &[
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

fn build_zigzag(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    check_keys_of(p, ZIGZAG_PARAMS, &[])?;
    let v = |n: &str| number_of(p, spec_named(ZIGZAG_PARAMS, n));
    let mut z = ZigZag::new(v("rudder_deg")? * DEG, v("switch_deg")? * DEG);
    z.channel = rudder_channel(info)?;
    Ok(Box::new(z))
}

/// Every controller kind.
pub static CONTROLLERS: &[ControllerEntry] = &[
    ControllerEntry { name: "constant", description: "constant actuator commands", params: CONSTANT_PARAMS, build: build_constant },
    ControllerEntry {
        name: "heading_pid",
        description: "PID heading autopilot: smallest-signed-angle error, derivative on yaw rate, back-calculation anti-windup at the rudder limit",
        params: HEADING_PID_PARAMS,
        build: build_heading_pid,
    },
    ControllerEntry { name: "zigzag", description: "zig-zag manoeuvre delta/psi_sw (Kempf)", params: ZIGZAG_PARAMS, build: build_zigzag },
    ControllerEntry {
        name: "heading_kf",
        description: "heading_pid acting on the low-frequency heading and yaw rate of a Kalman wave filter (Fossen 1994 §6.1.4): the rudder does not chase first-order wave motion",
        params: HEADING_KF_PARAMS,
        build: build_heading_kf,
    },
    ControllerEntry {
        name: "heading_smc",
        description: "integral sliding-mode heading autopilot (MSS integralSMCheading, Fossen 2021 eq. 16.479) with a third-order reference model (default estimates: the Mariner's)",
        params: HEADING_SMC_PARAMS,
        build: build_heading_smc,
    },
    ControllerEntry {
        name: "heading_mras",
        description: "model-reference adaptive heading autopilot (Van Amerongen 1982): PD gains adapted by Lyapunov laws to follow a second-order reference model",
        params: HEADING_MRAS_PARAMS,
        build: build_heading_mras,
    },
    ControllerEntry {
        name: "heading_lq",
        description: "LQ heading autopilot on the Nomoto model (Fossen 1994 §6.3.3): delta = -Kp e - Kd r from the CARE's closed form for lambda, q22 (default: the Mariner's K, T)",
        params: HEADING_LQ_PARAMS,
        build: build_heading_lq,
    },
    ControllerEntry {
        name: "dp",
        description: "dynamic positioning of a tau_x/tau_y/tau_n model: MIMO PID (R^T form, pole placement, set-point filter 5/omega), generalised-inverse allocation to thrusters with first-order saturated shafts (default: the supply vessel's 4)",
        params: DP_PARAMS,
        build: build_dp,
    },
    ControllerEntry {
        name: "foil_height",
        description: "flying height and level attitude of a foil-borne craft (book 7.2): LQ with integral action on heave, roll and pitch, designed on the craft's linearisation at its nominal flight (Bryson weights), through all its inputs (the foils' servos)",
        params: FOIL_HEIGHT_PARAMS,
        build: build_foil_height,
    },
    ControllerEntry {
        name: "ses_ride",
        description: "ride control of a surface effect ship through its vent valve (book 7.1): method \"passive\" (collocated cushion-pressure feedback dA_v = gain mu_u, as Sorensen used) or \"lq\" (state feedback weighing the heave acceleration against the vent), within the vent's travel",
        params: SES_RIDE_PARAMS,
        build: build_ses_ride,
    },
    ControllerEntry {
        name: "los",
        description: "waypoint following: lookahead or integral LOS guidance with circle-of-acceptance switching, and the heading_pid as a course autopilot (its gain keys apply)",
        params: LOS_PARAMS,
        build: build_los,
    },
];

const FOIL_HEIGHT_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "height",
        unit: "m",
        default: None,
        range: [-10.0, 10.0],
        description: "flying height of the CG above the mean free surface (default: the vessel's nominal height, -z)",
    },
    ParamSpec {
        name: "roll_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-30.0, 30.0],
        description: "roll angle held",
    },
    ParamSpec {
        name: "pitch_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-30.0, 30.0],
        description: "pitch angle held",
    },
    ParamSpec {
        name: "height_tolerance",
        unit: "m",
        default: Some(0.01),
        range: [1e-6, 10.0],
        description: "Bryson weight of the height error: Q = 1/tolerance^2",
    },
    ParamSpec {
        name: "angle_tolerance_deg",
        unit: "deg",
        default: Some(1.0),
        range: [1e-6, 90.0],
        description: "Bryson weight of the roll and pitch errors",
    },
    ParamSpec {
        name: "servo_tolerance_deg",
        unit: "deg",
        default: Some(5.0),
        range: [1e-6, 90.0],
        description: "Bryson weight of each input's excursion: R = 1/tolerance^2",
    },
    ParamSpec {
        name: "integral_time",
        unit: "s",
        default: Some(1.0),
        range: [1e-3, 1e4],
        description: "integral action: each error's integral weighted as the error over this time",
    },
];

/// The state components that are the pose's heave, roll and pitch (η[2], η[3], η[4]): the one
/// state whose unit change moves exactly that pose element by one, found through the model's
/// own `eta`.
fn pose_states(fleet: &dyn AnyFleet, x0: &[f64]) -> Result<[usize; 3], ParamError> {
    let (eta0, _) = fleet.pose_of(0, x0).map_err(|e| ParamError::new("type", e.to_string()))?;
    let mut found = [None; 3];
    for j in 0..x0.len() {
        let mut x = x0.to_vec();
        x[j] += 1e-3;
        let (eta, _) = fleet.pose_of(0, &x).map_err(|e| ParamError::new("type", e.to_string()))?;
        for (slot, k) in found.iter_mut().zip([2, 3, 4]) {
            let moved =
                (0..6).all(|e| if e == k { (eta[e] - eta0[e] - 1e-3).abs() < 1e-12 } else { eta[e] == eta0[e] });
            if moved && slot.is_none() {
                *slot = Some(j);
            }
        }
    }
    match found {
        [Some(z), Some(phi), Some(theta)] => Ok([z, phi, theta]),
        _ => Err(ParamError::new("type", "foil_height needs a model whose state holds its heave z, roll and pitch")),
    }
}

fn build_foil_height(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::lqi::{Lqi, LqiWeights};
    check_keys_of(p, FOIL_HEIGHT_PARAMS, &[])?;
    let spec = |n: &str| spec_named(FOIL_HEIGHT_PARAMS, n);
    let fleet = vessel
        .fleet()
        .ok_or_else(|| ParamError::new("type", "foil_height linearises its vessel: build it for a fleet"))?;
    let info = &vessel.info;
    let (x0, u0) = (info.nominal_state.clone(), info.nominal_input.clone());
    let states = pose_states(fleet, &x0)?;
    let height = match number(p, "height", spec("height").range)? {
        Some(h) => h,
        None => -x0[states[0]],
    };
    let refs = [-height, number_of(p, spec("roll_deg"))? * DEG, number_of(p, spec("pitch_deg"))? * DEG];
    let angle = number_of(p, spec("angle_tolerance_deg"))? * DEG;
    let weights = LqiWeights {
        output_tolerance: vec![number_of(p, spec("height_tolerance"))?, angle, angle],
        integral_time: number_of(p, spec("integral_time"))?,
        input_tolerance: number_of(p, spec("servo_tolerance_deg"))? * DEG,
    };
    let (a, b) = vesselsim_control::linearise::jacobians(fleet, &x0, &u0).map_err(from_control)?;
    let c = Lqi::design("foil_height", (&a, &b), (&x0, &u0), &states, &refs, &weights).map_err(|e| {
        ParamError::new("type", format!("foil_height: no stabilising LQ design for '{}': {e}", info.name))
    })?;
    Ok(Box::new(c.labelled(&["z", "phi", "theta"])))
}

const SES_RIDE_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "gain",
        unit: "m^2",
        default: Some(3.0),
        range: [0.0, 1e3],
        description: "passive: vent area change per unit of cushion pressure perturbation mu_u (dA_v = gain mu_u)",
    },
    ParamSpec {
        name: "acceleration_tolerance",
        unit: "m/s^2",
        default: Some(0.3),
        range: [1e-6, 100.0],
        description: "lq: Bryson weight of the heave acceleration",
    },
    ParamSpec {
        name: "vent_tolerance",
        unit: "m^2",
        default: Some(0.2),
        range: [1e-6, 100.0],
        description: "lq: Bryson weight of the vent area change",
    },
    ParamSpec {
        name: "vent_area",
        unit: "m^2",
        default: Some(1.0),
        range: [0.0, 1e3],
        description: "mean vent opening A_v0: the vent closes at dA_v = -vent_area",
    },
    ParamSpec {
        name: "vent_area_max",
        unit: "m^2",
        default: Some(2.0),
        range: [0.0, 1e3],
        description: "largest vent opening: dA_v <= vent_area_max - vent_area",
    },
];

fn build_ses_ride(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::ride_control::RideControl;
    check_keys_of(p, SES_RIDE_PARAMS, &["method"])?;
    let spec = |n: &str| spec_named(SES_RIDE_PARAMS, n);
    let info = &vessel.info;
    let cushion = info.cushion.ok_or_else(|| {
        ParamError::new(
            "type",
            format!("ses_ride needs a model with an air cushion and a vent; '{}' has none", info.name),
        )
    })?;
    let (mean, max) = (number_of(p, spec("vent_area"))?, number_of(p, spec("vent_area_max"))?);
    if max < mean {
        return Err(ParamError::new(
            "vent_area_max",
            format!("value {max}: below the mean opening vent_area = {mean}"),
        ));
    }
    let limits = [-mean, max - mean];
    let nx = info.states.len();
    let method = match p.get("method") {
        None => "passive",
        Some(crate::params::ParamValue::Text(t)) => t.as_str(),
        Some(other) => {
            return Err(ParamError::new("method", format!("expected a string, found a {}", other.type_name())))
        }
    };
    let c = match method {
        "passive" => {
            for k in ["acceleration_tolerance", "vent_tolerance"] {
                if p.contains_key(k) {
                    return Err(ParamError::new(k, "only with method = \"lq\""));
                }
            }
            RideControl::passive(number_of(p, spec("gain"))?, nx, cushion.vent, cushion.pressure, cushion.p_0, limits)
        }
        "lq" => {
            if p.contains_key("gain") {
                return Err(ParamError::new("gain", "only with method = \"passive\" (lq computes its gains)"));
            }
            let fleet = vessel
                .fleet()
                .ok_or_else(|| ParamError::new("type", "ses_ride lq linearises its vessel: build it for a fleet"))?;
            let (a, b) = vesselsim_control::linearise::jacobians(fleet, &info.nominal_state, &info.nominal_input)
                .map_err(from_control)?;
            // the heave acceleration the state produces: the row of the heave rate's derivative
            let heave = (0..nx)
                .find(|&j| {
                    let mut x = info.nominal_state.clone();
                    x[j] += 1.0;
                    matches!(fleet.pose_of(0, &x), Ok((_, nu)) if nu[2] != 0.0)
                })
                .ok_or_else(|| {
                    ParamError::new("type", "ses_ride lq needs a model whose state holds its heave velocity")
                })?;
            let row: Vec<f64> = (0..nx).map(|j| a[(heave, j)]).collect();
            let (a_rows, b_rows): (Vec<f64>, Vec<f64>) = (
                (0..nx * nx).map(|k| a[(k / nx, k % nx)]).collect(),
                (0..nx * b.ncols()).map(|k| b[(k / b.ncols(), k % b.ncols())]).collect(),
            );
            let tol = (number_of(p, spec("acceleration_tolerance"))?, number_of(p, spec("vent_tolerance"))?);
            RideControl::lq(&a_rows, &b_rows, nx, cushion.vent, cushion.pressure, cushion.p_0, &row, tol, limits)
        }
        other => return Err(ParamError::new("method", format!("\"{other}\": allowed \"passive\", \"lq\""))),
    }
    .map_err(from_control)?;
    Ok(Box::new(c))
}

/// The controller `kind` for a model described by `info`, with parameters `params`.
pub fn controller(kind: &str, params: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let entry = CONTROLLERS.iter().find(|d| d.name == kind).ok_or_else(|| {
        let names: Vec<_> = CONTROLLERS.iter().map(|d| d.name).collect();
        ParamError::new("type", format!("unknown controller '{kind}'; allowed: {}", names.join(", ")))
    })?;
    (entry.build)(params, vessel)
}
