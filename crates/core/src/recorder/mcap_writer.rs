//! The MCAP writer thread: channels and schemas, and the messages of each snapshot.
//!
//! Per fleet group G and recorded vessel i (topic kinds chosen by [`RecordOptions::topics`]):
//! `/tf` (`foxglove.FrameTransforms`: `world` (z up, x east, y north) → `ned` → `G/vessel_i`),
//! `/G/vessel_i/pose` (`foxglove.PoseInFrame`), `/G/poses` (`foxglove.PosesInFrame`),
//! `/G/vessel_i/state` (`vesselsim.<model>.State`), `/G/hulls` (`foxglove.SceneUpdate`, once at the
//! group's first snapshot: a box of the hull's length and beam per vessel, locked to its frame,
//! in the group's colour), `/G/vessel_i/location` (`foxglove.LocationFix`, heading ψ) and
//! `/G/tracks` (`foxglove.SceneUpdate`, at the end: each track as a line strip in `ned`),
//! `/G/locations` (`foxglove.LocationFixes`: the group's `LocationFix`es in one message) and
//! `/G/states` (`vesselsim.<model>.States`: the group's `State`s in one message, the channel's
//! `vessels` metadata naming the vessel of each element).

use super::options::{Encoding, RecordOptions, Topic};
use super::state_schema::StateLayout;
use super::{RecordGroup, Snapshot};
use crate::error::{CoreError, CoreResult};
use crate::kinematics::euler2q;
use foxglove::messages::{
    Color, CubePrimitive, FrameTransform, FrameTransforms, LinePrimitive, LocationFix, LocationFixes, Point3, Pose,
    PoseInFrame, PosesInFrame, Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector3,
};
use foxglove::Encode;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::sync::mpsc::Receiver;

pub(super) type Writer = mcap::Writer<BufWriter<File>>;

/// What the recorder hands the writer thread.
pub(super) enum Job {
    /// A snapshot of group `.0`.
    Snapshot(usize, Snapshot),
    /// The run stopped early: write a `vesselsim.stopped` metadata record.
    Stopped(BTreeMap<String, String>),
}

pub(super) fn io_err(context: impl Into<String>, e: impl std::fmt::Display) -> CoreError {
    CoreError::Io { context: context.into(), message: e.to_string() }
}

const POSE_JSON_SCHEMA: &str = r#"{"title":"foxglove.PoseInFrame","type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"frame_id":{"type":"string"},"pose":{"type":"object","properties":{"position":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}}}"#;

const TF_JSON_SCHEMA: &str = r#"{"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":{"type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}}}}"#;

/// Group colours (Foxglove's default palette order), cycled.
const PALETTE: [[f64; 3]; 6] =
    [[0.25, 0.55, 0.95], [0.95, 0.45, 0.2], [0.3, 0.75, 0.35], [0.85, 0.25, 0.45], [0.6, 0.4, 0.9], [0.9, 0.8, 0.2]];

fn color(group: usize, alpha: f64) -> Color {
    let [r, g, b] = PALETTE[group % PALETTE.len()];
    Color { r, g, b, a: alpha }
}

/// Float precision's latitude and longitude grid: 2²⁴ steps per degree.
const LAT_LON_GRID: f64 = (1u64 << 24) as f64;

/// Most points a track keeps; past it, every other point is dropped and the stride doubles.
const MAX_TRACK_POINTS: usize = 4096;

struct Track {
    points: Vec<Point3>,
    stride: u64,
    seen: u64,
}

impl Track {
    fn push(&mut self, p: Point3) {
        if self.seen.is_multiple_of(self.stride) {
            if self.points.len() == MAX_TRACK_POINTS {
                let kept: Vec<Point3> = self.points.iter().step_by(2).copied().collect();
                self.points = kept;
                self.stride *= 2;
            }
            if self.seen.is_multiple_of(self.stride) {
                self.points.push(p);
            }
        }
        self.seen += 1;
    }
}

/// Channels of one group.
struct GroupChannels {
    /// `<group>/vessel_<label>` of each recorded vessel, formatted once.
    frames: Vec<String>,
    pose: Vec<u16>,
    poses: Option<u16>,
    location: Vec<u16>,
    locations: Option<u16>,
    hulls: Option<u16>,
    tracks: Option<u16>,
    /// Per vessel: its state channel and layout, made at its first snapshot.
    state: Vec<Option<(u16, usize)>>,
    /// The group's `states` channel and its layout (the union of its vessels' recorded
    /// values), made at the group's first snapshot.
    states: Option<(u16, StateLayout)>,
    scene_written: bool,
    tracks_data: Vec<Track>,
    last_ns: u64,
}

