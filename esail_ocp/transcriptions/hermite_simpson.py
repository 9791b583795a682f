"""Hermite-Simpson collocation, separated form.

On each interval [t_k, t_k+1] of length h the state is a cubic Hermite polynomial; the
collocation conditions are (Betts, "Practical Methods for Optimal Control", 2nd ed., Sec. 4.6.4)

    x_m     = (x_k + x_k+1) / 2 + h (f_k - f_k+1) / 8          (Hermite interpolation)
    x_k+1   = x_k + h (f_k + 4 f_m + f_k+1) / 6                (Simpson quadrature)

with the midpoint state x_m and the midpoint control u_m as decision variables. The method is
fourth-order accurate on smooth arcs. Each condition is posed as one matrix equation over all
intervals, with the dynamics evaluated by ``f.map``.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .base import Samples, Transcription


class HermiteSimpson(Transcription):
    """Separated Hermite-Simpson collocation on a mesh given as a parameter."""

    name = "hermite-simpson"
    costate_defect = "simpson"

    def define(self, opti: ca.Opti, f: ca.Function, tf, p, mesh) -> dict:
        n, nx, nu = self.intervals, self.nx, self.nu
        X = opti.variable(nx, n + 1)
        Xm = opti.variable(nx, n)
        U = opti.variable(nu, n + 1)
        Um = opti.variable(nu, n)
        self.variables = [("x_nodes", X), ("x_mid", Xm), ("u_nodes", U), ("u_mid", Um)]
        F = f.map(n + 1)(X, U, p)
        Fm = f.map(n)(Xm, Um, p)
        # Interval lengths h_k = tf (s_k+1 - s_k), one per column.
        h = ca.repmat(tf * (mesh[1:] - mesh[:-1]).T, nx, 1)
        hermite = Xm - 0.5 * (X[:, :-1] + X[:, 1:]) - (F[:, :-1] - F[:, 1:]) * h / 8
        simpson = X[:, 1:] - X[:, :-1] - (F[:, :-1] + 4 * Fm + F[:, 1:]) * h / 6
        self.x_nodes = X
        self.u_all = ca.horzcat(U, Um)
        self.u_nodes = U
        return {"hermite": ca.vec(hermite), "simpson": ca.vec(simpson)}

    def initial_values(self, mesh: np.ndarray, x_guess, u_guess) -> list[np.ndarray]:
        s_mid = 0.5 * (mesh[:-1] + mesh[1:])
        u_at = (lambda s: np.zeros((0, s.size))) if self.nu == 0 else u_guess
        return [x_guess(mesh), x_guess(s_mid), u_at(mesh), u_at(s_mid)]

    def u_all_values(self, values: list[np.ndarray]) -> np.ndarray:
        """The controls of :meth:`initial_values`' ``values`` in the order of ``u_all`` (nodes, then midpoints)."""
        return np.hstack([values[2], values[3]])

    def samples(self, values: list[np.ndarray], mesh: np.ndarray) -> Samples:
        X, Xm, U, Um = values
        n = self.intervals
        m = 2 * n + 1
        s = np.empty(m)
        s[0::2], s[1::2] = mesh, 0.5 * (mesh[:-1] + mesh[1:])
        x = np.empty((X.shape[0], m))
        x[:, 0::2], x[:, 1::2] = X, Xm
        u = np.empty((U.shape[0], m))
        u[:, 0::2], u[:, 1::2] = U, Um
        is_node = np.zeros(m, dtype=bool)
        is_node[0::2] = True
        return Samples(s=s, x=x, u=u, is_node=is_node)

    @staticmethod
    def interpolate_controls(t: np.ndarray, u: np.ndarray, t_query) -> np.ndarray:
        """Quadratic through (u_k, u_m, u_k+1) on each interval, as Hermite-Simpson assumes."""
        t_nodes = t[0::2]
        tq = np.asarray(t_query, dtype=float)
        k = np.searchsorted(t_nodes, tq, side="right") - 1
        if k.ndim == 0:  # one time, as an ODE right-hand side asks: np.clip on a scalar costs more than the rest
            k = min(max(int(k), 0), len(t_nodes) - 2)
        else:
            k = np.clip(k, 0, len(t_nodes) - 2)
        xi = (tq - t_nodes[k]) / (t_nodes[k + 1] - t_nodes[k])
        u0, um, u1 = u[:, 2 * k], u[:, 2 * k + 1], u[:, 2 * k + 2]
        # Lagrange basis on xi = 0, 1/2, 1
        return u0 * (2 * xi - 1) * (xi - 1) + um * 4 * xi * (1 - xi) + u1 * xi * (2 * xi - 1)

    def defect_multipliers(self, lam: np.ndarray) -> np.ndarray:
        # The Simpson (quadrature) defect x_k+1 - x_k - ... = 0 carries the costate estimate;
        # ca.vec stacked the (nx, intervals) matrix column by column.
        return np.asarray(lam, dtype=float).reshape(self.intervals, self.nx).T
