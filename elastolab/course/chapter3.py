"""Exercises of chapter 3, Double DQN."""

from __future__ import annotations

from ..designs.dqn.overestimation import overestimation
from ..evaluation.metrics import reduction
from .exercises import Exercise
from .shared import residual_for

__all__ = ["EXERCISES"]

EXERCISES = (
    Exercise("3.1", "the mean overestimation of max over 11 noisy zero-valued actions (noise 1)", "1",
             solve=lambda: overestimation(actions=11, noise=1.0)[0], rtol=0.03,
             hint="overestimation(actions=11, noise=1.0) returns (single, double); which is eq. (5)?"),
    Exercise("3.2", "the shipped agent's smoothed reduction for T = 0.6 s (as a fraction)", "1",
             solve=lambda: reduction(residual_for("dqn", 0.6), residual_for("solid", 0.6)),
             rtol=0.01, atol=0.005,
             hint="u = design('dqn', rest_to_rest(0.55, 0.6), TESTBED); compare its residual "
                  "with the solid move's using reduction()."),
)
