//! A fleet saved between steps, so it can be pickled, sent to another process and continue
//! bit-identically: every vessel's state, held commands, integrator history, status, random
//! stream position ([`FleetData`]), and its controller's and
//! disturbances' own state ([`Saved`]).
//!
//! The models themselves are not saved: they are parameter data the caller rebuilds (the
//! registry, from the model's name and parameters), then [`crate::fleet::AnyFleet::restore`]
//! puts the saved data back. Controllers and disturbances are trait objects; each kind that can
//! be saved returns a [`Saved`] (a type tag and its serialised fields) from `save`, and a
//! [`Restorer`] that knows the tags (the control and environment crates' tables, joined by the
//! root crate) turns it back into the object. The encoding is bincode: exact for every f64,
//! NaN included.

use crate::controller::Controller;
use crate::disturbance::Disturbance;
use crate::error::{CoreError, CoreResult};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// A controller's or disturbance's saved state: its type tag and its fields, serialised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Saved {
    /// The type tag a [`Restorer`] dispatches on (the Rust type's name, e.g. `HeadingPid`).
    pub kind: String,
    /// The fields, bincode-encoded.
    pub bytes: Vec<u8>,
}

impl Saved {
    /// `value` under the tag `kind`; `None` if it cannot be encoded.
    pub fn new<T: Serialize>(kind: &str, value: &T) -> Option<Saved> {
        bincode::serialize(value).ok().map(|bytes| Saved { kind: kind.to_string(), bytes })
    }

    /// The value back (an error names the tag if the bytes do not decode as `T`).
    pub fn decode<T: DeserializeOwned>(&self) -> CoreResult<T> {
        bincode::deserialize(&self.bytes).map_err(|e| corrupt(&format!("{} ({e})", self.kind)))
    }
}

fn corrupt(what: &str) -> CoreError {
    CoreError::Parameter { key: "saved".into(), message: format!("cannot restore {what}: the saved data is damaged") }
}

/// Turns [`Saved`] controllers and disturbances back into objects.
pub trait Restorer {
    /// The controller saved as `s`.
    fn controller(&self, s: &Saved) -> CoreResult<Box<dyn Controller>>;
    /// The disturbance saved as `s`.
    fn disturbance(&self, s: &Saved) -> CoreResult<Box<dyn Disturbance>>;
}

/// The error for a tag no restorer knows.
pub fn unknown_kind(what: &str, kind: &str) -> CoreError {
    CoreError::Parameter {
        key: "saved".into(),
        message: format!("no {what} of kind '{kind}' can be restored (saved by another version of vesselsim?)"),
    }
}

/// The position of a vessel's ChaCha8 stream: key, stream and word position.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RngData {
    /// The 32-byte key.
    pub key: [u8; 32],
    /// The stream number.
    pub stream: u64,
    /// The word position in the stream.
    pub word_pos: u128,
}

/// A vessel's status, saved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum StatusData {
    /// Integrated normally.
    Active,
    /// Frozen since `t` (s) for `reason`; `rejected` is the state the failing step produced.
    Diverged {
        /// Time (s) of the failing step.
        t: f64,
        /// What went wrong.
        reason: String,
        /// The rejected state.
        rejected: Vec<f64>,
    },
}

/// One vessel of a fleet between steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VesselData {
    /// State x (model order).
    pub x: Vec<f64>,
    /// Held commands u (model order).
    pub u: Vec<f64>,
    /// The multistep integrator's previous derivative (Adams–Bashforth 2), if any.
    pub previous_derivative: Option<Vec<f64>>,
    /// The controller, if any.
    pub controller: Option<Saved>,
    /// The disturbances, in order.
    pub disturbances: Vec<Saved>,
    /// The random stream's position.
    pub rng: RngData,
    /// Active or diverged.
    pub status: StatusData,
}

/// A fleet between steps (its models and settings are rebuilt by the caller).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FleetData {
    /// Vessels in the fleet (checked against the rebuilt fleet).
    pub n: usize,
    /// Steps taken.
    pub steps_done: u64,
    /// Seed, group and first global index of the random streams.
    pub seed: u64,
    /// Fleet group of the random streams.
    pub group: u64,
    /// Global index of vessel 0.
    pub first_index: u64,
    /// Whether the lane path is on.
    pub lanes: bool,
    /// The vessels.
    pub vessels: Vec<VesselData>,
}

/// A registry name held by a saved object (`&'static str`): written as a string, read back as
/// the one interned copy of that string (each distinct name is allocated once per process).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StaticName(pub &'static str);

static NAMES: std::sync::Mutex<std::collections::BTreeSet<&'static str>> =
    std::sync::Mutex::new(std::collections::BTreeSet::new());

impl Serialize for StaticName {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        ser.serialize_str(self.0)
    }
}

impl<'de> Deserialize<'de> for StaticName {
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<Self, D::Error> {
        let s = String::deserialize(de)?;
        let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(&k) = names.get(s.as_str()) {
            return Ok(StaticName(k));
        }
        let k: &'static str = Box::leak(s.into_boxed_str());
        names.insert(k);
        Ok(StaticName(k))
    }
}

/// Implements `save` in a `Controller` or `Disturbance` impl: the type's serde fields under the
/// tag `$kind` (the type's name, which the crate's restore table maps back to the type).
#[macro_export]
macro_rules! saved_as {
    ($kind:ident) => {
        fn save(&self) -> Option<$crate::saved::Saved> {
            $crate::saved::Saved::new(stringify!($kind), self)
        }
    };
}

/// The body of a crate's restore function: `Box::new(s.decode::<T>()?)` for the type `T` whose
/// name is the tag of `$saved`, among the types listed; else an [`unknown_kind`] error naming
/// `$what` ("controller", "disturbance").
#[macro_export]
macro_rules! restore_table {
    ($what:literal, $saved:expr, $($t:ident),* $(,)?) => {
        match $saved.kind.as_str() {
            $(stringify!($t) => Ok(Box::new($saved.decode::<$t>()?)),)*
            k => Err($crate::saved::unknown_kind($what, k)),
        }
    };
}
