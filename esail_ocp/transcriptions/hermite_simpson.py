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
    """Separated Hermite-Simpson collocation on a uniform or given mesh."""

    name = "hermite-simpson"

    def build(self, opti: ca.Opti, f: ca.Function, tf, x_guess, u_guess) -> None:
        n = self.intervals
        nx, nu = f.size1_in(0), f.size1_in(1)
        s_nodes = self.mesh
        s_mid = 0.5 * (s_nodes[:-1] + s_nodes[1:])

        X = opti.variable(nx, n + 1)
        Xm = opti.variable(nx, n)
        U = opti.variable(nu, n + 1)
        Um = opti.variable(nu, n)
        for var, s in ((X, s_nodes), (Xm, s_mid)):
            opti.set_initial(var, x_guess(s))
        if nu > 0:
            for var, s in ((U, s_nodes), (Um, s_mid)):
                opti.set_initial(var, u_guess(s))

        F = f.map(n + 1)(X, U)
        Fm = f.map(n)(Xm, Um)
        # Interval lengths h_k = tf * (s_k+1 - s_k), applied column by column.
        h = ca.diag(ca.DM(np.diff(s_nodes))) * tf  # sparse diagonal
        hermite = Xm - 0.5 * (X[:, :-1] + X[:, 1:]) - ca.mtimes(F[:, :-1] - F[:, 1:], h) / 8
        simpson = X[:, 1:] - X[:, :-1] - ca.mtimes(F[:, :-1] + 4 * Fm + F[:, 1:], h) / 6
        opti.subject_to(ca.vec(hermite) == 0)
        simpson_constraint = ca.vec(simpson) == 0
        opti.subject_to(simpson_constraint)

        self._vars = (X, Xm, U, Um)
        self._s = (s_nodes, s_mid)
        self.x_nodes = X
        self.u_all = ca.horzcat(U, Um)
        self.u_nodes = U
        self.defects = [hermite, simpson]
        self._simpson_dual = opti.dual(simpson_constraint)
        self._nx = nx

    def samples(self, value) -> Samples:
        X, Xm, U, Um = (np.atleast_2d(np.asarray(value(v), dtype=float)) for v in self._vars)
        s_nodes, s_mid = self._s
        n = self.intervals
        m = 2 * n + 1
        s = np.empty(m)
        s[0::2], s[1::2] = s_nodes, s_mid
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
        k = np.clip(np.searchsorted(t_nodes, tq, side="right") - 1, 0, len(t_nodes) - 2)
        xi = (tq - t_nodes[k]) / (t_nodes[k + 1] - t_nodes[k])
        u0, um, u1 = u[:, 2 * k], u[:, 2 * k + 1], u[:, 2 * k + 2]
        # Lagrange basis on xi = 0, 1/2, 1
        return u0 * (2 * xi - 1) * (xi - 1) + um * 4 * xi * (1 - xi) + u1 * xi * (2 * xi - 1)

    def defect_multipliers(self, value) -> np.ndarray:
        # The Simpson (quadrature) defect x_k+1 - x_k - ... = 0 carries the costate estimate.
        # ca.vec stacks the (nx, intervals) matrix column by column.
        lam = np.asarray(value(self._simpson_dual), dtype=float).ravel()
        return lam.reshape(self.intervals, self._nx).T
