"""Switching-structure and mesh refinement of a direct solution.

Collocation converges only at first order across a thrust switch (docs/method.md, section 7): on one
mesh the switch falls inside an interval, and the flight time agrees with the indirect one to
about 1e-5 and no better. Refinement removes that limit in three steps, repeated until nothing
changes:

1. **Structure.** The direct solution's control samples are split into arcs, each on one branch
   of the optimal control law of Mengali et al. 2008, Eqs. (26)-(28): coasting (tau = 0), thrust
   at a cone edge (alpha = +-alpha_max) or thrust with free steering (|alpha| < alpha_max).
2. **Multi-phase solve.** Every arc becomes a phase of one Opti problem with its own
   Hermite-Simpson mesh and a free duration; on it the control is the arc's branch of the law:
   u = 0, u = (cos alpha_max, +-sin alpha_max), or u = (cos alpha, sin alpha) with
   |alpha| <= alpha_max a decision variable. The switches are now phase boundaries, located
   to the accuracy of the smooth arcs.
3. **Checks.** A phase whose duration collapses is removed. The costates estimated from the
   phases' defect multipliers (normalised to H = 1, as :func:`esail_ocp.indirect.costates_from_direct`)
   give the branch the law selects at every interval midpoint; where it disagrees with the phase
   over two or more consecutive midpoints, the phase is split there. When the structure is
   stable, each interval is re-integrated from its start node (DOP853) and intervals whose local
   error exceeds the tolerance are subdivided.

The result is a :class:`RefinedSolution`, a :class:`~esail_ocp.solution.Solution` whose samples
run phase by phase (a phase boundary appears twice, so the control jump shows) and which carries
the arcs, switch times, the history of the refinement, and the re-simulation of its own control.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Mapping

import casadi as ca
import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from esail_ocp import _validate
from esail_ocp.constants import TU_DAYS
from esail_ocp.direct import core
from esail_ocp.direct.arcs import arcs_for, law_branch
from esail_ocp.direct.departure import (
    departure_expression,
    initial_state_parameters,
    initial_state_values,
    objective_offset,
    solved_mission,
    terminal_expression,
)
from esail_ocp.direct.tuning import tuning_for
from esail_ocp.missions import Guess
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import PLANAR_POLAR
from esail_ocp.models.state_model import require_same_state, state_model_of
from esail_ocp.solution import Solution, sail_inertial_rate
from esail_ocp.transcriptions import HermiteSimpson

#: Default tolerance on the local (per-interval) error, canonical units: the largest state
#: component mismatch of one interval re-integrated from its start node.
DEFAULT_TOLERANCE = 1e-9
#: Tolerances accepted. Below 1e-11 the NLP's own convergence tolerance (IPOPT tol = 1e-10)
#: dominates the measured local errors, and refining the mesh further stops helping.
TOLERANCE_RANGE = (1e-11, 1e-3)
#: Structure and mesh iterations before giving up.
MAX_ITERATIONS = 25
#: IPOPT settings of the multi-phase solves (the caller's options win). Every solve starts next
#: to its optimum; with the default monotone barrier update, IPOPT's first large barrier
#: parameter can throw it into another local optimum (seen at r_f = 3.3 AU, a0 = 0.5 mm/s^2,
#: 30 deg: two arcs collapsed and the flight time went from 1799 to 1827 days). The adaptive
#: update stays, and needs about half the iterations. A solve that needs more than max_iter has
#: lost its way.
REFINE_IPOPT_OPTIONS = {"mu_strategy": "adaptive", "max_iter": 1000}
#: Fewest intervals on a phase.
MIN_PHASE_INTERVALS = 4
#: At most this many pieces per interval in one mesh-refinement step, and this many intervals
#: in all (the NLP grows linearly with it).
MAX_SPLIT = 8
MAX_INTERVALS = 6000
#: A phase shorter than this fraction of the flight time has collapsed and is removed.
COLLAPSE_FRACTION = 1e-7
#: A run of fewer samples than this in the direct solution (one interval and its midpoint) is the
#: smearing of a switch across an interval, not an arc.
MIN_RUN_SAMPLES = 3
#: A structure is solved at most this many times in one refinement (a second time with the
#: thrust direction of the costate estimates, after an arc collapsed); then the cycle is broken.
MAX_STRUCTURE_VISITS = 2
#: Consecutive interval midpoints on which the law must disagree with a phase to split it.
MIN_DISAGREEING_MIDPOINTS = 2


@dataclass(frozen=True)
class Arc:
    """One arc of the switching structure.

    Attributes
    ----------
    kind : str
        ``"coast"`` (tau = 0), ``"edge"`` (on the cone's edge, full thrust) or ``"free"``
        (inside the cone, full thrust).
    sign : int
        +1 or -1 for a planar ``"edge"`` arc (alpha = sign * alpha_max: which edge of the
        cone); 0 otherwise, and on a 3D edge arc (the edge is a circle, steered by an angle).
    start_days, end_days : float
        Where the arc begins and ends, in days from departure.
    """

    kind: str
    sign: int = 0
    start_days: float = math.nan
    end_days: float = math.nan

    @property
    def label(self) -> str:
        """``"coast"``, ``"edge +"``, ``"edge -"`` (planar), ``"edge"`` (3D) or ``"free"``."""
        if self.kind != "edge" or self.sign == 0:
            return self.kind
        return f"edge {'+' if self.sign > 0 else '-'}"

    @property
    def thrust(self) -> bool:
        return self.kind != "coast"

    def same_branch(self, other: "Arc") -> bool:
        return self.kind == other.kind and self.sign == other.sign

    def to_dict(self) -> dict:
        return {"kind": self.label, "start_days": self.start_days, "end_days": self.end_days}


@dataclass(frozen=True)
class RefinementStep:
    """One multi-phase solve of the refinement.

    Attributes
    ----------
    structure : str
        The arcs solved, e.g. ``"free | coast | edge +"``.
    intervals : int
        Mesh intervals over all phases.
    message : str
        IPOPT's return status.
    iterations : int
        IPOPT iterations.
    tf_days : float or None
        Flight time found (None if IPOPT failed).
    max_local_error : float or None
        Largest per-interval re-integration error (canonical), when it was measured.
    action : str
        What the step led to: a structure change, a mesh refinement, or "converged".
    """

    structure: str
    intervals: int
    message: str
    iterations: int
    tf_days: float | None
    max_local_error: float | None
    action: str

    def to_dict(self) -> dict:
        return {
            "structure": self.structure,
            "intervals": self.intervals,
            "message": self.message,
            "iterations": self.iterations,
            "tf_days": self.tf_days,
            "max_local_error": self.max_local_error,
            "action": self.action,
        }


@dataclass(frozen=True)
class RefinedSolution(Solution):
    """A direct solution refined to its switching structure and a tolerance.

    Besides the fields of :class:`~esail_ocp.solution.Solution` (``t``, ``x``, ``u`` run phase by
    phase; a phase boundary appears twice):

    Attributes
    ----------
    arcs : tuple of Arc
        The switching structure, with the arcs' times.
    switch_times_days : tuple of float
        Thrust on/off times (boundaries between coast and thrust arcs).
    phase : ndarray (m,) of int
        Index of the arc of every sample.
    tolerance : float
        Requested local-error tolerance (canonical).
    max_local_error : float or None
        Largest per-interval re-integration error of the returned mesh (canonical).
    steps : tuple of RefinementStep
        Every multi-phase solve, in order.
    plain : Solution or None
        The direct solution the refinement started from (None for :func:`continue_refined`).

    Examples
    --------
    Refined to its switching structure: one coast arc, so two switches (Mengali et al. 2008,
    Fig. 9):

    >>> from esail_ocp import RefinedSolution, Rendezvous, Sail, solve
    >>> refined = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0), refine=True)
    >>> isinstance(refined, RefinedSolution), refined.status
    (True, 'optimal')
    >>> len(refined.switch_times_days)
    2
    """

    arcs: tuple = ()
    switch_times_days: tuple = ()
    phase: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int), repr=False)
    tolerance: float = DEFAULT_TOLERANCE
    max_local_error: float | None = None
    steps: tuple = ()
    plain: Solution | None = field(default=None, repr=False)

    @property
    def junction_times_days(self) -> tuple:
        """Every boundary between arcs: (t_days, "from -> to")."""
        return tuple((a.end_days, f"{a.label} -> {b.label}") for a, b in zip(self.arcs[:-1], self.arcs[1:]))

    def control_segments(self) -> list:
        """Per phase: (t_start, t_end, u(t)) with the phase's control law (canonical times)."""
        segments = []
        for k, arc in enumerate(self.arcs):
            sel = np.flatnonzero(self.phase == k)
            t, u = self.t[sel], self.u[:, sel]
            arcs = arcs_for(state_model_of(self.mission), self.sail)
            segments.append((float(t[0]), float(t[-1]), _phase_control(arcs, arc, t, u, arcs.limit(self.sail))))
        return segments

    def as_guess(self):
        """This trajectory as an initial guess; the first sample of each phase boundary pair is dropped."""
        keep = np.concatenate([[True], np.diff(self.t) > 0])
        base = replace(self, t=self.t[keep], x=self.x[:, keep], u=self.u[:, keep])
        return Solution.as_guess(base)

    def _sail_rate(self) -> np.ndarray:
        """d(theta + alpha)/dt, differentiated phase by phase (never across a control jump)."""
        rate = np.full(self.t.size, np.nan)
        alpha = self.alpha
        theta = state_model_of(self.mission).polar_angle(self.x)
        for k in range(len(self.arcs)):
            sel = np.flatnonzero(self.phase == k)
            if sel.size > 1 and self.t[sel[-1]] > self.t[sel[0]]:
                rate[sel] = sail_inertial_rate(self.t[sel], theta[sel], alpha[sel])
        return rate

    def to_dataframe(self, allow_failed: bool = False) -> pd.DataFrame:
        """Time histories, as :meth:`Solution.to_dataframe`, with a ``phase`` column."""
        df = super().to_dataframe(allow_failed=allow_failed)
        df["phase"] = self.phase
        return df

    def refinement_dict(self) -> dict:
        """JSON-ready summary of the refinement (the ``refinement`` object of the CLI's JSON)."""
        return {
            "status": self.status,
            "message": self.message,
            "hint": self.hint,
            "tf_days": self.tf_days,
            "switch_times_days": list(self.switch_times_days),
            "coast_arcs_days": [list(arc) for arc in self.coast_arcs_days],
            "arcs": [arc.to_dict() for arc in self.arcs] if self.success else [],
            "tolerance": self.tolerance,
            "max_local_error": self.max_local_error,
            "nodes": self.nodes,
            "plain_tf_days": None if self.plain is None else self.plain.tf_days,
            "verification": None if self.verification is None else self.verification.to_dict(),
            "steps": [step.to_dict() for step in self.steps],
            "solve_time_s": self.solve_time_s,
        }

    def to_dict(self) -> dict:
        """JSON-ready summary: :meth:`Solution.to_dict` plus ``refinement``."""
        return {**super().to_dict(), "refinement": self.refinement_dict()}


