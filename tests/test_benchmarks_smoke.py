"""The benchmarks that no other test runs, in their smoke mode (so none can rot); no timing asserted.

benchmarks/simulator.py, explorer.py and train_dqn.py have their smoke runs in
test_simulator.py, test_benchmark_explorer.py and test_dqn_benchmark.py.
benchmarks/book_build.py's smoke run builds a one-notebook book, not the course's (``make book``
builds that in CI anyway).
"""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("script, printed", [
    ("compare.py", ["compare time:", "explorer update"]),
    ("delta_scene.py", ["scene"]),
    ("book_build.py", ["clean full build, make book", "1 notebooks executed",
                       "rebuild, no code change", "0 notebooks executed (target 0: met)"]),
])
def test_benchmark_runs_in_smoke_mode(script, printed):
    run = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), "--smoke"], cwd=ROOT,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    for text in printed:
        assert text in run.stdout, run.stdout
