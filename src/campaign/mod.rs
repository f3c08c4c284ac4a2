//! Monte Carlo campaigns: a scenario with dispersions of anything (`[fleet.disperse]`: initial
//! states, model parameters, controller and disturbance parameters, held commands), a sampling
//! plan (`[campaign]`), streaming per-vessel metrics (`[[metrics]]`), pass/fail criteria over
//! them (`[[criteria]]`) and a results table, one row per vessel (`[results]`).
//!
//! ```toml
//! [fleet.disperse]                       # target.name = distribution
//! "initial.psi_deg" = { uniform = [-5.0, 5.0] }
//! "params.Nr" = { normal_relative = 0.1 }        # value * (1 + N(0, 0.1))
//! "controller.omega_n" = { uniform = [0.03, 0.08] }
//! "disturbances.0.speed" = { normal = [0.5, 0.2], clip = [0.0, 1.5] }
//!
//! [campaign]
//! sampling = "random"                    # random | lhs | sobol | grid
//! # trial = { kind = "turn" }            # or a manoeuvring trial per vessel (see `trials`)
//!
//! [[metrics]]
//! name = "overshoot_deg"
//! signal = "heading_error_deg"
//! reduce = "max"
//!
//! [[criteria]]
//! name = "small_overshoot"
//! expr = "overshoot_deg < 10.0"
//!
//! [results]
//! path = "results.parquet"               # .parquet or .csv
//! ```

pub mod criteria;
pub mod distribution;
pub mod results;
pub mod trials;

pub use criteria::Expr;
pub use distribution::{Distribution, Sampling};

use crate::params::DEG;
use std::path::PathBuf;
use vesselsim_core::metric::{MetricSpec, Reduce, Reference, SignalSource};
use vesselsim_core::vessel::VesselInfo;

/// What a dispersion acts on.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// Initial state element (index), the key's unit × `scale` = SI.
    Initial(usize, f64),
    /// A model parameter or element (SI name), key unit × `scale` = SI.
    Param(String, f64),
    /// A held command (index), key unit × `scale` = SI.
    Input(usize, f64),
    /// A key of the group's controller (as the controller takes it).
    Controller(String),
    /// Key `.1` of the group's disturbance `.0`.
    Disturbance(usize, String),
}

/// One dispersed target of a fleet group.
#[derive(Clone, Debug, PartialEq)]
pub struct Dispersion {
    /// The key as written (`params.Nr`, `initial.psi_deg`): the results column's name.
    pub key: String,
    /// What it acts on.
    pub target: Target,
    /// Its distribution, in the key's unit.
    pub dist: Distribution,
    /// The nominal value in the key's unit (the base of the relative and offset forms).
    pub base: f64,
    /// The key's unit, for the results table.
    pub unit: String,
}

/// A `[[metrics]]` entry as written, resolved per group against its model.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricDef {
    /// Name: a results column and a criterion variable.
    pub name: String,
    /// The signal's name.
    pub signal: String,
    /// The reduction.
    pub reduce: Reduce,
    /// Threshold of the `*_above` reductions.
    pub threshold: f64,
    /// Compare |value| with the threshold.
    pub abs: bool,
    /// Window start (s).
    pub after: f64,
    /// Window end (s).
    pub before: f64,
}

/// A `[[criteria]]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct CriterionDef {
    /// Name: a results column.
    pub name: String,
    /// The expression as written.
    pub text: String,
    /// Parsed.
    pub expr: Expr,
}

/// The campaign part of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct CampaignSpec {
    /// The sampling plan.
    pub sampling: Sampling,
    /// Metrics.
    pub metrics: Vec<MetricDef>,
    /// Criteria.
    pub criteria: Vec<CriterionDef>,
    /// Where to write the results table, if anywhere.
    pub results: Option<PathBuf>,
    /// A manoeuvring trial per vessel instead of the `[simulation]` run (its figures are the
    /// metrics).
    pub trial: Option<trials::TrialDef>,
}

impl Default for CampaignSpec {
    fn default() -> Self {
        CampaignSpec {
            sampling: Sampling::Random,
            metrics: Vec::new(),
            criteria: Vec::new(),
            results: None,
            trial: None,
        }
    }
}

