"""Orbit-to-orbit transfers with a free departure anomaly: several starts, the fastest kept.

A minimum-time transfer between two orbits has local optima in the departure longitude (a
10-degree plane change of the 1 AU circle has optima several per cent apart, docs/method.md,
section 16), so one solve from one first guess proves nothing. :func:`solve_transfer` starts at
several departure longitudes from the target's ascending node (by default 0, 30, ..., 330 deg).
Each start is two solves: the transfer with the departure held at the start's longitude (a
well-posed problem from the mission's first guess), then the departure anomaly released from that
solution, so that it descends to the local optimum nearest the start. Solved directly from a
first guess with the anomaly free, IPOPT's first large steps carry every start of the 10-degree
plane change into one optimum, and miss a faster one 4 % away (docs/method.md, section 16). The
fastest converged answer is kept and every start is listed with what it found: its
fixed-departure flight time, the longitude it converged to, its flight time, or IPOPT's failure.
A failed start is recorded and the scan goes on.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from esail_ocp import _validate
from esail_ocp.direct.solver import solve
from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG
from esail_ocp.solution import Solution


@dataclass(frozen=True)
class DepartureStart:
    """One start of :func:`solve_transfer`.

    Attributes
    ----------
    start_longitude_deg : float
        Where the first guess departed, from the target's ascending node [deg].
    status, message : str
        The direct solve's status and IPOPT's message.
    tf_days : float or None
        Its flight time where it converged.
    departure_longitude_deg : float or None
        The departure longitude it converged to [deg, 0-360), where it converged.
    fixed_tf_days : float or None
        The flight time with the departure held at the start's longitude (None where that solve
        failed; the released solve then starts from the mission's first guess).
    solution : Solution or None
        The start's answer (its local optimum, to continue from: :mod:`esail_ocp.studies.inclination`).
    """

    start_longitude_deg: float
    status: str
    message: str
    tf_days: float | None
    departure_longitude_deg: float | None
    fixed_tf_days: float | None = None
    solution: Solution | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {
            "start_longitude_deg": self.start_longitude_deg,
            "status": self.status,
            "message": self.message,
            "tf_days": self.tf_days,
            "departure_longitude_deg": self.departure_longitude_deg,
            "fixed_tf_days": self.fixed_tf_days,
        }


def departure_longitude_deg(solution: Solution) -> float:
    """The departure longitude [deg, 0-360) of a transfer's solution, from the target's node."""
    mission = solution.mission
    return mission.departure_longitude_of(mission.departure_anomaly_of(solution.x[:, 0]))


#: IPOPT's barrier update for the release from a fixed-departure solution: the adaptive update
#: stays next to its start (the monotone one's first large barrier parameter throws it into
#: another optimum, as in the refinement: :data:`esail_ocp.direct.refine.REFINE_IPOPT_OPTIONS`).
RELEASE_IPOPT_OPTIONS = {"mu_strategy": "adaptive"}
#: IPOPT iterations allowed to each solve of a start, without the solver's retries: a start is
#: one of several, and one that has not converged by then is recorded as failed rather than
#: retried for minutes (the held solves of the measured cases took at most 472 iterations, the
#: releases that converged 190; docs/method.md, section 16).
START_MAX_ITER = 500


def _solve_start(mission, sail, longitude: float, options: dict) -> tuple:
    """(fixed-departure solution, released solution) of the start at ``longitude`` [deg]."""
    user = dict(options.get("ipopt_options") or {})
    capped = {**options, "retries": options.get("retries", False), "ipopt_options": {"max_iter": START_MAX_ITER, **user}}
    fixed = solve(mission.fixed_at_longitude(longitude), sail, **capped)
    free = mission.with_departure_longitude(longitude)
    if fixed.success:
        release = {**capped, "guess": fixed, "ipopt_options": {**RELEASE_IPOPT_OPTIONS, **capped["ipopt_options"]}}
        return fixed, solve(free, sail, **release)
    # without a fixed-departure solution: the anomaly free from the first guess
    return fixed, solve(free, sail, **capped)


def solve_transfer(mission, sail, *, longitudes_deg=None, **solve_options) -> Solution:
    """The fastest of the direct solves of ``mission`` started at each departure longitude.

    Parameters
    ----------
    mission : esail_ocp.missions.transfer.OrbitTransfer
        The transfer; with a fixed departure anomaly it is solved once, as :func:`esail_ocp.solve`
        would.
    sail : Sail
        The propulsion model.
    longitudes_deg : sequence of float, optional
        Departure longitudes of the first guesses [deg] from the target's ascending node
        (:meth:`OrbitTransfer.departure_anomaly_at`); by default
        :data:`esail_ocp.missions.transfer.DEFAULT_DEPARTURE_LONGITUDES_DEG`.
    **solve_options
        Passed to :func:`esail_ocp.solve` for every start (``nodes``, ``ipopt_options``, ...).
        With ``refine=True`` (and optionally ``tolerance``) the fastest start alone is refined
        (:func:`esail_ocp.direct.refine.refine`).

    Returns
    -------
    Solution
        The fastest converged start's solution (re-simulated, as every answer of ``solve``), or
        its :class:`~esail_ocp.direct.refined.RefinedSolution` (the start in ``.plain``), with
        ``starts`` listing every start (:class:`DepartureStart`); if none converged, the first
        start's failure with that list.

    Examples
    --------
    A 10-deg plane change of the 1 AU circle, from two departure longitudes:

    >>> from esail_ocp import KeplerOrbit, OrbitTransfer, Sail, solve_transfer
    >>> mission = OrbitTransfer(KeplerOrbit(a_au=1.0, e=0.0, i_deg=10.0))
    >>> best = solve_transfer(mission, Sail(a0_mm_s2=1.0, alpha_max_deg=30.0), longitudes_deg=(0.0, 90.0))
    >>> best.status, len(best.starts)
    ('optimal', 2)
    """
    options = dict(solve_options)
    refined = options.pop("refine", False)
    if not isinstance(refined, bool):
        raise ValueError(f"refine = {refined!r} is out of range: must be True or False")
    tolerance = options.pop("tolerance", None)
    if tolerance is not None and not refined:
        raise ValueError(f"tolerance = {tolerance!r} is out of range: it applies only with refine=True")
    if not hasattr(mission, "with_departure_longitude"):
        raise ValueError(f"mission = {mission!r} is out of range: must be an OrbitTransfer (a departure orbit to scan)")
    if not mission.free_departure:
        if longitudes_deg is not None:
            raise ValueError(
                f"longitudes_deg = {longitudes_deg!r} is out of range: the mission's departure anomaly is fixed "
                "(given, or the problem is symmetric in it), so there is nothing to scan"
            )
        return solve(mission, sail, **solve_options)
    if refined:
        from esail_ocp.direct.refine import _require_esail
        from esail_ocp.options import REFINE_TOLERANCE, RefineOptions

        _require_esail(sail, mission)
        refine_options = RefineOptions(
            tolerance=REFINE_TOLERANCE if tolerance is None else tolerance, ipopt_options=options.get("ipopt_options")
        )
    if longitudes_deg is None:
        longitudes = DEFAULT_DEPARTURE_LONGITUDES_DEG
    elif np.ndim(longitudes_deg) != 1 or np.size(longitudes_deg) == 0:
        raise ValueError(f"longitudes_deg = {longitudes_deg!r} is out of range: must be a sequence of at least one angle")
    else:
        longitudes = tuple(longitudes_deg)
    longitudes = tuple(_validate.finite("longitudes_deg", v, "finite angles in degrees") for v in longitudes)
    starts, best, first = [], None, None
    for longitude in longitudes:
        fixed, solution = _solve_start(mission, sail, longitude, options)
        first = first or solution
        found = departure_longitude_deg(solution) if solution.success else None
        starts.append(
            DepartureStart(longitude, solution.status, solution.message, solution.tf_days, found, fixed.tf_days, solution)
        )
        if solution.success and (best is None or solution.tf_days < best.tf_days):
            best = solution
    if best is None:
        return replace(first, starts=tuple(starts))
    best = replace(best, starts=tuple(starts))
    if not refined:
        return best
    from esail_ocp.direct.refine import refine

    return replace(refine(best, refine_options), starts=tuple(starts))
