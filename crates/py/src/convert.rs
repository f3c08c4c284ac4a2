//! Conversions between Python values and vesselsim's parameter maps.

use crate::errors::param_error;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use vesselsim::core::vessel::{Signal, VesselInfo};
use vesselsim::params::{ParamMap, ParamValue};

/// A `{str: number | list[number] | str | bool}` dict as a parameter map.
pub fn params_from_dict(d: Option<&Bound<'_, PyDict>>) -> PyResult<ParamMap> {
    let mut out = ParamMap::new();
    let Some(d) = d else { return Ok(out) };
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| param_error("parameter names must be strings"))?;
        let value = if v.is_instance_of::<PyBool>() {
            ParamValue::Bool(v.extract()?)
        } else if let Ok(x) = v.extract::<f64>() {
            ParamValue::Number(x)
        } else if let Ok(s) = v.extract::<String>() {
            ParamValue::Text(s)
        } else if let Ok(l) = v.extract::<Vec<f64>>() {
            ParamValue::List(l)
        } else {
            return Err(param_error(format!(
                "{key}: expected a number, list of numbers, string or bool, found {}",
                v.get_type().name()?
            )));
        };
        out.insert(key, value);
    }
    Ok(out)
}

fn signal_dict<'py>(py: Python<'py>, s: &Signal) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", s.name)?;
    d.set_item("unit", s.unit)?;
    d.set_item("description", s.description)?;
    d.set_item("limits", s.limits.map(|l| (l[0], l[1])))?;
    Ok(d)
}

/// A model description as a Python dict.
pub fn info_dict<'py>(py: Python<'py>, info: &VesselInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", info.name)?;
    d.set_item("description", info.description)?;
    let states = PyList::empty(py);
    for s in &info.states {
        states.append(signal_dict(py, s)?)?;
    }
    let inputs = PyList::empty(py);
    for s in &info.inputs {
        inputs.append(signal_dict(py, s)?)?;
    }
    d.set_item("states", states)?;
    d.set_item("inputs", inputs)?;
    d.set_item("state_names", info.states.iter().map(|s| s.name).collect::<Vec<_>>())?;
    d.set_item("input_names", info.inputs.iter().map(|s| s.name).collect::<Vec<_>>())?;
    d.set_item("nominal_state", info.nominal_state.clone())?;
    let params = PyDict::new(py);
    for p in &info.parameters {
        let pd = PyDict::new(py);
        pd.set_item("value", p.value)?;
        pd.set_item("unit", p.unit)?;
        pd.set_item("description", p.description)?;
        pd.set_item("range", (p.range[0], p.range[1]))?;
        params.set_item(p.name, pd)?;
    }
    d.set_item("parameters", params)?;
    Ok(d)
}
