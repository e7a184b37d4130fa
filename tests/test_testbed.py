"""The virtual testbed: each effect off equals the ideal model, each effect on does what it says."""

import math

import numpy as np
import pytest

import elastolab as el
from elastolab.evaluation.testbed import IDEAL, VIRTUAL_TESTBED, Testbed, servo_step_response

QUIET = VIRTUAL_TESTBED.replace(
    noise_tcp=0.0, noise_object=0.0, stiffness_scatter=0.0, damping_scatter=0.0, start_scatter=0.0
)
"""The servo lag alone."""


@pytest.mark.parametrize("method", ["solid", "fbc", "fbc_damping"])
@pytest.mark.parametrize("duration, mass", [(0.4, 0.281), (0.7, 0.098), (0.55, 0.45)])
def test_every_effect_off_is_the_exact_simulator(method, duration, mass):
    plant = el.TESTBED.with_mass(mass)
    u = el.design(method, el.rest_to_rest(0.55, duration), el.TESTBED)
    run = IDEAL.run(u, plant, seed=3)
    exact = el.ExactSolution(u, plant)(run.t - IDEAL.pre_trigger)
    np.testing.assert_allclose(run.object_acceleration, exact.acceleration, atol=1e-8)
    np.testing.assert_allclose(run.sensor_object, exact.acceleration, atol=1e-8)
    np.testing.assert_allclose(run.tcp_acceleration, exact.tcp_acceleration, atol=1e-8)
    np.testing.assert_allclose(run.object_position, exact.position, atol=1e-12)
    np.testing.assert_allclose(run.tcp_position, exact.tcp_position, atol=1e-12)
    # the sampled maximum is the exact one up to the 1 kHz grid (never above it)
    residual = el.residual_acceleration(u, plant)
    assert run.residual <= residual + 1e-8
    assert run.residual == pytest.approx(residual, rel=2e-3, abs=1e-8)


def _step(height=1.0):
    """A command that jumps from 0 to ``height`` at t = 0 (two constant pieces)."""
    return el.Trajectory([-1.0, 0.0, 5.0], [[0.0], [height]])


@pytest.mark.parametrize("frequency, zeta", [(30.0, 0.7), (20.0, 0.3), (50.0, 0.9)])
def test_servo_step_response_matches_closed_form(frequency, zeta):
    bed = QUIET.replace(servo_frequency=frequency, servo_damping_ratio=zeta, pre_trigger=0.05,
                        window=0.5)
    run = bed.run(_step(), el.TESTBED)
    expected = servo_step_response(run.t - 0.05, frequency, zeta)
    np.testing.assert_allclose(run.tcp_position, expected, atol=1e-10)
    # closed-form overshoot of a second-order lag: exp(-pi zeta / sqrt(1 - zeta^2))
    overshoot = run.tcp_position.max() - 1.0
    assert overshoot == pytest.approx(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=2e-2)


def test_servo_dc_gain_is_one_and_it_lags():
    u = el.rest_to_rest(0.55, 0.4)
    run = QUIET.run(u, el.TESTBED)
    assert run.tcp_position[-1] == pytest.approx(0.55, abs=1e-12)  # DC gain 1
    during = (run.t > 0.1) & (run.t < 0.4)
    commanded = u(run.t[during] - QUIET.pre_trigger)
    assert np.all(run.tcp_position[during] < commanded)  # the actual TCP trails the command
    # at low frequency the lag is a delay of 2 zeta / w_s
    delay = 2 * QUIET.servo_damping_ratio / (2 * math.pi * QUIET.servo_frequency)
    mid = np.argmin(np.abs(run.t - 0.25))
    lag = (u(run.t[mid] - 0.05) - run.tcp_position[mid]) / u(run.t[mid] - 0.05, derivative=1)
    assert lag == pytest.approx(delay, rel=0.05)


def test_servo_off_tracks_the_command_exactly():
    u = el.design("fbc", el.rest_to_rest(0.55, 0.4), el.TESTBED)
    run = QUIET.replace(servo_frequency=None).run(u, el.TESTBED)
    np.testing.assert_allclose(run.tcp_position, u(run.t - QUIET.pre_trigger), atol=1e-14)


@pytest.mark.parametrize("sigma", [0.01, 0.05, 0.2])
def test_sensor_noise_has_the_stated_standard_deviation(sigma):
    at_rest = el.Trajectory([0.0, 1.0], [[0.0]])
    bed = IDEAL.replace(noise_tcp=sigma, noise_object=2 * sigma, window=5.0)
    run = bed.run(at_rest, el.TESTBED, seed=11)
    n = run.t.size  # ~6000 samples: the sample std is within ~3 % at 3 sigma
    assert run.sensor_tcp.std() == pytest.approx(sigma, rel=4 / math.sqrt(2 * n) * 3)
    assert run.sensor_object.std() == pytest.approx(2 * sigma, rel=4 / math.sqrt(2 * n) * 3)
    assert abs(run.sensor_object.mean()) < 4 * 2 * sigma / math.sqrt(n)
    assert np.all(run.object_acceleration == 0.0)


def test_sampling_grid():
    bed = IDEAL.replace(sample_rate=500.0)
    run = bed.run(el.rest_to_rest(0.55, 0.4), el.TESTBED)
    np.testing.assert_allclose(np.diff(run.t), 1 / 500.0)
    assert run.t[0] == 0.0 and run.t[-1] == pytest.approx(0.05 + 0.4 + 1.0)
    assert run.area_ii.sum() == 501


