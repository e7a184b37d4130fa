"""Double DQN learning: the eq. (6) target, torch's Adam, replay, n-step returns, determinism."""

import numpy as np
import pytest
import torch

import elastolab as el
from elastolab.designs.dqn import ACTIONS
from elastolab.designs.dqn.config import DQN, DQN_MARKOV, TABLE1, DQNConfig
from elastolab.designs.dqn.network import QNetwork, double_dqn_target
from elastolab.designs.dqn.policy import q_values
from elastolab.designs.dqn.smoothing import raw_profile, smooth, smooth_corrections
from elastolab.designs.dqn.training import (ReplayBuffer, mirrored, n_step_transitions, td_loss,
                                             train)
from elastolab.designs.dqn.vector_env import VectorElasticHandling


def _handcrafted(values_of_state):
    """A 2-48-101 network whose Q-values are obs[0] * ``values_of_state`` (101,) for obs[0] > 0."""
    q = QNetwork(1, seeds=[0])
    with torch.no_grad():
        for p in q.parameters():
            p.zero_()
        q.w1[0, 0, 0] = 1.0                                  # hidden unit 0 = relu(obs[0])
        q.w2[0, 0, :] = torch.as_tensor(values_of_state)     # Q(s, a) = obs[0] * values[a]
    return q


def test_double_dqn_target_differs_from_the_vanilla_target_where_the_networks_disagree():
    online_values = torch.zeros(101)
    online_values[7] = 5.0                         # the online network prefers action 7
    target_values = torch.arange(101.0)            # the target network prefers action 100
    online, target = _handcrafted(online_values), _handcrafted(target_values)
    next_obs = torch.tensor([[[1.0, 0.0]]])
    u = double_dqn_target(online, target, torch.tensor([[0.5]]), next_obs, torch.tensor([[0.9]]))
    assert u.item() == pytest.approx(0.5 + 0.9 * 7.0)       # eq. (6): target's value of action 7
    vanilla = 0.5 + 0.9 * target(next_obs).max().item()     # eq. (5) would give 90.5
    assert vanilla == pytest.approx(90.5)
    terminal = double_dqn_target(online, target, torch.tensor([[0.5]]), next_obs,
                                 torch.tensor([[0.0]]))
    assert terminal.item() == pytest.approx(0.5)


def test_td_loss_gradient_flows_only_into_the_online_network():
    online, target = QNetwork(1, seeds=[0]), QNetwork(1, seeds=[1])
    batch = (torch.randn(1, 8, 2), torch.randint(0, 101, (1, 8)), torch.randn(1, 8),
             torch.randn(1, 8, 2), torch.full((1, 8), 0.5))
    td_loss(online, target, batch).backward()
    assert all(p.grad is not None and p.grad.abs().sum() > 0 for p in [online.w2, online.b2])
    assert all(p.grad is None for p in target.parameters())


@pytest.mark.parametrize("loss", ["mse", "huber"])
def test_td_loss_is_the_mean_over_the_batch_summed_over_networks(loss):
    online, target = QNetwork(2, seeds=[0, 1]), QNetwork(2, seeds=[2, 3])
    batch = (torch.randn(2, 5, 2), torch.randint(0, 101, (2, 5)), torch.randn(2, 5),
             torch.randn(2, 5, 2), torch.full((2, 5), 0.8))
    obs, action, ret, next_obs, discount = batch
    u = double_dqn_target(online, target, ret, next_obs, discount)
    q = online(obs).gather(-1, action[..., None]).squeeze(-1)
    error = q - u
    expected = (error**2 if loss == "mse" else torch.where(
        error.abs() < 1, 0.5 * error**2, error.abs() - 0.5)).mean(dim=1).sum()
    assert td_loss(online, target, batch, loss).item() == pytest.approx(expected.item(), rel=1e-6)


