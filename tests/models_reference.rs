//! The library models against the MSS reference runs: literal checkpoint rows always, every row
//! of every file when the reference directory is there (else "SKIPPED" on stderr).
#![allow(clippy::excessive_precision)]

mod common;
use common::reference::RefRun;
use std::io::Write;
use vesselsim::core::integrator::Method;
use vesselsim::params::ParamMap;

fn skipped(name: &str) {
    let _ = writeln!(std::io::stderr(), "SKIPPED {name}: no reference directory (set VESSELSIM_REFERENCE_DIR)");
}

fn full(run: &RefRun, files: &[&str], test: &str) {
    for f in files {
        match run_for(run, f).compare_file(f) {
            Some(worst) => eprintln!("{f}: worst relative error {worst:.2e}"),
            None => return skipped(test),
        }
    }
}

/// The same run with the integrator and step of file `f` (`..._<method>_dt<step>.csv`).
fn run_for<'a>(run: &RefRun<'a>, f: &str) -> RefRun<'a> {
    let stem = f.trim_end_matches(".csv");
    let mut parts = stem.rsplitn(3, '_');
    let dt: f64 = parts.next().unwrap().trim_start_matches("dt").parse().unwrap();
    let method: Method = parts.next().unwrap().parse().unwrap();
    RefRun {
        vessel: run.vessel,
        params: run.params.clone(),
        method,
        dt,
        n_states: run.n_states,
        to_public: run.to_public,
        inputs: run.inputs,
        tol: run.tol,
        current: run.current,
    }
}

// ---------------------------------------------------------------------------------------- supply

fn supply_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "supply",
        params: ParamMap::new(),
        method,
        dt: 0.1,
        n_states: 6,
        to_public: |x| x.to_vec(),
        inputs: |u| u[..3].to_vec(),
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn supply_checkpoints() {
    let rk4 = [
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 50000.0, 20000.0, 1000000.0],
        vec![
            100.0,
            24.9644131083732,
            9.90626058552053,
            0.246390548753654,
            0.441136507347653,
            0.0904351490025976,
            0.00277610201733467,
            50000.0,
            20000.0,
            1000000.0,
        ],
        vec![
            300.0,
            111.35429907379,
            84.0782972553611,
            0.801178814170431,
            0.627489130913877,
            0.100566527824142,
            0.00277327346559756,
            50000.0,
            20000.0,
            1000000.0,
        ],
    ];
    supply_run(Method::Rk4).compare_rows(&rk4, "supply rk4");
    let euler = [
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 50000.0, 20000.0, 1000000.0],
        vec![
            300.0,
            111.360689112345,
            84.0661246285562,
            0.801178826630463,
            0.627530525551888,
            0.100567390806157,
            0.00277327318534225,
            50000.0,
            20000.0,
            1000000.0,
        ],
    ];
    supply_run(Method::Euler).compare_rows(&euler, "supply euler");
}

#[test]
fn supply_every_reference_row() {
    full(
        &supply_run(Method::Rk4),
        &["supply_consttau_rk4_dt0.1.csv", "supply_consttau_euler_dt0.1.csv"],
        "supply_every_reference_row",
    );
}

// ------------------------------------------------------------------------------ container_linear

fn lcontainer_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "container_linear",
        params: ParamMap::new(),
        method,
        dt: 0.1,
        n_states: 9,
        to_public: |x| x.to_vec(),
        inputs: |u| vec![u[0]],
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn container_linear_checkpoints() {
    let x0 = vec![0.0, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.174532925199433];
    let rk4 = [
        x0.clone(),
        vec![
            100.0,
            7.0,
            -1.00088770400222,
            0.0124526370183548,
            674.747580271726,
            144.018893340144,
            0.763284167999184,
            -0.00127892279006588,
            -0.106215188886712,
            0.174532925199433,
            0.174532925199433,
        ],
        vec![
            1500.0,
            7.0,
            -1.86397693220313,
            0.0211028996553194,
            425.879878708495,
            954.83005332704,
            28.663989456382,
            -7.3796166671761e-09,
            -0.20369192285343,
            0.174532925199433,
            0.174532925199433,
        ],
    ];
    lcontainer_run(Method::Rk4).compare_rows(&rk4, "Lcontainer rk4");
    let euler = [
        x0,
        vec![
            300.0,
            7.0,
            -1.68978000910484,
            0.0193494798331996,
            241.735981265117,
            904.487125420156,
            4.06982522378799,
            -0.000439982466064202,
            -0.184014310748674,
            0.174532925199433,
            0.174532925199433,
        ],
    ];
    lcontainer_run(Method::Euler).compare_rows(&euler, "Lcontainer euler");
}

