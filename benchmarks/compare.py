"""Benchmark: the full `compare` set within 10 s, and an explorer update well under 1 s.

Run: ``.venv/bin/python benchmarks/compare.py`` (``--smoke``: one run a case on the
time grid and two explorer updates, a few seconds: what CI runs so the benchmark cannot rot).  Prints the wall time of
``python -m elastolab compare`` (both grids, every registered method of the
paper, 10 runs a case, the ideal plant for the table, Figs. 3-5 as PNG and
SVG) and of explorer updates, with the machine's load average: the targets
are for 2 cores, which other work may be sharing.
"""

import argparse
import os
import tempfile
import time

import elastolab as el
from elastolab.cli.compare import compare
from elastolab.evaluation.experiments import available_methods
from elastolab.presentation.widgets import explorer

TARGET_COMPARE_S = 10.0
TARGET_UPDATE_S = 1.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="one run a case, time grid only (CI)")
    smoke = parser.parse_args().smoke
    experiment, runs_a_case = ("time", 1) if smoke else ("all", 10)
    cores = os.cpu_count()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as out:
        began, cpu = time.perf_counter(), time.process_time()
        summary = compare(experiment, runs=runs_a_case, out=os.path.join(out, "compare"))
        seconds, cpu = time.perf_counter() - began, time.process_time() - cpu
    methods = [m for m in available_methods() if m not in summary["unavailable"]]
    grids = len(el.PAPER.motion_times) + (0 if smoke else len(el.PAPER.plant_masses))
    runs = runs_a_case * len(methods) * grids
    print(f"cores: {cores}, load average before: {load:.2f}")
    print(f"compare {experiment}: {seconds:.2f} s wall ({cpu:.2f} s CPU) for {runs} testbed runs + ideal plant + "
          f"{len(summary['files'])} files (methods: {', '.join(methods)}); "
          f"target <= {TARGET_COMPARE_S:g} s: {'met' if seconds <= TARGET_COMPARE_S else 'MISSED'}")
    for method, why in summary["unavailable"].items():
        print(f"  left out {method}: {why}")

    panel = explorer(design_mismatch=True)
    masses = [0.098, 0.281] if smoke else [0.098, 0.15, 0.2, 0.35, 0.45, 0.281]
    began = time.perf_counter()
    for mass in masses:
        panel.sliders["mass"].value = mass
    update = (time.perf_counter() - began) / len(masses)
    print(f"explorer update (simulate every method + redraw): {1e3 * update:.0f} ms; "
          f"target < {TARGET_UPDATE_S:g} s: {'met' if update < TARGET_UPDATE_S else 'MISSED'}")


if __name__ == "__main__":
    main()
