"""Flatness-based feed-forward control (paper sections 2.1 and 3.1).

In the controllable canonical form (eqs. 8-9) the flat output y_f gives

    state  x = (y_f, y_f'),
    input  u = y_f'' + (d/m) y_f' + (c/m) y_f,          (psi_u of eq. 1)
    output y = (c/m) y_f + (d/m) y_f'.

Approach 1 neglects d (eq. 10): y itself is flat and u = y + (m/c) y''.
Approach 2 keeps d: a degree-9 polynomial for y_f whose end values come from
transforming the rest-to-rest conditions (eqs. 11-15): y_f(0) = 0,
y_f(T) = (m/c) y_T, derivatives 1..4 zero at both ends.
"""

from __future__ import annotations

import numpy as np

from ..model.load import ElasticLoad
from ..model.polynomials import derivative_coefficients
from ..model.trajectory import Trajectory, rest_to_rest

__all__ = [
    "derivative_combination",
    "flat_output_trajectory",
    "tcp_from_flat_output",
    "object_from_flat_output",
    "fbc",
    "fbc_damping",
]


def derivative_combination(trajectory: Trajectory, weights, name: str = "") -> Trajectory:
    """The trajectory sum_j weights[j] * d^j/dt^j trajectory, as a new Trajectory.

    Examples
    --------
    >>> ref = rest_to_rest(1.0, 1.0)
    >>> v = derivative_combination(ref, [0.0, 1.0])        # the velocity profile
    >>> round(float(v(0.5)), 4) == round(float(ref(0.5, derivative=1)), 4)
    True
    """
    h = trajectory.piece_lengths[:, None]
    total = np.zeros_like(trajectory.coefficients)
    for j, w in enumerate(weights):
        if w == 0.0:
            continue
        dj = derivative_coefficients(trajectory.coefficients, j) / h**j
        total[:, : dj.shape[1]] += w * dj
    return Trajectory(trajectory.breakpoints, total, name=name or trajectory.name)


def flat_output_trajectory(reference: Trajectory, load: ElasticLoad, degree: int = 9) -> Trajectory:
    """y_f,ref of approach 2: a rest-to-rest polynomial in flat coordinates, in m s^2.

    The start and end values of ``reference`` are transformed with eq. (15):
    y_f(0) = (m/c) y(0), y_f(T) = (m/c) y_T, and derivatives 1..(degree-1)/2
    vanish at both ends (1..4 for the paper's degree 9).

    Notes
    -----
    In eq. (8) the input enters y_f'' with gain 1, so y_f carries the unit
    m s^2 (m/c is in s^2).  For a degree-9 reference the result is exactly
    (m/c) * y_ref: the same ten boundary conditions fix the same polynomial.
    """
    scale = load.mass / load.stiffness
    return rest_to_rest(
        distance=scale * (reference.goal - reference.start),
        duration=reference.duration,
        degree=degree,
        start=scale * reference.start,
    ).renamed("flat output")


def tcp_from_flat_output(flat_output: Trajectory, load: ElasticLoad, name: str = "") -> Trajectory:
    """u = y_f'' + (d/m) y_f' + (c/m) y_f (psi_u of eq. 1 for eq. 8), in m."""
    weights = [load.stiffness / load.mass, load.damping / load.mass, 1.0]
    return derivative_combination(flat_output, weights, name=name or "tcp")


def object_from_flat_output(flat_output: Trajectory, load: ElasticLoad) -> Trajectory:
    """y = (c/m) y_f + (d/m) y_f' (eq. 9), in m: the motion the object follows."""
    weights = [load.stiffness / load.mass, load.damping / load.mass]
    return derivative_combination(flat_output, weights, name="object")


def fbc(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """Approach 1 (damping neglected, eq. 10): u = y_ref + (m/c) y_ref''.

    Examples
    --------
    >>> u = fbc(rest_to_rest(0.55, 0.4), ElasticLoad())
    >>> round(u.goal, 6)
    0.55
    """
    return derivative_combination(reference, [1.0, 0.0, load.mass / load.stiffness], name="fbc")


def fbc_damping(reference: Trajectory, load: ElasticLoad, degree: int = 9) -> Trajectory:
    """Approach 2 (eqs. 8-15): the TCP input of a degree-9 flat-output trajectory.

    Examples
    --------
    >>> u = fbc_damping(rest_to_rest(0.55, 0.4), ElasticLoad())
    >>> round(u.goal, 6), round(float(u(0.0)), 6)
    (0.55, 0.0)
    """
    flat = flat_output_trajectory(reference, load, degree=degree)
    return tcp_from_flat_output(flat, load, name="fbc_damping")
