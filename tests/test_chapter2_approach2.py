"""Exercise 2.3's checker: a right approach 2 passes, the stub is silent, the usual slips are named."""

import numpy as np
import pytest

import elastolab as el
from elastolab.course.chapter2 import APPROACH2_CASES, check_approach2


def numpy_approach2(t, T, y_T, load, degree=9):
    """A learner's solution: the flat-output polynomial from its boundary conditions, then psi_u."""
    m, c, d = load.mass, load.stiffness, load.damping
    r = (degree - 1) // 2
    P = np.polynomial.Polynomial
    ends = [(s, j) for s in (0.0, 1.0) for j in range(r + 1)]
    A = [[P.basis(k).deriv(j)(s) for k in range(degree + 1)] for s, j in ends]
    b = [0.0] * (r + 1) + [1.0] + [0.0] * r
    p = P(np.linalg.solve(A, b))
    z = [m / c * y_T * p.deriv(j)(np.asarray(t) / T) / T**j for j in range(3)]
    return z[2] + d / m * z[1] + c / m * z[0]


def test_a_numpy_solution_is_right():
    feedback = check_approach2(numpy_approach2)
    assert feedback and feedback.key == "2.3" and feedback.message.startswith("Right")


@pytest.mark.parametrize("stub", [
    lambda t, T, y_T, load, degree=9: None,
    lambda t, T, y_T, load, degree=9: (_ for _ in ()).throw(NotImplementedError),
])
def test_the_unimplemented_stub_gets_no_verdict(stub):
    assert check_approach2(stub) is None


def test_approach_1_is_named():
    def approach1(t, T, y_T, load, degree=9):
        return el.design("fbc", el.rest_to_rest(y_T, T), load)(t)
    feedback = check_approach2(approach1)
    assert not feedback and "approach 1" in feedback.message


def test_the_degree_9_shortcut_is_right_only_for_degree_9():
    def shortcut(t, T, y_T, load, degree=9):
        ref = el.rest_to_rest(y_T, T)
        return el.design("fbc", ref, load)(t) + load.damping / load.stiffness * ref(t, 1)
    assert np.allclose(shortcut(np.linspace(0, 0.4, 9), 0.4, 0.55, el.TESTBED),
                       numpy_approach2(np.linspace(0, 0.4, 9), 0.4, 0.55, el.TESTBED))
    feedback = check_approach2(shortcut)
    assert not feedback and "only for degree 9" in feedback.message


def test_a_crash_or_a_wrong_shape_is_reported_not_raised():
    def crash(t, T, y_T, load, degree=9):
        return 1 / 0
    assert "ZeroDivisionError" in check_approach2(crash).message
    assert not check_approach2(lambda t, T, y_T, load, degree=9: [1.0, 2.0])


def test_the_cases_cover_other_degrees_loads_and_directions():
    assert {case[0] for case in APPROACH2_CASES} == {3, 5, 7, 9}
    assert len({case[3] for case in APPROACH2_CASES}) >= 3
    assert any(case[2] < 0 for case in APPROACH2_CASES)
