"""Verification of a direct solution by re-simulation with an ODE integrator.

The collocation controls are interpolated in time the way the transcription represents them,
and the package's single dynamics definition is integrated from the initial state. The miss at
the final time, against the mission's terminal constraints, shows how far the discrete solution
is from a trajectory the sail could actually fly with that control history.

Two integrators, one answer. A plain Hermite-Simpson solution (one phase, the control the
quadratic through node, midpoint and node of each interval) is flown by classical fourth-order
Runge-Kutta with ``RK_SUBSTEPS`` steps per mesh interval (doubled, up to ``RK_MAX_SUBSTEPS``,
while the error estimate below exceeds its limit), the steps aligned with the intervals so
that the control is smooth inside every step, compiled as one CasADi Function over the whole
mesh: some ten milliseconds where scipy's DOP853 takes a few hundred. Its error is measured, not
assumed: the same flight with half the steps gives the Richardson estimate
``integration_error`` (for a fourth-order method the error of the finer run is about the
difference over 2^4 - 1 = 15). When that estimate exceeds
``RK_ERROR_LIMIT``, or for any other solution (a refined one, integrated phase by phase), the
flight is integrated by DOP853 with tight tolerances instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from esail_ocp import cache
from esail_ocp.constants import AU_M, TU_DAYS, VU_M_S
from esail_ocp.models.polar import PLANAR_POLAR, sail_dynamics, sail_dynamics_function
from esail_ocp.models.state_model import state_model_of
from esail_ocp.solution import Solution

#: Runge-Kutta steps per mesh interval of the compiled re-simulation (and half as many for its
#: error estimate), doubled while the estimate exceeds RK_ERROR_LIMIT, up to RK_MAX_SUBSTEPS.
RK_SUBSTEPS = 8
RK_MAX_SUBSTEPS = 64
#: Largest Richardson error estimate (canonical state units) accepted from the compiled
#: re-simulation; above it the flight is integrated by DOP853. 1e-9 AU is 150 m, a thousandth of
#: the paper's 100 km boundary tolerance.
RK_ERROR_LIMIT = 1e-9


@dataclass(frozen=True)
class Resimulation:
    """Result of :func:`resimulate`.

    Attributes
    ----------
    t : ndarray (m,)
        Canonical times where both trajectories are compared (the collocation points).
    x_direct, x_integrated : ndarray (n_states, m)
        Collocation states and integrated states at ``t``.
    terminal_radius_error_km, terminal_velocity_error_m_s : float
        How far the integrated final state is from the target orbit
        (:meth:`Rendezvous.terminal_miss`); the paper's tolerances were 100 km and 0.1 m/s.
    final_position_error_km, final_velocity_error_m_s : float
        Distance and speed between the integrated and the collocated final states (this
        includes the drift along the orbit, which the free final polar angle does not constrain).
    max_position_error_km : float
        Largest position difference along the trajectory.
    final_state_error : float
        Largest |psi_i| of the mission's terminal constraints at the integrated final state,
        canonical units (AU, AU/TU, ...): the boundary-condition error of the flown control.
    max_state_deviation : float
        Largest distance, canonical, between the integrated and the collocated states over all
        samples: max(|position difference| [AU], |velocity difference| [AU/TU]).
    integrator : str
        ``"rk4"`` (the compiled fixed-step flight) or ``"DOP853"``.
    integration_error : float or None
        For ``"rk4"``: the Richardson estimate of the integration error (canonical), the largest
        state difference between the flight kept and the one with half as many steps per
        interval, over 15. None for DOP853, whose error is controlled by its tolerances.
    """

    t: np.ndarray
    x_direct: np.ndarray
    x_integrated: np.ndarray
    terminal_radius_error_km: float
    terminal_velocity_error_m_s: float
    final_position_error_km: float
    final_velocity_error_m_s: float
    max_position_error_km: float
    final_state_error: float
    max_state_deviation: float
    integrator: str = "DOP853"
    integration_error: float | None = None

    def to_dict(self) -> dict:
        """The scalar figures, JSON-ready."""
        return {
            "integrator": self.integrator,
            "integration_error": self.integration_error,
            "final_state_error": self.final_state_error,
            "max_state_deviation": self.max_state_deviation,
            "terminal_radius_error_km": self.terminal_radius_error_km,
            "terminal_velocity_error_m_s": self.terminal_velocity_error_m_s,
            "final_position_error_km": self.final_position_error_km,
            "final_velocity_error_m_s": self.final_velocity_error_m_s,
            "max_position_error_km": self.max_position_error_km,
        }

    def to_dataframe(self) -> pd.DataFrame:
        """Position and velocity differences along the trajectory, in km and m/s."""
        return pd.DataFrame(
            {
                "t_days": self.t * TU_DAYS,
                "position_error_km": position_difference_km(self.x_direct, self.x_integrated),
                "velocity_error_m_s": velocity_difference_m_s(self.x_direct, self.x_integrated),
            }
        )


def position_difference_km(a: np.ndarray, b: np.ndarray, state_model=PLANAR_POLAR) -> np.ndarray:
    """Distance [km] between states ``a`` and ``b`` (n_states, n) of ``state_model``, sample by sample."""
    return state_model.position_difference_km(a, b)


def velocity_difference_m_s(a: np.ndarray, b: np.ndarray, state_model=PLANAR_POLAR) -> np.ndarray:
    """Speed difference [m/s] between states ``a`` and ``b`` (n_states, n) of ``state_model``, sample by sample."""
    return state_model.velocity_difference_m_s(a, b)


def resimulate(solution: Solution, rtol: float = 1e-11, atol: float = 1e-12) -> Resimulation:
    """Integrate the dynamics under the solution's control history and compare.

    The control between collocation points is the transcription's own interpolant (for
    Hermite-Simpson, the quadratic through node, midpoint and node of each interval): a linear
    interpolation would smear each thrust switch differently from what the collocation integrated
    and miss the target by some 1e5 km. A plain Hermite-Simpson solution is flown by the compiled
    RK4 flight with its Richardson error estimate (module docstring); a refined solution, or one
    whose estimate exceeds ``RK_ERROR_LIMIT``, by DOP853 phase by phase, each phase under its own
    control law (:meth:`Solution.control_segments`).

    Parameters
    ----------
    solution : Solution
        A successful direct solution.
    rtol, atol : float
        DOP853's tolerances (canonical units), where it is used.

    Returns
    -------
    Resimulation
    """
    if not solution.success:
        raise ValueError(f"solution.status = {solution.status!r}: only an optimal solution can be re-simulated")
    integrator, error = "DOP853", None
    x_int = _compiled_flight(solution)
    if x_int is not None:
        x_int, error = x_int
        integrator = "rk4"
        if not error <= RK_ERROR_LIMIT:
            x_int, integrator, error = None, "DOP853", None
    if x_int is None:
        x_int = _dop853_flight(solution, rtol, atol)
    t = solution.t
    state = state_model_of(solution.mission)
    radius_error_km, velocity_error_m_s = solution.mission.terminal_miss(x_int[:, -1])
    pos = position_difference_km(solution.x, x_int, state)
    vel = velocity_difference_m_s(solution.x, x_int, state)
    psi = np.asarray([float(v) for v in solution.mission.terminal_constraints(x_int[:, -1])])
    deviation = max(float(pos.max()) * 1e3 / AU_M, float(vel.max()) / VU_M_S)
    return Resimulation(
        t=t,
        x_direct=solution.x,
        x_integrated=x_int,
        terminal_radius_error_km=radius_error_km,
        terminal_velocity_error_m_s=velocity_error_m_s,
        final_position_error_km=float(pos[-1]),
        final_velocity_error_m_s=float(vel[-1]),
        max_position_error_km=float(pos.max()),
        final_state_error=float(np.max(np.abs(psi))),
        max_state_deviation=deviation,
        integrator=integrator,
        integration_error=error,
    )


def _dop853_flight(solution: Solution, rtol: float, atol: float) -> np.ndarray:
    """The states at the solution's samples, integrated segment by segment by DOP853."""
    t = solution.t
    sail = solution.sail
    state = state_model_of(solution.mission)
    parts, x_start, taken = [], solution.x[:, 0], 0
    for t0, t1, control in solution.control_segments():
        # The samples not yet taken up to the segment's end. A sample at a boundary (the state is
        # continuous there, the control is not) is evaluated with the state at that time.
        sel = np.arange(taken, int(np.searchsorted(t, t1, side="right")))
        taken = sel[-1] + 1 if sel.size else taken

        def rhs(time, x, control=control):
            return sail_dynamics(x, control(time), sail, state)

        if t1 <= t0:  # a phase of zero length (a collapsed arc kept by the refinement)
            parts.append(np.repeat(x_start[:, None], sel.size, axis=1))
            continue
        times, repeat = np.unique(t[sel], return_inverse=True)  # solve_ivp wants distinct times
        out = solve_ivp(rhs, (t0, t1), x_start, method="DOP853", t_eval=times, rtol=rtol, atol=atol, dense_output=True)
        if not out.success:
            raise RuntimeError(f"re-simulation failed: {out.message}")
        parts.append(out.y[:, repeat.ravel()] if sel.size else np.zeros((state.n_states, 0)))
        x_start = out.y[:, -1] if sel.size and times[-1] == t1 else out.sol(t1)
    return np.hstack(parts)


