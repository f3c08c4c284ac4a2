//! A trial asked for by kind, as the CLI and Python ask for it, and its typed report: the
//! [`TrialKind`] names the trial, [`run_request`] runs it on a model's fleet and returns a
//! [`TrialReport`] whose variant holds the analysis of that trial (serialised, its fields are
//! the keys Python's `vesselsim.trial` returns).

use crate::error::{ControlError, ControlResult};
use crate::linearise::{self, SteadyTurn, SwayYaw};
use crate::manoeuvres::{self, NomotoFit, Stopping, TurningCircle, ZigZagMetrics};
use crate::trial::{self, FleetMaker, ImoReport, Manoeuvre, PullOut, SpiralPoint, TrialRun, TrialSpec};
use std::fmt;
use std::str::FromStr;

/// Which trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialKind {
    /// Turning circle (§12.1).
    Turn,
    /// Zig-zag (§12.2).
    #[serde(rename = "zigzag")]
    ZigZag,
    /// Crash or inertia stop (§12.7).
    Stop,
    /// Pull-out, both directions (§12.6).
    #[serde(rename = "pullout")]
    PullOut,
    /// Dieudonné's direct spiral (§12.4).
    Spiral,
    /// Bech's reverse spiral as steady turns (§12.5).
    Bech,
    /// Linear sway–yaw model about straight running (§12.10).
    Stability,
    /// The IMO MSC.137(76) set (§12.3).
    Imo,
}

impl TrialKind {
    /// Every kind, in the order of [`TrialKind::NAMES`].
    pub const ALL: [TrialKind; 8] = [
        TrialKind::Turn,
        TrialKind::ZigZag,
        TrialKind::Stop,
        TrialKind::PullOut,
        TrialKind::Spiral,
        TrialKind::Bech,
        TrialKind::Stability,
        TrialKind::Imo,
    ];
    /// The names `FromStr` accepts.
    pub const NAMES: [&'static str; 8] = ["turn", "zigzag", "stop", "pullout", "spiral", "bech", "stability", "imo"];

    /// The trial's name.
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|k| *k == self).unwrap_or(0)]
    }

    /// True for the trials that record one trajectory (turn, zig-zag, stop).
    pub fn has_trajectory(self) -> bool {
        matches!(self, TrialKind::Turn | TrialKind::ZigZag | TrialKind::Stop)
    }
}

impl fmt::Display for TrialKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TrialKind {
    type Err = ControlError;
    fn from_str(s: &str) -> ControlResult<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|k| Self::ALL[k])
            .ok_or_else(|| ControlError::param("kind", format!("'{s}': allowed {}", Self::NAMES.join(", "))))
    }
}

/// A trial by kind with its settings; unset values take the trial's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRequest {
    /// The trial.
    pub kind: TrialKind,
    /// Step, integrator, initial state and inputs (its manoeuvre and duration are set from the
    /// fields below).
    pub base: TrialSpec,
    /// Rudder angle (deg): turn 35, zig-zag 10, pull-out 20, spiral amplitude 20 by default, or
    /// the model's largest rudder where that is smaller; a value beyond the model's limit is an
    /// error.
    pub rudder_deg: Option<f64>,
    /// Zig-zag switching heading (deg); default the rudder angle.
    pub switch_deg: Option<f64>,
    /// Simulated time (s): turn 1200, zig-zag 1000, stop 3000, pull-out 1200 by default (imo:
    /// both turn and zig-zag).
    pub duration: Option<f64>,
    /// Ship length (m) for the IMO criteria and Norrbin's P; default the model's length.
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

impl TrialRequest {
    /// A request of `kind` with every setting at its default.
    pub fn new(kind: TrialKind) -> Self {
        TrialRequest {
            kind,
            base: TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0),
            rudder_deg: None,
            switch_deg: None,
            duration: None,
            length: None,
            shaft: None,
            u_stop: None,
            release_time: None,
            release_rudder_deg: None,
            angles_deg: None,
            hold: None,
        }
    }
}

/// A turning circle with its rudder.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TurnReport {
    /// Rudder (deg).
    pub rudder_deg: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// The metrics.
    #[serde(flatten)]
    pub metrics: TurningCircle,
}

