"""The E-sail's arcs as the switching-structure refinement poses them, in the plane and in 3D.

The refinement (:mod:`esail_ocp.direct.refine`) solves one phase per arc of the optimal control
law, each with the control of its branch: a coast (u = 0), the cone's edge, or free steering
inside the cone (docs/method.md, sections 7 and 17). How a branch is written depends on the
state model's controls:

- :class:`PlanarArcs` (u = (u_r, u_theta), Mengali et al. 2008, Eqs. (26)-(28)): the edge is
  alpha = +-alpha_max, fixed, with its sign; free steering is the angle alpha,
  |alpha| <= alpha_max.
- :class:`SpatialArcs` (u = (u_r, u_t, u_n) in the 3D model's control frame, its first axis the
  Sun line): the edge is a circle,
  u = (cos alpha_max, sin alpha_max cos beta, sin alpha_max sin beta) with the angle beta a
  control, so it has no sign; free steering is u = (1, a, b) / sqrt(1 + a^2 + b^2) with
  a^2 + b^2 <= tan(alpha_max)^2: smooth through the cone's axis, where two angles would not be,
  and a coplanar problem (b = 0, a = tan alpha) is the planar one.

The attitude model (:mod:`esail_ocp.models.esail_huo`) has arcs of its own, in the plane and in
3D (:class:`AttitudeArcs`): its free arc steers the sail's pitch, its edge is the pitch limit.

Each gives the phase's control from its variables w (CasADi symbols or numbers), the
constraints on w, the continuity of u where a free arc meets the edge, the branch of direct
control samples and of a primer vector, and w back from u (the guess of a phase). ``limit`` is
the bound the arcs are posed with: the cone's alpha_max, or the attitude model's largest pitch
(:meth:`PlanarArcs.limit`).

This module imports neither CasADi's Opti nor matplotlib.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from esail_ocp.models.components import angle_from_first_axis
from esail_ocp.models.cone3d import ConeLaw3D
from esail_ocp.models.esail import ConeLaw, angles_from_control
from esail_ocp.models.esail_huo import WIDEST_PITCH, HuoLaw, cone_half_angle, throttle_and_pitch
from esail_ocp.models.solar3d import SolarLaw3D
from esail_ocp.solution import COAST_THRESHOLD

#: A sample within this angle [rad] of the cone edge is at the edge (IPOPT's interior point
#: leaves active constraints a few 1e-10 inside).
EDGE_TOL = 1e-5
#: A phase's guess starts this fraction inside the cone, so that no inequality starts active.
GUESS_MARGIN = 0.999


class PlanarArcs:
    """Arcs of the planar law: w = () on a coast or edge arc, w = (alpha,) on a free one."""

    n_controls = 2
    #: The edge arcs carry a sign (which edge of the cone).
    signed = True

    def limit(self, sail) -> float:
        """The bound the arcs of ``sail`` are posed with: its cone half-angle alpha_max [rad]."""
        return sail.alpha_max

    def law(self, alpha_max: float) -> ConeLaw:
        return ConeLaw(alpha_max)

    def steer(self, p: np.ndarray) -> np.ndarray:
        """The free arc's control (n_controls, m) for primers ``p``: along the primer."""
        return p / np.maximum(np.sqrt(np.sum(p**2, axis=0)), 1e-300)

    def n_w(self, kind: str, radial: bool) -> int:
        """Control variables per sample on an arc of ``kind``."""
        return 1 if kind == "free" else 0

    def symbolic(self, kind: str, sign: float, w, alpha_max):
        """u on an arc of ``kind`` (CasADi column) from its variables ``w``."""
        if kind == "free":
            return ca.vertcat(ca.cos(w[0]), ca.sin(w[0]))
        if kind == "coast":
            return ca.DM.zeros(2)
        return ca.vertcat(ca.cos(alpha_max), sign * ca.sin(alpha_max))

    def numeric(self, kind: str, sign: float, w: np.ndarray, alpha_max: float) -> np.ndarray:
        """u (2, m) on an arc of ``kind`` from its variables ``w`` (n_w, m) (m = w's columns)."""
        w = np.atleast_2d(np.asarray(w, dtype=float))
        if kind == "free":
            return np.vstack([np.cos(w[0]), np.sin(w[0])])
        fixed = np.zeros(2) if kind == "coast" else np.array([math.cos(alpha_max), sign * math.sin(alpha_max)])
        return np.multiply.outer(fixed, np.ones(w.shape[1]))

    def constraints(self, kind: str, w, alpha_max) -> list:
        """Constraints on a phase's variables ``w`` (n_w, m) (CasADi)."""
        return [ca.Opti.bounded(-alpha_max, w, alpha_max)] if kind == "free" else []

    def junction(self, w_free, w_edge, sign: float, alpha_max) -> list:
        """u continuous where a free arc (its node variables ``w_free``) meets a cone-edge arc."""
        return [w_free[0] == sign * alpha_max]

    def w_of(self, kind: str, u: np.ndarray, alpha_max: float, guess: bool = False) -> np.ndarray:
        """The variables (n_w, m) of controls ``u`` (2, m); a ``guess`` is moved inside the cone."""
        u = np.asarray(u, dtype=float)
        if kind != "free":
            return np.zeros((0, u.shape[1]))
        alpha = np.arctan2(u[1], u[0])
        if guess:
            bound = GUESS_MARGIN * alpha_max
            alpha = np.clip(alpha, -bound, bound)
        return alpha[None, :]

    def branches(self, u: np.ndarray, alpha_max: float) -> list:
        """(kind, sign) of every control sample ``u`` (2, m) of a direct solution."""
        alpha, throttle = angles_from_control(u[0], u[1])
        out = []
        for a, tau in zip(alpha, throttle):
            if tau < COAST_THRESHOLD:
                out.append(("coast", 0))
            elif alpha_max == 0.0:
                out.append(("edge", 1))
            elif abs(a) >= alpha_max - EDGE_TOL:
                out.append(("edge", 1 if a > 0 else -1))
            else:
                out.append(("free", 0))
        return out


