"""Every setting of a Double DQN training run in one dataclass, and the named configurations.

* :data:`TABLE1` -- the paper's Table 1: lr 1e-3, gamma 0.99, replay buffer
  1e6, minibatch 128, target copy every N = 30 gradient steps, "exploration
  decay 0.0036" read as eps = max(0.01, exp(-0.0036 episode)), uniform random
  exploration, one gradient step per environment step, the last network
  delivered, every episode from rest.
* :data:`DQN` -- the paper's agent (state eq. 17, reward eq. 18, 101
  actions, 2-48-101, eq. 6 target) with what the paper leaves open chosen
  to generalise (see the field comments and ``benchmarks/train_dqn.py --goal``).
* :data:`DQN_MARKOV` -- the same, observing y_ref'' as well (a stated
  departure from eq. 17).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ... import _validation as check
from .vector_env import OBSERVATIONS
from ...model.scenario import PAPER

__all__ = ["DQNConfig", "TABLE1", "DQN", "DQN_MARKOV", "CONFIGS", "LOSSES"]

LOSSES = ("mse", "huber")


@dataclass(frozen=True)
class DQNConfig:
    """Every setting of a training run (units: s, m; counts are integers)."""

    name: str = "table1"
    observation: str = "error"           # "error": (e, e') of eq. (17); "markov": + y_ref''
    episodes: int = 1500                 # episodes per environment copy
    learning_rate: float = 1e-3          # alpha, eq. (4)
    final_learning_rate: float | None = None  # linear decay to this value (None: constant)
    gamma: float = 0.99                  # discount, eqs. (2)-(6)
    buffer_size: int = 1_000_000         # N_B
    batch_size: int = 128
    target_update: int = 30              # N: gradient steps between target copies
    loss: str = "mse"                    # "mse" or "huber" (smooth L1, delta 1)
    zero_output: bool = False            # output layer starts at 0 (optimistic: all actions 0)
    mirror: bool = False                 # learn from every transition mirrored as well, (-S, -A)
    exploration_decay: float = 0.0036    # eps = max(eps_min, exp(-decay * episode))
    exploration_min: float = 0.01
    exploration_radius: int = 100        # random action uniform within +-radius of the greedy
                                         # index (100: uniform over all actions)
    observation_units: tuple = (0.002, 0.05)  # units of e (m) and e' (m/s) the network sees
    initial_error: float = 0.0           # episodes start with |e| <= this (m), uniform
    initial_rate: float = 0.0            # and |e'| <= this (m/s)
    envs: int = 1                        # episodes run in lock step per seed
    updates_per_step: int = 1            # gradient steps per (lock-step) environment step
    n_step: int = 1                      # n of the n-step return
    learning_starts: int = 1000          # transitions in the buffer before learning
    validate_every: int = 10             # episodes between greedy validations
    deliver: str = "last"                # "last" network or "validated" (best held-out score)
    time_fraction: float = 1.0           # validation allowance at the held-out motion times
    jerk_weight: float = 0.0             # smoothing: weight of int (P''')^2 in s^6
    readout_widths: tuple = (1,)         # validated and deployed action: argmax of Q averaged over
                                         # w neighbouring actions (odd; 1: argmax Q), w one of these,
                                         # chosen with the network on the validation cases
    duration: float = PAPER.duration     # motion time T of the training reference
    distance: float = PAPER.distance
    control_step: float = PAPER.control_step
    settling_time: float = PAPER.settling_time

    def __post_init__(self):
        if not hasattr(self.observation_units, "__len__") or len(self.observation_units) != 2:
            raise ValueError(f"observation_units must be (m, m/s); got {self.observation_units!r}")
        object.__setattr__(self, "observation_units", tuple(self.observation_units))
        for i, unit in enumerate(self.observation_units):
            check.positive(f"observation_units[{i}]", unit)
        for name in ("zero_output", "mirror"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} must be True or False; got {getattr(self, name)!r}")
        for name in ("episodes", "buffer_size", "batch_size", "target_update", "envs",
                     "updates_per_step", "n_step", "validate_every"):
            check.integer_at_least(name, getattr(self, name), 1)
        check.integer_at_least("learning_starts", self.learning_starts, 0)
        widths = self.readout_widths
        if (not isinstance(widths, (tuple, list)) or not widths
                or any(isinstance(w, bool) or not isinstance(w, int) or w < 1 or w % 2 != 1
                       for w in widths)):
            raise ValueError(f"readout_widths must be a non-empty sequence of odd integers >= 1; "
                             f"got {widths!r}")
        object.__setattr__(self, "readout_widths", tuple(widths))
        check.integer_at_least("exploration_radius", self.exploration_radius, 1)
        check.positive("learning_rate", self.learning_rate)
        if self.final_learning_rate is not None:
            check.positive("final_learning_rate", self.final_learning_rate)
        for name in ("exploration_decay", "initial_error", "initial_rate", "jerk_weight"):
            check.non_negative(name, getattr(self, name))
        check.positive("time_fraction", self.time_fraction)
        for name in ("duration", "distance", "control_step"):
            check.positive(name, getattr(self, name))
        check.non_negative("settling_time", self.settling_time)
        check.choice("observation", self.observation, OBSERVATIONS)
        check.choice("loss", self.loss, LOSSES)
        check.choice("deliver", self.deliver, ("last", "validated"))
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError(f"gamma must be in [0, 1); got {self.gamma!r}")
        if not 0.0 <= self.exploration_min <= 1.0:
            raise ValueError(f"exploration_min must be in [0, 1]; got {self.exploration_min!r}")

    @property
    def env_options(self) -> dict:
        """Keyword arguments of :class:`~elastolab.designs.dqn.vector_env.VectorElasticHandling`
        that define what the network observes."""
        return {"observation": self.observation, "units": self.observation_units}

    @property
    def smoothing(self) -> dict:
        """Keyword arguments of the deployed smoothing (:mod:`elastolab.designs.dqn.smoothing`)."""
        return {"jerk_weight": self.jerk_weight}

    def start_errors(self, rng, count: int):
        """``count`` initial (e, e') in (m, m/s), uniform within (+-initial_error, +-initial_rate):
        how training starts its episodes, drawn from the numpy Generator ``rng``."""
        return rng.uniform(-1.0, 1.0, (count, 2)) * (self.initial_error, self.initial_rate)

    def epsilon(self, episode: int) -> float:
        """Exploration probability in ``episode`` (0-based)."""
        return max(self.exploration_min, math.exp(-self.exploration_decay * episode))

    def learning_rate_at(self, episode: int) -> float:
        """Adam step size in ``episode``: constant, or linear to ``final_learning_rate``."""
        if self.final_learning_rate is None:
            return self.learning_rate
        fraction = episode / max(1, self.episodes - 1)
        return self.learning_rate + fraction * (self.final_learning_rate - self.learning_rate)

    def replace(self, **changes) -> "DQNConfig":
        return dataclasses.replace(self, **changes)


TABLE1 = DQNConfig()
"""The paper's Table 1 (see the module docstring for how 'decay' is read)."""

DQN = DQNConfig(
    name="dqn", episodes=1000, learning_rate=5e-4, final_learning_rate=5e-5, gamma=0.9,
    batch_size=256, n_step=3, exploration_decay=0.01, exploration_min=0.5, exploration_radius=2,
    envs=8, target_update=100, validate_every=5, deliver="validated", buffer_size=5000,
    initial_error=0.0005, initial_rate=0.0125, mirror=True, zero_output=True, jerk_weight=1e-12,
    readout_widths=(1, 3, 5, 7, 9, 11, 13),
)
"""The paper's agent (eq. 17 state, eq. 18 reward, 101 actions, 2-48-101, eq. 6 target).

What the paper leaves open, chosen by measurement (``benchmarks/train_dqn.py --goal --set``,
five seeds a variant): episodes start from random tracking errors (|e| <= 0.5 mm,
|e'| <= 0.0125 m/s), so Q is learned on a neighbourhood of the origin, small enough that
the objective prefers a stiff tracking law (chapter 3); every transition is also learned
mirrored (``mirror``), so the greedy action at e = e' = 0 is no correction; exploration
jitters the greedy action by up to 2 indices (1.2 mm) half of the time, so the neighbouring
actions' values are learned; the output layer starts at zero; gamma 0.9 with 3-step
returns, minibatches of 256, 8 episodes in lock step, a replay memory of 5,000
transitions; every 5 episodes the greedy policy is scored on the held-out cases of
:mod:`.validation`, each network read out seven ways, and the best network with its
readout is delivered: the greedy action is the argmax of Q averaged over w neighbouring
actions, w = 1 (argmax Q), 3, ..., 13 (up to +-3.6 mm; small differences between
neighbouring actions' values no longer move it), w chosen with the network, on the
validation cases alone; the smoothing keeps pins 0-2 and penalises jerk (1e-12 s^6,
about 16 Hz)."""

DQN_MARKOV = DQN.replace(name="dqn_markov", observation="markov", time_fraction=0.2, n_step=1,
                         exploration_radius=3, exploration_min=0.3, zero_output=False, mirror=False)
"""``dqn`` observing y_ref'' as well (a stated departure from eq. 17), with 1-step targets
(no exploratory actions inside a target), exploration within 3 indices, 30 % of the time,
no mirrored transitions; validated and delivered with ``dqn``'s seven readouts (five seeds:
the median worst motion time 3.6 times the allowance, against 6.2 with the plain argmax alone).

``dqn``'s starts, gamma, minibatch and episodes serve this agent too (five seeds each,
``benchmarks/train_dqn.py --goal --method dqn_markov --set ...``: against the earlier
settings, starts of 2 mm and 0.05 m/s, gamma 0.8, minibatches of 128 and 800 episodes, a
higher training-case reduction and a smaller worst motion time); mirrored as well, the
training case and 200 g got worse.  No start size makes its objective prefer a law stiff
enough for its target (chapter 3)."""

CONFIGS = {"table1": TABLE1, "dqn": DQN, "dqn_markov": DQN_MARKOV}
