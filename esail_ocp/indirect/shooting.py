"""Indirect (Pontryagin) solution of minimum-time problems by shooting.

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
(rendezvous now; escape, given distance and resonant orbit later). The state-costate system is
integrated arc by arc with scipy's DOP853 (rtol = atol = 1e-12); every change of branch of the
control law (thrust on/off, steering free/saturated) is located as an event, and the
variational equations with the saltation matrix at each switch give the exact Jacobian for a
damped Newton iteration.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field, fields, replace

import casadi as ca
import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from esail_ocp import _validate
from esail_ocp.constants import TU_DAYS
from esail_ocp.indirect.ends import Ends
from esail_ocp.indirect.pmp import COSTATE_NAMES, ArcMode, pmp_system
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import sail_dynamics
from esail_ocp.models.state_model import state_model_of
from esail_ocp.solution import Solution, TrajectoryResult

#: Integration tolerances (relative and absolute, canonical units).
RTOL = 1e-12
ATOL = 1e-12
#: Shooting converges when the largest residual component is below this.
DEFAULT_TOLERANCE = 1e-10
#: Newton iterations per shooting attempt.
DEFAULT_MAX_ITERATIONS = 40
#: The former names of :data:`DEFAULT_TOLERANCE` and :data:`DEFAULT_MAX_ITERATIONS`.
DEFAULT_TOL, DEFAULT_MAX_ITER = DEFAULT_TOLERANCE, DEFAULT_MAX_ITERATIONS
#: More control-law events than this along one trajectory is reported as a failure (chattering).
MAX_EVENTS = 400
#: Outside these Sun distances [AU] a shot is abandoned (a diverging costate guess).
R_LIMITS = (0.02, 100.0)
#: Longest flight time accepted in a guess [canonical, ~ 318 years]; beyond it an integration
#: would take minutes and no E-sail mission of interest lasts that long.
MAX_TF = 2000.0
#: Newton never tries a flight time above this multiple of its starting one.
TF_GROWTH_LIMIT = 5.0

_EVENT_KINDS = ("switch", "saturation", "sign")

#: Columns of :meth:`IndirectSolution.to_dataframe`, in order, for the planar polar state model
#: (another state model names its own state and costate columns).
INDIRECT_COLUMNS = (
    "t_days",
    "r_au",
    "theta_deg",
    "vr_km_s",
    "vtheta_km_s",
    "alpha_deg",
    "throttle",
    *COSTATE_NAMES,
    "switching_function",
    "hamiltonian",
)


@dataclass(frozen=True)
class ShootingGuess:
    """Initial guess of the shooting unknowns (canonical units).

    Parameters
    ----------
    lam0 : ndarray (n_states,)
        Costates at t = 0, in the order of the mission's state (planar polar: lambda_r,
        lambda_theta, lambda_vr, lambda_vtheta).
    tf : float
        Flight time [TU].
    nu : ndarray (q,)
        Multipliers of the terminal constraints.
    source : str
        Where the guess came from (reported in ``IndirectSolution.attempts``).
    departure_anomaly : float or None
        The departure's true anomaly [rad] of a mission whose departure anomaly is free
        (``mission.free_departure``); None otherwise.
    departure_unknowns : ndarray or None
        A dated mission's departure unknowns (:class:`esail_ocp.indirect.ends.Ends`: the departure
        offset, canonical, and the excess velocity's longitude and latitude [rad]); None otherwise.

    Examples
    --------
    Shoot again from an extremal's own unknowns (canonical units):

    >>> from esail_ocp import Rendezvous, Sail, ShootingGuess, TU_DAYS, solve, solve_indirect
    >>> direct = solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> first = solve_indirect(direct)
    >>> guess = ShootingGuess(lam0=first.lam0, tf=first.tf_days / TU_DAYS, nu=first.nu)
    >>> again = solve_indirect(direct.mission, direct.sail, guess)
    >>> again.status, abs(again.tf_days - first.tf_days) < 1e-6
    ('optimal', True)
    """

    lam0: np.ndarray
    tf: float
    nu: np.ndarray
    source: str = "guess"
    departure_anomaly: float | None = None
    departure_unknowns: np.ndarray | None = None

    def __post_init__(self) -> None:
        lam0 = np.asarray(self.lam0, dtype=float).reshape(-1)
        nu = np.asarray(self.nu, dtype=float).reshape(-1)
        if lam0.size < 1 or not np.all(np.isfinite(lam0)):
            raise ValueError(f"lam0 = {self.lam0!r} is out of range: must be finite numbers, one per state component")
        if not np.all(np.isfinite(nu)):
            raise ValueError(f"nu = {self.nu!r} is out of range: must be finite numbers")
        object.__setattr__(self, "lam0", lam0)
        object.__setattr__(self, "nu", nu)
        tf = _validate.positive("tf", self.tf)
        if tf > MAX_TF:
            raise ValueError(f"tf = {self.tf!r} is out of range: must be in (0, {MAX_TF:g}] (canonical time units)")
        object.__setattr__(self, "tf", tf)
        if self.departure_anomaly is not None:
            object.__setattr__(self, "departure_anomaly", _validate.finite("departure_anomaly", self.departure_anomaly))
        if self.departure_unknowns is not None:
            values = np.asarray(self.departure_unknowns, dtype=float).reshape(-1)
            if not np.all(np.isfinite(values)):
                raise ValueError(f"departure_unknowns = {self.departure_unknowns!r} is out of range: must be finite")
            object.__setattr__(self, "departure_unknowns", values)

    def departure(self) -> np.ndarray:
        """The departure's unknowns: the anomaly, or a dated mission's, or none."""
        if self.departure_anomaly is not None:
            return np.array([self.departure_anomaly])
        return np.zeros(0) if self.departure_unknowns is None else self.departure_unknowns

    def unknowns(self) -> np.ndarray:
        """(lambda(0), tf, nu) and the departure's unknowns last (a free anomaly, or a dated mission's)."""
        return np.concatenate([self.lam0, [self.tf], self.nu, self.departure()])


@dataclass(frozen=True)
class CostateEstimate:
    """Costates estimated from a direct solution's collocation-defect multipliers.

    Attributes
    ----------
    t : ndarray (n,)
        Canonical times of the estimates (the interval midpoints).
    lam : ndarray (n_states, n)
        Estimated costates, scaled and signed so that H = lambda . f = 1 (median over the
        trajectory), the normalisation of the paper's transversality condition.
    scale : float
        Factor applied to the raw multipliers (its sign is the transcription's sign convention).
    guess : ShootingGuess
        lambda(0), tf and nu extrapolated from the estimates.
    """

    t: np.ndarray
    lam: np.ndarray
    scale: float
    guess: ShootingGuess


def costates_from_direct(solution: Solution) -> CostateEstimate:
    """Estimate the costates from the multipliers of the direct solution's defect constraints.

    The multiplier nu_k of the Simpson defect of interval k approximates lambda at the interval
    midpoint times a constant (the objective's scale, OBJECTIVE_SCALE / t_scale here, and the sign convention
    of the NLP Lagrangian). Stationarity of the Lagrangian with respect to tf gives
    sum_k nu_k . f_k dt = OBJECTIVE_SCALE / t_scale, the discrete counterpart of H = 1, so the constant is
    recovered by normalising H = nu . f(x, u) to 1 along the trajectory; the sign comes with it.

    Parameters
    ----------
    solution : Solution
        A successful direct solution.

    Returns
    -------
    CostateEstimate
    """
    if not solution.success:
        raise ValueError(
            f"solution.status = {solution.status!r} ({solution.message}) is out of range: must be 'optimal' to estimate costates"
        )
    raw = np.asarray(solution.defect_multipliers, dtype=float)
    # State and control at the interval midpoints (samples interleave node, midpoint, node ...;
    # a refined solution does so phase by phase), one multiplier column per interval.
    mid = np.flatnonzero(~solution.is_node)
    state = state_model_of(solution.mission)
    n = state.n_states
    if raw.ndim != 2 or raw.shape != (n, mid.size) or raw.shape[1] < 2:
        raise ValueError(
            f"solution.defect_multipliers has shape {raw.shape}: must be (n_states, intervals) = ({n}, {mid.size}) "
            "with >= 2 intervals"
        )
    t_mid = solution.t[mid]
    t_nodes = solution.t[[0, -1]]
    f_mid = sail_dynamics(solution.x[:, mid], solution.u[:, mid], solution.sail, state)
    h_raw = np.sum(raw * f_mid, axis=0)
    h_median = float(np.median(h_raw))
    if not math.isfinite(h_median) or h_median == 0.0:
        raise ValueError(f"solution.defect_multipliers give H = {h_median!r}: must be finite and nonzero to normalise")
    # Linear extrapolation from the first and last two midpoints to t = 0 and t = tf.
    lam0_raw = raw[:, 0] + (raw[:, 0] - raw[:, 1]) * (t_mid[0] - t_nodes[0]) / (t_mid[1] - t_mid[0])
    lamf_raw = raw[:, -1] + (raw[:, -1] - raw[:, -2]) * (t_nodes[-1] - t_mid[-1]) / (t_mid[-1] - t_mid[-2])
    tf = float(t_nodes[-1])
    mission = solution.mission
    ends = Ends(mission)
    free = ends.unknowns_of(mission)
    psi_x, psi_t = _terminal_jacobian(ends, solution.x[:, -1], free, tf)
    nu_raw, *_ = np.linalg.lstsq(psi_x.T, lamf_raw, rcond=None)
    # The free arrival time's condition H + nu . dpsi/dtf = 1 fixes the scale (H = 1 for a target
    # that does not move: docs/method.md, section 22).
    normaliser = h_median + float(nu_raw @ psi_t)
    if not math.isfinite(normaliser) or normaliser == 0.0:
        raise ValueError(f"solution.defect_multipliers give H + nu . dpsi/dtf = {normaliser!r}: must be finite and nonzero")
    scale = 1.0 / normaliser
    lam = scale * raw
    anomaly = mission.departure_anomaly_of(solution.x[:, 0]) if getattr(mission, "free_departure", False) else None
    guess = ShootingGuess(
        lam0=scale * lam0_raw,
        tf=tf,
        nu=scale * nu_raw,
        source=f"direct solution's defect multipliers ({solution.method}, {solution.nodes} nodes)",
        departure_anomaly=anomaly,
        departure_unknowns=free if free.size else None,
    )
    return CostateEstimate(t=t_mid, lam=lam, scale=scale, guess=guess)


def _terminal_jacobian(ends: Ends, xf: np.ndarray, free: np.ndarray, tf: float) -> tuple[np.ndarray, np.ndarray]:
    """(dpsi/dx, dpsi/dtf) of the terminal conditions at ``xf`` (the second zero for a target that does not move)."""
    x = ca.SX.sym("x", state_model_of(ends.mission).n_states)
    t = ca.SX.sym("t")
    psi = ca.vertcat(*ends.terminal(x, ca.DM(free), t))
    jac = ca.Function("psi_x", [x, t], [ca.densify(ca.jacobian(psi, x)), ca.densify(ca.jacobian(psi, t))])(xf, tf)
    return np.asarray(jac[0], dtype=float), np.asarray(jac[1], dtype=float).ravel()


class _Buffered:
    """A CasADi Function of dense numeric inputs and one output, evaluated through its buffer.

    Called from Python with numpy arrays, ``f(y, mode)`` spends about 180 us converting its
    arguments and result for an evaluation of about 3 us (the state-costate right-hand side with
    its STM, some 800 instructions); DOP853 calls it thousands of times per propagation. The buffer
    reads its inputs from, and writes its output into, arrays held here. Not shared between
    threads: one is made per integration.
    """

    def __init__(self, f: ca.Function) -> None:
        # The buffer holds nonzeros only: a sparse argument or result would be read shifted.
        dense = all(f.sparsity_in(i).is_dense() for i in range(f.n_in())) and f.sparsity_out(0).is_dense()
        if f.n_out() != 1 or not dense:
            raise ValueError(f"f = {f.name()!r} is out of range: must have dense inputs and one dense output (see _dense)")
        self._buffer, self._evaluate = f.buffer()
        self._inputs = [np.zeros(f.nnz_in(i)) for i in range(f.n_in())]
        self._output = np.zeros(f.nnz_out(0))
        for i, array in enumerate(self._inputs):
            self._buffer.set_arg(i, memoryview(array))
        self._buffer.set_res(0, memoryview(self._output))

    def __call__(self, *args) -> np.ndarray:
        for array, value in zip(self._inputs, args):
            array[:] = value
        self._evaluate()
        if self._buffer.ret() != 0:  # a failed evaluation must not return the previous result
            self._output[:] = np.nan
        return self._output.copy()  # a new array: the integrator keeps the values it is given


def _dense(f: ca.Function) -> ca.Function:
    """``f`` with a dense output (structural zeros stored), as :class:`_Buffered` reads it."""
    args = [ca.SX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(f.n_in())]
    return ca.Function(f.name(), args, [ca.densify(f(*args)[0] if f.n_out() > 1 else f(*args))])


class _NonFinite(Exception):
    """Raised inside the integrator when the right-hand side is not finite."""


@dataclass(frozen=True)
class _Propagation:
    """One integration of the state-costate system from t = 0 to tf."""

    ok: bool
    message: str
    zf: np.ndarray
    mode_f: ArcMode
    phi_f: np.ndarray | None
    events: tuple  # ((t, kind, mode_after), ...)
    segments: tuple  # ((t0, t1, mode, OdeSolution or None), ...)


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
        y = ca.SX.sym("y", nz + nz * nz)
        mode = ca.SX.sym("mode", 3)
        z_dot, phi_dot = self.system.rhs_stm(y[:nz], ca.reshape(y[nz:], nz, nz), mode)
        self._f_stm = ca.Function("f_stm", [y, mode], [ca.densify(ca.vertcat(z_dot, ca.vec(phi_dot)))])
        self._f = self.system.rhs
        self._f_dense = _dense(self._f)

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

    def end_residual(self, lam0, q, tf, zf, nu, mode_vector, *, jacobian: bool = False):
        """The end conditions (module docstring of :mod:`esail_ocp.indirect.ends`) and, when asked,
        their derivatives in (lambda(0), q, tf, z(tf), nu)."""
        out = [np.asarray(v, dtype=float) for v in self._ends(lam0, q, tf, zf, nu, mode_vector)]
        res = out[0].ravel()
        if not jacobian:
            return res
        size = res.size
        shapes = (self.n, self.n_free, 1, self.nz, self.q)
        return res, [o.reshape(size, m) for o, m in zip(out[1:], shapes)]

    # -- integration -------------------------------------------------------------------------
    def propagate(
        self, lam0: np.ndarray, tf: float, *, stm: bool = False, dense: bool = False, x0: np.ndarray | None = None
    ) -> _Propagation:
        """Integrate from (x0, lam0) over [0, tf], switching arc modes at every event (``x0``: the
        mission's initial state unless given, e.g. :meth:`start_state` of a free departure)."""
        start = self.x0 if x0 is None else x0
        return self.propagate_from(np.concatenate([start, lam0]), tf, stm=stm, dense=dense)

    def propagate_from(self, z0: np.ndarray, duration: float, *, stm: bool = False, dense: bool = False) -> _Propagation:
        """Integrate the state-costate z0 (2 n,) over [0, duration] (the system is autonomous)."""
        n, nz = self.n, self.nz
        tf = duration
        z = np.asarray(z0, dtype=float)
        mode = self.system.mode_of(z[n:nz], z[:n])
        phi = np.eye(nz) if stm else None
        t = 0.0
        events: list = []
        segments: list = []
        while True:
            mvec = mode.as_vector()
            f = _Buffered(self._f_stm if stm else self._f_dense)

            def fun(_t, y, f=f, mvec=mvec):
                value = f(y, mvec)
                if not np.all(np.isfinite(value)):
                    # DOP853 would shrink its step for ever on a NaN right-hand side
                    raise _NonFinite
                return value

            y0 = np.concatenate([z, phi.ravel(order="F")]) if stm else z
            if not np.all(np.isfinite(y0)):
                # e.g. a saltation matrix that overflowed at a nearly grazing switch
                return self._failed(f"non-finite state-costate or variational state at t = {t:.6g}", z, mode, events, segments)
            event_fns = self._event_functions(mode)
            try:
                sol = solve_ivp(fun, (t, tf), y0, method="DOP853", rtol=RTOL, atol=ATOL, events=event_fns, dense_output=dense)
            except _NonFinite:
                return self._failed(
                    f"non-finite state-costate derivative after t = {t:.6g} (e.g. a zero primer vector)",
                    z,
                    mode,
                    events,
                    segments,
                )
            if sol.status == -1:
                return self._failed(f"integration failed at t = {t:.6g}: {sol.message}", z, mode, events, segments)
            fired = [(sol.t_events[i][0], i) for i in range(len(event_fns)) if sol.t_events[i].size]
            if not fired:
                segments.append((t, tf, mode, sol.sol))
                y_end = sol.y[:, -1]
                z = y_end[:nz]
                if stm:
                    phi = y_end[nz:].reshape(nz, nz, order="F")
                return _Propagation(True, "", z, mode, phi, tuple(events), tuple(segments))
            t_event, index = min(fired)
            y_event = sol.y_events[index][0]
            kind = event_fns[index].kind
            segments.append((t, t_event, mode, sol.sol))
            if kind == "limit":
                return self._failed(
                    f"trajectory left {R_LIMITS[0]} < r < {R_LIMITS[1]} AU at t = {t_event:.6g}",
                    y_event[:nz],
                    mode,
                    events,
                    segments,
                )
            new_mode = self.system.next_mode(mode, kind, y_event[n:nz], y_event[:n])
            z = y_event[:nz]
            if stm:
                phi = self._saltation(z, mode, new_mode, kind, y_event[nz:].reshape(nz, nz, order="F"))
                if phi is None:
                    return self._failed(
                        f"the switching function grazes zero at t = {t_event:.6g} (no transversal switch)",
                        z,
                        new_mode,
                        events,
                        segments,
                    )
            events.append((t_event, kind, new_mode))
            if len(events) > MAX_EVENTS:
                return self._failed(f"more than {MAX_EVENTS} control switches (chattering)", z, new_mode, events, segments)
            t, mode = t_event, new_mode

    def _failed(self, message, z, mode, events, segments) -> _Propagation:
        return _Propagation(False, message, np.asarray(z)[: self.nz], mode, None, tuple(events), tuple(segments))

    def _event_functions(self, mode: ArcMode) -> list:
        """Terminal event functions active on arc ``mode``, each with the direction that ends it."""
        sys_, radius, n, nz = self.system, self.state_model.radius, self.n, self.nz
        fns = []

        def make(which, direction, kind):
            def g(_t, y):
                return sys_.event_values(y[n:nz], mode, y[:n])[which]

            g.terminal, g.direction, g.kind = True, direction, kind
            return g

        for which, direction, kind in sys_.events(mode):
            fns.append(make(which, direction, kind))

        def low(_t, y):
            return radius(y[:n]) - R_LIMITS[0]

        def high(_t, y):
            return R_LIMITS[1] - radius(y[:n])

        for g in (low, high):
            g.terminal, g.direction, g.kind = True, -1.0, "limit"
            fns.append(g)
        return fns

    def _saltation(self, z, mode, new_mode, kind, phi) -> np.ndarray:
        """Variational state across a switch: phi+ = phi- + (f+ - f-) (g_z phi-) / (g_z . f-).

        Only where the right-hand side jumps (thrust on/off; a change of cone edge); at a
        saturation event the control, hence f, is continuous and phi passes unchanged.
        """
        if kind == "saturation":
            return phi
        f_minus = np.asarray(self._f(z, mode.as_vector())).ravel()
        f_plus = np.asarray(self._f(z, new_mode.as_vector())).ravel()
        jump = f_plus - f_minus
        if not np.any(jump):
            return phi
        g_z = self.system.event_gradient(z[self.n : self.nz], mode, _EVENT_KINDS.index(kind), z[: self.n])
        rate = float(g_z @ f_minus)  # dg/dt at the event
        if abs(rate) <= 1e-14 * max(1.0, float(np.max(np.abs(g_z)) * np.max(np.abs(f_minus)))):
            return None
        return phi + np.outer(jump, g_z @ phi) / rate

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
        lam0, tf, nu = p[:n], float(p[n]), p[n + 1 : n + 1 + q]
        free = p[n + 1 + q :]
        infeasible = np.full(n + 1 + q + self.n_free, np.inf)
        if not (np.all(np.isfinite(p)) and 0 < tf <= tf_max):
            return (infeasible, None) if jacobian else infeasible
        prop = self.propagate(lam0, tf, stm=jacobian, x0=self.start_state(p))
        if not prop.ok:
            return (infeasible, None) if jacobian else infeasible
        mvec = prop.mode_f.as_vector()
        if not jacobian:
            res = self.end_residual(lam0, free, tf, prop.zf, nu, mvec)
            return res if np.all(np.isfinite(res)) else infeasible
        res, (e_lam0, e_q, e_tf, e_z, e_nu) = self.end_residual(lam0, free, tf, prop.zf, nu, mvec, jacobian=True)
        if not np.all(np.isfinite(res)):
            return infeasible, None
        dz_dtf = np.asarray(self._f(prop.zf, mvec)).ravel()
        columns = [e_lam0 + e_z @ prop.phi_f[:, n : self.nz], e_tf + (e_z @ dz_dtf)[:, None], e_nu]
        if self.n_free:  # x(0) moves with the departure's unknowns
            columns.append(e_q + e_z @ prop.phi_f[:, :n] @ self._start_derivative(p))
        jac = np.hstack(columns)
        if not np.all(np.isfinite(jac)):
            return infeasible, None
        return res, jac

    def newton(
        self,
        p0: np.ndarray,
        *,
        tolerance: float = DEFAULT_TOLERANCE,
        max_iterations: int = DEFAULT_MAX_ITERATIONS,
        tol: float | None = None,
        max_iter: int | None = None,
    ):
        """Damped Newton iteration on the single-shooting equations R(p) = 0 (see :func:`_newton`).

        ``tol`` and ``max_iter`` are the former names of ``tolerance`` and ``max_iterations``
        (still accepted, with a ``DeprecationWarning``).

        Returns
        -------
        (p, max |R(p)|, iterations, message)
        """
        tolerance, max_iterations = _renamed("Shooting.newton", tolerance, max_iterations, tol, max_iter)
        _check_size("p0", p0, self.n + 1 + self.q + self.n_free)
        return _newton(self.residual, p0, self.n, tolerance, max_iterations)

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
        tf, nu = float(P[n + n_cut]), P[n + 1 + n_cut : n + 1 + n_cut + self.q]
        free = P[n + 1 + n_cut + self.q :]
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
            prop = self.propagate_from(starts[k], share * tf, stm=jacobian)
            if not prop.ok:
                return (infeasible, None) if jacobian else infeasible
            mvec = prop.mode_f.as_vector()
            last = k == K - 1
            rows = slice(nz * k, nz * (k + 1)) if not last else slice(n_cut, size)
            if not last:
                res[rows] = prop.zf - cuts[k]
                outer = np.eye(nz)
            elif jacobian:
                res[rows], (e_lam0, e_q, e_tf, outer, e_nu) = self.end_residual(lam0, free, tf, prop.zf, nu, mvec, jacobian=True)
            else:
                res[rows] = self.end_residual(lam0, free, tf, prop.zf, nu, mvec)
            if not jacobian:
                continue
            d_start = outer @ prop.phi_f
            if k == 0:
                jac[rows, 0:n] = d_start[:, n:nz]  # x(0) is fixed (or moves with the departure's unknowns), lambda(0) is free
                if self.n_free:
                    jac[rows, col_free] = d_start[:, :n] @ self._start_derivative(P)
            else:
                jac[rows, n + nz * (k - 1) : n + nz * k] = d_start
            jac[rows, col_tf] = outer @ (np.asarray(self._f(prop.zf, mvec)).ravel() * share)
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
        tolerance: float = DEFAULT_TOLERANCE,
        max_iterations: int = DEFAULT_MAX_ITERATIONS,
        tol: float | None = None,
        max_iter: int | None = None,
    ):
        """Damped Newton iteration on the multiple-shooting equations; as :meth:`newton`."""
        tolerance, max_iterations = _renamed("Shooting.multiple_newton", tolerance, max_iterations, tol, max_iter)

        def residual(P, jacobian=False, tf_max=MAX_TF):
            return self.multiple_residual(P, fractions, jacobian=jacobian, tf_max=tf_max)

        _check_size("P0", P0, self.n + self.nz * (len(fractions) - 2) + 1 + self.q + self.n_free)

        return _newton(residual, P0, self.n + self.nz * (len(fractions) - 2), tolerance, max_iterations)


def _check_size(name: str, p, size: int) -> None:
    """``ValueError`` unless the unknowns ``p`` have ``size`` entries (lambda(0), cuts, tf, nu)."""
    if np.size(p) != size:
        raise ValueError(f"{name} has {np.size(p)} entries: must have {size} (lambda(0), the cuts' z, tf and nu)")


def _renamed(where: str, tolerance, max_iterations, tol, max_iter) -> tuple:
    """``tolerance`` and ``max_iterations``, or the values passed under their former names."""
    if tol is not None and tolerance != DEFAULT_TOLERANCE:
        raise ValueError(
            f"tol = {tol!r} and tolerance = {tolerance!r} both given to {where}: tol is the former name, pass only tolerance"
        )
    if max_iter is not None and max_iterations != DEFAULT_MAX_ITERATIONS:
        raise ValueError(
            f"max_iter = {max_iter!r} and max_iterations = {max_iterations!r} both given to {where}: max_iter is the former "
            "name, pass only max_iterations"
        )
    if tol is not None:
        warnings.warn(f"{where}(tol=...) is now tolerance=...", DeprecationWarning, stacklevel=3)
        tolerance = tol
    if max_iter is not None:
        warnings.warn(f"{where}(max_iter=...) is now max_iterations=...", DeprecationWarning, stacklevel=3)
        max_iterations = max_iter
    return tolerance, max_iterations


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


@dataclass(frozen=True)
class IndirectSolution(TrajectoryResult):
    """Outcome of the indirect (shooting) solve.

    Attributes
    ----------
    status : str
        ``"optimal"`` when the shooting residual fell below ``tolerance``, ``"failed"`` otherwise.
    message : str
        What happened (for a failure: the last attempt's reason and residual).
    mission, sail : object
        The problem that was solved.
    tf_days : float or None
        Flight time of the extremal in days; ``None`` unless ``status == "optimal"``.
    residual : float
        Largest component of the shooting residual at the returned unknowns (canonical).
    iterations : int
        Newton iterations of the successful (or last) attempt.
    solve_time_s : float
        Wall time of all attempts.
    lam0 : ndarray (n_states,)
        Initial costates.
    nu : ndarray (q,)
        The terminal-constraint multipliers.
    departure_anomaly : float or None
        The departure's true anomaly [rad] where it was free (``mission.free_departure``).
    departure_unknowns : ndarray or None
        A dated mission's departure unknowns (:class:`esail_ocp.indirect.ends.Ends`); its
        ``mission`` then carries the extremal's dates (:meth:`esail_ocp.missions.dated.BodyTransfer.solved`).
    t, x, lam, u : ndarray
        Histories (canonical) arc by arc on a grid of ``samples_per_day``; each event time
        appears twice, as the end of one arc and the start of the next, so the jump of the
        control at a switch shows.
    switching, hamiltonian : ndarray
        Switching function of Eq. (28) and H along the extremal.
    events : tuple of (t_days, kind)
        Every control-law event ("switch": thrust on/off; "saturation": steering enters or
        leaves the cone edge; "sign": changes cone edge).
    switch_times_days, coast_arcs_days : tuple
        Thrust on/off times and the coast arcs they bound.
    attempts : tuple of str
        Every attempt made (single shot, continuation steps) with its outcome.
    hint : str
        What to change when the shooting failed; empty otherwise.
    hamiltonian_value : float
        The constant value of H the end conditions fix: 1 - nu . dpsi/dtf (1 for a target that
        does not move; docs/method.md, section 22).

    Examples
    --------
    >>> from esail_ocp import Rendezvous, Sail, solve, solve_indirect
    >>> indirect = solve_indirect(solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)))
    >>> indirect.status, round(indirect.tf_days)  # Mengali et al. 2008: 327 days
    ('optimal', 327)
    >>> indirect.max_hamiltonian_error < 1e-8  # H is constant along an autonomous extremal
    True
    >>> "t_days" in indirect.to_dataframe().columns
    True
    """

    status: str
    message: str
    mission: object
    sail: Sail
    tf_days: float | None
    residual: float
    iterations: int
    solve_time_s: float
    lam0: np.ndarray = field(repr=False)
    nu: np.ndarray = field(repr=False)
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    lam: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)
    switching: np.ndarray = field(repr=False)
    hamiltonian: np.ndarray = field(repr=False)
    events: tuple = ()
    switch_times_days: tuple = ()
    coast_arcs_days: tuple = ()
    attempts: tuple = ()
    hint: str = ""
    departure_anomaly: float | None = None
    departure_unknowns: np.ndarray | None = field(default=None, repr=False)
    hamiltonian_value: float = 1.0
    _dense: tuple = field(default=(), repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.tf_days is not None and not (self.status == "optimal" and math.isfinite(self.tf_days)):
            raise ValueError(f"tf_days = {self.tf_days!r} must be None unless the status is optimal")

    @property
    def max_hamiltonian_error(self) -> float:
        """``max |H - H*|`` along the extremal: H* = 1 - nu . dpsi/dtf from the free-final-time
        transversality (1 for a target that does not move; docs/method.md, section 22), H constant."""
        return float(np.max(np.abs(self.hamiltonian - self.hamiltonian_value))) if self.hamiltonian.size else math.inf

    @property
    def max_abs_lambda_theta(self) -> float:
        """``max |lambda_theta|`` along the extremal (0 for a free final polar angle); NaN in a state
        model without a polar angle."""
        names = state_model_of(self.mission).costate_names
        if "lambda_theta" not in names:
            return math.nan
        return float(np.max(np.abs(self.lam[names.index("lambda_theta")]))) if self.lam.size else math.inf

    def state_at(self, t: np.ndarray) -> np.ndarray:
        """State-costate z (2 n_states, n) at canonical times ``t`` in [0, tf], from the dense output."""
        if not self._dense:
            raise RuntimeError(f"no trajectory: the indirect solve {self.status} ({self.message})")
        t = np.atleast_1d(np.asarray(t, dtype=float))
        nz = 2 * self.x.shape[0]
        out = np.empty((nz, t.size))
        starts = np.array([seg[0] for seg in self._dense])
        index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self._dense) - 1)
        for k in np.unique(index):
            sel = index == k
            t0, t1, _, dense = self._dense[k]
            out[:, sel] = dense(np.clip(t[sel], t0, t1))[:nz]
        return out

    def to_dataframe(self, allow_failed: bool = False) -> pd.DataFrame:
        """Histories in mission units, columns :data:`INDIRECT_COLUMNS` (costates canonical), with
        ``pitch_deg`` after ``throttle`` for a propulsion model that has a pitch (the attitude model)."""
        if not self.success and not allow_failed:
            raise RuntimeError(f"indirect solve failed ({self.message}); pass allow_failed=True to inspect the last shot")
        data = {
            **self._trajectory_columns(),
            **{name: self.lam[k] for k, name in enumerate(state_model_of(self.mission).costate_names)},
            "switching_function": self.switching,
            "hamiltonian": self.hamiltonian,
        }
        return pd.DataFrame(data)

    def _dates(self, ok: bool) -> dict:
        """A dated mission's departure and arrival dates (None unless converged); nothing otherwise."""
        if not getattr(self.mission, "dated", False):
            return {}
        return {
            "departure_date": self.mission.departure_date() if ok else None,
            "arrival_date": self.mission.arrival_date() if ok else None,
        }

    def to_dict(self) -> dict:
        """JSON-ready summary (no histories); numbers are None where they do not exist."""

        def finite(v):
            return float(v) if math.isfinite(v) else None

        ok = self.success
        return {
            "status": self.status,
            "message": self.message,
            "hint": self.hint,
            "tf_days": self.tf_days,
            "residual": finite(self.residual),
            "iterations": self.iterations,
            "switch_times_days": list(self.switch_times_days),
            "coast_arcs_days": [list(arc) for arc in self.coast_arcs_days],
            "max_hamiltonian_error": finite(self.max_hamiltonian_error) if ok else None,
            "max_abs_lambda_theta": finite(self.max_abs_lambda_theta) if ok else None,
            "lambda0": [float(v) for v in self.lam0] if ok else None,
            "departure_anomaly_deg": math.degrees(self.departure_anomaly) if ok and self.departure_anomaly is not None else None,
            **self._dates(ok),
            "solve_time_s": self.solve_time_s,
            "attempts": list(self.attempts),
        }


