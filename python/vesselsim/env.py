"""Environment: wave spectra, wind coefficients, wave loads and the wave filter as functions over
numpy arrays, and the disturbances a :class:`vesselsim.Fleet` or a scenario takes
(environment.md; Fossen 1994 ch. 3).

Examples
--------
>>> import numpy as np
>>> from vesselsim import env
>>> w = np.linspace(0.1, 3.0, 4)
>>> env.jonswap(w, hs=3.0, tp=9.0, gamma=3.3).shape
(4,)
>>> round(env.jonswap_moment(3.0, 9.0, 3.3, 0), 12)   # m0 = Hs^2/16 exactly
0.5625

A fleet in a JONSWAP sea with a gusting wind and a slowly varying current:

>>> import vesselsim
>>> fleet = vesselsim.Fleet("mariner", n=2, dt=0.1)
>>> fleet.add_disturbance(env.waves(hs=3.0, tp=9.0, length=160.0, beam=23.0, draft=8.0))
>>> fleet.add_disturbance(env.wind(speed=15.0, direction_deg=90.0, gust="harris"))
>>> fleet.add_disturbance(env.gauss_markov_current(speed=0.5, sigma=0.01))
>>> fleet.step(u=[0.0], steps=10)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

from vesselsim import _native

__all__ = [
    "Disturbance",
    "blendermann_coefficients",
    "current",
    "dnv_period_ratios",
    "fetch_limited_jonswap",
    "fetch_limited_sea_state",
    "froude_krylov_box",
    "gauss_markov_current",
    "gust_spectrum",
    "isherwood_coefficients",
    "ses_head_sea",
    "wave_filter",
    "wave_filter_lambda",
    "wave_frequency_motion",
    "waves",
    "wind",
    "jonswap",
    "jonswap_moment",
    "modified_pierson_moskowitz",
    "pierson_moskowitz",
    "torsethaugen",
    "wave_number",
]


def _omega(omega: npt.ArrayLike) -> np.ndarray:
    return np.ascontiguousarray(np.atleast_1d(np.asarray(omega, dtype=np.float64)))


def pierson_moskowitz(omega: npt.ArrayLike, wind_speed: float) -> np.ndarray:
    """Pierson–Moskowitz S(ω) (m²·s) for the mean wind speed at 19.5 m (m/s); ω in rad/s."""
    return _native.pierson_moskowitz_spectrum(_omega(omega), float(wind_speed))


def modified_pierson_moskowitz(
    omega: npt.ArrayLike,
    hs: float,
    tp: Optional[float] = None,
    t1: Optional[float] = None,
    tz: Optional[float] = None,
    ittc_rounded: bool = False,
) -> np.ndarray:
    """Modified Pierson–Moskowitz / ITTC S(ω) from H_s (m) and exactly one of the peak, mean or
    zero-crossing period (s); exact constants (m0 = H_s²/16) unless ``ittc_rounded``."""
    return _native.modified_pm_spectrum(_omega(omega), float(hs), tp, t1, tz, ittc_rounded)


def jonswap(
    omega: npt.ArrayLike, hs: float, tp: float, gamma: Optional[float] = None, normalisation: str = "exact"
) -> np.ndarray:
    """JONSWAP S(ω) (m²·s) from H_s (m), T_p (s) and γ (None: the DNV rule); normalisation
    ``"exact"`` (m0 = H_s²/16) or ``"dnv"`` (1 − 0.287 ln γ)."""
    return _native.jonswap_spectrum(_omega(omega), float(hs), float(tp), gamma, normalisation)


def jonswap_moment(hs: float, tp: float, gamma: float, n: int) -> float:
    """Spectral moment m_n (n = 0..3) of the exactly normalised JONSWAP spectrum."""
    return _native.jonswap_moment(float(hs), float(tp), float(gamma), int(n))


def torsethaugen(omega: npt.ArrayLike, hs: float, tp: float, variant: str = "1996", exact: bool = False) -> np.ndarray:
    """Torsethaugen two-peak S(ω) (m²·s) from H_s (m) and the primary peak period T_p (s):
    ``variant="1996"`` (MSS-compatible; ``exact=True`` makes m0 = H_s²/16) or ``"2004"``
    (Torsethaugen & Haver's simplified form)."""
    return _native.torsethaugen_spectrum(_omega(omega), float(hs), float(tp), variant, exact)


def wave_number(omega: npt.ArrayLike, depth: Optional[float] = None) -> np.ndarray:
    """Wave numbers k (rad/m) from the dispersion relation ω² = g k tanh(k h); deep water if
    ``depth`` is None."""
    return _native.wave_number(_omega(omega), depth)


def fetch_limited_jonswap(omega: npt.ArrayLike, u10: float, fetch: float) -> np.ndarray:
    """Fetch-limited JONSWAP S(ω) (m²·s; Hasselmann, γ = 3.3) for the wind speed at 10 m (m/s)
    over ``fetch`` (m); H_s is an output (:func:`fetch_limited_sea_state`)."""
    return _native.fetch_limited_jonswap_spectrum(_omega(omega), float(u10), float(fetch))


def fetch_limited_sea_state(u10: float, fetch: float) -> tuple[float, float]:
    """(H_s, T_p) of the fetch-limited JONSWAP sea (m, s).

    Examples
    --------
    >>> hs, tp = fetch_limited_sea_state(15.0, 100e3)
    >>> round(hs, 2), round(tp, 2)
    (2.9, 6.94)
    """
    return _native.fetch_limited_sea_state(float(u10), float(fetch))


def dnv_period_ratios(gamma: float) -> tuple[float, float]:
    """DNV's JONSWAP period ratios (Tz/Tp, T1/Tp) for 1 ≤ γ ≤ 7 (fits to the exact moments)."""
    return _native.dnv_period_ratios(float(gamma))


def isherwood_coefficients(
    gamma_rw: npt.ArrayLike,
    loa: float,
    beam: float,
    a_lateral: float,
    a_transverse: float,
    a_superstructure: float = 0.0,
    perimeter: float = 0.0,
    centroid: float = 0.0,
    masts: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Isherwood (1972) wind-load coefficients (C_X, C_Y, C_N) at relative wind angles γ_rw (rad;
    0 from ahead, +π/2 from port). Loads: X = ½ρV²C_X A_T, Y = ½ρV²C_Y A_L, N = ½ρV²C_N A_L L.
    Lengths in m, areas in m²; ``centroid`` from the bow."""
    return _native.isherwood_coefficients(
        _omega(gamma_rw),
        float(loa),
        float(beam),
        float(a_lateral),
        float(a_transverse),
        float(a_superstructure),
        float(perimeter),
        float(centroid),
        float(masts),
    )


def blendermann_coefficients(
    gamma_rw: npt.ArrayLike,
    ship_type: Union[str, int],
    a_frontal: float,
    a_lateral: float,
    loa: float,
    s_l: float = 0.0,
    s_h: float = 5.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Blendermann (1994) wind-load coefficients (C_X, C_Y, C_K, C_N) at γ_rw (rad) for
    ``ship_type`` (a name such as ``"container_loaded"`` or the row 1..17); ``s_l`` the lateral
    centroid forward of midships, ``s_h`` its height above the waterline (m)."""
    return _native.blendermann_coefficients(
        _omega(gamma_rw), str(ship_type), float(a_frontal), float(a_lateral), float(loa), float(s_l), float(s_h)
    )


def gust_spectrum(
    f: npt.ArrayLike, u10: float, kind: str = "harris", kappa: float = 0.0026, z: float = 10.0
) -> np.ndarray:
    """Gust spectrum S_f(f) ((m/s)²/Hz) at frequencies f (Hz): ``"harris"``, ``"davenport"``
    (mean wind U10, surface drag κ) or ``"norsok"`` (U0 at 10 m, height z in m)."""
    return _native.gust_spectrum(_omega(f), float(u10), str(kind), float(kappa), float(z))


def froude_krylov_box(
    k: npt.ArrayLike,
    chi: float,
    length: float,
    beam: float,
    draft: float,
    depth: Optional[float] = None,
    rho: float = 1025.0,
    g: float = 9.81,
) -> tuple[np.ndarray, np.ndarray]:
    """First-order Froude–Krylov coefficients of a box hull per metre of wave amplitude, for wave
    numbers k (rad/m) travelling at χ = μ − ψ (rad) relative to the bow: arrays (c_s, c_c) of shape
    (len(k), 6) over [X Y Z K M N]; the load of a component is A (c_s sin θ + c_c cos θ)."""
    return _native.froude_krylov_box(
        _omega(k), float(chi), float(length), float(beam), float(draft), depth, float(rho), float(g)
    )


def wave_filter(
    omega0: float, s_max: float, lam: float, h: float, scaling: str = "fossen", m0: Optional[float] = None
) -> dict[str, Any]:
    """The linear wave model h(s) = K_w s/(s² + 2λω₀s + ω₀²) (Fossen 1994 eq. 3.47) for a spectrum
    peaking at ω₀ (rad/s) with peak value ``s_max`` (m²·s), damping λ, noise scaling ``"fossen"``
    (q_w = 1), ``"one_sided"`` (q_w = π) or ``"variance"`` (Var y = ``m0``), discretised exactly at
    step h (s). Returns ``kw``, ``qw`` and the arrays ``A``, ``E``, ``Phi``, ``Q`` (so that the
    stationary covariance ``P`` is preserved at any h) and its Cholesky factor ``L``.

    Examples
    --------
    >>> d = wave_filter(0.7, 2.5, 0.1, h=0.5)
    >>> bool(np.allclose(d["Phi"] @ d["P"] @ d["Phi"].T + d["Q"], d["P"]))
    True
    """
    return _native.wave_filter(float(omega0), float(s_max), float(lam), float(h), str(scaling), m0)


def wave_filter_lambda(hs: float, tp: float, gamma: float = 3.3) -> float:
    """λ of the wave filter fitted to JONSWAP(H_s, T_p, γ) at ω₀ = 2π/T_p (continuous L2 fit)."""
    return _native.wave_filter_lambda(float(hs), float(tp), float(gamma))


def ses_head_sea(hs: float, tp: float, gamma: float = 3.3, seed: int = 0) -> dict[str, np.ndarray]:
    """A JONSWAP head sea (H_s m, T_p s, peak enhancement γ) for the ``ses`` model, whose waves
    are parameters: returns ``{"wave_amplitudes": ζ_i (m), "wave_phases": φ_i (rad)}`` on its 49
    VERES rows (ω₀ = 1.08–6.28 rad/s, trapezoid bins; the energy outside is cut), phases uniform
    from ``seed``. Pass it as ``params`` (the scenario key is a fleet's
    ``sea = { hs, tp, gamma, seed }``).

    Examples
    --------
    >>> import vesselsim
    >>> sea = ses_head_sea(0.3, 2.0, seed=1)
    >>> sea["wave_amplitudes"].shape
    (49,)
    >>> fleet = vesselsim.Fleet("ses", n=2, dt=0.01, params=sea)
    >>> fleet.step(steps=100)
    >>> bool(abs(fleet.state[0, 0]) > 0.0)   # the sea heaves the craft
    True
    """
    from vesselsim._fleet import _whole

    return _native.ses_head_sea(float(hs), float(tp), float(gamma), _whole("seed", seed))


@dataclass(frozen=True)
class Disturbance:
    """A disturbance by registry name and parameters, checked when made; pass it to
    :meth:`vesselsim.Fleet.add_disturbance` or put it in a scenario's ``disturbances`` list.
    ``vesselsim list`` (or :func:`vesselsim.catalogue`) shows every kind's parameters."""

    kind: str
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        _native.check_disturbance(self.kind, dict(self.params))

    def to_dict(self) -> dict[str, Any]:
        """The scenario-file form ``{"type": kind, **params}``."""
        return {"type": self.kind, **self.params}


def _given(**kw: Any) -> dict[str, Any]:
    return {k: v for k, v in kw.items() if v is not None}


def current(
    speed: float,
    direction_deg: float = 0.0,
    vertical: float = 0.0,
    profile: Optional[str] = None,
    draft: Optional[float] = None,
    water_depth: Optional[float] = None,
    layer_depth: Optional[float] = None,
) -> Disturbance:
    """Constant 2-D or 3-D current (m/s) towards ``direction_deg``, ``vertical`` positive down; with
    ``profile="power_law"`` (``water_depth``) or ``"linear"`` (``layer_depth``) ``speed`` is the
    surface speed and the craft feels the profile's average over its ``draft``.

    Examples
    --------
    >>> current(1.0, profile="power_law", water_depth=100.0, draft=10.0).kind
    'current'
    """
    return Disturbance(
        "current",
        _given(
            speed=speed,
            direction_deg=direction_deg,
            vertical=vertical,
            profile=profile,
            draft=draft,
            water_depth=water_depth,
            layer_depth=layer_depth,
        ),
    )


def gauss_markov_current(**params: Any) -> Disturbance:
    """Slowly varying current (Fossen 1994 eqs. 3.127–3.128): ``speed``, ``direction_deg``, ``mu``,
    ``sigma``, ``min_speed``, ``max_speed``, ``direction_mu``, ``direction_sigma_deg``,
    ``limiter`` (``"reflect"`` or ``"clamp"``)."""
    return Disturbance("gauss_markov_current", params)


def waves(**params: Any) -> Disturbance:
    """Irregular sea: ``hs``, ``tp``, ``gamma`` (JONSWAP), or ``u10`` and ``fetch`` (fetch-limited),
    or ``spectrum="torsethaugen"`` with ``hs``, ``tp``; ``direction_deg``, ``components``,
    ``spreading``, ``directions``; a box hull ``length``, ``beam``, ``draft`` adds Froude–Krylov
    loads and ``drift_time_constant`` second-order drift; ``shared=True`` gives every vessel of
    the fleet (or scenario group) one and the same sea, drawn from the seed, instead of each
    vessel its own."""
    return Disturbance("waves", params)


def wind(**params: Any) -> Disturbance:
    """Mean or gusting wind (``speed``, ``direction_deg`` towards, ``gust`` = ``"harris"`` |
    ``"davenport"`` | ``"norsok"``) with Isherwood or Blendermann loads (``coefficients``) from the
    ship's dimensions and projected areas."""
    return Disturbance("wind", params)


def wave_frequency_motion(**params: Any) -> Disturbance:
    """Wave-frequency motion added to the measured pose controllers see (y = y_L + y_H, Fossen
    1994 eq. 3.68): ``omega0``, ``lambda``, ``sigma_north``, ``sigma_east``, ``sigma_yaw_deg``."""
    return Disturbance("wave_frequency_motion", params)
