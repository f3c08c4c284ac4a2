//! The autopilot robustness campaign in vessel-steps per second: 1,000 Mariners under a heading
//! PID with a current, stepped 100 steps of RK4 at dt = 0.1 s (after the fleet is built), with
//! and without the campaign machinery — 4 dispersed model parameters (the fleet per vessel), a
//! dispersed initial heading, controller gain and current speed, and 4 streaming metrics.
//!
//! `cargo bench --bench monte_carlo`; the ratio of `dispersed_4_metrics` to `plain` is the cost
//! of dispersions + metrics (`dispersed` and `4_metrics` show each part alone).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use vesselsim::campaign::resolve_metric;
use vesselsim::scenario::Scenario;

const N: usize = 1000;
const STEPS: u64 = 100;

const PLAIN: &str = r#"[simulation]
dt = 0.1
duration = 10.0
seed = 1
[[fleet]]
vessel = "mariner"
count = 1000
controller = { type = "heading_pid", heading_deg = 30.0 }
disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]
"#;

const DISPERSE: &str = r#"
[fleet.disperse]
"initial.psi_deg" = { uniform = [-5.0, 5.0] }
"params.Nr" = { normal_relative = 0.1 }
"params.Nv" = { normal_relative = 0.1 }
"params.Yv" = { normal_relative = 0.1 }
"params.Yr" = { normal_relative = 0.1 }
"controller.omega_n" = { uniform = [0.03, 0.08] }
"disturbances.0.speed" = { uniform = [0.0, 1.0] }
"#;

const METRICS: &str = r#"
[[metrics]]
name = "overshoot_deg"
signal = "heading_error_deg"
reduce = "max"
[[metrics]]
name = "settling_s"
signal = "heading_error_deg"
reduce = "last_time_above"
threshold = 2.0
abs = true
[[metrics]]
name = "rms_rudder_deg"
signal = "rudder_deg"
reduce = "rms"
[[metrics]]
name = "max_rudder_rate"
signal = "rudder_rate_deg"
reduce = "max_abs"
"#;

fn fleet(src: &str) -> Box<dyn vesselsim::core::fleet::AnyFleet> {
    let sc = Scenario::from_toml_str(src, "bench").expect("valid");
    let mut f = sc.build().expect("builds").remove(0);
    if !sc.campaign.metrics.is_empty() {
        let info = f.info();
        let reference = vesselsim::core::metric::reference_of(f.controller_of(0).expect("vessel 0"));
        let m = sc.campaign.metrics.iter().map(|m| resolve_metric(m, &info, &reference).expect("metric")).collect();
        f.set_metrics(m);
    }
    f
}

fn campaign(c: &mut Criterion) {
    let mut g = c.benchmark_group("monte_carlo_robustness");
    g.throughput(Throughput::Elements(N as u64 * STEPS));
    g.sample_size(20);
    let plain = PLAIN.to_string();
    let dispersed = format!("{PLAIN}{DISPERSE}");
    let metrics = format!("{PLAIN}{METRICS}");
    let full = format!("{PLAIN}{DISPERSE}{METRICS}");
    for (name, src) in
        [("plain", &plain), ("dispersed", &dispersed), ("4_metrics", &metrics), ("dispersed_4_metrics", &full)]
    {
        let mut f = fleet(src);
        g.bench_function(name, |b| b.iter(|| f.step(STEPS)));
    }
    g.finish();
}

criterion_group!(benches, campaign);
criterion_main!(benches);
