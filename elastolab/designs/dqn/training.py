"""Double DQN training (paper sec. 2.2, eq. 6, Table 1), readable top to bottom.

Two named configurations:

* :data:`TABLE1` -- the paper's hyper-parameters: lr 1e-3, gamma 0.99, replay
  buffer 1e6, minibatch 128, target copy every N = 30 gradient steps, and
  "exploration decay 0.0036" read as eps = max(0.01, exp(-0.0036 episode)),
  uniform random exploration, one gradient step per environment step, the
  last network delivered.
* :data:`RECIPE` -- the same network, eq. (6) target, replay and reward (and the
  same environment, whose observation units suit both), plus

  1. validation of the greedy policy *after smoothing* every 10 episodes,
     delivering the best checkpoint by that score (smoothing-aware scoring);
  2. exploration local to the greedy action (a random action within +-10
     indices, +-6 mm, of the greedy one, with probability eps >= 0.1)
     instead of anywhere in +-3 cm;
  3. a short horizon: gamma = 0.8 with 3-step returns;
  4. 8 episodes in lock step per gradient-step stream (data is cheap,
     gradient steps are not), Adam step size 5e-4 decaying to 5e-5, target
     copy every 100 gradient steps;
  5. a replay buffer of only 5,000 transitions (the last ~16 rounds of 8
     episodes) instead of 1e6.  This is what made training stable.  The
     observation (e, e') does not contain the time, and the unobserved
     reference acceleration drives e'' (m e'' + d e' + c e = m y_ref'' - c a
     - d a'), so Q(s, a) is an average over the moments at which the policy
     visits s.  Old transitions were collected by other policies, which
     visit s at other moments: fitted together with new ones, they give
     targets that fit no policy.  ``benchmarks/train_dqn.py --ablation``
     measures it (chapter 3 shows the shipped result).

All seed sources (python ``random``, numpy, the network initialisation, the
exploration and replay generators) derive from the seed, so a run is
reproducible bit for bit.
"""

from __future__ import annotations

import dataclasses
import math
import random
import time
from dataclasses import dataclass

import numpy as np

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from ...model.simulator import ExactSolution
from ...model.trajectory import rest_to_rest
from .dynamics import ACTIONS
from .network import Adam, QNetwork, double_dqn_target
from .smoothing import raw_profile, raw_residual, smooth
from .vector_env import VectorElasticHandling, rollout

__all__ = ["DQNConfig", "TABLE1", "RECIPE", "CONFIGS", "TrainingResult", "train", "evaluate",
           "score_corrections", "greedy_corrections"]


@dataclass(frozen=True)
class DQNConfig:
    """Every setting of a training run (units: s, m; counts are integers)."""

    name: str = "table1"
    episodes: int = 1500                 # episodes per environment copy
    learning_rate: float = 1e-3          # alpha, eq. (4)
    final_learning_rate: float | None = None  # linear decay to this value (None: constant)
    gamma: float = 0.99                  # discount, eqs. (2)-(6)
    buffer_size: int = 1_000_000         # N_B
    batch_size: int = 128
    target_update: int = 30              # N: gradient steps between target copies
    exploration_decay: float = 0.0036    # eps = max(eps_min, exp(-decay * episode))
    exploration_min: float = 0.01
    exploration_radius: int = 100        # random action uniform within +-radius of the greedy
                                         # index (100: uniform over all actions)
    envs: int = 1                        # episodes run in lock step per seed
    updates_per_step: int = 1            # gradient steps per (lock-step) environment step
    n_step: int = 1                      # n of the n-step return
    learning_starts: int = 1000          # transitions in the buffer before learning
    validate_every: int = 10             # episodes between greedy validations
    deliver_best: bool = False           # deliver the best validated network (else the last)
    duration: float = 0.4                # motion time T of the training reference
    distance: float = 0.55
    control_step: float = 0.01
    settling_time: float = 0.2

    def __post_init__(self):
        for name in ("episodes", "buffer_size", "batch_size", "target_update", "envs",
                     "updates_per_step", "n_step", "validate_every"):
            check.integer_at_least(name, getattr(self, name), 1)
        check.integer_at_least("learning_starts", self.learning_starts, 0)
        check.integer_at_least("exploration_radius", self.exploration_radius, 1)
        check.positive("learning_rate", self.learning_rate)
        check.non_negative("exploration_decay", self.exploration_decay)
        if not 0.0 <= self.gamma < 1.0:
            raise ValueError(f"gamma must be in [0, 1); got {self.gamma!r}")
        if not 0.0 <= self.exploration_min <= 1.0:
            raise ValueError(f"exploration_min must be in [0, 1]; got {self.exploration_min!r}")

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

