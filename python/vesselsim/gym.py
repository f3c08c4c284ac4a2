"""A gymnasium vector environment: a fleet of ships learning to steer to a heading.

Every sub-environment is one vessel of a single :class:`vesselsim.Fleet`, so one ``step`` call
advances all of them in Rust, in parallel. Needs gymnasium (``pip install "vesselsim[gym]"``).

Examples
--------
>>> import numpy as np
>>> from vesselsim.gym import HeadingEnv
>>> env = HeadingEnv(num_envs=4, seed=0)
>>> obs, info = env.reset(seed=0)
>>> obs.shape, obs.dtype.name
((4, 4), 'float32')
>>> obs, reward, terminated, truncated, info = env.step(np.zeros((4, 1), dtype=np.float32))
>>> reward.shape
(4,)
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium.vector import AutoresetMode, VectorEnv
except ImportError as e:  # pragma: no cover - exercised only without gymnasium
    raise ImportError('vesselsim.gym needs gymnasium: pip install "vesselsim[gym]"') from e

from vesselsim._fleet import Fleet

__all__ = ["HeadingEnv"]


def _ssa(a: np.ndarray) -> np.ndarray:
    """Smallest signed angle, [-π, π): the engine's heading-error convention (``ssa`` of
    gnc_blocks.md §13, as the Rust autopilots use it)."""
    return np.mod(a + np.pi, 2.0 * np.pi) - np.pi


class HeadingEnv(VectorEnv):
    """Steer each ship to a heading set-point drawn at random for each episode.

    Each sub-environment starts from the model's nominal straight-running state with heading 0
    and a set-point ψ_d uniform in ±``heading_range_deg``; other commands (e.g. a shaft speed)
    hold the nominal actuator state.

    * Action: Box(-1, 1, (num_envs, 1)), the rudder command as a fraction of the model's rudder
      limit (positive to starboard), held for ``control_interval`` s.
    * Observation: Box((num_envs, 4)) float32: [sin e, cos e, r (deg/s), δ/δ_max] with the
      heading error e = ssa(ψ_d − ψ) and δ the actual rudder (the command if the model has no
      rudder state).
    * Reward: −(e/π)² − ``rudder_cost`` · a².
    * Episodes end by truncation after ``max_episode_steps`` steps, or by termination if the
      vessel leaves its model's domain. Autoreset: ``AutoresetMode.NEXT_STEP`` (gymnasium's
      default) — the step after an episode's end resets that sub-environment, ignoring its
      action, and returns its first observation with reward 0.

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
        Seed of the set-points (and of the fleet's RNG streams).
    threads : int, optional
        Rust worker threads.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int = 8,
        vessel: str = "mariner",
        control_interval: float = 1.0,
        dt: float = 0.1,
        max_episode_steps: int = 300,
        heading_range_deg: float = 90.0,
        rudder_cost: float = 0.01,
        params: Optional[dict[str, Any]] = None,
        seed: Optional[int] = None,
        threads: Optional[int] = None,
    ) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs: must be >= 1, got {num_envs}")
        if max_episode_steps < 1:
            raise ValueError(f"max_episode_steps: must be >= 1, got {max_episode_steps}")
        if not (control_interval > 0.0 and dt > 0.0):
            raise ValueError(f"control_interval and dt: must be > 0, got {control_interval}, {dt}")
        self.substeps = max(1, int(round(control_interval / dt)))
        if abs(self.substeps * dt - control_interval) > 1e-9 * control_interval:
            raise ValueError(f"control_interval {control_interval} s: must be a whole number of dt = {dt} s")
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        self.heading_range = math.radians(heading_range_deg)
        self.rudder_cost = rudder_cost
        self.fleet = Fleet(vessel, n=num_envs, dt=dt, seed=0 if seed is None else seed, params=params, threads=threads)
        d = self.fleet.describe()
        names = list(d["input_names"])
        if d["rudder"] is None:
            raise ValueError(f"vessel '{vessel}' has no rudder command among {names}")
        channel = names.index(d["rudder"]["command"])
        self._channel = channel
        self._rudder_max = float(d["inputs"][channel]["limits"][1]) if d["inputs"][channel]["limits"] else 0.5
        states = list(d["state_names"])
        # every vessel's own nominal state and commands (the shaft at its nominal speed)
        self._x0 = self.fleet.state.copy()
        self._u0 = self.fleet.inputs.copy()
        self._u0[:, channel] = 0.0
        rudder_state = d["rudder"]["state"]
        self._rudder_state = states.index(rudder_state) if rudder_state is not None else None
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        high = np.array([1.0, 1.0, np.inf, 1.0], dtype=np.float32)
        self.single_observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, num_envs)
        self._psi_d = np.zeros(num_envs)
        self._steps = np.zeros(num_envs, dtype=np.int64)
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._rng, _ = gym.utils.seeding.np_random(seed)

    def _reset_rows(self, mask: np.ndarray) -> None:
        x = self.fleet.state
        x[mask] = self._x0[mask]
        self.fleet.set_state(x)
        u = self.fleet.inputs
        u[mask] = self._u0[mask]
        self.fleet.step(u=u, steps=0)  # hold the reset commands; no time passes
        k = int(mask.sum())
        self._psi_d[mask] = self._rng.uniform(-self.heading_range, self.heading_range, size=k)
        self._steps[mask] = 0

    def _error(self) -> np.ndarray:
        return _ssa(self._psi_d - self.fleet.eta[:, 5])

    def _obs(self) -> np.ndarray:
        x = self.fleet.state
        e = self._error()
        r = np.degrees(self.fleet.nu[:, 5])
        rudder = x[:, self._rudder_state] if self._rudder_state is not None else self.fleet.inputs[:, self._channel]
        return np.stack([np.sin(e), np.cos(e), r, rudder / self._rudder_max], axis=1).astype(np.float32)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every sub-environment (or those in ``options["reset_mask"]``)."""
        if seed is not None:
            self._rng, _ = gym.utils.seeding.np_random(seed)
        mask = np.ones(self.num_envs, dtype=bool)
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"], dtype=bool)
        self._reset_rows(mask)
        self._autoreset[mask] = False
        return self._obs(), {"heading_setpoint": self._psi_d.copy()}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Hold each rudder command for one control interval and advance every ship."""
        a = np.asarray(actions, dtype=np.float64)
        if a.size != self.num_envs:
            raise ValueError(f"actions: expected shape ({self.num_envs}, 1), got {np.shape(actions)}")
        bad = np.flatnonzero(~np.isfinite(a.reshape(-1)))
        if bad.size:
            i = int(bad[0])
            raise ValueError(f"actions[{i}] = {a.reshape(-1)[i]}: must be finite ({bad.size} non-finite in all)")
        a = np.clip(a.reshape(self.num_envs), -1.0, 1.0)
        u = self.fleet.inputs
        u[:, self._channel] = a * self._rudder_max
        self.fleet.step(u=u, steps=self.substeps)
        self._steps += 1
        obs = self._obs()
        reward = -((self._error() / np.pi) ** 2) - self.rudder_cost * a**2
        terminated = self.fleet.diverged.copy()
        truncated = self._steps >= self.max_episode_steps
        # NEXT_STEP autoreset: the sub-environments whose episode ended last step start anew now
        if self._autoreset.any():
            self._reset_rows(self._autoreset)
            obs = self._obs()
            reward[self._autoreset] = 0.0
            terminated[self._autoreset] = False
            truncated[self._autoreset] = False
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, {"heading_setpoint": self._psi_d.copy()}
