import math

import numpy as np
import pytest
from scipy.special import betainc

import elastolab as el
from elastolab.model.trajectory import MAX_DEGREE, rest_to_rest_shape


@pytest.mark.parametrize("degree", [1, 3, 5, 7, 9, 11, 19])
def test_shape_is_regularised_incomplete_beta(degree):
    """The rest-to-rest polynomial of degree 2r+1 is I_s(r+1, r+1) (independent closed form)."""
    r = (degree - 1) // 2
    s = np.linspace(0.0, 1.0, 101)
    ours = np.polynomial.polynomial.polyval(s, rest_to_rest_shape(degree))
    np.testing.assert_allclose(ours, betainc(r + 1, r + 1, s), atol=1e-10)


def test_degree_nine_closed_form():
    assert rest_to_rest_shape(9) == pytest.approx([0, 0, 0, 0, 0, 126, -420, 540, -315, 70])


@pytest.mark.parametrize("degree", [5, 7, 9, 11])
@pytest.mark.parametrize("distance, duration, start", [(0.55, 0.4, 0.0), (-0.3, 1.2, 0.1)])
def test_boundary_conditions(degree, distance, duration, start):
    ref = el.rest_to_rest(distance, duration, degree=degree, start=start)
    r = (degree - 1) // 2
    assert ref(0.0) == pytest.approx(start)
    assert ref(duration) == pytest.approx(start + distance)
    for j in range(1, r + 1):
        scale = np.max(np.abs(ref(np.linspace(0.0, duration, 201), j)))  # typical size
        assert abs(ref(0.0, j)) < 1e-10 * scale
        assert abs(ref(duration, j)) < 1e-10 * scale
    # the first derivative that is not pinned is non-zero
    assert abs(ref(0.0, r + 1)) > 1e-3 * abs(distance) / duration ** (r + 1)


def test_derivatives_agree_with_finite_differences():
    ref = el.rest_to_rest(0.55, 0.4)
    t, h = 0.13, 1e-6
    for j in range(4):
        fd = (ref(t + h, j) - ref(t - h, j)) / (2 * h)
        assert ref(t, j + 1) == pytest.approx(fd, rel=1e-6)


def test_holds_outside_the_motion():
    ref = el.rest_to_rest(0.55, 0.4, start=0.2)
    t = np.array([-1.0, 0.5, 3.0])
    assert ref(t).tolist() == pytest.approx([0.2, 0.75, 0.75])
    assert ref(t, 1).tolist() == [0.0, 0.0, 0.0]


def test_peak_velocity_of_degree_nine():
    """beta'(1/2) = 315/128 for the degree-9 shape: v_max = 315/128 * D / T."""
    ref = el.rest_to_rest(0.55, 0.4)
    assert ref(0.2, 1) == pytest.approx(315 / 128 * 0.55 / 0.4)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"distance": 0.5, "duration": 0.0}, "duration"),
        ({"distance": 0.5, "duration": -0.4}, "duration"),
        ({"distance": float("nan"), "duration": 0.4}, "distance"),
        ({"distance": 0.5, "duration": 0.4, "degree": 8}, "degree"),
        ({"distance": 0.5, "duration": 0.4, "degree": 0}, "degree"),
        ({"distance": 0.5, "duration": 0.4, "start": math.inf}, "start"),
    ],
)
def test_bad_reference_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        el.rest_to_rest(**kwargs)


def test_bad_trajectory_construction():
    with pytest.raises(ValueError, match="increasing"):
        el.Trajectory([0.0, 0.0], [[1.0]])
    with pytest.raises(ValueError, match="finite"):
        el.Trajectory([0.0, 1.0], [[np.nan]])
    with pytest.raises(ValueError, match="one row per piece"):
        el.Trajectory([0.0, 1.0, 2.0], [[1.0]])


@pytest.mark.parametrize("degree", range(1, MAX_DEGREE + 1, 2))
def test_every_allowed_degree_arrives_within_1e_6(degree):
    """Up to degree 19 the float64 profile ends where it should (degree 41 used to end at -2 m)."""
    ref = el.rest_to_rest(1.0, 1.0, degree=degree, start=0.25)
    assert abs(ref.goal - 1.25) <= 1e-6
    s = np.linspace(0.0, 1.0, 1001)
    r = (degree - 1) // 2
    np.testing.assert_allclose(ref(s), 0.25 + betainc(r + 1, r + 1, s), rtol=0, atol=1e-6)


@pytest.mark.parametrize("duration", [1e-6, 1e6])
def test_duration_range_ends_are_accepted(duration):
    ref = el.rest_to_rest(0.55, duration)
    assert ref(duration) == pytest.approx(0.55)
    assert np.isfinite(ref(0.5 * duration, derivative=19))


def test_sample_times_refuse_more_than_the_budget():
    with pytest.raises(ValueError, match="30,000,000"):
        el.rest_to_rest(0.55, 1e5).sample_times(after=1.0, step=1e-4)


@pytest.mark.parametrize("trajectory", [
    el.rest_to_rest(0.55, 0.4),
    el.fbc(el.rest_to_rest(-0.3, 1.2, start=0.1), el.TESTBED),
    el.Trajectory([0.1, 0.25, 0.3, 0.7], [[0.0, 1.0, -2.0], [3.0, 0.5, 0.0], [1.0, -1.0, 4.0]]),
])
def test_scalar_evaluator_gives_the_array_evaluation(trajectory):
    """One time at a time (for ODE right-hand sides), equal to __call__ everywhere, breakpoints
    and the held ends included."""
    evaluate = trajectory.scalar_evaluator(3)
    t = np.concatenate([np.linspace(trajectory.start_time - 0.1, trajectory.duration + 0.1, 401),
                        trajectory.breakpoints])
    values = np.array([evaluate(float(x)) for x in t]).T
    for j in range(4):
        np.testing.assert_allclose(values[j], trajectory(t, j), rtol=1e-14, atol=0.0)
    with pytest.raises(ValueError, match="order"):
        trajectory.scalar_evaluator(-1)
    with pytest.raises(ValueError, match="t must be a time"):
        evaluate(float("nan"))
