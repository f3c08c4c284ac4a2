//! Seas in scenarios: one realisation shared by a fleet group (`shared = true`) against each
//! vessel's own, shards of a shared sea, and what a shared sea refuses.

use vesselsim::run::{run_scenario, RunOptions};
use vesselsim::scenario::Scenario;

/// Four Mariners on 5° of rudder in a 3 m sea with box-hull loads; `waves` adds keys to the sea,
/// `seed` is the run's seed, `extra` appends tables.
fn text(waves: &str, seed: u64, extra: &str) -> String {
    format!(
        r#"
[simulation]
duration = 30.0
dt = 0.1
seed = {seed}

[[fleet]]
vessel = "mariner"
count = 4
inputs = {{ delta_c_deg = 5.0 }}
disturbances = [ {{ type = "waves", hs = 3.0, tp = 9.0, components = 40, direction_deg = 30.0, length = 160.0, beam = 23.0, draft = 8.0{waves} }} ]
{extra}
"#
    )
}

fn parse(src: &str) -> Scenario {
    Scenario::from_toml_str(src, "sea.toml").unwrap_or_else(|e| panic!("{e}"))
}

/// Every vessel's state after `steps` steps of the scenario's (single) group.
fn states_after(sc: &Scenario, steps: u64) -> Vec<Vec<f64>> {
    let mut fleets = sc.build().unwrap();
    let f = &mut fleets[0];
    f.step(steps);
    let nx = f.nx();
    let mut x = vec![0.0; f.len() * nx];
    f.states_into(&mut x).unwrap();
    x.chunks(nx).map(|c| c.to_vec()).collect()
}

#[test]
fn a_shared_sea_is_one_realisation_for_the_group() {
    // identical ships from identical starts: in one shared sea they move identically, each in
    // its own sea they part
    let shared = states_after(&parse(&text(", shared = true", 11, "")), 300);
    for x in &shared[1..] {
        assert_eq!(x, &shared[0], "same sea, same ship, same start: bit for bit");
    }
    let own = states_after(&parse(&text("", 11, "")), 300);
    for x in &own[1..] {
        assert_ne!(x, &own[0], "each vessel draws its own sea");
    }
    // the shared sea comes from (seed, group, slot): the same seed gives the same sea, another
    // seed another, and none of the vessels' own seas
    assert_eq!(states_after(&parse(&text(", shared = true", 11, "")), 300), shared);
    assert_ne!(states_after(&parse(&text(", shared = true", 12, "")), 300)[0], shared[0]);
    assert!(own.iter().all(|x| x != &shared[0]));
    // and it moves the ships: a flat sea gives another track
    let flat = states_after(&parse(&text(", shared = true", 11, "").replace("hs = 3.0", "hs = 0.01")), 300);
    let (dy, dpsi) = (shared[0][4] - flat[0][4], shared[0][5] - flat[0][5]);
    assert!(dy.abs() > 0.1 || dpsi.abs() > 1e-3, "wave loads act: dy {dy}, dpsi {dpsi}");
}

#[test]
fn shards_of_a_campaign_in_a_shared_sea_see_the_same_sea() {
    let metrics = r#"
[fleet.disperse]
"initial.psi_deg" = { uniform = [-20.0, 20.0] }
[[metrics]]
name = "peak_r"
signal = "r_deg"
reduce = "max_abs"
[[metrics]]
name = "psi_end"
signal = "psi_deg"
reduce = "final"
"#;
    let sc = parse(&text(", shared = true", 5, metrics));
    let csv = |opts: RunOptions| run_scenario(&sc, opts).unwrap().table.unwrap().to_csv();
    let whole = csv(RunOptions::default());
    let second = csv(RunOptions { shard: Some((2, 2)), ..Default::default() });
    let rows: Vec<&str> = whole.lines().skip(3).collect();
    assert_eq!(second.lines().skip(1).collect::<Vec<_>>(), rows, "vessels 2, 3 alone sail the same sea");
}

#[test]
fn a_shared_sea_refuses_what_it_cannot_be() {
    let dispersed = text(", shared = true", 1, "[fleet.disperse]\n\"disturbances.0.hs\" = { uniform = [1.0, 4.0] }\n");
    let e =
        Scenario::from_toml_str(&dispersed, "sea.toml").and_then(|s| s.build().map(|_| ())).unwrap_err().to_string();
    assert!(e.contains("disturbances.0.hs") && e.contains("shared"), "{e}");
    let current = text("", 1, "")
        .replace(r#"disturbances = [ {"#, r#"disturbances = [ { type = "current", speed = 0.5, shared = true }, {"#);
    let e = Scenario::from_toml_str(&current, "sea.toml").map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("shared") && e.contains("applies to waves"), "{e}");
    let e = Scenario::from_toml_str(&text(", shared = 1", 1, ""), "sea.toml").map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("shared") && e.contains("true or false"), "{e}");
}