def _as_guess(guess, shooting: Shooting) -> ShootingGuess:
    if isinstance(guess, ShootingGuess):
        return guess
    if isinstance(guess, IndirectSolution):
        if not guess.success:
            raise ValueError(f"guess = IndirectSolution with status {guess.status!r}: must be optimal")
        return ShootingGuess(
            guess.lam0,
            guess.tf_days / TU_DAYS,
            guess.nu,
            source="indirect solution",
            departure_anomaly=guess.departure_anomaly,
            departure_unknowns=guess.departure_unknowns,
        )
    if isinstance(guess, Solution):
        return costates_from_direct(guess).guess
    raise ValueError(f"guess = {type(guess).__name__} is not supported: must be a Solution, IndirectSolution or ShootingGuess")


def solve_indirect(
    mission,
    sail: Sail | None = None,
    guess=None,
    *,
    neighbour: IndirectSolution | None = None,
    tolerance: float = DEFAULT_TOLERANCE,
    max_iterations: int = DEFAULT_MAX_ITERATIONS,
    samples_per_day: float = 2.0,
    tol: float | None = None,
    max_iter: int | None = None,
) -> IndirectSolution:
    """Solve the minimum-time problem by shooting on the necessary conditions.

    ``solve_indirect(solution)`` takes the mission and the sail from a guess that carries them
    (a direct :class:`Solution` or an :class:`IndirectSolution`); ``solve_indirect(mission, sail,
    guess)`` names them.

    Parameters
    ----------
    mission
        The mission (e.g. :class:`esail_ocp.Rendezvous`), or the guess when it is the only
        argument.
    sail : Sail, optional
        Thrust law and cone half-angle; by default the guess's.
    guess : Solution, IndirectSolution or ShootingGuess
        Initial guess; a direct :class:`Solution` is turned into costates through its defect
        multipliers (:func:`costates_from_direct`).
    neighbour : IndirectSolution, optional
        A solved neighbouring problem (same mission and kappa, another a0 or alpha_max). If the
        single shot from ``guess`` fails, the solve continues from the neighbour's sail to
        ``sail`` in steps, halving the step on failure.
    tolerance : float
        Convergence threshold on the largest residual component (canonical), in (0, 1e-3]; the
        name the refinement and ``solve`` use too.
    max_iterations : int
        Newton iterations per attempt (>= 1).
    samples_per_day : float
        Density of the returned histories (> 0); every event time is included.
    tol, max_iter : optional
        The former names of ``tolerance`` and ``max_iterations``, still accepted (with a
        ``DeprecationWarning``).

    Returns
    -------
    IndirectSolution
        ``status == "failed"`` with ``tf_days = None`` and the final residual when no attempt
        converged; ``attempts`` lists what was tried.

    Examples
    --------
    Earth to Venus (Mengali et al. 2008: 327 days), shot from the direct solution's costate estimates:

    >>> from esail_ocp import Rendezvous, Sail, solve, solve_indirect
    >>> direct = solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> indirect = solve_indirect(direct)
    >>> indirect.status, round(indirect.tf_days)
    ('optimal', 327)
    >>> indirect.residual < 1e-10
    True
    """
    if guess is None and sail is None:  # solve_indirect(solution)
        guess = mission
        mission, sail = getattr(guess, "mission", None), getattr(guess, "sail", None)
        if mission is None or sail is None:
            raise ValueError(
                f"guess = {type(guess).__name__} carries no mission and sail: call solve_indirect(mission, sail, guess)"
            )
    elif guess is None or sail is None:
        raise ValueError("solve_indirect takes (guess) or (mission, sail, guess): got a mission without both sail and guess")
    mission.check_sail(sail)
    tolerance, max_iterations = _renamed("solve_indirect", tolerance, max_iterations, tol, max_iter)
    tol = _validate.in_range("tolerance", tolerance, 0.0, 1e-3, low_open=True)
    max_iter = _validate.integer_at_least("max_iterations", max_iterations, 1)
    samples_per_day = _validate.positive("samples_per_day", samples_per_day)
    if neighbour is not None:
        _check_neighbour(mission, sail, neighbour)
    t_start = time.perf_counter()
    shooting = Shooting(mission, sail)
    start = _as_guess(guess, shooting)
    if start.nu.size != shooting.q:
        raise ValueError(f"guess.nu has {start.nu.size} entries: must have {shooting.q} (one per terminal constraint)")
    if start.lam0.size != shooting.n:
        raise ValueError(f"guess.lam0 has {start.lam0.size} entries: must have {shooting.n} (one per state component)")
    if (start.departure_anomaly is not None) != shooting.free_departure:
        need = "a departure_anomaly (the mission's departure anomaly is free)" if shooting.free_departure else "none"
        raise ValueError(f"guess.departure_anomaly = {start.departure_anomaly!r} is out of range: must be {need}")
    if start.departure().size != shooting.n_free:
        raise ValueError(
            f"guess.departure_unknowns = {start.departure_unknowns!r} is out of range: the mission's departure has "
            f"{shooting.n_free} unknowns ({', '.join(shooting.ends.names) or 'none'})"
        )
    attempts = []
    p, norm, iterations, message = shooting.newton(start.unknowns(), tolerance=tol, max_iterations=max_iter)
    ok, message, prop = _extremal_check(shooting, p, norm, message, tol)
    attempts.append(f"single shot from the {start.source}: {message}")

    if not ok and isinstance(guess, Solution):
        p_m, norm_m, iterations_m, message_m, steps, multiple = _multiple_then_single(shooting, guess, tol, max_iter)
        ok_m, message_m, prop_m = _extremal_check(shooting, p_m, norm_m, message_m, tol)
        attempts.extend(steps if ok_m or norm_m >= tol else [*steps, f"check of that extremal: {message_m}"])
        if ok_m:
            p, norm, iterations, message, ok, prop = p_m, norm_m, iterations_m, message_m, True, prop_m
        elif multiple is not None:
            # The single shot from the multiple-shooting extremal failed: over many revolutions
            # lambda(0) alone is too sensitive. The multiple-shooting extremal itself satisfies
            # the same necessary conditions (continuity at the cuts to tol) and is adopted,
            # after the same check of the control law on every arc.
            P, fractions, norm_ms, iterations_ms = multiple
            prop_ms = _multiple_propagation(shooting, P, fractions)
            violation = _law_violation(prop_ms, shooting.system) if prop_ms.ok else prop_ms.message
            if violation:
                attempts.append(f"the multiple-shooting extremal itself: {violation}")
            else:
                p = shooting.single_unknowns(P, fractions)
                norm, iterations, ok, prop = norm_ms, iterations_ms, True, prop_ms
                message = f"converged (multiple shooting on {len(fractions) - 1} arcs)"
                attempts.append(f"adopted the multiple-shooting extremal ({len(fractions) - 1} arcs, residual {norm_ms:.1e})")

    if not ok and neighbour is not None:
        p_c, norm_c, iterations_c, message_c, steps = _continuation(mission, sail, neighbour, tol, max_iter)
        ok_c, message_c, prop_c = _extremal_check(shooting, p_c, norm_c, message_c, tol)
        attempts.extend(steps if norm_c >= tol or ok_c else [*steps, f"check of that extremal: {message_c}"])
        if norm_c >= tol:
            attempts.append(message_c)
        # Adopt only a converged continuation: a stalled one ends at another sail's problem.
        if ok_c:
            p, norm, iterations, message, ok, prop = p_c, norm_c, iterations_c, message_c, True, prop_c
    elapsed = time.perf_counter() - t_start
    return _package(
        shooting, p, norm, iterations, message, tol, tuple(attempts), elapsed, samples_per_day, _hint(guess), ok, prop
    )


