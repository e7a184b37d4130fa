"""Chapter 4's exercises: the mismatch law and the break-even masses they ask for."""

import numpy as np
import pytest

import elastolab as el
from elastolab.course import EXERCISES
from elastolab.course.chapter4 import MISMATCHED_PLANT, break_even_mass, mismatch_ratio
from elastolab.evaluation.analysis import fbc_break_even_mass, mismatch_factor

from break_even import assert_breaks_even


def test_exercise_4_3_is_the_law_up_to_the_light_damping():
    law = mismatch_factor(MISMATCHED_PLANT)
    assert law == pytest.approx(abs(1 - 0.95 / 1.10), rel=1e-12)
    assert EXERCISES["4.3"].expected() == pytest.approx(law, rel=0.005)
    assert EXERCISES["4.3"].check(law).correct  # the derived formula is accepted


def test_the_law_by_the_modal_integral_an_independent_oracle():
    """Undamped swing after arrival: amplitude of y'' = w |int_0^T u''(t) exp(i w t) dt|."""
    load, T = el.TESTBED, 0.4
    reference = el.rest_to_rest(0.55, T)
    t = np.linspace(0.0, T, 4001)
    w = np.sqrt(MISMATCHED_PLANT.stiffness / MISMATCHED_PLANT.mass)

    def swing(u):
        return w * abs(np.trapezoid(u(t, 2) * np.exp(1j * w * t), t))

    ratio = swing(el.design("fbc", reference, load)) / swing(el.design("solid", reference, load))
    assert ratio == pytest.approx(mismatch_ratio(), rel=0.005)


def test_break_even_of_fbc_is_the_packages_and_half_the_design_mass():
    assert break_even_mass("fbc") == pytest.approx(fbc_break_even_mass(), abs=1e-6)
    assert break_even_mass("fbc") == pytest.approx(el.TESTBED.mass / 2, rel=0.01)


def test_the_double_dqn_breaks_even_where_the_residuals_cross_and_wins_above():
    mass = 1e-3 * EXERCISES["4.4"].expected()
    assert 0.15 < mass < 0.281
    assert_breaks_even("dqn", mass, rel=1e-5, samples=60)
