"""Parameter sweeps: many solves, one tidy table, continuation from neighbour to neighbour.

A sweep is a grid over named parameters (``a0_mm_s2``, ``alpha_max_deg``, ``kappa``,
``rf_au``, ``r0_au`` for a rendezvous, or anything a ``problem`` factory understands). The points
are visited in a snake order, so that each one differs from the previous one in one parameter by
one step and starts from that solved neighbour (primal-dual warm start, :func:`esail_ocp.solve`).
The run of the last parameter at fixed leading ones is a continuation chain; each chain starts
cold, so that chains are independent and every back-end gives the same table.
A failed point is recorded with its status and the sweep goes on. With ``out`` the table is
rewritten after every point, whole or not at all, and a rerun skips the points already there.

Back-ends: serial; the continuation chains (one per value of the leading parameters) spread
over local processes; or the points as tasks of a Dask cluster (a scheduler address, or a
LocalCluster), each depending on its chain predecessor. ``progress=True`` shows a tqdm bar; ``esail-ocp sweep`` is the command line.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Callable, Mapping, Sequence

import pandas as pd

from esail_ocp import _validate
from esail_ocp.direct import solve
from esail_ocp.io import check_table_path, read_table, write_table
from esail_ocp.missions import Rendezvous
from esail_ocp.models.esail import KAPPA_DEFAULT, Sail
from esail_ocp.studies.propulsion import make_sail, min_time

#: Parameters understood by :func:`rendezvous_problem`.
RENDEZVOUS_PARAMETERS = ("propulsion", "a0_mm_s2", "alpha_max_deg", "pitch_max_deg", "kappa", "rf_au", "r0_au")


def rendezvous_problem(point: Mapping) -> tuple[Rendezvous, Sail]:
    """(mission, sail) of a rendezvous sweep point; missing parameters take the paper's values.

    ``propulsion`` is ``"esail"`` (default), ``"esail-huo"``, ``"solar-ideal"`` or
    ``"solar-optical"`` (:func:`esail_ocp.studies.propulsion.make_sail`, whose defaults apply to
    a missing ``alpha_max_deg`` or ``pitch_max_deg``); ``kappa`` is the E-sails' only.
    """
    unknown = sorted(set(point) - set(RENDEZVOUS_PARAMETERS))
    if unknown:
        raise ValueError(f"parameters = {unknown} are not known: must be among {list(RENDEZVOUS_PARAMETERS)}")
    mission = Rendezvous(rf_au=point.get("rf_au", 1.52368), r0_au=point.get("r0_au", 1.0))
    sail = make_sail(
        point.get("propulsion", "esail"),
        point.get("a0_mm_s2", 0.5),
        point.get("alpha_max_deg"),
        kappa=point.get("kappa", KAPPA_DEFAULT),
        pitch_max_deg=point.get("pitch_max_deg"),
    )
    return mission, sail


def snake_order(grid: Mapping[str, Sequence]) -> list[dict]:
    """Every point of the grid, ordered so that consecutive points differ in one parameter by one step.

    The last parameter varies fastest and reverses direction each time an earlier one steps
    (a boustrophedon), so a continuation never jumps across the grid.
    """
    names = list(grid)
    values = [list(grid[n]) for n in names]
    if not names or any(len(v) == 0 for v in values):
        raise ValueError(f"grid = {dict(grid)!r} is out of range: must name at least one parameter, each with values")
    points: list[tuple] = [()]
    for vals in values:
        extended = []
        for k, prefix in enumerate(points):
            extended.extend(prefix + (v,) for v in (vals if k % 2 == 0 else vals[::-1]))
        points = extended
    return [dict(zip(names, p)) for p in points]


def _key(point: Mapping, names: Sequence[str]) -> tuple:
    return tuple(point[n] if isinstance(point[n], str) else float(point[n]) for n in names)


#: Execution back-ends of :func:`sweep`.
BACKENDS = ("serial", "processes", "dask")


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


def sweep(
    grid: Mapping[str, Sequence],
    *,
    problem: Callable[[Mapping], tuple] = rendezvous_problem,
    indirect: bool = False,
    refine: bool = False,
    out: str | Path | None = None,
    continuation: bool = True,
    backend: str = "processes",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    retry_failed: bool = False,
) -> pd.DataFrame:
    """Solve every point of ``grid`` and return one row per point.

    Parameters
    ----------
    grid : mapping
        Parameter name -> values, e.g. ``{"alpha_max_deg": [20, 25], "a0_mm_s2": [0.5, 1, 2]}``.
    problem : callable
        Point (dict) -> (mission, sail); :func:`rendezvous_problem` by default.
    indirect : bool
        Also solve each point indirectly (seeded by the direct solution) and report the difference.
    refine : bool
        Refine each direct solution (:func:`esail_ocp.direct.refine.refine`).
    out : path, optional
        CSV (``.csv``) or Parquet (``.parquet``, needs pyarrow) file holding the table,
        rewritten atomically after every point. If it exists, the
        points already in it are kept and not solved again (a stopped sweep resumes).
    continuation : bool
        Start each point from the previous solved one (default); False solves every point cold.
    backend : str
        ``"processes"`` (default: the continuation chains, :func:`chains`, spread over
        ``workers`` processes; ``problem`` must then be a module-level function),
        ``"serial"`` (one chain after another in this process) or ``"dask"``. Rows are written
        to ``out`` as they arrive. A sweep of one chain runs serially whatever is asked: there is
        nothing to spread, and starting processes would only cost time.
    workers : int, optional
        Processes of the ``"processes"`` back-end (default: every core), or workers of the Dask
        LocalCluster started when no ``scheduler`` is given.
    scheduler : str, optional
        With ``backend="dask"``: the address of a running Dask scheduler
        (``"tcp://host:8786"``); without it a LocalCluster on loopback is started and closed.
        Needs ``pip install 'esail-ocp[parallel]'``. Each point is one Dask task that takes its
        chain predecessor's solution as input; rows are written to ``out`` as points finish.
    progress : bool
        Show a progress bar (tqdm, on stderr) over the points still to solve.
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
    """
    names = list(grid)
    if problem is rendezvous_problem:
        unknown = sorted(set(names) - set(RENDEZVOUS_PARAMETERS))
        if unknown:  # a misspelt name is the caller's error, not a failed point
            raise ValueError(f"grid parameters {unknown} are not known: must be among {list(RENDEZVOUS_PARAMETERS)}")
    points = snake_order(grid)
    if retry_failed and out is None:
        raise ValueError("retry_failed = True is out of range: it applies only when resuming from out")
    done: dict[tuple, dict] = {}
    if out is not None:
        out = check_table_path("out", out)
        if out.exists() and out.stat().st_size > 0:
            previous = read_table(out)
            missing = [n for n in names if n not in previous.columns]
            if missing:
                raise ValueError(f"out = {str(out)!r} holds another sweep: it has no column(s) {missing}")
            for row in previous.to_dict("records"):
                if retry_failed and row.get("status") != "optimal":
                    continue
                done[_key(row, names)] = row
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r} is not known: must be one of {list(BACKENDS)}")
    if workers is not None:
        workers = _validate.integer_at_least("workers", workers, 1)
    rows: list = [done.get(_key(p, names)) for p in points]
    todo = [[k for k in chain if rows[k] is None] for chain in chains(points)]
    todo = [chain for chain in todo if chain]

    bar = progress_bar(sum(len(c) for c in todo)) if progress else None

    def record(index: int, row: dict) -> None:
        rows[index] = row
        if out is not None:  # finished points only, in grid order, whole or not at all
            write_table(pd.DataFrame([r for r in rows if r is not None]), out)
        if bar is not None:
            bar.update(1)

    options = (problem, continuation, indirect, refine)
    if scheduler is not None and backend != "dask":
        raise ValueError(f"scheduler = {scheduler!r} is out of range: it applies only with backend='dask'")
    if backend == "serial" or len(todo) <= 1 and scheduler is None:
        for chain in todo:
            for index, row in _run_chain([(k, points[k]) for k in chain], options):
                record(index, row)
    elif backend == "processes":
        _run_processes(todo, points, options, workers or os.cpu_count() or 1, record)
    else:
        _run_dask(todo, points, options, workers, scheduler, record)
    if bar is not None:
        bar.close()
    return pd.DataFrame(rows)


def progress_bar(total: int, unit: str = "point"):
    """A tqdm bar on stderr over ``total`` items; ``ValueError`` naming the extra if tqdm is missing."""
    try:
        from tqdm import tqdm
    except ImportError:
        raise ValueError("progress = True needs tqdm: pip install 'esail-ocp[parallel]'") from None
    return tqdm(total=total, unit=unit, desc="sweep" if unit == "point" else "reproduce")


def _dask_point(index: int, point: dict, options: tuple, previous):
    """One point as a Dask task: ``previous`` is the (index, row, solution) of its chain predecessor."""
    problem, continuation, indirect, refine = options
    neighbour = previous[2] if previous is not None else None
    row, solution = _solve_point(point, problem, neighbour if continuation else None, indirect, refine)
    return index, row, solution if solution is not None and solution.success else None


def _run_dask(todo: list, points: list, options: tuple, workers, scheduler, record) -> None:
    """Run the points as Dask tasks (each depending on its chain predecessor), on a scheduler or a LocalCluster."""
    from esail_ocp.studies.tasks import dask_client

    with dask_client(workers, scheduler) as client:
        from dask.distributed import as_completed

        futures = []
        for chain in todo:
            previous = None
            for k in chain:  # the predecessor's future is an argument: Dask runs the chain in order
                previous = client.submit(_dask_point, k, points[k], options, previous, pure=False)
                futures.append(previous)
        for future in as_completed(futures):  # rows are recorded as points finish
            index, row, _ = future.result()
            record(index, row)


def _run_chain(chain: list, options: tuple):
    """Yield (index, row) for each point of a continuation chain, each from the previous one."""
    problem, continuation, indirect, refine = options
    neighbour = None
    for index, point in chain:
        row, solution = _solve_point(point, problem, neighbour if continuation else None, indirect, refine)
        neighbour = solution if solution is not None and solution.success else None
        yield index, row


def _chain_worker(chain: list, options: tuple, queue) -> None:
    for index, row in _run_chain(chain, options):
        queue.put((index, row))


def _run_processes(todo: list, points: list, options: tuple, workers: int, record) -> None:
    """Run the chains on a process pool; rows stream back through a queue as points finish."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing.managers import SyncManager

    context = mp.get_context("spawn")  # no fork of a process holding CasADi/IPOPT state
    from esail_ocp.studies.tasks import exit_with_parent

    guard = (exit_with_parent, (os.getpid(),))
    manager = SyncManager(ctx=context)
    manager.start(*guard)
    with (
        manager,
        ProcessPoolExecutor(
            max_workers=min(workers, len(todo)), mp_context=context, initializer=guard[0], initargs=guard[1]
        ) as pool,
    ):
        queue = manager.Queue()
        futures = [pool.submit(_chain_worker, [(k, points[k]) for k in chain], options, queue) for chain in todo]
        remaining = sum(len(chain) for chain in todo)
        while remaining:
            try:
                index, row = queue.get(timeout=1.0)
            except Exception:  # queue.Empty: check that no worker died
                for f in futures:
                    if f.done() and f.exception() is not None:
                        raise RuntimeError(f"a sweep worker failed: {f.exception()!r}") from f.exception()
                continue
            record(index, row)
            remaining -= 1


def _solve_point(point, problem, neighbour, indirect: bool, refine: bool):
    """One row of the table, and the direct solution (None if the input was invalid)."""
    row = {**point}
    t0 = time.perf_counter()
    try:
        mission, sail = problem(point)
        solution = solve(mission, sail, guess=neighbour) if neighbour is not None else solve(mission, sail)
        if neighbour is not None and sail.guess_stretches:
            # a solar sail's local optima: the neighbour's family against the fresh guesses
            fresh = min_time(mission, sail)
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


__all__ = ["BACKENDS", "RENDEZVOUS_PARAMETERS", "chains", "progress_bar", "rendezvous_problem", "snake_order", "sweep"]
