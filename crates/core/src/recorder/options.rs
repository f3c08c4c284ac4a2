//! What a log holds and how it is encoded: the `[record]` choices a recorder is created with.

use crate::error::{CoreError, CoreResult};

/// Message encoding of a log.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Protobuf messages with Foxglove's well-known schemas (binary `FileDescriptorSet`s).
    #[default]
    Protobuf,
    /// JSON messages with JSON-Schema schemas (poses, transforms and states only).
    Json,
}

impl Encoding {
    /// Parse `"protobuf"` or `"json"`.
    pub fn parse(s: &str) -> Option<Encoding> {
        match s {
            "protobuf" => Some(Encoding::Protobuf),
            "json" => Some(Encoding::Json),
            _ => None,
        }
    }
}

/// One kind of topic a log may hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topic {
    /// `/tf` (`foxglove.FrameTransforms`): `world` → `ned` → `<group>/vessel_<i>`, per snapshot.
    Tf,
    /// `/<group>/vessel_<i>/pose` (`foxglove.PoseInFrame` in `ned`), per vessel and snapshot.
    Pose,
    /// `/<group>/poses` (`foxglove.PosesInFrame` in `ned`): the group's poses in one message.
    Poses,
    /// `/<group>/vessel_<i>/state`: every state, input and recorded value (`vesselsim.<model>.State`).
    State,
    /// `/<group>/hulls` (`foxglove.SceneUpdate`): a hull box per vessel, locked to its frame.
    Scene,
    /// `/<group>/vessel_<i>/location` (`foxglove.LocationFix`) from the log's geographic origin.
    Location,
    /// `/<group>/tracks` (`foxglove.SceneUpdate`): each vessel's track as a line, at the end.
    Track,
    /// `/<group>/locations` (`foxglove.LocationFixes`): the group's map positions in one
    /// message per snapshot (one topic for the fleet instead of one per vessel).
    Locations,
    /// `/<group>/states` (`vesselsim.<model>.States`): every recorded vessel's `State` in one
    /// message per snapshot (`vessels[k]`, k in the order of the channel's `vessels` metadata).
    States,
}

impl Topic {
    /// Every kind, with its name in `[record] topics`.
    pub const ALL: [(Topic, &'static str); 9] = [
        (Topic::Tf, "tf"),
        (Topic::Pose, "pose"),
        (Topic::Poses, "poses"),
        (Topic::State, "state"),
        (Topic::Scene, "scene"),
        (Topic::Location, "location"),
        (Topic::Track, "track"),
        (Topic::Locations, "locations"),
        (Topic::States, "states"),
    ];

    /// The kind named `s`.
    pub fn parse(s: &str) -> Option<Topic> {
        Topic::ALL.iter().find(|(_, n)| *n == s).map(|(t, _)| *t)
    }

    /// Its name in `[record] topics`.
    pub fn name(self) -> &'static str {
        Topic::ALL.iter().find(|(t, _)| *t == self).map(|(_, n)| *n).unwrap_or("?")
    }
}

/// The topics written by default: transforms, hulls, the group's map positions and states (one
/// message per group and snapshot) and tracks.
pub const DEFAULT_TOPICS: [Topic; 5] = [Topic::Tf, Topic::Scene, Topic::Locations, Topic::States, Topic::Track];

/// The default geographic origin of the NED frame: (63.446827° N, 10.421906° E), in the
/// Trondheimsfjord (the latitude of Trondheim the REMUS 100 spec takes for g(μ)).
pub const DEFAULT_ORIGIN: GeoOrigin = GeoOrigin { lat_deg: 63.446827, lon_deg: 10.421906 };

/// The default time of a log's t = 0: 2025-01-01T00:00:00Z (Unix time 1 735 689 600 s).
pub const DEFAULT_START_TIME_NS: u64 = 1_735_689_600_000_000_000;

/// Latitude and longitude (deg, WGS-84) of the NED frame's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeoOrigin {
    /// Latitude (deg), in [-89, 89].
    pub lat_deg: f64,
    /// Longitude (deg), in [-180, 180].
    pub lon_deg: f64,
}

/// WGS-84 semi-major axis a (m) and first eccentricity squared e².
const WGS84_A: f64 = 6_378_137.0;
const WGS84_E2: f64 = 6.694_379_990_14e-3;

impl GeoOrigin {
    /// Check the ranges (the poles are excluded: the flat-Earth map below is singular there).
    pub fn validated(self) -> CoreResult<Self> {
        let bad = |what: &str, v: f64, range: &str| {
            Err(CoreError::Parameter {
                key: format!("origin.{what}"),
                message: format!("value {v} must be a finite number in {range}"),
            })
        };
        if !(self.lat_deg.is_finite() && (-89.0..=89.0).contains(&self.lat_deg)) {
            return bad("lat", self.lat_deg, "[-89, 89] deg");
        }
        if !(self.lon_deg.is_finite() && (-180.0..=180.0).contains(&self.lon_deg)) {
            return bad("lon", self.lon_deg, "[-180, 180] deg");
        }
        Ok(self)
    }

