"""Flat solar sails in the thrust-law interface of :class:`esail_ocp.Sail`: the comparison of
Mengali, Quarta & Janhunen 2008, Figs. 12-13.

A flat sail of area A at distance r from the Sun, its normal n at cone angle alpha from the
Sun-spacecraft line r_hat, feels the force (McInnes 1999, *Solar Sailing*, Eqs. (2.28)-(2.31),
the optical model)

    F = P A cos(alpha) [ b1 r_hat + (b2 cos(alpha) + b3) n ],
    b1 = 1 - r s,   b2 = 2 r s,
    b3 = B_f (1 - s) r + (1 - r) (e_f B_f - e_b B_b) / (e_f + e_b),

with r the reflectivity, s the specular fraction, e_f, e_b the front and back emissivities and
B_f, B_b the non-Lambertian coefficients, and P = P_earth (1 AU / r)^2 the radiation pressure.
An ideal (perfectly reflecting) sail has r = s = 1: F = 2 P A cos^2(alpha) n.

As in the paper ("a_earth coincides with the solar sail characteristic acceleration: that is,
the maximum sail acceleration at 1 AU"), the characteristic acceleration a_c is |F| / m at
1 AU and alpha = 0, so

    a = a_c (1 AU / r)^2 cos(alpha) [ b1 r_hat + (b2 cos(alpha) + b3) n ] / (b1 + b2 + b3).

The control is the sail normal n = (cos alpha, sin alpha) in the local (radial, circumferential)
frame, a unit vector with |alpha| <= alpha_max <= 90 deg: a sail cannot switch its thrust off
(it can only feather, at alpha = 90 deg). :meth:`SolarSail.thrust_shape` maps n to the
acceleration direction and size, so that the package's single dynamics
(:func:`esail_ocp.models.polar.sail_dynamics`) serves both propulsion systems.

The optical coefficients default to those published for JPL's square sail design
(tabulated in McInnes 1999, ch. 2, from Wright 1992): r = 0.88, s = 0.94, e_f = 0.05, e_b = 0.55,
B_f = 0.79, B_b = 0.55. The first paper cites its optical model (its Refs. 18-20) without
giving the coefficients.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import canonical_to_mm_s2, mm_s2_to_canonical
from esail_ocp.models.base import PropulsionBase
from esail_ocp.models.control_law import ArcMode
from esail_ocp.models.esail import ConeLaw, a0_mm_s2_in_range, power_law_acceleration
from esail_ocp.models.solar3d import SolarLaw3D, solar_control_initial_3d, solar_control_set_3d

#: Solar radiation pressure on a perfect absorber at 1 AU [N/m^2]: W / c with the solar
#: constant W = 1368 W/m^2 (McInnes 1999, ch. 2: P = 4.563e-6 N/m^2).
P_EARTH_N_M2 = 4.563e-6
#: The solar sail's acceleration falls with the inverse square of the Sun distance.
KAPPA_SOLAR = 2.0


@dataclass(frozen=True)
class SailOptics:
    """Optical coefficients of a flat sail (McInnes 1999, ch. 2).

    Parameters
    ----------
    reflectivity, specularity : float
        r and s, in [0, 1].
    emissivity_front, emissivity_back : float
        e_f and e_b, in [0, 1], not both 0 unless the sail is perfectly reflecting.
    nonlambertian_front, nonlambertian_back : float
        B_f and B_b, in [0, 1].
    """

    reflectivity: float
    specularity: float
    emissivity_front: float
    emissivity_back: float
    nonlambertian_front: float
    nonlambertian_back: float

    def __post_init__(self) -> None:
        for name in (
            "reflectivity",
            "specularity",
            "emissivity_front",
            "emissivity_back",
            "nonlambertian_front",
            "nonlambertian_back",
        ):
            object.__setattr__(self, name, _validate.in_range(name, getattr(self, name), 0.0, 1.0))
        if self.emissivity_front + self.emissivity_back == 0.0 and self.reflectivity < 1.0:
            raise ValueError(
                f"emissivity_front = emissivity_back = 0 is out of range for reflectivity = {self.reflectivity!r}: "
                "a sail that absorbs must emit (e_f + e_b > 0)"
            )
        b1, b2, b3 = self.coefficients
        if b1 + b2 + b3 <= 0.0 or b2 + b3 <= 0.0:
            raise ValueError(f"optics = {self!r} is out of range: the sail would not push away from the Sun (b2 + b3 <= 0)")

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """(b1, b2, b3) of the force model F = P A cos(alpha) [b1 r_hat + (b2 cos(alpha) + b3) n]."""
        r, s = self.reflectivity, self.specularity
        e_f, e_b, B_f, B_b = self.emissivity_front, self.emissivity_back, self.nonlambertian_front, self.nonlambertian_back
        thermal = (1.0 - r) * (e_f * B_f - e_b * B_b) / (e_f + e_b) if e_f + e_b > 0 else 0.0
        return 1.0 - r * s, 2.0 * r * s, B_f * (1.0 - s) * r + thermal


#: A perfectly reflecting sail: F = 2 P A cos^2(alpha) n.
IDEAL_OPTICS = SailOptics(1.0, 1.0, 0.0, 0.0, 2.0 / 3.0, 2.0 / 3.0)
#: JPL's square sail (McInnes 1999, ch. 2, from Wright 1992): an aluminised sail with a
#: chromium-coated back.
JPL_SQUARE_SAIL = SailOptics(0.88, 0.94, 0.05, 0.55, 0.79, 0.55)


@dataclass(frozen=True)
class SolarSail(PropulsionBase):
    """A flat solar sail described by its characteristic acceleration and optics.

    Parameters
    ----------
    a0_mm_s2 : float
        Characteristic acceleration a_c [mm/s^2]: the largest acceleration at 1 AU (alpha = 0),
        in (0, 100] (:data:`esail_ocp.models.esail.MAX_A0_MM_S2`). Named like the E-sail's a0 so
        that missions, sweeps and the command line treat both alike.
    alpha_max_deg : float
        Largest cone angle of the sail normal from the Sun-spacecraft line, in [0, 90] degrees;
        90 (no bound beyond feathering) by default.
    optics : SailOptics
        :data:`IDEAL_OPTICS` (default) or e.g. :data:`JPL_SQUARE_SAIL`.

    Attributes
    ----------
    a0 : float
        ``a0_mm_s2`` in canonical units (mu_sun / AU^2), derived.
    alpha_max : float
        ``alpha_max_deg`` in radians, derived.

    Examples
    --------
    >>> sail = SolarSail(1.0)
    >>> float(sail.thrust_shape([1.0, 0.0])[0])
    1.0
    """

    a0_mm_s2: float
    alpha_max_deg: float = 90.0
    optics: SailOptics = IDEAL_OPTICS
    kappa: float = field(init=False, default=KAPPA_SOLAR)
    law: object = field(init=False, default=None, repr=False)
    a0: float = field(init=False, repr=False)
    alpha_max: float = field(init=False, repr=False)

    #: Whether the thrust can be switched off (a solar sail can only feather).
    can_coast = False
    #: The switching-structure refinement knows the E-sail's arcs only.
    refinable = False
    #: Whether a rendezvous's first guess is the spiral flown at :meth:`guess_angle` rather than
    #: the smoothstep spiral: yes, a sail that may feather has local optima with feathered arcs
    #: and extra revolutions near the smoothstep guess (Earth-Mars at 0.5 mm/s^2: 675 days on 101
    #: nodes instead of 560).
    guess_is_flown = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "a0_mm_s2", a0_mm_s2_in_range(self.a0_mm_s2))
        object.__setattr__(self, "alpha_max_deg", _validate.in_range("alpha_max_deg", self.alpha_max_deg, 0.0, 90.0))
        if not isinstance(self.optics, SailOptics):
            raise ValueError(f"optics = {self.optics!r} is out of range: must be a SailOptics")
        object.__setattr__(self, "a0", mm_s2_to_canonical(self.a0_mm_s2))
        object.__setattr__(self, "alpha_max", math.radians(self.alpha_max_deg))

    @property
    def propulsion(self) -> str:
        """``"solar-ideal"`` or ``"solar-optical"``."""
        return "solar-ideal" if self.optics == IDEAL_OPTICS else "solar-optical"

    @property
    def normalised_coefficients(self) -> tuple[float, float, float]:
        """(b1, b2, b3) / (b1 + b2 + b3): the force shape with a_c as its size at alpha = 0."""
        b = self.optics.coefficients
        total = sum(b)
        return b[0] / total, b[1] / total, b[2] / total

    def acceleration(self, r):
        """a_c (1 AU / r)^2 in canonical units: the acceleration scale at Sun distance ``r`` [AU]."""
        return power_law_acceleration(r, self.a0, KAPPA_SOLAR)

    def acceleration_mm_s2(self, r_au):
        """a_c (1 AU / r)^2 in mm/s^2 at Sun distance ``r_au`` (AU, array-like)."""
        return canonical_to_mm_s2(self.acceleration(np.asarray(r_au, dtype=float)))

    def thrust_shape(self, u):
        """The acceleration over a_c (1 AU / r)^2 for sail normal ``u`` = (n_r, n_theta), or
        (n_r, n_t, n_n) in three dimensions.

        McInnes 1999, ch. 2, with cos(alpha) = n_r:
        g = n_r [b1 e_r + (b2 n_r + b3) n] / (b1 + b2 + b3), |g| = 1 at alpha = 0.

        Parameters
        ----------
        u : sequence, ndarray (2,) / (2, n) / (3,) / (3, n) or CasADi matrix (2 or 3 rows)
            Unit sail normal.

        Returns
        -------
        list [g_r, g_theta] (or [g_r, g_t, g_n]), of the element type of ``u``.
        """
        b1, b2, b3 = self.normalised_coefficients
        rows = u.shape[0] if hasattr(u, "shape") else len(u)
        # a CasADi matrix's u[k] is its k-th element; its rows are u[k, :]
        row = (lambda k: u[k, :]) if isinstance(u, (ca.SX, ca.MX, ca.DM)) else (lambda k: u[k])
        n_r = row(0)
        normal = b2 * n_r + b3
        return [n_r * (b1 + normal * n_r)] + [n_r * normal * row(k) for k in range(1, rows)]

    def control_constraints(self, u_r, u_theta, relaxed: bool = False) -> tuple[list, list]:
        """(inequalities g <= 0, equalities h = 0) of the admissible sail normals.

        |n| = 1 (a sail has no throttle), or |n| <= 1 when ``relaxed`` (see
        :func:`esail_ocp.direct.solve`), and |alpha| <= alpha_max; at alpha_max = 90 deg the
        cone bound is n_r >= 0 (the sail may feather, not face away from the Sun).
        """
        norm = u_r**2 + u_theta**2 - 1.0
        if relaxed:
            inequalities, equalities = self.control_constraints(u_r, u_theta)
            return [norm] + inequalities, equalities[1:]
        equalities = [norm]
        if self.alpha_max_deg == 90.0:
            return [-u_r], equalities
        if self.alpha_max_deg == 0.0:
            return [-u_r], equalities + [u_theta]
        tan_max = math.tan(self.alpha_max)
        return [u_theta - u_r * tan_max, -u_theta - u_r * tan_max], equalities

    # -- what a built direct problem needs (esail_ocp.direct.core)

    def direct_parameters(self) -> np.ndarray:
        """The numbers that enter a built direct problem as parameters: (a_c,)."""
        return np.array([self.a0])

    def direct_shape(self) -> str:
        """Everything a built direct problem bakes in: the optics and the cone bound."""
        return f"solar optics={self.optics!r} alpha_max_deg={self.alpha_max_deg!r}"

    #: The unit-normal set is not convex: the direct solver solves |n| <= 1 first, then polishes
    #: with |n| = 1 where the relaxed optimum left |n| < 1 (:func:`esail_ocp.direct.solve`).
    relaxed_first = True
    #: A relaxed optimum is taken as it is when every sample has |n| >= 1 - this.
    UNIT_NORMAL_TOL = 1e-6
    #: Flight-time stretches of the smoothstep rendezvous guess tried besides the mission's own
    #: (:meth:`esail_ocp.Rendezvous.extra_first_guesses`): a solar sail can feather, and its
    #: minimum-time problem then has local optima with feathered arcs and extra revolutions
    #: (Earth-Mars, ideal sail, 1.6 mm/s^2: 403.8, 394.2 and 347.9 days from three guesses).
    guess_stretches = (1.0, 2.0, 3.0)

    def relaxation_is_exact(self, u) -> bool:
        """Whether every sail normal of ``u`` (2, m) is a unit vector to :data:`UNIT_NORMAL_TOL`."""
        return float(np.min(np.hypot(u[0], u[1]))) >= 1.0 - self.UNIT_NORMAL_TOL

    def parametric_acceleration(self, r, p):
        """:meth:`acceleration` with a_c taken from ``p`` (:meth:`direct_parameters`)."""
        return power_law_acceleration(r, p[0], KAPPA_SOLAR)

    def direct_control_set(self, u_r, u_theta, p, relaxed: bool = False, variable=None) -> list:
        """:meth:`control_constraints` as Opti constraints on CasADi rows ``u_r``, ``u_theta``."""
        inequalities, equalities = self.control_constraints(u_r, u_theta, relaxed=relaxed)
        return [g <= 0 for g in inequalities] + [h == 0 for h in equalities]

    def guess_angle(self) -> float:
        """Cone angle [rad] of the largest circumferential acceleration, within the bound.

        For a first guess: the angle where g_theta = cos(a) (b2 cos(a) + b3) sin(a) peaks
        (35.26 deg, tan(a) = 1 / sqrt(2), for an ideal sail), clipped to alpha_max.
        """
        alpha = np.linspace(0.0, min(self.alpha_max, math.radians(89.9)), 2001)
        g_t = self.thrust_shape([np.cos(alpha), np.sin(alpha)])[1]
        return float(alpha[int(np.argmax(g_t))])

    def transverse_fraction(self) -> float:
        """The largest circumferential acceleration over a_c (1 AU / r)^2 (for flight-time scales)."""
        a = self.guess_angle()
        return float(self.thrust_shape([math.cos(a), math.sin(a)])[1])

    def guess_steering(self, u_thrust: np.ndarray, sign: float):
        """The attitude law of a flown first guess: the ideal sail's best attitude for the primer
        along ``sign`` v (the largest rate of change of energy), clipped to the cone; ``u_thrust``
        is not used.

        A constant attitude does not do: the constant-pitch logarithmic spiral of a 1/r^2 thrust
        approaches the escape energy only as r grows without bound.
        """

        def steer(x):
            alpha = ideal_cone_angle(sign * x[2], sign * x[3])
            alpha = max(-self.alpha_max, min(self.alpha_max, alpha))
            return np.array([math.cos(alpha), math.sin(alpha)])

        return steer

    def guess_steering_label(self, u_thrust: np.ndarray) -> str:
        """What :meth:`guess_steering` flies, for messages."""
        return (
            f"a {self.propulsion} sail steered for the largest rate of change of energy (its thrust falls as "
            "1/r^2, and the spiral approaches the escape energy only slowly)"
        )

    def thrust_law_label(self) -> str:
        """The thrust law in words (for tables and plots)."""
        return f"solar sail, {self.propulsion[6:]} force model, a_c (1 AU / r)^2"

    def control_law(self) -> SolarLaw:
        """The PMP control law: the best attitude for the primer vector, feathering where it pays."""
        return SolarLaw(self)

    # -- three dimensions (esail_ocp.models.solar3d)

    def direct_control_set_3d(self, u, p, relaxed: bool = False, variable=None) -> list:
        """The admissible sail normals in three dimensions on the CasADi matrix ``u`` (3, m)
        (:func:`esail_ocp.models.solar3d.solar_control_set_3d`)."""
        return solar_control_set_3d(u, self.alpha_max_deg, relaxed=relaxed, variable=variable)

    def direct_control_initial_3d(self, u) -> dict:
        """Starting values of the variables :meth:`direct_control_set_3d` adds."""
        return solar_control_initial_3d(u, self.alpha_max_deg)

    def control_law_3d(self) -> SolarLaw3D:
        """The PMP control law in three dimensions, the planar one turned about the Sun line."""
        return SolarLaw3D(SolarLaw(self))

    def to_dict(self) -> dict:
        """The sail's parameters, JSON-ready."""
        o = self.optics
        return {
            "propulsion": self.propulsion,
            "a0_mm_s2": self.a0_mm_s2,
            "alpha_max_deg": self.alpha_max_deg,
            "kappa": KAPPA_SOLAR,
            "optics": {
                "reflectivity": o.reflectivity,
                "specularity": o.specularity,
                "emissivity_front": o.emissivity_front,
                "emissivity_back": o.emissivity_back,
                "nonlambertian_front": o.nonlambertian_front,
                "nonlambertian_back": o.nonlambertian_back,
            },
        }


