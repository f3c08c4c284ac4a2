//! The `vesselsim.<model>.State` message of a vessel's `state` topic: its schema (a protobuf
//! `FileDescriptorSet` or a JSON Schema) and its encoding; and the group's
//! `vesselsim.<model>.States` (`repeated State vessels = 1`) of its `states` topic.
//!
//! Fields: `t` (s), `diverged`, every state and input of the model by name, then the recorded
//! values of the controller and disturbances, nested by the prefix of their dotted names, so a
//! Foxglove message path addresses them as `/mariner/vessel_0/state.heading_pid.psi_d`.
//! Protobuf field numbers: `t` = 1, `diverged` = 2, states and inputs 3, 4, … in the model's
//! order, then un-prefixed recorded values, then one nested message per prefix (its leaves
//! numbered 1, 2, … in the order recorded). Zeros are not written (proto3 defaults).

use crate::error::{CoreError, CoreResult};
use crate::vessel::VesselInfo;
use prost::encoding::{encode_key, encode_varint, WireType};
use prost::Message;
use prost_types::field_descriptor_proto::{Label, Type};
use prost_types::{DescriptorProto, FieldDescriptorProto, FileDescriptorProto, FileDescriptorSet};
use serde_json::{json, Map, Value};

/// A name made a protobuf identifier: `[A-Za-z0-9_]`, not starting with a digit.
fn ident(name: &str) -> String {
    let mut s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

/// `heading_pid` → `HeadingPid`.
fn camel(name: &str) -> String {
    name.split('_').filter(|p| !p.is_empty()).map(|p| p[..1].to_ascii_uppercase() + &p[1..]).collect()
}

/// Where a recorded value goes: a top-level field or a leaf of a nested message.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Top(u32),
    Nested { group: usize, field: u32 },
}

/// A nested message of recorded values: (field name, number, leaves (name, number)).
type Group = (String, u32, Vec<(String, u32)>);

/// The layout of one vessel's `State` message: fixed when its first snapshot is recorded.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StateLayout {
    model: String,
    /// Values as protobuf `float` (32-bit) instead of `double` (`t` stays a double).
    single: bool,
    /// State then input names (fields 3, 4, …).
    signals: Vec<String>,
    /// Recorded values' full names, in the order the vessel records them.
    extra_names: Vec<String>,
    extra_slots: Vec<Slot>,
    /// Un-prefixed recorded values (field name, number).
    top: Vec<(String, u32)>,
    /// Nested messages.
    groups: Vec<Group>,
}

impl StateLayout {
    /// The layout for a vessel of model `info` recording `extras` (names in their order).
    pub(crate) fn new(info: &VesselInfo, extras: &[(String, f64)], single: bool) -> CoreResult<Self> {
        let signals: Vec<String> = info.states.iter().chain(info.inputs.iter()).map(|s| ident(s.name)).collect();
        let mut used: std::collections::BTreeSet<String> = ["t", "diverged"].iter().map(|s| s.to_string()).collect();
        for s in &signals {
            if !used.insert(s.clone()) {
                return Err(CoreError::Parameter {
                    key: format!("{}: state or input '{s}'", info.name),
                    message: "appears twice (a log needs distinct names)".into(),
                });
            }
        }
        let mut next = 3 + signals.len() as u32;
        let mut top = Vec::new();
        let mut groups: Vec<Group> = Vec::new();
        let mut extra_slots = Vec::with_capacity(extras.len());
        let dup = |name: &str| CoreError::Parameter {
            key: format!("{}: recorded value '{name}'", info.name),
            message: "clashes with another field of the state message".into(),
        };
        // top-level names first so the numbers do not depend on interleaving
        for (name, _) in extras.iter().filter(|(n, _)| !n.contains('.')) {
            let f = ident(name);
            if !used.insert(f.clone()) {
                return Err(dup(name));
            }
            top.push((f, next));
            next += 1;
        }
        for (name, _) in extras {
            match name.split_once('.') {
                None => {
                    let f = ident(name);
                    extra_slots.push(Slot::Top(top.iter().find(|(n, _)| *n == f).map(|(_, k)| *k).unwrap_or(0)));
                }
                Some((prefix, leaf)) => {
                    let g = ident(prefix);
                    let gi = match groups.iter().position(|(n, _, _)| *n == g) {
                        Some(i) => i,
                        None => {
                            if !used.insert(g.clone()) {
                                return Err(dup(name));
                            }
                            groups.push((g, 0, Vec::new()));
                            groups.len() - 1
                        }
                    };
                    let leaves = &mut groups[gi].2;
                    let l = ident(leaf);
                    if leaves.iter().any(|(n, _)| *n == l) {
                        return Err(dup(name));
                    }
                    let k = leaves.len() as u32 + 1;
                    leaves.push((l, k));
                    extra_slots.push(Slot::Nested { group: gi, field: k });
                }
            }
        }
        for g in &mut groups {
            g.1 = next;
            next += 1;
        }
        Ok(StateLayout {
            model: ident(info.name),
            single,
            signals,
            extra_names: extras.iter().map(|(n, _)| n.clone()).collect(),
            extra_slots,
            top,
            groups,
        })
    }

