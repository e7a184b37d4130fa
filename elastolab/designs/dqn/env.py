"""The Gymnasium environment of the paper's Double DQN (sections 3.2 and 4).

``import elastolab`` registers it with Gymnasium as ``"elastolab/ElasticHandling-v0"``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.trajectory import Trajectory
from .dynamics import ACTIONS
from .vector_env import VectorElasticHandling
from ...model.scenario import PAPER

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
    (:class:`elastolab.designs.dqn.dynamics.CorrectionDynamics`).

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
    | 2   | y_ref'' (``observation="markov"`` only) | 20 m/s^2 |

    These units make the entries of order one where a good policy keeps
    them (a few mm and a few cm/s); the plain reference reaches about 9 and 16.
    With `observation="markov"` (a departure from eq. 17) the third entry is
    the reference's acceleration over the coming control step: the error
    obeys m e'' + d e' + c e = m y_ref'' - c a - d a', so without it the
    observation hides what drives the error.

    ## Rewards

    Eq. (18) in SI values after the step: r = -|e| - |e'| - 0.5 |a|.
    After the last decision the TCP steps to the goal and holds it.  No
    action can change the motion after T, so the settling window is folded
    into the last reward: it adds -(|e| + |e'|) at every control step of the
    window [T, T + settling_time].  The return is therefore 0 only for a
    perfect, swing-free motion.

    ## Starting State

    By default TCP and object at rest at the start of the reference
    (e = e' = 0), and the episode is deterministic.  With `initial_error`
    and `initial_rate` > 0 the object starts with e and e' drawn uniformly
    from [-initial_error, initial_error] x [-initial_rate, initial_rate]
    (from the generator that `reset(seed=...)` seeds).

    ## Episode End

    The episode terminates after T / control_step decisions (40 by
    default), at the arrival time T.  There is no truncation.

    ## Rendering

    `render_mode=None` (default) or `"rgb_array"`: `render()` returns a
    64 x 320 RGB image of the track with the TCP (grey) and the object (blue).

    ## Arguments

    ```python
    import gymnasium as gym
    import elastolab  # registers the environment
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
    * `observation`: `"error"` (eq. 17, default) or `"markov"`.
    * `initial_error`, `initial_rate`: half-widths of the random start (m, m/s).
    * `units`: units of e (m) and e' (m/s) in the observation (default 2 mm, 0.05 m/s).
    * `render_mode`: `None` or `"rgb_array"`.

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

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, load: ElasticLoad = TESTBED, duration: float = PAPER.duration,
                 distance: float = PAPER.distance, control_step: float = PAPER.control_step,
                 settling_time: float = PAPER.settling_time,
                 reference: Trajectory | None = None, observation: str = "error",
                 initial_error: float = 0.0, initial_rate: float = 0.0,
                 units=(0.002, 0.05), render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array'; got {render_mode!r}")
        self.render_mode = render_mode
        self._episode = VectorElasticHandling(1, load, duration, distance, control_step,
                                              settling_time, reference, observation, units)
        self._half_widths = np.array([check.non_negative("initial_error", initial_error, "m"),
                                      check.non_negative("initial_rate", initial_rate, "m/s")])
        self.action_space = spaces.Discrete(ACTIONS.size)
        size = self._episode.observation_size
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(size,), dtype=np.float32)
        self._obs = np.zeros(size)

    @property
    def model(self):
        """The exact discrete-time model (:class:`~elastolab.designs.dqn.dynamics.CorrectionDynamics`)."""
        return self._episode.model

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        errors = None
        if self._half_widths.any():
            errors = self.np_random.uniform(-1.0, 1.0, 2) * self._half_widths
        self._obs = self._episode.reset(errors)[0]
        return self._obs.astype(np.float32), {}

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an integer in 0..{ACTIONS.size - 1}; got {action!r}")
        obs, reward, done = self._episode.step(np.array([int(action)]))
        self._obs = obs[0]
        info = {"correction": float(ACTIONS[int(action)]),
                "time": float(self.model.times[self._episode.k])}
        return self._obs.astype(np.float32), float(reward[0]), bool(done), False, info

    def render(self):
        """A 64 x 320 RGB image (uint8) of TCP and object on the track, or None."""
        if self.render_mode is None:
            return None
        model, k = self.model, self._episode.k
        goal, start = model.reference.goal, model.reference.start
        target = float(model.reference(model.times[k]))
        tcp = target + float(self._episode.correction[0])
        obj = target - float(self._obs[0]) * self._episode.units[0]  # y = y_ref - e
        image = np.full((64, 320, 3), 255, np.uint8)
        image[40:42, 10:310] = 180  # the track

        def column(x):
            return int(np.clip(10 + 300 * (x - start) / ((goal - start) or 1.0), 4, 315))

        image[20:40, column(tcp) - 4:column(tcp) + 4] = (97, 97, 97)
        image[44:60, column(obj) - 4:column(obj) + 4] = (0, 114, 178)
        return image
