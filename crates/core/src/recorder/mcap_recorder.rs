//! MCAP recorder: Foxglove-readable logs written on a background thread.
//!
//! Per fleet group G and vessel i: `/G/vessel_i/pose` (`foxglove.PoseInFrame` in frame `ned`) and
//! `/G/vessel_i/state` (every named state and input, plus controller/disturbance extras, for the
//! Plot panel); one `/tf` (`foxglove.FrameTransforms`: `world` (z up, x east, y north) → `ned` →
//! `G/vessel_i`), one message per group and snapshot. JSON message encoding
//! with JSON-Schema schemas, zstd-compressed chunks, MCAP metadata `vesselsim` with the scenario,
//! seed and version. The file is written as `<path>.tmp-<pid>` and renamed into place by
//! [`McapRecorder::finish`]; dropping an unfinished recorder deletes the temporary file.

use super::{Recorder, Snapshot};
use crate::error::{CoreError, CoreResult};
use crate::kinematics::euler2q;
use crate::vessel::VesselInfo;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

/// What a log says about its run (stored as MCAP metadata `vesselsim`).
#[derive(Clone, Debug, Default)]
pub struct RecordMeta {
    /// The scenario (TOML text, or a description of an API-built fleet).
    pub scenario: String,
    /// Seed of the per-vessel RNG streams.
    pub seed: u64,
    /// vesselsim version.
    pub version: String,
    /// Further key/value pairs (dt, integrator, …).
    pub extra: BTreeMap<String, String>,
}

/// One group of vessels of one model in a log (a `[[fleet]]` entry of a scenario), and which of
/// its vessels are recorded.
#[derive(Clone, Debug)]
pub struct RecordGroup {
    /// Topic prefix, e.g. `mariner`.
    pub name: String,
    /// The model's self-description (state and input names).
    pub info: VesselInfo,
    /// The fleet's rows (positions in the built fleet) recorded, ascending.
    pub rows: Vec<usize>,
    /// Topic label of each recorded row: its topics are `/<name>/vessel_<label>/…` (the vessel's
    /// index in its scenario group, so a rerun of vessel 4711 logs `vessel_4711`).
    pub labels: Vec<usize>,
}

impl RecordGroup {
    /// Record all `n` vessels of a fleet, labelled 0..n.
    pub fn all(name: impl Into<String>, info: VesselInfo, n: usize) -> Self {
        RecordGroup { name: name.into(), info, rows: (0..n).collect(), labels: (0..n).collect() }
    }
}

/// Writes snapshots to an MCAP file on a background thread.
pub struct McapRecorder {
    sender: Option<SyncSender<(usize, Snapshot)>>,
    worker: Option<JoinHandle<CoreResult<u64>>>,
    tmp_path: PathBuf,
    path: PathBuf,
    overwrite: bool,
    finished: bool,
    rows: Vec<Vec<usize>>,
}

fn io_err(context: impl Into<String>, e: impl std::fmt::Display) -> CoreError {
    CoreError::Io { context: context.into(), message: e.to_string() }
}

const POSE_SCHEMA: &str = r#"{"title":"foxglove.PoseInFrame","type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"frame_id":{"type":"string"},"pose":{"type":"object","properties":{"position":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}}}"#;

const TF_SCHEMA: &str = r#"{"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":{"type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}}}}"#;

struct Channels {
    tf: u16,
    pose: Vec<Vec<u16>>,
    state: Vec<Vec<u16>>,
}

