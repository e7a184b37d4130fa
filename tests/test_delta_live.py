"""The live 3D explorer: the 2D explorer's controls, refused start values, no dead sliders in the book."""

import pytest

import elastolab as el
from elastolab.presentation.delta import live_explorer, set_viewer
from elastolab.presentation.delta.live import LIVE_CONTROLS
from elastolab.presentation.widgets import CONTROLS


@pytest.fixture
def live(monkeypatch):
    """As in JupyterLab: the kernel runs under a Jupyter server."""
    monkeypatch.setenv("JPY_SESSION_NAME", "chapters/01_base_excited_mass.ipynb")


@pytest.fixture
def book(monkeypatch):
    """As in the book build: no Jupyter server."""
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)


def test_redraws_for_new_values():
    explorer = live_explorer(["solid", "fbc_damping"], after=0.5)
    first = explorer.scene
    explorer.set(mass=0.5, design_mass=0.5)
    assert explorer.scene is not first and "mass 500 g" in explorer.scene.caption
    designed = explorer.scene.moves[1].residual
    explorer.set(design_mass=el.TESTBED.mass)  # FBC damping designed for 281 g, carrying 500 g
    mismatched = explorer.scene.moves[1].residual
    assert designed < 1e-6 < mismatched
    assert "the designs assume 281 g" in explorer.scene.caption
    explorer.set(duration=0.8)
    assert explorer.scene.moves[0].tcp_profile.duration == 0.8
    assert explorer.values == {"mass": 0.5, "design_mass": el.TESTBED.mass, "duration": 0.8}


def test_sliders_are_the_2d_explorers_controls(live):
    explorer = live_explorer(["solid"], after=0.2)
    box = explorer.widget
    sliders = box.children[0].children
    assert len(sliders) == len(LIVE_CONTROLS)
    for slider, name in zip(sliders, LIVE_CONTROLS):
        spec = CONTROLS[name]
        assert (slider.min, slider.max, slider.step) == (spec.low, spec.high, spec.step)
        assert slider.description == f"{spec.label} ({spec.unit})"
    sliders[0].value = 0.4  # moving a slider redraws
    assert explorer.values["mass"] == 0.4 and "mass 400 g" in explorer.scene.caption
    shown = box.children[1].outputs[0]["data"]["text/html"]
    assert shown.startswith('<div class="elastolab-scenes"') and " srcdoc=" in shown  # inline viewer, live
    assert "application/vnd.jupyter.widget-view+json" in explorer._repr_mimebundle_()


def test_book_shows_a_note_instead_of_dead_sliders(book):
    explorer = live_explorer(["solid"], after=0.2)
    bundle = explorer._repr_mimebundle_()
    assert set(bundle) == {"text/html", "text/plain"}
    assert "needs a running kernel" in bundle["text/html"] and "<input" not in bundle["text/html"]
    assert "plant mass m 0.05–1 kg" in bundle["text/html"] and "motion time T 0.2–2 s" in bundle["text/html"]
    assert explorer._sliders is None  # no widget made, so no widget state saved in the page
    try:
        set_viewer("inline")  # e.g. VS Code, which may not set JPY_SESSION_NAME
        assert "application/vnd.jupyter.widget-view+json" in explorer._repr_mimebundle_()
    finally:
        set_viewer("auto")


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"duration": 5}, r"duration must be in \[0.2, 2\] s \(the explorer's safe range\); got 5"),
        ({"duration": 0.1}, r"duration must be in \[0.2, 2\] s"),
        ({"design_mass": 2.0}, r"design_mass must be in \[0.05, 1\] kg"),
        ({"load": el.TESTBED.with_mass(2.0)}, r"load.mass must be in \[0.05, 1\] kg"),
        ({"duration": None}, r"duration must be a number in \[0.2, 2\] s; got None"),
        ({"duration": "0.4"}, r"duration must be a number in \[0.2, 2\] s; got .0.4."),
        ({"design_mass": True}, r"design_mass must be a number in \[0.05, 1\] kg; got True"),
        ({"load": None}, "load must be an ElasticLoad"),
        ({"methods": None}, "methods must be a non-empty"),
        ({"view": "close"}, "view must be a SceneView"),
        ({"slow_motion": 2}, "slow_motion: drawing options go into view"),
    ],
)
def test_out_of_range_or_bad_start_values_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        live_explorer(**kwargs)


def test_set_refuses_and_keeps_the_last_good_values():
    explorer = live_explorer(["solid"], after=0.2)
    scene = explorer.scene
    with pytest.raises(ValueError, match=r"mass must be in \[0.05, 1\] kg"):
        explorer.set(mass=3.0)
    with pytest.raises(ValueError, match="set\\(\\) takes mass, design_mass, duration; got stiffness"):
        explorer.set(stiffness=500.0)
    assert explorer.scene is scene and explorer.values["mass"] == el.TESTBED.mass
