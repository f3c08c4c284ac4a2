//! `vesselsim._native.Fleet`: a fleet of one model, stepped from numpy with the GIL released.

use crate::convert::{info_dict, params_from_dict, shape_tuple};
use crate::errors::{param_error, PyVsError};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use vesselsim::core::fleet::{AnyFleet, StepConfig, VesselStatus};
use vesselsim::core::integrator::Method;
use vesselsim::core::vessel::VesselInfo;
use vesselsim::registry;
use vesselsim::saved::SavedFleet;

/// Vessel-steps per GIL-released chunk: bounds the latency of Ctrl-C.
const CHUNK_VESSEL_STEPS: u64 = 400_000;

/// N vessels of one model; see the Python wrapper `vesselsim.Fleet` for documentation.
#[pyclass(name = "Fleet", module = "vesselsim._native")]
pub struct PyFleet {
    inner: Box<dyn AnyFleet>,
    info: VesselInfo,
    vessel: String,
    /// The fleet's seed, and how many shared (`shared = True`) disturbances it has drawn: the
    /// shared stream of the next one.
    seed: u64,
    shared_drawn: u64,
    /// What the fleet was built with, for pickling.
    params: vesselsim::params::ParamMap,
    threads: Option<usize>,
}

fn indices(index: Option<usize>, n: usize) -> PyResult<Vec<usize>> {
    match index {
        None => Ok((0..n).collect()),
        Some(i) if i < n => Ok(vec![i]),
        Some(i) => Err(param_error(format!("index {i} out of range for a fleet of {n}"))),
    }
}

fn shape_str(shape: &[usize]) -> String {
    let parts: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

impl PyFleet {
    fn to_2d<'py>(&self, py: Python<'py>, data: Vec<f64>, cols: usize) -> PyResult<Bound<'py, PyAny>> {
        let rows = self.inner.len();
        Ok(PyArray1::from_vec(py, data).reshape([rows, cols])?.into_any())
    }
}

