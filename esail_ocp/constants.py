"""Physical constants and the canonical unit system.

Inside the package every quantity is canonical: length unit 1 AU, gravitational parameter
mu_sun = 1, hence time unit TU = sqrt(AU^3 / GM_sun) (about 58.13 days), velocity unit
AU / TU (about 29.78 km/s) and acceleration unit GM_sun / AU^2 (about 5.930 mm/s^2).
Mission units (AU, days, km/s, mm/s^2, degrees) appear only at the public boundary, through the
conversion helpers below.
"""

from __future__ import annotations

import math

#: Astronomical unit [m] (IAU 2012 Resolution B2).
AU_M: float = 1.495978707e11
#: Heliocentric gravitational constant GM_sun [m^3/s^2] (IAU 2015 nominal, TDB-compatible).
GM_SUN_M3_S2: float = 1.32712440018e20
#: Seconds per day.
DAY_S: float = 86400.0

#: Canonical time unit [s]: sqrt(AU^3 / GM_sun).
TU_S: float = math.sqrt(AU_M**3 / GM_SUN_M3_S2)
#: Canonical time unit [days] (about 58.13).
TU_DAYS: float = TU_S / DAY_S
#: Canonical velocity unit [m/s] (about 29.78 km/s).
VU_M_S: float = AU_M / TU_S
#: Canonical acceleration unit [m/s^2]: GM_sun / AU^2 (about 5.930 mm/s^2).
ACC_UNIT_M_S2: float = GM_SUN_M3_S2 / AU_M**2

# Target orbit radii used by Mengali, Quarta & Janhunen 2008, section "Numerical Simulations".
R_MARS_AU: float = 1.52368
R_VENUS_AU: float = 0.723332
R_EARTH_AU: float = 1.0


def days_to_tu(t_days):
    """Convert days to canonical time units."""
    return t_days / TU_DAYS


def tu_to_days(t_tu):
    """Convert canonical time units to days."""
    return t_tu * TU_DAYS


def mm_s2_to_canonical(a_mm_s2):
    """Convert an acceleration in mm/s^2 to canonical units (GM_sun / AU^2)."""
    return a_mm_s2 * 1e-3 / ACC_UNIT_M_S2


def canonical_to_mm_s2(a):
    """Convert a canonical acceleration to mm/s^2."""
    return a * ACC_UNIT_M_S2 * 1e3


def canonical_to_km_s(v):
    """Convert a canonical velocity (AU / TU) to km/s."""
    return v * VU_M_S * 1e-3


def rate_canonical_to_deg_day(w):
    """Convert an angular rate in rad / TU to deg / day."""
    return w * (180.0 / math.pi) / TU_DAYS
