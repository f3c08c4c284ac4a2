//! The type-erased face of a fleet ([`AnyFleet`]) for the CLI, the scenario runner and Python,
//! and [`run_lockstep`], which steps several such fleets together and records them.

use super::*;
use crate::metric::MetricSpec;

/// A fleet with its model type erased, for the CLI, scenario runner and Python. Calls are
/// coarse (a whole step loop), so the inner loop stays statically dispatched.
pub trait AnyFleet: Send + Sync {
    /// The model's self-description.
    fn info(&self) -> VesselInfo;
    /// Number of vessels.
    fn len(&self) -> usize;
    /// True for an empty fleet.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// State dimension nx.
    fn nx(&self) -> usize;
    /// Input dimension nu.
    fn n_inputs(&self) -> usize;
    /// Time (s).
    fn t(&self) -> f64;
    /// Step settings.
    fn config(&self) -> StepConfig;
    /// Copy all states into `out` (n × nx, row-major).
    fn states_into(&self, out: &mut [f64]) -> CoreResult<()>;
    /// Set all states from `x` (n × nx, row-major); validated first, nothing changes on error.
    fn set_states(&mut self, x: &[f64]) -> CoreResult<()>;
    /// Copy all inputs into `out` (n × nu).
    fn inputs_into(&self, out: &mut [f64]) -> CoreResult<()>;
    /// Set all inputs from `u` (n × nu, or nu to broadcast the same command to every vessel).
    fn set_inputs(&mut self, u: &[f64]) -> CoreResult<()>;
    /// η of every vessel into `out` (n × 6).
    fn eta_into(&self, out: &mut [f64]) -> CoreResult<()>;
    /// ν of every vessel into `out` (n × 6).
    fn nu_into(&self, out: &mut [f64]) -> CoreResult<()>;
    /// (η, ν) of any state `x` of vessel `i`'s model (model order), e.g. a rejected one.
    fn pose_of(&self, i: usize, x: &[f64]) -> CoreResult<([f64; 6], [f64; 6])>;
    /// Vessel `i`'s model ẋ = f(t, x, u) with no environmental loads, into `out` (for equilibria
    /// and linearisation; actuator limits act as in a step).
    fn derivative_of(&self, i: usize, t: f64, x: &[f64], u: &[f64], out: &mut [f64]) -> CoreResult<()>;
    /// The model's parameter declarations.
    fn param_decls(&self) -> &'static [ParamDecl];
    /// Values of parameter `k` (declaration order) of every vessel: n × len(k), vessel-major.
    fn param_values(&self, k: usize) -> Vec<f64>;
    /// Set parameter element `element` (`Nr`, `M_A[1,1]`) to `values`: one value for every
    /// vessel, or n values, one per vessel (the fleet becomes per vessel). States, commands and
    /// integrator memory are kept; every value is checked and nothing changes on error.
    fn set_param_element(&mut self, element: &str, values: &[f64]) -> CoreResult<()>;
    /// Set several elements at once, each to one value or one per vessel: every vessel's model
    /// is rebuilt once (in parallel), not once per element. Nothing changes on error.
    fn set_param_elements(&mut self, elements: &[(&str, &[f64])]) -> CoreResult<()>;
    /// True once vessels have models of their own.
    fn is_per_vessel(&self) -> bool;
    /// Re-derive the vessels' RNG streams (see [`Fleet::set_rng_streams`]).
    fn set_rng_streams(&mut self, seed: u64, group: u64, first_index: u64);
    /// Give vessel `i` the stream of global index `index` (see [`Fleet::set_vessel_stream`]).
    fn set_vessel_stream(&mut self, i: usize, index: u64) -> CoreResult<()>;
    /// Compute `metrics` for every vessel from now on (see [`Fleet::set_metrics`]).
    fn set_metrics(&mut self, metrics: Vec<MetricSpec>);
    /// The metrics' values of every vessel: n × (number of metrics), vessel-major.
    fn metric_values_into(&self, out: &mut Vec<f64>);
    /// The controller of vessel `i`, if it has one.
    fn controller_of(&self, i: usize) -> CoreResult<Option<&dyn Controller>>;
    /// Status of every vessel.
    fn statuses(&self) -> Vec<VesselStatus>;
    /// How many vessels have diverged.
    fn n_diverged(&self) -> usize;
    /// Give vessel `i` a controller.
    fn set_controller(&mut self, i: usize, c: Option<Box<dyn Controller>>) -> CoreResult<()>;
    /// Add a disturbance to vessel `i`.
    fn add_disturbance(&mut self, i: usize, d: Box<dyn Disturbance>) -> CoreResult<()>;
    /// Remove the disturbances of vessel `i`.
    fn clear_disturbances(&mut self, i: usize) -> CoreResult<()>;
    /// Use a dedicated pool of `threads` threads (None: the global pool).
    fn set_threads(&mut self, threads: Option<usize>) -> CoreResult<()>;
    /// Advance `n_steps`.
    fn step(&mut self, n_steps: u64);
    /// Whether stepping evaluates vessels in SIMD lanes (see [`Fleet::in_lanes`]).
    fn in_lanes(&self) -> bool;
    /// Turn the lanes off or on again (see [`Fleet::set_lanes`]).
    fn set_lanes(&mut self, on: bool);
    /// Snapshot of the fleet.
    fn snapshot(&self, snap: &mut Snapshot);
    /// Snapshot of the vessels at `rows` (None: all), in that order.
    fn snapshot_rows(&self, rows: Option<&[usize]>, snap: &mut Snapshot);
    /// Summary of `steps` steps in `wall_s` seconds.
    fn report(&self, steps: u64, wall_s: f64) -> RunReport;
    /// [`Fleet::save`].
    fn save(&self) -> CoreResult<crate::saved::FleetData>;
    /// [`Fleet::restore`].
    fn restore(&mut self, data: &crate::saved::FleetData, restorer: &dyn crate::saved::Restorer) -> CoreResult<()>;
}

