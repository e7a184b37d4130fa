"""The shipped agents, the "dqn" and "dqn_markov" design methods, the train and residual commands."""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import elastolab as el
from elastolab.cli import main
from elastolab.designs.dqn.agent import load, shipped_agent
from elastolab.designs.dqn.config import CONFIGS
from elastolab.evaluation.generalisation import check_target, generalisation_sweep
from elastolab.designs.dqn.validation import VALIDATION_MASSES, VALIDATION_TIMES, FINE_TIMES, Validator, \
    validation_cases


@pytest.fixture(scope="module")
def ideal_sweep():
    """Both shipped agents on every reported case of the ideal plant (exact residuals)."""
    return generalisation_sweep(("dqn", "dqn_markov", "solid"))


@pytest.mark.xfail(strict=True, reason="measured (benchmarks/train_dqn.py --goal): neither agent meets its "
                   "training-case or motion-time target, and both lose to solid at 150 and 200 g")
@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_shipped_agent_meets_its_target_on_the_ideal_plant(ideal_sweep, method):
    """Issue 11's targets; strict xfail: when an agent meets them, this test says so."""
    assert check_target(ideal_sweep, method)["met"]


@pytest.mark.parametrize("method, training, masses", [
    ("dqn", 0.8, (0.35, 0.45)),
    ("dqn_markov", 0.85, (0.35, 0.45)),
])
def test_what_the_shipped_agents_do_reach_on_the_ideal_plant(ideal_sweep, method, training,
                                                              masses):
    """What they do reach: most of the training case's swing removed (short of the targets' 85
    and 95 %), and less than solid at the heavier masses, as their targets ask."""
    report = check_target(ideal_sweep, method)
    assert report["training_reduction"] >= training
    for mass in masses:
        assert report["mass_ratio"][mass] < 1.0, (mass, report)


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_shipped_agent_was_selected_on_held_out_cases_only(method):
    """Its config and log say validation; re-validating the shipped weights gives the logged best."""
    agent = shipped_agent(method)
    config = agent.config
    assert config.deliver == "validated" and config == CONFIGS[method].replace(
        episodes=config.episodes)
    cases = validation_cases(config.time_fraction)
    reported = set(FINE_TIMES) | {0.4, 0.5, 0.6, 0.7, 0.8}
    assert not {c.duration for c in cases if c.mass == el.TESTBED.mass} & reported
    assert not {c.mass for c in cases} & {0.098, 0.150, 0.200, 0.350, 0.450}
    assert set(VALIDATION_TIMES) <= {c.duration for c in cases}
    assert set(VALIDATION_MASSES) <= {c.mass for c in cases}
    validator = Validator(cases, 1, el.TESTBED, config.env_options, config.smoothing,
                          readout_widths=config.readout_widths)
    scores = validator.score(validator.residuals(agent.weights))[0]
    assert scores.min() == pytest.approx(agent.info["best_validation_score"], rel=1e-6)
    assert agent.readout_width == config.readout_widths[int(scores.argmin())]


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_design_is_the_smoothed_profile_at_rest_at_both_ends(method):
    reference = el.rest_to_rest(0.55, 0.4)
    u = el.design(method, reference, el.TESTBED)
    assert u.name == method and u.degree == 19
    for t, value in ((0.0, 0.0), (0.4, 0.55)):
        assert float(u(t)) == pytest.approx(value, abs=1e-12)
        assert float(u(t, 1)) == pytest.approx(0.0, abs=1e-9)
        assert float(u(t, 2)) == pytest.approx(0.0, abs=1e-6)


def test_markov_agent_learned_the_flatness_feedforward():
    """Along its rollout at 0.4 s, dqn_markov's action follows (m/c) y_ref'' (chapter 2's FBC)."""
    agent = shipped_agent("dqn_markov")
    reference = el.rest_to_rest(0.55, 0.4)
    a = agent.corrections(reference, el.TESTBED)
    middle = 0.01 * np.arange(40) + 0.005
    feedforward = el.TESTBED.mass / el.TESTBED.stiffness * reference(middle, 2)
    assert np.corrcoef(a, feedforward)[0, 1] > 0.95


