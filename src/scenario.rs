//! Scenario files (TOML): what to simulate, validated with errors that name the file, line and key.
//!
//! ```toml
//! [simulation]
//! dt = 0.1              # s, fixed step
//! duration = 600.0      # s
//! integrator = "rk4"    # euler | ab2 | heun | rk4
//! seed = 1              # per-vessel RNG streams derive from (seed, vessel index)
//! threads = 2           # optional; default: RAYON_NUM_THREADS or all cores
//!
//! [[fleet]]
//! vessel = "mariner"
//! count = 100
//! params = { u0 = 7.7175 }                 # model parameters
//! initial = { psi_deg = 0.0 }              # state overrides by name (`<name>_deg` for angles)
//! disperse = { psi_deg = 90.0 }            # uniform ± spread per vessel, from the seed
//! controller = { type = "heading_pid", heading_deg = 45.0, omega_n = 0.05, zeta = 1.0 }
//! disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]
//!
//! [record]
//! path = "out.mcap"   # optional; the CLI's -o wins
//! every = 10          # record every 10th step
//! ```

use crate::error::{Error, Result};
use crate::params::{ParamError, ParamMap, ParamValue, DEG};
use crate::registry;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use serde::Deserialize;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;
use vesselsim_core::fleet::{AnyFleet, StepConfig};
use vesselsim_core::integrator::Method;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileToml {
    simulation: Spanned<SimulationToml>,
    #[serde(default)]
    fleet: Vec<Spanned<FleetToml>>,
    record: Option<Spanned<RecordToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulationToml {
    dt: Spanned<f64>,
    duration: Spanned<f64>,
    integrator: Option<Spanned<String>>,
    seed: Option<Spanned<i64>>,
    threads: Option<Spanned<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FleetToml {
    name: Option<Spanned<String>>,
    vessel: Spanned<String>,
    count: Option<Spanned<i64>>,
    params: Option<Spanned<toml::Table>>,
    initial: Option<Spanned<toml::Table>>,
    disperse: Option<Spanned<toml::Table>>,
    controller: Option<Spanned<toml::Table>>,
    #[serde(default)]
    disturbances: Vec<Spanned<toml::Table>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RecordToml {
    path: Option<Spanned<String>>,
    every: Option<Spanned<i64>>,
}

/// A `[[fleet]]` entry, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct FleetSpec {
    /// Topic prefix in logs (default: the vessel name, made unique).
    pub name: String,
    /// Registry model name.
    pub vessel: String,
    /// Number of vessels.
    pub count: usize,
    /// Model parameters.
    pub params: ParamMap,
    /// State overrides: (state index, value in SI).
    pub initial: Vec<(usize, f64)>,
    /// Uniform dispersion: (state index, ± half-width in SI).
    pub disperse: Vec<(usize, f64)>,
    /// Controller kind and parameters.
    pub controller: Option<(String, ParamMap)>,
    /// Disturbances: kind and parameters.
    pub disturbances: Vec<(String, ParamMap)>,
}

/// Where and how often to record.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordSpec {
    /// Output path, if given in the file.
    pub path: Option<PathBuf>,
    /// Record every `every` steps (≥ 1).
    pub every: u64,
}

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Where it came from (file name, `<dict>`, `<demo>`).
    pub origin: String,
    /// The TOML text (stored in logs).
    pub source: String,
    /// Step (s).
    pub dt: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Integrator.
    pub method: Method,
    /// Seed.
    pub seed: u64,
    /// Worker threads (None: rayon's default, `RAYON_NUM_THREADS` or all cores).
    pub threads: Option<usize>,
    /// Fleet groups.
    pub fleets: Vec<FleetSpec>,
    /// Recording, if requested.
    pub record: Option<RecordSpec>,
}

/// The built-in demo: 100 Mariners with initial headings dispersed ±90 deg, a heading autopilot
/// to 45 deg and a 0.5 m/s current towards the east, for 600 s.
pub const DEMO_SCENARIO: &str = r#"# vesselsim built-in demo
[simulation]
dt = 0.1
duration = 600.0
integrator = "rk4"
seed = 1

