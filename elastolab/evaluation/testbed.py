"""A virtual testbed: what the paper's delta robot adds to the ideal model (paper Fig. 2).

The paper measured on a delta robot (Codian D4-1100) with a flat spring and
mass at the TCP, sensor I (accelerometer) on the TCP and sensor II on the
mass.  The course has no robot, so it simulates one.  On top of the ideal
plant of eq. (7) the testbed adds, each switchable and with an *assumed*
value (none of them is given in the paper):

servo tracking (``servo_frequency``, ``servo_damping_ratio``)
    The TCP follows the commanded u_c(t) through a well-damped second-order
    lag, u_a'' = w_s^2 (u_c - u_a) - 2 zeta_s w_s u_a', w_s = 2 pi 30 Hz,
    zeta_s = 0.7; ``servo_frequency=None`` gives perfect tracking.
sensors (``sample_rate``, ``noise_tcp``, ``noise_object``)
    Both accelerometers are sampled at 1 kHz with white Gaussian noise of
    0.05 m/s^2 standard deviation (about 5 mg, a MEMS sensor over its bandwidth).
run-to-run scatter (``stiffness_scatter``, ``damping_scatter``, ``start_scatter``)
    Every run draws the spring's stiffness and damping with 2 % and 10 %
    relative standard deviation around the identified values (clamping,
    temperature), and the motion start with 1 ms standard deviation against
    the recording's time base (trigger jitter): the evaluation cuts area II
    at the commanded arrival, as the measurement did.

Simulation is exact: servo and load form one linear system driven by a
piecewise-polynomial command, solved per piece in closed form (a polynomial
particular solution plus the modal free response), then sampled.  With every
effect switched off the sampled signals equal :class:`~elastolab.ExactSolution`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import _validation as check
from ..model.load import TESTBED, ElasticLoad
from ..model.polynomials import derivative_coefficients, horner
from ..model.trajectory import Trajectory
from ..model.scenario import PAPER

__all__ = ["Testbed", "Measurement", "FreeOscillation", "EFFECTS", "IDEAL", "VIRTUAL_TESTBED",
           "servo_step_response"]


@dataclass(frozen=True)
class Measurement:
    """One recorded run: sampled sensors and the true motion behind them.

    Attributes
    ----------
    t : ndarray
        Sample times in s (the recording starts at 0).
    sensor_tcp, sensor_object : ndarray
        What sensors I (TCP) and II (object) read, in m/s^2, noise included.
    tcp_acceleration, object_acceleration : ndarray
        The same accelerations without sensor noise, in m/s^2.
    tcp_position, object_position : ndarray
        Actual TCP position u_a and object position y, in m.
    start : float
        When the motion really started, in s (pre-trigger plus jitter).
    arrival : float
        Commanded arrival (pre-trigger + T) in s: where area II begins.
    load : ElasticLoad
        The load of this run, scatter included.
    window : float
        Length of area II in s.
    """

    t: np.ndarray
    sensor_tcp: np.ndarray
    sensor_object: np.ndarray
    tcp_acceleration: np.ndarray
    object_acceleration: np.ndarray
    tcp_position: np.ndarray
    object_position: np.ndarray
    start: float
    arrival: float
    load: ElasticLoad
    window: float

    @property
    def area_ii(self) -> np.ndarray:
        """Mask of the samples after arrival, t in [arrival, arrival + window]."""
        return (self.t >= self.arrival - 1e-12) & (self.t <= self.arrival + self.window + 1e-12)

    @property
    def residual(self) -> float:
        """The paper's figure of merit as measured: max |sensor II| in area II, in m/s^2."""
        return float(np.max(np.abs(self.sensor_object[self.area_ii])))


