"""Ctrl-C means stop, and a stopped or damaged table resumes.

One SIGINT ends a solve, a sweep, a transfer's multi-start search: a KeyboardInterrupt from the
solve (never a failed solve, retried or recorded), and at the command line exit status 130 with
one line on stderr, within 2 s of the signal. A table written with ``--out`` stays whole, and the
same command completes it to the table of an uninterrupted run.

Reference values and tolerances:
  * 130 = 128 + SIGINT: the shells' exit status of a command ended by SIGINT.
  * 2 s from the signal to the exit (the issue's requirement); measured here 0.3-0.5 s serially
    and about 1 s with the processes back-end (the pool's queue manager takes half of it).
  * A resumed sweep's continuation chain starts cold at its first missing point where the
    uninterrupted run started warm from a neighbour: one NLP solved from two starts, the flight
    times agree to IPOPT's tolerance (tol = 1e-10 on the scaled problem, tests/test_sweep.py);
    1e-8 relative is the bound used there, and here.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import pandas as pd
import pytest

from esail_ocp import Rendezvous, Sail, solve
from esail_ocp.direct import core
from esail_ocp.options import Execution, SolveOptions
from esail_ocp.studies import sweep as sweep_module
from esail_ocp.studies.sweep import ResumeWarning, sweep

ROOT = Path(__file__).resolve().parents[1]
#: The command, started as the ``esail-ocp`` entry point is (main() reading sys.argv), after a
#: line on stdout that says the imports are done: a signal sent before it would land in Python's
#: own start-up, which no code of the package can catch.
LAUNCH = "import sys; from esail_ocp.cli.main import main; print('ready', flush=True); sys.exit(main())"
#: Seconds from the signal to the exit: the requirement.
EXIT_WITHIN_S = 2.0
#: A resumed point against an uninterrupted run's (module docstring).
RESUMED_REL_TF = 1e-8


def _start(args: list[str], *, group: bool = False) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-c", LAUNCH, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        cwd=ROOT,
        start_new_session=group,  # a group of its own: a terminal's Ctrl-C reaches every process of it
    )
    assert proc.stdout.readline().strip() == "ready"
    return proc


def _rows(out: Path) -> int:
    return len(pd.read_csv(out)) if out.exists() else 0  # written whole or not at all: always parseable


def _interrupt(proc: subprocess.Popen, *, group: bool = False) -> tuple[int, str, str, float]:
    """SIGINT (to the process, or to its whole group as a terminal's Ctrl-C): (status, stdout, stderr, seconds to exit)."""
    if group:
        os.killpg(proc.pid, signal.SIGINT)
    else:
        proc.send_signal(signal.SIGINT)
    t0 = time.monotonic()
    try:
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, out, err, time.monotonic() - t0


def _wait_for_rows(proc: subprocess.Popen, out: Path, rows: int, timeout_s: float = 120.0) -> None:
    deadline = time.monotonic() + timeout_s
    while _rows(out) < rows:
        assert proc.poll() is None, "the run ended before it could be interrupted"
        assert time.monotonic() < deadline, "the run wrote no row in time"
        time.sleep(0.05)


def _assert_stopped(status: int, err: str, seconds: float) -> None:
    assert status == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("esail-ocp: interrupted"), err
    assert seconds < EXIT_WITHIN_S


def _assert_same_sweep(resumed: pd.DataFrame, whole: pd.DataFrame, keys: list[str]) -> None:
    assert not resumed.duplicated(subset=keys).any()
    assert len(resumed) == len(whole)
    resumed, whole = resumed.set_index(keys).sort_index(), whole.set_index(keys).sort_index()
    assert list(resumed.index) == list(whole.index)
    assert list(resumed["status"]) == list(whole["status"])
    assert resumed["tf_days"].to_numpy() == pytest.approx(whole["tf_days"].to_numpy(), rel=RESUMED_REL_TF, nan_ok=True)


# -- the solve -------------------------------------------------------------------------------


def test_an_interrupted_solve_raises_and_is_neither_retried_nor_reported(monkeypatch, capfd):
    """SIGINT during IPOPT: CasADi stops IPOPT (NonIpopt_Exception_Thrown) and consumes the signal;
    the solve must raise, not fail and be retried, and CasADi's warning line must not show."""
    calls, armed = [], []
    solver = core.Problem.solver
    solve_run = core.Problem.solve

    def timed_solver(self, options):
        got = solver(self, options)
        if not armed:  # the first solve: SIGINT once IPOPT has run a little while
            armed.append(True)
            threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
        return got

    def counted(self, *args, **kwargs):
        calls.append(self.key)
        return solve_run(self, *args, **kwargs)

    monkeypatch.setattr(core.Problem, "solver", timed_solver)
    monkeypatch.setattr(core.Problem, "solve", counted)
    # 801 nodes: 66 IPOPT iterations, about 3 s (measured): the signal lands inside IPOPT
    with pytest.raises(core.SolveInterrupted, match="interrupted"):
        solve(Rendezvous.to_target("mars"), Sail(0.5, 20.0), SolveOptions(nodes=801))
    assert len(calls) == 1  # no retry
    assert "KeyboardInterruptException" not in capfd.readouterr().err
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # the handler is put back


def test_a_real_ipopt_failure_is_still_a_failed_status_with_its_message():
    failed = solve(Rendezvous.to_target("mars"), Sail(0.5, 20.0), SolveOptions(retries=False, ipopt_options={"max_iter": 3}))
    assert failed.status == "failed" and failed.message == "Maximum_Iterations_Exceeded"


# -- the command line ------------------------------------------------------------------------

SWEEP = ["sweep", "--a0-mm-s2", "0.5", "0.6", "0.7", "0.8"]


def test_ctrl_c_stops_a_serial_sweep_and_the_rerun_completes_its_table(tmp_path):
    out = tmp_path / "sweep.csv"
    argv = [*SWEEP, "--backend", "serial", "--out", str(out)]
    proc = _start(argv)
    _wait_for_rows(proc, out, 1)
    status, stdout, err, seconds = _interrupt(proc)
    _assert_stopped(status, err, seconds)
    assert stdout == ""  # no table printed as if the sweep were done
    assert 1 <= _rows(out) < 4  # stopped part-way: a whole table of the points finished, not all 4
    from esail_ocp.cli import main

    assert main(argv) == 0  # the same command resumes it
    whole = sweep({"a0_mm_s2": [0.5, 0.6, 0.7, 0.8]}, execution=Execution("serial"))
    _assert_same_sweep(pd.read_csv(out), whole, ["a0_mm_s2"])


def test_ctrl_c_at_a_terminal_stops_a_process_pool_sweep_without_a_trace_of_its_workers(tmp_path):
    """The signal to the whole process group, as a terminal sends it: the workers print nothing,
    none is left behind, and the rerun completes the table."""
    out = tmp_path / "sweep.csv"
    argv = ["sweep", "--alpha-max-deg", "20", "30", "--a0-mm-s2", "0.5", "0.6"]
    argv += ["--backend", "processes", "--workers", "2", "--out", str(out)]
    proc = _start(argv, group=True)
    _wait_for_rows(proc, out, 1)
    status, stdout, err, seconds = _interrupt(proc, group=True)
    _assert_stopped(status, err, seconds)
    assert 1 <= _rows(out) < 4  # stopped part-way: a whole table of the points finished, not all 4
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and _group_alive(proc.pid):
        time.sleep(0.1)
    assert not _group_alive(proc.pid), "pool workers left running"
    from esail_ocp.cli import main

    assert main([*argv[:-6], "--backend", "serial", "--out", str(out)]) == 0
    whole = sweep({"alpha_max_deg": [20.0, 30.0], "a0_mm_s2": [0.5, 0.6]}, execution=Execution("serial"))
    _assert_same_sweep(pd.read_csv(out), whole, ["alpha_max_deg", "a0_mm_s2"])


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def test_ctrl_c_stops_a_multi_start_transfer_instead_of_dropping_the_start(tmp_path):
    """Before, the interrupted start was recorded as failed (NonIpopt_Exception_Thrown), the
    search went on and printed an answer with exit 0."""
    proc = _start(["transfer", "--to", "mars", "--a0-mm-s2", "1", "--longitudes-deg", "0", "120", "240", "--json"])
    time.sleep(1.5)  # the imports are done: building or solving the starts (about 10 s in all)
    assert proc.poll() is None
    status, stdout, err, seconds = _interrupt(proc)
    _assert_stopped(status, err, seconds)
    assert stdout == ""


@pytest.mark.slow
def test_ctrl_c_stops_a_departure_date_scan():
    argv = ["transfer", "--from", "earth", "--to", "mars", "--a0-mm-s2", "1", "--depart", "2030-01-01"]
    proc = _start([*argv, "--window-days", "60", "--scan", "--json"])
    time.sleep(5.0)  # in the reference's or the scan's solves (a minute in all)
    assert proc.poll() is None
    status, stdout, err, seconds = _interrupt(proc)
    _assert_stopped(status, err, seconds)
    assert stdout == ""


@pytest.mark.slow
def test_ctrl_c_stops_a_many_target_search_and_the_rerun_completes_its_table(tmp_path):
    out = tmp_path / "targets.csv"
    code = (
        "import sys\n"
        "from esail_ocp import Sail, best_departures\n"
        "from esail_ocp.options import Execution\n"
        "print('ready', flush=True)\n"
        "try:\n"
        f"    best_departures(['mars', 'venus', 'ceres'], Sail(1.0, 20.0), window_days=200.0, execution=Execution('serial', out={str(out)!r}))\n"
        "except KeyboardInterrupt:\n"
        "    sys.exit(130)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert proc.stdout.readline().strip() == "ready"
    _wait_for_rows(proc, out, 1, timeout_s=600)
    status, _, err, seconds = _interrupt(proc)
    assert status == 130 and err == "" and seconds < EXIT_WITHIN_S
    assert _rows(out) < 3
    from esail_ocp import best_departures

    resumed = best_departures(
        ["mars", "venus", "ceres"], Sail(1.0, 20.0), window_days=200.0, execution=Execution("serial", out=out)
    )
    whole = best_departures(["mars", "venus", "ceres"], Sail(1.0, 20.0), window_days=200.0)
    assert list(resumed["status"]) == list(whole["status"])
    assert resumed["tf_days"].to_numpy() == pytest.approx(whole["tf_days"].to_numpy(), rel=RESUMED_REL_TF, nan_ok=True)


# -- the grid and the resumed table ----------------------------------------------------------


def _fake_point(calls: list):
    """A sweep point without a solve: its row from its parameters (the table's logic is what is tested)."""

    def solve_point(point, problem, neighbour, indirect, refine):
        calls.append(dict(point))
        return {**point, "status": "optimal", "message": "Solve_Succeeded", "tf_days": 1000.0 / point["a0_mm_s2"]}, None

    return solve_point


def test_a_value_given_twice_is_one_point_solved_once(monkeypatch):
    calls: list = []
    monkeypatch.setattr(sweep_module, "_solve_point", _fake_point(calls))
    table = sweep({"a0_mm_s2": [1.0, 1, 2.0]}, execution=Execution("serial"))
    assert [c["a0_mm_s2"] for c in calls] == [1.0, 2.0]
    assert list(table["a0_mm_s2"]) == [1.0, 2.0]


def test_a_resumed_table_with_a_damaged_row_keeps_the_others_and_solves_that_point_again(tmp_path, monkeypatch):
    out = tmp_path / "sweep.csv"
    grid = {"alpha_max_deg": [20.0], "a0_mm_s2": [0.5, 1.0, 2.0]}
    calls: list = []
    monkeypatch.setattr(sweep_module, "_solve_point", _fake_point(calls))
    whole = sweep(grid, execution=Execution("serial", out=out))
    lines = out.read_text().splitlines()
    fields = lines[2].split(",")
    fields[1] = "garbage"  # the a0 of the second point
    lines[2] = ",".join(fields)
    lines.append("1,2,3,4,5,6,7,8")  # more fields than the header: skipped
    out.write_text("\n".join(lines) + "\n")
    calls.clear()
    with pytest.warns(ResumeWarning, match="2 row"):
        resumed = sweep(grid, execution=Execution("serial", out=out))
    assert [c["a0_mm_s2"] for c in calls] == [1.0]  # only the damaged row's point
    pd.testing.assert_frame_equal(pd.read_csv(out), whole, check_dtype=False)
    pd.testing.assert_frame_equal(resumed, whole, check_dtype=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sweep(grid, execution=Execution("serial", out=out))  # a clean table: nothing to say


def test_an_out_file_that_is_no_table_is_refused_naming_it(tmp_path, capsys):
    from esail_ocp.cli import main

    out = tmp_path / "sweep.csv"
    out.write_bytes(bytes(range(128, 256)) * 20)  # not UTF-8 text
    assert main(["sweep", "--backend", "serial", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(out) in err[0] and "is not a CSV table" in err[0]


def test_a_many_target_table_with_a_damaged_row_solves_that_target_again(tmp_path, monkeypatch):
    from esail_ocp import best_departures
    from esail_ocp.studies import departures

    out = tmp_path / "targets.csv"
    solved: list = []

    def fake(task):
        solved.append(task[1])
        return {"target": task[1], "status": "optimal", "message": "Solve_Succeeded", "tf_days": 300.0}

    monkeypatch.setattr(departures, "_best_departure", fake)
    pd.DataFrame([{"target": "mars", "status": "optimal", "tf_days": 300.0}, {"target": "venus", "status": None}]).to_csv(
        out, index=False
    )
    with pytest.warns(ResumeWarning, match="1 row"):
        table = best_departures(["mars", "venus"], Sail(1.0, 20.0), window_days=100.0, execution=Execution("serial", out=out))
    assert solved == ["venus"] and list(table["status"]) == ["optimal", "optimal"]
