"""Heliocentric polar equations of motion of an E-sail.

Mengali, Quarta & Janhunen 2008, Eqs. (14)-(17), in canonical units (mu_sun = 1):

    r'       = v_r
    theta'   = v_theta / r
    v_r'     = v_theta^2 / r - 1 / r^2 + a(r) u_r
    v_theta' = -v_r v_theta / r + a(r) u_theta

with u = tau (cos alpha, sin alpha) the throttled thrust direction (see :mod:`esail_ocp.models.esail`).
This is the package's single definition of the planar dynamics: the direct transcription, the
indirect Hamiltonian and re-simulation all call :func:`polar_dynamics`, through the state model
:data:`PLANAR_POLAR` (:class:`PolarState`, the interface of :mod:`esail_ocp.models.state_model`).
It accepts floats, numpy arrays (one sample per column) and CasADi symbols.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from esail_ocp.constants import AU_M, VU_M_S, canonical_to_km_s, canonical_to_mm_s2
from esail_ocp.models.base import StateModelBase
from esail_ocp.models.components import stack

#: Names of the state components, in order.
STATE_NAMES = ("r", "theta", "v_r", "v_theta")
#: Names of the costate components, in the order of the state.
COSTATE_NAMES = ("lambda_r", "lambda_theta", "lambda_vr", "lambda_vtheta")
#: Names of the control components, in order.
CONTROL_NAMES = ("u_r", "u_theta")


def polar_dynamics(x, u, acceleration: Callable):
    """Right-hand side of Eqs. (14)-(17) of Mengali et al. 2008.

    Parameters
    ----------
    x : sequence, ndarray (4,) or (4, n), or CasADi column (4,)
        State (r, theta, v_r, v_theta) in canonical units.
    u : sequence, ndarray (2,) or (2, n), or CasADi column (2,)
        Throttled thrust direction (u_r, u_theta), |u| <= 1.
    acceleration : callable
        Full-throttle acceleration magnitude as a function of r, e.g. ``Sail.acceleration``.

    Returns
    -------
    ndarray or CasADi column: the state derivative, same layout as ``x``.
    """
    r, v_r, v_theta = x[0], x[2], x[3]
    a = acceleration(r)
    return stack(
        [
            v_r,  # Eq. (14)
            v_theta / r,  # Eq. (15)
            v_theta**2 / r - 1.0 / r**2 + a * u[0],  # Eq. (16)
            -v_r * v_theta / r + a * u[1],  # Eq. (17)
        ]
    )


def _cartesian(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity (2, n) in the inertial frame of polar states ``x`` (4, n)."""
    r, theta, v_r, v_theta = x
    c, s = np.cos(theta), np.sin(theta)
    return np.array([r * c, r * s]), np.array([v_r * c - v_theta * s, v_r * s + v_theta * c])


