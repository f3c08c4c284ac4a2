//! `vesselsim._native`: the pyo3 extension module. It only translates between Python and the
//! umbrella crate's API; the Python package `vesselsim` wraps and documents it.

mod convert;
mod env;
mod errors;
mod fleet;
mod mcap_io;
mod trial;

use crate::convert::{info_dict, params_from_dict};
use crate::errors::{exception_types, scenario_error, PyVsError, VesselsimError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use vesselsim::run::{run_scenario, RunOptions, RunSummary};
use vesselsim::{registry, Scenario};

/// Names of the models.
#[pyfunction]
fn vessels() -> Vec<&'static str> {
    registry::model_names()
}

/// Description of model `name` (with parameters `params`).
#[pyfunction]
#[pyo3(signature = (name, params=None))]
fn describe<'py>(py: Python<'py>, name: &str, params: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyDict>> {
    let p = params_from_dict(params)?;
    let f = registry::model(name, &p).map_err(PyVsError::from)?;
    info_dict(py, &f.info())
}

/// Build disturbance `kind` from `params` and drop it: a ValueError names a bad key or value.
#[pyfunction]
#[pyo3(signature = (kind, params=None))]
fn check_disturbance(kind: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    let p = params_from_dict(params)?;
    registry::disturbance(kind, &p).map_err(PyVsError::from)?;
    Ok(())
}

/// The registry (models, controllers, disturbances with parameters) as JSON text.
#[pyfunction]
fn catalogue_json() -> String {
    registry::catalogue().to_string()
}

fn summary_dict<'py>(py: Python<'py>, s: &RunSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("vessels", s.vessels)?;
    d.set_item("steps", s.steps)?;
    d.set_item("t_end", s.t_end)?;
    d.set_item("wall_s", s.wall_s)?;
    d.set_item("vessel_steps_per_s", s.vessel_steps_per_s)?;
    let div: Vec<(String, usize, f64, String)> =
        s.diverged.iter().map(|v| (v.fleet.clone(), v.index, v.t, v.reason.clone())).collect();
    d.set_item("diverged", div)?;
    d.set_item("diverged_count", s.diverged.len())?;
    d.set_item("output", s.output.clone())?;
    d.set_item("messages", s.messages)?;
    d.set_item("results_path", s.results.clone())?;
    let stats = s.statistics.as_ref().map(|st| serde_json::to_string(st).unwrap_or_default());
    d.set_item("statistics_json", stats)?;
    match &s.table {
        None => d.set_item("table", py.None())?,
        Some(t) => {
            use vesselsim::campaign::results::ColumnData;
            let cols = PyDict::new(py);
            for c in &t.columns {
                match &c.data {
                    ColumnData::F64(v) => cols.set_item(&c.name, numpy::PyArray1::from_slice(py, v))?,
                    ColumnData::U64(v) => cols.set_item(&c.name, numpy::PyArray1::from_slice(py, v))?,
                    ColumnData::Bool(v) => cols.set_item(&c.name, numpy::PyArray1::from_slice(py, v))?,
                    ColumnData::Str(v) => cols.set_item(&c.name, v.clone())?,
                }
            }
            d.set_item("table", cols)?;
            let units = PyDict::new(py);
            for c in &t.columns {
                units.set_item(&c.name, &c.unit)?;
            }
            d.set_item("units", units)?;
            let roles = PyDict::new(py);
            for c in &t.columns {
                roles
                    .set_item(&c.name, serde_json::to_value(c.role).ok().and_then(|v| v.as_str().map(String::from)))?;
            }
            d.set_item("roles", roles)?;
        }
    }
    Ok(d)
}

/// The Python run functions' keyword arguments (the options of [`RunOptions`] without hooks).
struct RunArgs {
    out: Option<PathBuf>,
    overwrite: bool,
    threads: Option<usize>,
    seed: Option<u64>,
    results: Option<PathBuf>,
    only: Option<Vec<usize>>,
    shard: Option<(usize, usize)>,
    record: bool,
}

fn run_checked<'py>(py: Python<'py>, sc: Scenario, args: RunArgs) -> PyResult<Bound<'py, PyDict>> {
    let RunArgs { out, overwrite, threads, seed, results, only, shard, record } = args;
    let cancel = AtomicBool::new(false);
    let mut pending: Option<PyErr> = None;
    let result = {
        let pending = &mut pending;
        let cancel = &cancel;
        py.detach(move || {
            let mut progress = |_: &vesselsim::run::Progress| {
                if pending.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        *pending = Some(e);
                        cancel.store(true, Ordering::Relaxed);
                    }
                }
            };
            run_scenario(
                &sc,
                RunOptions {
                    out,
                    overwrite,
                    threads,
                    seed,
                    results,
                    only,
                    shard,
                    no_record: !record,
                    progress: Some(&mut progress),
                    cancel: Some(cancel),
                },
            )
        })
    };
    if let Some(e) = pending {
        return Err(e);
    }
    let summary = result.map_err(PyVsError::from)?;
    summary_dict(py, &summary)
}

/// Run the scenario file at `path`.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the Python keyword signature
#[pyo3(signature = (path, out=None, overwrite=false, threads=None, seed=None, results=None, only=None, shard=None, record=true))]
fn run_scenario_file<'py>(
    py: Python<'py>,
    path: PathBuf,
    out: Option<PathBuf>,
    overwrite: bool,
    threads: Option<usize>,
    seed: Option<u64>,
    results: Option<PathBuf>,
    only: Option<Vec<usize>>,
    shard: Option<(usize, usize)>,
    record: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = Scenario::from_file(&path).map_err(PyVsError::from)?;
    run_checked(py, sc, RunArgs { out, overwrite, threads, seed, results, only, shard, record })
}

