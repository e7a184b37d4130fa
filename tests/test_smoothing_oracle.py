"""The deployed degree-19 smoothing against a brute-force oracle written independently here.

The oracle is the textbook equality-constrained least squares: P in Legendre coefficients
c (20 of them), the end conditions as linear equations C c = d, the objective sampled by
Gauss-Legendre quadrature on every control step (exact for these polynomials) plus the jerk
penalty on the whole interval, solved in the null space of C with numpy's lstsq.  The package
instead solves normal equations in a cached orthonormal basis; the two must agree.
"""

import math

import numpy as np
import pytest
from numpy.polynomial import legendre
from scipy.linalg import null_space

import elastolab as el
from elastolab.designs.dqn.smoothing import raw_profile, smooth, smooth_corrections


def _oracle(duration, distance, corrections, pinned, jerk_weight, degree=19, h=0.01):
    reference = el.rest_to_rest(distance, duration)
    scale = 2.0 / duration  # d/dt = scale d/dx, x in [-1, 1]

    def rows(x, derivative=0):  # d^k/dt^k of every Legendre polynomial at x
        eye = np.eye(degree + 1)
        values = legendre.legval(x, legendre.legder(eye, derivative) if derivative else eye)
        return values.T * scale**derivative

    ends = [(-1.0, 0.0, k) for k in range(pinned + 1)] + [(1.0, distance, k) for k in range(pinned + 1)]
    C = np.array([rows(np.array([x]), k)[0] for x, _, k in ends])
    d = np.array([value if k == 0 else 0.0 for _, value, k in ends])
    norms = np.linalg.norm(C, axis=1)  # rows of order one: high derivatives reach 1e9 here
    C, d = C / norms[:, None], d / norms
    nodes, weights = legendre.leggauss(20)
    a, b = [], []
    for k, step in enumerate(corrections):  # int over [t_k, t_k + h] of (P - y_ref - a_k)^2
        t = k * h + 0.5 * h * (nodes + 1.0)
        root = np.sqrt(0.5 * h * weights)
        a.append(rows(2.0 * t / duration - 1.0) * root[:, None])
        b.append((reference(t) + step) * root)
    if jerk_weight:
        root = np.sqrt(jerk_weight * 0.5 * duration * weights)
        a.append(rows(nodes, 3) * root[:, None])
        b.append(np.zeros_like(nodes))
    A, B = np.vstack(a), np.concatenate(b)
    c0 = np.linalg.lstsq(C, d, rcond=None)[0]
    N = null_space(C)
    z = np.linalg.lstsq(A @ N, B - A @ c0, rcond=None)[0]
    c = c0 + N @ z
    return lambda t: legendre.legval(2.0 * np.asarray(t) / duration - 1.0, c)


@pytest.mark.parametrize("duration", [0.4, 0.73, 1.5])
@pytest.mark.parametrize("pinned", [0, 2, 3, 4])
@pytest.mark.parametrize("jerk_weight", [0.0, 1e-12, 1e-9])
def test_smoothing_agrees_with_the_constrained_least_squares_oracle(duration, pinned, jerk_weight):
    steps = round(duration / 0.01)
    corrections = np.random.default_rng(steps + pinned).uniform(-0.03, 0.03, steps)
    reference = el.rest_to_rest(0.55, duration)
    fitted = smooth_corrections(reference, corrections, 0.01, pinned=pinned, jerk_weight=jerk_weight)[0]
    expected = _oracle(duration, 0.55, corrections, pinned, jerk_weight)
    t = np.linspace(0.0, duration, 301)
    np.testing.assert_allclose(fitted(t), expected(t), rtol=0, atol=1e-8)
    general = smooth(raw_profile(reference, corrections, 0.01), 0.0, 0.55, pinned=pinned,
                     jerk_weight=jerk_weight)
    np.testing.assert_allclose(general(t), fitted(t), rtol=0, atol=1e-10)


@pytest.mark.parametrize("pinned", [1, 3, 4])
def test_smoothing_scales_with_the_distance(pinned):
    """The fit is linear: the 1 m fit of zero corrections times 0.55 is the 0.55 m fit."""
    t = np.linspace(0.0, 0.4, 101)
    fits = {distance: smooth_corrections(el.rest_to_rest(distance, 0.4), np.zeros(40), 0.01,
                                         pinned=pinned, jerk_weight=1e-9)[0]
            for distance in (1.0, 0.55)}
    np.testing.assert_allclose(0.55 * fits[1.0](t), fits[0.55](t), rtol=0, atol=1e-12)
    assert math.isclose(float(fits[0.55](0.4)), 0.55, abs_tol=1e-12)
