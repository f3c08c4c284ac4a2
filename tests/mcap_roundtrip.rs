//! MCAP logs read back with the mcap crate and the log reader: channels, schemas (protobuf with
//! Foxglove's well-known schemas, or JSON), counts, values, metadata, the map origin and start
//! time; and the file-safety rules (temporary file linked into place on success, nothing left on
//! failure, a readable log of an interrupted run, no silent overwrite, stale temporaries cleaned).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use vesselsim::core::recorder::{read_columns, TEMP_SUFFIX};
use vesselsim::run::{run_scenario, RunOptions};
use vesselsim::Scenario;

const SCENARIO: &str = r#"
[simulation]
dt = 0.1
duration = 30.0
integrator = "rk4"
seed = 11

[[fleet]]
name = "ships"
vessel = "mariner"
count = 4
initial = { psi_deg = 5.0 }
disperse = { x = 100.0 }
controller = { type = "heading_pid", heading_deg = 20.0 }
disturbances = [ { type = "current", speed = 0.3, direction_deg = 180.0 } ]

[[fleet]]
vessel = "mariner"
count = 1
controller = { type = "constant", delta_c_deg = 35.0 }

[record]
every = 50
"#;

fn leftovers(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(TEMP_SUFFIX))
        .collect()
}

#[test]
fn round_trip_with_the_mcap_crate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.mcap");
    let sc = Scenario::from_toml_str(SCENARIO, "roundtrip.toml").unwrap();
    let summary = run_scenario(&sc, RunOptions { out: Some(out.clone()), ..Default::default() }).unwrap();
    assert_eq!(summary.vessels, 5);
    assert_eq!(summary.steps, 300);
    let rows = 300 / 50 + 1;
    // per row and group: one /tf, one states and one locations message; once per group: hulls
    // and tracks
    assert_eq!(summary.messages, (rows * 2 * 3 + 2 * 2) as u64);
    assert!(leftovers(dir.path()).is_empty());

    let bytes = std::fs::read(&out).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut schemas: BTreeMap<String, String> = BTreeMap::new();
    let mut vessels: BTreeMap<String, String> = BTreeMap::new();
    let mut first_time = u64::MAX;
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        *counts.entry(msg.channel.topic.clone()).or_default() += 1;
        assert_eq!(msg.channel.message_encoding, "protobuf");
        let schema = msg.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "protobuf");
        schemas.insert(msg.channel.topic.clone(), schema.name.clone());
        if let Some(v) = msg.channel.metadata.get("vessels") {
            vessels.insert(msg.channel.topic.clone(), v.clone());
        }
        first_time = first_time.min(msg.log_time);
    }
    assert_eq!(counts.len(), 2 * 4 + 1);
    assert_eq!(counts["/tf"], 2 * rows);
    assert_eq!((counts["/ships/states"], counts["/ships/locations"], counts["/mariner/states"]), (rows, rows, rows));
    assert_eq!((counts["/ships/hulls"], counts["/ships/tracks"]), (1, 1));
    assert_eq!(schemas["/ships/locations"], "foxglove.LocationFixes");
    assert_eq!(schemas["/tf"], "foxglove.FrameTransforms");
    assert_eq!(schemas["/ships/hulls"], "foxglove.SceneUpdate");
    assert_eq!(schemas["/ships/states"], "vesselsim.mariner.States");
    assert_eq!((vessels["/ships/states"].as_str(), vessels["/mariner/states"].as_str()), ("0 1 2 3", "0"));
    // log times start at the default start time, 2025-01-01T00:00:00Z
    assert_eq!(first_time, 1_735_689_600_000_000_000);

    // the group's states read as one topic per vessel; the last equals the fleet's state at
    // 30 s at float precision (the default), each value the double rounded to a float
    let cols = read_columns(&out, Some(&["/ships/vessel_2/state".to_string()])).unwrap();
    assert_eq!(cols.len(), 1);
    let s = &cols["/ships/vessel_2/state"];
    let fleets = sc.build().unwrap();
    let mut f = fleets.into_iter().next().unwrap();
    f.step(300);
    let mut x = vec![0.0; 4 * 7];
    f.states_into(&mut x).unwrap();
    assert_eq!(*s["t"].last().unwrap(), 30.0);
    assert_eq!(s["t"].len(), rows);
    for (k, name) in ["u", "v", "r", "x", "y", "psi", "delta"].iter().enumerate() {
        assert_eq!(*s[*name].last().unwrap(), f64::from(x[2 * 7 + k] as f32), "{name}");
    }
    assert_eq!(*s["diverged"].last().unwrap(), 0.0);
    assert_eq!(*s["current.speed"].last().unwrap(), f64::from(0.3f32));
    assert_eq!(*s["heading_pid.psi_d"].last().unwrap(), f64::from(20f64.to_radians() as f32));
    assert!((s["log_time"].last().unwrap() - (1_735_689_600.0 + 30.0)).abs() < 1e-6);
    let every = read_columns(&out, None).unwrap();
    let names: Vec<&String> = every.keys().collect();
    assert_eq!(
        names,
        [
            "/mariner/hulls",
            "/mariner/locations",
            "/mariner/tracks",
            "/mariner/vessel_0/state",
            "/ships/hulls",
            "/ships/locations",
            "/ships/tracks",
            "/ships/vessel_0/state",
            "/ships/vessel_1/state",
            "/ships/vessel_2/state",
            "/ships/vessel_3/state",
            "/tf"
        ]
    );
    assert_eq!(every["/ships/vessel_2/state"], *s);
    assert_eq!(every["/ships/locations"]["n_fixes"], vec![4.0; rows]);

    // the map position is the flat-Earth image of (x, y) about the default origin, on the
    // 2^-24 deg grid of float precision (half a step: 3.3 mm north-south), heading psi
    let fixes = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/ships/locations")
        .last()
        .unwrap();
    use prost::Message as _;
    let fixes = foxglove::messages::LocationFixes::decode(fixes.data.as_ref()).unwrap();
    let loc = &fixes.fixes[2];
    assert_eq!(loc.frame_id, "ships/vessel_2");
    let (lat, lon) = (loc.latitude, loc.longitude);
    assert_eq!(lat * (1u64 << 24) as f64, (lat * (1u64 << 24) as f64).round(), "on the grid");
    // WGS-84 meridian radius at 63.446827 deg: a (1 - e^2) / (1 - e^2 sin^2)^1.5 = 6 386 687.07 m
    let dlat_m = (lat - 63.446827).to_radians() * 6_386_687.07;
    let half_step = 0.5f64.powi(25).to_radians() * 6_386_687.07;
    assert!((dlat_m - x[2 * 7 + 3]).abs() < half_step + 1e-8 * x[2 * 7 + 3].abs(), "{dlat_m} vs {}", x[2 * 7 + 3]);
    assert!(lon > 10.0 && lon < 11.0);
    assert_eq!(loc.heading, Some(f64::from(x[2 * 7 + 5].rem_euclid(std::f64::consts::TAU) as f32)));

    // metadata
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.chunk_indexes.iter().all(|c| c.compression == "zstd"));
    assert!(!summary.metadata_indexes.is_empty());
    let md_index = &summary.metadata_indexes[0];
    assert_eq!(md_index.name, "vesselsim");
    let md = mcap::read::metadata(&bytes, md_index).unwrap();
    assert_eq!(md.metadata["seed"], "11");
    assert_eq!(md.metadata["version"], vesselsim::VERSION);
    assert_eq!(md.metadata["scenario"], SCENARIO);
    assert_eq!(md.metadata["groups"], "ships:marinerx4,mariner:marinerx1");
    assert_eq!(md.metadata["origin"], "63.446827,10.421906");
}

