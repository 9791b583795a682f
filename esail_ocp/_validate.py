"""Input checks at the public boundary.

Every check raises ``ValueError`` naming the parameter, the value received and the valid range,
so that bad input never turns into a NaN, a hang or a wrong answer deeper down.
"""

from __future__ import annotations

import math
from numbers import Integral, Real

from esail_ocp.constants import AU_M

#: The Sun's nominal radius, m (IAU 2015 Resolution B3: 695,700 km).
SOLAR_RADIUS_M = 6.957e8
#: The smallest Sun distance, AU, an orbit or a radius given to a mission may reach: the Sun's
#: nominal radius (0.00465 AU). An orbit whose perihelion lies below it passes through the Sun,
#: which no model here flies (the papers state no closer thermal limit for an E-sail), so such a
#: problem is refused at the boundary instead of failing, or answering, deep in a solve.
PERIHELION_FLOOR_AU = SOLAR_RADIUS_M / AU_M


def _fail(name: str, value, valid: str):
    raise ValueError(f"{name} = {value!r} is out of range: must be {valid}")


def _as_float(name: str, value, valid: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        _fail(name, value, f"a real number {valid}")
    v = float(value)
    if not math.isfinite(v):
        _fail(name, value, f"finite and {valid}")
    return v


def finite(name: str, value, what: str = "a finite real number") -> float:
    """Return ``value`` as a float if it is a finite real number (e.g. an angle, any value)."""
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(float(value)):
        _fail(name, value, what)
    return float(value)


def positive(name: str, value) -> float:
    """Return ``value`` as a float if it is finite and > 0."""
    v = _as_float(name, value, "> 0")
    if v <= 0.0:
        _fail(name, value, "finite and > 0")
    return v


def in_range(name: str, value, low: float, high: float, *, low_open: bool = False, high_open: bool = False) -> float:
    """Return ``value`` as a float if low <= value <= high (strict at an end marked open)."""
    valid = f"in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    v = _as_float(name, value, valid)
    if (v <= low if low_open else v < low) or (v >= high if high_open else v > high):
        _fail(name, value, valid)
    return v


def integer_at_least(name: str, value, low: int) -> int:
    """Return ``value`` if it is an integer >= low."""
    if isinstance(value, bool) or not isinstance(value, Integral) or value < low:
        _fail(name, value, f"an integer >= {low}")
    return int(value)


def outside_sun(name: str, value, radius_au: float, radius: str = "") -> None:
    """Refuse ``value`` (the parameter ``name``) if it puts a Sun distance below
    :data:`PERIHELION_FLOOR_AU`.

    Parameters
    ----------
    name, value
        The parameter and the value received (named in the message).
    radius_au : float
        The Sun distance that value gives, AU: a radius itself, or an orbit's perihelion.
    radius : str
        How that distance follows from the parameters (e.g. ``"the perihelion a_au (1 - e)"``);
        empty when ``value`` is the distance itself.
    """
    if radius_au >= PERIHELION_FLOOR_AU:
        return
    floor = f"PERIHELION_FLOOR_AU = {PERIHELION_FLOOR_AU:.6g} AU, the Sun's radius (a flight there passes through the Sun)"
    _fail(name, value, f"such that {radius} = {radius_au:.6g} AU is >= {floor}" if radius else f">= {floor}")


def sun_distance(name: str, value) -> float:
    """Return ``value`` as a float if it is a finite radius [AU] at or beyond :data:`PERIHELION_FLOOR_AU`."""
    v = positive(name, value)
    outside_sun(name, value, v)
    return v
