"""Is choosing the network the limit?  Every validated network of a run, with every readout,
scored on the reported cases as well as on validation's.

Training keeps one network per validation and delivers the one whose validation score is
best (:mod:`elastolab.designs.dqn.validation`).  :func:`selection_study` takes all of them (``networks``, as
``train(..., on_validation=...)`` hands them over), reads each out with every width of
``config.readout_widths``, and asks of every (network, width) pair: does it meet the
agent's whole target on the ideal plant (:data:`~elastolab.evaluation.generalisation.TARGETS`:
the training case, every reported motion time, the required masses), and where does
validation rank it?  Only measured, never used to choose: the delivered agent is
validation's choice.  ``benchmarks/train_dqn.py --selection`` writes
``elastolab/data/dqn/selection.json`` for chapter 3; :func:`load_selection` reads it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..designs.dqn.agent import DATA, METHOD_OBSERVATIONS
from ..designs.dqn.seeds import read_seed_rows
from ..designs.dqn.validation import FINE_TIMES, NOISE_FLOOR, Case, Validator, validation_cases
from ..model.load import TESTBED
from .generalisation import TARGETS

__all__ = ["SELECTION_FILE", "selection_study", "load_selection"]

SELECTION_FILE = DATA["dqn"] / "selection.json"
"""Where the shipped study of ``dqn``'s seeds lives."""

_KEYS = ("seed", "pairs", "meeting", "picked_meets", "picked_worst_time_ratio",
         "best_rank_meeting", "networks_meeting")


def selection_study(networks: dict, config, times=FINE_TIMES, seed: int = 0) -> dict:
    """Every (network, readout width) pair against validation and against its target.

    Parameters
    ----------
    networks : dict
        Stacked weights of the run's validated networks, ``w1`` (n, inputs, 48) etc.
    config : DQNConfig
        The run's config (observation, smoothing, readout widths, time fraction).
    times : sequence of float
        The reported motion times (s) at the training mass; the training case is the first.
    seed : int
        The run's seed (recorded).

    Returns
    -------
    dict
        ``pairs`` (networks x widths), ``meeting`` (pairs that meet the whole target),
        ``networks_meeting`` (networks with at least one such width), ``picked_meets`` and
        ``picked_worst_time_ratio`` of validation's choice (worst residual over the reported
        motion times / allowance), ``best_rank_meeting``: validation's rank (1 = its choice)
        of the best-ranked pair that meets, None if none does.
    """
    method = {obs: name for name, obs in METHOD_OBSERVATIONS.items()}[config.observation]
    target = TARGETS[method]
    count = len(networks["w1"])
    common = (count, TESTBED, config.env_options, config.smoothing, config.distance,
              config.control_step, config.settling_time, config.readout_widths)
    validator = Validator(validation_cases(config.time_fraction, TESTBED.mass, config.duration),
                          *common)
    scores = validator.score(validator.residuals(networks)).ravel()   # (networks x widths)
    times = tuple(times)
    if times[0] != config.duration:
        raise ValueError(f"times must start with the training case {config.duration} s; "
                         f"got {times[0]!r}")
    masses = tuple(target.masses)
    reported = Validator([Case(t, TESTBED.mass, target.time_fraction) for t in times]
                         + [Case(config.duration, m) for m in masses], *common)
    residuals = reported.residuals(networks).reshape(len(reported.cases), -1)
    solid = np.array([m.solid for m in reported.maps])[:, None]
    n = len(times)
    meets = ((residuals[0] <= (1.0 - target.training_reduction) * solid[0])
             & (residuals[:n] < np.maximum(target.time_fraction * solid[:n], NOISE_FLOOR)).all(0)
             & (residuals[n:] < solid[n:]).all(0))
    order = np.argsort(scores, kind="stable")             # validation's ranking, best first
    rank = np.empty(len(order), int)
    rank[order] = np.arange(1, len(order) + 1)
    picked = order[0]
    worst = (residuals[:n, picked] / reported.allowance[:n]).max()
    widths = len(config.readout_widths)
    return {"seed": int(seed), "pairs": int(len(scores)), "meeting": int(meets.sum()),
            "networks_meeting": int(meets.reshape(count, widths).any(axis=1).sum()),
            "picked_meets": bool(meets[picked]), "picked_worst_time_ratio": float(worst),
            "best_rank_meeting": int(rank[meets].min()) if meets.any() else None}


def load_selection(path=SELECTION_FILE) -> list[dict]:
    """The rows (one per seed) of a ``selection.json``; a missing or malformed file raises
    ValueError naming it."""
    path = Path(path)
    try:
        rows = read_seed_rows(path, _KEYS)
        for row in rows:
            if not 0 <= row["meeting"] <= row["pairs"] or row["pairs"] < 1:
                raise ValueError(f"meeting must be in [0, pairs]; got {row['meeting']} of "
                                 f"{row['pairs']}")
            if row["best_rank_meeting"] is not None and not (
                    1 <= row["best_rank_meeting"] <= row["pairs"]):
                raise ValueError(f"best_rank_meeting must be in [1, pairs] or null; got "
                                 f"{row['best_rank_meeting']!r}")
            if (row["meeting"] == 0) != (row["best_rank_meeting"] is None):
                raise ValueError("best_rank_meeting must be null exactly when no pair meets")
    except (OSError, ValueError, TypeError) as error:
        raise ValueError(f"selection file {str(path)!r} is unreadable: {error}") from None
    return rows
