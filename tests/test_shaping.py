"""Input shapers against their closed forms and the exact simulator."""

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import elastolab as el
from elastolab.designs import shaping as sh
from elastolab.presentation.style import METHOD_COLORS, METHOD_LABELS
from elastolab.evaluation.metrics import residual_floor
from elastolab.evaluation.robustness import plant_with_frequency_error, residual_amplitude

from strategies import references

REF = el.rest_to_rest(0.55, 0.4)
UNDAMPED = el.ElasticLoad(damping=0.0)
LOADS = [el.TESTBED, UNDAMPED, el.ElasticLoad(mass=0.098), el.ElasticLoad(0.45, 300.0, 1.5)]
SHAPED = ["zv", "zvd", "ei", "zv_equal_time", "zvd_equal_time", "ei_equal_time"]


def test_closed_form_amplitudes_and_times():
    zeta = el.TESTBED.damping_ratio
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    period = 2 * math.pi / (el.TESTBED.natural_frequency * math.sqrt(1 - zeta**2))
    zv, zvd = sh.zv_shaper(el.TESTBED), sh.zvd_shaper(el.TESTBED)
    np.testing.assert_allclose(zv.amplitudes, [1 / (1 + k), k / (1 + k)], rtol=1e-15)
    np.testing.assert_allclose(zvd.amplitudes, np.array([1, 2 * k, k * k]) / (1 + k) ** 2, rtol=1e-15)
    np.testing.assert_allclose(zvd.times, [0, period / 2, period], rtol=1e-15)
    assert zv.duration == pytest.approx(0.06285, abs=1e-5)  # half of 1 / 7.955 Hz
    undamped_ei = sh.ei_shaper(UNDAMPED)
    np.testing.assert_allclose(undamped_ei.amplitudes, [1.05 / 4, 0.95 / 2, 1.05 / 4], atol=1e-12)
    np.testing.assert_allclose(undamped_ei.times, np.array([0, math.pi, 2 * math.pi]) / UNDAMPED.natural_frequency,
                               atol=1e-12)


@pytest.mark.parametrize("load", LOADS, ids=["testbed", "undamped", "98g", "heavy-damped"])
@pytest.mark.parametrize("method", ["zv", "zvd", "zv_equal_time", "zvd_equal_time"])
@pytest.mark.parametrize("duration", [0.3, 0.4, 0.8])
def test_zv_and_zvd_leave_nothing_on_the_exact_plant(load, method, duration):
    """Residual at the round-off floor (residual_floor: the simulator's round-off bound, turned into a
    swing): below 0.1 um of spring deflection."""
    u = el.design(method, el.rest_to_rest(0.55, duration), load)
    floor = residual_floor(u, load)
    assert el.residual_acceleration(u, load) <= floor
    assert floor < 1e-7 * load.natural_frequency**2 * 0.55


def test_ei_leaves_its_tolerance_on_the_exact_plant():
    for load in LOADS:
        shaper = sh.ei_shaper(load)
        assert shaper.vibration(load) == pytest.approx(sh.EI_TOLERANCE, abs=1e-12)
        u = sh.shape(REF, shaper)
        expected = 0.05 * residual_amplitude(REF, load)
        assert residual_amplitude(u, load) == pytest.approx(expected, rel=1e-12, abs=residual_floor(u, load))


@pytest.mark.parametrize("load", [el.TESTBED, UNDAMPED, el.ElasticLoad(0.45, 300.0, 1.5)],
                         ids=["testbed", "undamped", "damped"])
def test_ei_conditions_hold(load):
    """V = 5 % at a local maximum at w_d, zeros either side (checked on a fine grid)."""
    shaper = sh.ei_shaper(load)
    w, zeta = load.natural_frequency, load.damping_ratio
    ratio = np.linspace(0.7, 1.3, 60001)
    v = sh.residual_vibration(shaper, ratio * w, zeta)
    centre = 30000
    assert v[centre] == pytest.approx(0.05, abs=1e-12)
    assert v[centre] >= v[centre - 100] and v[centre] >= v[centre + 100]  # a hump
    assert v[:centre].min() < 1e-4 and v[centre:].min() < 1e-4  # two zeros
    low, high = ratio[np.argmin(v[:centre])], ratio[centre + np.argmin(v[centre:])]
    band = v[(ratio >= low) & (ratio <= high)]
    assert band.max() == pytest.approx(0.05, abs=1e-9)  # never above V_tol in between


