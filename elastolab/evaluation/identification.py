"""Identification of the elastic load from a free-oscillation record (paper sec. 4.1).

The experiment: the TCP holds still, the object is deflected and released,
sensor II records its acceleration, the mass is weighed.  With the TCP at
rest eq. (7) is the free damped oscillator m y'' + d y' + c y = 0, whose
acceleration is

    a(t) = exp(-sigma t) (B cos(w_d t) + C sin(w_d t)),
    sigma = d / (2 m),   w_d^2 = c / m - sigma^2,

so c = m (w_d^2 + sigma^2) and d = 2 m sigma follow from the decay rate and
the damped frequency.  Two ways to get them:

:func:`identify`
    a least-squares fit of the damped sinusoid to every sample
    (``scipy.optimize.curve_fit``), with standard errors of c and d from the
    fit's covariance (the mass is taken as exact);
:func:`logarithmic_decrement`
    the hand method: peak heights fall by exp(-sigma T_d) a period, so the
    logarithmic decrement delta = sigma T_d is the slope of ln(peak) against
    the peak number and T_d the slope of the peak times; then
    zeta = delta / sqrt(4 pi^2 + delta^2), w_n = 2 pi / (T_d sqrt(1 - zeta^2)).

:func:`fbc_sensitivity_to_identification` and
:func:`identification_error_for_reduction` carry an identification error on to
FBC's residual, through the |1 - w_p^2 / w_d^2| law of chapter 4
(:func:`elastolab.experiments.mismatch_factor`).

Examples
--------
>>> from elastolab.evaluation.testbed import VIRTUAL_TESTBED
>>> record = VIRTUAL_TESTBED.free_oscillation(seed=1)
>>> fit = identify(record.t, record.acceleration, mass=record.mass)
>>> bool(abs(fit.load.stiffness / record.load.stiffness - 1) < 0.005)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

from .. import _validation as check
from ..designs.registry import design
from ..model.scenario import PAPER
from .analysis import mismatch_factor, stiffness_error_for_reduction
from ..model.load import ElasticLoad
from .metrics import reduction, residual_acceleration
from ..model.trajectory import rest_to_rest

__all__ = [
    "Identification", "Decrement", "identify", "logarithmic_decrement",
    "fbc_sensitivity_to_identification", "identification_error_for_reduction",
]

MIN_PERIODS = 3.0
"""A record must cover at least this many damped periods."""

MIN_SAMPLES_PER_PERIOD = 8.0
"""... and sample each period at least this often."""

_MIN_SAMPLES = 32


@dataclass(frozen=True)
class Identification:
    """Result of :func:`identify`.

    Attributes
    ----------
    load : ElasticLoad
        The identified load (the given mass, fitted stiffness and damping).
    stiffness_stderr, damping_stderr : float
        Standard errors of c (N/m) and d (N s/m) from the fit's covariance.
    decay_rate, damped_frequency : float
        sigma (1/s) and w_d (rad/s) of the fit.
    amplitudes : tuple of float
        (B, C) in m/s^2 at the record's first sample.
    rms_residual : float
        Root-mean-square of data minus fit, m/s^2 (the noise level).
    covariance : ndarray
        4x4 covariance of (sigma, w_d, B, C).
    t0 : float
        The record's first time, s (the model's origin).
    """

    load: ElasticLoad
    stiffness_stderr: float
    damping_stderr: float
    decay_rate: float
    damped_frequency: float
    amplitudes: tuple
    rms_residual: float
    covariance: np.ndarray
    t0: float

    def fitted(self, t) -> np.ndarray:
        """The fitted acceleration at times ``t`` (s), m/s^2."""
        return _damped_sinusoid(np.asarray(t, dtype=float) - self.t0, self.decay_rate,
                                self.damped_frequency, *self.amplitudes)


@dataclass(frozen=True)
class Decrement:
    """Result of :func:`logarithmic_decrement`.

    Attributes
    ----------
    load : ElasticLoad
    decrement : float
        delta = ln(x_k / x_(k+1)), the log of the ratio of successive peaks.
    period : float
        Damped period T_d in s (from the peak times).
    damping_ratio : float
    peaks : int
        Number of peaks used.
    """

    load: ElasticLoad
    decrement: float
    period: float
    damping_ratio: float
    peaks: int


def _damped_sinusoid(tau, sigma, wd, b, c):
    decay = np.exp(-sigma * tau)
    return decay * (b * np.cos(wd * tau) + c * np.sin(wd * tau))


def _record(t, acceleration, mass) -> tuple:
    """Validated (t, a, mass) of a free-oscillation record."""
    mass = check.positive("mass", mass, "kg")
    t = np.asarray(t, dtype=float)
    a = np.asarray(acceleration, dtype=float)
    if t.ndim != 1 or a.shape != t.shape:
        raise ValueError(f"t and acceleration must be 1-D arrays of equal length; got shapes "
                         f"{t.shape} and {a.shape}")
    if t.size < _MIN_SAMPLES:
        raise ValueError(f"the record must hold at least {_MIN_SAMPLES} samples; got {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(a))):
        raise ValueError("t and acceleration must be finite (no NaN or inf); "
                         f"got {int(np.sum(~np.isfinite(t)) + np.sum(~np.isfinite(a)))} non-finite values")
    if np.any(np.diff(t) <= 0.0):
        raise ValueError("t must be strictly increasing")
    if not np.any(a != a[0]):
        raise ValueError("acceleration is constant: the record holds no oscillation")
    return t, a, mass


def _dominant_frequency(t, a) -> float:
    """Angular frequency (rad/s) of the spectrum's peak (a starting value for the fit).

    The record is interpolated onto an even grid of its median step (exact for
    an evenly sampled record), zero-padded 8-fold and Fourier transformed;
    a parabola through the peak bin and its neighbours refines the peak.
    """
    dt = float(np.median(np.diff(t)))
    even = np.interp(np.arange(t[0], t[-1], dt), t, a)
    n = 8 * even.size
    power = np.abs(np.fft.rfft(even - even.mean(), n)) ** 2
    w = 2.0 * math.pi * np.fft.rfftfreq(n, dt)
    i = int(np.argmax(power[1:])) + 1
    if i >= power.size - 1:
        return float(w[i])
    p0, p1, p2 = power[i - 1 : i + 2]
    curvature = p0 - 2.0 * p1 + p2
    shift = 0.5 * (p0 - p2) / curvature if curvature != 0.0 else 0.0
    return float(w[i] + np.clip(shift, -1.0, 1.0) * (w[1] - w[0]))


def _check_coverage(t, frequency) -> None:
    span, dt = t[-1] - t[0], float(np.max(np.diff(t)))
    periods = span * frequency / (2.0 * math.pi)
    if periods < MIN_PERIODS:
        raise ValueError(f"the record must cover at least {MIN_PERIODS:g} periods of the oscillation; "
                         f"got {periods:.2f} ({span:g} s at {frequency / (2 * math.pi):.3g} Hz)")
    per_period = 2.0 * math.pi / (frequency * dt)
    if per_period < MIN_SAMPLES_PER_PERIOD:
        raise ValueError(f"the record must sample each period at least {MIN_SAMPLES_PER_PERIOD:g} times; "
                         f"got {per_period:.2f} (largest step {dt:g} s)")


def identify(t, acceleration, mass) -> Identification:
    """Stiffness and damping from a free-oscillation record by a damped-sinusoid fit.

    Parameters
    ----------
    t : array_like
        Sample times in s, strictly increasing, from the release on.
    acceleration : array_like
        Sensor II (on the object), m/s^2, with the TCP held still.
    mass : float
        The weighed mass in kg, > 0 (taken as exact).

    Returns
    -------
    Identification

    Raises
    ------
    ValueError
        For a record that is too short (fewer than 32 samples or 3 periods),
        too coarse (fewer than 8 samples a period), holds NaN or inf, has
        non-increasing times, does not oscillate, or grows instead of decaying.

    Examples
    --------
    >>> t = np.arange(3000) / 1000.0
    >>> a = np.exp(-0.25 * t) * 20.0 * np.cos(50.0 * t)
    >>> fit = identify(t, a, mass=0.281)
    >>> round(fit.load.stiffness, 3), round(fit.load.damping, 5)
    (702.518, 0.1405)
    """
    t, a, mass = _record(t, acceleration, mass)
    frequency = _dominant_frequency(t, a)
    _check_coverage(t, frequency)
    tau = t - t[0]

    def linear_part(sigma, wd):
        basis = np.stack([_damped_sinusoid(tau, sigma, wd, 1.0, 0.0), _damped_sinusoid(tau, sigma, wd, 0.0, 1.0)], 1)
        coefficients, *_ = np.linalg.lstsq(basis, a, rcond=None)
        return coefficients, float(np.sum((basis @ coefficients - a) ** 2))

    span = tau[-1]
    candidates = np.concatenate([[0.0], np.geomspace(0.01 / span, 0.5 * frequency, 40)])
    sigma0 = min(candidates, key=lambda s: linear_part(s, frequency)[1])  # variable projection
    (b0, c0), _ = linear_part(sigma0, frequency)
    parameters, covariance = curve_fit(_damped_sinusoid, tau, a, p0=[sigma0, frequency, b0, c0])
    sigma, wd, b, c = (float(p) for p in parameters)
    wd = abs(wd)
    if not np.all(np.isfinite(covariance)):
        raise ValueError("the fit's covariance is not finite: the record does not determine the oscillation")
    se = np.sqrt(np.diag(covariance))
    if sigma < 0.0:
        if sigma < -3.0 * se[0]:
            raise ValueError(f"the record grows instead of decaying (decay rate {sigma:.3g} 1/s): not a "
                             "free oscillation of a passive load")
        sigma = 0.0  # within noise of undamped
    gradient = np.array([2.0 * mass * sigma, 2.0 * mass * wd])  # dc / d(sigma, w_d)
    stiffness_stderr = float(math.sqrt(gradient @ covariance[:2, :2] @ gradient))
    load = ElasticLoad(mass, mass * (wd * wd + sigma * sigma), 2.0 * mass * sigma)
    rms = float(np.sqrt(np.mean((_damped_sinusoid(tau, sigma, wd, b, c) - a) ** 2)))
    return Identification(load, stiffness_stderr, float(2.0 * mass * se[0]), sigma, wd, (b, c), rms,
                          covariance, float(t[0]))


def logarithmic_decrement(t, acceleration, mass, noise: float | None = None) -> Decrement:
    """Stiffness and damping by the logarithmic decrement (the hand method).

    The positive peaks of the record (each refined by a parabola through its
    three samples) that stand at least 20 noise levels high are used; delta
    and T_d are the least-squares slopes of ln(peak height) and peak time
    against the peak number.

    Parameters
    ----------
    t, acceleration, mass
        As for :func:`identify`.
    noise : float, optional
        Sensor noise standard deviation in m/s^2; default: estimated from
        the record's second differences.

    Examples
    --------
    >>> t = np.arange(3000) / 1000.0
    >>> a = np.exp(-0.25 * t) * 20.0 * np.cos(50.0 * t)
    >>> result = logarithmic_decrement(t, a, mass=0.281)
    >>> round(result.load.stiffness, 1), round(result.decrement, 5)
    (702.5, 0.03142)
    """
    t, a, mass = _record(t, acceleration, mass)
    frequency = _dominant_frequency(t, a)
    _check_coverage(t, frequency)
    if noise is None:  # white noise dominates second differences of a well-sampled signal
        noise = float(np.std(np.diff(a, 2)) / math.sqrt(6.0))
    noise = check.non_negative("noise", noise, "m/s^2")
    dt = float(np.median(np.diff(t)))
    period = 2.0 * math.pi / frequency
    from scipy.signal import find_peaks  # here: scipy.signal takes 1.4 s to import

    index, _ = find_peaks(a, distance=max(1, int(0.7 * period / dt)), height=20.0 * noise)
    index = index[(index > 0) & (index < a.size - 1)]
    if index.size < 3:
        raise ValueError(f"the record must show at least 3 peaks above 20 noise levels "
                         f"({20 * noise:.3g} m/s^2); got {index.size}")
    y0, y1, y2 = a[index - 1], a[index], a[index + 1]
    h0, h1 = t[index] - t[index - 1], t[index + 1] - t[index]
    # the parabola y1 + p x + q x^2 through the three samples (x = t - t_peak_sample)
    q = (h1 * (y0 - y1) + h0 * (y2 - y1)) / (h0 * h1 * (h0 + h1))
    p = (y2 - y1 - q * h1 * h1) / h1
    shift = np.clip(-p / (2.0 * q), -h0, h1)  # q < 0 at a sampled maximum
    peak_time = t[index] + shift
    peak = y1 + p * shift + q * shift**2
    number = np.round((peak_time - peak_time[0]) / period)  # a skipped peak keeps its place
    td, _ = np.polyfit(number, peak_time, 1)
    slope, _ = np.polyfit(number, np.log(peak), 1)
    delta = -float(slope)
    if delta < 0.0:
        raise ValueError(f"the peaks grow instead of decaying (decrement {delta:.3g})")
    zeta = delta / math.sqrt(4.0 * math.pi**2 + delta**2)
    wn = 2.0 * math.pi / (float(td) * math.sqrt(1.0 - zeta**2))
    stiffness = mass * wn * wn
    load = ElasticLoad(mass, stiffness, 2.0 * zeta * math.sqrt(stiffness * mass))
    return Decrement(load, delta, float(td), zeta, int(index.size))


def fbc_sensitivity_to_identification(identified: ElasticLoad, true: ElasticLoad, duration: float = PAPER.duration,
                                      methods=("fbc", "fbc_damping")) -> dict:
    """What designing with ``identified`` instead of ``true`` costs FBC on the ideal plant.

    Returns {method: {"law": |1 - w_true^2 / w_identified^2|, "relative": residual /
    solid's residual on ``true``, "reduction": 1 - relative}} for the paper's
    move (0.55 m in ``duration`` s).

    Examples
    --------
    >>> true = ElasticLoad()
    >>> off = ElasticLoad(true.mass, 1.005 * true.stiffness, true.damping)   # +0.5 % in c
    >>> result = fbc_sensitivity_to_identification(off, true)["fbc_damping"]
    >>> round(result["law"], 4), bool(abs(result["relative"] - result["law"]) < 1e-3)
    (0.005, True)
    """
    reference = rest_to_rest(PAPER.distance, check.positive("duration", duration, "s"))
    solid = residual_acceleration(reference, true)
    out = {}
    for method in methods:
        relative = residual_acceleration(design(method, reference, identified), true) / solid
        out[method] = {"law": mismatch_factor(true, identified), "relative": float(relative),
                       "reduction": float(reduction(relative, 1.0))}
    return out


def identification_error_for_reduction(target: float = 0.85, method: str = "fbc_damping",
                                       duration: float = PAPER.duration) -> tuple:
    """Relative stiffness identification errors c_identified / c_true - 1 (below, above) at
    which ``method``'s reduction against solid falls to ``target``.

    :func:`elastolab.experiments.stiffness_error_for_reduction` varies the plant
    around a fixed design: plant = (1 + e) c_design.  Seen from the plant,
    the design's stiffness is off by 1 / (1 + e) - 1.  The law predicts
    |1 - c_true / c_id| = 1 - target, i.e. c_id / c_true - 1 = (1 - target) / target
    above and -(1 - target) / (2 - target) below (+17.6 % / -13.0 % for 85 %).

    Examples
    --------
    >>> low, high = identification_error_for_reduction(0.85)
    >>> bool(-0.14 < low < -0.12 and 0.16 < high < 0.19)
    True
    """
    low, high = stiffness_error_for_reduction(target, method=method, duration=duration)
    return tuple(sorted((1.0 / (1.0 + low) - 1.0, 1.0 / (1.0 + high) - 1.0)))
