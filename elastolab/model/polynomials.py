"""Polynomials in ascending coefficients: the kernel shared by trajectories, designs and simulators.

Every polynomial in the package is an array whose *last* axis holds the
ascending coefficients a_0, a_1, ..., a_n of a_0 + a_1 s + ... + a_n s^n;
leading axes index many polynomials at once (pieces, loads, outputs).
"""

from __future__ import annotations

import numpy as np

__all__ = ["horner", "derivative_coefficients"]


def horner(coefficients, s) -> np.ndarray:
    """Evaluate polynomials with ascending ``coefficients`` (..., n + 1) at ``s`` (...).

    The leading axes of ``coefficients`` broadcast against ``s``.  Horner's
    scheme: n multiplications and n additions; on [0, 1] its round-off is at
    most about 2 n eps times sum |a_k|.

    Examples
    --------
    >>> float(horner([1.0, -3.0, 2.0], 2.0))             # 1 - 3 s + 2 s^2 at s = 2
    3.0
    >>> horner([[0.0, 1.0], [1.0, 1.0]], [0.5, 2.0]).tolist()   # two polynomials, two points
    [0.5, 3.0]
    """
    coefficients = np.asarray(coefficients, dtype=float)
    value = np.array(coefficients[..., -1], dtype=float)
    for j in range(coefficients.shape[-1] - 2, -1, -1):
        value = value * s + coefficients[..., j]
    return value


def derivative_coefficients(coefficients, order: int) -> np.ndarray:
    """Ascending coefficients (last axis) of the ``order``-th derivative in s.

    The result has ``order`` fewer coefficients (one zero coefficient if the
    derivative vanishes identically).

    Examples
    --------
    >>> derivative_coefficients([1.0, -3.0, 2.0], 1).tolist()    # -3 + 4 s
    [-3.0, 4.0]
    >>> derivative_coefficients([1.0, -3.0, 2.0], 3).tolist()
    [0.0]
    """
    c = np.asarray(coefficients, dtype=float)
    for _ in range(order):
        if c.shape[-1] == 1:
            return np.zeros_like(c)
        c = c[..., 1:] * np.arange(1, c.shape[-1])
    return c
