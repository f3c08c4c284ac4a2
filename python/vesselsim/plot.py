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

__all__ = ["animate_tracks", "spectrum", "spiral", "timeseries", "tracks", "turning_circle", "zigzag"]


def _axes(ax: Any, rows: int = 1) -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - exercised only without matplotlib
        raise ImportError('vesselsim.plot needs matplotlib: pip install "vesselsim[plot]"') from e
    if ax is not None:
        return ax
    _, new = plt.subplots(rows, 1, sharex=rows > 1, figsize=(7, 5 if rows == 1 else 6))
    return new


def _track_marks(ax: Any, north: np.ndarray, east: np.ndarray, psi: Optional[np.ndarray], color: Any,
                 arrows: int = 6) -> None:
    """Start (circle) and end (square) markers and heading arrows along a track."""
    ax.scatter([east[0]], [north[0]], marker="o", s=16, color=color, zorder=3)
    ax.scatter([east[-1]], [north[-1]], marker="s", s=16, color=color, zorder=3)
    if psi is not None and len(north) > 2 and arrows > 0:
        span = max(float(np.ptp(north)), float(np.ptp(east)), 1e-9)
        k = np.linspace(0, len(north) - 1, arrows + 2).astype(int)[1:-1]
        ax.quiver(east[k], north[k], np.sin(psi[k]), np.cos(psi[k]), color=color, angles="xy",
                  scale_units="xy", scale=1.0 / (0.06 * span), width=0.004)


