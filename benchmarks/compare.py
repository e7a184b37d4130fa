"""Benchmark: the full `compare` set within 10 s, and an explorer update well under 1 s.

Run: ``.venv/bin/python benchmarks/compare.py``.  Prints the wall time of
``python -m elastolab compare`` (both grids, every registered method of the
paper, 10 runs a case, the ideal plant for the table, Figs. 3-5 as PNG and
SVG) and of explorer updates, with the machine's load average: the targets
are for 2 cores, which other work may be sharing.
"""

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
    cores = os.cpu_count()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as out:
        began, cpu = time.perf_counter(), time.process_time()
        summary = compare("all", runs=10, out=out)
        seconds, cpu = time.perf_counter() - began, time.process_time() - cpu
    methods = [m for m in available_methods() if m not in summary["unavailable"]]
    runs = 10 * len(methods) * (len(el.PAPER.motion_times) + len(el.PAPER.plant_masses))
    print(f"cores: {cores}, load average before: {load:.2f}")
    print(f"compare all: {seconds:.2f} s wall ({cpu:.2f} s CPU) for {runs} testbed runs + ideal plant + "
          f"{len(summary['files'])} files (methods: {', '.join(methods)}); "
          f"target <= {TARGET_COMPARE_S:g} s: {'met' if seconds <= TARGET_COMPARE_S else 'MISSED'}")
    for method, why in summary["unavailable"].items():
        print(f"  left out {method}: {why}")

    panel = explorer(design_mismatch=True)
    masses = [0.098, 0.15, 0.2, 0.35, 0.45, 0.281]
    began = time.perf_counter()
    for mass in masses:
        panel.sliders["mass"].value = mass
    update = (time.perf_counter() - began) / len(masses)
    print(f"explorer update (simulate every method + redraw): {1e3 * update:.0f} ms; "
          f"target < {TARGET_UPDATE_S:g} s: {'met' if update < TARGET_UPDATE_S else 'MISSED'}")


if __name__ == "__main__":
    main()
