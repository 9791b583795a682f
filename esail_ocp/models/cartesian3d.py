"""The three-dimensional heliocentric Cartesian state model, x = (r, v) in the J2000 ecliptic frame.

The interface of :mod:`esail_ocp.models.state_model` (docs/method.md, sections 12 and 14), for
transfers of a few revolutions between any two orbits: r' = v, v' = -r / |r|^3 + a(|r|) u_inertial,
canonical units (mu_sun = 1). The thrust direction u = (u_r, u_t, u_n) is given in the local
frame (r_hat, t_hat, n_hat): the Sun-spacecraft line, the along-track direction in the orbit plane
and the orbit normal, with n_hat = h / |h|, h = r x v, and t_hat = n_hat x r_hat. The cone about
the Sun line is then |(u_t, u_n)| <= u_r tan(alpha_max), whatever the orbit's inclination, and the
planar polar model is the case z = v_z = u_n = 0 of a prograde flight (h_z > 0; in a retrograde
one t_hat is -theta_hat, so u_t = -u_theta). The frame needs h != 0: a purely radial flight has no
orbit plane.

This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from esail_ocp.constants import AU_M, VU_M_S, canonical_to_km_s, canonical_to_mm_s2
from esail_ocp.models.base import StateModelBase
from esail_ocp.models.components import angle_from_first_axis, cross, dot, is_symbolic, stack

#: Names of the state components, in order.
STATE_NAMES = ("x", "y", "z", "v_x", "v_y", "v_z")
#: Names of the costate components, in the order of the state.
COSTATE_NAMES = ("lambda_x", "lambda_y", "lambda_z", "lambda_vx", "lambda_vy", "lambda_vz")
#: Names of the control components (the local frame), in order.
CONTROL_NAMES = ("u_r", "u_t", "u_n")


def _rows(x, start: int, stop: int) -> list:
    """Components start..stop-1 of states ``x``: rows of a (k, n) array or CasADi matrix.

    x[k] of a CasADi matrix would be its k-th element, not its k-th row: rows are taken by
    x[k, :] there, so one sample per column works alike for numpy and CasADi.
    """
    if is_symbolic(x) and not isinstance(x, (list, tuple)):  # a list's entries are its components already
        return [x[k, :] for k in range(start, stop)]
    return [x[k] for k in range(start, stop)]


def local_frame(x):
    """The local frame of states ``x``.

    Parameters
    ----------
    x : ndarray (6,) or (6, n), or CasADi matrix (6, n)
        States (r, v), canonical; one sample per column.

    Returns
    -------
    tuple of 3 lists of 3 components
        (r_hat, t_hat, n_hat): the Sun line, the along-track direction and the orbit normal
        h / |h|, each as its x, y, z components (scalars, rows or CasADi rows).
    """
    r, v = _rows(x, 0, 3), _rows(x, 3, 6)
    radius = dot(r, r) ** 0.5
    r_hat = [c / radius for c in r]
    h = cross(r, v)
    h_norm = dot(h, h) ** 0.5
    n_hat = [c / h_norm for c in h]
    t_hat = cross(n_hat, r_hat)
    return r_hat, t_hat, n_hat


def cartesian_dynamics(x, u, acceleration: Callable):
    """r' = v, v' = -r / |r|^3 + a(|r|) (u_r r_hat + u_t t_hat + u_n n_hat).

    Parameters
    ----------
    x : ndarray (6,) or (6, n), or CasADi matrix (6, n)
        States (r, v), canonical; one sample per column.
    u : sequence, ndarray (3,) or (3, n), or CasADi matrix (3, n)
        Throttled thrust direction in the local frame (u_r, u_t, u_n), |u| <= 1.
    acceleration : callable
        Full-throttle acceleration magnitude as a function of r, e.g. ``Sail.acceleration``.

    Returns
    -------
    ndarray or CasADi matrix
        The state derivative, same layout as ``x``.
    """
    r = _rows(x, 0, 3)
    u = _rows(u, 0, 3) if is_symbolic(u) else u
    radius = dot(r, r) ** 0.5
    a = acceleration(radius)
    r_hat, t_hat, n_hat = local_frame(x)
    gravity = [-c / radius**3 for c in r]
    thrust = [a * (u[0] * r_hat[k] + u[1] * t_hat[k] + u[2] * n_hat[k]) for k in range(3)]
    return stack(_rows(x, 3, 6) + [gravity[k] + thrust[k] for k in range(3)])


@dataclass(frozen=True)
class CartesianState3D(StateModelBase):
    """The heliocentric Cartesian state model in three dimensions (module docstring).

    The interface of :mod:`esail_ocp.models.state_model`. The primer vector is the velocity
    costate in the local frame, (lambda_v . r_hat, lambda_v . t_hat, lambda_v . n_hat).
    """

    n_states = 6
    n_controls = 3
    state_names = STATE_NAMES
    costate_names = COSTATE_NAMES
    control_names = CONTROL_NAMES
    #: The thrust direction has an out-of-plane component: not (cos alpha, sin alpha).
    in_plane_steering = False
    #: Terminal conditions that fix an arrival orbit, the anomaly free: h (3) and the
    #: eccentricity vector along the orbit's P and Q axes (2), docs/method.md, section 13.
    orbit_conditions = 5

    def shape_key(self) -> str:
        """What names this model in a built problem's cache key."""
        return "cartesian 3d"

    def dynamics(self, x, u, acceleration: Callable):
        """:func:`cartesian_dynamics`."""
        return cartesian_dynamics(x, u, acceleration)

    def primer(self, x, lam):
        """The primer vector: what multiplies a(r) u in the Hamiltonian lambda . f.

        H = ... + a(r) lambda_v . (u_r r_hat + u_t t_hat + u_n n_hat), so the primer is lambda_v
        in the local frame; it depends on x through the frame. A costate (6,) or one per column
        (6, n), numpy or CasADi.
        """
        lam_v = _rows(lam, 3, 6)
        return stack([dot(lam_v, e) for e in local_frame(x)])

    def radius(self, x):
        """The Sun distance |r| (canonical) of states ``x``: a state, or one sample per column."""
        if is_symbolic(x):
            return (x[0, :] ** 2 + x[1, :] ** 2 + x[2, :] ** 2) ** 0.5
        x = np.asarray(x)
        return np.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)

    def polar_angle(self, x) -> np.ndarray:
        """The angle swept by the position about the Sun [rad], from the first sample, continuous.

        Sample to sample, the angle between successive positions, positive in the sense of the
        flight's own angular momentum there (the sum of the two samples' h), so a plane change
        does not unwind it and a retrograde flight counts up too (where the planar polar model's
        theta counts down). Successive samples must be less than half a turn apart.

        Parameters
        ----------
        x : ndarray (6,) or (6, m)
            States, one sample per column.

        Returns
        -------
        ndarray (m,)
        """
        x = np.asarray(x, dtype=float)
        if x.ndim == 1:
            return np.zeros(1)
        r, v = x[:3].T, x[3:6].T
        h = np.cross(r, v)
        a, b = r[:-1], r[1:]
        cross = np.cross(a, b)
        sense = np.sign(np.sum(cross * (h[:-1] + h[1:]), axis=1))
        steps = np.arctan2(sense * np.linalg.norm(cross, axis=1), np.sum(a * b, axis=1))
        return np.concatenate([[0.0], np.cumsum(steps)])

    def revolutions(self, x) -> float:
        """How many times the samples ``x`` (6, m) wind around the Sun."""
        angle = self.polar_angle(x)
        return float(abs(angle[-1]) / (2.0 * np.pi))

    def circular_state(self, r, theta=0.0) -> np.ndarray:
        """The state on the circular ecliptic orbit of radius ``r`` at longitude ``theta`` (canonical)."""
        speed = np.sqrt(1.0 / r)
        return np.array([r * np.cos(theta), r * np.sin(theta), 0.0, -speed * np.sin(theta), speed * np.cos(theta), 0.0])

    def position_difference_km(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distance [km] between states ``a`` and ``b`` (6, n), sample by sample."""
        return np.linalg.norm(np.asarray(a)[:3] - np.asarray(b)[:3], axis=0) * AU_M * 1e-3

    def velocity_difference_m_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Speed difference [m/s] between states ``a`` and ``b`` (6, n), sample by sample."""
        return np.linalg.norm(np.asarray(a)[3:6] - np.asarray(b)[3:6], axis=0) * VU_M_S

    def thrust_angle(self, u) -> np.ndarray:
        """The cone angle [rad] of controls ``u`` (3, n): the angle between the thrust and the
        Sun line, atan2(|(u_t, u_n)|, u_r), in [0, pi] (the planar alpha's magnitude)."""
        return angle_from_first_axis(u)

    def thrust_columns(self, x: np.ndarray, accel: np.ndarray) -> dict:
        """The thrust acceleration ``accel`` (3, n) [canonical] in the local frame as mission-unit
        columns, with the out-of-plane angle asin(u_hat . h_hat) of the thrust and the osculating
        inclination [deg]."""
        accel = np.asarray(accel, dtype=float)
        norm = np.sqrt(np.sum(accel**2, axis=0))
        out_of_plane = np.degrees(np.arcsin(np.clip(accel[2] / np.where(norm > 0, norm, 1.0), -1.0, 1.0)))
        return {
            "accel_r_mm_s2": canonical_to_mm_s2(accel[0]),
            "accel_t_mm_s2": canonical_to_mm_s2(accel[1]),
            "accel_n_mm_s2": canonical_to_mm_s2(accel[2]),
            "out_of_plane_deg": np.where(norm > 0, out_of_plane, np.nan),
            "inclination_deg": np.degrees(self.inclination(x)),
        }

    def inclination(self, x) -> np.ndarray:
        """The osculating inclination [rad] of states ``x`` (6,) or (6, n): atan2(|h_xy|, h_z)."""
        x = np.asarray(x, dtype=float)
        h = np.cross(x[:3].T, x[3:6].T).T
        return np.arctan2(np.hypot(h[0], h[1]), h[2])

    def to_cartesian(self, x):
        """The Cartesian state of ``x``: itself (the interface of the 3D models)."""
        return x

    def to_orbital_frame(self, x, u):
        """Controls ``u`` in the orbital frame: themselves, this model's control frame (the
        interface of the 3D models)."""
        return np.asarray(u, dtype=float)

    def from_orbital_frame(self, x, u):
        """Controls ``u`` given in the orbital frame, in this model's: themselves."""
        return np.asarray(u, dtype=float)

    def from_cartesian(self, x, theta_ref=None):
        """The state of Cartesian states ``x``: themselves (``theta_ref`` is not used)."""
        return x

    def columns(self, x: np.ndarray) -> dict:
        """The state ``x`` (6, n) as mission-unit columns x_au, ..., vz_km_s."""
        x = np.asarray(x, dtype=float)
        return {
            "x_au": x[0],
            "y_au": x[1],
            "z_au": x[2],
            "vx_km_s": canonical_to_km_s(x[3]),
            "vy_km_s": canonical_to_km_s(x[4]),
            "vz_km_s": canonical_to_km_s(x[5]),
        }


#: The three-dimensional Cartesian state model.
CARTESIAN_3D = CartesianState3D()
