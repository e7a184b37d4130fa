"""Trained Double DQN agents: checkpoints, the shipped agents and the design methods.

A checkpoint is a directory with

* ``weights.npz`` -- the network as plain float32 arrays ``w1`` (1, inputs, 48),
  ``b1`` (1, 1, 48), ``w2`` (1, 48, 101), ``b2`` (1, 1, 101), read with
  ``numpy.load(..., allow_pickle=False)``: no pickled code can run;
* ``config.json`` -- the :class:`~elastolab.designs.dqn.config.DQNConfig`, the seed,
  the sha256 of ``weights.npz`` (checked on every load), the readout width that
  validation chose, the training wall time and how the network was chosen;
* ``training_log.json`` -- one entry per validation during training.

Loading and deploying an agent needs numpy only: the greedy policy is two
matrix products (:mod:`elastolab.designs.dqn.policy`), torch is for training.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import zipfile
from importlib import resources
from pathlib import Path

import numpy as np

from ..._output import atomic_directory, check_output
from ...model.load import ElasticLoad
from ...model.trajectory import Trajectory
from .config import DQNConfig
from .policy import PARAMETERS, checked_weights, greedy
from .smoothing import raw_profile, smooth_corrections
from .vector_env import VectorElasticHandling, episode_return, rollout, start_states

__all__ = ["Agent", "METHOD_OBSERVATIONS", "DATA", "SHIPPED", "trained", "save", "load",
           "shipped_agent", "agent_for", "WEIGHTS_FILE", "CONFIG_FILE", "LOG_FILE"]

WEIGHTS_FILE, CONFIG_FILE, LOG_FILE = "weights.npz", "config.json", "training_log.json"
FORMAT = "elastolab-dqn-checkpoint-2"

METHOD_OBSERVATIONS = {"dqn": "error", "dqn_markov": "markov"}
"""The observation each design method's agent uses."""

DATA = {method: resources.files("elastolab") / "data" / method for method in METHOD_OBSERVATIONS}
"""Shipped results of each design method (agent, ablation, logs), by method."""

SHIPPED = {method: DATA[method] / "agent" for method in METHOD_OBSERVATIONS}
"""Checkpoint directories of the agents that ship with the package, by design method
(written by ``python -m elastolab train --method M --seed 0 --out elastolab/data/M/agent``)."""


@dataclasses.dataclass
class Agent:
    """A greedy Double DQN policy with the settings it was trained with.

    ``readout_width``: the greedy action is the argmax of Q averaged over that many
    neighbouring actions (1: argmax Q; :func:`~elastolab.designs.dqn.policy.greedy`).

    Examples
    --------
    >>> from elastolab import rest_to_rest, TESTBED
    >>> agent = shipped_agent("dqn")
    >>> agent.corrections(rest_to_rest(0.55, 0.4), TESTBED).shape
    (40,)
    """

    weights: dict
    config: DQNConfig
    seed: int
    info: dict
    readout_width: int = 1

    @property
    def method(self) -> str:
        """The design method this agent's observation belongs to (``"dqn"`` or ``"dqn_markov"``)."""
        return {v: k for k, v in METHOD_OBSERVATIONS.items()}[self.config.observation]

    def corrections(self, reference: Trajectory, load: ElasticLoad) -> np.ndarray:
        """The greedy corrections a_k in m, run in simulation with ``load``."""
        return rollout(self._policy, self._episode(reference, load))[0]

    def episode_return(self, reference: Trajectory, load: ElasticLoad, gamma: float = 1.0,
                       starts=None) -> float:
        """What the greedy policy earns in the episode of ``reference`` on ``load``: the mean
        over ``starts`` (initial (e, e'), shape (n, 2); default: from rest) of
        :func:`~elastolab.designs.dqn.vector_env.episode_return` with discount ``gamma``.

        Examples
        --------
        >>> from elastolab import rest_to_rest, TESTBED
        >>> agent = shipped_agent("dqn")
        >>> agent.episode_return(rest_to_rest(0.55, 0.4), TESTBED) < 0.0
        True
        """
        starts = start_states(starts)
        envs = self._episode(reference, load, len(starts))
        return float(episode_return(self._policy, envs, gamma, starts).mean())

    def _policy(self, obs: np.ndarray) -> np.ndarray:
        return greedy(self.weights, obs[:, None, :], self.readout_width)[:, 0]

    def _episode(self, reference: Trajectory, load: ElasticLoad,
                 copies: int = 1) -> VectorElasticHandling:
        c = self.config
        return VectorElasticHandling(copies, load, control_step=c.control_step,
                                     settling_time=c.settling_time, reference=reference,
                                     **c.env_options)

    def raw_profile(self, reference: Trajectory, load: ElasticLoad) -> Trajectory:
        """p(t) = y_ref(t) + a_k (eq. 16): the step profile before smoothing."""
        return raw_profile(reference, self.corrections(reference, load), self.config.control_step)

    def design(self, reference: Trajectory, load: ElasticLoad) -> Trajectory:
        """The smoothed degree-19 TCP profile for ``reference`` designed with ``load``."""
        return smooth_corrections(reference, self.corrections(reference, load),
                                  self.config.control_step, **self.config.smoothing)[0]


def trained(result, index: int = 0) -> Agent:
    """Network ``index`` of a :class:`~elastolab.designs.dqn.training.TrainingResult` as an
    :class:`Agent`, read out as validation chose."""
    weights = {name: w[index:index + 1] for name, w in result.weights.items()}
    return Agent(weights, result.config, int(result.seeds[index]), {},
                 int(result.readout_widths[index]))


