//! Manoeuvring trials (control.md §12; IMO MSC.137(76)): run a turning circle or a zig-zag on
//! one vessel of a registry model and analyse it, or run the IMO set and judge it.
//!
//! Rules (§12): the run starts from the model's nominal straight-running state (overridable),
//! the rudder is executed at t = 0, the model's own rudder limits and rates act, zig-zag
//! reversals happen at the first sample where the switching condition holds. The rudder command
//! is the model's input `delta_c` (or `delta_r`, positive to starboard); the other commands hold
//! the nominal state's actuator (a shaft command `n_c_rpm` holds the state `n_rpm`) unless given.

use crate::error::{Error, Result};
use crate::params::{ParamError, ParamMap};
use crate::registry;
use vesselsim_control::manoeuvres::{self, ImoTrials, TrialSample, TurningCircle, ZigZagMetrics};
use vesselsim_control::{ConstantCommand, RudderSchedule, ZigZag};
use vesselsim_core::controller::Controller;
use vesselsim_core::fleet::{StepConfig, VesselStatus};
use vesselsim_core::vessel::VesselInfo;

/// What the rudder does.
#[derive(Clone, Debug, PartialEq)]
pub enum Manoeuvre {
    /// Rudder `rudder` (rad, positive to starboard) held from t = 0 (§12.1).
    Turn {
        /// Rudder angle (rad).
        rudder: f64,
    },
    /// δ/ψ_sw zig-zag, first to starboard for positive `rudder` (§12.2).
    ZigZag {
        /// Rudder amplitude δ (rad).
        rudder: f64,
        /// Switching heading ψ_sw (rad) relative to the initial heading.
        switch: f64,
    },
    /// Stopping test (§12.7): rudder midships, the shaft command (input `n_c_*`) set to `shaft`
    /// at t = 0 — full astern (the input's lower limit) when `None`, 0 for an inertia stop.
    Stop {
        /// Shaft command (the input's unit, e.g. rpm).
        shaft: Option<f64>,
    },
    /// A rudder schedule: (start time s, rudder rad) entries, the first at t = 0 (pull-out tests
    /// and direct spirals, §12.4, §12.6).
    Schedule(Vec<(f64, f64)>),
}

/// One trial of one vessel.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSpec {
    /// Registry model name.
    pub vessel: String,
    /// Model parameters.
    pub params: ParamMap,
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// Simulated time (s).
    pub duration: f64,
    /// Step and integrator (the §12 tables use RK4 at 0.1 s).
    pub config: StepConfig,
    /// Initial-state overrides by state name (model units).
    pub initial: Vec<(String, f64)>,
    /// Commands other than the rudder, by input name (model units).
    pub inputs: Vec<(String, f64)>,
}

impl TrialSpec {
    /// A trial of `vessel` with default parameters, RK4 at 0.1 s.
    pub fn new(vessel: &str, manoeuvre: Manoeuvre, duration: f64) -> Self {
        TrialSpec {
            vessel: vessel.to_string(),
            params: ParamMap::new(),
            manoeuvre,
            duration,
            config: StepConfig { dt: 0.1, method: vesselsim_core::integrator::Method::Rk4 },
            initial: Vec::new(),
            inputs: Vec::new(),
        }
    }
}

/// A trial's samples (one per step, from t = 0) and the model it ran.
#[derive(Clone, Debug)]
pub struct TrialRun {
    /// The model's description.
    pub info: VesselInfo,
    /// Every step's sample. If the vessel left its model's domain, the last sample is the
    /// rejected state of the failing step (see `diverged`).
    pub samples: Vec<TrialSample>,
    /// (time, reason) if the vessel left its model's domain before the end.
    pub diverged: Option<(f64, String)>,
}

impl TrialRun {
    /// An error if the run diverged.
    fn complete(self) -> Result<Self> {
        match &self.diverged {
            Some((t, reason)) => Err(param("vessel", format!("diverged at t = {t} s: {reason}"))),
            None => Ok(self),
        }
    }
}

/// Ship lengths L (m) of the library's ships, from their specs: for the IMO criteria and Norrbin's P.
pub fn ship_length(vessel: &str) -> Option<f64> {
    match vessel {
        "mariner" | "nomoto1" | "nomoto2" | "norrbin" | "bech" => Some(160.93),
        "tanker" => Some(304.8),
        "container" | "container_linear" => Some(175.0),
        "frigate" => Some(100.0),
        "zeefakkel" => Some(45.0),
        _ => None,
    }
}

