"""Animated 3D views of whole moves: the robot carries the load, the simulator drives the spring.

For each design method the TCP follows u(t) along the paper's straight
0.55 m move through the centre of the work envelope; the exact simulator
gives the object's deflection y - u, which bends the drawn spring.  The
clip starts ``lead`` s before the move and ends ``after`` s after arrival
(the residual swing), and plays in real time or slowed down.

Scenes are built offline (:class:`~elastolab.delta.recorder.SceneRecorder`):
no meshcat server is started, so nothing listens on the network and nothing
is left running.  Displayed, a scene is an ``<iframe srcdoc=...>``; its
viewer script is

* ``"shared"``: ``../meshcat/main.min.js``, the book's one copy (see
  :func:`~elastolab.delta.recorder.install_viewer`), right for chapter pages;
* ``"inline"``: meshcat's 853 KB bundle inside the page, right for live
  Jupyter, where no such file is served;
* ``"auto"`` (default): inline when the kernel runs under a Jupyter server
  (it sets ``JPY_SESSION_NAME``), shared otherwise (the book build).

:func:`set_viewer` changes the default (e.g. for VS Code, which may not set
``JPY_SESSION_NAME``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .. import _validation as check
from ..design import METHODS, design
from ..load import TESTBED, ElasticLoad
from ..metrics import residual_acceleration
from ..simulator import ExactSolution
from ..trajectory import Trajectory, rest_to_rest
from .geometry import D4_1100, DeltaGeometry
from .recorder import SceneRecorder, iframe, keyframe_track
from .scene import LoadDrawing, add_robot, pose_robot, robot_poses, set_camera

__all__ = ["Move", "MoveScene", "animate_moves", "show_move", "compare_moves", "set_viewer", "METHOD_COLORS"]

METHOD_COLORS = {"solid": 0xD9534F, "fbc": 0xF0AD4E, "fbc_damping": 0x3FA34D, "dqn": 0x8E6CC7,
                 "zv": 0x00A5A5, "zv_equal_time": 0x006666, "zvd": 0x8C510A, "zvd_equal_time": 0xC49A6C,
                 "ei": 0xB8A000, "ei_equal_time": 0x7A6A00, "fbc_robust": 0x332288}
"""Colour of the mass for each method (others get grey); the methods added with the shapers
carry the same colours as in the 2D figures (:data:`elastolab._plotstyle.METHOD_COLORS`)."""

_COLOR_NAMES = {0xD9534F: "red", 0xF0AD4E: "orange", 0x3FA34D: "green", 0x8E6CC7: "purple", 0x777777: "grey",
                0x00A5A5: "teal", 0x006666: "dark teal", 0x8C510A: "brown", 0xC49A6C: "tan",
                0xB8A000: "gold", 0x7A6A00: "olive", 0x332288: "indigo"}
_ROBOT_RATE = 60.0  # Hz: keyframes of the arms (linear interpolation in between)
_SPRING_KEYS_PER_PERIOD = 16
_SPACING = 1.7  # m between robots side by side
_LOOPS = 10_000  # the clip repeats (practically) forever; the viewer's reset/play restart it
_viewer_default = "auto"


def set_viewer(mode: str) -> None:
    """Default viewer script for new displays: "auto", "inline", "shared" or a URL."""
    global _viewer_default
    if not isinstance(mode, str) or not (mode in ("auto", "inline", "shared") or mode.endswith(".js")):
        raise ValueError(f"mode must be 'auto', 'inline', 'shared' or a URL ending in .js; got {mode!r}")
    _viewer_default = mode


def _resolve(viewer) -> str:
    viewer = _viewer_default if viewer is None else viewer
    if viewer == "auto":
        return "inline" if os.environ.get("JPY_SESSION_NAME") else "shared"
    return viewer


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
        Colour of the mass (0xRRGGBB).
    """

    method: str
    tcp_profile: Trajectory
    spring_times: np.ndarray
    deflection: np.ndarray
    residual: float
    color: int