# ----------------------------------------------------------------------------------------------
# Structure detection


def _require_esail(sail, mission=None) -> None:
    """The arcs (coast, cone edge, free steering) are the E-sail's control law, Eqs. (26)-(28),
    in the plane or in 3D (:mod:`esail_ocp.direct.arcs`)."""
    if not sail.refinable:
        raise ValueError(
            f"sail.propulsion = {sail.propulsion!r} is out of range for refine: the switching-structure "
            "refinement knows the E-sail's control laws only (propulsion 'esail' or 'esail-huo')"
        )
    if mission is not None:
        arcs_for(state_model_of(mission), sail)


def detect_structure(solution: Solution) -> tuple:
    """The arcs of a direct solution, from its control samples.

    Runs of fewer than :data:`MIN_RUN_SAMPLES` samples (a switch smeared across one interval)
    are absorbed by their neighbours; each boundary is placed half-way between the last sample
    of one arc and the first of the next.

    Parameters
    ----------
    solution : Solution
        A successful direct solution.

    Returns
    -------
    tuple of Arc
    """
    if not solution.success:
        raise ValueError(
            f"solution.status = {solution.status!r} ({solution.message}) is out of range: must be 'optimal' to refine"
        )
    arcs = arcs_for(state_model_of(solution.mission), solution.sail)
    branches = arcs.branches(solution.u, arcs.limit(solution.sail))
    runs = []  # [branch, first sample, last sample]
    for k, b in enumerate(branches):
        if runs and runs[-1][0] == b:
            runs[-1][2] = k
        else:
            runs.append([b, k, k])
    # Absorb short runs, shortest first, into their neighbours.
    while len(runs) > 1:
        lengths = [r[2] - r[1] + 1 for r in runs]
        k = int(np.argmin(lengths))
        if lengths[k] >= MIN_RUN_SAMPLES:
            break
        if k == 0:
            runs[1][1] = runs[0][1]
            del runs[0]
        elif k == len(runs) - 1:
            runs[-2][2] = runs[-1][2]
            del runs[-1]
        else:
            middle = (runs[k][1] + runs[k][2]) // 2
            runs[k - 1][2], runs[k + 1][1] = middle, middle + 1
            del runs[k]
        # neighbours of one branch merge
        merged = [runs[0]]
        for r in runs[1:]:
            if r[0] == merged[-1][0]:
                merged[-1][2] = r[2]
            else:
                merged.append(r)
        runs = merged
    t_days = solution.t_days
    arcs = []
    for j, ((kind, sign), first, last) in enumerate(runs):
        start = t_days[0] if j == 0 else 0.5 * (t_days[runs[j - 1][2]] + t_days[first])
        end = t_days[-1] if j == len(runs) - 1 else 0.5 * (t_days[last] + t_days[runs[j + 1][1]])
        arcs.append(Arc(kind, sign, float(start), float(end)))
    return tuple(arcs)


