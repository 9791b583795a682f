"""Switching-structure and mesh refinement of a direct solution: the driver.

Collocation converges only at first order across a thrust switch (docs/method.md, section 7): on one
mesh the switch falls inside an interval, and the flight time agrees with the indirect one to
about 1e-5 and no better. Refinement removes that limit in three steps, repeated until nothing
changes:

1. **Structure.** The direct solution's control samples are split into arcs, each on one branch
   of the optimal control law of Mengali et al. 2008, Eqs. (26)-(28): coasting (tau = 0), thrust
   at a cone edge (alpha = +-alpha_max) or thrust with free steering (|alpha| < alpha_max)
   (:mod:`esail_ocp.direct.structure`).
2. **Multi-phase solve.** Every arc becomes a phase of one Opti problem with its own
   Hermite-Simpson mesh and a free duration; on it the control is the arc's branch of the law:
   u = 0, u = (cos alpha_max, +-sin alpha_max), or u = (cos alpha, sin alpha) with
   |alpha| <= alpha_max a decision variable. The switches are now phase boundaries, located
   to the accuracy of the smooth arcs (:mod:`esail_ocp.direct.phases`).
3. **Checks.** A phase whose duration collapses is removed. The costates estimated from the
   phases' defect multipliers (normalised to H = 1, as :func:`esail_ocp.indirect.costates_from_direct`)
   give the branch the law selects at every interval midpoint; where it disagrees with the phase
   over two or more consecutive midpoints, the phase is split there (:mod:`esail_ocp.direct.structure`).
   When the structure is stable, each interval is re-integrated from its start node (DOP853) and
   intervals whose local error exceeds the tolerance are subdivided
   (:mod:`esail_ocp.direct.mesh_refinement`).

This module runs that loop (:func:`refine`, and :func:`continue_refined` for a neighbouring
problem). The result is a :class:`~esail_ocp.direct.refined.RefinedSolution`, a
:class:`~esail_ocp.solution.Solution` whose samples run phase by phase (a phase boundary appears
twice, so the control jump shows) and which carries the arcs, switch times, the history of the
refinement, and the re-simulation of its own control.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from esail_ocp import contracts
from esail_ocp.constants import TU_DAYS
from esail_ocp.direct.arcs import arcs_for
from esail_ocp.direct.mesh_refinement import local_errors, refine_mesh, uniform_phase_mesh
from esail_ocp.direct.phases import Phase, PhaseResult, Trajectory, solve_phases
from esail_ocp.direct.refined import Arc, RefinedSolution, RefinementStep
from esail_ocp.direct.structure import departs_on_its_body_orbit, detect_structure, restructure
from esail_ocp.direct.tuning import tuning_for
from esail_ocp.missions import Guess
from esail_ocp.models.esail import Sail
from esail_ocp.models.state_model import require_same_state, state_model_of
from esail_ocp.options import MAX_NODES, RefineOptions
from esail_ocp.solution import Solution

#: IPOPT settings of the multi-phase solves (the caller's options win). Every solve starts next
#: to its optimum; with the default monotone barrier update, IPOPT's first large barrier
#: parameter can throw it into another local optimum (seen at r_f = 3.3 AU, a0 = 0.5 mm/s^2,
#: 30 deg: two arcs collapsed and the flight time went from 1799 to 1827 days). The adaptive
#: update stays, and needs about half the iterations. A solve that needs more than max_iter has
#: lost its way.
REFINE_IPOPT_OPTIONS = {"mu_strategy": "adaptive", "max_iter": 1000}
#: At most this many intervals in all phases: the single-phase mesh's ceiling (MAX_NODES - 1,
#: :data:`esail_ocp.options.MAX_NODES`), as a multi-phase interval costs what a single-phase one
#: does. A mesh that would grow beyond it is not solved; the refinement stops, saying so.
MAX_INTERVALS = MAX_NODES - 1
#: The answer's message when the wall-time budget (``RefineOptions.max_time_s``) ran out.
TIME_BUDGET_MESSAGE = "Refinement_Time_Budget_Exceeded"
_TIME_BUDGET_REASON = "the time budget"
#: A structure is solved at most this many times in one refinement (a second time with the
#: thrust direction of the costate estimates, after an arc collapsed); then the cycle is broken.
MAX_STRUCTURE_VISITS = 2


@dataclass(frozen=True)
class _Run:
    """What one refinement carries from its start to its answer: the problem, the transcription
    named in the answer, the plain solution it started from (None for a continuation) and the options."""

    mission: object
    sail: Sail
    method: str
    plain: Solution | None
    options: RefineOptions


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


def _require_options(options) -> None:
    if options is not None and not isinstance(options, RefineOptions):
        raise ValueError(f"options = {options!r} is out of range: must be a RefineOptions or None")


def refine(solution: Solution, options: RefineOptions | None = None) -> RefinedSolution:
    """Refine a direct solution to its switching structure and a local-error tolerance.

    Parameters
    ----------
    solution : Solution
        A successful direct solution (:func:`esail_ocp.solve`); its mission and sail are re-solved.
    options : RefineOptions, optional
        The local-error tolerance, the multi-phase solves allowed and IPOPT options over the
        refinement's own (default ``RefineOptions()``): each interval re-integrated from its start
        node under the phase's control must land within ``options.tolerance`` of the next node.

    Returns
    -------
    RefinedSolution
        ``status == "optimal"`` when the structure is stable (no collapsed phase, the control law
        of the costate estimates agrees with every phase) and every interval meets the tolerance;
        otherwise ``status == "failed"`` with the reason in ``message`` / ``hint`` and the last
        multi-phase iterate, and ``steps`` lists every solve made.
    """
    if not isinstance(solution, Solution):
        raise ValueError(f"solution = {type(solution).__name__} is not supported: must be a direct Solution")
    if not solution.success:
        raise ValueError(
            f"solution.status = {solution.status!r} ({solution.message}) is out of range: must be 'optimal' to refine"
        )
    _require_options(options)
    _require_esail(solution.sail, solution.mission)
    arcs = detect_structure(solution)
    density = (solution.nodes - 1) / solution.tf_days
    phases = [Phase(a, uniform_phase_mesh(a, density)) for a in arcs]
    guess = Trajectory(solution.t, solution.x, solution.u)
    run = _Run(solution.mission, solution.sail, solution.method, solution, options or RefineOptions())
    return _refine(run, phases, guess)


def continue_refined(
    previous: RefinedSolution,
    mission,
    sail: Sail | None = None,
    *,
    guess=None,
    options: RefineOptions | None = None,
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
    options : RefineOptions, optional
        As for :func:`refine`; by default ``RefineOptions(tolerance=previous.tolerance)``.

    Returns
    -------
    RefinedSolution
        With ``plain = None``: no single-phase solve was made.
    """
    if not isinstance(previous, RefinedSolution) or not previous.success:
        raise ValueError(f"previous = {type(previous).__name__} is out of range: must be a successful RefinedSolution")
    if not isinstance(mission, contracts.Mission):  # the contract's members, checked at the boundary
        raise ValueError(
            f"mission = {mission!r} is out of range: must be a mission with initial_state() and terminal_constraints()"
        )
    if sail is not None and not (isinstance(sail, contracts.Propulsion) and sail.refinable):
        raise ValueError(f"sail = {sail!r} is out of range: must be a propulsion model the refinement knows (a Sail) or None")
    if guess is not None and not isinstance(guess, Guess):
        raise ValueError(f"guess = {type(guess).__name__} is out of range: must be a Guess or None")
    _require_options(options)
    sail = previous.sail if sail is None else sail

    def limited(s) -> bool:
        return s.pitch_max is not None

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
        phases.append(Phase(scaled, uniform_phase_mesh(arc, density)))
    x = state_model_of(mission).aligned(guess.x, mission.initial_state())  # x(0)'s branch of theta
    trajectory = Trajectory(guess.s * guess.tf, x, guess.u)
    options = RefineOptions(tolerance=previous.tolerance) if options is None else options
    return _refine(_Run(mission, sail, previous.method, None, options), phases, trajectory)