/// Run a scenario given as TOML text (`origin` names it in errors).
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the Python keyword signature
#[pyo3(signature = (text, origin="<dict>", out=None, overwrite=false, threads=None, seed=None, results=None, only=None, shard=None, record=true))]
fn run_scenario_text<'py>(
    py: Python<'py>,
    text: &str,
    origin: &str,
    out: Option<PathBuf>,
    overwrite: bool,
    threads: Option<usize>,
    seed: Option<u64>,
    results: Option<PathBuf>,
    only: Option<Vec<usize>>,
    shard: Option<(usize, usize)>,
    record: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = Scenario::from_toml_str(text, origin).map_err(PyVsError::from)?;
    run_checked(py, sc, RunArgs { out, overwrite, threads, seed, results, only, shard, record })
}

/// Validate a scenario given as TOML text and return its number of campaign rows (vessels over
/// all fleets), the unit a shard or an `only` selection counts in.
#[pyfunction]
#[pyo3(signature = (text, origin="<dict>"))]
fn scenario_rows(text: &str, origin: &str) -> PyResult<usize> {
    Ok(Scenario::from_toml_str(text, origin).map_err(PyVsError::from)?.rows())
}

/// The exact two-sided `level` (Clopper–Pearson) interval of a binomial probability from `k`
/// events in `n` trials.
#[pyfunction]
fn clopper_pearson(k: u64, n: u64, level: f64) -> PyResult<(f64, f64)> {
    if k > n || !(level > 0.0 && level < 1.0) {
        return Err(crate::errors::param_error(format!(
            "clopper_pearson: need k <= n and 0 < level < 1, found k = {k}, n = {n}, level = {level}"
        )));
    }
    Ok(vesselsim::campaign::results::clopper_pearson(k, n, level))
}

/// Convert a scenario given as JSON text (from a Python dict) to TOML text.
#[pyfunction]
fn scenario_json_to_toml(json: &str) -> PyResult<String> {
    let v: serde_json::Value = serde_json::from_str(json).map_err(|e| scenario_error(format!("<dict>: {e}")))?;
    let t = toml::Value::try_from(v).map_err(|e| scenario_error(format!("<dict>: {e}")))?;
    toml::to_string(&t).map_err(|e| scenario_error(format!("<dict>: {e}")))
}

/// The built-in demo scenario's TOML text.
#[pyfunction]
fn demo_scenario() -> &'static str {
    vesselsim::scenario::DEMO_SCENARIO
}

/// Run the `vesselsim` command line with `argv` (argv[0] is the program name); returns the exit code.
#[pyfunction]
fn cli_main(py: Python<'_>, argv: Vec<String>) -> i32 {
    py.detach(|| vesselsim::cli::main_with_args(argv))
}

/// Throughput measurement as `vesselsim bench --json` gives it.
#[pyfunction]
#[pyo3(signature = (vessel="mariner", vessels=10_000, steps=1_000, threads=None, integrator="rk4", dt=0.1))]
#[pyo3(name = "bench")]
fn bench_fleet(
    py: Python<'_>,
    vessel: &str,
    vessels: usize,
    steps: u64,
    threads: Option<usize>,
    integrator: &str,
    dt: f64,
) -> PyResult<String> {
    let method = integrator.parse().map_err(|m: String| crate::errors::param_error(format!("integrator: {m}")))?;
    let r = py
        .detach(|| vesselsim::cli::measure(vessel, vessels, steps, threads, method, dt, false))
        .map_err(PyVsError::from)?;
    Ok(serde_json::to_string(&r).unwrap_or_default())
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", vesselsim::VERSION)?;
    m.add("VesselsimError", py.get_type::<VesselsimError>())?;
    let (scenario, parameter) = exception_types(py)?;
    m.add("ScenarioError", scenario)?;
    m.add("ParameterError", parameter)?;
    m.add_class::<fleet::PyFleet>()?;
    m.add_function(wrap_pyfunction!(fleet::_fleet_from_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(vessels, m)?)?;
    m.add_function(wrap_pyfunction!(describe, m)?)?;
    m.add_function(wrap_pyfunction!(catalogue_json, m)?)?;
    m.add_function(wrap_pyfunction!(check_disturbance, m)?)?;
    m.add_function(wrap_pyfunction!(trial::run_trial, m)?)?;
    m.add_function(wrap_pyfunction!(trial::identify_nomoto, m)?)?;
    m.add_function(wrap_pyfunction!(mcap_io::read_mcap, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenario_file, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenario_text, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_json_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(clopper_pearson, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_rows, m)?)?;
    m.add_function(wrap_pyfunction!(demo_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(bench_fleet, m)?)?;
    m.add_function(wrap_pyfunction!(env::pierson_moskowitz_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(env::modified_pm_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(env::jonswap_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(env::jonswap_moment, m)?)?;
    m.add_function(wrap_pyfunction!(env::torsethaugen_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(env::wave_number, m)?)?;
    m.add_function(wrap_pyfunction!(env::fetch_limited_jonswap_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(env::fetch_limited_sea_state, m)?)?;
    m.add_function(wrap_pyfunction!(env::dnv_period_ratios, m)?)?;
    m.add_function(wrap_pyfunction!(env::isherwood_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(env::blendermann_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(env::gust_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(env::froude_krylov_box, m)?)?;
    m.add_function(wrap_pyfunction!(env::wave_filter, m)?)?;
    m.add_function(wrap_pyfunction!(env::wave_filter_lambda, m)?)?;
    m.add_function(wrap_pyfunction!(env::ses_head_sea, m)?)?;
    Ok(())
}
