//! Manoeuvring trials against control.md §12: the Mariner's turning circles and zig-zags (RK4 and
//! forward Euler at 0.1 s), the IMO MSC.137(76) verdict and Nomoto K, T from a zig-zag.
//!
//! The spec quotes each figure to a fixed number of digits; `quoted` accepts half a unit of the
//! last quoted digit (the rounding of the quotation), nothing more.

use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::trial::{self, Manoeuvre, TrialModel, TrialSpec};

const DEG: f64 = std::f64::consts::PI / 180.0;

use vesselsim::core::test_support::quoted;

fn spec(m: Manoeuvre, duration: f64, method: Method) -> TrialSpec {
    TrialSpec { config: StepConfig { dt: 0.1, method }, ..TrialSpec::new(m, duration) }
}

fn ship(vessel: &str) -> TrialModel {
    TrialModel::new(vessel, &ParamMap::new()).unwrap()
}

fn mariner() -> TrialModel {
    ship("mariner")
}

/// The tanker as the spec's trials run it: in 200 m of water.
fn tanker_200m() -> TrialModel {
    TrialModel::new("tanker", &[("depth".to_string(), ParamValue::Number(200.0))].into()).unwrap()
}

/// A one-vessel fleet of `vessel` for the linearisation.
fn fleet_of(vessel: &str, params: &ParamMap) -> Box<dyn AnyFleet> {
    TrialModel::new(vessel, params).unwrap().fleet(StepConfig::default()).unwrap()
}

/// (advance, transfer, tactical, t90, t180, steady D, U ratio, r_ss, drift angle) of a turn.
fn figures(c: &vesselsim::control::manoeuvres::TurningCircle) -> [f64; 9] {
    [
        c.advance.unwrap(),
        c.transfer.unwrap(),
        c.tactical_diameter.unwrap(),
        c.t90.unwrap(),
        c.t180.unwrap(),
        c.steady_diameter.unwrap(),
        c.speed_ratio.unwrap(),
        c.r_ss_deg_s.unwrap(),
        c.drift_angle_deg.unwrap(),
    ]
}

#[test]
fn mariner_turning_circles_match_the_spec_table() {
    // §12.1, ±35 deg command, 1200 s: (advance, transfer, tactical, t90, t180, steady D, U ratio, r_ss, beta)
    let rows = [
        (
            Method::Rk4,
            35.0,
            ["570.179", "420.231", "1029.22", "116.154", "258.26", "1111.44", "0.778634", "0.619549", "-6.968"],
        ),
        (
            Method::Rk4,
            -35.0,
            ["596.743", "439.597", "1070.34", "121.588", "268.352", "1151.33", "0.782582", "-0.601116", "6.863"],
        ),
        (
            Method::Euler,
            35.0,
            ["570.947", "419.883", "1029.17", "116.225", "258.344", "1111.44", "0.778634", "0.619549", "-6.968"],
        ),
        (
            Method::Euler,
            -35.0,
            ["597.546", "439.249", "1070.29", "121.665", "268.441", "1151.33", "0.782582", "-0.601116", "6.863"],
        ),
    ];
    for (method, rudder, e) in rows {
        let (_, c) =
            trial::turning_circle(&mariner().maker(), &spec(Manoeuvre::Turn { rudder: rudder * DEG }, 1200.0, method))
                .unwrap();
        let got = figures(&c);
        for (g, q) in got.iter().zip(e) {
            quoted(*g, q);
        }
        assert_eq!(c.direction, rudder.signum());
    }
}

#[test]
fn mariner_zigzags_match_the_spec_table() {
    // §12.2: executes 2-6, overshoots, initial turning time, distance to psi_sw, time to check yaw, period
    let rows = [
        (
            Method::Rk4,
            10.0,
            ["30.1", "120.4", "202.6", "306.4", "390.6"],
            ["4.97859", "4.47494", "30.0224", "231.000"],
            ["19.8", "18.3"],
            "172.5",
        ),
        (
            Method::Euler,
            10.0,
            ["30.1", "120.5", "202.8", "306.7", "391.1"],
            ["4.99135", "4.51767", "30.0723", "231.385"],
            ["19.8", "18.3"],
            "172.7",
        ),
        (
            Method::Rk4,
            20.0,
            ["34.2", "135.8", "237.9", "353.7", "458.8"],
            ["7.78465", "6.35649", "34.1993", "260.623"],
            ["18.1", "18.4"],
            "203.7",
        ),
        (
            Method::Euler,
            20.0,
            ["34.3", "136.1", "238.3", "354.2", "459.4"],
            ["7.88367", "6.37015", "34.2524", "261.032"],
            ["18.1", "18.4"],
            "204.0",
        ),
    ];
    for (method, a, executes, m, check, period) in rows {
        let (_, z) = trial::zigzag(
            &mariner().maker(),
            &spec(Manoeuvre::ZigZag { rudder: a * DEG, switch: a * DEG }, 1000.0, method),
        )
        .unwrap();
        assert_eq!(z.executes[0], 0.0);
        for (g, q) in z.executes[1..6].iter().zip(executes) {
            quoted(*g, q);
        }
        quoted(z.first_overshoot_deg.unwrap(), m[0]);
        quoted(z.second_overshoot_deg.unwrap(), m[1]);
        quoted(z.initial_turning_time.unwrap(), m[2]);
        quoted(z.distance_to_switch.unwrap(), m[3]);
        quoted(z.time_to_check_yaw[0], check[0]);
        quoted(z.time_to_check_yaw[1], check[1]);
        quoted(z.period.unwrap(), period);
    }
}

