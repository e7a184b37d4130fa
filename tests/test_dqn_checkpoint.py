"""Checkpoints: plain arrays, a sha256 checked on load, atomic writes, clear errors."""

import json
import subprocess
import sys

import numpy as np
import pytest

from elastolab._output import check_output
from elastolab.designs.dqn.agent import (CONFIG_FILE, LOG_FILE, WEIGHTS_FILE, load, save,
                                 shipped_agent)
from elastolab.designs.dqn.config import DQN_MARKOV, TABLE1
from elastolab.designs.dqn.training import TrainingResult


def _result(config=TABLE1, seed=1, inputs=2):
    rng = np.random.default_rng(seed)
    weights = {"w1": rng.standard_normal((1, inputs, 48)), "b1": rng.standard_normal((1, 1, 48)),
               "w2": rng.standard_normal((1, 48, 101)), "b2": rng.standard_normal((1, 1, 101))}
    weights = {k: v.astype(np.float32) for k, v in weights.items()}
    log = [{"episode": 10, "validation_score": [2.0], "training_case_reduction": [0.5]},
           {"episode": 20, "validation_score": [1.5], "training_case_reduction": [0.7]}]
    return TrainingResult(weights, config, [seed], log, wall_time=1.0,
                          readout_widths=[config.readout_widths[-1]])


@pytest.fixture
def checkpoint(tmp_path):
    return save(_result(), tmp_path / "agent")


def test_round_trip_with_plain_arrays(checkpoint):
    agent = load(checkpoint)
    original = _result()
    for name, value in original.weights.items():
        np.testing.assert_array_equal(agent.weights[name], value)
    assert agent.seed == 1 and agent.config == TABLE1 and agent.method == "dqn"
    assert agent.readout_width == 1
    with np.load(checkpoint / WEIGHTS_FILE, allow_pickle=False) as archive:  # no pickle inside
        assert sorted(archive.files) == ["b1", "b2", "w1", "w2"]
    assert len(json.loads((checkpoint / LOG_FILE).read_text())) == 2
    info = json.loads((checkpoint / CONFIG_FILE).read_text())
    assert info["best_validation_score"] == 1.5 and len(info["weights_sha256"]) == 64


def test_the_readout_width_validation_chose_is_kept(tmp_path):
    from elastolab.designs.dqn.config import DQN

    agent = load(save(_result(DQN), tmp_path / "d"))
    assert agent.readout_width == DQN.readout_widths[-1] == 13 and agent.config == DQN


def test_markov_agents_keep_their_observation(tmp_path):
    agent = load(save(_result(DQN_MARKOV, inputs=3), tmp_path / "m"))
    assert agent.method == "dqn_markov" and agent.weights["w1"].shape == (1, 3, 48)


def _edit_config(directory, change):
    info = json.loads((directory / CONFIG_FILE).read_text())
    change(info)
    (directory / CONFIG_FILE).write_text(json.dumps(info))


def _zero_bytes(directory):
    data = bytearray((directory / WEIGHTS_FILE).read_bytes())
    data[2000:2064] = bytes(64)  # 64 zeroed bytes inside the tensor data
    (directory / WEIGHTS_FILE).write_bytes(bytes(data))


def _swap_weights(directory):  # a valid archive, but not the one the hash names
    with np.load(directory / WEIGHTS_FILE) as archive:
        arrays = {k: archive[k] * 2 for k in archive.files}
    np.savez(directory / WEIGHTS_FILE, **arrays)


def _wrong_shapes(directory):
    arrays = {"w1": np.zeros((1, 3, 48), np.float32), "b1": np.zeros((1, 1, 48), np.float32),
              "w2": np.zeros((1, 48, 101), np.float32), "b2": np.zeros((1, 1, 101), np.float32)}
    np.savez(directory / WEIGHTS_FILE, **arrays)
    _rehash(directory)


def _pickled(directory):
    np.savez(directory / WEIGHTS_FILE, w1=np.array([{"code": 1}], dtype=object),
             b1=np.zeros(1), w2=np.zeros(1), b2=np.zeros(1))
    _rehash(directory)


def _rehash(directory):
    import hashlib

    digest = hashlib.sha256((directory / WEIGHTS_FILE).read_bytes()).hexdigest()
    _edit_config(directory, lambda info: info.update(weights_sha256=digest))