fn check_len(what: &str, expected: usize, found: usize) -> CoreResult<()> {
    if expected == found {
        Ok(())
    } else {
        Err(CoreError::ShapeMismatch { what: what.to_string(), expected, found })
    }
}

impl<V: Vessel> AnyFleet for Fleet<V> {
    fn info(&self) -> VesselInfo {
        self.model().info()
    }
    fn len(&self) -> usize {
        self.slots.len()
    }
    fn nx(&self) -> usize {
        V::State::DIM
    }
    fn n_inputs(&self) -> usize {
        V::Input::DIM
    }
    fn t(&self) -> f64 {
        Fleet::t(self)
    }
    fn config(&self) -> StepConfig {
        self.config
    }
    fn states_into(&self, out: &mut [f64]) -> CoreResult<()> {
        let nx = V::State::DIM;
        check_len("states buffer (n × nx)", self.slots.len() * nx, out.len())?;
        for (o, s) in out.chunks_exact_mut(nx).zip(&self.slots) {
            o.copy_from_slice(s.x.as_slice());
        }
        Ok(())
    }
    fn set_states(&mut self, x: &[f64]) -> CoreResult<()> {
        let nx = V::State::DIM;
        check_len("states (n × nx)", self.slots.len() * nx, x.len())?;
        for (i, row) in x.chunks_exact(nx).enumerate() {
            self.check_state(i, &V::State::from_slice(row))?;
        }
        for (i, row) in x.chunks_exact(nx).enumerate() {
            self.set_state(i, V::State::from_slice(row))?;
        }
        Ok(())
    }
    fn inputs_into(&self, out: &mut [f64]) -> CoreResult<()> {
        let nu = V::Input::DIM;
        check_len("inputs buffer (n × nu)", self.slots.len() * nu, out.len())?;
        for (o, s) in out.chunks_exact_mut(nu).zip(&self.slots) {
            o.copy_from_slice(s.u.as_slice());
        }
        Ok(())
    }
    fn set_inputs(&mut self, u: &[f64]) -> CoreResult<()> {
        let nu = V::Input::DIM;
        let n = self.slots.len();
        let broadcast = u.len() == nu;
        if !broadcast {
            check_len("inputs (n × nu, or nu to broadcast)", n * nu, u.len())?;
        }
        let info = self.model().info();
        if let Some(k) = u.iter().position(|v| !v.is_finite()) {
            return Err(CoreError::OutOfRange {
                name: format!("input.{}", info.inputs[k % nu].name),
                value: u[k],
                allowed: "finite".into(),
            });
        }
        for (i, s) in self.slots.iter_mut().enumerate() {
            let row = if broadcast { u } else { &u[i * nu..(i + 1) * nu] };
            s.u = V::Input::from_slice(row);
        }
        Ok(())
    }
    fn eta_into(&self, out: &mut [f64]) -> CoreResult<()> {
        check_len("eta buffer (n × 6)", self.slots.len() * 6, out.len())?;
        let stride = usize::from(self.per_vessel);
        for (i, (o, s)) in out.chunks_exact_mut(6).zip(&self.slots).enumerate() {
            o.copy_from_slice(&self.models[i * stride].eta(&s.x));
        }
        Ok(())
    }
    fn nu_into(&self, out: &mut [f64]) -> CoreResult<()> {
        check_len("nu buffer (n × 6)", self.slots.len() * 6, out.len())?;
        let stride = usize::from(self.per_vessel);
        for (i, (o, s)) in out.chunks_exact_mut(6).zip(&self.slots).enumerate() {
            o.copy_from_slice(&self.models[i * stride].nu(&s.x));
        }
        Ok(())
    }
    fn pose_of(&self, i: usize, x: &[f64]) -> CoreResult<([f64; 6], [f64; 6])> {
        check_len("state", V::State::DIM, x.len())?;
        let model = self.model_of(i)?;
        let x = V::State::from_slice(x);
        Ok((model.eta(&x), model.nu(&x)))
    }
    fn derivative_of(&self, i: usize, t: f64, x: &[f64], u: &[f64], out: &mut [f64]) -> CoreResult<()> {
        check_len("state", V::State::DIM, x.len())?;
        check_len("input", V::Input::DIM, u.len())?;
        check_len("derivative buffer", V::State::DIM, out.len())?;
        let d = self.model_of(i)?.derivative(t, &V::State::from_slice(x), &V::Input::from_slice(u), &Loads::ZERO);
        out.copy_from_slice(d.as_slice());
        Ok(())
    }
    fn param_decls(&self) -> &'static [ParamDecl] {
        V::Params::decls()
    }
    fn param_values(&self, k: usize) -> Vec<f64> {
        let mut out = Vec::new();
        let stride = usize::from(self.per_vessel);
        for i in 0..self.slots.len() {
            self.models[i * stride].params().write_param(k, &mut out);
        }
        out
    }
    fn set_param_element(&mut self, element: &str, values: &[f64]) -> CoreResult<()> {
        self.set_param_elements(&[(element, values)])
    }
    fn set_param_elements(&mut self, elements: &[(&str, &[f64])]) -> CoreResult<()> {
        let n = self.slots.len();
        let mut at = Vec::with_capacity(elements.len());
        for (element, values) in elements {
            let (k, e) = element_of::<V::Params>(element)?;
            if values.len() != 1 && values.len() != n {
                return Err(CoreError::ShapeMismatch {
                    what: format!("values of parameter {element} (1, or one per vessel)"),
                    expected: n,
                    found: values.len(),
                });
            }
            at.push((k, e, *values));
        }
        let value = |v: &[f64], i: usize| v[if v.len() == 1 { 0 } else { i }];
        if !self.per_vessel && at.iter().all(|(_, _, v)| v.len() == 1) {
            let mut p = self.models[0].params().clone();
            let mut buf = Vec::new();
            for &(k, e, v) in &at {
                p.set_element_at(k, e, v[0], &mut buf)?;
            }
            self.models[0] = V::from_params(&p)?;
            return Ok(());
        }
        // build every new model first, so an error leaves the fleet as it was; the first
        // failing vessel (in index order) is reported, whatever the thread count
        let stride = usize::from(self.per_vessel);
        let old = &self.models;
        let build = |i: usize, buf: &mut Vec<f64>| -> CoreResult<V> {
            let tag = |e: CoreError| match e {
                CoreError::Parameter { key, message } => {
                    CoreError::Parameter { key: format!("{key}[vessel {i}]"), message }
                }
                other => other,
            };
            let mut p = old[i * stride].params().clone();
            for &(k, e, v) in &at {
                p.set_element_at(k, e, value(v, i), buf)
                    .map_err(|e| CoreError::Parameter { key: e.key, message: e.message })
                    .map_err(tag)?;
            }
            V::from_params(&p).map_err(tag)
        };
        let oom = || CoreError::OutOfMemory { what: format!("{n} per-vessel models") };
        let mut built: Vec<CoreResult<V>> = Vec::new();
        built.try_reserve_exact(n).map_err(|_| oom())?;
        {
            let mut work = || built.par_extend((0..n).into_par_iter().map_init(Vec::new, |buf, i| build(i, buf)));
            match &self.pool {
                Some(pool) => pool.install(work),
                None => work(),
            }
        }
        if let Some(pos) = built.iter().position(|r| r.is_err()) {
            built.swap_remove(pos)?;
        }
        if self.per_vessel {
            for (m, new) in self.models.iter_mut().zip(built.into_iter().flatten()) {
                *m = new;
            }
        } else {
            let mut models = Vec::new();
            models.try_reserve_exact(n).map_err(|_| oom())?;
            models.extend(built.into_iter().flatten());
            self.models = models;
            self.per_vessel = true;
        }
        Ok(())
    }
    fn is_per_vessel(&self) -> bool {
        self.per_vessel
    }
    fn set_rng_streams(&mut self, seed: u64, group: u64, first_index: u64) {
        Fleet::set_rng_streams(self, seed, group, first_index)
    }
    fn set_vessel_stream(&mut self, i: usize, index: u64) -> CoreResult<()> {
        Fleet::set_vessel_stream(self, i, index)
    }
    fn set_metrics(&mut self, metrics: Vec<MetricSpec>) {
        Fleet::set_metrics(self, metrics)
    }
    fn metric_values_into(&self, out: &mut Vec<f64>) {
        out.clear();
        for s in &self.slots {
            out.extend(self.metrics.iter().zip(&s.metrics).map(|(m, a)| m.value(a)));
        }
    }
    fn controller_of(&self, i: usize) -> CoreResult<Option<&dyn Controller>> {
        self.check_index(i)?;
        Ok(self.slots[i].controller.as_deref())
    }
    fn statuses(&self) -> Vec<VesselStatus> {
        self.slots.iter().map(|s| s.status.clone()).collect()
    }
    fn set_controller(&mut self, i: usize, c: Option<Box<dyn Controller>>) -> CoreResult<()> {
        Fleet::set_controller(self, i, c)
    }
    fn add_disturbance(&mut self, i: usize, d: Box<dyn Disturbance>) -> CoreResult<()> {
        Fleet::add_disturbance(self, i, d)
    }
    fn clear_disturbances(&mut self, i: usize) -> CoreResult<()> {
        Fleet::clear_disturbances(self, i)
    }
    fn set_threads(&mut self, threads: Option<usize>) -> CoreResult<()> {
        Fleet::set_threads(self, threads)
    }
    fn step(&mut self, n_steps: u64) {
        Fleet::step(self, n_steps)
    }
    fn in_lanes(&self) -> bool {
        Fleet::in_lanes(self)
    }
    fn set_lanes(&mut self, on: bool) {
        Fleet::set_lanes(self, on)
    }
    fn snapshot(&self, snap: &mut Snapshot) {
        Fleet::snapshot(self, snap)
    }
    fn n_diverged(&self) -> usize {
        Fleet::n_diverged(self)
    }
    fn snapshot_rows(&self, rows: Option<&[usize]>, snap: &mut Snapshot) {
        Fleet::snapshot_rows(self, rows, snap)
    }
    fn save(&self) -> CoreResult<crate::saved::FleetData> {
        Fleet::save(self)
    }
    fn restore(&mut self, data: &crate::saved::FleetData, restorer: &dyn crate::saved::Restorer) -> CoreResult<()> {
        Fleet::restore(self, data, restorer)
    }
    fn report(&self, steps: u64, wall_s: f64) -> RunReport {
        Fleet::report(self, steps, wall_s)
    }
}

