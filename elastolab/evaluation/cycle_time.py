"""Beyond the paper: how much faster may the robot move for a given residual tolerance?

The paper's conclusion promises "a time saving during object manipulation".
This module measures it: the shortest motion time T from which on a design
keeps the residual acceleration below a tolerance, for every slower motion
too (lucky dips of the solid move, chapter 1, do not count) -- and, with
``limits``, keeps the TCP's own peak acceleration and velocity within what the
robot can do.  Without limits an exact design (FBC damping on the exact
model) has no shortest time at all: the swing never forbids a faster move.

The limits (:data:`PAPER_MOVE_LIMITS`) are an **assumption**: the Codian
D4-1100's datasheet values are not available to us, so the limit is what the
paper shows the robot doing.  Its fastest move (Fig. 4) is the degree-9
reference over 0.55 m in T = 0.4 s, executed directly by the "solid" method:
peak TCP acceleration (D / T^2) max|beta''| = 32.2 m/s^2 and peak velocity
(D / T) beta'(1/2) = 3.38 m/s (:func:`paper_move_limits` computes both).  The
real robot can likely do more; the limit is the demonstrated envelope, not
the machine's.

A shaped move arrives later than its reference: the table reports the
arrival (the cycle's motion time) beside the reference's T.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validation as check
from ..designs.registry import design
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from ..model.polynomials import derivative_coefficients, horner
from ..model.trajectory import Trajectory, rest_to_rest
from .analysis import first_crossing
from .metrics import residual_acceleration, residual_floor

__all__ = ["TcpLimits", "paper_move_limits", "PAPER_MOVE_LIMITS", "peak", "shortest_motion_time",
           "cycle_times"]


@dataclass(frozen=True)
class TcpLimits:
    """Largest TCP acceleration (m/s^2) and velocity (m/s) along the path, and where they come from."""

    acceleration: float
    velocity: float
    source: str = ""

    def __post_init__(self):
        object.__setattr__(self, "acceleration", check.positive("acceleration", self.acceleration, "m/s^2"))
        object.__setattr__(self, "velocity", check.positive("velocity", self.velocity, "m/s"))


def peak(u: Trajectory, derivative: int) -> float:
    """max |u^(derivative)(t)| over the move, exact: at a piece end or a root of the next derivative.

    Examples
    --------
    >>> round(peak(rest_to_rest(1.0, 1.0, degree=5), 1), 6)   # 30 s^2 (1 - s)^2 at s = 1/2
    1.875
    """
    derivative = check.integer_at_least("derivative", derivative, 0)
    poly = derivative_coefficients(u.coefficients, derivative)   # (pieces, n) in s of each piece
    ends = np.broadcast_to([0.0, 1.0], (len(poly), 2))
    s = np.concatenate([ends, _stationary_points(derivative_coefficients(poly, 1))], axis=1)
    values = horner(poly[:, None, :], s) / u.piece_lengths[:, None] ** derivative
    return float(np.nanmax(np.abs(values)))


def _stationary_points(slope: np.ndarray) -> np.ndarray:
    """The real roots in (0, 1) of each row's polynomial ``slope`` (pieces, m), NaN-padded to
    (pieces, m - 1): eigenvalues of the companion matrices, all pieces of one degree at once."""
    pieces, width = slope.shape
    roots = np.full((pieces, max(width - 1, 0)), np.nan)
    nonzero = slope != 0.0
    degree = np.where(nonzero.any(axis=1), width - 1 - np.argmax(nonzero[:, ::-1], axis=1), 0)
    for d in np.unique(degree[degree > 0]):
        rows = np.flatnonzero(degree == d)
        companion = np.zeros((rows.size, d, d))
        companion[:, np.arange(1, d), np.arange(d - 1)] = 1.0
        companion[:, :, -1] = -slope[rows, :d] / slope[rows, d:d + 1]
        z = np.linalg.eigvals(companion)
        inside = (np.abs(z.imag) < 1e-9) & (z.real > 0.0) & (z.real < 1.0)
        roots[rows, :d] = np.where(inside, z.real, np.nan)
    return roots


def paper_move_limits(distance: float = PAPER.distance, duration: float = PAPER.duration, degree: int = 9) -> TcpLimits:
    """The peak acceleration and velocity of the paper's fastest move, as :class:`TcpLimits`.

    Examples
    --------
    >>> limits = paper_move_limits()
    >>> round(limits.acceleration, 2), round(limits.velocity, 3)
    (32.22, 3.384)
    """
    move = rest_to_rest(distance, duration, degree=degree)
    return TcpLimits(peak(move, 2), peak(move, 1),
                     f"assumed: the paper's fastest move ({distance:g} m in {duration:g} s, degree {degree}), "
                     "which the D4-1100 executed; no datasheet value")


PAPER_MOVE_LIMITS = paper_move_limits()
"""The assumed D4-1100-like TCP limits: 32.2 m/s^2 and 3.38 m/s (see the module docstring)."""


def _excess(method, tolerance, design_load, plant, distance, limits):
    """T -> largest of residual / tolerance and peak / limit, minus 1 (> 0: not allowed)."""

    def excess(durations):
        durations = np.atleast_1d(durations)
        designs, failed = [], []
        for T in durations:
            try:
                designs.append(design(method, rest_to_rest(distance, T), design_load))
                failed.append(False)
            except ValueError:  # e.g. an equal-time shaper longer than T: not allowed
                designs.append(rest_to_rest(distance, T))
                failed.append(True)
        ratio = _residuals(designs, plant, failed) / tolerance
        if limits is not None:
            ratio = np.maximum(ratio, [peak(u, 2) / limits.acceleration for u in designs])
            ratio = np.maximum(ratio, [peak(u, 1) / limits.velocity for u in designs])
        return np.where(failed, 1.0, ratio - 1.0)

    return excess


def _residuals(designs, plant, failed) -> np.ndarray:
    """Residuals of ``designs`` in one batch; a design that cannot be evaluated in float64 (a very
    short motion time) is marked in ``failed`` instead of failing the batch."""
    try:
        return np.atleast_1d(residual_acceleration(designs, [plant] * len(designs)))
    except ValueError:
        residuals = np.ones(len(designs))
        for i, u in enumerate(designs):
            try:
                residuals[i] = residual_acceleration(u, plant)
            except ValueError:
                failed[i] = True
        return residuals


def shortest_motion_time(method: str, tolerance: float, design_load: ElasticLoad = PAPER.load,
                         plant: ElasticLoad = PAPER.load, distance: float = PAPER.distance,
                         slowest: float = 2.0, step: float = 0.005, limits: TcpLimits | None = None) -> float:
    """Shortest T (s) with residual <= ``tolerance`` (m/s^2) for T and every slower motion up to ``slowest``.

    With ``limits`` (e.g. :data:`PAPER_MOVE_LIMITS`) the design's peak TCP
    acceleration and velocity must also stay within them.  T is the
    reference's motion time given to the design; a non-equal-time shaper's
    move ends the shaper's length later (see :func:`cycle_time_table`).
    Residuals and peaks are computed on a grid of motion times ``step``
    apart; the crossing into the allowed band is refined with Brent's method.

    Examples
    --------
    >>> round(shortest_motion_time("solid", 1.0), 3) > round(shortest_motion_time("fbc", 1.0), 3)
    True
    >>> round(shortest_motion_time("fbc_damping", 0.5, limits=PAPER_MOVE_LIMITS), 3)
    0.361
    """
    tolerance = check.positive("tolerance", tolerance, "m/s^2")
    slowest = check.positive("slowest", slowest, "s")
    step = check.positive("step", step, "s")
    if limits is not None and not isinstance(limits, TcpLimits):
        raise ValueError(f"limits must be a TcpLimits or None; got {type(limits).__name__}")
    excess = _excess(method, tolerance, design_load, plant, distance, limits)
    grid = np.arange(step, slowest + 0.5 * step, step)[::-1]  # from the slowest down
    try:
        crossing = first_crossing(excess, grid)
    except ValueError:
        raise ValueError(f"tolerance {tolerance} m/s^2 is not reached by {method} up to "
                         f"T = {slowest} s") from None
    return float(grid[-1]) if crossing is None else crossing


def cycle_times(methods, tolerance: float = 0.5, limits: TcpLimits | None = None,
                design_load: ElasticLoad = PAPER.load, plant: ElasticLoad = PAPER.load,
                distance: float = PAPER.distance) -> list:
    """Per method: shortest T, when the move ends, what limits it, its peaks and residual there.

    Returns one dict per method with ``method``, ``shortest_T`` and
    ``move_ends`` (s), ``limited_by`` -- the constraint active at the shortest
    T (residual, acceleration or velocity); "grid" if the grid's shortest
    motion time is allowed, "discontinuity" if the design itself jumps there
    (a learned policy can change its actions abruptly with T) --,
    ``peak_acceleration`` (m/s^2), ``peak_velocity`` (m/s), ``residual``
    (m/s^2) and ``at_floor`` (the residual is round-off, not a result).
    The table is :func:`elastolab.presentation.tables.cycle_time_table`.

    Examples
    --------
    >>> [row["limited_by"] for row in cycle_times(["solid", "fbc_damping"], limits=PAPER_MOVE_LIMITS)]
    ['residual', 'velocity']
    """
    if isinstance(methods, str) or len(methods) == 0:
        raise ValueError(f"methods must be a non-empty sequence of method names; got {methods!r}")
    rows = []
    for method in methods:
        T = shortest_motion_time(method, tolerance, design_load, plant, distance, limits=limits)
        u = design(method, rest_to_rest(distance, T), design_load)
        residual = residual_acceleration(u, plant)
        peaks = peak(u, 2), peak(u, 1)
        bound = {"residual": residual / tolerance}
        if limits is not None:
            bound.update(acceleration=peaks[0] / limits.acceleration, velocity=peaks[1] / limits.velocity)
        active = max(bound, key=bound.get)
        if bound[active] < 1 - 1e-6:
            active = "grid" if T <= 0.005 + 1e-12 else "discontinuity"
        rows.append({"method": method, "shortest_T": T, "move_ends": u.duration, "limited_by": active,
                     "peak_acceleration": peaks[0], "peak_velocity": peaks[1], "residual": residual,
                     "at_floor": residual <= residual_floor(u, plant)})
    return rows
