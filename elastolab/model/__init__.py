"""The model layer: the elastic load, trajectories, the exact simulator and the paper's scenario.

Nothing here knows about design methods, experiments or plots; every other
layer builds on it.
"""

from .load import TESTBED, ElasticLoad
from .scenario import PAPER, Scenario
from .simulator import ExactSolution, Response, simulate
from .trajectory import Trajectory, rest_to_rest

__all__ = ["ElasticLoad", "TESTBED", "Scenario", "PAPER", "Trajectory", "rest_to_rest",
           "ExactSolution", "Response", "simulate"]
