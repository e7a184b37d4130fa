"""A fixed linear law in the agent's action space: the yardstick for the learned policy.

The Double DQN picks one of 101 corrections from the tracking error (e, e').  A plain
proportional-derivative law on the same grid, a = k_e e + k_rate e' rounded to the nearest
action, shows what the action space allows without any learning.  With ``feedforward``
the law also reads the third entry of ``dqn_markov``'s observation, y_ref'' at the middle
of the step: a = k_ff y_ref'' + k_e e + k_rate e', with k_ff = m/c the correction of
FBC (eq. 11 without damping).  That is what the Markov agent could learn: a law linear
in its observation.  ``actions`` rounds a law to a finer (or coarser) grid over the same
+-3 cm instead: what the grid costs, for a study; the agents keep the paper's 101.
"""

from __future__ import annotations

import numpy as np

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.scenario import PAPER
from ...model.trajectory import Trajectory, rest_to_rest
from .dynamics import ACTIONS, CorrectionDynamics, action_grid
from .smoothing import smooth_corrections
from .validation import Validator, validation_cases
from .vector_env import (OBSERVATION_SCALE, REFERENCE_ACCELERATION_SCALE, VectorElasticHandling,
                         episode_return, episode_terms, rollout, start_states)

__all__ = ["linear_feedback_corrections", "linear_feedback_design", "closed_loop_eigenvalues",
           "validated_gains", "law_residuals", "training_returns", "training_terms", "GAIN_GRID",
           "RATE_GAIN_GRID"]


def linear_feedback_corrections(reference: Trajectory, load: ElasticLoad = TESTBED,
                                gain: float = 1.5, rate_gain: float = 0.03,
                                control_step: float = 0.01,
                                feedforward: float = 0.0, actions: int = 101) -> np.ndarray:
    """Corrections a_k in m of the law a = feedforward y_ref'' + gain e + rate_gain e' on the
    action grid.

    Parameters
    ----------
    reference : Trajectory
        The rest-to-rest reference y_ref.
    load : ElasticLoad
        The simulated load.
    gain : float
        k_e, correction per tracking error (m/m), >= 0.
    rate_gain : float
        k_rate, correction per tracking-error rate (s), >= 0.
    control_step : float
        Time each correction is held (s).
    feedforward : float
        k_ff, correction per reference acceleration (s^2), >= 0: y_ref'' as the
        ``"markov"`` observation carries it (0: the law sees (e, e') only).
    actions : int
        Number of corrections in +-3 cm the law rounds to (default 101, the agents'
        :data:`~elastolab.designs.dqn.ACTIONS`; see :func:`~.dynamics.action_grid`).

    Returns
    -------
    ndarray (K,)
        One correction per control step, each one of the ``actions`` corrections.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> a = linear_feedback_corrections(rest_to_rest(0.55, 0.4))
    >>> a.shape, bool(np.isin(a, ACTIONS).all())
    ((40,), True)
    """
    check.non_negative("gain", gain)
    check.non_negative("rate_gain", rate_gain)
    check.non_negative("feedforward", feedforward, "s^2")
    envs = VectorElasticHandling(1, load, control_step=control_step, reference=reference,
                                 observation="markov", actions=actions)
    return rollout(_law(gain, rate_gain, feedforward, envs.actions), envs)[0]


def _law(gain, rate_gain, feedforward: float, grid: np.ndarray):
    """The policy obs (N, 3) -> action indices of a = k_ff y_ref'' + k_e e + k_rate e', rounded
    to the nearest correction of ``grid`` (``gain`` and ``rate_gain``: numbers, or one per
    environment copy)."""
    spacing = grid[1] - grid[0]

    def policy(obs):
        e, rate = (obs[:, :2] * OBSERVATION_SCALE).T
        drive = obs[:, 2] * REFERENCE_ACCELERATION_SCALE  # y_ref'' in m/s^2
        a = feedforward * drive + gain * e + rate_gain * rate
        return np.clip(np.rint((a - grid[0]) / spacing), 0, grid.size - 1).astype(int)

    return policy


def linear_feedback_design(reference: Trajectory, load: ElasticLoad = TESTBED,
                           gain: float = 1.5, rate_gain: float = 0.03,
                           control_step: float = 0.01, feedforward: float = 0.0,
                           actions: int = 101, **smoothing) -> Trajectory:
    """The yardstick's TCP profile: its corrections smoothed as the agents' are.

    ``smoothing``: keyword arguments of :func:`~elastolab.designs.dqn.smoothing.smooth_corrections`.

    Examples
    --------
    >>> from elastolab import rest_to_rest, residual_acceleration
    >>> u = linear_feedback_design(rest_to_rest(0.55, 0.4))
    >>> round(residual_acceleration(u, TESTBED), 2)    # solid: 12.94 m/s^2
    0.75
    """
    corrections = linear_feedback_corrections(reference, load, gain, rate_gain, control_step,
                                              feedforward, actions)
    return smooth_corrections(reference, corrections, control_step, **smoothing)[0] \
        .renamed("linear feedback")


