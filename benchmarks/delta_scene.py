"""Benchmark: building the 3D scenes offline, and what they weigh, side by side with the viewer.

Run: ``.venv/bin/python benchmarks/delta_scene.py``.  Prints the wall time
and page size of one robot (chapter 1) and of the methods side by side
(chapter 4), against the 853 KB viewer that every page would carry if it
were inlined, and the time of a live-explorer redraw.  Measured on 2 cores
that other work may be sharing: the load average is printed with them.
"""

import os
import time

import elastolab.presentation.delta as delta

REPEATS = 3


def timed(build):
    best, result = float("inf"), None
    for _ in range(REPEATS):
        began = time.perf_counter()
        result = build()
        best = min(best, time.perf_counter() - began)
    return best, result


def main():
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()[0]:.2f}")
    viewer_kb = delta.viewer_script_path().stat().st_size / 1e3
    cases = {
        "one robot, solid (chapter 1)": lambda: delta.show_move("solid"),
        "solid vs fbc vs fbc_damping": lambda: delta.compare_moves(["solid", "fbc", "fbc_damping"]),
    }
    for label, build in cases.items():
        seconds, page = timed(lambda: build().html("shared"))
        shared_kb = len(page) / 1e3
        print(f"{label}: built in {seconds:.3f} s (best of {REPEATS}), page {shared_kb:.0f} KB "
              f"with the shared viewer, {shared_kb + viewer_kb:.0f} KB if the {viewer_kb:.0f} KB viewer were inlined")
    explorer = delta.live_explorer(["solid", "fbc_damping"])
    seconds, _ = timed(lambda: setattr(explorer.mass, "value", explorer.mass.value + 0.01))
    print(f"live explorer redraw (2 robots): {seconds:.3f} s (best of {REPEATS})")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