def test_training_uses_torch_adam_and_matches_a_manual_adam_step():
    """One step of the training's optimiser is torch.optim.Adam's (no hand-written optimiser)."""
    import inspect

    import elastolab.designs.dqn.training as training

    assert "torch.optim.Adam(" in inspect.getsource(training.train)
    q = QNetwork(1, seeds=[4])
    start = {k: v.detach().clone() for k, v in q.named_parameters()}
    optimizer = torch.optim.Adam(q.parameters(), lr=1e-2, fused=True)
    loss = q(torch.ones(1, 3, 2)).square().mean()
    loss.backward()
    grads = {k: v.grad.clone() for k, v in q.named_parameters()}
    optimizer.step()
    for name, p in q.named_parameters():  # first Adam step: -lr * g / (|g| + eps)
        g = grads[name]
        expected = start[name] - 1e-2 * g / (g.abs() + 1e-8)
        torch.testing.assert_close(p.detach(), expected, rtol=1e-5, atol=1e-7)


def test_numpy_greedy_forward_equals_the_torch_module():
    q = QNetwork(3, seeds=[0, 1, 2], inputs=3)
    obs = torch.randn(3, 200, 3) * 3.0
    with torch.no_grad():
        expected = q(obs).numpy()
    got = q_values(q.numpy_views(), obs.numpy())
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-5)
    assert (got.argmax(-1) == expected.argmax(-1)).mean() > 0.999


def test_networks_of_a_batch_are_initialised_independently_of_each_other():
    alone = QNetwork(1, seeds=[5])
    together = QNetwork(3, seeds=[1, 5, 9])
    for name, p in alone.named_parameters():
        torch.testing.assert_close(p[0], getattr(together, name)[1], rtol=0, atol=0)


def test_initialisation_bounds_are_those_of_torch_linear():
    q = QNetwork(1, seeds=[0])
    assert q.w1.abs().max() <= 2**-0.5 and q.w2.abs().max() <= 48**-0.5
    assert q.w1.abs().max() > 0.6 * 2**-0.5 and q.w2.abs().max() > 0.9 * 48**-0.5


def test_n_step_returns_cut_at_the_episode_end():
    rewards = np.array([[[1.0, 2.0, 3.0]]])
    obs = np.arange(8, dtype=np.float32).reshape(1, 1, 4, 2)
    s, a, ret, s_next, discount = n_step_transitions(obs, np.zeros((1, 1, 3), int), rewards, 0.5, 2)
    np.testing.assert_allclose(ret[0], [1 + 0.5 * 2, 2 + 0.5 * 3, 3])
    np.testing.assert_allclose(discount[0], [0.25, 0.0, 0.0])
    np.testing.assert_array_equal(s_next[0, 0], obs[0, 0, 2])


@pytest.mark.parametrize("observation", ["error", "markov"])
def test_mirrored_transitions_are_those_of_the_mirrored_move(observation):
    """mirrored's claim, against the environment: the move of -0.55 m, started from -(e, e') and
    with every correction negated, gives -S, -A, the same n-step return and -S'."""
    rng = np.random.default_rng(3)
    actions = rng.integers(0, ACTIONS.size, (1, 2, 40))
    errors = rng.uniform(-1.0, 1.0, (2, 2)) * (0.002, 0.05)

    def transitions(distance, acts, errs):
        envs = VectorElasticHandling(2, distance=distance, observation=observation)
        obs, rewards = [envs.reset(errs)], []
        for k in range(acts.shape[-1]):
            o, r, _ = envs.step(acts[0, :, k])
            obs.append(o)
            rewards.append(r)
        return n_step_transitions(np.stack(obs, 1)[None], acts, np.stack(rewards, 1)[None], 0.8, 3)

    ours = transitions(0.55, actions, errors)
    both = mirrored(ours)
    theirs = transitions(-0.55, ACTIONS.size - 1 - actions, -errors)
    for original, image, mirror_move in zip(ours, both, theirs):
        n = original.shape[1]
        np.testing.assert_array_equal(image[:, :n], original)
        np.testing.assert_allclose(image[:, n:], mirror_move, rtol=1e-9, atol=1e-12)
    assert np.abs(ours[0]).max() > 0.1 and np.abs(ours[2]).max() > 1e-3   # not a trivial episode


