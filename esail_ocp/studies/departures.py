"""Departure-date scans and the best departure to many targets.

:func:`scan_departures`: the flight time against the departure date over a window (a few synodic
periods), the date fixed at each point of a grid. At each date every family found so far is
continued from its solution at the previous date (turned to depart from where the origin now is,
:func:`esail_ocp.missions.phasing.phased_guess`), and a fresh start from the orbit-to-orbit optimum
(:func:`esail_ocp.direct.dated.orbit_to_orbit`) may begin a new family: local optima are followed
as :mod:`esail_ocp.studies.families` follows those of Fig. 13, up to :data:`MAX_FAMILIES`, and
every candidate is checked by the indirect solution. The window is cut into stretches run as
independent tasks (:mod:`esail_ocp.studies.tasks`: serially, on every core or on Dask, as an
:class:`esail_ocp.options.Execution` says); a family is followed within its stretch. With an
``out`` file, the table is written whole after every stretch and a stopped scan resumes at the
dates it lacks.

:func:`best_departures`: for each of many targets, the best departure date in a window and its
flight time (:func:`esail_ocp.direct.dated.solve_dated`), one task per target, as one table;
:func:`nearest_asteroids` picks targets from the shipped MPC catalogue by a stated rule.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from esail_ocp import _validate
from esail_ocp.direct import solve
from esail_ocp.direct.dated import orbit_to_orbit, solve_dated
from esail_ocp.direct.transfer import solve_transfer
from esail_ocp.io import check_table_path, read_table, write_table
from esail_ocp.missions.dated import BodyTransfer, body_transfer, check_step
from esail_ocp.missions.ephemeris import body_ephemeris, format_date, parse_date
from esail_ocp.missions.phasing import phased_guess
from esail_ocp.missions.transfer import OrbitTransfer
from esail_ocp.options import Execution, SolveOptions
from esail_ocp.solution import Solution
from esail_ocp.studies.tasks import run_tasks

if TYPE_CHECKING:
    from esail_ocp.data.table import Catalogue

#: Families followed at once (the slowest dropped).
MAX_FAMILIES = 3
#: Candidates closer than this (relative flight time) are one optimum found twice.
SAME_OPTIMUM_REL_TF = 1e-6
#: IPOPT iterations allowed to a continuation and to a fresh start: a family that has ceased to
#: exist should fail quickly (as :data:`esail_ocp.studies.families.CONTINUATION_MAX_ITER`).
CANDIDATE_MAX_ITER = 400
#: The columns of a scan's table.
SCAN_COLUMNS = (
    "departure_date",
    "depart_days",
    "family",
    "status",
    "message",
    "tf_days",
    "arrival_date",
    "final_state_error",
    "indirect_status",
    "tf_indirect_days",
    "relative_difference_tf",
    "best",
)


@dataclass(frozen=True)
class DepartureScan:
    """The flight time against the departure date (:func:`scan_departures`).

    Attributes
    ----------
    mission : BodyTransfer
        The mission scanned (its window).
    table : pandas.DataFrame
        One row per date and family (:data:`SCAN_COLUMNS`): ``best`` marks the fastest at its date;
        a date where nothing converged has one row with status ``"failed"``.
    reference_tf_days : float
        The orbit-to-orbit minimum between the bodies' orbits (no phasing).
    best_solution : Solution or None
        The fastest point's direct solution (None when resumed without solving it, or none converged).

    Examples
    --------
    Built by :func:`scan_departures` (the scan, many solves, is skipped here):

    >>> from esail_ocp import Sail, body_transfer, scan_departures
    >>> scan = scan_departures(body_transfer("earth", "mars", "2030-01-01", window_days=60), Sail(1.0, 20.0))  # doctest: +SKIP
    >>> scan.table["departure_date"].nunique()  # one date every 10 days, both ends included  # doctest: +SKIP
    7
    >>> sorted(scan.scan_list()[0])  # doctest: +SKIP
    ['departure_date', 'status', 'tf_days']
    """

    mission: BodyTransfer
    table: pd.DataFrame
    reference_tf_days: float
    best_solution: Solution | None = field(default=None, repr=False)

    def best(self) -> dict | None:
        """The fastest converged row, or None."""
        ok = self.table[self.table["status"] == "optimal"]
        return None if ok.empty else ok.loc[ok["tf_days"].idxmin()].to_dict()

    def to_dataframe(self) -> pd.DataFrame:
        """The table (a copy)."""
        return self.table.copy()

    def scan_list(self) -> list[dict]:
        """One ``{departure_date, tf_days, status}`` per date (its fastest family): the command line's ``scan``."""
        out = []
        for day, rows in self.table.groupby("depart_days", sort=True):
            ok = rows[rows["status"] == "optimal"]
            row = ok.loc[ok["tf_days"].idxmin()] if not ok.empty else rows.iloc[0]
            tf = float(row["tf_days"]) if row["status"] == "optimal" else None
            out.append({"departure_date": format_date(float(day)), "tf_days": tf, "status": str(row["status"])})
        return out


