"""Independent tasks on one core, on every core or on a Dask cluster, each result recorded as it arrives.

The departure-date scans (:mod:`esail_ocp.studies.departures`) and the many-target search run
tasks that share nothing (a stretch of departure dates, one asteroid); :func:`run_tasks` runs them
serially, on a process pool (spawned, not forked: no copy of a process holding CasADi or IPOPT
state) or as Dask tasks, and hands each result to ``record`` as soon as it is done, so that the
caller can write its table whole after every task and resume a stopped run.
"""

from __future__ import annotations

import os
import time
from contextlib import contextmanager
from typing import Callable, Sequence

from esail_ocp import _validate

#: The back-ends of :func:`run_tasks`.
BACKENDS = ("serial", "processes", "dask")


def run_tasks(
    function: Callable,
    tasks: Sequence,
    record: Callable[[int, object], None],
    *,
    backend: str = "serial",
    workers: int | None = None,
    scheduler: str | None = None,
) -> None:
    """``record(k, function(tasks[k]))`` for every task, in the order they finish.

    Parameters
    ----------
    function : callable
        A module-level function (it is pickled for the processes and Dask back-ends).
    tasks : sequence
        Its arguments, one per task (picklable).
    record : callable
        Called in this process with the task's index and result.
    backend : str
        ``"serial"``, ``"processes"`` or ``"dask"``.
    workers : int, optional
        Processes (default: every core), or the workers of the Dask LocalCluster started when no
        ``scheduler`` is given.
    scheduler : str, optional
        With ``backend="dask"``: a running scheduler's address (``"tcp://host:8786"``).
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r} is not known: must be one of {list(BACKENDS)}")
    if workers is not None:
        workers = _validate.integer_at_least("workers", workers, 1)
    if scheduler is not None and backend != "dask":
        raise ValueError(f"scheduler = {scheduler!r} is out of range: it applies only with backend='dask'")
    if not tasks:
        return
    if backend == "serial" or (len(tasks) == 1 and scheduler is None):
        for k, task in enumerate(tasks):
            record(k, function(task))
    elif backend == "processes":
        _processes(function, tasks, record, workers or os.cpu_count() or 1)
    else:
        _dask(function, tasks, record, workers, scheduler)


def exit_with_parent(parent_pid: int) -> None:
    """Initializer of helper processes (a sweep's, a task pool's): end when the parent process is gone.

    A run killed midway (SIGKILL cannot be caught) would otherwise leave its workers idle
    forever; a daemon thread checks the parent every half second.
    """
    import threading

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _processes(function, tasks, record, workers: int) -> None:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = mp.get_context("spawn")
    with ProcessPoolExecutor(
        max_workers=min(workers, len(tasks)), mp_context=context, initializer=exit_with_parent, initargs=(os.getpid(),)
    ) as pool:
        futures = {pool.submit(function, task): k for k, task in enumerate(tasks)}
        for future in as_completed(futures):
            record(futures[future], future.result())


@contextmanager
def dask_client(workers: int | None, scheduler: str | None):
    """A Dask Client of the running scheduler at ``scheduler``, or of a LocalCluster on loopback
    (one single-threaded worker process per core, or ``workers``) started here and closed after."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ValueError("backend = 'dask' needs dask.distributed: pip install 'esail-ocp[parallel]'") from None
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        )
    try:
        with Client(scheduler if scheduler is not None else cluster) as client:
            yield client
    finally:
        if cluster is not None:
            cluster.close()


def _dask(function, tasks, record, workers, scheduler) -> None:
    with dask_client(workers, scheduler) as client:
        from dask.distributed import as_completed

        futures = {client.submit(function, task, pure=False): k for k, task in enumerate(tasks)}
        for future in as_completed(list(futures)):
            record(futures[future], future.result())