/// The writer: its file, channels and scratch buffers.
pub(super) struct LogWriter {
    w: Writer,
    opts: RecordOptions,
    groups: Vec<RecordGroup>,
    tf: Option<u16>,
    ch: Vec<GroupChannels>,
    layouts: Vec<StateLayout>,
    layout_schemas: Vec<u16>,
    seq: u32,
    count: u64,
    buf: Vec<u8>,
    nested: Vec<Vec<u8>>,
    signals: Vec<f64>,
}

fn encoding_names(e: Encoding) -> (&'static str, &'static str) {
    match e {
        Encoding::Protobuf => ("protobuf", "protobuf"),
        Encoding::Json => ("jsonschema", "json"),
    }
}

impl LogWriter {
    /// Add the schemas and channels known before the first snapshot.
    pub(super) fn new(mut w: Writer, groups: Vec<RecordGroup>, opts: RecordOptions) -> CoreResult<Self> {
        let (schema_enc, msg_enc) = encoding_names(opts.encoding);
        let empty = BTreeMap::new();
        let schema = |w: &mut Writer, name: &str, json: &str, proto: Option<foxglove::Schema>| -> CoreResult<u16> {
            let data: Vec<u8> = match opts.encoding {
                Encoding::Json => json.as_bytes().to_vec(),
                Encoding::Protobuf => proto.map(|s| s.data.into_owned()).unwrap_or_default(),
            };
            w.add_schema(name, schema_enc, &data).map_err(|e| io_err("adding schema", e))
        };
        let channel = |w: &mut Writer, schema: u16, topic: &str| -> CoreResult<u16> {
            w.add_channel(schema, topic, msg_enc, &empty).map_err(|e| io_err("adding channel", e))
        };
        let tf = if opts.has(Topic::Tf) {
            let s = schema(&mut w, "foxglove.FrameTransforms", TF_JSON_SCHEMA, FrameTransforms::get_schema())?;
            Some(channel(&mut w, s, "/tf")?)
        } else {
            None
        };
        let pose_schema = if opts.has(Topic::Pose) {
            Some(schema(&mut w, "foxglove.PoseInFrame", POSE_JSON_SCHEMA, PoseInFrame::get_schema())?)
        } else {
            None
        };
        let pb = |w: &mut Writer, name: &str, s: Option<foxglove::Schema>| -> CoreResult<u16> {
            let data = s.map(|s| s.data.into_owned()).unwrap_or_default();
            w.add_schema(name, "protobuf", &data).map_err(|e| io_err("adding schema", e))
        };
        let poses_schema = if opts.has(Topic::Poses) {
            Some(pb(&mut w, "foxglove.PosesInFrame", PosesInFrame::get_schema())?)
        } else {
            None
        };
        let loc_schema = if opts.has(Topic::Location) {
            Some(pb(&mut w, "foxglove.LocationFix", LocationFix::get_schema())?)
        } else {
            None
        };
        let locs_schema = if opts.has(Topic::Locations) {
            Some(pb(&mut w, "foxglove.LocationFixes", LocationFixes::get_schema())?)
        } else {
            None
        };
        let scene_schema = if opts.has(Topic::Scene) || opts.has(Topic::Track) {
            Some(pb(&mut w, "foxglove.SceneUpdate", SceneUpdate::get_schema())?)
        } else {
            None
        };
        let mut ch = Vec::with_capacity(groups.len());
        for g in &groups {
            let n = g.rows.len();
            let mut gc = GroupChannels {
                frames: g.labels.iter().map(|l| format!("{}/vessel_{l}", g.name)).collect(),
                pose: Vec::new(),
                poses: None,
                location: Vec::new(),
                locations: None,
                hulls: None,
                tracks: None,
                state: vec![None; n],
                states: None,
                scene_written: false,
                tracks_data: Vec::new(),
                last_ns: 0,
            };
            if let Some(s) = poses_schema {
                gc.poses = Some(channel(&mut w, s, &format!("/{}/poses", g.name))?);
            }
            if let Some(s) = locs_schema {
                gc.locations = Some(channel(&mut w, s, &format!("/{}/locations", g.name))?);
            }
            if let (Some(s), true) = (scene_schema, opts.has(Topic::Scene)) {
                gc.hulls = Some(channel(&mut w, s, &format!("/{}/hulls", g.name))?);
            }
            if let (Some(s), true) = (scene_schema, opts.has(Topic::Track)) {
                gc.tracks = Some(channel(&mut w, s, &format!("/{}/tracks", g.name))?);
                gc.tracks_data = (0..n).map(|_| Track { points: Vec::new(), stride: 1, seen: 0 }).collect();
            }
            for &label in &g.labels {
                if let Some(s) = pose_schema {
                    gc.pose.push(channel(&mut w, s, &format!("/{}/vessel_{label}/pose", g.name))?);
                }
                if let Some(s) = loc_schema {
                    gc.location.push(channel(&mut w, s, &format!("/{}/vessel_{label}/location", g.name))?);
                }
            }
            ch.push(gc);
        }
        Ok(LogWriter {
            w,
            opts,
            groups,
            tf,
            ch,
            layouts: Vec::new(),
            layout_schemas: Vec::new(),
            seq: 0,
            count: 0,
            buf: Vec::with_capacity(4096),
            nested: Vec::new(),
            signals: Vec::new(),
        })
    }

