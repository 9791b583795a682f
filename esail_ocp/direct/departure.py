"""x(0) of a direct problem: a parameter, or an orbit transfer's departure orbit at a free anomaly.

Shared by the plain problem (:mod:`esail_ocp.direct.solver`) and the multi-phase refinement
(:mod:`esail_ocp.direct.refine`): with a free departure anomaly f0 (docs/method.md, section 16)
x(0) = x_dep(f0) with f0 a decision variable and the departure orbit's numbers a parameter.
"""

from __future__ import annotations


def _free_departure(mission) -> bool:
    """Whether ``mission``'s departure anomaly is a decision variable (an orbit-to-orbit transfer's may be)."""
    return bool(getattr(mission, "free_departure", False))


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
    """The parameter values of :func:`initial_state_expression`."""
    if _free_departure(mission):
        return {"departure": mission.departure_vector()}
    return {"x0": mission.initial_state()}


def initial_state_values(mission, x0_guess) -> dict:
    """The starting value of a free departure anomaly, from the guess's first state ``x0_guess``."""
    if _free_departure(mission):
        return {"departure_anomaly": mission.departure_anomaly_of(x0_guess)}
    return {}
