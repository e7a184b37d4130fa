"""benchmarks/train_dqn.py --smoke: every mode runs end to end in a few seconds (what CI runs)."""

import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "train_dqn.py"


MODES = {  # mode: what its output must say
    "--goal": ["dqn:", "dqn_markov:", "target met on the ideal plant",
               "; gamma = 0.8", "dqn_markov_goal_seeds.json"],   # with --set, below
    "--table1": ["Table 1 settings"],
    "--ablation": ["replay buffer ablation"],
    "--threads": ["gradient step"],
    "--sweep": ["generalisation_ideal"],
    "--sb3-recipe": ["SB3 / elastolab wall time"],
    "--selection": ["validation's rank of the best pair", "selection.json"],
}


def test_benchmark_smoke_modes_run(tmp_path):
    # One process for every mode: torch and its compiler stack take ~9 s to import.
    # --set: --goal trains a variant of the configs (here gamma as it is: the same runs)
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke", *MODES, "--set", "gamma=0.8"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    for mode, expected in MODES.items():
        for text in expected:
            assert text in out.stdout, (mode, out.stdout[-2000:])
    assert list(tmp_path.iterdir()) == []  # smoke runs write nothing outside a temporary dir


def test_benchmark_needs_a_mode():
    out = subprocess.run([sys.executable, str(SCRIPT)], capture_output=True, text=True)
    assert out.returncode == 2 and "choose at least one" in out.stderr