def _same(a: Solution, b: Solution) -> bool:
    return abs(a.tf_days - b.tf_days) <= SAME_OPTIMUM_REL_TF * b.tf_days


def _candidate_row(day: float, family: int, solution: Solution, indirect: bool) -> dict:
    row = {
        "departure_date": format_date(day),
        "depart_days": day,
        "family": family,
        "status": solution.status,
        "message": solution.message,
        "tf_days": solution.tf_days,
        "arrival_date": solution.mission.arrival_date(),
        "final_state_error": solution.verification.final_state_error,
        "indirect_status": None,
        "tf_indirect_days": math.nan,
        "relative_difference_tf": math.nan,
        "best": False,
    }
    if indirect:
        from esail_ocp.indirect import solve_indirect

        extremal = solve_indirect(solution)
        row["indirect_status"] = extremal.status
        if extremal.success:
            row["tf_indirect_days"] = extremal.tf_days
            row["relative_difference_tf"] = (extremal.tf_days - solution.tf_days) / solution.tf_days
    return row


def _scan_stretch(task: tuple) -> tuple[list, Solution | None]:
    """The rows of one stretch of dates, families followed from date to date; and its fastest solution."""
    mission, sail, reference, days, indirect, first_family = task
    options = SolveOptions(retries=False, ipopt_options={"max_iter": CANDIDATE_MAX_ITER})
    families: dict[int, Solution] = {}
    next_family = first_family
    rows, fastest = [], None
    for day in days:
        fixed = mission.at_date(day)
        candidates = []
        for family, previous in families.items():
            solution = solve(fixed, sail, options, guess=phased_guess(mission, previous, day))
            if solution.success:
                candidates.append((family, solution))
        fresh = solve(fixed, sail, options, guess=phased_guess(mission, reference, day))
        if fresh.success and not any(_same(fresh, s) for _, s in candidates):
            candidates.append((next_family, fresh))
            next_family += 1
        kept = []
        for family, solution in sorted(candidates, key=lambda c: c[1].tf_days):
            if not any(_same(solution, s) for _, s in kept):  # two families merged: the older id kept
                kept.append((family, solution))
        kept = kept[:MAX_FAMILIES]
        families = dict(kept)
        if not kept:
            rows.append(
                {
                    **{k: None for k in SCAN_COLUMNS},
                    "departure_date": format_date(day),
                    "depart_days": day,
                    "status": "failed",
                    "message": fresh.message,
                    "tf_days": math.nan,
                    "best": False,
                }
            )
            continue
        for k, (family, solution) in enumerate(kept):
            rows.append({**_candidate_row(day, family, solution, indirect), "best": k == 0})
        if fastest is None or kept[0][1].tf_days < fastest.tf_days:
            fastest = kept[0][1]
    return rows, fastest


#: Families of one stretch are numbered from its index times this.
FAMILY_BLOCK = 1000


@dataclass(frozen=True)
class ScanOptions:
    """How :func:`scan_departures` checks its candidates and cuts its window.

    Parameters
    ----------
    indirect : bool
        Check every candidate by the indirect solution (default).
    stretches : int, optional
        How many stretches the window is cut into: by default one serially (the families are then
        followed across the whole window), else one per worker (>= 1).

    Examples
    --------
    >>> from esail_ocp import ScanOptions
    >>> ScanOptions(stretches=4).indirect
    True
    """

    indirect: bool = True
    stretches: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.indirect, bool):
            raise ValueError(f"indirect = {self.indirect!r} is out of range: must be True or False")
        if self.stretches is not None:
            object.__setattr__(self, "stretches", _validate.integer_at_least("stretches", self.stretches, 1))


