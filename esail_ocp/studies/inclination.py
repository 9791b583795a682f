"""A sweep of the target orbit's inclination with continuation, every point checked by shooting.

The target is a circle of radius ``radius_au`` inclined by i to the ecliptic, the departure the
1 AU circle with its anomaly free (:class:`esail_ocp.missions.transfer.OrbitTransfer`). The first
point scans the departure longitudes (:func:`esail_ocp.direct.transfer.solve_transfer`), which
finds several local optima (a 10-deg plane change has 220.80 and 229.39 days, 4 % apart, and
another at 221.39: docs/method.md, section 16);
the fastest few distinct ones (``families``) are kept. Each next point continues every family from
its solution at the previous point (its trajectory, its departure anomaly and, on the same mesh,
its multipliers: one built problem, the inclination a parameter), and the point's answer is the
fastest family there, so the sweep follows the optima without being tied to the one that was
fastest at the first inclination. A family whose continuation fails is dropped; when every family
fails, or the fastest is not confirmed by the indirect solution (a continued solve can stop on a
nearby solution of the collocation problem that is no extremal: one stopped at 221.05 days at
10 deg, where the extremal is 220.80, with an earlier form of the 3D control), the point is scanned afresh and the scan's families are followed from there;
a point that still fails is recorded and the sweep goes on.
Every converged answer is checked by the indirect solution seeded by its costates
(docs/method.md, sections 8 and 16).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pandas as pd

from esail_ocp import _validate
from esail_ocp.direct import solve
from esail_ocp.direct.transfer import departure_longitude_deg, solve_transfer
from esail_ocp.indirect import solve_indirect
from esail_ocp.missions.orbits import KeplerOrbit
from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG, OrbitTransfer
from esail_ocp.models.esail import Sail
from esail_ocp.options import Execution, SolveOptions, check_nodes
from esail_ocp.studies.tasks import run_chains

#: Largest |direct - indirect| / indirect flight time of a confirmed point (docs/method.md, section 10).
CONFIRMATION_TOLERANCE = 1e-4
#: IPOPT iterations allowed to a continued solve, without retries: one that needs more has lost
#: its family (seen: 3000 iterations and minutes from a 4-deg step), and the point's scan takes over.
CONTINUATION_MAX_ITER = 500
#: Local optima of a scan continued side by side, the fastest first.
DEFAULT_FAMILIES = 3
#: Two optima whose flight times differ by less than this (relative) are one: a scan finds each
#: optimum of a circular target twice, 180 deg apart (the problem's symmetry), and several
#: starts descend to one optimum.
SAME_OPTIMUM = 1e-6


@dataclass(frozen=True)
class InclinationPoint:
    """One inclination of :func:`inclination_sweep`; flight times in days, None where not converged.

    ``start`` is ``"scan"``, ``"continuation"`` or ``"rescan"`` (the continued answer was not
    confirmed by the indirect solution, and a scan of this point replaced it); ``family_tf_days``
    the flight time of every family of optima at this point (None where its continuation failed),
    the answer the fastest.
    """

    inclination_deg: float
    status: str
    message: str
    tf_days: float | None
    departure_longitude_deg: float | None
    iterations: int
    start: str
    family_tf_days: tuple
    indirect_status: str
    indirect_tf_days: float | None
    relative_difference_tf: float | None

    @property
    def confirmed(self) -> bool:
        """The direct flight time agrees with the indirect one to :data:`CONFIRMATION_TOLERANCE`."""
        return self.relative_difference_tf is not None and abs(self.relative_difference_tf) <= CONFIRMATION_TOLERANCE


@dataclass(frozen=True)
class InclinationSweep:
    """The result of :func:`inclination_sweep`: one :class:`InclinationPoint` per inclination, in order.

    Attributes
    ----------
    points : tuple of InclinationPoint
        One per inclination, in the order swept.
    a0_mm_s2, alpha_max_deg : float
        The sail's acceleration at 1 AU [mm/s^2] and thrust cone [deg].
    radius_au : float
        The target circles' radius [AU].

    Examples
    --------
    Built by :func:`inclination_sweep` (minutes of solves, skipped here):

    >>> from esail_ocp import inclination_sweep
    >>> result = inclination_sweep([5.0, 10.0])  # doctest: +SKIP
    >>> len(result.points), result.success  # doctest: +SKIP
    (2, True)
    >>> "confirmed" in result.to_dataframe().columns  # doctest: +SKIP
    True
    """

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
    def success(self) -> bool:
        """Every point confirmed and the flight time increasing: what the sweep must show."""
        return self.all_confirmed and self.increasing

    @property
    def increasing(self) -> bool:
        """The flight time increases strictly with the inclination over the converged points."""
        tf = [p.tf_days for p in self.points if p.tf_days is not None]
        return len(tf) >= 2 and bool(np.all(np.diff(tf) > 0))


def _confirmed(check: tuple) -> bool:
    """Whether a :func:`_checked` result confirms the direct solution."""
    return check[2] is not None and abs(check[2]) <= CONFIRMATION_TOLERANCE


def _checked(solution) -> tuple:
    """(indirect status, its tf_days, relative difference) of a direct ``solution``."""
    if not solution.success:
        return "not_attempted", None, None
    indirect = solve_indirect(solution)
    if not indirect.success:
        return indirect.status, None, None
    return indirect.status, indirect.tf_days, (solution.tf_days - indirect.tf_days) / indirect.tf_days


def _distinct(solutions: list, limit: int) -> list:
    """The fastest ``limit`` of the converged ``solutions``, one per optimum (:data:`SAME_OPTIMUM`)."""
    kept = []
    for solution in sorted((s for s in solutions if s is not None and s.success), key=lambda s: s.tf_days):
        if all(abs(solution.tf_days - k.tf_days) > SAME_OPTIMUM * k.tf_days for k in kept):
            kept.append(solution)
    return kept[:limit]


@dataclass(frozen=True)
class InclinationOptions:
    """How :func:`inclination_sweep` solves and follows its points.

    Parameters
    ----------
    longitudes_deg : sequence of float
        Departure longitudes the first point (and any point whose continuations all fail) is
        scanned from.
    nodes : int, optional
        Mesh points of every solve (default: the solver's automatic mesh; in [11, 4001], :func:`esail_ocp.options.check_nodes`).
    families : int
        Distinct local optima of a scan continued side by side (>= 1).
    verbose : bool
        Print each point as it is done.

    Examples
    --------
    >>> from esail_ocp import InclinationOptions
    >>> InclinationOptions(longitudes_deg=(0.0, 90.0)).families
    3
    """

    longitudes_deg: tuple = DEFAULT_DEPARTURE_LONGITUDES_DEG
    nodes: int | None = None
    families: int = DEFAULT_FAMILIES
    verbose: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "longitudes_deg", tuple(self.longitudes_deg))
        if self.nodes is not None:
            object.__setattr__(self, "nodes", check_nodes(self.nodes))
        object.__setattr__(self, "families", _validate.integer_at_least("families", self.families, 1))


def inclination_sweep(
    inclinations_deg,
    sail: Sail | None = None,
    *,
    radius_au: float = 1.0,
    options: InclinationOptions | None = None,
    execution: Execution | None = None,
) -> InclinationSweep:
    """Minimum-time transfers from the 1 AU circle to a circle of each inclination, by continuation.

    Parameters
    ----------
    inclinations_deg : sequence of float
        The target's inclinations [deg], each in (0, 180], swept in the order given (continuation
        works best in small steps).
    sail : Sail, optional
        The E-sail (default ``Sail(1.0, 30.0)``: 1 mm/s^2, a 30-deg cone).
    radius_au : float
        The target circle's radius [AU].
    options : InclinationOptions, optional
        The scans' departure longitudes, the mesh, the families followed and the printing.
    execution : Execution, optional
        Where the sweep runs (:func:`esail_ocp.studies.tasks.run_chains`): it is one continuation
        chain, so serially (default) or, given a scheduler, as Dask tasks; ``progress`` shows a
        bar over the inclinations. It writes no table (``out`` is refused): its families cannot
        be resumed from one.

    Returns
    -------
    InclinationSweep
        Every point, each checked by the indirect solution.

    Examples
    --------
    From the 1 AU circle to circles inclined by 5 and 10 deg (minutes of solves, skipped here):

    >>> from esail_ocp import InclinationOptions, Sail, inclination_sweep
    >>> result = inclination_sweep([5.0, 10.0], Sail(1.0, 30.0), options=InclinationOptions(families=1))  # doctest: +SKIP
    >>> result.increasing  # a larger plane change takes longer  # doctest: +SKIP
    True

    An inclination out of (0, 180] deg is refused at once:

    >>> inclination_sweep([0.0])
    Traceback (most recent call last):
    ...
    ValueError: inclinations_deg = 0.0 is out of range: ...
    """
    options = InclinationOptions() if options is None else options
    execution = Execution() if execution is None else execution
    sail = Sail(1.0, 30.0) if sail is None else sail
    if execution.out is not None:
        raise ValueError(
            f"out = {str(execution.out)!r} is out of range: an inclination sweep writes no table (its families cannot be resumed)"
        )
    values = [_validate.in_range("inclinations_deg", v, 0.0, 180.0, low_open=True) for v in inclinations_deg]
    if not values:
        raise ValueError(f"inclinations_deg = {inclinations_deg!r} is out of range: must name at least one inclination")
    radius = _validate.positive("radius_au", radius_au)
    points: list = [None] * len(values)

    def record(k: int, point: InclinationPoint) -> None:
        points[k] = point

    step = functools.partial(_inclination_step, (sail, radius, options))
    run_chains(step, values, [list(range(len(values)))], record, execution, "inclination")
    return InclinationSweep(tuple(points), float(sail.a0_mm_s2), float(sail.alpha_max_deg), radius)


def _inclination_step(context: tuple, inclination: float, followed):
    """One inclination: its point, and the families the next one continues."""
    sail, radius, options = context
    nodes, families = options.nodes, options.families
    followed = [] if followed is None else followed
    mission = OrbitTransfer(KeplerOrbit(radius, 0.0, inclination, name=f"circle at {inclination:g} deg"))
    continued = [
        solve(
            mission.with_departure_longitude(departure_longitude_deg(f)),
            sail,
            SolveOptions(nodes=nodes, ipopt_options={"max_iter": CONTINUATION_MAX_ITER}, retries=False),
            guess=f,
        )
        for f in followed
    ]
    found, start = _distinct(continued, families), "continuation"
    if found:
        family_tf = tuple(c.tf_days for c in continued)
        solution = found[0]
        check = _checked(solution)
    if not found or not _confirmed(check):
        # no family continued, or the fastest is not an extremal: scan this point afresh
        scanned = solve_transfer(mission, sail, SolveOptions(nodes=nodes), longitudes_deg=options.longitudes_deg)
        from_scan = _distinct([s.solution for s in scanned.starts], families)
        scan_check = _checked(from_scan[0]) if from_scan else None
        # the scan's answer unless the continued one is the faster of two unconfirmed answers
        if from_scan and (not found or _confirmed(scan_check) or from_scan[0].tf_days < solution.tf_days):
            solution, found, start, check = from_scan[0], from_scan, "scan" if not found else "rescan", scan_check
            family_tf = tuple(f.tf_days for f in found)
        elif not found:
            solution, start, check = scanned, "scan", _checked(scanned)
            family_tf = ()
    status, indirect_tf, difference = check
    point = InclinationPoint(
        inclination,
        solution.status,
        solution.message,
        solution.tf_days,
        departure_longitude_deg(solution) if solution.success else None,
        solution.iterations,
        start,
        family_tf,
        status,
        indirect_tf,
        difference,
    )
    if options.verbose:
        print(
            f"  i = {inclination:g} deg ({start}): tf = {point.tf_days} days, indirect {point.indirect_tf_days}, "
            f"families {point.family_tf_days}",
            flush=True,
        )
    return point, found
