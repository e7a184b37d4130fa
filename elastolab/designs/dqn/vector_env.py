"""Many copies of the elastic-handling episode in lock step, in plain numpy.

The Double DQN collects its experience here: one call to :meth:`step`
advances every copy by one control step (a few microseconds for hundreds of
copies).  It computes exactly what :class:`~elastolab.dqn.env.ElasticHandlingEnv`
computes (that environment is this one with a single copy).
"""

from __future__ import annotations

import numpy as np

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.trajectory import Trajectory, rest_to_rest
from .dynamics import ACTIONS, CorrectionDynamics

__all__ = ["VectorElasticHandling", "OBSERVATION_SCALE", "ACTION_PENALTY", "rollout"]

OBSERVATION_SCALE = np.array([0.002, 0.05])
"""Units of the observation: e in 2 mm, e' in 0.05 m/s: order one where a good policy keeps them."""

ACTION_PENALTY = 0.5
"""Weight of |a| in the reward of eq. (18)."""


class VectorElasticHandling:
    """``num_envs`` identical episodes of the corrected rest-to-rest motion.

    Parameters
    ----------
    num_envs : int
        Number of copies stepped together, >= 1.
    load : ElasticLoad, optional
        The simulated load (default: the paper's testbed).
    duration : float, optional
        Motion time T in s (default 0.4); a multiple of ``control_step``.
    distance : float, optional
        Travel in m (default 0.55).
    control_step : float, optional
        Time in s each action is held (default 0.01).
    settling_time : float, optional
        Window after T in s whose swing the last reward pays for (default 0.2).
    reference : Trajectory, optional
        Use this reference instead of ``rest_to_rest(distance, duration)``.

    Notes
    -----
    Observations are (e / 2 mm, e' / 0.05 m/s) of eq. (17), taken just before
    each action.  The reward of step k is eq. (18) at t_{k+1}:
    -|e| - |e'| - 0.5 |a_k| in SI values.  After the last decision the TCP
    steps to the goal and holds it; no action can change the motion after T,
    so the settling window is not made of decisions: the last reward adds
    -(|e| + |e'|) at every control step of the window.  Every copy ends after
    K = T / control_step steps.

    Examples
    --------
    >>> envs = VectorElasticHandling(3)
    >>> obs = envs.reset()
    >>> obs.shape
    (3, 2)
    >>> obs, reward, done = envs.step(np.full(3, 50))   # a = 0: the plain reference
    >>> reward.shape, done
    ((3,), False)
    """

    def __init__(self, num_envs: int = 1, load: ElasticLoad = TESTBED, duration: float = 0.4,
                 distance: float = 0.55, control_step: float = 0.01, settling_time: float = 0.2,
                 reference: Trajectory | None = None):
        self.num_envs = check.integer_at_least("num_envs", num_envs, 1)
        if reference is None:
            reference = rest_to_rest(distance=distance, duration=duration)
        self.model = CorrectionDynamics(reference, load, control_step, settling_time)
        self.steps = self.model.steps
        self.reset()

    @property
    def reference(self) -> Trajectory:
        return self.model.reference

    def reset(self) -> np.ndarray:
        """Every copy at rest at the start; returns observations (num_envs, 2)."""
        self.k = 0
        self.deviation = np.zeros((self.num_envs, 2))
        self.correction = np.zeros(self.num_envs)
        self.last_error = self.model.error(0, self.deviation, self.correction)
        return self.last_error / OBSERVATION_SCALE

    def step(self, actions) -> tuple[np.ndarray, np.ndarray, bool]:
        """Apply action indices (num_envs,) in 0..100; returns (obs, reward, done)."""
        if self.k >= self.steps:
            raise ValueError("the episode has ended; call reset() first")
        a = ACTIONS[np.asarray(actions)]
        model = self.model
        self.deviation = model.advance(self.deviation, a)
        self.k += 1
        done = self.k == self.steps
        error = model.error(self.k, self.deviation, a)
        reward = -np.abs(error).sum(axis=1) - ACTION_PENALTY * np.abs(a)
        if done:
            reward -= np.abs(model.settling_error(self.deviation)).sum(axis=(1, 2))
            error = model.error(self.k, self.deviation, np.zeros_like(a))  # TCP at the goal
        self.correction, self.last_error = a, error
        return error / OBSERVATION_SCALE, reward, done


def rollout(policy, envs: VectorElasticHandling) -> np.ndarray:
    """Corrections a_k (num_envs, K) in m of a deterministic ``policy`` run in ``envs``.

    ``policy`` maps observations (num_envs, 2) to action indices (num_envs,).

    Examples
    --------
    >>> rollout(lambda obs: np.full(len(obs), 50), VectorElasticHandling(2)).shape
    (2, 40)
    """
    obs = envs.reset()
    actions = []
    for _ in range(envs.steps):
        a = np.asarray(policy(obs))
        obs, _, _ = envs.step(a)
        actions.append(a)
    return ACTIONS[np.stack(actions, axis=1)]