#[test]
fn mariner_imo_verdict() {
    // §12.3: limits 15.4263 / 33.1395 / 25 deg, advance 724.185 m, tactical 804.650 m, initial
    // turning 402.325 m; everything passes but the tactical diameter (1029.2 m = 6.395 L)
    let r =
        trial::imo(&mariner().maker(), &spec(Manoeuvre::Turn { rudder: 0.0 }, 1.0, Method::Rk4), None, 1200.0, 1000.0)
            .unwrap();
    quoted(r.length / r.speed, "20.8526");
    let by = |name: &str| r.criteria.iter().find(|c| c.name.contains(name)).unwrap().clone();
    quoted(by("advance").limit, "724.185");
    quoted(by("tactical").limit, "804.650");
    quoted(by("initial turning").limit, "402.325");
    quoted(by("10/10 first").limit, "15.4263");
    quoted(by("10/10 second").limit, "33.1395");
    quoted(by("tactical").value / r.length, "6.395");
    quoted(by("initial turning").value / r.length, "1.435");
    for c in &r.criteria {
        assert_eq!(c.pass, !c.name.contains("tactical"), "{c:?}");
    }
    assert_eq!(r.criteria.len(), 6);
    // the stop is not judged, and the report says why
    assert_eq!(r.not_assessed.len(), 1);
    assert_eq!(r.not_assessed[0].criterion, "stopping ability: track reach");
    assert_eq!(r.not_assessed[0].reason, "'mariner' has no shaft command: no stopping test");
    assert!(!r.passes());
}

#[test]
fn imo_for_a_ship_without_astern_reports_the_crash_stop_not_applicable() {
    // the container model needs the shaft turning ahead (n > 0): its shaft command goes from 0,
    // so the crash stop (full astern) is not run — it used to command -160 rpm and diverge
    let r = trial::imo(
        &ship("container").maker(),
        &TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0),
        None,
        1200.0,
        600.0,
    )
    .unwrap();
    assert!(r.stopping.is_none());
    // its rudder reaches 10 deg: no 20/20 zig-zag either
    assert_eq!(r.criteria.len(), 5, "{:?}", r.criteria);
    let na = &r.not_assessed;
    assert_eq!(na.len(), 2, "{na:?}");
    assert_eq!(na[0].reason, "'container' steers at most 10.0000 deg: no 20/20 zig-zag");
    assert!(na[1].reason.contains("no astern propulsion (n_c_rpm: its lower limit is 0)"), "{na:?}");
}

#[test]
fn nomoto_k_and_t_from_the_20_20_zigzag() {
    // §12.9: Mariner 20/20, RK4 0.1 s, 800 s: a = 0.995712, b = 1.54597e-4, c = 3.39641e-6,
    // T = 23.2725 s, K = 0.0360561; continuous T = 23.3475, K = 0.0361111
    let (run, _) = trial::zigzag(
        &mariner().maker(),
        &spec(Manoeuvre::ZigZag { rudder: 20.0 * DEG, switch: 20.0 * DEG }, 800.0, Method::Rk4),
    )
    .unwrap();
    let d = vesselsim::control::manoeuvres::nomoto_discrete(&run.samples).unwrap();
    let [a, b, c] = d.abc.unwrap();
    quoted(a, "0.995712");
    quoted(b * 1e4, "1.54597");
    quoted(c * 1e6, "3.39641");
    quoted(d.t, "23.2725");
    quoted(d.k, "0.0360561");
    let k = vesselsim::control::manoeuvres::nomoto_continuous(&run.samples).unwrap();
    quoted(k.t, "23.3475");
    quoted(k.k, "0.0361111");
}

#[test]
fn trial_errors_name_the_problem() {
    let e = trial::run_manoeuvre(&ship("supply").maker(), &TrialSpec::new(Manoeuvre::Turn { rudder: 0.1 }, 10.0))
        .unwrap_err();
    assert!(e.to_string().contains("no rudder command"), "{e}");
    let mut s = TrialSpec::new(Manoeuvre::Turn { rudder: 0.1 }, 10.0);
    let tanker = ship("tanker");
    s.inputs = vec![("n_rpm".into(), 70.0)];
    assert!(trial::run_manoeuvre(&tanker.maker(), &s).unwrap_err().to_string().contains("inputs.n_rpm"));
    s.inputs = vec![("delta_c".into(), 0.1)];
    assert!(trial::run_manoeuvre(&tanker.maker(), &s).unwrap_err().to_string().contains("set by the manoeuvre"));
    let e =
        trial::run_manoeuvre(&mariner().maker(), &TrialSpec::new(Manoeuvre::Turn { rudder: 0.1 }, 1e15)).unwrap_err();
    assert!(e.to_string().contains("duration: value 1000000000000000 s is 1e16 steps"), "{e}");
    // a rudder beyond the model's limit (the Mariner's ±40 deg) is rejected, not saturated
    // silently; the limit itself is allowed
    let e = trial::run_manoeuvre(&mariner().maker(), &TrialSpec::new(Manoeuvre::Turn { rudder: 50.0 * DEG }, 1.0))
        .unwrap_err();
    assert!(
        e.to_string().contains("rudder_deg: 50.0000 deg is beyond the rudder limits [-40.0000, 40.0000] deg"),
        "{e}"
    );
    let zz = Manoeuvre::ZigZag { rudder: -41.0 * DEG, switch: 10.0 * DEG };
    assert!(trial::run_manoeuvre(&mariner().maker(), &TrialSpec::new(zz, 1.0)).is_err());
    assert!(
        trial::run_manoeuvre(&mariner().maker(), &TrialSpec::new(Manoeuvre::Turn { rudder: 40.0 * DEG }, 1.0)).is_ok()
    );
    // the IMO criteria need the ship's length: a Nomoto model has none, the naval vessel's is its
    // typed Lpp = 51.5 m
    let short = TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0);
    let e = trial::imo(&ship("nomoto1").maker(), &short, None, 10.0, 10.0).unwrap_err();
    assert!(e.to_string().contains("length: no length for 'nomoto1'"), "{e}");
    assert_eq!(trial::imo(&ship("naval_vessel_rudder").maker(), &short, None, 10.0, 10.0).unwrap().length, 51.5);
}

