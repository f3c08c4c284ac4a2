"""Manoeuvring trials: turning circle, zig-zag and the IMO MSC.137(76) set (control.md §12)."""

from __future__ import annotations

import json
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from vesselsim import _native


def trial(
    kind: str,
    vessel: str = "mariner",
    *,
    rudder_deg: Optional[float] = None,
    switch_deg: Optional[float] = None,
    duration: Optional[float] = None,
    dt: float = 0.1,
    integrator: str = "rk4",
    params: Optional[dict[str, Any]] = None,
    initial: Optional[dict[str, float]] = None,
    inputs: Optional[dict[str, float]] = None,
    length: Optional[float] = None,
    shaft: Optional[float] = None,
    u_stop: Optional[float] = None,
    release_time: Optional[float] = None,
    release_rudder_deg: Optional[float] = None,
    angles_deg: Optional[Sequence[float]] = None,
    hold: Optional[float] = None,
) -> dict[str, Any]:
    """Run a manoeuvring trial of one ship and return its metrics.

    The run starts from the model's nominal straight-running state; the rudder (input
    ``delta_c`` or ``delta_r``, positive to starboard) is executed at t = 0 and the model's own
    rudder limits act; other commands hold the nominal actuator (e.g. the tanker's 80 rpm)
    unless given in ``inputs``.

    Parameters
    ----------
    kind : {"turn", "zigzag", "stop", "pullout", "spiral", "bech", "stability", "imo"}
        Turning circle (rudder default 35 deg, 1200 s), zig-zag (default 10/10, 1000 s),
        stopping test (rudder midships, shaft command ``shaft``, default full astern; 3000 s),
        pull-out (±``rudder_deg``, default 20, returned to ``release_rudder_deg`` at
        ``release_time``, both directions), Dieudonné direct spiral (``angles_deg`` held
        ``hold`` s each; default a·(1, .8, .6, .4, .3, .2, .1, .05, 0, …, −1) and back with a =
        ``rudder_deg``), Bech's reverse spiral as steady turns (``bech``: the rudder for each yaw
        rate in ``angles_deg``, read as deg/s, default −0.25…0.25 by 0.001; ``points``,
        ``folds``, ``loop_width_deg``, ``loop_centre_deg``), the linear sway–yaw model about straight running (``stability``:
        ``a``, ``b``, ``eigenvalues``, ``stable``, Nomoto ``k``, ``t1``, ``t2``, ``t3``; at the
        surge equilibrium of the nominal shaft speed, or ``initial={"u": ...}``), or the IMO set (35 deg turn or the largest rudder, 10/10 and 20/20 zig-zags
        where the rudder reaches them, and a full-astern
        stop for a model with a shaft command) judged against MSC.137(76).
    vessel : str
        A ship of the library with a rudder command (``vesselsim list``).
    rudder_deg, switch_deg : float, optional
        Rudder angle and zig-zag switching heading (deg). The defaults above, or the model's
        largest rudder where that is smaller (the tanker's 10 deg); a rudder beyond the model's
        limit raises ``ParameterError``.
    duration : float, optional
        Simulated time (s).
    dt, integrator
        Step (s) and integrator (``"euler"``, ``"ab2"``, ``"heun"``, ``"rk4"``).
    params, initial, inputs : dict, optional
        Model parameters, initial-state overrides and other commands by name (model units).
    length : float, optional
        Ship length (m) for the IMO limits and Norrbin's P (default: the model's).
    shaft, u_stop : float, optional
        Stopping test: the shaft command (the input's unit; 0 is an inertia stop) and the stop
        criterion u <= ``u_stop`` (m/s, default 0.05).

    Returns
    -------
    dict
        The metrics (turn: ``advance``, ``transfer``, ``tactical_diameter``, ``t90``, ``t180``,
        ``steady_diameter``, ``speed_ratio``, ``r_ss_deg_s``, ``drift_angle_deg`` (``None``
        unless r and U settled to 1 % over the run's last tenth, and then ``unsteady`` says
        why); zig-zag:
        ``executes``, ``first_overshoot_deg``, ``second_overshoot_deg``,
        ``initial_turning_time``, ``distance_to_switch``, ``time_to_check_yaw``, ``period``,
        ``nomoto`` {k, t, delta0}, ``norrbin_p``; stop: ``time_to_stop``, ``track_reach``,
        ``head_reach``, ``lateral_deviation`` (``None`` if the ship did not slow to ``u_stop``:
        ``u_end`` is its speed at the end); pullout: ``starboard`` and ``port`` {rudder_deg,
        r_release_deg_s, r_end_deg_s}, ``residual_difference_deg_s``; spiral: ``points``
        [{rudder_deg, r_deg_s, r_dot_deg_s2}]; imo: ``criteria`` [{name, unit, value, limit,
        pass}], ``not_assessed`` [{criterion, reason}] (a trial the craft cannot perform, or a
        value not reached) and the trials), and for turn, zigzag and stop ``trajectory``: numpy arrays ``t``,
        ``x``, ``y``, ``psi``, ``u``, ``v``, ``r``, ``rudder_command``, ``rudder`` (SI, rad).

    Examples
    --------
    >>> tc = trial("turn", "mariner", rudder_deg=35.0)
    >>> round(tc["advance"], 2), round(tc["tactical_diameter"], 2)
    (570.18, 1029.22)
    >>> zz = trial("zigzag", rudder_deg=20.0)
    >>> round(zz["first_overshoot_deg"], 3)
    7.785
    >>> imo = trial("imo")
    >>> [c["pass"] for c in imo["criteria"]]
    [True, False, True, True, True, True]
    >>> imo["not_assessed"][0]["reason"]
    "'mariner' has no shaft command: no stopping test"
    """
    text, trajectory = _native.run_trial(
        kind, vessel, rudder_deg, switch_deg, duration, float(dt), integrator, params, initial, inputs, length,
        shaft, u_stop, release_time, release_rudder_deg,
        None if angles_deg is None else [float(a) for a in angles_deg], hold,
    )
    out: dict[str, Any] = json.loads(text)
    if trajectory is not None:
        out["trajectory"] = trajectory
    return out


