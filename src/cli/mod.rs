//! The `vesselsim` command line: `list`, `run`, `trial`, `bench`.

use crate::error::Error;
use crate::params::ParamMap;
use crate::registry;
use crate::run::{run_scenario, Progress, RunOptions, RunSummary};
use crate::scenario::Scenario;
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use vesselsim_core::fleet::StepConfig;
use vesselsim_core::integrator::Method;

mod bench;

pub use bench::{measure, measure_disturbed, measure_scenario, parse_disturbance, BenchResult, BenchSpec};

/// `println!` that treats a closed stdout (e.g. `vesselsim list | head`) as the end of the
/// output: the process exits quietly with 0, as with the default SIGPIPE, instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
        }
    }};
}

/// Default output of the built-in demo.
pub const DEMO_OUTPUT: &str = "vesselsim-demo.mcap";

#[derive(Parser, Debug)]
#[command(name = "vesselsim", version, about = "Guidance and control simulation of marine craft (Fossen)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `vesselsim trial` options.
#[derive(clap::Args, Debug)]
struct TrialArgs {
    /// turn | zigzag | stop | pullout | spiral | bech | stability | imo
    #[arg(value_parser = ["turn", "zigzag", "stop", "pullout", "spiral", "bech", "stability", "imo"])]
    kind: String,
    /// Model name (a ship with a rudder command delta_c or delta_r).
    #[arg(long, default_value = "mariner")]
    vessel: String,
    /// Rudder angle (deg, positive to starboard); default 35 (turn) or 10 (zig-zag), or the model's
    /// largest rudder if smaller; beyond the model's limit it is an error.
    #[arg(long, allow_hyphen_values = true)]
    rudder_deg: Option<f64>,
    /// Zig-zag switching heading (deg); default the rudder angle.
    #[arg(long)]
    switch_deg: Option<f64>,
    /// Simulated time (s); default 1200 (turn) or 1000 (zig-zag).
    #[arg(long)]
    duration: Option<f64>,
    /// Step (s).
    #[arg(long, default_value_t = 0.1)]
    dt: f64,
    /// Integrator: euler | ab2 | heun | rk4.
    #[arg(long, default_value = "rk4")]
    integrator: String,
    /// Model parameter NAME=VALUE (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    params: Vec<String>,
    /// Initial state NAME=VALUE in model units (repeatable).
    #[arg(long = "initial", value_name = "NAME=VALUE")]
    initial: Vec<String>,
    /// Command other than the rudder NAME=VALUE (repeatable), e.g. n_c_rpm=70.
    #[arg(long = "input", value_name = "NAME=VALUE")]
    inputs: Vec<String>,
    /// Ship length (m) for the IMO criteria and Norrbin's P (default: the model's).
    #[arg(long)]
    length: Option<f64>,
    /// Stopping test: shaft command (default full astern: the input's lower limit; 0: inertia stop).
    #[arg(long, allow_hyphen_values = true)]
    shaft: Option<f64>,
    /// Stopping test: stop criterion u <= U_STOP (m/s).
    #[arg(long)]
    u_stop: Option<f64>,
    /// Pull-out: time the rudder is returned (s), default 600.
    #[arg(long)]
    release_time: Option<f64>,
    /// Pull-out: rudder it is returned to (deg), default 0.
    #[arg(long, allow_hyphen_values = true)]
    release_rudder_deg: Option<f64>,
    /// Spiral: rudder angles in order (deg), comma-separated; default from --rudder-deg. Bech: the yaw
    /// rates (deg/s); default -0.25..0.25 by 0.001.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    angles_deg: Option<Vec<f64>>,
    /// Spiral: hold time per angle (s), default 2500.
    #[arg(long)]
    hold: Option<f64>,
    /// Write the trajectory (one row per step) to this CSV file (turn and zigzag).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Overwrite an existing CSV file.
    #[arg(long)]
    force: bool,
    /// Print the metrics as JSON.
    #[arg(long)]
    json: bool,
    /// imo: exit with status 1 unless every criterion was judged and passed.
    #[arg(long)]
    check: bool,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List models, controllers and disturbances with their parameters and units.
    List {
        /// Machine-readable JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run a scenario file (batch / Monte Carlo); without one, the built-in demo.
    Run {
        /// Scenario TOML file; omitted: the built-in demo (100 Mariners), written to vesselsim-demo.mcap.
        scenario: Option<PathBuf>,
        /// Output MCAP file (overrides [record] path).
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Worker threads (default: RAYON_NUM_THREADS or all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Seed (overrides [simulation] seed).
        #[arg(long)]
        seed: Option<u64>,
        /// Results table, one row per vessel: .parquet or .csv (overrides [results] path).
        #[arg(long)]
        results: Option<PathBuf>,
        /// Rerun only these rows of the campaign (comma-separated; fleets in order, then index),
        /// each bit-identical to its campaign row, recording every step.
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<usize>>,
        /// Run part K of N of the campaign's rows (contiguous; the parts' tables concatenated
        /// equal the whole table).
        #[arg(long, value_parser = parse_shard)]
        shard: Option<(usize, usize)>,
        /// Write no MCAP log, even where [record] path asks for one (e.g. shards of a batch job).
        #[arg(long, conflicts_with = "out")]
        no_record: bool,
        /// Overwrite an existing output file.
        #[arg(long)]
        force: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Manoeuvring trial of one ship: turning circle, zig-zag, stopping, pull-out, direct spiral, or the IMO MSC.137(76) set.
    Trial(Box<TrialArgs>),
    /// Measure stepping throughput (vessel-steps per second) of a model, with disturbances, or of
    /// a scenario's fleets (its controllers and disturbances; nothing recorded).
    Bench {
        /// A scenario to measure instead of `--vessel` (its fleets, dt, integrator, threads).
        scenario: Option<PathBuf>,
        /// Model name.
        #[arg(long, default_value = "mariner")]
        vessel: String,
        /// Fleet size.
        #[arg(long, default_value_t = 10_000)]
        vessels: usize,
        /// Steps (default 1000; with a scenario, its duration).
        #[arg(long)]
        steps: Option<u64>,
        /// Disturbance on every vessel, KIND or KIND:KEY=VALUE,... (repeatable), e.g.
        /// `waves:components=100,length=160,beam=23,draft=8`.
        #[arg(long = "disturbance", value_name = "KIND[:KEY=VALUE,...]")]
        disturbances: Vec<String>,
        /// Worker threads (default: RAYON_NUM_THREADS or all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Integrator.
        #[arg(long, default_value = "rk4")]
        integrator: String,
        /// Step (s).
        #[arg(long, default_value_t = 0.1)]
        dt: f64,
        /// Give every vessel its own copy of the model (the per-vessel layout a study with
        /// dispersed parameters uses), to measure its cost against the shared model.
        #[arg(long)]
        per_vessel: bool,
        /// Step vessel by vessel even where the model has a lane form (SIMD lanes of vessels),
        /// to measure the lanes against the scalar path.
        #[arg(long)]
        no_lanes: bool,
        /// Print JSON: {"vessel_steps_per_s", "ns_per_vessel_step", ...}.
        #[arg(long)]
        json: bool,
    },
}

/// Run the CLI with `args` (including the program name); returns the process exit code.
pub fn main_with_args(args: Vec<String>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("vesselsim: error: {e}");
            match e {
                Error::Core(vesselsim_core::error::CoreError::Interrupted) => 130,
                _ => 1,
            }
        }
    }
}

/// Run one command; Ok(exit code): 0, or 1 where `trial imo --check` found a criterion failed
/// or not assessed.
fn dispatch(cmd: Command) -> Result<i32, Error> {
    match cmd {
        Command::List { json } => {
            list(json);
            Ok(0)
        }
        Command::Run { scenario, out, threads, seed, results, only, shard, no_record, force, json, quiet } => {
            let (sc, out) = match scenario {
                Some(path) => (Scenario::from_file(&path)?, out),
                None => (Scenario::demo()?, Some(out.unwrap_or_else(|| PathBuf::from(DEMO_OUTPUT)))),
            };
            let sel = Selection { results, only, shard, no_record };
            let summary = run_cli(&sc, out, threads, seed, sel, force, quiet || json)?;
            if json {
                out!("{}", serde_json::to_string_pretty(&summary).unwrap_or_default());
            } else {
                print_summary(&sc, &summary);
            }
            Ok(0)
        }
        Command::Trial(args) => {
            let TrialArgs {
                kind,
                vessel,
                rudder_deg,
                switch_deg,
                duration,
                dt,
                integrator,
                params,
                initial,
                inputs,
                length,
                shaft,
                u_stop,
                release_time,
                release_rudder_deg,
                angles_deg,
                hold,
                csv,
                force,
                json,
                check,
            } = *args;
            let method: Method = integrator
                .parse()
                .map_err(|m: String| Error::Param(crate::params::ParamError::new("integrator", m)))?;
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(Error::Param(crate::params::ParamError::new("dt", format!("value {dt} must be > 0"))));
            }
            let kind: crate::trial::TrialKind = kind.parse().map_err(Error::from)?;
            if check && kind != crate::trial::TrialKind::Imo {
                return Err(Error::Param(crate::params::ParamError::new("check", "only for the imo trial")));
            }
            let model = crate::trial::TrialModel::new(&vessel, &parse_params(&params)?)?;
            let mut req = crate::trial::TrialRequest::new(kind);
            req.base.config = StepConfig { dt, method };
            req.base.initial = parse_numbers("initial", &initial)?;
            req.base.inputs = parse_numbers("input", &inputs)?;
            if csv.is_some() && !kind.has_trajectory() {
                return Err(Error::Param(crate::params::ParamError::new("csv", "only for turn, zigzag and stop")));
            }
            if let Some(path) = &csv {
                if path.exists() && !force {
                    return Err(Error::Param(crate::params::ParamError::new(
                        "csv",
                        format!("{} exists (use --force to replace it)", path.display()),
                    )));
                }
            }
            let req = crate::trial::TrialRequest {
                rudder_deg,
                switch_deg,
                duration,
                length,
                shaft,
                u_stop,
                release_time,
                release_rudder_deg,
                angles_deg,
                hold,
                ..req
            };
            let outcome = model.run(&req)?;
            if let (Some(path), Some(run)) = (&csv, &outcome.run) {
                write_atomically(path, &crate::trial::samples_csv(&run.samples))?;
            }
            if json {
                let v = crate::trial::report_json(&vessel, &req, &outcome.report);
                out!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            } else {
                print_trial(&vessel, &req, &outcome.report);
                if let Some(path) = &csv {
                    out!("  trajectory   {}", path.display());
                }
            }
            match &outcome.report {
                crate::trial::TrialReport::Imo(r) if check && !r.passes() => {
                    let failed = r.criteria.iter().filter(|c| !c.pass).count();
                    eprintln!(
                        "vesselsim: imo --check: {failed} criteria failed, {} not assessed",
                        r.not_assessed.len()
                    );
                    Ok(1)
                }
                _ => Ok(0),
            }
        }
        Command::Bench {
            scenario,
            vessel,
            vessels,
            steps,
            disturbances,
            threads,
            integrator,
            dt,
            per_vessel,
            no_lanes,
            json,
        } => {
            let r = match scenario {
                Some(path) => measure_scenario(&path, steps, threads)?,
                None => {
                    let method: Method = integrator
                        .parse()
                        .map_err(|m: String| Error::Param(crate::params::ParamError::new("integrator", m)))?;
                    if !(dt > 0.0 && dt.is_finite()) {
                        return Err(Error::Param(crate::params::ParamError::new(
                            "dt",
                            format!("value {dt} must be > 0"),
                        )));
                    }
                    let disturbances =
                        disturbances.iter().map(|d| parse_disturbance(d)).collect::<Result<Vec<_>, Error>>()?;
                    let spec = BenchSpec {
                        vessel: &vessel,
                        vessels,
                        steps: steps.unwrap_or(1000),
                        threads,
                        method,
                        dt,
                        per_vessel,
                        lanes: !no_lanes,
                    };
                    measure_disturbed(&spec, &disturbances)?
                }
            };
            print_bench(&r, json);
            Ok(0)
        }
    }
}