def _agrees(arc: Arc, branch: tuple) -> bool:
    return (arc.kind, arc.sign) == branch


# ----------------------------------------------------------------------------------------------
# The multi-phase problem


@dataclass
class _Phase:
    arc: Arc
    mesh: np.ndarray  # normalised node times on the phase, 0 ... 1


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


def _phase_control(arcs, arc: Arc, t: np.ndarray, u: np.ndarray, limit: float):
    """u(t) on one phase as its transcription represents it: the arc's variables w quadratic per
    interval (constant where it has none)."""
    w = arcs.w_of(arc.kind, u, limit)

    def control(tq):
        tq = np.asarray(tq, dtype=float)
        if w.shape[0] == 0:
            fixed = arcs.numeric(arc.kind, arc.sign, np.zeros((0, 1)), limit)[:, 0]
            return np.multiply.outer(fixed, np.ones_like(tq))
        wq = HermiteSimpson.interpolate_controls(t, w, tq)
        if wq.ndim == 1:
            return arcs.numeric(arc.kind, arc.sign, wq[:, None], limit)[:, 0]
        return arcs.numeric(arc.kind, arc.sign, wq, limit)

    return control


class _Trajectory:
    """State and control of a previous solution at any canonical time (the guess of the next solve)."""

    def __init__(self, t: np.ndarray, x: np.ndarray, u: np.ndarray) -> None:
        keep = np.concatenate([np.diff(t) > 0, [True]])  # the later sample of a boundary pair
        self.t, self.x, self.u = t[keep], x[:, keep], u[:, keep]

    def at(self, tq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = np.vstack([np.interp(tq, self.t, row) for row in self.x])
        u = np.vstack([np.interp(tq, self.t, row) for row in self.u])
        return x, u


@dataclass
class _PhaseResult:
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
    multipliers: list  # per phase (n_states, n_p)
    meshes: list
    arcs: tuple
    mission: object = None  # the mission as solved (a dated mission's dates: direct.departure.solved_mission)


def _phases_key(mission, sail: Sail, phases: list) -> str:
    """Everything a multi-phase problem bakes in: the arcs' kinds and signs and mesh sizes."""
    arcs = ", ".join(f"{p.arc.kind}{p.arc.sign:+g}:{p.mesh.size - 1}" for p in phases)
    state_key = state_model_of(mission).shape_key()
    mission_key = mission.shape_key() if hasattr(mission, "shape_key") else ""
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


def _solve_phases(mission, sail: Sail, phases: list, guess: _Trajectory, options: Mapping) -> _PhaseResult:
    """One multi-phase solve: durations free, the control of each phase its arc's law."""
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
    return _PhaseResult(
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


# ----------------------------------------------------------------------------------------------
# Checks: collapsed phases, the control law, the local error


def _primers(result: _PhaseResult, sail: Sail, state) -> list:
    """Per phase: (midpoint times, primer vectors (n_controls, n_p)) of the costates normalised to H = 1
    over the whole flight."""
    raw_h, per_phase = [], []
    for k in range(len(result.arcs)):
        sel = np.flatnonzero(result.phase == k)
        mid = sel[~result.is_node[sel]]
        f_mid = state.dynamics(result.x[:, mid], result.u[:, mid], sail.acceleration)
        raw = result.multipliers[k]
        raw_h.append(np.sum(raw * f_mid, axis=0))
        per_phase.append((result.t[mid], result.x[:, mid], raw))
    h_median = float(np.median(np.concatenate(raw_h)))
    if not math.isfinite(h_median) or h_median == 0.0:
        return []
    return [(t, np.asarray(state.primer(x, raw / h_median), dtype=float)) for t, x, raw in per_phase]


def _departs_on_its_body_orbit(mission) -> bool:
    """Whether a coast at the departure is a later departure date (:func:`_restructure`): a dated
    mission with its date free, no excess speed (a coast then follows the body's own orbit), and
    a date not on its window's end (where a later date is not allowed and a coast may be optimal)."""
    return mission.ends().coast_is_a_later_departure()


def _restructure(
    result: _PhaseResult, sail: Sail, guess: "_Trajectory", state, leading_coast: bool = True
) -> tuple[list, str, "_Trajectory"]:
    """New phases if the structure must change, a description, and the guess to start them from.

    ``leading_coast=False``: no coast is split off at the departure. A mission whose departure
    date is free (between bodies, without excess speed) departs from a body on the orbit a coast
    would follow, so a coast there is a later date, a direction in which the multi-phase problem
    is singular (:func:`_departs_on_its_body_orbit`; docs/method.md, section 22).

    Returns ([], "", guess) when the structure is stable.
    """
    arcs = list(result.arcs)
    tf_days = float(result.durations.sum()) * TU_DAYS
    # 1. collapsed phases
    alive = [a for a in arcs if a.end_days - a.start_days > COLLAPSE_FRACTION * tf_days]
    if len(alive) < len(arcs):
        removed = [a.label for a in arcs if a not in alive]
        return _merge(alive, result), f"removed collapsed arc(s) {', '.join(removed)}", guess
    # 2. the control law from the costate estimates
    primers = _primers(result, sail, state)
    arcs_of = arcs_for(state, sail)
    if not primers:
        return [], "", guess
    new_arcs, changes, primer = [], [], []
    for arc, (t_mid, p_v) in zip(arcs, primers):
        branches = [law_branch(arcs_of, p_v[:, j], arcs_of.limit(sail)) for j in range(p_v.shape[1])]
        pieces = _split_by_law(arc, t_mid * TU_DAYS, branches)
        if not leading_coast and not new_arcs and len(pieces) > 1 and pieces[0].kind == "coast":
            pieces = [arc]  # a coast at the departure: a later date (docstring)
        if len(pieces) > 1:
            changes.append(
                f"split {arc.label} [{arc.start_days:.3f}, {arc.end_days:.3f}] d into {' | '.join(p.label for p in pieces)}"
            )
            primer.append((t_mid, p_v))
        new_arcs.extend(pieces)
    if not changes:
        return [], "", guess
    return _merge(new_arcs, result), "; ".join(changes), _steer_by_primer(guess, new_arcs, primer, arcs_of)


def _steer_by_primer(guess: "_Trajectory", arcs: list, primer: list, arcs_of) -> "_Trajectory":
    """The guess with its thrust direction on new free arcs set to the estimated primer vector.

    A free arc split off a cone-edge arc would otherwise start at the edge, where the free
    phase can collapse onto a degenerate stationary point (a zero-length arc changes nothing at
    first order); Eq. (26) with the costate estimate starts it near the optimum instead (the
    phase's guess moves it inside the cone, :meth:`esail_ocp.direct.arcs.PlanarArcs.w_of`).
    """
    if not primer:
        return guess
    t_mid = np.concatenate([p[0] for p in primer])
    p_v = np.hstack([p[1] for p in primer])
    order = np.argsort(t_mid)
    t_mid, p_v = t_mid[order], p_v[:, order]
    u = guess.u.copy()
    for arc in arcs:
        if arc.kind != "free":
            continue
        inside = (guess.t * TU_DAYS >= arc.start_days) & (guess.t * TU_DAYS <= arc.end_days)
        if not np.any(inside) or t_mid.size < 2:
            continue
        p = np.vstack([np.interp(guess.t[inside], t_mid, row) for row in p_v])
        u[:, inside] = arcs_of.steer(p)
    return _Trajectory(guess.t, guess.x, u)


def _split_by_law(arc: Arc, t_days: np.ndarray, branches: list) -> list:
    """Split ``arc`` where the law disagrees with it over enough consecutive midpoints."""
    pieces, k, n = [], 0, len(branches)
    current_start = arc.start_days
    while k < n:
        if _agrees(arc, branches[k]):
            k += 1
            continue
        j = k
        while j + 1 < n and branches[j + 1] == branches[k]:
            j += 1
        if j - k + 1 >= MIN_DISAGREEING_MIDPOINTS or (k == 0 and j == n - 1):
            kind, sign = branches[k]
            a = arc.start_days if k == 0 else 0.5 * (t_days[k - 1] + t_days[k])
            b = arc.end_days if j == n - 1 else 0.5 * (t_days[j] + t_days[j + 1])
            if a > current_start:
                pieces.append(Arc(arc.kind, arc.sign, current_start, a))
            pieces.append(Arc(kind, sign, a, b))
            current_start = b
        k = j + 1
    if current_start < arc.end_days:
        pieces.append(Arc(arc.kind, arc.sign, current_start, arc.end_days))
    return pieces


def _merge(arcs: list, result: _PhaseResult) -> list:
    """Phases for ``arcs``, neighbours on one branch merged; meshes proportional to the old density."""
    merged = []
    for arc in arcs:
        if merged and merged[-1].same_branch(arc):
            merged[-1] = Arc(arc.kind, arc.sign, merged[-1].start_days, arc.end_days)
        else:
            merged.append(arc)
    # close gaps left by removed phases: each arc ends where the next begins
    tf_days = float(result.durations.sum()) * TU_DAYS
    fixed = []
    for k, arc in enumerate(merged):
        start = 0.0 if k == 0 else fixed[-1].end_days
        end = tf_days if k == len(merged) - 1 else 0.5 * (arc.end_days + merged[k + 1].start_days)
        fixed.append(Arc(arc.kind, arc.sign, start, end))
    density = sum(m.size - 1 for m in result.meshes) / tf_days  # intervals per day
    return [_Phase(a, _uniform_mesh(a, density)) for a in fixed]


def _uniform_mesh(arc: Arc, intervals_per_day: float) -> np.ndarray:
    n = max(MIN_PHASE_INTERVALS, int(math.ceil((arc.end_days - arc.start_days) * intervals_per_day)))
    return np.linspace(0.0, 1.0, n + 1)


def local_errors(result: _PhaseResult, sail: Sail, rtol: float = 1e-12, atol: float = 1e-13, state=None) -> list:
    """Per phase: the error of every interval, re-integrated from its start node.

    All intervals of a phase are integrated at once as one ODE in the normalised time of an
    interval (DOP853), each under the phase's control as the transcription represents it.
    Returns a list of arrays (n_p,): max over the state components of |x_int(t_k+1) - x_k+1|.
    ``state`` is the state model (planar polar by default).
    """
    state = PLANAR_POLAR if state is None else state
    n_x = state.n_states
    errors = []
    for k, arc in enumerate(result.arcs):
        sel = np.flatnonzero(result.phase == k)
        t, x, u = result.t[sel], result.x[:, sel], result.u[:, sel]
        nodes = result.is_node[sel]
        t_nodes, x_nodes = t[nodes], x[:, nodes]
        h = np.diff(t_nodes)
        n = h.size
        if n == 0 or not np.all(h > 0):
            errors.append(np.zeros(max(n, 0)))
            continue
        arcs = arcs_for(state, sail)
        control = _phase_control(arcs, arc, t, u, arcs.limit(sail))

        def rhs(sigma, y, t0=t_nodes[:-1], h=h, n=n, control=control):
            xs = y.reshape(n_x, n)
            return (state.dynamics(xs, control(t0 + sigma * h), sail.acceleration) * h).ravel()

        out = solve_ivp(rhs, (0.0, 1.0), x_nodes[:, :-1].ravel(), method="DOP853", rtol=rtol, atol=atol)
        if not out.success:
            errors.append(np.full(n, np.inf))
            continue
        x_end = out.y[:, -1].reshape(n_x, n)
        errors.append(np.max(np.abs(x_end - x_nodes[:, 1:]), axis=0))
    return errors


def _labels(phases: list) -> tuple:
    return tuple(p.arc.label for p in phases)


def _refine_mesh(result: _PhaseResult, errors: list, tolerance: float, stalled: bool = False) -> list:
    """Phases with every interval whose error exceeds ``tolerance`` subdivided.

    Hermite-Simpson's local error is O(h^5) on a smooth arc, so an interval with error e is cut
    into ceil((e / tolerance)^(1/4)) pieces: a margin over the 1/5 power that would just meet
    the tolerance. When the last refinement did not halve the largest error (``stalled``), the
    error is not O(h^5) there and every interval above tolerance is cut into MAX_SPLIT pieces.
    """
    phases = []
    for arc, mesh, err in zip(result.arcs, result.meshes, errors):
        cut = MAX_SPLIT if stalled else np.clip(np.ceil((err / tolerance) ** 0.25), 2, MAX_SPLIT)
        pieces = np.where(err > tolerance, cut, 1).astype(int)
        new_mesh = [0.0]
        for k, m in enumerate(pieces):
            new_mesh.extend(np.linspace(mesh[k], mesh[k + 1], m + 1)[1:])
        new_mesh[-1] = 1.0
        phases.append(_Phase(arc, np.asarray(new_mesh)))
    return phases


# ----------------------------------------------------------------------------------------------
# The driver


def refine(
    solution: Solution,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    max_iterations: int = MAX_ITERATIONS,
    ipopt_options: Mapping | None = None,
) -> RefinedSolution:
    """Refine a direct solution to its switching structure and a local-error tolerance.

    Parameters
    ----------
    solution : Solution
        A successful direct solution (:func:`esail_ocp.solve`); its mission and sail are re-solved.
    tolerance : float
        Largest per-interval error accepted, canonical units (AU, AU/TU, rad), in [1e-11, 1e-3]:
        each interval re-integrated from its start node under the phase's control must land
        within ``tolerance`` of the next node.
    max_iterations : int
        Multi-phase solves before giving up (>= 1).
    ipopt_options : mapping, optional
        IPOPT options overriding the direct solver's defaults.

    Returns
    -------
    RefinedSolution
        ``status == "optimal"`` when the structure is stable (no collapsed phase, the control law
        of the costate estimates agrees with every phase) and every interval meets ``tolerance``;
        otherwise ``status == "failed"`` with the reason in ``message`` / ``hint`` and the last
        multi-phase iterate, and ``steps`` lists every solve made.
    """
    if not isinstance(solution, Solution):
        raise ValueError(f"solution = {type(solution).__name__} is not supported: must be a direct Solution")
    if not solution.success:
        raise ValueError(
            f"solution.status = {solution.status!r} ({solution.message}) is out of range: must be 'optimal' to refine"
        )
    _require_esail(solution.sail, solution.mission)
    arcs = detect_structure(solution)
    density = (solution.nodes - 1) / solution.tf_days
    phases = [_Phase(a, _uniform_mesh(a, density)) for a in arcs]
    guess = _Trajectory(solution.t, solution.x, solution.u)
    return _refine(solution.mission, solution.sail, phases, guess, solution, tolerance, max_iterations, ipopt_options)


def continue_refined(
    previous: RefinedSolution,
    mission,
    sail: Sail | None = None,
    *,
    guess=None,
    tolerance: float | None = None,
    max_iterations: int = MAX_ITERATIONS,
    ipopt_options: Mapping | None = None,
) -> RefinedSolution:
    """Continuation: solve a neighbouring problem with a refined solution's switching structure.

    The multi-phase problem starts from ``previous``'s arcs (their durations scaled to the
    guess's flight time) and mesh density, then is refined as by :func:`refine`. Because the
    structure is imposed, the continuation stays on the family of ``previous`` (e.g. a number of
    revolutions) where a plain solve of the new problem may land on another one.

    Parameters
    ----------
    previous : RefinedSolution
        A successful refinement of the neighbouring problem.
    mission, sail
        The new problem (``sail`` defaults to ``previous.sail``).
    guess : Guess, optional
        Trajectory to start from (e.g. ``previous`` mapped onto the new boundary conditions);
        by default ``previous``'s own.
    tolerance : float, optional
        Default ``previous.tolerance``.

    Returns
    -------
    RefinedSolution
        With ``plain = None``: no single-phase solve was made.
    """
    if not isinstance(previous, RefinedSolution) or not previous.success:
        raise ValueError(f"previous = {type(previous).__name__} is out of range: must be a successful RefinedSolution")
    if not (callable(getattr(mission, "initial_state", None)) and callable(getattr(mission, "terminal_constraints", None))):
        raise ValueError(
            f"mission = {mission!r} is out of range: must be a mission with initial_state() and terminal_constraints()"
        )
    if sail is not None and not getattr(sail, "refinable", False):
        raise ValueError(f"sail = {sail!r} is out of range: must be a propulsion model the refinement knows (a Sail) or None")
    if guess is not None and not isinstance(guess, Guess):
        raise ValueError(f"guess = {type(guess).__name__} is out of range: must be a Guess or None")
    sail = previous.sail if sail is None else sail

    def limited(s) -> bool:
        return getattr(s, "pitch_max", None) is not None

    if sail.propulsion != previous.sail.propulsion or limited(sail) != limited(previous.sail):
        # the arcs' kinds mean other controls under another model, and a pitch limit's edge
        # exists only with one (esail_ocp.direct.arcs); the limit's value is a parameter
        raise ValueError(
            f"sail = {sail!r} is out of range: must be of the previous solution's propulsion model "
            f"({previous.sail.propulsion!r}, {'with' if limited(previous.sail) else 'without'} a pitch limit) to continue its arcs"
        )
    _require_esail(sail, mission)
    require_same_state(previous.mission, mission, "previous")
    guess = previous.as_guess() if guess is None else guess
    scale = guess.tf * TU_DAYS / previous.tf_days
    density = (previous.nodes - len(previous.arcs)) / previous.tf_days  # intervals per day
    phases = []
    for arc in previous.arcs:
        scaled = Arc(arc.kind, arc.sign, arc.start_days * scale, arc.end_days * scale)
        phases.append(_Phase(scaled, _uniform_mesh(arc, density)))
    aligned = getattr(state_model_of(mission), "aligned", None)
    x = guess.x if aligned is None else aligned(guess.x, mission.initial_state())  # x(0)'s branch of theta
    trajectory = _Trajectory(guess.s * guess.tf, x, guess.u)
    tolerance = previous.tolerance if tolerance is None else tolerance
    return _refine(mission, sail, phases, trajectory, None, tolerance, max_iterations, ipopt_options, method=previous.method)


def _refine(mission, sail, phases, guess, plain, tolerance, max_iterations, ipopt_options, method=None) -> RefinedSolution:
    """The refinement loop: solve the phases, check the structure, refine the mesh, repeat."""
    from esail_ocp.direct.core import IPOPT_DEFAULTS
    from esail_ocp.verification.resimulation import resimulate

    tolerance = _validate.in_range("tolerance", tolerance, *TOLERANCE_RANGE)
    max_iterations = _validate.integer_at_least("max_iterations", max_iterations, 1)
    options = {**IPOPT_DEFAULTS, **REFINE_IPOPT_OPTIONS, **tuning_for(mission).ipopt_options, **dict(ipopt_options or {})}
    t_start = time.perf_counter()
    steps, result, errors, reason = [], None, None, ""
    visited = [_labels(phases)]
    previous_worst = math.inf
    for _ in range(max_iterations):
        structure = " | ".join(p.arc.label for p in phases)
        intervals = sum(p.mesh.size - 1 for p in phases)
        result = _solve_phases(mission, sail, phases, guess, options)
        tf_days = float(result.durations.sum()) * TU_DAYS if result.ok else None
        if not result.ok:
            steps.append(RefinementStep(structure, intervals, result.message, result.iterations, None, None, "IPOPT failed"))
            reason = f"the multi-phase solve of structure {structure} on {intervals} intervals stopped with {result.message}"
            break
        guess = _Trajectory(result.t, result.x, result.u)
        leading_coast = not _departs_on_its_body_orbit(mission)
        new_phases, change, new_guess = _restructure(result, sail, guess, state_model_of(mission), leading_coast)
        # A structure met twice already would cycle: an arc far shorter than the mesh resolves
        # is split off by the law check and collapses again. The current structure is kept then.
        if new_phases and visited.count(_labels(new_phases)) < MAX_STRUCTURE_VISITS:
            visited.append(_labels(new_phases))
            steps.append(RefinementStep(structure, intervals, result.message, result.iterations, tf_days, None, change))
            phases, guess = new_phases, new_guess
            continue
        errors = local_errors(result, sail, state=state_model_of(mission))
        worst = float(max(np.max(e) if e.size else 0.0 for e in errors))
        if worst <= tolerance:
            steps.append(RefinementStep(structure, intervals, result.message, result.iterations, tf_days, worst, "converged"))
            break
        # An error that refinement barely reduced sits at a kink inside an interval (an arc the
        # structure does not resolve): cut such intervals as finely as allowed.
        stalled = worst > 0.5 * previous_worst
        previous_worst = worst
        phases = _refine_mesh(result, errors, tolerance, stalled)
        new_intervals = sum(p.mesh.size - 1 for p in phases)
        steps.append(
            RefinementStep(
                structure,
                intervals,
                result.message,
                result.iterations,
                tf_days,
                worst,
                f"mesh refined to {new_intervals} intervals",
            )
        )
        if new_intervals > MAX_INTERVALS:
            reason = f"the mesh would need {new_intervals} intervals, more than MAX_INTERVALS = {MAX_INTERVALS}"
            break
    else:
        reason = f"no stable structure and mesh within max_iterations = {max_iterations}"
    converged = bool(steps) and steps[-1].action == "converged"
    elapsed = time.perf_counter() - t_start
    return _package(
        mission, sail, method or plain.method, plain, result, errors, steps, converged, reason, tolerance, elapsed, resimulate
    )


def _package(
    mission, sail, method, plain, result, errors, steps, converged, reason, tolerance, elapsed, resimulate
) -> RefinedSolution:
    arcs = result.arcs
    switches = tuple(a.end_days for a, b in zip(arcs[:-1], arcs[1:]) if a.thrust != b.thrust)
    coasts = tuple((a.start_days, a.end_days) for a in arcs if not a.thrust)
    nodes = int(np.sum(result.is_node))
    worst = None if errors is None else float(max(np.max(e) if e.size else 0.0 for e in errors))
    message = result.message if converged else ("Refinement_Not_Converged" if result.ok else result.message)
    refined = RefinedSolution(
        status="optimal" if converged else "failed",
        message=message,
        hint=""
        if converged
        else f"refinement stopped: {reason}" + ("; the plain solution (.plain) is unaffected" if plain else ""),
        mission=result.mission if result.mission is not None else mission,
        sail=sail,
        method=method,
        nodes=nodes,
        tf_days=float(result.durations.sum()) * TU_DAYS if converged else None,
        iterations=sum(s.iterations for s in steps),
        build_time_s=0.0,
        solve_time_s=elapsed,
        t=result.t,
        x=result.x,
        u=result.u,
        is_node=result.is_node,
        defect_multipliers=np.hstack(result.multipliers),
        coast_arcs_days=coasts if converged else (),
        arcs=arcs,
        switch_times_days=switches if converged else (),
        phase=result.phase,
        tolerance=tolerance,
        max_local_error=worst,
        steps=tuple(steps),
        plain=plain,
    )
    if not converged:
        return refined
    return replace(refined, verification=resimulate(refined))