class SpatialArcs:
    """Arcs of the 3D cone law (module docstring): w = () on a coast, w = (beta,) on the edge
    (none for alpha_max = 0, a radial edge), w = (a, b) on a free arc."""

    n_controls = 3
    signed = False

    limit = PlanarArcs.limit
    steer = PlanarArcs.steer

    def law(self, alpha_max: float) -> ConeLaw3D:
        return ConeLaw3D(alpha_max)

    def n_w(self, kind: str, radial: bool) -> int:
        if kind == "free":
            return 2
        return 1 if kind == "edge" and not radial else 0

    def symbolic(self, kind: str, sign: float, w, alpha_max):
        if kind == "free":
            return ca.vertcat(1.0, w[0], w[1]) / ca.sqrt(1.0 + w[0] ** 2 + w[1] ** 2)
        if kind == "coast":
            return ca.DM.zeros(3)
        if w.numel() == 0:  # alpha_max = 0: the Sun line
            return ca.DM([1.0, 0.0, 0.0])
        s = ca.sin(alpha_max)
        return ca.vertcat(ca.cos(alpha_max), s * ca.cos(w[0]), s * ca.sin(w[0]))

    def numeric(self, kind: str, sign: float, w: np.ndarray, alpha_max: float) -> np.ndarray:
        w = np.atleast_2d(np.asarray(w, dtype=float))
        m = w.shape[1]
        if kind == "free":
            return np.vstack([np.ones(m), w[0], w[1]]) / np.sqrt(1.0 + w[0] ** 2 + w[1] ** 2)
        if kind == "coast":
            return np.zeros((3, m))
        if w.shape[0] == 0:
            return np.multiply.outer(np.array([1.0, 0.0, 0.0]), np.ones(m))
        s = math.sin(alpha_max)
        return np.vstack([np.full(m, math.cos(alpha_max)), s * np.cos(w[0]), s * np.sin(w[0])])

    def constraints(self, kind: str, w, alpha_max) -> list:
        if kind != "free":
            return []
        return [w[0, :] ** 2 + w[1, :] ** 2 <= ca.tan(alpha_max) ** 2]

    def junction(self, w_free, w_edge, sign: float, alpha_max) -> list:
        t = ca.tan(alpha_max)
        return [w_free[0] == t * ca.cos(w_edge[0]), w_free[1] == t * ca.sin(w_edge[0])]

    def w_of(self, kind: str, u: np.ndarray, alpha_max: float, guess: bool = False) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        m = u.shape[1]
        if kind == "coast" or (kind == "edge" and alpha_max == 0.0):
            return np.zeros((0, m))
        if kind == "edge":
            return _edge_angle(u)[None, :]
        ab = u[1:] / np.maximum(u[0], 1e-12)
        if guess:
            bound = GUESS_MARGIN * math.tan(alpha_max)
            norm = np.hypot(ab[0], ab[1])
            ab = ab * np.where(norm > bound, bound / np.where(norm > 0, norm, 1.0), 1.0)
        return ab

    def branches(self, u: np.ndarray, alpha_max: float) -> list:
        u = np.asarray(u, dtype=float)
        throttle = np.sqrt(np.sum(u**2, axis=0))
        angle = angle_from_first_axis(u)
        out = []
        for a, tau in zip(angle, throttle):
            if tau < COAST_THRESHOLD:
                out.append(("coast", 0))
            elif alpha_max == 0.0 or a >= alpha_max - EDGE_TOL:
                out.append(("edge", 0))
            else:
                out.append(("free", 0))
        return out


