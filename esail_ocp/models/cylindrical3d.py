"""The three-dimensional cylindrical state model, x = (rho, theta, z, v_rho, v_theta, v_z).

The interface of :mod:`esail_ocp.models.state_model` (docs/method.md, section 18). Position
rho rho_hat + z z_hat in the J2000 ecliptic frame, rho_hat at longitude theta; velocity
v_rho rho_hat + v_theta theta_hat + v_z z_hat; canonical units (mu_sun = 1), R = sqrt(rho^2 + z^2):

    rho' = v_rho,  theta' = v_theta / rho,  z' = v_z,
    v_rho' = v_theta^2 / rho - rho / R^3 + A_rho,
    v_theta' = -v_rho v_theta / rho + A_theta,
    v_z' = -z / R^3 + A_z,

with A the thrust a(R) (u_r r_hat + u_theta theta_hat + u_lat l_hat) in the basis (rho_hat,
theta_hat, z_hat): the control is written in the frame (r_hat, theta_hat, l_hat) of the position
alone, r_hat = (rho rho_hat + z z_hat) / R, theta_hat and l_hat = r_hat x theta_hat =
(-z rho_hat + rho z_hat) / R (northward), so

    A_rho = a (u_r rho - u_lat z) / R,  A_theta = a u_theta,  A_z = a (u_r z + u_lat rho) / R.

Its first axis is the Sun line, as in the Cartesian model's orbital frame (Sun line, along-track,
orbit normal; :mod:`esail_ocp.models.cartesian3d`), so the thrust cone about it, the control laws
on the primer and the refinement's arcs are the same; only the transverse pair is turned about
the Sun line by the angle between theta_hat and the along-track direction. Unlike the orbital
frame it does not depend on the velocity, which keeps the thrust terms short (the Hessian of
lambda . f has 23 nonzeros and 284 operations here, 49 and 847 in the orbital frame, 12 and 102 in
the planar model). :meth:`CylindricalState3D.to_orbital_frame` and
:meth:`CylindricalState3D.from_orbital_frame` convert controls, so results are reported in the
orbital frame as in the Cartesian model (on a prograde flight in the ecliptic the two frames are
one). For z = v_z = u_lat = 0 these are the planar polar equations of Mengali et al. 2008,
Eqs. (14)-(17), term for term: a coplanar problem is the planar one, with
the planar model's conditioning (a near-circular spiral has slowly varying rho, v_theta and a
linearly growing theta, where Cartesian components oscillate once per revolution: the coplanar
Earth-Mars case takes 35 IPOPT iterations here, 30 planar, 61 Cartesian). The model is singular on
the z axis (rho = 0), which a heliocentric transfer reaches only through the ecliptic's pole.

Missions posed in Cartesian quantities (an orbit's arrival conditions) convert with
:meth:`CylindricalState3D.to_cartesian` (numbers or CasADi symbols) and
:meth:`CylindricalState3D.from_cartesian`.

This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from esail_ocp.models.base import StateModelBase
from esail_ocp.models.cartesian3d import CARTESIAN_3D, _rows, local_frame
from esail_ocp.models.components import dot, is_symbolic, stack

#: Names of the state components, in order.
STATE_NAMES = ("rho", "theta", "z", "v_rho", "v_theta", "v_z")
#: Names of the costate components, in the order of the state.
COSTATE_NAMES = ("lambda_rho", "lambda_theta", "lambda_z", "lambda_vrho", "lambda_vtheta", "lambda_vz")
#: Names of the control components (the frame (r_hat, theta_hat, l_hat) of the module docstring).
CONTROL_NAMES = ("u_r", "u_theta", "u_lat")


def _basis(x) -> tuple[list, list]:
    """Position and velocity of states ``x`` in the basis (rho_hat, theta_hat, z_hat)."""
    rho, _, z, v_rho, v_theta, v_z = _rows(x, 0, 6)
    return [rho, 0.0 * rho, z], [v_rho, v_theta, v_z]


def control_frame(x) -> tuple[list, list, list]:
    """The control frame (r_hat, theta_hat, l_hat) of states ``x``, each axis as its components
    in the basis (rho_hat, theta_hat, z_hat) (module docstring)."""
    rho, _, z = _rows(x, 0, 3)
    radius = (rho**2 + z**2) ** 0.5
    zero = 0.0 * rho
    return [rho / radius, zero, z / radius], [zero, zero + 1.0, zero], [-z / radius, zero, rho / radius]


def cylindrical_dynamics(x, u, acceleration: Callable):
    """The right-hand side of the module docstring's equations.

    Parameters
    ----------
    x : ndarray (6,) or (6, n), or CasADi matrix (6, n)
        States (rho, theta, z, v_rho, v_theta, v_z), canonical; one sample per column.
    u : sequence, ndarray (3,) or (3, n), or CasADi matrix (3, n)
        Throttled thrust direction (u_r, u_theta, u_lat) in the frame (r_hat, theta_hat, l_hat),
        |u| <= 1.
    acceleration : callable
        Full-throttle acceleration magnitude as a function of the Sun distance.
    """
    rho, _, z, v_rho, v_theta, v_z = _rows(x, 0, 6)
    u = _rows(u, 0, 3) if is_symbolic(u) and not isinstance(u, (list, tuple)) else u
    rr = rho**2 + z**2
    radius = rr**0.5
    a = acceleration(radius)
    a_over_r = a / radius
    gravity = -1.0 / (rr * radius)
    return stack(
        [
            v_rho,
            v_theta / rho,
            v_z,
            v_theta**2 / rho + gravity * rho + a_over_r * (u[0] * rho - u[2] * z),
            -v_rho * v_theta / rho + a * u[1],
            gravity * z + a_over_r * (u[0] * z + u[2] * rho),
        ]
    )


def _in_frame(vector: list, frame) -> np.ndarray:
    """The components of ``vector`` (basis components, rows) along each axis of ``frame``."""
    return np.asarray(stack([dot(vector, axis) for axis in frame]), dtype=float)


def _from_frame(u, frame) -> list:
    """The basis components of the vector with components ``u`` along the axes of ``frame``."""
    return [sum(u[j] * frame[j][k] for j in range(3)) for k in range(3)]


@dataclass(frozen=True)
class CylindricalState3D(StateModelBase):
    """The cylindrical state model in three dimensions (module docstring). The primer vector is
    the velocity costate in the control frame (r_hat, theta_hat, l_hat)."""

    n_states = 6
    n_controls = 3
    state_names = STATE_NAMES
    costate_names = COSTATE_NAMES
    control_names = CONTROL_NAMES
    in_plane_steering = False
    orbit_conditions = 5

    def shape_key(self) -> str:
        return "cylindrical 3d"

    def dynamics(self, x, u, acceleration: Callable):
        """:func:`cylindrical_dynamics`."""
        return cylindrical_dynamics(x, u, acceleration)

    def primer(self, x, lam):
        """lambda_v (the costates of v_rho, v_theta, v_z) in the control frame: what multiplies
        a(R) u in the Hamiltonian (the thrust enters the velocity rows as its basis components)."""
        lam_v = _rows(lam, 3, 6)
        return stack([dot(lam_v, axis) for axis in control_frame(x)])

    def to_orbital_frame(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Controls (or thrust vectors) ``u`` (3,) / (3, n) of states ``x`` in the orbital frame
        (Sun line, along-track, orbit normal) of the Cartesian model, where results are reported."""
        x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
        r, v = _basis(x)
        return _in_frame(_from_frame(u, control_frame(x)), local_frame(r + v))

    def from_orbital_frame(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Controls ``u`` (3,) / (3, n) given in the orbital frame, in this model's control frame
        (a first guess is written in the orbital frame)."""
        x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
        r, v = _basis(x)
        return _in_frame(_from_frame(u, local_frame(r + v)), control_frame(x))

    def radius(self, x):
        """The Sun distance sqrt(rho^2 + z^2) of states ``x``."""
        rows = _rows(x, 0, 3)
        return (rows[0] ** 2 + rows[2] ** 2) ** 0.5

    def to_cartesian(self, x):
        """The Cartesian state (r, v) of states ``x`` (6,) / (6, n), numbers or CasADi symbols."""
        rho, theta, z, v_rho, v_theta, v_z = _rows(x, 0, 6)
        cos, sin = (ca.cos, ca.sin) if is_symbolic(x) else (np.cos, np.sin)
        c, s = cos(theta), sin(theta)
        return stack([rho * c, rho * s, z, v_rho * c - v_theta * s, v_rho * s + v_theta * c, v_z])

    def from_cartesian(self, x, theta_ref=None):
        """The cylindrical state of Cartesian states ``x`` (6,) / (6, n) (numbers or CasADi).

        theta is continuous along the samples (unwrapped); ``theta_ref`` (a number or symbol)
        puts it within half a turn of that angle, so that a departure point moving along its
        orbit keeps one branch, away from the jump opposite the reference.
        """
        X, Y, Z, VX, VY, VZ = _rows(x, 0, 6)
        symbolic = is_symbolic(x) or is_symbolic(theta_ref)
        atan2, sqrt, cos, sin = (ca.atan2, ca.sqrt, ca.cos, ca.sin) if symbolic else (np.arctan2, np.sqrt, np.cos, np.sin)
        if theta_ref is None:
            theta = atan2(Y, X)
            if not symbolic and np.ndim(theta) == 1:
                theta = np.unwrap(theta)
        else:  # theta_ref + the angle from the reference direction to the position
            cr, sr = cos(theta_ref), sin(theta_ref)
            theta = theta_ref + atan2(Y * cr - X * sr, X * cr + Y * sr)
        c, s = cos(theta), sin(theta)
        return stack([sqrt(X**2 + Y**2), theta, Z, VX * c + VY * s, -VX * s + VY * c, VZ])

    def aligned(self, x: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """States ``x`` (6, m) with theta shifted by a whole number of turns so that the first
        sample's lies within half a turn of the state ``reference``'s (a solution of one mission
        used as the guess of another, whose theta(0) branch is its own)."""
        x = np.array(x, dtype=float, copy=True)
        x[1] += 2.0 * np.pi * np.round((float(reference[1]) - x[1, 0]) / (2.0 * np.pi))
        return x

    def polar_angle(self, x) -> np.ndarray:
        """The angle swept about the Sun [rad] (the Cartesian model's, of the same flight)."""
        return CARTESIAN_3D.polar_angle(self.to_cartesian(np.asarray(x, dtype=float)))

    def revolutions(self, x) -> float:
        return CARTESIAN_3D.revolutions(self.to_cartesian(np.asarray(x, dtype=float)))

    def circular_state(self, r, theta=0.0) -> np.ndarray:
        """The state on the circular ecliptic orbit of radius ``r`` at longitude ``theta``."""
        return np.array([r, theta, 0.0, 0.0, np.sqrt(1.0 / r), 0.0])

    def position_difference_km(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return CARTESIAN_3D.position_difference_km(self.to_cartesian(np.asarray(a)), self.to_cartesian(np.asarray(b)))

    def velocity_difference_m_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return CARTESIAN_3D.velocity_difference_m_s(self.to_cartesian(np.asarray(a)), self.to_cartesian(np.asarray(b)))

    def thrust_angle(self, u) -> np.ndarray:
        return CARTESIAN_3D.thrust_angle(u)

    def thrust_columns(self, x: np.ndarray, accel: np.ndarray) -> dict:
        """As the Cartesian model's, the thrust ``accel`` (3, n) in this model's control frame
        turned into the orbital frame first."""
        x = np.asarray(x, dtype=float)
        return CARTESIAN_3D.thrust_columns(self.to_cartesian(x), self.to_orbital_frame(x, accel))

    def inclination(self, x) -> np.ndarray:
        return CARTESIAN_3D.inclination(self.to_cartesian(np.asarray(x, dtype=float)))

    def columns(self, x: np.ndarray) -> dict:
        """The Cartesian columns x_au, ..., vz_km_s (the 3D figures draw them)."""
        return CARTESIAN_3D.columns(self.to_cartesian(np.asarray(x, dtype=float)))


#: The three-dimensional cylindrical state model.
CYLINDRICAL_3D = CylindricalState3D()
