"""Figures of chapter 3: learning curves, corrections, the buffer ablation, generalisation.

Each function returns a :class:`matplotlib.figure.Figure` in the course style
(see :mod:`elastolab.presentation.style`); a notebook shows it with
:func:`elastolab.evaluation.experiments.as_image` and a captioned ``glue:figure``.
"""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from . import style as style
from ..model.trajectory import Trajectory
from ..designs.dqn.ablation import last_third, last_third_median
from ..designs.dqn.validation import NOISE_FLOOR

__all__ = ["mdp_loop", "learning_curve", "training_log", "corrections", "buffer_ablation", "generalisation",
           "table1", "law_map"]


@style.styled
def mdp_loop():
    """The agent-environment loop of chapter 3: what the agent sees, does and is paid, every 10 ms.

    Four boxes in a cycle: the agent's network picks a correction a_k; the TCP follows
    p = y_ref + a_k for one control step; the elastic load (eq. 7) moves; the tracking error
    (e, e') and the reward r go back to the agent, which sees nothing else (not the time,
    not the reference's acceleration).
    """
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    figure, ax = style.new_figure(5.0, 3.6, layout=None)
    figure.subplots_adjust(0.01, 0.01, 0.99, 0.99)
    ax.set_axis_off()
    ax.grid(False)
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 7.2)
    boxes = {  # centre, text
        "agent": ((2.5, 5.6), "agent\n$Q(s, \\cdot\\,;\\theta)$, 2-48-101"),
        "tcp": ((7.5, 5.6), "TCP holds\n$p = y_\\mathrm{ref} + a_k$\nfor 10 ms"),
        "load": ((7.5, 1.6), "elastic load\n$m\\ddot y + d\\dot y + c y$\n$= d\\dot p + c p$"),
        "error": ((2.5, 1.6), "tracking error\n$e = y_\\mathrm{ref} - y$\nreward $r_{k+1}$"),
    }
    for key, ((x, y), text) in boxes.items():
        colour = style.color("dqn") if key == "agent" else style.INK
        ax.add_patch(FancyBboxPatch((x - 2.0, y - 1.0), 4.0, 2.0, boxstyle="round,pad=0.05",
                                    fc="white", ec=colour, lw=1.5))
        ax.text(x, y, text, ha="center", va="center", fontsize=10, color="#222222")

    def arrow(start, end, text, offset):
        ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=14, lw=1.3,
                                     color=style.INK))
        ax.text((start[0] + end[0]) / 2 + offset[0], (start[1] + end[1]) / 2 + offset[1], text,
                ha="center", va="center", fontsize=9.5, color=style.INK)

    arrow((4.6, 5.6), (5.4, 5.6), "$a_k$", (0.0, 0.35))
    arrow((7.5, 4.5), (7.5, 2.7), "$p(t)$", (0.45, 0.0))
    arrow((5.4, 1.6), (4.6, 1.6), "$y$", (0.0, 0.35))
    arrow((2.5, 2.7), (2.5, 4.5), "$s_{k+1} = (e, \\dot e)$,\n$r_{k+1}$", (-1.25, 0.0))
    return figure


@style.styled
def learning_curve(log, x: str = "episode", best: bool = False, index: int = 0):
    """Training-case reduction (%) of the greedy policy at every validation of a training log.

    ``log`` is :attr:`TrainingResult.log <elastolab.designs.dqn.training.TrainingResult>` (per-seed
    lists; ``index`` picks the seed) or a shipped ``training_log.json`` (plain numbers);
    ``x`` is ``"episode"`` or ``"wall_time"`` (s); ``best`` marks the delivered network, the
    one with the best score on the held-out validation cases (not on this curve).
    """
    def value(entry, key):
        v = entry[key]
        return v[index] if isinstance(v, list) else v

    figure, ax = style.new_figure(6.0, 3.0)
    xs = [entry[x] for entry in log]
    ys = [100 * value(e, "training_case_reduction") for e in log]
    ax.plot(xs, ys, ".-", color=style.color("dqn"), label="greedy policy at T = 0.4 s, 281 g")
    if best:
        i = int(np.argmin([value(e, "validation_score") for e in log]))
        ax.plot([xs[i]], [ys[i]], "o", mfc="none", ms=10, color=style.INK,
                label="delivered (best on held-out cases)")
    ax.legend(loc="lower right")
    ax.set_xlabel("episode" if x == "episode" else "training wall time (s)")
    ax.set_ylabel("smoothed reduction (%)")
    ax.set_ylim(max(min(ys) - 5, -100), 100)
    return figure


