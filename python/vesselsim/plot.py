"""Matplotlib figures of trials and runs, in the style of MSS: tracks with north up and east to
the right, heading and rudder histories, spiral curves, wave spectra.

Needs matplotlib (``pip install "vesselsim[plot]"``). Every function draws into ``ax`` (a new
figure if None) and returns the axes it drew into.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import vesselsim
>>> from vesselsim import plot
>>> ax = plot.turning_circle(vesselsim.trial("turn", rudder_deg=35.0))
>>> ax.get_xlabel(), ax.get_ylabel()
('East y (m)', 'North x (m)')
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Optional

import numpy as np
import numpy.typing as npt

__all__ = ["spectrum", "spiral", "tracks", "turning_circle", "zigzag"]


def _axes(ax: Any, rows: int = 1) -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised only without matplotlib
        raise ImportError('vesselsim.plot needs matplotlib: pip install "vesselsim[plot]"') from e
    if ax is not None:
        return ax
    _, new = plt.subplots(rows, 1, sharex=rows > 1, figsize=(7, 5 if rows == 1 else 6))
    return new


def turning_circle(result: Mapping[str, Any], ax: Any = None) -> Any:
    """The track of a ``trial("turn")`` (north up, east right, equal scales) with advance,
    transfer and tactical diameter marked."""
    ax = _axes(ax)
    tr = result["trajectory"]
    ax.plot(tr["y"], tr["x"], label=f'{result["vessel"]}, rudder {result["rudder_deg"]:g} deg')
    psi0 = float(tr["psi"][0])
    for key, label in (("advance", "advance"), ("tactical_diameter", "tactical diameter")):
        if result.get(key) is not None:
            if key == "advance":
                ax.axhline(result[key] * math.cos(psi0), ls=":", lw=0.8, color="0.4")
                ax.annotate(f"{label} {result[key]:.0f} m", (0.0, result[key]), fontsize=8)
            else:
                y = result["direction"] * result[key]
                ax.axvline(y, ls=":", lw=0.8, color="0.4")
                ax.annotate(f"{label} {result[key]:.0f} m", (y, 0.0), fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East y (m)")
    ax.set_ylabel("North x (m)")
    ax.set_title("Turning circle")
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    return ax


def zigzag(result: Mapping[str, Any], ax: Any = None) -> Any:
    """Heading and rudder (deg) against time for a ``trial("zigzag")``; the switching headings
    dashed."""
    ax = _axes(ax)
    tr = result["trajectory"]
    psi0 = float(tr["psi"][0])
    ax.plot(tr["t"], np.degrees(tr["psi"] - psi0), label="heading change (deg)")
    ax.plot(tr["t"], np.degrees(tr["rudder"]), label="rudder (deg)")
    sw = result.get("switch_deg")
    if sw is not None:
        for s in (sw, -sw):
            ax.axhline(s, ls="--", lw=0.6, color="0.5")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("deg")
    ax.set_title(f'{result["vessel"]} {result.get("rudder_deg", 0):g}/{sw:g} zig-zag' if sw is not None else "zig-zag")
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    return ax


def spiral(result: Mapping[str, Any], ax: Any = None) -> Any:
    """Yaw rate against rudder for a ``trial("spiral")`` (points in order, joined) or a
    ``trial("bech")`` curve with its fold points."""
    ax = _axes(ax)
    pts = result["points"]
    d = np.array([p["rudder_deg"] for p in pts])
    r = np.array([p["r_deg_s"] for p in pts])
    if "folds" in result:
        ax.plot(d, r, label="steady turns (Bech)")
        for f in result["folds"]:
            ax.plot(f["rudder_deg"], f["r_deg_s"], "o", color="C3")
    else:
        ax.plot(d, r, "o-", ms=3, label="end of each hold (Dieudonné)")
    ax.axhline(0.0, lw=0.5, color="0.3")
    ax.axvline(0.0, lw=0.5, color="0.3")
    ax.set_xlabel("rudder (deg)")
    ax.set_ylabel("yaw rate (deg/s)")
    ax.set_title("Spiral")
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    return ax


def tracks(data: Mapping[str, Mapping[str, np.ndarray]], ax: Any = None, limit: Optional[int] = None) -> Any:
    """The tracks of every vessel in a :func:`vesselsim.read_mcap` result (north up, east
    right); at most ``limit`` vessels."""
    ax = _axes(ax)
    topics = sorted(t for t in data if t.endswith("/state") and "x" in data[t] and "y" in data[t])
    for topic in topics[:limit]:
        ax.plot(data[topic]["y"], data[topic]["x"], lw=0.8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East y (m)")
    ax.set_ylabel("North x (m)")
    ax.set_title(f"{min(len(topics), limit or len(topics))} tracks")
    ax.grid(True, lw=0.3)
    return ax


def spectrum(
    omega: npt.ArrayLike, s: npt.ArrayLike, ax: Any = None, label: Optional[str] = None,
    hs: Optional[float] = None,
) -> Any:
    """A wave spectrum S(ω) (m²·s) against ω (rad/s); with ``hs`` the title states H_s."""
    ax = _axes(ax)
    ax.plot(np.asarray(omega, dtype=float), np.asarray(s, dtype=float), label=label)
    ax.set_xlabel("ω (rad/s)")
    ax.set_ylabel("S(ω) (m² s)")
    ax.set_title("Wave spectrum" + (f", H_s = {hs:g} m" if hs is not None else ""))
    ax.grid(True, lw=0.3)
    if label is not None:
        ax.legend(loc="best", fontsize=8)
    return ax
