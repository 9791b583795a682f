"""The switching structure of a direct solution: detected, checked and changed (docs/refinement.md,
steps 1 and 3).

:func:`detect_structure` splits a direct solution's control samples into arcs, each on one branch
of the optimal control law of Mengali et al. 2008, Eqs. (26)-(28). After a multi-phase solve
(:mod:`esail_ocp.direct.phases`), :func:`restructure` removes a phase whose duration collapsed, and
splits a phase where the branch the law selects from the costates estimated from the phases'
defect multipliers (normalised to H = 1, as :func:`esail_ocp.indirect.costates_from_direct`)
disagrees with it over two or more consecutive interval midpoints.
"""

from __future__ import annotations

import math

import numpy as np

from esail_ocp.constants import TU_DAYS
from esail_ocp.direct.arcs import arcs_for, law_branch
from esail_ocp.direct.mesh_refinement import uniform_phase_mesh
from esail_ocp.direct.phases import Phase, PhaseResult, Trajectory
from esail_ocp.direct.refined import Arc
from esail_ocp.models.esail import Sail
from esail_ocp.models.state_model import state_model_of
from esail_ocp.solution import Solution

#: A phase shorter than this fraction of the flight time has collapsed and is removed.
COLLAPSE_FRACTION = 1e-7
#: A run of fewer samples than this in the direct solution (one interval and its midpoint) is the
#: smearing of a switch across an interval, not an arc.
MIN_RUN_SAMPLES = 3
#: Consecutive interval midpoints on which the law must disagree with a phase to split it.
MIN_DISAGREEING_MIDPOINTS = 2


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


def _primers(result: PhaseResult, sail: Sail, state) -> list:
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


def departs_on_its_body_orbit(mission) -> bool:
    """Whether a coast at the departure is a later departure date (:func:`restructure`): a dated
    mission with its date free, no excess speed (a coast then follows the body's own orbit), and
    a date not on its window's end (where a later date is not allowed and a coast may be optimal).

    Parameters
    ----------
    mission
        The mission refined.

    Returns
    -------
    bool
    """
    return mission.ends().coast_is_a_later_departure()


def restructure(
    result: PhaseResult, sail: Sail, guess: Trajectory, state, leading_coast: bool = True
) -> tuple[list, str, Trajectory]:
    """New phases if the structure must change, a description, and the guess to start them from.

    ``leading_coast=False``: no coast is split off at the departure. A mission whose departure
    date is free (between bodies, without excess speed) departs from a body on the orbit a coast
    would follow, so a coast there is a later date, a direction in which the multi-phase problem
    is singular (:func:`departs_on_its_body_orbit`; docs/method.md, section 22).

    Parameters
    ----------
    result : PhaseResult
        A multi-phase solve.
    sail : Sail
        The sail it was solved for.
    guess : Trajectory
        The solve's own trajectory.
    state : StateModel
        The mission's state model.
    leading_coast : bool
        Whether a coast may be split off at the departure.

    Returns
    -------
    tuple of (list of Phase, str, Trajectory)
        ([], "", guess) when the structure is stable.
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


def _steer_by_primer(guess: Trajectory, arcs: list, primer: list, arcs_of) -> Trajectory:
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
    return Trajectory(guess.t, guess.x, u)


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


def _merge(arcs: list, result: PhaseResult) -> list:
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
    return [Phase(a, uniform_phase_mesh(a, density)) for a in fixed]