#: Multiple shooting cuts the flight into arcs of about this length [canonical, ~ 58 days] ...
MULTIPLE_SHOOTING_ARC = 1.0
#: ... and into this many arcs at least / at most.
MULTIPLE_SHOOTING_ARCS = (4, 40)


def _multiple_then_single(shooting: Shooting, direct: Solution, tol: float, max_iter: int):
    """Multiple shooting from the direct solution, then a single shot from its lambda(0).

    The fallback when the single shot diverges because the trajectory is too sensitive to
    lambda(0) (typically a long coast arc ended by a slowly rising switching function). The
    direct solution supplies the state and the costate estimate at every cut. The answer is
    kept only if the single shot from the multiple-shooting lambda(0), tf and nu converges too,
    so what is returned is always one integrated extremal.
    """
    estimate = costates_from_direct(direct)
    tf = estimate.guess.tf
    lo, hi = MULTIPLE_SHOOTING_ARCS
    arcs = int(min(hi, max(lo, math.ceil(tf / MULTIPLE_SHOOTING_ARC))))
    fractions = np.linspace(0.0, 1.0, arcs + 1)
    t_cuts = fractions[1:-1] * tf
    x_cuts = np.vstack([np.interp(t_cuts, direct.t, row) for row in direct.x])
    lam_cuts = np.vstack([np.interp(t_cuts, estimate.t, row) for row in estimate.lam])
    P0 = np.concatenate(
        [estimate.guess.lam0, np.vstack([x_cuts, lam_cuts]).T.ravel(), [tf], estimate.guess.nu, estimate.guess.departure()]
    )
    P, norm, iterations, message = shooting.multiple_newton(P0, fractions, tolerance=tol, max_iterations=max_iter)
    steps = [f"multiple shooting on {arcs} arcs from the direct solution: {message}"]
    if norm >= tol:
        return P, norm, iterations, message, steps, None
    multiple = (P, fractions, norm, iterations)
    p0 = shooting.single_unknowns(P, fractions)
    p, norm, iterations_s, message = shooting.newton(p0, tolerance=tol, max_iterations=max_iter)
    steps.append(f"single shot from the multiple-shooting solution: {message}")
    return p, norm, iterations + iterations_s, message, steps, multiple


