//! Scenario files (TOML): what to simulate, validated with errors that name the file, line and key.
//!
//! ```toml
//! [simulation]
//! dt = 0.1              # s, fixed step
//! duration = 600.0      # s
//! integrator = "rk4"    # euler | ab2 | heun | rk4
//! seed = 1              # per-vessel RNG streams derive from (seed, group, vessel index)
//! threads = 2           # optional; default: RAYON_NUM_THREADS or all cores
//! origin = { lat = 63.446827, lon = 10.421906 }   # deg, where NED's origin is on the map (default)
//! start_time = 2025-01-01T00:00:00Z               # the log time of t = 0 (default)
//!
//! [[fleet]]
//! vessel = "mariner"
//! count = 100
//! params = { u0 = 7.7175 }                 # model parameters by name (`vesselsim list`); a list of
//!                                          # `count` numbers gives a scalar parameter per vessel
//! initial = { psi_deg = 0.0 }              # state overrides by name (`<name>_deg` for angles)
//! inputs = { n_c_rpm = 70.0 }              # held commands no controller drives (default: the
//!                                          # model's nominal actuators, e.g. the tanker's 80 rpm)
//! disperse = { psi_deg = 90.0 }            # uniform ± spread per vessel, from the seed; or
//!                                          # "params.Nr" = { normal_relative = 0.1 } (any target,
//!                                          # see `crate::campaign`)
//! controller = { type = "heading_pid", heading_deg = 45.0, omega_n = 0.05, zeta = 1.0 }
//! disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]
//! # sea = { hs = 0.3, tp = 2.0, gamma = 3.3, seed = 1 }   # a JONSWAP head sea for the `ses`,
//! #   whose waves are parameters (`wave_amplitudes`, `wave_phases`); seed: default the simulation's
//!
//! [record]
//! path = "out.mcap"   # optional; the CLI's -o wins
//! every = 10          # record every 10th step
//! first = 10          # or vessels = [0, 5, 4711]: the campaign rows recorded (default: all, up
//!                     # to 1000 vessels; a larger campaign must choose)
//! encoding = "protobuf"   # or "json" (tf, pose and state only)
//! topics = ["tf", "scene", "locations", "states", "track"]   # the default; also "pose",
//!                     # "poses", and per vessel "location", "state" (one topic each)
//! precision = "float"     # the default; or "double" (exact values, about twice the size)
//! ```
//!
//! A Monte Carlo campaign adds `[campaign]`, `[[metrics]]`, `[[criteria]]` and `[results]`
//! (see [`crate::campaign`]).

mod campaign;
mod key_path;
mod record;
mod sea;

pub use record::RecordSpec;
use record::RecordToml;

