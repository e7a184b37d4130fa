"""The designs layer: methods that turn a reference and a design load into a TCP trajectory.

* :mod:`.flatness` -- flatness-based feed-forward, approaches 1 and 2 (paper sec. 3.1);
* :mod:`.dqn` -- the Double DQN agent's corrections (paper sec. 3.2);
* :mod:`.stiffening` -- flatness on a stiffening (nonlinear) spring;
* :mod:`.registry` -- :data:`METHODS` and :func:`design`, the one entry point.
"""

from .flatness import (
    fbc,
    fbc_damping,
    flat_output_trajectory,
    object_from_flat_output,
    tcp_from_flat_output,
)
from .registry import METHODS, MethodUnavailable, design, design_all, solid

__all__ = ["METHODS", "MethodUnavailable", "design", "design_all", "solid", "fbc", "fbc_damping",
           "flat_output_trajectory", "tcp_from_flat_output", "object_from_flat_output"]