/// NAME=VALUE pairs as model parameters (numbers, true/false, or text).
pub(crate) fn parse_params(pairs: &[String]) -> Result<ParamMap, Error> {
    let mut out = ParamMap::new();
    for p in pairs {
        let (k, v) = split_pair("param", p)?;
        let value = match (v.parse::<f64>(), v) {
            (Ok(x), _) => crate::params::ParamValue::Number(x),
            (_, "true") => crate::params::ParamValue::Bool(true),
            (_, "false") => crate::params::ParamValue::Bool(false),
            (_, t) => crate::params::ParamValue::Text(t.to_string()),
        };
        out.insert(k.to_string(), value);
    }
    Ok(out)
}

fn parse_numbers(flag: &str, pairs: &[String]) -> Result<Vec<(String, f64)>, Error> {
    pairs
        .iter()
        .map(|p| {
            let (k, v) = split_pair(flag, p)?;
            let x: f64 = v.parse().map_err(|_| {
                Error::Param(crate::params::ParamError::new(format!("{flag}.{k}"), format!("'{v}' is not a number")))
            })?;
            Ok((k.to_string(), x))
        })
        .collect()
}

fn split_pair<'a>(flag: &str, p: &'a str) -> Result<(&'a str, &'a str), Error> {
    p.split_once('=')
        .map(|(k, v)| (k.trim(), v.trim()))
        .filter(|(k, _)| !k.is_empty())
        .ok_or_else(|| Error::Param(crate::params::ParamError::new(flag, format!("'{p}': expected NAME=VALUE"))))
}