use crate::campaign::{CampaignSpec, Dispersion, Target};
use crate::error::{Error, Result};
use crate::params::{ParamError, ParamMap, ParamValue, DEG};
use crate::registry;
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;
use vesselsim_core::fleet::{AnyFleet, StepConfig};
use vesselsim_core::integrator::Method;
use vesselsim_core::metric::Reference;
use vesselsim_core::recorder::{GeoOrigin, DEFAULT_ORIGIN};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileToml {
    simulation: Spanned<SimulationToml>,
    #[serde(default)]
    fleet: Vec<Spanned<FleetToml>>,
    record: Option<Spanned<RecordToml>>,
    campaign: Option<Spanned<campaign::CampaignToml>>,
    #[serde(default)]
    metrics: Vec<Spanned<campaign::MetricToml>>,
    #[serde(default)]
    criteria: Vec<Spanned<campaign::CriterionToml>>,
    results: Option<Spanned<campaign::ResultsToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulationToml {
    dt: Spanned<f64>,
    duration: Spanned<f64>,
    integrator: Option<Spanned<String>>,
    seed: Option<Spanned<i64>>,
    threads: Option<Spanned<i64>>,
    origin: Option<Spanned<record::OriginToml>>,
    start_time: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FleetToml {
    name: Option<Spanned<String>>,
    vessel: Spanned<String>,
    count: Option<Spanned<i64>>,
    params: Option<Spanned<toml::Table>>,
    initial: Option<Spanned<toml::Table>>,
    inputs: Option<Spanned<toml::Table>>,
    // not Spanned: toml 0.8 cannot give a span to a table with a quoted dotted key defined by
    // a header (`[fleet.disperse."params.Nr"]`); lines are found from the fleet's position
    disperse: Option<toml::Table>,
    controller: Option<Spanned<toml::Table>>,
    #[serde(default)]
    disturbances: Vec<Spanned<toml::Table>>,
    sea: Option<Spanned<sea::SeaToml>>,
}

/// A `[[fleet]]` entry, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct FleetSpec {
    /// Topic prefix in logs (default: the vessel name, made unique).
    pub name: String,
    /// Registry model name.
    pub vessel: String,
    /// Number of vessels.
    pub count: usize,
    /// Model parameters (a list of `count` numbers for a scalar parameter: one per vessel).
    pub params: ParamMap,
    /// State overrides: (state index, value in SI).
    pub initial: Vec<(usize, f64)>,
    /// Held-command overrides: (input index, value in SI).
    pub inputs: Vec<(usize, f64)>,
    /// What is dispersed, and how (in the order written).
    pub dispersions: Vec<Dispersion>,
    /// Controller kind and parameters.
    pub controller: Option<(String, ParamMap)>,
    /// Disturbances: kind and parameters.
    pub disturbances: Vec<(String, ParamMap)>,
    /// The references the controller provides (for the metrics' derived signals).
    pub reference: Reference,
    /// Its position among the file's fleets: the group of its RNG streams and draws.
    pub group: usize,
    /// The vessels of the group to build (global indices, ascending); None: all `count`.
    pub indices: Option<Vec<usize>>,
    /// The campaign row of its vessel 0 (the counts of the fleets before it).
    pub row_offset: usize,
}

impl FleetSpec {
    /// The global indices of the vessels built.
    pub fn vessel_indices(&self) -> Vec<usize> {
        self.indices.clone().unwrap_or_else(|| (0..self.count).collect())
    }
}

/// A log records at most this many vessels unless `[record] vessels` or `first` chooses them:
/// never 10^6 vessels by accident.
pub const MAX_RECORDED_BY_DEFAULT: usize = 1000;

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Where it came from (file name, `<dict>`, `<demo>`).
    pub origin: String,
    /// The TOML text (stored in logs).
    pub source: String,
    /// Step (s).
    pub dt: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Integrator.
    pub method: Method,
    /// Seed.
    pub seed: u64,
    /// Worker threads (None: rayon's default, `RAYON_NUM_THREADS` or all cores).
    pub threads: Option<usize>,
    /// Fleet groups.
    pub fleets: Vec<FleetSpec>,
    /// Recording, if requested.
    pub record: Option<RecordSpec>,
    /// Geographic origin of the NED frame (`[simulation] origin = { lat, lon }`, deg).
    pub geo_origin: GeoOrigin,
    /// Log time of t = 0, ns since the Unix epoch (`[simulation] start_time`).
    pub start_time_ns: u64,
    /// Sampling plan, metrics, criteria and results table.
    pub campaign: CampaignSpec,
}

/// The built-in demo: 100 Mariners with initial headings dispersed ±90 deg, a heading autopilot
/// to 45 deg and a 0.5 m/s current towards the east, for 600 s.
pub const DEMO_SCENARIO: &str = r#"# vesselsim built-in demo
[simulation]
dt = 0.1
duration = 600.0
integrator = "rk4"
seed = 1

[[fleet]]
vessel = "mariner"
count = 100
disperse = { psi_deg = 90.0, y = 2000.0, x = 2000.0 }
controller = { type = "heading_pid", heading_deg = 45.0, omega_n = 0.05, zeta = 1.0 }
disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]

[record]
every = 10
"#;

/// Most cases a grid may have.
pub const MAX_GRID_CASES: usize = 100_000_000;

/// Most steps a scenario may run (duration / dt).
pub const MAX_STEPS: f64 = 1e9;

/// Largest fleet a scenario may ask for.
pub const MAX_VESSELS: i64 = 10_000_000;

struct Ctx<'a> {
    file: &'a str,
    src: &'a str,
}