#[test]
fn the_tanker_holds_its_shaft_speed_through_a_zigzag() {
    // the shaft command holds the nominal 80 rpm (state n_rpm) unless given: with the engine
    // stopped instead (n_c_rpm = 0) the same zig-zag ends much slower
    let zz = Manoeuvre::ZigZag { rudder: 10.0 * DEG, switch: 10.0 * DEG };
    let end_speed = |inputs: Vec<(String, f64)>| {
        let (run, z) =
            trial::zigzag(&ship("tanker").maker(), &TrialSpec { inputs, ..TrialSpec::new(zz.clone(), 600.0) }).unwrap();
        assert!(z.executes.len() >= 2, "{z:?}");
        run.samples.last().unwrap().speed()
    };
    let (held, stopped) = (end_speed(vec![]), end_speed(vec![("n_c_rpm".into(), 0.0)]));
    assert!(held > 6.0 && held > stopped + 1.0, "held {held} m/s, engine stopped {stopped} m/s");
    assert_eq!(held, end_speed(vec![("n_c_rpm".into(), 80.0)]), "the default is the nominal 80 rpm");
}

#[test]
fn the_cli_runs_trials_and_writes_the_trajectory_once() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("turn.csv");
    let run = |args: &[&str]| {
        let mut v = vec!["vesselsim".to_string(), "trial".into()];
        v.extend(args.iter().map(|s| s.to_string()));
        vesselsim::cli::main_with_args(v)
    };
    let path = csv.to_str().unwrap();
    assert_eq!(run(&["turn", "--duration", "300", "--csv", path]), 0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t_s,x_m,y_m,psi_deg,u_m_s,v_m_s,r_deg_s,rudder_command_deg,rudder_deg");
    assert_eq!(lines.len(), 1 + 3001, "one row per step from t = 0");
    assert!(lines[1].starts_with("0,0,0,0,7.7175,0,0,35,0"), "{}", lines[1]);
    // an existing file is kept unless --force; no temporary file is left behind
    assert_eq!(run(&["turn", "--duration", "10", "--csv", path]), 1);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), text);
    assert_eq!(run(&["turn", "--duration", "10", "--csv", path, "--force"]), 0);
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 1 + 101);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // bad input is an error, not a panic, and writes nothing
    let bad = dir.path().join("bad.csv");
    let b = bad.to_str().unwrap();
    assert_eq!(run(&["turn", "--vessel", "supply", "--csv", b]), 1);
    assert_eq!(run(&["zigzag", "--input", "n_c_rpm", "--csv", b]), 1);
    assert_eq!(run(&["zigzag", "--vessel", "tanker", "--input", "n_c_rpm=x", "--csv", b]), 1);
    assert_eq!(run(&["turn", "--dt", "0", "--csv", b]), 1);
    assert_eq!(run(&["imo", "--csv", b]), 1);
    assert_eq!(run(&["crash"]), 2, "unknown trial kind: a usage error");
    assert_eq!(run(&["spiral", "--angles-deg", "5,x"]), 2, "a bad angle list: a usage error");
    assert_eq!(run(&["pullout", "--release-time", "900", "--duration", "600"]), 1);
    assert!(!bad.exists());
    assert_eq!(run(&["zigzag", "--vessel", "tanker", "--input", "n_c_rpm=70", "--duration", "200", "--json"]), 0);
    // imo --check: exit 1 when a criterion fails or cannot be judged (the Mariner's tactical
    // diameter fails, its stop does not apply), 0 without --check; --check on another trial is an
    // error of its own
    assert_eq!(run(&["imo", "--duration", "400", "--check"]), 1);
    assert_eq!(run(&["imo", "--duration", "400"]), 0);
    assert_eq!(run(&["turn", "--check"]), 1);
    assert_eq!(run(&["turn", "--rudder-deg", "45"]), 1, "beyond the Mariner's 40 deg");
}

#[test]
fn tanker_crash_stop_matches_the_spec() {
    // §12.7: n_c = -80 rpm at t = 0, rudder midships, RK4 h = 0.5, stop at u <= 0.05 m/s; from the
    // design speed 8.23 m/s in 200 m of water: time 617.0 s (first sample), track reach 2728.86 m
    // = 8.953 L, head reach 2720.59 m, lateral 114.44 m, "±1 %"
    let mut s = TrialSpec::new(Manoeuvre::Stop { shaft: None }, 1500.0);
    s.config = StepConfig { dt: 0.5, method: Method::Rk4 };
    s.initial = vec![("u".into(), 8.23)];
    let (run, m) = trial::stopping(&tanker_200m().maker(), &s, 0.05).unwrap();
    let within = |v: f64, e: f64| (v / e - 1.0).abs() <= 0.01;
    assert!(within(m.track_reach.unwrap(), 2728.86), "{m:?}");
    assert!(within(m.head_reach.unwrap(), 2720.59) && within(m.lateral_deviation.unwrap(), 114.44), "{m:?}");
    quoted(m.track_reach.unwrap() / 304.8, "8.953");
    let t = m.time_to_stop.unwrap();
    let first = run.samples.iter().find(|p| p.u <= 0.05).unwrap().t;
    assert!(first == 617.0 && t > 616.5 && t <= 617.0, "first sample {first}, interpolated {t}");
    // the full-astern order is the shaft input's lower limit; the model's domain ends at u = 0,
    // which the ship reaches after the stop criterion, and the trial reports it
    assert!(run.diverged.as_ref().is_some_and(|(td, r)| *td > t && r.contains("u_r > 0")), "{:?}", run.diverged);
    // a ship with no shaft command has no stopping test
    let e = trial::stopping(&ship("mariner").maker(), &TrialSpec::new(Manoeuvre::Stop { shaft: None }, 10.0), 0.05)
        .unwrap_err();
    assert!(e.to_string().contains("no shaft command"), "{e}");
}

