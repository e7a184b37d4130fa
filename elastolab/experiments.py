"""The paper's experiments (section 4.2) on the virtual testbed: Figs. 3-5 and the comparison.

* Fig. 3 -- sensor II signals of each method against solid at 281 g, T = 0.4 s,
  area I (motion) and area II (after arrival) shaded: :func:`signals`,
  :func:`figure_signals`.
* Fig. 4 -- motion time 0.4 ... 0.8 s at 281 g; Fig. 5 -- plant mass
  98 ... 450 g at T = 0.4 s with every design made for 281 g.  Ten seeded
  runs a box: :func:`run_experiment`, :func:`figure_boxes`.
* The comparison with the paper's statements: :func:`comparison`,
  :func:`comparison_markdown`.

Each design is computed once per case (motion time and design load) and
reused for all its runs; only the testbed's scatter and noise change from
run to run.  ``ideal=True`` evaluates the ideal plant instead (exact
residual, no scatter: every run is the same).
"""

from __future__ import annotations

import csv
import json
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import _plotstyle as style
from . import _validation as check
from ._tables import Table
from .design import METHODS, design
from .exercises import exercise
from .load import TESTBED, ElasticLoad
from .metrics import reduction, residual_acceleration
from .testbed import IDEAL, VIRTUAL_TESTBED, Testbed
from .trajectory import rest_to_rest

__all__ = [
    "PAPER_METHODS", "MOTION_TIMES", "PLANT_MASSES", "DISTANCE", "EXPERIMENTS",
    "EFFECT_GROUPS", "Results", "available_methods", "effect_breakdown", "as_image", "run_experiment", "signals", "figure_signals",
    "figure_boxes", "mass_sweep", "stiffness_error_for_reduction", "mismatch_factor",
    "figure_mass_sweep", "comparison", "comparison_table", "comparison_markdown", "compare", "add_compare_parser",
]

PAPER_METHODS = ("fbc_damping", "fbc", "dqn", "solid")
"""The four methods of section 4.2, in the paper's order (panels a-d)."""

MOTION_TIMES = (0.4, 0.5, 0.6, 0.7, 0.8)
"""Fig. 4: motion times T in s (the agent was trained for 0.4 s)."""

PLANT_MASSES = (0.098, 0.150, 0.200, 0.281, 0.350, 0.450)
"""Fig. 5: masses on the spring in kg; every design believes 0.281 kg."""

DISTANCE = 0.55
"""Length of the linear move in m."""

EXPERIMENTS = ("time", "mass")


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
        return MOTION_TIMES, [(T, TESTBED.mass) for T in MOTION_TIMES]
    return PLANT_MASSES, [(0.4, m) for m in PLANT_MASSES]


def _seed(seed, experiment, case, method, run):
    """A seed of its own for every run: (seed, experiment, case, method, run)."""
    return [seed, EXPERIMENTS.index(experiment), case, zlib.crc32(method.encode()), run]


def _designs(methods, durations):
    """{(method, T): TCP profile} for the 281 g design load, and {method: why not} for
    default methods whose design fails (e.g. no trained Double DQN shipped yet)."""
    explicit = methods is not None
    methods = available_methods() if methods is None else tuple(methods)
    for method in methods:
        check.choice("method", method, METHODS)
    designs, unavailable = {}, {}
    for method in methods:
        try:
            for duration in durations:
                designs[method, duration] = design(method, rest_to_rest(DISTANCE, duration), TESTBED)
        except ValueError as error:
            if explicit:
                raise
            unavailable[method] = str(error)
            designs = {key: u for key, u in designs.items() if key[0] != method}
    return designs, unavailable


