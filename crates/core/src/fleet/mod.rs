//! `Fleet`: N vessels of one model type — the model (one shared, or one per vessel when a study
//! varies its parameters) and a batch of states — stepped data-parallel with rayon.
//!
//! Each vessel owns its state, input, integrator memory, optional controller, disturbances and an
//! RNG stream derived from (seed, group, vessel index) (see [`crate::rng`]), so results do not
//! depend on the thread count or on how vessels are grouped.

use crate::controller::{Controller, Observation};
use crate::disturbance::Disturbance;
use crate::error::{CoreError, CoreResult};
use crate::integrator::{AdamsBashforth2, ClassicRk4, ForwardEuler, HeunRk2, Integrator, IntegratorState, Method};
use crate::lane_form::LaneForm;
use crate::lanes::{dispatch_at, simd_level};
use crate::metric::{reference_of, MetricAcc, MetricSpec, SampleView};
use crate::params::{element_of, ParamDecl, ParamSet};
use crate::recorder::{Recorder, Snapshot};
use crate::vessel::{Loads, StateVector, Vessel, VesselInfo};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

mod any;
mod lanes;
pub use any::{run_lockstep, AnyFleet};
use lanes::LaneChunk;

/// Step settings: plain `Copy` data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepConfig {
    /// Fixed step h (s), > 0.
    pub dt: f64,
    /// Integration method.
    pub method: Method,
}

impl Default for StepConfig {
    /// dt = 0.1 s, RK4.
    fn default() -> Self {
        StepConfig { dt: 0.1, method: Method::Rk4 }
    }
}

/// Whether a vessel is still integrated.
#[derive(Clone, Debug, PartialEq)]
pub enum VesselStatus {
    /// Integrated normally.
    Active,
    /// Frozen at its last valid state since time `t` (s), for `reason`.
    Diverged {
        /// Time (s) of the step that failed.
        t: f64,
        /// What went wrong (non-finite state element, or the model's domain limit).
        reason: String,
        /// The rejected state the failing step produced (model order), for diagnostics and for
        /// locating an event inside that step (e.g. a stopping ship's speed crossing a limit).
        rejected: Vec<f64>,
    },
}

impl VesselStatus {
    /// True for `Diverged`.
    pub fn is_diverged(&self) -> bool {
        matches!(self, VesselStatus::Diverged { .. })
    }
}

/// Per-vessel mutable data.
struct VesselSlot<V: Vessel> {
    x: V::State,
    u: V::Input,
    memory: IntegratorState<V::State>,
    controller: Option<Box<dyn Controller>>,
    disturbances: Vec<Box<dyn Disturbance>>,
    /// The disturbances' loads that hold over the current step.
    held: HeldLoads,
    rng: ChaCha8Rng,
    status: VesselStatus,
    metrics: Vec<MetricAcc>,
}

use crate::rng::vessel_rng;
use crate::saved::{FleetData, Restorer, RngData, StatusData, VesselData};
use rand_core::SeedableRng;

/// N vessels of one model. States have shape (n_vessels × nx), inputs (n_vessels × nu).
///
/// The model is shared (one `V` for every vessel) or per vessel (`n` of them, after
/// [`Fleet::from_models`] or [`Fleet::set_model`]); vessel i of a per-vessel fleet steps exactly
/// as a one-vessel fleet of its model does.
pub struct Fleet<V: Vessel> {
    models: Vec<V>,
    per_vessel: bool,
    config: StepConfig,
    slots: Vec<VesselSlot<V>>,
    steps_done: u64,
    seed: u64,
    group: u64,
    first_index: u64,
    pool: Option<Arc<rayon::ThreadPool>>,
    metrics: Arc<[MetricSpec]>,
    lanes: bool,
}

/// Smallest number of vessels one rayon task steps.
const MIN_VESSELS_PER_TASK: usize = 16;

/// Largest fleet (vessels) one `Fleet` holds.
pub const MAX_FLEET: usize = 1 << 32;

/// Largest step a fleet takes (s), as a scenario's `dt`: a fixed-step integrator of marine
/// craft past 10 s has left every model's time scales behind.
pub const MAX_DT: f64 = 10.0;

impl<V: Vessel> Fleet<V> {
    /// `n` vessels sharing `model`, at its nominal state holding its nominal commands.
    pub fn new(model: V, n: usize, config: StepConfig, seed: u64) -> CoreResult<Self> {
        let slots = Self::slots(n, config, seed, |_| &model)?;
        Ok(Self::assemble(vec![model], false, config, seed, slots))
    }

