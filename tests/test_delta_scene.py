"""Delta robot scenes: the pages, their objects, and animation frames checked against the simulator."""

import base64
import html
import json
import math
import re

import numpy as np
import pytest
import umsgpack
from scipy.spatial.transform import Rotation

import elastolab as el
from elastolab.presentation import style
from elastolab.presentation.delta import (D4_1100, KEYFRAME_BUDGET, DeltaGeometry, LoadDrawing, SceneView, animate_moves,
                                          compare_moves, forward_kinematics, keyframe_track, keyframes_needed,
                                          robot_poses, set_viewer, show_move)
from elastolab.presentation.delta.layout import figures
from elastolab.presentation.delta.recorder import SceneRecorder, install_viewer, meshcat_geometry, viewer_script_path

G, DRAWING, VIEW = D4_1100, LoadDrawing(), SceneView()
LEAD, SCALE = VIEW.lead, VIEW.deflection_scale
FLANGE = 0.05  # m, platform centre to the spring clamp (scene.py)
HALF_FOV, ASPECT = math.radians(37.5), 0.8  # meshcat's camera; the narrowest scene the framing allows for


def commands(page):
    """Decode the meshcat commands a page replays (msgpack, base64 in a JSON list)."""
    payload = re.search(r"for \(const text of (\[.*?\])\)", page, re.S).group(1)
    return [umsgpack.unpackb(base64.b64decode(text)) for text in json.loads(payload)]


def objects(page):
    return {c["path"]: c["object"] for c in commands(page) if c["type"] == "set_object"}


def transforms(page):
    """Path -> 4x4 matrix of every set_transform (meshcat sends them column-major)."""
    return {c["path"]: np.array(c["matrix"], dtype=float).reshape(4, 4).T
            for c in commands(page) if c["type"] == "set_transform"}


def clips(page):
    (animation,) = [c for c in commands(page) if c["type"] == "set_animation"]
    return {a["path"]: a["clip"] for a in animation["animations"]}, animation["options"]


def track(clip, prop):
    """(times in playback seconds, values) of a clip's track."""
    (t,) = [t for t in clip["tracks"] if t["name"] == "." + prop]
    times = np.frombuffer(t["times"].data, dtype=np.float32)
    return times / clip["fps"], np.frombuffer(t["values"].data, dtype=np.float32).reshape(times.size, -1)


def camera_position(page):
    (c,) = [c for c in commands(page) if c["type"] == "set_property" and c["path"].startswith("/Cameras")]
    x, z, minus_y = c["value"]
    return np.array([x, -minus_y, z])


def in_view(points, camera):
    """True where world points (N, 3), seen from ``camera`` looking at the origin, fall inside the frame."""
    forward = -camera / np.linalg.norm(camera)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = points - camera
    depth = rel @ forward
    tan = math.tan(HALF_FOV)
    return (depth > 0) & (np.abs(rel @ up / depth) <= tan) & (np.abs(rel @ right / depth) <= tan * ASPECT)


@pytest.fixture(scope="module")
def scene():
    return compare_moves(["solid", "fbc", "fbc_damping"], after=1.0)


@pytest.fixture(scope="module")
def pages(scene):
    return {m.method: scene.page(i, "shared") for i, m in enumerate(scene.moves)}


def test_pages_reference_the_one_shared_viewer(pages):
    for page in pages.values():
        assert page.startswith("<!DOCTYPE html>")
        assert '<script src="../meshcat/main.min.js"' in page and "new MeshCat.Viewer" in page
        assert len(page) < 300_000  # one robot, without the 853 KB viewer


def test_inline_page_carries_the_viewer_and_other_urls_pass_through():
    rec = SceneRecorder()
    rec["box"].set_object(meshcat_geometry.Box([0.1, 0.1, 0.1]))
    bundle = viewer_script_path().read_text(encoding="utf-8")
    assert bundle in rec.html("inline") and "<script src=" not in rec.html("inline")
    assert '<script src="/static/main.min.js"' in rec.html("/static/main.min.js")


