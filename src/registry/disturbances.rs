//! Disturbances by name: currents, waves, wind and wave-frequency motion (vesselsim-env), with
//! their parameter tables.

use super::{from_env, spec, spec_named};
use crate::params::{check_keys_of, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use vesselsim_core::disturbance::Disturbance;
use vesselsim_env::spectra::{Jonswap, JonswapNormalisation};
use vesselsim_env::waves::WaveElevation;
use vesselsim_env::{ConstantCurrent, GaussMarkov, GaussMarkovCurrent, Limiter};

/// A disturbance kind.
pub struct DisturbanceEntry {
    /// Registry name (`type` in scenarios).
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Parameters.
    pub params: &'static [ParamSpec],
    build: fn(&ParamMap) -> Result<Box<dyn Disturbance>, ParamError>,
}

const CURRENT_PARAMS: &[ParamSpec] = &[
    ParamSpec { name: "speed", unit: "m/s", default: None, range: [0.0, 10.0], description: "current speed V_c" },
    ParamSpec {
        name: "direction_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-360.0, 360.0],
        description: "direction the water flows towards, from north clockwise",
    },
    ParamSpec {
        name: "vertical",
        unit: "m/s",
        default: Some(0.0),
        range: [-10.0, 10.0],
        description: "vertical speed w_c, positive down",
    },
    ParamSpec {
        name: "draft",
        unit: "m",
        default: None,
        range: [0.01, 1000.0],
        description: "with profile: the craft's draft T the profile is averaged over",
    },
    ParamSpec {
        name: "water_depth",
        unit: "m",
        default: None,
        range: [0.01, 11000.0],
        description: "profile \"power_law\": water depth d (V_z = speed ((d - z)/d)^(1/7))",
    },
    ParamSpec {
        name: "layer_depth",
        unit: "m",
        default: None,
        range: [0.01, 1000.0],
        description: "profile \"linear\": depth d0 of the wind-driven layer (V_z = speed (d0 - z)/d0)",
    },
];

fn build_current(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    use vesselsim_env::current::{draft_average_linear, draft_average_power_law};
    check_keys_of(p, CURRENT_PARAMS, &["profile"])?;
    let speed = number_of(p, spec_named(CURRENT_PARAMS, "speed"))?;
    let dir = number_of(p, spec_named(CURRENT_PARAMS, "direction_deg"))? * DEG;
    let opt = |name: &str| number(p, name, spec_named(CURRENT_PARAMS, name).range);
    let w = number_of(p, spec_named(CURRENT_PARAMS, "vertical"))?;
    let draft = opt("draft")?;
    let depth = opt("water_depth")?;
    let layer = opt("layer_depth")?;
    let text = |k: &str| match p.get(k) {
        None => Ok(None),
        Some(crate::params::ParamValue::Text(t)) => Ok(Some(t.as_str())),
        Some(other) => Err(ParamError::new(k, format!("expected a string, found a {}", other.type_name()))),
    };
    let need = |v: Option<f64>, key: &str, profile: &str| {
        v.ok_or_else(|| ParamError::new(key, format!("required with profile = \"{profile}\"")))
    };
    // `speed` is the surface speed of the profile; the craft feels its average over the draft
    // (environment.md §7.3)
    let mean = match text("profile")? {
        None | Some("uniform") => {
            for (key, v) in [("draft", draft), ("water_depth", depth), ("layer_depth", layer)] {
                if v.is_some() {
                    return Err(ParamError::new(key, "only with profile = \"power_law\" or \"linear\""));
                }
            }
            speed
        }
        Some("power_law") => {
            let (t, d) = (need(draft, "draft", "power_law")?, need(depth, "water_depth", "power_law")?);
            if t > d {
                return Err(ParamError::new("draft", format!("value {t} exceeds water_depth {d}")));
            }
            draft_average_power_law(speed, d, t)
        }
        Some("linear") => {
            let (t, d0) = (need(draft, "draft", "linear")?, need(layer, "layer_depth", "linear")?);
            if t > d0 {
                return Err(ParamError::new("draft", format!("value {t} exceeds layer_depth {d0}")));
            }
            draft_average_linear(speed, d0, t)
        }
        Some(other) => {
            return Err(ParamError::new(
                "profile",
                format!("\"{other}\": allowed \"uniform\", \"power_law\", \"linear\""),
            ))
        }
    };
    ConstantCurrent::new_3d(mean, dir, w)
        .map(|c| Box::new(c) as Box<dyn Disturbance>)
        .map_err(|e| ParamError::new("speed", e.to_string()))
}

const GM_CURRENT_PARAMS: &[ParamSpec] = &[
    spec!("speed", "m/s", 0.5, 0.0, 10.0, "mean current speed"),
    spec!("direction_deg", "deg", 0.0, -360.0, 360.0, "mean direction the water flows towards"),
    spec!("mu", "1/s", 0.0, 0.0, 100.0, "speed Gauss-Markov rate mu (0: random walk)"),
    spec!(
        "sigma",
        "m/s",
        0.01,
        0.0,
        10.0,
        "speed stationary std (mu > 0) or sqrt(q) of the random walk, m/s per sqrt(s)"
    ),
    spec!("min_speed", "m/s", 0.0, 0.0, 10.0, "lower speed limit"),
    spec!("max_speed", "m/s", 1.0, 0.0, 10.0, "upper speed limit"),
    spec!("direction_mu", "1/s", 0.0, 0.0, 100.0, "direction Gauss-Markov rate (0: random walk)"),
    spec!("direction_sigma_deg", "deg", 0.0, 0.0, 180.0, "direction std (or sqrt(q) of the random walk)"),
];

fn build_gm_current(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    check_keys_of(p, GM_CURRENT_PARAMS, &["limiter"])?;
    let limiter = match p.get("limiter") {
        None => Limiter::Reflect,
        Some(crate::params::ParamValue::Text(t)) if t == "reflect" => Limiter::Reflect,
        Some(crate::params::ParamValue::Text(t)) if t == "clamp" => Limiter::Clamp,
        Some(other) => return Err(ParamError::new("limiter", format!("{other}: allowed \"reflect\", \"clamp\""))),
    };
    let v = |name: &str| number_of(p, spec_named(GM_CURRENT_PARAMS, name));
    GaussMarkovCurrent::new(
        v("speed")?,
        v("direction_deg")? * DEG,
        GaussMarkov { mu: v("mu")?, sigma: v("sigma")? },
        GaussMarkov { mu: v("direction_mu")?, sigma: v("direction_sigma_deg")? * DEG },
        [v("min_speed")?, v("max_speed")?],
        limiter,
    )
    .map(|c| Box::new(c) as Box<dyn Disturbance>)
    .map_err(|e| ParamError::new("speed", e.to_string()))
}

const WAVES_PARAMS: &[ParamSpec] = &[
    spec!("hs", "m", 2.0, 0.01, 30.0, "significant wave height H_s"),
    spec!("tp", "s", 8.0, 1.0, 30.0, "peak period T_p (Torsethaugen: of the primary peak)"),
    spec!("gamma", "-", 3.3, 1.0, 20.0, "JONSWAP peak enhancement (1: modified Pierson-Moskowitz)"),
    spec!("direction_deg", "deg", 0.0, -360.0, 360.0, "mean direction the waves travel towards"),
    spec!("components", "-", 100.0, 1.0, 10000.0, "frequency components over [0.5, 4] omega_p"),
    spec!("spreading", "-", 1.0, 0.1, 50.0, "cos-2s spreading exponent s"),
    spec!("directions", "-", 1.0, 1.0, 101.0, "direction bins M (1: long-crested)"),
    ParamSpec {
        name: "u10",
        unit: "m/s",
        default: None,
        range: [0.5, 60.0],
        description: "fetch-limited JONSWAP (with fetch, instead of hs, tp, gamma): wind speed at 10 m",
    },
    ParamSpec {
        name: "fetch",
        unit: "m",
        default: None,
        range: [100.0, 5e6],
        description: "fetch-limited JONSWAP: fetch F",
    },
    ParamSpec {
        name: "length",
        unit: "m",
        default: None,
        range: [1.0, 500.0],
        description: "box-hull length: with beam and draft, apply Froude-Krylov loads",
    },
    ParamSpec { name: "beam", unit: "m", default: None, range: [0.1, 100.0], description: "box-hull beam" },
    ParamSpec { name: "draft", unit: "m", default: None, range: [0.1, 50.0], description: "box-hull draft" },
    ParamSpec {
        name: "drift_time_constant",
        unit: "s",
        default: None,
        range: [1.0, 1e5],
        description: "with a box hull: add second-order drift loads (Gauss-Markov, this time constant)",
    },
];

fn waves_spec(name: &str) -> &'static ParamSpec {
    spec_named(WAVES_PARAMS, name)
}

