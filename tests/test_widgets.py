"""The live explorer, driven without a browser: set values, check its numbers and what its panel shows."""

import math

import numpy as np
import pytest

import elastolab as el
from elastolab.presentation import widgets
from elastolab.presentation.explorer_figure import TRACES
from elastolab.presentation.widgets import CONTROLS, explorer


@pytest.fixture
def panel():
    return explorer(methods=("solid", "fbc", "fbc_damping"), design_mismatch=True)


def test_initial_state_is_the_paper_case(panel):
    reference = el.rest_to_rest(0.55, 0.4)
    for method in ("solid", "fbc", "fbc_damping"):
        expected = el.residual_acceleration(el.design(method, reference, el.TESTBED), el.TESTBED)
        assert panel.residuals[method] == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert panel.residuals["solid"] == pytest.approx(12.94, abs=0.01)
    assert panel.residuals["fbc_damping"] < 1e-6 < panel.residuals["fbc"] < panel.residuals["solid"]
    assert panel.message == ""


def test_signals_are_the_simulator_at_the_plotted_samples(panel):
    t = panel.traces["t"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.4) and len(t) == 300
    u = el.design("fbc_damping", el.rest_to_rest(0.55, 0.4), el.TESTBED)
    response = el.simulate(u, el.TESTBED, t)
    np.testing.assert_allclose(panel.traces["acceleration"], response.acceleration, rtol=0, atol=1e-9)
    correction = 1e3 * (response.tcp_position - el.rest_to_rest(0.55, 0.4)(t))
    np.testing.assert_allclose(panel.traces["correction"], correction, atol=1e-9)


def test_mass_change_recomputes_residuals_and_signals(panel):
    before = panel.traces["acceleration"].copy()
    assert panel.set("mass", 0.098) is True  # plant lighter than the 281 g the designs believe
    assert panel.plant.mass == 0.098 and panel.design_load.mass == pytest.approx(0.281)
    # a light mass defeats the model-based designs: solid wins (paper Fig. 5, 98 g)
    assert panel.residuals["solid"] < panel.residuals["fbc"]
    assert panel.residuals["fbc_damping"] > 1.0
    assert not np.allclose(panel.traces["acceleration"], before)


def test_slider_moves_update_the_figure_once(panel):
    figure = panel.figure
    panel.sliders["mass"].value = 0.45
    assert panel.entries["mass"].value == 0.45 and panel.value("mass") == 0.45
    bars = figure.data[TRACES["residuals"]]
    assert list(bars.y) == pytest.approx([panel.residuals[m] for m in panel.methods])
    np.testing.assert_allclose(figure.data[TRACES["acceleration"]].y, panel.traces["acceleration"])
    assert figure.layout.shapes[0].x0 == pytest.approx(0.4)
    panel.sliders["duration"].value = 0.8
    assert figure.layout.shapes[0].x0 == pytest.approx(0.8)
    assert figure.data[TRACES["acceleration"]].x[-1] == pytest.approx(1.8)


def test_design_follows_plant_without_mismatch_slider():
    panel = explorer(methods=("solid", "fbc_damping"))
    assert "design_mass" not in panel.values
    panel.set("mass", 0.098)
    assert panel.design_load == panel.plant
    assert panel.residuals["fbc_damping"] < 1e-6


def test_duration_changes_time_axis_and_residual(panel):
    panel.set("duration", 0.8)
    assert panel.traces["t"][-1] == pytest.approx(0.8 + 1.0)
    ref = el.rest_to_rest(0.55, 0.8)
    assert panel.residuals["solid"] == pytest.approx(el.residual_acceleration(ref, el.TESTBED))


def test_selecting_a_method_switches_the_drawn_signals(panel):
    assert panel.select("fbc") is True
    assert panel.traces["method"] == "fbc" and np.any(panel.traces["correction"] != 0)
    panel.select("solid")
    # solid: u = y_ref, up to the round-off of evaluating a degree-9 piece (coefficients ~1e3 m)
    np.testing.assert_allclose(panel.traces["correction"], 0.0, atol=1e-9)
    assert "solid_acceleration" not in panel.traces
    assert panel.select("nothing") is False and "method" in panel.message


def test_stiffness_and_damping_controls():
    panel = explorer(methods=("solid", "fbc"), stiffness_damping=True)
    panel.set("damping", 0.0)
    assert panel.residuals["fbc"] < 1e-6  # damping-free plant: approach 1 is exact
    panel.set("stiffness", 1500.0)
    assert panel.plant.stiffness == 1500.0 and panel.design_load.stiffness == 1500.0


@pytest.mark.parametrize("bad", [-0.1, 0.0, 5.0, math.nan, math.inf, "heavy", True, None])
def test_out_of_range_values_are_refused_with_a_message(panel, bad):
    residuals = dict(panel.residuals)
    assert panel.set("mass", bad) is False
    assert panel.message.startswith("Refused: mass must be")
    assert panel.value("mass") == pytest.approx(0.281)
    assert panel.residuals == residuals
    assert panel.set("mass", 0.2) is True  # a good value clears the refusal
    assert panel.message == ""


def test_typed_value_is_checked_then_copied_to_the_slider(panel):
    panel.entries["duration"].value = 0.05  # below the safe range
    assert "duration must be in [0.2, 2]" in panel.message
    assert panel.entries["duration"].value == panel.sliders["duration"].value == 0.4
    panel.entries["duration"].value = 0.55
    assert panel.sliders["duration"].value == 0.55 and panel.message == ""


def test_unknown_control_is_refused(panel):
    assert panel.set("colour", 1.0) is False
    assert "control must be one of" in panel.message


def test_unregistered_method_is_named_not_fatal():
    panel = explorer(methods=("solid", "fbc", "no_such_method"))
    assert set(panel.residuals) == {"solid", "fbc"}
    assert "no_such_method" in panel.message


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
    panel.set("duration", 0.6)
    assert "picky" not in panel.residuals and "trained for" in panel.message
    assert panel.figure.data[TRACES["residuals"]].text[1] == "n/a"


def test_design_cache_is_bounded(panel):
    for duration in np.round(np.arange(0.2, 2.0, 0.01), 2):
        panel.set("duration", float(duration))
    assert len(panel.designs) == widgets.DESIGN_CACHE_SIZE


def test_design_cache_reuses_designs(panel, monkeypatch):
    calls = []
    original = el.METHODS["fbc"]
    monkeypatch.setitem(el.METHODS, "fbc", lambda r, load: calls.append(1) or original(r, load))
    panel.set("duration", 0.5)
    panel.set("duration", 0.4)
    panel.set("duration", 0.5)
    panel.set("mass", 0.15)  # the design mass slider holds the designs: nothing to redesign
    assert len(calls) == 1


def test_display_offers_live_panel_and_static_placeholder(panel, monkeypatch):
    bundle = panel._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert 'class="elastolab-static-explorer"' in bundle["text/html"]
    assert "FBC damping < 1e-6" in bundle["text/plain"]
    monkeypatch.setenv(widgets.STATIC_BOOK, "1")
    fresh = explorer(methods=("solid",))
    assert set(fresh._repr_mimebundle_()) == {"text/html", "text/plain"} and fresh._panel is None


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
    assert explorer(methods=methods).selected == shown
