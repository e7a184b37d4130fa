"""The robustness figure: residual against the error in the load's natural frequency."""

from __future__ import annotations

import numpy as np

from ..evaluation.robustness import Sensitivity
from . import style

__all__ = ["figure_sensitivity"]


@style.styled
def figure_sensitivity(curves: Sensitivity):
    """Residual against frequency error (log scale; values at the round-off floor left out and
    named), and relative to
    solid with the closed forms dotted: |1 - (1 + e)^2| for FBC, V(w_p) for the shapers."""
    figure, (top, bottom) = style.new_figure(6.0, 6.4, layout=None, nrows=2, sharex=True)
    figure.subplots_adjust(left=0.13, right=0.97, top=0.94, bottom=0.1, hspace=0.12)
    percent = 100.0 * curves.errors
    for method in curves.methods:
        values = np.where(curves.at_floor[method], np.nan, curves.residual[method])
        dashes = (4, 2) if method.endswith("_equal_time") else ()
        top.plot(percent, values, color=style.color(method), lw=1.5, dashes=dashes, label=style.label(method))
        if method != "solid" and "solid" in curves.residual:
            bottom.plot(percent, np.maximum(curves.relative(method), 1e-12), color=style.color(method),
                        lw=1.5, dashes=dashes)
            theory = curves.theory(method)
            if theory is not None:
                bottom.plot(percent, np.maximum(theory, 1e-12), color=style.color(method), lw=1.0, ls=":")
    exact = [style.label(m) for m in curves.methods if curves.at_floor[m].any()]
    if exact:
        top.text(0.5, 0.02, "at the round-off floor (not drawn): " + ", ".join(exact), fontsize=7,
                 transform=top.transAxes, ha="center", va="bottom")
    top.set(yscale="log", ylim=(1e-3, 2e2), ylabel="residual (m/s²)",
            title=f"designs for {1e3 * curves.design_load.mass:.0f} g, "
                  f"T = {curves.reference.duration:g} s; plant stiffness (1 + e)² c")
    top.legend(fontsize=7, ncols=4, loc="upper center")
    bottom.axhline(1.0, color=style.INK, lw=0.8)
    bottom.set(yscale="log", ylim=(1e-4, 3), xlabel="frequency error e = ω_p / ω_d − 1 (%)",
               ylabel="residual / solid's  (dotted: theory)")
    if curves.unavailable:
        top.text(0.01, 0.02, "left out: " + ", ".join(curves.unavailable), transform=top.transAxes,
                 fontsize=7, va="bottom")
    style.mark_simulated(figure, "simulated: ideal model, eq. (7)")
    return figure
