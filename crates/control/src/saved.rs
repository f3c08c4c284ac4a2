//! The control crate's restore table: every controller type that saves itself
//! ([`vesselsim_core::saved`]) by its tag, and serde for controllers held inside controllers.

use crate::adaptive::MrasAutopilot;
use crate::adaptive_lq::AdaptiveLq;
use crate::auv_guidance::AuvWaypoints;
use crate::constant::ConstantCommand;
use crate::depth::DepthController;
use crate::dp::DpController;
use crate::guidance::LosAutopilot;
use crate::heading_pid::HeadingPid;
use crate::lqi::Lqi;
use crate::model_based::ModelBased;
use crate::observers::FilteredHeadingAutopilot;
use crate::pid6::{Joystick, Pid6};
use crate::ride_control::RideControl;
use crate::rrs::Rrs;
use crate::rudder_schedule::RudderSchedule;
use crate::sliding_mode::SmcHeadingAutopilot;
use crate::speed::SpeedController;
use crate::stack::ControllerStack;
use crate::turning::Turning;
use crate::zigzag::ZigZag;
use vesselsim_core::controller::Controller;
use vesselsim_core::error::CoreResult;
use vesselsim_core::saved::Saved;

/// The controller saved as `s` (its tag is the type's name).
pub fn restore_controller(s: &Saved) -> CoreResult<Box<dyn Controller>> {
    vesselsim_core::restore_table!(
        "controller",
        s,
        MrasAutopilot,
        AdaptiveLq,
        AuvWaypoints,
        ConstantCommand,
        DepthController,
        DpController,
        LosAutopilot,
        HeadingPid,
        Lqi,
        ModelBased,
        FilteredHeadingAutopilot,
        Pid6,
        Joystick,
        RideControl,
        Rrs,
        RudderSchedule,
        SmcHeadingAutopilot,
        SpeedController,
        ControllerStack,
        Turning,
        ZigZag,
    )
}

/// Serde for a `Box<dyn Controller>` field: the part's [`Saved`] form.
pub(crate) mod boxed {
    use super::*;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[allow(clippy::borrowed_box)] // serde's `with` hands over a reference to the field
    pub fn serialize<S: Serializer>(c: &Box<dyn Controller>, ser: S) -> Result<S::Ok, S::Error> {
        c.save()
            .ok_or_else(|| serde::ser::Error::custom(format!("the controller '{}' cannot be saved", c.name())))?
            .serialize(ser)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(de: D) -> Result<Box<dyn Controller>, D::Error> {
        let s = Saved::deserialize(de)?;
        restore_controller(&s).map_err(serde::de::Error::custom)
    }
}

/// Serde for a `Vec<Box<dyn Controller>>` field.
pub(crate) mod boxed_vec {
    use super::*;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(parts: &[Box<dyn Controller>], ser: S) -> Result<S::Ok, S::Error> {
        let saved = parts
            .iter()
            .map(|c| c.save().ok_or_else(|| format!("the controller '{}' cannot be saved", c.name())))
            .collect::<Result<Vec<Saved>, String>>()
            .map_err(serde::ser::Error::custom)?;
        saved.serialize(ser)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(de: D) -> Result<Vec<Box<dyn Controller>>, D::Error> {
        let saved = Vec::<Saved>::deserialize(de)?;
        saved.iter().map(|s| restore_controller(s).map_err(serde::de::Error::custom)).collect()
    }
}