    /// One vessel per model of `models` (their parameters may differ), each at its own nominal
    /// state holding its own nominal commands.
    pub fn from_models(models: Vec<V>, config: StepConfig, seed: u64) -> CoreResult<Self> {
        let slots = Self::slots(models.len(), config, seed, |i| &models[i])?;
        Ok(Self::assemble(models, true, config, seed, slots))
    }

    fn assemble(models: Vec<V>, per_vessel: bool, config: StepConfig, seed: u64, slots: Vec<VesselSlot<V>>) -> Self {
        Fleet {
            models,
            per_vessel,
            config,
            slots,
            steps_done: 0,
            seed,
            group: 0,
            first_index: 0,
            pool: None,
            metrics: Arc::new([]),
            lanes: true,
        }
    }

    fn slots<'a>(
        n: usize,
        config: StepConfig,
        seed: u64,
        model: impl Fn(usize) -> &'a V,
    ) -> CoreResult<Vec<VesselSlot<V>>>
    where
        V: 'a,
    {
        if !(config.dt > 0.0 && config.dt <= MAX_DT) {
            return Err(CoreError::OutOfRange { name: "dt".into(), value: config.dt, allowed: "(0, 10] s".into() });
        }
        if n > MAX_FLEET {
            return Err(CoreError::OutOfRange {
                name: "n".into(),
                value: n as f64,
                allowed: format!("<= {MAX_FLEET} vessels"),
            });
        }
        let mut slots = Vec::new();
        slots.try_reserve_exact(n).map_err(|_| CoreError::OutOfMemory {
            what: format!(
                "a fleet of {n} vessels ({} bytes of state)",
                n.saturating_mul(std::mem::size_of::<VesselSlot<V>>())
            ),
        })?;
        slots.extend((0..n).map(|i| {
            let m = model(i);
            VesselSlot {
                x: m.nominal_state(),
                u: m.nominal_input(),
                memory: IntegratorState::default(),
                controller: None,
                disturbances: Vec::new(),
                held: HeldLoads::NONE,
                rng: vessel_rng(seed, 0, i as u64),
                status: VesselStatus::Active,
                metrics: Vec::new(),
            }
        }));
        Ok(slots)
    }

    /// The model of vessel 0 (the shared model of a fleet that has one).
    pub fn model(&self) -> &V {
        &self.models[0]
    }

    /// The model of vessel `i`.
    pub fn model_of(&self, i: usize) -> CoreResult<&V> {
        self.check_index(i)?;
        Ok(&self.models[if self.per_vessel { i } else { 0 }])
    }

    /// True once vessels have models of their own.
    pub fn is_per_vessel(&self) -> bool {
        self.per_vessel
    }

    /// Give vessel `i` its own model (the fleet becomes per vessel); its state, commands and
    /// integrator memory are kept.
    pub fn set_model(&mut self, i: usize, model: V) -> CoreResult<()> {
        self.check_index(i)?;
        self.make_per_vessel()?;
        self.models[i] = model;
        Ok(())
    }

    fn make_per_vessel(&mut self) -> CoreResult<()> {
        if !self.per_vessel {
            let n = self.slots.len();
            let mut models = Vec::new();
            models
                .try_reserve_exact(n)
                .map_err(|_| CoreError::OutOfMemory { what: format!("{n} per-vessel models") })?;
            models.resize(n, self.models[0].clone());
            self.models = models;
            self.per_vessel = true;
        }
        Ok(())
    }

    /// Compute `metrics` for every vessel from now on (replacing any): each accumulator starts
    /// with the sample at the present time.
    pub fn set_metrics(&mut self, metrics: Vec<MetricSpec>) {
        self.metrics = metrics.into();
        let (t, dt) = (self.t(), self.config.dt);
        let stride = usize::from(self.per_vessel);
        for (i, slot) in self.slots.iter_mut().enumerate() {
            slot.metrics = vec![MetricAcc::default(); self.metrics.len()];
            sample_metrics(&self.models[i * stride], &self.metrics, slot, t, dt, &slot.x.clone());
        }
    }

    /// The metrics' values of vessel `i`, in the order they were set (NaN where a window held
    /// no sample).
    pub fn metric_values(&self, i: usize) -> CoreResult<Vec<f64>> {
        self.check_index(i)?;
        Ok(self.metrics.iter().zip(&self.slots[i].metrics).map(|(m, a)| m.value(a)).collect())
    }

    /// Re-derive every vessel's RNG stream from (`seed`, `group`, `first_index` + i): a fleet
    /// that is group `group` of a run, or a shard starting at global index `first_index`.
    pub fn set_rng_streams(&mut self, seed: u64, group: u64, first_index: u64) {
        self.seed = seed;
        self.group = group;
        self.first_index = first_index;
        for (i, s) in self.slots.iter_mut().enumerate() {
            s.rng = vessel_rng(seed, group, first_index + i as u64);
        }
    }

    /// Give vessel `i` the RNG stream of global index `index` of its group (a vessel rerun
    /// alone, or picked out of a campaign, draws exactly what it drew there).
    pub fn set_vessel_stream(&mut self, i: usize, index: u64) -> CoreResult<()> {
        self.check_index(i)?;
        self.slots[i].rng = vessel_rng(self.seed, self.group, index);
        Ok(())
    }

    /// Number of vessels.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// True for an empty fleet.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Step settings.
    pub fn config(&self) -> StepConfig {
        self.config
    }

    /// Seed of the per-vessel RNG streams.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// (group, global index of vessel 0) of the RNG streams.
    pub fn streams(&self) -> (u64, u64) {
        (self.group, self.first_index)
    }

    /// Simulation time t = k·dt (s), computed from the step count, not accumulated.
    pub fn t(&self) -> f64 {
        self.steps_done as f64 * self.config.dt
    }

    /// Steps taken so far.
    pub fn steps_done(&self) -> u64 {
        self.steps_done
    }

    /// Step on a dedicated pool of `threads` threads, 1 ..= [`crate::threads::max_threads`]
    /// (None: rayon's global pool, which honours `RAYON_NUM_THREADS`, checked here).
    pub fn set_threads(&mut self, threads: Option<usize>) -> CoreResult<()> {
        self.pool = match threads {
            None => {
                crate::threads::check_rayon_num_threads()?;
                None
            }
            Some(n) => {
                let n = crate::threads::check_threads("threads", n)?;
                Some(Arc::new(rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| CoreError::Io {
                    context: "building the thread pool".into(),
                    message: e.to_string(),
                })?))
            }
        };
        Ok(())
    }

    /// True if [`Fleet::step`] evaluates vessels in SIMD lanes: the model has a lane form and
    /// [`Fleet::set_lanes`] did not turn them off.
    pub fn in_lanes(&self) -> bool {
        <V::Lanes as LaneForm<V>>::ACTIVE && self.lanes
    }

    /// Step vessel by vessel (`false`) even where the model has a lane form, or in lanes again
    /// (`true`, the default): for comparing the two paths (benches, tests). The model's `f64`
    /// form then computes sin/cos with `f64::sin_cos`, so results differ at round-off.
    pub fn set_lanes(&mut self, on: bool) {
        self.lanes = on;
    }

    /// `x` must be finite and, with the current the vessel's disturbances impose at t, inside
    /// its model's domain.
    fn check_state(&self, i: usize, x: &V::State) -> CoreResult<()> {
        let model = self.model_of(i)?;
        if let Some(k) = x.as_slice().iter().position(|v| !v.is_finite()) {
            return Err(CoreError::OutOfRange {
                name: format!("state[{i}].{}", model.info().states[k].name),
                value: x.as_slice()[k],
                allowed: "finite".into(),
            });
        }
        let current = environment_loads(model, &self.slots[i].disturbances, self.t(), x).current_ned;
        if let Err(reason) = model.check_domain(x, &current) {
            return Err(CoreError::Parameter { key: format!("state of vessel {i}"), message: reason });
        }
        Ok(())
    }

    fn check_index(&self, i: usize) -> CoreResult<()> {
        if i < self.slots.len() {
            Ok(())
        } else {
            Err(CoreError::VesselIndex { index: i, n: self.slots.len() })
        }
    }

    /// State of vessel `i`.
    pub fn state(&self, i: usize) -> CoreResult<&V::State> {
        self.check_index(i)?;
        Ok(&self.slots[i].x)
    }

    /// Set the state of vessel `i`; it must be finite and inside the model's domain. Resets the
    /// integrator memory and a diverged status.
    pub fn set_state(&mut self, i: usize, x: V::State) -> CoreResult<()> {
        self.check_state(i, &x)?;
        let slot = &mut self.slots[i];
        slot.x = x;
        slot.memory.reset();
        slot.status = VesselStatus::Active;
        Ok(())
    }

    /// Input (held command) of vessel `i`.
    pub fn input(&self, i: usize) -> CoreResult<&V::Input> {
        self.check_index(i)?;
        Ok(&self.slots[i].u)
    }

    /// Set the command of vessel `i` (held until changed or overwritten by its controller).
    pub fn set_input(&mut self, i: usize, u: V::Input) -> CoreResult<()> {
        self.check_index(i)?;
        if let Some(k) = u.as_slice().iter().position(|v| !v.is_finite()) {
            return Err(CoreError::OutOfRange {
                name: format!("input[{i}].{}", self.model().info().inputs[k].name),
                value: u.as_slice()[k],
                allowed: "finite".into(),
            });
        }
        self.slots[i].u = u;
        Ok(())
    }

    /// Status of vessel `i`.
    pub fn status(&self, i: usize) -> CoreResult<&VesselStatus> {
        self.check_index(i)?;
        Ok(&self.slots[i].status)
    }

    /// Give vessel `i` a controller (replacing any); `None` removes it.
    pub fn set_controller(&mut self, i: usize, c: Option<Box<dyn Controller>>) -> CoreResult<()> {
        self.check_index(i)?;
        self.slots[i].controller = c;
        Ok(())
    }

    /// Add a disturbance to vessel `i`.
    pub fn add_disturbance(&mut self, i: usize, d: Box<dyn Disturbance>) -> CoreResult<()> {
        self.check_index(i)?;
        self.slots[i].disturbances.push(d);
        Ok(())
    }

    /// Remove every disturbance of vessel `i`.
    pub fn clear_disturbances(&mut self, i: usize) -> CoreResult<()> {
        self.check_index(i)?;
        self.slots[i].disturbances.clear();
        Ok(())
    }

    /// The fleet between steps, for pickling ([`crate::saved`]): every vessel's state, commands,
    /// integrator history, status, stream position, controller and disturbances. An error
    /// names a controller or disturbance that cannot be saved, or metrics (a scenario run's,
    /// which are not saved).
    pub fn save(&self) -> CoreResult<FleetData> {
        if !self.metrics.is_empty() {
            return Err(CoreError::Parameter {
                key: "save".into(),
                message: "a fleet computing metrics cannot be saved".into(),
            });
        }
        let cannot = |i: usize, what: &str, name: &str| CoreError::Parameter {
            key: "save".into(),
            message: format!("vessel {i}: the {what} '{name}' cannot be saved"),
        };
        let mut vessels = Vec::with_capacity(self.slots.len());
        for (i, slot) in self.slots.iter().enumerate() {
            let controller = match &slot.controller {
                Some(c) => Some(c.save().ok_or_else(|| cannot(i, "controller", c.name()))?),
                None => None,
            };
            let disturbances = slot
                .disturbances
                .iter()
                .map(|d| d.save().ok_or_else(|| cannot(i, "disturbance", d.name())))
                .collect::<CoreResult<Vec<_>>>()?;
            vessels.push(VesselData {
                x: slot.x.as_slice().to_vec(),
                u: slot.u.as_slice().to_vec(),
                previous_derivative: slot.memory.previous().map(|d| d.as_slice().to_vec()),
                controller,
                disturbances,
                rng: RngData {
                    key: slot.rng.get_seed(),
                    stream: slot.rng.get_stream(),
                    word_pos: slot.rng.get_word_pos(),
                },
                status: match &slot.status {
                    VesselStatus::Active => StatusData::Active,
                    VesselStatus::Diverged { t, reason, rejected } => {
                        StatusData::Diverged { t: *t, reason: reason.clone(), rejected: rejected.clone() }
                    }
                },
            });
        }
        Ok(FleetData {
            n: self.slots.len(),
            steps_done: self.steps_done,
            seed: self.seed,
            group: self.group,
            first_index: self.first_index,
            lanes: self.lanes,
            vessels,
        })
    }

    /// Put back what [`Fleet::save`] saved, on a fleet rebuilt with the same models and
    /// settings; `restorer` turns the saved controllers and disturbances back into objects. An
    /// error (a different vessel count or state size, damaged data) leaves the fleet unchanged.
    pub fn restore(&mut self, data: &FleetData, restorer: &dyn Restorer) -> CoreResult<()> {
        let damaged = |message: String| CoreError::Parameter { key: "saved".into(), message };
        if data.n != self.slots.len() || data.vessels.len() != data.n {
            return Err(damaged(format!(
                "saved for {} vessels ({} saved), restored into a fleet of {}",
                data.n,
                data.vessels.len(),
                self.slots.len()
            )));
        }
        let (nx, nu) = (V::State::DIM, V::Input::DIM);
        let mut slots = Vec::with_capacity(data.n);
        for (i, v) in data.vessels.iter().enumerate() {
            let status_fits = match &v.status {
                StatusData::Active => true,
                StatusData::Diverged { rejected, .. } => rejected.is_empty() || rejected.len() == nx,
            };
            let sizes_fit = v.x.len() == nx
                && v.u.len() == nu
                && v.previous_derivative.as_ref().is_none_or(|d| d.len() == nx)
                && status_fits;
            if !sizes_fit {
                return Err(damaged(format!("vessel {i}: its saved state does not fit the model")));
            }
            let mut rng = ChaCha8Rng::from_seed(v.rng.key);
            rng.set_stream(v.rng.stream);
            rng.set_word_pos(v.rng.word_pos);
            slots.push(VesselSlot {
                x: V::State::from_slice(&v.x),
                u: V::Input::from_slice(&v.u),
                memory: IntegratorState::with_previous(v.previous_derivative.as_deref().map(V::State::from_slice)),
                controller: v.controller.as_ref().map(|c| restorer.controller(c)).transpose()?,
                disturbances: v.disturbances.iter().map(|d| restorer.disturbance(d)).collect::<CoreResult<_>>()?,
                held: HeldLoads::NONE,
                rng,
                status: match &v.status {
                    StatusData::Active => VesselStatus::Active,
                    StatusData::Diverged { t, reason, rejected } => {
                        VesselStatus::Diverged { t: *t, reason: reason.clone(), rejected: rejected.clone() }
                    }
                },
                metrics: Vec::new(),
            });
        }
        self.slots = slots;
        self.steps_done = data.steps_done;
        self.seed = data.seed;
        self.group = data.group;
        self.first_index = data.first_index;
        self.lanes = data.lanes;
        self.metrics = Arc::new([]);
        Ok(())
    }

    /// Advance every active vessel by `n_steps` steps. Vessels are independent, so each task
    /// runs all `n_steps` of its vessels; the result is bit-identical for any thread count.
    pub fn step(&mut self, n_steps: u64) {
        if n_steps == 0 {
            return;
        }
        if self.in_lanes() {
            return self.step_lanes(n_steps);
        }
        let models: &[V] = &self.models;
        let stride = usize::from(self.per_vessel);
        let config = self.config;
        let k0 = self.steps_done;
        let metrics: &[MetricSpec] = &self.metrics;
        let slots = &mut self.slots;
        let mut work = move || {
            slots.par_iter_mut().enumerate().with_min_len(MIN_VESSELS_PER_TASK).for_each(|(i, slot)| {
                let model = &models[i * stride];
                match config.method {
                    Method::Euler => advance_vessel(model, &ForwardEuler, metrics, config.dt, k0, n_steps, slot),
                    Method::AdamsBashforth2 => {
                        advance_vessel(model, &AdamsBashforth2, metrics, config.dt, k0, n_steps, slot)
                    }
                    Method::Heun => advance_vessel(model, &HeunRk2, metrics, config.dt, k0, n_steps, slot),
                    Method::Rk4 => advance_vessel(model, &ClassicRk4, metrics, config.dt, k0, n_steps, slot),
                }
            });
        };
        match &self.pool {
            Some(pool) => pool.install(work),
            None => work(),
        }
        self.steps_done += n_steps;
    }

    /// [`Fleet::step`] for a model with a lane form: chunks of W vessels (the SIMD path's width)
    /// stepped together, each chunk a task of its own.
    fn step_lanes(&mut self, n_steps: u64) {
        let level = simd_level();
        let w = level.width();
        let models: &[V] = &self.models;
        let stride = usize::from(self.per_vessel);
        let config = self.config;
        let (dt, k0, n) = (config.dt, self.steps_done, n_steps);
        let metrics: &[MetricSpec] = &self.metrics;
        let slots = &mut self.slots;
        let mut work = move || {
            slots.par_chunks_mut(w).enumerate().with_min_len(MIN_VESSELS_PER_TASK.div_ceil(w)).for_each(
                |(c, slots)| {
                    let first = c * w;
                    match config.method {
                        Method::Euler => dispatch_at(
                            level,
                            LaneChunk { models, stride, first, slots, method: ForwardEuler, metrics, dt, k0, n },
                        ),
                        Method::AdamsBashforth2 => dispatch_at(
                            level,
                            LaneChunk { models, stride, first, slots, method: AdamsBashforth2, metrics, dt, k0, n },
                        ),
                        Method::Heun => dispatch_at(
                            level,
                            LaneChunk { models, stride, first, slots, method: HeunRk2, metrics, dt, k0, n },
                        ),
                        Method::Rk4 => dispatch_at(
                            level,
                            LaneChunk { models, stride, first, slots, method: ClassicRk4, metrics, dt, k0, n },
                        ),
                    }
                },
            );
        };
        match &self.pool {
            Some(pool) => pool.install(work),
            None => work(),
        }
        self.steps_done += n_steps;
    }

    /// Fill a snapshot of the whole fleet at the current time.
    pub fn snapshot(&self, snap: &mut Snapshot) {
        self.snapshot_rows(None, snap)
    }

    /// Snapshot of the vessels at `rows` (None: every vessel), in that order; rows out of range
    /// are skipped.
    pub fn snapshot_rows(&self, rows: Option<&[usize]>, snap: &mut Snapshot) {
        let all = self.slots.len();
        let n = rows.map_or(all, |r| r.iter().filter(|&&i| i < all).count());
        let nx = V::State::DIM;
        let nu = V::Input::DIM;
        snap.t = self.t();
        snap.step = self.steps_done;
        snap.states.resize(n * nx, 0.0);
        snap.inputs.resize(n * nu, 0.0);
        snap.eta.resize(n, [0.0; 6]);
        snap.nu.resize(n, [0.0; 6]);
        snap.diverged.resize(n, false);
        snap.extras.resize_with(n, Vec::new);
        let t = self.t();
        let stride = usize::from(self.per_vessel);
        let mut fill = |k: usize, i: usize| {
            let s = &self.slots[i];
            let model = &self.models[i * stride];
            snap.states[k * nx..(k + 1) * nx].copy_from_slice(s.x.as_slice());
            snap.inputs[k * nu..(k + 1) * nu].copy_from_slice(s.u.as_slice());
            let eta = model.eta(&s.x);
            snap.eta[k] = eta;
            snap.nu[k] = model.nu(&s.x);
            snap.diverged[k] = s.status.is_diverged();
            let extras = &mut snap.extras[k];
            extras.clear();
            if let Some(c) = &s.controller {
                c.recorded(extras);
            }
            for d in &s.disturbances {
                d.recorded(t, &eta, extras);
            }
        };
        match rows {
            None => (0..all).for_each(|i| fill(i, i)),
            Some(r) => r.iter().filter(|&&i| i < all).enumerate().for_each(|(k, &i)| fill(k, i)),
        }
    }

    /// Run `n_steps` steps, recording every `every` steps; see [`run_lockstep`].
    pub fn run(
        &mut self,
        n_steps: u64,
        every: u64,
        recorder: Option<&mut dyn Recorder>,
        progress: &mut dyn FnMut(u64, usize),
        cancel: &AtomicBool,
    ) -> CoreResult<RunReport> {
        let start = Instant::now();
        run_lockstep(&mut [self as &mut dyn AnyFleet], n_steps, every, recorder, progress, cancel)?;
        Ok(self.report(n_steps, start.elapsed().as_secs_f64()))
    }

    /// How many vessels have diverged.
    pub fn n_diverged(&self) -> usize {
        self.slots.iter().filter(|s| s.status.is_diverged()).count()
    }

    /// Summary after a run of `steps` steps taking `wall_s` seconds.
    pub fn report(&self, steps: u64, wall_s: f64) -> RunReport {
        let diverged: Vec<(usize, f64, String)> = self
            .slots
            .iter()
            .enumerate()
            .filter_map(|(i, s)| match &s.status {
                VesselStatus::Diverged { t, reason, .. } => Some((i, *t, reason.clone())),
                VesselStatus::Active => None,
            })
            .collect();
        let vessel_steps = steps as f64 * self.slots.len() as f64;
        RunReport {
            vessels: self.slots.len(),
            steps,
            t_end: self.t(),
            wall_s,
            vessel_steps_per_s: if wall_s > 0.0 { vessel_steps / wall_s } else { f64::INFINITY },
            diverged,
        }
    }
}