@pytest.mark.parametrize("damage, message", [
    (lambda d: (d / WEIGHTS_FILE).unlink(), "weights.npz' does not exist"),
    (lambda d: (d / CONFIG_FILE).unlink(), "config.json' does not exist"),
    (lambda d: _edit_config(d, lambda i: i.pop("seed")), "no 'seed' key"),
    (lambda d: _edit_config(d, lambda i: i.pop("weights_sha256")), "no 'weights_sha256' key"),
    (lambda d: (d / CONFIG_FILE).write_text("{not json"), "not valid JSON"),
    (lambda d: (d / CONFIG_FILE).write_text("[1, 2]"), "JSON object"),
    (_zero_bytes, "do not match the sha256"),
    (_swap_weights, "do not match the sha256"),
    (lambda d: ((d / WEIGHTS_FILE).write_bytes(b"not a checkpoint"), _rehash(d)), "numpy archive"),
    (_pickled, "numpy archive"),
    (_wrong_shapes, "2 inputs"),
    (lambda d: _edit_config(d, lambda i: i["config"].update(gamma=2.0)), "gamma"),
    (lambda d: _edit_config(d, lambda i: i["config"].update(colour="red")), "invalid"),
    (lambda d: _edit_config(d, lambda i: i.pop("readout_width")), "no 'readout_width' key"),
    (lambda d: _edit_config(d, lambda i: i.update(readout_width=9)),
     r"readout_width must be one of the config's readout_widths \(1,\); got 9"),
], ids=["no-weights", "no-config", "no-seed", "no-hash", "bad-json", "json-list", "zeroed-bytes",
        "swapped", "not-npz", "pickled", "wrong-shapes", "bad-gamma", "foreign-key", "no-width",
        "foreign-width"])
def test_damaged_or_foreign_checkpoints_raise_value_error_naming_the_file(checkpoint, damage,
                                                                          message):
    damage(checkpoint)
    with pytest.raises(ValueError, match=message) as error:
        load(checkpoint)
    assert str(checkpoint) in str(error.value)


def test_nonfinite_weights_are_refused(checkpoint):
    with np.load(checkpoint / WEIGHTS_FILE) as archive:
        arrays = {k: archive[k] for k in archive.files}
    arrays["b2"][0, 0, 3] = np.nan
    np.savez(checkpoint / WEIGHTS_FILE, **arrays)
    _rehash(checkpoint)
    with pytest.raises(ValueError, match="b2 must hold finite"):
        load(checkpoint)


def test_save_refuses_an_existing_directory_without_force_and_replaces_it_with(checkpoint):
    with pytest.raises(ValueError, match="already exists"):
        save(_result(seed=2), checkpoint)
    assert load(checkpoint).seed == 1
    save(_result(seed=2), checkpoint, force=True)
    assert load(checkpoint).seed == 2
    leftovers = [p.name for p in checkpoint.parent.iterdir() if p.name != checkpoint.name]
    assert leftovers == []  # no staging directory left behind


def test_save_is_atomic_when_writing_fails(tmp_path, monkeypatch):
    import elastolab.designs.dqn.agent as agent_module

    def fail(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(agent_module.json, "dumps", fail)
    with pytest.raises(OSError):
        save(_result(), tmp_path / "agent")
    assert list(tmp_path.iterdir()) == []  # neither a partial checkpoint nor a staging directory


@pytest.mark.parametrize("path, force, message", [
    ("", False, "must name a folder"), ("   ", False, "must name a folder"),
    ("missing/agent", False, "does not exist"), ("file", False, "as a file"),
    ("file", True, "as a file"), ("dir", False, "--force"),
])
def test_output_is_checked_before_any_work(tmp_path, monkeypatch, path, force, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "file").write_text("x")
    (tmp_path / "dir").mkdir()
    with pytest.raises(ValueError, match=message):
        check_output(path, "--out", force)


def test_unwritable_parent_is_refused(tmp_path, monkeypatch):
    """A folder the user cannot write into (simulated: CI runs as root, who can write anywhere)."""
    import elastolab._output as output

    monkeypatch.setattr(output.os, "access", lambda path, mode: False)
    with pytest.raises(ValueError, match="not writable"):
        check_output(tmp_path / "agent")


def test_loading_a_shipped_agent_needs_neither_torch_nor_the_environment():
    code = ("import sys, elastolab as el\n"
            "u = el.design('dqn', el.rest_to_rest(0.55, 0.5), el.TESTBED)\n"
            "u = el.design('dqn_markov', el.rest_to_rest(0.55, 0.5), el.TESTBED)\n"
            "import elastolab.designs.dqn.agent, elastolab.evaluation.generalisation, elastolab.presentation.learning_figures\n"
            "print('torch' in sys.modules, 'elastolab.designs.dqn.env' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_shipped_agents_load_and_match_their_methods():
    for method in ("dqn", "dqn_markov"):
        agent = shipped_agent(method)
        assert agent.method == method and agent.config.name == method
        assert agent.info["delivered"] == "best validation score"