#[test]
fn imo_for_a_ship_with_a_shaft_includes_the_stopping_test() {
    let r =
        trial::imo(&ship("tanker").maker(), &TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0), None, 1200.0, 600.0)
            .unwrap();
    let stop = r.criteria.iter().find(|c| c.name.contains("track reach")).unwrap();
    assert_eq!(stop.limit, 15.0 * 304.8);
    assert!(stop.pass && r.stopping.unwrap().track_reach == Some(stop.value));
    // the tanker steers at most 10 deg: its turn is at 10 deg and its 20/20 zig-zag cannot be run
    assert_eq!(r.turn_rudder_deg, 10.0);
    assert_eq!(r.criteria.len(), 6);
    assert!(r.zigzag_10_10.is_some() && r.zigzag_20_20.is_none());
    assert_eq!(r.not_assessed.len(), 1, "{:?}", r.not_assessed);
    assert_eq!(r.not_assessed[0].criterion, "yaw checking: 20/20 first overshoot");
    assert_eq!(r.not_assessed[0].reason, "'tanker' steers at most 10.0000 deg: no 20/20 zig-zag");
    assert!(!r.passes());
}

/// The tanker's trials as the spec runs them (in [`tanker_200m`]): from the design speed 8.23 m/s.
fn tanker(dt: f64) -> TrialSpec {
    let mut t = TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0);
    t.config = StepConfig { dt, method: Method::Rk4 };
    t.initial = vec![("u".into(), 8.23)];
    t
}

#[test]
fn pullout_tests_match_the_spec() {
    // §12.6 Mariner ±20 deg, h = 0.2, rudder 0 at 600 s: r(600) = 0.594166 / -0.569831 deg/s,
    // r(1200) = 0.169468 / 0.169325 (one residual: stable)
    let mut m = TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0);
    m.config = StepConfig { dt: 0.2, method: Method::Rk4 };
    let p = trial::pullout(&mariner().maker(), &m, 20.0 * DEG, 600.0, 0.0, 1200.0).unwrap();
    quoted(p.starboard.r_release_deg_s, "0.594166");
    quoted(p.port.r_release_deg_s, "-0.569831");
    quoted(p.starboard.r_end_deg_s, "0.169468");
    quoted(p.port.r_end_deg_s, "0.169325");
    // tanker ±20 deg command (saturating at 10: the same run as ±10 deg, the most the model
    // accepts), h = 0.5, rudder 0 at 600 s: r(2400) = -0.203722
    // and +0.0412825 (the second still drifting); pulled out to the loop centre (-0.51 deg in the
    // source's port-positive sense, +0.51 deg here): r(3000) = -0.163648 and +0.155158, two
    // residual rates: unstable
    let p = trial::pullout(&tanker_200m().maker(), &tanker(0.5), 10.0 * DEG, 600.0, 0.0, 2400.0).unwrap();
    quoted(p.port.r_end_deg_s, "-0.203722");
    quoted(p.starboard.r_end_deg_s, "0.0412825");
    let p = trial::pullout(&tanker_200m().maker(), &tanker(0.5), 10.0 * DEG, 600.0, 0.51 * DEG, 3000.0).unwrap();
    quoted(p.port.r_end_deg_s, "-0.163648");
    quoted(p.starboard.r_end_deg_s, "0.155158");
    assert!(p.residual_difference_deg_s > 0.3);
    assert!(trial::pullout(&mariner().maker(), &m, 0.3, 700.0, 0.0, 600.0).is_err(), "release after the end");
}

#[test]
fn tanker_direct_spiral_shows_the_hysteresis_loop() {
    // §12.4: depth 200 m, RK4 h = 1 s, 2500 s per angle; the spec's angles are in the source's
    // port-positive sense (native = -public): down 10 .. -10, then back up
    let down = [10.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.0, 0.5, 0.0, -0.5, -1.0, -2.0, -3.0, -4.0, -6.0, -8.0, -10.0];
    let native: Vec<f64> = down.iter().copied().chain(down.iter().rev().skip(1).copied()).collect();
    let public: Vec<f64> = native.iter().map(|d| -d * DEG).collect();
    let pts = trial::spiral(&tanker_200m().maker(), &tanker(1.0), &public, 2500.0).unwrap();
    let r = |i: usize| pts[i].r_deg_s;
    assert!(pts.iter().zip(&native).all(|(p, d)| (p.rudder_deg + d).abs() < 1e-12));
    // down branch: 10, 2, 0, -0.5, -1 (not yet steady), -2, -10 deg
    for (i, q) in [
        (0, "-0.37973"),
        (5, "-0.28335"),
        (8, "-0.20468"),
        (9, "-0.16501"),
        (10, "-0.0662"),
        (11, "0.23696"),
        (16, "0.36311"),
    ] {
        quoted(r(i), q);
    }
    // up branch: -2, -1, -0.5, 0 (not yet steady), 0.5, 10 deg
    for (i, q) in
        [(21, "0.23691"), (22, "0.19083"), (23, "0.15455"), (24, "0.0295"), (25, "-0.23090"), (32, "-0.37973")]
    {
        quoted(r(i), q);
    }
    // the loop: at 0 deg the two branches differ (down -0.205, up +0.03 deg/s)
    assert!(r(24) - r(8) > 0.2);
    // steadiness is reported: far from the loop the yaw rate has settled
    assert!(pts[0].r_dot_deg_s2.abs() < 1e-6 && pts[10].r_dot_deg_s2.abs() > pts[0].r_dot_deg_s2.abs());
}