def ideal_cone_angle(lam_r, lam_theta, atan2=math.atan2, sqrt=math.sqrt):
    """The ideal sail's cone angle [rad] that maximises lambda . a for a primer (lam_r, lam_theta).

    With phi the primer's angle from the Sun-spacecraft line, d/dalpha [cos^2(alpha) cos(alpha -
    phi)] = 0 gives 2 sin(phi) tan^2(alpha) + 3 cos(phi) tan(alpha) - sin(phi) = 0, whose root in
    (-90, 90) deg is tan(alpha) = 2 sin(phi) / (3 cos(phi) + sqrt(9 cos^2(phi) + 8 sin^2(phi)))
    (the classical locally optimal cone angle, McInnes 1999, ch. 4), regular at phi = 0 and
    tending to 90 deg as the primer turns sunward. ``atan2`` and ``sqrt`` are the functions of the
    argument type (``casadi.atan2``, ``casadi.sqrt`` for symbols).
    """
    return atan2(2.0 * lam_theta, 3.0 * lam_r + sqrt(9.0 * lam_r**2 + 8.0 * lam_theta**2))


def solar_payload_fraction(a0_mm_s2: float, sail_loading_g_m2: float, optics: SailOptics = IDEAL_OPTICS) -> float:
    """Payload mass fraction of a flat solar sail: 1 - sigma_s / sigma.

    The total loading sigma = m / A follows from a_c = (b1 + b2 + b3) P_earth / sigma (2 P_earth /
    sigma for an ideal sail, McInnes 1999, ch. 2); the sail assembly (film, booms,
    structure) has loading sigma_s; everything else is payload. Mengali et al. 2008 (section on
    the payload mass fraction) quote 45.2 % for an ideal sail with a_c = 0.5 mm/s^2 and
    sigma_s = 10 g/m^2 from a mass breakdown model (their Ref. 14) that the text does not give;
    this is the simplest model that takes the same two inputs.

    Parameters
    ----------
    a0_mm_s2 : float
        Characteristic acceleration [mm/s^2], > 0.
    sail_loading_g_m2 : float
        Sail assembly loading sigma_s [g/m^2], > 0.
    optics : SailOptics

    Returns
    -------
    float
        The payload fraction, which may be negative: then no payload can be carried.
    """
    a_c = _validate.positive("a0_mm_s2", a0_mm_s2) * 1e-3
    sigma_s = _validate.positive("sail_loading_g_m2", sail_loading_g_m2) * 1e-3
    sigma = sum(optics.coefficients) * P_EARTH_N_M2 / a_c  # total loading [kg/m^2]
    return 1.0 - sigma_s / sigma


