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
    """Base class of direct transcriptions on a uniform mesh of ``intervals`` intervals.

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
    ``u_all`` the (nu, m) matrix of every control sample on which path constraints are imposed,
    and ``samples(value)`` returns the numbers at every collocation point, where ``value`` is
    ``sol.value`` or ``opti.debug.value``.
    """

    #: Registry name of the method.
    name: str = ""

    def __init__(self, intervals: int) -> None:
        self.intervals = int(intervals)
        self.x_nodes: ca.MX | None = None
        self.u_all: ca.MX | None = None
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
