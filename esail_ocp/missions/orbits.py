"""Keplerian orbits in three dimensions: elements, states, arrival conditions and named bodies.

The first piece of the three-dimensional missions (docs/method.md, section 13): the heliocentric
ecliptic J2000 frame, canonical units inside (AU, AU/TU, mu_sun = 1), AU and degrees at the
boundary. An orbit is given by its classical elements (a, e, i, node, argument of perihelion);
its state at a true anomaly, its angular momentum and eccentricity vectors, and the conditions
that put a spacecraft on it with the anomaly free are written so that numpy arrays and CasADi
symbols both go through them.

Arrival with a free anomaly fixes five of the six state components. Written as h = h_target
(3 equations) and the eccentricity vector's components along the target's in-plane axes P, Q
equal to (e, 0) (2 equations), the conditions stay independent at e = 0, where e_vec = 0 as three
equations would not (h . e_vec = 0 always, so once h is fixed their gradients are dependent).
P is the perihelion direction. The frame (P, Q, W) is a smooth function of the elements at every
value, so an orbit given by its elements uses them as given; where an element is undefined for
the orbit itself, which matters when it is recovered from a state (:meth:`KeplerOrbit.from_state`),
the argument of perihelion of a circle is taken as 0 (P on the node line) and the node of an
orbit in the ecliptic as 0 (the x axis as node line). Any in-plane P satisfies the arrival
conditions of a circle, so the choice changes no answer.

The planets' mean orbits are Standish's J2000 elements (E. M. Standish, "Keplerian Elements for
Approximate Positions of the Major Planets", JPL Solar System Dynamics, Table 1, valid
1800-2050); the asteroids' come from the NEA catalogues (:mod:`esail_ocp.data.catalogues`).
"""

from __future__ import annotations

import difflib
import functools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from esail_ocp import _validate
from esail_ocp.models.components import cross, dot, is_symbolic

#: Standish, Table 1 (J2000 ecliptic and equinox): a [AU], e, I [deg], L [deg], long. peri. [deg],
#: long. node [deg]. "earth" is the Earth-Moon barycentre's row, as the table gives it.
STANDISH_J2000 = {
    "mercury": (0.38709927, 0.20563593, 7.00497902, 252.25032350, 77.45779628, 48.33076593),
    "venus": (0.72333566, 0.00677672, 3.39467605, 181.97909950, 131.60246718, 76.67984255),
    "earth": (1.00000261, 0.01671123, -0.00001531, 100.46457166, 102.93768193, 0.0),
    "mars": (1.52371034, 0.09339410, 1.84969142, -4.55343205, -23.94362959, 49.55953891),
    "jupiter": (5.20288700, 0.04838624, 1.30439695, 34.39644051, 14.72847983, 100.47390909),
    "saturn": (9.53667594, 0.05386179, 2.48599187, 49.95424423, 92.59887831, 113.66242448),
    "uranus": (19.18916464, 0.04725744, 0.77263783, 313.23810451, 170.95427630, 74.01692503),
    "neptune": (30.06992276, 0.00859048, 1.77004347, -55.12002969, 44.96476227, 131.78422574),
}

#: Below this eccentricity a state's perihelion is taken as undefined (argument of perihelion 0)
#: in :meth:`KeplerOrbit.from_state`: round-off level, far below any catalogued orbit's.
E_UNDEFINED_BELOW = 1e-14
#: Below this |k x h| / |h| (sin i) a state's node is taken as undefined (node 0), likewise.
SIN_I_UNDEFINED_BELOW = 1e-14


def _position_velocity_momentum(x) -> tuple[list, list, list]:
    """r, v and h = r x v of a state (6,), as lists of components (numpy or CasADi)."""
    r, v = [x[k] for k in range(3)], [x[k] for k in range(3, 6)]
    return r, v, cross(r, v)


