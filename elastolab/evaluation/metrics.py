"""The paper's figure of merit: the largest acceleration left after arrival."""

from __future__ import annotations


import numpy as np

from .. import _validation as check
from ..model.peaks import peak_after_arrival
from ..model.load import ElasticLoad
from ..model.trajectory import Trajectory

__all__ = ["residual_acceleration", "reduction", "undamped_residual"]


def residual_acceleration(u, plant, window: float = 1.0):
    """Largest |y''| of the object over [T, T + window] after the TCP arrives, in m/s^2.

    Parameters
    ----------
    u : Trajectory or sequence of Trajectory
        TCP position profile; T is its ``duration`` (arrival time).
    plant : ElasticLoad or sequence of ElasticLoad
        The load that is really there.
    window : float, optional
        Length of the observation window after arrival in s, > 0 (default 1).

    Returns
    -------
    float, or ndarray for sequences

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest
    >>> round(residual_acceleration(rest_to_rest(0.55, 0.4), ElasticLoad()), 2)
    12.94
    """
    window = check.positive("window", window, "s")
    values = peak_after_arrival(u, plant, window)
    batched = not (isinstance(u, Trajectory) and isinstance(plant, ElasticLoad))
    return values if batched else float(values[0])


def reduction(residual, baseline):
    """1 - residual / baseline: the fraction of solid's residual that a method removes.

    Examples
    --------
    >>> reduction(1.0, 4.0)
    0.75
    """
    residual, baseline = np.asarray(residual, dtype=float), np.asarray(baseline, dtype=float)
    if np.any(baseline <= 0.0):
        raise ValueError(f"baseline must be > 0 (m/s^2); got {baseline}")
    value = 1.0 - residual / baseline
    return float(value) if value.ndim == 0 else value


def undamped_residual(u, load, nodes: int = 64) -> float:
    """Residual acceleration for d = 0 from the spectrum of the TCP acceleration, in m/s^2.

    Without damping the swing after arrival never decays, and Duhamel's
    integral gives its amplitude in closed form:

        max |y''| after T = omega * | integral_0^T u''(t) exp(-i omega t) dt |,

    with omega = sqrt(c/m): the residual is the TCP acceleration's Fourier
    transform at the natural frequency.  The integral over each polynomial
    piece is taken by Gauss-Legendre quadrature with ``nodes`` points; jumps
    of u' (impulses in u'') and of u are added in closed form.

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest
    >>> round(undamped_residual(rest_to_rest(0.55, 0.4), ElasticLoad(damping=0.0)), 3)
    13.736
    """
    omega = load.natural_frequency
    x, w = np.polynomial.legendre.leggauss(nodes)
    total = 0.0 + 0.0j
    for left, right in zip(u.breakpoints[:-1], u.breakpoints[1:]):
        t = 0.5 * (right - left) * (x + 1.0) + left
        total += 0.5 * (right - left) * np.sum(w * u(t, 2) * np.exp(-1j * omega * t))
    # Where u' jumps, u'' holds a Dirac impulse; where u jumps, its derivative.
    c, h = u.coefficients, u.piece_lengths
    ones = np.ones(c.shape[1])
    slope = np.arange(c.shape[1])
    value_after = np.append(c[:, 0], u.goal)  # right of each breakpoint
    value_before = np.insert(c @ ones, 0, u.start)  # left of each breakpoint
    rate_after = np.append(c[:, 1] / h if c.shape[1] > 1 else np.zeros(len(h)), 0.0)
    rate_before = np.insert((c @ slope) / h, 0, 0.0)
    jumps = (rate_after - rate_before) + 1j * omega * (value_after - value_before)
    total += np.sum(jumps * np.exp(-1j * omega * u.breakpoints))
    return float(omega * abs(total))
