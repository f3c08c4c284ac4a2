"""Environment: wave spectra as functions over numpy arrays (environment.md §2).

Examples
--------
>>> import numpy as np
>>> from vesselsim import env
>>> w = np.linspace(0.1, 3.0, 4)
>>> env.jonswap(w, hs=3.0, tp=9.0, gamma=3.3).shape
(4,)
>>> round(env.jonswap_moment(3.0, 9.0, 3.3, 0), 12)   # m0 = Hs^2/16 exactly
0.5625
"""

from __future__ import annotations

from typing import Optional

import numpy as np
import numpy.typing as npt

from vesselsim import _native

__all__ = [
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