    /// The message's full name, `vesselsim.<model>.State`.
    pub(crate) fn schema_name(&self) -> String {
        format!("vesselsim.{}.State", self.model)
    }

    /// Whether `extras` are the values this layout was made for (same names, same order).
    pub(crate) fn fits(&self, extras: &[(String, f64)]) -> bool {
        extras.len() == self.extra_names.len() && extras.iter().zip(&self.extra_names).all(|((a, _), b)| a == b)
    }

    /// `extras` in this layout's order when a vessel records them in another order or omits
    /// some at an instant (those read NaN: not recorded then); an error naming a value the
    /// layout does not hold (a schema cannot grow once written).
    pub(crate) fn realign(&self, extras: &[(String, f64)]) -> Result<Vec<(String, f64)>, String> {
        if let Some((name, _)) = extras.iter().find(|(n, _)| !self.extra_names.contains(n)) {
            return Err(format!(
                "recorded value '{name}' appeared after the vessel's first snapshot (its state schema holds {})",
                self.extra_names.join(", ")
            ));
        }
        Ok(self
            .extra_names
            .iter()
            .map(|n| (n.clone(), extras.iter().find(|(m, _)| m == n).map_or(f64::NAN, |(_, v)| *v)))
            .collect())
    }

    /// The grouped message's full name, `vesselsim.<model>.States`: `repeated State vessels = 1`,
    /// one element per recorded vessel of the group (in the order of the channel's `vessels`
    /// metadata).
    pub(crate) fn group_schema_name(&self) -> String {
        format!("vesselsim.{}.States", self.model)
    }

    /// The protobuf schema of the grouped message: `vesselsim.<model>.States` beside `State`.
    pub(crate) fn group_descriptor_set(&self) -> Vec<u8> {
        let mut set = FileDescriptorSet::decode(self.descriptor_set().as_slice()).unwrap_or_default();
        if let Some(file) = set.file.first_mut() {
            file.message_type.push(DescriptorProto {
                name: Some("States".into()),
                field: vec![FieldDescriptorProto {
                    name: Some("vessels".into()),
                    number: Some(1),
                    label: Some(Label::Repeated as i32),
                    r#type: Some(Type::Message as i32),
                    type_name: Some(format!(".{}", self.schema_name())),
                    json_name: Some("vessels".into()),
                    ..Default::default()
                }],
                ..Default::default()
            });
        }
        set.encode_to_vec()
    }

    /// The protobuf schema: a serialised `FileDescriptorSet` holding `vesselsim.<model>.State`.
    pub(crate) fn descriptor_set(&self) -> Vec<u8> {
        let field = |name: &str, number: u32, ty: Type, type_name: Option<String>| FieldDescriptorProto {
            name: Some(name.to_string()),
            number: Some(number as i32),
            label: Some(Label::Optional as i32),
            r#type: Some(ty as i32),
            type_name,
            json_name: Some(name.to_string()),
            ..Default::default()
        };
        let value = if self.single { Type::Float } else { Type::Double };
        let mut fields = vec![field("t", 1, Type::Double, None), field("diverged", 2, Type::Bool, None)];
        for (k, s) in self.signals.iter().enumerate() {
            fields.push(field(s, 3 + k as u32, value, None));
        }
        for (n, k) in &self.top {
            fields.push(field(n, *k, value, None));
        }
        let mut nested = Vec::new();
        for (g, k, leaves) in &self.groups {
            let type_name = camel(g) + "Values";
            fields.push(field(g, *k, Type::Message, Some(format!(".{}.{type_name}", self.schema_name()))));
            nested.push(DescriptorProto {
                name: Some(type_name),
                field: leaves.iter().map(|(n, k)| field(n, *k, value, None)).collect(),
                ..Default::default()
            });
        }
        let file = FileDescriptorProto {
            name: Some(format!("vesselsim/{}/State.proto", self.model)),
            package: Some(format!("vesselsim.{}", self.model)),
            message_type: vec![DescriptorProto {
                name: Some("State".into()),
                field: fields,
                nested_type: nested,
                ..Default::default()
            }],
            syntax: Some("proto3".into()),
            ..Default::default()
        };
        FileDescriptorSet { file: vec![file] }.encode_to_vec()
    }

