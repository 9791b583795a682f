"""Pontryagin's maximum principle for minimum-time E-sail problems.

Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28). The Hamiltonian is built from the package's
single dynamics definition (:func:`esail_ocp.models.polar.polar_dynamics`) and the costate equations
lambda' = -dH/dx are produced by CasADi's automatic differentiation, never typed by hand.

The optimal control maximises lambda_v . u over the control set {u = tau (cos a, sin a):
tau in [0, 1], |a| <= alpha_max} (Eqs. (26)-(28)): the primer vector lambda_v = (lambda_vr,
lambda_vtheta) projected onto the cone, full throttle when the switching function
S = lambda_v . (cos a, sin a) is positive, coasting otherwise.

Along an extremal the control law has three branches that change only at isolated events:

* thrust on / off (S changes sign), where the state derivative jumps;
* steering free / saturated (alpha_lambda crosses alpha_max), where it is continuous;
* the sign of lambda_vtheta (which edge of the cone is used when saturated).

Within one *arc mode* (tau, saturated, sign) the right-hand side is smooth, so the shooting
integrates arc by arc and locates every event (:mod:`esail_ocp.indirect`). The state-costate
vector is z = (r, theta, v_r, v_theta, lambda_r, lambda_theta, lambda_vr, lambda_vtheta).
This module builds CasADi Functions only; it never imports Opti.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import sail_dynamics
from esail_ocp.models.solar_sail import ideal_cone_angle

#: Names of the costate components, in the order of the state (r, theta, v_r, v_theta).
COSTATE_NAMES = ("lambda_r", "lambda_theta", "lambda_vr", "lambda_vtheta")


def hamiltonian(x, lam, u, sail: Sail):
    """The Hamiltonian of the minimum-time problem, Mengali et al. 2008, Eq. (20).

    Parameters
    ----------
    x, lam : CasADi column (4,) or ndarray (4,) / (4, n)
        State (r, theta, v_r, v_theta) and costates, canonical units.
    u : CasADi column (2,) or ndarray (2,) / (2, n)
        Throttled thrust direction.
    sail : Sail
        Thrust law.

    Returns
    -------
    CasADi scalar or ndarray (n,): H = lambda . f(x, u), with f :func:`polar_dynamics`.
    """
    f = sail_dynamics(x, u, sail)
    if isinstance(f, (ca.SX, ca.MX, ca.DM)):
        return ca.dot(lam, f)
    return np.sum(np.asarray(lam) * f, axis=0)


@dataclass(frozen=True)
class ArcMode:
    """Branch of the optimal control law on one arc.

    Attributes
    ----------
    thrust : bool
        tau = 1 (True) or 0 (coasting).
    saturated : bool
        The primer vector lies outside the cone: alpha = sign * alpha_max (Eq. (26), second case).
    sign : int
        +1 or -1, the sign of lambda_vtheta (which edge of the cone; Eq. (26)).
    """

    thrust: bool
    saturated: bool
    sign: int

    def as_vector(self) -> np.ndarray:
        """(tau, saturated, sign) as the numeric mode parameter of the CasADi Functions."""
        return np.array([float(self.thrust), float(self.saturated), float(self.sign)])


def optimal_control(lam_vr, lam_vtheta, alpha_max: float):
    """Closed-form maximiser of lambda_v . u over the control set, Eqs. (26)-(28).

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


def mode_of(lam: np.ndarray, alpha_max: float) -> ArcMode:
    """The branch of the control law that Eqs. (26)-(28) select at costate ``lam`` (4,)."""
    lam_vr, lam_vtheta = float(lam[2]), float(lam[3])
    _, tau, _ = optimal_control(lam_vr, lam_vtheta, alpha_max)
    sign = 1 if lam_vtheta >= 0 else -1
    if tau == 0:
        # S <= 0 puts the primer more than 90 deg outside the cone: a coast arc is always
        # "saturated", and its event watches the cone edge for the switch back on.
        return ArcMode(thrust=False, saturated=True, sign=sign)
    saturated = saturation_margin(lam_vr, lam_vtheta, alpha_max) < 0.0
    return ArcMode(thrust=True, saturated=bool(saturated), sign=sign)


