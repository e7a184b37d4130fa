"""Many copies of the elastic-handling episode in lock step, in plain numpy.

The Double DQN collects its experience here: one call to :meth:`step`
advances every copy by one control step (a few microseconds for hundreds of
copies).  It computes exactly what :class:`~elastolab.designs.dqn.env.ElasticHandlingEnv`
computes (that environment is this one with a single copy).
"""

from __future__ import annotations

import numpy as np

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.trajectory import Trajectory, rest_to_rest
from .dynamics import action_grid, shared_dynamics
from ...model.scenario import PAPER

__all__ = ["VectorElasticHandling", "OBSERVATIONS", "OBSERVATION_SCALE",
           "REFERENCE_ACCELERATION_SCALE", "ACTION_PENALTY", "REWARD_TERMS", "rollout",
           "episode_return", "episode_terms", "start_states"]

OBSERVATIONS = ("error", "markov")
"""``"error"``: (e, e') of eq. (17); ``"markov"``: (e, e', y_ref'') (a departure, see below)."""

OBSERVATION_SCALE = np.array([0.002, 0.05])
"""Units of the observation: e in 2 mm, e' in 0.05 m/s: order one where a good policy keeps them."""

REFERENCE_ACCELERATION_SCALE = 20.0
"""Unit of the third entry of the ``"markov"`` observation, m/s^2 (y_ref'' peaks at 32 m/s^2
for 0.55 m in 0.4 s)."""

ACTION_PENALTY = 0.5
"""Weight of |a| in the reward of eq. (18)."""

REWARD_TERMS = ("|e|", "|e'|", "0.5 |a|")
"""The three terms of eq. (18)'s reward, in the order of :attr:`VectorElasticHandling.terms`."""


class VectorElasticHandling:
    """``num_envs`` episodes of the corrected rest-to-rest motion, stepped together.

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
    observation : {"error", "markov"}, optional
        What the agent observes (default ``"error"``, eq. 17).
    units : (float, float), optional
        Units of e (m) and e' (m/s) in the observation (default
        :data:`OBSERVATION_SCALE`).
    actions : int, optional
        Number of corrections, equally spaced in +-3 cm (:func:`~.dynamics.action_grid`;
        default 101, the paper's); :attr:`actions` holds them.

    Notes
    -----
    Observations are (e / 2 mm, e' / 0.05 m/s) of eq. (17) (other ``units``
    can be chosen), taken just before
    each action.  ``"markov"`` appends y_ref'' / 20 m/s^2 at the middle of the
    control step the action will be held for (0 once the reference has
    arrived): the error obeys m e'' + d e' + c e = m y_ref'' - c a - d a', so
    with (e, e') alone the driver y_ref''(t) is hidden and the problem is not
    Markov; with it the ideal correction (m/c) y_ref'' is a linear function of
    the observation, the same at every motion time.

    The reward of step k is eq. (18) at t_{k+1}: -|e| - |e'| - 0.5 |a_k| in SI
    values.  After the last decision the TCP steps to the goal and holds it;
    no action can change the motion after T, so the settling window is not
    made of decisions: the last reward adds -(|e| + |e'|) at every control
    step of the window.  Every copy ends after K = T / control_step steps.

    ``reset(errors)`` starts the object away from the reference, so that
    training can see a neighbourhood of the tracking error, not one curve.

    Examples
    --------
    >>> envs = VectorElasticHandling(3)
    >>> obs = envs.reset()
    >>> obs.shape
    (3, 2)
    >>> obs, reward, done = envs.step(np.full(3, 50))   # a = 0: the plain reference
    >>> reward.shape, done
    ((3,), False)
    >>> VectorElasticHandling(2, observation="markov").reset().shape
    (2, 3)
    """

    def __init__(self, num_envs: int = 1, load: ElasticLoad = TESTBED, duration: float = PAPER.duration,
                 distance: float = PAPER.distance, control_step: float = PAPER.control_step,
                 settling_time: float = PAPER.settling_time,
                 reference: Trajectory | None = None, observation: str = "error",
                 units=tuple(OBSERVATION_SCALE), actions: int = 101):
        self.actions = action_grid(actions)
        self.num_envs = check.integer_at_least("num_envs", num_envs, 1)
        self.observation = check.choice("observation", observation, OBSERVATIONS)
        if len(units) != 2:
            raise ValueError(f"units must be (error unit in m, rate unit in m/s); got {units!r}")
        self.units = np.array([check.positive("units[0]", units[0], "m"),
                               check.positive("units[1]", units[1], "m/s")])
        if reference is None:
            reference = rest_to_rest(distance=distance, duration=duration)
        self.model = shared_dynamics(reference, load, control_step, settling_time)
        self.steps = self.model.steps
        middle = self.model.times[:self.steps] + 0.5 * control_step
        self.drive = np.append(reference(middle, 2), 0.0) / REFERENCE_ACCELERATION_SCALE
        self.reset()

    @property
    def reference(self) -> Trajectory:
        return self.model.reference

    @property
    def observation_size(self) -> int:
        return 2 if self.observation == "error" else 3

    def reset(self, errors=None) -> np.ndarray:
        """Start every copy; returns observations (num_envs, observation_size).

        ``errors`` (num_envs, 2): initial (e, e') in (m, m/s) of every copy, the
        object displaced from the reference and moving; default: at rest.
        """
        self.k = 0
        self.state = np.zeros((self.num_envs, 3))  # z = (dx, a): deviation and held correction
        self.terms = np.zeros((self.num_envs, 3))  # the last reward's terms (REWARD_TERMS)
        if errors is not None:
            errors = np.broadcast_to(np.asarray(errors, dtype=float), (self.num_envs, 2))
            self.state[:, :2] = np.linalg.solve(self.model.output, -errors.T).T  # e = -output dx
        return self._observe(self.model.error(0, self.state))

    @property
    def deviation(self) -> np.ndarray:
        """dx (num_envs, 2): the state's deviation from the uncorrected reference's response."""
        return self.state[:, :2].copy()

    @property
    def correction(self) -> np.ndarray:
        """a (num_envs,) in m: the correction held now (0 after reset, and 0 once the episode
        has ended: at T the TCP steps to the goal)."""
        return self.state[:, 2].copy()

    def step(self, actions) -> tuple[np.ndarray, np.ndarray, bool]:
        """Apply action indices (num_envs,) in 0 .. actions - 1; returns (obs, reward, done).

        Afterwards :attr:`terms` (num_envs, 3) holds the reward's three terms
        (:data:`REWARD_TERMS`), each >= 0: the reward is minus their sum."""
        if self.k >= self.steps:
            raise ValueError("the episode has ended; call reset() first")
        a = self.actions[np.asarray(actions)]
        model, state = self.model, self.state
        state[:, 2] = a
        state[:, :2], error = model.step(self.k, state)
        self.k += 1
        done = self.k == self.steps
        reward = -(np.abs(error).sum(axis=1) + ACTION_PENALTY * np.abs(a))
        self.terms = np.column_stack([np.abs(error), ACTION_PENALTY * np.abs(a)])
        if done:
            settling = np.abs(model.settling_error(state[:, :2]))
            reward -= settling.sum(axis=(1, 2))
            self.terms[:, :2] += settling.sum(axis=1)
            state[:, 2] = 0.0  # the TCP at the goal
            error = model.error(self.k, state)
        return self._observe(error), reward, done

    def _observe(self, error: np.ndarray) -> np.ndarray:
        if self.observation == "error":
            return error / self.units
        obs = np.empty((self.num_envs, 3))
        np.divide(error, self.units, out=obs[:, :2])
        obs[:, 2] = self.drive[self.k]
        return obs


