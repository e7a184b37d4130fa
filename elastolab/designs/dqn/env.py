"""The Gymnasium environment of the paper's Double DQN (sections 3.2 and 4)."""

from __future__ import annotations

import numpy as np
import gymnasium as gym
from gymnasium import spaces

from ...model.load import TESTBED, ElasticLoad
from ...model.trajectory import Trajectory
from .dynamics import ACTIONS
from .vector_env import VectorElasticHandling

__all__ = ["ElasticHandlingEnv"]


class ElasticHandlingEnv(gym.Env):
    """
    ## Description

    A TCP carries an object on an elastic gripper (a base-excited spring and
    mass, eq. 7: m y'' + d y' + c y = d u' + c u) along a degree-9
    rest-to-rest reference y_ref(t) over 0.55 m in T = 0.4 s.  Following the
    reference directly leaves the object swinging after arrival.  At every
    control step the agent adds a position correction a to the reference,
    p(t) = y_ref(t) + a (eq. 16), held for one step, so that the object
    tracks the reference and arrives at rest.

    The motion is simulated exactly (no integrator): the reference response
    comes from :class:`elastolab.ExactSolution`, the held corrections from
    the zero-order-hold discretisation of eq. (8)
    (:class:`elastolab.dqn.dynamics.CorrectionDynamics`).

    ## Action Space

    `Discrete(101)`: action i adds a = -0.03 + 0.0006 i m (101 equally
    spaced corrections from -3 cm to 3 cm; i = 50 is no correction).

    ## Observation Space

    `Box(-inf, inf, (2,), float32)`: the tracking error of eq. (17), scaled,
    just before the action is applied:

    | Num | Observation             | Unit     |
    |-----|-------------------------|----------|
    | 0   | e  = y_ref - y          | 2 mm     |
    | 1   | e' = y_ref' - y'        | 0.05 m/s |

    These units make both entries of order one where a good policy keeps
    them (a few mm and a few cm/s); the plain reference reaches about 9 and 16.

    ## Rewards

    Eq. (18) in SI values after the step: r = -|e| - |e'| - 0.5 |a|.
    After the last decision the TCP steps to the goal and holds it.  No
    action can change the motion after T, so the settling window is folded
    into the last reward: it adds -(|e| + |e'|) at every control step of the
    window [T, T + settling_time].  The return is therefore 0 only for a
    perfect, swing-free motion.

    ## Starting State

    TCP and object at rest at the start of the reference (e = e' = 0).
    There is no randomness: the episode is deterministic.

    ## Episode End

    The episode terminates after T / control_step decisions (40 by
    default), at the arrival time T.  There is no truncation.

    ## Arguments

    ```python
    import gymnasium as gym
    import elastolab.dqn  # registers the environment
    env = gym.make("elastolab/ElasticHandling-v0", duration=0.4, distance=0.55)
    ```

    * `load`: the simulated :class:`elastolab.ElasticLoad` (default: the
      paper's testbed, m = 0.281 kg, c = 702 N/m, d = 0.135 N s/m).
    * `duration`: motion time T in s (default 0.4), a multiple of
      `control_step`.
    * `distance`: travel in m (default 0.55).
    * `control_step`: time each action is held, in s (default 0.01).
    * `settling_time`: window after T paid for by the last reward, in s
      (default 0.2), a multiple of `control_step`.
    * `reference`: a :class:`elastolab.Trajectory` to use instead of the
      degree-9 reference (then `duration` and `distance` are ignored).

    Bad values raise `ValueError` naming the argument.

    ## Version History

    * v0: Initial version (elastolab 0.1).

    Examples
    --------
    >>> env = ElasticHandlingEnv()
    >>> obs, info = env.reset(seed=0)
    >>> obs.dtype, int(env.action_space.n)
    (dtype('float32'), 101)
    """

    metadata = {"render_modes": []}

    def __init__(self, load: ElasticLoad = TESTBED, duration: float = 0.4, distance: float = 0.55,
                 control_step: float = 0.01, settling_time: float = 0.2,
                 reference: Trajectory | None = None):
        self._episode = VectorElasticHandling(1, load, duration, distance, control_step,
                                              settling_time, reference)
        self.action_space = spaces.Discrete(ACTIONS.size)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(2,), dtype=np.float32)

    @property
    def model(self):
        """The exact discrete-time model (:class:`~elastolab.dqn.dynamics.CorrectionDynamics`)."""
        return self._episode.model

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self._episode.reset()[0].astype(np.float32), {}

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in 0..{ACTIONS.size - 1}; got {action!r}")
        obs, reward, done = self._episode.step(np.array([int(action)]))
        info = {"correction": float(ACTIONS[int(action)]), "time": float(self.model.times[self._episode.k])}
        return obs[0].astype(np.float32), float(reward[0]), bool(done), False, info
