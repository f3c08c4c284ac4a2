//! The fleet's lane path: a model with a [`LaneForm`] is stepped W vessels at a time (4 on
//! AVX2 and the baseline, 8 on AVX-512), element j of the W states in one SIMD vector.
//!
//! The stages are those of the vessel-by-vessel path. Control (sample and hold), the
//! disturbances' own state and metrics stay per vessel: their trait objects see each vessel's
//! state, taken out of the lanes. Loads held over a step are gathered into lanes once per step;
//! loads that vary within it are evaluated in the lanes where they are flow loads (a wind on
//! tabulated coefficients, [`crate::flow_load`]) and else gathered per vessel at every
//! integrator stage. The derivative, the integrator and the checks run in lanes. A vessel that diverges
//! is frozen inside its lane (a masked select keeps its last valid state) while the others go on.
//!
//! A short last chunk is padded with copies of its last vessel, computed and discarded. Lanes
//! never mix, so a vessel's result is independent of its lane and of its neighbours: bit-identical
//! for any thread count, chunking or shard layout.

use super::{
    check_stage, control_stage, domain_status, environment_stage, sample_metrics, stage_loads, VesselSlot, VesselStatus,
};
use crate::flow_load::{FlowLanes, FlowLoad};
use crate::integrator::{Integrator, IntegratorState};
use crate::lane_form::{InputOf, LaneForm, RealLoads, StateOf};
use crate::lanes::{Isa, LaneKernel, Lanes, Mask, Real, RealVector};
use crate::metric::MetricSpec;
use crate::vessel::{StateVector, Vessel};

/// Steps `k0 .. k0 + n` of one chunk of at most W vessels (`slots`, fleet index `first` on).
pub(super) struct LaneChunk<'a, V: Vessel, M: Integrator> {
    /// The fleet's models: one shared (`stride` 0) or one per vessel (`stride` 1).
    pub models: &'a [V],
    pub stride: usize,
    pub first: usize,
    pub slots: &'a mut [VesselSlot<V>],
    pub method: M,
    pub metrics: &'a [MetricSpec],
    pub dt: f64,
    pub k0: u64,
    pub n: u64,
}

impl<V: Vessel, M: Integrator> LaneKernel for LaneChunk<'_, V, M> {
    type Output = ();
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) {
        step_chunk(isa, self)
    }
}

type LaneState<V, I> = StateOf<V, Lanes<I>>;

/// W vectors as lanes: lane i holds `xs[i]`.
#[inline(always)]
fn gather<I: Isa, X: StateVector>(isa: I, xs: &[X; 8]) -> X::Of<Lanes<I>> {
    let mut out = X::Of::<Lanes<I>>::filled(Lanes::splat(isa, 0.0));
    let mut a = [0.0; 8];
    for j in 0..X::DIM {
        for (ai, x) in a.iter_mut().zip(xs).take(I::W) {
            *ai = x.as_slice()[j];
        }
        out[j] = Lanes::from_array(isa, &a);
    }
    out
}

/// The lanes back into W vectors.
#[inline(always)]
fn scatter<I: Isa, X: StateVector>(v: &X::Of<Lanes<I>>, out: &mut [X; 8]) {
    for j in 0..X::DIM {
        let a = v[j].to_array();
        for (o, aj) in out.iter_mut().zip(a).take(I::W) {
            o.as_mut_slice()[j] = aj;
        }
    }
}

/// Lane i set where `flags[i]`.
#[inline(always)]
fn mask_of<I: Isa>(isa: I, flags: &[bool; 8]) -> Mask<I> {
    let mut a = [0.0; 8];
    for (ai, &f) in a.iter_mut().zip(flags) {
        *ai = if f { 1.0 } else { 0.0 };
    }
    Lanes::splat(isa, 0.5).lt(Lanes::from_array(isa, &a))
}

/// The lanes of `m` as flags.
#[inline(always)]
fn flags_of<I: Isa>(isa: I, m: Mask<I>) -> [bool; 8] {
    let a = Lanes::select(m, Lanes::splat(isa, 1.0), Lanes::splat(isa, 0.0)).to_array();
    let mut out = [false; 8];
    for (o, v) in out.iter_mut().zip(a) {
        *o = v == 1.0;
    }
    out
}

/// Per lane: every element finite (v·0 is 0 exactly for finite v, NaN otherwise).
#[inline(always)]
fn finite<R: Real, X: RealVector<R>>(x: &X) -> R::Mask {
    let mut s = x[0] * 0.0;
    for j in 1..X::DIM {
        s = s + x[j] * 0.0;
    }
    s.eq(s.lit(0.0))
}

