"""Why Double DQN: the max in eq. (5) over noisy estimates is biased upwards.

If every action's true value is 0 and the estimates carry independent
zero-mean noise, max_a Q(s', a) is positive on average (the expected maximum
of noise).  Selecting the action with one estimate and valuing it with an
independent second estimate (Double Q-learning, eq. 6) removes the bias.
"""

from __future__ import annotations

import numpy as np

from ... import _validation as check

__all__ = ["overestimation"]


def overestimation(actions: int = 101, noise: float = 0.1, trials: int = 20_000,
                   seed: int = 0) -> tuple[float, float]:
    """Mean of the single-estimator and the double-estimator targets when all true values are 0.

    Parameters
    ----------
    actions : int
        Number of actions, >= 1 (the paper: 101).
    noise : float
        Standard deviation of each estimate, >= 0.
    trials : int
        Number of random draws averaged.
    seed : int
        Seed of the generator.

    Returns
    -------
    (single, double) : tuple of float
        E[max_a Q(a)] (eq. 5) and E[Q'(argmax_a Q(a))] (eq. 6); the truth is 0.

    Examples
    --------
    >>> single, double = overestimation(actions=101, noise=0.1)
    >>> round(single, 2), abs(double) < 0.005
    (0.25, True)
    """
    actions = check.integer_at_least("actions", actions, 1)
    noise = check.non_negative("noise", noise)
    trials = check.integer_at_least("trials", trials, 1)
    rng = np.random.default_rng(seed)
    online = noise * rng.standard_normal((trials, actions))
    target = noise * rng.standard_normal((trials, actions))
    single = online.max(axis=1).mean()
    double = target[np.arange(trials), online.argmax(axis=1)].mean()
    return float(single), float(double)