fn param(key: &str, message: impl Into<String>) -> Error {
    Error::Param(ParamError::new(key, message))
}

/// The rudder-command input of a model: `delta_c`, else `delta_r`.
pub fn rudder_channel(info: &VesselInfo) -> Result<usize> {
    ["delta_c", "delta_r"].iter().find_map(|n| info.inputs.iter().position(|s| s.name == *n)).ok_or_else(|| {
        let names: Vec<&str> = info.inputs.iter().map(|s| s.name).collect();
        param(
            "vessel",
            format!("'{}' has no rudder command (delta_c or delta_r) among its inputs {}", info.name, names.join(", ")),
        )
    })
}

/// Commands that hold the actuators of state `x`: a command `<s>_c<unit>` (e.g. `n_c_rpm`) takes
/// the value of the state `<s><unit>` (`n_rpm`); the rudder `channel` and commands without such a
/// state are 0.
pub fn held_commands(info: &VesselInfo, x: &[f64], channel: usize) -> Vec<f64> {
    let mut u = vec![0.0; info.inputs.len()];
    for (j, s) in info.inputs.iter().enumerate() {
        if let Some((stem, unit)) = s.name.split_once("_c") {
            let state_name = format!("{stem}{unit}");
            if let (true, Some(k)) = (j != channel, info.states.iter().position(|st| st.name == state_name)) {
                u[j] = x[k];
            }
        }
    }
    u
}

/// Run the manoeuvre of `spec` and collect one sample per step.
pub fn run_manoeuvre(spec: &TrialSpec) -> Result<TrialRun> {
    if !(spec.duration > 0.0 && spec.duration.is_finite()) {
        return Err(param("duration", format!("value {}: must be > 0", spec.duration)));
    }
    let factory = registry::model(&spec.vessel, &spec.params)?;
    let info = factory.info();
    let channel = rudder_channel(&info)?;
    let mut fleet = factory.fleet(1, spec.config, 0)?;
    let nx = fleet.nx();
    let mut x = vec![0.0; nx];
    fleet.states_into(&mut x)?;
    for (name, v) in &spec.initial {
        let k = info.states.iter().position(|s| s.name == name).ok_or_else(|| {
            param(&format!("initial.{name}"), format!("no such state; states: {}", names(&info.states)))
        })?;
        x[k] = *v;
    }
    fleet.set_states(&x)?;
    // other commands: hold the nominal actuator state, then the user's values
    let mut u = held_commands(&info, &x, channel);
    for (name, v) in &spec.inputs {
        let j = info.inputs.iter().position(|s| s.name == name).ok_or_else(|| {
            param(&format!("inputs.{name}"), format!("no such input; inputs: {}", names(&info.inputs)))
        })?;
        if j == channel {
            return Err(param(&format!("inputs.{name}"), "the rudder is set by the manoeuvre"));
        }
        u[j] = *v;
    }
    fleet.set_inputs(&u)?;
    let controller: Box<dyn Controller> = match spec.manoeuvre.clone() {
        Manoeuvre::Schedule(entries) => {
            if entries.first().map(|e| e.0) != Some(0.0) {
                return Err(param("schedule", "the first entry must start at t = 0"));
            }
            Box::new(RudderSchedule::new(entries, channel).map_err(|e| param("schedule", e))?)
        }
        Manoeuvre::Turn { rudder } => {
            let mut c = u.clone();
            c[channel] = rudder;
            Box::new(ConstantCommand { u: c })
        }
        Manoeuvre::ZigZag { rudder, switch } => {
            if switch.is_nan() || switch <= 0.0 {
                return Err(param("switch_deg", format!("value {}: must be > 0", switch.to_degrees())));
            }
            let mut z = ZigZag::new(rudder, switch);
            z.channel = channel;
            Box::new(z)
        }
        Manoeuvre::Stop { shaft } => {
            let (j, astern) = shaft_channel(&info)?;
            let order = match shaft.or(astern) {
                Some(v) if v.is_finite() => v,
                Some(v) => return Err(param("shaft", format!("value {v}: must be finite"))),
                None => return Err(param("shaft", format!("'{}' has no shaft limit: give the command", info.name))),
            };
            let mut c = u.clone();
            c[channel] = 0.0;
            c[j] = order;
            Box::new(ConstantCommand { u: c })
        }
    };
    fleet.set_controller(0, Some(controller))?;

    let rudder_state = info.states.iter().position(|s| s.name == "delta");
    let n_steps = (spec.duration / spec.config.dt).round() as u64;
    let mut samples = Vec::with_capacity(n_steps as usize + 1);
    let sample = |fleet: &dyn vesselsim_core::fleet::AnyFleet, x: &[f64]| -> Result<TrialSample> {
        let (eta, nu) = fleet.pose_of(0, x)?;
        Ok(TrialSample {
            t: fleet.t(),
            x: eta[0],
            y: eta[1],
            psi: eta[5],
            u: nu[0],
            v: nu[1],
            r: nu[5],
            rudder_command: 0.0,
            rudder: rudder_state.map(|k| x[k]).unwrap_or(0.0),
        })
    };
    samples.push(sample(fleet.as_ref(), &x)?);
    let mut diverged = None;
    for _ in 0..n_steps {
        fleet.step(1);
        // the command held over the step just taken belongs to the sample at its start
        fleet.inputs_into(&mut u)?;
        if let Some(last) = samples.last_mut() {
            last.rudder_command = u[channel];
            if rudder_state.is_none() {
                last.rudder = u[channel];
            }
        }
        if let VesselStatus::Diverged { t, reason, rejected } = &fleet.statuses()[0] {
            let mut s = sample(fleet.as_ref(), rejected)?;
            s.t = *t;
            samples.push(s);
            diverged = Some((*t, reason.clone()));
            break;
        }
        fleet.states_into(&mut x)?;
        samples.push(sample(fleet.as_ref(), &x)?);
    }
    // the last sample holds the last command
    let n = samples.len();
    if n >= 2 {
        samples[n - 1].rudder_command = samples[n - 2].rudder_command;
        if rudder_state.is_none() {
            samples[n - 1].rudder = samples[n - 2].rudder;
        }
    }
    Ok(TrialRun { info, samples, diverged })
}

