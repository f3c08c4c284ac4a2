//! The `vesselsim` command line: `list`, `run`, `bench`.

use crate::error::Error;
use crate::params::ParamMap;
use crate::registry;
use crate::run::{run_scenario, RunOptions, RunSummary};
use crate::scenario::Scenario;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use vesselsim_core::fleet::StepConfig;
use vesselsim_core::integrator::Method;

/// Default output of the built-in demo.
pub const DEMO_OUTPUT: &str = "vesselsim-demo.mcap";

#[derive(Parser, Debug)]
#[command(name = "vesselsim", version, about = "Guidance and control simulation of marine craft (Fossen)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
    /// Measure stepping throughput (vessel-steps per second).
    Bench {
        /// Model name.
        #[arg(long, default_value = "mariner")]
        vessel: String,
        /// Fleet size.
        #[arg(long, default_value_t = 10_000)]
        vessels: usize,
        /// Steps.
        #[arg(long, default_value_t = 1_000)]
        steps: u64,
        /// Worker threads (default: RAYON_NUM_THREADS or all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Integrator.
        #[arg(long, default_value = "rk4")]
        integrator: String,
        /// Step (s).
        #[arg(long, default_value_t = 0.1)]
        dt: f64,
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
        Ok(()) => 0,
        Err(e) => {
            eprintln!("vesselsim: error: {e}");
            match e {
                Error::Core(vesselsim_core::error::CoreError::Interrupted) => 130,
                _ => 1,
            }
        }
    }
}

fn dispatch(cmd: Command) -> Result<(), Error> {
    match cmd {
        Command::List { json } => {
            list(json);
            Ok(())
        }
        Command::Run { scenario, out, threads, seed, force, json, quiet } => {
            let (sc, out) = match scenario {
                Some(path) => (Scenario::from_file(&path)?, out),
                None => (Scenario::demo(), Some(out.unwrap_or_else(|| PathBuf::from(DEMO_OUTPUT)))),
            };
            let summary = run_cli(&sc, out, threads, seed, force, quiet || json)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&summary).unwrap_or_default());
            } else {
                print_summary(&sc, &summary);
            }
            Ok(())
        }
        Command::Bench { vessel, vessels, steps, threads, integrator, dt, json } => {
            bench(&vessel, vessels, steps, threads, &integrator, dt, json)
        }
    }
}

fn run_cli(
    sc: &Scenario,
    out: Option<PathBuf>,
    threads: Option<usize>,
    seed: Option<u64>,
    force: bool,
    quiet: bool,
) -> Result<RunSummary, Error> {
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        // a second handler (e.g. when called twice in one process) cannot be installed: ignore
        let _ = ctrlc::set_handler(move || c.store(true, Ordering::Relaxed));
    }
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(sc.steps());
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps ({per_sec}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    };
    let mut progress = |done: u64, _total: u64| bar.set_position(done);
    let result = run_scenario(
        sc,
        RunOptions { out, overwrite: force, threads, seed, progress: Some(&mut progress), cancel: Some(&cancel) },
    );
    bar.finish_and_clear();
    result
}

fn print_summary(sc: &Scenario, s: &RunSummary) {
    println!("vesselsim run: {}", sc.origin);
    println!("  vessels      {}", s.vessels);
    println!("  steps        {} ({} s at dt {} s, {})", s.steps, s.t_end, sc.dt, sc.method);
    println!("  wall time    {:.3} s", s.wall_s);
    println!("  throughput   {:.3e} vessel-steps/s", s.vessel_steps_per_s);
    println!("  diverged     {}", s.diverged.len());
    for d in s.diverged.iter().take(10) {
        println!("    {}[{}] at t = {} s: {}", d.fleet, d.index, d.t, d.reason);
    }
    match &s.output {
        Some(o) => println!("  output       {} ({} messages)", o, s.messages),
        None => println!("  output       none (give -o OUT.mcap or [record] path to record)"),
    }
}

