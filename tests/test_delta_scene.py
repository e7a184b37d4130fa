"""Delta robot scenes: the page, its objects, and animation frames checked against the simulator."""

import html
import json
import re

import numpy as np
import pytest
import umsgpack
from scipy.spatial.transform import Rotation

import elastolab as el
from elastolab.presentation.delta import D4_1100, LoadDrawing, animate_moves, compare_moves, forward_kinematics, show_move
from elastolab.presentation.delta import live_explorer, set_viewer
from elastolab.presentation.delta.recorder import SceneRecorder, iframe, install_viewer, meshcat_geometry, viewer_script_path

G, DRAWING = D4_1100, LoadDrawing()
LEAD = 0.3  # the scenes' default rest before the move, s


def commands(page):
    """Decode the meshcat commands a page replays (msgpack, base64 in a JSON list)."""
    payload = re.search(r"for \(const text of (\[.*?\])\)", page, re.S).group(1)
    import base64

    return [umsgpack.unpackb(base64.b64decode(text)) for text in json.loads(payload)]


def objects(page):
    return {c["path"]: c["object"] for c in commands(page) if c["type"] == "set_object"}


def clips(page):
    (animation,) = [c for c in commands(page) if c["type"] == "set_animation"]
    return {a["path"]: a["clip"] for a in animation["animations"]}, animation["options"]


def track(clip, prop):
    (t,) = [t for t in clip["tracks"] if t["name"] == "." + prop]
    times = np.frombuffer(t["times"].data, dtype=np.float32)
    return times / clip["fps"], np.frombuffer(t["values"].data, dtype=np.float32).reshape(times.size, -1)


@pytest.fixture(scope="module")
def scene():
    return compare_moves(["solid", "fbc", "fbc_damping"], after=1.0, slow_motion=1.0)


@pytest.fixture(scope="module")
def page(scene):
    return scene.html("shared")


def test_page_references_the_one_shared_viewer(page):
    assert page.startswith("<!DOCTYPE html>")
    assert '<script src="../meshcat/main.min.js"' in page
    assert "new MeshCat.Viewer" in page
    assert len(page) < 1_000_000  # three robots, without the 853 KB viewer


def test_inline_page_carries_the_viewer_and_other_urls_pass_through():
    rec = SceneRecorder()
    rec["box"].set_object(meshcat_geometry.Box([0.1, 0.1, 0.1]))
    bundle = viewer_script_path().read_text(encoding="utf-8")
    assert bundle in rec.html("inline") and "<script src=" not in rec.html("inline")
    assert '<script src="/static/main.min.js"' in rec.html("/static/main.min.js")


def test_iframe_srcdoc_round_trips(page):
    frame = iframe(page, height=300)
    srcdoc = re.search(r'srcdoc="([^"]*)"', frame).group(1)
    assert html.unescape(srcdoc) == page and "height: 300px" in frame


@pytest.mark.parametrize("method", ["solid", "fbc", "fbc_damping"])
def test_every_robot_has_its_parts(page, method):
    objs = objects(page)
    root = f"/meshcat/robots/{method}/"
    expected = ["base", "motor4", "floor", "platform/plate", "shaft_outer/tube", "shaft_inner/tube",
                "platform/tool/clamp", "platform/tool/mass"]
    expected += [f"{part}{i}" for i in range(3) for part in ("motor", "rod", "rod")]
    expected = [p for p in expected if not p.startswith("rod")]
    expected += [f"rod{i}{s}" for i in range(3) for s in "ab"] + [f"arm{i}/link" for i in range(3)]
    expected += [f"platform/tool/spring/{k}" for k in range(DRAWING.segments)]
    missing = [p for p in expected if root + p not in objs]
    assert not missing
    rod = objs[root + "rod0a"]["geometries"][0]
    assert rod["type"] == "CylinderGeometry" and rod["height"] == pytest.approx(G.forearm)
    mass = objs[root + "platform/tool/mass"]["geometries"][0]
    # a steel cylinder of the load's mass: volume * density = m
    assert np.pi * mass["radiusTop"] ** 2 * mass["height"] * DRAWING.density == pytest.approx(el.TESTBED.mass)