impl Ctx<'_> {
    fn line_of(&self, offset: usize) -> usize {
        self.src[..offset.min(self.src.len())].matches('\n').count() + 1
    }

    fn err(&self, span: Range<usize>, key: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Scenario {
            file: self.file.into(),
            // a dict's errors name keys only: its TOML rendering's lines mean nothing to its author
            line: (self.file != "<dict>").then(|| self.line_of(span.start)),
            key: key.into(),
            message: message.into(),
        }
    }

    /// The line of `key` inside a table spanning `span` (the table's line if not found).
    fn key_line(&self, span: &Range<usize>, key: &str) -> usize {
        let end = span.end.min(self.src.len());
        let text = &self.src[span.start.min(end)..end];
        let mut offset = 0;
        for piece in text.split_inclusive('\n') {
            let mut rest = piece;
            while let Some(pos) = rest.find(key) {
                // a bare key, or a quoted one ("params.Nr" = ...)
                let quoted = rest[..pos].ends_with('"') && rest[pos + key.len()..].starts_with('"');
                let (start, end) = if quoted { (pos - 1, pos + key.len() + 1) } else { (pos, pos + key.len()) };
                let before = rest[..start].chars().last();
                let after = rest[end..].trim_start();
                let starts = before.is_none_or(|c| c == '{' || c == ',' || c.is_whitespace());
                if starts && after.starts_with('=') {
                    return self.line_of(span.start + offset);
                }
                rest = &rest[pos + key.len()..];
            }
            offset += piece.len();
        }
        self.line_of(span.start)
    }

    fn param_err(&self, span: &Range<usize>, prefix: &str, e: ParamError) -> Error {
        Error::Scenario {
            file: self.file.into(),
            line: Some(self.key_line(span, &e.key)).filter(|_| self.file != "<dict>"),
            key: format!("{prefix}.{}", e.key),
            message: e.message,
        }
    }

    fn table_to_params(&self, t: &Spanned<toml::Table>, prefix: &str, skip: &[&str]) -> Result<ParamMap> {
        let span = t.span();
        let mut out = ParamMap::new();
        for (k, v) in t.get_ref() {
            if skip.contains(&k.as_str()) {
                continue;
            }
            let value = match v {
                toml::Value::Float(f) => ParamValue::Number(*f),
                toml::Value::Integer(i) => ParamValue::Number(*i as f64),
                toml::Value::Boolean(b) => ParamValue::Bool(*b),
                toml::Value::String(s) => ParamValue::Text(s.clone()),
                toml::Value::Array(a) => {
                    let mut nums = Vec::with_capacity(a.len());
                    for x in a {
                        match x {
                            toml::Value::Float(f) => nums.push(*f),
                            toml::Value::Integer(i) => nums.push(*i as f64),
                            _ => {
                                return Err(self.param_err(
                                    &span,
                                    prefix,
                                    ParamError::new(k.clone(), "expected a list of numbers"),
                                ))
                            }
                        }
                    }
                    ParamValue::List(nums)
                }
                other => {
                    return Err(self.param_err(
                        &span,
                        prefix,
                        ParamError::new(k.clone(), format!("unsupported value type {}", other.type_str())),
                    ))
                }
            };
            out.insert(k.clone(), value);
        }
        Ok(out)
    }
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario {
            file: path.display().to_string(),
            line: None,
            key: "-".into(),
            message: format!("cannot read: {e}"),
        })?;
        Scenario::from_toml_str(&text, &path.display().to_string())
    }

    /// The built-in demo scenario (its text is a constant; `demo_parses` tests it).
    pub fn demo() -> Result<Scenario> {
        Scenario::from_toml_str(DEMO_SCENARIO, "<demo>")
    }

    /// Parse and validate TOML text; `origin` names it in errors.
    pub fn from_toml_str(src: &str, origin: &str) -> Result<Scenario> {
        let ctx = Ctx { file: origin, src };
        let file: FileToml = toml::from_str(src).map_err(|e| {
            let line = e.span().filter(|_| origin != "<dict>").map(|s| ctx.line_of(s.start));
            // the parser reports a position: name the key there (`fleet[0].controller.omega_n`)
            let key = e.span().and_then(|s| key_path::key_at(src, s.start)).unwrap_or_else(|| "-".into());
            let mut message = e.message().trim().to_string();
            if message.is_empty() {
                message = if e.span().is_some_and(|s| s.start >= src.trim_end().len()) {
                    "the text ends where a value or table was expected (is the file cut off?)".into()
                } else {
                    "invalid TOML here".into()
                };
            }
            Error::Scenario { file: origin.into(), line, key, message }
        })?;
        let sim = file.simulation.get_ref();
        let dt = *sim.dt.get_ref();
        if !(dt > 0.0 && dt <= 10.0) {
            return Err(ctx.err(sim.dt.span(), "simulation.dt", format!("value {dt} out of range (0, 10] s")));
        }
        let duration = *sim.duration.get_ref();
        if !(duration >= dt && duration <= 1e8) {
            return Err(ctx.err(
                sim.duration.span(),
                "simulation.duration",
                format!("value {duration} out of range [dt = {dt}, 1e8] s"),
            ));
        }
        let steps = duration / dt;
        if steps > MAX_STEPS {
            return Err(ctx.err(
                sim.dt.span(),
                "simulation.dt",
                format!("value {dt:e} s makes {steps:.3e} steps of the {duration} s run: at most {MAX_STEPS:e}"),
            ));
        }
        if (steps - steps.round()).abs() > 1e-6 * steps.max(1.0) {
            return Err(ctx.err(
                sim.duration.span(),
                "simulation.duration",
                format!("value {duration} is not a whole number of steps of dt = {dt} s"),
            ));
        }
        let method = match &sim.integrator {
            None => Method::Rk4,
            Some(s) => s.get_ref().parse::<Method>().map_err(|m| ctx.err(s.span(), "simulation.integrator", m))?,
        };
        let seed = match &sim.seed {
            None => 0,
            Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
            Some(s) => return Err(ctx.err(s.span(), "simulation.seed", format!("value {} must be >= 0", s.get_ref()))),
        };
        let threads = match &sim.threads {
            None => None,
            Some(s) => {
                let max = vesselsim_core::threads::max_threads();
                let n = *s.get_ref();
                if !(1..=max as i64).contains(&n) {
                    return Err(ctx.err(
                        s.span(),
                        "simulation.threads",
                        format!("value {n} out of range [1, {max}] (4 per logical CPU of this machine, at least 8)"),
                    ));
                }
                Some(n as usize)
            }
        };
        if file.fleet.is_empty() {
            return Err(Error::Scenario {
                file: origin.into(),
                line: None,
                key: "fleet".into(),
                message: "at least one [[fleet]] is required".into(),
            });
        }
        let mut fleets = Vec::with_capacity(file.fleet.len());
        for (g, f) in file.fleet.iter().enumerate() {
            let mut spec = parse_fleet(&ctx, g, f, &fleets, seed)?;
            spec.row_offset = fleets.iter().map(|f: &FleetSpec| f.count).sum();
            fleets.push(spec);
        }
        let rows: usize = fleets.iter().map(|f| f.count).sum();
        let record = match &file.record {
            None => None,
            Some(r) => Some(record::parse_record(&ctx, r, rows)?),
        };
        let geo_origin = match &sim.origin {
            None => DEFAULT_ORIGIN,
            Some(o) => record::parse_origin(&ctx, o)?,
        };
        let start_time_ns = record::parse_start_time(&ctx, sim.start_time.as_ref())?;
        let campaign = campaign::parse_campaign(
            &ctx,
            file.campaign.as_ref(),
            &file.metrics,
            &file.criteria,
            file.results.as_ref(),
            &fleets,
        )?;
        Ok(Scenario {
            origin: origin.into(),
            source: src.into(),
            dt,
            duration,
            method,
            seed,
            threads,
            fleets,
            record,
            geo_origin,
            start_time_ns,
            campaign,
        })
    }

    /// Number of steps, duration / dt.
    pub fn steps(&self) -> u64 {
        (self.duration / self.dt).round() as u64
    }

    /// Total number of vessels.
    pub fn vessels(&self) -> usize {
        self.fleets.iter().map(|f| f.count).sum()
    }

    /// Build every fleet group, with initial states, dispersion, controllers and disturbances.
    pub fn build(&self) -> Result<Vec<Box<dyn AnyFleet>>> {
        let config = StepConfig { dt: self.dt, method: self.method };
        let mut out = Vec::with_capacity(self.fleets.len());
        let ctx = Ctx { file: &self.origin, src: &self.source };
        for spec in &self.fleets {
            let fleet =
                build_fleet(spec, config, self.seed, self.threads, self.campaign.sampling).map_err(|e| match e {
                    // a drawn value the model refuses: name the file and the dispersion's line
                    Error::Param(pe) if pe.key.contains(".disperse.") => {
                        let target = pe.key.split_once(".disperse.").map(|x| x.1).unwrap_or("");
                        Error::Scenario {
                            file: self.origin.clone(),
                            line: Some(ctx.key_line(&(0..self.source.len()), target)).filter(|_| ctx.file != "<dict>"),
                            key: pe.key,
                            message: pe.message,
                        }
                    }
                    other => other,
                })?;
            out.push(fleet);
        }
        Ok(out)
    }

    /// The drawn values of the dispersions of `self.fleets[g]`: one row per dispersion (in the
    /// key's unit), one column per vessel built. Deterministic in (seed, group, key, vessel
    /// index, plan): a selection draws what the whole campaign drew for those vessels.
    pub fn samples(&self, g: usize) -> Vec<Vec<f64>> {
        samples_of(&self.fleets[g], self.seed, self.campaign.sampling)
    }

    /// Number of rows of the whole campaign (every vessel of every fleet, as written).
    pub fn rows(&self) -> usize {
        self.fleets.iter().map(|f| f.count).sum()
    }

    /// Keep only `rows` of the campaign (fleets in order, then index): each is simulated
    /// exactly as in the whole campaign. Fleets left with no vessel are dropped.
    pub fn select_rows(&mut self, rows: &[usize]) -> Result<()> {
        let total = self.rows();
        if let Some(bad) = rows.iter().find(|r| **r >= total) {
            return Err(Error::Param(ParamError::new(
                "only",
                format!("row {bad} out of range 0..{}", total.max(1) - 1),
            )));
        }
        let mut rows = rows.to_vec();
        rows.sort_unstable();
        rows.dedup();
        let mut start = 0;
        for f in self.fleets.iter_mut() {
            let own: Vec<usize> =
                rows.iter().filter(|r| (start..start + f.count).contains(*r)).map(|r| r - start).collect();
            start += f.count;
            f.indices = Some(own);
        }
        self.fleets.retain(|f| f.indices.as_ref().is_some_and(|i| !i.is_empty()));
        Ok(())
    }

    /// Keep the `k`-th (1-based) of `n` contiguous parts of the campaign's rows.
    pub fn select_shard(&mut self, k: usize, n: usize) -> Result<()> {
        if n == 0 || k == 0 || k > n {
            return Err(Error::Param(ParamError::new("shard", format!("{k}/{n}: need 1 <= K <= N"))));
        }
        let total = self.rows();
        let (a, b) = ((k - 1) * total / n, k * total / n);
        let rows: Vec<usize> = (a..b).collect();
        self.select_rows(&rows)
    }
}

