"""Figures of the experiments (paper Figs. 3-5) and of the mass sweep on the ideal plant.

Each function returns a :class:`matplotlib.figure.Figure` in the course style
(:mod:`elastolab.presentation.style`).
"""

from __future__ import annotations

import string

import numpy as np

from ..evaluation.analysis import mismatch_factor
from ..evaluation.experiments import PAPER_METHODS, Results
from ..model.scenario import PAPER
from . import style

__all__ = ["figure_signals", "figure_boxes", "figure_mass_sweep"]

WIDTH = 5.0
"""Figure width in inches: at 5 in (not 6) the labels stay legible when a phone shrinks the
figure to its 390 px column."""


def _letter(method: str, methods) -> str:
    """The paper's panel letter of ``method`` (a FBC damping, b FBC, c Double DQN, d solid)."""
    order = PAPER_METHODS + tuple(m for m in methods if m not in PAPER_METHODS)
    return string.ascii_lowercase[order.index(method)]


def _simulated_note(ideal: bool, runs=None) -> str:
    where = "ideal plant, eq. (7)" if ideal else "virtual testbed"
    boxes = f", {runs} runs a box" if runs else ""
    return f"simulated: elastolab {where}{boxes} (not the paper's robot)"


@style.styled
def figure_signals(recordings: dict, ideal: bool = False):
    """Fig. 3: sensor II of each method against solid, areas I and II shaded."""
    others = [m for m in recordings if m != "solid"]
    height = 1.9 * len(others) + 0.6
    figure, axes = style.new_figure(WIDTH, height, layout=None, nrows=len(others), sharex=True,
                                    squeeze=False)
    figure.subplots_adjust(left=0.12, right=0.97, top=1 - 0.35 / height, bottom=0.75 / height,
                           hspace=0.35)
    solid = recordings.get("solid")
    for method, ax in zip(others, axes[:, 0]):
        run, letter = recordings[method], _letter(method, others)
        ax.axvspan(run.start, run.arrival, color=style.INK, alpha=0.12, lw=0)
        ax.axvspan(run.arrival, run.arrival + run.window, color=style.INK, alpha=0.04, lw=0)
        for x, name in ((0.5 * (run.start + run.arrival), "I"),
                        (run.arrival + 0.5 * run.window, "II")):
            ax.text(x, 0.96, name, transform=ax.get_xaxis_transform(), ha="center", va="top")
        if solid is not None:
            ax.plot(solid.t, solid.sensor_object, color=style.color("solid"), lw=0.8, label="solid")
        ax.plot(run.t, run.sensor_object, color=style.color(method), lw=0.9, label=style.label(method))
        ax.set(ylabel="sensor II (m/s²)", title=f"({letter}) {style.label(method)} vs solid")
        ax.legend(loc="lower right", fontsize=8, ncols=2)
    axes[-1, 0].set(xlabel="time (s)", xlim=(0, solid.t[-1] if solid is not None else None))
    style.mark_simulated(figure, _simulated_note(ideal))
    return figure