    /// Latitude and longitude (deg) of the NED position (x north, y east) (m): the flat-Earth
    /// map about the origin (Fossen 2021 §2.5.2), with the WGS-84 meridian radius
    /// R_M = a(1 − e²)/(1 − e² sin²μ₀)^{3/2} and prime-vertical radius R_N = a/√(1 − e² sin²μ₀):
    /// μ = μ₀ + x/R_M, l = l₀ + y/(R_N cos μ₀). Longitude is wrapped to (−180, 180].
    pub fn lat_lon(&self, x: f64, y: f64) -> (f64, f64) {
        let mu0 = self.lat_deg.to_radians();
        let s2 = mu0.sin().powi(2);
        let r_n = WGS84_A / (1.0 - WGS84_E2 * s2).sqrt();
        let r_m = r_n * (1.0 - WGS84_E2) / (1.0 - WGS84_E2 * s2);
        let lat = self.lat_deg + (x / r_m).to_degrees();
        let mut lon = self.lon_deg + (y / (r_n * mu0.cos())).to_degrees();
        if lon > 180.0 {
            lon -= 360.0;
        } else if lon <= -180.0 {
            lon += 360.0;
        }
        (lat, lon)
    }
}

/// What a log holds and how it is encoded.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordOptions {
    /// Message encoding.
    pub encoding: Encoding,
    /// Topic kinds written (see [`DEFAULT_TOPICS`]).
    pub topics: Vec<Topic>,
    /// Geographic origin of the NED frame (for `location`).
    pub origin: GeoOrigin,
    /// Log time of t = 0 (ns since the Unix epoch).
    pub start_time_ns: u64,
    /// `precision = "float"` (the default): state values as 32-bit floats (7 significant digits),
    /// poses (tf, pose, poses, tracks), altitude and heading rounded to 32-bit floats, latitude
    /// and longitude to a 2⁻²⁴ deg grid (6.6 mm north–south): the log is about half the size of
    /// `precision = "double"`, which writes the exact values.
    pub single: bool,
    /// zstd level of the chunks (1..=19; default 3).
    pub compression_level: u32,
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions {
            encoding: Encoding::Protobuf,
            topics: DEFAULT_TOPICS.to_vec(),
            origin: DEFAULT_ORIGIN,
            start_time_ns: DEFAULT_START_TIME_NS,
            single: true,
            compression_level: 3,
        }
    }
}

impl RecordOptions {
    /// Whether topic kind `t` is written.
    pub fn has(&self, t: Topic) -> bool {
        self.topics.contains(&t)
    }

    /// Check that the choices fit together: at least one topic; the JSON encoding has poses,
    /// transforms and states only; hulls (`scene`) need the vessels' frames (`tf`).
    pub fn validated(self) -> CoreResult<Self> {
        if self.topics.is_empty() {
            return Err(CoreError::Parameter {
                key: "record.topics".into(),
                message: "give at least one topic".into(),
            });
        }
        if self.encoding == Encoding::Json {
            if let Some(t) = self.topics.iter().find(|t| !matches!(t, Topic::Tf | Topic::Pose | Topic::State)) {
                return Err(CoreError::Parameter {
                    key: "record.topics".into(),
                    message: format!(
                        "'{}' needs encoding = \"protobuf\" (JSON logs hold tf, pose and state)",
                        t.name()
                    ),
                });
            }
        }
        if self.has(Topic::Scene) && !self.has(Topic::Tf) {
            return Err(CoreError::Parameter {
                key: "record.topics".into(),
                message: "'scene' draws hulls in the vessels' frames: add 'tf'".into(),
            });
        }
        self.origin.validated()?;
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_minute_of_latitude_is_one_nautical_mile_near_45_deg() {
        // At 45 deg the meridian radius gives 1' of latitude = 1852.2 m (the nautical mile was
        // defined from it); 1' of longitude is shorter by cos(45 deg) (times R_N/R_M).
        let o = GeoOrigin { lat_deg: 45.0, lon_deg: 0.0 };
        let (lat, _) = o.lat_lon(1852.0, 0.0);
        assert!(((lat - 45.0) * 60.0 - 1.0).abs() < 2e-4, "{}", (lat - 45.0) * 60.0);
        let (_, lon) = o.lat_lon(0.0, 1000.0);
        let r_n = WGS84_A / (1.0 - WGS84_E2 * 0.5).sqrt();
        assert!((lon.to_radians() * r_n * 45f64.to_radians().cos() - 1000.0).abs() < 1e-9);
    }

    #[test]
    fn longitude_wraps_at_the_date_line() {
        let o = GeoOrigin { lat_deg: 0.0, lon_deg: 179.99 };
        let (_, lon) = o.lat_lon(0.0, 5000.0);
        assert!(lon < -179.9 && lon > -180.0, "{lon}");
    }

    #[test]
    fn json_holds_only_its_topics() {
        let o = RecordOptions { encoding: Encoding::Json, topics: vec![Topic::Scene], ..Default::default() };
        let e = o.validated().unwrap_err().to_string();
        assert!(e.contains("'scene' needs encoding"), "{e}");
        assert!(GeoOrigin { lat_deg: 91.0, lon_deg: 0.0 }.validated().is_err());
    }
}
