"""Trajectory design methods: from a reference and the *design* load to a TCP profile.

A design uses what the controller believes about the load; the simulation
uses the plant, the load that is really there.  The two differ in the
mass-mismatch experiments (paper Fig. 5).

A new method is a function ``(reference, load) -> Trajectory`` and one entry
in :data:`METHODS`; every experiment, explorer, 3D scene and the CLI then
offer it.
"""

from __future__ import annotations

from typing import Callable, Dict

from .. import _validation as check
from ..model.load import ElasticLoad
from ..model.trajectory import Trajectory
from .flatness import fbc, fbc_damping
from .robust_flatness import fbc_robust
from .shaping import ei, ei_equal_time, zv, zv_equal_time, zvd, zvd_equal_time

__all__ = ["METHODS", "MethodUnavailable", "design", "design_all", "solid"]


class MethodUnavailable(ValueError):
    """A registered method cannot design here: an optional extra is missing, or it refuses the case."""


def solid(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """The baseline: the reference used as TCP path, the load treated as rigid."""
    return reference.renamed("solid")


def dqn(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """The shipped Double DQN agent's smoothed profile (the paper's state, eq. 17)."""
    from .dqn.agent import shipped_agent

    return shipped_agent("dqn").design(reference, load)


def dqn_markov(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """The shipped Double DQN agent whose observation also carries the reference acceleration."""
    from .dqn.agent import shipped_agent

    return shipped_agent("dqn_markov").design(reference, load)


METHODS: Dict[str, Callable[[Trajectory, ElasticLoad], Trajectory]] = {
    "solid": solid,
    "fbc": fbc,
    "fbc_damping": fbc_damping,
    "dqn": dqn,
    "dqn_markov": dqn_markov,
    "zv": zv,
    "zvd": zvd,
    "ei": ei,
    "zv_equal_time": zv_equal_time,
    "zvd_equal_time": zvd_equal_time,
    "ei_equal_time": ei_equal_time,
    "fbc_robust": fbc_robust,
}
"""Registry of design methods by the names the course and the CLI use."""


def design(method: str, reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """TCP trajectory u(t) of ``method`` for ``reference``, designed for ``load``.

    Parameters
    ----------
    method : str
        A name in :data:`METHODS`: "solid", "fbc", "fbc_damping", "dqn", "dqn_markov", the
        input shapers "zv", "zvd", "ei" (the move arrives the shaper's length
        after T) and their "*_equal_time" variants (the move ends at T), see
        :mod:`elastolab.designs.shaping`, and "fbc_robust" (flatness with a double
        zero at the design frequency, :mod:`elastolab.designs.robust_flatness`).
    reference : Trajectory
        The rest-to-rest reference y_ref(t) for the object.
    load : ElasticLoad
        The design load (what the controller believes is there).

    Raises
    ------
    MethodUnavailable
        If the method needs an optional extra that is not installed.

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest
    >>> u = design("fbc", rest_to_rest(0.55, 0.4), ElasticLoad())
    >>> u.name
    'fbc'
    """
    check.choice("method", method, METHODS)
    if not isinstance(reference, Trajectory):
        raise ValueError(f"reference must be a Trajectory; got {type(reference).__name__}")
    if not isinstance(load, ElasticLoad):
        raise ValueError(f"load must be an ElasticLoad; got {type(load).__name__}")
    try:
        profile = METHODS[method](reference, load)
    except ModuleNotFoundError as error:
        raise MethodUnavailable(
            f"method {method!r} needs the optional package {error.name or error}: "
            'pip install "elastolab[learning]"') from None
    return profile.renamed(method)


def design_all(methods, reference: Trajectory, load: ElasticLoad) -> tuple[dict, dict]:
    """Design every method of ``methods`` that can: ({method: profile}, {method: why not}).

    Only :class:`MethodUnavailable` is collected; any other error (an unknown
    method, a bad reference) raises.

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest
    >>> profiles, failed = design_all(["solid", "fbc"], rest_to_rest(0.55, 0.4), ElasticLoad())
    >>> list(profiles), failed
    (['solid', 'fbc'], {})
    """
    profiles, failed = {}, {}
    for method in methods:
        try:
            profiles[method] = design(method, reference, load)
        except MethodUnavailable as error:
            failed[method] = str(error)
    return profiles, failed