UNDAMPED_V = {  # closed forms at w = (1 +- 0.1) w_d, undamped
    "zvd": lambda r: math.cos(math.pi * r / 2) ** 2,
    "ei": lambda r: abs(0.95 / 2 + 1.05 / 2 * math.cos(math.pi * r)),
    "zv": lambda r: abs(math.cos(math.pi * r / 2)),
}


@pytest.mark.parametrize("method", ["zv", "zvd", "ei"])
@pytest.mark.parametrize("error", [-0.1, 0.1])
def test_sensitivity_at_ten_percent_is_the_closed_form(method, error):
    # undamped: V from the closed forms, and the windowed residual (max over whole periods) is
    # the amplitude, so residual ratio = V exactly
    plant = el.ElasticLoad(UNDAMPED.mass, UNDAMPED.stiffness * (1 + error) ** 2, 0.0)
    expected = UNDAMPED_V[method](1 + error)
    shaper = sh.SHAPERS[method](UNDAMPED)
    assert shaper.vibration(plant) == pytest.approx(expected, rel=1e-12)
    u = el.design(method, REF, UNDAMPED)
    ratio = el.residual_acceleration(u, plant, window=0.3) / el.residual_acceleration(REF, plant, window=0.3)
    assert ratio == pytest.approx(expected, rel=1e-7)
    # damped testbed: the exact simulator's swing amplitude against V with the plant's own damping
    plant = plant_with_frequency_error(error)
    u = el.design(method, REF, el.TESTBED)
    v = sh.SHAPERS[method](el.TESTBED).vibration(plant)
    assert residual_amplitude(u, plant) / residual_amplitude(REF, plant) == pytest.approx(v, rel=1e-8)


def test_the_numbers_theory_gives_at_ten_percent():
    """ZVD: cos^2(0.55 pi) = 2.45 %; EI: 2.43 % (+10 %) -- both far below ZV's 15.6 %."""
    assert UNDAMPED_V["zvd"](1.1) == pytest.approx(0.02447, abs=1e-5)
    assert UNDAMPED_V["ei"](1.1) == pytest.approx(0.02431, abs=1e-5)
    assert UNDAMPED_V["zv"](1.1) == pytest.approx(0.15643, abs=1e-5)


@given(reference=references(), kind=st.sampled_from(["zv", "zvd", "ei"]),
       t=st.lists(st.floats(-0.2, 3.0), min_size=1, max_size=20))
def test_shaped_profile_is_the_sum_of_shifted_copies(reference, kind, t):
    shaper = sh.SHAPERS[kind](el.TESTBED)
    u = sh.shape(reference, shaper)
    t = np.array(t)
    assert u.duration == pytest.approx(reference.duration + shaper.duration, abs=1e-15)
    scale = abs(reference.goal - reference.start) / reference.duration ** np.arange(5) + abs(reference.start)
    for order in range(5):
        direct = sum(a * reference(t - ti, order) for a, ti in zip(shaper.amplitudes, shaper.times))
        np.testing.assert_allclose(u(t, order), direct, rtol=0, atol=1e-9 * 10**order * scale[order] + 1e-12)
    assert u.goal == pytest.approx(reference.goal, abs=1e-12)


def test_shaping_a_multi_piece_reference():
    reference = el.Trajectory([0.0, 0.1, 0.3], [[0.0, 0.0, 0.2], [0.2, 0.6, -0.3]])
    shaper = sh.Shaper("three", (0.2, 0.5, 0.3), (0.0, 0.1, 0.25))  # 0.1 + 0.1 = 0.2 = t + break
    u = sh.shape(reference, shaper)
    t = np.linspace(-0.1, 0.7, 801)
    t = t[np.min(np.abs(t[:, None] - u.breakpoints[None, :]), axis=1) > 1e-9]  # u'' jumps there
    for order in range(3):
        direct = sum(a * reference(t - ti, order) for a, ti in zip(shaper.amplitudes, shaper.times))
        np.testing.assert_allclose(u(t, order), direct, atol=1e-12)


