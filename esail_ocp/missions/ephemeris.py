"""Ephemerides: where a planet or an asteroid is at a date (docs/method.md, section 21).

One interface for every body, :class:`Ephemeris`: Keplerian elements at an epoch with linear
rates, and the state (position, velocity) at a time, written so that numpy numbers and CasADi
symbols both go through it (the departure and arrival dates of a mission are decision variables,
and their derivatives come from CasADi's automatic differentiation).

- The planets are JPL's approximate Keplerian elements and rates (E. M. Standish, "Keplerian
  Elements for Approximate Positions of the Major Planets", JPL Solar System Dynamics, Table 1:
  mean ecliptic and equinox of J2000, valid 1800 AD - 2050 AD, with the errors JPL states for
  them). Its "EM Bary" row is the Earth-Moon barycentre: ``planet_ephemeris("earth")`` is that, not the
  Earth's centre (up to about 4900 km apart), and a departure "from the Earth" is from the barycentre.
- An asteroid is its catalogue elements at their epoch, propagated as a two-body orbit about the
  Sun (no planetary perturbation): a warning is issued when it is used more than
  ``ASTEROID_WARN_DAYS`` from its epoch.
- Time is TDB days from J2000 (JD 2451545.0, 2000-01-01T12:00:00 TDB); dates are ISO strings
  (:func:`parse_date`, :func:`format_date`), read as TDB.

Kepler's equation is solved by a fixed number of Halley steps from Danby's start, with no branch
on a symbolic value, to machine precision for eccentricities up to ``MAX_ECCENTRICITY`` (the
shipped MPC catalogue's largest is 0.996); an orbit beyond it is refused. A symbolic date is not
range-checked: a mission bounds its date variables. This module imports neither CasADi's Opti
nor matplotlib.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass
from datetime import datetime, timedelta

import casadi as ca
import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import TU_DAYS

#: J2000 as a Julian date (TDB), the origin of the package's time.
J2000_JD = 2451545.0
#: The calendar date of J2000.
J2000 = datetime(2000, 1, 1, 12, 0, 0)
DAYS_PER_CENTURY = 36525.0
#: Halley steps on Kepler's equation: 6 reach machine precision up to e = 0.996 from Danby's
#: start (tests/test_ephemeris.py); one more as a margin.
KEPLER_STEPS = 7
#: An asteroid's two-body propagation warns beyond this many days from its elements' epoch.
ASTEROID_WARN_DAYS = 3652.5
#: The largest eccentricity accepted: up to it the fixed Halley steps reach machine precision
#: (1.8e-15 at 0.999; at 0.9999 the residual is 2e-9).
MAX_ECCENTRICITY = 0.999
#: The date forms read: YYYY-MM-DD, optionally THH:MM, :SS and a fraction of a second.
_ISO_DATE = re.compile(r"\d{4}-\d{2}-\d{2}(T\d{2}:\d{2}(:\d{2}(\.\d+)?)?)?")

#: Standish, Table 1: (a [AU], e, I [deg], L [deg], long. peri. [deg], long. node [deg]) at J2000
#: and their rates per Julian century, mean ecliptic and equinox of J2000, 1800 AD - 2050 AD.
#: "earth" is the table's "EM Bary" row.
STANDISH_TABLE_1 = {
    "mercury": (
        (0.38709927, 0.20563593, 7.00497902, 252.25032350, 77.45779628, 48.33076593),
        (0.00000037, 0.00001906, -0.00594749, 149472.67411175, 0.16047689, -0.12534081),
    ),
    "venus": (
        (0.72333566, 0.00677672, 3.39467605, 181.97909950, 131.60246718, 76.67984255),
        (0.00000390, -0.00004107, -0.00078890, 58517.81538729, 0.00268329, -0.27769418),
    ),
    "earth": (
        (1.00000261, 0.01671123, -0.00001531, 100.46457166, 102.93768193, 0.0),
        (0.00000562, -0.00004392, -0.01294668, 35999.37244981, 0.32327364, 0.0),
    ),
    "mars": (
        (1.52371034, 0.09339410, 1.84969142, -4.55343205, -23.94362959, 49.55953891),
        (0.00001847, 0.00007882, -0.00813131, 19140.30268499, 0.44441088, -0.29257343),
    ),
    "jupiter": (
        (5.20288700, 0.04838624, 1.30439695, 34.39644051, 14.72847983, 100.47390909),
        (-0.00011607, -0.00013253, -0.00183714, 3034.74612775, 0.21252668, 0.20469106),
    ),
    "saturn": (
        (9.53667594, 0.05386179, 2.48599187, 49.95424423, 92.59887831, 113.66242448),
        (-0.00125060, -0.00050991, 0.00193609, 1222.49362201, -0.41897216, -0.28867794),
    ),
    "uranus": (
        (19.18916464, 0.04725744, 0.77263783, 313.23810451, 170.95427630, 74.01692503),
        (-0.00196176, -0.00004397, -0.00242939, 428.48202785, 0.40805281, 0.04240589),
    ),
    "neptune": (
        (30.06992276, 0.00859048, 1.77004347, -55.12002969, 44.96476227, 131.78422574),
        (0.00026291, 0.00005105, 0.00035372, 218.45945325, -0.32241464, -0.00508664),
    ),
}
#: Table 1's validity, as dates.
STANDISH_VALID = ("1800-01-01", "2050-12-31")


def parse_date(text: str, name: str = "date") -> float:
    """TDB days from J2000 of an ISO date ``"YYYY-MM-DD"`` or date-time ``"YYYY-MM-DDTHH:MM[:SS]"``.

    Parameters
    ----------
    text : str
        The date, read as TDB (no time zone).
    name : str
        What the date is, named in the error message.

    Returns
    -------
    float
        TDB days from J2000 (2000-01-01T12:00:00 TDB).

    Raises
    ------
    ValueError
        Naming ``name``, for anything but such a date.

    Examples
    --------
    >>> from esail_ocp import parse_date
    >>> parse_date("2000-01-01T12:00")  # J2000 itself
    0.0
    >>> parse_date("2001-01-01T12:00")  # 2000 is a leap year
    366.0
    """
    if not isinstance(text, str):
        raise ValueError(f"{name} = {text!r} is out of range: must be an ISO date string such as '2030-01-01'")
    try:
        if not _ISO_DATE.fullmatch(text.strip()):
            raise ValueError(text)
        moment = datetime.fromisoformat(text.strip())
    except ValueError:
        raise ValueError(
            f"{name} = {text!r} is out of range: must be an ISO date 'YYYY-MM-DD' or date-time 'YYYY-MM-DDTHH:MM:SS' (TDB)"
        ) from None
    return (moment - J2000) / timedelta(days=1)


def format_date(days: float) -> str:
    """The ISO date-time (TDB, to the second) of ``days`` TDB days from J2000.

    Parameters
    ----------
    days : float
        TDB days from J2000, as :func:`parse_date` returns them.

    Returns
    -------
    str
        ``"YYYY-MM-DDTHH:MM:SS"`` (TDB).

    Examples
    --------
    >>> from esail_ocp import format_date
    >>> format_date(0.0)
    '2000-01-01T12:00:00'
    >>> format_date(0.5)
    '2000-01-02T00:00:00'
    """
    days = _validate.finite("days", days)
    try:
        return (J2000 + timedelta(seconds=round(days * 86400.0))).isoformat(timespec="seconds")
    except OverflowError:
        raise ValueError(f"days = {days!r} is out of range: its date is beyond the years 1-9999") from None


def solve_kepler(mean_anomaly, e):
    """The eccentric anomaly E of E - e sin E = M, numpy (arrays broadcast) or CasADi.

    M is first brought to [-pi, pi); then ``KEPLER_STEPS`` Halley steps from Danby's start
    E0 = M + 0.85 e sign(sin M). Returns E on M's own branch (E - M is the same on every branch).
    Machine precision for e <= ``MAX_ECCENTRICITY``.
    """
    lib = ca if _symbolic(mean_anomaly) or _symbolic(e) else np
    m = mean_anomaly - 2.0 * math.pi * lib.floor((mean_anomaly + math.pi) / (2.0 * math.pi))
    big = m + 0.85 * e * lib.sign(lib.sin(m))
    for _ in range(KEPLER_STEPS):
        f = big - e * lib.sin(big) - m
        f1 = 1.0 - e * lib.cos(big)
        f2 = e * lib.sin(big)
        big = big - 2.0 * f * f1 / (2.0 * f1 * f1 - f * f2)
    return big + (mean_anomaly - m)


def _symbolic(x) -> bool:
    """A CasADi symbol (SX, MX); a DM is a number here, checked as one."""
    return isinstance(x, (ca.SX, ca.MX))


def _times(t_days) -> np.ndarray:
    """Numeric times as a numpy number or 1-D array (a CasADi DM flattened)."""
    if isinstance(t_days, ca.DM):
        t = np.asarray(t_days, dtype=float).reshape(-1)
        return t[0] if t.size == 1 else t
    return np.asarray(t_days, dtype=float)


def _position(elements, lib):
    """Heliocentric ecliptic position [AU] of (a, e, i, node, argp, M) in radians."""
    a, e, inc, node, argp, m = elements
    big = solve_kepler(m, e)
    x_orb = a * (lib.cos(big) - e)
    y_orb = a * lib.sqrt(1.0 - e * e) * lib.sin(big)
    cw, sw, cn, sn, ci, si = lib.cos(argp), lib.sin(argp), lib.cos(node), lib.sin(node), lib.cos(inc), lib.sin(inc)
    x = (cw * cn - sw * sn * ci) * x_orb + (-sw * cn - cw * sn * ci) * y_orb
    y = (cw * sn + sw * cn * ci) * x_orb + (-sw * sn + cw * cn * ci) * y_orb
    z = (sw * si) * x_orb + (cw * si) * y_orb
    return [x, y, z]


@dataclass(frozen=True)
class Ephemeris:
    """A body on a Keplerian orbit whose elements change linearly in time.

    Parameters
    ----------
    name : str
        The body's name, shown in messages and plots.
    epoch_days : float
        TDB days from J2000 of ``elements``.
    elements : tuple
        (a [AU], e, i [deg], node [deg], argument of perihelion [deg], mean anomaly [deg]) at the
        epoch, heliocentric ecliptic J2000.
    rates_per_day : tuple
        d/dt of (a, e, i, node, argp) per day ([AU/day], [1/day], [deg/day]); zeros for a two-body orbit.
    mean_motion_deg_day : float, optional
        dM/dt; by default the two-body mean motion sqrt(mu_sun / a^3).
    valid : tuple of str, optional
        The dates (ISO) outside which the elements are not valid: a time outside is refused.
    warn_after_days : float, optional
        Warn when used farther than this from the epoch (the two-body orbit of an asteroid).

    Examples
    --------
    >>> from esail_ocp import Ephemeris
    >>> body = Ephemeris("circle", 0.0, (1.0, 0.0, 0.0, 0.0, 0.0, 0.0))  # a two-body circle at 1 AU
    >>> body.position_au(0.0).tolist()
    [1.0, 0.0, 0.0]
    >>> body.state(0.0).shape  # (x, y, z, v_x, v_y, v_z), canonical
    (6,)
    """

    name: str
    epoch_days: float
    elements: tuple
    rates_per_day: tuple = (0.0, 0.0, 0.0, 0.0, 0.0)
    mean_motion_deg_day: float | None = None
    valid: tuple | None = None
    warn_after_days: float | None = None

    def __post_init__(self) -> None:
        if len(self.elements) != 6 or len(self.rates_per_day) != 5:
            raise ValueError(
                f"elements = {self.elements!r} and rates_per_day = {self.rates_per_day!r} of {self.name!r}: "
                "must have 6 and 5 numbers"
            )
        _validate.finite(f"epoch_days of {self.name}", self.epoch_days)
        if not all(math.isfinite(float(v)) for v in (*self.elements, *self.rates_per_day)):
            raise ValueError(f"elements = {self.elements!r} of {self.name!r} are out of range: must be finite")
        # as plain floats, so that a message shows 2.0, not np.float64(2.0)
        _validate.positive(f"a_au of {self.name}", float(self.elements[0]))
        _validate.in_range(f"e of {self.name}", float(self.elements[1]), 0.0, MAX_ECCENTRICITY)

    @property
    def mean_motion(self) -> float:
        """dM/dt [deg/day]."""
        if self.mean_motion_deg_day is not None:
            return self.mean_motion_deg_day
        return math.degrees(float(self.elements[0]) ** -1.5 / TU_DAYS)

    @property
    def valid_days(self) -> tuple[float, float] | None:
        """The validity as TDB days from J2000 (the end date included whole)."""
        if self.valid is None:
            return None
        return parse_date(self.valid[0]), parse_date(self.valid[1]) + 1.0

    def check_time(self, t_days) -> None:
        """Refuse a (numeric) time outside the validity; warn far from an asteroid's epoch."""
        if _symbolic(t_days):
            return
        t = _times(t_days)
        if t.ndim > 1 or t.size == 0:
            raise ValueError(f"t_days of shape {t.shape} is out of range: must be a number or a non-empty 1-D array")
        if not np.all(np.isfinite(t)):
            raise ValueError(f"t_days = {t_days!r} is out of range: must be finite")
        span = self.valid_days
        if span is not None and (np.min(t) < span[0] or np.max(t) > span[1]):
            bad = float(np.min(t)) if np.min(t) < span[0] else float(np.max(t))
            raise ValueError(
                f"date = {format_date(bad)} is out of range for {self.name}: its elements are valid from "
                f"{self.valid[0]} to {self.valid[1]}"
            )
        if self.warn_after_days is not None and np.max(np.abs(t - self.epoch_days)) > self.warn_after_days:
            far = float(np.max(np.abs(t - self.epoch_days)))
            warnings.warn(
                f"{self.name}: two-body propagation {far:.0f} days from its elements' epoch {format_date(self.epoch_days)} "
                f"(beyond {self.warn_after_days:g}): planetary perturbations are not modelled",
                EphemerisWarning,
                stacklevel=3,
            )

    def vector(self) -> np.ndarray:
        """The body as the :data:`VECTOR_SIZE` numbers a built problem takes as a parameter:
        (epoch [days], a, e, i, node, argp, M [deg], their five rates [per day], dM/dt [deg/day])
        (:func:`ephemeris_state`), so one built problem serves any body."""
        return np.array([self.epoch_days, *self.elements, *self.rates_per_day, self.mean_motion], dtype=float)

    def elements_at(self, t_days):
        """(a, e, i, node, argp, M) at ``t_days``, angles in radians."""
        return _elements_at(self.vector(), t_days)

    def position_au(self, t_days):
        """Heliocentric ecliptic J2000 position [AU] at ``t_days`` (TDB days from J2000): (3,) or
        (3, n) for numbers, a CasADi column for a symbol."""
        self.check_time(t_days)
        if _symbolic(t_days):
            return ca.vertcat(*_position(self.elements_at(t_days), ca))
        return np.array(_position(self.elements_at(_times(t_days)), np))

    def state(self, t_days):
        """(x, y, z, v_x, v_y, v_z), canonical (AU, AU/TU), at ``t_days``: the velocity is the
        time derivative of :meth:`position_au` (element rates included), by CasADi's AD."""
        self.check_time(t_days)
        return ephemeris_state(self.vector(), t_days)

    def orbit_at(self, t_days: float):
        """The orbit of the elements at ``t_days`` (a planet's mean orbit then; an asteroid's
        two-body orbit), as a :class:`~esail_ocp.missions.orbits.KeplerOrbit`. A negative
        inclination (the Earth's tabulated -1.5e-5 deg) is the same plane as (|i|, node + 180 deg),
        the perihelion kept where the elements put it."""
        from esail_ocp.missions.orbits import KeplerOrbit

        self.check_time(t_days)
        a, e, inc, node, argp, _ = (float(v) for v in self.elements_at(float(t_days)))
        inc, node, argp = math.degrees(inc), math.degrees(node), math.degrees(argp)
        if inc < 0.0:
            inc, node, argp = -inc, node + 180.0, argp - 180.0
        return KeplerOrbit(a, e, inc, node % 360.0, argp % 360.0, self.name)

    def mean_longitude(self, t_days):
        """node + argp + M [rad] at ``t_days`` (numbers or a CasADi symbol): an angle that follows
        the body round its orbit without a jump, the reference of a cylindrical state's branch."""
        return mean_longitude(self.vector(), t_days)


