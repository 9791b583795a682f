"""The local-error mesh refinement of the switching-structure refinement (docs/refinement.md, step 3).

When the structure is stable, each interval of every phase is re-integrated from its start node
(DOP853) under the phase's control as the transcription represents it, and intervals whose local
error exceeds the tolerance are subdivided: Hermite-Simpson's local error is O(h^5) on a smooth
arc (docs/method.md, section 7).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from esail_ocp.direct.arcs import arcs_for
from esail_ocp.direct.phases import Phase, PhaseResult
from esail_ocp.direct.refined import Arc, phase_control
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import PLANAR_POLAR

#: Fewest intervals on a phase.
MIN_PHASE_INTERVALS = 4
#: At most this many pieces per interval in one mesh-refinement step.
MAX_SPLIT = 8


def uniform_phase_mesh(arc: Arc, intervals_per_day: float) -> np.ndarray:
    """A uniform mesh on ``arc`` at a density, at least :data:`MIN_PHASE_INTERVALS` intervals.

    Parameters
    ----------
    arc : Arc
        The arc (its duration in days).
    intervals_per_day : float
        The density.

    Returns
    -------
    ndarray
        Normalised node times, 0 ... 1.
    """
    n = max(MIN_PHASE_INTERVALS, int(math.ceil((arc.end_days - arc.start_days) * intervals_per_day)))
    return np.linspace(0.0, 1.0, n + 1)


def local_errors(result: PhaseResult, sail: Sail, rtol: float = 1e-12, atol: float = 1e-13, state=None) -> list:
    """Per phase: the error of every interval, re-integrated from its start node.

    All intervals of a phase are integrated at once as one ODE in the normalised time of an
    interval (DOP853), each under the phase's control as the transcription represents it.

    Parameters
    ----------
    result : PhaseResult
        A multi-phase solve.
    sail : Sail
        The sail it was solved for.
    rtol, atol : float
        DOP853's tolerances.
    state : StateModel, optional
        The state model (planar polar by default).

    Returns
    -------
    list of ndarray
        Per phase, an array (n_p,): max over the state components of |x_int(t_k+1) - x_k+1|.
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
        control = phase_control(arcs, arc, t, u, arcs.limit(sail))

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


def refine_mesh(result: PhaseResult, errors: list, tolerance: float, stalled: bool = False) -> list:
    """Phases with every interval whose error exceeds ``tolerance`` subdivided.

    Hermite-Simpson's local error is O(h^5) on a smooth arc, so an interval with error e is cut
    into ceil((e / tolerance)^(1/4)) pieces: a margin over the 1/5 power that would just meet
    the tolerance. When the last refinement did not halve the largest error (``stalled``), the
    error is not O(h^5) there and every interval above tolerance is cut into MAX_SPLIT pieces.

    Parameters
    ----------
    result : PhaseResult
        A multi-phase solve.
    errors : list of ndarray
        Its local errors (:func:`local_errors`).
    tolerance : float
        The local-error tolerance (canonical).
    stalled : bool
        Whether the last refinement did not halve the largest error.

    Returns
    -------
    list of Phase
    """
    phases = []
    for arc, mesh, err in zip(result.arcs, result.meshes, errors):
        cut = MAX_SPLIT if stalled else np.clip(np.ceil((err / tolerance) ** 0.25), 2, MAX_SPLIT)
        pieces = np.where(err > tolerance, cut, 1).astype(int)
        new_mesh = [0.0]
        for k, m in enumerate(pieces):
            new_mesh.extend(np.linspace(mesh[k], mesh[k + 1], m + 1)[1:])
        new_mesh[-1] = 1.0
        phases.append(Phase(arc, np.asarray(new_mesh)))
    return phases
