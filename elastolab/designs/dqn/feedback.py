"""A fixed linear feedback in the agent's action space: the yardstick for the learned policy.

The Double DQN picks one of 101 corrections from the tracking error (e, e').  A plain
proportional-derivative law on the same grid, a = k_e e + k_rate e' rounded to the nearest
action, shows what the action space allows without any learning.
"""

from __future__ import annotations

import numpy as np

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.trajectory import Trajectory
from .dynamics import ACTIONS
from .vector_env import OBSERVATION_SCALE, VectorElasticHandling, rollout

__all__ = ["linear_feedback_corrections"]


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
        One correction per control step, each one of :data:`~elastolab.dqn.ACTIONS`.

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
