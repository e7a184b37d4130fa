"""The paper's experiments (section 4.2), run on the virtual testbed or the ideal plant.

* Fig. 3 -- sensor II recordings of each method at 281 g, T = 0.4 s: :func:`signals`;
* Fig. 4 -- motion times 0.4 ... 0.8 s at 281 g, and Fig. 5 -- plant masses
  98 ... 450 g at T = 0.4 s with every design made for 281 g, ten seeded
  runs a box: :func:`run_experiment`, whose :class:`Results` hold every run
  and write it as CSV and JSON;
* the testbed's effects one at a time: :func:`effect_breakdown`.

The grids are the paper scenario's (:data:`elastolab.PAPER`).  Each design is
computed once per case (motion time and design load) and reused for all its
runs; only the testbed's scatter and noise change from run to run.
``ideal=True`` evaluates the ideal plant instead (exact residual, no
scatter: every run is the same).  Figures of these results live in
:mod:`elastolab.presentation.experiment_figures`.
"""

from __future__ import annotations

import csv
import json
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import _validation as check
from ..designs.registry import METHODS, design, design_all
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .metrics import residual_acceleration
from .testbed import IDEAL, VIRTUAL_TESTBED, Testbed

__all__ = ["PAPER_METHODS", "COURSE_METHODS", "EXPERIMENTS", "EFFECT_GROUPS", "Results", "available_methods",
           "run_experiment", "signals", "effect_breakdown"]

PAPER_METHODS = ("fbc_damping", "fbc", "dqn", "solid")
"""The four methods of section 4.2, in the paper's order (panels a-d)."""

COURSE_METHODS = PAPER_METHODS + ("dqn_markov",)
"""The paper's four and the course's second agent, which also observes y_ref'' (panel e)."""

EXPERIMENTS = ("time", "mass")
"""Fig. 4 varies the motion time, Fig. 5 the plant mass."""


def available_methods(methods=PAPER_METHODS) -> tuple:
    """The methods of ``methods`` that are registered (the Double DQN once it exists)."""
    return tuple(m for m in methods if m in METHODS)


