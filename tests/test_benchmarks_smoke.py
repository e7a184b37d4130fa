"""The benchmarks that no other test runs, in their smoke mode (so none can rot); no timing asserted.

benchmarks/simulator.py, explorer.py and train_dqn.py have their smoke runs in
test_simulator.py, test_benchmark_explorer.py and test_dqn_benchmark.py;
benchmarks/book_build.py is what ``make book`` does, run by CI every time.
"""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("script, printed", [
    ("compare.py", ["compare time:", "explorer update"]),
    ("delta_scene.py", ["scene"]),
])
def test_benchmark_runs_in_smoke_mode(script, printed):
    run = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), "--smoke"], cwd=ROOT,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    for text in printed:
        assert text in run.stdout, run.stdout
