"""Exact step-by-step model of the corrected motion p(t) = y_ref(t) + a_k (paper eq. 16).

Eq. (7) is linear, so the object's motion under p is the response to the
reference y_ref (computed once, exactly, with :class:`~elastolab.ExactSolution`)
plus the response to the piecewise-constant correction a_k.  In the canonical
state x = (y_f, y_f') of eqs. (8)-(9) a constant input over a control step h
is integrated exactly by the zero-order hold

    dx_{k+1} = Phi dx_k + Gamma a_k,   Phi = exp(A h),   Gamma = int_0^h exp(A s) ds B,

and the output deviations are dy = (c/m) dy_f + (d/m) dy_f' and
dy' = -(d/m)(c/m) dy_f + (c/m - (d/m)^2) dy_f' + (d/m) a: the velocity has a
direct feed-through (the d u' term of eq. 7), so y' jumps by (d/m) Delta a
where the correction jumps.  Observations use the value just before the new
action is applied (the left limit).
"""

from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np
from scipy.linalg import expm

from ... import _validation as check
from ...model.load import ElasticLoad
from ...model.simulator import ExactSolution
from ...model.trajectory import Trajectory

__all__ = ["ACTIONS", "ACTION_LIMIT", "action_grid", "CorrectionDynamics", "shared_dynamics"]

ACTION_LIMIT = 0.03
"""The largest correction |a| in m (paper sec. 3.2)."""


def action_grid(count: int = 101) -> np.ndarray:
    """``count`` equally spaced corrections a in m from -ACTION_LIMIT to ACTION_LIMIT.

    ``count`` is odd (a = 0, no correction, is one of them) and >= 3; the paper's grid is
    101 actions 0.6 mm apart (:data:`ACTIONS`).

    Examples
    --------
    >>> grid = action_grid(401)
    >>> grid.size, round(1e3 * float(grid[1] - grid[0]), 3), float(grid[200])
    (401, 0.15, 0.0)
    """
    count = check.integer_at_least("actions", count, 3)
    if count % 2 != 1:
        raise ValueError(f"actions must be an odd integer >= 3 (a = 0 among them); got {count!r}")
    return np.linspace(-ACTION_LIMIT, ACTION_LIMIT, count)


ACTIONS = action_grid(101)
"""The 101 equally spaced position corrections a in m (paper sec. 3.2)."""