def closed_loop_eigenvalues(gain: float, rate_gain: float, load: ElasticLoad = TESTBED,
                            control_step: float = 0.01) -> np.ndarray:
    """Eigenvalues of the sampled loop a_k = gain e_k + rate_gain e'_k (without the grid).

    The loop state is the plant's deviation (2) and the held correction (its d/m
    feed-through enters e'): a real eigenvalue near -1 is a mode that alternates
    from step to step, one of modulus > 1 an unstable loop.

    Examples
    --------
    >>> ev = closed_loop_eigenvalues(0.72, 0.062)   # the law the old shipped agent had learned
    >>> round(float(ev.real.min()), 2)               # an alternating mode
    -0.64
    """
    model = CorrectionDynamics(rest_to_rest(0.55, control_step), load, control_step, 0.0)
    gains = np.array([check.finite("gain", gain), check.finite("rate_gain", rate_gain)])
    # a_k = gains . (-(C x_k) - (0, f a_{k-1})): row of the loop matrix for a_k
    row = np.concatenate([-gains @ model.output, [-gains[1] * model.feedthrough]])
    loop = np.zeros((3, 3))
    loop[:2, :2] = model.phi
    loop[:2] += np.outer(model.gamma, row)
    loop[2] = row
    return np.linalg.eigvals(loop)


GAIN_GRID = tuple(0.5 * i for i in range(31))
"""Candidate k_e (m/m) of :func:`validated_gains` and the law studies: 0, 0.5, ..., 15.

The stiffer the law, the narrower the band of k_rate that keeps the 10 ms sampled loop stable:
at k_e = 15 only 0.07 s of the grid, from 15.5 on no k_rate in its steps up to 0.1 s.  A coarser
grid misses the laws that meet the agents' targets: with k_e in (0, 0.5, 1.5, 3, 5, 8) and
k_rate in (0, 0.01, 0.03, 0.06) s, the course's first, no law chosen on validation met either
target (chapter 3)."""

RATE_GAIN_GRID = tuple(round(0.005 * i, 3) for i in range(17))
"""Candidate k_rate (s) of :func:`validated_gains` and the law studies: 0, 0.005, ..., 0.08 (0.1 s
already makes the sampled loop alternate)."""


def validated_gains(feedforward: float = 0.0, time_fraction: float = 1.0,
                    load: ElasticLoad = TESTBED, smoothing: dict | None = None,
                    gains=GAIN_GRID, rate_gains=RATE_GAIN_GRID,
                    actions: int = 101) -> tuple[float, float, float]:
    """The (k_e, k_rate) of the grid that scores best on the held-out validation cases.

    Chosen as the agents' delivered networks are (:mod:`.validation`): on motion
    times and masses that no reported figure uses, with the allowance
    ``max(time_fraction * solid, noise floor)`` at the motion times.  Returns
    (k_e, k_rate, score); a score below 1 meets every held-out case.

    Examples
    --------
    >>> load = TESTBED
    >>> k_e, k_rate, score = validated_gains(load.mass / load.stiffness, 0.2, load,
    ...                                      gains=(3.0, 5.0), rate_gains=(0.06,))
    >>> (k_e, k_rate), score < 1.0
    ((5.0, 0.06), True)
    """
    pairs, residuals, validator = _on_cases(validation_cases(time_fraction, load.mass), feedforward,
                                            load, smoothing, gains, rate_gains, actions=actions)
    scores = validator.score(residuals)
    best = int(np.argmin(scores))  # the first of equal scores, in grid order
    return float(pairs[best, 0]), float(pairs[best, 1]), float(scores[best])


