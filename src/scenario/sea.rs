//! A fleet's `sea` table: the wave parameters of a model whose waves are parameters (the
//! `ses`'s `wave_amplitudes` and `wave_phases`), drawn from a spectrum by [`crate::seas`].

use super::Ctx;
use crate::error::Result;
use crate::params::ParamMap;
use serde::Deserialize;
use toml::Spanned;

/// `sea = { hs, tp, gamma, seed }`: a JONSWAP sea for a model that takes its waves as
/// per-component parameters (see [`crate::seas`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SeaToml {
    pub(super) spectrum: Option<Spanned<String>>,
    pub(super) hs: Spanned<f64>,
    pub(super) tp: Spanned<f64>,
    pub(super) gamma: Option<Spanned<f64>>,
    pub(super) seed: Option<Spanned<i64>>,
}

/// The `sea` table of a fleet: the model's wave parameters from a spectrum (only for a model
/// whose waves are parameters, and not beside those parameters written out).
pub(super) fn parse_sea(
    ctx: &Ctx,
    prefix: &str,
    vessel: &str,
    sea: &Spanned<SeaToml>,
    params: &ParamMap,
    simulation_seed: u64,
) -> Result<ParamMap> {
    let key = format!("{prefix}.sea");
    let s = sea.get_ref();
    let Some(build) = crate::seas::sea_builder(vessel) else {
        return Err(ctx.err(
            sea.span(),
            key,
            format!(
                "model '{vessel}' does not take its waves as parameters (models that do: {}); \
                 give it a `waves` disturbance instead",
                crate::seas::SEA_MODELS.join(", ")
            ),
        ));
    };
    if let Some(sp) = &s.spectrum {
        if sp.get_ref() != "jonswap" {
            return Err(ctx.err(
                sp.span(),
                format!("{key}.spectrum"),
                format!("{:?}: allowed \"jonswap\"", sp.get_ref()),
            ));
        }
    }
    let seed = match &s.seed {
        None => simulation_seed,
        Some(v) if *v.get_ref() >= 0 => *v.get_ref() as u64,
        Some(v) => return Err(ctx.err(v.span(), format!("{key}.seed"), format!("value {} must be >= 0", v.get_ref()))),
    };
    let gamma = s.gamma.as_ref().map(|g| *g.get_ref()).unwrap_or(3.3);
    let out = build(*s.hs.get_ref(), *s.tp.get_ref(), gamma, seed)
        .map_err(|e| ctx.err(sea.span(), key.clone(), e.to_string()))?;
    if let Some(k) = out.keys().find(|k| params.contains_key(*k)) {
        return Err(ctx.err(sea.span(), key, format!("gives '{k}', which params also gives: choose one")));
    }
    Ok(out)
}
