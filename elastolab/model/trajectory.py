"""Position profiles u(t) and y(t) as piecewise polynomials.

Every trajectory in the course -- the rest-to-rest reference, the
flatness-based TCP profiles, the Double DQN's raw step profile and its
smoothed polynomial -- is a :class:`Trajectory`: polynomial pieces in a
normalised local time ``s = (t - b_k) / (b_{k+1} - b_k)`` in [0, 1], held
constant before the first and after the last breakpoint.  The simulator
solves eq. (7) exactly for such inputs.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from .. import _validation as check
from .polynomials import derivative_coefficients, horner

__all__ = ["Trajectory", "rest_to_rest", "rest_to_rest_shape", "MAX_DEGREE"]

MAX_DEGREE = 19
"""Highest degree of :func:`rest_to_rest_shape`.

Its coefficients are exact integers, but evaluating them in float64 on
[0, 1] loses up to 2 n eps sum |beta_k| (Horner's bound): 2.8e-7 of the
distance for degree 19 (sum |beta_k| = 3.3e7), 2.3e-6 for degree 21 and 2e-3
for degree 41 (whose coefficients no longer even fit into 53 bits).  Up to 19
the profile is exact to better than 1e-6 of the distance.
"""

DURATION_RANGE = (1e-6, 1e6)
"""Motion times T (s) :func:`rest_to_rest` accepts.

With |distance|, |start| <= 1e6 m and degree <= 19 every derivative
D beta^(j)(t/T) / T^j (up to 1e145 in magnitude) and its products with a
load's rates (see :class:`~elastolab.ElasticLoad`) stay finite in float64.
Whether T suits a particular load is checked where both meet (the simulator).
"""

POSITION_LIMIT = 1e6
"""Largest |distance| and |start| (m) :func:`rest_to_rest` accepts."""


class Trajectory:
    """A piecewise-polynomial position profile, held before and after its pieces.

    Parameters
    ----------
    breakpoints : array_like, shape (K + 1,)
        Strictly increasing times b_0 < ... < b_K in s.
    coefficients : array_like, shape (K, n + 1)
        Row k holds the ascending polynomial coefficients of piece k in the
        normalised time s = (t - b_k) / (b_{k+1} - b_k), in metres.
    name : str, optional
        A label for plots and tables.

    Notes
    -----
    For t < b_0 the profile holds its first value, from t = b_K on its last;
    all derivatives are zero there (right-continuous, like the simulator).
    ``duration`` is b_K: the arrival time T.

    Examples
    --------
    >>> ramp = Trajectory([0.0, 2.0], [[0.0, 1.0]])     # u = t / 2 on [0, 2]
    >>> float(ramp(1.0)), float(ramp(1.0, derivative=1)), float(ramp(5.0))
    (0.5, 0.5, 1.0)
    """

    def __init__(self, breakpoints, coefficients, name: str = ""):
        b = check.real_array("breakpoints", breakpoints, "s")
        c = np.atleast_2d(check.real_array("coefficients", coefficients, "m"))
        if b.ndim != 1 or b.size < 2:
            raise ValueError(f"breakpoints must be a 1-D array of >= 2 times; got shape {b.shape}")
        if c.ndim != 2 or c.shape[0] != b.size - 1:
            raise ValueError(
                f"coefficients must have one row per piece ({b.size - 1}); got shape {c.shape}"
            )
        if np.any(np.diff(b) <= 0.0):
            raise ValueError("breakpoints must be strictly increasing")
        if not isinstance(name, str):
            raise ValueError(f"name must be a str; got {name!r}")
        self.breakpoints = b
        self.coefficients = c
        self.name = name

    # -- basic properties ---------------------------------------------------
    @property
    def start_time(self) -> float:
        """b_0 in s."""
        return float(self.breakpoints[0])

    @property
    def duration(self) -> float:
        """The arrival time T = b_K in s (after it the profile holds its goal)."""
        return float(self.breakpoints[-1])

    @property
    def degree(self) -> int:
        """Polynomial degree of the pieces."""
        return self.coefficients.shape[1] - 1

    @property
    def start(self) -> float:
        """Position at and before b_0, in m."""
        return float(self.coefficients[0, 0])

    @property
    def goal(self) -> float:
        """Position at and after T, in m."""
        return float(self.coefficients[-1].sum())

    @property
    def piece_lengths(self) -> np.ndarray:
        return np.diff(self.breakpoints)

    def renamed(self, name: str) -> "Trajectory":
        return Trajectory(self.breakpoints, self.coefficients, name)

    # -- evaluation ---------------------------------------------------------
    def __call__(self, t, derivative: int = 0) -> np.ndarray:
        """The ``derivative``-th time derivative at times ``t`` (m, m/s, m/s^2, ...)."""
        check.integer_at_least("derivative", derivative, 0)
        t = check.real_array("t", t, "s")
        b = self.breakpoints
        k = np.clip(np.searchsorted(b, t, side="right") - 1, 0, b.size - 2)
        h = self.piece_lengths[k]
        s = (t - b[k]) / h
        coefficients = derivative_coefficients(self.coefficients, derivative)
        value = horner(coefficients[k], s) / h**derivative
        before, after = t < b[0], t >= b[-1]
        if derivative == 0:
            return np.where(before, self.start, np.where(after, self.goal, value))
        return np.where(before | after, 0.0, value)

    def scalar_evaluator(self, order: int = 1):
        """A function of one time t (a float): the tuple (u(t), u'(t), ..., u^(order)(t)).

        The same values as ``self(t, j)`` (the same Horner scheme), without numpy's
        per-call overhead: about a microsecond a derivative instead of tens, for
        an ODE right-hand side that needs the profile at one time per call.

        Examples
        --------
        >>> ramp = Trajectory([0.0, 2.0], [[0.0, 1.0]])
        >>> ramp.scalar_evaluator(1)(1.0), ramp.scalar_evaluator(1)(5.0)
        ((0.5, 0.5), (1.0, 0.0))
        """
        check.integer_at_least("order", order, 0)
        b = self.breakpoints.tolist()
        lengths = self.piece_lengths.tolist()
        tables = [derivative_coefficients(self.coefficients, j)[:, ::-1].tolist()
                  for j in range(order + 1)]  # descending, for Horner
        before = (self.start,) + (0.0,) * order
        after = (self.goal,) + (0.0,) * order

        def evaluate(t: float) -> tuple:
            if t != t:
                raise ValueError("t must be a time in s; got nan")
            if t < b[0]:
                return before
            if t >= b[-1]:
                return after
            k = bisect.bisect_right(b, t) - 1
            h = lengths[k]
            s = (t - b[k]) / h
            values = []
            for j, table in enumerate(tables):
                coefficients = table[k]
                value = coefficients[0]
                for c in coefficients[1:]:
                    value = value * s + c
                values.append(value / h**j)
            return tuple(values)

        return evaluate

    def derivatives(self, t, order: int) -> np.ndarray:
        """Stack of derivatives 0..``order`` at ``t``: shape (order + 1, *t.shape)."""
        return np.stack([self(t, j) for j in range(order + 1)])

    def refined(self, breakpoints, name: str = "") -> "Trajectory":
        """The same profile re-expressed on finer ``breakpoints`` (exact, no fitting).

        ``breakpoints`` must start at b_0, end at T and contain every existing
        breakpoint, so that no new piece straddles an old one.  Each new piece
        gets the Taylor coefficients of the old polynomial at its start.

        Examples
        --------
        >>> ramp = Trajectory([0.0, 2.0], [[0.0, 1.0]])
        >>> fine = ramp.refined([0.0, 0.5, 2.0])
        >>> fine.coefficients.round(6).tolist(), float(fine(1.0))
        ([[0.0, 0.25], [0.25, 0.75]], 0.5)
        """
        b = check.real_array("breakpoints", breakpoints, "s")
        if b.ndim != 1 or b.size < 2 or b[0] != self.start_time or b[-1] != self.duration:
            raise ValueError(
                f"breakpoints must be a 1-D array from {self.start_time:g} to {self.duration:g} s"
            )
        if not np.all(np.isin(self.breakpoints, b)):
            raise ValueError("breakpoints must contain every breakpoint of the trajectory")
        h = np.diff(b)
        if np.any(h <= 0.0):
            raise ValueError("breakpoints must be strictly increasing")
        left = b[:-1]
        coefficients = np.stack(
            [self(left, j) * h**j / math.factorial(j) for j in range(self.degree + 1)], axis=1
        )
        # Right-continuous evaluation at an old breakpoint picks the piece that starts there.
        return Trajectory(b, coefficients, name or self.name)

    def sample_times(self, after: float = 1.0, step: float = 1e-3) -> np.ndarray:
        """An even time grid from b_0 to T + ``after`` with spacing <= ``step`` (s)."""
        check.non_negative("after", after, "s")
        check.positive("step", step, "s")
        end = self.duration + after
        n = check.sample_count("sample_times", math.ceil((end - self.start_time) / step) + 1)
        return np.linspace(self.start_time, end, n)

    def __repr__(self) -> str:
        label = f"{self.name!r}, " if self.name else ""
        return (
            f"Trajectory({label}{self.coefficients.shape[0]} piece(s) of degree {self.degree}, "
            f"t in [{self.start_time:g}, {self.duration:g}] s, {self.start:g} -> {self.goal:g} m)"
        )


def rest_to_rest_shape(degree: int = 9) -> np.ndarray:
    """Ascending coefficients of the normalised rest-to-rest polynomial beta(s).

    beta is the unique polynomial of odd ``degree`` = 2 r + 1 with beta(0) = 0,
    beta(1) = 1 and derivatives 1..r zero at s = 0 and s = 1.  For degree 9:
    126 s^5 - 420 s^6 + 540 s^7 - 315 s^8 + 70 s^9.  It equals the regularised
    incomplete beta function I_s(r + 1, r + 1); the integer coefficients are
    exact; ``degree`` must be odd and at most :data:`MAX_DEGREE` (19), where
    their float64 evaluation is still exact to 1e-6.

    Examples
    --------
    >>> rest_to_rest_shape(5).round(6).tolist()
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0]
    """
    degree = check.integer_in_range("degree", degree, 1, MAX_DEGREE,
                                    "odd; beyond 19 round-off exceeds 1e-6 of the distance")
    if degree % 2 == 0:
        raise ValueError(f"degree must be an odd integer in [1, {MAX_DEGREE}]; got {degree}")
    r = (degree - 1) // 2
    # beta(s) = s^(r+1) * sum_k C(r+k, k) (1-s)^k, expanded in exact integers.
    coefficients = [0] * (degree + 1)
    for k in range(r + 1):
        for j in range(k + 1):
            coefficients[r + 1 + j] += math.comb(r + k, k) * math.comb(k, j) * (-1) ** j
    return np.array(coefficients, dtype=float)


def rest_to_rest(distance: float, duration: float, degree: int = 9, start: float = 0.0) -> Trajectory:
    """Rest-to-rest reference y_ref(t) from ``start`` to ``start + distance``.

    Parameters
    ----------
    distance : float
        Travel in m, |distance| <= 1e6 (negative moves backwards).
    duration : float
        Motion time T in s, in [1e-6, 1e6] (see :data:`DURATION_RANGE`).
    degree : int, optional
        Odd polynomial degree 2 r + 1 in [1, 19] (see :data:`MAX_DEGREE`);
        derivatives 1..r vanish at t = 0 and T.  The paper uses 9 (velocity
        to snap zero at both ends).
    start : float, optional
        Start position in m, |start| <= 1e6.

    Raises
    ------
    ValueError
        For a value outside these ranges, naming the parameter, its range and
        the value; ``bool`` and strings are not numbers.

    Examples
    --------
    >>> ref = rest_to_rest(distance=0.55, duration=0.4)
    >>> [round(float(ref(t)), 6) for t in (0.0, 0.2, 0.4, 1.0)]
    [0.0, 0.275, 0.55, 0.55]
    """
    distance = check.in_range("distance", distance, -POSITION_LIMIT, POSITION_LIMIT, "m")
    duration = check.in_range("duration", duration, *DURATION_RANGE, "s",
                              "every derivative up to order 19 stays finite")
    start = check.in_range("start", start, -POSITION_LIMIT, POSITION_LIMIT, "m")
    coefficients = distance * rest_to_rest_shape(degree)
    coefficients[0] += start
    return Trajectory([0.0, duration], coefficients[None, :], name="reference")
