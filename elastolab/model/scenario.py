"""The paper's handling task, written once: the move, the control loop and the evaluation grid.

Every function of the package that has a "paper default" (the 0.55 m move,
T = 0.4 s, the 10 ms control step of the Double DQN, the 1 s window after
arrival, the motion times of Fig. 4 and the masses of Fig. 5) takes it from
:data:`PAPER`, so the scenario is changed in one place.

Examples
--------
>>> PAPER.distance, PAPER.duration, PAPER.load.mass
(0.55, 0.4, 0.281)
>>> PAPER.motion_times
(0.4, 0.5, 0.6, 0.7, 0.8)
"""

from __future__ import annotations

from dataclasses import dataclass

from .load import TESTBED, ElasticLoad

__all__ = ["Scenario", "PAPER"]


@dataclass(frozen=True)
class Scenario:
    """The paper's pick-and-place move and how it is evaluated (paper sec. 3.2 and 4).

    Attributes
    ----------
    load : ElasticLoad
        The identified testbed load (c = 702 N/m, d = 0.135 N s/m, m = 0.281 kg).
    distance : float
        Length of the linear move in m (0.55).
    duration : float
        Motion time T in s the agent is trained for and Figs. 3 and 5 use (0.4).
    window : float
        Length in s of area II, the time after arrival in which the residual
        acceleration is measured (1.0; the paper does not state it).
    control_step : float
        Time in s each Double DQN action is held (0.01; not stated in the paper).
    settling_time : float
        Window in s after T whose swing the agent's last reward pays for (0.2).
    motion_times : tuple of float
        Fig. 4's motion times in s.
    plant_masses : tuple of float
        Fig. 5's masses on the spring in kg; every design believes ``load.mass``.
    runs : int
        Recorded movements per case (10).
    """

    load: ElasticLoad = TESTBED
    distance: float = 0.55
    duration: float = 0.4
    window: float = 1.0
    control_step: float = 0.01
    settling_time: float = 0.2
    motion_times: tuple = (0.4, 0.5, 0.6, 0.7, 0.8)
    plant_masses: tuple = (0.098, 0.150, 0.200, 0.281, 0.350, 0.450)
    runs: int = 10


PAPER = Scenario()
"""The scenario of Kaczor et al.: the defaults of every function in the package."""