/// Step several fleets (groups) in lockstep for `n_steps` steps. The recorder gets a snapshot of
/// every group (group index = position in `fleets`) at the start, every `every` steps and at the
/// end; `progress(steps done, vessels diverged)` is called between chunks; setting `cancel` stops the run with
/// [`CoreError::Interrupted`], after a last snapshot of where it stopped (the caller finalises the
/// recorder, e.g. with `McapRecorder::finish_stopped`, or drops it to leave no file).
pub fn run_lockstep(
    fleets: &mut [&mut dyn AnyFleet],
    n_steps: u64,
    every: u64,
    mut recorder: Option<&mut dyn Recorder>,
    progress: &mut dyn FnMut(u64, usize),
    cancel: &AtomicBool,
) -> CoreResult<()> {
    let every = every.max(1);
    let mut snap = Snapshot::default();
    let mut record = |fleets: &[&mut dyn AnyFleet], recorder: &mut Option<&mut dyn Recorder>| -> CoreResult<()> {
        if let Some(r) = recorder.as_deref_mut() {
            for (g, f) in fleets.iter().enumerate() {
                f.snapshot_rows(r.rows(g), &mut snap);
                r.record(g, &snap)?;
            }
        }
        Ok(())
    };
    record(fleets, &mut recorder)?;
    // chunks end at recording times; without a recorder they only bound the latency of progress
    // reports and cancellation
    let chunk = if recorder.is_some() { every } else { 200 };
    let mut done = 0;
    let mut recorded = 0;
    while done < n_steps {
        if cancel.load(Ordering::Relaxed) {
            if done != recorded {
                record(fleets, &mut recorder)?;
            }
            return Err(CoreError::Interrupted);
        }
        let k = chunk.min(n_steps - done);
        for f in fleets.iter_mut() {
            f.step(k);
        }
        done += k;
        if done % every == 0 || done == n_steps {
            record(fleets, &mut recorder)?;
            recorded = done;
        }
        progress(done, fleets.iter().map(|f| f.n_diverged()).sum());
    }
    Ok(())
}
