"""The delta robot with the flat spring and mass as a meshcat scene graph.

One robot is a subtree ``/meshcat/<name>`` of a :class:`SceneRecorder`:

* static parts: support frame, base plate, the three arm motors, the
  fourth-axis motor;
* moving parts, posed by :func:`robot_poses` from the TCP position and the
  spring deflection: ``arm<i>`` (upper arms), ``rod<i>a`` / ``rod<i>b``
  (the parallelogram forearm rods), ``platform``, ``shaft_outer`` /
  ``shaft_inner`` (the telescopic fourth-axis shaft), and, below the
  platform, ``platform/tool/spring/<k>`` (the bending beam in segments) and
  ``platform/tool/mass``;
* the swing trace (:func:`add_trace`): the spring tip's drawn positions over
  the time after arrival, a ribbon hanging below the load at the arrival
  point, time running down.

The spring bends in the direction of travel like a cantilever with a tip
load, w(s) = delta (3 (s/l_s)^2 - (s/l_s)^3) / 2, with the tip deflection
delta = ``deflection_scale`` * (y - u): a few millimetres would be
invisible at the robot's scale, so they are drawn enlarged and the scale is
stated on screen.  Each segment is stretched to the chord it spans, so a
large drawn deflection bends the strip without gaps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from ... import _validation as check
from ...model.load import ElasticLoad
from .geometry import DeltaGeometry
from .kinematics import elbows, inverse_kinematics
from .recorder import meshcat_geometry as g

__all__ = ["LoadDrawing", "RobotPoses", "robot_poses", "add_robot", "pose_robot", "trace_points", "add_trace",
           "set_camera", "set_background"]


@dataclass(frozen=True)
class LoadDrawing:
    """Sizes used to draw the test construction of Fig. 1b (approximate).

    Parameters
    ----------
    spring_length : float
        Free length l_s of the flat spring, in m.
    spring_width : float
        Width b of the spring strip, in m.
    youngs_modulus : float
        E of the spring steel, in Pa; with c = E b h^3 / (4 l_s^3) it fixes
        the drawn thickness h for the load's stiffness c.
    density : float
        Density of the mass (steel), in kg/m^3; with ``mass_radius`` it fixes
        the drawn height of the mass cylinder.
    mass_radius : float
        Radius of the mass cylinder, in m.
    segments : int
        Number of straight pieces the bent spring is drawn with.
    base_height : float
        Height of the robot's base plate above the floor, in m.

    Examples
    --------
    >>> from elastolab import TESTBED
    >>> round(1e3 * LoadDrawing().spring_thickness(TESTBED), 2)     # mm
    0.88
    """

    spring_length: float = 0.10
    spring_width: float = 0.02
    youngs_modulus: float = 2.06e11
    density: float = 7850.0
    mass_radius: float = 0.02
    segments: int = 6
    base_height: float = 1.9

    def __post_init__(self):
        for name, unit in (("spring_length", "m"), ("spring_width", "m"), ("youngs_modulus", "Pa"),
                           ("density", "kg/m^3"), ("mass_radius", "m"), ("base_height", "m")):
            object.__setattr__(self, name, check.positive(name, getattr(self, name), unit))
        object.__setattr__(self, "segments", check.integer_at_least("segments", self.segments, 1))

    def spring_thickness(self, load: ElasticLoad) -> float:
        """Strip thickness h (m) for which the cantilever stiffness equals c."""
        return (4.0 * load.stiffness * self.spring_length**3 / (self.youngs_modulus * self.spring_width)) ** (1 / 3)

    def mass_height(self, load: ElasticLoad) -> float:
        """Height (m) of a steel cylinder of the load's mass."""
        return load.mass / (self.density * math.pi * self.mass_radius**2)


