"""Double DQN training in torch (paper sec. 2.2, eqs. 4-6), readable top to bottom.

:func:`train` runs one independent Double DQN per seed, all seeds as one
batched :class:`~elastolab.designs.dqn.network.QNetwork`:

1. collect one episode in every environment copy with eps-greedy actions (with
   ``config.mirror``, store every transition's mirror image as well: :func:`mirrored`);
2. after every environment step, sample minibatches from the replay buffer
   and take gradient steps on (Q(S, A) - U)^2 (or its Huber form), U the
   Double DQN target of eq. (6), with ``torch.optim.Adam``; copy the online
   network into the target network every N gradient steps;
3. every ``validate_every`` episodes, roll out the greedy policy on the
   held-out validation cases (:mod:`.validation`), read out with each of
   ``config.readout_widths``, and keep the best network with its readout (exploring, the
   agent acts on argmax Q).  The rollouts run in a second process while training goes on
   (:mod:`.background`), with the same result.

Everything random derives from the seed (network initialisation, initial
errors, exploration, replay sampling), and torch runs on one thread, so a
run is reproducible bit for bit.  Ctrl-C ends training early: :func:`train`
returns what it has (``result.interrupted``), the best validated network
included.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import torch

from ... import _validation as check
from ...model.load import TESTBED, ElasticLoad
from .config import DQN, DQNConfig
from .dynamics import ACTIONS
from .network import QNetwork, double_dqn_target
from .background import Validations
from .policy import greedy
from .vector_env import VectorElasticHandling

__all__ = ["TrainingResult", "train", "ReplayBuffer", "n_step_transitions", "mirrored",
           "td_loss", "TORCH_THREADS"]

TORCH_THREADS = 1
"""Threads torch uses while training: a 2-48-101 network is too small to share
(``benchmarks/train_dqn.py --threads`` measures 1 against 2)."""


class ReplayBuffer:
    """Uniform experience replay of n-step transitions, one ring buffer per seed."""

    def __init__(self, seeds: int, capacity: int, obs_size: int):
        self.obs = np.zeros((seeds, capacity, obs_size), np.float32)
        self.next_obs = np.zeros((seeds, capacity, obs_size), np.float32)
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
        """A minibatch per seed, as torch tensors (seeds, batch, ...)."""
        idx = np.stack([rng.integers(0, self.size, batch) for rng in rngs])
        rows = np.arange(len(rngs))[:, None]
        return tuple(torch.from_numpy(a[rows, idx]) for a in
                     (self.obs, self.action, self.ret, self.next_obs, self.discount))


def n_step_transitions(obs, actions, rewards, gamma: float, n: int):
    """(S_t, A_t, G_t^(n), S_{t+n}, gamma^n or 0 if terminal) for whole episodes.

    ``obs`` (seeds, envs, K + 1, size), ``actions`` and ``rewards`` (seeds, envs, K).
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


def mirrored(transitions):
    """The transitions followed by their mirror images (-S, -A, G, -S', discount).

    Eqs. (7) and (18) are unchanged when e, e', y_ref'' and a all change sign: the mirror
    image of a transition is what the same episode gives when the move goes the other way
    (``-distance``) and every correction is negated, with the same reward.  Shapes as
    :func:`n_step_transitions` returns them (seeds, n, ...); the result has 2 n per seed.
    """
    obs, action, ret, next_obs, discount = transitions
    images = (-obs, ACTIONS.size - 1 - action, ret, -next_obs, discount)
    return tuple(np.concatenate([a, b], axis=1) for a, b in zip(transitions, images))


def td_loss(online: QNetwork, target: QNetwork, batch, loss: str = "mse") -> torch.Tensor:
    """Sum over networks of the mean TD loss between Q(S, A; theta) and U of eq. (6)."""
    obs, action, ret, next_obs, discount = batch
    u = double_dqn_target(online, target, ret, next_obs, discount)
    q = online(obs).gather(-1, action[..., None]).squeeze(-1)
    if loss == "huber":
        per_sample = torch.nn.functional.smooth_l1_loss(q, u, reduction="none")
    else:
        per_sample = (q - u).square()
    return per_sample.mean(dim=1).sum()