def _labels(phases: list) -> tuple:
    return tuple(p.arc.label for p in phases)


def _refine(run: _Run, phases: list, guess: Trajectory) -> RefinedSolution:
    """The refinement loop: solve the phases, check the structure, refine the mesh, repeat."""
    from esail_ocp.direct.core import IPOPT_DEFAULTS

    mission, sail = run.mission, run.sail
    tolerance, max_iterations = run.options.tolerance, run.options.max_iterations
    budget_s = run.options.max_time_s
    ipopt = {
        **IPOPT_DEFAULTS,
        **REFINE_IPOPT_OPTIONS,
        # a single solve stops at the time budget too (a constant, so the built solver is reused)
        "max_wall_time": budget_s,
        **tuning_for(mission).ipopt_options,
        **dict(run.options.ipopt_options or {}),
    }
    t_start = time.perf_counter()
    steps, result, errors, reason = [], None, None, ""
    visited = [_labels(phases)]
    previous_worst = math.inf
    for _ in range(max_iterations):
        structure = " | ".join(p.arc.label for p in phases)
        intervals = sum(p.mesh.size - 1 for p in phases)
        if result is not None and intervals > MAX_INTERVALS:  # the first mesh is the plain solve's
            reason = f"the mesh would need {intervals} intervals, more than MAX_INTERVALS = {MAX_INTERVALS}"
            break
        if result is not None and time.perf_counter() - t_start >= budget_s:
            reason = _time_budget_reason(budget_s, steps)
            break
        result = solve_phases(mission, sail, phases, guess, ipopt)
        tf_days = float(result.durations.sum()) * TU_DAYS if result.ok else None
        if not result.ok:
            steps.append(RefinementStep(structure, intervals, result.message, result.iterations, None, None, "IPOPT failed"))
            if result.message == "Maximum_WallTime_Exceeded":
                reason = _time_budget_reason(budget_s, steps)
            else:
                reason = f"the multi-phase solve of structure {structure} on {intervals} intervals stopped with {result.message}"
            break
        guess = Trajectory(result.t, result.x, result.u)
        leading_coast = not departs_on_its_body_orbit(mission)
        new_phases, change, new_guess = restructure(result, sail, guess, state_model_of(mission), leading_coast)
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
        phases = refine_mesh(result, errors, tolerance, stalled)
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
    else:
        reason = f"no stable structure and mesh within max_iterations = {max_iterations} (the budget of passes)"
    elapsed = time.perf_counter() - t_start
    return _package(run, result, errors, steps, reason, elapsed)


