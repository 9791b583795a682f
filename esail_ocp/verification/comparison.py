"""Direct versus indirect: how far apart are the two answers to the same problem?

The direct (collocation) solution and the indirect (shooting) extremal are independent
computations; their differences in flight time, trajectory, costates and switching structure
are what a user should look at before trusting either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from esail_ocp.constants import TU_DAYS
from esail_ocp.indirect import CostateEstimate, IndirectSolution, costates_from_direct
from esail_ocp.models.state_model import state_model_of
from esail_ocp.solution import Solution
from esail_ocp.verification.resimulation import position_difference_km, velocity_difference_m_s

#: A costate whose largest value along the indirect extremal is below this share of the largest
#: costate is zero there (lambda_theta with a free final polar angle: constant, and 0 at tf by
#: transversality, so it is the shooting residual, ~1e-10): its relative difference is not formed.
ZERO_COSTATE = 1e-6

#: Columns of :meth:`Comparison.to_dataframe`.
COMPARISON_COLUMNS = ("quantity", "unit", "direct", "indirect", "difference")


def switch_times_from_coast_arcs(coast_arcs_days, tf_days: float) -> tuple:
    """Thrust on/off times [days] bounding the coast arcs, excluding departure and arrival."""
    times = []
    for start, end in coast_arcs_days:
        times.extend(t for t in (start, end) if 1e-9 * tf_days < t < tf_days * (1 - 1e-9))
    return tuple(float(t) for t in times)


@dataclass(frozen=True)
class Comparison:
    """Differences between a direct solution and an indirect extremal of the same problem.

    Attributes
    ----------
    direct : Solution
        The direct solution compared.
    indirect : IndirectSolution
        The indirect extremal it is compared with.
    tf_direct_days, tf_indirect_days : float
        The two flight times.
    tf_difference_days : float
        indirect - direct.
    relative_difference_tf : float
        (indirect - direct) / direct.
    t_days : ndarray (m,)
        Direct sample times where the trajectories are compared (clipped to the shorter tf).
    position_difference_km, velocity_difference_m_s : ndarray (m,)
        Distance and speed between the two trajectories at ``t_days``.
    max_position_difference_km, max_velocity_difference_m_s : float
        Their maxima.
    costate_difference : dict
        For every costate that does not vanish along the extremal (planar polar: lambda_r,
        lambda_vr, lambda_vtheta): ``max |estimate - extremal| / max |extremal|``, the estimate being
        the direct solution's normalised defect multipliers.
    lambda_theta_estimate_max : float
        ``max |lambda_theta|`` of the direct estimate (0 in exact arithmetic); NaN in a state model
        without a polar angle.
    switch_times_direct_days, switch_times_indirect_days : tuple
        Thrust on/off times of each.
    max_switch_time_difference_days : float or None
        Largest difference of matching switch times; None when the structures differ.
    coast_arcs_direct_days, coast_arcs_indirect_days : tuple of (start, end)
        The coast arcs [days] of each solution.
    costates : CostateEstimate
        The direct costate estimate itself (for plotting).

    Examples
    --------
    >>> from esail_ocp import Rendezvous, Sail, compare, solve, solve_indirect
    >>> direct = solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> check = compare(direct, solve_indirect(direct))
    >>> table = check.to_dataframe()  # one row per quantity
    >>> table.iloc[0]["quantity"]
    'flight time'
    >>> check.max_position_difference_km < 1e4  # the trajectories agree to well under 0.001 AU
    True
    """

    direct: Solution = field(repr=False)
    indirect: IndirectSolution = field(repr=False)
    tf_direct_days: float
    tf_indirect_days: float
    tf_difference_days: float
    relative_difference_tf: float
    t_days: np.ndarray = field(repr=False)
    position_difference_km: np.ndarray = field(repr=False)
    velocity_difference_m_s: np.ndarray = field(repr=False)
    max_position_difference_km: float
    max_velocity_difference_m_s: float
    costate_difference: dict
    lambda_theta_estimate_max: float
    switch_times_direct_days: tuple
    switch_times_indirect_days: tuple
    max_switch_time_difference_days: float | None
    coast_arcs_direct_days: tuple
    coast_arcs_indirect_days: tuple
    costates: CostateEstimate = field(repr=False)

    @property
    def same_structure(self) -> bool:
        """True when both have the same number of thrust switches."""
        return len(self.switch_times_direct_days) == len(self.switch_times_indirect_days)

    def to_dataframe(self) -> pd.DataFrame:
        """The comparison as a table: one row per quantity, columns :data:`COMPARISON_COLUMNS`."""
        nan = math.nan
        rows = [
            ("flight time", "days", self.tf_direct_days, self.tf_indirect_days, self.tf_difference_days),
            ("flight time, relative difference", "-", nan, nan, self.relative_difference_tf),
            ("max position difference", "km", nan, nan, self.max_position_difference_km),
            ("max velocity difference", "m/s", nan, nan, self.max_velocity_difference_m_s),
        ]
        for name, value in self.costate_difference.items():
            rows.append((f"max {name} difference, relative", "-", nan, nan, value))
        if math.isfinite(self.lambda_theta_estimate_max):
            rows.append(
                ("max |lambda_theta|", "canonical", self.lambda_theta_estimate_max, self.indirect.max_abs_lambda_theta, nan)
            )
        n = max(len(self.switch_times_direct_days), len(self.switch_times_indirect_days))
        for k in range(n):
            d = self.switch_times_direct_days[k] if k < len(self.switch_times_direct_days) else nan
            i = self.switch_times_indirect_days[k] if k < len(self.switch_times_indirect_days) else nan
            rows.append((f"switch {k + 1}", "days", d, i, i - d))
        n = max(len(self.coast_arcs_direct_days), len(self.coast_arcs_indirect_days))
        for k in range(n):
            d = _length(self.coast_arcs_direct_days, k)
            i = _length(self.coast_arcs_indirect_days, k)
            rows.append((f"coast arc {k + 1} length", "days", d, i, i - d))
        return pd.DataFrame(rows, columns=list(COMPARISON_COLUMNS))

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        return {
            "tf_direct_days": self.tf_direct_days,
            "tf_indirect_days": self.tf_indirect_days,
            "tf_difference_days": self.tf_difference_days,
            "relative_difference_tf": self.relative_difference_tf,
            "max_position_difference_km": self.max_position_difference_km,
            "max_velocity_difference_m_s": self.max_velocity_difference_m_s,
            "costate_difference": dict(self.costate_difference),
            "switch_times_direct_days": list(self.switch_times_direct_days),
            "switch_times_indirect_days": list(self.switch_times_indirect_days),
            "max_switch_time_difference_days": self.max_switch_time_difference_days,
            "coast_arcs_direct_days": [list(a) for a in self.coast_arcs_direct_days],
            "coast_arcs_indirect_days": [list(a) for a in self.coast_arcs_indirect_days],
        }


def _length(arcs, k: int) -> float:
    return arcs[k][1] - arcs[k][0] if k < len(arcs) else math.nan


def compare(direct: Solution, indirect: IndirectSolution) -> Comparison:
    """Compare a direct solution with the indirect extremal of the same problem.

    Parameters
    ----------
    direct : Solution
        A successful direct solution.
    indirect : IndirectSolution
        A successful indirect solution of the same mission and sail.

    Returns
    -------
    Comparison
        Use ``.to_dataframe()`` for the table, :func:`esail_ocp.plotting.plot_comparison` for the
        costates and the switching function.

    Examples
    --------
    >>> from esail_ocp import Rendezvous, Sail, compare, solve, solve_indirect
    >>> direct = solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> check = compare(direct, solve_indirect(direct))
    >>> abs(check.relative_difference_tf) < 1e-4  # the acceptance criterion (docs/method.md, section 10)
    True
    """
    if not direct.success:
        raise ValueError(f"direct.status = {direct.status!r} ({direct.message}) is out of range: must be 'optimal' to compare")
    if not indirect.success:
        raise ValueError(
            f"indirect.status = {indirect.status!r} ({indirect.message}) is out of range: must be 'optimal' to compare"
        )
    if direct.mission != indirect.mission or direct.sail != indirect.sail:
        raise ValueError(
            f"direct and indirect solve different problems: direct.mission = {direct.mission!r}, "
            f"direct.sail = {direct.sail!r}, but indirect.mission = {indirect.mission!r}, indirect.sail = {indirect.sail!r}"
        )
    tf_d, tf_i = float(direct.tf_days), float(indirect.tf_days)

    # Trajectories at the direct samples, within the shorter of the two flight times.
    t = np.minimum(direct.t, tf_i / TU_DAYS)
    state = state_model_of(direct.mission)
    n = state.n_states
    z = indirect.state_at(t)
    dpos = position_difference_km(direct.x, z[:n], state)
    dvel = velocity_difference_m_s(direct.x, z[:n], state)

    estimate = costates_from_direct(direct)
    lam_i = indirect.state_at(estimate.t)[n:]
    costate_difference = {}
    scale = float(np.max(np.abs(lam_i)))
    for k, name in enumerate(state.costate_names):
        # at most the shooting's own residual, or a tiny share of the costates: zero along the extremal
        if np.max(np.abs(lam_i[k])) <= max(ZERO_COSTATE * scale, 10.0 * indirect.residual):
            continue  # a costate that vanishes along the extremal (a free angle's): no relative difference
        costate_difference[name] = float(np.max(np.abs(estimate.lam[k] - lam_i[k])) / np.max(np.abs(lam_i[k])))

    sw_d = switch_times_from_coast_arcs(direct.coast_arcs_days, tf_d)
    sw_i = indirect.switch_times_days
    max_sw = float(np.max(np.abs(np.subtract(sw_d, sw_i)))) if sw_d and len(sw_d) == len(sw_i) else None
    return Comparison(
        direct=direct,
        indirect=indirect,
        tf_direct_days=tf_d,
        tf_indirect_days=tf_i,
        tf_difference_days=tf_i - tf_d,
        relative_difference_tf=(tf_i - tf_d) / tf_d,
        t_days=t * TU_DAYS,
        position_difference_km=dpos,
        velocity_difference_m_s=dvel,
        max_position_difference_km=float(np.max(dpos)),
        max_velocity_difference_m_s=float(np.max(dvel)),
        costate_difference=costate_difference,
        lambda_theta_estimate_max=(
            float(np.max(np.abs(estimate.lam[state.costate_names.index("lambda_theta")])))
            if "lambda_theta" in state.costate_names
            else math.nan
        ),
        switch_times_direct_days=sw_d,
        switch_times_indirect_days=tuple(sw_i),
        max_switch_time_difference_days=max_sw,
        coast_arcs_direct_days=tuple(direct.coast_arcs_days),
        coast_arcs_indirect_days=tuple(indirect.coast_arcs_days),
        costates=estimate,
    )