RECIPE = DQNConfig(
    name="recipe", episodes=800, learning_rate=5e-4, final_learning_rate=5e-5, gamma=0.8,
    n_step=3, exploration_decay=0.01, exploration_min=0.1, exploration_radius=10, envs=8,
    target_update=100, validate_every=10, deliver_best=True, buffer_size=5000,
)
"""The course's recipe for >= 90 % after smoothing (see the module docstring).

``benchmarks/train_dqn.py --goal`` prints what it reaches per seed."""

CONFIGS = {"table1": TABLE1, "recipe": RECIPE}


class ReplayBuffer:
    """Uniform experience replay of n-step transitions, one ring buffer per seed."""

    def __init__(self, seeds: int, capacity: int):
        self.obs = np.zeros((seeds, capacity, 2), np.float32)
        self.next_obs = np.zeros((seeds, capacity, 2), np.float32)
        self.action = np.zeros((seeds, capacity), np.int64)
        self.ret = np.zeros((seeds, capacity), np.float32)
        self.discount = np.zeros((seeds, capacity), np.float32)
        self.capacity, self.size, self.head = capacity, 0, 0

    def add(self, obs, action, ret, next_obs, discount) -> None:
        """Transitions of shape (seeds, n, ...)."""
        n = obs.shape[1]
        idx = (self.head + np.arange(n)) % self.capacity
        for array, value in ((self.obs, obs), (self.action, action), (self.ret, ret),
                             (self.next_obs, next_obs), (self.discount, discount)):
            array[:, idx] = value
        self.head = (self.head + n) % self.capacity
        self.size = min(self.capacity, self.size + n)

    def sample(self, rngs, batch: int):
        idx = np.stack([rng.integers(0, self.size, batch) for rng in rngs])
        rows = np.arange(len(rngs))[:, None]
        return (self.obs[rows, idx], self.action[rows, idx], self.ret[rows, idx],
                self.next_obs[rows, idx], self.discount[rows, idx])


def n_step_transitions(obs, actions, rewards, gamma: float, n: int):
    """(S_t, A_t, G_t^(n), S_{t+n}, gamma^n or 0 if terminal) for whole episodes.

    ``obs`` (seeds, envs, K + 1, 2), ``actions`` and ``rewards`` (seeds, envs, K).
    """
    steps = actions.shape[-1]
    ret = np.zeros(rewards.shape)
    for i in range(n):  # G_t = sum_i gamma^i R_{t+i+1}, cut at the episode end
        ret[..., : steps - i] += gamma**i * rewards[..., i:]
    last = np.minimum(np.arange(steps) + n, steps)
    discount = np.where(np.arange(steps) + n < steps, gamma**n, 0.0)
    def flat(x):  # (seeds, envs, K, ...) -> (seeds, envs * K, ...)
        return x.reshape(x.shape[0], -1, *x.shape[3:])

    return (flat(obs[:, :, :steps]), flat(actions), flat(ret), flat(obs[:, :, last]),
            flat(np.broadcast_to(discount, ret.shape)))


