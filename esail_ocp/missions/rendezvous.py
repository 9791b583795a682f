"""The first paper's mission: the minimum-time coplanar circle-to-circle rendezvous.

Mengali, Quarta & Janhunen 2008: start on a circular orbit, end on another circular orbit of
the same plane with the final polar angle free (Eqs. (18)-(19) and (25)). A mission knows where
the trajectory starts, which terminal conditions psi(x(tf)) = 0 it must meet, and how to draw a
first guess of the trajectory for a given sail. It knows nothing about the transcription or the
solver; the direct solver (:mod:`esail_ocp.direct`) poses it as a minimum-time problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import AU_M, R_MARS_AU, R_VENUS_AU, VU_M_S
from esail_ocp.missions.base import MissionBase
from esail_ocp.missions.first_guess import fly, full_thrust
from esail_ocp.missions.guess import Guess
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import PLANAR_POLAR, PolarState, circular_state

#: The paper's target radii, Mengali et al. 2008, section "Numerical Simulations".
TARGETS_AU = {"mars": R_MARS_AU, "venus": R_VENUS_AU}


@dataclass(frozen=True)
class Rendezvous(MissionBase):
    """Minimum-time coplanar circle-to-circle rendezvous.

    Mengali et al. 2008, Eqs. (18)-(19) and (25): start on a circular orbit of radius ``r0_au``
    with theta(0) = 0 (a C3 = 0 Earth escape when r0 = 1 AU), end on the circular orbit of radius
    ``rf_au`` with the final polar angle free.

    Parameters
    ----------
    rf_au : float
        Target orbit radius in AU, finite, at least the Sun's radius
        (:data:`esail_ocp._validate.PERIHELION_FLOOR_AU`) and different from ``r0_au``.
    r0_au : float
        Departure orbit radius in AU, finite and at least the Sun's radius; 1 AU by default.

    Examples
    --------
    The first paper's targets (Mengali et al. 2008, "Numerical Simulations"):

    >>> from esail_ocp import Rendezvous
    >>> Rendezvous.to_target("mars").rf_au, Rendezvous.to_target("venus").rf_au
    (1.52368, 0.723332)
    >>> Rendezvous(rf_au=2.0).r0_au  # from the 1 AU circle by default
    1.0
    """

    rf_au: float
    r0_au: float = 1.0

    #: The final polar angle is left free (Eq. (25)): lambda_theta(tf) = 0.
    theta_free: ClassVar[bool] = True
    #: The state the mission is posed in (:mod:`esail_ocp.models.state_model`).
    state_model: ClassVar[PolarState] = PLANAR_POLAR

    def __post_init__(self) -> None:
        r0 = _validate.sun_distance("r0_au", self.r0_au)
        rf = _validate.sun_distance("rf_au", self.rf_au)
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

    @property
    def radius_floor_au(self) -> float:
        """Lower bound on r imposed by the direct solver: a guard against r = 0, never active."""
        return 0.1 * min(self.r0_au, self.rf_au)

    def initial_state(self) -> np.ndarray:
        """Eq. (19): circular orbit at r0 with theta = 0, as (r, theta, v_r, v_theta), canonical."""
        return circular_state(self.r0_au)

    def target_vector(self) -> np.ndarray:
        """The numbers of the terminal conditions: (rf, sqrt(1/rf)), canonical."""
        return np.array([self.rf_au, math.sqrt(1.0 / self.rf_au)])

    def terminal_constraints(self, xf, target=None) -> list:
        """Terminal conditions psi(x(tf)) = 0 of Eq. (25); theta(tf) is free.

        Parameters
        ----------
        xf : sequence, ndarray or CasADi column
            Final state (r, theta, v_r, v_theta), canonical.
        target : sequence or CasADi column, optional
            :meth:`target_vector`, or symbols in its place (a built direct problem takes the
            target as a parameter).

        Returns
        -------
        list
            [r - rf, v_r, v_theta - sqrt(1/rf)], same element type as ``xf``.
        """
        rf, v_circ = self.target_vector() if target is None else (target[0], target[1])
        return [xf[0] - rf, xf[2], xf[3] - v_circ]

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
        a_theta = sail.a0 * max(sail.transverse_fraction(), math.sin(math.radians(2.0)))
        p = k - 0.5
        try:
            integral = math.log(rf / r0) if abs(p) < 1e-9 else (rf**p - r0**p) / p
            t_spiral = abs(integral) / (2.0 * a_theta)
            t_direct = 2.0 * math.sqrt(abs(rf - r0) / sail.acceleration(0.5 * (r0 + rf)))
            return math.hypot(t_spiral, t_direct)
        except (OverflowError, ZeroDivisionError):
            return math.inf

    def initial_guess(self, sail: Sail, n: int = 201) -> Guess:
        """The first guess of the direct solver: :meth:`spiral_guess`, or for a solar sail the
        spiral flown at its angle of largest circumferential thrust until r = rf (when it gets
        there within ten flight-time estimates)."""
        guess = self.spiral_guess(sail, n)
        if sail.guess_is_flown:
            # The spiral flown at the angle of largest circumferential thrust is dynamically
            # consistent and, for a sail with many local optima, closer to the optimum.
            t_reach, path = fly(self.initial_state(), guess.u[:, 0], sail, lambda x: x[0] - self.rf_au, 10.0 * guess.tf)
            if t_reach is not None:
                return Guess(tf=t_reach, s=guess.s, x=path(guess.s * t_reach), u=guess.u)
        return guess

    def extra_first_guesses(self, sail: Sail) -> list:
        """First guesses :func:`esail_ocp.solve` tries besides :meth:`initial_guess`, keeping the
        fastest answer: :meth:`spiral_guess` with its flight time stretched by each of the sail's
        ``guess_stretches`` (none for an E-sail, 1, 2 and 3 for a solar sail)."""
        if not sail.guess_stretches:
            return []
        base = self.spiral_guess(sail)
        return [Guess(tf=base.tf * k, s=base.s, x=base.x, u=base.u) for k in sail.guess_stretches]

    def spiral_guess(self, sail: Sail, n: int = 201) -> Guess:
        """A spiral from r0 to rf, circular speed along the way, thrust on at ``sail.guess_angle()``.

        The radius follows a smoothstep in normalised time, so v_r vanishes at both ends as the
        boundary conditions require; theta integrates the local circular angular rate; the
        flight time is :meth:`flight_time_estimate`.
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
        alpha = math.copysign(sail.guess_angle(), self.rf_au - self.r0_au)
        u = np.repeat(full_thrust(sail, alpha)[:, None], n, axis=1)
        return Guess(tf=tf, s=s, x=np.vstack([r, theta, v_r, v_theta]), u=u)

    def to_dict(self) -> dict:
        """The mission's parameters, JSON-ready."""
        return {"mission": "rendezvous", "r0_au": self.r0_au, "rf_au": self.rf_au}
