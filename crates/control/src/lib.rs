//! vesselsim-control: controllers implementing core's `Controller` trait, and manoeuvres.

pub mod adaptive;
pub mod allocation;
pub mod constant;
pub mod dp;
pub mod guidance;
pub mod heading_pid;
pub mod lq;
pub mod manoeuvres;
pub mod observers;
pub mod reference;
pub mod rudder_schedule;
pub mod sliding_mode;
pub mod zigzag;

pub use constant::ConstantCommand;
pub use guidance::{LosAutopilot, LosLaw};
pub use heading_pid::{HeadingPid, HeadingPidGains};
pub use rudder_schedule::RudderSchedule;
pub use zigzag::ZigZag;