def _unpack(vector) -> tuple:
    """(p, e, P, Q) of an orbit's 8 numbers (:meth:`KeplerOrbit.vector`), numbers or CasADi symbols."""
    return vector[0], vector[1], [vector[k] for k in range(2, 5)], [vector[k] for k in range(5, 8)]


def state_on(vector, true_anomaly_rad):
    """Position and velocity on the orbit ``vector`` = (p, e, P, Q) at a true anomaly, canonical.

    r = p / (1 + e cos f) (cos f P + sin f Q), v = (-sin f P + (e + cos f) Q) / sqrt(p).
    The orbit's numbers and the anomaly may each be numbers or CasADi symbols (a built problem's
    parameters and decision variables).

    Parameters
    ----------
    vector : array_like (8,) or CasADi column (8,)
        :meth:`KeplerOrbit.vector`.
    true_anomaly_rad : float, ndarray (n,) or CasADi scalar
        The true anomaly [rad]; an array gives one state per column.

    Returns
    -------
    ndarray (6,) or (6, n), or CasADi column (6,)
    """
    f = true_anomaly_rad
    if is_symbolic(f) and f.numel() != 1 or not is_symbolic(f) and np.ndim(f) > 1:
        raise ValueError(
            f"true_anomaly_rad of shape {getattr(f, 'shape', None)} is out of range: must be a scalar or a 1-D array"
        )
    symbolic = is_symbolic(f) or is_symbolic(vector)
    p, e, p_vec, q_vec = _unpack(vector)
    c, s = (ca.cos(f), ca.sin(f)) if symbolic else (np.cos(f), np.sin(f))
    radius = p / (1.0 + e * c)
    speed = 1.0 / p**0.5
    r = [radius * (c * p_vec[k] + s * q_vec[k]) for k in range(3)]
    v = [speed * (-s * p_vec[k] + (e + c) * q_vec[k]) for k in range(3)]
    if symbolic:
        return ca.vertcat(*r, *v)
    return np.array([float(np.squeeze(x)) for x in r + v]) if np.ndim(f) == 0 else np.vstack(r + v)


def arrival_residuals_on(vector, x) -> list:
    """The five conditions that put a state on the orbit ``vector``, the anomaly free.

    h(x) - sqrt(p) W (3), W = P x Q, and the eccentricity vector's components along P and Q minus
    (e, 0) (2): all zero exactly when x lies on the orbit, independent also at e = 0
    (docs/method.md, section 13).

    Parameters
    ----------
    vector : array_like (8,) or CasADi column (8,)
        :meth:`KeplerOrbit.vector`.
    x : ndarray (6,) or CasADi column (6,)
        The state (r, v), canonical.

    Returns
    -------
    list of 5 floats or CasADi scalars
    """
    r, v, h = _position_velocity_momentum(x)
    symbolic = is_symbolic(x) or is_symbolic(vector)
    radius = dot(r, r) ** 0.5 if symbolic else math.sqrt(float(dot(r, r)))
    # e_vec = v x h - r / |r| (mu = 1)
    vxh = cross(v, h)
    e_vec = [vxh[k] - r[k] / radius for k in range(3)]
    p, e, p_vec, q_vec = _unpack(vector)
    w_vec = cross(p_vec, q_vec)
    root_p = p**0.5
    return [h[k] - root_p * w_vec[k] for k in range(3)] + [dot(e_vec, p_vec) - e, dot(e_vec, q_vec)]


def plane_residuals_on(vector, x) -> list:
    """The two conditions that put a state in the plane of the orbit ``vector``: h(x) . P = h(x) . Q = 0.

    They hold for a flight in the plane in either sense (h along W or against it); a mission
    that wants the orbit's sense adds h(x) . W > 0.

    Returns
    -------
    list of 2 floats or CasADi scalars
    """
    _, _, h = _position_velocity_momentum(x)
    _, _, p_vec, q_vec = _unpack(vector)
    return [dot(h, p_vec), dot(h, q_vec)]