/// The shaft-command input of a model (`n_c_*`), with its lower limit (full astern) if known.
pub fn shaft_channel(info: &VesselInfo) -> Result<(usize, Option<f64>)> {
    info.inputs
        .iter()
        .position(|s| s.name.starts_with("n_c"))
        .map(|j| (j, info.inputs[j].limits.map(|l| l[0])))
        .ok_or_else(|| {
            param(
                "vessel",
                format!("'{}' has no shaft command (n_c_*) among its inputs {}", info.name, names(&info.inputs)),
            )
        })
}

fn names(signals: &[vesselsim_core::vessel::Signal]) -> String {
    signals.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// A turning circle with rudder `rudder` (rad) for `duration` (s), analysed (§12.1).
pub fn turning_circle(spec: &TrialSpec) -> Result<(TrialRun, TurningCircle)> {
    let run = run_manoeuvre(spec)?.complete()?;
    let m = manoeuvres::turning_circle(&run.samples).map_err(|e| param("manoeuvre", e))?;
    Ok((run, m))
}

/// A zig-zag, analysed (§12.2).
pub fn zigzag(spec: &TrialSpec) -> Result<(TrialRun, ZigZagMetrics)> {
    let Manoeuvre::ZigZag { switch, .. } = spec.manoeuvre.clone() else {
        return Err(param("manoeuvre", "a zig-zag trial needs Manoeuvre::ZigZag"));
    };
    let run = run_manoeuvre(spec)?.complete()?;
    let m = manoeuvres::zigzag(&run.samples, switch).map_err(|e| param("manoeuvre", e))?;
    Ok((run, m))
}

/// One direction of a pull-out test.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PullOutRun {
    /// Rudder held in the turn (deg).
    pub rudder_deg: f64,
    /// Yaw rate when the rudder is returned (deg/s).
    pub r_release_deg_s: f64,
    /// Yaw rate at the end of the run (deg/s): the residual rate.
    pub r_end_deg_s: f64,
}

/// A pull-out test (Burcher, §12.6): both directions.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PullOut {
    /// Time the rudder is returned (s).
    pub release_time: f64,
    /// The rudder it is returned to (deg).
    pub release_rudder_deg: f64,
    /// The turn to starboard (rudder +δ).
    pub starboard: PullOutRun,
    /// The turn to port (rudder −δ).
    pub port: PullOutRun,
    /// r_end(starboard) − r_end(port) (deg/s): 0 for a stable ship, the loop height for an
    /// unstable one.
    pub residual_difference_deg_s: f64,
}