@dataclass(frozen=True)
class FreeOscillation:
    """A free-oscillation record (paper sec. 4.1): TCP held, object deflected and released.

    Attributes
    ----------
    t : ndarray
        Sample times in s; the release is at t = 0.
    acceleration : ndarray
        Sensor II in m/s^2, noise included.
    true_acceleration : ndarray
        The same without noise.
    mass : float
        The weighed mass in kg (exact).
    deflection : float
        Initial deflection y(0) - u in m.
    load : ElasticLoad
        The load of this run, run-to-run scatter included: what identification should find.
    """

    t: np.ndarray
    acceleration: np.ndarray
    true_acceleration: np.ndarray
    mass: float
    deflection: float
    load: ElasticLoad


def _free_acceleration(load: ElasticLoad, deflection: float, t: np.ndarray) -> np.ndarray:
    """y'' of the free oscillator released at rest from y = ``deflection`` (u = 0), closed form.

    y = y0 exp(-sigma t) (cos w_d t + sigma / w_d sin w_d t), so
    y'' = -(c/m) y - (d/m) y' = -y0 (w^2 / w_d) exp(-sigma t) (w_d cos w_d t - sigma sin w_d t)
    with y' = -y0 (w^2 / w_d) exp(-sigma t) sin w_d t.
    """
    sigma = 0.5 * load.damping / load.mass
    w2 = load.stiffness / load.mass
    wd = math.sqrt(w2 - sigma * sigma)
    decay = np.exp(-sigma * t)
    return -deflection * (w2 / wd) * decay * (wd * np.cos(wd * t) - sigma * np.sin(wd * t))


def _linear_system(load: ElasticLoad, servo_frequency, servo_damping_ratio):
    """(A, B, C, D) of servo + load with command u_c as input.

    Outputs (rows of C and D): actual TCP position, TCP acceleration
    (sensor I), object position, object acceleration (sensor II).  The
    outputs are C x + D @ (u_c, u_c', u_c'').  The load is written in the
    canonical form of eq. (8): y_f'' = v - (d/m) y_f' - (c/m) y_f with v the
    actual TCP position, y = (c/m) y_f + (d/m) y_f'.
    """
    a0, a1 = load.stiffness / load.mass, load.damping / load.mass
    A_load = np.array([[0.0, 1.0], [-a0, -a1]])
    B_load = np.array([0.0, 1.0])
    # object outputs as (coefficients on (y_f, y_f'), on v, on v')
    y_row = np.array([a0, a1])
    ddyf = (np.array([-a0, -a1]), 1.0, 0.0)  # y_f'' = v - a1 y_f' - a0 y_f
    dddyf = (-a1 * ddyf[0] + np.array([0.0, -a0]), -a1 * ddyf[1], 1.0)  # y_f''' = v' - a1 y_f'' - a0 y_f'
    yddot = tuple(a0 * p + a1 * q for p, q in zip(ddyf, dddyf))
    if servo_frequency is None:  # perfect tracking: v = u_c
        A, B = A_load, B_load
        C = np.array([[0.0, 0.0], [0.0, 0.0], y_row, yddot[0]])
        D = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [yddot[1], yddot[2], 0.0]])
        return A, B, C, D
    w = 2.0 * math.pi * servo_frequency
    A = np.zeros((4, 4))  # state (u_a, u_a', y_f, y_f')
    A[0, 1] = 1.0
    A[1, :2] = [-w * w, -2.0 * servo_damping_ratio * w]
    A[2:, 2:] = A_load
    A[3, 0] = 1.0  # v = u_a drives the load
    B = np.array([0.0, w * w, 0.0, 0.0])
    C = np.zeros((4, 4))
    C[0, 0] = 1.0
    C[1, :2] = A[1, :2]
    C[2, 2:] = y_row
    C[3, 2:] = yddot[0]
    C[3, :2] = [yddot[1], yddot[2]]
    D = np.zeros((4, 3))
    D[1, 0] = w * w
    return A, B, C, D


