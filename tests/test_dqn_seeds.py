"""The shipped per-seed results of benchmarks/train_dqn.py --goal, and their reader."""

import json

import numpy as np
import pytest

import elastolab as el
from elastolab.designs.dqn.agent import shipped_agent
from elastolab.designs.dqn.config import CONFIGS
from elastolab.designs.dqn.seeds import GOAL_FILES, load_goal_seeds, seed_medians
from elastolab.evaluation.generalisation import PLANT_MASSES, TARGETS


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_shipped_goal_rows_are_five_seeds_judged_by_their_target(method):
    rows = load_goal_seeds(GOAL_FILES[method])
    assert [row["seed"] for row in rows] == [0, 1, 2, 3, 4]
    target = TARGETS[method]
    for row in rows:
        assert set(row["mass_reduction"]) == set(PLANT_MASSES)
        # met_ideal follows from the row's own numbers and the target
        follows = (row["training_reduction"] >= target.training_reduction and row["worst_time_ratio"] < 1.0
                   and all(row["mass_reduction"][m] > 0.0 for m in target.masses))
        assert row["met_ideal"] == follows
        assert row["within_time"] == (row["wall_time_s"] <= 60.0)
        assert 0.0 < row["cpu_time_s"] <= row["wall_time_s"] * 1.05
        assert row["readout_width"] in CONFIGS[method].readout_widths   # validation's choice
    medians = seed_medians(rows)
    assert medians["training_reduction"] == pytest.approx(np.median([r["training_reduction"] for r in rows]))
    assert medians["met"] <= min(medians["met_ideal"], medians["met_testbed"])
    # the rows are today's recipe: its seed 0 is the shipped agent, trained with CONFIGS[method]
    agent = shipped_agent(method)
    assert agent.config == CONFIGS[method] and agent.seed == 0
    assert rows[0]["readout_width"] == agent.readout_width
    reference = el.rest_to_rest(0.55, 0.4)
    reduction = el.reduction(el.residual_acceleration(agent.design(reference, el.TESTBED), el.TESTBED),
                             el.residual_acceleration(reference, el.TESTBED))
    assert rows[0]["training_reduction"] == pytest.approx(reduction, rel=1e-9)


@pytest.mark.parametrize("content, words", [
    ("not json", ["goal file", "unreadable"]),
    ("[]", ["non-empty"]),
    ('[{"seed": 0}]', ["misses", "wall_time_s"]),
])
def test_unreadable_goal_file_is_named(tmp_path, content, words):
    path = tmp_path / "goal_seeds.json"
    path.write_text(content)
    with pytest.raises(ValueError) as error:
        load_goal_seeds(path)
    assert str(path) in str(error.value) and all(w in str(error.value) for w in words)


def test_a_non_finite_number_is_refused(tmp_path):
    row = json.loads(GOAL_FILES["dqn"].read_text())[0]
    row["worst_time_ratio"] = float("nan")
    path = tmp_path / "goal_seeds.json"
    path.write_text(json.dumps([row]))
    with pytest.raises(ValueError, match="worst_time_ratio is not finite"):
        load_goal_seeds(path)


def test_no_rows_no_medians():
    with pytest.raises(ValueError, match="at least one seed"):
        seed_medians([])
