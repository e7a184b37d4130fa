"""Exercises of chapter 2, differential flatness."""

from __future__ import annotations

from ..evaluation.analysis import fbc_break_even_mass
from ..evaluation.metrics import reduction
from ..model.scenario import PAPER
from .exercises import Exercise
from .shared import residual_for

__all__ = ["EXERCISES"]

EXERCISES = (
    Exercise("2.1", "the reduction of FBC at T = 0.4 s on the nominal load", "1",
             solve=lambda: reduction(residual_for("fbc", PAPER.duration), residual_for("solid", PAPER.duration)),
             atol=0.002,
             hint="reduction(residual of 'fbc', residual of 'solid'), a fraction between 0 and 1."),
    Exercise("2.2", "the heaviest mass below 281 g at which FBC (designed for 281 g, T = 0.4 s) "
             "leaves as much residual acceleration as solid", "kg",
             solve=fbc_break_even_mass, rtol=0.02,
             hint="scan plant masses from 0.281 kg downwards and compare the two residuals."),
)