impl CampaignSpec {
    /// True if the scenario asks for results (metrics, criteria or a table).
    pub fn has_results(&self) -> bool {
        !self.metrics.is_empty() || !self.criteria.is_empty() || self.results.is_some() || self.trial.is_some()
    }
}

/// A distribution from its TOML table: exactly one of `uniform`, `normal`, `lognormal`,
/// `normal_relative`, `uniform_relative`, `choice` (with optional `weights`), `grid`; `clip` for
/// the normal forms.
pub fn parse_distribution(t: &toml::Table) -> Result<Distribution, String> {
    let num = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    let list = |key: &str| -> Result<Option<Vec<f64>>, String> {
        match t.get(key) {
            None => Ok(None),
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|x| num(x).ok_or_else(|| format!("{key}: expected numbers")))
                .collect::<Result<_, _>>()
                .map(Some),
            Some(_) => Err(format!("{key}: expected a list of numbers")),
        }
    };
    let pair = |key: &str| -> Result<Option<[f64; 2]>, String> {
        match list(key)? {
            None => Ok(None),
            Some(v) if v.len() == 2 => Ok(Some([v[0], v[1]])),
            Some(v) => Err(format!("{key}: expected 2 numbers, found {}", v.len())),
        }
    };
    let scalar = |key: &str| -> Result<Option<f64>, String> {
        match t.get(key) {
            None => Ok(None),
            Some(v) => num(v).map(Some).ok_or_else(|| format!("{key}: expected a number")),
        }
    };
    const KINDS: [&str; 7] =
        ["uniform", "normal", "lognormal", "normal_relative", "uniform_relative", "choice", "grid"];
    for k in t.keys() {
        if !KINDS.contains(&k.as_str()) && k != "clip" && k != "weights" {
            return Err(format!("unknown key '{k}'; allowed: {}, clip, weights", KINDS.join(", ")));
        }
    }
    let given: Vec<&str> = KINDS.iter().copied().filter(|k| t.contains_key(*k)).collect();
    let clip = pair("clip")?;
    let d = match given.as_slice() {
        ["uniform"] => pair("uniform")?.map(|[lo, hi]| Distribution::Uniform { lo, hi }),
        ["normal"] => pair("normal")?.map(|[mean, std]| Distribution::Normal { mean, std, clip }),
        ["lognormal"] => pair("lognormal")?.map(|[mu, sigma]| Distribution::LogNormal { mu, sigma }),
        ["normal_relative"] => scalar("normal_relative")?.map(|s| Distribution::NormalRelative { s, clip }),
        ["uniform_relative"] => scalar("uniform_relative")?.map(|s| Distribution::UniformRelative { s }),
        ["choice"] => {
            let values = list("choice")?.unwrap_or_default();
            let weights = list("weights")?.unwrap_or_else(|| vec![1.0; values.len()]);
            Some(Distribution::Choice { values, weights })
        }
        ["grid"] => list("grid")?.map(|values| Distribution::Grid { values }),
        [] => return Err(format!("give a distribution: one of {}", KINDS.join(", "))),
        many => return Err(format!("give one distribution, found {}", many.join(", "))),
    };
    let d = d.ok_or("missing values")?;
    if clip.is_some() && !matches!(d, Distribution::Normal { .. } | Distribution::NormalRelative { .. }) {
        return Err("clip applies to normal and normal_relative only".into());
    }
    if t.contains_key("weights") && !matches!(d, Distribution::Choice { .. }) {
        return Err("weights apply to choice only".into());
    }
    d.check()?;
    Ok(d)
}

