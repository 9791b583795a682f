"""E-sail thrust law and control set.

The propulsive acceleration of an E-sail falls off with the Sun distance as
a(r) = a0 (1 AU / r)^kappa, with kappa = 7/6 (Mengali, Quarta & Janhunen 2008, Eqs. (4) and (9)).
The thrust direction lies in a cone of half-angle alpha_max about the Sun-spacecraft line and
the thrust can be switched off (coasting), paper Eqs. (16)-(17).

The control is the throttled unit vector u = tau (cos alpha, sin alpha) in the local
(radial, circumferential) frame. The admissible set

    |u| <= 1,    |u_theta| <= u_r tan(alpha_max)

is convex and smooth almost everywhere, which is what an interior-point solver wants; alpha and
tau are recovered afterwards and alpha is simply undefined when tau = 0 (docs/method.md, section 3).

The thrust law and the control-set constraints accept floats, numpy arrays and CasADi symbols
alike, so the direct solver, the indirect solver and re-simulation all use this single definition;
the angle conversions are numpy helpers for post-processing.
"""

from __future__ import annotations

import dataclasses
import math
import uuid
from dataclasses import dataclass, field

import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import canonical_to_mm_s2, mm_s2_to_canonical

#: Default thrust-law exponent, Mengali et al. 2008, Eq. (4).
KAPPA_DEFAULT: float = 7.0 / 6.0


def power_law_acceleration(r, a0, kappa=KAPPA_DEFAULT):
    """Propulsive acceleration magnitude at full throttle.

    Mengali et al. 2008, Eq. (9): a = a0 (r_earth / r)^kappa with r_earth = 1 AU.

    Parameters
    ----------
    r : float, ndarray or CasADi expression
        Sun distance in AU (canonical length).
    a0 : float or CasADi expression
        Characteristic acceleration at 1 AU, canonical units (GM_sun / AU^2).
    kappa : float
        Exponent of the law (7/6 for the E-sail, 1 in Mengali, Quarta & Aliasi 2012).

    Returns
    -------
    Same type as ``r``: the acceleration in canonical units.
    """
    return a0 * r ** (-kappa)


def control_from_angles(alpha, throttle):
    """Return (u_r, u_theta) = throttle * (cos alpha, sin alpha); alpha in radians."""
    return throttle * np.cos(alpha), throttle * np.sin(alpha)


def angles_from_control(u_r, u_theta):
    """Return (alpha [rad], throttle) from the throttled unit vector components.

    alpha is returned for every sample; callers that care mask it where the throttle is ~0,
    where it has no meaning.
    """
    u_r = np.asarray(u_r, dtype=float)
    u_theta = np.asarray(u_theta, dtype=float)
    return np.arctan2(u_theta, u_r), np.hypot(u_r, u_theta)


def control_set_constraints(u_r, u_theta, tan_alpha_max: float):
    """Inequality constraints g(u) <= 0 describing the admissible control set.

    Returns [u_r^2 + u_theta^2 - 1, u_theta - u_r tan(alpha_max), -u_theta - u_r tan(alpha_max)],
    which say |u| <= 1 and |alpha| <= alpha_max; for alpha_max > 0 they imply u_r >= 0 (the
    E-sail pushes away from the Sun). For alpha_max = 0 they do not, so -u_r is appended: without
    it the solver could thrust sunward. (Not appended otherwise: a redundant constraint only
    slows IPOPT down.)
    """
    constraints = [
        u_r**2 + u_theta**2 - 1.0,
        u_theta - u_r * tan_alpha_max,
        -u_theta - u_r * tan_alpha_max,
    ]
    if float(tan_alpha_max) == 0.0:
        constraints.append(-u_r)
    return constraints


def _law_key(law) -> str:
    """What names a thrust law in a built problem's shape key.

    The power law by name; a law with a ``shape_key()`` method by it; a dataclass law (such as
    :class:`esail_ocp.models.physics.FullPhysicsLaw`) by its repr, which lists every field. Anything
    else cannot be named reliably (its repr may hold a memory address, or leave a number out), so
    its problems are built afresh each time and never cached on disk.
    """
    if law is None:
        return "power"
    if callable(getattr(law, "shape_key", None)):
        return f"{type(law).__module__}.{type(law).__qualname__}:{law.shape_key()}"
    if dataclasses.is_dataclass(law) and not isinstance(law, type):
        return f"{type(law).__module__}.{type(law).__qualname__}:{law!r}"
    return f"uncached {uuid.uuid4().hex}"