def saturation_margin(lam_vr, lam_vtheta, alpha_max: float):
    """lambda_vr - |lambda_v| cos(alpha_max): >= 0 iff alpha_lambda <= alpha_max (free steering)."""
    norm = ca.sqrt(lam_vr**2 + lam_vtheta**2) if isinstance(lam_vr, (ca.SX, ca.MX)) else np.hypot(lam_vr, lam_vtheta)
    return lam_vr - norm * np.cos(alpha_max)


def arc_control(lam: np.ndarray, mode: ArcMode, alpha_max: float) -> np.ndarray:
    """u (2, n) on arc ``mode`` for costates ``lam`` (4, n), numpy: the law of the arc as
    :func:`_mode_control` writes it for CasADi."""
    n = lam.shape[1]
    if not mode.thrust:
        return np.zeros((2, n))
    if mode.saturated:
        a = mode.sign * alpha_max
        return np.vstack([np.full(n, np.cos(a)), np.full(n, np.sin(a))])
    return lam[2:4] / np.hypot(lam[2], lam[3])


def _mode_control(lam, mode, alpha_max: float):
    """u(lambda) on the arc mode ``mode`` = (tau, saturated, sign), CasADi symbols.

    ``if_else`` (not a product with 0/1 flags) so that the free-steering direction
    lambda_v / |lambda_v|, undefined at lambda_v = 0, and its derivatives never enter a coast or
    saturated arc: 0 * NaN would be NaN.
    """
    tau, saturated, sign = mode[0], mode[1], mode[2]
    lam_v = lam[2:4]
    free = lam_v / ca.norm_2(lam_v)
    edge = ca.vertcat(np.cos(alpha_max), sign * np.sin(alpha_max))
    return ca.if_else(tau > 0.5, ca.if_else(saturated > 0.5, edge, free), ca.DM.zeros(2))


