"""Double DQN: the eq. (6) target, the hand-written gradient, smoothing constraints, checkpoints."""

import json

import numpy as np
import pytest

import elastolab as el
from elastolab.designs.dqn.dynamics import ACTIONS
from elastolab.designs.dqn.agent import load, save
from elastolab.designs.dqn.network import Adam, QNetwork, double_dqn_target
from elastolab.designs.dqn.smoothing import raw_profile, smooth
from elastolab.designs.dqn.training import (RECIPE, TABLE1, DQNConfig, ReplayBuffer, n_step_transitions,
                                    train)


def _handcrafted(values_of_state):
    """A 2-48-101 network whose Q-values are ``values_of_state`` (101,) for obs (1, 0)."""
    q = QNetwork(1)
    q.theta[:] = 0.0
    q.w1[0, 0, 0] = 1.0                  # hidden unit 0 = relu(obs[0])
    q.w2[0, 0, :] = values_of_state      # Q(s, a) = obs[0] * values[a]
    return q


def test_double_dqn_target_uses_online_argmax_and_target_value():
    online_values = np.zeros(101, np.float32)
    online_values[7] = 5.0               # online network prefers action 7
    target_values = np.arange(101, dtype=np.float32)  # target network prefers action 100
    online, target = _handcrafted(online_values), _handcrafted(target_values)
    next_obs = np.array([[[1.0, 0.0]]], np.float32)
    u = double_dqn_target(online, target, np.array([[0.5]]), next_obs, np.array([[0.9]]))
    assert u[0, 0] == pytest.approx(0.5 + 0.9 * 7.0)     # target's value of the online argmax
    vanilla = 0.5 + 0.9 * target(next_obs).max()          # eq. (5) would give 0.5 + 0.9 * 100
    assert vanilla == pytest.approx(90.5)
    terminal = double_dqn_target(online, target, np.array([[0.5]]), next_obs, np.array([[0.0]]))
    assert terminal[0, 0] == pytest.approx(0.5)


def test_gradient_matches_finite_differences():
    rng = np.random.default_rng(0)
    q = QNetwork(2, seeds=[3, 4])
    q.theta = q.theta.astype(np.float64)
    q._bind(q, q.theta, 2)
    obs = rng.standard_normal((2, 6, 2))
    actions = rng.integers(0, 101, (2, 6))
    targets = rng.standard_normal((2, 6))
    _, grad = q.gradient(obs, actions, targets)
    for j in rng.choice(q.theta.size, 40, replace=False):
        q.theta[j] += 1e-6
        up = q.gradient(obs, actions, targets)[0].sum()
        q.theta[j] -= 2e-6
        down = q.gradient(obs, actions, targets)[0].sum()
        q.theta[j] += 1e-6
        assert grad[j] == pytest.approx((up - down) / 2e-6, abs=1e-6)


def test_networks_of_a_batch_are_independent_of_each_other():
    alone = QNetwork(1, seeds=[5])
    together = QNetwork(3, seeds=[1, 5, 9])
    np.testing.assert_array_equal(alone.theta, together.select(1).theta)


def test_n_step_returns_cut_at_the_episode_end():
    rewards = np.array([[[1.0, 2.0, 3.0]]])
    obs = np.arange(8, dtype=np.float32).reshape(1, 1, 4, 2)
    s, a, ret, s_next, discount = n_step_transitions(obs, np.zeros((1, 1, 3), int), rewards, 0.5, 2)
    np.testing.assert_allclose(ret[0], [1 + 0.5 * 2, 2 + 0.5 * 3, 3])
    np.testing.assert_allclose(discount[0], [0.25, 0.0, 0.0])
    np.testing.assert_array_equal(s_next[0, 0], obs[0, 0, 2])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_smoothing_pins_rest_at_both_ends(seed):
    reference = el.rest_to_rest(0.55, 0.4)
    corrections = np.random.default_rng(seed).choice(ACTIONS, 40)  # a chattering profile
    p = smooth(raw_profile(reference, corrections, 0.01), reference.start, reference.goal)
    assert p.degree == 19
    for t, value in ((0.0, 0.0), (0.4, 0.55)):
        assert float(p(t)) == pytest.approx(value, abs=1e-12)
        assert float(p(t, 1)) == pytest.approx(0.0, abs=1e-9)
        assert float(p(t, 2)) == pytest.approx(0.0, abs=1e-6)


def test_smoothing_is_the_least_squares_fit():
    """Any admissible perturbation of the fit (keeping the pins) has a larger L2 error."""
    reference = el.rest_to_rest(0.55, 0.4)
    corrections = np.random.default_rng(3).uniform(-0.01, 0.01, 40)
    raw = raw_profile(reference, corrections, 0.01)
    p = smooth(raw, 0.0, 0.55)
    t = np.linspace(0.0, 0.4, 40001)[:-1] + 0.4 / 80000
    error = lambda f: np.mean((f - raw(t)) ** 2)  # noqa: E731
    best = error(p(t))
    s = t / 0.4
    for k in range(4):
        bump = 1e-3 * s**3 * (1 - s) ** 3 * s**k
        assert error(p(t) + bump) > best and error(p(t) - bump) > best