@dataclass(frozen=True)
class PolarState(StateModelBase):
    """The planar heliocentric polar state model, x = (r, theta, v_r, v_theta).

    Mengali et al. 2008, Eqs. (14)-(17); the interface of :mod:`esail_ocp.models.state_model`.
    The thrust direction u = (u_r, u_theta) is in the local (radial, circumferential) frame, and
    the primer vector is (lambda_vr, lambda_vtheta), the costates of the velocity.
    """

    n_states = 4
    n_controls = 2
    state_names = STATE_NAMES
    costate_names = COSTATE_NAMES
    control_names = CONTROL_NAMES
    #: The thrust direction is (cos alpha, sin alpha) with alpha in the orbit plane from the
    #: Sun-spacecraft line: the angle of the E-sail's cone law (Eq. (26)) and of the refinement's arcs.
    in_plane_steering = True
    #: Terminal conditions that fix the arrival orbit, the position along it free: r, v_r, v_theta.
    orbit_conditions = 3

    def shape_key(self) -> str:
        """What names this model in a built problem's cache key."""
        return "planar polar"

    def dynamics(self, x, u, acceleration: Callable):
        """Eqs. (14)-(17) of Mengali et al. 2008 (:func:`polar_dynamics`)."""
        return polar_dynamics(x, u, acceleration)

    def primer(self, x, lam):
        """The primer vector: what multiplies a(r) u in the Hamiltonian, (lambda_vr, lambda_vtheta).

        H = lambda . f = ... + a(r) (lambda_vr u_r + lambda_vtheta u_theta), Eqs. (16)-(17) and
        (20); the local frame of u is the state's own, so the primer does not depend on ``x``.
        Works on a costate (4,) or one per column (4, n), numpy or CasADi.
        """
        if isinstance(lam, (ca.SX, ca.MX, ca.DM)):
            return lam[2:4, :]  # lam[2:4] of a CasADi matrix would index its first column only
        return lam[2:4]

    def radius(self, x):
        """The Sun distance r (canonical) of states ``x``: a state, or one sample per column."""
        if isinstance(x, (ca.SX, ca.MX, ca.DM)):
            return x[0, :]  # x[0] of a CasADi matrix would be its first element only
        return np.asarray(x)[0]

    def polar_angle(self, x) -> np.ndarray:
        """The polar angle theta [rad] of states ``x`` (4, n), continuous along a trajectory."""
        return np.asarray(x, dtype=float)[1]

    def revolutions(self, x) -> float:
        """How many times the samples ``x`` (4, m) wind around the Sun: |theta_end - theta_0| / 2 pi."""
        theta = np.asarray(x[1], dtype=float)
        return float(abs(theta[-1] - theta[0]) / (2.0 * np.pi))

    def circular_state(self, r, theta=0.0) -> np.ndarray:
        """The state on the circular orbit of radius ``r`` at polar angle ``theta`` (canonical)."""
        return circular_state(r, theta)

    def position_difference_km(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distance [km] between states ``a`` and ``b`` (4, n), sample by sample."""
        return np.linalg.norm(_cartesian(a)[0] - _cartesian(b)[0], axis=0) * AU_M * 1e-3

    def velocity_difference_m_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Speed difference [m/s] between states ``a`` and ``b`` (4, n), sample by sample."""
        return np.linalg.norm(_cartesian(a)[1] - _cartesian(b)[1], axis=0) * VU_M_S

    def thrust_angle(self, u) -> np.ndarray:
        """The thrust angle alpha [rad] of controls ``u`` (2, n): atan2(u_theta, u_r), signed."""
        u = np.asarray(u, dtype=float)
        return np.arctan2(u[1], u[0])

    def thrust_columns(self, x: np.ndarray, accel: np.ndarray) -> dict:
        """The thrust acceleration ``accel`` (2, n) [canonical] in its local frame as mission-unit
        columns accel_r_mm_s2, accel_theta_mm_s2."""
        return {"accel_r_mm_s2": canonical_to_mm_s2(accel[0]), "accel_theta_mm_s2": canonical_to_mm_s2(accel[1])}

    def columns(self, x: np.ndarray) -> dict:
        """The state ``x`` (4, n) as mission-unit columns r_au, theta_deg, vr_km_s, vtheta_km_s."""
        r, theta, v_r, v_theta = x
        return {
            "r_au": r,
            "theta_deg": np.degrees(theta),
            "vr_km_s": canonical_to_km_s(v_r),
            "vtheta_km_s": canonical_to_km_s(v_theta),
        }


#: The planar polar state model: the state model of every mission of the papers.
PLANAR_POLAR = PolarState()


def sail_dynamics(x, u, sail, state_model: PolarState = PLANAR_POLAR):
    """The state model's dynamics for a propulsion system's control ``u``: the package's one dynamics.

    ``sail.thrust_shape(u)`` maps the control to the acceleration over ``sail.acceleration(r)``:
    the identity for an E-sail (:class:`esail_ocp.Sail`), the optical force model for a solar
    sail (:class:`esail_ocp.models.solar_sail.SolarSail`). Same layouts as ``state_model.dynamics``
    (planar polar, Eqs. (14)-(17), by default).
    """
    return state_model.dynamics(x, sail.thrust_shape(u), sail.acceleration)


def circular_state(r, theta=0.0):
    """State on a circular orbit of radius ``r`` (canonical): (r, theta, 0, sqrt(1/r))."""
    return np.array([r, theta, 0.0, np.sqrt(1.0 / r)])


def sail_dynamics_function(sail, state_model: PolarState = PLANAR_POLAR) -> ca.Function:
    """:func:`sail_dynamics` as a CasADi Function (x, u, p) -> x' for one sample, the sail's
    numbers p = ``sail.direct_parameters()`` an input: what the direct core transcribes and
    re-simulation integrates, so one built function serves every a0, kappa and cone angle."""
    x = ca.SX.sym("x", state_model.n_states)
    u = ca.SX.sym("u", state_model.n_controls)
    p = ca.SX.sym("p", sail.direct_parameters().size)
    xdot = state_model.dynamics(x, sail.thrust_shape(u), lambda r: sail.parametric_acceleration(r, p))
    return ca.Function("f", [x, u, p], [xdot], ["x", "u", "p"], ["xdot"])
