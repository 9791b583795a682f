"""The indirect solution and how a shooting's outcome becomes one.

:class:`IndirectSolution` holds the extremal of Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28):
its unknowns, its histories arc by arc with every control-law event, H along it and what was
tried. Before a solution of the shooting equations is accepted its re-integration is checked
against the control law (Eqs. 26-28) between the events and against the departure's own
conditions (:mod:`esail_ocp.indirect.ends`); a failed shooting names what to try next, and a
probable singular arc when the direct guess shows one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from esail_ocp.constants import TU_DAYS
from esail_ocp.indirect.costates import _terminal_jacobian
from esail_ocp.indirect.pmp import COSTATE_NAMES
from esail_ocp.indirect.propagation import _Propagation
from esail_ocp.indirect.shooting import Shooting
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import sail_dynamics
from esail_ocp.models.state_model import state_model_of
from esail_ocp.options import IndirectOptions
from esail_ocp.solution import Solution, TrajectoryResult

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
        if not self.mission.ends().dated:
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


@dataclass(frozen=True)
class _Outcome:
    """What the shooting's attempts ended with, as :func:`_package` turns it into a result.

    ``p`` are the single-shooting unknowns kept, ``norm`` max |R(p)|, ``iterations`` and
    ``message`` the Newton iterations and outcome of the attempt kept, ``ok`` whether its
    extremal passed :func:`_extremal_check` and ``prop`` that check's propagation (None unless
    ok); ``attempts`` every attempt's line and ``elapsed`` the wall time of them all [s].
    """

    p: np.ndarray
    norm: float
    iterations: int
    message: str
    ok: bool
    prop: _Propagation | None
    attempts: tuple = ()
    elapsed: float = 0.0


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


def _package(shooting: Shooting, outcome: _Outcome, options: IndirectOptions, hint: str) -> IndirectSolution:
    """The :class:`IndirectSolution` of ``outcome``: its histories on a grid of
    ``options.samples_per_day`` (re-integrated unless the outcome carries its propagation), its
    residual that of exactly this integration, ``hint`` reported when it failed."""
    mission, sail = shooting.mission, shooting.sail
    p, norm, iterations, message, prop = outcome.p, outcome.norm, outcome.iterations, outcome.message, outcome.prop
    attempts, elapsed, tol = outcome.attempts, outcome.elapsed, options.tolerance
    n = shooting.n
    converged = outcome.ok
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
        terminal = shooting.end_residual(p, prop.zf, prop.mode_f.as_vector())
        norm = float(np.max(np.abs(terminal)))
        if not norm < tol:
            converged = False
            message = f"re-integration residual {norm:.3e} is above tol = {tol:g}"
    t_parts, z_parts, u_parts = [], [], []
    system = shooting.system
    for t0, t1, mode, dense in prop.segments:
        samples = max(2, int(math.ceil((t1 - t0) * TU_DAYS * options.samples_per_day)) + 1)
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
