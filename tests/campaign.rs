//! Monte Carlo campaigns end to end: dispersions reach the vessels they are drawn for, draws are
//! reproducible and independent of the fleet size, the plans fill their strata, the streaming
//! metrics equal the same reductions of the stepped trajectory, criteria and the results table.

use vesselsim::campaign::results::ColumnData;
use vesselsim::run::{run_scenario, RunOptions};
use vesselsim::scenario::Scenario;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn scenario(body: &str) -> Scenario {
    let src = format!("[simulation]\ndt = 0.1\nduration = 0.1\nseed = 11\n{body}");
    Scenario::from_toml_str(&src, "c.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn f64s(t: &vesselsim::campaign::results::ResultsTable, name: &str) -> Vec<f64> {
    match &t.column(name).unwrap_or_else(|| panic!("no column {name}")).data {
        ColumnData::F64(v) => v.clone(),
        other => panic!("{name}: {other:?}"),
    }
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (m, (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)).sqrt())
}

#[test]
fn dispersed_values_reach_each_vessel() {
    let sc = scenario(
        r#"[[fleet]]
vessel = "mariner"
count = 400
inputs = { delta_c_deg = 0.0 }
[fleet.disperse]
"initial.psi_deg" = { uniform = [-10.0, 10.0] }
"params.Nr" = { normal_relative = 0.1 }
"inputs.delta_c_deg" = { choice = [-5.0, 5.0] }
"#,
    );
    let fleets = sc.build().unwrap();
    let f = &fleets[0];
    let s = sc.samples(0);
    let keys: Vec<&str> = sc.fleets[0].dispersions.iter().map(|d| d.key.as_str()).collect();
    let col = |k: &str| &s[keys.iter().position(|x| *x == k).unwrap()];
    let (psi, nr, delta) = (col("initial.psi_deg"), col("params.Nr"), col("inputs.delta_c_deg"));
    let nx = f.nx();
    let mut x = vec![0.0; 400 * nx];
    f.states_into(&mut x).unwrap();
    let ipsi = f.info().states.iter().position(|s| s.name == "psi").unwrap();
    let mut u = vec![0.0; 400 * f.n_inputs()];
    f.inputs_into(&mut u).unwrap();
    let k = f.param_decls().iter().position(|d| d.name == "Nr").unwrap();
    let nr_fleet = f.param_values(k);
    for i in 0..400 {
        assert_eq!(x[i * nx + ipsi], psi[i] * DEG);
        assert_eq!(nr_fleet[i], nr[i]);
        assert_eq!(u[i * f.n_inputs()], delta[i] * DEG);
        assert!((-10.0..=10.0).contains(&psi[i]) && (delta[i] == -5.0 || delta[i] == 5.0));
    }
    // N_r (1 + N(0, 0.1)): mean and std within 4 standard errors
    let nominal = sc.fleets[0].dispersions.iter().find(|d| d.key == "params.Nr").unwrap().base;
    assert!(nominal < 0.0);
    let (m, sd) = mean_std(nr);
    let se = 0.1 * nominal.abs() / 20.0;
    assert!((m - nominal).abs() < 4.0 * se, "mean {m}");
    assert!((sd / (0.1 * nominal.abs()) - 1.0).abs() < 4.0 / (2.0 * 399f64).sqrt(), "std {sd}");
    assert!(f.is_per_vessel());
}

#[test]
fn draws_do_not_depend_on_fleet_size_or_other_keys() {
    let a = scenario(
        "[[fleet]]\nvessel = \"mariner\"\ncount = 10\n[fleet.disperse]\n\"params.Nr\" = { normal_relative = 0.1 }\n",
    );
    let b = scenario("[[fleet]]\nvessel = \"mariner\"\ncount = 30\n[fleet.disperse]\n\"params.Nr\" = { normal_relative = 0.1 }\n\"params.Yv\" = { normal_relative = 0.1 }\n");
    let (sa, sb) = (a.samples(0), b.samples(0));
    let nr_b = &sb[b.fleets[0].dispersions.iter().position(|d| d.key == "params.Nr").unwrap()];
    assert_eq!(sa[0][..], nr_b[..10]);
    let mut c = b.clone();
    c.seed += 1;
    assert_ne!(c.samples(0)[0][0], sb[0][0]);
}

