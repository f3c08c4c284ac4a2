//! Manoeuvring trials (control.md §12; IMO MSC.137(76)) run on a model's fleet and analysed:
//! turning circle, zig-zag, stopping, pull-out, direct spiral, the IMO set; Bech's reverse spiral
//! and the stability analysis come from [`crate::linearise`]. Every trial runs on one vessel of a
//! fresh fleet from a [`FleetMaker`], so the runner knows models only through [`AnyFleet`] and
//! their typed roles (rudder, shaft, length) in [`VesselInfo`].
//!
//! Rules (§12): the run starts from the model's nominal straight-running state (overridable),
//! the rudder is executed at t = 0, the model's own rudder limits and rates act, zig-zag
//! reversals happen at the first sample where the switching condition holds. The other commands
//! hold the nominal actuators (a shaft command holds the shaft state's speed) unless given.

use crate::error::{ControlError, ControlResult};
use crate::linearise::{held_commands, rudder_channel};
use crate::manoeuvres::{self, ImoTrials, TrialSample, TurningCircle, ZigZagMetrics};
use crate::{ConstantCommand, RudderSchedule, ZigZag};
use vesselsim_core::controller::Controller;
use vesselsim_core::error::CoreResult;
use vesselsim_core::fleet::{AnyFleet, StepConfig, VesselStatus};
use vesselsim_core::vessel::VesselInfo;

/// Makes a fresh one-vessel-or-more fleet of the trial's model with the given step settings.
pub type FleetMaker<'a> = &'a dyn Fn(StepConfig) -> CoreResult<Box<dyn AnyFleet>>;

/// Most samples one trial records (duration / dt): 10⁸ samples, 7.2 GB.
pub const MAX_TRIAL_STEPS: f64 = 1e8;

fn param(key: &str, message: impl Into<String>) -> ControlError {
    ControlError::param(key, message)
}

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

