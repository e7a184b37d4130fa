"""The static explorer's data: elastolab's numbers at every slider position, signals within the stated error.

There is no interpolation to bound: each position of a static slider is a grid
node, and the residual shown there is elastolab's, rounded to float32 (checked
bit for bit below).  The drawn signals are the stored case nearest to the
sliders (the page names it), quantised to int8 with a scale per part: the
error is at most 1/254 of that part's largest |value| (checked below against
the simulator).
"""

import base64
import html
import json
import re

import numpy as np
import pytest

import elastolab as el
from elastolab.presentation import static_explorer as st
from elastolab.presentation.exploration import MOTION_SAMPLES, signal_times

SMALL = {"mass": (0.05, 0.098, 0.281, 0.45), "duration": (0.3, 0.4, 0.6), "design_mass": (0.098, 0.281, 0.6)}


@pytest.fixture(scope="module")
def mismatch():
    return st.StaticExplorer(["solid", "fbc", "fbc_damping"], ["mass", "duration", "design_mass"], nodes=SMALL)


@pytest.fixture(scope="module")
def matched():
    """The real grid (25 x 25) of a chapter-1-like explorer."""
    return st.StaticExplorer(["solid", "fbc_damping"], ["mass", "duration", "stiffness", "damping"])


def _decode(b64, dtype):
    return np.frombuffer(base64.b64decode(b64), dtype=dtype)


def test_grid_has_the_papers_cases_and_enough_positions():
    assert len(st.NODES["mass"]) >= 25 and len(st.NODES["duration"]) >= 25
    for mass in el.PAPER.plant_masses:
        assert mass in st.NODES["mass"]
    assert el.PAPER.load.mass in st.NODES["design_mass"]
    for duration in el.PAPER.motion_times:
        assert duration in st.NODES["duration"]
    steps = np.asarray(st.NODES["duration"]) / el.PAPER.control_step
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-9)  # the Double DQN can design them


def test_residuals_are_elastolabs_at_every_node(mismatch):
    for method in mismatch.methods:
        dims = mismatch.dims[method]
        grid = mismatch.residuals[method]
        assert grid.dtype == np.float32 and grid.shape == tuple(len(SMALL[a]) for a in dims)
        for index in np.ndindex(grid.shape):
            values = {a: SMALL[a][i] for a, i in zip(dims, index)}
            design_mass = values.get("design_mass", el.TESTBED.mass)
            u = el.design(method, el.rest_to_rest(0.55, values["duration"]), el.TESTBED.with_mass(design_mass))
            exact = el.residual_acceleration(u, el.TESTBED.with_mass(values["mass"]))
            assert grid[index] == np.float32(exact), (method, values)


def test_solid_does_not_depend_on_the_design_mass(mismatch):
    assert mismatch.dims["solid"] == ("mass", "duration")
    assert mismatch.dims["fbc"] == ("mass", "duration", "design_mass")


def test_the_chapter_2_case_is_in_the_book(mismatch):
    """98 g on the spring, designs for 281 g, T = 0.4 s: FBC overtakes solid (chapter 2, paper Fig. 5)."""
    r = {m: mismatch.residuals[m] for m in mismatch.methods}
    i, j, k = (mismatch.node_index(a, v) for a, v in (("mass", 0.098), ("duration", 0.4), ("design_mass", 0.281)))
    assert r["fbc"][i, j, k] > r["solid"][i, j]
    m = mismatch.node_index("mass", 0.281)
    assert r["fbc_damping"][m, j, k] < 1e-6 < r["fbc"][m, j, k] < r["solid"][m, j]


def test_real_grid_matches_at_the_paper_case(matched):
    assert matched.shape == (25, 25) and matched.live_only == ["stiffness", "damping"]
    i, j = matched.node_index("mass", 0.281), matched.node_index("duration", 0.4)
    assert float(matched.residuals["solid"][i, j]) == pytest.approx(12.94, abs=0.01)
    assert matched.residuals["fbc_damping"][i, j] < 1e-6
    assert np.all(np.isfinite(matched.residuals["solid"]))