/// Pull-out test on `base`: rudder ±`rudder` (rad) until `release_time` (s), then
/// `release_rudder` (rad) until `duration` (s), in both directions (§12.6).
pub fn pullout(
    base: &TrialSpec,
    rudder: f64,
    release_time: f64,
    release_rudder: f64,
    duration: f64,
) -> Result<PullOut> {
    if !(release_time > 0.0 && release_time < duration) {
        return Err(param("release_time", format!("value {release_time}: must be in (0, duration = {duration})")));
    }
    let one = |sign: f64| -> Result<PullOutRun> {
        let spec = TrialSpec {
            manoeuvre: Manoeuvre::Schedule(vec![(0.0, sign * rudder), (release_time, release_rudder)]),
            duration,
            ..base.clone()
        };
        let run = run_manoeuvre(&spec)?.complete()?;
        let tol = 1e-9 * release_time;
        let at = run.samples.iter().find(|p| p.t >= release_time - tol).unwrap_or(&run.samples[0]);
        let end = run.samples.last().unwrap_or(&run.samples[0]);
        Ok(PullOutRun {
            rudder_deg: (sign * rudder).to_degrees(),
            r_release_deg_s: at.r.to_degrees(),
            r_end_deg_s: end.r.to_degrees(),
        })
    };
    let (starboard, port) = (one(1.0)?, one(-1.0)?);
    Ok(PullOut {
        release_time,
        release_rudder_deg: release_rudder.to_degrees(),
        starboard,
        port,
        residual_difference_deg_s: starboard.r_end_deg_s - port.r_end_deg_s,
    })
}

/// One point of a direct spiral.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SpiralPoint {
    /// Rudder (deg).
    pub rudder_deg: f64,
    /// Yaw rate at the end of the hold (deg/s).
    pub r_deg_s: f64,
    /// ṙ over the hold's last step (deg/s²): how steady it was.
    pub r_dot_deg_s2: f64,
}

/// Dieudonné's direct spiral (§12.4): each rudder angle (rad) of `angles` held for `hold` s in
/// turn, in one run; the yaw rate at the end of each hold.
pub fn spiral(base: &TrialSpec, angles: &[f64], hold: f64) -> Result<Vec<SpiralPoint>> {
    if angles.is_empty() {
        return Err(param("angles", "give at least one rudder angle"));
    }
    if !(hold > 0.0 && hold.is_finite()) {
        return Err(param("hold", format!("value {hold}: must be > 0")));
    }
    let entries: Vec<(f64, f64)> = angles.iter().enumerate().map(|(i, &d)| (i as f64 * hold, d)).collect();
    let spec =
        TrialSpec { manoeuvre: Manoeuvre::Schedule(entries), duration: angles.len() as f64 * hold, ..base.clone() };
    let run = run_manoeuvre(&spec)?.complete()?;
    let dt = spec.config.dt;
    let per = (hold / dt).round() as usize;
    Ok(angles
        .iter()
        .enumerate()
        .map(|(i, &d)| {
            let k = ((i + 1) * per).min(run.samples.len() - 1);
            let (a, b) = (&run.samples[k - 1], &run.samples[k]);
            SpiralPoint {
                rudder_deg: d.to_degrees(),
                r_deg_s: b.r.to_degrees(),
                r_dot_deg_s2: (b.r - a.r).to_degrees() / (b.t - a.t),
            }
        })
        .collect())
}

/// A stopping test, analysed with the stop criterion u ≤ `u_stop` (m/s) (§12.7). A model whose
/// domain ends at u = 0 (the tanker) leaves it in the step where the ship stops; the rejected
/// state of that step locates the crossing of `u_stop`, and any other divergence is an error.
pub fn stopping(spec: &TrialSpec, u_stop: f64) -> Result<(TrialRun, manoeuvres::Stopping)> {
    let run = run_manoeuvre(spec)?;
    let m = manoeuvres::stopping(&run.samples, u_stop).map_err(|e| param("u_stop", e))?;
    if let Some((t, reason)) = &run.diverged {
        let stopped_first = m.time_to_stop.is_some_and(|ts| ts <= *t);
        if !stopped_first {
            return Err(param("vessel", format!("diverged at t = {t} s before stopping: {reason}")));
        }
    }
    Ok((run, m))
}

