"""Beyond the paper: a load whose spring stiffens, m y'' = c s + c3 s^3 + d s' with s = u - y.

s = u - y is the spring's stretch, the course's deflection w = y - u with its
sign turned (the spring force is odd, so F(s) = -F(w)); the code's variable
``w`` below is this stretch.

The paper's conclusion asks how the methods fare on nonlinear models.  A
flat spring bent far enough stiffens; the cubic term c3 w^3 is the simplest
model of that.  Without damping y stays a flat output: the spring force must
equal m y'', so the deflection w solves c w + c3 w^3 = m y_ref'' (one real
root, since the force grows monotonically) and u = y_ref + w.  The load is
no longer linear, so this module integrates it numerically (DOP853, rtol
1e-10) instead of solving it in closed form.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .. import _validation as check
from ..model.load import ElasticLoad
from ..model.trajectory import Trajectory
from ..model.scenario import PAPER

__all__ = ["StiffeningLoad", "InverseSpringProfile", "simulate_stiffening", "residual_stiffening"]


@dataclass(frozen=True)
class StiffeningLoad:
    """The elastic load with a cubic stiffening term.

    Parameters
    ----------
    linear : ElasticLoad
        Mass m (kg), linear stiffness c (N/m) and damping d (N s/m).
    cubic : float
        Cubic stiffness c3 in N/m^3, >= 0 (0: the paper's linear load).

    Examples
    --------
    >>> spring = StiffeningLoad(ElasticLoad(), cubic=2e6)
    >>> round(float(spring.spring_force(0.01)), 9)   # N at 10 mm: 7.02 linear + 2 cubic
    9.02
    """

    linear: ElasticLoad = ElasticLoad()
    cubic: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "cubic", check.non_negative("cubic", self.cubic, "N/m^3"))

    def spring_force(self, w):
        """c w + c3 w^3 in N for a stretch w = u - y in m (the course's deflection with its sign turned)."""
        w = w if isinstance(w, float) else np.asarray(w, dtype=float)
        return self.linear.stiffness * w + self.cubic * w**3

    def deflection_for_force(self, force):
        """The deflection w (m) whose spring force is ``force`` (N): Newton from the linear guess.

        A float gives a float (no array overhead: an ODE right-hand side calls it at every step).
        """
        force = force if isinstance(force, float) else np.asarray(force, dtype=float)
        w = force / self.linear.stiffness
        for _ in range(60):
            step = (self.spring_force(w) - force) / (self.linear.stiffness + 3.0 * self.cubic * w**2)
            w = w - step
            if np.all(abs(step) <= 1e-15 * (1.0 + abs(w))):
                break
        return w


class InverseSpringProfile:
    """TCP profile of nonlinear FBC: u = y_ref + w with c w + c3 w^3 = m y_ref'' (damping neglected).

    Callable like a :class:`~elastolab.model.trajectory.Trajectory`: ``u(t)`` and
    ``u(t, derivative=1)`` (u' = y_ref' + m y_ref''' / (c + 3 c3 w^2)).
    """

    def __init__(self, reference: Trajectory, load: StiffeningLoad):
        self.reference, self.load, self.name = reference, load, "fbc_stiffening"
        self.duration = reference.duration

    def __call__(self, t, derivative: int = 0):
        m = self.load.linear.mass
        w = self.load.deflection_for_force(m * self.reference(t, 2))
        if derivative == 0:
            return self.reference(t) + w
        if derivative == 1:
            stiffness = self.load.linear.stiffness + 3.0 * self.load.cubic * w**2
            return self.reference(t, 1) + m * self.reference(t, 3) / stiffness
        raise ValueError(f"derivative must be 0 or 1; got {derivative!r}")

    def scalar_evaluator(self, order: int = 1):
        """t (a float) -> (u(t), u'(t)), as :meth:`Trajectory.scalar_evaluator
        <elastolab.model.trajectory.Trajectory.scalar_evaluator>` (``order`` 0 or 1)."""
        if check.integer_at_least("order", order, 0) > 1:
            raise ValueError(f"order must be 0 or 1; got {order!r}")
        reference = self.reference.scalar_evaluator(3)
        m, c, c3 = self.load.linear.mass, self.load.linear.stiffness, self.load.cubic

        def evaluate(t: float) -> tuple:
            position, rate, acceleration, jerk = reference(t)
            w = self.load.deflection_for_force(m * acceleration)
            return (position + w, rate + m * jerk / (c + 3.0 * c3 * w * w))[:order + 1]

        return evaluate


def simulate_stiffening(u, plant: StiffeningLoad, t):
    """Object position, velocity and acceleration (m, m/s, m/s^2) under TCP profile ``u``.

    ``u`` is a Trajectory or an InverseSpringProfile: callable as ``u(t, derivative)``
    for derivatives 0 and 1, with a ``duration`` and a ``scalar_evaluator`` (the
    right-hand side reads u and u' at one time per call); the object starts at
    rest at u(0).
    """
    t = np.asarray(t, dtype=float)
    m, d = plant.linear.mass, plant.linear.damping
    if not hasattr(u, "scalar_evaluator"):
        raise ValueError(f"u must be a Trajectory or an InverseSpringProfile; got {type(u).__name__}")
    tcp = u.scalar_evaluator(1)

    def rhs(time, x):
        position, rate = tcp(float(time))
        w, w_dot = position - float(x[0]), rate - float(x[1])
        return [x[1], (plant.spring_force(w) + d * w_dot) / m]

    period = 2.0 * np.pi / plant.linear.natural_frequency
    sol = solve_ivp(rhs, (t[0], t[-1]), [float(u(t[0])), 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-13, t_eval=t, max_step=period / 10)
    y, y_dot = sol.y
    acceleration = (plant.spring_force(u(t) - y) + d * (u(t, 1) - y_dot)) / m
    return y, y_dot, acceleration


def residual_stiffening(u, plant: StiffeningLoad, window: float = PAPER.window, step: float = 1e-4) -> float:
    """max |y''| over [T, T + window] on a ``step`` grid (numerical: the load is nonlinear), m/s^2."""
    window = check.positive("window", window, "s")
    t = np.arange(0.0, u.duration + window + 0.5 * step, step)
    _, _, acceleration = simulate_stiffening(u, plant, t)
    return float(np.max(np.abs(acceleration[t >= u.duration])))
