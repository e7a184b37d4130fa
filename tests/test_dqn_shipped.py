"""The shipped agent, the "dqn" design method and the ``train`` command."""

import json
import subprocess
import sys

import numpy as np
import pytest

import elastolab as el
from elastolab.cli import main
from elastolab.designs.dqn.agent import SHIPPED, load, shipped_agent
from elastolab.designs.dqn.training import CONFIGS, evaluate, train


def test_shipped_agent_reaches_its_reported_reduction_when_re_evaluated():
    agent = shipped_agent()
    info = json.loads((SHIPPED / "config.json").read_text())
    assert agent.config == CONFIGS[info["config"]["name"]].replace(episodes=agent.config.episodes)
    scores = evaluate(agent.network)  # simulated now, not read from a file
    assert scores["smoothed_reduction"][0] == pytest.approx(info["best_smoothed_reduction"], abs=1e-9)
    assert scores["smoothed_reduction"][0] >= 0.9


def test_retraining_the_shipped_configuration_reproduces_its_quality():
    """The whole training run behind the shipped agent (about 30 s): good and stable again."""
    from elastolab.designs.dqn.ablation import last_third_median

    agent = shipped_agent()
    result = train(agent.config, seeds=[agent.seed], progress=False)
    assert evaluate(result.network)["smoothed_reduction"][0] >= 0.9
    curve = [entry["smoothed_reduction"] for entry in result.log]
    assert last_third_median(curve)[0] >= 0.8


def test_dqn_design_is_the_smoothed_profile_at_rest_at_both_ends():
    reference = el.rest_to_rest(0.55, 0.4)
    u = el.design("dqn", reference, el.TESTBED)
    assert u.name == "dqn" and u.degree == 19
    for t, value in ((0.0, 0.0), (0.4, 0.55)):
        assert float(u(t)) == pytest.approx(value, abs=1e-12)
        assert float(u(t, 1)) == pytest.approx(0.0, abs=1e-9)
    solid = el.residual_acceleration(reference, el.TESTBED)
    assert el.reduction(el.residual_acceleration(u, el.TESTBED), solid) >= 0.9


def test_import_elastolab_registers_the_environment_without_importing_torch_or_the_env():
    code = ("import sys, elastolab, gymnasium; "
            "print('torch' in sys.modules, 'elastolab.designs.dqn.env' in sys.modules, "
            "elastolab.ENV_ID in gymnasium.registry)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False", "True"]


def test_train_command_writes_a_loadable_checkpoint(tmp_path, capsys):
    assert main(["train", "--seed", "2", "--episodes", "3", "--out", str(tmp_path)]) == 0
    assert "trained recipe seed 2" in capsys.readouterr().out
    agent = load(tmp_path)
    assert agent.seed == 2 and agent.config.episodes == 3
    log = json.loads((tmp_path / "training_log.json").read_text())
    assert log[-1]["episode"] == 3 and np.isfinite(log[-1]["smoothed_reduction"])


@pytest.mark.parametrize("argv, name", [(["--episodes", "0"], "episodes"),
                                        (["--config", "paper"], "config"),
                                        (["--seed", "-1"], "seed")])
def test_train_command_rejects_bad_values(argv, name, tmp_path, capsys):
    assert main(["train", "--out", str(tmp_path), *argv]) == 2
    assert name in capsys.readouterr().err


def test_shipped_buffer_ablation_matches_the_recipe_and_is_readable(tmp_path):
    import dataclasses

    from elastolab.designs.dqn.ablation import BUFFER_SIZES, load_buffer_ablation
    from elastolab.designs.dqn.training import RECIPE

    data = load_buffer_ablation()
    assert data["config"] == dataclasses.asdict(RECIPE)  # stale if the recipe changed since
    assert sorted(int(s) for s in data["curves"]) == sorted(BUFFER_SIZES)
    for curve in data["curves"].values():
        assert curve["smoothed_reduction"].shape == (len(curve["episode"]), len(data["seeds"]))
        assert curve["episode"][-1] == RECIPE.episodes
    (tmp_path / "broken.json").write_text("{not json")
    with pytest.raises(ValueError, match="unreadable"):
        load_buffer_ablation(tmp_path / "broken.json")
