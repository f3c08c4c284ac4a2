//! vesselsim-env: environmental disturbances (Fossen 1994 ch. 3) implementing core's
//! `Disturbance` trait, and the wave-spectrum mathematics they are built on.

// tests index spot-value tables by i like the spec does
#![cfg_attr(test, allow(clippy::needless_range_loop))]

pub mod cosine_sum;
pub mod current;
pub mod error;
pub mod froude_krylov_sum;
pub mod quadrature;
pub mod saved;
pub mod spectra;
pub mod wave_filter;
pub mod wave_loads;
pub mod waves;
pub mod wind;

pub use current::{ConstantCurrent, GaussMarkov, GaussMarkovCurrent, Limiter};
