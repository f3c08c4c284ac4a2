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
pub mod abkowitz;
pub mod esso_osaka;

pub use abkowitz::Abkowitz;
pub use esso_osaka::EssoOsaka;
pub mod foil_craft;

pub use foil_craft::FoilCraft;
pub mod ses;
pub mod ses_veres;

pub use ses::Ses;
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
pub mod actuated_rigid_body;
pub mod rigid_body;

pub use actuated_rigid_body::ActuatedRigidBody;
pub use rigid_body::RigidBodyCraft;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lane_form::LaneForm;
    use crate::vessel::{StateVector, Vessel};

    /// A model's (ψ, u, v) role is what its `eta` and `nu` say, on its nominal state with every
    /// element perturbed differently (so a wrong index cannot agree by accident).
    fn check<V: Vessel<Lanes = V> + LaneForm<V> + Default>(name: &str) {
        let m = V::default();
        let mut x = m.nominal_state();
        for (k, v) in x.as_mut_slice().iter_mut().enumerate() {
            *v += 0.1 + 0.37 * k as f64;
        }
        let got = <V as LaneForm<V>>::heading_and_velocity(&x.to_real()).unwrap_or_else(|| panic!("{name}: none"));
        let (eta, nu) = (m.eta(&x), m.nu(&x));
        assert_eq!(got, [eta[5], nu[0], nu[1]], "{name}");
    }

    #[test]
    fn heading_and_velocity_are_eta_and_nu() {
        check::<Mariner>("mariner");
        check::<Container>("container");
        check::<Lcontainer>("lcontainer");
        check::<Tanker>("tanker");
        check::<EssoOsaka>("esso_osaka");
        check::<Abkowitz>("abkowitz");
        check::<Supply>("supply");
        check::<Clarke83>("clarke83");
        check::<NavalVessel>("naval_vessel");
        check::<NavalVesselRudder>("naval_vessel_rudder");
        check::<Semisub>("semisub");
        check::<Otter>("otter");
        check::<Osv>("osv");
        check::<NpsAuv>("nps_auv");
        check::<Remus100>("remus100");
        check::<RigidBodyCraft>("rigid_body");
    }
}
