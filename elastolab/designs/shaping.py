"""Input shaping: the industry's answer to the same problem, as design methods.

An input shaper is a short train of impulses ``A_i delta(t - t_i)`` with
``sum A_i = 1``.  Convolving any rest-to-rest reference with it gives the
TCP profile

    u(t) = sum_i A_i y_ref(t - t_i),

which arrives ``t_N`` (the shaper's length) later than the reference.  The
plant is linear, so after arrival the swing of u is the sum of the
reference's swings, each delayed by t_i: with the plant's decay rate
sigma = zeta w_n and damped frequency w_d = w_n sqrt(1 - zeta^2), its
amplitude is that of the reference times

    V(w_n, zeta) = exp(-sigma t_N) | sum_i A_i exp(sigma t_i) exp(i w_d t_i) |,

the shaper's *residual vibration* (Singer & Seering 1990; here
exact, the reference's own residual carries the rest).  A shaper is a set of
zeros of V placed at the design load's frequency:

ZV (zero vibration), two impulses, half a damped period long
    V = 0 at the design load.  With K = exp(-zeta pi / sqrt(1 - zeta^2)),
    the decay over half a damped period T_d / 2 = pi / w_d:
    A = (1, K) / (1 + K), t = (0, T_d / 2).
ZVD (zero vibration and derivative), three impulses, one period long
    V = 0 and dV/dw = 0 at the design load (a double zero, less sensitive
    to frequency error): A = (1, 2 K, K^2) / (1 + K)^2, t = (0, T_d/2, T_d).
EI (extra insensitive, Singhose et al.), three impulses, about one period
    V = V_tol (default 5 %) with dV/dw = 0 at the design frequency and two
    exact zeros either side, which widens the band where V <= V_tol.
    Undamped closed form: A = ((1 + V_tol)/4, (1 - V_tol)/2, (1 + V_tol)/4),
    t = (0, T_d/2, T_d).  With damping there is no closed form (Singhose
    gives curve fits); :func:`ei_shaper` solves the defining conditions
    exactly (Newton, from the undamped form) at the design damping ratio.

Derivation of ZV in one line: zero vibration needs
``A_1 + A_2 exp(sigma t_2) exp(i w_d t_2) = 0``; the phase forces
w_d t_2 = pi, then A_2 = A_1 exp(-sigma pi / w_d) = K A_1.  ZVD is the
square of the ZV polynomial in that variable (a double root).

Every shaped profile is an exact :class:`~elastolab.Trajectory` (a sum of
shifted, scaled copies of the reference, re-expressed piecewise), so the
exact simulator and the residual metric apply unchanged; the residual window
starts at the shaped move's arrival, T + t_N.  The ``*_equal_time`` designs
shorten the reference to T - t_N so that the shaped move ends at T, like
FBC: the fair comparison at equal motion time.

Examples
--------
>>> from elastolab import TESTBED, rest_to_rest, residual_acceleration
>>> shaper = zv_shaper(TESTBED)
>>> shaper.amplitudes.round(4).tolist(), round(shaper.duration, 4)
([0.5038, 0.4962], 0.0629)
>>> u = shape(rest_to_rest(0.55, 0.4), shaper)
>>> round(u.duration, 4), residual_acceleration(u, TESTBED) < 1e-9
(0.4629, True)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from .. import _validation as check
from ..model.load import ElasticLoad
from ..model.trajectory import Trajectory

__all__ = [
    "Shaper", "zv_shaper", "zvd_shaper", "ei_shaper", "SHAPERS", "shape", "time_scaled",
    "residual_vibration", "zv", "zvd", "ei", "zv_equal_time", "zvd_equal_time", "ei_equal_time",
]

EI_TOLERANCE = 0.05
"""The EI shaper's vibration at the design frequency (Singhose's usual 5 %)."""

_MERGE = 1e-9  # s: breakpoints of the shifted copies closer than this become one
_MIN_PIECE = 1e-6  # s: shortest reference piece that shape() accepts (1000 x _MERGE)


@dataclass(frozen=True)
class Shaper:
    """An impulse train: amplitudes A_i (summing to 1) at times t_i (t_1 = 0), in s.

    Examples
    --------
    >>> s = Shaper("half-half", (0.5, 0.5), (0.0, 0.1))
    >>> s.duration
    0.1
    """

    name: str
    amplitudes: tuple
    times: tuple

    def __post_init__(self):
        a = np.asarray(self.amplitudes, dtype=float)
        t = np.asarray(self.times, dtype=float)
        if a.ndim != 1 or a.shape != t.shape or a.size < 1:
            raise ValueError(f"amplitudes and times must be 1-D of equal length; got {a.shape}, {t.shape}")
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(t))):
            raise ValueError("amplitudes and times must be finite")
        if t[0] != 0.0 or np.any(np.diff(t) <= 0.0):
            raise ValueError(f"times must start at 0 and increase strictly; got {t.tolist()}")
        if abs(a.sum() - 1.0) > 1e-12:
            raise ValueError(f"amplitudes must sum to 1; got {a.sum()!r}")
        object.__setattr__(self, "amplitudes", a)
        object.__setattr__(self, "times", t)

    @property
    def duration(self) -> float:
        """Length t_N in s: how much later than the reference the shaped move arrives."""
        return float(self.times[-1])

    def vibration(self, plant: ElasticLoad) -> float:
        """:func:`residual_vibration` of this shaper on ``plant``."""
        return float(residual_vibration(self, plant.natural_frequency, plant.damping_ratio))


def _damped(load: ElasticLoad) -> tuple:
    """(zeta, damped period T_d in s, K) of an under-damped design load."""
    if not isinstance(load, ElasticLoad):
        raise ValueError(f"load must be an ElasticLoad; got {type(load).__name__}")
    zeta = load.damping_ratio
    if zeta >= 1.0:
        raise ValueError(f"input shaping needs an under-damped design load (damping ratio < 1); got {zeta:g}")
    root_ = math.sqrt(1.0 - zeta * zeta)
    period = 2.0 * math.pi / (load.natural_frequency * root_)
    return zeta, period, math.exp(-zeta * math.pi / root_)


def zv_shaper(load: ElasticLoad) -> Shaper:
    """Zero-vibration shaper for ``load``: A = (1, K) / (1 + K) at (0, T_d / 2).

    Examples
    --------
    >>> round(zv_shaper(ElasticLoad(damping=0.0)).vibration(ElasticLoad(damping=0.0)), 12)
    0.0
    """
    _, period, k = _damped(load)
    return Shaper("zv", (1.0 / (1.0 + k), k / (1.0 + k)), (0.0, 0.5 * period))


def zvd_shaper(load: ElasticLoad) -> Shaper:
    """Zero-vibration-and-derivative shaper: A = (1, 2K, K^2) / (1 + K)^2 at (0, T_d/2, T_d).

    Examples
    --------
    >>> zvd_shaper(ElasticLoad(damping=0.0)).amplitudes.tolist()
    [0.25, 0.5, 0.25]
    """
    _, period, k = _damped(load)
    norm = (1.0 + k) ** 2
    return Shaper("zvd", (1.0 / norm, 2.0 * k / norm, k * k / norm), (0.0, 0.5 * period, period))


def _ei_conditions(x, zeta, tolerance):
    """Residuals of the EI conditions; x = (A_1, A_3, t_2, t_3, w_low, w_high), w_n = 1."""
    a1, a3, t2, t3, w_low, w_high = x
    a = np.array([a1, 1.0 - a1 - a3, a3])
    t = np.array([0.0, t2, t3])
    lam = complex(zeta, math.sqrt(1.0 - zeta * zeta))  # s / w_n for sigma + i w_d

    def sum_at(w):
        return np.sum(a * np.exp(lam * w * t)) * math.exp(-zeta * w * t3)

    s = sum_at(1.0)
    ds = np.sum(a * (lam * t - zeta * t3) * np.exp(lam * t)) * math.exp(-zeta * t3)
    low, high = sum_at(w_low), sum_at(w_high)
    return [abs(s) ** 2 - tolerance**2, 2.0 * (s.conjugate() * ds).real,
            low.real, low.imag, high.real, high.imag]


@functools.lru_cache(maxsize=256)
def _ei_solution(zeta: float, tolerance: float) -> tuple[float, float, float, float]:
    """A_1, A_3, t_2, t_3 (times in units of 1 / w_n) of the EI shaper, from the undamped
    closed form (cached: the design load's damping ratio changes seldom)."""
    theta = math.acos(-(1.0 - tolerance) / (1.0 + tolerance))  # undamped zeros: w t_2 = theta
    x0 = [(1.0 + tolerance) / 4.0, (1.0 + tolerance) / 4.0, math.pi, 2.0 * math.pi,
          theta / math.pi, 2.0 - theta / math.pi]
    solution = root(_ei_conditions, x0, args=(zeta, tolerance), method="hybr", tol=1e-14)
    residual = np.max(np.abs(_ei_conditions(solution.x, zeta, tolerance)))
    a1, a3, t2, t3, w_low, w_high = solution.x
    plausible = min(a1, a3, 1.0 - a1 - a3) > 0.0 and 0.0 < t2 < t3 and w_low < 1.0 < w_high
    if residual > 1e-12 or not plausible:
        raise ValueError(f"the EI conditions could not be solved for damping ratio {zeta:g} "
                         f"and tolerance {tolerance:g} (largest residual {residual:.2g})")
    return float(a1), float(a3), float(t2), float(t3)


def ei_shaper(load: ElasticLoad, tolerance: float = EI_TOLERANCE) -> Shaper:
    """Extra-insensitive shaper with vibration ``tolerance`` at the design frequency.

    Conditions (Singhose, Seering & Singer 1994): V = ``tolerance`` and
    dV/dw = 0 at the design load's natural frequency, V = 0 at two
    frequencies either side, with the load's damping ratio held fixed.  Six
    equations in A_1, A_3 (A_2 = 1 - A_1 - A_3), t_2, t_3 and the two zeros,
    solved from the undamped closed form; undamped, the solution *is* that
    closed form.

    Examples
    --------
    >>> s = ei_shaper(ElasticLoad(damping=0.0))
    >>> s.amplitudes.round(6).tolist()
    [0.2625, 0.475, 0.2625]
    >>> round(s.vibration(ElasticLoad(damping=0.0)), 6)
    0.05
    """
    zeta, period, _ = _damped(load)
    tolerance = check.positive("tolerance", tolerance)
    if tolerance >= 0.5:
        raise ValueError(f"tolerance must be in (0, 0.5) (fraction of the unshaped vibration); got {tolerance}")
    if zeta > 0.25:
        raise ValueError(f"the EI shaper is solved here for design damping ratios <= 0.25; got {zeta:g}")
    scale = period * math.sqrt(1.0 - zeta * zeta)  # the undamped period 2 pi / w_n
    a1, a3, t2, t3 = _ei_solution(zeta, tolerance)
    to_seconds = scale / (2.0 * math.pi)  # times were in units of 1 / w_n
    return Shaper("ei", (a1, 1.0 - a1 - a3, a3), (0.0, t2 * to_seconds, t3 * to_seconds))


SHAPERS = {"zv": zv_shaper, "zvd": zvd_shaper, "ei": ei_shaper}
"""Shaper constructors by method name; each takes the design load."""


def residual_vibration(shaper: Shaper, natural_frequency, damping_ratio) -> np.ndarray:
    """V: the shaped move's residual amplitude as a fraction of the unshaped one (exact).

    V = exp(-zeta w t_N) | sum_i A_i exp(zeta w t_i) exp(i w sqrt(1 - zeta^2) t_i) |
    for a plant of natural frequency w (rad/s, array allowed) and damping
    ratio zeta < 1 (Singer & Seering 1990).

    Examples
    --------
    >>> undamped = ElasticLoad(damping=0.0)
    >>> w = undamped.natural_frequency
    >>> round(float(residual_vibration(zvd_shaper(undamped), 1.1 * w, 0.0)), 5)   # cos^2(0.55 pi)
    0.02447
    """
    w = np.asarray(natural_frequency, dtype=float)
    zeta = check.non_negative("damping_ratio", damping_ratio)
    if zeta >= 1.0:
        raise ValueError(f"damping_ratio must be < 1 (an oscillating plant); got {zeta:g}")
    lam = complex(zeta, math.sqrt(1.0 - zeta * zeta))
    t = shaper.times
    terms = shaper.amplitudes * np.exp(np.multiply.outer(w, lam * t - zeta * t[-1]))
    return np.abs(terms.sum(axis=-1))


@functools.lru_cache(maxsize=None)
def _binomials(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C(m, j), max(m - j, 0) and j for m, j < n (C is 0 above the diagonal)."""
    m = np.arange(n)
    binomial = np.array([[math.comb(i, k) for k in m] for i in m], dtype=float)
    arrays = binomial, np.maximum(np.subtract.outer(m, m), 0), m
    for array in arrays:
        array.setflags(write=False)
    return arrays


def shape(reference: Trajectory, shaper: Shaper, name: str = "") -> Trajectory:
    """The convolution sum_i A_i reference(t - t_i) as an exact piecewise-polynomial Trajectory.

    The breakpoints are those of every shifted copy (copies' breakpoints less
    than 1 ns apart are merged: for a reference whose first k derivatives
    vanish at its ends the profile then differs by O((1 ns)^(k+1))).  Each
    piece is the sum of the copies' polynomials re-expressed in the piece's
    own normalised time, plus the constant start or goal of the copies that
    have not started or have finished.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> u = shape(rest_to_rest(1.0, 1.0), Shaper("two", (0.5, 0.5), (0.0, 0.5)))
    >>> u.breakpoints.tolist(), round(float(u(0.75)), 6), u.goal
    ([0.0, 0.5, 1.0, 1.5], 0.5, 1.0)
    """
    if not isinstance(reference, Trajectory):
        raise ValueError(f"reference must be a Trajectory; got {type(reference).__name__}")
    if not isinstance(shaper, Shaper):
        raise ValueError(f"shaper must be a Shaper; got {type(shaper).__name__}")
    if np.min(reference.piece_lengths) < _MIN_PIECE:
        raise ValueError(f"reference pieces must last at least {_MIN_PIECE:g} s to be shaped "
                         f"(breakpoints closer than {_MERGE:g} s are merged); got {np.min(reference.piece_lengths):g} s")
    edges = np.sort(np.concatenate([reference.breakpoints + t for t in shaper.times]))
    keep = np.concatenate([[True], np.diff(edges) > _MERGE])
    b = edges[keep]
    b[-1] = edges[-1]  # the arrival stays exact
    ref_b, ref_h = reference.breakpoints, reference.piece_lengths
    left, h = b[:-1, None], np.diff(b)[:, None]       # (pieces, 1)
    times, amplitudes = np.asarray(shaper.times), np.asarray(shaper.amplitudes)
    # p[k, i]: the piece of copy i under output piece k (-1 before it starts, K after it ends)
    p = np.searchsorted(ref_b, left + 0.5 * h - times, side="right") - 1
    inside = (p >= 0) & (p < ref_h.size)
    q = np.clip(p, 0, ref_h.size - 1)
    alpha, beta = (left - times - ref_b[q]) / ref_h[q], h / ref_h[q]
    binomial, gap, j = _binomials(reference.degree + 1)
    # every copy's polynomial in piece k's normalised time: sum_m c_m C(m, j) alpha^(m-j) beta^j
    change = binomial * alpha[..., None, None] ** gap * beta[..., None, None] ** j
    copies = (reference.coefficients[q][..., None, :] @ change)[..., 0, :] * amplitudes[:, None]
    copies[~inside] = 0.0
    copies[..., 0] += np.select([p < 0, p >= ref_h.size], [reference.start, reference.goal]) \
        * np.where(inside, 0.0, amplitudes)
    coefficients = copies.sum(axis=1)  # (pieces, degree + 1)
    return Trajectory(b, coefficients, name=name or shaper.name)


def time_scaled(reference: Trajectory, duration: float) -> Trajectory:
    """The same path traversed in ``duration`` s instead of ``reference.duration - start_time``.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> time_scaled(rest_to_rest(0.55, 0.4), 0.2).breakpoints.tolist()
    [0.0, 0.2]
    """
    duration = check.positive("duration", duration, "s")
    b0 = reference.start_time
    factor = duration / (reference.duration - b0)
    return Trajectory(b0 + (reference.breakpoints - b0) * factor, reference.coefficients, reference.name)


def _shaped(kind: str, equal_time: bool):
    def design(reference: Trajectory, load: ElasticLoad) -> Trajectory:
        shaper = SHAPERS[kind](load)
        name = f"{kind}_equal_time" if equal_time else kind
        if equal_time:
            span = reference.duration - reference.start_time
            if span <= shaper.duration:
                raise ValueError(
                    f"duration must exceed the {kind} shaper's length {shaper.duration:.4g} s "
                    f"for {name} (the reference is shortened by it); got {span:g} s"
                )
            reference = time_scaled(reference, span - shaper.duration)
        return shape(reference, shaper, name=name)

    what = "ending at the reference's T (reference shortened by t_N)" if equal_time else \
        "arriving t_N after the reference"
    design.__name__ = design.__qualname__ = f"{kind}_equal_time" if equal_time else kind
    design.__doc__ = (f"The reference convolved with the {kind.upper()} shaper of the design load, "
                      f"{what}.")
    return design


zv, zvd, ei = _shaped("zv", False), _shaped("zvd", False), _shaped("ei", False)
zv_equal_time, zvd_equal_time, ei_equal_time = (_shaped(k, True) for k in ("zv", "zvd", "ei"))