# -- the PMP control law (docs/method.md, section 11)

#: Newton steps that take the best grid angle to the optical sail's optimum.
OPTICAL_NEWTON_STEPS = 6


def solar_sail_angle(lam_vr, lam_vtheta, coefficients: tuple[float, float, float]):
    """The sail cone angle that maximises h = lambda_v . g(alpha) over (-90, 90) deg (CasADi symbols).

    For an ideal sail (b1 = b3 = 0) the closed form :func:`ideal_cone_angle`. For the optical
    model Newton's method on dh/dalpha = 0, :data:`OPTICAL_NEWTON_STEPS` steps from the best of
    that closed form and a 5-degree grid (h is concave near its peak). Where the peak value is
    negative the sail does better edge-on (h = 0 at 90 deg): :class:`SolarLaw` feathers there.
    """
    b1, b2, b3 = coefficients
    alpha = ideal_cone_angle(lam_vr, lam_vtheta, atan2=ca.atan2, sqrt=ca.sqrt)
    if b1 == 0.0 and b3 == 0.0:
        return alpha
    a = ca.SX.sym("a")
    lr, lt = ca.SX.sym("lr"), ca.SX.sym("lt")
    h = ca.cos(a) * (b1 * lr + (b2 * ca.cos(a) + b3) * (lr * ca.cos(a) + lt * ca.sin(a)))
    dh = ca.gradient(h, a)
    step = ca.Function("newton", [a, lr, lt], [ca.fmin(ca.fmax(a - dh / ca.gradient(dh, a), -np.pi / 2), np.pi / 2)])
    value = ca.Function("h", [a, lr, lt], [h])
    # Start from the best of a 5-degree grid: far from the Sun line the ideal closed form can sit
    # nearer another stationary point of the optical sail's h.
    best = value(alpha, lam_vr, lam_vtheta)
    for a_k in np.radians(np.arange(-87.5, 88.0, 5.0)):
        h_k = value(a_k, lam_vr, lam_vtheta)
        alpha, best = ca.if_else(h_k > best, a_k, alpha), ca.fmax(h_k, best)
    for _ in range(OPTICAL_NEWTON_STEPS):
        alpha = step(alpha, lam_vr, lam_vtheta)
    return alpha