def test_replay_buffer_keeps_only_the_most_recent_transitions():
    buffer = ReplayBuffer(seeds=1, capacity=5, obs_size=2)
    for start in (0, 3, 6):  # 9 transitions into a ring of 5: 0..3 are overwritten
        k = np.arange(start, start + 3, dtype=np.float32)[None]
        buffer.add(np.stack([k, k], -1), k.astype(np.int64), k, np.stack([k, k], -1), k)
    assert buffer.size == 5
    assert sorted(buffer.action[0].tolist()) == [4, 5, 6, 7, 8]
    obs, action, ret, next_obs, discount = buffer.sample([np.random.default_rng(0)], 200)
    assert set(action[0].tolist()) == {4, 5, 6, 7, 8}
    np.testing.assert_array_equal(obs[0, :, 0].numpy(), action[0].numpy())  # rows stay aligned


def test_a_buffer_smaller_than_one_round_of_episodes_is_refused():
    with pytest.raises(ValueError, match="buffer_size must be at least envs"):
        train(DQN.replace(episodes=1, buffer_size=100), seeds=[0], progress=False)


@pytest.mark.parametrize("config", [DQN, DQN_MARKOV], ids=["dqn", "dqn_markov"])
def test_training_is_reproducible_for_a_seed(config):
    config = config.replace(episodes=4, learning_starts=0, validate_every=2, envs=2)
    first = train(config, seeds=[3], progress=False)
    second = train(config, seeds=[3], progress=False)
    for name in first.weights:
        np.testing.assert_array_equal(first.weights[name], second.weights[name])
    assert first.log[-1]["validation_score"] == second.log[-1]["validation_score"]
    other = train(config, seeds=[4], progress=False)
    assert not np.array_equal(other.weights["w2"], first.weights["w2"])


def test_delivered_network_is_the_best_on_the_validation_cases():
    result = train(DQN.replace(episodes=6, learning_starts=0, validate_every=1, envs=2),
                   seeds=[0], progress=False)
    scores = [e["validation_score"][0] for e in result.log]
    assert result.log[-1]["best_validation_score"][0] == min(scores)
    from elastolab.designs.dqn.validation import Validator, validation_cases

    validator = Validator(validation_cases(), 1, el.TESTBED, DQN.env_options, DQN.smoothing,
                          readout_widths=DQN.readout_widths)
    per_width = validator.score(validator.residuals(result.weights))[0]
    assert per_width.min() == pytest.approx(min(scores), rel=1e-9)
    chosen = DQN.readout_widths[int(per_width.argmin())]
    assert result.readout_widths == [chosen]
    assert chosen in [e["readout_width"][0] for e in result.log]


@pytest.mark.parametrize("width", [3, 9])
def test_readout_is_the_argmax_of_q_averaged_over_neighbouring_actions(width):
    """Against scipy's moving average (the ends repeated) and the plain argmax for width 1."""
    from scipy.ndimage import uniform_filter1d

    from elastolab.designs.dqn.policy import greedy, neighbour_mean

    q = QNetwork(2, seeds=[0, 1], inputs=3)
    weights = q.numpy_views()
    obs = np.random.default_rng(0).normal(size=(2, 50, 3)).astype(np.float32)
    values = q_values(weights, obs).astype(np.float64)
    np.testing.assert_allclose(neighbour_mean(values, width),
                               uniform_filter1d(values, width, axis=-1, mode="nearest"), atol=1e-12)
    expected = uniform_filter1d(values, width, axis=-1, mode="nearest").argmax(axis=-1)
    assert np.array_equal(greedy(weights, obs, width), expected)
    assert np.array_equal(greedy(weights, obs, 1), values.argmax(axis=-1))
    assert not np.array_equal(expected, values.argmax(axis=-1))        # the readout matters here


