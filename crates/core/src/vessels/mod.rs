//! The model library: each craft of `../shared/specs` behind the `Vessel` trait, in vesselsim's
//! public conventions (total speeds, positive rudder to starboard, SI units).

pub mod mariner;

pub use mariner::{Mariner, MarinerInput, MarinerState};
pub mod lcontainer;
pub mod supply;

pub use lcontainer::Lcontainer;
pub use supply::Supply;
pub mod container;

pub use container::Container;
pub mod tanker;

pub use tanker::Tanker;
pub mod dsrv;

pub use dsrv::Dsrv;
pub mod norrbin_ship;

pub use norrbin_ship::{Frigate, NorrbinShip, Zeefakkel};
pub mod clarke83;

pub use clarke83::Clarke83;
pub mod naval_vessel;

pub use naval_vessel::{NavalVessel, NavalVesselRudder};
pub mod semisub;

pub use semisub::Semisub;
pub mod otter;

pub use otter::Otter;
pub mod remus100;

pub use remus100::{Remus100, Remus100Quat};
pub mod osv;

pub use osv::Osv;
pub mod npsauv;

pub use npsauv::NpsAuv;
pub mod nomoto_ship;

pub use nomoto_ship::{Bech, LinearNomoto1, LinearNomoto2, Nomoto1, Nomoto2, Norrbin};
pub mod rigid_body;

pub use rigid_body::RigidBodyCraft;