def run_experiment(experiment: str, runs: int = 10, ideal: bool = False,
                   testbed: Testbed = VIRTUAL_TESTBED, methods=None, seed: int = 0) -> Results:
    """Run the motion-time ("time", Fig. 4) or mass ("mass", Fig. 5) experiment.

    Parameters
    ----------
    experiment : {"time", "mass"}
    runs : int, optional
        Runs a case, >= 1 (the paper recorded 10).
    ideal : bool, optional
        Evaluate the ideal plant (exact residual, no scatter) instead of ``testbed``.
    testbed : Testbed, optional
        The simulated robot (default :data:`~elastolab.testbed.VIRTUAL_TESTBED`).
    methods : sequence of str, optional
        Default: the paper's four methods that are registered.
    seed : int, optional
        Base seed; every run derives its own from it.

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
            [TESTBED.with_mass(cases[i][1]) for _, i in keys],
            window=testbed.window,
        )
        exact = dict(zip(keys, values))
    for method in methods:
        for i, (duration, mass) in enumerate(cases):
            plant = TESTBED.with_mass(mass)
            for run in range(runs):
                row = {"experiment": experiment, "method": method, "duration": duration,
                       "mass": mass, "design_mass": TESTBED.mass, "run": run}
                if ideal:
                    row.update(seed="", residual=float(exact[method, i]), stiffness=plant.stiffness,
                               damping=plant.damping, start_offset=0.0)
                else:
                    run_seed = _seed(seed, experiment, i, method, run)
                    measured = testbed.run(designs[method, duration], plant, seed=run_seed)
                    row.update(seed="-".join(map(str, run_seed)), residual=measured.residual,
                               stiffness=measured.load.stiffness, damping=measured.load.damping,
                               start_offset=measured.start - testbed.pre_trigger)
                results.records.append(row)
    return results


def signals(testbed: Testbed = VIRTUAL_TESTBED, methods=None, duration: float = 0.4, seed: int = 0):
    """Fig. 3's recordings: one testbed run of each method at 281 g, dict method -> Measurement.

    Default methods whose design fails are left out (see :class:`Results`).
    """
    designs, _ = _designs(methods, [duration])
    return {m: testbed.run(u, TESTBED, seed=[seed, 3, i]) for i, ((m, _), u) in enumerate(designs.items())}


def _letter(method: str, methods) -> str:
    """The paper's panel letter of ``method`` (a FBC damping, b FBC, c Double DQN, d solid)."""
    order = PAPER_METHODS + tuple(m for m in methods if m not in PAPER_METHODS)
    return "abcdefghijklmnopqrstuvwxyz"[order.index(method)]


def _simulated_note(ideal: bool, runs=None) -> str:
    where = "ideal plant, eq. (7)" if ideal else "virtual testbed"
    boxes = f", {runs} runs a box" if runs else ""
    return f"simulated: elastolab {where}{boxes} (not the paper's robot)"


@style.styled
def figure_signals(recordings: dict, ideal: bool = False):
    """Fig. 3: sensor II of each method against solid, areas I and II shaded."""
    others = [m for m in recordings if m != "solid"]
    height = 2.2 * len(others) + 0.6
    figure, axes = style.new_figure(6.0, height, layout=None, nrows=len(others), sharex=True,
                                    squeeze=False)
    figure.subplots_adjust(left=0.12, right=0.97, top=1 - 0.35 / height, bottom=0.75 / height,
                           hspace=0.35)
    solid = recordings.get("solid")
    for method, ax in zip(others, axes[:, 0]):
        run, letter = recordings[method], _letter(method, others)
        ax.axvspan(run.start, run.arrival, color=style.INK, alpha=0.12, lw=0)
        ax.axvspan(run.arrival, run.arrival + run.window, color=style.INK, alpha=0.04, lw=0)
        for x, name in ((0.5 * (run.start + run.arrival), "I"),
                        (run.arrival + 0.5 * run.window, "II")):
            ax.text(x, 0.96, name, transform=ax.get_xaxis_transform(), ha="center", va="top")
        if solid is not None:
            ax.plot(solid.t, solid.sensor_object, color=style.color("solid"), lw=0.8, label="solid")
        ax.plot(run.t, run.sensor_object, color=style.color(method), lw=0.9, label=style.label(method))
        ax.set(ylabel="sensor II (m/s²)", title=f"({letter}) {style.label(method)} vs solid")
        ax.legend(loc="lower right", fontsize=8, ncols=2)
    axes[-1, 0].set(xlabel="time (s)", xlim=(0, solid.t[-1] if solid is not None else None))
    style.mark_simulated(figure, _simulated_note(ideal))
    return figure