@dataclass
class Results:
    """Residual accelerations of every run of one experiment.

    Attributes
    ----------
    experiment : {"time", "mass"}
    grid : tuple of float
        Motion times in s ("time") or plant masses in kg ("mass").
    methods : tuple of str
    runs : int
        Runs a case.
    ideal : bool
        True if evaluated on the ideal plant instead of the testbed.
    records : list of dict
        One row per run: experiment, method, duration (s), mass (kg),
        design_mass (kg), run, seed, residual (m/s^2), stiffness (N/m),
        damping (N s/m), start_offset (s).
    unavailable : dict of str to str
        Default methods left out because their design failed, with the reason.
    """

    experiment: str
    grid: tuple
    methods: tuple
    runs: int
    ideal: bool
    records: list = field(default_factory=list)
    unavailable: dict = field(default_factory=dict)

    @property
    def variable(self) -> str:
        """The varied quantity: "duration" or "mass"."""
        return "duration" if self.experiment == "time" else "mass"

    def residuals(self, method: str) -> np.ndarray:
        """Residuals of ``method``, shape (len(grid), runs), in m/s^2."""
        check.choice("method", method, self.methods)
        table = np.empty((len(self.grid), self.runs))
        index = {value: i for i, value in enumerate(self.grid)}
        for row in self.records:
            if row["method"] == method:
                table[index[row[self.variable]], row["run"]] = row["residual"]
        return table

    def median(self, method: str) -> np.ndarray:
        """Median residual of ``method`` per grid value, in m/s^2."""
        return np.median(self.residuals(method), axis=1)

    def at(self, method: str, value: float) -> np.ndarray:
        """The runs of ``method`` at grid value ``value`` (s or kg)."""
        i = int(np.argmin(np.abs(np.asarray(self.grid) - value)))
        if not np.isclose(self.grid[i], value):
            raise ValueError(f"value must be one of {self.grid}; got {value}")
        return self.residuals(method)[i]

    def write(self, directory) -> list:
        """Write ``runs_<experiment>[_ideal].csv`` and ``.json``; return the paths."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        stem = directory / f"runs_{self.experiment}{'_ideal' if self.ideal else ''}"
        with open(stem.with_suffix(".csv"), "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(self.records[0]))
            writer.writeheader()
            writer.writerows(self.records)
        meta = {"experiment": self.experiment, "grid": list(self.grid), "methods": list(self.methods),
                "runs": self.runs, "ideal": self.ideal,
                "units": {"residual": "m/s^2", "duration": "s", "mass": "kg",
                          "stiffness": "N/m", "damping": "N s/m", "start_offset": "s"},
                "records": self.records}
        stem.with_suffix(".json").write_text(json.dumps(meta, indent=1))
        return [stem.with_suffix(".csv"), stem.with_suffix(".json")]


def _cases(experiment):
    """(duration in s, plant mass in kg) of each grid value."""
    if experiment == "time":
        return PAPER.motion_times, [(T, PAPER.load.mass) for T in PAPER.motion_times]
    return PAPER.plant_masses, [(PAPER.duration, m) for m in PAPER.plant_masses]


def _seed(seed, experiment, case, method, run):
    """A seed of its own for every run: (seed, experiment, case, method, run)."""
    return [seed, EXPERIMENTS.index(experiment), case, zlib.crc32(method.encode()), run]


def _designs(methods, durations):
    """{(method, T): TCP profile} for the paper's design load, and {method: why not} for
    default methods that cannot design here (an explicit list raises instead)."""
    explicit = methods is not None
    methods = available_methods() if methods is None else tuple(methods)
    for method in methods:
        check.choice("method", method, METHODS)
    designs, unavailable = {}, {}
    for duration in durations:
        profiles, failed = design_all(methods, rest_to_rest(PAPER.distance, duration), PAPER.load)
        if failed and explicit:
            raise ValueError("; ".join(failed.values()))
        unavailable.update(failed)
        designs.update({(m, duration): u for m, u in profiles.items()})
    designs = {key: u for key, u in designs.items() if key[0] not in unavailable}
    return designs, unavailable


def run_experiment(experiment: str, runs: int = PAPER.runs, ideal: bool = False,
                   testbed: Testbed = VIRTUAL_TESTBED, methods=None, seed: int = 0,
                   progress=None) -> Results:
    """Run the motion-time ("time", Fig. 4) or mass ("mass", Fig. 5) experiment.

    Parameters
    ----------
    experiment : {"time", "mass"}
    runs : int, optional
        Runs a case, >= 1 (the paper recorded 10).
    ideal : bool, optional
        Evaluate the ideal plant (exact residual, no scatter) instead of ``testbed``.
    testbed : Testbed, optional
        The simulated robot (default :data:`~elastolab.evaluation.testbed.VIRTUAL_TESTBED`).
    methods : sequence of str, optional
        Default: the paper's four methods that are registered.
    seed : int, optional
        Base seed; every run derives its own from it.
    progress : callable, optional
        Called with 1 after every testbed run (e.g. a tqdm bar's ``update``).

    Examples
    --------
    >>> results = run_experiment("time", runs=2, methods=("fbc", "solid"))
    >>> results.residuals("solid").shape
    (5, 2)
    """
    check.choice("experiment", experiment, EXPERIMENTS)
    runs = check.integer_at_least("runs", runs, 1)
    seed = check.integer_at_least("seed", seed, 0)
    grid, cases = _cases(experiment)
    designs, unavailable = _designs(methods, sorted({T for T, _ in cases}))
    methods = tuple(dict.fromkeys(m for m, _ in designs))
    results = Results(experiment, tuple(grid), methods, runs, ideal, unavailable=unavailable)
    if ideal:
        keys = [(method, i) for method in methods for i in range(len(cases))]
        values = residual_acceleration(
            [designs[m, cases[i][0]] for m, i in keys],
            [PAPER.load.with_mass(cases[i][1]) for _, i in keys],
            window=testbed.window,
        )
        exact = dict(zip(keys, values))
    for method in methods:
        for i, (duration, mass) in enumerate(cases):
            plant = PAPER.load.with_mass(mass)
            for run in range(runs):
                row = {"experiment": experiment, "method": method, "duration": duration,
                       "mass": mass, "design_mass": PAPER.load.mass, "run": run}
                if ideal:
                    row.update(seed="", residual=float(exact[method, i]), stiffness=plant.stiffness,
                               damping=plant.damping, start_offset=0.0)
                else:
                    run_seed = _seed(seed, experiment, i, method, run)
                    measured = testbed.run(designs[method, duration], plant, seed=run_seed)
                    if progress is not None:
                        progress(1)
                    row.update(seed="-".join(map(str, run_seed)), residual=measured.residual,
                               stiffness=measured.load.stiffness, damping=measured.load.damping,
                               start_offset=measured.start - testbed.pre_trigger)
                results.records.append(row)
    return results


def signals(testbed: Testbed = VIRTUAL_TESTBED, methods=None, duration: float = PAPER.duration, seed: int = 0):
    """Fig. 3's recordings: one testbed run of each method at 281 g, dict method -> Measurement.

    Default methods whose design fails are left out (see :class:`Results`).
    """
    designs, _ = _designs(methods, [duration])
    return {m: testbed.run(u, PAPER.load, seed=[seed, 3, i]) for i, ((m, _), u) in enumerate(designs.items())}


EFFECT_GROUPS = {
    "servo lag": ("servo_frequency",),
    "sensor noise": ("noise_tcp", "noise_object"),
    "stiffness and damping scatter": ("stiffness_scatter", "damping_scatter"),
    "start jitter": ("start_scatter",),
}
"""The testbed's effects, grouped as the chapter switches them on one at a time."""


def effect_breakdown(method: str = "fbc_damping", duration: float = PAPER.duration, runs: int = PAPER.runs,
                     testbed: Testbed = VIRTUAL_TESTBED, seed: int = 0) -> dict:
    """Median residual of ``method`` at 281 g with each effect group alone, all, and none (m/s^2).

    Returns {"none": ..., <group>: ..., "all": ...}; "none" is :data:`IDEAL`,
    each group switches on only its own fields of ``testbed``.
    """
    runs = check.integer_at_least("runs", runs, 1)
    u = design(method, rest_to_rest(PAPER.distance, duration), PAPER.load)
    beds = {"none": IDEAL}
    for group, fields in EFFECT_GROUPS.items():
        beds[group] = IDEAL.replace(**{f: getattr(testbed, f) for f in fields})
    beds["all"] = testbed
    return {name: float(np.median([bed.run(u, PAPER.load, seed=[seed, 4, r]).residual
                                   for r in range(runs)]))
            for name, bed in beds.items()}