#[test]
fn straight_line_stability_and_nomoto_constants() {
    use vesselsim::control::linearise::sway_yaw;
    // §12.10 / A.1 Mariner at U0: A = [[-0.0369298, -2.58499], [-0.00101142, -0.100362]],
    // b = [-0.0630441, 0.00374282] per rad of command; eigenvalues -0.00847613, -0.128816;
    // T1 117.978, T2 7.76301, T3 18.5302 s, K 0.184992 1/s
    let m = sway_yaw(fleet_of("mariner", &ParamMap::new()).as_ref(), None).unwrap();
    quoted(m.a[0][0], "-0.0369298");
    quoted(m.a[0][1], "-2.58499");
    quoted(m.a[1][0] * 1e3, "-1.01142");
    quoted(m.a[1][1], "-0.100362");
    quoted(m.b[0], "-0.0630441");
    quoted(m.b[1] * 1e3, "3.74282");
    quoted(m.eigenvalues[0].0 * 1e3, "-8.47613");
    quoted(m.eigenvalues[1].0, "-0.128816");
    assert!(m.stable && m.eigenvalues[0].1 == 0.0);
    quoted(m.t1.unwrap(), "117.978");
    quoted(m.t2.unwrap(), "7.76301");
    quoted(m.t3, "18.5302");
    quoted(m.k, "0.184992");
    // the tanker at its 80 rpm surge equilibrium in 200 m: u_eq = 8.18, A = [[-0.0157034,
    // -2.91353], [-0.000338578, -0.0511709]], eigenvalues +0.00263139, -0.0695058 (unstable),
    // T1 = -380.03, T2 = 14.387, T3 = 34.655 s; K = 0.10028 per rad of the source's rudder, which
    // turns it to port: -0.10028 per rad of starboard rudder here
    let depth: ParamMap = [("depth".to_string(), ParamValue::Number(200.0))].into();
    let t = sway_yaw(fleet_of("tanker", &depth).as_ref(), None).unwrap();
    quoted(t.u0, "8.18");
    quoted(t.a[0][0], "-0.0157034");
    quoted(t.a[0][1], "-2.91353");
    quoted(t.a[1][0] * 1e3, "-0.338578");
    quoted(t.a[1][1], "-0.0511709");
    quoted(t.eigenvalues[0].0 * 1e3, "2.63139");
    quoted(t.eigenvalues[1].0, "-0.0695058");
    assert!(!t.stable);
    quoted(t.t1.unwrap(), "-380.03");
    quoted(t.t2.unwrap(), "14.387");
    quoted(t.t3, "34.655");
    quoted(t.k, "-0.10028");
    // the high-frequency gain K T3/(T1 T2) is positive: starboard rudder starts a starboard turn
    assert!(t.k * t.t3 / (t.t1.unwrap() * t.t2.unwrap()) > 0.0);
    assert!(sway_yaw(fleet_of("supply", &ParamMap::new()).as_ref(), None).is_err());
}

#[test]
fn bech_reverse_spiral_finds_the_loop() {
    use vesselsim::control::linearise::{folds, reverse_spiral};
    // §12.5 Mariner (stable, monotone): rudder for r = -0.6, -0.3, -0.1, 0, 0.1, 0.3, 0.6 deg/s
    let rates = [-0.6, -0.3, -0.1, 0.0, 0.1, 0.3, 0.6];
    let m = reverse_spiral(fleet_of("mariner", &ParamMap::new()).as_ref(), &rates).unwrap();
    for (p, q) in m.iter().zip(["-29.607", "-3.991", "-1.693", "-1.108", "-0.531", "1.676", "21.357"]) {
        quoted(p.rudder_deg, q);
    }
    assert!(folds(&m).is_empty());
    // tanker in 200 m on a 0.001 deg/s grid: folds at (-0.083 deg/s, -0.922487 deg) and
    // (+0.079, -0.104281) in the source's port-positive rudder, i.e. +0.922487 and +0.104281 deg
    // here; loop width 0.818206 deg, centre 0.513384 deg; samples r = -0.25, -0.1, 0, 0.1, 0.25 ->
    // -0.962, 0.904, 0.502, 0.134, 2.377 deg here
    let depth: ParamMap = [("depth".to_string(), ParamValue::Number(200.0))].into();
    let grid: Vec<f64> = (-250..=250).map(|k| k as f64 * 0.001).collect();
    let t = reverse_spiral(fleet_of("tanker", &depth).as_ref(), &grid).unwrap();
    let f = folds(&t);
    assert_eq!(f.len(), 2, "{f:?}");
    quoted(f[0].r_deg_s, "-0.083");
    quoted(f[0].rudder_deg, "0.922487");
    quoted(f[1].r_deg_s, "0.079");
    quoted(f[1].rudder_deg, "0.104281");
    quoted(f[0].rudder_deg - f[1].rudder_deg, "0.818206");
    quoted((f[0].rudder_deg + f[1].rudder_deg) / 2.0, "0.513384");
    let at = |r: f64| t.iter().find(|p| (p.r_deg_s - r).abs() < 1e-9).unwrap().rudder_deg;
    for (r, q) in [(-0.25, "-0.962"), (-0.1, "0.904"), (0.0, "0.502"), (0.1, "0.134"), (0.25, "2.377")] {
        quoted(at(r), q);
    }
}

#[test]
fn nomoto_from_a_rudder_step_by_levenberg_marquardt() {
    // §12.9 (MSS exKT): Mariner, 5 deg command, Euler h = 0.1, 2000 samples (t <= 199.9 s), r in
    // deg/s, start (1/T, K) = (0.1, 1): K = 0.0906973, T = 22.6364 s
    let mut s = TrialSpec::new(Manoeuvre::Turn { rudder: 5.0 * DEG }, 199.9);
    s.config = StepConfig { dt: 0.1, method: Method::Euler };
    let run = trial::run_manoeuvre(&mariner().maker(), &s).unwrap();
    assert_eq!(run.samples.len(), 2000);
    let t: Vec<f64> = run.samples.iter().map(|p| p.t).collect();
    let r: Vec<f64> = run.samples.iter().map(|p| p.r.to_degrees()).collect();
    let f = vesselsim::control::manoeuvres::nomoto_step(&t, &r, 5.0, 0.1, 1.0).unwrap();
    quoted(f.k, "0.0906973");
    quoted(f.t, "22.6364");
    assert!(vesselsim::control::manoeuvres::nomoto_step(&t, &r[..10], 5.0, 0.1, 1.0).is_err());
}