def rollout(policy, envs: VectorElasticHandling) -> np.ndarray:
    """Corrections a_k (num_envs, K) in m of a deterministic ``policy`` run in ``envs``.

    ``policy`` maps observations (num_envs, observation_size) to action indices (num_envs,).

    Examples
    --------
    >>> rollout(lambda obs: np.full(len(obs), 50), VectorElasticHandling(2)).shape
    (2, 40)
    """
    return _episode(policy, envs)[0]


def episode_return(policy, envs: VectorElasticHandling, gamma: float = 1.0,
                   errors=None) -> np.ndarray:
    """What a deterministic ``policy`` earns in one episode, one return per copy (num_envs,).

    Parameters
    ----------
    policy : callable
        Observations (num_envs, observation_size) to action indices (num_envs,).
    envs : VectorElasticHandling
        The copies to run.
    gamma : float
        Discount in [0, 1]: the return is sum_k gamma^k R_{k+1} of eq. (18)'s
        rewards, the settling window paid in the last one (1: their plain sum).
    errors : array_like (num_envs, 2), optional
        Initial (e, e') of every copy in (m, m/s), as training draws them
        (default: every copy from rest).

    Examples
    --------
    >>> envs = VectorElasticHandling(2)
    >>> still = lambda obs: np.full(len(obs), 50)            # a = 0: the plain reference
    >>> float(episode_return(still, envs)[0]) < float(episode_return(still, envs, 0.8)[0]) < 0.0
    True
    """
    return _episode(policy, envs, gamma, errors)[1]


def start_states(starts=None) -> np.ndarray:
    """Initial (e, e') in (m, m/s) as an (n, 2) array: ``starts``, or one start from rest (None).

    Examples
    --------
    >>> start_states().tolist(), start_states([0.001, 0.0]).shape
    ([[0.0, 0.0]], (1, 2))
    """
    if starts is None:
        return np.zeros((1, 2))
    starts = np.atleast_2d(np.asarray(starts, dtype=float))
    if starts.ndim != 2 or starts.shape[1] != 2 or not np.all(np.isfinite(starts)):
        raise ValueError(f"starts must be finite (e, e') pairs of shape (n, 2); got shape {starts.shape}")
    return starts


def episode_terms(policy, envs: VectorElasticHandling, gamma: float = 1.0,
                  errors=None) -> np.ndarray:
    """The three terms of :func:`episode_return` (:data:`REWARD_TERMS`), discounted the same way:
    shape (num_envs, 3), each >= 0, minus their sum the return.

    Examples
    --------
    >>> envs = VectorElasticHandling(1)
    >>> still = lambda obs: np.full(len(obs), 50)            # a = 0: no correction to pay for
    >>> terms = episode_terms(still, envs)
    >>> bool(terms[0, 2] == 0.0), bool(np.isclose(-terms.sum(), episode_return(still, envs)[0]))
    (True, True)
    """
    return _episode(policy, envs, gamma, errors)[2]


def _episode(policy, envs: VectorElasticHandling, gamma: float = 1.0,
             errors=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if not 0.0 <= gamma <= 1.0:
        raise ValueError(f"gamma must be in [0, 1]; got {gamma!r}")
    obs = envs.reset(errors)
    actions, total, terms = [], np.zeros(envs.num_envs), np.zeros((envs.num_envs, 3))
    for k in range(envs.steps):
        a = np.asarray(policy(obs))
        obs, reward, _ = envs.step(a)
        actions.append(a)
        total += gamma**k * reward
        terms += gamma**k * envs.terms
    return envs.actions[np.stack(actions, axis=1)], total, terms
