"""benchmarks/explorer.py --smoke runs (so the benchmark cannot rot); its timings are not asserted."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_explorer_benchmark_smoke():
    run = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "explorer.py"), "--smoke"], cwd=ROOT,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "before (707ab40)" in run.stdout and "ratio" in run.stdout
    assert "designs cached" in run.stdout
