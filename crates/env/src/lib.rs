//! vesselsim-env: environmental disturbances (Fossen 1994 ch. 3) implementing core's
//! `Disturbance` trait. For now: the constant ocean current.

pub mod current;

pub use current::ConstantCurrent;
