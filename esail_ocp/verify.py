"""Verification of a direct solution by re-simulation with an ODE integrator.

The collocation controls are interpolated in time the way the transcription represents them,
and the package's single dynamics definition is integrated from the initial state with a tight-tolerance Runge-Kutta method (scipy's DOP853).
The miss at the final time, against the mission's terminal constraints, shows how far the
discrete solution is from a trajectory the sail could actually fly with that control history.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from .constants import AU_M, TU_DAYS, VU_M_S
from .dynamics import sail_dynamics
from .solution import Solution


@dataclass(frozen=True)
class Resimulation:
    """Result of :func:`resimulate`.

    Attributes
    ----------
    t : ndarray (m,)
        Canonical times where both trajectories are compared (the collocation points).
    x_direct, x_integrated : ndarray (4, m)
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

    def to_dict(self) -> dict:
        """The scalar figures, JSON-ready."""
        return {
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


def _cartesian(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r, theta, v_r, v_theta = x
    c, s = np.cos(theta), np.sin(theta)
    return np.array([r * c, r * s]), np.array([v_r * c - v_theta * s, v_r * s + v_theta * c])


def position_difference_km(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [km] between polar states ``a`` and ``b`` (4, n), sample by sample."""
    return np.linalg.norm(_cartesian(a)[0] - _cartesian(b)[0], axis=0) * AU_M * 1e-3


def velocity_difference_m_s(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Speed difference [m/s] between polar states ``a`` and ``b`` (4, n), sample by sample."""
    return np.linalg.norm(_cartesian(a)[1] - _cartesian(b)[1], axis=0) * VU_M_S


def resimulate(solution: Solution, rtol: float = 1e-11, atol: float = 1e-12) -> Resimulation:
    """Integrate the dynamics under the solution's control history and compare.

    The control between collocation points is the transcription's own interpolant (for
    Hermite-Simpson, the quadratic through node, midpoint and node of each interval): a linear
    interpolation would smear each thrust switch differently from what the collocation integrated
    and miss the target by some 1e5 km. A refined solution is integrated phase by phase, each
    under its own control law (:meth:`Solution.control_segments`).

    Parameters
    ----------
    solution : Solution
        A successful direct solution.
    rtol, atol : float
        Integrator tolerances (canonical units).

    Returns
    -------
    Resimulation
    """
    if not solution.success:
        raise ValueError(f"solution.status = {solution.status!r}: only an optimal solution can be re-simulated")
    t = solution.t
    sail = solution.sail
    parts, x_start, taken = [], solution.x[:, 0], 0
    for t0, t1, control in solution.control_segments():
        # The samples not yet taken up to the segment's end. A sample at a boundary (the state is
        # continuous there, the control is not) is evaluated with the state at that time.
        sel = np.arange(taken, int(np.searchsorted(t, t1, side="right")))
        taken = sel[-1] + 1 if sel.size else taken

        def rhs(time, x, control=control):
            return sail_dynamics(x, control(time), sail)

        if t1 <= t0:  # a phase of zero length (a collapsed arc kept by the refinement)
            parts.append(np.repeat(x_start[:, None], sel.size, axis=1))
            continue
        times, repeat = np.unique(t[sel], return_inverse=True)  # solve_ivp wants distinct times
        out = solve_ivp(rhs, (t0, t1), x_start, method="DOP853", t_eval=times, rtol=rtol, atol=atol, dense_output=True)
        if not out.success:
            raise RuntimeError(f"re-simulation failed: {out.message}")
        parts.append(out.y[:, repeat.ravel()] if sel.size else np.zeros((4, 0)))
        x_start = out.y[:, -1] if sel.size and times[-1] == t1 else out.sol(t1)
    x_int = np.hstack(parts)
    radius_error_km, velocity_error_m_s = solution.mission.terminal_miss(x_int[:, -1])
    pos = position_difference_km(solution.x, x_int)
    vel = velocity_difference_m_s(solution.x, x_int)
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
    )