impl McapRecorder {
    /// Create a recorder for the vessel `groups`, writing to `path`.
    ///
    /// Errors with [`CoreError::OutputExists`] if `path` exists and `overwrite` is false.
    pub fn create(path: &Path, groups: &[RecordGroup], meta: &RecordMeta, overwrite: bool) -> CoreResult<Self> {
        if path.exists() && !overwrite {
            return Err(CoreError::OutputExists { path: path.display().to_string() });
        }
        let file_name =
            path.file_name().ok_or_else(|| io_err(format!("output path {}", path.display()), "has no file name"))?;
        let tmp_path = path.with_file_name(format!("{}.tmp-{}", file_name.to_string_lossy(), std::process::id()));
        let file = File::create(&tmp_path).map_err(|e| io_err(format!("creating {}", tmp_path.display()), e))?;
        let opts = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("")
            .library(format!("vesselsim {}", meta.version));
        let setup = || -> CoreResult<(mcap::Writer<BufWriter<File>>, Channels)> {
            let mut w = opts.create(BufWriter::new(file)).map_err(|e| io_err("starting the MCAP file", e))?;
            let mut md = BTreeMap::new();
            md.insert("scenario".to_string(), meta.scenario.clone());
            md.insert("seed".to_string(), meta.seed.to_string());
            md.insert("version".to_string(), meta.version.clone());
            for g in groups {
                if g.rows.len() != g.labels.len() {
                    return Err(io_err("MCAP recorder", format!("group {}: rows and labels differ in length", g.name)));
                }
            }
            let names: Vec<String> =
                groups.iter().map(|g| format!("{}:{}x{}", g.name, g.info.name, g.rows.len())).collect();
            md.insert("groups".to_string(), names.join(","));
            for (k, v) in &meta.extra {
                md.insert(k.clone(), v.clone());
            }
            w.write_metadata(&mcap::records::Metadata { name: "vesselsim".into(), metadata: md })
                .map_err(|e| io_err("writing MCAP metadata", e))?;
            let pose_schema = w
                .add_schema("foxglove.PoseInFrame", "jsonschema", POSE_SCHEMA.as_bytes())
                .map_err(|e| io_err("adding schema", e))?;
            let tf_schema = w
                .add_schema("foxglove.FrameTransforms", "jsonschema", TF_SCHEMA.as_bytes())
                .map_err(|e| io_err("adding schema", e))?;
            let empty = BTreeMap::new();
            let tf = w.add_channel(tf_schema, "/tf", "json", &empty).map_err(|e| io_err("adding channel", e))?;
            let mut pose = Vec::with_capacity(groups.len());
            let mut state = Vec::with_capacity(groups.len());
            for g in groups {
                let state_schema = w
                    .add_schema(
                        &format!("vesselsim.{}.State", g.info.name),
                        "jsonschema",
                        state_schema(&g.info).as_bytes(),
                    )
                    .map_err(|e| io_err("adding schema", e))?;
                let mut gp = Vec::with_capacity(g.rows.len());
                let mut gs = Vec::with_capacity(g.rows.len());
                for &i in &g.labels {
                    gp.push(
                        w.add_channel(pose_schema, &format!("/{}/vessel_{i}/pose", g.name), "json", &empty)
                            .map_err(|e| io_err("adding channel", e))?,
                    );
                    gs.push(
                        w.add_channel(state_schema, &format!("/{}/vessel_{i}/state", g.name), "json", &empty)
                            .map_err(|e| io_err("adding channel", e))?,
                    );
                }
                pose.push(gp);
                state.push(gs);
            }
            Ok((w, Channels { tf, pose, state }))
        };
        let (writer, channels) = match setup() {
            Ok(v) => v,
            Err(e) => {
                let _ = std::fs::remove_file(&tmp_path);
                return Err(e);
            }
        };
        let (sender, receiver) = sync_channel::<(usize, Snapshot)>(16);
        let rows = groups.iter().map(|g| g.rows.clone()).collect();
        let groups = groups.to_vec();
        let worker = std::thread::Builder::new()
            .name("vesselsim-mcap".into())
            .spawn(move || write_loop(writer, channels, groups, receiver))
            .map_err(|e| io_err("starting the MCAP writer thread", e))?;
        Ok(McapRecorder {
            sender: Some(sender),
            worker: Some(worker),
            tmp_path,
            path: path.to_path_buf(),
            overwrite,
            finished: false,
            rows,
        })
    }

    /// Flush, close and rename the file into place. Returns the number of messages written.
    pub fn finish(mut self) -> CoreResult<u64> {
        self.sender.take();
        let result = match self.worker.take() {
            Some(h) => h.join().map_err(|_| io_err("MCAP writer thread", "panicked"))?,
            None => Err(io_err("MCAP writer", "already finished")),
        };
        let count = match result {
            Ok(c) => c,
            Err(e) => {
                let _ = std::fs::remove_file(&self.tmp_path);
                self.finished = true;
                return Err(e);
            }
        };
        if self.path.exists() && !self.overwrite {
            let _ = std::fs::remove_file(&self.tmp_path);
            self.finished = true;
            return Err(CoreError::OutputExists { path: self.path.display().to_string() });
        }
        std::fs::rename(&self.tmp_path, &self.path)
            .map_err(|e| io_err(format!("renaming {} to {}", self.tmp_path.display(), self.path.display()), e))?;
        self.finished = true;
        Ok(count)
    }

    /// Path of the temporary file being written.
    pub fn temporary_path(&self) -> &Path {
        &self.tmp_path
    }
}

impl Recorder for McapRecorder {
    fn rows(&self, group: usize) -> Option<&[usize]> {
        self.rows.get(group).map(|r| r.as_slice())
    }

    fn record(&mut self, group: usize, snapshot: &Snapshot) -> CoreResult<()> {
        match &self.sender {
            Some(s) => s.send((group, snapshot.clone())).map_err(|_| {
                // the writer thread stopped: report its error
                match self.worker.take().map(|h| h.join()) {
                    Some(Ok(Err(e))) => e,
                    _ => io_err("MCAP writer thread", "stopped"),
                }
            }),
            None => Err(io_err("MCAP recorder", "already finished")),
        }
    }
}

