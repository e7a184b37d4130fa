"""Robustness: what each design leaves when the plant's frequency is not the designed one.

Sensitivity curves put the plant's natural frequency w_p off the design's w_d
by a relative *frequency error* e = w_p / w_d - 1 (-30 % ... +30 %) and
record each design's residual.  The plant's **stiffness** is varied,
c_p = (1 + e)^2 c_d, with mass and damping coefficient kept: the mass is the
one quantity that is weighed (paper sec. 4.1), so an identification error
sits in c; a stiffness change keeps the decay rate d / (2 m) and the moving
mass, so the curve isolates the frequency.  (The mass experiment, Fig. 5's
grid, is :func:`elastolab.experiments.run_experiment` with ``"mass"``;
:data:`SHAPER_METHODS` adds the shapers to it.)

Two closed forms explain the curves, both relative to solid on the same plant:

* FBC: |1 - w_p^2 / w_d^2| = |1 - (1 + e)^2|
  (:func:`elastolab.experiments.mismatch_factor`), exact without damping;
* a shaper: its residual vibration V(w_p) (:func:`elastolab.shaping.residual_vibration`),
  exact for the residual *amplitude* (:func:`residual_amplitude`) of the
  non-equal-time designs; the equal-time ones shorten the reference, whose
  own residual then differs from solid's.

Residuals at the design point sit at the round-off floor
(:func:`elastolab.residual_floor`); :class:`Sensitivity` flags them.

Examples
--------
>>> curves = sensitivity(("solid", "zvd"), errors=[-0.1, 0.0, 0.1])
>>> bool(curves.residual["zvd"][0] < 0.05 * curves.residual["solid"][0])
True
>>> bool(curves.at_floor["zvd"][1])
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validation as check
from ..designs.registry import METHODS, design_all
from .analysis import mismatch_factor
from ..model.scenario import PAPER
from ..model.load import TESTBED, ElasticLoad
from .metrics import residual_acceleration, residual_floor
from ..designs.shaping import SHAPERS
from ..model.simulator import ExactSolution
from ..model.trajectory import Trajectory, rest_to_rest

__all__ = [
    "SHAPER_METHODS", "ROBUSTNESS_METHODS", "FREQUENCY_ERRORS", "plant_with_frequency_error",
    "residual_amplitude", "Sensitivity", "sensitivity",
]

SHAPER_METHODS = ("zv", "zvd", "ei", "zv_equal_time", "zvd_equal_time", "ei_equal_time")
"""The input-shaping designs (:mod:`elastolab.shaping`)."""

ROBUSTNESS_METHODS = ("solid", "fbc", "fbc_damping", "zv", "zvd", "ei", "dqn")
"""The methods of the sensitivity figure by default."""

FREQUENCY_ERRORS = np.round(np.linspace(-0.3, 0.3, 61), 10)
"""Relative frequency errors w_p / w_d - 1 of the sensitivity curves (1 % steps)."""



def plant_with_frequency_error(error: float, design_load: ElasticLoad = TESTBED) -> ElasticLoad:
    """The plant whose natural frequency is (1 + ``error``) times ``design_load``'s.

    Its stiffness is (1 + error)^2 c; mass and damping coefficient are kept.

    Examples
    --------
    >>> plant = plant_with_frequency_error(0.1)
    >>> round(plant.natural_frequency / TESTBED.natural_frequency, 12), plant.mass
    (1.1, 0.281)
    """
    error = check.finite("error", error)
    if not -1.0 < error:
        raise ValueError(f"error must be a relative frequency error > -1; got {error}")
    return ElasticLoad(design_load.mass, design_load.stiffness * (1.0 + error) ** 2, design_load.damping)


def residual_amplitude(u, plant) -> np.ndarray:
    """Amplitude of the object's free swing in m/s^2 at the arrival T of ``u`` (exact).

    After arrival the deflection z = y - u_goal obeys z'' + 2 sigma z' + w^2 z = 0,
    z = Re(Z exp((-sigma + i w_d) tau)); its acceleration has the envelope
    w^2 |Z| exp(-sigma tau).  This returns w^2 |Z| from the exact state at T:
    for an undamped plant it is the residual acceleration itself, with damping
    the first peak after T is slightly lower.  Unlike the windowed maximum it
    scales exactly with a shaper's V.

    Examples
    --------
    >>> undamped = ElasticLoad(damping=0.0)
    >>> ref = rest_to_rest(0.55, 0.4)
    >>> bool(abs(residual_amplitude(ref, undamped) - residual_acceleration(ref, undamped)) < 1e-9)
    True
    """
    solution = ExactSolution(u, plant)
    profiles = [u] if isinstance(u, Trajectory) else list(u)
    loads = [plant] if isinstance(plant, ElasticLoad) else list(plant)
    count = max(len(profiles), len(loads))
    profiles, loads = profiles * (count // len(profiles)), loads * (count // len(loads))
    if any(load.damping_ratio >= 1.0 for load in loads):
        raise ValueError("plant must be under-damped (damping ratio < 1) to have a swing amplitude")
    state = solution(solution.durations[:, None])
    z = state.position.reshape(count) - np.array([p.goal for p in profiles])
    dz = state.velocity.reshape(count)
    sigma = np.array([load.damping / (2.0 * load.mass) for load in loads])
    w2 = np.array([load.stiffness / load.mass for load in loads])
    wd = np.sqrt(w2 - sigma**2)
    amplitude = w2 * np.abs(z - 1j * (dz + sigma * z) / wd)
    return amplitude if solution.batched else float(amplitude[0])


@dataclass
class Sensitivity:
    """Residuals of several designs against the plant's frequency error.

    Attributes
    ----------
    errors : ndarray
        Frequency errors e = w_p / w_d - 1.
    design_load : ElasticLoad
    reference : Trajectory
    residual : dict of str to ndarray
        max |y''| over ``window`` s after each design's own arrival, m/s^2.
    amplitude : dict of str to ndarray
        :func:`residual_amplitude` at arrival, m/s^2.
    floor : dict of str to ndarray
        :func:`~elastolab.evaluation.metrics.residual_floor` of each design on each plant, m/s^2.
    unavailable : dict of str to str
        Methods left out because their design failed, with the reason.
    """

    errors: np.ndarray
    design_load: ElasticLoad
    reference: Trajectory
    window: float
    residual: dict = field(default_factory=dict)
    amplitude: dict = field(default_factory=dict)
    floor: dict = field(default_factory=dict)
    unavailable: dict = field(default_factory=dict)

    @property
    def methods(self) -> tuple:
        return tuple(self.residual)

    @property
    def at_floor(self) -> dict:
        """{method: bool array}: residuals at or below the round-off floor (not results)."""
        return {m: self.residual[m] <= self.floor[m] for m in self.residual}

    def relative(self, method: str) -> np.ndarray:
        """``method``'s residual over solid's on the same plant."""
        check.choice("method", method, self.methods)
        if "solid" not in self.residual:
            raise ValueError("relative residuals need 'solid' among the methods")
        return self.residual[method] / self.residual["solid"]

    def theory(self, method: str) -> np.ndarray | None:
        """The closed form of ``method``'s residual relative to solid, or None.

        FBC: |1 - (1 + e)^2|; the (non-equal-time) shapers: V(w_p) on each plant.
        """
        plants = [plant_with_frequency_error(e, self.design_load) for e in self.errors]
        if method == "fbc":
            return np.array([mismatch_factor(p, self.design_load) for p in plants])
        if method in SHAPERS:
            shaper = SHAPERS[method](self.design_load)
            return np.array([shaper.vibration(p) for p in plants])
        return None

    def band(self, method: str, tolerance: float) -> tuple:
        """(lowest, highest) frequency error of the grid's run around 0 where ``method``'s
        residual stays <= ``tolerance`` (m/s^2); None if it is above even at e = 0."""
        tolerance = check.positive("tolerance", tolerance, "m/s^2")
        inside = self.residual[method] <= tolerance
        centre = int(np.argmin(np.abs(self.errors)))
        if not inside[centre]:
            return None
        lo = hi = centre
        while lo > 0 and inside[lo - 1]:
            lo -= 1
        while hi < inside.size - 1 and inside[hi + 1]:
            hi += 1
        return float(self.errors[lo]), float(self.errors[hi])


def sensitivity(methods=ROBUSTNESS_METHODS, errors=FREQUENCY_ERRORS, reference: Trajectory | None = None,
                design_load: ElasticLoad = TESTBED, window: float = PAPER.window) -> Sensitivity:
    """Residual of each of ``methods`` against the plant's frequency error.

    Parameters
    ----------
    methods : sequence of str
        Names in :data:`~elastolab.designs.registry.METHODS`; a method that
        cannot design here (:class:`~elastolab.designs.registry.MethodUnavailable`,
        e.g. a missing optional extra) is left out and named in ``unavailable``.
    errors : array_like
        Frequency errors e = w_p / w_d - 1, each > -1.
    reference : Trajectory, optional
        Default: the paper's move, 0.55 m in T = 0.4 s.
    design_load : ElasticLoad
        What every design believes (default the testbed's 281 g load).
    window : float
        Residual window after each design's arrival, s.
    """
    if isinstance(methods, str) or len(methods) == 0:
        raise ValueError(f"methods must be a non-empty sequence of names in {list(METHODS)}; got {methods!r}")
    for method in methods:
        check.choice("method", method, METHODS)
    errors = np.atleast_1d(np.asarray(errors, dtype=float))
    reference = rest_to_rest(PAPER.distance, PAPER.duration) if reference is None else reference
    plants = [plant_with_frequency_error(e, design_load) for e in errors]
    result = Sensitivity(errors, design_load, reference, check.positive("window", window, "s"))
    profiles, result.unavailable = design_all(methods, reference, design_load)
    for method, u in profiles.items():
        result.residual[method] = np.atleast_1d(residual_acceleration([u] * len(plants), plants, window=window))
        result.amplitude[method] = np.atleast_1d(residual_amplitude([u] * len(plants), plants))
        result.floor[method] = np.atleast_1d(residual_floor([u] * len(plants), plants))
    return result
