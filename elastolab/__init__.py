"""elastolab: moving elastically coupled objects fast without leaving them swinging.

The package behind the course that reproduces Kaczor et al., "Trajectory
Optimization for the Handling of Elastically Coupled Objects via
Reinforcement Learning and Flatness-Based Control".

Its layers import downwards only::

    model         load, trajectory, simulator, the paper's scenario
    designs       flatness-based control, the Double DQN, ... (METHODS, design)
    evaluation    residual metric, virtual testbed, experiments, analysis
    presentation  figures, tables, explorers, the meshcat delta robot
    course        exercise checkers and chapter helpers
    cli           python -m elastolab

Examples
--------
>>> import elastolab as el
>>> load = el.ElasticLoad(mass=0.281, stiffness=702.0, damping=0.135)
>>> ref = el.rest_to_rest(distance=0.55, duration=0.4)
>>> u = el.design("fbc_damping", ref, load)
>>> el.residual_acceleration(u, plant=load, window=1.0) < 1e-6
True
"""

import importlib.util as _importlib_util

from .designs import (
    METHODS,
    MethodUnavailable,
    design,
    fbc,
    fbc_damping,
    flat_output_trajectory,
    object_from_flat_output,
    solid,
    tcp_from_flat_output,
)
from .designs.dqn import ENV_ID
from .evaluation.identification import identify
from .evaluation.metrics import reduction, residual_acceleration, residual_floor, undamped_residual
from .model import (
    PAPER,
    TESTBED,
    ElasticLoad,
    ExactSolution,
    Response,
    Scenario,
    Trajectory,
    rest_to_rest,
    simulate,
)

__version__ = "0.1.0"

__all__ = [
    "ElasticLoad",
    "TESTBED",
    "Scenario",
    "PAPER",
    "Trajectory",
    "rest_to_rest",
    "ExactSolution",
    "Response",
    "simulate",
    "METHODS",
    "MethodUnavailable",
    "design",
    "solid",
    "fbc",
    "fbc_damping",
    "flat_output_trajectory",
    "tcp_from_flat_output",
    "object_from_flat_output",
    "residual_acceleration",
    "residual_floor",
    "reduction",
    "undamped_residual",
    "identify",
    "ENV_ID",
]


def _register_environment() -> None:
    """Register the Gymnasium environment by id (the one import side effect of the package).

    Registration stores the entry point as a string: neither the environment
    module nor torch is imported until ``gymnasium.make`` is called.
    """
    if _importlib_util.find_spec("gymnasium") is None:
        return
    import gymnasium

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="elastolab.designs.dqn.env:ElasticHandlingEnv")


_register_environment()
