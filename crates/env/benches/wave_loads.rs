//! Micro-benchmarks of vesselsim-env: the first-order Froude–Krylov box loads of a 100-component
//! JONSWAP sea on a 160 m × 23 m × 8 m box (one evaluation = one integrator stage) on every SIMD
//! path this CPU has against the scalar component-by-component sum, with the hull phasors rotated
//! from a nearby heading (`near_anchor`, the fleet's path), the wave elevation of the
//! same sea, and Isherwood wind loads. `cargo bench -p vesselsim-env`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::lanes::{set_simd_level, SimdLevel};
use vesselsim_env::froude_krylov_sum::{FroudeKrylovTable, HullPhasors};
use vesselsim_env::spectra::{Jonswap, JonswapNormalisation};
use vesselsim_env::wave_loads::{froude_krylov_box, BoxHull};
use vesselsim_env::waves::WaveElevation;

fn box_loads(c: &mut Criterion) {
    let j = Jonswap::new(2.0, 8.0, 3.3, JonswapNormalisation::Exact).unwrap();
    let mut w = WaveElevation::new(j, 100, 0.0, 1.0, 1).with_box_hull(160.0, 23.0, 8.0);
    w.advance(0.0, 0.1, &mut vesselsim_core::rng::vessel_rng(1, 0, 0));
    // late in a run, far from the origin: the phases' arguments are large, as in a long simulation
    for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
        if SimdLevel::capped(level) != level {
            continue;
        }
        set_simd_level(level);
        c.bench_function(&format!("froude_krylov_box_loads_100_components/{}", level.name()), |b| {
            b.iter(|| w.box_loads(black_box(3600.0), black_box(25_000.0), black_box(1_000.0), black_box(0.3)))
        });
    }
    set_simd_level(SimdLevel::detect());
    let field = w.field().unwrap().clone();
    // a stage's loads with the hull phasors rotated from the step's anchor 2e-4 rad away (a
    // vessel yawing at 2e-3 rad/s over a 0.1 s step): one lane sin/cos per component
    let hull = BoxHull { length: 160.0, beam: 23.0, draft: 8.0, depth: None, rho: 1025.0, g: 9.81 };
    let table = FroudeKrylovTable::new(&field, &hull);
    let mut anchor = HullPhasors::default();
    table.anchor_at(0.3 - 2e-4, &mut anchor);
    c.bench_function("froude_krylov_box_loads_100_components/near_anchor", |b| {
        b.iter(|| table.loads_near(&anchor, black_box(3600.0), black_box(25_000.0), black_box(1_000.0), black_box(0.3)))
    });
    // the scalar sum, component by component, over the one-off coefficients
    c.bench_function("froude_krylov_box_loads_100_components/scalar", |b| {
        b.iter(|| {
            let (t, x, y, psi) = (black_box(3600.0), black_box(25_000.0), black_box(1_000.0), black_box(0.3));
            let mut tau = [0.0; 6];
            for c in &field.components {
                let theta = c.frequency * t - c.wave_number * (x * c.direction.cos() + y * c.direction.sin()) + c.phase;
                let (cs, cc) =
                    froude_krylov_box(160.0, 23.0, 8.0, c.wave_number, c.direction - psi, None, 1025.0, 9.81);
                let (s, co) = theta.sin_cos();
                for i in 0..6 {
                    tau[i] += c.amplitude * (cs[i] * s + cc[i] * co);
                }
            }
            tau
        })
    });
    c.bench_function("wave_elevation_100_components", |b| {
        b.iter(|| field.elevation(black_box(25_000.0), black_box(1_000.0), black_box(3600.0)))
    });
}

fn wind_loads(c: &mut Criterion) {
    use vesselsim_env::wind::{IsherwoodShip, Wind, WindCoefficients};
    let ship = IsherwoodShip {
        loa: 100.0,
        beam: 20.0,
        a_lateral: 900.0,
        a_transverse: 300.0,
        a_superstructure: 100.0,
        perimeter: 100.0,
        centroid: 50.0,
        masts: 1.0,
    };
    let w = Wind::new(15.0, 1.0, WindCoefficients::Isherwood(ship));
    c.bench_function("isherwood_wind_loads", |b| b.iter(|| w.loads(black_box(0.3), black_box(7.0), black_box(0.2))));
}

criterion_group!(benches, box_loads, wind_loads);
criterion_main!(benches);
