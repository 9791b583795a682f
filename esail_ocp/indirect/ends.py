"""The ends of a shooting problem: the departure's unknowns, x(0) of them, and the end conditions' time dependence.

Shared by single and multiple shooting (:mod:`esail_ocp.indirect.shooting`). The departure has
unknowns q (none; an orbit transfer's free departure anomaly; a dated mission's departure offset
and launcher excess-velocity direction) with x(0) = X0(q), and the terminal conditions
psi(x(tf), q, tf) may depend on them and on tf (a moving target). The conditions these add to
the shooting (docs/method.md, section 22, with lambda = -dT_go/dx and H = lambda . f):

    H(tf) + nu . dpsi/dtf - 1 = 0                          (free arrival time)
    lambda(0) . dX0/dq_i - s_i (H - 1) - c_i = 0           (each departure unknown)

with s_i = 1 for the departure date (moving it moves the arrival date with it, and dT_go/dt =
H - 1) and 0 otherwise, and c_i the objective's own derivative in q_i besides the flight time
(1 for the date when the arrival date is minimised, else 0). For the free anomaly of an orbit
transfer both are 0 and the condition is section 16's lambda(0) . dx0/df0 = 0; for the
excess-velocity direction (w = V (cos d cos p, cos d sin p, sin d)) it is the stationarity of
lambda_v(0) . w on the sphere |w| = V, whose maximum the Pontryagin principle asks for.

A free departure date that the direct solution puts on a bound of its window is held there (the
condition above is then replaced by t0 = the bound, section 22): the shooting solves that
fixed-date problem.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from esail_ocp.constants import TU_DAYS

#: A solved departure offset within this (canonical, ~5 s) of a window's bound is on the bound.
ON_BOUND_TU = 1e-6


def _dated(mission) -> bool:
    """Whether dates enter ``mission``'s end conditions, as its end-conditions object says."""
    return mission.ends().dated


