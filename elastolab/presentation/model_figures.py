"""Figures of chapters 1 and 2: the model, its frequency response, moves and their residuals.

Each function returns a :class:`matplotlib.figure.Figure` in the course style
(see :mod:`elastolab.presentation.style`); a notebook shows it with
:func:`elastolab.presentation.display.as_image` and a captioned ``glue:figure``,
whose ``:alt:`` text can start from the function's :data:`ALT_TEXT` entry.
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import FancyArrowPatch, Rectangle

from . import style
from ..model.load import ElasticLoad
from ..model.simulator import simulate

__all__ = ["ALT_TEXT", "free_body_diagram", "frequency_response", "sensor_signals", "move",
           "residual_over_duration"]

ALT_TEXT = {
    "free_body_diagram": (
        "Two sketches along a horizontal motion axis. Top: the TCP block on the left, moved by u(t), "
        "joined by a spring c and a damper d to the object of mass m on the right at position y(t). "
        "Bottom: the object cut free, with two force arrows pointing back towards the TCP, labelled "
        "c (y minus u) and d (y dot minus u dot), and Newton's law m y double dot equals minus their sum."),
    "frequency_response": (
        "Bode plot of the load from TCP to object over frequency on a logarithmic axis: the gain is 0 dB "
        "at low frequency, rises to a sharp peak of about 40 dB at the natural frequency (dashed line) "
        "and falls by 40 dB per decade above it; the phase drops from 0 to minus 180 degrees at resonance."),
    "sensor_signals": (
        "Two stacked plots over time of one move: the spring deflection y minus u in millimetres, and the "
        "accelerations of the TCP (sensor I, dashed) and of the object (sensor II, solid). During the move "
        "(area I) the TCP acceleration peaks; after arrival (area II) the TCP is still and the object keeps "
        "swinging between the two marked bounds."),
    "residual_over_duration": (
        "Residual acceleration after arrival against the motion time on a logarithmic scale: it falls as "
        "the move gets slower, with sharp dips; markers label the paper's motion time and the dips; the "
        "dotted undamped spectrum formula follows the solid line."),
}
"""A starting point for each figure's ``:alt:`` text (the chapter adds the numbers it states)."""

_FBD_FONT = 14.0


def _spring(ax, x0, x1, y, turns=6, height=0.16, lead=0.2):
    """Zig-zag spring from x0 to x1 at height y, along the x axis."""
    xs = np.linspace(x0 + lead, x1 - lead, 4 * turns + 1)
    ys = y + height * np.array([0, *np.tile([1, 0, -1, 0], turns)])[: xs.size]
    ax.plot([x0, *xs, x1], [y, *ys, y], color=style.INK, lw=1.6, solid_joinstyle="miter")


def _damper(ax, x0, x1, y, half=0.17):
    """Dashpot from x0 to x1 at height y: a rod to the piston, a cylinder open towards x0, a rod to x1."""
    a, b, piston = (x0 + k * (x1 - x0) for k in (0.35, 0.75, 0.58))
    ax.plot([x0, piston], [y, y], color=style.INK, lw=1.6)
    ax.plot([a, b, b, a], [y + half, y + half, y - half, y - half], color=style.INK, lw=1.6)
    ax.plot([piston, piston], [y - 0.8 * half, y + 0.8 * half], color=style.INK, lw=2.8)
    ax.plot([b, x1], [y, y], color=style.INK, lw=1.6)


def _arrow(ax, start, end, color, lw=1.6, scale=14):
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=scale, color=color, lw=lw,
                                 shrinkA=0, shrinkB=0))


