"""A fixed linear feedback in the agent's action space: the yardstick for the learned policy.

The Double DQN picks one of 101 corrections from the tracking error (e, e').  A plain
proportional-derivative law on the same grid, a = k_e e + k_rate e' rounded to the nearest
action, shows what the action space allows without any learning.
"""

from __future__ import annotations

import numpy as np

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.trajectory import Trajectory, rest_to_rest
from .dynamics import ACTIONS, CorrectionDynamics
from .smoothing import smooth_corrections
from .vector_env import OBSERVATION_SCALE, VectorElasticHandling, rollout

__all__ = ["linear_feedback_corrections", "linear_feedback_design", "closed_loop_eigenvalues"]


def linear_feedback_corrections(reference: Trajectory, load: ElasticLoad = TESTBED,
                                gain: float = 1.5, rate_gain: float = 0.03,
                                control_step: float = 0.01) -> np.ndarray:
    """Corrections a_k in m of the law a = gain e + rate_gain e' on the action grid.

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

    Returns
    -------
    ndarray (K,)
        One correction per control step, each one of :data:`~elastolab.designs.dqn.ACTIONS`.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> a = linear_feedback_corrections(rest_to_rest(0.55, 0.4))
    >>> a.shape, bool(np.isin(a, ACTIONS).all())
    ((40,), True)
    """
    check.non_negative("gain", gain)
    check.non_negative("rate_gain", rate_gain)
    envs = VectorElasticHandling(1, load, control_step=control_step, reference=reference)
    spacing = ACTIONS[1] - ACTIONS[0]

    def policy(obs):
        e, rate = (obs * OBSERVATION_SCALE).T
        index = np.rint((gain * e + rate_gain * rate - ACTIONS[0]) / spacing)
        return np.clip(index, 0, ACTIONS.size - 1).astype(int)

    return rollout(policy, envs)[0]


def linear_feedback_design(reference: Trajectory, load: ElasticLoad = TESTBED,
                           gain: float = 1.5, rate_gain: float = 0.03,
                           control_step: float = 0.01, **smoothing) -> Trajectory:
    """The yardstick's TCP profile: its corrections smoothed as the agents' are.

    ``smoothing``: keyword arguments of :func:`~elastolab.designs.dqn.smoothing.smooth_corrections`.

    Examples
    --------
    >>> from elastolab import rest_to_rest, residual_acceleration
    >>> u = linear_feedback_design(rest_to_rest(0.55, 0.4))
    >>> round(residual_acceleration(u, TESTBED), 2)    # solid: 12.94 m/s^2
    0.75
    """
    corrections = linear_feedback_corrections(reference, load, gain, rate_gain, control_step)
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