def test_one_lazy_figure_per_method_in_a_wrapping_row(scene, pages):
    block = scene.html("shared")
    assert block.count("<figure") == 3 and block.count("<iframe") == 3
    assert block.count('loading="lazy"') == 3 and "srcdoc=" not in block.replace("data-srcdoc=", "")
    # an origin, hence a process, of its own: a scene drawing does not hold up the page
    assert block.count('sandbox="allow-scripts allow-downloads"') == 3
    assert "frame.dataset.frames = signal.frames" in block  # the scenes' ready signal lands on their iframes
    assert "display: flex; flex-wrap: wrap" in block and "flex: 1 1 300px" in block  # stacked below 2 x 300 px
    assert "IntersectionObserver" in block  # Chromium does not lazy-load srcdoc itself
    stored = [html.unescape(s) for s in re.findall(r'data-srcdoc="([^"]*)"', block)]
    assert stored == [pages[m.method] for m in scene.moves]
    titles = re.findall(r'title="([^"]*)"', block)
    assert titles == [f"3D scene: the delta robot moving the load with {style.label(m.method)}" for m in scene.moves]
    figcaptions = re.findall(r"<figcaption[^>]*>(.*?)</figcaption>", block)
    assert figcaptions[0] == "solid (grey load): residual 12.9 m/s² after arrival"
    assert figcaptions[2] == "FBC damping (blue load): residual &lt; 0.001 m/s² after arrival"  # no noise printed


def test_live_jupyter_fills_srcdoc_at_once(scene):
    block = scene.html("inline")
    assert block.count(" srcdoc=") == 3 and "data-srcdoc" not in block and "<script>\n(function (block)" not in block


def test_figures_refuses_mismatched_lists():
    with pytest.raises(ValueError, match="equally long"):
        figures(["<p>a</p>"], [], ["t"])


@pytest.mark.parametrize("method", ["solid", "fbc", "fbc_damping"])
def test_every_robot_has_its_parts_in_the_method_colour(pages, method):
    objs = objects(pages[method])
    root = "/meshcat/robot/"
    expected = ["base", "motor4", "floor", "platform/plate", "shaft_outer/tube", "shaft_inner/tube",
                "platform/tool/clamp", "platform/tool/mass", "trace/ribbon", "trace/zero"]
    expected += [f"motor{i}" for i in range(3)] + [f"arm{i}/link" for i in range(3)]
    expected += [f"rod{i}{s}" for i in range(3) for s in "ab"]
    expected += [f"platform/tool/spring/{k}" for k in range(DRAWING.segments)]
    assert [p for p in expected if root + p not in objs] == []
    rod = objs[root + "rod0a"]["geometries"][0]
    assert rod["type"] == "CylinderGeometry" and rod["height"] == pytest.approx(G.forearm)
    mass = objs[root + "platform/tool/mass"]
    # a steel cylinder of the load's mass: volume * density = m
    cylinder = mass["geometries"][0]
    assert np.pi * cylinder["radiusTop"] ** 2 * cylinder["height"] * DRAWING.density == pytest.approx(el.TESTBED.mass)
    # one colour per method, the 2D figures' colour
    assert mass["materials"][0]["color"] == style.color_int(method)
    assert objs[root + "trace/ribbon"]["materials"][0]["color"] == style.color_int(method)