def identify_nomoto(
    t: npt.ArrayLike,
    r: npt.ArrayLike,
    delta: Union[float, npt.ArrayLike],
    method: str = "discrete",
    start: tuple[float, float] = (0.1, 1.0),
) -> dict[str, Any]:
    """Identify the first-order Nomoto model T ṙ + r = K δ + δ₀ from data (control.md §12.9).

    Parameters
    ----------
    t, r : array_like
        Sample times (s) and yaw rates.
    delta : float or array_like
        The rudder angle at each sample (``"discrete"``, ``"continuous"``: the actual rudder,
        positive to starboard), or the one rudder step δ_R (``"step"``). Units are yours: rad
        and rad/s, or deg and deg/s, give K in 1/s.
    method : {"discrete", "continuous", "step"}
        Least squares on the exact discretisation r_{k+1} = a r_k + b δ_k + c (equally spaced
        samples; T = −h/ln a, K = b/(1 − a), δ₀ = c/(1 − a)); least squares on
        ṙ = −r/T + (K/T) δ + c′ with ṙ by central differences; or Levenberg–Marquardt on the
        step response r = K δ_R (1 − e^{−t/T}) from ``start`` = (1/T, K).

    Returns
    -------
    dict
        ``k``, ``t``, ``delta0`` (the steady yaw rate at zero rudder) and, for ``"discrete"``,
        ``abc`` = [a, b, c].

    Examples
    --------
    >>> import numpy as np
    >>> tt = np.arange(0.0, 600.0, 0.1)
    >>> d = np.where((tt // 100) % 2 == 0, 0.2, -0.2)          # a square-wave rudder
    >>> r = np.zeros_like(tt)
    >>> a = np.exp(-0.1 / 25.0)
    >>> for k in range(len(tt) - 1):                             # T = 25 s, K = 0.05 1/s
    ...     r[k + 1] = a * r[k] + (1 - a) * 0.05 * d[k]
    >>> fit = identify_nomoto(tt, r, d)
    >>> round(fit["k"], 6), round(fit["t"], 6)
    (0.05, 25.0)
    """
    d = np.atleast_1d(np.asarray(delta, dtype=np.float64))
    k, tc, d0, abc = _native.identify_nomoto(
        np.ascontiguousarray(np.asarray(t, dtype=np.float64)),
        np.ascontiguousarray(np.asarray(r, dtype=np.float64)),
        np.ascontiguousarray(d),
        method,
        (float(start[0]), float(start[1])),
    )
    out: dict[str, Any] = {"k": k, "t": tc, "delta0": d0}
    if abc is not None:
        out["abc"] = list(abc)
    return out