/// One trial of one vessel (the model comes from the [`FleetMaker`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSpec {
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
    /// A trial with RK4 at 0.1 s from the nominal state.
    pub fn new(manoeuvre: Manoeuvre, duration: f64) -> Self {
        TrialSpec {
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
    fn complete(self) -> ControlResult<Self> {
        match &self.diverged {
            Some((t, reason)) => Err(ControlError::Diverged { t: *t, reason: reason.clone() }),
            None => Ok(self),
        }
    }
}

/// Run the manoeuvre of `spec` on vessel 0 of a fleet from `maker` and collect one sample per
/// step.
pub fn run_manoeuvre(maker: FleetMaker, spec: &TrialSpec) -> ControlResult<TrialRun> {
    if !(spec.duration > 0.0 && spec.duration.is_finite()) {
        return Err(param("duration", format!("value {}: must be > 0", spec.duration)));
    }
    let n_steps = (spec.duration / spec.config.dt).round();
    if n_steps > MAX_TRIAL_STEPS {
        return Err(param(
            "duration",
            format!(
                "value {} s is {n_steps:e} steps of dt = {} s: at most {MAX_TRIAL_STEPS:e} samples per trial",
                spec.duration, spec.config.dt
            ),
        ));
    }
    let mut fleet = maker(spec.config)?;
    let info = fleet.info();
    let channel = rudder_channel(&info)?;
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
    let mut u = held_commands(&info, &x);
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
    let limits = info.inputs[channel].limits;
    let within = |key: &str, rudder: f64| -> ControlResult<()> {
        match limits {
            Some([lo, hi]) if !(rudder >= lo - 1e-12 && rudder <= hi + 1e-12) => Err(param(
                key,
                format!(
                    "{:.4} deg is beyond the rudder limits [{:.4}, {:.4}] deg of '{}'",
                    rudder.to_degrees(),
                    lo.to_degrees(),
                    hi.to_degrees(),
                    info.name
                ),
            )),
            _ if !rudder.is_finite() => Err(param(key, format!("value {rudder}: must be finite"))),
            _ => Ok(()),
        }
    };
    match &spec.manoeuvre {
        Manoeuvre::Turn { rudder } | Manoeuvre::ZigZag { rudder, .. } => {
            within("rudder_deg", *rudder)?;
            within("rudder_deg", -*rudder)?;
        }
        Manoeuvre::Schedule(entries) => {
            for (_, r) in entries {
                within("rudder_deg", *r)?;
            }
        }
        Manoeuvre::Stop { .. } => {}
    }
    let controller: Box<dyn Controller> = match spec.manoeuvre.clone() {
        Manoeuvre::Schedule(entries) => {
            if entries.first().map(|e| e.0) != Some(0.0) {
                return Err(param("schedule", "the first entry must start at t = 0"));
            }
            Box::new(RudderSchedule::new(entries, channel)?)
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

    let rudder_state = info.rudder.and_then(|r| r.state);
    let n_steps = n_steps as u64;
    let mut samples = Vec::new();
    samples
        .try_reserve_exact(n_steps as usize + 1)
        .map_err(|_| param("duration", format!("cannot allocate {} samples", n_steps + 1)))?;
    let sample = |fleet: &dyn AnyFleet, x: &[f64]| -> ControlResult<TrialSample> {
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

/// The largest rudder angle (rad) the model steers to either side, min(δ_max, −δ_min) of its
/// rudder command's limits; `None` without a rudder or limits.
pub fn rudder_limit(info: &VesselInfo) -> Option<f64> {
    rudder_channel(info).ok().and_then(|k| info.inputs[k].limits).map(|[lo, hi]| hi.min(-lo))
}

/// The shaft-command input of a model, with its lower limit (full astern) if known.
pub fn shaft_channel(info: &VesselInfo) -> ControlResult<(usize, Option<f64>)> {
    info.shaft.map(|s| (s.command, info.inputs[s.command].limits.map(|l| l[0]))).ok_or_else(|| {
        param("vessel", format!("'{}' has no shaft command among its inputs {}", info.name, names(&info.inputs)))
    })
}

fn names(signals: &[vesselsim_core::vessel::Signal]) -> String {
    signals.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// A turning circle with rudder `rudder` (rad) for `duration` (s), analysed (§12.1).
pub fn turning_circle(maker: FleetMaker, spec: &TrialSpec) -> ControlResult<(TrialRun, TurningCircle)> {
    let run = run_manoeuvre(maker, spec)?.complete()?;
    let m = manoeuvres::turning_circle(&run.samples)?;
    Ok((run, m))
}

/// A zig-zag, analysed (§12.2).
pub fn zigzag(maker: FleetMaker, spec: &TrialSpec) -> ControlResult<(TrialRun, ZigZagMetrics)> {
    let Manoeuvre::ZigZag { switch, .. } = spec.manoeuvre.clone() else {
        return Err(param("manoeuvre", "a zig-zag trial needs Manoeuvre::ZigZag"));
    };
    let run = run_manoeuvre(maker, spec)?.complete()?;
    let m = manoeuvres::zigzag(&run.samples, switch)?;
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
    maker: FleetMaker,
    base: &TrialSpec,
    rudder: f64,
    release_time: f64,
    release_rudder: f64,
    duration: f64,
) -> ControlResult<PullOut> {
    if !(release_time > 0.0 && release_time < duration) {
        return Err(param("release_time", format!("value {release_time}: must be in (0, duration = {duration})")));
    }
    let one = |sign: f64| -> ControlResult<PullOutRun> {
        let spec = TrialSpec {
            manoeuvre: Manoeuvre::Schedule(vec![(0.0, sign * rudder), (release_time, release_rudder)]),
            duration,
            ..base.clone()
        };
        let run = run_manoeuvre(maker, &spec)?.complete()?;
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
pub fn spiral(maker: FleetMaker, base: &TrialSpec, angles: &[f64], hold: f64) -> ControlResult<Vec<SpiralPoint>> {
    if angles.is_empty() {
        return Err(param("angles", "give at least one rudder angle"));
    }
    if !(hold > 0.0 && hold.is_finite()) {
        return Err(param("hold", format!("value {hold}: must be > 0")));
    }
    let entries: Vec<(f64, f64)> = angles.iter().enumerate().map(|(i, &d)| (i as f64 * hold, d)).collect();
    let spec =
        TrialSpec { manoeuvre: Manoeuvre::Schedule(entries), duration: angles.len() as f64 * hold, ..base.clone() };
    let run = run_manoeuvre(maker, &spec)?.complete()?;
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
pub fn stopping(maker: FleetMaker, spec: &TrialSpec, u_stop: f64) -> ControlResult<(TrialRun, manoeuvres::Stopping)> {
    let run = run_manoeuvre(maker, spec)?;
    let m = manoeuvres::stopping(&run.samples, u_stop)?;
    if let Some((t, reason)) = &run.diverged {
        let stopped_first = m.time_to_stop.is_some_and(|ts| ts <= *t);
        if !stopped_first {
            return Err(ControlError::Diverged { t: *t, reason: format!("before stopping: {reason}") });
        }
    }
    Ok((run, m))
}

/// The IMO MSC.137(76) set (§12.3) for one ship.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ImoReport {
    /// Ship length L (m).
    pub length: f64,
    /// Test speed V (m/s): the initial speed.
    pub speed: f64,
    /// 35° starboard turning circle (or the model's maximum rudder, if smaller).
    pub turning_circle: TurningCircle,
    /// The turn's rudder (deg).
    pub turn_rudder_deg: f64,
    /// 10°/10° zig-zag.
    pub zigzag_10_10: Option<ZigZagMetrics>,
    /// 20°/20° zig-zag.
    pub zigzag_20_20: Option<ZigZagMetrics>,
    /// Full-astern stopping test, for a model with astern propulsion (a shaft command whose
    /// lower limit is negative).
    pub stopping: Option<manoeuvres::Stopping>,
    /// Each criterion with value, limit and pass/fail.
    pub criteria: Vec<manoeuvres::Criterion>,
    /// The criteria that could not be judged, each with the reason (a trial the model cannot
    /// perform, or a value the trial did not reach).
    pub not_assessed: Vec<NotAssessed>,
}

/// An IMO criterion left unjudged, and why.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NotAssessed {
    /// The criterion's name (as in [`manoeuvres::Criterion::name`]).
    pub criterion: &'static str,
    /// Why it was not judged.
    pub reason: String,
}

impl ImoReport {
    /// True if every criterion was judged and passed.
    pub fn passes(&self) -> bool {
        self.not_assessed.is_empty() && self.criteria.iter().all(|c| c.pass)
    }
}

/// Run the IMO set on `base` (vessel, parameters, step, initial state and inputs; its manoeuvre
/// and duration are replaced): a 35° turn for `turn_duration` s, the 10/10 and 20/20 zig-zags
/// for `zigzag_duration` s and, for a model with astern propulsion, a full-astern stopping test
/// (u ≤ 0.05 m/s, at most 3600 s); `length` (m) defaults to the model's length. Criteria that
/// cannot be judged are listed in [`ImoReport::not_assessed`] with the reason.
pub fn imo(
    maker: FleetMaker,
    base: &TrialSpec,
    length: Option<f64>,
    turn_duration: f64,
    zigzag_duration: f64,
) -> ControlResult<ImoReport> {
    let info = maker(base.config)?.info();
    let length = match length.or(info.length) {
        Some(l) if l > 0.0 && l.is_finite() => l,
        Some(l) => return Err(param("length", format!("value {l}: must be > 0"))),
        None => return Err(param("length", format!("no length for '{}': give it", info.name))),
    };
    let deg = std::f64::consts::PI / 180.0;
    let with = |m: Manoeuvre, d: f64| TrialSpec { manoeuvre: m, duration: d, ..base.clone() };
    // 35 deg, or the model's largest rudder where that is less
    let max_rudder = rudder_limit(&info).map_or(35.0 * deg, |m| m.min(35.0 * deg));
    let (run, turn) = turning_circle(maker, &with(Manoeuvre::Turn { rudder: max_rudder }, turn_duration))?;
    let zz = |a: f64| with(Manoeuvre::ZigZag { rudder: a * deg, switch: a * deg }, zigzag_duration);
    // a zig-zag the rudder cannot perform is not run (its criteria are not assessed)
    let run_zz = |a: f64| -> ControlResult<Option<ZigZagMetrics>> {
        if a * deg <= max_rudder + 1e-12 {
            Ok(Some(zigzag(maker, &zz(a))?.1))
        } else {
            Ok(None)
        }
    };
    let (zz10, zz20) = (run_zz(10.0)?, run_zz(20.0)?);
    let speed = run.samples[0].speed();
    // the full-astern stop, where the model has astern propulsion
    let (stop, no_stop) = match shaft_channel(&info) {
        Ok((_, Some(lo))) if lo < 0.0 => {
            (Some(stopping(maker, &with(Manoeuvre::Stop { shaft: None }, 3600.0), 0.05)?.1), None)
        }
        Ok((k, lo)) => {
            let limits = lo.map_or("no lower limit".to_string(), |l| format!("its lower limit is {l}"));
            (
                None,
                Some(format!(
                    "'{}' has no astern propulsion ({}: {limits}): a crash stop does not apply",
                    info.name, info.inputs[k].name
                )),
            )
        }
        Err(_) => (None, Some(format!("'{}' has no shaft command: no stopping test", info.name))),
    };
    let cannot_steer =
        |a: f64| format!("'{}' steers at most {:.4} deg: no {a}/{a} zig-zag", info.name, max_rudder.to_degrees());
    let trials = ImoTrials {
        advance: turn.advance,
        tactical_diameter: turn.tactical_diameter,
        initial_turning_distance: zz10.as_ref().and_then(|z| z.distance_to_switch),
        zz10_overshoots_deg: (
            zz10.as_ref().and_then(|z| z.first_overshoot_deg),
            zz10.as_ref().and_then(|z| z.second_overshoot_deg),
        ),
        zz20_first_overshoot_deg: zz20.as_ref().and_then(|z| z.first_overshoot_deg),
        track_reach: stop.and_then(|m| m.track_reach),
    };
    let criteria = manoeuvres::imo_criteria(length, speed, &trials);
    let not_assessed = manoeuvres::imo_missing(&trials)
        .into_iter()
        .map(|criterion| {
            let reason = match criterion {
                c if c.starts_with("stopping") => match &no_stop {
                    Some(why) => why.clone(),
                    None => "the ship did not slow to 0.05 m/s within 3600 s".to_string(),
                },
                c if c.starts_with("turning") => {
                    format!("the {:.4} deg turn did not reach it within {turn_duration} s", max_rudder.to_degrees())
                }
                c if (c.starts_with("initial") || c.contains("10/10")) && zz10.is_none() => cannot_steer(10.0),
                c if c.contains("20/20") && zz20.is_none() => cannot_steer(20.0),
                c if c.starts_with("initial") => {
                    format!("the 10/10 zig-zag did not reach it within {zigzag_duration} s")
                }
                _ => format!("the zig-zag did not reach it within {zigzag_duration} s"),
            };
            NotAssessed { criterion, reason }
        })
        .collect();
    Ok(ImoReport {
        length,
        speed,
        turning_circle: turn,
        turn_rudder_deg: max_rudder.to_degrees(),
        zigzag_10_10: zz10,
        zigzag_20_20: zz20,
        stopping: stop,
        criteria,
        not_assessed,
    })
}