/// The IMO MSC.137(76) set (§12.3) for one ship.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ImoReport {
    /// Ship length L (m).
    pub length: f64,
    /// Test speed V (m/s): the initial speed.
    pub speed: f64,
    /// 35° starboard turning circle (or the model's maximum rudder).
    pub turning_circle: TurningCircle,
    /// 10°/10° zig-zag.
    pub zigzag_10_10: ZigZagMetrics,
    /// 20°/20° zig-zag.
    pub zigzag_20_20: ZigZagMetrics,
    /// Full-astern stopping test, for a model with a shaft command.
    pub stopping: Option<manoeuvres::Stopping>,
    /// Each criterion with value, limit and pass/fail.
    pub criteria: Vec<manoeuvres::Criterion>,
}

/// Run the IMO set on `base` (vessel, parameters, step, initial state and inputs; its manoeuvre
/// and duration are replaced): a 35° turn for `turn_duration` s, the 10/10 and 20/20 zig-zags
/// for `zigzag_duration` s and, for a model with a shaft command, a full-astern stopping test
/// (u ≤ 0.05 m/s, at most 3600 s); `length` (m) defaults to [`ship_length`].
pub fn imo(base: &TrialSpec, length: Option<f64>, turn_duration: f64, zigzag_duration: f64) -> Result<ImoReport> {
    let length = match length.or_else(|| ship_length(&base.vessel)) {
        Some(l) if l > 0.0 && l.is_finite() => l,
        Some(l) => return Err(param("length", format!("value {l}: must be > 0"))),
        None => return Err(param("length", format!("no default length for '{}': give it", base.vessel))),
    };
    let deg = std::f64::consts::PI / 180.0;
    let with = |m: Manoeuvre, d: f64| TrialSpec { manoeuvre: m, duration: d, ..base.clone() };
    let (run, turn) = turning_circle(&with(Manoeuvre::Turn { rudder: 35.0 * deg }, turn_duration))?;
    let (_, zz10) = zigzag(&with(Manoeuvre::ZigZag { rudder: 10.0 * deg, switch: 10.0 * deg }, zigzag_duration))?;
    let (_, zz20) = zigzag(&with(Manoeuvre::ZigZag { rudder: 20.0 * deg, switch: 20.0 * deg }, zigzag_duration))?;
    let speed = run.samples[0].speed();
    let info = registry::model(&base.vessel, &base.params)?.info();
    let stop = match shaft_channel(&info) {
        Ok(_) => Some(stopping(&with(Manoeuvre::Stop { shaft: None }, 3600.0), 0.05)?.1),
        Err(_) => None,
    };
    let criteria = manoeuvres::imo_criteria(
        length,
        speed,
        &ImoTrials {
            advance: turn.advance,
            tactical_diameter: turn.tactical_diameter,
            initial_turning_distance: zz10.distance_to_switch,
            zz10_overshoots_deg: (zz10.first_overshoot_deg, zz10.second_overshoot_deg),
            zz20_first_overshoot_deg: zz20.first_overshoot_deg,
            track_reach: stop.and_then(|m| m.track_reach),
        },
    );
    Ok(ImoReport {
        length,
        speed,
        turning_circle: turn,
        zigzag_10_10: zz10,
        zigzag_20_20: zz20,
        stopping: stop,
        criteria,
    })
}

