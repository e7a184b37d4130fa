"""The exact simulator against independent references (scipy's DOP853 and lsim)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import numpy.polynomial.polynomial as P
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal
from scipy.integrate import solve_ivp

import elastolab as el
from elastolab.model.polynomials import derivative_coefficients
from strategies import loads, references


def dop853_reference(u, load, t):
    """Integrate eq. (7) with DOP853 (rtol 1e-12) in the deflection e = y - u.

    m e'' + d e' + c e = -m u'', and y'' = -(d e' + c e) / m: the acceleration
    comes from the deflection itself, not from the difference of two nearly
    equal positions (which multiplies their error by c/m).  u is a one-piece
    Trajectory, re-expressed here as a power series in t (independent of
    elastolab's own evaluation) and held after T; the motion and the hold are
    integrated one after the other, so that neither meets the kink of u at T
    inside a step (where e' jumps by u'(T-), y' being continuous).  ``t`` must
    be sorted and start at >= 0.
    """
    m, c, d = load.mass, load.stiffness, load.damping
    T = u.duration
    coef = np.polynomial.Polynomial(u.coefficients[0], domain=[0.0, T], window=[0.0, 1.0]).convert().coef
    dcoef = P.polyder(coef)
    ddcoef = P.polyder(coef, 2)
    goal = P.polyval(T, coef)

    def moving(time, e):
        return [e[1], -P.polyval(time, ddcoef) - (d * e[1] + c * e[0]) / m]

    def holding(_, e):
        return [e[1], -(d * e[1] + c * e[0]) / m]

    inside = t < T
    options = dict(method="DOP853", rtol=1e-12, atol=1e-15)
    first = solve_ivp(moving, (0.0, T), [0.0, -P.polyval(0.0, dcoef)], t_eval=np.append(t[inside], T),
                      max_step=T / 20, **options)
    e_T, de_T = first.y[:, -1]  # y' is continuous at T, u' drops to 0: e' = y' - u' jumps
    second = solve_ivp(holding, (T, t[-1]), [e_T, de_T + P.polyval(T, dcoef)], t_eval=t[~inside], **options)
    e, de = np.concatenate([first.y[:, :-1], second.y], axis=1)
    y = np.where(inside, P.polyval(t, coef), goal) + e
    dy = np.where(inside, P.polyval(t, dcoef), 0.0) + de
    return y, dy, -(d * de + c * e) / m


def assert_close(ours, reference, rel):
    scale = np.max(np.abs(reference))
    assert np.max(np.abs(ours - reference)) <= rel * scale


@settings(max_examples=25)
@given(load=loads(), ref=references(), design=st.sampled_from(["solid", "fbc", "fbc_damping"]))
def test_agrees_with_dop853(load, ref, design):
    u = el.design(design, ref, el.ElasticLoad())
    t = np.linspace(0.0, u.duration + 0.3, 1001)
    ours = el.simulate(u, load, t)
    y, dy, ddy = dop853_reference(u, load, t)
    assert_close(ours.position, y, 1e-6)
    assert_close(ours.velocity, dy, 1e-6)
    assert_close(ours.acceleration, ddy, 1e-6)
    # u and u'' are polynomials evaluated two ways (powers here, Horner in Trajectory): each carries
    # at most 2 (n + 1) eps sum |c_k| / h^j (Horner's bound), whatever the draw.
    for ours_j, j in ((ours.tcp_position, 0), (ours.tcp_acceleration, 2)):
        c = derivative_coefficients(u.coefficients[0], j) / u.duration**j
        bound = 4 * (u.degree + 1) * np.finfo(float).eps * np.sum(np.abs(c))
        assert np.max(np.abs(ours_j - u(t, j))) <= bound


@pytest.mark.parametrize("mass", [0.098, 0.281, 0.45])
def test_agrees_with_lsim(mass):
    load = el.ElasticLoad(mass=mass)
    ref = el.rest_to_rest(0.55, 0.4)
    t = np.arange(0.0, 1.4, 1e-4)
    _, y, _ = signal.lsim((load.transfer_function().num[0][0], load.transfer_function().den[0][0]), ref(t), t)
    assert_close(el.simulate(ref, load, t).position, y, 1e-6)


def test_step_profile_with_jumps_matches_piecewise_integration():
    """Held actions make u jump: d*u' is an impulse, y' jumps by d*du/m; state stays exact."""
    rng = np.random.default_rng(0)
    load = el.ElasticLoad(damping=3.0)  # strong damping makes the impulse visible
    breakpoints = np.linspace(0.0, 0.3, 7)
    levels = rng.uniform(-0.03, 0.03, size=6)
    u = el.Trajectory(breakpoints, levels[:, None])
    t_end = 0.3 + 0.4
    m, c, d = load.mass, load.stiffness, load.damping
    x = np.array([levels[0], 0.0])  # at rest, in equilibrium with u(0)
    times, ys = [], []
    edges = list(breakpoints) + [t_end]
    values = list(levels) + [levels[-1]]
    for k in range(len(edges) - 1):
        if k > 0:
            x[1] += d * (values[k] - values[k - 1]) / m  # impulse of d * u'
        uk = values[k]
        te = np.linspace(edges[k], edges[k + 1], 50)
        sol = solve_ivp(lambda _, z: [z[1], (-d * z[1] + c * (uk - z[0])) / m], (te[0], te[-1]), x,
                        method="DOP853", rtol=1e-12, atol=1e-15, t_eval=te)
        times.append(te[1:-1])
        ys.append(sol.y[0][1:-1])
        x = sol.y[:, -1].copy()
    t, y = np.concatenate(times), np.concatenate(ys)
    assert_close(el.simulate(u, load, t).position, y, 1e-8)


def test_batched_equals_one_by_one():
    refs = [el.rest_to_rest(0.55, T) for T in (0.3, 0.4, 0.7)]
    plants = [el.ElasticLoad(mass=m) for m in (0.098, 0.281, 0.45)]
    designs = [el.design("fbc", r, el.ElasticLoad()) for r in refs]
    t = np.linspace(0.0, 1.5, 301)
    batch = el.simulate(designs, plants, t)
    assert batch.acceleration.shape == (3, 301)
    for i, (u, p) in enumerate(zip(designs, plants)):
        single = el.simulate(u, p, t)
        np.testing.assert_allclose(batch.acceleration[i], single.acceleration, rtol=0, atol=1e-9)
    many_loads = el.simulate(refs[1], plants, t)  # one trajectory, many loads
    np.testing.assert_allclose(many_loads.position[1], el.simulate(refs[1], plants[1], t).position)


def test_starts_at_rest_and_settles_at_goal():
    ref = el.rest_to_rest(0.55, 0.4, start=0.1)
    r = el.simulate(ref, el.ElasticLoad(damping=2.0), [-0.5, 0.0, 30.0])
    assert r.position.tolist() == pytest.approx([0.1, 0.1, 0.65])
    assert r.velocity.tolist() == pytest.approx([0.0, 0.0, 0.0], abs=1e-9)


def test_free_oscillation_after_arrival_is_the_closed_form():
    """After T the input holds: y'' is a damped sinusoid at omega_d decaying with zeta*omega_n."""
    load = el.ElasticLoad()
    ref = el.rest_to_rest(0.55, 0.4)
    wn, zeta = load.natural_frequency, load.damping_ratio
    wd = wn * np.sqrt(1 - zeta**2)
    t = 0.4 + np.array([0.0, np.pi / wd, 2 * np.pi / wd])
    r = el.simulate(ref, load, t)
    e = r.position - 0.55
    assert e[2] / e[0] == pytest.approx(np.exp(-zeta * wn * 2 * np.pi / wd), rel=1e-9)
    assert e[1] / e[0] == pytest.approx(-np.exp(-zeta * wn * np.pi / wd), rel=1e-9)


def test_mismatched_batch_sizes_are_refused():
    ref = el.rest_to_rest(0.55, 0.4)
    with pytest.raises(ValueError, match="trajectories"):
        el.ExactSolution([ref, ref], [el.ElasticLoad()] * 3)


def step_trajectory(height=1.0):
    """u = 0 before t = 0 and ``height`` from t = 0 on (a jump at the second breakpoint)."""
    return el.Trajectory([-1.0, 0.0, 1.0], [[0.0], [height]])


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.999999, 1.0, 1.000001, 3.0, 100.0])
def test_step_response_matches_scipy_for_every_damping_regime(zeta):
    """Under-, critically and over-damped: y after a step in u equals scipy.signal.step of eq. (7)."""
    m, c = 0.281, 702.0
    load = el.ElasticLoad(m, c, 2.0 * zeta * np.sqrt(c * m))
    t = np.linspace(0.0, 1.0, 2001)  # scipy's step starts at t[0]
    g = load.transfer_function()
    _, y_ref = signal.step((g.num[0][0], g.den[0][0]), T=t)
    response = el.simulate(step_trajectory(), load, t)
    assert_close(response.position, y_ref, 1e-9)
    _, dy_ref = signal.impulse((g.num[0][0], g.den[0][0]), T=t)  # y' of a step = impulse response
    assert_close(response.velocity[1:], dy_ref[1:], 1e-9)


@pytest.mark.parametrize("design", ["solid", "fbc", "fbc_damping"])
@pytest.mark.parametrize("load", [el.ElasticLoad(), el.ElasticLoad(0.05, 3000.0, 0.0), el.ElasticLoad(2.0, 100.0, 1.0)])
def test_even_grid_evaluation_equals_sample_by_sample(design, load):
    """The block-split evaluation on an even grid equals evaluating every sample on its own."""
    u = el.design(design, el.rest_to_rest(0.55, 0.4), el.TESTBED)
    even = np.linspace(-0.2, 2.0, 8801)
    jittered = even + np.where(np.arange(even.size) % 2, 1e-9, 0.0)  # not even: sample by sample
    a, b = el.simulate(u, load, even), el.simulate(u, load, jittered)
    for name in ("tcp_position", "tcp_acceleration", "position", "velocity", "acceleration"):
        ours, direct = getattr(a, name), getattr(b, name)
        slope = np.max(np.abs(np.gradient(direct, even)))  # 1e-9 s of jitter moves values by this much
        assert np.max(np.abs(ours - direct)) <= 1e-12 * np.max(np.abs(direct)) + 2e-9 * slope


def test_unsorted_and_per_row_times():
    u = [el.design(m, el.rest_to_rest(0.55, 0.4), el.TESTBED) for m in ("solid", "fbc")]
    t = np.linspace(0.0, 1.5, 1001)
    sorted_ = el.simulate(u, el.TESTBED, t)
    order = np.random.default_rng(1).permutation(t.size)
    shuffled = el.simulate(u, el.TESTBED, t[order])
    assert_close(shuffled.acceleration, sorted_.acceleration[:, order], 1e-12)  # even grid vs samples
    per_row = el.simulate(u, el.TESTBED, np.stack([t, t[::-1]]))
    np.testing.assert_allclose(per_row.position[1], sorted_.position[1][::-1], rtol=0, atol=1e-12)
    assert per_row.t.shape == (2, t.size)


def test_short_high_degree_piece_uses_the_augmented_exponential():
    """A 5 ms move of degree 9 is ill-conditioned for the polynomial particular solution."""
    load = el.ElasticLoad(damping=2.0)
    u = el.rest_to_rest(0.01, 0.005)
    solution = el.ExactSolution(u, load)
    assert solution._ill.any()  # the path under test
    t = np.linspace(0.0, 0.05, 501)
    ours = solution(t)
    y, dy, ddy = dop853_reference(u, load, t)
    assert_close(ours.position, y, 1e-9)
    assert_close(ours.velocity, dy, 1e-8)
    assert_close(ours.acceleration, ddy, 1e-7)


@pytest.mark.parametrize("load", [el.ElasticLoad(), el.ElasticLoad(damping=0.0), el.ElasticLoad(1.0, 10.0, 50.0),
                                  el.ElasticLoad(0.281, 702.0, 2 * np.sqrt(702 * 0.281))])
@pytest.mark.parametrize("start, stop", [(0.4, 1.4), (0.55, 0.56), (3.0, 9.0), (0.4, 0.4)])
def test_peak_acceleration_is_the_dense_grid_maximum(load, start, stop):
    solution = el.ExactSolution(el.design("fbc", el.rest_to_rest(0.55, 0.4), el.TESTBED), load)
    grid = np.linspace(start, stop, 400_001)
    brute = np.max(np.abs(solution(grid).acceleration))
    peak = solution.peak_acceleration(start, stop)[0]
    assert peak >= brute * (1 - 1e-12) - 1e-300
    period = 2 * np.pi / load.natural_frequency
    jerk = max(1.0, brute) * load.natural_frequency  # |y'''| <= omega |y''| scale
    assert peak <= brute + 0.5 * jerk * ((stop - start) / 400_000) ** 2 * load.natural_frequency + 1e-12 * period


def test_peak_acceleration_needs_the_tcp_at_rest():
    solution = el.ExactSolution(el.rest_to_rest(0.55, 0.4), el.TESTBED)
    with pytest.raises(ValueError, match="u constant"):
        solution.peak_acceleration(0.3, 1.0)
    with pytest.raises(ValueError, match="stop must be >= start"):
        solution.peak_acceleration(1.0, 0.5)


def test_peak_over_a_long_window_costs_nothing_and_stays_exact():
    """Without damping the swing keeps its amplitude: a 1e6 s window sees the same peak."""
    load = el.ElasticLoad(damping=0.0)
    u = el.rest_to_rest(0.55, 0.4)
    short, long = (el.residual_acceleration(u, load, window=w) for w in (1.0, 1e6))
    assert long == pytest.approx(short, rel=1e-9)
    assert el.residual_acceleration(u, el.TESTBED, window=1e6) == el.residual_acceleration(u, el.TESTBED)


def test_benchmark_smoke_mode_runs(tmp_path):
    """benchmarks/simulator.py --smoke: the side-by-side measurement runs and agrees (no timing asserted)."""
    script = Path(__file__).resolve().parent.parent / "benchmarks" / "simulator.py"
    out = subprocess.run([sys.executable, str(script), "--smoke"], capture_output=True, text=True,
                         cwd=tmp_path, timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    assert "memory-bandwidth bound" in out.stdout and "speed ratio" in out.stdout
