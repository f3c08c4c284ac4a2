//! Running a scenario: build the fleets, step them in lockstep, record, summarise.

use crate::campaign::results::{Column, ColumnData, ColumnRole, ResultsTable, Statistics};
use crate::campaign::trials::{run_trials, TrialDef};
use crate::campaign::{resolve_metric, resolve_signal, MetricDef};
use crate::error::{Error, Result};
use crate::params::ParamError;
use crate::scenario::{Scenario, MAX_RECORDED_BY_DEFAULT};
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
    /// Results table path, `.parquet` or `.csv` (overrides `[results] path`).
    pub results: Option<PathBuf>,
    /// Run only these rows of the campaign (exact reruns), recording every step.
    pub only: Option<Vec<usize>>,
    /// Run part K of N (1-based) of the campaign's rows.
    pub shard: Option<(usize, usize)>,
    /// Write no MCAP log, even if the scenario's `[record] path` asks for one (shards run as
    /// tasks elsewhere: only their tables come back).
    pub no_record: bool,
    /// Called between chunks of steps (every 200 steps, or at each recording).
    pub progress: Option<&'a mut dyn FnMut(&Progress)>,
    /// Set to stop the run; it then fails with `Interrupted`, after finalising the log of what
    /// it ran (a `vesselsim.stopped` metadata record says where it stopped).
    pub cancel: Option<&'a AtomicBool>,
}

/// Where a run is, as reported to [`RunOptions::progress`].
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    /// Steps done.
    pub steps: u64,
    /// Steps of the whole run.
    pub total: u64,
    /// Vessels simulated.
    pub vessels: usize,
    /// Vessels diverged so far.
    pub diverged: usize,
    /// Wall-clock time since stepping began (s).
    pub elapsed_s: f64,
}

impl Progress {
    /// Vessel-steps per second of wall time so far.
    pub fn vessel_steps_per_s(&self) -> f64 {
        self.vessels as f64 * self.steps as f64 / self.elapsed_s.max(1e-9)
    }

