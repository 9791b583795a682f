"""Parameter sweeps: many solves, one tidy table, continuation from neighbour to neighbour.

A sweep is a grid over named parameters (``a0_mm_s2``, ``alpha_max_deg``, ``kappa``,
``rf_au``, ``r0_au`` for a rendezvous, or anything a ``problem`` factory understands). The points
are visited in a snake order, so that each one differs from the previous one in one parameter by
one step and starts from that solved neighbour (primal-dual warm start, :func:`esail_ocp.solve`).
The run of the last parameter at fixed leading ones is a continuation chain; each chain starts
cold, so that chains are independent and every back-end gives the same table.
A failed point is recorded with its status and the sweep goes on. With an ``out`` file (of the
:class:`esail_ocp.options.Execution`) the table is rewritten after every point, whole or not at
all, and a rerun skips the points already there (a row it cannot read is solved again, and a
:class:`ResumeWarning` says how many). A value given twice for one parameter is one point, solved
once: the grid is a set of values per parameter.

Where the points run is the task runner's (:func:`esail_ocp.studies.tasks.run_chains`): serially;
the continuation chains (one per value of the leading parameters) spread over local processes
(the default); or the points as tasks of a Dask cluster (a scheduler address, or a LocalCluster),
each depending on its chain predecessor. ``progress`` shows a tqdm bar; ``esail-ocp sweep`` is
the command line.
"""

from __future__ import annotations

import functools
import io
import math
import time
import warnings
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import pandas as pd

from esail_ocp.direct import solve
from esail_ocp.io import check_table_path, read_resumable_table, write_table
from esail_ocp.options import Execution
from esail_ocp.studies.grid import RENDEZVOUS_PARAMETERS, distinct, rendezvous_problem, snake_order
from esail_ocp.studies.tasks import run_chains


def _key(point: Mapping, names: Sequence[str]) -> tuple:
    return tuple(point[n] if isinstance(point[n], str) else float(point[n]) for n in names)


class ResumeWarning(UserWarning):
    """A sweep resumed from a table with rows it could not read: those points are solved again."""


def _readable(row: Mapping, names: Sequence[str], text: set) -> bool:
    """Whether a recorded row names a point (every parameter a finite number, or a text where the
    grid's values are text) and has a status: a row damaged by hand does not."""
    status = row.get("status")
    if not isinstance(status, str) or not status.strip():
        return False
    for n in names:
        v = row.get(n)
        if n in text:
            if not isinstance(v, str) or not v.strip():
                return False
            continue
        try:
            if not math.isfinite(float(v)):
                return False
        except (TypeError, ValueError):
            return False
    return True


def _recorded(out, names: Sequence[str], text: set) -> tuple[pd.DataFrame, int]:
    """The readable rows of a sweep's table ``out``, and how many it has that are not."""
    previous, skipped = read_resumable_table(out, "out")
    missing = [n for n in names if n not in previous.columns]
    if missing:
        raise ValueError(f"out = {str(out)!r} holds another sweep: it has no column(s) {missing}")
    readable = [_readable(row, names, text) for row in previous.to_dict("records")]
    bad = skipped + readable.count(False)
    previous = previous[readable]
    if bad and out.suffix.lower() == ".csv":
        # read again without the bad rows: each column takes the type its good rows give it
        # (one word in a column of numbers made it a column of text)
        previous = pd.read_csv(io.StringIO(previous.to_csv(index=False)))
    return previous, bad


def chains(points: list[dict]) -> list[list[int]]:
    """Split a snake-ordered point list into continuation chains: runs of the last parameter.

    Within a chain every point starts from the previous one; chains are independent of each
    other, so they are what runs in parallel.
    """
    if not points:
        return []
    names = list(points[0])
    head = names[:-1]
    out, current = [], [0]
    for k in range(1, len(points)):
        if any(points[k][n] != points[k - 1][n] for n in head):
            out.append(current)
            current = []
        current.append(k)
    out.append(current)
    return out


@dataclass(frozen=True)
class SweepOptions:
    """What a sweep solves at each point beyond the plain direct solve, and how it starts.

    Parameters
    ----------
    indirect : bool
        Also solve each point indirectly (seeded by the direct solution) and report the difference.
    refine : bool
        Refine each direct solution (:func:`esail_ocp.direct.refine.refine`).
    continuation : bool
        Start each point from the previous solved one (default); False solves every point cold.

    Examples
    --------
    >>> from esail_ocp import SweepOptions
    >>> SweepOptions(indirect=True).continuation
    True
    """

    indirect: bool = False
    refine: bool = False
    continuation: bool = True

    def __post_init__(self) -> None:
        for name in ("indirect", "refine", "continuation"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} = {getattr(self, name)!r} is out of range: must be True or False")


