"""elastolab: moving elastically coupled objects fast without leaving them swinging.

The package behind the course that reproduces Kaczor et al., "Trajectory
Optimization for the Handling of Elastically Coupled Objects via
Reinforcement Learning and Flatness-Based Control".

Examples
--------
>>> import elastolab as el
>>> load = el.ElasticLoad(mass=0.281, stiffness=702.0, damping=0.135)
>>> ref = el.rest_to_rest(distance=0.55, duration=0.4)
>>> u = el.design("fbc_damping", ref, load)
>>> el.residual_acceleration(u, plant=load, window=1.0) < 1e-6
True
"""

from .design import METHODS, design, solid
from .flatness import (
    fbc,
    fbc_damping,
    flat_output_trajectory,
    object_from_flat_output,
    tcp_from_flat_output,
)
from .load import TESTBED, ElasticLoad
from .metrics import reduction, residual_acceleration, residual_floor, undamped_residual
from .simulator import ExactSolution, Response, simulate
from .trajectory import Trajectory, rest_to_rest

__version__ = "0.1.0"

__all__ = [
    "ElasticLoad",
    "TESTBED",
    "Trajectory",
    "rest_to_rest",
    "ExactSolution",
    "Response",
    "simulate",
    "METHODS",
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
]
