"""The four tasks: heading, LOS path following, station keeping and depth, each as a vector
environment on one Rust fleet and as a single environment."""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np


from vesselsim.gym._task import FleetTask, SingleTask, ssa

__all__ = [
    "DepthEnv",
    "DepthSingleEnv",
    "HeadingEnv",
    "HeadingSingleEnv",
    "PathFollowingEnv",
    "PathFollowingSingleEnv",
    "StationKeepingEnv",
    "StationKeepingSingleEnv",
]


class _Rudder:
    """The rudder channel of a steered ship (its typed role), and its actual angle."""

    def _rudder(self: Any, task: str) -> None:
        d = self.describe
        if d["rudder"] is None:
            raise ValueError(f"{task}: vessel '{d['name']}' has no rudder command among {self.input_names}")
        self._channel = self.input_names.index(d["rudder"]["command"])
        self._rudder_max = self._limit(self._channel, 0.5)
        self._u0[:, self._channel] = 0.0
        st = d["rudder"]["state"]
        self._rudder_state = self.state_names.index(st) if st is not None else None

    def _rudder_now(self: Any) -> np.ndarray:
        if self._rudder_state is not None:
            return self.fleet.state[:, self._rudder_state]
        return self.fleet.inputs[:, self._channel]


class HeadingEnv(_Rudder, FleetTask):
    """Steer each ship to a heading set-point drawn at random for each episode.

    Each sub-environment starts from the model's nominal straight-running state with heading 0
    and a set-point ψ_d uniform in ±``heading_range_deg``; other commands (e.g. a shaft speed)
    hold the nominal actuator state.

    * Action: Box(-1, 1, (1,)) per vessel, the rudder command as a fraction of the model's rudder
      limit (positive to starboard), held for ``control_interval`` s.
    * Observation: Box((4,)) float32: [sin e, cos e, r (deg/s), δ/δ_max] with the heading error
      e = ssa(ψ_d − ψ) and δ the actual rudder (the command if the model has no rudder state).
    * Reward: −(e/π)² − ``rudder_cost`` · a².

    Parameters
    ----------
    num_envs : int
        Number of ships.
    vessel : str
        A model with a rudder command (its ``describe()["rudder"]``).
    control_interval, dt : float
        Seconds per environment step, and the integrator step inside it (s).
    max_episode_steps : int
        Truncation length.
    heading_range_deg : float
        Set-points are drawn uniformly in ±this (deg).
    rudder_cost : float
        Weight of the squared action in the reward.
    params : dict, optional
        Model parameters.
    seed : int, optional
        Seed of the episodes' draws (sub-environment i: seed + i) and the fleet's RNG streams.
    threads : int, optional
        Rust worker threads.
    current, waves : dict, optional
        Parameters of a ``current`` / ``waves`` disturbance on every vessel (as
        ``Fleet.add_disturbance``), e.g. ``current={"speed": 0.5, "direction_deg": 90}``.

    Examples
    --------
    >>> import numpy as np
    >>> env = HeadingEnv(num_envs=4, seed=0)
    >>> obs, info = env.reset(seed=0)
    >>> obs.shape, obs.dtype.name
    ((4, 4), 'float32')
    >>> obs, reward, terminated, truncated, info = env.step(np.zeros((4, 1), dtype=np.float32))
    >>> reward.shape
    (4,)
    """

    def __init__(self, num_envs: int = 8, vessel: str = "mariner", control_interval: float = 1.0, dt: float = 0.1,
                 max_episode_steps: int = 300, heading_range_deg: float = 90.0, rudder_cost: float = 0.01,
                 params: Optional[dict[str, Any]] = None, seed: Optional[int] = None, threads: Optional[int] = None,
                 current: Optional[dict[str, Any]] = None, waves: Optional[dict[str, Any]] = None) -> None:
        super().__init__(num_envs, vessel, control_interval, dt, max_episode_steps, params, seed, threads,
                         current, waves)
        self._rudder("HeadingEnv")
        self.heading_range = math.radians(heading_range_deg)
        self.rudder_cost = rudder_cost
        self._set_spaces(1, [1.0, 1.0, np.inf, 1.0])
        self._psi_d = np.zeros(self.num_envs)

    def _draw(self, rows: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        for i in rows:
            self._psi_d[i] = self._rngs[i].uniform(-self.heading_range, self.heading_range)

    def _error(self) -> np.ndarray:
        return ssa(self._psi_d - self.fleet.eta[:, 5])

    def _command(self, a: np.ndarray, u: np.ndarray) -> None:
        u[:, self._channel] = a[:, 0] * self._rudder_max

    def _obs(self) -> np.ndarray:
        e = self._error()
        r = np.degrees(self.fleet.nu[:, 5])
        return np.stack([np.sin(e), np.cos(e), r, self._rudder_now() / self._rudder_max], axis=1).astype(np.float32)

    def _reward(self, a: np.ndarray) -> np.ndarray:
        return -((self._error() / np.pi) ** 2) - self.rudder_cost * a[:, 0] ** 2

    def _info(self) -> dict[str, Any]:
        return {"heading_setpoint": self._psi_d.copy()}


class PathFollowingEnv(_Rudder, FleetTask):
    """Follow a straight path by steering: line-of-sight (LOS) cross-track control.

    Each episode draws a path through the origin with course χ_p uniform in [−π, π), and starts
    the ship at a cross-track offset uniform in ±``cross_track_range`` (m) with a heading
    χ_p ± ``heading_range_deg``. The LOS guidance law (control.md §8) gives the desired course
    χ_d = χ_p + atan(−e/Δ) for the cross-track error e (m, positive to starboard of the path)
    and the look-ahead distance Δ (default two ship lengths).

    * Action: Box(-1, 1, (1,)), the rudder command as a fraction of its limit.
    * Observation: Box((5,)) float32: [sin ẽ, cos ẽ, e/Δ, r (deg/s), δ/δ_max] with the LOS
      heading error ẽ = ssa(χ_d − ψ).
    * Reward: −(e/Δ)² − 0.1 (ẽ/π)² − ``rudder_cost`` · a².

    Parameters as :class:`HeadingEnv`, and ``lookahead`` (m), ``cross_track_range`` (m),
    ``heading_range_deg``. The info dict holds ``path_course`` and ``cross_track``.
    """

    def __init__(self, num_envs: int = 8, vessel: str = "mariner", control_interval: float = 1.0, dt: float = 0.1,
                 max_episode_steps: int = 600, lookahead: Optional[float] = None, cross_track_range: float = 200.0,
                 heading_range_deg: float = 30.0, rudder_cost: float = 0.01, params: Optional[dict[str, Any]] = None,
                 seed: Optional[int] = None, threads: Optional[int] = None, current: Optional[dict[str, Any]] = None,
                 waves: Optional[dict[str, Any]] = None) -> None:
        super().__init__(num_envs, vessel, control_interval, dt, max_episode_steps, params, seed, threads,
                         current, waves)
        self._rudder("PathFollowingEnv")
        self._ix = self._state_index("x", "PathFollowingEnv")
        self._iy = self._state_index("y", "PathFollowingEnv")
        self._ipsi = self._state_index("psi", "PathFollowingEnv")
        length = self.describe["length"]
        self.lookahead = float(lookahead) if lookahead is not None else 2.0 * float(length or 50.0)
        if not self.lookahead > 0.0:
            raise ValueError(f"lookahead: must be > 0 m, got {lookahead}")
        self.cross_track_range = float(cross_track_range)
        self.heading_range = math.radians(heading_range_deg)
        self.rudder_cost = rudder_cost
        self._set_spaces(1, [1.0, 1.0, np.inf, np.inf, 1.0])
        self._chi_p = np.zeros(self.num_envs)

    def _draw(self, rows: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        for i in rows:
            g = self._rngs[i]
            chi = g.uniform(-np.pi, np.pi)
            e0 = g.uniform(-self.cross_track_range, self.cross_track_range)
            self._chi_p[i] = chi
            # e = -(x sin chi) + y cos chi: an offset e0 to starboard of the path
            x[i, self._ix] = -e0 * math.sin(chi)
            x[i, self._iy] = e0 * math.cos(chi)
            x[i, self._ipsi] = chi + g.uniform(-self.heading_range, self.heading_range)

    def _cross_track(self) -> np.ndarray:
        eta = self.fleet.eta
        return -eta[:, 0] * np.sin(self._chi_p) + eta[:, 1] * np.cos(self._chi_p)

    def _los_error(self, e: np.ndarray) -> np.ndarray:
        chi_d = self._chi_p + np.arctan(-e / self.lookahead)
        return ssa(chi_d - self.fleet.eta[:, 5])

    def _command(self, a: np.ndarray, u: np.ndarray) -> None:
        u[:, self._channel] = a[:, 0] * self._rudder_max

    def _obs(self) -> np.ndarray:
        e = self._cross_track()
        h = self._los_error(e)
        r = np.degrees(self.fleet.nu[:, 5])
        return np.stack([np.sin(h), np.cos(h), e / self.lookahead, r, self._rudder_now() / self._rudder_max],
                        axis=1).astype(np.float32)

    def _reward(self, a: np.ndarray) -> np.ndarray:
        e = self._cross_track()
        h = self._los_error(e)
        return -((e / self.lookahead) ** 2) - 0.1 * (h / np.pi) ** 2 - self.rudder_cost * a[:, 0] ** 2

    def _info(self) -> dict[str, Any]:
        return {"path_course": self._chi_p.copy(), "cross_track": self._cross_track()}


class StationKeepingEnv(FleetTask):
    """Hold a craft at a pose with its own thrusters (dynamic positioning).

    For a model whose thrusters are a typed fact of it (``describe()["thrusters"]``: the
    ``osv``). Each episode starts the craft at rest, displaced from the set-point (the origin,
    heading 0) by up to ``position_range`` (m) north and east and ``heading_range_deg``.

    * Action: Box(-1, 1, (m,)) — each thruster's shaft speed as a fraction of its n_max, then
      each azimuth thruster's angle as a fraction of π (in the model's input order).
    * Observation: Box((7,)) float32: the set-point error in the body frame [e_x, e_y] /
      ``position_range``, [sin e_ψ, cos e_ψ], [u, v] (m/s) and r (deg/s).
    * Reward: −|e_xy / position_range|² − (e_ψ/π)² − ``thrust_cost`` · mean(a²).

    Parameters as :class:`HeadingEnv`, and ``position_range`` (m), ``heading_range_deg``,
    ``thrust_cost``.
    """

    def __init__(self, num_envs: int = 8, vessel: str = "osv", control_interval: float = 1.0, dt: float = 0.1,
                 max_episode_steps: int = 300, position_range: float = 10.0, heading_range_deg: float = 20.0,
                 thrust_cost: float = 0.01, params: Optional[dict[str, Any]] = None, seed: Optional[int] = None,
                 threads: Optional[int] = None, current: Optional[dict[str, Any]] = None,
                 waves: Optional[dict[str, Any]] = None) -> None:
        super().__init__(num_envs, vessel, control_interval, dt, max_episode_steps, params, seed, threads,
                         current, waves)
        th = self.describe["thrusters"]
        if th is None:
            raise ValueError(f"StationKeepingEnv: vessel '{self.describe['name']}' has no thrusters of its own "
                             "(describe()['thrusters']; the 'osv' has them)")
        self._speed = [self.input_names.index(t["speed"]) for t in th["units"]]
        self._n_max = np.array([t["n_max"] for t in th["units"]], dtype=float)
        self._azimuth = [self.input_names.index(t["azimuth"]) for t in th["units"] if t["azimuth"] is not None]
        eta_names = ("x", "y", "psi")
        self._ieta = [self._state_index(n, "StationKeepingEnv") for n in eta_names]
        self.position_range = float(position_range)
        if not self.position_range > 0.0:
            raise ValueError(f"position_range: must be > 0 m, got {position_range}")
        self.heading_range = math.radians(heading_range_deg)
        self.thrust_cost = thrust_cost
        m = len(self._speed) + len(self._azimuth)
        self._set_spaces(m, [np.inf, np.inf, 1.0, 1.0, np.inf, np.inf, np.inf])
        # at rest, thrusters idle
        nu_names = [n for n in ("u", "v", "w", "p", "q", "r") if n in self.state_names]
        for n in nu_names:
            self._x0[:, self.state_names.index(n)] = 0.0
        self._u0[:, self._speed] = 0.0

    def _draw(self, rows: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        for i in rows:
            g = self._rngs[i]
            x[i, self._ieta[0]] = g.uniform(-self.position_range, self.position_range)
            x[i, self._ieta[1]] = g.uniform(-self.position_range, self.position_range)
            x[i, self._ieta[2]] = g.uniform(-self.heading_range, self.heading_range)

    def _errors(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        eta = self.fleet.eta
        c, s = np.cos(eta[:, 5]), np.sin(eta[:, 5])
        # body-frame error of the set-point (0, 0, 0): R(psi)^T (0 - p)
        ex = -(c * eta[:, 0] + s * eta[:, 1])
        ey = -(-s * eta[:, 0] + c * eta[:, 1])
        return ex, ey, ssa(-eta[:, 5])

    def _command(self, a: np.ndarray, u: np.ndarray) -> None:
        k = len(self._speed)
        u[:, self._speed] = a[:, :k] * self._n_max
        if self._azimuth:
            u[:, self._azimuth] = a[:, k:] * np.pi

    def _obs(self) -> np.ndarray:
        ex, ey, epsi = self._errors()
        nu = self.fleet.nu
        return np.stack([ex / self.position_range, ey / self.position_range, np.sin(epsi), np.cos(epsi),
                         nu[:, 0], nu[:, 1], np.degrees(nu[:, 5])], axis=1).astype(np.float32)

    def _reward(self, a: np.ndarray) -> np.ndarray:
        ex, ey, epsi = self._errors()
        return -((ex**2 + ey**2) / self.position_range**2) - (epsi / np.pi) ** 2 - self.thrust_cost * np.mean(a**2, axis=1)


class DepthEnv(FleetTask):
    """Bring a submerged craft to a depth with its stern (dive) plane, the shaft at its nominal
    speed.

    For a model whose stern plane is a typed fact of it (``describe()["stern_plane"]``: the
    ``remus100``, ``nps_auv``). Each episode draws a target depth z_d uniform in
    ``depth_range`` (m, positive down) and starts the craft at its nominal state (z = 0 unless
    ``params`` or the model say otherwise) at depth z_d ± ``offset_range``, at least 1 m.

    * Action: Box(-1, 1, (1,)), the stern-plane command as a fraction of its limit (in the
      model's sign convention).
    * Observation: Box((5,)) float32: [(z − z_d)/10 m, θ (rad), w (m/s), q (deg/s), δ_s/δ_max].
    * Reward: −((z − z_d)/10)² − ``plane_cost`` · a². A craft that leaves the water (z < 0) or its
      model's domain terminates the episode.

    Parameters as :class:`HeadingEnv`, and ``depth_range`` (m), ``offset_range`` (m),
    ``plane_cost``.
    """

    def __init__(self, num_envs: int = 8, vessel: str = "remus100", control_interval: float = 0.5,
                 dt: float = 0.05, max_episode_steps: int = 240, depth_range: tuple[float, float] = (5.0, 30.0),
                 offset_range: float = 10.0, plane_cost: float = 0.01, params: Optional[dict[str, Any]] = None,
                 seed: Optional[int] = None, threads: Optional[int] = None, current: Optional[dict[str, Any]] = None,
                 waves: Optional[dict[str, Any]] = None) -> None:
        super().__init__(num_envs, vessel, control_interval, dt, max_episode_steps, params, seed, threads,
                         current, waves)
        sp = self.describe["stern_plane"]
        if sp is None:
            raise ValueError(f"DepthEnv: vessel '{self.describe['name']}' has no stern plane (describe()"
                             "['stern_plane']; the 'remus100' and 'nps_auv' have one)")
        self._channel = self.input_names.index(sp["command"])
        self._plane_max = self._limit(self._channel, math.radians(20.0))
        self._plane_state = self.state_names.index(sp["state"]) if sp["state"] is not None else None
        self._u0[:, self._channel] = 0.0
        self._iz = self._state_index("z", "DepthEnv")
        lo, hi = (float(v) for v in depth_range)
        if not 0.0 < lo <= hi:
            raise ValueError(f"depth_range: must be 0 < low <= high (m), got {depth_range}")
        self.depth_range = (lo, hi)
        self.offset_range = float(offset_range)
        self.plane_cost = plane_cost
        self._set_spaces(1, [np.inf, np.pi, np.inf, np.inf, 1.0])
        self._z_d = np.zeros(self.num_envs)

    def _draw(self, rows: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        for i in rows:
            g = self._rngs[i]
            self._z_d[i] = g.uniform(*self.depth_range)
            x[i, self._iz] = max(1.0, self._z_d[i] + g.uniform(-self.offset_range, self.offset_range))

    def _command(self, a: np.ndarray, u: np.ndarray) -> None:
        u[:, self._channel] = a[:, 0] * self._plane_max

    def _plane(self) -> np.ndarray:
        if self._plane_state is not None:
            return self.fleet.state[:, self._plane_state]
        return self.fleet.inputs[:, self._channel]

    def _obs(self) -> np.ndarray:
        eta, nu = self.fleet.eta, self.fleet.nu
        return np.stack([(eta[:, 2] - self._z_d) / 10.0, np.clip(eta[:, 4], -np.pi, np.pi), nu[:, 2],
                         np.degrees(nu[:, 4]), self._plane() / self._plane_max], axis=1).astype(np.float32)

    def _reward(self, a: np.ndarray) -> np.ndarray:
        return -(((self.fleet.eta[:, 2] - self._z_d) / 10.0) ** 2) - self.plane_cost * a[:, 0] ** 2

    def _advance(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        obs, reward, terminated, truncated = super()._advance(actions)
        return obs, reward, terminated | (self.fleet.eta[:, 2] < 0.0), truncated

    def _info(self) -> dict[str, Any]:
        return {"depth_setpoint": self._z_d.copy()}


class HeadingSingleEnv(SingleTask):
    """:class:`HeadingEnv` for one ship (``gymnasium.make("vesselsim/Heading-v0")``)."""

    vector_class = HeadingEnv


class PathFollowingSingleEnv(SingleTask):
    """:class:`PathFollowingEnv` for one ship (``gymnasium.make("vesselsim/PathFollowing-v0")``)."""

    vector_class = PathFollowingEnv


class StationKeepingSingleEnv(SingleTask):
    """:class:`StationKeepingEnv` for one craft (``gymnasium.make("vesselsim/StationKeeping-v0")``)."""

    vector_class = StationKeepingEnv


class DepthSingleEnv(SingleTask):
    """:class:`DepthEnv` for one craft (``gymnasium.make("vesselsim/Depth-v0")``)."""

    vector_class = DepthEnv