/// Write `text` to `path` through a temporary file renamed into place: an interrupted or failed
/// write leaves no half-written file under the requested name.
fn write_atomically(path: &std::path::Path, text: &str) -> Result<(), Error> {
    let tmp = path.with_file_name(format!(
        "{}.tmp-{}",
        path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        std::process::id()
    ));
    let io =
        |e: std::io::Error| Error::Param(crate::params::ParamError::new("csv", format!("{}: {e}", path.display())));
    std::fs::write(&tmp, text).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

fn print_trial(vessel: &str, req: &crate::trial::TrialRequest, report: &crate::trial::TrialReport) {
    use crate::trial::TrialReport as R;
    let show = |label: &str, v: Option<f64>, unit: &str| match v {
        Some(x) => out!("  {label:<26} {x:.6} {unit}"),
        None => out!("  {label:<26} not reached"),
    };
    out!("vesselsim trial {}: {vessel} ({}, dt {} s)", req.kind, req.base.config.method, req.base.config.dt);
    match report {
        R::Turn(t) => {
            let m = &t.metrics;
            show("rudder", Some(t.rudder_deg), "deg");
            show("advance", m.advance, "m");
            show("transfer", m.transfer, "m");
            show("tactical diameter", m.tactical_diameter, "m");
            show("t90", m.t90, "s");
            show("t180", m.t180, "s");
            match &m.unsteady {
                None => {
                    show("steady diameter", m.steady_diameter, "m");
                    show("speed ratio U_ss/U0", m.speed_ratio, "");
                    show("steady yaw rate", m.r_ss_deg_s, "deg/s");
                    show("drift angle", m.drift_angle_deg, "deg");
                }
                Some(why) => out!("  {:<26} not reached: {why}", "steady turn"),
            }
        }
        R::ZigZag(z) => {
            let m = &z.metrics;
            out!("  {:<26} {}/{} deg", "zig-zag", z.rudder_deg, z.switch_deg);
            let ex: Vec<String> = m.executes.iter().map(|t| format!("{t:.1}")).collect();
            out!("  {:<26} {} s", "executes", ex.join(", "));
            show("first overshoot", m.first_overshoot_deg, "deg");
            show("second overshoot", m.second_overshoot_deg, "deg");
            show("initial turning time", m.initial_turning_time, "s");
            show("distance to switch", m.distance_to_switch, "m");
            show("period", m.period, "s");
            if let Some(n) = &z.nomoto {
                show("Nomoto K (fitted)", Some(n.k), "1/s");
                show("Nomoto T (fitted)", Some(n.t), "s");
            }
            if let Some(p) = z.norrbin_p {
                show("Norrbin P", Some(p), "");
            }
        }
        R::PullOut(p) => {
            show("rudder returned at", Some(p.release_time), "s");
            show("returned to", Some(p.release_rudder_deg), "deg");
            for (side, v) in [("starboard", &p.starboard), ("port", &p.port)] {
                out!(
                    "  {side:<26} rudder {:>6.2} deg: r at release {:.6}, at end {:.6} deg/s",
                    v.rudder_deg,
                    v.r_release_deg_s,
                    v.r_end_deg_s
                );
            }
            show("residual difference", Some(p.residual_difference_deg_s), "deg/s");
        }
        R::Spiral(s) => {
            show("hold per angle", Some(s.hold), "s");
            out!("  {:>10}  {:>12}  {:>12}", "rudder deg", "r deg/s", "r_dot deg/s2");
            for p in &s.points {
                out!("  {:>10.3}  {:>12.6}  {:>12.2e}", p.rudder_deg, p.r_deg_s, p.r_dot_deg_s2);
            }
        }
        R::Bech(b) => {
            let stride = (b.points.len() / 25).max(1);
            out!("  {:>10}  {:>12}  {:>10}", "r deg/s", "rudder deg", "u m/s");
            for p in b.points.iter().step_by(stride) {
                out!("  {:>10.4}  {:>12.6}  {:>10.4}", p.r_deg_s, p.rudder_deg, p.u);
            }
            if b.folds.is_empty() {
                out!("  {:<26} none: the rudder needed grows monotonically with r (stable)", "folds");
            }
            for f in &b.folds {
                out!("  {:<26} r = {:.4} deg/s at {:.6} deg", "fold", f.r_deg_s, f.rudder_deg);
            }
            show("loop width", b.loop_width_deg, "deg");
            show("loop centre", b.loop_centre_deg, "deg");
        }
        R::Stability(s) => {
            show("surge speed u0", Some(s.u0), "m/s");
            let a = &s.a;
            out!("  {:<26} [[{:.6e}, {:.6e}], [{:.6e}, {:.6e}]]", "A (sway-yaw)", a[0][0], a[0][1], a[1][0], a[1][1]);
            out!("  {:<26} [{:.6e}, {:.6e}] per rad", "b", s.b[0], s.b[1]);
            for (i, e) in s.eigenvalues.iter().enumerate() {
                out!("  {:<26} {:.6e} {:+.6e}i 1/s", format!("eigenvalue {}", i + 1), e.0, e.1);
            }
            out!("  {:<26} {}", "straight-line stable", s.stable);
            show("Nomoto K", Some(s.k), "1/s");
            show("Nomoto T1", s.t1, "s");
            show("Nomoto T2", s.t2, "s");
            show("Nomoto T3", Some(s.t3), "s");
        }
        R::Stop(s) => {
            let m = &s.metrics;
            show("stop criterion u <=", Some(m.u_stop), "m/s");
            if m.time_to_stop.is_none() {
                out!(
                    "  {:<26} not reached: u = {:.4} m/s after {} s (a longer --duration, or a higher --u-stop)",
                    "stop",
                    m.u_end,
                    m.duration
                );
            }
            show("time to stop", m.time_to_stop, "s");
            show("track reach", m.track_reach, "m");
            if let Some(l) = s.track_reach_lengths {
                show("track reach / L", l, "");
            }
            show("head reach", m.head_reach, "m");
            show("lateral deviation", m.lateral_deviation, "m");
        }
        R::Imo(r) => {
            out!("  {:<26} L = {:.2} m, V = {:.4} m/s", "ship", r.length, r.speed);
            for c in &r.criteria {
                out!(
                    "  {:<62} {:>10.3} <= {:>10.3} {:<3}  {}",
                    c.name,
                    c.value,
                    c.limit,
                    c.unit,
                    if c.pass { "pass" } else { "FAIL" }
                );
            }
            for n in &r.not_assessed {
                out!("  {:<62} {:>10} {:>17}  n/a: {}", n.criterion, "-", "", n.reason);
            }
        }
    }
}

fn run_cli(
    sc: &Scenario,
    out: Option<PathBuf>,
    threads: Option<usize>,
    seed: Option<u64>,
    sel: Selection,
    force: bool,
    quiet: bool,
) -> Result<RunSummary, Error> {
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        // a second handler (e.g. when called twice in one process) cannot be installed: ignore
        let _ = ctrlc::set_handler(move || c.store(true, Ordering::Relaxed));
    }
    let vessels_total = sc.rows();
    let tty = std::io::stderr().is_terminal();
    let bar = if quiet || !tty {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(sc.steps());
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps, eta {eta} ({msg})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(format!("{vessels_total} vessels"));
        b
    };
    // not on a terminal (a log file, a batch job): one line on stderr every few seconds, and at the end
    let mut last_line: Option<std::time::Instant> = None;
    let mut progress = |p: &Progress| {
        if quiet {
            return;
        }
        if tty {
            bar.set_position(p.steps);
            bar.set_message(format!("{:.3e} vessel-steps/s, {} diverged", p.vessel_steps_per_s(), p.diverged));
        } else if p.steps == p.total || last_line.is_none_or(|t| t.elapsed().as_secs_f64() >= PROGRESS_LINE_EVERY_S) {
            last_line = Some(std::time::Instant::now());
            eprintln!("{}", progress_line(p));
        }
    };
    let target =
        if sel.no_record { None } else { out.clone().or_else(|| sc.record.as_ref().and_then(|r| r.path.clone())) };
    let result = run_scenario(
        sc,
        RunOptions {
            out,
            overwrite: force,
            threads,
            seed,
            results: sel.results,
            only: sel.only,
            shard: sel.shard,
            no_record: sel.no_record,
            progress: Some(&mut progress),
            cancel: Some(&cancel),
        },
    );
    bar.finish_and_clear();
    if let (Err(Error::Core(vesselsim_core::error::CoreError::Interrupted)), Some(p)) = (&result, &target) {
        if p.exists() {
            eprintln!(
                "vesselsim: partial log kept in {} (its `vesselsim.stopped` metadata says where the run stopped)",
                p.display()
            );
        }
    }
    result
}

