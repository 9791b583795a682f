"""What the switching-structure refinement returns (docs/refinement.md): the arcs of the structure,
the control on an arc, the steps of the refinement and the :class:`RefinedSolution`.

An arc is one branch of the optimal control law of Mengali et al. 2008, Eqs. (26)-(28): coasting
(tau = 0), thrust at a cone edge (alpha = +-alpha_max) or thrust with free steering
(|alpha| < alpha_max); in 3D and for the attitude model the branches of
:mod:`esail_ocp.direct.arcs`. A :class:`RefinedSolution` is a :class:`~esail_ocp.solution.Solution`
whose samples run phase by phase (a phase boundary appears twice, so the control jump shows) and
which carries the arcs, switch times, the history of the refinement, and the re-simulation of its
own control.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from esail_ocp.direct.arcs import arcs_for
from esail_ocp.models.state_model import state_model_of
from esail_ocp.options import REFINE_TOLERANCE
from esail_ocp.solution import Solution, sail_inertial_rate
from esail_ocp.transcriptions import HermiteSimpson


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


def phase_control(arcs, arc: Arc, t: np.ndarray, u: np.ndarray, limit: float):
    """u(t) on one phase as its transcription represents it: the arc's variables w quadratic per
    interval (constant where it has none).

    Parameters
    ----------
    arcs
        The arcs of the state model and sail (:func:`esail_ocp.direct.arcs.arcs_for`).
    arc : Arc
        The phase's arc.
    t, u : ndarray
        The phase's sample times (canonical) and controls.
    limit : float
        The arcs' limit (``arcs.limit(sail)``).

    Returns
    -------
    callable
        u(tq) at canonical times tq: (n_controls,) for a scalar, (n_controls, len(tq)) for an array.
    """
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

    >>> from esail_ocp import RefinedSolution, RefineOptions, Rendezvous, Sail, SolveOptions, solve
    >>> options = SolveOptions(refine=RefineOptions())
    >>> refined = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0), options)
    >>> isinstance(refined, RefinedSolution), refined.status
    (True, 'optimal')
    >>> len(refined.switch_times_days)
    2
    """

    arcs: tuple = ()
    switch_times_days: tuple = ()
    phase: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int), repr=False)
    tolerance: float = REFINE_TOLERANCE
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
            segments.append((float(t[0]), float(t[-1]), phase_control(arcs, arc, t, u, arcs.limit(self.sail))))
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