/// The sea spectrum of `waves` parameters: JONSWAP (hs, tp, gamma), fetch-limited JONSWAP
/// (u10, fetch) or Torsethaugen (hs, tp).
pub(crate) fn sea_spectrum(p: &ParamMap) -> Result<vesselsim_env::waves::SeaSpectrum, ParamError> {
    use vesselsim_env::spectra::{FetchLimitedJonswap, Torsethaugen};
    use vesselsim_env::waves::SeaSpectrum;
    let get = |name: &str| number_of(p, waves_spec(name));
    let opt = |name: &str| number(p, name, waves_spec(name).range);
    let reject = |keys: &[&str], why: &str| -> Result<(), ParamError> {
        match keys.iter().find(|k| p.contains_key(**k)) {
            Some(k) => Err(ParamError::new(*k, why.to_string())),
            None => Ok(()),
        }
    };
    let kind = match p.get("spectrum") {
        None => "jonswap",
        Some(crate::params::ParamValue::Text(t)) => t.as_str(),
        Some(other) => {
            return Err(ParamError::new("spectrum", format!("expected a string, found a {}", other.type_name())))
        }
    };
    Ok(match kind {
        "jonswap" => match (opt("u10")?, opt("fetch")?) {
            (None, None) => Jonswap::new(get("hs")?, get("tp")?, get("gamma")?, JonswapNormalisation::Exact)
                .map_err(from_env)?
                .into(),
            (Some(u10), Some(fetch)) => {
                reject(
                    &["hs", "tp", "gamma"],
                    "not with u10 and fetch: the fetch-limited sea sets H_s, T_p and gamma = 3.3",
                )?;
                FetchLimitedJonswap::new(u10, fetch).map_err(from_env)?.as_jonswap().into()
            }
            (Some(_), None) => return Err(ParamError::new("fetch", "required with u10 (fetch-limited JONSWAP)")),
            (None, Some(_)) => return Err(ParamError::new("u10", "required with fetch (fetch-limited JONSWAP)")),
        },
        "torsethaugen" => {
            reject(&["gamma", "u10", "fetch"], "not with spectrum = \"torsethaugen\" (H_s and T_p set both peaks)")?;
            let (hs, tp) = (get("hs")?, get("tp")?);
            SeaSpectrum::Torsethaugen { spectrum: Torsethaugen::new(hs, tp, true).map_err(from_env)?, hs, tp }
        }
        other => {
            return Err(ParamError::new("spectrum", format!("\"{other}\": allowed \"jonswap\", \"torsethaugen\"")))
        }
    })
}

