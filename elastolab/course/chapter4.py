"""Exercises of chapter 4, the experimental comparison."""

from __future__ import annotations

from ..evaluation.analysis import stiffness_error_for_reduction
from ..model.scenario import PAPER
from .exercises import Exercise
from .shared import LOAD, residual_for

__all__ = ["EXERCISES"]

EXERCISES = (
    Exercise("4.1", "the residual acceleration of FBC (designed for 281 g, T = 0.4 s) on a 150 g plant",
             "m/s^2", solve=lambda: residual_for("fbc", PAPER.duration, LOAD.with_mass(0.150)), rtol=0.02,
             hint="design('fbc', rest_to_rest(0.55, 0.4), TESTBED), then residual_acceleration(u, "
                  "plant=TESTBED.with_mass(0.150)); or mismatch_factor times solid's residual."),
    Exercise("4.2", "the largest relative stiffness excess (a fraction) at which FBC damping still "
             "reduces the residual by 90 % (T = 0.4 s)", "1",
             solve=lambda: stiffness_error_for_reduction(0.9)[1], rtol=0.01,
             hint="the residual of FBC is |1 - w_p^2 / w_d^2| times solid's; or use "
                  "stiffness_error_for_reduction(0.9)."),
)
