"""The residual metric against a brute-force oracle, and the command line."""

import json
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import elastolab as el
from strategies import references


@pytest.mark.parametrize("method", ["solid", "fbc"])
@pytest.mark.parametrize("mass, duration", [(0.281, 0.4), (0.098, 0.6), (0.45, 0.8)])
def test_residual_equals_dense_grid_maximum(method, mass, duration):
    ref = el.rest_to_rest(0.55, duration)
    u = el.design(method, ref, el.ElasticLoad())
    plant = el.ElasticLoad(mass=mass)
    t = np.linspace(duration, duration + 1.0, 1_000_001)  # 1 us grid: within 1e-8 of the peak
    brute = np.max(np.abs(el.simulate(u, plant, t).acceleration))
    ours = el.residual_acceleration(u, plant, window=1.0)
    assert ours >= brute * (1 - 1e-12)
    assert ours == pytest.approx(brute, rel=1e-7)


def test_residual_is_batched():
    refs = [el.rest_to_rest(0.55, T) for T in (0.4, 0.6)]
    values = el.residual_acceleration(refs, el.ElasticLoad())
    assert values.shape == (2,)
    assert values[0] == pytest.approx(el.residual_acceleration(refs[0], el.ElasticLoad()))


def test_shorter_window_cannot_increase_residual():
    ref = el.rest_to_rest(0.55, 0.4)
    assert el.residual_acceleration(ref, el.TESTBED, 0.1) <= el.residual_acceleration(ref, el.TESTBED, 1.0) * (1 + 1e-12)


@pytest.mark.parametrize("window", [0.0, -1.0, float("nan")])
def test_bad_window(window):
    with pytest.raises(ValueError, match="window"):
        el.residual_acceleration(el.rest_to_rest(0.55, 0.4), el.TESTBED, window=window)


def test_reduction():
    assert el.reduction(1.0, 4.0) == 0.75
    with pytest.raises(ValueError, match="baseline"):
        el.reduction(1.0, 0.0)


def test_unknown_method():
    with pytest.raises(ValueError, match="method must be one of"):
        el.design("magic", el.rest_to_rest(0.55, 0.4), el.TESTBED)


def run_cli(*args):
    """``python -m elastolab`` in a fresh interpreter: the entry point itself (one test)."""
    return subprocess.run([sys.executable, "-m", "elastolab", *args], capture_output=True, text=True)


def test_cli_json_mass_mismatch():
    out = run_cli("residual", "--method", "fbc", "--duration", "0.4", "--distance", "0.55",
                  "--mass", "0.098", "--design-mass", "0.281", "--json")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    u = el.design("fbc", el.rest_to_rest(0.55, 0.4), el.ElasticLoad(mass=0.281))
    assert result["method"] == "fbc"
    assert result["residual_acceleration"] == pytest.approx(el.residual_acceleration(u, el.ElasticLoad(mass=0.098)))
    assert result["residual_acceleration"] == pytest.approx(4.28, abs=0.01)
    assert result["design_load"]["mass"] == 0.281 and result["plant"]["mass"] == 0.098


def run_in_process(capsys, *args):
    """(exit code, stdout, stderr) of the command line run in this process (no interpreter
    start-up)."""
    from elastolab.cli import main

    try:
        code = main(list(args))
    except SystemExit as stop:  # argparse's errors
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def cli_output(capsys, *args):
    """stdout of a command line that succeeds, run in this process."""
    code, out, err = run_in_process(capsys, *args)
    assert code == 0, err
    return out


def test_cli_design_values_default_to_the_plant(capsys):
    result = json.loads(cli_output(capsys, "residual", "--method", "fbc_damping", "--mass", "0.098",
                                   "--json"))
    assert result["design_load"] == result["plant"]
    assert result["residual_acceleration"] <= result["floor"] < 1e-7  # exact: round-off only
    assert result["below_floor"] and result["reduction"] is None


@pytest.mark.parametrize(
    "args, name",
    [
        (["--mass", "-1"], "mass"),
        (["--stiffness", "0"], "stiffness"),
        (["--damping", "-0.1"], "damping"),
        (["--duration", "0"], "duration"),
        (["--window", "nan"], "window"),
        (["--distance", "inf"], "distance"),
        (["--design-mass", "0"], "mass"),
        (["--method", "magic"], "method"),
        (["--mass", "heavy"], "mass"),
    ],
)
@pytest.mark.filterwarnings("error")  # in process a warning would be captured, not printed: fail on it
def test_cli_bad_input_exits_2_with_one_line(capsys, args, name):
    code, _, stderr = run_in_process(capsys, "residual", *args)
    assert code == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0]


