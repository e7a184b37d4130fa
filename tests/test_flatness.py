"""Flatness-based designs: rest at arrival, and agreement with python-control's flatsys."""

import control as ct
import control.flatsys as fs
import numpy as np
import pytest
from hypothesis import given, settings

import elastolab as el
from strategies import loads, references


@settings(max_examples=30)
@given(load=loads(), ref=references())
def test_fbc_damping_brings_any_load_to_rest(load, ref):
    """FBC damping is exact for its own load: what is left after arrival is round-off.

    So the computed residual may not exceed the computation's floor
    (``residual_floor``, an upper bound on the round-off of y'' derived from the
    magnitudes the simulator sums), for any draw: no tolerance of our own.
    """
    u = el.design("fbc_damping", ref, load)
    assert el.residual_acceleration(u, plant=load) <= el.residual_floor(u, load)


@settings(max_examples=20)
@given(load=loads(), ref=references())
def test_fbc_is_exact_without_damping(load, ref):
    """Without damping FBC is exact (eq. 10): its residual is round-off, below the floor."""
    undamped = el.ElasticLoad(load.mass, load.stiffness, 0.0)
    u = el.fbc(ref, undamped)
    assert el.residual_acceleration(u, plant=undamped) <= el.residual_floor(u, undamped)


def test_the_draw_that_failed_ci_is_below_its_floor():
    """ElasticLoad(0.03125, 254, 0), degree 11, 1 m in 1 s once failed "<= 1e-6 x solid".

    Its residual (1.87e-9) is round-off: a slow move of a stiff load, where 1e-6
    of solid's small residual (1.43e-3) is below what float64 resolves.
    """
    load = el.ElasticLoad(mass=0.03125, stiffness=254.0, damping=0.0)
    ref = el.rest_to_rest(1.0, 1.0, degree=11)
    u = el.fbc(ref, load)
    residual, floor = el.residual_acceleration(u, load), el.residual_floor(u, load)
    assert residual <= floor < 1e-3 * el.residual_acceleration(ref, load)


def test_paper_numbers_at_the_testbed():
    load, ref = el.ElasticLoad(), el.rest_to_rest(0.55, 0.4)
    solid = el.residual_acceleration(ref, load)
    assert solid == pytest.approx(12.9, abs=0.05)
    assert el.reduction(el.residual_acceleration(el.fbc(ref, load), load), solid) == pytest.approx(0.99, abs=0.005)
    assert el.residual_acceleration(el.fbc_damping(ref, load), load) < 1e-9 * solid


def test_flat_output_of_degree_nine_reference_is_scaled_reference():
    load, ref = el.ElasticLoad(), el.rest_to_rest(0.55, 0.4)
    flat = el.flat_output_trajectory(ref, load)
    t = np.linspace(0, 0.4, 41)
    np.testing.assert_allclose(flat(t), load.mass / load.stiffness * ref(t), atol=1e-15)
    assert flat(0.4) == pytest.approx(load.mass / load.stiffness * 0.55)  # eq. (15)
    for j in range(1, 5):
        assert abs(flat(0.4, j)) < 1e-9 and abs(flat(0.0, j)) < 1e-12


def test_object_follows_eq9_output_and_tcp_arrives_with_it():
    """Simulated y equals (c/m) y_f + (d/m) y_f' (eq. 9); u(T) = y(T) = y_T (eq. 14)."""
    load, ref = el.ElasticLoad(damping=1.5), el.rest_to_rest(0.55, 0.4)
    flat = el.flat_output_trajectory(ref, load)
    u = el.tcp_from_flat_output(flat, load)
    t = np.linspace(0, 1.0, 201)
    response = el.simulate(u, load, t)
    np.testing.assert_allclose(response.position, el.object_from_flat_output(flat, load)(t), atol=1e-12)
    assert u(0.4) == pytest.approx(0.55) and response.position[-1] == pytest.approx(0.55)


def _flatsys(load):
    return fs.LinearFlatSystem(ct.tf2ss(load.transfer_function()))


@pytest.mark.parametrize("mass, damping", [(0.281, 0.135), (0.098, 0.135), (0.45, 2.0)])
def test_approach_two_matches_flatsys_point_to_point(mass, damping):
    """With 6 basis functions the rest-to-rest problem has one solution: both must find it."""
    load, T = el.ElasticLoad(mass=mass, damping=damping), 0.4
    sys = _flatsys(load)
    ss = ct.tf2ss(load.transfer_function())
    x_goal = np.linalg.solve(ss.A, -ss.B * 0.55).ravel()  # equilibrium with u = y = 0.55
    traj = fs.point_to_point(sys, T, [0.0, 0.0], 0.0, x_goal, 0.55, basis=fs.PolyFamily(6, T))
    t = np.linspace(0.0, T, 41)
    _, u_flatsys = traj.eval(t)
    ours = el.fbc_damping(el.rest_to_rest(0.55, T), load, degree=5)
    np.testing.assert_allclose(ours(t), u_flatsys[0], atol=1e-9)


def test_degree_nine_input_matches_flatsys_reverse_map():
    """psi_u of eq. (1): flatsys' reverse map of our flat flag gives our TCP input."""
    load = el.ElasticLoad()
    flat = el.flat_output_trajectory(el.rest_to_rest(0.55, 0.4), load)
    u = el.fbc_damping(el.rest_to_rest(0.55, 0.4), load)
    sys = _flatsys(load)
    for t in np.linspace(0.0, 0.4, 9):
        _, u_rev = sys.reverse([flat.derivatives(t, 2)], None)
        assert u_rev[0] == pytest.approx(float(u(t)), abs=1e-9)


def test_fbc_designed_for_wrong_mass_leaves_swing():
    ref = el.rest_to_rest(0.55, 0.4)
    u = el.design("fbc", ref, el.ElasticLoad())
    light = el.ElasticLoad(mass=0.098)
    assert el.residual_acceleration(u, light) > el.residual_acceleration(ref, light)  # paper: solid wins at 98 g
