"""The multi-phase problem of the switching-structure refinement (docs/refinement.md, step 2).

Every arc of the structure becomes a phase of one Opti problem on the direct core
(:mod:`esail_ocp.direct.core`) with its own Hermite-Simpson mesh and a free duration; on it the
control is the arc's branch of the law of Mengali et al. 2008, Eqs. (26)-(28):
u = 0, u = (cos alpha_max, +-sin alpha_max), or u = (cos alpha, sin alpha) with
|alpha| <= alpha_max a decision variable (in 3D and for the attitude model the branches of
:mod:`esail_ocp.direct.arcs`). The switches are then phase boundaries, located to the accuracy of
the smooth arcs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import casadi as ca
import numpy as np

from esail_ocp.constants import TU_DAYS
from esail_ocp.direct import core
from esail_ocp.direct.arcs import arcs_for
from esail_ocp.direct.departure import (
    departure_expression,
    initial_state_parameters,
    initial_state_values,
    objective_offset,
    solved_mission,
    terminal_expression,
)
from esail_ocp.direct.refined import Arc
from esail_ocp.models.esail import Sail
from esail_ocp.models.state_model import state_model_of


@dataclass
class Phase:
    """One phase of the multi-phase problem: an arc and its mesh.

    Attributes
    ----------
    arc : Arc
        The arc (its branch of the law; its times place the guess).
    mesh : ndarray
        Normalised node times on the phase, 0 ... 1.
    """

    arc: Arc
    mesh: np.ndarray


def _radial(sail: Sail) -> bool:
    return sail.alpha_max == 0.0


def _phase_dynamics(sail: Sail, kind: str, sign: float, state) -> ca.Function:
    """x' = f(x, w, p) on one phase of the state model ``state``: w the arc's control variables
    (:mod:`esail_ocp.direct.arcs`); p = (sail.direct_parameters(), the arcs' limit), so one built problem
    serves every sail."""
    arcs = arcs_for(state, sail)
    x = ca.SX.sym("x", state.n_states)
    n_sail = sail.direct_parameters().size
    p = ca.SX.sym("p", n_sail + 1)
    w = ca.SX.sym("w", arcs.n_w(kind, _radial(sail)))
    u = arcs.symbolic(kind, sign, w, p[n_sail])
    xdot = state.dynamics(x, u, lambda r: sail.parametric_acceleration(r, p[:n_sail]))
    return ca.Function("f", [x, w, p], [xdot], ["x", "w", "p"], ["xdot"])


class Trajectory:
    """State and control of a previous solution at any canonical time (the guess of the next solve).

    Parameters
    ----------
    t : ndarray (m,)
        Canonical times, non-decreasing; of a phase boundary's pair of samples the later is kept.
    x, u : ndarray (n_states, m), (n_controls, m)
        State and control samples.
    """

    def __init__(self, t: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        keep = np.concatenate([np.diff(t) > 0, [True]])  # the later sample of a boundary pair
        self.t, self.x, self.u = t[keep], x[:, keep], u[:, keep]

    def at(self, tq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x, u) at the canonical times ``tq``, linearly interpolated."""
        x = np.vstack([np.interp(tq, self.t, row) for row in self.x])
        u = np.vstack([np.interp(tq, self.t, row) for row in self.u])
        return x, u


@dataclass
class PhaseResult:
    """One multi-phase solve, read back (:func:`solve_phases`).

    Attributes
    ----------
    ok : bool
        Whether IPOPT converged.
    message : str
        IPOPT's return status.
    iterations : int
        IPOPT iterations.
    solve_time_s : float
        Time of the solve.
    t, x, u : ndarray
        Samples, phase by phase (a phase boundary appears twice), canonical.
    is_node : ndarray of bool
        Whether a sample is a mesh node (else an interval midpoint).
    phase : ndarray of int
        Index of the phase of every sample.
    durations : ndarray
        The phases' durations (canonical).
    multipliers : list of ndarray
        Per phase, the defect multipliers (n_states, n_p).
    meshes : list of ndarray
        Per phase, the normalised mesh solved on.
    arcs : tuple of Arc
        The phases' arcs with the times found.
    mission : object, optional
        The mission as solved (a dated mission's dates: :func:`esail_ocp.direct.departure.solved_mission`).
    """

    ok: bool
    message: str
    iterations: int
    solve_time_s: float
    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    is_node: np.ndarray
    phase: np.ndarray
    durations: np.ndarray
    multipliers: list
    meshes: list
    arcs: tuple
    mission: object = None


def _phases_key(mission, sail: Sail, phases: list) -> str:
    """Everything a multi-phase problem bakes in: the arcs' kinds and signs and mesh sizes."""
    arcs = ", ".join(f"{p.arc.kind}{p.arc.sign:+g}:{p.mesh.size - 1}" for p in phases)
    state_key = state_model_of(mission).shape_key()
    mission_key = mission.shape_key()
    return (
        f"refine | mission={type(mission).__module__}.{type(mission).__qualname__} {mission_key} | state={state_key} "
        f"| {sail.direct_shape()} | arcs=[{arcs}]"
    )


def _define_phases(b: core.Builder, mission, sail: Sail, phases: list) -> None:
    """One multi-phase problem: durations free, the control of each phase its arc's law."""
    state = state_model_of(mission)
    arcs = arcs_for(state, sail)
    t_scale = b.parameter("t_scale")
    departure = departure_expression(b, mission, state)
    x0 = departure.x0
    target = b.parameter("target", mission.target_vector().size)
    floor = b.parameter("radius_floor")
    model = b.parameter("model", sail.direct_parameters().size + 1)  # the sail's numbers, then the arcs' limit
    limit = model[-1]  # alpha_max, or the attitude model's largest pitch (esail_ocp.direct.arcs)
    d = b.variable("durations", len(phases))
    b.subject_to("durations_nonnegative", d >= 0)
    previous_end, handles = None, []
    for k, phase in enumerate(phases):
        arc = phase.arc
        h = b.phase(
            f"phase{k}", _phase_dynamics(sail, arc.kind, arc.sign, state), phase.mesh.size - 1, t_scale * d[k], parameters=model
        )
        for j, constraint in enumerate(arcs.constraints(arc.kind, h.u_all, limit)):
            b.subject_to(f"phase{k}.cone" + (f".{j}" if j else ""), constraint)
        b.subject_to(f"phase{k}.radius_floor", state.radius(h.x_nodes) >= floor)
        b.subject_to(f"phase{k}.start", h.x_nodes[:, 0] == (x0 if previous_end is None else previous_end))
        previous_end = h.x_nodes[:, -1]
        handles.append(h)
    # Where a free arc meets a cone-edge arc the control is continuous (the costates are, and
    # the law is continuous in them): without this the junction time is fixed only at third
    # order in its error.
    for k, h in enumerate(handles):
        if phases[k].arc.kind != "free":
            continue
        for neighbour, column, other in ((k - 1, 0, -1), (k + 1, h.transcription.intervals, 0)):
            if 0 <= neighbour < len(phases) and phases[neighbour].arc.kind == "edge":
                w_edge = handles[neighbour].u_nodes[:, other] if handles[neighbour].u_nodes.shape[0] else None
                for j, condition in enumerate(arcs.junction(h.u_nodes[:, column], w_edge, phases[neighbour].arc.sign, limit)):
                    b.subject_to(f"phase{k}.junction{neighbour}" + (f".{j}" if j else ""), condition)
    tf = t_scale * ca.sum1(d)
    b.subject_to("terminal", ca.vertcat(*terminal_expression(mission, previous_end, target, departure, tf)) == 0)
    offset = objective_offset(mission, departure)  # the departure offset, for the earliest arrival
    b.minimize(ca.sum1(d) if offset is None else ca.sum1(d) + offset / t_scale)
    b.output("durations", t_scale * d)
    b.output("tf", tf)  # read by solved_mission (a dated mission's arrival date)


def solve_phases(mission, sail: Sail, phases: list, guess: Trajectory, options: Mapping) -> PhaseResult:
    """One multi-phase solve: durations free, the control of each phase its arc's law.

    Parameters
    ----------
    mission, sail
        The problem.
    phases : list of Phase
        The arcs and their meshes; the arcs' times place the guess.
    guess : Trajectory
        The trajectory to start from.
    options : mapping
        IPOPT options.

    Returns
    -------
    PhaseResult
    """
    starts = np.array([p.arc.start_days for p in phases]) / TU_DAYS
    durations = np.array([p.arc.end_days - p.arc.start_days for p in phases]) / TU_DAYS
    t_scale = float(durations.sum())
    problem = core.problem(_phases_key(mission, sail, phases), lambda b: _define_phases(b, mission, sail, phases))
    arcs = arcs_for(state_model_of(mission), sail)
    limit = arcs.limit(sail)
    parameters = {
        "t_scale": t_scale,
        **initial_state_parameters(mission),
        "target": mission.target_vector(),
        "radius_floor": mission.radius_floor_au,
        "model": np.append(sail.direct_parameters(), limit),
        **{f"phase{k}.mesh": p.mesh for k, p in enumerate(phases)},
    }

    def initial(problem):
        values = {"durations": np.maximum(durations / t_scale, 1e-6), **initial_state_values(mission, guess.x[:, 0])}
        for k, phase in enumerate(phases):
            t0, dur = starts[k], durations[k]

            def x_guess(s, t0=t0, dur=dur):
                return guess.at(t0 + s * dur)[0]

            def w_guess(s, t0=t0, dur=dur, arc=phase.arc):
                return arcs.w_of(arc.kind, guess.at(t0 + s * dur)[1], limit, guess=True)

            values.update(problem.phase_initial(f"phase{k}", phase.mesh, x_guess, w_guess))
        return values

    run = problem.solve(parameters, initial, options)
    d_val = np.atleast_1d(run.output("durations"))
    t_parts, x_parts, u_parts, node_parts, phase_parts, multipliers = [], [], [], [], [], []
    t0 = 0.0
    for k, phase in enumerate(phases):
        samples = run.phase_samples(f"phase{k}", phase.mesh)
        t_parts.append(t0 + samples.s * d_val[k])
        x_parts.append(samples.x)
        w = samples.u if samples.u.shape[0] else np.zeros((0, samples.s.size))
        u_parts.append(arcs.numeric(phase.arc.kind, phase.arc.sign, w, limit))
        node_parts.append(samples.is_node)
        phase_parts.append(np.full(samples.s.size, k))
        multipliers.append(run.phase_defect_multipliers(f"phase{k}"))
        t0 += d_val[k]
    ends = np.cumsum(d_val) * TU_DAYS
    arcs = tuple(Arc(p.arc.kind, p.arc.sign, float(e - dd * TU_DAYS), float(e)) for p, e, dd in zip(phases, ends, d_val))
    return PhaseResult(
        ok=run.converged,
        message=run.message,
        iterations=run.iterations,
        solve_time_s=run.solve_time_s,
        t=np.concatenate(t_parts),
        x=np.hstack(x_parts),
        u=np.hstack(u_parts),
        is_node=np.concatenate(node_parts),
        phase=np.concatenate(phase_parts),
        durations=d_val,
        multipliers=multipliers,
        meshes=[p.mesh for p in phases],
        arcs=arcs,
        mission=solved_mission(mission, run) if run.converged else None,
    )