@dataclass(frozen=True)
class KeplerOrbit:
    """A heliocentric Keplerian orbit by its classical elements (J2000 ecliptic).

    Parameters
    ----------
    a_au : float
        Semi-major axis [AU], > 0.
    e : float
        Eccentricity, in [0, 1) (closed orbits only). The perihelion a_au (1 - e) must be at least
        :data:`esail_ocp._validate.PERIHELION_FLOOR_AU`, the Sun's radius.
    i_deg : float
        Inclination to the ecliptic [deg], in [0, 180].
    node_deg : float
        Longitude of the ascending node [deg], any finite value (where i = 0 or 180 deg it only
        turns the in-plane axes P, Q, with the argument of perihelion).
    argp_deg : float
        Argument of perihelion [deg], any finite value (where e = 0 it only sets P, which the
        arrival conditions of a circle do not depend on).
    name : str
        A label ("mars", "433 Eros", ...); empty for an orbit given by its elements.

    Examples
    --------
    An orbit by its elements; the semi-latus rectum is p = a (1 - e^2):

    >>> from esail_ocp import KeplerOrbit
    >>> orbit = KeplerOrbit(a_au=1.5, e=0.1, i_deg=2.0, name="an example")
    >>> round(orbit.p_au, 6)
    1.485

    Mars's J2000 mean orbit (Standish's Table 1: a = 1.52371034 AU, e = 0.09339410):

    >>> from esail_ocp.missions import planet
    >>> mars = planet("mars")
    >>> round(mars.a_au, 8), round(mars.e, 8)
    (1.52371034, 0.0933941)
    """

    a_au: float
    e: float
    i_deg: float = 0.0
    node_deg: float = 0.0
    argp_deg: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "a_au", _validate.positive("a_au", self.a_au))
        object.__setattr__(self, "e", _validate.in_range("e", self.e, 0.0, 1.0, high_open=True))
        object.__setattr__(self, "i_deg", _validate.in_range("i_deg", self.i_deg, 0.0, 180.0))
        for name in ("node_deg", "argp_deg"):
            object.__setattr__(self, name, _validate.finite(name, getattr(self, name), "a finite angle in degrees"))
        # An orbit through the Sun is no problem to pose: the culprit is a_au when the orbit's
        # circle would already be inside it, else e.
        culprit = "a_au" if self.a_au < _validate.PERIHELION_FLOOR_AU else "e"
        _validate.outside_sun(culprit, getattr(self, culprit), self.a_au * (1.0 - self.e), "the perihelion a_au (1 - e)")

    @property
    def p_au(self) -> float:
        """Semi-latus rectum a (1 - e^2) [AU]."""
        return self.a_au * (1.0 - self.e**2)

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The orbit's frame (P, Q, W): perihelion direction, its 90-deg advance, orbit normal.

        Returns
        -------
        tuple of ndarray (3,)
            P, Q, W (W = h / |h|), a right-handed orthonormal frame, smooth in the elements
            everywhere (docs/method.md, section 13).
        """
        i = math.radians(self.i_deg)
        node = math.radians(self.node_deg)
        argp = math.radians(self.argp_deg)
        cO, sO, ci, si, cw, sw = math.cos(node), math.sin(node), math.cos(i), math.sin(i), math.cos(argp), math.sin(argp)
        p = np.array([cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si])
        q = np.array([-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si])
        w = np.array([sO * si, -cO * si, ci])
        return p, q, w

    def angular_momentum(self) -> np.ndarray:
        """h = r x v = sqrt(p) W (canonical, mu = 1)."""
        return math.sqrt(self.p_au) * self.axes()[2]

    def eccentricity_vector(self) -> np.ndarray:
        """e_vec = e P (canonical: dimensionless)."""
        return self.e * self.axes()[0]

    def vector(self) -> np.ndarray:
        """The orbit as the 8 numbers (p, e, P, Q) its states and arrival conditions are written in
        (:func:`state_on`, :func:`arrival_residuals_on`): what a built problem takes as a parameter."""
        p_vec, q_vec, _ = self.axes()
        return np.concatenate([[self.p_au, self.e], p_vec, q_vec])

    def state(self, true_anomaly_rad):
        """Position and velocity at a true anomaly, canonical (:func:`state_on`).

        Parameters
        ----------
        true_anomaly_rad : float, ndarray (n,) or CasADi scalar
            The true anomaly [rad]; an array gives one state per column.

        Returns
        -------
        ndarray (6,) or (6, n), or CasADi column (6,)
        """
        return state_on(self.vector(), true_anomaly_rad)

    def arrival_residuals(self, x) -> list:
        """The five conditions that put a state on this orbit, the anomaly free (:func:`arrival_residuals_on`)."""
        return arrival_residuals_on(self.vector(), x)

    def plane_residuals(self, x) -> list:
        """The two conditions that put a state in this orbit's plane (:func:`plane_residuals_on`)."""
        return plane_residuals_on(self.vector(), x)

    def anomaly_of(self, x) -> float:
        """The true anomaly [rad] of the point of this orbit nearest in direction to the state's
        position: atan2(r . Q, r . P) (for a state on the orbit, its own anomaly)."""
        p_vec, q_vec, _ = self.axes()
        r = np.asarray(x, dtype=float)[:3]
        return float(math.atan2(float(r @ q_vec), float(r @ p_vec)))

    @classmethod
    def from_state(cls, x, name: str = "") -> KeplerOrbit:
        """The osculating orbit of a state.

        Where an element is undefined for the orbit (module docstring), it is taken as 0: the
        argument of perihelion of a circle (e < :data:`E_UNDEFINED_BELOW`), the node of an orbit in
        the ecliptic (sin i < :data:`SIN_I_UNDEFINED_BELOW`), the other angle then measured from
        the axis chosen, so the orbit's frame is the state's to round-off.

        Parameters
        ----------
        x : array_like (6,)
            The state (r, v), canonical.
        name : str
            The label of the orbit returned.

        Returns
        -------
        KeplerOrbit

        Raises
        ------
        ValueError
            If the state is not 6 finite numbers, is at the Sun, or is not on a closed orbit
            (e >= 1 or a zero angular momentum).
        """
        x = np.asarray(x, dtype=float)
        if x.shape != (6,) or not np.all(np.isfinite(x)):
            raise ValueError(f"x = {x!r} is out of range: must be 6 finite numbers (r, v), canonical")
        r, v = x[:3], x[3:]
        radius = float(np.linalg.norm(r))
        h = np.cross(r, v)
        h_norm = float(np.linalg.norm(h))
        if radius == 0.0 or h_norm == 0.0:
            raise ValueError(f"x = {x!r} is out of range: not on a closed orbit (|r| = {radius:.3g}, |h| = {h_norm:.3g})")
        e_vec = np.cross(v, h) - r / radius
        e = float(np.linalg.norm(e_vec))
        if e >= 1.0:
            raise ValueError(f"x = {x!r} is out of range: not on a closed orbit (e = {e:.6g})")
        a = (h_norm**2) / (1.0 - e**2)
        n_vec = np.array([-h[1], h[0], 0.0])  # k x h, along the ascending node
        n_norm = float(np.linalg.norm(n_vec))
        i = math.degrees(math.atan2(n_norm, h[2]))  # accurate near 0 and 180 deg, where acos is not
        if n_norm < SIN_I_UNDEFINED_BELOW * h_norm:  # in the ecliptic: the x axis as the node line
            node, n_hat = 0.0, np.array([1.0, 0.0, 0.0])
        else:
            n_hat = n_vec / n_norm
            node = math.degrees(math.atan2(n_hat[1], n_hat[0]))
        if e < E_UNDEFINED_BELOW:
            argp = 0.0
        else:
            # the angle from the node line to the perihelion, measured about h
            argp = math.degrees(math.atan2(float(np.dot(np.cross(n_hat, e_vec), h)) / h_norm, float(np.dot(n_hat, e_vec))))
        return cls(a, e, i, node % 360.0, argp % 360.0, name)


