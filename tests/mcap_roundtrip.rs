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
    let mut progress = |done: u64, _total: u64| {
        seen = done;
        if done >= 100 {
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
