"""The Python face of ``vesselsim._native.Fleet``."""

from __future__ import annotations

import operator
from typing import Any, Optional, Sequence, Union, overload

import numpy as np

from vesselsim import _native, env
from vesselsim._history import History
from vesselsim.exceptions import ParameterError

ArrayLike = Union[np.ndarray, Sequence[float], Sequence[Sequence[float]], float]


def _whole(name: str, value: object, minimum: int = 0) -> int:
    """``value`` as an int >= ``minimum`` (Python and numpy integers; not bool, float or str).

    Raises ``TypeError`` naming ``name`` for a non-integer and ``ParameterError`` (a ``ValueError``)
    for a value below ``minimum``; nothing is truncated.

    >>> _whole("steps", 3)
    3
    >>> _whole("steps", 2.7)
    Traceback (most recent call last):
    ...
    TypeError: steps: expected an integer, got float 2.7
    >>> _whole("n", -1, 1)
    Traceback (most recent call last):
    ...
    vesselsim.exceptions.ParameterError: n = -1 is out of range: >= 1
    """
    if isinstance(value, (bool, np.bool_)) or not hasattr(type(value), "__index__"):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__} {value!r}")
    v = operator.index(value)  # type: ignore[arg-type]
    if v < minimum:
        raise ParameterError(f"{name} = {v} is out of range: >= {minimum}")
    return v


def _index(value: Optional[int]) -> Optional[int]:
    """A vessel index (>= 0) or None."""
    return None if value is None else _whole("index", value)