class PMPSystem:
    """CasADi Functions of the state-costate system of a sail (built once per sail).

    Attributes
    ----------
    hamiltonian_fn : casadi.Function
        (x, lam, u) -> H, Eq. (20).
    costate_fn : casadi.Function
        (x, lam, u) -> lambda' = -dH/dx at fixed u, Eqs. (21)-(24), by automatic differentiation.
    rhs : casadi.Function
        (z, mode) -> z' on one arc mode, u from the control law.
    rhs_stm : casadi.Function
        (z, phi, mode) -> (z', phi') with phi' = (dz'/dz) phi, the variational equations.
    hamiltonian_mode : casadi.Function
        (z, mode) -> H and its gradient dH/dz with u from the control law.
    """

    def __init__(self, sail: Sail) -> None:
        self.sail = sail
        x = ca.SX.sym("x", 4)
        lam = ca.SX.sym("lam", 4)
        u = ca.SX.sym("u", 2)
        mode = ca.SX.sym("mode", 3)
        H = hamiltonian(x, lam, u, sail)
        f = sail_dynamics(x, u, sail)
        costate = -ca.jacobian(H, x).T  # Euler-Lagrange equations, Eqs. (21)-(24); keeps sparsity
        self.hamiltonian_fn = ca.Function("H", [x, lam, u], [H], ["x", "lam", "u"], ["H"])
        self.costate_fn = ca.Function("lam_dot", [x, lam, u], [costate], ["x", "lam", "u"], ["lam_dot"])

        z = ca.vertcat(x, lam)
        u_law = self._control_law(lam, mode)
        z_dot = ca.substitute(ca.vertcat(f, costate), u, u_law)
        self.rhs = ca.Function("z_dot", [z, mode], [z_dot], ["z", "mode"], ["z_dot"])
        phi = ca.SX.sym("phi", 8, 8)
        phi_dot = ca.mtimes(ca.jacobian(z_dot, z), phi)
        self.rhs_stm = ca.Function("z_phi_dot", [z, phi, mode], [z_dot, phi_dot], ["z", "phi", "mode"], ["z_dot", "phi_dot"])
        H_law = ca.substitute(H, u, u_law)
        self.hamiltonian_mode = ca.Function("H_mode", [z, mode], [H_law, ca.gradient(H_law, z)], ["z", "mode"], ["H", "dH_dz"])

    def _control_law(self, lam, mode):
        """u(lambda) on arc ``mode`` (CasADi): Eqs. (26)-(28)."""
        return _mode_control(lam, mode, self.sail.alpha_max)

    @staticmethod
    def events(mode: ArcMode) -> list:
        """(which event value, direction that ends the arc, kind) watched on arc ``mode``."""
        if not mode.saturated:
            return [(1, -1.0, "saturation")]  # primer leaves the cone
        out = [(0, -1.0 if mode.thrust else 1.0, "switch")]
        if mode.thrust:
            out.append((1, 1.0, "saturation"))  # primer re-enters the cone
        return out + [(2, -float(mode.sign), "sign")]

    @staticmethod
    def next_mode(mode: ArcMode, kind: str, lam: np.ndarray) -> ArcMode:
        """The arc mode after an event of ``kind``: the branch whose event fired is flipped
        (instead of re-evaluating signs at g ~ 0)."""
        if kind == "switch":
            return replace(mode, thrust=not mode.thrust)
        if kind == "saturation":
            return replace(mode, saturated=not mode.saturated, sign=1 if lam[3] >= 0 else -1)
        return replace(mode, sign=-mode.sign)

    def mode_of(self, lam: np.ndarray) -> ArcMode:
        """The branch of the control law at costate ``lam`` (4,)."""
        return mode_of(lam, self.sail.alpha_max)

    def arc_control(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """u (2, n) on arc ``mode`` for costates ``lam`` (4, n)."""
        return arc_control(lam, mode, self.sail.alpha_max)

    def law_violation(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Where the costates ``lam`` (4, n) inside an arc of ``mode`` ask for another branch (bool, n)."""
        alpha_max = self.sail.alpha_max
        eps = 1e-9 * float(np.max(np.hypot(lam[2], lam[3])))
        margin = saturation_margin(lam[2], lam[3], alpha_max)
        edge = lam[2] * np.cos(alpha_max) + mode.sign * lam[3] * np.sin(alpha_max)
        if mode.thrust:
            bad = edge < -eps if mode.saturated else margin < -eps
            if mode.saturated:
                bad |= (margin > eps) | (mode.sign * lam[3] < -eps)  # re-entered the cone, or crossed it, unseen
            return bad
        _, _, switching = optimal_control(lam[2], lam[3], alpha_max)
        return switching > eps

    def control(self, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(alpha, tau, S) from Eqs. (26)-(28) for costates ``lam`` (4,) or (4, n)."""
        lam = np.asarray(lam, dtype=float)
        return optimal_control(lam[2], lam[3], self.sail.alpha_max)

    def event_values(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Event functions on arc ``mode``: switching function, saturation margin, lambda_vtheta.

        The switching function uses the mode's direction, which equals the law's inside the
        arc; each crosses zero exactly where the law changes branch.
        """
        lam_vr, lam_vtheta = float(lam[2]), float(lam[3])
        if mode.saturated:
            a = mode.sign * self.sail.alpha_max
            switching = lam_vr * np.cos(a) + lam_vtheta * np.sin(a)
        else:
            switching = float(np.hypot(lam_vr, lam_vtheta))  # lambda_v . lambda_v / |lambda_v|
        return np.array([switching, saturation_margin(lam_vr, lam_vtheta, self.sail.alpha_max), lam_vtheta])

    def event_gradient(self, lam: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        """Gradient dg/dz (8,) of event function ``which`` (0, 1, 2) on arc ``mode``."""
        lam_vr, lam_vtheta = float(lam[2]), float(lam[3])
        norm = float(np.hypot(lam_vr, lam_vtheta))
        grad = np.zeros(8)
        if which == 0:
            if mode.saturated:
                a = mode.sign * self.sail.alpha_max
                grad[6:8] = (np.cos(a), np.sin(a))
            else:
                grad[6:8] = (lam_vr / norm, lam_vtheta / norm)
        elif which == 1:
            c = np.cos(self.sail.alpha_max)
            grad[6:8] = (1.0 - c * lam_vr / norm, -c * lam_vtheta / norm)
        else:
            grad[7] = 1.0
        return grad


#: Newton steps that take the best grid angle to the optical sail's optimum.
OPTICAL_NEWTON_STEPS = 6


def solar_sail_angle(lam_vr, lam_vtheta, coefficients: tuple[float, float, float]):
    """The sail cone angle that maximises h = lambda_v . g(alpha) over (-90, 90) deg (CasADi symbols).

    For an ideal sail (b1 = b3 = 0) the closed form :func:`esail_ocp.models.solar_sail.ideal_cone_angle`.
    For the optical model of :mod:`esail_ocp.models.solar_sail` Newton's method on dh/dalpha = 0,
    :data:`OPTICAL_NEWTON_STEPS` steps from the best of that closed form and a 5-degree grid (h is
    concave near its peak). Where the peak value is negative the sail does better edge-on (h = 0
    at 90 deg): :class:`SolarPMPSystem` feathers there.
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


class SolarPMPSystem(PMPSystem):
    """The state-costate system of a flat solar sail (:class:`esail_ocp.models.solar_sail.SolarSail`).

    The control is the sail normal n = (cos alpha, sin alpha). The best attitude maximises
    h = lambda_v . g(alpha) (:func:`solar_sail_angle`), clipped to the cone |alpha| <= alpha_max
    (h is unimodal in alpha: beyond alpha_max the edge on the side of lambda_vtheta is best).
    Where even that best h is negative (the primer turned far sunward, possible for a non-ideal
    sail) the sail feathers, edge-on, with no thrust: the solar sail's counterpart of an E-sail's
    coast arc. Feathering needs alpha_max = 90 deg; inside a narrower cone the sail thrusts
    throughout, at the best admissible attitude even where h < 0. So the arc modes are the
    E-sail's: ``thrust`` (False: feathered), ``saturated`` and ``sign``; the switching function
    is the best admissible h, and the saturation margin is alpha_max^2 - alpha*^2 (>= 0 iff the
    steering is free).
    """

    def __init__(self, sail) -> None:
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
        super().__init__(sail)

    def _law(self, lam: np.ndarray):
        """(alpha*, margin, d margin / d lambda_v, best h, g) at costates ``lam`` (4, n), numpy."""
        lam = np.asarray(lam, dtype=float).reshape(4, -1)
        out = self._fns(lam[2][None, :], lam[3][None, :])
        return tuple(np.asarray(o, dtype=float) for o in out)

    def _control_law(self, lam, mode):
        tau, saturated, sign = mode[0], mode[1], mode[2]
        alpha = solar_sail_angle(lam[2], lam[3], self.sail.normalised_coefficients)
        free = ca.vertcat(ca.cos(alpha), ca.sin(alpha))
        edge = ca.vertcat(np.cos(self.sail.alpha_max), sign * np.sin(self.sail.alpha_max))
        feathered = ca.vertcat(0.0, sign)  # edge-on: g = 0
        return ca.if_else(tau > 0.5, ca.if_else(saturated > 0.5, edge, free), feathered)

    def events(self, mode: ArcMode) -> list:
        if not mode.thrust:
            return [(0, 1.0, "switch")]  # some attitude pushes along the primer again
        out = [(0, -1.0, "switch")] if self.can_feather else []
        if mode.saturated:
            return out + [(1, 1.0, "saturation"), (2, -float(mode.sign), "sign")]
        return out + [(1, -1.0, "saturation")]

    def next_mode(self, mode: ArcMode, kind: str, lam: np.ndarray) -> ArcMode:
        if kind == "switch" and not mode.thrust:  # unfeathering: the attitude the law asks for
            return ArcMode(thrust=True, saturated=bool(self._law(lam)[1][0, 0] < 0.0), sign=1 if lam[3] >= 0 else -1)
        return super().next_mode(mode, kind, lam)

    def mode_of(self, lam: np.ndarray) -> ArcMode:
        _, margin, _, best, _ = self._law(lam)
        sign = 1 if lam[3] >= 0 else -1
        return ArcMode(thrust=bool(best[0, 0] > 0.0 or not self.can_feather), saturated=bool(margin[0, 0] < 0.0), sign=sign)

    def arc_control(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        n = lam.shape[1]
        if not mode.thrust:
            return np.vstack([np.zeros(n), np.full(n, float(mode.sign))])
        if mode.saturated:
            a = mode.sign * self.sail.alpha_max
            return np.vstack([np.full(n, np.cos(a)), np.full(n, np.sin(a))])
        alpha = self._law(lam)[0].ravel()
        return np.vstack([np.cos(alpha), np.sin(alpha)])

    def _switching(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """h on the arc's own attitude (thrust arcs), or the best admissible h (feathered arcs)."""
        if mode.thrust:
            g = self.sail.thrust_shape(self.arc_control(lam, mode))
            return lam[2] * g[0] + lam[3] * g[1]
        return self._law(lam)[3].ravel()

    def law_violation(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        _, margin, _, best, _ = self._law(lam)
        margin, best = margin.ravel(), best.ravel()
        eps = 1e-9 * max(1.0, float(np.max(np.hypot(lam[2], lam[3]))))
        if not mode.thrust:
            return best > eps
        bad = (self._switching(lam, mode) < -eps) & self.can_feather
        if mode.saturated:
            return bad | (margin > 1e-9) | (mode.sign * lam[3] < -eps)
        return bad | (margin < -1e-9)

    def control(self, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(alpha, tau, best admissible h) for costates ``lam`` (4,) or (4, n); tau = 0 and
        alpha = +-90 deg where the sail feathers."""
        lam = np.asarray(lam, dtype=float)
        alpha, _, _, best, _ = self._law(lam)
        alpha, best = alpha.ravel(), best.ravel()
        lam_vt = np.atleast_1d(lam[3])
        alpha = np.clip(alpha, -self.sail.alpha_max, self.sail.alpha_max)
        tau = ((best > 0.0) | (not self.can_feather)).astype(float)
        alpha = np.where(tau > 0, alpha, np.where(lam_vt >= 0, np.pi / 2, -np.pi / 2))
        if lam.ndim == 1:
            return float(alpha[0]), float(tau[0]), float(best[0])
        return alpha, tau, best

    def event_values(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """(switching function, saturation margin, lambda_vtheta) on arc ``mode``."""
        lam = np.asarray(lam, dtype=float)
        switching = float(self._switching(lam.reshape(4, 1), mode)[0])
        return np.array([switching, float(self._law(lam)[1][0, 0]), float(lam[3])])

    def event_gradient(self, lam: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        grad = np.zeros(8)
        lam = np.asarray(lam, dtype=float)
        if which == 0:  # d h / d lambda_v = g at the attitude (the envelope theorem on free arcs)
            n = self.arc_control(lam.reshape(4, 1), mode) if mode.thrust else None
            grad[6:8] = self._law(lam)[4].ravel() if n is None else np.ravel(self.sail.thrust_shape(n))
        elif which == 1:
            grad[6:8] = self._law(lam)[2].ravel()
        else:
            grad[7] = 1.0
        return grad


def pmp_system(sail) -> PMPSystem:
    """The state-costate system of ``sail``'s propulsion: E-sail or solar sail."""
    return PMPSystem(sail) if sail.can_coast else SolarPMPSystem(sail)