def test_import_elastolab_does_not_import_torch_or_the_environment():
    # gymnasium itself is imported by the registration (the package's one import side effect)
    code = ("import sys, elastolab; print('torch' in sys.modules, "
            "'elastolab.designs.dqn.env' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_train_command_writes_a_loadable_checkpoint(tmp_path, capsys):
    out = tmp_path / "agent"
    assert main(["train", "--method", "dqn_markov", "--seed", "2", "--episodes", "3", "--quiet",
                 "--out", str(out)]) == 0
    assert "trained dqn_markov seed 2" in capsys.readouterr().out
    agent = load(out)
    assert agent.seed == 2 and agent.config.episodes == 3 and agent.method == "dqn_markov"
    log = json.loads((out / "training_log.json").read_text())
    assert log[-1]["episode"] == 3
    # residual --agent evaluates the trained agent
    assert main(["residual", "--method", "dqn_markov", "--agent", str(out), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    u = agent.design(el.rest_to_rest(0.55, 0.4), el.TESTBED)
    assert result["residual_acceleration"] == pytest.approx(
        el.residual_acceleration(u, el.TESTBED), rel=1e-12)


def test_residual_uses_the_shipped_agent_by_default(capsys):
    assert main(["residual", "--method", "dqn", "--duration", "0.6", "--json"]) == 0
    value = json.loads(capsys.readouterr().out)["residual_acceleration"]
    u = el.design("dqn", el.rest_to_rest(0.55, 0.6), el.TESTBED)
    assert value == pytest.approx(el.residual_acceleration(u, el.TESTBED), rel=1e-12)


@pytest.mark.parametrize("argv, option", [
    (["train", "--episodes", "0", "--out", "x"], "--episodes"),
    (["train", "--seed", "-1", "--out", "x"], "--seed"),
    (["train", "--method", "ppo", "--out", "x"], "--method"),
    (["train", "--out", ""], "--out"),
    (["train", "--out", "/nonexistent-dir/agent"], "--out"),
    (["residual", "--method", "fbc", "--agent", "x"], "--agent"),
    (["residual", "--method", "dqn", "--agent", "/nonexistent-dir"], "--agent"),
])
def test_bad_arguments_exit_2_naming_the_option(argv, option, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert option in err and err.count("\n") == 1


def test_existing_output_needs_force_and_is_checked_before_training(tmp_path, capsys):
    out = tmp_path / "agent"
    out.mkdir()
    began = time.perf_counter()
    assert main(["train", "--out", str(out)]) == 2  # refused at once, not after training
    assert time.perf_counter() - began < 5.0
    assert "--force" in capsys.readouterr().err
    assert main(["train", "--episodes", "2", "--quiet", "--force", "--out", str(out)]) == 0
    assert load(out).config.episodes == 2


def test_a_dqn_markov_agent_is_refused_for_method_dqn(tmp_path, capsys):
    out = tmp_path / "agent"
    assert main(["train", "--method", "dqn_markov", "--episodes", "2", "--quiet",
                 "--out", str(out)]) == 0
    assert main(["residual", "--method", "dqn", "--agent", str(out)]) == 2
    assert "holds a 'dqn_markov' agent" in capsys.readouterr().err


def test_ctrl_c_saves_the_best_network_so_far_and_exits_130(tmp_path):
    out = tmp_path / "agent"
    # Ctrl-C as a terminal sends it, also when the tests themselves run where SIGINT is ignored
    # (a script's background job: Python then installs no KeyboardInterrupt handler)
    process = subprocess.Popen(
        [sys.executable, "-m", "elastolab", "train", "--episodes", "100000", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 120
    seen = ""
    while time.time() < deadline and "best=" not in seen:  # wait for the first validation
        seen += process.stderr.read(1)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130
    assert "Traceback" not in err and str(out) in err
    agent = load(out)
    assert agent.info["interrupted"] and agent.info["episodes_trained"] >= 1