/// A zig-zag with the first-order Nomoto model fitted to it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ZigZagReport {
    /// Rudder amplitude (deg).
    pub rudder_deg: f64,
    /// Switching heading (deg).
    pub switch_deg: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// The metrics.
    #[serde(flatten)]
    pub metrics: ZigZagMetrics,
    /// Nomoto K, T, δ₀ identified from the run (discrete least squares, §12.9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nomoto: Option<NomotoFit>,
    /// Norrbin's P of that fit (§12.8), with the ship's length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub norrbin_p: Option<f64>,
}

/// A stopping test.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StopReport {
    /// Simulated time (s).
    pub duration: f64,
    /// The metrics.
    #[serde(flatten)]
    pub metrics: Stopping,
    /// Track reach in ship lengths, with the ship's length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_reach_lengths: Option<Option<f64>>,
}

/// A direct spiral.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SpiralReport {
    /// Hold time per angle (s).
    pub hold: f64,
    /// The points in order.
    pub points: Vec<SpiralPoint>,
}

/// Bech's reverse spiral.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct BechReport {
    /// The steady turns in order.
    pub points: Vec<SteadyTurn>,
    /// The fold points (an unstable ship has two).
    pub folds: Vec<SteadyTurn>,
    /// Width of the hysteresis loop (deg), with two folds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub loop_width_deg: Option<f64>,
    /// Centre of the loop (deg), with two folds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub loop_centre_deg: Option<f64>,
}

/// What a trial found, by kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum TrialReport {
    /// Turning circle.
    Turn(TurnReport),
    /// Zig-zag.
    ZigZag(ZigZagReport),
    /// Stopping test.
    Stop(StopReport),
    /// Pull-out.
    PullOut(PullOut),
    /// Direct spiral.
    Spiral(SpiralReport),
    /// Reverse spiral.
    Bech(BechReport),
    /// Straight-line stability.
    Stability(SwayYaw),
    /// The IMO set.
    Imo(Box<ImoReport>),
}

/// A finished trial: the report and, for turn, zig-zag and stop, the samples.
#[derive(Clone, Debug)]
pub struct TrialOutcome {
    /// The analysis.
    pub report: TrialReport,
    /// The trajectory of a single-manoeuvre trial.
    pub run: Option<TrialRun>,
}

