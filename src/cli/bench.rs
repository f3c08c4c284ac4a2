//! `vesselsim bench`: throughput of a model, a disturbed fleet or a scenario's fleets.

use super::parse_params;
use crate::error::Error;
use crate::params::ParamMap;
use crate::registry;
use crate::scenario::Scenario;
use std::path::Path;
use std::time::Instant;
use vesselsim_core::fleet::StepConfig;
use vesselsim_core::integrator::Method;

/// Result of a throughput measurement.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchResult {
    /// Model (a scenario: its file).
    pub vessel: String,
    /// Fleet size.
    pub vessels: usize,
    /// Steps.
    pub steps: u64,
    /// Threads used.
    pub threads: usize,
    /// Integrator.
    pub integrator: String,
    /// Step (s).
    pub dt: f64,
    /// Disturbances on every vessel (registry names).
    pub disturbances: Vec<String>,
    /// The instruction-set path of the lane code: `baseline`, `avx2`, `avx512`.
    pub simd: String,
    /// Vessels were stepped in SIMD lanes (the model has a lane form and `--no-lanes` was not
    /// given); otherwise vessel by vessel.
    pub lanes: bool,
    /// Wall time (s).
    pub wall_s: f64,
    /// Throughput.
    pub vessel_steps_per_s: f64,
    /// Inverse throughput (ns).
    pub ns_per_vessel_step: f64,
    /// Each vessel had its own copy of the model.
    pub per_vessel: bool,
}

/// What [`measure_disturbed`] measures: `vessels` of `vessel` stepped `steps` times with
/// `method` at `dt` on `threads`, every vessel its own model copy with `per_vessel`.
#[derive(Clone, Copy, Debug)]
pub struct BenchSpec<'a> {
    /// Model name.
    pub vessel: &'a str,
    /// Fleet size.
    pub vessels: usize,
    /// Steps timed.
    pub steps: u64,
    /// Worker threads (None: rayon's default).
    pub threads: Option<usize>,
    /// Integrator.
    pub method: Method,
    /// Step (s).
    pub dt: f64,
    /// Every vessel its own model copy.
    pub per_vessel: bool,
    /// Step in SIMD lanes where the model has a lane form (false: vessel by vessel).
    pub lanes: bool,
}

/// Step `vessels` of `vessel` for `steps` steps with a constant 10 deg rudder (no controller,
/// no disturbance) and time it; with `per_vessel` every vessel has its own copy of the model.
pub fn measure(
    vessel: &str,
    vessels: usize,
    steps: u64,
    threads: Option<usize>,
    method: Method,
    dt: f64,
    per_vessel: bool,
) -> Result<BenchResult, Error> {
    measure_disturbed(&BenchSpec { vessel, vessels, steps, threads, method, dt, per_vessel, lanes: true }, &[])
}

/// `KIND` or `KIND:KEY=VALUE,...` as a disturbance (checked by building it).
pub fn parse_disturbance(text: &str) -> Result<(String, ParamMap), Error> {
    let (kind, rest) = text.split_once(':').unwrap_or((text, ""));
    let pairs: Vec<String> = rest.split(',').filter(|p| !p.trim().is_empty()).map(|p| p.trim().to_string()).collect();
    let params = parse_params(&pairs)?;
    registry::checked_disturbance(kind, &params).map_err(|e| {
        Error::Param(crate::params::ParamError::new(format!("--disturbance {kind}.{}", e.key), e.message))
    })?;
    Ok((kind.to_string(), params))
}

