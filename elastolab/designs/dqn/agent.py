"""A trained Double DQN agent: checkpoints, the shipped agent and the ``"dqn"`` design method.

A checkpoint is a directory with

* ``agent.pt`` -- the network as a ``state_dict`` of plain tensors
  (``w1`` (1, 2, 48), ``b1`` (1, 1, 48), ``w2`` (1, 48, 101), ``b2`` (1, 1, 101)),
  loaded with ``torch.load(..., weights_only=True)``: no pickled code runs;
* ``config.json`` -- the :class:`~elastolab.dqn.training.DQNConfig`, the seed,
  the training wall time and the reductions at the end of training;
* ``training_log.json`` -- one entry per validation during training.
"""

from __future__ import annotations

import dataclasses
import functools
import json
from importlib import resources
from pathlib import Path

import numpy as np

from ...model.load import ElasticLoad
from ...model.trajectory import Trajectory
from .network import QNetwork
from .smoothing import raw_profile, smooth
from .training import DQNConfig, TrainingResult, greedy_corrections
from .vector_env import VectorElasticHandling

__all__ = ["Agent", "save", "load", "shipped_agent", "dqn_design", "SHIPPED"]

SHIPPED = resources.files("elastolab") / "data" / "dqn"
"""Directory of the agent that ships with the package."""


@dataclasses.dataclass
class Agent:
    """A greedy Double DQN policy with the settings it was trained with.

    Examples
    --------
    >>> from elastolab import rest_to_rest, TESTBED
    >>> agent = shipped_agent()
    >>> agent.corrections(rest_to_rest(0.55, 0.4), TESTBED).shape
    (40,)
    """

    network: QNetwork
    config: DQNConfig
    seed: int
    info: dict

    def corrections(self, reference: Trajectory, load: ElasticLoad) -> np.ndarray:
        """The greedy corrections a_k in m, run in simulation with ``load``."""
        envs = VectorElasticHandling(1, load, control_step=self.config.control_step,
                                     settling_time=self.config.settling_time, reference=reference)
        return greedy_corrections(self.network, envs)[0]

    def raw_profile(self, reference: Trajectory, load: ElasticLoad) -> Trajectory:
        """p(t) = y_ref(t) + a_k (eq. 16): the step profile before smoothing."""
        return raw_profile(reference, self.corrections(reference, load), self.config.control_step)

    def design(self, reference: Trajectory, load: ElasticLoad) -> Trajectory:
        """The smoothed degree-19 TCP profile for ``reference`` designed with ``load``."""
        return smooth(self.raw_profile(reference, load), reference.start, reference.goal)


def save(result: TrainingResult, directory, index: int = 0) -> Path:
    """Write network ``index`` of ``result`` with its config, seed and log to ``directory``."""
    import torch

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    network = result.network.select(index)
    torch.save({k: torch.from_numpy(v) for k, v in network.state_dict().items()},
               directory / "agent.pt")
    log = [{k: (v[index] if isinstance(v, list) else v) for k, v in entry.items()}
           for entry in result.log]
    last = log[-1] if log else {}
    info = {"config": dataclasses.asdict(result.config), "seed": result.seeds[index],
            "training_wall_time_s": result.wall_time,
            "delivered": "best validated" if result.config.deliver_best else "last",
            "final_smoothed_reduction": last.get("smoothed_reduction"),
            "best_smoothed_reduction": last.get("best_smoothed_reduction")}
    (directory / "config.json").write_text(json.dumps(info, indent=2) + "\n")
    (directory / "training_log.json").write_text(json.dumps(log, indent=1) + "\n")
    return directory


def load(directory) -> Agent:
    """Read a checkpoint directory written by :func:`save`; damaged files raise ValueError."""
    import torch

    directory = Path(directory)
    weights, config_file = directory / "agent.pt", directory / "config.json"
    for path in (weights, config_file):
        if not path.is_file():
            raise ValueError(f"checkpoint file {str(path)!r} does not exist")
    try:
        state = torch.load(weights, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises several types for damaged or unsafe files
        raise ValueError(f"checkpoint {str(weights)!r} is not a weights-only state_dict: "
                         f"{type(error).__name__}") from None
    try:
        info = json.loads(config_file.read_text())
        config = DQNConfig(**info["config"])
    except (ValueError, KeyError, TypeError) as error:
        raise ValueError(f"checkpoint config {str(config_file)!r} is invalid: {error}") from None
    if isinstance(state, dict):
        state = {k: v.numpy() if hasattr(v, "numpy") else v for k, v in state.items()}
    network = QNetwork.from_state_dict(state)
    if network.count != 1:
        raise ValueError(f"checkpoint {str(weights)!r} must hold one network; got {network.count}")
    return Agent(network, config, int(info["seed"]), info)


@functools.lru_cache(maxsize=1)
def shipped_agent() -> Agent:
    """The agent that ships with elastolab (trained by ``python -m elastolab train``)."""
    return load(SHIPPED)


def dqn_design(reference: Trajectory, load: ElasticLoad) -> Trajectory:
    """Design method ``"dqn"``: the shipped agent's smoothed profile for ``reference``."""
    return shipped_agent().design(reference, load)