[[fleet]]
vessel = "mariner"
count = 100
disperse = { psi_deg = 90.0, y = 2000.0, x = 2000.0 }
controller = { type = "heading_pid", heading_deg = 45.0, omega_n = 0.05, zeta = 1.0 }
disturbances = [ { type = "current", speed = 0.5, direction_deg = 90.0 } ]

[record]
every = 10
"#;

/// Largest fleet a scenario may ask for.
pub const MAX_VESSELS: i64 = 10_000_000;

struct Ctx<'a> {
    file: &'a str,
    src: &'a str,
}

impl Ctx<'_> {
    fn line_of(&self, offset: usize) -> usize {
        self.src[..offset.min(self.src.len())].matches('\n').count() + 1
    }

    fn err(&self, span: Range<usize>, key: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Scenario {
            file: self.file.into(),
            line: Some(self.line_of(span.start)),
            key: key.into(),
            message: message.into(),
        }
    }

    /// The line of `key` inside a table spanning `span` (the table's line if not found).
    fn key_line(&self, span: &Range<usize>, key: &str) -> usize {
        let end = span.end.min(self.src.len());
        let text = &self.src[span.start.min(end)..end];
        let mut offset = 0;
        for piece in text.split_inclusive('\n') {
            let mut rest = piece;
            while let Some(pos) = rest.find(key) {
                let before = rest[..pos].chars().last();
                let after = rest[pos + key.len()..].trim_start();
                let starts = before.is_none_or(|c| c == '{' || c == ',' || c.is_whitespace());
                if starts && after.starts_with('=') {
                    return self.line_of(span.start + offset);
                }
                rest = &rest[pos + key.len()..];
            }
            offset += piece.len();
        }
        self.line_of(span.start)
    }

    fn param_err(&self, span: &Range<usize>, prefix: &str, e: ParamError) -> Error {
        Error::Scenario {
            file: self.file.into(),
            line: Some(self.key_line(span, &e.key)),
            key: format!("{prefix}.{}", e.key),
            message: e.message,
        }
    }

    fn table_to_params(&self, t: &Spanned<toml::Table>, prefix: &str, skip: &[&str]) -> Result<ParamMap> {
        let span = t.span();
        let mut out = ParamMap::new();
        for (k, v) in t.get_ref() {
            if skip.contains(&k.as_str()) {
                continue;
            }
            let value = match v {
                toml::Value::Float(f) => ParamValue::Number(*f),
                toml::Value::Integer(i) => ParamValue::Number(*i as f64),
                toml::Value::Boolean(b) => ParamValue::Bool(*b),
                toml::Value::String(s) => ParamValue::Text(s.clone()),
                toml::Value::Array(a) => {
                    let mut nums = Vec::with_capacity(a.len());
                    for x in a {
                        match x {
                            toml::Value::Float(f) => nums.push(*f),
                            toml::Value::Integer(i) => nums.push(*i as f64),
                            _ => {
                                return Err(self.param_err(
                                    &span,
                                    prefix,
                                    ParamError::new(k.clone(), "expected a list of numbers"),
                                ))
                            }
                        }
                    }
                    ParamValue::List(nums)
                }
                other => {
                    return Err(self.param_err(
                        &span,
                        prefix,
                        ParamError::new(k.clone(), format!("unsupported value type {}", other.type_str())),
                    ))
                }
            };
            out.insert(k.clone(), value);
        }
        Ok(out)
    }
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario {
            file: path.display().to_string(),
            line: None,
            key: "-".into(),
            message: format!("cannot read: {e}"),
        })?;
        Scenario::from_toml_str(&text, &path.display().to_string())
    }

    /// The built-in demo scenario.
    pub fn demo() -> Scenario {
        Scenario::from_toml_str(DEMO_SCENARIO, "<demo>").expect("the demo scenario is valid")
    }

    /// Parse and validate TOML text; `origin` names it in errors.
    pub fn from_toml_str(src: &str, origin: &str) -> Result<Scenario> {
        let ctx = Ctx { file: origin, src };
        let file: FileToml = toml::from_str(src).map_err(|e| {
            let line = e.span().map(|s| ctx.line_of(s.start));
            Error::Scenario { file: origin.into(), line, key: "-".into(), message: e.message().to_string() }
        })?;
        let sim = file.simulation.get_ref();
        let dt = *sim.dt.get_ref();
        if !(dt > 0.0 && dt <= 10.0) {
            return Err(ctx.err(sim.dt.span(), "simulation.dt", format!("value {dt} out of range (0, 10] s")));
        }
        let duration = *sim.duration.get_ref();
        if !(duration >= dt && duration <= 1e8) {
            return Err(ctx.err(
                sim.duration.span(),
                "simulation.duration",
                format!("value {duration} out of range [dt = {dt}, 1e8] s"),
            ));
        }
        let steps = duration / dt;
        if (steps - steps.round()).abs() > 1e-6 * steps.max(1.0) {
            return Err(ctx.err(
                sim.duration.span(),
                "simulation.duration",
                format!("value {duration} is not a whole number of steps of dt = {dt} s"),
            ));
        }
        let method = match &sim.integrator {
            None => Method::Rk4,
            Some(s) => s.get_ref().parse::<Method>().map_err(|m| ctx.err(s.span(), "simulation.integrator", m))?,
        };
        let seed = match &sim.seed {
            None => 0,
            Some(s) if *s.get_ref() >= 0 => *s.get_ref() as u64,
            Some(s) => return Err(ctx.err(s.span(), "simulation.seed", format!("value {} must be >= 0", s.get_ref()))),
        };
        let threads = match &sim.threads {
            None => None,
            Some(s) if (1..=1024).contains(s.get_ref()) => Some(*s.get_ref() as usize),
            Some(s) => {
                return Err(ctx.err(
                    s.span(),
                    "simulation.threads",
                    format!("value {} out of range [1, 1024]", s.get_ref()),
                ))
            }
        };
        if file.fleet.is_empty() {
            return Err(Error::Scenario {
                file: origin.into(),
                line: None,
                key: "fleet".into(),
                message: "at least one [[fleet]] is required".into(),
            });
        }
        let mut fleets = Vec::with_capacity(file.fleet.len());
        for (g, f) in file.fleet.iter().enumerate() {
            fleets.push(parse_fleet(&ctx, g, f, &fleets)?);
        }
        let record = match &file.record {
            None => None,
            Some(r) => {
                let r = r.get_ref();
                let every = match &r.every {
                    None => 1,
                    Some(e) if *e.get_ref() >= 1 => *e.get_ref() as u64,
                    Some(e) => {
                        return Err(ctx.err(e.span(), "record.every", format!("value {} must be >= 1", e.get_ref())))
                    }
                };
                let path = match &r.path {
                    None => None,
                    Some(p) if !p.get_ref().trim().is_empty() => Some(PathBuf::from(p.get_ref())),
                    Some(p) => return Err(ctx.err(p.span(), "record.path", "must not be empty")),
                };
                Some(RecordSpec { path, every })
            }
        };
        Ok(Scenario { origin: origin.into(), source: src.into(), dt, duration, method, seed, threads, fleets, record })
    }

    /// Number of steps, duration / dt.
    pub fn steps(&self) -> u64 {
        (self.duration / self.dt).round() as u64
    }

    /// Total number of vessels.
    pub fn vessels(&self) -> usize {
        self.fleets.iter().map(|f| f.count).sum()
    }

    /// Build every fleet group, with initial states, dispersion, controllers and disturbances.
    pub fn build(&self) -> Result<Vec<Box<dyn AnyFleet>>> {
        let config = StepConfig { dt: self.dt, method: self.method };
        let mut out = Vec::with_capacity(self.fleets.len());
        for (g, spec) in self.fleets.iter().enumerate() {
            out.push(build_fleet(spec, g, config, self.seed, self.threads)?);
        }
        Ok(out)
    }
}