impl Drop for McapRecorder {
    fn drop(&mut self) {
        if !self.finished {
            self.sender.take();
            if let Some(h) = self.worker.take() {
                let _ = h.join();
            }
            let _ = std::fs::remove_file(&self.tmp_path);
        }
    }
}

fn state_schema(info: &VesselInfo) -> String {
    let mut props = Map::new();
    props.insert("t".into(), json!({"type": "number", "description": "time (s)"}));
    props.insert("diverged".into(), json!({"type": "boolean"}));
    for s in info.states.iter().chain(info.inputs.iter()) {
        props
            .insert(s.name.into(), json!({"type": "number", "description": format!("{} ({})", s.description, s.unit)}));
    }
    json!({"title": format!("vesselsim.{}.State", info.name), "type": "object", "properties": props}).to_string()
}

fn stamp(t: f64) -> (Value, u64) {
    let ns = (t * 1e9).round().max(0.0) as u64;
    (json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000}), ns)
}

fn quat_json(phi: f64, theta: f64, psi: f64) -> Value {
    let q = euler2q(phi, theta, psi);
    json!({"x": q[1], "y": q[2], "z": q[3], "w": q[0]})
}

fn write_loop(
    mut w: mcap::Writer<BufWriter<File>>,
    ch: Channels,
    groups: Vec<RecordGroup>,
    rx: Receiver<(usize, Snapshot)>,
) -> CoreResult<u64> {
    let mut seq: u32 = 0;
    let mut count = 0u64;
    let half = std::f64::consts::FRAC_1_SQRT_2;
    // world: Foxglove's z-up frame with x = east, y = north; ned: x north, y east, z down.
    let ned_rotation = json!({"x": half, "y": half, "z": 0.0, "w": 0.0});
    for (g, snap) in rx {
        let group = groups.get(g).ok_or_else(|| io_err("MCAP recorder", format!("no group {g}")))?;
        let info = &group.info;
        let (nx, nu) = (info.states.len(), info.inputs.len());
        let n = group.rows.len();
        if snap.eta.len() != n || snap.states.len() != n * nx {
            return Err(io_err(
                "MCAP recorder",
                format!("snapshot of group {} does not match its {n} recorded vessels", group.name),
            ));
        }
        let (ts, ns) = stamp(snap.t);
        let mut write = |channel_id: u16, v: &Value| -> CoreResult<()> {
            let data = serde_json::to_vec(v).map_err(|e| io_err("encoding a message", e))?;
            w.write_to_known_channel(
                &mcap::records::MessageHeader { channel_id, sequence: seq, log_time: ns, publish_time: ns },
                &data,
            )
            .map_err(|e| io_err("writing a message", e))?;
            count += 1;
            Ok(())
        };
        let mut transforms = Vec::with_capacity(n + 1);
        transforms.push(json!({
            "timestamp": ts, "parent_frame_id": "world", "child_frame_id": "ned",
            "translation": {"x": 0.0, "y": 0.0, "z": 0.0}, "rotation": ned_rotation,
        }));
        for i in 0..n {
            let e = &snap.eta[i];
            let pos = json!({"x": e[0], "y": e[1], "z": e[2]});
            let rot = quat_json(e[3], e[4], e[5]);
            transforms.push(json!({
                "timestamp": ts, "parent_frame_id": "ned",
                "child_frame_id": format!("{}/vessel_{}", group.name, group.labels[i]),
                "translation": pos, "rotation": rot,
            }));
            write(
                ch.pose[g][i],
                &json!({"timestamp": ts, "frame_id": "ned", "pose": {"position": pos, "orientation": rot}}),
            )?;
            let mut m = Map::new();
            m.insert("t".into(), json!(snap.t));
            m.insert("diverged".into(), json!(snap.diverged[i]));
            for (k, s) in info.states.iter().enumerate() {
                m.insert(s.name.into(), json!(snap.states[i * nx + k]));
            }
            for (k, s) in info.inputs.iter().enumerate() {
                m.insert(s.name.into(), json!(snap.inputs[i * nu + k]));
            }
            if let Some(extras) = snap.extras.get(i) {
                for (k, v) in extras {
                    m.insert(k.clone(), json!(v));
                }
            }
            write(ch.state[g][i], &Value::Object(m))?;
        }
        write(ch.tf, &json!({"transforms": transforms}))?;
        seq = seq.wrapping_add(1);
    }
    w.finish().map_err(|e| io_err("finishing the MCAP file", e))?;
    drop(w);
    Ok(count)
}
