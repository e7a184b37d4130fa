"""What several chapters' exercises compute: the paper's move, designed for the paper's load."""

from __future__ import annotations

from ..designs.registry import design
from ..evaluation.metrics import residual_acceleration
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest

__all__ = ["LOAD", "residual_for"]

LOAD = PAPER.load
"""The testbed's load, which every exercise's design believes."""


def residual_for(method: str, duration: float, plant=LOAD) -> float:
    """Residual on ``plant`` (m/s^2) of ``method`` designed for :data:`LOAD`, 0.55 m in ``duration`` s."""
    return residual_acceleration(design(method, rest_to_rest(PAPER.distance, duration), LOAD), plant)
