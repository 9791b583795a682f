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
integrates arc by arc and locates every event (:mod:`esail_ocp.indirect`). The control laws
themselves belong to the propulsion models (:class:`esail_ocp.models.esail.ConeLaw`,
:class:`esail_ocp.models.solar_sail.SolarLaw`); this module composes them with the state model. The state-costate
vector is z = (r, theta, v_r, v_theta, lambda_r, lambda_theta, lambda_vr, lambda_vtheta).
This module builds CasADi Functions only; it never imports Opti.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from esail_ocp.models.control_law import ArcMode
from esail_ocp.models.esail import ConeLaw, Sail, optimal_control, saturation_margin
from esail_ocp.models.polar import sail_dynamics
from esail_ocp.models.solar_sail import OPTICAL_NEWTON_STEPS, solar_sail_angle

__all__ = [
    "COSTATE_NAMES",
    "OPTICAL_NEWTON_STEPS",
    "ArcMode",
    "PMPSystem",
    "SolarPMPSystem",
    "arc_control",
    "hamiltonian",
    "mode_of",
    "optimal_control",
    "pmp_system",
    "saturation_margin",
    "solar_sail_angle",
]

#: Names of the costate components, in the order of the state (r, theta, v_r, v_theta).
COSTATE_NAMES = ("lambda_r", "lambda_theta", "lambda_vr", "lambda_vtheta")


def hamiltonian(x, lam, u, sail: Sail):
    """The Hamiltonian of the minimum-time problem, Mengali et al. 2008, Eq. (20).

    Parameters
    ----------
    x, lam : CasADi column (4,) or ndarray (4,) / (4, n)
        State (r, theta, v_r, v_theta) and costates, canonical units.
    u : CasADi column (2,) or ndarray (2,) / (2, n)
        The sail's control.
    sail : Sail or SolarSail
        The propulsion model.

    Returns
    -------
    CasADi scalar or ndarray (n,): H = lambda . f(x, u), with f :func:`polar_dynamics`.
    """
    f = sail_dynamics(x, u, sail)
    if isinstance(f, (ca.SX, ca.MX, ca.DM)):
        return ca.dot(lam, f)
    return np.sum(np.asarray(lam) * f, axis=0)


def mode_of(lam: np.ndarray, alpha_max: float) -> ArcMode:
    """The branch of the E-sail's control law at costate ``lam`` (4,) (:meth:`ConeLaw.mode_of`)."""
    return ConeLaw(alpha_max).mode_of(np.asarray(lam)[2:4])


def arc_control(lam: np.ndarray, mode: ArcMode, alpha_max: float) -> np.ndarray:
    """The E-sail's u (2, n) on arc ``mode`` for costates ``lam`` (4, n) (:meth:`ConeLaw.arc_control`)."""
    return ConeLaw(alpha_max).arc_control(np.asarray(lam)[2:4], mode)


class PMPSystem:
    """CasADi Functions of the state-costate system of a sail (built once per sail).

    The planar polar state model (:func:`esail_ocp.models.polar.sail_dynamics`) with the sail's
    own control law (``sail.control_law()``, :mod:`esail_ocp.models.control_law`), which is a
    function of the primer vector lambda_v = lam[2:4] alone; the costate equations come from the
    Hamiltonian by automatic differentiation. The same class serves every propulsion model.

    Attributes
    ----------
    control_law : object
        The sail's control law (``sail.control_law()``).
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

    def __init__(self, sail) -> None:
        self.sail = sail
        self.control_law = sail.control_law()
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
        u_law = self.control_law.symbolic(lam[2:4], mode)
        z_dot = ca.substitute(ca.vertcat(f, costate), u, u_law)
        self.rhs = ca.Function("z_dot", [z, mode], [z_dot], ["z", "mode"], ["z_dot"])
        phi = ca.SX.sym("phi", 8, 8)
        phi_dot = ca.mtimes(ca.jacobian(z_dot, z), phi)
        self.rhs_stm = ca.Function("z_phi_dot", [z, phi, mode], [z_dot, phi_dot], ["z", "phi", "mode"], ["z_dot", "phi_dot"])
        H_law = ca.substitute(H, u, u_law)
        self.hamiltonian_mode = ca.Function("H_mode", [z, mode], [H_law, ca.gradient(H_law, z)], ["z", "mode"], ["H", "dH_dz"])

    def events(self, mode: ArcMode) -> list:
        """(which event value, direction that ends the arc, kind) watched on arc ``mode``."""
        return self.control_law.events(mode)

    def next_mode(self, mode: ArcMode, kind: str, lam: np.ndarray) -> ArcMode:
        """The arc mode after an event of ``kind`` at costate ``lam`` (4,)."""
        return self.control_law.next_mode(mode, kind, np.asarray(lam)[2:4])

    def mode_of(self, lam: np.ndarray) -> ArcMode:
        """The branch of the control law at costate ``lam`` (4,)."""
        return self.control_law.mode_of(np.asarray(lam)[2:4])

    def arc_control(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """u (2, n) on arc ``mode`` for costates ``lam`` (4, n)."""
        return self.control_law.arc_control(np.asarray(lam)[2:4], mode)

    def law_violation(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Where the costates ``lam`` (4, n) inside an arc of ``mode`` ask for another branch (bool, n)."""
        return self.control_law.law_violation(np.asarray(lam)[2:4], mode)

    def control(self, lam: np.ndarray):
        """(alpha, tau, switching function) of the law for costates ``lam`` (4,) or (4, n)."""
        return self.control_law.control(np.asarray(lam, dtype=float)[2:4])

    def event_values(self, lam: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Event functions on arc ``mode``: switching function, saturation margin, lambda_vtheta."""
        return self.control_law.event_values(np.asarray(lam, dtype=float)[2:4], mode)

    def event_gradient(self, lam: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        """Gradient dg/dz (8,) of event function ``which`` (0, 1, 2) on arc ``mode``: the law's
        gradient with respect to the primer, placed at lambda_v's slots of z."""
        grad = np.zeros(8)
        grad[6:8] = self.control_law.event_gradient(np.asarray(lam, dtype=float)[2:4], mode, which)
        return grad


#: The solar sail's system is the same class with the solar sail's law (the old name).
SolarPMPSystem = PMPSystem


def pmp_system(sail) -> PMPSystem:
    """The state-costate system of ``sail`` with its own control law."""
    return PMPSystem(sail)
