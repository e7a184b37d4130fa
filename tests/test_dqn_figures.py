"""Chapter 3's figures: what each draws, from the shipped agent, log and ablation."""

import json

import numpy as np
import pytest

import elastolab as el
from elastolab.presentation import learning_figures as figures
from elastolab.designs.dqn.ablation import last_third_median, load_buffer_ablation
from elastolab.designs.dqn.agent import SHIPPED, shipped_agent


def test_corrections_draws_raw_smoothed_and_the_feedforward_in_mm():
    reference = el.rest_to_rest(0.55, 0.4)
    agent = shipped_agent()
    raw, smoothed = agent.raw_profile(reference, el.TESTBED), agent.design(reference, el.TESTBED)
    fbc = el.design("fbc", reference, el.TESTBED)
    ax = figures.corrections(reference, raw, smoothed, fbc).axes[0]
    lines = ax.get_lines()
    assert len(lines) == 3 and "mm" in ax.get_ylabel()
    t = lines[2].get_xdata()
    expected = 1e3 * (el.TESTBED.mass / el.TESTBED.stiffness) * reference(t, 2)  # (m/c) y_ref''
    np.testing.assert_allclose(lines[2].get_ydata(), expected, atol=1e-9)


@pytest.mark.parametrize("x, best, lines", [("episode", False, 1), ("wall_time", True, 2)])
def test_learning_curve_of_the_shipped_log(x, best, lines):
    log = json.loads((SHIPPED / "training_log.json").read_text())
    ax = figures.learning_curve(log, x=x, best=best).axes[0]
    assert len(ax.get_lines()) == lines
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(),
                               [100 * e["smoothed_reduction"] for e in log])


def test_buffer_ablation_has_one_panel_per_size_with_the_last_third_medians():
    ablation = load_buffer_ablation()
    figure = figures.buffer_ablation(ablation)
    assert len(figure.axes) == len(ablation["curves"])
    seeds = len(ablation["seeds"])
    for ax, curve in zip(figure.axes, ablation["curves"].values()):
        medians = [line.get_ydata()[0] for line in ax.get_lines()[seeds:2 * seeds]]
        np.testing.assert_allclose(medians, 100 * last_third_median(curve["smoothed_reduction"]))
