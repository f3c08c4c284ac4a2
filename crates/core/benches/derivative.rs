//! Micro-benchmarks of vesselsim-core: one Mariner derivative evaluation, and one RK4 step of one
//! vessel through the generic Runge–Kutta stepper. `cargo bench -p vesselsim-core`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use vesselsim_core::integrator::{self, IntegratorState, Method};
use vesselsim_core::vessel::{Loads, Vessel};
use vesselsim_core::vessels::{Mariner, MarinerInput, MarinerState};

fn derivative(c: &mut Criterion) {
    let m = Mariner::default();
    let x = MarinerState::from([8.0, -0.3, 0.002, 100.0, -50.0, 0.3, 0.05]);
    let u = MarinerInput::from([0.1]);
    c.bench_function("mariner_derivative", |b| {
        b.iter(|| m.derivative(0.0, black_box(&x), black_box(&u), &Loads::ZERO))
    });
    let current = Loads { tau: [0.0; 6], current_ned: [0.5, 0.2, 0.0] };
    c.bench_function("mariner_derivative_with_current", |b| {
        b.iter(|| m.derivative(0.0, black_box(&x), black_box(&u), &current))
    });
    let mut mem = IntegratorState::default();
    c.bench_function("mariner_rk4_step", |b| {
        b.iter(|| {
            integrator::step(Method::Rk4, &mut mem, 0.0, black_box(&x), 0.1, |t, xs| {
                m.derivative(t, xs, &u, &Loads::ZERO)
            })
        })
    });
}

criterion_group!(benches, derivative);
criterion_main!(benches);
