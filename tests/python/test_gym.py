"""The gymnasium vector environment: spaces, seeding, next-step autoreset, rewards."""

import gymnasium as gym
import numpy as np
import pytest

from vesselsim.gym import HeadingEnv


def test_spaces_seeding_and_determinism():
    env = HeadingEnv(num_envs=6, seed=3)
    assert env.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs) and obs.shape == (6, 4)
    assert np.all(np.abs(info["heading_setpoint"]) <= np.radians(90.0))
    a = np.full((6, 1), 0.3, dtype=np.float32)
    assert env.action_space.contains(a)
    run = [env.step(a)[0] for _ in range(5)]
    again = HeadingEnv(num_envs=6, seed=3)
    o2, i2 = again.reset(seed=3)
    np.testing.assert_array_equal(i2["heading_setpoint"], info["heading_setpoint"])
    for o in run:
        np.testing.assert_array_equal(again.step(a)[0], o)
    # a different seed draws different set-points
    assert not np.array_equal(HeadingEnv(num_envs=6).reset(seed=4)[1]["heading_setpoint"], info["heading_setpoint"])
    with pytest.raises(ValueError, match="no rudder command"):
        HeadingEnv(vessel="supply")
    with pytest.raises(ValueError, match="actions"):
        env.step(np.zeros((5, 1)))


def test_next_step_autoreset():
    env = HeadingEnv(num_envs=2, max_episode_steps=3, seed=1)
    obs0, _ = env.reset(seed=1)
    z = np.zeros((2, 1), dtype=np.float32)
    for _ in range(2):
        _, _, term, trunc, _ = env.step(z)
        assert not trunc.any() and not term.any()
    _, reward, term, trunc, info = env.step(z)
    assert trunc.all() and not term.any() and np.all(reward < 0)
    # the next step resets (ignoring the action) and returns first observations with reward 0
    obs, reward, term, trunc, info2 = env.step(np.ones((2, 1), dtype=np.float32))
    np.testing.assert_array_equal(reward, 0.0)
    assert not trunc.any() and not term.any()
    assert np.all(obs[:, 2] == 0.0) and np.all(obs[:, 3] == 0.0), "straight running, rudder midships"
    assert not np.array_equal(info2["heading_setpoint"], info["heading_setpoint"])


def test_a_pd_autopilot_earns_more_than_holding_the_rudder_still():
    def episode(policy):
        env = HeadingEnv(num_envs=16, max_episode_steps=200, seed=7)
        obs, _ = env.reset(seed=7)
        total = np.zeros(16)
        for _ in range(200):
            obs, r, _, _, _ = env.step(policy(obs))
            total += r
        return total.mean()

    def pd(obs):
        e = np.arctan2(obs[:, 0], obs[:, 1])
        return np.clip(2.0 * e - 0.5 * obs[:, 2], -1, 1).reshape(-1, 1).astype(np.float32)

    idle = episode(lambda o: np.zeros((16, 1), dtype=np.float32))
    assert episode(pd) > 0.5 * idle, "the reward rewards steering to the set-point"


def test_the_new_craft_where_heading_control_makes_sense():
    # the Esso Osaka (a rudder, applied directly) steers in the environment: a full starboard
    # rudder for 60 s turns it to starboard, and the observation's rudder column is the command
    env = HeadingEnv(num_envs=2, vessel="esso_osaka", seed=0, heading_range_deg=10.0)
    obs, _ = env.reset(seed=0)
    for _ in range(60):
        obs, _, term, _, _ = env.step(np.ones((2, 1), dtype=np.float32))
    assert not term.any()
    assert np.all(obs[:, 2] > 0.0) and np.allclose(obs[:, 3], 1.0)
    # the foil craft and the SES have no rudder: a clear error, not a wrong environment
    for vessel in ("foil_craft", "ses"):
        with pytest.raises(ValueError, match="no rudder command"):
            HeadingEnv(vessel=vessel)
