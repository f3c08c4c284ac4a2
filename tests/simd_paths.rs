//! The instruction-set paths of the lane code agree: a 600 s Mariner run (10° of rudder, open
//! loop) in a 100-component sea with box-hull loads and a gusting wind, once per path this CPU
//! has (baseline, AVX2+FMA, AVX-512), ends within 1e-12 relative of the baseline path (measured
//! on AVX2+FMA: 1.0e-13). In closed loop the difference is larger and is the controller's doing:
//! a heading PID's rudder rate limit switches a step earlier or later on a last-bit difference
//! (measured 2e-11 on the sway speed). (One test in its own binary: it switches the process-wide
//! path.)

use vesselsim::core::lanes::{set_simd_level, SimdLevel};
use vesselsim::scenario::Scenario;

const SEAWAY: &str = r#"
[simulation]
duration = 600.0
dt = 0.1
seed = 3

[[fleet]]
vessel = "mariner"
count = 2
inputs = { delta_c_deg = 10.0 }
disturbances = [
  { type = "waves", hs = 4.0, tp = 9.0, components = 100, direction_deg = 60.0, length = 160.0, beam = 23.0, draft = 8.0 },
  { type = "wind", speed = 15.0, direction_deg = 120.0, gust = "harris" },
]
"#;

fn final_states() -> Vec<f64> {
    let sc = Scenario::from_toml_str(SEAWAY, "seaway.toml").unwrap();
    let mut fleets = sc.build().unwrap();
    let f = &mut fleets[0];
    f.step(6000);
    let mut x = vec![0.0; f.len() * f.nx()];
    f.states_into(&mut x).unwrap();
    x
}

#[test]
fn every_instruction_set_path_agrees_within_round_off_over_600_s() {
    let levels: Vec<SimdLevel> = [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512]
        .into_iter()
        .filter(|l| SimdLevel::capped(*l) == *l)
        .collect();
    set_simd_level(SimdLevel::Baseline);
    let base = final_states();
    assert!(base.iter().all(|v| v.is_finite()));
    let scale = base.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for &level in &levels[1..] {
        assert_eq!(set_simd_level(level), level);
        let x = final_states();
        assert_ne!(x, base, "{level:?}: FMA contraction changes the last bits somewhere");
        let worst = x.iter().zip(&base).map(|(a, b)| (a - b).abs() / b.abs().max(1e-3 * scale)).fold(0.0, f64::max);
        eprintln!("{level:?} vs baseline over 600 s: worst relative difference {worst:.2e}");
        assert!(worst <= 1e-12, "{level:?}: {worst:e}");
    }
    eprintln!("paths compared: {levels:?} (this CPU's best: {:?})", SimdLevel::detect());
}