def _pieces(u: Trajectory, start: float):
    """(start time, length, coefficients) of each constant or polynomial piece of u shifted to ``start``.

    The last piece holds the goal from the arrival on and never ends: its
    length (1 s) only normalises its local time, samples beyond it are valid.
    """
    b = u.breakpoints + start
    pieces = [(0.0, b[0], np.array([u.start]))] if b[0] > 0.0 else []
    pieces += [(b[k], b[k + 1] - b[k], u.coefficients[k]) for k in range(len(b) - 1)]
    pieces.append((b[-1], 1.0, np.array([u.goal])))
    return pieces


def _solve(A, B, C, D, u: Trajectory, start: float, t: np.ndarray) -> np.ndarray:
    """Outputs C x + D (u_c, u_c', u_c'') at sorted times ``t`` for u_c = u shifted by ``start``.

    On a piece of length h in normalised time s the state obeys
    dx/ds = hA x + hB U(s).  Its solution is a polynomial P(s) (found by
    back-substitution, A is invertible) plus V exp(h Lambda s) V^-1 (x_k - P(0)).
    """
    eigenvalues, V = np.linalg.eig(A)
    if np.linalg.cond(V) > 1e8:
        raise ValueError(
            "the servo and load poles (nearly) coincide, e.g. a critically damped load; "
            f"poles {np.round(eigenvalues, 3).tolist()}"
        )
    V_inv = np.linalg.inv(V)
    x = -np.linalg.solve(A, B) * u.start  # at rest in equilibrium with u_c = start
    pieces = _pieces(u, start)
    # Every sample (t >= 0, the first piece starts at or before 0) belongs to exactly one
    # piece, the last one starting at or before it (right-continuous, as Trajectory): no end
    # test in floating point can drop a sample.
    owner = np.clip(np.searchsorted([p[0] for p in pieces], t, side="right") - 1, 0, len(pieces) - 1)
    out = np.empty((C.shape[0], t.size))
    for index, (t0, h, g) in enumerate(pieces):
        n = g.size - 1
        P = np.zeros((n + 1, A.shape[0]))
        for k in range(n, -1, -1):  # (k+1) P_{k+1} = hA P_k + hB g_k
            rhs = ((k + 1) * P[k + 1] if k < n else 0.0) - h * B * g[k]
            P[k] = np.linalg.solve(h * A, rhs)
        sel = owner == index
        s = np.append((t[sel] - t0) / h, 1.0)  # the samples, then the piece's end
        modes = np.exp(np.outer(h * eigenvalues, s)) * (V_inv @ (x - P[0]))[:, None]
        states = np.real(V @ modes) + horner(P.T[:, None, :], s[None, :])
        inputs = np.stack(
            [np.broadcast_to(horner(derivative_coefficients(g, j), s) / h**j, s.shape) for j in range(3)]
        )
        out[:, sel] = (C @ states + D @ inputs)[:, :-1]
        x = states[:, -1]
    return out


def servo_step_response(t, frequency: float = 30.0, damping_ratio: float = 0.7) -> np.ndarray:
    """Closed-form unit step response of the servo lag (an oracle for the tests).

    1 - exp(-zeta w t) (cos(w_d t) + zeta / sqrt(1 - zeta^2) sin(w_d t)),
    w = 2 pi ``frequency``, w_d = w sqrt(1 - zeta^2), for 0 < zeta < 1.
    """
    frequency = check.positive("frequency", frequency, "Hz")
    zeta = check.positive("damping_ratio", damping_ratio)
    if zeta >= 1.0:
        raise ValueError(f"damping_ratio must be in (0, 1) for this formula; got {zeta}")
    t = np.asarray(t, dtype=float)
    w = 2.0 * math.pi * frequency
    wd = w * math.sqrt(1.0 - zeta * zeta)
    decay = np.exp(-zeta * w * t)
    return np.where(t < 0, 0.0, 1.0 - decay * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t)))