@dataclass
class TrainingResult:
    """Delivered weights (numpy, one network per seed) with their readout widths, the config,
    the seeds and the log."""

    weights: dict
    config: DQNConfig
    seeds: list
    log: list = field(default_factory=list)   # one dict per validation, per-seed lists; its
                                              # wall_time: when the network was handed over
    wall_time: float = 0.0   # s, from the start of the training loop
    cpu_time: float = 0.0    # s of processor time of this process over the same span
    interrupted: bool = False
    readout_widths: list = field(default_factory=list)   # one per seed, chosen by validation


def train(config: DQNConfig = DQN, seeds=(0,), progress: bool = True,
          load: ElasticLoad = TESTBED, on_validation=None,
          background: bool = True) -> TrainingResult:
    """Train one Double DQN per seed (all seeds as one batched network).

    Parameters
    ----------
    config : DQNConfig
        :data:`~elastolab.designs.dqn.config.DQN`, ``DQN_MARKOV``, ``TABLE1`` or a
        variant (``config.replace(...)``).
    seeds : sequence of int
        One independent run per seed: run i draws from seeds[i] only, and no
        data passes between runs.  Not bit for bit, though: the batched products
        round a network beside others differently from the same network alone,
        and over a whole run the two part ways into different agents.  The
        shipped agents and ``benchmarks/train_dqn.py --goal`` train each seed
        alone.
    progress : bool
        Show a tqdm progress bar on stderr.
    load : ElasticLoad
        The simulated load (the design load).
    on_validation : callable, optional
        Called after every validation with a copy of the networks just validated (a dict of
        numpy arrays, one network per seed): to study the choice (:mod:`elastolab.evaluation.selection`).
    background : bool
        Validate in a second process while training goes on (:mod:`.background`; the
        result is the same, the wall time shorter on two cores), else in this one.

    Returns
    -------
    TrainingResult
        With ``config.deliver == "validated"`` the network of the best
        validation score, with the readout width that scored it
        (``readout_widths``), else the last network, with the width its last
        validation chose.  Ctrl-C (KeyboardInterrupt) stops
        training and returns what was reached, ``interrupted=True``.

    Examples
    --------
    >>> from elastolab.designs.dqn.config import DQN
    >>> result = train(DQN.replace(episodes=2, learning_starts=0, validate_every=1),
    ...                seeds=[0], progress=False, background=False)
    >>> result.weights["w1"].shape, len(result.log)
    ((1, 2, 48), 2)
    """
    from tqdm.auto import tqdm

    seeds = [check.integer_at_least("seed", s, 0) for s in seeds]
    if not seeds:
        raise ValueError("seeds must hold at least one seed; got []")
    c, count = config, len(seeds)
    torch.set_num_threads(TORCH_THREADS)
    rngs = [np.random.default_rng([seed, 1]) for seed in seeds]  # errors, exploration, replay
    envs = VectorElasticHandling(count * c.envs, load, c.duration, c.distance, c.control_step,
                                 c.settling_time, **c.env_options)
    steps, size = envs.steps, envs.observation_size
    per_episode = c.envs * steps * (2 if c.mirror else 1)  # transitions stored per episode
    if c.buffer_size < per_episode:
        raise ValueError(f"buffer_size must be at least envs * steps per episode"
                         f"{' x 2 (mirror)' if c.mirror else ''} ({per_episode}); "
                         f"got {c.buffer_size}")
    online = QNetwork(count, seeds, size, c.zero_output)
    target = QNetwork(count, seeds, size, c.zero_output)
    target.load_state_dict(online.state_dict())
    optimizer = torch.optim.Adam(online.parameters(), lr=c.learning_rate, fused=True)
    acting = online.numpy_views()  # numpy views of the online weights: greedy actions
    # N_B transitions, but never more than the run produces (the ring never wraps then).
    buffer = ReplayBuffer(count, min(c.buffer_size, c.episodes * per_episode), size)
    validations = Validations(config, count, load, background)
    best_score = np.full(count, np.inf)
    best = {name: w.copy() for name, w in acting.items()}
    best_width = np.full(count, c.readout_widths[0])
    result = TrainingResult(best, config, seeds)

    def keep(entry: dict, validated: dict, outcome) -> None:
        """Log a validation and keep every network that beats its best score so far."""
        nonlocal best_score, best_width
        improved = outcome.score < best_score
        best_score = np.where(improved, outcome.score, best_score)
        best_width = np.where(improved, outcome.width, best_width)
        for name, w in validated.items():
            best[name][improved] = w[improved]
        result.log.append({
            **entry, "validation_score": outcome.score.tolist(),
            "readout_width": outcome.width.tolist(), "best_validation_score": best_score.tolist(),
            "validation_residuals": outcome.residuals.T.tolist(),
            "training_case_reduction": outcome.training_case_reduction.tolist(),
        })
        bar.set_postfix(score=f"{np.median(outcome.score):.2f}",
                        best=f"{np.median(best_score):.2f}")

    gradient_steps = 0
    start, cpu_start = time.perf_counter(), time.process_time()
    bar = tqdm(range(c.episodes), disable=not progress, desc=f"Double DQN ({c.name})",
               unit="episode")
    try:
        for episode in bar:
            # 1. Collect one episode in every environment with eps-greedy exploration.
            epsilon = c.epsilon(episode)
            for group in optimizer.param_groups:
                group["lr"] = c.learning_rate_at(episode)
            obs_seq = np.zeros((count, c.envs, steps + 1, size), np.float32)
            act_seq = np.zeros((count, c.envs, steps), np.int64)
            rew_seq = np.zeros((count, c.envs, steps))
            errors = np.concatenate([c.start_errors(rng, c.envs) for rng in rngs])
            obs = envs.reset(errors).reshape(count, c.envs, size).astype(np.float32)
            for k in range(steps):
                obs_seq[:, :, k] = obs
                action = greedy(acting, obs)
                low = np.maximum(action - c.exploration_radius, 0)
                high = np.minimum(action + c.exploration_radius, ACTIONS.size - 1)
                for i, rng in enumerate(rngs):  # uniform within +-radius of the greedy action
                    explore = rng.random(c.envs) < epsilon
                    action[i] = np.where(explore, rng.integers(low[i], high[i] + 1), action[i])
                next_obs, reward, _ = envs.step(action.ravel())
                obs = next_obs.reshape(count, c.envs, size).astype(np.float32)
                act_seq[:, :, k] = action
                rew_seq[:, :, k] = reward.reshape(count, c.envs)

                # 2. Learn: Double DQN target (eq. 6), TD loss, Adam; target copy every N steps.
                if buffer.size >= max(c.learning_starts, c.batch_size):
                    for _ in range(c.updates_per_step):
                        loss = td_loss(online, target, buffer.sample(rngs, c.batch_size), c.loss)
                        optimizer.zero_grad(set_to_none=True)
                        loss.backward()
                        optimizer.step()
                        gradient_steps += 1
                        if gradient_steps % c.target_update == 0:
                            target.load_state_dict(online.state_dict())  # theta^- <- theta
            obs_seq[:, :, steps] = obs
            transitions = n_step_transitions(obs_seq, act_seq, rew_seq, c.gamma, c.n_step)
            buffer.add(*(mirrored(transitions) if c.mirror else transitions))

            # 3. Validate the greedy policy on the held-out cases (in a second process, while
            #    training goes on); keep the best network.
            if (episode + 1) % c.validate_every == 0 or episode + 1 == c.episodes:
                validated = {name: w.copy() for name, w in acting.items()}
                validations.submit(validated, {
                    "episode": episode + 1, "env_steps": (episode + 1) * c.envs * steps,
                    "gradient_steps": gradient_steps, "wall_time": time.perf_counter() - start,
                    "epsilon": epsilon, "return": rew_seq.sum(axis=-1).mean(axis=-1).tolist()})
                if on_validation is not None:
                    on_validation({name: w.copy() for name, w in validated.items()})
            for done in validations.collect(wait=False):
                keep(*done)
    except KeyboardInterrupt:
        result.interrupted = True
    finally:
        bar.close()
        try:
            for done in validations.collect():  # every validation handed over, Ctrl-C or not
                keep(*done)
        except KeyboardInterrupt:  # Ctrl-C while waiting for them: keep those collected
            result.interrupted = True
        finally:
            validations.close()
    result.readout_widths = [int(w) for w in best_width]
    if c.deliver == "last" or not result.log:
        result.weights = {name: w.copy() for name, w in acting.items()}
        if result.log:
            result.readout_widths = [int(w) for w in result.log[-1]["readout_width"]]
    result.wall_time = time.perf_counter() - start
    result.cpu_time = time.process_time() - cpu_start
    return result
