"""Exercises of chapter 6, what comes after.

* 6.1 (implementation): the learner's ``shortest_time(T, residual, tolerance)``,
  run by :func:`check_shortest_time` on test sweeps;
* 6.2: the solid move's shortest motion time for a tighter tolerance;
* 6.3: the largest spring deflection of nonlinear FBC on the stiffening spring.

Examples
--------
>>> import numpy as np
>>> T = np.array([0.3, 0.4, 0.5, 0.6])
>>> shortest_time_on_grid(T, np.array([2.0, 0.1, 0.9, 0.2]), 0.5)
0.6
>>> print(check_shortest_time(lambda T, residual, tolerance: None))   # not written yet: no verdict
None
"""

from __future__ import annotations

import math

import numpy as np

from ..designs.registry import design
from ..designs.stiffening import StiffeningLoad
from ..evaluation.cycle_time import peak, shortest_motion_time
from ..evaluation.metrics import residual_acceleration
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .exercises import Exercise, Feedback
from .shared import LOAD

__all__ = ["EXERCISES", "shortest_time_on_grid", "check_shortest_time", "stiffening_peak_deflection"]

CUBIC = 1e6
"""The stiffening spring's cubic coefficient c3 of exercise 6.3, N/m^3."""


def shortest_time_on_grid(T, residual, tolerance: float) -> float:
    """Smallest T[k] with residual[j] <= tolerance for every j >= k (T ascending); NaN if the last fails.

    The grid version of :func:`~elastolab.evaluation.cycle_time.shortest_motion_time`,
    which refines the crossing between two grid points; this one returns a grid point.
    """
    T, residual = np.asarray(T, dtype=float), np.asarray(residual, dtype=float)
    above = np.flatnonzero(residual > tolerance)
    if above.size == 0:
        return float(T[0])
    if above[-1] == T.size - 1:
        return math.nan
    return float(T[above[-1] + 1])


def _test_sweeps():
    """(name, T, residual, tolerance) cases a right ``shortest_time`` passes."""
    T = np.round(np.arange(0.30, 1.5001, 0.01), 10)
    swing = 8.0 * np.abs(np.cos(9.0 * T)) * np.exp(-2.0 * T)   # dips to zero, then stays low
    solid = np.asarray(residual_acceleration([design("solid", rest_to_rest(PAPER.distance, t), LOAD)
                                              for t in T], [LOAD] * T.size))
    return (("a decaying swing with dips below the tolerance", T, swing, 0.5),
            ("every residual below the tolerance", T, 0.1 * np.ones_like(T), 0.5),
            ("the slowest move still above the tolerance", T, np.linspace(2.0, 1.0, T.size), 0.5),
            ("the solid move's sweep, 0.3 s to 1.5 s", T, solid, 0.5))


def check_shortest_time(shortest_time) -> Feedback | None:
    """Run the learner's ``shortest_time(T, residual, tolerance)`` on test sweeps (exercise 6.1).

    Returns None while the function is a stub (it raises NotImplementedError
    or returns None), so the static book prints no verdict; otherwise a
    :class:`~elastolab.course.exercises.Feedback` naming the first case it gets
    wrong.  On the solid move's sweep the answer is also compared with the
    package's refined :func:`~elastolab.evaluation.cycle_time.shortest_motion_time`
    (it must lie within one grid step above it).
    """
    cases = _test_sweeps()
    for name, T, residual, tolerance in cases:
        try:
            got = shortest_time(T.copy(), residual.copy(), tolerance)
        except NotImplementedError:
            return None
        if got is None:
            return None
        want = shortest_time_on_grid(T, residual, tolerance)
        got = float(got)
        if not (got == want or (math.isnan(want) and math.isnan(got))):
            return Feedback("6.1", False, f"Not quite: for {name} your function returns {got:.4g} s, "
                                          f"the right grid point is {want:.4g} s.\nHint: walk from the "
                                          "slowest move towards faster ones and stop at the first "
                                          "residual above the tolerance; NaN if the slowest is above.")
    refined = shortest_motion_time("solid", 0.5, slowest=1.5)
    grid_answer = shortest_time_on_grid(*cases[-1][1:])
    return Feedback("6.1", True, f"Right on all {len(cases)} test sweeps: on the solid sweep your "
                                 f"{grid_answer:.3f} s lies one grid step (10 ms) or less above the "
                                 f"package's refined {refined:.4f} s.")


def stiffening_peak_deflection(cubic: float = CUBIC, duration: float = PAPER.duration) -> float:
    """Largest |w| (m) of nonlinear FBC on the stiffening spring: c|w| + c3|w|^3 = m max|y_ref''|.

    The spring force is monotonic in w, so the largest deflection belongs to
    the largest force, m times the reference's peak acceleration (exact, from
    :func:`~elastolab.evaluation.cycle_time.peak`).
    """
    spring = StiffeningLoad(ElasticLoad(damping=0.0), cubic)
    force = spring.linear.mass * peak(rest_to_rest(PAPER.distance, duration), 2)
    return float(spring.deflection_for_force(force))


_PEAK_ACCELERATION = peak(rest_to_rest(PAPER.distance, PAPER.duration), 2)
"""max |y_ref''| of the paper's move, m/s^2 (quoted in the hint of 6.3)."""

EXERCISES = (
    Exercise("6.2", "the shortest motion time from which on the solid move leaves at most 0.1 m/s^2",
             "s", solve=lambda: shortest_motion_time("solid", 0.1), rtol=0.01,
             hint="a residual sweep of the solid move from 0.3 s to 2 s in 5 ms steps, then your "
                  "shortest_time of exercise 6.1 (or shortest_motion_time('solid', 0.1))."),
    Exercise("6.3", "the largest deflection of the stiffening spring (c3 = 1e6 N/m^3) under nonlinear "
                    "FBC in the 0.4 s move", "mm",
             solve=lambda: 1e3 * stiffening_peak_deflection(), rtol=0.01,
             hint=f"the largest force is m max|y_ref''| ({_PEAK_ACCELERATION:.1f} m/s^2 for 0.55 m in "
                  "0.4 s); solve c w + c3 w^3 = that force for w, in mm."),
)
