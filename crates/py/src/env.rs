//! `vesselsim._native` environment functions: wave spectra over numpy arrays.

use crate::errors::param_error;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use vesselsim::env::spectra::{
    bretschneider, dnv_gamma, modified_pm, pierson_moskowitz, spectral_moment, Jonswap, JonswapNormalisation,
    SpectrumPeriod,
};

fn positive(name: &str, v: f64) -> PyResult<f64> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(param_error(format!("{name} = {v}: must be > 0")))
    }
}

fn map<'py>(
    py: Python<'py>,
    w: PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64) -> f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let w = w.as_slice().map_err(|_| param_error("omega: array must be contiguous"))?;
    let out: Vec<f64> = w.iter().map(|&x| f(x)).collect();
    Ok(PyArray1::from_vec(py, out))
}

/// Pierson–Moskowitz S(ω) for the mean wind speed at 19.5 m (m/s).
#[pyfunction]
pub fn pierson_moskowitz_spectrum<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    wind_speed: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (a, b) = pierson_moskowitz(positive("wind_speed", wind_speed)?);
    map(py, omega, |w| bretschneider(a, b, w))
}

/// Modified Pierson–Moskowitz / ITTC S(ω) from H_s and one of tp, t1, tz.
#[pyfunction]
#[pyo3(signature = (omega, hs, tp=None, t1=None, tz=None, ittc_rounded=false))]
pub fn modified_pm_spectrum<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    hs: f64,
    tp: Option<f64>,
    t1: Option<f64>,
    tz: Option<f64>,
    ittc_rounded: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let period = match (tp, t1, tz) {
        (Some(t), None, None) => SpectrumPeriod::Peak(positive("tp", t)?),
        (None, Some(t), None) => SpectrumPeriod::Mean(positive("t1", t)?),
        (None, None, Some(t)) => SpectrumPeriod::ZeroCrossing(positive("tz", t)?),
        _ => return Err(param_error("give exactly one of tp, t1, tz")),
    };
    let (a, b) = modified_pm(positive("hs", hs)?, period, ittc_rounded);
    map(py, omega, |w| bretschneider(a, b, w))
}

/// JONSWAP S(ω) from H_s, Tp, γ (None: the DNV rule) and the normalisation ("exact" or "dnv").
#[pyfunction]
#[pyo3(signature = (omega, hs, tp, gamma=None, normalisation="exact"))]
pub fn jonswap_spectrum<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    hs: f64,
    tp: f64,
    gamma: Option<f64>,
    normalisation: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let norm = match normalisation {
        "exact" => JonswapNormalisation::Exact,
        "dnv" => JonswapNormalisation::Dnv,
        other => return Err(param_error(format!("normalisation '{other}': allowed 'exact', 'dnv'"))),
    };
    let (hs, tp) = (positive("hs", hs)?, positive("tp", tp)?);
    let g = gamma.unwrap_or_else(|| dnv_gamma(hs, tp));
    let j = Jonswap::new(hs, tp, g, norm).map_err(param_error)?;
    map(py, omega, |w| j.density(w))
}

/// Spectral moment m_n of a JONSWAP(H_s, Tp, γ) spectrum (exact normalisation), for checks.
#[pyfunction]
pub fn jonswap_moment(hs: f64, tp: f64, gamma: f64, n: i32) -> PyResult<f64> {
    if !(0..4).contains(&n) {
        return Err(param_error(format!("n = {n}: allowed 0..3 (m4 diverges)")));
    }
    let j = Jonswap::new(positive("hs", hs)?, positive("tp", tp)?, gamma, JonswapNormalisation::Exact)
        .map_err(param_error)?;
    Ok(spectral_moment(&|w| j.density(w), n, j.peak_frequency()))
}

/// Torsethaugen two-peak S(ω): the 1996 form (optionally with exact normalisation) or the
/// simplified 2004 form.
#[pyfunction]
#[pyo3(signature = (omega, hs, tp, variant="1996", exact=false))]
pub fn torsethaugen_spectrum<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    hs: f64,
    tp: f64,
    variant: &str,
    exact: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    match variant {
        "1996" => {
            let t = vesselsim::env::spectra::Torsethaugen::new(hs, tp, exact).map_err(param_error)?;
            map(py, omega, |w| t.density(w))
        }
        "2004" => {
            let t = vesselsim::env::spectra::TorsethaugenHaver::new(hs, tp).map_err(param_error)?;
            map(py, omega, |w| t.density(w))
        }
        other => Err(param_error(format!("variant '{other}': allowed '1996', '2004'"))),
    }
}

/// Wave numbers k (rad/m) for circular frequencies ω (rad/s) in depth h (m; None: deep water).
#[pyfunction]
#[pyo3(signature = (omega, depth=None))]
pub fn wave_number<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    depth: Option<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    if let Some(h) = depth {
        positive("depth", h)?;
    }
    map(py, omega, |w| vesselsim::env::waves::wave_number(w, depth, vesselsim::env::spectra::G))
}