/// What a run did.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunReport {
    /// Fleet size.
    pub vessels: usize,
    /// Steps taken in the run.
    pub steps: u64,
    /// Simulation time at the end (s).
    pub t_end: f64,
    /// Wall-clock time (s).
    pub wall_s: f64,
    /// Throughput.
    pub vessel_steps_per_s: f64,
    /// Diverged vessels: (index, time, reason).
    pub diverged: Vec<(usize, f64, String)>,
}

/// The loads of a vessel's disturbances that do not change within a step
/// ([`Disturbance::loads_vary_within_step`] false), summed once per step after they advanced,
/// and whether any of its disturbances must still be evaluated at every integrator stage.
#[derive(Clone, Copy, Debug)]
struct HeldLoads {
    loads: Loads,
    varying: bool,
}

impl HeldLoads {
    /// Before the first step: nothing held, everything evaluated per stage.
    const NONE: HeldLoads = HeldLoads { loads: Loads::ZERO, varying: true };
}

/// Environment: advance the disturbances' own state over [t, t + dt] with the vessel's RNG
/// stream, show them the step's starting pose ([`Disturbance::begin_step`]), then sum the
/// loads of those that hold them over the step at (t, x).
#[inline(always)]
fn environment_stage<V: Vessel>(model: &V, slot: &mut VesselSlot<V>, t: f64, dt: f64, x: &V::State) {
    if slot.disturbances.is_empty() {
        return;
    }
    // summed in place (a local copied into the slot costs store-forwarding stalls: the dynamic
    // calls write it 8 bytes at a time, the copy reads it 32 at a time)
    let held = &mut slot.held;
    held.loads = Loads::ZERO;
    held.varying = false;
    // bit i < 63: disturbance i holds its loads; bit 63: one of the others does (asked again)
    let mut holding = 0u64;
    let mut pose = None;
    for (i, d) in slot.disturbances.iter_mut().enumerate() {
        d.advance(t, dt, &mut slot.rng);
        if d.uses_begin_step() {
            let (eta, nu) = *pose.get_or_insert_with(|| (model.eta(x), model.nu(x)));
            d.begin_step(t, &eta, &nu);
        }
        if d.loads_vary_within_step() {
            held.varying = true;
        } else {
            holding |= 1 << i.min(63);
        }
    }
    if holding != 0 {
        let (eta, nu) = pose.unwrap_or_else(|| (model.eta(x), model.nu(x)));
        for (i, d) in slot.disturbances.iter().enumerate() {
            let holds = if i < 63 { holding & (1 << i) != 0 } else { !d.loads_vary_within_step() };
            if holds {
                d.add_loads(t, &eta, &nu, &mut held.loads);
            }
        }
    }
}

