"""Chapter 1: its exercises' answers, the free-swing checker and its figures."""

import math

import numpy as np
import pytest
from matplotlib.figure import Figure

import elastolab as el
from elastolab.course import EXERCISES, check
from elastolab.course.chapter1 import FREE_SWING_CASES, check_free_swing, decay_ratio
from elastolab.presentation import model_figures as figures

M, C, D = el.TESTBED.mass, el.TESTBED.stiffness, el.TESTBED.damping
OMEGA = math.sqrt(C / M)
ZETA = D / (2 * math.sqrt(C * M))
OMEGA_D = OMEGA * math.sqrt(1 - ZETA**2)


def _free_swing(w0, w0_dot, t, omega_d=OMEGA_D):
    return np.exp(-ZETA * OMEGA * t) * (w0 * np.cos(omega_d * t)
                                        + (w0_dot + ZETA * OMEGA * w0) / omega_d * np.sin(omega_d * t))


def test_decay_ratio_is_the_ratio_of_successive_simulated_peaks():
    """Independent of the formula: the peaks of the simulated swing after the solid 0.4 s move."""
    move = el.rest_to_rest(0.55, 0.4)
    t = np.linspace(0.4, 1.4, 400_001)
    w = el.simulate(move, el.TESTBED, t).deflection
    inner = (w[1:-1] > w[:-2]) & (w[1:-1] >= w[2:])
    peaks = w[1:-1][inner]
    ratios = peaks[1:] / peaks[:-1]
    assert ratios.size >= 5
    assert np.allclose(ratios, decay_ratio(), rtol=2e-5)
    assert EXERCISES["1.3"].expected() == decay_ratio()


def test_decay_ratio_answers_and_slips():
    expected = EXERCISES["1.3"].expected()
    assert check("1.3", expected)
    assert check("1.3", math.exp(-2 * math.pi * 0.0048))  # the rounded zeta, no sqrt(1 - zeta^2): fine
    assert not check("1.3", math.exp(-math.pi * ZETA))  # half a period
    assert not check("1.3", 1.0)  # no damping


def test_the_exact_free_swing_passes():
    feedback = check_free_swing(_free_swing)
    assert feedback and feedback.key == "1.4" and "Right" in feedback.message


def test_an_unfinished_function_is_silent():
    def stub(w0, w0_dot, t):
        raise NotImplementedError

    assert check_free_swing(stub) is None
    assert check_free_swing(lambda w0, w0_dot, t: None) is None


@pytest.mark.parametrize(
    "function, words",
    [
        (lambda w0, w0_dot, t: _free_swing(w0, w0_dot, t, omega_d=OMEGA), "drifts away"),
        (lambda w0, w0_dot, t: -_free_swing(w0, w0_dot, t), "wrong sign"),
        (lambda w0, w0_dot, t: 0.0 * t, "should return w0"),
        (lambda w0, w0_dot, t: w0 * np.cos(OMEGA * t) + w0_dot / OMEGA * np.sin(OMEGA * t), "Hint"),
        (lambda w0, w0_dot, t: t[:3], "shape"),
        (lambda w0, w0_dot, t: 1 / 0, "ZeroDivisionError"),
        (lambda w0, w0_dot, t: np.nan * t, "NaN"),
    ],
)
def test_a_wrong_free_swing_is_refused_with_a_reason(function, words):
    feedback = check_free_swing(function)
    assert feedback is not None and not feedback
    assert words in feedback.message


def test_free_swing_cases_include_the_paper_move():
    assert 0.4 in FREE_SWING_CASES


def test_gain_and_phase_match_python_control():
    control = pytest.importorskip("control")
    f = np.logspace(-1, 2, 50)
    gain, phase = figures.gain_and_phase(el.TESTBED, f)
    reference = control.frequency_response(el.TESTBED.transfer_function(), 2 * np.pi * f)
    assert np.allclose(gain, 20 * np.log10(np.abs(reference.complex).ravel()), atol=1e-9)
    assert np.allclose(phase, np.degrees(np.unwrap(np.angle(reference.complex).ravel())), atol=1e-6)


def test_bode_plot_is_in_db_over_a_log_frequency_axis():
    figure = figures.frequency_response(el.TESTBED)
    top, bottom = figure.axes
    assert top.get_xscale() == "log" and "dB" in top.get_ylabel()
    peak = max(np.max(line.get_ydata()) for line in top.get_lines())
    assert peak == pytest.approx(20 * math.log10(math.sqrt(1 + (2 * ZETA) ** 2) / (2 * ZETA)), abs=0.01)
    dashed = [line for line in top.get_lines() if line.get_linestyle() == "--"]
    assert dashed and dashed[0].get_xdata()[0] == pytest.approx(el.TESTBED.natural_frequency_hz)


def test_free_body_diagram_shows_the_forces_typeset():
    figure = figures.free_body_diagram()
    assert isinstance(figure, Figure)
    texts = [t.get_text() for t in figure.axes[0].texts]
    for label in ("$c\\,(y-u)$", "$d\\,(\\dot y-\\dot u)$", "$u(t)$", "$y(t)$", "$m$"):
        assert label in texts
    figure.canvas.draw()  # the mathtext parses
    assert all(key in figures.ALT_TEXT for key in ("free_body_diagram", "frequency_response",
                                                    "sensor_signals", "residual_over_duration"))


def test_sensor_signals_marks_the_residual_of_the_package():
    move = el.rest_to_rest(0.55, 0.4)
    figure = figures.sensor_signals(move, el.TESTBED)
    marked = [t.get_text() for t in figure.axes[1].texts]
    residual = el.residual_acceleration(move, el.TESTBED)
    assert any(f"{residual:.1f} m/s²" in text for text in marked)


def test_residual_over_duration_labels_its_marks():
    durations = np.linspace(0.3, 0.5, 21)
    residuals = el.residual_acceleration([el.rest_to_rest(0.55, T) for T in durations], el.TESTBED)
    figure = figures.residual_over_duration(durations, {"solid": residuals}, marks=[(0.4, residuals[10], "0.4 s")])
    assert figure.axes[0].get_yscale() == "log"
    assert "0.4 s" in [t.get_text() for t in figure.axes[0].texts]
