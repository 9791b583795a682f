"""The E-sail's thrust from the sail's attitude (Huo, Mengali & Quarta 2018).

Huo, Mengali & Quarta, "Electric sail thrust model from a geometrical perspective", J. Guidance,
Control, and Dynamics 41(3), 2018, derive the thrust of a flat spinning E-sail from the
orientation of its plane, with unit normal n (n . r_hat >= 0) at pitch angle psi from the
Sun-spacecraft line:

    a = (tau a_c / 2) (1 AU / r)^kappa [r_hat + (r_hat . n) n],     kappa = 7/6,

with a_c the acceleration at zero pitch at 1 AU and tau in [0, 1] the throttle (the electron
gun's duty). In units of a_c (1 AU / r)^kappa the control is that acceleration vector u; with
n = cos(psi) r_hat + sin(psi) e (e a unit vector normal to r_hat),

    u = tau [(3/4) r_hat + (1/4) (cos 2 psi r_hat + sin 2 psi e)],

so the full-throttle accelerations lie on the sphere |u - (3/4) r_hat| = 1/4 (docs/method.md,
section 19): |u| = 1 at psi = 0 (the cone model's radial thrust, so every radial result is the
cone model's), 1/2 edge-on (psi = 90 deg), and the widest cone angle asin(1/3) = 19.47 deg at
psi = arctan(sqrt 2) = 54.74 deg, where |u| = 1 / sqrt 2.

- Direct set (the convex hull of the attainable accelerations, each attained by some throttle
  and attitude): |u - (3 tau / 4) r_hat| <= tau / 4 with 0 <= tau <= 1, a second-order cone in
  (u, tau). Its apex u = tau = 0 is a coast's control, where the squared form has no gradient
  (the trouble of the 3D thrust cone, section 15), so it is written as the cone's "pair" form is:
  an angle chi per sample (twice the pitch on the boundary) puts u - (3 tau / 4) r_hat on the line
  at chi, w sin(chi) - s cos(chi) = 0 with w = u_r - 3 tau / 4, and the signed length along it
  within +-tau / 4; in 3D an angle beta first turns the transverse part onto one line, as for the
  cone. Without a pitch limit the gradients at the apex are independent (LICQ). A pitch limit psi_max below
  arctan(sqrt 2) cuts the set by the cone of half-angle gamma, tan(gamma) = sin(2 psi_max) /
  (3 + cos(2 psi_max)): two linear inequalities on (u_r, s), as the cone model's; at the apex
  they are active too, five constraints on three unknowns (MFCQ holds there, LICQ does not).
- PMP law (:class:`HuoLaw`): the best full-throttle u is the sphere's point farthest along the
  primer p, u = (3/4) r_hat + (1/4) p / |p| (the sail normal bisects r_hat and p), so the pitch
  is half the primer's angle theta_p from the Sun line and the switching function is
  S = (3/4) p_r + (1/4) |p|: thrust while theta_p < 109.47 deg. With a pitch limit,
  psi = min(theta_p / 2, psi_max) and S = |p| [(3/4) cos(theta_p) + (1/4) cos(theta_p - 2 psi)].

This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import canonical_to_mm_s2, mm_s2_to_canonical
from esail_ocp.models.base import PropulsionBase
from esail_ocp.models.control_law import ArcMode, planar_next_mode
from esail_ocp.models.esail import KAPPA_DEFAULT, _law_key, a0_mm_s2_in_range, power_law_acceleration
from esail_ocp.models.solar3d import SolarLaw3D

#: The pitch [rad] of the widest thrust cone, arctan(sqrt 2) (module docstring).
WIDEST_PITCH = math.atan(math.sqrt(2.0))
#: The widest cone angle [rad] of the thrust, asin(1/3) = 19.47 deg.
WIDEST_CONE = math.asin(1.0 / 3.0)
#: The names of the direct set's variables per control sample (module docstring).
THROTTLE, PITCH_LINE, TRANSVERSE_LINE = "control.tau", "control.chi", "control.beta"


def attitude_thrust(pitch, tau=1.0):
    """(u_r, u_t) of pitch ``pitch`` [rad] (signed: the side of the normal) and throttle ``tau``:
    the acceleration in units of a_c (1 AU / r)^kappa, Huo et al. 2018 (module docstring)."""
    pitch = np.asarray(pitch, dtype=float)
    return np.stack([tau * (3.0 + np.cos(2.0 * pitch)) / 4.0, tau * np.sin(2.0 * pitch) / 4.0])


def sail_thrust(normal):
    """u = (1/2) [r_hat + (r_hat . n) n] for unit sail normals ``normal`` (2, n) or (3, n) in a
    frame whose first axis is the Sun line: the model's definition, at full throttle."""
    n = np.asarray(normal, dtype=float)
    r_hat = np.zeros_like(n)
    r_hat[0] = 1.0
    return 0.5 * (r_hat + n[0] * n)