/// The loads at one integrator stage (t, x): the held ones plus those of the disturbances that
/// vary within the step.
#[inline(always)]
fn stage_loads<V: Vessel>(
    model: &V,
    disturbances: &[Box<dyn Disturbance>],
    held: &HeldLoads,
    t: f64,
    x: &V::State,
) -> Loads {
    let mut loads = held.loads;
    if held.varying {
        let (eta, nu) = (model.eta(x), model.nu(x));
        for d in disturbances {
            if d.loads_vary_within_step() {
                d.add_loads(t, &eta, &nu, &mut loads);
            }
        }
    }
    loads
}

/// Sum the loads of all a vessel's disturbances at (t, x) (outside a step).
#[inline(always)]
pub(crate) fn environment_loads<V: Vessel>(
    model: &V,
    disturbances: &[Box<dyn Disturbance>],
    t: f64,
    x: &V::State,
) -> Loads {
    let mut loads = Loads::ZERO;
    if !disturbances.is_empty() {
        let eta = model.eta(x);
        let nu = model.nu(x);
        for d in disturbances {
            d.add_loads(t, &eta, &nu, &mut loads);
        }
    }
    loads
}

/// Steps k0 .. k0 + n of one vessel with integrator `method` (dispatched once, outside the loop).
///
/// Each step is a short list of named stages: control (sample and hold), environment (advance
/// the disturbances' own state), integrate (ν̇ and η̇ with the environment loads at every stage),
/// project, check. State and input are kept in locals over the loop and written back at the end.
#[inline(always)]
fn advance_vessel<V: Vessel, I: Integrator>(
    model: &V,
    method: &I,
    metrics: &[MetricSpec],
    dt: f64,
    k0: u64,
    n: u64,
    slot: &mut VesselSlot<V>,
) {
    if slot.status.is_diverged() {
        return;
    }
    let mut x = slot.x;
    let mut u = slot.u;
    for k in k0..k0 + n {
        let t = k as f64 * dt;
        if let Some(c) = slot.controller.as_mut() {
            control_stage(model, c.as_mut(), &slot.disturbances, t, dt, &x, &mut u);
        }
        environment_stage(model, slot, t, dt, &x);
        let (mut next, current) =
            integrate_stage(model, method, &slot.disturbances, &slot.held, &mut slot.memory, t, dt, &x, &u);
        model.normalize(&mut next);
        if let Err(status) = check_stage(model, &next, &current, (k + 1) as f64 * dt) {
            slot.status = status;
            break;
        }
        x = next;
        if !metrics.is_empty() {
            slot.u = u;
            sample_metrics(model, metrics, slot, (k + 1) as f64 * dt, dt, &x);
        }
    }
    slot.x = x;
    slot.u = u;
}

