"""Mission definitions: boundary conditions, terminal constraints and initial guesses.

A mission knows where the trajectory starts, which terminal conditions psi(x(tf)) = 0 it must
meet, and how to draw a first guess of the trajectory for a given sail. It knows nothing about
the transcription or the solver; the direct solver (:mod:`esail_ocp.direct`) poses it as a
minimum-time problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from . import _validate
from .constants import R_MARS_AU, R_VENUS_AU
from .dynamics import circular_state
from .thrust import Sail

#: The paper's target radii, Mengali et al. 2008, section "Numerical Simulations".
TARGETS_AU = {"mars": R_MARS_AU, "venus": R_VENUS_AU}


@dataclass(frozen=True)
class Guess:
    """A first guess on a normalised time grid s = t / tf in [0, 1].

    Attributes
    ----------
    tf : float
        Flight time, canonical units.
    s : ndarray (n,)
        Normalised times, increasing from 0 to 1.
    x : ndarray (4, n)
        States at ``s`` (canonical).
    u : ndarray (2, n)
        Controls (u_r, u_theta) at ``s``.
    """

    tf: float
    s: np.ndarray
    x: np.ndarray
    u: np.ndarray

    def at(self, s_new: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States and controls linearly interpolated at normalised times ``s_new``."""
        x = np.vstack([np.interp(s_new, self.s, row) for row in self.x])
        u = np.vstack([np.interp(s_new, self.s, row) for row in self.u])
        return x, u


@dataclass(frozen=True)
class Rendezvous:
    """Minimum-time coplanar circle-to-circle rendezvous.

    Mengali et al. 2008, Eqs. (18)-(19) and (25): start on a circular orbit of radius ``r0_au``
    with theta(0) = 0 (a C3 = 0 Earth escape when r0 = 1 AU), end on the circular orbit of radius
    ``rf_au`` with the final polar angle free.

    Parameters
    ----------
    rf_au : float
        Target orbit radius in AU, finite, > 0 and different from ``r0_au``.
    r0_au : float
        Departure orbit radius in AU, finite and > 0; 1 AU by default.
    """

    rf_au: float
    r0_au: float = 1.0

    #: The final polar angle is left free (Eq. (25)): lambda_theta(tf) = 0.
    theta_free: ClassVar[bool] = True

    def __post_init__(self) -> None:
        r0 = _validate.positive("r0_au", self.r0_au)
        rf = _validate.positive("rf_au", self.rf_au)
        if abs(rf - r0) <= 1e-9 * r0:
            raise ValueError(
                f"rf_au = {self.rf_au!r} is out of range: must differ from r0_au = {r0!r} "
                "(a rendezvous with the departure orbit takes no time)"
            )
        object.__setattr__(self, "r0_au", r0)
        object.__setattr__(self, "rf_au", rf)

    @classmethod
    def to_target(cls, target: str, r0_au: float = 1.0) -> "Rendezvous":
        """Rendezvous with one of the paper's targets: ``"mars"`` or ``"venus"``."""
        key = str(target).lower()
        if key not in TARGETS_AU:
            raise ValueError(f"target = {target!r} is not known: must be one of {sorted(TARGETS_AU)}")
        return cls(rf_au=TARGETS_AU[key], r0_au=r0_au)

    @property
    def name(self) -> str:
        return f"rendezvous {self.r0_au:g} AU -> {self.rf_au:g} AU"

    def initial_state(self) -> np.ndarray:
        """Eq. (19): circular orbit at r0 with theta = 0."""
        return circular_state(self.r0_au)

    def terminal_constraints(self, xf) -> list:
        """Eq. (25): psi(x(tf)) = [r - rf, v_r, v_theta - sqrt(1/rf)] = 0 (theta free)."""
        return [xf[0] - self.rf_au, xf[2], xf[3] - math.sqrt(1.0 / self.rf_au)]

    def flight_time_estimate(self, sail: Sail) -> float:
        """Rough flight time (canonical) used to scale the problem and seed the guess.

        Two bounds, combined: the slow-spiral time when only the circumferential thrust
        component a0 sin(alpha_max) (1/r)^kappa changes the orbit (Gauss' equation for a
        circular orbit, da/dt = 2 a^(3/2) a_theta), and the time to cover |rf - r0| with
        bang-bang radial acceleration when the thrust is large. It is only a scale, never a
        result.
        """
        r0, rf, k = self.r0_au, self.rf_au, sail.kappa
        a_theta = sail.a0 * max(math.sin(sail.alpha_max), math.sin(math.radians(2.0)))
        p = k - 0.5
        integral = math.log(rf / r0) if abs(p) < 1e-9 else (rf**p - r0**p) / p
        t_spiral = abs(integral) / (2.0 * a_theta)
        a_mean = sail.acceleration(0.5 * (r0 + rf))
        t_direct = 2.0 * math.sqrt(abs(rf - r0) / a_mean)
        return math.hypot(t_spiral, t_direct)

    def initial_guess(self, sail: Sail, n: int = 201) -> Guess:
        """A spiral from r0 to rf, circular speed along the way, thrust on at the cone edge.

        The radius follows a smoothstep in normalised time, so v_r vanishes at both ends as the
        boundary conditions require; theta integrates the local circular angular rate.
        """
        tf = self.flight_time_estimate(sail)
        s = np.linspace(0.0, 1.0, n)
        blend = 3.0 * s**2 - 2.0 * s**3
        r = self.r0_au + (self.rf_au - self.r0_au) * blend
        v_r = (self.rf_au - self.r0_au) * (6.0 * s - 6.0 * s**2) / tf
        v_theta = np.sqrt(1.0 / r)
        rate = v_theta / r
        theta = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s) * tf)])
        # Raising the orbit needs prograde circumferential thrust, lowering it retrograde.
        alpha = math.copysign(sail.alpha_max, self.rf_au - self.r0_au)
        u = np.vstack([np.full(n, math.cos(alpha)), np.full(n, math.sin(alpha))])
        return Guess(tf=tf, s=s, x=np.vstack([r, theta, v_r, v_theta]), u=u)

    def to_dict(self) -> dict:
        return {"mission": "rendezvous", "r0_au": self.r0_au, "rf_au": self.rf_au}