fn build_waves(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    check_keys_of(p, WAVES_PARAMS, &["spectrum", "shared"])?;
    is_shared(p)?;
    let get = |name: &str| number_of(p, waves_spec(name));
    let opt = |name: &str| number(p, name, waves_spec(name).range);
    let whole = |name: &str| -> Result<usize, ParamError> {
        let v = get(name)?;
        if v.fract() != 0.0 {
            return Err(ParamError::new(name, format!("value {v}: must be a whole number")));
        }
        Ok(v as usize)
    };
    let spectrum = sea_spectrum(p)?;
    let waves = WaveElevation::new(
        spectrum,
        whole("components")?,
        get("direction_deg")? * DEG,
        get("spreading")?,
        whole("directions")?,
    );
    let drift = opt("drift_time_constant")?;
    Ok(Box::new(match (opt("length")?, opt("beam")?, opt("draft")?) {
        (None, None, None) => {
            if drift.is_some() {
                return Err(ParamError::new("drift_time_constant", "needs the box hull: length, beam, draft"));
            }
            waves
        }
        (Some(l), Some(b), Some(t)) => match drift {
            Some(t_d) => waves.with_box_hull(l, b, t).with_drift(t_d),
            None => waves.with_box_hull(l, b, t),
        },
        _ => return Err(ParamError::new("length", "give all of length, beam, draft (box hull) or none")),
    }))
}

