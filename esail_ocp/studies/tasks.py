"""The task runner of every study that runs many solves: serially, on every core or on a Dask
cluster, each result handed back as it arrives.

A sweep (:mod:`esail_ocp.studies.sweep`), the departure-date scans and the many-target search
(:mod:`esail_ocp.studies.departures`), the NEA study's steered flybys
(:mod:`esail_ocp.studies.nea`), the inclination sweep (:mod:`esail_ocp.studies.inclination`) and
the papers' figures (:func:`esail_ocp.studies.figures.reproduce`) all run here, where an
:class:`esail_ocp.options.Execution` says.

The unit is a *chain*: tasks run in order, each handed what its predecessor left (a solved
neighbour to continue from, :func:`run_chains`); independent tasks are chains of one
(:func:`run_tasks`). Chains share nothing, so they are what runs in parallel: on a process pool
(spawned, not forked: no copy of a process holding CasADi or IPOPT state) whose results stream
back through a queue as each task finishes, or as Dask tasks, each depending on its chain
predecessor. ``record`` is called in this process for every task as soon as it is done, so that
the caller can write its table whole after every task and resume a stopped run; the results, and
so the tables, are the same whatever the back-end.

Ctrl-C (SIGINT) stops a run: the KeyboardInterrupt reaches the caller as soon as the task running
in this process is stopped (:class:`esail_ocp.direct.core.SolveInterrupted`), or at once where the
tasks run elsewhere, whose workers are then ended without waiting for their solves (a pool's
workers ignore SIGINT themselves, so that a terminal's Ctrl-C, sent to every process of the
group, prints nothing from them). What was recorded stays recorded: a table written by
``record`` after every task is whole, and a rerun resumes it.
"""

from __future__ import annotations

import functools
import os
import pickle
import signal
import threading
import time
from contextlib import contextmanager
from typing import Callable, Sequence

from esail_ocp.options import Execution

__all__ = ["dask_client", "exit_with_parent", "progress_bar", "run_chains", "run_tasks"]