#[test]
fn json_logs_and_chosen_topics() {
    let dir = tempfile::tempdir().unwrap();
    let runs = std::cell::Cell::new(0);
    let run = |record: &str, sim: &str| {
        runs.set(runs.get() + 1);
        let src = SCENARIO.replace("[record]\nevery = 50\n", &format!("[record]\nevery = 50\n{record}"));
        let src = src.replace("seed = 11\n", &format!("seed = 11\n{sim}"));
        let sc = Scenario::from_toml_str(&src, "topics.toml").unwrap();
        let out = dir.path().join(format!("{}.mcap", runs.get()));
        let s = run_scenario(&sc, RunOptions { out: Some(out.clone()), ..Default::default() }).unwrap();
        (out, s.messages)
    };
    // JSON: poses, transforms and states as before, nested recorded values
    let (out, n) = run("encoding = \"json\"\ntopics = [\"pose\", \"state\", \"tf\"]\n", "");
    assert_eq!(n, 7 * (5 * 2 + 2));
    let bytes = std::fs::read(&out).unwrap();
    let mut last: Option<serde_json::Value> = None;
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        assert_eq!(msg.channel.message_encoding, "json");
        if msg.channel.topic == "/ships/vessel_1/state" {
            last = Some(serde_json::from_slice(&msg.data).unwrap());
        }
    }
    let last = last.unwrap();
    assert_eq!(last["current"]["speed"].as_f64(), Some(0.3));
    let cols = read_columns(&out, None).unwrap();
    assert_eq!(*cols["/ships/vessel_1/state"]["current.speed"].last().unwrap(), 0.3);
    assert_eq!(cols["/tf"]["n_transforms"][0], 5.0);
    assert_eq!(cols["/ships/vessel_1/pose"]["pose.position.x"].len(), 7);

    // one PosesInFrame per group, a start time and an origin of our own
    let (out, n) = run(
        "topics = [\"poses\", \"location\"]\nprecision = \"double\"\n",
        "origin = { lat = -33.86, lon = 151.21 }\nstart_time = 2026-06-01T12:00:00+02:00\n",
    );
    assert_eq!(n, 7 * (2 + 5));
    let cols = read_columns(&out, None).unwrap();
    assert_eq!(cols["/ships/poses"]["n_poses"][0], 4.0);
    assert!((cols["/mariner/vessel_0/location"]["latitude"][0] + 33.86).abs() < 1e-9);
    // 2026-06-01T10:00:00Z = 1 780 308 000 s
    assert!((cols["/ships/poses"]["log_time"][0] - 1_780_308_000.0).abs() < 1e-6);

    // 32-bit state values: each the double rounded to the nearest float; t stays exact
    let (exact, _) = run("topics = [\"state\"]\nprecision = \"double\"\n", "");
    let (single, _) = run("topics = [\"state\"]\nprecision = \"float\"\n", "");
    let a = &read_columns(&exact, None).unwrap()["/ships/vessel_1/state"];
    let b = &read_columns(&single, None).unwrap()["/ships/vessel_1/state"];
    assert_eq!(a["t"], b["t"]);
    for name in ["x", "psi", "heading_pid.error"] {
        let rounded: Vec<f64> = a[name].iter().map(|v| f64::from(*v as f32)).collect();
        assert_eq!(b[name], rounded, "{name}");
        assert_ne!(a[name], b[name], "{name}");
    }
    assert!(std::fs::metadata(&single).unwrap().len() < std::fs::metadata(&exact).unwrap().len());

    for (rec, msg) in [
        ("precision = \"half\"\n", "record.precision: 'half': give \"double\" or \"float\""),
        ("compression_level = 30\n", "record.compression_level: value 30 out of range 1..=19"),
        ("encoding = \"xml\"\n", "record.encoding: 'xml': give \"protobuf\" or \"json\""),
        ("topics = [\"hull\"]\n", "record.topics: unknown topic 'hull'; known: tf, pose, poses"),
        ("topics = [\"scene\"]\n", "'scene' draws hulls in the vessels' frames: add 'tf'"),
        ("topics = []\n", "record.topics: give at least one topic"),
        ("encoding = \"json\"\n", "'scene' needs encoding = \"protobuf\""),
    ] {
        let src = SCENARIO.replace("[record]\nevery = 50\n", &format!("[record]\nevery = 50\n{rec}"));
        let e = Scenario::from_toml_str(&src, "t.toml").unwrap_err().to_string();
        assert!(e.contains(msg), "{e}");
    }
    for (sim, msg) in [
        (
            "origin = { lat = 95.0, lon = 0.0 }\n",
            "simulation.origin.lat: value 95 must be a finite number in [-89, 89]",
        ),
        ("start_time = 2025-06-01\n", "simulation.start_time: '2025-06-01': give a full date, time and offset"),
        ("start_time = \"noon\"\n", "simulation.start_time: 'noon' is not a date-time"),
        ("start_time = 5\n", "expected a date-time such as 2025-06-01T12:00:00Z, found integer"),
    ] {
        let src = SCENARIO.replace("seed = 11\n", &format!("seed = 11\n{sim}"));
        let e = Scenario::from_toml_str(&src, "t.toml").unwrap_err().to_string();
        assert!(e.contains(msg), "{e}");
    }
}