EFFECTS = {
    "servo_frequency": ("Hz", "servo tracking lag: natural frequency", "delta robot, PLC and servo inverters"),
    "servo_damping_ratio": ("1", "servo tracking lag: damping ratio", "delta robot, PLC and servo inverters"),
    "sample_rate": ("Hz", "accelerometer sampling rate", "sensors I and II"),
    "noise_tcp": ("m/s²", "sensor I noise, standard deviation", "sensor I on the TCP"),
    "noise_object": ("m/s²", "sensor II noise, standard deviation", "sensor II on the mass"),
    "stiffness_scatter": ("1", "run-to-run stiffness, relative standard deviation", "flat spring"),
    "damping_scatter": ("1", "run-to-run damping, relative standard deviation", "flat spring"),
    "start_scatter": ("s", "start of the motion against the time base, standard deviation", "trigger"),
}
"""Unit, meaning and Fig. 2 element of every switchable effect of :class:`Testbed`."""


MAX_SAMPLES = 10_000_000
"""Largest number of samples one free-oscillation record may hold."""


@dataclass(frozen=True)
class Testbed:
    """The simulated robot testbed; every effect is a field (0 or None switches it off).

    Parameters
    ----------
    servo_frequency : float or None
        Natural frequency of the TCP's tracking lag in Hz (assumed 30); None: perfect tracking.
    servo_damping_ratio : float
        Damping ratio of the tracking lag (assumed 0.7, well damped).
    sample_rate : float
        Accelerometer sampling rate in Hz (assumed 1000).
    noise_tcp, noise_object : float
        Standard deviation of the white noise of sensor I and sensor II in m/s^2 (assumed 0.05).
    stiffness_scatter, damping_scatter : float
        Relative standard deviation of the run-to-run stiffness and damping (assumed 0.02, 0.10).
    start_scatter : float
        Standard deviation of the motion start against the time base in s (assumed 0.001).
    pre_trigger : float
        Recording time before the commanded start in s (0.05).
    window : float
        Length of area II (after arrival) in s (1.0, as :func:`~elastolab.residual_acceleration`).

    Examples
    --------
    >>> from elastolab import design, rest_to_rest
    >>> u = design("solid", rest_to_rest(0.55, 0.4), TESTBED)
    >>> run = VIRTUAL_TESTBED.run(u, TESTBED, seed=1)
    >>> 11.0 < run.residual < 15.0
    True
    >>> round(IDEAL.run(u, TESTBED).residual, 2)
    12.94
    """

    __test__ = False  # not a pytest test class, despite its name

    servo_frequency: float | None = 30.0
    servo_damping_ratio: float = 0.7
    sample_rate: float = 1000.0
    noise_tcp: float = 0.05
    noise_object: float = 0.05
    stiffness_scatter: float = 0.02
    damping_scatter: float = 0.10
    start_scatter: float = 0.001
    pre_trigger: float = 0.05
    window: float = PAPER.window

    def __post_init__(self):
        if self.servo_frequency is not None:
            check.positive("servo_frequency", self.servo_frequency, "Hz")
        check.positive("servo_damping_ratio", self.servo_damping_ratio)
        check.positive("sample_rate", self.sample_rate, "Hz")
        for name in ("noise_tcp", "noise_object", "stiffness_scatter", "damping_scatter",
                     "start_scatter", "pre_trigger"):
            check.non_negative(name, getattr(self, name))
        check.positive("window", self.window, "s")
        if self.stiffness_scatter >= 0.2:
            raise ValueError(f"stiffness_scatter must be < 0.2 (relative); got {self.stiffness_scatter}")

    def replace(self, **changes) -> "Testbed":
        """A copy with some effects changed, e.g. ``VIRTUAL_TESTBED.replace(noise_object=0)``."""
        return dataclasses.replace(self, **changes)

    def run_load(self, plant: ElasticLoad, rng) -> ElasticLoad:
        """The plant of one run: stiffness and damping drawn around ``plant``'s."""
        stiffness = plant.stiffness * (1.0 + self.stiffness_scatter * rng.standard_normal())
        damping = plant.damping * max(0.0, 1.0 + self.damping_scatter * rng.standard_normal())
        return ElasticLoad(plant.mass, stiffness, damping)

    def run(self, u: Trajectory, plant: ElasticLoad = TESTBED, seed=0) -> Measurement:
        """Record one run of TCP command ``u`` carrying ``plant``.

        Parameters
        ----------
        u : Trajectory
            The commanded TCP trajectory (starting at t = 0; the testbed
            shifts it by the pre-trigger and the start jitter).
        plant : ElasticLoad
            The nominal load on the spring (before run-to-run scatter).
        seed : int or sequence of int
            Seed of this run's scatter and noise (``numpy.random.default_rng``).
        """
        if not isinstance(u, Trajectory):
            raise ValueError(f"u must be a Trajectory; got {type(u).__name__}")
        if not isinstance(plant, ElasticLoad):
            raise ValueError(f"plant must be an ElasticLoad; got {type(plant).__name__}")
        rng = np.random.default_rng(seed)
        load = self.run_load(plant, rng)
        jitter = self.start_scatter * rng.standard_normal()
        start = max(0.0, self.pre_trigger + jitter)
        arrival = self.pre_trigger + u.duration
        n = int(math.floor((arrival + self.window) * self.sample_rate + 1e-9)) + 1
        t = np.arange(n) / self.sample_rate
        A, B, C, D = _linear_system(load, self.servo_frequency, self.servo_damping_ratio)
        tcp_position, tcp_acc, position, acc = _solve(A, B, C, D, u, start, t)
        return Measurement(
            t=t,
            sensor_tcp=tcp_acc + self.noise_tcp * rng.standard_normal(n),
            sensor_object=acc + self.noise_object * rng.standard_normal(n),
            tcp_acceleration=tcp_acc,
            object_acceleration=acc,
            tcp_position=tcp_position,
            object_position=position,
            start=start,
            arrival=arrival,
            load=load,
            window=self.window,
        )


    def free_oscillation(self, plant: ElasticLoad = TESTBED, deflection: float = 0.01,
                          duration: float = 3.0, seed=0) -> FreeOscillation:
        """Record a free-oscillation test: the TCP holds still, the object is released from
        ``deflection`` (m, != 0) and sensor II is sampled for ``duration`` s.

        The run draws its stiffness and damping with the testbed's scatter
        (``record.load``); sensor II adds its noise (``noise_object``) at
        ``sample_rate``.  With the TCP at rest the servo lag plays no part.

        Examples
        --------
        >>> record = VIRTUAL_TESTBED.free_oscillation(seed=0)
        >>> record.t.size, float(record.t[1] - record.t[0])
        (3001, 0.001)
        """
        if not isinstance(plant, ElasticLoad):
            raise ValueError(f"plant must be an ElasticLoad; got {type(plant).__name__}")
        deflection = check.finite("deflection", deflection, "m")
        if deflection == 0.0 or abs(deflection) > 0.1:
            raise ValueError(f"deflection must be a non-zero number within +-0.1 m; got {deflection!r}")
        duration = check.positive("duration", duration, "s")
        n = int(math.floor(duration * self.sample_rate + 1e-9)) + 1
        if n > MAX_SAMPLES:
            raise ValueError(f"duration * sample_rate must stay below {MAX_SAMPLES} samples; got {n}")
        rng = np.random.default_rng(seed)
        load = self.run_load(plant, rng)
        if load.damping_ratio >= 1.0:
            raise ValueError(f"plant must be under-damped to oscillate; damping ratio {load.damping_ratio:g}")
        t = np.arange(n) / self.sample_rate
        true = _free_acceleration(load, deflection, t)
        return FreeOscillation(t, true + self.noise_object * rng.standard_normal(n), true, load.mass,
                               deflection, load)


IDEAL = Testbed(
    servo_frequency=None, noise_tcp=0.0, noise_object=0.0,
    stiffness_scatter=0.0, damping_scatter=0.0, start_scatter=0.0,
)
"""Every effect switched off: the ideal plant of eq. (7), sampled at 1 kHz."""

VIRTUAL_TESTBED = Testbed()
"""The course's stand-in for the paper's robot, with the assumed values above."""