/// Run `req` on fleets from `maker`.
pub fn run_request(maker: FleetMaker, req: &TrialRequest) -> ControlResult<TrialOutcome> {
    let deg = std::f64::consts::PI / 180.0;
    for (key, v) in [
        ("rudder_deg", req.rudder_deg),
        ("switch_deg", req.switch_deg),
        ("duration", req.duration),
        ("length", req.length),
        ("shaft", req.shaft),
        ("u_stop", req.u_stop),
        ("release_time", req.release_time),
        ("release_rudder_deg", req.release_rudder_deg),
        ("hold", req.hold),
    ] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(ControlError::param(key, format!("value {v}: must be finite")));
            }
        }
    }
    // a default rudder is the trial's usual angle, or the model's largest if that is smaller; a
    // rudder given beyond the model's limit is an error of the trial
    let largest_deg = || -> ControlResult<f64> {
        let info = maker(req.base.config)?.info();
        Ok(trial::rudder_limit(&info).map_or(f64::INFINITY, f64::to_degrees))
    };
    let rudder_or = |usual: f64| -> ControlResult<f64> {
        match req.rudder_deg {
            Some(r) => Ok(r),
            None => Ok(usual.min(largest_deg()?)),
        }
    };
    let length = || -> ControlResult<Option<f64>> { Ok(req.length.or(maker(req.base.config)?.info().length)) };
    let spec = |manoeuvre: Manoeuvre, duration: f64| TrialSpec { manoeuvre, duration, ..req.base.clone() };
    let (report, run) = match req.kind {
        TrialKind::Turn => {
            let rudder = rudder_or(35.0)?;
            let duration = req.duration.unwrap_or(1200.0);
            let (run, metrics) =
                trial::turning_circle(maker, &spec(Manoeuvre::Turn { rudder: rudder * deg }, duration))?;
            (TrialReport::Turn(TurnReport { rudder_deg: rudder, duration, metrics }), Some(run))
        }
        TrialKind::ZigZag => {
            let rudder = rudder_or(10.0)?;
            let switch = req.switch_deg.unwrap_or(rudder.abs());
            let duration = req.duration.unwrap_or(1000.0);
            let m = Manoeuvre::ZigZag { rudder: rudder * deg, switch: switch * deg };
            let (run, metrics) = trial::zigzag(maker, &spec(m, duration))?;
            // the first-order Nomoto model identified from the run, and Norrbin's P from it
            let nomoto = manoeuvres::nomoto_discrete(&run.samples).ok();
            let norrbin_p = match (nomoto, length()?) {
                (Some(f), Some(l)) => Some(manoeuvres::norrbin_p(f.k, f.t, l, run.samples[0].speed())),
                _ => None,
            };
            let r = ZigZagReport { rudder_deg: rudder, switch_deg: switch, duration, metrics, nomoto, norrbin_p };
            (TrialReport::ZigZag(r), Some(run))
        }
        TrialKind::Stop => {
            let duration = req.duration.unwrap_or(3000.0);
            let (run, metrics) = trial::stopping(
                maker,
                &spec(Manoeuvre::Stop { shaft: req.shaft }, duration),
                req.u_stop.unwrap_or(0.05),
            )?;
            let track_reach_lengths = length()?.map(|l| metrics.track_reach.map(|r| r / l));
            (TrialReport::Stop(StopReport { duration, metrics, track_reach_lengths }), Some(run))
        }
        TrialKind::PullOut => {
            let p = trial::pullout(
                maker,
                &req.base,
                rudder_or(20.0)? * deg,
                req.release_time.unwrap_or(600.0),
                req.release_rudder_deg.unwrap_or(0.0) * deg,
                req.duration.unwrap_or(1200.0),
            )?;
            (TrialReport::PullOut(p), None)
        }
        TrialKind::Spiral => {
            let angles = match &req.angles_deg {
                Some(a) => a.clone(),
                None => {
                    let a = rudder_or(20.0)?;
                    let f = [1.0, 0.8, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05];
                    let mut down: Vec<f64> = f.iter().map(|x| a * x).collect();
                    down.push(0.0);
                    down.extend(f.iter().rev().map(|x| -a * x));
                    down.iter().copied().chain(down.iter().rev().skip(1).copied()).collect()
                }
            };
            if let Some(bad) = angles.iter().find(|a| !a.is_finite()) {
                return Err(ControlError::param("angles_deg", format!("value {bad}: must be finite")));
            }
            let rad: Vec<f64> = angles.iter().map(|a| a * deg).collect();
            let hold = req.hold.unwrap_or(2500.0);
            let points = trial::spiral(maker, &req.base, &rad, hold)?;
            (TrialReport::Spiral(SpiralReport { hold, points }), None)
        }
        TrialKind::Bech => {
            let rates: Vec<f64> = match &req.angles_deg {
                Some(r) => r.clone(),
                None => (-250..=250).map(|k| k as f64 * 0.001).collect(),
            };
            let fleet = maker(req.base.config)?;
            let points = linearise::reverse_spiral(fleet.as_ref(), &rates)?;
            let folds = linearise::folds(&points);
            let (loop_width_deg, loop_centre_deg) = match folds.as_slice() {
                [a, b] => (Some((a.rudder_deg - b.rudder_deg).abs()), Some((a.rudder_deg + b.rudder_deg) / 2.0)),
                _ => (None, None),
            };
            (TrialReport::Bech(BechReport { points, folds, loop_width_deg, loop_centre_deg }), None)
        }
        TrialKind::Stability => {
            let u0 = req.base.initial.iter().find(|(k, _)| k == "u").map(|e| e.1);
            let fleet = maker(req.base.config)?;
            (TrialReport::Stability(linearise::sway_yaw(fleet.as_ref(), u0)?), None)
        }
        TrialKind::Imo => {
            let d = req.duration;
            let r = trial::imo(maker, &req.base, req.length, d.unwrap_or(1200.0), d.unwrap_or(1000.0))?;
            (TrialReport::Imo(Box::new(r)), None)
        }
    };
    Ok(TrialOutcome { report, run })
}