#: The length of :meth:`Ephemeris.vector`.
VECTOR_SIZE = 13


def _elements_at(vector, t_days):
    """(a, e, i, node, argp, M) [AU, rad] at ``t_days`` of an :meth:`Ephemeris.vector` (numbers or symbols)."""
    dt = t_days - vector[0]
    rad = math.pi / 180.0
    return (
        vector[1] + vector[7] * dt,
        vector[2] + vector[8] * dt,
        (vector[3] + vector[9] * dt) * rad,
        (vector[4] + vector[10] * dt) * rad,
        (vector[5] + vector[11] * dt) * rad,
        (vector[6] + vector[12] * dt) * rad,
    )


def mean_longitude(vector, t_days):
    """node + argp + M [rad] at ``t_days`` of an :meth:`Ephemeris.vector`."""
    _, _, _, node, argp, m = _elements_at(vector, t_days)
    return node + argp + m


def _make_state_function() -> ca.Function:
    vector = ca.SX.sym("body", VECTOR_SIZE)
    t = ca.SX.sym("t")
    r = ca.vertcat(*_position(_elements_at(vector, t), ca))
    v = ca.jacobian(r, t) * TU_DAYS  # AU/day -> AU/TU
    return ca.Function("ephemeris_state", [vector, t], [ca.vertcat(r, v)])