/// Metrics: add the sample of state `x` (with the slot's held commands and controller) at `t`.
#[inline(always)]
fn sample_metrics<V: Vessel>(
    model: &V,
    metrics: &[MetricSpec],
    slot: &mut VesselSlot<V>,
    t: f64,
    dt: f64,
    x: &V::State,
) {
    let (eta, nu) = (model.eta(x), model.nu(x));
    let view = SampleView {
        t,
        dt,
        x: x.as_slice(),
        u: slot.u.as_slice(),
        eta: &eta,
        nu: &nu,
        reference: reference_of(slot.controller.as_deref()),
    };
    for (m, acc) in metrics.iter().zip(slot.metrics.iter_mut()) {
        m.update(acc, &view);
    }
}

/// Control: the controller sees the state at the start of the step, with the disturbances'
/// measurement offsets (e.g. wave-frequency motion) added to the pose; its command is held.
#[inline(always)]
fn control_stage<V: Vessel>(
    model: &V,
    c: &mut dyn Controller,
    disturbances: &[Box<dyn Disturbance>],
    t: f64,
    dt: f64,
    x: &V::State,
    u: &mut V::Input,
) {
    let mut eta = model.eta(x);
    if !disturbances.is_empty() {
        let mut offset = [0.0; 6];
        for d in disturbances {
            d.add_measurement_offset(t, &mut offset);
        }
        for (e, o) in eta.iter_mut().zip(offset) {
            *e += o;
        }
    }
    let nu = model.nu(x);
    let mut wind = None;
    if c.uses_wind() {
        // the sensor on the craft: the true pose and velocity, not the measured pose
        let pose = model.eta(x);
        for w in disturbances.iter().filter_map(|d| d.wind_loads(t, &pose, &nu)) {
            let sum = wind.get_or_insert([0.0; 6]);
            for (s, v) in sum.iter_mut().zip(w) {
                *s += v;
            }
        }
    }
    let obs = Observation { t, eta: &eta, nu: &nu, state: x.as_slice(), wind };
    c.control(t, dt, &obs, u.as_mut_slice());
}