class AttitudeArcs:
    """Arcs of the attitude model's law (:class:`esail_ocp.models.esail_huo.HuoLaw`), planar
    (``n_controls = 2``) or 3D (3, u in the control frame whose first axis is the Sun line).

    On a free arc the sail's pitch psi is steered: w = tan(psi) (planar, signed) or
    w = (a, b) = tan(psi) (cos beta, sin beta) (3D), and the full-throttle acceleration is
    u = (3/4) r_hat + (1/4) d with d = (1 - q, 2 a, 2 b) / (1 + q), q = a^2 + b^2 (d at twice the
    pitch from the Sun line; docs/method.md, section 19). The map is smooth for every pitch below
    90 deg, so a free arc reaches the coast's boundary (twice the pitch 109.47 deg, q = 2) and
    beyond without a singular point; with a pitch limit psi_max, q <= tan(psi_max)^2. The edge
    exists only with a pitch limit (``limited``): the pitch at psi_max, with its sign (planar)
    or the angle beta (3D). ``limit`` is the largest pitch, psi_max or arctan(sqrt 2).
    """

    def __init__(self, n_controls: int, limited: bool) -> None:
        self.n_controls = n_controls
        self.signed = n_controls == 2
        #: Whether a pitch limit binds (a built problem bakes it in, as the sail's direct_shape).
        self.limited = limited

    def limit(self, sail) -> float:
        """The largest pitch [rad] of ``sail``'s arcs: its pitch limit, or arctan(sqrt 2)."""
        return sail.pitch_max if self.limited else WIDEST_PITCH

    def law(self, pitch_limit: float):
        planar = HuoLaw(pitch_limit if self.limited else None)
        return planar if self.signed else SolarLaw3D(planar)

    def steer(self, p: np.ndarray) -> np.ndarray:
        """The free arc's control (n_controls, m) for primers ``p``: the sphere's point along p."""
        unit = PlanarArcs.steer(self, p)
        return 0.25 * unit + np.vstack([np.full(unit.shape[1], 0.75), np.zeros((self.n_controls - 1, unit.shape[1]))])

    def n_w(self, kind: str, radial: bool) -> int:
        if kind == "free":
            return self.n_controls - 1
        return 1 if kind == "edge" and not self.signed else 0

    def _free(self, w, lib):
        """u from the free arc's w (rows), numpy or CasADi."""
        a = w[0]
        b = 0.0 * a if self.n_controls == 2 else w[1]
        q = a * a + b * b
        rows = [0.75 + 0.25 * (1.0 - q) / (1.0 + q), 0.5 * a / (1.0 + q)]
        if self.n_controls == 3:
            rows.append(0.5 * b / (1.0 + q))
        return lib(rows)

    def _edge_point(self, pitch_limit, sign, beta, symbolic: bool):
        """u at the pitch limit (CasADi column if ``symbolic``, else numpy (n_controls, 1 or m))."""
        trig = ca if symbolic else np
        c, s = trig.cos(2.0 * pitch_limit), trig.sin(2.0 * pitch_limit)
        if self.signed:
            rows = [(3.0 + c) / 4.0, sign * s / 4.0]
        else:
            rows = [(3.0 + c) / 4.0 + 0.0 * beta, s / 4.0 * trig.cos(beta), s / 4.0 * trig.sin(beta)]
        return ca.vertcat(*rows) if symbolic else np.vstack(np.broadcast_arrays(*rows))

    def symbolic(self, kind: str, sign: float, w, pitch_limit):
        if kind == "free":
            return self._free([w[k] for k in range(self.n_controls - 1)], lambda rows: ca.vertcat(*rows))
        if kind == "coast":
            return ca.DM.zeros(self.n_controls)
        return self._edge_point(pitch_limit, sign, None if self.signed else w[0], True)

    def numeric(self, kind: str, sign: float, w: np.ndarray, pitch_limit: float) -> np.ndarray:
        w = np.atleast_2d(np.asarray(w, dtype=float))
        m = w.shape[1]
        if kind == "free":
            return self._free(list(w), np.vstack)
        if kind == "coast":
            return np.zeros((self.n_controls, m))
        if self.signed:
            return self._edge_point(pitch_limit, sign, None, False) * np.ones(m)
        return self._edge_point(pitch_limit, sign, w[0], False)

    def constraints(self, kind: str, w, pitch_limit) -> list:
        if kind != "free":
            return []
        # Without a pitch limit the free arc is left unbounded: every pitch below 90 deg is a sail
        # attitude, and the law keeps it below arctan(sqrt 2) (a bound there would be active, with
        # a zero multiplier, at every switch to a coast).
        if not self.limited:
            return []
        q = w[0, :] ** 2 if self.signed else w[0, :] ** 2 + w[1, :] ** 2
        return [q <= ca.tan(pitch_limit) ** 2]

    def junction(self, w_free, w_edge, sign: float, pitch_limit) -> list:
        t = ca.tan(pitch_limit)
        if self.signed:
            return [w_free[0] == sign * t]
        return [w_free[0] == t * ca.cos(w_edge[0]), w_free[1] == t * ca.sin(w_edge[0])]

    def w_of(self, kind: str, u: np.ndarray, pitch_limit: float, guess: bool = False) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        m = u.shape[1]
        if kind == "coast" or (kind == "edge" and self.signed):
            return np.zeros((0, m))
        if kind == "edge":
            return _edge_angle(u)[None, :]
        if not guess:
            # a phase's own full-throttle control: the exact inverse, 2 u_r - 1 = 1 / (1 + q),
            # for every pitch below 90 deg (throttle_and_pitch folds pitches above arctan(sqrt 2)
            # back and is ill-conditioned at it, where a free arc meets a coast)
            # (an iterate at a pitch of 90 deg, u_r = 1/2, gives a large w rather than inf)
            return 2.0 * u[1:] / np.maximum(2.0 * u[0] - 1.0, 1e-12)
        _, pitch = throttle_and_pitch(u)  # a guess may be throttled: along the ray to the sphere
        pitch = np.nan_to_num(pitch)  # a coasting sample: radial
        bound = GUESS_MARGIN * pitch_limit  # (throttle_and_pitch never exceeds arctan(sqrt 2))
        size = np.tan(np.clip(pitch, -bound, bound))
        if self.signed:
            return size[None, :]
        beta = _edge_angle(u)
        return np.vstack([size * np.cos(beta), size * np.sin(beta)])

    def branches(self, u: np.ndarray, pitch_limit: float) -> list:
        # The edge by the thrust's cone angle, not by the pitch: near arctan(sqrt 2) the pitch of
        # a sample moves a hundred times more than the sample (the cone angle is stationary there)
        tau, pitch = throttle_and_pitch(u)
        cone = angle_from_first_axis(u) if not self.signed else np.abs(np.arctan2(u[1], u[0]))
        edge_cone = cone_half_angle(pitch_limit) if self.limited else math.inf
        out = []
        for t, psi, c, u_t in zip(tau, pitch, cone, u[1]):
            if t < COAST_THRESHOLD:
                out.append(("coast", 0))
            elif c >= edge_cone - EDGE_TOL:
                out.append(("edge", (1 if u_t > 0 else -1) if self.signed else 0))
            else:
                out.append(("free", 0))
        return out


