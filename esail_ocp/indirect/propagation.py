"""The state-costate system integrated from t = 0, arc by arc, with every control-law event located.

Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28). Within one arc mode of the control law
(:mod:`esail_ocp.indirect.pmp`) the right-hand side is smooth; scipy's DOP853 (rtol = atol =
1e-12) integrates it up to the first event (thrust on/off, steering free/saturated, a change of
cone edge), where the next arc mode starts. With the variational equations the state transition
matrix crosses each switch by the saltation matrix, which gives the shooting its exact Jacobian
(:mod:`esail_ocp.indirect.shooting`). A multiple-shooting extremal, arcs integrated from their
cuts, is joined into one propagation here too.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from esail_ocp.indirect.pmp import ArcMode, PMPSystem

#: Integration tolerances (relative and absolute, canonical units).
RTOL = 1e-12
ATOL = 1e-12
#: More control-law events than this along one trajectory is reported as a failure (chattering).
MAX_EVENTS = 400
#: Outside these Sun distances [AU] a shot is abandoned (a diverging costate guess).
R_LIMITS = (0.02, 100.0)

_EVENT_KINDS = ("switch", "saturation", "sign")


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


class Propagator:
    """The state-costate system of a sail (:class:`esail_ocp.indirect.pmp.PMPSystem`), integrated
    arc by arc from any state-costate (the system is autonomous).

    Parameters
    ----------
    system : PMPSystem
        The sail's state-costate system in the mission's state model.
    """

    def __init__(self, system: PMPSystem) -> None:
        self.system = system
        self.state_model = system.state_model
        #: States n; the state-costate z has 2 n components and its STM (2 n)^2.
        self.n = system.n
        self.nz = nz = 2 * self.n
        y = ca.SX.sym("y", nz + nz * nz)
        mode = ca.SX.sym("mode", 3)
        z_dot, phi_dot = system.rhs_stm(y[:nz], ca.reshape(y[nz:], nz, nz), mode)
        self._f_stm = ca.Function("f_stm", [y, mode], [ca.densify(ca.vertcat(z_dot, ca.vec(phi_dot)))])
        self._f = system.rhs
        self._f_dense = _dense(self._f)

    def derivative(self, z: np.ndarray, mode_vector) -> np.ndarray:
        """z' (2 n,) at state-costate ``z`` on the arc mode ``mode_vector`` (:meth:`ArcMode.as_vector`)."""
        return np.asarray(self._f(z, mode_vector)).ravel()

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

    def propagate_arcs(self, starts, fractions: np.ndarray, tf: float) -> _Propagation:
        """A multiple-shooting extremal as one propagation: arc k from the state-costate
        ``starts[k]`` over [fractions[k], fractions[k + 1]] tf, its times shifted to flight times."""
        events, segments, prop = [], [], None
        for k in range(len(fractions) - 1):
            offset = float(fractions[k]) * tf
            prop = self.propagate_from(starts[k], float(fractions[k + 1] - fractions[k]) * tf, stm=True, dense=True)
            if not prop.ok:
                return prop
            events.extend((t + offset, kind, mode) for t, kind, mode in prop.events)
            segments.extend((t0 + offset, t1 + offset, mode, _Shifted(dense, offset)) for t0, t1, mode, dense in prop.segments)
        return _Propagation(True, "", prop.zf, prop.mode_f, None, tuple(events), tuple(segments))


class _Shifted:
    """A dense output of one multiple-shooting arc, called with flight times."""

    def __init__(self, dense, offset: float) -> None:
        self.dense, self.offset = dense, offset

    def __call__(self, t):
        return self.dense(np.asarray(t, dtype=float) - self.offset)