def test_one_readout_width_per_network_is_each_network_read_alone():
    from elastolab.designs.dqn.policy import averaging_matrix, greedy

    q = QNetwork(3, seeds=[0, 1, 2], inputs=2)
    weights = q.numpy_views()
    obs = np.random.default_rng(1).normal(size=(3, 40, 2)).astype(np.float32)
    together = greedy(weights, obs, (1, 5, 13))
    for i, width in enumerate((1, 5, 13)):
        alone = {name: w[i:i + 1] for name, w in weights.items()}
        assert np.array_equal(together[i], greedy(alone, obs[i:i + 1], width)[0])
    with pytest.raises(ValueError, match="readout width must be an odd integer >= 1; got 4"):
        averaging_matrix((3, 4), 101)


def test_validation_chooses_the_readout_width_with_the_network():
    """Each width scored alone gives the per-width scores; the delivered agent reads out with
    the width of the best, and that width changes its actions."""
    from elastolab.designs.dqn.agent import Agent, trained
    from elastolab.designs.dqn.validation import Validator, validation_cases

    config = DQN.replace(episodes=3, learning_starts=0, validate_every=1, envs=2,
                         readout_widths=(1, 9), deliver="last")
    result = train(config, seeds=[0, 1], progress=False)
    together = Validator(validation_cases(), 2, el.TESTBED, config.env_options, config.smoothing,
                         readout_widths=(1, 9))
    scores = together.score(together.residuals(result.weights))            # (networks, widths)
    for j, width in enumerate((1, 9)):
        alone = Validator(validation_cases(), 2, el.TESTBED, config.env_options, config.smoothing,
                          readout_widths=(width,))
        np.testing.assert_allclose(alone.score(alone.residuals(result.weights))[:, 0],
                                   scores[:, j], rtol=1e-12)
    assert not np.allclose(scores[:, 0], scores[:, 1], rtol=1e-6)
    np.testing.assert_allclose(result.log[-1]["validation_score"], scores.min(axis=1), rtol=1e-9)
    assert result.readout_widths == [(1, 9)[j] for j in scores.argmin(axis=1)]
    reference = el.rest_to_rest(0.55, 0.4)
    wide = Agent(trained(result, 0).weights, config, 0, {}, readout_width=9)
    plain = Agent(trained(result, 0).weights, config, 0, {}, readout_width=1)
    assert not np.array_equal(wide.corrections(reference, el.TESTBED),
                              plain.corrections(reference, el.TESTBED))


@pytest.mark.parametrize("config", [DQN, DQN_MARKOV], ids=["dqn", "dqn_markov"])
def test_validation_beside_training_is_bit_for_bit_validation_within_it(config):
    """The worker process validates the same networks to the same numbers: the same log (but
    for the wall times), the same delivered networks and readouts, for two seeds at once."""
    config = config.replace(episodes=12, learning_starts=0, validate_every=2, envs=2)
    beside = train(config, seeds=[0, 1], progress=False, background=True)
    within = train(config, seeds=[0, 1], progress=False, background=False)
    assert len(beside.log) == len(within.log) == 6
    for a, b in zip(beside.log, within.log):
        assert {k: v for k, v in a.items() if k != "wall_time"} == \
            {k: v for k, v in b.items() if k != "wall_time"}
    for name in beside.weights:
        np.testing.assert_array_equal(beside.weights[name], within.weights[name])
    assert beside.readout_widths == within.readout_widths


def test_validations_run_in_a_worker_process_on_linux_with_two_cores():
    import os
    import sys

    from elastolab.designs.dqn.background import Validations

    validations = Validations(DQN, 1)
    try:
        expected = sys.platform.startswith("linux") and len(os.sched_getaffinity(0)) > 1
        assert (validations.pool is not None) == expected
    finally:
        validations.close()