    /// Append the protobuf encoding of one vessel's values to `buf` (`nested` is scratch space).
    pub(crate) fn encode(
        &self,
        t: f64,
        diverged: bool,
        signals: &[f64],
        extras: &[(String, f64)],
        buf: &mut Vec<u8>,
        nested: &mut Vec<Vec<u8>>,
    ) {
        let single = self.single;
        let double = |tag: u32, v: f64, buf: &mut Vec<u8>| {
            if v != 0.0 {
                if single {
                    encode_key(tag, WireType::ThirtyTwoBit, buf);
                    buf.extend_from_slice(&(v as f32).to_le_bytes());
                } else {
                    encode_key(tag, WireType::SixtyFourBit, buf);
                    buf.extend_from_slice(&v.to_le_bytes());
                }
            }
        };
        if t != 0.0 {
            encode_key(1, WireType::SixtyFourBit, buf);
            buf.extend_from_slice(&t.to_le_bytes());
        }
        if diverged {
            encode_key(2, WireType::Varint, buf);
            encode_varint(1, buf);
        }
        for (k, &v) in signals.iter().enumerate() {
            double(3 + k as u32, v, buf);
        }
        nested.resize_with(self.groups.len(), Vec::new);
        nested.iter_mut().for_each(|b| b.clear());
        for ((_, v), slot) in extras.iter().zip(&self.extra_slots) {
            match *slot {
                Slot::Top(tag) => double(tag, *v, buf),
                Slot::Nested { group, field } => double(field, *v, &mut nested[group]),
            }
        }
        for ((_, tag, _), b) in self.groups.iter().zip(nested.iter()) {
            if !b.is_empty() {
                encode_key(*tag, WireType::LengthDelimited, buf);
                encode_varint(b.len() as u64, buf);
                buf.extend_from_slice(b);
            }
        }
    }

    /// The JSON Schema of the same message (units from the model's self-description).
    pub(crate) fn json_schema(&self, info: &VesselInfo) -> String {
        let mut props = Map::new();
        props.insert("t".into(), json!({"type": "number", "description": "time (s)"}));
        props.insert("diverged".into(), json!({"type": "boolean"}));
        for (s, name) in info.states.iter().chain(info.inputs.iter()).zip(&self.signals) {
            props.insert(
                name.clone(),
                json!({"type": "number", "description": format!("{} ({})", s.description, s.unit)}),
            );
        }
        for (n, _) in &self.top {
            props.insert(n.clone(), json!({"type": "number"}));
        }
        for (g, _, leaves) in &self.groups {
            let mut p = Map::new();
            for (n, _) in leaves {
                p.insert(n.clone(), json!({"type": "number"}));
            }
            props.insert(g.clone(), json!({"type": "object", "properties": p}));
        }
        json!({"title": self.schema_name(), "type": "object", "properties": props}).to_string()
    }

