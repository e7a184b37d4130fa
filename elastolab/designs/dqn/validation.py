"""Choosing the delivered network on held-out cases: the validation set and a fast residual.

A training run keeps many networks (one per validation); delivering the one
that scores best on the cases the book reports would be selection on the
test set.  The validation cases here are motion times and masses that no
figure, table or target uses:

* eight motion times from 0.43 to 0.77 s at 281 g (:data:`VALIDATION_TIMES`):
  between the paper's 0.4, 0.5, ..., 0.8 s and off the course's fine grid of
  reported times (:data:`FINE_TIMES`, every 0.01 s from 0.40 to 0.80 s except
  these); two of them beside solid's spectral dips at 0.60 and 0.74 s, where
  solid leaves almost nothing and the allowance is the noise floor (with
  only 0.45, 0.55, 0.65, 0.75 s a network could pass validation and fail
  beside the dips: measured while building the course);
* plant masses 0.25, 0.32 and 0.40 kg at T = 0.4 s (design for 281 g):
  between the paper's 0.200, 0.281, 0.350 and 0.450 kg.

Each case has an allowance, ``max(fraction * solid, NOISE_FLOOR)``: what the
agent's target accepts there (better than solid, or 20 % of solid for
``dqn_markov``'s motion times, or below the testbed's noise floor).  The
score of a network is its worst residual / allowance over the cases: below
1 everywhere means every held-out case meets its target.

:class:`ResidualMap` makes a validation cheap: the smoothed profile is an
affine function of the K corrections, so is the object's state at arrival,
and after arrival the TCP holds still, so the residual acceleration is the
largest |y''| of a free damped oscillation from that state.  Precomputed
once per case, a residual is a (2, K) matrix product and a max over a time
grid (within 1e-3 of :func:`elastolab.residual_acceleration`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.simulator import ExactSolution
from ...model.trajectory import rest_to_rest
from .policy import greedy
from .smoothing import CorrectionFit
from .vector_env import VectorElasticHandling, rollout
from ...model.scenario import PAPER

__all__ = ["NOISE_FLOOR", "VALIDATION_TIMES", "VALIDATION_MASSES", "FINE_TIMES", "Case",
           "validation_cases", "ResidualMap", "residual_map", "Validator"]

NOISE_FLOOR = 0.15
"""m/s^2: the testbed's sensor-noise floor; below it no method can be told from another."""

VALIDATION_TIMES = (0.43, 0.45, 0.55, 0.61, 0.65, 0.69, 0.73, 0.77)
"""Held-out motion times in s (at the training mass); 0.61 and 0.73 s lie beside solid's
spectral dips (0.60, 0.74 s), where the allowance is tightest."""

VALIDATION_MASSES = (0.25, 0.32, 0.40)
"""Held-out plant masses in kg (at the training motion time, design for the training load)."""

FINE_TIMES = tuple(t for t in np.round(np.arange(0.40, 0.8001, 0.01), 2)
                   if t not in VALIDATION_TIMES)
"""The reported fine grid of motion times in s: 0.40 ... 0.80 every 0.01 s, without validation's."""


@dataclass(frozen=True)
class Case:
    """One evaluation case: motion time (s), plant mass (kg) and the fraction of solid allowed."""

    duration: float
    mass: float
    fraction: float = 1.0


def validation_cases(time_fraction: float = 1.0, training_mass: float = TESTBED.mass,
                     training_duration: float = 0.4) -> tuple:
    """The held-out cases; at the motion times the allowance is ``time_fraction`` of solid's.

    Examples
    --------
    >>> [(c.duration, c.mass) for c in validation_cases()][:2]
    [(0.43, 0.281), (0.45, 0.281)]
    >>> len(validation_cases())
    11
    """
    times = [Case(t, training_mass, time_fraction) for t in VALIDATION_TIMES]
    return tuple(times + [Case(training_duration, m) for m in VALIDATION_MASSES])


class ResidualMap:
    """Residual acceleration of the smoothed profile as a function of the corrections.

    Parameters
    ----------
    duration : float
        Motion time T in s of the rest-to-rest reference over ``distance``.
    plant : ElasticLoad
        The load the profile is played on.
    smoothing : dict
        Keyword arguments of :func:`~elastolab.designs.dqn.smoothing.smooth_corrections`
        (``degree``, ``pinned``, ``jerk_weight``).
    distance, control_step, window : float
        Travel (m), control step (s) and residual window after arrival (s).

    Examples
    --------
    >>> from elastolab import TESTBED
    >>> m = ResidualMap(0.4, TESTBED)
    >>> round(float(m(np.zeros(40))[0]), 2)      # no correction: solid's 12.94 m/s^2
    12.94
    """

    def __init__(self, duration: float, plant: ElasticLoad, smoothing: dict | None = None,
                 distance: float = PAPER.distance,
                 control_step: float = PAPER.control_step, window: float = PAPER.window):
        fit = CorrectionFit(rest_to_rest(distance, duration), control_step, **(smoothing or {}))
        basis = fit.basis_trajectories()  # every smoothed profile is rest + sum_j r_j basis_j
        state = ExactSolution(basis, plant)(np.full((len(basis), 1), duration))
        x = np.stack([state.position.ravel(), state.velocity.ravel()], axis=1)
        x[0, 0] -= distance  # the object's position relative to the goal
        zero = fit.correction_coefficients(np.zeros(fit.steps))[0]
        unit = fit.correction_coefficients(np.eye(fit.steps)) - zero  # r per metre on step k
        self.offset = x[0] + zero @ x[1:]
        self.gain = (unit @ x[1:]).T  # state at arrival = offset + gain @ a, shape (2, K)
        # After arrival: x' = A x with the TCP at the goal; y'' = (-c/m, -d/m) x.
        a0, a1 = plant.stiffness / plant.mass, plant.damping / plant.mass
        period = 2.0 * np.pi / plant.natural_frequency
        samples = int(np.ceil(256 * window / period)) + 1
        tau = np.linspace(0.0, check.positive("window", window, "s"), samples)
        transition = expm(np.array([[0.0, 1.0], [-a0, -a1]]) * (tau[1] - tau[0]))
        rows = [np.array([-a0, -a1])]
        for _ in range(samples - 1):
            rows.append(rows[-1] @ transition)
        self.readout = np.array(rows).T  # (2, samples): y''(T + tau) = x @ readout
        self.solid = float(ExactSolution(rest_to_rest(distance, duration), plant).peak_acceleration(
            duration, duration + window)[0])

    def __call__(self, corrections) -> np.ndarray:
        """Residuals (N,) in m/s^2 of correction sequences (N, K) or (K,), in m."""
        state = self.offset + np.atleast_2d(corrections) @ self.gain.T
        return np.abs(state @ self.readout).max(axis=1)


