"""``python -m elastolab compare``: the paper's Figs. 3-5 and the comparison table, regenerated."""

from __future__ import annotations

import json
import time
from pathlib import Path

from .. import _validation as check
from ..designs.registry import METHODS
from ..evaluation.comparison import comparison
from ..evaluation.experiments import EXPERIMENTS, available_methods, run_experiment, signals
from ..evaluation.testbed import IDEAL, VIRTUAL_TESTBED
from ..model.scenario import PAPER
from ..presentation.tables import comparison_table
from .._output import atomic_directory, check_output
from .options import options

__all__ = ["compare", "add_compare_parser"]


def _grid_size(name: str) -> int:
    return len(PAPER.motion_times if name == "time" else PAPER.plant_masses)


def compare(experiment: str = "all", runs: int = PAPER.runs, ideal: bool = False,
            out="compare-output", seed: int = 0, methods=None, force: bool = False,
            progress: bool = False) -> dict:
    """Regenerate figures (PNG, SVG) and per-run CSV/JSON of the experiment(s) in ``out``.

    ``experiment="all"`` runs both grids, Fig. 3 and the comparison table
    (which needs testbed and ideal results of both grids).  Every argument is
    checked before any work; the files are written into a temporary folder
    that replaces ``out`` only when complete (an existing ``out`` only with
    ``force``).  ``progress`` shows a bar of the testbed runs on stderr.
    """
    check.choice("experiment", experiment, EXPERIMENTS + ("all",))
    runs = check.integer_at_least("runs", runs, 1)
    seed = check.integer_at_least("seed", seed, 0)
    shown = available_methods() if methods is None else tuple(methods)
    for method in shown:
        check.choice("method", method, METHODS)
    if experiment == "all" and not {"fbc", "fbc_damping", "solid"} <= set(shown):
        raise ValueError(f"methods must include 'fbc', 'fbc_damping' and 'solid' for the comparison "
                         f"table (experiment 'all'); got {list(shown)}")
    target = check_output(out, "out", force)
    from tqdm.auto import tqdm

    from ..presentation.experiment_figures import figure_boxes, figure_signals  # matplotlib, 1 s

    began = time.perf_counter()
    wanted = EXPERIMENTS if experiment == "all" else (experiment,)
    as_ideal = (False, True) if experiment == "all" else (ideal,)  # the table needs both
    testbed_runs = 0 if as_ideal == (True,) else sum(_grid_size(n) for n in wanted) * runs * len(shown)
    bar = tqdm(total=testbed_runs, desc="compare", unit="run", disable=not progress or not testbed_runs)
    suffix = "_ideal" if ideal else ""
    written, results = [], {}
    with atomic_directory(target) as folder, bar:
        for name in wanted:
            for flag in as_ideal:
                results[name, flag] = run_experiment(name, runs=runs, ideal=flag, seed=seed,
                                                     methods=methods, progress=bar.update)
                written += results[name, flag].write(folder)
            stem = "fig4_motion_time" if name == "time" else "fig5_mass"
            written += _save(figure_boxes(results[name, ideal]), folder / f"{stem}{suffix}")
        if experiment in ("all", "time"):
            bed = IDEAL if ideal else VIRTUAL_TESTBED
            recordings = signals(bed, methods=methods, seed=seed)
            written += _save(figure_signals(recordings, ideal=ideal), folder / f"fig3_signals{suffix}")
        summary = {"experiment": experiment, "runs": runs, "ideal": ideal, "out": str(target),
                   "methods": list(results[wanted[0], as_ideal[0]].methods),
                   "unavailable": {m: why for r in results.values() for m, why in r.unavailable.items()}}
        if experiment == "all":
            numbers = comparison(results["time", False], results["mass", False],
                                 results["time", True], results["mass", True])
            (folder / "comparison.md").write_text(comparison_table(numbers).markdown() + "\n")
            (folder / "comparison.json").write_text(json.dumps(numbers, indent=1))
            written += [folder / "comparison.md", folder / "comparison.json"]
            summary["comparison"] = numbers
    summary["files"] = [str(target / Path(p).name) for p in written]
    summary["seconds"] = time.perf_counter() - began
    return summary


def _save(figure, stem: Path) -> list:
    paths = [stem.with_suffix(".png"), stem.with_suffix(".svg")]
    figure.savefig(paths[0], dpi=120, facecolor="white")
    figure.savefig(paths[1], facecolor="white")
    return paths


def _run_compare(args) -> dict:
    names = {"experiment": "--experiment", "runs": "--runs", "seed": "--seed", "out": "--out",
             "method": "--methods"}
    methods = None if args.methods is None else [m.strip() for m in args.methods.split(",") if m.strip()]
    with options(names):
        return compare(args.experiment, args.runs, args.ideal, args.out, args.seed, methods,
                       args.force, progress=True)


def _show_compare(summary: dict) -> None:
    print(f"compare {summary['experiment']}: {summary['runs']} runs a case, "
          f"{'ideal plant' if summary['ideal'] else 'virtual testbed'}, methods "
          f"{', '.join(summary['methods'])}; {len(summary['files'])} files in {summary['out']} "
          f"({summary['seconds']:.1f} s)")
    for method, why in summary["unavailable"].items():
        print(f"left out {method}: {why}")
    if "comparison" in summary:
        print(comparison_table(summary["comparison"]).markdown())


def add_compare_parser(commands) -> None:
    """Register ``python -m elastolab compare`` on the CLI's subcommands."""
    p = commands.add_parser("compare", help="paper Figs. 3-5 and the comparison table, simulated")
    p.add_argument("--experiment", choices=EXPERIMENTS + ("all",), default="all",
                   help="time (Fig. 4), mass (Fig. 5) or all (also Fig. 3 and the table)")
    p.add_argument("--runs", type=int, default=PAPER.runs, help="runs a case (>= 1)")
    p.add_argument("--ideal", action="store_true", help="the ideal plant instead of the testbed")
    p.add_argument("--methods", default=None,
                   help="comma-separated design methods (default: the paper's four)")
    p.add_argument("--out", default="compare-output", help="output folder (must not exist yet)")
    p.add_argument("--force", action="store_true", help="replace an existing output folder")
    p.add_argument("--seed", type=int, default=0, help="base seed of the runs (>= 0)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=_run_compare, show=_show_compare)
