//! Structure-of-arrays lanes: `W` independent f64 evaluations (wave components today; vessels of a
//! fleet next) computed together. Code is written once over [`Lanes`] and compiled per instruction
//! set behind a run-time CPU check ([`dispatch`]), so a wheel built for generic x86-64 runs AVX2+FMA
//! (or AVX-512) code where the machine has it.
//!
//! Paths: [`SimdLevel::Avx512`] (8 lanes, FMA), [`SimdLevel::Avx2Fma`] (4 lanes, FMA) and
//! [`SimdLevel::Baseline`] (4 lanes on what the build targets, e.g. SSE2, no FMA). Results of one
//! path are bit-identical run to run and for any thread count; between paths they differ at
//! round-off (FMA contraction, summation order over the lanes). `VESSELSIM_SIMD=baseline|avx2|avx512`
//! forces a path (a path the CPU lacks falls back to the best it has).

mod atan;
mod dispatch;
mod exp;
mod isa;
mod real;
mod trig;
mod vector;

pub use atan::atan;
pub use dispatch::{dispatch, dispatch_at, set_simd_level, simd_level, LaneKernel, SimdLevel};
pub use exp::exp;
#[cfg(target_arch = "x86_64")]
pub use isa::{Avx2, Avx512};
pub use isa::{Baseline, Isa};
pub use real::{Real, RealVec, RealVector};
pub use trig::{sin_cos, sin_cos_n, sin_cos_one, SIN_COS_REDUCTION_LIMIT};
pub use vector::{Lanes, Mask};