/// Seconds between progress lines when stderr is not a terminal.
const PROGRESS_LINE_EVERY_S: f64 = 5.0;

/// A progress line for logs: `vesselsim: 1200/6000 steps (20.0 %), 3.10e6 vessel-steps/s, eta 42 s,
/// 0 diverged`.
fn progress_line(p: &Progress) -> String {
    let pct = 100.0 * p.steps as f64 / p.total.max(1) as f64;
    let eta = match p.eta_s() {
        Some(s) => format!("{s:.0} s"),
        None => "?".into(),
    };
    format!(
        "vesselsim: {}/{} steps ({pct:.1} %), {:.3e} vessel-steps/s, eta {eta}, {} diverged",
        p.steps,
        p.total,
        p.vessel_steps_per_s(),
        p.diverged
    )
}

/// Which rows of a campaign to run and where their table goes.
struct Selection {
    results: Option<PathBuf>,
    only: Option<Vec<usize>>,
    shard: Option<(usize, usize)>,
    no_record: bool,
}

/// `K/N` with 1 <= K <= N.
fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("'{s}': give K/N, e.g. 2/8"))?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| format!("'{s}': K must be a whole number"))?,
        n.trim().parse().map_err(|_| format!("'{s}': N must be a whole number"))?,
    );
    if k == 0 || k > n {
        return Err(format!("'{s}': need 1 <= K <= N"));
    }
    Ok((k, n))
}

