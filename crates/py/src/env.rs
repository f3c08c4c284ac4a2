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
    if let Some((i, x)) = w.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(param_error(format!("omega[{i}] = {x}: must be finite")));
    }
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

/// Fetch-limited JONSWAP S(ω) for wind speed U10 (m/s) over fetch F (m).
#[pyfunction]
pub fn fetch_limited_jonswap_spectrum<'py>(
    py: Python<'py>,
    omega: PyReadonlyArray1<'py, f64>,
    u10: f64,
    fetch: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let f = vesselsim::env::spectra::FetchLimitedJonswap::new(u10, fetch).map_err(param_error)?;
    map(py, omega, |w| f.density(w))
}

/// (H_s, T_p) of the fetch-limited JONSWAP sea for U10 (m/s) and fetch (m).
#[pyfunction]
pub fn fetch_limited_sea_state(u10: f64, fetch: f64) -> PyResult<(f64, f64)> {
    let f = vesselsim::env::spectra::FetchLimitedJonswap::new(u10, fetch).map_err(param_error)?;
    Ok((f.significant_height(), f.peak_period()))
}

/// DNV's JONSWAP period ratios (Tz/Tp, T1/Tp) for γ in [1, 7].
#[pyfunction]
pub fn dnv_period_ratios(gamma: f64) -> PyResult<(f64, f64)> {
    if !(1.0..=7.0).contains(&gamma) {
        return Err(param_error(format!("gamma = {gamma}: the DNV fits hold for [1, 7]")));
    }
    Ok(vesselsim::env::spectra::dnv_period_ratios(gamma))
}

fn angles<'py>(a: &PyReadonlyArray1<'py, f64>) -> PyResult<Vec<f64>> {
    let s = a.as_slice().map_err(|_| param_error("gamma_rw: array must be contiguous"))?;
    if let Some(bad) = s.iter().find(|v| !v.is_finite()) {
        return Err(param_error(format!("gamma_rw: value {bad} is not finite")));
    }
    Ok(s.to_vec())
}

/// Isherwood (1972) wind coefficients (C_X, C_Y, C_N) at relative wind angles γ_rw (rad).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[allow(clippy::type_complexity)]
pub fn isherwood_coefficients<'py>(
    py: Python<'py>,
    gamma_rw: PyReadonlyArray1<'py, f64>,
    loa: f64,
    beam: f64,
    a_lateral: f64,
    a_transverse: f64,
    a_superstructure: f64,
    perimeter: f64,
    centroid: f64,
    masts: f64,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    let nonneg = |name: &str, v: f64| {
        if v >= 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(param_error(format!("{name} = {v}: must be >= 0")))
        }
    };
    let ship = vesselsim::env::wind::IsherwoodShip {
        loa: positive("loa", loa)?,
        beam: positive("beam", beam)?,
        a_lateral: positive("a_lateral", a_lateral)?,
        a_transverse: positive("a_transverse", a_transverse)?,
        a_superstructure: nonneg("a_superstructure", a_superstructure)?,
        perimeter: nonneg("perimeter", perimeter)?,
        centroid: nonneg("centroid", centroid)?,
        masts: nonneg("masts", masts)?,
    };
    let g = angles(&gamma_rw)?;
    let c: Vec<(f64, f64, f64)> = g.iter().map(|&x| vesselsim::env::wind::isherwood(&ship, x)).collect();
    Ok((
        PyArray1::from_iter(py, c.iter().map(|v| v.0)),
        PyArray1::from_iter(py, c.iter().map(|v| v.1)),
        PyArray1::from_iter(py, c.iter().map(|v| v.2)),
    ))
}

