//! `vesselsim._native.run_trial`: manoeuvring trials (turn, zig-zag, IMO) for Python.

use crate::convert::params_from_dict;
use crate::errors::{param_error, PyVsError};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vesselsim::core::fleet::StepConfig;
use vesselsim::core::integrator::Method;
use vesselsim::trial::{report_json, TrialKind, TrialModel, TrialRequest};

fn numbers(d: Option<&Bound<'_, PyDict>>, what: &str) -> PyResult<Vec<(String, f64)>> {
    let mut out = Vec::new();
    if let Some(d) = d {
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| param_error(format!("{what}: names must be strings")))?;
            let x: f64 = v.extract().map_err(|_| param_error(format!("{what}.{key}: expected a number")))?;
            out.push((key, x));
        }
    }
    Ok(out)
}

/// Run trial `kind` ("turn", "zigzag", "stop", "pullout", "spiral", "imo"); returns (metrics as JSON text, the trajectory as a
/// dict of arrays or None for "imo").
#[pyfunction]
#[pyo3(signature = (kind, vessel="mariner", rudder_deg=None, switch_deg=None, duration=None, dt=0.1,
                    integrator="rk4", params=None, initial=None, inputs=None, length=None, shaft=None,
                    u_stop=None, release_time=None, release_rudder_deg=None, angles_deg=None, hold=None))]
#[allow(clippy::too_many_arguments)]
pub fn run_trial<'py>(
    py: Python<'py>,
    kind: &str,
    vessel: &str,
    rudder_deg: Option<f64>,
    switch_deg: Option<f64>,
    duration: Option<f64>,
    dt: f64,
    integrator: &str,
    params: Option<&Bound<'py, PyDict>>,
    initial: Option<&Bound<'py, PyDict>>,
    inputs: Option<&Bound<'py, PyDict>>,
    length: Option<f64>,
    shaft: Option<f64>,
    u_stop: Option<f64>,
    release_time: Option<f64>,
    release_rudder_deg: Option<f64>,
    angles_deg: Option<Vec<f64>>,
    hold: Option<f64>,
) -> PyResult<(String, Option<Bound<'py, PyDict>>)> {
    let method: Method = integrator.parse().map_err(|m: String| param_error(format!("integrator: {m}")))?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(param_error(format!("dt = {dt}: must be > 0")));
    }
    let kind: TrialKind = kind.parse().map_err(|e: vesselsim::control::ControlError| param_error(e.to_string()))?;
    let model = TrialModel::new(vessel, &params_from_dict(params)?).map_err(PyVsError::from)?;
    let mut base = TrialRequest::new(kind).base;
    base.config = StepConfig { dt, method };
    base.initial = numbers(initial, "initial")?;
    base.inputs = numbers(inputs, "inputs")?;
    let req = TrialRequest {
        kind,
        base,
        rudder_deg,
        switch_deg,
        duration,
        length,
        shaft,
        u_stop,
        release_time,
        release_rudder_deg,
        angles_deg,
        hold,
    };
    let outcome = py.detach(|| model.run(&req)).map_err(PyVsError::from)?;
    let json = serde_json::to_string(&report_json(vessel, &req, &outcome.report))
        .map_err(|e| param_error(format!("internal: {e}")))?;
    let Some(run) = outcome.run else { return Ok((json, None)) };
    let d = PyDict::new(py);
    let s = &run.samples;
    let col = |f: fn(&vesselsim::control::manoeuvres::TrialSample) -> f64| PyArray1::from_iter(py, s.iter().map(f));
    d.set_item("t", col(|p| p.t))?;
    d.set_item("x", col(|p| p.x))?;
    d.set_item("y", col(|p| p.y))?;
    d.set_item("psi", col(|p| p.psi))?;
    d.set_item("u", col(|p| p.u))?;
    d.set_item("v", col(|p| p.v))?;
    d.set_item("r", col(|p| p.r))?;
    d.set_item("rudder_command", col(|p| p.rudder_command))?;
    d.set_item("rudder", col(|p| p.rudder))?;
    Ok((json, Some(d)))
}

fn slice<'a>(a: &'a numpy::PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| param_error(format!("{name}: array must be contiguous")))
}

/// Nomoto K, T (and the bias) identified from data (control.md §12.9): "discrete" (least squares
/// on r_{k+1} = a r_k + b δ_k + c, equally spaced samples), "continuous" (ṙ by central
/// differences) or "step" (Levenberg–Marquardt on r = K δ_R (1 − e^{−t/T}), `delta` holding the
/// one step δ_R). Returns (k, t, delta0, abc or None).
#[pyfunction]
#[pyo3(signature = (t, r, delta, method="discrete", start=(0.1, 1.0)))]
#[allow(clippy::type_complexity)]
pub fn identify_nomoto(
    t: numpy::PyReadonlyArray1<'_, f64>,
    r: numpy::PyReadonlyArray1<'_, f64>,
    delta: numpy::PyReadonlyArray1<'_, f64>,
    method: &str,
    start: (f64, f64),
) -> PyResult<(f64, f64, f64, Option<[f64; 3]>)> {
    use vesselsim::control::manoeuvres::{nomoto_continuous, nomoto_discrete, nomoto_step, TrialSample};
    let (t, r, d) = (slice(&t, "t")?, slice(&r, "r")?, slice(&delta, "delta")?);
    let fit = match method {
        "step" => {
            let [dr] = d else { return Err(param_error("delta: give the one rudder step for method 'step'")) };
            nomoto_step(t, r, *dr, start.0, start.1)
        }
        "discrete" | "continuous" => {
            if t.len() != r.len() || t.len() != d.len() {
                return Err(param_error(format!("t, r, delta: lengths {}, {}, {} differ", t.len(), r.len(), d.len())));
            }
            if t.iter().chain(r).chain(d).any(|v| !v.is_finite()) {
                return Err(param_error("t, r, delta must be finite"));
            }
            if method == "discrete" && t.len() > 2 {
                let h = t[1] - t[0];
                if h.is_nan() || h <= 0.0 || t.windows(2).any(|w| ((w[1] - w[0]) - h).abs() > 1e-9 * h.max(1.0)) {
                    return Err(param_error("t: method 'discrete' needs equally spaced, increasing times"));
                }
            }
            let s: Vec<TrialSample> = (0..t.len())
                .map(|i| TrialSample { t: t[i], r: r[i], rudder: d[i], rudder_command: d[i], ..Default::default() })
                .collect();
            if method == "discrete" {
                nomoto_discrete(&s)
            } else {
                nomoto_continuous(&s)
            }
        }
        other => return Err(param_error(format!("method '{other}': allowed 'discrete', 'continuous', 'step'"))),
    }
    .map_err(param_error)?;
    Ok((fit.k, fit.t, fit.delta0, fit.abc))
}