def scan_departures(
    mission: BodyTransfer,
    sail,
    *,
    step_days: float = 10.0,
    reference: Solution | None = None,
    options: ScanOptions | None = None,
    execution: Execution | None = None,
) -> DepartureScan:
    """The minimum flight time at each departure date of ``mission``'s window (module docstring).

    Parameters
    ----------
    mission : BodyTransfer
        A mission with a window (``window_days > 0``): its dates are scanned, each fixed.
    sail : Sail
        The propulsion model.
    step_days : float
        The grid's step [days], in [:data:`MIN_STEP_DAYS`, window] (:func:`check_step`).
    reference : Solution, optional
        The orbit-to-orbit optimum (:func:`esail_ocp.direct.dated.orbit_to_orbit`), computed if not given.
    options : ScanOptions, optional
        The indirect check (on by default) and the stretches the window is cut into.
    execution : Execution, optional
        Where the stretches run (:func:`esail_ocp.studies.tasks.run_tasks`; default serially).
        Its ``out``: a CSV or Parquet file of the table, written whole after every stretch; if
        it exists, its dates are kept and the scan resumes at the others.

    Returns
    -------
    DepartureScan
        One row per date and family of optima, with the orbit-to-orbit reference.

    Examples
    --------
    A scan of two months of departures to Mars (minutes of solves, skipped here):

    >>> from esail_ocp import ScanOptions, Sail, body_transfer, scan_departures
    >>> mission = body_transfer("earth", "mars", "2030-01-01", window_days=60)
    >>> scan = scan_departures(mission, Sail(1.0, 20.0), step_days=20.0, options=ScanOptions(indirect=False))  # doctest: +SKIP
    >>> sorted(scan.table["departure_date"].unique())  # doctest: +SKIP
    ['2030-01-01T00:00:00', '2030-01-21T00:00:00', '2030-02-10T00:00:00', '2030-03-02T00:00:00']

    Only a window can be scanned:

    >>> scan_departures(body_transfer("earth", "mars", "2030-01-01"), Sail(1.0, 20.0))
    Traceback (most recent call last):
    ...
    ValueError: mission = ... is out of range: must be a BodyTransfer with a window (window_days > 0)
    """
    options = ScanOptions() if options is None else options
    execution = Execution() if execution is None else execution
    if not isinstance(mission, BodyTransfer) or not mission.free_date:
        raise ValueError(f"mission = {mission!r} is out of range: must be a BodyTransfer with a window (window_days > 0)")
    step = check_step("step_days", step_days, mission.window_days)
    if reference is None:
        reference = orbit_to_orbit(mission, sail)
    if not reference.success:
        raise RuntimeError(f"the orbit-to-orbit reference failed ({reference.message}): no scan without its guesses")
    days = mission.depart_days + np.arange(0.0, mission.window_days + 1e-9, step)
    done = pd.DataFrame(columns=list(SCAN_COLUMNS))
    out = execution.out
    if out is not None:
        out = check_table_path("out", out)
        if out.exists() and out.stat().st_size > 0:
            done = read_table(out, "out")
            missing = [c for c in ("depart_days", "tf_days", "status") if c not in done.columns]
            if missing:
                raise ValueError(f"out = {str(out)!r} holds another table: it has no column(s) {missing}")
            done = _readable_rows(done, "depart_days", out)
    todo = [float(d) for d in days if not np.any(np.isclose(done["depart_days"].astype(float), d, atol=1e-6))]
    count = options.stretches or (1 if execution.backend == "serial" else (execution.workers or _cores()))
    pieces = [list(p) for p in np.array_split(np.array(todo), min(count, max(len(todo), 1))) if len(p)]
    tasks = [(mission, sail, reference, piece, options.indirect, (k + 1) * FAMILY_BLOCK) for k, piece in enumerate(pieces)]
    tables = [done] if not done.empty else []
    best = [None]

    def record(_index: int, result) -> None:
        rows, fastest = result
        tables.append(pd.DataFrame(rows, columns=list(SCAN_COLUMNS)))
        if fastest is not None and (best[0] is None or fastest.tf_days < best[0].tf_days):
            best[0] = fastest
        if out is not None:
            write_table(_sorted(tables), out)

    run_tasks(_scan_stretch, tasks, record, execution, "scan")
    table = _sorted(tables) if tables else pd.DataFrame(columns=list(SCAN_COLUMNS))
    return DepartureScan(mission, table, reference.tf_days, best[0])


def _sorted(tables: list) -> pd.DataFrame:
    frames = [t for t in tables if not t.empty]
    if not frames:
        return pd.DataFrame(columns=list(SCAN_COLUMNS))
    table = pd.concat(frames, ignore_index=True)
    return table.sort_values(["depart_days", "tf_days"], kind="stable").reset_index(drop=True)


