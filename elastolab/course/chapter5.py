"""Exercises of chapter 5, the classical toolbox: identification, input shaping, robustness.

Numeric exercises are :class:`~elastolab.course.exercises.Exercise` entries
(answers computed by the package); exercise 5.2, an implementation, has its
own checker :func:`check_shaper`, which runs the learner's function on two
test cases.

Examples
--------
>>> def mine(reference, amplitudes, times, t):
...     return sum(a * reference(t - ti) for a, ti in zip(amplitudes, times))
>>> bool(check_shaper(mine))
True
>>> def stub(reference, amplitudes, times, t):
...     raise NotImplementedError
>>> print(check_shaper(stub))     # not written yet: no verdict
None
"""

from __future__ import annotations

import numpy as np

from ..designs.shaping import Shaper, shape, zv_shaper, zvd_shaper
from ..evaluation.identification import identification_error_for_reduction
from ..evaluation.robustness import plant_with_frequency_error
from ..model.load import ElasticLoad
from ..model.trajectory import rest_to_rest
from .exercises import Exercise, Feedback
from .shared import LOAD

__all__ = ["EXERCISES", "DAMPED_LOAD", "check_shaper"]

DAMPED_LOAD = ElasticLoad(LOAD.mass, LOAD.stiffness, 10.0 * LOAD.damping)
"""Exercise 5.1's load: the testbed's mass and spring with ten times its damping."""

EXERCISES = (
    Exercise("5.1", "the second impulse's amplitude A_2 of the ZV shaper for the testbed's mass and "
             "spring with ten times its damping (d = 1.35 N s/m)", "1",
             solve=lambda: zv_shaper(DAMPED_LOAD).amplitudes[1], rtol=0.002,
             hint="zeta = d / (2 sqrt(c m)); K = exp(-zeta pi / sqrt(1 - zeta^2)) is the decay over half "
                  "a damped period; A_2 = K / (1 + K). Undamped, A_2 would be 0.5."),
    Exercise("5.3", "the residual vibration V of the testbed's ZVD shaper on a plant whose natural "
             "frequency is 10 % above the design's (a fraction of solid's swing)", "1",
             solve=lambda: zvd_shaper(LOAD).vibration(plant_with_frequency_error(0.10)), rtol=0.03,
             hint="neglect the damping: ZVD is the ZV sum squared, so V = cos^2(pi w_p / (2 w_d)) "
                  "with w_p / w_d = 1.1."),
    Exercise("5.4", "the relative stiffness identification error c_identified / c_true - 1 (a fraction, "
             "the positive one) at which FBC damping's reduction against solid falls to 85 % "
             "(T = 0.4 s)", "1",
             solve=lambda: identification_error_for_reduction(0.85)[1], rtol=0.01,
             hint="FBC's residual is |1 - w_true^2 / w_identified^2| = |1 - c_true / c_identified| "
                  "times solid's; set it to 1 - 0.85."),
)


def _cases():
    """(reference, shaper) pairs the checker tries: the testbed's ZVD on the paper's move, and an
    uneven three-impulse train on a shorter move that starts away from zero."""
    uneven = Shaper("uneven", (0.2, 0.5, 0.3), (0.0, 0.031, 0.113))
    return ((rest_to_rest(0.55, 0.4), zvd_shaper(LOAD)), (rest_to_rest(0.3, 0.25, start=0.1), uneven))


def check_shaper(shape_function) -> Feedback | None:
    """Test the learner's shaper convolution against :func:`elastolab.designs.shaping.shape`.

    Parameters
    ----------
    shape_function : callable
        ``shape_function(reference, amplitudes, times, t)`` returning the
        samples of u(t) = sum_i A_i y_ref(t - t_i) (m) at the times ``t`` (s,
        a 1-D array reaching before the start and after the arrival);
        ``reference`` is a :class:`~elastolab.Trajectory` (``reference(t)``
        gives its position, the start value before it starts and the goal
        after it ends), ``amplitudes`` and ``times`` are 1-D arrays.

    Returns
    -------
    Feedback or None
        None while the function is a stub (raises NotImplementedError or
        returns None), so the static book shows no verdict; otherwise a
        :class:`~elastolab.course.exercises.Feedback`, true when every sample
        of both test cases is within 1 nm of the package's exact profile.
    """
    if not callable(shape_function):
        raise ValueError(f"shape_function must be a function; got {type(shape_function).__name__}")
    for reference, shaper in _cases():
        t = np.linspace(reference.start_time - 0.05, reference.duration + shaper.duration + 0.1, 1001)
        try:
            mine = shape_function(reference, shaper.amplitudes.copy(), shaper.times.copy(), t.copy())
        except NotImplementedError:
            return None
        if mine is None:
            return None
        mine = np.asarray(mine, dtype=float)
        if mine.shape != t.shape:
            return Feedback("5.2", False, f"Not quite: the function returns shape {mine.shape} for "
                                          f"{t.size} sample times; return one value a sample.")
        exact = shape(reference, shaper)(t)
        error = np.abs(mine - exact)
        if not np.all(np.isfinite(mine)) or np.max(error) > 1e-9:
            where = int(np.nanargmax(np.where(np.isfinite(error), error, np.inf)))
            lines = [f"Not quite: with the {shaper.name} shaper on a {reference.duration:g} s move, "
                     f"u({t[where]:.3f} s) is {mine[where]:.6g} m, the exact profile {exact[where]:.6g} m."]
            advanced = sum(a * reference(t + ti) for a, ti in zip(shaper.amplitudes, shaper.times))
            unweighted = sum(reference(t - ti) for ti in shaper.times)
            if np.allclose(mine, advanced, atol=1e-9):
                lines.append("The copies run early: each is delayed, y_ref(t - t_i).")
            elif np.allclose(mine, unweighted, atol=1e-9):
                lines.append("Each copy is weighted by its amplitude A_i (they sum to 1).")
            return Feedback("5.2", False, "\n".join(lines))
    return Feedback("5.2", True, "Right: your convolution matches the package's exact shaped profile "
                                 "to 1 nm on both test cases.")