@style.styled
def figure_boxes(results: Results):
    """Fig. 4 or 5: box plots of the residual, one panel per method (own scale each)."""
    n = len(results.methods)
    cols = 2 if n > 1 else 1
    rows = -(-n // cols)
    height = 2.6 * rows + 0.5
    figure, axes = style.new_figure(6.0, height, layout=None, nrows=rows, ncols=cols, squeeze=False)
    figure.subplots_adjust(left=0.12, right=0.98, top=1 - 0.3 / height, bottom=0.75 / height,
                           hspace=0.55, wspace=0.25)
    if results.experiment == "time":
        ticks, xlabel = [f"{v:g}" for v in results.grid], "motion time T (s)"
    else:
        ticks, xlabel = [f"{1e3 * v:.0f}" for v in results.grid], "plant mass m (g)"
    for method, ax in zip(results.methods, axes.flat):
        letter = _letter(method, results.methods)
        box = ax.boxplot(results.residuals(method).T, tick_labels=ticks, patch_artist=True,
                         widths=0.6, medianprops={"color": style.INK},
                         flierprops={"markeredgecolor": style.INK, "markersize": 3})
        for patch in box["boxes"]:
            patch.set(facecolor=style.color(method), alpha=0.7, edgecolor=style.INK)
        for part in ("whiskers", "caps"):
            for line in box[part]:
                line.set_color(style.INK)
        ax.set_title(f"({letter}) {style.label(method)}", fontsize=10)
        ax.set_xlabel(xlabel, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.set_ylim(bottom=0)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    figure.supylabel("max residual acceleration after arrival (m/s²)", fontsize=9, color=style.INK)
    style.mark_simulated(figure, _simulated_note(results.ideal, results.runs))
    return figure


EFFECT_GROUPS = {
    "servo lag": ("servo_frequency",),
    "sensor noise": ("noise_tcp", "noise_object"),
    "stiffness and damping scatter": ("stiffness_scatter", "damping_scatter"),
    "start jitter": ("start_scatter",),
}
"""The testbed's effects, grouped as the chapter switches them on one at a time."""


def effect_breakdown(method: str = "fbc_damping", duration: float = 0.4, runs: int = 10,
                     testbed: Testbed = VIRTUAL_TESTBED, seed: int = 0) -> dict:
    """Median residual of ``method`` at 281 g with each effect group alone, all, and none (m/s^2).

    Returns {"none": ..., <group>: ..., "all": ...}; "none" is :data:`IDEAL`,
    each group switches on only its own fields of ``testbed``.
    """
    runs = check.integer_at_least("runs", runs, 1)
    u = design(method, rest_to_rest(DISTANCE, duration), TESTBED)
    beds = {"none": IDEAL}
    for group, fields in EFFECT_GROUPS.items():
        beds[group] = IDEAL.replace(**{f: getattr(testbed, f) for f in fields})
    beds["all"] = testbed
    return {name: float(np.median([bed.run(u, TESTBED, seed=[seed, 4, r]).residual
                                   for r in range(runs)]))
            for name, bed in beds.items()}


def as_image(figure, dpi: int = 120):
    """The figure as an ``IPython.display.Image`` (PNG) for notebooks and ``glue``."""
    from IPython.display import Image

    return Image(data=style.png_bytes(figure, dpi=dpi), format="png")


def mass_sweep(masses, duration: float = 0.4, methods=("solid", "fbc_damping", "fbc")) -> dict:
    """Residual on the ideal plant against plant mass, designs for 281 g: {method: array (m/s^2)}.

    Examples
    --------
    >>> sweep = mass_sweep([0.098, 0.281], methods=("solid", "fbc_damping"))
    >>> bool(sweep["solid"][0] < sweep["fbc_damping"][0])
    True
    """
    masses = [check.positive("mass", m, "kg") for m in np.atleast_1d(masses)]
    reference = rest_to_rest(DISTANCE, duration)
    plants = [TESTBED.with_mass(m) for m in masses]
    return {m: np.atleast_1d(residual_acceleration([design(m, reference, TESTBED)] * len(plants), plants))
            for m in methods}


def stiffness_error_for_reduction(target: float = 0.85, method: str = "fbc_damping",
                                  duration: float = 0.4) -> tuple:
    """Relative stiffness errors (below, above) at which ``method``'s reduction falls to ``target``.

    The design believes c = 702 N/m; the ideal plant has (1 + error) c.  The
    reduction is against solid on the same plant.  Brent's method on each side.

    Examples
    --------
    >>> low, high = stiffness_error_for_reduction(0.85)
    >>> bool(-0.5 < low < 0.0 < high < 0.5)
    True
    """
    from scipy.optimize import brentq

    target = check.finite("target", target)
    if not 0.0 < target < 1.0:
        raise ValueError(f"target must be a reduction in (0, 1); got {target}")
    reference = rest_to_rest(DISTANCE, duration)
    u, solid = design(method, reference, TESTBED), design("solid", reference, TESTBED)

    def excess(error):
        plant = ElasticLoad(TESTBED.mass, TESTBED.stiffness * (1.0 + error), TESTBED.damping)
        return reduction(residual_acceleration(u, plant), residual_acceleration(solid, plant)) - target

    return brentq(excess, -0.5, 0.0, xtol=1e-8), brentq(excess, 0.0, 0.5, xtol=1e-8)


def mismatch_factor(plant: ElasticLoad, design_load: ElasticLoad = TESTBED) -> float:
    """|1 - w_plant^2 / w_design^2|: FBC's residual as a multiple of solid's on ``plant``.

    For an undamped load the FBC input is u = y_ref + y_ref'' / w_d^2, and the
    plant's own exact input is y_ref + y_ref'' / w_p^2 (zero residual), so the
    residual of u is (1 - w_p^2 / w_d^2) times that of y_ref (solid): exact
    without damping, nearly so with the testbed's light damping.  FBC beats
    solid only while w_p^2 < 2 w_d^2, i.e. for a mass error alone m > m_d / 2.

    Examples
    --------
    >>> round(mismatch_factor(TESTBED.with_mass(0.098)), 3)
    1.867
    """
    ratio = (plant.stiffness / plant.mass) / (design_load.stiffness / design_load.mass)
    return abs(1.0 - ratio)


@style.styled
def figure_mass_sweep(masses, sweep: dict, marks=()):
    """Residual against plant mass (ideal plant, designs for 281 g), and each method's
    residual relative to solid against :func:`mismatch_factor`; ``marks`` (kg) drawn."""
    figure, (top, bottom) = style.new_figure(6.0, 5.6, layout=None, nrows=2, sharex=True)
    figure.subplots_adjust(left=0.12, right=0.97, top=0.95, bottom=0.12, hspace=0.25)
    grams = 1e3 * np.asarray(masses)
    for method, values in sweep.items():
        dashes = (4, 2) if method == "fbc" else ()
        top.plot(grams, values, color=style.color(method), lw=1.6, dashes=dashes,
                 label=style.label(method))
        if method != "solid":
            bottom.plot(grams, values / sweep["solid"], color=style.color(method), lw=1.6,
                        dashes=dashes, label=style.label(method))
    factor = [mismatch_factor(TESTBED.with_mass(m)) for m in masses]
    bottom.plot(grams, factor, color=style.INK, lw=1, ls=":", label="|1 - m_d / m|")
    bottom.axhline(1.0, color=style.INK, lw=0.8)
    for ax in (top, bottom):
        for mark in marks:
            ax.axvline(1e3 * mark, color=style.INK, lw=0.8, ls=":")
        ax.axvline(1e3 * TESTBED.mass, color=style.INK, lw=0.8, ls="--")
        ax.legend(fontsize=8, ncols=2)
    top.text(1e3 * TESTBED.mass, 0.97, " design mass", transform=top.get_xaxis_transform(),
             va="top", fontsize=8)
    top.set(ylabel="residual (m/s²)", ylim=(0, None), title="T = 0.4 s, every design made for 281 g")
    bottom.set(xlabel="plant mass m (g)", ylabel="residual / solid's", ylim=(0, 3))
    style.mark_simulated(figure, _simulated_note(True))
    return figure


def comparison(time: Results, mass: Results, ideal_time: Results, ideal_mass: Results) -> dict:
    """The numbers of the comparison table (paper section 4.2 against elastolab).

    Medians over the runs; "reduction" is 1 - residual / residual of solid.

    Returns
    -------
    dict with keys
        ``reduction`` {method: fraction} at T = 0.4 s, 281 g on the testbed,
        ``reduction_ideal`` the same on the ideal plant,
        ``damping_gain`` FBC residual minus FBC damping residual (m/s^2) at 0.4 s,
        ``damping_gain_fraction`` that difference relative to FBC's residual,
        ``damping_wins`` in how many of the motion times FBC damping has the lower median,
        ``winner_98g`` the method with the lowest median at 98 g (testbed),
        ``winner_98g_ideal`` the same on the ideal plant,
        ``median_98g`` {method: m/s^2} on the testbed.
    """
    def reductions(results):
        solid = np.median(results.at("solid", 0.4))
        return {m: reduction(np.median(results.at(m, 0.4)), solid)
                for m in results.methods if m != "solid"}

    fbc, damped = np.median(time.at("fbc", 0.4)), np.median(time.at("fbc_damping", 0.4))
    median_98 = {m: float(np.median(mass.at(m, 0.098))) for m in mass.methods}
    median_98_ideal = {m: float(np.median(ideal_mass.at(m, 0.098))) for m in ideal_mass.methods}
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
    }


def comparison_markdown(numbers: dict) -> str:
    """The comparison table as Markdown (see :func:`comparison_table`)."""
    return comparison_table(numbers).markdown()


def comparison_table(numbers: dict) -> Table:
    """The comparison table: statement, paper (robot), elastolab testbed, ideal plant."""
    red, ideal = numbers["reduction"], numbers["reduction_ideal"]

    def pct(values, method):
        return f"{100 * values[method]:.1f} %" if method in values else "n/a (not available)"

    rows = [
        ("Reduction vs solid, T = 0.4 s, 281 g: FBC damping", "about 85 %",
         pct(red, "fbc_damping"), pct(ideal, "fbc_damping")),
        ("... FBC (damping neglected)", "slightly below FBC damping", pct(red, "fbc"), pct(ideal, "fbc")),
        ("... Double DQN", "about 85 %", pct(red, "dqn"), pct(ideal, "dqn")),
        ("FBC damping better than FBC?", "slightly",
         f"by {numbers['damping_gain']:.3g} m/s² ({100 * numbers['damping_gain_fraction']:.0f} % "
         f"of FBC's residual); lower median at {numbers['damping_wins']} of "
         f"{numbers['motion_times']} motion times",
         f"by {100 * (ideal['fbc_damping'] - ideal['fbc']):.1f} points of reduction"),
        ("Best method at 98 g (designs for 281 g)", "solid",
         style.label(numbers["winner_98g"]), style.label(numbers["winner_98g_ideal"])),
    ]
    return Table(["statement", "paper (robot)", "elastolab testbed", "elastolab ideal plant"], rows)


def compare(experiment: str = "all", runs: int = 10, ideal: bool = False, out="compare-output",
            seed: int = 0, methods=None) -> dict:
    """Regenerate figures (PNG, SVG) and per-run CSV/JSON of the experiment(s) in ``out``.

    ``experiment="all"`` runs both grids, Fig. 3 and the comparison table
    (which needs testbed and ideal results of both grids, and the paper's
    "fbc", "fbc_damping" and "solid" among ``methods``).  ``methods``: names
    in :data:`~elastolab.design.METHODS` (default: the paper's four that are
    registered), e.g. ``PAPER_METHODS + ("zv_equal_time", "zvd_equal_time")``.
    """
    check.choice("experiment", experiment, EXPERIMENTS + ("all",))
    runs = check.integer_at_least("runs", runs, 1)
    if methods is not None:
        methods = _method_list(methods)
        if experiment == "all" and not {"fbc", "fbc_damping", "solid"} <= set(methods):
            raise ValueError(f"methods must include 'fbc', 'fbc_damping' and 'solid' for the "
                             f"comparison table (experiment='all'); got {list(methods)}")
    began = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    wanted = EXPERIMENTS if experiment == "all" else (experiment,)
    suffix = "_ideal" if ideal else ""
    written, results = [], {}
    for name in wanted:
        for as_ideal in (False, True) if experiment == "all" else (ideal,):  # the table needs both
            results[name, as_ideal] = run_experiment(name, runs=runs, ideal=as_ideal, seed=seed,
                                                     methods=methods)
            written += results[name, as_ideal].write(out)
        shown = results[name, ideal]
        stem = "fig4_motion_time" if name == "time" else "fig5_mass"
        written += _save(figure_boxes(shown), out / f"{stem}{suffix}")
    if experiment in ("all", "time"):
        bed = IDEAL if ideal else VIRTUAL_TESTBED
        recordings = signals(bed, methods=methods, seed=seed)
        written += _save(figure_signals(recordings, ideal=ideal), out / f"fig3_signals{suffix}")
    summary = {"experiment": experiment, "runs": runs, "ideal": ideal, "out": str(out),
               "unavailable": {m: why for r in results.values() for m, why in r.unavailable.items()}}
    if experiment == "all":
        numbers = comparison(results["time", False], results["mass", False],
                             results["time", True], results["mass", True])
        (out / "comparison.md").write_text(comparison_markdown(numbers) + "\n")
        (out / "comparison.json").write_text(json.dumps(numbers, indent=1))
        written += [out / "comparison.md", out / "comparison.json"]
        summary["comparison"] = numbers
    summary["files"] = [str(p) for p in written]
    summary["seconds"] = time.perf_counter() - began
    return summary


def _save(figure, stem: Path) -> list:
    paths = [stem.with_suffix(".png"), stem.with_suffix(".svg")]
    figure.savefig(paths[0], dpi=120, facecolor="white")
    figure.savefig(paths[1], facecolor="white")
    return paths


def _method_list(methods) -> tuple:
    """``methods`` as a tuple of registered names (a comma-separated string allowed)."""
    if isinstance(methods, str):
        methods = [m.strip() for m in methods.split(",") if m.strip()]
    methods = tuple(methods)
    if not methods:
        raise ValueError("methods must name at least one design method; got none")
    for method in methods:
        check.choice("method", method, METHODS)
    return methods


def _run_compare(args) -> dict:
    methods = None
    if args.methods is not None:
        try:
            methods = _method_list(args.methods)
        except ValueError as error:
            raise ValueError(f"--methods: {error}") from None
    return compare(args.experiment, args.runs, args.ideal, args.out, args.seed, methods=methods)


def _show_compare(summary: dict) -> None:
    print(f"compare {summary['experiment']}: {summary['runs']} runs a case, "
          f"{'ideal plant' if summary['ideal'] else 'virtual testbed'}, "
          f"{len(summary['files'])} files in {summary['out']} ({summary['seconds']:.1f} s)")
    for method, why in summary["unavailable"].items():
        print(f"left out {method}: {why}")
    if "comparison" in summary:
        print(comparison_markdown(summary["comparison"]))


def add_compare_parser(commands) -> None:
    """Register ``python -m elastolab compare`` on the CLI's subcommands."""
    p = commands.add_parser("compare", help="paper Figs. 3-5 and the comparison table, simulated")
    p.add_argument("--experiment", choices=EXPERIMENTS + ("all",), default="all",
                   help="time (Fig. 4), mass (Fig. 5) or all (also Fig. 3 and the table)")
    p.add_argument("--runs", type=int, default=10, help="runs a case (>= 1)")
    p.add_argument("--ideal", action="store_true", help="the ideal plant instead of the testbed")
    p.add_argument("--out", default="compare-output", help="output directory")
    p.add_argument("--seed", type=int, default=0, help="base seed of the runs (>= 0)")
    p.add_argument("--methods", default=None,
                   help="comma-separated design methods (default: the paper's four), e.g. "
                        "fbc_damping,fbc,solid,zv_equal_time")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=_run_compare, show=_show_compare)


# ---- Chapter 4 exercises (checked by elastolab.exercises.check) --------------------------------


@exercise("4.1", "the residual acceleration of FBC (designed for 281 g, T = 0.4 s) on a 150 g plant",
          unit="m/s^2", rtol=0.02,
          hint="design('fbc', rest_to_rest(0.55, 0.4), TESTBED), then residual_acceleration(u, "
               "plant=TESTBED.with_mass(0.150)); or mismatch_factor times solid's residual.")
def _fbc_on_150g():
    u = design("fbc", rest_to_rest(DISTANCE, 0.4), TESTBED)
    return residual_acceleration(u, TESTBED.with_mass(0.150))


@exercise("4.2", "the largest relative stiffness excess (a fraction) at which FBC damping still "
          "reduces the residual by 90 % (T = 0.4 s)", unit="1", rtol=0.01,
          hint="the residual of FBC is |1 - w_p^2 / w_d^2| times solid's; or use "
               "stiffness_error_for_reduction(0.9).")
def _stiffness_error_90():
    return stiffness_error_for_reduction(0.9)[1]
