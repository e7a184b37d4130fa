"""Chapter 5's exercises and figure: closed forms behind the answers, the convolution checker."""

import math

import numpy as np
import pytest

import elastolab as el
from elastolab.course import EXERCISES, check
from elastolab.course.chapter5 import DAMPED_LOAD, check_shaper
from elastolab.evaluation.identification import identify
from elastolab.evaluation.testbed import VIRTUAL_TESTBED
from elastolab.presentation.robustness_figures import figure_free_oscillation


def test_zv_amplitude_is_the_closed_form_with_damping():
    zeta = DAMPED_LOAD.damping / (2 * math.sqrt(DAMPED_LOAD.stiffness * DAMPED_LOAD.mass))
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    assert EXERCISES["5.1"].expected() == pytest.approx(k / (1 + k), rel=1e-12)
    assert not check("5.1", 0.5)  # neglecting the damping is a slip the tolerance catches


def test_zvd_vibration_at_ten_percent_is_near_the_undamped_cos_squared():
    undamped = math.cos(0.55 * math.pi) ** 2
    assert check("5.3", undamped)  # the hint's closed form is accepted
    assert EXERCISES["5.3"].expected() == pytest.approx(undamped, rel=0.03)


def test_identification_error_for_85_percent_is_the_law():
    assert EXERCISES["5.4"].expected() == pytest.approx(0.15 / 0.85, rel=1e-6)


def _right(reference, amplitudes, times, t):
    return sum(a * reference(t - ti) for a, ti in zip(amplitudes, times))


def test_checker_accepts_the_convolution():
    feedback = check_shaper(_right)
    assert feedback and feedback.key == "5.2"


@pytest.mark.parametrize("stub", [lambda r, a, ts, t: None,
                                  lambda r, a, ts, t: (_ for _ in ()).throw(NotImplementedError)])
def test_checker_is_silent_on_a_stub(stub):
    assert check_shaper(stub) is None


@pytest.mark.parametrize("wrong, words", [
    (lambda r, a, ts, t: sum(x * r(t + ti) for x, ti in zip(a, ts)), "delayed"),
    (lambda r, a, ts, t: sum(r(t - ti) for ti in ts), "weighted"),
    (lambda r, a, ts, t: r(t), "Not quite"),
    (lambda r, a, ts, t: _right(r, a, ts, t)[:-1], "shape"),
])
def test_checker_names_the_slip(wrong, words):
    feedback = check_shaper(wrong)
    assert not feedback and words in feedback.message


def test_checker_refuses_a_non_function():
    with pytest.raises(ValueError, match="shape_function"):
        check_shaper(3.0)


def test_free_oscillation_figure_builds():
    record = VIRTUAL_TESTBED.free_oscillation(seed=1)
    fit = identify(record.t, record.acceleration, mass=record.mass)
    peaks = np.flatnonzero((record.acceleration[1:-1] > record.acceleration[:-2])
                           & (record.acceleration[1:-1] > record.acceleration[2:])
                           & (record.acceleration[1:-1] > 1.0)) + 1
    figure = figure_free_oscillation(record, fit, peaks[::1])
    assert len(figure.axes) == 2
    with pytest.raises(ValueError, match="peaks"):
        figure_free_oscillation(record, fit, [3])


def test_coarse_cycle_time_grid_agrees_with_the_default():
    """The chapter scans motion times 20 ms apart up to 1 s; the package's default is 5 ms up to 2 s."""
    from elastolab.evaluation.cycle_time import PAPER_MOVE_LIMITS, shortest_motion_time
    for method in ("solid", "zvd"):
        coarse = shortest_motion_time(method, 0.5, limits=PAPER_MOVE_LIMITS, step=0.02, slowest=1.0)
        fine = shortest_motion_time(method, 0.5, limits=PAPER_MOVE_LIMITS)
        assert coarse == pytest.approx(fine, abs=1e-6)


def test_sensitivity_figure_draws_the_tolerance():
    from elastolab.evaluation.robustness import sensitivity
    from elastolab.presentation.robustness_figures import figure_sensitivity
    figure = figure_sensitivity(sensitivity(("solid", "zvd"), errors=[-0.1, 0.0, 0.1]), tolerance=0.5)
    assert any("tolerance 0.5" in t.get_text() for t in figure.axes[0].texts)