@dataclass(frozen=True)
class Sail:
    """An E-sail described by its thrust law.

    Parameters
    ----------
    a0_mm_s2 : float
        Characteristic acceleration at 1 AU in mm/s^2 (the paper's a_earth), finite and > 0.
    alpha_max_deg : float
        Half-angle of the thrust cone about the Sun-spacecraft line, in [0, 90) degrees.
        The paper estimates 20-35 deg as realistic.
    kappa : float
        Exponent of the thrust law a0 (1 AU / r)^kappa, finite and > 0; 7/6 by default.
    law : object, optional
        Another thrust law: an object whose ``ratio(r)`` gives a(r) / a0 at Sun distance r [AU]
        for floats, numpy arrays and CasADi symbols, with ratio(1) = 1, e.g.
        :class:`esail_ocp.models.physics.FullPhysicsLaw` (Mengali et al. 2008, Eq. (1)). It replaces the
        power law; ``kappa`` then only names its approximate exponent (used for scales).

    Examples
    --------
    >>> sail = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    >>> round(sail.a0, 5)
    0.08432
    """

    a0_mm_s2: float
    alpha_max_deg: float
    kappa: float = KAPPA_DEFAULT
    law: object = None
    # canonical values, derived once
    a0: float = field(init=False, repr=False)
    alpha_max: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        a0_mm_s2 = _validate.positive("a0_mm_s2", self.a0_mm_s2)
        alpha_max_deg = _validate.in_range("alpha_max_deg", self.alpha_max_deg, 0.0, 90.0, high_open=True)
        kappa = _validate.positive("kappa", self.kappa)
        object.__setattr__(self, "a0_mm_s2", a0_mm_s2)
        object.__setattr__(self, "alpha_max_deg", alpha_max_deg)
        object.__setattr__(self, "kappa", kappa)
        if self.law is not None:
            ratio = getattr(self.law, "ratio", None)
            value = ratio(1.0) if callable(ratio) else None
            if value is None or not math.isfinite(float(value)) or abs(float(value) - 1.0) > 1e-9:
                raise ValueError(f"law = {self.law!r} is out of range: must have ratio(r) with ratio(1 AU) = 1")
        object.__setattr__(self, "a0", mm_s2_to_canonical(a0_mm_s2))
        object.__setattr__(self, "alpha_max", math.radians(alpha_max_deg))

    #: Whether the thrust can be switched off (coasting): an E-sail switches its electron gun off.
    can_coast = True
    #: The propulsion system's name (:data:`esail_ocp.models.solar_sail.PROPULSIONS`).
    propulsion = "esail"

    def thrust_shape(self, u):
        """The acceleration over a(r) for control ``u``: u itself (the throttled thrust direction).

        The thrust-law interface shared with :class:`esail_ocp.models.solar_sail.SolarSail`, whose
        control (the sail normal) is not the thrust direction.
        """
        return u

    def guess_angle(self) -> float:
        """Thrust angle [rad] of a first guess: the cone edge, the largest circumferential thrust."""
        return self.alpha_max

    def transverse_fraction(self) -> float:
        """The largest circumferential acceleration over a(r): sin(alpha_max) (for flight-time scales)."""
        return math.sin(self.alpha_max)

    def acceleration(self, r):
        """Full-throttle acceleration magnitude at Sun distance ``r``.

        Parameters
        ----------
        r : float, ndarray or CasADi expression
            Sun distance in AU.

        Returns
        -------
        Same type as ``r``: a0 (1 AU / r)^kappa in canonical units (GM_sun / AU^2).
        """
        if self.law is not None:
            return self.a0 * self.law.ratio(r)
        return power_law_acceleration(r, self.a0, self.kappa)

    def acceleration_mm_s2(self, r_au):
        """Full-throttle acceleration magnitude in mm/s^2 at Sun distance ``r_au`` (AU, array-like)."""
        return canonical_to_mm_s2(self.acceleration(np.asarray(r_au, dtype=float)))

    # -- what a built direct problem needs (esail_ocp.direct.core): numbers as parameters, the rest as shape

    def direct_parameters(self) -> np.ndarray:
        """The numbers that enter a built direct problem as parameters: (a0, kappa, tan alpha_max).

        A sweep over any of them reuses one built problem (:mod:`esail_ocp.direct.core`).
        """
        return np.array([self.a0, self.kappa, math.tan(self.alpha_max)])

    def direct_shape(self) -> str:
        """Everything a built direct problem bakes in: the thrust law, and whether the cone is
        degenerate (alpha_max = 0 changes the constraints, not only their numbers)."""
        return f"esail law={_law_key(self.law)} radial={self.alpha_max == 0.0}"

    #: Whether the direct solver first solves a relaxed (convex) control set and then polishes
    #: on the exact one: not for an E-sail, whose control set is convex already.
    relaxed_first = False

    def relaxation_is_exact(self, u) -> bool:
        """Whether a relaxed solution's controls ``u`` lie in the exact set (always, here)."""
        return True

    #: Flight-time stretches of a mission's spiral guess tried besides its own first guess
    #: (:meth:`esail_ocp.Rendezvous.extra_first_guesses`): none, an E-sail's minimum-time
    #: problems having shown no local optima that another start escapes.
    guess_stretches = ()

    def parametric_acceleration(self, r, p):
        """:meth:`acceleration` with (a0, kappa) taken from ``p`` (:meth:`direct_parameters`)."""
        if self.law is not None:
            return p[0] * self.law.ratio(r)
        return power_law_acceleration(r, p[0], p[1])

    def direct_control_set(self, u_r, u_theta, p, relaxed: bool = False) -> list:
        """The direct control set as Opti constraints on CasADi rows ``u_r``, ``u_theta``.

        The cone of :func:`control_set_constraints` with tan(alpha_max) = p[2]. For alpha_max = 0,
        u_theta = 0 is posed as an equality with 0 <= u_r <= 1: the two inequalities
        +-u_theta <= 0 would leave IPOPT's interior-point method no interior, and it then wanders
        off the optimum. ``relaxed`` has no meaning for an E-sail (its control set is convex).
        """
        if self.alpha_max == 0.0:
            return [u_theta == 0, (0.0 <= u_r) <= 1.0]  # what Opti.bounded(0, u_r, 1) writes
        tan_max = p[2]
        return [u_r**2 + u_theta**2 - 1.0 <= 0, u_theta - u_r * tan_max <= 0, -u_theta - u_r * tan_max <= 0]
