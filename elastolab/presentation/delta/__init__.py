"""The paper's testbed in 3D: a 4-axis delta robot carrying the spring and mass.

Geometry and kinematics of a D4-1100-like delta robot, and meshcat scenes of
it moving the elastic load along any design method's TCP profile, built
offline (no meshcat server is ever started) so that they orbit and play in
the static book as well as in Jupyter.

Examples
--------
>>> from elastolab.presentation import delta
>>> scene = delta.show_move("fbc_damping", after=0.5, view=delta.SceneView(slow_motion=4))
>>> scene.moves[0].residual < 1e-6
True
"""

from .animation import (CAMERAS, KEYFRAME_BUDGET, Move, MoveScene, SceneView, animate_moves, compare_moves,
                        keyframes_needed, set_viewer, show_move)
from .geometry import D4_1100, DeltaGeometry
from .kinematics import SINGULAR_MARGIN, elbows, forward_kinematics, inverse_kinematics, is_reachable
from .live import LiveExplorer, live_explorer
from .recorder import SceneRecorder, install_viewer, keyframe_track, viewer_script_path
from .scene import LoadDrawing, robot_poses

__all__ = [
    "DeltaGeometry",
    "D4_1100",
    "inverse_kinematics",
    "forward_kinematics",
    "elbows",
    "is_reachable",
    "SINGULAR_MARGIN",
    "LoadDrawing",
    "robot_poses",
    "SceneRecorder",
    "keyframe_track",
    "install_viewer",
    "viewer_script_path",
    "SceneView",
    "CAMERAS",
    "KEYFRAME_BUDGET",
    "keyframes_needed",
    "Move",
    "MoveScene",
    "animate_moves",
    "show_move",
    "compare_moves",
    "set_viewer",
    "LiveExplorer",
    "live_explorer",
]
