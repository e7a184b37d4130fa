"""Every shipped training result is what today's code trains: the agents, the buffer ablations
and the Table 1 log.

Each run is trained again for its first episodes, with its own config and seeds, and stopped as
Ctrl-C stops it (so that the learning-rate schedule is the full run's), and its validations are
compared with the shipped file's (to 1e-13 relative where torch uses the kernels that trained
them, to 1e-10 between AVX2 and AVX512 kernels: see ``TRAINED_ON`` and ``OTHER_KERNELS``).
Training amplifies differences in the last bits until two runs of one seed part ways: the results shipped before this test, trained by an
older version of the package, differed from this code's by 1e-12 to 1e-10 from the first
validation on, and the old seed-0 agents parted ways after 175 (``dqn``) and 290
(``dqn_markov``) episodes.
"""

import json

import numpy as np
import pytest
import torch

import elastolab.designs.dqn.training as training
from elastolab.designs.dqn.ablation import ABLATION_FILES, load_buffer_ablation
from elastolab.designs.dqn.agent import SHIPPED, shipped_agent
from elastolab.designs.dqn.config import CONFIGS, TABLE1
from elastolab.designs.dqn.table1 import TABLE1_LOG

TRAINED_ON = {"dqn": "AVX2", "dqn_markov": "AVX2", "table1": "AVX512"}
"""torch's CPU kernels on the machine that trained each shipped run
(``torch.backends.cpu.get_cpu_capability()``): both agents and their buffer ablations were
trained again on 2026-12-22 with their new recipes, the Table 1 log earlier."""

SAME_KERNELS, OTHER_KERNELS = 1e-13, 1e-10
"""How closely a run trained again must follow the shipped one (relative).  With the kernels that
trained it the validation scores agree to 1e-13.  Between AVX512 and AVX2 kernels (numpy's float64
arithmetic, torch's float32; measured 2026-12-22 on the runs trained with AVX512) the agents'
validation scores agree to 3e-13 over the first 60 episodes and to 1.2e-12 until the runs part
ways (episode 180 of ``dqn``'s earlier recipe, 205 of ``dqn_markov``'s), where the difference
jumps to 2e-2 and 0.2; Table 1's training-case reductions agree to 1.3e-11.  An action taken
differently changes a score by far more than 1e-10, so a change that alters what is learned in
the episodes checked still fails.  With other kernels no run can be repeated closely enough, and
these tests say so and skip."""

KERNELS = ("AVX2", "AVX512")
CAPABILITY = torch.backends.cpu.get_cpu_capability()
pytestmark = pytest.mark.skipif(
    CAPABILITY not in KERNELS,
    reason=f"torch uses {CAPABILITY} kernels here; the shipped runs can be repeated closely "
           f"enough only with {' or '.join(KERNELS)} kernels")


def tolerance(run: str) -> float:
    """The relative tolerance for shipped run ``run`` (a key of :data:`TRAINED_ON`) here."""
    return SAME_KERNELS if CAPABILITY == TRAINED_ON[run] else OTHER_KERNELS


def first_episodes(stop_training_after, config, seeds, episodes):
    """``train(config, seeds)`` stopped after ``episodes`` episodes (as Ctrl-C stops it)."""
    stop_training_after(episodes)
    result = training.train(config, seeds=list(seeds), progress=False)
    assert result.interrupted and len(result.log) == episodes // config.validate_every
    return result.log


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_the_shipped_agent_is_what_todays_code_trains(method, stop_training_after):
    agent = shipped_agent(method)
    logged = json.loads((SHIPPED[method] / "training_log.json").read_text())
    mine_log = first_episodes(stop_training_after, agent.config, [agent.seed], 40)
    assert len(logged) >= len(mine_log)
    for mine, theirs in zip(mine_log, logged):
        assert mine["episode"] == theirs["episode"]
        assert mine["validation_score"][0] == pytest.approx(theirs["validation_score"],
                                                            rel=tolerance(method))


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_the_shipped_buffer_ablation_is_what_todays_code_trains(method, stop_training_after):
    ablation = load_buffer_ablation(ABLATION_FILES[method])
    assert ablation["config"]["name"] == method and len(ablation["curves"]) == 2
    for size, curve in ablation["curves"].items():  # Table 1's buffer and the recipe's
        config = CONFIGS[method].replace(buffer_size=int(size))
        mine = first_episodes(stop_training_after, config, ablation["seeds"], 20)
        assert len(curve["episode"]) >= len(mine)
        np.testing.assert_array_equal([e["episode"] for e in mine], curve["episode"][:len(mine)])
        np.testing.assert_allclose([e["validation_score"] for e in mine],
                                   curve["validation_score"][:len(mine)], rtol=tolerance(method))


def test_the_shipped_table1_log_is_what_todays_code_trains(stop_training_after):
    log = json.loads(TABLE1_LOG.read_text())
    seeds = [run["seed"] for run in log["seeds"]]
    mine = first_episodes(stop_training_after, TABLE1, seeds, 30)
    for i, run in enumerate(log["seeds"]):
        assert len(run["episode"]) >= len(mine)
        np.testing.assert_array_equal([e["episode"] for e in mine], run["episode"][:len(mine)])
        np.testing.assert_allclose([e["training_case_reduction"][i] for e in mine],
                                   run["training_case_reduction"][:len(mine)], rtol=tolerance("table1"))
