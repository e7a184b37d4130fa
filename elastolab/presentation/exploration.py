"""What an explorer computes, apart from how it is drawn: one case, every method's residual, two signals.

Both explorers use this module: the live one (:mod:`.widgets`, ipywidgets in
Jupyter) for the case its sliders set, the static one
(:mod:`.static_explorer`, the built book) for every case of its grid.  A
*case* is a plant, the load the designs believe, and a motion time; for it
every method is designed (through a bounded cache), its residual acceleration
after arrival computed exactly, and the drawn signals simulated at the plotted
samples only.

Examples
--------
>>> designs = DesignCache(size=8)
>>> case = Case(mass=0.098, duration=0.4, design_mass=0.281)
>>> result = evaluate(case, ["solid", "fbc"], designs)
>>> result.residuals["fbc"] > result.residuals["solid"]   # a light plant defeats FBC
True
>>> len(designs)
2
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field, replace
from numbers import Real

import numpy as np

from .. import _validation as check
from ..designs.registry import design
from ..evaluation.metrics import residual_acceleration
from ..model.load import TESTBED, ElasticLoad
from ..model.scenario import PAPER
from ..model.simulator import simulate
from ..model.trajectory import Trajectory, rest_to_rest

__all__ = ["Control", "CONTROLS", "Case", "DesignCache", "Evaluation", "evaluate", "first_drawn",
           "signal_times", "signals", "MOTION_SAMPLES", "WINDOW_SAMPLES"]


@dataclass(frozen=True)
class Control:
    """A slider's quantity, unit and safe range [low, high]."""

    label: str
    unit: str
    low: float
    high: float
    default: float
    step: float

    def checked(self, name: str, value) -> float:
        """``value`` as float, or ValueError naming ``name``, the value and the range (a bool or a string is no number)."""
        if isinstance(value, bool) or not isinstance(value, Real):
            raise ValueError(f"{name} must be a number in [{self.low:g}, {self.high:g}] {self.unit}; got {value!r}")
        value = check.finite(name, value, self.unit)
        if not self.low <= value <= self.high:
            raise ValueError(
                f"{name} must be in [{self.low:g}, {self.high:g}] {self.unit} "
                f"(the explorer's safe range); got {value:g}"
            )
        return value


CONTROLS = {
    "mass": Control("plant mass m", "kg", 0.05, 1.0, TESTBED.mass, 0.001),
    "duration": Control("motion time T", "s", 0.2, 2.0, PAPER.duration, 0.01),
    "design_mass": Control("design mass", "kg", 0.05, 1.0, TESTBED.mass, 0.001),
    "stiffness": Control("stiffness c", "N/m", 100.0, 3000.0, TESTBED.stiffness, 1.0),
    "damping": Control("damping d", "N s/m", 0.0, 2.0, TESTBED.damping, 0.005),
}
"""The explorers' controls.  The mass range holds the paper's 98-450 g; the
motion time starts at 0.2 s, half the fastest motion of the paper."""

MOTION_SAMPLES = 60
"""Plotted samples of the signals during the motion, [0, T]."""
WINDOW_SAMPLES = 240
"""Plotted samples after arrival, (T, T + window]: 12 a period at 50 g (19 Hz), the fastest load."""


@dataclass(frozen=True)
class Case:
    """One setting of the explorer's controls (SI units); ``design_mass=None``: the designs know the plant."""

    mass: float = TESTBED.mass
    duration: float = PAPER.duration
    design_mass: float | None = None
    stiffness: float = TESTBED.stiffness
    damping: float = TESTBED.damping

    @property
    def plant(self) -> ElasticLoad:
        """The load that is really there."""
        return ElasticLoad(self.mass, self.stiffness, self.damping)

    @property
    def design_load(self) -> ElasticLoad:
        """What the designs believe: the plant, with the design mass if one is set."""
        return self.plant if self.design_mass is None else self.plant.with_mass(self.design_mass)

    def with_values(self, **values) -> "Case":
        """A copy with some controls changed."""
        return replace(self, **values)


