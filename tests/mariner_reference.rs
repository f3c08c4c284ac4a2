//! The Mariner against the MSS reference trajectories (Octave, `../shared/reference/mss`).
//!
//! `checkpoints_*` always run, on literal rows copied from the reference files; `every_*` compares
//! every state at every row of every mariner file and reports itself skipped when the reference
//! directory is absent.
#![allow(clippy::excessive_precision)]

mod common;
use common::*;
use vesselsim::core::prelude::*;
use vesselsim::core::test_support::close;

const TOL: f64 = 1e-9;

fn check_rows(man: Manoeuvre, method: Method, dt: f64, rows: &[[f64; 9]], label: &str) {
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let got = run_mariner(man, method, dt, &times);
    for (row, (x, _)) in rows.iter().zip(got) {
        for i in 0..7 {
            assert!(
                close(x[i], row[1 + i], TOL),
                "{label} t = {}: state {i} = {:.15e}, reference {:.15e}",
                row[0],
                x[i],
                row[1 + i]
            );
        }
    }
}

#[test]
fn checkpoints_turn35_rk4_dt01() {
    let deg = std::f64::consts::PI / 180.0;
    check_rows(
        Manoeuvre::Turn(35.0 * deg),
        Method::Rk4,
        0.1,
        &[
            [
                100.0,
                -1.51463242449887,
                -0.842656467073619,
                0.0120559514401167,
                547.457375780471,
                322.553366796995,
                1.37943532862574,
                -0.610865238198015,
                0.0,
            ],
            [
                333.0,
                -1.75193724868815,
                -0.729566401246501,
                0.0108172994671482,
                -328.240601542906,
                907.230198532272,
                3.95067045166951,
                -0.610865238198015,
                0.0,
            ],
            [
                1200.0,
                -1.75277780041647,
                -0.729042682432113,
                0.0108131779322056,
                355.337520969222,
                31.3385838054695,
                13.3258616569181,
                -0.610865238198015,
                0.0,
            ],
        ],
        "turn35 rk4 dt0.1",
    );
}

#[test]
fn checkpoints_turn35_euler_dt01() {
    let deg = std::f64::consts::PI / 180.0;
    check_rows(
        Manoeuvre::Turn(35.0 * deg),
        Method::Euler,
        0.1,
        &[
            [
                100.0,
                -1.51506819000418,
                -0.84251537715639,
                0.0120532334115565,
                548.029513992717,
                321.803471356535,
                1.37862372965183,
                -0.610865238198015,
                0.0,
            ],
            [
                1000.0,
                -1.75277780036332,
                -0.729042682465503,
                0.0108131779324644,
                -529.974281195735,
                453.014956846386,
                11.1623060237292,
                -0.610865238198015,
                0.0,
            ],
        ],
        "turn35 euler dt0.1",
    );
}

#[test]
fn checkpoints_zigzag_10_10_rk4_dt01() {
    let deg = std::f64::consts::PI / 180.0;
    check_rows(
        Manoeuvre::ZigZag(10.0 * deg, 10.0 * deg),
        Method::Rk4,
        0.1,
        &[
            [
                100.0,
                -0.203939544189564,
                0.506974093799627,
                -0.008500579657075,
                751.097166553503,
                107.243230788823,
                0.00802861893131117,
                0.174532925199433,
                0.0,
            ],
            [
                333.0,
                -0.422143205559666,
                0.158935184463369,
                0.00208477482624746,
                2443.63885811557,
                109.857207721603,
                -0.244366234732358,
                -0.174532925194518,
                0.0,
            ],
            [
                1000.0,
                -0.413598246009405,
                0.00346054714718058,
                -0.00313526641474469,
                7242.23862584978,
                235.589123703771,
                0.255362825209757,
                0.174532925199433,
                0.0,
            ],
        ],
        "zz10_10 rk4 dt0.1",
    );
}

#[test]
fn checkpoints_zigzag_20_20_euler_dt005() {
    let deg = std::f64::consts::PI / 180.0;
    check_rows(
        Manoeuvre::ZigZag(20.0 * deg, 20.0 * deg),
        Method::Euler,
        0.05,
        &[
            [
                333.0,
                -0.975464762206222,
                0.741873674677212,
                -0.0114517012533472,
                2234.01749827324,
                228.530576027599,
                -0.116179325999413,
                0.349065850398865,
                0.0,
            ],
            [
                1000.0,
                -0.994689887766769,
                0.742301987180367,
                -0.0113772580097547,
                6537.45172986526,
                304.621457016117,
                -0.132723865361939,
                0.349065850398865,
                0.0,
            ],
        ],
        "zz20_20 euler dt0.05",
    );
}

#[test]
fn every_mariner_reference_file() {
    let Some(dir) = reference_dir() else {
        // written to the process's stderr directly, past the test harness's output capture
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED every_mariner_reference_file: no reference directory (set VESSELSIM_REFERENCE_DIR)"
        );
        return;
    };
    let mut files: Vec<_> = std::fs::read_dir(dir.join("mss"))
        .expect("reference/mss readable")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with("mariner_") && n.ends_with(".csv"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 15, "expected the 15 mariner reference files, found {files:?}");
    for name in files {
        let (man, method, dt) = parse_name(&name).unwrap_or_else(|| panic!("cannot parse {name}"));
        let text = std::fs::read_to_string(dir.join("mss").join(&name)).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), "t,u,v,r,x,y,psi,delta,delta_c,U");
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let got = run_mariner(man, method, dt, &times);
        let mut worst = 0.0f64;
        for (row, (x, ui)) in rows.iter().zip(&got) {
            for i in 0..7 {
                let err = (x[i] - row[1 + i]).abs() / row[1 + i].abs().max(1.0);
                worst = worst.max(err);
                assert!(err <= TOL, "{name} t = {}: state {i} = {:.15e}, reference {:.15e}", row[0], x[i], row[1 + i]);
            }
            assert!(close(*ui, row[8], 1e-12), "{name} t = {}: command {ui} vs {}", row[0], row[8]);
            let model = Mariner::default();
            let (_, big_u) = model.native_derivative(x, *ui);
            assert!(close(big_u, row[9], TOL), "{name} t = {}: U", row[0]);
        }
        eprintln!("{name}: {} rows, worst relative error {worst:.2e}", rows.len());
    }
}