class Ends:
    """The departure unknowns and end conditions of ``mission`` (module docstring).

    Attributes
    ----------
    names : tuple of str
        The departure unknowns, in the order they follow (lambda(0), tf, nu) in the shooting's unknowns.
    shift, objective : ndarray (len(names),)
        s_i and c_i of the module docstring.
    """

    def __init__(self, mission) -> None:
        self.mission = mission
        if _dated(mission):
            #: Whether the date is an unknown: free, and not on a bound of its window (module docstring).
            self.date_free = mission.free_date and not _on_bound(mission)
            names = (["departure_offset"] if self.date_free else []) + (
                ["v_inf_longitude", "v_inf_latitude"] if mission.v_inf > 0.0 else []
            )
            self.shift = np.array([1.0 if k == "departure_offset" else 0.0 for k in names])
            arrival = mission.objective == "arrival"
            self.objective = np.array([1.0 if (k == "departure_offset" and arrival) else 0.0 for k in names])
        else:
            names = ["departure_anomaly"] if mission.ends().free_anomaly else []
            self.shift = np.zeros(len(names))
            self.objective = np.zeros(len(names))
        self.names = tuple(names)

    @property
    def size(self) -> int:
        return len(self.names)

    # -- the pieces, CasADi-compatible ---------------------------------------------------------
    def _split(self, q) -> tuple:
        """(tau0, excess velocity or None) of a dated mission's unknowns q."""
        mission = self.mission
        k = 0
        tau0 = mission.departure_offset_guess() if mission.free_date else 0.0  # held on its bound
        if self.date_free:
            tau0, k = q[0], 1
        w = None
        if mission.v_inf > 0.0:
            lon, lat = q[k], q[k + 1]
            w = [
                mission.v_inf * ca.cos(lat) * ca.cos(lon),
                mission.v_inf * ca.cos(lat) * ca.sin(lon),
                mission.v_inf * ca.sin(lat),
            ]
        if mission.v_inf > 0.0 and not (isinstance(q, (ca.SX, ca.MX))):
            w = np.array([float(ca.DM(c)) for c in w])
        return tau0, w

    def start(self, q):
        """x(0) = X0(q)."""
        mission = self.mission
        if _dated(mission):
            tau0, w = self._split(q)
            return ca.vertcat(mission.departure_state(tau0, w))
        if self.size:
            return ca.vertcat(mission.departure_state(q[0]))
        return ca.DM(np.asarray(mission.initial_state(), dtype=float))

    def terminal(self, xf, q, tf) -> list:
        """psi(x(tf), q, tf)."""
        mission = self.mission
        if _dated(mission):
            tau0, _ = self._split(q)
            return mission.terminal_constraints(xf, None, tau0, tf)
        return mission.terminal_constraints(xf)

    # -- numbers -------------------------------------------------------------------------------
    def unknowns_of(self, mission) -> np.ndarray:
        """The departure unknowns of a solved mission (a direct solution's), or of an orbit
        transfer's first state: the values the shooting starts from."""
        if not _dated(mission):
            return np.zeros(0)  # an orbit transfer's anomaly is taken from the solution's x(0)
        values = []
        if self.date_free:
            values.append(mission.departure_offset_guess())
        if mission.v_inf > 0.0:
            w = mission.v_inf_guess()
            values += [math.atan2(w[1], w[0]), math.asin(max(-1.0, min(1.0, w[2] / np.linalg.norm(w))))]
        return np.array(values, dtype=float)

    def solved(self, q: np.ndarray, tf: float):
        """The mission with the shooting's dates (a dated mission's :meth:`solved`); else unchanged."""
        mission = self.mission
        if not _dated(mission):
            return mission
        tau0, w = self._split(np.asarray(q, dtype=float))
        return mission.solved(float(tau0), float(tf), None if w is None else np.asarray(w, dtype=float))

    def violation(self, q: np.ndarray, tf: float, lam0: np.ndarray) -> str:
        """Why a solution of the shooting equations is not the mission's extremal ('' if it is):
        a free date outside its window, dates outside the bodies' ephemerides, or an excess
        velocity that minimises lambda_v(0) . w instead of maximising it (both are stationary)."""
        mission = self.mission
        if not _dated(mission):
            return ""
        tau0, w = self._split(np.asarray(q, dtype=float))
        if self.date_free and not -ON_BOUND_TU <= float(tau0) <= mission.window_tu + ON_BOUND_TU:
            return (
                f"its departure offset {float(tau0) * TU_DAYS:.2f} days is outside the window [0, {mission.window_days:g}] days"
            )
        outside = self.solved(q, tf).dates_outside_ephemeris()
        if outside:
            return outside
        if w is not None:
            # lambda(0) . dx0/dw along w: the projection of the costate on the excess velocity
            k = 1 if self.date_free else 0
            lon, lat = float(q[k]), float(q[k + 1])
            direction = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
            speed = ca.SX.sym("speed")
            x0_of = ca.vertcat(mission.departure_state(ca.DM(float(tau0)), [speed * c for c in direction]))
            d_x0 = np.asarray(ca.Function("d", [speed], [ca.jacobian(x0_of, speed)])(mission.v_inf), dtype=float).ravel()
            if float(np.asarray(lam0, dtype=float) @ d_x0) <= 0.0:
                return "its excess velocity points against lambda_v(0) (a minimum of lambda_v . w, not the maximum)"
        return ""

    def dates_days(self, q: np.ndarray, tf: float) -> tuple[float, float] | None:
        """(departure, arrival) in TDB days from J2000 of a dated mission; None otherwise."""
        if not _dated(self.mission):
            return None
        tau0, _ = self._split(np.asarray(q, dtype=float))
        start = self.mission.depart_days + TU_DAYS * float(tau0)
        return start, start + TU_DAYS * float(tf)


def _on_bound(mission) -> bool:
    """Whether a solved dated mission's departure is on a bound of its window."""
    if mission.solved_departure_days is None:
        return False
    tau0 = mission.departure_offset_guess()
    return min(abs(tau0), abs(tau0 - mission.window_tu)) <= ON_BOUND_TU