    fn write(&mut self, channel_id: u16, ns: u64, data: &[u8]) -> CoreResult<()> {
        self.w
            .write_to_known_channel(
                &mcap::records::MessageHeader { channel_id, sequence: self.seq, log_time: ns, publish_time: ns },
                data,
            )
            .map_err(|e| io_err("writing a message", e))?;
        self.count += 1;
        Ok(())
    }

    fn write_msg(&mut self, channel_id: u16, ns: u64, m: &impl prost::Message) -> CoreResult<()> {
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        m.encode(&mut buf).map_err(|e| io_err("encoding a message", e))?;
        let r = self.write(channel_id, ns, &buf);
        self.buf = buf;
        r
    }

    fn write_json(&mut self, channel_id: u16, ns: u64, v: &Value) -> CoreResult<()> {
        let data = serde_json::to_vec(v).map_err(|e| io_err("encoding a message", e))?;
        self.write(channel_id, ns, &data)
    }

    /// The state channel of vessel `i` of group `g`, made (with its layout) at its first snapshot.
    fn state_channel(&mut self, g: usize, i: usize, extras: &[(String, f64)]) -> CoreResult<(u16, usize)> {
        if let Some(c) = self.ch[g].state[i] {
            return Ok(c);
        }
        let info = &self.groups[g].info;
        let layout = StateLayout::new(info, extras, self.opts.single)?;
        let k = match self.layouts.iter().position(|l| *l == layout) {
            Some(k) => k,
            None => {
                let (enc, _) = encoding_names(self.opts.encoding);
                let data = match self.opts.encoding {
                    Encoding::Protobuf => layout.descriptor_set(),
                    Encoding::Json => layout.json_schema(info).into_bytes(),
                };
                let s = self.w.add_schema(&layout.schema_name(), enc, &data).map_err(|e| io_err("adding schema", e))?;
                self.layouts.push(layout);
                self.layout_schemas.push(s);
                self.layouts.len() - 1
            }
        };
        let topic = format!("/{}/vessel_{}/state", self.groups[g].name, self.groups[g].labels[i]);
        let (_, msg_enc) = encoding_names(self.opts.encoding);
        let id = self
            .w
            .add_channel(self.layout_schemas[k], &topic, msg_enc, &BTreeMap::new())
            .map_err(|e| io_err("adding channel", e))?;
        self.ch[g].state[i] = Some((id, k));
        Ok((id, k))
    }

