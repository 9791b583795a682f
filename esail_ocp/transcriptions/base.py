"""The contract every direct transcription meets.

A transcription turns x' = f(x, u, p) on t in [0, tf] into decision variables and equality
constraints (defects) of a CasADi Opti problem, and says how its control samples are joined
between them. Everything else (the Opti problem, the initial values, the IPOPT run, reading the
numbers back) belongs to the phase core, :mod:`esail_ocp.direct.core`, so adding a method means adding
one module and one registry entry (the layout of scipy's ``integrate._ivp``).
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


def uniform_mesh(intervals: int) -> np.ndarray:
    """Normalised node times of a uniform mesh of ``intervals`` intervals."""
    return np.linspace(0.0, 1.0, int(intervals) + 1)


def check_mesh(mesh, intervals: int) -> np.ndarray:
    """``mesh`` as a float array, or ``ValueError`` unless it holds ``intervals + 1`` normalised
    node times increasing strictly from 0 to 1."""
    mesh = np.asarray(mesh, dtype=float)
    if mesh.shape != (intervals + 1,) or abs(mesh[0]) > 1e-12 or abs(mesh[-1] - 1.0) > 1e-12 or np.any(np.diff(mesh) <= 0):
        raise ValueError(
            f"mesh has {mesh.size} points: must be {intervals + 1} normalised node times increasing strictly from 0 to 1"
        )
    return mesh


class Transcription(ABC):
    """Base class of direct transcriptions on a mesh of ``intervals`` intervals.

    Contract
    --------
    ``define(opti, f, tf, p, mesh)`` must

    * create the state and control decision variables with ``opti.variable`` and list them, in
      creation order, in ``variables`` (name, MX) -- the core reads the numbers back by that list;
    * return its defect (collocation) constraints as a dict name -> expression (each must vanish),
      written with ``f``, a CasADi Function (x, u, p) -> x' for a single sample, evaluated with
      ``f.map`` over all points at once -- no per-node Python loop building symbolic expressions;
      ``p`` is the phase's parameter column (possibly empty) and ``mesh`` the column of
      normalised node times, an Opti parameter so that one built problem serves every mesh of
      the same size. The core adds them to ``opti``; the entry named by ``costate_defect``
      carries the multipliers that estimate the costates.

    After ``define``, ``x_nodes`` is the (nx, intervals + 1) state matrix at the mesh nodes,
    ``u_all`` the (nu, m) matrix of every control sample on which path constraints are imposed
    (nu may be 0: a control fixed in the dynamics function), ``u_nodes`` the (nu, intervals + 1)
    controls at the mesh nodes.

    The numeric side works on plain arrays: :meth:`initial_values` gives one array per
    variable from a guess, :meth:`samples` turns the solved variables back into sorted samples,
    :meth:`defect_multipliers` shapes the multipliers of ``costate_defect``.
    """

    #: Registry name of the method.
    name: str = ""

    #: Name of the defect whose multipliers estimate the costates.
    costate_defect: str = ""

    def __init__(self, intervals: int, nx: int, nu: int) -> None:
        self.intervals = int(intervals)
        self.nx, self.nu = int(nx), int(nu)
        self.variables: list[tuple[str, ca.MX]] = []
        self.x_nodes: ca.MX | None = None
        self.u_all: ca.MX | None = None
        self.u_nodes: ca.MX | None = None

    @abstractmethod
    def define(self, opti: ca.Opti, f: ca.Function, tf, p, mesh) -> dict:
        """Create the variables and return the defects (see the class contract)."""

    @abstractmethod
    def initial_values(self, mesh: np.ndarray, x_guess, u_guess) -> list[np.ndarray]:
        """One array per entry of ``variables``, from guess callables (normalised time -> x or u)."""

    @abstractmethod
    def u_all_values(self, values: list[np.ndarray]) -> np.ndarray:
        """The controls among ``values`` (as :meth:`initial_values` returns them) in the order of
        ``u_all``: what a path constraint's own variables start from."""

    @abstractmethod
    def samples(self, values: list[np.ndarray], mesh: np.ndarray) -> Samples:
        """Numbers at every collocation point, sorted by time, from the solved ``variables``."""

    @staticmethod
    @abstractmethod
    def interpolate_controls(t: np.ndarray, u: np.ndarray, t_query) -> np.ndarray:
        """The control at times ``t_query`` as the method represents it between its samples.

        ``t`` and ``u`` are the sorted sample times and controls of :meth:`samples` (scaled to
        physical time). Re-simulation uses this, so that it flies the control the transcription
        actually integrated.
        """

    @abstractmethod
    def defect_multipliers(self, lam: np.ndarray) -> np.ndarray:
        """Multipliers of the ``costate_defect`` constraint (as IPOPT returns them), shaped (nx, intervals).

        Column k belongs to interval k. Their sign and scale follow CasADi's Lagrangian
        convention; the indirect solver turns them into costate estimates.
        """