/// Where `m`: `a`, else `b`, element by element.
#[inline(always)]
fn select<R: Real, X: RealVector<R>>(m: R::Mask, a: &X, b: &X) -> X {
    let mut out = *b;
    for j in 0..X::DIM {
        out[j] = R::select(m, a[j], b[j]);
    }
    out
}

/// A chunk's vessels for their loads: each lane's model, the slots (disturbances) and which
/// lanes are live.
type ChunkVessels<'a, 'b, V> = (&'a [&'b V; 8], &'a [VesselSlot<V>], &'a [bool; 8]);

/// What the derivative of a chunk reads besides the state.
struct Rhs<'a, 'b, V: Vessel, I: Isa> {
    coef: &'a <V::Lanes as LaneForm<V>>::Coef<Lanes<I>>,
    u: &'a InputOf<V, Lanes<I>>,
    /// The vessels' disturbances, if any acts on the chunk.
    disturbed: Option<ChunkVessels<'a, 'b, V>>,
    /// The loads held over the step, and whether some lane's disturbances vary within it.
    held: &'a RealLoads<Lanes<I>>,
    varying: bool,
    /// The varying loads as flow loads of the lanes, if they all are (evaluated here, in lanes).
    flow: Option<FlowLanes<'a, Lanes<I>>>,
    isa: I,
}

impl<V: Vessel, I: Isa> Rhs<'_, '_, V, I> {
    /// ẋ of every lane at (t, x), and the current the lanes' vessels are in (one call of the
    /// derivative, so it is inlined once per integrator stage).
    #[inline(always)]
    fn eval(&self, t: f64, x: &LaneState<V, I>) -> (LaneState<V, I>, [Lanes<I>; 3]) {
        // no closure here: a closure is compiled without the instruction set's target features
        // once it is too large to inline, and every intrinsic in it becomes a call
        let loads = match (&self.disturbed, &self.flow) {
            (None, _) => None,
            (Some(_), Some(f)) => Some(with_flow::<V, I>(self.held, f, x)),
            (Some((models, slots, live)), None) if self.varying => {
                Some(lane_loads(self.isa, models, slots, live, t, x))
            }
            (Some(_), None) => Some(*self.held),
        };
        let d = if <V::Lanes as LaneForm<V>>::INLINE {
            lane_derivative::<V, I>(self.coef, t, x, self.u, loads.as_ref())
        } else {
            self.isa.outline(
                #[inline(always)]
                |_| lane_derivative::<V, I>(self.coef, t, x, self.u, loads.as_ref()),
            )
        };
        let zero = Lanes::splat(self.isa, 0.0);
        (d, loads.map_or([zero; 3], |l| l.current_ned))
    }
}

/// The model's lane derivative: inlined into the chunk's kernel when optimised; a call of its own
/// in debug builds, whose unoptimised frames (a stack slot per temporary of every inlined copy)
/// would otherwise outgrow a 2 MiB thread stack for the 6-DOF models.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn lane_derivative<V: Vessel, I: Isa>(
    c: &<V::Lanes as LaneForm<V>>::Coef<Lanes<I>>,
    t: f64,
    x: &LaneState<V, I>,
    u: &InputOf<V, Lanes<I>>,
    loads: Option<&RealLoads<Lanes<I>>>,
) -> LaneState<V, I> {
    <V::Lanes as LaneForm<V>>::derivative(c, t, x, u, loads)
}

/// The held loads plus the lanes' flow loads at the stage's state `x`.
#[inline(always)]
fn with_flow<V: Vessel, I: Isa>(
    held: &RealLoads<Lanes<I>>,
    flow: &FlowLanes<'_, Lanes<I>>,
    x: &LaneState<V, I>,
) -> RealLoads<Lanes<I>> {
    let mut l = *held;
    if let Some([psi, u, v]) = <V::Lanes as LaneForm<V>>::heading_and_velocity(x) {
        let [fx, fy, fn_] = flow.loads(psi, u, v);
        l.tau[0] += fx;
        l.tau[1] += fy;
        l.tau[5] += fn_;
    }
    l
}

/// The loads that vary within this step as flow loads of the lanes: `Some` if the model says
/// its heading and velocity and every such disturbance of a live vessel is a flow load, at most
/// one per vessel (the lanes of dead vessels and of vessels without one load nothing).
#[inline(always)]
fn flow_lanes<'s, V: Vessel, I: Isa>(
    isa: I,
    slots: &'s [VesselSlot<V>],
    live: &[bool; 8],
) -> Option<FlowLanes<'s, Lanes<I>>> {
    let zero = StateOf::<V, f64>::filled(0.0);
    <V::Lanes as LaneForm<V>>::heading_and_velocity(&zero)?;
    let mut loads = [FlowLoad::NONE; 8];
    for (i, slot) in slots.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let mut found = false;
        for d in slot.disturbances.iter().filter(|d| d.loads_vary_within_step()) {
            match d.flow_load() {
                Some(f) if !found => {
                    loads[i] = f;
                    found = true;
                }
                _ => return None,
            }
        }
    }
    Some(FlowLanes::gather(isa, &loads[..slots.len()]))
}