def law_residuals(cases, feedforward: float = 0.0, load: ElasticLoad = TESTBED,
                  smoothing: dict | None = None, gains=GAIN_GRID,
                  rate_gains=RATE_GAIN_GRID, distance: float = PAPER.distance,
                  actions: int = 101) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every law of the grid on ``cases`` (:class:`~.validation.Case`), designed with ``load``,
    on moves of ``distance`` (m), rounded to ``actions`` corrections in +-3 cm.

    Returns (pairs (n, 2) of (k_e, k_rate) in grid order, residuals (cases, n) in
    m/s^2, solid's residual (cases,)), the residuals from
    :class:`~.validation.ResidualMap` (within 1e-3 m/s^2 of the exact metric):
    a whole grid in about a second, for a search; check a chosen law with
    :func:`linear_feedback_design` and the exact metric.

    Examples
    --------
    >>> from elastolab.designs.dqn.validation import Case
    >>> pairs, residuals, solid = law_residuals([Case(0.4, 0.281)], gains=(0.0,), rate_gains=(0.0,))
    >>> round(float(residuals[0, 0] / solid[0]), 6)   # no feedback, no feed-forward: solid
    1.0
    """
    pairs, residuals, validator = _on_cases(cases, feedforward, load, smoothing, gains, rate_gains,
                                            distance, actions)
    return pairs, residuals, np.array([m.solid for m in validator.maps])


def _on_cases(cases, feedforward, load, smoothing, gains, rate_gains, distance=PAPER.distance,
              actions=101):
    """(pairs, residuals (cases, n), the Validator): every pair of the grid is one copy of the
    environment, so one rollout a motion time."""
    check.non_negative("feedforward", feedforward, "s^2")
    pairs, grid = _gain_pairs(gains, rate_gains), action_grid(actions)
    validator = Validator(cases, len(pairs), load, {"observation": "markov", "actions": actions},
                          smoothing or {}, check.positive("distance", distance, "m"))
    return pairs, validator.policy_residuals(_law(*pairs.T, feedforward, grid)), validator


def training_returns(feedforward: float = 0.0, load: ElasticLoad = TESTBED,
                     gains=GAIN_GRID, rate_gains=RATE_GAIN_GRID, duration: float = 0.4,
                     gamma: float = 1.0, starts=None,
                     actions: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """What each law of the grid earns in the agents' training episode.

    Parameters
    ----------
    feedforward, load, gains, rate_gains
        As in :func:`validated_gains`.
    duration : float
        Motion time of the episode (s); the training case is 0.4 s on ``load``.
    gamma : float
        Discount of :func:`~elastolab.designs.dqn.vector_env.episode_return` (1: the
        plain sum of eq. (18)'s rewards; training discounts with its config's gamma).
    starts : array_like (n, 2), optional
        Initial (e, e') in (m, m/s); the return is the mean over them (default: from
        rest; training draws them with :meth:`DQNConfig.start_errors
        <elastolab.designs.dqn.config.DQNConfig.start_errors>`).
    actions : int
        Number of corrections in +-3 cm the laws round to (default 101, the agents').

    Returns
    -------
    pairs : ndarray (n, 2)
        (k_e, k_rate) in grid order.
    returns : ndarray (n,)

    Examples
    --------
    >>> pairs, returns = training_returns(gains=(0.0, 5.0), rate_gains=(0.06,))
    >>> pairs.tolist(), bool(returns[1] > returns[0])    # feedback earns more than none
    ([[0.0, 0.06], [5.0, 0.06]], True)
    """
    pairs, law, envs, starts = _training_episodes(feedforward, load, gains, rate_gains, duration,
                                                  starts, actions)
    returns = episode_return(law, envs, gamma, starts)
    return pairs, returns.reshape(len(pairs), -1).mean(axis=1)


def training_terms(feedforward: float = 0.0, load: ElasticLoad = TESTBED,
                   gains=GAIN_GRID, rate_gains=RATE_GAIN_GRID, duration: float = 0.4,
                   gamma: float = 1.0, starts=None,
                   actions: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """:func:`training_returns` split into the reward's three terms: what each law pays for.

    Parameters as :func:`training_returns`.  Returns (pairs (n, 2), terms (n, 3)): the mean
    over the starts of the discounted sums of |e|, |e'| and 0.5 |a| (:data:`REWARD_TERMS
    <elastolab.designs.dqn.vector_env.REWARD_TERMS>`); minus their sum is the return.

    Examples
    --------
    >>> pairs, terms = training_terms(gains=(0.0, 5.0), rate_gains=(0.06,))
    >>> bool(terms[1, 2] > terms[0, 2])            # the stiffer law corrects more
    True
    """
    pairs, law, envs, starts = _training_episodes(feedforward, load, gains, rate_gains, duration,
                                                  starts, actions)
    terms = episode_terms(law, envs, gamma, starts)
    return pairs, terms.reshape(len(pairs), -1, 3).mean(axis=1)


def _training_episodes(feedforward, load, gains, rate_gains, duration, starts, actions=101):
    """(pairs, the laws' policy, environments, starts): every law of the grid from every start,
    one environment copy each, laws in grid order and the starts fastest."""
    pairs = _gain_pairs(gains, rate_gains)
    check.non_negative("feedforward", feedforward, "s^2")
    starts = start_states(starts)
    laws = np.repeat(pairs, len(starts), axis=0)
    envs = VectorElasticHandling(len(laws), load, duration, observation="markov", actions=actions)
    return pairs, _law(*laws.T, feedforward, envs.actions), envs, np.tile(starts, (len(pairs), 1))


def _gain_pairs(gains, rate_gains) -> np.ndarray:
    """Every (k_e, k_rate) of the two grids, k_rate varying fastest: shape (n, 2)."""
    for name, values in (("gains", gains), ("rate_gains", rate_gains)):
        values = np.asarray(values, dtype=float)
        if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)) or np.any(values < 0):
            raise ValueError(f"{name} must hold finite numbers >= 0; got {values.tolist()}")
    return np.array([(k_e, k_rate) for k_e in gains for k_rate in rate_gains], dtype=float)
