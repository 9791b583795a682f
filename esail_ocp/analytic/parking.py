"""The parking orbit a radial-thrust mission starts from: the heliocentric orbit the E-sail is switched on in.

Mengali, Quarta & Aliasi 2012 ("A graphical approach to electric sail mission design with radial
thrust") start every mission from a Keplerian parking orbit of semilatus rectum p0 and eccentricity
e0, the sail switched on at the polar angle theta0 from the perihelion (their Eq. (6)). Its
switch-on distance r0 and the parameter c = 1 + e0 cos(theta0) = p0 / r0 fix the potential well
(:mod:`esail_ocp.analytic.well`), and its energy E~0 the start of every energy line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import TU_DAYS

#: Parking-orbit semimajor axes accepted, AU.
A_AU_RANGE = (1e-3, 1e3)


@dataclass(frozen=True)
class ParkingOrbit:
    """The heliocentric orbit the E-sail is switched on from.

    Parameters
    ----------
    a_au : float
        Semimajor axis in AU, finite and > 0; 1 AU by default.
    e0 : float
        Eccentricity in [0, 1); the perihelion a_au (1 - e0) must be at least
        :data:`esail_ocp._validate.PERIHELION_FLOOR_AU`, the Sun's radius.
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
        # a parking orbit through the Sun: a_au is the culprit when its circle is inside it, else e0
        culprit = "a_au" if self.a_au < _validate.PERIHELION_FLOOR_AU else "e0"
        _validate.outside_sun(culprit, getattr(self, culprit), self.a_au * (1.0 - self.e0), "the perihelion a_au (1 - e0)")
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
