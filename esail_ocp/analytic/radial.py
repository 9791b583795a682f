"""Purely radial thrust: the energy plane and the potential well, in closed form.

Mengali, Quarta & Aliasi 2012 ("A graphical approach to electric sail mission design with radial
thrust") map the motion of an E-sail with outward radial thrust onto the energy plane. With the
thrust radial, the angular momentum sqrt(mu p0) is conserved and the first integral (their
Eq. (7)) gives the osculating energy as a function of the Sun distance alone. They take the thrust
law a0 (1 AU / r); this module takes any exponent kappa, a0 (1 AU / r)^kappa, so that the package
default 7/6 (Mengali, Quarta & Janhunen 2008, Eq. (9)) is covered too.

Dimensionless variables (paper Eq. (13)), with r0 the Sun distance at switch-on:

    x = log(r / r0),   E~ = E / (mu / r0),   E~_w = E_w / (mu / r0).

Generalised energy line (Eq. (14) for kappa = 1), in canonical units (mu = 1, r_earth = 1 AU):

    E~(x) = E~0 + b g(x),   b = beta r0^(2 - kappa),   g(x) = (exp((1 - kappa) x) - 1) / (1 - kappa)

(g(x) = x for kappa = 1, so the "line" is straight only then), and the well boundary (Eq. (15)),
which does not depend on kappa:

    E~_w(x) = c exp(-2 x) / 2 - exp(-x),   c = 1 + e0 cos(theta0) = p0 / r0.

The motion is allowed where F(x) = E~(x) - E~_w(x) = r0 v_r^2 / 2 >= 0 (Eq. (16)). Everything
else follows from F:

* the minimum acceleration to escape, beta* (Eqs. (17)-(21)), is the smallest slope b for which
  F > 0 for every x > 0, i.e. b* = sup_{x > 0} (E~_w(x) - E~0) / g(x); where the supremum is an
  interior maximum, F is tangent to zero at x_t (the point P_t);
* the aphelion below beta* (Fig. 4) is the first positive root of F;
* reaching a Keplerian orbit of energy E~_k with the sail jettisoned once (sections 4-5): the
  target orbit has the parking orbit's semilatus rectum, so it is the horizontal segment E~ = E~_k
  between its perihelion and aphelion x_a. If x_a <= x_t the cheapest energy line ends on the well
  at x_a (Eqs. (28), (32), (39)); otherwise the slope cannot go below b*, and that value is an
  infimum, approached as the flight time grows without bound (Eqs. (29), (33), (40);
  docs/method.md, section 9);
* flight times follow by quadrature of dt = dr / v_r with v_r = sqrt(2 F / r0).

Everything here is plain numpy/scipy: no CasADi, no plotting.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import pandas as pd
from scipy.integrate import IntegrationWarning, quad
from scipy.optimize import brentq

from esail_ocp import _validate
from esail_ocp.constants import TU_DAYS, canonical_to_mm_s2, mm_s2_to_canonical
from esail_ocp.models.esail import KAPPA_DEFAULT

#: Largest log-distance x = log(r / r0) searched for tangency points and roots (r up to ~3e6 r0).
X_MAX = 15.0
#: Grid points on (0, X_MAX] used to bracket the global maximum and the first root.
GRID_POINTS = 30001
#: Largest thrust-law exponent accepted by the analysis.
KAPPA_MAX = 3.0
#: Largest period ratio accepted (the target's aphelion stays within exp(X_MAX) r0).
RATIO_MAX = 1e6
#: Largest hyperbolic excess speed accepted, km/s.
V_INF_MAX_KM_S = 1000.0
#: Parking-orbit semimajor axes accepted, AU.
A_AU_RANGE = (1e-3, 1e3)


def _kappa(kappa) -> float:
    return _validate.in_range("kappa", kappa, 0.0, KAPPA_MAX, low_open=True)


def parse_ratio(ratio) -> float:
    """A period ratio T_k / T_0 given as a number (1.5) or a string ("3:2", "1.5").

    Raises
    ------
    ValueError
        If ``ratio`` is not a finite positive number or a ``"p:q"`` pair of positive integers.
    """
    if isinstance(ratio, str):
        text = ratio.strip()
        if ":" in text:
            parts = text.split(":")
            try:
                p, q = (int(s) for s in parts)
            except ValueError:
                raise ValueError(f"ratio = {ratio!r} is malformed: must be 'p:q' with positive integers, or a number") from None
            if len(parts) != 2 or p <= 0 or q <= 0:
                raise ValueError(f"ratio = {ratio!r} is out of range: p and q in 'p:q' must be positive integers")
            return p / q
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"ratio = {ratio!r} is malformed: must be 'p:q' with positive integers, or a number") from None
        return _validate.positive("ratio", value)
    return _validate.positive("ratio", ratio)


def ratio_label(ratio: float) -> str:
    """``"3:2"`` for 1.5, ``"3"`` for 3.0: the closest fraction with a small denominator."""
    frac = Fraction(ratio).limit_denominator(12)
    if abs(float(frac) - ratio) > 1e-9:
        return f"{ratio:g}"
    return f"{frac.numerator}" if frac.denominator == 1 else f"{frac.numerator}:{frac.denominator}"


@dataclass(frozen=True)
class ParkingOrbit:
    """The heliocentric orbit the E-sail is switched on from.

    Parameters
    ----------
    a_au : float
        Semimajor axis in AU, finite and > 0; 1 AU by default.
    e0 : float
        Eccentricity in [0, 1).
    theta0_deg : float
        Polar angle at switch-on, from the perihelion (paper Eq. (6)), in degrees, finite; taken
        modulo 360. Ignored (0) on a circular orbit.

    Examples
    --------
    The 1 AU circle's period is one sidereal year (Kepler's third law, 2 pi TU):

    >>> from esail_ocp import ParkingOrbit
    >>> round(ParkingOrbit(a_au=1.0, e0=0.0).period_days(), 2)
    365.26

    An elliptic parking orbit, the sail switched on at perihelion:

    >>> ParkingOrbit(a_au=1.0, e0=0.2, theta0_deg=0.0).r0_au
    0.8
    """

    a_au: float = 1.0
    e0: float = 0.0
    theta0_deg: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "a_au", _validate.in_range("a_au", self.a_au, *A_AU_RANGE, low_open=True))
        object.__setattr__(self, "e0", _validate.in_range("e0", self.e0, 0.0, 1.0, high_open=True))
        theta = _validate.in_range("theta0_deg", self.theta0_deg, -math.inf, math.inf)
        object.__setattr__(self, "theta0_deg", 0.0 if self.e0 == 0.0 else theta % 360.0)

    @property
    def p0_au(self) -> float:
        """Semilatus rectum a (1 - e0^2), AU."""
        return self.a_au * (1.0 - self.e0**2)

    @property
    def c(self) -> float:
        """1 + e0 cos(theta0) = p0 / r0, the parameter of the well boundary (Eq. (15))."""
        return 1.0 + self.e0 * math.cos(math.radians(self.theta0_deg))

    @property
    def r0_au(self) -> float:
        """Sun distance at switch-on, Eq. (6)."""
        return self.p0_au / self.c

    @property
    def energy0(self) -> float:
        """Dimensionless parking-orbit energy E~0 = (e0^2 - 1) / (2 c), Eq. (14) at x = 0."""
        return (self.e0**2 - 1.0) / (2.0 * self.c)

    @property
    def is_circular(self) -> bool:
        return self.e0 == 0.0

    def state(self) -> np.ndarray:
        """Canonical state (r, theta, v_r, v_theta) at switch-on, Eq. (6) and h = sqrt(p0)."""
        th = math.radians(self.theta0_deg)
        v_r = self.e0 * math.sin(th) / math.sqrt(self.p0_au)
        return np.array([self.r0_au, th, v_r, math.sqrt(self.p0_au) / self.r0_au])

    def period_days(self) -> float:
        """Orbital period 2 pi a^(3/2), days."""
        return 2.0 * math.pi * self.a_au**1.5 * TU_DAYS

    def to_dict(self) -> dict:
        return {"a_au": self.a_au, "e0": self.e0, "theta0_deg": self.theta0_deg}


# -- the energy plane ------------------------------------------------------------------------------
def work(x, kappa: float = KAPPA_DEFAULT):
    """g(x) = int_0^x exp((1 - kappa) s) ds: the thrust work per unit slope b, dimensionless.

    Equals x for kappa = 1 (Eq. (9)); accepts numpy arrays.
    """
    x = np.asarray(x, dtype=float)
    if abs(1.0 - kappa) < 1e-12:
        return x
    return np.expm1((1.0 - kappa) * x) / (1.0 - kappa)


def well_energy(x, orbit: ParkingOrbit):
    """Potential-well boundary E~_w(x), Eq. (15)."""
    x = np.asarray(x, dtype=float)
    return 0.5 * orbit.c * np.exp(-2.0 * x) - np.exp(-x)


def slope(beta: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT) -> float:
    """b = beta r0^(2 - kappa): the slope of the energy line (beta r0 / r_earth in Eq. (14))."""
    return beta * orbit.r0_au ** (2.0 - kappa)


def beta_from_slope(b: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT) -> float:
    """Inverse of :func:`slope`."""
    return b * orbit.r0_au ** (kappa - 2.0)


def energy_line(x, beta: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT):
    """Osculating energy E~(x) under thrust, Eq. (14) generalised to any kappa."""
    return orbit.energy0 + slope(beta, orbit, kappa) * work(x, kappa)


def _gap0(x, orbit: ParkingOrbit):
    """E~0 - E~_w(x), written so that it keeps its digits for small x."""
    x = np.asarray(x, dtype=float)
    at_zero = orbit.e0**2 * math.sin(math.radians(orbit.theta0_deg)) ** 2 / (2.0 * orbit.c)
    return at_zero - (0.5 * orbit.c * np.expm1(-2.0 * x) - np.expm1(-x))


def radial_speed_squared(x, b: float, orbit: ParkingOrbit, kappa: float, energy_shift: float = 0.0):
    """v_r^2 (canonical) at x on an energy curve E~0 + energy_shift + b g(x): 2 F(x) / r0."""
    return 2.0 * (_gap0(x, orbit) + energy_shift + b * work(x, kappa)) / orbit.r0_au


def radial_acceleration(r_au, beta: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT):
    """r'' under thrust, Eq. (4) generalised: (p0 / r - 1) / r^2 + beta r^-kappa, canonical."""
    r = np.asarray(r_au, dtype=float)
    return (orbit.p0_au / r - 1.0) / r**2 + beta * r ** (-kappa)


@dataclass(frozen=True)
class Tangency:
    """The critical energy line of Eq. (17): the least slope that never meets the well again.

    Attributes
    ----------
    beta_star : float
        Minimum dimensionless characteristic acceleration to escape, Eq. (19)-(20).
    x_t : float or None
        log(r_t / r0) of the tangency point P_t (Eq. (20)); None when the supremum is reached only
        as r -> infinity (possible for kappa > 1, where the total thrust work is finite).
    energy_t : float or None
        E~ at P_t.
    """

    beta_star: float
    x_t: float | None
    energy_t: float | None
    r0_au: float

    @property
    def r_t_au(self) -> float | None:
        """Radius of the unstable non-Keplerian circular orbit at P_t, Eq. (21)."""
        return None if self.x_t is None else self.r0_au * math.exp(self.x_t)

    @property
    def a0_star_mm_s2(self) -> float:
        return float(canonical_to_mm_s2(self.beta_star))


def _ratio(x, orbit: ParkingOrbit, kappa: float):
    """h(x) = (E~_w(x) - E~0) / g(x): the slope of the energy line from P0 through the well at x."""
    return -_gap0(x, orbit) / work(x, kappa)


def _max_ratio(orbit: ParkingOrbit, kappa: float, x_hi: float = X_MAX) -> tuple[float, float | None]:
    """Supremum of h over (0, x_hi) and where it is reached.

    Candidates: the grid maximum polished by Brent's method on dh/dx = 0 (the tangency condition,
    Eq. (17)); the limit x -> 0+ when the switch-on is at an apsis (v_r0 = 0: h -> 1 - c, the
    tangency is at P0 itself); and, for the whole half-line with kappa > 1, the limit
    r -> infinity, -E~0 (kappa - 1), where the finite total work of the law decides (returned
    with x = None). With x_hi < X_MAX the value at x_hi itself is a candidate too (h rising all
    the way), returned with x = x_hi.
    """
    xs = np.linspace(x_hi / GRID_POINTS, x_hi, GRID_POINTS)
    ratio = _ratio(xs, orbit, kappa)
    i = int(np.argmax(ratio))
    best, x_best = float(ratio[i]), float(xs[i])
    if 0 < i < GRID_POINTS - 1:

        def condition(x):
            # numerator of dh/dx
            dw = -orbit.c * math.exp(-2.0 * x) + math.exp(-x)
            return dw * float(work(x, kappa)) + float(_gap0(x, orbit)) * math.exp((1.0 - kappa) * x)

        lo, hi = xs[i - 1], xs[i + 1]
        if condition(lo) * condition(hi) < 0:
            x_best = brentq(condition, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
            best = float(_ratio(x_best, orbit, kappa))
    if abs(float(_gap0(0.0, orbit))) < 1e-15:  # v_r0 = 0 (sin(theta0) = 0 up to round-off)
        at_zero = 1.0 - orbit.c  # lim h(x), x -> 0+, when E~0 = E~_w(0)
        if at_zero >= best:
            best, x_best = at_zero, 0.0
    if x_hi >= X_MAX and (i == GRID_POINTS - 1 or kappa > 1.0):
        at_infinity = -orbit.energy0 * (kappa - 1.0) if kappa > 1.0 else best
        if at_infinity >= best or i == GRID_POINTS - 1:
            return max(at_infinity, best), None
    return best, x_best


def tangency(orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT) -> Tangency:
    """beta*, x_t and E~_t for a parking orbit and switch-on angle (Eqs. (17)-(21), Fig. 7).

    beta* is the supremum over x > 0 of (E~_w - E~0) / g (see :func:`_max_ratio`). x_t is None when
    the supremum is reached only as r -> infinity (kappa > 1, e.g. kappa >= 2 from a circle), and
    0 when the tangency is at P0 itself (switch-on at the aphelion of an eccentric orbit, where the
    thrust must at once balance the inward pull: beta* r0^(2 - kappa) = e0).
    """
    kappa = _kappa(kappa)
    b_star, x_t = _max_ratio(orbit, kappa)
    if x_t is None:
        return Tangency(beta_from_slope(b_star, orbit, kappa), None, None, orbit.r0_au)
    return Tangency(beta_from_slope(b_star, orbit, kappa), float(x_t), float(well_energy(x_t, orbit)), orbit.r0_au)


def beta_star_min(a_au: float, e0: float, kappa: float = KAPPA_DEFAULT) -> tuple[float, float]:
    """min over theta0 of beta*(p0, e0, theta0) and the theta0 [deg] where it is reached (Fig. 8).

    The paper finds the minimum at theta0 = 0 (switch-on at perihelion); this searches
    theta0 in [0, 180] deg on a 1-degree grid and returns the grid minimum, so that claim is tested,
    not assumed.
    """
    thetas = np.arange(0.0, 181.0, 1.0)
    betas = [tangency(ParkingOrbit(a_au, e0, th), kappa).beta_star for th in thetas]
    i = int(np.argmin(betas))
    return float(betas[i]), float(thetas[i])


def aphelion(beta: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT) -> float | None:
    """Farthest distance [AU] reached with the thrust on, for beta below beta* (Fig. 4(a)).

    The first positive root of F(x) = E~(x) - E~_w(x) (the point P_a). Returns None when
    beta >= beta*: the spacecraft then escapes or, at beta*, creeps towards r_t for ever.
    """
    beta = _validate.positive("beta", beta)
    kappa = _kappa(kappa)
    tan = tangency(orbit, kappa)
    if beta >= tan.beta_star:
        return None
    if tan.x_t == 0.0:
        return orbit.r0_au  # switched on at the aphelion and too weak to hold it: falls inwards at once
    b = slope(beta, orbit, kappa)
    top = tan.x_t if tan.x_t is not None else X_MAX
    xs = np.linspace(top / GRID_POINTS, top, GRID_POINTS)
    F = _gap0(xs, orbit) + b * work(xs, kappa)
    k = int(np.argmax(F < 0))
    if F[k] >= 0:
        return None
    lo = xs[k - 1] if k > 0 else 0.0

    def f(x):
        return float(_gap0(x, orbit) + b * work(x, kappa))

    return orbit.r0_au * math.exp(brentq(f, max(lo, 1e-300), xs[k], xtol=1e-15))


def escape_distance(beta: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT, v_inf_km_s: float = 0.0) -> float | None:
    """Sun distance [AU] at which the energy reaches V_inf^2 / 2 with the thrust on.

    Eq. (24) (V_inf = 0) and Eq. (25), generalised to any kappa. None if beta <= beta* (the energy
    line meets the well first) or, for kappa > 1, if the finite total work cannot supply it.
    """
    beta = _validate.positive("beta", beta)
    kappa = _kappa(kappa)
    v_inf = _validate.in_range("v_inf_km_s", v_inf_km_s, 0.0, V_INF_MAX_KM_S)
    if beta <= tangency(orbit, kappa).beta_star:
        return None
    x = _x_for_work((_target_energy_vinf(v_inf, orbit) - orbit.energy0) / slope(beta, orbit, kappa), kappa)
    return None if x is None else orbit.r0_au * math.exp(x)


def _target_energy_vinf(v_inf_km_s: float, orbit: ParkingOrbit) -> float:
    from esail_ocp.constants import VU_M_S

    v = v_inf_km_s * 1e3 / VU_M_S
    return 0.5 * v * v * orbit.r0_au


def _x_for_work(G: float, kappa: float) -> float | None:
    """x with g(x) = G, or None if the finite total work (kappa > 1) is less than G."""
    if abs(1.0 - kappa) < 1e-12:
        return G
    arg = 1.0 + (1.0 - kappa) * G
    if arg <= 0.0:
        return None
    return math.log1p((1.0 - kappa) * G) / (1.0 - kappa)


# -- flight times by quadrature -----------------------------------------------------------------
def _leg_time(x_from: float, x_to: float, b: float, orbit: ParkingOrbit, kappa: float, energy_shift: float = 0.0) -> float:
    """Time [TU] to move monotonically from x_from to x_to where v_r^2 = 2 F / r0 > 0 in between.

    dt = r0 exp(x) dx / |v_r|. The substitution x = x_from + (x_to - x_from)(1 - cos s) / 2 cancels
    the inverse-square-root singularity at either end where v_r = 0 (a turning point), so quad sees
    a smooth integrand.
    """
    if x_to == x_from:
        return 0.0
    half = 0.5 * (x_to - x_from)

    def integrand(s):
        x = x_from + half * (1.0 - math.cos(s))
        v2 = float(radial_speed_squared(x, b, orbit, kappa, energy_shift))
        if v2 <= 0.0:
            # only at an end point, where sin(s) = 0 too; the limit is finite, take a neighbour
            return 0.0
        return orbit.r0_au * math.exp(x) * abs(half) * math.sin(s) / math.sqrt(v2)

    value, _ = quad(integrand, 0.0, math.pi, limit=400, epsabs=0.0, epsrel=1e-12)
    return value


def _perihelion_x(b: float, orbit: ParkingOrbit, kappa: float) -> float:
    """First root of F for x < 0 (where an inward-moving start turns round)."""

    def f(x):
        return float(_gap0(x, orbit) + b * work(x, kappa))

    lo = -1e-6
    while f(lo) > 0:
        lo *= 2.0
        if lo < -X_MAX:
            raise ValueError("no perihelion found under thrust")
    return brentq(f, lo, 0.0, xtol=1e-15)


def powered_time_days(beta: float, r_end_au: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT) -> float:
    """Time [days] from switch-on to the first arrival at ``r_end_au`` with the thrust always on.

    Quadrature of the radial motion (Eqs. (1) and (7)). A start with v_r < 0 (theta0 in
    (180, 360) deg) first falls to its perihelion and back, which is included.

    Raises
    ------
    ValueError
        If ``r_end_au`` is not beyond the start, or the thrust-on motion never gets there
        (the energy line meets the well first).
    """
    beta = _validate.positive("beta", beta)
    kappa = _kappa(kappa)
    r_end = _validate.positive("r_end_au", r_end_au)
    if r_end <= orbit.r0_au:
        raise ValueError(f"r_end_au = {r_end_au!r} is out of range: must be beyond the switch-on distance {orbit.r0_au:g} AU")
    x_end = math.log(r_end / orbit.r0_au)
    r_a = aphelion(beta, orbit, kappa)
    if r_a is not None and r_a < r_end * (1 - 1e-12):
        raise ValueError(f"r_end_au = {r_end_au!r} is not reached with beta = {beta!r}: the thrust-on aphelion is {r_a:.6g} AU")
    b = slope(beta, orbit, kappa)
    t = _leg_time(0.0, x_end, b, orbit, kappa)
    if orbit.state()[2] < 0.0:
        t += 2.0 * _leg_time(_perihelion_x(b, orbit, kappa), 0.0, b, orbit, kappa)
    return t * TU_DAYS


def coast_time_days(r_from_au: float, r_to_au: float, energy: float, orbit: ParkingOrbit, outbound: bool = True) -> float:
    """Keplerian coast time [days] from r_from (moving out if ``outbound``) to the first r_to.

    The coast keeps the parking orbit's angular momentum and the dimensionless energy ``energy``;
    an inward target is reached after passing the aphelion (if the coast starts outbound).
    """
    x0 = math.log(r_from_au / orbit.r0_au)
    x1 = math.log(r_to_au / orbit.r0_au)
    shift = energy - orbit.energy0  # constant energy: F = gap0 + shift

    def f(x):
        return float(_gap0(x, orbit) + shift)

    if x1 >= x0 and outbound:
        return _leg_time(x0, x1, 0.0, orbit, 1.0, shift) * TU_DAYS
    # go up to the coast's aphelion, then down to the target
    hi = max(x0, 1e-9)
    while f(hi) > 0:
        hi = 2.0 * hi + 1e-3
        if hi > X_MAX:
            raise ValueError("the coast orbit is not closed: no aphelion")
    x_a = brentq(f, x0 if f(x0) > 0 else x0 - 1e-12, hi, xtol=1e-15) if f(x0) > 0 else x0
    t = _leg_time(x0, x_a, 0.0, orbit, 1.0, shift) + _leg_time(x1, x_a, 0.0, orbit, 1.0, shift)
    return t * TU_DAYS


def escape_beta_for_time(tf_days: float, orbit: ParkingOrbit, kappa: float = KAPPA_DEFAULT, v_inf_km_s: float = 0.0) -> float:
    """The least beta that reaches the energy V_inf^2 / 2 within ``tf_days`` with the thrust on.

    The thrust-on time to escape falls monotonically from infinity at beta* as beta grows, so
    this is the root of time(beta) = tf_days (Brent's method on the quadrature). It tends to
    beta* from above as tf_days grows: the infimum of docs/method.md, section 9.
    """
    tf_days = _validate.positive("tf_days", tf_days)
    tan = tangency(orbit, kappa)

    def time_at(beta):
        r_e = escape_distance(beta, orbit, kappa, v_inf_km_s)
        return math.inf if r_e is None else powered_time_days(beta, r_e, orbit, kappa)

    lo = tan.beta_star * (1.0 + 1e-12)
    hi = 2.0 * tan.beta_star
    with warnings.catch_warnings():
        # Right next to beta* the thrust-on time is huge and quad warns about round-off; those
        # trial points only bracket the root, the root itself lies where the time is tf_days.
        warnings.simplefilter("ignore", IntegrationWarning)
        while time_at(hi) > tf_days:
            hi *= 2.0
            if hi > 1e3:
                raise ValueError(f"tf_days = {tf_days!r} is out of range: too short to escape with any beta below 1e3")
        return brentq(lambda b: time_at(b) - tf_days, lo, hi, xtol=1e-14, rtol=1e-13)


# -- the three missions ---------------------------------------------------------------------------
@dataclass(frozen=True)
class RadialResult:
    """The analytic answer to a radial-thrust mission: minimum acceleration and jettison point.

    Attributes
    ----------
    mission : str
        ``"escape"``, ``"distance"`` or ``"resonance"``.
    target : dict
        ``{"v_inf_km_s": ...}``, ``{"distance_au": ...}`` or ``{"ratio": ...}``.
    kappa : float
        Thrust-law exponent.
    orbit : ParkingOrbit
        The parking orbit the sail is switched on in.
    reachable : bool
        False when no outward radial thrust reaches the target; ``reason`` says why and the
        figures of merit are None.
    reason : str
        Why the target is unreachable, or how the answer should be read.
    case : str
        The paper's case: ``"a"``, ``"b"``, ``"c (r_a <= r_t)"``, ``"c (r_a > r_t)"`` for a
        distance (section 4), ``"a"``/``"b"`` for a resonance (section 5, Table 1),
        ``"tangency"`` (or ``"asymptotic"``) for an escape; ``"unreachable"``.
    beta_min : float or None
        Minimum dimensionless characteristic acceleration, a0 over mu_sun / (1 AU)^2 (Eq. (5)).
    attained : bool
        True when beta_min is reached in finite time; False when it is an infimum (the energy line
        is tangent to the well, or the target lies beyond r_t): every beta above it works, beta_min
        itself never does.
    jettison_au : float or None
        The earliest Sun distance at which the sail can be jettisoned with the target still reached
        (for an infimum, the limit as beta -> beta_min); None when unreachable, and for an
        ``"asymptotic"`` escape, where the sail must thrust for ever.
    target_energy : float or None
        Dimensionless energy E~ the coast orbit needs (the horizontal segment of Figs. 13 and 16).
    target_apsides_au : tuple or None
        (perihelion, aphelion) of the target Keplerian orbit (Eqs. (35)-(36)), when it is closed.
    tangency : Tangency
        beta*, r_t and E~_t for this parking orbit.
    powered_days, coast_days : float or None
        Thrust-on time to the jettison point and Keplerian coast time to the target, by
        quadrature, when the minimum is attained.

    Examples
    --------
    Reaching 1.524 AU with radial thrust from the 1 AU circle (Mengali et al. 2012, kappa = 1:
    beta = 0.140291, case (a): the sail jettisoned at the target itself):

    >>> from esail_ocp.analytic import radial
    >>> result = radial.distance(1.524, kappa=1.0)
    >>> result.reachable, result.case, round(result.beta_min, 5)
    (True, 'a', 0.14029)
    """

    mission: str
    target: dict
    kappa: float
    orbit: ParkingOrbit
    reachable: bool
    reason: str
    case: str
    beta_min: float | None
    attained: bool
    jettison_au: float | None
    target_energy: float | None
    target_apsides_au: tuple | None
    tangency: Tangency = field(repr=False)
    powered_days: float | None = None
    coast_days: float | None = None

    @property
    def a0_min_mm_s2(self) -> float | None:
        """beta_min in mm/s^2 (Eq. (5) with the IAU mu_sun and AU)."""
        return None if self.beta_min is None else float(canonical_to_mm_s2(self.beta_min))

    @property
    def flight_days(self) -> float | None:
        if self.powered_days is None:
            return None
        return self.powered_days + (self.coast_days or 0.0)

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        tan = self.tangency
        return {
            "mission": self.mission,
            "case": self.case,
            "kappa": self.kappa,
            "parking_orbit": self.orbit.to_dict(),
            **self.target,
            "reachable": self.reachable,
            "reason": self.reason,
            "beta_min": self.beta_min,
            "a0_min_mm_s2": self.a0_min_mm_s2,
            "attained": self.attained,
            "jettison_au": self.jettison_au,
            "target_energy": self.target_energy,
            "target_perihelion_au": None if self.target_apsides_au is None else self.target_apsides_au[0],
            "target_aphelion_au": None if self.target_apsides_au is None else self.target_apsides_au[1],
            "beta_star": tan.beta_star,
            "r_t_au": tan.r_t_au,
            "energy_t": tan.energy_t,
            "powered_days": self.powered_days,
            "coast_days": self.coast_days,
            "flight_days": self.flight_days,
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row: :meth:`to_dict` with the parking orbit flattened."""
        d = self.to_dict()
        orbit = d.pop("parking_orbit")
        return pd.DataFrame([{**orbit, **d}])


def _unreachable(mission, target, kappa, orbit, tan, reason) -> RadialResult:
    return RadialResult(mission, target, kappa, orbit, False, reason, "unreachable", None, False, None, None, None, tan)


def _require_circular(orbit: ParkingOrbit, mission: str) -> None:
    if not orbit.is_circular:
        raise ValueError(
            f"e0 = {orbit.e0!r} is out of range for a {mission} mission: must be 0 (the analysis of "
            "Mengali et al. 2012, sections 4-5, starts from a circular parking orbit; escape accepts any e0)"
        )


def escape(orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT, v_inf_km_s: float = 0.0) -> RadialResult:
    """Minimum acceleration to escape from the Sun with the thrust always on (section 3).

    beta_min = beta* (Eqs. (19)-(20), Fig. 7) for any V_inf: the energy line must clear the well,
    after which the energy grows without bound (kappa <= 1). It is an infimum: at beta* the
    spacecraft creeps towards the unstable circular orbit r_t for ever. ``jettison_au`` is the
    distance of Eq. (24) (V_inf = 0) or Eq. (25) in the limit beta -> beta*.
    """
    orbit = orbit or ParkingOrbit()
    kappa = _kappa(kappa)
    v_inf = _validate.in_range("v_inf_km_s", v_inf_km_s, 0.0, V_INF_MAX_KM_S)
    target = {"v_inf_km_s": v_inf}
    tan = tangency(orbit, kappa)
    e_target = _target_energy_vinf(v_inf, orbit)
    b_star = slope(tan.beta_star, orbit, kappa)
    if tan.x_t is None:
        # kappa > 1 and the finite total work decides: b (kappa - 1)^-1 must cover the energy gap
        b_needed = (e_target - orbit.energy0) * (kappa - 1.0)
        beta = beta_from_slope(max(b_needed, b_star), orbit, kappa)
        return RadialResult(
            "escape",
            target,
            kappa,
            orbit,
            True,
            "infimum: the energy reaches the target only as r -> infinity",
            "asymptotic",
            beta,
            False,
            None,
            e_target,
            None,
            tan,
        )
    x_j = _x_for_work((e_target - orbit.energy0) / b_star, kappa)
    if x_j is None:
        b_needed = (e_target - orbit.energy0) * (kappa - 1.0)
        return RadialResult(
            "escape",
            target,
            kappa,
            orbit,
            True,
            "infimum: the finite total thrust work decides; the energy reaches the target only as r -> infinity",
            "asymptotic",
            beta_from_slope(b_needed, orbit, kappa),
            False,
            None,
            e_target,
            None,
            tan,
        )
    return RadialResult(
        "escape",
        target,
        kappa,
        orbit,
        True,
        "infimum: at beta* the spacecraft approaches the unstable circular orbit r_t for ever; any beta above it escapes",
        "tangency",
        tan.beta_star,
        False,
        orbit.r0_au * math.exp(x_j),
        e_target,
        None,
        tan,
    )


def _to_keplerian(mission, target, kappa, orbit, tan, gap, root, x_target, inward) -> RadialResult:
    """Reach the coast orbit (parking angular momentum) whose energy is E~0 + gap, then x_target.

    ``root`` = sqrt(1 + 2 c E~_target), passed in by the caller in a form that keeps its digits for
    targets close to the parking orbit. The cheapest energy line ends on the well at the target's
    aphelion x_a if no slope through the well at a smaller x is steeper (case a, attained);
    otherwise the steepest such slope M (the tangency, beta* in the paper) is an infimum, and the
    line of slope M reaches the target energy at the jettison point (Eqs. (33), (40)).
    """
    e_target = orbit.energy0 + gap
    # apsides of the target orbit: E~_w(x) = e_target is a quadratic in y = exp(-x) (Eq. (15))
    x_a = -math.log((1.0 - root) / orbit.c)
    apsides = (orbit.r0_au * orbit.c / (1.0 + root), orbit.r0_au * orbit.c / (1.0 - root))
    h_a = gap / float(work(x_a, kappa))
    M, x_m = _max_ratio(orbit, kappa, x_a)
    if x_m == x_a or h_a >= M * (1.0 - 1e-12):
        beta = beta_from_slope(h_a, orbit, kappa)  # Eqs. (28), (32), (39)
        case = "c (r_a <= r_t)" if inward else "a"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", IntegrationWarning)  # targets within ~1e-6 of r0
            powered = _leg_time(0.0, x_a, h_a, orbit, kappa) * TU_DAYS
            coast = 0.0
            if x_target is not None and x_target < x_a:
                coast = _leg_time(x_target, x_a, 0.0, orbit, 1.0, gap) * TU_DAYS
        return RadialResult(
            mission,
            target,
            kappa,
            orbit,
            True,
            "minimum attained: the energy line ends on the well at the target aphelion",
            case,
            beta,
            True,
            apsides[1],
            e_target,
            apsides,
            tan,
            powered,
            coast,
        )
    x_j = _x_for_work(gap / M, kappa)
    case = "c (r_a > r_t)" if inward else "b"
    if x_j is None:
        return _unreachable(
            mission,
            target,
            kappa,
            orbit,
            tan,
            "the finite total thrust work of the kappa > 1 law cannot supply the target energy",
        )
    return RadialResult(
        mission,
        target,
        kappa,
        orbit,
        True,
        "infimum: the target lies beyond the tangency r_t, so the energy line must clear the well there; every larger beta works, this one never does",
        case,
        beta_from_slope(M, orbit, kappa),
        False,
        orbit.r0_au * math.exp(x_j),
        e_target,
        apsides,
        tan,
    )


def distance(distance_au: float, orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT) -> RadialResult:
    """Minimum acceleration to reach the Sun distance R, one jettison allowed (section 4).

    Case a, 0 < log(R / r0) <= x_t: Eq. (28). Case b, beyond r_t: beta* (Eq. (29)), an infimum.
    Case c, r0 / 2 < R < r0: reach the Keplerian orbit with perihelion R (Eqs. (30)-(33)).
    R <= r0 / 2 is unreachable (Eq. (30)): the coast keeps the parking angular momentum, so its
    perihelion p0 / (1 + e) exceeds r0 / 2 for any closed orbit.
    """
    orbit = orbit or ParkingOrbit()
    _require_circular(orbit, "distance")
    kappa = _kappa(kappa)
    R = _validate.positive("distance_au", distance_au)
    target = {"distance_au": R}
    tan = tangency(orbit, kappa)
    r0 = orbit.r0_au
    if abs(R - r0) <= 1e-9 * r0 or R > r0 * math.exp(X_MAX):
        raise ValueError(
            f"distance_au = {distance_au!r} is out of range: must differ from the parking radius {r0:g} AU by more "
            f"than 1e-9 of it, and be at most {r0 * math.exp(X_MAX):.3g} AU"
        )
    if R <= 0.5 * r0:
        return _unreachable(
            "distance",
            target,
            kappa,
            orbit,
            tan,
            f"unreachable: outward radial thrust keeps the angular momentum, so no coast orbit has its perihelion at or below r0/2 = {0.5 * r0:g} AU (Eq. (30))",
        )
    X = math.log(R / r0)
    gap = -float(_gap0(X, orbit))  # E~_R - E~0, Eq. (27) minus -1/2, kept to full precision
    root = abs(math.expm1(-X))  # sqrt(1 + 2 E~_R) = |1 - exp(-X)| on a circle (c = 1)
    return _to_keplerian("distance", target, kappa, orbit, tan, gap, root, X, inward=X < 0)


def resonance(ratio, orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT) -> RadialResult:
    """Minimum acceleration to reach the Keplerian orbit of period ratio T_k / T_0 (section 5).

    The target orbit has the parking orbit's semilatus rectum, a_k = ratio^(2/3) r0 (Eq. (37)),
    E~_k = -r0 / (2 a_k) (Eq. (34)). Case a (aphelion within r_t): Eq. (39), jettison at the
    aphelion; case b: beta* (an infimum), jettison at Eq. (40). A ratio <= 1 is unreachable:
    outward thrust only adds energy, and ratio 1 is the parking orbit itself.
    """
    orbit = orbit or ParkingOrbit()
    _require_circular(orbit, "resonance")
    kappa = _kappa(kappa)
    q = parse_ratio(ratio)
    target = {"ratio": q, "ratio_label": ratio_label(q)}
    tan = tangency(orbit, kappa)
    if q <= 1.0 + 1e-9:
        return _unreachable(
            "resonance",
            target,
            kappa,
            orbit,
            tan,
            f"unreachable: ratio = {q:g} <= 1; outward radial thrust only raises the energy, so the period can only grow (ratio 1 is the parking orbit)",
        )
    if q > RATIO_MAX:
        raise ValueError(f"ratio = {ratio!r} is out of range: must be at most {RATIO_MAX:g}")
    # E~_k = -r0 / (2 a_k) with a_k = ratio^(2/3) r0 (Eqs. (34), (37)); the gap to E~0 = -1/2 and
    # sqrt(1 + 2 E~_k) = e_k (Eq. (38)) written to keep their digits for ratios near 1
    one_minus = -math.expm1(-(2.0 / 3.0) * math.log(q))  # 1 - r0 / a_k
    return _to_keplerian("resonance", target, kappa, orbit, tan, 0.5 * one_minus, math.sqrt(one_minus), None, inward=False)


def motion(beta: float, orbit: ParkingOrbit | None = None, kappa: float = KAPPA_DEFAULT) -> dict:
    """How the thrust-on motion behaves for a given beta (section 3.1, cases a-c).

    Returns a dict with ``case`` (``"escape"`` beta > beta*, ``"tangent"`` beta = beta*,
    ``"bounded"`` beta < beta*), ``escape_au`` (Eq. (24)), ``aphelion_au`` and
    ``aphelion_accel`` (r'' at the aphelion, canonical, Fig. 4(b)).
    """
    orbit = orbit or ParkingOrbit()
    beta = _validate.positive("beta", beta)
    kappa = _kappa(kappa)
    tan = tangency(orbit, kappa)
    rel = (beta - tan.beta_star) / tan.beta_star
    if abs(rel) < 1e-12:
        return {"case": "tangent", "escape_au": None, "aphelion_au": tan.r_t_au, "aphelion_accel": 0.0}
    if rel > 0:
        return {"case": "escape", "escape_au": escape_distance(beta, orbit, kappa), "aphelion_au": None, "aphelion_accel": None}
    r_a = aphelion(beta, orbit, kappa)
    return {
        "case": "bounded",
        "escape_au": None,
        "aphelion_au": r_a,
        "aphelion_accel": float(radial_acceleration(r_a, beta, orbit, kappa)),
    }


def a0_to_beta(a0_mm_s2: float) -> float:
    """Characteristic acceleration [mm/s^2] to the paper's beta (Eq. (5))."""
    return float(mm_s2_to_canonical(_validate.positive("a0_mm_s2", a0_mm_s2)))


@dataclass(frozen=True)
class RadialTrajectory:
    """A thrust-on (then coasting) radial-thrust trajectory, integrated numerically.

    Attributes
    ----------
    t_days : ndarray (m,)
        Sample times [days].
    x : ndarray (4, m)
        Canonical states (r, theta, v_r, v_theta).
    phase : ndarray (m,)
        0 while the thrust is on, 1 after the jettison.
    orbit : ParkingOrbit
        The parking orbit flown from.
    """

    t_days: np.ndarray
    x: np.ndarray
    phase: np.ndarray
    orbit: ParkingOrbit

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame({"t_days": self.t_days, "phase": self.phase, "r_au": self.x[0], "theta_deg": np.degrees(self.x[1])})


def propagate(
    beta: float,
    orbit: ParkingOrbit | None = None,
    kappa: float = KAPPA_DEFAULT,
    *,
    t_days: float,
    jettison_au: float | None = None,
    samples: int = 2000,
) -> RadialTrajectory:
    """Integrate Eqs. (1)-(3) (the package's polar dynamics with radial thrust) for ``t_days``.

    The thrust is on from switch-on until the spacecraft first reaches ``jettison_au`` (if given),
    then off. This is how the trajectory figures (Figs. 2, 3, 5, 10, 12, 14, 15) are drawn.
    """
    from scipy.integrate import solve_ivp

    from esail_ocp.models.esail import power_law_acceleration
    from esail_ocp.models.polar import polar_dynamics

    orbit = orbit or ParkingOrbit()
    beta = _validate.in_range("beta", beta, 0.0, math.inf)
    kappa = _kappa(kappa)
    t_end = _validate.positive("t_days", t_days) / TU_DAYS
    t_grid = np.linspace(0.0, t_end, samples)

    def rhs(throttle):
        return lambda _t, x: polar_dynamics(x, [throttle, 0.0], lambda r: power_law_acceleration(r, beta, kappa))

    x0 = orbit.state()
    t_jet = t_end
    if jettison_au is not None:
        target = _validate.positive("jettison_au", jettison_au)

        def reach(_t, x):
            return x[0] - target

        def turn(_t, x):  # the first aphelion: where a target at an apsis is touched, not crossed
            return x[2]

        reach.terminal = True
        turn.terminal = True
        turn.direction = -1.0
        first = solve_ivp(rhs(1.0), (0.0, t_end), x0, method="DOP853", rtol=1e-11, atol=1e-12, events=[reach, turn])
        if first.t_events[0].size:
            t_jet = float(first.t_events[0][0])
        elif first.t_events[1].size and first.y_events[1][0][0] >= target * (1.0 - 1e-6):
            t_jet = float(first.t_events[1][0])
    on = solve_ivp(rhs(1.0), (0.0, t_jet), x0, method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
    t_on = t_grid[t_grid <= t_jet]
    parts_t, parts_x, parts_p = [t_on], [on.sol(t_on)], [np.zeros(t_on.size, dtype=int)]
    if t_jet < t_end:
        off = solve_ivp(rhs(0.0), (t_jet, t_end), on.sol(t_jet), method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
        t_off = np.concatenate([[t_jet], t_grid[t_grid > t_jet]])
        parts_t.append(t_off)
        parts_x.append(off.sol(t_off))
        parts_p.append(np.ones(t_off.size, dtype=int))
    return RadialTrajectory(np.concatenate(parts_t) * TU_DAYS, np.hstack(parts_x), np.concatenate(parts_p), orbit)


def keplerian_orbit_xy(state, samples: int = 721) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) [AU] of the whole Keplerian orbit through the canonical polar state ``state`` (mu = 1).

    For drawing the coast after a jettison: ``state`` is (r, theta, v_r, v_theta) at the jettison.
    """
    r, theta, v_r, v_t = (float(v) for v in state)
    h = r * v_t
    p = h * h
    ecos, esin = p / r - 1.0, v_r * h
    e = np.hypot(ecos, esin)
    periapsis = theta - np.arctan2(esin, ecos)
    th = np.linspace(0.0, 2.0 * np.pi, samples)
    rr = p / (1.0 + e * np.cos(th - periapsis))
    return rr * np.cos(th), rr * np.sin(th)
