//! Controllers by name (vesselsim-control), with their parameter tables. A controller is built
//! for a model from its description: the typed roles (which input is the rudder, which the
//! shaft; the 6-DOF dynamics) come from [`VesselInfo`]. One file per family: [`heading`]
//! (autopilots, guidance, zig-zag), [`craft`] (DP, foil and SES), [`six_dof`] (`pid6`,
//! `joystick`), [`speed`], [`depth`], [`auv`] (`auv_autopilot`), [`turning`],
//! [`adaptive_lq`], [`rrs`], [`model_based`] (`fl`, `adaptive_fl`, `slotine_li`, `sadegh_horowitz`, `passive_adaptive`, `cascaded_adaptive`).

mod adaptive_lq;
mod auv;
mod craft;
mod depth;
mod heading;
mod model_based;
mod rrs;
mod six_dof;
mod speed;
mod turning;

use super::spec_named;
use crate::params::{check_keys, list, number, ParamError, ParamMap, ParamSpec, DEG};
use adaptive_lq::{build_adaptive_lq, ADAPTIVE_LQ_PARAMS};
use auv::{build_auv_autopilot, AUV_AUTOPILOT_PARAMS};
use craft::{build_dp, build_foil_height, build_ses_ride, DP_PARAMS, FOIL_HEIGHT_PARAMS, SES_RIDE_PARAMS};
use depth::{build_depth, DEPTH_PARAMS};
use heading::{
    build_heading_kf, build_heading_lq, build_heading_mras, build_heading_pid, build_heading_smc, build_los,
    build_zigzag, HEADING_KF_PARAMS, HEADING_LQ_PARAMS, HEADING_MRAS_PARAMS, HEADING_PID_PARAMS, HEADING_SMC_PARAMS,
    LOS_PARAMS, ZIGZAG_PARAMS,
};
use model_based::{
    build_adaptive_fl, build_cascaded_adaptive, build_fl, build_passive_adaptive, build_sadegh_horowitz,
    build_slotine_li, MODEL_BASED_PARAMS,
};
use rrs::{build_rrs, RRS_PARAMS};
use six_dof::{build_joystick, build_pid6, JOYSTICK_PARAMS, PID6_PARAMS};
use speed::{build_speed, SPEED_PARAMS};
use turning::{build_turning, TURNING_PARAMS};
use vesselsim_control::ConstantCommand;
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
    pub(super) fn nomoto_from(
        &self,
        p: &ParamMap,
        keys: [&str; 2],
        table: &'static [ParamSpec],
    ) -> Result<[f64; 2], ParamError> {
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
pub(super) fn rudder_channel(info: &VesselInfo) -> Result<usize, ParamError> {
    info.rudder.map(|a| a.command).ok_or_else(|| {
        ParamError::new("type", format!("'{}' has no rudder command (inputs {})", info.name, input_names(info)))
    })
}

/// The `rudder_limit_deg` key every rudder law takes (default: the model's limit).
pub(super) const RUDDER_LIMIT: ParamSpec = ParamSpec {
    name: "rudder_limit_deg",
    unit: "deg",
    default: None,
    range: [0.1, 90.0],
    description: "rudder command limit (default: the model's)",
};

/// The rudder command's input index and its limit δ_max (rad): `rudder_limit_deg` if given,
/// else the model's input limit.
pub(super) fn rudder_and_limit(p: &ParamMap, info: &VesselInfo) -> Result<(usize, f64), ParamError> {
    let channel = rudder_channel(info)?;
    let limit = match number(p, RUDDER_LIMIT.name, RUDDER_LIMIT.range)? {
        Some(d) => d * DEG,
        None => match info.inputs[channel].limits {
            Some([lo, hi]) => hi.min(-lo),
            None => return Err(ParamError::new(RUDDER_LIMIT.name, "required: the model's rudder has no limit")),
        },
    };
    Ok((channel, limit))
}

/// The Nomoto constants of a design (see [`VesselContext::nomoto_from`]), which must share a
/// sign (K/T > 0: a rudder starts a turn its way).
pub(super) fn steering_nomoto(
    vessel: &VesselContext,
    p: &ParamMap,
    table: &'static [ParamSpec],
) -> Result<[f64; 2], ParamError> {
    let [k, t] = vessel.nomoto_from(p, ["nomoto_k", "nomoto_t"], table)?;
    if k * t <= 0.0 || (k * t).is_nan() {
        return Err(ParamError::new("nomoto_k", format!("K = {k} and T = {t} must have one sign (K/T > 0)")));
    }
    Ok([k, t])
}

/// The state components that are the pose and velocity elements `elements` (0..5: η, 6..11:
/// ν): for each, the one state whose unit change moves exactly that element by one, found
/// through the model's own `eta` and `nu`. `who` and `what` name the controller and the
/// elements in the error.
pub(super) fn pose_states<const N: usize>(
    fleet: &dyn AnyFleet,
    x0: &[f64],
    elements: [usize; N],
    who: &str,
    what: &str,
) -> Result<[usize; N], ParamError> {
    let pose = |x: &[f64]| -> Result<[f64; 12], ParamError> {
        let (eta, nu) = fleet.pose_of(0, x).map_err(|e| ParamError::new("type", e.to_string()))?;
        Ok(std::array::from_fn(|k| if k < 6 { eta[k] } else { nu[k - 6] }))
    };
    let p0 = pose(x0)?;
    let mut found = [None; N];
    for j in 0..x0.len() {
        let mut x = x0.to_vec();
        x[j] += 1e-3;
        let p = pose(&x)?;
        for (slot, &k) in found.iter_mut().zip(elements.iter()) {
            let moved = (0..12).all(|e| if e == k { (p[e] - p0[e] - 1e-3).abs() < 1e-12 } else { p[e] == p0[e] });
            if moved && slot.is_none() {
                *slot = Some(j);
            }
        }
    }
    let mut out = [0; N];
    for (o, f) in out.iter_mut().zip(found) {
        *o = f.ok_or_else(|| ParamError::new("type", format!("{who} needs a model whose state holds its {what}")))?;
    }
    Ok(out)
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

pub(super) const BIG: f64 = 1e12;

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

pub(super) fn input_names(info: &VesselInfo) -> String {
    info.inputs.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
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
        name: "pid6",
        description: "6-DOF PID with kinematics and restoring compensation (Fossen 1994 eqs. 4.64-4.69): tau = J^T(eta)[Kp e + Ki int e] + Kd(nu_d - nu) + g(eta), pole placement on the craft's M, optional reference model, conditional-integration anti-windup, weighted generalised-inverse allocation to its actuators with clip, scale or redistribute at the limits",
        params: PID6_PARAMS,
        build: build_pid6,
    },
    ControllerEntry {
        name: "joystick",
        description: "joystick mode (Fossen 1994 4.3.1): an operator's body force [X Y Z K M N] from a schedule, optionally with g(eta) added, through the same allocation as pid6",
        params: JOYSTICK_PARAMS,
        build: build_joystick,
    },
    ControllerEntry {
        name: "fl",
        description: "6-DOF feedback linearisation (Fossen 1994 4.5.2): tau = M a_nu + C(nu)nu + D(nu)nu + g(eta) with a_nu = J^-1(a_eta - J' nu), a_eta = eta_d'' - Kd eta~' - Kp eta~ - Ki int eta~, on the craft's own M, D, D_q, g; reference model; pid6's allocation",
        params: MODEL_BASED_PARAMS,
        build: build_fl,
    },
    ControllerEntry {
        name: "adaptive_fl",
        description: "6-DOF adaptive feedback linearisation (Fossen 1994 4.5.3): the fl law with estimates of the diagonals of M, D, D_q and of W - B, W r_g - B r_b, updated from the measured acceleration through the error's Lyapunov matrix; M projected above m_min; sigma-modification",
        params: MODEL_BASED_PARAMS,
        build: build_adaptive_fl,
    },
    ControllerEntry {
        name: "slotine_li",
        description: "6-DOF Slotine-Li adaptive tracking (Fossen 1994 4.5.4): tau = Phi(nu_r', nu_r, nu, eta) theta^ - J^T Kd s, theta^' = -Gamma Phi^T J^-1 s, no acceleration measurement; sigma-modification",
        params: MODEL_BASED_PARAMS,
        build: build_slotine_li,
    },
    ControllerEntry {
        name: "sadegh_horowitz",
        description: "6-DOF Sadegh-Horowitz desired-compensation adaptation (Fossen 1994 4.5.5): the regressor on the desired trajectory, tau = Phi_d theta^ - J^T(Kp eta~ + Kd s + ka |eta~|^2 s); sigma-modification",
        params: MODEL_BASED_PARAMS,
        build: build_sadegh_horowitz,
    },
    ControllerEntry {
        name: "passive_adaptive",
        description: "6-DOF passive adaptive control with integral action (Fossen 1994 4.5.7, Berghuis 1993): the passive error system of Slotine-Li on the sliding variable s = eta~' + 2 lambda eta~ + lambda^2 int eta~, so a constant unmodelled load leaves no pose offset; sigma-modification",
        params: MODEL_BASED_PARAMS,
        build: build_passive_adaptive,
    },
    ControllerEntry {
        name: "cascaded_adaptive",
        description: "6-DOF cascaded adaptive control with actuator dynamics (Fossen 1994 4.5.6): Slotine-Li's tau_d, then a backstepping actuator loop u = u_a + T^ u_d' - Kz z - B^T s_nu with adaptive lags T^, for a model with first-order actuators (rigid_body_actuated)",
        params: MODEL_BASED_PARAMS,
        build: build_cascaded_adaptive,
    },
    ControllerEntry {
        name: "depth",
        description: "depth of a submerged craft through its stern plane (Fossen 1994 4.4.3, Example 4.8): SIMS sliding mode (Healey-Lienard) designed on the craft's own pitch/depth linearisation [q, theta, z], with a consistent third-order depth reference",
        params: DEPTH_PARAMS,
        build: build_depth,
    },
    ControllerEntry {
        name: "auv_autopilot",
        description: "heading, depth and speed of a torpedo AUV at once: heading_pid on the rudder, depth on the stern plane, speed on the shaft, each designed on the craft",
        params: AUV_AUTOPILOT_PARAMS,
        build: build_auv_autopilot,
    },
    ControllerEntry {
        name: "speed",
        description: "surge-speed control on the shaft command (control.md 7.1-7.2): \"pi\" with propeller feed-forward or \"smc\" sliding mode, on the surge model identified from the craft at the desired speed",
        params: SPEED_PARAMS,
        build: build_speed,
    },
    ControllerEntry {
        name: "adaptive_lq",
        description: "adaptive LQ heading autopilot (Fossen 1994 6.3.4): the LQ gains of the Nomoto model recomputed every step from a recursive least-squares fit of r[k+1] = a r[k] + b delta[k] + c (forgetting factor, covariance kept from winding up), with integral action in course keeping",
        params: ADAPTIVE_LQ_PARAMS,
        build: build_adaptive_lq,
    },
    ControllerEntry {
        name: "rrs",
        description: "rudder-roll stabilisation (Fossen 1994 6.7, control.md 11): the LQ tracker on the sway-roll-yaw block [v p r phi psi] of the craft's own linearisation, optionally with low-pass filtered yaw and high-pass filtered roll feedback (refused where the filters destabilise the loop); roll_damping = 0 for course changing",
        params: RRS_PARAMS,
        build: build_rrs,
    },
    ControllerEntry {
        name: "turning",
        description: "turning controllers (Fossen 1994 6.4): a yaw-rate reference (a steady turn, or a rate-limited turn to a heading) followed by \"lq\" LQ + feed-forward, \"pid\" PID + feed-forward, \"fl\" feedback linearisation of T r' + n3 r^3 + n1 r = K delta, or \"adaptive_fl\" with Slotine-Li estimates of [T/K, n1/K, n3/K, n0/K] and optional sigma-modification",
        params: TURNING_PARAMS,
        build: build_turning,
    },
    ControllerEntry {
        name: "los",
        description: "waypoint following: lookahead or integral LOS guidance with circle-of-acceptance switching, and the heading_pid as a course autopilot (its gain keys apply)",
        params: LOS_PARAMS,
        build: build_los,
    },
];

/// The controller `kind` for a model described by `info`, with parameters `params`.
pub fn controller(kind: &str, params: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let entry = CONTROLLERS.iter().find(|d| d.name == kind).ok_or_else(|| {
        let names: Vec<_> = CONTROLLERS.iter().map(|d| d.name).collect();
        ParamError::new("type", format!("unknown controller '{kind}'; allowed: {}", names.join(", ")))
    })?;
    (entry.build)(params, vessel)
}