def greedy_corrections(network: QNetwork, envs: VectorElasticHandling) -> np.ndarray:
    """Corrections a_k (count, K) in m of the greedy policy of every network (one env each)."""
    return rollout(lambda obs: network(obs.astype(np.float32)[:, None, :])[:, 0].argmax(axis=-1),
                   envs)


def evaluate(network: QNetwork, load: ElasticLoad = TESTBED, duration: float = 0.4,
             distance: float = 0.55, control_step: float = 0.01, settling_time: float = 0.2,
             window: float = 1.0) -> dict:
    """Raw and smoothed residual and reduction of every network's greedy policy.

    See :func:`score_corrections` for the returned dict.
    """
    reference = rest_to_rest(distance, duration)
    envs = VectorElasticHandling(network.count, load, control_step=control_step,
                                 settling_time=settling_time, reference=reference)
    return score_corrections(greedy_corrections(network, envs), reference, load, control_step,
                             window)


def score_corrections(corrections, reference, load: ElasticLoad, control_step: float = 0.01,
                      window: float = 1.0) -> dict:
    """Residuals (m/s^2) and reductions vs solid of correction sequences (count, K), in m.

    Returns arrays (one entry per row): ``raw_residual``, ``smoothed_residual``,
    ``raw_reduction``, ``smoothed_reduction``, and ``solid_residual`` (a float).
    """
    raw = [raw_profile(reference, a, control_step) for a in np.atleast_2d(corrections)]
    smoothed = [smooth(p, reference.start, reference.goal) for p in raw]
    solid = float(ExactSolution(reference, load).peak_acceleration(reference.duration, reference.duration + window)[0])
    raw_value = raw_residual(raw, reference, load, window)
    smoothed_solution = ExactSolution(smoothed, load)
    smooth_value = smoothed_solution.peak_acceleration(smoothed_solution.durations, smoothed_solution.durations + window)
    return {"solid_residual": solid, "raw_residual": raw_value, "smoothed_residual": smooth_value,
            "raw_reduction": 1.0 - raw_value / solid,
            "smoothed_reduction": 1.0 - smooth_value / solid}


@dataclass
class TrainingResult:
    """Delivered networks, the config, the seeds and the per-validation log."""

    network: QNetwork
    config: DQNConfig
    seeds: list
    log: list       # one dict per validation: episode, wall_time, ... per-seed lists
    wall_time: float


def seed_everything(seed: int) -> None:
    """Fix python's and numpy's global generators (torch is not used in training)."""
    random.seed(seed)
    np.random.seed(seed % 2**32)