#[test]
fn container_linear_every_reference_row() {
    full(
        &lcontainer_run(Method::Rk4),
        &["Lcontainer_turn10_rk4_dt0.1.csv", "Lcontainer_turn10_euler_dt0.1.csv"],
        "container_linear_every_reference_row",
    );
}

// ------------------------------------------------------------------------------------- container

fn container_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "container",
        params: ParamMap::new(),
        method,
        dt: 0.1,
        n_states: 10,
        to_public: |x| x.to_vec(),
        inputs: |u| u[..2].to_vec(),
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn container_checkpoints() {
    let x0 = vec![0.0, 7.3296, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 70.0, 0.174532925199433, 70.0];
    let rk4 = [
        x0.clone(),
        vec![
            200.0,
            6.10170195067484,
            -0.72118154820355,
            0.00848112979147941,
            998.631741718119,
            675.81660369468,
            1.57486718889125,
            0.000125284900448502,
            -0.0746033939612923,
            0.174532925199433,
            70.0,
            0.174532925199433,
            70.0,
        ],
        vec![
            1600.0,
            5.82891878923909,
            -0.69540298419556,
            0.00823375471520662,
            572.207754590614,
            109.129963177297,
            13.0992425784404,
            1.34764529420324e-10,
            -0.0670595502311122,
            0.174532925199433,
            70.0,
            0.174532925199433,
            70.0,
        ],
    ];
    container_run(Method::Rk4).compare_rows(&rk4, "container rk4");
    let euler = [
        x0,
        vec![
            200.0,
            6.10147018367841,
            -0.720871487760563,
            0.00847815881909868,
            999.217473286845,
            675.146082965779,
            1.57448303154381,
            0.000189338449577737,
            -0.0757121997234523,
            0.174532925199433,
            70.0,
            0.174532925199433,
            70.0,
        ],
    ];
    container_run(Method::Euler).compare_rows(&euler, "container euler");
}

#[test]
fn container_every_reference_row() {
    full(
        &container_run(Method::Rk4),
        &["container_turn10_rk4_dt0.1.csv", "container_turn10_euler_dt0.1.csv"],
        "container_every_reference_row",
    );
}

// ---------------------------------------------------------------------------------------- tanker

