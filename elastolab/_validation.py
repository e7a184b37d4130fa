"""Argument checks shared by every public constructor and function.

Each check raises :class:`ValueError` with a message that names the
parameter, the allowed range and the value received, for example::

    mass must be a finite number > 0 (kg); got -0.1

Numbers are real numbers proper: ``bool`` and numeric strings are refused
(``True`` is not a 1 kg mass, ``"0.55"`` not a distance).
"""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

__all__ = ["finite", "positive", "non_negative", "in_range", "integer_at_least", "integer_in_range",
           "choice", "instance", "real_array", "SAMPLE_BUDGET", "sample_count"]


def _suffix(unit: str) -> str:
    return f" ({unit})" if unit else ""


def _is_real(value) -> bool:
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, Real) and not isinstance(value, (bool, np.bool_))


def _as_float(name: str, value, unit: str, allowed: str) -> float:
    allowed = f" {allowed}" if allowed else ""
    if not _is_real(value) or not math.isfinite(float(value)):
        raise ValueError(f"{name} must be a finite number{allowed}{_suffix(unit)}; got {value!r}")
    return float(value)


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float, or raise if it is NaN, infinite or not a real number."""
    return _as_float(name, value, unit, "")


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it is finite and > 0."""
    value = _as_float(name, value, unit, "> 0")
    if value <= 0.0:
        raise ValueError(f"{name} must be a finite number > 0{_suffix(unit)}; got {value!r}")
    return value


def non_negative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it is finite and >= 0."""
    value = _as_float(name, value, unit, ">= 0")
    if value < 0.0:
        raise ValueError(f"{name} must be a finite number >= 0{_suffix(unit)}; got {value!r}")
    return value


def in_range(name: str, value, low: float, high: float, unit: str = "", why: str = "") -> float:
    """Return ``value`` as float, or raise unless ``low <= value <= high``; ``why`` explains the range."""
    allowed = f"in [{low:g}, {high:g}]"
    value = _as_float(name, value, unit, allowed)
    if not low <= value <= high:
        reason = f" ({why})" if why else ""
        raise ValueError(f"{name} must be a finite number {allowed}{_suffix(unit)}{reason}; got {value!r}")
    return value


def _is_integer(value) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    return isinstance(value, Integral) or (_is_real(value) and float(value).is_integer())


def integer_at_least(name: str, value, minimum: int) -> int:
    """Return ``value`` as int, or raise unless it is an integer >= ``minimum``."""
    if not _is_integer(value) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


def integer_in_range(name: str, value, low: int, high: int, why: str = "") -> int:
    """Return ``value`` as int, or raise unless it is an integer in [low, high]."""
    if not _is_integer(value) or not low <= value <= high:
        reason = f" ({why})" if why else ""
        raise ValueError(f"{name} must be an integer in [{low}, {high}]{reason}; got {value!r}")
    return int(value)


def choice(name: str, value, allowed) -> str:
    """Return ``value``, or raise unless it is one of ``allowed``."""
    allowed = tuple(allowed)
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def instance(name: str, value, kind: type, what: str = ""):
    """Return ``value``, or raise unless it is a ``kind`` (``what`` describes it in the message)."""
    if not isinstance(value, kind):
        raise ValueError(f"{name} must be {what or 'a ' + kind.__name__}; got {_short_repr(value)}")
    return value


def real_array(name: str, value, unit: str = "") -> np.ndarray:
    """``value`` as a float array, or raise unless it holds finite real numbers only."""
    array = value if isinstance(value, np.ndarray) else None
    if array is None:
        try:
            array = np.asarray(value)
        except (TypeError, ValueError):  # ragged nesting
            array = np.empty(0, dtype=object)
    if array.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be an array of finite real numbers{_suffix(unit)}; got "
                         f"{_short_repr(value)}")
    array = array.astype(float, copy=False)
    if not np.all(np.isfinite(array)):
        bad = array[~np.isfinite(array)].ravel()[0]
        raise ValueError(f"{name} must hold finite numbers only{_suffix(unit)} (no NaN or inf); "
                         f"got {bad!r} among its values")
    return array


def _short_repr(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


SAMPLE_BUDGET = 30_000_000
"""Largest number of samples one request may ask for (240 MB per float64 array)."""


def sample_count(name: str, count: int, what: str = "samples") -> int:
    """Return ``count``, or raise if a request for ``count`` samples exceeds :data:`SAMPLE_BUDGET`."""
    if count > SAMPLE_BUDGET:
        raise ValueError(f"{name} asks for {count:.3g} {what}; the budget is {SAMPLE_BUDGET:,} "
                         "(evaluate in parts, or with fewer samples)")
    return count
