"""The E-sail's thrust cone in three dimensions: the direct control set and the PMP control law.

The thrust direction u = (u_r, u_t, u_n) is written in the state model's control frame, whose
first axis is the Sun-spacecraft line: the orbital frame (along-track, orbit normal) of the
Cartesian model (:mod:`esail_ocp.models.cartesian3d`), the position's frame (longitude, north) of
the cylindrical one (:mod:`esail_ocp.models.cylindrical3d`). The admissible set of Mengali,
Quarta & Janhunen 2008, Eqs. (16)-(17), is then

    |u| <= 1,    |(u_t, u_n)| <= u_r tan(alpha_max),

a second-order cone cut by the unit ball (docs/method.md, section 15). Its apex u = 0 (a coast
arc) is where an interior-point method has trouble: the square-root form is not differentiable
there, the squared form has a zero gradient there, so the constraint qualification fails on every
coast arc. :data:`CONE_FORMS` are the ways of writing it that the package can pose;
:func:`cone_constraints` writes one, and ``benchmarks/bench_cone3d.py`` measures them against
each other. The default, ``"pair"``, keeps the planar set's two linear inequalities: an angle
beta per control sample turns the plane in which they act, u_t sin(beta) = u_n cos(beta), and
|u_t cos(beta) + u_n sin(beta)| <= u_r tan(alpha_max). At the apex the three gradients in u are
independent, and a coplanar problem (beta = 0) is the planar one exactly.

:class:`ConeLaw3D` is the PMP law (docs/method.md, section 15): u = p / |p| where the primer p
lies inside the cone, else the cone's edge in the plane of r_hat and p,
cos(alpha_max) r_hat + sin(alpha_max) q / |q| with q = (p_t, p_n); thrust on where the switching
function p . u is positive. It is the planar law of :class:`esail_ocp.models.esail.ConeLaw` turned
about the Sun line, so it has no "sign" branch: the edge's side is q / |q|, continuous wherever q
does not vanish.

This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np

from esail_ocp.models.components import angle_from_first_axis
from esail_ocp.models.control_law import ArcMode

#: The ways of writing the cone |(u_t, u_n)| <= u_r tan(alpha_max) for IPOPT:
#:
#: - ``"pair"``: the planar pair of linear inequalities in the plane turned by an angle variable
#:   beta per sample (module docstring); one variable and one equality more per sample;
#: - ``"smoothed"``: sqrt(u_t^2 + u_n^2 + eps^2) - eps <= u_r tan(alpha_max), eps =
#:   :data:`SMOOTHING`: differentiable everywhere, gradient (-tan(alpha_max), 0, 0) at the apex;
#:   it contains the exact cone, enlarged by at most eps in |(u_t, u_n)| (sqrt(q^2 + eps^2) - eps <= q);
#: - ``"squared"``: u_t^2 + u_n^2 <= (u_r tan(alpha_max))^2 with u_r >= 0: smooth, but with a zero
#:   gradient at the apex;
#: - ``"sqrt"``: |(u_t, u_n)| <= u_r tan(alpha_max) as written: not differentiable where
#:   u_t = u_n = 0, the apex and the cone's axis.
CONE_FORMS = ("pair", "smoothed", "squared", "sqrt")
#: The form posed unless another is asked for (docs/method.md, section 15, has the measurements).
DEFAULT_CONE_FORM = "pair"
#: The name of the "pair" form's angle variable in a built problem.
PAIR_ANGLE = "control.beta"
#: The smoothing eps of the ``"smoothed"`` form: the cone is enlarged by at most this much in
#: |(u_t, u_n)| (at full throttle and alpha_max = 20 deg, an angle about 1e-8 rad larger), far
#: below the discretisation error of a collocation mesh.
SMOOTHING = 1e-8


def check_cone_form(form: str) -> str:
    """``form`` if it is one of :data:`CONE_FORMS`, else ``ValueError`` naming the valid ones."""
    if form not in CONE_FORMS:
        raise ValueError(f"cone_form = {form!r} is out of range: must be one of {list(CONE_FORMS)}")
    return form


def cone_constraints(
    u, tan_alpha_max, form: str = DEFAULT_CONE_FORM, radial_only: bool = False, variable=None, ball: bool = True
) -> list:
    """The 3D control set as Opti constraint expressions on CasADi rows ``u_r``, ``u_t``, ``u_n``.

    Parameters
    ----------
    u : CasADi matrix (3, m)
        The control in the state model's control frame (the Sun line first), one sample per column.
    tan_alpha_max : float or CasADi scalar
        tan of the cone's half-angle (a parameter of a built problem).
    form : str
        One of :data:`CONE_FORMS`.
    radial_only : bool
        alpha_max = 0: u_t = u_n = 0 as equalities and 0 <= u_r <= 1 (the two-sided inequalities
        would leave an interior-point method no interior, as in the planar set).
    variable : callable, optional
        ``variable(name, rows, cols)`` creating a decision variable (the direct core's
        ``Builder.variable``): the ``"pair"`` form's angle beta, :data:`PAIR_ANGLE`.
    ball : bool
        Include |u| <= 1 (False: the caller bounds |u| itself, e.g. a solar sail's unit normal,
        where the inequality beside the equality |u| = 1 would be degenerate).

    Returns
    -------
    list of CasADi constraint expressions
    """
    check_cone_form(form)
    u_r, u_t, u_n = u[0, :], u[1, :], u[2, :]
    if radial_only:
        return [u_t == 0, u_n == 0, (0.0 <= u_r) <= 1.0] if ball else [u_t == 0, u_n == 0, u_r >= 0]
    unit = [u_r**2 + u_t**2 + u_n**2 - 1.0 <= 0] if ball else []
    if form == "pair":
        if variable is None:
            raise ValueError("variable = None is out of range for cone_form 'pair': it needs a variable for its angle")
        beta = variable(PAIR_ANGLE, 1, u_r.shape[1])
        c, s = ca.cos(beta), ca.sin(beta)
        along = u_t * c + u_n * s  # the transverse part, signed, in the plane turned by beta
        return [u_t * s - u_n * c == 0, *unit, along - u_r * tan_alpha_max <= 0, -along - u_r * tan_alpha_max <= 0]
    if form == "smoothed":
        return [*unit, ca.sqrt(u_t**2 + u_n**2 + SMOOTHING**2) - SMOOTHING - u_r * tan_alpha_max <= 0]
    if form == "squared":
        return [*unit, u_t**2 + u_n**2 - (u_r * tan_alpha_max) ** 2 <= 0, -u_r <= 0]
    return [*unit, ca.sqrt(u_t**2 + u_n**2) - u_r * tan_alpha_max <= 0]


def cone_initial(u, form: str) -> dict:
    """Starting values of the variables a cone form adds, for controls ``u`` (3, m) of a guess:
    for ``"pair"``, the angle beta in (-pi/2, pi/2] of the transverse part's line, atan(u_n / u_t)
    (the signed transverse part takes the side, so a retrograde guess starts at beta = 0 as a
    prograde one does, the planar set's own position; 0 where the transverse part vanishes)."""
    if form != "pair":
        return {}
    u = np.asarray(u, dtype=float)
    beta = np.arctan2(u[2], u[1])
    beta = np.where(beta > np.pi / 2, beta - np.pi, np.where(beta <= -np.pi / 2, beta + np.pi, beta))
    return {PAIR_ANGLE: beta[None, :]}


def _edge(p: np.ndarray, alpha_max: float) -> np.ndarray:
    """The cone's edge in the plane of r_hat and primers ``p`` (3,) or (3, n):
    (cos alpha_max, sin alpha_max q / |q|), q = (p_t, p_n); the frame's second axis where q = 0 (a primer on
    the Sun line outside the cone points sunward: a coast, where the edge only sets the switching
    function p . edge = p_r cos alpha_max)."""
    q = np.hypot(p[1], p[2])
    safe_q = np.where(q > 0, q, 1.0)
    c, s = math.cos(alpha_max), math.sin(alpha_max)
    return np.stack([np.full_like(q, c), s * np.where(q > 0, p[1] / safe_q, 1.0), s * np.where(q > 0, p[2] / safe_q, 0.0)])


def optimal_control_3d(p, alpha_max: float):
    """The maximiser of p . u over the 3D control set, for primers ``p`` (3,) or (3, n).

    Returns
    -------
    u : ndarray (3,) or (3, n)
        The optimal direction at full throttle (p / |p| inside the cone, the edge outside).
    tau : ndarray
        Throttle, 0 or 1: 1 where the switching function is positive.
    switching : ndarray
        The switching function S = p . u.
    """
    p = np.asarray(p, dtype=float)
    norm = np.sqrt(np.sum(p**2, axis=0))
    inside = p[0] >= norm * math.cos(alpha_max)
    u = np.where(inside, p / np.where(norm > 0, norm, 1.0), _edge(p, alpha_max))
    switching = np.sum(p * u, axis=0)
    tau = np.where(switching > 0, 1.0, 0.0)
    return u, tau, switching


class ConeLaw3D:
    """The E-sail's PMP control law on the 3D primer p = (p_r, p_t, p_n) (module docstring).

    The interface of :mod:`esail_ocp.models.control_law`, with the primer a 3-vector. Its arc
    modes use ``thrust`` and ``saturated``; ``sign`` is always +1 (the edge's side is q / |q|).
    """

    def __init__(self, alpha_max: float) -> None:
        self.alpha_max = alpha_max

    def symbolic(self, p, mode):
        """u(p) on arc ``mode`` = (tau, saturated, sign), CasADi symbols (``if_else`` so the free
        direction p / |p| and the edge's q / |q| never enter an arc where they are undefined)."""
        tau, saturated = mode[0], mode[1]
        free = p / ca.norm_2(p)
        q = ca.sqrt(p[1] ** 2 + p[2] ** 2)
        c, s = math.cos(self.alpha_max), math.sin(self.alpha_max)
        edge = ca.vertcat(c, s * p[1] / q, s * p[2] / q)
        return ca.if_else(tau > 0.5, ca.if_else(saturated > 0.5, edge, free), ca.DM.zeros(3))

    def events(self, mode: ArcMode) -> list:
        """(which event value, direction that ends the arc, kind) watched on arc ``mode``."""
        if not mode.saturated:
            return [(1, -1.0, "saturation")]
        out = [(0, -1.0 if mode.thrust else 1.0, "switch")]
        if mode.thrust:
            out.append((1, 1.0, "saturation"))
        return out

    def next_mode(self, mode: ArcMode, kind: str, p: np.ndarray) -> ArcMode:
        """The arc mode after an event of ``kind``: its branch flipped."""
        if kind == "switch":
            return dataclasses.replace(mode, thrust=not mode.thrust)
        if kind == "saturation":
            return dataclasses.replace(mode, saturated=not mode.saturated)
        raise ValueError(f"kind = {kind!r} is out of range: the 3D cone law has 'switch' and 'saturation' events")

    def mode_of(self, p: np.ndarray) -> ArcMode:
        """The branch of the law at primer ``p`` (3,)."""
        _, tau, _ = optimal_control_3d(p, self.alpha_max)
        if float(tau) == 0.0:
            return ArcMode(thrust=False, saturated=True, sign=1)
        return ArcMode(thrust=True, saturated=bool(self.margin(p) < 0.0), sign=1)

    def margin(self, p) -> np.ndarray:
        """p_r - |p| cos(alpha_max): >= 0 iff the primer lies inside the cone (free steering)."""
        p = np.asarray(p, dtype=float)
        return p[0] - np.sqrt(p[0] ** 2 + p[1] ** 2 + p[2] ** 2) * math.cos(self.alpha_max)

    def arc_control(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """u (3, n) on arc ``mode`` for primers ``p`` (3, n), numpy: the law of :meth:`symbolic`."""
        p = np.asarray(p, dtype=float)
        if not mode.thrust:
            return np.zeros_like(p)
        if mode.saturated:
            return _edge(p, self.alpha_max)
        return p / np.sqrt(np.sum(p**2, axis=0))

    def law_violation(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Where primers ``p`` (3, n) inside an arc of ``mode`` ask for another branch (bool, n)."""
        p = np.asarray(p, dtype=float)
        eps = 1e-9 * float(np.max(np.sqrt(np.sum(p**2, axis=0))))
        margin = self.margin(p)
        edge_switching = np.sum(p * _edge(p, self.alpha_max), axis=0)
        if mode.thrust:
            if mode.saturated:
                return (edge_switching < -eps) | (margin > eps)
            return margin < -eps
        return edge_switching > eps

    def control(self, p: np.ndarray):
        """(cone angle [rad], tau, S) of the law for primers ``p`` (3,) or (3, n)."""
        u, tau, switching = optimal_control_3d(p, self.alpha_max)
        return angle_from_first_axis(u), tau, switching

    def event_values(self, p: np.ndarray, mode: ArcMode) -> np.ndarray:
        """Event functions on arc ``mode``: the switching function, the cone margin, |q|."""
        p = np.asarray(p, dtype=float)
        q = float(np.hypot(p[1], p[2]))
        if mode.saturated:
            switching = p[0] * math.cos(self.alpha_max) + q * math.sin(self.alpha_max)
        else:
            switching = float(np.linalg.norm(p))
        return np.array([switching, float(self.margin(p)), q])

    def event_gradient(self, p: np.ndarray, mode: ArcMode, which: int) -> np.ndarray:
        """Gradient (3,) with respect to p of event function ``which`` (0, 1, 2) on arc ``mode``."""
        p = np.asarray(p, dtype=float)
        norm = float(np.linalg.norm(p))
        q = float(np.hypot(p[1], p[2]))
        q_grad = np.array([0.0, p[1] / q, p[2] / q]) if q > 0 else np.zeros(3)
        if which == 0:
            if mode.saturated:
                return np.array([math.cos(self.alpha_max), 0.0, 0.0]) + math.sin(self.alpha_max) * q_grad
            return p / norm
        if which == 1:
            return np.array([1.0, 0.0, 0.0]) - math.cos(self.alpha_max) * p / norm
        return q_grad