def run_tasks(
    function: Callable,
    tasks: Sequence,
    record: Callable[[int, object], None],
    execution: Execution | None = None,
    desc: str = "tasks",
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
    execution : Execution, optional
        Where the tasks run (default: serially); with ``progress``, a bar over the tasks.
    desc : str
        The progress bar's label.

    Returns
    -------
    None
    """
    step = functools.partial(_alone, function)
    run_chains(step, tasks, [[k] for k in range(len(tasks))], record, execution, desc)


def run_chains(
    step: Callable,
    tasks: Sequence,
    chains: Sequence[Sequence[int]],
    record: Callable[[int, object], None],
    execution: Execution | None = None,
    desc: str = "tasks",
) -> None:
    """Run each chain's tasks in order, ``result, carry = step(tasks[k], carry)`` (``carry`` None
    at a chain's start), and ``record(k, result)`` as each task finishes.

    Parameters
    ----------
    step : callable
        A module-level function, or a :func:`functools.partial` of one (it is pickled for the
        processes and Dask back-ends): (task, carry) -> (result, carry).
    tasks : sequence
        The tasks' arguments (picklable).
    chains : sequence of sequences of int
        Indices into ``tasks``: each chain runs in order in one process; chains are independent.
    record : callable
        Called in this process with the task's index and result.
    execution : Execution, optional
        Where the chains run (default: serially): ``"serial"``; ``"processes"`` (a spawned pool
        of ``workers`` processes, default every core, no more than there are chains); or
        ``"dask"`` (the running scheduler at ``scheduler``, or a LocalCluster of ``workers``
        started here and closed after). One chain runs serially whatever is asked, unless a
        scheduler is given: there is nothing to spread, and starting processes would only cost
        time. With ``progress``, a tqdm bar (on stderr) over the tasks.
    desc : str
        The progress bar's label.

    Returns
    -------
    None
    """
    execution = Execution() if execution is None else execution
    chains = [list(chain) for chain in chains if len(chain)]
    bar = progress_bar(sum(len(chain) for chain in chains), desc) if execution.progress else None

    def recorded(index: int, result) -> None:
        record(index, result)
        if bar is not None:
            bar.update(1)

    try:
        if not chains:
            return
        if execution.backend == "serial" or (len(chains) == 1 and execution.scheduler is None):
            for chain in chains:
                carry = None
                for k in chain:
                    result, carry = step(tasks[k], carry)
                    recorded(k, result)
        elif execution.backend == "processes":
            _processes(step, tasks, chains, recorded, execution.workers or os.cpu_count() or 1)
        else:
            _dask(step, tasks, chains, recorded, execution)
    finally:
        if bar is not None:
            bar.close()


def _alone(function: Callable, task, _carry):
    """A task with no predecessor as a chain's step."""
    return function(task), None


def progress_bar(total: int, desc: str = "sweep", unit: str = "point"):
    """A tqdm bar on stderr over ``total`` items; ``ValueError`` naming the extra if tqdm is missing."""
    try:
        from tqdm import tqdm
    except ImportError:
        raise ValueError("progress = True needs tqdm: pip install 'esail-ocp[parallel]'") from None
    return tqdm(total=total, unit=unit, desc=desc)


def exit_with_parent(parent_pid: int) -> None:
    """Initializer of helper processes (a pool's workers, its queue's manager): end when the parent
    process is gone.

    A run killed midway (SIGKILL cannot be caught) would otherwise leave its workers idle
    forever; a daemon thread checks the parent every half second.
    """
    import threading

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _pool_helper_init(parent_pid: int) -> None:
    """Initializer of a pool's worker and of its queue's manager: SIGINT ignored (the parent stops
    them), and an end when the parent is gone (:func:`exit_with_parent`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    exit_with_parent(parent_pid)


@contextmanager
def _sigint_ignored():
    """SIGINT ignored in the block (the main thread only): a second Ctrl-C while a run that the
    first one stopped is winding down changes nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _stop_pool(pool) -> None:
    """End a process pool now: its workers terminated (their solves not waited for), queued tasks cancelled."""
    terminate = getattr(pool, "terminate_workers", None)  # Python 3.14
    if terminate is not None:
        terminate()
        return
    # before shutdown, which forgets them
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()
    pool.shutdown(wait=False, cancel_futures=True)


def _chain_worker(step: Callable, chain: list, queue) -> None:
    """Run one chain in a pool worker, each (index, result) put on the queue as it is done."""
    carry = None
    for k, task in chain:
        result, carry = step(task, carry)
        # pickled here: the queue's manager holds bytes, not objects it would have to import
        queue.put((k, pickle.dumps(result)))


def _processes(step, tasks, chains, record, workers: int) -> None:
    """Run the chains on a spawned process pool; results stream back through a queue."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing.managers import SyncManager

    context = mp.get_context("spawn")  # no fork of a process holding CasADi/IPOPT state
    guard = (_pool_helper_init, (os.getpid(),))
    manager = SyncManager(ctx=context)
    manager.start(*guard)
    pool = ProcessPoolExecutor(max_workers=min(workers, len(chains)), mp_context=context, initializer=guard[0], initargs=guard[1])
    try:
        queue = manager.Queue()
        futures = [pool.submit(_chain_worker, step, [(k, tasks[k]) for k in chain], queue) for chain in chains]
        remaining = sum(len(chain) for chain in chains)
        while remaining:
            try:
                index, result = queue.get(timeout=1.0)
            except Exception:  # queue.Empty: check that no worker died
                for f in futures:
                    if f.done() and f.exception() is not None:
                        raise RuntimeError(f"a task worker failed: {f.exception()!r}") from f.exception()
                continue
            record(index, pickle.loads(result))
            remaining -= 1
    except BaseException:  # Ctrl-C, or a failed worker: the others' solves are not waited for
        with _sigint_ignored():
            _stop_pool(pool)
            manager.shutdown()
        raise
    pool.shutdown(wait=True)
    manager.shutdown()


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


def _dask_step(step: Callable, index: int, task, previous):
    """One task as a Dask task: ``previous`` is its chain predecessor's (index, result, carry)."""
    result, carry = step(task, previous[2] if previous is not None else None)
    return index, result, carry


def _dask(step, tasks, chains, record, execution: Execution) -> None:
    """Run every task as a Dask task depending on its chain predecessor, on a scheduler or a LocalCluster."""
    with dask_client(execution.workers, execution.scheduler) as client:
        from dask.distributed import as_completed

        futures = []
        for chain in chains:
            previous = None
            for k in chain:  # the predecessor's future is an argument: Dask runs the chain in order
                previous = client.submit(_dask_step, step, k, tasks[k], previous, pure=False)
                futures.append(previous)
        try:
            for future in as_completed(futures):  # results are recorded as tasks finish
                index, result, _ = future.result()
                record(index, result)
        except BaseException:  # Ctrl-C: the tasks still queued or running are not waited for
            with _sigint_ignored():
                client.cancel(futures, force=True)
            raise