fn samples_of(spec: &FleetSpec, seed: u64, sampling: crate::campaign::Sampling) -> Vec<Vec<f64>> {
    let targets: Vec<_> = spec.dispersions.iter().map(|d| (d.key.clone(), d.dist.clone(), d.base)).collect();
    let full = crate::campaign::distribution::draw_group(&targets, sampling, seed, spec.group as u64, spec.count);
    match &spec.indices {
        None => full,
        Some(idx) => full.iter().map(|row| idx.iter().map(|&i| row[i]).collect()).collect(),
    }
}

/// Build one fleet group from its spec: the model (shared, or per vessel where `params` gives a
/// list per vessel), the RNG streams of group `group`, initial states with dispersion drawn
/// from the dispersion streams, held commands, and the controller and disturbances — each built
/// once for the group and cloned per vessel. A controller's default gains are designed on the
/// group's nominal model (its shared parameters), not on each vessel's: the autopilot of a
/// robustness study is the one designed for the nominal ship.
pub fn build_fleet(
    spec: &FleetSpec,
    config: StepConfig,
    seed: u64,
    threads: Option<usize>,
    sampling: crate::campaign::Sampling,
) -> Result<Box<dyn AnyFleet>> {
    let group = spec.group;
    let idx = spec.vessel_indices();
    let n = idx.len();
    let (shared, per_vessel) = registry::split_per_vessel(&spec.vessel, &spec.params, spec.count)?;
    let per_vessel: Vec<registry::PerVessel> = per_vessel
        .into_iter()
        .map(|p| registry::PerVessel {
            values: idx.iter().flat_map(|&i| p.values[i * p.width..(i + 1) * p.width].iter().copied()).collect(),
            ..p
        })
        .collect();
    let factory = registry::model(&spec.vessel, &shared)?;
    let mut fleet = factory.fleet_with(n, config, seed, &per_vessel)?;
    fleet.set_rng_streams(seed, group as u64, idx.first().copied().unwrap_or(0) as u64);
    for (i, &g) in idx.iter().enumerate() {
        fleet.set_vessel_stream(i, g as u64)?;
    }
    fleet.set_threads(threads)?;
    let samples = samples_of(spec, seed, sampling);
    let prefix = format!("fleet[{group}].disperse");
    let drawn = |d: &Dispersion, value: f64, i: usize, e: String| {
        Error::Param(ParamError::new(format!("{prefix}.{}", d.key), format!("vessel {i} drew {value}: {e}")))
    };
    // every dispersed parameter at once: each vessel's model is built once
    let params: Vec<(&Dispersion, &str, &Vec<f64>, Vec<f64>)> = spec
        .dispersions
        .iter()
        .zip(&samples)
        .filter_map(|(d, values)| match &d.target {
            Target::Param(element, scale) => {
                Some((d, element.as_str(), values, values.iter().map(|v| v * scale).collect()))
            }
            _ => None,
        })
        .collect();
    if !params.is_empty() {
        let elements: Vec<(&str, &[f64])> = params.iter().map(|(_, e, _, si)| (*e, si.as_slice())).collect();
        if let Err(e) = fleet.set_param_elements(&elements) {
            // name the first vessel and dispersion whose value the model refuses
            for (i, _) in idx.iter().enumerate() {
                let mut probe = factory.fleet(1, config, seed)?;
                for (d, element, values, si) in &params {
                    if let Err(e) = probe.set_param_element(element, &si[i..=i]) {
                        return Err(drawn(d, values[i], i, e.to_string()));
                    }
                }
            }
            return Err(Error::Core(e));
        }
    }
    // each vessel's row: the file's overrides, then its drawn values
    let fill = |rows: &mut [f64], width: usize, fixed: &[(usize, f64)], pick: fn(&Target) -> Option<(usize, f64)>| {
        for (i, row) in rows.chunks_exact_mut(width).enumerate() {
            for &(k, v) in fixed {
                row[k] = v;
            }
            for (d, values) in spec.dispersions.iter().zip(&samples) {
                if let Some((k, scale)) = pick(&d.target) {
                    row[k] = values[i] * scale;
                }
            }
        }
    };
    let nx = fleet.nx();
    let mut x = vec![0.0; n * nx];
    fleet.states_into(&mut x)?;
    fill(&mut x, nx, &spec.initial, |t| match *t {
        Target::Initial(k, scale) => Some((k, scale)),
        _ => None,
    });
    fleet.set_states(&x).map_err(|e| Error::Param(ParamError::new(prefix.clone(), e.to_string())))?;
    let inputs_dispersed = spec.dispersions.iter().any(|d| matches!(d.target, Target::Input(..)));
    if !spec.inputs.is_empty() || inputs_dispersed {
        let nu = fleet.n_inputs();
        let mut u = vec![0.0; n * nu];
        fleet.inputs_into(&mut u)?;
        fill(&mut u, nu, &spec.inputs, |t| match *t {
            Target::Input(k, scale) => Some((k, scale)),
            _ => None,
        });
        fleet.set_inputs(&u)?;
    }
    // controller and disturbances: one built for the group and cloned, unless dispersed, then
    // one per vessel from its own parameters
    let keys_of = |pick: &dyn Fn(&Target) -> Option<String>| -> Vec<(String, &Dispersion, &Vec<f64>)> {
        spec.dispersions.iter().zip(&samples).filter_map(|(d, v)| pick(&d.target).map(|k| (k, d, v))).collect()
    };
    let map_for = |base: &ParamMap, keys: &[(String, &Dispersion, &Vec<f64>)], i: usize| {
        let mut p = base.clone();
        for (k, _, v) in keys {
            p.insert(k.clone(), ParamValue::Number(v[i]));
        }
        p
    };
    if let Some((kind, p)) = &spec.controller {
        let nominal = factory.fleet(1, config, seed)?;
        let ctx = registry::VesselContext::of(nominal.as_ref());
        let keys = keys_of(&|t| match t {
            Target::Controller(k) => Some(k.clone()),
            _ => None,
        });
        let shared = if keys.is_empty() { Some(registry::controller(kind, p, &ctx)?) } else { None };
        for i in 0..n {
            let c = match &shared {
                Some(c) => c.boxed_clone(),
                None => registry::controller(kind, &map_for(p, &keys, i), &ctx).map_err(|e| {
                    let k = keys.iter().find(|k| k.0 == e.key).unwrap_or(&keys[0]);
                    drawn(k.1, k.2[i], i, e.message)
                })?,
            };
            fleet.set_controller(i, Some(c))?;
        }
    }
    for (j, (kind, p)) in spec.disturbances.iter().enumerate() {
        let keys = keys_of(&|t| match t {
            Target::Disturbance(jj, k) if *jj == j => Some(k.clone()),
            _ => None,
        });
        if registry::is_shared(p)? && !keys.is_empty() {
            return Err(Error::Param(ParamError::new(
                format!("{prefix}.disturbances.{j}.{}", keys[0].0),
                "shared = true draws one sea for the whole group: its parameters cannot be dispersed per vessel",
            )));
        }
        let shared = if keys.is_empty() {
            Some(registry::group_disturbance(kind, p, seed, group as u64, j as u64)?)
        } else {
            None
        };
        for i in 0..n {
            let d = match &shared {
                Some(d) => d.boxed_clone(),
                None => registry::disturbance(kind, &map_for(p, &keys, i)).map_err(|e| {
                    let k = keys.iter().find(|k| k.0 == e.key).unwrap_or(&keys[0]);
                    drawn(k.1, k.2[i], i, e.message)
                })?,
            };
            fleet.add_disturbance(i, d)?;
        }
    }
    Ok(fleet)
}