@pytest.mark.parametrize("method", ["solid", "fbc"])
def test_signals_within_the_stated_quantisation_error(mismatch, method):
    data = mismatch.data()["signals"]
    stored, dims = data["methods"][method], mismatch.dims[method]
    shape = tuple(len(mismatch.signal_nodes[a]) for a in dims)
    samples = data["samples"]
    codes = _decode(stored["acceleration"], np.int8).reshape(shape + (samples,))
    scales = _decode(stored["acceleration_scale"], np.float32).reshape(shape + (2,))
    for index in np.ndindex(shape):
        values = {a: SMALL[a][mismatch.signal_nodes[a][i]] for a, i in zip(dims, index)}
        u = el.design(method, el.rest_to_rest(0.55, values["duration"]),
                      el.TESTBED.with_mass(values.get("design_mass", el.TESTBED.mass)))
        t = signal_times(values["duration"])
        exact = el.simulate(u, el.TESTBED.with_mass(values["mass"]), t).acceleration
        decoded = codes[index] / 127.0 * np.repeat(scales[index], [MOTION_SAMPLES, samples - MOTION_SAMPLES])
        for part in (slice(0, MOTION_SAMPLES), slice(MOTION_SAMPLES, samples)):
            bound = np.max(np.abs(exact[part])) / 254.0 * (1 + 1e-6) + 1e-12
            assert np.max(np.abs(decoded[part] - exact[part])) <= bound


def test_signal_subset_fits_its_budget_and_keeps_the_paper_cases():
    small = st.StaticExplorer(["solid", "fbc"], ["mass", "duration"], signal_budget=40_000)
    kept = small.signal_nodes
    assert len(kept["mass"]) < 25 and len(kept["duration"]) < 25
    stored_masses = np.asarray(st.NODES["mass"])[kept["mass"]]
    for mass in (0.098, 0.281, 0.45):
        assert mass in stored_masses
    assert 0.4 in np.asarray(st.NODES["duration"])[kept["duration"]]
    data = small.data()["signals"]
    size = sum(len(base64.b64decode(v)) for m in data["methods"].values() for k, v in m.items()
               if not k.endswith("dims"))
    assert size <= 40_000
    # every slider node maps to the stored node nearest in value
    for axis in ("mass", "duration"):
        values, stored = np.asarray(st.NODES[axis]), np.asarray(st.NODES[axis])[kept[axis]]
        for i, k in enumerate(data["nearest"][axis]):
            assert abs(stored[k] - values[i]) == np.min(np.abs(stored - values[i]))


def test_html_has_labelled_range_inputs_with_readouts(mismatch):
    page = mismatch.html("ex-1")
    inputs = re.findall(r'<input type="range" id="([^"]+)"[^>]*max="(\d+)" step="1"', page)
    assert [i for i, _ in inputs] == ["ex-1-mass", "ex-1-duration", "ex-1-design_mass"]
    for ident, top in inputs:
        assert f'<label for="{ident}">' in page and f'<output for="{ident}"' in page
        assert int(top) == len(SMALL[ident.split("-")[-1]]) - 1
    assert 'aria-valuetext="281 g"' in page and "plant mass m (g)" in page and "motion time T (s)" in page
    assert '<label for="ex-1-method">method drawn</label>' in page
    payload = json.loads(re.search(r'<script type="application/json" class="elx-data">(.*?)</script>', page,
                                   re.S).group(1))
    assert [m["name"] for m in payload["methods"]] == ["solid", "fbc", "fbc_damping"]
    assert payload["selected"] == "fbc_damping"


def test_placeholder_round_trip():
    text = st.placeholder(["solid", "fbc"], ["mass", "duration"], 0.55, 1.0)
    attribute = re.search(r'data-spec="([^"]*)"', text).group(1)
    assert st.spec_from_placeholder(attribute) == {"methods": ["solid", "fbc"], "controls": ["mass", "duration"],
                                                   "distance": 0.55, "window": 1.0}
    assert "</" not in html.unescape(attribute)


@pytest.mark.parametrize("kwargs, match", [
    ({"methods": []}, "methods must name"),
    ({"methods": ["nothing"]}, "method must be one of"),
    ({"controls": ["colour"]}, "controls must be one of"),
    ({"window": 0.0}, "window must be"),
    ({"nodes": {"mass": (0.3, 0.2)}}, r"nodes\['mass'\] must be at least 2 increasing"),
    ({"nodes": {"duration": (0.1, 0.4)}}, r"nodes\['duration'\] must be in \[0.2, 2\]"),
    ({"signal_budget": 0}, "signal_budget must be an integer >= 1"),
    ({"signal_budget": 1000}, r"signal_budget must be >= \d+ bytes"),
])
def test_bad_arguments_are_refused(kwargs, match):
    args = {"methods": ["solid"], "controls": ["mass", "duration"]} | kwargs
    with pytest.raises(ValueError, match=match):
        st.StaticExplorer(args.pop("methods"), args.pop("controls"), **args)