#[test]
fn lq_heading_controller_of_the_mariner_sway_yaw_model() {
    // control.md §4.2 Test 3 on the Mariner's [v, r, psi] model (A, b from the linearisation at
    // full precision; the spec prints them to six digits): Q = diag(0, 100, 1), R = 10:
    // K = [-0.0966952, 5.23842, 0.316228]; P11 3.97561, P22 10772.3, P33 57.8849, P12 -191.383,
    // P13 -10.1686, P23 673.612; eig(A - BK) = -0.128996, -0.0169995 ± 0.0143588j
    use vesselsim::core::nalgebra::{DMatrix, DVector};
    let s = vesselsim::control::linearise::sway_yaw(fleet_of("mariner", &ParamMap::new()).as_ref(), None).unwrap();
    let a = DMatrix::from_row_slice(3, 3, &[s.a[0][0], s.a[0][1], 0.0, s.a[1][0], s.a[1][1], 0.0, 0.0, 1.0, 0.0]);
    let b = DMatrix::from_row_slice(3, 1, &[s.b[0], s.b[1], 0.0]);
    let qx = DMatrix::from_diagonal(&DVector::from_vec(vec![0.0, 100.0, 1.0]));
    let l = vesselsim::control::lq::care(&a, &b, &qx, &DMatrix::from_element(1, 1, 10.0)).unwrap();
    for (j, e) in ["-0.0966952", "5.23842", "0.316228"].iter().enumerate() {
        quoted(l.k[(0, j)], e);
    }
    for ((i, j), e) in [
        ((0, 0), "3.97561"),
        ((1, 1), "10772.3"),
        ((2, 2), "57.8849"),
        ((0, 1), "-191.383"),
        ((0, 2), "-10.1686"),
        ((1, 2), "673.612"),
    ] {
        quoted(l.p[(i, j)], e);
    }
    assert!(l.residual <= 1e-9 * l.p.norm(), "{}", l.residual);
    let mut re: Vec<f64> = (&a - &b * &l.k).complex_eigenvalues().iter().map(|e| e.re).collect();
    re.sort_by(f64::total_cmp);
    quoted(re[0], "-0.128996");
    quoted(re[1], "-0.0169995");
}

#[test]
fn lq_autopilot_settles_where_the_straight_running_rudder_says() {
    // a PD (LQ) autopilot holds the heading with δ = −K_p e in steady state, so it settles at
    // e = −δ₀/K_p with δ₀ the rudder for straight running (Bech at r = 0: −1.108 deg, §12.5) and
    // K_p = 1/√λ = 0.316228: e = 3.504 deg for ψ_d = 30 deg
    let d0 = vesselsim::control::linearise::reverse_spiral(fleet_of("mariner", &ParamMap::new()).as_ref(), &[0.0])
        .unwrap()[0]
        .rudder_deg;
    let factory = vesselsim::registry::model("mariner", &ParamMap::new()).unwrap();
    let mut f = factory.fleet(1, StepConfig::default(), 0).unwrap();
    let p: ParamMap =
        [("heading_deg".to_string(), ParamValue::Number(30.0)), ("lambda".to_string(), ParamValue::Number(10.0))]
            .into();
    let c =
        vesselsim::registry::controller("heading_lq", &p, &vesselsim::registry::VesselContext::of(f.as_ref())).unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f.step(30_000);
    let mut x = vec![0.0; f.nx()];
    f.states_into(&mut x).unwrap();
    let e = x[5].to_degrees() - 30.0;
    let expected = -d0 / (1.0 / 10f64.sqrt());
    assert!((e - expected).abs() < 0.01, "steady error {e} deg vs {expected} deg");
}

#[test]
fn the_kalman_wave_filter_keeps_the_rudder_off_the_waves() {
    // the Mariner holds 0 deg while its measured heading carries 2 deg RMS of wave-frequency
    // motion at 0.8 rad/s: the plain PID moves the rudder with the waves, the same PID behind the
    // Kalman wave filter (§9.3) does not (measured: rudder std 3.06 against 0.59 deg), and both hold
    // the true heading (RMS 0.07 and 0.27 deg)
    let run = |kind: &str| {
        let factory = vesselsim::registry::model("mariner", &ParamMap::new()).unwrap();
        let mut f = factory.fleet(1, StepConfig::default(), 3).unwrap();
        let c = vesselsim::registry::controller(
            kind,
            &ParamMap::new(),
            &vesselsim::registry::VesselContext::of(f.as_ref()),
        )
        .unwrap();
        f.set_controller(0, Some(c)).unwrap();
        let wf: ParamMap =
            [("sigma_yaw_deg".to_string(), ParamValue::Number(2.0)), ("omega0".to_string(), ParamValue::Number(0.8))]
                .into();
        f.add_disturbance(0, vesselsim::registry::disturbance("wave_frequency_motion", &wf).unwrap()).unwrap();
        f.step(3000); // settle
        let (mut sum_d, mut sum_d2, mut sum_e2, n) = (0.0, 0.0, 0.0, 6000);
        let (mut x, mut u) = (vec![0.0; f.nx()], vec![0.0; f.n_inputs()]);
        for _ in 0..n {
            f.step(1);
            f.states_into(&mut x).unwrap();
            f.inputs_into(&mut u).unwrap();
            sum_d += u[0];
            sum_d2 += u[0] * u[0];
            sum_e2 += x[5] * x[5];
        }
        // the rudder's fluctuation about its mean (the mean holds the hull's asymmetry)
        let mean = sum_d / n as f64;
        ((sum_d2 / n as f64 - mean * mean).sqrt().to_degrees(), (sum_e2 / n as f64).sqrt().to_degrees())
    };
    let (pid_rudder, pid_err) = run("heading_pid");
    let (kf_rudder, kf_err) = run("heading_kf");
    assert!(pid_rudder > 3.0 * kf_rudder, "rudder std: PID {pid_rudder} deg, filtered {kf_rudder} deg");
    assert!(kf_err < 1.0 && pid_err < 1.0, "true heading RMS: PID {pid_err}, filtered {kf_err} deg");
}