    /// The JSON encoding of one vessel's values.
    pub(crate) fn json(&self, t: f64, diverged: bool, signals: &[f64], extras: &[(String, f64)]) -> Value {
        let mut m = Map::new();
        m.insert("t".into(), json!(t));
        m.insert("diverged".into(), json!(diverged));
        for (name, v) in self.signals.iter().zip(signals) {
            m.insert(name.clone(), json!(v));
        }
        let mut nested: Vec<Map<String, Value>> = vec![Map::new(); self.groups.len()];
        for ((name, v), slot) in extras.iter().zip(&self.extra_slots) {
            match *slot {
                Slot::Top(_) => {
                    m.insert(ident(name), json!(v));
                }
                Slot::Nested { group, field } => {
                    let leaf = &self.groups[group].2[field as usize - 1].0;
                    nested[group].insert(leaf.clone(), json!(v));
                }
            }
        }
        for ((g, _, _), o) in self.groups.iter().zip(nested) {
            m.insert(g.clone(), Value::Object(o));
        }
        Value::Object(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vessel::Vessel;
    use crate::vessels::mariner::Mariner as FirstOrder;
    use prost_reflect::{DescriptorPool, DynamicMessage, Value as RValue};

    fn extras() -> Vec<(String, f64)> {
        vec![
            ("heading_pid.psi_d".into(), 0.5),
            ("gain".into(), 2.0),
            ("current.speed".into(), 0.0),
            ("heading_pid.error".into(), -0.25),
        ]
    }

    #[test]
    fn protobuf_round_trips_through_its_own_descriptor() {
        let info = FirstOrder::default().info();
        let layout = StateLayout::new(&info, &extras(), false).unwrap();
        let pool = DescriptorPool::decode(layout.descriptor_set().as_slice()).unwrap();
        let desc = pool.get_message_by_name(&layout.schema_name()).unwrap();
        let signals: Vec<f64> = (0..info.states.len() + info.inputs.len()).map(|k| 1.5 + k as f64).collect();
        let (mut buf, mut scratch) = (Vec::new(), Vec::new());
        layout.encode(12.5, true, &signals, &extras(), &mut buf, &mut scratch);
        let msg = DynamicMessage::decode(desc, buf.as_slice()).unwrap();
        assert_eq!(msg.get_field_by_name("t").unwrap().as_f64(), Some(12.5));
        assert_eq!(msg.get_field_by_name("diverged").unwrap().as_bool(), Some(true));
        let first = ident(info.states[0].name);
        assert_eq!(msg.get_field_by_name(&first).unwrap().as_f64(), Some(1.5));
        assert_eq!(msg.get_field_by_name("gain").unwrap().as_f64(), Some(2.0));
        let pid = msg.get_field_by_name("heading_pid").unwrap();
        let RValue::Message(pid) = pid.as_ref() else { panic!("heading_pid is not a message") };
        assert_eq!(pid.get_field_by_name("psi_d").unwrap().as_f64(), Some(0.5));
        assert_eq!(pid.get_field_by_name("error").unwrap().as_f64(), Some(-0.25));
        // a zero is a proto3 default: not written, read back as 0
        let cur = msg.get_field_by_name("current").unwrap();
        let RValue::Message(cur) = cur.as_ref() else { panic!("current is not a message") };
        assert_eq!(cur.get_field_by_name("speed").unwrap().as_f64(), Some(0.0));
    }

    #[test]
    fn json_nests_the_same_names() {
        let info = FirstOrder::default().info();
        let layout = StateLayout::new(&info, &extras(), false).unwrap();
        let n = info.states.len() + info.inputs.len();
        let v = layout.json(1.0, false, &vec![0.0; n], &extras());
        assert_eq!(v["heading_pid"]["error"], json!(-0.25));
        assert_eq!(v["gain"], json!(2.0));
        let schema: Value = serde_json::from_str(&layout.json_schema(&info)).unwrap();
        assert_eq!(schema["properties"]["heading_pid"]["properties"]["psi_d"]["type"], json!("number"));
    }

    #[test]
    fn clashing_names_are_refused() {
        let info = FirstOrder::default().info();
        let e = StateLayout::new(&info, &[("t".into(), 0.0)], false).unwrap_err().to_string();
        assert!(e.contains("recorded value 't'"), "{e}");
        let e = StateLayout::new(&info, &[("a.x".into(), 0.0), ("a.x".into(), 1.0)], false).unwrap_err().to_string();
        assert!(e.contains("'a.x'"), "{e}");
        let layout = StateLayout::new(&info, &extras(), false).unwrap();
        assert!(!layout.fits(&extras()[1..]));
        // a value missing at an instant reads NaN; a new one is an error
        let later = layout.realign(&extras()[1..]).unwrap();
        assert!(layout.fits(&later) && later[0].1.is_nan() && later[1].1 == 2.0);
        let e = layout.realign(&[("new.value".into(), 1.0)]).unwrap_err();
        assert!(e.contains("'new.value' appeared after"), "{e}");
    }
}