def train(config: DQNConfig = RECIPE, seeds=(0,), progress: bool = True,
          load: ElasticLoad = TESTBED) -> TrainingResult:
    """Train one Double DQN per seed (all seeds as one batched network).

    Parameters
    ----------
    config : DQNConfig
        :data:`TABLE1`, :data:`RECIPE` or a variant (``config.replace(...)``).
    seeds : sequence of int
        One independent run per seed; run i depends on seeds[i] only.
    progress : bool
        Show a tqdm progress bar.
    load : ElasticLoad
        The simulated load (the design load).

    Examples
    --------
    >>> result = train(RECIPE.replace(episodes=2, learning_starts=0), seeds=[0], progress=False)
    >>> result.network.count, len(result.log) >= 1
    (1, True)
    """
    from tqdm.auto import tqdm

    seeds = [check.integer_at_least("seed", s, 0) for s in seeds]
    if not seeds:
        raise ValueError("seeds must hold at least one seed; got []")
    seed_everything(seeds[0])
    count, c = len(seeds), config
    rngs = [np.random.default_rng([seed, 1]) for seed in seeds]  # exploration and replay
    online = QNetwork(count, seeds)
    target = online.clone()
    optimizer = Adam(online.theta, c.learning_rate)
    envs = VectorElasticHandling(count * c.envs, load, c.duration, c.distance, c.control_step,
                                 c.settling_time)
    steps = envs.steps
    if c.buffer_size < c.envs * steps:
        raise ValueError(f"buffer_size must be at least envs * steps per episode "
                         f"({c.envs * steps}); got {c.buffer_size}")
    # N_B transitions, but never more than the run produces (the ring never wraps then).
    buffer = ReplayBuffer(count, min(c.buffer_size, c.episodes * c.envs * steps))
    best_score = np.full(count, -np.inf)
    best = online.clone()
    log, gradient_steps, env_steps = [], 0, 0
    start = time.perf_counter()

    bar = tqdm(range(c.episodes), disable=not progress, desc=f"Double DQN ({c.name})")
    for episode in bar:
        # 1. Collect one episode in every environment with eps-greedy exploration.
        epsilon = c.epsilon(episode)
        optimizer.learning_rate = c.learning_rate_at(episode)
        obs_seq = np.zeros((count, c.envs, steps + 1, 2), np.float32)
        act_seq = np.zeros((count, c.envs, steps), np.int64)
        rew_seq = np.zeros((count, c.envs, steps))
        obs = envs.reset().reshape(count, c.envs, 2).astype(np.float32)
        for k in range(steps):
            obs_seq[:, :, k] = obs
            action = online(obs).argmax(axis=-1)
            low = np.maximum(action - c.exploration_radius, 0)
            high = np.minimum(action + c.exploration_radius, ACTIONS.size - 1)
            for i, rng in enumerate(rngs):  # uniform within +-radius of the greedy action
                explore = rng.random(c.envs) < epsilon
                random_action = rng.integers(low[i], high[i] + 1)
                action[i] = np.where(explore, random_action, action[i])
            next_obs, reward, _ = envs.step(action.ravel())
            obs = next_obs.reshape(count, c.envs, 2).astype(np.float32)
            act_seq[:, :, k] = action
            rew_seq[:, :, k] = reward.reshape(count, c.envs)
            env_steps += 1

            # 2. Learn: Double DQN target (eq. 6), squared error, Adam (eq. 4 with Adam steps).
            if buffer.size >= max(c.learning_starts, c.batch_size):
                for _ in range(c.updates_per_step):
                    s, a, ret, s_next, discount = buffer.sample(rngs, c.batch_size)
                    u = double_dqn_target(online, target, ret, s_next, discount)
                    _, grad = online.gradient(s, a, u.astype(np.float32))
                    optimizer.step(grad)
                    gradient_steps += 1
                    if gradient_steps % c.target_update == 0:
                        target.copy_from(online)  # theta^- <- theta every N steps
        obs_seq[:, :, steps] = obs
        buffer.add(*n_step_transitions(obs_seq, act_seq, rew_seq, c.gamma, c.n_step))

        # 3. Validate the greedy policy after smoothing; remember the best network.
        if (episode + 1) % c.validate_every == 0 or episode + 1 == c.episodes:
            scores = evaluate(online, load, c.duration, c.distance, c.control_step, c.settling_time)
            improved = scores["smoothed_reduction"] > best_score
            best_score = np.where(improved, scores["smoothed_reduction"], best_score)
            for i in np.flatnonzero(improved):
                for name in online.shapes:
                    getattr(best, name)[i] = getattr(online, name)[i]
            log.append({
                "episode": episode + 1, "env_steps": env_steps * c.envs,
                "gradient_steps": gradient_steps, "wall_time": time.perf_counter() - start,
                "epsilon": epsilon, "return": rew_seq.sum(axis=-1).mean(axis=-1).tolist(),
                "raw_reduction": scores["raw_reduction"].tolist(),
                "smoothed_reduction": scores["smoothed_reduction"].tolist(),
                "best_smoothed_reduction": best_score.tolist(),
            })
            bar.set_postfix(smoothed=f"{np.median(scores['smoothed_reduction']):.1%}",
                            best=f"{np.median(best_score):.1%}")
    delivered = best if c.deliver_best else online
    return TrainingResult(delivered, config, seeds, log, time.perf_counter() - start)
