"""The exercise checker: right answers pass, slips are named, expected values are true."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import elastolab as el
from elastolab.course import EXERCISES, check
from elastolab.course.exercises import Exercise
from elastolab.evaluation.analysis import fbc_break_even_mass

from break_even import assert_breaks_even


@pytest.mark.parametrize("key", sorted(EXERCISES))
def test_the_computed_answer_is_right_and_a_far_one_is_wrong(key):
    item = EXERCISES[key]
    expected = item.expected()
    assert check(key, expected).correct
    assert check(key, expected + 0.9 * item.tolerance(expected)).correct
    wrong = check(key, expected + 3.0 * item.tolerance(expected) + 1e-9)
    assert not wrong and "Not quite" in wrong.message


def test_natural_frequency_matches_the_closed_form():
    assert EXERCISES["1.1"].expected() == pytest.approx(math.sqrt(702.0 / 0.281) / (2 * math.pi), rel=1e-12)


def _residual_by_integration(u, load, window=1.0):
    """Independent oracle: eq. 7 integrated with DOP853, max |y''| on a dense grid after T."""
    m, c, d = load.mass, load.stiffness, load.damping
    T = u.duration

    def rhs(t, x):
        return [x[1], (d * (u(t, derivative=1) - x[1]) + c * (u(t) - x[0])) / m]

    t = np.linspace(T, T + window, 8001)
    sol = solve_ivp(rhs, (0.0, T + window), [0.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t)
    y, v = sol.y
    acceleration = (d * (u(t, derivative=1) - v) + c * (u(t) - y)) / m
    return np.max(np.abs(acceleration))


def test_solid_residual_matches_an_integrated_oracle():
    u = el.design("solid", el.rest_to_rest(0.55, 0.6), el.TESTBED)
    assert EXERCISES["1.2"].expected() == pytest.approx(_residual_by_integration(u, el.TESTBED), rel=1e-3)


def test_fbc_reduction_is_the_published_99_percent_order():
    assert 0.95 < EXERCISES["2.1"].expected() < 1.0


def test_break_even_mass_is_where_the_residuals_cross():
    mass = fbc_break_even_mass()
    assert_breaks_even("fbc", mass, rel=1e-6, samples=97)


@pytest.mark.parametrize(
    "key, factor, words",
    [
        ("1.1", 2 * math.pi, "rad/s"),
        ("2.1", 100.0, "percentage"),
        ("2.2", 1000.0, "g instead of kg"),
        ("1.2", -1.0, "wrong sign"),
    ],
)
def test_a_typical_slip_is_named(key, factor, words):
    feedback = check(key, factor * EXERCISES[key].expected())
    assert not feedback.correct
    assert words in feedback.message


def test_wrong_answer_says_how_far_and_gives_the_hint():
    feedback = check("1.1", 1.5 * EXERCISES["1.1"].expected())
    assert "50% too high" in feedback.message
    assert "Hint:" in feedback.message


def test_feedback_shows_in_a_notebook():
    feedback = check("1.1", EXERCISES["1.1"].expected())
    assert feedback._repr_markdown_().startswith("**\N{HEAVY CHECK MARK} Exercise 1.1.**")
    assert repr(feedback).startswith("\N{HEAVY CHECK MARK} Right")


def test_no_answer_yet_gives_no_verdict():
    assert check("1.1", None) is None


@pytest.mark.parametrize("chapter", ["1", "2", "3", "4", "5", "6"])
def test_every_chapter_has_exercises(chapter):
    assert any(name.startswith(chapter + ".") for name in EXERCISES)


def test_an_exercise_is_one_entry_with_a_solver():
    item = Exercise("9.1", "the stiffness of the testbed", "N/m", solve=lambda: el.TESTBED.stiffness)
    assert item.check(702.0).correct
    assert not item.check(700.0 * 0.9).correct


@pytest.mark.parametrize(
    "key, answer, words",
    [
        ("0.0", 1.0, "key must be one of"),
        ("1.1", float("nan"), "answer must be a finite number"),
        ("1.1", "fast", "answer must be a finite number"),
    ],
)
def test_bad_input_names_the_parameter(key, answer, words):
    with pytest.raises(ValueError, match=words):
        check(key, answer)
