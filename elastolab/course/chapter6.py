"""Exercises of chapter 6, what comes after."""

from __future__ import annotations

from ..evaluation.cycle_time import shortest_motion_time
from .exercises import Exercise

__all__ = ["EXERCISES"]

EXERCISES = (
    Exercise("6.1", "the shortest motion time from which on the solid move leaves at most 0.5 m/s^2",
             "s", solve=lambda: shortest_motion_time("solid", 0.5), rtol=0.01,
             hint="shortest_motion_time('solid', 0.5) in elastolab.evaluation.cycle_time."),
)