fn list(json: bool) {
    let cat = registry::catalogue();
    if json {
        println!("{}", serde_json::to_string_pretty(&cat).unwrap_or_default());
        return;
    }
    println!("Models:");
    for m in registry::MODELS {
        let Ok(f) = registry::model(m.name, &ParamMap::new()) else {
            continue;
        };
        let info = f.info();
        println!("  {} — {}", info.name, info.description);
        println!("    states:");
        for s in &info.states {
            println!("      {:<8} [{}] {}", s.name, s.unit, s.description);
        }
        println!("    inputs:");
        for s in &info.inputs {
            let lim = s.limits.map(|[a, b]| format!(", limits [{a:.6}, {b:.6}]")).unwrap_or_default();
            println!("      {:<8} [{}] {}{}", s.name, s.unit, s.description, lim);
        }
        println!("    params:");
        for p in m.params {
            let d = p.default.map(|d| format!("default {d}, ")).unwrap_or_default();
            println!("      {:<8} [{}] {} ({d}range {:?})", p.name, p.unit, p.description, p.range);
        }
    }
    println!("Controllers:");
    for c in registry::CONTROLLERS {
        println!("  {} — {}", c.name, c.description);
        for p in c.params {
            let d = p.default.map(|d| format!("default {d}")).unwrap_or_else(|| "no default".into());
            println!("      {:<17} [{}] {} ({d}, range {:?})", p.name, p.unit, p.description, p.range);
        }
    }
    println!("Disturbances:");
    for c in registry::DISTURBANCES {
        println!("  {} — {}", c.name, c.description);
        for p in c.params {
            let d = p.default.map(|d| format!("default {d}")).unwrap_or_else(|| "required".into());
            println!("      {:<17} [{}] {} ({d}, range {:?})", p.name, p.unit, p.description, p.range);
        }
    }
}

/// Result of a throughput measurement.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchResult {
    /// Model.
    pub vessel: String,
    /// Fleet size.
    pub vessels: usize,
    /// Steps.
    pub steps: u64,
    /// Threads used.
    pub threads: usize,
    /// Integrator.
    pub integrator: String,
    /// Wall time (s).
    pub wall_s: f64,
    /// Throughput.
    pub vessel_steps_per_s: f64,
    /// Inverse throughput (ns).
    pub ns_per_vessel_step: f64,
}

/// Step `vessels` of `vessel` for `steps` steps with a constant 10 deg rudder (no controller,
/// no disturbance) and time it.
pub fn measure(
    vessel: &str,
    vessels: usize,
    steps: u64,
    threads: Option<usize>,
    method: Method,
    dt: f64,
) -> Result<BenchResult, Error> {
    if vessels == 0 || steps == 0 {
        return Err(Error::Param(crate::params::ParamError::new("vessels/steps", "must be >= 1")));
    }
    let factory = registry::model(vessel, &ParamMap::new())?;
    let mut fleet = factory.fleet(vessels, StepConfig { dt, method }, 0)?;
    fleet.set_threads(threads)?;
    let nu = fleet.n_inputs();
    let mut u = vec![0.0; nu];
    if nu > 0 {
        u[0] = 10.0 * crate::params::DEG;
    }
    fleet.set_inputs(&u)?;
    fleet.step(1); // warm-up: thread pool, page faults
    let start = Instant::now();
    fleet.step(steps);
    let wall_s = start.elapsed().as_secs_f64();
    let vs = vessels as f64 * steps as f64;
    let used = threads.unwrap_or_else(rayon::current_num_threads);
    Ok(BenchResult {
        vessel: vessel.into(),
        vessels,
        steps,
        threads: used,
        integrator: method.to_string(),
        wall_s,
        vessel_steps_per_s: vs / wall_s,
        ns_per_vessel_step: wall_s * 1e9 / vs,
    })
}

fn bench(
    vessel: &str,
    vessels: usize,
    steps: u64,
    threads: Option<usize>,
    integrator: &str,
    dt: f64,
    json: bool,
) -> Result<(), Error> {
    let method: Method =
        integrator.parse().map_err(|m: String| Error::Param(crate::params::ParamError::new("integrator", m)))?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::Param(crate::params::ParamError::new("dt", format!("value {dt} must be > 0"))));
    }
    let r = measure(vessel, vessels, steps, threads, method, dt)?;
    if json {
        println!("{}", serde_json::to_string(&r).unwrap_or_default());
    } else {
        println!(
            "{} x {} steps of {} ({}, dt {} s) on {} thread(s): {:.3} s, {:.4e} vessel-steps/s, {:.1} ns per vessel-step",
            r.vessels, r.steps, r.vessel, r.integrator, dt, r.threads, r.wall_s, r.vessel_steps_per_s, r.ns_per_vessel_step
        );
    }
    Ok(())
}
