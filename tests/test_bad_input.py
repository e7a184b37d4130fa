"""Bad input, refused: one table of cases across the package's layers and its command line.

Every public function answers bad input with one ValueError that names the
parameter, the allowed range and the value it got; the command line exits 2
with one stderr line naming the option as typed; the explorer refuses a value
in its panel (and keeps the previous one); a damaged checkpoint is refused
before any weight is used.  Each case is (call, fragments): the message must
contain every fragment.
"""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

import elastolab as el
from elastolab.cli import main
from elastolab.designs import shaping
from elastolab.designs.dqn import agent as checkpoint
from elastolab.designs.dqn import feedback
from elastolab.designs.dqn.config import DQN
from elastolab.evaluation import experiments, testbed
from elastolab.model.simulator import ExactSolution
from elastolab.presentation import delta
from elastolab.presentation.delta import kinematics
from elastolab.presentation.widgets import explorer

REF = el.rest_to_rest(0.55, 0.4)
LOAD = el.TESTBED

CASES = {
    # ElasticLoad: real numbers only, in range
    "mass bool": (lambda: el.ElasticLoad(mass=True), ["mass", "> 0", "got True"]),
    "mass string": (lambda: el.ElasticLoad(mass="0.3"), ["mass", "got '0.3'"]),
    "mass negative": (lambda: el.ElasticLoad(mass=-0.1), ["mass", "> 0", "-0.1"]),
    "mass nan": (lambda: el.ElasticLoad(mass=math.nan), ["mass", "finite", "nan"]),
    "mass None": (lambda: el.ElasticLoad(mass=None), ["mass", "got None"]),
    "stiffness zero": (lambda: el.ElasticLoad(stiffness=0.0), ["stiffness", "> 0", "0.0"]),
    "stiffness inf": (lambda: el.ElasticLoad(stiffness=math.inf), ["stiffness", "finite", "inf"]),
    "damping negative": (lambda: el.ElasticLoad(damping=-1e-3), ["damping", ">= 0", "-0.001"]),
    "damping string": (lambda: el.ElasticLoad(damping="a lot"), ["damping", "'a lot'"]),
    "frequency too low": (lambda: el.ElasticLoad(stiffness=1e-20), ["stiffness / mass", "[1e-06, 1e+06]", "1e-20"]),
    "frequency too high": (lambda: el.ElasticLoad(mass=1e-9, stiffness=1e9), ["[1e-06, 1e+06] rad/s", "1e+09"]),
    "damping ratio": (lambda: el.ElasticLoad(damping=1e9), ["damping ratio", "<= 1e+06", "damping=1000000000.0"]),
    # rest_to_rest: ranges where the arithmetic holds
    "distance string": (lambda: el.rest_to_rest("0.55", 0.4), ["distance", "got '0.55'"]),
    "distance bool": (lambda: el.rest_to_rest(True, 0.4), ["distance", "got True"]),
    "distance huge": (lambda: el.rest_to_rest(1e7, 0.4), ["distance", "[-1e+06, 1e+06]", "got 10000000.0"]),
    "duration zero": (lambda: el.rest_to_rest(0.55, 0.0), ["duration", "[1e-06, 1e+06]", "0.0"]),
    "duration tiny": (lambda: el.rest_to_rest(0.55, 1e-9), ["duration", "[1e-06, 1e+06]", "1e-09"]),
    "duration huge": (lambda: el.rest_to_rest(0.55, 1e300), ["duration", "[1e-06, 1e+06]", "1e+300"]),
    "duration None": (lambda: el.rest_to_rest(0.55, None), ["duration", "got None"]),
    "start inf": (lambda: el.rest_to_rest(0.55, 0.4, start=math.inf), ["start", "inf"]),
    "degree even": (lambda: el.rest_to_rest(0.55, 0.4, degree=8), ["degree", "odd", "[1, 19]", "8"]),
    "degree 21": (lambda: el.rest_to_rest(0.55, 0.4, degree=21), ["degree", "[1, 19]", "21"]),
    "degree 41": (lambda: el.rest_to_rest(1.0, 1.0, degree=41), ["degree", "[1, 19]", "41"]),
    "degree 2001": (lambda: el.rest_to_rest(1.0, 1.0, degree=2001), ["degree", "[1, 19]", "2001"]),
    "degree bool": (lambda: el.rest_to_rest(0.55, 0.4, degree=True), ["degree", "got True"]),
    # Trajectory
    "breakpoints strings": (lambda: el.Trajectory(["0", "1"], [[1.0]]), ["breakpoints", "real numbers"]),
    "coefficients bools": (lambda: el.Trajectory([0, 1], [[True]]), ["coefficients", "real numbers"]),
    "coefficients nan": (lambda: el.Trajectory([0, 1], [[math.nan]]), ["coefficients", "finite", "nan"]),
    "trajectory t nan": (lambda: REF([0.1, math.nan]), ["t", "finite", "nan"]),
    # simulate / ExactSolution
    "simulate t nan": (lambda: el.simulate(REF, LOAD, t=[math.nan]), ["t", "finite", "nan"]),
    "simulate t inf": (lambda: el.simulate(REF, LOAD, t=[math.inf]), ["t", "finite", "inf"]),
    "simulate t string": (lambda: el.simulate(REF, LOAD, t=["0.1"]), ["t", "real numbers"]),
    "simulate t beyond phase": (lambda: el.simulate(REF, LOAD, t=[1e9]), ["t", "omega_n |t| <= 4.5e+09", "1e+09"]),
    "simulate budget": (lambda: el.simulate(REF, [LOAD] * 1000, t=np.zeros(40_000)),
                        ["t", "4e+07 samples", "30,000,000"]),
    "simulate default budget": (lambda: el.simulate(el.rest_to_rest(0.55, 1e6), LOAD),
                                ["t", "samples (default t", "30,000,000"]),
    "simulate u None": (lambda: el.simulate(None, LOAD), ["u", "Trajectory", "got None"]),
    "simulate u string": (lambda: el.simulate("x", LOAD), ["u", "Trajectory", "got 'x'"]),
    "simulate plant None": (lambda: el.simulate(REF, None), ["plant", "ElasticLoad", "got None"]),
    "simulate plant list of junk": (lambda: el.simulate(REF, [LOAD, 3]), ["plant", "ElasticLoad"]),
    "simulate t shape": (lambda: el.simulate([REF, REF], LOAD, t=np.zeros((3, 4))), ["t", "shape", "(3, 4)"]),
    "batch sizes": (lambda: ExactSolution([REF, REF], [LOAD] * 3), ["u and plant", "2 trajectories", "3 loads"]),
    "ill-conditioned design": (lambda: el.residual_acceleration(el.design("fbc_damping", el.rest_to_rest(0.55, 1e-5), LOAD), LOAD),
                               ["u cannot be evaluated in float64", "allowed: 1e-06", "much shorter than the load's period"]),
    "breakpoints beyond phase": (lambda: el.simulate(el.Trajectory([0.0, 1e9], [[0.0, 1.0]]), LOAD, t=[0.0]),
                                 ["u: breakpoints", "4.5e+09", "1e+09"]),
    # residual_acceleration, residual_floor, undamped_residual, reduction
    "residual u None": (lambda: el.residual_acceleration(None, LOAD), ["u", "Trajectory", "got None"]),
    "residual plant string": (lambda: el.residual_acceleration(REF, "testbed"), ["plant", "ElasticLoad", "'testbed'"]),
    "residual window zero": (lambda: el.residual_acceleration(REF, LOAD, window=0.0), ["window", "> 0", "0.0"]),
    "residual window bool": (lambda: el.residual_acceleration(REF, LOAD, window=True), ["window", "got True"]),
    "residual window nan": (lambda: el.residual_acceleration(REF, LOAD, window=math.nan), ["window", "nan"]),
    "residual window beyond phase": (lambda: el.residual_acceleration(REF, LOAD, window=1e9),
                                     ["window", "(0, 9.0", "1000000000.0"]),
    "floor u None": (lambda: el.residual_floor(None, LOAD), ["u", "Trajectory", "None"]),
    "undamped u string": (lambda: el.undamped_residual("x", LOAD.with_mass(0.3)), ["u", "Trajectory", "'x'"]),
    "undamped load None": (lambda: el.undamped_residual(REF, None), ["load", "ElasticLoad", "None"]),
    "undamped damped load": (lambda: el.undamped_residual(REF, LOAD), ["load", "undamped", "0.135"]),
    "undamped nodes": (lambda: el.undamped_residual(REF, el.ElasticLoad(damping=0.0), nodes=0), ["nodes", ">= 1", "0"]),
    "undamped budget": (lambda: el.undamped_residual(el.rest_to_rest(0.55, 1e6), el.ElasticLoad(damping=0.0)),
                        ["u and load", "quadrature points", "30,000,000"]),
    "reduction bool": (lambda: el.reduction(True, 4.0), ["residual", "real numbers", "True"]),
    "reduction baseline": (lambda: el.reduction(1.0, 0.0), ["baseline", "> 0", "0.0"]),
    "peak during motion": (lambda: ExactSolution(REF, LOAD).peak_acceleration(0.1, 1.0), ["u constant", "[0, 0.4] s"]),
    # designs
    "design unknown method": (lambda: el.design("fbcc", REF, LOAD), ["method", "'fbc_damping'", "got 'fbcc'"]),
    "design method int": (lambda: el.design(3, REF, LOAD), ["method", "one of", "got 3"]),
    "design reference None": (lambda: el.design("fbc", None, LOAD), ["reference", "Trajectory", "NoneType"]),
    "design load string": (lambda: el.design("fbc", REF, "x"), ["load", "ElasticLoad", "str"]),
    "shaper load None": (lambda: shaping.zv(REF, None), ["load", "ElasticLoad", "NoneType"]),
    "law gains negative": (lambda: feedback.validated_gains(gains=(1.0, -2.0)), ["gains", ">= 0", "-2.0"]),
    "law rate gains nan": (lambda: feedback.validated_gains(rate_gains=(math.nan,)), ["rate_gains", "finite", "nan"]),
    "law gains empty": (lambda: feedback.validated_gains(gains=()), ["gains", "finite numbers", "[]"]),
    "law returns gains inf": (lambda: feedback.training_returns(gains=(math.inf,)), ["gains", "finite", "inf"]),
    "law returns feedforward": (lambda: feedback.training_returns(-1.0), ["feedforward", ">= 0", "-1"]),
    "law returns starts": (lambda: feedback.training_returns(starts=[[0.0, math.nan]]), ["starts", "(n, 2)"]),
    "law terms gamma": (lambda: feedback.training_terms(gamma=1.5), ["gamma", "[0, 1]", "1.5"]),
    "config units a number": (lambda: DQN.replace(observation_units=3), ["observation_units", "(m, m/s)", "3"]),
    "config gamma": (lambda: DQN.replace(gamma=1.0), ["gamma", "[0, 1)", "1.0"]),
    "config mirror": (lambda: DQN.replace(mirror=1), ["mirror", "True or False", "1"]),
    # evaluation
    "experiment kind": (lambda: experiments.run_experiment("speed", runs=1), ["experiment", "'time', 'mass'", "'speed'"]),
    "experiment runs": (lambda: experiments.run_experiment("time", runs=0), ["runs", "integer >= 1", "got 0"]),
    "testbed noise": (lambda: testbed.Testbed(noise_tcp=-1.0), ["noise_tcp", ">= 0", "-1.0"]),
    "free oscillation deflection": (lambda: testbed.Testbed().free_oscillation(deflection=0.0),
                                    ["deflection", "within +-0.1 m", "0.0"]),
    # kinematics of the delta robot
    "ik nan": (lambda: kinematics.inverse_kinematics([math.nan, 0, -0.9]), ["tcp", "finite", "nan"]),
    "ik shape": (lambda: kinematics.inverse_kinematics([0, 0]), ["tcp", "shape (..., 3)", "(2,)"]),
    "ik string": (lambda: kinematics.inverse_kinematics("x"), ["tcp", "real numbers", "'x'"]),
    "ik outside the workspace": (lambda: kinematics.inverse_kinematics([5.0, 0, -0.9]),
                                 ["tcp [5.0, 0.0, -0.9] m", "outside the workspace"]),
    "fk shape": (lambda: kinematics.forward_kinematics([0.1, 0.2]), ["theta", "shape (..., 3)", "(2,)"]),
    "fk nan": (lambda: kinematics.forward_kinematics([0.1, math.nan, 0.1]), ["theta", "finite", "nan"]),
    # 3D scenes
    "scene method": (lambda: delta.show_move("nope"), ["method", "one of", "got 'nope'"]),
    "scene after negative": (lambda: delta.show_move("solid", after=-1.0), ["after", ">= 0", "-1.0"]),
    "scene duration zero": (lambda: delta.show_move("solid", duration=0.0), ["duration", "> 0", "0.0"]),
    "scene leaves the workspace": (lambda: delta.show_move("solid", distance=5.0),
                                   ["distance=5.0 m", "leaves the robot's workspace"]),
    "scene no methods": (lambda: delta.compare_moves([]), ["methods", "non-empty", "got []"]),
    "scene view": (lambda: delta.show_move("solid", view="close"), ["view", "SceneView", "'close'"]),
    "explorer methods": (lambda: explorer(methods=("nope",)), ["methods", "at least one of", "['nope']"]),
}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_refused_with_a_message_naming_it(name):
    call, fragments = CASES[name]
    with pytest.raises(ValueError) as info:
        call()
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"


