//! The environment crate's restore table: every disturbance type that saves itself
//! ([`vesselsim_core::saved`]), by its tag.

use crate::current::{ConstantCurrent, GaussMarkovCurrent};
use crate::wave_filter::WaveFrequencyMotion;
use crate::waves::WaveElevation;
use crate::wind::Wind;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::error::CoreResult;
use vesselsim_core::saved::Saved;

/// The disturbance saved as `s` (its tag is the type's name).
pub fn restore_disturbance(s: &Saved) -> CoreResult<Box<dyn Disturbance>> {
    vesselsim_core::restore_table!(
        "disturbance",
        s,
        ConstantCurrent,
        GaussMarkovCurrent,
        WaveElevation,
        Wind,
        WaveFrequencyMotion
    )
}
