"""The replay-buffer ablation of chapter 3: Table 1's buffer of 1e6 against the recipe's 5,000.

``benchmarks/train_dqn.py --ablation`` runs it with ``dqn_markov`` and writes
``elastolab/data/dqn_markov/buffer_ablation.json``; ``--ablation --method dqn``
runs it with the eq. (17) state and writes ``elastolab/data/dqn/buffer_ablation.json``.
Chapter 3 loads and tabulates them.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from .agent import DATA
from .config import DQN_MARKOV

__all__ = ["BUFFER_SIZES", "ABLATION_FILES", "run_buffer_ablation", "load_buffer_ablation",
           "last_third", "last_third_median"]

BUFFER_SIZES = (1_000_000, 5_000)
"""Table 1's buffer and the recipe's (transitions)."""

ABLATION_FILES = {method: DATA[method] / "buffer_ablation.json" for method in DATA}
"""Where the shipped ablation results live, by method."""


def last_third(values) -> np.ndarray:
    """The entries of the last third of training: where the course judges stability.

    Examples
    --------
    >>> last_third([0.0, 0.1, 0.5, 0.9, 0.7, 0.8]).tolist()
    [0.7, 0.8]
    """
    values = np.asarray(values)
    return values[2 * len(values) // 3:]


def last_third_median(smoothed_reduction) -> np.ndarray:
    """Median over the last third of the validations, per seed.

    ``smoothed_reduction`` has shape (validations, seeds); the result has shape (seeds,).

    Examples
    --------
    >>> last_third_median([[0.0], [0.1], [0.5], [0.9], [0.7], [0.8]]).tolist()
    [0.75]
    """
    return np.median(last_third(np.asarray(smoothed_reduction, dtype=float)), axis=0)


def run_buffer_ablation(config=DQN_MARKOV, seeds=range(5), sizes=BUFFER_SIZES,
                        progress: bool = True) -> dict:
    """Train ``config`` with every buffer size on ``seeds`` (seeds batched in one network).

    Returns a JSON-ready dict: ``config``, ``seeds``, and per size (as a string) the validated
    ``episode`` numbers, the training-case ``smoothed_reduction`` (validations, seeds), the
    held-out ``validation_score`` (validations, seeds) and the wall time.
    """
    from .training import train

    seeds = list(seeds)
    curves = {}
    for size in sizes:
        result = train(config.replace(buffer_size=int(size)), seeds=seeds, progress=progress)
        curves[str(size)] = {
            "episode": [e["episode"] for e in result.log],
            "smoothed_reduction": [e["training_case_reduction"] for e in result.log],
            "validation_score": [e["validation_score"] for e in result.log],
            "wall_time_s": result.wall_time}
    return {"config": dataclasses.asdict(config), "seeds": seeds, "curves": curves}


def load_buffer_ablation(path=ABLATION_FILES["dqn_markov"]) -> dict:
    """Read an ablation written by ``benchmarks/train_dqn.py --ablation``; arrays as numpy."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
        for curve in data["curves"].values():
            curve["smoothed_reduction"] = np.asarray(curve["smoothed_reduction"], dtype=float)
            curve["episode"] = np.asarray(curve["episode"])
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
        raise ValueError(f"buffer ablation file {str(path)!r} is unreadable: {error}") from None
    return data
