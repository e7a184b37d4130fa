"""From the agent's corrections to TCP profiles: the raw step profile and its degree-19 smoothing.

The agent's profile p(t) = y_ref(t) + a_k (eq. 16) jumps at every control
step.  The paper fits "a polynomial of degree 19" to it.  An unconstrained
fit does not start or stop at rest, so the fit here is constrained:

    P(s) = p_0 + (p_T - p_0) beta(s) + s^3 (1 - s)^3 r(s),    s = t / T,

with beta the degree-5 rest-to-rest shape and r any polynomial of degree 13.
Every such P has P = start, P' = P'' = 0 at t = 0 and P = goal, P' = P'' = 0
at T, whatever r is (pinned derivatives 0..2 at both ends): the TCP starts and
arrives at rest (position, velocity) and without a step in acceleration, so
the robot needs no infinite jerk and the residual window starts with the TCP
truly holding the goal.  Derivatives 3 and 4, which the reference also pins,
are left free: pinning them removes four of the 14 free coefficients and
costs accuracy of the fit.  r minimises the exact L2 error
int_0^T (P - p)^2 dt (Gauss-Legendre quadrature on every control step,
exact for these polynomials): an equality-constrained least-squares fit
solved in the null space of the constraints.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.polynomial import legendre, polynomial

from ... import _validation as check
from ...model.simulator import ExactSolution
from ...model.trajectory import Trajectory, rest_to_rest_shape

__all__ = ["raw_profile", "deployed", "raw_residual", "smooth"]

PINNED = 2
"""Derivatives 0..PINNED of the smoothed profile are pinned to rest at both ends."""


def raw_profile(reference: Trajectory, corrections, control_step: float) -> Trajectory:
    """The step profile p(t) = y_ref(t) + a_k on [t_k, t_k + h), one piece per control step.

    After T the deployed TCP steps to the goal; the returned trajectory covers
    [0, T] only (use :func:`raw_residual` for its residual swing).

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> p = raw_profile(rest_to_rest(0.55, 0.4), np.full(40, 0.01), 0.01)
    >>> len(p.piece_lengths), round(float(p(0.0)), 6)
    (40, 0.01)
    """
    corrections = np.asarray(corrections, dtype=float)
    h = check.positive("control_step", control_step, "s")
    breakpoints = reference.start_time + h * np.arange(corrections.size + 1)
    if corrections.ndim != 1 or not np.isclose(breakpoints[-1], reference.duration):
        raise ValueError(
            f"corrections must hold one value per control step ({reference.duration / h:g}); "
            f"got shape {corrections.shape}"
        )
    breakpoints[-1] = reference.duration
    fine = reference.refined(breakpoints)
    coefficients = fine.coefficients.copy()
    coefficients[:, 0] += corrections
    return Trajectory(fine.breakpoints, coefficients, name="dqn raw")


def raw_residual(profiles, reference: Trajectory, plant, window: float = 1.0) -> np.ndarray:
    """max |y''| over [T, T + window] of raw profiles as deployed (see :func:`deployed`), m/s^2."""
    profiles = [profiles] if isinstance(profiles, Trajectory) else list(profiles)
    window = check.positive("window", window, "s")
    solution = ExactSolution([deployed(p, reference, hold=window) for p in profiles], plant)
    start = np.full(len(profiles), reference.duration)
    return solution.peak_acceleration(start, start + window)


def deployed(profile: Trajectory, reference: Trajectory, hold: float = 1.0) -> Trajectory:
    """The raw ``profile`` as the TCP runs it, with a piece of ``hold`` s on either side.

    Before t = 0 the TCP rests at the reference's start (the raw profile
    jumps from there to y_ref(0) + a_0), and at T it steps to the
    reference's goal and holds it.  The leading piece makes the exact
    simulator start the object at rest at the start, as the environment does.
    """
    hold = check.positive("hold", hold, "s")
    coefficients = np.zeros((profile.coefficients.shape[0] + 2, profile.degree + 1))
    coefficients[0, 0], coefficients[-1, 0] = reference.start, reference.goal
    coefficients[1:-1] = profile.coefficients
    b = profile.breakpoints
    breakpoints = np.concatenate([[b[0] - hold], b, [b[-1] + hold]])
    return Trajectory(breakpoints, coefficients, profile.name)


def smooth(profile: Trajectory, start: float, goal: float, degree: int = 19) -> Trajectory:
    """The degree-``degree`` polynomial closest to ``profile`` in L2 that starts and ends at rest.

    Parameters
    ----------
    profile : Trajectory
        The raw profile p(t) on [0, T] (any piecewise polynomial).
    start, goal : float
        TCP position in m at t = 0 and at T (the reference's start and goal).
    degree : int, optional
        Polynomial degree, >= 2 PINNED + 1 (the paper: 19).

    Returns
    -------
    Trajectory
        The polynomial on [0, T] (stored as 8 Taylor pieces of the same
        polynomial) with P, P', P'' equal to (start, 0, 0) at 0 and
        (goal, 0, 0) at T.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> ref = rest_to_rest(0.55, 0.4)
    >>> p = smooth(raw_profile(ref, np.zeros(40), 0.01), 0.0, 0.55)
    >>> t = np.linspace(0.0, 0.4, 9)
    >>> float(np.abs(p(t) - ref(t)).max()) < 1e-12   # the reference is already such a polynomial
    True
    """
    degree = check.integer_at_least("degree", degree, 2 * PINNED + 1)
    start, goal = check.finite("start", start, "m"), check.finite("goal", goal, "m")
    t0, duration = profile.start_time, profile.duration - profile.start_time
    free = degree - 2 * (PINNED + 1)  # degree of r
    # Everything in shifted Legendre series in s (well conditioned; power-basis coefficients
    # of a degree-19 fit reach 1e9 and lose the end conditions to round-off).
    x = legendre.Legendre([0.5, 0.5])  # s = (x + 1) / 2 on the Legendre interval x in [-1, 1]
    window = (x * (1 - x)) ** (PINNED + 1)  # s^3 (1 - s)^3 as a Legendre series in x
    beta = polynomial.Polynomial(rest_to_rest_shape(2 * PINNED + 1))
    rest = start + (goal - start) * beta(x)
    basis = [window * legendre.Legendre.basis(j) for j in range(free + 1)]
    # Exact quadrature of int (P - p)^2 over every piece of the profile.
    nodes, weights = legendre.leggauss((degree + profile.degree) // 2 + 1)
    b = profile.breakpoints
    t = (b[:-1, None] + 0.5 * (nodes[None, :] + 1.0) * np.diff(b)[:, None]).ravel()
    w = (0.5 * weights[None, :] * np.diff(b)[:, None]).ravel()
    xi = 2.0 * (t - t0) / duration - 1.0
    design_matrix = np.stack([f(xi) for f in basis], axis=1)
    target = profile(np.minimum(t, np.nextafter(profile.duration, -np.inf))) - rest(xi)
    root = np.sqrt(w)
    r, *_ = np.linalg.lstsq(design_matrix * root[:, None], target * root, rcond=None)
    fit = rest + sum(coefficient * f for coefficient, f in zip(r, basis))
    return _as_trajectory(fit, t0, duration, degree)


def _as_trajectory(series: legendre.Legendre, t0: float, duration: float, degree: int,
                   pieces: int = 8) -> Trajectory:
    """``series`` (in x = 2 (t - t0) / duration - 1) as ``pieces`` Taylor-expanded pieces.

    Short pieces keep the local power-basis coefficients of order one, so the
    pinned end values survive round-off (to ~1e-15 m).
    """
    breakpoints = t0 + duration * np.linspace(0.0, 1.0, pieces + 1)
    left = np.linspace(-1.0, 1.0, pieces + 1)[:-1]
    step = 2.0 / pieces
    coefficients = np.stack(
        [series.deriv(j)(left) * step**j / math.factorial(j) if j else series(left)
         for j in range(degree + 1)], axis=1)
    return Trajectory(breakpoints, coefficients, name="dqn")