class Fleet:
    """N vessels of one model, stepped in parallel by the Rust engine.

    The vessels share one model, or each has its own when ``params`` gives a parameter per
    vessel; each has its own state, held commands (the model's nominal actuators, e.g. the
    tanker's 80 rpm), optional controller, disturbances and a random stream derived from
    ``(seed, index)``, so results are bit-identical whatever the thread count (``threads`` or
    ``RAYON_NUM_THREADS``). Vessel i of a fleet with per-vessel parameters is bit-identical to a
    one-vessel fleet built with vessel i's values.

    Parameters
    ----------
    vessel : str
        Model name, one of :func:`vesselsim.vessels`.
    n : int
        Number of vessels (>= 1).
    dt : float, default 0.1
        Fixed step, s.
    integrator : {"rk4", "euler", "ab2", "heun"}, default "rk4"
        Fixed-step method (Fossen 1994 app. B.2).
    seed : int, default 0
        Seed of the per-vessel random streams.
    params : dict, optional
        Model parameters by name (see ``describe(vessel)["parameters"]``), e.g. ``{"u0": 8.0}``.
        A scalar is shared by every vessel; an array of length n gives a scalar parameter per
        vessel (shape ``(n, k)`` or ``(n, r, c)`` for a vector or matrix parameter). Angles in
        rad, or with a ``_deg`` key (``delta_max_deg``); ``"M_A[1,1]"`` names one element.
    threads : int, optional
        Dedicated worker threads; default: rayon's pool (``RAYON_NUM_THREADS`` or all cores).

    Examples
    --------
    >>> import numpy as np, vesselsim
    >>> f = vesselsim.Fleet("mariner", n=2, dt=0.1)
    >>> f.state_names
    ['u', 'v', 'r', 'x', 'y', 'psi', 'delta']
    >>> f.step(u=np.radians([[10.0], [-10.0]]), steps=600)
    >>> bool(f.eta[0, 5] > 0 > f.eta[1, 5])   # positive rudder turns to starboard
    True
    >>> g = vesselsim.Fleet("mariner", n=3, params={"Nr": [-166e-5, -150e-5, -180e-5]})
    >>> g.params["Nr"].tolist()
    [-0.00166, -0.0015, -0.0018]
    """

    def __init__(
        self,
        vessel: str,
        n: int,
        dt: float = 0.1,
        integrator: str = "rk4",
        seed: int = 0,
        params: Optional[dict] = None,
        threads: Optional[int] = None,
    ) -> None:
        n, seed = _whole("n", n, 1), _whole("seed", seed)
        threads = None if threads is None else _whole("threads", threads, 1)
        self._inner = _native.Fleet(vessel, n, float(dt), integrator, seed, params, threads)

    # -- description ---------------------------------------------------------------------------
    @property
    def vessel(self) -> str:
        """Model name."""
        return self._inner.vessel

    @property
    def n(self) -> int:
        """Number of vessels."""
        return self._inner.n

    def __len__(self) -> int:
        return self._inner.n

    @property
    def dt(self) -> float:
        """Step, s."""
        return self._inner.dt

    @property
    def integrator(self) -> str:
        """Integrator name."""
        return self._inner.integrator

    @property
    def state_names(self) -> list[str]:
        """Names of the state columns."""
        return self._inner.state_names

    @property
    def input_names(self) -> list[str]:
        """Names of the input columns."""
        return self._inner.input_names

    def describe(self) -> dict:
        """The model description (see :func:`vesselsim.describe`)."""
        return self._inner.describe()

    # -- state ---------------------------------------------------------------------------------
    @property
    def t(self) -> float:
        """Simulation time, s (k·dt)."""
        return self._inner.t

    @property
    def state(self) -> np.ndarray:
        """States, shape (n, nx), in the model's units (a copy)."""
        return self._inner.state

    def set_state(self, x: ArrayLike) -> None:
        """Set every state from an array of shape (n, nx).

        Raises
        ------
        ValueError
            Wrong shape, a non-finite value, or a state outside the model's domain.
        """
        arr = np.ascontiguousarray(x, dtype=np.float64)
        self._inner.set_state(arr)

    @property
    def inputs(self) -> np.ndarray:
        """Held commands, shape (n, nu)."""
        return self._inner.inputs

    @property
    def params(self) -> dict:
        """Every model parameter of every vessel: ``{name: array}`` of shape (n,) for a scalar,
        (n, k) or (n, r, c) for a vector or matrix (NaN: an optional parameter left unset)."""
        return self._inner.params

    @property
    def eta(self) -> np.ndarray:
        """Poses η = [x y z φ θ ψ] in NED, shape (n, 6), m and rad."""
        return self._inner.eta

    @property
    def nu(self) -> np.ndarray:
        """Body velocities ν = [u v w p q r] over ground, shape (n, 6), m/s and rad/s."""
        return self._inner.nu

    @property
    def diverged(self) -> np.ndarray:
        """Diverged flags, shape (n,), bool. A diverged vessel is frozen at its last valid state."""
        return self._inner.diverged

    @property
    def divergence(self) -> list[Optional[tuple[float, str]]]:
        """Per vessel: None, or (time in s, reason) of its divergence."""
        return self._inner.divergence

    # -- stepping ------------------------------------------------------------------------------
    @overload
    def step(self, u: Optional[ArrayLike] = None, steps: int = 1, record_every: None = None) -> None: ...

    @overload
    def step(self, u: Optional[ArrayLike] = None, steps: int = 1, *, record_every: int) -> History: ...

    def step(
        self, u: Optional[ArrayLike] = None, steps: int = 1, record_every: Optional[int] = None
    ) -> Optional[History]:
        """Advance ``steps`` steps, with commands ``u`` held over them.

        Parameters
        ----------
        u : array_like, optional
            Commands of shape (n, nu), or (nu,) for the same command on every vessel. Omitted:
            keep the held commands. Vessels with a controller get theirs from it each step.
        steps : int, default 1
            Number of steps. The GIL is released while stepping; Ctrl-C raises
            KeyboardInterrupt between chunks.
        record_every : int, optional
            Also return the trajectory in memory: a :class:`History` sampled at the start and
            after every ``record_every`` steps (``steps // record_every + 1`` samples; the fleet
            still advances all ``steps``). Omitted: return None.

        Raises
        ------
        ValueError
            Wrong shape or non-finite commands, or ``record_every`` < 1.
        MemoryError
            The history's arrays do not fit (numpy names their size).

        Examples
        --------
        >>> f = Fleet("mariner", n=1, dt=0.1)
        >>> h = f.step(u=[0.1], steps=600, record_every=100)
        >>> [round(float(t), 1) for t in h.t]
        [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
        """
        steps = _whole("steps", steps)
        arr = None if u is None else np.ascontiguousarray(np.atleast_1d(np.asarray(u, dtype=np.float64)))
        if record_every is None:
            self._inner.step(arr, steps)
            return None
        every = _whole("record_every", record_every, 1)
        rows = steps // every + 1
        n, nx, nu = self.n, len(self.state_names), len(self.input_names)
        t = np.empty(rows)
        state, inputs = np.empty((rows, n, nx)), np.empty((rows, n, nu))
        eta, vel = np.empty((rows, n, 6)), np.empty((rows, n, 6))

        def sample(k: int) -> None:
            t[k], state[k], inputs[k], eta[k], vel[k] = self.t, self.state, self.inputs, self.eta, self.nu

        # the commands are set once (validated, held) before the first sample, exactly as one
        # step(u, steps) call: the samples do not change the run
        if arr is not None:
            self._inner.step(arr, 0)
        sample(0)
        for k in range(1, rows):
            self._inner.step(None, every)
            sample(k)
        if steps % every:
            self._inner.step(None, steps % every)
        return History(t, state, eta, vel, inputs, self.state_names, self.input_names)

    def set_controller(self, kind: str, index: Optional[int] = None, **params: Any) -> None:
        """Give vessel ``index`` (None: every vessel) a controller.

        Parameters
        ----------
        kind : str
            ``"constant"``, ``"heading_pid"``, ``"heading_kf"``, ``"heading_lq"``,
            ``"heading_smc"``, ``"heading_mras"``, ``"zigzag"``, ``"los"``, ``"dp"``,
            ``"pid6"``, ``"joystick"``, ``"speed"``, ``"depth"``, ``"auv_autopilot"``,
            ``"foil_height"`` or ``"ses_ride"``
            (``vesselsim list`` shows each one's parameters).
        index : int, optional
            Vessel index; None for all.
        **params
            E.g. ``heading_deg=30, omega_n=0.05, zeta=1.0`` or ``kp=..., kd=..., ki=...``.

        Examples
        --------
        >>> f = Fleet("mariner", n=1)
        >>> f.set_controller("heading_pid", heading_deg=30.0)
        """
        self._inner.set_controller(kind, _index(index), **params)

    def remove_controller(self, index: Optional[int] = None) -> None:
        """Remove the controller of vessel ``index`` (None: all); commands are then held."""
        self._inner.remove_controller(_index(index))

    def add_disturbance(
        self, kind: Union[str, "env.Disturbance"], index: Optional[int] = None, **params: Any
    ) -> None:
        """Add a disturbance to vessel ``index`` (None: every vessel); each vessel draws its own
        realisation of a stochastic one from its RNG stream.

        Parameters
        ----------
        kind : str or vesselsim.env.Disturbance
            ``"current"``, ``"gauss_markov_current"``, ``"waves"``, ``"wind"`` or
            ``"wave_frequency_motion"`` with ``**params``, or a ready
            :class:`vesselsim.env.Disturbance` (e.g. ``env.waves(hs=3.0, tp=9.0)``).
        **params
            E.g. ``speed=1.0, direction_deg=45.0`` (direction the water flows towards).

        Examples
        --------
        >>> from vesselsim import env
        >>> f = Fleet("mariner", n=2)
        >>> f.add_disturbance("current", speed=0.5, direction_deg=90.0)
        >>> f.add_disturbance(env.waves(hs=2.0, tp=8.0), index=1)
        """
        if isinstance(kind, env.Disturbance):
            if params:
                raise ValueError("give parameters in the Disturbance, not also as keywords")
            self._inner.add_disturbance(kind.kind, _index(index), **kind.params)
        else:
            self._inner.add_disturbance(kind, _index(index), **params)

    def clear_disturbances(self, index: Optional[int] = None) -> None:
        """Remove the disturbances of vessel ``index`` (None: all)."""
        self._inner.clear_disturbances(_index(index))

    # -- saving: pickle, deepcopy, bytes ----------------------------------------------------------
    def to_bytes(self) -> bytes:
        """The fleet as bytes: model and parameters, step settings, states, held commands,
        integrator history, statuses, controllers, disturbances (their realisations and own
        state) and random-stream positions. :meth:`from_bytes` rebuilds it, and the copy goes
        on bit-identically; ``pickle`` and ``copy.deepcopy`` use it, so a fleet moves between
        processes and Dask workers. Only the same vesselsim version reads the bytes back.

        >>> import pickle, numpy as np, vesselsim
        >>> f = vesselsim.Fleet("mariner", n=4, seed=1)
        >>> f.set_controller("heading_pid", heading_deg=30.0)
        >>> f.add_disturbance("gauss_markov_current", speed=0.5, sigma=0.1)
        >>> f.step(steps=100)
        >>> g = pickle.loads(pickle.dumps(f))
        >>> f.step(steps=200); g.step(steps=200)
        >>> bool(np.array_equal(f.state, g.state))
        True
        """
        return bytes(self._inner.to_bytes())

    @classmethod
    def from_bytes(cls, data: bytes) -> "Fleet":
        """The fleet :meth:`to_bytes` saved (raises ``ParameterError`` for other bytes)."""
        f = cls.__new__(cls)
        f._inner = _native._fleet_from_bytes(bytes(data))
        return f

    def __repr__(self) -> str:
        return repr(self._inner)
