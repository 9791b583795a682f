"""Where the shooting starts: its unknowns and their estimate from a direct solution.

Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28). The shooting's unknowns are the initial
costates lambda(0), the flight time tf, one multiplier nu_i per terminal constraint and the
departure's unknowns (:mod:`esail_ocp.indirect.ends`); :class:`ShootingGuess` holds them. A
direct solution's collocation-defect multipliers approximate the costates (docs/method.md,
section 8), normalised by the free-final-time condition (section 22):
:func:`costates_from_direct` turns them into a guess.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from esail_ocp import _validate
from esail_ocp.indirect.ends import Ends
from esail_ocp.models.polar import sail_dynamics
from esail_ocp.models.state_model import state_model_of
from esail_ocp.solution import Solution

#: Longest flight time accepted in a guess [canonical, ~ 318 years]; beyond it an integration
#: would take minutes and no E-sail mission of interest lasts that long.
MAX_TF = 2000.0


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
    anomaly = mission.departure_anomaly_of(solution.x[:, 0]) if mission.ends().free_anomaly else None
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