/// The dispersion stream of vessel `index` in group `group` (separate from the fleet's streams).
fn dispersion_rng(seed: u64, group: usize, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5EED_D15E_u64.rotate_left(17));
    rng.set_stream(((group as u64) << 40) | index as u64);
    rng
}

/// Uniform in [−1, 1).
fn symmetric_unit(rng: &mut ChaCha8Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)) * 2.0 - 1.0
}

/// Build one fleet group from its spec.
pub fn build_fleet(
    spec: &FleetSpec,
    group: usize,
    config: StepConfig,
    seed: u64,
    threads: Option<usize>,
) -> Result<Box<dyn AnyFleet>> {
    let factory = registry::model(&spec.vessel, &spec.params)?;
    let info = factory.info();
    // group g's fleet streams: seed offset by the group so groups are independent
    let mut fleet = factory.fleet(spec.count, config, seed.wrapping_add(group as u64))?;
    fleet.set_threads(threads)?;
    let nx = fleet.nx();
    let mut x = vec![0.0; spec.count * nx];
    fleet.states_into(&mut x)?;
    for i in 0..spec.count {
        let row = &mut x[i * nx..(i + 1) * nx];
        for &(k, v) in &spec.initial {
            row[k] = v;
        }
        let mut rng = dispersion_rng(seed, group, i);
        for &(k, w) in &spec.disperse {
            row[k] += w * symmetric_unit(&mut rng);
        }
    }
    fleet.set_states(&x)?;
    for i in 0..spec.count {
        if let Some((kind, p)) = &spec.controller {
            fleet.set_controller(i, Some(registry::controller(kind, p, &info)?))?;
        }
        for (kind, p) in &spec.disturbances {
            fleet.add_disturbance(i, registry::disturbance(kind, p)?)?;
        }
    }
    Ok(fleet)
}