_FLANGE = 0.05  # m from the platform centre down to the spring clamp
_TRACE_GAP = 0.015  # m between the resting mass and the top of the swing trace
_GREY, _DARK, _STEEL, _FRAME = 0xD8DCE0, 0x3A3F44, 0x8FA3B8, 0x9AA0A6


def _quaternions(matrices: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations -> (..., 4) quaternions (x, y, z, w) as three.js wants."""
    shape = matrices.shape[:-2]
    return Rotation.from_matrix(matrices.reshape(-1, 3, 3)).as_quat().reshape(shape + (4,))


def _y_onto(direction: np.ndarray, side: np.ndarray) -> np.ndarray:
    """Rotations (..., 3, 3) taking the y axis (meshcat cylinders) onto ``direction``."""
    y = direction / np.linalg.norm(direction, axis=-1, keepdims=True)
    x = np.cross(y, side)
    x = x / np.linalg.norm(x, axis=-1, keepdims=True)
    return np.stack([x, y, np.cross(x, y)], axis=-1)


def _rot_y(angle) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, zero, s], -1), np.stack([zero, one, zero], -1),
                     np.stack([-s, zero, c], -1)], -2)


def _rot_z(angle) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, -s, zero], -1), np.stack([s, c, zero], -1),
                     np.stack([zero, zero, one], -1)], -2)


_X_TO_Z = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # turns y onto z


def _matrix(rotation=np.eye(3), translation=(0.0, 0.0, 0.0)) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = rotation, translation
    return m


@dataclass(frozen=True)
class RobotPoses:
    """Positions (N, 3) and quaternions (N, 4) of the moving nodes, in their parents' frames.

    ``nodes`` maps a node path (relative to the robot) to a dict with keys
    ``"position"`` and ``"quaternion"`` (the spring segments also
    ``"scale"``, their stretch); ``theta`` holds the arm angles (N, 3) in
    rad that produced them.
    """

    nodes: dict
    theta: np.ndarray


def _spring_poses(tip, drawing: LoadDrawing, load: ElasticLoad) -> dict:
    """Segment and mass poses (tool frame) for drawn tip deflections ``tip`` (N,) in m along x."""
    tip = np.asarray(tip, dtype=float)
    n, ls = drawing.segments, drawing.spring_length
    xi = np.linspace(0.0, 1.0, n + 1)
    w = tip[:, None] * (3.0 * xi**2 - xi**3) / 2.0  # (N, n+1)
    nodes = {}
    for k in range(n):
        dw = w[:, k + 1] - w[:, k]
        centre = np.stack([0.5 * (w[:, k] + w[:, k + 1]), np.zeros_like(dw),
                           np.full_like(dw, -_FLANGE - ls * (xi[k] + xi[k + 1]) / 2.0)], -1)
        stretch = np.hypot(dw, ls / n) / (ls / n)
        nodes[f"platform/tool/spring/{k}"] = {
            "position": centre, "quaternion": _quaternions(_rot_y(np.arctan2(-dw, ls / n))),
            "scale": np.stack([np.ones_like(dw), np.ones_like(dw), stretch], -1)}
    slope = np.arctan2(-1.5 * tip / ls, 1.0)  # tip slope of the cantilever line
    half = 0.5 * drawing.mass_height(load)
    down = np.stack([-np.sin(slope), np.zeros_like(slope), -np.cos(slope)], -1)  # Ry(slope) (0,0,-1)
    end = np.stack([tip, np.zeros_like(tip), np.full_like(tip, -_FLANGE - ls)], -1)
    nodes["platform/tool/mass"] = {
        "position": end + half * down, "quaternion": _quaternions(_rot_y(slope) @ _X_TO_Z)}
    return nodes


def robot_poses(tcp, geometry: DeltaGeometry, drawn_deflection=None, drawing=None, load=None) -> RobotPoses:
    """Poses of every moving part for TCP positions ``tcp`` (N, 3) in m (robot frame).

    Parameters
    ----------
    tcp : array_like, shape (N, 3)
        Platform centre, in m, robot frame.
    geometry : DeltaGeometry
    drawn_deflection : array_like, shape (M,), optional
        Tip deflection of the spring *as drawn* (already scaled), in m along
        x; its samples may differ from the TCP's (the spring is sampled
        faster than the arms).  Requires ``drawing`` and ``load``.

    Raises
    ------
    ValueError
        If a TCP position is outside the workspace (from the inverse kinematics).
    """
    theta = inverse_kinematics(tcp, geometry)  # checks tcp and geometry
    tcp = np.atleast_2d(np.asarray(tcp, dtype=float))
    theta = np.atleast_2d(theta)
    if drawn_deflection is not None:
        check.instance("drawing", drawing, LoadDrawing)
        check.instance("load", load, ElasticLoad)
        drawn_deflection = check.real_array("drawn_deflection", drawn_deflection, "m")
    elbow = elbows(theta, geometry)  # (N, 3, 3)
    nodes = {}
    for i in range(3):
        radial, tangent = geometry.radial[i], geometry.tangential[i]
        nodes[f"arm{i}"] = {
            "position": np.broadcast_to(geometry.base_radius * radial, tcp.shape),
            "quaternion": _quaternions(_rot_z(geometry.arm_azimuths[i]) @ _rot_y(theta[:, i])),
        }
        lower = tcp + geometry.platform_radius * radial
        rotation = _quaternions(_y_onto(lower - elbow[:, i], tangent))
        for side, sign in (("a", 0.5), ("b", -0.5)):
            offset = sign * geometry.forearm_spacing * tangent
            nodes[f"rod{i}{side}"] = {"position": 0.5 * (lower + elbow[:, i]) + offset, "quaternion": rotation}
    nodes["platform"] = {"position": tcp, "quaternion": np.tile([0.0, 0.0, 0.0, 1.0], (len(tcp), 1))}
    top = tcp + np.array([0.0, 0.0, 0.02])
    side = np.array([1.0, 0.0, 0.0])
    nodes["shaft_outer"] = {"position": np.zeros_like(tcp), "quaternion": _quaternions(_y_onto(top, side))}
    nodes["shaft_inner"] = {"position": top, "quaternion": _quaternions(_y_onto(-top, side))}
    if drawn_deflection is not None:
        nodes.update(_spring_poses(drawn_deflection, drawing, load))
    return RobotPoses(nodes, theta)


def _trace_top(drawing: LoadDrawing, load: ElasticLoad) -> float:
    """z (m, tool frame) of the trace's top: just below the resting mass."""
    return -_FLANGE - drawing.spring_length - drawing.mass_height(load) - _TRACE_GAP