class SolarLaw(ConeLaw):
    """The PMP control law of a flat solar sail on the primer vector p = (lambda_vr, lambda_vtheta).

    The control is the sail normal n = (cos alpha, sin alpha). The best attitude maximises
    h = p . g(alpha) (:func:`solar_sail_angle`), clipped to the cone |alpha| <= alpha_max
    (h is unimodal in alpha: beyond alpha_max the edge on the side of lambda_vtheta is best).
    Where even that best h is negative (the primer turned far sunward, possible for a non-ideal
    sail) the sail feathers, edge-on, with no thrust: the solar sail's counterpart of an E-sail's
    coast arc. Feathering needs alpha_max = 90 deg; inside a narrower cone the sail thrusts
    throughout, at the best admissible attitude even where h < 0. So the arc modes are the
    E-sail's: ``thrust`` (False: feathered), ``saturated`` and ``sign``; the switching function
    is the best admissible h, and the saturation margin is alpha_max^2 - alpha*^2 (>= 0 iff the
    steering is free).
    """

    def __init__(self, sail: SolarSail) -> None:
        super().__init__(sail.alpha_max)
        self.sail = sail
        lam_vr, lam_vt = ca.SX.sym("lam_vr"), ca.SX.sym("lam_vt")
        alpha = solar_sail_angle(lam_vr, lam_vt, sail.normalised_coefficients)
        clipped = ca.fmin(ca.fmax(alpha, -sail.alpha_max), sail.alpha_max)
        g = sail.thrust_shape([ca.cos(clipped), ca.sin(clipped)])
        best = lam_vr * g[0] + lam_vt * g[1]
        # (alpha*, alpha_max^2 - alpha*^2 and its gradient, the best admissible h and its
        # gradient, g at that attitude by the envelope theorem)
        self._fns = ca.Function(
            "solar_law",
            [lam_vr, lam_vt],
            [
                alpha,
                sail.alpha_max**2 - alpha**2,
                ca.gradient(sail.alpha_max**2 - alpha**2, ca.vertcat(lam_vr, lam_vt)),
                best,
                ca.vertcat(g[0], g[1]),
            ],
        )
        self.can_feather = sail.alpha_max_deg == 90.0

    def _law(self, p: np.ndarray):
        """(alpha*, margin, d margin / d p, best h, g) at primers ``p`` (2, n), numpy."""
        p = np.asarray(p, dtype=float).reshape(2, -1)
        out = self._fns(p[0][None, :], p[1][None, :])
        return tuple(np.asarray(o, dtype=float) for o in out)

    def symbolic(self, p, mode):
        tau, saturated, sign = mode[0], mode[1], mode[2]
        alpha = solar_sail_angle(p[0], p[1], self.sail.normalised_coefficients)
        free = ca.vertcat(ca.cos(alpha), ca.sin(alpha))
        edge = ca.vertcat(np.cos(self.alpha_max), sign * np.sin(self.alpha_max))
        feathered = ca.vertcat(0.0, sign)  # edge-on: g = 0
        return ca.if_else(tau > 0.5, ca.if_else(saturated > 0.5, edge, free), feathered)

    def events(self, mode: ArcMode) -> list:
        if not mode.thrust:
            return [(0, 1.0, "switch")]  # some attitude pushes along the primer again
        out = [(0, -1.0, "switch")] if self.can_feather else []
        if mode.saturated:
            return out + [(1, 1.0, "saturation"), (2, -float(mode.sign), "sign")]
        return out + [(1, -1.0, "saturation")]

    def next_mode(self, mode: ArcMode, kind: str, p: np.ndarray) -> ArcMode:
        if kind == "switch" and not mode.thrust:  # unfeathering: the attitude the law asks for
            return ArcMode(thrust=True, saturated=bool(self._law(p)[1][0, 0] < 0.0), sign=1 if p[1] >= 0 else -1)
        return super().next_mode(mode, kind, p)

    def mode_of(self, p: np.ndarray) -> ArcMode:
        _, margin, _, best, _ = self._law(p)
        sign = 1 if p[1] >= 0 else -1
        return ArcMode(thrust=bool(best[0, 0] > 0.0 or not self.can_feather), saturated=bool(margin[0, 0] < 0.0), sign=sign)

    def arc_control(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        n = p.shape[1]
        if not mode.thrust:
            return np.vstack([np.zeros(n), np.full(n, float(mode.sign))])
        if mode.saturated:
            a = mode.sign * self.alpha_max
            return np.vstack([np.full(n, np.cos(a)), np.full(n, np.sin(a))])
        alpha = self._law(p)[0].ravel()
        return np.vstack([np.cos(alpha), np.sin(alpha)])

    def _switching(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """h on the arc's own attitude (thrust arcs), or the best admissible h (feathered arcs)."""
        if mode.thrust:
            g = self.sail.thrust_shape(self.arc_control(p, mode))
            return p[0] * g[0] + p[1] * g[1]
        return self._law(p)[3].ravel()

    def law_violation(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        _, margin, _, best, _ = self._law(p)
        margin, best = margin.ravel(), best.ravel()
        eps = 1e-9 * max(1.0, float(np.max(np.hypot(p[0], p[1]))))
        if not mode.thrust:
            return best > eps
        bad = (self._switching(p, mode) < -eps) & self.can_feather
        if mode.saturated:
            return bad | (margin > 1e-9) | (mode.sign * p[1] < -eps)
        return bad | (margin < -1e-9)

    def control(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(alpha, tau, best admissible h) for primers ``p`` (2,) or (2, n); tau = 0 and
        alpha = +-90 deg where the sail feathers."""
        p = np.asarray(p, dtype=float)
        alpha, _, _, best, _ = self._law(p)
        alpha, best = alpha.ravel(), best.ravel()
        lam_vt = np.atleast_1d(p[1])
        alpha = np.clip(alpha, -self.alpha_max, self.alpha_max)
        tau = ((best > 0.0) | (not self.can_feather)).astype(float)
        alpha = np.where(tau > 0, alpha, np.where(lam_vt >= 0, np.pi / 2, -np.pi / 2))
        if p.ndim == 1:
            return float(alpha[0]), float(tau[0]), float(best[0])
        return alpha, tau, best

    def event_values(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """(switching function, saturation margin, lambda_vtheta) on arc ``mode``."""
        p = np.asarray(p, dtype=float)
        switching = float(self._switching(p.reshape(2, 1), mode)[0])
        return np.array([switching, float(self._law(p)[1][0, 0]), float(p[1])])

    def event_gradient(self, p: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        p = np.asarray(p, dtype=float)
        if which == 0:  # d h / d p = g at the attitude (the envelope theorem on free arcs)
            if not mode.thrust:
                return self._law(p)[4].ravel()
            return np.ravel(self.sail.thrust_shape(self.arc_control(p.reshape(2, 1), mode)))
        if which == 1:
            return self._law(p)[2].ravel()
        return np.array([0.0, 1.0])