def planet(name: str) -> KeplerOrbit:
    """A planet's J2000 mean orbit by name (:data:`STANDISH_J2000`), e.g. ``planet("mars")``.

    The Earth's tabulated inclination is -1.531e-5 deg; a negative inclination is the same plane
    as (``|i|``, node + 180 deg), and the argument of perihelion is then the longitude of perihelion
    minus that node, so the perihelion stays where the table puts it.

    Parameters
    ----------
    name : str
        "mercury" to "neptune", any case ("earth": the Earth-Moon barycentre's row).

    Returns
    -------
    KeplerOrbit
        Named by the lower-case key (``"mars"``).

    Raises
    ------
    ValueError
        For an unknown name, with the nearest known names.

    Examples
    --------
    >>> from esail_ocp import planet
    >>> mars = planet("Mars")
    >>> mars.name, mars.a_au, mars.e  # Standish, Table 1
    ('mars', 1.52371034, 0.0933941)
    """
    key = _known_key(name)
    a, e, inc, _, varpi, node = STANDISH_J2000[key]
    if inc < 0.0:
        inc, node = -inc, node + 180.0
    return KeplerOrbit(a, e, inc, node % 360.0, (varpi - node) % 360.0, key)


def _known_key(name) -> str:
    if not isinstance(name, str):
        raise ValueError(f"name = {name!r} is out of range: must be a planet's name, one of {sorted(STANDISH_J2000)}")
    key = name.strip().lower()
    if key not in STANDISH_J2000:
        near = difflib.get_close_matches(key, list(STANDISH_J2000), n=3, cutoff=0.5)
        hint = f"; nearest: {', '.join(near)}" if near else ""
        raise ValueError(f"name = {name!r} is not a known planet: must be one of {sorted(STANDISH_J2000)}{hint}")
    return key