def test_mass_frames_follow_the_simulated_deflection_enlarged(scene, pages):
    """The drawn spring tip sits scale * (y - u) beside the clamp at every keyframe."""
    half = 0.5 * DRAWING.mass_height(el.TESTBED)
    assert SCALE >= 20
    for move in scene.moves:
        animation, options = clips(pages[move.method])
        assert options["play"] and options["repetitions"] > 1
        mass = animation["/meshcat/robot/platform/tool/mass"]
        t, position = track(mass, "position")
        _, quaternion = track(mass, "quaternion")
        top = position + Rotation.from_quat(quaternion).apply([0.0, half, 0.0])  # the face on the spring
        times = t - LEAD
        exact = el.simulate(move.tcp_profile, el.TESTBED, t=np.maximum(times, 0.0)).deflection  # independent run
        np.testing.assert_allclose(top[:, 0] / SCALE, exact, atol=2e-7)
        np.testing.assert_allclose(top[:, 2], -FLANGE - DRAWING.spring_length, atol=1e-6)
        assert t[-1] == pytest.approx(move.tcp_profile.duration + 1.0 + LEAD, abs=1e-6)
        # keyframes resolve the swing: >= 16 per period of the load
        assert np.diff(t[1:]).max() <= 1.0 / (16 * el.TESTBED.natural_frequency_hz) + 1e-6


def test_spring_segments_stretch_to_their_chords(scene, pages):
    """Drawn 20x, the strip's pieces would leave gaps; each is stretched to the chord it spans."""
    animation, _ = clips(pages["solid"])
    n, piece = DRAWING.segments, DRAWING.spring_length / DRAWING.segments
    t, mass = track(animation["/meshcat/robot/platform/tool/mass"], "position")
    for k in range(n):
        _, stretch = track(animation[f"/meshcat/robot/platform/tool/spring/{k}"], "scale")
        _, q = track(animation[f"/meshcat/robot/platform/tool/spring/{k}"], "quaternion")
        tilt = Rotation.from_quat(q).apply([0.0, 0.0, 1.0])  # the piece's axis
        np.testing.assert_allclose(stretch[:, :2], 1.0)
        np.testing.assert_allclose(piece * stretch[:, 2] * np.abs(tilt[:, 2]), piece, rtol=1e-5)  # spans its height
    assert stretch[:, 2].max() > 1.05  # the enlargement really bends it


def test_trace_is_the_enlarged_deflection_after_arrival(scene, pages):
    """The ribbon's centre line: x = scale * (y - u) at the times after arrival, running down over trace_length."""
    for move in scene.moves:
        page = pages[move.method]
        ribbon = objects(page)["/meshcat/robot/trace/ribbon"]["geometries"][0]
        vertices = np.frombuffer(ribbon["data"]["attributes"]["position"]["array"].data, dtype=np.float32)
        vertices = vertices.reshape(2, -1, 3)
        centre = vertices.mean(axis=0)
        times = move.spring_times[move.spring_times >= move.tcp_profile.duration]
        exact = el.simulate(move.tcp_profile, el.TESTBED, t=times).deflection  # independent run
        np.testing.assert_allclose(centre[:, 0], SCALE * exact, atol=2e-7)
        drop = centre[0, 2] - centre[:, 2]
        np.testing.assert_allclose(drop, VIEW.trace_length * (times - times[0]) / 1.0, atol=1e-6)
        # hung at the arrival point, below the resting mass
        arrival = transforms(page)["/meshcat/robot/trace"][:3, 3]
        np.testing.assert_allclose(arrival, G.work_centre + [0.275, 0.0, 0.0], atol=1e-12)
        assert centre[0, 2] < -FLANGE - DRAWING.spring_length - DRAWING.mass_height(el.TESTBED)
        # shown from arrival on
        t, scale = track(clips(page)[0]["/meshcat/robot/trace"], "scale")
        shown = scale[:, 0] == 1.0
        assert not shown[t < LEAD + move.tcp_profile.duration - 1e-3].any() and shown[t >= LEAD + 0.4 - 1e-6].all()
    swing = {m.method: np.abs(m.deflection[m.spring_times >= 0.4]).max() * SCALE for m in scene.moves}
    assert swing["solid"] > 0.05 > 0.001 > swing["fbc_damping"]  # 10 cm of drawn swing against none


