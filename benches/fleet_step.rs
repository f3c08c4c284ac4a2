//! Fleet stepping throughput, end to end: the Mariner with RK4 at dt = 0.1 s for fleets of 1, 1000
//! and 100 000 vessels (rayon's global pool: `RAYON_NUM_THREADS` or all cores); every model of the
//! registry on one thread, in SIMD lanes and vessel by vessel where it has a lane form; on one
//! thread the fleet against bare hand-written RK4 loops over the same derivative, scalar and in
//! lanes of 4 or 8 vessels (the cost of the fleet machinery: controller/disturbance hooks,
//! divergence checks, integrator dispatch); each disturbance; per-vessel parameters.
//!
//! `cargo bench --bench fleet_step`; throughput is reported in vessel-steps per second.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use vesselsim::core::lane_form::LaneForm;
use vesselsim::core::lanes::{dispatch, simd_level, Isa, LaneKernel, Lanes, RealVec};
use vesselsim::core::prelude::*;
use vesselsim::core::vessels::{MarinerInput, MarinerState};

const DT: f64 = 0.1;
const STEPS: u64 = 10;
/// Steps per iteration of the one-thread comparison (amortises the per-call pool hand-off).
const LONG_STEPS: u64 = 100;

fn rudder_fleet(n: usize, threads: Option<usize>) -> Fleet<Mariner> {
    let mut f = Fleet::new(Mariner::default(), n, StepConfig { dt: DT, method: Method::Rk4 }, 0).unwrap();
    f.set_threads(threads).unwrap();
    for i in 0..n {
        f.set_input(i, MarinerInput::from([10f64.to_radians()])).unwrap();
    }
    f
}

fn fleet_sizes(c: &mut Criterion) {
    let mut g = c.benchmark_group("fleet_step_rk4");
    for &n in &[1usize, 1000, 100_000] {
        if n >= 100_000 {
            g.sample_size(10);
        }
        g.throughput(Throughput::Elements(n as u64 * STEPS));
        let mut fleet = rudder_fleet(n, None);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| b.iter(|| fleet.step(STEPS)));
    }
    g.finish();
}

/// The same work as a 1-thread fleet, written by hand: RK4 over a Vec of states.
fn bare_rk4(model: &Mariner, xs: &mut [MarinerState], u: &MarinerInput, steps: u64, k0: u64) {
    let l = Loads::ZERO;
    for x in xs.iter_mut() {
        for k in k0..k0 + steps {
            let t = k as f64 * DT;
            let k1 = model.derivative(t, x, u, &l);
            let k2 = model.derivative(t + 0.5 * DT, &(*x + k1 * (0.5 * DT)), u, &l);
            let k3 = model.derivative(t + 0.5 * DT, &(*x + k2 * (0.5 * DT)), u, &l);
            let k4 = model.derivative(t + DT, &(*x + k3 * DT), u, &l);
            *x += (k1 + (k2 + k3) * 2.0 + k4) * (DT / 6.0);
        }
    }
}

/// The same work written by hand over lanes: RK4 of the Mariner's lane form, W vessels at a time
/// on the CPU's best SIMD path, the states of each chunk of W vessels kept as 7 lane arrays.
struct LaneRk4<'a> {
    model: &'a Mariner,
    chunks: &'a mut [[[f64; 8]; 7]],
    u: f64,
    steps: u64,
    k0: u64,
}

impl LaneKernel for LaneRk4<'_> {
    type Output = ();
    #[inline(always)]
    fn run<I: Isa>(self, isa: I) {
        let c = <Mariner as LaneForm<Mariner>>::coef(isa, &vec![self.model; I::W]);
        let u = RealVec([Lanes::splat(isa, self.u)]);
        for xs in self.chunks.iter_mut() {
            let mut x = RealVec([Lanes::splat(isa, 0.0); 7]);
            for j in 0..7 {
                x[j] = Lanes::from_array(isa, &xs[j]);
            }
            for k in self.k0..self.k0 + self.steps {
                let t = k as f64 * DT;
                let f =
                    |t: f64, x: &RealVec<Lanes<I>, 7>| <Mariner as LaneForm<Mariner>>::derivative(&c, t, x, &u, None);
                let k1 = f(t, &x);
                let k2 = f(t + 0.5 * DT, &(x + k1 * (0.5 * DT)));
                let k3 = f(t + 0.5 * DT, &(x + k2 * (0.5 * DT)));
                let k4 = f(t + DT, &(x + k3 * DT));
                x = x + (k1 * (DT / 6.0) + k2 * (DT / 3.0) + k3 * (DT / 3.0) + k4 * (DT / 6.0));
            }
            for j in 0..7 {
                xs[j] = x[j].to_array();
            }
        }
    }
}

