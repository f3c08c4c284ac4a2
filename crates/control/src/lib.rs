//! vesselsim-control: controllers implementing core's `Controller` trait, guidance, observers,
//! allocation, and manoeuvring trials (running them over any fleet, analysing them, typed
//! reports) with linearisation.

pub mod actuation;
pub mod adaptive;
pub mod adaptive_lq;
pub mod allocation;
pub mod auv_guidance;
pub mod constant;
pub mod depth;
pub mod dp;
pub mod error;
pub mod guidance;
pub mod heading_filter;
pub mod heading_pid;
pub mod linearise;
pub mod lq;
pub mod lqi;
pub mod manoeuvres;
pub mod model_based;
pub mod observers;
pub mod passive_pid;
pub mod pid6;
pub mod reference;
pub mod ride_control;
pub mod rrs;
pub mod rudder_schedule;
pub mod saved;
pub mod sliding_mode;
pub mod speed;
pub mod stack;
pub mod trial;
pub mod trial_request;
pub mod turning;
pub mod zigzag;

pub use constant::ConstantCommand;
pub use error::{ControlError, ControlResult};
pub use guidance::{LosAutopilot, LosLaw};
pub use heading_pid::{HeadingPid, HeadingPidGains};
pub use rudder_schedule::RudderSchedule;
pub use zigzag::ZigZag;