def _time_budget_reason(budget_s: float, steps: list) -> str:
    """Why a refinement stopped at its wall-time budget (the answer's hint starts with it)."""
    return (
        f"{_TIME_BUDGET_REASON} max_time_s = {budget_s:g} s ran out after "
        f"{len(steps)} multi-phase solve(s); raise RefineOptions.max_time_s, or loosen the tolerance"
    )


def _package(run: _Run, result: PhaseResult, errors, steps: list, reason: str, elapsed: float) -> RefinedSolution:
    """The answer of a refinement: its last multi-phase iterate, re-simulated when it converged."""
    from esail_ocp.verification.resimulation import resimulate

    converged = bool(steps) and steps[-1].action == "converged"
    arcs = result.arcs
    switches = tuple(a.end_days for a, b in zip(arcs[:-1], arcs[1:]) if a.thrust != b.thrust)
    coasts = tuple((a.start_days, a.end_days) for a in arcs if not a.thrust)
    nodes = int(np.sum(result.is_node))
    worst = None if errors is None else float(max(np.max(e) if e.size else 0.0 for e in errors))
    if converged:
        message = result.message
    elif reason.startswith(_TIME_BUDGET_REASON):
        message = TIME_BUDGET_MESSAGE
    else:
        message = "Refinement_Not_Converged" if result.ok else result.message
    refined = RefinedSolution(
        status="optimal" if converged else "failed",
        message=message,
        hint=""
        if converged
        else f"refinement stopped: {reason}" + ("; the plain solution (.plain) is unaffected" if run.plain else ""),
        mission=result.mission if result.mission is not None else run.mission,
        sail=run.sail,
        method=run.method,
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
        tolerance=run.options.tolerance,
        max_local_error=worst,
        steps=tuple(steps),
        plain=run.plain,
    )
    if not converged:
        return refined
    return replace(refined, verification=resimulate(refined))
