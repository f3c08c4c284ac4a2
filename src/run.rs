//! Running a scenario: build the fleets, step them in lockstep, record, summarise.

use crate::error::Result;
use crate::scenario::Scenario;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use vesselsim_core::error::CoreError;
use vesselsim_core::fleet::{run_lockstep, AnyFleet, VesselStatus};
use vesselsim_core::recorder::{McapRecorder, RecordGroup, RecordMeta, Recorder};

/// How to run a scenario (overrides of the file, and hooks).
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Output MCAP path (overrides `[record] path`).
    pub out: Option<PathBuf>,
    /// Replace an existing output file.
    pub overwrite: bool,
    /// Worker threads (overrides `[simulation] threads`).
    pub threads: Option<usize>,
    /// Seed (overrides `[simulation] seed`).
    pub seed: Option<u64>,
    /// Called with (steps done, total steps) between chunks.
    pub progress: Option<&'a mut dyn FnMut(u64, u64)>,
    /// Set to stop the run; it then fails with `Interrupted` and writes no output file.
    pub cancel: Option<&'a AtomicBool>,
}

/// A diverged vessel in a summary.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DivergedVessel {
    /// Fleet group name.
    pub fleet: String,
    /// Index in the group.
    pub index: usize,
    /// Time (s).
    pub t: f64,
    /// Why.
    pub reason: String,
}

/// What a run did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunSummary {
    /// Vessels simulated.
    pub vessels: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time at the end (s).
    pub t_end: f64,
    /// Wall-clock time (s).
    pub wall_s: f64,
    /// Vessel-steps per second of wall time.
    pub vessel_steps_per_s: f64,
    /// Diverged vessels.
    pub diverged: Vec<DivergedVessel>,
    /// The MCAP written, if any.
    pub output: Option<String>,
    /// Messages written to it.
    pub messages: u64,
}

/// Run `scenario` with `opts`.
pub fn run_scenario(scenario: &Scenario, mut opts: RunOptions) -> Result<RunSummary> {
    let mut scenario = scenario.clone();
    if let Some(s) = opts.seed {
        scenario.seed = s;
    }
    if let Some(t) = opts.threads {
        if t == 0 {
            return Err(CoreError::OutOfRange { name: "threads".into(), value: 0.0, allowed: ">= 1".into() }.into());
        }
        scenario.threads = Some(t);
    }
    let mut fleets = scenario.build()?;
    let out = opts.out.clone().or_else(|| scenario.record.as_ref().and_then(|r| r.path.clone()));
    let every =
        scenario.record.as_ref().map(|r| r.every).unwrap_or_else(|| ((1.0 / scenario.dt).round() as u64).max(1));
    let mut recorder = match &out {
        None => None,
        Some(path) => {
            let groups: Vec<RecordGroup> = scenario
                .fleets
                .iter()
                .zip(&fleets)
                .map(|(spec, f)| RecordGroup { name: spec.name.clone(), info: f.info(), n: f.len() })
                .collect();
            let mut extra = BTreeMap::new();
            extra.insert("dt".into(), scenario.dt.to_string());
            extra.insert("duration".into(), scenario.duration.to_string());
            extra.insert("integrator".into(), scenario.method.to_string());
            extra.insert("every".into(), every.to_string());
            extra.insert("origin".into(), scenario.origin.clone());
            let meta = RecordMeta {
                scenario: scenario.source.clone(),
                seed: scenario.seed,
                version: crate::VERSION.into(),
                extra,
            };
            Some(McapRecorder::create(path, &groups, &meta, opts.overwrite)?)
        }
    };
    let total = scenario.steps();
    let never = AtomicBool::new(false);
    let cancel = opts.cancel.unwrap_or(&never);
    let start = Instant::now();
    let mut progress = |done: u64| {
        if let Some(p) = opts.progress.as_mut() {
            p(done, total);
        }
    };
    {
        let mut refs: Vec<&mut dyn AnyFleet> = fleets.iter_mut().map(|f| -> &mut dyn AnyFleet { f.as_mut() }).collect();
        run_lockstep(
            &mut refs,
            total,
            every,
            recorder.as_mut().map(|r| r as &mut dyn Recorder),
            &mut progress,
            cancel,
        )?;
    }
    let messages = match recorder {
        Some(r) => r.finish()?,
        None => 0,
    };
    let wall_s = start.elapsed().as_secs_f64();
    let vessels: usize = fleets.iter().map(|f| f.len()).sum();
    let mut diverged = Vec::new();
    for (spec, f) in scenario.fleets.iter().zip(&fleets) {
        for (i, s) in f.statuses().into_iter().enumerate() {
            if let VesselStatus::Diverged { t, reason, .. } = s {
                diverged.push(DivergedVessel { fleet: spec.name.clone(), index: i, t, reason });
            }
        }
    }
    Ok(RunSummary {
        vessels,
        steps: total,
        t_end: total as f64 * scenario.dt,
        wall_s,
        vessel_steps_per_s: vessels as f64 * total as f64 / wall_s.max(1e-12),
        diverged,
        output: out.map(|p| p.display().to_string()),
        messages,
    })
}
