"""Figures of chapter 3: learning curves, the agent's corrections, the replay-buffer ablation.

Each function returns a :class:`matplotlib.figure.Figure` in the course style
(see :mod:`elastolab._plotstyle`); a notebook shows it with
:func:`elastolab.experiments.as_image` and a captioned ``glue:figure``.
"""

from __future__ import annotations

import numpy as np

from . import style
from ..model.trajectory import Trajectory
from ..designs.dqn.ablation import last_third, last_third_median

__all__ = ["learning_curve", "corrections", "buffer_ablation"]


@style.styled
def learning_curve(log, x: str = "episode", best: bool = False, index: int = 0):
    """Smoothed reduction (%) of the greedy policy at every validation of a training log.

    ``log`` is :attr:`TrainingResult.log <elastolab.dqn.training.TrainingResult>` (per-seed
    lists; ``index`` picks the seed) or a shipped ``training_log.json`` (plain numbers);
    ``x`` is ``"episode"`` or ``"wall_time"`` (s); ``best`` adds the best so far.
    """
    def value(entry, key):
        v = entry[key]
        return v[index] if isinstance(v, list) else v

    figure, ax = style.new_figure(6.0, 3.0)
    xs = [entry[x] for entry in log]
    ax.plot(xs, [100 * value(e, "smoothed_reduction") for e in log], ".-",
            color=style.color("dqn"), label="greedy policy")
    if best:
        ax.plot(xs, [100 * value(e, "best_smoothed_reduction") for e in log],
                color=style.INK, label="best so far (delivered)")
        ax.legend(loc="lower right")
    ax.set_xlabel("episode" if x == "episode" else "training wall time (s)")
    ax.set_ylabel("smoothed reduction (%)")
    low = min(100 * value(e, "smoothed_reduction") for e in log)
    ax.set_ylim(max(low - 5, -100), 100)
    return figure


@style.styled
def corrections(reference: Trajectory, raw: Trajectory, smoothed: Trajectory,
                feedforward: Trajectory | None = None):
    """The raw step correction p - y_ref and its degree-19 smoothing, in mm, over the motion.

    ``feedforward``, e.g. the FBC design, adds its own correction u - y_ref (dashed).
    """
    figure, ax = style.new_figure(7.0, 3.2)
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

    ``ablation`` is :func:`~elastolab.dqn.ablation.load_buffer_ablation`'s result; the last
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
