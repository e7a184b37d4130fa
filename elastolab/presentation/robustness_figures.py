"""The toolbox figures: identification from a free oscillation, and the residual against the error
in the load's natural frequency."""

from __future__ import annotations

import numpy as np

from ..evaluation.identification import Identification
from ..evaluation.robustness import Sensitivity
from ..evaluation.testbed import FreeOscillation
from . import style

__all__ = ["figure_sensitivity", "figure_free_oscillation"]


@style.styled
def figure_sensitivity(curves: Sensitivity, tolerance: float | None = None):
    """Residual against frequency error (log scale; values at the round-off floor left out and
    named), and relative to
    solid with the closed forms dotted: |1 - (1 + e)^2| for FBC, V(w_p) for the shapers.

    ``tolerance`` (m/s^2), if given, is drawn as a dashed line across the top panel."""
    figure, (top, bottom) = style.new_figure(6.0, 7.0, layout=None, nrows=2, sharex=True)
    figure.subplots_adjust(left=0.13, right=0.97, top=0.85, bottom=0.09, hspace=0.12)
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
    if tolerance is not None:
        top.axhline(tolerance, color=style.INK, lw=0.8, ls="--")
        top.text(percent[0], tolerance * 1.15, f"tolerance {tolerance:g} m/s²", fontsize=7, va="bottom")
    top.set(yscale="log", ylim=(1e-3, 2e2), ylabel="residual (m/s²)")
    figure.suptitle(f"designs for {1e3 * curves.design_load.mass:.0f} g, "
                    f"T = {curves.reference.duration:g} s; plant stiffness (1 + e)² c", y=0.985, fontsize=10)
    top.legend(fontsize=8, ncols=4, loc="lower center", bbox_to_anchor=(0.5, 1.01))  # above the data
    bottom.axhline(1.0, color=style.INK, lw=0.8)
    bottom.set(yscale="log", ylim=(1e-4, 3), xlabel="frequency error e = ω_p / ω_d − 1 (%)",
               ylabel="residual / solid's  (dotted: theory)")
    if curves.unavailable:
        top.text(0.01, 0.02, "left out: " + ", ".join(curves.unavailable), transform=top.transAxes,
                 fontsize=7, va="bottom")
    style.mark_simulated(figure, "simulated: ideal model, eq. (7)")
    return figure


@style.styled
def figure_free_oscillation(record: FreeOscillation, fit: Identification, peaks):
    """A free-oscillation record with its least-squares fit, and the logarithmic decrement.

    Top: sensor II (noisy samples) over the record, the fitted damped sinusoid's
    envelope and the peaks ``peaks`` (indices into the record) the hand method
    uses.  Bottom: ln(peak height) against the peak number with its
    least-squares line, whose slope is minus the logarithmic decrement.
    """
    peaks = np.asarray(peaks, dtype=int)
    if peaks.ndim != 1 or peaks.size < 2:
        raise ValueError(f"peaks must be at least 2 indices into the record; got {peaks.tolist()}")
    if not isinstance(record, FreeOscillation) or not isinstance(fit, Identification):
        raise ValueError("record must be a FreeOscillation and fit an Identification")
    figure, (top, bottom) = style.new_figure(6.0, 5.2, layout=None, nrows=2)
    figure.subplots_adjust(left=0.13, right=0.97, top=0.95, bottom=0.1, hspace=0.45)
    t, a = record.t, record.acceleration
    top.plot(t, a, color=style.color("solid"), lw=0.5, label="sensor II (noisy)")
    envelope = np.hypot(*fit.amplitudes) * np.exp(-fit.decay_rate * (t - fit.t0))
    top.plot(t, envelope, color=style.color("fbc_damping"), lw=1.2, ls="--", label="fitted envelope")
    top.plot(t, -envelope, color=style.color("fbc_damping"), lw=1.2, ls="--")
    top.plot(t[peaks], a[peaks], "o", ms=3, color=style.color("fbc"), label="peaks")
    top.set(xlabel="time after release (s)", ylabel="y'' (m/s²)",
            title=f"free oscillation, {record.t.size} samples, m = {1e3 * record.mass:.0f} g")
    top.set_ylim(-1.15 * envelope[0], 1.6 * envelope[0])
    top.legend(fontsize=8, ncols=3, loc="upper center")
    number = np.arange(peaks.size)
    logs = np.log(a[peaks])
    slope, intercept = np.polyfit(number, logs, 1)
    bottom.plot(number, logs, "o", ms=3, color=style.color("fbc"))
    bottom.plot(number, intercept + slope * number, color=style.INK, lw=1.0,
                label=f"slope = −δ = {slope:.4f}")
    bottom.set(xlabel="peak number k", ylabel="ln(peak / (1 m/s²))")
    bottom.legend(fontsize=8, loc="upper right")
    style.mark_simulated(figure, "simulated: virtual testbed")
    return figure