/// Integrate one step; the undisturbed case skips the loads entirely. Returns the next state
/// and the ocean current of the step's last stage (for the domain check; currents do not depend
/// on the state and are constant or held over a step).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn integrate_stage<V: Vessel, I: Integrator>(
    model: &V,
    method: &I,
    disturbances: &[Box<dyn Disturbance>],
    held: &HeldLoads,
    memory: &mut IntegratorState<V::State>,
    t: f64,
    dt: f64,
    x: &V::State,
    u: &V::Input,
) -> (V::State, [f64; 3]) {
    if disturbances.is_empty() {
        let next = method.step(
            memory,
            t,
            x,
            dt,
            #[inline(always)]
            |ts, xs| model.derivative(ts, xs, u, &Loads::ZERO),
        );
        (next, [0.0; 3])
    } else {
        let mut current = [0.0; 3];
        let next = method.step(
            memory,
            t,
            x,
            dt,
            #[inline(always)]
            |ts, xs| {
                let loads = stage_loads(model, disturbances, held, ts, xs);
                current = loads.current_ned;
                model.derivative(ts, xs, u, &loads)
            },
        );
        (next, current)
    }
}

/// Check: a non-finite state or one outside the model's domain (with the water's velocity
/// `current_ned`) freezes the vessel at its last valid state from time `t_next`.
#[inline(always)]
fn check_stage<V: Vessel>(model: &V, next: &V::State, current_ned: &[f64; 3], t_next: f64) -> Result<(), VesselStatus> {
    if !next.all_finite() {
        return Err(non_finite_status(model, next, t_next));
    }
    model.check_domain(next, current_ned).map_err(|reason| domain_status(next, t_next, reason))
}

/// The status of a vessel that left its model's domain (kept out of the hot loop).
#[cold]
#[inline(never)]
fn domain_status<S: StateVector>(x: &S, t: f64, reason: String) -> VesselStatus {
    VesselStatus::Diverged { t, reason, rejected: x.as_slice().to_vec() }
}

/// The status of a vessel whose state turned non-finite (kept out of the hot loop).
#[cold]
#[inline(never)]
fn non_finite_status<V: Vessel>(model: &V, x: &V::State, t: f64) -> VesselStatus {
    let idx = x.as_slice().iter().position(|v| !v.is_finite()).unwrap_or(0);
    let name = model.info().states.get(idx).map(|s| s.name).unwrap_or("?");
    VesselStatus::Diverged { t, reason: format!("non-finite state '{name}'"), rejected: x.as_slice().to_vec() }
}