class CorrectionDynamics:
    """The exact discrete-time model of one reference, load and control step.

    Parameters
    ----------
    reference : Trajectory
        The rest-to-rest reference y_ref(t); its duration T must be a
        multiple of ``control_step``.
    load : ElasticLoad
        The load simulated (the design load when the agent designs a profile).
    control_step : float
        Time h in s that each action is held, > 0.
    settling_time : float
        Length in s of the window after T in which the TCP holds the goal;
        a multiple of ``control_step``, >= 0.

    Attributes
    ----------
    steps : int
        Number of decisions K = T / h.
    settling_steps : int
        Number of samples S = settling_time / h after T.
    base_error : ndarray, shape (K + S + 1, 2)
        (y_ref - y, y_ref' - y') of the uncorrected reference at t_k = k h.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> model = CorrectionDynamics(rest_to_rest(0.55, 0.4), ElasticLoad(), 0.01, 0.2)
    >>> model.steps, model.settling_steps
    (40, 20)
    """

    def __init__(self, reference: Trajectory, load: ElasticLoad, control_step: float,
                 settling_time: float):
        if not isinstance(reference, Trajectory):
            raise ValueError(f"reference must be a Trajectory; got {type(reference).__name__}")
        if not isinstance(load, ElasticLoad):
            raise ValueError(f"load must be an ElasticLoad; got {type(load).__name__}")
        h = check.positive("control_step", control_step, "s")
        settling_time = check.non_negative("settling_time", settling_time, "s")
        self.steps = _multiple("duration", reference.duration - reference.start_time, h)
        self.settling_steps = _multiple("settling_time", settling_time, h)
        if self.steps < 1:
            raise ValueError(f"control_step must be <= the motion time; got {h!r} s")
        self.reference, self.load, self.control_step = reference, load, h
        self.times = reference.start_time + h * np.arange(self.steps + self.settling_steps + 1)

        a0, a1 = load.stiffness / load.mass, load.damping / load.mass
        self.feedthrough = a1
        a = np.array([[0.0, 1.0], [-a0, -a1]])
        augmented = np.zeros((3, 3))
        augmented[:2, :2], augmented[1, 2] = a, 1.0
        transition = expm(augmented * h)
        self.phi, self.gamma = transition[:2, :2], transition[:2, 2]
        self.output = np.array([[a0, a1], [-a1 * a0, a0 - a1 * a1]])  # (dy, dy') from dx
        # The same two maps on the stacked state z = (dx, a), N rows of 3 (one matmul a step):
        self.state_transition = np.vstack([self.phi.T, self.gamma])  # dx_{k+1} = z_k @ this
        self.state_output = np.vstack([self.output.T, [0.0, a1]])     # (dy, dy') = z @ this
        # One step of both at once: z_k @ step_map = (dx_{k+1}, output of z_{k+1} = (dx_{k+1}, a_k)).
        next_state = np.hstack([self.state_transition, [[0.0], [0.0], [1.0]]])  # a_k still held
        self.step_map = np.hstack([self.state_transition, next_state @ self.state_output])
        # Output of the free deviation j = 1..S steps after T (the TCP holds the goal).
        powers = [np.linalg.matrix_power(self.phi, j) for j in range(1, self.settling_steps + 1)]
        self.settling_output = np.array([self.output @ p for p in powers]).reshape(-1, 2, 2)

        response = ExactSolution(reference, load)(self.times)
        self.base_error = np.stack(
            [reference(self.times) - response.position,
             reference(self.times, 1) - response.velocity], axis=-1)
        for array in (self.times, self.phi, self.gamma, self.output, self.state_transition,
                      self.state_output, self.step_map, self.settling_output, self.base_error):
            array.setflags(write=False)  # shared between environments (shared_dynamics)

    def error(self, k: int, state: np.ndarray) -> np.ndarray:
        """(e, e') in (m, m/s) at t_k for states z = (dx, a) (N, 3), a applied."""
        return self.base_error[k] - state @ self.state_output

    def step(self, k: int, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """dx_{k+1} (N, 2) and (e, e') at t_{k+1} (N, 2) from states z_k = (dx_k, a_k) (N, 3):
        one control step with a_k held, then :meth:`error` (a_k still held), in one product."""
        ahead = state @ self.step_map
        return ahead[:, :2], self.base_error[k + 1] - ahead[:, 2:]

    def settling_error(self, deviation: np.ndarray) -> np.ndarray:
        """(e, e') at T + j h, j = 1..S, with the TCP at the goal: shape (N, S, 2)."""
        k = self.steps
        free = np.einsum("sij,nj->nsi", self.settling_output, deviation)
        return self.base_error[None, k + 1:] - free


def _multiple(name: str, value: float, step: float) -> int:
    count = value / step
    if not math.isclose(count, round(count), rel_tol=0.0, abs_tol=1e-6):
        raise ValueError(
            f"{name} must be a multiple of control_step = {step:g} s; got {value:g} s"
        )
    return int(round(count))


_SHARED: OrderedDict = OrderedDict()
_SHARED_SIZE = 8


def shared_dynamics(reference: Trajectory, load: ElasticLoad, control_step: float,
                    settling_time: float) -> CorrectionDynamics:
    """``CorrectionDynamics(...)``, built once for the last few (reference, load, step, window).

    Both agents designing the same move (an explorer's motion-time change) then share
    one exact response of the reference.  The model is never changed after it is built.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> a = shared_dynamics(rest_to_rest(0.55, 0.4), ElasticLoad(), 0.01, 0.2)
    >>> a is shared_dynamics(rest_to_rest(0.55, 0.4), ElasticLoad(), 0.01, 0.2)
    True
    """
    if not isinstance(reference, Trajectory) or not isinstance(load, ElasticLoad):
        return CorrectionDynamics(reference, load, control_step, settling_time)  # its refusal
    key = (reference.breakpoints.tobytes(), reference.coefficients.shape,
           reference.coefficients.tobytes(), load, control_step, settling_time)
    if key in _SHARED:
        _SHARED.move_to_end(key)
        return _SHARED[key]
    model = _SHARED[key] = CorrectionDynamics(reference, load, control_step, settling_time)
    if len(_SHARED) > _SHARED_SIZE:
        _SHARED.popitem(last=False)
    return model
