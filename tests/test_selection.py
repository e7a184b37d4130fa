"""The study of the choice of network (evaluation/selection.py) and its shipped output."""

import json

import numpy as np
import pytest

from elastolab.designs.dqn.agent import shipped_agent
from elastolab.designs.dqn.seeds import GOAL_FILES, load_goal_seeds
from elastolab.evaluation.selection import SELECTION_FILE, load_selection, selection_study


def test_the_study_finds_validations_choice_and_scores_it_as_the_exact_sweep_does():
    """The shipped network twice, read out two ways: validation's choice is the shipped
    readout, and its worst motion time is the goal row's (exact simulation, to 1e-3)."""
    agent = shipped_agent("dqn")
    networks = {name: np.concatenate([w, w]) for name, w in agent.weights.items()}
    config = agent.config.replace(readout_widths=(1, agent.readout_width))
    row = selection_study(networks, config)
    goal = load_goal_seeds(GOAL_FILES["dqn"])[0]
    assert row["pairs"] == 4 and row["meeting"] % 2 == 0                 # the two copies agree
    assert row["networks_meeting"] == (2 if row["meeting"] else 0)
    assert row["picked_worst_time_ratio"] == pytest.approx(goal["worst_time_ratio"], rel=1e-3)
    assert row["picked_meets"] == goal["met_ideal"]
    assert (row["best_rank_meeting"] is None) == (row["meeting"] == 0)
    assert row["near_distances"] == [0.5, 0.6]
    assert row["near_picked_meets"] in (True, False) and row["near_picked_worst_time_ratio"] > 0
    assert 0 <= row["meeting_on_near"] <= row["meeting"] and row["meeting_on_near"] % 2 == 0


def test_the_near_test_choice_is_the_pair_best_on_the_reported_times_of_other_moves():
    """Two networks, one of them the untrained start (far worse everywhere): the near-test
    choice is the shipped network, and on the 0.55 m move itself (near_distances = the
    reported move) its worst ratio is exactly the reported one."""
    from elastolab.designs.dqn.network import QNetwork

    agent = shipped_agent("dqn")
    start = QNetwork(1, seeds=[0]).numpy_views()
    networks = {name: np.concatenate([start[name], w]) for name, w in agent.weights.items()}
    config = agent.config.replace(readout_widths=(agent.readout_width,))
    row = selection_study(networks, config, near_distances=(agent.config.distance,))
    goal = load_goal_seeds(GOAL_FILES["dqn"])[0]
    assert row["near_picked_worst_time_ratio"] == pytest.approx(goal["worst_time_ratio"], rel=1e-3)
    assert row["near_picked_worst_time_ratio"] == row["picked_worst_time_ratio"]
    assert row["meeting_on_near"] == row["meeting"]       # the near move is the reported one
    with pytest.raises(ValueError, match="near_distances must be a finite number > 0"):
        selection_study(networks, config, near_distances=(0.0,))
    with pytest.raises(ValueError, match="near_distances must hold at least one move length"):
        selection_study(networks, config, near_distances=())


def test_the_near_test_choice_against_each_readout_scored_alone():
    """One network read out three ways: the pair with the smallest worst ratio over the reported
    motion times on 0.5 and 0.6 m moves, each readout scored by its own Validators, is the study's
    near-test choice, and its worst ratio on the reported move is the study's."""
    from elastolab.designs.dqn.validation import FINE_TIMES, Case, Validator
    from elastolab.model.load import TESTBED

    agent = shipped_agent("dqn")
    config = agent.config.replace(readout_widths=(1, 5, 9))
    row = selection_study(agent.weights, config, near_distances=(0.5, 0.6))

    def worst(width, distance):
        v = Validator([Case(t, TESTBED.mass) for t in FINE_TIMES], 1, TESTBED, config.env_options,
                      config.smoothing, distance, readout_widths=(width,))
        return float((v.residuals(agent.weights)[:, 0, 0] / v.allowance).max())

    near = {w: max(worst(w, 0.5), worst(w, 0.6)) for w in config.readout_widths}
    picked = min(config.readout_widths, key=near.get)
    assert row["near_picked_worst_time_ratio"] == pytest.approx(worst(picked, 0.55), rel=1e-12)
    assert len(set(near.values())) == 3                      # no tie decides the choice


def test_the_study_needs_the_training_case_first():
    agent = shipped_agent("dqn")
    with pytest.raises(ValueError, match="times must start with the training case 0.4 s"):
        selection_study(agent.weights, agent.config, times=(0.5, 0.6))


def test_the_shipped_study_agrees_with_the_goal_rows():
    """Validation's choice in the study is the delivered agent of the goal run, seed by seed."""
    rows, goal = load_selection(), load_goal_seeds(GOAL_FILES["dqn"])
    assert [r["seed"] for r in rows] == [g["seed"] for g in goal] == [0, 1, 2, 3, 4]
    for row, g in zip(rows, goal):
        assert row["picked_worst_time_ratio"] == pytest.approx(g["worst_time_ratio"], rel=1e-3)
        assert row["picked_meets"] == g["met_ideal"]
        assert row["networks_meeting"] <= row["meeting"] <= row["pairs"]


@pytest.mark.parametrize("change, words", [
    (lambda rows: rows[0].pop("meeting"), "misses ['meeting']"),
    (lambda rows: rows[0].update(meeting=-1), "meeting must be in [0, pairs]"),
    (lambda rows: rows[0].update(best_rank_meeting=0, meeting=1), "best_rank_meeting must be in"),
    (lambda rows: rows[0].update(best_rank_meeting=None), "null exactly when"),
    (lambda rows: rows.clear(), "non-empty list"),
    (lambda rows: rows[0].update(near_picked_meets=1), "near_picked_meets must be true or false"),
    (lambda rows: rows[0].update(meeting_on_near=rows[0]["meeting"] + 1), "meeting_on_near must be in"),
    (lambda rows: rows[0].update(meeting_on_near=True), "meeting_on_near must be in"),
    (lambda rows: rows[0].update(near_picked_worst_time_ratio="1.2"), "must be a number > 0"),
    (lambda rows: rows[0].update(near_distances=[0.5, -0.6]), "near_distances must be a non-empty"),
])
def test_a_malformed_study_is_named(tmp_path, change, words):
    rows = json.loads(SELECTION_FILE.read_text())
    change(rows)
    path = tmp_path / "selection.json"
    path.write_text(json.dumps(rows))
    with pytest.raises(ValueError) as error:
        load_selection(path)
    assert str(path) in str(error.value) and words in str(error.value)


def test_a_missing_study_is_named(tmp_path):
    with pytest.raises(ValueError, match="selection file .* is unreadable"):
        load_selection(tmp_path / "none.json")
