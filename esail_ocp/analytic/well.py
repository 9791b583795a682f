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

The motion is allowed where F(x) = E~(x) - E~_w(x) = r0 v_r^2 / 2 >= 0 (Eq. (16)). This module
holds F and what follows from it with the thrust on:

* the minimum acceleration to escape, beta* (Eqs. (17)-(21)), is the smallest slope b for which
  F > 0 for every x > 0, i.e. b* = sup_{x > 0} (E~_w(x) - E~0) / g(x); where the supremum is an
  interior maximum, F is tangent to zero at x_t (the point P_t);
* the aphelion below beta* (Fig. 4) is the first positive root of F;
* above beta*, the distance at which the energy reaches V_inf^2 / 2 (Eqs. (24)-(25)).

The missions built on it (escape, distance, resonance, with the sail jettisoned once) are in
:mod:`esail_ocp.analytic.radial`; the flight times in :mod:`esail_ocp.analytic.flight_times`.
Everything here is plain numpy/scipy: no CasADi, no plotting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from esail_ocp import _validate
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.constants import canonical_to_mm_s2
from esail_ocp.models.esail import KAPPA_DEFAULT

#: Largest log-distance x = log(r / r0) searched for tangency points and roots (r up to ~3e6 r0).
X_MAX = 15.0
#: Grid points on (0, X_MAX] used to bracket the global maximum and the first root.
GRID_POINTS = 30001
#: Largest thrust-law exponent accepted by the analysis.
KAPPA_MAX = 3.0
#: Largest hyperbolic excess speed accepted, km/s.
V_INF_MAX_KM_S = 1000.0


def _kappa(kappa) -> float:
    return _validate.in_range("kappa", kappa, 0.0, KAPPA_MAX, low_open=True)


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
