//! The `[record]` table and the log's place and time (`[simulation] origin`, `start_time`).

use super::Ctx;
use crate::error::Result;
use serde::Deserialize;
use std::path::PathBuf;
use toml::Spanned;
use vesselsim_core::recorder::{Encoding, GeoOrigin, RecordOptions, Topic, DEFAULT_START_TIME_NS};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RecordToml {
    path: Option<Spanned<String>>,
    every: Option<Spanned<i64>>,
    vessels: Option<Spanned<Vec<i64>>>,
    first: Option<Spanned<i64>>,
    encoding: Option<Spanned<String>>,
    topics: Option<Spanned<Vec<String>>>,
    precision: Option<Spanned<String>>,
    compression_level: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct OriginToml {
    lat: f64,
    lon: f64,
}

/// Where and how often to record, and what.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordSpec {
    /// Output path, if given in the file.
    pub path: Option<PathBuf>,
    /// Record every `every` steps (≥ 1).
    pub every: u64,
    /// The campaign rows recorded (`vessels = [...]`, or `first = N` as 0..N), ascending; None:
    /// every vessel (allowed up to [`super::MAX_RECORDED_BY_DEFAULT`]).
    pub vessels: Option<Vec<usize>>,
    /// Encoding and topics (`encoding`, `topics`); origin and start time come from
    /// `[simulation]`.
    pub options: RecordOptions,
}

/// Parse `[record]` (`rows`: the campaign's row count).
pub(super) fn parse_record(ctx: &Ctx, r: &Spanned<RecordToml>, rows: usize) -> Result<RecordSpec> {
    let r = r.get_ref();
    let every = match &r.every {
        None => 1,
        Some(e) if *e.get_ref() >= 1 => *e.get_ref() as u64,
        Some(e) => return Err(ctx.err(e.span(), "record.every", format!("value {} must be >= 1", e.get_ref()))),
    };
    let path = match &r.path {
        None => None,
        Some(p) if !p.get_ref().trim().is_empty() => Some(PathBuf::from(p.get_ref())),
        Some(p) => return Err(ctx.err(p.span(), "record.path", "must not be empty")),
    };
    let vessels = match (&r.vessels, &r.first) {
        (Some(_), Some(f)) => return Err(ctx.err(f.span(), "record.first", "give `vessels` or `first`, not both")),
        (Some(v), None) => {
            let mut out = Vec::with_capacity(v.get_ref().len());
            for &i in v.get_ref() {
                if i < 0 || i as u64 >= rows as u64 {
                    return Err(ctx.err(
                        v.span(),
                        "record.vessels",
                        format!("vessel {i} out of range 0..={} (the campaign's rows)", rows.saturating_sub(1)),
                    ));
                }
                out.push(i as usize);
            }
            out.sort_unstable();
            out.dedup();
            Some(out)
        }
        (None, Some(f)) => {
            let k = *f.get_ref();
            if k < 1 {
                return Err(ctx.err(f.span(), "record.first", format!("value {k} must be >= 1")));
            }
            Some((0..(k as u64).min(rows as u64) as usize).collect())
        }
        (None, None) => None,
    };
    let mut options = RecordOptions::default();
    if let Some(e) = &r.encoding {
        options.encoding = Encoding::parse(e.get_ref()).ok_or_else(|| {
            ctx.err(e.span(), "record.encoding", format!("'{}': give \"protobuf\" or \"json\"", e.get_ref()))
        })?;
    }
    if let Some(p) = &r.precision {
        options.single = match p.get_ref().as_str() {
            "double" => false,
            "float" => true,
            other => {
                return Err(ctx.err(p.span(), "record.precision", format!("'{other}': give \"double\" or \"float\"")))
            }
        };
    }
    if let Some(c) = &r.compression_level {
        let v = *c.get_ref();
        if !(1..=19).contains(&v) {
            return Err(ctx.err(c.span(), "record.compression_level", format!("value {v} out of range 1..=19")));
        }
        options.compression_level = v as u32;
    }
    if let Some(t) = &r.topics {
        let mut topics = Vec::new();
        for name in t.get_ref() {
            let topic = Topic::parse(name).ok_or_else(|| {
                let all: Vec<&str> = Topic::ALL.iter().map(|(_, n)| *n).collect();
                ctx.err(t.span(), "record.topics", format!("unknown topic '{name}'; known: {}", all.join(", ")))
            })?;
            if !topics.contains(&topic) {
                topics.push(topic);
            }
        }
        options.topics = topics;
    }
    let span = r.topics.as_ref().map(|t| t.span()).or_else(|| r.encoding.as_ref().map(|e| e.span())).unwrap_or(0..0);
    let options = options.validated().map_err(|e| {
        let msg = e.to_string();
        let msg = msg.strip_prefix("record.topics: ").unwrap_or(&msg).to_string();
        ctx.err(span, "record.topics", msg)
    })?;
    Ok(RecordSpec { path, every, vessels, options })
}

