"""The paper's statements about its experiments (sec. 4.2) and the numbers that test them.

:data:`PAPER_CLAIMS` holds what the paper reports, as the paper words it;
:func:`comparison` computes the course's counterpart of each claim from the
results of both experiments on the testbed and on the ideal plant.  The table
that puts them side by side is
:func:`elastolab.presentation.tables.comparison_table`.
"""

from __future__ import annotations

import numpy as np

from ..model.scenario import PAPER
from .experiments import Results
from .metrics import reduction

__all__ = ["PAPER_CLAIMS", "comparison"]

PAPER_CLAIMS = {
    "reduction_fbc_damping": "about 85 %",
    "reduction_fbc": "slightly below FBC damping",
    "reduction_dqn": "about 85 %",
    "damping_gain": "slightly",
    "winner_98g": "solid",
    "masses_reduced": "every mass but 98 g",
}
"""What the paper reports (sec. 4.2 and the conclusion), by the key of :func:`comparison`."""

_LIGHTEST = min(PAPER.plant_masses)


def comparison(time: Results, mass: Results, ideal_time: Results, ideal_mass: Results) -> dict:
    """The numbers behind each of :data:`PAPER_CLAIMS`, medians over the runs.

    "reduction" is 1 - residual / residual of solid, at the paper's T and mass.

    Returns
    -------
    dict with keys
        ``reduction`` {method: fraction} at T = 0.4 s, 281 g on the testbed,
        ``reduction_ideal`` the same on the ideal plant,
        ``damping_gain`` FBC residual minus FBC damping residual (m/s^2) at 0.4 s,
        ``damping_gain_fraction`` that difference relative to FBC's residual,
        ``damping_wins`` in how many of the motion times FBC damping has the lower median,
        ``motion_times`` how many motion times there are,
        ``winner_98g`` the method with the lowest median at 98 g (testbed),
        ``winner_98g_ideal`` the same on the ideal plant,
        ``median_98g`` {method: m/s^2} on the testbed,
        ``masses_reduced`` {method: [plant masses in kg]} where its median is below solid's
        (testbed), ``masses_reduced_ideal`` the same on the ideal plant.
    """
    def reductions(results):
        solid = np.median(results.at("solid", PAPER.duration))
        return {m: reduction(np.median(results.at(m, PAPER.duration)), solid)
                for m in results.methods if m != "solid"}

    fbc = np.median(time.at("fbc", PAPER.duration))
    damped = np.median(time.at("fbc_damping", PAPER.duration))
    median_98 = {m: float(np.median(mass.at(m, _LIGHTEST))) for m in mass.methods}
    median_98_ideal = {m: float(np.median(ideal_mass.at(m, _LIGHTEST))) for m in ideal_mass.methods}

    def reduced(results):
        solid = results.median("solid")
        return {m: [float(x) for x, below in zip(results.grid, results.median(m) < solid) if below]
                for m in results.methods if m != "solid"}

    return {
        "reduction": reductions(time),
        "reduction_ideal": reductions(ideal_time),
        "damping_gain": float(fbc - damped),
        "damping_gain_fraction": float(1.0 - damped / fbc),
        "damping_wins": int(np.sum(time.median("fbc_damping") < time.median("fbc"))),
        "motion_times": len(time.grid),
        "winner_98g": min(median_98, key=median_98.get),
        "winner_98g_ideal": min(median_98_ideal, key=median_98_ideal.get),
        "median_98g": median_98,
        "masses_reduced": reduced(mass),
        "masses_reduced_ideal": reduced(ideal_mass),
    }