def body_orbit(name: str, catalogue=None) -> KeplerOrbit:
    """A planet's J2000 mean orbit, or an asteroid's catalogued one, by name or designation.

    Parameters
    ----------
    name : str
        A planet ("mars") or a designation the catalogue matches ("433 Eros", "433", "Eros",
        "2002 AT15").
    catalogue : esail_ocp.data.table.Catalogue, optional
        Where to look for an asteroid (default: the shipped MPC catalogue).

    Returns
    -------
    KeplerOrbit
        Named after the planet, or the body's designation; an asteroid's elements are the
        catalogue's, at its epoch.

    Raises
    ------
    ValueError
        If neither a planet nor exactly one catalogued body matches; an unknown planet-like
        name lists the nearest planets.

    Examples
    --------
    >>> from esail_ocp import body_orbit
    >>> body_orbit("venus").a_au  # Standish, Table 1
    0.72333566
    >>> eros = body_orbit("433 Eros")  # from the shipped MPC catalogue
    >>> eros.name, round(eros.a_au, 3)
    ('433 Eros', 1.458)
    """
    if isinstance(name, str) and name.strip().lower() in STANDISH_J2000:
        return planet(name)
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"name = {name!r} is out of range: must be a planet's name or an asteroid's designation")
    cat = _shipped_mpc() if catalogue is None else catalogue
    try:
        row = cat.get(name)
    except ValueError as exc:
        near = difflib.get_close_matches(name.strip().lower(), list(STANDISH_J2000), n=3, cutoff=0.6)
        hint = f" (nearest planets: {', '.join(near)})" if near else ""
        raise ValueError(f"{exc}{hint}") from None
    return KeplerOrbit(
        float(row["a_au"]),
        float(row["e"]),
        float(row["i_deg"]),
        float(row["node_deg"]),
        float(row["argp_deg"]),
        row["designation"],
    )


@functools.lru_cache(maxsize=1)
def _shipped_mpc():
    """The shipped MPC catalogue, read once per process (about 2 s)."""
    from esail_ocp.data.catalogues import read_catalogue

    return read_catalogue("mpc")
