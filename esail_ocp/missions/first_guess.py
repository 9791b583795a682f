"""The first-guess flying: a mission's first guess flown on the package's own dynamics.

A first guess that is dynamically consistent starts the direct solver close to a trajectory:
full thrust at the cone's edge (or along the sail's own guess steering law) integrated until an
event of the state (the target's radius or energy reached), coast arcs in between, the arcs
assembled into one :class:`esail_ocp.missions.guess.Guess`. The planar missions fly their guesses
with it, and the three-dimensional ones thrust at its :func:`full_thrust` (docs/method.md,
sections 16 and 20).
"""

from __future__ import annotations

import math

import numpy as np

from esail_ocp.missions.guess import Guess
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import sail_dynamics

#: Longest first-guess integration for the parking-orbit missions, canonical (~64 years).
MAX_GUESS_TU = 400.0


def full_thrust(sail, alpha: float) -> np.ndarray:
    """The control (2,) of full thrust at angle ``alpha`` [rad] from the Sun line: the model's
    ``full_thrust`` where it has one (the attitude model, whose full thrust is shorter off the Sun
    line), else the unit vector (cos alpha, sin alpha)."""
    own = getattr(sail, "full_thrust", None)
    return np.asarray(own(alpha), dtype=float) if callable(own) else np.array([math.cos(alpha), math.sin(alpha)])


def assemble(arcs: list, n: int) -> Guess:
    """A Guess of ``n`` samples from flown arcs, one after another.

    Parameters
    ----------
    arcs : list of (float, callable, ndarray or callable)
        Each arc's duration (canonical), its dense solution (time from the arc's start -> state),
        and its control: fixed, or a function of the state.
    n : int
        Samples of the guess, evenly spaced in normalised time.

    Returns
    -------
    Guess
        The arcs' states and controls; a sample on a boundary belongs to the earlier arc.
    """
    tf = sum(a[0] for a in arcs)
    s = np.linspace(0.0, 1.0, n)
    t = s * tf
    x, u = np.empty((4, n)), np.empty((2, n))
    start, done = 0.0, np.zeros(n, dtype=bool)
    for k, (duration, sol, control) in enumerate(arcs):
        last = k == len(arcs) - 1
        on = ~done & ((t <= start + duration) | last)  # a sample on a boundary belongs to the earlier arc
        done |= on
        x[:, on] = sol(np.minimum(t[on] - start, duration))
        u[:, on] = np.stack([control(xk) for xk in x[:, on].T], axis=1) if callable(control) else np.asarray(control)[:, None]
        start += duration
    return Guess(tf=tf, s=s, x=x, u=u)


def fly(x0, u, sail: Sail, event, t_max, direction: float = 0.0):
    """Integrate the planar dynamics with the control ``u`` until ``event(x)`` changes sign.

    Parameters
    ----------
    x0 : ndarray (4,)
        Initial state (r, theta, v_r, v_theta), canonical.
    u : ndarray (2,) or callable
        The control, fixed, or a function of the state.
    sail : Sail
        The sail whose dynamics are flown.
    event : callable
        A function of the state; the flight ends where it changes sign.
    t_max : float
        Longest flight, canonical.
    direction : float
        +1: only an upward crossing ends the flight, -1: only a downward one, 0: either.

    Returns
    -------
    (t_event, solution) : (float, callable) or (None, None)
        The time of the event and the dense solution (time -> state), or ``(None, None)`` when
        the event is not met within ``t_max`` or the flight falls into the Sun (r < 0.02 AU).
    """
    from scipy.integrate import solve_ivp

    def rhs(_t, x):
        return sail_dynamics(x, u(x) if callable(u) else u, sail)

    def ev(_t, x):
        return event(x)

    def fell(_t, x):  # a spiral into the Sun is not a guess
        return x[0] - 0.02

    ev.terminal = True
    ev.direction = direction
    fell.terminal = True
    out = solve_ivp(rhs, (0.0, t_max), x0, method="DOP853", rtol=1e-10, atol=1e-12, events=[ev, fell], dense_output=True)
    if out.status != 1 or out.t_events[0].size == 0:
        return None, None
    return float(out.t_events[0][0]), out.sol
