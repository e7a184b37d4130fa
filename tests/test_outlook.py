"""Chapter 5's extensions: the stiffening spring and the shortest motion time."""

import numpy as np
import pytest

import elastolab as el
from elastolab.evaluation.analysis import shortest_motion_time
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
    solid = residual_stiffening(REF, stiff)
    assert residual_stiffening(u, stiff) < 1e-6 * solid  # flatness survives the nonlinearity
    # the linear design does not: it is tuned to the wrong spring
    assert residual_stiffening(el.fbc(REF, el.ElasticLoad(damping=0.0)), stiff) > 0.1 * solid


def test_bad_cubic():
    with pytest.raises(ValueError, match="cubic"):
        StiffeningLoad(el.TESTBED, cubic=-1.0)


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