def trace_points(tip, progress, drawing: LoadDrawing, load: ElasticLoad, length: float) -> np.ndarray:
    """Points (K, 3) of the swing trace in the tool frame at rest, in m.

    Parameters
    ----------
    tip : array_like, shape (K,)
        Drawn (already scaled) tip deflection along x, in m.
    progress : array_like, shape (K,)
        Time after arrival as a fraction of the traced window, 0..1: the
        trace runs down by ``length`` over the window.
    drawing, load
        Fix where the resting mass ends (the trace starts below it).
    length : float
        Height of the whole trace, in m.

    Examples
    --------
    >>> from elastolab import TESTBED
    >>> p = trace_points([0.0, 0.01], [0.0, 1.0], LoadDrawing(), TESTBED, length=0.2)
    >>> p[:, 0].tolist(), round(float(p[0, 2] - p[1, 2]), 6)
    ([0.0, 0.01], 0.2)
    """
    tip, progress = np.asarray(tip, dtype=float), np.asarray(progress, dtype=float)
    z = _trace_top(drawing, load) - length * progress
    return np.stack([tip, np.zeros_like(tip), z], -1)


def add_trace(scene, points: np.ndarray, color: int, width: float = 0.006) -> None:
    """Draw ``points`` (K, 3) as a ribbon ``width`` m wide, and the zero line beside it, into ``scene``.

    The ribbon lies in the x-z plane (the plane of the swing), so the
    default views, which look from -y, see it face on; it is ``width``
    wide across its own direction, so a fast swing stays as visible as
    a slow drift.
    """
    tangent = np.gradient(points, axis=0)
    across = np.stack([-tangent[:, 2], np.zeros(len(points)), tangent[:, 0]], -1)
    length = np.linalg.norm(across, axis=-1, keepdims=True)
    across = np.where(length > 0.0, across / np.where(length > 0.0, length, 1.0), [1.0, 0.0, 0.0])
    half = 0.5 * width * across
    vertices = np.concatenate([points - half, points + half])  # one edge, then the other
    k = np.arange(len(points) - 1)
    n = len(points)
    faces = np.concatenate([np.stack([k, k + n, k + 1], -1), np.stack([k + 1, k + n, k + n + 1], -1)])
    _mesh(scene, "ribbon", g.TriangularMeshGeometry(vertices, faces), color)
    top, bottom = points[0, 2], points[-1, 2]
    _mesh(scene, "zero", g.Box([0.0015, 0.0015, abs(top - bottom)]), _DARK,
          _matrix(translation=[0.0, 0.004, 0.5 * (top + bottom)]), opacity=0.6)