@style.styled
def figure_boxes(results: Results, log: bool = False, floor: float | None = None):
    """Fig. 4 or 5: box plots of the residual, one panel per method.

    Parameters
    ----------
    results : Results
        One experiment (:func:`elastolab.evaluation.experiments.run_experiment`).
    log : bool
        False: each panel has its own linear scale, as in the paper.  True: all
        panels share one logarithmic scale, so that methods whose residuals
        differ by decades (FBC's 0.2 m/s² against solid's 13) can be compared
        panel to panel.
    floor : float, optional
        A residual (m/s²) drawn as a dotted line in every panel, e.g. the
        sensor-noise floor below which no method can be told apart.
    """
    n = len(results.methods)
    cols = 2 if n > 1 else 1
    rows = -(-n // cols)
    height = 2.6 * rows + 0.5
    figure, axes = style.new_figure(WIDTH, height, layout=None, nrows=rows, ncols=cols, squeeze=False,
                                    sharey=bool(log))
    figure.subplots_adjust(left=0.12, right=0.98, top=1 - 0.3 / height, bottom=0.75 / height,
                           hspace=0.55, wspace=0.25)
    if results.experiment == "time":
        ticks, xlabel = [f"{v:g}" for v in results.grid], "motion time T (s)"
    else:
        ticks, xlabel = [f"{1e3 * v:.0f}" for v in results.grid], "plant mass m (g)"
    for method, ax in zip(results.methods, axes.flat):
        letter = _letter(method, results.methods)
        box = ax.boxplot(results.residuals(method).T, tick_labels=ticks, patch_artist=True,
                         widths=0.6, medianprops={"color": style.INK},
                         flierprops={"markeredgecolor": style.INK, "markersize": 3})
        for patch in box["boxes"]:
            patch.set(facecolor=style.color(method), alpha=0.7, edgecolor=style.INK)
        for part in ("whiskers", "caps"):
            for line in box[part]:
                line.set_color(style.INK)
        ax.set_title(f"({letter}) {style.label(method)}", fontsize=10)
        ax.set_xlabel(xlabel, fontsize=9)
        ax.tick_params(labelsize=8)
        if floor is not None:
            ax.axhline(floor, color=style.INK, lw=0.9, ls=":")
        if log:
            ax.set_yscale("log")
            ax.tick_params(labelleft=True)
        else:
            ax.set_ylim(bottom=0)
    if floor is not None:
        ax = axes.flat[n - 1]  # the last panel (solid in the paper's order) leaves room above it
        ax.text(0.02, floor, " noise floor", transform=ax.get_yaxis_transform(), ha="left",
                va="bottom", fontsize=8, color=style.INK)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    figure.supylabel("max residual acceleration after arrival (m/s²)"
                     + (", log scale" if log else ""), fontsize=9, color=style.INK)
    style.mark_simulated(figure, _simulated_note(results.ideal, results.runs))
    return figure


@style.styled
def figure_mass_sweep(masses, sweep: dict, marks=(), log: bool = False, law: str = "|1 - m_d / m|"):
    """Residual against plant mass (ideal plant, designs for 281 g), and each method's
    residual relative to solid against :func:`mismatch_factor`; ``marks`` (kg) drawn.

    ``log=True`` draws the residuals (top panel) on a logarithmic scale from
    0.01 m/s² up: there a mismatch law that multiplies solid's residual is a
    shift of solid's curve.  ``law`` labels the dotted law curve (mathtext allowed).
    """
    figure, (top, bottom) = style.new_figure(WIDTH, 5.6, layout=None, nrows=2, sharex=True)
    figure.subplots_adjust(left=0.15, right=0.97, top=0.95, bottom=0.12, hspace=0.25)
    grams = 1e3 * np.asarray(masses)
    for method, values in sweep.items():
        dashes = (4, 2) if method == "fbc" else ()
        top.plot(grams, values, color=style.color(method), lw=1.6, dashes=dashes,
                 label=style.label(method))
        if method != "solid":
            bottom.plot(grams, values / sweep["solid"], color=style.color(method), lw=1.6,
                        dashes=dashes, label=style.label(method))
    factor = [mismatch_factor(PAPER.load.with_mass(m)) for m in masses]
    bottom.plot(grams, factor, color=style.INK, lw=1, ls=":", label=law)
    bottom.axhline(1.0, color=style.INK, lw=0.8)
    for ax in (top, bottom):
        for mark in marks:
            ax.axvline(1e3 * mark, color=style.INK, lw=0.8, ls=":")
        ax.axvline(1e3 * PAPER.load.mass, color=style.INK, lw=0.8, ls="--")
        ax.legend(fontsize=8, ncols=2)
    top.text(1e3 * PAPER.load.mass, 0.97, " design mass", transform=top.get_xaxis_transform(),
             va="top", fontsize=8)
    if log:
        top.set_yscale("log")
        top.set_ylim(0.01, 2.0 * max(float(np.max(v)) for v in sweep.values()))
    else:
        top.set_ylim(0, None)
    top.set(ylabel="residual (m/s²)" + (", log" if log else ""),
            title="T = 0.4 s, every design made for 281 g")
    bottom.set(xlabel="plant mass m (g)", ylabel="residual / solid's", ylim=(0, 3))
    style.mark_simulated(figure, _simulated_note(True))
    return figure


