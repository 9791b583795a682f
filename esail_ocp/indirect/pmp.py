"""Pontryagin's maximum principle for minimum-time E-sail problems.

Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28). The Hamiltonian is built from the package's
single dynamics definition, the mission's state model (:mod:`esail_ocp.models.state_model`;
planar polar, :func:`esail_ocp.models.polar.polar_dynamics`, for the papers' missions), and the
costate equations lambda' = -dH/dx are produced by CasADi's automatic differentiation, never
typed by hand.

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
vector is z = (x, lambda), 2 n_states long; planar polar: z = (r, theta, v_r, v_theta,
lambda_r, lambda_theta, lambda_vr, lambda_vtheta).
This module builds CasADi Functions only; it never imports Opti.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from esail_ocp.models.control_law import ArcMode
from esail_ocp.models.esail import ConeLaw, Sail, optimal_control, saturation_margin
from esail_ocp.models.polar import COSTATE_NAMES, PLANAR_POLAR, sail_dynamics
from esail_ocp.models.solar_sail import OPTICAL_NEWTON_STEPS, solar_sail_angle

__all__ = [
    "COSTATE_NAMES",
    "OPTICAL_NEWTON_STEPS",
    "ArcMode",
    "PMPSystem",
    "arc_control",
    "hamiltonian",
    "mode_of",
    "optimal_control",
    "pmp_system",
    "saturation_margin",
    "solar_sail_angle",
]


def hamiltonian(x, lam, u, sail: Sail, state_model=PLANAR_POLAR):
    """The Hamiltonian of the minimum-time problem, Mengali et al. 2008, Eq. (20).

    Parameters
    ----------
    x, lam : CasADi column (n_states,) or ndarray (n_states,) / (n_states, n)
        State and costates, canonical units (planar polar: (r, theta, v_r, v_theta)).
    u : CasADi column (n_controls,) or ndarray (n_controls,) / (n_controls, n)
        The sail's control.
    sail : Sail or SolarSail
        The propulsion model.
    state_model : optional
        The state model (:mod:`esail_ocp.models.state_model`), planar polar by default.

    Returns
    -------
    CasADi scalar or ndarray (n,): H = lambda . f(x, u), with f the state model's dynamics.
    """
    f = sail_dynamics(x, u, sail, state_model)
    if isinstance(f, (ca.SX, ca.MX, ca.DM)):
        return ca.dot(lam, f)
    return np.sum(np.asarray(lam) * f, axis=0)


def mode_of(lam: np.ndarray, alpha_max: float) -> ArcMode:
    """The branch of the E-sail's control law at planar polar costate ``lam`` (4,) (:meth:`ConeLaw.mode_of`)."""
    return ConeLaw(alpha_max).mode_of(PLANAR_POLAR.primer(None, np.asarray(lam)))


def arc_control(lam: np.ndarray, mode: ArcMode, alpha_max: float) -> np.ndarray:
    """The E-sail's u (2, n) on arc ``mode`` for planar polar costates ``lam`` (4, n) (:meth:`ConeLaw.arc_control`)."""
    return ConeLaw(alpha_max).arc_control(PLANAR_POLAR.primer(None, np.asarray(lam)), mode)