@pytest.mark.parametrize("method", SHAPED)
def test_duration_of_each_shaped_design(method):
    u = el.design(method, REF, el.TESTBED)
    kind = method.split("_")[0]
    length = sh.SHAPERS[kind](el.TESTBED).duration
    expected = 0.4 if method.endswith("equal_time") else 0.4 + length
    assert u.duration == pytest.approx(expected, abs=1e-15) and u.name == method
    half_period = math.pi / (el.TESTBED.natural_frequency * math.sqrt(1 - el.TESTBED.damping_ratio**2))
    assert length == pytest.approx(half_period if kind == "zv" else 2 * half_period, rel=1e-3)


def test_equal_time_needs_a_longer_reference():
    with pytest.raises(ValueError, match="duration must exceed the zvd shaper's length"):
        el.design("zvd_equal_time", el.rest_to_rest(0.55, 0.1), el.TESTBED)


@pytest.mark.parametrize("make, match", [
    (lambda: sh.zv_shaper(el.ElasticLoad(damping=50.0)), "under-damped"),
    (lambda: sh.ei_shaper(el.TESTBED, tolerance=0.0), "tolerance"),
    (lambda: sh.ei_shaper(el.TESTBED, tolerance=0.7), "tolerance"),
    (lambda: sh.ei_shaper(el.ElasticLoad(damping=2 * 0.3 * math.sqrt(702 * 0.281))), "damping ratios <= 0.25"),
    (lambda: sh.Shaper("x", (0.5, 0.6), (0.0, 0.1)), "sum to 1"),
    (lambda: sh.Shaper("x", (0.5, 0.5), (0.1, 0.2)), "start at 0"),
    (lambda: sh.Shaper("x", (0.5, 0.5), (0.0, math.nan)), "finite"),
    (lambda: sh.shape(None, sh.zv_shaper(el.TESTBED)), "reference must be a Trajectory"),
    (lambda: sh.shape(REF, "zv"), "shaper must be a Shaper"),
    (lambda: sh.residual_vibration(sh.zv_shaper(el.TESTBED), 50.0, 1.5), "damping_ratio"),
    (lambda: sh.zv_shaper(0.281), "load must be an ElasticLoad"),
])
def test_bad_input_is_refused(make, match):
    with pytest.raises(ValueError, match=match):
        make()


# ---- every path that takes a method name -------------------------------------------------------


def test_registered_with_a_colour_and_label_each():
    for method in SHAPED + ["fbc_robust"]:
        assert method in el.METHODS and method in METHOD_LABELS
    colours = [METHOD_COLORS[m] for m in el.METHODS if m in METHOD_COLORS]
    assert len(set(colours)) == len(colours)  # one colour per method


def test_run_experiment_with_shapers():
    from elastolab.evaluation.experiments import run_experiment

    results = run_experiment("mass", runs=1, ideal=True, methods=("solid", "zvd", "zv_equal_time"))
    nominal = results.at("zvd", 0.281)[0]
    assert nominal < 1e-9 < results.at("zvd", 0.2)[0] < results.at("solid", 0.2)[0]


def test_explorer_scene_and_cli_take_the_shapers(capsys):
    from elastolab.cli import main
    from elastolab.presentation.delta import animate_moves
    from elastolab.presentation.widgets import explorer

    panel = explorer(methods=("solid", "zv", "ei_equal_time"))
    assert panel.residuals["zv"] < 1e-9 < panel.residuals["ei_equal_time"] < panel.residuals["solid"]
    scene = animate_moves(["zv", "zvd_equal_time"], after=0.3)
    assert [m.tcp_profile.duration for m in scene.moves] == pytest.approx([0.4 + 0.06285495, 0.4])
    assert "(teal load)" in scene.figure_caption(0) and "(tan load)" in scene.figure_caption(1)
    assert main(["residual", "--method", "zvd", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["residual_acceleration"] < 1e-9
    assert main(["residual", "--method", "zv_equal_time", "--duration", "0.05"]) == 2
    assert "zv shaper's length" in capsys.readouterr().err


def test_residual_window_starts_at_the_shaped_arrival():
    """The shaped move is still moving at T: a window from T would see its motion."""
    u = el.design("zvd", REF, el.TESTBED)
    during = el.simulate(u, el.TESTBED, t=np.linspace(0.4, u.duration, 200)).acceleration
    assert np.abs(during).max() > 1.0  # still accelerating after the reference's T
    assert el.residual_acceleration(u, el.TESTBED) < 1e-9