def test_cli_entry_point_reports_bad_input_in_one_line():
    """The same through ``python -m elastolab``: nothing else reaches stderr (warnings, logs)."""
    out = run_cli("residual", "--mass", "heavy")
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "mass" in lines[0]


@settings(max_examples=20)
@given(ref=references(), method=st.sampled_from(["solid", "fbc"]), mass=st.floats(0.05, 1.0))
def test_undamped_residual_is_duhamel_closed_form(ref, method, mass):
    """With d = 0 the swing keeps its amplitude: the simulator's residual equals the spectrum formula.

    Both sides are exact up to round-off: the simulator's is bounded by its floor
    (``residual_floor``); the quadrature (exact for the polynomial times the
    oscillation with >= omega h + 16 nodes) sums at most ~1e3 terms no larger
    than omega T max|u''|, so it carries at most 1e3 eps omega T max|u''|.
    """
    plant = el.ElasticLoad(mass=mass, damping=0.0)
    u = el.design(method, ref, el.ElasticLoad())
    period = 2 * np.pi / plant.natural_frequency
    expected = el.undamped_residual(u, plant)
    largest = np.max(np.abs(u(np.linspace(0.0, u.duration, 2001), 2)))
    quadrature = 1e3 * np.finfo(float).eps * plant.natural_frequency * u.duration * largest
    ours = el.residual_acceleration(u, plant, window=2 * period)
    assert abs(ours - expected) <= 1e-12 * expected + el.residual_floor(u, plant) + quadrature


@pytest.mark.parametrize("stiffness", [702.0, 1e5, 1e6, 1e7])
@pytest.mark.parametrize("method", ["solid", "fbc"])
def test_floor_bounds_the_round_off_of_real_residuals(stiffness, method):
    """Against the independent Duhamel closed form (d = 0): |ours - exact| <= floor, and the floor is
    far below the residual where float64 resolves it (the paper's load) but not at c = 1e7 N/m."""
    plant = el.ElasticLoad(stiffness=stiffness, damping=0.0)
    u = el.design(method, el.rest_to_rest(0.55, 0.4), plant)
    exact = el.undamped_residual(u, plant, nodes=400)
    ours, floor = el.residual_acceleration(u, plant), el.residual_floor(u, plant)
    assert abs(ours - exact) <= floor
    if method == "solid" and stiffness <= 1e5:
        assert floor <= 1e-2 * exact
    if stiffness == 1e7:  # the very stiff load: both residuals are round-off
        assert ours <= floor


def test_floor_is_tiny_against_the_paper_numbers():
    ref = el.rest_to_rest(0.55, 0.4)
    assert el.residual_floor(ref, el.TESTBED) < 1e-8 * el.residual_acceleration(ref, el.TESTBED)
    u = el.design("fbc", ref, el.TESTBED)
    assert el.residual_floor(u, el.TESTBED) < 1e-6 * el.residual_acceleration(u, el.TESTBED)
    floors = el.residual_floor([ref, u], el.TESTBED)
    assert floors.shape == (2,) and floors[0] == el.residual_floor(ref, el.TESTBED)


def test_cli_reports_the_floor_instead_of_noise(capsys):
    """c = 1e7 N/m: both residuals are round-off; JSON carries floors and flags, text says so."""
    args = ["residual", "--method", "fbc", "--stiffness", "1e7"]
    result = json.loads(cli_output(capsys, *args, "--json"))
    assert result["below_floor"] and result["solid_below_floor"] and result["reduction"] is None
    assert result["floor"] == pytest.approx(el.residual_floor(
        el.design("fbc", el.rest_to_rest(0.55, 0.4), el.ElasticLoad(stiffness=1e7)), el.ElasticLoad(stiffness=1e7)))
    text = cli_output(capsys, *args)
    assert "below the numerical floor" in text and "%" not in text


def test_cli_states_a_resolved_reduction(capsys):
    result = json.loads(cli_output(capsys, "residual", "--method", "fbc", "--json"))
    assert not result["below_floor"] and not result["solid_below_floor"]
    assert result["reduction"] == pytest.approx(0.99, abs=0.005)
    assert "reduction 99.0 %" in cli_output(capsys, "residual", "--method", "fbc")