/// Overrides of named signals (`<name>_deg` for angles) from a table: (index, SI value).
fn overrides(
    ctx: &Ctx,
    t: &Spanned<toml::Table>,
    prefix: &str,
    signals: &[vesselsim_core::vessel::Signal],
    what: &str,
) -> Result<Vec<(usize, f64)>> {
    let p = ctx.table_to_params(t, prefix, &[])?;
    let mut out = Vec::new();
    for (k, v) in &p {
        let Some((idx, scale)) = signal_named(signals, k) else {
            let mut names: Vec<String> = signals.iter().map(|s| s.name.to_string()).collect();
            names.extend(signals.iter().filter(|s| s.unit == "rad").map(|s| format!("{}_deg", s.name)));
            return Err(ctx.param_err(
                &t.span(),
                prefix,
                ParamError::new(k.clone(), format!("unknown {what}; allowed: {}", names.join(", "))),
            ));
        };
        match v {
            ParamValue::Number(x) if x.is_finite() && x.abs() <= 1e12 => out.push((idx, x * scale)),
            other => {
                return Err(ctx.param_err(
                    &t.span(),
                    prefix,
                    ParamError::new(k.clone(), format!("expected a finite number, found {other}")),
                ))
            }
        }
    }
    Ok(out)
}

/// The signal called `name` (`<angle>_deg` for degrees): (index, key unit → SI factor).
fn signal_named(signals: &[vesselsim_core::vessel::Signal], name: &str) -> Option<(usize, f64)> {
    let (stem, scale) = match name.strip_suffix("_deg") {
        Some(base) if signals.iter().any(|s| s.name == base && s.unit == "rad") => (base, DEG),
        _ => (name, 1.0),
    };
    signals.iter().position(|s| s.name == stem).map(|k| (k, scale))
}

