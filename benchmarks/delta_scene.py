"""Benchmark: building the 3D scenes offline, and what they weigh, side by side with the viewer.

Run: ``.venv/bin/python benchmarks/delta_scene.py`` (``--smoke`` for a quick run).  Prints the
wall time and the HTML weight of the chapters' scene blocks (chapter 1's pair, chapter 4's every
method), against the 853 KB viewer that each scene would carry if it were inlined and the book's
budget of 1.5 MB a chapter page, and the time of a live-explorer redraw.  Measured on 2 cores
that other work may be sharing: the load average is printed with them.
"""

import argparse
import os
import time

import elastolab.presentation.delta as delta

PAGE_BUDGET_KB = 1500


def timed(build, repeats):
    best, result = float("inf"), None
    for _ in range(repeats):
        began = time.perf_counter()
        result = build()
        best = min(best, time.perf_counter() - began)
    return best, result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="one repeat, short clips")
    args = parser.parse_args()
    repeats, after = (1, 0.2) if args.smoke else (3, 1.0)
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()[0]:.2f}")
    viewer_kb = delta.viewer_script_path().stat().st_size / 1e3
    view = delta.SceneView(slow_motion=4)
    cases = {
        "chapter 1: solid, fbc_damping": lambda: delta.compare_moves(["solid", "fbc_damping"], after=after, view=view),
        "chapter 4: every method": lambda: delta.compare_moves(after=after, view=view),
    }
    for label, build in cases.items():
        seconds, block = timed(lambda: build().html("shared"), repeats)
        scenes = block.count("<iframe")
        kb = len(block.encode()) / 1e3
        print(f"{label}: {scenes} scenes built in {seconds:.3f} s (best of {repeats}), {kb:.0f} KB of HTML "
              f"with the shared viewer ({kb / PAGE_BUDGET_KB:.0%} of the {PAGE_BUDGET_KB} KB page budget); "
              f"{kb + scenes * viewer_kb:.0f} KB if each carried the {viewer_kb:.0f} KB viewer")
    explorer = delta.live_explorer(["solid", "fbc_damping"], after=after)
    step = [0.01]

    def redraw():
        step[0] = -step[0]
        explorer.set(mass=explorer.values["mass"] + step[0])

    seconds, _ = timed(redraw, repeats)
    print(f"live explorer redraw (2 robots): {seconds:.3f} s (best of {repeats})")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