@style.styled
def free_body_diagram():
    """The base-excited mass (a) and the object cut free with the forces on it (b).

    Along one motion axis: the TCP at position u, spring c and damper d,
    the object of mass m at position y.  The cut-free object carries the
    spring force c (y - u) and the damper force d (y' - u') as arrows towards
    the TCP (drawn for a stretched spring, y - u > 0), with Newton's law
    m y'' = -c (y - u) - d (y' - u') beneath.  Labels are typeset (mathtext).
    """
    figure, ax = style.new_figure(4.0, 4.0, layout=None)
    figure.subplots_adjust(0.0, 0.0, 1.0, 1.0)
    ax.grid(False)
    ax.set_axis_off()
    ink, tcp_color, mass_color = style.INK, style.color("solid"), style.color("fbc_damping")
    force_color = "#b35900"  # a darker orange (FBC's hue) for contrast on white
    font = {"fontsize": _FBD_FONT}

    # (a) The system along the motion axis.
    top = 3.3
    ax.text(-0.55, 4.75, "(a)", **font, color=ink)
    ax.add_patch(Rectangle((0.0, top - 0.55), 0.9, 1.1, color=tcp_color))
    ax.text(0.45, top, "TCP", ha="center", va="center", color="white", fontsize=11, weight="bold")
    _spring(ax, 0.9, 3.0, top + 0.28)
    _damper(ax, 0.9, 3.0, top - 0.28)
    ax.text(1.95, top + 0.55, "$c$", ha="center", va="bottom", **font, color=ink)
    ax.text(1.95, top - 0.55, "$d$", ha="center", va="top", **font, color=ink)
    ax.add_patch(Rectangle((3.0, top - 0.55), 1.1, 1.1, color=mass_color))
    ax.text(3.55, top, "$m$", ha="center", va="center", color="white", fontsize=15)
    for x, name in ((0.0, "$u(t)$"), (3.0, "$y(t)$")):
        ax.plot([x, x], [top + 0.6, top + 1.05], color=ink, lw=1.0)
        _arrow(ax, (x, top + 0.85), (x + 0.7, top + 0.85), ink)
        ax.text(x + 0.78, top + 0.85, name, va="center", **font, color=ink)
    _arrow(ax, (-0.5, 2.25), (4.6, 2.25), ink, lw=1.0, scale=10)
    ax.text(4.6, 2.12, "motion axis", ha="right", va="top", fontsize=12, color=ink)

    # (b) The object cut free: the forces of the spring and the damper on it.
    low = 0.95
    ax.text(-0.55, 1.72, "(b)", **font, color=ink)
    ax.add_patch(Rectangle((3.0, low - 0.55), 1.1, 1.1, color=mass_color))
    ax.text(3.55, low, "$m$", ha="center", va="center", color="white", fontsize=15)
    ax.plot([3.0, 3.0], [low + 0.6, low + 1.0], color=ink, lw=1.0)
    _arrow(ax, (3.0, low + 0.8), (3.7, low + 0.8), ink)
    ax.text(3.78, low + 0.8, "$y,\\ \\ddot y$", va="center", **font, color=ink)
    for dy, name in ((0.28, "$c\\,(y-u)$"), (-0.28, "$d\\,(\\dot y-\\dot u)$")):
        _arrow(ax, (3.0, low + dy), (1.9, low + dy), force_color, lw=2.2, scale=16)
        ax.text(1.8, low + dy, name, ha="right", va="center", **font, color=force_color)
    ax.text(2.05, -0.05, "$m\\,\\ddot y = -c\\,(y-u) - d\\,(\\dot y-\\dot u)$", ha="center", va="center",
            **font, color=ink)
    ax.set_xlim(-0.6, 4.7)
    ax.set_ylim(-0.35, 4.95)
    ax.set_aspect("equal")
    return figure


def gain_and_phase(load: ElasticLoad, f):
    """G(j 2 pi f) = (d s + c)/(m s^2 + d s + c) at the frequencies ``f`` (Hz): gain in dB, phase in degrees."""
    s = 2j * np.pi * np.asarray(f, dtype=float)
    G = (load.damping * s + load.stiffness) / (load.mass * s**2 + load.damping * s + load.stiffness)
    return 20.0 * np.log10(np.abs(G)), np.degrees(np.unwrap(np.angle(G)))


@style.styled
def frequency_response(load: ElasticLoad, f_max: float = 100.0, f_min: float = 0.1):
    """Bode plot of Y/U = (d s + c)/(m s^2 + d s + c): gain in dB and phase over a log frequency axis in Hz.

    The natural frequency f_n = sqrt(c/m)/(2 pi) is marked (dashed) and named.
    """
    f_n = load.natural_frequency_hz
    near = f_n * (1.0 + np.linspace(-0.05, 0.05, 801))  # the resonance is narrow: sample it densely
    f = np.unique(np.concatenate([np.logspace(np.log10(f_min), np.log10(f_max), 1200), near]))
    f = f[(f >= f_min) & (f <= f_max)]
    gain, phase = gain_and_phase(load, f)
    figure, (top, bottom) = style.new_figure(4.2, 3.9, nrows=2, sharex=True)
    line = style.color("fbc_damping")
    top.semilogx(f, gain, color=line)
    bottom.semilogx(f, phase, color=line)
    for ax in (top, bottom):
        ax.axvline(f_n, color=style.color("fbc"), ls="--", lw=1.2)
        ax.grid(True, which="both", alpha=0.2)
    top.text(f_n / 1.2, gain.max(), f"$f_n$ = {f_n:.2f} Hz\npeak {gain.max():.0f} dB", ha="right", va="top",
             fontsize=10.5)
    top.set_ylabel("gain $|G|$ (dB)")
    top.set_yticks(np.arange(-80, 81, 20))
    top.set_ylim(gain.min() - 5, gain.max() + 6)
    bottom.set_ylabel("phase (deg)")
    bottom.set_yticks([0, -90, -180])
    bottom.set_xlabel("frequency (Hz)")
    return figure