def cone_half_angle(pitch_max: float | None) -> float:
    """The thrust's widest cone angle [rad] with the pitch limited to ``pitch_max`` [rad] (None:
    no limit): atan(sin 2 psi / (3 + cos 2 psi)) at psi = min(pitch_max, arctan(sqrt 2))."""
    psi = WIDEST_PITCH if pitch_max is None else min(float(pitch_max), WIDEST_PITCH)
    return math.atan2(math.sin(2.0 * psi), 3.0 + math.cos(2.0 * psi))


def throttle_and_pitch(u) -> tuple[np.ndarray, np.ndarray]:
    """The throttle tau and pitch psi [rad] that give accelerations ``u`` (2, n) or (3, n) of the
    direct set: u = tau s with s on the far part of the sphere |s - (3/4) r_hat| = 1/4 (where
    the ray along u leaves it). psi is signed by u_t in the plane, >= 0 in 3D, NaN where tau = 0."""
    u = np.asarray(u, dtype=float)
    u = u.reshape(u.shape[0], -1)
    transverse = u[1] if u.shape[0] == 2 else np.hypot(u[1], u[2])
    norm = np.hypot(u[0], transverse)
    cos_phi = np.clip(u[0] / np.where(norm > 0, norm, 1.0), -1.0, 1.0)
    # |t d - (3/4) r_hat| = 1/4 along the unit direction d: t^2 - (3/2) t cos(phi) + 1/2 = 0, far root
    far = 0.75 * cos_phi + np.sqrt(np.maximum(0.5625 * cos_phi**2 - 0.5, 0.0))
    tau = np.where(norm > 0, norm / np.where(far > 0, far, 1.0), 0.0)
    s_r = np.where(tau > 0, u[0] / np.where(tau > 0, tau, 1.0), 1.0)
    s_t = np.where(tau > 0, transverse / np.where(tau > 0, tau, 1.0), 0.0)
    pitch = 0.5 * np.arctan2(np.abs(s_t), s_r - 0.75)
    if u.shape[0] == 2:
        pitch = np.where(u[1] < 0, -pitch, pitch)
    return tau, np.where(tau > 0, pitch, np.nan)


def _planar_set(u_r, s, tau, chi, tan_cone):
    """The direct set's constraints in the plane of r_hat and the transverse line (module docstring)."""
    w = u_r - 0.75 * tau
    along = w * ca.cos(chi) + s * ca.sin(chi)
    out = [w * ca.sin(chi) - s * ca.cos(chi) == 0, along - 0.25 * tau <= 0, -along - 0.25 * tau <= 0, tau - 1.0 <= 0]
    if tan_cone is not None:
        out += [s - u_r * tan_cone <= 0, -s - u_r * tan_cone <= 0]
    return out


def _planar_initial(u_r, s) -> tuple[np.ndarray, np.ndarray]:
    """(tau, chi) of the planar set for controls (u_r, s), clipped to the set's throttle range."""
    u_r, s = np.asarray(u_r, dtype=float), np.asarray(s, dtype=float)
    tau, _ = throttle_and_pitch(np.vstack([u_r, s]))
    tau = np.clip(np.nan_to_num(tau), 0.0, 1.0)
    return tau, np.arctan2(s, u_r - 0.75 * tau)


