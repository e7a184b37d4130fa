"""Exercises of chapter 1, the base-excited mass."""

from __future__ import annotations

from .exercises import Exercise
from .shared import LOAD, residual_for

__all__ = ["EXERCISES"]

EXERCISES = (
    Exercise("1.1", "the natural frequency of the testbed", "Hz",
             solve=lambda: LOAD.natural_frequency_hz,
             hint="the undamped natural frequency is sqrt(c/m) in rad/s; a frequency in Hz is "
                  "cycles per second."),
    Exercise("1.2", "the residual acceleration of the solid move with T = 0.6 s", "m/s^2",
             solve=lambda: residual_for("solid", 0.6), rtol=0.02,
             hint="design('solid', rest_to_rest(0.55, 0.6), TESTBED), then "
                  "residual_acceleration(u, plant=TESTBED)."),
)
