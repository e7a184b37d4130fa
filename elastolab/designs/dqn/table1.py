"""What the paper's Table 1 settings learn here: the shipped log and how bang-bang a profile is.

``benchmarks/train_dqn.py --table1`` trains :data:`~elastolab.designs.dqn.config.TABLE1`
on three seeds and writes ``elastolab/data/dqn/table1_log.json``: every seed's
learning curve (training-case reduction after smoothing), its final greedy
corrections and the figures of :func:`bang_bang`.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .agent import DATA
from .dynamics import ACTIONS

__all__ = ["TABLE1_LOG", "bang_bang", "load_table1_log"]

TABLE1_LOG = DATA["dqn"] / "table1_log.json"
"""Where the shipped Table 1 log lives."""


def bang_bang(corrections) -> dict:
    """How much of a correction sequence (m) sits at the ends of the action range, and its chatter.

    Returns ``at_limits`` (fraction of steps at +-3 cm), ``sign_changes`` (between
    successive non-zero corrections) and ``largest_jump_mm``.

    Examples
    --------
    >>> bang_bang([0.03, -0.03, 0.03, 0.0])["at_limits"]
    0.75
    """
    a = np.asarray(corrections, dtype=float)
    nonzero = a[np.abs(a) > 0]
    return {"at_limits": float(np.mean(np.isclose(np.abs(a), ACTIONS[-1]))),
            "sign_changes": int(np.sum(np.diff(np.sign(nonzero)) != 0)),
            "largest_jump_mm": float(1e3 * np.abs(np.diff(a)).max()) if a.size > 1 else 0.0}


def load_table1_log(path=TABLE1_LOG) -> dict:
    """Read the log written by ``benchmarks/train_dqn.py --table1``; corrections as arrays."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
        for seed in data["seeds"]:
            seed["corrections"] = np.asarray(seed["corrections"], dtype=float)
            seed["training_case_reduction"] = np.asarray(seed["training_case_reduction"])
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ValueError(f"Table 1 log {str(path)!r} is unreadable: {error}") from None
    return data