class _Shifted:
    """A dense output of one multiple-shooting arc, called with flight times."""

    def __init__(self, dense, offset: float) -> None:
        self.dense, self.offset = dense, offset

    def __call__(self, t):
        return self.dense(np.asarray(t, dtype=float) - self.offset)


def _multiple_propagation(shooting: Shooting, P: np.ndarray, fractions: np.ndarray) -> _Propagation:
    """The multiple-shooting extremal as one propagation: each arc from its cut, times shifted."""
    n, nz = shooting.n, shooting.nz
    K = len(fractions) - 1
    n_cut = nz * (K - 1)
    tf = float(P[n + n_cut])
    starts = [np.concatenate([shooting.start_state(P), P[:n]]), *P[n : n + n_cut].reshape(K - 1, nz)]
    events, segments, prop = [], [], None
    for k in range(K):
        offset = float(fractions[k]) * tf
        prop = shooting.propagate_from(starts[k], float(fractions[k + 1] - fractions[k]) * tf, stm=True, dense=True)
        if not prop.ok:
            return prop
        events.extend((t + offset, kind, mode) for t, kind, mode in prop.events)
        segments.extend((t0 + offset, t1 + offset, mode, _Shifted(dense, offset)) for t0, t1, mode, dense in prop.segments)
    return _Propagation(True, "", prop.zf, prop.mode_f, None, tuple(events), tuple(segments))