const WIND_PARAMS: &[ParamSpec] = &[
    spec!("speed", "m/s", 10.0, 0.0, 100.0, "mean wind speed"),
    spec!("direction_deg", "deg", 0.0, -360.0, 360.0, "direction the air moves towards"),
    spec!("loa", "m", 100.0, 1.0, 500.0, "length overall"),
    spec!("beam", "m", 20.0, 0.5, 100.0, "beam (Isherwood)"),
    spec!("a_lateral", "m^2", 900.0, 0.1, 1e5, "lateral projected area"),
    spec!("a_frontal", "m^2", 300.0, 0.1, 1e5, "frontal (transverse) projected area"),
    spec!("a_superstructure", "m^2", 100.0, 0.0, 1e5, "lateral area of the superstructure (Isherwood)"),
    spec!("perimeter", "m", 100.0, 0.0, 2000.0, "perimeter of the lateral projection (Isherwood)"),
    spec!("centroid", "m", 50.0, 0.0, 500.0, "lateral centroid from the bow (Isherwood)"),
    spec!("masts", "-", 1.0, 0.0, 20.0, "number of mast groups (Isherwood)"),
    spec!("ship_type", "-", 4.0, 1.0, 17.0, "Blendermann ship type 1..17"),
    spec!("s_l", "m", 0.0, -250.0, 250.0, "lateral centroid from midships, forward (Blendermann)"),
    spec!("s_h", "m", 5.0, 0.0, 100.0, "lateral centroid height above the waterline (Blendermann)"),
];

fn build_wind(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    use vesselsim_env::wind::{BlendermannShip, GustSpectrum, IsherwoodShip, Wind, WindCoefficients};
    check_keys_of(p, WIND_PARAMS, &["coefficients", "gust"])?;
    let v = |name: &str| number_of(p, spec_named(WIND_PARAMS, name));
    let isherwood = || -> Result<WindCoefficients, ParamError> {
        Ok(WindCoefficients::Isherwood(IsherwoodShip {
            loa: v("loa")?,
            beam: v("beam")?,
            a_lateral: v("a_lateral")?,
            a_transverse: v("a_frontal")?,
            a_superstructure: v("a_superstructure")?,
            perimeter: v("perimeter")?,
            centroid: v("centroid")?,
            masts: v("masts")?,
        }))
    };
    let coefficients = match p.get("coefficients") {
        None => isherwood()?,
        Some(crate::params::ParamValue::Text(t)) if t == "isherwood" => isherwood()?,
        Some(crate::params::ParamValue::Text(t)) if t == "blendermann" => {
            let ship_type = v("ship_type")?;
            if ship_type.fract() != 0.0 {
                return Err(ParamError::new("ship_type", format!("value {ship_type}: a whole number 1..17")));
            }
            WindCoefficients::Blendermann(BlendermannShip {
                ship_type: ship_type as usize - 1,
                a_frontal: v("a_frontal")?,
                a_lateral: v("a_lateral")?,
                loa: v("loa")?,
                s_l: v("s_l")?,
                s_h: v("s_h")?,
            })
        }
        Some(other) => {
            return Err(ParamError::new("coefficients", format!("{other}: allowed \"isherwood\", \"blendermann\"")))
        }
    };
    let gust = match p.get("gust") {
        None => None,
        Some(crate::params::ParamValue::Text(t)) if t == "harris" => Some(GustSpectrum::Harris),
        Some(crate::params::ParamValue::Text(t)) if t == "davenport" => Some(GustSpectrum::Davenport),
        Some(crate::params::ParamValue::Text(t)) if t == "norsok" => Some(GustSpectrum::Norsok),
        Some(other) => {
            return Err(ParamError::new("gust", format!("{other}: allowed \"harris\", \"davenport\", \"norsok\"")))
        }
    };
    let (speed, direction) = (v("speed")?, v("direction_deg")? * DEG);
    Ok(Box::new(match gust {
        None => Wind::new(speed, direction, coefficients),
        Some(g) => Wind::gusting(speed, direction, coefficients, g, 100),
    }))
}

const WF_PARAMS: &[ParamSpec] = &[
    spec!("omega0", "rad/s", 0.7, 0.01, 10.0, "(encounter) peak frequency of the wave-frequency motion"),
    spec!("lambda", "-", 0.1, 0.01, 2.0, "relative damping of the oscillators"),
    spec!("sigma_north", "m", 0.0, 0.0, 100.0, "RMS of the north offset"),
    spec!("sigma_east", "m", 0.0, 0.0, 100.0, "RMS of the east offset"),
    spec!("sigma_yaw_deg", "deg", 0.0, 0.0, 90.0, "RMS of the heading offset"),
];