_STATE_FUNCTION = _make_state_function()


def ephemeris_state(vector, t_days):
    """(x, y, z, v_x, v_y, v_z), canonical, of the body ``vector`` (:meth:`Ephemeris.vector`,
    numbers or a CasADi column) at ``t_days`` (a number, a 1-D array or a CasADi symbol): one
    definition for every body, its velocity the time derivative of its position by CasADi's AD."""
    if _symbolic(t_days) or _symbolic(vector):
        return _STATE_FUNCTION(vector, t_days)
    t = _times(t_days)
    out = np.asarray(_STATE_FUNCTION(np.asarray(vector, dtype=float), t.reshape(1, -1)), dtype=float)
    return out[:, 0] if t.ndim == 0 else out


class EphemerisWarning(UserWarning):
    """An ephemeris used where its accuracy is not known (an asteroid far from its epoch)."""


def planet_ephemeris(name: str) -> Ephemeris:
    """A planet from Standish's Table 1 (``"earth"``: the Earth-Moon barycentre), valid 1800-2050.

    Parameters
    ----------
    name : str
        ``"mercury"`` to ``"neptune"``, in any case.

    Returns
    -------
    Ephemeris
        The table's mean elements and their rates, J2000 the epoch.

    Examples
    --------
    >>> from esail_ocp import planet_ephemeris
    >>> mars = planet_ephemeris("mars")
    >>> mars.elements[:2]  # a [AU] and e at J2000 (Standish, Table 1)
    (1.52371034, 0.0933941)
    >>> mars.valid
    ('1800-01-01', '2050-12-31')
    """
    key = str(name).strip().lower()
    if key not in STANDISH_TABLE_1:
        raise ValueError(f"name = {name!r} is not a planet: must be one of {sorted(STANDISH_TABLE_1)}")
    (a, e, inc, mean_long, peri_long, node), (da, de, di, dl, dp, dn) = STANDISH_TABLE_1[key]
    per_day = 1.0 / DAYS_PER_CENTURY
    return Ephemeris(
        name="Earth-Moon barycentre" if key == "earth" else key.capitalize(),
        epoch_days=0.0,
        elements=(a, e, inc, node, peri_long - node, mean_long - peri_long),
        rates_per_day=(da * per_day, de * per_day, di * per_day, dn * per_day, (dp - dn) * per_day),
        mean_motion_deg_day=(dl - dp) * per_day,
        valid=STANDISH_VALID,
    )