class MoveScene:
    """An animated meshcat scene of one or more robots doing the same move.

    Made by :func:`animate_moves`; displays itself in Jupyter and in the
    built book (``_repr_html_`` gives the iframe).

    Attributes
    ----------
    moves : list of Move
    recorder : SceneRecorder
    caption : str
        The text shown over the scene (method, scale, speed).
    left_out : dict of str to str
        Methods left out because their design failed, with the reason.
    """

    def __init__(self, moves, recorder, caption, height, left_out):
        self.moves = moves
        self.recorder = recorder
        self.caption = caption
        self.height = height
        self.left_out = left_out

    def html(self, viewer=None) -> str:
        """The standalone page (see :meth:`SceneRecorder.html` for ``viewer``)."""
        return self.recorder.html(viewer=_resolve(viewer), overlay=self.caption)

    def iframe(self, viewer=None) -> str:
        """HTML of an iframe holding the page: what a notebook cell displays."""
        return iframe(self.html(viewer), height=self.height)

    def _repr_html_(self) -> str:
        return self.iframe()

    def __repr__(self) -> str:
        methods = ", ".join(m.method for m in self.moves)
        return f"MoveScene({methods}; {len(self.recorder.commands())} meshcat commands)"


def _tcp_path(geometry: DeltaGeometry, distance: float):
    """Start point (m, robot frame) and unit direction of the straight move."""
    direction = np.array([1.0, 0.0, 0.0])
    return geometry.work_centre - 0.5 * distance * direction, direction


def animate_moves(
    methods: Sequence[str] = ("solid",),
    load: ElasticLoad = TESTBED,
    duration: float = 0.4,
    distance: float = 0.55,
    after: float = 1.0,
    design_load: ElasticLoad | None = None,
    slow_motion: float = 1.0,
    deflection_scale: float = 3.0,
    lead: float = 0.3,
    geometry: DeltaGeometry = D4_1100,
    drawing: LoadDrawing = LoadDrawing(),
    camera: str = "robot",
    height: int = 480,
    skip_unavailable: bool = False,
) -> MoveScene:
    """Robots side by side, each moving the load with one design method.

    Parameters
    ----------
    methods : sequence of str
        Names in :data:`elastolab.METHODS`, drawn left to right.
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
    slow_motion : float
        1 plays in real time, 4 four times slower, ... (> 0).  The viewer's
        Animations ▸ timeScale control changes it further.
    deflection_scale : float
        The spring deflection y - u is drawn this many times larger (> 0).
    lead : float
        Time at rest shown before the move starts, in s (>= 0).
    geometry, drawing
        The robot and the sizes of the drawn spring and mass.
    camera : {"robot", "load"}
        Initial view: the whole robot, or a close-up of the spring and mass
        (the reader can orbit and zoom either way).
    height : int
        Height of the displayed scene in pixels.
    skip_unavailable : bool
        Leave out methods whose design raises ValueError (e.g. "dqn" before
        its trained agent is shipped), naming them and the reason on screen,
        instead of raising.  At least one method must remain.

    Returns
    -------
    MoveScene

    Raises
    ------
    ValueError
        For an unknown method or a bad number, and if the move leaves the
        robot's workspace.

    Examples
    --------
    >>> scene = animate_moves(["solid", "fbc_damping"], after=0.5)
    >>> [m.method for m in scene.moves]
    ['solid', 'fbc_damping']
    >>> scene.moves[1].residual < 1e-6 < scene.moves[0].residual
    True
    """
    if isinstance(methods, str) or len(methods) == 0:
        raise ValueError(f"methods must be a non-empty sequence of names in {list(METHODS)}; got {methods!r}")
    for method in methods:
        check.choice("method", method, METHODS)
    duration = check.positive("duration", duration, "s")
    distance = check.finite("distance", distance, "m")
    after = check.non_negative("after", after, "s")
    slow_motion = check.positive("slow_motion", slow_motion)
    deflection_scale = check.positive("deflection_scale", deflection_scale)
    lead = check.non_negative("lead", lead, "s")
    check.choice("camera", camera, ("robot", "load"))
    if not isinstance(load, ElasticLoad):
        raise ValueError(f"load must be an ElasticLoad; got {type(load).__name__}")
    design_load = load if design_load is None else design_load

    reference = rest_to_rest(distance, duration)
    start, direction = _tcp_path(geometry, distance)
    end = duration + after
    robot_times = np.linspace(-lead, end, int(math.ceil((end + lead) * _ROBOT_RATE)) + 1)
    spring_rate = max(120.0, _SPRING_KEYS_PER_PERIOD * load.natural_frequency_hz)
    spring_times = np.linspace(-lead, end, int(math.ceil((end + lead) * spring_rate)) + 1)

    profiles, left_out = {}, {}
    for method in methods:
        try:
            profiles[method] = design(method, reference, design_load)
        except ValueError as error:
            if not skip_unavailable:
                raise
            left_out[method] = str(error)
    if not profiles:
        raise ValueError(f"methods: no design is available; {left_out}")

    recorder = SceneRecorder()
    moves, clips = [], {}
    for j, (method, u) in enumerate(profiles.items()):
        tcp = start + u(robot_times)[:, None] * direction
        deflection = ExactSolution(u, load)(spring_times).deflection
        try:
            poses = robot_poses(tcp, geometry, deflection_scale * deflection, drawing, load)
        except ValueError as error:
            raise ValueError(f"distance={distance!r} m: the {method} move leaves the robot's workspace ({error})") from None
        residual = residual_acceleration(u, plant=load, window=after) if after > 0 else float("nan")
        color = METHOD_COLORS.get(method, 0x777777)
        moves.append(Move(method, u, spring_times, deflection, residual, color))
        robot = recorder[f"robots/{method}"]
        add_robot(robot, geometry, drawing, load, offset=((j - (len(profiles) - 1) / 2) * _SPACING, 0.0, 0.0),
                  mass_color=color)
        pose_robot(robot, poses, frame=0)
        for path, values in poses.nodes.items():
            times = spring_times if path.startswith("platform/tool/") else robot_times
            tracks = [keyframe_track(prop, times + lead, values[prop])
                      for prop in ("position", "quaternion") if np.ptp(values[prop], axis=0).max() > 0.0]
            if tracks:  # constant properties keep the pose set above
                clips[f"robots/{method}/{path}"] = tracks
    recorder.set_animation(clips, fps=1.0 / slow_motion, play=True, repetitions=_LOOPS)
    width = (len(profiles) - 1) * _SPACING
    tcp_height = drawing.base_height + geometry.work_centre[2]
    if camera == "robot":
        set_camera(recorder, target=[0.0, 0.0, tcp_height + 0.45], position=[0.7, -2.7 - 0.3 * width, 0.6])
    else:  # the load: close to the path of the spring and mass
        set_camera(recorder, target=[0.0, 0.0, tcp_height - 0.08], position=[0.15, -0.8 - 0.55 * width, 0.25])
    caption = _caption(moves, load, distance, duration, after, slow_motion, deflection_scale, design_load, left_out)
    return MoveScene(moves, recorder, caption, height, left_out)