#: Where a sweep runs by default: its continuation chains spread over every core.
DEFAULT_EXECUTION = Execution(backend="processes")


def sweep(
    grid: Mapping[str, Sequence],
    *,
    problem: Callable[[Mapping], tuple] = rendezvous_problem,
    options: SweepOptions | None = None,
    execution: Execution | None = None,
    retry_failed: bool = False,
) -> pd.DataFrame:
    """Solve every point of ``grid`` and return one row per point.

    Parameters
    ----------
    grid : mapping
        Parameter name -> values, e.g. ``{"alpha_max_deg": [20, 25], "a0_mm_s2": [0.5, 1, 2]}``.
    problem : callable
        Point (dict) -> (mission, sail); :func:`rendezvous_problem` by default.
    options : SweepOptions, optional
        The indirect check, the refinement and the continuation (default: neither check, with
        continuation).
    execution : Execution, optional
        Where the points run (:func:`esail_ocp.studies.tasks.run_chains`); by default
        :data:`DEFAULT_EXECUTION`, the continuation chains (:func:`chains`) spread over every
        core (``problem`` must then be a module-level function). ``"serial"`` runs one chain
        after another in this process, ``"dask"`` each point as a Dask task that takes its chain
        predecessor's solution as input (needs ``pip install 'esail-ocp[parallel]'``). A sweep
        of one chain runs serially whatever is asked. ``progress`` shows a tqdm bar (on stderr)
        over the points still to solve. ``out`` is a CSV (``.csv``) or Parquet (``.parquet``,
        needs pyarrow) file holding the table, rewritten atomically after every point as points
        finish; if it exists, the points already in it are kept and not solved again (a stopped
        sweep resumes).
    retry_failed : bool
        On resuming from ``out``, solve again the points recorded there with a status other
        than ``"optimal"`` (default False: every recorded point counts as finished).

    Returns
    -------
    pandas.DataFrame
        Columns: the parameters, ``status``, ``message``, ``tf_days``, ``iterations``, ``nodes``,
        ``dual_warm_start``, ``final_state_error``, ``direct_s`` (the direct solve's whole time) and
        ``ipopt_s`` (IPOPT's own part of it), ``solve_s`` (the point's, checks included) and, if
        asked, ``tf_indirect_days``,
        ``indirect_status``, ``relative_difference_tf`` ((indirect - plain) / plain),
        ``tf_refined_days``, ``refined_status`` and, with both, ``relative_difference_refined_tf``
        ((indirect - refined) / refined). With both the indirect solution is shot from the
        refined solution where the refinement succeeded (so ``tf_indirect_days`` and
        ``relative_difference_tf`` are then those of that indirect solution), else from the plain one.
        A point whose input is invalid has status ``"invalid"`` and the reason in ``message``;
        one whose solve raised a RuntimeError, ``"error"``. Neither stops the sweep.

    Examples
    --------
    Two Earth-Mars rendezvous (Mengali et al. 2008, Fig. 8a), one chain, in this process:

    >>> from esail_ocp import Execution, sweep
    >>> table = sweep({"a0_mm_s2": [0.5, 1.0]}, execution=Execution(backend="serial"))
    >>> table.shape[0], list(table["status"])
    (2, ['optimal', 'optimal'])
    >>> bool(table["tf_days"].is_monotonic_decreasing)  # a larger sail arrives sooner
    True
    """
    options = SweepOptions() if options is None else options
    execution = DEFAULT_EXECUTION if execution is None else execution
    names = list(grid)
    if problem is rendezvous_problem:
        unknown = sorted(set(names) - set(RENDEZVOUS_PARAMETERS))
        if unknown:  # a misspelt name is the caller's error, not a failed point
            raise ValueError(f"grid parameters {unknown} are not known: must be among {list(RENDEZVOUS_PARAMETERS)}")
    grid = {name: distinct(values) for name, values in grid.items()}
    points = snake_order(grid)
    out = execution.out
    if retry_failed and out is None:
        raise ValueError("retry_failed = True is out of range: it applies only when resuming from out")
    done: dict[tuple, dict] = {}
    if out is not None:
        out = check_table_path("out", out)
        if out.exists() and out.stat().st_size > 0:
            text = {n for n in names if any(isinstance(v, str) for v in grid[n])}
            previous, bad = _recorded(out, names, text)
            for row in previous.to_dict("records"):
                if retry_failed and row.get("status") != "optimal":
                    continue
                done[_key(row, names)] = {**row, **dict(zip(names, _key(row, names)))}
            if bad:
                warnings.warn(
                    f"out = {str(out)!r}: {bad} row(s) could not be read: their points are solved again, "
                    f"the {len(previous)} other rows kept",
                    ResumeWarning,
                    stacklevel=2,
                )
    rows: list = [done.get(_key(p, names)) for p in points]
    todo = [[k for k in chain if rows[k] is None] for chain in chains(points)]

    def record(index: int, row: dict) -> None:
        rows[index] = row
        if out is not None:  # finished points only, in grid order, whole or not at all
            write_table(pd.DataFrame([r for r in rows if r is not None]), out)

    run_chains(functools.partial(_sweep_step, (problem, options)), points, todo, record, execution, "sweep")
    return pd.DataFrame(rows)