@style.styled
def training_log(log, index: int = 0):
    """What a training run learns, on log scales: the episode cost (top) and the residuals (bottom).

    ``log`` is a shipped ``training_log.json`` (plain numbers) or
    :attr:`TrainingResult.log <elastolab.designs.dqn.training.TrainingResult>` (per-seed lists;
    ``index`` picks the seed).  Top: minus the return of the exploring training episodes
    (mean over the environment copies).  Bottom: the greedy policy's residual at the training
    case as a fraction of solid's (1 - reduction), and the validation score (worst held-out
    residual over its allowance: below the dashed line 1 every held-out case meets its target);
    the ring marks the delivered network, the best validation score.
    """
    def values(key):
        return np.array([e[key][index] if isinstance(e[key], list) else e[key] for e in log],
                        dtype=float)

    figure, (top, bottom) = style.new_figure(5.0, 4.6, nrows=2, sharex=True)
    episodes = np.array([e["episode"] for e in log])
    top.semilogy(episodes, -values("return"), color=style.INK, lw=1)
    top.set_ylabel("episode cost $-G$")
    training = 1.0 - values("training_case_reduction")
    score = values("validation_score")
    bottom.semilogy(episodes, training, color=style.color("dqn"), lw=1,
                    label="residual / solid's at 0.4 s, 281 g")
    bottom.semilogy(episodes, score, color=style.INK, lw=1, ls=":",
                    label="validation score (held-out cases)")
    i = int(np.argmin(score))
    bottom.plot([episodes[i]], [score[i]], "o", mfc="none", ms=9, color=style.INK,
                label="delivered network")
    bottom.axhline(1.0, color=style.INK, lw=0.8, ls="--")
    bottom.set_xlabel("training episode")
    bottom.set_ylabel("ratio")
    low, high = bottom.get_ylim()
    bottom.set_ylim(low, high * 30)  # a decade and a half of headroom: the legend above the curves
    bottom.legend(loc="upper right", fontsize=8)
    top.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))  # 2, 5, 10, 20, 50: a decade or two
    top.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    for ax in (top, bottom):
        ax.yaxis.set_minor_formatter(NullFormatter())
    return figure


@style.styled
def corrections(reference: Trajectory, raw: Trajectory, smoothed: Trajectory,
                feedforward: Trajectory | None = None, width: float = 7.0, height: float = 3.2):
    """The raw step correction p - y_ref and its degree-19 smoothing, in mm, over the motion.

    ``feedforward``, e.g. the FBC design, adds its own correction u - y_ref (dashed).
    ``width`` and ``height`` in inches (narrower figures keep their text legible on phones).
    """
    figure, ax = style.new_figure(width, height)
    t = np.linspace(0.0, reference.duration, 801)
    ax.plot(t, 1e3 * (raw(t) - reference(t)), drawstyle="steps-post", color=style.color("dqn"),
            lw=1, label="raw correction p - y_ref")
    ax.plot(t, 1e3 * (smoothed(t) - reference(t)), color=style.INK,
            label="smoothed (degree 19) - y_ref")
    if feedforward is not None:
        ax.plot(t, 1e3 * (feedforward(t) - reference(t)), color=style.color("fbc"), ls="--",
                label=f"{style.label(feedforward.name)}: u - y_ref")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("correction (mm)")
    ax.legend(loc="lower left")
    return figure


@style.styled
def buffer_ablation(ablation: dict, threshold: float = 0.8):
    """One panel per buffer size: every seed's smoothed reduction during training.

    ``ablation`` is :func:`~elastolab.designs.dqn.ablation.load_buffer_ablation`'s result; the last
    third of training is shaded and each seed's median there is drawn as a short line.
    """
    curves = ablation["curves"]
    figure, axes = style.new_figure(8.0, 3.2, ncols=len(curves), sharey=True)
    for ax, (size, curve) in zip(np.atleast_1d(axes), curves.items()):
        episodes, values = curve["episode"], 100 * np.asarray(curve["smoothed_reduction"])
        first = last_third(episodes)[0]
        ax.axvspan(first, episodes[-1], color=style.INK, alpha=0.08, lw=0)
        ax.plot(episodes, values, lw=0.8)
        for median in last_third_median(curve["smoothed_reduction"]):
            ax.plot([first, episodes[-1]], [100 * median] * 2, color=style.INK, lw=1.5)
        ax.axhline(100 * threshold, color=style.INK, lw=0.6, ls="--")
        ax.set_title(f"buffer of {int(size):,} transitions")
        ax.set_xlabel("episode")
        ax.set_ylim(-100, 100)
    np.atleast_1d(axes)[0].set_ylabel("smoothed reduction (%)")
    return figure