fn print_summary(sc: &Scenario, s: &RunSummary) {
    out!("vesselsim run: {}", sc.origin);
    out!("  vessels      {}", s.vessels);
    out!("  steps        {} ({} s at dt {} s, {})", s.steps, s.t_end, sc.dt, sc.method);
    out!("  wall time    {:.3} s", s.wall_s);
    out!("  throughput   {:.3e} vessel-steps/s", s.vessel_steps_per_s);
    out!("  diverged     {}", s.diverged.len());
    for d in s.diverged.iter().take(10) {
        out!("    {}[{}] at t = {} s: {}", d.fleet, d.index, d.t, d.reason);
    }
    match &s.output {
        Some(o) => out!("  output       {} ({} messages)", o, s.messages),
        None => out!("  output       none (give -o OUT.mcap or [record] path to record)"),
    }
    if let Some(r) = &s.results {
        out!("  results      {r}");
    }
    if let Some(st) = &s.statistics {
        if !st.metrics.is_empty() {
            out!(
                "  metrics      {:<22} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
                "",
                "mean",
                "std",
                "p5",
                "p50",
                "p95",
                "p99"
            );
            for m in &st.metrics {
                let unit = if m.unit.is_empty() { String::new() } else { format!(" [{}]", m.unit) };
                out!(
                    "    {:<33} {:>11.4} {:>11.4} {:>11.4} {:>11.4} {:>11.4} {:>11.4}",
                    format!("{}{unit}", m.name),
                    m.mean,
                    m.std,
                    m.p5,
                    m.p50,
                    m.p95,
                    m.p99
                );
            }
        }
        for c in &st.criteria {
            out!(
                "  criterion    {:<22} failed {}/{}: P(fail) = {:.4}, 95% CI [{:.4}, {:.4}]",
                c.name,
                c.failures,
                c.n,
                c.probability,
                c.ci95[0],
                c.ci95[1]
            );
        }
    }
}