    /// Write every message of one snapshot of group `g`.
    pub(super) fn snapshot(&mut self, g: usize, snap: &Snapshot) -> CoreResult<()> {
        let group = self.groups.get(g).ok_or_else(|| io_err("MCAP recorder", format!("no group {g}")))?;
        let (nx, nu) = (group.info.states.len(), group.info.inputs.len());
        let n = group.rows.len();
        if snap.eta.len() != n || snap.states.len() != n * nx || snap.inputs.len() != n * nu {
            return Err(io_err(
                "MCAP recorder",
                format!("snapshot of group {} does not match its {n} recorded vessels", group.name),
            ));
        }
        let ns = self.opts.start_time_ns.saturating_add((snap.t * 1e9).round().max(0.0) as u64);
        let ts = Timestamp::new((ns / 1_000_000_000).min(u32::MAX as u64) as u32, (ns % 1_000_000_000) as u32);
        let json = self.opts.encoding == Encoding::Json;
        // float precision: positions and quaternions rounded to 32-bit floats (their schemas
        // hold doubles), so they compress like the state's floats
        let single = self.opts.single;
        let r = move |x: f64| if single { x as f32 as f64 } else { x };
        let poses: Vec<Pose> = snap
            .eta
            .iter()
            .map(|e| {
                let q = euler2q(e[3], e[4], e[5]);
                Pose {
                    position: Some(Vector3 { x: r(e[0]), y: r(e[1]), z: r(e[2]) }),
                    orientation: Some(Quaternion { x: r(q[1]), y: r(q[2]), z: r(q[3]), w: r(q[0]) }),
                }
            })
            .collect();
        if self.opts.has(Topic::Scene) && !self.ch[g].scene_written {
            self.scene(g, ts, ns)?;
        }
        if let Some(tf) = self.tf {
            let h = std::f64::consts::FRAC_1_SQRT_2;
            let mut transforms = Vec::with_capacity(n + 1);
            transforms.push(FrameTransform {
                timestamp: Some(ts),
                parent_frame_id: "world".into(),
                child_frame_id: "ned".into(),
                translation: Some(Vector3 { x: 0.0, y: 0.0, z: 0.0 }),
                rotation: Some(Quaternion { x: h, y: h, z: 0.0, w: 0.0 }),
            });
            for (i, p) in poses.iter().enumerate() {
                transforms.push(FrameTransform {
                    timestamp: Some(ts),
                    parent_frame_id: "ned".into(),
                    child_frame_id: self.ch[g].frames[i].clone(),
                    translation: p.position,
                    rotation: p.orientation,
                });
            }
            if json {
                let v = json!({"transforms": transforms.iter().map(|t| json!({
                    "timestamp": ts_json(ns), "parent_frame_id": t.parent_frame_id,
                    "child_frame_id": t.child_frame_id, "translation": v3_json(&t.translation),
                    "rotation": q_json(&t.rotation),
                })).collect::<Vec<_>>()});
                self.write_json(tf, ns, &v)?;
            } else {
                self.write_msg(tf, ns, &FrameTransforms { transforms })?;
            }
        }
        for (i, p) in poses.iter().enumerate() {
            if let Some(&c) = self.ch[g].pose.get(i) {
                if json {
                    let v = json!({"timestamp": ts_json(ns), "frame_id": "ned",
                        "pose": {"position": v3_json(&p.position), "orientation": q_json(&p.orientation)}});
                    self.write_json(c, ns, &v)?;
                } else {
                    self.write_msg(
                        c,
                        ns,
                        &PoseInFrame { timestamp: Some(ts), frame_id: "ned".into(), pose: Some(*p) },
                    )?;
                }
            }
        }
        if let Some(c) = self.ch[g].poses {
            self.write_msg(c, ns, &PosesInFrame { timestamp: Some(ts), frame_id: "ned".into(), poses: poses.clone() })?;
        }
        if self.opts.has(Topic::Location) || self.opts.has(Topic::Locations) {
            let col = color(g, 1.0);
            let fix = |i: usize| {
                let e = &snap.eta[i];
                let (latitude, longitude) = self.opts.origin.lat_lon(e[0], e[1]);
                // float precision: latitude and longitude on a 2⁻²⁴ deg grid (6.6 mm north-south)
                let grid = |d: f64| if single { (d * LAT_LON_GRID).round() / LAT_LON_GRID } else { d };
                LocationFix {
                    timestamp: Some(ts),
                    frame_id: self.ch[g].frames[i].clone(),
                    latitude: grid(latitude),
                    longitude: grid(longitude),
                    altitude: r(-e[2]),
                    heading: Some(r(e[5].rem_euclid(std::f64::consts::TAU))),
                    color: Some(col),
                    ..Default::default()
                }
            };
            let fixes: Vec<LocationFix> = (0..n).map(fix).collect();
            if self.opts.has(Topic::Location) {
                for (i, f) in fixes.iter().enumerate() {
                    let c = self.ch[g].location[i];
                    self.write_msg(c, ns, f)?;
                }
            }
            if let Some(c) = self.ch[g].locations {
                self.write_msg(c, ns, &LocationFixes { fixes })?;
            }
        }
        if self.opts.has(Topic::State) {
            let empty = Vec::new();
            for i in 0..n {
                let extras = snap.extras.get(i).unwrap_or(&empty);
                let (c, k) = self.state_channel(g, i, extras)?;
                let realigned;
                let extras = if self.layouts[k].fits(extras) {
                    extras
                } else {
                    let label = self.groups[g].labels[i];
                    let name = &self.groups[g].name;
                    realigned = self.layouts[k]
                        .realign(extras)
                        .map_err(|e| io_err(format!("MCAP recorder: vessel {label} of group {name}"), e))?;
                    &realigned
                };
                self.signals.clear();
                self.signals.extend_from_slice(&snap.states[i * nx..(i + 1) * nx]);
                self.signals.extend_from_slice(&snap.inputs[i * nu..(i + 1) * nu]);
                if json {
                    let v = self.layouts[k].json(snap.t, snap.diverged[i], &self.signals, extras);
                    self.write_json(c, ns, &v)?;
                } else {
                    let mut buf = std::mem::take(&mut self.buf);
                    buf.clear();
                    self.layouts[k].encode(snap.t, snap.diverged[i], &self.signals, extras, &mut buf, &mut self.nested);
                    let r = self.write(c, ns, &buf);
                    self.buf = buf;
                    r?;
                }
            }
        }
        if self.opts.has(Topic::States) {
            self.states(g, ns, snap)?;
        }
        let gc = &mut self.ch[g];
        gc.last_ns = ns;
        for (track, p) in gc.tracks_data.iter_mut().zip(&poses) {
            let v = p.position.unwrap_or_default();
            track.push(Point3 { x: v.x, y: v.y, z: v.z });
        }
        self.seq = self.seq.wrapping_add(1);
        Ok(())
    }

