//! Recording: the `Recorder` trait, fleet snapshots, the MCAP recorder and its reader.

mod mcap_reader;
mod mcap_recorder;
mod mcap_writer;
mod options;
mod state_schema;

pub use mcap_reader::{grouped_topics, read_columns, Columns};
pub use mcap_recorder::{McapRecorder, RecordGroup, RecordMeta, TEMP_SUFFIX};
pub use options::{Encoding, GeoOrigin, RecordOptions, Topic, DEFAULT_ORIGIN, DEFAULT_START_TIME_NS, DEFAULT_TOPICS};

use crate::error::CoreResult;

/// The fleet at one instant, flat and owned so it can be handed to a writer thread.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Time (s).
    pub t: f64,
    /// Step count k (t = k·dt).
    pub step: u64,
    /// States, (n × nx) row-major.
    pub states: Vec<f64>,
    /// Inputs, (n × nu) row-major.
    pub inputs: Vec<f64>,
    /// Pose η per vessel.
    pub eta: Vec<[f64; 6]>,
    /// Velocity ν per vessel.
    pub nu: Vec<[f64; 6]>,
    /// Diverged flag per vessel.
    pub diverged: Vec<bool>,
    /// Extra named values per vessel (controller and disturbance internals).
    pub extras: Vec<Vec<(String, f64)>>,
}

/// Receives decimated snapshots of a run.
pub trait Recorder: Send {
    /// The rows (positions in the fleet) of group `group` to snapshot, ascending; None: every
    /// vessel. A snapshot then holds those vessels only, in this order.
    fn rows(&self, _group: usize) -> Option<&[usize]> {
        None
    }

    /// Record one snapshot of fleet group `group` (0 for a single fleet).
    fn record(&mut self, group: usize, snapshot: &Snapshot) -> CoreResult<()>;
}