/// A trial by name, as the CLI and Python ask for it.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRequest {
    /// `turn`, `zigzag`, `stop`, `pullout`, `spiral`, `bech` (reverse spiral as steady turns:
    /// rudder per yaw rate, fold points, loop), `stability` (linear sway–yaw model about
    /// straight running: eigenvalues, Nomoto constants; `initial` u sets the speed) or `imo`.
    pub kind: String,
    /// The trial's vessel, parameters, step, initial state and inputs (its manoeuvre and
    /// duration are set from the fields below).
    pub base: TrialSpec,
    /// Rudder angle (deg): turn 35, zig-zag 10 by default.
    pub rudder_deg: Option<f64>,
    /// Zig-zag switching heading (deg); default the rudder angle.
    pub switch_deg: Option<f64>,
    /// Simulated time (s): turn 1200, zig-zag 1000 by default (imo: both).
    pub duration: Option<f64>,
    /// Ship length (m) for the IMO criteria and Norrbin's P; default [`ship_length`].
    pub length: Option<f64>,
    /// Stopping test: the shaft command (default full astern, the input's lower limit).
    pub shaft: Option<f64>,
    /// Stopping test: the stop criterion u ≤ u_stop (m/s), default 0.05.
    pub u_stop: Option<f64>,
    /// Pull-out: when the rudder is returned (s), default 600.
    pub release_time: Option<f64>,
    /// Pull-out: the rudder it is returned to (deg), default 0.
    pub release_rudder_deg: Option<f64>,
    /// Spiral: the rudder angles (deg) in order; default from `rudder_deg` = a (default 20):
    /// a·(1, .8, .6, .4, .3, .2, .1, .05, 0, −.05, …, −1) and back. Bech: the yaw rates (deg/s),
    /// default −0.25 … 0.25 in steps of 0.001.
    pub angles_deg: Option<Vec<f64>>,
    /// Spiral: hold time per angle (s), default 2500.
    pub hold: Option<f64>,
}

/// A finished trial: the metrics as JSON and, for `turn` and `zigzag`, the samples.
#[derive(Clone, Debug)]
pub struct TrialOutcome {
    /// The metrics (the serialised [`TurningCircle`], zig-zag metrics with the Nomoto fit, or
    /// [`ImoReport`]), with `vessel`, `kind` and the run settings.
    pub report: serde_json::Value,
    /// The trajectory of a single-manoeuvre trial.
    pub run: Option<TrialRun>,
}

