"""Orbit-to-orbit transfers with a free departure anomaly: one-line conveniences over :func:`esail_ocp.solve`.

A minimum-time transfer between two orbits has local optima in the departure longitude (a
10-degree plane change of the 1 AU circle has optima several per cent apart, docs/method.md,
section 16). :func:`esail_ocp.solve` therefore starts an :class:`~esail_ocp.OrbitTransfer` at
several departure longitudes from the target's ascending node (its ``start_longitudes_deg``, by
default 0, 30, ..., 330 deg: :class:`~esail_ocp.missions.transfer.LongitudeStart`), each held
there then released, and keeps the fastest. :func:`solve_transfer` is that call with the
longitudes given as an argument.
"""

from __future__ import annotations

from dataclasses import replace

from esail_ocp.direct.multistart import solve
from esail_ocp.missions.transfer import OrbitTransfer
from esail_ocp.options import SolveOptions
from esail_ocp.solution import Solution


def departure_longitude_deg(solution: Solution) -> float:
    """The departure longitude [deg, 0-360) of a transfer's solution, from the target's node.

    Parameters
    ----------
    solution : Solution
        A solved :class:`~esail_ocp.OrbitTransfer`.

    Returns
    -------
    float
    """
    mission = solution.mission
    return mission.departure_longitude_of(mission.departure_anomaly_of(solution.x[:, 0]))


def solve_transfer(mission, sail, options: SolveOptions | None = None, *, longitudes_deg=None) -> Solution:
    """:func:`esail_ocp.solve` of an orbit transfer started at ``longitudes_deg`` (a convenience).

    Parameters
    ----------
    mission : esail_ocp.missions.transfer.OrbitTransfer
        The transfer; with a fixed departure anomaly it is solved once.
    sail : Sail
        The propulsion model.
    options : SolveOptions, optional
        As for :func:`esail_ocp.solve` (``refine`` refines the fastest start alone).
    longitudes_deg : sequence of float, optional
        Departure longitudes of the starts [deg] from the target's ascending node
        (:attr:`OrbitTransfer.start_longitudes_deg`; by default the mission's own).

    Returns
    -------
    Solution
        The fastest converged start's solution, with ``starts`` listing every start
        (:class:`~esail_ocp.direct.multistart.StartResult`).

    Examples
    --------
    A 10-deg plane change of the 1 AU circle, from two departure longitudes:

    >>> from esail_ocp import KeplerOrbit, OrbitTransfer, Sail, solve_transfer
    >>> mission = OrbitTransfer(KeplerOrbit(a_au=1.0, e=0.0, i_deg=10.0))
    >>> best = solve_transfer(mission, Sail(a0_mm_s2=1.0, alpha_max_deg=30.0), longitudes_deg=(0.0, 90.0))
    >>> best.status, len(best.starts)
    ('optimal', 2)
    """
    if not isinstance(mission, OrbitTransfer):
        raise ValueError(f"mission = {mission!r} is out of range: must be an OrbitTransfer (a departure orbit to scan)")
    if longitudes_deg is not None and not mission.free_departure:
        raise ValueError(
            f"longitudes_deg = {longitudes_deg!r} is out of range: the mission's departure anomaly is fixed "
            "(given, or the problem is symmetric in it), so there is nothing to scan"
        )
    if longitudes_deg is not None:
        mission = replace(mission, start_longitudes_deg=longitudes_deg)
    return solve(mission, sail, options)