#[test]
fn integral_smc_autopilot_turns_the_mariner_without_steady_error() {
    // the Mariner's hull asymmetry needs −1.108 deg of rudder to run straight (Bech, §12.5); the
    // integral term absorbs it, so the heading settles on the set-point, and the sliding
    // variable stays near its boundary layer
    let factory = vesselsim::registry::model("mariner", &ParamMap::new()).unwrap();
    let mut f = factory.fleet(1, StepConfig::default(), 0).unwrap();
    let p: ParamMap = [("heading_deg".to_string(), ParamValue::Number(30.0))].into();
    let c = vesselsim::registry::controller("heading_smc", &p, &vesselsim::registry::VesselContext::of(f.as_ref()))
        .unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f.step(20_000);
    let (mut x, mut u) = (vec![0.0; f.nx()], vec![0.0; 1]);
    f.states_into(&mut x).unwrap();
    f.inputs_into(&mut u).unwrap();
    assert!((x[5].to_degrees() - 30.0).abs() < 0.01, "heading {} deg", x[5].to_degrees());
    let d0 = vesselsim::control::linearise::reverse_spiral(fleet_of("mariner", &ParamMap::new()).as_ref(), &[0.0])
        .unwrap()[0]
        .rudder_deg;
    assert!((u[0].to_degrees() - d0).abs() < 0.01, "rudder {} deg vs straight-running {d0} deg", u[0].to_degrees());
    let bad: ParamMap = [("lambda".to_string(), ParamValue::Number(-1.0))].into();
    assert!(vesselsim::registry::controller("heading_smc", &bad, &vesselsim::registry::VesselContext::of(f.as_ref()))
        .is_err());
}

#[test]
fn mras_autopilot_follows_its_reference_model_on_the_mariner() {
    // started at half the ideal gains, the adaptive autopilot steers the (nonlinear) Mariner to
    // 30 deg and its K_p grows towards the ideal one
    let factory = vesselsim::registry::model("mariner", &ParamMap::new()).unwrap();
    let mut f = factory.fleet(1, StepConfig::default(), 0).unwrap();
    let p: ParamMap = [
        ("heading_deg".to_string(), ParamValue::Number(30.0)),
        ("initial_fraction".to_string(), ParamValue::Number(0.5)),
    ]
    .into();
    let c = vesselsim::registry::controller("heading_mras", &p, &vesselsim::registry::VesselContext::of(f.as_ref()))
        .unwrap();
    f.set_controller(0, Some(c)).unwrap();
    let mut snap = vesselsim::core::recorder::Snapshot::default();
    f.snapshot(&mut snap);
    let gain = |s: &vesselsim::core::recorder::Snapshot, k: &str| s.extras[0].iter().find(|(n, _)| n == k).map(|e| e.1);
    f.step(1);
    f.snapshot(&mut snap);
    let kp0 = gain(&snap, "heading_mras.kp").unwrap();
    f.step(20_000);
    f.snapshot(&mut snap);
    let kp = gain(&snap, "heading_mras.kp").unwrap();
    let psi = snap.eta[0][5].to_degrees();
    assert!(kp > kp0, "K_p adapts upwards from half the ideal: {kp0} -> {kp}");
    // a PD in steady state: the straight-running rudder δ₀ (Bech, −1.108 deg) = K_p(ψ_r − ψ), so
    // the heading settles δ₀/K_p off the set-point with the adapted K_p
    let d0 = vesselsim::control::linearise::reverse_spiral(fleet_of("mariner", &ParamMap::new()).as_ref(), &[0.0])
        .unwrap()[0]
        .rudder_deg;
    assert!((psi - 30.0 - (-d0 / kp)).abs() < 0.01, "heading {psi} deg, expected {}", 30.0 - d0 / kp);
}