def test_residual_swing_differs_as_the_methods_do(scene):
    after_arrival = {m.method: np.abs(m.deflection[m.spring_times > m.tcp_profile.duration]).max()
                     for m in scene.moves}
    assert after_arrival["solid"] > 50 * after_arrival["fbc"] > 50 * after_arrival["fbc_damping"]
    np.testing.assert_allclose([m.residual for m in scene.moves],
                               el.residual_acceleration([m.tcp_profile for m in scene.moves], el.TESTBED))


def test_platform_follows_the_tcp_and_the_arms_agree(scene, pages):
    animation, _ = clips(pages["solid"])
    move = scene.moves[0]
    t, platform = track(animation["/meshcat/robot/platform"], "position")
    start = G.work_centre - [0.275, 0.0, 0.0]
    expected = start + move.tcp_profile(np.maximum(t - LEAD, 0.0))[:, None] * [1.0, 0.0, 0.0]
    np.testing.assert_allclose(platform, expected, atol=1e-6)
    assert np.diff(t[1:-1]).max() <= 1 / 60 + 1e-6  # 60 keys a second while the arms move
    theta = []
    for i, phi in enumerate(G.arm_azimuths):
        _, q = track(animation[f"/meshcat/robot/arm{i}"], "quaternion")
        local = Rotation.from_euler("z", -phi).as_matrix() @ Rotation.from_quat(q).as_matrix()  # = Ry(theta)
        theta.append(np.arctan2(local[:, 0, 2], local[:, 0, 0]))
    np.testing.assert_allclose(forward_kinematics(np.stack(theta, axis=-1)), platform, atol=2e-5)


def test_parallelogram_rods_end_at_the_platform_joints(pages):
    animation, _ = clips(pages["fbc"])
    _, platform = track(animation["/meshcat/robot/platform"], "position")
    for i in range(3):
        for side, sign in (("a", 0.5), ("b", -0.5)):
            _, p = track(animation[f"/meshcat/robot/rod{i}{side}"], "position")
            _, q = track(animation[f"/meshcat/robot/rod{i}{side}"], "quaternion")
            ends = [p + Rotation.from_quat(q).apply([0.0, s * G.forearm / 2, 0.0]) for s in (1, -1)]
            lower = min(ends, key=lambda e: e[0, 2])
            joint = platform + G.platform_radius * G.radial[i] + sign * G.forearm_spacing * G.tangential[i]
            np.testing.assert_allclose(lower, joint, atol=2e-5)


def _world(page, robot_points):
    """Robot-frame points -> world (the robot root stands at base_height)."""
    return robot_points + transforms(page)["/meshcat/robot"][:3, 3]


def _root(matrix_or_track, points):
    scale, shift = matrix_or_track
    return scale * points + shift


def test_camera_tour_flies_from_the_robot_to_the_load(scene, pages):
    page = pages["solid"]
    camera = camera_position(page)
    root = transforms(page)["/meshcat"]
    animation, _ = clips(page)
    t, position = track(animation["/meshcat"], "position")
    _, scale = track(animation["/meshcat"], "scale")
    info = scene.info[0]
    assert info["zoom"] > 3 and info["closeup"] == pytest.approx([0.7, 0.95])
    # from the robot (scale 1, the set transform) to the close-up (scale = zoom) during the flight
    assert scale[0] == pytest.approx([1, 1, 1]) and np.allclose(position[0], root[:3, 3], atol=1e-6)
    assert scale[-1] == pytest.approx([info["zoom"]] * 3, rel=1e-6)
    moving = np.flatnonzero(np.abs(np.diff(scale[:, 0])) > 0)
    assert t[moving[0]] >= info["closeup"][0] - 1e-6 and t[moving[-1] + 1] <= info["closeup"][1] + 1e-6
    # in context the whole robot is in the frame: floor corners and the base's top
    robot = np.array([[x, 0.68, z] for x in (-0.68, 0.68) for z in (0.0, DRAWING.base_height + 0.12)]
                     + [[0.0, 0.0, DRAWING.base_height + 0.3]])  # the frame's posts, the top of the base
    assert in_view(_root((1.0, root[:3, 3]), robot), camera).all()
    # in the close-up the gripper, the mass (at its widest drawn swing) and the whole trace are in the frame
    move = scene.moves[0]
    end = G.work_centre + [0.275, 0.0, 0.0] + [0.0, 0.0, DRAWING.base_height]
    after = move.spring_times >= 0.4
    swing = SCALE * move.deflection[after]
    load = end + np.stack([swing, 0 * swing, np.full_like(swing, -FLANGE - DRAWING.spring_length)], -1)
    ribbon = objects(page)["/meshcat/robot/trace/ribbon"]["geometries"][0]
    trace = np.frombuffer(ribbon["data"]["attributes"]["position"]["array"].data, dtype=np.float32).reshape(-1, 3)
    points = np.concatenate([load, end + trace, [end + [0.0, 0.0, 0.03]]])
    assert in_view(_root((scale[-1, 0], position[-1]), points), camera).all()
    # ... and it is a close-up: the trace spans a good part of the frame's height
    depth = np.linalg.norm(camera)
    assert VIEW.trace_length * scale[-1, 0] > 0.4 * 2 * depth * math.tan(HALF_FOV)


