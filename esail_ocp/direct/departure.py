"""The ends of a direct problem: x(0), the departure date, and what the terminal conditions and the objective read.

Shared by the plain problem (:mod:`esail_ocp.direct.solver`) and the multi-phase refinement
(:mod:`esail_ocp.direct.refine`). Three kinds of mission:

- x(0) a parameter (the papers' missions);
- an orbit transfer's free departure anomaly f0 (docs/method.md, section 16): x(0) = x_dep(f0),
  f0 a decision variable, the departure orbit's numbers a parameter;
- a dated mission between bodies (``mission.dated``, :class:`esail_ocp.missions.dated.BodyTransfer`,
  docs/method.md, section 22): the departure offset tau0 (canonical, from the mission's first
  date) a decision variable bounded by the window when the date is free, the launcher's excess
  velocity w (|w| <= V) one when V > 0; x(0) = x_origin(t0) + (0, w); the terminal conditions are
  at the arrival date tau0 + tf, and the objective is tf or, for the earliest arrival, tau0 + tf.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


def _free_departure(mission) -> bool:
    """Whether ``mission``'s departure anomaly is a decision variable (an orbit-to-orbit transfer's may be)."""
    return bool(getattr(mission, "free_departure", False))


def dated(mission) -> bool:
    """Whether ``mission``'s end conditions depend on dates (a mission between bodies)."""
    return bool(getattr(mission, "dated", False))


@dataclass(frozen=True)
class Departure:
    """The departure of a problem being built: x(0), and for a dated mission the departure offset
    tau0 (canonical; a variable or 0) and the excess velocity (a variable or None)."""

    x0: object
    tau0: object = 0.0
    v_inf: object = None


def departure_expression(b, mission, state) -> Departure:
    """The :class:`Departure` of a problem being built (module docstring)."""
    if dated(mission):
        departure = b.parameter("departure", mission.departure_vector().size)
        tau0 = 0.0
        if mission.free_date:
            tau0 = b.variable("departure_offset")
            window = b.parameter("window")
            b.subject_to("departure_window_start", tau0 >= 0.0)
            b.subject_to("departure_window_end", tau0 <= window)
            b.output("departure_offset", tau0)
        v_inf = None
        if mission.v_inf > 0.0:
            v_inf = b.variable("launch_v_inf", 3)
            limit = b.parameter("v_inf_limit")
            b.subject_to("launch_v_inf", ca.sumsqr(v_inf) <= limit**2)
            b.output("launch_v_inf", v_inf)
        return Departure(mission.departure_state(tau0, v_inf, departure), tau0, v_inf)
    return Departure(initial_state_expression(b, mission, state))


def terminal_expression(mission, xf, target, departure: Departure, tf) -> list:
    """psi(x(tf)) = 0 of a problem being built; for a dated mission at the arrival date."""
    if dated(mission):
        return mission.terminal_constraints(xf, target, departure.tau0, tf)
    return mission.terminal_constraints(xf, target)


def objective_offset(mission, departure: Departure):
    """What the objective adds to the flight time (canonical): tau0 for a dated mission's earliest
    arrival (the arrival date is tau0 + tf), None otherwise."""
    if dated(mission) and mission.objective == "arrival":
        return departure.tau0
    return None


def solved_mission(mission, run):
    """The mission as solved: a dated mission with the run's dates and excess velocity
    (:meth:`esail_ocp.missions.dated.BodyTransfer.solved`); any other unchanged."""
    if not dated(mission):
        return mission
    tau0 = run.output("departure_offset") if mission.free_date else 0.0
    v_inf = run.output("launch_v_inf") if mission.v_inf > 0.0 else None
    return mission.solved(tau0, run.output("tf"), v_inf)


def outside_ephemeris(mission) -> str:
    """Why a solved dated mission's dates are outside its bodies' ephemerides ('' when they are not,
    and for any other mission): a converged answer there is not an answer."""
    if not dated(mission):
        return ""
    return mission.dates_outside_ephemeris()


def initial_state_expression(b, mission, state):
    """x(0) of a problem being built: the parameter ``x0``, or, for a free departure anomaly, the
    departure orbit's state at the variable ``departure_anomaly`` (docs/method.md, section 16)."""
    if not _free_departure(mission):
        return b.parameter("x0", state.n_states)
    departure = b.parameter("departure", mission.departure_vector().size)
    anomaly = b.variable("departure_anomaly")
    b.output("departure_anomaly", anomaly)
    return mission.departure_state(anomaly, departure)


def initial_state_parameters(mission) -> dict:
    """The parameter values of :func:`departure_expression`."""
    if dated(mission):
        values = {"departure": mission.departure_vector()}
        if mission.free_date:
            values["window"] = mission.window_tu
        if mission.v_inf > 0.0:
            values["v_inf_limit"] = mission.v_inf
        return values
    if _free_departure(mission):
        return {"departure": mission.departure_vector()}
    return {"x0": mission.initial_state()}


def initial_state_values(mission, x0_guess) -> dict:
    """The starting values of the departure's variables: a free departure anomaly from the guess's
    first state ``x0_guess``; a dated mission's offset and excess velocity from the mission's guess."""
    if dated(mission):
        values = {}
        if mission.free_date:
            values["departure_offset"] = mission.departure_offset_guess()
        if mission.v_inf > 0.0:
            values["launch_v_inf"] = mission.v_inf_guess()
        return values
    if _free_departure(mission):
        return {"departure_anomaly": mission.departure_anomaly_of(x0_guess)}
    return {}