@pytest.mark.parametrize("value", [np.float64(0.3), np.int64(1), np.array(0.3), 1, 0.3])
def test_real_numbers_of_any_numeric_type_pass(value):
    assert el.ElasticLoad(mass=value).mass == float(value)


EXPLORER_CASES = {
    "mass bool": ("mass", True, ["mass", "[0.05, 1] kg", "got True"]),
    "mass nan": ("mass", math.nan, ["mass", "finite", "nan"]),
    "mass too heavy": ("mass", 2.0, ["mass", "[0.05, 1] kg", "got 2"]),
    "duration zero": ("duration", 0.0, ["duration", "[0.2, 2] s", "got 0"]),
    "duration string": ("duration", "0.4", ["duration", "[0.2, 2] s", "'0.4'"]),
    "unknown control": ("colour", 1.0, ["control", "one of", "'colour'"]),
}


@pytest.fixture(scope="module")
def panel():
    return explorer(methods=("solid", "fbc"))


@pytest.mark.parametrize("name", list(EXPLORER_CASES))
def test_the_explorer_refuses_a_bad_value_in_its_panel_and_keeps_the_old_one(panel, name):
    control, value, fragments = EXPLORER_CASES[name]
    before = dict(panel.values)
    assert panel.set(control, value) is False
    assert panel.values == before
    for fragment in fragments:
        assert fragment in panel.refusal, f"{fragment!r} not in {panel.refusal!r}"