class PMPSystem:
    """CasADi Functions of the state-costate system of a sail (built once per sail).

    The state model (``state_model``, :mod:`esail_ocp.models.state_model`; planar polar by
    default) with the sail's own control law (``sail.control_law()``,
    :mod:`esail_ocp.models.control_law`), which is a function of the primer vector
    ``state_model.primer(x, lam)`` alone; the costate equations come from the Hamiltonian by
    automatic differentiation. The same class serves every propulsion and state model.

    The numeric methods take the costates ``lam`` and, as keyword ``x``, the states: a state
    model whose primer depends on the state needs them (the planar polar one does not).

    Attributes
    ----------
    state_model : object
        The state model; ``n`` its number of states (z has 2 n components).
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

    def __init__(self, sail, state_model=PLANAR_POLAR) -> None:
        self.sail = sail
        self.state_model = state_model
        self.control_law = _control_law(sail, state_model)
        self.n = n = state_model.n_states
        x = ca.SX.sym("x", n)
        lam = ca.SX.sym("lam", n)
        u = ca.SX.sym("u", state_model.n_controls)
        mode = ca.SX.sym("mode", 3)
        H = hamiltonian(x, lam, u, sail, state_model)
        f = sail_dynamics(x, u, sail, state_model)
        costate = -ca.jacobian(H, x).T  # Euler-Lagrange equations, Eqs. (21)-(24); keeps sparsity
        self.hamiltonian_fn = ca.Function("H", [x, lam, u], [H], ["x", "lam", "u"], ["H"])
        self.costate_fn = ca.Function("lam_dot", [x, lam, u], [costate], ["x", "lam", "u"], ["lam_dot"])

        z = ca.vertcat(x, lam)
        primer = state_model.primer(x, lam)
        # d(primer)/dz places the law's event gradients (taken in the primer) in z's slots.
        self._primer_jacobian = ca.Function("primer_z", [z], [ca.jacobian(primer, z)])
        self._primer_uses_x = bool(ca.depends_on(primer, x))
        u_law = self.control_law.symbolic(primer, mode)
        z_dot = ca.substitute(ca.vertcat(f, costate), u, u_law)
        self.rhs = ca.Function("z_dot", [z, mode], [z_dot], ["z", "mode"], ["z_dot"])
        phi = ca.SX.sym("phi", 2 * n, 2 * n)
        phi_dot = ca.mtimes(ca.jacobian(z_dot, z), phi)
        self.rhs_stm = ca.Function("z_phi_dot", [z, phi, mode], [z_dot, phi_dot], ["z", "phi", "mode"], ["z_dot", "phi_dot"])
        H_law = ca.substitute(H, u, u_law)
        self.hamiltonian_mode = ca.Function("H_mode", [z, mode], [H_law, ca.gradient(H_law, z)], ["z", "mode"], ["H", "dH_dz"])

    def events(self, mode: ArcMode) -> list:
        """(which event value, direction that ends the arc, kind) watched on arc ``mode``."""
        return self.control_law.events(mode)

    def primer(self, lam: np.ndarray, x: np.ndarray | None = None) -> np.ndarray:
        """The primer vector of costates ``lam`` (n_states,) or (n_states, n) at states ``x``."""
        if x is None and self._primer_uses_x:
            raise ValueError(
                f"x = None is out of range: the primer of state model {self.state_model.shape_key()!r} depends on the state"
            )
        return np.asarray(self.state_model.primer(x, np.asarray(lam, dtype=float)), dtype=float)

    def next_mode(self, mode: ArcMode, kind: str, lam: np.ndarray, x: np.ndarray | None = None) -> ArcMode:
        """The arc mode after an event of ``kind`` at costate ``lam`` (n_states,)."""
        return self.control_law.next_mode(mode, kind, self.primer(lam, x))

    def mode_of(self, lam: np.ndarray, x: np.ndarray | None = None) -> ArcMode:
        """The branch of the control law at costate ``lam`` (n_states,)."""
        return self.control_law.mode_of(self.primer(lam, x))

    def arc_control(self, lam: np.ndarray, mode: ArcMode, x: np.ndarray | None = None) -> np.ndarray:
        """u (n_controls, n) on arc ``mode`` for costates ``lam`` (n_states, n)."""
        return self.control_law.arc_control(self.primer(lam, x), mode)

    def law_violation(self, lam: np.ndarray, mode: ArcMode, x: np.ndarray | None = None) -> np.ndarray:
        """Where the costates ``lam`` (n_states, n) inside an arc of ``mode`` ask for another branch (bool, n)."""
        return self.control_law.law_violation(self.primer(lam, x), mode)

    def control(self, lam: np.ndarray, x: np.ndarray | None = None):
        """(alpha, tau, switching function) of the law for costates ``lam`` (n_states,) or (n_states, n)."""
        return self.control_law.control(self.primer(lam, x))

    def event_values(self, lam: np.ndarray, mode: ArcMode, x: np.ndarray | None = None) -> np.ndarray:
        """Event functions on arc ``mode``: switching function, saturation margin, lambda_vtheta."""
        return self.control_law.event_values(self.primer(lam, x), mode)

    def event_gradient(self, lam: np.ndarray, mode: ArcMode, which: int, x: np.ndarray | None = None) -> np.ndarray:
        """Gradient dg/dz (2 n_states,) of event function ``which`` (0, 1, 2) on arc ``mode``: the
        law's gradient with respect to the primer, times d(primer)/dz (in planar polar coordinates
        a selection of lambda_v's slots of z)."""
        lam = np.asarray(lam, dtype=float)
        primer = self.primer(lam, x)  # refuses x = None where the primer needs it
        x = np.zeros(self.n) if x is None else np.asarray(x, dtype=float)  # not read by such a primer
        dp_dz = np.asarray(self._primer_jacobian(np.concatenate([x, lam])), dtype=float)
        return self.control_law.event_gradient(primer, mode, which) @ dp_dz


def _control_law(sail, state_model):
    """The sail's PMP law for the state model's controls: ``control_law()`` for the planar pair,
    ``control_law_3d()`` for a direction in three dimensions."""
    if state_model.n_controls == 3:
        return sail.control_law_3d()  # a model without one raises (esail_ocp.models.base.PropulsionBase)
    return sail.control_law()


def pmp_system(sail, state_model=PLANAR_POLAR) -> PMPSystem:
    """The state-costate system of ``sail`` with its own control law, in ``state_model``."""
    return PMPSystem(sail, state_model)
