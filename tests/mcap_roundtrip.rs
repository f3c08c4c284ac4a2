//! MCAP logs read back with the mcap crate: channels, schemas, counts, values, metadata; and the
//! file-safety rules (temporary file renamed on success, nothing left on failure or interrupt,
//! no silent overwrite).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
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
        .filter(|n| n.contains(".tmp"))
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
    // per row: 5 poses + 5 states + one /tf per group
    assert_eq!(summary.messages, (rows * (5 * 2 + 2)) as u64);
    assert!(leftovers(dir.path()).is_empty());

    let bytes = std::fs::read(&out).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last_state: Option<serde_json::Value> = None;
    let mut schemas: BTreeMap<String, String> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        *counts.entry(msg.channel.topic.clone()).or_default() += 1;
        assert_eq!(msg.channel.message_encoding, "json");
        let schema = msg.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        schemas.insert(msg.channel.topic.clone(), schema.name.clone());
        if msg.channel.topic == "/ships/vessel_2/state" {
            last_state = Some(serde_json::from_slice(&msg.data).unwrap());
        }
    }
    assert_eq!(counts.len(), 5 * 2 + 1);
    assert_eq!(counts["/tf"], 2 * rows);
    assert_eq!(counts["/ships/vessel_3/pose"], rows);
    assert_eq!(counts["/mariner/vessel_0/state"], rows);
    assert_eq!(schemas["/ships/vessel_0/pose"], "foxglove.PoseInFrame");
    assert_eq!(schemas["/tf"], "foxglove.FrameTransforms");
    assert_eq!(schemas["/ships/vessel_0/state"], "vesselsim.mariner.State");

    // the last logged state equals the fleet's state at 30 s
    let fleets = sc.build().unwrap();
    let mut f = fleets.into_iter().next().unwrap();
    f.step(300);
    let mut x = vec![0.0; 4 * 7];
    f.states_into(&mut x).unwrap();
    let s = last_state.unwrap();
    assert_eq!(s["t"].as_f64().unwrap(), 30.0);
    for (k, name) in ["u", "v", "r", "x", "y", "psi", "delta"].iter().enumerate() {
        assert_eq!(s[name].as_f64().unwrap(), x[2 * 7 + k], "{name}");
    }
    assert_eq!(s["diverged"], serde_json::Value::Bool(false));
    assert_eq!(s["current.speed"].as_f64().unwrap(), 0.3);
    assert!((s["heading_pid.psi_d"].as_f64().unwrap() - 20f64.to_radians()).abs() < 1e-15);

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
fn an_interrupted_run_leaves_no_file() {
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
    assert!(!out.exists());
    assert!(leftovers(dir.path()).is_empty(), "{:?}", leftovers(dir.path()));
}

/// Topic → (message count, last state message).
fn topics(path: &std::path::Path) -> BTreeMap<String, (usize, serde_json::Value)> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, (usize, serde_json::Value)> = BTreeMap::new();
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        let e = out.entry(msg.channel.topic.clone()).or_insert((0, serde_json::Value::Null));
        e.0 += 1;
        e.1 = serde_json::from_slice(&msg.data).unwrap();
    }
    out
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
            "/tf"
        ]
    );
    assert_eq!(t["/mariner/vessel_4/state"].0, 3);
    // the recorded vessel 4 is the fleet's vessel 4
    let sc = Scenario::from_toml_str(SUBSET, "subset.toml").unwrap();
    let mut fleets = sc.build().unwrap();
    fleets[0].step(20);
    let mut x = vec![0.0; 6 * 7];
    fleets[0].states_into(&mut x).unwrap();
    assert_eq!(t["/mariner/vessel_4/state"].1["psi"].as_f64().unwrap(), x[4 * 7 + 5]);

    let t = run("first = 2\n", "first.mcap", None);
    assert_eq!(t.keys().filter(|k| k.ends_with("/pose")).count(), 2);
    assert!(t.contains_key("/mariner/vessel_1/pose") && !t.contains_key("/mariner/vessel_2/pose"));

    // a rerun records the vessels it runs, at every step, under their campaign indices
    let t = run("first = 1\n", "rerun.mcap", Some(vec![5, 8]));
    assert_eq!(t["/mariner/vessel_5/state"].0, 21);
    assert_eq!(t["/tankers/vessel_2/state"].0, 21);
    assert_eq!(t["/mariner/vessel_5/state"].1["psi"].as_f64().unwrap(), {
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
    assert_eq!(s.messages, 3 * (2 * 1001 + 1));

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