@dataclass(frozen=True)
class HuoSail(PropulsionBase):
    """An E-sail whose thrust follows from its attitude (Huo, Mengali & Quarta 2018; module docstring).

    Parameters
    ----------
    a0_mm_s2 : float
        a_c: the acceleration at zero pitch at 1 AU in mm/s^2, in (0, 100] (:data:`esail_ocp.models.esail.MAX_A0_MM_S2`).
    pitch_max_deg : float or None
        Largest pitch angle between the sail normal and the Sun line, in (0, 90] degrees; None
        (the default) for none. A limit at or above arctan(sqrt 2) = 54.74 deg never binds.
    kappa : float
        Exponent of the thrust law (1 AU / r)^kappa, finite and > 0; 7/6 by default.
    law : object, optional
        Another thrust law's ratio(r) (as for :class:`esail_ocp.Sail`), replacing the power law.

    Attributes
    ----------
    a0 : float
        ``a0_mm_s2`` in canonical units, derived.
    alpha_max : float
        The thrust's widest cone angle [rad], derived: asin(1/3), or less with a pitch limit.
    alpha_max_deg : float
        The same in degrees.

    Examples
    --------
    >>> from esail_ocp import HuoSail
    >>> sail = HuoSail(a0_mm_s2=1.0)
    >>> round(sail.alpha_max_deg, 4)
    19.4712
    """

    a0_mm_s2: float
    pitch_max_deg: float | None = None
    kappa: float = KAPPA_DEFAULT
    law: object = None
    a0: float = field(init=False, repr=False)
    alpha_max: float = field(init=False, repr=False)
    alpha_max_deg: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "a0_mm_s2", a0_mm_s2_in_range(self.a0_mm_s2))
        object.__setattr__(self, "kappa", _validate.positive("kappa", self.kappa))
        if self.pitch_max_deg is not None:
            pitch = _validate.in_range("pitch_max_deg", self.pitch_max_deg, 0.0, 90.0, low_open=True)
            object.__setattr__(self, "pitch_max_deg", pitch)
        if self.law is not None:
            ratio = getattr(self.law, "ratio", None)
            value = ratio(1.0) if callable(ratio) else None
            if value is None or not math.isfinite(float(value)) or abs(float(value) - 1.0) > 1e-9:
                raise ValueError(f"law = {self.law!r} is out of range: must have ratio(r) with ratio(1 AU) = 1")
        object.__setattr__(self, "a0", mm_s2_to_canonical(self.a0_mm_s2))
        cone = cone_half_angle(self.pitch_max)
        object.__setattr__(self, "alpha_max", cone)
        object.__setattr__(self, "alpha_max_deg", math.degrees(cone))

    #: Thrust can be switched off (the electron gun), as for the cone model.
    can_coast = True
    #: The switching-structure refinement knows this model's arcs (esail_ocp.direct.arcs.AttitudeArcs).
    refinable = True
    #: The propulsion system's name (:data:`esail_ocp.models.by_name.PROPULSIONS`).
    propulsion = "esail-huo"
    #: The thrust follows from the sail's attitude: the refinement's arcs are the attitude model's.
    steers_by_attitude = True
    #: The thrust cone is the model's own (asin(1/3), or the pitch limit's), not a parameter.
    cone_is_a_parameter = False

    @property
    def pitch_max(self) -> float | None:
        """The pitch limit [rad], or None when there is none or it cannot bind (>= arctan(sqrt 2))."""
        if self.pitch_max_deg is None or math.radians(self.pitch_max_deg) >= WIDEST_PITCH:
            return None
        return math.radians(self.pitch_max_deg)

    # -- the thrust law

    def acceleration(self, r):
        """a_c (1 AU / r)^kappa [canonical] at Sun distance ``r`` [AU]: the acceleration at zero pitch."""
        if self.law is not None:
            return self.a0 * self.law.ratio(r)
        return power_law_acceleration(r, self.a0, self.kappa)

    def acceleration_mm_s2(self, r_au):
        """:meth:`acceleration` in mm/s^2 at Sun distance ``r_au`` (AU, array-like)."""
        return canonical_to_mm_s2(self.acceleration(np.asarray(r_au, dtype=float)))

    def thrust_shape(self, u):
        """The acceleration over a_c (1 AU / r)^kappa: the control u itself."""
        return u

    def throttle(self, u) -> np.ndarray:
        """The throttle tau of controls ``u`` (:func:`throttle_and_pitch`)."""
        return throttle_and_pitch(u)[0]

    def pitch(self, u) -> np.ndarray:
        """The sail's pitch [rad] of controls ``u`` (:func:`throttle_and_pitch`), NaN while coasting."""
        return throttle_and_pitch(u)[1]

    def transverse_fraction(self) -> float:
        """The largest transverse acceleration over a_c (1 AU / r)^kappa: sin(2 psi) / 4 at
        psi = min(45 deg, pitch limit) (for flight-time scales)."""
        psi = math.pi / 4.0 if self.pitch_max is None else min(math.pi / 4.0, self.pitch_max)
        return math.sin(2.0 * psi) / 4.0

    def guess_angle(self) -> float:
        """Thrust angle [rad] of a first guess: that of the largest transverse acceleration."""
        psi = math.pi / 4.0 if self.pitch_max is None else min(math.pi / 4.0, self.pitch_max)
        return math.atan2(math.sin(2.0 * psi), 3.0 + math.cos(2.0 * psi))

    def full_thrust(self, alpha: float) -> np.ndarray:
        """The full-throttle control (2,) at thrust angle ``alpha`` [rad] (``|alpha|`` <= the widest
        cone): where the ray at alpha leaves the sphere ``|u - (3/4) r_hat| = 1/4`` (its far part)."""
        c = math.cos(min(abs(alpha), self.alpha_max))
        length = 0.75 * c + math.sqrt(max(0.5625 * c * c - 0.5, 0.0))
        return length * np.array([math.cos(alpha), math.sin(alpha)])

    def guess_steering(self, u_thrust: np.ndarray, sign: float):
        """The control of a flown first guess's thrust arc: ``u_thrust`` itself."""
        return u_thrust

    def guess_steering_label(self, u_thrust: np.ndarray) -> str:
        """What :meth:`guess_steering` flies, for messages."""
        return f"full thrust at a cone angle of {math.degrees(math.atan2(u_thrust[1], u_thrust[0])):g} deg"

    def thrust_law_label(self) -> str:
        """The thrust law in words (for tables and plots)."""
        base = "attitude model (Huo et al. 2018), (1 AU / r)^kappa" if self.law is None else f"attitude model, {self.law!r}"
        return base if self.pitch_max_deg is None else f"{base}, pitch <= {self.pitch_max_deg:g} deg"

    # -- what a built direct problem needs (esail_ocp.direct.core)

    def direct_parameters(self) -> np.ndarray:
        """(a_c, kappa, tan gamma): gamma the pitch-limited cone (0 when no limit binds)."""
        return np.array([self.a0, self.kappa, 0.0 if self.pitch_max is None else math.tan(self.alpha_max)])

    def direct_shape(self) -> str:
        """What a built direct problem bakes in: the thrust law, and whether a pitch limit binds."""
        return f"esail-huo law={_law_key(self.law)} pitch_limit={self.pitch_max is not None}"

    relaxed_first = False
    guess_stretches = ()
    guess_is_flown = False

    def relaxation_is_exact(self, u) -> bool:
        """The direct set is the exact hull: always."""
        return True

    def parametric_acceleration(self, r, p):
        """:meth:`acceleration` with (a_c, kappa) taken from ``p`` (:meth:`direct_parameters`)."""
        if self.law is not None:
            return p[0] * self.law.ratio(r)
        return power_law_acceleration(r, p[0], p[1])

    def _tan_cone(self, p):
        return None if self.pitch_max is None else p[2]

    def direct_control_set(self, u_r, u_theta, p, relaxed: bool = False, variable=None) -> list:
        """The direct set (module docstring) as Opti constraints on CasADi rows ``u_r``,
        ``u_theta``; ``variable(name, rows, cols)`` creates its throttle and pitch-line angle."""
        m = u_r.shape[1]
        tau, chi = variable(THROTTLE, 1, m), variable(PITCH_LINE, 1, m)
        return _planar_set(u_r, u_theta, tau, chi, self._tan_cone(p))

    def direct_control_initial(self, u) -> dict:
        """Starting values of the variables :meth:`direct_control_set` adds, for controls ``u`` (2, m)."""
        tau, chi = _planar_initial(u[0], u[1])
        return {THROTTLE: tau[None, :], PITCH_LINE: chi[None, :]}

    def direct_control_set_3d(self, u, p, relaxed: bool = False, variable=None) -> list:
        """The direct set in 3D: an angle beta puts the transverse part on one line, on which the
        planar set acts (module docstring)."""
        m = u.shape[1]
        beta = variable(TRANSVERSE_LINE, 1, m)
        tau, chi = variable(THROTTLE, 1, m), variable(PITCH_LINE, 1, m)
        u_r, u_t, u_n = u[0, :], u[1, :], u[2, :]
        s = u_t * ca.cos(beta) + u_n * ca.sin(beta)
        return [u_t * ca.sin(beta) - u_n * ca.cos(beta) == 0, *_planar_set(u_r, s, tau, chi, self._tan_cone(p))]

    def direct_control_initial_3d(self, u) -> dict:
        """Starting values of the variables :meth:`direct_control_set_3d` adds, for controls ``u`` (3, m)."""
        u = np.asarray(u, dtype=float)
        beta = np.arctan(np.divide(u[2], u[1], out=np.zeros_like(u[2]), where=np.abs(u[1]) > 0))
        beta = np.where((np.abs(u[1]) == 0) & (np.abs(u[2]) > 0), math.pi / 2, beta)
        s = u[1] * np.cos(beta) + u[2] * np.sin(beta)
        tau, chi = _planar_initial(u[0], s)
        return {TRANSVERSE_LINE: beta[None, :], THROTTLE: tau[None, :], PITCH_LINE: chi[None, :]}

    # -- the PMP law

    def control_law(self) -> "HuoLaw":
        """The PMP control law in the plane (:class:`HuoLaw`)."""
        return HuoLaw(self.pitch_max)

    def control_law_3d(self) -> SolarLaw3D:
        """The PMP control law in 3D: the planar law turned about the Sun line."""
        return SolarLaw3D(HuoLaw(self.pitch_max))


