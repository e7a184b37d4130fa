"""The exact peak of |y''| over an interval: the kernel of the residual metric."""

from __future__ import annotations

import math

import numpy as np

from .simulator import ExactSolution

__all__ = ["max_abs_acceleration", "peak_after_arrival"]

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def max_abs_acceleration(solution: ExactSolution, start, stop) -> np.ndarray:
    """max |y''| over [start, stop] for every row of ``solution``, in m/s^2.

    A grid of at least 64 samples per period of the fastest load finds the
    largest lobe; a golden-section search between its neighbours then
    locates the peak to ~1e-12 s, so the value is exact, not a grid maximum.
    """
    start = np.broadcast_to(np.asarray(start, dtype=float), solution.a0.shape)
    stop = np.broadcast_to(np.asarray(stop, dtype=float), solution.a0.shape)
    span = float(np.max(stop - start))
    fastest_hz = float(np.max(np.sqrt(solution.a0))) / (2.0 * math.pi)
    n = max(2001, int(math.ceil(64.0 * span * fastest_hz)) + 1)
    grid = start[:, None] + (stop - start)[:, None] * np.linspace(0.0, 1.0, n)[None, :]
    values = np.abs(solution(grid).acceleration).reshape(grid.shape)
    i = np.argmax(values, axis=1)
    rows = np.arange(grid.shape[0])
    lo = grid[rows, np.maximum(i - 1, 0)][:, None]
    hi = grid[rows, np.minimum(i + 1, n - 1)][:, None]

    def f(t):
        return np.abs(solution(t).acceleration).reshape(t.shape)

    x1, x2 = hi - _GOLDEN * (hi - lo), lo + _GOLDEN * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(60):  # golden-section search for the maximum, all rows at once
        left = f1 > f2  # the peak lies in [lo, x2]: drop (x2, hi]; else drop [lo, x1)
        lo, hi = np.where(left, lo, x1), np.where(left, x2, hi)
        new = np.where(left, hi - _GOLDEN * (hi - lo), lo + _GOLDEN * (hi - lo))
        f_new = f(new)
        x1, x2 = np.where(left, new, x2), np.where(left, x1, new)
        f1, f2 = np.where(left, f_new, f2), np.where(left, f1, f_new)
    return np.maximum(values[rows, i], np.maximum(f1, f2)[:, 0])


def peak_after_arrival(u, plant, window: float) -> np.ndarray:
    """max |y''| over [T, T + ``window``] for every (trajectory, load) pair, in m/s^2 (an array).

    The unchecked kernel of :func:`elastolab.residual_acceleration`.
    """
    solution = ExactSolution(u, plant)
    return max_abs_acceleration(solution, solution.duration, solution.duration + window)
