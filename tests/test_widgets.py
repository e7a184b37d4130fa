"""The explorer panel, driven without a browser: set values, check what it shows."""

import base64
import math

import numpy as np
import pytest

import elastolab as el
from elastolab.presentation.widgets import CONTROLS, explorer


def _png(panel) -> bytes:
    (output,) = panel.output.outputs
    return base64.b64decode(output["data"]["image/png"])


@pytest.fixture
def panel():
    return explorer(methods=("solid", "fbc", "fbc_damping"), design_mismatch=True)


def test_initial_state_is_the_paper_case(panel):
    reference = el.rest_to_rest(0.55, 0.4)
    for method in ("solid", "fbc", "fbc_damping"):
        expected = el.residual_acceleration(el.design(method, reference, el.TESTBED), el.TESTBED)
        assert panel.residuals[method] == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert panel.residuals["solid"] == pytest.approx(12.94, abs=0.01)
    assert panel.residuals["fbc_damping"] < 1e-6 < panel.residuals["fbc"] < panel.residuals["solid"]
    assert _png(panel).startswith(b"\x89PNG")
    assert panel.message.value == ""


def test_mass_slider_updates_residuals_traces_and_figure(panel):
    before_png, before_acc = _png(panel), panel.traces["acceleration"].copy()
    panel.sliders["mass"].value = 0.098  # plant lighter than the 281 g the designs believe
    assert panel.entries["mass"].value == 0.098
    assert panel.plant.mass == 0.098 and panel.design_load.mass == pytest.approx(0.281)
    # a light mass defeats the model-based designs: solid wins (paper Fig. 5, 98 g)
    assert panel.residuals["solid"] < panel.residuals["fbc"]
    assert panel.residuals["fbc_damping"] > 1.0
    assert not np.allclose(panel.traces["acceleration"], before_acc)
    assert _png(panel) != before_png


def test_design_follows_plant_without_mismatch_slider():
    panel = explorer(methods=("solid", "fbc_damping"))
    assert "design_mass" not in panel.sliders
    panel.sliders["mass"].value = 0.098
    assert panel.design_load == panel.plant
    assert panel.residuals["fbc_damping"] < 1e-6


def test_duration_slider_changes_time_axis(panel):
    panel.sliders["duration"].value = 0.8
    t = panel.traces["t"]
    assert t[-1] == pytest.approx(0.8 + 1.0)
    ref = el.rest_to_rest(0.55, 0.8)
    assert panel.residuals["solid"] == pytest.approx(el.residual_acceleration(ref, el.TESTBED))


def test_method_selector_switches_drawn_trajectory(panel):
    panel.method.value = "fbc"
    u_fbc = panel.traces["tcp_position"].copy()
    panel.method.value = "solid"
    np.testing.assert_allclose(panel.traces["tcp_position"], panel.traces["reference"])
    assert not np.allclose(u_fbc, panel.traces["reference"])


def test_stiffness_and_damping_sliders():
    panel = explorer(methods=("solid", "fbc"), stiffness_damping=True)
    panel.sliders["damping"].value = 0.0
    assert panel.residuals["fbc"] < 1e-6  # damping-free plant: approach 1 is exact
    panel.sliders["stiffness"].value = 1500.0
    assert panel.plant.stiffness == 1500.0 and panel.design_load.stiffness == 1500.0


@pytest.mark.parametrize("bad", [-0.1, 0.0, 5.0, math.nan, math.inf, "heavy"])
def test_out_of_range_values_are_refused_with_a_message(panel, bad):
    residuals = dict(panel.residuals)
    assert panel.set("mass", bad) is False
    assert "Refused" in panel.message.value and "mass" in panel.message.value
    assert panel.sliders["mass"].value == pytest.approx(0.281)
    assert panel.residuals == residuals
    assert panel.set("mass", 0.2) is True  # a good value clears the refusal
    assert panel.message.value == ""


def test_typed_value_is_checked_then_copied_to_the_slider(panel):
    panel.entries["duration"].value = 0.05  # below the safe range
    assert "duration" in panel.message.value
    assert panel.entries["duration"].value == panel.sliders["duration"].value == 0.4
    panel.entries["duration"].value = 0.55
    assert panel.sliders["duration"].value == 0.55 and panel.message.value == ""


def test_unknown_control_is_refused(panel):
    assert panel.set("colour", 1.0) is False
    assert "control" in panel.message.value


def test_unregistered_method_is_named_not_fatal():
    panel = explorer(methods=("solid", "fbc", "no_such_method"))
    assert set(panel.residuals) == {"solid", "fbc"}
    assert "no_such_method" in panel.message.value


def test_registered_methods_are_the_default(monkeypatch):
    monkeypatch.setitem(el.METHODS, "dqn", el.solid)  # stands in for the Double DQN
    panel = explorer()
    assert list(panel.residuals) == list(el.METHODS)
    assert panel.residuals["dqn"] == pytest.approx(panel.residuals["solid"])


def test_failing_method_is_reported_in_the_panel(monkeypatch):
    def picky(reference, load):
        if reference.duration != 0.4:
            raise ValueError(f"trained for T = 0.4 s only; got {reference.duration}")
        return el.solid(reference, load)

    monkeypatch.setitem(el.METHODS, "picky", picky)
    panel = explorer(methods=("solid", "picky"))
    assert "picky" in panel.residuals
    panel.sliders["duration"].value = 0.6
    assert "picky" not in panel.residuals and "trained for" in panel.message.value


@pytest.mark.parametrize(
    "kwargs",
    [{"controls": ("colour",)}, {"window": 0.0}, {"window": math.nan},
     {"methods": ("nothing",)}, {"distance": math.inf}],
)
def test_bad_arguments_raise(kwargs):
    with pytest.raises(ValueError):
        explorer(**kwargs)


def test_every_control_range_holds_its_default():
    for spec in CONTROLS.values():
        assert spec.low <= spec.default <= spec.high


@pytest.mark.parametrize(
    "methods, shown",
    [(("solid", "fbc", "fbc_damping"), "fbc_damping"), (("fbc_damping", "solid"), "fbc_damping"),
     (("solid", "fbc"), "fbc"), (("solid",), "solid")],
)
def test_first_method_shown_is_a_design_not_solid(methods, shown):
    assert explorer(methods=methods).method.value == shown
