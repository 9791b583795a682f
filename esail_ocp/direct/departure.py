"""The ends of a direct problem, as the mission's own end-conditions object builds them.

Shared by the plain problem (:mod:`esail_ocp.direct.solver`) and the multi-phase refinement
(:mod:`esail_ocp.direct.refine`): each function asks ``mission.ends()``
(:mod:`esail_ocp.missions.ends`: a fixed state, a departure orbit, a dated body) and never what
kind of mission it is.
"""

from __future__ import annotations

from esail_ocp.missions.ends import Departure


def departure_expression(b, mission, state) -> Departure:
    """The :class:`~esail_ocp.missions.ends.Departure` of a problem being built by ``b``."""
    return mission.ends().departure(b, state)


def terminal_expression(mission, xf, target, departure: Departure, tf) -> list:
    """psi(x(tf)) = 0 of a problem being built; for a dated mission at the arrival date."""
    return mission.ends().terminal(xf, target, departure, tf)


def objective_offset(mission, departure: Departure):
    """What the objective adds to the flight time (canonical), or None."""
    return mission.ends().objective_offset(departure)


def solved_mission(mission, run):
    """The mission as solved by a converged ``run`` (a dated mission with its dates)."""
    return mission.ends().solved(run)


def outside_ephemeris(mission) -> str:
    """Why a solved mission's dates are outside its bodies' ephemerides ('' when they are not)."""
    return mission.ends().outside_ephemeris(mission)


def initial_state_parameters(mission) -> dict:
    """The parameter values of :func:`departure_expression`."""
    return mission.ends().parameters()


def initial_state_values(mission, x0_guess) -> dict:
    """The starting values of the departure's variables (from the guess's first state ``x0_guess``)."""
    return mission.ends().initial_values(x0_guess)
