"""The paper's figure of merit: the largest acceleration left after arrival."""

from __future__ import annotations

import numpy as np

from .. import _validation as check
from ..model.load import ElasticLoad
from ..model.simulator import PHASE_LIMIT, ExactSolution
from ..model.trajectory import Trajectory
from ..model.scenario import PAPER

__all__ = ["residual_acceleration", "residual_floor", "reduction", "undamped_residual"]

_RADIANS_PER_PART = 16.0  # undamped_residual: quadrature sub-intervals span at most this phase


def residual_acceleration(u, plant, window: float = PAPER.window):
    """Largest |y''| of the object over [T, T + window] after the TCP arrives, in m/s^2.

    Parameters
    ----------
    u : Trajectory or sequence of Trajectory
        TCP position profile; T is its ``duration`` (arrival time).
    plant : ElasticLoad or sequence of ElasticLoad
        The load that is really there.
    window : float, optional
        Length of the observation window after arrival in s, > 0 (default 1),
        with omega_n (T + window) <= 4.5e9 rad (float64 times must resolve
        the oscillation; about 9e7 s at the paper's testbed).  The peak is
        found in closed form, so a long window costs no more than a short one.

    Returns
    -------
    float, or ndarray for sequences

    Notes
    -----
    Compare the value with :func:`residual_floor`: below it, the residual
    is round-off (the exact value may be anything from 0 to the floor).

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest
    >>> round(residual_acceleration(rest_to_rest(0.55, 0.4), ElasticLoad()), 2)
    12.94
    """
    window = check.positive("window", window, "s")
    solution = ExactSolution(u, plant)
    arrival = solution.durations
    room = solution.time_limit - arrival
    if np.any(window > room):
        raise ValueError(
            f"window must be in (0, {np.min(room):.6g}] s for this load and motion (omega_n (T + window) "
            f"<= {PHASE_LIMIT:.3g} rad, so that float64 times resolve the oscillation); got {window!r}"
        )
    values = solution.peak_acceleration(arrival, arrival + window)
    return values if solution.batched else float(values[0])


def residual_floor(u, plant):
    """Round-off floor of :func:`residual_acceleration` for ``u`` on ``plant``, in m/s^2.

    A residual at or below this value is round-off, not a result: the
    computation cannot tell it from 0.  For instance, a design that is exact
    for its plant (FBC damping on the load it was designed for) leaves a
    residual below its floor.  See
    :meth:`ExactSolution.acceleration_floor <elastolab.model.simulator.ExactSolution.acceleration_floor>`
    for the derivation.

    Returns
    -------
    float, or ndarray for sequences

    Examples
    --------
    >>> from elastolab import ElasticLoad, design, rest_to_rest
    >>> load, ref = ElasticLoad(), rest_to_rest(0.55, 0.4)
    >>> residual_acceleration(ref, load) > residual_floor(ref, load)              # solid: a result
    True
    >>> u = design("fbc_damping", ref, load)
    >>> residual_acceleration(u, load) <= residual_floor(u, load)                # exact: round-off
    True
    """
    solution = ExactSolution(u, plant)
    floor = solution.acceleration_floor()
    return floor if solution.batched else float(floor[0])


def reduction(residual, baseline):
    """1 - residual / baseline: the fraction of solid's residual that a method removes.

    Examples
    --------
    >>> reduction(1.0, 4.0)
    0.75
    """
    residual = check.real_array("residual", residual, "m/s^2")
    baseline = check.real_array("baseline", baseline, "m/s^2")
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
    piece is taken by Gauss-Legendre quadrature with ``nodes`` points on
    sub-intervals of at most 16 rad of the oscillation; jumps of u'
    (impulses in u'') and of u are added in closed form.

    Parameters
    ----------
    u : Trajectory
        TCP position profile.
    load : ElasticLoad
        An undamped load (damping 0).
    nodes : int, optional
        Quadrature points per sub-interval, >= 1.  The default 64 integrates
        exactly (to round-off) u'' of degree <= 95 times the oscillation
        (e^(i 8 x) is a polynomial of degree 30 on [-1, 1] to 1e-17); at most
        SAMPLE_BUDGET (3e7) points in all.

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest
    >>> round(undamped_residual(rest_to_rest(0.55, 0.4), ElasticLoad(damping=0.0)), 3)
    13.736
    """
    check.instance("u", u, Trajectory)
    check.instance("load", load, ElasticLoad, "an ElasticLoad")
    if load.damping != 0.0:
        raise ValueError(f"load must be undamped (damping 0 N s/m) for this closed form; got damping="
                         f"{load.damping!r}")
    nodes = check.integer_at_least("nodes", nodes, 1)
    omega = load.natural_frequency
    parts = np.maximum(1, np.ceil(omega * u.piece_lengths / _RADIANS_PER_PART)).astype(int)
    check.sample_count("u and load", int(parts.sum()) * nodes, "quadrature points")
    x, w = np.polynomial.legendre.leggauss(nodes)
    total = 0.0 + 0.0j
    for left, right, count in zip(u.breakpoints[:-1], u.breakpoints[1:], parts):
        half = 0.5 * (right - left) / count
        t = (left + half * (2 * np.arange(count) + 1))[:, None] + half * x[None, :]
        total += half * np.sum(w * u(t, 2) * np.exp(-1j * omega * t))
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
