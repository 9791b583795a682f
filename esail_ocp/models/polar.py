"""Heliocentric polar equations of motion of an E-sail.

Mengali, Quarta & Janhunen 2008, Eqs. (14)-(17), in canonical units (mu_sun = 1):

    r'       = v_r
    theta'   = v_theta / r
    v_r'     = v_theta^2 / r - 1 / r^2 + a(r) u_r
    v_theta' = -v_r v_theta / r + a(r) u_theta

with u = tau (cos alpha, sin alpha) the throttled thrust direction (see :mod:`esail_ocp.models.esail`).
This is the package's single definition of the dynamics: the direct transcription, the indirect
Hamiltonian and re-simulation all call :func:`polar_dynamics`. It accepts floats, numpy arrays
(one sample per column) and CasADi symbols.
"""

from __future__ import annotations

from typing import Callable

import casadi as ca
import numpy as np

#: Names of the state components, in order.
STATE_NAMES = ("r", "theta", "v_r", "v_theta")
#: Names of the control components, in order.
CONTROL_NAMES = ("u_r", "u_theta")


def _stack(components):
    """Stack components into a column (CasADi) or along axis 0 (numpy)."""
    if any(isinstance(c, (ca.SX, ca.MX, ca.DM)) for c in components):
        return ca.vertcat(*components)
    return np.stack(np.broadcast_arrays(*components))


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
    return _stack(
        [
            v_r,  # Eq. (14)
            v_theta / r,  # Eq. (15)
            v_theta**2 / r - 1.0 / r**2 + a * u[0],  # Eq. (16)
            -v_r * v_theta / r + a * u[1],  # Eq. (17)
        ]
    )


def sail_dynamics(x, u, sail):
    """Eqs. (14)-(17) for a propulsion system's control ``u``: the package's one dynamics.

    ``sail.thrust_shape(u)`` maps the control to the acceleration over ``sail.acceleration(r)``:
    the identity for an E-sail (:class:`esail_ocp.Sail`), the optical force model for a solar
    sail (:class:`esail_ocp.models.solar_sail.SolarSail`). Same layouts as :func:`polar_dynamics`.
    """
    return polar_dynamics(x, sail.thrust_shape(u), sail.acceleration)


def circular_state(r, theta=0.0):
    """State on a circular orbit of radius ``r`` (canonical): (r, theta, 0, sqrt(1/r))."""
    return np.array([r, theta, 0.0, np.sqrt(1.0 / r)])


def sail_dynamics_function(sail) -> ca.Function:
    """:func:`sail_dynamics` as a CasADi Function (x, u, p) -> x' for one sample, the sail's
    numbers p = ``sail.direct_parameters()`` an input: what the direct core transcribes and
    re-simulation integrates, so one built function serves every a0, kappa and cone angle."""
    x = ca.SX.sym("x", 4)
    u = ca.SX.sym("u", 2)
    p = ca.SX.sym("p", sail.direct_parameters().size)
    xdot = polar_dynamics(x, sail.thrust_shape(u), lambda r: sail.parametric_acceleration(r, p))
    return ca.Function("f", [x, u, p], [xdot], ["x", "u", "p"], ["xdot"])
