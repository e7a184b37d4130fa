"""Chapter 4's figures: one log scale for boxes that span decades, the noise floor, the mass sweep."""

import numpy as np
import pytest

from elastolab.evaluation import analysis
from elastolab.evaluation import experiments as ex
from elastolab.presentation import experiment_figures as figures

METHODS = ("fbc_damping", "fbc", "solid")


@pytest.fixture(scope="module")
def time_runs():
    return ex.run_experiment("time", runs=2, methods=METHODS, seed=3)


def test_log_boxes_share_one_logarithmic_scale_and_draw_the_floor(time_runs):
    figure = figures.figure_boxes(time_runs, log=True, floor=0.15)
    visible = [ax for ax in figure.axes if ax.get_visible()]
    assert len(visible) == 3 and all(ax.get_yscale() == "log" for ax in visible)
    assert len({ax.get_ylim() for ax in visible}) == 1  # one scale: panels compare directly
    low, high = visible[0].get_ylim()
    residuals = np.concatenate([time_runs.residuals(m).ravel() for m in METHODS])
    assert low <= residuals.min() and residuals.max() <= high  # FBC's 0.2 and solid's 13 both shown
    for ax in visible:
        assert any(np.allclose(line.get_ydata(), 0.15) for line in ax.get_lines())
    assert any("noise floor" in t.get_text() for ax in visible for t in ax.texts)
    assert "log scale" in figure._supylabel.get_text()


def test_linear_boxes_keep_the_papers_own_scale_per_panel(time_runs):
    figure = figures.figure_boxes(time_runs)
    visible = [ax for ax in figure.axes if ax.get_visible()]
    assert all(ax.get_yscale() == "linear" and ax.get_ylim()[0] == 0 for ax in visible)
    assert len({ax.get_ylim() for ax in visible}) == 3


def test_mass_sweep_on_a_log_scale_labels_the_law():
    masses = np.linspace(0.1, 0.45, 15)
    figure = figures.figure_mass_sweep(masses, analysis.mass_sweep(masses), log=True, law="law")
    top, bottom = figure.axes
    assert top.get_yscale() == "log" and top.get_ylim()[0] == pytest.approx(0.01)
    assert bottom.get_yscale() == "linear"
    assert "law" in [t.get_text() for t in bottom.get_legend().get_texts()]