def asteroid_ephemeris(row, name: str | None = None) -> Ephemeris:
    """An asteroid from a catalogue row: a two-body orbit from its epoch.

    Parameters
    ----------
    row : Mapping or pandas.Series
        A row of a catalogue (:mod:`esail_ocp.data.catalogues`) with ``epoch_mjd``, ``a_au``,
        ``e``, ``i_deg``, ``node_deg``, ``argp_deg`` and ``mean_anomaly_deg``.
    name : str, optional
        The body's name; by default the row's ``designation``.

    Returns
    -------
    Ephemeris
        Without element rates; it warns (:class:`EphemerisWarning`) when used more than
        :data:`ASTEROID_WARN_DAYS` from its epoch.

    Examples
    --------
    >>> from esail_ocp import asteroid_ephemeris
    >>> row = dict(epoch_mjd=51544.5, a_au=1.0, e=0.0, i_deg=0.0, node_deg=0.0, argp_deg=0.0, mean_anomaly_deg=0.0)
    >>> body = asteroid_ephemeris(row, "circle")
    >>> body.epoch_days  # MJD 51544.5 is J2000
    0.0
    >>> body.position_au(0.0).tolist()
    [1.0, 0.0, 0.0]
    """
    label = name or str(row.get("designation", "asteroid"))
    columns = ("epoch_mjd", "a_au", "e", "i_deg", "node_deg", "argp_deg", "mean_anomaly_deg")
    missing = [k for k in columns if k not in row]
    if missing:
        raise ValueError(
            f"row of {label!r} is out of range: it lacks {', '.join(missing)} (a catalogue row has {', '.join(columns)})"
        )
    elements = tuple(float(row[k]) for k in columns[1:])
    epoch = float(row["epoch_mjd"]) + 2400000.5 - J2000_JD
    return Ephemeris(name=label, epoch_days=epoch, elements=elements, warn_after_days=ASTEROID_WARN_DAYS)