/// Blendermann (1994) wind coefficients (C_X, C_Y, C_K, C_N) at γ_rw (rad) for a ship type
/// (name or 1-based row number).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[allow(clippy::type_complexity)]
pub fn blendermann_coefficients<'py>(
    py: Python<'py>,
    gamma_rw: PyReadonlyArray1<'py, f64>,
    ship_type: &str,
    a_frontal: f64,
    a_lateral: f64,
    loa: f64,
    s_l: f64,
    s_h: f64,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
)> {
    use vesselsim::env::wind::BLENDERMANN_TYPES;
    let row = BLENDERMANN_TYPES
        .iter()
        .position(|(name, _)| *name == ship_type)
        .or_else(|| ship_type.parse::<usize>().ok().filter(|k| (1..=17).contains(k)).map(|k| k - 1))
        .ok_or_else(|| {
            let names: Vec<&str> = BLENDERMANN_TYPES.iter().map(|(n, _)| *n).collect();
            param_error(format!("ship_type '{ship_type}': allowed 1..17 or one of {}", names.join(", ")))
        })?;
    if !s_l.is_finite() {
        return Err(param_error(format!("s_l = {s_l}: must be finite")));
    }
    let ship = vesselsim::env::wind::BlendermannShip {
        ship_type: row,
        a_frontal: positive("a_frontal", a_frontal)?,
        a_lateral: positive("a_lateral", a_lateral)?,
        loa: positive("loa", loa)?,
        s_l,
        s_h: positive("s_h", s_h)?,
    };
    let g = angles(&gamma_rw)?;
    let c: Vec<(f64, f64, f64, f64)> = g.iter().map(|&x| vesselsim::env::wind::blendermann(&ship, x)).collect();
    Ok((
        PyArray1::from_iter(py, c.iter().map(|v| v.0)),
        PyArray1::from_iter(py, c.iter().map(|v| v.1)),
        PyArray1::from_iter(py, c.iter().map(|v| v.2)),
        PyArray1::from_iter(py, c.iter().map(|v| v.3)),
    ))
}

/// Gust spectrum S_f(f) ((m/s)²/Hz) at frequencies f (Hz): "harris" / "davenport" (U10, κ) or
/// "norsok" (U0 at 10 m, height z).
#[pyfunction]
#[pyo3(signature = (f, u10, kind, kappa=0.0026, z=10.0))]
pub fn gust_spectrum<'py>(
    py: Python<'py>,
    f: PyReadonlyArray1<'py, f64>,
    u10: f64,
    kind: &str,
    kappa: f64,
    z: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    use vesselsim::env::wind::{davenport, harris, norsok};
    let (u, k, z) = (positive("u10", u10)?, positive("kappa", kappa)?, positive("z", z)?);
    let g = |x: f64, s: fn(f64, f64, f64) -> f64, a: f64| if x <= 0.0 { 0.0 } else { s(x, u, a) };
    match kind {
        "harris" => map(py, f, |x| g(x, harris, k)),
        "davenport" => map(py, f, |x| g(x, davenport, k)),
        "norsok" => map(py, f, |x| g(x, norsok, z)),
        other => Err(param_error(format!("kind '{other}': allowed 'harris', 'davenport', 'norsok'"))),
    }
}

/// Froude–Krylov coefficients of a box hull per unit wave amplitude for wave numbers k (rad/m) at
/// χ = μ − ψ (rad): (c_s, c_c), each (n, 6) over [X Y Z K M N].
#[pyfunction]
#[pyo3(signature = (k, chi, length, beam, draft, depth=None, rho=1025.0, g=9.81))]
#[allow(clippy::too_many_arguments)]
#[allow(clippy::type_complexity)]
pub fn froude_krylov_box<'py>(
    py: Python<'py>,
    k: PyReadonlyArray1<'py, f64>,
    chi: f64,
    length: f64,
    beam: f64,
    draft: f64,
    depth: Option<f64>,
    rho: f64,
    g: f64,
) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, Bound<'py, numpy::PyArray2<f64>>)> {
    let hull = vesselsim::env::wave_loads::BoxHull {
        length: positive("length", length)?,
        beam: positive("beam", beam)?,
        draft: positive("draft", draft)?,
        depth: depth.map(|h| positive("depth", h)).transpose()?,
        rho: positive("rho", rho)?,
        g: positive("g", g)?,
    };
    if let Some(h) = depth {
        if draft >= h {
            return Err(param_error(format!("draft = {draft}: must be < depth {h}")));
        }
    }
    if !chi.is_finite() {
        return Err(param_error(format!("chi = {chi}: must be finite")));
    }
    let ks = k.as_slice().map_err(|_| param_error("k: array must be contiguous"))?;
    let (s, c) = chi.sin_cos();
    let mut cs = Vec::with_capacity(ks.len());
    let mut cc = Vec::with_capacity(ks.len());
    for &kk in ks {
        let kk = positive("k", kk)?;
        let (a, b) = hull.coefficients(kk, &hull.depth_factors(kk), c, s);
        cs.push(a.to_vec());
        cc.push(b.to_vec());
    }
    let to2 = |v: Vec<Vec<f64>>| {
        numpy::PyArray2::from_vec2(py, &v).map_err(|e| param_error(format!("internal shape error: {e}")))
    };
    if ks.is_empty() {
        return Ok((numpy::PyArray2::zeros(py, [0, 6], false), numpy::PyArray2::zeros(py, [0, 6], false)));
    }
    Ok((to2(cs)?, to2(cc)?))
}

