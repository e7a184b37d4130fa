"""Exercises of chapter 3, Double DQN.

Three numeric exercises (3.1-3.3) and an implementation exercise (3.4):
:func:`check_double_dqn_target` runs a test on the learner's n-step Double
DQN target and says what is wrong, or nothing while it is unimplemented.

Examples
--------
>>> def my_target(rewards, gamma, q_online, q_target, terminal):
...     raise NotImplementedError
>>> check_double_dqn_target(my_target) is None       # not written yet: no verdict
True
"""

from __future__ import annotations

import numpy as np

from ..designs.dqn.overestimation import overestimation
from ..evaluation.metrics import reduction
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .exercises import Exercise, Feedback
from .shared import LOAD, residual_for

__all__ = ["EXERCISES", "check_double_dqn_target", "reference_n_step_target",
           "largest_ideal_correction_mm"]


def largest_ideal_correction_mm(duration: float = 0.4) -> float:
    """max |a*(t)| in mm of a* = (d/c) y_ref' + (m/c) y_ref'' over the paper's move in ``duration`` s.

    a* is FBC damping's correction u - y_ref (chapter 2), computed here from the design.
    """
    from ..designs.registry import design

    reference = rest_to_rest(PAPER.distance, duration)
    u = design("fbc_damping", reference, LOAD)
    t = np.linspace(0.0, duration, 4001)
    return float(1e3 * np.abs(u(t) - reference(t)).max())


EXERCISES = (
    Exercise("3.1", "the mean overestimation of max over 11 noisy zero-valued actions (noise 1)", "1",
             solve=lambda: overestimation(actions=11, noise=1.0)[0], rtol=0.03,
             hint="the expected maximum of 11 independent standard normal numbers; "
                  "draw many sets of 11 with numpy and average their max."),
    Exercise("3.2", "the shipped agent's smoothed reduction for T = 0.6 s (as a fraction)", "1",
             solve=lambda: reduction(residual_for("dqn", 0.6), residual_for("solid", 0.6)),
             rtol=0.01, atol=0.005,
             hint="u = design('dqn', rest_to_rest(0.55, 0.6), TESTBED); compare its residual "
                  "with the solid move's using reduction()."),
    Exercise("3.3", "the largest |a*| over the 0.4 s move", "mm",
             solve=largest_ideal_correction_mm, rtol=0.01,
             hint="a* = (d/c) y_ref' + (m/c) y_ref''; the (m/c) y_ref'' term dominates: "
                  "m/c times the reference's peak acceleration."),
)


def reference_n_step_target(rewards, gamma, q_online, q_target, terminal):
    """The n-step Double DQN target, in numpy (what :func:`check_double_dqn_target` compares with).

    U = sum_i gamma^i R_{t+i+1} + (1 - terminal) gamma^n Q(S_{t+n}, argmax_a Q(S_{t+n}, a; theta); theta^-)

    ``rewards`` (batch, n); ``q_online``, ``q_target`` (batch, actions): Q(S_{t+n}, .) of the
    online and the target network; ``terminal`` (batch,): the episode ended before S_{t+n}.
    """
    rewards = np.asarray(rewards, dtype=float)
    q_online, q_target = np.asarray(q_online, dtype=float), np.asarray(q_target, dtype=float)
    n = rewards.shape[1]
    discounted = rewards @ gamma ** np.arange(n)
    best = q_online.argmax(axis=1)
    bootstrap = q_target[np.arange(len(best)), best]
    return discounted + np.where(np.asarray(terminal, bool), 0.0, gamma**n * bootstrap)


def _toy_batch(seed: int = 3, batch: int = 64, n: int = 3, actions: int = 101):
    rng = np.random.default_rng(seed)
    rewards = -rng.random((batch, n))
    q_online = rng.standard_normal((batch, actions))
    q_target = rng.standard_normal((batch, actions))
    terminal = rng.random(batch) < 0.25
    return rewards, q_online, q_target, terminal


def check_double_dqn_target(target_function, gamma: float = 0.8):
    """Run a test on the learner's n-step Double DQN target (exercise 3.4).

    ``target_function(rewards, gamma, q_online, q_target, terminal)`` gets torch tensors
    (``rewards`` (batch, n), ``q_online`` and ``q_target`` (batch, 101), ``terminal`` (batch,)
    bool) and returns the targets (batch,), a tensor or an array.  The batch is random, with
    episodes that ended (``terminal``) and with the online and target networks disagreeing on
    the best action, so eq. (5) and eq. (6) differ.

    Returns
    -------
    Feedback or None
        None while the function raises NotImplementedError or returns None (no verdict in the
        static book); else whether it matches, with the likely slip named.
    """
    import torch

    rewards, q_online, q_target, terminal = _toy_batch()
    tensors = [torch.as_tensor(x) for x in (rewards, q_online, q_target, terminal)]
    try:
        answer = target_function(tensors[0], gamma, tensors[1], tensors[2], tensors[3])
    except NotImplementedError:
        return None
    if answer is None:
        return None
    if isinstance(answer, torch.Tensor):
        answer = answer.detach().numpy()
    answer = np.asarray(answer, dtype=float)
    expected = reference_n_step_target(rewards, gamma, q_online, q_target, terminal)
    if answer.shape != expected.shape:
        return Feedback("3.4", False, f"Not quite: the targets must have shape {expected.shape} "
                                      f"(one per transition); got {answer.shape}.")
    if np.allclose(answer, expected, rtol=1e-5, atol=1e-6):
        return Feedback("3.4", True, f"Right: your targets match eq. (6) with {rewards.shape[1]}-step "
                                     f"returns on all {len(expected)} transitions of the test batch.")
    n = rewards.shape[1]
    slips = (
        (reference_n_step_target(rewards, gamma, q_target, q_target, terminal),
         "you let the target network pick its own best action: that is eq. (5) with theta^-, "
         "the max that overestimates. Pick with q_online, value with q_target."),
        (reference_n_step_target(rewards, gamma, q_online, q_online, terminal),
         "you valued the action with the online network: pick with q_online, value with q_target."),
        (reference_n_step_target(rewards, gamma, q_online, q_target, np.zeros_like(terminal)),
         "you bootstrap past the end of an episode: where terminal is True there is no S_{t+n}."),
        (rewards.sum(axis=1) + np.where(terminal, 0.0, gamma**n * q_target[
            np.arange(len(terminal)), q_online.argmax(axis=1)]),
         "the rewards are not discounted: R_{t+i+1} carries gamma^i."),
        (rewards @ gamma ** np.arange(n) + np.where(terminal, 0.0, gamma * q_target[
            np.arange(len(terminal)), q_online.argmax(axis=1)]),
         "the bootstrap term of an n-step return carries gamma^n, not gamma."),
    )
    for candidate, slip in slips:
        if np.allclose(answer, candidate, rtol=1e-5, atol=1e-6):
            return Feedback("3.4", False, "Not quite: " + slip)
    wrong = int(np.sum(~np.isclose(answer, expected, rtol=1e-5, atol=1e-6)))
    return Feedback("3.4", False, f"Not quite: {wrong} of {len(expected)} targets differ from "
                                  f"eq. (6) (largest difference {np.abs(answer - expected).max():.3g}).")