def body_ephemeris(name: str, catalogue=None) -> Ephemeris:
    """A planet's or an asteroid's ephemeris by name or designation, as
    :func:`esail_ocp.missions.orbits.body_orbit` finds the body.

    Parameters
    ----------
    name : str
        A planet (``"mars"``; ``"earth"`` is the Earth-Moon barycentre) or a designation the
        catalogue matches (``"433 Eros"``, ``"433"``, ``"Eros"``, ``"2002 AT15"``).
    catalogue : esail_ocp.data.table.Catalogue, optional
        Where to look for an asteroid (default: the shipped MPC catalogue, whose epochs are recent).

    Returns
    -------
    Ephemeris
        A planet's (:func:`planet_ephemeris`) or the asteroid's (:func:`asteroid_ephemeris`).

    Raises
    ------
    ValueError
        If neither a planet nor exactly one catalogued body matches.

    Examples
    --------
    >>> from esail_ocp import body_ephemeris
    >>> body_ephemeris("earth").name
    'Earth-Moon barycentre'
    >>> body_ephemeris("Mars").elements[0]  # a [AU] (Standish, Table 1)
    1.52371034
    """
    if isinstance(name, str) and name.strip().lower() in STANDISH_TABLE_1:
        return planet_ephemeris(name)
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"name = {name!r} is out of range: must be a planet's name or an asteroid's designation")
    from esail_ocp.missions.orbits import _shipped_mpc

    row = (_shipped_mpc() if catalogue is None else catalogue).get(name)
    return asteroid_ephemeris(row)
