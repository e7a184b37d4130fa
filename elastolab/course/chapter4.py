"""Exercises of chapter 4, the experimental comparison.

* 4.1 -- FBC, designed for 281 g, on a 150 g plant (m/s^2);
* 4.2 -- how precise the stiffness must be for a 90 % reduction (a fraction);
* 4.3 -- the mismatch law |1 - w_p^2 / w_d^2| derived by integration by parts,
  checked on a plant 10 % heavier with a spring 5 % softer (a ratio);
* 4.4 -- the mass below 281 g where the shipped Double DQN profile stops
  beating solid, found by a sweep of the exact simulator (g).

Every expected value is computed here with the package, never written down.
"""

from __future__ import annotations

from ..evaluation import analysis
from ..evaluation.analysis import stiffness_error_for_reduction
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from .exercises import Exercise
from .shared import LOAD, residual_for

__all__ = ["EXERCISES", "MISMATCHED_PLANT", "mismatch_ratio", "break_even_mass"]

MISMATCHED_PLANT = ElasticLoad(1.10 * LOAD.mass, 0.95 * LOAD.stiffness, LOAD.damping)
"""Exercise 4.3's plant: 10 % more mass and a 5 % softer spring than the design believes."""


def mismatch_ratio(plant: ElasticLoad = MISMATCHED_PLANT, method: str = "fbc",
                   duration: float = PAPER.duration) -> float:
    """Residual of ``method`` (designed for :data:`LOAD`) on ``plant`` over solid's on ``plant``.

    Examples
    --------
    >>> round(mismatch_ratio(LOAD.with_mass(0.098)), 2)   # the law: |1 - 281/98| = 1.87
    1.87
    """
    return residual_for(method, duration, plant) / residual_for("solid", duration, plant)


def break_even_mass(method: str = "dqn", duration: float = PAPER.duration, step: float = 0.005) -> float:
    """Heaviest plant mass (kg) below 281 g at which ``method`` (designed for :data:`LOAD`) does no
    better than solid: :func:`elastolab.evaluation.analysis.break_even_mass`.

    Examples
    --------
    >>> round(1e3 * break_even_mass("fbc"), 1)   # the law says m_d / 2 = 140.5 g
    140.5
    """
    return analysis.break_even_mass(method, duration, step, design_load=LOAD)


EXERCISES = (
    Exercise("4.1", "the residual acceleration of FBC (designed for 281 g, T = 0.4 s) on a 150 g plant",
             "m/s^2", solve=lambda: residual_for("fbc", PAPER.duration, LOAD.with_mass(0.150)), rtol=0.02,
             hint="the residual of FBC is |1 - m_d/m_p| times solid's on the same plant; solid's is "
                  "residual_acceleration(reference, TESTBED.with_mass(0.150))."),
    Exercise("4.2", "the largest relative stiffness excess (a fraction) at which FBC damping still "
             "reduces the residual by 90 % (T = 0.4 s)", "1",
             solve=lambda: stiffness_error_for_reduction(0.9)[1], rtol=0.01,
             hint="the residual of FBC is |1 - w_p^2 / w_d^2| times solid's, and w_p^2 / w_d^2 = 1 + "
                  "epsilon for a stiffness error alone."),
    Exercise("4.3", "FBC's residual over solid's on a plant with 10 % more mass and a 5 % softer "
             "spring (T = 0.4 s)", "1", solve=mismatch_ratio, rtol=0.01,
             hint="w_p^2 / w_d^2 = (c_p / m_p) / (c_d / m_d) = 0.95 / 1.10."),
    Exercise("4.4", "the heaviest plant mass below 281 g at which the shipped Double DQN profile "
             "(T = 0.4 s) leaves as much as solid", "g", solve=lambda: 1e3 * break_even_mass("dqn"),
             rtol=0.01,
             hint="sweep the plant mass down from 281 g, find where residual(dqn) - residual(solid) "
                  "changes sign, and interpolate between the two grid points."),
)