/// The linear wave model (shaping filter) for a spectrum peaking at ω₀ with peak value S_max,
/// damping λ and scaling ("fossen", "one_sided", or "variance" with m0), discretised at h (s):
/// returns a dict with kw, qw, A, E, Phi, Q, L and P (stationary covariance).
#[pyfunction]
#[pyo3(signature = (omega0, s_max, lam, h, scaling="fossen", m0=None))]
pub fn wave_filter<'py>(
    py: Python<'py>,
    omega0: f64,
    s_max: f64,
    lam: f64,
    h: f64,
    scaling: &str,
    m0: Option<f64>,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    use vesselsim::env::wave_filter::{WaveFilter, WaveFilterScaling};
    let scaling = match (scaling, m0) {
        ("fossen", None) => WaveFilterScaling::Fossen,
        ("one_sided", None) => WaveFilterScaling::OneSided,
        ("variance", Some(m)) => WaveFilterScaling::Variance(positive("m0", m)?),
        ("variance", None) => return Err(param_error("scaling 'variance' needs m0")),
        ("fossen" | "one_sided", Some(_)) => return Err(param_error("m0 is only for scaling 'variance'")),
        (other, _) => return Err(param_error(format!("scaling '{other}': allowed 'fossen', 'one_sided', 'variance'"))),
    };
    let h = positive("h", h)?;
    let f = WaveFilter::new(omega0, s_max, lam, scaling).map_err(param_error)?;
    let (phi, q, l) = f.discretise(h);
    let p = f.stationary_covariance();
    let m2 = |m: vesselsim::core::nalgebra::Matrix2<f64>| vec![vec![m[(0, 0)], m[(0, 1)]], vec![m[(1, 0)], m[(1, 1)]]];
    let d = pyo3::types::PyDict::new(py);
    d.set_item("kw", f.kw)?;
    d.set_item("qw", f.qw)?;
    let a = vec![vec![0.0, 1.0], vec![-omega0 * omega0, -2.0 * lam * omega0]];
    for (name, v) in [("A", a), ("Phi", m2(phi)), ("Q", m2(q)), ("L", m2(l)), ("P", m2(p))] {
        d.set_item(name, numpy::PyArray2::from_vec2(py, &v).map_err(|e| param_error(format!("{e}")))?)?;
    }
    d.set_item("E", numpy::PyArray1::from_vec(py, vec![0.0, f.kw]))?;
    Ok(d)
}

/// λ of the wave filter fitted to a JONSWAP(H_s, T_p, γ) spectrum at ω₀ = ω_p (§4.1).
#[pyfunction]
pub fn wave_filter_lambda(hs: f64, tp: f64, gamma: f64) -> PyResult<f64> {
    let j = Jonswap::new(positive("hs", hs)?, positive("tp", tp)?, gamma, JonswapNormalisation::Exact)
        .map_err(param_error)?;
    Ok(vesselsim::env::wave_filter::fit_lambda(&|w| j.density(w), j.peak_frequency()))
}

/// A JONSWAP head sea on the SES's VERES rows: `ses`'s `wave_amplitudes` (m) and
/// `wave_phases` (rad) as a dict of arrays (`vesselsim::seas::ses_head_sea`).
#[pyfunction]
pub fn ses_head_sea<'py>(
    py: Python<'py>,
    hs: f64,
    tp: f64,
    gamma: f64,
    seed: u64,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let p = vesselsim::seas::ses_head_sea(hs, tp, gamma, seed).map_err(crate::errors::PyVsError::from)?;
    let d = pyo3::types::PyDict::new(py);
    for (k, v) in p {
        if let vesselsim::params::ParamValue::List(x) = v {
            d.set_item(k, PyArray1::from_vec(py, x))?;
        }
    }
    Ok(d)
}
