"""The contract every direct transcription meets.

A transcription turns x' = f(x, u) on t in [0, tf] into decision variables and equality
constraints of a CasADi Opti problem. The direct solver only talks to this interface, so adding a
method means adding one module and one registry entry (the layout of scipy's ``integrate._ivp``).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class Samples:
    """Values of a transcribed trajectory at its collocation points, sorted in time.

    Attributes
    ----------
    s : ndarray (m,)
        Normalised times t / tf in [0, 1].
    x : ndarray (nx, m)
        States.
    u : ndarray (nu, m)
        Controls.
    is_node : ndarray (m,) of bool
        True at mesh nodes, False at interior collocation points.
    """

    s: np.ndarray
    x: np.ndarray
    u: np.ndarray
    is_node: np.ndarray


class Transcription(ABC):
    """Base class of direct transcriptions on a mesh of ``intervals`` intervals.

    The mesh is uniform unless ``mesh`` gives the normalised node times (increasing from 0 to
    1, ``intervals + 1`` of them), as mesh refinement does (:mod:`esail_ocp.refine`).

    Contract
    --------
    ``build(opti, f, tf, x_guess, u_guess)`` must

    * create the state and control decision variables with ``opti.variable`` and set their
      initial values from the guess callables (normalised time -> (x, u));
    * add the defect (collocation) constraints to ``opti`` using ``f``, a CasADi Function
      (x, u) -> x' for a single sample, evaluated with ``f.map`` over all points at once -- no
      per-node Python loop building symbolic expressions;
    * keep the defect constraint expressions so that their multipliers can be read back.

    After ``build``, ``x_nodes`` is the (nx, intervals + 1) state matrix at the mesh nodes,
    ``u_all`` the (nu, m) matrix of every control sample on which path constraints are imposed
    (nu may be 0: a control fixed in the dynamics function, as on the phases of a refinement),
    ``u_nodes`` the (nu, intervals + 1) controls at the mesh nodes,
    and ``samples(value)`` returns the numbers at every collocation point, where ``value`` is
    ``sol.value`` or ``opti.debug.value``.
    """

    #: Registry name of the method.
    name: str = ""

    def __init__(self, intervals: int, mesh: np.ndarray | None = None) -> None:
        self.intervals = int(intervals)
        if mesh is None:
            mesh = np.linspace(0.0, 1.0, self.intervals + 1)
        mesh = np.asarray(mesh, dtype=float)
        if mesh.shape != (self.intervals + 1,) or abs(mesh[0]) > 1e-12 or abs(mesh[-1] - 1.0) > 1e-12 or np.any(np.diff(mesh) <= 0):
            raise ValueError(
                f"mesh has {mesh.size} points: must be {self.intervals + 1} normalised node times increasing strictly from 0 to 1"
            )
        #: Normalised node times t / tf, shape (intervals + 1,).
        self.mesh = mesh
        self.x_nodes: ca.MX | None = None
        self.u_all: ca.MX | None = None
        self.u_nodes: ca.MX | None = None
        self.defects: list[ca.MX] = []

    @abstractmethod
    def build(self, opti: ca.Opti, f: ca.Function, tf, x_guess, u_guess) -> None:
        """Add variables and defect constraints to ``opti`` (see the class contract)."""

    @abstractmethod
    def samples(self, value) -> Samples:
        """Numbers at every collocation point, sorted by time."""

    @staticmethod
    @abstractmethod
    def interpolate_controls(t: np.ndarray, u: np.ndarray, t_query) -> np.ndarray:
        """The control at times ``t_query`` as the method represents it between its samples.

        ``t`` and ``u`` are the sorted sample times and controls of :meth:`samples` (scaled to
        physical time). Re-simulation uses this, so that it flies the control the transcription
        actually integrated.
        """

    @abstractmethod
    def defect_multipliers(self, value) -> np.ndarray:
        """Multipliers of the state-defect constraints, shape (nx, intervals).

        Column k belongs to interval k. Their sign and scale follow CasADi's Lagrangian
        convention; the indirect solver turns them into costate estimates.
        """