def test_adam_matches_the_published_update():
    x = np.array([1.0], np.float64)
    opt = Adam(x, learning_rate=0.1)
    for _ in range(3):
        opt.step(np.array([2.0]))
    assert x[0] == pytest.approx(1.0 - 3 * 0.1, abs=1e-6)  # constant gradient: lr per step


def test_replay_buffer_keeps_only_the_most_recent_transitions():
    buffer = ReplayBuffer(seeds=1, capacity=5)
    for start in (0, 3, 6):  # 9 transitions into a ring of 5: 0..3 are overwritten
        k = np.arange(start, start + 3, dtype=np.float32)[None]
        buffer.add(np.stack([k, k], -1), k.astype(np.int64), k, np.stack([k, k], -1), k)
    assert buffer.size == 5
    assert sorted(buffer.action[0].tolist()) == [4, 5, 6, 7, 8]
    obs, action, ret, next_obs, discount = buffer.sample([np.random.default_rng(0)], 200)
    assert set(action[0].tolist()) == {4, 5, 6, 7, 8}
    np.testing.assert_array_equal(obs[0, :, 0], action[0])  # rows stay aligned


def test_a_buffer_smaller_than_one_round_of_episodes_is_refused():
    with pytest.raises(ValueError, match="buffer_size must be at least envs"):
        train(RECIPE.replace(episodes=1, buffer_size=100), seeds=[0], progress=False)


def test_training_is_reproducible_for_a_seed():
    config = RECIPE.replace(episodes=4, learning_starts=0, validate_every=2)
    first = train(config, seeds=[3], progress=False)
    second = train(config, seeds=[3], progress=False)
    np.testing.assert_array_equal(first.network.theta, second.network.theta)
    assert first.log[-1]["smoothed_reduction"] == second.log[-1]["smoothed_reduction"]


def test_checkpoint_round_trip_and_weights_only(tmp_path):
    import torch

    result = train(TABLE1.replace(episodes=2, learning_starts=0, validate_every=1), seeds=[1],
                   progress=False)
    save(result, tmp_path)
    state = torch.load(tmp_path / "agent.pt", weights_only=True)
    assert sorted(state) == ["b1", "b2", "w1", "w2"] and state["w1"].shape == (1, 2, 48)
    agent = load(tmp_path)
    np.testing.assert_array_equal(agent.network.theta, result.network.theta)
    assert agent.seed == 1 and agent.config == result.config
    assert len(json.loads((tmp_path / "training_log.json").read_text())) == 2


def test_bad_checkpoints_give_value_errors(tmp_path):
    import torch

    with pytest.raises(ValueError, match="does not exist"):
        load(tmp_path)
    result = train(TABLE1.replace(episodes=1, learning_starts=0), seeds=[0], progress=False)
    save(result, tmp_path)
    (tmp_path / "agent.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="weights-only"):
        load(tmp_path)
    torch.save({"w1": torch.zeros(1, 3, 48)}, tmp_path / "agent.pt")
    with pytest.raises(ValueError, match="w1, b1, w2, b2"):
        load(tmp_path)
    torch.save({"w1": torch.zeros(1, 3, 48), "b1": torch.zeros(1, 1, 48),
                "w2": torch.zeros(1, 48, 101), "b2": torch.zeros(1, 1, 101)}, tmp_path / "agent.pt")
    with pytest.raises(ValueError, match="shape"):
        load(tmp_path)


@pytest.mark.parametrize(
    "changes, name",
    [(dict(gamma=1.0), "gamma"), (dict(batch_size=0), "batch_size"),
     (dict(learning_rate=-1.0), "learning_rate"), (dict(n_step=0), "n_step")],
)
def test_bad_config_values_name_the_parameter(changes, name):
    with pytest.raises(ValueError, match=name):
        DQNConfig(**changes)


def test_linear_feedback_yardstick_reaches_the_issue_figures():
    from elastolab.designs.dqn.feedback import linear_feedback_corrections
    from elastolab.designs.dqn.training import score_corrections

    reference = el.rest_to_rest(0.55, 0.4)
    corrections = linear_feedback_corrections(reference)
    score = score_corrections(corrections, reference, el.TESTBED)
    # a = 1.5 e + 0.03 e': about 99 % raw and 94 % after smoothing (issue 3)
    assert score["raw_reduction"][0] > 0.97 and score["smoothed_reduction"][0] > 0.9
    np.testing.assert_array_equal(linear_feedback_corrections(reference, gain=0, rate_gain=0), 0.0)
    with pytest.raises(ValueError, match="gain"):
        linear_feedback_corrections(reference, gain=-1.0)
