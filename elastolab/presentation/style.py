"""One figure style for the package: readable on light and dark pages and at phone width.

Figures sit on an opaque white face with text, axes and grid in a dark grey:
on light pages, on the light card the book's dark mode puts behind images, and
in a dark notebook theme alike, the ink keeps a contrast of at least 4.5:1.  Method
colours come from one fixed map so that a method looks the same in every chapter, in
the 2D figures and in the 3D scenes alike.  Figures are plain :class:`matplotlib.figure.Figure`
objects (no pyplot state), so building one never pops up or leaks a window.
"""

from __future__ import annotations

import functools
import io
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # matplotlib is imported where a figure is drawn (1 s): tables need no figure
    from matplotlib.figure import Figure

__all__ = ["METHOD_COLORS", "METHOD_LABELS", "COLOR_NAMES", "color", "color_int", "color_name", "label",
           "styled", "new_figure", "png_bytes", "mark_simulated"]

INK = "#616161"
"""Grey for text, spines and ticks (contrast 6:1 on the white face)."""

METHOD_COLORS = {
    "solid": "#9a9a9a",
    "fbc": "#e69f00",
    "fbc_damping": "#0072b2",
    "dqn": "#cc3399",
    "zv": "#00a5a5",
    "zv_equal_time": "#006666",
    "zvd": "#8c510a",
    "zvd_equal_time": "#c49a6c",
    "ei": "#b8a000",
    "ei_equal_time": "#7a6a00",
    "fbc_robust": "#332288",
    "dqn_markov": "#56b4e9",
    "linear_feedback": "#009e73",
}
"""Colour of each method: Okabe-Ito hues for the paper's four; each input shaper a hue of its
own, its equal-time variant a darker or lighter shade of it.  The 3D scenes
(:data:`elastolab.delta.METHOD_COLORS`) use the same colours for the shapers."""

COLOR_NAMES = {
    "solid": "grey",
    "fbc": "orange",
    "fbc_damping": "blue",
    "dqn": "purple",
    "zv": "teal",
    "zv_equal_time": "dark teal",
    "zvd": "brown",
    "zvd_equal_time": "tan",
    "ei": "gold",
    "ei_equal_time": "olive",
    "fbc_robust": "indigo",
    "dqn_markov": "sky blue",
    "linear_feedback": "green",
}
"""How each method's colour is named in captions (the 3D scenes say which robot is which)."""

METHOD_LABELS = {
    "solid": "solid",
    "fbc": "FBC",
    "fbc_damping": "FBC damping",
    "dqn": "Double DQN",
    "zv": "ZV",
    "zvd": "ZVD",
    "ei": "EI",
    "zv_equal_time": "ZV, ends at T",
    "zvd_equal_time": "ZVD, ends at T",
    "ei_equal_time": "EI, ends at T",
    "fbc_robust": "FBC robust",
    "dqn_markov": "Double DQN (Markov state)",
    "linear_feedback": "linear feedback",
}
"""The paper's names of the methods (section 4.2)."""

_RC = {
    "text.color": INK,
    "axes.labelcolor": INK,
    "axes.edgecolor": INK,
    "xtick.color": INK,
    "ytick.color": INK,
    "axes.facecolor": "white",
    "figure.facecolor": "white",
    "savefig.facecolor": "white",
    "grid.color": INK,
    "grid.alpha": 0.3,
    "legend.framealpha": 0.0,
    "font.size": 10.0,
}


def styled(draw):
    """Decorator: run a drawing function with the course style in effect.

    Matplotlib reads its style when an artist is created, so the whole
    drawing (not only the figure's creation) runs inside the style.
    """

    @functools.wraps(draw)
    def wrapper(*args, **kwargs):
        import matplotlib

        with matplotlib.rc_context(_RC):
            return draw(*args, **kwargs)

    return wrapper


def new_figure(width: float = 6.0, height: float = 4.0, layout="constrained", **subplots) -> tuple:
    """(figure, axes), by default with a constrained layout; call it inside a :func:`styled` function.

    ``layout=None`` leaves the margins to ``figure.subplots_adjust``: cheaper
    to draw, for figures whose layout is known in advance.
    """
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), layout=layout)
    axes = figure.subplots(**subplots)
    for ax in figure.axes:
        ax.grid(True)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
    return figure, axes


def color(method: str) -> str:
    """The method's colour (dark grey for methods not in :data:`METHOD_COLORS`)."""
    return METHOD_COLORS.get(method, "#333333")


def color_int(method: str) -> int:
    """The method's colour as 0xRRGGBB, as three.js (the meshcat scenes) takes it."""
    return int(color(method)[1:], 16)


def color_name(method: str) -> str:
    """The name of the method's colour, for captions."""
    return COLOR_NAMES.get(method, "dark grey")


def label(method: str) -> str:
    """The paper's name of ``method`` (its registry name if the paper has none)."""
    return METHOD_LABELS.get(method, method)


def mark_simulated(figure: Figure, text: str) -> None:
    """Write ``text`` (e.g. "simulated testbed") in the figure's bottom-right corner."""
    figure.text(0.995, 0.005, text, ha="right", va="bottom", fontsize=8, color=INK, style="italic")


def png_bytes(figure: Figure, dpi: int = 100) -> bytes:
    """The figure rendered as PNG on its white face."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, facecolor="white")
    return buffer.getvalue()
