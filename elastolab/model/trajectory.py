"""Position profiles u(t) and y(t) as piecewise polynomials.

Every trajectory in the course -- the rest-to-rest reference, the
flatness-based TCP profiles, the Double DQN's raw step profile and its
smoothed polynomial -- is a :class:`Trajectory`: polynomial pieces in a
normalised local time ``s = (t - b_k) / (b_{k+1} - b_k)`` in [0, 1], held
constant before the first and after the last breakpoint.  The simulator
solves eq. (7) exactly for such inputs.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validation as check

__all__ = ["Trajectory", "rest_to_rest", "rest_to_rest_shape"]


def _derivative_coefficients(coefficients: np.ndarray, order: int) -> np.ndarray:
    """Coefficients (ascending, last axis) of the ``order``-th derivative in s."""
    c = np.asarray(coefficients, dtype=float)
    for _ in range(order):
        if c.shape[-1] == 1:
            return np.zeros_like(c)
        c = c[..., 1:] * np.arange(1, c.shape[-1])
    return c


def _horner(coefficients: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Evaluate polynomials with ascending ``coefficients`` (..., n+1) at ``s`` (...)."""
    value = np.array(coefficients[..., -1], dtype=float)
    for j in range(coefficients.shape[-1] - 2, -1, -1):
        value = value * s + coefficients[..., j]
    return value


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
        b = np.asarray(breakpoints, dtype=float)
        c = np.atleast_2d(np.asarray(coefficients, dtype=float))
        if b.ndim != 1 or b.size < 2:
            raise ValueError(f"breakpoints must be a 1-D array of >= 2 times; got shape {b.shape}")
        if c.shape[0] != b.size - 1:
            raise ValueError(
                f"coefficients must have one row per piece ({b.size - 1}); got {c.shape[0]}"
            )
        if not (np.all(np.isfinite(b)) and np.all(np.isfinite(c))):
            raise ValueError("breakpoints and coefficients must be finite (no NaN or inf)")
        if np.any(np.diff(b) <= 0.0):
            raise ValueError("breakpoints must be strictly increasing")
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
        t = np.asarray(t, dtype=float)
        b = self.breakpoints
        k = np.clip(np.searchsorted(b, t, side="right") - 1, 0, b.size - 2)
        h = self.piece_lengths[k]
        s = (t - b[k]) / h
        coefficients = _derivative_coefficients(self.coefficients, derivative)
        value = _horner(coefficients[k], s) / h**derivative
        before, after = t < b[0], t >= b[-1]
        if derivative == 0:
            return np.where(before, self.start, np.where(after, self.goal, value))
        return np.where(before | after, 0.0, value)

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
        b = np.asarray(breakpoints, dtype=float)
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
        n = int(math.ceil((end - self.start_time) / step)) + 1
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
    exact.

    Examples
    --------
    >>> rest_to_rest_shape(5).round(6).tolist()
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0]
    """
    degree = check.integer_at_least("degree", degree, 1)
    if degree % 2 == 0:
        raise ValueError(f"degree must be an odd integer >= 1; got {degree}")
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
        Travel in m (any finite value; negative moves backwards).
    duration : float
        Motion time T in s, > 0.
    degree : int, optional
        Odd polynomial degree 2 r + 1; derivatives 1..r vanish at t = 0 and T.
        The paper uses 9 (velocity to snap zero at both ends).
    start : float, optional
        Start position in m.

    Examples
    --------
    >>> ref = rest_to_rest(distance=0.55, duration=0.4)
    >>> [round(float(ref(t)), 6) for t in (0.0, 0.2, 0.4, 1.0)]
    [0.0, 0.275, 0.55, 0.55]
    """
    distance = check.finite("distance", distance, "m")
    duration = check.positive("duration", duration, "s")
    start = check.finite("start", start, "m")
    coefficients = distance * rest_to_rest_shape(degree)
    coefficients[0] += start
    return Trajectory([0.0, duration], coefficients[None, :], name="reference")