fn machinery_overhead(c: &mut Criterion) {
    let n = 1000;
    let mut g = c.benchmark_group("one_thread_1000_vessels");
    g.sample_size(20);
    g.throughput(Throughput::Elements(n as u64 * LONG_STEPS));
    let mut fleet = rudder_fleet(n, Some(1));
    g.bench_function("fleet", |b| b.iter(|| fleet.step(LONG_STEPS)));
    let mut by_vessel = rudder_fleet(n, Some(1));
    by_vessel.set_lanes(false);
    g.bench_function("fleet_vessel_by_vessel", |b| b.iter(|| by_vessel.step(LONG_STEPS)));
    {
        let model = Mariner::default();
        let mut x0 = [[0.0; 8]; 7];
        x0[0] = [model.u0(); 8];
        let mut chunks = vec![x0; n / simd_level().width()];
        let mut k0 = 0;
        g.bench_function(format!("bare_rk4_lanes/{}", simd_level().name()), |b| {
            b.iter(|| {
                let k = LaneRk4 { model: &model, chunks: &mut chunks, u: 10f64.to_radians(), steps: LONG_STEPS, k0 };
                dispatch(black_box(k));
                k0 += LONG_STEPS;
            })
        });
    }
    let model = Mariner::default();
    let mut xs = vec![model.nominal_state(); n];
    let u = MarinerInput::from([10f64.to_radians()]);
    let mut k0 = 0;
    g.bench_function("bare_rk4_loop", |b| {
        b.iter(|| {
            bare_rk4(&model, black_box(&mut xs), &u, LONG_STEPS, k0);
            k0 += LONG_STEPS;
        })
    });
    g.finish();
}

/// Every model of the registry, 1000 vessels on one thread (RK4, dt 0.1 s, nominal commands
/// and 10° of rudder): in SIMD lanes and vessel by vessel where the model has a lane form.
fn every_model(c: &mut Criterion) {
    let n = 1000;
    let mut g = c.benchmark_group("every_model_one_thread");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64 * STEPS));
    for name in vesselsim::registry::model_names() {
        let factory = vesselsim::registry::model(name, &Default::default()).unwrap();
        let mut fleet = factory.fleet(n, StepConfig { dt: DT, method: Method::Rk4 }, 0).unwrap();
        fleet.set_threads(Some(1)).unwrap();
        let info = fleet.info();
        let mut u = info.nominal_input.clone();
        if let Some(r) = info.rudder {
            u[r.command] = 10f64.to_radians();
        }
        fleet.set_inputs(&u).unwrap();
        if fleet.in_lanes() {
            g.bench_function(format!("{name}/lanes"), |b| b.iter(|| fleet.step(STEPS)));
            fleet.set_lanes(false);
            g.bench_function(format!("{name}/vessel_by_vessel"), |b| b.iter(|| fleet.step(STEPS)));
        } else {
            g.bench_function(name, |b| b.iter(|| fleet.step(STEPS)));
        }
    }
    g.finish();
}