/// As [`measure`], with `disturbances` (kind, parameters) on every vessel: each vessel draws its
/// own realisation (one untimed warm-up step draws them), or one for all with `shared = true`.
pub fn measure_disturbed(spec: &BenchSpec, disturbances: &[(String, ParamMap)]) -> Result<BenchResult, Error> {
    let BenchSpec { vessel, vessels, steps, threads, method, dt, per_vessel, lanes } = *spec;
    if vessels == 0 || steps == 0 {
        return Err(Error::Param(crate::params::ParamError::new("vessels/steps", "must be >= 1")));
    }
    let factory = registry::model(vessel, &ParamMap::new())?;
    let mut fleet = factory.fleet(vessels, StepConfig { dt, method }, 0)?;
    fleet.set_threads(threads)?;
    fleet.set_lanes(lanes);
    if per_vessel {
        // every vessel its own copy: the first scalar parameter set to its own value, per vessel
        let decls = fleet.param_decls();
        let k = decls.iter().position(|d| d.shape == vesselsim_core::params::ParamShape::Scalar && !d.optional);
        if let Some(k) = k {
            let values = fleet.param_values(k);
            fleet.set_param_element(decls[k].name, &values)?;
        }
    }
    for (j, (kind, p)) in disturbances.iter().enumerate() {
        let d = registry::group_disturbance(kind, p, 0, 0, j as u64)?;
        for i in 0..vessels {
            fleet.add_disturbance(i, d.boxed_clone())?;
        }
    }
    // the nominal commands (a tanker keeps its shaft speed) with 10 deg of rudder
    let info = fleet.info();
    let mut u = info.nominal_input.clone();
    if let Some(r) = info.rudder {
        u[r.command] = 10.0 * crate::params::DEG;
    }
    fleet.set_inputs(&u)?;
    fleet.step(1); // warm-up: thread pool, page faults, each vessel's realisation
    let start = Instant::now();
    fleet.step(steps);
    let wall_s = start.elapsed().as_secs_f64();
    let vs = vessels as f64 * steps as f64;
    let used = threads.unwrap_or_else(rayon::current_num_threads);
    Ok(BenchResult {
        vessel: vessel.into(),
        vessels,
        steps,
        threads: used,
        integrator: method.to_string(),
        dt,
        disturbances: disturbances.iter().map(|(k, _)| k.clone()).collect(),
        simd: vesselsim_core::lanes::simd_level().name().to_string(),
        lanes: fleet.in_lanes(),
        wall_s,
        vessel_steps_per_s: vs / wall_s,
        ns_per_vessel_step: wall_s * 1e9 / vs,
        per_vessel: fleet.is_per_vessel(),
    })
}

/// Step every fleet of the scenario at `path` for `steps` steps (default: its duration) with its
/// controllers and disturbances, recording nothing, and time it (after one warm-up step).
pub fn measure_scenario(path: &Path, steps: Option<u64>, threads: Option<usize>) -> Result<BenchResult, Error> {
    let sc = Scenario::from_file(path)?;
    let steps = steps.unwrap_or_else(|| sc.steps());
    if steps == 0 {
        return Err(Error::Param(crate::params::ParamError::new("steps", "must be >= 1")));
    }
    let mut fleets = sc.build()?;
    let threads = threads.or(sc.threads);
    for f in fleets.iter_mut() {
        f.set_threads(threads)?;
        f.step(1);
    }
    let start = Instant::now();
    for f in fleets.iter_mut() {
        f.step(steps);
    }
    let wall_s = start.elapsed().as_secs_f64();
    let vessels: usize = fleets.iter().map(|f| f.len()).sum();
    let vs = vessels as f64 * steps as f64;
    let mut kinds: Vec<String> = sc.fleets.iter().flat_map(|f| f.disturbances.iter().map(|(k, _)| k.clone())).collect();
    kinds.dedup();
    let mut names: Vec<String> = sc.fleets.iter().map(|f| f.vessel.clone()).collect();
    names.dedup();
    Ok(BenchResult {
        vessel: format!("{} ({})", path.display(), names.join(", ")),
        vessels,
        steps,
        threads: threads.unwrap_or_else(rayon::current_num_threads),
        integrator: sc.method.to_string(),
        dt: sc.dt,
        disturbances: kinds,
        simd: vesselsim_core::lanes::simd_level().name().to_string(),
        lanes: fleets.iter().all(|f| f.in_lanes()),
        wall_s,
        vessel_steps_per_s: vs / wall_s,
        ns_per_vessel_step: wall_s * 1e9 / vs,
        per_vessel: false,
    })
}