    /// The group's `states` message: every vessel's `State` as element k of `vessels`. The
    /// layout holds every value any of the group's vessels records at its first snapshot (a
    /// vessel without one of them writes NaN for it).
    fn states(&mut self, g: usize, ns: u64, snap: &Snapshot) -> CoreResult<()> {
        let group = &self.groups[g];
        let (nx, nu) = (group.info.states.len(), group.info.inputs.len());
        if self.ch[g].states.is_none() {
            let mut union: Vec<(String, f64)> = Vec::new();
            for extras in &snap.extras {
                for (name, _) in extras {
                    if !union.iter().any(|(n, _)| n == name) {
                        union.push((name.clone(), 0.0));
                    }
                }
            }
            let layout = StateLayout::new(&group.info, &union, self.opts.single)?;
            let schema = self
                .w
                .add_schema(&layout.group_schema_name(), "protobuf", &layout.group_descriptor_set())
                .map_err(|e| io_err("adding schema", e))?;
            let labels: Vec<String> = group.labels.iter().map(|l| l.to_string()).collect();
            let metadata = BTreeMap::from([("vessels".to_string(), labels.join(" "))]);
            let id = self
                .w
                .add_channel(schema, &format!("/{}/states", group.name), "protobuf", &metadata)
                .map_err(|e| io_err("adding channel", e))?;
            self.ch[g].states = Some((id, layout));
        }
        let Some((id, layout)) = self.ch[g].states.take() else { return Ok(()) };
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        let mut one = Vec::with_capacity(256);
        let empty = Vec::new();
        let mut result = Ok(());
        for i in 0..group.rows.len() {
            let extras = snap.extras.get(i).unwrap_or(&empty);
            let realigned;
            let extras = if layout.fits(extras) {
                extras
            } else {
                match layout.realign(extras) {
                    Ok(r) => {
                        realigned = r;
                        &realigned
                    }
                    Err(e) => {
                        result = Err(io_err(
                            format!("MCAP recorder: vessel {} of group {}", group.labels[i], group.name),
                            e,
                        ));
                        break;
                    }
                }
            };
            self.signals.clear();
            self.signals.extend_from_slice(&snap.states[i * nx..(i + 1) * nx]);
            self.signals.extend_from_slice(&snap.inputs[i * nu..(i + 1) * nu]);
            one.clear();
            layout.encode(snap.t, snap.diverged[i], &self.signals, extras, &mut one, &mut self.nested);
            prost::encoding::encode_key(1, prost::encoding::WireType::LengthDelimited, &mut buf);
            prost::encoding::encode_varint(one.len() as u64, &mut buf);
            buf.extend_from_slice(&one);
        }
        if result.is_ok() {
            result = self.write(id, ns, &buf);
        }
        self.buf = buf;
        self.ch[g].states = Some((id, layout));
        result
    }

