"""A flat solar sail in three dimensions: the normal's cone, the direct control set and the PMP law.

The control is the sail normal n = (n_r, n_t, n_n) in the 3D state model's control frame (its
first axis the Sun line: :mod:`esail_ocp.models.cone3d`), a unit vector at cone angle alpha <= alpha_max from the Sun-spacecraft line (McInnes 1999,
ch. 2: a sail cannot face away from the Sun, and alpha = 90 deg is edge-on, feathered). The
force model is the planar one (:meth:`esail_ocp.models.solar_sail.SolarSail.thrust_shape`): the
force lies in the plane of r_hat and n, so only the normal's angle from r_hat and its side in the
transverse plane matter.

- Direct set: |n| = 1 (or |n| <= 1 in the relaxed first solve of
  :func:`esail_ocp.direct.solve`) and |(n_t, n_n)| <= n_r tan(alpha_max), written as the E-sail's
  ``"pair"`` cone (:func:`esail_ocp.models.cone3d.cone_constraints`): an angle beta per sample turns
  the planar pair of linear inequalities about the Sun line, so a coplanar problem is the planar
  one. At alpha_max = 90 deg the bound is n_r >= 0, at 0 deg n = r_hat.
- PMP law (:class:`SolarLaw3D`): H = p . g(n) depends on the normal's transverse direction e only
  through p_t e_t + p_n e_n <= |q| with q = (p_t, p_n), so the best normal lies in the plane of
  r_hat and p, n = (cos alpha, sin alpha q / |q|), and alpha is the planar law's
  (:class:`esail_ocp.models.solar_sail.SolarLaw`) for the primer (p_r, |q|). The planar law's
  "sign" of lambda_vtheta becomes the direction q / |q|, continuous wherever q does not vanish
  (a primer on the Sun line, not met on an extremal but at isolated instants), so the 3D law has
  no sign event, as the E-sail's :class:`esail_ocp.models.cone3d.ConeLaw3D`.

This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np

from esail_ocp.models.cone3d import cone_constraints, cone_initial
from esail_ocp.models.control_law import ArcMode

#: The cone form of the solar sail's direct set (module docstring).
SOLAR_CONE_FORM = "pair"


def solar_control_set_3d(u, alpha_max_deg: float, relaxed: bool = False, variable=None) -> list:
    """Opti constraints of the admissible sail normals on the CasADi matrix ``u`` (3, m)."""
    n_r, n_t, n_n = u[0, :], u[1, :], u[2, :]
    norm = n_r**2 + n_t**2 + n_n**2 - 1.0
    unit = [norm <= 0] if relaxed else [norm == 0]
    if alpha_max_deg == 90.0:  # no bound beyond feathering
        return unit + [-n_r <= 0]
    radial = alpha_max_deg == 0.0
    tan_max = 0.0 if radial else math.tan(math.radians(alpha_max_deg))
    return unit + cone_constraints(u, tan_max, SOLAR_CONE_FORM, radial_only=radial, variable=variable, ball=False)


def solar_control_initial_3d(u, alpha_max_deg: float) -> dict:
    """Starting values of the variables :func:`solar_control_set_3d` adds, for normals ``u`` (3, m)."""
    if alpha_max_deg in (0.0, 90.0):
        return {}
    return cone_initial(u, SOLAR_CONE_FORM)


def _split(p) -> tuple:
    """(planar primer (2, n) = (p_r, |q|), unit transverse direction (2, n)) of primers ``p`` (3, n);
    the direction is the frame's second axis where q = 0."""
    p = np.asarray(p, dtype=float).reshape(3, -1)
    q = np.hypot(p[1], p[2])
    safe = np.where(q > 0, q, 1.0)
    e = np.vstack([np.where(q > 0, p[1] / safe, 1.0), np.where(q > 0, p[2] / safe, 0.0)])
    return np.vstack([p[0], q]), e


def _plus(mode: ArcMode) -> ArcMode:
    """The planar mode with lambda_vtheta = |q| >= 0: its sign is +1."""
    return dataclasses.replace(mode, sign=1)


class SolarLaw3D:
    """The solar sail's PMP control law on the 3D primer p = (p_r, p_t, p_n) (module docstring).

    The interface of :mod:`esail_ocp.models.control_law`, with the primer a 3-vector; every
    branch is the planar law's for (p_r, |q|), turned about the Sun line to q / |q|.
    """

    def __init__(self, planar) -> None:
        #: The planar law (:class:`esail_ocp.models.solar_sail.SolarLaw`) it turns.
        self.planar = planar
        self.alpha_max = planar.alpha_max

    def symbolic(self, p, mode):
        """n(p) on arc ``mode`` = (tau, saturated, sign), CasADi symbols."""
        q = ca.sqrt(p[1] ** 2 + p[2] ** 2)
        u = self.planar.symbolic(ca.vertcat(p[0], q), ca.vertcat(mode[0], mode[1], 1.0))
        # the frame's second axis where q = 0 (a primer on the Sun line), as the numeric law (_split)
        e_t = ca.if_else(q > 0, p[1] / ca.fmax(q, 1e-300), 1.0)
        e_n = ca.if_else(q > 0, p[2] / ca.fmax(q, 1e-300), 0.0)
        return ca.vertcat(u[0], u[1] * e_t, u[1] * e_n)

    def events(self, mode: ArcMode) -> list:
        """The planar law's events but its sign change (q / |q| has none)."""
        return [event for event in self.planar.events(_plus(mode)) if event[2] != "sign"]

    def next_mode(self, mode: ArcMode, kind: str, p: np.ndarray) -> ArcMode:
        if kind == "sign":
            raise ValueError(f"kind = {kind!r} is out of range: the 3D solar-sail law has 'switch' and 'saturation' events")
        planar, _ = _split(p)
        return _plus(self.planar.next_mode(_plus(mode), kind, planar[:, 0]))

    def mode_of(self, p: np.ndarray) -> ArcMode:
        planar, _ = _split(p)
        return _plus(self.planar.mode_of(planar[:, 0]))

    def arc_control(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """n (3, n) on arc ``mode`` for primers ``p`` (3, n)."""
        planar, e = _split(p)
        u = self.planar.arc_control(planar, _plus(mode))
        return np.vstack([u[0], u[1] * e[0], u[1] * e[1]])

    def law_violation(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        planar, _ = _split(p)
        return self.planar.law_violation(planar, _plus(mode))

    def control(self, p: np.ndarray):
        """(cone angle [rad], tau, best admissible h) of the law for primers ``p`` (3,) or (3, n)."""
        planar, _ = _split(p)
        alpha, tau, best = self.planar.control(planar)
        if np.ndim(p) == 1:
            return float(np.abs(alpha[0])), float(tau[0]), float(best[0])
        return np.abs(alpha), tau, best

    def event_values(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """(switching function, saturation margin, |q|) on arc ``mode``."""
        planar, _ = _split(p)
        return self.planar.event_values(planar[:, 0], _plus(mode))

    def event_gradient(self, p: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        """Gradient (3,) with respect to p: the planar one through (p_r, |q|)."""
        planar, e = _split(p)
        g = self.planar.event_gradient(planar[:, 0], _plus(mode), which)
        return np.array([g[0], g[1] * e[0, 0], g[1] * e[1, 0]])
