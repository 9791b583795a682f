"""The shooting problem of a minimum-time mission: its unknowns, equations, exact Jacobian and Newton.

Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28). The unknowns are the initial costates
lambda(0), the flight time tf and one multiplier nu_i per terminal constraint psi_i(x(tf)) = 0;
the shooting equations are

    psi(x(tf)) = 0                               (terminal constraints, e.g. Eq. (25))
    lambda(tf) - (dpsi/dx)^T nu = 0              (transversality; lambda_theta(tf) = 0 when
                                                  psi does not involve theta)
    H(tf) - 1 = 0                                (free final time, normalised as in the paper)
    lambda(0) . dx0/df0 = 0                      (only for a free departure anomaly f0, one
                                                  more unknown: docs/method.md, section 16)

which works for any mission that supplies ``initial_state()`` and ``terminal_constraints(xf)``
(rendezvous now; escape, given distance and resonant orbit later; a departure's own unknowns and
a moving target: :mod:`esail_ocp.indirect.ends`). The state-costate system is integrated arc by
arc with every change of branch of the control law located as an event
(:mod:`esail_ocp.indirect.propagation`); the variational equations with the saltation matrix at
each switch give the exact Jacobian for a damped Newton iteration, on the single-shooting
equations or on the multiple-shooting ones (the flight cut into arcs joined by continuity).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from esail_ocp.indirect.costates import MAX_TF
from esail_ocp.indirect.ends import Ends
from esail_ocp.indirect.pmp import pmp_system
from esail_ocp.indirect.propagation import Propagator, _Propagation
from esail_ocp.models.esail import Sail
from esail_ocp.models.state_model import state_model_of
from esail_ocp.options import IndirectOptions

#: Newton never tries a flight time above this multiple of its starting one.
TF_GROWTH_LIMIT = 5.0


class Shooting:
    """Shooting function of a minimum-time mission for one sail.

    Parameters
    ----------
    mission
        Provides ``initial_state()`` and ``terminal_constraints(xf)`` (CasADi-compatible); with
        ``free_departure`` true, also ``departure_state(f)``, the departure orbit's state at true
        anomaly f (CasADi-compatible), whose f is then the last unknown.
    sail : Sail
        Thrust law and cone half-angle.
    """

    def __init__(self, mission, sail: Sail) -> None:
        self.mission = mission
        self.sail = sail
        self.state_model = state_model_of(mission)
        #: States n; the state-costate z has 2 n components and its STM (2 n)^2.
        self.n = self.state_model.n_states
        self.nz = 2 * self.n
        self.system = pmp_system(sail, self.state_model)
        #: The state-costate system's integration (:mod:`esail_ocp.indirect.propagation`).
        self.propagator = Propagator(self.system)
        self.x0 = np.asarray(mission.initial_state(), dtype=float)
        if self.x0.shape != (self.n,):
            raise ValueError(f"mission.initial_state() has shape {self.x0.shape}: must be ({self.n},), the mission's state model")
        #: The departure's unknowns (:class:`esail_ocp.indirect.ends.Ends`), last among the unknowns,
        #: and their conditions the last equations.
        self.ends = Ends(mission)
        self.n_free = self.ends.size
        #: Whether the departure anomaly is the last unknown (an orbit transfer's free departure).
        self.free_departure = self.ends.names == ("departure_anomaly",)
        self._build_functions()

    def _build_functions(self) -> None:
        n, nz = self.n, self.nz
        mode = ca.SX.sym("mode", 3)
        zf = ca.SX.sym("zf", nz)
        xf, lamf = zf[:n], zf[n:]
        lam0 = ca.SX.sym("lam0", n)
        q = ca.SX.sym("q", self.n_free)
        tf = ca.SX.sym("tf")
        psi = ca.vertcat(*self.ends.terminal(xf, q, tf))
        self.q = int(psi.numel())
        nu = ca.SX.sym("nu", self.q)
        H, _ = self.system.hamiltonian_mode(zf, mode)
        # docs/method.md, section 22 (esail_ocp.indirect.ends): a moving target adds nu . dpsi/dtf
        rows = [psi, lamf - ca.mtimes(ca.jacobian(psi, xf).T, nu), H + ca.dot(nu, ca.jacobian(psi, tf)) - 1.0]
        if self.n_free:
            x0 = self.ends.start(q)
            dx0 = ca.jacobian(x0, q)
            rows.append(ca.mtimes(dx0.T, lam0) - ca.DM(self.ends.shift) * (H - 1.0) - ca.DM(self.ends.objective))
            self._start = ca.Function("start", [q], [x0, dx0])
        residual = ca.vertcat(*rows)
        inputs = [lam0, q, tf, zf, nu]
        self._ends = ca.Function("ends", [*inputs, mode], [residual, *[ca.densify(ca.jacobian(residual, v)) for v in inputs]])

    def start_state(self, p: np.ndarray) -> np.ndarray:
        """x(0) for unknowns ``p`` (the departure's unknowns are their last entries)."""
        if not self.n_free:
            return self.x0
        return np.asarray(self._start(p[len(p) - self.n_free :])[0], dtype=float).ravel()

    def _start_derivative(self, p: np.ndarray) -> np.ndarray:
        """dx(0)/dq (n, n_free) at unknowns ``p``."""
        return np.asarray(self._start(p[len(p) - self.n_free :])[1], dtype=float).reshape(self.n, self.n_free)

    def end_residual(self, p: np.ndarray, zf: np.ndarray, mode_vector, *, jacobian: bool = False):
        """The end conditions (module docstring of :mod:`esail_ocp.indirect.ends`) at single-shooting
        unknowns ``p`` (lambda(0), tf, nu, the departure's q) and z(tf) = ``zf`` ending on the arc mode
        ``mode_vector`` and, when asked, their derivatives in (lambda(0), q, tf, z(tf), nu)."""
        n, q = self.n, self.q
        lam0, tf, nu, free = p[:n], float(p[n]), p[n + 1 : n + 1 + q], p[n + 1 + q :]
        out = [np.asarray(v, dtype=float) for v in self._ends(lam0, free, tf, zf, nu, mode_vector)]
        res = out[0].ravel()
        if not jacobian:
            return res
        size = res.size
        shapes = (self.n, self.n_free, 1, self.nz, self.q)
        return res, [o.reshape(size, m) for o, m in zip(out[1:], shapes)]

    def propagate(
        self, lam0: np.ndarray, tf: float, *, stm: bool = False, dense: bool = False, x0: np.ndarray | None = None
    ) -> _Propagation:
        """Integrate from (x0, lam0) over [0, tf], switching arc modes at every event (``x0``: the
        mission's initial state unless given, e.g. :meth:`start_state` of a free departure)."""
        start = self.x0 if x0 is None else x0
        return self.propagator.propagate_from(np.concatenate([start, lam0]), tf, stm=stm, dense=dense)

    # -- shooting equations --------------------------------------------------------------------
    def residual(self, p: np.ndarray, *, jacobian: bool = False, tf_max: float = MAX_TF):
        """Shooting residual R(p), and its Jacobian when asked.

        Parameters
        ----------
        p : ndarray (n + 1 + q,), or (n + 2 + q,) for a free departure anomaly
            Unknowns (lambda(0) (n, the states' number), tf, nu (q) and the anomaly), canonical.
        jacobian : bool
            Also integrate the variational equations and return dR/dp.
        tf_max : float
            Largest flight time tried.

        Returns
        -------
        R : ndarray, the size of p
            (psi(x(tf)), lambda(tf) - (dpsi/dx)^T nu, H(tf) - 1 and, for a free departure,
            lambda(0) . dx0/df0); all ``inf`` when the shot
            cannot be completed (tf outside (0, tf_max], the trajectory leaving the admissible
            distances, a grazing switch, a non-finite derivative).
        J : ndarray (n + 1 + q, n + 1 + q) or None
            Only with ``jacobian=True``; None when R is infinite.
        """
        n, q = self.n, self.q
        lam0, tf = p[:n], float(p[n])
        infeasible = np.full(n + 1 + q + self.n_free, np.inf)
        if not (np.all(np.isfinite(p)) and 0 < tf <= tf_max):
            return (infeasible, None) if jacobian else infeasible
        prop = self.propagate(lam0, tf, stm=jacobian, x0=self.start_state(p))
        if not prop.ok:
            return (infeasible, None) if jacobian else infeasible
        mvec = prop.mode_f.as_vector()
        if not jacobian:
            res = self.end_residual(p, prop.zf, mvec)
            return res if np.all(np.isfinite(res)) else infeasible
        res, (e_lam0, e_q, e_tf, e_z, e_nu) = self.end_residual(p, prop.zf, mvec, jacobian=True)
        if not np.all(np.isfinite(res)):
            return infeasible, None
        dz_dtf = self.propagator.derivative(prop.zf, mvec)
        columns = [e_lam0 + e_z @ prop.phi_f[:, n : self.nz], e_tf + (e_z @ dz_dtf)[:, None], e_nu]
        if self.n_free:  # x(0) moves with the departure's unknowns
            columns.append(e_q + e_z @ prop.phi_f[:, :n] @ self._start_derivative(p))
        jac = np.hstack(columns)
        if not np.all(np.isfinite(jac)):
            return infeasible, None
        return res, jac

    def newton(self, p0: np.ndarray, *, options: IndirectOptions | None = None):
        """Damped Newton iteration on the single-shooting equations R(p) = 0 (see :func:`_newton`),
        to ``options.tolerance`` in at most ``options.max_iterations`` iterations (the defaults
        of :class:`esail_ocp.options.IndirectOptions` when None).

        Returns
        -------
        (p, max |R(p)|, iterations, message)
        """
        options = IndirectOptions() if options is None else options
        _check_size("p0", p0, self.n + 1 + self.q + self.n_free)
        return _newton(self.residual, p0, self.n, options.tolerance, options.max_iterations)

    # -- multiple shooting -------------------------------------------------------------------
    def single_unknowns(self, P: np.ndarray, fractions: np.ndarray) -> np.ndarray:
        """The single-shooting unknowns (lambda(0), tf, nu and a free departure anomaly) of
        multiple-shooting unknowns ``P``."""
        n, n_cut = self.n, self.nz * (len(fractions) - 2)
        return np.concatenate([P[:n], [P[n + n_cut]], P[n + 1 + n_cut :]])

    def multiple_residual(self, P: np.ndarray, fractions: np.ndarray, *, jacobian: bool = False, tf_max: float = MAX_TF):
        """Multiple-shooting residual: the same equations with the trajectory cut into arcs.

        The flight is cut at t_k = fractions[k] * tf (k = 1 .. K-1); the state-costate z_k at each
        cut is an unknown, and continuity z(t_k^-) = z_k joins the arcs. Unknowns
        P = (lambda(0) (n), z_1 .. z_K-1 (2 n each), tf, nu (q)), and a free departure anomaly
        last. Each arc is integrated as in single shooting, so a long coast no longer amplifies
        an error in lambda(0) before the switch that ends it.

        Returns
        -------
        R, or (R, J) with ``jacobian=True`` (J None when R is infinite).
        """
        n, nz = self.n, self.nz
        K = len(fractions) - 1
        n_cut = nz * (K - 1)
        lam0, cuts = P[:n], P[n : n + n_cut].reshape(K - 1, nz)
        tf = float(P[n + n_cut])
        p = self.single_unknowns(P, fractions)  # what the end conditions read
        size = n_cut + n + 1 + self.q + self.n_free
        infeasible = np.full(size, np.inf)
        if not (np.all(np.isfinite(P)) and 0 < tf <= tf_max):
            return (infeasible, None) if jacobian else infeasible
        starts = [np.concatenate([self.start_state(P), lam0]), *cuts]
        res = np.empty(size)
        jac = np.zeros((size, size)) if jacobian else None
        col_tf = n + n_cut
        col_nu = slice(col_tf + 1, col_tf + 1 + self.q)
        col_free = slice(col_tf + 1 + self.q, size)
        for k in range(K):
            share = float(fractions[k + 1] - fractions[k])
            prop = self.propagator.propagate_from(starts[k], share * tf, stm=jacobian)
            if not prop.ok:
                return (infeasible, None) if jacobian else infeasible
            mvec = prop.mode_f.as_vector()
            last = k == K - 1
            rows = slice(nz * k, nz * (k + 1)) if not last else slice(n_cut, size)
            if not last:
                res[rows] = prop.zf - cuts[k]
                outer = np.eye(nz)
            elif jacobian:
                res[rows], (e_lam0, e_q, e_tf, outer, e_nu) = self.end_residual(p, prop.zf, mvec, jacobian=True)
            else:
                res[rows] = self.end_residual(p, prop.zf, mvec)
            if not jacobian:
                continue
            d_start = outer @ prop.phi_f
            if k == 0:
                jac[rows, 0:n] = d_start[:, n:nz]  # x(0) is fixed (or moves with the departure's unknowns), lambda(0) is free
                if self.n_free:
                    jac[rows, col_free] = d_start[:, :n] @ self._start_derivative(P)
            else:
                jac[rows, n + nz * (k - 1) : n + nz * k] = d_start
            jac[rows, col_tf] = outer @ (self.propagator.derivative(prop.zf, mvec) * share)
            if not last:
                jac[rows, n + nz * k : n + nz * (k + 1)] = -np.eye(nz)
            else:  # the end conditions' own dependence on lambda(0), tf, nu and the departure's unknowns
                jac[rows, 0:n] += e_lam0
                jac[rows, col_tf] += e_tf[:, 0]
                jac[rows, col_nu] = e_nu
                if self.n_free:
                    jac[rows, col_free] += e_q
        if not np.all(np.isfinite(res)):
            return (infeasible, None) if jacobian else infeasible
        if not jacobian:
            return res
        if not np.all(np.isfinite(jac)):
            return infeasible, None
        return res, jac

    def multiple_newton(
        self,
        P0: np.ndarray,
        fractions: np.ndarray,
        *,
        options: IndirectOptions | None = None,
    ):
        """Damped Newton iteration on the multiple-shooting equations; as :meth:`newton`."""
        options = IndirectOptions() if options is None else options

        def residual(P, jacobian=False, tf_max=MAX_TF):
            return self.multiple_residual(P, fractions, jacobian=jacobian, tf_max=tf_max)

        _check_size("P0", P0, self.n + self.nz * (len(fractions) - 2) + 1 + self.q + self.n_free)

        return _newton(residual, P0, self.n + self.nz * (len(fractions) - 2), options.tolerance, options.max_iterations)

    def multiple_propagation(self, P: np.ndarray, fractions: np.ndarray) -> _Propagation:
        """The multiple-shooting extremal at unknowns ``P`` as one propagation: each arc from its
        cut (:meth:`Propagator.propagate_arcs`)."""
        n, nz = self.n, self.nz
        K = len(fractions) - 1
        n_cut = nz * (K - 1)
        tf = float(P[n + n_cut])
        starts = [np.concatenate([self.start_state(P), P[:n]]), *P[n : n + n_cut].reshape(K - 1, nz)]
        return self.propagator.propagate_arcs(starts, fractions, tf)


def _check_size(name: str, p, size: int) -> None:
    """``ValueError`` unless the unknowns ``p`` have ``size`` entries (lambda(0), cuts, tf, nu)."""
    if np.size(p) != size:
        raise ValueError(f"{name} has {np.size(p)} entries: must have {size} (lambda(0), the cuts' z, tf and nu)")


def _newton(residual, p0: np.ndarray, tf_index: int, tol: float, max_iter: int):
    """Damped Newton iteration on residual(p) = 0 with the exact Jacobian.

    Backtracking halves the step (down to 1/1024) until the squared 2-norm of the residual
    decreases sufficiently; trial flight times p[tf_index] stay below ``TF_GROWTH_LIMIT`` times
    the initial one.

    Parameters
    ----------
    residual : callable
        ``residual(p, jacobian=True, tf_max=...) -> (R, J)``, R all ``inf`` where p has no shot.
    p0 : ndarray
        Starting unknowns.
    tf_index : int
        Position of the flight time in p.
    tol : float
        Convergence when ``max |R| < tol``.
    max_iter : int
        Newton iterations.

    Returns
    -------
    p : ndarray
        Last accepted unknowns.
    norm : float
        max |R(p)| (``inf`` if the start could not be integrated).
    iterations : int
    message : str
        ``"converged"`` or why it stopped.
    """
    p = np.array(p0, dtype=float)
    tf_max = min(MAX_TF, TF_GROWTH_LIMIT * float(p[tf_index]))
    res, jac = residual(p, jacobian=True, tf_max=tf_max)
    norm = float(np.max(np.abs(res)))
    if not math.isfinite(norm):
        return p, norm, 0, "the initial guess gives no trajectory (integration left the admissible region)"
    for iteration in range(1, max_iter + 1):
        if norm < tol:
            return p, norm, iteration - 1, "converged"
        step, *_ = np.linalg.lstsq(jac, -res, rcond=None)
        # Backtracking on the 2-norm, for which the Newton step is a descent direction.
        merit = float(res @ res)
        damping = 1.0
        while damping >= 1.0 / 1024:
            trial = p + damping * step
            # With the variational equations even for trials: the integrator's step sequence,
            # hence the residual's last digits, then match the accepted point's exactly (a
            # trial without them was seen to stall the line search on a long spiral).
            res_t, jac_t = residual(trial, jacobian=True, tf_max=tf_max)
            merit_t = float(res_t @ res_t)
            if math.isfinite(merit_t) and merit_t < (1.0 - 1e-4 * damping) * merit:
                break
            damping *= 0.5
        else:
            return p, norm, iteration, f"line search failed (residual {norm:.3e})"
        p, res, jac, norm = trial, res_t, jac_t, float(np.max(np.abs(res_t)))
    if norm < tol:
        return p, norm, max_iter, "converged"
    return p, norm, max_iter, f"no convergence in {max_iter} Newton iterations (residual {norm:.3e})"