    /// Estimated wall time to the end (s) at the rate so far; None before the first chunk.
    pub fn eta_s(&self) -> Option<f64> {
        (self.steps > 0).then(|| self.elapsed_s * (self.total - self.steps.min(self.total)) as f64 / self.steps as f64)
    }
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
    /// The results table written, if any.
    pub results: Option<String>,
    /// Statistics of the metrics and criteria (a campaign with metrics or a results table).
    pub statistics: Option<Statistics>,
    /// The results table itself (not serialised: write it with `results`).
    #[serde(skip)]
    pub table: Option<ResultsTable>,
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
    if let Some((k, n)) = opts.shard {
        scenario.select_shard(k, n)?;
    }
    if let Some(rows) = &opts.only {
        if opts.shard.is_some() {
            return Err(Error::Param(ParamError::new("only", "give --only or --shard, not both")));
        }
        scenario.select_rows(rows)?;
        if let Some(r) = scenario.record.as_mut() {
            r.every = 1;
        }
    }
    let mut fleets = scenario.build()?;
    let campaign = &scenario.campaign;
    let results_path = results_path_of(&scenario, &opts)?;
    if let Some(def) = &campaign.trial {
        return run_trial_campaign(&scenario, def, &fleets, &mut opts, results_path);
    }
    if !campaign.metrics.is_empty() {
        for (spec, f) in scenario.fleets.iter().zip(fleets.iter_mut()) {
            let info = f.info();
            let reference = vesselsim_core::metric::reference_of(f.controller_of(0)?);
            let metrics = campaign
                .metrics
                .iter()
                .map(|m| {
                    resolve_metric(m, &info, &reference).map_err(|e| {
                        Error::Param(ParamError::new(format!("metrics.{}", m.name), format!("{}: {e}", spec.name)))
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            f.set_metrics(metrics);
        }
    }
    let out = if opts.no_record {
        None
    } else {
        opts.out.clone().or_else(|| scenario.record.as_ref().and_then(|r| r.path.clone()))
    };
    let every = match (&scenario.record, &opts.only) {
        (_, Some(_)) => 1,
        (Some(r), None) => r.every,
        (None, None) => ((1.0 / scenario.dt).round() as u64).max(1),
    };
    let mut recorder = match &out {
        None => None,
        Some(path) => {
            let groups = record_groups(&scenario, &fleets, opts.only.is_some(), path)?;
            let mut extra = BTreeMap::new();
            extra.insert("dt".into(), scenario.dt.to_string());
            extra.insert("duration".into(), scenario.duration.to_string());
            extra.insert("integrator".into(), scenario.method.to_string());
            extra.insert("every".into(), every.to_string());
            extra.insert("source".into(), scenario.origin.clone());
            let meta = RecordMeta {
                scenario: scenario.source.clone(),
                seed: scenario.seed,
                version: crate::VERSION.into(),
                extra,
            };
            let mut options = scenario.record.as_ref().map(|r| r.options.clone()).unwrap_or_default();
            options.origin = scenario.geo_origin;
            options.start_time_ns = scenario.start_time_ns;
            Some(McapRecorder::create(path, &groups, &meta, &options, opts.overwrite)?)
        }
    };
    let total = scenario.steps();
    let never = AtomicBool::new(false);
    let cancel = opts.cancel.unwrap_or(&never);
    let start = Instant::now();
    let vessels: usize = fleets.iter().map(|f| f.len()).sum();
    let mut progress = |steps: u64, diverged: usize| {
        if let Some(p) = opts.progress.as_mut() {
            p(&Progress { steps, total, vessels, diverged, elapsed_s: start.elapsed().as_secs_f64() });
        }
    };
    let stepped = {
        let mut refs: Vec<&mut dyn AnyFleet> = fleets.iter_mut().map(|f| -> &mut dyn AnyFleet { f.as_mut() }).collect();
        run_lockstep(&mut refs, total, every, recorder.as_mut().map(|r| r as &mut dyn Recorder), &mut progress, cancel)
    };
    if let Err(CoreError::Interrupted) = stepped {
        // an interrupted run keeps a readable log of what it did, saying where it stopped
        if let (Some(r), Some(f)) = (recorder, fleets.first()) {
            r.finish_stopped(f.t(), (f.t() / scenario.dt).round() as u64, "interrupted")?;
        }
        return Err(CoreError::Interrupted.into());
    }
    stepped?;
    let messages = match recorder {
        Some(r) => r.finish()?,
        None => 0,
    };
    let wall_s = start.elapsed().as_secs_f64();
    let mut diverged = Vec::new();
    for (spec, f) in scenario.fleets.iter().zip(&fleets) {
        for (i, s) in f.statuses().into_iter().enumerate() {
            if let VesselStatus::Diverged { t, reason, .. } = s {
                diverged.push(DivergedVessel { fleet: spec.name.clone(), index: i, t, reason });
            }
        }
    }
    let (table, statistics, results) = if campaign.has_results() || results_path.is_some() {
        let table = results_table(&scenario, &fleets);
        if let Some(p) = &results_path {
            table.write(p, opts.overwrite)?;
        }
        let stats = table.statistics();
        (Some(table), Some(stats), results_path.map(|p| p.display().to_string()))
    } else {
        (None, None, None)
    };
    Ok(RunSummary {
        vessels,
        steps: total,
        t_end: total as f64 * scenario.dt,
        wall_s,
        vessel_steps_per_s: vessels as f64 * total as f64 / wall_s.max(1e-12),
        diverged,
        output: out.map(|p| p.display().to_string()),
        messages,
        results,
        statistics,
        table,
    })
}

/// Where the results table goes: `opts.results`, else `[results] path` unless a rerun or shard
/// (which write a table only where told, never over the campaign's own); checked to be a free
/// `.parquet` or `.csv` path.
fn results_path_of(scenario: &Scenario, opts: &RunOptions) -> Result<Option<PathBuf>> {
    let selected = opts.only.is_some() || opts.shard.is_some();
    let results_path = opts.results.clone().or_else(|| if selected { None } else { scenario.campaign.results.clone() });
    if let Some(p) = &results_path {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext != "parquet" && ext != "csv" {
            return Err(Error::Param(ParamError::new(
                "results",
                format!("'{}': give a .parquet or .csv path", p.display()),
            )));
        }
        if p.exists() && !opts.overwrite {
            return Err(CoreError::OutputExists { path: p.display().to_string() }.into());
        }
    }
    Ok(results_path)
}

/// Which vessels a log records: a rerun (`only`) records every vessel it runs; otherwise the rows
/// `[record] vessels`/`first` chose, or all of them up to [`MAX_RECORDED_BY_DEFAULT`]. Topics are
/// labelled with each vessel's index in its group.
fn record_groups(
    scenario: &Scenario,
    fleets: &[Box<dyn AnyFleet>],
    rerun: bool,
    path: &std::path::Path,
) -> Result<Vec<RecordGroup>> {
    let chosen = if rerun { None } else { scenario.record.as_ref().and_then(|r| r.vessels.as_ref()) };
    let built: usize = fleets.iter().map(|f| f.len()).sum();
    if chosen.is_none() && !rerun && built > MAX_RECORDED_BY_DEFAULT {
        return Err(Error::Param(ParamError::new(
            "record",
            format!(
                "{built} vessels would be recorded to {}; choose them with [record] vessels = [...] or \
                 first = N (all are recorded by default up to {MAX_RECORDED_BY_DEFAULT})",
                path.display()
            ),
        )));
    }
    Ok(scenario
        .fleets
        .iter()
        .zip(fleets)
        .map(|(spec, f)| {
            let (mut rows, mut labels) = (Vec::new(), Vec::new());
            for (k, i) in spec.vessel_indices().into_iter().enumerate() {
                if chosen.is_none_or(|c| c.binary_search(&(spec.row_offset + i)).is_ok()) {
                    rows.push(k);
                    labels.push(i);
                }
            }
            RecordGroup { name: spec.name.clone(), info: f.info(), rows, labels }
        })
        .collect())
}

/// The unit of metric `m` on a model: the signal's (deg for `_deg`, per second for `_rate`),
/// s for the time reductions, unit·s for the integral.
fn metric_unit(m: &MetricDef, info: &vesselsim_core::vessel::VesselInfo) -> String {
    use vesselsim_core::metric::{Reduce, SignalSource};
    let base = match resolve_signal(&m.signal, info) {
        Ok((src, scale, rate)) => {
            let u = if scale != 1.0 {
                "deg".to_string()
            } else {
                match src {
                    SignalSource::State(k) => info.states[k].unit.to_string(),
                    SignalSource::Input(k) => info.inputs[k].unit.to_string(),
                    SignalSource::Eta(k) | SignalSource::Nu(k) if k >= 3 => {
                        if matches!(src, SignalSource::Eta(_)) { "rad" } else { "rad/s" }.to_string()
                    }
                    SignalSource::Eta(_) | SignalSource::CrossTrackError | SignalSource::PositionError => "m".into(),
                    SignalSource::DistanceTo(_) => "m".into(),
                    SignalSource::Nu(_) | SignalSource::Speed => "m/s".into(),
                    SignalSource::HeadingError => "rad".into(),
                }
            };
            if rate {
                format!("{u}/s")
            } else {
                u
            }
        }
        Err(_) => String::new(),
    };
    match m.reduce {
        Reduce::TimeAbove | Reduce::FirstTimeAbove | Reduce::LastTimeAbove => "s".into(),
        Reduce::Integral => format!("{base}*s"),
        _ => base,
    }
}

/// One group's outcome for the results table: metric columns (name, unit, one value per vessel)
/// and each vessel's status.
pub struct GroupOutcome {
    /// The metric columns.
    pub metrics: Vec<(String, String, Vec<f64>)>,
    /// Per vessel.
    pub statuses: Vec<VesselStatus>,
}

/// One row per vessel: fleet, index, the drawn samples, the metrics, the criteria (a diverged
/// vessel's criteria read false), status, diverged_t, diverged_reason.
pub fn results_table(scenario: &Scenario, fleets: &[Box<dyn AnyFleet>]) -> ResultsTable {
    let campaign = &scenario.campaign;
    let mut values = Vec::new();
    let outcomes: Vec<GroupOutcome> = fleets
        .iter()
        .map(|f| {
            let n = f.len();
            let info = f.info();
            f.metric_values_into(&mut values);
            let nm = campaign.metrics.len();
            let metrics = campaign
                .metrics
                .iter()
                .enumerate()
                .map(|(j, m)| (m.name.clone(), metric_unit(m, &info), (0..n).map(|i| values[i * nm + j]).collect()))
                .collect();
            GroupOutcome { metrics, statuses: f.statuses() }
        })
        .collect();
    table_of(scenario, outcomes)
}

/// The results table of groups' outcomes (in the order of `scenario.fleets`).
pub fn table_of(scenario: &Scenario, outcomes: Vec<GroupOutcome>) -> ResultsTable {
    let campaign = &scenario.campaign;
    let mut table = ResultsTable::default();
    for (g, (spec, out)) in scenario.fleets.iter().zip(outcomes).enumerate() {
        let n = out.statuses.len();
        let col = |name: &str, unit: &str, role, data| Column { name: name.into(), unit: unit.into(), role, data };
        let mut t = ResultsTable { columns: Vec::new() };
        t.columns.push(col("fleet", "", ColumnRole::Id, ColumnData::Str(vec![spec.name.clone(); n])));
        t.columns.push(col(
            "index",
            "",
            ColumnRole::Id,
            ColumnData::U64(spec.vessel_indices().iter().map(|&i| i as u64).collect()),
        ));
        for (d, v) in spec.dispersions.iter().zip(scenario.samples(g)) {
            t.columns.push(col(&d.key, &d.unit, ColumnRole::Sample, ColumnData::F64(v)));
        }
        // every vessel's metrics as the criteria's variables, filled once per vessel
        let mut pass = vec![Vec::with_capacity(n); campaign.criteria.len()];
        let mut vars = std::collections::BTreeMap::new();
        for i in 0..n {
            for (name, _, v) in &out.metrics {
                vars.insert(name.as_str(), v[i]);
            }
            let active = matches!(out.statuses[i], VesselStatus::Active);
            for (c, p) in campaign.criteria.iter().zip(pass.iter_mut()) {
                p.push(active && c.expr.holds(&vars));
            }
        }
        drop(vars);
        for (name, unit, v) in out.metrics {
            t.columns.push(col(&name, &unit, ColumnRole::Metric, ColumnData::F64(v)));
        }
        for (c, p) in campaign.criteria.iter().zip(pass) {
            t.columns.push(col(&c.name, "", ColumnRole::Criterion, ColumnData::Bool(p)));
        }
        let (mut st, mut dt, mut why) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        for s in &out.statuses {
            match s {
                VesselStatus::Active => {
                    st.push("ok".to_string());
                    dt.push(f64::NAN);
                    why.push(String::new());
                }
                VesselStatus::Diverged { t, reason, .. } => {
                    st.push("diverged".to_string());
                    dt.push(*t);
                    why.push(reason.clone());
                }
            }
        }
        t.columns.push(col("status", "", ColumnRole::Status, ColumnData::Str(st)));
        t.columns.push(col("diverged_t", "s", ColumnRole::Status, ColumnData::F64(dt)));
        t.columns.push(col("diverged_reason", "", ColumnRole::Status, ColumnData::Str(why)));
        if g == 0 {
            table = t;
        } else {
            table.append(&t);
        }
    }
    table
}

/// A campaign of manoeuvring trials (`[campaign] trial`): each vessel's trial, its figures as
/// the metrics; no MCAP log (rerun a case with `vesselsim trial`).
fn run_trial_campaign(
    scenario: &Scenario,
    def: &TrialDef,
    fleets: &[Box<dyn AnyFleet>],
    opts: &mut RunOptions,
    results_path: Option<PathBuf>,
) -> Result<RunSummary> {
    let out = if opts.no_record {
        None
    } else {
        opts.out.clone().or_else(|| scenario.record.as_ref().and_then(|r| r.path.clone()))
    };
    if let Some(p) = out {
        return Err(Error::Param(ParamError::new(
            "record",
            format!(
                "{}: a trial campaign writes no MCAP log; give none (rerun a case with `vesselsim trial`)",
                p.display()
            ),
        )));
    }
    let never = AtomicBool::new(false);
    let cancel = opts.cancel.unwrap_or(&never);
    let start = Instant::now();
    let config = vesselsim_core::fleet::StepConfig { dt: scenario.dt, method: scenario.method };
    // the trial lasts `[simulation] duration` unless it says otherwise
    let def = TrialDef { duration: def.duration.or(Some(scenario.duration)), ..def.clone() };
    let mut outcomes = Vec::with_capacity(scenario.fleets.len());
    let mut steps = 0;
    for spec in &scenario.fleets {
        let rows = run_trials(&def, spec, config, scenario.seed, scenario.campaign.sampling, scenario.threads, cancel)?;
        steps = steps.max(rows.iter().map(|r| r.steps).max().unwrap_or(0));
        let metrics = def
            .figures()
            .iter()
            .enumerate()
            .map(|(k, (name, unit))| (name.to_string(), unit.to_string(), rows.iter().map(|r| r.figures[k]).collect()))
            .collect();
        outcomes.push(GroupOutcome { metrics, statuses: rows.into_iter().map(|r| r.status).collect() });
    }
    let wall_s = start.elapsed().as_secs_f64();
    let vessels: usize = fleets.iter().map(|f| f.len()).sum();
    let mut diverged = Vec::new();
    for (spec, out) in scenario.fleets.iter().zip(&outcomes) {
        for (i, s) in spec.vessel_indices().into_iter().zip(&out.statuses) {
            if let VesselStatus::Diverged { t, reason, .. } = s {
                diverged.push(DivergedVessel { fleet: spec.name.clone(), index: i, t: *t, reason: reason.clone() });
            }
        }
    }
    // one report, at the end (the trials run in parallel, not in lockstep)
    if let Some(p) = opts.progress.as_mut() {
        p(&Progress { steps, total: steps, vessels, diverged: diverged.len(), elapsed_s: wall_s });
    }
    let table = table_of(scenario, outcomes);
    if let Some(p) = &results_path {
        table.write(p, opts.overwrite)?;
    }
    let statistics = Some(table.statistics());
    Ok(RunSummary {
        vessels,
        steps,
        t_end: steps as f64 * scenario.dt,
        wall_s,
        vessel_steps_per_s: vessels as f64 * steps as f64 / wall_s.max(1e-12),
        diverged,
        output: None,
        messages: 0,
        results: results_path.map(|p| p.display().to_string()),
        statistics,
        table: Some(table),
    })
}
