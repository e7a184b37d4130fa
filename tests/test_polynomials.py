"""The shared polynomial kernel against numpy's own polynomial routines."""

import numpy as np
import pytest

from elastolab.model.polynomials import derivative_coefficients, horner

rng = np.random.default_rng(0)
CASES = [rng.normal(size=n) for n in (1, 2, 5, 10, 20)]


@pytest.mark.parametrize("coefficients", CASES)
def test_horner_equals_polyval(coefficients):
    s = np.linspace(-1.5, 1.5, 31)
    np.testing.assert_allclose(horner(coefficients, s), np.polynomial.polynomial.polyval(s, coefficients),
                               rtol=1e-13, atol=1e-13)


def test_horner_broadcasts_leading_axes():
    c = rng.normal(size=(3, 4, 6))
    s = rng.uniform(size=(3, 4))
    expected = [[np.polynomial.polynomial.polyval(s[i, j], c[i, j]) for j in range(4)] for i in range(3)]
    np.testing.assert_allclose(horner(c, s), expected, rtol=1e-13)


@pytest.mark.parametrize("coefficients", CASES)
@pytest.mark.parametrize("order", [0, 1, 2, 3, 25])
def test_derivative_equals_polyder(coefficients, order):
    ours = derivative_coefficients(coefficients, order)
    theirs = np.polynomial.polynomial.polyder(coefficients, order) if order < coefficients.size else [0.0]
    np.testing.assert_allclose(ours, theirs, rtol=1e-14)