class HuoLaw:
    """The attitude model's PMP control law on the primer p = (p_r, p_t) (module docstring).

    The interface of :mod:`esail_ocp.models.control_law`. Without a binding pitch limit the
    thrust arcs steer freely (``saturated`` False) and a coast is entered and left where
    S = (3/4) p_r + (1/4) |p| crosses zero; with one, the pitch saturates where theta_p passes
    2 psi_max, and a coast, entered beyond it, is "saturated" as the cone law's.
    """

    def __init__(self, pitch_max: float | None) -> None:
        self.pitch_max = pitch_max
        #: The thrust's widest cone angle [rad] (the interface's ``alpha_max``).
        self.alpha_max = cone_half_angle(pitch_max)
        # The primer angle at which the pitch saturates (cos of twice the pitch limit).
        self._cos_line = math.cos(2.0 * (WIDEST_PITCH if pitch_max is None else pitch_max))

    def _edge(self, sign: float) -> np.ndarray:
        psi = self.pitch_max
        return np.array([(3.0 + math.cos(2.0 * psi)) / 4.0, sign * math.sin(2.0 * psi) / 4.0])

    def symbolic(self, p, mode):
        """u(p) on arc ``mode`` = (tau, saturated, sign), CasADi symbols (``if_else``, so p / |p|
        never enters an arc where it is undefined)."""
        tau, saturated, sign = mode[0], mode[1], mode[2]
        free = ca.vertcat(0.75, 0.0) + 0.25 * p / ca.norm_2(p)
        if self.pitch_max is None:
            thrust = free
        else:
            c, s = math.cos(2.0 * self.pitch_max), math.sin(2.0 * self.pitch_max)
            thrust = ca.if_else(saturated > 0.5, ca.vertcat((3.0 + c) / 4.0, sign * s / 4.0), free)
        return ca.if_else(tau > 0.5, thrust, ca.DM.zeros(2))

    def _optimal(self, p: np.ndarray):
        """(u (2, n), tau, S, saturated) of the law for primers ``p`` (2, n)."""
        p = np.asarray(p, dtype=float).reshape(2, -1)
        norm = np.hypot(p[0], p[1])
        theta = np.arccos(np.clip(p[0] / np.where(norm > 0, norm, 1.0), -1.0, 1.0))
        sign = np.where(p[1] >= 0, 1.0, -1.0)
        limit = math.pi if self.pitch_max is None else 2.0 * self.pitch_max
        saturated = theta > limit
        line = np.minimum(theta, limit)  # twice the pitch
        u = np.vstack([0.75 + 0.25 * np.cos(line), 0.25 * sign * np.sin(line)])
        switching = p[0] * u[0] + p[1] * u[1]
        tau = np.where(switching > 0, 1.0, 0.0)
        return u, tau, switching, saturated

    def events(self, mode: ArcMode) -> list:
        """(which event value, direction that ends the arc, kind) watched on arc ``mode``."""
        if self.pitch_max is None:
            return [(0, -1.0 if mode.thrust else 1.0, "switch")]
        if not mode.saturated:
            return [(1, -1.0, "saturation")]  # free steering ends where the pitch saturates
        out = [(0, -1.0 if mode.thrust else 1.0, "switch")]
        if mode.thrust:
            out.append((1, 1.0, "saturation"))
        return out + [(2, -float(mode.sign), "sign")]

    def next_mode(self, mode: ArcMode, kind: str, p: np.ndarray) -> ArcMode:
        """The arc mode after an event of ``kind`` (:func:`esail_ocp.models.control_law.planar_next_mode`)."""
        return planar_next_mode(mode, kind, p)

    def mode_of(self, p: np.ndarray) -> ArcMode:
        """The branch of the law at primer ``p`` (2,)."""
        _, tau, _, saturated = self._optimal(p)
        sign = 1 if float(p[1]) >= 0 else -1
        if float(tau[0]) == 0.0:
            # Without a binding limit a coast is a free arc switched off; with one, the primer is
            # beyond the saturation line (S > 0 on the whole free range), as the cone law's coast.
            return ArcMode(thrust=False, saturated=self.pitch_max is not None, sign=sign)
        return ArcMode(thrust=True, saturated=bool(saturated[0]), sign=sign)

    def margin(self, p) -> np.ndarray:
        """p_r - |p| cos(2 psi_max): >= 0 iff the pitch does not saturate."""
        p = np.asarray(p, dtype=float)
        return p[0] - np.hypot(p[0], p[1]) * self._cos_line

    def arc_control(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """u (2, n) on arc ``mode`` for primers ``p`` (2, n), numpy: the law of :meth:`symbolic`."""
        p = np.asarray(p, dtype=float)
        n = p.shape[1]
        if not mode.thrust:
            return np.zeros((2, n))
        if mode.saturated and self.pitch_max is not None:
            return np.repeat(self._edge(mode.sign)[:, None], n, axis=1)
        return np.array([[0.75], [0.0]]) + 0.25 * p / np.hypot(p[0], p[1])

    def _mode_switching(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """The switching function of the mode's own control (equal to the law's inside the arc)."""
        if mode.saturated and self.pitch_max is not None:
            edge = self._edge(mode.sign)
            return p[0] * edge[0] + p[1] * edge[1]
        return 0.75 * p[0] + 0.25 * np.hypot(p[0], p[1])

    def law_violation(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Where the primers ``p`` (2, n) inside an arc of ``mode`` ask for another branch (bool, n)."""
        p = np.asarray(p, dtype=float)
        eps = 1e-9 * float(np.max(np.hypot(p[0], p[1])))
        switching = self._mode_switching(p, mode)
        if self.pitch_max is None:
            return switching < -eps if mode.thrust else switching > eps
        margin = self.margin(p)
        if mode.thrust:
            if mode.saturated:
                return (switching < -eps) | (margin > eps) | (mode.sign * p[1] < -eps)
            return margin < -eps
        # a coast: the law's own switching function, whichever side the primer is on (a missed
        # sign change must not hide a switch back on)
        return self._optimal(p)[2] > eps

    def control(self, p: np.ndarray):
        """(thrust angle [rad], tau, S) of the law for primers ``p`` (2,) or (2, n)."""
        u, tau, switching, _ = self._optimal(p)
        alpha = np.arctan2(u[1], u[0])
        if np.ndim(p) == 1:
            return float(alpha[0]), float(tau[0]), float(switching[0])
        return alpha, tau, switching

    def event_values(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """(switching function of the mode, saturation margin, p_t)."""
        p = np.asarray(p, dtype=float)
        return np.array([float(self._mode_switching(p, mode)), float(self.margin(p)), float(p[1])])

    def event_gradient(self, p: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        """Gradient (2,) with respect to p of event function ``which`` (0, 1, 2) on arc ``mode``."""
        p = np.asarray(p, dtype=float)
        unit = p / float(np.hypot(p[0], p[1]))
        if which == 0:
            if mode.saturated and self.pitch_max is not None:
                return self._edge(mode.sign)
            return np.array([0.75, 0.0]) + 0.25 * unit
        if which == 1:
            return np.array([1.0, 0.0]) - self._cos_line * unit
        return np.array([0.0, 1.0])
