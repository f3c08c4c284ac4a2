//! The campaign parts of a scenario file: `[fleet.disperse]`, `[campaign]`, `[[metrics]]`,
//! `[[criteria]]` and `[results]`, validated against the fleet's model with errors naming the
//! file, line and key (see [`crate::campaign`] for what they mean).

use super::{Ctx, FleetSpec};
use crate::campaign::{
    parse_distribution, resolve_signal, trials::TrialDef, CampaignSpec, CriterionDef, Dispersion, Distribution, Expr,
    MetricDef, Sampling, Target,
};
use crate::error::Result;
use crate::params::{ParamError, ParamValue};
use crate::registry::{self, ModelFactory};
use serde::Deserialize;
use std::path::PathBuf;
use toml::Spanned;
use vesselsim_core::fleet::StepConfig;
use vesselsim_core::metric::Reduce;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CampaignToml {
    sampling: Option<Spanned<String>>,
    trial: Option<Spanned<TrialToml>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TrialToml {
    kind: Spanned<String>,
    rudder_deg: Option<Spanned<f64>>,
    switch_deg: Option<Spanned<f64>>,
    duration: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MetricToml {
    name: Spanned<String>,
    signal: Spanned<String>,
    reduce: Spanned<String>,
    threshold: Option<Spanned<f64>>,
    abs: Option<bool>,
    after: Option<Spanned<f64>>,
    before: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CriterionToml {
    name: Spanned<String>,
    expr: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ResultsToml {
    path: Spanned<String>,
}

/// Column names the results table uses itself.
const RESERVED: [&str; 5] = ["fleet", "index", "status", "diverged_t", "diverged_reason"];

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic() || f == '_') && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

/// The dispersions of a fleet: `name = half-width` (a uniform offset of initial state `name`,
/// the short form) or `"<target>.<key>" = { <distribution> }` with target `initial`, `params`,
/// `inputs`, `controller` or `disturbances.<j>`. The bases of the relative and offset forms are
/// the fleet's nominal values (its overrides, else the model's or entry's defaults).
pub(super) fn parse_disperse(
    ctx: &Ctx,
    prefix: &str,
    table: &toml::Table,
    span: std::ops::Range<usize>,
    factory: &dyn ModelFactory,
    spec: &FleetSpec,
) -> Result<Vec<Dispersion>> {
    let info = factory.info();
    let err = |key: &str, msg: String| ctx.param_err(&span, prefix, ParamError::new(key, msg));
    let probe = factory.fleet(1, StepConfig::default(), 0)?;
    let mut x0 = vec![0.0; probe.nx()];
    probe.states_into(&mut x0)?;
    for &(k, v) in &spec.initial {
        x0[k] = v;
    }
    let mut u0 = vec![0.0; probe.n_inputs()];
    probe.inputs_into(&mut u0)?;
    for &(k, v) in &spec.inputs {
        u0[k] = v;
    }
    // a signal name (`psi` or `psi_deg`) as (index, key unit -> SI scale)
    let signal = |signals: &[vesselsim_core::vessel::Signal], name: &str, key: &str| -> Result<(usize, f64)> {
        match super::signal_named(signals, name) {
            Some(found) => Ok(found),
            None => {
                let names: Vec<&str> = signals.iter().map(|s| s.name).collect();
                Err(err(key, format!("unknown name '{name}'; allowed: {} (or <angle>_deg)", names.join(", "))))
            }
        }
    };
    let unit_of = |signals: &[vesselsim_core::vessel::Signal], k: usize, scale: f64| {
        if scale == 1.0 {
            signals[k].unit.to_string()
        } else {
            "deg".to_string()
        }
    };
    let entry_param = |params: &'static [crate::params::ParamSpec], map: &crate::params::ParamMap, k: &str| {
        let base = match map.get(k) {
            Some(ParamValue::Number(v)) => *v,
            _ => params.iter().find(|p| p.name == k).and_then(|p| p.default).unwrap_or(f64::NAN),
        };
        let unit = params.iter().find(|p| p.name == k).map(|p| p.unit.to_string());
        (base, unit)
    };
    let mut out = Vec::new();
    for (key, v) in table {
        let d = match v {
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                let w = v.as_float().or_else(|| v.as_integer().map(|i| i as f64)).unwrap_or(f64::NAN);
                if !(w >= 0.0 && w.is_finite()) {
                    return Err(err(key, format!("half-width {w} must be a finite number >= 0")));
                }
                let (k, scale) = signal(&info.states, key, key)?;
                out.push(Dispersion {
                    key: format!("initial.{key}"),
                    target: Target::Initial(k, scale),
                    dist: Distribution::Offset { half_width: w },
                    base: x0[k] / scale,
                    unit: unit_of(&info.states, k, scale),
                });
                continue;
            }
            toml::Value::Table(d) => parse_distribution(d).map_err(|m| err(key, m))?,
            other => {
                return Err(err(
                    key,
                    format!("expected a half-width or a distribution table, found {}", other.type_str()),
                ))
            }
        };
        let Some((kind, rest)) = key.split_once('.') else {
            return Err(err(key, "a distribution needs a target: initial.<state>, params.<name>, inputs.<input>, controller.<key> or disturbances.<j>.<key>".into()));
        };
        let (target, base, unit) = match kind {
            "initial" => {
                let (k, scale) = signal(&info.states, rest, key)?;
                (Target::Initial(k, scale), x0[k] / scale, unit_of(&info.states, k, scale))
            }
            "inputs" => {
                let (k, scale) = signal(&info.inputs, rest, key)?;
                (Target::Input(k, scale), u0[k] / scale, unit_of(&info.inputs, k, scale))
            }
            "params" => {
                let decls = probe.param_decls();
                let (k, e) = vesselsim_core::params::element_in(decls, rest).map_err(|pe| err(key, pe.message))?;
                if matches!(spec.params.get(decls[k].name), Some(ParamValue::List(l)) if l.len() == spec.count && decls[k].shape.len() == 1)
                {
                    return Err(err(
                        key,
                        format!("{} is given per vessel in params; disperse it or list it, not both", decls[k].name),
                    ));
                }
                (Target::Param(rest.to_string(), 1.0), probe.param_values(k)[e], decls[k].unit.to_string())
            }
            "controller" => {
                let Some((ck, cp)) = &spec.controller else {
                    return Err(err(key, "the fleet has no controller".into()));
                };
                let entry = registry::CONTROLLERS.iter().find(|c| c.name == ck).map(|c| c.params).unwrap_or(&[]);
                let (mut base, mut unit) = entry_param(entry, cp, rest);
                if ck == "constant" && unit.is_none() {
                    // the constant controller takes the model's inputs by name
                    let (k, scale) = signal(&info.inputs, rest, key)?;
                    base = match cp.get(rest) {
                        Some(ParamValue::Number(v)) => *v,
                        _ => u0[k] / scale,
                    };
                    unit = Some(unit_of(&info.inputs, k, scale));
                }
                let Some(unit) = unit else {
                    let names: Vec<&str> = entry.iter().map(|p| p.name).collect();
                    return Err(err(key, format!("'{ck}' has no key '{rest}'; allowed: {}", names.join(", "))));
                };
                (Target::Controller(rest.to_string()), base, unit)
            }
            "disturbances" => {
                let (j, k) = rest.split_once('.').unwrap_or((rest, ""));
                let j: usize = j.parse().ok().filter(|j| *j < spec.disturbances.len()).ok_or_else(|| {
                    err(key, format!("disturbances.<j>.<key> with j in 0..{}", spec.disturbances.len()))
                })?;
                let (dk, dp) = &spec.disturbances[j];
                let entry = registry::DISTURBANCES.iter().find(|c| c.name == dk).map(|c| c.params).unwrap_or(&[]);
                let (base, unit) = entry_param(entry, dp, k);
                let Some(unit) = unit else {
                    let names: Vec<&str> = entry.iter().map(|p| p.name).collect();
                    return Err(err(key, format!("'{dk}' has no key '{k}'; allowed: {}", names.join(", "))));
                };
                (Target::Disturbance(j, k.to_string()), base, unit)
            }
            other => {
                return Err(err(
                    key,
                    format!("unknown target '{other}'; allowed: initial, params, inputs, controller, disturbances"),
                ))
            }
        };
        let relative = matches!(
            d,
            Distribution::NormalRelative { .. } | Distribution::UniformRelative { .. } | Distribution::Offset { .. }
        );
        if relative && !base.is_finite() {
            return Err(err(key, "a relative distribution needs a nominal value: give the key in the fleet".into()));
        }
        if out.iter().any(|o: &Dispersion| o.key == *key) {
            return Err(err(key, "dispersed twice".into()));
        }
        out.push(Dispersion { key: key.clone(), target, dist: d, base, unit });
    }
    Ok(out)
}

/// `[campaign]`, `[[metrics]]`, `[[criteria]]` and `[results]`, checked against every fleet.
pub(super) fn parse_campaign(
    ctx: &Ctx,
    campaign: Option<&Spanned<CampaignToml>>,
    metrics: &[Spanned<MetricToml>],
    criteria: &[Spanned<CriterionToml>],
    results: Option<&Spanned<ResultsToml>>,
    fleets: &[FleetSpec],
) -> Result<CampaignSpec> {
    let mut out = CampaignSpec::default();
    if let Some(s) = campaign.and_then(|c| c.get_ref().sampling.as_ref()) {
        out.sampling =
            Sampling::from_name(s.get_ref()).map_err(|e| ctx.err(s.span(), "campaign.sampling", e.message))?;
    }
    if let Some(t) = campaign.and_then(|c| c.get_ref().trial.as_ref()) {
        out.trial = Some(parse_trial(ctx, t, metrics, fleets)?);
    }
    for (j, m) in metrics.iter().enumerate() {
        let what = format!("metrics[{j}]");
        let m = m.get_ref();
        let name = m.name.get_ref();
        if !is_identifier(name) || RESERVED.contains(&name.as_str()) {
            return Err(ctx.err(
                m.name.span(),
                format!("{what}.name"),
                format!("'{name}' must be a name (letters, digits, '_') other than {}", RESERVED.join(", ")),
            ));
        }
        if out.metrics.iter().any(|o| o.name == *name) {
            return Err(ctx.err(m.name.span(), format!("{what}.name"), format!("'{name}' is used twice")));
        }
        let reduce = Reduce::from_name(m.reduce.get_ref()).ok_or_else(|| {
            let names: Vec<&str> = Reduce::NAMES.iter().map(|n| n.0).collect();
            ctx.err(
                m.reduce.span(),
                format!("{what}.reduce"),
                format!("unknown reduction '{}'; allowed: {}", m.reduce.get_ref(), names.join(", ")),
            )
        })?;
        let threshold = match (&m.threshold, reduce.uses_threshold()) {
            (Some(t), true) if t.get_ref().is_finite() => *t.get_ref(),
            (Some(t), true) => return Err(ctx.err(t.span(), format!("{what}.threshold"), "must be finite")),
            (None, true) => {
                return Err(ctx.err(
                    m.reduce.span(),
                    format!("{what}.threshold"),
                    format!("'{}' needs a threshold", m.reduce.get_ref()),
                ))
            }
            (Some(t), false) => {
                return Err(ctx.err(
                    t.span(),
                    format!("{what}.threshold"),
                    format!("'{}' takes no threshold", m.reduce.get_ref()),
                ))
            }
            (None, false) => f64::NAN,
        };
        let after = m.after.as_ref().map(|a| *a.get_ref()).unwrap_or(0.0);
        let before = m.before.as_ref().map(|b| *b.get_ref()).unwrap_or(f64::INFINITY);
        if !(after >= 0.0 && after.is_finite() && before > after) {
            let span = m.after.as_ref().or(m.before.as_ref()).map(|s| s.span()).unwrap_or(m.name.span());
            return Err(ctx.err(
                span,
                format!("{what}.after"),
                format!("need 0 <= after < before, found [{after}, {before}]"),
            ));
        }
        let def = MetricDef {
            name: name.clone(),
            signal: m.signal.get_ref().clone(),
            reduce,
            threshold,
            abs: m.abs.unwrap_or(false),
            after,
            before,
        };
        for (g, f) in fleets.iter().enumerate() {
            let factory = registry::model(&f.vessel, &registry::split_per_vessel(&f.vessel, &f.params, f.count)?.0)?;
            let info = factory.info();
            resolve_signal(&def.signal, &info)
                .and_then(|(src, _, _)| match src.needs(&f.reference) {
                    Some(what) => Err(format!("'{}' needs a controller with {what} (fleet[{g}])", def.signal)),
                    None => Ok(()),
                })
                .map_err(|e| {
                    ctx.err(m.signal.span(), format!("{what}.signal"), format!("fleet[{g}] ({}): {e}", f.vessel))
                })?;
        }
        out.metrics.push(def);
    }
    for (j, c) in criteria.iter().enumerate() {
        let what = format!("criteria[{j}]");
        let c = c.get_ref();
        let name = c.name.get_ref();
        let taken = out.metrics.iter().any(|m| m.name == *name)
            || out.criteria.iter().any(|o| o.name == *name)
            || out.trial.as_ref().is_some_and(|t| t.figures().iter().any(|f| f.0 == name));
        if !is_identifier(name) || RESERVED.contains(&name.as_str()) || taken {
            return Err(ctx.err(
                c.name.span(),
                format!("{what}.name"),
                format!(
                    "'{name}' must be a new name (letters, digits, '_'), not a metric's or {}",
                    RESERVED.join(", ")
                ),
            ));
        }
        let expr = Expr::parse(c.expr.get_ref()).map_err(|e| ctx.err(c.expr.span(), format!("{what}.expr"), e))?;
        let mut names = Vec::new();
        expr.names(&mut names);
        let figures = out.trial.as_ref().map_or(&[][..], |t| t.figures());
        let known: Vec<&str> = out.metrics.iter().map(|m| m.name.as_str()).chain(figures.iter().map(|f| f.0)).collect();
        if let Some(bad) = names.iter().find(|n| !known.contains(&n.as_str())) {
            return Err(ctx.err(
                c.expr.span(),
                format!("{what}.expr"),
                format!("unknown metric '{bad}'; the metrics are: {}", known.join(", ")),
            ));
        }
        out.criteria.push(CriterionDef { name: name.clone(), text: c.expr.get_ref().clone(), expr });
    }
    if let Some(r) = results {
        let p = r.get_ref().path.get_ref();
        let ext = std::path::Path::new(p).extension().and_then(|e| e.to_str()).unwrap_or("");
        if p.trim().is_empty() || !(ext == "parquet" || ext == "csv") {
            return Err(ctx.err(
                r.get_ref().path.span(),
                "results.path",
                format!("'{p}': give a .parquet or .csv path"),
            ));
        }
        out.results = Some(PathBuf::from(p));
    }
    Ok(out)
}

/// `[campaign] trial = { kind, rudder_deg, switch_deg, duration }`: a trial per vessel. The
/// trial steers, so no fleet may have a controller, and its figures are the metrics.
fn parse_trial(
    ctx: &Ctx,
    t: &Spanned<TrialToml>,
    metrics: &[Spanned<MetricToml>],
    fleets: &[FleetSpec],
) -> Result<TrialDef> {
    use vesselsim_control::trial_request::TrialKind;
    let tr = t.get_ref();
    let kind = match tr.kind.get_ref().as_str() {
        "turn" => TrialKind::Turn,
        "zigzag" => TrialKind::ZigZag,
        other => {
            return Err(ctx.err(
                tr.kind.span(),
                "campaign.trial.kind",
                format!("'{other}': a campaign runs one of {}", TrialDef::KINDS.join(", ")),
            ))
        }
    };
    let angle = |v: &Option<Spanned<f64>>, key: &str, lo: f64, hi: f64| -> Result<Option<f64>> {
        match v {
            Some(a) if !(a.get_ref() >= &lo && a.get_ref() <= &hi) => Err(ctx.err(
                a.span(),
                format!("campaign.trial.{key}"),
                format!("value {} out of range [{lo}, {hi}]", a.get_ref()),
            )),
            Some(a) => Ok(Some(*a.get_ref())),
            None => Ok(None),
        }
    };
    let rudder_deg = angle(&tr.rudder_deg, "rudder_deg", -90.0, 90.0)?;
    let switch_deg = angle(&tr.switch_deg, "switch_deg", 0.0, 180.0)?;
    let duration = angle(&tr.duration, "duration", 0.0, 1e7)?;
    if switch_deg.is_some() && kind != TrialKind::ZigZag {
        return Err(ctx.err(t.span(), "campaign.trial.switch_deg", "only a zigzag has a switching heading"));
    }
    if let Some(m) = metrics.first() {
        return Err(ctx.err(
            m.span(),
            "metrics",
            "a trial campaign's metrics are the trial's figures (name them in [[criteria]]); give no [[metrics]]",
        ));
    }
    if let Some((g, f)) = fleets.iter().enumerate().find(|(_, f)| f.controller.is_some()) {
        return Err(ctx.err(
            t.span(),
            format!("fleet[{g}].controller"),
            format!(
                "a trial steers the ship itself: remove the {} controller",
                f.controller.as_ref().map_or("", |c| c.0.as_str())
            ),
        ));
    }
    Ok(TrialDef { kind, rudder_deg, switch_deg, duration })
}
