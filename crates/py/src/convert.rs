//! Conversions between Python values and vesselsim's parameter maps.

use crate::errors::param_error;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use vesselsim::core::params::{ParamKind, ParamShape};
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
        } else if let Ok(a) = v.extract::<numpy::PyReadonlyArrayDyn<'_, f64>>() {
            // any shape, flattened row-major (a per-vessel matrix parameter is (n, r, c))
            ParamValue::List(a.as_array().iter().copied().collect())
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
    d.set_item("nominal_input", info.nominal_input.clone())?;
    let actuator = |a: Option<vesselsim::core::vessel::Actuator>| -> PyResult<Option<Bound<'py, PyDict>>> {
        a.map(|a| {
            let ad = PyDict::new(py);
            ad.set_item("command", info.inputs[a.command].name)?;
            ad.set_item("state", a.state.map(|k| info.states[k].name))?;
            Ok(ad)
        })
        .transpose()
    };
    d.set_item("rudder", actuator(info.rudder)?)?;
    d.set_item("shaft", actuator(info.shaft)?)?;
    d.set_item("stern_plane", actuator(info.stern_plane)?)?;
    let cushion = info
        .cushion
        .map(|c| -> PyResult<Bound<'py, PyDict>> {
            let cd = PyDict::new(py);
            cd.set_item("vent", info.inputs[c.vent].name)?;
            cd.set_item("pressure", info.states[c.pressure].name)?;
            cd.set_item("p_0", c.p_0)?;
            Ok(cd)
        })
        .transpose()?;
    d.set_item("cushion", cushion)?;
    let dynamics = info
        .dynamics
        .as_ref()
        .map(|dy| -> PyResult<Bound<'py, PyDict>> {
            let dd = PyDict::new(py);
            let rows = |m: &[[f64; 6]; 6]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
            dd.set_item("mass", PyArray2::from_vec2(py, &rows(&dy.mass))?)?;
            dd.set_item("damping", PyArray2::from_vec2(py, &rows(&dy.damping))?)?;
            dd.set_item("quadratic_damping", PyArray1::from_vec(py, dy.quadratic_damping.to_vec()))?;
            dd.set_item("coriolis", dy.coriolis)?;
            let b: Vec<Vec<f64>> = (0..6).map(|i| dy.actuators.iter().map(|c| c[i]).collect()).collect();
            dd.set_item("actuators", PyArray2::from_vec2(py, &b)?)?;
            let names: Vec<&str> = dy.inputs.iter().map(|&k| info.inputs[k].name).collect();
            dd.set_item("inputs", names)?;
            let lag = dy
                .actuator_lag
                .as_ref()
                .map(|l| -> PyResult<Bound<'py, PyDict>> {
                    let ld = PyDict::new(py);
                    ld.set_item("time_constants", l.time_constants.to_vec())?;
                    ld.set_item(
                        "states",
                        info.states[l.states..l.states + 6].iter().map(|s| s.name).collect::<Vec<_>>(),
                    )?;
                    Ok(ld)
                })
                .transpose()?;
            dd.set_item("actuator_lag", lag)?;
            let r = &dy.restoring;
            let rd = PyDict::new(py);
            rd.set_item("weight", r.weight)?;
            rd.set_item("buoyancy", r.buoyancy)?;
            rd.set_item("r_g", r.r_g.to_vec())?;
            rd.set_item("r_b", r.r_b.to_vec())?;
            rd.set_item("g_matrix", PyArray2::from_vec2(py, &rows(&r.g_matrix))?)?;
            dd.set_item("restoring", rd)?;
            Ok(dd)
        })
        .transpose()?;
    d.set_item("dynamics", dynamics)?;
    let thrusters = info
        .thrusters
        .as_ref()
        .map(|th| -> PyResult<Bound<'py, PyDict>> {
            let td = PyDict::new(py);
            let rows = |m: &[[f64; 3]; 3]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
            td.set_item("mass", PyArray2::from_vec2(py, &rows(&th.mass))?)?;
            td.set_item("damping", PyArray2::from_vec2(py, &rows(&th.damping))?)?;
            let units = th
                .units
                .iter()
                .map(|t| -> PyResult<Bound<'py, PyDict>> {
                    let ud = PyDict::new(py);
                    ud.set_item("speed", info.inputs[t.speed].name)?;
                    ud.set_item("azimuth", t.azimuth.map(|a| info.inputs[a].name))?;
                    ud.set_item("direction", t.direction)?;
                    ud.set_item("position", t.position.to_vec())?;
                    ud.set_item("k", t.k)?;
                    ud.set_item("n_max", t.n_max)?;
                    Ok(ud)
                })
                .collect::<PyResult<Vec<_>>>()?;
            td.set_item("units", units)?;
            Ok(td)
        })
        .transpose()?;
    d.set_item("thrusters", thrusters)?;
    d.set_item("length", info.length)?;
    d.set_item("beam", info.beam)?;
    d.set_item("nominal_speed", info.nominal_speed)?;
    let params = PyDict::new(py);
    for p in &info.parameters {
        let pd = PyDict::new(py);
        let unset = p.value.iter().all(|v| v.is_nan());
        match p.decl.shape {
            _ if unset => pd.set_item("value", py.None())?,
            ParamShape::Scalar if p.decl.kind == ParamKind::Flag => pd.set_item("value", p.value[0] != 0.0)?,
            ParamShape::Scalar => pd.set_item("value", p.value[0])?,
            ParamShape::Vector(_) => pd.set_item("value", PyArray1::from_vec(py, p.value.clone()))?,
            ParamShape::Matrix(r, c) => {
                pd.set_item("value", PyArray1::from_vec(py, p.value.clone()).reshape([r, c])?)?
            }
        }
        pd.set_item("unit", p.decl.unit)?;
        pd.set_item("description", p.decl.description)?;
        pd.set_item("range", (p.decl.range[0], p.decl.range[1]))?;
        pd.set_item("shape", shape_tuple(p.decl.shape))?;
        pd.set_item("optional", p.decl.optional)?;
        params.set_item(p.decl.name, pd)?;
    }
    d.set_item("parameters", params)?;
    Ok(d)
}

/// A parameter's shape as a numpy shape: () scalar, (n,) vector, (r, c) matrix.
pub fn shape_tuple(shape: ParamShape) -> Vec<usize> {
    match shape {
        ParamShape::Scalar => vec![],
        ParamShape::Vector(n) => vec![n],
        ParamShape::Matrix(r, c) => vec![r, c],
    }
}