fn state_overrides(
    ctx: &Ctx,
    t: &Spanned<toml::Table>,
    prefix: &str,
    info: &vesselsim_core::vessel::VesselInfo,
) -> Result<Vec<(usize, f64)>> {
    let p = ctx.table_to_params(t, prefix, &[])?;
    let mut out = Vec::new();
    for (k, v) in &p {
        let (name, scale) = match k.strip_suffix("_deg") {
            Some(base) if info.states.iter().any(|s| s.name == base && s.unit == "rad") => (base, DEG),
            _ => (k.as_str(), 1.0),
        };
        let Some(idx) = info.states.iter().position(|s| s.name == name) else {
            let mut names: Vec<String> = info.states.iter().map(|s| s.name.to_string()).collect();
            names.extend(info.states.iter().filter(|s| s.unit == "rad").map(|s| format!("{}_deg", s.name)));
            return Err(ctx.param_err(
                &t.span(),
                prefix,
                ParamError::new(k.clone(), format!("unknown state; allowed: {}", names.join(", "))),
            ));
        };
        match v {
            ParamValue::Number(x) if x.is_finite() && x.abs() <= 1e12 => out.push((idx, x * scale)),
            other => {
                return Err(ctx.param_err(
                    &t.span(),
                    prefix,
                    ParamError::new(k.clone(), format!("expected a finite number, found {other:?}")),
                ))
            }
        }
    }
    Ok(out)
}