def test_ctrl_c_while_waiting_for_the_last_validations_keeps_what_was_collected(monkeypatch):
    """A Ctrl-C during the final wait (the worker still busy) ends training as the first one
    does: interrupted, with every validation already taken back."""
    from elastolab.designs.dqn import background

    def impatient(self, wait=True):  # a busy worker: nothing before the end, then a Ctrl-C
        while wait and len(self.pending) > 1:
            yield self.pending.popleft()
        if wait:
            raise KeyboardInterrupt

    monkeypatch.setattr(background.Validations, "collect", impatient)
    result = train(DQN.replace(episodes=4, learning_starts=0, validate_every=1, envs=2),
                   seeds=[0], progress=False, background=False)
    assert result.interrupted and len(result.log) == 3       # the last one was still pending
    assert result.log[-1]["best_validation_score"][0] == min(
        e["validation_score"][0] for e in result.log)


def test_ctrl_c_returns_the_best_network_so_far(stop_training_after):
    stop_training_after(3)  # Ctrl-C in episode four
    result = train(DQN.replace(episodes=50, learning_starts=0, validate_every=1, envs=2),
                   seeds=[0], progress=False)
    assert result.interrupted and len(result.log) == 3
    assert result.log[-1]["best_validation_score"][0] == min(
        e["validation_score"][0] for e in result.log)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_smoothing_pins_rest_at_both_ends(seed):
    reference = el.rest_to_rest(0.55, 0.4)
    corrections = np.random.default_rng(seed).choice(ACTIONS, 40)  # a chattering profile
    for jerk_weight in (0.0, 1e-12):
        p = smooth_corrections(reference, corrections, 0.01, jerk_weight=jerk_weight)[0]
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


def test_jerk_penalty_trades_fit_for_jerk():
    reference = el.rest_to_rest(0.55, 0.4)
    corrections = np.random.default_rng(4).choice(ACTIONS[40:61], 40)
    t = np.linspace(0.0, 0.4, 4001)
    raw = raw_profile(reference, corrections, 0.01)
    fits = [smooth(raw, 0.0, 0.55, jerk_weight=w) for w in (0.0, 1e-12, 1e-10)]
    jerks = [np.sqrt(np.mean(p(t, 3) ** 2)) for p in fits]
    errors = [np.mean((p(t[:-1]) - raw(t[:-1])) ** 2) for p in fits]
    assert jerks[0] > jerks[1] > jerks[2] and errors[0] < errors[1] < errors[2]


@pytest.mark.parametrize(
    "changes, name",
    [(dict(gamma=1.0), "gamma"), (dict(batch_size=0), "batch_size"),
     (dict(learning_rate=-1.0), "learning_rate"), (dict(n_step=0), "n_step"),
     (dict(loss="l1"), "loss"), (dict(observation="phase"), "observation"),
     (dict(initial_error=-1e-3), "initial_error"), (dict(jerk_weight=float("nan")), "jerk_weight"),
     (dict(deliver="best"), "deliver"), (dict(episodes=True), "episodes"),
     (dict(readout_widths=(1, 4)), "readout_widths"), (dict(readout_widths=()), "readout_widths"),
     (dict(readout_widths=9), "readout_widths"), (dict(readout_widths=(True,)), "readout_widths")],
)
def test_bad_config_values_name_the_parameter(changes, name):
    with pytest.raises(ValueError, match=name):
        DQNConfig(**changes)


def test_table1_is_the_paper_table():
    assert (TABLE1.learning_rate, TABLE1.gamma, TABLE1.buffer_size, TABLE1.batch_size,
            TABLE1.target_update, TABLE1.exploration_decay) == (1e-3, 0.99, 10**6, 128, 30, 0.0036)
    assert TABLE1.observation == "error" and TABLE1.deliver == "last"