/// The environmental loads of each live vessel at the stage (t, its state in `x`), as lanes.
#[inline(always)]
fn lane_loads<V: Vessel, I: Isa>(
    isa: I,
    models: &[&V; 8],
    slots: &[VesselSlot<V>],
    live: &[bool; 8],
    t: f64,
    x: &LaneState<V, I>,
) -> RealLoads<Lanes<I>> {
    let mut states = [V::State::zeros(); 8];
    scatter::<I, V::State>(x, &mut states);
    let mut tau = [[0.0; 8]; 6];
    let mut current = [[0.0; 8]; 3];
    for (i, slot) in slots.iter().enumerate() {
        if live[i] && !slot.disturbances.is_empty() {
            let l = stage_loads(models[i], &slot.disturbances, &slot.held, t, &states[i]);
            for (tj, v) in tau.iter_mut().zip(l.tau) {
                tj[i] = v;
            }
            for (cj, v) in current.iter_mut().zip(l.current_ned) {
                cj[i] = v;
            }
        }
    }
    loads_lanes(isa, &tau, &current)
}

/// Loads as lanes from their components lane by lane.
#[inline(always)]
fn loads_lanes<I: Isa>(isa: I, tau: &[[f64; 8]; 6], current: &[[f64; 8]; 3]) -> RealLoads<Lanes<I>> {
    let zero = Lanes::splat(isa, 0.0);
    let mut out = RealLoads { tau: [zero; 6], current_ned: [zero; 3] };
    for (o, a) in out.tau.iter_mut().zip(tau) {
        *o = Lanes::from_array(isa, a);
    }
    for (o, a) in out.current_ned.iter_mut().zip(current) {
        *o = Lanes::from_array(isa, a);
    }
    out
}

/// The status of a vessel whose lane failed the finite or domain check (kept out of the hot
/// loop): the vessel-by-vessel check gives the reason.
#[cold]
#[inline(never)]
fn rejected<V: Vessel>(model: &V, x: &V::State, current_ned: &[f64; 3], t: f64) -> VesselStatus {
    match check_stage(model, x, current_ned, t) {
        Err(status) => status,
        // the lane and scalar forms differ at round-off (sin/cos) exactly on the domain boundary
        Ok(()) => domain_status(x, t, "left the model's domain (at round-off from its boundary)".to_string()),
    }
}

