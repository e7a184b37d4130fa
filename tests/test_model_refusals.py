"""Bad input to the model layer: one ValueError naming the parameter, the allowed range and the value.

Each case is (call, fragments): the message must contain every fragment.
"""

import math

import numpy as np
import pytest

import elastolab as el
from elastolab.model.simulator import ExactSolution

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