def _mesh(scene, path, geometry, color, transform=np.eye(4), opacity=1.0):
    material = g.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1.0)
    scene[path].set_object(geometry, material)
    scene[path].set_transform(transform)


def add_robot(scene, geometry: DeltaGeometry, drawing: LoadDrawing, load: ElasticLoad,
              offset=(0.0, 0.0, 0.0), mass_color=0xD9534F) -> None:
    """Draw one robot with its spring and mass into ``scene`` (a recorder view).

    The view's root gets the placement (``offset`` in the floor plane plus
    ``drawing.base_height``); :func:`pose_robot` then places the moving parts.
    """
    R, r, L, l = geometry.base_radius, geometry.platform_radius, geometry.upper_arm, geometry.forearm
    h = drawing.base_height
    scene.set_transform(_matrix(translation=np.asarray(offset, dtype=float) + [0.0, 0.0, h]))
    # support frame behind the robot (the default views look from -y): two posts, two beams
    corner = 0.68
    for k, sx in enumerate((1, -1)):
        _mesh(scene, f"frame/post{k}", g.Box([0.06, 0.06, h + 0.12]), _FRAME,
              _matrix(translation=[sx * corner, corner, 0.12 - (h + 0.12) / 2]))
    _mesh(scene, "frame/beam0", g.Box([2 * corner + 0.06, 0.06, 0.06]), _FRAME, _matrix(translation=[0.0, corner, 0.15]))
    _mesh(scene, "frame/beam1", g.Box([0.06, corner, 0.06]), _FRAME, _matrix(translation=[0.0, corner / 2, 0.15]))
    _mesh(scene, "floor", g.Box([2.0 * corner + 0.4, 1.6, 0.02]), 0xE9ECEF, _matrix(translation=[0.0, 0.0, -h - 0.01]))
    _mesh(scene, "base", g.Cylinder(0.05, R + 0.12), _GREY, _matrix(_X_TO_Z, [0.0, 0.0, 0.085]))
    _mesh(scene, "motor4", g.Cylinder(0.16, 0.05), _DARK, _matrix(_X_TO_Z, [0.0, 0.0, 0.19]))
    for i in range(3):
        phi = geometry.arm_azimuths[i]
        _mesh(scene, f"motor{i}", g.Cylinder(0.2, 0.06), _DARK, _matrix(_rot_z(phi), R * geometry.radial[i]))
        _mesh(scene, f"arm{i}/link", g.Box([L, 0.05, 0.06]), _GREY, _matrix(translation=[L / 2, 0.0, 0.0]))
        _mesh(scene, f"arm{i}/elbow", g.Cylinder(geometry.forearm_spacing + 0.03, 0.018), _DARK,
              _matrix(translation=[L, 0.0, 0.0]))
        for side in "ab":
            _mesh(scene, f"rod{i}{side}", g.Cylinder(l, 0.011), 0x2B2B2B)
        _mesh(scene, f"platform/joint{i}", g.Cylinder(geometry.forearm_spacing + 0.03, 0.016), _DARK,
              _matrix(_rot_z(phi), r * geometry.radial[i]))
    _mesh(scene, "platform/plate", g.Cylinder(0.03, r + 0.02), _GREY, _matrix(_X_TO_Z))
    outer, inner = geometry.shaft_outer, geometry.shaft_inner
    _mesh(scene, "shaft_outer/tube", g.Cylinder(outer, 0.022), 0xB0B7BF, _matrix(translation=[0, outer / 2, 0]))
    _mesh(scene, "shaft_inner/tube", g.Cylinder(inner, 0.014), 0x6C757D, _matrix(translation=[0, inner / 2, 0]))
    # the test construction of Fig. 1b: clamp, flat spring (thickness for c), mass (size for m)
    _mesh(scene, "platform/tool/clamp", g.Box([0.03, drawing.spring_width + 0.02, 0.03]), _DARK,
          _matrix(translation=[0.0, 0.0, -_FLANGE + 0.015]))
    thickness = drawing.spring_thickness(load)
    piece = drawing.spring_length / drawing.segments
    for k in range(drawing.segments):
        # drawn 6x thicker than computed (< 1 mm would vanish at this scale), 2 % longer to close gaps
        _mesh(scene, f"platform/tool/spring/{k}", g.Box([6.0 * thickness, drawing.spring_width, 1.02 * piece]), _STEEL)
    _mesh(scene, "platform/tool/mass", g.Cylinder(drawing.mass_height(load), drawing.mass_radius), mass_color)