@style.styled
def generalisation(sweep, floor: float = NOISE_FLOOR, stacked: bool = False):
    """Reduction (%) against motion time (281 g) and against plant mass (0.4 s), every method.

    ``sweep`` is a :class:`~elastolab.evaluation.generalisation.Sweep`.  Hollow markers: the residual is below
    ``floor`` (m/s^2, the testbed's noise floor), where methods cannot be told apart.
    Reductions below -100 % are drawn at -100 %.  ``stacked``: the two panels one above
    the other (legible on a phone) instead of side by side.
    """
    if stacked:
        figure, axes = style.new_figure(5.0, 6.4, nrows=2, sharey=True)
    else:
        figure, axes = style.new_figure(9.0, 3.6, ncols=2, sharey=True)
    panels = ((axes[0], "time", np.asarray(sweep.times), sweep.time_residual, "motion time T (s)"),
              (axes[1], "mass", 1e3 * np.asarray(sweep.masses), sweep.mass_residual,
               "plant mass (g), designed for 281 g"))
    for ax, over, x, residuals, xlabel in panels:
        for method in sweep.methods:
            if method == "solid":
                continue
            y = np.maximum(100 * sweep.reduction(method, over), -100.0)
            below = np.asarray(residuals[method]) < floor
            colour = style.color(method)
            ax.plot(x, y, "-", color=colour, lw=1, label=style.label(method))
            ax.plot(x[~below], y[~below], "o", ms=3.5, color=colour)
            ax.plot(x[below], y[below], "o", ms=3.5, mfc="white", color=colour)
        ax.axhline(0.0, color=style.color("solid"), lw=1.2)
        ax.set_xlabel(xlabel)
        ax.set_ylim(-105, 105)
    for ax in axes[:2 if stacked else 1]:
        ax.set_ylabel("reduction vs solid (%)")
    axes[1].legend(loc="lower right", fontsize=8)
    style.mark_simulated(figure, "ideal plant" if sweep.plant == "ideal" else
                         f"virtual testbed, median of {sweep.runs} runs")
    return figure


@style.styled
def table1(log: dict):
    """Table 1's settings: every seed's learning curve (left) and final greedy corrections (right).

    ``log`` is :func:`~elastolab.designs.dqn.table1.load_table1_log`'s result.
    """
    figure, (curves, steps) = style.new_figure(9.0, 3.2, ncols=2)
    step = log["config"]["control_step"]
    for seed in log["seeds"]:
        curves.plot(seed["episode"], np.maximum(100 * seed["training_case_reduction"], -100),
                    lw=0.8, label=f"seed {seed['seed']}")
        a = 1e3 * seed["corrections"]
        steps.step(step * np.arange(a.size), a, where="post", lw=0.8)
    curves.set_xlabel("episode")
    curves.set_ylabel("smoothed reduction (%)")
    curves.set_ylim(-105, 100)
    curves.legend(loc="lower right", fontsize=8)
    steps.set_xlabel("t (s)")
    steps.set_ylabel("final correction (mm)")
    steps.set_ylim(-32, 32)
    return figure


@style.styled
def law_map(panels: dict, clip: float = 50.0):
    """What a training objective prefers against what a target accepts, over a grid of linear laws.

    ``panels`` maps a title to a dict with ``pairs`` (n, 2) of (k_e, k_rate) on a full grid,
    ``objective`` (n,) (higher is better), ``meets`` (n,) bool (the law meets the target) and
    ``marks``, a list of ((k_e, k_rate), label) to draw.  The shading is each law's cost above the
    best law of its panel in % of the best's (the objective is a negative return), clipped at
    ``clip``; dots mark the laws that meet.  One panel above the other (legible on a phone).
    """
    figure, axes = style.new_figure(5.0, 3.0 * len(panels), nrows=len(panels), sharex=True)
    axes = np.atleast_1d(axes)
    markers = ("*", "D", "^", "s")
    for ax, (title, panel) in zip(axes, panels.items()):
        pairs = np.asarray(panel["pairs"], dtype=float)
        gains, rates = np.unique(pairs[:, 0]), np.unique(pairs[:, 1])
        objective = np.asarray(panel["objective"], dtype=float)
        if len(gains) * len(rates) != len(pairs):
            raise ValueError("pairs must cover a full grid of k_e and k_rate")
        best = objective.max()
        extra = np.clip(100.0 * (best - objective) / abs(best), 0.0, clip)
        field = np.full((len(rates), len(gains)), np.nan)
        field[np.searchsorted(rates, pairs[:, 1]), np.searchsorted(gains, pairs[:, 0])] = extra
        mesh = ax.pcolormesh(gains, 1e3 * rates, field, shading="nearest", cmap="Greys_r", vmin=0.0, vmax=clip)
        meets = np.asarray(panel["meets"], dtype=bool)
        ax.plot(pairs[meets, 0], 1e3 * pairs[meets, 1], "o", ms=2.5, color=style.color("fbc"),
                label="meets the target")
        for ((k_e, k_rate), text), marker in zip(panel["marks"], markers):
            ax.plot([k_e], [1e3 * k_rate], marker, ms=13 if marker == "*" else 10, mfc="white", mec="black",
                    mew=1.3, ls="none", label=text)
        ax.set_title(title)
        ax.set_ylabel("$k_{\\dot e}$ (ms)")
        ax.grid(False)
        ax.legend(loc="lower right", fontsize=7, framealpha=0.9)
    axes[-1].set_xlabel("$k_e$")
    figure.colorbar(mesh, ax=list(axes), label=f"cost above the best law (%, clipped at {clip:g})", shrink=0.8)
    return figure
