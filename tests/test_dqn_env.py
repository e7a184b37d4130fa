"""The Double DQN environment: Gymnasium API, exactness against the closed-form simulator."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import elastolab as el
from elastolab.designs.dqn import ACTIONS, ENV_ID, ElasticHandlingEnv, VectorElasticHandling
from elastolab.designs.dqn.smoothing import deployed, raw_profile
from elastolab.designs.dqn.vector_env import (ACTION_PENALTY, OBSERVATION_SCALE,
                                      REFERENCE_ACCELERATION_SCALE, episode_return, rollout)


@pytest.mark.parametrize("kwargs", [{}, dict(observation="markov"),
                                    dict(initial_error=0.005, initial_rate=0.1),
                                    dict(render_mode="rgb_array")])
def test_registered_env_passes_gymnasium_checker(kwargs):
    env = gym.make(ENV_ID, **kwargs)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*infinity.*")  # unbounded errors are honest
        check_env(env.unwrapped, skip_render_check=kwargs.get("render_mode") is None)
    assert env.action_space.n == 101
    assert env.observation_space.shape == ((3,) if kwargs.get("observation") == "markov" else (2,))


@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
def test_render_modes_gymnasium_expects(render_mode):
    env = ElasticHandlingEnv(render_mode=render_mode)
    env.reset(seed=0)
    env.step(50)
    frame = env.render()
    if render_mode is None:
        assert frame is None
    else:
        assert frame.shape == (64, 320, 3) and frame.dtype == np.uint8 and frame.min() < 255
    with pytest.raises(ValueError, match="render_mode"):
        ElasticHandlingEnv(render_mode="human")


def test_random_initial_errors_follow_the_seed():
    env = ElasticHandlingEnv(initial_error=0.004, initial_rate=0.08)
    first, _ = env.reset(seed=5)
    again, _ = env.reset(seed=5)
    other, _ = env.reset(seed=6)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    e, rate = first * OBSERVATION_SCALE
    assert abs(e) <= 0.004 + 1e-9 and abs(rate) <= 0.08 + 1e-9 and (e, rate) != (0.0, 0.0)
    assert np.array_equal(ElasticHandlingEnv().reset(seed=5)[0], [0.0, 0.0])


def test_initial_error_is_the_object_displaced_and_moving():
    """A start with errors (e0, e0') is the free swing of the plant from that state."""
    load = el.TESTBED
    envs = VectorElasticHandling(1, load)
    obs = envs.reset(errors=[[0.002, -0.03]])
    np.testing.assert_allclose(obs[0] * OBSERVATION_SCALE, [0.002, -0.03], atol=1e-15)
    obs, _, _ = envs.step([50])
    plain = VectorElasticHandling(1, load)
    plain.reset()
    base, _, _ = plain.step([50])
    # the difference is the free response x' = A x from (y, y') = (-e0, -e0') over one step
    from scipy.linalg import expm

    a = np.array([[0.0, 1.0], [-load.stiffness / load.mass, -load.damping / load.mass]])
    free = expm(a * 0.01) @ np.array([-0.002, 0.03])
    np.testing.assert_allclose((base - obs)[0] * OBSERVATION_SCALE, free, rtol=1e-9)


def test_markov_observation_carries_the_reference_acceleration_of_the_coming_step():
    envs = VectorElasticHandling(1, observation="markov")
    reference = envs.reference
    obs = envs.reset()
    seen = [obs[0, 2]]
    for _ in range(envs.steps):
        obs, _, _ = envs.step([50])
        seen.append(obs[0, 2])
    middle = 0.01 * np.arange(40) + 0.005
    np.testing.assert_allclose(np.array(seen[:-1]) * REFERENCE_ACCELERATION_SCALE,
                               reference(middle, 2), rtol=1e-12)
    assert seen[-1] == 0.0


@pytest.mark.parametrize(
    "load, duration, control_step",
    [(el.TESTBED, 0.4, 0.01), (el.TESTBED.with_mass(0.15), 0.6, 0.02), (el.ElasticLoad(damping=2.0), 0.4, 0.005)],
)
def test_env_matches_exact_simulation_of_the_raw_profile(load, duration, control_step):
    """Observations and rewards agree with elastolab.simulate of the step profile (an independent path)."""
    env = ElasticHandlingEnv(load=load, duration=duration, control_step=control_step, settling_time=0.1)
    rng = np.random.default_rng(1)
    obs, _ = env.reset(seed=0)
    observations, rewards, actions = [obs], [], []
    terminated = False
    while not terminated:
        action = int(rng.integers(0, 101))
        obs, reward, terminated, truncated, _ = env.step(action)
        observations.append(obs), rewards.append(reward), actions.append(ACTIONS[action])
        assert not truncated
    reference = el.rest_to_rest(0.55, duration)
    profile = deployed(raw_profile(reference, actions, control_step), reference)
    k = np.arange(len(actions))
    t_left = np.nextafter(control_step * (k + 1), 0.0)  # just before the next action
    sim = el.simulate(profile, load, t=t_left)
    error = np.stack([reference(t_left) - sim.position, reference(t_left, 1) - sim.velocity], axis=1)
    observed = np.array(observations[1:]) * OBSERVATION_SCALE
    np.testing.assert_allclose(observed[:-1], error[:-1], atol=2e-6)  # float32 observations
    settle = duration + control_step * np.arange(1, round(0.1 / control_step) + 1)
    after = el.simulate(profile, load, t=settle)
    settle_cost = np.abs(reference(settle) - after.position).sum() + np.abs(after.velocity).sum()
    expected = -np.abs(error).sum(axis=1) - ACTION_PENALTY * np.abs(actions)
    expected[-1] -= settle_cost
    np.testing.assert_allclose(rewards, expected, rtol=1e-9, atol=1e-12)


def test_vector_env_agrees_with_single_env():
    envs = VectorElasticHandling(4)
    env = ElasticHandlingEnv()
    rng = np.random.default_rng(2)
    actions = rng.integers(0, 101, size=(envs.steps, 4))
    envs.reset()
    totals = np.zeros(4)
    for row in actions:
        _, reward, done = envs.step(row)
        totals += reward
    assert done
    for i in range(4):
        env.reset()
        total = sum(env.step(int(a))[1] for a in actions[:, i])
        assert total == pytest.approx(totals[i], rel=1e-12)


@pytest.mark.parametrize("observation", ["error", "markov"])
def test_episode_return_is_what_the_gymnasium_env_pays(observation):
    """A feedback law's episode in 3 copies: its corrections and return are the single env's."""
    def law(obs):  # a = 1.5 e + 0.03 e' (+ (m/c) y_ref''), rounded to the grid, one gain a copy
        a = (np.array([0.5, 1.5, 3.0]) * obs[:, 0] * OBSERVATION_SCALE[0]
             + 0.03 * obs[:, 1] * OBSERVATION_SCALE[1])
        if observation == "markov":
            a += el.TESTBED.mass / el.TESTBED.stiffness * REFERENCE_ACCELERATION_SCALE * obs[:, 2]
        return np.clip(np.rint((a - ACTIONS[0]) / (ACTIONS[1] - ACTIONS[0])), 0, 100).astype(int)

    envs = VectorElasticHandling(3, observation=observation)
    returns, corrections = episode_return(law, envs), rollout(law, envs)
    env = ElasticHandlingEnv(observation=observation)
    for i in range(3):
        obs, _ = env.reset()
        total, done, k = 0.0, False, 0
        while not done:
            action = int(law(np.repeat(obs[None], 3, axis=0))[i])
            assert ACTIONS[action] == corrections[i, k]
            obs, reward, done, _, _ = env.step(action)
            total, k = total + reward, k + 1
        assert total == pytest.approx(returns[i], rel=1e-12)
    assert len(set(returns.round(6))) == 3   # three laws, three returns


def test_uncorrected_episode_ends_with_the_solid_swing():
    """a = 0 leaves the reference's residual swing: amplitude 12.94 m/s^2 / omega^2 at T."""
    envs = VectorElasticHandling(1)
    envs.reset()
    for _ in range(envs.steps):
        obs, _, _ = envs.step([50])
    e, de = obs[0] * OBSERVATION_SCALE
    omega = el.TESTBED.natural_frequency
    amplitude = np.hypot(e, de / omega)
    assert amplitude * omega**2 == pytest.approx(12.94, rel=0.02)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(duration=0.405), "duration"),
        (dict(control_step=-0.01), "control_step"),
        (dict(settling_time=0.015), "settling_time"),
        (dict(distance=float("nan")), "distance"),
        (dict(load="heavy"), "load"),
    ],
)
def test_bad_env_arguments_name_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ElasticHandlingEnv(**kwargs)


def test_bad_action_and_step_after_end():
    env = ElasticHandlingEnv()
    env.reset()
    with pytest.raises(ValueError, match="action"):
        env.step(101)
    for _ in range(40):
        env.step(50)
    with pytest.raises(ValueError, match="reset"):
        env.step(50)


def test_discounted_return_from_given_starts():
    """gamma^k weights and initial errors, against the same episode stepped by hand."""
    envs = VectorElasticHandling(2)
    starts = np.array([[0.001, -0.02], [-0.002, 0.05]])

    def law(obs):
        return np.clip(np.rint(50 + 3 * obs[:, 0]), 0, 100).astype(int)

    got = episode_return(law, envs, 0.8, starts)
    obs, expected = envs.reset(starts), np.zeros(2)
    for k in range(envs.steps):
        obs, reward, _ = envs.step(law(obs))
        expected += 0.8**k * reward
    np.testing.assert_allclose(got, expected, rtol=1e-15)
    assert got[0] != got[1]
    with pytest.raises(ValueError, match="gamma"):
        episode_return(law, envs, 1.5)
