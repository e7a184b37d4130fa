"""Argument checks shared by every public constructor and function.

Each check raises :class:`ValueError` with a message that names the
parameter, the value received and the allowed range, for example::

    mass must be a finite number > 0 (kg); got -0.1
"""

from __future__ import annotations

import math
from numbers import Real

__all__ = ["finite", "positive", "non_negative", "integer_at_least", "choice", "instance", "real_array"]


def _as_float(name: str, value, unit: str, allowed: str) -> float:
    suffix = f" ({unit})" if unit else ""
    allowed = f" {allowed}" if allowed else ""
    if _is_array_scalar(value):
        value = value.item()
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(float(value)):
        raise ValueError(f"{name} must be a finite number{allowed}{suffix}; got {value!r}")
    return float(value)


def _is_array_scalar(value) -> bool:
    """True for numpy scalars and 0-d arrays of real numbers (they pass as numbers; bool does not)."""
    return getattr(value, "ndim", None) == 0 and getattr(getattr(value, "dtype", None), "kind", "") in "iuf"


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float, or raise if it is NaN, infinite or not a number."""
    return _as_float(name, value, unit, "")


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it is finite and > 0."""
    value = _as_float(name, value, unit, "> 0")
    if value <= 0.0:
        suffix = f" ({unit})" if unit else ""
        raise ValueError(f"{name} must be a finite number > 0{suffix}; got {value!r}")
    return value


def non_negative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float, or raise unless it is finite and >= 0."""
    value = _as_float(name, value, unit, ">= 0")
    if value < 0.0:
        suffix = f" ({unit})" if unit else ""
        raise ValueError(f"{name} must be a finite number >= 0{suffix}; got {value!r}")
    return value


def integer_at_least(name: str, value, minimum: int) -> int:
    """Return ``value`` as int, or raise unless it is an integer >= ``minimum``."""
    is_integer = isinstance(value, Real) and not isinstance(value, bool) and float(value).is_integer()
    if not is_integer or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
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


def real_array(name: str, value, unit: str = ""):
    """``value`` as a float array, or raise unless it holds finite real numbers only."""
    import numpy as np

    try:
        array = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        array = np.empty(0, dtype=object)
    suffix = f" ({unit})" if unit else ""
    if array.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be an array of finite real numbers{suffix}; got {_short_repr(value)}")
    array = array.astype(float, copy=False)
    if not np.all(np.isfinite(array)):
        bad = array[~np.isfinite(array)].ravel()[0]
        raise ValueError(f"{name} must hold finite numbers only{suffix} (no NaN or inf); got {bad!r} among its values")
    return array


def _short_repr(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."