    /// The hull boxes of group `g`: length × beam × beam/2, locked to each vessel's frame.
    fn scene(&mut self, g: usize, ts: Timestamp, ns: u64) -> CoreResult<()> {
        let group = &self.groups[g];
        let length = group.info.length.unwrap_or(1.0);
        let beam = group.info.beam.unwrap_or(length / 6.0);
        let entities = (0..group.rows.len())
            .map(|i| {
                let frame = self.ch[g].frames[i].clone();
                SceneEntity {
                    timestamp: Some(ts),
                    id: frame.clone(),
                    frame_id: frame,
                    frame_locked: true,
                    cubes: vec![CubePrimitive {
                        pose: Some(Pose {
                            position: Some(Vector3::default()),
                            orientation: Some(Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }),
                        }),
                        size: Some(Vector3 { x: length, y: beam, z: beam / 2.0 }),
                        color: Some(color(g, 0.9)),
                    }],
                    ..Default::default()
                }
            })
            .collect();
        let c = self.ch[g].hulls.ok_or_else(|| io_err("MCAP recorder", "no hull channel"))?;
        self.write_msg(c, ns, &SceneUpdate { deletions: Vec::new(), entities })?;
        self.ch[g].scene_written = true;
        Ok(())
    }

    /// Write a metadata record.
    pub(super) fn metadata(&mut self, name: &str, metadata: BTreeMap<String, String>) -> CoreResult<()> {
        self.w
            .write_metadata(&mcap::records::Metadata { name: name.into(), metadata })
            .map_err(|e| io_err("writing MCAP metadata", e))
    }

    /// Write the tracks and close the file. Returns the number of messages written.
    pub(super) fn finish(mut self) -> CoreResult<u64> {
        for g in 0..self.ch.len() {
            let Some(c) = self.ch[g].tracks else { continue };
            let ns = self.ch[g].last_ns;
            let ts = Timestamp::new((ns / 1_000_000_000).min(u32::MAX as u64) as u32, (ns % 1_000_000_000) as u32);
            let entities = self.ch[g]
                .tracks_data
                .iter()
                .enumerate()
                .map(|(i, t)| SceneEntity {
                    timestamp: Some(ts),
                    id: format!("{}/track", self.ch[g].frames[i]),
                    frame_id: "ned".into(),
                    lines: vec![LinePrimitive {
                        r#type: 0, // LINE_STRIP
                        pose: Some(Pose {
                            position: Some(Vector3::default()),
                            orientation: Some(Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }),
                        }),
                        thickness: 2.0,
                        scale_invariant: true,
                        points: t.points.clone(),
                        color: Some(color(g, 1.0)),
                        ..Default::default()
                    }],
                    ..Default::default()
                })
                .collect();
            self.write_msg(c, ns, &SceneUpdate { deletions: Vec::new(), entities })?;
        }
        self.w.finish().map_err(|e| io_err("finishing the MCAP file", e))?;
        Ok(self.count)
    }
}

fn ts_json(ns: u64) -> Value {
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn v3_json(v: &Option<Vector3>) -> Value {
    let v = v.unwrap_or_default();
    json!({"x": v.x, "y": v.y, "z": v.z})
}

fn q_json(q: &Option<Quaternion>) -> Value {
    let q = q.unwrap_or_default();
    json!({"x": q.x, "y": q.y, "z": q.z, "w": q.w})
}

/// The writer thread's loop: snapshots until the recorder hangs up, then the tracks and the
/// summary.
pub(super) fn write_loop(mut log: LogWriter, rx: Receiver<Job>) -> CoreResult<u64> {
    for job in rx {
        match job {
            Job::Snapshot(g, snap) => log.snapshot(g, &snap)?,
            Job::Stopped(md) => log.metadata("vesselsim.stopped", md)?,
        }
    }
    log.finish()
}