def turning_circle(result: Mapping[str, Any], ax: Any = None) -> Any:
    """The track of a ``trial("turn")`` (north up, east right, equal scales) with start and end
    markers, heading arrows, and advance, transfer and tactical diameter marked (labels kept
    inside the axes)."""
    ax = _axes(ax)
    tr = result["trajectory"]
    north, east = np.asarray(tr["x"], float), np.asarray(tr["y"], float)
    (line,) = ax.plot(east, north, label=f'{result["vessel"]}, rudder {result["rudder_deg"]:g} deg')
    _track_marks(ax, north, east, np.asarray(tr["psi"], float), line.get_color())
    psi0 = float(tr["psi"][0])
    box = {"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.8}
    if result.get("advance") is not None:
        a = result["advance"] * math.cos(psi0)
        ax.axhline(a, ls=":", lw=0.8, color="0.4")
        ax.annotate(f'advance {result["advance"]:.0f} m', xy=(0.02, a), xycoords=("axes fraction", "data"),
                    va="bottom", fontsize=8, bbox=box)
    if result.get("transfer") is not None:
        # at 90 deg of heading change: north = advance, east = transfer (to the turn's side)
        y = result["direction"] * result["transfer"]
        at = result["advance"] * math.cos(psi0) if result.get("advance") is not None else 0.0
        ax.plot([0.0, y], [at, at], "-", lw=0.8, color="C2")
        ax.annotate(f'transfer {result["transfer"]:.0f} m', xy=(0.5 * y, at), ha="center", va="top",
                    fontsize=8, color="C2", bbox=box)
    if result.get("tactical_diameter") is not None:
        y = result["direction"] * result["tactical_diameter"]
        ax.axvline(y, ls=":", lw=0.8, color="0.4")
        ax.annotate(f'tactical diameter {result["tactical_diameter"]:.0f} m', xy=(y, 0.02),
                    xycoords=("data", "axes fraction"), rotation=90, ha="right" if y > 0 else "left",
                    va="bottom", fontsize=8, bbox=box)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("East y (m)")
    ax.set_ylabel("North x (m)")
    ax.set_title(f'Turning circle: {result["vessel"]}')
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
        # the sweep direction: an arrow on each leg of the spiral, in the order it was run
        for k in np.linspace(0, len(d) - 2, min(6, max(len(d) - 1, 0))).astype(int) if len(d) > 1 else []:
            ax.annotate("", xy=(d[k + 1], r[k + 1]), xytext=(d[k], r[k]),
                        arrowprops={"arrowstyle": "->", "color": "C1", "lw": 1.0})
    ax.axhline(0.0, lw=0.5, color="0.3")
    ax.axvline(0.0, lw=0.5, color="0.3")
    ax.set_xlabel("rudder (deg)")
    ax.set_ylabel("yaw rate (deg/s)")
    ax.set_title(f'Spiral: {result["vessel"]}' if "vessel" in result else "Spiral")
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    return ax


def tracks(data: Mapping[str, Mapping[str, np.ndarray]], ax: Any = None, limit: Optional[int] = None) -> Any:
    """The tracks of every vessel in a :func:`vesselsim.read_mcap` result (north up, east
    right), each with start (circle) and end (square) markers and heading arrows; at most
    ``limit`` vessels."""
    ax = _axes(ax)
    topics = sorted(t for t in data if t.endswith("/state") and "x" in data[t] and "y" in data[t])
    for topic in topics[:limit]:
        d = data[topic]
        (line,) = ax.plot(d["y"], d["x"], lw=0.8)
        _track_marks(ax, np.asarray(d["x"], float), np.asarray(d["y"], float),
                     np.asarray(d["psi"], float) if "psi" in d else None, line.get_color(), arrows=3)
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


def _series(source: Any, topic: Optional[str], vessel: int) -> tuple[np.ndarray, dict[str, np.ndarray], str]:
    """(t, {field: values}, title) of a History's vessel or a read_mcap topic."""
    if hasattr(source, "state_names") and hasattr(source, "t"):
        n = source.state.shape[1]
        if not 0 <= vessel < n:
            raise IndexError(f"vessel {vessel}: the history holds vessels 0..{n - 1}")
        cols = {name: source.state[:, vessel, j] for j, name in enumerate(source.state_names)}
        for j, name in enumerate(source.input_names):
            cols.setdefault(name, source.inputs[:, vessel, j])
        return np.asarray(source.t), cols, f"vessel {vessel}"
    if topic is None:
        states = sorted(k for k in source if k.endswith("/state"))
        if not states:
            raise ValueError(f"no /state topic to plot; topics: {sorted(source)}")
        topic = states[0]
    if topic not in source:
        raise ValueError(f"topic {topic!r} not in the data; topics: {sorted(source)}")
    d = source[topic]
    t = d["t"] if "t" in d else d["log_time"] - d["log_time"][0]
    return np.asarray(t), dict(d), topic


def timeseries(source: Any, fields: Optional[list[str]] = None, topic: Optional[str] = None, vessel: int = 0,
               ax: Any = None) -> Any:
    """Time series of a run: ``fields`` of a :class:`vesselsim.History` vessel or of a
    :func:`vesselsim.read_mcap` topic (default: its first ``/state`` topic), one panel per field,
    angles (``psi``, ``phi``, ``theta``, rudder and plane angles, rates) in degrees as MSS plots
    them.

    Parameters
    ----------
    source : History or dict
        ``fleet.step(..., record_every=k)`` or ``read_mcap(path)``.
    fields : list of str, optional
        Names to plot (default: the model's states, at most 6).
    topic : str, optional
        The read_mcap topic.
    vessel : int
        The History's vessel.
    ax : array of Axes, optional
        One axes per field.
    """
    t, cols, title = _series(source, topic, vessel)
    skip = {"t", "log_time", "diverged"}
    if fields is None:
        fields = [k for k in cols if k not in skip and "." not in k][:6]
    missing = [f for f in fields if f not in cols]
    if missing:
        raise ValueError(f"fields {missing} not in {title}; fields: {sorted(k for k in cols if k not in skip)}")
    axes = _axes(ax, rows=len(fields)) if ax is None else ax
    axes = np.atleast_1d(axes)
    angular = ("psi", "phi", "theta", "delta", "delta_c", "r", "p", "q")
    for a, f in zip(axes, fields):
        y = np.asarray(cols[f], float)
        deg = f in angular or f.endswith("_rad")
        a.plot(t, np.degrees(y) if deg else y, lw=0.9)
        a.set_ylabel(f"{f} (deg{'/s' if f in ('r', 'p', 'q') else ''})" if deg else f)
        a.grid(True, lw=0.3)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(title)
    return axes


def animate_tracks(source: Any, path: Any, fps: int = 20, frames: int = 200, tail: Optional[int] = None,
                   limit: Optional[int] = 50) -> Any:
    """An animation of a fleet's tracks (north up, east right) written to ``path``: ``.gif``
    (Pillow) or ``.mp4`` (needs ffmpeg). ``source``: a :class:`vesselsim.History` or a
    :func:`vesselsim.read_mcap` result; ``frames`` samples of the run, ``tail`` samples of track
    behind each vessel (None: all), at most ``limit`` vessels. Returns the path.
    """
    import os

    import matplotlib.pyplot as plt
    from matplotlib import animation

    if hasattr(source, "eta"):
        north, east, psi = (np.asarray(source.eta[:, :limit, k], float) for k in (0, 1, 5))
    else:
        topics = sorted(k for k in source if k.endswith("/state") and "x" in source[k])[:limit]
        if not topics:
            raise ValueError(f"no /state topic with x and y; topics: {sorted(source)}")
        n = min(len(source[k]["x"]) for k in topics)
        north = np.stack([source[k]["x"][:n] for k in topics], axis=1)
        east = np.stack([source[k]["y"][:n] for k in topics], axis=1)
        psi = np.stack([source[k]["psi"][:n] if "psi" in source[k] else np.zeros(n) for k in topics], axis=1)
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in (".gif", ".mp4"):
        raise ValueError(f"path {os.fspath(path)!r}: give a .gif or .mp4 file")
    k, m = north.shape
    idx = np.unique(np.linspace(0, k - 1, max(2, min(frames, k))).astype(int))
    fig, ax = plt.subplots(figsize=(6, 6))
    pad = 0.05 * max(float(np.ptp(north)), float(np.ptp(east)), 1.0)
    ax.set_xlim(east.min() - pad, east.max() + pad)
    ax.set_ylim(north.min() - pad, north.max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("East y (m)")
    ax.set_ylabel("North x (m)")
    ax.grid(True, lw=0.3)
    lines = [ax.plot([], [], lw=0.8)[0] for _ in range(m)]
    heads = ax.scatter(east[0], north[0], s=12, c=[ln.get_color() for ln in lines], zorder=3)
    title = ax.set_title("")

    def draw(j: int) -> list[Any]:
        i = idx[j]
        lo = 0 if tail is None else max(0, i - tail)
        for v, ln in enumerate(lines):
            ln.set_data(east[lo:i + 1, v], north[lo:i + 1, v])
        heads.set_offsets(np.column_stack([east[i], north[i]]))
        title.set_text(f"{m} vessels, sample {i + 1}/{k}")
        return [*lines, heads, title]

    anim = animation.FuncAnimation(fig, draw, frames=len(idx), blit=False)
    writer: Any = animation.PillowWriter(fps=fps) if ext == ".gif" else animation.FFMpegWriter(fps=fps)
    anim.save(os.fspath(path), writer=writer)
    plt.close(fig)
    return path