/// Cost of each disturbance on the Mariner (1000 vessels, 1 thread): undisturbed, constant current,
/// Gauss–Markov current, mean wind, gusting wind, waves with 100 components (elevation only, and
/// with Froude–Krylov box loads at every stage: each vessel its own sea or one shared sea, and on
/// every SIMD path of the CPU).
fn disturbance_cost(c: &mut Criterion) {
    use vesselsim::params::{ParamMap, ParamValue};
    let n = 1000;
    let mut g = c.benchmark_group("mariner_with_disturbance");
    g.sample_size(20);
    g.throughput(Throughput::Elements(n as u64 * STEPS));
    let p = |kv: &[(&str, ParamValue)]| -> ParamMap { kv.iter().map(|(k, v)| (k.to_string(), v.clone())).collect() };
    let num = ParamValue::Number;
    let box_sea = p(&[("components", num(100.0)), ("length", num(160.0)), ("beam", num(23.0)), ("draft", num(8.0))]);
    let cases: Vec<(&str, Option<(&str, ParamMap)>)> = vec![
        ("none", None),
        ("current", Some(("current", p(&[("speed", num(0.5))])))),
        ("gauss_markov_current", Some(("gauss_markov_current", p(&[("sigma", num(0.01))])))),
        ("wind", Some(("wind", p(&[("speed", num(15.0))])))),
        ("gusting_wind", Some(("wind", p(&[("speed", num(15.0)), ("gust", ParamValue::Text("harris".into()))])))),
        ("waves_100", Some(("waves", p(&[("components", num(100.0))])))),
        ("waves_100_box_loads", Some(("waves", box_sea.clone()))),
        (
            "waves_100_box_loads_drift",
            Some((
                "waves",
                p(&[
                    ("components", num(100.0)),
                    ("length", num(160.0)),
                    ("beam", num(23.0)),
                    ("draft", num(8.0)),
                    ("drift_time_constant", num(200.0)),
                ]),
            )),
        ),
        ("wave_frequency_motion", Some(("wave_frequency_motion", p(&[("sigma_yaw_deg", num(1.0))])))),
    ];
    let shared_sea = {
        let mut s = box_sea.clone();
        s.insert("shared".into(), ParamValue::Bool(true));
        s
    };
    for (name, dist) in cases.into_iter().chain([("waves_100_box_loads_shared", Some(("waves", shared_sea)))]) {
        let mut fleet = rudder_fleet(n, Some(1));
        if let Some((kind, params)) = &dist {
            let d = vesselsim::registry::group_disturbance(kind, params, 0, 0, 0).unwrap();
            for i in 0..n {
                fleet.add_disturbance(i, d.boxed_clone()).unwrap();
            }
        }
        fleet.step(1); // realise per-vessel random fields outside the measurement
        g.bench_function(name, |b| b.iter(|| fleet.step(STEPS)));
    }
    // the seaway on every SIMD path of this CPU (the lanes against the baseline build's code)
    use vesselsim::core::lanes::{set_simd_level, SimdLevel};
    for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
        if SimdLevel::capped(level) != level {
            continue;
        }
        set_simd_level(level);
        let mut fleet = rudder_fleet(n, Some(1));
        let d = vesselsim::registry::disturbance("waves", &box_sea).unwrap();
        for i in 0..n {
            fleet.add_disturbance(i, d.boxed_clone()).unwrap();
        }
        fleet.step(1);
        g.bench_function(format!("waves_100_box_loads/{}", level.name()), |b| b.iter(|| fleet.step(STEPS)));
    }
    set_simd_level(SimdLevel::detect());
    g.finish();
}

/// Per-vessel parameters against the shared model (1 thread, RK4): 1000 Mariners with their own
/// yaw damping N_r (±10 %), and 1000 NPS AUVs (a 6-DOF model whose struct is 30× the Mariner's)
/// each with its own copy of the model.
fn per_vessel_parameters(c: &mut Criterion) {
    use vesselsim::core::vessels::NpsAuv;
    let n = 1000;
    let mut g = c.benchmark_group("per_vessel_parameters");
    g.sample_size(20);
    g.throughput(Throughput::Elements(n as u64 * LONG_STEPS));
    let mut shared = rudder_fleet(n, Some(1));
    g.bench_function("mariner_shared", |b| b.iter(|| shared.step(LONG_STEPS)));
    let models: Vec<Mariner> = (0..n)
        .map(|i| {
            let mut p = vesselsim::core::vessels::mariner::MarinerParams::default();
            p.Nr *= 1.0 + 0.1 * (i as f64 * 0.7).sin();
            Mariner::from_params(&p).unwrap()
        })
        .collect();
    let mut own = Fleet::from_models(models, StepConfig { dt: DT, method: Method::Rk4 }, 0).unwrap();
    own.set_threads(Some(1)).unwrap();
    for i in 0..n {
        own.set_input(i, MarinerInput::from([10f64.to_radians()])).unwrap();
    }
    g.bench_function("mariner_per_vessel", |b| b.iter(|| own.step(LONG_STEPS)));
    let steps = LONG_STEPS / 10;
    g.throughput(Throughput::Elements(n as u64 * steps));
    let cfg = StepConfig { dt: 0.05, method: Method::Rk4 };
    let mut auv = Fleet::new(NpsAuv::new(), n, cfg, 0).unwrap();
    auv.set_threads(Some(1)).unwrap();
    g.bench_function("nps_auv_shared", |b| b.iter(|| auv.step(steps)));
    let mut auv_own = Fleet::from_models(vec![NpsAuv::new(); n], cfg, 0).unwrap();
    auv_own.set_threads(Some(1)).unwrap();
    g.bench_function("nps_auv_per_vessel", |b| b.iter(|| auv_own.step(steps)));
    g.finish();
}

criterion_group!(benches, fleet_sizes, every_model, machinery_overhead, disturbance_cost, per_vessel_parameters);
criterion_main!(benches);