def _readable_rows(table: pd.DataFrame, key: str, out) -> pd.DataFrame:
    """The rows of a resumed table with a status and a ``key`` (a number for ``depart_days``); a
    :class:`~esail_ocp.studies.sweep.ResumeWarning` says how many others are solved again."""
    from esail_ocp.studies.sweep import ResumeWarning

    status = table["status"] if "status" in table.columns else pd.Series(None, index=table.index)
    good = status.map(lambda v: isinstance(v, str) and bool(v.strip()))
    if key == "depart_days":
        good &= np.isfinite(pd.to_numeric(table[key], errors="coerce"))
    else:
        good &= table[key].notna()  # a designation may read as a number: any value names a target
    if good.all():
        return table
    import warnings

    warnings.warn(
        f"out = {str(out)!r}: {int((~good).sum())} row(s) could not be read: solved again, the {int(good.sum())} other rows kept",
        ResumeWarning,
        stacklevel=3,
    )
    kept = table[good].copy()
    if key == "depart_days":
        kept[key] = kept[key].astype(float)
    return kept


def _cores() -> int:
    import os

    return os.cpu_count() or 1


# -- many targets ---------------------------------------------------------------------------

#: The departure longitudes of the orbit-to-orbit reference per target in :func:`best_departures`:
#: four (against :func:`esail_ocp.direct.transfer.solve_transfer`'s twelve), the reference only
#: seeds the dated solves' phasing.
TARGET_REFERENCE_LONGITUDES_DEG = (0.0, 90.0, 180.0, 270.0)
#: IPOPT iterations allowed to each solve of a target's dated starts, without retries.
TARGET_MAX_ITER = 500
#: The columns of :func:`best_departures`' table.
TARGET_COLUMNS = (
    "target",
    "status",
    "message",
    "tf_days",
    "departure_date",
    "arrival_date",
    "orbit_to_orbit_tf_days",
    "final_state_error",
    "solve_s",
)


def _best_departure(task: tuple) -> dict:
    """One target's row of :func:`best_departures`."""
    origin, target, depart, window_days, sail = task
    t0 = time.perf_counter()
    row = dict.fromkeys(TARGET_COLUMNS)
    row["target"] = target
    try:
        mission = body_transfer(origin, target, depart, window_days=window_days)
        middle = mission.depart_days + 0.5 * mission.window_days
        departure, arrival = mission.orbits_at(middle)
        reference = solve_transfer(
            OrbitTransfer(target=arrival, departure=departure), sail, longitudes_deg=TARGET_REFERENCE_LONGITUDES_DEG
        )
        row["orbit_to_orbit_tf_days"] = reference.tf_days
        # one target of many: a start that has not converged in TARGET_MAX_ITER iterations is
        # recorded as failed rather than retried for minutes
        capped = SolveOptions(retries=False, ipopt_options={"max_iter": TARGET_MAX_ITER})
        solution = solve_dated(mission, sail, capped, reference=reference) if reference.success else reference
    except ValueError as exc:  # the target's input is out of range
        row.update(status="invalid", message=" ".join(str(exc).split()))
        row["solve_s"] = time.perf_counter() - t0
        return row
    row.update(status=solution.status, message=solution.message, tf_days=solution.tf_days)
    if solution.success:
        row.update(
            departure_date=solution.mission.departure_date(),
            arrival_date=solution.mission.arrival_date(),
            final_state_error=solution.verification.final_state_error,
        )
    row["solve_s"] = time.perf_counter() - t0
    return row


