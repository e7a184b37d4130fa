"""Chapter 3's course layer: the eq. (6) checker, the a* exercise, the training-log figure."""

import json

import numpy as np
import pytest
import torch

import elastolab as el
from elastolab.course.chapter3 import (check_double_dqn_target, largest_ideal_correction_mm,
                                       reference_n_step_target)
from elastolab.designs.dqn.agent import SHIPPED
from elastolab.designs.dqn.network import QNetwork, double_dqn_target
from elastolab.evaluation.generalisation import generalisation_sweep
from elastolab.presentation import learning_figures as figures


def _right(rewards, gamma, q_online, q_target, terminal):
    n = rewards.shape[1]
    best = q_online.argmax(dim=1, keepdim=True)
    bootstrap = gamma**n * q_target.gather(1, best).squeeze(1)
    return (rewards * gamma ** torch.arange(n)).sum(dim=1) + torch.where(terminal, 0.0, bootstrap)


def test_the_checker_is_silent_while_the_stub_is_unimplemented():
    def stub(rewards, gamma, q_online, q_target, terminal):
        raise NotImplementedError

    assert check_double_dqn_target(stub) is None
    assert check_double_dqn_target(lambda *args: None) is None


def test_a_right_target_passes_as_tensor_and_as_array():
    assert check_double_dqn_target(_right).correct
    assert check_double_dqn_target(lambda *args: _right(*args).numpy()).correct


@pytest.mark.parametrize("wrong, words", [
    (lambda r, g, qo, qt, term: _right(r, g, qt, qt, term), "eq. (5)"),
    (lambda r, g, qo, qt, term: _right(r, g, qo, qo, term), "valued the action with the online"),
    (lambda r, g, qo, qt, term: _right(r, g, qo, qt, torch.zeros_like(term)), "past the end"),
    (lambda r, g, qo, qt, term: _right(r, g, qo, qt, term) - (r * g ** torch.arange(r.shape[1]))
     .sum(dim=1) + r.sum(dim=1), "not discounted"),
    (lambda r, g, qo, qt, term: _right(r, g, qo, qt, term) + (g - g**r.shape[1]) * torch.where(
        term, 0.0, qt.gather(1, qo.argmax(1, keepdim=True)).squeeze(1)), "carries gamma^n"),
    (lambda r, g, qo, qt, term: _right(r, g, qo, qt, term)[:3], "shape"),
    (lambda r, g, qo, qt, term: _right(r, g, qo, qt, term) + 0.01, "differ"),
])
def test_a_wrong_target_is_refused_with_the_slip_named(wrong, words):
    feedback = check_double_dqn_target(wrong)
    assert not feedback.correct and words in feedback.message


def test_the_reference_target_is_the_package_target_for_one_step():
    online, target = QNetwork(1, seeds=[0]), QNetwork(1, seeds=[1])
    rng = np.random.default_rng(0)
    next_obs = torch.as_tensor(rng.standard_normal((1, 16, 2)), dtype=torch.float32)
    reward = torch.as_tensor(-rng.random((1, 16)), dtype=torch.float32)
    terminal = rng.random(16) < 0.3
    discount = torch.as_tensor(np.where(terminal, 0.0, 0.8)[None], dtype=torch.float32)
    with torch.no_grad():
        q_online, q_target = online(next_obs)[0].numpy(), target(next_obs)[0].numpy()
    mine = reference_n_step_target(reward[0].numpy()[:, None], 0.8, q_online, q_target, terminal)
    package = double_dqn_target(online, target, reward, next_obs, discount)[0].numpy()
    np.testing.assert_allclose(mine, package, rtol=1e-5, atol=1e-6)


def test_the_largest_ideal_correction_is_dominated_by_m_over_c_times_the_peak_acceleration():
    load, reference = el.TESTBED, el.rest_to_rest(0.55, 0.4)
    t = np.linspace(0.0, 0.4, 4001)
    a_star = (load.damping / load.stiffness) * reference(t, 1) \
        + (load.mass / load.stiffness) * reference(t, 2)
    assert largest_ideal_correction_mm() == pytest.approx(1e3 * np.abs(a_star).max(), rel=1e-9)
    m_over_c = 1e3 * load.mass / load.stiffness * np.abs(reference(t, 2)).max()
    assert largest_ideal_correction_mm() == pytest.approx(m_over_c, rel=0.05)


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_training_log_draws_the_cost_and_both_ratios_of_the_shipped_log(method):
    log = json.loads((SHIPPED[method] / "training_log.json").read_text())
    top, bottom = figures.training_log(log).axes
    np.testing.assert_allclose(top.get_lines()[0].get_ydata(), [-e["return"] for e in log])
    training, score, delivered = bottom.get_lines()[:3]
    np.testing.assert_allclose(training.get_ydata(), [1 - e["training_case_reduction"] for e in log])
    np.testing.assert_allclose(score.get_ydata(), [e["validation_score"] for e in log])
    best = min(log, key=lambda e: e["validation_score"])
    assert delivered.get_xdata()[0] == best["episode"]
    assert top.get_yscale() == bottom.get_yscale() == "log"


def test_generalisation_stacked_puts_the_panels_one_above_the_other():
    sweep = generalisation_sweep(("fbc", "solid"), times=(0.4, 0.5), masses=(0.2, 0.281))
    time_axis, mass_axis = figures.generalisation(sweep, stacked=True).axes
    assert time_axis.get_position().y0 > mass_axis.get_position().y1 - 1e-9
    assert "motion time" in time_axis.get_xlabel() and "mass" in mass_axis.get_xlabel()


def test_the_learning_loop_has_four_boxes_and_four_arrows():
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    ax = figures.mdp_loop().axes[0]
    assert sum(isinstance(p, FancyBboxPatch) for p in ax.patches) == 4
    assert sum(isinstance(p, FancyArrowPatch) for p in ax.patches) == 4
    texts = " ".join(t.get_text() for t in ax.texts)
    assert "agent" in texts and "10 ms" in texts and "reward" in texts


def test_law_map_shades_each_law_by_its_cost_above_the_best_and_dots_those_that_meet():
    pairs = np.array([(k_e, k_rate) for k_e in (0.0, 1.0, 2.0) for k_rate in (0.0, 0.01)])
    objective = -1.0 - pairs[:, 0] * 0.2 - pairs[:, 1] * 10     # best at (0, 0); (2, 0.01) costs 50 % more
    meets = pairs[:, 0] >= 1.0
    figure = figures.law_map({"a": dict(pairs=pairs, objective=objective, meets=meets,
                                        marks=[((0.0, 0.0), "best")])}, clip=40.0)
    ax = figure.axes[0]
    shading = ax.collections[0].get_array().reshape(2, 3)      # rows k_rate, columns k_e
    expected = np.clip(100 * (-1.0 - objective) / 1.0, 0, 40).reshape(3, 2).T
    np.testing.assert_allclose(shading, expected)
    dots = ax.get_lines()[0]
    np.testing.assert_array_equal(dots.get_xdata(), pairs[meets, 0])
    np.testing.assert_allclose(dots.get_ydata(), 1e3 * pairs[meets, 1])
    with pytest.raises(ValueError, match="full grid"):
        figures.law_map({"a": dict(pairs=pairs[:-1], objective=objective[:-1], meets=meets[:-1], marks=[])})
