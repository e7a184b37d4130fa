"""A robust flatness-based design: the flatness analogue of the ZVD shaper.

FBC damping (:func:`~elastolab.fbc_damping`) is exact for the design load and
nothing else.  On a plant with pole lambda_p the swing it leaves after
arrival has the complex amplitude (derived in the course from eq. 8)

    Z(lambda_p) proportional to P_d(lambda_p) * F(lambda_p) / lambda_p,
    P_d(s) = s^2 + (d/m) s + c/m  (the design's characteristic polynomial),
    F(lambda) = integral_0^T y_f'(t) exp(-lambda t) dt,

with y_f the flat output.  P_d has a simple zero at the design pole
lambda_d = -sigma + i w_d: a frequency error e gives a residual proportional
to e, the |1 - w_p^2 / w_d^2| law.  Choosing the flat output so that also
F(lambda_d) = 0 makes the zero double (residual proportional to e^2), as
ZVD's derivative condition does for a shaper.  F(lambda_d) = 0 is one complex,
i.e. two real, linear conditions on the polynomial's coefficients: the flat
output becomes a degree-11 polynomial (the degree-9 rest-to-rest conditions,
derivatives 1..4 zero at both ends, plus these two), still ending at T.

Examples
--------
>>> from elastolab import TESTBED, rest_to_rest, residual_acceleration
>>> u = fbc_robust(rest_to_rest(0.55, 0.4), TESTBED)
>>> u.duration, residual_acceleration(u, TESTBED) < 1e-8     # the round-off floor
(0.4, True)
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .flatness import flat_output_trajectory, tcp_from_flat_output
from ..model.load import ElasticLoad
from ..model.trajectory import Trajectory

__all__ = ["robust_flat_output", "fbc_robust", "spectrum_of_velocity"]

_ORDER = 4  # derivatives 1..4 vanish at both ends, as in the paper's degree-9 design


@functools.lru_cache(maxsize=64)
def _gauss_legendre(nodes: int) -> tuple:
    return np.polynomial.legendre.leggauss(nodes)


def _exponential_moments(kappa: complex, degree: int) -> np.ndarray:
    """integral_0^1 s^j exp(kappa s) ds for j = 0..degree (Gauss-Legendre, converged)."""
    nodes = 32 * (1 + (int(abs(kappa)) + 2 * degree + 32) // 32)  # few distinct sizes: cached
    x, w = _gauss_legendre(nodes)
    s = 0.5 * (x + 1.0)
    return 0.5 * (s[None, :] ** np.arange(degree + 1)[:, None] * np.exp(kappa * s)) @ w


def spectrum_of_velocity(flat_output: Trajectory, pole: complex) -> complex:
    """F(pole) = integral over the move of y_f'(t) exp(-pole (t - b_0)) dt (one polynomial piece).

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> round(abs(spectrum_of_velocity(rest_to_rest(1.0, 1.0), 0j)), 12)   # the travel
    1.0
    """
    if flat_output.coefficients.shape[0] != 1:
        raise ValueError("flat_output must have a single polynomial piece")
    T = flat_output.duration - flat_output.start_time
    c = flat_output.coefficients[0]
    slope = c[1:] * np.arange(1, c.size)  # d/ds; dt = T ds, d/dt = (1/T) d/ds: they cancel
    return complex(slope @ _exponential_moments(-pole * T, slope.size - 1))


def robust_flat_output(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """The degree-11 flat output y_f (m s^2) with F(lambda_d) = 0 for ``load``'s pole.

    y_f(s) = (m/c) [y_start + D beta_9(s) + s^5 (1 - s)^5 (a + b s)], s = t / T:
    FBC damping's flat output (eq. 15, degree 9) plus a bump whose value and
    derivatives 1..4 vanish at both ends, so the boundary conditions hold by
    construction; the real a, b solve the complex equation F(lambda_d) = 0.
    """
    if not isinstance(load, ElasticLoad):
        raise ValueError(f"load must be an ElasticLoad; got {type(load).__name__}")
    if load.damping_ratio >= 1.0:
        raise ValueError(f"fbc_robust needs an under-damped design load (damping ratio < 1); "
                         f"got {load.damping_ratio:g}")
    base = flat_output_trajectory(reference, load)  # degree 9, eq. (15)
    bump = np.polynomial.polynomial.polypow([0.0, 1.0], _ORDER + 1)
    bump = np.polynomial.polynomial.polymul(bump, np.polynomial.polynomial.polypow([1.0, -1.0], _ORDER + 1))
    extra = [np.polynomial.polynomial.polymul(bump, np.eye(2)[k]) for k in range(2)]  # bump * (1, s)
    degree = extra[1].size - 1
    padded = np.zeros((3, degree + 1))
    padded[0, : base.degree + 1] = base.coefficients[0]
    padded[1, : extra[0].size], padded[2] = extra[0], extra[1]
    sigma = 0.5 * load.damping / load.mass
    wd = load.natural_frequency * math.sqrt(1.0 - load.damping_ratio**2)
    pole = complex(-sigma, wd)
    spectra = [spectrum_of_velocity(Trajectory(base.breakpoints, row[None, :]), pole) for row in padded]
    matrix = np.array([[spectra[1].real, spectra[2].real], [spectra[1].imag, spectra[2].imag]])
    a, b = np.linalg.solve(matrix, -np.array([spectra[0].real, spectra[0].imag]))
    coefficients = padded[0] + a * padded[1] + b * padded[2]
    return Trajectory(base.breakpoints, coefficients[None, :], "robust flat output")


def fbc_robust(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """TCP input u = psi_u(y_f) of :func:`robust_flat_output`: exact for ``load``, and its
    residual grows with the square of a frequency error instead of linearly.

    Examples
    --------
    >>> from elastolab import fbc_damping, rest_to_rest, residual_acceleration
    >>> load = ElasticLoad()
    >>> u = fbc_robust(rest_to_rest(0.55, 0.4), load)
    >>> plant = ElasticLoad(stiffness=1.01**2 * load.stiffness)      # 1 % frequency error
    >>> bool(residual_acceleration(u, plant) < 0.25 * residual_acceleration(
    ...     fbc_damping(rest_to_rest(0.55, 0.4), load), plant))
    True
    """
    return tcp_from_flat_output(robust_flat_output(reference, load), load, name="fbc_robust")