def test_mass_frames_follow_the_simulated_deflection(scene, page):
    """The drawn spring tip sits scale * (y - u) beside the clamp at every keyframe."""
    animation, options = clips(page)
    assert options["play"] and options["repetitions"] > 1
    scale = 3.0
    half = 0.5 * DRAWING.mass_height(el.TESTBED)
    for move in scene.moves:
        t, position = track(animation[f"/meshcat/robots/{move.method}/platform/tool/mass"], "position")
        _, quaternion = track(animation[f"/meshcat/robots/{move.method}/platform/tool/mass"], "quaternion")
        top = position + Rotation.from_quat(quaternion).apply([0.0, half, 0.0])  # the face on the spring
        times = t - LEAD
        exact = el.simulate(move.tcp_profile, el.TESTBED, t=times).deflection  # independent run
        np.testing.assert_allclose(top[:, 0] / scale, exact, atol=2e-6)
        np.testing.assert_allclose(top[:, 2], -0.05 - DRAWING.spring_length, atol=1e-6)
        assert t[-1] == pytest.approx(move.tcp_profile.duration + 1.0 + LEAD, abs=1e-6)
        # keyframes resolve the swing: >= 16 per period of the load
        assert np.diff(t).max() <= 1.0 / (16 * el.TESTBED.natural_frequency_hz) + 1e-6


def test_residual_swing_differs_as_the_methods_do(scene):
    after_arrival = {m.method: np.abs(m.deflection[m.spring_times > m.tcp_profile.duration]).max()
                     for m in scene.moves}
    assert after_arrival["solid"] > 50 * after_arrival["fbc"] > 50 * after_arrival["fbc_damping"]
    np.testing.assert_allclose([m.residual for m in scene.moves],
                               el.residual_acceleration([m.tcp_profile for m in scene.moves], el.TESTBED))


def test_platform_follows_the_tcp_and_the_arms_agree(scene, page):
    animation, _ = clips(page)
    move = scene.moves[0]
    t, platform = track(animation["/meshcat/robots/solid/platform"], "position")
    start = G.work_centre - [0.275, 0.0, 0.0]
    expected = start + move.tcp_profile(t - LEAD)[:, None] * [1.0, 0.0, 0.0]
    np.testing.assert_allclose(platform, expected, atol=1e-6)
    theta = []
    for i, phi in enumerate(G.arm_azimuths):
        _, q = track(animation[f"/meshcat/robots/solid/arm{i}"], "quaternion")
        local = Rotation.from_euler("z", -phi).as_matrix() @ Rotation.from_quat(q).as_matrix()  # = Ry(theta)
        theta.append(np.arctan2(local[:, 0, 2], local[:, 0, 0]))
    np.testing.assert_allclose(forward_kinematics(np.stack(theta, axis=-1)), platform, atol=2e-5)


def test_parallelogram_rods_end_at_the_platform_joints(scene, page):
    animation, _ = clips(page)
    _, platform = track(animation["/meshcat/robots/fbc/platform"], "position")
    for i in range(3):
        for side, sign in (("a", 0.5), ("b", -0.5)):
            _, p = track(animation[f"/meshcat/robots/fbc/rod{i}{side}"], "position")
            _, q = track(animation[f"/meshcat/robots/fbc/rod{i}{side}"], "quaternion")
            ends = [p + Rotation.from_quat(q).apply([0.0, s * G.forearm / 2, 0.0]) for s in (1, -1)]
            lower = min(ends, key=lambda e: e[0, 2])
            joint = platform + G.platform_radius * G.radial[i] + sign * G.forearm_spacing * G.tangential[i]
            np.testing.assert_allclose(lower, joint, atol=2e-5)


@pytest.mark.parametrize("slow", [1.0, 4.0])
def test_slow_motion_stretches_the_clip(slow):
    page = show_move("fbc_damping", after=0.2, slow_motion=slow).html("shared")
    animation, _ = clips(page)
    assert all(c["fps"] == pytest.approx(1.0 / slow) for c in animation.values())
    assert ("real time" in page) == (slow == 1.0)


