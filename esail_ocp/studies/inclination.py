"""A sweep of the target orbit's inclination with continuation, every point checked by shooting.

The target is a circle of radius ``radius_au`` inclined by i to the ecliptic, the departure the
1 AU circle with its anomaly free (:class:`esail_ocp.missions.transfer.OrbitTransfer`). The first
point scans the departure longitudes (:func:`esail_ocp.direct.transfer.solve_transfer`) and keeps
the fastest; each next point starts from the previous solution (its trajectory, its departure
anomaly and, on the same mesh, its multipliers: one built problem, the inclination a parameter),
so the sweep follows one family of optima. A point whose continued solve fails is scanned afresh;
a point that still fails is recorded and the sweep goes on. Every converged point is checked by
the indirect solution seeded by its costates (docs/method.md, sections 8 and 16).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from esail_ocp import _validate
from esail_ocp.direct.solver import solve
from esail_ocp.direct.transfer import departure_longitude_deg, solve_transfer
from esail_ocp.indirect import solve_indirect
from esail_ocp.missions.orbits import KeplerOrbit
from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG, OrbitTransfer
from esail_ocp.models.esail import Sail

#: Largest |direct - indirect| / indirect flight time of a confirmed point (docs/method.md, section 10).
CONFIRMATION_TOLERANCE = 1e-4


@dataclass(frozen=True)
class InclinationPoint:
    """One inclination of :func:`inclination_sweep`; flight times in days, None where not converged."""

    inclination_deg: float
    status: str
    message: str
    tf_days: float | None
    departure_longitude_deg: float | None
    iterations: int
    start: str
    indirect_status: str
    indirect_tf_days: float | None
    relative_difference_tf: float | None

    @property
    def confirmed(self) -> bool:
        """The direct flight time agrees with the indirect one to :data:`CONFIRMATION_TOLERANCE`."""
        return self.relative_difference_tf is not None and abs(self.relative_difference_tf) <= CONFIRMATION_TOLERANCE


@dataclass(frozen=True)
class InclinationSweep:
    """The result of :func:`inclination_sweep`: one :class:`InclinationPoint` per inclination, in order."""

    points: tuple
    a0_mm_s2: float
    alpha_max_deg: float
    radius_au: float

    def to_dataframe(self) -> pd.DataFrame:
        """One row per inclination, with a ``confirmed`` column."""
        rows = [{**vars(p), "confirmed": p.confirmed} for p in self.points]
        return pd.DataFrame(rows)

    @property
    def all_confirmed(self) -> bool:
        """Every point converged and was confirmed by the indirect solution."""
        return all(p.confirmed for p in self.points)

    @property
    def increasing(self) -> bool:
        """The flight time increases strictly with the inclination over the converged points."""
        tf = [p.tf_days for p in self.points if p.tf_days is not None]
        return len(tf) >= 2 and bool(np.all(np.diff(tf) > 0))


def _checked(solution) -> tuple:
    """(indirect status, its tf_days, relative difference) of a direct ``solution``."""
    if not solution.success:
        return "not_attempted", None, None
    indirect = solve_indirect(solution)
    if not indirect.success:
        return indirect.status, None, None
    return indirect.status, indirect.tf_days, (solution.tf_days - indirect.tf_days) / indirect.tf_days


def inclination_sweep(
    inclinations_deg,
    *,
    a0_mm_s2: float = 1.0,
    alpha_max_deg: float = 30.0,
    radius_au: float = 1.0,
    longitudes_deg=DEFAULT_DEPARTURE_LONGITUDES_DEG,
    nodes: int | None = None,
) -> InclinationSweep:
    """Minimum-time transfers from the 1 AU circle to a circle of each inclination, by continuation.

    Parameters
    ----------
    inclinations_deg : sequence of float
        The target's inclinations [deg], each in (0, 180], swept in the order given (continuation
        works best in small steps).
    a0_mm_s2, alpha_max_deg : float
        The E-sail (:class:`esail_ocp.Sail`).
    radius_au : float
        The target circle's radius [AU].
    longitudes_deg : sequence of float
        Departure longitudes the first point (and any point whose continuation fails) is scanned from.
    nodes : int, optional
        Mesh points of every solve (default: the solver's automatic mesh).

    Returns
    -------
    InclinationSweep
    """
    values = [_validate.in_range("inclinations_deg", v, 0.0, 180.0, low_open=True) for v in inclinations_deg]
    if not values:
        raise ValueError(f"inclinations_deg = {inclinations_deg!r} is out of range: must name at least one inclination")
    radius = _validate.positive("radius_au", radius_au)
    sail = Sail(a0_mm_s2, alpha_max_deg)
    points, previous = [], None
    for inclination in values:
        mission = OrbitTransfer(KeplerOrbit(radius, 0.0, inclination, name=f"circle at {inclination:g} deg"))
        solution, start = None, "scan"
        if previous is not None:
            continued = mission.with_departure_longitude(departure_longitude_deg(previous))
            solution, start = solve(continued, sail, guess=previous, nodes=nodes), "continuation"
        if solution is None or not solution.success:
            solution, start = solve_transfer(mission, sail, longitudes_deg=longitudes_deg, nodes=nodes), "scan"
        status, indirect_tf, difference = _checked(solution)
        found = departure_longitude_deg(solution) if solution.success else None
        points.append(
            InclinationPoint(
                inclination,
                solution.status,
                solution.message,
                solution.tf_days,
                found,
                solution.iterations,
                start,
                status,
                indirect_tf,
                difference,
            )
        )
        previous = solution if solution.success else previous
    return InclinationSweep(tuple(points), float(a0_mm_s2), float(alpha_max_deg), radius)