@functools.lru_cache(maxsize=256)
def residual_map(duration: float, plant: ElasticLoad, smoothing: tuple = (),
                 distance: float = PAPER.distance,
                 control_step: float = PAPER.control_step,
                 window: float = PAPER.window) -> ResidualMap:
    """A shared :class:`ResidualMap` (``smoothing`` as sorted (name, value) pairs): built once."""
    return ResidualMap(duration, plant, dict(smoothing), distance, control_step, window)


class Validator:
    """Greedy rollouts of ``count`` networks on the validation cases, and their score.

    Every network is rolled out once per readout width (:func:`~elastolab.designs.dqn.policy.greedy`),
    so validation chooses a network and its readout together.

    Parameters
    ----------
    cases : sequence of Case
        From :func:`validation_cases`.
    count : int
        Networks validated together.
    design_load : ElasticLoad
        The load the agent designs with (the training load).
    env_options : dict
        What the networks observe (:attr:`DQNConfig.env_options
        <elastolab.designs.dqn.config.DQNConfig.env_options>`).
    smoothing : dict
        The deployed smoothing (see :class:`ResidualMap`).
    distance, control_step, settling_time : float
        The training episode's settings.
    readout_widths : sequence of int
        The readouts every network is validated with (odd widths, 1: argmax Q).
    """

    def __init__(self, cases, count: int, design_load: ElasticLoad, env_options: dict,
                 smoothing: dict, distance: float = PAPER.distance,
                 control_step: float = PAPER.control_step,
                 settling_time: float = PAPER.settling_time, readout_widths=(1,)):
        self.cases = tuple(cases)
        self.count, self.readout_widths = count, tuple(readout_widths)
        copies = count * len(self.readout_widths)  # network i, width j: copy i * widths + j
        self.envs = {t: VectorElasticHandling(copies, design_load, t, distance, control_step,
                                              settling_time, **env_options)
                     for t in sorted({c.duration for c in self.cases})}
        settings = tuple(sorted(smoothing.items()))
        self.maps = [residual_map(c.duration, design_load.with_mass(c.mass), settings, distance,
                                  control_step) for c in self.cases]
        self.allowance = np.array([max(c.fraction * m.solid, NOISE_FLOOR)
                                   for c, m in zip(self.cases, self.maps)])

    def residuals(self, weights: dict) -> np.ndarray:
        """Residuals (cases, count, widths) in m/s^2 of every network's greedy policy, read
        out with every width."""
        widths = len(self.readout_widths)
        copies = {name: np.repeat(w, widths, axis=0) for name, w in weights.items()}
        readouts = self.readout_widths * self.count   # copy i * widths + j reads with width j
        residuals = self.policy_residuals(
            lambda obs: greedy(copies, obs[:, None, :], readouts)[:, 0])
        return residuals.reshape(len(self.cases), self.count, widths)

    def policy_residuals(self, policy) -> np.ndarray:
        """Residuals (cases, copies) in m/s^2 of ``policy``: observations (copies, size) of the
        environment copies (``count`` x widths) to their action indices (copies,)."""
        corrections = {t: rollout(policy, envs) for t, envs in self.envs.items()}
        return np.array([m(corrections[c.duration]) for c, m in zip(self.cases, self.maps)])

    def score(self, residuals: np.ndarray) -> np.ndarray:
        """Worst residual / allowance over the cases (the first axis), per network and width
        (lower is better, < 1 meets)."""
        allowance = self.allowance.reshape((-1,) + (1,) * (residuals.ndim - 1))
        return (residuals / allowance).max(axis=0)

    def best(self, residuals: np.ndarray):
        """Per network: the best score over the widths, the width that scores it, and the
        residuals (cases, count) read out with that width (on a tie, the width listed first)."""
        scores = self.score(residuals)
        choice = scores.argmin(axis=1)
        rows = np.arange(self.count)
        return (scores[rows, choice], np.asarray(self.readout_widths)[choice],
                residuals[:, rows, choice])