class DesignCache:
    """The designs an explorer has made, at most ``size`` of them; the least recently used goes first.

    Calling it designs ``method`` for the rest-to-rest move of ``distance`` in
    ``duration`` and the design ``load``, or returns the stored design.

    Examples
    --------
    >>> cache = DesignCache(size=2)
    >>> for duration in (0.4, 0.5, 0.6):
    ...     _ = cache("solid", 0.55, duration, TESTBED)
    >>> len(cache), cache.size
    (2, 2)
    """

    def __init__(self, size: int = 256):
        self.size = check.integer_at_least("size", size, 1)
        self._designs: OrderedDict = OrderedDict()

    def __len__(self) -> int:
        return len(self._designs)

    def __call__(self, method: str, distance: float, duration: float, load: ElasticLoad) -> Trajectory:
        key = (method, distance, duration, load)
        if key in self._designs:
            self._designs.move_to_end(key)
            return self._designs[key]
        profile = design(method, rest_to_rest(distance, duration), load)
        self._designs[key] = profile
        if len(self._designs) > self.size:
            self._designs.popitem(last=False)
        return profile


@dataclass
class Evaluation:
    """Every method's design and residual for one case.

    Attributes
    ----------
    profiles : dict of str to Trajectory
        The TCP profile of each method that could design the case.
    residuals : dict of str to float
        Largest |y''| after arrival of each of them, in m/s^2.
    failures : dict of str to str
        Why a method could not design the case.
    """

    profiles: dict = field(default_factory=dict)
    residuals: dict = field(default_factory=dict)
    failures: dict = field(default_factory=dict)


def evaluate(case: Case, methods, designs: DesignCache, distance: float = PAPER.distance,
             window: float = PAPER.window) -> Evaluation:
    """Design every method for ``case`` and compute its residual acceleration (one batched call).

    A method that refuses the case (a ``ValueError``, e.g. the Double DQN
    off its control step, or a missing extra) is named in ``failures``; any
    other error raises.
    """
    result = Evaluation()
    for method in methods:
        try:
            result.profiles[method] = designs(method, distance, case.duration, case.design_load)
        except ValueError as error:
            result.failures[method] = str(error)
    if result.profiles:
        values = residual_acceleration(list(result.profiles.values()), case.plant, window=window)
        result.residuals = dict(zip(result.profiles, map(float, np.atleast_1d(values))))
    return result


def signal_times(duration: float, window: float = PAPER.window) -> np.ndarray:
    """The plotted sample times: :data:`MOTION_SAMPLES` on [0, T], :data:`WINDOW_SAMPLES` on (T, T + window]."""
    motion = np.linspace(0.0, duration, MOTION_SAMPLES)
    after = duration + window * np.arange(1, WINDOW_SAMPLES + 1) / WINDOW_SAMPLES
    return np.concatenate([motion, after])


def signals(profiles, plant: ElasticLoad, reference: Trajectory, t) -> dict:
    """Sensor II's y''(t) (m/s^2) and the TCP's correction u(t) - y_ref(t) (mm) of each profile.

    ``profiles`` is a dict of method to Trajectory; returns
    ``{"acceleration": {method: array}, "correction": {method: array}}``,
    simulated in one batched call at the times ``t`` only.
    """
    names = list(profiles)
    if not names:
        return {"acceleration": {}, "correction": {}}
    response = simulate([profiles[m] for m in names], plant, t)
    acceleration = np.atleast_2d(response.acceleration)
    correction = 1e3 * (np.atleast_2d(response.tcp_position) - reference(t))
    return {"acceleration": dict(zip(names, acceleration)), "correction": dict(zip(names, correction))}



def first_drawn(methods) -> str:
    """The method an explorer draws first: FBC damping if compared, else the first that is not solid.

    >>> first_drawn(["solid", "fbc"])
    'fbc'
    """
    if "fbc_damping" in methods:
        return "fbc_damping"
    return next((m for m in methods if m != "solid"), methods[0])
