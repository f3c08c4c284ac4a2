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


IDS = ["vesselsim/Heading-v0", "vesselsim/PathFollowing-v0", "vesselsim/StationKeeping-v0", "vesselsim/Depth-v0"]


@pytest.mark.parametrize("env_id", IDS)
def test_registered_single_envs_pass_the_checker(env_id):
    from gymnasium.utils.env_checker import check_env

    import vesselsim.gym  # noqa: F401  (registers the ids)

    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=5)
    assert env.observation_space.contains(obs)
    obs2, _ = env.reset(seed=5)
    np.testing.assert_array_equal(obs, obs2)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert isinstance(reward, float) and env.observation_space.contains(obs)


@pytest.mark.parametrize("env_id", IDS)
def test_make_vec_builds_one_fleet_whose_env_i_is_the_single_env_seeded_s_plus_i(env_id):
    import vesselsim.gym  # noqa: F401

    envs = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    assert envs.unwrapped.fleet.n == 3
    obs, _ = envs.reset(seed=10)
    single = gym.make(env_id)
    o2, _ = single.reset(seed=12)
    np.testing.assert_array_equal(obs[2], o2)
    a = np.stack([envs.single_action_space.sample() * 0.0 + 0.5] * 3)
    ov, rv, *_ = envs.step(a)
    os_, rs, *_ = single.step(a[2])
    np.testing.assert_array_equal(ov[2], os_)
    assert rv[2] == rs
    # a list of seeds, one per sub-environment
    o3, _ = envs.reset(seed=[12, 11, 10])
    np.testing.assert_array_equal(o3[0], o2)
    with pytest.raises(ValueError, match="one seed per sub-environment"):
        envs.reset(seed=[1, 2])


def test_vessels_that_cannot_do_the_task_are_rejected():
    from vesselsim.gym import DepthEnv, PathFollowingEnv, StationKeepingEnv

    with pytest.raises(ValueError, match="StationKeepingEnv: vessel 'mariner' has no thrusters"):
        StationKeepingEnv(vessel="mariner")
    with pytest.raises(ValueError, match="DepthEnv: vessel 'mariner' has no stern plane"):
        DepthEnv(vessel="mariner")
    with pytest.raises(ValueError, match="PathFollowingEnv: vessel 'supply' has no rudder"):
        PathFollowingEnv(vessel="supply")
    with pytest.raises(TypeError, match="num_envs"):
        gym.make("vesselsim/Depth-v0", num_envs=3)


def _episode(env, policy, steps):
    obs, _ = env.reset(seed=3)
    total = np.zeros(env.num_envs)
    for _ in range(steps):
        obs, r, term, _, _ = env.step(policy(obs))
        assert not term.any()
        total += r
    return total.mean()


def test_los_steering_follows_the_path_and_a_current_option_acts():
    from vesselsim.gym import PathFollowingEnv

    def los(obs):
        h = np.arctan2(obs[:, 0], obs[:, 1])
        return np.clip(3.0 * h - 0.5 * obs[:, 3], -1, 1).reshape(-1, 1).astype(np.float32)

    def idle(obs):
        return np.zeros((len(obs), 1), np.float32)

    env = PathFollowingEnv(num_envs=8, max_episode_steps=400, seed=3)
    steered = _episode(env, los, 400)
    assert steered > 2.0 * _episode(PathFollowingEnv(num_envs=8, max_episode_steps=400, seed=3), idle, 400)
    assert np.abs(env._cross_track()).max() < 30.0, "LOS brings every ship onto its path"
    drift = PathFollowingEnv(num_envs=2, seed=3, current={"speed": 1.0, "direction_deg": 90.0})
    calm = PathFollowingEnv(num_envs=2, seed=3)
    for e in (drift, calm):
        e.reset(seed=3)
        for _ in range(50):
            e.step(np.zeros((2, 1), np.float32))
    assert not np.allclose(drift.fleet.eta[:, 1], calm.fleet.eta[:, 1])


def test_a_pitch_loop_brings_the_auv_to_its_depth():
    from vesselsim.gym import DepthEnv

    env = DepthEnv(num_envs=4, seed=1, max_episode_steps=400)
    obs, info = env.reset(seed=1)

    def dive(obs):
        # depth error -> pitch reference -> stern plane (the model's sign: + plane pitches up)
        theta_d = np.clip(0.8 * obs[:, 0], -0.4, 0.4)
        return np.clip(-4.0 * (theta_d - obs[:, 1]) + 0.05 * obs[:, 3], -1, 1).reshape(-1, 1).astype(np.float32)

    start = np.abs(obs[:, 0]).copy()
    for _ in range(400):
        obs, _, term, _, _ = env.step(dive(obs))
        assert not term.any()
    assert np.all(np.abs(obs[:, 0]) < np.maximum(0.3 * start, 0.1)), (start, obs[:, 0])
