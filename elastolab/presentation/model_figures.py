"""Figures of chapters 1 and 2: the model, its frequency response, moves and their residuals.

Each function returns a :class:`matplotlib.figure.Figure` in the course style
(see :mod:`elastolab._plotstyle`); a notebook shows it with
:func:`elastolab.experiments.as_image` and a captioned ``glue:figure``.
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import FancyArrowPatch, Rectangle

from . import style
from ..model.load import ElasticLoad
from ..model.simulator import simulate

__all__ = ["free_body_diagram", "frequency_response", "move", "residual_over_duration"]


def _spring(ax, x, y0, y1, turns=6, width=0.12):
    ys = np.linspace(y0, y1, 4 * turns + 1)
    xs = x + width * np.array([0, *np.tile([1, 0, -1, 0], turns)])[: ys.size]
    ax.plot(xs, ys, color=style.INK, lw=1.5)


@style.styled
def free_body_diagram():
    """Base-excited mass: TCP (u), spring c and damper d, object (y), and the forces on the object."""
    figure, ax = style.new_figure(4.6, 3.4)
    ax.grid(False)
    ax.set_axis_off()
    ax.set_xlim(-1.2, 2.6)
    ax.set_ylim(-0.2, 3.2)
    ax.add_patch(Rectangle((-0.7, 2.6), 1.4, 0.35, color=style.color("solid")))
    ax.text(0.0, 2.77, "TCP", ha="center", va="center", color="white", fontsize=10)
    _spring(ax, -0.35, 2.6, 1.2)
    ax.plot([0.35, 0.35], [2.6, 2.05], color=style.INK, lw=1.5)  # damper: rod, cup, piston
    ax.plot([0.2, 0.2, 0.5, 0.5], [2.15, 1.75, 1.75, 2.15], color=style.INK, lw=1.5)
    ax.plot([0.25, 0.45], [1.95, 1.95], color=style.INK, lw=2.5)
    ax.plot([0.35, 0.35], [1.75, 1.2], color=style.INK, lw=1.5)
    ax.text(-0.62, 1.9, "c", fontsize=12, style="italic")
    ax.text(0.58, 1.9, "d", fontsize=12, style="italic")
    ax.add_patch(Rectangle((-0.6, 0.5), 1.2, 0.7, color=style.color("fbc_damping")))
    ax.text(0.0, 0.85, "m", ha="center", va="center", color="white", fontsize=13, style="italic")
    for y, text in ((2.77, "u"), (0.85, "y")):
        ax.add_patch(FancyArrowPatch((-1.15, y), (-0.8, y), arrowstyle="-|>", mutation_scale=12, color=style.INK))
        ax.text(-1.15, y + 0.12, text, fontsize=12, style="italic")
    ax.add_patch(FancyArrowPatch((0.8, 0.95), (1.5, 0.95), arrowstyle="-|>", mutation_scale=12,
                                 color=style.color("fbc")))
    ax.text(0.8, 1.3, "c (u - y) + d (u' - y')", fontsize=9, color=style.INK)
    ax.text(0.8, 0.3, "m y'' = c (u - y) + d (u' - y')", fontsize=9, color=style.INK)
    ax.set_aspect("equal")
    return figure


@style.styled
def frequency_response(load: ElasticLoad, f_max: float = 30.0):
    """Magnitude and phase of Y/U = (d s + c)/(m s^2 + d s + c) over frequency in Hz."""
    import control

    f = np.linspace(0.05, f_max, 4000)
    response = control.frequency_response(load.transfer_function(), 2 * np.pi * f)
    figure, (top, bottom) = style.new_figure(6.0, 4.2, nrows=2, sharex=True)
    top.semilogy(f, np.abs(response.complex).ravel(), color=style.color("fbc_damping"))
    top.axvline(load.natural_frequency_hz, color=style.color("fbc"), ls="--", lw=1)
    top.set_ylabel("|Y/U|")
    bottom.plot(f, np.degrees(np.angle(response.complex).ravel()), color=style.color("fbc_damping"))
    bottom.axvline(load.natural_frequency_hz, color=style.color("fbc"), ls="--", lw=1)
    bottom.set_ylabel("phase (deg)")
    bottom.set_xlabel("frequency (Hz)")
    return figure


@style.styled
def move(designs: dict, plant: ElasticLoad, after: float = 1.0):
    """TCP and object position, deflection y - u and sensor II acceleration of each design.

    ``designs`` maps a method name to its TCP Trajectory; area I (the
    motion) and area II (after arrival) are shaded.
    """
    figure, axes = style.new_figure(6.4, 6.0, nrows=3, sharex=True)
    arrival = max(u.duration for u in designs.values())
    for method, u in designs.items():
        t = u.sample_times(after=after, step=5e-4)
        r = simulate(u, plant, t)
        c = style.color(method)
        axes[0].plot(t, r.tcp_position, color=c, ls="--", lw=1)
        axes[0].plot(t, r.position, color=c, label=style.label(method))
        axes[1].plot(t, 1e3 * r.deflection, color=c)
        axes[2].plot(t, r.acceleration, color=c)
    for ax in axes:
        ax.axvspan(0.0, arrival, color=style.INK, alpha=0.12, lw=0)
        ax.axvspan(arrival, arrival + after, color=style.INK, alpha=0.04, lw=0)
    axes[0].text(0.5 * arrival, 0.02, "I", ha="center")
    axes[0].text(arrival + 0.5 * after, 0.02, "II", ha="center")
    axes[0].set_ylabel("position (m)")
    axes[0].legend(loc="lower right", fontsize=8)
    axes[1].set_ylabel("y - u (mm)")
    axes[2].set_ylabel("y'' (m/s²)")
    axes[2].set_xlabel("time (s)")
    return figure


@style.styled
def residual_over_duration(durations, residuals: dict, undamped=None):
    """Residual acceleration (log scale) over motion time for each method.

    ``undamped`` (optional): the d = 0 spectrum formula's values, drawn dotted.
    """
    figure, ax = style.new_figure(6.0, 3.4)
    for method, values in residuals.items():
        ax.semilogy(durations, values, color=style.color(method), label=style.label(method))
    if undamped is not None:
        ax.semilogy(durations, undamped, color=style.INK, ls=":", lw=1,
                    label="solid, d = 0: ω |F{u''}(ω)|")
    ax.set_xlabel("motion time T (s)")
    ax.set_ylabel("max |y''| after arrival (m/s²)")
    ax.legend(fontsize=8)
    return figure
