//! Reading logs back into columns: every numeric field of every message of the chosen topics.
//!
//! Protobuf messages are decoded with the schema the file carries (any schema, not only
//! vesselsim's), JSON messages as JSON; nested fields are flattened with dots
//! (`pose.position.x`, `heading_pid.psi_d`), a repeated field gives its length as `n_<name>`,
//! strings are skipped, booleans read as 0/1. Each topic also gets `log_time` (s since the Unix
//! epoch). Messages of other topics are never decoded.
//!
//! A group's `states` channel (`vesselsim.<model>.States`, one message of every vessel's `State`)
//! reads as one topic per vessel, `/<group>/vessel_<i>/state`, as a log of per-vessel `state`
//! topics would: [`grouped_topics`] names them.

use super::mcap_writer::io_err;
use crate::error::CoreResult;
use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor, ReflectMessage, Value};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Topic → field → values, one per message.
pub type Columns = BTreeMap<String, BTreeMap<String, Vec<f64>>>;

fn push(cols: &mut BTreeMap<String, Vec<f64>>, key: String, v: f64) {
    cols.entry(key).or_default().push(v);
}

fn flatten_proto(prefix: &str, msg: &DynamicMessage, cols: &mut BTreeMap<String, Vec<f64>>) {
    for field in msg.descriptor().fields() {
        let name = if prefix.is_empty() { field.name().to_string() } else { format!("{prefix}.{}", field.name()) };
        let value = msg.get_field(&field);
        flatten_value(name, &value, cols);
    }
}

fn flatten_value(name: String, value: &Value, cols: &mut BTreeMap<String, Vec<f64>>) {
    let v = match value {
        Value::F64(v) => *v,
        Value::F32(v) => f64::from(*v),
        Value::I32(v) | Value::EnumNumber(v) => f64::from(*v),
        Value::I64(v) => *v as f64,
        Value::U32(v) => f64::from(*v),
        Value::U64(v) => *v as f64,
        Value::Bool(b) => f64::from(u8::from(*b)),
        Value::Message(m) => return flatten_proto(&name, m, cols),
        Value::List(l) => {
            let (head, last) = match name.rsplit_once('.') {
                Some((h, l)) => (format!("{h}."), l.to_string()),
                None => (String::new(), name.clone()),
            };
            return push(cols, format!("{head}n_{last}"), l.len() as f64);
        }
        Value::Map(m) => return push(cols, format!("n_{name}"), m.len() as f64),
        Value::String(_) | Value::Bytes(_) => return,
    };
    push(cols, name, v);
}

fn flatten_json(prefix: &str, value: &serde_json::Value, cols: &mut BTreeMap<String, Vec<f64>>) {
    let key = |k: &str| if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
    match value {
        serde_json::Value::Object(m) => {
            for (k, v) in m {
                match v {
                    serde_json::Value::Array(a) => push(cols, key(&format!("n_{k}")), a.len() as f64),
                    _ => flatten_json(&key(k), v, cols),
                }
            }
        }
        serde_json::Value::Number(n) => push(cols, prefix.to_string(), n.as_f64().unwrap_or(f64::NAN)),
        serde_json::Value::Bool(b) => push(cols, prefix.to_string(), f64::from(u8::from(*b))),
        _ => {}
    }
}

/// How one channel's messages are decoded.
enum Decoder {
    Proto(MessageDescriptor),
    /// A `vesselsim.<model>.States` channel: element k of `vessels` goes to topic `.1[k]`.
    Grouped(MessageDescriptor, Vec<String>),
    Json,
    Skip,
}

/// The per-vessel topics a grouped `states` channel reads as (`/<group>/vessel_<i>/state` for
/// each label of its `vessels` metadata), or `None` for any other channel.
pub fn grouped_topics(topic: &str, schema_name: &str, metadata: &BTreeMap<String, String>) -> Option<Vec<String>> {
    let prefix = topic.strip_suffix("/states")?;
    if !(schema_name.starts_with("vesselsim.") && schema_name.ends_with(".States")) {
        return None;
    }
    let labels = metadata.get("vessels")?;
    Some(labels.split_whitespace().map(|l| format!("{prefix}/vessel_{l}/state")).collect())
}

/// Read the topics `topics` (None: every topic) of the log at `path` into columns.
pub fn read_columns(path: &Path, topics: Option<&[String]>) -> CoreResult<Columns> {
    let bytes = std::fs::read(path).map_err(|e| io_err(format!("reading {}", path.display()), e))?;
    let what = |e: mcap::McapError| io_err(format!("{} is not a readable MCAP log", path.display()), e);
    let mut decoders: HashMap<u16, Decoder> = HashMap::new();
    let mut out = Columns::new();
    if let Some(t) = topics {
        for topic in t {
            out.entry(topic.clone()).or_default();
        }
    }
    for msg in mcap::MessageStream::new(&bytes).map_err(what)? {
        let msg = msg.map_err(what)?;
        let ch = &msg.channel;
        let grouped = ch.schema.as_ref().and_then(|s| grouped_topics(&ch.topic, &s.name, &ch.metadata));
        if let Some(t) = topics {
            let wanted = |x: &String| *x == ch.topic || grouped.as_ref().is_some_and(|g| g.contains(x));
            if !t.iter().any(wanted) {
                continue;
            }
        }
        let decoder = decoders.entry(ch.id).or_insert_with(|| match (ch.message_encoding.as_str(), &ch.schema) {
            ("json", _) => Decoder::Json,
            ("protobuf", Some(s)) if s.encoding == "protobuf" => {
                match DescriptorPool::decode(s.data.as_ref()).ok().and_then(|pool| pool.get_message_by_name(&s.name)) {
                    Some(d) => match grouped.clone() {
                        Some(g) => Decoder::Grouped(d, g),
                        None => Decoder::Proto(d),
                    },
                    None => Decoder::Skip,
                }
            }
            _ => Decoder::Skip,
        });
        if let Decoder::Grouped(desc, names) = decoder {
            let m = DynamicMessage::decode(desc.clone(), msg.data.as_ref())
                .map_err(|e| io_err(format!("{}: a message on {}", path.display(), ch.topic), e))?;
            let vessels = m.get_field_by_name("vessels");
            let list = vessels.as_deref().and_then(|v| v.as_list()).unwrap_or(&[]);
            for (k, v) in list.iter().enumerate() {
                let (Some(name), Value::Message(state)) = (names.get(k), v) else { continue };
                if topics.is_some_and(|t| !t.contains(name)) {
                    continue;
                }
                let cols = out.entry(name.clone()).or_default();
                flatten_proto("", state, cols);
                push(cols, "log_time".into(), msg.log_time as f64 * 1e-9);
            }
            continue;
        }
        let cols = out.entry(ch.topic.clone()).or_default();
        match decoder {
            Decoder::Skip | Decoder::Grouped(..) => continue,
            Decoder::Json => {
                let v: serde_json::Value = serde_json::from_slice(&msg.data)
                    .map_err(|e| io_err(format!("{}: a message on {}", path.display(), ch.topic), e))?;
                flatten_json("", &v, cols);
            }
            Decoder::Proto(desc) => {
                let m = DynamicMessage::decode(desc.clone(), msg.data.as_ref())
                    .map_err(|e| io_err(format!("{}: a message on {}", path.display(), ch.topic), e))?;
                flatten_proto("", &m, cols);
            }
        }
        push(cols, "log_time".into(), msg.log_time as f64 * 1e-9);
    }
    Ok(out)
}