def save(result, directory, index: int = 0, force: bool = False) -> Path:
    """Write network ``index`` of a TrainingResult with its config and log, atomically.

    Everything is written into a temporary directory beside ``directory`` and
    renamed into place at the end, so a reader sees a whole checkpoint or none.
    """
    path = check_output(directory, "directory", force)
    weights = {name: np.ascontiguousarray(result.weights[name][index:index + 1], np.float32)
               for name in PARAMETERS}
    log = [{k: (v[index] if isinstance(v, list) else v) for k, v in entry.items()}
           for entry in result.log]
    scores = [entry["validation_score"] for entry in log]
    with atomic_directory(path) as staging:
        np.savez(staging / WEIGHTS_FILE, **weights)
        info = {
            "format": FORMAT, "config": dataclasses.asdict(result.config),
            "seed": int(result.seeds[index]),
            "weights_sha256": _sha256(staging / WEIGHTS_FILE),
            "readout_width": int(result.readout_widths[index]),
            "training_wall_time_s": result.wall_time, "training_cpu_time_s": result.cpu_time,
            "interrupted": result.interrupted,
            "episodes_trained": log[-1]["episode"] if log else 0,
            "delivered": ("best validation score" if result.config.deliver == "validated"
                          else "last network"),
            "best_validation_score": min(scores) if scores else None,
        }
        (staging / CONFIG_FILE).write_text(json.dumps(info, indent=2) + "\n")
        (staging / LOG_FILE).write_text(json.dumps(log, indent=1) + "\n")
    return path


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def load(directory) -> Agent:
    """Read a checkpoint directory written by :func:`save`; anything wrong raises ValueError.

    Checked: both files exist, ``config.json`` is JSON with the keys ``seed``,
    ``config`` and ``weights_sha256``, the weights file has that sha256 (no
    damaged or swapped bytes), holds exactly w1, b1, w2, b2 with the shapes of
    a 2-48-101 (or 3-48-101) network and finite values, and the settings are a
    valid :class:`DQNConfig` whose observation matches the network's inputs.
    """
    directory = Path(directory)
    weights_file, config_file = directory / WEIGHTS_FILE, directory / CONFIG_FILE
    for path in (config_file, weights_file):
        if not path.is_file():
            raise ValueError(f"checkpoint file {str(path)!r} does not exist")
    try:
        info = json.loads(config_file.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as error:
        raise ValueError(f"checkpoint config {str(config_file)!r} is not valid JSON: "
                         f"{error}") from None
    if not isinstance(info, dict):
        raise ValueError(f"checkpoint config {str(config_file)!r} must hold a JSON object")
    for key in ("seed", "config", "weights_sha256", "readout_width"):
        if key not in info:
            raise ValueError(f"checkpoint config {str(config_file)!r} has no {key!r} key")
    digest = _sha256(weights_file)
    if digest != info["weights_sha256"]:
        raise ValueError(f"checkpoint weights {str(weights_file)!r} do not match the sha256 in "
                         f"{str(config_file)!r} (damaged or replaced): {digest} != "
                         f"{info['weights_sha256']!r}")
    try:
        with np.load(weights_file, allow_pickle=False) as archive:
            state = {name: archive[name] for name in archive.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise ValueError(f"checkpoint weights {str(weights_file)!r} are not a numpy archive of "
                         f"plain arrays: {error}") from None
    weights = checked_weights(state, f"checkpoint weights {str(weights_file)!r}")
    try:
        config = DQNConfig(**info["config"])
        seed = int(info["seed"])
        width = info["readout_width"]
        if width not in config.readout_widths or isinstance(width, bool):
            raise ValueError(f"readout_width must be one of the config's readout_widths "
                             f"{config.readout_widths}; got {width!r}")
    except (TypeError, ValueError) as error:
        raise ValueError(f"checkpoint config {str(config_file)!r} is invalid: {error}") from None
    inputs = VectorElasticHandling(1, **config.env_options).observation_size
    if weights["w1"].shape != (1, inputs, weights["w1"].shape[2]):
        raise ValueError(f"checkpoint weights {str(weights_file)!r} must hold one network with "
                         f"{inputs} inputs (observation {config.observation!r}); got w1 of "
                         f"shape {weights['w1'].shape}")
    return Agent(weights, config, seed, info, int(width))


@functools.lru_cache(maxsize=None)
def shipped_agent(method: str = "dqn") -> Agent:
    """The agent of design method ``method`` that ships with elastolab (see its config.json)."""
    if method not in SHIPPED:
        raise ValueError(f"method must be one of {', '.join(map(repr, SHIPPED))}; got {method!r}")
    return load(SHIPPED[method])


def agent_for(method: str, directory, option: str = "--agent") -> Agent:
    """The agent in ``directory`` for design method ``method``; ValueError naming ``option``.

    The agent's observation must be the method's (``"dqn"``: eq. 17, ``"dqn_markov"``: + y_ref'').
    """
    if method not in METHOD_OBSERVATIONS:
        raise ValueError(f"{option} needs --method dqn or dqn_markov; got --method {method!r}")
    try:
        agent = load(directory)
    except ValueError as error:
        raise ValueError(f"{option} {str(directory)!r}: {error}") from None
    if agent.method != method:
        raise ValueError(f"{option} {str(directory)!r} holds a {agent.method!r} agent "
                         f"(observation {agent.config.observation!r}); --method is {method!r}")
    return agent