@pytest.mark.parametrize("camera", ["robot", "load"])
def test_fixed_cameras_have_no_flight(camera):
    scene = show_move("solid", after=0.5, view=SceneView(camera=camera))
    page = scene.page(0, "shared")
    animation, _ = clips(page)
    assert "/meshcat" not in animation and scene.info[0]["closeup"] is None
    zoom = transforms(page)["/meshcat"][0, 0]
    assert zoom == pytest.approx(1.0 if camera == "robot" else scene.info[0]["zoom"]) and (camera == "robot") == (zoom == 1)
    assert ("flies in" in scene.caption) is False


@pytest.mark.parametrize("slow", [1.0, 4.0])
def test_slow_motion_stretches_the_clip(slow):
    scene = show_move("fbc_damping", after=0.2, view=SceneView(slow_motion=slow))
    animation, _ = clips(scene.page(0, "shared"))
    assert all(c["fps"] == pytest.approx(1.0 / slow) for c in animation.values())
    assert ("real time" in scene.caption) == (slow == 1.0)
    assert scene.info[0]["clip"] == pytest.approx((LEAD + 0.4 + 0.2) * slow)


def test_caption_and_collapsed_legend_state_the_scale(scene, pages):
    assert "The spring's deflection y − u is drawn 20x enlarged." in scene.caption
    assert "(20x enlarged too), time running down (1 s over 30 cm)" in scene.caption
    page = pages["solid"]
    assert '<details id="legend"><summary>About this scene</summary>' in page and "<details open" not in page
    assert "drawn 20x enlarged" in page and "solid (grey load): residual 12.9 m/s²" in page


def test_keyframe_count_is_known_before_building():
    scene = show_move("solid", duration=0.5, after=0.7, view=SceneView(lead=0.2))
    animation, _ = clips(scene.page(0, "shared"))
    robot = track(animation["/meshcat/robot/platform"], "position")[0].size
    spring = track(animation["/meshcat/robot/platform/tool/mass"], "position")[0].size
    assert robot + spring == keyframes_needed(el.TESTBED, lead=0.2, duration=0.5, after=0.7)


@pytest.mark.parametrize("kwargs", [{"after": 1e6}, {"duration": 1e5}, {"load": el.ElasticLoad(stiffness=1e7)}])
def test_clips_over_the_budget_are_refused_before_any_work(monkeypatch, kwargs):
    import elastolab.presentation.delta.animation as animation

    def no_work(*args, **kw):
        raise AssertionError("a design was made before the budget check")

    monkeypatch.setattr(animation, "design", no_work)
    with pytest.raises(ValueError, match=rf"keyframes a robot; the budget is {KEYFRAME_BUDGET:,}"):
        animate_moves(**kwargs)


