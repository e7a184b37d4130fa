"""Exercises of chapter 1, the base-excited mass.

Three numeric exercises (:data:`EXERCISES`) and one implementation exercise,
whose checker :func:`check_free_swing` runs the learner's function against the
package's exact simulator.

Examples
--------
>>> def unfinished(w0, w0_dot, t):
...     raise NotImplementedError
>>> check_free_swing(unfinished) is None        # silent until the learner has written something
True
"""

from __future__ import annotations

import math

import numpy as np

from ..model.simulator import simulate
from ..model.trajectory import rest_to_rest
from .exercises import Exercise, Feedback
from .shared import LOAD, residual_for

__all__ = ["EXERCISES", "FREE_SWING_CASES", "check_free_swing", "decay_ratio"]


def decay_ratio(load=LOAD) -> float:
    """Ratio of two successive peaks of the free swing, exp(-2 pi zeta / sqrt(1 - zeta^2)), for ``load``."""
    zeta = load.damping_ratio
    return math.exp(-2.0 * math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


EXERCISES = (
    Exercise("1.1", "the natural frequency of the testbed", "Hz",
             solve=lambda: LOAD.natural_frequency_hz,
             hint="the undamped natural frequency is sqrt(c/m) in rad/s; a frequency in Hz is "
                  "cycles per second."),
    Exercise("1.2", "the residual acceleration of the solid move with T = 0.6 s", "m/s^2",
             solve=lambda: residual_for("solid", 0.6), rtol=0.02,
             hint="sample y'' over the second after arrival (your residual lines), or call "
                  "residual_acceleration(rest_to_rest(0.55, 0.6), plant=TESTBED)."),
    Exercise("1.3", "the ratio of two successive peaks of the testbed's free swing", "1",
             solve=decay_ratio, rtol=0.002,
             hint="one damped period is 2 pi / omega_d with omega_d = omega_n sqrt(1 - zeta^2); the "
                  "envelope decays as exp(-zeta omega_n t)."),
)

FREE_SWING_CASES = (0.4, 0.47, 0.33)
"""Motion times (s) of the solid moves whose swing after arrival :func:`check_free_swing` compares."""

_FREE_SWING_RTOL = 1e-5  # the closed form is exact: only round-off separates it from the simulator
_AFTER = np.linspace(0.0, 1.0, 401)  # s after arrival


def _arrivals(load):
    """(w0, w0_dot, w on _AFTER) of each case, from the exact simulator."""
    cases = []
    for duration in FREE_SWING_CASES:
        move = rest_to_rest(0.55, duration)
        r = simulate(move, load, duration + _AFTER)
        # After arrival u is constant, so w' = y'; at arrival u' = 0 as well.
        cases.append((float(r.deflection[0]), float(r.velocity[0]), r.deflection))
    return cases


def check_free_swing(function, load=LOAD):
    """Test the learner's free swing ``function(w0, w0_dot, t)`` against the exact simulator.

    ``function`` gets the deflection w0 (m) and its rate w0_dot (m/s) at
    arrival and an array of times t (s, counted from arrival) and returns the
    deflection w(t) in m of the testbed's load swinging freely (the TCP stands
    still).  It is run on the arrival states of the solid moves in
    :data:`FREE_SWING_CASES` and compared, over the second after arrival, with
    :func:`elastolab.simulate`.

    Returns
    -------
    Feedback or None
        None while ``function`` is unfinished (it raises NotImplementedError or
        returns None), so the static book prints nothing; else a verdict.

    Examples
    --------
    >>> def still(w0, w0_dot, t):
    ...     return 0 * t
    >>> check_free_swing(still).correct
    False
    """
    cases = _arrivals(load)
    worst = (0.0, None)
    for w0, w0_dot, expected in cases:
        try:
            value = function(w0, w0_dot, _AFTER.copy())
        except NotImplementedError:
            return None
        except Exception as error:  # the learner's code: report, never raise
            return Feedback("1.4", False, f"Not quite: your function raised {type(error).__name__}: {error}")
        if value is None:
            return None
        try:
            value = np.broadcast_to(np.asarray(value, dtype=float), _AFTER.shape)
        except (TypeError, ValueError):
            return Feedback("1.4", False, "Not quite: your function must return one deflection (m) per "
                                          f"time in t, an array of shape {_AFTER.shape}.")
        if not np.all(np.isfinite(value)):
            return Feedback("1.4", False, "Not quite: your function returned NaN or infinite values.")
        scale = np.abs(expected).max()
        error = np.abs(value - expected) / scale
        if error.max() > worst[0]:
            worst = (float(error.max()), (w0, w0_dot, value, expected, error))
    if worst[0] <= _FREE_SWING_RTOL:
        return Feedback("1.4", True, "Right: your free swing matches the exact simulator over the second "
                                     "after arrival of all three test moves (within "
                                     f"{worst[0]:.1e} of the amplitude).")
    return Feedback("1.4", False, _diagnose_swing(*worst[1]))


def _diagnose_swing(w0, w0_dot, value, expected, error) -> str:
    where = int(np.argmax(error))
    scale = np.abs(expected).max()
    lines = [f"Not quite: starting from w0 = {1e3 * w0:.3f} mm, w0_dot = {1e3 * w0_dot:.1f} mm/s, your "
             f"w is off by {100 * error[where]:.2g} % of the amplitude at t = {_AFTER[where]:.3f} s."]
    if np.abs(value + expected).max() < 1e-3 * scale:
        lines.append("It has the wrong sign.")
    elif abs(value[0] - w0) > 1e-3 * scale:
        lines.append(f"At t = 0 it should return w0 itself; it returns {1e3 * value[0]:.3f} mm.")
    elif error[: error.size // 20].max() < 0.25 * error.max():
        lines.append("It starts right and drifts away: is the frequency the damped one, "
                     "omega_d = omega_n sqrt(1 - zeta^2), and the decay exp(-zeta omega_n t)?")
    lines.append("Hint: w(t) = exp(-zeta omega_n t) (A cos(omega_d t) + B sin(omega_d t)); "
                 "find A and B from w(0) = w0 and w'(0) = w0_dot.")
    return "\n".join(lines)
