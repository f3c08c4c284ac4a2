//! Dispersed manoeuvring trials: a campaign whose per-vessel run is a trial (turning circle or
//! zig-zag, run and analysed by the control crate's runner) instead of the `[simulation]` run.
//!
//! ```toml
//! [campaign]
//! trial = { kind = "turn", rudder_deg = 35.0 }  # lasts [simulation] duration, or give duration
//!
//! [[criteria]]                            # over the trial's figures (the metric columns)
//! name = "imo_turning"
//! expr = "tactical_diameter_L < 5.0 and advance_L < 4.5"
//! ```
//!
//! Each row's ship is built exactly as the campaign's vessel of that index (its drawn
//! parameters, initial state and disturbances; no controller: the trial steers), alone in a
//! one-vessel fleet, so a row depends on nothing but (seed, group, index) and rows run in
//! parallel.

use super::Sampling;
use crate::error::{Error, Result};
use crate::params::ParamError;
use crate::scenario::{build_fleet, FleetSpec};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use vesselsim_control::trial_request::{run_request, TrialKind, TrialRequest};
use vesselsim_core::error::CoreError;
use vesselsim_core::fleet::{StepConfig, VesselStatus};

/// A trial campaign's settings (`[campaign] trial = {...}`).
#[derive(Clone, Debug, PartialEq)]
pub struct TrialDef {
    /// `turn` or `zigzag`.
    pub kind: TrialKind,
    /// Rudder angle (deg; default turn 35, zig-zag 10).
    pub rudder_deg: Option<f64>,
    /// Zig-zag switching heading (deg; default the rudder angle).
    pub switch_deg: Option<f64>,
    /// Simulated time per trial (s; default `[simulation] duration`).
    pub duration: Option<f64>,
}

/// The figures of a turning circle (name, unit): the results' metric columns. `_L` figures are in
/// ship lengths (the vessel's own model length), for the IMO MSC.137(76) criteria.
pub const TURN_FIGURES: &[(&str, &str)] = &[
    ("advance", "m"),
    ("transfer", "m"),
    ("tactical_diameter", "m"),
    ("steady_diameter", "m"),
    ("t90", "s"),
    ("t180", "s"),
    ("speed_ratio", "-"),
    ("r_ss_deg_s", "deg/s"),
    ("drift_angle_deg", "deg"),
    ("advance_L", "L"),
    ("tactical_diameter_L", "L"),
];

/// The figures of a zig-zag (name, unit).
pub const ZIGZAG_FIGURES: &[(&str, &str)] = &[
    ("first_overshoot_deg", "deg"),
    ("second_overshoot_deg", "deg"),
    ("initial_turning_time", "s"),
    ("distance_to_switch", "m"),
    ("period", "s"),
    ("initial_turning_distance_L", "L"),
];

impl TrialDef {
    /// The kinds a campaign can run.
    pub const KINDS: &'static [&'static str] = &["turn", "zigzag"];

    /// The figures this trial reports (the metric columns), with units.
    pub fn figures(&self) -> &'static [(&'static str, &'static str)] {
        match self.kind {
            TrialKind::ZigZag => ZIGZAG_FIGURES,
            _ => TURN_FIGURES,
        }
    }

    fn request(&self, config: StepConfig) -> TrialRequest {
        let mut req = TrialRequest::new(self.kind);
        req.base.config = config;
        req.rudder_deg = self.rudder_deg;
        req.switch_deg = self.switch_deg;
        req.duration = self.duration;
        req
    }
}

/// One row's outcome: its figures (NaN where the trial did not reach them, e.g. no 180° turn) and
/// its status.
pub struct TrialRow {
    /// Values in the order of [`TrialDef::figures`].
    pub figures: Vec<f64>,
    /// Active, or diverged (time, reason).
    pub status: VesselStatus,
    /// Steps the trial took.
    pub steps: u64,
}

/// Run the trial on every vessel of `spec` (its `vessel_indices`), on `threads` threads (None:
/// rayon's default). An error of the trial's own settings (not of a vessel) fails the campaign;
/// setting `cancel` stops it (no new trial starts) with [`CoreError::Interrupted`].
#[allow(clippy::too_many_arguments)] // the group, its step and draws, and the run's controls
pub fn run_trials(
    def: &TrialDef,
    spec: &FleetSpec,
    config: StepConfig,
    seed: u64,
    sampling: Sampling,
    threads: Option<usize>,
    cancel: &AtomicBool,
) -> Result<Vec<TrialRow>> {
    let indices = spec.vessel_indices();
    let run = || -> Vec<Result<TrialRow>> {
        indices
            .par_iter()
            .map(|&i| {
                if cancel.load(Ordering::Relaxed) {
                    return Err(CoreError::Interrupted.into());
                }
                trial_row(def, spec, config, seed, sampling, i)
            })
            .collect()
    };
    let rows = match threads {
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(vesselsim_core::threads::check_threads("threads", t)?)
            .build()
            .map_err(|e| Error::Param(ParamError::new("threads", e.to_string())))?
            .install(run),
        None => {
            vesselsim_core::threads::check_rayon_num_threads()?;
            run()
        }
    };
    rows.into_iter().collect()
}

fn trial_row(
    def: &TrialDef,
    spec: &FleetSpec,
    config: StepConfig,
    seed: u64,
    sampling: Sampling,
    index: usize,
) -> Result<TrialRow> {
    let one = FleetSpec { indices: Some(vec![index]), controller: None, ..spec.clone() };
    let maker = |c: StepConfig| -> vesselsim_core::error::CoreResult<Box<dyn vesselsim_core::fleet::AnyFleet>> {
        build_fleet(&one, c, seed, None, sampling)
            .map_err(|e| CoreError::Parameter { key: "trial".into(), message: e.to_string() })
    };
    let nan_row = |status| TrialRow { figures: vec![f64::NAN; def.figures().len()], status, steps: 0 };
    let outcome = match run_request(&maker, &def.request(config)) {
        Ok(o) => o,
        Err(vesselsim_control::error::ControlError::Diverged { t, reason }) => {
            return Ok(nan_row(VesselStatus::Diverged { t, reason, rejected: Vec::new() }))
        }
        Err(e) => return Err(e.into()),
    };
    let report = serde_json::to_value(&outcome.report).unwrap_or_default();
    let get = |k: &str| report.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
    // the ship's own length (a dispersed `L` included), from the model the trial ran
    let length = outcome.run.as_ref().and_then(|r| r.info.length);
    let per_length = |v: f64| length.map_or(f64::NAN, |l| v / l);
    let figures = def
        .figures()
        .iter()
        .map(|(name, _)| match *name {
            "advance_L" => per_length(get("advance")),
            "tactical_diameter_L" => per_length(get("tactical_diameter")),
            "initial_turning_distance_L" => per_length(get("distance_to_switch")),
            other => get(other),
        })
        .collect();
    let steps = outcome.run.as_ref().map_or(0, |r| r.samples.len().saturating_sub(1) as u64);
    let status = match outcome.run.and_then(|r| r.diverged) {
        Some((t, reason)) => VesselStatus::Diverged { t, reason, rejected: Vec::new() },
        None => VesselStatus::Active,
    };
    Ok(TrialRow { figures, status, steps })
}
