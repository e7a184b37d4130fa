"""Analyses on the exact model: sweeps, closed forms, and where one quantity crosses another.

* :func:`mass_sweep` -- residual against plant mass, every design made for the
  design load (the ideal-plant version of Fig. 5);
* :func:`mismatch_factor` -- FBC's residual as a multiple of solid's, |1 - w_p^2/w_d^2|;
* :func:`stiffness_error_for_reduction` -- how wrong c may be for a given reduction;
* :func:`fbc_break_even_mass` -- the mass below the design mass where FBC stops beating solid.

Scanning a grid and refining the crossing with Brent's method is one step,
:func:`first_crossing` (also used by :mod:`.cycle_time`).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from .. import _validation as check
from ..designs.registry import design
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .metrics import reduction, residual_acceleration

__all__ = ["first_crossing", "mass_sweep", "mismatch_factor", "stiffness_error_for_reduction",
           "break_even_mass", "fbc_break_even_mass"]


def first_crossing(f, grid, xtol: float = 1e-9):
    """First point, in the order of ``grid``, where ``f`` turns positive, refined by Brent's method.

    Parameters
    ----------
    f : callable
        Vectorised: an array of points to an array of values.
    grid : array_like
        Points to scan, in the order to scan them (ascending or descending).
    xtol : float
        Absolute tolerance of the refined crossing.

    Returns
    -------
    float or None
        The crossing between the first grid point with f > 0 and its predecessor;
        None if f <= 0 on the whole grid.

    Raises
    ------
    ValueError
        If f > 0 already at the first grid point (no crossing on the grid).

    Examples
    --------
    >>> round(first_crossing(lambda x: np.asarray(x) ** 2 - 2.0, np.linspace(0.0, 3.0, 7)), 9)
    1.414213562
    """
    grid = np.asarray(grid, dtype=float)
    above = np.flatnonzero(np.atleast_1d(f(grid)) > 0.0)
    if above.size == 0:
        return None
    i = int(above[0])
    if i == 0:
        raise ValueError(f"f is already positive at the first grid point {grid[0]:g}")
    low, high = sorted((grid[i - 1], grid[i]))
    return float(brentq(lambda x: float(np.atleast_1d(f(np.array([x])))[0]), low, high, xtol=xtol))


def mass_sweep(masses, duration: float = PAPER.duration, methods=("solid", "fbc_damping", "fbc"),
               design_load: ElasticLoad = PAPER.load, distance: float = PAPER.distance) -> dict:
    """Residual on the ideal plant against plant mass, designs for ``design_load``: {method: m/s^2}.

    Examples
    --------
    >>> sweep = mass_sweep([0.098, 0.281], methods=("solid", "fbc_damping"))
    >>> bool(sweep["solid"][0] < sweep["fbc_damping"][0])
    True
    """
    masses = [check.positive("mass", m, "kg") for m in np.atleast_1d(masses)]
    reference = rest_to_rest(distance, duration)
    plants = [design_load.with_mass(m) for m in masses]
    return {m: np.atleast_1d(residual_acceleration([design(m, reference, design_load)] * len(plants),
                                                   plants))
            for m in methods}


def mismatch_factor(plant: ElasticLoad, design_load: ElasticLoad = PAPER.load) -> float:
    """|1 - w_plant^2 / w_design^2|: FBC's residual as a multiple of solid's on ``plant``.

    For an undamped load the FBC input is u = y_ref + y_ref'' / w_d^2, and the
    plant's own exact input is y_ref + y_ref'' / w_p^2 (zero residual), so the
    residual of u is (1 - w_p^2 / w_d^2) times that of y_ref (solid): exact
    without damping, nearly so with the testbed's light damping.  FBC beats
    solid only while w_p^2 < 2 w_d^2, i.e. for a mass error alone m > m_d / 2.

    Examples
    --------
    >>> round(mismatch_factor(PAPER.load.with_mass(0.098)), 3)
    1.867
    """
    ratio = (plant.stiffness / plant.mass) / (design_load.stiffness / design_load.mass)
    return abs(1.0 - ratio)


def stiffness_error_for_reduction(target: float = 0.85, method: str = "fbc_damping",
                                  duration: float = PAPER.duration,
                                  design_load: ElasticLoad = PAPER.load,
                                  distance: float = PAPER.distance) -> tuple:
    """Relative stiffness errors (below, above) at which ``method``'s reduction falls to ``target``.

    The design believes ``design_load``; the ideal plant has (1 + error) times its
    stiffness.  The reduction is against solid on the same plant.  Brent's
    method on each side.

    Examples
    --------
    >>> low, high = stiffness_error_for_reduction(0.85)
    >>> bool(-0.5 < low < 0.0 < high < 0.5)
    True
    """
    target = check.finite("target", target)
    if not 0.0 < target < 1.0:
        raise ValueError(f"target must be a reduction in (0, 1); got {target}")
    reference = rest_to_rest(distance, duration)
    u, solid = design(method, reference, design_load), design("solid", reference, design_load)

    def excess(error):
        plant = ElasticLoad(design_load.mass, design_load.stiffness * (1.0 + error), design_load.damping)
        return reduction(residual_acceleration(u, plant), residual_acceleration(solid, plant)) - target

    return brentq(excess, -0.5, 0.0, xtol=1e-8), brentq(excess, 0.0, 0.5, xtol=1e-8)


def break_even_mass(method: str, duration: float = PAPER.duration, step: float = 0.005,
                    design_load: ElasticLoad = PAPER.load, distance: float = PAPER.distance) -> float:
    """Heaviest plant mass below the design mass at which ``method``'s residual equals solid's, in kg.

    ``method`` is designed once for ``design_load``; the plant carries a
    lighter mass.  Going lighter from the design mass in steps of ``step`` kg,
    the first sign change of residual(method) - residual(solid) is refined by
    Brent's method.

    Examples
    --------
    >>> round(break_even_mass("fbc"), 3)   # the |1 - m_d/m_p| law: m_d / 2
    0.141
    """
    step = check.positive("step", step, "kg")
    reference = rest_to_rest(distance, duration)
    u, solid = design(method, reference, design_load), design("solid", reference, design_load)

    def excess(masses):
        plants = [design_load.with_mass(m) for m in np.atleast_1d(masses)]
        n = len(plants)
        return (np.atleast_1d(residual_acceleration([u] * n, plants))
                - np.atleast_1d(residual_acceleration([solid] * n, plants)))

    mass = first_crossing(excess, np.arange(design_load.mass, step, -step), xtol=1e-7)
    if mass is None:
        raise ValueError(f"duration {duration} s: {method} beats solid for every mass down to {step} kg")
    return mass


def fbc_break_even_mass(duration: float = PAPER.duration, step: float = 0.005,
                        design_load: ElasticLoad = PAPER.load,
                        distance: float = PAPER.distance) -> float:
    """:func:`break_even_mass` of FBC, in kg (chapter 2: when is FBC worse than nothing?).

    Examples
    --------
    >>> round(fbc_break_even_mass(), 3)
    0.141
    """
    return break_even_mass("fbc", duration, step, design_load, distance)
