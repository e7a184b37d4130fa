"""benchmarks/train_dqn.py --smoke: every mode runs end to end in a few seconds (what CI runs)."""

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "train_dqn.py"


@pytest.mark.parametrize("modes, expected", [
    (["--goal"], ["dqn:", "dqn_markov:", "target met on the ideal plant"]),
    (["--table1", "--ablation", "--threads", "--sweep"],
     ["Table 1 settings", "replay buffer ablation", "gradient step", "generalisation_ideal"]),
    (["--sb3-recipe"], ["SB3 / elastolab wall time"]),
])
def test_benchmark_smoke_modes_run(modes, expected, tmp_path):
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke", *modes], capture_output=True,
                         text=True, cwd=tmp_path, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    for text in expected:
        assert text in out.stdout, out.stdout[-2000:]
    assert list(tmp_path.iterdir()) == []  # smoke runs write nothing outside a temporary dir


def test_benchmark_needs_a_mode():
    out = subprocess.run([sys.executable, str(SCRIPT)], capture_output=True, text=True)
    assert out.returncode == 2 and "choose at least one" in out.stderr
