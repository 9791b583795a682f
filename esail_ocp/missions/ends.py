"""A mission's departure and end conditions as objects (:class:`esail_ocp.contracts.MissionEnds`).

The direct problem (:mod:`esail_ocp.direct.solver` and the refinement's multi-phase problem) is
built on them; a mission returns its own from :meth:`~esail_ocp.missions.base.MissionBase.ends`,
so the solvers never branch on what kind of mission they solve. Three kinds:

- :class:`FixedDeparture`: x(0) a parameter (the papers' missions);
- :class:`OrbitDeparture`: an orbit transfer's free departure anomaly f0 (docs/method.md,
  section 16): x(0) = x_dep(f0), f0 a decision variable, the departure orbit's numbers a parameter;
- :class:`DatedDeparture`: a mission between bodies on dates (docs/method.md, section 22): the
  departure offset tau0 (canonical, from the mission's first date) a decision variable bounded by
  the window when the date is free, the launcher's excess velocity w (``|w| <= V``) one when V > 0;
  x(0) = x_origin(t0) + (0, w); the terminal conditions are at the arrival date tau0 + tf, and
  the objective is tf or, for the earliest arrival, tau0 + tf.

A problem being built is reached through its builder ``b`` (``b.parameter``, ``b.variable``,
``b.subject_to``, ``b.output``: :class:`esail_ocp.direct.core.Builder`), passed in: the missions
never import the solver.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True)
class Departure:
    """The departure of a problem being built: x(0), and for a dated mission the departure offset
    tau0 (canonical; a variable or 0) and the excess velocity (a variable or None)."""

    x0: object
    tau0: object = 0.0
    v_inf: object = None


@dataclass(frozen=True)
class FixedDeparture:
    """x(0) given (the parameter ``x0``), psi(x(tf)) = 0 on the final state alone, tf minimised."""

    mission: object
    #: Whether dates enter the end conditions (the shooting's departure unknowns are dates then).
    dated = False
    #: Whether x(0) moves along a departure orbit with a free anomaly (one unknown of the shooting).
    free_anomaly = False

    def departure(self, b, state) -> Departure:
        """The parameter ``x0``."""
        return Departure(b.parameter("x0", state.n_states))

    def parameters(self) -> dict:
        """``x0``: the mission's initial state."""
        return {"x0": self.mission.initial_state()}

    def initial_values(self, x0_guess) -> dict:
        """No variables of the departure's own."""
        return {}

    def terminal(self, xf, target, departure: Departure, tf) -> list:
        """The mission's terminal constraints on the final state."""
        return self.mission.terminal_constraints(xf, target)

    def objective_offset(self, departure: Departure):
        """Nothing: the flight time is the objective."""
        return None

    def solved(self, run):
        """The mission itself (nothing of it is solved for)."""
        return self.mission

    def outside_ephemeris(self, mission) -> str:
        """'' (no ephemerides)."""
        return ""

    def coast_is_a_later_departure(self) -> bool:
        """Whether a coast at the departure is the same as departing later: no."""
        return False


@dataclass(frozen=True)
class OrbitDeparture(FixedDeparture):
    """A departure orbit with the anomaly free: x(0) = x_dep(f0), f0 the variable ``departure_anomaly``."""

    free_anomaly = True

    def departure(self, b, state) -> Departure:
        """The departure orbit's state at the variable anomaly (the orbit's numbers a parameter)."""
        orbit = b.parameter("departure", self.mission.departure_vector().size)
        anomaly = b.variable("departure_anomaly")
        b.output("departure_anomaly", anomaly)
        return Departure(self.mission.departure_state(anomaly, orbit))

    def parameters(self) -> dict:
        """``departure``: the departure orbit's numbers."""
        return {"departure": self.mission.departure_vector()}

    def initial_values(self, x0_guess) -> dict:
        """The anomaly of the guess's first state."""
        return {"departure_anomaly": self.mission.departure_anomaly_of(x0_guess)}


@dataclass(frozen=True)
class DatedDeparture(FixedDeparture):
    """A departure from a body on a date (free in a window or fixed), with a launcher's excess velocity."""

    dated = True

    def departure(self, b, state) -> Departure:
        """The origin's state at the (variable) date, plus the (variable) excess velocity."""
        mission = self.mission
        origin = b.parameter("departure", mission.departure_vector().size)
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
        return Departure(mission.departure_state(tau0, v_inf, origin), tau0, v_inf)

    def parameters(self) -> dict:
        """The origin's ephemeris numbers, the window and the excess-speed limit where they apply."""
        mission = self.mission
        values = {"departure": mission.departure_vector()}
        if mission.free_date:
            values["window"] = mission.window_tu
        if mission.v_inf > 0.0:
            values["v_inf_limit"] = mission.v_inf
        return values

    def initial_values(self, x0_guess) -> dict:
        """The offset and excess velocity of the mission's own guess."""
        mission = self.mission
        values = {}
        if mission.free_date:
            values["departure_offset"] = mission.departure_offset_guess()
        if mission.v_inf > 0.0:
            values["launch_v_inf"] = mission.v_inf_guess()
        return values

    def terminal(self, xf, target, departure: Departure, tf) -> list:
        """The target's state at the arrival date tau0 + tf."""
        return self.mission.terminal_constraints(xf, target, departure.tau0, tf)

    def objective_offset(self, departure: Departure):
        """tau0 for the earliest arrival (the arrival date is tau0 + tf), else nothing."""
        return departure.tau0 if self.mission.objective == "arrival" else None

    def solved(self, run):
        """The mission with the run's dates and excess velocity (:meth:`BodyTransfer.solved`)."""
        mission = self.mission
        tau0 = run.output("departure_offset") if mission.free_date else 0.0
        v_inf = run.output("launch_v_inf") if mission.v_inf > 0.0 else None
        return mission.solved(tau0, run.output("tf"), v_inf)

    def outside_ephemeris(self, mission) -> str:
        """Why the solved ``mission``'s dates are outside its bodies' ephemerides ('' when they are not)."""
        return mission.dates_outside_ephemeris()

    def coast_is_a_later_departure(self) -> bool:
        """Whether a coast at the departure is a later departure date: with the date free, no
        excess speed (a coast then follows the body's own orbit) and a date not on the window's
        end (where a later date is not allowed and a coast may be optimal)."""
        mission = self.mission
        if not (mission.free_date and mission.v_inf == 0.0):
            return False
        return mission.window_tu - mission.departure_offset_guess() > 1e-6