def _edge_angle(u: np.ndarray) -> np.ndarray:
    """beta = atan2(u_n, u_t) of controls ``u`` (3, m), unwrapped along the samples (so that
    interpolating it never crosses a 2 pi jump). Where the transverse part vanishes (a coasting
    sample of a guess, next to a switch) beta is undefined and taken from the neighbouring
    samples: atan2(0, 0) = 0 would start that sample on the opposite side of a retrograde edge,
    a stationary point IPOPT can stay at (seen: a 3D Earth-Venus edge arc 0.5 days slower)."""
    q = np.hypot(u[1], u[2])
    defined = q > 1e-9 * max(float(np.max(q, initial=0.0)), 1e-300)
    if not np.any(defined):
        return np.zeros(u.shape[1])
    index = np.arange(u.shape[1])
    beta = np.unwrap(np.arctan2(u[2, defined], u[1, defined]))
    return np.interp(index, index[defined], beta)


PLANAR_ARCS = PlanarArcs()
SPATIAL_ARCS = SpatialArcs()
#: The attitude model's arcs by (n_controls, whether a pitch limit binds).
ATTITUDE_ARCS = {(n, limited): AttitudeArcs(n, limited) for n in (2, 3) for limited in (False, True)}


def arcs_for(state, sail=None):
    """The arcs of a state model's controls: planar (in-plane steering) or 3D (u in the model's
    control frame, its first axis the Sun line), of the cone model or, for a ``sail`` of the
    attitude model (propulsion ``"esail-huo"``), of that model; ``ValueError`` for any other state."""
    attitude = sail is not None and sail.steers_by_attitude
    limited = attitude and sail.pitch_max is not None
    if state.in_plane_steering and state.n_controls == 2:
        return ATTITUDE_ARCS[2, limited] if attitude else PLANAR_ARCS
    if state.n_controls == 3:
        return ATTITUDE_ARCS[3, limited] if attitude else SPATIAL_ARCS
    raise ValueError(
        f"mission.state_model = {state!r} is out of range for refine: the refinement knows the planar polar "
        "model (in_plane_steering) and the 3D models, with their control in a frame whose first axis is the Sun line"
    )


def law_branch(arcs, primer: np.ndarray, alpha_max: float) -> tuple:
    """(kind, sign) that the control law selects for the primer vector ``primer``."""
    mode = arcs.law(alpha_max).mode_of(primer)
    if not mode.thrust:
        return ("coast", 0)
    if mode.saturated or alpha_max == 0.0:
        if not arcs.signed:
            return ("edge", 0)
        return ("edge", 1 if alpha_max == 0.0 else mode.sign)
    return ("free", 0)
