"""What every vesselsim environment shares: one Rust fleet for all sub-environments, per-env
RNG streams, disturbances, next-step autoreset, and the single-env adapter."""

from __future__ import annotations

import math
from typing import Any, Optional, Sequence, Union

import numpy as np

import gymnasium as gym
from gymnasium.vector import AutoresetMode, VectorEnv

from vesselsim._fleet import Fleet

SeedLike = Union[int, Sequence[Optional[int]], None]


def ssa(a: np.ndarray) -> np.ndarray:
    """Smallest signed angle, [-π, π): the engine's heading-error convention (``ssa`` of
    gnc_blocks.md §13, as the Rust autopilots use it)."""
    return np.mod(a + np.pi, 2.0 * np.pi) - np.pi


class FleetTask(VectorEnv):
    """A task on ``num_envs`` vessels of one model, stepped together in Rust.

    Subclasses set the spaces and define ``_draw(rows)`` (the episode's targets and initial
    states of the rows being reset), ``_command(a)`` (actions → the fleet's inputs), ``_obs()``,
    ``_reward(a)`` and ``_info()``. Episodes end by truncation after ``max_episode_steps`` or by
    termination when a vessel leaves its model's domain. Autoreset: ``AutoresetMode.NEXT_STEP``.

    Seeding: ``reset(seed=s)`` gives sub-environment i the stream ``np_random(s + i)`` (a list
    gives each its own seed), so sub-environment i of a vector environment and a single
    environment seeded ``s + i`` draw the same episodes.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        vessel: str,
        control_interval: float,
        dt: float,
        max_episode_steps: int,
        params: Optional[dict[str, Any]],
        seed: Optional[int],
        threads: Optional[int],
        current: Optional[dict[str, Any]],
        waves: Optional[dict[str, Any]],
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs: must be a whole number >= 1, got {num_envs!r}")
        if isinstance(max_episode_steps, bool) or not isinstance(max_episode_steps, (int, np.integer)) or max_episode_steps < 1:
            raise ValueError(f"max_episode_steps: must be a whole number >= 1, got {max_episode_steps!r}")
        if not (control_interval > 0.0 and dt > 0.0 and math.isfinite(control_interval) and math.isfinite(dt)):
            raise ValueError(f"control_interval and dt: must be finite and > 0, got {control_interval}, {dt}")
        self.substeps = max(1, int(round(control_interval / dt)))
        if abs(self.substeps * dt - control_interval) > 1e-9 * control_interval:
            raise ValueError(f"control_interval {control_interval} s: must be a whole number of dt = {dt} s")
        self.num_envs = int(num_envs)
        self.max_episode_steps = int(max_episode_steps)
        self.fleet = Fleet(vessel, n=self.num_envs, dt=dt, seed=0 if seed is None else seed, params=params,
                           threads=threads)
        if current is not None:
            self.fleet.add_disturbance("current", **current)
        if waves is not None:
            self.fleet.add_disturbance("waves", **waves)
        self.describe = self.fleet.describe()
        self.state_names = list(self.describe["state_names"])
        self.input_names = list(self.describe["input_names"])
        self._x0 = self.fleet.state.copy()
        self._u0 = self.fleet.inputs.copy()
        self._steps = np.zeros(self.num_envs, dtype=np.int64)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._rngs = self._streams(seed)

    # -- helpers for subclasses ------------------------------------------------------------
    def _set_spaces(self, actions: int, high: list[float]) -> None:
        """Actions in Box(-1, 1, (actions,)); observations float32 in Box(-high, high)."""
        h = np.array(high, dtype=np.float32)
        action = gym.spaces.Box(-1.0, 1.0, shape=(actions,), dtype=np.float32)
        observation = gym.spaces.Box(-h, h, dtype=np.float32)
        self._action_box = action
        self.single_action_space = action
        self.single_observation_space = observation
        self.action_space = gym.vector.utils.batch_space(action, self.num_envs)
        self.observation_space = gym.vector.utils.batch_space(observation, self.num_envs)

    def _state_index(self, name: str, task: str) -> int:
        if name not in self.state_names:
            raise ValueError(f"{task}: vessel '{self.describe['name']}' has no state '{name}' "
                             f"(states {self.state_names})")
        return self.state_names.index(name)

    def _limit(self, channel: int, default: float) -> float:
        lim = self.describe["inputs"][channel]["limits"]
        return float(lim[1]) if lim else default

    def _streams(self, seed: SeedLike) -> list[np.random.Generator]:
        if seed is None or isinstance(seed, (int, np.integer)):
            if isinstance(seed, bool):
                raise TypeError("seed: give an int, a list of ints or None")
            if seed is not None and seed < 0:
                raise ValueError(f"seed: must be >= 0, got {seed}")
            return [gym.utils.seeding.np_random(None if seed is None else int(seed) + i)[0]
                    for i in range(self.num_envs)]
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed: a list needs one seed per sub-environment ({self.num_envs}), got {len(seeds)}")
        return [gym.utils.seeding.np_random(s)[0] for s in seeds]

    # -- the task (subclasses) -------------------------------------------------------------
    def _draw(self, rows: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        raise NotImplementedError

    def _command(self, a: np.ndarray, u: np.ndarray) -> None:
        raise NotImplementedError

    def _obs(self) -> np.ndarray:
        raise NotImplementedError

    def _reward(self, a: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _info(self) -> dict[str, Any]:
        return {}

    # -- stepping ----------------------------------------------------------------------------
    def _reset_rows(self, mask: np.ndarray) -> None:
        rows = np.flatnonzero(mask)
        x = self.fleet.state
        u = self.fleet.inputs
        x[rows] = self._x0[rows]
        u[rows] = self._u0[rows]
        self._draw(rows, x, u)
        self.fleet.set_state(x)
        self.fleet.step(u=u, steps=0)  # hold the reset commands; no time passes
        self._steps[rows] = 0

    def _actions(self, actions: Any) -> np.ndarray:
        box = self._action_box
        shape: tuple[int, ...] = box.shape
        a = np.asarray(actions, dtype=np.float64)
        if a.size != self.num_envs * int(np.prod(shape)):
            raise ValueError(f"actions: expected shape ({self.num_envs}, {', '.join(map(str, shape))}), "
                             f"got {np.shape(actions)}")
        a = a.reshape((self.num_envs, *shape))
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            i = tuple(int(k) for k in bad[0])
            raise ValueError(f"actions[{', '.join(map(str, i))}] = {a[i]}: must be finite "
                             f"({len(bad)} non-finite in all)")
        return np.clip(a, box.low, box.high)

    def _advance(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One control interval for every sub-environment, without autoreset."""
        a = self._actions(actions)
        u = self.fleet.inputs
        self._command(a, u)
        self.fleet.step(u=u, steps=self.substeps)
        self._steps += 1
        reward = self._reward(a).astype(np.float64)
        terminated = self.fleet.diverged.copy()
        truncated = self._steps >= self.max_episode_steps
        return self._obs(), reward, terminated, truncated

    def reset(self, *, seed: SeedLike = None, options: Optional[dict[str, Any]] = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every sub-environment (or those in ``options["reset_mask"]``); ``seed``: an int
        (sub-environment i gets ``seed + i``) or one seed per sub-environment."""
        if seed is not None:
            self._rngs = self._streams(seed)
        mask = np.ones(self.num_envs, dtype=bool)
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"], dtype=bool)
            if mask.shape != (self.num_envs,):
                raise ValueError(f"options['reset_mask']: expected shape ({self.num_envs},), got {mask.shape}")
        self._reset_rows(mask)
        self._autoreset[mask] = False
        return self._obs(), self._info()

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Hold the commands for one control interval and advance every vessel; the
        sub-environments whose episode ended on the previous step start anew instead (reward 0)."""
        obs, reward, terminated, truncated = self._advance(actions)
        if self._autoreset.any():
            self._reset_rows(self._autoreset)
            obs = self._obs()
            reward[self._autoreset] = 0.0
            terminated[self._autoreset] = False
            truncated[self._autoreset] = False
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, self._info()


class SingleTask(gym.Env):
    """One sub-environment of a :class:`FleetTask` as a ``gymnasium.Env`` (no autoreset: call
    ``reset`` after an episode ends). ``reset(seed=s)`` draws as sub-environment 0 of the vector
    environment reset with ``seed=s``."""

    metadata = {"render_modes": []}
    vector_class: type[FleetTask]

    def __init__(self, **kwargs: Any) -> None:
        if "num_envs" in kwargs:
            raise TypeError("num_envs: a single environment has one vessel (use the vector class or "
                            "gymnasium.make_vec)")
        self.env = self.vector_class(num_envs=1, **kwargs)
        self.action_space = self.env.single_action_space
        self.observation_space = self.env.single_observation_space
        self._needs_reset = True

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        obs, info = self.env.reset(seed=seed, options=options)
        self._needs_reset = False
        return obs[0], {k: v[0] for k, v in info.items()}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._needs_reset:
            raise RuntimeError("step() after the episode ended (or before the first reset): call reset()")
        a = np.asarray(action, dtype=np.float64)[None]
        obs, reward, terminated, truncated = self.env._advance(a)
        self._needs_reset = bool(terminated[0] or truncated[0])
        info = {k: v[0] for k, v in self.env._info().items()}
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), info