fn build_wf_motion(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    check_keys_of(p, WF_PARAMS, &[])?;
    let v = |name: &str| number_of(p, spec_named(WF_PARAMS, name));
    vesselsim_env::wave_filter::WaveFrequencyMotion::new(
        v("omega0")?,
        v("lambda")?,
        [v("sigma_north")?, v("sigma_east")?, v("sigma_yaw_deg")? * DEG],
    )
    .map(|w| Box::new(w) as Box<dyn Disturbance>)
    .map_err(from_env)
}

/// Every disturbance kind.
pub static DISTURBANCES: &[DisturbanceEntry] = &[
    DisturbanceEntry {
        name: "current",
        description: "constant 2-D or 3-D ocean current in NED (relative-velocity hydrodynamics, Fossen 1994 eq. 3.11); profile = \"uniform\" | \"power_law\" | \"linear\" averages the profile over the draft",
        params: CURRENT_PARAMS,
        build: build_current,
    },
    DisturbanceEntry {
        name: "gauss_markov_current",
        description: "slowly varying current: Gauss-Markov speed and direction with limits (Fossen 1994 eqs. 3.127-3.128); limiter = \"reflect\" | \"clamp\"",
        params: GM_CURRENT_PARAMS,
        build: build_gm_current,
    },
    DisturbanceEntry {
        name: "waves",
        description: "irregular sea: spectrum = \"jonswap\" (exact normalisation; or fetch-limited from u10 and fetch) | \"torsethaugen\" (two-peak, exact); random frequencies and phases per vessel, or shared = true: one sea for the whole fleet group; records the elevation at the vessel; with length, beam, draft also applies first-order Froude-Krylov box loads (summed in SIMD lanes)",
        params: WAVES_PARAMS,
        build: build_waves,
    },
    DisturbanceEntry {
        name: "wind",
        description: "mean wind with Isherwood (1972) or Blendermann (1994) loads from the relative wind; coefficients = \"isherwood\" | \"blendermann\"; gust = \"harris\" | \"davenport\" | \"norsok\" (100 components)",
        params: WIND_PARAMS,
        build: build_wind,
    },
    DisturbanceEntry {
        name: "wave_frequency_motion",
        description: "wave-frequency motion added to the measured pose seen by controllers (y = y_L + y_H, Fossen 1994 eq. 3.68)",
        params: WF_PARAMS,
        build: build_wf_motion,
    },
];

/// Whether `params` ask for one realisation shared by the group (`shared = true`).
pub fn is_shared(params: &ParamMap) -> Result<bool, ParamError> {
    match params.get("shared") {
        None => Ok(false),
        Some(crate::params::ParamValue::Bool(b)) => Ok(*b),
        Some(other) => Err(ParamError::new("shared", format!("{other}: must be true or false"))),
    }
}

/// The disturbance `kind` of `params` as the template of a fleet group: with `shared = true`
/// (waves) its realisation is drawn now from the group's shared stream (`seed`, `group`, `slot` =
/// the disturbance's place in the group's list), so every vessel it is cloned to sails the same
/// sea; otherwise each clone draws its own from its vessel's stream on the first step.
pub fn group_disturbance(
    kind: &str,
    params: &ParamMap,
    seed: u64,
    group: u64,
    slot: u64,
) -> Result<Box<dyn Disturbance>, ParamError> {
    let mut d = checked_disturbance(kind, params)?;
    if is_shared(params)? {
        let mut rng = vesselsim_core::rng::stream(seed, vesselsim_core::rng::Purpose::Shared, group, slot);
        d.realise_shared(&mut rng);
    }
    Ok(d)
}

/// [`disturbance`], with `shared` refused (clearly) on a kind that has no realisation to share.
pub fn checked_disturbance(kind: &str, params: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    if params.contains_key("shared") && kind != "waves" {
        return Err(ParamError::new(
            "shared",
            format!("applies to waves (one sea for the group); a {kind}'s processes are each vessel's own"),
        ));
    }
    disturbance(kind, params)
}

/// The disturbance `kind` with parameters `params`.
pub fn disturbance(kind: &str, params: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    let entry = DISTURBANCES.iter().find(|d| d.name == kind).ok_or_else(|| {
        let names: Vec<_> = DISTURBANCES.iter().map(|d| d.name).collect();
        ParamError::new("type", format!("unknown disturbance '{kind}'; allowed: {}", names.join(", ")))
    })?;
    (entry.build)(params)
}