#: Compiled flights of this process, by (sail shape, intervals, steps).
_FLIGHTS: dict = {}


def _flight_function(sail, intervals: int, steps: int, state=PLANAR_POLAR) -> ca.Function:
    """RK4 over every mesh interval under the Hermite-Simpson control quadratic, chained.

    Inputs: the initial state, the (3 n_controls, intervals) control coefficients (u_k, u_m,
    u_k+1), the (1, intervals) interval lengths and the sail's parameters; outputs: the states at
    the ends and at the midpoints of the intervals, (n_states, intervals) each, in the state model
    ``state``.
    """
    key = (state.shape_key(), sail.direct_shape(), intervals, steps)
    if key in _FLIGHTS:
        return _FLIGHTS[key]
    # A new process loads it from the solver cache rather than building it again.
    cache_key = f"resimulation rk4 | state={key[0]} | {key[1]} | intervals={intervals} | steps={steps}"
    cacheable = "uncached " not in cache_key
    stored = cache.load(cache_key) if cacheable else None
    if stored is not None and "flight" in stored[0]:
        _FLIGHTS[key] = stored[0]["flight"]
        return _FLIGHTS[key]
    f = sail_dynamics_function(sail, state)
    n_p = sail.direct_parameters().size
    n_x, n_u = state.n_states, state.n_controls
    # One classical RK4 step as a Function (the controls at its start, middle and end given):
    # calling it on SX symbols inlines it, so the interval's graph is the same, but CasADi copies
    # it `steps` times instead of Python building each of the 4 * steps stages op by op (the build
    # went from about 0.08 s to 0.01 s for 8 steps).
    x, dt = ca.SX.sym("x", n_x), ca.SX.sym("dt")
    u_a, u_h, u_b = ca.SX.sym("u_a", n_u), ca.SX.sym("u_h", n_u), ca.SX.sym("u_b", n_u)
    p = ca.SX.sym("p", n_p)
    k1 = f(x, u_a, p)
    k2 = f(x + 0.5 * dt * k1, u_h, p)
    k3 = f(x + 0.5 * dt * k2, u_h, p)
    k4 = f(x + dt * k3, u_b, p)
    step = ca.Function("rk4_step", [x, u_a, u_h, u_b, dt, p], [x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)])

    x0 = ca.SX.sym("x0", n_x)
    c = ca.SX.sym("c", 3 * n_u)
    h = ca.SX.sym("h")
    c_k, c_m, c_next = c[0:n_u], c[n_u : 2 * n_u], c[2 * n_u : 3 * n_u]

    def control(xi):  # Lagrange basis on xi = 0, 1/2, 1, as HermiteSimpson.interpolate_controls
        return ((2 * xi - 1) * (xi - 1)) * c_k + (4 * xi * (1 - xi)) * c_m + (xi * (2 * xi - 1)) * c_next

    x, d, mid = x0, 1.0 / steps, None
    u_start = control(0.0)
    for j in range(steps):
        u_end = control((j + 1) * d)
        x = step(x, u_start, control((j + 0.5) * d), u_end, d * h, p)
        u_start = u_end
        if 2 * (j + 1) == steps:
            mid = x
    one = ca.Function("interval", [x0, c, h, p], [x, mid])
    flight = one.mapaccum("flight", intervals)
    if len(_FLIGHTS) > 64:
        _FLIGHTS.pop(next(iter(_FLIGHTS)))
    _FLIGHTS[key] = flight
    if cacheable:
        cache.store_later(cache_key, {"flight": flight}, {})
    return flight