fn parse_fleet(ctx: &Ctx, g: usize, f: &Spanned<FleetToml>, previous: &[FleetSpec]) -> Result<FleetSpec> {
    let prefix = format!("fleet[{g}]");
    let fl = f.get_ref();
    let vessel = fl.vessel.get_ref().clone();
    let params = match &fl.params {
        None => ParamMap::new(),
        Some(t) => ctx.table_to_params(t, &format!("{prefix}.params"), &[])?,
    };
    let factory = registry::model(&vessel, &params).map_err(|e| match e.key.as_str() {
        "vessel" => ctx.err(fl.vessel.span(), format!("{prefix}.vessel"), e.message),
        _ => ctx.param_err(&fl.params.as_ref().map(|p| p.span()).unwrap_or(f.span()), &format!("{prefix}.params"), e),
    })?;
    let info = factory.info();
    let count = match &fl.count {
        None => 1,
        Some(c) if (1..=MAX_VESSELS).contains(c.get_ref()) => *c.get_ref() as usize,
        Some(c) => {
            return Err(ctx.err(
                c.span(),
                format!("{prefix}.count"),
                format!("value {} out of range [1, {MAX_VESSELS}]", c.get_ref()),
            ))
        }
    };
    let name = match &fl.name {
        Some(n) => {
            let s = n.get_ref();
            if s.is_empty() || !s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return Err(ctx.err(
                    n.span(),
                    format!("{prefix}.name"),
                    "must be non-empty, letters, digits, '_' or '-'",
                ));
            }
            if previous.iter().any(|p| &p.name == s) {
                return Err(ctx.err(n.span(), format!("{prefix}.name"), format!("'{s}' is used by another fleet")));
            }
            s.clone()
        }
        None => {
            let mut s = vessel.clone();
            let mut k = 1;
            while previous.iter().any(|p| p.name == s) {
                s = format!("{vessel}{k}");
                k += 1;
            }
            s
        }
    };
    let initial = match &fl.initial {
        None => vec![],
        Some(t) => state_overrides(ctx, t, &format!("{prefix}.initial"), &info)?,
    };
    if let Some(t) = &fl.initial {
        // the overridden initial state must be inside the model's domain
        let mut probe = factory.fleet(1, StepConfig::default(), 0)?;
        let mut x = vec![0.0; probe.nx()];
        probe.states_into(&mut x)?;
        for &(k, v) in &initial {
            x[k] = v;
        }
        probe.set_states(&x).map_err(|e| ctx.err(t.span(), format!("{prefix}.initial"), e.to_string()))?;
    }
    let disperse = match &fl.disperse {
        None => vec![],
        Some(t) => {
            let d = state_overrides(ctx, t, &format!("{prefix}.disperse"), &info)?;
            if let Some((k, w)) = d.iter().find(|(_, w)| *w < 0.0) {
                let key = info.states[*k].name;
                return Err(ctx.param_err(
                    &t.span(),
                    &format!("{prefix}.disperse"),
                    ParamError::new(key, format!("half-width {w} must be >= 0")),
                ));
            }
            d
        }
    };
    let typed = |t: &Spanned<toml::Table>, what: &str| -> Result<(String, ParamMap)> {
        let kind = match t.get_ref().get("type") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(_) => return Err(ctx.param_err(&t.span(), what, ParamError::new("type", "expected a string"))),
            None => return Err(ctx.err(t.span(), format!("{what}.type"), "required key is missing")),
        };
        Ok((kind, ctx.table_to_params(t, what, &["type"])?))
    };
    let controller = match &fl.controller {
        None => None,
        Some(t) => {
            let what = format!("{prefix}.controller");
            let (kind, p) = typed(t, &what)?;
            registry::controller(&kind, &p, &info).map_err(|e| ctx.param_err(&t.span(), &what, e))?;
            Some((kind, p))
        }
    };
    let mut disturbances = Vec::new();
    for (j, t) in fl.disturbances.iter().enumerate() {
        let what = format!("{prefix}.disturbances[{j}]");
        let (kind, p) = typed(t, &what)?;
        registry::disturbance(&kind, &p).map_err(|e| ctx.param_err(&t.span(), &what, e))?;
        disturbances.push((kind, p));
    }
    Ok(FleetSpec { name, vessel, count, params, initial, disperse, controller, disturbances })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_of(src: &str) -> String {
        Scenario::from_toml_str(src, "s.toml").unwrap_err().to_string()
    }

    const HEAD: &str = "[simulation]\ndt = 0.1\nduration = 10.0\n";

    #[test]
    fn demo_parses() {
        let s = Scenario::demo();
        assert_eq!(s.vessels(), 100);
        assert_eq!(s.steps(), 6000);
        assert_eq!(s.record.as_ref().unwrap().every, 10);
    }

    #[test]
    fn unknown_key_names_key_and_line() {
        let e = err_of("[simulation]\ndt = 0.1\nduration = 10.0\nbogus = 3\n[[fleet]]\nvessel = \"mariner\"\n");
        assert!(e.starts_with("s.toml:4:"), "{e}");
        assert!(e.contains("bogus"), "{e}");
    }

    #[test]
    fn wrong_type_names_line() {
        let e = err_of("[simulation]\ndt = \"fast\"\nduration = 10.0\n[[fleet]]\nvessel = \"mariner\"\n");
        assert!(e.starts_with("s.toml:2:"), "{e}");
    }

    #[test]
    fn out_of_range_values() {
        let e = err_of("[simulation]\ndt = -0.1\nduration = 10.0\n[[fleet]]\nvessel = \"mariner\"\n");
        assert!(e.contains("s.toml:2: simulation.dt") && e.contains("out of range"), "{e}");
        let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ncount = 0\n"));
        assert!(e.contains("s.toml:6: fleet[0].count"), "{e}");
        let e = err_of(&format!(
            "{HEAD}[[fleet]]\nvessel = \"mariner\"\ncontroller = {{ type = \"heading_pid\", omega_n = 50.0 }}\n"
        ));
        assert!(e.contains("s.toml:6: fleet[0].controller.omega_n") && e.contains("out of range"), "{e}");
        let e = err_of(&format!(
            "{HEAD}[[fleet]]\nvessel = \"mariner\"\n\n[[fleet.disturbances]]\ntype = \"current\"\nspeed = -2\n"
        ));
        assert!(e.contains("s.toml:9: fleet[0].disturbances[0].speed"), "{e}");
        let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"submarine\"\n"));
        assert!(e.contains("s.toml:5: fleet[0].vessel") && e.contains("allowed: mariner, "), "{e}");
        let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ninitial = {{ speed = 3 }}\n"));
        assert!(e.contains("fleet[0].initial.speed") && e.contains("allowed: u, v"), "{e}");
        let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\n[simulation.x]\n"));
        assert!(e.starts_with("s.toml:"), "{e}");
        let e = err_of("[simulation]\ndt = 0.1\nduration = 10.05\n[[fleet]]\nvessel = \"mariner\"\n");
        assert!(e.contains("not a whole number of steps"), "{e}");
        let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\nparams = {{ u0 = 99 }}\n"));
        assert!(e.contains("s.toml:6: fleet[0].params.u0"), "{e}");
        let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ninitial = {{ u = 0.0 }}\n"));
        assert!(e.contains("U = 0"), "{e}");
    }

    #[test]
    fn a_user_defined_rigid_body_from_a_scenario() {
        let src = format!(
            "{HEAD}[[fleet]]\nvessel = \"rigid_body\"\ncount = 2\n\
             controller = {{ type = \"constant\", u = [20.0, 0, 0, 0, 0, 0] }}\n\
             [fleet.params]\nmass = 50.0\ninertia = [2.0, 5.0, 5.0]\nr_g = [0.0, 0.0, 0.05]\n\
             added_mass = [2, 30, 30, 0.2, 3, 3]\ndamping_linear = [5, 20, 20, 1, 5, 5]\n\
             damping_quadratic = [1, 10, 10, 0.1, 1, 1]\n"
        );
        let s = Scenario::from_toml_str(&src, "s.toml").unwrap();
        let mut f = s.build().unwrap();
        f[0].step(100);
        let mut x = vec![0.0; 24];
        f[0].states_into(&mut x).unwrap();
        assert!(x[0] > 0.1 && x[6] > 0.1, "the body moves forward: {x:?}");
        let bad = src.replace("inertia = [2.0, 5.0, 5.0]", "inertia = [2.0, 5.0]");
        let e = Scenario::from_toml_str(&bad, "s.toml").unwrap_err().to_string();
        assert!(e.contains("s.toml:10: fleet[0].params.inertia") && e.contains("expected 3 (diagonal) or 9"), "{e}");
    }

    #[test]
    fn initial_and_dispersion_are_applied_deterministically() {
        let src = format!("{HEAD}seed = 7\n[[fleet]]\nvessel = \"mariner\"\ncount = 5\ninitial = {{ psi_deg = 10.0, u = 5.0 }}\ndisperse = {{ psi_deg = 5.0 }}\n");
        let s = Scenario::from_toml_str(&src, "s.toml").unwrap();
        let build = || {
            let f = s.build().unwrap();
            let mut x = vec![0.0; 5 * 7];
            f[0].states_into(&mut x).unwrap();
            x
        };
        let a = build();
        assert_eq!(a, build());
        for i in 0..5 {
            assert_eq!(a[i * 7], 5.0);
            let psi = a[i * 7 + 5] / DEG;
            assert!((psi - 10.0).abs() <= 5.0, "{psi}");
        }
        assert_ne!(a[5], a[12]);
    }
}