#[pymethods]
impl PyFleet {
    #[new]
    #[pyo3(signature = (vessel, n, dt=0.1, integrator="rk4", seed=0, params=None, threads=None))]
    fn new(
        vessel: &str,
        n: usize,
        dt: f64,
        integrator: &str,
        seed: u64,
        params: Option<&Bound<'_, PyDict>>,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(param_error("n: a fleet needs at least 1 vessel"));
        }
        let method: Method = integrator.parse().map_err(|m: String| param_error(format!("integrator: {m}")))?;
        let params = params_from_dict(params)?;
        let (mut inner, info) =
            registry::fleet(vessel, &params, n, StepConfig { dt, method }, seed).map_err(PyVsError::from)?;
        inner.set_threads(threads).map_err(PyVsError::from)?;
        Ok(PyFleet { info, inner, vessel: vessel.to_string(), seed, shared_drawn: 0, params, threads })
    }

    /// Registry name of the model.
    #[getter]
    fn vessel(&self) -> &str {
        &self.vessel
    }

    /// Number of vessels.
    #[getter]
    fn n(&self) -> usize {
        self.inner.len()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// State dimension.
    #[getter]
    fn nx(&self) -> usize {
        self.inner.nx()
    }

    /// Input dimension.
    #[getter]
    fn nu_dim(&self) -> usize {
        self.inner.n_inputs()
    }

    /// Step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.config().dt
    }

    /// Integrator name.
    #[getter]
    fn integrator(&self) -> String {
        self.inner.config().method.to_string()
    }

    /// Time (s).
    #[getter]
    fn t(&self) -> f64 {
        self.inner.t()
    }

    /// State names.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.info.states.iter().map(|s| s.name).collect()
    }

    /// Input names.
    #[getter]
    fn input_names(&self) -> Vec<&'static str> {
        self.info.inputs.iter().map(|s| s.name).collect()
    }

    /// The model description (as `vesselsim.describe`).
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        info_dict(py, &self.info)
    }

    /// States, (n, nx) copy.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut v = vec![0.0; self.inner.len() * self.inner.nx()];
        self.inner.states_into(&mut v).map_err(PyVsError::from)?;
        self.to_2d(py, v, self.inner.nx())
    }

    /// Set all states from an (n, nx) float64 array.
    fn set_state(&mut self, x: PyReadonlyArrayDyn<'_, f64>) -> PyResult<()> {
        let (n, nx) = (self.inner.len(), self.inner.nx());
        if x.shape() != [n, nx] {
            return Err(param_error(format!("state: expected shape ({n}, {nx}), got {}", shape_str(x.shape()))));
        }
        let data = x.as_slice().map_err(|_| param_error("state: array must be C-contiguous"))?;
        self.inner.set_states(data).map_err(PyVsError::from)?;
        Ok(())
    }

    /// Every model parameter of every vessel: {name: array}, shape (n,) for a scalar, (n, k) for
    /// a vector, (n, r, c) for a matrix (NaN: an optional parameter left unset).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let n = self.inner.len();
        for (k, decl) in self.inner.param_decls().iter().enumerate() {
            let mut shape = vec![n];
            shape.extend(shape_tuple(decl.shape));
            let a = PyArray1::from_vec(py, self.inner.param_values(k)).reshape(shape)?;
            d.set_item(decl.name, a)?;
        }
        Ok(d)
    }

    /// Held commands, (n, nu) copy.
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut v = vec![0.0; self.inner.len() * self.inner.n_inputs()];
        self.inner.inputs_into(&mut v).map_err(PyVsError::from)?;
        self.to_2d(py, v, self.inner.n_inputs())
    }

    /// Poses η, (n, 6).
    #[getter]
    fn eta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut v = vec![0.0; self.inner.len() * 6];
        self.inner.eta_into(&mut v).map_err(PyVsError::from)?;
        self.to_2d(py, v, 6)
    }

    /// Velocities ν, (n, 6).
    #[getter]
    fn nu<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut v = vec![0.0; self.inner.len() * 6];
        self.inner.nu_into(&mut v).map_err(PyVsError::from)?;
        self.to_2d(py, v, 6)
    }

    /// Diverged flags, (n,) bool.
    #[getter]
    fn diverged<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let v: Vec<bool> = self.inner.statuses().iter().map(|s| s.is_diverged()).collect();
        PyArray1::from_vec(py, v)
    }

    /// For each vessel, None or (time, reason) of its divergence.
    #[getter]
    fn divergence(&self) -> Vec<Option<(f64, String)>> {
        self.inner
            .statuses()
            .into_iter()
            .map(|s| match s {
                VesselStatus::Active => None,
                VesselStatus::Diverged { t, reason, .. } => Some((t, reason)),
            })
            .collect()
    }

    /// Set the held commands from (n, nu) or (nu,) float64 (if given), then advance `steps` steps
    /// with the GIL released; Ctrl-C raises KeyboardInterrupt between chunks.
    #[pyo3(signature = (u=None, steps=1))]
    fn step(&mut self, py: Python<'_>, u: Option<PyReadonlyArrayDyn<'_, f64>>, steps: u64) -> PyResult<()> {
        let (n, nu) = (self.inner.len(), self.inner.n_inputs());
        if let Some(u) = u {
            let shape = u.shape();
            if !(shape == [n, nu] || shape == [nu]) {
                return Err(param_error(format!("u: expected shape ({n}, {nu}) or ({nu},), got {}", shape_str(shape))));
            }
            let data = u.as_slice().map_err(|_| param_error("u: array must be C-contiguous"))?;
            self.inner.set_inputs(data).map_err(PyVsError::from)?;
        }
        let chunk = (CHUNK_VESSEL_STEPS / n as u64).max(1);
        let mut done = 0;
        while done < steps {
            let k = chunk.min(steps - done);
            let inner = &mut self.inner;
            py.detach(|| inner.step(k));
            done += k;
            py.check_signals()?;
        }
        Ok(())
    }

    /// Give vessel `index` (None: every vessel) a controller of `kind` with its parameters.
    #[pyo3(signature = (kind, index=None, **params))]
    fn set_controller(&mut self, kind: &str, index: Option<usize>, params: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let p = params_from_dict(params)?;
        let proto = registry::controller(kind, &p, &registry::VesselContext::of(self.inner.as_ref()))
            .map_err(PyVsError::from)?;
        for i in indices(index, self.inner.len())? {
            self.inner.set_controller(i, Some(proto.boxed_clone())).map_err(PyVsError::from)?;
        }
        Ok(())
    }

    /// Remove the controller of vessel `index` (None: every vessel); commands are then held.
    #[pyo3(signature = (index=None))]
    fn remove_controller(&mut self, index: Option<usize>) -> PyResult<()> {
        for i in indices(index, self.inner.len())? {
            self.inner.set_controller(i, None).map_err(PyVsError::from)?;
        }
        Ok(())
    }

    /// Add a disturbance of `kind` to vessel `index` (None: every vessel); `shared=True` (waves)
    /// draws one realisation for all of them from the fleet's seed.
    #[pyo3(signature = (kind, index=None, **params))]
    fn add_disturbance(
        &mut self,
        kind: &str,
        index: Option<usize>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        let p = params_from_dict(params)?;
        let shared = registry::is_shared(&p).map_err(PyVsError::from)?;
        let proto = registry::group_disturbance(kind, &p, self.seed, 0, self.shared_drawn).map_err(PyVsError::from)?;
        if shared {
            self.shared_drawn += 1;
        }
        for i in indices(index, self.inner.len())? {
            self.inner.add_disturbance(i, proto.boxed_clone()).map_err(PyVsError::from)?;
        }
        Ok(())
    }

    /// Remove the disturbances of vessel `index` (None: every vessel).
    #[pyo3(signature = (index=None))]
    fn clear_disturbances(&mut self, index: Option<usize>) -> PyResult<()> {
        for i in indices(index, self.inner.len())? {
            self.inner.clear_disturbances(i).map_err(PyVsError::from)?;
        }
        Ok(())
    }

    /// The fleet as bytes (model, parameters, settings, states, held commands, controllers,
    /// disturbances, random streams): what pickle stores.
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let saved = SavedFleet::new(
            &self.vessel,
            &self.params,
            self.inner.as_ref(),
            self.seed,
            self.threads,
            vec![self.shared_drawn],
        )
        .map_err(PyVsError::from)?;
        let bytes = saved.to_bytes().map_err(PyVsError::from)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Pickle support: rebuilt by `_fleet_from_bytes(self.to_bytes())`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let f = py.import("vesselsim._native")?.getattr("_fleet_from_bytes")?;
        Ok((f, (self.to_bytes(py)?,)))
    }

    /// An independent copy (as deep as `__deepcopy__`: a fleet shares nothing with its copy).
    fn __copy__(&self, py: Python<'_>) -> PyResult<PyFleet> {
        fleet_from_saved(self.to_bytes(py)?.as_bytes())
    }

    fn __deepcopy__(&self, py: Python<'_>, _memo: &Bound<'_, PyAny>) -> PyResult<PyFleet> {
        self.__copy__(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Fleet(vessel={:?}, n={}, dt={}, integrator={:?}, t={})",
            self.vessel,
            self.inner.len(),
            self.inner.config().dt,
            self.inner.config().method.to_string(),
            self.inner.t()
        )
    }
}

fn fleet_from_saved(bytes: &[u8]) -> PyResult<PyFleet> {
    let saved = SavedFleet::from_bytes(bytes).map_err(PyVsError::from)?;
    let (inner, info) = saved.rebuild().map_err(PyVsError::from)?;
    Ok(PyFleet {
        inner,
        info,
        vessel: saved.vessel.clone(),
        seed: saved.seed,
        shared_drawn: saved.extra.first().copied().unwrap_or(0),
        params: saved.params,
        threads: saved.threads,
    })
}

/// A fleet from `Fleet.to_bytes()` (what unpickling calls); continues bit-identically.
#[pyfunction]
pub fn _fleet_from_bytes(data: &[u8]) -> PyResult<PyFleet> {
    fleet_from_saved(data)
}
