"""``python -m elastolab compare``: the paper's Figs. 3-5 and the comparison table, regenerated."""

from __future__ import annotations

import json
import time
from pathlib import Path

from .. import _validation as check
from ..evaluation.comparison import comparison
from ..evaluation.experiments import EXPERIMENTS, run_experiment, signals
from ..evaluation.testbed import IDEAL, VIRTUAL_TESTBED
from ..model.scenario import PAPER
from ..presentation.experiment_figures import figure_boxes, figure_signals
from ..presentation.tables import comparison_table

__all__ = ["compare", "add_compare_parser"]


def compare(experiment: str = "all", runs: int = PAPER.runs, ideal: bool = False, out="compare-output",
            seed: int = 0) -> dict:
    """Regenerate figures (PNG, SVG) and per-run CSV/JSON of the experiment(s) in ``out``.

    ``experiment="all"`` runs both grids, Fig. 3 and the comparison table
    (which needs testbed and ideal results of both grids).
    """
    check.choice("experiment", experiment, EXPERIMENTS + ("all",))
    runs = check.integer_at_least("runs", runs, 1)
    began = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    wanted = EXPERIMENTS if experiment == "all" else (experiment,)
    suffix = "_ideal" if ideal else ""
    written, results = [], {}
    for name in wanted:
        for as_ideal in (False, True) if experiment == "all" else (ideal,):  # the table needs both
            results[name, as_ideal] = run_experiment(name, runs=runs, ideal=as_ideal, seed=seed)
            written += results[name, as_ideal].write(out)
        shown = results[name, ideal]
        stem = "fig4_motion_time" if name == "time" else "fig5_mass"
        written += _save(figure_boxes(shown), out / f"{stem}{suffix}")
    if experiment in ("all", "time"):
        bed = IDEAL if ideal else VIRTUAL_TESTBED
        written += _save(figure_signals(signals(bed, seed=seed), ideal=ideal), out / f"fig3_signals{suffix}")
    summary = {"experiment": experiment, "runs": runs, "ideal": ideal, "out": str(out),
               "unavailable": {m: why for r in results.values() for m, why in r.unavailable.items()}}
    if experiment == "all":
        numbers = comparison(results["time", False], results["mass", False],
                             results["time", True], results["mass", True])
        (out / "comparison.md").write_text(comparison_table(numbers).markdown() + "\n")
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


def _run_compare(args) -> dict:
    return compare(args.experiment, args.runs, args.ideal, args.out, args.seed)


def _show_compare(summary: dict) -> None:
    print(f"compare {summary['experiment']}: {summary['runs']} runs a case, "
          f"{'ideal plant' if summary['ideal'] else 'virtual testbed'}, "
          f"{len(summary['files'])} files in {summary['out']} ({summary['seconds']:.1f} s)")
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
    p.add_argument("--out", default="compare-output", help="output directory")
    p.add_argument("--seed", type=int, default=0, help="base seed of the runs (>= 0)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=_run_compare, show=_show_compare)


