//! `vesselsim._native.run_trial`: manoeuvring trials (turn, zig-zag, IMO) for Python.

use crate::convert::params_from_dict;
use crate::errors::{param_error, PyVsError};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vesselsim::core::fleet::StepConfig;
use vesselsim::core::integrator::Method;
use vesselsim::trial::{run_request, Manoeuvre, TrialRequest, TrialSpec};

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
    let mut base = TrialSpec::new(vessel, Manoeuvre::Turn { rudder: 0.0 }, 1.0);
    base.config = StepConfig { dt, method };
    base.params = params_from_dict(params)?;
    base.initial = numbers(initial, "initial")?;
    base.inputs = numbers(inputs, "inputs")?;
    let req = TrialRequest {
        kind: kind.to_string(),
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
    let outcome = py.detach(|| run_request(&req)).map_err(PyVsError::from)?;
    let json = serde_json::to_string(&outcome.report).map_err(|e| param_error(format!("internal: {e}")))?;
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