def _caption(moves, load, distance, duration, after, slow_motion, scale, design_load, left_out) -> str:
    speed = "real time" if slow_motion == 1.0 else f"slowed down {slow_motion:g}x"
    mismatch = "" if design_load == load else f" (designed for {design_load.mass * 1e3:.0f} g)"
    lines = [
        f"{distance:g} m in T = {duration:g} s, then {after:g} s at rest; mass {load.mass * 1e3:.0f} g{mismatch}; "
        f"{speed}",
        f"spring deflection y - u drawn {scale:g}x enlarged",
    ]
    order = "left to right: " if len(moves) > 1 else ""
    lines.append(order + ", ".join(
        f"{m.method} ({_COLOR_NAMES.get(m.color, 'grey')}"
        + (f", residual {m.residual:.3g} m/s^2)" if not math.isnan(m.residual) else ")")
        for m in moves
    ))
    lines.extend(f"left out: {name} ({reason})" for name, reason in left_out.items())
    lines.append("Open Controls > Animations: play, pause, reset, timeScale")
    return "\n".join(lines)


def show_move(method: str = "solid", **options) -> MoveScene:
    """One robot doing the paper's move with ``method``; options as :func:`animate_moves`.

    Examples
    --------
    >>> scene = show_move("solid", duration=0.4)
    >>> round(scene.moves[0].residual, 2)       # m/s^2, as in the paper's solid case
    12.94
    """
    return animate_moves((method,), **options)


def compare_moves(methods: Sequence[str] | None = None, **options) -> MoveScene:
    """Robots side by side, one per method; options as :func:`animate_moves`.

    By default every registered method whose design succeeds (a method that
    cannot design yet, like "dqn" before its agent is shipped, is named on
    screen and in ``left_out``); an explicit list raises for such a method.

    Examples
    --------
    >>> scene = compare_moves(["solid", "fbc", "fbc_damping"], after=0.5)
    >>> [round(m.residual, 3) for m in scene.moves][:2]
    [12.942, 0.125]
    """
    if methods is None:
        return animate_moves(tuple(METHODS), skip_unavailable=True, **options)
    return animate_moves(tuple(methods), **options)
