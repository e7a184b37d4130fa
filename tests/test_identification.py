"""Identification from free-oscillation records: synthetic records with known c, d and noise,
the virtual testbed's records, bad records, and the propagation to FBC's residual."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import elastolab as el
from elastolab.evaluation.identification import (
    fbc_sensitivity_to_identification,
    identification_error_for_reduction,
    identify,
    logarithmic_decrement,
)
from elastolab.evaluation.testbed import IDEAL, VIRTUAL_TESTBED, _free_acceleration


def synthetic(load, deflection=0.01, duration=3.0, rate=1000.0, noise=0.0, seed=0):
    """A record made independently of the testbed: y'' of the released oscillator, sampled
    from scipy's numerical solution of m y'' + d y' + c y = 0 (DOP853), y'' = -(c y + d y') / m."""
    from scipy.integrate import solve_ivp

    t = np.arange(int(duration * rate) + 1) / rate
    m, d, c = load.mass, load.damping, load.stiffness
    solution = solve_ivp(lambda _, x: [x[1], -(d * x[1] + c * x[0]) / m], (0, t[-1]), [deflection, 0.0],
                         t_eval=t, rtol=1e-12, atol=1e-15, method="DOP853")
    y, dy = solution.y
    acceleration = -(c * y + d * dy) / m
    return t, acceleration + noise * np.random.default_rng(seed).standard_normal(t.size)


CASES = [el.TESTBED, el.ElasticLoad(0.098, 702.0, 0.135), el.ElasticLoad(0.45, 300.0, 1.5),
         el.ElasticLoad(1.0, 2000.0, 0.05)]


def test_free_oscillation_of_the_testbed_is_the_ode_solution():
    record = IDEAL.free_oscillation(deflection=0.02, duration=2.0)
    t, expected = synthetic(el.TESTBED, deflection=0.02, duration=2.0)
    np.testing.assert_allclose(record.acceleration, expected, atol=1e-8)
    assert record.acceleration[0] == pytest.approx(-el.TESTBED.stiffness / el.TESTBED.mass * 0.02)


@pytest.mark.parametrize("load", CASES, ids=["testbed", "98g", "damped", "stiff"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fit_recovers_known_parameters_within_its_standard_errors(load, seed):
    t, a = synthetic(load, noise=0.05, seed=seed)
    fit = identify(t, a, mass=load.mass)
    assert abs(fit.load.stiffness - load.stiffness) < 4 * fit.stiffness_stderr
    assert abs(fit.load.damping - load.damping) < 4 * fit.damping_stderr
    assert fit.rms_residual == pytest.approx(0.05, rel=0.1)  # the fit leaves the noise
    assert fit.load.mass == load.mass


def test_standard_errors_are_calibrated():
    """Over 40 noisy records the errors divided by the standard errors scatter like N(0, 1)."""
    z_c, z_d = [], []
    t = np.arange(2001) / 1000.0
    clean = _free_acceleration(el.TESTBED, 0.01, t)  # checked against the ODE above
    for seed in range(40):
        a = clean + 0.2 * np.random.default_rng(100 + seed).standard_normal(t.size)
        fit = identify(t, a, mass=el.TESTBED.mass)
        z_c.append((fit.load.stiffness - el.TESTBED.stiffness) / fit.stiffness_stderr)
        z_d.append((fit.load.damping - el.TESTBED.damping) / fit.damping_stderr)
    for z in (np.array(z_c), np.array(z_d)):
        assert 0.7 < z.std() < 1.4 and abs(z.mean()) < 0.6


@pytest.mark.parametrize("seed", range(8))
def test_goal_on_testbed_records(seed):
    """1 kHz, 0.05 m/s^2 noise, 3 s: stiffness within 0.5 %, damping within 10 %, both methods,
    against the run's own (scattered) load."""
    record = VIRTUAL_TESTBED.free_oscillation(seed=seed)
    assert VIRTUAL_TESTBED.sample_rate == 1000.0 and VIRTUAL_TESTBED.noise_object == 0.05
    for result in (identify(record.t, record.acceleration, record.mass),
                   logarithmic_decrement(record.t, record.acceleration, record.mass)):
        assert abs(result.load.stiffness / record.load.stiffness - 1) < 0.005
        assert abs(result.load.damping / record.load.damping - 1) < 0.10


@given(stiffness=st.floats(100.0, 3000.0), zeta=st.floats(0.001, 0.1), mass=st.floats(0.05, 2.0),
       deflection=st.floats(0.001, 0.05))
def test_noise_free_records_identify_exactly(stiffness, zeta, mass, deflection):
    load = el.ElasticLoad(mass, stiffness, 2 * zeta * math.sqrt(stiffness * mass))
    period = 2 * math.pi / load.natural_frequency
    t = np.arange(0.0, 6 * period, period / 64)
    a = _free_acceleration(load, deflection, t)
    fit = identify(t, a, mass=mass)
    assert fit.load.stiffness == pytest.approx(stiffness, rel=1e-7)
    assert fit.load.damping == pytest.approx(load.damping, rel=1e-5, abs=1e-9 * stiffness * period)
    hand = logarithmic_decrement(t, a, mass=mass, noise=0.0)
    assert hand.load.stiffness == pytest.approx(stiffness, rel=1e-3)
    assert hand.decrement == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=1e-2)


def test_decrement_is_sigma_times_the_damped_period():
    load = el.ElasticLoad(0.3, 800.0, 0.4)
    t, a = synthetic(load, duration=2.0, rate=5000.0)
    result = logarithmic_decrement(t, a, mass=load.mass)
    sigma, wd = load.damping / (2 * load.mass), math.sqrt(load.stiffness / load.mass - (load.damping / (2 * load.mass)) ** 2)
    assert result.period == pytest.approx(2 * math.pi / wd, rel=1e-6)
    assert result.decrement == pytest.approx(sigma * 2 * math.pi / wd, rel=1e-4)
    assert result.damping_ratio == pytest.approx(load.damping_ratio, rel=1e-4)


def _record():
    t = np.arange(5001) / 1000.0
    return t, _free_acceleration(el.TESTBED, 0.01, t)


@pytest.mark.parametrize("change, match", [
    (lambda t, a: (t[:300], a[:300]), "at least 3 periods"),  # 0.3 s: 2.4 periods
    (lambda t, a: (t[:100], a[:100]), "at least 3 periods"),
    (lambda t, a: (t[:20], a[:20]), "at least 32 samples"),
    (lambda t, a: (t[::20], a[::20]), "at least 8 times"),  # 50 Hz: 6.3 samples a period
    (lambda t, a: (t, np.where(np.arange(t.size) == 5, np.nan, a)), "finite"),
    (lambda t, a: (t[::-1], a), "strictly increasing"),
    (lambda t, a: (np.concatenate([t[:10], t[9:]]), np.concatenate([a[:10], a[9:]])), "strictly increasing"),
    (lambda t, a: (t, a[:-1]), "equal length"),
    (lambda t, a: (t, np.zeros_like(a)), "no oscillation"),
    (lambda t, a: (t, a[::-1].copy()), "grow"),
])
def test_bad_records_are_refused(change, match):
    t, a = change(*_record())
    for method in (identify, logarithmic_decrement):
        with pytest.raises(ValueError, match=match):
            method(t, a, mass=0.281)


@pytest.mark.parametrize("mass", [0.0, -1.0, math.nan, math.inf, "heavy"])
def test_bad_mass_is_refused(mass):
    with pytest.raises(ValueError, match="mass"):
        identify(*_record(), mass=mass)


@pytest.mark.parametrize("kwargs, match", [({"deflection": 0.0}, "deflection"), ({"deflection": 1.0}, "deflection"),
                                            ({"duration": -1.0}, "duration"), ({"duration": 1e5}, "samples"),
                                            ({"plant": 0.281}, "plant")])
def test_bad_free_oscillation_requests(kwargs, match):
    with pytest.raises(ValueError, match=match):
        VIRTUAL_TESTBED.free_oscillation(**kwargs)


# ---- propagation to FBC ------------------------------------------------------------------------


@pytest.mark.parametrize("error", [-0.05, -0.005, 0.005, 0.05])
def test_identification_error_follows_the_mismatch_law(error):
    """A stiffness identification error e gives FBC damping |1 - c_true / c_id| = |e / (1 + e)|
    of solid's residual: exact here (same plant, only c off), not just to first order."""
    true = el.TESTBED
    identified = el.ElasticLoad(true.mass, (1 + error) * true.stiffness, true.damping)
    result = fbc_sensitivity_to_identification(identified, true)
    assert result["fbc_damping"]["law"] == pytest.approx(abs(error / (1 + error)), rel=1e-12)
    assert result["fbc_damping"]["relative"] == pytest.approx(result["fbc_damping"]["law"], rel=1e-6)
    # FBC neglects damping: its own 1 % floor adds to the law's value
    assert result["fbc"]["relative"] > result["fbc_damping"]["relative"]


def test_error_the_robots_85_percent_would_need():
    low, high = identification_error_for_reduction(0.85)
    assert low == pytest.approx(-0.15 / 1.15, rel=1e-6) and high == pytest.approx(0.15 / 0.85, rel=1e-6)
    # what the testbed's identification achieves is four orders of magnitude smaller
    record = VIRTUAL_TESTBED.free_oscillation(seed=3)
    fit = identify(record.t, record.acceleration, record.mass)
    achieved = abs(fit.load.stiffness / record.load.stiffness - 1)
    assert achieved < 1e-3 * min(-low, high)


def test_identify_is_part_of_the_public_api():
    import elastolab
    from elastolab.evaluation import identification

    assert elastolab.identify is identification.identify and "identify" in elastolab.__all__