@style.styled
def sensor_signals(u, plant: ElasticLoad, after: float = 1.0, step: float = 2e-4):
    """One move as the two sensors see it: deflection y - u, and u'' (sensor I) with y'' (sensor II).

    Area I (the motion) and area II (``after`` s after arrival) are shaded;
    the largest |u''| and the residual max |y''| after arrival are marked.
    """
    t = u.sample_times(after=after, step=step)
    r = simulate(u, plant, t)
    arrival = u.duration
    figure, (top, bottom) = style.new_figure(4.4, 4.4, nrows=2, sharex=True)
    for ax in (top, bottom):
        ax.axvspan(t[0], arrival, color=style.INK, alpha=0.12, lw=0)
        ax.axvspan(arrival, t[-1], color=style.INK, alpha=0.04, lw=0)
    top.plot(t, 1e3 * r.deflection, color=style.color("fbc_damping"))
    top.set_ylabel("$w = y-u$ (mm)")
    top.set_ylim(top.get_ylim()[0], 1.35 * top.get_ylim()[1])
    for x, text in ((0.5 * (t[0] + arrival), "I"), (arrival + 0.5 * after, "II")):
        top.text(x, 0.96, text, ha="center", va="top", transform=top.get_xaxis_transform())
    bottom.plot(t, r.tcp_acceleration, color=style.INK, ls="--", lw=1.2, label="TCP $\\ddot u$ (sensor I)")
    bottom.plot(t, r.acceleration, color=style.color("fbc_damping"), lw=1.0, label="object $\\ddot y$ (sensor II)")
    residual = np.abs(r.acceleration[t >= arrival]).max()
    for sign in (1, -1):
        bottom.plot([arrival, t[-1]], [sign * residual] * 2, color=style.color("fbc"), lw=1.4, ls=":")
    bottom.text(t[-1], residual * 1.1, f"after arrival: {residual:.1f} m/s²", ha="right",
                va="bottom", fontsize=10)
    peak = max(np.abs(r.tcp_acceleration).max(), np.abs(r.acceleration).max())
    bottom.set_ylim(-1.9 * peak, 1.35 * peak)
    bottom.set_ylabel("acceleration (m/s²)")
    bottom.set_xlabel("time (s)")
    bottom.legend(loc="lower right", fontsize=9.5, ncols=1, handlelength=1.6)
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
def residual_over_duration(durations, residuals: dict, undamped=None, marks=()):
    """Residual acceleration (log scale) over motion time for each method.

    ``undamped`` (optional): the d = 0 spectrum formula's values, drawn dotted.
    ``marks`` (optional): (T, residual, text) points to mark and label, e.g. the dips.
    """
    figure, ax = style.new_figure(4.4, 3.4)
    lowest = np.inf
    for method, values in residuals.items():
        ax.semilogy(durations, values, color=style.color(method), label=style.label(method))
        lowest = min(lowest, float(np.min(values)))
    if undamped is not None:
        ax.semilogy(durations, undamped, color=style.INK, ls=":", lw=1.2,
                    label="solid, $d = 0$: $\\omega_n\\,|\\mathcal{F}\\{\\ddot u\\}(\\omega_n)|$")
    for T, value, text in marks:
        ax.plot([T], [value], "o", ms=5, color=style.color("fbc"), zorder=3)
        ax.annotate(text, (T, value), xytext=(5, -2), textcoords="offset points", ha="left", va="top",
                    fontsize=10, color=style.INK)
    ax.set_ylim(bottom=0.25 * lowest)
    ax.set_xlabel("motion time $T$ (s)")
    ax.set_ylabel("residual $\\max|\\ddot y|$ (m/s²)")
    ax.legend(fontsize=9.5, loc="upper right")
    return figure