def test_a_clip_just_within_the_budget_is_built():
    fits = max(a for a in np.arange(100.0, 200.0, 0.5) if keyframes_needed(el.TESTBED, LEAD, 0.4, a) <= KEYFRAME_BUDGET)
    scene = show_move("fbc_damping", after=float(fits))
    assert scene.moves[0].spring_times[-1] == pytest.approx(0.4 + fits)
    with pytest.raises(ValueError, match="the budget is"):
        show_move("fbc_damping", after=float(fits) + 0.5)


def test_default_comparison_has_every_registered_method_that_can_design(monkeypatch):
    monkeypatch.delitem(el.METHODS, "dqn", raising=False)  # its own test below needs its checkpoint
    monkeypatch.setitem(el.METHODS, "late", lambda reference, load: el.fbc(reference, load.with_mass(0.3)))

    def broken(reference, load):
        raise el.MethodUnavailable("no agent here")

    monkeypatch.setitem(el.METHODS, "broken", broken)
    scene = compare_moves(after=0.1)
    assert [m.method for m in scene.moves] == [m for m in el.METHODS if m != "broken"]
    assert "late (dark grey load" in scene.html() and "Left out: broken (no agent here)." in scene.caption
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
    assert "Double DQN (purple load" in scene.figure_caption(0)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: animate_moves(methods=["magic"]), "method must be one of"),
        (lambda: animate_moves(methods=[]), "methods must be a non-empty"),
        (lambda: animate_moves(methods=None), "methods must be a non-empty"),
        (lambda: animate_moves(methods="solid"), "methods must be a non-empty"),
        (lambda: animate_moves(methods=[None]), "method must be one of"),
        (lambda: animate_moves(duration=-1.0), "duration"),
        (lambda: animate_moves(duration=None), "duration must be a finite number"),
        (lambda: animate_moves(duration="0.4"), "duration must be a finite number"),
        (lambda: animate_moves(duration=True), "duration must be a finite number"),
        (lambda: animate_moves(distance=2.0), r"distance=2.0 m: the solid move leaves the robot's workspace"),
        (lambda: animate_moves(distance=None), "distance must be a finite number"),
        (lambda: animate_moves(distance="0.55"), "distance must be a finite number"),
        (lambda: animate_moves(after=True), "after must be a finite number"),
        (lambda: animate_moves(after="1"), "after must be a finite number"),
        (lambda: animate_moves(load=0.3), "load must be an ElasticLoad"),
        (lambda: animate_moves(load=None), "load must be an ElasticLoad"),
        (lambda: animate_moves(design_load="heavy"), "design_load must be an ElasticLoad or None"),
        (lambda: animate_moves(view=None), "view must be a SceneView"),
        (lambda: animate_moves(skip_unavailable="yes"), "skip_unavailable must be True or False"),
        (lambda: SceneView(slow_motion=0.0), "slow_motion"),
        (lambda: SceneView(slow_motion=True), "slow_motion must be a finite number"),
        (lambda: SceneView(deflection_scale=None), "deflection_scale must be a finite number"),
        (lambda: SceneView(deflection_scale="20"), "deflection_scale must be a finite number"),
        (lambda: SceneView(lead=-0.1), r"lead must be in \[0, 10\] s"),
        (lambda: SceneView(lead=11.0), r"lead must be in \[0, 10\] s"),
        (lambda: SceneView(camera="top"), "camera must be one of"),
        (lambda: SceneView(camera=None), "camera must be one of"),
        (lambda: SceneView(height=100), "height must be an integer >= 200"),
        (lambda: SceneView(height=5000), r"height must be an integer in \[200, 2000\]"),
        (lambda: SceneView(height="480"), "height must be an integer"),
        (lambda: SceneView(height=True), "height must be an integer"),
        (lambda: SceneView(trace_length=0.0), "trace_length"),
        (lambda: SceneView(geometry=None), "geometry must be a DeltaGeometry"),
        (lambda: SceneView(drawing="steel"), "drawing must be a LoadDrawing"),
        (lambda: show_move(None), "method must be one of"),
        (lambda: show_move(3), "method must be one of"),
        (lambda: show_move("solid", slow_motion=4), r"slow_motion: drawing options go into view, e.g. "
                                                    r"view=SceneView\(slow_motion=4\)"),
        (lambda: compare_moves(camera="load"), "camera: drawing options go into view"),
        (lambda: compare_moves(True), "methods must be a non-empty"),
        (lambda: compare_moves("solid"), "methods must be a non-empty"),
        (lambda: LoadDrawing(spring_length=True), "spring_length must be a finite number > 0"),
        (lambda: LoadDrawing(segments=None), "segments must be an integer"),
        (lambda: set_viewer(None), "mode must be"),
        (lambda: show_move(after=0.1).page("a"), r"index must be an integer in \[0, 0\]"),
        (lambda: show_move(after=0.1).page(1), r"index must be an integer in \[0, 0\]"),
        (lambda: show_move(after=0.1).html(viewer=3), "viewer must be"),
        (lambda: SceneRecorder().html(legend=None), "legend must be a str"),
        (lambda: SceneRecorder().html(info="x"), "info must be a dict or None"),
        (lambda: keyframe_track(None, [0.0], [[0.0, 0.0, 0.0]]), "prop must be one of"),
        (lambda: keyframe_track("position", None, [[0.0, 0.0, 0.0]]), "times must be an array of finite real"),
        (lambda: keyframe_track("position", [0.0], "abc"), "values must be an array of finite real"),
        (lambda: keyframe_track("quaternion", [0.0], [[0.0] * 3]), r"values must have shape \(1, 4\)"),
        (lambda: install_viewer(None), "destination must be a folder path"),
        (lambda: robot_poses(None, D4_1100), "tcp must be an array of real numbers"),
        (lambda: robot_poses([0.0, 0.0, -1.0], None), "geometry must be a DeltaGeometry"),
        (lambda: robot_poses([0.0, 0.0, -1.0], D4_1100, [0.0], None, el.TESTBED), "drawing must be a LoadDrawing"),
        (lambda: robot_poses([0.0, 0.0, -1.0], D4_1100, "x", DRAWING, el.TESTBED), "drawn_deflection must be"),
        (lambda: DeltaGeometry(base_radius="0.25"), "base_radius must be a finite number > 0"),
        (lambda: DeltaGeometry(joint_min=True), "joint_min must be a finite number"),
    ],
)
def test_bad_arguments_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_viewer_choice(monkeypatch):
    scene = show_move(after=0.1)
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    assert 'src=&quot;../meshcat/main.min.js&quot;' in scene.html()  # book build: no Jupyter server
    monkeypatch.setenv("JPY_SESSION_NAME", "chapters/01.ipynb")
    assert "src=&quot;../meshcat" not in scene.html() and len(scene.html()) > 800_000  # live: inline
    try:
        set_viewer("shared")
        assert "../meshcat/main.min.js" in scene.html()
    finally:
        set_viewer("auto")
    with pytest.raises(ValueError, match="mode must be"):
        set_viewer("fast")


def test_install_viewer_copies_the_wheel_bundle(tmp_path):
    target = install_viewer(tmp_path)
    assert target == tmp_path / "meshcat" / "main.min.js"
    assert target.read_bytes() == viewer_script_path().read_bytes()


def test_page_publishes_its_ready_signal_and_facts(scene, pages):
    page = pages["solid"]
    assert "window.elastolabScene" in page and "postMessage({ elastolabScene: { frames: state.frames" in page
    assert "animator.seek((Date.now() / 1000) % animator.duration)" in page  # scenes of a page play in step
    assert "if (state.frames === 0) inStep();" in page
    info = json.loads(re.search(r"info: (\{.*?\}) \}", page).group(1))
    assert info == json.loads(json.dumps(scene.info[0]))
    assert info["move"] == pytest.approx([LEAD, LEAD + 0.4]) and info["method"] == "solid"