/// Parse `[simulation] origin = { lat, lon }` (deg).
pub(super) fn parse_origin(ctx: &Ctx, o: &Spanned<OriginToml>) -> Result<GeoOrigin> {
    let v = o.get_ref();
    GeoOrigin { lat_deg: v.lat, lon_deg: v.lon }.validated().map_err(|e| {
        let msg = e.to_string();
        let (key, msg) = match msg.split_once(": ") {
            Some((k, m)) => (format!("simulation.{k}"), m.to_string()),
            None => ("simulation.origin".to_string(), msg),
        };
        ctx.err(o.span(), key, msg)
    })
}

/// Days from 1970-01-01 to the civil date y-m-d (proleptic Gregorian; H. Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = if y >= 0 { y } else { y - 399 } / 400;
    let yoe = y - era * 400;
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Parse `[simulation] start_time`: a TOML offset date-time (`2025-06-01T12:00:00Z`) or the same
/// as a string; the log time (ns since the Unix epoch) of t = 0. Default
/// [`DEFAULT_START_TIME_NS`] (2025-01-01T00:00:00Z).
pub(super) fn parse_start_time(ctx: &Ctx, v: Option<&Spanned<toml::Value>>) -> Result<u64> {
    let Some(v) = v else { return Ok(DEFAULT_START_TIME_NS) };
    let key = "simulation.start_time";
    let dt = match v.get_ref() {
        toml::Value::Datetime(d) => *d,
        toml::Value::String(s) => s
            .parse::<toml::value::Datetime>()
            .map_err(|_| ctx.err(v.span(), key, format!("'{s}' is not a date-time; give e.g. 2025-06-01T12:00:00Z")))?,
        other => {
            return Err(ctx.err(
                v.span(),
                key,
                format!("expected a date-time such as 2025-06-01T12:00:00Z, found {}", other.type_str()),
            ))
        }
    };
    let (Some(date), Some(time), Some(offset)) = (dt.date, dt.time, dt.offset) else {
        return Err(ctx.err(
            v.span(),
            key,
            format!("'{dt}': give a full date, time and offset, e.g. 2025-06-01T12:00:00Z"),
        ));
    };
    let offset_min = match offset {
        toml::value::Offset::Z => 0,
        toml::value::Offset::Custom { minutes } => i64::from(minutes),
    };
    let secs = days_from_civil(i64::from(date.year), i64::from(date.month), i64::from(date.day)) * 86_400
        + i64::from(time.hour) * 3600
        + i64::from(time.minute) * 60
        + i64::from(time.second)
        - offset_min * 60;
    // Foxglove's timestamps are unsigned 32-bit seconds (to 2106): start before 2100
    const Y2100: i64 = 4_102_444_800;
    if !(0..Y2100).contains(&secs) {
        return Err(ctx.err(v.span(), key, format!("'{dt}' is outside 1970-01-01 .. 2100-01-01 (log time stamps)")));
    }
    Ok(secs as u64 * 1_000_000_000 + u64::from(time.nanosecond))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_days_match_known_dates() {
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2025, 1, 1) * 86_400, 1_735_689_600);
        assert_eq!(days_from_civil(2000, 3, 1), 11_017);
    }
}