fn state_overrides(
    ctx: &Ctx,
    t: &Spanned<toml::Table>,
    prefix: &str,
    info: &vesselsim_core::vessel::VesselInfo,
) -> Result<Vec<(usize, f64)>> {
    overrides(ctx, t, prefix, &info.states, "state")
}

fn parse_fleet(
    ctx: &Ctx,
    g: usize,
    f: &Spanned<FleetToml>,
    previous: &[FleetSpec],
    simulation_seed: u64,
) -> Result<FleetSpec> {
    let prefix = format!("fleet[{g}]");
    let fl = f.get_ref();
    let vessel = fl.vessel.get_ref().clone();
    let mut params = match &fl.params {
        None => ParamMap::new(),
        Some(t) => ctx.table_to_params(t, &format!("{prefix}.params"), &[])?,
    };
    if let Some(sea) = &fl.sea {
        params.extend(sea::parse_sea(ctx, &prefix, &vessel, sea, &params, simulation_seed)?);
    }
    let count = match &fl.count {
        None => 1,
        Some(c) if (1..=MAX_VESSELS).contains(c.get_ref()) => *c.get_ref() as usize,
        Some(c) => {
            return Err(ctx.err(
                c.span(),
                format!("{prefix}.count"),
                format!("value {} out of range [1, {MAX_VESSELS}]", c.get_ref()),
            ))
        }
    };
    let params_span = fl.params.as_ref().map(|p| p.span()).unwrap_or(f.span());
    let param_err = |e: ParamError| match e.key.as_str() {
        "vessel" => ctx.err(fl.vessel.span(), format!("{prefix}.vessel"), e.message),
        _ => ctx.param_err(&params_span, &format!("{prefix}.params"), e),
    };
    let (shared, per_vessel) = registry::split_per_vessel(&vessel, &params, count).map_err(param_err)?;
    let factory = registry::model(&vessel, &shared).map_err(param_err)?;
    if !per_vessel.is_empty() {
        // every vessel's parameter set must make a model
        factory.fleet_with(count, StepConfig::default(), 0, &per_vessel).map_err(|e| match e {
            vesselsim_core::error::CoreError::Parameter { key, message } => param_err(ParamError::new(key, message)),
            other => ctx.err(params_span.clone(), format!("{prefix}.params"), other.to_string()),
        })?;
    }
    let info = factory.info();
    let name = match &fl.name {
        Some(n) => {
            let s = n.get_ref();
            if s.is_empty() || !s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return Err(ctx.err(
                    n.span(),
                    format!("{prefix}.name"),
                    "must be non-empty, letters, digits, '_' or '-'",
                ));
            }
            if previous.iter().any(|p| &p.name == s) {
                return Err(ctx.err(n.span(), format!("{prefix}.name"), format!("'{s}' is used by another fleet")));
            }
            s.clone()
        }
        None => {
            let mut s = vessel.clone();
            let mut k = 1;
            while previous.iter().any(|p| p.name == s) {
                s = format!("{vessel}{k}");
                k += 1;
            }
            s
        }
    };
    let inputs = match &fl.inputs {
        None => vec![],
        Some(t) => overrides(ctx, t, &format!("{prefix}.inputs"), &info.inputs, "input")?,
    };
    let initial = match &fl.initial {
        None => vec![],
        Some(t) => state_overrides(ctx, t, &format!("{prefix}.initial"), &info)?,
    };
    if let Some(t) = &fl.initial {
        // the overridden initial state must be inside the model's domain
        let mut probe = factory.fleet(1, StepConfig::default(), 0)?;
        let mut x = vec![0.0; probe.nx()];
        probe.states_into(&mut x)?;
        for &(k, v) in &initial {
            x[k] = v;
        }
        probe.set_states(&x).map_err(|e| ctx.err(t.span(), format!("{prefix}.initial"), e.to_string()))?;
    }
    let typed = |t: &Spanned<toml::Table>, what: &str| -> Result<(String, ParamMap)> {
        let kind = match t.get_ref().get("type") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(_) => return Err(ctx.param_err(&t.span(), what, ParamError::new("type", "expected a string"))),
            None => return Err(ctx.err(t.span(), format!("{what}.type"), "required key is missing")),
        };
        Ok((kind, ctx.table_to_params(t, what, &["type"])?))
    };
    // the controller is built once on the nominal model: to check it, and for its references
    let (controller, reference) = match &fl.controller {
        None => (None, Reference::default()),
        Some(t) => {
            let what = format!("{prefix}.controller");
            let (kind, p) = typed(t, &what)?;
            let probe = factory.fleet(1, StepConfig::default(), 0)?;
            let c = registry::controller(&kind, &p, &registry::VesselContext::of(probe.as_ref()))
                .map_err(|e| ctx.param_err(&t.span(), &what, e))?;
            (Some((kind, p)), c.reference())
        }
    };
    let mut disturbances = Vec::new();
    for (j, t) in fl.disturbances.iter().enumerate() {
        let what = format!("{prefix}.disturbances[{j}]");
        let (kind, p) = typed(t, &what)?;
        registry::checked_disturbance(&kind, &p).map_err(|e| ctx.param_err(&t.span(), &what, e))?;
        disturbances.push((kind, p));
    }
    let mut spec = FleetSpec {
        name,
        vessel,
        count,
        params,
        initial,
        inputs,
        dispersions: Vec::new(),
        controller,
        disturbances,
        reference,
        group: g,
        indices: None,
        row_offset: 0,
    };
    if let Some(t) = &fl.disperse {
        let span = f.span().start..ctx.src.len();
        spec.dispersions =
            campaign::parse_disperse(ctx, &format!("{prefix}.disperse"), t, span.clone(), factory.as_ref(), &spec)?;
        // a grid runs its full factorial: count is the number of cells (or omitted)
        let grid: Vec<usize> = spec
            .dispersions
            .iter()
            .filter_map(|d| match &d.dist {
                crate::campaign::Distribution::Grid { values } => Some(values.len()),
                _ => None,
            })
            .collect();
        if !grid.is_empty() {
            let cells = grid.iter().try_fold(1usize, |a, b| a.checked_mul(*b)).unwrap_or(usize::MAX);
            if cells > MAX_GRID_CASES {
                let first =
                    spec.dispersions.iter().find(|d| matches!(d.dist, crate::campaign::Distribution::Grid { .. }));
                return Err(Error::Scenario {
                    file: ctx.file.into(),
                    line: Some(ctx.key_line(&span, first.map(|d| d.key.as_str()).unwrap_or("disperse")))
                        .filter(|_| ctx.file != "<dict>"),
                    key: format!("{prefix}.disperse"),
                    message: format!("a grid of {cells} cases; at most {MAX_GRID_CASES}"),
                });
            }
            match &fl.count {
                None => spec.count = cells,
                Some(c) if *c.get_ref() as usize == cells => {}
                Some(c) => {
                    return Err(ctx.err(
                        c.span(),
                        format!("{prefix}.count"),
                        format!("the grid has {cells} cells: give count = {cells} or omit it, found {}", c.get_ref()),
                    ))
                }
            }
        }
    }
    Ok(spec)
}

#[cfg(test)]
mod tests;