def pose_robot(scene, poses: RobotPoses, frame: int = 0) -> None:
    """Set every moving node of the robot in ``scene`` to sample ``frame`` of ``poses``."""
    for path, values in poses.nodes.items():
        rotation = Rotation.from_quat(values["quaternion"][frame]).as_matrix()
        if "scale" in values:
            rotation = rotation * values["scale"][frame]  # R @ diag(scale)
        scene[path].set_transform(_matrix(rotation, values["position"][frame]))


def set_camera(scene, target, position, zoom: float = 1.0) -> None:
    """Look at ``target`` from ``target + position / zoom`` (m, world, z up).

    meshcat's orbit controls always turn about the world origin, so the
    scene (everything under ``/meshcat``) is scaled by ``zoom`` about
    ``target`` and shifted to put ``target`` at the origin, and the camera
    is placed at ``position``: the same picture as a camera ``zoom`` times
    closer, with the orbit centred on the target.  Animating the root's
    position and scale (see :func:`~.animation.animate_moves`) moves the
    camera in a clip.  meshcat's grid, which would cut through the robots,
    is hidden (each robot brings its own floor).
    """
    root = np.diag([zoom, zoom, zoom, 1.0])
    root[:3, 3] = -zoom * np.asarray(target, dtype=float)
    scene["/meshcat"].set_transform(root)
    scene["/Grid"].set_property("visible", False)
    scene["/Axes"].set_property("visible", False)
    x, y, z = (float(v) for v in position)
    scene["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])  # y-up camera frame


def set_background(scene, top=(0.94, 0.95, 0.97), bottom=(0.72, 0.75, 0.80)) -> None:
    """A light grey gradient behind the scene (meshcat's default sky blue swallows the blue method)."""
    scene["/Background"].set_property("top_color", list(top))
    scene["/Background"].set_property("bottom_color", list(bottom))