#[test]
fn existing_output_is_kept_unless_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.mcap");
    std::fs::write(&out, b"precious").unwrap();
    let sc = Scenario::from_toml_str(SCENARIO, "roundtrip.toml").unwrap();
    let err = run_scenario(&sc, RunOptions { out: Some(out.clone()), ..Default::default() }).unwrap_err();
    assert!(err.to_string().contains("exists"), "{err}");
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    run_scenario(&sc, RunOptions { out: Some(out.clone()), overwrite: true, ..Default::default() }).unwrap();
    assert_eq!(&std::fs::read(&out).unwrap()[..5], b"\x89MCAP");
    assert!(leftovers(dir.path()).is_empty());
}

#[test]
fn an_interrupted_run_keeps_a_readable_log_saying_where_it_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.mcap");
    let sc = Scenario::from_toml_str(SCENARIO, "roundtrip.toml").unwrap();
    let cancel = AtomicBool::new(false);
    let mut seen = 0;
    let mut progress = |p: &vesselsim::run::Progress| {
        assert_eq!((p.total, p.vessels, p.diverged), (300, 5, 0));
        seen = p.steps;
        if p.steps >= 100 {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let err = run_scenario(
        &sc,
        RunOptions {
            out: Some(out.clone()),
            progress: Some(&mut progress),
            cancel: Some(&cancel),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("interrupted"), "{err}");
    assert_eq!(seen, 100);
    assert!(leftovers(dir.path()).is_empty(), "{:?}", leftovers(dir.path()));
    let cols = read_columns(&out, Some(&["/ships/vessel_0/state".to_string()])).unwrap();
    assert_eq!(cols["/ships/vessel_0/state"]["t"], [0.0, 5.0, 10.0]);
    let bytes = std::fs::read(&out).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let stopped = summary.metadata_indexes.iter().find(|m| m.name == "vesselsim.stopped").unwrap();
    let md = mcap::read::metadata(&bytes, stopped).unwrap();
    assert_eq!((md.metadata["t"].as_str(), md.metadata["step"].as_str()), ("10", "100"));
    assert_eq!(md.metadata["reason"], "interrupted");
}

#[test]
fn temporary_files_are_hidden_short_and_cleaned_after_a_kill() {
    let dir = tempfile::tempdir().unwrap();
    // a 255-byte file name (the longest most file systems allow) is written
    let long = format!("{}.mcap", "x".repeat(250));
    let out = dir.path().join(&long);
    let sc = Scenario::from_toml_str(SCENARIO, "roundtrip.toml").unwrap();
    run_scenario(&sc, RunOptions { out: Some(out.clone()), ..Default::default() }).unwrap();
    assert!(out.exists());
    // a killed run's temporary (pid 0 never runs a user process) is removed by the next run of
    // the same target; another target's is left alone
    let stale = dir.path().join(format!(".run.mcap.0{TEMP_SUFFIX}"));
    let other = dir.path().join(format!(".other.mcap.0{TEMP_SUFFIX}"));
    std::fs::write(&stale, b"half").unwrap();
    std::fs::write(&other, b"half").unwrap();
    run_scenario(&sc, RunOptions { out: Some(dir.path().join("run.mcap")), ..Default::default() }).unwrap();
    assert!(!stale.exists() || !std::path::Path::new("/proc/self").exists());
    assert!(other.exists());
}

/// Topic → (message count, last message's columns).
fn topics(path: &std::path::Path) -> BTreeMap<String, (usize, BTreeMap<String, f64>)> {
    read_columns(path, None)
        .unwrap()
        .into_iter()
        .map(|(t, cols)| {
            let n = cols["log_time"].len();
            (t, (n, cols.into_iter().map(|(k, v)| (k, *v.last().unwrap())).collect()))
        })
        .collect()
}

const SUBSET: &str = r#"[simulation]
dt = 0.1
duration = 2.0
seed = 3
[[fleet]]
vessel = "mariner"
count = 6
controller = { type = "heading_pid", heading_deg = 20.0 }
disperse = { psi_deg = 30.0 }
[[fleet]]
name = "tankers"
vessel = "tanker"
count = 3
[record]
every = 10
topics = ["pose", "state"]
precision = "double"
"#;

#[test]
fn a_chosen_subset_of_vessels_is_recorded_under_its_own_indices() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &str, name: &str, only: Option<Vec<usize>>| {
        let sc = Scenario::from_toml_str(&format!("{SUBSET}{extra}"), "subset.toml").unwrap();
        let out = dir.path().join(name);
        run_scenario(&sc, RunOptions { out: Some(out.clone()), only, ..Default::default() }).unwrap();
        topics(&out)
    };
    // campaign rows: mariner 0..6, tankers 6..9
    let t = run("vessels = [4, 1, 7, 4]\n", "pick.mcap", None);
    let names: Vec<&str> = t.keys().map(|s| s.as_str()).collect();
    assert_eq!(
        names,
        [
            "/mariner/vessel_1/pose",
            "/mariner/vessel_1/state",
            "/mariner/vessel_4/pose",
            "/mariner/vessel_4/state",
            "/tankers/vessel_1/pose",
            "/tankers/vessel_1/state",
        ]
    );
    assert_eq!(t["/mariner/vessel_4/state"].0, 3);
    // the recorded vessel 4 is the fleet's vessel 4
    let sc = Scenario::from_toml_str(SUBSET, "subset.toml").unwrap();
    let mut fleets = sc.build().unwrap();
    fleets[0].step(20);
    let mut x = vec![0.0; 6 * 7];
    fleets[0].states_into(&mut x).unwrap();
    assert_eq!(t["/mariner/vessel_4/state"].1["psi"], x[4 * 7 + 5]);

    let t = run("first = 2\n", "first.mcap", None);
    assert_eq!(t.keys().filter(|k| k.ends_with("/pose")).count(), 2);
    assert!(t.contains_key("/mariner/vessel_1/pose") && !t.contains_key("/mariner/vessel_2/pose"));

    // a rerun records the vessels it runs, at every step, under their campaign indices
    let t = run("first = 1\n", "rerun.mcap", Some(vec![5, 8]));
    assert_eq!(t["/mariner/vessel_5/state"].0, 21);
    assert_eq!(t["/tankers/vessel_2/state"].0, 21);
    assert_eq!(t["/mariner/vessel_5/state"].1["psi"], {
        let mut f = Scenario::from_toml_str(SUBSET, "s.toml").unwrap().build().unwrap().remove(0);
        f.step(20);
        let mut x = vec![0.0; 6 * 7];
        f.states_into(&mut x).unwrap();
        x[5 * 7 + 5]
    });
}

#[test]
fn a_large_campaign_must_choose_what_it_records() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.mcap");
    let src = "[simulation]\ndt = 0.1\nduration = 0.2\n[[fleet]]\nvessel = \"mariner\"\ncount = 1001\n";
    let sc = Scenario::from_toml_str(src, "big.toml").unwrap();
    let e = run_scenario(&sc, RunOptions { out: Some(out.clone()), ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("1001 vessels would be recorded") && e.contains("first = N"), "{e}");
    assert!(leftovers(dir.path()).is_empty());
    let sc = Scenario::from_toml_str(&format!("{src}[record]\nfirst = 1001\n"), "big.toml").unwrap();
    let s = run_scenario(&sc, RunOptions { out: Some(out.clone()), ..Default::default() }).unwrap();
    // 3 rows of a states, a locations and a /tf message for the 1001 vessels; hulls and tracks
    // once
    assert_eq!(s.messages, 3 * 3 + 2);

    for (rec, msg) in [
        ("vessels = [0, 1001]", "big.toml:8: record.vessels: vessel 1001 out of range 0..=1000"),
        ("vessels = [-1]", "record.vessels: vessel -1 out of range"),
        ("first = 0", "big.toml:8: record.first: value 0 must be >= 1"),
        ("vessels = [1]\nfirst = 2", "record.first: give `vessels` or `first`, not both"),
    ] {
        let e = Scenario::from_toml_str(&format!("{src}[record]\n{rec}\n"), "big.toml").unwrap_err().to_string();
        assert!(e.contains(msg), "{e}");
    }
}
