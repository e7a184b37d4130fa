"""Animated 3D views of whole moves: the robot carries the load, the simulator drives the spring.

For each design method the TCP follows u(t) along the paper's straight
0.55 m move through the centre of the work envelope; the exact simulator
gives the object's deflection y - u, which bends the drawn spring,
``deflection_scale`` times enlarged.  The clip starts ``lead`` s before the
move and ends ``after`` s after arrival (the residual swing), and plays in
real time or slowed down.  By default the camera shows the robot in its
frame during the move and then flies in to a close-up of the gripper and
the load; from arrival on, a ribbon below the load traces where the spring
tip was over the window after arrival (same enlargement, time running
down).

Every method gets its own scene (one robot, one ``<iframe>``), drawn in
the method's colour of the 2D figures (:mod:`elastolab.presentation.style`);
the scenes of one call sit side by side where the column is wide enough
and stack on a phone (:mod:`~elastolab.presentation.delta.layout`), and play
in step.

Scenes are built offline (:class:`~elastolab.presentation.delta.recorder.SceneRecorder`):
no meshcat server is started, so nothing listens on the network and nothing
is left running.  The viewer script of a scene is

* ``"shared"``: ``../meshcat/main.min.js``, the book's one copy (see
  :func:`~elastolab.presentation.delta.recorder.install_viewer`), right for
  chapter pages; the scenes then load lazily, when scrolled near;
* ``"inline"``: meshcat's 853 KB bundle inside each scene, right for live
  Jupyter, where no such file is served;
* ``"auto"`` (default): inline when the kernel runs under a Jupyter server
  (it sets ``JPY_SESSION_NAME``), shared otherwise (the book build).

:func:`set_viewer` changes the default (e.g. for VS Code, which may not set
``JPY_SESSION_NAME``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ... import _validation as check
from ...designs.registry import METHODS, design, design_all
from ...evaluation.metrics import residual_acceleration
from ...model.load import TESTBED, ElasticLoad
from ...model.simulator import ExactSolution
from ...model.trajectory import Trajectory, rest_to_rest
from .. import style
from .geometry import D4_1100, DeltaGeometry
from .layout import figures
from .recorder import SceneRecorder, keyframe_track
from .scene import LoadDrawing, add_robot, add_trace, pose_robot, robot_poses, set_background, set_camera, trace_points
from ...model.scenario import PAPER

__all__ = ["SceneView", "Move", "MoveScene", "animate_moves", "show_move", "compare_moves", "set_viewer",
           "keyframes_needed", "KEYFRAME_BUDGET", "CAMERAS"]

KEYFRAME_BUDGET = 20_000
"""Most keyframes one robot's scene may hold (arms and spring together; about
360 bytes each in the page, so about 7 MB at the limit)."""

CAMERAS = ("robot_then_load", "robot", "load")
"""Camera choices: the robot during the move then a close-up of the load, or either throughout."""

_ROBOT_RATE = 60.0  # Hz: keyframes of the arms (linear interpolation in between)
_SPRING_KEYS_PER_PERIOD = 16
_MIN_SPRING_RATE = 120.0  # Hz
_LOOPS = 10_000  # the clip repeats (practically) forever; the viewer's reset/play restart it
_MAX_LEAD = 10.0  # s
_FLIGHT = 0.25  # s of the clip's (simulated) time the camera takes from the robot to the load
_FLIGHT_KEYS = 12
_HALF_FOV = math.radians(75.0 / 2)  # meshcat's perspective camera
_ASPECT = 0.8  # narrowest width/height a scene is framed for (a phone column)
_VIEW = np.array([0.25, -0.95, 0.1]) / np.linalg.norm([0.25, -0.95, 0.1])  # from the target to the camera
_viewer_default = "auto"


def set_viewer(mode: str) -> None:
    """Default viewer script for new displays: "auto", "inline", "shared" or a URL."""
    global _viewer_default
    if not isinstance(mode, str) or not (mode in ("auto", "inline", "shared") or mode.endswith(".js")):
        raise ValueError(f"mode must be 'auto', 'inline', 'shared' or a URL ending in .js; got {mode!r}")
    _viewer_default = mode


def resolve_viewer(viewer=None) -> str:
    """The viewer script a display uses now: ``viewer``, or the default of :func:`set_viewer`."""
    viewer = _viewer_default if viewer is None else viewer
    if viewer == "auto":
        return "inline" if os.environ.get("JPY_SESSION_NAME") else "shared"
    return viewer


@dataclass(frozen=True)
class SceneView:
    """How a scene is drawn and filmed; nothing here changes the physics.

    Parameters
    ----------
    slow_motion : float
        1 plays in real time, 4 four times slower, ... (> 0).  The viewer's
        Animations > timeScale control changes it further.
    deflection_scale : float
        The spring deflection y - u (and the trace) is drawn this many times
        larger (> 0; 20 makes the paper's 5 mm swing 10 cm).
    lead : float
        Time at rest shown before the move starts, in s, 0..10.
    camera : {"robot_then_load", "robot", "load"}
        The robot in context during the move, then a flight to a close-up of
        the gripper and the load after arrival; or one of the two views
        throughout.  The reader can orbit and zoom either way.
    trace_length : float
        Height in m over which the trace below the load spreads the time
        after arrival (> 0).
    height : int
        Height of each displayed scene in pixels, 200..2000.
    geometry : DeltaGeometry
        The robot.
    drawing : LoadDrawing
        Sizes of the drawn spring and mass.

    Examples
    --------
    >>> SceneView(slow_motion=4).deflection_scale
    20.0
    >>> SceneView(camera="top")
    Traceback (most recent call last):
    ...
    ValueError: camera must be one of 'robot_then_load', 'robot', 'load'; got 'top'
    """

    slow_motion: float = 1.0
    deflection_scale: float = 20.0
    lead: float = 0.3
    camera: str = "robot_then_load"
    trace_length: float = 0.3
    height: int = 420
    geometry: DeltaGeometry = D4_1100
    drawing: LoadDrawing = field(default_factory=LoadDrawing)

    def __post_init__(self):
        for name, value in (("slow_motion", check.positive("slow_motion", self.slow_motion)),
                            ("deflection_scale", check.positive("deflection_scale", self.deflection_scale)),
                            ("lead", check.finite("lead", self.lead, "s")),
                            ("trace_length", check.positive("trace_length", self.trace_length, "m"))):
            object.__setattr__(self, name, value)
        if not 0.0 <= self.lead <= _MAX_LEAD:
            raise ValueError(f"lead must be in [0, {_MAX_LEAD:g}] s (time at rest shown before the move); got {self.lead!r}")
        check.choice("camera", self.camera, CAMERAS)
        height = check.integer_at_least("height", self.height, 200)
        if height > 2000:
            raise ValueError(f"height must be an integer in [200, 2000] (px); got {self.height!r}")
        object.__setattr__(self, "height", height)
        check.instance("geometry", self.geometry, DeltaGeometry)
        check.instance("drawing", self.drawing, LoadDrawing)


@dataclass(frozen=True)
class Move:
    """One robot of a scene: the method's TCP profile and what the simulator made of it.

    Attributes
    ----------
    method : str
    tcp_profile : Trajectory
        u(t) in m along the path.
    spring_times : ndarray
        Simulation times (s, 0 = start of the move) of the spring keyframes.
    deflection : ndarray
        y - u in m at ``spring_times`` (exact simulator), before scaling.
    residual : float
        max |y''| over the ``after`` window following arrival, m/s^2
        (NaN if the scene shows no time after arrival).
    color : int
        Colour of the mass and the trace (0xRRGGBB), the method's colour in
        the 2D figures.
    """

    method: str
    tcp_profile: Trajectory
    spring_times: np.ndarray
    deflection: np.ndarray
    residual: float
    color: int


def _residual_text(residual: float) -> str:
    if math.isnan(residual):
        return ""
    return f"residual {residual:.3g} m/s²" if residual >= 1e-3 else "residual < 0.001 m/s²"


class MoveScene:
    """Animated meshcat scenes, one robot each, doing the same move with different methods.

    Made by :func:`animate_moves`; displays itself in Jupyter and in the
    built book (``_repr_html_`` gives the figures).

    Attributes
    ----------
    moves : list of Move
    recorders : list of SceneRecorder
        One scene per move, in the same order.
    view : SceneView
    notes : list of str
        What the scenes share (move, mass, speed, scale, camera), one sentence each.
    left_out : dict of str to str
        Methods left out because their design failed, with the reason.
    info : list of dict
        Per scene, the facts its page publishes (``window.elastolabScene.info``):
        the clip's length, when the robot moves and when the camera flies in
        (playback seconds), the close-up's zoom.
    """

    def __init__(self, moves, recorders, view, notes, left_out, info):
        self.moves = moves
        self.recorders = recorders
        self.view = view
        self.notes = notes
        self.left_out = left_out
        self.info = info

    @property
    def caption(self) -> str:
        """The notes as one text, shown under the scenes."""
        return " ".join(f"{note}." for note in self.notes)

    def figure_caption(self, index: int) -> str:
        """Caption of robot ``index``: method, colour and residual."""
        move = self.moves[index]
        residual = _residual_text(move.residual)
        return (f"{style.label(move.method)} ({style.color_name(move.method)} load)"
                + (f": {residual} after arrival" if residual else ""))

    def legend(self, index: int) -> str:
        """The collapsed "About this scene" text of robot ``index``."""
        return "\n".join([self.figure_caption(index), *self.notes,
                          "Open Controls > Animations: play, pause, reset, timeScale"])

    def page(self, index: int = 0, viewer=None) -> str:
        """The standalone page of robot ``index`` (see :meth:`SceneRecorder.html` for ``viewer``)."""
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(self.moves):
            raise ValueError(f"index must be an integer in [0, {len(self.moves) - 1}]; got {index!r}")
        return self.recorders[index].html(viewer=resolve_viewer(viewer), legend=self.legend(index),
                                          info=self.info[index])

    def html(self, viewer=None) -> str:
        """HTML of the scenes as figures: what a notebook cell displays."""
        viewer = resolve_viewer(viewer)
        n = len(self.moves)
        return figures(
            [self.page(i, viewer) for i in range(n)],
            [self.figure_caption(i) for i in range(n)],
            [f"3D scene: the delta robot moving the load with {style.label(m.method)}" for m in self.moves],
            caption=self.caption, height=self.view.height, lazy=viewer == "shared",
        )

    def _repr_html_(self) -> str:
        return self.html()

    def __repr__(self) -> str:
        methods = ", ".join(m.method for m in self.moves)
        commands = sum(len(r.commands()) for r in self.recorders)
        return f"MoveScene({methods}; {commands} meshcat commands)"


def _key_times(load: ElasticLoad, lead: float, duration: float, after: float):
    """Keyframe times (s, 0 = start of the move) of the arms and of the spring.

    The arms move only during [0, T]: 60 keys a second there, one key at
    each end of the clip.  The spring swings from 0 to the end: 16 keys a
    period of the load, at least 120 a second; one key at the clip's start.
    """
    robot = np.linspace(0.0, duration, math.ceil(duration * _ROBOT_RATE) + 1)
    spring_rate = max(_MIN_SPRING_RATE, _SPRING_KEYS_PER_PERIOD * load.natural_frequency_hz)
    end = duration + after
    spring = np.linspace(0.0, end, math.ceil(end * spring_rate) + 1)
    robot = np.concatenate([[-lead], robot, [end]] if lead > 0 else [robot, [end]])
    robot = robot[np.concatenate([[True], np.diff(robot) > 0])]  # no key twice (after = 0)
    spring = np.concatenate([[-lead], spring]) if lead > 0 else spring
    return robot, spring


def keyframes_needed(load: ElasticLoad, lead: float, duration: float, after: float) -> int:
    """Keyframes of one robot's scene (arms and spring, see :func:`animate_moves`), counted without
    building them.

    Examples
    --------
    >>> from elastolab import TESTBED
    >>> keyframes_needed(TESTBED, lead=0.3, duration=0.4, after=1.0)
    208
    """
    spring_rate = max(_MIN_SPRING_RATE, _SPRING_KEYS_PER_PERIOD * load.natural_frequency_hz)
    return (math.ceil(duration * _ROBOT_RATE) + 3) + (math.ceil((duration + after) * spring_rate) + 2)


def _tcp_path(geometry: DeltaGeometry, distance: float):
    """Start point (m, robot frame) and unit direction of the straight move."""
    direction = np.array([1.0, 0.0, 0.0])
    return geometry.work_centre - 0.5 * distance * direction, direction


def _distance_for(height: float, width: float) -> float:
    """Camera distance (m) at which a region ``height`` x ``width`` m fills the narrowest scene."""
    return 1.15 * max(height, width / _ASPECT) / (2.0 * math.tan(_HALF_FOV))


def _framing(view: SceneView, load: ElasticLoad, end_tcp: np.ndarray, swing: float):
    """(context target, close-up target, camera distance in context, close-up zoom), world frame."""
    drawing, base = view.drawing, view.drawing.base_height
    top = base + 0.3  # the fourth-axis motor
    context = np.array([0.0, 0.0, 0.52 * top])
    distance = _distance_for(top + 0.1, 1.5)
    trace = trace_points([0.0, 0.0], [0.0, 1.0], drawing, load, view.trace_length)
    z_top, z_bottom = end_tcp[2] + 0.04, end_tcp[2] + trace[1, 2] - 0.01
    close = np.array([end_tcp[0], 0.0, base + 0.5 * (z_top + z_bottom)])
    close_distance = _distance_for(z_top - z_bottom, 2.0 * max(swing + drawing.mass_radius, 0.06) + 0.04)
    return context, close, distance, distance / close_distance


def _root_track(times, context, close, zoom, arrival, flight):
    """Keyframes (clip times, positions, scales) of the scene root that fly the camera in."""
    s = np.linspace(0.0, 1.0, _FLIGHT_KEYS)
    ease = s * s * (3.0 - 2.0 * s)
    key_times = np.concatenate([[times[0]], arrival + flight * s, [times[-1]]])
    ease = np.concatenate([[0.0], ease, [1.0]])
    k = np.exp(ease * math.log(zoom))
    target = context + ease[:, None] * (close - context)
    return key_times, -k[:, None] * target, np.repeat(k[:, None], 3, axis=1)


def animate_moves(
    methods: Sequence[str] = ("solid",),
    load: ElasticLoad = TESTBED,
    duration: float = PAPER.duration,
    distance: float = PAPER.distance,
    after: float = 1.0,
    design_load: ElasticLoad | None = None,
    view: SceneView = SceneView(),
    skip_unavailable: bool = False,
) -> MoveScene:
    """One robot per method, each moving the load with that method's design.

    Parameters
    ----------
    methods : sequence of str
        Names in :data:`elastolab.METHODS`, one scene each, in this order.
    load : ElasticLoad
        The plant: the load really carried (mass drawn to scale).
    duration : float
        Motion time T in s, > 0.
    distance : float
        Length of the straight move in m (the paper: 0.55), through the
        centre of the work envelope along x.
    after : float
        Time shown after arrival in s (the residual swing), >= 0.
    design_load : ElasticLoad, optional
        What the designs believe (default: ``load``).
    view : SceneView
        Drawing and camera: slow motion, enlargement, camera, sizes.
    skip_unavailable : bool
        Leave out methods that cannot design here
        (:class:`~elastolab.designs.registry.MethodUnavailable`, e.g. a missing
        optional extra), naming them and the reason on screen, instead of
        raising.  At least one method must remain.

    Returns
    -------
    MoveScene

    Raises
    ------
    ValueError
        For an unknown method, a bad value or type (naming the parameter),
        a clip over :data:`KEYFRAME_BUDGET` keyframes (checked before any
        work), and if the move leaves the robot's workspace.

    Examples
    --------
    >>> scene = animate_moves(["solid", "fbc_damping"], after=0.5)
    >>> [m.method for m in scene.moves]
    ['solid', 'fbc_damping']
    >>> scene.moves[1].residual < 1e-6 < scene.moves[0].residual
    True
    >>> animate_moves(after=1e6)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: after: a clip of 1e+06 s needs 1.3e+08 keyframes a robot; the budget is 20,000 ...
    """
    if isinstance(methods, str) or not isinstance(methods, Sequence) or len(methods) == 0:
        raise ValueError(f"methods must be a non-empty sequence of names in {list(METHODS)}; got {methods!r}")
    for method in methods:
        check.choice("method", method, METHODS)
    check.instance("load", load, ElasticLoad, "an ElasticLoad")
    duration = check.positive("duration", duration, "s")
    distance = check.finite("distance", distance, "m")
    after = check.non_negative("after", after, "s")
    design_load = load if design_load is None else check.instance("design_load", design_load, ElasticLoad,
                                                                  "an ElasticLoad or None")
    check.instance("view", view, SceneView)
    check.instance("skip_unavailable", skip_unavailable, bool, "True or False")
    span = view.lead + duration + after
    needed = keyframes_needed(load, view.lead, duration, after)
    if needed > KEYFRAME_BUDGET:
        raise ValueError(
            f"after: a clip of {span:.3g} s needs {needed:.2g} keyframes a robot; the budget is "
            f"{KEYFRAME_BUDGET:,} (lead + duration + after = {view.lead:g} + {duration:g} + {after:g} s; "
            f"show less time, or a softer load: the spring takes 16 keyframes a period)")

    reference = rest_to_rest(distance, duration)
    geometry, drawing, scale = view.geometry, view.drawing, view.deflection_scale
    start, direction = _tcp_path(geometry, distance)
    robot_times, spring_times = _key_times(load, view.lead, duration, after)
    arrived = spring_times >= duration

    if skip_unavailable:
        profiles, left_out = design_all(methods, reference, design_load)
    else:
        profiles, left_out = {m: design(m, reference, design_load) for m in methods}, {}
    if not profiles:
        raise ValueError(f"methods: no design is available; {left_out}")

    moves, poses = [], []
    for method, u in profiles.items():
        tcp = start + u(robot_times)[:, None] * direction
        deflection = ExactSolution(u, load)(spring_times).deflection
        try:
            poses.append(robot_poses(tcp, geometry, scale * deflection, drawing, load))
        except ValueError as error:
            raise ValueError(f"distance={distance!r} m: the {method} move leaves the robot's workspace ({error})") from None
        residual = residual_acceleration(u, plant=load, window=after) if after > 0 else float("nan")
        moves.append(Move(method, u, spring_times, deflection, residual, style.color_int(method)))

    end_tcp = start + reference.goal * direction
    swing = scale * max(float(np.abs(m.deflection[arrived]).max(initial=0.0)) for m in moves)
    context, close, camera_distance, zoom = _framing(view, load, end_tcp, swing)
    flight = min(_FLIGHT, after)
    tour = view.camera == "robot_then_load" and flight > 0.0
    camera = _Camera(context, close, camera_distance * _VIEW, zoom, flight if tour else 0.0)
    slow = view.slow_motion
    info = {"clip": span * slow, "move": [view.lead * slow, (view.lead + duration) * slow],
            "closeup": [(view.lead + duration) * slow, (view.lead + duration + flight) * slow] if tour else None,
            "zoom": zoom if view.camera != "robot" else 1.0}
    recorders = [_record(move, pose, view, load, robot_times, end_tcp, camera) for move, pose in zip(moves, poses)]
    notes = _notes(load, distance, duration, after, view, design_load, left_out, tour)
    return MoveScene(moves, recorders, view, notes, left_out, [dict(info, method=m.method) for m in moves])


@dataclass(frozen=True)
class _Camera:
    """Where the camera looks (world, m): the robot, the close-up of the load, and the flight between."""

    context: np.ndarray
    close: np.ndarray
    position: np.ndarray
    zoom: float
    flight: float  # s of clip time from arrival to the close-up; 0: no flight


def _record(move: Move, pose, view: SceneView, load: ElasticLoad, robot_times, end_tcp, camera: _Camera):
    """The scene of one robot: parts, keyframes of the arms and the spring, the trace, the camera."""
    recorder = SceneRecorder()
    robot = recorder["robot"]
    add_robot(robot, view.geometry, view.drawing, load, mass_color=move.color)
    pose_robot(robot, pose, frame=0)
    duration = move.tcp_profile.duration
    end = move.spring_times[-1]
    clips = {}
    for path, values in pose.nodes.items():
        times = move.spring_times if path.startswith("platform/tool/") else robot_times
        tracks = [keyframe_track(prop, times + view.lead, values[prop])
                  for prop in ("position", "quaternion", "scale")
                  if prop in values and np.ptp(values[prop], axis=0).max() > 0.0]
        if tracks:  # constant properties keep the pose set above
            clips[f"robot/{path}"] = tracks
    if end > duration:  # the trace of the time after arrival, shown from arrival on
        arrived = move.spring_times >= duration
        progress = (move.spring_times[arrived] - duration) / (end - duration)
        points = trace_points(view.deflection_scale * move.deflection[arrived], progress, view.drawing, load,
                              view.trace_length)
        robot["trace"].set_transform(np.block([[np.eye(3), end_tcp[:, None]], [np.zeros((1, 3)), 1.0]]))
        add_trace(robot["trace"], points, move.color)
        hidden, shown = [1e-3] * 3, [1.0] * 3
        clips["robot/trace"] = [keyframe_track("scale", np.array([0.0, 0.999 * duration, duration, end]) + view.lead,
                                               [hidden, hidden, shown, shown])]
    if view.camera == "load":
        set_camera(recorder, target=camera.close, position=camera.position, zoom=camera.zoom)
    else:
        set_camera(recorder, target=camera.context, position=camera.position)
    if camera.flight > 0.0:
        key_times, root_position, root_scale = _root_track(robot_times, camera.context, camera.close, camera.zoom,
                                                           duration, camera.flight)
        clips["/meshcat"] = [keyframe_track("position", key_times + view.lead, root_position),
                             keyframe_track("scale", key_times + view.lead, root_scale)]
    set_background(recorder)
    recorder.set_animation(clips, fps=1.0 / view.slow_motion, play=True, repetitions=_LOOPS)
    return recorder


def _notes(load, distance, duration, after, view, design_load, left_out, tour) -> list:
    speed = "real time" if view.slow_motion == 1.0 else f"slowed down {view.slow_motion:g}x"
    mismatch = "" if design_load == load else f" (the designs assume {design_load.mass * 1e3:.0f} g)"
    sentences = [
        f"{distance:g} m in T = {duration:g} s, then {after:g} s at rest, mass {load.mass * 1e3:.0f} g{mismatch}, {speed}",
        f"The spring's deflection y − u is drawn {view.deflection_scale:g}x enlarged",
    ]
    if tour:
        sentences.append("The camera shows the robot during the move, then flies in to the gripper and the load")
    if after > 0:
        sentences.append(f"Below each load, from arrival on: where the spring tip was after arrival "
                         f"({view.deflection_scale:g}x enlarged too), time running down ({after:g} s over "
                         f"{view.trace_length * 100:g} cm)")
    sentences.extend(f"Left out: {style.label(name)} ({reason})" for name, reason in left_out.items())
    sentences.append("Drag to orbit, scroll to zoom")
    return sentences


def _checked_options(options: dict) -> dict:
    """``options`` for :func:`animate_moves`; a drawing option given loose points to ``view``."""
    loose = [name for name in options if name in SceneView.__dataclass_fields__]
    if loose:
        given = ", ".join(f"{name}={options[name]!r}" for name in loose)
        raise ValueError(f"{', '.join(loose)}: drawing options go into view, e.g. view=SceneView({given})")
    return options


def show_move(method: str = "solid", **options) -> MoveScene:
    """One robot doing the paper's move with ``method``; options as :func:`animate_moves`.

    Examples
    --------
    >>> scene = show_move("solid", duration=0.4)
    >>> round(scene.moves[0].residual, 2)       # m/s^2, as in the paper's solid case
    12.94
    """
    if not isinstance(method, str):
        raise ValueError(f"method must be one of {', '.join(map(repr, METHODS))}; got {method!r}")
    return animate_moves((method,), **_checked_options(options))


def compare_moves(methods: Sequence[str] | None = None, **options) -> MoveScene:
    """One robot per method, side by side where they fit; options as :func:`animate_moves`.

    By default every registered method whose design succeeds (a method that
    cannot design here, e.g. without its optional extra, is named in the
    caption and in ``left_out``); an explicit list raises for such a method.

    Examples
    --------
    >>> scene = compare_moves(["solid", "fbc", "fbc_damping"], after=0.5)
    >>> [round(m.residual, 3) for m in scene.moves][:2]
    [12.942, 0.125]
    """
    if methods is None:
        return animate_moves(tuple(METHODS), skip_unavailable=True, **_checked_options(options))
    return animate_moves(methods, **_checked_options(options))
