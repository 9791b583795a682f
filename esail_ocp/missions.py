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
from .constants import AU_M, R_MARS_AU, R_VENUS_AU, VU_M_S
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

    def __post_init__(self) -> None:
        _validate.positive("guess.tf", self.tf)
        s, x, u = (np.asarray(a, dtype=float) for a in (self.s, self.x, self.u))
        n = s.shape[0] if s.ndim == 1 else -1
        if n < 2 or x.shape != (4, n) or u.shape != (2, n):
            raise ValueError(
                f"guess shapes s {s.shape}, x {x.shape}, u {u.shape} are invalid: must be (n,), (4, n), (2, n) with n >= 2"
            )
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(x)) and np.all(np.isfinite(u))):
            raise ValueError("guess contains NaN or inf values: every s, x and u sample must be finite")
        if np.any(np.diff(s) <= 0) or abs(s[0]) > 1e-9 or abs(s[-1] - 1.0) > 1e-9:
            raise ValueError(f"guess.s = [{s[0]:g} ... {s[-1]:g}] is invalid: must increase strictly from 0 to 1")
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "u", u)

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
        """Rendezvous with one of the paper's targets.

        Parameters
        ----------
        target : str
            ``"mars"`` (1.52368 AU) or ``"venus"`` (0.723332 AU), case-insensitive.
        r0_au : float
            Departure orbit radius in AU.

        Returns
        -------
        Rendezvous
        """
        key = str(target).lower()
        if key not in TARGETS_AU:
            raise ValueError(f"target = {target!r} is not known: must be one of {sorted(TARGETS_AU)}")
        return cls(rf_au=TARGETS_AU[key], r0_au=r0_au)

    @property
    def name(self) -> str:
        """Short description, e.g. ``"rendezvous 1 AU -> 1.52368 AU"``."""
        return f"rendezvous {self.r0_au:g} AU -> {self.rf_au:g} AU"

    def check_sail(self, sail: Sail) -> None:
        """Raise ``ValueError`` if ``sail`` cannot fly this mission at all.

        Under purely radial thrust (alpha_max = 0) the angular momentum r v_theta is conserved
        (Eq. (17) with sin(alpha) = 0), so no circle-to-circle transfer exists.
        """
        if sail.alpha_max_deg <= 0.0:
            raise ValueError(
                f"alpha_max_deg = {sail.alpha_max_deg!r} is out of range for a rendezvous: must be > 0 "
                "(with radial thrust only the angular momentum is conserved and no circle-to-circle "
                "transfer exists; the radial-thrust missions are escape, distance and resonant orbit)"
            )

    def initial_state(self) -> np.ndarray:
        """Eq. (19): circular orbit at r0 with theta = 0, as (r, theta, v_r, v_theta), canonical."""
        return circular_state(self.r0_au)

    def terminal_constraints(self, xf) -> list:
        """Terminal conditions psi(x(tf)) = 0 of Eq. (25); theta(tf) is free.

        Parameters
        ----------
        xf : sequence, ndarray or CasADi column
            Final state (r, theta, v_r, v_theta), canonical.

        Returns
        -------
        list
            [r - rf, v_r, v_theta - sqrt(1/rf)], same element type as ``xf``.
        """
        return [xf[0] - self.rf_au, xf[2], xf[3] - math.sqrt(1.0 / self.rf_au)]

    def terminal_miss(self, xf) -> tuple[float, float]:
        """How far the state ``xf`` (canonical) is from the target orbit.

        Returns
        -------
        (radius_error_km, velocity_error_m_s) : tuple of float
            |r - rf| in km, and the distance of (v_r, v_theta) from the circular velocity in m/s;
            the paper solved these to 100 km and 0.1 m/s.
        """
        r_err, vr_err, vt_err = (float(v) for v in self.terminal_constraints(np.asarray(xf, dtype=float)))
        return abs(r_err) * AU_M * 1e-3, math.hypot(vr_err, vt_err) * VU_M_S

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
        try:
            integral = math.log(rf / r0) if abs(p) < 1e-9 else (rf**p - r0**p) / p
            t_spiral = abs(integral) / (2.0 * a_theta)
            t_direct = 2.0 * math.sqrt(abs(rf - r0) / sail.acceleration(0.5 * (r0 + rf)))
            return math.hypot(t_spiral, t_direct)
        except (OverflowError, ZeroDivisionError):
            return math.inf

    def initial_guess(self, sail: Sail, n: int = 201) -> Guess:
        """A spiral from r0 to rf, circular speed along the way, thrust on at the cone edge.

        The radius follows a smoothstep in normalised time, so v_r vanishes at both ends as the
        boundary conditions require; theta integrates the local circular angular rate.
        """
        tf = self.flight_time_estimate(sail)
        if not math.isfinite(tf) or tf > 1e6:
            raise ValueError(
                f"kappa = {sail.kappa!r} with a0_mm_s2 = {sail.a0_mm_s2!r} leaves no usable thrust between "
                f"{self.r0_au:g} and {self.rf_au:g} AU (estimated flight time {tf:.3g} TU): use a smaller kappa "
                "or a larger a0_mm_s2"
            )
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
        """The mission's parameters, JSON-ready."""
        return {"mission": "rendezvous", "r0_au": self.r0_au, "rf_au": self.rf_au}
