"""Flight times of radial-thrust missions, by quadrature of the radial motion.

On the energy plane of Mengali, Quarta & Aliasi 2012 (:mod:`esail_ocp.analytic.well`) the radial
speed is v_r = sqrt(2 F / r0) (their Eq. (16)), so the time along a leg of monotonic radial
motion is the quadrature of dt = dr / v_r (Eqs. (1) and (7)): with the thrust on up to the
jettison, and on the Keplerian coast that keeps the parking orbit's angular momentum after it.
The least acceleration that escapes within a given time follows, and tends to beta* from above
as that time grows: the infimum of docs/method.md, section 9.
"""

from __future__ import annotations

import math
import warnings

from scipy.integrate import IntegrationWarning, quad
from scipy.optimize import brentq

from esail_ocp import _validate
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.well import X_MAX, _gap0, _kappa, aphelion, escape_distance, radial_speed_squared, slope, tangency, work
from esail_ocp.constants import TU_DAYS
from esail_ocp.models.esail import KAPPA_DEFAULT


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