def test_scatter_has_the_stated_spread():
    loads = [VIRTUAL_TESTBED.run_load(el.TESTBED, np.random.default_rng(s)) for s in range(2000)]
    stiffness = np.array([load.stiffness for load in loads]) / el.TESTBED.stiffness - 1
    damping = np.array([load.damping for load in loads]) / el.TESTBED.damping - 1
    assert stiffness.std() == pytest.approx(VIRTUAL_TESTBED.stiffness_scatter, rel=0.1)
    assert damping.std() == pytest.approx(VIRTUAL_TESTBED.damping_scatter, rel=0.1)
    assert abs(stiffness.mean()) < 0.002 and all(load.mass == el.TESTBED.mass for load in loads)
    short = VIRTUAL_TESTBED.replace(window=0.01)
    starts = [short.run(el.rest_to_rest(0.1, 0.1), seed=s).start for s in range(300)]
    assert np.std(starts) == pytest.approx(VIRTUAL_TESTBED.start_scatter, rel=0.2)


def test_seeded_runs_are_reproducible():
    u = el.design("fbc", el.rest_to_rest(0.55, 0.4), el.TESTBED)
    a, b = VIRTUAL_TESTBED.run(u, seed=[7, 1]), VIRTUAL_TESTBED.run(u, seed=[7, 1])
    np.testing.assert_array_equal(a.sensor_object, b.sensor_object)
    assert a.load == b.load and a.start == b.start
    c = VIRTUAL_TESTBED.run(u, seed=[7, 2])
    assert c.load != a.load and not np.array_equal(c.sensor_object, a.sensor_object)


def test_fbc_damping_is_perfect_only_on_the_ideal_plant():
    ref = el.rest_to_rest(0.55, 0.4)
    u, solid = el.design("fbc_damping", ref, el.TESTBED), el.design("solid", ref, el.TESTBED)
    assert IDEAL.run(u).residual < 1e-8
    testbed = np.median([VIRTUAL_TESTBED.run(u, seed=s).residual for s in range(10)])
    baseline = np.median([VIRTUAL_TESTBED.run(solid, seed=s).residual for s in range(10)])
    noise_floor = 3 * VIRTUAL_TESTBED.noise_object  # max of ~1000 Gaussian samples > 3 sigma
    assert noise_floor < testbed < 0.1 * baseline


def test_servo_lag_alone_leaves_the_load_mode_unexcited():
    """G(s) H(s) U(s): a design with U(s_n) = 0 stays zero at the load pole; only the
    lag's own fast transient right after arrival remains."""
    u = el.design("fbc_damping", el.rest_to_rest(0.55, 0.4), el.TESTBED)
    run = QUIET.run(u)
    late = run.t > run.arrival + 0.1  # the 30 Hz lag has settled (decay time 7.6 ms)
    assert np.max(np.abs(run.object_acceleration[late])) < 1e-3
    assert run.residual > 1e-3


@pytest.mark.parametrize(
    "field, value",
    [("sample_rate", 0.0), ("noise_object", -0.1), ("servo_frequency", math.nan),
     ("window", 0.0), ("stiffness_scatter", 0.5), ("start_scatter", math.inf)],
)
def test_bad_testbed_values_raise(field, value):
    with pytest.raises(ValueError, match=field):
        Testbed(**{field: value})


def test_run_needs_a_trajectory_and_a_load():
    with pytest.raises(ValueError, match="u must be a Trajectory"):
        VIRTUAL_TESTBED.run([0.0, 1.0])
    with pytest.raises(ValueError, match="plant must be an ElasticLoad"):
        VIRTUAL_TESTBED.run(el.rest_to_rest(0.55, 0.4), plant=0.281)


def _poisoned(original):
    """np.empty / np.empty_like whose floating-point arrays start as NaN (not stale memory)."""

    def allocate(*args, **kwargs):
        out = original(*args, **kwargs)
        if np.issubdtype(out.dtype, np.inexact):
            out.fill(np.nan)
        return out

    return allocate


@pytest.fixture
def nan_memory(monkeypatch):
    """Every uninitialised float array is NaN: a sample that is never computed shows up."""
    monkeypatch.setattr(np, "empty", _poisoned(np.empty))
    monkeypatch.setattr(np, "empty_like", _poisoned(np.empty_like))


@pytest.mark.parametrize("experiment", ["time", "mass"])
def test_every_residual_of_the_experiments_is_computed(nan_memory, experiment):
    """Issue 10: the final hold piece used to end a rounding error before the last sample,
    which was then never written (22 of 440 residuals of ``compare`` were stale memory)."""
    from elastolab.evaluation import experiments

    assert np.isnan(np.empty(3)).all()  # the poison is in place
    results = experiments.run_experiment(experiment, runs=2, seed=0)
    residuals = np.array([row["residual"] for row in results.records])
    assert residuals.size == 2 * len(results.grid) * len(results.methods)
    assert np.all(np.isfinite(residuals))


@pytest.mark.parametrize("rate", [1000.0, 997.0, 300.0])
def test_every_sample_of_a_run_is_computed(nan_memory, rate):
    """140 runs with jittered starts: the old end test dropped the last sample in 4-6 of them."""
    bed = VIRTUAL_TESTBED.replace(sample_rate=rate)
    for duration in (0.4, 0.5, 0.55, 0.6, 0.7, 0.8, 1.0 / 3.0):
        u = el.design("fbc", el.rest_to_rest(0.55, duration), el.TESTBED)
        for seed in range(20):
            run = bed.run(u, seed=seed)
            for signal in (run.sensor_object, run.sensor_tcp, run.tcp_position, run.object_position):
                assert np.all(np.isfinite(signal)), (duration, seed)
            assert run.t[-1] >= run.arrival + run.window - 1.0 / rate