#[test]
fn latin_hypercube_hits_every_stratum_once() {
    let sc = scenario(
        "[campaign]\nsampling = \"lhs\"\n[[fleet]]\nvessel = \"mariner\"\ncount = 64\n[fleet.disperse]\n\"initial.u\" = { uniform = [0.0, 1.0] }\n\"initial.v\" = { uniform = [-2.0, 2.0] }\n",
    );
    for (row, (lo, hi)) in sc.samples(0).iter().zip([(0.0, 1.0), (-2.0, 2.0)]) {
        let mut hit = vec![0; 64];
        for v in row {
            hit[(((v - lo) / (hi - lo)) * 64.0).floor() as usize] += 1;
        }
        assert!(hit.iter().all(|h| *h == 1), "{hit:?}");
    }
    // a random plan almost surely leaves strata empty (P(all hit) = 64!/64^64)
    let r = scenario(
        "[[fleet]]\nvessel = \"mariner\"\ncount = 64\n[fleet.disperse]\n\"initial.u\" = { uniform = [0.0, 1.0] }\n",
    );
    let mut hit = [0; 64];
    for v in &r.samples(0)[0] {
        hit[(v * 64.0).floor() as usize] += 1;
    }
    assert!(hit.contains(&0));
}

#[test]
fn grid_plan_runs_the_full_factorial() {
    let sc = scenario(
        "[campaign]\nsampling = \"grid\"\n[[fleet]]\nvessel = \"mariner\"\ncount = 6\n[fleet.disperse]\n\"params.Nr\" = { grid = [-0.002, -0.0016] }\n\"initial.psi_deg\" = { grid = [0.0, 10.0, 20.0] }\n",
    );
    let s = sc.samples(0);
    let mut cells: Vec<(f64, f64)> = (0..6).map(|i| (s[0][i], s[1][i])).collect();
    cells.sort_by(|a, b| a.partial_cmp(b).unwrap());
    cells.dedup();
    assert_eq!(cells.len(), 6);
    let e = Scenario::from_toml_str(
        "[simulation]\ndt = 0.1\nduration = 0.1\n[campaign]\nsampling = \"grid\"\n[[fleet]]\nvessel = \"mariner\"\ncount = 5\n[fleet.disperse]\n\"params.Nr\" = { grid = [-0.002, -0.0016] }\n",
        "g.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("g.toml:8: fleet[0].count") && e.contains("2 cells"), "{e}");
    // count omitted: the number of cells; more than 1e8 cases is refused
    let g = scenario(
        "[[fleet]]\nvessel = \"mariner\"\n[fleet.disperse]\n\"params.Nr\" = { grid = [-0.002, -0.0016, -0.001] }\n",
    );
    assert_eq!(g.fleets[0].count, 3);
    let grid = (0..10).map(|_| "1.0").collect::<Vec<_>>().join(", ");
    let keys = [
        "params.Nr",
        "params.Yv",
        "params.Nv",
        "params.Yr",
        "params.Xu",
        "params.Xuu",
        "params.Xuuu",
        "params.Nvvv",
        "params.Yvvv",
    ];
    let body: String = keys.iter().map(|k| format!("\"{k}\" = {{ grid = [{grid}] }}\n")).collect();
    let e = Scenario::from_toml_str(
        &format!("[simulation]\ndt = 0.1\nduration = 0.1\n[[fleet]]\nvessel = \"mariner\"\n[fleet.disperse]\n{body}"),
        "big.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("big.toml:7: fleet[0].disperse") && e.contains("1000000000 cases"), "{e}");
}

/// The streaming metrics equal the same reductions of the trajectory stepped and read back.
#[test]
fn metrics_equal_reductions_of_the_trajectory() {
    let body = r#"[[fleet]]
vessel = "mariner"
count = 8
controller = { type = "heading_pid", heading_deg = 20.0 }
[fleet.disperse]
"initial.psi_deg" = { uniform = [-10.0, 10.0] }
[[metrics]]
name = "peak_r"
signal = "r_deg"
reduce = "max_abs"
[[metrics]]
name = "err_final"
signal = "heading_error_deg"
reduce = "final"
[[metrics]]
name = "above"
signal = "heading_error_deg"
reduce = "time_above"
threshold = 5.0
abs = true
[[metrics]]
name = "mean_u"
signal = "u"
reduce = "mean"
after = 2.0
[[criteria]]
name = "turns"
expr = "peak_r > 0.0 and not (err_final > 100)"
"#;
    let src = format!("[simulation]\ndt = 0.1\nduration = 10.0\nseed = 3\n{body}");
    let sc = Scenario::from_toml_str(&src, "m.toml").unwrap();
    let summary = run_scenario(&sc, RunOptions::default()).unwrap();
    let t = summary.table.expect("a table");
    assert_eq!(t.rows(), 8);
    // the same fleet stepped by hand, reading the states after every step
    let mut fleets = sc.build().unwrap();
    let f = fleets[0].as_mut();
    let (nx, n) = (f.nx(), f.len());
    let info = f.info();
    let (ir, iu, ipsi) = ["r", "u", "psi"].map(|s| info.states.iter().position(|x| x.name == s).unwrap()).into();
    let mut x = vec![0.0; n * nx];
    let mut peak = vec![0.0f64; n];
    let mut above = vec![0.0; n];
    let (mut sum_u, mut cnt_u) = (vec![0.0; n], 0usize);
    let mut err = vec![0.0; n];
    for step in 0..=100 {
        if step > 0 {
            f.step(1);
        }
        f.states_into(&mut x).unwrap();
        let t_now = step as f64 * 0.1;
        for i in 0..n {
            let row = &x[i * nx..(i + 1) * nx];
            peak[i] = peak[i].max((row[ir] / DEG).abs());
            let psi_d = f.controller_of(i).unwrap().unwrap().reference().heading.unwrap();
            err[i] = vesselsim::core::angle::ssa(row[ipsi] - psi_d) / DEG;
            if step > 0 && err[i].abs() > 5.0 {
                above[i] += 0.1;
            }
            if t_now >= 2.0 - 1e-9 {
                sum_u[i] += row[iu];
            }
        }
        if t_now >= 2.0 - 1e-9 {
            cnt_u += 1;
        }
    }
    let (tp, te, ta, tm) = (f64s(&t, "peak_r"), f64s(&t, "err_final"), f64s(&t, "above"), f64s(&t, "mean_u"));
    for i in 0..n {
        assert!((tp[i] - peak[i]).abs() <= 1e-12 * peak[i].abs(), "{i}: {} vs {}", tp[i], peak[i]);
        assert!((te[i] - err[i]).abs() <= 1e-9, "{i}: {} vs {}", te[i], err[i]);
        assert!((ta[i] - above[i]).abs() <= 0.1 + 1e-9, "{i}: {} vs {}", ta[i], above[i]);
        assert!((tm[i] - sum_u[i] / cnt_u as f64).abs() <= 1e-9 * tm[i].abs().max(1.0), "{i}");
    }
    let st = summary.statistics.unwrap();
    assert_eq!(st.criteria[0].failures, 0);
    assert_eq!(st.metrics.len(), 4);
}

#[test]
fn results_table_writes_parquet_and_csv_atomically() {
    let dir = std::env::temp_dir().join(format!("vesselsim-campaign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sc = scenario(
        "[[fleet]]\nvessel = \"mariner\"\ncount = 5\n[fleet.disperse]\npsi_deg = 4.0\n[[metrics]]\nname = \"u_end\"\nsignal = \"u\"\nreduce = \"final\"\n",
    );
    for ext in ["parquet", "csv"] {
        let path = dir.join(format!("r.{ext}"));
        let _ = std::fs::remove_file(&path);
        let s = run_scenario(&sc, RunOptions { results: Some(path.clone()), ..Default::default() }).unwrap();
        assert_eq!(s.results.as_deref(), Some(path.to_str().unwrap()));
        assert!(path.exists());
        let again = run_scenario(&sc, RunOptions { results: Some(path.clone()), ..Default::default() });
        assert!(again.unwrap_err().to_string().contains("exists"));
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
    }
    let csv = std::fs::read_to_string(dir.join("r.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(header, "fleet,index,initial.psi_deg,u_end,status,diverged_t,diverged_reason");
    assert_eq!(csv.lines().count(), 6);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_campaign_input_names_file_line_and_key() {
    let head = "[simulation]\ndt = 0.1\nduration = 1.0\n[[fleet]]\nvessel = \"mariner\"\n";
    for (tail, want) in [
        ("[fleet.disperse]\n\"params.Nx\" = { normal_relative = 0.1 }\n", "b.toml:7: fleet[0].disperse.params.Nx: unknown parameter"),
        ("[fleet.disperse]\n\"initial.psi_deg\" = { uniform = [5.0, -5.0] }\n", "b.toml:7: fleet[0].disperse.initial.psi_deg"),
        ("[fleet.disperse]\n\"controller.omega_n\" = { uniform = [0.0, 1.0] }\n", "the fleet has no controller"),
        ("[fleet.disperse]\n\"wind.speed\" = { uniform = [0.0, 1.0] }\n", "unknown target 'wind'"),
        ("[[metrics]]\nname = \"e\"\nsignal = \"heading_error\"\nreduce = \"max\"\n", "b.toml:8: metrics[0].signal"),
        ("[[metrics]]\nname = \"e\"\nsignal = \"u\"\nreduce = \"peak\"\n", "unknown reduction 'peak'"),
        ("[[metrics]]\nname = \"e\"\nsignal = \"u\"\nreduce = \"time_above\"\n", "needs a threshold"),
        ("[[metrics]]\nname = \"e\"\nsignal = \"u\"\nreduce = \"max\"\n[[criteria]]\nname = \"c\"\nexpr = \"f < 1\"\n", "b.toml:12: criteria[0].expr: unknown metric 'f'"),
        ("[[metrics]]\nname = \"e\"\nsignal = \"u\"\nreduce = \"max\"\n[[criteria]]\nname = \"c\"\nexpr = \"e < \"\n", "criteria[0].expr"),
        ("[results]\npath = \"r.xlsx\"\n", "b.toml:7: results.path"),
    ] {
        let e = Scenario::from_toml_str(&format!("{head}{tail}"), "b.toml").unwrap_err().to_string();
        assert!(e.contains(want), "{tail}\n{e}");
    }
}

#[test]
fn dispersed_value_a_model_refuses_names_the_vessel() {
    // N(0.5, 1) for u0 (>0 required) — some vessel draws a negative speed
    let sc = scenario(
        "[[fleet]]\nvessel = \"mariner\"\ncount = 50\n[fleet.disperse]\n\"params.u0\" = { normal = [0.5, 1.0] }\n",
    );
    let e = sc.build().err().expect("an error").to_string();
    assert!(e.starts_with("c.toml:9: fleet[0].disperse.params.u0: vessel ") && e.contains(" drew -"), "{e}");
}

#[test]
fn dispersed_controller_and_disturbance_parameters_act_per_vessel() {
    let sc = scenario(
        r#"[[fleet]]
vessel = "mariner"
count = 20
controller = { type = "constant", delta_c_deg = 0.0 }
[fleet.disperse]
"controller.delta_c_deg" = { uniform = [-10.0, 10.0] }

[[fleet]]
vessel = "mariner"
count = 20
disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]
[fleet.disperse]
"disturbances.0.speed" = { uniform = [0.0, 1.0] }
"#,
    );
    let mut fleets = sc.build().unwrap();
    for f in fleets.iter_mut() {
        f.step(1);
    }
    let s = sc.samples(0);
    let f = &fleets[0];
    let mut u = vec![0.0; 20 * f.n_inputs()];
    f.inputs_into(&mut u).unwrap();
    for i in 0..20 {
        assert!((u[i * f.n_inputs()] - s[0][i] * DEG).abs() < 1e-15, "{i}");
    }
    // a stronger cross current pushes a ship further east in the same time
    let f = &fleets[1];
    let s = sc.samples(1);
    let mut x = vec![0.0; 20 * f.nx()];
    f.states_into(&mut x).unwrap();
    let iy = f.info().states.iter().position(|s| s.name == "y").unwrap();
    let ys: Vec<f64> = (0..20).map(|i| x[i * f.nx() + iy]).collect();
    let mut by_speed: Vec<usize> = (0..20).collect();
    by_speed.sort_by(|a, b| s[0][*a].total_cmp(&s[0][*b]));
    assert!(by_speed.windows(2).all(|w| ys[w[0]] < ys[w[1]]), "{ys:?}");
}

const EVERYTHING: &str = r#"[simulation]
dt = 0.1
duration = 20.0
seed = 9
[campaign]
sampling = "lhs"
[[fleet]]
vessel = "mariner"
count = 13
controller = { type = "heading_pid", heading_deg = 30.0 }
disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]
[fleet.disperse]
"initial.psi_deg" = { uniform = [-5.0, 5.0] }
"params.Nr" = { normal_relative = 0.1 }
"params.Yv" = { normal_relative = 0.1 }
"controller.omega_n" = { uniform = [0.03, 0.08] }
"disturbances.0.speed" = { normal = [0.5, 0.2], clip = [0.0, 1.5] }
[[fleet]]
vessel = "tanker"
count = 4
[fleet.disperse]
psi_deg = 10.0
[[metrics]]
name = "peak_r"
signal = "r_deg"
reduce = "max_abs"
[[metrics]]
name = "u_end"
signal = "u"
reduce = "final"
"#;

/// A whole campaign's table as text (round-trip float formatting: equal text = equal bits).
fn table_text(opts: RunOptions) -> String {
    let sc = Scenario::from_toml_str(EVERYTHING, "e.toml").unwrap();
    run_scenario(&sc, opts).unwrap().table.unwrap().to_csv()
}

#[test]
fn shards_concatenate_to_the_whole_table_bit_for_bit() {
    let whole = table_text(RunOptions::default());
    assert_eq!(whole.lines().count(), 1 + 17);
    let mut joined: Vec<String> = Vec::new();
    for k in 1..=3 {
        let part = table_text(RunOptions { shard: Some((k, 3)), ..Default::default() });
        // every shard has the header of the columns it has; rows in order
        let mut lines = part.lines();
        let header = lines.next().unwrap().to_string();
        joined.extend(lines.map(|l| format!("{header}\u{1}{l}")));
    }
    // compare row by row, each against the whole table's row under the whole header
    let mut whole_lines = whole.lines();
    let whole_header: Vec<&str> = whole_lines.next().unwrap().split(',').collect();
    let whole_rows: Vec<Vec<&str>> = whole_lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(joined.len(), whole_rows.len());
    for (j, line) in joined.iter().enumerate() {
        let (h, row) = line.split_once('\u{1}').unwrap();
        for (name, value) in h.split(',').zip(row.split(',')) {
            let c = whole_header.iter().position(|x| *x == name).unwrap();
            assert_eq!(whole_rows[j][c], value, "row {j} column {name}");
        }
    }
    let sc = Scenario::from_toml_str(EVERYTHING, "e.toml").unwrap();
    for bad in [(3, 2), (0, 2)] {
        let e = run_scenario(&sc, RunOptions { shard: Some(bad), ..Default::default() }).unwrap_err().to_string();
        assert!(e.contains("shard") && e.contains("1 <= K <= N"), "{e}");
    }
}

#[test]
fn only_reruns_rows_bit_identical_to_the_campaign() {
    let whole = table_text(RunOptions::default());
    let rows: Vec<&str> = whole.lines().collect();
    let header: Vec<&str> = rows[0].split(',').collect();
    for pick in [vec![7], vec![0, 12, 15]] {
        let part = table_text(RunOptions { only: Some(pick.clone()), ..Default::default() });
        let mut lines = part.lines();
        let h: Vec<&str> = lines.next().unwrap().split(',').collect();
        for (row, line) in pick.iter().zip(lines) {
            let full: Vec<&str> = rows[1 + row].split(',').collect();
            for (name, value) in h.iter().zip(line.split(',')) {
                let c = header.iter().position(|x| x == name).unwrap();
                assert_eq!(full[c], value, "row {row} column {name}");
            }
        }
    }
    let sc = Scenario::from_toml_str(EVERYTHING, "e.toml").unwrap();
    let e = run_scenario(&sc, RunOptions { only: Some(vec![17]), ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("only") && e.contains("row 17 out of range 0..16"), "{e}");
}

#[test]
fn header_form_of_a_quoted_target_parses() {
    // what a Python dict becomes in TOML: [fleet.disperse."params.Nr"]
    let sc = scenario(
        "[[fleet]]\nvessel = \"mariner\"\ncount = 3\n\n[fleet.disperse.\"params.Nr\"]\nnormal_relative = 0.1\n",
    );
    assert_eq!(sc.fleets[0].dispersions[0].key, "params.Nr");
    let e = Scenario::from_toml_str(
        "[simulation]\ndt = 0.1\nduration = 1.0\n[[fleet]]\nvessel = \"mariner\"\n[fleet.disperse.\"params.Nx\"]\nnormal_relative = 0.1\n",
        "h.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("h.toml:4: fleet[0].disperse.params.Nx: unknown parameter"), "{e}");
}

#[test]
fn sample_columns_come_in_the_order_written() {
    let sc = scenario(
        r#"[[fleet]]
vessel = "mariner"
count = 3
[fleet.disperse]
"params.Yv" = { normal_relative = 0.1 }
"initial.psi_deg" = { uniform = [-5.0, 5.0] }
"params.Nr" = { normal_relative = 0.1 }
[[metrics]]
name = "peak_r"
signal = "r"
reduce = "max_abs"
"#,
    );
    let t = run_scenario(&sc, RunOptions::default()).unwrap().table.unwrap();
    let names: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names[..6], ["fleet", "index", "params.Yv", "initial.psi_deg", "params.Nr", "peak_r"]);
}

#[test]
fn a_trial_campaign_runs_each_ships_own_trial() {
    use vesselsim::params::{ParamMap, ParamValue};
    use vesselsim::trial::{TrialKind, TrialModel, TrialRequest};
    let src = r#"[simulation]
dt = 0.2
duration = 700.0
seed = 4
[[fleet]]
vessel = "tanker"
count = 4
[fleet.disperse]
"params.depth" = { uniform = [25.0, 100.0] }
"params.Yuv" = { uniform_relative = 0.05 }
[campaign]
trial = { kind = "turn", rudder_deg = 10.0 }
[[criteria]]
name = "imo_tactical_diameter"
expr = "tactical_diameter_L < 5.0"
"#;
    let sc = Scenario::from_toml_str(src, "t.toml").unwrap();
    let s = run_scenario(&sc, RunOptions::default()).unwrap();
    let t = s.table.unwrap();
    let (depth, yuv, td, tdl) = (
        f64s(&t, "params.depth"),
        f64s(&t, "params.Yuv"),
        f64s(&t, "tactical_diameter"),
        f64s(&t, "tactical_diameter_L"),
    );
    assert_eq!(s.steps, 3500);
    for i in 0..4 {
        // the same trial of a ship built with row i's drawn values, by hand
        let mut p = ParamMap::new();
        p.insert("depth".into(), ParamValue::Number(depth[i]));
        p.insert("Yuv".into(), ParamValue::Number(yuv[i]));
        let mut req = TrialRequest::new(TrialKind::Turn);
        req.base.config =
            vesselsim::core::fleet::StepConfig { dt: 0.2, method: vesselsim::core::integrator::Method::Rk4 };
        req.rudder_deg = Some(10.0); // the tanker steers at most 10 deg
        req.duration = Some(700.0);
        let out = TrialModel::new("tanker", &p).unwrap().run(&req).unwrap();
        let v = serde_json::to_value(&out.report).unwrap();
        assert_eq!(td[i], v["tactical_diameter"].as_f64().unwrap(), "row {i}");
        assert_eq!(tdl[i], td[i] / 304.8);
    }
    let pass = match &t.column("imo_tactical_diameter").unwrap().data {
        ColumnData::Bool(b) => b.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(pass, tdl.iter().map(|v| *v < 5.0).collect::<Vec<_>>());
    // a row again, alone
    let again = run_scenario(&sc, RunOptions { only: Some(vec![2]), ..Default::default() }).unwrap();
    assert_eq!(f64s(again.table.as_ref().unwrap(), "tactical_diameter"), [td[2]]);

    for (change, msg) in [
        ("kind = \"turn\", rudder_deg = 10.0", "kind = \"spiral\""),
        ("rudder_deg = 10.0", "rudder_deg = 10.0, switch_deg = 5.0"),
        ("vessel = \"tanker\"", "vessel = \"tanker\"\ncontroller = { type = \"constant\" }"),
        ("expr = \"tactical_diameter_L < 5.0\"", "expr = \"diameter < 5.0\""),
    ]
    .iter()
    .map(|(a, b)| (src.replace(a, b), *b))
    {
        let e = Scenario::from_toml_str(&change, "t.toml").unwrap_err().to_string();
        let want = match msg {
            m if m.contains("spiral") => {
                "t.toml:12: campaign.trial.kind: 'spiral': a campaign runs one of turn, zigzag"
            }
            m if m.contains("switch") => "campaign.trial.switch_deg: only a zigzag has a switching heading",
            m if m.contains("constant") => {
                "fleet[0].controller: a trial steers the ship itself: remove the constant controller"
            }
            _ => "criteria[0].expr: unknown metric 'diameter'",
        };
        assert!(e.contains(want), "{e}");
    }
    let with_metric = format!("{src}[[metrics]]\nname = \"peak_r\"\nsignal = \"r\"\nreduce = \"max_abs\"\n");
    let e = Scenario::from_toml_str(&with_metric, "t.toml").unwrap_err().to_string();
    assert!(e.contains("metrics: a trial campaign's metrics are the trial's figures"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let e = run_scenario(&sc, RunOptions { out: Some(dir.path().join("t.mcap")), ..Default::default() })
        .unwrap_err()
        .to_string();
    assert!(e.contains("a trial campaign writes no MCAP log"), "{e}");
}

#[test]
fn a_cancelled_trial_campaign_stops_and_writes_nothing() {
    let src = r#"[simulation]
dt = 0.2
duration = 100.0
[[fleet]]
vessel = "tanker"
count = 3
[campaign]
trial = { kind = "turn" }
"#;
    let sc = Scenario::from_toml_str(src, "t.toml").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.csv");
    let cancel = std::sync::atomic::AtomicBool::new(true);
    let e = run_scenario(&sc, RunOptions { results: Some(out.clone()), cancel: Some(&cancel), ..Default::default() })
        .unwrap_err();
    assert!(matches!(e, vesselsim::error::Error::Core(vesselsim::core::error::CoreError::Interrupted)), "{e}");
    assert!(!out.exists());
    // and its one progress report comes at the end
    let mut reports = Vec::new();
    let mut progress = |p: &vesselsim::run::Progress| reports.push((p.steps, p.total, p.vessels));
    run_scenario(&sc, RunOptions { progress: Some(&mut progress), ..Default::default() }).unwrap();
    assert_eq!(reports, [(500, 500, 3)]);
}
