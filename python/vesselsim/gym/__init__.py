"""gymnasium environments on vesselsim fleets: heading, LOS path following, station keeping, depth.

Every vector environment is one :class:`vesselsim.Fleet`, so one ``step`` call advances all its
sub-environments in Rust, in parallel; each task also has a single environment that passes
``gymnasium.utils.env_checker.check_env``. Importing this module registers the ids

============================  ==========================  ====================================
id                            single env                  vector env (``make_vec``)
============================  ==========================  ====================================
``vesselsim/Heading-v0``      :class:`HeadingSingleEnv`   :class:`HeadingEnv` (ships)
``vesselsim/PathFollowing-v0``  :class:`PathFollowingSingleEnv`  :class:`PathFollowingEnv` (ships)
``vesselsim/StationKeeping-v0``  :class:`StationKeepingSingleEnv`  :class:`StationKeepingEnv` (osv)
``vesselsim/Depth-v0``        :class:`DepthSingleEnv`     :class:`DepthEnv` (remus100, nps_auv)
============================  ==========================  ====================================

``gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`` builds the
fleet-backed vector environment. Needs gymnasium (``pip install "vesselsim[gym]"``).

Examples
--------
>>> import gymnasium as gym
>>> import vesselsim.gym
>>> env = gym.make("vesselsim/Depth-v0")
>>> obs, info = env.reset(seed=0)
>>> obs.shape
(5,)
>>> envs = gym.make_vec("vesselsim/Heading-v0", num_envs=4, vectorization_mode="vector_entry_point")
>>> envs.reset(seed=0)[0].shape
(4, 4)
"""

from __future__ import annotations

try:
    import gymnasium as gym
except ImportError as e:  # pragma: no cover - exercised only without gymnasium
    raise ImportError('vesselsim.gym needs gymnasium: pip install "vesselsim[gym]"') from e

from vesselsim.gym.tasks import (
    DepthEnv,
    DepthSingleEnv,
    HeadingEnv,
    HeadingSingleEnv,
    PathFollowingEnv,
    PathFollowingSingleEnv,
    StationKeepingEnv,
    StationKeepingSingleEnv,
)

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

_IDS = {
    "Heading": ("HeadingSingleEnv", "HeadingEnv"),
    "PathFollowing": ("PathFollowingSingleEnv", "PathFollowingEnv"),
    "StationKeeping": ("StationKeepingSingleEnv", "StationKeepingEnv"),
    "Depth": ("DepthSingleEnv", "DepthEnv"),
}

for _name, (_single, _vector) in _IDS.items():
    if f"vesselsim/{_name}-v0" not in gym.registry:
        gym.register(
            id=f"vesselsim/{_name}-v0",
            entry_point=f"vesselsim.gym.tasks:{_single}",
            vector_entry_point=f"vesselsim.gym.tasks:{_vector}",
        )
