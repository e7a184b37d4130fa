"""Chapter 5's extensions: the stiffening spring and the shortest motion time."""

import numpy as np
import pytest

import elastolab as el
from elastolab.model.trajectory import rest_to_rest_shape
from elastolab.evaluation.cycle_time import shortest_motion_time
from elastolab.designs.stiffening import InverseSpringProfile, StiffeningLoad, residual_stiffening, simulate_stiffening

REF = el.rest_to_rest(0.55, 0.4)


def test_linear_limit_equals_exact_simulator():
    plant = StiffeningLoad(el.TESTBED, cubic=0.0)
    t = np.linspace(0.0, 1.0, 501)
    y, _, acceleration = simulate_stiffening(REF, plant, t)
    exact = el.simulate(REF, el.TESTBED, t)
    assert np.max(np.abs(y - exact.position)) < 1e-8
    assert np.max(np.abs(acceleration - exact.acceleration)) < 1e-6 * np.max(np.abs(exact.acceleration))


@pytest.mark.parametrize("cubic", [0.0, 1e5, 3e6])
def test_deflection_inverts_spring_force(cubic):
    spring = StiffeningLoad(el.TESTBED, cubic)
    force = np.linspace(-30.0, 30.0, 61)
    np.testing.assert_allclose(spring.spring_force(spring.deflection_for_force(force)), force, atol=1e-12)


def test_inverse_spring_profile_is_fbc_without_cubic_term_and_exact_with_it():
    linear = StiffeningLoad(el.ElasticLoad(damping=0.0), cubic=0.0)
    t = np.linspace(0.0, 0.4, 41)
    np.testing.assert_allclose(InverseSpringProfile(REF, linear)(t), el.fbc(REF, el.TESTBED)(t), atol=1e-14)
    stiff = StiffeningLoad(el.ElasticLoad(damping=0.0), cubic=1e6)
    u = InverseSpringProfile(REF, stiff)
    h = 1e-6
    np.testing.assert_allclose(u(0.13, 1), (u(0.13 + h) - u(0.13 - h)) / (2 * h), rtol=1e-6)
    one_at_a_time = np.array([u.scalar_evaluator(1)(float(x)) for x in t]).T  # the ODE's view
    np.testing.assert_allclose(one_at_a_time, [u(t), u(t, 1)], rtol=1e-14, atol=1e-16)
    solid = residual_stiffening(REF, stiff)
    assert residual_stiffening(u, stiff) < 1e-6 * solid  # flatness survives the nonlinearity
    # the linear design does not: it is tuned to the wrong spring
    assert residual_stiffening(el.fbc(REF, el.ElasticLoad(damping=0.0)), stiff) > 0.1 * solid


def test_bad_cubic():
    with pytest.raises(ValueError, match="cubic"):
        StiffeningLoad(el.TESTBED, cubic=-1.0)


def test_bad_profile_and_order():
    plant = StiffeningLoad(el.TESTBED, cubic=1e6)
    with pytest.raises(ValueError, match="u must be a Trajectory"):
        simulate_stiffening(lambda t, derivative=0: 0.0 * t, plant, np.linspace(0.0, 0.1, 3))
    with pytest.raises(ValueError, match="order"):
        InverseSpringProfile(REF, plant).scalar_evaluator(2)


@pytest.mark.parametrize("method, tolerance", [("solid", 0.5), ("fbc", 0.2)])
def test_shortest_motion_time_is_where_the_residual_meets_the_tolerance(method, tolerance):
    T = shortest_motion_time(method, tolerance)
    residual = el.residual_acceleration(el.design(method, el.rest_to_rest(0.55, T), el.TESTBED), el.TESTBED)
    assert residual == pytest.approx(tolerance, rel=1e-6)
    for slower in (T + 0.01, T + 0.2):
        u = el.design(method, el.rest_to_rest(0.55, slower), el.TESTBED)
        assert el.residual_acceleration(u, el.TESTBED) <= tolerance


def test_fbc_moves_faster_than_solid_and_bad_tolerance():
    assert shortest_motion_time("fbc", 0.5) < 0.5 * shortest_motion_time("solid", 0.5)
    with pytest.raises(ValueError, match="tolerance"):
        shortest_motion_time("solid", 0.0)


# ---- cycle time under TCP limits ----------------------------------------------------------------

from elastolab.evaluation.cycle_time import PAPER_MOVE_LIMITS, TcpLimits, cycle_times, paper_move_limits, peak  # noqa: E402
from elastolab.presentation.tables import cycle_time_table  # noqa: E402

LIMITED = ["solid", "fbc", "fbc_damping", "zv", "zvd", "zv_equal_time", "zvd_equal_time", "ei"]