SHIPPED = Path(el.__file__).parent / "data" / "dqn" / "agent"


def _without_seed(folder):
    config = json.loads((folder / "config.json").read_text())
    del config["seed"]
    (folder / "config.json").write_text(json.dumps(config))


def _zero_64_bytes(folder):
    data = bytearray((folder / "weights.npz").read_bytes())
    data[400:464] = bytes(64)
    (folder / "weights.npz").write_bytes(bytes(data))


CHECKPOINT_CASES = {
    "no config": (lambda folder: (folder / "config.json").unlink(), ["config.json", "does not exist"]),
    "no weights": (lambda folder: (folder / "weights.npz").unlink(), ["weights.npz", "does not exist"]),
    "config not JSON": (lambda folder: (folder / "config.json").write_text("{not json"), ["not valid JSON"]),
    "config without seed": (_without_seed, ["has no 'seed' key"]),
    "64 zeroed bytes in the weights": (_zero_64_bytes, ["do not match the sha256", "damaged or replaced"]),
}


@pytest.mark.parametrize("name", list(CHECKPOINT_CASES))
def test_a_damaged_checkpoint_is_refused(tmp_path, name):
    damage, fragments = CHECKPOINT_CASES[name]
    folder = tmp_path / "agent"
    shutil.copytree(SHIPPED, folder)
    damage(folder)
    with pytest.raises(ValueError) as info:
        checkpoint.load(folder)
    for fragment in fragments:
        assert fragment in str(info.value)