#[inline(always)]
fn step_chunk<V: Vessel, M: Integrator, I: Isa>(isa: I, chunk: LaneChunk<'_, V, M>) {
    let LaneChunk { models, stride, first, slots, method, metrics, dt, k0, n } = chunk;
    let k = slots.len();
    debug_assert!(k >= 1 && k <= I::W);
    let mut live = [false; 8];
    for (l, s) in live.iter_mut().zip(slots.iter()) {
        *l = !s.status.is_diverged();
    }
    if !live.contains(&true) {
        return;
    }
    let was_live = live;
    let model_refs: [&V; 8] = std::array::from_fn(|i| &models[(first + i.min(k - 1)) * stride]);
    let coef = <V::Lanes as LaneForm<V>>::coef(isa, &model_refs[..I::W]);

    // states, held commands and integrator history as lanes; padding lanes copy the last vessel
    let mut states = [slots[k - 1].x; 8];
    let mut inputs = [slots[k - 1].u; 8];
    let mut history = [slots[k - 1].memory.previous().copied(); 8];
    for (i, s) in slots.iter().enumerate() {
        states[i] = s.x;
        inputs[i] = s.u;
        history[i] = s.memory.previous().copied();
    }
    let mut x = gather::<I, V::State>(isa, &states);
    let mut u = gather::<I, V::Input>(isa, &inputs);
    let (mut memory, mut partial_history) = lane_history::<V, I>(isa, &history, &live);
    let mut active = mask_of(isa, &live);
    let controlled = (0..k).any(|i| live[i] && slots[i].controller.is_some());
    let disturbed = (0..k).any(|i| live[i] && !slots[i].disturbances.is_empty());

    let zero = Lanes::splat(isa, 0.0);
    let mut held = RealLoads { tau: [zero; 6], current_ned: [zero; 3] };
    for step in k0..k0 + n {
        let t = step as f64 * dt;
        if controlled {
            scatter::<I, V::State>(&x, &mut states);
            for (i, slot) in slots.iter_mut().enumerate() {
                if live[i] {
                    if let Some(c) = slot.controller.as_mut() {
                        control_stage(model_refs[i], c.as_mut(), &slot.disturbances, t, dt, &states[i], &mut slot.u);
                    }
                    inputs[i] = slot.u;
                }
            }
            u = gather::<I, V::Input>(isa, &inputs);
        }
        let mut varying = false;
        if disturbed {
            if !controlled {
                scatter::<I, V::State>(&x, &mut states);
            }
            let mut tau = [[0.0; 8]; 6];
            let mut current = [[0.0; 8]; 3];
            for (i, slot) in slots.iter_mut().enumerate() {
                if live[i] {
                    environment_stage(model_refs[i], slot, t, dt, &states[i]);
                    varying |= slot.held.varying;
                    for (tj, v) in tau.iter_mut().zip(slot.held.loads.tau) {
                        tj[i] = v;
                    }
                    for (cj, v) in current.iter_mut().zip(slot.held.loads.current_ned) {
                        cj[i] = v;
                    }
                }
            }
            held = loads_lanes(isa, &tau, &current);
        }
        let (next, current) = {
            let slots_now: &[VesselSlot<V>] = slots;
            let rhs = Rhs::<V, I> {
                coef: &coef,
                u: &u,
                disturbed: disturbed.then_some((&model_refs, slots_now, &live)),
                held: &held,
                varying,
                flow: if varying { flow_lanes(isa, slots_now, &live) } else { None },
                isa,
            };
            if let Some(missing) = if M::MULTISTEP { partial_history.take() } else { None } {
                // lanes without history (their state was set) start like a first step: with
                // ẋ(t) as their previous derivative, Adams–Bashforth 2 is exactly forward Euler
                let (f0, _) = rhs.eval(t, &x);
                let prev = memory.previous().copied().unwrap_or(f0);
                memory = IntegratorState::with_previous(Some(select(missing, &f0, &prev)));
            }
            let mut current = [Lanes::splat(isa, 0.0); 3];
            let mut next = method.step(
                &mut memory,
                t,
                &x,
                dt,
                #[inline(always)]
                |ts, xs| {
                    let (d, c) = rhs.eval(ts, xs);
                    current = c;
                    d
                },
            );
            <V::Lanes as LaneForm<V>>::normalize(&coef, &mut next);
            (next, current)
        };
        let t_next = (step + 1) as f64 * dt;
        let ok = finite(&next) & <V::Lanes as LaneForm<V>>::in_domain(&coef, &next, &current);
        if (active & !ok).any() {
            let bad = flags_of(isa, !ok);
            let mut rejected_states = [V::State::zeros(); 8];
            scatter::<I, V::State>(&next, &mut rejected_states);
            for i in 0..k {
                if live[i] && bad[i] {
                    let c = [current[0].to_array()[i], current[1].to_array()[i], current[2].to_array()[i]];
                    slots[i].status = rejected(model_refs[i], &rejected_states[i], &c, t_next);
                    live[i] = false;
                }
            }
            active = mask_of(isa, &live);
        }
        x = select(active, &next, &x);
        if !metrics.is_empty() {
            scatter::<I, V::State>(&x, &mut states);
            for (i, slot) in slots.iter_mut().enumerate() {
                if live[i] {
                    sample_metrics(model_refs[i], metrics, slot, t_next, dt, &states[i]);
                }
            }
        }
        if !live.contains(&true) {
            break;
        }
    }

    scatter::<I, V::State>(&x, &mut states);
    let mut prev = [V::State::zeros(); 8];
    if let Some(p) = memory.previous() {
        scatter::<I, V::State>(p, &mut prev);
    }
    for (i, slot) in slots.iter_mut().enumerate() {
        if was_live[i] {
            slot.x = states[i];
            if memory.previous().is_some() {
                slot.memory = IntegratorState::with_previous(Some(prev[i]));
            }
        }
    }
}

/// The integrator history of the live lanes: none if no live lane has one, else the lanes' (a
/// lane without one holds zeros) and, if some live lane lacks one, the mask of those lanes.
#[inline(always)]
fn lane_history<V: Vessel, I: Isa>(
    isa: I,
    history: &[Option<V::State>; 8],
    live: &[bool; 8],
) -> (IntegratorState<LaneState<V, I>>, Option<Mask<I>>) {
    let with = (0..I::W).filter(|&i| live[i] && history[i].is_some()).count();
    let live_n = (0..I::W).filter(|&i| live[i]).count();
    if with == 0 {
        return (IntegratorState::default(), None);
    }
    let mut prev = [V::State::zeros(); 8];
    let mut missing = [false; 8];
    for i in 0..I::W {
        match history[i] {
            Some(p) => prev[i] = p,
            None => missing[i] = true,
        }
    }
    let partial = (with < live_n).then(|| mask_of(isa, &missing));
    (IntegratorState::with_previous(Some(gather::<I, V::State>(isa, &prev))), partial)
}
