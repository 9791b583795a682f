"""Vector arithmetic on components that are floats, numpy rows or CasADi symbols alike.

The state models write their dynamics once for numbers, arrays of samples (one per column) and
CasADi symbols; these helpers work on lists of components so the same expression serves all
three. This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

import casadi as ca
import numpy as np


def is_symbolic(x) -> bool:
    """A CasADi matrix, or a list or tuple of components one of which is."""
    if isinstance(x, (list, tuple)):
        return any(is_symbolic(c) for c in x)
    return isinstance(x, (ca.SX, ca.MX, ca.DM))


def stack(components):
    """Stack components into a column (CasADi) or along axis 0 (numpy)."""
    if is_symbolic(components):
        return ca.vertcat(*components)
    if all(np.ndim(c) == 0 for c in components):  # one sample (an ODE right-hand side): no broadcasting
        return np.array(components)  # the dtype np.stack would promote to
    return np.stack(np.broadcast_arrays(*components))


def cross(a, b) -> list:
    """a x b of two 3-component lists, as a list of components."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    """a . b of two 3-component lists."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def angle_from_first_axis(u) -> np.ndarray:
    """The angle [rad] between vectors ``u`` (3,) or (3, n) and their frame's first axis, in
    [0, pi]: atan2(|(u_1, u_2)|, u_0) (in a local frame, the thrust's angle from the Sun line)."""
    u = np.asarray(u, dtype=float)
    return np.arctan2(np.hypot(u[1], u[2]), u[0])
