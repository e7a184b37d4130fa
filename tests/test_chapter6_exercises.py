"""Chapter 6's exercises: the shortest-time checker and the stiffening spring's peak deflection."""

import math

import numpy as np
import pytest

import elastolab as el
from elastolab.course.chapter6 import check_shortest_time, shortest_time_on_grid, stiffening_peak_deflection
from elastolab.designs.stiffening import InverseSpringProfile, StiffeningLoad
from elastolab.evaluation.cycle_time import shortest_motion_time


def _stub(T, residual, tolerance):
    raise NotImplementedError


def test_a_stub_gets_no_verdict():
    assert check_shortest_time(_stub) is None
    assert check_shortest_time(lambda T, residual, tolerance: None) is None


def test_a_right_function_passes_and_a_first_dip_fails():
    assert check_shortest_time(shortest_time_on_grid)
    first_dip = check_shortest_time(lambda T, residual, tolerance: float(T[np.argmax(residual <= tolerance)]))
    assert not first_dip and "Not quite" in first_dip.message


def test_grid_answer_is_one_step_above_the_refined_one():
    T = np.arange(0.3, 1.5001, 0.005)
    residual = el.residual_acceleration([el.design("solid", el.rest_to_rest(0.55, t), el.TESTBED) for t in T],
                                        [el.TESTBED] * T.size)
    grid = shortest_time_on_grid(T, residual, 0.5)
    assert 0.0 <= grid - shortest_motion_time("solid", 0.5) <= 0.005 + 1e-12


def test_grid_edge_cases():
    T = np.array([0.1, 0.2, 0.3])
    assert shortest_time_on_grid(T, [0.0, 0.0, 0.0], 0.5) == 0.1
    assert math.isnan(shortest_time_on_grid(T, [0.0, 0.0, 1.0], 0.5))


def test_peak_deflection_is_the_inverse_profiles_largest_deflection():
    """Independent of the closed form: |u - y_ref| of the inverse profile on a dense grid."""
    reference = el.rest_to_rest(0.55, 0.4)
    u = InverseSpringProfile(reference, StiffeningLoad(el.ElasticLoad(damping=0.0), 1e6))
    t = np.linspace(0.0, 0.4, 40001)
    dense = np.max(np.abs(u(t) - reference(t)))
    assert stiffening_peak_deflection() == pytest.approx(dense, rel=1e-6)
    linear = el.TESTBED.mass * 32.22 / el.TESTBED.stiffness
    assert stiffening_peak_deflection() < linear   # the stiffer spring deflects less