def best_departures(
    targets,
    sail,
    *,
    origin: str = "earth",
    depart: str = "2030-01-01",
    window_days: float = 800.0,
    execution: Execution | None = None,
) -> pd.DataFrame:
    """The best departure date in a window and its flight time, for each target.

    Parameters
    ----------
    targets : sequence of str
        Bodies (planets, or designations of the shipped MPC catalogue).
    sail : Sail
        The propulsion model.
    origin : str
        The departure body (a planet or a designation).
    depart : str
        The window's start (ISO date, TDB).
    window_days : float
        The window's length [days], > 0.
    execution : Execution, optional
        Where the targets run, one task each (:func:`esail_ocp.studies.tasks.run_tasks`; default
        serially). Its ``out``: a CSV or Parquet table written whole after every target; if it
        exists, its targets are kept.

    Returns
    -------
    pandas.DataFrame
        One row per target (:data:`TARGET_COLUMNS`), in the order given; a target that failed or
        whose input was invalid has its status and message, and the search goes on.

    Examples
    --------
    The best dates to the ten asteroids nearest the Earth's orbit (minutes of solves, skipped here):

    >>> from esail_ocp import Sail, best_departures, nearest_asteroids
    >>> table = best_departures(nearest_asteroids(10), Sail(1.0, 20.0))  # doctest: +SKIP
    >>> len(table)  # doctest: +SKIP
    10

    Every target needs a name:

    >>> best_departures([], Sail(1.0, 20.0))
    Traceback (most recent call last):
    ...
    ValueError: targets = [] is out of range: must name at least one body
    """
    execution = Execution() if execution is None else execution
    names = [str(t) for t in targets]
    if not names:
        raise ValueError("targets = [] is out of range: must name at least one body")
    _validate.positive("window_days", window_days)
    # the departure is every target's: a bad one is the caller's error, not a hundred failed rows
    origin_body = body_ephemeris(origin)
    origin_body.check_time(np.array([parse_date(depart, "depart"), parse_date(depart, "depart") + window_days]))
    rows: dict[str, dict] = {}
    out = execution.out
    if out is not None:
        out = check_table_path("out", out)
        if out.exists() and out.stat().st_size > 0:
            recorded = read_table(out, "out")
            if "target" not in recorded.columns:
                raise ValueError(f"out = {str(out)!r} holds another table: it has no column 'target'")
            for row in _readable_rows(recorded, "target", out).to_dict("records"):
                rows[str(row["target"])] = row
    todo = [n for n in names if n not in rows]

    def record(index: int, row: dict) -> None:
        rows[todo[index]] = row
        if out is not None:
            write_table(pd.DataFrame([rows[n] for n in names if n in rows], columns=list(TARGET_COLUMNS)), out)

    tasks = [(origin, name, depart, window_days, sail) for name in todo]
    run_tasks(_best_departure, tasks, record, execution, "targets")
    return pd.DataFrame([rows[n] for n in names], columns=list(TARGET_COLUMNS))


#: The Earth's sidereal period [days] (for the synodic periods of :func:`nearest_asteroids`).
EARTH_PERIOD_DAYS = 365.256


def nearest_asteroids(count: int = 100, catalogue: Catalogue | None = None, max_synodic_days: float | None = None) -> list[str]:
    """The ``count`` asteroids of a catalogue nearest to the Earth's orbit, by an Edelbaum speed change.

    The rule: smallest Edelbaum speed change between circular orbits of radius
    1 AU and a, with the plane turned by i, dv = sqrt(v0^2 + v^2 - 2 v0 v cos(pi i / 2)) with
    v = 1 / sqrt(a) (canonical), plus e v for the eccentricity. A ranking of the orbits, not of
    flight times: :func:`best_departures` then solves each.

    With ``max_synodic_days``, only the bodies whose synodic period with the Earth,
    ``1 / |1 / T - 1 / T_Earth|``, is at most that: a departure window that long then holds a phasing
    (the Earth's co-orbitals, first by the speed change alone, return to the same phasing only
    after decades, and their best date in a short window lies on its bound).

    Parameters
    ----------
    count : int
        How many (>= 1).
    catalogue : Catalogue, optional
        Where to look (default: the shipped MPC catalogue).
    max_synodic_days : float, optional
        The longest synodic period with the Earth [days] of a body kept.

    Returns
    -------
    list of str
        The designations, the nearest first; fewer than ``count`` where fewer bodies qualify.

    Examples
    --------
    >>> from esail_ocp import nearest_asteroids
    >>> names = nearest_asteroids(5, max_synodic_days=3650.0)
    >>> len(names), all(isinstance(n, str) for n in names)
    (5, True)
    """
    count = _validate.integer_at_least("count", count, 1)
    from esail_ocp.missions.orbits import _shipped_mpc

    table = (_shipped_mpc() if catalogue is None else catalogue).elements
    a = table["a_au"].to_numpy(dtype=float)
    e = table["e"].to_numpy(dtype=float)
    i = np.radians(table["i_deg"].to_numpy(dtype=float))
    v = 1.0 / np.sqrt(a)
    dv = np.sqrt(1.0 + v**2 - 2.0 * v * np.cos(0.5 * math.pi * i)) + e * v
    if max_synodic_days is not None:
        limit = _validate.positive("max_synodic_days", max_synodic_days)
        period = EARTH_PERIOD_DAYS * a**1.5
        with np.errstate(divide="ignore"):
            synodic = 1.0 / np.abs(1.0 / period - 1.0 / EARTH_PERIOD_DAYS)
        dv = np.where(synodic <= limit, dv, np.inf)
    order = np.argsort(dv, kind="stable")[:count]
    order = order[np.isfinite(dv[order])]
    return [str(d) for d in table["designation"].to_numpy()[order]]


__all__ = [
    "DepartureScan",
    "ScanOptions",
    "best_departures",
    "nearest_asteroids",
    "scan_departures",
]