fn list(json: bool) {
    let cat = registry::catalogue();
    if json {
        out!("{}", serde_json::to_string_pretty(&cat).unwrap_or_default());
        return;
    }
    out!("Models:");
    for m in registry::MODELS {
        let Ok(f) = registry::model(m.name, &ParamMap::new()) else {
            continue;
        };
        let info = f.info();
        out!("  {} — {}", info.name, info.description);
        out!("    states:");
        for s in &info.states {
            out!("      {:<8} [{}] {}", s.name, s.unit, s.description);
        }
        out!("    inputs:");
        for s in &info.inputs {
            let lim = s.limits.map(|[a, b]| format!(", limits [{a:.6}, {b:.6}]")).unwrap_or_default();
            out!("      {:<8} [{}] {}{}", s.name, s.unit, s.description, lim);
        }
        out!("    params:");
        for p in (m.defaults)() {
            out!(
                "      {:<8} [{}] {} ({}, {})",
                p.decl.name,
                p.decl.unit,
                p.decl.description,
                param_default(&p),
                vesselsim_core::params::format_range(p.decl.range)
            );
        }
    }
    out!("Controllers:");
    for c in registry::CONTROLLERS {
        out!("  {} — {}", c.name, c.description);
        for p in c.params {
            let d = p.default.map(|d| format!("default {d}")).unwrap_or_else(|| "no default".into());
            out!("      {:<17} [{}] {} ({d}, range {:?})", p.name, p.unit, p.description, p.range);
        }
    }
    out!("Disturbances:");
    for c in registry::DISTURBANCES {
        out!("  {} — {}", c.name, c.description);
        for p in c.params {
            let d = p.default.map(|d| format!("default {d}")).unwrap_or_else(|| "required".into());
            out!("      {:<17} [{}] {} ({d}, range {:?})", p.name, p.unit, p.description, p.range);
        }
    }
}