def _check_neighbour(mission, sail: Sail, neighbour) -> None:
    if not isinstance(neighbour, IndirectSolution) or not neighbour.success:
        raise ValueError(f"neighbour = {type(neighbour).__name__}: must be a converged IndirectSolution")
    if (
        neighbour.sail.kappa != sail.kappa
        or neighbour.sail.law != sail.law
        or type(neighbour.sail) is not type(sail)
        or getattr(neighbour.sail, "pitch_max_deg", None) != getattr(sail, "pitch_max_deg", None)
    ):
        raise ValueError(
            f"neighbour.sail = {neighbour.sail!r} is out of range: must have the thrust law of sail = {sail!r} "
            "(continuation moves a0 and alpha_max only, in one propulsion model)"
        )
    if neighbour.mission != mission:
        raise ValueError(f"neighbour.mission = {neighbour.mission!r} must be the mission being solved, {mission!r}")


def _continuation(mission, sail: Sail, neighbour: IndirectSolution, tol: float, max_iter: int):
    """Walk from the neighbour's sail to ``sail`` along a straight line in (a0, alpha_max).

    Each step starts from a tangent predictor, p(s) + ds dp/ds with dp/ds = -J^-1 dR/ds (dR/ds
    by a finite difference in s), then runs Newton; a failed step is halved, a successful one
    lets the next double. Without the predictor a step as small as 2 % in a0 can move the old
    extremal's switching structure enough (the coast arc vanishes) for Newton to fail.
    """
    a_from, a_to = neighbour.sail.a0_mm_s2, sail.a0_mm_s2
    c_from, c_to = neighbour.sail.alpha_max_deg, sail.alpha_max_deg

    # A model whose cone is not one of its parameters (the attitude model's follows from its
    # pitch limit, which _check_neighbour holds fixed) moves in a0 only.
    cone_is_a_parameter = any(f.name == "alpha_max_deg" and f.init for f in fields(sail))

    def shooting_at(s: float) -> Shooting:
        moved = {"a0_mm_s2": a_from + s * (a_to - a_from)}
        if cone_is_a_parameter:
            moved["alpha_max_deg"] = c_from + s * (c_to - c_from)
        return Shooting(mission, replace(sail, **moved))

    p = _as_guess(neighbour, None).unknowns()
    s, ds, steps = 0.0, 0.25, []
    current = shooting_at(0.0)
    tangent = _tangent(current, shooting_at, s, p)
    norm, iterations, message = math.inf, 0, "not started"
    while s < 1.0:
        s_next = min(1.0, s + ds)
        step = shooting_at(s_next)
        p_try, norm, iterations, message = step.newton(p + (s_next - s) * tangent, tolerance=tol, max_iterations=max_iter)
        steps.append(
            f"continuation to a0 = {step.sail.a0_mm_s2:.6g} mm/s^2, alpha_max = {step.sail.alpha_max_deg:.6g} deg: {message}"
        )
        if norm < tol:
            p, s, ds = p_try, s_next, 2 * ds
            if s < 1.0:
                tangent = _tangent(step, shooting_at, s, p)
        else:
            ds *= 0.5
            if ds < 1.0 / 64:
                return p_try, norm, iterations, f"continuation stalled at step {s:.4g} -> {s_next:.4g}: {message}", steps
    return p, norm, iterations, message, steps