fn tanker_run(method: Method) -> RefRun<'static> {
    let mut params = ParamMap::new();
    params.insert("depth".into(), vesselsim::params::ParamValue::Number(100.0));
    RefRun {
        vessel: "tanker",
        params,
        method,
        dt: 0.1,
        n_states: 8,
        // the source's rudder is positive to port: vesselsim's delta = -delta_source
        to_public: |x| {
            let mut p = x.to_vec();
            p[6] = -p[6];
            p
        },
        inputs: |u| vec![-u[0], u[1]],
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn tanker_checkpoints() {
    let x0 = vec![0.0, 8.125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 80.0, -0.174532925199433, 80.0, 100.0];
    let rk4 = [
        x0.clone(),
        vec![
            300.0,
            5.94839588261302,
            -1.11626352846252,
            0.00764422342320151,
            1743.92533987554,
            964.998187218041,
            1.68478811875596,
            -0.174532925199433,
            80.0,
            -0.174532925199433,
            80.0,
            100.0,
        ],
        vec![
            2100.0,
            3.83529908085767,
            -0.885649862021379,
            0.00633143321935477,
            1375.83624803496,
            608.341049643996,
            13.4083960931445,
            -0.174532925199433,
            80.0,
            -0.174532925199433,
            80.0,
            100.0,
        ],
    ];
    tanker_run(Method::Rk4).compare_rows(&rk4, "tanker rk4");
    let euler = [
        x0,
        vec![
            2100.0,
            3.8352988075847,
            -0.88564980603779,
            0.00633143295899211,
            1376.5493250907,
            607.850533650486,
            13.4079084205231,
            -0.174532925199433,
            80.0,
            -0.174532925199433,
            80.0,
            100.0,
        ],
    ];
    tanker_run(Method::Euler).compare_rows(&euler, "tanker euler");
}

#[test]
fn tanker_every_reference_row() {
    full(
        &tanker_run(Method::Rk4),
        &["tanker_turn10_rk4_dt0.1.csv", "tanker_turn10_euler_dt0.1.csv"],
        "tanker_every_reference_row",
    );
}

#[test]
fn tanker_reversing_the_shaft_is_reported_with_rudder_and_runs_midships() {
    // crash stop with 5 deg of rudder: n_c = -80 rpm drives n through the band where the
    // source's c is complex and, with the rudder off midships, enters the derivative
    use vesselsim::core::prelude::*;
    use vesselsim::core::vessels::{tanker::TankerInput, Tanker};
    let mut f = Fleet::new(Tanker::default(), 1, StepConfig::default(), 0).unwrap();
    f.set_input(0, TankerInput::from([5f64.to_radians(), -80.0])).unwrap();
    f.step(2000);
    match f.status(0).unwrap() {
        VesselStatus::Diverged { t, reason, .. } => {
            assert!(reason.contains("complex"), "{reason}");
            // n(t) = -80 + 160 exp(-t/50) rpm crosses 0 at t = 50 ln 2 = 34.66 s; the band below 0
            // is entered at the next step
            assert!((*t - 50.0 * 2f64.ln()).abs() < 0.2, "t = {t}");
        }
        s => panic!("expected divergence, got {s:?}"),
    }
    let x = f.state(0).unwrap();
    assert!(x.iter().all(|v| v.is_finite()) && x[7] >= 0.0);
    // rudder midships: c never enters the derivative and the crash stop runs through the band
    let mut g = Fleet::new(Tanker::default(), 1, StepConfig::default(), 0).unwrap();
    g.set_input(0, TankerInput::from([0.0, -80.0])).unwrap();
    g.step(2000);
    assert!(!g.status(0).unwrap().is_diverged(), "{:?}", g.status(0).unwrap());
    let y = g.state(0).unwrap();
    assert!(y[7] < -70.0 && y[0] > 0.0 && y[0] < 8.0, "{y:?}");
}

// ------------------------------------------------------------------------------------------ dsrv

fn dsrv_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "dsrv",
        params: ParamMap::new(),
        method,
        dt: 0.05,
        n_states: 5,
        to_public: |x| x.to_vec(),
        inputs: |u| vec![u[0]],
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn dsrv_checkpoints() {
    let x0 = vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0872664625997165];
    let rk4 = [
        x0.clone(),
        vec![
            60.0,
            0.0550057963878355,
            2.14683784745408e-13,
            246.053718182892,
            16.6561437963403,
            -0.0542780233076446,
            0.0872664625997165,
        ],
        vec![
            120.0,
            0.0550057963880728,
            5.25999355993128e-17,
            492.11150434822,
            33.3300204578529,
            -0.0542780233071277,
            0.0872664625997165,
        ],
    ];
    dsrv_run(Method::Rk4).compare_rows(&rk4, "DSRV rk4");
    let euler = [
        x0,
        vec![
            120.0,
            0.0550057963880728,
            4.34915696934162e-17,
            492.111214442256,
            33.3300087708525,
            -0.0542780233071277,
            0.0872664625997165,
        ],
    ];
    dsrv_run(Method::Euler).compare_rows(&euler, "DSRV euler");
}

#[test]
fn dsrv_every_reference_row() {
    full(
        &dsrv_run(Method::Rk4),
        &["DSRV_sternplane5_rk4_dt0.05.csv", "DSRV_sternplane5_euler_dt0.05.csv"],
        "dsrv_every_reference_row",
    );
}

// ------------------------------------------------------------------------------------- frigate

