"""Chapter 3's figures: what each draws, from the shipped agents, logs, ablation and sweep."""

import json

import numpy as np
import pytest

import elastolab as el
from elastolab.presentation import style
from elastolab.presentation import learning_figures as figures
from elastolab.designs.dqn.ablation import ABLATION_FILES, last_third_median, load_buffer_ablation
from elastolab.designs.dqn.agent import SHIPPED, shipped_agent
from elastolab.evaluation.generalisation import Sweep, generalisation_sweep


def test_corrections_draws_raw_smoothed_and_the_feedforward_in_mm():
    reference = el.rest_to_rest(0.55, 0.4)
    agent = shipped_agent("dqn")
    raw, smoothed = agent.raw_profile(reference, el.TESTBED), agent.design(reference, el.TESTBED)
    fbc = el.design("fbc", reference, el.TESTBED)
    ax = figures.corrections(reference, raw, smoothed, fbc).axes[0]
    lines = ax.get_lines()
    assert len(lines) == 3 and "mm" in ax.get_ylabel()
    t = lines[2].get_xdata()
    expected = 1e3 * (el.TESTBED.mass / el.TESTBED.stiffness) * reference(t, 2)  # (m/c) y_ref''
    np.testing.assert_allclose(lines[2].get_ydata(), expected, atol=1e-9)


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
@pytest.mark.parametrize("x, best, lines", [("episode", False, 1), ("wall_time", True, 2)])
def test_learning_curve_of_the_shipped_logs(method, x, best, lines):
    log = json.loads((SHIPPED[method] / "training_log.json").read_text())
    ax = figures.learning_curve(log, x=x, best=best).axes[0]
    assert len(ax.get_lines()) == lines
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(),
                               [100 * e["training_case_reduction"] for e in log])
    if best:  # the marked network is the delivered one: the best held-out score
        i = int(np.argmin([e["validation_score"] for e in log]))
        assert ax.get_lines()[1].get_xdata()[0] == log[i][x]


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_buffer_ablation_has_one_panel_per_size_with_the_last_third_medians(method):
    ablation = load_buffer_ablation(ABLATION_FILES[method])
    figure = figures.buffer_ablation(ablation)
    assert len(figure.axes) == len(ablation["curves"])
    seeds = len(ablation["seeds"])
    for ax, curve in zip(figure.axes, ablation["curves"].values()):
        medians = [line.get_ydata()[0] for line in ax.get_lines()[seeds:2 * seeds]]
        np.testing.assert_allclose(medians, 100 * last_third_median(curve["smoothed_reduction"]))


def test_generalisation_figure_draws_every_method_but_solid_in_its_colour(tmp_path):
    sweep = generalisation_sweep(("fbc", "linear_feedback", "solid"), times=(0.4, 0.47, 0.6),
                                 masses=(0.2, 0.281))
    sweep = Sweep.read(sweep.save(tmp_path / "sweep.json"))  # the JSON round trip keeps it
    figure = figures.generalisation(sweep)
    time_axis, mass_axis = figure.axes
    labels = [line.get_label() for line in mass_axis.get_lines() if not line.get_label()
              .startswith("_")]
    assert labels == [style.label("fbc"), style.label("linear_feedback")]
    fbc_line = time_axis.get_lines()[0]
    assert fbc_line.get_color() == style.color("fbc")
    np.testing.assert_allclose(fbc_line.get_ydata(),
                               np.maximum(100 * sweep.reduction("fbc", "time"), -100))
    # FBC's residual at 0.6 s is below the noise floor: drawn hollow
    hollow = time_axis.get_lines()[2]
    assert 0.6 in hollow.get_xdata() and hollow.get_markerfacecolor() == "white"


def test_one_distinct_colour_per_method_in_2d_and_3d():
    assert len(set(style.METHOD_COLORS.values())) == len(style.METHOD_COLORS)
    for method in style.METHOD_COLORS:  # the 3D scenes take the same colour as an integer
        assert f"#{style.color_int(method):06x}" == style.color(method)
        assert style.color_name(method) != style.color_name("unknown method")


def test_table1_log_and_its_figure():
    from elastolab.designs.dqn.table1 import bang_bang, load_table1_log

    log = load_table1_log()
    figure = figures.table1(log)
    curves, steps = figure.axes
    assert len(curves.get_lines()) == len(steps.get_lines()) == len(log["seeds"]) >= 3
    for seed in log["seeds"]:
        assert seed["corrections"].shape == (40,)
        assert bang_bang(seed["corrections"])["at_limits"] == pytest.approx(seed["at_limits"])


def test_shipped_sweeps_are_current():
    """The shipped generalisation sweep agrees with a recomputation from the shipped agents."""
    from elastolab.designs.dqn.agent import DATA

    shipped = Sweep.read(DATA["dqn"] / "generalisation_ideal.json")
    assert set(shipped.methods) >= {"dqn", "dqn_markov", "fbc", "fbc_damping", "linear_feedback"}
    times, masses = (0.4, 0.6), (0.2, 0.45)
    fresh = generalisation_sweep(("dqn", "dqn_markov", "linear_feedback", "solid"), times, masses)
    for method in fresh.methods:
        old_t = [shipped.time_residual[method][shipped.times.index(t)] for t in times]
        old_m = [shipped.mass_residual[method][shipped.masses.index(m)] for m in masses]
        np.testing.assert_allclose(fresh.time_residual[method], old_t, rtol=1e-9)
        np.testing.assert_allclose(fresh.mass_residual[method], old_m, rtol=1e-9)
    testbed = Sweep.read(DATA["dqn"] / "generalisation_testbed.json")
    assert testbed.plant == "testbed" and testbed.runs == 10 and testbed.times == shipped.times
