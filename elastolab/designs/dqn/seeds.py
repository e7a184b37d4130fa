"""Every seed's agent against its target: what ``benchmarks/train_dqn.py --goal`` measured.

The book reports medians over seeds, not the shipped seed alone.  ``--goal``
trains each method on seeds 0..4 (each run alone, timed), evaluates every
delivered agent on the reported cases, on the ideal plant and on the virtual
testbed, and writes ``elastolab/data/<method>/goal_seeds.json``: one row per
seed.  :func:`load_goal_seeds` reads it, :func:`seed_medians` sums it up.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .agent import DATA

__all__ = ["GOAL_FILES", "read_seed_rows", "load_goal_seeds", "seed_medians"]

GOAL_FILES = {method: DATA[method] / "goal_seeds.json" for method in DATA}
"""Where the shipped per-seed results live, by method."""

_NUMBERS = ("seed", "wall_time_s", "cpu_time_s", "readout_width", "training_reduction",
            "worst_time_ratio", "worst_time", "testbed_worst_time_ratio")
_FLAGS = ("met_ideal", "met_testbed", "within_time")
_MASSES = ("mass_reduction", "testbed_mass_reduction")


def read_seed_rows(path, keys) -> list[dict]:
    """The JSON list of per-seed rows in ``path``, every row with ``keys``; else ValueError
    (or OSError), for the caller to name the file."""
    rows = json.loads(Path(path).read_text())
    if not isinstance(rows, list) or not rows:
        raise ValueError("expected a non-empty list of seed rows")
    for row in rows:
        missing = [key for key in keys if key not in row]
        if missing:
            raise ValueError(f"a row misses {missing}")
    return rows


def load_goal_seeds(path) -> list[dict]:
    """The rows of a ``goal_seeds.json``, masses as float keys (kg).

    A missing or malformed file raises ValueError naming it.
    """
    path = Path(path)
    try:
        rows = read_seed_rows(path, _NUMBERS + _FLAGS + _MASSES)
        for row in rows:
            for key in _NUMBERS:
                if isinstance(row[key], bool):
                    raise ValueError(f"{key} must be a number")
                row[key] = float(row[key])
                if not np.isfinite(row[key]):
                    raise ValueError(f"{key} is not finite")
            for key in _FLAGS:
                if not isinstance(row[key], bool):
                    raise ValueError(f"{key} must be true or false")
            for key in _MASSES:
                row[key] = {float(mass): float(value) for mass, value in row[key].items()}
        if any(set(row["mass_reduction"]) != set(rows[0]["mass_reduction"]) for row in rows):
            raise ValueError("every row must have the same masses")
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
        raise ValueError(f"goal file {str(path)!r} is unreadable: {error}") from None
    return rows


def seed_medians(rows) -> dict:
    """Counts and medians over the seeds of :func:`load_goal_seeds`'s rows.

    Returns ``seeds``, how many met the target on the ideal plant (``met_ideal``),
    on the testbed (``met_testbed``), on both within the time limit (``met``),
    and the medians of the training-case reduction, the worst ratio over the
    motion times, the testbed's, the wall time, and the reduction at each mass
    (``mass_reduction``, {kg: fraction}).

    Examples
    --------
    >>> row = {"seed": 0, "wall_time_s": 30.0, "cpu_time_s": 30.0, "readout_width": 1,
    ...        "training_reduction": 0.9,
    ...        "worst_time_ratio": 2.0, "worst_time": 0.5, "testbed_worst_time_ratio": 1.5,
    ...        "met_ideal": False, "met_testbed": False, "within_time": True,
    ...        "mass_reduction": {0.35: 0.5}, "testbed_mass_reduction": {0.35: 0.4}}
    >>> medians = seed_medians([row, dict(row, seed=1, training_reduction=0.8)])
    >>> medians["seeds"], round(medians["training_reduction"], 2), medians["mass_reduction"]
    (2, 0.85, {0.35: 0.5})
    """
    rows = list(rows)
    if not rows:
        raise ValueError("rows must hold at least one seed's row; got none")

    def median(key):
        return float(np.median([row[key] for row in rows]))

    return {
        "seeds": len(rows),
        "met_ideal": sum(row["met_ideal"] for row in rows),
        "met_testbed": sum(row["met_testbed"] for row in rows),
        "met": sum(row["met_ideal"] and row["met_testbed"] and row["within_time"] for row in rows),
        "training_reduction": median("training_reduction"),
        "worst_time_ratio": median("worst_time_ratio"),
        "testbed_worst_time_ratio": median("testbed_worst_time_ratio"),
        "wall_time_s": median("wall_time_s"),
        "mass_reduction": {mass: float(np.median([row["mass_reduction"][mass] for row in rows]))
                           for mass in sorted(rows[0]["mass_reduction"])},
    }
