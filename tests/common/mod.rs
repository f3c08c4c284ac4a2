//! Shared helpers of the integration tests: running the Mariner as the reference data were made,
//! and reading the reference directory.
#![allow(dead_code)]

pub mod reference;

use std::path::PathBuf;
use vesselsim::control::{ConstantCommand, ZigZag};
use vesselsim::core::prelude::*;
use vesselsim::core::vessels::mariner::MarinerState;

/// The reference directory: `VESSELSIM_REFERENCE_DIR`, default `../shared/reference` (from the
/// workspace root). None when absent (a user's fresh clone).
pub fn reference_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("VESSELSIM_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference"));
    dir.is_dir().then_some(dir)
}

/// A reference manoeuvre of the Mariner.
#[derive(Clone, Copy, Debug)]
pub enum Manoeuvre {
    /// Constant rudder (rad, positive to starboard).
    Turn(f64),
    /// Zig-zag δ/ψ_sw (rad).
    ZigZag(f64, f64),
}

/// Parse a file name `mariner_<scenario>_<integrator>_dt<step>.csv`.
pub fn parse_name(name: &str) -> Option<(Manoeuvre, Method, f64)> {
    let stem = name.strip_suffix(".csv")?.strip_prefix("mariner_")?;
    let parts: Vec<&str> = stem.split('_').collect();
    let deg = std::f64::consts::PI / 180.0;
    let (man, rest) = if parts[0].starts_with("turn") {
        (Manoeuvre::Turn(parts[0][4..].parse::<f64>().ok()? * deg), &parts[1..])
    } else if parts[0].starts_with("zz") {
        let d: f64 = parts[0][2..].parse().ok()?;
        let s: f64 = parts[1].parse().ok()?;
        (Manoeuvre::ZigZag(d * deg, s * deg), &parts[2..])
    } else {
        return None;
    };
    let method: Method = rest[0].parse().ok()?;
    let dt: f64 = rest[1].strip_prefix("dt")?.parse().ok()?;
    Some((man, method, dt))
}

/// Run the Mariner from the native x0 = 0 (public u = U0) through `times` (each a multiple of dt)
/// and return, per time, the native state [u₁ v r x y ψ δᵢ] and the command of the step.
pub fn run_mariner(man: Manoeuvre, method: Method, dt: f64, times: &[f64]) -> Vec<([f64; 7], f64)> {
    let model = Mariner::default();
    let mut fleet = Fleet::new(model.clone(), 1, StepConfig { dt, method }, 0).unwrap();
    let controller: Box<dyn Controller> = match man {
        Manoeuvre::Turn(d) => Box::new(ConstantCommand { u: vec![d] }),
        Manoeuvre::ZigZag(d, s) => Box::new(ZigZag::new(d, s)),
    };
    fleet.set_controller(0, Some(controller)).unwrap();
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        let k = (t / dt).round() as u64;
        assert!(k >= fleet.steps_done(), "times must increase");
        fleet.step(k - fleet.steps_done());
        let x: MarinerState = *fleet.state(0).unwrap();
        // the command held over the step starting at t: the zig-zag rule applied to the command
        // of the previous step and ψ(t)
        let probe = match man {
            Manoeuvre::Turn(d) => d,
            Manoeuvre::ZigZag(d, s) => {
                let prev = if k == 0 { d } else { fleet.input(0).unwrap()[0] };
                if prev > 0.0 && x[5] >= s {
                    -d
                } else if prev < 0.0 && x[5] <= -s {
                    d
                } else {
                    prev
                }
            }
        };
        out.push((model.to_native(&x), probe));
    }
    out
}
