"""Exercises of chapter 2, differential flatness.

Two numeric exercises (:data:`EXERCISES`) and one implementation exercise,
approach 2 written by the learner and tested by :func:`check_approach2`.
"""

from __future__ import annotations

import numpy as np

from ..designs.flatness import fbc, fbc_damping
from ..evaluation.analysis import fbc_break_even_mass
from ..evaluation.metrics import reduction
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .exercises import Exercise, Feedback
from .shared import LOAD, residual_for

__all__ = ["EXERCISES", "APPROACH2_CASES", "check_approach2"]

EXERCISES = (
    Exercise("2.1", "the reduction of FBC at T = 0.45 s on the nominal load", "1",
             solve=lambda: reduction(residual_for("fbc", 0.45), residual_for("solid", 0.45)),
             atol=0.002,
             hint="FBC's swing is 2 zeta of solid's at any T, and the reduction is 1 - FBC/solid, "
                  "a fraction between 0 and 1."),
    Exercise("2.2", "the heaviest mass below 281 g at which FBC (designed for 281 g, T = 0.4 s) "
             "leaves as much residual acceleration as solid", "kg",
             solve=fbc_break_even_mass, rtol=0.02,
             hint="scan plant masses from 0.281 kg downwards and compare the two residuals."),
)

APPROACH2_CASES = (
    # (degree, T in s, y_T in m, load): the paper's move, then other degrees, times, goals and loads.
    (9, PAPER.duration, PAPER.distance, LOAD),
    (5, 0.3, 0.2, ElasticLoad(mass=0.15, stiffness=500.0, damping=0.4)),
    (7, 0.8, -0.1, LOAD.with_mass(0.5)),
    (3, 1.0, 0.3, ElasticLoad(mass=1.0, stiffness=300.0, damping=2.0)),
)
"""The cases :func:`check_approach2` runs the learner's function on."""


def _describe(degree, T, y_T, load) -> str:
    return (f"degree {degree}, T = {T:g} s, y_T = {y_T:g} m, m = {load.mass:g} kg, "
            f"c = {load.stiffness:g} N/m, d = {load.damping:g} N s/m")


def check_approach2(function, samples: int = 201) -> Feedback | None:
    """Test the learner's approach 2 (exercise 2.3) against :func:`~elastolab.designs.flatness.fbc_damping`.

    Parameters
    ----------
    function : callable
        ``function(t, T, y_T, load, degree)`` returns the TCP input u(t) in m
        (an array like ``t``) of approach 2 for the rest-to-rest move from 0 to
        ``y_T`` in ``T`` s: a flat output that is a polynomial of odd
        ``degree`` = 2 r + 1 with y_f(0) = 0, y_f(T) = (m/c) y_T and
        derivatives 1..r zero at both ends, mapped to u by psi_u.
    samples : int, optional
        Sample times per case, evenly spaced over [0, T].

    Returns
    -------
    Feedback or None
        None while ``function`` is the unimplemented stub (it raises
        ``NotImplementedError`` or returns None), so the static book shows no
        verdict; otherwise a :class:`Feedback`, right when every case of
        :data:`APPROACH2_CASES` agrees with the package to 1e-7 of the largest |u|.

    Examples
    --------
    >>> def stub(t, T, y_T, load, degree=9):
    ...     raise NotImplementedError
    >>> check_approach2(stub) is None
    True
    >>> def package(t, T, y_T, load, degree=9):
    ...     return fbc_damping(rest_to_rest(y_T, T), load, degree=degree)(t)
    >>> bool(check_approach2(package))
    True
    """
    worst = 0.0
    for degree, T, y_T, load in APPROACH2_CASES:
        t = np.linspace(0.0, T, samples)
        case = _describe(degree, T, y_T, load)
        try:
            answer = function(t, T, y_T, load, degree)
        except NotImplementedError:
            return None
        except Exception as error:  # the learner's code: report, do not raise
            return Feedback("2.3", False, f"Not quite: for {case} your function raised "
                                          f"{type(error).__name__}: {error}")
        if answer is None:
            return None
        try:
            answer = np.broadcast_to(np.asarray(answer, dtype=float), t.shape)
        except (TypeError, ValueError):
            return Feedback("2.3", False, f"Not quite: for {case} your function returned something that is "
                                          f"not an array of {t.size} numbers like t.")
        reference = rest_to_rest(y_T, T)
        expected = fbc_damping(reference, load, degree=degree)(t)
        tolerance = 1e-7 * np.max(np.abs(expected))
        error = np.abs(answer - expected)
        if not np.all(np.isfinite(answer)) or np.max(error) > tolerance:
            return Feedback("2.3", False, "\n".join(
                [f"Not quite: for {case} your u(t) differs from approach 2 by up to "
                 f"{np.nanmax(error):.3g} m (at t = {t[np.nanargmax(error)]:.3g} s)."]
                + _diagnose(answer, reference, load, t, tolerance)))
        worst = max(worst, float(np.max(error)))
    return Feedback("2.3", True, f"Right: your approach 2 agrees with the package's on all "
                                 f"{len(APPROACH2_CASES)} cases (degrees 3 to 9, other loads and times), "
                                 f"to {worst:.1e} m.")


def _diagnose(answer, reference, load, t, tolerance) -> list[str]:
    """Likely slips: approach 1 instead of 2, the degree-9 shortcut, a forgotten 1/T^j."""
    tips = []
    if np.max(np.abs(answer - fbc(reference, load)(t))) <= tolerance:
        tips.append("That is approach 1 (FBC): the damping terms (d/m) y_f' of psi_u are missing.")
    elif np.max(np.abs(answer - (fbc(reference, load)(t) + load.damping / load.stiffness * reference(t, 1)))) \
            <= tolerance:
        tips.append("That is FBC + (d/c) y_ref', which is approach 2 only for degree 9 (where y_f = (m/c) y_ref); "
                    "build the flat output of the degree asked for.")
    tips.append("Hint: y_f(t) = (m/c) y_T p(t/T), with p the polynomial of that degree through p(0) = 0, "
                "p(1) = 1 and derivatives 1..r zero at 0 and 1; its j-th time derivative carries 1/T^j; "
                "then u = y_f'' + (d/m) y_f' + (c/m) y_f.")
    return tips