def _sweep_step(context: tuple, point: dict, neighbour):
    """One point of a continuation chain: its row, and the solution its successor starts from."""
    problem, options = context
    row, solution = _solve_point(point, problem, neighbour if options.continuation else None, options.indirect, options.refine)
    return row, solution if solution is not None and solution.success else None


def _solve_point(point, problem, neighbour, indirect: bool, refine: bool):
    """One row of the table, and the direct solution (None if the input was invalid)."""
    row = {**point}
    t0 = time.perf_counter()
    try:
        mission, sail = problem(point)
        solution = solve(mission, sail, guess=neighbour) if neighbour is not None else solve(mission, sail)
        if neighbour is not None and sail.guess_stretches:
            # a solar sail's local optima: the neighbour's family against the fresh guesses
            fresh = solve(mission, sail)
            if fresh.success and (not solution.success or fresh.tf_days < solution.tf_days):
                solution = fresh
    except ValueError as exc:  # the point's input is out of range
        row.update(status="invalid", message=" ".join(str(exc).split()), tf_days=math.nan)
        return row, None
    except RuntimeError as exc:  # e.g. a re-simulation that could not be integrated
        row.update(status="error", message=" ".join(str(exc).split()), tf_days=math.nan)
        return row, None
    if neighbour is not None and not solution.success:
        # a neighbour from across a fold of the solution set can mislead: retry cold
        solution = solve(mission, sail)
    row.update(
        status=solution.status,
        message=solution.message,
        tf_days=solution.tf_days if solution.success else math.nan,
        iterations=solution.iterations,
        nodes=solution.nodes,
        dual_warm_start=solution.dual_warm_start,
        final_state_error=solution.verification.final_state_error if solution.success else math.nan,
        # the direct solve's own time (build or load, IPOPT, packing, re-simulation) and IPOPT's
        direct_s=solution.timings.get("total_s", math.nan),
        ipopt_s=solution.timings.get("ipopt_s", math.nan),
    )
    refined = None
    if solution.success and refine:
        from esail_ocp.direct.refine import refine as refine_solution

        refined = refine_solution(solution)
        row.update(refined_status=refined.status, tf_refined_days=refined.tf_days if refined.success else math.nan)
    if solution.success and indirect:
        from esail_ocp.indirect import solve_indirect

        # shot from the refined solution when there is one: its costates are the better estimate
        # (where the plain mesh has found another local optimum, the indirect solve says so)
        seed = refined if refined is not None and refined.success else solution
        ind = solve_indirect(mission, sail, seed)
        row.update(
            indirect_status=ind.status,
            tf_indirect_days=ind.tf_days if ind.success else math.nan,
            relative_difference_tf=(ind.tf_days - solution.tf_days) / solution.tf_days if ind.success else math.nan,
        )
        if refined is not None:
            ok = ind.success and refined.success
            row["relative_difference_refined_tf"] = (ind.tf_days - refined.tf_days) / refined.tf_days if ok else math.nan
    row["solve_s"] = time.perf_counter() - t0
    return row, solution


__all__ = [
    "DEFAULT_EXECUTION",
    "ResumeWarning",
    "SweepOptions",
    "chains",
    "sweep",
]