/// A signal name (`<name>[_rate][_deg]`) as (source, scale, rate) for a model: a state or
/// input, `eta.<x|y|z|phi|theta|psi>`, `nu.<u|v|w|p|q|r>`, `rudder` (the actual rudder, or its
/// command without a servo), `speed`, `heading_error`, `cross_track_error`, `position_error`,
/// `distance_to(x, y)`.
pub fn resolve_signal(name: &str, info: &VesselInfo) -> Result<(SignalSource, f64, bool), String> {
    let (stem, deg) = match name.strip_suffix("_deg") {
        Some(s) => (s, true),
        None => (name, false),
    };
    let (stem, rate) = match stem.strip_suffix("_rate") {
        Some(s) => (s, true),
        None => (stem, false),
    };
    let src = if let Some(args) = stem.strip_prefix("distance_to(").and_then(|a| a.strip_suffix(')')) {
        let v: Vec<f64> = args
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("'{name}': distance_to takes two numbers, distance_to(north, east)"))?;
        match v.as_slice() {
            [x, y] => SignalSource::DistanceTo([*x, *y]),
            _ => return Err(format!("'{name}': distance_to takes two numbers")),
        }
    } else if let Some(k) = info.states.iter().position(|s| s.name == stem) {
        SignalSource::State(k)
    } else if let Some(k) = info.inputs.iter().position(|s| s.name == stem) {
        SignalSource::Input(k)
    } else if let Some(e) = stem.strip_prefix("eta.") {
        SignalSource::Eta(
            ["x", "y", "z", "phi", "theta", "psi"]
                .iter()
                .position(|n| *n == e)
                .ok_or_else(|| format!("'{name}': eta has x, y, z, phi, theta, psi"))?,
        )
    } else if let Some(e) = stem.strip_prefix("nu.") {
        SignalSource::Nu(
            ["u", "v", "w", "p", "q", "r"]
                .iter()
                .position(|n| *n == e)
                .ok_or_else(|| format!("'{name}': nu has u, v, w, p, q, r"))?,
        )
    } else {
        match stem {
            "speed" => SignalSource::Speed,
            "heading_error" => SignalSource::HeadingError,
            "cross_track_error" => SignalSource::CrossTrackError,
            "position_error" => SignalSource::PositionError,
            "rudder" => match info.rudder {
                Some(r) => r.state.map(SignalSource::State).unwrap_or(SignalSource::Input(r.command)),
                None => return Err(format!("'{name}': '{}' has no rudder", info.name)),
            },
            _ => {
                let mut allowed: Vec<String> =
                    info.states.iter().chain(&info.inputs).map(|s| s.name.to_string()).collect();
                allowed.extend(
                    ["speed", "heading_error", "cross_track_error", "position_error", "rudder", "distance_to(x, y)"]
                        .iter()
                        .map(|s| s.to_string()),
                );
                return Err(format!(
                    "unknown signal '{name}'; allowed: {} (and eta.*, nu.*; _rate for the rate of change, _deg for degrees)",
                    allowed.join(", ")
                ));
            }
        }
    };
    Ok((src, if deg { 1.0 / DEG } else { 1.0 }, rate))
}

/// The metric `def` for a group's model with controller references `reference`.
pub fn resolve_metric(def: &MetricDef, info: &VesselInfo, reference: &Reference) -> Result<MetricSpec, String> {
    let (source, scale, rate) = resolve_signal(&def.signal, info)?;
    if let Some(what) = source.needs(reference) {
        return Err(format!("signal '{}' needs a controller with {what}", def.signal));
    }
    Ok(MetricSpec {
        name: def.name.clone(),
        source,
        scale,
        rate,
        reduce: def.reduce,
        threshold: def.threshold,
        abs: def.abs,
        after: def.after,
        before: def.before,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(src: &str) -> toml::Table {
        toml::from_str(src).unwrap()
    }

    #[test]
    fn distributions_from_toml() {
        assert_eq!(
            parse_distribution(&table("uniform = [-5, 5]")).unwrap(),
            Distribution::Uniform { lo: -5.0, hi: 5.0 }
        );
        assert_eq!(
            parse_distribution(&table("normal = [0.5, 0.2]\nclip = [0.0, 1.5]")).unwrap(),
            Distribution::Normal { mean: 0.5, std: 0.2, clip: Some([0.0, 1.5]) }
        );
        assert_eq!(
            parse_distribution(&table("choice = [1, 2]\nweights = [1, 3]")).unwrap(),
            Distribution::Choice { values: vec![1.0, 2.0], weights: vec![1.0, 3.0] }
        );
        for (src, why) in [
            ("uniform = [5, -5]", "lo <= hi"),
            ("normal = [0, -1]", "std >= 0"),
            ("normal = [0, 0.1]\nclip = [3, 4]", "no mass"),
            ("uniform = [0, 1]\nnormal = [0, 1]", "one distribution"),
            ("gaussian = [0, 1]", "unknown key 'gaussian'"),
            ("uniform = [0, 1]\nclip = [0, 1]", "clip applies"),
            ("", "give a distribution"),
        ] {
            let e = parse_distribution(&table(src)).unwrap_err();
            assert!(e.contains(why), "{src}: {e}");
        }
    }
}