/// Run a [`TrialRequest`].
pub fn run_request(req: &TrialRequest) -> Result<TrialOutcome> {
    let deg = std::f64::consts::PI / 180.0;
    for (key, v) in [
        ("rudder_deg", req.rudder_deg),
        ("switch_deg", req.switch_deg),
        ("length", req.length),
        ("shaft", req.shaft),
        ("u_stop", req.u_stop),
        ("release_time", req.release_time),
        ("release_rudder_deg", req.release_rudder_deg),
        ("hold", req.hold),
    ] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(param(key, format!("value {v}: must be finite")));
            }
        }
    }
    let mut report = match req.kind.as_str() {
        "turn" => {
            let rudder = req.rudder_deg.unwrap_or(35.0);
            let spec = TrialSpec {
                manoeuvre: Manoeuvre::Turn { rudder: rudder * deg },
                duration: req.duration.unwrap_or(1200.0),
                ..req.base.clone()
            };
            let (run, m) = turning_circle(&spec)?;
            let mut v = serde_json::to_value(m).unwrap_or_default();
            v["rudder_deg"] = rudder.into();
            return Ok(TrialOutcome { report: finish(v, req, &spec), run: Some(run) });
        }
        "zigzag" => {
            let rudder = req.rudder_deg.unwrap_or(10.0);
            let switch = req.switch_deg.unwrap_or(rudder.abs());
            let spec = TrialSpec {
                manoeuvre: Manoeuvre::ZigZag { rudder: rudder * deg, switch: switch * deg },
                duration: req.duration.unwrap_or(1000.0),
                ..req.base.clone()
            };
            let (run, m) = zigzag(&spec)?;
            let mut v = serde_json::to_value(&m).unwrap_or_default();
            v["rudder_deg"] = rudder.into();
            v["switch_deg"] = switch.into();
            // the first-order Nomoto model identified from the run, and Norrbin's P from it
            if let Ok(fit) = manoeuvres::nomoto_discrete(&run.samples) {
                v["nomoto"] = serde_json::json!({"k": fit.k, "t": fit.t, "delta0": fit.delta0});
                if let Some(l) = req.length.or_else(|| ship_length(&req.base.vessel)) {
                    v["norrbin_p"] = manoeuvres::norrbin_p(fit.k, fit.t, l, run.samples[0].speed()).into();
                }
            }
            return Ok(TrialOutcome { report: finish(v, req, &spec), run: Some(run) });
        }
        "stop" => {
            let spec = TrialSpec {
                manoeuvre: Manoeuvre::Stop { shaft: req.shaft },
                duration: req.duration.unwrap_or(3000.0),
                ..req.base.clone()
            };
            let (run, m) = stopping(&spec, req.u_stop.unwrap_or(0.05))?;
            let mut v = serde_json::to_value(m).unwrap_or_default();
            if let Some(l) = req.length.or_else(|| ship_length(&req.base.vessel)) {
                v["track_reach_lengths"] = m.track_reach.map(|r| r / l).into();
            }
            return Ok(TrialOutcome { report: finish(v, req, &spec), run: Some(run) });
        }
        "pullout" => {
            let rudder = req.rudder_deg.unwrap_or(20.0);
            let release = req.release_rudder_deg.unwrap_or(0.0);
            let p = pullout(
                &req.base,
                rudder * deg,
                req.release_time.unwrap_or(600.0),
                release * deg,
                req.duration.unwrap_or(1200.0),
            )?;
            serde_json::to_value(p).unwrap_or_default()
        }
        "spiral" => {
            let angles = match &req.angles_deg {
                Some(a) => a.clone(),
                None => {
                    let a = req.rudder_deg.unwrap_or(20.0);
                    let f = [1.0, 0.8, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05];
                    let mut down: Vec<f64> = f.iter().map(|x| a * x).collect();
                    down.push(0.0);
                    down.extend(f.iter().rev().map(|x| -a * x));
                    down.iter().copied().chain(down.iter().rev().skip(1).copied()).collect()
                }
            };
            if let Some(bad) = angles.iter().find(|a| !a.is_finite()) {
                return Err(param("angles_deg", format!("value {bad}: must be finite")));
            }
            let rad: Vec<f64> = angles.iter().map(|a| a * deg).collect();
            let hold = req.hold.unwrap_or(2500.0);
            let pts = spiral(&req.base, &rad, hold)?;
            serde_json::json!({"hold": hold, "points": pts})
        }
        "bech" => {
            let rates: Vec<f64> = match &req.angles_deg {
                Some(r) => r.clone(),
                None => (-250..=250).map(|k| k as f64 * 0.001).collect(),
            };
            let turns = crate::linearise::reverse_spiral(&req.base.vessel, &req.base.params, &rates)?;
            let folds = crate::linearise::folds(&turns);
            let mut v = serde_json::json!({"points": turns, "folds": folds});
            if let [a, b] = folds.as_slice() {
                v["loop_width_deg"] = (a.rudder_deg - b.rudder_deg).abs().into();
                v["loop_centre_deg"] = ((a.rudder_deg + b.rudder_deg) / 2.0).into();
            }
            v
        }
        "stability" => {
            let u0 = req.base.initial.iter().find(|(k, _)| k == "u").map(|e| e.1);
            serde_json::to_value(crate::linearise::sway_yaw(&req.base.vessel, &req.base.params, u0)?)
                .unwrap_or_default()
        }
        "imo" => {
            let d = req.duration;
            let r = imo(&req.base, req.length, d.unwrap_or(1200.0), d.unwrap_or(1000.0))?;
            serde_json::to_value(r).unwrap_or_default()
        }
        other => {
            return Err(param(
                "kind",
                format!("'{other}': allowed turn, zigzag, stop, pullout, spiral, bech, stability, imo"),
            ))
        }
    };
    report["vessel"] = req.base.vessel.clone().into();
    report["kind"] = req.kind.clone().into();
    report["dt"] = req.base.config.dt.into();
    report["integrator"] = req.base.config.method.to_string().into();
    Ok(TrialOutcome { report, run: None })
}

fn finish(mut v: serde_json::Value, req: &TrialRequest, spec: &TrialSpec) -> serde_json::Value {
    v["vessel"] = req.base.vessel.clone().into();
    v["kind"] = req.kind.clone().into();
    v["duration"] = spec.duration.into();
    v["dt"] = spec.config.dt.into();
    v["integrator"] = spec.config.method.to_string().into();
    v
}

/// The samples as CSV text: t, x, y, psi_deg, u, v, r_deg_s, rudder_command_deg, rudder_deg.
pub fn samples_csv(samples: &[TrialSample]) -> String {
    let mut s = String::from("t,x,y,psi_deg,u,v,r_deg_s,rudder_command_deg,rudder_deg\n");
    for p in samples {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            p.t,
            p.x,
            p.y,
            p.psi.to_degrees(),
            p.u,
            p.v,
            p.r.to_degrees(),
            p.rudder_command.to_degrees(),
            p.rudder.to_degrees()
        ));
    }
    s
}