/// "default v", "default 6x6 [...]" or "unset" for a parameter's default.
fn param_default(p: &vesselsim_core::params::ParamEntry) -> String {
    use vesselsim_core::params::{ParamKind, ParamShape};
    if p.value.iter().all(|v| v.is_nan()) {
        return "unset by default".into();
    }
    let num = |v: f64| match p.decl.kind {
        ParamKind::Flag => {
            if v != 0.0 {
                "1".to_string()
            } else {
                "0".to_string()
            }
        }
        _ => format!("{v}"),
    };
    match p.decl.shape {
        ParamShape::Scalar => format!("default {}", num(p.value[0])),
        shape => {
            let v: Vec<String> = p.value.iter().map(|v| num(*v)).collect();
            format!("{} default [{}]", shape.describe(), v.join(", "))
        }
    }
}

fn print_bench(r: &BenchResult, json: bool) {
    if json {
        out!("{}", serde_json::to_string(r).unwrap_or_default());
    } else {
        let with =
            if r.disturbances.is_empty() { String::new() } else { format!(" with {}", r.disturbances.join(", ")) };
        out!(
            "{} x {} steps of {}{}{} ({}, dt {} s) on {} thread(s), simd {}, {}: {:.3} s, {:.4e} vessel-steps/s, {:.1} ns per vessel-step",
            r.vessels,
            r.steps,
            r.vessel,
            if r.per_vessel { " (per-vessel models)" } else { "" },
            with,
            r.integrator,
            r.dt,
            r.threads,
            r.simd,
            if r.lanes { "vessels in lanes" } else { "vessel by vessel" },
            r.wall_s,
            r.vessel_steps_per_s,
            r.ns_per_vessel_step
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_progress_line_says_rate_eta_and_divergence() {
        let p = Progress { steps: 1500, total: 6000, vessels: 1000, diverged: 3, elapsed_s: 2.0 };
        assert_eq!(
            progress_line(&p),
            "vesselsim: 1500/6000 steps (25.0 %), 7.500e5 vessel-steps/s, eta 6 s, 3 diverged"
        );
        let start = Progress { steps: 0, ..p };
        assert!(progress_line(&start).contains("eta ?"));
    }
}
