"""Is choosing the network the limit?  Every validated network of a run, with every readout,
scored on the reported cases as well as on validation's.

Training keeps one network per validation and delivers the one whose validation score is
best (:mod:`elastolab.designs.dqn.validation`).  :func:`selection_study` takes all of them (``networks``, as
``train(..., on_validation=...)`` hands them over), reads each out with every width of
``config.readout_widths``, and asks of every (network, width) pair: does it meet the
agent's whole target on the ideal plant (:data:`~elastolab.evaluation.generalisation.TARGETS`:
the training case, every reported motion time, the required masses), and where does
validation rank it?  And would a choice that sees the reported motion times themselves,
played on moves of other lengths (``near_distances``), pick a pair that meets?  Only
measured, never used to choose: the delivered agent is validation's choice.  ``benchmarks/train_dqn.py --selection`` writes
``elastolab/data/dqn/selection.json`` for chapter 3; :func:`load_selection` reads it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import _validation as check
from ..designs.dqn.agent import DATA, METHOD_OBSERVATIONS
from ..designs.dqn.seeds import read_seed_rows
from ..designs.dqn.validation import FINE_TIMES, NOISE_FLOOR, Case, Validator, validation_cases
from ..model.load import TESTBED
from .generalisation import TARGETS

__all__ = ["SELECTION_FILE", "NEAR_DISTANCES", "selection_study", "load_selection"]

SELECTION_FILE = DATA["dqn"] / "selection.json"
"""Where the shipped study of ``dqn``'s seeds lives."""

_KEYS = ("seed", "pairs", "meeting", "picked_meets", "picked_worst_time_ratio",
         "best_rank_meeting", "networks_meeting", "near_distances", "near_picked_meets",
         "near_picked_worst_time_ratio", "meeting_on_near")

NEAR_DISTANCES = (0.5, 0.6)
"""Move lengths (m) of the study's near-test choice: the reported motion times, other moves."""


def selection_study(networks: dict, config, times=FINE_TIMES, seed: int = 0,
                    near_distances=NEAR_DISTANCES) -> dict:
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
    near_distances : sequence of float
        Move lengths (m) for the near-test choice: the pair whose worst residual over
        ``times`` at the training mass, on moves of these lengths (each case against its
        own allowance), is smallest.  Cases that the reported ones nearly are: the
        choice a validation could make at best without the reported cases themselves.

    Returns
    -------
    dict
        ``pairs`` (networks x widths), ``meeting`` (pairs that meet the whole target),
        ``networks_meeting`` (networks with at least one such width), ``picked_meets`` and
        ``picked_worst_time_ratio`` of validation's choice (worst residual over the reported
        motion times / allowance), ``best_rank_meeting``: validation's rank (1 = its choice)
        of the best-ranked pair that meets, None if none does; ``near_picked_meets`` and
        ``near_picked_worst_time_ratio``: the same of the near-test choice;
        ``meeting_on_near``: pairs that meet and stay within the allowance at every one of
        ``times`` on every move of ``near_distances`` as well.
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
    worst = (residuals[:n] / reported.allowance[:n, None]).max(axis=0)   # (pairs,)
    near_distances = tuple(near_distances)
    if not near_distances:
        raise ValueError("near_distances must hold at least one move length (m); got ()")
    near = np.zeros(len(scores))   # worst ratio over the near moves' motion times, per pair
    for distance in near_distances:
        moved = Validator([Case(t, TESTBED.mass, target.time_fraction) for t in times],
                          *common[:4], check.positive("near_distances", distance, "m"),
                          *common[5:])
        ratio = moved.residuals(networks).reshape(n, -1) / moved.allowance[:, None]
        near = np.maximum(near, ratio.max(axis=0))
    picked, near_picked = order[0], int(np.argmin(near))
    widths = len(config.readout_widths)
    return {"seed": int(seed), "pairs": int(len(scores)), "meeting": int(meets.sum()),
            "networks_meeting": int(meets.reshape(count, widths).any(axis=1).sum()),
            "picked_meets": bool(meets[picked]), "picked_worst_time_ratio": float(worst[picked]),
            "best_rank_meeting": int(rank[meets].min()) if meets.any() else None,
            "near_distances": [float(d) for d in near_distances],
            "near_picked_meets": bool(meets[near_picked]),
            "near_picked_worst_time_ratio": float(worst[near_picked]),
            "meeting_on_near": int((meets & (near < 1.0)).sum())}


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
            near = row["meeting_on_near"]
            if isinstance(near, bool) or not isinstance(near, int) or not 0 <= near <= row["meeting"]:
                raise ValueError(f"meeting_on_near must be in [0, meeting]; got "
                                 f"{row['meeting_on_near']!r}")
            if (row["meeting"] == 0) != (row["best_rank_meeting"] is None):
                raise ValueError("best_rank_meeting must be null exactly when no pair meets")
            for key in ("picked_worst_time_ratio", "near_picked_worst_time_ratio"):
                value = row[key]
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                    raise ValueError(f"{key} must be a number > 0; got {row[key]!r}")
            for key in ("picked_meets", "near_picked_meets"):
                if not isinstance(row[key], bool):
                    raise ValueError(f"{key} must be true or false; got {row[key]!r}")
            if not (isinstance(row["near_distances"], list) and row["near_distances"]
                    and all(not isinstance(d, bool) and isinstance(d, (int, float)) and d > 0
                            for d in row["near_distances"])):
                raise ValueError(f"near_distances must be a non-empty list of lengths > 0 (m); "
                                 f"got {row['near_distances']!r}")
    except (OSError, ValueError, TypeError) as error:
        raise ValueError(f"selection file {str(path)!r} is unreadable: {error}") from None
    return rows