def test_caption_states_the_scale_and_the_residuals(scene):
    assert "spring deflection y - u drawn 3x enlarged" in scene.caption
    assert "solid (grey, residual 12.9 m/s^2)" in scene.caption
    assert "drawn 3x enlarged" in scene.html("shared")


def test_default_comparison_has_every_registered_method_that_can_design(monkeypatch):
    monkeypatch.delitem(el.METHODS, "dqn", raising=False)  # its own test below needs its checkpoint
    monkeypatch.setitem(el.METHODS, "late", lambda reference, load: el.fbc(reference, load.with_mass(0.3)))

    def broken(reference, load):
        raise el.MethodUnavailable("no agent here")

    monkeypatch.setitem(el.METHODS, "broken", broken)
    scene = compare_moves(after=0.1)
    assert [m.method for m in scene.moves] == [m for m in el.METHODS if m != "broken"]
    assert "late (sky blue" in scene.caption and "left out: broken (no agent here)" in scene.caption
    assert scene.left_out == {"broken": "no agent here"}
    with pytest.raises(ValueError, match="no agent here"):
        compare_moves(["solid", "broken"])


def test_dqn_robot_when_the_agent_is_shipped():
    if "dqn" not in el.METHODS:
        pytest.skip("no 'dqn' method registered")
    try:
        u = el.design("dqn", el.rest_to_rest(0.55, 0.4), el.TESTBED)
    except ValueError as error:  # e.g. the trained checkpoint is not in elastolab/data yet
        pytest.skip(f"dqn design unavailable: {error}")
    scene = show_move("dqn", after=0.5)
    assert scene.moves[0].residual == pytest.approx(el.residual_acceleration(u, el.TESTBED, window=0.5))
    assert "dqn (purple" in scene.caption


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"methods": ["magic"]}, "method must be one of"),
        ({"methods": []}, "methods must be a non-empty"),
        ({"slow_motion": 0.0}, "slow_motion"),
        ({"duration": -1.0}, "duration"),
        ({"distance": 2.0}, r"distance=2.0 m: the solid move leaves the robot's workspace"),
        ({"camera": "top"}, "camera"),
        ({"load": 0.3}, "load must be an ElasticLoad"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        animate_moves(**kwargs)


def test_viewer_choice(monkeypatch):
    scene = show_move(after=0.1)
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    assert 'src=&quot;../meshcat/main.min.js&quot;' in scene.iframe()  # book build: no Jupyter server
    monkeypatch.setenv("JPY_SESSION_NAME", "chapters/01.ipynb")
    assert "src=&quot;../meshcat" not in scene.iframe() and len(scene.iframe()) > 800_000  # live: inline
    try:
        set_viewer("shared")
        assert "../meshcat/main.min.js" in scene.iframe()
    finally:
        set_viewer("auto")
    with pytest.raises(ValueError, match="mode must be"):
        set_viewer("fast")


def test_install_viewer_copies_the_wheel_bundle(tmp_path):
    target = install_viewer(tmp_path)
    assert target == tmp_path / "meshcat" / "main.min.js"
    assert target.read_bytes() == viewer_script_path().read_bytes()


def test_live_explorer_redraws_for_the_slider_values():
    explorer = live_explorer(["solid", "fbc_damping"], after=0.5)
    first = explorer.scene
    explorer.mass.value = 0.5
    assert explorer.scene is not first and "mass 500 g" in explorer.scene.caption
    designed = explorer.scene.moves[1].residual
    explorer.designs_know_mass.value = False  # fbc_damping now designed for 281 g, carrying 500 g
    mismatched = explorer.scene.moves[1].residual
    assert designed < 1e-6 < mismatched
    explorer.duration.value = 0.8
    assert explorer.scene.moves[0].tcp_profile.duration == 0.8
    html_out = explorer.output.outputs[0]["data"]["text/html"]
    assert html_out.startswith('<div class="elastolab-meshcat"') and "srcdoc=" in html_out