/// The frigate's 10/10 zig-zag at 8.5 m/s (RK4, dt 0.1): rows [t, psi, r, delta].
fn frigate_zigzag(rows: &[[f64; 4]], label: &str) -> f64 {
    use vesselsim::control::ZigZag;
    use vesselsim::core::prelude::*;
    use vesselsim::core::vessels::NorrbinShip;
    let deg = std::f64::consts::PI / 180.0;
    let mut f =
        Fleet::new(NorrbinShip::frigate(8.5).unwrap(), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap();
    f.set_controller(0, Some(Box::new(ZigZag::new(10.0 * deg, 10.0 * deg)))).unwrap();
    let mut worst = 0.0f64;
    for row in rows {
        let k = (row[0] / 0.1).round() as u64;
        f.step(k - f.steps_done());
        let x = f.state(0).unwrap();
        for i in 0..3 {
            let err = (x[i] - row[1 + i]).abs() / row[1 + i].abs().max(1.0);
            worst = worst.max(err);
            assert!(err <= 1e-9, "{label} t = {}: state {i} = {:e} vs {:e}", row[0], x[i], row[1 + i]);
        }
    }
    worst
}

#[test]
fn frigate_zigzag_checkpoints() {
    frigate_zigzag(
        &[
            [100.0, -0.240051660871176, 0.0126053971831217, 0.174532925199415],
            [333.0, -0.0238342343014757, 0.019242020537728, 0.174532925199433],
            [600.0, 0.157047286696819, -0.0161220710575749, -0.174532925199433],
        ],
        "frigate zz10_10",
    );
}

#[test]
fn frigate_every_reference_row() {
    let Some(dir) = common::reference_dir() else { return skipped("frigate_every_reference_row") };
    let text = std::fs::read_to_string(dir.join("mss/frigate_zz10_10_rk4_dt0.1.csv")).unwrap();
    let rows: Vec<[f64; 4]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    let worst = frigate_zigzag(&rows, "frigate_zz10_10_rk4_dt0.1.csv");
    eprintln!("frigate_zz10_10_rk4_dt0.1.csv: worst relative error {worst:.2e}");
}

// ------------------------------------------------------------------------------------ clarke83

fn clarke83_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "clarke83",
        params: ParamMap::new(),
        method,
        dt: 0.1,
        n_states: 6,
        to_public: |x| x.to_vec(),
        // exact inputs from the reference README (the CSV's %.15g does not round-trip them)
        inputs: |_| vec![960580.23716230399, -2e5, 1e7],
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn clarke83_checkpoints() {
    let x0 = vec![0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let rk4 = [
        x0.clone(),
        vec![
            100.0,
            5.0,
            -0.0508343355107294,
            0.00750129604380459,
            467.003457326942,
            144.665420519356,
            0.685189238373567,
        ],
        vec![
            300.0,
            5.0,
            -0.0509226637330879,
            0.00749427891020378,
            599.580429793844,
            1043.98556013915,
            2.18403385982256,
        ],
    ];
    clarke83_run(Method::Rk4).compare_rows(&rk4, "clarke83 rk4");
    let euler = [
        x0,
        vec![300.0, 5.0, -0.0509226637759173, 0.0074942789094199, 599.971169663089, 1043.76048052823, 2.18403385980403],
    ];
    clarke83_run(Method::Euler).compare_rows(&euler, "clarke83 euler");
}

#[test]
fn clarke83_every_reference_row() {
    full(
        &clarke83_run(Method::Rk4),
        &["clarke83_consttau_rk4_dt0.1.csv", "clarke83_consttau_euler_dt0.1.csv"],
        "clarke83_every_reference_row",
    );
}

// -------------------------------------------------------------------------------- naval_vessel

fn naval_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "naval_vessel",
        params: ParamMap::new(),
        method,
        dt: 0.05,
        n_states: 8,
        to_public: |x| x.to_vec(),
        inputs: |_| vec![125440.0, 0.0, 0.0, 1e6],
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn naval_vessel_checkpoints() {
    let x0 = vec![0.0, 8.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let rk4 = [
        x0.clone(),
        vec![
            100.0,
            7.62689329600081,
            -0.589387776091643,
            1.54707862119575e-07,
            0.0350358506173456,
            -0.0470752572066441,
            3.34956094058591,
            26.8625868885025,
            445.878816651273,
        ],
        vec![
            300.0,
            7.62634967691751,
            -0.589384183667074,
            3.10422451051647e-14,
            0.0350364316746156,
            -0.0470729254750343,
            10.3568401519986,
            -109.387649849793,
            372.697718014067,
        ],
    ];
    naval_run(Method::Rk4).compare_rows(&rk4, "navalvessel rk4");
    let euler = [
        x0,
        vec![
            300.0,
            7.62634967691383,
            -0.589384183667019,
            4.23064133132296e-14,
            0.0350364316746192,
            -0.0470729254749978,
            10.3567039082504,
            -109.00055258822,
            372.821643732299,
        ],
    ];
    naval_run(Method::Euler).compare_rows(&euler, "navalvessel euler");
}

#[test]
fn naval_vessel_every_reference_row() {
    full(
        &naval_run(Method::Rk4),
        &["navalvessel_turnN1e6_rk4_dt0.05.csv", "navalvessel_turnN1e6_euler_dt0.05.csv"],
        "naval_vessel_every_reference_row",
    );
}

// ------------------------------------------------------------------------------------- semisub

fn semisub_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "semisub",
        params: ParamMap::new(),
        method,
        dt: 0.1,
        n_states: 12,
        to_public: |x| x.to_vec(),
        inputs: |u| u[..6].to_vec(),
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn semisub_checkpoints() {
    let tau = [100000.0, 50000.0, 0.0, 0.0, 0.0, 2000000.0];
    let row = |t: f64, x: [f64; 12]| {
        let mut v = vec![t];
        v.extend_from_slice(&x);
        v.extend_from_slice(&tau);
        v
    };
    let rows = [
        row(0.0, [0.0; 12]),
        row(
            100.0,
            [
                0.144513328410183,
                0.0573600372380082,
                1.33050868451361e-05,
                -1.62988063025329e-07,
                -8.25809715577101e-08,
                0.00165993281883793,
                8.23607558240338,
                3.52602814778495,
                -7.72133271301943e-06,
                -5.40542334918108e-05,
                7.21770658586863e-05,
                0.0997862126510848,
            ],
        ),
        row(
            300.0,
            [
                0.217233591112272,
                0.11325757429581,
                2.32244592228151e-05,
                -1.94760040285212e-07,
                -1.40477058143985e-07,
                0.00227864759080917,
                38.9544358559543,
                32.1612252174113,
                -1.30778386712287e-05,
                -6.29728041915807e-05,
                7.4130250944393e-05,
                0.516844487858228,
            ],
        ),
    ];
    semisub_run(Method::Rk4).compare_rows(&rows, "rig rk4");
}

#[test]
fn semisub_every_reference_row() {
    full(&semisub_run(Method::Rk4), &["rig_consttau_rk4_dt0.1.csv"], "semisub_every_reference_row");
}

// --------------------------------------------------------------------------------------- otter

fn otter_run(method: Method) -> RefRun<'static> {
    RefRun {
        vessel: "otter",
        params: ParamMap::new(), // default payload: 25 kg at [0.05, 0, -0.35] m, as the reference
        method,
        dt: 0.05,
        n_states: 12,
        to_public: |x| x.to_vec(),
        inputs: |u| u[..2].to_vec(),
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn otter_checkpoints() {
    let n = [100.0, 50.0];
    let row = |t: f64, x: [f64; 12]| {
        let mut v = vec![t];
        v.extend_from_slice(&x);
        v.extend_from_slice(&n);
        v
    };
    let rows = [
        row(0.0, [0.0; 12]),
        row(
            50.0,
            [
                1.69685493406292,
                -0.173851577254863,
                -0.000741441078455348,
                -0.000151906494809635,
                -0.00266695290556275,
                0.277689879675244,
                5.22940439832329,
                3.18675254226278,
                0.0376055640953395,
                -0.0105386817666042,
                -0.0254484432175795,
                13.7230718708288,
            ],
        ),
        row(
            100.0,
            [
                1.69685493406292,
                -0.173851577254863,
                -0.000741441078455348,
                -0.000151906494809636,
                -0.00266695290556275,
                0.277689879675244,
                4.15545034344491,
                10.6356556997577,
                0.0376055640953395,
                -0.0105386817666042,
                -0.0254484432175795,
                27.6082082572173,
            ],
        ),
    ];
    otter_run(Method::Rk4).compare_rows(&rows, "otter rk4");
}

#[test]
fn otter_every_reference_row() {
    full(&otter_run(Method::Rk4), &["otter_n100_50_rk4_dt0.05.csv"], "otter_every_reference_row");
}

// ------------------------------------------------------------------------------------ remus100

fn remus_run(vessel: &'static str) -> RefRun<'static> {
    RefRun {
        vessel,
        params: ParamMap::new(),
        method: Method::Rk4,
        dt: 0.05,
        n_states: 12,
        to_public: if vessel == "remus100" {
            |x| x.to_vec()
        } else {
            // Euler reference rows -> quaternion state
            |x| {
                let q = vesselsim::core::kinematics::euler2q(x[9], x[10], x[11]);
                let mut v = x[..9].to_vec();
                v.extend_from_slice(q.as_slice());
                v
            }
        },
        inputs: |u| u[..3].to_vec(),
        // the reference README allows 1e-6 for remus100 (table interpolation); it matches to 2e-14
        tol: 1e-9,
        current: None,
    }
}

fn remus_rows() -> Vec<Vec<f64>> {
    let u = [0.0872664625997165, 0.0872664625997165, 1000.0];
    let row = |t: f64, x: [f64; 12]| {
        let mut v = vec![t];
        v.extend_from_slice(&x);
        v.extend_from_slice(&u);
        v
    };
    vec![
        row(0.0, [1.6642, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        row(
            60.0,
            [
                1.65068756823059,
                -0.12402509484191,
                -0.0165471422022092,
                0.00571941233178975,
                0.000528910400792006,
                0.0388383302793165,
                33.4627300654819,
                69.7175188809973,
                12.9300196324683,
                0.013629454303337,
                -0.148196029166609,
                2.37556302041892,
            ],
        ),
        row(
            120.0,
            [
                1.65068825456934,
                -0.123916174877575,
                -0.0165431474985103,
                0.00598890962740167,
                0.000529273204032941,
                0.0387250459651967,
                -39.4627821547101,
                44.3326036146303,
                26.4717946287932,
                0.0136493311647763,
                -0.14819597589866,
                4.72861693742759,
            ],
        ),
    ]
}

#[test]
fn remus100_checkpoints() {
    remus_run("remus100").compare_rows(&remus_rows(), "remus100 rk4");
}

#[test]
fn remus100_every_reference_row() {
    full(&remus_run("remus100"), &["remus100_rudder5_stern5_rk4_dt0.05.csv"], "remus100_every_reference_row");
}

#[test]
fn remus100_quaternion_variant_follows_the_euler_reference() {
    // same physics, different attitude parametrisation: RK4 truncation differs at O(dt^4)
    use vesselsim::core::prelude::*;
    use vesselsim::core::vessels::{remus100::Remus100Input, Remus100Quat};
    let rows = remus_rows();
    let mut f = Fleet::new(Remus100Quat::default(), 1, StepConfig { dt: 0.05, method: Method::Rk4 }, 0).unwrap();
    f.set_input(0, Remus100Input::new(rows[0][13], rows[0][14], rows[0][15])).unwrap();
    let mut worst = 0.0f64;
    for row in &rows[1..] {
        f.step((row[0] / 0.05).round() as u64 - f.steps_done());
        let eta = f.model().eta(f.state(0).unwrap());
        let nu = f.model().nu(f.state(0).unwrap());
        for i in 0..6 {
            // attitude from the quaternion is wrapped to (-pi, pi]; the reference yaw is not
            let de = if i >= 3 { vesselsim::core::angle::ssa(eta[i] - row[7 + i]) } else { eta[i] - row[7 + i] };
            worst = worst.max((nu[i] - row[1 + i]).abs()).max(de.abs());
        }
    }
    eprintln!("remus100_quat vs Euler reference: worst absolute difference {worst:.2e}");
    assert!(worst < 1e-6, "{worst}");
}

// ----------------------------------------------------------------------------------------- osv

fn osv_run(dp: bool) -> RefRun<'static> {
    RefRun {
        vessel: "osv",
        params: ParamMap::new(),
        method: Method::Rk4,
        dt: 0.05,
        n_states: 12,
        to_public: |x| x.to_vec(),
        // exact inputs from the reference README (the CSV's %.15g does not round-trip the angles)
        inputs: if dp {
            |_| {
                let d = std::f64::consts::PI / 180.0;
                vec![80.0, -80.0, 35.0, 35.0, -150.0 * d, -140.0 * d]
            }
        } else {
            |_| vec![0.0, 0.0, 150.0, 200.0, 0.0, 0.0]
        },
        tol: 1e-9,
        current: if dp { Some([0.5, 30.0]) } else { None },
    }
}

#[test]
fn osv_checkpoints() {
    let d = std::f64::consts::PI / 180.0;
    let mut x0 = vec![0.0; 13];
    x0[10] = 5.0 * d;
    x0[11] = 2.0 * d;
    let dp = [
        x0,
        vec![
            100.0,
            -0.0680547150505182,
            0.0133182653393049,
            -5.22257431223784e-07,
            3.06684801581086e-06,
            -6.66510902863529e-09,
            0.000355024103977257,
            -4.9074890247025,
            2.62266697478161,
            -6.96622663691649e-07,
            1.13560330628547e-05,
            -2.30998337220541e-07,
            0.0297783189209111,
        ],
        vec![
            200.0,
            -0.0755567099465031,
            -0.00448367029251992,
            4.93304946999994e-08,
            -1.16860408308174e-08,
            5.0332642502778e-09,
            0.000350449334417806,
            -12.2577333196008,
            2.68020734091847,
            -2.23339796361208e-08,
            1.13948463020998e-05,
            6.01570368736952e-09,
            0.0650546931460588,
        ],
    ];
    osv_run(true).compare_rows(&dp, "osv dp");
    let transit = [
        vec![0.0; 13],
        vec![
            150.0,
            7.67943759054124,
            -0.413813781443946,
            -0.000216561214769796,
            -7.1234598354302e-06,
            -9.87781141302607e-07,
            0.00179453915193256,
            940.172682992836,
            36.2705569901096,
            9.15794626404932e-05,
            -0.00052268044706162,
            -3.03758129080745e-07,
            0.147553968614752,
        ],
        vec![
            300.0,
            7.66302304246884,
            -0.632871103920213,
            -0.000746527734825523,
            -1.22663281173385e-06,
            -2.84411712921363e-06,
            0.00250345051888231,
            2057.32987131096,
            305.092120408216,
            0.000306700994095247,
            -0.00113295156567229,
            -3.91784851545965e-06,
            0.487147407210601,
        ],
    ];
    osv_run(false).compare_rows(&transit, "osv transit");
}

#[test]
fn osv_every_reference_row() {
    for (dp, f) in [(true, "osv_dp_rk4_dt0.05.csv"), (false, "osv_transit_rk4_dt0.05.csv")] {
        match osv_run(dp).compare_file(f) {
            Some(worst) => eprintln!("{f}: worst relative error {worst:.2e}"),
            None => return skipped("osv_every_reference_row"),
        }
    }
}

// ------------------------------------------------------------------------------------- nps_auv

fn nps_run() -> RefRun<'static> {
    RefRun {
        vessel: "nps_auv",
        params: ParamMap::new(),
        method: Method::Rk4,
        dt: 0.05,
        n_states: 17,
        // the source's rudder is positive to port: vesselsim's delta_r = -delta_r,source
        to_public: |x| {
            let mut p = x.to_vec();
            p[12] = -p[12];
            p
        },
        inputs: |u| vec![-u[0], u[1], u[2], u[3], u[4]],
        tol: 1e-9,
        current: None,
    }
}

#[test]
fn nps_auv_checkpoints() {
    let u = [0.0872664625997165, 0.0872664625997165, 0.0, 0.0, 1000.0];
    let row = |t: f64, x: [f64; 17]| {
        let mut v = vec![t];
        v.extend_from_slice(&x);
        v.extend_from_slice(&u);
        v
    };
    let mut x0 = [0.0; 17];
    x0[0] = 0.4 * std::f64::consts::PI;
    x0[16] = 1000.0;
    let rows = [
        row(0.0, x0),
        row(
            60.0,
            [
                1.20341222772204,
                0.069918038976812,
                -0.0237168460912191,
                -0.00386062513306589,
                -0.000934282334752719,
                -0.020622185561627,
                60.2226371875017,
                -32.9052439421737,
                8.94225373373067,
                0.0214037257690026,
                -0.186921163402466,
                -1.18854509188037,
                0.0872664625997165,
                0.0872664625997165,
                0.0,
                0.0,
                1000.0,
            ],
        ),
        row(
            120.0,
            [
                1.19464912069148,
                0.0691558772543293,
                -0.0257809024006422,
                -0.0040350256854762,
                -0.000458771444465412,
                -0.0203901461211168,
                48.0388948031653,
                -98.1576946669804,
                21.3449052703858,
                0.0220575914507706,
                -0.195310661782603,
                -2.44029123941955,
                0.0872664625997165,
                0.0872664625997165,
                0.0,
                0.0,
                1000.0,
            ],
        ),
    ];
    nps_run().compare_rows(&rows, "npsauv rk4");
}

#[test]
fn nps_auv_every_reference_row() {
    full(&nps_run(), &["npsauv_rudder5_stern5_rk4_dt0.05.csv"], "nps_auv_every_reference_row");
}
