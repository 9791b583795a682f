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

:class:`ConeLaw` is the model's PMP control law (Eqs. (26)-(28)) on the primer vector, the
interface of :mod:`esail_ocp.models.control_law`.

The thrust law and the control-set constraints accept floats, numpy arrays and CasADi symbols
alike, so the direct solver, the indirect solver and re-simulation all use this single definition;
the angle conversions are numpy helpers for post-processing.
"""

from __future__ import annotations

import dataclasses
import math
import uuid
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import canonical_to_mm_s2, mm_s2_to_canonical
from esail_ocp.models.base import PropulsionBase
from esail_ocp.models.cone3d import DEFAULT_CONE_FORM, ConeLaw3D, check_cone_form, cone_constraints, cone_initial
from esail_ocp.models.control_law import ArcMode, planar_next_mode

#: Default thrust-law exponent, Mengali et al. 2008, Eq. (4).
KAPPA_DEFAULT: float = 7.0 / 6.0
#: Largest acceleration at 1 AU accepted, mm/s^2, for every propulsion model. The papers' designs
#: span 0.1-10 mm/s^2 (Mengali et al. 2008 fly 0.5-6; Janhunen & Sandroos 2007, Eq. (19), give
#: 8.4 without payload); 100 is 12 times the largest and 17 times the Sun's pull at 1 AU
#: (5.93 mm/s^2). Measured on the Earth-Mars rendezvous at 20 deg on the automatic mesh, the
#: re-simulated final-state error grows from 2.5e-5 at 10 mm/s^2 to 3.4e-3 at 100 and 7e-3 from
#: 300 up (the answer says less and less), at 1e8 one solve takes 1036 IPOPT iterations
#: (156 s), and 1e308 overflows the canonical units (Diverging_Iterates).
MAX_A0_MM_S2: float = 100.0


def a0_mm_s2_in_range(value) -> float:
    """``value`` as a float if it is an acceleration at 1 AU in (0, :data:`MAX_A0_MM_S2`] mm/s^2
    (``ValueError`` naming ``a0_mm_s2`` otherwise): the check of every propulsion model."""
    a0 = _validate.positive("a0_mm_s2", value)
    if a0 > MAX_A0_MM_S2:
        raise ValueError(
            f"a0_mm_s2 = {value!r} is out of range: must be in (0, {MAX_A0_MM_S2:g}] mm/s^2 "
            "(MAX_A0_MM_S2: 12 times the papers' largest E-sail design)"
        )
    return a0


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
class Sail(PropulsionBase):
    """An E-sail described by its thrust law.

    Parameters
    ----------
    a0_mm_s2 : float
        Characteristic acceleration at 1 AU in mm/s^2 (the paper's a_earth), in (0, 100] (:data:`MAX_A0_MM_S2`).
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
    cone_form : str
        How the direct solver writes the thrust cone in three dimensions, one of
        :data:`esail_ocp.models.cone3d.CONE_FORMS` (the planar cone is two linear inequalities
        whatever this says).

    Attributes
    ----------
    a0 : float
        ``a0_mm_s2`` in canonical units (mu_sun / AU^2), derived.
    alpha_max : float
        ``alpha_max_deg`` in radians, derived.

    Examples
    --------
    >>> from esail_ocp import Sail
    >>> sail = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    >>> round(sail.a0, 5)
    0.08432
    """

    a0_mm_s2: float
    alpha_max_deg: float
    kappa: float = KAPPA_DEFAULT
    law: object = None
    cone_form: str = DEFAULT_CONE_FORM
    # canonical values, derived once
    a0: float = field(init=False, repr=False)
    alpha_max: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        a0_mm_s2 = a0_mm_s2_in_range(self.a0_mm_s2)
        alpha_max_deg = _validate.in_range("alpha_max_deg", self.alpha_max_deg, 0.0, 90.0, high_open=True)
        kappa = _validate.positive("kappa", self.kappa)
        object.__setattr__(self, "a0_mm_s2", a0_mm_s2)
        object.__setattr__(self, "alpha_max_deg", alpha_max_deg)
        object.__setattr__(self, "kappa", kappa)
        check_cone_form(self.cone_form)
        if self.law is not None:
            ratio = getattr(self.law, "ratio", None)
            value = ratio(1.0) if callable(ratio) else None
            if value is None or not math.isfinite(float(value)) or abs(float(value) - 1.0) > 1e-9:
                raise ValueError(f"law = {self.law!r} is out of range: must have ratio(r) with ratio(1 AU) = 1")
        object.__setattr__(self, "a0", mm_s2_to_canonical(a0_mm_s2))
        object.__setattr__(self, "alpha_max", math.radians(alpha_max_deg))

    #: Whether the thrust can be switched off (coasting): an E-sail switches its electron gun off.
    can_coast = True
    #: Whether the switching-structure refinement (:mod:`esail_ocp.direct.refine`) knows this
    #: model's arcs: coast, cone edge and free steering, Eqs. (26)-(28).
    refinable = True
    #: The propulsion system's name (:data:`esail_ocp.models.by_name.PROPULSIONS`).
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

    def guess_steering(self, u_thrust: np.ndarray, sign: float):
        """The control of a flown first guess's thrust arc: ``u_thrust`` itself, the fixed
        direction the mission chose (a callable ``x -> u`` where the model steers)."""
        return u_thrust

    def guess_steering_label(self, u_thrust: np.ndarray) -> str:
        """What :meth:`guess_steering` flies, for messages."""
        return f"full thrust at alpha = {math.degrees(math.atan2(u_thrust[1], u_thrust[0])):g} deg"

    def thrust_law_label(self) -> str:
        """The thrust law in words (for tables and plots)."""
        return "power law (1 AU / r)^kappa" if self.law is None else repr(self.law)

    def control_law(self) -> ConeLaw:
        """The PMP control law (Mengali et al. 2008, Eqs. (26)-(28)) as a function of the primer vector."""
        return ConeLaw(self.alpha_max)

    def control_law_3d(self) -> ConeLaw3D:
        """The PMP control law in three dimensions, the cone turned about the Sun line
        (:class:`esail_ocp.models.cone3d.ConeLaw3D`)."""
        return ConeLaw3D(self.alpha_max)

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
        return f"esail law={_law_key(self.law)} radial={self.alpha_max == 0.0} cone={self.cone_form}"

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
    #: Whether a rendezvous's first guess is the spiral flown at :meth:`guess_angle` rather than
    #: the smoothstep spiral: no, an E-sail's smoothstep guess converges to the optimum.
    guess_is_flown = False

    def parametric_acceleration(self, r, p):
        """:meth:`acceleration` with (a0, kappa) taken from ``p`` (:meth:`direct_parameters`)."""
        if self.law is not None:
            return p[0] * self.law.ratio(r)
        return power_law_acceleration(r, p[0], p[1])

    def direct_control_set(self, u_r, u_theta, p, relaxed: bool = False, variable=None) -> list:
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

    def direct_control_set_3d(self, u, p, relaxed: bool = False, variable=None) -> list:
        """The direct control set in three dimensions as Opti constraints on the CasADi matrix
        ``u`` (3, m) of controls in the 3D state model's control frame (the Sun line first): the cone of
        :func:`esail_ocp.models.cone3d.cone_constraints` in :attr:`cone_form`, tan(alpha_max) = p[2]
        (``variable`` creates the variables the form adds)."""
        radial = self.alpha_max == 0.0
        return cone_constraints(u, p[2], self.cone_form, radial_only=radial, variable=variable)

    def direct_control_initial_3d(self, u) -> dict:
        """Starting values of the variables :meth:`direct_control_set_3d` adds, for controls ``u`` (3, m)."""
        return {} if self.alpha_max == 0.0 else cone_initial(u, self.cone_form)


# -- the PMP control law (docs/method.md, section 11)


def optimal_control(lam_vr, lam_vtheta, alpha_max: float):
    """Closed-form maximiser of lambda_v . u over the control set, Mengali et al. 2008, Eqs. (26)-(28).

    Parameters
    ----------
    lam_vr, lam_vtheta : float or ndarray
        Primer-vector components.
    alpha_max : float
        Cone half-angle [rad].

    Returns
    -------
    alpha : ndarray
        Thrust angle [rad], Eq. (26) with alpha_lambda from Eq. (27).
    tau : ndarray
        Throttle, 0 or 1, Eq. (28).
    switching : ndarray
        Switching function S = lambda_vr cos(alpha) + lambda_vtheta sin(alpha).
    """
    lam_vr = np.asarray(lam_vr, dtype=float)
    lam_vtheta = np.asarray(lam_vtheta, dtype=float)
    norm = np.hypot(lam_vr, lam_vtheta)
    alpha_lambda = np.arccos(np.clip(lam_vr / np.where(norm > 0, norm, 1.0), -1.0, 1.0))  # Eq. (27)
    sign = np.where(lam_vtheta >= 0, 1.0, -1.0)
    alpha = sign * np.minimum(alpha_lambda, alpha_max)  # Eq. (26)
    switching = lam_vr * np.cos(alpha) + lam_vtheta * np.sin(alpha)
    tau = np.where(switching > 0, 1.0, 0.0)  # Eq. (28)
    return alpha, tau, switching


def saturation_margin(lam_vr, lam_vtheta, alpha_max: float):
    """lambda_vr - |lambda_v| cos(alpha_max): >= 0 iff alpha_lambda <= alpha_max (free steering)."""
    norm = ca.sqrt(lam_vr**2 + lam_vtheta**2) if isinstance(lam_vr, (ca.SX, ca.MX)) else np.hypot(lam_vr, lam_vtheta)
    return lam_vr - norm * np.cos(alpha_max)


class ConeLaw:
    """The E-sail's PMP control law on the primer vector p = (lambda_vr, lambda_vtheta).

    Mengali et al. 2008, Eqs. (26)-(28): p projected onto the cone of half-angle ``alpha_max``,
    full throttle where the switching function S = p . (cos a, sin a) is positive, coasting
    otherwise. Its three branches (thrust on or off, steering free or on the cone edge, the edge's
    side) change only where S, the saturation margin or lambda_vtheta crosses zero: the events of
    the interface in :mod:`esail_ocp.models.control_law`.
    """

    def __init__(self, alpha_max: float) -> None:
        self.alpha_max = alpha_max

    def symbolic(self, p, mode):
        """u(p) on the arc mode ``mode`` = (tau, saturated, sign), CasADi symbols.

        ``if_else`` (not a product with 0/1 flags) so that the free-steering direction p / |p|,
        undefined at p = 0, and its derivatives never enter a coast or saturated arc: 0 * NaN
        would be NaN.
        """
        tau, saturated, sign = mode[0], mode[1], mode[2]
        free = p / ca.norm_2(p)
        edge = ca.vertcat(np.cos(self.alpha_max), sign * np.sin(self.alpha_max))
        return ca.if_else(tau > 0.5, ca.if_else(saturated > 0.5, edge, free), ca.DM.zeros(2))

    def events(self, mode: ArcMode) -> list:
        """(which event value, direction that ends the arc, kind) watched on arc ``mode``."""
        if not mode.saturated:
            return [(1, -1.0, "saturation")]  # primer leaves the cone
        out = [(0, -1.0 if mode.thrust else 1.0, "switch")]
        if mode.thrust:
            out.append((1, 1.0, "saturation"))  # primer re-enters the cone
        return out + [(2, -float(mode.sign), "sign")]

    def next_mode(self, mode: ArcMode, kind: str, p: np.ndarray) -> ArcMode:
        """The arc mode after an event of ``kind`` (:func:`esail_ocp.models.control_law.planar_next_mode`)."""
        return planar_next_mode(mode, kind, p)

    def mode_of(self, p: np.ndarray) -> ArcMode:
        """The branch of the control law that Eqs. (26)-(28) select at primer ``p`` (2,)."""
        lam_vr, lam_vtheta = float(p[0]), float(p[1])
        _, tau, _ = optimal_control(lam_vr, lam_vtheta, self.alpha_max)
        sign = 1 if lam_vtheta >= 0 else -1
        if tau == 0:
            # S <= 0 puts the primer more than 90 deg outside the cone: a coast arc is always
            # "saturated", and its event watches the cone edge for the switch back on.
            return ArcMode(thrust=False, saturated=True, sign=sign)
        saturated = saturation_margin(lam_vr, lam_vtheta, self.alpha_max) < 0.0
        return ArcMode(thrust=True, saturated=bool(saturated), sign=sign)

    def arc_control(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """u (2, n) on arc ``mode`` for primers ``p`` (2, n), numpy: the law of :meth:`symbolic`."""
        n = p.shape[1]
        if not mode.thrust:
            return np.zeros((2, n))
        if mode.saturated:
            a = mode.sign * self.alpha_max
            return np.vstack([np.full(n, np.cos(a)), np.full(n, np.sin(a))])
        return p / np.hypot(p[0], p[1])

    def law_violation(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Where the primers ``p`` (2, n) inside an arc of ``mode`` ask for another branch (bool, n)."""
        alpha_max = self.alpha_max
        eps = 1e-9 * float(np.max(np.hypot(p[0], p[1])))
        margin = saturation_margin(p[0], p[1], alpha_max)
        edge = p[0] * np.cos(alpha_max) + mode.sign * p[1] * np.sin(alpha_max)
        if mode.thrust:
            bad = edge < -eps if mode.saturated else margin < -eps
            if mode.saturated:
                bad |= (margin > eps) | (mode.sign * p[1] < -eps)  # re-entered the cone, or crossed it, unseen
            return bad
        _, _, switching = optimal_control(p[0], p[1], alpha_max)
        return switching > eps

    def control(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(alpha, tau, S) from Eqs. (26)-(28) for primers ``p`` (2,) or (2, n)."""
        p = np.asarray(p, dtype=float)
        return optimal_control(p[0], p[1], self.alpha_max)

    def event_values(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Event functions on arc ``mode``: switching function, saturation margin, lambda_vtheta.

        The switching function uses the mode's direction, which equals the law's inside the
        arc; each crosses zero exactly where the law changes branch.
        """
        lam_vr, lam_vtheta = float(p[0]), float(p[1])
        if mode.saturated:
            a = mode.sign * self.alpha_max
            switching = lam_vr * np.cos(a) + lam_vtheta * np.sin(a)
        else:
            switching = float(np.hypot(lam_vr, lam_vtheta))  # p . p / |p|
        return np.array([switching, saturation_margin(lam_vr, lam_vtheta, self.alpha_max), lam_vtheta])

    def event_gradient(self, p: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        """Gradient (2,) with respect to p of event function ``which`` (0, 1, 2) on arc ``mode``."""
        lam_vr, lam_vtheta = float(p[0]), float(p[1])
        norm = float(np.hypot(lam_vr, lam_vtheta))
        if which == 0:
            if mode.saturated:
                a = mode.sign * self.alpha_max
                return np.array([np.cos(a), np.sin(a)])
            return np.array([lam_vr / norm, lam_vtheta / norm])
        if which == 1:
            c = np.cos(self.alpha_max)
            return np.array([1.0 - c * lam_vr / norm, -c * lam_vtheta / norm])
        return np.array([0.0, 1.0])