CLI_CASES = {
    "duration zero": (["residual", "--duration", "0"], ["--duration", "[1e-06, 1e+06]", "got 0.0"]),
    "duration tiny": (["residual", "--duration", "1e-9"], ["--duration", "[1e-06, 1e+06]", "got 1e-09"]),
    "duration huge": (["residual", "--duration", "1e300"], ["--duration", "got 1e+300"]),
    "design mass negative": (["residual", "--design-mass", "-1"], ["--design-mass", "> 0", "-1.0"]),
    "mass nan": (["residual", "--mass", "nan"], ["--mass", "finite", "nan"]),
    "stiffness zero": (["residual", "--stiffness", "0"], ["--stiffness", "> 0", "0.0"]),
    "window zero": (["residual", "--window", "0"], ["--window", "> 0", "0.0"]),
    "method unknown": (["residual", "--method", "nope"], ["--method", "one of", "'nope'"]),
    "agent missing": (["residual", "--method", "dqn", "--agent", "/nonexistent"], ["--agent", "does not exist"]),
    "compare seed negative": (["compare", "--seed", "-1", "--out", "{tmp}/out"], ["--seed", ">= 0", "-1"]),
    "compare out empty": (["compare", "--out", ""], ["--out", "must name a folder", "''"]),
    "compare runs zero": (["compare", "--runs", "0", "--out", "{tmp}/out"], ["--runs", ">= 1", "got 0"]),
    "compare method unknown": (["compare", "--methods", "solid,nope", "--out", "{tmp}/out"], ["--methods", "'nope'"]),
    "compare out exists": (["compare", "--out", "{tmp}"], ["--out", "must not exist yet", "--force"]),
    "train episodes zero": (["train", "--episodes", "0", "--out", "{tmp}/out"], ["--episodes", ">= 1", "got 0"]),
    "train method": (["train", "--method", "fbc", "--out", "{tmp}/out"], ["--method", "'dqn_markov'", "'fbc'"]),
    "train seed negative": (["train", "--seed", "-2", "--out", "{tmp}/out"], ["--seed", ">= 0", "-2"]),
    "train out in a missing folder": (["train", "--out", "{tmp}/no/such/out"], ["--out", "existing folder"]),
    "train out unwritable": (["train", "--out", "/proc/agent"], ["--out", "writable folder", "'/proc'"]),
}


@pytest.mark.parametrize("name", list(CLI_CASES))
def test_the_command_line_refuses_with_one_line_naming_the_option(tmp_path, capsys, name):
    argv, fragments = CLI_CASES[name]
    assert main([arg.replace("{tmp}", str(tmp_path)) for arg in argv]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and not captured.out, captured.err
    for fragment in fragments:
        assert fragment in lines[0], f"{fragment!r} not in {lines[0]!r}"
    assert not (tmp_path / "out").exists()  # refused before any work or any folder is made


def test_the_table_covers_at_least_sixty_cases_across_the_layers():
    assert len(CASES) + len(EXPLORER_CASES) + len(CHECKPOINT_CASES) + len(CLI_CASES) >= 60