def test_limits_are_the_paper_moves_peaks_in_closed_form():
    """beta'(1/2) = 630/256 for degree 9; max |beta''| at the root of beta''' found by dense sampling."""
    limits = paper_move_limits()
    assert limits.velocity == pytest.approx(0.55 / 0.4 * 630 / 256, rel=1e-13)
    s = np.linspace(0.0, 1.0, 2_000_001)
    beta2 = np.polynomial.polynomial.polyval(s, np.polynomial.polynomial.polyder(rest_to_rest_shape(9), 2))
    assert limits.acceleration == pytest.approx(0.55 / 0.4**2 * np.abs(beta2).max(), rel=1e-10)
    assert 32.0 < limits.acceleration < 32.5 and "assumed" in limits.source


@pytest.mark.parametrize("method", ["solid", "fbc_damping", "zvd", "ei_equal_time", "fbc_robust"])
@pytest.mark.parametrize("derivative", [1, 2, 3])
def test_peak_is_the_maximum_of_dense_samples(method, derivative):
    u = el.design(method, el.rest_to_rest(0.55, 0.45), el.TESTBED)
    t = np.linspace(u.start_time, u.duration, 400_001)
    dense = np.abs(u(t, derivative)).max()
    assert dense <= peak(u, derivative) * (1 + 1e-12)
    assert peak(u, derivative) == pytest.approx(dense, rel=1e-6)


@pytest.fixture(scope="module")
def limited_table():
    """The cycle-time table under the assumed limits, one row per method (computed once)."""
    return {row[0]: row for row in cycle_time_table(cycle_times(LIMITED, limits=PAPER_MOVE_LIMITS)).rows}


@pytest.mark.parametrize("method", LIMITED)
def test_shortest_motion_time_respects_the_limits(method, limited_table):
    T = float(limited_table[method][1])
    T = T + 0.0005  # the table rounds T to 1 ms
    for slower in (T, T + 0.003, T + 0.1, T + 0.5):
        u = el.design(method, el.rest_to_rest(0.55, slower), el.TESTBED)
        assert peak(u, 2) <= PAPER_MOVE_LIMITS.acceleration * (1 + 1e-6)
        assert peak(u, 1) <= PAPER_MOVE_LIMITS.velocity * (1 + 1e-6)
        assert el.residual_acceleration(u, el.TESTBED) <= 0.5 * (1 + 1e-6)
    faster = el.design(method, el.rest_to_rest(0.55, T - 0.004), el.TESTBED)
    violated = [peak(faster, 2) / PAPER_MOVE_LIMITS.acceleration, peak(faster, 1) / PAPER_MOVE_LIMITS.velocity,
                el.residual_acceleration(faster, el.TESTBED) / 0.5]
    assert max(violated) > 1.0  # the shortest time is tight


def test_limits_make_a_real_trade_off(limited_table):
    """Without limits FBC damping 'moves 0.55 m in 5 ms'; with them it is velocity-bound near
    0.36 s, ahead of the shapers, which spend their own length on top."""
    assert shortest_motion_time("fbc_damping", 0.5) == pytest.approx(0.005)
    assert shortest_motion_time("fbc_damping", 0.5, limits=PAPER_MOVE_LIMITS) == pytest.approx(
        float(limited_table["fbc_damping"][1]), abs=6e-4)
    table = limited_table
    ends = {m: float(row[2]) for m, row in table.items()}
    assert 0.3 < ends["fbc_damping"] < ends["zv"] < ends["solid"]
    assert table["solid"][3] == "residual" and table["fbc_damping"][3] in ("velocity", "acceleration")
    assert ends["zvd_equal_time"] == pytest.approx(ends["zvd"], abs=2e-3)  # the same move, named two ways
    for row in table.values():
        assert float(row[4]) <= PAPER_MOVE_LIMITS.acceleration + 0.05
        assert float(row[5]) <= PAPER_MOVE_LIMITS.velocity + 0.005
    assert table["fbc_damping"][6] == "at round-off floor"


@pytest.mark.parametrize("kwargs, match", [({"acceleration": 0.0, "velocity": 1.0}, "acceleration"),
                                            ({"acceleration": 1.0, "velocity": -1.0}, "velocity"),
                                            ({"acceleration": float("nan"), "velocity": 1.0}, "acceleration")])
def test_bad_limits(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TcpLimits(**kwargs)
    with pytest.raises(ValueError, match="limits"):
        shortest_motion_time("fbc", 0.5, limits=(30.0, 3.0))


def test_a_design_that_cannot_be_evaluated_at_a_short_time_only_rules_that_time_out():
    # fbc_robust at a few ms cannot be evaluated in float64; the batch once failed as a whole and
    # the search reported "tolerance not reached" although slower times meet it
    fastest = shortest_motion_time("fbc_robust", 0.5, slowest=0.6, step=0.02)
    assert 0.0 < fastest < 0.4
    u = el.design("fbc_robust", el.rest_to_rest(0.55, 0.4), el.TESTBED)
    assert el.residual_acceleration(u, el.TESTBED) <= 0.5
