"""Does an agent trained at one case generalise?  Residuals against motion time and mass.

Both agents are trained only at T = 0.4 s, 281 g, 0.55 m.  The sweep plays
every method on the reported cases -- every motion time of
:data:`~elastolab.designs.dqn.validation.FINE_TIMES` at 281 g, and the paper's plant
masses at 0.4 s with every design made for 281 g -- on the ideal plant
(exact residual) or on a testbed (median of seeded runs).  :func:`check_target`
compares the agents with their targets.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .. import _validation as check
from ..designs.dqn.agent import METHOD_OBSERVATIONS, shipped_agent
from ..designs.dqn.feedback import linear_feedback_design
from ..designs.dqn.validation import FINE_TIMES, NOISE_FLOOR
from ..designs.registry import design
from ..model.load import TESTBED
from ..model.trajectory import rest_to_rest
from .metrics import residual_acceleration
from ..model.scenario import PAPER

__all__ = ["SWEEP_METHODS", "PLANT_MASSES", "TARGETS", "Target", "Sweep", "generalisation_sweep",
           "check_target"]

SWEEP_METHODS = ("dqn", "dqn_markov", "fbc", "fbc_damping", "linear_feedback", "solid")
"""The methods of the generalisation figure (``linear_feedback``: a = 1.5 e + 0.03 e')."""

PLANT_MASSES = (0.098, 0.150, 0.200, 0.281, 0.350, 0.450)
"""The paper's plant masses in kg (Fig. 5)."""


@dataclass(frozen=True)
class Target:
    """What an agent must reach (issue 11): see :func:`check_target`."""

    training_reduction: float   # at T = 0.4 s, 281 g
    time_fraction: float        # at every motion time: residual < fraction * solid or < floor
    masses: tuple               # plant masses (kg) where it must beat solid


TARGETS = {"dqn": Target(0.85, 1.0, (0.35, 0.45)),
           "dqn_markov": Target(0.95, 0.2, (0.2, 0.281, 0.35, 0.45))}


@dataclass
class Sweep:
    """Residuals (m/s^2) of every method at every motion time (281 g) and plant mass (0.4 s)."""

    methods: tuple
    times: tuple
    masses: tuple
    plant: str                            # "ideal" or "testbed"
    runs: int
    time_residual: dict = field(default_factory=dict)   # method -> list (times)
    mass_residual: dict = field(default_factory=dict)   # method -> list (masses)

    def reduction(self, method: str, over: str = "time") -> np.ndarray:
        """1 - residual / solid's over ``"time"`` or ``"mass"``."""
        values = self.time_residual if over == "time" else self.mass_residual
        return 1.0 - np.asarray(values[method]) / np.asarray(values["solid"])

    def save(self, path) -> Path:
        path = Path(path)
        path.write_text(json.dumps(asdict(self), indent=1) + "\n")
        return path

    @classmethod
    def read(cls, path) -> "Sweep":
        try:
            data = json.loads(Path(path).read_text())
            return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})
        except (OSError, ValueError, TypeError) as error:
            raise ValueError(f"sweep file {str(path)!r} is unreadable: {error}") from None


def generalisation_sweep(methods=SWEEP_METHODS, times=FINE_TIMES, masses=PLANT_MASSES,
                         testbed=None, runs: int = 10, seed: int = 0, agents=None) -> Sweep:
    """Residuals of ``methods`` over ``times`` (at 281 g) and ``masses`` (at 0.4 s).

    Parameters
    ----------
    methods : sequence of str
        Names from :data:`SWEEP_METHODS`.
    times, masses : sequence of float
        Motion times in s and plant masses in kg.
    testbed : Testbed, optional
        None: the ideal plant (exact residual); else the median of ``runs`` runs.
    runs, seed : int
        Runs a case on the testbed and their base seed.
    agents : dict, optional
        ``{"dqn": Agent, ...}`` to sweep trained agents instead of the shipped ones.

    Examples
    --------
    >>> s = generalisation_sweep(("fbc", "solid"), times=(0.4, 0.5), masses=(0.281,))
    >>> [round(v, 2) for v in s.time_residual["solid"]]
    [12.94, 2.79]
    """
    methods = tuple(check.choice("method", m, SWEEP_METHODS) for m in methods)
    if "solid" not in methods:
        methods += ("solid",)
    runs = check.integer_at_least("runs", runs, 1)
    agents = {m: (agents or {}).get(m) or shipped_agent(m) for m in methods
              if m in METHOD_OBSERVATIONS}
    smoothing = next(iter(agents.values())).config.smoothing if agents else {}

    def profile(method, duration):
        reference = rest_to_rest(PAPER.distance, duration)
        if method in agents:
            return agents[method].design(reference, TESTBED).renamed(method)
        if method == "linear_feedback":
            return linear_feedback_design(reference, TESTBED, **smoothing)
        return design(method, reference, TESTBED)

    def residuals(cases, label):  # cases: (duration, plant mass)
        values = {}
        for method in methods:
            designs = {T: profile(method, T) for T in sorted({T for T, _ in cases})}
            us = [designs[T] for T, _ in cases]
            plants = [TESTBED.with_mass(m) for _, m in cases]
            if testbed is None:
                values[method] = residual_acceleration(us, plants).tolist()
            else:
                values[method] = [float(np.median([
                    testbed.run(u, plant, seed=(seed, label, i, run)).residual
                    for run in range(runs)])) for i, (u, plant) in enumerate(zip(us, plants))]
        return values

    return Sweep(methods, tuple(times), tuple(masses), "ideal" if testbed is None else "testbed",
                 1 if testbed is None else runs,
                 residuals([(T, TESTBED.mass) for T in times], 0),
                 residuals([(0.4, m) for m in masses], 1))


def check_target(sweep: Sweep, method: str) -> dict:
    """How ``method`` fares against its :data:`TARGETS` entry on a sweep.

    Returns ``training_reduction`` (at 0.4 s, 281 g), ``worst_time_ratio``
    (max over the motion times of residual / max(fraction * solid, floor)),
    ``worst_time`` (where), ``mass_ratio`` ({mass: residual / solid}) and ``met``.
    """
    target = TARGETS[check.choice("method", method, TARGETS)]
    times, solid = np.asarray(sweep.times), np.asarray(sweep.time_residual["solid"])
    mine = np.asarray(sweep.time_residual[method])
    allowance = np.maximum(target.time_fraction * solid, NOISE_FLOOR)
    ratio = mine / allowance
    training = 1.0 - mine[np.isclose(times, 0.4)][0] / solid[np.isclose(times, 0.4)][0]
    masses = np.asarray(sweep.masses)
    mass_ratio = {float(m): float(r) for m, r in zip(
        masses, np.asarray(sweep.mass_residual[method]) / np.asarray(sweep.mass_residual["solid"]))}
    required = [mass_ratio[m] for m in target.masses if m in mass_ratio]
    met = bool(training >= target.training_reduction and np.all(ratio < 1.0)
               and all(r < 1.0 for r in required))
    return {"training_reduction": float(training), "worst_time_ratio": float(ratio.max()),
            "worst_time": float(times[ratio.argmax()]), "mass_ratio": mass_ratio, "met": met}