def _tangent(shooting: Shooting, shooting_at, s: float, p: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """dp/ds along the continuation path at a converged point (zeros if it cannot be formed)."""
    res, jac = shooting.residual(p, jacobian=True)
    shifted = shooting_at(min(1.0, s + eps)).residual(p)
    d_res = (shifted - res) / eps
    if jac is None or not np.all(np.isfinite(d_res)):
        return np.zeros_like(p)
    return np.linalg.lstsq(jac, -d_res, rcond=None)[0]


def _extremal_check(shooting: Shooting, p, norm: float, message: str, tol: float):
    """(accepted, message, propagation): the shooting equations converged *and* the control law
    holds on every arc; the propagation (None unless converged) is reused for the histories."""
    if not norm < tol:
        return False, message, None
    prop = shooting.propagate(p[: shooting.n], float(p[shooting.n]), stm=True, dense=True, x0=shooting.start_state(p))
    if not prop.ok:
        return False, f"re-integration failed: {prop.message}", None
    violation = _law_violation(prop, shooting.system)
    if violation:
        return False, f"the shooting equations are solved, but {violation}", None
    free = p[len(p) - shooting.n_free :] if shooting.n_free else np.zeros(0)
    wrong = shooting.ends.violation(free, float(p[shooting.n]), p[: shooting.n])
    if wrong:
        return False, f"the shooting equations are solved, but {wrong}", None
    return True, message, prop


def _package(
    shooting: Shooting, p, norm, iterations, message, tol, attempts, elapsed, samples_per_day, hint, ok, prop
) -> IndirectSolution:
    mission, sail = shooting.mission, shooting.sail
    n = shooting.n
    converged = ok
    tf = float(p[n])
    nu = p[n + 1 : n + 1 + shooting.q]
    anomaly = float(p[-1]) if shooting.free_departure else None
    free = p[len(p) - shooting.n_free :] if shooting.n_free else np.zeros(0)
    dated = None if shooting.free_departure or not shooting.n_free else free.copy()
    if converged and math.isfinite(tf) and tf > 0:
        mission = shooting.ends.solved(free, tf)  # a dated mission with the extremal's dates
    # With the variational equations, as in Newton: the integrator takes the same steps, so the
    # histories are the very trajectory whose residual was driven below tol.
    if prop is None and math.isfinite(tf) and tf > 0:
        prop = shooting.propagate(p[:n], tf, stm=True, dense=True, x0=shooting.start_state(p))
    if prop is None or not prop.ok or not prop.segments:
        empty = np.zeros((0,))
        return IndirectSolution(
            status="failed",
            message=message if not converged else f"re-integration failed: {prop.message if prop else 'tf <= 0'}",
            mission=mission,
            sail=sail,
            tf_days=None,
            residual=norm,
            iterations=iterations,
            solve_time_s=elapsed,
            lam0=p[:n],
            nu=nu,
            t=empty,
            x=np.zeros((n, 0)),
            lam=np.zeros((n, 0)),
            u=np.zeros((shooting.state_model.n_controls, 0)),
            switching=empty,
            hamiltonian=empty,
            attempts=attempts,
            hint=hint,
            departure_anomaly=anomaly,
            departure_unknowns=dated,
        )
    if converged:
        # the residual of exactly this integration
        terminal = shooting.end_residual(p[:n], free, tf, prop.zf, nu, prop.mode_f.as_vector())
        norm = float(np.max(np.abs(terminal)))
        if not norm < tol:
            converged = False
            message = f"re-integration residual {norm:.3e} is above tol = {tol:g}"
    t_parts, z_parts, u_parts = [], [], []
    system = shooting.system
    for t0, t1, mode, dense in prop.segments:
        samples = max(2, int(math.ceil((t1 - t0) * TU_DAYS * samples_per_day)) + 1)
        ts = np.linspace(t0, t1, samples)
        zs = dense(ts)[: 2 * n]
        t_parts.append(ts)
        z_parts.append(zs)
        u_parts.append(system.arc_control(zs[n:], mode, zs[:n]))
    t = np.concatenate(t_parts)
    z = np.hstack(z_parts)
    u = np.hstack(u_parts)
    x, lam = z[:n], z[n:]
    _, _, switching = system.control(lam, x)
    hamiltonian = np.sum(lam * sail_dynamics(x, u, sail, shooting.state_model), axis=0)
    events = tuple((float(te * TU_DAYS), kind) for te, kind, _ in prop.events) if converged else ()
    # H's constant value by the free-final-time condition, H + nu . dpsi/dtf = 1
    hamiltonian_value = 1.0 - float(nu @ _terminal_jacobian(shooting.ends, x[:, -1], free, tf)[1])
    return IndirectSolution(
        status="optimal" if converged else "failed",
        message=message,
        mission=mission,
        sail=sail,
        tf_days=tf * TU_DAYS if converged else None,
        residual=norm,
        iterations=iterations,
        solve_time_s=elapsed,
        lam0=p[:n].copy(),
        nu=nu.copy(),
        t=t,
        x=x,
        lam=lam,
        u=u,
        switching=switching,
        hamiltonian=hamiltonian,
        events=events,
        switch_times_days=tuple(te for te, kind in events if kind == "switch"),
        coast_arcs_days=_coast_arcs(prop, tf) if converged else (),
        attempts=attempts,
        hint="" if converged else hint,
        departure_anomaly=anomaly,
        departure_unknowns=dated,
        hamiltonian_value=hamiltonian_value,
        _dense=tuple((t0, t1, mode, dense) for t0, t1, mode, dense in prop.segments),
    )


#: Samples per day at which a converged extremal is checked against the control law.
LAW_CHECK_PER_DAY = 20.0


def _law_violation(prop: _Propagation, system) -> str:
    """Check every arc against Eqs. (26)-(28) between its events; '' when consistent.

    Events are found from sign changes between integrator steps, so a switching function that
    dips below zero and back within one step would go unseen; this check, on a grid of
    ``LAW_CHECK_PER_DAY`` samples per day, catches such an arc instead of reporting it.
    """
    for t0, t1, mode, dense in prop.segments:
        n = max(50, int(math.ceil((t1 - t0) * TU_DAYS * LAW_CHECK_PER_DAY)))
        ts = np.linspace(t0, t1, n + 2)[1:-1]  # the ends are events, where g = 0
        if ts.size == 0:
            continue
        zs = dense(ts)
        bad = system.law_violation(zs[system.n : 2 * system.n], mode, zs[: system.n])
        if np.any(bad):
            t_bad = float(ts[np.argmax(bad)] * TU_DAYS)
            return (
                f"the control law (Eqs. 26-28) is violated at t = {t_bad:.3f} days on a "
                f"{'thrust' if mode.thrust else 'coast'} arc: an event was missed within one integration step"
            )
    return ""


#: Share of a direct solution's samples with throttle strictly between these values above which
#: it is flagged as having a (nearly) singular arc.
PARTIAL_THROTTLE = (0.05, 0.95)
SINGULAR_SHARE = 0.05


def _hint(guess) -> str:
    """What to try after a failed shooting; names a probable singular arc when the guess shows one."""
    text = (
        "the shooting did not converge: start from a direct solution on a finer mesh (nodes=...), "
        "or pass neighbour= a solved IndirectSolution of a nearby a0 / alpha_max for continuation"
    )
    if isinstance(guess, Solution) and guess.t.size:
        lo, hi = PARTIAL_THROTTLE
        partial = (guess.throttle > lo) & (guess.throttle < hi)
        if partial.mean() > SINGULAR_SHARE:
            days = guess.t_days[partial]
            text += (
                f". The direct solution has intermediate throttle on {partial.sum()} of {partial.size} samples "
                f"(between {days[0]:.0f} and {days[-1]:.0f} days): probably a singular or nearly singular arc (switching "
                "function close to 0 over a long interval), on which the bang-bang law of Eq. (28) does not fix the throttle and this "
                "shooting, which assumes bang-bang arcs, cannot converge"
            )
    return text


def _coast_arcs(prop: _Propagation, tf: float) -> tuple:
    arcs = []
    for t0, t1, mode, _ in prop.segments:
        if mode.thrust:
            continue
        if arcs and abs(arcs[-1][1] - t0 * TU_DAYS) < 1e-12:
            arcs[-1] = (arcs[-1][0], t1 * TU_DAYS)  # a sign/saturation event inside one coast
        else:
            arcs.append((t0 * TU_DAYS, t1 * TU_DAYS))
    return tuple((float(a), float(b)) for a, b in arcs)
