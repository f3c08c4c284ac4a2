//! Reading logs: `read_mcap` decodes the chosen topics in Rust (without the GIL) into numpy arrays.

use crate::errors::PyVsError;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use vesselsim::core::recorder::read_columns;

/// `{topic: {field: float64 array}}` of the log at `path`, for `topics` (None: every topic).
/// A missing file is `FileNotFoundError`; a file that is not a log, `OSError`.
#[pyfunction]
#[pyo3(signature = (path, topics=None))]
pub fn read_mcap<'py>(py: Python<'py>, path: PathBuf, topics: Option<Vec<String>>) -> PyResult<Bound<'py, PyDict>> {
    if !path.exists() {
        return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!("no such file: {}", path.display())));
    }
    let cols = py.detach(|| read_columns(&path, topics.as_deref())).map_err(PyVsError::from)?;
    let out = PyDict::new(py);
    for (topic, fields) in cols {
        let d = PyDict::new(py);
        for (k, v) in fields {
            d.set_item(k, PyArray1::from_vec(py, v))?;
        }
        out.set_item(topic, d)?;
    }
    Ok(out)
}