/// abkowitz_esso_osaka.md §9.2: the Esso Osaka's 35° turning circles, RK4 at 0.1 s for 3000 s
/// from 8 kn at n = 0.68 rev/s, the rudder executed at t = 0. Public +35° is the source's −35°
/// (a starboard turn). The spec quotes 15 digits from a numpy run; this run agrees to about
/// 1e-14 relative (the worst is printed), checked at 1e-12. The general `abkowitz` model with its
/// default (Esso Osaka) coefficients, written in the prime form, gives the same figures.
#[test]
fn esso_osaka_turning_circles_match_the_spec() {
    use vesselsim::core::test_support::rel_err;
    // (public rudder deg, [advance, transfer, tactical, t90, t180, D, U ratio, r_ss deg/s, drift deg],
    //  [u v r x y psi] at 3000 s, checkpoints (t, [u v r x y psi]))
    #[allow(clippy::type_complexity)]
    let cases: [(f64, [f64; 9], [f64; 6], &[(usize, [f64; 6])]); 2] = [
        (
            35.0,
            [
                713.120129955804,
                403.632714584384,
                891.649925020556,
                222.298054597032,
                397.922255926365,
                802.09369781866,
                0.852549649130619,
                0.501231262759099,
                -8.89551476830215,
            ],
            [
                3.46621304080911,
                -0.542516484084418,
                0.00874813584907512,
                538.917880483731,
                166.83175100125,
                25.9306585591328,
            ],
            &[
                (
                    1000,
                    [
                        4.08639336709278,
                        -0.570953090211363,
                        0.00789540619351418,
                        407.907631133143,
                        45.8335583256355,
                        0.508588028424448,
                    ],
                ),
                (
                    10000,
                    [
                        3.4745467894656,
                        -0.54515065073709,
                        0.00875432633975218,
                        664.710863255837,
                        652.643643625276,
                        8.43313317483633,
                    ],
                ),
            ],
        ),
        (
            -35.0,
            [
                694.751093327396,
                403.666468088006,
                900.400415522246,
                214.962722869021,
                384.723284254426,
                834.690824142709,
                0.928802384469416,
                -0.524736479656516,
                9.00960437342431,
            ],
            [
                3.77504957278684,
                0.598557809072916,
                -0.00915837927533045,
                675.669119294714,
                -585.408767125167,
                -27.107023665186,
            ],
            &[
                (
                    1000,
                    [
                        4.12868828770131,
                        0.573431597021208,
                        -0.0082637292809534,
                        408.115402038893,
                        -51.2816893267255,
                        -0.540315833791361,
                    ],
                ),
                (
                    3000,
                    [
                        3.93069881242989,
                        0.649647880860224,
                        -0.00925937778167796,
                        619.433035575123,
                        -728.341081374691,
                        -2.35834105839491,
                    ],
                ),
                (
                    10000,
                    [
                        3.77923676634848,
                        0.599994066174695,
                        -0.00916125416384042,
                        568.363624664528,
                        -776.745727631878,
                        -8.78970978095857,
                    ],
                ),
            ],
        ),
    ];
    let mut worst: f64 = 0.0;
    let mut check = |what: &str, got: f64, spec: f64| {
        let e = rel_err(got, spec);
        assert!(e < 1e-12, "{what}: {got} vs spec {spec} (relative {e:e})");
        worst = worst.max(e);
    };
    for (rudder, quoted_figures, end, checkpoints) in cases {
        let (run, c) = trial::turning_circle(
            &ship("esso_osaka").maker(),
            &spec(Manoeuvre::Turn { rudder: rudder * DEG }, 3000.0, Method::Rk4),
        )
        .unwrap();
        let got = figures(&c);
        for (k, (g, e)) in got.iter().zip(quoted_figures).enumerate() {
            check(&format!("{rudder} deg, figure {k}"), *g, e);
        }
        let (_, a) = trial::turning_circle(
            &ship("abkowitz").maker(),
            &spec(Manoeuvre::Turn { rudder: rudder * DEG }, 3000.0, Method::Rk4),
        )
        .unwrap();
        let general = [
            a.advance.unwrap(),
            a.tactical_diameter.unwrap(),
            a.t90.unwrap(),
            a.steady_diameter.unwrap(),
            a.r_ss_deg_s.unwrap(),
        ];
        for (k, (g, e)) in general.iter().zip([got[0], got[2], got[3], got[5], got[7]]).enumerate() {
            check(&format!("{rudder} deg, abkowitz figure {k}"), *g, e);
        }
        assert_eq!(c.direction, rudder.signum());
        let state = |s: &vesselsim::control::manoeuvres::TrialSample| [s.u, s.v, s.r, s.x, s.y, s.psi];
        let last = run.samples.last().unwrap();
        assert!((last.t - 3000.0).abs() < 1e-9, "{}", last.t);
        for (g, e) in state(last).iter().zip(end) {
            check(&format!("{rudder} deg, state at 3000 s"), *g, e);
        }
        for (k, row) in checkpoints {
            for (g, e) in state(&run.samples[*k]).iter().zip(row) {
                check(&format!("{rudder} deg, state at step {k}"), *g, *e);
            }
        }
    }
    eprintln!("Esso Osaka turning circles: worst relative difference to the spec {worst:.2e}");
}

#[test]
fn esso_osaka_imo_report_judges_the_turning_and_zigzags_and_says_why_not_the_stop() {
    // the shaft is applied directly and saturated to [0, n_max]: no astern, so no crash stop
    let r = trial::imo(
        &ship("esso_osaka").maker(),
        &TrialSpec::new(Manoeuvre::Turn { rudder: 0.0 }, 1.0),
        None,
        3000.0,
        1500.0,
    )
    .unwrap();
    assert_eq!(r.length, 325.0);
    assert!(r.stopping.is_none());
    assert_eq!(r.criteria.len(), 6, "{:?}", r.criteria);
    let na = &r.not_assessed;
    assert_eq!(na.len(), 1, "{na:?}");
    assert!(na[0].reason.contains("no astern"), "{na:?}");
    let by = |name: &str| r.criteria.iter().find(|c| c.name.contains(name)).unwrap().clone();
    // the IMO turn is to starboard: the spec's public +35° advance and tactical diameter
    let rel_err = vesselsim::core::test_support::rel_err;
    assert!(rel_err(by("advance").value, 713.120129955804) < 1e-12, "{:?}", by("advance"));
    assert!(rel_err(by("tactical").value, 891.649925020556) < 1e-12, "{:?}", by("tactical"));
}

#[test]
fn esso_osaka_linearises_at_its_surge_equilibrium() {
    use vesselsim::control::linearise::sway_yaw;
    use vesselsim::core::test_support::rel_err;
    // spec §9.1: the straight-line surge equilibrium at 0.68 rev/s is u = 4.34430096702863 m/s
    let e = sway_yaw(fleet_of("esso_osaka", &ParamMap::new()).as_ref(), None).unwrap();
    assert!(rel_err(e.u0, 4.34430096702863) < 1e-9, "{}", e.u0);
    // a starboard rudder starts a starboard turn: the high-frequency gain is positive
    assert!(e.b[1] > 0.0 && e.k * e.t3 / (e.t1.unwrap() * e.t2.unwrap()) > 0.0, "{e:?}");
    // the general form with the same coefficient set linearises to the same model
    let a = sway_yaw(fleet_of("abkowitz", &ParamMap::new()).as_ref(), None).unwrap();
    assert!(rel_err(a.u0, e.u0) < 1e-12);
    for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
        assert!(rel_err(a.a[i][j], e.a[i][j]) < 1e-6, "A[{i}][{j}]: {} vs {}", a.a[i][j], e.a[i][j]);
    }
    assert!(rel_err(a.k, e.k) < 1e-6 && a.stable == e.stable);
    eprintln!(
        "esso_osaka at u0 = {:.6} m/s: A = {:?}, b = {:?}, stable = {}, K = {:.6}",
        e.u0, e.a, e.b, e.stable, e.k
    );
}
