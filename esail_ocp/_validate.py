"""Input checks at the public boundary.

Every check raises ``ValueError`` naming the parameter, the value received and the valid range,
so that bad input never turns into a NaN, a hang or a wrong answer deeper down.
"""

from __future__ import annotations

import math
from numbers import Integral, Real


def _as_float(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def positive(name: str, value) -> float:
    """Return ``value`` as a float if it is finite and > 0."""
    v = _as_float(name, value)
    if v <= 0.0:
        raise ValueError(f"{name} = {value!r} is out of range: must be finite and > 0")
    return v


def in_range(name: str, value, low: float, high: float, *, high_open: bool = False) -> float:
    """Return ``value`` as a float if low <= value <= high (or < high when ``high_open``)."""
    v = _as_float(name, value)
    too_high = v >= high if high_open else v > high
    if v < low or too_high:
        bracket = ")" if high_open else "]"
        raise ValueError(f"{name} = {value!r} is out of range: must be in [{low:g}, {high:g}{bracket}")
    return v


def integer_at_least(name: str, value, low: int) -> int:
    """Return ``value`` if it is an integer >= low."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    if value < low:
        raise ValueError(f"{name} = {value!r} is out of range: must be an integer >= {low}")
    return int(value)