def _compiled_flight(solution: Solution):
    """(states at the samples, error estimate) by the compiled RK4 flight, or None where it does
    not apply (not one Hermite-Simpson phase)."""
    # Only the plain transcription's own control (a refined solution flies its arcs' laws).
    if type(solution).control_segments is not Solution.control_segments or solution.method != "hermite-simpson":
        return None
    if solution.t.size < 3 or solution.t.size % 2 == 0:
        return None
    t, u = solution.t, solution.u
    intervals = (t.size - 1) // 2
    coefficients = np.vstack([u[:, 0:-1:2], u[:, 1::2], u[:, 2::2]])
    lengths = np.diff(t[0::2])[None, :]
    p = solution.sail.direct_parameters()
    state = state_model_of(solution.mission)

    def fly(steps: int) -> np.ndarray:
        ends, mids = _flight_function(solution.sail, intervals, steps, state)(solution.x[:, 0], coefficients, lengths, p)
        x = np.empty((state.n_states, t.size))
        x[:, 0] = solution.x[:, 0]
        x[:, 2::2] = np.asarray(ends, dtype=float)
        x[:, 1::2] = np.asarray(mids, dtype=float)
        return x

    # Richardson: for a fourth-order method the error of the finer run is about the difference
    # over 2^4 - 1. Steps are doubled until the estimate meets RK_ERROR_LIMIT (fast flights near
    # the Sun need more), up to RK_MAX_SUBSTEPS.
    steps, coarse = RK_SUBSTEPS, fly(RK_SUBSTEPS // 2)
    while True:
        fine = fly(steps)
        error = float(np.max(np.abs(fine - coarse))) / 15.0 if np.all(np.isfinite(fine)) else float("inf")
        if error <= RK_ERROR_LIMIT or steps >= RK_MAX_SUBSTEPS:
            return fine, error
        steps, coarse = 2 * steps, fine
